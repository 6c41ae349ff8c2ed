//! The collisions lab: see the chapter's documentation in [`super`].

use crate::common::hash::Fnv64;

/// Number of lanes (particles) of the scene.
pub const LANES: usize = 5;
/// Number of entries of [`CollisionLab::state`].
pub const STATE_LEN: usize = 3 * LANES + 3 * LANES + LANES + 3;
/// x (m) of the three dropped particles (lanes 0, 1, 2).
pub const DROP_X: [f64; 3] = [-1.5, 0.0, 1.5];
/// Start x (m) of the wall lanes.
pub const WALL_START_X: f64 = -3.0;
/// Height y (m) of the wall lanes.
pub const WALL_LANE_Y: f64 = 1.0;
/// z (m) of the wall lanes 3 and 4.
pub const WALL_LANE_Z: [f64; 2] = [2.0, 3.0];
/// x (m) of the left launcher plane of the wall lanes.
pub const LEFT_LAUNCHER_X: f64 = -4.0;
/// Distance (m) from the slab's right face to the right launcher plane.
pub const RIGHT_LAUNCHER_GAP: f64 = 3.0;
/// Most impacts resolved inside one step by the time-of-impact response.
pub const MAX_TOI_HITS: usize = 4;
/// Most plane events resolved inside one step in a wall lane.
pub const MAX_WALL_EVENTS: usize = 8;
/// Runaway: a particle is broken when its speed exceeds this (m/s)...
pub const RUNAWAY_SPEED: f64 = 1e4;
/// ... or |y| exceeds this (m) ...
pub const RUNAWAY_HEIGHT: f64 = 1e4;
/// ... or its energy exceeds `RUNAWAY_ENERGY_FACTOR`·E_ref + 1e-12 J, E_ref being the lane's
/// energy scale (see [`CollisionLab::broken`]); this catches a too stiff penalty contact,
/// which throws the particle up far faster than it fell.
pub const RUNAWAY_ENERGY_FACTOR: f64 = 100.0;
/// Number of parameters of [`CollisionParams`] (the order of [`CollisionParams::NAMES`]).
pub const PARAM_COUNT: usize = 12;

/// Ground contact response of lanes 0–2.
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Response {
    /// Penalty force f = k_pen d n − c_pen v_n while penetrating (depth d = −y > 0).
    /// Nothing sets a restitution: it emerges from k_pen, c_pen and dt. With c_pen = 0 the
    /// contact is a stiff spring and the bounce is nearly elastic (symplectic Euler keeps a
    /// modified energy); c_pen > 0 dissipates. The energy includes the spring's ½ k_pen d².
    Penalty = 0,
    /// After the step, if y < 0: y ← 0 and, when approaching, v_n ← −r v_n, v_t ← (1 − μ) v_t.
    Projection = 1,
    /// Back-track to the exact time of impact inside the step, reflect there with r, and
    /// fly the rest of the step (up to [`MAX_TOI_HITS`] impacts per step).
    TimeOfImpact = 2,
}

impl Response {
    /// snake_case name.
    pub fn name(self) -> &'static str {
        match self {
            Response::Penalty => "penalty",
            Response::Projection => "projection",
            Response::TimeOfImpact => "time_of_impact",
        }
    }
    /// The response with code `code`, or `None`.
    pub fn from_u32(code: u32) -> Option<Response> {
        [
            Response::Penalty,
            Response::Projection,
            Response::TimeOfImpact,
        ]
        .get(code as usize)
        .copied()
    }
}

/// Detection of the thin wall in lanes 3–4.
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Detection {
    /// Only the end-of-step position is tested: strictly inside the slab → pushed out to the
    /// face it came from and reflected with r. Misses the slab when u dt > wall_w.
    Discrete = 0,
    /// The segment p → p + v dt is intersected with the slab faces; the particle is reflected
    /// at the time of impact. Never tunnels.
    Swept = 1,
}

impl Detection {
    /// snake_case name.
    pub fn name(self) -> &'static str {
        match self {
            Detection::Discrete => "discrete",
            Detection::Swept => "swept",
        }
    }
    /// The detection with code `code`, or `None`.
    pub fn from_u32(code: u32) -> Option<Detection> {
        [Detection::Discrete, Detection::Swept]
            .get(code as usize)
            .copied()
    }
}

