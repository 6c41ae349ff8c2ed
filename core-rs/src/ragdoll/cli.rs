//! `pantin ragdoll ...`: describe a ragdoll as JSON, benchmark the step, run a scene for the
//! tests. `bin/pantin.rs` only dispatches here.

use std::time::Instant;

use serde_json::{json, Value};

use super::build::{build, BuildOptions, JointKind, Limits, RagdollDesc};
use super::mocap::{grid_world, placement, poses_at, state_at};
use super::world::{Formulation, RagdollWorld, WorldParams};
use crate::bvh;
use crate::skeleton::Clip;

/// Help text of the subcommand (included in `pantin help`).
pub const HELP: &str = "\
  pantin ragdoll describe --bvh FILE [--frame F] [--radius-scale S]
      Builds the ragdoll of FILE's skeleton in frame F (default 0) and prints JSON:
      skeleton, units, mass_table, warnings, bodies (capsule radius and half_height along
      body-local +Y, mass, principal inertia, world pose), joints (parent/child body, ball or
      hinge, anchors and frames in each body, limits in radians).

  pantin ragdoll bench --bvh FILE --count N --seconds S [--formulation impulse|multibody]
                       [--iterations K] [--dt DT]
      N passive ragdolls (first-frame pose, grid 1.5 m apart, 1 m up) dropped for S
      simulated seconds; prints {\"ms_per_step\", \"count\", \"bodies\", \"formulation\",
      \"iterations\", \"steps\", \"hash\"}. Defaults: impulse, 4 iterations, dt 1/60.

  pantin ragdoll run --bvh FILE [--count N] [--steps N] [--formulation F] [--iterations K]
                     [--dt DT] [--gravity G] [--friction MU] [--restitution E]
                     [--radius-scale S] [--limp-at T] [--drop H]
      The scene of the ragdoll chapter, headless: with --limp-at T one ragdoll plays the
      clip and goes limp at T s (pose and velocities handed over), else the bench grid
      (or one ragdoll dropped from H m). Prints the hash, joint drift, top speed, explosion.
";

type R<T> = Result<T, (u8, String)>;

fn usage<T>(m: impl Into<String>) -> R<T> {
    Err((2, m.into()))
}

fn options(args: &[String], allowed: &[&str]) -> R<Vec<(String, String)>> {
    let mut out: Vec<(String, String)> = Vec::new();
    let mut i = 0;
    while i < args.len() {
        let Some(body) = args[i].strip_prefix("--") else {
            return usage(format!("unexpected argument '{}'", args[i]));
        };
        let (k, v) = match body.split_once('=') {
            Some((k, v)) => (k.to_string(), v.to_string()),
            None => {
                let Some(v) = args.get(i + 1) else {
                    return usage(format!("option --{body} needs a value"));
                };
                i += 1;
                (body.to_string(), v.clone())
            }
        };
        if !allowed.contains(&k.as_str()) {
            return usage(format!("unknown option --{k} for this ragdoll command"));
        }
        if out.iter().any(|(n, _)| *n == k) {
            return usage(format!("option --{k} given twice"));
        }
        out.push((k, v));
        i += 1;
    }
    Ok(out)
}

fn get<'a>(o: &'a [(String, String)], k: &str) -> Option<&'a str> {
    o.iter().find(|(n, _)| n == k).map(|(_, v)| v.as_str())
}

fn num<T: std::str::FromStr>(o: &[(String, String)], k: &str, default: T) -> R<T> {
    match get(o, k) {
        None => Ok(default),
        Some(v) => v
            .parse()
            .map_err(|_| (2, format!("--{k}: bad number '{v}'"))),
    }
}

/// Reads and parses a BVH file into a clip.
pub fn load_clip(path: &str) -> Result<Clip, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {path}: {e}"))?;
    let b = bvh::parse(&text).map_err(|e| format!("{path}: {e}"))?;
    Ok(Clip::from_bvh(&b))
}

fn name_of(path: &str) -> String {
    std::path::Path::new(path)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.to_string())
}

fn arr3(v: glam::DVec3) -> Value {
    json!([v.x, v.y, v.z])
}

fn arr4(q: glam::DQuat) -> Value {
    json!([q.x, q.y, q.z, q.w])
}

