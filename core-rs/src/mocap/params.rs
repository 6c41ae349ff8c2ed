//! The chapter's parameter table (see [`crate::common::params`]).

use crate::common::params::{ParamDef, LIBRARY};

const TRAILS_OPTIONS: [&str; 4] = ["none", "ends", "root", "all"];
const UNIT_OPTIONS: [&str; 6] = ["auto", "m", "cm", "mm", "inch", "cmu"];
const UP_OPTIONS: [&str; 3] = ["auto", "Y", "Z"];

/// The mocap chapter's parameters, as the page's panel and the URL show them (the only
/// definition of their names, units, ranges and defaults; labels are in
/// `web/src/demos/mocap/meta.ts`).
pub const PARAMS: &[ParamDef] = &[
    ParamDef::choice("clip", &LIBRARY, "walk", "Library clip: DeepMimic humanoid clips from the pybullet wheel, converted to BVH at set-up").resetting(),
    ParamDef::log("speed", "×", 0.05, 4.0, 1.0, "Speed"),
    ParamDef::flag("loop", true, "Loop: with root motion: each cycle starts where the last one ended"),
    ParamDef::flag("interpolate", true, "Slerp between frames"),
    ParamDef::float("radius", "m", 0.005, 0.1, 0.005, 0.025, "Bone radius"),
    ParamDef::flag("frames", false, "Joint frames"),
    ParamDef::flag("follow", true, "Camera follows the root"),
    ParamDef::choice("trails", &TRAILS_OPTIONS, "ends", "Trails"),
    ParamDef::choice("unit", &UNIT_OPTIONS, "auto", "Unit"),
    ParamDef::choice("up", &UP_OPTIONS, "auto", "Up axis"),
];
