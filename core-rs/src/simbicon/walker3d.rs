//! The SIMBICON controller on the 3D biped ([`super::body3d`]): the paper's 3D walk (§7), with
//! balance feedback in the sagittal and the coronal planes, stepped in reduced coordinates by
//! the articulated chapter's ABA with symplectic Euler (ball joints advanced by the
//! exponential map).
//!
//! One step of `h` seconds:
//! 1. forward kinematics ([`world_bodies`]), the centre of mass, and the ground's penalty
//!    forces on the four sole corners of each foot (normal spring–damper, no pull; tangential
//!    spring–damper anchored where the corner touched down, capped at μ·N by sliding the
//!    anchor: a regularised Coulomb friction in the ground plane);
//! 2. the FSM of the 3D walk (states 0, 2 timed, 1, 3 until the swing foot touches; leg R in
//!    stance in states 0, 1) and the fall test (pelvis too low or tilted too far);
//! 3. the control, in the heading frame `H` (the pelvis's yaw): the pelvis ("torso") to
//!    `Ry(heading) Rz(tor)` and the swing thigh to `H Rz(θs) Rx(−α)` in the world, each a PD
//!    on the rotation error as an axis–angle vector, `τ = kp·log(R_d Rᵀ) − kd·ω`; the balance
//!    feedback `θs = swh + cd·d_s + cv·v_s` (sagittal) and `α = ±swh_c + cd_c·d_c + cv_c·v_c`
//!    (coronal, positive: the swing foot to the character's right), with `d` the stance ankle
//!    → centre of mass and `v` the centre of mass's velocity along the heading's forward
//!    (s) and right (c) axes; the stance hip by `τ_stance = −τ_torso − τ_swing`; knees, ankles
//!    (relative to the shank), waist, neck, shoulders and elbows by local PDs; every joint's
//!    torque clamped to its limit (the norm, for a ball joint);
//! 4. ABA, then `q̇ += h q̈; q ← q ⊕ h q̇`; a non-finite or runaway state stops the run.

use glam::{DMat3, DQuat, DVec3};

use crate::articulated::dynamics::{aba, world_bodies, BodyWorld, Workspace};
use crate::articulated::model::{ball_quat, Joint};
use crate::articulated::sim::advance;
use crate::articulated::spatial::Force;
use crate::common::hash::Fnv64;
use crate::common::physics::build::RagdollDesc;

use super::body3d::{self, Body3d, JOINT_BODIES, N_BODIES};
use super::gaits::{Duration, Row};
use super::walker::{Cause, Fall, Ground, Transition};

/// A row of the paper's 3D walk: sagittal and coronal (the coronal row's `tor`, `swh`, `swa`,
/// `sta` are lateral angles; its knee columns are unused: the knees are hinges).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row3d {
    pub sagittal: Row,
    pub coronal: Row,
}

const fn row(dt: Duration, g: [f64; 8]) -> Row {
    Row {
        dt,
        cd: g[0],
        cv: g[1],
        tor: g[2],
        swh: g[3],
        swk: g[4],
        swa: g[5],
        stk: g[6],
        sta: g[7],
    }
}

/// The paper's 3D walk (table1.csv, "3D walk sagittal/coronal"): `[cd, cv, tor, swh, swk, swa,
/// stk, sta]`.
pub const WALK_3D: [Row3d; 2] = [
    Row3d {
        sagittal: row(
            Duration::Timed(0.3),
            [0.5, 0.2, 0.0, 0.5, -1.1, 0.6, -0.05, 0.0],
        ),
        coronal: row(
            Duration::Timed(0.3),
            [0.5, 0.2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        ),
    },
    Row3d {
        sagittal: row(
            Duration::FootContact,
            [0.5, 0.2, 0.0, -0.1, -0.05, 0.15, -0.1, 0.0],
        ),
        coronal: row(
            Duration::FootContact,
            [0.5, 0.2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        ),
    },
];

/// A joint's PD: `τ = kp·error − kd·rate`, `|τ| ≤ limit`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pd {
    pub kp: f64,
    pub kd: f64,
    pub limit: f64,
}

impl Pd {
    /// The paper's 3D rule: kd = 0.1·kp, |τ| ≤ kp.
    pub const fn paper(kp: f64) -> Pd {
        Pd {
            kp,
            kd: 0.1 * kp,
            limit: kp,
        }
    }
}

/// The gains of every joint group.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    /// The pelvis's world orientation, through the hips.
    pub torso: Pd,
    /// The swing hip (world frame); its limit also bounds the stance hip.
    pub hip: Pd,
    pub knee: Pd,
    pub ankle: Pd,
    pub waist: Pd,
    pub neck: Pd,
    pub shoulder: Pd,
    pub elbow: Pd,
}

