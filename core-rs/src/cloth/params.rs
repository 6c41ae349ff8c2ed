//! Parameters of the cloth lab, addressable by name (the WASM façade, the CLI's JSON files and
//! the demo's sliders all use the names of [`PARAM_NAMES`]).

use super::mesh::{Pin, GRID_MAX, GRID_MIN};
use crate::collisions::Response;
use crate::common::params::{find, ParamDef};
use crate::integrators::Method;

/// Which solver advances the cloth.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Solver {
    /// Viscoelastic springs (slide 8) integrated by one of the integrators chapter's methods.
    MassSpring(Method),
    /// Position-based dynamics, Müller et al. 2007, Algorithm 1.
    Pbd,
    /// Extended PBD (compliance, λ accumulator, substeps), Macklin et al. 2016.
    Xpbd,
}

impl Solver {
    /// Stable code: 0..=4 mass-spring with integrator code 0..=4, 5 PBD, 6 XPBD.
    pub fn code(self) -> u32 {
        match self {
            Solver::MassSpring(m) => m as u32,
            Solver::Pbd => 5,
            Solver::Xpbd => 6,
        }
    }
    /// The solver of code `code` (see [`Solver::code`]), or `None`.
    pub fn from_u32(code: u32) -> Option<Solver> {
        match code {
            5 => Some(Solver::Pbd),
            6 => Some(Solver::Xpbd),
            c => Method::from_u32(c).map(Solver::MassSpring),
        }
    }
    /// Name: `pbd`, `xpbd` or `mass_spring_<method>` (e.g. `mass_spring_rk2_midpoint`).
    pub fn name(self) -> String {
        match self {
            Solver::MassSpring(m) => format!("mass_spring_{}", m.name()),
            Solver::Pbd => "pbd".into(),
            Solver::Xpbd => "xpbd".into(),
        }
    }
    /// Parses [`Solver::name`]; `ms_<method>` and `mass_spring_rk2` are accepted too.
    pub fn from_name(s: &str) -> Option<Solver> {
        match s {
            "pbd" => Some(Solver::Pbd),
            "xpbd" => Some(Solver::Xpbd),
            _ => {
                let m = s
                    .strip_prefix("mass_spring_")
                    .or_else(|| s.strip_prefix("ms_"))?;
                Method::from_name(m).map(Solver::MassSpring)
            }
        }
    }
}

