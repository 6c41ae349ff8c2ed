//! Integrators chapter (slides 3–6 and 11–13): one spring or pendulum integrated side by side
//! by explicit Euler, symplectic Euler, Störmer–Verlet, RK2 (midpoint) and RK4, compared with
//! the exact solution, with the energy drift and the stability limit of each method.
//!
//! Everything is `f64` and deterministic: the only transcendental calls go through the `libm`
//! crate (never `f64::sin`, never `mul_add`), so the native CLI and the WASM build compute the
//! same bits; [`IntegratorLab::trace_hash`] proves it.
//!
//! Notation of the slides: `x` is the position (m) of the spring or the angle θ (rad) of the
//! pendulum, `v` its velocity (m/s) or angular velocity (rad/s), `a` the acceleration,
//! `dt` the time step (s), `ω` the natural angular frequency (rad/s).

#[cfg(not(target_arch = "wasm32"))]
pub mod cli;
#[cfg(not(target_arch = "wasm32"))]
pub mod gpu;
pub mod lab;
pub mod params;
pub mod sweep;

pub use lab::*;

pub use params::PARAMS;