/// A push on the chest's centre of mass, in the heading frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Push3d {
    /// Start (s); with `phase`, the earliest time: the push begins at that phase of the first
    /// state 0 entered at or after it.
    pub time: f64,
    /// Lateral force (N, positive to the character's right).
    pub lateral: f64,
    /// Sagittal force (N, positive forward).
    pub sagittal: f64,
    pub duration: f64,
    /// Phase of state 0 (0..1 of its dt) at which to begin; `None`: at `time`.
    pub phase: Option<f64>,
}

/// The paper's 3D push results (§7): (lateral, sagittal) N of the 0.4 s chest pushes at phase
/// 0.1 the 3D walk recovered from.
pub const PAPER_PUSHES_3D: [(f64, f64); 8] = [
    (0.0, 340.0),
    (230.0, 230.0),
    (330.0, 0.0),
    (220.0, -220.0),
    (0.0, -270.0),
    (-190.0, -190.0),
    (-240.0, 0.0),
    (-190.0, 190.0),
];

/// The paper's 2D biped's mass (kg), the reference for scaling the paper's pushes to this body
/// (the paper gives no mass for its 3D model).
pub const PAPER_MASS: f64 = 90.0;

/// The protocol of the paper's 3D push table, scaled by `scale`: the 8 pushes in one run, 6 s
/// apart from t = 6 s, each 0.4 s at phase 0.1 of state 0.
pub fn paper_pushes_3d(scale: f64) -> Vec<Push3d> {
    PAPER_PUSHES_3D
        .iter()
        .enumerate()
        .map(|(i, &(l, s))| Push3d {
            time: 6.0 * (i + 1) as f64,
            lateral: scale * l,
            sagittal: scale * s,
            duration: 0.4,
            phase: Some(0.1),
        })
        .collect()
}

/// Everything a 3D run depends on.
#[derive(Clone, Debug, PartialEq)]
pub struct Config3d {
    pub gait: String,
    pub rows: [Row3d; 2],
    pub gains: Gains,
    pub ground: Ground,
    /// Time step (s).
    pub dt: f64,
    pub gravity: f64,
    /// Off: cd = cv = 0 in both planes.
    pub balance_feedback: bool,
    /// Desired heading (rad about y; 0: along +x).
    pub heading: f64,
    pub pushes: Vec<Push3d>,
    /// A fall: the pelvis lower than this (m) ...
    pub fall_height: f64,
    /// ... or tilted further than this from upright (rad).
    pub fall_angle: f64,
    /// Initial forward speed (m/s).
    pub initial_speed: f64,
    /// The elbows' target (rad, positive flexes forward).
    pub elbow_target: f64,
    /// Off: no FSM and no balance control, every joint held at the rest pose by its local PD
    /// (the hips with the hip gains): the body standing as a stiff statue.
    pub walk: bool,
}

impl Config3d {
    /// The paper's 3D walk and settings: kp 300 at the hips and knees, 1000 for the trunk
    /// (torso and waist), kd = 0.1·kp, |τ| ≤ kp; μ = 0.8. Ours: the arms and neck softer (kp 50,
    /// elbows 20), the ankles kp 100 with kd 3 — this body's feet are light (0.72 kg, 0.0017
    /// kg·m² in roll about the ankle), and kd ≥ 10 there makes the explicit PD and the stiff
    /// ground rock the stance foot at the step's frequency at h = 2e-4 s (its corners chatter
    /// in and out of contact and the foot slides); the ground is 5e4 N/m and 500 N·s/m per
    /// sole corner (eight corners carry the 52 kg body).
    pub fn walk() -> Config3d {
        Config3d {
            gait: "walk".into(),
            rows: WALK_3D,
            gains: Gains {
                torso: Pd::paper(1000.0),
                hip: Pd::paper(300.0),
                knee: Pd::paper(300.0),
                ankle: Pd {
                    kp: 100.0,
                    kd: 3.0,
                    limit: 100.0,
                },
                waist: Pd::paper(1000.0),
                neck: Pd::paper(50.0),
                shoulder: Pd::paper(50.0),
                elbow: Pd::paper(20.0),
            },
            ground: Ground {
                stiffness: 5e4,
                damping: 500.0,
                friction: 0.8,
            },
            dt: 2e-4,
            gravity: 9.81,
            balance_feedback: true,
            heading: 0.0,
            pushes: vec![],
            fall_height: 0.55,
            fall_angle: 1.0,
            initial_speed: 0.0,
            elbow_target: 0.3,
            walk: true,
        }
    }

