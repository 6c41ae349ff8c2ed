//! The course's chapters that have a core, in course order, each with its parameter table
//! (see [`crate::common::params`]). The WASM façade serves the tables to the page
//! (`chapterParams(id)`), `pantin <id> params` prints them, and the tests check every table.

use crate::common::params::ParamDef;

/// (chapter id, its parameter table), in course order.
pub const CHAPTERS: [(&str, &[ParamDef]); 11] = [
    ("integrators", crate::integrators::PARAMS),
    ("collisions", crate::collisions::PARAMS),
    ("cloth", crate::cloth::PARAMS),
    ("shallow_water", crate::shallow_water::PARAMS),
    ("mocap", crate::mocap::PARAMS),
    ("ragdoll", crate::ragdoll::PARAMS),
    ("articulated", crate::articulated::PARAMS),
    ("pd_tracking", crate::pd_tracking::PARAMS),
    ("motion_graph", crate::motion_graph::PARAMS),
    ("balance", crate::balance::PARAMS),
    ("simbicon", crate::simbicon::PARAMS),
];

/// The parameter table of chapter `id`, or `None` for an id without a core.
pub fn params_of(id: &str) -> Option<&'static [ParamDef]> {
    CHAPTERS.iter().find(|(c, _)| *c == id).map(|(_, t)| *t)
}
