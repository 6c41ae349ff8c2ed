//! The wasm-bindgen façade (feature `wasm`): thin wrappers, no logic. Every error of the core
//! becomes a thrown JS `Error` with the core's message. `Vec<f64>` results arrive in JS as
//! `Float64Array` copies (no view of WASM memory is handed out).

use wasm_bindgen::prelude::*;

use crate::collisions::{CollisionLab, CollisionParams};
use crate::integrators::{IntegratorLab, Method, System};

/// Version of the core crate (Cargo's package version).
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

fn js_err(msg: String) -> JsError {
    JsError::new(&msg)
}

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
    /// Parameters in the order of `CollisionParams` (units there). Throws when out of range.
    #[wasm_bindgen(constructor)]
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        g: f64,
        dt: f64,
        r: f64,
        k_pen: f64,
        c_pen: f64,
        friction: f64,
        h0: f64,
        mass: f64,
        radius: f64,
        wall_x: f64,
        wall_w: f64,
        wall_u: f64,
    ) -> Result<CollisionLabJs, JsError> {
        let p = CollisionParams::from_slice(&[
            g, dt, r, k_pen, c_pen, friction, h0, mass, radius, wall_x, wall_w, wall_u,
        ])
        .map_err(js_err)?;
        CollisionLab::new(p)
            .map(|lab| CollisionLabJs { lab })
            .map_err(js_err)
    }

    /// Replaces the parameters (same order as the constructor), keeping the state.
    #[allow(clippy::too_many_arguments)]
    pub fn set_params(
        &mut self,
        g: f64,
        dt: f64,
        r: f64,
        k_pen: f64,
        c_pen: f64,
        friction: f64,
        h0: f64,
        mass: f64,
        radius: f64,
        wall_x: f64,
        wall_w: f64,
        wall_u: f64,
    ) -> Result<(), JsError> {
        let p = CollisionParams::from_slice(&[
            g, dt, r, k_pen, c_pen, friction, h0, mass, radius, wall_x, wall_w, wall_u,
        ])
        .map_err(js_err)?;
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

    /// Sets the state (same layout). Throws on bad input.
    pub fn set_state(&mut self, s: &[f64]) -> Result<(), JsError> {
        self.lab.set_state(s).map_err(js_err)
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
