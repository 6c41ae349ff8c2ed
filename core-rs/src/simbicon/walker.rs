//! The SIMBICON controller on the planar biped, stepped in reduced coordinates by the planar
//! articulated-body algorithm ([`super::planar`]: 3-D planar spatial vectors, the bodies'
//! inertias computed once) with symplectic Euler. The planar ABA gives the q̈ of the
//! articulated chapter's 6-D ABA ([`crate::articulated::dynamics::aba`], to 1e-10 relative in
//! the tests) about three times faster per step, the whole step included.
//!
//! One step of `h` seconds:
//! 1. planar kinematics ([`biped::kinematics_sc`], from one `sincos` per joint angle that the
//!    ABA reuses) and the ground's penalty forces on the four
//!    sole corners (normal spring–damper, clamped at zero pull; tangential spring–damper
//!    anchored where the corner touched down, its force capped at μ·N by sliding the anchor:
//!    a regularised Coulomb friction that sticks below the cone and slides on it);
//! 2. the FSM: a timed state ends when it has lasted its dt (counted in whole steps, so it
//!    lasts exactly dt when dt is a multiple of h), an "fc" state when a corner of the swing
//!    foot is in contact; a fall ends the run (hip below [`Config::fall_height`] above the
//!    ground, or the trunk beyond [`Config::fall_angle`] from upright);
//! 3. the control: PD on every joint (`τ = kp (θd − θ) − kd θ̇`), the torso and the swing
//!    hip in the world frame, the swing hip's target with the balance feedback
//!    θd = θd0 + cd·d + cv·v (d: stance ankle → centre of mass, horizontally; v: the centre of
//!    mass's horizontal velocity), the stance hip by τ_stance = −τ_torso − τ_swing, every
//!    torque clamped to ±[`Config::torque_limit`];
//! 4. the planar ABA, then `q̇ += h q̈; q += h q̇`; a non-finite or runaway state stops the run.

use crate::articulated::model::Model;
use crate::common::hash::Fnv64;

use super::biped::{self, kinematics, leg, Kin, NQ, TRUNK, X, Y};
use super::gaits::{Duration, Gait, Row, MAX_ROWS};
use super::planar::{Force, PlanarModel, PlanarWorkspace};

/// The ground's penalty contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ground {
    /// Normal (and tangential) stiffness (N/m).
    pub stiffness: f64,
    /// Normal (and tangential) damping (N·s/m).
    pub damping: f64,
    /// Coulomb friction μ.
    pub friction: f64,
}

/// The terrain: a slope, and a step down ahead.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Terrain {
    /// Slope (rad), positive uphill in the walking direction, from `slope_x` on (flat before,
    /// so that the biped starts on level ground and walks onto the slope).
    pub slope: f64,
    /// Where the slope begins (m, along x from the start).
    pub slope_x: f64,
    /// Height of a downward step (m, ≥ 0; 0: none).
    pub step_height: f64,
    /// Where the step is (m, along x from the start).
    pub step_x: f64,
}

impl Terrain {
    /// Ground height at `x` (m).
    pub fn height(&self, x: f64) -> f64 {
        self.height_tan(x, libm::tan(self.slope))
    }
    /// [`Terrain::height`] with `tan` = tan(slope), computed once a step.
    fn height_tan(&self, x: f64, tan: f64) -> f64 {
        let drop = if self.step_height > 0.0 && x >= self.step_x {
            self.step_height
        } else {
            0.0
        };
        (x - self.slope_x).max(0.0) * tan - drop
    }
    /// tan, sin and cos of the slope.
    fn trig(&self) -> [f64; 3] {
        let (s, c) = libm::sincos(self.slope);
        [libm::tan(self.slope), s, c]
    }
    /// The ground's inclination at `x` (rad).
    pub fn angle(&self, x: f64) -> f64 {
        if x >= self.slope_x {
            self.slope
        } else {
            0.0
        }
    }
}

/// A horizontal push on the trunk's centre of mass.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Push {
    /// Start (s).
    pub time: f64,
    /// Force (N), positive in the walking direction.
    pub force: f64,
    /// Duration (s).
    pub duration: f64,
}

/// The paper's 2D push protocol: 10 pushes on the trunk, 5 s apart from t = 5 s, 0.1 s each,
/// of `force` newtons (the paper: 600 N forward, 500 N backward).
pub fn paper_pushes(force: f64) -> Vec<Push> {
    (1..=10)
        .map(|i| Push {
            time: 5.0 * i as f64,
            force,
            duration: 0.1,
        })
        .collect()
}

