//! PD control of a ragdoll toward the mocap (chapter `pd_tracking`, slides 25–26).
//!
//! - [`rotation`]: log/exp maps, slerp and finite-difference angular velocities with `libm`
//!   (the same bits natively and in WASM);
//! - [`reference`](mod@reference): the clip as targets θd(t), θ̇d(t) (metres, Y-up);
//! - [`pd`]: the explicit PD law τ = kp·(θd ⊖ θ) + kd·(θ̇d − θ̇), hinges, torque limits;
//! - [`gains`]: joint groups and their default gains, scaled by the segment masses, and the
//!   stability limit of explicit PD;
//! - [`controller`]: the torques of one ragdoll from its bodies' state (engine-free);
//! - [`metrics`]: the mean joint-angle error per group;
//! - [`engine`]: the ragdoll of [`crate::ragdoll`] in its rapier world, seen by the controller;
//! - [`lab`]: the lab the CLI and the WASM façade run (targets, torques or motors, hand of
//!   god, step, errors, hash, blow-up detection);
//! - `cli`: `pantin pd_tracking track` (native);
//! - [`params`]: the lab's parameters by name (mode, root, dt, gains per group).

#[cfg(not(target_arch = "wasm32"))]
pub mod cli;
pub mod controller;
pub mod engine;
pub mod gains;
pub mod lab;
pub mod metrics;
pub mod params;
pub mod pd;
pub mod reference;
pub mod rotation;

pub use gains::{joint_gains, GroupGains, GroupScale, JointGroup};
pub use metrics::TrackingStats;
pub use params::PARAMS;
pub use params::{Mode, PdParams, Root};
pub use pd::{pd_torque, rotation_error, Dof, PdGains};
pub use reference::{Reference, Targets};
