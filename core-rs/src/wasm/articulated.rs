//! JS wrapper of [`crate::articulated::Lab`] (chapter `articulated`). Arrays come back as
//! copies; every error is a thrown `Error` with the core's message.

use wasm_bindgen::prelude::*;

use super::*;
use crate::articulated::lab::{capsule_ends, Lab};
use crate::articulated::setup::lab_from_json;

#[wasm_bindgen(typescript_custom_section)]
const ARTICULATED_READOUT: &'static str = r#"
/** One method's read-out (ArticulatedLabJs.readout). */
export interface ArticulatedReadout {
  method: string;
  /** Kinetic plus potential energy (J). */
  energy: number;
  /** (E − E0) / |E0|. */
  energyDrift: number;
  /** Largest anchor separation of a joint now (m) and hinge-axis misalignment (rad). */
  drift: number;
  driftAngle: number;
  /** The largest of each so far. */
  maxDrift: number;
  maxDriftAngle: number;
  steps: number;
  time: number;
  /** Why the run stopped ('' while it runs). */
  failed: string;
}
"#;

/// [`Lab`] for JS.
#[wasm_bindgen]
pub struct ArticulatedLabJs {
    lab: Lab,
}

impl ArticulatedLabJs {
    /// Run k, or a thrown error naming the runs there are (a panic would abort the module).
    fn run(&self, k: usize) -> Result<usize, JsError> {
        if k < self.lab.runs.len() {
            Ok(k)
        } else {
            Err(js_err(format!(
                "no run {k}: this lab runs {} method(s)",
                self.lab.runs.len()
            )))
        }
    }
}

#[wasm_bindgen]
impl ArticulatedLabJs {
    /// A lab from the chapter's parameter values (a JSON object by name; absent ones at their
    /// defaults) and, for the skeleton mechanism, the clip's name and BVH text. Throws naming
    /// the parameter out of range or the BVH line at fault.
    #[wasm_bindgen(constructor)]
    pub fn new(
        params_json: &str,
        clip_name: &str,
        bvh_text: &str,
    ) -> Result<ArticulatedLabJs, JsError> {
        lab_from_json(params_json, Some((clip_name, bvh_text)))
            .map(|lab| ArticulatedLabJs { lab })
            .map_err(js_err)
    }

    /// The methods run, in order (`aba`, `baraff`, `crba`, `rapier-multibody`, `rapier-impulse`).
    pub fn methods(&self) -> Vec<String> {
        self.lab
            .runs
            .iter()
            .map(|r| r.method.name().to_string())
            .collect()
    }

    /// Advances run k by n steps (a failed run stays where it failed).
    pub fn step_run(&mut self, k: usize, n: u32) -> Result<(), JsError> {
        let k = self.run(k)?;
        self.lab.step_run(k, u64::from(n));
        Ok(())
    }

    /// Advances every run by n steps.
    pub fn step(&mut self, n: u32) {
        self.lab.step(u64::from(n));
    }

    #[wasm_bindgen(unchecked_return_type = "ArticulatedReadout")]
    pub fn readout(&mut self, k: usize) -> Result<JsValue, JsError> {
        let k = self.run(k)?;
        let r = self.lab.readout(k);
        let steps = self.lab.runs[k].steps as f64;
        let time = self.lab.time(k);
        Ok(record(&[
            ("method", JsValue::from_str(r.method.name())),
            ("energy", r.energy.into()),
            ("energyDrift", r.energy_drift.into()),
            ("drift", r.drift.0.into()),
            ("driftAngle", r.drift.1.into()),
            ("maxDrift", r.max_drift.0.into()),
            ("maxDriftAngle", r.max_drift.1.into()),
            ("steps", steps.into()),
            ("time", time.into()),
            (
                "failed",
                JsValue::from_str(r.failed.as_deref().unwrap_or("")),
            ),
        ]))
    }

    /// Why run k stopped ('' while it runs): cheap, unlike [`ArticulatedLabJs::readout`]
    /// (which computes the energy and the drift).
    pub fn failed(&self, k: usize) -> Result<String, JsError> {
        let k = self.run(k)?;
        Ok(self.lab.runs[k].failed.clone().unwrap_or_default())
    }

    /// Run k's capsules: per body the two end points (world, m) and the radius, 7 numbers.
    pub fn capsules(&mut self, k: usize) -> Result<Vec<f64>, JsError> {
        let k = self.run(k)?;
        let bodies = self.lab.bodies(k);
        Ok(capsule_ends(&self.lab.model, &bodies)
            .iter()
            .flat_map(|(a, b, r)| [a.x, a.y, a.z, b.x, b.y, b.z, *r])
            .collect())
    }

    /// Run k's centre of mass of the whole mechanism (world, m).
    pub fn com(&mut self, k: usize) -> Result<Vec<f64>, JsError> {
        let k = self.run(k)?;
        let bodies = self.lab.bodies(k);
        let m = self.lab.model.total_mass();
        let c = self
            .lab
            .model
            .bodies
            .iter()
            .zip(&bodies)
            .fold(glam::DVec3::ZERO, |s, (b, w)| s + w.com * b.mass)
            / m;
        Ok(vec![c.x, c.y, c.z])
    }

    /// Run k's joint coordinates q (hinge angles; ball quaternions x, y, z, w).
    pub fn q(&self, k: usize) -> Result<Vec<f64>, JsError> {
        Ok(self.lab.coordinates(self.run(k)?).0)
    }

    /// Run k's joint rates q̇.
    pub fn qd(&self, k: usize) -> Result<Vec<f64>, JsError> {
        Ok(self.lab.coordinates(self.run(k)?).1)
    }

    /// FNV-1a 64 of run k's (q, q̇), as `pantin articulated run` prints it.
    pub fn hash(&self, k: usize) -> Result<String, JsError> {
        Ok(format!("{:016x}", self.lab.hash(self.run(k)?)))
    }

    pub fn bodies(&self) -> usize {
        self.lab.model.bodies.len()
    }

    pub fn nv(&self) -> usize {
        self.lab.model.nv
    }

    /// What the mechanism is (`chain:5 hinge`, `skeleton walk`).
    pub fn label(&self) -> String {
        self.lab.model.label.clone()
    }

    /// The mechanism's names of bodies.
    pub fn body_names(&self) -> Vec<String> {
        self.lab
            .model
            .bodies
            .iter()
            .map(|b| b.name.clone())
            .collect()
    }
}
