//! The standing character and its balance controllers.
//!
//! The body, its ground contact and its integrator are simbicon's 3D biped
//! ([`Walker3d`] with `walk = false`, which then only holds the state): forward kinematics,
//! the spring–damper sole corners, ABA and symplectic Euler at `dt`. On top of it, each
//! simulation step:
//!
//! 1. at every control step (`control_every` steps): the indicators ([`Indicators`]), the fall
//!    test, the state machine and the balance layer, which sets the PD targets, the desired
//!    centre of pressure of the ankle strategy and the hip strategy's trunk torque;
//! 2. every step: the PD of every joint toward its target with pd_tracking's gains
//!    ([`Gains`]); a planted ankle (every controller but `none`) then gets the torque that
//!    puts its sole's COP at the desired one, or keeps it `cop_margin` inside the sole (the
//!    foot does not tip); the pushes, then the dynamics.
//!
//! The quiet stance leans forward about the ankles so that the COM is over the middle of
//! the soles (the ankle is 6 cm from the heel, 17 cm from the toe).

use glam::{DMat3, DQuat, DVec3};

use super::indicators::{self, P2};
use super::params::{Config, Controller, Push};
use super::pose::{self, Gains, GROUPS};
use crate::articulated::dynamics::{world_bodies, BodyWorld};
use crate::articulated::lab::capsule_ends;
use crate::articulated::spatial::Force;
use crate::common::hash::Fnv64;
use crate::common::physics::build::RagdollDesc;
use crate::simbicon::body3d::{self, Body3d, JOINT_BODIES, JOINT_NAMES};
use crate::simbicon::walker3d::{rot_x, rot_z, Config3d, Walker3d, RUNAWAY};

/// The hip strategy bends the trunk fully (hip_bend) from this Δp on (m).
pub const HIP_FULL: f64 = 0.05;
/// The hip strategy's trunk bend straightens over this long (s) once it is not needed.
pub const HIP_RECOVER: f64 = 1.0;

/// The one-foot sequence lifts the foot once the COM's projection is this far inside the
/// stance sole (m; the sole is 2 × 4.5 cm wide).
pub const LIFT_MARGIN: f64 = 0.025;

/// A recovery step ends at touch-down once this fraction of step_duration has passed.
pub const STEP_LAND: f64 = 0.8;

/// The slide's states.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    DoubleSupport,
    ShiftWeight,
    LiftFoot,
    SingleSupport,
    PutDown,
    /// A recovery step (controller `step`).
    Step,
}

impl State {
    pub fn name(self) -> &'static str {
        match self {
            State::DoubleSupport => "double_support",
            State::ShiftWeight => "shift_weight",
            State::LiftFoot => "lift_foot",
            State::SingleSupport => "single_support",
            State::PutDown => "put_down",
            State::Step => "step",
        }
    }
    pub fn code(self) -> u64 {
        self as u64
    }
}

/// The indicators of the last control step (ground plane: (x, z)).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Indicators {
    pub com: DVec3,
    pub com_v: DVec3,
    /// The COM's ground projection.
    pub ground: P2,
    /// The sole corners in contact and their normal forces (N).
    pub contacts: Vec<(P2, f64)>,
    pub polygon: Vec<P2>,
    pub centre: Option<P2>,
    pub cop: Option<P2>,
    pub omega: f64,
    pub capture: P2,
    /// Signed distances to the polygon's boundary (m, positive inside; None: no polygon).
    pub margin_com: Option<f64>,
    pub margin_capture: Option<f64>,
}

/// A fall: when, why, and the margins then.
#[derive(Clone, Debug, PartialEq)]
pub struct Fall {
    pub time: f64,
    pub reason: String,
    pub margin_com: Option<f64>,
    pub margin_capture: Option<f64>,
}

/// A swing (recovery step or the one-foot lift): leg, start time, start ankle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Swing {
    pub leg: usize,
    pub t0: f64,
    pub start: DVec3,
    pub target: DVec3,
}