/// Every parameter of the lab. Fields marked *rebuild* change the mesh: setting them through
/// [`super::Cloth::set_param`] resets the cloth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClothParams {
    /// Solver (code in [`Solver::code`]). Default XPBD.
    pub solver: Solver,
    /// Particles per row N (*rebuild*), clamped to 2..=256. Default 24.
    pub nx: usize,
    /// Rows M (*rebuild*), clamped to 2..=256. Default 24.
    pub ny: usize,
    /// Length (m) of the cloth's longer side (*rebuild*), > 0. Default 1.
    pub size: f32,
    /// Start height (m) of the flat cloth (*rebuild*). Default 1.2.
    pub height: f32,
    /// Pinning preset (*rebuild*). Default two corners.
    pub pin: Pin,
    /// Total mass (kg), shared equally by the particles, > 0. Default 1.
    pub mass: f32,
    /// Gravity g (m/s²) along −y, ≥ 0. Default 9.81.
    pub g: f32,
    /// Mass-spring stiffness k (N per unit strain: the spring force is k·(l − l0)/l0), > 0.
    /// The equivalent linear stiffness of one spring is k/l0 (N/m). Default 20.
    pub k: f32,
    /// Mass-spring viscosity ν (N·s/m) of the springs: the force ν·(q̇2 − q̇1)·n12 along n12.
    /// Default 0.05.
    pub nu: f32,
    /// Bending factor in [0, 1]: bending springs use k·bending and ν·bending, bending
    /// constraints stiffness·bending (PBD) or compliance/bending (XPBD); 0 disables them.
    /// Default 0.1.
    pub bending: f32,
    /// Air damping rate (1/s), ≥ 0: the force −m·air·(v − wind) on every particle. Default 0.2.
    pub air: f32,
    /// Wind velocity (m/s), felt through the air drag. Default 0.
    pub wind: [f32; 3],
    /// Time step Δt (s) (range in [`PARAMS`]). Default 1/1000.
    pub dt: f32,
    /// PBD/XPBD solver iterations ns (range in [`PARAMS`]). Default 10.
    pub iterations: u32,
    /// PBD stiffness k in [0, 1] of the distance constraints. Default 1.
    pub stiffness: f32,
    /// Use the iteration-count correction k' = 1 − (1 − k)^(1/ns) (PBD). Default true.
    pub stiffness_correction: bool,
    /// XPBD compliance α (m/N) of the distance constraints (inverse stiffness), ≥ 0; 0 is
    /// inextensible. Default 1e-6.
    pub compliance: f32,
    /// XPBD substeps per step (range in [`PARAMS`]). Default 1.
    pub substeps: u32,
    /// PBD/XPBD velocity damping k_damping in [0, 1] of the paper's §3.5 (per step; XPBD spreads
    /// it over its substeps). Default 0.
    pub damping: f32,
    /// Ground plane y = 0 on. Default true.
    pub ground: bool,
    /// Contact response (ground and obstacles): penalty force or projection with restitution,
    /// as in the collisions chapter ([`Response::TimeOfImpact`] is refused). Default projection.
    pub response: Response,
    /// Penalty stiffness k_pen (N/m per particle), > 0. Default 1000.
    pub k_pen: f32,
    /// Penalty damping c_pen (N·s/m), ≥ 0. Default 1.
    pub c_pen: f32,
    /// Restitution r in [0, 1] of the projection response. Default 0.
    pub restitution: f32,
    /// Friction μ in [0, 1]: the tangential velocity is scaled by (1 − μ) at each contact.
    /// Default 0.3.
    pub friction: f32,
    /// Sphere obstacle on. Default false.
    pub sphere: bool,
    /// Sphere centre (m). Default (0, 0.6, 0).
    pub sphere_c: [f32; 3],
    /// Sphere radius (m), > 0. Default 0.25.
    pub sphere_r: f32,
    /// Capsule obstacle on. Default false.
    pub capsule: bool,
    /// Capsule axis end a (m). Default (−0.4, 0.4, 0.3).
    pub capsule_a: [f32; 3],
    /// Capsule axis end b (m). Default (0.4, 0.4, 0.3).
    pub capsule_b: [f32; 3],
    /// Capsule radius (m), > 0. Default 0.1.
    pub capsule_r: f32,
    /// Self-collision through the spatial hash on. Default false (the demo turns it on up to 64²).
    pub self_collision: bool,
    /// Cloth thickness h (m): the smallest distance between two particles that are not
    /// grid neighbours (self-collision), > 0. Default 0.01.
    pub thickness: f32,
}

impl Default for ClothParams {
    fn default() -> Self {
        ClothParams {
            solver: Solver::Xpbd,
            nx: 24,
            ny: 24,
            size: 1.0,
            height: 1.2,
            pin: Pin::Corners,
            mass: 1.0,
            g: 9.81,
            k: 20.0,
            nu: 0.05,
            bending: 0.1,
            air: 0.2,
            wind: [0.0; 3],
            dt: 1.0 / 1000.0,
            iterations: 10,
            stiffness: 1.0,
            stiffness_correction: true,
            compliance: 1e-6,
            substeps: 1,
            damping: 0.0,
            ground: true,
            response: Response::Projection,
            k_pen: 1000.0,
            c_pen: 1.0,
            restitution: 0.0,
            friction: 0.3,
            sphere: false,
            sphere_c: [0.0, 0.6, 0.0],
            sphere_r: 0.25,
            capsule: false,
            capsule_a: [-0.4, 0.4, 0.3],
            capsule_b: [0.4, 0.4, 0.3],
            capsule_r: 0.1,
            self_collision: false,
            thickness: 0.01,
        }
    }
}

/// Names of every parameter, in a stable order (booleans are 0/1, enums their codes).
pub const PARAM_NAMES: [&str; 43] = [
    "solver",
    "nx",
    "ny",
    "size",
    "height",
    "pin",
    "mass",
    "g",
    "k",
    "nu",
    "bending",
    "air",
    "wind_x",
    "wind_y",
    "wind_z",
    "dt",
    "iterations",
    "stiffness",
    "stiffness_correction",
    "compliance",
    "substeps",
    "damping",
    "ground",
    "response",
    "k_pen",
    "c_pen",
    "restitution",
    "friction",
    "sphere",
    "sphere_x",
    "sphere_y",
    "sphere_z",
    "sphere_r",
    "capsule",
    "capsule_ax",
    "capsule_ay",
    "capsule_az",
    "capsule_bx",
    "capsule_by",
    "capsule_bz",
    "capsule_r",
    "self_collision",
    "thickness",
];

/// The numeric names that the core shares with the page's table [`PARAMS`]: their range is
/// the table's. (nx and ny are clamped to the table's range with a notice; the enums are codes
/// here and names in the table.)
const TABLE_CHECKED: [&str; 15] = [
    "dt",
    "mass",
    "bending",
    "air",
    "g",
    "k",
    "nu",
    "iterations",
    "stiffness",
    "compliance",
    "substeps",
    "damping",
    "restitution",
    "friction",
    "k_pen",
];

