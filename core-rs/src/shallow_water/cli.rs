//! `pantin shallow_water`: runs a scenario file through the WGSL solver on the native wgpu adapter and
//! writes the fields at its checkpoints (same layout as `python -m validation shallow_water`), or
//! times the solver (`--bench`), or prints an analytic solution (`analytic`, no GPU).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde_json::json;

use super::analytic::Solution;
use super::npy;
use super::runner::{stat, WaterGpu};
use super::scenario::{scheme_code, shape_of, Fields, Scenario, FIELD_NAMES};
use super::{BOUNDARIES, SCHEMES};
use crate::common::cli::{
    emit, options, options_with_flags, run_error, usage, usage_error, CliResult,
};
use crate::common::gpu::GpuContext;

/// Help text of the subcommand (printed by `pantin help`).
pub const HELP: &str = "\
  pantin shallow_water --scenario FILE [--steps N] [--checkpoints A,B,..]
                       [--scheme slides|volume|momentum] [--boundary walls|open] [--auto-dt true|false] [--out DIR]
      Runs a scenario (README \"Scenario files\") through web/src/demos/shallow_water/*.wgsl on
      the wgpu adapter; writes DIR/step_<n>/{eta,g,v1,v2}.npy at each checkpoint and
      DIR/result.json; prints the summary JSON. Defaults: the file's steps, checkpoints, scheme,
      boundary. The old names `course` (slides) and `conservative` (volume) are still accepted.
  pantin shallow_water --bench [--n N] [--scheme S] [--seconds T]
      Times N×N (default 256) drop-in-a-pool steps and a copy kernel on the same adapter; prints
      steps/s, Mcell-steps/s, bytes/cell/step and the fraction of copy bandwidth.
  pantin shallow_water analytic --case stoker|ritter|thacker [--set k=v,...] [--t T] [--n N]
                       [--length L] [--out FILE]
      An analytic 1D solution (core-rs/src/shallow_water/analytic.rs, what the page draws) at
      the N (default 200) cell centres (i + 1/2)·L/N of a box of length L (default 8 m) at time
      T (default 0 s). Parameters (defaults: the page's dam_break, dry_dam_break, bowl): stoker
      hl, hr, x0; ritter hl, x0; thacker h0, a, eta, xc; each also g. Prints JSON {case,
      params, t, length, x, depth, valid_until}: valid_until (s) is when the solution stops
      being the walled box's (a wave reaches a wall), null if never. No GPU needed.
";

type R<T> = CliResult<T>;

fn parse_opts(args: &[String]) -> R<BTreeMap<String, String>> {
    const ALLOWED: [&str; 10] = [
        "scenario",
        "steps",
        "checkpoints",
        "scheme",
        "boundary",
        "auto-dt",
        "out",
        "bench",
        "n",
        "seconds",
    ];
    Ok(options_with_flags(args, &ALLOWED, &["bench"], "water")?.into_map())
}

fn num<T: std::str::FromStr>(o: &BTreeMap<String, String>, k: &str, d: T) -> R<T> {
    match o.get(k) {
        None => Ok(d),
        Some(s) => s
            .parse()
            .or_else(|_| usage(format!("--{k}: '{s}' is not a valid number"))),
    }
}

/// Entry point: `args` are the words after `pantin shallow_water`.
pub fn run(args: &[String]) -> R<()> {
    if args.first().is_some_and(|a| a == "analytic") {
        return analytic(&args[1..]);
    }
    let o = parse_opts(args)?;
    let ctx = GpuContext::new().map_err(run_error)?;
    if o.contains_key("bench") {
        return bench(&ctx, &o);
    }
    let Some(path) = o.get("scenario") else {
        return usage("water: --scenario FILE is required (or --bench)");
    };
    let mut s = Scenario::load(Path::new(path)).map_err(run_error)?;
    if let Some(sc) = o.get("scheme") {
        s.scheme = scheme_code(sc).map_err(usage_error)?;
    }
    if let Some(b) = o.get("boundary") {
        s.boundary = match b.as_str() {
            "walls" => 0,
            "open" => 1,
            _ => return usage(format!("--boundary: '{b}' must be walls or open")),
        };
    }
    if let Some(a) = o.get("auto-dt") {
        s.auto_dt = match a.as_str() {
            "true" | "1" => true,
            "false" | "0" => false,
            _ => return usage(format!("--auto-dt: '{a}' must be true or false")),
        };
    }
    if o.contains_key("steps") {
        s.steps = num(&o, "steps", s.steps)?;
        s.checkpoints = vec![s.steps];
    }
    if let Some(c) = o.get("checkpoints") {
        let mut v = c
            .split(',')
            .map(|x| x.trim().parse::<u64>())
            .collect::<Result<Vec<_>, _>>()
            .or_else(|_| usage(format!("--checkpoints: '{c}' is not a list of step counts")))?;
        v.sort_unstable();
        v.dedup();
        s.checkpoints = v;
    }
    let out = o.get("out").map(PathBuf::from);
    let mut w = WaterGpu::new(&ctx, &s).map_err(run_error)?;
    let mut cps = Vec::new();
    let mut seconds = 0.0;
    for &n in &s.checkpoints {
        seconds += w.step(n.saturating_sub(w.steps)).map_err(run_error)?;
        let f = w.read().map_err(run_error)?;
        let st = w.stats().map_err(run_error)?;
        let dir = format!("step_{n}");
        if let Some(out) = &out {
            write_fields(&out.join(&dir), &f, s.nx, s.ny).map_err(run_error)?;
        }
        cps.push(json!({
            "step": n, "time": w.time, "volume": f.volume(s.dx as f64), "dir": dir,
            "vmax": st[stat::VMAX], "hmax": st[stat::HMAX], "hmin": st[stat::HMIN],
            "cfl": st[stat::CFL], "non_finite": st[stat::NON_FINITE],
        }));
    }
    let summary = json!({
        "runner": "native wgpu",
        "adapter": ctx.adapter_info(),
        "scenario": path,
        "nx": s.nx, "ny": s.ny, "dx": s.dx, "dt": s.dt, "auto_dt": s.auto_dt,
        "scheme": SCHEMES[s.scheme as usize],
        "boundary": BOUNDARIES[s.boundary as usize],
        "initial_volume": s.fields.volume(s.dx as f64),
        "gpu_seconds": seconds,
        "checkpoints": cps,
    });
    if let Some(out) = &out {
        std::fs::create_dir_all(out).map_err(|e| run_error(format!("{}: {e}", out.display())))?;
        let p = out.join("result.json");
        let text = serde_json::to_string_pretty(&summary).unwrap_or_default() + "\n";
        std::fs::write(&p, text).map_err(|e| run_error(format!("{}: {e}", p.display())))?;
    }
    println!(
        "{}",
        serde_json::to_string_pretty(&summary).unwrap_or_default()
    );
    Ok(())
}

/// `pantin shallow_water analytic ...` (see [`HELP`]).
fn analytic(args: &[String]) -> R<()> {
    let allowed = ["case", "set", "t", "n", "length", "out"];
    let o = options(args, &allowed, "shallow_water analytic")?;
    let Some(case) = o.get("case") else {
        return usage("shallow_water analytic: --case stoker|ritter|thacker is required");
    };
    let mut params = Vec::new();
    for item in o.get("set").unwrap_or("").split(',').map(str::trim) {
        if item.is_empty() {
            continue;
        }
        let Some((k, v)) = item.split_once('=') else {
            return usage(format!("--set: '{item}' is not name=value"));
        };
        let x: f64 = v
            .trim()
            .parse()
            .or_else(|_| usage(format!("--set: {k}: '{v}' is not a number")))?;
        params.push((k.trim(), x));
    }
    let sol = Solution::new(case, &params).map_err(usage_error)?;
    let t: f64 = o.num("t", 0.0)?;
    let n: usize = o.num("n", 200)?;
    let length: f64 = o.num("length", 8.0)?;
    if !(1..=10_000_000).contains(&n) {
        return usage(format!("--n: {n} must be in 1..=10000000"));
    }
    let valid = sol.valid_until(length).map_err(usage_error)?;
    let dx = length / n as f64;
    let xs: Vec<f64> = (0..n).map(|i| (i as f64 + 0.5) * dx).collect();
    let depth = sol.profile(&xs, t).map_err(usage_error)?;
    let named: serde_json::Map<String, serde_json::Value> = sol
        .params()
        .into_iter()
        .map(|(k, v)| (k.to_string(), json!(v)))
        .collect();
    let value = json!({
        "case": sol.case(),
        "params": named,
        "t": t,
        "length": length,
        "x": xs,
        "depth": depth,
        "valid_until": if valid.is_finite() { json!(valid) } else { serde_json::Value::Null },
    });
    emit(&value, o.get("out"))
}

/// Writes eta, g, v1, v2 as .npy files into `dir` (created).
pub fn write_fields(dir: &Path, f: &Fields, nx: usize, ny: usize) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for name in FIELD_NAMES {
        let shape = shape_of(name, nx, ny);
        npy::write(&dir.join(format!("{name}.npy")), &shape, f.get(name))?;
    }
    Ok(())
}

/// A pool of depth 1 m with a Gaussian drop of 0.1 m in the middle, n × n cells of 1/n·8 m.
pub fn drop_in_pool(n: usize, scheme: u32) -> Scenario {
    let dx = 8.0 / n as f32;
    let mut f = Fields::zeros(n, n);
    for j in 0..n {
        for i in 0..n {
            let x = (i as f32 + 0.5) * dx - 4.0;
            let y = (j as f32 + 0.5) * dx - 4.0;
            f.eta[j * n + i] = 1.0 + 0.1 * (-(x * x + y * y) / 0.3).exp();
        }
    }
    Scenario::with_fields(n, n, dx, 0.2 * dx / (9.81_f32 * 1.1).sqrt(), scheme, f)
}

fn bench(ctx: &GpuContext, o: &BTreeMap<String, String>) -> R<()> {
    let n: usize = num(o, "n", 256)?;
    let secs: f64 = num(o, "seconds", 2.0)?;
    if !(8..=4096).contains(&n) {
        return usage(format!("--n: {n} must be in 8..4096"));
    }
    let scheme =
        scheme_code(o.get("scheme").map_or("slides", String::as_str)).map_err(usage_error)?;
    let s = drop_in_pool(n, scheme);
    let mut w = WaterGpu::new(ctx, &s).map_err(run_error)?;
    w.step(4).map_err(run_error)?; // warm-up
    let mut batch = 1u64;
    let mut t = 0.0;
    while t < 0.2 * secs && batch < 1 << 16 {
        batch *= 2;
        t = w.step(batch).map_err(run_error)?;
    }
    let (mut steps, mut total) = (0u64, 0.0);
    while total < secs {
        total += w.step(batch).map_err(run_error)?;
        steps += batch;
    }
    let bytes = WaterGpu::bytes_per_cell_step(scheme, false);
    let cells = (n * n) as f64;
    let copy = ctx
        .copy_bandwidth((cells * bytes / 2.0) as u64, 5)
        .map_err(run_error)?;
    let steps_per_s = steps as f64 / total;
    let value = json!({
        "runner": "native wgpu",
        "adapter": ctx.adapter_info(),
        "n": n, "scheme": SCHEMES[scheme as usize],
        "steps": steps, "seconds": total,
        "steps_per_s": steps_per_s,
        "mcell_steps_per_s": steps_per_s * cells / 1e6,
        "bytes_per_cell_step": bytes,
        "bandwidth_bytes_per_s": steps_per_s * cells * bytes,
        "copy_bandwidth_bytes_per_s": copy,
        "fraction_of_copy": steps_per_s * cells * bytes / copy,
        "finite": w.stats().map_err(run_error)?[stat::NON_FINITE] == 0.0,
    });
    println!(
        "{}",
        serde_json::to_string_pretty(&value).unwrap_or_default()
    );
    Ok(())
}