    /// Sets `name` to `value` (the CLI's `--set`).
    pub fn set(&mut self, name: &str, value: &str) -> Result<(), String> {
        let on = || match value {
            "on" | "true" | "1" => Ok(true),
            "off" | "false" | "0" => Ok(false),
            _ => Err(format!("simbicon 3d: {name} is on or off, got '{value}'")),
        };
        match name {
            "balance_feedback" => {
                self.balance_feedback = on()?;
                return Ok(());
            }
            "walk" => {
                self.walk = on()?;
                return Ok(());
            }
            _ => {}
        }
        let x: f64 = value
            .parse()
            .ok()
            .filter(|x: &f64| x.is_finite())
            .ok_or_else(|| format!("simbicon 3d: {name}: '{value}' is not a number"))?;
        let g = &mut self.gains;
        let pd = |p: &mut Pd, field: &str| -> Result<(), String> {
            match field {
                "kp" => p.kp = x,
                "kd" => p.kd = x,
                "limit" => p.limit = x,
                _ => return Err(format!("simbicon 3d: no parameter '{name}'")),
            }
            Ok(())
        };
        if let Some((group, field)) = name.split_once('.') {
            let p = match group {
                "torso" => &mut g.torso,
                "hip" => &mut g.hip,
                "knee" => &mut g.knee,
                "ankle" => &mut g.ankle,
                "waist" => &mut g.waist,
                "neck" => &mut g.neck,
                "shoulder" => &mut g.shoulder,
                "elbow" => &mut g.elbow,
                _ => return Err(format!("simbicon 3d: no parameter '{name}'")),
            };
            return pd(p, field);
        }
        match name {
            "dt" if x > 0.0 && x <= 2e-3 => self.dt = x,
            "dt" => return Err("simbicon 3d: dt must be in (0, 0.002] s".into()),
            "gravity" => self.gravity = x,
            "friction" => self.ground.friction = x,
            "ground_stiffness" => self.ground.stiffness = x,
            "ground_damping" => self.ground.damping = x,
            "heading" => self.heading = x,
            "fall_height" => self.fall_height = x,
            "fall_angle" => self.fall_angle = x,
            "initial_speed" => self.initial_speed = x,
            "elbow_target" => self.elbow_target = x,
            _ => {
                // s{k}_{field} (sagittal) or c{k}_{field} (coronal), k = 0, 1
                let (plane, rest) = name.split_at(1);
                let (k, field) = rest
                    .split_once('_')
                    .ok_or_else(|| format!("simbicon 3d: no parameter '{name}'"))?;
                let k: usize = k
                    .parse()
                    .ok()
                    .filter(|&k| k < 2)
                    .ok_or_else(|| format!("simbicon 3d: bad row in '{name}' (0 or 1)"))?;
                let r = match plane {
                    "s" => &mut self.rows[k].sagittal,
                    "c" => &mut self.rows[k].coronal,
                    _ => return Err(format!("simbicon 3d: no parameter '{name}'")),
                };
                match field {
                    "dt" => {
                        r.dt = Duration::Timed(x);
                        self.rows[k].coronal.dt = Duration::Timed(x);
                        self.rows[k].sagittal.dt = Duration::Timed(x);
                    }
                    _ => {
                        if !r.set(field, x) {
                            return Err(format!("simbicon 3d: no parameter '{name}'"));
                        }
                    }
                }
            }
        }
        Ok(())
    }
}

/// A new stance foot (a step), or the first at time 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Footfall3d {
    pub time: f64,
    /// 0: right, 1: left.
    pub leg: usize,
    /// The stance ankle's ground position (x, z) when the stance began (m).
    pub ankle: [f64; 2],
}

