//! The chapter's parameter table (see [`crate::common::params`]): the only definition of the
//! names, units, ranges and defaults the panel, the URL and the CLI use. Per-state rows are
//! `s{k}_*` for the row of states k and k + N (k < 4; a gait uses its first N rows); their
//! defaults are the walk's, and choosing a gait sets them to its Table 1 values.

use std::f64::consts::PI;

use super::gaits::{self, Duration, Gait, MAX_ROWS, NAMES};
use super::walker::Config;
use crate::common::params::{find, Default, ParamDef};

const DIRECTIONS: [&str; 4] = ["forward", "backward", "left", "right"];
/// The two scenes: the paper's planar biped, the DeepMimic ragdoll's 3D walk.
pub const MODELS: [&str; 2] = ["2d", "3d"];

/// Defaults of the 3D scene where they differ from the planar biped's (Config3d::walk: its
/// ground carries 8 sole corners, its time step is the one it walks at).
const DT_3D: [(&str, Default); 1] = [("3d", Default::Num(2e-4))];
const STIFFNESS_3D: [(&str, Default); 1] = [("3d", Default::Num(5e4))];
const DAMPING_3D: [(&str, Default); 1] = [("3d", Default::Num(500.0))];
const FRICTION_3D: [(&str, Default); 1] = [("3d", Default::Num(0.8))];
const FALL_HEIGHT_3D: [(&str, Default); 1] = [("3d", Default::Num(0.55))];
const FALL_ANGLE_3D: [(&str, Default); 1] = [("3d", Default::Num(1.0))];

/// Field `j` of row `k` of gait `g`, in the order of a row's parameters (fc, dt, cd, cv, tor,
/// swh, swk, swa, stk, sta); a flag as 0/1, a contact-ended state's dt as 0. Rows the gait
/// does not have are 0.
const fn field(g: &Gait, k: usize, j: usize) -> f64 {
    if k >= g.rows.len() {
        return 0.0;
    }
    let r = &g.rows[k];
    match j {
        0 => match r.dt {
            Duration::FootContact => 1.0,
            Duration::Timed(_) => 0.0,
        },
        1 => match r.dt {
            Duration::FootContact => 0.0,
            Duration::Timed(t) => t,
        },
        2 => r.cd,
        3 => r.cv,
        4 => r.tor,
        5 => r.swh,
        6 => r.swk,
        7 => r.swa,
        8 => r.stk,
        _ => r.sta,
    }
}

/// Per row k and field j: every gait's value (Table 1), the default that follows `gait`.
static BY_GAIT: [[[(&str, Default); 12]; 10]; MAX_ROWS] = {
    let mut t = [[[("", Default::Num(0.0)); 12]; 10]; MAX_ROWS];
    let mut k = 0;
    while k < MAX_ROWS {
        let mut j = 0;
        while j < 10 {
            let mut g = 0;
            while g < 12 {
                let x = field(&gaits::GAITS[g], k, j);
                let d = if j == 0 {
                    Default::Bool(x != 0.0)
                } else {
                    Default::Num(x)
                };
                t[k][j][g] = (gaits::GAITS[g].name, d);
                g += 1;
            }
            j += 1;
        }
        k += 1;
    }
    t
};

/// The walk's value (the table's default) of field j of row k.
const fn walk(k: usize, j: usize) -> f64 {
    field(&gaits::GAITS[0], k, j)
}

/// The ten parameters of row `$k` (states k and k + N): defaults the walk's, following `gait`.
macro_rules! row_params {
    ($k:literal) => {
        [
            ParamDef::flag(
                concat!("s", $k, "_fc"),
                walk($k, 0) != 0.0,
                concat!(
                    "State ",
                    $k,
                    " (and its mirror) ends at swing-foot contact rather than after its dt"
                ),
            )
            .with_default_by("gait", &BY_GAIT[$k][0]),
            ParamDef::float(
                concat!("s", $k, "_dt"),
                "s",
                0.0,
                1.0,
                0.01,
                walk($k, 1),
                concat!("State ", $k, ": duration dt (when timed)"),
            )
            .with_default_by("gait", &BY_GAIT[$k][1]),
            ParamDef::float(
                concat!("s", $k, "_cd"),
                "rad/m",
                -3.0,
                3.0,
                0.01,
                walk($k, 2),
                concat!(
                    "State ",
                    $k,
                    ": balance feedback gain cd on d (stance ankle → centre of mass)"
                ),
            )
            .with_default_by("gait", &BY_GAIT[$k][2]),
            ParamDef::float(
                concat!("s", $k, "_cv"),
                "rad·s/m",
                -2.0,
                2.0,
                0.01,
                walk($k, 3),
                concat!(
                    "State ",
                    $k,
                    ": balance feedback gain cv on v (centre-of-mass velocity)"
                ),
            )
            .with_default_by("gait", &BY_GAIT[$k][3]),
            angle!($k, 4, "_tor", ": torso target (world frame)"),
            angle!($k, 5, "_swh", ": swing-hip target θd0 (world frame)"),
            angle!($k, 6, "_swk", ": swing-knee target"),
            angle!($k, 7, "_swa", ": swing-ankle target"),
            angle!($k, 8, "_stk", ": stance-knee target"),
            angle!($k, 9, "_sta", ": stance-ankle target"),
        ]
    };
}

