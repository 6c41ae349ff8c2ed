//! The integrators lab: see the chapter's documentation in [`super`].

use crate::common::hash::Fnv64;
use std::cell::Cell;

/// π, to the last bit of `f64`.
const PI: f64 = core::f64::consts::PI;

/// The mechanical system being integrated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum System {
    /// Mass on a linear spring with viscous damping: a = (−k x − c v)/m.
    Spring {
        /// Stiffness k (N/m), > 0.
        k: f64,
        /// Mass m (kg), > 0.
        m: f64,
        /// Linear damping c (N·s/m), ≥ 0; 0 = undamped.
        c: f64,
    },
    /// Simple pendulum (point mass on a massless rod) with viscous damping on the angular
    /// velocity: a = −(g/l) sin θ − (c/m) v. `c` is a damping *rate times mass*, so that the
    /// damping term reads like the spring's: with c = 0.1 and m = 1, the angular velocity
    /// decays at 0.1 /s.
    Pendulum {
        /// Gravity g (m/s²), > 0.
        g: f64,
        /// Rod length l (m), > 0.
        l: f64,
        /// Bob mass m (kg), > 0 (enters the energy and the damping rate c/m).
        m: f64,
        /// Damping c (kg/s), ≥ 0; 0 = undamped.
        c: f64,
    },
}

impl System {
    /// Checks that every parameter is finite and in range (k, m, g, l > 0; c ≥ 0).
    pub fn validate(&self) -> Result<(), String> {
        let check_pos = |name: &str, x: f64| {
            if x.is_finite() && x > 0.0 {
                Ok(())
            } else {
                Err(format!("{name} must be a finite number > 0, got {x}"))
            }
        };
        let check_nonneg = |name: &str, x: f64| {
            if x.is_finite() && x >= 0.0 {
                Ok(())
            } else {
                Err(format!("{name} must be a finite number >= 0, got {x}"))
            }
        };
        match *self {
            System::Spring { k, m, c } => {
                check_pos("spring stiffness k", k)?;
                check_pos("mass m", m)?;
                check_nonneg("damping c", c)?;
            }
            System::Pendulum { g, l, m, c } => {
                check_pos("gravity g", g)?;
                check_pos("pendulum length l", l)?;
                check_pos("mass m", m)?;
                check_nonneg("damping c", c)?;
            }
        }
        let w = self.omega();
        if !(w.is_finite() && w > 0.0) {
            return Err(format!(
                "natural frequency ω = {w} is not a finite number > 0"
            ));
        }
        Ok(())
    }

    /// Short name: `"spring"` or `"pendulum"`.
    pub fn name(&self) -> &'static str {
        match self {
            System::Spring { .. } => "spring",
            System::Pendulum { .. } => "pendulum",
        }
    }

    /// Natural angular frequency ω (rad/s) of the undamped, linearised system:
    /// √(k/m) for the spring, √(g/l) for the pendulum.
    pub fn omega(&self) -> f64 {
        match *self {
            System::Spring { k, m, .. } => f64::sqrt(k / m),
            System::Pendulum { g, l, .. } => f64::sqrt(g / l),
        }
    }

    /// Damping rate c/m (1/s): the coefficient of v in the acceleration.
    pub fn damping_rate(&self) -> f64 {
        match *self {
            System::Spring { m, c, .. } | System::Pendulum { m, c, .. } => c / m,
        }
    }

    /// Position-dependent part of the acceleration, f(x) (m/s² or rad/s²):
    /// −(k/m) x for the spring, −(g/l) sin θ for the pendulum.
    pub fn force_accel(&self, x: f64) -> f64 {
        match *self {
            // f(x) = −k x / m
            System::Spring { k, m, .. } => -k * x / m,
            // f(θ) = −(g/l) sin θ
            System::Pendulum { g, l, .. } => -(g / l) * libm::sin(x),
        }
    }

    /// Acceleration a(x, v) = f(x) − (c/m) v.
    pub fn accel(&self, x: f64, v: f64) -> f64 {
        self.force_accel(x) - self.damping_rate() * v
    }
}

