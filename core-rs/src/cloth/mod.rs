//! Cloth chapter (slides 7–17): one rectangular grid of particles under a mass-spring solver
//! (viscoelastic springs, any integrator of the integrators chapter), under PBD (Müller et al.
//! 2007, Algorithm 1) or under XPBD (Macklin et al. 2016), with ground, sphere and capsule
//! collisions, self-collision through a spatial hash, and explosion detection.
//!
//! State is `f32`: positions and velocities are flat `xyz` vectors (`x[3 i..3 i + 3]` is
//! particle i); the position-based solvers work on three arrays x, y, z during a step
//! ([`sweep::Soa`]) and sweep the links colour by colour in vectorisable loops. Everything is deterministic (no `mul_add`, only
//! `libm` transcendental functions), so the WASM build and the native CLI compute the same bits
//! ([`Cloth::trace_hash`]).

// Solver loops index several flat arrays with the same i, as the slides write them.
#![allow(clippy::needless_range_loop)]
mod collide;
mod hash_grid;
mod integrate;
mod mass_spring;
mod mesh;
mod params;
mod pbd;
mod sim;
pub mod sweep;
mod xpbd;

#[cfg(not(target_arch = "wasm32"))]
pub mod cli;

pub use collide::{
    generate_contacts, project_contact, project_particle, velocity_update, Contact, Obstacles,
};
pub use hash_grid::HashGrid;
pub use integrate::{step_ode, OdeScratch};
pub use mass_spring::{spring_forces, spring_forces_runs, SpringScratch};
pub use mesh::{Colour, Grid, LinkKind, Links, Pattern, Pin, Run, GRID_MAX, GRID_MIN};
pub use params::PARAMS;
pub use params::{ClothParams, Solver, PARAM_NAMES};
pub use pbd::{
    correct_stiffness, damp_velocities, project_distance, project_links as pbd_project_links,
};
pub use sim::{Cloth, DebugProjection, STRETCH_LIMIT};
pub use sweep::{Points, Soa};
pub use xpbd::project_links as xpbd_project_links;
