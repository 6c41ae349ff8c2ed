//! What several chapters share, in one place: the BVH parser ([`bvh`]), the skeleton and its
//! clips ([`skeleton`]), the rapier world of the ragdoll chapters ([`physics`]), the native wgpu
//! runner ([`gpu`], native only), the FNV-1a state hash ([`hash`]), the chapters' parameter tables ([`params`]) and the command-line
//! helpers of `pantin` ([`cli`]).

pub mod bvh;
pub mod cli;
#[cfg(not(target_arch = "wasm32"))]
pub mod gpu;
pub mod hash;
pub mod params;
pub mod physics;
pub mod skeleton;
