//! The chapter's parameter table (see [`crate::common::params`]): the only definition of the
//! names, units, ranges and defaults the panel, the URL and the CLI use. Per-state rows are
//! `s{k}_*` for the row of states k and k + N (k < 4; a gait uses its first N rows); their
//! defaults are the walk's, and choosing a gait sets them to its Table 1 values.

use std::f64::consts::PI;

use super::gaits::{self, Duration, MAX_ROWS, NAMES};
use super::walker::Config;
use crate::common::params::{find, ParamDef};

const DIRECTIONS: [&str; 2] = ["forward", "backward"];

macro_rules! row_params {
    ($k:literal, $fc:expr, $dt:expr, $cd:expr, $cv:expr, $tor:expr, $swh:expr, $swk:expr, $swa:expr, $stk:expr, $sta:expr) => {
        [
            ParamDef::flag(
                concat!("s", $k, "_fc"),
                $fc,
                concat!(
                    "State ",
                    $k,
                    " (and its mirror) ends at swing-foot contact rather than after its dt"
                ),
            ),
            ParamDef::float(
                concat!("s", $k, "_dt"),
                "s",
                0.0,
                1.0,
                0.01,
                $dt,
                concat!("State ", $k, ": duration dt (when timed)"),
            ),
            ParamDef::float(
                concat!("s", $k, "_cd"),
                "rad/m",
                -3.0,
                3.0,
                0.01,
                $cd,
                concat!(
                    "State ",
                    $k,
                    ": balance feedback gain cd on d (stance ankle → centre of mass)"
                ),
            ),
            ParamDef::float(
                concat!("s", $k, "_cv"),
                "rad·s/m",
                -2.0,
                2.0,
                0.01,
                $cv,
                concat!(
                    "State ",
                    $k,
                    ": balance feedback gain cv on v (centre-of-mass velocity)"
                ),
            ),
            ParamDef::float(
                concat!("s", $k, "_tor"),
                "rad",
                -PI,
                PI,
                0.01,
                $tor,
                concat!("State ", $k, ": torso target (world frame)"),
            ),
            ParamDef::float(
                concat!("s", $k, "_swh"),
                "rad",
                -PI,
                PI,
                0.01,
                $swh,
                concat!("State ", $k, ": swing-hip target θd0 (world frame)"),
            ),
            ParamDef::float(
                concat!("s", $k, "_swk"),
                "rad",
                -PI,
                PI,
                0.01,
                $swk,
                concat!("State ", $k, ": swing-knee target"),
            ),
            ParamDef::float(
                concat!("s", $k, "_swa"),
                "rad",
                -PI,
                PI,
                0.01,
                $swa,
                concat!("State ", $k, ": swing-ankle target"),
            ),
            ParamDef::float(
                concat!("s", $k, "_stk"),
                "rad",
                -PI,
                PI,
                0.01,
                $stk,
                concat!("State ", $k, ": stance-knee target"),
            ),
            ParamDef::float(
                concat!("s", $k, "_sta"),
                "rad",
                -PI,
                PI,
                0.01,
                $sta,
                concat!("State ", $k, ": stance-ankle target"),
            ),
        ]
    };
}

const S0: [ParamDef; 10] =
    row_params!(0, false, 0.30, 0.0, 0.20, 0.0, 0.40, -1.10, 0.20, -0.05, 0.20);
const S1: [ParamDef; 10] =
    row_params!(1, true, 0.0, 2.20, 0.0, 0.0, -0.70, -0.05, 0.20, -0.10, 0.20);