/// The controller's read-outs of the last step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Control3d {
    pub stance: usize,
    /// d and v of the balance feedback, (sagittal, coronal) (m, m/s).
    pub d: [f64; 2],
    pub v: [f64; 2],
    /// The swing hip's sagittal and lateral target angles with feedback (rad).
    pub swing: [f64; 2],
    /// The heading (rad).
    pub heading: f64,
    /// τ_torso (world, N·m).
    pub torso: DVec3,
}

/// The biped, its controller and the run's record.
#[derive(Clone, Debug)]
pub struct Walker3d {
    pub config: Config3d,
    pub body: Body3d,
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    ws: Workspace,
    qdd: Vec<f64>,
    /// The generalized forces of the last step (ball joints: the torque in the child's frame).
    pub tau: Vec<f64>,
    fext: Vec<Force>,
    pub bw: Vec<BodyWorld>,
    /// Tangential anchors (x, z) of each foot's corners in contact (`None`: off the ground).
    pub anchor: [[Option<[f64; 2]>; 4]; 2],
    /// The ground's force on each sole corner at the last contact pass (world, N; zero off
    /// the ground), and where the corner was (world, m): the balance chapter's support
    /// polygon and centre of pressure read them.
    pub corner_force: [[DVec3; 4]; 2],
    pub corner_point: [[DVec3; 4]; 2],
    pub steps: u64,
    pub state: usize,
    steps_in_state: u64,
    pub contact: [bool; 2],
    pub com: DVec3,
    pub com_v: DVec3,
    pub control: Control3d,
    pub transitions: Vec<Transition>,
    pub footfalls: Vec<Footfall3d>,
    /// Per push: its resolved start (s), once known.
    pub push_start: Vec<Option<f64>>,
    /// The largest |τ| of each joint of [`body3d::JOINT_NAMES`] so far (N·m).
    pub max_torque: [f64; 12],
    pub fall: Option<Fall>,
    pub stopped: Option<String>,
    pub hash: Fnv64,
    pub com0: DVec3,
}

/// The largest |q̇| before a run is stopped as a runaway.
pub const RUNAWAY: f64 = 1e3;

/// The rotation vector (axis × angle, angle in [0, π]) of `r`.
pub fn log_rot(r: DQuat) -> DVec3 {
    let r = if r.w < 0.0 { -r } else { r };
    let v = DVec3::new(r.x, r.y, r.z);
    let s = v.length();
    if s < 1e-12 {
        return 2.0 * v;
    }
    v * (2.0 * libm::atan2(s, r.w) / s)
}

/// Rotation by `a` rad about y.
pub fn rot_y(a: f64) -> DMat3 {
    let (s, c) = (libm::sin(a), libm::cos(a));
    DMat3::from_cols(DVec3::new(c, 0.0, -s), DVec3::Y, DVec3::new(s, 0.0, c))
}

/// Rotation by `a` rad about z.
pub fn rot_z(a: f64) -> DMat3 {
    let (s, c) = (libm::sin(a), libm::cos(a));
    DMat3::from_cols(DVec3::new(c, s, 0.0), DVec3::new(-s, c, 0.0), DVec3::Z)
}

/// Rotation by `a` rad about x.
pub fn rot_x(a: f64) -> DMat3 {
    let (s, c) = (libm::sin(a), libm::cos(a));
    DMat3::from_cols(DVec3::X, DVec3::new(0.0, c, s), DVec3::new(0.0, -s, c))
}

fn clamp_norm(t: DVec3, lim: f64) -> DVec3 {
    let n = t.length();
    if n > lim {
        t * (lim / n)
    } else {
        t
    }
}

impl Walker3d {
    /// The biped of `desc` standing, soles flat on y = 0, in state 0 (right leg in stance).
    pub fn new(config: Config3d, desc: &RagdollDesc) -> Result<Walker3d, String> {
        let body = Body3d::new(desc, config.gravity)?;
        Ok(Walker3d::with_body(config, body))
    }

