//! The settle scene: one ragdoll in a clip's first-frame pose, dropped onto the ground and
//! simulated long enough to come to rest. `tests/ragdoll.rs` checks every skeleton of the
//! library and of the corpus with it, and `examples/ragdoll_settle.rs` runs it with other
//! drops and world parameters (the joint-limit counts of docs/benchmarks.md).

use glam::DVec3;

use super::build::RagdollDesc;
use super::clip_pose::{placement, poses_at};
use super::world::{RagdollWorld, WorldParams};
use crate::common::skeleton::Clip;

/// What a settle did.
#[derive(Clone, Debug)]
pub struct Settle {
    /// Fastest body at the end (m/s).
    pub max_speed_end: f64,
    /// Fastest body during the run (m/s).
    pub max_speed_run: f64,
    /// The first step after which the state was not finite, if any.
    pub non_finite_at: Option<usize>,
    /// Lowest point of the capsules at the end (m; the ground is at 0).
    pub lowest_end: f64,
    /// Highest body centre at the end and at the start (m).
    pub highest_end: f64,
    pub highest_start: f64,
    /// Per joint: how far past its limits it ends ([`RagdollDesc::limit_violation`], rad).
    pub limit_violation: Vec<f64>,
    /// Largest joint separation over the run (m).
    pub drift_max: f64,
    /// Fraction of steps whose largest joint separation exceeded 1e-4 m.
    pub drift_steps: f64,
}

/// Drops `desc` in `clip`'s first-frame pose with its lowest point `drop` m above the ground
/// and runs it for 3 s; a taller skeleton (the corpus has 3 m and 15 m test rods) gets
/// 3 s × √(extent / 1.75 m), since falling times scale with √(L/g).
pub fn settle(
    desc: &RagdollDesc,
    clip: &Clip,
    params: WorldParams,
    drop: f64,
) -> Result<Settle, String> {
    let base = poses_at(desc, clip, 0.0, DVec3::ZERO);
    let off = placement(desc, &base, 0.0, 0.0, drop);
    let poses: Vec<_> = base.iter().map(|(p, q)| (*p + off, *q)).collect();
    let mut w = RagdollWorld::new(params)?;
    w.add_ragdoll(desc, &poses, None)?;
    let highest_start = poses.iter().map(|p| p.0.y).fold(f64::MIN, f64::max);
    let extent = highest_start - desc.lowest_point(&poses);
    let steps = (180.0 * (extent / 1.75).max(1.0).sqrt()).ceil() as usize;
    let (mut max_speed_run, mut drift_max, mut drift_steps) = (0.0f64, 0.0f64, 0usize);
    let mut non_finite_at = None;
    for s in 0..steps {
        w.step();
        let (v, bad) = w.max_speed();
        if bad && non_finite_at.is_none() {
            non_finite_at = Some(s + 1);
        }
        max_speed_run = max_speed_run.max(v);
        let d = w.joint_drift().0;
        drift_max = drift_max.max(d);
        drift_steps += usize::from(d > 1e-4);
    }
    let st = w.bodies(0);
    let rot: Vec<_> = st.iter().map(|b| b.rotation).collect();
    let q = desc.joint_rotations(&rot);
    let poses_end: Vec<_> = st.iter().map(|b| (b.position, b.rotation)).collect();
    Ok(Settle {
        max_speed_end: w.max_speed().0,
        max_speed_run,
        non_finite_at,
        lowest_end: desc.lowest_point(&poses_end),
        highest_end: st.iter().map(|b| b.position.y).fold(f64::MIN, f64::max),
        highest_start,
        limit_violation: (0..desc.joints.len())
            .map(|j| desc.limit_violation(j, q[j]))
            .collect(),
        drift_max,
        drift_steps: drift_steps as f64 / steps as f64,
    })
}
