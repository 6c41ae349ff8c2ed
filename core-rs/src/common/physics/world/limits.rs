//! Ball-joint limits as rows of a limit-only impulse joint, linearised before each step at
//! the joint's current rotation ([`RagdollWorld::update_limits`]): rapier's own limits do not
//! hold the per-axis box of the descriptions (impulse joints) or do not measure it at all
//! (multibody joints).
//!
//! The limit region is the per-axis box `lo_a ≤ θ_a ≤ hi_a` with
//! `θ_a = 2·atan2(q_a, q_w)` in the joint frame ([`RagdollDesc::limit_violation`]).
//! - Impulse formulation: rapier's own per-axis angular limits on the joint, plus the limit
//!   rows below on a limit-only joint. rapier's limits measure that `θ_a` (every substep) but
//!   push along the fixed joint-frame axis `a` and hold only the velocity along it, while
//!   `θ̇_a` also takes the other axes' angular velocities (the coupling terms of the gradient
//!   below): a joint held at one limit can slide past another, and after a hard landing a
//!   foot folded under the shin rests far past its box. The rows push along the true
//!   gradient and pull a joint deep past its box back; rapier's limits stay for the impact
//!   (they are measured every substep, the rows once per step). Alone, the rows let more
//!   joints through than rapier's limits do; together, fewer joints end more than 0.05 rad
//!   past after 3 s than with rapier's limits alone (`tests/ragdoll.rs`: 12 against 18 of the
//!   library's and corpus' 668 joints, and 40–85 % fewer in each of five perturbed scenes:
//!   drops of 0.3 and 0.6 m, 6 and 12 iterations, friction 0.5). rapier's per-axis rows are
//!   switched off while the joint is far from every limit ([`RAPIER_REACH`]), where they
//!   cannot act: the same trajectories, bit for bit, at less cost.
//! - Multibody formulation: rapier limits a multibody ball joint on its integrated angular
//!   coordinates, which are not these angles at all, so its links carry no rapier limits;
//!   instead each ball joint has a limit-only impulse joint between the two links whose frame
//!   is re-linearised before a step at the current rotation, one row per limit: a limit
//!   within reach (0.05 rad plus the angle turned in one step) gets a row along the exact
//!   gradient of its `θ_a`, bounded by the linearised distance to it (rapier switches it on in
//!   the substep the limit is crossed); a joint more than 0.2 rad past gets one row back along
//!   the shortest rotation to the nearest rotation of the box, at most 0.02 rad per step (the
//!   whole way at once made pinned feet jitter against the ground).
//!
//! Hinges keep rapier's own limit, exact for one degree of freedom.
//!
//! [`RagdollDesc::limit_violation`]: crate::common::physics::RagdollDesc::limit_violation

use glam::{DQuat, DVec3};
use rapier3d::prelude::*;

use super::super::build::clamp_box;
use super::maths::{axis_angle, dv, joint_frames, pose};
use super::{JointHandle, RagdollWorld};

/// The limit-only joint of a ball joint (see the module docs and [`limit_rows`]).
#[derive(Clone, Copy, Debug)]
pub(super) struct LimitJoint {
    pub(super) handle: ImpulseJointHandle,
    /// Rotation the rows were linearised at, and which limits they hold (bit 2a: lower limit
    /// of axis a, bit 2a + 1: upper); `None`: no rows.
    pub(super) at: Option<(DQuat, u8)>,
}

/// Joint rotations within this angle (rad) of a limit, plus the angle the joint turns in one
/// step, get a limit row.
const LIMIT_REACH: f64 = 0.05;
/// A joint's limit rows are linearised again when its rotation has moved this far (rad).
const LIMIT_RELINEARISE: f64 = 0.05;

/// One limit row: unit direction (joint frame of the parent, right-perturbation coordinates of
/// the linearisation point), bound along it (rad; negative: violated by that much), and its
/// bit in [`LimitJoint::at`].
#[derive(Clone, Copy, Debug, PartialEq)]
struct LimitRow {
    dir: DVec3,
    bound: f64,
    bit: u8,
}