/// Everything a run depends on.
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    /// The gait's name (the rows may have been edited since).
    pub gait: String,
    /// The FSM's rows (the first `n_rows` are used): state k and k + N share row k.
    pub rows: [Row; MAX_ROWS],
    pub n_rows: usize,
    /// Each row's duration when timed: what a contact-ended row returns to when it is timed
    /// again (its `s{k}_dt`, kept while `s{k}_fc` is on).
    pub timed_dt: [f64; MAX_ROWS],
    /// PD gains at every joint (N·m/rad, N·m·s/rad).
    pub kp: f64,
    pub kd: f64,
    /// |τ| ≤ this at every joint (N·m).
    pub torque_limit: f64,
    pub ground: Ground,
    pub terrain: Terrain,
    /// Time step (s).
    pub dt: f64,
    pub gravity: f64,
    /// Ablation: off sets cd = cv = 0 in every state.
    pub balance_feedback: bool,
    /// Ablation: off measures the swing hip relative to the trunk and the torso relative to
    /// the stance thigh (their parents on the kinematic path to the ground) instead of the world.
    pub world_frame: bool,
    /// Ablation: off drives the stance hip by a plain PD towards the hip angle that would put
    /// the trunk at its target, instead of τ_stance = −τ_torso − τ_swing.
    pub stance_hip_rule: bool,
    pub pushes: Vec<Push>,
    /// A fall: the hip lower than this above the ground (m)…
    pub fall_height: f64,
    /// …or the trunk further than this from upright (rad).
    pub fall_angle: f64,
    /// Initial forward speed of the whole body (m/s).
    pub initial_speed: f64,
}

impl Config {
    /// The paper's settings (§7) with gait `g`.
    pub fn paper(g: &Gait) -> Config {
        let mut rows = [g.rows[0]; MAX_ROWS];
        rows[..g.rows.len()].copy_from_slice(g.rows);
        let timed_dt = rows.map(|r| match r.dt {
            Duration::Timed(t) => t,
            Duration::FootContact => 0.0,
        });
        Config {
            gait: g.name.to_string(),
            rows,
            n_rows: g.rows.len(),
            timed_dt,
            kp: 300.0,
            kd: 30.0,
            torque_limit: 1000.0,
            ground: Ground {
                stiffness: 1e5,
                damping: 6000.0,
                friction: 0.65,
            },
            terrain: Terrain {
                slope: 0.0,
                slope_x: 1.0,
                step_height: 0.0,
                step_x: 3.0,
            },
            dt: 1e-4,
            gravity: 9.81,
            balance_feedback: true,
            world_frame: true,
            stance_hip_rule: true,
            pushes: Vec::new(),
            fall_height: 0.5,
            fall_angle: 1.4,
            initial_speed: 0.0,
        }
    }
    /// The number of FSM states (2 N).
    pub fn n_states(&self) -> usize {
        2 * self.n_rows
    }
}

/// What ended a state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cause {
    /// The start of the run.
    Start,
    /// The state's dt ran out.
    Timer,
    /// The swing foot touched the ground.
    Contact,
}

impl Cause {
    pub fn name(self) -> &'static str {
        match self {
            Cause::Start => "start",
            Cause::Timer => "timer",
            Cause::Contact => "contact",
        }
    }
}

/// Entry into a state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transition {
    pub time: f64,
    /// The simulation step at which the state began.
    pub step: u64,
    pub state: usize,
    pub cause: Cause,
}

/// A fall.
#[derive(Clone, Debug, PartialEq)]
pub struct Fall {
    pub time: f64,
    pub state: usize,
    pub reason: String,
    /// The push under way or within the last 4 s, if any (index into `pushes`).
    pub push: Option<usize>,
}

/// A new stance foot (a step), or the first stance foot at time 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Footfall {
    pub time: f64,
    /// 0: leg A, 1: leg B.
    pub leg: usize,
    /// The stance ankle's x when the stance began (m).
    pub ankle_x: f64,
}

/// The controller's read-outs of the last step (for the page's ghost limbs, arrows and bars).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Control {
    /// Stance leg (0: A, 1: B).
    pub stance: usize,
    /// d and v of the balance feedback (m, m/s).
    pub d: f64,
    pub v: f64,
    /// Targets: torso (world), swing hip θd with feedback (world, or relative to the trunk with
    /// `world_frame` off), swing knee, swing ankle, stance knee, stance ankle.
    pub targets: [f64; 6],
    /// τ_torso (N·m): the torque the hips apply to the trunk.
    pub torso: f64,
    /// Joint torques after the limit, in coordinate order hip, knee, ankle of A then B.
    pub tau: [f64; 6],
}

