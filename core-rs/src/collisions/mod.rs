//! Collisions chapter (slides 15–18): ground contact handled by a penalty force, by projection
//! with restitution r, and by back-tracking to the time of impact; then the thin-wall
//! tunnelling case of discrete detection and its continuous (swept) fix.
//!
//! Point particles in 3D (the radius is only drawn), gravity g along −y, ground plane y = 0,
//! fixed time step dt, `f64`, deterministic (transcendental-free apart from the square root, which IEEE 754 rounds exactly on every platform), so
//! that WASM and native agree bit for bit ([`CollisionLab::trace_hash`]).
//!
//! Integration: symplectic Euler (v += a dt; x += v dt) in the penalty and projection lanes and
//! in the wall lanes (no force there, so it is exact). The time-of-impact lane flies the exact
//! ballistic arc y += v dt − ½ g dt², v −= g dt instead: back-tracking to the impact needs the
//! trajectory *inside* the step, and with symplectic Euler's O(dt) energy error (½ g dt |v| per
//! arc) the rebound would miss r² h by 1–3 % at dt = 1/240; with the exact arc it is r² h to
//! the apex sampling error (~1e-5 relative).
//!
//! Contact tests are strict, as for the ground (y < 0): a wall particle exactly on a face of
//! the slab is not inside it.
//!
//! The scene has five lanes (one particle each):
//!
//! | lane | what | start |
//! |---|---|---|
//! | 0 | ground, [`Response::Penalty`] | (−1.5, h0, 0), at rest |
//! | 1 | ground, [`Response::Projection`] | (0, h0, 0), at rest |
//! | 2 | ground, [`Response::TimeOfImpact`] | (1.5, h0, 0), at rest |
//! | 3 | thin wall, [`Detection::Discrete`], no gravity | (−3, 1, 2), v = (wall_u, 0, 0) |
//! | 4 | thin wall, [`Detection::Swept`], no gravity | (−3, 1, 3), v = (wall_u, 0, 0) |
//!
//! The wall lanes fly between a *launcher* plane at x = −4 and one at x = wall_x + wall_w + 3
//! (both always detected swept). A launcher sends the particle back at speed wall_u, so every
//! pass tests the same speed and the scene keeps going, also after a particle has tunnelled
//! through the slab x ∈ [wall_x, wall_x + wall_w]. Launchers and swept faces act at the exact
//! time of impact, so the step phase carries over from pass to pass: whether a discrete pass
//! tunnels depends on where its last step before the slab ends, and with commensurate numbers
//! the lane falls into a repeating pattern (with the defaults, a 5 m leg at 30 and 24 m/s is
//! exactly 40 and 50 steps: after two tunnelling passes the discrete particle is caught on
//! every later pass).

#[cfg(not(target_arch = "wasm32"))]
pub mod cli;
pub mod lab;
pub mod params;

pub use lab::*;

pub use params::PARAMS;
