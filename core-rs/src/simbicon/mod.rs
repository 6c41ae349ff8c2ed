//! Chapter `simbicon`: the SIMBICON walking controller (Yin, Loken & van de Panne, "SIMBICON:
//! Simple Biped Locomotion Control", SIGGRAPH 2007) on the paper's planar biped (§7).
//!
//! - [`gaits`]: the paper's Table 1 (12 gaits), defined here;
//! - [`biped`]: the 7-link planar model as an articulated-chapter [`crate::articulated::Model`]
//!   (a floating base of two prismatic joints and a hinge) and its planar kinematics;
//! - [`planar`]: Featherstone's articulated-body algorithm with planar spatial vectors (3-D:
//!   ω_z, vₓ, v_y) for trees of z-hinges and in-plane slides, read from the [`biped`] model;
//! - [`walker`]: the FSM, the PD control with balance feedback and the stance-hip rule, the
//!   penalty ground, pushes, falls; stepped by the planar ABA (the articulated chapter's 6-D
//!   ABA gives the same q̈, the tests check it, at about three times the cost of a step);
//! - [`report`]: the run's JSON (`pantin simbicon run`), [`cli`] the command;
//! - [`lab`]: the page's walker (parameters by name, pushes while it runs, what it draws),
//!   wrapped for WASM by `crate::wasm::simbicon`.
//!
//! - [`body3d`], [`walker3d`], [`report3d`], [`cli3d`]: the second scene, the paper's 3D walk
//!   on the ragdoll of the DeepMimic humanoid (`pantin simbicon run --model 3d`), and
//!   [`lab3d`], the page's 3D walker (`model=3d`).

pub mod biped;
pub mod body3d;
pub mod cli;
pub mod cli3d;
pub mod gaits;
pub mod lab;
pub mod lab3d;
mod params;
pub mod planar;
pub mod report;
pub mod report3d;
pub mod walker;
pub mod walker3d;

pub use params::{apply, apply_text, PARAMS};
pub use walker::{Config, Walker};
