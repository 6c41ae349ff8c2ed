//! Ragdoll chapter (`ragdoll`): the clip plays, then goes limp in rapier3d with its pose and
//! velocities. The ragdoll itself (segments, build, the rapier world, clip poses) is shared
//! with the later chapters and lives in [`crate::common::physics`]; this module re-exports it
//! and holds the chapter's own pieces:
//!
//! - [`settle`]: the settle scene (drop every skeleton, read the joint limits after 3 s);
//! - [`cli`]: `pantin ragdoll describe|bench|run` (native only).

pub mod cli;
pub mod params;
pub mod settle;

pub use crate::common::physics::{
    build, clip_pose, segment, world, BodyDesc, BodyState, BuildOptions, Formulation, Hit,
    JointDesc, JointKind, Limits, RagdollDesc, RagdollWorld, Segment, Side, WorldParams,
    MAX_JOINTS,
};
pub use crate::common::physics::{classify, classify_skeleton};

pub use params::PARAMS;