/// The limit rows of a ball joint at rotation `q` (joint frame, `q_w ≥ 0`): every limit `a`
/// within `reach` of `q`. With `θ_a = 2·atan2(q_a, q_w)` and `q(δ) = q·exp(δ)`, the gradient
/// is `∂θ_a/∂δ = g_a / (q_a² + q_w²)`, where (cyclic in x, y, z)
/// `g_x = (w² + x², xy − wz, xz + wy)`, so the limit `θ_a ≤ hi_a` reads, to first order,
/// `ĝ·δ ≤ (hi_a − θ_a) / |∇θ_a|` (and `lo_a` the same with `−ĝ`). Sorted most violated first.
/// Pure arithmetic, `f64::sqrt` and `libm::atan2`: WASM and native agree bit for bit.
fn limit_rows(
    q: DQuat,
    lo: &[f64; 3],
    hi: &[f64; 3],
    reach: f64,
    deep_step: f64,
) -> ([LimitRow; 3], usize) {
    let (x, y, z, w) = (q.x, q.y, q.z, q.w);
    let c = [x, y, z];
    let g = [
        DVec3::new(w * w + x * x, x * y - w * z, x * z + w * y),
        DVec3::new(x * y + w * z, w * w + y * y, y * z - w * x),
        DVec3::new(x * z - w * y, y * z + w * x, w * w + z * z),
    ];
    let mut rows = [LimitRow {
        dir: DVec3::ZERO,
        bound: 0.0,
        bit: 0,
    }; 3];
    let mut n = 0;
    for a in 0..3 {
        let den = c[a] * c[a] + w * w;
        if den < 1e-12 {
            continue; // a half-turn about an axis orthogonal to a: θ_a is not defined
        }
        let theta = 2.0 * libm::atan2(c[a], w);
        let grad = g[a] / den;
        let norm = grad.length();
        if norm < 1e-9 {
            continue;
        }
        // at most one side of an axis is in reach (ranges are wider than twice the reach)
        let (bound, dir, bit) = if hi[a] - theta < reach {
            ((hi[a] - theta) / norm, grad / norm, 2 * a as u8 + 1)
        } else if theta - lo[a] < reach {
            ((theta - lo[a]) / norm, -grad / norm, 2 * a as u8)
        } else {
            continue;
        };
        rows[n] = LimitRow { dir, bound, bit };
        n += 1;
    }
    rows[..n].sort_by(|a, b| a.bound.total_cmp(&b.bound));
    if n > 0 && rows[0].bound < -DEEP {
        // deep past a limit: one row back along the shortest rotation to the nearest allowed
        // rotation of the box (the per-axis gradients are a poor guide that far out)
        if let Some((axis, angle)) = axis_angle(q.inverse() * clamp_box(q, lo, hi)) {
            // at most `deep_step` per step: a jammed joint (a foot pinned under the body) is
            // freed gently instead of being kicked against the ground every step
            rows[0] = LimitRow {
                dir: -axis,
                bound: -angle.min(deep_step),
                bit: DEEP_BIT,
            };
            return (rows, 1);
        }
    }
    (rows, n)
}

/// rapier's own per-axis limit rows of an impulse ball joint are on only while the joint is
/// within this angle (rad) of one of its limits, plus [`RAPIER_SPIN`] times the angle it turns
/// in one step at its current relative angular velocity. rapier's row pushes only once its
/// limit is crossed (the impulse is bounded to zero inside the range) and is rebuilt every
/// substep, so a joint that cannot reach a limit within the step gets exactly nothing from
/// it: switching the rows off there changes no result (the same state hashes), and saves
/// their Jacobians, their atan2 per substep and their solver passes.
const RAPIER_REACH: f64 = 0.15;
/// See [`RAPIER_REACH`]: a safety factor on the angle turned in one step (an impact can speed
/// a joint up within the step).
const RAPIER_SPIN: f64 = 3.0;

/// Violations deeper than this (rad, along the gradient) pull back along the shortest rotation.
const DEEP: f64 = 0.2;
/// The [`LimitRow::bit`] of that row.
const DEEP_BIT: u8 = 6;
/// How far that row turns a joint back in one step at most (rad): the whole way at once made
/// feet pinned under the body jitter against the ground.
const DEEP_STEP: f64 = 0.02;