const S2: [ParamDef; 10] = row_params!(2, false, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
const S3: [ParamDef; 10] = row_params!(3, false, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);

const fn table() -> [ParamDef; 62] {
    let head: [ParamDef; 22] = [
        ParamDef::choice("gait", &NAMES, "walk", "Gait of the paper's Table 1 (sets every state's row)").resetting(),
        ParamDef::float("kp", "N·m/rad", 0.0, 2000.0, 1.0, 300.0, "PD stiffness kp at every joint"),
        ParamDef::float("kd", "N·m·s/rad", 0.0, 200.0, 0.5, 30.0, "PD damping kd at every joint"),
        ParamDef::float("torque_limit", "N·m", 1.0, 2000.0, 1.0, 1000.0, "Torque limit |τ| at every joint"),
        ParamDef::float("friction", "", 0.0, 2.0, 0.01, 0.65, "Ground friction coefficient μ"),
        ParamDef::log("ground_stiffness", "N/m", 1e3, 1e6, 1e5, "Ground penalty stiffness (normal and tangential)").resetting(),
        ParamDef::float("ground_damping", "N·s/m", 0.0, 20000.0, 10.0, 6000.0, "Ground penalty damping (normal and tangential)").resetting(),
        ParamDef::float("slope", "°", -15.0, 15.0, 0.5, 0.0, "Ground slope, positive uphill").resetting(),
        ParamDef::float("slope_x", "m", 0.0, 100.0, 0.1, 1.0, "Where the slope begins (flat before it)").resetting(),
        ParamDef::float("step_height", "m", 0.0, 0.5, 0.01, 0.0, "Height of a downward step ahead (0: none)").resetting(),
        ParamDef::float("step_x", "m", 0.2, 100.0, 0.1, 3.0, "Distance of the step from the start").resetting(),
        ParamDef::log("dt", "s", 2e-5, 5e-4, 1e-4, "Time step h").resetting(),
        ParamDef::flag("balance_feedback", true, "Balance feedback θd = θd0 + cd·d + cv·v on the swing hip (off: cd = cv = 0)"),
        ParamDef::flag("world_frame", true, "Torso and swing hip controlled in the world frame (off: relative to the stance thigh and the trunk)"),
        ParamDef::flag("stance_hip_rule", true, "Stance hip τ_stance = −τ_torso − τ_swing (off: a plain PD on the stance hip)"),
        ParamDef::float("push_force", "N", 0.0, 2000.0, 10.0, 600.0, "Push force on the trunk"),
        ParamDef::float("push_duration", "s", 0.01, 1.0, 0.01, 0.1, "Push duration"),
        ParamDef::choice("push_direction", &DIRECTIONS, "forward", "Push direction"),
        ParamDef::float("fall_height", "m", 0.1, 1.0, 0.01, 0.5, "A fall: the hip lower than this above the ground"),
        ParamDef::float("fall_angle", "rad", 0.5, 3.0, 0.01, 1.4, "A fall: the trunk further than this from upright"),
        ParamDef::float("initial_speed", "m/s", -2.0, 3.0, 0.01, 0.0, "Initial forward speed of the standing biped").resetting(),
        ParamDef::float("gravity", "m/s²", 0.0, 20.0, 0.01, 9.81, "Gravity g").resetting(),
    ];
    let mut t = [head[0]; 62];
    let mut i = 0;
    while i < 22 {
        t[i] = head[i];
        i += 1;
    }
    let rows = [S0, S1, S2, S3];
    let mut r = 0;
    while r < 4 {
        let mut j = 0;
        while j < 10 {
            t[22 + 10 * r + j] = rows[r][j];
            j += 1;
        }
        r += 1;
    }
    t
}

const TABLE: [ParamDef; 62] = table();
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
                "fc" => {
                    r.dt = if on {
                        Duration::FootContact
                    } else {
                        Duration::Timed(
                            find(PARAMS, &format!("s{k}_dt"))
                                .expect("in the table")
                                .default_number(),
                        )
                    }
                }
                "dt" => r.dt = Duration::Timed(x),
                "cd" => r.cd = x,
                "cv" => r.cv = x,
                "tor" => r.tor = x,
                "swh" => r.swh = x,
                "swk" => r.swk = x,
                "swa" => r.swa = x,
                "stk" => r.stk = x,
                "sta" => r.sta = x,
                _ => return Err(format!("simbicon: '{name}' is not settable")),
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
