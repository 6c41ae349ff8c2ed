//! The page's walker: a [`Walker`] built from the chapter's parameters by name (the panel and
//! the URL, as JSON), its centre-of-mass track for the summary, pushes given while it runs, and
//! what the page draws (the bodies' capsules, the target pose as a ghost, the terrain).

use glam::DVec3;
use serde_json::{Map, Value};

use super::biped::{self, kinematics, leg, NQ, TRUNK};
use super::params::{apply, apply_text, PARAMS};
use super::report::{self, Track};
use super::walker::{paper_pushes, Config, Push, Walker};
use crate::articulated::dynamics::world_bodies;
use crate::articulated::lab::capsule_ends;
use crate::common::params::find;

/// The configuration of a JSON object of parameter values (absent ones at their defaults; the
/// gait first, so that the rows given override its rows). Rows the gait does not have
/// (`s2_*` for a two-row walk) are ignored: the page sends every row.
pub fn config_from_json(params_json: &str) -> Result<Config, String> {
    let map = params_object(params_json)?;
    let gait = map.get("gait").and_then(Value::as_str).unwrap_or("walk");
    let g = super::gaits::gait(gait).ok_or_else(|| {
        format!(
            "simbicon: gait must be one of {}, got '{gait}'",
            super::gaits::NAMES.join(", ")
        )
    })?;
    let mut c = Config::paper(g);
    for (k, x) in &map {
        if k != "gait" {
            set_value(&mut c, k, x)?;
        }
    }
    Ok(c)
}

/// The page's parameters (JSON text) as an object of the table's names; both scenes read it.
pub fn params_object(params_json: &str) -> Result<Map<String, Value>, String> {
    let v: Value = serde_json::from_str(params_json)
        .map_err(|e| format!("simbicon: the parameters are not a JSON object: {e}"))?;
    let Value::Object(map) = v else {
        return Err("simbicon: the parameters are not a JSON object".into());
    };
    if let Some(k) = map.keys().find(|k| find(PARAMS, k).is_none()) {
        return Err(format!("simbicon has no parameter '{k}'"));
    }
    Ok(map)
}

/// Sets parameter `name` of `c` to the JSON value `x` (a number, a flag, an option's name); a
/// row the gait does not have is left alone.
pub fn set_value(c: &mut Config, name: &str, x: &Value) -> Result<(), String> {
    if beyond_rows(c, name) {
        return Ok(());
    }
    match x {
        Value::String(s) => apply_text(c, name, s),
        Value::Bool(b) => apply(c, name, f64::from(u8::from(*b))),
        Value::Number(n) => apply(c, name, n.as_f64().unwrap_or(f64::NAN)),
        _ => Err(format!(
            "simbicon: {name} = {x} is not a number, flag or name"
        )),
    }
}

/// The value (JSON text) of a parameter changed while a walker runs; refused for a parameter
/// that rebuilds the walker.
pub fn live_value(name: &str, value_json: &str) -> Result<Value, String> {
    let def = find(PARAMS, name).ok_or_else(|| format!("simbicon has no parameter '{name}'"))?;
    if def.resets {
        return Err(format!(
            "simbicon: {name} rebuilds the walker: make a new one"
        ));
    }
    serde_json::from_str(value_json).map_err(|e| format!("simbicon: {name} = {value_json}: {e}"))
}

/// Whether `name` is a row parameter (`s{k}_*`) of a row the gait of `c` does not have.
fn beyond_rows(c: &Config, name: &str) -> bool {
    let row = name
        .strip_prefix('s')
        .and_then(|r| r.split_once('_'))
        .and_then(|(k, _)| k.parse::<usize>().ok());
    matches!(row, Some(k) if k >= c.n_rows)
}

/// The walker of the page and what it shows.
pub struct Lab {
    pub walker: Walker,
    track: Track,
}

impl Lab {
    pub fn new(config: Config) -> Lab {
        let walker = Walker::new(config);
        let track = Track::new(&walker);
        Lab { walker, track }
    }

    pub fn from_json(params_json: &str) -> Result<Lab, String> {
        config_from_json(params_json).map(Lab::new)
    }

    /// Changes a parameter of the running walker (one that does not reset: gains, limits,
    /// rows, ablations, friction, falls); the value as JSON text.
    pub fn set(&mut self, name: &str, value_json: &str) -> Result<(), String> {
        let def =
            find(PARAMS, name).ok_or_else(|| format!("simbicon has no parameter '{name}'"))?;
        if def.resets {
            return Err(format!(
                "simbicon: {name} rebuilds the walker: make a new one"
            ));
        }
        let x: Value = serde_json::from_str(value_json)
            .map_err(|e| format!("simbicon: {name} = {value_json}: {e}"))?;
        set_value(&mut self.walker.config, name, &x)
    }

    /// Advances up to `n` steps (fewer once the run has ended); returns the steps taken.
    pub fn step(&mut self, n: u64) -> u64 {
        self.track.step(&mut self.walker, n)
    }

