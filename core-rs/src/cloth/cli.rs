//! `pantin cloth ...`: the cloth chapter's native command line (the validation scripts, the
//! WASM-vs-native test and the benchmark call it).
//!
//! ```text
//! pantin cloth step  [--state FILE.json | --params JSON] [--solver NAME] [--steps N] [--out FILE]
//! pantin cloth bench [--params JSON] [--solver NAME] [--n N] [--steps S] [--seconds T]
//! ```
//!
//! A state file is JSON: `{"params": {name: value, ...}, "x": [...], "v": [...]}`; `x` and
//! `v` (flat xyz, m and m/s) are optional (default: the start pose at rest). `step` writes
//! the state after N steps (default 1) with the spring forces of slide 8 at the *input* state,
//! the links, the metrics and the trace hash.

use std::time::Instant;

use serde_json::{json, Map, Value};

use super::{spring_forces, Cloth, ClothParams, Solver, PARAM_NAMES};
use crate::common::cli::{options, usage, CliError, Options};

/// Usage text of `pantin cloth`.
pub const HELP: &str = "\
  pantin cloth step [--state FILE.json | --params JSON] [--solver NAME] [--steps N] [--out FILE]
      Reads a cloth state (JSON {\"params\": {...}, \"x\": [...], \"v\": [...]}; x, v optional),
      runs N steps (default 1) of the solver (pbd, xpbd, mass_spring_<integrator>) and writes
      JSON: x, v after the steps, forces (slide 8 spring forces at the input state, N), links,
      energy, max_stretch, constraint_error, exploded, trace_hash.

  pantin cloth bench [--params JSON] [--solver NAME] [--n N] [--steps S] [--seconds T]
      Times steps of an N×N cloth (default: N from --params, else 64; xpbd, 10 iterations) after a 0.3 s warm-up:
      JSON {\"name\", \"n\", \"ms_per_step\", ...}.
";

/// A failure of `pantin cloth`: (exit code, message); 2 = bad usage, 1 = run-time failure.
pub type CliFailure = CliError;

/// The options of one cloth command (the shared parser, `crate::common::cli`), with the cloth's
/// number rule.
struct Opts(Options);

impl Opts {
    fn parse(args: &[String], allowed: &[&str]) -> Result<Opts, CliFailure> {
        options(args, allowed, "cloth").map(Opts)
    }
    fn str(&self, name: &str) -> Option<&str> {
        self.0.get(name)
    }
    fn num(&self, name: &str, default: f64) -> Result<f64, CliFailure> {
        match self.str(name) {
            None => Ok(default),
            Some(s) => match s.trim().parse::<f64>() {
                Ok(x) if x.is_finite() && x >= 0.0 => Ok(x),
                _ => usage(format!("--{name} expects a finite number >= 0, got '{s}'")),
            },
        }
    }
}

/// Applies `{name: value}` to `cloth`; booleans become 0/1, solver names are accepted.
fn apply_params(cloth: &mut Cloth, obj: &Map<String, Value>) -> Result<(), CliFailure> {
    // mesh parameters first (they reset the cloth), then the rest, in PARAM_NAMES order
    let mut names: Vec<&String> = obj.keys().collect();
    names.sort_by_key(|n| {
        (
            !ClothParams::rebuilds(n),
            PARAM_NAMES.iter().position(|p| p == n),
        )
    });
    for name in names {
        let v = &obj[name];
        let x = match v {
            Value::Number(n) => n.as_f64().unwrap_or(f64::NAN),
            Value::Bool(b) => f64::from(u8::from(*b)),
            Value::String(s) if name == "solver" => match Solver::from_name(s) {
                Some(s) => f64::from(s.code()),
                None => return usage(format!("unknown solver '{s}'")),
            },
            other => {
                return usage(format!(
                    "cloth parameter {name} must be a number, got {other}"
                ))
            }
        };
        cloth.set_param(name, x).or_else(usage)?;
    }
    Ok(())
}

fn floats(v: &Value, what: &str) -> Result<Vec<f32>, CliFailure> {
    let Some(a) = v.as_array() else {
        return usage(format!("{what} must be an array of numbers"));
    };
    a.iter()
        .map(|e| {
            e.as_f64()
                .map(|x| x as f32)
                .ok_or_else(|| (2, format!("{what} holds a non-number: {e}")))
        })
        .collect()
}

fn build(o: &Opts) -> Result<Cloth, CliFailure> {
    let doc: Value = match (o.str("state"), o.str("params")) {
        (Some(_), Some(_)) => return usage("give --state or --params, not both"),
        (Some(path), None) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| (1, format!("cannot read {path}: {e}")))?;
            serde_json::from_str(&text)
                .map_err(|e| (2, format!("{path} is not valid JSON: {e}")))?
        }
        (None, Some(p)) => {
            json!({ "params": serde_json::from_str::<Value>(p).map_err(|e| (2, format!("--params is not valid JSON: {e}")))? })
        }
        (None, None) => json!({}),
    };
    let mut cloth = Cloth::new(ClothParams::default()).or_else(usage)?;
    if let Some(p) = doc.get("params") {
        let Some(obj) = p.as_object() else {
            return usage("\"params\" must be an object");
        };
        apply_params(&mut cloth, obj)?;
    }
    if let Some(s) = o.str("solver") {
        let Some(solver) = Solver::from_name(s) else {
            return usage(format!(
                "unknown solver '{s}' (pbd, xpbd, mass_spring_<integrator>)"
            ));
        };
        cloth
            .set_param("solver", f64::from(solver.code()))
            .or_else(usage)?;
    }
    match (doc.get("x"), doc.get("v")) {
        (None, None) => {}
        (Some(x), v) => {
            let x = floats(x, "x")?;
            let v = match v {
                Some(v) => floats(v, "v")?,
                None => vec![0.0; x.len()],
            };
            cloth.set_state(&x, &v).or_else(usage)?;
        }
        (None, Some(_)) => return usage("\"v\" given without \"x\""),
    }
    Ok(cloth)
}

fn params_json(c: &Cloth) -> Value {
    let mut m = Map::new();
    for n in PARAM_NAMES {
        m.insert(n.to_string(), json!(c.param(n).unwrap_or(f64::NAN)));
    }
    Value::Object(m)
}

fn step(args: &[String]) -> Result<(), CliFailure> {
    let o = Opts::parse(args, &["state", "params", "solver", "steps", "out"])?;
    let steps = o.num("steps", 1.0)?;
    if steps.fract() != 0.0 || steps > 1e7 {
        return usage(format!(
            "--steps expects a whole number <= 1e7, got {steps}"
        ));
    }
    let mut cloth = build(&o)?;
    cloth.set_trace(true);
    let p = *cloth.params();
    let mut f = vec![0.0f32; cloth.positions().len()];
    spring_forces(
        cloth.links(),
        [p.k, p.k, p.k * p.bending],
        [p.nu, p.nu, p.nu * p.bending],
        cloth.positions(),
        cloth.velocities(),
        &mut f,
    );
    let taken = cloth.step(steps as u64);
    let l = cloth.links();
    let value = json!({
        "solver": p.solver.name(),
        "params": params_json(&cloth),
        "steps": taken,
        "t": cloth.t(),
        "x": cloth.positions(),
        "v": cloth.velocities(),
        "forces": f,
        "links": { "i": l.i, "j": l.j, "rest": l.rest, "kind": l.kind },
        "particle_mass": cloth.particle_mass(),
        "energy": cloth.energy(),
        "max_stretch": cloth.max_stretch(),
        "constraint_error": cloth.constraint_error(),
        "exploded": cloth.exploded(),
        "trace_hash": format!("{:016x}", cloth.trace_hash()),
    });
    let text =
        serde_json::to_string(&value).map_err(|e| (1, format!("cannot serialise JSON: {e}")))?;
    match o.str("out") {
        None => println!("{text}"),
        Some(path) => std::fs::write(path, text + "\n")
            .map_err(|e| (1, format!("cannot write {path}: {e}")))?,
    }
    Ok(())
}

fn bench(args: &[String]) -> Result<(), CliFailure> {
    let o = Opts::parse(args, &["params", "solver", "n", "steps", "seconds"])?;
    let seconds = o.num("seconds", 1.0)?;
    let mut cloth = build(&o)?;
    if o.str("solver").is_none() && o.str("params").is_none() {
        cloth.set_param("solver", 6.0).or_else(usage)?;
    }
    if o.str("n").is_some() || o.str("params").is_none() {
        let n = o.num("n", 64.0)?;
        cloth.set_param("nx", n).or_else(usage)?;
        cloth.set_param("ny", n).or_else(usage)?;
    }
    let exact = o.str("steps").map(|_| o.num("steps", 0.0)).transpose()?;
    let warm = Instant::now();
    while warm.elapsed().as_secs_f64() < 0.3 {
        cloth.step(1);
        if cloth.exploded().is_some() {
            cloth.reset();
        }
    }
    cloth.reset();
    let start = Instant::now();
    let mut done = 0u64;
    loop {
        cloth.step(1);
        done += 1;
        if cloth.exploded().is_some() {
            return Err((1, format!("bench: {}", cloth.exploded().unwrap_or(""))));
        }
        let el = start.elapsed().as_secs_f64();
        match exact {
            Some(s) if done as f64 >= s => break,
            None if el >= seconds => break,
            _ => {}
        }
    }
    let el = start.elapsed().as_secs_f64();
    let value = json!({
        "name": "cloth",
        "solver": cloth.params().solver.name(),
        "n": cloth.grid().nx,
        "iterations": cloth.params().iterations,
        "substeps": cloth.params().substeps,
        "links": cloth.links().len(),
        "steps": done,
        "seconds": el,
        "ms_per_step": 1e3 * el / done as f64,
        "build": if cfg!(debug_assertions) { "debug" } else { "release" },
    });
    println!("{value}");
    Ok(())
}

/// Runs `pantin cloth <step|bench> ...`.
pub fn run(args: &[String]) -> Result<(), CliFailure> {
    match args.first().map(String::as_str) {
        Some("step") => step(&args[1..]),
        Some("bench") => bench(&args[1..]),
        Some(other) => usage(format!("unknown cloth command '{other}' (step, bench)")),
        None => usage("cloth needs a command: step or bench"),
    }
}
