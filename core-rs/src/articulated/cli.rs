//! `pantin articulated`: run a mechanism by one method, time the methods against n, and print
//! the dynamics at random states (for the pybullet oracle of `validation/articulated/`).

use std::time::Instant;

use glam::{DQuat, DVec3};
use serde_json::{json, Value};

use super::baraff::{MaxState, Stabilise};
use super::dynamics::{aba, crba, crba_forward, rnea, world_bodies, Workspace};
use super::lab::{capsule_ends, quat_of, Config, Lab, Method};
use super::model::{Joint, Mechanism, Model};
use super::random::{self, Rng};
use super::sim::{Ground, Integrator, MaxSim};
use super::PARAMS;
use crate::common::cli::{emit, options, run_error, usage, usage_error, CliResult, Options};
use crate::common::params::find;
use crate::common::physics::build::{build, BuildOptions};
use crate::ragdoll::cli::load_clip;

pub const HELP: &str = "\
  pantin articulated run --mechanism chain:N|tree:N|bvh:FILE
                     --method aba|baraff|crba|rapier-multibody|rapier-impulse
                     [--joint hinge|ball] [--steps N] [--dt DT] [--integrator symplectic_euler|rk4]
                     [--stabilise on|off|none|baumgarte|post] [--beta B] [--gravity G]
                     [--damping B] [--angle A] [--ground HEIGHT] [--iterations K] [--out FILE]
      Runs the mechanism (released from rest, its root joint at --angle rad, default 1) and
      prints the state after N steps (default 1000): q, qd, the bodies' poses, the energy
      drift, the joint drift, ms_per_step and a hash of (q, qd).
  pantin articulated bench [--methods aba,baraff,crba,rapier-multibody,rapier-impulse]
                     [--n 1,2,5,10,25,50,100,200] [--mechanism chain|tree] [--joint ball|hinge]
                     [--seconds S] [--out FILE]
      ms per step of each method against n (best of three timings of at least S/3 s each,
      default S = 0.3), and the log-log slope of each between n = 25 and n = 200; for the
      dense method, the mass matrix's and the Cholesky solve's shares. A method that runs
      away is timed over the steps it took, and its row says why it stopped (`failed`).
  pantin articulated dynamics --mechanism chain:N|tree:N [--joint hinge|ball] [--seed S]
                     [--states K] [--gravity G]
      The model (bodies, joints, inertias) and, at K seeded random states, the joint
      accelerations of ABA, CRBA and Baraff, the CRBA mass matrix and the bias C(q, q̇).
";

type R<T> = CliResult<T>;

fn arr(v: DVec3) -> Value {
    json!([v.x, v.y, v.z])
}

fn parse_joint(o: &Options) -> R<bool> {
    match o.get("joint").unwrap_or("hinge") {
        "hinge" => Ok(false),
        "ball" => Ok(true),
        j => usage(format!("--joint must be hinge or ball, got '{j}'")),
    }
}

/// `--option` read as a number and checked against the chapter's parameter `param`
/// (its default when absent).
fn table(o: &Options, option: &str, param: &str) -> R<f64> {
    let def = find(PARAMS, param).expect("a parameter of the table");
    let x: f64 = o.num(option, def.default_number())?;
    def.check("articulated", x)
        .map_err(|e| usage_error(format!("--{option}: {e}")))
}

fn gravity(o: &Options) -> R<f64> {
    table(o, "gravity", "gravity")
}

/// The model of `--mechanism` (and `--joint`, `--gravity`).
fn model_of(o: &Options) -> R<Model> {
    let spec = o
        .get("mechanism")
        .ok_or_else(|| usage_error("--mechanism is required: chain:N, tree:N or bvh:FILE"))?;
    let g = gravity(o)?;
    if let Some(path) = spec.strip_prefix("bvh:") {
        let clip = load_clip(path).map_err(run_error)?;
        let name = std::path::Path::new(path)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let desc = build(&name, &clip, &BuildOptions::default()).map_err(run_error)?;
        return Ok(Model::skeleton(&desc, g, 0.3));
    }
    let m = Mechanism::parse(spec).map_err(usage_error)?;
    Ok(Model::mechanism(&m, parse_joint(o)?, g))
}