/// Total mechanical energy (J) of `system` in state (x, v):
/// spring ½ m v² + ½ k x²; pendulum ½ m l² v² + m g l (1 − cos θ), the potential written as
/// 2 m g l sin²(θ/2) (the same value, without the cancellation of 1 − cos θ near θ = 0).
pub fn energy(system: &System, x: f64, v: f64) -> f64 {
    match *system {
        // E = ½ m v² + ½ k x²
        System::Spring { k, m, .. } => 0.5 * m * v * v + 0.5 * k * x * x,
        // E = ½ m l² v² + m g l (1 − cos θ),  1 − cos θ = 2 sin²(θ/2)
        System::Pendulum { g, l, m, .. } => {
            let s = libm::sin(0.5 * x);
            0.5 * m * l * l * v * v + 2.0 * m * g * l * s * s
        }
    }
}

/// The integration methods of the chapter, with stable numeric codes (used by WASM and the CLI).
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    /// Explicit (forward) Euler: x += v dt; v += a dt, both from the old state.
    ExplicitEuler = 0,
    /// Symplectic (semi-implicit) Euler, the PBD update: v += a dt; x += v dt (new v).
    SymplecticEuler = 1,
    /// Position (Störmer) Verlet: x_{n+1} = 2 x_n − x_{n−1} + a dt².
    Verlet = 2,
    /// Second-order Runge–Kutta, midpoint method.
    Rk2 = 3,
    /// Classical fourth-order Runge–Kutta.
    Rk4 = 4,
}

impl Method {
    /// Number of methods.
    pub const COUNT: usize = 5;
    /// Every method, in code order (the index in a lab's arrays is the code).
    pub const ALL: [Method; Method::COUNT] = [
        Method::ExplicitEuler,
        Method::SymplecticEuler,
        Method::Verlet,
        Method::Rk2,
        Method::Rk4,
    ];

    /// snake_case name, as the CLI, the JSON files and `crate::integrators::sweep` spell it.
    pub fn name(self) -> &'static str {
        match self {
            Method::ExplicitEuler => "explicit_euler",
            Method::SymplecticEuler => "symplectic_euler",
            Method::Verlet => "verlet",
            Method::Rk2 => "rk2_midpoint",
            Method::Rk4 => "rk4",
        }
    }

    /// The method with numeric code `code` (0..=4), or `None`.
    pub fn from_u32(code: u32) -> Option<Method> {
        Method::ALL.get(code as usize).copied()
    }

    /// The method named `name` (see [`Method::name`]; `"rk2"` is accepted too), or `None`.
    pub fn from_name(name: &str) -> Option<Method> {
        if name == "rk2" {
            return Some(Method::Rk2);
        }
        Method::ALL.iter().copied().find(|m| m.name() == name)
    }

    /// Index of this method in a lab's per-method arrays (its code).
    pub fn index(self) -> usize {
        self as usize
    }
}

/// One oscillator's state.
///
/// `x`, `v` are the state at the current time t_n for every method. Verlet also keeps its
/// position history: `x_prev` = x_{n−1} and `x_next` = x_{n+1}, the next position computed one
/// step ahead so that the reported velocity v_n can be the central difference
/// (x_{n+1} − x_{n−1}) / (2 dt) at the same time as x_n (for the energy and phase plots).
/// Other methods ignore `x_prev` and `x_next`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Oscillator {
    /// Position x_n (m) or angle θ_n (rad).
    pub x: f64,
    /// Velocity v_n (m/s) or angular velocity (rad/s).
    pub v: f64,
    /// Verlet: x_{n−1}.
    pub x_prev: f64,
    /// Verlet: x_{n+1}.
    pub x_next: f64,
    /// The dt that `x_prev` and `x_next` were built with; [`step`] restarts Verlet from (x, v)
    /// when it is called with another dt.
    pub verlet_dt: f64,
}

impl Oscillator {
    /// An oscillator at (x, v), with the Verlet history started for time step `dt`.
    pub fn new(system: &System, x: f64, v: f64, dt: f64) -> Self {
        let mut o = Oscillator {
            x,
            v,
            x_prev: x,
            x_next: x,
            verlet_dt: dt,
        };
        o.restart_verlet(system, dt);
        o
    }

    /// Restarts the Verlet history from the current (x, v) for time step `dt` (slide 12):
    /// x_{−1} = x_0 − v_0 dt + ½ a_0 dt², then x_1 from the Verlet update.
    pub fn restart_verlet(&mut self, system: &System, dt: f64) {
        let a0 = system.accel(self.x, self.v);
        // x_{−1} = x_0 − v_0 dt + ½ a_0 dt²
        self.x_prev = self.x - self.v * dt + 0.5 * a0 * dt * dt;
        self.x_next = verlet_position(system, self.x_prev, self.x, dt);
        self.verlet_dt = dt;
    }
}

