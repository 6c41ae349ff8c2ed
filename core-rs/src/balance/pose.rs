//! What the controllers share about the body: the joints' PD gains (pd_tracking's formula),
//! the PD law, the whole-body centre of mass and its Jacobian, and the leg's inverse
//! kinematics.

use glam::{DMat3, DQuat, DVec3};

use crate::articulated::dynamics::{world_bodies, BodyWorld};
use crate::articulated::model::{ball_quat, Joint, Model};
use crate::pd_tracking::gains::{joint_gains, GroupScale, JointGroup};
use crate::pd_tracking::pd::PdGains;
use crate::simbicon::body3d::{self, Body3d, JOINT_BODIES};
use crate::simbicon::walker3d::{log_rot, rot_z};

/// The actuated joints (indices into [`JOINT_BODIES`]).
pub const WAIST: usize = 0;
pub const NECK: usize = 1;
/// Shoulder of side `s` (0 right, 1 left); the elbow is the next.
pub const fn shoulder(s: usize) -> usize {
    2 + 2 * s
}
/// Hip of leg `l`; knee +1, ankle +2.
pub const fn hip(l: usize) -> usize {
    6 + 3 * l
}

/// The pd_tracking group of each actuated joint.
pub const GROUPS: [JointGroup; 12] = [
    JointGroup::Spine,
    JointGroup::Neck,
    JointGroup::Shoulders,
    JointGroup::Elbows,
    JointGroup::Shoulders,
    JointGroup::Elbows,
    JointGroup::Hips,
    JointGroup::Knees,
    JointGroup::Ankles,
    JointGroup::Hips,
    JointGroup::Knees,
    JointGroup::Ankles,
];

/// Whether body `b` is `j` or below it.
pub fn in_subtree(m: &Model, j: usize, mut b: usize) -> bool {
    loop {
        if b == j {
            return true;
        }
        match m.bodies[b].parent {
            Some(p) => b = p,
            None => return false,
        }
    }
}

/// The inertia tensor's diagonal (x, y, z of the world at the rest pose) about the origin of
/// body `j` of the bodies `pick` selects.
fn inertia_about(m: &Model, bw: &[BodyWorld], j: usize, pick: &dyn Fn(usize) -> bool) -> DVec3 {
    let p = bw[j].origin;
    let mut d = DVec3::ZERO;
    for (i, (b, w)) in m.bodies.iter().zip(bw).enumerate() {
        if !pick(i) || b.mass == 0.0 {
            continue;
        }
        let r = w.com - p;
        let own = w.rot * b.inertia * w.rot.transpose();
        d += DVec3::new(own.x_axis.x, own.y_axis.y, own.z_axis.z)
            + b.mass
                * DVec3::new(
                    r.y * r.y + r.z * r.z,
                    r.x * r.x + r.z * r.z,
                    r.x * r.x + r.y * r.y,
                );
    }
    d
}

/// One joint's gains, per axis of the child frame (a hinge uses z).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisGains {
    pub kp: DVec3,
    pub kd: DVec3,
    /// Limit of the torque's norm (N·m).
    pub limit: f64,
}

/// Stability margin of the explicit PD: per axis, `(kp + k_g)·dt²/I + 2·(kd + c_g)·dt/I ≤
/// 4·SAFETY` (see [`crate::pd_tracking::gains::explicit_dt_limit`]), with `I` the inertia
/// the joint drives alone and `k_g`, `c_g` the ground's stiffness and damping about a
/// planted ankle (the sole corners' springs).
pub const SAFETY: f64 = 0.9;

/// The gains of pd_tracking's formula for inertia `i` (per axis), capped at the explicit
/// stability limit for the inertia `light` the joint drives alone, with the ground's
/// `(stiffness, damping)` about the joint (kp to half of what is left, then kd).
fn capped(
    group: JointGroup,
    s: &GroupScale,
    i: DVec3,
    light: DVec3,
    mass: f64,
    dt: f64,
    ground: (DVec3, DVec3),
) -> AxisGains {
    let mut kp = [0.0; 3];
    let mut kd = [0.0; 3];
    let mut limit = 0.0;
    for a in 0..3 {
        let g: PdGains = joint_gains(group, s, i[a], mass);
        limit = g.tau_max;
        let il = light[a].max(1e-9);
        let (mut p, mut d) = (g.kp, g.kd);
        let budget = (4.0 * SAFETY * il - ground.0[a] * dt * dt - 2.0 * ground.1[a] * dt).max(0.0);
        if p * dt * dt > 0.5 * budget {
            p = 0.5 * budget / (dt * dt);
        }
        let left = budget - p * dt * dt;
        if 2.0 * d * dt > left {
            d = left / (2.0 * dt);
        }
        kp[a] = p;
        kd[a] = d;
    }
    AxisGains {
        kp: DVec3::from(kp),
        kd: DVec3::from(kd),
        limit,
    }
}

