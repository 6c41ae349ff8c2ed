//! Analytic solutions of the 1D shallow-water (Saint-Venant) equations without friction, for the
//! page to draw beside the simulation: the depth h(x, t) (m) of
//!
//! * **Stoker**'s dam break on a wet bottom (`stoker`: `hl`, `hr`, `x0`): depth hl left of the
//!   dam at x0, hr right of it, at rest at t = 0. A rarefaction runs upstream, a shock
//!   downstream, with a plateau hm between them moving at um. hm solves
//!   2·(√(g·hl) − √(g·hm)) = (hm − hr)·√(g·(hm + hr)/(2·hm·hr)) (the rarefaction's Riemann
//!   invariant = the shock's mass and momentum jumps), found by bisection on (hr, hl); the
//!   shock moves at s = hm·um/(hm − hr). With ξ = (x − x0)/t and c = √(g·h):
//!   h = hl for ξ ≤ −cl, (2·cl − ξ)²/(9g) for ξ ≤ um − cm, hm for ξ ≤ s, hr beyond.
//! * **Ritter**'s dam break on a dry bottom (`ritter`: `hl`, `x0`): the same with hr = 0; no
//!   shock, the rarefaction reaches the front ξ = 2·cl, dry beyond.
//! * **Thacker**'s planar surface oscillating in a parabolic bowl (`thacker`: `h0`, `a`, `eta`,
//!   `xc`; Thacker 1981, J. Fluid Mech. 107): ground G(x) = h0·(x − xc)²/a² (0 at the centre),
//!   ω = √(2·g·h0)/a, h = max(0, h0 − (h0/a²)·(x − xc − eta·cos ωt)²), velocity
//!   u = −eta·ω·sin ωt over the wet interval. The water surface G + h is a plane whose slope
//!   oscillates; at t = 0 it is h0 − eta²·h0/a² + 2·eta·(h0/a²)·(x − xc) over the wet part. The
//!   same formula is the 2D solution in the paraboloid G = h0·r²/a² cut along y = yc (the
//!   oscillation along x of SWASHES 2D's "planar surface in a paraboloid" family, without
//!   rotation). SWASHES's 1D case is h0 = 0.5, a = 1, eta = −1/2, xc = L/2 = 2 (its bottom
//!   is G − h0).
//!
//! Each case also says until when it holds in a box [0, L] with walls
//! ([`Solution::valid_until`]): until a wave reaches a wall (Stoker: the rarefaction's head at
//! speed −√(g·hl), the shock at s; Ritter: the head and the front at 2·√(g·hl)), or for
//! Thacker while the wet interval [xc + eta·cos ωt − a, xc + eta·cos ωt + a] stays inside the
//! box (forever, or never when it starts outside).
//!
//! The page's presets (the defaults here), in its 8 m box: `dam_break` is Stoker with hl = 1.5,
//! hr = 0.3, x0 = 2.5 (valid until 0.652 s, when the rarefaction reaches x = 0);
//! `dry_dam_break` is Ritter with hl = 1, x0 = 2 (valid until 0.639 s, the same). The `bowl`
//! (ground 0.08·((x − 4)² + (y − 4)²), surface 1 + 0.05·(x − 4), at rest; case `bowl` takes
//! these k, level, slope, xc) is exactly Thacker's planar solution at t = 0
//! ([`Thacker::from_bowl`]: h0 = 1.0078125 m, a = 3.5493 m, eta = 0.3125 m, period 5.015 s),
//! and its wet interval [0.76, 7.86] m stays inside the box: valid for ever. (Its tilt was 0.15
//! until the analytic comparison came: that lake crossed the wall at x = 8 m from the start.)
//!
//! All in f64, transcendental functions from `libm` (WASM = native).

/// The cases, as [`Solution::new`] names them.
pub const CASES: [&str; 4] = ["stoker", "ritter", "thacker", "bowl"];

/// Gravity unless `g` is given (m/s²).
pub const GRAVITY: f64 = 9.81;

