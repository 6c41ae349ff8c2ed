//! `pantin simbicon`: run the planar SIMBICON walker headless and print its summary.

use serde_json::json;

use super::gaits::{self, Duration, GAITS};
use super::report;
use super::walker::{paper_pushes, Config, Push};
use super::{apply_text, Walker};
use crate::common::cli::{emit, options, usage, usage_error, CliResult};

pub const HELP: &str = "\
  pantin simbicon run [--model 2d] [--gait NAME] [--seconds S] [--dt DT] [--set name=value,...]
                     [--push T:FX:DUR,...] [--slope DEG] [--step-down H@X] [--torque-limit N]
                     [--seed N] [--out FILE]
      Runs the SIMBICON controller on the paper's planar 7-link biped (ABA, penalty ground,
      dt 1e-4 s by default) from a standing pose for S simulated seconds (default 20), gait
      NAME of Table 1 (walk, in_place_walk, fast_walk, highstep_walk, half_bent_walk,
      bent_walk, crouch_walk, scissor_hop, backwards_walk, run, fast_run, skipping; default
      walk). --set takes any parameter of `pantin simbicon params` (applied after the gait:
      kp=..., s1_cd=..., balance_feedback=off, world_frame=off, stance_hip_rule=off). A push
      is T:FX:DUR (start s, force N on the trunk, positive forward, duration s); --push paper
      (paper-back) is the paper's protocol: 10 pushes of 0.1 s, 5 s apart from 5 s, of 600 N
      forward (500 N backward): run it with --seconds 55. Prints JSON:
      gait, fell, fall_time and fall (state, reason, push), distance, steps, mean_speed,
      step_length, 10 s windows of speed and step length, max_torque per joint, pushes
      (survived: no fall within 4 s after the push or before the next one), the FSM states
      with their times and causes (timer or contact), a hash of every step's state, wall_s
      and realtime_factor (simulated seconds per wall-clock second).
      --seed is accepted for the 3D walker to come (the 2D run has no randomness).
  pantin simbicon gaits
      The paper's Table 1 as the core holds it (JSON).
";

fn parse_pushes(s: &str) -> CliResult<Vec<Push>> {
    match s {
        "paper" => return Ok(paper_pushes(600.0)),
        "paper-back" => return Ok(paper_pushes(-500.0)),
        _ => {}
    }
    s.split(',')
        .filter(|x| !x.trim().is_empty())
        .map(|item| {
            let parts: Vec<&str> = item.trim().split(':').collect();
            let nums: Result<Vec<f64>, _> = parts.iter().map(|p| p.parse::<f64>()).collect();
            match nums {
                Ok(n)
                    if n.len() == 3
                        && n.iter().all(|x| x.is_finite())
                        && n[0] >= 0.0
                        && n[2] > 0.0 =>
                {
                    Ok(Push {
                        time: n[0],
                        force: n[1],
                        duration: n[2],
                    })
                }
                _ => usage(format!(
                    "--push: '{item}' is not T:FX:DUR (T ≥ 0 s, FX in N, DUR > 0 s)"
                )),
            }
        })
        .collect()
}

/// The configuration of the options (gait, then the named options, then --set).
pub fn config_of(o: &crate::common::cli::Options) -> CliResult<Config> {
    let name = o.get("gait").unwrap_or("walk");
    let g = gaits::gait(name).ok_or_else(|| {
        usage_error(format!(
            "--gait: unknown gait '{name}' (one of {})",
            gaits::NAMES.join(", ")
        ))
    })?;
    let mut c = Config::paper(g);
    let set = |c: &mut Config, k: &str, v: &str, opt: &str| {
        apply_text(c, k, v).map_err(|e| usage_error(format!("--{opt}: {e}")))
    };
    if let Some(v) = o.get("dt") {
        set(&mut c, "dt", v, "dt")?;
    }
    if let Some(v) = o.get("slope") {
        set(&mut c, "slope", v, "slope")?;
    }
    if let Some(v) = o.get("torque-limit") {
        set(&mut c, "torque_limit", v, "torque-limit")?;
    }
    if let Some(v) = o.get("step-down") {
        let (h, x) = v
            .split_once('@')
            .ok_or_else(|| usage_error(format!("--step-down: '{v}' is not H@X")))?;
        set(&mut c, "step_height", h, "step-down")?;
        set(&mut c, "step_x", x, "step-down")?;
    }
    if let Some(list) = o.get("set") {
        for item in list.split(',').filter(|x| !x.trim().is_empty()) {
            let (k, v) = item
                .split_once('=')
                .ok_or_else(|| usage_error(format!("--set: '{item}' is not name=value")))?;
            if k.trim() == "gait" {
                return usage("--set: choose the gait with --gait");
            }
            set(&mut c, k.trim(), v.trim(), "set")?;
        }
    }
    if let Some(p) = o.get("push") {
        c.pushes = parse_pushes(p)?;
    }
    Ok(c)
}

fn cmd_run(args: &[String]) -> CliResult<()> {
    let o = options(
        args,
        &[
            "model",
            "gait",
            "seconds",
            "dt",
            "set",
            "push",
            "slope",
            "step-down",
            "torque-limit",
            "seed",
            "out",
        ],
        "simbicon run",
    )?;
    match o.get("model").unwrap_or("2d") {
        "2d" => {}
        "3d" => return usage("--model 3d: the 3D walker is not built yet"),
        m => return usage(format!("--model must be 2d or 3d, got '{m}'")),
    }
    let _seed: u64 = o.num("seed", 0)?;
    let seconds: f64 = o.num("seconds", 20.0)?;
    if !(seconds > 0.0 && seconds <= 3600.0) {
        return usage("--seconds must be in (0, 3600]");
    }
    let c = config_of(&o)?;
    let mut w = Walker::new(c);
    let start = std::time::Instant::now();
    let mut v = report::run(&mut w, seconds);
    let wall = start.elapsed().as_secs_f64();
    v["wall_s"] = json!(wall);
    v["realtime_factor"] = json!(if wall > 0.0 { w.time() / wall } else { 0.0 });
    emit(&v, o.get("out"))
}

fn cmd_gaits(args: &[String]) -> CliResult<()> {
    options(args, &[], "simbicon gaits")?;
    let gaits: Vec<_> = GAITS
        .iter()
        .map(|g| {
            let rows: Vec<_> = g
                .rows
                .iter()
                .enumerate()
                .map(|(k, r)| {
                    json!({
                        "states": [k, k + g.rows.len()],
                        "dt": match r.dt { Duration::Timed(t) => json!(t), Duration::FootContact => json!("fc") },
                        "cd": r.cd, "cv": r.cv, "tor": r.tor, "swh": r.swh,
                        "swk": r.swk, "swa": r.swa, "stk": r.stk, "sta": r.sta,
                    })
                })
                .collect();
            json!({"name": g.name, "paper": g.paper, "rows": rows})
        })
        .collect();
    emit(&json!({"chapter": "simbicon", "gaits": gaits}), None)
}

/// `pantin simbicon ...`.
pub fn run(args: &[String]) -> CliResult<()> {
    match args.first().map(String::as_str) {
        Some("run") => cmd_run(&args[1..]),
        Some("gaits") => cmd_gaits(&args[1..]),
        Some(c) => usage(format!(
            "unknown simbicon command '{c}' (run, gaits, params)"
        )),
        None => usage("simbicon needs a command: run, gaits or params"),
    }
}
