//! JS wrapper of [`crate::collisions::CollisionLab`].

use wasm_bindgen::prelude::*;

use super::*;
use crate::collisions::LANES;

#[wasm_bindgen(typescript_custom_section)]
const COLLISION_READOUT_TS: &str = r#"
/** What `CollisionLabJs.readout()` returns: lanes in the order penalty, projection, time of
 * impact, wall-discrete, wall-swept. */
export interface CollisionReadout {
  /** simulated time (s) */
  t: number;
  /** xyz per lane (m), 15 */
  positions: Float64Array;
  /** xyz per lane (m/s), 15 */
  velocities: Float64Array;
  /** per lane (J), 5 */
  energies: Float64Array;
  tunnelDiscrete: number;
  tunnelSwept: number;
}
"#;
use crate::collisions::{CollisionLab, CollisionParams};

fn lane_err(lane: u32) -> JsError {
    js_err(format!("lane must be 0..=4, got {lane}"))
}

/// [`CollisionLab`] for JS.
#[wasm_bindgen]
pub struct CollisionLabJs {
    lab: CollisionLab,
}

/// Default collision parameters, in the order of the `CollisionLabJs` constructor:
/// g, dt, r, k_pen, c_pen, friction, h0, mass, radius, wall_x, wall_w, wall_u.
#[wasm_bindgen]
pub fn collision_default_params() -> Vec<f64> {
    CollisionParams::default().to_array().to_vec()
}

#[wasm_bindgen]
impl CollisionLabJs {
    /// `params`: the 12 values in the order of `CollisionParams::NAMES` (g, dt, r, k_pen, c_pen,
    /// friction, h0, mass, radius, wall_x, wall_w, wall_u; units there). Throws when out of range.
    #[wasm_bindgen(constructor)]
    pub fn new(params: &[f64]) -> Result<CollisionLabJs, JsError> {
        let p = CollisionParams::from_slice(params).map_err(js_err)?;
        CollisionLab::new(p)
            .map(|lab| CollisionLabJs { lab })
            .map_err(js_err)
    }

    /// Replaces the parameters (same array as the constructor), keeping the state.
    pub fn set_params(&mut self, params: &[f64]) -> Result<(), JsError> {
        let p = CollisionParams::from_slice(params).map_err(js_err)?;
        self.lab.set_params(p).map_err(js_err)
    }

    /// The parameters, in constructor order.
    pub fn params(&self) -> Vec<f64> {
        self.lab.params().to_array().to_vec()
    }

    /// Back to t = 0.
    pub fn reset(&mut self) {
        self.lab.reset();
    }

    /// Advances n steps.
    pub fn step(&mut self, n: u32) {
        self.lab.step(u64::from(n));
    }

    /// 38 entries: positions (15), velocities (15), energies (5), t, tunnel counts discrete and
    /// swept (see `CollisionLab::state`).
    pub fn state(&self) -> Vec<f64> {
        self.lab.state()
    }

    /// The scene now, by name: a `CollisionReadout` object (what the page plots and checks).
    #[wasm_bindgen(unchecked_return_type = "CollisionReadout")]
    pub fn readout(&self) -> JsValue {
        let s = self.lab.state();
        let n = LANES;
        let part = |a: usize, b: usize| js_sys::Float64Array::from(&s[a..b]).into();
        record(&[
            ("t", s[7 * n].into()),
            ("positions", part(0, 3 * n)),
            ("velocities", part(3 * n, 6 * n)),
            ("energies", part(6 * n, 7 * n)),
            ("tunnelDiscrete", s[7 * n + 1].into()),
            ("tunnelSwept", s[7 * n + 2].into()),
        ])
    }

    /// Sets the state (same layout). Throws on bad input.
    pub fn set_state(&mut self, s: &[f64]) -> Result<(), JsError> {
        self.lab.set_state(s).map_err(js_err)
    }

    /// Holds ground lane `lane` at (x, y, z), at rest (the mouse drag); other lanes untouched.
    pub fn hold(&mut self, lane: usize, x: f64, y: f64, z: f64) -> Result<(), JsError> {
        self.lab.hold(lane, [x, y, z]).map_err(js_err)
    }

    /// Tunnelling events of the discrete lane.
    pub fn tunnel_count_discrete(&self) -> f64 {
        self.lab.tunnel_count_discrete() as f64
    }

    /// Tunnelling events of the swept lane.
    pub fn tunnel_count_swept(&self) -> f64 {
        self.lab.tunnel_count_swept() as f64
    }

    /// Highest y (m) since the last ground contact of ground lane 0..=2. Throws otherwise.
    pub fn max_rebound(&self, lane: u32) -> Result<f64, JsError> {
        self.lab
            .max_rebound(lane as usize)
            .ok_or_else(|| js_err(format!("max_rebound: lane must be 0..=2, got {lane}")))
    }

    /// Highest y (m) of the last completed arc of ground lane 0..=2; NaN before the first
    /// contact. Throws for other lanes.
    pub fn last_rebound(&self, lane: u32) -> Result<f64, JsError> {
        if lane > 2 {
            return Err(js_err(format!(
                "last_rebound: lane must be 0..=2, got {lane}"
            )));
        }
        Ok(self.lab.last_rebound(lane as usize).unwrap_or(f64::NAN))
    }

    /// `[]` while `lane` runs, `[t, step]` once it broke. Throws on a lane > 4.
    pub fn broken(&self, lane: u32) -> Result<Vec<f64>, JsError> {
        if lane as usize >= crate::collisions::LANES {
            return Err(lane_err(lane));
        }
        Ok(match self.lab.broken(lane as usize) {
            Some((t, step)) => vec![t, step as f64],
            None => Vec::new(),
        })
    }

    /// Trace hash as 16 lowercase hex digits.
    pub fn trace_hash(&self) -> String {
        format!("{:016x}", self.lab.trace_hash())
    }

    /// Simulated time (s).
    pub fn t(&self) -> f64 {
        self.lab.t()
    }
}