/// The frame of a joint's limit rows: an orthonormal frame `R` whose columns `e_k` follow the
/// row directions (Gram–Schmidt in row order), then turned by `E` so that each row's bound
/// becomes the constant limit 0 of its axis (`[-2, 0]`, or `[0, 2]` for a row that ends up as
/// a lower limit): rapier takes the sine and cosine of a limit range's centre with the
/// platform's maths, so the ranges stay the same few constants and WASM keeps native's bits.
/// With `ĝ_k = Σ_{j≤k} L_kj e_j`, the rows `ĝ_k·δ ≤ b_k` meet where `L d = b` (forward
/// substitution): `E` has per-axis angles `d`, so the frame's per-axis limits share their
/// corner with the rows' (exact for one row, first order at a corner). A row within ~20° of
/// the span of earlier ones is left to them: its corner would lie far away. Returns `R`, `E`,
/// the limits and how many axes carry one.
fn limit_frame(rows: &[LimitRow]) -> (DQuat, DQuat, [[f32; 2]; 3], usize) {
    let mut cols: [DVec3; 3] = [DVec3::ZERO; 3];
    let mut d = [0.0f64; 3];
    let mut k = 0;
    for r in rows {
        let mut v = r.dir;
        let mut rhs = r.bound;
        for j in 0..k {
            let l = r.dir.dot(cols[j]);
            v -= cols[j] * l;
            rhs -= l * d[j];
        }
        let l = v.length();
        if l < 0.35 {
            continue;
        }
        cols[k] = v / l;
        d[k] = (rhs / l).clamp(-1.5, 1.5);
        k += 1;
    }
    let mut lims = [[-2.0f32, 0.0]; 3];
    if k == 0 {
        return (DQuat::IDENTITY, DQuat::IDENTITY, lims, 0);
    }
    if k == 1 {
        let a = cols[0];
        let h = if a.x.abs() < 0.6 { DVec3::X } else { DVec3::Y };
        let b = h - a * h.dot(a);
        cols[1] = b / b.length();
    }
    let third = cols[0].cross(cols[1]);
    if k == 3 && third.dot(cols[2]) < 0.0 {
        // a right-handed frame has −e_3 as its third axis: the row becomes a lower limit
        lims[2] = [0.0, 2.0];
        d[2] = -d[2];
    }
    cols[2] = third;
    let r = DQuat::from_mat3(&glam::DMat3::from_cols(cols[0], cols[1], cols[2])).normalize();
    let t = |x: f64| libm::tan(0.5 * x);
    let e = DQuat::from_xyzw(t(d[0]), t(d[1]), t(d[2]), 1.0).normalize();
    (r, e, lims, k)
}