/// The standing character.
#[derive(Clone, Debug)]
pub struct Stander {
    pub config: Config,
    /// simbicon's biped: the state, the contact model, the integrator.
    pub w: Walker3d,
    pub gains: Gains,
    /// The PD targets (local rotations; hinges about z), by joint of [`JOINT_NAMES`].
    pub target: [DQuat; 12],
    /// Extra joint torques of the balance layer (child frames), by joint.
    pub extra: [DVec3; 12],
    /// Legs held at these local rotations (hip, knee, ankle) after a step; None: the rest pose.
    pub leg_hold: Option<[[DQuat; 3]; 2]>,
    /// The legs' lean (x, z, m): the pelvis over the feet moved by this much.
    pub lean: P2,
    pub state: State,
    pub state_since: f64,
    /// (time, state) of each state entered.
    pub states: Vec<(f64, State)>,
    /// The one-foot sequence's stance leg and where the COM goes.
    pub goal: Option<P2>,
    pub swing: Option<Swing>,
    pub steps_taken: u32,
    pub ind: Indicators,
    /// The optimiser's variables (joint, axis) and values, and its objective per iteration
    /// at the last control step.
    pub opt_vars: Vec<(usize, usize)>,
    pub opt_delta: Vec<f64>,
    pub objective: Vec<f64>,
    /// What the balance layer minimises now (words).
    pub optimises: &'static str,
    pub min_margin_com: f64,
    pub min_margin_capture: f64,
    /// (time, margin_com, margin_capture) every 0.05 s.
    pub trace: Vec<[f64; 3]>,
    pub fall: Option<Fall>,
    pub stopped: Option<String>,
    pub hash: Fnv64,
    pub stand_com_height: f64,
    pub notes: Vec<String>,
    /// The ankle strategy's desired centre of pressure (x, z): the LIP's COP for the COM
    /// acceleration `−ankle_kp·e − ankle_kd·v`; None: the ankles hold their PD targets only.
    pub cop_goal: Option<P2>,
    /// Whether the planted ankles' roll (too) follows the COP goal (one foot planted).
    pub cop_roll: bool,
    /// The hip strategy's trunk torque (world, N·m; on the thighs, the pelvis gets minus it):
    /// the angular momentum rate that moves the centroidal moment pivot beyond the soles.
    pub hip_torque: DVec3,
    /// The hip strategy's trunk bend toward the fall (rad; sagittal, lateral).
    pub hip_bend: P2,
    /// The standing pose's ankles (the quiet stance's forward lean).
    pub stand_ankle: DQuat,
    tmp: Vec<BodyWorld>,
}

/// The sim's configuration of simbicon's biped for standing: its ground and time step, no
/// walking.
fn walker_config(c: &Config) -> Config3d {
    let mut w = Config3d::walk();
    w.walk = false;
    w.dt = c.dt;
    w.gravity = c.gravity;
    w.ground.friction = c.friction;
    w.ground.stiffness = c.ground_stiffness;
    w.ground.damping = c.ground_damping;
    w.fall_height = -1.0;
    w.fall_angle = 10.0;
    w
}

/// A small deterministic generator (xorshift64*), for the noise.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        (x.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

/// The body index named `name` (`root` is the pelvis, `head` the neck).
pub fn body_index(body: &Body3d, name: &str) -> Option<usize> {
    let n = match name {
        "root" => "pelvis",
        "head" => "neck",
        n => n,
    };
    body.model
        .bodies
        .iter()
        .position(|b| b.name == n && b.mass > 0.0)
}

/// The names a push may name.
pub fn body_names(body: &Body3d) -> Vec<String> {
    let mut v: Vec<String> = body
        .model
        .bodies
        .iter()
        .filter(|b| b.mass > 0.0)
        .map(|b| b.name.clone())
        .collect();
    v.extend(["root".to_string(), "head".to_string()]);
    v
}

impl Stander {
    pub fn new(config: Config, desc: &RagdollDesc) -> Result<Stander, String> {
        let body = Body3d::new(desc, config.gravity)?;
        Stander::with_body(config, body)
    }