/// The biped, its controller and the run's record.
#[derive(Clone, Debug)]
pub struct Walker {
    pub config: Config,
    pub model: Model,
    /// `model` as the planar ABA reads it.
    pub planar: PlanarModel,
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    ws: PlanarWorkspace,
    qdd: Vec<f64>,
    tau: Vec<f64>,
    fext: Vec<Force>,
    /// Tangential anchor of each sole corner in contact (per leg, heel then toe).
    anchor: [[Option<[f64; 2]>; 2]; 2],
    /// Simulation steps taken.
    pub steps: u64,
    pub state: usize,
    steps_in_state: u64,
    /// Whether a corner of each foot touched the ground at the last step.
    pub contact: [bool; 2],
    pub kin: Kin,
    pub control: Control,
    pub transitions: Vec<Transition>,
    pub footfalls: Vec<Footfall>,
    /// The largest |τ| of each joint so far (N·m), coordinate order.
    pub max_torque: [f64; 6],
    pub fall: Option<Fall>,
    /// Why the run stopped, if not by a fall (non-finite or runaway state).
    pub stopped: Option<String>,
    pub hash: Fnv64,
    /// The centre of mass's x at the start (m).
    pub com_x0: f64,
}

/// The largest |q̇| (m/s or rad/s) before a run is stopped as a runaway.
pub const RUNAWAY: f64 = 1e3;

impl Walker {
    /// The biped standing, both feet flat on the ground at x = 0 (the ankles at the origin),
    /// in state 0 (leg A in stance).
    pub fn new(config: Config) -> Walker {
        let model = biped::model(config.gravity);
        let mut q = vec![0.0; NQ];
        let mut qd = vec![0.0; NQ];
        q[Y] = config.terrain.height(0.0)
            + biped::THIGH_LENGTH
            + biped::SHANK_LENGTH
            + biped::FOOT_HEIGHT;
        qd[X] = config.initial_speed;
        let planar = PlanarModel::from_model(&model).expect("the biped is planar");
        let ws = PlanarWorkspace::new(&planar);
        let kin = kinematics(&q, &qd);
        let n = model.bodies.len();
        let mut w = Walker {
            model,
            planar,
            q,
            qd,
            ws,
            qdd: vec![0.0; NQ],
            tau: vec![0.0; NQ],
            fext: vec![Force::ZERO; n],
            anchor: [[None; 2]; 2],
            steps: 0,
            state: 0,
            steps_in_state: 0,
            contact: [false; 2],
            kin,
            control: Control::default(),
            transitions: vec![Transition {
                time: 0.0,
                step: 0,
                state: 0,
                cause: Cause::Start,
            }],
            footfalls: vec![],
            max_torque: [0.0; 6],
            fall: None,
            stopped: None,
            hash: Fnv64::new(),
            com_x0: kin.com[0],
            config,
        };
        w.footfalls.push(Footfall {
            time: 0.0,
            leg: 0,
            ankle_x: kin.ankle[0][0],
        });
        w
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.config.dt
    }

    /// Whether the run has ended (a fall or a stop).
    pub fn ended(&self) -> bool {
        self.fall.is_some() || self.stopped.is_some()
    }

    /// The row and the stance leg of FSM state `s`.
    pub fn row_of(&self, s: usize) -> (&Row, usize) {
        let n = self.config.n_rows;
        (&self.config.rows[s % n], s / n)
    }

