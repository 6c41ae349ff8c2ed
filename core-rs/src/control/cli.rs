//! `pantin pd ...`: PD tracking headless (native only; `bin/pantin.rs` only dispatches).

use serde_json::Value;

use super::lab::PdLab;
use super::params::{param_names, Mode, PdParams, Root};
use crate::bvh;
use crate::cli::{options_with_flags, usage, CliResult};

/// Help text of the subcommand (included in `pantin help`).
pub const HELP: &str = "\
  pantin pd track --bvh FILE [--seconds S | --steps N] [--root hand_of_god|physical]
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
";

/// Runs `pantin pd <args>`; errors are (exit code, message).
pub fn run(args: &[String]) -> CliResult<()> {
    let Some(cmd) = args.first() else {
        return usage("pd needs a command: track");
    };
    if cmd != "track" {
        return usage(format!("unknown pd command '{cmd}' (expected track)"));
    }
    let allowed = [
        "bvh", "seconds", "steps", "root", "mode", "dt", "start", "params", "gains",
    ];
    let opts = options_with_flags(&args[1..], &allowed, &["gains"], "pd track")?;
    let get = |k: &str| opts.get(k);
    let num = |k: &str, d: f64| -> Result<f64, (u8, String)> {
        match get(k) {
            None => Ok(d),
            Some(v) => v
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or((2, format!("--{k}: bad number '{v}'"))),
        }
    };
    let Some(path) = get("bvh") else {
        return usage("pd track needs --bvh FILE");
    };
    let mut p = PdParams::default();
    let mut notices = Vec::new();
    if let Some(j) = get("params") {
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
    if let Some(r) = get("root") {
        p.root = Root::parse(r).ok_or((
            2,
            format!("--root: '{r}' (expected hand_of_god or physical)"),
        ))?;
    }
    if let Some(m) = get("mode") {
        p.mode =
            Mode::parse(m).ok_or((2, format!("--mode: '{m}' (expected explicit or motors)")))?;
    }
    if get("dt").is_some() {
        if let Some(n) = p.set("dt", num("dt", p.dt)?).map_err(|e| (2, e))? {
            notices.push(n);
        }
    }
    let steps = match get("steps") {
        Some(v) => v
            .parse::<u64>()
            .map_err(|_| (2, format!("--steps: bad count '{v}'")))?,
        None => {
            let s = num("seconds", 2.0)?;
            if !(0.0..=600.0).contains(&s) {
                return usage(format!("--seconds {s}: expected 0..600"));
            }
            (s / p.dt).round() as u64
        }
    };
    let text =
        std::fs::read_to_string(path).map_err(|e| (1, format!("cannot read {path}: {e}")))?;
    let b = bvh::parse(&text).map_err(|e| (1, format!("{path}: {e}")))?;
    let mut lab = PdLab::new(&b, p).map_err(|e| (1, format!("{path}: {e}")))?;
    lab.restart_at(num("start", 0.0)?);
    lab.step(steps);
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
        if get("gains").is_some() {
            o.insert("gains".into(), lab.gains_json());
        }
    }
    println!("{out}");
    Ok(())
}