fn config_of(o: &Options) -> R<Config> {
    let d = Config::default();
    let dt = table(o, "dt", "dt")?;
    let integrator = match o.get("integrator") {
        None => d.integrator,
        Some(s) => Integrator::parse(s).ok_or_else(|| {
            usage_error(format!(
                "--integrator must be one of {}, got '{s}'",
                Integrator::NAMES.join(", ")
            ))
        })?,
    };
    let stabilise = match o.get("stabilise") {
        None => d.stabilise,
        Some(s) => Stabilise::parse(s).ok_or_else(|| {
            usage_error(format!(
                "--stabilise must be on, off, none, baumgarte or post, got '{s}'"
            ))
        })?,
    };
    let ground = match o.get("ground") {
        None => None,
        Some(_) => Some(Ground {
            height: table(o, "ground", "ground_height")?,
            stiffness: find(PARAMS, "ground_stiffness")
                .expect("in the table")
                .default_number(),
            damping: 50.0,
            friction: 0.8,
        }),
    };
    Ok(Config {
        dt,
        integrator,
        stabilise,
        beta: table(o, "beta", "beta")?,
        ground,
        initial_angle: table(o, "angle", "initial_angle")?,
        iterations: table(o, "iterations", "iterations")? as usize,
    })
}

fn run_json(lab: &mut Lab, k: usize, ms: f64) -> Value {
    let r = lab.readout(k);
    let (q, qd) = lab.coordinates(k);
    let bodies = lab.bodies(k);
    let ends = capsule_ends(&lab.model, &bodies);
    let poses: Vec<Value> = lab
        .model
        .bodies
        .iter()
        .zip(&bodies)
        .zip(&ends)
        .map(|((b, w), e)| json!({"name": b.name, "origin": arr(w.origin), "rotation": quat_of(&w.rot), "com": arr(w.com), "ends": [arr(e.0), arr(e.1)]}))
        .collect();
    let run = &lab.runs[k];
    json!({
        "mechanism": lab.model.label,
        "method": run.method.name(),
        "bodies": lab.model.bodies.len(),
        "nv": lab.model.nv,
        "steps": run.steps,
        "dt": lab.config.dt,
        "time": lab.time(k),
        "integrator": lab.config.integrator.name(),
        "stabilise": lab.config.stabilise.name(),
        "q": q,
        "qd": qd,
        "poses": poses,
        "energy": {"e0": run.e0, "e": r.energy, "drift": r.energy_drift},
        "joint_drift": {"final_m": r.drift.0, "final_rad": r.drift.1, "max_m": r.max_drift.0, "max_rad": r.max_drift.1},
        "ms_per_step": ms,
        "hash": format!("{:016x}", lab.hash(k)),
        "failed": r.failed,
    })
}

fn cmd_run(o: &Options) -> R<()> {
    let model = model_of(o)?;
    let config = config_of(o)?;
    let method_s = o.get("method").unwrap_or("aba");
    let method = Method::parse(method_s).ok_or_else(|| {
        usage_error(format!(
            "--method must be one of {}, got '{method_s}'",
            Method::NAMES.join(", ")
        ))
    })?;
    let steps: u64 = o.num("steps", 1000)?;
    if steps > 100_000_000 {
        return usage("--steps must be at most 1e8");
    }
    let mut model = model;
    model.damping = table(o, "damping", "damping")?;
    let mut lab = Lab::new(model, config, &[method]).map_err(run_error)?;
    let t = Instant::now();
    lab.step_run(0, steps);
    let ms = t.elapsed().as_secs_f64() * 1e3 / steps.max(1) as f64;
    emit(&run_json(&mut lab, 0, ms), o.get("out"))
}

fn parse_list<T: std::str::FromStr>(s: &str, what: &str) -> R<Vec<T>> {
    s.split(',')
        .map(|x| {
            x.trim()
                .parse()
                .map_err(|_| usage_error(format!("{what}: bad entry '{x}'")))
        })
        .collect()
}

/// ms per step of `method` on `model`: the best of three timings of at least `budget` s, each
/// made of runs of at most 300 steps (0.3 s simulated) from the start: a 200-link ball chain
/// whips its free end within half a second, and symplectic Euler at the default dt blows up
/// there (ABA stopped at step 507 in one run; the chain is chaotic, so CRBA's roundoff, on another
/// trajectory, did not), and the cost per step does not depend on the state.
///
/// A run that stops (a runaway) is timed over the steps it took; its reason comes back with
/// the time (`None` when not even the warm-up's two steps went through).
pub fn time_method(
    model: &Model,
    method: Method,
    budget: f64,
) -> Result<(Option<f64>, Option<String>), String> {
    const RUN: u64 = 300;
    let config = Config::default();
    let mut best = f64::INFINITY;
    let mut failed = None;
    for _ in 0..3 {
        let (mut steps, mut spent) = (0u64, 0.0f64);
        while spent < budget && failed.is_none() {
            let mut lab = Lab::new(model.clone(), config.clone(), &[method])?;
            lab.step_run(0, 2); // warm-up: first allocations
            let start = lab.runs[0].steps;
            let t = Instant::now();
            let mut batch = 1u64;
            while lab.runs[0].steps - start < RUN
                && lab.runs[0].failed.is_none()
                && t.elapsed().as_secs_f64() < budget
            {
                let b = batch.min(RUN - (lab.runs[0].steps - start));
                lab.step_run(0, b);
                batch *= 2;
            }
            spent += t.elapsed().as_secs_f64();
            steps += lab.runs[0].steps - start;
            failed = lab.runs[0].failed.clone();
        }
        if steps > 0 {
            best = best.min(spent * 1e3 / steps as f64);
        }
        if failed.is_some() {
            break;
        }
    }
    Ok((best.is_finite().then_some(best), failed))
}