/// Every joint's gains: `free` when what it drives is the part below it (pd_tracking's I, the
/// subtree's), `planted` for a leg whose foot is on the ground (I of everything above: with the
/// foot planted, the ankle, knee and hip turn the rest of the body).
#[derive(Clone, Debug, PartialEq)]
pub struct Gains {
    pub free: [AxisGains; 12],
    pub planted: [AxisGains; 12],
    /// The inertias (per world axis at rest, kg·m²) each used: below and above.
    pub inertia_below: [DVec3; 12],
    pub inertia_above: [DVec3; 12],
}

impl Gains {
    /// The gains of `body` for the PD's ω, ζ and torque multiplier, the time step and the
    /// ground's stiffness and damping per sole corner.
    pub fn new(
        body: &Body3d,
        omega: f64,
        zeta: f64,
        torque_scale: f64,
        dt: f64,
        ground: (f64, f64),
    ) -> Gains {
        // the sole corners' springs and dampers about the ankle, per axis of the foot frame
        let mut lever = DVec3::ZERO;
        for c in body.foot.corners() {
            lever += DVec3::new(
                c.y * c.y + c.z * c.z,
                c.x * c.x + c.z * c.z,
                c.x * c.x + c.y * c.y,
            );
        }
        let on_ground = (ground.0 * lever, ground.1 * lever);
        let none = (DVec3::ZERO, DVec3::ZERO);
        let m = &body.model;
        let mut q = m.zero_q();
        q[1] = body.stand_height;
        let mut bw = Vec::new();
        world_bodies(m, &q, &vec![0.0; m.nv], &mut bw);
        let mut below = [DVec3::ZERO; 12];
        let mut above = [DVec3::ZERO; 12];
        let mut free = [AxisGains {
            kp: DVec3::ZERO,
            kd: DVec3::ZERO,
            limit: 0.0,
        }; 12];
        let mut planted = free;
        for (k, &j) in JOINT_BODIES.iter().enumerate() {
            below[k] = inertia_about(m, &bw, j, &|b| in_subtree(m, j, b));
            above[k] = inertia_about(m, &bw, j, &|b| !in_subtree(m, j, b));
            let g = GROUPS[k];
            let d = g.defaults();
            let s = GroupScale {
                kp: (omega / d.omega).powi(2),
                kd: omega * zeta / (d.omega * d.zeta),
                tau: torque_scale,
            };
            free[k] = capped(g, &s, below[k], below[k], body.mass, dt, none);
            let ankle = k == hip(0) + 2 || k == hip(1) + 2;
            planted[k] = if k >= hip(0) {
                capped(
                    g,
                    &s,
                    above[k],
                    below[k],
                    body.mass,
                    dt,
                    if ankle { on_ground } else { none },
                )
            } else {
                free[k]
            };
        }
        Gains {
            free,
            planted,
            inertia_below: below,
            inertia_above: above,
        }
    }
}

/// A joint's local rotation now (a hinge's about its z axis).
pub fn joint_rot(m: &Model, q: &[f64], b: usize) -> DQuat {
    let body = &m.bodies[b];
    match body.joint {
        Joint::Ball => ball_quat(q, body.q_index),
        _ => DQuat::from_rotation_z(q[body.q_index]),
    }
}

/// Writes the local rotation `r` of joint body `b` into `q` (a hinge takes r's angle about z).
pub fn set_joint_rot(m: &Model, q: &mut [f64], b: usize, r: DQuat) {
    let body = &m.bodies[b];
    let k = body.q_index;
    match body.joint {
        Joint::Ball => q[k..k + 4].copy_from_slice(&[r.x, r.y, r.z, r.w]),
        _ => q[k] = hinge_angle(r),
    }
}

/// The angle about z of a rotation (a hinge's target).
pub fn hinge_angle(r: DQuat) -> f64 {
    let r = if r.w < 0.0 { -r } else { r };
    2.0 * libm::atan2(r.z, r.w)
}

