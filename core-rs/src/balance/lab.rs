//! The page's standing character: a [`Stander`] built from the chapter's parameters by name
//! (a JSON object; out-of-range numbers clamped, with notes) on the ragdoll of a clip (the
//! motion library's walk), and what the page draws. Wrapped for WASM by `crate::wasm::balance`.

use serde_json::Value;

use super::params::Config;
use super::report;
use super::stander::Stander;
use crate::articulated::lab::capsule_ends;
use crate::common::bvh;
use crate::common::physics::build::{build, BuildOptions};
use crate::common::skeleton::Clip;

/// The text of a JSON value as `Config::set` reads it.
fn text_of(name: &str, x: &Value) -> Result<String, String> {
    Ok(match x {
        Value::String(s) => s.clone(),
        Value::Number(n) => n.to_string(),
        Value::Bool(b) => u8::from(*b).to_string(),
        _ => return Err(format!("balance: {name} = {x} is not a number or a name")),
    })
}

/// The configuration of a JSON object of the chapter's parameters, and the clamping notes.
pub fn config_from_json(params_json: &str) -> Result<(Config, Vec<String>), String> {
    let v: Value = serde_json::from_str(if params_json.trim().is_empty() {
        "{}"
    } else {
        params_json
    })
    .map_err(|e| format!("balance: parameters: {e}"))?;
    let map = v
        .as_object()
        .ok_or("balance: the parameters are a JSON object by name")?;
    let mut c = Config::default();
    let mut notes = vec![];
    for (k, x) in map {
        if let Some(n) = c.set(k, &text_of(k, x)?)? {
            notes.push(n);
        }
    }
    Ok((c, notes))
}

/// The page's character.
pub struct Lab {
    pub stander: Stander,
}

impl Lab {
    /// The character on the ragdoll of clip `name` (BVH text), with the parameters.
    pub fn from_json(params_json: &str, name: &str, bvh_text: &str) -> Result<Lab, String> {
        let (c, notes) = config_from_json(params_json)?;
        let b = bvh::parse(bvh_text).map_err(|e| format!("{name}: {e}"))?;
        let desc = build(name, &Clip::from_bvh(&b), &BuildOptions::default())?;
        let mut stander = Stander::new(c, &desc)?;
        stander.notes.extend(notes);
        Ok(Lab { stander })
    }

    /// Changes a parameter of the running character (one that does not reset); the clamping
    /// note, if any.
    pub fn set(&mut self, name: &str, value_json: &str) -> Result<Option<String>, String> {
        let def = crate::common::params::find(super::PARAMS, name)
            .ok_or_else(|| format!("balance has no parameter '{name}'"))?;
        if def.resets {
            return Err(format!(
                "balance: {name} rebuilds the character: make a new one"
            ));
        }
        let x: Value = serde_json::from_str(value_json)
            .map_err(|e| format!("balance: {name} = {value_json}: {e}"))?;
        self.stander.config.set(name, &text_of(name, &x)?)
    }

    /// Advances up to `n` steps (fewer once the run has ended); the steps taken. The bodies
    /// are then those of the new state.
    pub fn step(&mut self, n: u64) -> u64 {
        let start = self.stander.w.steps;
        while self.stander.w.steps - start < n && !self.stander.ended() {
            self.stander.step();
        }
        self.stander.w.kinematics();
        self.stander.w.steps - start
    }

    /// The push of the panel (push_force, push_direction, push_duration, push_body) from now.
    pub fn push_panel(&mut self) -> Result<(), String> {
        let c = &self.stander.config;
        let a = c.push_direction.to_radians();
        let f = [
            c.push_force * libm::cos(a),
            0.0,
            c.push_force * libm::sin(a),
        ];
        let (d, b) = (c.push_duration, c.push_body.clone());
        self.stander.push_now(f, d, &b)
    }

    /// The bodies' capsules now: per body a, b (world, m) and the radius, 7 numbers.
    pub fn capsules(&self) -> Vec<f64> {
        let s = &self.stander;
        capsule_ends(&s.w.body.model, &s.w.bw)
            .iter()
            .filter(|(_, _, r)| *r > 0.0)
            .flat_map(|(a, b, r)| [a.x, a.y, a.z, b.x, b.y, b.z, *r])
            .collect()
    }

    /// The feet's sole corners now (world, m): 2 × 4 points, xyz.
    pub fn soles(&self) -> Vec<f64> {
        let w = &self.stander.w;
        w.corner_point
            .iter()
            .flat_map(|f| f.iter().flat_map(|p| [p.x, p.y, p.z]))
            .collect()
    }

    /// The summary, as `pantin balance run` prints it (no wall clock).
    pub fn summary(&self) -> Value {
        report::summary(&self.stander)
    }
}
