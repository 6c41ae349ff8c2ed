//! `pantin`: the native command line of Pantin's core. Runs a lab headless and writes JSON
//! (for the validation scripts, the WASM-vs-native determinism test and the benchmarks).
//!
//! Exit codes: 0 success, 1 run-time failure (file, GPU), 2 bad usage (unknown command or
//! option, bad number, parameter out of range).

use std::collections::BTreeMap;
use std::hint::black_box;
use std::process::ExitCode;
use std::time::Instant;

use pantin_core::cli::{self as cli, run_error, usage, usage_error, CliResult, USAGE};
use pantin_core::collisions::{CollisionLab, CollisionParams, LANES};
use pantin_core::integrators::{IntegratorLab, Method, System, RUNAWAY_FACTOR};
use serde_json::{json, Value};

const HELP: &str = "\
pantin — Pantin's simulation core, headless

USAGE:
  pantin integrators [--system spring|pendulum] [--k K] [--m M] [--c C] [--g G] [--l L]
                     [--x0 X0] [--v0 V0] [--dt DT] [--steps N] [--out FILE]
      Runs the five integrators side by side for N steps (default 1000) and prints (or
      writes to FILE) JSON: state, state_bits (f64 bits, 16 hex digits each), trace_hash,
      broken, steps, energy drifts, analytic solution.
      Defaults: spring, k 1 N/m, m 1 kg, c 0, g 9.81 m/s², l 1 m, x0 1, v0 0, dt 0.01 s.

  pantin collisions [--g G] [--dt DT] [--r R] [--k-pen K] [--c-pen C] [--friction MU]
                    [--h0 H] [--mass M] [--radius RAD] [--wall-x X] [--wall-w W] [--wall-u U]
                    [--steps N] [--out FILE]
      Runs the five-lane collision scene for N steps (default 1000); JSON as above plus
      tunnel counts and rebound heights. Defaults: g 9.81, dt 1/240, r 0.8, k-pen 1e4,
      c-pen 0, friction 0, h0 2, mass 1, radius 0.1, wall-x 1, wall-w 0.05, wall-u 30.

  pantin bench integrators|collisions [--steps N] [--seconds S]
      Steps a lab (integrators: spring, dt 1e-3, all five methods) after a 0.5 s warm-up,
      for about S seconds (default 2) or exactly N steps, and prints JSON
      {\"name\", \"steps_per_s\", \"ns_per_step\", ...}. One step = one lab step.

  pantin sweep [--system spring|pendulum] [--method NAME|all] [--k --m --c --g --l]
               [--x0 X0] [--v0 V0] [--n N] [--dt-max DT] [--steps S] [--backend gpu|cpu]
               [--out FILE]
      Stability sweep in f32: N oscillators (default 1024) with dt = DT·(i+1)/N (default
      DT = 3.5/ω) take S steps each (default 1000) on the GPU (sweep.wgsl through wgpu) or
      its CPU twin; reports end states, energy ratios E/E0 and the measured dt limit (largest
      dt below which every run ends with E/E0 <= 100) beside the analytic one.
      Methods: explicit_euler, symplectic_euler, verlet, rk2_midpoint, rk4.

  pantin help
      This text.

Options take a value as `--name VALUE` or `--name=VALUE`.
";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err((USAGE, msg)) => {
            eprintln!("pantin: error: {msg}\nRun `pantin help` for usage.");
            ExitCode::from(USAGE)
        }
        Err((code, msg)) => {
            eprintln!("pantin: error: {msg}");
            ExitCode::from(code)
        }
    }
}

fn run(args: &[String]) -> CliResult<()> {
    let Some(cmd) = args.first() else {
        return usage("missing command (integrators, collisions, bench, sweep, mocap, help)");
    };
    let rest = &args[1..];
    match cmd.as_str() {
        "help" | "--help" | "-h" => {
            print!("{HELP}\n{}\n{}", pantin_core::skeleton::cli::HELP, pantin_core::water::cli::HELP);
            print!("\n{}", pantin_core::cloth::cli::HELP);
            print!("\n{}", pantin_core::ragdoll::cli::HELP);
            print!("\n{}", pantin_core::control::cli::HELP);
            Ok(())
        }
        "integrators" => cmd_integrators(rest),
        "collisions" => cmd_collisions(rest),
        "bench" => cmd_bench(rest),
        "sweep" => cmd_sweep(rest),
        "cloth" => pantin_core::cloth::cli::run(rest),
        "water" => pantin_core::water::cli::run(rest),
        "pd" => pantin_core::control::cli::run(rest),
        "ragdoll" => pantin_core::ragdoll::cli::run(rest),
        "mocap" => pantin_core::skeleton::cli::run(rest),
        other => usage(format!(
            "unknown command '{other}' (expected integrators, collisions, bench, sweep, mocap or help)"
        )),
    }
}

