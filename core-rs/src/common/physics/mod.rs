//! Ragdolls built from any skeleton, simulated with rapier3d (pinned 0.36.1, with
//! `enhanced-determinism` so WASM and native agree bit for bit): shared by the ragdoll,
//! pd_tracking and later chapters.
//!
//! - [`segment`]: the joint-name classifier and the per-segment tables (capsule radius,
//!   de Leva 1996 mass fractions, joint limits);
//! - [`build`](mod@build): skeleton → [`RagdollDesc`] (one capsule per body, masses and inertias, ball
//!   and hinge joints with their frames and limits, collision exclusions, warnings);
//! - [`world`]: the rapier world ([`RagdollWorld`]): ground, both joint formulations, go limp,
//!   joint drift, state hash, and the joint read-outs, torques and motors for PD control;
//! - [`clip_pose`]: body poses and finite-difference velocities of a clip at a time.

pub mod build;
pub mod clip_pose;
pub mod segment;
pub mod world;

pub use build::{
    build, BodyDesc, BuildOptions, JointDesc, JointKind, Limits, RagdollDesc, MAX_JOINTS,
};
pub use segment::{classify, classify_skeleton, Segment, Side};
pub use world::{BodyState, Formulation, Hit, RagdollWorld, WorldParams};