/// The PD torque of joint body `b` toward the local rotation `target` (child frame), plus
/// `extra`, its norm clamped to the limit; written into `tau`.
pub fn pd(
    m: &Model,
    q: &[f64],
    qd: &[f64],
    b: usize,
    target: DQuat,
    g: &AxisGains,
    extra: DVec3,
) -> DVec3 {
    let body = &m.bodies[b];
    let (k, v) = (body.q_index, body.v_index);
    match body.joint {
        Joint::Ball => {
            let err = log_rot(ball_quat(q, k).conjugate() * target);
            let w = DVec3::new(qd[v], qd[v + 1], qd[v + 2]);
            crate::pd_tracking::pd::clamp_norm(g.kp * err - g.kd * w + extra, g.limit)
        }
        _ => {
            let t = g.kp.z * (hinge_angle(target) - q[k]) - g.kd.z * qd[v] + extra.z;
            DVec3::new(0.0, 0.0, t.clamp(-g.limit, g.limit))
        }
    }
}

/// Centre of mass and its velocity of the bodies `bw`.
pub fn com_of(m: &Model, bw: &[BodyWorld]) -> (DVec3, DVec3) {
    let (mut c, mut v, mut s) = (DVec3::ZERO, DVec3::ZERO, 0.0);
    for (b, w) in m.bodies.iter().zip(bw) {
        c += b.mass * w.com;
        v += b.mass * w.v_com;
        s += b.mass;
    }
    (c / s, v / s)
}

/// The COM Jacobian column of rotation about world axis `a` at joint body `j`: `planted` for a
/// leg joint whose foot is fixed (the rest of the body turns the other way about the joint),
/// otherwise the subtree turns (the pelvis fixed).
pub fn com_column(m: &Model, bw: &[BodyWorld], j: usize, a: DVec3, planted: bool) -> DVec3 {
    let p = bw[j].origin;
    let mut s = DVec3::ZERO;
    let mut mass = 0.0;
    for (i, (b, w)) in m.bodies.iter().zip(bw).enumerate() {
        mass += b.mass;
        if in_subtree(m, j, i) != planted {
            s += b.mass * a.cross(w.com - p);
        }
    }
    if planted {
        -s / mass
    } else {
        s / mass
    }
}

/// The world axes of the child frame of joint body `b` that it turns about (a hinge: z only).
pub fn joint_axes(m: &Model, bw: &[BodyWorld], b: usize) -> Vec<(usize, DVec3)> {
    let r = bw[b].rot;
    match m.bodies[b].joint {
        Joint::Ball => vec![(0, r.x_axis), (1, r.y_axis), (2, r.z_axis)],
        _ => vec![(2, r.z_axis)],
    }
}

/// Leg `l`'s local targets (hip, knee, ankle) that put its ankle at `ankle` (world) with the
/// foot flat and pointing along `heading` (a rotation about y), from the bodies `bw`.
pub fn leg_ik(
    body: &Body3d,
    bw: &[BodyWorld],
    l: usize,
    ankle: DVec3,
    heading: DMat3,
) -> [DQuat; 3] {
    let m = &body.model;
    let l1 = m.bodies[body3d::shank(l)].origin.length();
    let l2 = m.bodies[body3d::foot(l)].origin.length();
    let hipw = bw[body3d::thigh(l)].origin;
    let d = ankle - hipw;
    let len = d.length().clamp(0.3 * (l1 + l2), 0.999 * (l1 + l2));
    let c = ((l1 * l1 + l2 * l2 - len * len) / (2.0 * l1 * l2)).clamp(-1.0, 1.0);
    let kappa = std::f64::consts::PI - libm::acos(c);
    // the ankle in the thigh frame with the knee bent by −κ
    let at = DVec3::new(-l2 * libm::sin(kappa), -l1 - l2 * libm::cos(kappa), 0.0);
    let h = DQuat::from_mat3(&heading);
    let from = (h * at).normalize();
    let to = if d.length() > 1e-9 {
        d.normalize()
    } else {
        -DVec3::Y
    };
    let thigh_w = DQuat::from_rotation_arc(from, to) * h;
    let pel = DQuat::from_mat3(&bw[body3d::PELVIS].rot);
    let hip_local = pel.conjugate() * thigh_w;
    let shank_w = thigh_w * DQuat::from_mat3(&rot_z(-kappa));
    let ankle_local = shank_w.conjugate() * h;
    [hip_local, DQuat::from_rotation_z(-kappa), ankle_local]
}