/// Parsed `--name value` options, checked against the names a command accepts.
struct Opts {
    values: BTreeMap<String, String>,
}

impl Opts {
    fn parse(args: &[String], allowed: &[&str], command: &str) -> CliResult<Opts> {
        Ok(Opts {
            values: cli::options(args, allowed, command)?.into_map(),
        })
    }

    fn str_or<'a>(&'a self, name: &str, default: &'a str) -> &'a str {
        self.values.get(name).map(String::as_str).unwrap_or(default)
    }

    fn f64_or(&self, name: &str, default: f64) -> CliResult<f64> {
        match self.values.get(name) {
            None => Ok(default),
            Some(s) => match s.trim().parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                _ => usage(format!("--{name} expects a finite number, got '{s}'")),
            },
        }
    }

    fn u64_or(&self, name: &str, default: u64) -> CliResult<u64> {
        match self.values.get(name) {
            None => Ok(default),
            Some(s) => s
                .trim()
                .parse::<u64>()
                .or_else(|_| usage(format!("--{name} expects a whole number >= 0, got '{s}'"))),
        }
    }

    fn out(&self) -> Option<&str> {
        self.values.get("out").map(String::as_str)
    }
}

/// Prints `value` as pretty JSON, or writes it to `out`.
fn emit(value: &Value, out: Option<&str>) -> CliResult<()> {
    let text = serde_json::to_string_pretty(value)
        .map_err(|e| run_error(format!("cannot serialise JSON: {e}")))?;
    match out {
        None => {
            println!("{text}");
            Ok(())
        }
        Some(path) => std::fs::write(path, text + "\n")
            .map_err(|e| run_error(format!("cannot write {path}: {e}"))),
    }
}

fn bits(state: &[f64]) -> Vec<String> {
    state
        .iter()
        .map(|x| format!("{:016x}", x.to_bits()))
        .collect()
}

fn broken_json(b: Option<(f64, u64)>) -> Value {
    match b {
        Some((t, step)) => json!({ "t": t, "step": step }),
        None => Value::Null,
    }
}

const SYSTEM_OPTS: [&str; 8] = ["system", "k", "m", "c", "g", "l", "x0", "v0"];

/// System and initial state from the options (defaults: unit spring, x0 = 1, v0 = 0).
fn system_from(o: &Opts) -> CliResult<(System, f64, f64)> {
    let (k, m, c) = (
        o.f64_or("k", 1.0)?,
        o.f64_or("m", 1.0)?,
        o.f64_or("c", 0.0)?,
    );
    let (g, l) = (o.f64_or("g", 9.81)?, o.f64_or("l", 1.0)?);
    let system = match o.str_or("system", "spring") {
        "spring" => System::Spring { k, m, c },
        "pendulum" => System::Pendulum { g, l, m, c },
        other => {
            return usage(format!(
                "--system must be spring or pendulum, got '{other}'"
            ))
        }
    };
    system.validate().or_else(usage)?;
    Ok((system, o.f64_or("x0", 1.0)?, o.f64_or("v0", 0.0)?))
}

fn cmd_integrators(args: &[String]) -> CliResult<()> {
    let mut allowed = SYSTEM_OPTS.to_vec();
    allowed.extend(["dt", "steps", "out"]);
    let o = Opts::parse(args, &allowed, "integrators")?;
    let (system, x0, v0) = system_from(&o)?;
    let dt = o.f64_or("dt", 0.01)?;
    let steps = o.u64_or("steps", 1000)?;
    let mut lab = IntegratorLab::new(system, x0, v0, dt).or_else(usage)?;
    lab.step(steps);
    let state = lab.state();
    let methods: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
    let value = json!({
        "command": "integrators",
        "system": system.name(),
        "params": system_params_json(&system),
        "x0": x0,
        "v0": v0,
        "dt": dt,
        "steps": steps,
        "t": lab.t(),
        "methods": methods,
        "state_layout": "x_0..x_4, v_0..v_4, E_0..E_4, t, E0_initial",
        "state": state,
        "state_bits": bits(&state),
        "trace_hash": format!("{:016x}", lab.trace_hash()),
        "broken": Method::ALL.iter().map(|&m| broken_json(lab.broken(m))).collect::<Vec<_>>(),
        "energy_drift": Method::ALL.iter().map(|&m| lab.energy_drift(m)).collect::<Vec<_>>(),
        "max_energy_drift": Method::ALL.iter().map(|&m| lab.max_energy_drift(m)).collect::<Vec<_>>(),
        "stability_limit": Method::ALL.iter().map(|&m| lab.stability_limit(m)).collect::<Vec<_>>(),
        "analytic": lab.analytic_now().map(|(x, v)| vec![x, v]),
    });
    emit(&value, o.out())
}

