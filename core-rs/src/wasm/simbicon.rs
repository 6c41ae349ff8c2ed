//! JS wrapper of [`crate::simbicon::lab::Lab`] (chapter `simbicon`). Arrays come back as
//! copies; every error is a thrown `Error` with the core's message.

use wasm_bindgen::prelude::*;

use super::*;
use crate::simbicon::biped::JOINT_NAMES;
use crate::simbicon::lab::Lab;
use crate::simbicon::walker::{Fall, Transition};

#[wasm_bindgen(typescript_custom_section)]
const SIMBICON_READOUT: &'static str = r#"
/** The walker now (SimbiconLabJs.readout). */
export interface SimbiconReadout {
  time: number;
  steps: number;
  /** FSM state (0 … 2N − 1), how the last state began ('start', 'timer', 'contact') and when (s). */
  state: number;
  cause: string;
  stateSince: number;
  /** Stance leg (0: A, 1: B). */
  stance: number;
  /** Balance feedback inputs: d (stance ankle → centre of mass, m) and v (centre-of-mass velocity, m/s). */
  d: number;
  v: number;
  /** Targets: torso, swing hip with feedback, swing knee, swing ankle, stance knee, stance ankle (rad). */
  targets: Float64Array;
  /** Joint torques after the limit (N·m): hip, knee, ankle of A, then B. */
  tau: Float64Array;
  /** The largest |τ| of each joint so far (N·m). */
  maxTau: Float64Array;
  /** Centre of mass x, y (m) and velocity (m/s). */
  com: Float64Array;
  /** Trunk angle (world, rad) and hip height above the ground (m). */
  trunk: number;
  hipHeight: number;
  /** Whether each foot touches the ground. */
  contactA: boolean;
  contactB: boolean;
  /** Distance walked by the centre of mass (m) and steps taken. */
  distance: number;
  footfalls: number;
  /** The push under way (N, 0: none). */
  push: number;
  /** A fall: its time (s, −1: none), the state it happened in, why, and the push blamed (−1: none). */
  fallTime: number;
  fallState: number;
  fallReason: string;
  fallPush: number;
  /** Why the run stopped other than by a fall ('' while it runs): a non-finite or runaway state. */
  stopped: string;
}
"#;

fn f64s(x: &[f64]) -> JsValue {
    JsValue::from(js_sys::Float64Array::from(x))
}

/// What both walkers' read-outs say in the same words.
struct Fsm<'a> {
    time: f64,
    steps: u64,
    state: usize,
    stance: usize,
    transitions: &'a [Transition],
    fall: Option<&'a Fall>,
    stopped: Option<&'a str>,
}

/// The shared fields of a read-out: time, steps, the FSM state and how and when it began, the
/// stance leg, the fall (−1 and '' while there is none) and the stop.
fn run_fields(r: Fsm) -> Vec<(&'static str, JsValue)> {
    let last = r.transitions.last();
    vec![
        ("time", r.time.into()),
        ("steps", (r.steps as f64).into()),
        ("state", (r.state as f64).into()),
        (
            "cause",
            JsValue::from_str(last.map_or("start", |s| s.cause.name())),
        ),
        ("stateSince", last.map_or(0.0, |s| s.time).into()),
        ("stance", (r.stance as f64).into()),
        ("fallTime", r.fall.map_or(-1.0, |f| f.time).into()),
        ("fallState", r.fall.map_or(-1.0, |f| f.state as f64).into()),
        (
            "fallReason",
            JsValue::from_str(r.fall.map_or("", |f| f.reason.as_str())),
        ),
        (
            "fallPush",
            r.fall
                .and_then(|f| f.push)
                .map_or(-1.0, |i| i as f64)
                .into(),
        ),
        ("stopped", JsValue::from_str(r.stopped.unwrap_or(""))),
    ]
}

/// [`Lab`] for JS.
#[wasm_bindgen]
pub struct SimbiconLabJs {
    lab: Lab,
}

#[wasm_bindgen]
impl SimbiconLabJs {
    /// A walker from the chapter's parameter values (a JSON object by name; absent ones at
    /// their defaults). Throws naming the parameter out of range.
    #[wasm_bindgen(constructor)]
    pub fn new(params_json: &str) -> Result<SimbiconLabJs, JsError> {
        Lab::from_json(params_json)
            .map(|lab| SimbiconLabJs { lab })
            .map_err(js_err)
    }

    /// Changes a parameter that does not reset (the value as JSON text: `0.3`, `true`,
    /// `"forward"`); throws naming what is wrong.
    pub fn set(&mut self, name: &str, value_json: &str) -> Result<(), JsError> {
        self.lab.set(name, value_json).map_err(js_err)
    }