/// One Störmer–Verlet position update: x_{n+1} from x_{n−1} and x_n.
///
/// Undamped: x_{n+1} = 2 x_n − x_{n−1} + f(x_n) dt². With damping, the velocity in
/// a = f(x) − (c/m) v is the central estimate v_n = (x_{n+1} − x_{n−1}) / (2 dt); the damping is
/// linear in v, so the update stays explicit:
/// x_{n+1} = (2 x_n − (1 − β) x_{n−1} + f(x_n) dt²) / (1 + β), with β = (c/m) dt / 2.
/// For c = 0 this is exactly the undamped formula (β = 0).
pub fn verlet_position(system: &System, x_prev: f64, x: f64, dt: f64) -> f64 {
    let beta = 0.5 * system.damping_rate() * dt;
    // x_{n+1} = (2 x_n − (1 − β) x_{n−1} + f(x_n) dt²) / (1 + β)
    (2.0 * x - (1.0 - beta) * x_prev + system.force_accel(x) * dt * dt) / (1.0 + beta)
}

/// Advances `o` by one step `dt` with `method`.
pub fn step(method: Method, system: &System, o: &mut Oscillator, dt: f64) {
    let (x, v) = (o.x, o.v);
    match method {
        Method::ExplicitEuler => {
            let a = system.accel(x, v);
            // x_{n+1} = x_n + v_n dt
            o.x = x + v * dt;
            // v_{n+1} = v_n + a(x_n, v_n) dt
            o.v = v + a * dt;
        }
        Method::SymplecticEuler => {
            // v_{n+1} = v_n + a(x_n, v_n) dt
            o.v = v + system.accel(x, v) * dt;
            // x_{n+1} = x_n + v_{n+1} dt
            o.x = x + o.v * dt;
        }
        Method::Verlet => {
            if o.verlet_dt != dt {
                o.restart_verlet(system, dt);
            }
            // shift the history: (x_{n−1}, x_n, x_{n+1}) ← (x_n, x_{n+1}, x_{n+2})
            let x_prev = o.x;
            let x_now = o.x_next;
            let x_next = verlet_position(system, x_prev, x_now, dt);
            // v_{n+1} = (x_{n+2} − x_n) / (2 dt)
            o.v = (x_next - x_prev) / (2.0 * dt);
            o.x_prev = x_prev;
            o.x = x_now;
            o.x_next = x_next;
        }
        Method::Rk2 => {
            let h = 0.5 * dt;
            // k1 = (v, a(x, v)); midpoint y + ½ dt k1
            let xm = x + h * v;
            let vm = v + h * system.accel(x, v);
            // y_{n+1} = y_n + dt f(midpoint)
            o.x = x + dt * vm;
            o.v = v + dt * system.accel(xm, vm);
        }
        Method::Rk4 => {
            let h = 0.5 * dt;
            // k1 = f(y_n)
            let (k1x, k1v) = (v, system.accel(x, v));
            // k2 = f(y_n + dt/2 k1)
            let (k2x, k2v) = {
                let (xs, vs) = (x + h * k1x, v + h * k1v);
                (vs, system.accel(xs, vs))
            };
            // k3 = f(y_n + dt/2 k2)
            let (k3x, k3v) = {
                let (xs, vs) = (x + h * k2x, v + h * k2v);
                (vs, system.accel(xs, vs))
            };
            // k4 = f(y_n + dt k3)
            let (k4x, k4v) = {
                let (xs, vs) = (x + dt * k3x, v + dt * k3v);
                (vs, system.accel(xs, vs))
            };
            // y_{n+1} = y_n + dt/6 (k1 + 2 k2 + 2 k3 + k4)
            let s = dt / 6.0;
            o.x = x + s * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            o.v = v + s * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        }
    }
}