/// Stoker's wet dam break and its derived plateau.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stoker {
    /// Depth upstream of the dam (m).
    pub hl: f64,
    /// Depth downstream (m), 0 < hr < hl.
    pub hr: f64,
    /// Position of the dam (m).
    pub x0: f64,
    /// Gravity (m/s²).
    pub g: f64,
    /// Depth of the plateau between the rarefaction and the shock (m).
    pub hm: f64,
    /// Velocity of the plateau (m/s).
    pub um: f64,
    /// Speed of the shock (m/s).
    pub s: f64,
}

/// Ritter's dry dam break.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ritter {
    /// Depth upstream of the dam (m); dry downstream.
    pub hl: f64,
    /// Position of the dam (m).
    pub x0: f64,
    /// Gravity (m/s²).
    pub g: f64,
}

/// Thacker's planar surface in a parabola.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thacker {
    /// Depth at the centre of the wet interval (m), > 0.
    pub h0: f64,
    /// Half-width of the wet interval (m), > 0: the ground is h0·(x − xc)²/a².
    pub a: f64,
    /// Offset of the wet interval's centre from xc at t = 0 (m).
    pub eta: f64,
    /// Centre of the bowl (m).
    pub xc: f64,
    /// Gravity (m/s²).
    pub g: f64,
}

/// One of the analytic solutions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Solution {
    /// Wet dam break.
    Stoker(Stoker),
    /// Dry dam break.
    Ritter(Ritter),
    /// Oscillation in a parabola.
    Thacker(Thacker),
}

impl Stoker {
    /// The plateau of the dam break (hl, hr, x0) under gravity g; an error unless
    /// 0 < hr < hl and g > 0, all finite.
    pub fn new(hl: f64, hr: f64, x0: f64, g: f64) -> Result<Stoker, String> {
        finite(&[("hl", hl), ("hr", hr), ("x0", x0), ("g", g)])?;
        if !(hr > 0.0 && hr < hl) {
            return Err(format!(
                "stoker: needs 0 < hr < hl, got hl = {hl}, hr = {hr} (hr = 0 is the ritter case)"
            ));
        }
        positive("g", g)?;
        let cl = (g * hl).sqrt();
        // f decreases from f(hr) = 2(cl − cr) > 0 to f(hl) < 0
        let f = |hm: f64| 2.0 * (cl - (g * hm).sqrt()) - shock_velocity(hm, hr, g);
        let (mut lo, mut hi) = (hr, hl);
        for _ in 0..2000 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if f(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let hm = 0.5 * (lo + hi);
        let um = 2.0 * (cl - (g * hm).sqrt());
        Ok(Stoker {
            hl,
            hr,
            x0,
            g,
            hm,
            um,
            s: hm * um / (hm - hr),
        })
    }

    fn depth(&self, x: f64, t: f64) -> f64 {
        if t == 0.0 {
            return if x < self.x0 { self.hl } else { self.hr };
        }
        let xi = (x - self.x0) / t;
        let cl = (self.g * self.hl).sqrt();
        if xi <= -cl {
            self.hl
        } else if xi <= self.um - (self.g * self.hm).sqrt() {
            rarefaction(cl, xi, self.g)
        } else if xi <= self.s {
            self.hm
        } else {
            self.hr
        }
    }

    fn velocity(&self, x: f64, t: f64) -> f64 {
        if t == 0.0 {
            return 0.0;
        }
        let xi = (x - self.x0) / t;
        let cl = (self.g * self.hl).sqrt();
        if xi <= -cl {
            0.0
        } else if xi <= self.um - (self.g * self.hm).sqrt() {
            2.0 * (xi + cl) / 3.0
        } else if xi <= self.s {
            self.um
        } else {
            0.0
        }
    }
}

/// Velocity behind a shock from depth hr (at rest) to hm, from its mass and momentum jumps.
fn shock_velocity(hm: f64, hr: f64, g: f64) -> f64 {
    (hm - hr) * (g * (hm + hr) / (2.0 * hm * hr)).sqrt()
}

/// Depth of the centred rarefaction from depth hl (celerity cl) at ξ = x/t.
fn rarefaction(cl: f64, xi: f64, g: f64) -> f64 {
    let c = 2.0 * cl - xi;
    c * c / (9.0 * g)
}

impl Ritter {
    fn depth(&self, x: f64, t: f64) -> f64 {
        if t == 0.0 {
            return if x < self.x0 { self.hl } else { 0.0 };
        }
        let xi = (x - self.x0) / t;
        let cl = (self.g * self.hl).sqrt();
        if xi <= -cl {
            self.hl
        } else if xi < 2.0 * cl {
            rarefaction(cl, xi, self.g)
        } else {
            0.0
        }
    }

