//! `pantin ragdoll ...`: describe a ragdoll as JSON, benchmark the step, run a scene for the
//! tests. `bin/pantin.rs` only dispatches here.

use std::time::Instant;

use serde_json::{json, Value};

use super::build::{build, BuildOptions, JointKind, Limits, RagdollDesc};
use super::clip_pose::{grid_world, run_world, RunSpec};
use super::world::{Formulation, WorldParams};
use crate::common::bvh;
use crate::common::cli::{options, usage, CliResult, Options};
use crate::common::skeleton::Clip;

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

type R<T> = CliResult<T>;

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

fn params_from(o: &Options) -> R<WorldParams> {
    let d = WorldParams::default();
    let p = WorldParams {
        gravity: o.num("gravity", d.gravity)?,
        friction: o.num("friction", d.friction)?,
        restitution: o.num("restitution", d.restitution)?,
        iterations: o.num("iterations", d.iterations)?,
        dt: o.num("dt", d.dt)?,
        damping: o.num("damping", d.damping)?,
        formulation: match o.get("formulation") {
            Some(f) => Formulation::parse(f).map_err(|e| (2, e))?,
            None => d.formulation,
        },
    };
    p.check().map_err(|e| (2, e))?;
    Ok(p)
}

fn need_bvh(o: &Options) -> R<(String, Clip)> {
    let Some(path) = o.get("bvh") else {
        return usage("this ragdoll command needs --bvh FILE");
    };
    let clip = load_clip(path).map_err(|e| (1, e))?;
    Ok((path.to_string(), clip))
}

fn build_opts(o: &Options) -> R<BuildOptions> {
    Ok(BuildOptions {
        radius_scale: o.num("radius-scale", 1.0)?,
        frame: o.num("frame", 0)?,
        ..BuildOptions::default()
    })
}

/// Runs `pantin ragdoll <args>`; errors carry the exit code (2 usage, 1 run time).
pub fn run(args: &[String]) -> R<()> {
    let Some(cmd) = args.first() else {
        return usage("ragdoll needs a command: describe, bench or run");
    };
    let rest = &args[1..];
    match cmd.as_str() {
        "describe" => {
            let o = options(
                rest,
                &["bvh", "frame", "radius-scale"],
                "this ragdoll command",
            )?;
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
                "this ragdoll command",
            )?;
            let count: usize = o.num("count", 1)?;
            let seconds: f64 = o.num("seconds", 2.0)?;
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
                "this ragdoll command",
            )?;
            let params = params_from(&o)?;
            let spec = RunSpec {
                count: o.num("count", 1)?,
                steps: o.num("steps", 120)?,
                limp_at: o
                    .get("limp-at")
                    .map(|v| v.parse::<f64>())
                    .transpose()
                    .map_err(|_| (2, "--limp-at: bad number".to_string()))?,
                drop: o
                    .get("drop")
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