/// Largest stable time step (s) of `method` on the *undamped linearised* system
/// x'' = −ω² x (ω from [`System::omega`]; damping ignored), from the amplification factor g of
/// one step (slides 5–6, 13), with z = ω dt:
///
/// - explicit Euler: g = 1 + i z, |g|² = 1 + z² > 1 for every dt > 0: the energy grows by the
///   factor (1 + ω² dt²) each step. Always unstable: `Some(0.0)`.
/// - symplectic Euler and Verlet: trace of the step matrix 2 − z², determinant 1: stable
///   (|g| = 1) iff z ≤ 2, i.e. dt ≤ 2/ω.
/// - RK2 (midpoint): g = 1 − z²/2 + i z, |g|² = 1 + z⁴/4 > 1: weakly unstable for every
///   dt > 0: `Some(0.0)`.
/// - RK4: |g|² = 1 − z⁶/72 + z⁸/576 ≤ 1 iff z² ≤ 8, i.e. dt ≤ 2√2/ω.
///
/// `Some(0.0)` means "unstable for every dt > 0"; `None` means ω is not a finite number > 0
/// (an invalid system), so no limit can be given.
pub fn stability_limit(method: Method, system: &System) -> Option<f64> {
    let w = system.omega();
    if !(w.is_finite() && w > 0.0) {
        return None;
    }
    Some(match method {
        Method::ExplicitEuler | Method::Rk2 => 0.0,
        // dt_max = 2/ω
        Method::SymplecticEuler | Method::Verlet => 2.0 / w,
        // dt_max = 2√2/ω
        Method::Rk4 => 2.0 * f64::sqrt(2.0) / w,
    })
}

/// Complete elliptic integral of the first kind K(k) for modulus 0 ≤ k < 1, by the
/// arithmetic–geometric mean: K = π / (2 AGM(1, k′)), k′ = √(1 − k²).
pub fn elliptic_k(k: f64) -> f64 {
    let kp = f64::sqrt((1.0 - k) * (1.0 + k));
    let (mut a, mut b) = (1.0, kp);
    for _ in 0..64 {
        // a ← (a + b)/2, b ← √(a b)
        let a_next = 0.5 * (a + b);
        b = f64::sqrt(a * b);
        a = a_next;
        if (a - b).abs() <= 1e-16 * a {
            break;
        }
    }
    PI / (2.0 * a)
}

/// Jacobi elliptic functions (sn u, cn u, dn u) for modulus 0 ≤ k < 1, by the descending
/// Landen (AGM) scheme of Abramowitz & Stegun 16.4:
/// a_0 = 1, b_0 = k′, c_0 = k; a_{n} = (a + b)/2, b_n = √(a b), c_n = (a − b)/2 until c_N ≈ 0;
/// φ_N = 2^N a_N u; φ_{n−1} = (φ_n + asin((c_n/a_n) sin φ_n)) / 2; sn = sin φ_0, cn = cos φ_0.
/// dn is taken as √(k′² + k² cn²) (= √(1 − k² sn²) without cancellation).
/// The argument is first reduced modulo the period 4K.
pub fn jacobi_sn_cn_dn(u: f64, k: f64) -> (f64, f64, f64) {
    if k == 0.0 {
        return (libm::sin(u), libm::cos(u), 1.0);
    }
    let kp2 = (1.0 - k) * (1.0 + k);
    // reduce u to [−2K, 2K]: sn and cn have period 4K
    let period = 4.0 * elliptic_k(k);
    let u = u - period * libm::round(u / period);
    const N_MAX: usize = 32;
    let mut a = [0.0f64; N_MAX + 1];
    let mut c = [0.0f64; N_MAX + 1];
    a[0] = 1.0;
    c[0] = k;
    let mut b = f64::sqrt(kp2);
    let mut n = 0;
    while n < N_MAX && c[n].abs() > 1e-17 * a[n] {
        // a_{n+1} = (a_n + b_n)/2, b_{n+1} = √(a_n b_n), c_{n+1} = (a_n − b_n)/2
        a[n + 1] = 0.5 * (a[n] + b);
        c[n + 1] = 0.5 * (a[n] - b);
        b = f64::sqrt(a[n] * b);
        n += 1;
    }
    // φ_N = 2^N a_N u
    let mut phi = a[n] * u * ((1u64 << n) as f64);
    while n > 0 {
        // φ_{n−1} = (φ_n + asin((c_n / a_n) sin φ_n)) / 2
        phi = 0.5 * (phi + libm::asin(c[n] / a[n] * libm::sin(phi)));
        n -= 1;
    }
    let sn = libm::sin(phi);
    let cn = libm::cos(phi);
    // dn = √(k′² + k² cn²)
    let dn = f64::sqrt(kp2 + k * k * cn * cn);
    (sn, cn, dn)
}

