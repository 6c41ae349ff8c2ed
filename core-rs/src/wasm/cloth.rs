//! JS wrapper of [`crate::cloth::Cloth`]. Arrays come back as copies (`Float32Array`,
//! `Uint32Array`): no view of WASM memory is handed out, so nothing has to be re-taken after
//! a call that may grow the memory.

use wasm_bindgen::prelude::*;

use super::*;

#[wasm_bindgen(typescript_custom_section)]
const CLOTH_METRICS_TS: &str = r#"
/** What `ClothJs.metrics()` returns. */
export interface ClothMetrics {
  /** simulated time (s) */
  t: number;
  steps: number;
  /** kinetic + gravity + spring energy (J) */
  energy: number;
  /** largest structural stretch, (l − l0)/l0 */
  maxStretch: number;
  /** RMS constraint error (m) */
  constraintError: number;
  /** constraint projections per step */
  workPerStep: number;
}
"#;
use crate::cloth::{Cloth, ClothParams, PARAM_NAMES};

/// [`Cloth`] for JS.
#[wasm_bindgen]
pub struct ClothJs {
    cloth: Cloth,
}

/// Names of the cloth parameters, for `set_param` / `param`.
#[wasm_bindgen]
pub fn cloth_param_names() -> Vec<String> {
    PARAM_NAMES.iter().map(|s| s.to_string()).collect()
}

#[wasm_bindgen]
impl ClothJs {
    /// A cloth with the default parameters (see `ClothParams`).
    #[wasm_bindgen(constructor)]
    pub fn new() -> Result<ClothJs, JsError> {
        Cloth::new(ClothParams::default())
            .map(|cloth| ClothJs { cloth })
            .map_err(js_err)
    }

    /// Sets a parameter by name; returns a notice ('' if none: grid sizes are clamped).
    /// Throws on an unknown name or an out-of-range value.
    pub fn set_param(&mut self, name: &str, value: f64) -> Result<String, JsError> {
        self.cloth
            .set_param(name, value)
            .map(|n| n.unwrap_or_default())
            .map_err(js_err)
    }

    /// The value of a parameter.
    pub fn param(&self, name: &str) -> Result<f64, JsError> {
        self.cloth.param(name).map_err(js_err)
    }

    /// Back to the start pose.
    pub fn reset(&mut self) {
        self.cloth.reset();
    }

    /// Advances n steps (stops when exploded); returns the steps taken.
    pub fn step(&mut self, n: u32) -> u32 {
        self.cloth.step(u64::from(n)) as u32
    }

    /// One solver iteration (debug mode); returns [substep, iteration] or [] when the step
    /// completed. Throws for the mass-spring solver.
    pub fn debug_iterate(&mut self) -> Result<Vec<u32>, JsError> {
        self.cloth
            .debug_iterate()
            .map(|d| d.map(|d| vec![d.substep, d.iteration]).unwrap_or_default())
            .map_err(js_err)
    }

    /// |Δp1| + |Δp2| (m) of each link in the last debug iteration.
    pub fn debug_projections(&self) -> Vec<f32> {
        self.cloth.debug_projections().to_vec()
    }

    /// Whether a debug step is in progress.
    pub fn in_debug(&self) -> bool {
        self.cloth.debug_state().is_some()
    }

    /// Positions (m), flat xyz (a copy).
    pub fn positions(&self) -> Vec<f32> {
        self.cloth.positions().to_vec()
    }

    /// Predicted positions p (m) of PBD/XPBD, flat xyz (a copy).
    pub fn predicted(&self) -> Vec<f32> {
        self.cloth.predicted()
    }

    /// Velocities (m/s), flat xyz (a copy).
    pub fn velocities(&self) -> Vec<f32> {
        self.cloth.velocities().to_vec()
    }

    /// Sets positions and velocities (3 per particle each).
    pub fn set_state(&mut self, x: &[f32], v: &[f32]) -> Result<(), JsError> {
        self.cloth.set_state(x, v).map_err(js_err)
    }

    /// Render triangles (indices into the particles).
    pub fn triangles(&self) -> Vec<u32> {
        self.cloth.grid().triangles()
    }

    /// Links as pairs of particle indices [i0, j0, i1, j1, ...].
    pub fn link_pairs(&self) -> Vec<u32> {
        let l = self.cloth.links();
        l.i.iter()
            .zip(l.j.iter())
            .flat_map(|(&i, &j)| [i, j])
            .collect()
    }

    /// Particles per row N.
    pub fn nx(&self) -> u32 {
        self.cloth.grid().nx as u32
    }

    /// Rows M.
    pub fn ny(&self) -> u32 {
        self.cloth.grid().ny as u32
    }

    /// Grabs particle i and drags it toward (x, y, z) (m).
    pub fn grab(&mut self, i: u32, x: f32, y: f32, z: f32) -> Result<(), JsError> {
        self.cloth.grab(i as usize, [x, y, z]).map_err(js_err)
    }

    /// Releases the grabbed particle.
    pub fn release(&mut self) {
        self.cloth.release();
    }

    /// Grabbed particle index, or -1.
    pub fn grabbed(&self) -> i32 {
        self.cloth.grabbed().map(|(i, _)| i as i32).unwrap_or(-1)
    }

    /// Why the cloth exploded, or '' while it runs.
    pub fn exploded(&self) -> String {
        self.cloth.exploded().unwrap_or("").to_string()
    }

    /// Notices since the last call, joined with '; '.
    pub fn take_notices(&mut self) -> String {
        self.cloth.take_notices().join("; ")
    }

    /// The cloth's measures now: a `ClothMetrics` object (see `ClothJs.metrics`).
    #[wasm_bindgen(unchecked_return_type = "ClothMetrics")]
    pub fn metrics(&self) -> JsValue {
        let c = &self.cloth;
        record(&[
            ("t", c.t().into()),
            ("steps", (c.steps() as f64).into()),
            ("energy", c.energy().into()),
            ("maxStretch", f64::from(c.max_stretch()).into()),
            ("constraintError", f64::from(c.constraint_error()).into()),
            ("workPerStep", (c.work_per_step() as f64).into()),
        ])
    }

    /// Turns the trace hash on (restarting it) or off.
    pub fn set_trace(&mut self, on: bool) {
        self.cloth.set_trace(on);
    }

    /// Trace hash, 16 hex digits.
    pub fn trace_hash(&self) -> String {
        format!("{:016x}", self.cloth.trace_hash())
    }
}
