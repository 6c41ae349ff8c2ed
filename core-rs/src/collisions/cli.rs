//! `pantin collisions ...`: the collisions lab headless (native only; `bin/pantin.rs` only
//! dispatches): a run of the five-lane scene and the step benchmark.

use std::hint::black_box;

use serde_json::{json, Value};

use super::{CollisionLab, CollisionParams, LANES};
use crate::common::cli::{bench_loop, bits, broken_json, emit, usage, CliResult, Opts};

/// Help text of the subcommand (included in `pantin help`).
pub const HELP: &str = "\
  pantin collisions [run] [--g G] [--dt DT] [--r R] [--k-pen K] [--c-pen C] [--friction MU]
                          [--h0 H] [--mass M] [--radius RAD] [--wall-x X] [--wall-w W] [--wall-u U]
                          [--steps N] [--out FILE]
      Runs the five-lane collision scene for N steps (default 1000); JSON as above plus
      tunnel counts and rebound heights. Defaults: g 9.81, dt 1/240, r 0.8, k-pen 1e4,
      c-pen 0, friction 0, h0 2, mass 1, radius 0.1, wall-x 1, wall-w 0.05, wall-u 30.

  pantin collisions bench [--steps N] [--seconds S]
      Steps the default scene after a 0.5 s warm-up, for about S seconds (default 2) or
      exactly N steps, and prints JSON {\"name\", \"steps_per_s\", \"ns_per_step\", ...}.
      (`pantin bench collisions` is the old spelling and still works.)
";

/// Runs `pantin collisions <args>`; errors are (exit code, message).
pub fn run(args: &[String]) -> CliResult<()> {
    match args.first().map(String::as_str) {
        Some("bench") => cmd_bench(&args[1..]),
        Some("run") => cmd_collisions(&args[1..]),
        _ => cmd_collisions(args),
    }
}

/// CLI spelling of each [`CollisionParams`] field, in [`CollisionParams::NAMES`] order.
const COLLISION_OPTS: [&str; 12] = [
    "g", "dt", "r", "k-pen", "c-pen", "friction", "h0", "mass", "radius", "wall-x", "wall-w",
    "wall-u",
];

/// `pantin collisions [run]`: the five-lane scene.
pub fn cmd_collisions(args: &[String]) -> CliResult<()> {
    let mut allowed = COLLISION_OPTS.to_vec();
    allowed.extend(["steps", "out"]);
    let o = Opts::parse(args, &allowed, "collisions")?;
    let defaults = CollisionParams::default().to_array();
    let mut values = [0.0; 12];
    for (i, name) in COLLISION_OPTS.iter().enumerate() {
        values[i] = o.f64_or(name, defaults[i])?;
    }
    let params = CollisionParams::from_slice(&values).or_else(usage)?;
    let steps = o.u64_or("steps", 1000)?;
    let mut lab = CollisionLab::new(params).or_else(usage)?;
    lab.step(steps);
    let state = lab.state();
    let params_json: serde_json::Map<String, Value> = CollisionParams::NAMES
        .iter()
        .zip(values)
        .map(|(n, v)| (n.to_string(), json!(v)))
        .collect();
    let value = json!({
        "command": "collisions",
        "params": params_json,
        "steps": steps,
        "t": lab.t(),
        "state_layout": "p (15: x,y,z per lane), v (15), E (5), t, tunnel_count_discrete, tunnel_count_swept",
        "state": state,
        "state_bits": bits(&state),
        "trace_hash": format!("{:016x}", lab.trace_hash()),
        "broken": (0..LANES).map(|l| broken_json(lab.broken(l))).collect::<Vec<_>>(),
        "tunnel_count_discrete": lab.tunnel_count_discrete(),
        "tunnel_count_swept": lab.tunnel_count_swept(),
        "max_rebound": (0..3).map(|l| lab.max_rebound(l)).collect::<Vec<_>>(),
        "last_rebound": (0..3).map(|l| lab.last_rebound(l)).collect::<Vec<_>>(),
        "contacts": (0..3).map(|l| lab.contacts(l)).collect::<Vec<_>>(),
    });
    emit(&value, o.out())
}

/// `pantin collisions bench`: the lab's step rate.
pub fn cmd_bench(args: &[String]) -> CliResult<()> {
    let o = Opts::parse(args, &["steps", "seconds"], "collisions bench")?;
    let seconds = o.f64_or("seconds", 2.0)?;
    if seconds <= 0.0 {
        return usage(format!("--seconds must be > 0, got {seconds}"));
    }
    let exact_steps = match o.values.get("steps") {
        Some(_) => Some(o.u64_or("steps", 0)?),
        None => None,
    };
    let mut lab = CollisionLab::new(CollisionParams::default()).or_else(usage)?;
    let (steps, elapsed) = bench_loop(exact_steps, seconds, |n| {
        lab.reset();
        lab.step(n);
        black_box(lab.trace_hash());
    });
    crate::common::cli::emit_bench("collisions", steps, elapsed, lab.trace_hash())
}