/// Exact solution (x(t), v(t)) of `system` started at (x0, v0) at t = 0.
///
/// - Spring, every damping regime, with γ = c/(2m), ω = √(k/m):
///   under-damped (γ < ω): x = e^{−γt} (x0 cos ω_d t + (v0 + γ x0)/ω_d sin ω_d t),
///   ω_d = √(ω² − γ²); critically damped (γ = ω): x = e^{−γt} (x0 + (v0 + γ x0) t);
///   over-damped (γ > ω): the same with cosh/sinh of s t, s = √(γ² − ω²), written with
///   exp/expm1 so that it neither overflows nor cancels.
/// - Undamped pendulum below the separatrix (energy < 2 m g l): with ω = √(g/l) and
///   κ = sin(θ_max/2) from the energy, sin(θ/2) = κ sn(ω t + φ, κ), θ' = 2 κ ω cn(ω t + φ, κ),
///   the phase φ being fixed by sn φ = sin(θ0/2)/κ, cn φ = v0/(2κω), dn φ = cos(θ0/2) and
///   applied through the addition theorems of sn and cn (no inverse elliptic integral needed).
///   Whole turns in θ0 are kept (θ0 = 2π n + θ0′).
///
/// Returns `None` for a damped pendulum and at or above the separatrix (whirling or the
/// unstable equilibrium), where no closed form is given: use [`reference()`] there.
pub fn analytic(system: &System, x0: f64, v0: f64, t: f64) -> Option<(f64, f64)> {
    match *system {
        System::Spring { k, m, c } => Some(spring_exact(k, m, c, x0, v0, t)),
        System::Pendulum { g, l, c, .. } => {
            if c != 0.0 {
                return None;
            }
            pendulum_exact(f64::sqrt(g / l), x0, v0, t)
        }
    }
}

/// Damped spring, closed form in all three regimes (see [`analytic`]).
fn spring_exact(k: f64, m: f64, c: f64, x0: f64, v0: f64, t: f64) -> (f64, f64) {
    let w2 = k / m;
    let gamma = 0.5 * c / m;
    let b = v0 + gamma * x0;
    if gamma * gamma < w2 {
        // under-damped: x = e^{−γt} (x0 cos ω_d t + b/ω_d sin ω_d t)
        let wd = f64::sqrt(w2 - gamma * gamma);
        let e = libm::exp(-gamma * t);
        let (s, co) = (libm::sin(wd * t), libm::cos(wd * t));
        let x = e * (x0 * co + b / wd * s);
        // v = e^{−γt} ((b − γ x0) cos ω_d t − (x0 ω_d + γ b/ω_d) sin ω_d t)
        let v = e * ((b - gamma * x0) * co - (x0 * wd + gamma * b / wd) * s);
        (x, v)
    } else {
        // critically or over-damped: x = e^{−γt} (x0 cosh s t + b sinh(s t)/s)
        let s = f64::sqrt(gamma * gamma - w2);
        // ch = e^{−γt} cosh(s t), sh = e^{−γt} sinh(s t)/s (→ t e^{−γt} when s = 0)
        let e_slow = libm::exp((s - gamma) * t);
        let ch = 0.5 * e_slow * (1.0 + libm::exp(-2.0 * s * t));
        let sh = if s > 0.0 {
            -0.5 * e_slow * libm::expm1(-2.0 * s * t) / s
        } else {
            t * e_slow
        };
        let x = x0 * ch + b * sh;
        // v = dx/dt = (b − γ x0) ch + (s² x0 − γ b) sh
        let v = (b - gamma * x0) * ch + (s * s * x0 - gamma * b) * sh;
        (x, v)
    }
}

/// Undamped pendulum through Jacobi elliptic functions (see [`analytic`]).
fn pendulum_exact(w: f64, x0: f64, v0: f64, t: f64) -> Option<(f64, f64)> {
    // keep whole turns: θ0 = 2π n + θr, θr in [−π, π]
    let turns = libm::round(x0 / (2.0 * PI));
    let xr = x0 - 2.0 * PI * turns;
    let s_half = libm::sin(0.5 * xr);
    let c_half = libm::cos(0.5 * xr);
    // κ² = sin²(θ_max/2) = sin²(θ0/2) + v0²/(4ω²)   (energy conservation)
    let q = v0 / (2.0 * w);
    let k2 = s_half * s_half + q * q;
    if k2 >= 1.0 || k2.is_nan() || c_half <= 0.0 {
        return None;
    }
    if k2 == 0.0 {
        return Some((x0, 0.0));
    }
    let kappa = f64::sqrt(k2);
    // phase: sn φ = sin(θ0/2)/κ, cn φ = v0/(2κω), dn φ = cos(θ0/2)
    let (s0, c0, d0) = (s_half / kappa, q / kappa, c_half);
    let (s, c, d) = jacobi_sn_cn_dn(w * t, kappa);
    // addition theorems: sn(u+φ), cn(u+φ)
    let den = 1.0 - k2 * s * s * s0 * s0;
    let sn = (s * c0 * d0 + s0 * c * d) / den;
    let cn = (c * c0 - s * s0 * d * d0) / den;
    // sin(θ/2) = κ sn, θ' = 2 κ ω cn
    let arg = (kappa * sn).clamp(-1.0, 1.0);
    let x = 2.0 * libm::asin(arg) + 2.0 * PI * turns;
    let v = 2.0 * kappa * w * cn;
    Some((x, v))
}

