//! A run's summary as JSON: the numbers `pantin simbicon run` prints and the tests read.

use serde_json::{json, Map, Value};

use super::biped::JOINT_NAMES;
use super::walker::{Fall, Transition, Walker};
use crate::common::hash::Fnv64;

/// A push is judged over this long after it ends (s), or until the next push begins.
pub const PUSH_WINDOW: f64 = 4.0;

/// Each push: whether the walker was still up at the end of its window, `judged_until` (`null`
/// when the run ended, by a fall, a stop or its end, before the push began).
pub fn pushes(w: &Walker) -> Vec<Value> {
    let end = w.time();
    let p = &w.config.pushes;
    (0..p.len())
        .map(|i| {
            let until = (p[i].time + p[i].duration + PUSH_WINDOW)
                .min(p.get(i + 1).map_or(f64::INFINITY, |n| n.time))
                .min(end);
            let fall = w.fall.as_ref().map(|f| f.time);
            let survived = match fall {
                Some(t) if t < p[i].time => Value::Null,
                Some(t) if t <= until => json!(false),
                _ if p[i].time >= end => Value::Null,
                _ => json!(true),
            };
            json!({
                "time": p[i].time,
                "force": p[i].force,
                "duration": p[i].duration,
                "survived": survived,
                "judged_until": until,
            })
        })
        .collect()
}

/// Speed and mean step length over consecutive windows of `window` seconds (the last may be
/// shorter), from the footfalls: a step's length is the distance between two successive
/// stance ankles, counted in the window where the second stance began.
pub fn windows(w: &Walker, window: f64, com_x: &[(f64, f64)]) -> Vec<Value> {
    let mut out = Vec::new();
    let end = w.time();
    let mut t0 = 0.0;
    while t0 < end - 1e-9 {
        let t1 = (t0 + window).min(end);
        let x_at = |t: f64| {
            com_x
                .iter()
                .min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs()))
                .map_or(0.0, |p| p.1)
        };
        let lens: Vec<f64> = w
            .footfalls
            .windows(2)
            .filter(|f| f[1].time > t0 && f[1].time <= t1)
            .map(|f| f[1].ankle_x - f[0].ankle_x)
            .collect();
        let step = if lens.is_empty() {
            Value::Null
        } else {
            json!(lens.iter().sum::<f64>() / lens.len() as f64)
        };
        out.push(json!({
            "from": t0,
            "to": t1,
            "speed": (x_at(t1) - x_at(t0)) / (t1 - t0),
            "steps": lens.len(),
            "step_length": step,
        }));
        t0 = t1;
    }
    out
}

/// The summary of a finished run. `com_x`: (time, centre-of-mass x) samples taken during the
/// run (for the windows). No wall-clock time (the caller adds it: WASM has no clock here).
pub fn summary(w: &Walker, com_x: &[(f64, f64)]) -> Value {
    let t = w.time();
    let distance = w.distance();
    let steps = w.footfalls.len().saturating_sub(1);
    let lens: Vec<f64> = w
        .footfalls
        .windows(2)
        .map(|f| f[1].ankle_x - f[0].ankle_x)
        .collect();
    let step_length = if lens.is_empty() {
        Value::Null
    } else {
        json!(lens.iter().sum::<f64>() / lens.len() as f64)
    };
    let c = &w.config;
    let mut v = common(Run {
        seconds: t,
        dt: c.dt,
        steps: w.steps,
        fall: w.fall.as_ref(),
        stopped: w.stopped.as_deref(),
        transitions: &w.transitions,
        joints: &JOINT_NAMES,
        max_torque: &w.max_torque,
        hash: &w.hash,
    });
    v.extend(obj(json!({
        "model": "2d",
        "gait": c.gait,
        "distance": distance,
        "steps": steps,
        "mean_speed": if t > 0.0 { distance / t } else { 0.0 },
        "step_length": step_length,
        "windows": windows(w, 10.0, com_x),
        "torque_limit": c.torque_limit,
        "settings": {
            "kp": c.kp, "kd": c.kd, "friction": c.ground.friction,
            "ground_stiffness": c.ground.stiffness, "ground_damping": c.ground.damping,
            "slope_deg": c.terrain.slope.to_degrees(), "slope_x": c.terrain.slope_x, "step_height": c.terrain.step_height,
            "step_x": c.terrain.step_x, "balance_feedback": c.balance_feedback,
            "world_frame": c.world_frame, "stance_hip_rule": c.stance_hip_rule,
        },
        "pushes": pushes(w),
    })));
    Value::Object(v)
}

