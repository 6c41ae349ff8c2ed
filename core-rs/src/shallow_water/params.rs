//! The chapter's parameter table (see [`crate::common::params`]).

use super::{BOUNDARIES, SCHEMES, SCHEME_ALIASES};
use crate::common::params::Default::{self, Name};
use crate::common::params::ParamDef;

const PRESET_OPTIONS: [&str; 7] = [
    "drop",
    "dam_break",
    "dry_dam_break",
    "lake",
    "channel",
    "flood",
    "bowl",
];
const BRUSH_OPTIONS: [&str; 3] = ["water", "raise", "lower"];
/// The scheme each preset opens with: the slides' scheme for the slides' waves (the drop, the
/// channel), the momentum scheme where bores, dry fronts and shores matter (the slides' scheme
/// has no wet/dry rule, and the volume scheme's bores run too slowly).
const PRESET_SCHEMES: [(&str, Default); 7] = [
    ("drop", Name("slides")),
    ("dam_break", Name("momentum")),
    ("dry_dam_break", Name("momentum")),
    ("lake", Name("momentum")),
    ("channel", Name("slides")),
    ("flood", Name("momentum")),
    ("bowl", Name("momentum")),
];

/// The shallow_water chapter's parameters, as the page's panel and the URL show them (the only
/// definition of their names, units, ranges and defaults; labels are in
/// `web/src/demos/shallow_water/meta.ts`).
pub const PARAMS: &[ParamDef] = &[
    ParamDef::choice("preset", &PRESET_OPTIONS, "drop", "Preset").resetting(),
    ParamDef::int(
        "grid",
        "",
        64,
        2048,
        128,
        "Grid n (n × n cells): limited by the adapter’s buffer limits",
    )
    .with_step(64.0)
    .resetting(),
    ParamDef::choice(
        "scheme",
        &SCHEMES,
        "slides",
        "Scheme: each preset opens with its own (slides: drop, channel; momentum: the others)",
    )
    .with_aliases(&SCHEME_ALIASES)
    .with_default_by("preset", &PRESET_SCHEMES),
    ParamDef::choice(
        "boundary",
        &BOUNDARIES,
        "walls",
        "Sides: open: Sommerfeld radiation condition on the side faces",
    ),
    ParamDef::flag(
        "auto_dt",
        true,
        "Auto dt: dt = C·dx/(|v|max + √(a·hmax)), at most dt",
    ),
    ParamDef::log("dt", "s", 0.0001, 0.1, 0.02, "Dt (max with auto)"),
    ParamDef::float("cfl", "", 0.05, 1.5, 0.01, 0.4, "Courant number C"),
    ParamDef::float("gravity", "m/s²", 0.1, 30.0, 0.01, 9.81, "Gravity a"),
    ParamDef::float("damping", "1/s", 0.0, 2.0, 0.01, 0.0, "Damping"),
    ParamDef::choice("brush", &BRUSH_OPTIONS, "water", "Tool"),
    ParamDef::float("brush_radius", "m", 0.1, 2.0, 0.05, 0.5, "Radius"),
    ParamDef::float(
        "brush_amount",
        "m",
        0.005,
        0.5,
        0.005,
        0.05,
        "Height per dab",
    ),
];