/// Most RK4 steps [`reference()`] takes before giving up (a guard against a frozen page).
pub const REFERENCE_MAX_STEPS: f64 = 5.0e7;

/// Reference solution where no closed form exists: classical RK4 from (x0, v0) at t = 0 to t,
/// with n = ⌈t/dt_ref⌉ equal steps of t/n (so it lands exactly on t). The UI passes
/// dt_ref = dt/64 (64 RK4 steps per lab step). Errors on a non-finite or negative t, on
/// dt_ref ≤ 0, or when more than [`REFERENCE_MAX_STEPS`] steps would be needed.
pub fn reference(
    system: &System,
    x0: f64,
    v0: f64,
    t: f64,
    dt_ref: f64,
) -> Result<(f64, f64), String> {
    reference_from(system, (0.0, x0, v0), t, dt_ref)
}

/// [`reference()`] continued from a known state: RK4 from (x, v) at time t_from to t ≥ t_from,
/// in ⌈(t − t_from)/dt_ref⌉ equal steps. Same errors as [`reference()`].
pub fn reference_from(
    system: &System,
    (t_from, x, v): (f64, f64, f64),
    t: f64,
    dt_ref: f64,
) -> Result<(f64, f64), String> {
    if !(t.is_finite() && t >= t_from) {
        return Err(format!(
            "reference: t must be a finite number >= {t_from}, got {t}"
        ));
    }
    if !(dt_ref.is_finite() && dt_ref > 0.0) {
        return Err(format!(
            "reference: dt_ref must be a finite number > 0, got {dt_ref}"
        ));
    }
    let n = libm::ceil((t - t_from) / dt_ref);
    if n > REFERENCE_MAX_STEPS {
        return Err(format!(
            "reference: (t - t0)/dt_ref = {n} steps is more than the limit of {REFERENCE_MAX_STEPS}"
        ));
    }
    if n == 0.0 {
        return Ok((x, v));
    }
    let h = (t - t_from) / n;
    let mut o = Oscillator::new(system, x, v, h);
    for _ in 0..(n as u64) {
        step(Method::Rk4, system, &mut o, h);
    }
    Ok((o.x, o.v))
}

/// Runaway threshold of [`IntegratorLab`]: a method is broken once E > `RUNAWAY_FACTOR`·E0 + 1e-12.
pub const RUNAWAY_FACTOR: f64 = 100.0;

/// Number of entries of [`IntegratorLab::state`].
pub const STATE_LEN: usize = 3 * Method::COUNT + 2;

/// The five methods run side by side on one system, from one initial state, with one dt.
///
/// A method is *broken* the first time its new state is non-finite or its energy exceeds
/// 100·E0 + 1e-12 J (runaway). A broken oscillator stops updating: on a non-finite result it
/// keeps the last finite state; on a runaway it keeps the first runaway state (finite).
#[derive(Clone, Debug)]
pub struct IntegratorLab {
    system: System,
    x0: f64,
    v0: f64,
    dt: f64,
    osc: [Oscillator; Method::COUNT],
    t: f64,
    steps: u64,
    e0: f64,
    broken: [Option<(f64, u64)>; Method::COUNT],
    max_drift: [f64; Method::COUNT],
    hash: Fnv64,
    /// The last reference computed by [`IntegratorLab::reference_now`]: (dt_ref, t, x, v).
    reference_cache: Cell<Option<(f64, f64, f64, f64)>>,
}

fn check_finite(name: &str, x: f64) -> Result<(), String> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(format!("{name} must be a finite number, got {x}"))
    }
}