/// The JSON of Contract 2 (`pantin ragdoll describe`).
pub fn describe_json(d: &RagdollDesc) -> Value {
    let bodies: Vec<Value> = d
        .bodies
        .iter()
        .map(|b| {
            json!({
                "name": b.name, "joint": b.joint,
                "parent": b.parent.map_or(-1, |p| p as i64),
                "segment": b.segment.name(), "radius": b.radius, "half_height": b.half_height,
                "mass": b.mass, "mass_source": b.mass_source, "inertia": b.inertia,
                "position": arr3(b.position), "rotation": arr4(b.rotation),
            })
        })
        .collect();
    let joints: Vec<Value> = d
        .joints
        .iter()
        .map(|j| {
            let limits = match j.limits {
                Limits::Ball { swing, twist } => json!({"swing": swing, "twist": twist}),
                Limits::Hinge(h) => json!({"hinge": h}),
            };
            json!({
                "name": j.name, "parent": j.parent, "child": j.child,
                "kind": match j.kind { JointKind::Ball => "ball", JointKind::Hinge => "hinge" },
                "anchor_parent": arr3(j.anchor_parent), "anchor_child": arr3(j.anchor_child),
                "frame_parent": arr4(j.frame_parent), "frame_child": arr4(j.frame_child),
                "limits": limits,
            })
        })
        .collect();
    json!({
        "skeleton": d.skeleton, "up": "y", "units": "m", "mass_table": d.mass_table,
        "total_mass": d.total_mass, "warnings": d.warnings,
        "file_units": {"unit": d.units.unit, "scale": d.units.scale, "up": d.units.up.name()},
        "bodies": bodies, "joints": joints,
    })
}

fn params_from(o: &[(String, String)]) -> R<WorldParams> {
    let d = WorldParams::default();
    let p = WorldParams {
        gravity: num(o, "gravity", d.gravity)?,
        friction: num(o, "friction", d.friction)?,
        restitution: num(o, "restitution", d.restitution)?,
        iterations: num(o, "iterations", d.iterations)?,
        dt: num(o, "dt", d.dt)?,
        damping: num(o, "damping", d.damping)?,
        formulation: match get(o, "formulation") {
            Some(f) => Formulation::parse(f).map_err(|e| (2, e))?,
            None => d.formulation,
        },
    };
    p.check().map_err(|e| (2, e))?;
    Ok(p)
}

fn need_bvh(o: &[(String, String)]) -> R<(String, Clip)> {
    let Some(path) = get(o, "bvh") else {
        return usage("this ragdoll command needs --bvh FILE");
    };
    let clip = load_clip(path).map_err(|e| (1, e))?;
    Ok((path.to_string(), clip))
}

fn build_opts(o: &[(String, String)]) -> R<BuildOptions> {
    Ok(BuildOptions {
        radius_scale: num(o, "radius-scale", 1.0)?,
        frame: num(o, "frame", 0)?,
        ..BuildOptions::default()
    })
}

/// The headless chapter scene (`pantin ragdoll run`), shared with the WASM façade's tests.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSpec {
    pub count: usize,
    pub steps: u64,
    /// Play the clip and go limp at this time (s); one ragdoll.
    pub limp_at: Option<f64>,
    /// Drop one ragdoll from this height (m) instead of the grid.
    pub drop: Option<f64>,
}

/// Builds the scene of `spec`: the world, ready to step `spec.steps` times.
pub fn run_world(
    desc: &RagdollDesc,
    clip: &Clip,
    spec: &RunSpec,
    params: WorldParams,
) -> Result<RagdollWorld, String> {
    if let Some(t) = spec.limp_at {
        let base = poses_at(desc, clip, 0.0, glam::DVec3::ZERO);
        let off = placement(desc, &base, 0.0, 0.0, 0.0);
        let st = state_at(desc, clip, t, params.dt, off);
        let mut w = RagdollWorld::new(params)?;
        w.add_ragdoll(desc, &st.poses, Some(&st.vels))?;
        return Ok(w);
    }
    if let Some(h) = spec.drop {
        let base = poses_at(desc, clip, 0.0, glam::DVec3::ZERO);
        let off = placement(desc, &base, 0.0, 0.0, h);
        let poses: Vec<_> = base.iter().map(|(p, q)| (*p + off, *q)).collect();
        let mut w = RagdollWorld::new(params)?;
        w.add_ragdoll(desc, &poses, None)?;
        return Ok(w);
    }
    grid_world(desc, clip, spec.count, params)
}

