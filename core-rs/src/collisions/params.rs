//! The chapter's parameter table (see [`crate::common::params`]).

use crate::common::params::ParamDef;

/// The collisions chapter's parameters, as the page's panel and the URL show them (the only
/// definition of their names, units, ranges and defaults; labels are in
/// `web/src/demos/collisions/meta.ts`).
pub const PARAMS: &[ParamDef] = &[
    ParamDef::log(
        "dt",
        "s",
        0.0002,
        0.05,
        0.004166666666666667,
        "Time step Δt",
    ),
    ParamDef::float("r", "", 0.0, 1.0, 0.01, 0.8, "Restitution r"),
    ParamDef::log(
        "k_pen",
        "N/m",
        10.0,
        1000000.0,
        10000.0,
        "Penalty stiffness k: the penalty lane is stable while dt < 2·√(m/k)",
    ),
    ParamDef::float("c_pen", "N·s/m", 0.0, 100.0, 0.1, 0.0, "Penalty damping"),
    ParamDef::float("friction", "", 0.0, 1.0, 0.01, 0.0, "Friction"),
    ParamDef::float("h0", "m", 0.2, 5.0, 0.01, 2.0, "Drop height h").resetting(),
    ParamDef::float("g", "m/s²", 0.0, 30.0, 0.01, 9.81, "Gravity g"),
    ParamDef::log("mass", "kg", 0.01, 100.0, 1.0, "Mass m"),
    ParamDef::log("wall_u", "m/s", 1.0, 300.0, 30.0, "Speed u").resetting(),
    ParamDef::log("wall_w", "m", 0.005, 0.5, 0.05, "Wall thickness w"),
    ParamDef::flag("trails", true, "Trails"),
];