/// What a lane does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LaneKind {
    /// A particle dropped on the ground, under gravity.
    Ground(Response),
    /// A particle flying at the thin wall, without gravity.
    Wall(Detection),
}

/// The lanes of the scene, by index.
pub const LANE_KINDS: [LaneKind; LANES] = [
    LaneKind::Ground(Response::Penalty),
    LaneKind::Ground(Response::Projection),
    LaneKind::Ground(Response::TimeOfImpact),
    LaneKind::Wall(Detection::Discrete),
    LaneKind::Wall(Detection::Swept),
];

/// Parameters of the collision scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollisionParams {
    /// Gravity g (m/s²) along −y, ≥ 0. Default 9.81.
    pub g: f64,
    /// Time step dt (s), in (0, 1]. Default 1/240.
    pub dt: f64,
    /// Coefficient of restitution r, in [0, 1] (0 = plastic, 1 = elastic), used by the
    /// projection and time-of-impact responses and by the thin wall. Default 0.8.
    pub r: f64,
    /// Penalty stiffness k_pen (N/m), > 0. Default 1e4. Symplectic Euler needs
    /// dt < 2 √(mass/k_pen) or the contact explodes.
    pub k_pen: f64,
    /// Penalty damping c_pen (N·s/m), ≥ 0. Default 0 (nearly elastic).
    pub c_pen: f64,
    /// Friction μ in [0, 1]: the tangential velocity is scaled by (1 − μ) at each impact of
    /// the projection and time-of-impact responses (the penalty lane has none). Default 0.
    pub friction: f64,
    /// Drop height h0 (m) of lanes 0–2, in (0, 1000]. Default 2.
    pub h0: f64,
    /// Particle mass (kg), > 0. Default 1.
    pub mass: f64,
    /// Render radius (m), > 0: drawing only, collisions treat particles as points. Default 0.1.
    pub radius: f64,
    /// x (m) of the thin wall's left face, in (−3, 100] (right of the wall lanes' start).
    /// Default 1.
    pub wall_x: f64,
    /// Thickness w (m) of the thin wall, in (0, 100]. Default 0.05.
    pub wall_w: f64,
    /// Speed u (m/s) of the wall lanes, in [0, 1e4). Default 30, so u dt = 0.125 m > w: the
    /// discrete lane tunnels.
    pub wall_u: f64,
}

impl Default for CollisionParams {
    fn default() -> Self {
        CollisionParams {
            g: 9.81,
            dt: 1.0 / 240.0,
            r: 0.8,
            k_pen: 1e4,
            c_pen: 0.0,
            friction: 0.0,
            h0: 2.0,
            mass: 1.0,
            radius: 0.1,
            wall_x: 1.0,
            wall_w: 0.05,
            wall_u: 30.0,
        }
    }
}

impl CollisionParams {
    /// Parameter names in the order of [`CollisionParams::to_array`] (and of the WASM
    /// constructor).
    pub const NAMES: [&'static str; PARAM_COUNT] = [
        "g", "dt", "r", "k_pen", "c_pen", "friction", "h0", "mass", "radius", "wall_x", "wall_w",
        "wall_u",
    ];

    /// The parameters as an array, in the order of [`CollisionParams::NAMES`].
    pub fn to_array(&self) -> [f64; PARAM_COUNT] {
        [
            self.g,
            self.dt,
            self.r,
            self.k_pen,
            self.c_pen,
            self.friction,
            self.h0,
            self.mass,
            self.radius,
            self.wall_x,
            self.wall_w,
            self.wall_u,
        ]
    }

    /// Parameters from a slice in the order of [`CollisionParams::NAMES`], validated.
    pub fn from_slice(a: &[f64]) -> Result<Self, String> {
        if a.len() != PARAM_COUNT {
            return Err(format!(
                "collision parameters: expected {PARAM_COUNT} values ({}), got {}",
                Self::NAMES.join(", "),
                a.len()
            ));
        }
        let p = CollisionParams {
            g: a[0],
            dt: a[1],
            r: a[2],
            k_pen: a[3],
            c_pen: a[4],
            friction: a[5],
            h0: a[6],
            mass: a[7],
            radius: a[8],
            wall_x: a[9],
            wall_w: a[10],
            wall_u: a[11],
        };
        p.validate()?;
        Ok(p)
    }