    pub fn with_body(mut config: Config, body: Body3d) -> Result<Stander, String> {
        for p in &config.pushes {
            if body_index(&body, &p.body).is_none() {
                return Err(format!(
                    "balance: no body '{}' to push (bodies: {})",
                    p.body,
                    body_names(&body).join(", ")
                ));
            }
        }
        let mut notes = vec![];
        let mut wc = walker_config(&config);
        let mut rng = Rng(config.seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
        if config.noise > 0.0 {
            wc.ground.stiffness *= 1.0 + 20.0 * config.noise * rng.next();
        }
        let gains = Gains::new(
            &body,
            config.pd_omega,
            config.pd_zeta,
            config.torque_scale,
            config.dt,
            (wc.ground.stiffness, wc.ground.damping),
        );
        // standing on the springs already: each of the 8 sole corners carries an eighth of
        // the weight
        let sink = body.mass * config.gravity / (8.0 * wc.ground.stiffness);
        let mut w = Walker3d::with_body(wc, body);
        w.q[1] -= sink;
        if config.noise > 0.0 {
            for v in w.qd.iter_mut().skip(3) {
                *v += config.noise * rng.next();
            }
        }
        if config
            .one_foot
            .is_some_and(|t| !(t.is_finite() && t >= 0.0))
        {
            notes.push("balance: --one-foot needs a time ≥ 0 s: ignored".into());
            config.one_foot = None;
        }
        // quiet stance: the whole body turned about the ankles (feet flat) so that the COM is
        // over the middle of the soles, not over the ankles (6 cm from the heels)
        w.kinematics();
        let stand_ankle = {
            let a = w.ankle(0);
            let (rx, ry) = (w.com.x - a.x, w.com.y - a.y);
            let dx = 0.5 * (w.body.foot.toe - w.body.foot.heel);
            let rho = (rx * rx + ry * ry).sqrt();
            let phi = libm::acos((dx / rho).clamp(-1.0, 1.0)) - libm::atan2(ry, rx);
            let r = DQuat::from_rotation_z(phi);
            let p = DVec3::new(w.q[0], w.q[1], w.q[2]);
            let p = a + r * (p - a);
            w.q[0..3].copy_from_slice(&p.to_array());
            let m = &w.body.model;
            let k = m.bodies[body3d::PELVIS].q_index;
            w.q[k..k + 4].copy_from_slice(&[r.x, r.y, r.z, r.w]);
            let ankle = r.conjugate();
            for l in 0..2 {
                let b = body3d::foot(l);
                let k = m.bodies[b].q_index;
                w.q[k..k + 4].copy_from_slice(&[ankle.x, ankle.y, ankle.z, ankle.w]);
            }
            ankle
        };
        w.kinematics();
        let stand_com_height = w.com.y;
        let mut s = Stander {
            config,
            w,
            gains,
            target: [DQuat::IDENTITY; 12],
            extra: [DVec3::ZERO; 12],
            leg_hold: None,
            lean: [0.0; 2],
            state: State::DoubleSupport,
            state_since: 0.0,
            states: vec![(0.0, State::DoubleSupport)],
            goal: None,
            swing: None,
            steps_taken: 0,
            ind: Indicators::default(),
            opt_vars: vec![],
            opt_delta: vec![],
            objective: vec![],
            optimises: "",
            min_margin_com: f64::INFINITY,
            min_margin_capture: f64::INFINITY,
            trace: vec![],
            fall: None,
            stopped: None,
            hash: Fnv64::new(),
            stand_com_height,
            notes,
            cop_goal: None,
            cop_roll: false,
            hip_torque: DVec3::ZERO,
            hip_bend: [0.0; 2],
            stand_ankle,
            tmp: Vec::new(),
        };
        s.w.contacts();
        s.indicators();
        Ok(s)
    }

    pub fn time(&self) -> f64 {
        self.w.time()
    }

    pub fn ended(&self) -> bool {
        self.fall.is_some() || self.stopped.is_some()
    }

    fn enter(&mut self, s: State) {
        if s != self.state {
            self.state = s;
            self.state_since = self.time();
            self.states.push((self.time(), s));
        }
    }

    /// Starts the one-foot sequence now (from double support); false when busy.
    pub fn one_foot(&mut self) -> bool {
        if self.state != State::DoubleSupport || self.ended() {
            return false;
        }
        self.enter(State::ShiftWeight);
        true
    }

    /// The indicators from the last kinematics and contacts.
    pub fn indicators(&mut self) {
        let w = &self.w;
        let mut contacts = vec![];
        for l in 0..2 {
            for c in 0..4 {
                let f = w.corner_force[l][c];
                if f.y > 0.0 {
                    let p = w.corner_point[l][c];
                    contacts.push(([p.x, p.z], f.y));
                }
            }
        }
        let pts: Vec<P2> = contacts.iter().map(|c| c.0).collect();
        let polygon = indicators::convex_hull(&pts);
        let ground = [w.com.x, w.com.z];
        let omega = indicators::lip_omega(self.config.gravity, w.com.y);
        let capture =
            indicators::capture_point(ground, [w.com_v.x, w.com_v.z], self.config.gravity, w.com.y);
        self.ind = Indicators {
            com: w.com,
            com_v: w.com_v,
            ground,
            centre: indicators::centre(&polygon),
            cop: indicators::centre_of_pressure(&contacts),
            omega,
            capture,
            margin_com: indicators::signed_distance(&polygon, ground),
            margin_capture: indicators::signed_distance(&polygon, capture),
            polygon,
            contacts,
        };
    }

    /// The centre of the feet in contact: the centre of the hull of their whole soles (the
    /// controllers' reference; steadier than the polygon of the corners that touch).
    pub fn support_centre(&self) -> Option<P2> {
        let pts: Vec<P2> = (0..2)
            .filter(|&l| self.w.contact[l])
            .flat_map(|l| self.w.corner_point[l].map(|p| [p.x, p.z]))
            .collect();
        indicators::centre(&indicators::convex_hull(&pts))
    }

    /// The centre of the sole of foot `l` (x, z) now.
    pub fn foot_centre(&self, l: usize) -> P2 {
        let p = self.w.corner_point[l];
        let (x, z) = p.iter().fold((0.0, 0.0), |s, c| (s.0 + c.x, s.1 + c.z));
        [x / 4.0, z / 4.0]
    }

    /// The hull of the soles of legs `legs`, each shrunk by `margin` (x, z; world).
    pub fn sole_polygon(&self, legs: &[usize], margin: f64) -> Vec<P2> {
        let f = self.w.body.foot;
        let (hx, tx, hw) = (
            (f.heel - margin).max(0.0),
            (f.toe - margin).max(0.0),
            (f.half_width - margin).max(0.0),
        );
        let mut pts = vec![];
        for &l in legs {
            let w = &self.w.bw[body3d::foot(l)];
            for (x, z) in [(-hx, hw), (-hx, -hw), (tx, hw), (tx, -hw)] {
                let p = w.origin + w.rot * DVec3::new(x, -f.height, z);
                pts.push([p.x, p.z]);
            }
        }
        indicators::convex_hull(&pts)
    }

    fn check_fall(&mut self) {
        let t = self.time();
        let h = self.ind.com.y;
        let lim = self.config.fall_fraction * self.stand_com_height;
        let mut reason = (h < lim).then(|| {
            format!(
                "the centre of mass is {h:.3} m high (< {:.2} × {:.3} m standing)",
                self.config.fall_fraction, self.stand_com_height
            )
        });
        if reason.is_none() {
            let m = &self.w.body.model;
            for (i, (a, b, r)) in capsule_ends(m, &self.w.bw).iter().enumerate() {
                if *r <= 0.0 || i == body3d::foot(0) || i == body3d::foot(1) {
                    continue;
                }
                if a.y.min(b.y) - r < 0.0 {
                    reason = Some(format!("the {} touches the ground", m.bodies[i].name));
                    break;
                }
            }
        }
        if let Some(reason) = reason {
            self.fall = Some(Fall {
                time: t,
                reason,
                margin_com: self.ind.margin_com,
                margin_capture: self.ind.margin_capture,
            });
        }
    }

    /// Whether leg `l` carries the body (its gains: planted).
    fn planted(&self, l: usize) -> bool {
        let swinging = self.swing.is_some_and(|s| s.leg == l)
            || (matches!(
                self.state,
                State::LiftFoot | State::SingleSupport | State::PutDown
            ) && l != self.config.one_foot_leg);
        self.w.contact[l] && !swinging
    }

    /// The balance layer: targets and extra torques from the indicators.
    fn balance(&mut self) {
        let c = self.config.clone();
        let t = self.time();
        let tc = c.dt * f64::from(c.control_every);
        let m = &self.w.body.model;
        let leg_len =
            m.bodies[body3d::shank(0)].origin.length() + m.bodies[body3d::foot(0)].origin.length();
        // 1. the state machine and where the COM should be
        let st = c.one_foot_leg;
        let sw = 1 - st;
        let since = t - self.state_since;
        if let Some(t1) = c.one_foot {
            if self.state == State::DoubleSupport
                && t >= t1
                && self.states.iter().all(|s| s.1 != State::ShiftWeight)
            {
                self.enter(State::ShiftWeight);
            }
        }
        let ind = self.ind.clone();
        let v = [ind.com_v.x, ind.com_v.z];
        self.goal = match self.state {
            State::ShiftWeight | State::LiftFoot | State::SingleSupport | State::PutDown => {
                Some(self.foot_centre(st))
            }
            _ => None,
        };
        match self.state {
            State::ShiftWeight => {
                // lift once the COM is well inside the stance sole and slow
                let sole = self.sole_polygon(&[st], 0.0);
                let inside = indicators::signed_distance(&sole, ind.ground).unwrap_or(-1.0);
                let sp = (v[0] * v[0] + v[1] * v[1]).sqrt();
                if (inside > LIFT_MARGIN && sp < 0.03 && since > 0.3) || since > 4.0 {
                    self.enter(State::LiftFoot);
                }
            }
            State::LiftFoot if since >= 0.6 => self.enter(State::SingleSupport),
            State::SingleSupport if since >= c.one_foot_hold => self.enter(State::PutDown),
            State::PutDown if (since >= 0.6 && self.w.contact[sw]) || since > 2.0 => {
                self.enter(State::DoubleSupport)
            }
            _ => {}
        }
        let fsm = matches!(
            self.state,
            State::ShiftWeight | State::LiftFoot | State::SingleSupport | State::PutDown
        );
        let centre = self.goal.or(self.support_centre()).unwrap_or(ind.ground);
        let e = [ind.ground[0] - centre[0], ind.ground[1] - centre[1]];
        self.optimises = match (self.state, c.controller) {
            (State::ShiftWeight, _) => {
                "COM projection → the stance foot's centre (lateral lean, sagittal COP)"
            }
            (State::LiftFoot | State::SingleSupport | State::PutDown, _) => {
                "COM projection → the stance foot's centre (the stance sole's COP)"
            }
            (State::Step, _) => "swing foot → the capture point + step_offset",
            (_, Controller::None) => "joint angles → the standing pose",
            (_, Controller::Ankle) => "COM → polygon centre (COP inside the soles)",
            (_, Controller::Hip | Controller::Step) => {
                "COM → polygon centre (COP inside the soles + trunk torque W·Δp)"
            }
            (_, Controller::Optimise) if c.opt_capture => {
                "‖capture point − polygon centre‖² + λ‖Δθ‖² (Gauss–Newton)"
            }
            (_, Controller::Optimise) => "‖COM − polygon centre‖² + λ‖Δθ‖² (Gauss–Newton)",
        };
        // 2. the lean integrates the lateral COM error in the sequence: the legs tilt
        // sideways (a parallelogram with the pelvis) and carry the COM over the stance foot;
        // the sagittal plane is the ankles' (the COP goal below)
        if fsm {
            // (the capture point's error: the COM's with a lead of 1/ω on its velocity, so
            // that the lean does not overshoot the stance foot)
            self.lean[0] = 0.0;
            let ex = e[1] + v[1] / ind.omega;
            self.lean[1] = (self.lean[1] - c.shift_rate * ex * tc).clamp(-0.15, 0.15);
        } else {
            // back on both feet: the lean returns to the standing pose over about 1 s
            for l in self.lean.iter_mut() {
                *l *= (1.0 - tc).max(0.0);
            }
        }
        // 3. the standing pose with the lean, the legs held after a step
        let mut target = [DQuat::IDENTITY; 12];
        let tilt =
            DQuat::from_mat3(&(rot_z(-self.lean[0] / leg_len) * rot_x(self.lean[1] / leg_len)));
        for l in 0..2 {
            let h = pose::hip(l);
            match self.leg_hold {
                Some(hold) => {
                    target[h] = tilt * hold[l][0];
                    target[h + 1] = hold[l][1];
                    target[h + 2] = hold[l][2] * tilt.conjugate();
                }
                None => {
                    target[h] = tilt;
                    target[h + 2] = self.stand_ankle * tilt.conjugate();
                }
            }
        }
        // the free leg of the sequence: lifted (thigh forward, knee bent, foot level)
        if matches!(
            self.state,
            State::LiftFoot | State::SingleSupport | State::PutDown
        ) {
            let s = match self.state {
                State::LiftFoot => (since / 0.6).min(1.0),
                State::PutDown => (1.0 - since / 0.6).max(0.0),
                _ => 1.0,
            };
            let s = s * s * (3.0 - 2.0 * s);
            let h = pose::hip(sw);
            let (a, k) = (0.35 * s, -0.8 * s);
            target[h] = DQuat::from_rotation_z(a);
            target[h + 1] = DQuat::from_rotation_z(k);
            target[h + 2] = DQuat::from_rotation_z(-(a + k));
        }
        // 4. the ankle strategy: the COP the linear inverted pendulum needs for the COM
        // acceleration −kp·e − kd·v (ẍ = ω²(x − p)); pd() puts each planted sole's COP there,
        // inside the sole (cop_margin from its edges)
        let lip = |kp: f64, kd: f64| -> P2 {
            let w2 = ind.omega * ind.omega;
            [
                ind.ground[0] + (kp * e[0] + kd * v[0]) / w2,
                ind.ground[1] + (kp * e[1] + kd * v[1]) / w2,
            ]
        };
        let planted: Vec<usize> = (0..2).filter(|&l| self.planted(l)).collect();
        if c.controller.ankle() || fsm {
            self.cop_goal = Some(lip(c.ankle_kp, c.ankle_kd));
            self.cop_roll = planted.len() == 1;
        } else {
            self.cop_goal = None;
            self.cop_roll = false;
        }
        // 5. step
        self.extra = [DVec3::ZERO; 12];
        if c.controller == Controller::Step {
            self.step_layer(&mut target, &ind);
        }
        // 6. hip: where the ankles saturate, the rest of the COM force comes from the
        // trunk's angular momentum. The COP the hip gains ask for, less the nearest COP the
        // planted soles can give, is Δp; while Δp ≠ 0 the planted hips bend the trunk toward
        // the fall (hip_bend rad) with, on top of the PD, the torque W·Δp (×(ẑ, −x̂)) that
        // moves the centroidal moment pivot by Δp (L̇ = h·ΔF, ΔF = M·ω²·Δp); the bend is held
        // while Δp ≠ 0, then straightens over HIP_RECOVER s.
        self.hip_torque = DVec3::ZERO;
        // (on both feet only: not while the sequence moves the COM on purpose, nor on one
        // foot, whose sole cannot hold the trunk's reaction, ...
        // and not after a recovery step: its split stance is held as it landed; nor while
        // the lean returns after the one-foot sequence)
        let after_put_down = self
            .states
            .iter()
            .rev()
            .find(|s| s.1 == State::PutDown)
            .is_some_and(|s| t - s.0 < 1.6);
        let quiet = self.state == State::DoubleSupport
            && self.swing.is_none()
            && self.steps_taken == 0
            && !after_put_down;
        if c.controller.hip() && !planted.is_empty() {
            let want = lip(c.hip_kp, c.hip_kd);
            let sole = self.sole_polygon(&planted, c.cop_margin);
            let got = indicators::closest_in(&sole, want);
            let d = [want[0] - got[0], want[1] - got[1]];
            let dn = (d[0] * d[0] + d[1] * d[1]).sqrt();
            if dn > 1e-4 && quiet {
                let up = self.w.bw[body3d::PELVIS].rot.y_axis;
                let tilt = (up.x * d[0] + up.z * d[1]) / dn;
                // the bend grows with Δp up to HIP_FULL
                let b = c.hip_bend * (dn / HIP_FULL).min(1.0) / dn;
                self.hip_bend = [b * d[0], b * d[1]];
                if tilt < libm::sin(c.hip_bend) {
                    let wt = self.w.body.mass * c.gravity;
                    self.hip_torque = wt * DVec3::new(-d[1], 0.0, d[0]);
                }
            } else {
                let b = (self.hip_bend[0].powi(2) + self.hip_bend[1].powi(2)).sqrt();
                if b > 0.0 {
                    let k = (b - c.hip_bend.max(0.05) * tc / HIP_RECOVER).max(0.0) / b;
                    self.hip_bend = [self.hip_bend[0] * k, self.hip_bend[1] * k];
                }
            }
            let share = 1.0 / planted.len() as f64;
            let bend = DQuat::from_mat3(&(rot_z(self.hip_bend[0]) * rot_x(-self.hip_bend[1])));
            for &l in &planted {
                let k = pose::hip(l);
                target[k] = bend * target[k];
                let r = self.w.bw[JOINT_BODIES[k]].rot;
                self.extra[k] = r.transpose() * (self.hip_torque * share);
            }
        } else {
            self.hip_bend = [0.0; 2];
        }
        // 7. optimise: Gauss–Newton on the upper body's (and a free leg's) targets
        if c.controller == Controller::Optimise {
            self.optimise(&mut target, &ind, centre);
        }
        self.target = target;
    }

    fn step_layer(&mut self, target: &mut [DQuat; 12], ind: &Indicators) {
        let c = self.config.clone();
        let t = self.time();
        let fwd_off = 0.5 * (self.w.body.foot.toe - self.w.body.foot.heel);
        if self.state == State::DoubleSupport && self.swing.is_none() {
            // not again right after a step, nor while the one-foot sequence's lean returns
            // (the second after it puts the foot down)
            let since = |st: State| {
                self.states
                    .iter()
                    .rev()
                    .find(|s| s.1 == st)
                    .map(|s| t - s.0)
            };
            let recent = since(State::Step).is_some_and(|d| d < c.step_duration + 0.3)
                || since(State::PutDown).is_some_and(|d| d < 1.6);
            // the capture point's margin in the whole soles (the contacts' polygon shrinks
            // to a line when the heels or toes unload, and is no reason to step)
            let soles: Vec<usize> = (0..2).filter(|&l| self.w.contact[l]).collect();
            let margin = indicators::signed_distance(&self.sole_polygon(&soles, 0.0), ind.capture);
            if !recent && self.steps_taken < 6 && margin.is_some_and(|m| m < c.step_threshold) {
                let cp = ind.capture;
                let d = |l: usize| {
                    let a = self.w.ankle(l);
                    (a.x - cp[0]).powi(2) + (a.z - cp[1]).powi(2)
                };
                let leg = if d(1) > d(0) { 1 } else { 0 };
                self.swing = Some(Swing {
                    leg,
                    t0: t,
                    start: self.w.ankle(leg),
                    target: self.w.ankle(leg),
                });
                self.enter(State::Step);
            }
        }
        let Some(mut s) = self.swing else { return };
        let u = (t - s.t0) / c.step_duration;
        if (u >= STEP_LAND && self.w.contact[s.leg]) || u > 1.5 {
            // landed: hold the legs where they are
            let m = &self.w.body.model;
            let mut hold = [[DQuat::IDENTITY; 3]; 2];
            for (l, h) in hold.iter_mut().enumerate() {
                for (k, r) in h.iter_mut().enumerate() {
                    *r = pose::joint_rot(m, &self.w.q, JOINT_BODIES[pose::hip(l) + k]);
                }
            }
            self.leg_hold = Some(hold);
            self.lean = [0.0; 2];
            self.swing = None;
            self.steps_taken += 1;
            self.enter(State::DoubleSupport);
            return;
        }
        // the target under the capture point, within reach and on its side
        let st = 1 - s.leg;
        let sa = self.w.ankle(st);
        // the sole's centre at the capture point expected at touch-down, plus step_offset
        // along the COM's velocity: with the stance sole's COP p (the capture point's nearest
        // in the sole), ξ(T) = p + (ξ − p)·e^{ωT} for the swing's remaining time T
        let stance = self.sole_polygon(&[st], c.cop_margin);
        let p = indicators::closest_in(&stance, ind.capture);
        let grow = libm::exp(ind.omega * (1.0 - u).max(0.0) * c.step_duration);
        let xi = [
            p[0] + (ind.capture[0] - p[0]) * grow,
            p[1] + (ind.capture[1] - p[1]) * grow,
        ];
        let vel = [ind.com_v.x, ind.com_v.z];
        let vn = (vel[0] * vel[0] + vel[1] * vel[1]).sqrt().max(1e-9);
        let mut g = DVec3::new(
            xi[0] + c.step_offset * vel[0] / vn - fwd_off,
            0.0,
            xi[1] + c.step_offset * vel[1] / vn,
        );
        let side = if s.leg == 0 { 1.0 } else { -1.0 };
        if side * (g.z - sa.z) < 0.12 {
            g.z = sa.z + side * 0.12;
        }
        let mut d = g - DVec3::new(sa.x, 0.0, sa.z);
        if d.length() > c.step_max {
            d *= c.step_max / d.length();
        }
        let body = &self.w.body;
        s.target = DVec3::new(sa.x + d.x, body.foot.height, sa.z + d.z);
        self.swing = Some(s);
        let uu = u.min(1.0);
        let sm = uu * uu * (3.0 - 2.0 * uu);
        let mut a = s.start + (s.target - s.start) * sm;
        a.y = body.foot.height + c.step_height * libm::sin(std::f64::consts::PI * uu) - 0.01 * uu;
        let leg = pose::leg_ik(body, &self.w.bw, s.leg, a, DMat3::IDENTITY);
        let h = pose::hip(s.leg);
        target[h..h + 3].copy_from_slice(&leg);
    }

    fn optimise(&mut self, target: &mut [DQuat; 12], ind: &Indicators, centre: P2) {
        let c = &self.config;
        let lambda = c.opt_lambda;
        let mut vars: Vec<(usize, usize)> = vec![];
        let mut joints = vec![
            pose::WAIST,
            pose::shoulder(0),
            pose::shoulder(0) + 1,
            pose::shoulder(1),
            pose::shoulder(1) + 1,
        ];
        for l in 0..2 {
            if !self.w.contact[l] && self.swing.is_none() {
                joints.extend([pose::hip(l), pose::hip(l) + 1]);
            }
        }
        let m = &self.w.body.model;
        for &j in &joints {
            let b = JOINT_BODIES[j];
            if m.bodies[b].joint == crate::articulated::model::Joint::Ball {
                vars.extend((0..3).map(|a| (j, a)));
            } else {
                vars.push((j, 2));
            }
        }
        if vars != self.opt_vars {
            self.opt_delta = vec![0.0; vars.len()];
            self.opt_vars = vars.clone();
        }
        let n = vars.len();
        let vel = if c.opt_capture {
            [ind.com_v.x / ind.omega, ind.com_v.z / ind.omega]
        } else {
            [0.0; 2]
        };
        let base = *target;
        let mut q = self.w.q.clone();
        let zero = vec![0.0; m.nv];
        self.objective.clear();
        let mut delta = self.opt_delta.clone();
        let apply = |delta: &[f64], out: &mut [DQuat; 12]| {
            *out = base;
            for (i, &(j, a)) in vars.iter().enumerate() {
                let mut r = DVec3::ZERO;
                r[a] = delta[i];
                out[j] *= DQuat::from_scaled_axis(r);
            }
        };
        let mut cand = base;
        for it in 0..=c.opt_iters {
            apply(&delta, &mut cand);
            for &j in &joints {
                pose::set_joint_rot(m, &mut q, JOINT_BODIES[j], cand[j]);
            }
            world_bodies(m, &q, &zero, &mut self.tmp);
            let (g, _) = pose::com_of(m, &self.tmp);
            let r = [g.x + vel[0] - centre[0], g.z + vel[1] - centre[1]];
            let reg: f64 = delta.iter().map(|x| x * x).sum();
            self.objective
                .push(r[0] * r[0] + r[1] * r[1] + lambda * reg);
            if it == c.opt_iters {
                break;
            }
            // J (2 × n), then Δ ← Jᵀ (J Jᵀ + λI)⁻¹ (J Δ − r)
            let mut jx = vec![0.0; n];
            let mut jz = vec![0.0; n];
            for (i, &(j, a)) in vars.iter().enumerate() {
                let b = JOINT_BODIES[j];
                let axis = self.tmp[b].rot.col(a);
                let col = pose::com_column(m, &self.tmp, b, axis, false);
                jx[i] = col.x;
                jz[i] = col.z;
            }
            let dot = |u: &[f64], v: &[f64]| u.iter().zip(v).map(|(a, b)| a * b).sum::<f64>();
            let (a11, a12, a22) = (
                dot(&jx, &jx) + lambda,
                dot(&jx, &jz),
                dot(&jz, &jz) + lambda,
            );
            let b1 = dot(&jx, &delta) - r[0];
            let b2 = dot(&jz, &delta) - r[1];
            let det = a11 * a22 - a12 * a12;
            if det.abs() < 1e-300 {
                break;
            }
            let y1 = (a22 * b1 - a12 * b2) / det;
            let y2 = (a11 * b2 - a12 * b1) / det;
            for i in 0..n {
                delta[i] = (jx[i] * y1 + jz[i] * y2).clamp(-1.0, 1.0);
            }
        }
        self.opt_delta = delta;
        *target = cand;
    }

    /// The PD torques toward the targets, plus the extra torques.
    fn pd(&mut self) {
        let m = &self.w.body.model;
        for (k, &b) in JOINT_BODIES.iter().enumerate() {
            let leg = if k >= pose::hip(1) {
                Some(1)
            } else if k >= pose::hip(0) {
                Some(0)
            } else {
                None
            };
            let planted = leg.is_some_and(|l| self.planted(l));
            let g = if planted {
                self.gains.planted[k]
            } else {
                self.gains.free[k]
            };
            let mut t = pose::pd(
                m,
                &self.w.q,
                &self.w.qd,
                b,
                self.target[k],
                &g,
                self.extra[k],
            );
            if let Some(l) = leg {
                if planted && k == pose::hip(l) + 2 && self.cop_goal.is_some() {
                    t = self.cop_torque(l, t).clamp_length_max(g.limit);
                }
            }
            let v = m.bodies[b].v_index;
            let nv = m.bodies[b].joint.nv();
            if nv == 3 {
                self.w.tau[v..v + 3].copy_from_slice(&t.to_array());
            } else {
                self.w.tau[v] = t.z;
            }
        }
    }

    /// The planted ankle `l`'s torque (foot frame) with its centre of pressure inside the
    /// sole, `cop_margin` from the edges: on the sagittal axis (and the lateral one when
    /// [`Stander::cop_roll`]) the COP goes to [`Stander::cop_goal`]; otherwise the PD torque
    /// `t` keeps its COP if that is inside, else the nearest inside. Quasi-static foot: the
    /// joint's torque on the foot balances the ground's, `τ = −r × F` about the ankle, with
    /// `F` the sole's force now and `r` from the ankle to the COP on the sole.
    fn cop_torque(&self, l: usize, t: DVec3) -> DVec3 {
        let w = &self.w.bw[body3d::foot(l)];
        let rt = w.rot.transpose();
        let fw: DVec3 = self.w.corner_force[l].iter().copied().sum();
        let f = rt * fw;
        if f.y < 1.0 {
            return t;
        }
        let foot = self.w.body.foot;
        let h = foot.height;
        let m = self.config.cop_margin;
        // the COP the torque gives now, in the foot frame (x forward, z right)
        let mut rx = -(t.z + h * f.x) / f.y;
        let mut rz = (t.x - h * f.z) / f.y;
        if let Some(p) = self.cop_goal {
            let r = rt * (DVec3::new(p[0], 0.0, p[1]) - w.origin);
            rx = r.x;
            if self.cop_roll {
                rz = r.z;
            }
        }
        let lo = (m - foot.heel).min(0.0);
        let hi = (foot.toe - m).max(0.0);
        let side = (foot.half_width - m).max(0.0);
        let rx = rx.clamp(lo, hi);
        let rz = rz.clamp(-side, side);
        DVec3::new(h * f.z + rz * f.y, t.y, -rx * f.y - h * f.x)
    }

    /// The pushes under way at `t`: (body, world force) summed per body.
    pub fn pushes_at(&self, t: f64) -> Vec<(usize, DVec3)> {
        let mut out: Vec<(usize, DVec3)> = vec![];
        for p in &self.config.pushes {
            if t >= p.time && t < p.time + p.duration {
                if let Some(b) = body_index(&self.w.body, &p.body) {
                    let f = DVec3::from(p.force);
                    match out.iter_mut().find(|x| x.0 == b) {
                        Some(x) => x.1 += f,
                        None => out.push((b, f)),
                    }
                }
            }
        }
        out
    }

    /// One simulation step; nothing once the run has ended.
    pub fn step(&mut self) {
        if self.ended() {
            return;
        }
        self.w.kinematics();
        self.w.contacts();
        let every = u64::from(self.config.control_every.max(1));
        if self.w.steps.is_multiple_of(every) {
            self.indicators();
            self.check_fall();
            if self.fall.is_some() {
                return;
            }
            self.balance();
            let t = self.time();
            if let (Some(a), Some(b)) = (self.ind.margin_com, self.ind.margin_capture) {
                if t > 0.05 {
                    self.min_margin_com = self.min_margin_com.min(a);
                    self.min_margin_capture = self.min_margin_capture.min(b);
                }
            }
            let period = (0.05 / self.config.dt).round().max(1.0) as u64;
            if self.w.steps % period < every {
                self.trace.push([
                    t,
                    self.ind.margin_com.unwrap_or(f64::NAN),
                    self.ind.margin_capture.unwrap_or(f64::NAN),
                ]);
            }
        }
        self.pd();
        // external forces: the feet's are the contacts', the pushes add
        let t = self.time();
        for b in 0..self.w.body.model.bodies.len() {
            if b != body3d::foot(0) && b != body3d::foot(1) {
                self.w.set_external(b, Force::ZERO);
            }
        }
        for (b, f) in self.pushes_at(t) {
            let bw = self.w.bw[b];
            let fl = bw.rot.transpose() * f;
            let com = self.w.body.model.bodies[b].com;
            let old = self.w.external(b);
            self.w.set_external(
                b,
                Force {
                    ang: old.ang + com.cross(fl),
                    lin: old.lin + fl,
                },
            );
        }
        self.w.integrate();
        for &x in self.w.q.iter().chain(&self.w.qd) {
            self.hash.write_f64(x);
        }
        self.hash.write_u64(self.state.code());
        let qd = &self.w.qd;
        if let Some(i) = (0..qd.len()).find(|&i| !qd[i].is_finite()) {
            self.stopped = Some(format!(
                "non-finite state (rate {i}) at t = {:.4} s",
                self.time()
            ));
        } else if let Some(i) = (0..qd.len()).find(|&i| qd[i].abs() > RUNAWAY) {
            self.stopped = Some(format!(
                "runaway: |q̇[{i}]| = {:.3e} > {RUNAWAY} at t = {:.4} s",
                qd[i].abs(),
                self.time()
            ));
        }
    }

    /// Steps `seconds` more (or to the end of the run).
    pub fn run_for(&mut self, seconds: f64) {
        let n = (seconds / self.config.dt).round() as u64;
        let end = self.w.steps + n;
        while self.w.steps < end && !self.ended() {
            self.step();
        }
    }

    /// Adds a push from now.
    pub fn push_now(&mut self, force: [f64; 3], duration: f64, body: &str) -> Result<(), String> {
        if !(force.iter().all(|x| x.is_finite()) && duration.is_finite() && duration > 0.0) {
            return Err(format!(
                "balance: a push needs a finite force and a positive duration, got {force:?} N for {duration} s"
            ));
        }
        if body_index(&self.w.body, body).is_none() {
            return Err(format!(
                "balance: no body '{body}' to push (bodies: {})",
                body_names(&self.w.body).join(", ")
            ));
        }
        self.config.pushes.push(Push {
            time: self.time(),
            force,
            duration,
            body: body.to_string(),
        });
        Ok(())
    }

    /// The names of the joints, in the order of the targets.
    pub fn joint_names() -> [&'static str; 12] {
        JOINT_NAMES
    }

    /// The pd_tracking group of each joint.
    pub fn joint_groups() -> [&'static str; 12] {
        GROUPS.map(|g| g.name())
    }
}