/// Names whose change rebuilds the mesh.
pub const REBUILD_PARAMS: [&str; 5] = ["nx", "ny", "size", "height", "pin"];

fn finite(name: &str, x: f64) -> Result<f64, String> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!(
            "cloth parameter {name} must be a finite number, got {x}"
        ))
    }
}

fn in_range(name: &str, x: f64, lo: f64, hi: f64, unit: &str) -> Result<f32, String> {
    let x = finite(name, x)?;
    if x < lo || x > hi {
        return Err(format!(
            "cloth parameter {name} must be in [{lo}, {hi}]{unit}, got {x}"
        ));
    }
    Ok(x as f32)
}

fn positive(name: &str, x: f64, hi: f64, unit: &str) -> Result<f32, String> {
    let x = finite(name, x)?;
    if x <= 0.0 || x > hi {
        return Err(format!(
            "cloth parameter {name} must be in (0, {hi}]{unit}, got {x}"
        ));
    }
    Ok(x as f32)
}

fn flag(name: &str, x: f64) -> Result<bool, String> {
    match finite(name, x)? {
        0.0 => Ok(false),
        1.0 => Ok(true),
        v => Err(format!("cloth parameter {name} must be 0 or 1, got {v}")),
    }
}

fn code(name: &str, x: f64) -> Result<u32, String> {
    let x = finite(name, x)?;
    if x < 0.0 || x.fract() != 0.0 || x > 1e6 {
        return Err(format!(
            "cloth parameter {name} must be a non-negative integer, got {x}"
        ));
    }
    Ok(x as u32)
}

impl ClothParams {
    /// Sets parameter `name` to `value`. Grid sizes out of 2..=256 are clamped and the notice
    /// is returned as `Ok(Some(text))`; anything else out of range is an error and leaves the
    /// parameters unchanged.
    ///
    /// A name of the chapter's table [`PARAMS`] (dt, mass, k, iterations, ...) is checked
    /// against its range there, the one the page's slider and URL use; the names only the
    /// core has (size, sphere_x, thickness, ...) are checked here.
    pub fn set(&mut self, name: &str, value: f64) -> Result<Option<String>, String> {
        let mut notice = None;
        let x = match find(PARAMS, name) {
            Some(def) if TABLE_CHECKED.contains(&name) => def.check_f32("cloth", value)?,
            _ => value,
        };
        match name {
            "solver" => {
                let c = code(name, value)?;
                self.solver = Solver::from_u32(c).ok_or_else(|| {
                    format!("cloth parameter solver must be 0..=4 (mass-spring with that integrator), 5 (PBD) or 6 (XPBD), got {c}")
                })?;
            }
            "nx" | "ny" => {
                let v = finite(name, value)?;
                let r = libm::round(v);
                let c = r.clamp(GRID_MIN as f64, GRID_MAX as f64);
                if c != v {
                    notice = Some(format!(
                        "grid size {name} = {v} clamped to {c} (allowed {GRID_MIN}..={GRID_MAX})"
                    ));
                }
                if name == "nx" {
                    self.nx = c as usize;
                } else {
                    self.ny = c as usize;
                }
            }
            "size" => self.size = positive(name, value, 100.0, " m")?,
            "height" => self.height = in_range(name, value, -100.0, 100.0, " m")?,
            "pin" => {
                let c = code(name, value)?;
                self.pin = Pin::from_u32(c).ok_or_else(|| {
                    format!("cloth parameter pin must be 0 (none), 1 (two corners) or 2 (top edge), got {c}")
                })?;
            }
            "mass" => self.mass = x as f32,
            "g" => self.g = x as f32,
            "k" => self.k = x as f32,
            "nu" => self.nu = x as f32,
            "bending" => self.bending = x as f32,
            "air" => self.air = x as f32,
            "wind_x" => self.wind[0] = in_range(name, value, -1e3, 1e3, " m/s")?,
            "wind_y" => self.wind[1] = in_range(name, value, -1e3, 1e3, " m/s")?,
            "wind_z" => self.wind[2] = in_range(name, value, -1e3, 1e3, " m/s")?,
            "dt" => self.dt = x as f32,
            "iterations" => self.iterations = x as u32,
            "stiffness" => self.stiffness = x as f32,
            "stiffness_correction" => self.stiffness_correction = flag(name, value)?,
            "compliance" => self.compliance = x as f32,
            "substeps" => self.substeps = x as u32,
            "damping" => self.damping = x as f32,
            "ground" => self.ground = flag(name, value)?,
            "response" => {
                let c = code(name, value)?;
                self.response = match Response::from_u32(c) {
                    Some(r @ (Response::Penalty | Response::Projection)) => r,
                    _ => {
                        return Err(format!(
                        "cloth parameter response must be 0 (penalty) or 1 (projection), got {c}"
                    ))
                    }
                };
            }
            "k_pen" => self.k_pen = x as f32,
            "c_pen" => self.c_pen = in_range(name, value, 0.0, 1e6, " N·s/m")?,
            "restitution" => self.restitution = x as f32,
            "friction" => self.friction = x as f32,
            "sphere" => self.sphere = flag(name, value)?,
            "sphere_x" => self.sphere_c[0] = in_range(name, value, -100.0, 100.0, " m")?,
            "sphere_y" => self.sphere_c[1] = in_range(name, value, -100.0, 100.0, " m")?,
            "sphere_z" => self.sphere_c[2] = in_range(name, value, -100.0, 100.0, " m")?,
            "sphere_r" => self.sphere_r = positive(name, value, 100.0, " m")?,
            "capsule" => self.capsule = flag(name, value)?,
            "capsule_ax" => self.capsule_a[0] = in_range(name, value, -100.0, 100.0, " m")?,
            "capsule_ay" => self.capsule_a[1] = in_range(name, value, -100.0, 100.0, " m")?,
            "capsule_az" => self.capsule_a[2] = in_range(name, value, -100.0, 100.0, " m")?,
            "capsule_bx" => self.capsule_b[0] = in_range(name, value, -100.0, 100.0, " m")?,
            "capsule_by" => self.capsule_b[1] = in_range(name, value, -100.0, 100.0, " m")?,
            "capsule_bz" => self.capsule_b[2] = in_range(name, value, -100.0, 100.0, " m")?,
            "capsule_r" => self.capsule_r = positive(name, value, 100.0, " m")?,
            "self_collision" => self.self_collision = flag(name, value)?,
            "thickness" => self.thickness = positive(name, value, 1.0, " m")?,
            other => {
                return Err(format!(
                    "unknown cloth parameter '{other}' (known: {})",
                    PARAM_NAMES.join(", ")
                ))
            }
        }
        Ok(notice)
    }