    /// Checks every parameter against the ranges documented on the fields.
    pub fn validate(&self) -> Result<(), String> {
        let check = |name: &str, x: f64, ok: bool, range: &str| {
            if x.is_finite() && ok {
                Ok(())
            } else {
                Err(format!("{name} must be {range}, got {x}"))
            }
        };
        check("g", self.g, self.g >= 0.0, "a finite number >= 0 (m/s²)")?;
        check(
            "dt",
            self.dt,
            self.dt > 0.0 && self.dt <= 1.0,
            "in (0, 1] (s)",
        )?;
        check("r", self.r, (0.0..=1.0).contains(&self.r), "in [0, 1]")?;
        check(
            "k_pen",
            self.k_pen,
            self.k_pen > 0.0,
            "a finite number > 0 (N/m)",
        )?;
        check(
            "c_pen",
            self.c_pen,
            self.c_pen >= 0.0,
            "a finite number >= 0 (N·s/m)",
        )?;
        check(
            "friction",
            self.friction,
            (0.0..=1.0).contains(&self.friction),
            "in [0, 1]",
        )?;
        check(
            "h0",
            self.h0,
            self.h0 > 0.0 && self.h0 <= 1000.0,
            "in (0, 1000] (m)",
        )?;
        check(
            "mass",
            self.mass,
            self.mass > 0.0,
            "a finite number > 0 (kg)",
        )?;
        check(
            "radius",
            self.radius,
            self.radius > 0.0,
            "a finite number > 0 (m)",
        )?;
        check(
            "wall_x",
            self.wall_x,
            self.wall_x > WALL_START_X && self.wall_x <= 100.0,
            "in (-3, 100] (m)",
        )?;
        check(
            "wall_w",
            self.wall_w,
            self.wall_w > 0.0 && self.wall_w <= 100.0,
            "in (0, 100] (m)",
        )?;
        check(
            "wall_u",
            self.wall_u,
            self.wall_u >= 0.0 && self.wall_u < RUNAWAY_SPEED,
            "in [0, 10000) (m/s)",
        )?;
        Ok(())
    }

    /// x (m) of the right launcher plane of the wall lanes.
    pub fn right_launcher_x(&self) -> f64 {
        self.wall_x + self.wall_w + RIGHT_LAUNCHER_GAP
    }
}

/// One point particle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Particle {
    /// Position (m).
    pub p: [f64; 3],
    /// Velocity (m/s).
    pub v: [f64; 3],
    /// Whether gravity acts on it (true in lanes 0–2, false in the wall lanes).
    pub gravity: bool,
}

/// Which side of the slab a wall-lane x is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Side {
    Left,
    Inside,
    Right,
}

/// The five-lane collision scene (see the module documentation).
#[derive(Clone, Debug)]
pub struct CollisionLab {
    params: CollisionParams,
    particles: [Particle; LANES],
    t: f64,
    steps: u64,
    tunnel_discrete: u64,
    tunnel_swept: u64,
    /// Lanes 0–2: highest y since the last ground contact.
    arc_max: [f64; 3],
    /// Lanes 0–2: highest y of the last completed arc (between the last two contacts).
    last_arc_max: [Option<f64>; 3],
    /// Lanes 0–2: number of ground contacts.
    contacts: [u64; 3],
    broken: [Option<(f64, u64)>; LANES],
    /// Energy scale (J) of each lane for the runaway test.
    e_ref: [f64; LANES],
    hash: Fnv64,
}

/// First time τ ∈ [0, t_max] at which the ballistic height y + v τ − ½ g τ² reaches 0, for
/// y ≥ 0, written without cancellation.
fn ground_time_of_impact(y: f64, v: f64, g: f64, t_max: f64) -> Option<f64> {
    // roots of −½ g τ² + v τ + y = 0, D = v² + 2 g y
    let sqrt_d = f64::sqrt(v * v + 2.0 * g * y);
    let tau = if v < 0.0 {
        // τ = 2y / (√D − v)  (the stable form of (v + √D)/g when v < 0)
        2.0 * y / (sqrt_d - v)
    } else if g > 0.0 {
        // τ = (v + √D)/g
        (v + sqrt_d) / g
    } else {
        return None;
    };
    if tau <= t_max {
        Some(tau)
    } else {
        None
    }
}

