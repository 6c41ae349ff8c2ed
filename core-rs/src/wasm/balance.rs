//! JS wrapper of [`crate::balance::lab::Lab`] (chapter `balance`). Arrays come back as
//! copies (`Float64Array`); every error is a thrown `Error` with the core's message.

use wasm_bindgen::prelude::*;

use super::*;
use crate::balance::lab::Lab;

#[wasm_bindgen(typescript_custom_section)]
const BALANCE_READOUT: &'static str = r#"
/** The character now (BalanceLabJs.readout). */
export interface BalanceReadout {
  time: number;
  steps: number;
  controller: string;
  /** The slide's state ('double_support', 'shift_weight', 'lift_foot', 'single_support', 'put_down', 'step'), since when (s), and what the balance layer minimises now. */
  state: string;
  stateSince: number;
  optimises: string;
  /** Centre of mass (x, y, z, m) and its velocity (m/s). */
  com: Float64Array;
  comVelocity: Float64Array;
  /** Ground projection of the COM (x, z), capture point (x, z), ω = √(g/h) (1/s). */
  projection: Float64Array;
  capturePoint: Float64Array;
  omega: number;
  /** Support polygon (x, z pairs, counter-clockwise), its centre and the centre of pressure (x, z; empty: none). */
  polygon: Float64Array;
  centre: Float64Array;
  cop: Float64Array;
  /** Signed distances to the polygon's boundary (m, positive inside; NaN: no polygon) and their minima so far. */
  marginCom: number;
  marginCapture: number;
  minMarginCom: number;
  minMarginCapture: number;
  /** The optimiser's objective per iteration at the last control step. */
  objective: Float64Array;
  stepsTaken: number;
  contactRight: boolean;
  contactLeft: boolean;
  /** A fall: its time (s, −1: none) and why; why the run stopped otherwise ('' while it runs). */
  fallTime: number;
  fallReason: string;
  stopped: string;
}
"#;

fn f64s(x: &[f64]) -> JsValue {
    JsValue::from(js_sys::Float64Array::from(x))
}

/// [`Lab`] for JS.
#[wasm_bindgen]
pub struct BalanceLabJs {
    lab: Lab,
}

#[wasm_bindgen]
impl BalanceLabJs {
    /// The character on the ragdoll of clip `name` (BVH text: the library's walk), with the
    /// chapter's parameters (a JSON object by name; out-of-range numbers are clamped, see
    /// `notes()`). Throws naming what is wrong.
    #[wasm_bindgen(constructor)]
    pub fn new(params_json: &str, name: &str, bvh_text: &str) -> Result<BalanceLabJs, JsError> {
        Lab::from_json(params_json, name, bvh_text)
            .map(|lab| BalanceLabJs { lab })
            .map_err(js_err)
    }

    /// Changes a parameter that does not reset (the value as JSON text); returns the clamping
    /// note ('' when none); throws naming what is wrong.
    pub fn set(&mut self, name: &str, value_json: &str) -> Result<String, JsError> {
        self.lab
            .set(name, value_json)
            .map(Option::unwrap_or_default)
            .map_err(js_err)
    }

    /// Advances up to n steps; returns the steps taken (fewer once it fell or stopped).
    pub fn step(&mut self, n: u32) -> u32 {
        self.lab.step(u64::from(n)) as u32
    }

    /// A push from now: force (N, world: +x forward at the start, +y up) for `duration` s on
    /// `body` ('chest', 'pelvis' or 'root', 'neck' or 'head', 'thigh_r', ...).
    pub fn push(
        &mut self,
        fx: f64,
        fy: f64,
        fz: f64,
        duration: f64,
        body: &str,
    ) -> Result<(), JsError> {
        self.lab
            .stander
            .push_now([fx, fy, fz], duration, body)
            .map_err(js_err)
    }

    /// The panel's push (push_force, push_direction, push_duration, push_body) from now.
    pub fn push_panel(&mut self) -> Result<(), JsError> {
        self.lab.push_panel().map_err(js_err)
    }

    /// Starts the one-foot sequence now; false when not in double support.
    pub fn one_foot(&mut self) -> bool {
        self.lab.stander.one_foot()
    }

    #[wasm_bindgen(unchecked_return_type = "BalanceReadout")]
    pub fn readout(&self) -> JsValue {
        let s = &self.lab.stander;
        let i = &s.ind;
        let p2 = |p: Option<[f64; 2]>| p.map_or(vec![], |p| p.to_vec());
        let poly: Vec<f64> = i.polygon.iter().flat_map(|p| *p).collect();
        let fin = |x: f64| if x.is_finite() { x } else { f64::NAN };
        record(&[
            ("time", s.time().into()),
            ("steps", (s.w.steps as f64).into()),
            ("controller", JsValue::from_str(s.config.controller.name())),
            ("state", JsValue::from_str(s.state.name())),
            ("stateSince", s.state_since.into()),
            ("optimises", JsValue::from_str(s.optimises)),
            ("com", f64s(&i.com.to_array())),
            ("comVelocity", f64s(&i.com_v.to_array())),
            ("projection", f64s(&i.ground)),
            ("capturePoint", f64s(&i.capture)),
            ("omega", i.omega.into()),
            ("polygon", f64s(&poly)),
            ("centre", f64s(&p2(i.centre))),
            ("cop", f64s(&p2(i.cop))),
            ("marginCom", i.margin_com.unwrap_or(f64::NAN).into()),
            ("marginCapture", i.margin_capture.unwrap_or(f64::NAN).into()),
            ("minMarginCom", fin(s.min_margin_com).into()),
            ("minMarginCapture", fin(s.min_margin_capture).into()),
            ("objective", f64s(&s.objective)),
            ("stepsTaken", f64::from(s.steps_taken).into()),
            ("contactRight", s.w.contact[0].into()),
            ("contactLeft", s.w.contact[1].into()),
            ("fallTime", s.fall.as_ref().map_or(-1.0, |f| f.time).into()),
            (
                "fallReason",
                JsValue::from_str(s.fall.as_ref().map_or("", |f| f.reason.as_str())),
            ),
            (
                "stopped",
                JsValue::from_str(s.stopped.as_deref().unwrap_or("")),
            ),
        ])
    }