    /// A push on the trunk from now on: `force` newtons (positive forward) for `duration` s.
    pub fn push_now(&mut self, force: f64, duration: f64) -> Result<(), String> {
        if !(force.is_finite() && duration.is_finite() && duration > 0.0) {
            return Err(format!(
                "simbicon: a push needs a finite force and a positive duration, got {force} N for {duration} s"
            ));
        }
        let time = self.walker.time();
        self.walker.config.pushes.push(Push {
            time,
            force,
            duration,
        });
        Ok(())
    }

    /// Replaces the pushes by the paper's protocol (10 pushes, 5 s apart from t = 5 s) of
    /// `force` newtons for `duration` seconds each; for a fresh lab (the push test).
    pub fn paper_protocol(&mut self, force: f64, duration: f64) {
        self.walker.config.pushes = paper_pushes(force)
            .into_iter()
            .map(|p| Push { duration, ..p })
            .collect();
    }

    /// The run's summary, as `pantin simbicon run` prints it (without the wall-clock fields).
    pub fn summary(&self) -> Value {
        let mut track = self.track.clone();
        track.sample(&self.walker);
        report::summary(&self.walker, track.samples())
    }

    /// The bodies' capsules at `q`: per body end points a, b (world, z = 0) and the radius, 7
    /// numbers (the slides of the floating base have none and are left out).
    pub fn capsules_at(&self, q: &[f64]) -> Vec<f64> {
        let model = &self.walker.model;
        let mut bodies = Vec::with_capacity(model.bodies.len());
        world_bodies(model, q, &[0.0; NQ], &mut bodies);
        capsule_ends(model, &bodies)
            .iter()
            .filter(|(_, _, r)| *r > 0.0)
            .flat_map(|(a, b, r)| [a.x, a.y, a.z, b.x, b.y, b.z, *r])
            .collect()
    }

    /// The capsules of the biped now.
    pub fn capsules(&self) -> Vec<f64> {
        self.capsules_at(&self.walker.q)
    }

    /// The pose the controller aims at, from the hip as it is: the trunk at its target, the
    /// stance thigh where it is, the swing thigh at its target (with the balance feedback),
    /// the knees and ankles at theirs. Frames as the controller reads them (world, or parent
    /// with `world_frame` off).
    pub fn target_pose(&self) -> Vec<f64> {
        let w = &self.walker;
        let c = &w.control;
        let (st, sw) = (c.stance, 1 - c.stance);
        let [tor, swh, swk, swa, stk, sta] = c.targets;
        let mut q = w.q.clone();
        let stance_thigh = w.kin.link[st][0];
        let (trunk, swing_hip) = if w.config.world_frame {
            (tor, swh - tor)
        } else {
            (stance_thigh + tor, swh)
        };
        q[TRUNK] = trunk;
        q[leg(st)] = stance_thigh - trunk;
        q[leg(st) + 1] = stk;
        q[leg(st) + 2] = sta;
        q[leg(sw)] = swing_hip;
        q[leg(sw) + 1] = swk;
        q[leg(sw) + 2] = swa;
        q
    }

    /// The ghost: the capsules of [`Lab::target_pose`].
    pub fn ghost(&self) -> Vec<f64> {
        self.capsules_at(&self.target_pose())
    }

    /// The terrain's profile between x0 and x1 (m) as (x, y) points, its corners included (the
    /// slope's start, both edges of the step).
    pub fn terrain(&self, x0: f64, x1: f64) -> Vec<f64> {
        let t = &self.walker.config.terrain;
        let mut xs = vec![x0, x1];
        for x in [t.slope_x, t.step_x] {
            if x > x0 && x < x1 {
                xs.push(x);
            }
        }
        xs.sort_by(f64::total_cmp);
        let mut out = Vec::with_capacity(4 * xs.len());
        for (i, &x) in xs.iter().enumerate() {
            let at_step = t.step_height > 0.0 && x == t.step_x && i > 0;
            if at_step {
                // the edge: the top, then the foot of the step
                out.extend([x, t.height(x - 1e-9)]);
            }
            out.extend([x, t.height(x)]);
        }
        out
    }

    /// The centre of mass (m) and its velocity (m/s), as x, y, vx, vy.
    pub fn com(&self) -> [f64; 4] {
        let k = kinematics(&self.walker.q, &self.walker.qd);
        [k.com[0], k.com[1], k.com_v[0], k.com_v[1]]
    }

    /// The trunk's centre (for the push arrow): world point, z = 0.
    pub fn trunk_centre(&self) -> DVec3 {
        let k = &self.walker.kin;
        let h = 0.5 * biped::TRUNK_LENGTH;
        DVec3::new(
            k.hip[0] - h * k.trunk_sc[0],
            k.hip[1] + h * k.trunk_sc[1],
            0.0,
        )
    }
}
