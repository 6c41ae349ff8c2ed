//! Conversions between the f64 glam types of the descriptions and rapier's f32 ones, and the
//! joint-rotation helpers shared by the limit rows, go limp and the projection: all maths in
//! `libm` or plain arithmetic, so that WASM and native agree bit for bit.

use glam::{DQuat, DVec3, Quat, Vec3};
use rapier3d::prelude::*;

use super::super::build::JointDesc;

pub(super) fn v3(v: DVec3) -> Vec3 {
    Vec3::new(v.x as f32, v.y as f32, v.z as f32)
}

pub(super) fn q4(q: DQuat) -> Quat {
    Quat::from_xyzw(q.x as f32, q.y as f32, q.z as f32, q.w as f32).normalize()
}

pub(super) fn dv(v: Vec3) -> DVec3 {
    DVec3::new(v.x as f64, v.y as f64, v.z as f64)
}

pub(super) fn dq(q: Quat) -> DQuat {
    DQuat::from_xyzw(q.x as f64, q.y as f64, q.z as f64, q.w as f64)
}

/// The joint frames of `jd` in the world (parent's, child's) and the joint rotation between
/// them, `q = fp⁻¹ fc` with `q_w ≥ 0`.
pub(super) fn joint_frames(
    bp: &RigidBody,
    bc: &RigidBody,
    jd: &JointDesc,
) -> (DQuat, DQuat, DQuat) {
    let fp = dq(*bp.rotation()) * jd.frame_parent;
    let fc = dq(*bc.rotation()) * jd.frame_child;
    let q = (fp.inverse() * fc).normalize();
    (fp, fc, if q.w < 0.0 { -q } else { q })
}

/// Unit axis and angle (rad, in [0, π]) of the shortest rotation `q` or `−q` stands for;
/// `None` for (nearly) no rotation. `libm`, as all maths here: WASM = native.
pub(super) fn axis_angle(q: DQuat) -> Option<(DVec3, f64)> {
    let q = if q.w < 0.0 { -q } else { q };
    let v = DVec3::new(q.x, q.y, q.z);
    let sn = v.length();
    (sn >= 1e-12).then(|| (v / sn, 2.0 * libm::atan2(sn, q.w)))
}

/// Turns a multibody ball joint by `d` (joint frame of the parent, on the left of its
/// rotation, which is how rapier keeps it): its coordinates move by d's rotation vector.
pub(super) fn turn_ball(joint: &mut MultibodyJoint, d: DQuat) {
    if let Some((axis, angle)) = axis_angle(d.normalize()) {
        let s = axis * angle;
        joint.apply_displacement(&[s.x as f32, s.y as f32, s.z as f32]);
    }
}

pub(super) fn pose(p: DVec3, q: DQuat) -> Pose {
    Pose::from_parts(v3(p), q4(q))
}