/// The dense method's step split in two (ms): the mass matrix and bias (CRBA and RNEA,
/// O(n²) on a chain) and the Cholesky factorisation and solve (O(nv³)), each the best of
/// three timings of at least `budget` s at the initial state.
pub fn time_dense_parts(model: &Model, budget: f64) -> (f64, f64) {
    let q = super::lab::initial_q(model, Config::default().initial_angle);
    let qd = vec![0.1; model.nv];
    let mut ws = Workspace::new(model);
    let mut bias = vec![0.0; model.nv];
    let zero = vec![0.0; model.nv];
    let time = |f: &mut dyn FnMut()| {
        let mut best = f64::INFINITY;
        for _ in 0..3 {
            let t = Instant::now();
            let mut k = 0u64;
            while k < 2 || t.elapsed().as_secs_f64() < budget {
                f();
                k += 1;
            }
            best = best.min(t.elapsed().as_secs_f64() * 1e3 / k as f64);
        }
        best
    };
    let matrix = time(&mut || {
        rnea(model, &q, &qd, &zero, &[], &mut ws, &mut bias);
        crba(model, &q, &mut ws);
    });
    crba(model, &q, &mut ws);
    let h = ws.mass.clone();
    let mut l = h.clone();
    let mut b = vec![1.0; model.nv];
    let factor = time(&mut || {
        l.copy_from_slice(&h);
        // a failure cannot happen for a mass matrix; the timing does not depend on it
        let _ = super::dynamics::cholesky(&mut l, model.nv);
        super::dynamics::cholesky_solve(&l, model.nv, &mut b);
    });
    (matrix, factor)
}

/// Least-squares slope of log(ms) against log(n) over the rows with 25 ≤ n ≤ 200.
pub fn slope(rows: &[(usize, f64)]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = rows
        .iter()
        .filter(|(n, _)| (25..=200).contains(n))
        .map(|(n, t)| ((*n as f64).ln(), t.ln()))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let k = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / k,
        pts.iter().map(|p| p.1).sum::<f64>() / k,
    );
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    Some(sxy / sxx)
}

fn cmd_bench(o: &Options) -> R<()> {
    let methods: Vec<Method> = parse_list::<String>(
        o.get("methods")
            .unwrap_or("aba,baraff,crba,rapier-multibody,rapier-impulse"),
        "--methods",
    )?
    .iter()
    .map(|s| {
        Method::parse(s).ok_or_else(|| {
            usage_error(format!(
                "--methods: unknown method '{s}' ({})",
                Method::NAMES.join(", ")
            ))
        })
    })
    .collect::<R<_>>()?;
    let ns: Vec<usize> = parse_list(o.get("n").unwrap_or("1,2,5,10,25,50,100,200"), "--n")?;
    if ns.iter().any(|n| *n == 0 || *n > super::model::MAX_LINKS) {
        return usage("--n: every n must be 1..=200");
    }
    let kind = o.get("mechanism").unwrap_or("chain");
    let ball = parse_joint(o)?;
    let seconds: f64 = o.num("seconds", 0.3)?;
    if !(seconds > 0.0 && seconds <= 60.0) {
        return usage("--seconds must be in (0, 60]");
    }
    let mut rows = Vec::new();
    let mut slopes = serde_json::Map::new();
    for &m in &methods {
        let mut pts = Vec::new();
        for &n in &ns {
            let mech = Mechanism::parse(&format!("{kind}:{n}")).map_err(usage_error)?;
            let model = Model::mechanism(&mech, ball, 9.81);
            let (ms, failed) = time_method(&model, m, seconds / 3.0).map_err(run_error)?;
            if let Some(ms) = ms {
                pts.push((n, ms));
            }
            let mut row = json!({"method": m.name(), "n": n, "nv": model.nv, "ms_per_step": ms, "failed": failed});
            if m == Method::Crba {
                let (matrix, factor) = time_dense_parts(&model, seconds / 6.0);
                row["ms_mass_matrix"] = json!(matrix);
                row["ms_cholesky"] = json!(factor);
            }
            rows.push(row);
        }
        slopes.insert(m.name().into(), json!(slope(&pts)));
    }
    emit(
        &json!({"mechanism": kind, "joint": if ball { "ball" } else { "hinge" }, "rows": rows, "slopes": slopes}),
        o.get("out"),
    )
}