/// max(x, 0), written as a comparison: `f64::max` may return either zero for (−0, +0), which
/// could differ between targets and change a hashed bit.
fn positive_part(x: f64) -> f64 {
    if x > 0.0 {
        x
    } else {
        0.0
    }
}

fn norm(v: &[f64; 3]) -> f64 {
    f64::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
}

impl CollisionLab {
    /// The scene at t = 0 with `params`.
    pub fn new(params: CollisionParams) -> Result<Self, String> {
        params.validate()?;
        let mut lab = CollisionLab {
            params,
            particles: [Particle {
                p: [0.0; 3],
                v: [0.0; 3],
                gravity: false,
            }; LANES],
            t: 0.0,
            steps: 0,
            tunnel_discrete: 0,
            tunnel_swept: 0,
            arc_max: [0.0; 3],
            last_arc_max: [None; 3],
            contacts: [0; 3],
            broken: [None; LANES],
            e_ref: [0.0; LANES],
            hash: Fnv64::new(),
        };
        lab.reset();
        Ok(lab)
    }

    /// Back to t = 0: lanes 0–2 at rest at height h0, lanes 3–4 at x = −3 flying +x at wall_u.
    /// Clears counters, broken flags, rebound records and the trace hash.
    pub fn reset(&mut self) {
        let p = self.params;
        for (i, q) in self.particles.iter_mut().enumerate() {
            *q = match LANE_KINDS[i] {
                LaneKind::Ground(_) => Particle {
                    p: [DROP_X[i], p.h0, 0.0],
                    v: [0.0; 3],
                    gravity: true,
                },
                LaneKind::Wall(_) => Particle {
                    p: [WALL_START_X, WALL_LANE_Y, WALL_LANE_Z[i - 3]],
                    v: [p.wall_u, 0.0, 0.0],
                    gravity: false,
                },
            };
        }
        self.t = 0.0;
        self.steps = 0;
        self.tunnel_discrete = 0;
        self.tunnel_swept = 0;
        self.arc_max = [p.h0; 3];
        self.last_arc_max = [None; 3];
        self.contacts = [0; 3];
        self.broken = [None; LANES];
        self.hash = Fnv64::new();
        self.refresh_energy_scale();
    }

    /// E_ref of each lane: the larger of its energy now and the scene's natural scale,
    /// m g h0 for the ground lanes and ½ m wall_u² for the wall lanes.
    fn refresh_energy_scale(&mut self) {
        let p = self.params;
        for (lane, kind) in LANE_KINDS.iter().enumerate() {
            let scale = match kind {
                LaneKind::Ground(_) => p.mass * p.g * p.h0,
                LaneKind::Wall(_) => 0.5 * p.mass * p.wall_u * p.wall_u,
            };
            self.e_ref[lane] = self.particle_energy(lane, &self.particles[lane]).max(scale);
        }
    }

    /// Replaces the parameters, keeping the particles where they are (a wall particle left
    /// outside the new arena or inside the new slab is moved out at its next step). On error
    /// nothing changes.
    pub fn set_params(&mut self, params: CollisionParams) -> Result<(), String> {
        params.validate()?;
        self.params = params;
        self.refresh_energy_scale();
        Ok(())
    }

    /// The parameters.
    pub fn params(&self) -> &CollisionParams {
        &self.params
    }

    /// Advances the scene by `n` fixed steps of dt.
    pub fn step(&mut self, n: u64) {
        for _ in 0..n {
            self.step_once();
        }
    }