    /// The value of parameter `name` (booleans 0/1, enums their codes), or an error for an
    /// unknown name.
    pub fn get(&self, name: &str) -> Result<f64, String> {
        let b = |x: bool| if x { 1.0 } else { 0.0 };
        Ok(match name {
            "solver" => f64::from(self.solver.code()),
            "nx" => self.nx as f64,
            "ny" => self.ny as f64,
            "size" => f64::from(self.size),
            "height" => f64::from(self.height),
            "pin" => f64::from(self.pin as u32),
            "mass" => f64::from(self.mass),
            "g" => f64::from(self.g),
            "k" => f64::from(self.k),
            "nu" => f64::from(self.nu),
            "bending" => f64::from(self.bending),
            "air" => f64::from(self.air),
            "wind_x" => f64::from(self.wind[0]),
            "wind_y" => f64::from(self.wind[1]),
            "wind_z" => f64::from(self.wind[2]),
            "dt" => f64::from(self.dt),
            "iterations" => f64::from(self.iterations),
            "stiffness" => f64::from(self.stiffness),
            "stiffness_correction" => b(self.stiffness_correction),
            "compliance" => f64::from(self.compliance),
            "substeps" => f64::from(self.substeps),
            "damping" => f64::from(self.damping),
            "ground" => b(self.ground),
            "response" => f64::from(self.response as u32),
            "k_pen" => f64::from(self.k_pen),
            "c_pen" => f64::from(self.c_pen),
            "restitution" => f64::from(self.restitution),
            "friction" => f64::from(self.friction),
            "sphere" => b(self.sphere),
            "sphere_x" => f64::from(self.sphere_c[0]),
            "sphere_y" => f64::from(self.sphere_c[1]),
            "sphere_z" => f64::from(self.sphere_c[2]),
            "sphere_r" => f64::from(self.sphere_r),
            "capsule" => b(self.capsule),
            "capsule_ax" => f64::from(self.capsule_a[0]),
            "capsule_ay" => f64::from(self.capsule_a[1]),
            "capsule_az" => f64::from(self.capsule_a[2]),
            "capsule_bx" => f64::from(self.capsule_b[0]),
            "capsule_by" => f64::from(self.capsule_b[1]),
            "capsule_bz" => f64::from(self.capsule_b[2]),
            "capsule_r" => f64::from(self.capsule_r),
            "self_collision" => b(self.self_collision),
            "thickness" => f64::from(self.thickness),
            other => return Err(format!("unknown cloth parameter '{other}'")),
        })
    }