    fn velocity(&self, x: f64, t: f64) -> f64 {
        if t == 0.0 {
            return 0.0;
        }
        let xi = (x - self.x0) / t;
        let cl = (self.g * self.hl).sqrt();
        if xi <= -cl || xi >= 2.0 * cl {
            0.0
        } else {
            2.0 * (xi + cl) / 3.0
        }
    }
}

impl Thacker {
    /// The Thacker solution that a bowl at rest holds: ground k·(x − xc)² (k > 0, m⁻¹), water
    /// surface `level` + `slope`·(x − xc) where it is above the ground. Its plane is Thacker's at
    /// t = 0 when eta = slope/(2k), h0 = level + k·eta², a = √(h0/k) (needs h0 > 0).
    pub fn from_bowl(k: f64, level: f64, slope: f64, xc: f64, g: f64) -> Result<Thacker, String> {
        finite(&[
            ("k", k),
            ("level", level),
            ("slope", slope),
            ("xc", xc),
            ("g", g),
        ])?;
        positive("k", k)?;
        let eta = slope / (2.0 * k);
        let h0 = level + k * eta * eta;
        positive("h0 = level + slope²/(4k)", h0)?;
        Thacker::new(h0, (h0 / k).sqrt(), eta, xc, g)
    }

    /// Checks and builds (h0 > 0, a > 0, g > 0, all finite).
    pub fn new(h0: f64, a: f64, eta: f64, xc: f64, g: f64) -> Result<Thacker, String> {
        finite(&[("h0", h0), ("a", a), ("eta", eta), ("xc", xc), ("g", g)])?;
        positive("h0", h0)?;
        positive("a", a)?;
        positive("g", g)?;
        Ok(Thacker { h0, a, eta, xc, g })
    }

    /// Angular frequency ω = √(2·g·h0)/a (rad/s).
    pub fn omega(&self) -> f64 {
        (2.0 * self.g * self.h0).sqrt() / self.a
    }

    /// Period 2π/ω (s).
    pub fn period(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.omega()
    }

    /// Centre of the wet interval at t (m).
    pub fn centre(&self, t: f64) -> f64 {
        self.xc + self.eta * libm::cos(self.omega() * t)
    }

    fn depth(&self, x: f64, t: f64) -> f64 {
        let d = x - self.centre(t);
        (self.h0 - self.h0 / (self.a * self.a) * d * d).max(0.0)
    }

    fn velocity(&self, x: f64, t: f64) -> f64 {
        if self.depth(x, t) > 0.0 {
            -self.eta * self.omega() * libm::sin(self.omega() * t)
        } else {
            0.0
        }
    }

    fn valid_until(&self, length: f64) -> f64 {
        // the wet interval's centre must stay in [lo, hi]
        let (lo, hi) = (self.a, length - self.a);
        let c0 = self.xc + self.eta;
        if lo > hi || c0 < lo || c0 > hi {
            return 0.0;
        }
        if self.xc - self.eta.abs() >= lo && self.xc + self.eta.abs() <= hi {
            return f64::INFINITY;
        }
        // the centre moves monotonically from xc + eta towards xc − eta for half a period
        let wall = if self.eta > 0.0 { lo } else { hi };
        libm::acos(((wall - self.xc) / self.eta).clamp(-1.0, 1.0)) / self.omega()
    }
}

/// Parameter names of each case (`g` is gravity, optional in each).
pub fn param_names(case: &str) -> Result<&'static [&'static str], String> {
    match case {
        "stoker" => Ok(&["hl", "hr", "x0", "g"]),
        "ritter" => Ok(&["hl", "x0", "g"]),
        "thacker" => Ok(&["h0", "a", "eta", "xc", "g"]),
        "bowl" => Ok(&["k", "level", "slope", "xc", "g"]),
        _ => Err(format!(
            "unknown analytic case '{case}' (one of {})",
            CASES.join(", ")
        )),
    }
}

