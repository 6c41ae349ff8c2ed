//! The chapter's parameter table (see [`crate::common::params`]) and the values it gives
//! ([`Config`]): the only definition of their names, units, ranges and defaults.

use serde_json::Value;

use super::walk;
use crate::common::params::{self, ParamDef};

/// Per-joint weight schemes of the frame distance.
pub const WEIGHTS: [&str; 3] = ["uniform", "depth", "legs"];

/// The chapter's parameters (the only definition of their names, units, ranges, defaults).
pub const PARAMS: &[ParamDef] = &[
    ParamDef::int("fps", "Hz", 0, 240, 30, "Frame rate every clip is resampled to (slerp); 0: the files' own rate (they must agree within 0.1 %)").resetting(),
    ParamDef::float("window", "s", 0.05, 2.0, 0.01, 0.333, "Window of the frame distance: k frames compared after one rigid alignment (Kovar: about 1/3 s)").resetting(),
    ParamDef::float("threshold", "m", 0.001, 1.0, 0.001, 0.15, "Largest aligned RMS joint distance of a transition (local minima of the distance matrix under it)").resetting(),
    ParamDef::choice("weights", &WEIGHTS, "uniform", "Per-joint weights of the distance: uniform, 1/(1 + depth in the hierarchy), or the legs doubled").resetting(),
    ParamDef::flag("blend", true, "Blend transitions over the window (root aligned, joints slerped with Kovar's smooth weight); off: a hard cut at mid-window"),
    ParamDef::choice("mode", &walk::MODES, "random", "Walk: random (seeded) or steer toward the target point"),
    ParamDef::int("seed", "", 0, 4_294_967_295, 1, "Seed of the random walk"),
    ParamDef::float("target_x", "m", -50.0, 50.0, 0.1, 3.0, "Steering target on the ground, x"),
    ParamDef::float("target_z", "m", -50.0, 50.0, 0.1, 3.0, "Steering target on the ground, z"),
    ParamDef::float("horizon", "s", 0.2, 6.0, 0.1, 2.0, "Steering search horizon: graph paths at least this long are compared (branch and bound on the path error)"),
    ParamDef::int("search_budget", "", 10, 200_000, 20_000, "Most edges the steering search expands per decision"),
    ParamDef::float("curvature", "1/m", 0.0, 2.0, 0.01, 0.5, "Path editing: largest curvature added to the root path while steering (0: off)"),
    ParamDef::flag("foot_lock", true, "Foot locking during contact (two-bone IK on each leg)"),
    ParamDef::float("contact_height", "m", 0.005, 0.3, 0.005, 0.05, "A foot is in contact below this height above the clip's lowest ankle").resetting(),
    ParamDef::float("contact_speed", "m/s", 0.01, 3.0, 0.01, 0.4, "... and slower than this (horizontal)").resetting(),
    ParamDef::float("lock_release", "s", 0.0, 0.5, 0.01, 0.1, "Foot locking: time to ease the IK out after a contact ends").resetting(),
];

/// The chapter's parameters as values.
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    pub fps: u32,
    pub window: f64,
    pub threshold: f64,
    pub weights: String,
    pub blend: bool,
    pub random: bool,
    pub seed: u64,
    pub target: [f64; 2],
    pub horizon: f64,
    pub search_budget: usize,
    pub curvature: f64,
    pub foot_lock: bool,
    pub contact_height: f64,
    pub contact_speed: f64,
    pub lock_release: f64,
}

impl Default for Config {
    fn default() -> Self {
        let mut c = Config {
            fps: 0,
            window: 0.0,
            threshold: 0.0,
            weights: String::new(),
            blend: true,
            random: true,
            seed: 0,
            target: [0.0; 2],
            horizon: 0.0,
            search_budget: 0,
            curvature: 0.0,
            foot_lock: true,
            contact_height: 0.0,
            contact_speed: 0.0,
            lock_release: 0.0,
        };
        for p in PARAMS {
            let v = match p.default {
                params::Default::Num(x) => Value::from(x),
                params::Default::Bool(b) => Value::from(b),
                params::Default::Name(n) => Value::from(n),
            };
            // the table's defaults are checked by its own test
            let _ = c.set_value(p.name, &v);
        }
        c
    }
}

impl Config {
    /// The parameters from a JSON object by name (absent ones at their defaults).
    pub fn from_json(text: &str) -> Result<Config, String> {
        let mut c = Config::default();
        if text.trim().is_empty() {
            return Ok(c);
        }
        let v: Value =
            serde_json::from_str(text).map_err(|e| format!("motion_graph parameters: {e}"))?;
        let Some(o) = v.as_object() else {
            return Err("motion_graph parameters: expected a JSON object".into());
        };
        for (k, v) in o {
            c.set_value(k, v)?;
        }
        Ok(c)
    }

    /// Sets one parameter, checked against [`PARAMS`].
    pub fn set_value(&mut self, name: &str, v: &Value) -> Result<(), String> {
        let Some(p) = params::find(PARAMS, name) else {
            return Err(format!("motion_graph has no parameter '{name}'"));
        };
        let num = || -> Result<f64, String> {
            let x = v
                .as_f64()
                .ok_or_else(|| format!("motion_graph parameter {name} must be a number"))?;
            p.check("motion_graph", x)
        };
        let flag = || {
            v.as_bool()
                .ok_or_else(|| format!("motion_graph parameter {name} must be true or false"))
        };
        let choice = |options: &[&str]| -> Result<String, String> {
            let s = v.as_str().unwrap_or("");
            if options.contains(&s) {
                Ok(s.to_string())
            } else {
                Err(format!(
                    "motion_graph parameter {name} must be one of {}, got {v}",
                    options.join(", ")
                ))
            }
        };
        match name {
            "fps" => self.fps = num()? as u32,
            "window" => self.window = num()?,
            "threshold" => self.threshold = num()?,
            "weights" => self.weights = choice(&WEIGHTS)?,
            "blend" => self.blend = flag()?,
            "mode" => self.random = choice(&walk::MODES)? == "random",
            "seed" => self.seed = num()? as u64,
            "target_x" => self.target[0] = num()?,
            "target_z" => self.target[1] = num()?,
            "horizon" => self.horizon = num()?,
            "search_budget" => self.search_budget = num()? as usize,
            "curvature" => self.curvature = num()?,
            "foot_lock" => self.foot_lock = flag()?,
            "contact_height" => self.contact_height = num()?,
            "contact_speed" => self.contact_speed = num()?,
            "lock_release" => self.lock_release = num()?,
            _ => return Err(format!("motion_graph has no parameter '{name}'")),
        }
        Ok(())
    }

    /// The window in frames at `frame_time` s per frame (at least 2).
    pub fn window_frames(&self, frame_time: f64) -> usize {
        ((self.window / frame_time).round() as usize).max(2)
    }
}
