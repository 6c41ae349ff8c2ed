//! `pantin integrators ...`: the integrators lab headless (native only; `bin/pantin.rs`
//! only dispatches): a run of the five methods, the stability sweep on the GPU or its CPU
//! twin, and the step benchmark.

use std::hint::black_box;
use std::time::Instant;

use serde_json::{json, Value};

use super::{energy, stability_limit, IntegratorLab, Method, System, RUNAWAY_FACTOR};
use crate::common::cli::{
    bench_loop, bits, broken_json, emit, run_error, usage, usage_error, CliResult, Opts,
};

/// Help text of the subcommand (included in `pantin help`).
pub const HELP: &str = "\
  pantin integrators [run] [--system spring|pendulum] [--k K] [--m M] [--c C] [--g G] [--l L]
                     [--x0 X0] [--v0 V0] [--dt DT] [--steps N] [--out FILE]
      Runs the five integrators side by side for N steps (default 1000) and prints (or
      writes to FILE) JSON: state, state_bits (f64 bits, 16 hex digits each), trace_hash,
      broken, steps, energy drifts, analytic solution.
      Defaults: spring, k 1 N/m, m 1 kg, c 0, g 9.81 m/s², l 1 m, x0 1, v0 0, dt 0.01 s.

  pantin integrators sweep [--system spring|pendulum] [--method NAME|all] [--k --m --c --g --l]
                           [--x0 X0] [--v0 V0] [--n N] [--dt-max DT] [--steps S] [--backend gpu|cpu]
                           [--out FILE]
      Stability sweep in f32: N oscillators (default 1024) with dt = DT·(i+1)/N (default
      DT = 3.5/ω) take S steps each (default 1000) on the GPU (sweep.wgsl through wgpu) or
      its CPU twin; reports end states, energy ratios E/E0 and the measured dt limit (largest
      dt below which every run ends with E/E0 <= 100) beside the analytic one.
      Methods: explicit_euler, symplectic_euler, verlet, rk2_midpoint, rk4.

  pantin integrators bench [--steps N] [--seconds S]
      Steps the lab (spring, dt 1e-3, all five methods) after a 0.5 s warm-up, for about S
      seconds (default 2) or exactly N steps, and prints JSON {\"name\", \"steps_per_s\",
      \"ns_per_step\", ...}. One step = one lab step. (`pantin sweep` and `pantin bench
      integrators` are the old spellings and still work.)
";

/// Runs `pantin integrators <args>`; errors are (exit code, message).
pub fn run(args: &[String]) -> CliResult<()> {
    match args.first().map(String::as_str) {
        Some("sweep") => cmd_sweep(&args[1..]),
        Some("bench") => cmd_bench(&args[1..]),
        Some("run") => cmd_integrators(&args[1..]),
        _ => cmd_integrators(args),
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

/// `pantin integrators [run]`: the five methods side by side.
pub fn cmd_integrators(args: &[String]) -> CliResult<()> {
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

/// `pantin integrators bench`: the lab's step rate.
pub fn cmd_bench(args: &[String]) -> CliResult<()> {
    let o = Opts::parse(args, &["steps", "seconds"], "integrators bench")?;
    let seconds = o.f64_or("seconds", 2.0)?;
    if seconds <= 0.0 {
        return usage(format!("--seconds must be > 0, got {seconds}"));
    }
    let exact_steps = match o.values.get("steps") {
        Some(_) => Some(o.u64_or("steps", 0)?),
        None => None,
    };
    let system = System::Spring {
        k: 1.0,
        m: 1.0,
        c: 0.0,
    };
    let mut lab = IntegratorLab::new(system, 1.0, 0.0, 1e-3).or_else(usage)?;
    let (steps, elapsed) = bench_loop(exact_steps, seconds, |n| {
        lab.reset();
        lab.step(n);
        black_box(lab.trace_hash());
    });
    crate::common::cli::emit_bench("integrators", steps, elapsed, lab.trace_hash())
}

/// `pantin integrators sweep`: the stability sweep.
pub fn cmd_sweep(args: &[String]) -> CliResult<()> {
    use super::sweep::{self, SweepParams};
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
    let e0 = energy(&system, x0, v0);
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
                super::gpu::run_sweep(&p, &dt, &nsteps, &mut x, &mut v).map_err(run_error)?;
            adapter = json!(info.adapter);
            info.seconds
        } else {
            sweep::sweep_cpu(&p, &dt, &nsteps, &mut x, &mut v).map_err(usage_error)?;
            t0.elapsed().as_secs_f64()
        };
        let ratio: Vec<f64> = (0..n_us)
            .map(|i| {
                let e = energy(&system, f64::from(x[i]), f64::from(v[i]));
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
            "analytic_dt_limit": stability_limit(method, &system),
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
