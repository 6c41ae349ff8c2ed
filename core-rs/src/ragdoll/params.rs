//! The chapter's parameter table (see [`crate::common::params`]).

use crate::common::params::{ParamDef, LIBRARY};
use crate::common::physics::world::{
    DAMPING_RANGE, FRICTION_RANGE, GRAVITY_RANGE, ITERATIONS_RANGE, RESTITUTION_RANGE,
};

const FORMULATION_OPTIONS: [&str; 2] = ["impulse", "multibody"];
const LIMITS_OPTIONS: [&str; 3] = ["none", "selected", "all"];

/// The ragdoll chapter's parameters, as the page's panel and the URL show them (the only
/// definition of their names, units, ranges and defaults; labels are in
/// `web/src/demos/ragdoll/meta.ts`).
pub const PARAMS: &[ParamDef] = &[
    ParamDef::choice("clip", &LIBRARY, "walk", "Library clip: DeepMimic humanoid clips (pybullet, zlib licence), as in the mocap chapter").resetting(),
    ParamDef::float("limp_at", "s", 0.0, 30.0, 0.05, 1.0, "Go limp automatically at: mocap time of the automatic hand-over after a reset; the button goes limp at any moment").resetting(),
    ParamDef::float("drop_height", "m", 0.0, 5.0, 0.05, 1.0, "Drop height"),
    ParamDef::choice("formulation", &FORMULATION_OPTIONS, "impulse", "Joints").resetting(),
    ParamDef::float("gravity", "m/s²", GRAVITY_RANGE.0, GRAVITY_RANGE.1, 0.01, 9.81, "Gravity g"),
    ParamDef::float("friction", "", FRICTION_RANGE.0, FRICTION_RANGE.1, 0.01, 0.8, "Friction μ"),
    ParamDef::float("restitution", "", RESTITUTION_RANGE.0, RESTITUTION_RANGE.1, 0.01, 0.0, "Restitution e"),
    ParamDef::int("iterations", "", ITERATIONS_RANGE.0 as i64, ITERATIONS_RANGE.1 as i64, 8, "Solver iterations"),
    ParamDef::float("damping", "1/s", DAMPING_RANGE.0, DAMPING_RANGE.1, 0.1, 0.5, "Angular damping"),
    ParamDef::flag("stairs", false, "Stairs").resetting(),
    ParamDef::flag("obstacles", false, "Obstacles").resetting(),
    ParamDef::float("radius_scale", "×", 0.3, 2.0, 0.05, 1.0, "Capsule radius scale").resetting(),
    ParamDef::float("ball_speed", "m/s", 1.0, 40.0, 0.5, 12.0, "Ball speed"),
    ParamDef::log("ball_mass", "kg", 0.05, 20.0, 2.0, "Ball mass"),
    ParamDef::choice("limits", &LIMITS_OPTIONS, "selected", "Joint limits drawn"),
];