    /// The bodies' capsules for drawing: per body a (xyz), b (xyz), radius — 7 numbers each.
    pub fn capsules(&self) -> Vec<f64> {
        self.lab.capsules()
    }

    /// The sole corners (2 feet × 4 corners × xyz).
    pub fn soles(&self) -> Vec<f64> {
        self.lab.soles()
    }

    /// The support polygon (x, z pairs).
    pub fn polygon(&self) -> Vec<f64> {
        self.lab
            .stander
            .ind
            .polygon
            .iter()
            .flat_map(|p| *p)
            .collect()
    }

    /// The optimiser's objective per iteration at the last control step.
    pub fn objective(&self) -> Vec<f64> {
        self.lab.stander.objective.clone()
    }

    /// The clamping notes of the construction.
    pub fn notes(&self) -> Vec<String> {
        self.lab.stander.notes.clone()
    }

    pub fn time(&self) -> f64 {
        self.lab.stander.time()
    }

    pub fn ended(&self) -> bool {
        self.lab.stander.ended()
    }

    /// The run's summary as JSON text (the CLI's `pantin balance run`, without wall clock).
    pub fn summary_json(&self) -> String {
        self.lab.summary().to_string()
    }

    /// FNV-1a of every step's state bits (16 hex digits): equal to the CLI's `hash`.
    pub fn hash(&self) -> String {
        self.lab.stander.hash.hex()
    }

    /// The names of the drawn bodies, in the order of `capsules()` and `body_centres()`.
    pub fn body_names(&self) -> Vec<String> {
        let m = &self.lab.stander.w.body.model;
        m.bodies
            .iter()
            .filter(|b| b.shape.2 > 0.0)
            .map(|b| b.name.clone())
            .collect()
    }

    /// The drawn bodies' centres (xyz each, world, m): the middle of each capsule (picking).
    pub fn body_centres(&self) -> Vec<f64> {
        self.lab
            .capsules()
            .chunks_exact(7)
            .flat_map(|c| {
                [
                    0.5 * (c[0] + c[3]),
                    0.5 * (c[1] + c[4]),
                    0.5 * (c[2] + c[5]),
                ]
            })
            .collect()
    }

    /// The centre of the body named `name` (a push's point, drawn); empty when there is none.
    pub fn body_point(&self, name: &str) -> Vec<f64> {
        let s = &self.lab.stander;
        match crate::balance::stander::body_index(&s.w.body, name) {
            Some(i) => {
                let b = &s.w.body.model.bodies[i];
                let w = &s.w.bw[i];
                let c = w.origin + w.rot * (0.5 * (b.shape.0 + b.shape.1));
                vec![c.x, c.y, c.z]
            }
            None => vec![],
        }
    }
}

/// The push test of the page, run in slices: 8 directions, the largest push recovered in each
/// by bisection (`pantin balance push-test` with the same parameters gives the same numbers).
#[wasm_bindgen]
pub struct BalancePushTestJs {
    run: crate::balance::sliced::PushTestRun,
}

#[wasm_bindgen]
impl BalancePushTestJs {
    /// A push test of `duration` s pushes on `body`, on characters of these parameters (the
    /// page's, as for `BalanceLabJs`).
    #[wasm_bindgen(constructor)]
    pub fn new(
        params_json: &str,
        name: &str,
        bvh_text: &str,
        duration: f64,
        body: &str,
    ) -> Result<BalancePushTestJs, JsError> {
        let lab = Lab::from_json(params_json, name, bvh_text).map_err(js_err)?;
        let s = lab.stander;
        if crate::balance::stander::body_index(&s.w.body, body).is_none() {
            return Err(js_err(format!("balance: no body '{body}' to push")));
        }
        if !(duration.is_finite() && duration > 0.0) {
            return Err(js_err(format!(
                "balance: a push test needs a duration > 0 s, got {duration}"
            )));
        }
        let mut config = s.config.clone();
        config.pushes.clear();
        let test = crate::balance::report::PushTest::eight(duration, body);
        Ok(BalancePushTestJs {
            run: crate::balance::sliced::PushTestRun::new(config, s.w.body.clone(), test),
        })
    }

    /// Runs up to `steps` simulation steps of trials; true once the test is done.
    pub fn run(&mut self, steps: u32) -> Result<bool, JsError> {
        self.run.run(u64::from(steps)).map_err(js_err)
    }

    pub fn done(&self) -> bool {
        self.run.done()
    }

    /// The share of the trials run (0–1).
    pub fn progress(&self) -> f64 {
        self.run.progress()
    }

    /// The result as JSON text: the fields of `pantin balance push-test`.
    pub fn result_json(&self) -> String {
        self.run.result().to_string()
    }
}
