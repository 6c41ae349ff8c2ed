//! Pantin core: plain Rust simulation code shared by the WASM build and the native CLI.
//!
//! One module per chapter of the course, named by the chapter's id (the same id names the
//! demo folder `web/src/demos/<id>/`, the tests `tests/<id>.rs`, the oracle `validation/<id>/`
//! and the command `pantin <id>`); what several chapters share lives in [`common`].
pub mod chapters;
pub mod common;

pub mod articulated;
pub mod balance;
pub mod cloth;
pub mod collisions;
pub mod integrators;
pub mod mocap;
pub mod motion_graph;
pub mod pd_tracking;
pub mod ragdoll;
pub mod shallow_water;
pub mod simbicon;

#[cfg(feature = "wasm")]
pub mod wasm;
