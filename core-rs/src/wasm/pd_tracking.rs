//! JS wrapper of [`crate::pd_tracking::lab::PdLab`] (chapter `pd_tracking`). Arrays come back as
//! copies; every error is a thrown `Error` with the core's message.

use wasm_bindgen::prelude::*;

use super::*;
use crate::common::bvh;
use crate::pd_tracking::gains::JointGroup;
use crate::pd_tracking::lab::PdLab;
use crate::pd_tracking::params::{param_names, PdParams};

/// Names of the PD parameters, for `set_param` / `param`.
#[wasm_bindgen]
pub fn pd_param_names() -> Vec<String> {
    param_names()
}

/// [`PdLab`] for JS.
#[wasm_bindgen]
pub struct PdTrackerJs {
    lab: PdLab,
}

fn per_group(f: impl Fn(JointGroup) -> Option<f64>) -> Vec<f64> {
    JointGroup::ALL
        .iter()
        .map(|g| f(*g).unwrap_or(f64::NAN))
        .collect()
}

#[wasm_bindgen]
impl PdTrackerJs {
    /// A ragdoll built from the BVH's skeleton, tracking its motion with the default
    /// parameters. Throws on a malformed file or a skeleton the ragdoll refuses.
    #[wasm_bindgen(constructor)]
    pub fn new(bvh_text: &str) -> Result<PdTrackerJs, JsError> {
        let b = bvh::parse(bvh_text).map_err(|e| js_err(e.to_string()))?;
        PdLab::new(&b, PdParams::default())
            .map(|lab| PdTrackerJs { lab })
            .map_err(js_err)
    }

    /// Sets a parameter by name; returns a notice ('' if none; out-of-range values are clamped).
    pub fn set_param(&mut self, name: &str, value: f64) -> Result<String, JsError> {
        self.lab
            .set_param(name, value)
            .map(|n| n.unwrap_or_default())
            .map_err(js_err)
    }

    pub fn param(&self, name: &str) -> Result<f64, JsError> {
        self.lab.params.get(name).map_err(js_err)
    }

    pub fn reset(&mut self) {
        self.lab.reset();
    }

    /// The ragdoll on the mocap at time t (s), statistics restarted.
    pub fn restart_at(&mut self, t: f64) {
        self.lab.restart_at(t);
    }

    /// Advances n steps (none once exploded); returns the steps taken.
    pub fn step(&mut self, n: u32) -> u32 {
        self.lab.step(u64::from(n)) as u32
    }

    pub fn time(&self) -> f64 {
        self.lab.time()
    }

    pub fn steps(&self) -> f64 {
        self.lab.steps() as f64
    }

    /// Why the lab stopped ('' while it runs).
    pub fn exploded(&self) -> String {
        self.lab.exploded().unwrap_or_default().to_string()
    }

    pub fn stability_hint(&self) -> String {
        self.lab.stability_hint()
    }

    pub fn body_count(&self) -> u32 {
        self.lab.states().len() as u32
    }

    /// Capsule radius per body (m).
    pub fn body_radius(&self) -> Vec<f32> {
        self.lab
            .engine()
            .radius()
            .iter()
            .map(|&r| r as f32)
            .collect()
    }

    /// Capsule half-height per body (m, along the body's +Y).
    pub fn body_half_height(&self) -> Vec<f32> {
        self.lab
            .engine()
            .half_height()
            .iter()
            .map(|&r| r as f32)
            .collect()
    }

    /// 7 per body: position x y z (m), rotation x y z w.
    pub fn body_poses(&self) -> Vec<f32> {
        let mut v = Vec::with_capacity(7 * self.lab.states().len());
        for s in self.lab.states() {
            v.extend(s.position.to_array().map(|x| x as f32));
            v.extend(s.rotation.to_array().map(|x| x as f32));
        }
        v
    }

    /// The mocap at the current time: joint positions (3·J) then end sites (3·E), m, Y-up.
    pub fn ghost(&self) -> Vec<f32> {
        let w = self
            .lab
            .reference
            .world_targets(self.lab.time(), self.lab.params.looped);
        w.pose
            .position
            .iter()
            .chain(&w.pose.end_site)
            .flat_map(|p| p.to_array().map(|x| x as f32))
            .collect()
    }

    /// Parent joint of every skeleton joint (−1 for a root).
    pub fn parents(&self) -> Vec<i32> {
        self.lab
            .reference
            .skeleton
            .joints
            .iter()
            .map(|j| j.parent.map_or(-1, |p| p as i32))
            .collect()
    }

    pub fn end_site_parents(&self) -> Vec<u32> {
        self.lab
            .reference
            .skeleton
            .end_sites
            .iter()
            .map(|e| e.parent as u32)
            .collect()
    }

    /// Names of the groups that have joints.
    pub fn groups(&self) -> Vec<String> {
        self.lab
            .groups()
            .iter()
            .map(|g| g.name().to_string())
            .collect()
    }

    /// Mean joint-angle error per group in the last step (degrees; NaN for an empty group),
    /// in the order hips knees ankles spine neck shoulders elbows wrists other.
    pub fn errors_last(&self) -> Vec<f64> {
        per_group(|g| self.lab.stats().last(g))
    }

    /// Mean joint-angle error per group since the start (degrees).
    pub fn errors_mean(&self) -> Vec<f64> {
        per_group(|g| self.lab.stats().mean(g))
    }

    /// Mean |τ| per group in the last step (N·m).
    pub fn torques_last(&self) -> Vec<f64> {
        self.lab.torques_last().to_vec()
    }

    /// Mean joint-angle error over every joint and step (degrees).
    pub fn mean_error(&self) -> f64 {
        self.lab.stats().mean_all()
    }

    pub fn root_height(&self) -> f64 {
        self.lab.root_height()
    }

    /// Per-joint gains as JSON: [{name, group, kind, kp, kd, tau_max, inertia, dt_limit}].
    pub fn gains_json(&self) -> String {
        self.lab.gains_json().to_string()
    }

    /// The JSON `pantin pd_tracking track` prints for the same run.
    pub fn summary_json(&self) -> String {
        self.lab.summary().to_string()
    }

    /// FNV-1a hash (16 hex digits) of every step's body states.
    pub fn hash(&self) -> String {
        self.lab.hash().hex()
    }

    pub fn warnings(&self) -> Vec<String> {
        self.lab.warnings().to_vec()
    }
}