/// Default parameters of each case: the page's presets in its 8 m box (`dam_break` for Stoker,
/// `dry_dam_break` for Ritter, `bowl` for Thacker).
pub fn defaults(case: &str) -> Result<Vec<(&'static str, f64)>, String> {
    Ok(match case {
        "stoker" => vec![("hl", 1.5), ("hr", 0.3), ("x0", 2.5), ("g", GRAVITY)],
        "ritter" => vec![("hl", 1.0), ("x0", 2.0), ("g", GRAVITY)],
        "bowl" => vec![
            ("k", 0.08),
            ("level", 1.0),
            ("slope", 0.05),
            ("xc", 4.0),
            ("g", GRAVITY),
        ],
        "thacker" => {
            let b = Thacker::from_bowl(0.08, 1.0, 0.05, 4.0, GRAVITY)?;
            vec![
                ("h0", b.h0),
                ("a", b.a),
                ("eta", b.eta),
                ("xc", b.xc),
                ("g", b.g),
            ]
        }
        _ => return Err(param_names(case).unwrap_err()),
    })
}

fn finite(values: &[(&str, f64)]) -> Result<(), String> {
    match values.iter().find(|(_, v)| !v.is_finite()) {
        Some((k, v)) => Err(format!("{k}: {v} is not a finite number")),
        None => Ok(()),
    }
}

fn positive(name: &str, v: f64) -> Result<(), String> {
    if v > 0.0 {
        Ok(())
    } else {
        Err(format!("{name}: {v} must be > 0"))
    }
}

impl Solution {
    /// The solution `case` (one of [`CASES`]) with `params` (name, value) over its
    /// [`defaults`]; an error names an unknown case, an unknown or repeated parameter, a
    /// non-finite value or one out of range.
    pub fn new(case: &str, params: &[(&str, f64)]) -> Result<Solution, String> {
        let names = param_names(case)?;
        let mut values = defaults(case)?;
        let mut seen: Vec<&str> = Vec::new();
        for &(k, v) in params {
            if !names.contains(&k) {
                return Err(format!(
                    "{case}: unknown parameter '{k}' (accepted: {})",
                    names.join(", ")
                ));
            }
            if seen.contains(&k) {
                return Err(format!("{case}: parameter '{k}' given twice"));
            }
            seen.push(k);
            if let Some(slot) = values.iter_mut().find(|(n, _)| *n == k) {
                slot.1 = v;
            }
        }
        let get = |k: &str| {
            values
                .iter()
                .find(|(n, _)| *n == k)
                .map_or(f64::NAN, |p| p.1)
        };
        match case {
            "stoker" => Ok(Solution::Stoker(Stoker::new(
                get("hl"),
                get("hr"),
                get("x0"),
                get("g"),
            )?)),
            "ritter" => {
                let (hl, x0, g) = (get("hl"), get("x0"), get("g"));
                finite(&[("hl", hl), ("x0", x0), ("g", g)])?;
                positive("hl", hl)?;
                positive("g", g)?;
                Ok(Solution::Ritter(Ritter { hl, x0, g }))
            }
            "bowl" => Ok(Solution::Thacker(Thacker::from_bowl(
                get("k"),
                get("level"),
                get("slope"),
                get("xc"),
                get("g"),
            )?)),
            _ => Ok(Solution::Thacker(Thacker::new(
                get("h0"),
                get("a"),
                get("eta"),
                get("xc"),
                get("g"),
            )?)),
        }
    }

    /// [`Solution::new`] from a JSON object of name → number (`""` or `"{}"`: the defaults).
    pub fn from_json(case: &str, json: &str) -> Result<Solution, String> {
        if json.trim().is_empty() {
            return Solution::new(case, &[]);
        }
        let v: serde_json::Value = serde_json::from_str(json)
            .map_err(|e| format!("{case}: parameters are not JSON ({e})"))?;
        let Some(obj) = v.as_object() else {
            return Err(format!(
                "{case}: parameters must be a JSON object of name → number, got {v}"
            ));
        };
        let mut params = Vec::with_capacity(obj.len());
        for (k, val) in obj {
            let Some(x) = val.as_f64() else {
                return Err(format!("{case}: parameter '{k}' = {val} is not a number"));
            };
            params.push((k.as_str(), x));
        }
        Solution::new(case, &params)
    }