fn cmd_dynamics(o: &Options) -> R<()> {
    let model = model_of(o)?;
    let seed: u64 = o.num("seed", 1)?;
    let states: usize = o.num("states", 3)?;
    if states > 1000 {
        return usage("--states must be at most 1000");
    }
    let mut rng = Rng::new(seed);
    let bodies: Vec<Value> = model
        .bodies
        .iter()
        .map(|b| {
            let t = DQuat::from_mat3(&b.tree).normalize();
            let i = b.inertia;
            json!({
                "name": b.name,
                "parent": b.parent.map(|p| p as i64).unwrap_or(-1),
                "joint": b.joint.name(),
                "axis": match b.joint { Joint::Hinge(a) | Joint::Prismatic(a) => arr(a), Joint::Ball => json!([0.0, 0.0, 0.0]) },
                "origin": arr(b.origin),
                "rotation": [t.x, t.y, t.z, t.w],
                "mass": b.mass,
                "com": arr(b.com),
                "inertia": [[i.x_axis.x, i.y_axis.x, i.z_axis.x], [i.x_axis.y, i.y_axis.y, i.z_axis.y], [i.x_axis.z, i.y_axis.z, i.z_axis.z]],
                "q_index": b.q_index,
                "v_index": b.v_index,
            })
        })
        .collect();
    let mut ws = Workspace::new(&model);
    let nv = model.nv;
    let mut out = Vec::new();
    for _ in 0..states {
        let (q, qd, tau) = random::state(&mut rng, &model);
        let mut a_aba = vec![0.0; nv];
        aba(&model, &q, &qd, &tau, &[], &mut ws, &mut a_aba);
        let mut a_crba = vec![0.0; nv];
        crba_forward(&model, &q, &qd, &tau, &[], &mut ws, &mut a_crba).map_err(run_error)?;
        let mut w = Vec::new();
        world_bodies(&model, &q, &qd, &mut w);
        let mut sim = MaxSim::new(
            &model,
            MaxState::from_bodies(&w),
            Integrator::SemiImplicitEuler,
            Stabilise::None,
            0.0,
        );
        let a_baraff = sim.qdd_now(&model, &tau, &qd).map_err(run_error)?;
        crba(&model, &q, &mut ws);
        let mass: Vec<Vec<f64>> = (0..nv)
            .map(|r| ws.mass[r * nv..(r + 1) * nv].to_vec())
            .collect();
        let mut bias = vec![0.0; nv];
        rnea(&model, &q, &qd, &vec![0.0; nv], &[], &mut ws, &mut bias);
        out.push(json!({"q": q, "qd": qd, "tau": tau, "qdd": {"aba": a_aba, "crba": a_crba, "baraff": a_baraff}, "mass_matrix": mass, "bias": bias}));
    }
    let g = model.gravity;
    emit(
        &json!({"model": {"label": model.label, "gravity": [g.x, g.y, g.z], "nq": model.nq, "nv": nv, "bodies": bodies}, "states": out}),
        o.get("out"),
    )
}

pub fn run(args: &[String]) -> R<()> {
    let Some(cmd) = args.first() else {
        return usage("articulated needs a command: run, bench or dynamics");
    };
    let rest = &args[1..];
    match cmd.as_str() {
        "run" => cmd_run(&options(
            rest,
            &[
                "mechanism",
                "method",
                "joint",
                "steps",
                "dt",
                "integrator",
                "stabilise",
                "beta",
                "gravity",
                "damping",
                "angle",
                "ground",
                "iterations",
                "out",
            ],
            "articulated run",
        )?),
        "bench" => cmd_bench(&options(
            rest,
            &["methods", "n", "mechanism", "joint", "seconds", "out"],
            "articulated bench",
        )?),
        "dynamics" => cmd_dynamics(&options(
            rest,
            &["mechanism", "joint", "seed", "states", "gravity", "out"],
            "articulated dynamics",
        )?),
        c => usage(format!(
            "unknown articulated command '{c}' (run, bench, dynamics)"
        )),
    }
}