/// Runs `pantin ragdoll <args>`; errors carry the exit code (2 usage, 1 run time).
pub fn run(args: &[String]) -> R<()> {
    let Some(cmd) = args.first() else {
        return usage("ragdoll needs a command: describe, bench or run");
    };
    let rest = &args[1..];
    match cmd.as_str() {
        "describe" => {
            let o = options(rest, &["bvh", "frame", "radius-scale"])?;
            let (path, clip) = need_bvh(&o)?;
            let d = build(&name_of(&path), &clip, &build_opts(&o)?).map_err(|e| (1, e))?;
            println!("{}", describe_json(&d));
            Ok(())
        }
        "bench" => {
            let o = options(
                rest,
                &[
                    "bvh",
                    "count",
                    "seconds",
                    "formulation",
                    "iterations",
                    "dt",
                    "radius-scale",
                ],
            )?;
            let count: usize = num(&o, "count", 1)?;
            let seconds: f64 = num(&o, "seconds", 2.0)?;
            if !(1..=10_000).contains(&count) {
                return usage("--count must be in [1, 10000]");
            }
            if !(seconds.is_finite() && seconds > 0.0 && seconds <= 600.0) {
                return usage("--seconds must be in (0, 600]");
            }
            let params = params_from(&o)?;
            let (path, clip) = need_bvh(&o)?;
            let d = build(&name_of(&path), &clip, &build_opts(&o)?).map_err(|e| (1, e))?;
            let mut w = grid_world(&d, &clip, count, params).map_err(|e| (1, e))?;
            let steps = ((seconds / params.dt).round() as u64).max(1);
            let t0 = Instant::now();
            for _ in 0..steps {
                w.step();
            }
            let el = t0.elapsed().as_secs_f64();
            println!(
                "{}",
                json!({
                    "ms_per_step": el * 1e3 / steps as f64, "count": count, "bodies": w.body_count(),
                    "formulation": params.formulation.name(), "iterations": params.iterations,
                    "steps": steps, "hash": w.hash(), "dt": params.dt,
                    "joint_drift_max": w.joint_drift().0, "exploded": w.explosion(),
                })
            );
            Ok(())
        }
        "run" => {
            let o = options(
                rest,
                &[
                    "bvh",
                    "count",
                    "steps",
                    "formulation",
                    "iterations",
                    "dt",
                    "gravity",
                    "friction",
                    "restitution",
                    "damping",
                    "radius-scale",
                    "limp-at",
                    "drop",
                ],
            )?;
            let params = params_from(&o)?;
            let spec = RunSpec {
                count: num(&o, "count", 1)?,
                steps: num(&o, "steps", 120)?,
                limp_at: get(&o, "limp-at")
                    .map(|v| v.parse::<f64>())
                    .transpose()
                    .map_err(|_| (2, "--limp-at: bad number".to_string()))?,
                drop: get(&o, "drop")
                    .map(|v| v.parse::<f64>())
                    .transpose()
                    .map_err(|_| (2, "--drop: bad number".to_string()))?,
            };
            if !(1..=1000).contains(&spec.count) || spec.steps > 1_000_000 {
                return usage("--count must be in [1, 1000] and --steps at most 1e6");
            }
            let (path, clip) = need_bvh(&o)?;
            let d = build(&name_of(&path), &clip, &build_opts(&o)?).map_err(|e| (1, e))?;
            let mut w = run_world(&d, &clip, &spec, params).map_err(|e| (1, e))?;
            let mut drift_max: f64 = 0.0;
            let mut exploded = None;
            for _ in 0..spec.steps {
                w.step();
                drift_max = drift_max.max(w.joint_drift().0);
                if exploded.is_none() {
                    exploded = w.explosion();
                }
            }
            println!(
                "{}",
                json!({
                    "hash": w.hash(), "steps": spec.steps, "bodies": w.body_count(),
                    "formulation": params.formulation.name(), "joint_drift_max": drift_max,
                    "joint_drift_end": w.joint_drift().0, "max_speed": w.max_speed().0,
                    "exploded": exploded,
                })
            );
            Ok(())
        }
        other => usage(format!(
            "unknown ragdoll command '{other}' (expected describe, bench or run)"
        )),
    }
}