impl RagdollWorld {
    /// Sets the rows of every ball joint's limit joint for the coming step (see the module
    /// docs). A joint whose rows and linearisation point still hold is not touched (rapier
    /// rebuilds its joint assembly after any change).
    pub(super) fn update_limits(&mut self) {
        let dt = self.params.dt;
        let relin = (0.5 * LIMIT_RELINEARISE) * (0.5 * LIMIT_RELINEARISE);
        for inst in &mut self.ragdolls {
            for (k, jd) in inst.desc.joints.iter().enumerate() {
                let Some(lj) = inst.limits[k].as_mut() else {
                    continue;
                };
                let bp = &self.world.bodies[inst.bodies[jd.parent]];
                let bc = &self.world.bodies[inst.bodies[jd.child]];
                let (fp, _, q) = joint_frames(bp, bc, jd);
                let w_rel = fp.inverse() * (dv(bc.angvel()) - dv(bp.angvel()));
                let reach = (LIMIT_REACH + w_rel.length() * dt).min(0.5);
                let (lo, hi) = jd.limits.boxed();
                if let JointHandle::Impulse(h) = inst.joints[k] {
                    // rapier's own per-axis rows only within reach of a limit (see
                    // `RAPIER_REACH`): far from its limits they cannot act this step
                    let far = RAPIER_REACH + RAPIER_SPIN * w_rel.length() * dt;
                    let c = [q.x, q.y, q.z];
                    let near = (0..3).any(|a| {
                        let theta = 2.0 * libm::atan2(c[a], q.w);
                        c[a] * c[a] + q.w * q.w < 1e-12
                            || theta - lo[a] < far
                            || hi[a] - theta < far
                    });
                    if near != inst.rapier_limits[k] {
                        if let Some(joint) = self.world.impulse_joints.get_mut(h, false) {
                            if near {
                                joint.data.limit_axes |= JointAxesMask::ANG_AXES;
                            } else {
                                joint.data.limit_axes.remove(JointAxesMask::ANG_AXES);
                            }
                            inst.rapier_limits[k] = near;
                        }
                    }
                }
                let (rows, n) = limit_rows(q, &lo, &hi, reach, DEEP_STEP);
                let bits = rows[..n].iter().fold(0u8, |m, r| m | 1 << r.bit);
                let keep = match lj.at {
                    None => n == 0,
                    // a deep row moves its target every step
                    Some((q0, b0)) => {
                        let d = q0.inverse() * q;
                        b0 == bits
                            && n > 0
                            && b0 & (1 << DEEP_BIT) == 0
                            && DVec3::new(d.x, d.y, d.z).length_squared() < relin
                    }
                };
                if keep {
                    continue;
                }
                let Some(joint) = self.world.impulse_joints.get_mut(lj.handle, false) else {
                    continue;
                };
                let data = &mut joint.data;
                data.limit_axes = JointAxesMask::empty();
                // without rows the joint is disabled: the solver then skips it altogether
                // (an enabled joint without rows still took its share of the joint assembly
                // and of every substep's joint pass)
                data.set_enabled(n > 0);
                if n == 0 {
                    lj.at = None;
                    continue;
                }
                // frame₁⁻¹ frame₂ = E⁻¹ R⁻¹ (q⁻¹ q_now) R: per-axis angles `e_k·δ − d_k`
                let (r, e, lims, kept) = limit_frame(&rows[..n]);
                data.set_local_frame1(pose(jd.anchor_parent, jd.frame_parent * q * r * e));
                data.set_local_frame2(pose(jd.anchor_child, jd.frame_child * r));
                for (axis, l) in [JointAxis::AngX, JointAxis::AngY, JointAxis::AngZ]
                    .into_iter()
                    .zip(lims)
                    .take(kept)
                {
                    data.set_limits(axis, l);
                }
                lj.at = Some((q, bits));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn theta(q: DQuat) -> [f64; 3] {
        let q = if q.w < 0.0 { -q } else { q };
        [
            2.0 * q.x.atan2(q.w),
            2.0 * q.y.atan2(q.w),
            2.0 * q.z.atan2(q.w),
        ]
    }

    /// The row directions are the gradients of θ_a under q·exp(δ), checked by differences.
    #[test]
    fn limit_row_directions_are_gradients() {
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        for _ in 0..200 {
            let v = DVec3::new(rnd(), rnd(), rnd()) * 2.5;
            let q = DQuat::from_scaled_axis(v);
            let q = if q.w < 0.0 { -q } else { q };
            // every limit in reach: hi just below each θ_a
            let t = theta(q);
            let hi = [t[0] - 0.01, t[1] - 0.01, t[2] - 0.01];
            let lo = [-10.0; 3];
            let (rows, n) = limit_rows(q, &lo, &hi, 0.1, f64::INFINITY);
            for r in &rows[..n] {
                let a = (r.bit / 2) as usize;
                let eps = 1e-6;
                let mut g = DVec3::ZERO;
                for k in 0..3 {
                    let mut e = DVec3::ZERO;
                    e[k] = eps;
                    let p = theta(q * DQuat::from_scaled_axis(e))[a];
                    let m = theta(q * DQuat::from_scaled_axis(-e))[a];
                    g[k] = (p - m) / (2.0 * eps);
                }
                let err = (g.normalize() - r.dir).length();
                assert!(err < 1e-5, "q {q:?} axis {a}: {g:?} vs {:?}", r.dir);
                // the bound is the linearised distance: −0.01 / |∇θ|
                assert!((r.bound + 0.01 / g.length()).abs() < 1e-7);
            }
        }
    }
}
