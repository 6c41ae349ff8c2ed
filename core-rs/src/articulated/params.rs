//! The chapter's parameter table (see [`crate::common::params`]): the only definition of the
//! names, units, ranges and defaults the panel, the URL and the CLI use (labels are in
//! `web/src/demos/articulated/meta.ts`).

use std::f64::consts::PI;

use super::baraff::Stabilise;
use super::model::MAX_LINKS;
use super::sim::Integrator;
use crate::common::params::{ParamDef, LIBRARY};

const MECHANISMS: [&str; 3] = ["chain", "tree", "skeleton"];
const JOINTS: [&str; 2] = ["hinge", "ball"];

pub const PARAMS: &[ParamDef] = &[
    ParamDef::choice("mechanism", &MECHANISMS, "chain", "Mechanism: an n-link pendulum chain, a binary tree of n links, or the ragdoll chapter's skeleton of a clip hanging from its root").resetting(),
    ParamDef::int("links", "", 1, MAX_LINKS as i64, 5, "Links n of the chain or tree").resetting(),
    ParamDef::choice("joint", &JOINTS, "hinge", "Joints of the chain or tree (a skeleton keeps its own: hinges at knees and elbows, balls elsewhere)").resetting(),
    ParamDef::choice("clip", &LIBRARY, "walk", "Skeleton of: the library clip whose first frame gives the bodies (the ragdoll chapter's masses and inertias)").resetting(),
    ParamDef::flag("aba", true, "Featherstone's articulated-body algorithm").resetting(),
    ParamDef::flag("baraff", true, "Baraff's Lagrange multipliers").resetting(),
    ParamDef::flag("crba", true, "Dense: composite-rigid-body mass matrix and Cholesky").resetting(),
    ParamDef::flag("rapier_multibody", true, "rapier's multibody joints").resetting(),
    ParamDef::flag("rapier_impulse", false, "rapier's impulse joints").resetting(),
    ParamDef::choice("integrator", &Integrator::NAMES, "symplectic_euler", "Integrator of the in-house methods").resetting(),
    ParamDef::log("dt", "s", 1e-5, 1e-2, 1e-3, "Time step h").resetting(),
    ParamDef::float("gravity", "m/s²", 0.0, 20.0, 0.01, 9.81, "Gravity g").resetting(),
    ParamDef::float("damping", "N·m·s/rad", 0.0, 5.0, 0.01, 0.0, "Joint damping b (τ = −b q̇)").resetting(),
    ParamDef::choice("stabilise", &Stabilise::NAMES, "baumgarte", "Baraff's drift correction").resetting(),
    ParamDef::float("beta", "1/s", 0.0, 200.0, 1.0, 20.0, "Baumgarte's rate β (C̈ + 2βĊ + β²C = 0)").resetting(),
    ParamDef::float("initial_angle", "rad", -PI, PI, 0.01, 1.0, "Initial angle of the root joint").resetting(),
    ParamDef::flag("ground", false, "Ground (penalty springs on the capsule ends)").resetting(),
    ParamDef::float("ground_height", "m", -1.0, 2.0, 0.01, 0.8, "Ground height").resetting(),
    ParamDef::log("ground_stiffness", "N/m", 1e2, 1e6, 2e4, "Ground stiffness k").resetting(),
    ParamDef::int("iterations", "", 1, 32, 4, "rapier's solver iterations").resetting(),
];