/// What both walkers' summaries say of a run in the same words.
pub struct Run<'a> {
    pub seconds: f64,
    pub dt: f64,
    pub steps: u64,
    pub fall: Option<&'a Fall>,
    pub stopped: Option<&'a str>,
    pub transitions: &'a [Transition],
    pub joints: &'a [&'a str],
    pub max_torque: &'a [f64],
    pub hash: &'a Fnv64,
}

/// The shared fields of a summary: the run's length and step, its fall or stop, the FSM's
/// states with their times and causes, the largest torque per joint, the hash.
pub fn common(r: Run) -> Map<String, Value> {
    let max_torque: Map<String, Value> = r
        .joints
        .iter()
        .zip(r.max_torque)
        .map(|(n, x)| (n.to_string(), json!(x)))
        .collect();
    let states: Vec<Value> = r
        .transitions
        .iter()
        .map(|s| json!({"time": s.time, "state": s.state, "cause": s.cause.name()}))
        .collect();
    obj(json!({
        "chapter": "simbicon",
        "seconds": r.seconds,
        "dt": r.dt,
        "sim_steps": r.steps,
        "fell": r.fall.is_some(),
        "fall_time": r.fall.map(|f| f.time),
        "fall": r.fall.map(|f| json!({
            "time": f.time, "state": f.state, "reason": f.reason, "push": f.push,
        })),
        "stopped": r.stopped,
        "max_torque": max_torque,
        "states": states,
        "hash": r.hash.hex(),
    }))
}

/// The object of a `json!({...})`.
pub fn obj(v: Value) -> Map<String, Value> {
    match v {
        Value::Object(m) => m,
        _ => Map::new(),
    }
}

/// The centre of mass's x sampled every 0.1 s of a run (for the summary's windows), the same
/// whether the run is stepped at once (the CLI) or a frame at a time (the page).
#[derive(Clone, Debug)]
pub struct Track {
    com_x: Vec<(f64, f64)>,
    /// Steps between samples.
    every: u64,
}

impl Track {
    pub fn new(w: &Walker) -> Track {
        Track {
            com_x: vec![(w.time(), w.kin.com[0])],
            every: ((0.1 / w.config.dt).round() as u64).max(1),
        }
    }

    /// Steps `w` up to `n` times (fewer once the run has ended), sampling; returns the steps
    /// taken.
    pub fn step(&mut self, w: &mut Walker, n: u64) -> u64 {
        let start = w.steps;
        while w.steps - start < n && !w.ended() {
            let k = (self.every - w.steps % self.every).min(n - (w.steps - start));
            let end = w.steps + k;
            while w.steps < end && !w.ended() {
                w.step();
            }
            if w.steps.is_multiple_of(self.every) || w.ended() {
                self.sample(w);
            }
        }
        w.steps - start
    }

    /// Adds a sample at the current time (if later than the last).
    pub fn sample(&mut self, w: &Walker) {
        let t = w.time();
        if self.com_x.last().is_some_and(|s| s.0 < t) {
            self.com_x
                .push((t, super::biped::kinematics(&w.q, &w.qd).com[0]));
        }
    }

    /// The samples, (time, x).
    pub fn samples(&self) -> &[(f64, f64)] {
        &self.com_x
    }
}

/// Runs `w` for `seconds` (sampling the centre of mass every 0.1 s) and returns the summary.
pub fn run(w: &mut Walker, seconds: f64) -> Value {
    let mut track = Track::new(w);
    track.step(w, (seconds / w.config.dt).round() as u64);
    track.sample(w);
    summary(w, track.samples())
}