/// A target angle of row `$k`, field `$j`.
macro_rules! angle {
    ($k:literal, $j:literal, $suffix:literal, $doc:literal) => {
        ParamDef::float(
            concat!("s", $k, $suffix),
            "rad",
            -PI,
            PI,
            0.01,
            walk($k, $j),
            concat!("State ", $k, $doc),
        )
        .with_default_by("gait", &BY_GAIT[$k][$j])
    };
}

const S0: [ParamDef; 10] = row_params!(0);
const S1: [ParamDef; 10] = row_params!(1);
const S2: [ParamDef; 10] = row_params!(2);
const S3: [ParamDef; 10] = row_params!(3);

const fn table() -> [ParamDef; N] {
    let head: [ParamDef; HEAD] = [
        ParamDef::choice("model", &MODELS, "2d", "Scene: the paper's planar 7-link biped (2d) or the DeepMimic ragdoll's 3D walk (3d)").resetting(),
        ParamDef::choice("gait", &NAMES, "walk", "Gait of the paper's Table 1 (sets every state's row)").resetting(),
        ParamDef::float("kp", "N·m/rad", 0.0, 2000.0, 1.0, 300.0, "PD stiffness kp at every joint"),
        ParamDef::float("kd", "N·m·s/rad", 0.0, 200.0, 0.5, 30.0, "PD damping kd at every joint"),
        ParamDef::float("torque_limit", "N·m", 1.0, 2000.0, 1.0, 1000.0, "Torque limit |τ| at every joint"),
        ParamDef::float("friction", "", 0.0, 2.0, 0.01, 0.65, "Ground friction coefficient μ").with_default_by("model", &FRICTION_3D),
        ParamDef::log("ground_stiffness", "N/m", 1e3, 1e6, 1e5, "Ground penalty stiffness (normal and tangential)").resetting().with_default_by("model", &STIFFNESS_3D),
        ParamDef::float("ground_damping", "N·s/m", 0.0, 20000.0, 10.0, 6000.0, "Ground penalty damping (normal and tangential)").resetting().with_default_by("model", &DAMPING_3D),
        ParamDef::float("slope", "°", -15.0, 15.0, 0.5, 0.0, "Ground slope, positive uphill").resetting(),
        ParamDef::float("slope_x", "m", 0.0, 100.0, 0.1, 1.0, "Where the slope begins (flat before it)").resetting(),
        ParamDef::float("step_height", "m", 0.0, 0.5, 0.01, 0.0, "Height of a downward step ahead (0: none)").resetting(),
        ParamDef::float("step_x", "m", 0.2, 100.0, 0.1, 3.0, "Distance of the step from the start").resetting(),
        ParamDef::log("dt", "s", 2e-5, 5e-4, 1e-4, "Time step h").resetting().with_default_by("model", &DT_3D),
        ParamDef::flag("balance_feedback", true, "Balance feedback θd = θd0 + cd·d + cv·v on the swing hip (off: cd = cv = 0)"),
        ParamDef::flag("world_frame", true, "Torso and swing hip controlled in the world frame (off: relative to the stance thigh and the trunk)"),
        ParamDef::flag("stance_hip_rule", true, "Stance hip τ_stance = −τ_torso − τ_swing (off: a plain PD on the stance hip)"),
        ParamDef::float("push_force", "N", 0.0, 2000.0, 10.0, 600.0, "Push force on the trunk"),
        ParamDef::float("push_duration", "s", 0.01, 1.0, 0.01, 0.1, "Push duration"),
        ParamDef::choice("push_direction", &DIRECTIONS, "forward", "Push direction"),
        ParamDef::float("fall_height", "m", 0.1, 1.0, 0.01, 0.5, "A fall: the hip (3d: the pelvis) lower than this above the ground").with_default_by("model", &FALL_HEIGHT_3D),
        ParamDef::float("fall_angle", "rad", 0.5, 3.0, 0.01, 1.4, "A fall: the trunk (3d: the pelvis) further than this from upright").with_default_by("model", &FALL_ANGLE_3D),
        ParamDef::float("initial_speed", "m/s", -2.0, 3.0, 0.01, 0.0, "Initial forward speed of the standing biped").resetting(),
        ParamDef::float("gravity", "m/s²", 0.0, 20.0, 0.01, 9.81, "Gravity g").resetting(),
    ];
    let mut t = [head[0]; N];
    let mut i = 0;
    while i < HEAD {
        t[i] = head[i];
        i += 1;
    }
    let rows = [S0, S1, S2, S3];
    let mut r = 0;
    while r < 4 {
        let mut j = 0;
        while j < 10 {
            t[HEAD + 10 * r + j] = rows[r][j];
            j += 1;
        }
        r += 1;
    }
    t
}

