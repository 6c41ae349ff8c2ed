//! Joint-limit projection after each step: joints still past their limits are turned back
//! inside (multibody ball joints only outside impacts), since the velocity-level limit rows
//! cannot free a joint jammed by ground contact and friction.

use glam::DQuat;
use rapier3d::prelude::*;

use super::super::build::{clamp_box, JointKind};
use super::maths::{axis_angle, dq, dv, joint_frames, pose, turn_ball, v3};
use super::{JointHandle, RagdollWorld};

/// Impulse joints past their limits by more than this (rad, [`RagdollDesc::limit_violation`])
/// are projected back after the step ([`RagdollWorld::project_limits`]). A hinge carries a
/// small solver error on its locked axes under load (the per-axis measure magnifies it near
/// full flexion, by 1/cos(θ/2)): projecting that error every step fights the contacts and
/// keeps landed ragdolls rocking, so the tolerance sits above it; at 0.025 rad ragdolls settle
/// as often as without projection (docs/benchmarks.md, ragdoll joint limits).
///
/// [`RagdollDesc::limit_violation`]: crate::common::physics::RagdollDesc::limit_violation
const PROJECT_TOL: f64 = 0.025;
/// How far the projection turns a joint in one step at most (rad): a jammed foot must be
/// turned out in one go, or the solver pushes it back between steps.
const PROJECT_STEP: f64 = 1.0;

/// Per axis, bounds on the ratio `q_a / q_w` of a joint rotation (`q_w > 0`) inside which
/// its angle `2·atan2(q_a, q_w)` lies more than [`PROJECT_TOL`] − 1e-6 rad from the limit box's
/// outside: a joint with every ratio strictly inside is certainly not projected, without
/// its three `atan2`. The 1e-6 rad margin is many orders above the rounding of `atan2` and
/// `tan`, so the test never skips a joint the exact measure would project.
pub(super) fn project_bounds(lo: &[f64; 3], hi: &[f64; 3]) -> [[f64; 2]; 3] {
    let tol = PROJECT_TOL - 1e-6;
    let half = std::f64::consts::FRAC_PI_2;
    let mut b = [[0.0; 2]; 3];
    for a in 0..3 {
        let (l, h) = (0.5 * (lo[a] - tol), 0.5 * (hi[a] + tol));
        // past a half-turn the ratio is no longer monotonic in the angle: never skip there
        b[a] = if l > -half && h < half && l < h {
            [libm::tan(l), libm::tan(h)]
        } else {
            [f64::INFINITY, f64::NEG_INFINITY]
        };
    }
    b
}

/// Multibody joints are projected only while every body of their ragdoll turns slower than
/// this (rad/s): a joint turned in the middle of an impact keeps its velocity and comes back
/// out faster. Projected through impacts, the corpus' thin test rod (twist inertia 1/1000 of
/// its swing inertia) went non-finite and a 23-joint spine chain dropped from 0.6 m ran away
/// at 4000 m/s; with this guard, no ragdoll passed 20 m/s over ten perturbed settle scenes
/// (docs/benchmarks.md, "Ragdoll: multibody joint-limit projection").
const MB_REST_SPIN: f64 = 10.0;