    /// Whether changing parameter `name` rebuilds the mesh.
    pub fn rebuilds(name: &str) -> bool {
        REBUILD_PARAMS.contains(&name)
    }
}

const SOLVER_OPTIONS: [&str; 7] = [
    "ms_explicit_euler",
    "ms_symplectic_euler",
    "ms_verlet",
    "ms_rk2",
    "ms_rk4",
    "pbd",
    "xpbd",
];
const PIN_OPTIONS: [&str; 3] = ["none", "corners", "top_edge"];
const RESPONSE_OPTIONS: [&str; 2] = ["penalty", "projection"];
const OBSTACLES_OPTIONS: [&str; 4] = ["none", "sphere", "capsule", "both"];

/// The cloth chapter's parameters, as the page's panel and the URL show them (the only
/// definition of their names, units, ranges and defaults; labels are in
/// `web/src/demos/cloth/meta.ts`).
pub const PARAMS: &[ParamDef] = &[
    ParamDef::choice("solver_a", &SOLVER_OPTIONS, "ms_rk2", "Left solver"),
    ParamDef::choice("solver_b", &SOLVER_OPTIONS, "xpbd", "Right solver"),
    ParamDef::log("dt", "s", 1e-05, 0.05, 0.0005, "Dt: explicit mass-spring integrators need dt well below √(m/k)"),
    ParamDef::flag("debug", false, "Debug: one iteration per step: Step advances the PBD/XPBD cloths by one solver iteration and colours each link by its projection |Δp|"),
    ParamDef::int("nx", "", GRID_MIN as i64, GRID_MAX as i64, 24, "N (columns)").resetting(),
    ParamDef::int("ny", "", GRID_MIN as i64, GRID_MAX as i64, 24, "M (rows)").resetting(),
    ParamDef::choice("pin", &PIN_OPTIONS, "corners", "Pinning").resetting(),
    ParamDef::log("mass", "kg", 0.01, 100.0, 1.0, "Total mass"),
    ParamDef::float("bending", "", 0.0, 1.0, 0.01, 0.1, "Bending factor"),
    ParamDef::float("wind", "m/s", -20.0, 20.0, 0.1, 0.0, "Wind (x)"),
    ParamDef::float("air", "1/s", 0.0, 10.0, 0.01, 0.2, "Air damping"),
    ParamDef::float("g", "m/s²", 0.0, 30.0, 0.01, 9.81, "Gravity g"),
    ParamDef::log("k", "N", 0.1, 100000.0, 20.0, "Stiffness k: spring force k·(l − l0)/l0: one spring is k/l0 N/m"),
    ParamDef::float("nu", "N·s/m", 0.0, 5.0, 0.001, 0.05, "Viscosity ν"),
    ParamDef::int("iterations", "", 1, 100, 10, "Iterations ns"),
    ParamDef::float("stiffness", "", 0.0, 1.0, 0.001, 1.0, "PBD stiffness k"),
    ParamDef::flag("correction", true, "K′ = 1 − (1 − k)^(1/ns)"),
    ParamDef::log("compliance", "m/N", 1e-10, 1.0, 1e-06, "XPBD compliance α"),
    ParamDef::int("substeps", "", 1, 50, 1, "XPBD substeps"),
    ParamDef::float("damping", "", 0.0, 1.0, 0.001, 0.0, "Damping k_damping (§3.5)"),
    ParamDef::choice("response", &RESPONSE_OPTIONS, "projection", "Contact response"),
    ParamDef::float("restitution", "", 0.0, 1.0, 0.01, 0.0, "Restitution r"),
    ParamDef::float("friction", "", 0.0, 1.0, 0.01, 0.3, "Friction μ"),
    ParamDef::log("k_pen", "N/m", 1.0, 1000000.0, 1000.0, "Penalty stiffness"),
    ParamDef::choice("obstacles", &OBSTACLES_OPTIONS, "sphere", "Obstacles"),
    ParamDef::float("obstacle_x", "m", -1.0, 1.0, 0.01, 0.0, "Obstacle x"),
    ParamDef::float("obstacle_y", "m", 0.0, 1.5, 0.01, 0.6, "Obstacle y"),
    ParamDef::float("obstacle_z", "m", -1.0, 1.0, 0.01, 0.0, "Obstacle z"),
    ParamDef::flag("self_collision", true, "Self-collision (spatial hash): on by default up to 64² particles; larger grids turn it off"),
];
