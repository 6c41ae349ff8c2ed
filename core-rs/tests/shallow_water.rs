//! Shallow water chapter (`shallow_water`): the WGSL solver through native wgpu against the
//! OpenCL oracle's golden fields ([`oracle`]) and against physics (volume, lake at rest, wave
//! speed: [`physics`]), and the kernel interface declared once in
//! `web/src/demos/shallow_water/kernels.json` against the WGSL and its packers ([`interface`]).

#[path = "shallow_water/analytic.rs"]
mod analytic;
#[path = "shallow_water/interface.rs"]
mod interface;
#[path = "shallow_water/oracle.rs"]
mod oracle;
#[path = "shallow_water/physics.rs"]
mod physics;
#[path = "shallow_water/scenario_fuzz.rs"]
mod scenario_fuzz;
#[path = "common/xorshift.rs"]
mod xorshift;