    /// Ground forces on the soles into `fext` (foot bodies) and the contact flags; `trig`:
    /// [`Terrain::trig`].
    fn contacts(&mut self, trig: [f64; 3]) {
        let g = self.config.ground;
        let t = &self.config.terrain;
        for l in 0..2 {
            let mut f_lin = [0.0; 2];
            let mut m = 0.0;
            let mut touching = false;
            let ankle = self.kin.ankle[l];
            for c in 0..2 {
                let p = self.kin.sole[l][c];
                let v = self.kin.sole_v[l][c];
                let (sa, ca) = if t.angle(p[0]) == 0.0 {
                    (0.0, 1.0)
                } else {
                    (trig[1], trig[2])
                };
                let (n, tg) = ([-sa, ca], [ca, sa]);
                let depth = (t.height_tan(p[0], trig[0]) - p[1]) * ca;
                if depth <= 0.0 {
                    self.anchor[l][c] = None;
                    continue;
                }
                touching = true;
                let vn = v[0] * n[0] + v[1] * n[1];
                let vt = v[0] * tg[0] + v[1] * tg[1];
                let fnorm = (g.stiffness * depth - g.damping * vn).max(0.0);
                let a = *self.anchor[l][c].get_or_insert(p);
                let s = (p[0] - a[0]) * tg[0] + (p[1] - a[1]) * tg[1];
                let mut ft = -g.stiffness * s - g.damping * vt;
                let cap = g.friction * fnorm;
                if ft.abs() > cap {
                    ft = cap.copysign(ft);
                    // slide: the anchor where the spring alone gives the capped force
                    let back = ft / g.stiffness;
                    self.anchor[l][c] = Some([p[0] + back * tg[0], p[1] + back * tg[1]]);
                }
                let f = [fnorm * n[0] + ft * tg[0], fnorm * n[1] + ft * tg[1]];
                f_lin[0] += f[0];
                f_lin[1] += f[1];
                m += (p[0] - ankle[0]) * f[1] - (p[1] - ankle[1]) * f[0];
            }
            self.contact[l] = touching;
            // world force → foot coordinates (rotation by the foot's angle), moment about the ankle
            let [s3, c3] = self.kin.foot_sc[l];
            self.fext[biped::thigh_body(l) + 2] = Force {
                n: m,
                x: f_lin[0] * c3 + f_lin[1] * s3,
                y: -f_lin[0] * s3 + f_lin[1] * c3,
            };
        }
    }

    /// The push under way at `t` (N, 0: none).
    pub fn push_at(&self, t: f64) -> f64 {
        self.config
            .pushes
            .iter()
            .filter(|p| t >= p.time && t < p.time + p.duration)
            .map(|p| p.force)
            .sum()
    }

    fn enter(&mut self, state: usize, cause: Cause) {
        let (_, old_stance) = self.row_of(self.state);
        self.state = state;
        self.steps_in_state = 0;
        self.transitions.push(Transition {
            time: self.time(),
            step: self.steps,
            state,
            cause,
        });
        let (_, stance) = self.row_of(state);
        if stance != old_stance {
            self.footfalls.push(Footfall {
                time: self.time(),
                leg: stance,
                ankle_x: self.kin.ankle[stance][0],
            });
        }
    }

    /// The FSM's transitions at the start of a step (a state of dt 0 is passed through).
    fn fsm(&mut self) {
        let n = self.config.n_states();
        for _ in 0..=n {
            let (row, stance) = self.row_of(self.state);
            let next = (self.state + 1) % n;
            match row.dt {
                Duration::Timed(dt) => {
                    let steps = (dt / self.config.dt).round().max(0.0) as u64;
                    if self.steps_in_state >= steps {
                        self.enter(next, Cause::Timer);
                        continue;
                    }
                }
                Duration::FootContact => {
                    if self.contact[1 - stance] {
                        self.enter(next, Cause::Contact);
                        continue;
                    }
                }
            }
            break;
        }
    }

    fn check_fall(&mut self, tan: f64) {
        let k = &self.kin;
        let above = k.hip[1] - self.config.terrain.height_tan(k.hip[0], tan);
        let reason = if above < self.config.fall_height {
            format!(
                "the hip is {above:.3} m above the ground (< {} m)",
                self.config.fall_height
            )
        } else if k.trunk.abs() > self.config.fall_angle {
            format!(
                "the trunk is {:.3} rad from upright (> {} rad)",
                k.trunk.abs(),
                self.config.fall_angle
            )
        } else {
            return;
        };
        let t = self.time();
        let push = self
            .config
            .pushes
            .iter()
            .rposition(|p| t >= p.time && t < p.time + p.duration + 4.0);
        self.fall = Some(Fall {
            time: t,
            state: self.state,
            reason,
            push,
        });
    }