fn system_params_json(s: &System) -> Value {
    match *s {
        System::Spring { k, m, c } => json!({ "k": k, "m": m, "c": c }),
        System::Pendulum { g, l, m, c } => json!({ "g": g, "l": l, "m": m, "c": c }),
    }
}

/// CLI spelling of each [`CollisionParams`] field, in [`CollisionParams::NAMES`] order.
const COLLISION_OPTS: [&str; 12] = [
    "g", "dt", "r", "k-pen", "c-pen", "friction", "h0", "mass", "radius", "wall-x", "wall-w",
    "wall-u",
];

fn cmd_collisions(args: &[String]) -> CliResult<()> {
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

/// Steps per timed batch; the lab is reset between batches so that no method breaks
/// (explicit Euler reaches 100 E0 after ≈ 4.6 million steps at ω dt = 1e-3).
const BENCH_BATCH: u64 = 100_000;

fn cmd_bench(args: &[String]) -> CliResult<()> {
    let Some(name) = args.first() else {
        return usage("bench needs a target: integrators or collisions");
    };
    let o = Opts::parse(&args[1..], &["steps", "seconds"], "bench")?;
    let seconds = o.f64_or("seconds", 2.0)?;
    if seconds <= 0.0 {
        return usage(format!("--seconds must be > 0, got {seconds}"));
    }
    let exact_steps = match o.values.get("steps") {
        Some(_) => Some(o.u64_or("steps", 0)?),
        None => None,
    };
    let (steps, elapsed, hash) = match name.as_str() {
        "integrators" => {
            let system = System::Spring {
                k: 1.0,
                m: 1.0,
                c: 0.0,
            };
            let mut lab = IntegratorLab::new(system, 1.0, 0.0, 1e-3).or_else(usage)?;
            let r = bench_loop(exact_steps, seconds, |n| {
                lab.reset();
                lab.step(n);
                black_box(lab.trace_hash());
            });
            (r.0, r.1, lab.trace_hash())
        }
        "collisions" => {
            let mut lab = CollisionLab::new(CollisionParams::default()).or_else(usage)?;
            let r = bench_loop(exact_steps, seconds, |n| {
                lab.reset();
                lab.step(n);
                black_box(lab.trace_hash());
            });
            (r.0, r.1, lab.trace_hash())
        }
        other => {
            return usage(format!(
                "unknown bench target '{other}' (integrators, collisions)"
            ))
        }
    };
    let steps_per_s = steps as f64 / elapsed;
    let value = json!({
        "name": name,
        "steps": steps,
        "seconds": elapsed,
        "steps_per_s": steps_per_s,
        "ns_per_step": 1e9 / steps_per_s,
        "trace_hash": format!("{hash:016x}"),
        "build": if cfg!(debug_assertions) { "debug" } else { "release" },
    });
    emit(&value, None)
}

/// Runs `batch(n)` for a 0.5 s warm-up, then for `seconds` (or exactly `exact_steps` steps);
/// returns (steps timed, seconds).
fn bench_loop(exact_steps: Option<u64>, seconds: f64, mut batch: impl FnMut(u64)) -> (u64, f64) {
    let warm = Instant::now();
    while warm.elapsed().as_secs_f64() < 0.5 {
        batch(BENCH_BATCH / 10);
    }
    let start = Instant::now();
    let mut done = 0u64;
    match exact_steps {
        Some(total) => {
            while done < total {
                let n = BENCH_BATCH.min(total - done);
                batch(n);
                done += n;
            }
        }
        None => {
            while start.elapsed().as_secs_f64() < seconds {
                batch(BENCH_BATCH);
                done += BENCH_BATCH;
            }
        }
    }
    (done, start.elapsed().as_secs_f64().max(1e-9))
}

fn cmd_sweep(args: &[String]) -> CliResult<()> {
    use pantin_core::sweep::{self, SweepParams};
    let mut allowed = SYSTEM_OPTS.to_vec();
    allowed.extend(["method", "n", "dt-max", "steps", "backend", "out"]);
    let o = Opts::parse(args, &allowed, "sweep")?;
    let (system, x0, v0) = system_from(&o)?;
    let methods: Vec<Method> = match o.str_or("method", "all") {
        "all" => Method::ALL.to_vec(),
        name => vec![Method::from_name(name).ok_or_else(|| {
            usage_error(format!(
                "--method must be all or one of {}, got '{name}'",
                Method::ALL.map(|m| m.name()).join(", ")
            ))
        })?],
    };
    let n = o.u64_or("n", 1024)?;
    if n == 0 || n > 1 << 22 {
        return usage(format!("--n must be in 1..=4194304, got {n}"));
    }
    let w = system.omega();
    let dt_max = o.f64_or("dt-max", 3.5 / w)?;
    if dt_max <= 0.0 {
        return usage(format!("--dt-max must be > 0, got {dt_max}"));
    }
    let steps = o.u64_or("steps", 1000)?;
    if steps > u64::from(sweep::MAX_STEPS) {
        return usage(format!(
            "--steps must be at most {}, got {steps}",
            sweep::MAX_STEPS
        ));
    }
    let backend = o.str_or("backend", "gpu");
    if backend != "gpu" && backend != "cpu" {
        return usage(format!("--backend must be gpu or cpu, got '{backend}'"));
    }
    let (sys_code, k_over_m, g_over_l) = match system {
        System::Spring { k, m, .. } => (sweep::system::SPRING, k / m, 0.0),
        System::Pendulum { g, l, .. } => (sweep::system::PENDULUM, 0.0, g / l),
    };
    let c_over_m = system.damping_rate();
    let n_us = n as usize;
    let dt: Vec<f32> = (0..n_us)
        .map(|i| (dt_max * (i as f64 + 1.0) / n as f64) as f32)
        .collect();
    let nsteps = vec![steps as u32; n_us];
    let e0 = pantin_core::integrators::energy(&system, x0, v0);
    let mut results = Vec::new();
    let mut adapter = Value::Null;
    for method in methods {
        let p = SweepParams::new(
            n as u32,
            method as u32,
            sys_code,
            k_over_m as f32,
            c_over_m as f32,
            g_over_l as f32,
        );
        let mut x = vec![x0 as f32; n_us];
        let mut v = vec![v0 as f32; n_us];
        let t0 = Instant::now();
        let seconds = if backend == "gpu" {
            let info =
                pantin_core::gpu::run_sweep(&p, &dt, &nsteps, &mut x, &mut v).map_err(run_error)?;
            adapter = json!(info.adapter);
            info.seconds
        } else {
            sweep::sweep_cpu(&p, &dt, &nsteps, &mut x, &mut v).map_err(usage_error)?;
            t0.elapsed().as_secs_f64()
        };
        let ratio: Vec<f64> = (0..n_us)
            .map(|i| {
                let e = pantin_core::integrators::energy(&system, f64::from(x[i]), f64::from(v[i]));
                if e0 > 0.0 {
                    e / e0
                } else {
                    e
                }
            })
            .collect();
        // measured limit: the largest dt below which every run kept E/E0 ≤ 100 (the lab's
        // runaway rule)
        let first_bad = ratio.iter().position(|r| r.is_nan() || *r > RUNAWAY_FACTOR);
        let measured = match first_bad {
            Some(0) => 0.0,
            Some(i) => f64::from(dt[i - 1]),
            None => f64::from(dt[n_us - 1]),
        };
        results.push(json!({
            "method": method.name(),
            "seconds": seconds,
            "x": x,
            "v": v,
            "energy_ratio": ratio,
            "measured_dt_limit": measured,
            "analytic_dt_limit": pantin_core::integrators::stability_limit(method, &system),
        }));
    }
    let value = json!({
        "command": "sweep",
        "backend": backend,
        "adapter": adapter,
        "system": system.name(),
        "params": system_params_json(&system),
        "omega": w,
        "x0": x0,
        "v0": v0,
        "steps": steps,
        "dt": dt,
        "criterion": "measured_dt_limit = largest dt of the sweep below which every run ends with E/E0 <= 100",
        "results": results,
    });
    emit(&value, o.out())
}