    /// The case's name.
    pub fn case(&self) -> &'static str {
        match self {
            Solution::Stoker(_) => "stoker",
            Solution::Ritter(_) => "ritter",
            Solution::Thacker(_) => "thacker",
        }
    }

    /// The parameters in use (name, value), in the order of [`param_names`].
    pub fn params(&self) -> Vec<(&'static str, f64)> {
        match *self {
            Solution::Stoker(s) => vec![("hl", s.hl), ("hr", s.hr), ("x0", s.x0), ("g", s.g)],
            Solution::Ritter(r) => vec![("hl", r.hl), ("x0", r.x0), ("g", r.g)],
            Solution::Thacker(k) => vec![
                ("h0", k.h0),
                ("a", k.a),
                ("eta", k.eta),
                ("xc", k.xc),
                ("g", k.g),
            ],
        }
    }

    /// Depth h(x, t) (m), for t ≥ 0 (t = 0: the initial state).
    pub fn depth(&self, x: f64, t: f64) -> f64 {
        match self {
            Solution::Stoker(s) => s.depth(x, t),
            Solution::Ritter(r) => r.depth(x, t),
            Solution::Thacker(k) => k.depth(x, t),
        }
    }

    /// Depth-averaged velocity u(x, t) (m/s; 0 where dry).
    pub fn velocity(&self, x: f64, t: f64) -> f64 {
        match self {
            Solution::Stoker(s) => s.velocity(x, t),
            Solution::Ritter(r) => r.velocity(x, t),
            Solution::Thacker(k) => k.velocity(x, t),
        }
    }

    /// Ground under the water (m): 0 for the dam breaks, h0·(x − xc)²/a² for Thacker.
    pub fn ground(&self, x: f64) -> f64 {
        match self {
            Solution::Thacker(k) => {
                let d = (x - k.xc) / k.a;
                k.h0 * d * d
            }
            _ => 0.0,
        }
    }

    /// Depths at `xs` at time t; an error when t is negative or not finite or an x is not finite.
    pub fn profile(&self, xs: &[f64], t: f64) -> Result<Vec<f64>, String> {
        if !(t.is_finite() && t >= 0.0) {
            return Err(format!("t: {t} must be a finite time ≥ 0"));
        }
        if let Some((i, x)) = xs.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(format!("x[{i}]: {x} is not a finite position"));
        }
        Ok(xs.iter().map(|&x| self.depth(x, t)).collect())
    }

    /// Until when (s) the solution is also the one of a box [0, `length`] with walls: until a
    /// wave reaches a wall (dam breaks), or while the wet interval stays inside (Thacker;
    /// `f64::INFINITY` when it always does, 0 when it starts outside). An error unless the
    /// length is finite and > 0 and a dam lies inside the box.
    pub fn valid_until(&self, length: f64) -> Result<f64, String> {
        if !(length.is_finite() && length > 0.0) {
            return Err(format!("box length: {length} must be a finite length > 0"));
        }
        let dam = |x0: f64| {
            if x0 > 0.0 && x0 < length {
                Ok(())
            } else {
                Err(format!(
                    "x0: the dam at {x0} m is not inside the box [0, {length}] m"
                ))
            }
        };
        match self {
            Solution::Stoker(s) => {
                dam(s.x0)?;
                let cl = (s.g * s.hl).sqrt();
                Ok((s.x0 / cl).min((length - s.x0) / s.s))
            }
            Solution::Ritter(r) => {
                dam(r.x0)?;
                let cl = (r.g * r.hl).sqrt();
                Ok((r.x0 / cl).min((length - r.x0) / (2.0 * cl)))
            }
            Solution::Thacker(k) => Ok(k.valid_until(length)),
        }
    }
}