    /// The joint torques of the controller into `self.tau` and `self.control`.
    fn control(&mut self) {
        let c = &self.config;
        let (row, st) = self.row_of(self.state);
        let row = *row;
        let sw = 1 - st;
        let k = &self.kin;
        let (kp, kd, lim) = (c.kp, c.kd, c.torque_limit);
        let clamp = |t: f64| t.clamp(-lim, lim);
        let d = k.com[0] - k.ankle[st][0];
        let v = k.com_v[0];
        let (cd, cv) = if c.balance_feedback {
            (row.cd, row.cv)
        } else {
            (0.0, 0.0)
        };
        let swh = row.swh + cd * d + cv * v;
        let (js, jw) = (leg(st), leg(sw));
        let (q, qd) = (&self.q, &self.qd);
        let (tau_torso, tau_swing) = if c.world_frame {
            (
                kp * (row.tor - k.trunk) - kd * k.trunk_w,
                kp * (swh - k.link[sw][0]) - kd * k.link_w[sw][0],
            )
        } else {
            // the trunk relative to the stance thigh is −(stance hip angle)
            (
                kp * (row.tor + q[js]) + kd * qd[js],
                kp * (swh - q[jw]) - kd * qd[jw],
            )
        };
        let tau_swing = clamp(tau_swing);
        let tau_stance = if c.stance_hip_rule {
            -tau_torso - tau_swing
        } else {
            // the hip angle that puts the trunk at its target: thigh − tor (world) or −tor (parent)
            let target = if c.world_frame {
                k.link[st][0] - row.tor
            } else {
                -row.tor
            };
            kp * (target - q[js]) - kd * qd[js]
        };
        let pd = |target: f64, j: usize| clamp(kp * (target - q[j]) - kd * qd[j]);
        let mut t = [0.0; 6];
        let (a, b) = (3 * st, 3 * sw);
        t[a] = clamp(tau_stance);
        t[a + 1] = pd(row.stk, js + 1);
        t[a + 2] = pd(row.sta, js + 2);
        t[b] = tau_swing;
        t[b + 1] = pd(row.swk, jw + 1);
        t[b + 2] = pd(row.swa, jw + 2);
        for (i, &x) in t.iter().enumerate() {
            self.tau[3 + i] = x;
            self.max_torque[i] = self.max_torque[i].max(x.abs());
        }
        self.control = Control {
            stance: st,
            d,
            v,
            targets: [row.tor, swh, row.swk, row.swa, row.stk, row.sta],
            torso: tau_torso,
            tau: t,
        };
    }

    /// One time step. Does nothing once the run has ended.
    pub fn step(&mut self) {
        if self.ended() {
            return;
        }
        let sc = biped::joint_sincos(&self.q);
        self.kin = biped::kinematics_sc(&self.q, &self.qd, &sc);
        let trig = self.config.terrain.trig();
        self.contacts(trig);
        self.check_fall(trig[0]);
        if self.fall.is_some() {
            return;
        }
        self.fsm();
        self.control();
        // the push, on the trunk's centre of mass
        let fx = self.push_at(self.time());
        let [s, c] = self.kin.trunk_sc;
        let h = 0.5 * biped::TRUNK_LENGTH;
        self.fext[biped::TRUNK_BODY] = Force {
            n: -h * c * fx,
            x: fx * c,
            y: -fx * s,
        };
        self.planar.aba_sincos(
            &self.q,
            &self.qd,
            &sc,
            &self.tau,
            &self.fext,
            &mut self.ws,
            &mut self.qdd,
        );
        let h = self.config.dt;
        for i in 0..NQ {
            self.qd[i] += h * self.qdd[i];
            self.q[i] += h * self.qd[i];
        }
        self.steps += 1;
        self.steps_in_state += 1;
        for i in 0..NQ {
            self.hash.write_f64(self.q[i]);
            self.hash.write_f64(self.qd[i]);
        }
        self.hash.write_u64(self.state as u64);
        if let Some(i) = (0..NQ).find(|&i| !self.q[i].is_finite() || !self.qd[i].is_finite()) {
            self.stopped = Some(format!(
                "non-finite state (coordinate {i}) at t = {:.4} s",
                self.time()
            ));
        } else if let Some(i) = (0..NQ).find(|&i| self.qd[i].abs() > RUNAWAY) {
            self.stopped = Some(format!(
                "runaway: |q̇[{i}]| = {:.3e} > {RUNAWAY} at t = {:.4} s",
                self.qd[i].abs(),
                self.time()
            ));
        }
    }

    /// Steps until `seconds` of simulated time or the end of the run.
    pub fn run_for(&mut self, seconds: f64) {
        let n = (seconds / self.config.dt).round() as u64;
        let end = self.steps + n;
        while self.steps < end && !self.ended() {
            self.step();
        }
    }

    /// The centre of mass's distance from its start (m).
    pub fn distance(&self) -> f64 {
        kinematics(&self.q, &self.qd).com[0] - self.com_x0
    }

    /// The trunk angle (world, rad) — for the tests and the page.
    pub fn trunk_angle(&self) -> f64 {
        self.q[TRUNK]
    }
}