fn check_dt(dt: f64) -> Result<(), String> {
    if dt.is_finite() && dt > 0.0 {
        Ok(())
    } else {
        Err(format!("dt must be a finite number > 0 (s), got {dt}"))
    }
}

impl IntegratorLab {
    /// A lab at t = 0 with every method at (x0, v0), time step `dt` (s).
    pub fn new(system: System, x0: f64, v0: f64, dt: f64) -> Result<Self, String> {
        system.validate()?;
        check_finite("x0", x0)?;
        check_finite("v0", v0)?;
        check_dt(dt)?;
        let o = Oscillator::new(&system, x0, v0, dt);
        let e0 = energy(&system, x0, v0);
        if !e0.is_finite() {
            return Err(format!("initial energy E0 = {e0} is not finite"));
        }
        Ok(IntegratorLab {
            system,
            x0,
            v0,
            dt,
            osc: [o; Method::COUNT],
            t: 0.0,
            steps: 0,
            e0,
            broken: [None; Method::COUNT],
            max_drift: [0.0; Method::COUNT],
            hash: Fnv64::new(),
            reference_cache: Cell::new(None),
        })
    }

    /// Back to t = 0, every method at (x0, v0); clears broken flags, drifts and the trace hash.
    pub fn reset(&mut self) {
        let o = Oscillator::new(&self.system, self.x0, self.v0, self.dt);
        self.osc = [o; Method::COUNT];
        self.t = 0.0;
        self.steps = 0;
        self.e0 = energy(&self.system, self.x0, self.v0);
        self.broken = [None; Method::COUNT];
        self.max_drift = [0.0; Method::COUNT];
        self.hash = Fnv64::new();
    }

    /// Changes the time step (s) from now on; Verlet restarts its history from its current
    /// (x, v) with the new dt.
    pub fn set_dt(&mut self, dt: f64) -> Result<(), String> {
        check_dt(dt)?;
        self.dt = dt;
        for o in &mut self.osc {
            o.restart_verlet(&self.system, dt);
        }
        Ok(())
    }

    /// Advances every unbroken method by `n` steps of dt, checking for breakage and feeding the
    /// trace hash with every method's (x, v) bits after every step.
    pub fn step(&mut self, n: u64) {
        let threshold = RUNAWAY_FACTOR * self.e0 + 1e-12;
        for _ in 0..n {
            let t_new = self.t + self.dt;
            let step_new = self.steps + 1;
            for method in Method::ALL {
                let i = method.index();
                if self.broken[i].is_some() {
                    continue;
                }
                let mut o = self.osc[i];
                step(method, &self.system, &mut o, self.dt);
                let e = energy(&self.system, o.x, o.v);
                if !(o.x.is_finite() && o.v.is_finite() && e.is_finite()) {
                    // keep the last finite state
                    self.broken[i] = Some((t_new, step_new));
                    continue;
                }
                self.osc[i] = o;
                if e > threshold {
                    self.broken[i] = Some((t_new, step_new));
                }
                let d = self.drift_of(e).abs();
                if d > self.max_drift[i] {
                    self.max_drift[i] = d;
                }
            }
            self.t = t_new;
            self.steps = step_new;
            for o in &self.osc {
                self.hash.write_f64(o.x);
                self.hash.write_f64(o.v);
            }
        }
    }

    /// Flat state, [`STATE_LEN`] = 17 entries:
    /// `[x_0..x_4, v_0..v_4, E_0..E_4, t, E0_initial]`, index = method code
    /// (x in m or rad, v in m/s or rad/s, E in J, t in s, E0 the energy at (x0, v0) in J).
    pub fn state(&self) -> Vec<f64> {
        let mut s = Vec::with_capacity(STATE_LEN);
        s.extend(self.osc.iter().map(|o| o.x));
        s.extend(self.osc.iter().map(|o| o.v));
        s.extend(self.osc.iter().map(|o| energy(&self.system, o.x, o.v)));
        s.push(self.t);
        s.push(self.e0);
        s
    }

