//! The chapter's parameter table and the configuration it fills.

use crate::common::params::{find, Default, Kind, ParamDef};

/// The balance controllers, in the order of the `controller` parameter.
pub const CONTROLLERS: [&str; 5] = ["none", "ankle", "hip", "step", "optimise"];

/// The bodies a push may act on (`root` is the pelvis, `head` the neck).
pub const PUSH_BODIES: [&str; 4] = ["chest", "pelvis", "neck", "thigh_r"];

pub const PARAMS: &[ParamDef] = &[
    ParamDef::choice(
        "controller",
        &CONTROLLERS,
        "ankle",
        "balance controller: none (PD hold), ankle, hip (+ virtual COM force), step, optimise (each but none and optimise adds to the one before)",
    ),
    ParamDef::log("dt", "s", 5e-5, 5e-4, 2e-4, "simulation time step").resetting(),
    ParamDef::int(
        "control_every",
        "",
        1,
        50,
        10,
        "simulation steps per control step (indicators, balance layer; the PD runs every step)",
    ),
    ParamDef::float("gravity", "m/s²", 0.0, 20.0, 0.1, 9.81, "gravity").resetting(),
    ParamDef::float("friction", "", 0.0, 2.0, 0.05, 0.8, "Coulomb friction μ of the ground"),
    ParamDef::log(
        "ground_stiffness",
        "N/m",
        1e4,
        2e5,
        5e4,
        "penalty stiffness per sole corner",
    ),
    ParamDef::log(
        "ground_damping",
        "N·s/m",
        50.0,
        2000.0,
        500.0,
        "penalty damping per sole corner",
    ),
    ParamDef::float(
        "pd_omega",
        "rad/s",
        5.0,
        60.0,
        1.0,
        30.0,
        "PD natural frequency ω of every joint group: kp = ω²·I, kd = 2ζω·I (pd_tracking)",
    ),
    ParamDef::float("pd_zeta", "", 0.1, 3.0, 0.05, 1.0, "PD damping ratio ζ"),
    ParamDef::float(
        "torque_scale",
        "",
        0.1,
        3.0,
        0.05,
        1.0,
        "multiplier of pd_tracking's torque limits per kg",
    ),
    ParamDef::float(
        "ankle_kp",
        "1/s²",
        0.0,
        200.0,
        1.0,
        60.0,
        "ankle strategy: COM acceleration per metre of offset from the polygon centre; the planted soles' COP goes where the inverted pendulum needs it, p = x + (kp·e + kd·v)/ω², inside the sole",
    ),
    ParamDef::float(
        "ankle_kd",
        "1/s",
        0.0,
        40.0,
        0.5,
        15.0,
        "ankle strategy: COM acceleration per m/s of COM velocity",
    ),
    ParamDef::float(
        "cop_margin",
        "m",
        0.0,
        0.04,
        0.002,
        0.01,
        "ankle strategy: how far inside the sole's edges the ankles keep the COP (so that the foot does not tip)",
    ),
    ParamDef::float(
        "hip_kp",
        "1/s²",
        0.0,
        400.0,
        1.0,
        200.0,
        "hip strategy: COM acceleration per metre of offset; what the soles' COP cannot give comes from pitching the trunk (hip torque W·Δp)",
    ),
    ParamDef::float(
        "hip_kd",
        "1/s",
        0.0,
        100.0,
        0.5,
        40.0,
        "hip strategy: COM acceleration per m/s",
    ),
    ParamDef::float(
        "hip_bend",
        "rad",
        0.0,
        1.2,
        0.05,
        0.5,
        "hip strategy: how far the planted hips bend the trunk toward the fall while the soles cannot hold the COP",
    ),
    ParamDef::float(
        "step_threshold",
        "m",
        -0.1,
        0.1,
        0.005,
        0.0,
        "step strategy: step when the capture point's margin falls below this",
    ),
    ParamDef::float(
        "step_duration",
        "s",
        0.15,
        1.0,
        0.01,
        0.3,
        "step strategy: swing time",
    ),
    ParamDef::float(
        "step_height",
        "m",
        0.0,
        0.2,
        0.005,
        0.05,
        "step strategy: swing foot clearance",
    ),
    ParamDef::float(
        "step_max",
        "m",
        0.1,
        0.8,
        0.01,
        0.5,
        "step strategy: longest step from the stance ankle",
    ),
    ParamDef::float(
        "step_offset",
        "m",
        0.0,
        0.2,
        0.005,
        0.05,
        "step strategy: the swing foot lands this far beyond the capture point",
    ),
    ParamDef::int(
        "opt_iters",
        "",
        1,
        10,
        3,
        "optimise: Gauss–Newton iterations per control step",
    ),
    ParamDef::log(
        "opt_lambda",
        "m²/rad²",
        1e-5,
        1.0,
        0.1,
        "optimise: weight of the deviation from the standing pose",
    ),
    ParamDef::choice(
        "opt_target",
        &["capture", "com"],
        "capture",
        "optimise: bring the capture point or the COM projection to the polygon centre",
    ),
    ParamDef::choice(
        "one_foot_leg",
        &["right", "left"],
        "right",
        "one_foot: the leg that stays on the ground",
    ),
    ParamDef::float(
        "one_foot_hold",
        "s",
        0.5,
        30.0,
        0.5,
        10.0,
        "one_foot: time on one foot before putting it down",
    ),
    ParamDef::float(
        "shift_rate",
        "1/s",
        0.1,
        20.0,
        0.1,
        1.0,
        "weight shift: rate at which the lean integrates the capture point's lateral error to the stance foot",
    ),
    ParamDef::float(
        "fall_fraction",
        "",
        0.3,
        0.95,
        0.01,
        0.7,
        "a fall: the COM below this fraction of its standing height",
    ),
    ParamDef::float(
        "push_force",
        "N",
        0.0,
        1000.0,
        5.0,
        100.0,
        "the page's push: magnitude",
    ),
    ParamDef::float(
        "push_direction",
        "°",
        -180.0,
        180.0,
        5.0,
        0.0,
        "the page's push: direction in the ground plane (0 forward +x, 90 to the right +z)",
    ),
    ParamDef::float(
        "push_duration",
        "s",
        0.01,
        1.0,
        0.01,
        0.2,
        "the page's push: duration",
    ),
    ParamDef::choice("push_body", &PUSH_BODIES, "chest", "the page's push: body"),
    ParamDef::float(
        "noise",
        "rad/s",
        0.0,
        0.1,
        0.001,
        0.0,
        "initial joint-rate noise (uniform ±noise) and ±20·noise relative ground stiffness",
    )
    .resetting(),
    ParamDef::int("seed", "", 0, 1_000_000, 1, "seed of the noise").resetting(),
];

