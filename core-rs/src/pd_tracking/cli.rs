//! `pantin pd_tracking ...`: PD tracking headless (native only; `bin/pantin.rs` only dispatches).
//!
//! `track` runs the lab and prints its summary; `bench` builds the same lab from the same
//! options (`setup`), warms up on a first lab, then times only the stepping of a second,
//! new one, so its hash is the one `track` prints for the same options (the same work, timed).
//! (A restarted lab would do too: [`PdLab::restart_at`] builds a new rapier world, so no cache
//! of the warm-up carries over.)

use std::time::Instant;

use serde_json::{json, Value};

use super::lab::PdLab;
use super::params::{param_names, Mode, PdParams, Root};
use crate::common::bvh;
use crate::common::cli::{emit, options_with_flags, run_error, usage, CliResult, Options};

/// Help text of the subcommand (included in `pantin help`).
pub const HELP: &str = "\
  pantin pd_tracking track --bvh FILE [--seconds S | --steps N] [--root hand_of_god|physical]
                           [--mode explicit|motors] [--dt DT] [--start T] [--params JSON] [--gains]
      The ragdoll built from FILE's skeleton tracks its motion (looped, from time T, default 0)
      for S seconds (default 2) or N steps, and prints JSON: mode, root, dt, steps, t,
      mean_error_deg (mean joint-angle error over joints and steps), per joint group
      {mean_deg, max_deg, last_deg, torque_last, joints}, root_height(_min, _target),
      exploded (null or why), hash (FNV-1a of every step's body states), warnings; with
      --gains also the per-joint gains. --params takes {name: value} of the PD parameters:
      mode (0 explicit, 1 motors), root (0 hand of god, 1 physical), dt, gravity, looped,
      velocity_target, root_omega, kp_<group>, kd_<group>, tau_<group> (multipliers).
      Groups: hips knees ankles spine neck shoulders elbows wrists other.

  pantin pd_tracking bench --bvh FILE [--seconds S | --steps N] [--root hand_of_god|physical]
                           [--mode explicit|motors] [--dt DT] [--start T] [--params JSON]
      The run of `track` with the same options (S simulated seconds, default 2, or N steps),
      timed: a first lab steps for 0.5 s of wall time to warm up, then only the stepping of a
      new lab (built and put on the mocap at T untimed) is timed. Prints JSON {name: \"pd_tracking\", steps, seconds (wall),
      steps_per_s, ms_per_step, hash, build (debug or release), mode, root, dt, start, bodies,
      warmup_steps, notices}; hash equals track's for the same options. A run that blows up
      is an error (exit 1): nothing is timed.
";

/// Wall time (s) the bench steps the lab before timing (caches, allocator, page faults).
pub const WARM_UP_SECONDS: f64 = 0.5;
/// Steps per call while warming up (the clock is read between calls).
const WARM_UP_CHUNK: u64 = 100;

/// The options both commands take (`track` also takes the flag `--gains`).
const SHARED: [&str; 8] = [
    "bvh", "seconds", "steps", "root", "mode", "dt", "start", "params",
];

/// What `track` and `bench` read from their options: the clip, the parameters, the start
/// time, the steps to run and the notices of clamped parameters.
struct Setup {
    path: String,
    bvh: bvh::Bvh,
    params: PdParams,
    steps: u64,
    start: f64,
    notices: Vec<String>,
}

impl Setup {
    /// A new lab of these options, on the mocap at `start`.
    fn lab(&self) -> CliResult<PdLab> {
        let mut lab =
            PdLab::new(&self.bvh, self.params).map_err(|e| (1, format!("{}: {e}", self.path)))?;
        lab.restart_at(self.start);
        Ok(lab)
    }
}

/// Runs `pantin pd_tracking <args>`; errors are (exit code, message).
pub fn run(args: &[String]) -> CliResult<()> {
    let Some(cmd) = args.first() else {
        return usage("pd_tracking needs a command: track or bench");
    };
    match cmd.as_str() {
        "track" => {
            let mut allowed = SHARED.to_vec();
            allowed.push("gains");
            let opts = options_with_flags(&args[1..], &allowed, &["gains"], "pd_tracking track")?;
            track(setup(&opts, "track")?, opts.has("gains"))
        }
        "bench" => {
            let opts = options_with_flags(&args[1..], &SHARED, &[], "pd_tracking bench")?;
            bench(setup(&opts, "bench")?)
        }
        other => usage(format!(
            "unknown pd_tracking command '{other}' (expected track or bench)"
        )),
    }
}

/// `--k` as a finite number, or `d`.
fn finite(opts: &Options, k: &str, d: f64) -> CliResult<f64> {
    match opts.get(k) {
        None => Ok(d),
        Some(v) => v
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or((2, format!("--{k}: bad number '{v}'"))),
    }
}

/// The lab of `pantin pd_tracking <cmd>` from its options (see [`HELP`]).
fn setup(opts: &Options, cmd: &str) -> CliResult<Setup> {
    let Some(path) = opts.get("bvh") else {
        return usage(format!("pd_tracking {cmd} needs --bvh FILE"));
    };
    let mut p = PdParams::default();
    let mut notices = Vec::new();
    if let Some(j) = opts.get("params") {
        let v: Value =
            serde_json::from_str(j).map_err(|e| (2, format!("--params: bad JSON: {e}")))?;
        let Some(m) = v.as_object() else {
            return usage("--params must be a JSON object {name: value}");
        };
        for (k, v) in m {
            let Some(x) = v.as_f64() else {
                return usage(format!("--params: {k} must be a number"));
            };
            if let Some(n) = p.set(k, x).map_err(|e| (2, e))? {
                notices.push(n);
            }
        }
    }
    if let Some(r) = opts.get("root") {
        p.root = Root::parse(r).ok_or((
            2,
            format!("--root: '{r}' (expected hand_of_god or physical)"),
        ))?;
    }
    if let Some(m) = opts.get("mode") {
        p.mode =
            Mode::parse(m).ok_or((2, format!("--mode: '{m}' (expected explicit or motors)")))?;
    }
    if opts.has("dt") {
        if let Some(n) = p.set("dt", finite(opts, "dt", p.dt)?).map_err(|e| (2, e))? {
            notices.push(n);
        }
    }
    let steps = match opts.get("steps") {
        Some(v) => v
            .parse::<u64>()
            .map_err(|_| (2, format!("--steps: bad count '{v}'")))?,
        None => {
            let s = finite(opts, "seconds", 2.0)?;
            if !(0.0..=600.0).contains(&s) {
                return usage(format!("--seconds {s}: expected 0..600"));
            }
            (s / p.dt).round() as u64
        }
    };
    let start = finite(opts, "start", 0.0)?;
    let text =
        std::fs::read_to_string(path).map_err(|e| (1, format!("cannot read {path}: {e}")))?;
    let b = bvh::parse(&text).map_err(|e| (1, format!("{path}: {e}")))?;
    Ok(Setup {
        path: path.to_string(),
        bvh: b,
        params: p,
        steps,
        start,
        notices,
    })
}

/// `pantin pd_tracking track`: runs the steps and prints the lab's summary.
fn track(s: Setup, gains: bool) -> CliResult<()> {
    let mut lab = s.lab()?;
    lab.step(s.steps);
    let notices = s.notices;
    let mut out = lab.summary();
    if let Some(o) = out.as_object_mut() {
        o.insert("notices".into(), notices.into());
        o.insert(
            "params".into(),
            param_names()
                .iter()
                .map(|n| {
                    (
                        n.clone(),
                        Value::from(lab.params.get(n).unwrap_or(f64::NAN)),
                    )
                })
                .collect::<serde_json::Map<_, _>>()
                .into(),
        );
        if gains {
            o.insert("gains".into(), lab.gains_json());
        }
    }
    println!("{out}");
    Ok(())
}

/// `pantin pd_tracking bench`: warms up on one lab, times `steps` steps of a new one (the run
/// `track` makes), prints the rate and the run's hash.
fn bench(s: Setup) -> CliResult<()> {
    let steps = s.steps;
    // the warm-up: a first lab of the same options stepping (restarted whenever it blows up,
    // so a bad set of parameters still ends the warm-up on time), untimed
    let mut warm_lab = s.lab()?;
    let clock = Instant::now();
    let mut warm = 0u64;
    while clock.elapsed().as_secs_f64() < WARM_UP_SECONDS {
        let n = warm_lab.step(WARM_UP_CHUNK);
        warm += n;
        if n < WARM_UP_CHUNK {
            warm_lab.restart_at(s.start);
        }
    }
    drop(warm_lab);
    let mut lab = s.lab()?;
    // only the stepping is timed: the targets, torques, rapier's step, the errors and the
    // state hash of every step, exactly what `track` runs
    let t0 = Instant::now();
    let done = lab.step(steps);
    let seconds = t0.elapsed().as_secs_f64().max(1e-9);
    if let Some(why) = lab.exploded() {
        return Err(run_error(format!(
            "pd_tracking bench: the run blew up after {done} of {steps} steps ({why}); nothing timed"
        )));
    }
    let steps_per_s = done as f64 / seconds;
    let out = json!({
        "name": "pd_tracking",
        "steps": done,
        "seconds": seconds,
        "steps_per_s": steps_per_s,
        "ms_per_step": if done > 0 { 1e3 * seconds / done as f64 } else { 0.0 },
        "hash": lab.hash().hex(),
        "build": if cfg!(debug_assertions) { "debug" } else { "release" },
        "mode": lab.params.mode.name(),
        "root": lab.params.root.name(),
        "dt": lab.params.dt,
        "start": s.start,
        "bodies": lab.states().len(),
        "warmup_steps": warm,
        "notices": s.notices,
    });
    emit(&out, None)
}
