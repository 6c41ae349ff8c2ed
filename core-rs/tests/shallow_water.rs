//! Shallow water chapter (`shallow_water`): the WGSL solver through native wgpu against the
//! OpenCL oracle's golden fields ([`oracle`]) and against physics (volume, lake at rest, wave
//! speed: [`physics`]).

#[path = "shallow_water/oracle.rs"]
mod oracle;
#[path = "shallow_water/physics.rs"]
mod physics;
