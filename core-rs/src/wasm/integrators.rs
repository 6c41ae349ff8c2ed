//! JS wrapper of [`crate::integrators::IntegratorLab`].

use wasm_bindgen::prelude::*;

use super::*;

#[wasm_bindgen(typescript_custom_section)]
const INTEGRATOR_READOUT_TS: &str = r#"
/** What `IntegratorLabJs.readout()` returns; each array has one entry per method, in the order
 * explicit Euler, symplectic Euler, Verlet, RK2, RK4. */
export interface IntegratorReadout {
  /** simulated time (s) */
  t: number;
  /** energy at t = 0 (J), the reference of every E/E0 */
  e0: number;
  /** positions (m, or θ in rad for the pendulum) */
  x: Float64Array;
  /** velocities */
  v: Float64Array;
  /** energies (J) */
  energy: Float64Array;
}
"#;
use crate::integrators::{IntegratorLab, Method, System};

fn method(code: u32) -> Result<Method, JsError> {
    Method::from_u32(code).ok_or_else(|| js_err(format!("method must be 0..=4, got {code}")))
}

/// [`IntegratorLab`] for JS.
#[wasm_bindgen]
pub struct IntegratorLabJs {
    lab: IntegratorLab,
}

#[wasm_bindgen]
impl IntegratorLabJs {
    /// `system`: 0 = spring (uses k, m, c), 1 = pendulum (uses g, l, m, c); initial state
    /// (x0, v0), time step dt (s). Throws on invalid parameters.
    #[wasm_bindgen(constructor)]
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        system: u32,
        k: f64,
        m: f64,
        c: f64,
        g: f64,
        l: f64,
        x0: f64,
        v0: f64,
        dt: f64,
    ) -> Result<IntegratorLabJs, JsError> {
        let system = match system {
            0 => System::Spring { k, m, c },
            1 => System::Pendulum { g, l, m, c },
            _ => {
                return Err(js_err(format!(
                    "system must be 0 (spring) or 1 (pendulum), got {system}"
                )))
            }
        };
        IntegratorLab::new(system, x0, v0, dt)
            .map(|lab| IntegratorLabJs { lab })
            .map_err(js_err)
    }

    /// Changes dt (s). Throws on dt ≤ 0 or non-finite.
    pub fn set_dt(&mut self, dt: f64) -> Result<(), JsError> {
        self.lab.set_dt(dt).map_err(js_err)
    }

    /// Back to t = 0.
    pub fn reset(&mut self) {
        self.lab.reset();
    }

    /// Advances n steps.
    pub fn step(&mut self, n: u32) {
        self.lab.step(u64::from(n));
    }

    /// `[x_0..x_4, v_0..v_4, E_0..E_4, t, E0_initial]` (see `IntegratorLab::state`).
    pub fn state(&self) -> Vec<f64> {
        self.lab.state()
    }

    /// The five methods now, by name: an `IntegratorReadout` object (what the page plots).
    #[wasm_bindgen(unchecked_return_type = "IntegratorReadout")]
    pub fn readout(&self) -> JsValue {
        let s = self.lab.state();
        let m = Method::COUNT;
        let part = |a: usize| js_sys::Float64Array::from(&s[a..a + m]).into();
        record(&[
            ("t", self.lab.t().into()),
            ("e0", s[3 * m + 1].into()),
            ("x", part(0)),
            ("v", part(m)),
            ("energy", part(2 * m)),
        ])
    }

    /// Sets the state (same layout as `state`). Throws on a wrong length or a non-finite entry.
    pub fn set_state(&mut self, s: &[f64]) -> Result<(), JsError> {
        self.lab.set_state(s).map_err(js_err)
    }

    /// `[x, v]` of the exact solution at the lab's t, or `[]` where there is none.
    pub fn analytic(&self) -> Vec<f64> {
        match self.lab.analytic_now() {
            Some((x, v)) => vec![x, v],
            None => Vec::new(),
        }
    }

    /// `[x, v]` of the RK4 reference at the lab's t with step ≤ dt_ref (the UI uses dt/64).
    /// Throws on a bad dt_ref or too many steps.
    pub fn reference(&self, dt_ref: f64) -> Result<Vec<f64>, JsError> {
        self.lab
            .reference_now(dt_ref)
            .map(|(x, v)| vec![x, v])
            .map_err(js_err)
    }

    /// `[]` while `method` runs, `[t, step]` once it broke. Throws on a bad method code.
    pub fn broken(&self, method_code: u32) -> Result<Vec<f64>, JsError> {
        Ok(match self.lab.broken(method(method_code)?) {
            Some((t, step)) => vec![t, step as f64],
            None => Vec::new(),
        })
    }

    /// Trace hash as 16 lowercase hex digits.
    pub fn trace_hash(&self) -> String {
        format!("{:016x}", self.lab.trace_hash())
    }

    /// Stability limit dt_max (s) of `method` on the undamped linearised system; 0 means
    /// unstable for every dt (explicit Euler, RK2); NaN when no limit can be given.
    /// Throws on a bad method code.
    pub fn stability_limit(&self, method_code: u32) -> Result<f64, JsError> {
        Ok(self
            .lab
            .stability_limit(method(method_code)?)
            .unwrap_or(f64::NAN))
    }

    /// (E − E0)/E0 of `method` now. Throws on a bad method code.
    pub fn energy_drift(&self, method_code: u32) -> Result<f64, JsError> {
        Ok(self.lab.energy_drift(method(method_code)?))
    }

    /// Largest |(E − E0)/E0| of `method` so far. Throws on a bad method code.
    pub fn max_energy_drift(&self, method_code: u32) -> Result<f64, JsError> {
        Ok(self.lab.max_energy_drift(method(method_code)?))
    }

    /// Simulated time (s).
    pub fn t(&self) -> f64 {
        self.lab.t()
    }

    /// Steps taken (as a float: exact up to 2⁵³).
    pub fn steps(&self) -> f64 {
        self.lab.steps() as f64
    }

    /// Time step (s).
    pub fn dt(&self) -> f64 {
        self.lab.dt()
    }
}