    /// Advances up to n steps; returns the steps taken (fewer once it fell or stopped).
    pub fn step(&mut self, n: u32) -> u32 {
        self.lab.step(u64::from(n)) as u32
    }

    /// A push on the trunk from now: `force` N (positive forward) for `duration` s.
    pub fn push(&mut self, force: f64, duration: f64) -> Result<(), JsError> {
        self.lab.push_now(force, duration).map_err(js_err)
    }

    /// Replaces the pushes by the paper's protocol (10 pushes 5 s apart from 5 s).
    pub fn paper_protocol(&mut self, force: f64, duration: f64) {
        self.lab.paper_protocol(force, duration);
    }

    #[wasm_bindgen(unchecked_return_type = "SimbiconReadout")]
    pub fn readout(&self) -> JsValue {
        let w = &self.lab.walker;
        let c = &w.control;
        let [cx, cy, vx, vy] = self.lab.com();
        let t = w.time();
        let hip = w.kin.hip;
        let mut f = run_fields(Fsm {
            time: t,
            steps: w.steps,
            state: w.state,
            stance: c.stance,
            transitions: &w.transitions,
            fall: w.fall.as_ref(),
            stopped: w.stopped.as_deref(),
        });
        f.extend([
            ("d", c.d.into()),
            ("v", c.v.into()),
            ("targets", f64s(&c.targets)),
            ("tau", f64s(&c.tau)),
            ("maxTau", f64s(&w.max_torque)),
            ("com", f64s(&[cx, cy, vx, vy])),
            ("trunk", w.trunk_angle().into()),
            (
                "hipHeight",
                (hip[1] - w.config.terrain.height(hip[0])).into(),
            ),
            ("contactA", w.contact[0].into()),
            ("contactB", w.contact[1].into()),
            ("distance", w.distance().into()),
            (
                "footfalls",
                (w.footfalls.len().saturating_sub(1) as f64).into(),
            ),
            // + 0.0: an empty sum is −0.0
            ("push", (w.push_at(t) + 0.0).into()),
        ]);
        record(&f)
    }

    /// The biped's capsules: per body a, b (world, m) and the radius, 7 numbers.
    pub fn capsules(&self) -> Vec<f64> {
        self.lab.capsules()
    }

    /// The target pose's capsules (the ghost limbs), as [`SimbiconLabJs::capsules`].
    pub fn ghost(&self) -> Vec<f64> {
        self.lab.ghost()
    }

    /// The terrain's profile between x0 and x1: (x, y) points.
    pub fn terrain(&self, x0: f64, x1: f64) -> Vec<f64> {
        self.lab.terrain(x0, x1)
    }

    /// The trunk's centre (world, m): x, y, z.
    pub fn trunk_centre(&self) -> Vec<f64> {
        self.lab.trunk_centre().to_array().to_vec()
    }

    /// The number of FSM states (2 N).
    pub fn n_states(&self) -> usize {
        self.lab.walker.config.n_states()
    }

    pub fn time(&self) -> f64 {
        self.lab.walker.time()
    }

    /// Whether the run has ended (a fall or a stop).
    pub fn ended(&self) -> bool {
        self.lab.walker.ended()
    }

    /// The run's summary as `pantin simbicon run` prints it (JSON text, without wall_s).
    pub fn summary_json(&self) -> String {
        self.lab.summary().to_string()
    }

    /// FNV-1a 64 of every step's state, as `pantin simbicon run` prints it.
    pub fn hash(&self) -> String {
        self.lab.walker.hash.hex()
    }

    /// The six actuated joints' names, in the order of `tau`.
    pub fn joint_names(&self) -> Vec<String> {
        JOINT_NAMES.iter().map(|s| s.to_string()).collect()
    }

    pub fn torque_limit(&self) -> f64 {
        self.lab.walker.config.torque_limit
    }
}

#[wasm_bindgen(typescript_custom_section)]
const SIMBICON_READOUT_3D: &'static str = r#"
/** The 3D walker now (SimbiconLab3dJs.readout). */
export interface SimbiconReadout3d {
  time: number;
  steps: number;
  state: number;
  cause: string;
  stateSince: number;
  /** Stance leg (0: right, 1: left). */
  stance: number;
  /** Balance feedback inputs in the heading frame: d (m) and v (m/s), sagittal then coronal. */
  d: Float64Array;
  v: Float64Array;
  /** The swing hip's targets with the feedback (rad): sagittal, coronal. */
  swing: Float64Array;
  /** Centre of mass x, y, z (m) and velocity (m/s). */
  com: Float64Array;
  /** The pelvis's tilt from upright (rad) and height (m). */
  tilt: number;
  pelvisHeight: number;
  heading: number;
  contactA: boolean;
  contactB: boolean;
  distance: number;
  footfalls: number;
  /** The push under way: sagittal, lateral (N). */
  push: Float64Array;
  /** |τ| per joint (N·m) in the order of joint_names, and the largest so far. */
  tau: Float64Array;
  maxTau: Float64Array;
  fallTime: number;
  fallState: number;
  fallReason: string;
  fallPush: number;
  stopped: string;
}
"#;

