//! The 3D run's summary as JSON (`pantin simbicon run --model 3d`): the 2D run's fields, plus
//! the lateral drift, the step width and the heading.

use serde_json::{json, Value};

use super::body3d::JOINT_NAMES;
use super::report::{common, obj, Run, PUSH_WINDOW};
use super::walker3d::Walker3d;

/// Each push: its resolved start, and whether the walker was still up at the end of its window
/// (`null` when the run ended before the push began).
pub fn pushes(w: &Walker3d) -> Vec<Value> {
    let end = w.time();
    let p = &w.config.pushes;
    let fall = w.fall.as_ref().map(|f| f.time);
    (0..p.len())
        .map(|i| {
            let start = w.push_start[i];
            let next = (i + 1..p.len())
                .filter_map(|j| w.push_start[j])
                .fold(f64::INFINITY, f64::min);
            let survived = match start {
                None => Value::Null,
                Some(s) => {
                    let until = (s + p[i].duration + PUSH_WINDOW).min(next).min(end);
                    match fall {
                        Some(t) if t < s => Value::Null,
                        Some(t) if t <= until => json!(false),
                        _ if s >= end => Value::Null,
                        _ => json!(true),
                    }
                }
            };
            json!({
                "time": p[i].time,
                "start": start,
                "lateral": p[i].lateral,
                "sagittal": p[i].sagittal,
                "duration": p[i].duration,
                "phase": p[i].phase,
                "survived": survived,
            })
        })
        .collect()
}

/// The summary of a finished run (no wall-clock time: the caller adds it).
pub fn summary(w: &Walker3d) -> Value {
    let t = w.time();
    let distance = w.distance();
    let steps = w.footfalls.len().saturating_sub(1);
    let pairs: Vec<[f64; 2]> = w
        .footfalls
        .windows(2)
        .map(|f| {
            [
                f[1].ankle[0] - f[0].ankle[0],
                (f[1].ankle[1] - f[0].ankle[1]).abs(),
            ]
        })
        .collect();
    let mean = |k: usize| {
        if pairs.is_empty() {
            Value::Null
        } else {
            json!(pairs.iter().map(|p| p[k]).sum::<f64>() / pairs.len() as f64)
        }
    };
    let c = &w.config;
    let g = &c.gains;
    let pd = |p: &super::walker3d::Pd| json!({"kp": p.kp, "kd": p.kd, "limit": p.limit});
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
        "model": "3d",
        "skeleton": w.body.model.label,
        "mass": w.body.mass,
        "gait": c.gait,
        "distance": distance,
        "lateral_drift": w.com.z - w.com0.z,
        "heading": w.heading(),
        "steps": steps,
        "mean_speed": if t > 0.0 { distance / t } else { 0.0 },
        "step_length": mean(0),
        "step_width": mean(1),
        "settings": {
            "torso": pd(&g.torso), "hip": pd(&g.hip), "knee": pd(&g.knee), "ankle": pd(&g.ankle),
            "waist": pd(&g.waist), "neck": pd(&g.neck), "shoulder": pd(&g.shoulder),
            "elbow": pd(&g.elbow), "friction": c.ground.friction,
            "ground_stiffness": c.ground.stiffness, "ground_damping": c.ground.damping,
            "balance_feedback": c.balance_feedback,
        },
        "pushes": pushes(w),
    })));
    Value::Object(v)
}

/// Runs `w` for `seconds` and returns the summary.
pub fn run(w: &mut Walker3d, seconds: f64) -> Value {
    w.run_for(seconds);
    w.kinematics();
    summary(w)
}
