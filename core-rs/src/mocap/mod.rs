//! Mocap chapter (`mocap`): BVH playback, forward kinematics, unit and axis detection and
//! export. The parser and the skeleton are shared with the ragdoll chapters and live in
//! [`crate::common::bvh`] and [`crate::common::skeleton`]; this module re-exports them and
//! holds the chapter's command line, `pantin mocap` ([`cli`], native only).

#[cfg(not(target_arch = "wasm32"))]
pub mod cli;
pub mod params;

pub use crate::common::bvh::{self, Bvh, Channel};
pub use crate::common::skeleton::{self, units, Clip, Pose, Skeleton};

pub use params::PARAMS;
