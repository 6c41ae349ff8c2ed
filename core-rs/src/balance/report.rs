//! A run's JSON summary (`pantin balance run`, the page's `summary()`) and the push test
//! (`pantin balance push-test`): per direction, the largest push recovered, by bisection.

use serde_json::{json, Value};

use super::params::Config;
use super::stander::Stander;
use crate::simbicon::body3d::Body3d;

fn opt(x: Option<f64>) -> Value {
    x.filter(|x| x.is_finite())
        .map_or(Value::Null, |x| json!(x))
}

/// The summary of the run so far.
pub fn summary(s: &Stander) -> Value {
    let fin = |x: f64| if x.is_finite() { json!(x) } else { Value::Null };
    json!({
        "chapter": "balance",
        "controller": s.config.controller.name(),
        "time": s.time(),
        "dt": s.config.dt,
        "mass": s.w.body.mass,
        "fell": s.fall.is_some(),
        "fall_time": s.fall.as_ref().map(|f| f.time),
        "fall": s.fall.as_ref().map(|f| json!({
            "time": f.time,
            "reason": f.reason,
            "margin_com": opt(f.margin_com),
            "margin_capture": opt(f.margin_capture),
        })),
        "stopped": s.stopped,
        "min_margin_com": fin(s.min_margin_com),
        "min_margin_capture": fin(s.min_margin_capture),
        "margins": s.trace.iter().map(|r| json!([r[0], fin(r[1]), fin(r[2])])).collect::<Vec<_>>(),
        "states": s.states.iter().map(|(t, st)| json!({"time": t, "state": st.name()})).collect::<Vec<_>>(),
        "state": s.state.name(),
        "optimises": s.optimises,
        "objective": s.objective,
        "steps_taken": s.steps_taken,
        "com": s.ind.com.to_array(),
        "com_velocity": s.ind.com_v.to_array(),
        "gravity": s.config.gravity,
        "omega": s.ind.omega,
        "margin_com": opt(s.ind.margin_com),
        "margin_capture": opt(s.ind.margin_capture),
        // the bodies' centres of mass at the last kinematics and the whole body's then (the
        // oracle recomputes the latter from the former)
        "bodies": s.w.body.model.bodies.iter().zip(&s.w.bw).filter(|(b, _)| b.mass > 0.0)
            .map(|(b, w)| json!({"name": b.name, "mass": b.mass, "com": w.com.to_array()})).collect::<Vec<_>>(),
        "bodies_com": s.w.com.to_array(),
        "capture_point": s.ind.capture,
        "polygon": s.ind.polygon,
        "centre_of_pressure": s.ind.cop,
        "contacts": s.ind.contacts.iter().map(|(p, f)| json!([p[0], p[1], f])).collect::<Vec<_>>(),
        "pushes": s.config.pushes.iter().map(|p| json!({
            "time": p.time, "force": p.force, "duration": p.duration, "body": p.body,
        })).collect::<Vec<_>>(),
        "notes": s.notes,
        "hash": s.hash.hex(),
    })
}

/// Runs `s` for `seconds` (or to its end) and summarises.
pub fn run(s: &mut Stander, seconds: f64) -> Value {
    s.run_for(seconds);
    summary(s)
}

/// How the push test pushes.
#[derive(Clone, Debug, PartialEq)]
pub struct PushTest {
    pub duration: f64,
    pub body: String,
    /// When the push begins (s).
    pub start: f64,
    /// Recovered: no fall (nor stop) within this long after the push ends (s).
    pub after: f64,
    /// The bisection's interval [0, max] (N) and its iterations.
    pub max: f64,
    pub iters: u32,
    /// Directions in the ground plane (degrees: 0 forward +x, 90 to the right +z).
    pub directions: Vec<f64>,
    /// Seeds of the noise (each run with its own; the median is reported).
    pub seeds: Vec<u64>,
}

impl PushTest {
    /// 8 directions 45° apart, 0.5 s of standing, 3 s to recover, [0, 1000] N in 8 halvings.
    pub fn eight(duration: f64, body: &str) -> PushTest {
        PushTest {
            duration,
            body: body.to_string(),
            start: 0.5,
            after: 3.0,
            max: 1000.0,
            iters: 8,
            directions: (0..8).map(|k| 45.0 * k as f64).collect(),
            seeds: vec![0],
        }
    }
}

/// Whether the body recovers from a push of `force` N in `direction` degrees (the trial of
/// [`super::sliced::trial`], run whole).
pub fn recovers(
    base: &Config,
    body: &Body3d,
    t: &PushTest,
    direction: f64,
    force: f64,
    seed: u64,
) -> Result<bool, String> {
    let (mut s, end) = super::sliced::trial(base, body, t, direction, force, seed)?;
    while s.w.steps < end && !s.ended() {
        s.step();
    }
    Ok(!s.ended())
}

/// The largest force recovered in `direction` by bisection (0 when even a tiny push falls;
/// `max` when `max` is recovered).
pub fn largest(
    base: &Config,
    body: &Body3d,
    t: &PushTest,
    direction: f64,
    seed: u64,
) -> Result<f64, String> {
    if recovers(base, body, t, direction, t.max, seed)? {
        return Ok(t.max);
    }
    let (mut lo, mut hi) = (0.0, t.max);
    for _ in 0..t.iters {
        let mid = 0.5 * (lo + hi);
        if recovers(base, body, t, direction, mid, seed)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(lo)
}

/// The median of `x` (the mean of the middle two for an even count).
pub fn median(x: &[f64]) -> f64 {
    let mut v = x.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// A push test's result, as `pantin balance push-test` prints it: per direction the largest
/// push recovered, the median of `per_seed` (the per-seed results of each direction, in the
/// order of `t.directions`; directions without them are left out).
pub fn push_test_json(base: &Config, t: &PushTest, per_seed: &[Vec<f64>]) -> Value {
    let rows: Vec<Value> = t
        .directions
        .iter()
        .zip(per_seed)
        .map(|(d, per)| json!({"direction": d, "largest": median(per), "per_seed": per}))
        .collect();
    json!({
        "chapter": "balance",
        "controller": base.controller.name(),
        "duration": t.duration,
        "body": t.body,
        "start": t.start,
        "after": t.after,
        "max": t.max,
        "resolution": t.max / f64::from(1u32 << t.iters.min(30)),
        "seeds": t.seeds,
        "directions": rows,
    })
}

/// The push test: per direction, the largest push recovered (median over the seeds) and
/// each seed's.
pub fn push_test(base: &Config, body: &Body3d, t: &PushTest) -> Result<Value, String> {
    let per_seed: Vec<Vec<f64>> = t
        .directions
        .iter()
        .map(|&d| {
            t.seeds
                .iter()
                .map(|&s| largest(base, body, t, d, s))
                .collect()
        })
        .collect::<Result<_, _>>()?;
    Ok(push_test_json(base, t, &per_seed))
}
