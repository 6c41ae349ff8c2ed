//! Pantin core: plain Rust simulation code shared by the WASM build and the native CLI.
pub mod bvh;
pub mod cli;
pub mod cloth;
pub mod collisions;
pub mod control;
#[cfg(not(target_arch = "wasm32"))]
pub mod gpu;
pub mod hash;
pub mod integrators;
pub mod ragdoll;
pub mod skeleton;
pub mod sweep;
#[cfg(feature = "wasm")]
pub mod wasm;
#[cfg(not(target_arch = "wasm32"))]
pub mod water;