    /// Sets the state from the layout of [`IntegratorLab::state`]. The energies E_i are
    /// recomputed (their entries are only checked to be finite), E0_initial must be ≥ 0.
    /// Verlet restarts its history from the given (x, v); broken flags and maximum drifts are
    /// cleared; the step count and the trace hash carry on. Errors on a wrong length or any
    /// non-finite entry, leaving the lab unchanged.
    pub fn set_state(&mut self, s: &[f64]) -> Result<(), String> {
        if s.len() != STATE_LEN {
            return Err(format!(
                "integrator state must have {STATE_LEN} entries [x_0..x_4, v_0..v_4, E_0..E_4, t, E0], got {}",
                s.len()
            ));
        }
        if let Some(i) = s.iter().position(|x| !x.is_finite()) {
            return Err(format!(
                "integrator state entry {i} is not finite ({})",
                s[i]
            ));
        }
        let e0 = s[STATE_LEN - 1];
        if e0 < 0.0 {
            return Err(format!("E0_initial must be >= 0, got {e0}"));
        }
        let n = Method::COUNT;
        for i in 0..n {
            self.osc[i] = Oscillator::new(&self.system, s[i], s[n + i], self.dt);
        }
        self.t = s[3 * n];
        self.e0 = e0;
        self.broken = [None; Method::COUNT];
        self.max_drift = [0.0; Method::COUNT];
        Ok(())
    }

    fn drift_of(&self, e: f64) -> f64 {
        if self.e0 > 0.0 {
            (e - self.e0) / self.e0
        } else {
            e - self.e0
        }
    }

    /// The mechanical system.
    pub fn system(&self) -> &System {
        &self.system
    }
    /// Initial position (m or rad).
    pub fn x0(&self) -> f64 {
        self.x0
    }
    /// Initial velocity (m/s or rad/s).
    pub fn v0(&self) -> f64 {
        self.v0
    }
    /// Time step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// Simulated time (s): the sum of the dt of every step taken.
    pub fn t(&self) -> f64 {
        self.t
    }
    /// Steps taken since `new` or `reset`.
    pub fn steps(&self) -> u64 {
        self.steps
    }
    /// Energy E0 (J) the drifts are measured against.
    pub fn initial_energy(&self) -> f64 {
        self.e0
    }
    /// The oscillator of `method`.
    pub fn oscillator(&self, method: Method) -> &Oscillator {
        &self.osc[method.index()]
    }
    /// Current energy (J) of `method`.
    pub fn energy(&self, method: Method) -> f64 {
        let o = &self.osc[method.index()];
        energy(&self.system, o.x, o.v)
    }
    /// Relative energy drift (E − E0)/E0 of `method` now (the absolute E − E0, in J, when
    /// E0 = 0).
    pub fn energy_drift(&self, method: Method) -> f64 {
        self.drift_of(self.energy(method))
    }
    /// Largest |drift| of `method` over the steps taken (see [`IntegratorLab::energy_drift`]).
    pub fn max_energy_drift(&self, method: Method) -> f64 {
        self.max_drift[method.index()]
    }
    /// (t in s, step) at which `method` broke, or `None` while it runs.
    pub fn broken(&self, method: Method) -> Option<(f64, u64)> {
        self.broken[method.index()]
    }
    /// Exact solution from (x0, v0) at the lab's time t (see [`analytic`]); `None` where no
    /// closed form exists.
    pub fn analytic_now(&self) -> Option<(f64, f64)> {
        analytic(&self.system, self.x0, self.v0, self.t)
    }
    /// RK4 reference from (x0, v0) at the lab's time t with step ≤ `dt_ref` (see [`reference()`]).
    /// It continues from the last reference it computed when that one is not later than t and
    /// used the same `dt_ref`, so calling it once per frame costs O(steps since the last call),
    /// not O(t); the step partition then differs from a single [`reference()`] call only at
    /// the level of RK4's error at `dt_ref`.
    pub fn reference_now(&self, dt_ref: f64) -> Result<(f64, f64), String> {
        let from = match self.reference_cache.get() {
            Some((d, t, x, v)) if d == dt_ref && t <= self.t => (t, x, v),
            _ => (0.0, self.x0, self.v0),
        };
        let (x, v) = reference_from(&self.system, from, self.t, dt_ref)?;
        self.reference_cache.set(Some((dt_ref, self.t, x, v)));
        Ok((x, v))
    }
    /// Stability limit of `method` on this system (see [`stability_limit`]).
    pub fn stability_limit(&self, method: Method) -> Option<f64> {
        stability_limit(method, &self.system)
    }
    /// FNV-1a 64 hash of the bits of every method's (x, v) after every step since `new` or
    /// `reset`.
    pub fn trace_hash(&self) -> u64 {
        self.hash.value()
    }
}