    fn step_once(&mut self) {
        let t_new = self.t + self.params.dt;
        let step_new = self.steps + 1;
        for (lane, &kind) in LANE_KINDS.iter().enumerate() {
            if self.broken[lane].is_some() {
                continue;
            }
            let mut q = self.particles[lane];
            let mut contact = false;
            let mut tunnelled = false;
            match kind {
                LaneKind::Ground(Response::Penalty) => contact = self.step_penalty(&mut q),
                LaneKind::Ground(Response::Projection) => contact = self.step_projection(&mut q),
                LaneKind::Ground(Response::TimeOfImpact) => contact = self.step_toi(&mut q),
                LaneKind::Wall(d) => tunnelled = self.step_wall(&mut q, d),
            }
            let e = self.particle_energy(lane, &q);
            let finite = q.p.iter().chain(q.v.iter()).all(|x| x.is_finite()) && e.is_finite();
            if !finite {
                // keep the last finite state
                self.broken[lane] = Some((t_new, step_new));
                continue;
            }
            if norm(&q.v) > RUNAWAY_SPEED
                || q.p[1].abs() > RUNAWAY_HEIGHT
                || e > RUNAWAY_ENERGY_FACTOR * self.e_ref[lane] + 1e-12
            {
                self.broken[lane] = Some((t_new, step_new));
            }
            self.particles[lane] = q;
            if lane < 3 {
                let y = q.p[1];
                if contact {
                    self.contacts[lane] += 1;
                    self.last_arc_max[lane] = Some(self.arc_max[lane]);
                    self.arc_max[lane] = y;
                } else if y > self.arc_max[lane] {
                    self.arc_max[lane] = y;
                }
            }
            if tunnelled {
                match kind {
                    LaneKind::Wall(Detection::Discrete) => self.tunnel_discrete += 1,
                    _ => self.tunnel_swept += 1,
                }
            }
        }
        self.t = t_new;
        self.steps = step_new;
        for q in &self.particles {
            for &x in q.p.iter().chain(q.v.iter()) {
                self.hash.write_f64(x);
            }
        }
    }

    /// Lane 0: symplectic Euler with the penalty force. Returns true when a penetration starts.
    fn step_penalty(&self, q: &mut Particle) -> bool {
        let p = &self.params;
        let was_in = q.p[1] < 0.0;
        // penetration depth d = max(0, −y) along the normal n = +y
        let d = positive_part(-q.p[1]);
        // f_n = k_pen d − c_pen v_n while penetrating
        let f_n = if d > 0.0 {
            p.k_pen * d - p.c_pen * q.v[1]
        } else {
            0.0
        };
        // v += (f/m − g) dt
        q.v[1] += (f_n / p.mass - p.g) * p.dt;
        // x += v dt
        for i in 0..3 {
            q.p[i] += q.v[i] * p.dt;
        }
        !was_in && q.p[1] < 0.0
    }

    /// Lane 1: symplectic Euler, then projection onto y ≥ 0 with restitution. Returns true
    /// when it projected.
    fn step_projection(&self, q: &mut Particle) -> bool {
        let p = &self.params;
        // v += −g dt;  x += v dt
        q.v[1] -= p.g * p.dt;
        for i in 0..3 {
            q.p[i] += q.v[i] * p.dt;
        }
        if q.p[1] < 0.0 {
            // y ← 0
            q.p[1] = 0.0;
            if q.v[1] < 0.0 {
                // v_n ← −r v_n,  v_t ← (1 − μ) v_t
                q.v[1] *= -p.r;
                q.v[0] *= 1.0 - p.friction;
                q.v[2] *= 1.0 - p.friction;
            }
            return true;
        }
        false
    }

    /// Lane 2: exact ballistic flight, y ← y + v τ − ½ g τ², v ← v − g τ (exact under
    /// constant gravity, which is what makes the back-tracking exact), with every impact of
    /// the step found at its exact time τ and reflected there. Below an outgoing speed of
    /// g·dt (a hop shorter than two steps) the particle comes to rest on the ground.
    /// Returns true when it hit the ground in this step.
    fn step_toi(&self, q: &mut Particle) -> bool {
        let p = &self.params;
        let v_rest = p.g * p.dt;
        let mut rem = p.dt;
        let mut hit = false;
        if q.p[1] < 0.0 {
            q.p[1] = 0.0;
        }
        // horizontal motion over a time h (no horizontal force)
        let fly_xz = |q: &mut Particle, h: f64| {
            q.p[0] += q.v[0] * h;
            q.p[2] += q.v[2] * h;
        };
        for n_hits in 0..=MAX_TOI_HITS {
            if q.p[1] <= 0.0 && q.v[1] <= 0.0 && q.v[1] > -v_rest {
                // resting contact: the normal force cancels gravity
                q.p[1] = 0.0;
                q.v[1] = 0.0;
                fly_xz(q, rem);
                break;
            }
            match ground_time_of_impact(q.p[1], q.v[1], p.g, rem) {
                None => {
                    // free flight to the end of the step: y += v h − ½ g h², v −= g h
                    let h = rem;
                    q.p[1] = positive_part(q.p[1] + q.v[1] * h - 0.5 * p.g * h * h);
                    q.v[1] -= p.g * h;
                    fly_xz(q, h);
                    break;
                }
                Some(tau) => {
                    hit = true;
                    fly_xz(q, tau);
                    rem -= tau;
                    q.p[1] = 0.0;
                    if n_hits == MAX_TOI_HITS {
                        // too many impacts in one step: rest on the ground
                        q.v[1] = 0.0;
                        fly_xz(q, rem);
                        break;
                    }
                    // velocity at impact v − g τ, reflected: v_n ← −r v_n, v_t ← (1 − μ) v_t
                    let v_hit = q.v[1] - p.g * tau;
                    q.v[1] = -p.r * v_hit;
                    q.v[0] *= 1.0 - p.friction;
                    q.v[2] *= 1.0 - p.friction;
                    if q.v[1] < v_rest {
                        q.v[1] = 0.0;
                    }
                }
            }
        }
        hit
    }