/// [`crate::simbicon::lab3d::Lab3d`] for JS: the chapter's 3D scene.
#[wasm_bindgen]
pub struct SimbiconLab3dJs {
    lab: crate::simbicon::lab3d::Lab3d,
}

#[wasm_bindgen]
impl SimbiconLab3dJs {
    /// The 3D walker on the ragdoll of clip `name` (BVH text: the library's walk), with the
    /// chapter's parameters (JSON by name). Throws naming what is wrong.
    #[wasm_bindgen(constructor)]
    pub fn new(params_json: &str, name: &str, bvh_text: &str) -> Result<SimbiconLab3dJs, JsError> {
        crate::simbicon::lab3d::Lab3d::from_json(params_json, name, bvh_text)
            .map(|lab| SimbiconLab3dJs { lab })
            .map_err(js_err)
    }

    pub fn set(&mut self, name: &str, value_json: &str) -> Result<(), JsError> {
        self.lab.set(name, value_json).map_err(js_err)
    }

    pub fn step(&mut self, n: u32) -> u32 {
        self.lab.step(u64::from(n)) as u32
    }

    /// A push on the chest from now: sagittal (forward +) and lateral (right +) newtons.
    pub fn push(&mut self, sagittal: f64, lateral: f64, duration: f64) -> Result<(), JsError> {
        self.lab
            .push_now(sagittal, lateral, duration)
            .map_err(js_err)
    }

    #[wasm_bindgen(unchecked_return_type = "SimbiconReadout3d")]
    pub fn readout(&self) -> JsValue {
        let w = &self.lab.walker;
        let c = &w.control;
        let t = w.time();
        let [lat, sag] = w.push_at(t);
        let [tilt, height] = self.lab.pelvis();
        let mut f = run_fields(Fsm {
            time: t,
            steps: w.steps,
            state: w.state,
            stance: c.stance,
            transitions: &w.transitions,
            fall: w.fall.as_ref(),
            stopped: w.stopped.as_deref(),
        });
        f.extend([
            ("d", f64s(&c.d)),
            ("v", f64s(&c.v)),
            ("swing", f64s(&c.swing)),
            (
                "com",
                f64s(&[w.com.x, w.com.y, w.com.z, w.com_v.x, w.com_v.y, w.com_v.z]),
            ),
            ("tilt", tilt.into()),
            ("pelvisHeight", height.into()),
            ("heading", c.heading.into()),
            ("contactA", w.contact[0].into()),
            ("contactB", w.contact[1].into()),
            ("distance", w.distance().into()),
            (
                "footfalls",
                (w.footfalls.len().saturating_sub(1) as f64).into(),
            ),
            // + 0.0: an empty sum is −0.0
            ("push", f64s(&[sag + 0.0, lat + 0.0])),
            ("tau", f64s(&self.lab.joint_torques())),
            ("maxTau", f64s(&w.max_torque)),
        ]);
        record(&f)
    }

    /// The bodies' capsules: per body a, b (world, m) and the radius, 7 numbers.
    pub fn capsules(&self) -> Vec<f64> {
        self.lab.capsules()
    }

    /// The sole corners: 8 points, xyz.
    pub fn soles(&self) -> Vec<f64> {
        self.lab.soles()
    }

    /// The chest's centre (world, m), where pushes act.
    pub fn chest(&self) -> Vec<f64> {
        self.lab.chest().to_array().to_vec()
    }

    pub fn n_states(&self) -> usize {
        4
    }

    pub fn time(&self) -> f64 {
        self.lab.walker.time()
    }

    pub fn ended(&self) -> bool {
        self.lab.walker.ended()
    }

    pub fn summary_json(&self) -> String {
        self.lab.summary().to_string()
    }

    pub fn hash(&self) -> String {
        self.lab.walker.hash.hex()
    }

    /// The twelve actuated joints' names, in the order of `tau`.
    pub fn joint_names(&self) -> Vec<String> {
        crate::simbicon::body3d::JOINT_NAMES
            .iter()
            .map(|s| s.to_string())
            .collect()
    }

    /// Each joint's torque limit (N·m), in the order of `joint_names`.
    pub fn limits(&self) -> Vec<f64> {
        self.lab.limits().to_vec()
    }

    /// The parameters of the chapter's table the 3D walk reads.
    pub fn used_params(&self) -> Vec<String> {
        crate::simbicon::lab3d::USED_3D
            .iter()
            .map(|s| s.to_string())
            .collect()
    }
}