impl RagdollWorld {
    /// Joint-limit projection after the solver (the position-level pass PhysX calls joint
    /// projection, Box2D's non-linear Gauss–Seidel position step): every joint more than
    /// [`PROJECT_TOL`] past its limits ([`RagdollDesc::limit_violation`]) turns to the nearest
    /// rotation inside them ([`clamp_box`]; at most [`PROJECT_STEP`] in one step). The child's
    /// whole subtree turns rigidly about the joint's anchor, so no other joint of the tree
    /// moves. The velocity-level limits alone left joints jammed past their limits where
    /// ground contact and friction hold both bodies (a foot folded under the shin after a
    /// landing).
    /// - Impulse joints: the subtree's bodies are turned, and their velocities with them. In
    ///   `tests/ragdoll.rs`, 12 of the 668 library and corpus joints ended more than 0.05 rad
    ///   out after 3 s, worst 0.81 rad; with the projection none (worst 0.024), for drops of
    ///   0.15 to 0.6 m, 4 iterations and friction 0.5 as well.
    /// - Multibody ball joints: the joint's own rotation is turned (rapier's joint
    ///   coordinates, its relative velocity kept) and forward kinematics places the subtree;
    ///   only outside impacts ([`MB_REST_SPIN`]). Hinges have one degree of
    ///   freedom, which rapier limits exactly.
    ///
    /// [`RagdollDesc::limit_violation`]: crate::common::physics::RagdollDesc::limit_violation
    pub(super) fn project_limits(&mut self) {
        let mut moved = Vec::new();
        let mut multibodies: Vec<MultibodyJointHandle> = Vec::new();
        for (r, inst) in self.ragdolls.iter().enumerate() {
            // multibody joints are turned only outside impacts (see `MB_REST_SPIN`)
            let at_rest = inst.multibody
                && inst
                    .bodies
                    .iter()
                    .all(|&h| dv(self.world.bodies[h].angvel()).length() <= MB_REST_SPIN);
            for (k, jd) in inst.desc.joints.iter().enumerate() {
                let multibody = match inst.joints[k] {
                    JointHandle::Impulse(_) => None,
                    // a multibody hinge has one degree of freedom, limited exactly by rapier
                    JointHandle::Multibody(h) if jd.kind == JointKind::Ball => Some(h),
                    _ => continue,
                };
                let bp = &self.world.bodies[inst.bodies[jd.parent]];
                let bc = &self.world.bodies[inst.bodies[jd.child]];
                let (fp, fc, q) = joint_frames(bp, bc, jd);
                if multibody.is_some() && !at_rest {
                    continue;
                }
                let b = &inst.project_bounds[k];
                let ratio = [q.x / q.w, q.y / q.w, q.z / q.w];
                if q.w > 0.0 && (0..3).all(|a| b[a][0] < ratio[a] && ratio[a] < b[a][1]) {
                    continue; // certainly within PROJECT_TOL (see `project_bounds`)
                }
                if inst.desc.limit_violation(k, q) <= PROJECT_TOL {
                    continue;
                }
                moved.push((r, k));
                // the correction (joint frame, right of q): unit axis and angle
                let (lo, hi) = jd.limits.boxed();
                let Some((axis, angle)) = axis_angle(q.inverse() * clamp_box(q, &lo, &hi)) else {
                    continue;
                };
                let half = 0.5 * angle.min(PROJECT_STEP);
                let a = axis * libm::sin(half);
                let target = (q * DQuat::from_xyzw(a.x, a.y, a.z, libm::cos(half))).normalize();
                if let Some(h) = multibody {
                    // reduced coordinates: the joint's rotation (rapier keeps it in the
                    // parent's joint frame) turns by target·q⁻¹, on the left; its velocity
                    // (relative, same frame) stays; forward kinematics moves the subtree below
                    let Some((mb, id)) = self.world.multibody_joints.get_mut(h) else {
                        continue;
                    };
                    let Some(link) = mb.link_mut(id) else {
                        continue;
                    };
                    turn_ball(&mut link.joint, target * q.inverse());
                    if !multibodies.contains(&h) {
                        multibodies.push(h);
                    }
                    continue;
                }
                // world turn d with d·fc = fp·target, about the parent's anchor
                let d = (fp * target * fc.inverse()).normalize();
                let anchor = dv(bp.translation()) + dq(*bp.rotation()) * jd.anchor_parent;
                for &b in &inst.subtree[k] {
                    let rb = &mut self.world.bodies[inst.bodies[b]];
                    let p = anchor + d * (dv(rb.translation()) - anchor);
                    let r = (d * dq(*rb.rotation())).normalize();
                    let (lv, av) = (d * dv(rb.linvel()), d * dv(rb.angvel()));
                    rb.set_position(pose(p, r), true);
                    rb.set_linvel(v3(lv), true);
                    rb.set_angvel(v3(av), true);
                }
            }
        }
        // the turned multibodies' links take their poses from the joints; `set_position` (not
        // rapier's `update_rigid_bodies`) so that their colliders move with them before the
        // next collision detection
        for h in multibodies {
            let Some((mb, _)) = self.world.multibody_joints.get_mut(h) else {
                continue;
            };
            mb.forward_kinematics(&self.world.bodies, true);
            for link in mb.links() {
                let p = *link.local_to_world();
                self.world.bodies[link.rigid_body_handle()].set_position(p, true);
            }
        }
        // the joint's limit rows were linearised at its rotation before the turn: the next
        // step sets them again (no row set has every bit, see `update_limits`)
        for (r, k) in moved {
            if let Some(lj) = self.ragdolls[r].limits[k].as_mut() {
                lj.at = Some((DQuat::IDENTITY, u8::MAX));
            }
        }
    }
}