    fn side(&self, x: f64) -> Side {
        let (xw, xe) = (self.params.wall_x, self.params.wall_x + self.params.wall_w);
        if x <= xw {
            Side::Left
        } else if x >= xe {
            Side::Right
        } else {
            Side::Inside
        }
    }

    /// Lanes 3–4: straight flight between the launchers, with the slab detected `detection`.
    /// Returns true when the particle crossed the slab inside the step (tunnelling).
    fn step_wall(&self, q: &mut Particle, detection: Detection) -> bool {
        let p = &self.params;
        let (xw, xe) = (p.wall_x, p.wall_x + p.wall_w);
        let (xl, xr) = (LEFT_LAUNCHER_X, p.right_launcher_x());
        // keep the particle inside the arena (after a change of parameters or set_state)
        if q.p[0] < xl {
            q.p[0] = xl;
            q.v[0] = p.wall_u;
        } else if q.p[0] > xr {
            q.p[0] = xr;
            q.v[0] = -p.wall_u;
        }
        let start = self.side(q.p[0]);
        if start == Side::Inside {
            // started inside the slab: push out through the nearest face
            let left = q.p[0] - xw < xe - q.p[0];
            self.push_out(q, left);
        }
        let start = self.side(q.p[0]);
        if q.gravity {
            q.v[1] -= p.g * p.dt;
        }
        let mut rem = p.dt;
        for _ in 0..MAX_WALL_EVENTS {
            let (x, vx) = (q.p[0], q.v[0]);
            // segment x → x + vx rem
            let x_end = x + vx * rem;
            // earliest plane crossed: (plane x, new vx)
            let mut event: Option<(f64, f64)> = None;
            let mut tau_min = f64::INFINITY;
            let mut consider = |plane: f64, crossed: bool, vx_new: f64| {
                if crossed {
                    let tau = (plane - x) / vx;
                    if tau < tau_min {
                        tau_min = tau;
                        event = Some((plane, vx_new));
                    }
                }
            };
            consider(xl, vx < 0.0 && x >= xl && x_end < xl, p.wall_u);
            consider(xr, vx > 0.0 && x <= xr && x_end > xr, -p.wall_u);
            if detection == Detection::Swept {
                // reflection at the face: vx ← −r vx
                consider(xw, vx > 0.0 && x <= xw && x_end > xw, -p.r * vx);
                consider(xe, vx < 0.0 && x >= xe && x_end < xe, -p.r * vx);
            }
            match event {
                None => {
                    for i in 0..3 {
                        q.p[i] += q.v[i] * rem;
                    }
                    break;
                }
                Some((plane, vx_new)) => {
                    // advance to the time of impact τ, respond there
                    q.p[1] += q.v[1] * tau_min;
                    q.p[2] += q.v[2] * tau_min;
                    q.p[0] = plane;
                    q.v[0] = vx_new;
                    rem -= tau_min;
                }
            }
        }
        if detection == Detection::Discrete && self.side(q.p[0]) == Side::Inside {
            // the end-of-step position penetrates: push out on the side it came from
            let left = match start {
                Side::Left => true,
                Side::Right => false,
                Side::Inside => q.p[0] - xw < xe - q.p[0],
            };
            self.push_out(q, left);
        }
        let end = self.side(q.p[0]);
        matches!(
            (start, end),
            (Side::Left, Side::Right) | (Side::Right, Side::Left)
        )
    }