/// The balance controller.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Controller {
    None,
    Ankle,
    Hip,
    Step,
    Optimise,
}

impl Controller {
    pub fn parse(s: &str) -> Option<Controller> {
        Some(match s {
            "none" => Controller::None,
            "ankle" => Controller::Ankle,
            "hip" => Controller::Hip,
            "step" => Controller::Step,
            "optimise" | "optimize" => Controller::Optimise,
            _ => return None,
        })
    }
    pub fn name(self) -> &'static str {
        CONTROLLERS[self as usize]
    }
    /// Whether the ankle feedback runs (every controller but none).
    pub fn ankle(self) -> bool {
        self != Controller::None
    }
    /// Whether the virtual COM force runs (hip and step).
    pub fn hip(self) -> bool {
        matches!(self, Controller::Hip | Controller::Step)
    }
}

/// A push: `force` (N, world) on `body` from `time` for `duration` s.
#[derive(Clone, Debug, PartialEq)]
pub struct Push {
    pub time: f64,
    pub force: [f64; 3],
    pub duration: f64,
    pub body: String,
}

/// Everything a run depends on (the table's values, typed).
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    pub controller: Controller,
    pub dt: f64,
    pub control_every: u32,
    pub gravity: f64,
    pub friction: f64,
    pub ground_stiffness: f64,
    pub ground_damping: f64,
    pub pd_omega: f64,
    pub pd_zeta: f64,
    pub torque_scale: f64,
    pub ankle_kp: f64,
    pub ankle_kd: f64,
    pub cop_margin: f64,
    pub hip_kp: f64,
    pub hip_kd: f64,
    pub hip_bend: f64,
    pub step_threshold: f64,
    pub step_duration: f64,
    pub step_height: f64,
    pub step_max: f64,
    pub step_offset: f64,
    pub opt_iters: u32,
    pub opt_lambda: f64,
    /// true: the capture point (opt_target = capture), false: the COM projection.
    pub opt_capture: bool,
    /// 0: right stays down, 1: left.
    pub one_foot_leg: usize,
    pub one_foot_hold: f64,
    pub shift_rate: f64,
    pub fall_fraction: f64,
    pub push_force: f64,
    pub push_direction: f64,
    pub push_duration: f64,
    pub push_body: String,
    pub noise: f64,
    pub seed: u64,
    pub pushes: Vec<Push>,
    /// When to start the one-foot sequence (s), if at all.
    pub one_foot: Option<f64>,
}