/// The shared parameters, then the rows.
const HEAD: usize = 23;
const N: usize = HEAD + 10 * MAX_ROWS;
const TABLE: [ParamDef; N] = table();
pub const PARAMS: &[ParamDef] = &TABLE;

/// Sets parameter `name` of `config` to `value` (checked against the table; enums as a name
/// through [`apply_text`]). A row beyond the gait's rows is refused.
pub fn apply(config: &mut Config, name: &str, value: f64) -> Result<(), String> {
    let def = find(PARAMS, name).ok_or_else(|| format!("simbicon has no parameter '{name}'"))?;
    let x = def.check("simbicon", value)?;
    let on = x != 0.0;
    match name {
        "gait" => {
            let g = &gaits::GAITS[x as usize];
            let keep = config.clone();
            *config = Config::paper(g);
            // a gait switch resets the rows only
            config.kp = keep.kp;
            config.kd = keep.kd;
            config.torque_limit = keep.torque_limit;
            config.ground = keep.ground;
            config.terrain = keep.terrain;
            config.dt = keep.dt;
            config.gravity = keep.gravity;
            config.balance_feedback = keep.balance_feedback;
            config.world_frame = keep.world_frame;
            config.stance_hip_rule = keep.stance_hip_rule;
            config.pushes = keep.pushes;
            config.fall_height = keep.fall_height;
            config.fall_angle = keep.fall_angle;
            config.initial_speed = keep.initial_speed;
        }
        "kp" => config.kp = x,
        "kd" => config.kd = x,
        "torque_limit" => config.torque_limit = x,
        "friction" => config.ground.friction = x,
        "ground_stiffness" => config.ground.stiffness = x,
        "ground_damping" => config.ground.damping = x,
        "slope" => config.terrain.slope = x.to_radians(),
        "slope_x" => config.terrain.slope_x = x,
        "step_height" => config.terrain.step_height = x,
        "step_x" => config.terrain.step_x = x,
        "dt" => config.dt = x,
        "balance_feedback" => config.balance_feedback = on,
        "world_frame" => config.world_frame = on,
        "stance_hip_rule" => config.stance_hip_rule = on,
        "fall_height" => config.fall_height = x,
        "fall_angle" => config.fall_angle = x,
        "initial_speed" => config.initial_speed = x,
        "gravity" => config.gravity = x,
        // the push panel's values: the CLI's pushes come from --push
        "push_force" | "push_duration" | "push_direction" => {}
        // the scene: the lab builds the walker of its model
        "model" => {}
        _ => {
            let (k, field) = name
                .strip_prefix('s')
                .and_then(|r| r.split_once('_'))
                .ok_or_else(|| format!("simbicon: '{name}' is not settable"))?;
            let k: usize = k
                .parse()
                .map_err(|_| format!("simbicon: bad row in '{name}'"))?;
            if k >= config.n_rows.min(MAX_ROWS) {
                return Err(format!(
                    "simbicon: gait {} has {} row(s) (s0..s{}); '{name}' is beyond them",
                    config.gait,
                    config.n_rows,
                    config.n_rows - 1
                ));
            }
            let r = &mut config.rows[k];
            match field {
                // the row keeps its timed dt while it ends at contact
                "fc" => {
                    r.dt = if on {
                        Duration::FootContact
                    } else {
                        Duration::Timed(config.timed_dt[k])
                    }
                }
                "dt" => {
                    config.timed_dt[k] = x;
                    if let Duration::Timed(_) = r.dt {
                        r.dt = Duration::Timed(x);
                    }
                }
                _ => {
                    if !r.set(field, x) {
                        return Err(format!("simbicon: '{name}' is not settable"));
                    }
                }
            }
        }
    }
    Ok(())
}

/// [`apply`] with the value as written: a number, `true`/`false`/`on`/`off` for a flag, an
/// option's name for an enum.
pub fn apply_text(config: &mut Config, name: &str, text: &str) -> Result<(), String> {
    let def = find(PARAMS, name).ok_or_else(|| format!("simbicon has no parameter '{name}'"))?;
    use crate::common::params::Kind;
    let x = match def.kind {
        Kind::Bool => match text {
            "true" | "on" | "1" => 1.0,
            "false" | "off" | "0" => 0.0,
            _ => return Err(format!("simbicon: {name} is on or off, got '{text}'")),
        },
        Kind::Enum { options } => options.iter().position(|o| *o == text).ok_or_else(|| {
            format!(
                "simbicon: {name} is one of {}, got '{text}'",
                options.join(", ")
            )
        })? as f64,
        _ => text
            .parse()
            .map_err(|_| format!("simbicon: {name}: '{text}' is not a number"))?,
    };
    apply(config, name, x)
}