    /// Moves a wall particle out of the slab through its left (or right) face. If it moves
    /// into the slab it is reflected with r, and its penetration depth d is mirrored too:
    /// x ← face ∓ r d (where an exact bounce at the face would have put it by the end of the
    /// step); otherwise (it started inside, after `set_state`) it is put on the face.
    fn push_out(&self, q: &mut Particle, left: bool) {
        let p = &self.params;
        let (face, into) = if left {
            (p.wall_x, q.v[0] > 0.0)
        } else {
            (p.wall_x + p.wall_w, q.v[0] < 0.0)
        };
        if into {
            // x ← face − r (x − face),  v_x ← −r v_x
            q.p[0] = face - p.r * (q.p[0] - face);
            q.v[0] *= -p.r;
        } else {
            q.p[0] = face;
        }
    }

    fn particle_energy(&self, lane: usize, q: &Particle) -> f64 {
        let p = &self.params;
        let v2 = q.v[0] * q.v[0] + q.v[1] * q.v[1] + q.v[2] * q.v[2];
        // E = ½ m |v|² + m g y
        let mut e = 0.5 * p.mass * v2;
        if q.gravity {
            e += p.mass * p.g * q.p[1];
        }
        if LANE_KINDS[lane] == LaneKind::Ground(Response::Penalty) {
            // + ½ k_pen d²
            let d = positive_part(-q.p[1]);
            e += 0.5 * p.k_pen * d * d;
        }
        e
    }

    /// Energy (J) of the particle of `lane` (see [`CollisionLab::state`]), or `None` for a
    /// lane ≥ 5.
    pub fn energy(&self, lane: usize) -> Option<f64> {
        self.particles
            .get(lane)
            .map(|q| self.particle_energy(lane, q))
    }

    /// Flat state, [`STATE_LEN`] = 38 entries:
    /// `[px0, py0, pz0, …, px4, py4, pz4` (15, m)`, vx0, vy0, vz0, …, vz4` (15, m/s)`,
    /// E0 … E4` (5, J: ½ m |v|² + m g y with gravity, + ½ k_pen d² in the penalty lane)`,
    /// t` (s)`, tunnel_count_discrete, tunnel_count_swept]`.
    pub fn state(&self) -> Vec<f64> {
        let mut s = Vec::with_capacity(STATE_LEN);
        for q in &self.particles {
            s.extend_from_slice(&q.p);
        }
        for q in &self.particles {
            s.extend_from_slice(&q.v);
        }
        for lane in 0..LANES {
            s.push(self.particle_energy(lane, &self.particles[lane]));
        }
        s.push(self.t);
        s.push(self.tunnel_discrete as f64);
        s.push(self.tunnel_swept as f64);
        s
    }

    /// Sets the state from the layout of [`CollisionLab::state`]; the energies are recomputed
    /// (their entries are only checked to be finite), the tunnel counts must be whole numbers
    /// ≥ 0. Clears broken flags and renews the runaway energy scale; each ground lane's
    /// current arc starts at its new height. On
    /// error (wrong length, non-finite entry, bad count) nothing changes.
    pub fn set_state(&mut self, s: &[f64]) -> Result<(), String> {
        if s.len() != STATE_LEN {
            return Err(format!(
                "collision state must have {STATE_LEN} entries [p (15), v (15), E (5), t, tunnel_count_discrete, tunnel_count_swept], got {}",
                s.len()
            ));
        }
        if let Some(i) = s.iter().position(|x| !x.is_finite()) {
            return Err(format!(
                "collision state entry {i} is not finite ({})",
                s[i]
            ));
        }
        for (i, &c) in s[STATE_LEN - 2..].iter().enumerate() {
            if c < 0.0 || c != libm::floor(c) || c > 9.0e15 {
                return Err(format!(
                    "collision state entry {} (a tunnel count) must be a whole number >= 0, got {c}",
                    STATE_LEN - 2 + i
                ));
            }
        }
        for (lane, q) in self.particles.iter_mut().enumerate() {
            q.p.copy_from_slice(&s[3 * lane..3 * lane + 3]);
            q.v.copy_from_slice(&s[15 + 3 * lane..15 + 3 * lane + 3]);
        }
        self.t = s[35];
        self.tunnel_discrete = s[36] as u64;
        self.tunnel_swept = s[37] as u64;
        for lane in 0..3 {
            self.arc_max[lane] = self.particles[lane].p[1];
        }
        self.broken = [None; LANES];
        self.refresh_energy_scale();
        Ok(())
    }

