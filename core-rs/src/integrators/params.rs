//! The chapter's parameter table (see [`crate::common::params`]).

use crate::common::params::ParamDef;

const SYSTEM_OPTIONS: [&str; 2] = ["spring", "pendulum"];

/// The integrators chapter's parameters, as the page's panel and the URL show them (the only
/// definition of their names, units, ranges and defaults; labels are in
/// `web/src/demos/integrators/meta.ts`).
pub const PARAMS: &[ParamDef] = &[
    ParamDef::choice("system", &SYSTEM_OPTIONS, "spring", "System").resetting(),
    ParamDef::log(
        "dt",
        "s",
        0.0005,
        1.5,
        0.02,
        "Dt: time step; past 2/ω symplectic Euler and Verlet diverge",
    ),
    ParamDef::log("k", "N/m", 0.1, 100.0, 10.0, "K").resetting(),
    ParamDef::log("m", "kg", 0.1, 10.0, 1.0, "M").resetting(),
    ParamDef::float("c", "N·s/m", 0.0, 5.0, 0.01, 0.0, "Damping c").resetting(),
    ParamDef::float("g", "m/s²", 0.1, 30.0, 0.01, 9.81, "G").resetting(),
    ParamDef::float("l", "m", 0.1, 5.0, 0.01, 1.0, "Length l").resetting(),
    ParamDef::float(
        "x0",
        "m | rad",
        -3.0,
        3.0,
        0.01,
        1.0,
        "X0 (θ0 for the pendulum)",
    )
    .resetting(),
    ParamDef::float(
        "v0",
        "m/s | rad/s",
        -10.0,
        10.0,
        0.01,
        0.0,
        "V0 (ω0 for the pendulum)",
    )
    .resetting(),
    ParamDef::flag("euler", true, "Explicit Euler"),
    ParamDef::flag("symplectic", true, "Symplectic Euler"),
    ParamDef::flag("verlet", true, "Verlet"),
    ParamDef::flag("rk2", true, "RK2 (midpoint)"),
    ParamDef::flag("rk4", true, "RK4"),
];