    pub fn with_body(config: Config3d, body: Body3d) -> Walker3d {
        let m = &body.model;
        let mut q = m.zero_q();
        let mut qd = vec![0.0; m.nv];
        q[1] = body.stand_height;
        qd[0] = config.initial_speed;
        let ws = Workspace::new(m);
        let mut w = Walker3d {
            ws,
            qdd: vec![0.0; m.nv],
            tau: vec![0.0; m.nv],
            fext: vec![Force::ZERO; m.bodies.len()],
            bw: Vec::with_capacity(N_BODIES),
            anchor: [[None; 4]; 2],
            corner_force: [[DVec3::ZERO; 4]; 2],
            corner_point: [[DVec3::ZERO; 4]; 2],
            steps: 0,
            state: 0,
            steps_in_state: 0,
            contact: [false; 2],
            com: DVec3::ZERO,
            com_v: DVec3::ZERO,
            control: Control3d::default(),
            transitions: vec![Transition {
                time: 0.0,
                step: 0,
                state: 0,
                cause: Cause::Start,
            }],
            footfalls: vec![],
            push_start: config
                .pushes
                .iter()
                .map(|p| {
                    if p.phase.is_none() {
                        Some(p.time)
                    } else {
                        None
                    }
                })
                .collect(),
            max_torque: [0.0; 12],
            fall: None,
            stopped: None,
            hash: Fnv64::new(),
            com0: DVec3::ZERO,
            q,
            qd,
            body,
            config,
        };
        w.kinematics();
        w.com0 = w.com;
        let a = w.ankle(0);
        w.footfalls.push(Footfall3d {
            time: 0.0,
            leg: 0,
            ankle: [a.x, a.z],
        });
        w
    }

    pub fn time(&self) -> f64 {
        self.steps as f64 * self.config.dt
    }

    pub fn ended(&self) -> bool {
        self.fall.is_some() || self.stopped.is_some()
    }

    /// The row and the stance leg of state `s` (0, 1: right stance; 2, 3: left).
    pub fn row_of(&self, s: usize) -> (&Row3d, usize) {
        (&self.config.rows[s % 2], s / 2)
    }

    /// Ankle of leg `l` (world).
    pub fn ankle(&self, l: usize) -> DVec3 {
        self.bw[body3d::foot(l)].origin
    }

    /// Forward kinematics and the centre of mass.
    pub fn kinematics(&mut self) {
        world_bodies(&self.body.model, &self.q, &self.qd, &mut self.bw);
        let (mut c, mut v) = (DVec3::ZERO, DVec3::ZERO);
        for (b, w) in self.body.model.bodies.iter().zip(&self.bw) {
            c += b.mass * w.com;
            v += b.mass * w.v_com;
        }
        self.com = c / self.body.mass;
        self.com_v = v / self.body.mass;
    }

    /// The pelvis's heading (rad about y).
    pub fn heading(&self) -> f64 {
        let f = self.bw[body3d::PELVIS].rot.x_axis;
        libm::atan2(-f.z, f.x)
    }

    /// The ground's penalty forces on the sole corners (see the module documentation), into
    /// the feet's external forces; [`Walker3d::contact`], [`Walker3d::corner_force`] and
    /// [`Walker3d::corner_point`] say what touches. Reads the bodies of the last
    /// [`Walker3d::kinematics`].
    pub fn contacts(&mut self) {
        let g = self.config.ground;
        let corners = self.body.foot.corners();
        for l in 0..2 {
            let fb = body3d::foot(l);
            let w = self.bw[fb];
            let (mut f_sum, mut m_sum) = (DVec3::ZERO, DVec3::ZERO);
            let mut touching = false;
            for (c, &corner) in corners.iter().enumerate() {
                let r = w.rot * corner;
                let p = w.origin + r;
                let depth = -p.y;
                self.corner_point[l][c] = p;
                self.corner_force[l][c] = DVec3::ZERO;
                if depth <= 0.0 {
                    self.anchor[l][c] = None;
                    continue;
                }
                touching = true;
                let v = w.v_origin + w.omega.cross(r);
                let fnorm = (g.stiffness * depth - g.damping * v.y).max(0.0);
                let a = *self.anchor[l][c].get_or_insert([p.x, p.z]);
                let mut ft = [
                    -g.stiffness * (p.x - a[0]) - g.damping * v.x,
                    -g.stiffness * (p.z - a[1]) - g.damping * v.z,
                ];
                let mag = (ft[0] * ft[0] + ft[1] * ft[1]).sqrt();
                let cap = g.friction * fnorm;
                if mag > cap {
                    let s = if mag > 0.0 { cap / mag } else { 0.0 };
                    ft = [ft[0] * s, ft[1] * s];
                    // slide: the anchor where the spring alone gives the capped force
                    self.anchor[l][c] =
                        Some([p.x + ft[0] / g.stiffness, p.z + ft[1] / g.stiffness]);
                }
                let f = DVec3::new(ft[0], fnorm, ft[1]);
                self.corner_force[l][c] = f;
                f_sum += f;
                m_sum += r.cross(f);
            }
            self.contact[l] = touching;
            let rt = w.rot.transpose();
            self.fext[fb] = Force {
                ang: rt * m_sum,
                lin: rt * f_sum,
            };
        }
    }