    /// Holds the particle of ground lane `lane` (0, 1 or 2) at `p` (y clamped to ≥ 0), at rest,
    /// as the mouse does while it drags it. Only that lane changes: its arc restarts from the
    /// new height and its broken flag and energy scale are renewed; the other lanes, the time
    /// and the tunnel counts are untouched.
    pub fn hold(&mut self, lane: usize, p: [f64; 3]) -> Result<(), String> {
        if lane >= 3 {
            return Err(format!(
                "hold: lane must be 0, 1 or 2 (the ground lanes), got {lane}"
            ));
        }
        if let Some(c) = p.iter().position(|x| !x.is_finite()) {
            return Err(format!("hold: coordinate {c} is not finite ({})", p[c]));
        }
        let q = &mut self.particles[lane];
        q.p = [p[0], p[1].max(0.0), p[2]];
        q.v = [0.0; 3];
        self.arc_max[lane] = q.p[1];
        self.last_arc_max[lane] = None;
        self.broken[lane] = None;
        let scale = self.params.mass * self.params.g * self.params.h0;
        self.e_ref[lane] = self.particle_energy(lane, &self.particles[lane]).max(scale);
        Ok(())
    }

    /// The particle of `lane`, or `None` for a lane ≥ 5.
    pub fn particle(&self, lane: usize) -> Option<&Particle> {
        self.particles.get(lane)
    }
    /// Simulated time (s).
    pub fn t(&self) -> f64 {
        self.t
    }
    /// Steps taken since `new` or `reset`.
    pub fn steps(&self) -> u64 {
        self.steps
    }
    /// Times a discrete-detection particle crossed the slab inside one step.
    pub fn tunnel_count_discrete(&self) -> u64 {
        self.tunnel_discrete
    }
    /// Times a swept-detection particle crossed the slab inside one step (0 unless broken).
    pub fn tunnel_count_swept(&self) -> u64 {
        self.tunnel_swept
    }
    /// Ground lanes 0–2: highest y (m) since the last ground contact (the rebound so far;
    /// h0 before the first contact). `None` for the wall lanes.
    pub fn max_rebound(&self, lane: usize) -> Option<f64> {
        self.arc_max.get(lane).copied()
    }
    /// Ground lanes 0–2: highest y (m) of the last completed arc, between the last two
    /// contacts (the first value, after one contact, is the drop height). `None` before the
    /// first contact and for the wall lanes.
    pub fn last_rebound(&self, lane: usize) -> Option<f64> {
        self.last_arc_max.get(lane).copied().flatten()
    }
    /// Ground lanes 0–2: number of ground contacts (penalty: penetrations started; projection:
    /// steps that projected; time of impact: steps with an impact). `None` for the wall lanes.
    pub fn contacts(&self, lane: usize) -> Option<u64> {
        self.contacts.get(lane).copied()
    }
    /// (t in s, step) at which `lane` broke, `None` while it runs or for a lane ≥ 5. A lane
    /// breaks when its state is non-finite (it keeps its last finite state) or runs away:
    /// |v| > 1e4 m/s, |y| > 1e4 m, or E > 100 E_ref + 1e-12 J, where E_ref is the larger of
    /// the lane's energy at the last reset / set_state / set_params and its natural scale
    /// (m g h0 for lanes 0–2, ½ m wall_u² for lanes 3–4). A broken particle is frozen.
    pub fn broken(&self, lane: usize) -> Option<(f64, u64)> {
        self.broken.get(lane).copied().flatten()
    }
    /// FNV-1a 64 hash of the bits of every particle's position and velocity after every step
    /// since `new` or `reset`.
    pub fn trace_hash(&self) -> u64 {
        self.hash.value()
    }
}
