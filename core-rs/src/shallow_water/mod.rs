//! Shallow water (chapter `shallow_water`, slides 35–49): the native side of the WGSL solver.
//!
//! The solver itself lives in `web/src/demos/shallow_water/{water,stats}.wgsl`, its interface
//! (uniform fields, passes, bytes per cell) in `kernels.json` beside them; this module reads the
//! same files with `include_str!` and runs them through wgpu ([`runner`]), reads and
//! writes the scenario format shared with the browser and the OpenCL oracle ([`scenario`],
//! [`npy`]), and implements `pantin shallow_water` ([`cli`]).
//!
//! Grid: nx × ny cells of side dx (m). Depth η and ground g at the centres (`j·nx + i`),
//! v1 on the x-faces (`j·(nx+1) + i`), v2 on the y-faces (`j·nx + i`, ny + 1 rows).

pub mod analytic;
#[cfg(not(target_arch = "wasm32"))]
pub mod cli;
pub mod npy;
pub mod params;
#[cfg(not(target_arch = "wasm32"))]
pub mod runner;
pub mod scenario;

pub use params::PARAMS;

/// The solver kernels (init; advect_*, height_*, velocity_* for each scheme; brush), shared
/// with the browser.
pub const WATER_WGSL: &str = include_str!("../../../web/src/demos/shallow_water/water.wgsl");
/// The reductions (stats_partial, stats_final), shared with the browser.
pub const STATS_WGSL: &str = include_str!("../../../web/src/demos/shallow_water/stats.wgsl");
/// The kernels' interface, declared once for the page, this crate and the OpenCL oracle: the
/// fields of the uniform `Params`, each file's bindings, constants and entry points, the passes
/// of each scheme and the bytes they move per cell (parsed by `runner::kernels`).
pub const KERNELS_JSON: &str = include_str!("../../../web/src/demos/shallow_water/kernels.json");

/// Scheme names, indexed by `Params::scheme`.
pub const SCHEMES: [&str; 3] = ["slides", "volume", "momentum"];
/// Old scheme names still accepted by [`scenario::scheme_code`] (old, current): "course" was the
/// slides' scheme until it was renamed (it read as "coarse"); "conservative" was the volume
/// scheme's until the momentum scheme came (it conserves the volume, not the momentum).
pub const SCHEME_ALIASES: [(&str, &str); 2] = [("course", "slides"), ("conservative", "volume")];
/// Boundary names of the scenario format, indexed by `Params::boundary`.
pub const BOUNDARIES: [&str; 2] = ["walls", "open"];