impl std::default::Default for Config {
    fn default() -> Config {
        let mut c = Config {
            controller: Controller::Ankle,
            dt: 0.0,
            control_every: 0,
            gravity: 0.0,
            friction: 0.0,
            ground_stiffness: 0.0,
            ground_damping: 0.0,
            pd_omega: 0.0,
            pd_zeta: 0.0,
            torque_scale: 0.0,
            ankle_kp: 0.0,
            ankle_kd: 0.0,
            cop_margin: 0.0,
            hip_kp: 0.0,
            hip_kd: 0.0,
            hip_bend: 0.0,
            step_threshold: 0.0,
            step_duration: 0.0,
            step_height: 0.0,
            step_max: 0.0,
            step_offset: 0.0,
            opt_iters: 0,
            opt_lambda: 0.0,
            opt_capture: true,
            one_foot_leg: 0,
            one_foot_hold: 0.0,
            shift_rate: 0.0,
            fall_fraction: 0.0,
            push_force: 0.0,
            push_direction: 0.0,
            push_duration: 0.0,
            push_body: "chest".into(),
            noise: 0.0,
            seed: 0,
            pushes: vec![],
            one_foot: None,
        };
        for p in PARAMS {
            let v = match p.default {
                Default::Num(x) => x.to_string(),
                Default::Bool(b) => b.to_string(),
                Default::Name(n) => n.to_string(),
            };
            // the table's defaults are in range
            let _ = c.set(p.name, &v);
        }
        c
    }
}

impl Config {
    /// Sets `name` from its text. A number out of range is clamped to the range; the message
    /// (`Ok(Some(..))`) says so. Unknown names, bad numbers and unknown options are errors.
    pub fn set(&mut self, name: &str, value: &str) -> Result<Option<String>, String> {
        let def = find(PARAMS, name).ok_or_else(|| {
            let names: Vec<&str> = PARAMS.iter().map(|p| p.name).collect();
            format!(
                "balance has no parameter '{name}' (parameters: {})",
                names.join(", ")
            )
        })?;
        let value = value.trim();
        if let Kind::Enum { options } = def.kind {
            let v = if name == "controller" && value == "optimize" {
                "optimise"
            } else {
                value
            };
            if !options.contains(&v) {
                return Err(format!(
                    "balance: {name} is one of {}, got '{value}'",
                    options.join(", ")
                ));
            }
            match name {
                "controller" => self.controller = Controller::parse(v).unwrap_or(Controller::None),
                "opt_target" => self.opt_capture = v == "capture",
                "one_foot_leg" => self.one_foot_leg = usize::from(v == "left"),
                "push_body" => self.push_body = v.to_string(),
                _ => unreachable!("every enum is set above"),
            }
            return Ok(None);
        }
        let x: f64 = value
            .parse()
            .ok()
            .filter(|x: &f64| x.is_finite())
            .ok_or_else(|| format!("balance: {name}: '{value}' is not a finite number"))?;
        let (lo, hi) = def.range();
        let mut y = x.clamp(lo, hi);
        if !matches!(def.kind, Kind::Float { .. }) {
            y = y.round();
        }
        let note = (y != x).then(|| {
            format!(
                "balance: {name} = {x} is outside [{lo}, {hi}]{}: clamped to {y}",
                if def.unit.is_empty() {
                    String::new()
                } else {
                    format!(" {}", def.unit)
                }
            )
        });
        match name {
            "dt" => self.dt = y,
            "control_every" => self.control_every = y as u32,
            "gravity" => self.gravity = y,
            "friction" => self.friction = y,
            "ground_stiffness" => self.ground_stiffness = y,
            "ground_damping" => self.ground_damping = y,
            "pd_omega" => self.pd_omega = y,
            "pd_zeta" => self.pd_zeta = y,
            "torque_scale" => self.torque_scale = y,
            "ankle_kp" => self.ankle_kp = y,
            "ankle_kd" => self.ankle_kd = y,
            "cop_margin" => self.cop_margin = y,
            "hip_kp" => self.hip_kp = y,
            "hip_kd" => self.hip_kd = y,
            "hip_bend" => self.hip_bend = y,
            "step_threshold" => self.step_threshold = y,
            "step_duration" => self.step_duration = y,
            "step_height" => self.step_height = y,
            "step_max" => self.step_max = y,
            "step_offset" => self.step_offset = y,
            "opt_iters" => self.opt_iters = y as u32,
            "opt_lambda" => self.opt_lambda = y,
            "one_foot_hold" => self.one_foot_hold = y,
            "shift_rate" => self.shift_rate = y,
            "fall_fraction" => self.fall_fraction = y,
            "push_force" => self.push_force = y,
            "push_direction" => self.push_direction = y,
            "push_duration" => self.push_duration = y,
            "noise" => self.noise = y,
            "seed" => self.seed = y as u64,
            _ => unreachable!("every number is set above"),
        }
        Ok(note)
    }

    /// `name=value,...` (the CLI's `--set`): the clamping messages.
    pub fn set_list(&mut self, list: &str) -> Result<Vec<String>, String> {
        let mut notes = vec![];
        for item in list.split(',').filter(|x| !x.trim().is_empty()) {
            let (k, v) = item
                .split_once('=')
                .ok_or_else(|| format!("--set: '{item}' is not name=value"))?;
            if let Some(n) = self.set(k.trim(), v)? {
                notes.push(n);
            }
        }
        Ok(notes)
    }
}
