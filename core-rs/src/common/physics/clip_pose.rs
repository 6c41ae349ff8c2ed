//! The mocap side of the hand-over: body poses of a clip at a time, projected onto the
//! ragdoll's joints, and their velocities by central finite differences.

use glam::{DQuat, DVec3};

use super::build::RagdollDesc;
use super::world::{RagdollWorld, WorldParams};
use crate::common::skeleton::Clip;

/// Body poses (world, m) and velocities (linear, angular; world) of a clip at a time.
#[derive(Clone, Debug, PartialEq)]
pub struct MocapState {
    pub poses: Vec<(DVec3, DQuat)>,
    pub vels: Vec<(DVec3, DVec3)>,
}

/// Body poses of the looped clip at time `t` (s), projected onto the ragdoll's joints
/// ([`RagdollDesc::project`]), then shifted by `offset` (m).
pub fn poses_at(desc: &RagdollDesc, clip: &Clip, t: f64, offset: DVec3) -> Vec<(DVec3, DQuat)> {
    let pose = clip.sample_looped(t, desc.units.up.index());
    let raw = desc.body_poses_raw(clip, &pose);
    desc.project(&raw)
        .into_iter()
        .map(|(p, q)| (p + offset, q))
        .collect()
}

/// Poses at `t` and velocities by central differences over `t ± h`:
/// `v = (p(t+h) − p(t−h)) / 2h`, `ω = log(q(t+h) q(t−h)⁻¹) / 2h` (rotation vector, world).
/// Before the clip's start the difference is one-sided.
pub fn state_at(desc: &RagdollDesc, clip: &Clip, t: f64, h: f64, offset: DVec3) -> MocapState {
    let h = if h.is_finite() && h > 0.0 {
        h
    } else {
        1.0 / 120.0
    };
    let t = if t.is_finite() { t.max(0.0) } else { 0.0 };
    let (t0, t1) = if t - h < 0.0 {
        (t, t + h)
    } else {
        (t - h, t + h)
    };
    let a = poses_at(desc, clip, t0, offset);
    let b = poses_at(desc, clip, t1, offset);
    let poses = poses_at(desc, clip, t, offset);
    let dt = t1 - t0;
    let vels = a
        .iter()
        .zip(&b)
        .map(|(pa, pb)| {
            let lin = (pb.0 - pa.0) / dt;
            let mut d = (pb.1 * pa.1.inverse()).normalize();
            if d.w < 0.0 {
                d = -d;
            }
            (lin, d.to_scaled_axis() / dt)
        })
        .collect();
    MocapState { poses, vels }
}

/// The shift that puts the root body over (x, z) and the lowest capsule point at height `y`.
pub fn placement(desc: &RagdollDesc, poses: &[(DVec3, DQuat)], x: f64, z: f64, y: f64) -> DVec3 {
    let root = desc
        .bodies
        .iter()
        .position(|b| b.parent.is_none())
        .unwrap_or(0);
    let lo = desc.lowest_point(poses);
    let p = poses[root].0;
    DVec3::new(x - p.x, y - lo, z - p.z)
}

/// The benchmark scene of the CLI and the WASM façade: `count` ragdolls, passive, in the
/// clip's first-frame pose at rest, on a square grid 1.5 m apart, lowest point 1 m above the
/// ground.
pub fn grid_world(
    desc: &RagdollDesc,
    clip: &Clip,
    count: usize,
    params: WorldParams,
) -> Result<RagdollWorld, String> {
    let mut w = RagdollWorld::new(params)?;
    let side = (count as f64).sqrt().ceil().max(1.0) as usize;
    let base = poses_at(desc, clip, 0.0, DVec3::ZERO);
    for i in 0..count {
        let (gx, gz) = ((i % side) as f64, (i / side) as f64);
        let off = placement(desc, &base, 1.5 * gx, 1.5 * gz, 1.0);
        let poses: Vec<(DVec3, DQuat)> = base.iter().map(|(p, q)| (*p + off, *q)).collect();
        w.add_ragdoll(desc, &poses, None)?;
    }
    Ok(w)
}

/// The headless chapter scene (`pantin ragdoll run`), shared with the WASM façade's tests.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSpec {
    pub count: usize,
    pub steps: u64,
    /// Play the clip and go limp at this time (s); one ragdoll.
    pub limp_at: Option<f64>,
    /// Drop one ragdoll from this height (m) instead of the grid.
    pub drop: Option<f64>,
}

/// Builds the scene of `spec`: the world, ready to step `spec.steps` times.
pub fn run_world(
    desc: &RagdollDesc,
    clip: &Clip,
    spec: &RunSpec,
    params: WorldParams,
) -> Result<RagdollWorld, String> {
    if let Some(t) = spec.limp_at {
        let base = poses_at(desc, clip, 0.0, DVec3::ZERO);
        let off = placement(desc, &base, 0.0, 0.0, 0.0);
        let st = state_at(desc, clip, t, params.dt, off);
        let mut w = RagdollWorld::new(params)?;
        w.add_ragdoll(desc, &st.poses, Some(&st.vels))?;
        return Ok(w);
    }
    if let Some(h) = spec.drop {
        let base = poses_at(desc, clip, 0.0, DVec3::ZERO);
        let off = placement(desc, &base, 0.0, 0.0, h);
        let poses: Vec<_> = base.iter().map(|(p, q)| (*p + off, *q)).collect();
        let mut w = RagdollWorld::new(params)?;
        w.add_ragdoll(desc, &poses, None)?;
        return Ok(w);
    }
    grid_world(desc, clip, spec.count, params)
}