    fn enter(&mut self, state: usize, cause: Cause) {
        let (_, old) = self.row_of(self.state);
        self.state = state;
        self.steps_in_state = 0;
        let t = self.time();
        self.transitions.push(Transition {
            time: t,
            step: self.steps,
            state,
            cause,
        });
        let (row, stance) = self.row_of(state);
        let row = *row;
        if stance != old {
            let a = self.ankle(stance);
            self.footfalls.push(Footfall3d {
                time: t,
                leg: stance,
                ankle: [a.x, a.z],
            });
        }
        if state == 0 {
            let dt0 = match row.sagittal.dt {
                Duration::Timed(d) => d,
                Duration::FootContact => 0.0,
            };
            for (i, p) in self.config.pushes.iter().enumerate() {
                if let (None, Some(ph)) = (self.push_start[i], p.phase) {
                    if p.time <= t + 1e-12 {
                        self.push_start[i] = Some(t + ph * dt0);
                    }
                }
            }
        }
    }

    fn fsm(&mut self) {
        for _ in 0..=4 {
            let (row, stance) = self.row_of(self.state);
            let next = (self.state + 1) % 4;
            match row.sagittal.dt {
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

    /// The push under way at `t`: (lateral, sagittal) N.
    pub fn push_at(&self, t: f64) -> [f64; 2] {
        let mut f = [0.0; 2];
        for (p, s) in self.config.pushes.iter().zip(&self.push_start) {
            if let Some(s) = *s {
                if t >= s && t < s + p.duration {
                    f[0] += p.lateral;
                    f[1] += p.sagittal;
                }
            }
        }
        f
    }

    fn check_fall(&mut self) {
        let pel = &self.bw[body3d::PELVIS];
        let h = pel.origin.y;
        let tilt = libm::acos(pel.rot.y_axis.y.clamp(-1.0, 1.0));
        let reason = if h < self.config.fall_height {
            format!(
                "the pelvis is {h:.3} m above the ground (< {} m)",
                self.config.fall_height
            )
        } else if tilt > self.config.fall_angle {
            format!(
                "the pelvis is {tilt:.3} rad from upright (> {} rad)",
                self.config.fall_angle
            )
        } else {
            return;
        };
        let t = self.time();
        let push = (0..self.config.pushes.len()).rev().find(|&i| {
            self.push_start[i]
                .is_some_and(|s| t >= s && t < s + self.config.pushes[i].duration + 4.0)
        });
        self.fall = Some(Fall {
            time: t,
            state: self.state,
            reason,
            push,
        });
    }

    /// PD of a ball joint toward the relative rotation `target` (child frame torque).
    fn ball_pd(&self, body: usize, target: DMat3, pd: &Pd) -> DVec3 {
        let b = &self.body.model.bodies[body];
        let (k, v) = (b.q_index, b.v_index);
        let r = ball_quat(&self.q, k);
        let err = log_rot(r.conjugate() * DQuat::from_mat3(&target));
        let w = DVec3::new(self.qd[v], self.qd[v + 1], self.qd[v + 2]);
        clamp_norm(pd.kp * err - pd.kd * w, pd.limit)
    }

    fn set_ball(&mut self, body: usize, t: DVec3, joint: usize) {
        let v = self.body.model.bodies[body].v_index;
        self.tau[v..v + 3].copy_from_slice(&t.to_array());
        self.max_torque[joint] = self.max_torque[joint].max(t.length());
    }

    fn hinge_pd(&mut self, body: usize, target: f64, pd: &Pd, joint: usize) {
        let b = &self.body.model.bodies[body];
        let (k, v) = (b.q_index, b.v_index);
        let t = (pd.kp * (target - self.q[k]) - pd.kd * self.qd[v]).clamp(-pd.limit, pd.limit);
        self.tau[v] = t;
        self.max_torque[joint] = self.max_torque[joint].max(t.abs());
    }

    /// The statue: every joint's local PD toward the rest pose.
    fn hold(&mut self) {
        let g = self.config.gains;
        let groups = [
            g.waist, g.neck, g.shoulder, g.elbow, g.shoulder, g.elbow, g.hip, g.knee, g.ankle,
            g.hip, g.knee, g.ankle,
        ];
        for (j, (&b, pd)) in JOINT_BODIES.iter().zip(&groups).enumerate() {
            if self.is_ball(b) {
                let t = self.ball_pd(b, DMat3::IDENTITY, pd);
                self.set_ball(b, t, j);
            } else {
                self.hinge_pd(b, 0.0, pd, j);
            }
        }
    }

    fn control(&mut self) {
        if !self.config.walk {
            self.hold();
            return;
        }
        let (row, st) = self.row_of(self.state);
        let row = *row;
        let sw = 1 - st;
        let c = &self.config;
        let g = c.gains;
        let psi = self.heading();
        let hd = rot_y(psi);
        let (fwd, right) = (hd.x_axis, hd.z_axis);
        let rel = self.com - self.ankle(st);
        let d = [rel.dot(fwd), rel.dot(right)];
        let v = [self.com_v.dot(fwd), self.com_v.dot(right)];
        let (s, cor) = (row.sagittal, row.coronal);
        let fb = if c.balance_feedback { 1.0 } else { 0.0 };
        // outward is +right for the right leg, −right for the left
        let out_sw = if sw == 0 { 1.0 } else { -1.0 };
        let theta = s.swh + fb * (s.cd * d[0] + s.cv * v[0]);
        let alpha = out_sw * cor.swh + fb * (cor.cd * d[1] + cor.cv * v[1]);
        // torso: the pelvis upright at the desired heading, leaning by tor
        let out_st = -out_sw;
        let pel = self.bw[body3d::PELVIS];
        let target_pel = rot_y(c.heading) * rot_z(s.tor) * rot_x(-out_st * cor.tor);
        let e = log_rot(DQuat::from_mat3(&(target_pel * pel.rot.transpose())));
        let tau_torso = g.torso.kp * e - g.torso.kd * pel.omega;
        // swing thigh in the world (heading frame)
        let thigh_sw = self.bw[body3d::thigh(sw)];
        let target_sw = hd * rot_z(theta) * rot_x(-alpha);
        let e = log_rot(DQuat::from_mat3(&(target_sw * thigh_sw.rot.transpose())));
        let tau_sw = clamp_norm(g.hip.kp * e - g.hip.kd * thigh_sw.omega, g.hip.limit);
        let tau_st = clamp_norm(-tau_torso - tau_sw, g.hip.limit);
        let thigh_st = self.bw[body3d::thigh(st)];
        let (t_sw, t_st) = (
            thigh_sw.rot.transpose() * tau_sw,
            thigh_st.rot.transpose() * tau_st,
        );
        self.set_ball(body3d::thigh(sw), t_sw, 6 + 3 * sw);
        self.set_ball(body3d::thigh(st), t_st, 6 + 3 * st);
        // knees
        self.hinge_pd(body3d::shank(sw), s.swk, &g.knee, 7 + 3 * sw);
        self.hinge_pd(body3d::shank(st), s.stk, &g.knee, 7 + 3 * st);
        // ankles, relative to the shank: sagittal, then lateral (outward positive)
        let t = self.ball_pd(
            body3d::foot(sw),
            rot_z(s.swa) * rot_x(-out_sw * cor.swa),
            &g.ankle,
        );
        self.set_ball(body3d::foot(sw), t, 8 + 3 * sw);
        let t = self.ball_pd(
            body3d::foot(st),
            rot_z(s.sta) * rot_x(-out_st * cor.sta),
            &g.ankle,
        );
        self.set_ball(body3d::foot(st), t, 8 + 3 * st);
        // upper body: held at the rest pose
        let t = self.ball_pd(body3d::CHEST, DMat3::IDENTITY, &g.waist);
        self.set_ball(body3d::CHEST, t, 0);
        let t = self.ball_pd(body3d::NECK, DMat3::IDENTITY, &g.neck);
        self.set_ball(body3d::NECK, t, 1);
        for side in 0..2 {
            let ua = body3d::upper_arm(side);
            let t = self.ball_pd(ua, DMat3::IDENTITY, &g.shoulder);
            self.set_ball(ua, t, 2 + 2 * side);
            let et = self.config.elbow_target;
            self.hinge_pd(ua + 1, et, &g.elbow, 3 + 2 * side);
        }
        self.control = Control3d {
            stance: st,
            d,
            v,
            swing: [theta, alpha],
            heading: psi,
            torso: tau_torso,
        };
    }

    /// One time step. Does nothing once the run has ended.
    pub fn step(&mut self) {
        if self.ended() {
            return;
        }
        self.kinematics();
        self.contacts();
        self.check_fall();
        if self.fall.is_some() {
            return;
        }
        if self.config.walk {
            self.fsm();
        }
        self.control();
        // the push, at the chest's centre of mass
        let [fl, fs] = self.push_at(self.time());
        let chest = self.bw[body3d::CHEST];
        self.fext[body3d::CHEST] = if fl != 0.0 || fs != 0.0 {
            let hd = rot_y(self.control.heading);
            let f = chest.rot.transpose() * (hd.x_axis * fs + hd.z_axis * fl);
            Force {
                ang: self.body.chest_com.cross(f),
                lin: f,
            }
        } else {
            Force::ZERO
        };
        self.integrate();
        self.steps_in_state += 1;
        for &x in self.q.iter().chain(&self.qd) {
            self.hash.write_f64(x);
        }
        self.hash.write_u64(self.state as u64);
        if let Some(i) = (0..self.qd.len()).find(|&i| !self.qd[i].is_finite()) {
            self.stopped = Some(format!(
                "non-finite state (rate {i}) at t = {:.4} s",
                self.time()
            ));
        } else if let Some(i) = (0..self.qd.len()).find(|&i| self.qd[i].abs() > RUNAWAY) {
            self.stopped = Some(format!(
                "runaway: |q̇[{i}]| = {:.3e} > {RUNAWAY} at t = {:.4} s",
                self.qd[i].abs(),
                self.time()
            ));
        }
    }

    /// The dynamics of one step from the generalized forces [`Walker3d::tau`] and the
    /// external forces [`Walker3d::set_external`] (and the contacts') : ABA, then symplectic
    /// Euler, `q̇ += h q̈; q ← q ⊕ h q̇`; counts the step.
    pub fn integrate(&mut self) {
        let m = &self.body.model;
        aba(
            m,
            &self.q,
            &self.qd,
            &self.tau,
            &self.fext,
            &mut self.ws,
            &mut self.qdd,
        );
        let h = self.config.dt;
        for (v, a) in self.qd.iter_mut().zip(&self.qdd) {
            *v += h * a;
        }
        advance(m, &mut self.q, &self.qd, h);
        self.steps += 1;
    }

    /// The external force on body `b` (body frame, about its origin) for the next
    /// [`Walker3d::integrate`]; the feet's are the contacts'.
    pub fn set_external(&mut self, b: usize, f: Force) {
        self.fext[b] = f;
    }

    /// The external force on body `b` now (body frame).
    pub fn external(&self, b: usize) -> Force {
        self.fext[b]
    }

    /// Steps until `seconds` more of simulated time or the end of the run.
    pub fn run_for(&mut self, seconds: f64) {
        let n = (seconds / self.config.dt).round() as u64;
        let end = self.steps + n;
        while self.steps < end && !self.ended() {
            self.step();
        }
    }

    /// The centre of mass's forward distance from its start (m), at the last kinematics.
    pub fn distance(&self) -> f64 {
        self.com.x - self.com0.x
    }

    /// Which joints move which bodies (for the read-outs).
    pub fn joint_bodies() -> [usize; 12] {
        JOINT_BODIES
    }

    /// Whether body `i` turns on a ball joint.
    pub fn is_ball(&self, i: usize) -> bool {
        self.body.model.bodies[i].joint == Joint::Ball
    }
}
