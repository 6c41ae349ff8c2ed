//! `pantin simbicon`: run the planar SIMBICON walker headless and print its summary.

use serde_json::{json, Value};

use super::biped::{self, kinematics, Kin, JOINT_NAMES, NQ};
use super::gaits::{self, Duration, GAITS};
use super::planar::{PlanarModel, PlanarWorkspace};
use super::report;
use super::walker::{paper_pushes, Config, Push};
use super::{apply_text, Walker};
use crate::articulated::model::Joint;
use crate::articulated::random::Rng;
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
      --seed is accepted (neither walker has randomness).
  pantin simbicon run --model 3d [--gait walk] [--seconds S] [--dt DT] [--set name=value,...]
                     [--push T:FX:DUR,...|T:FLAT:FSAG:DUR[@PHASE],...|paper3d[:SCALE]]
                     [--torque-limit N] [--skeleton FILE.bvh] [--seed N] [--out FILE]
      The paper's 3D walk on the ragdoll of the DeepMimic humanoid (the ragdoll chapter's
      builder on the motion library's walk clip, or FILE), standing upright: ABA with a
      floating base, penalty ground on the feet's sole corners, dt 2e-4 s. Pushes act on the
      chest in the heading frame (FLAT positive to the right, FSAG/FX forward); @PHASE starts
      the push at that phase of the first state 0 at or after T. paper3d: the paper's 8 pushes
      (0.4 s, phase 0.1), 6 s apart from 6 s, scaled by SCALE (default this body's mass / 90 kg,
      the paper's biped): run it with --seconds 54. --set takes torso.kp, hip.kd, ankle.limit,
      ... (groups torso hip knee ankle waist neck shoulder elbow), s0_swh, c1_cd, ... (sagittal
      s, coronal c rows), dt, friction, ground_stiffness, ground_damping, heading,
      initial_speed, fall_height, fall_angle, elbow_target, balance_feedback=off. Prints the
      2D run's fields plus mass, lateral_drift, heading and step_width.
  pantin simbicon gaits
      The paper's Table 1 as the core holds it (JSON).
  pantin simbicon dynamics [--states N] [--seed S] [--gravity G]
      The biped's model for an independent check (validation/simbicon): its constants (masses,
      lengths, foot height, heel offset), its bodies (joint, axis, origin, mass, centre of mass,
      inertia about z) and N random states (default 10, at most 1000; seed default 1; gravity
      default 9.81 m/s²): q near standing (base x ±1 m, hip height 0.95 ± 0.1 m, every angle
      ±0.5 rad), q̇ ±2 m/s or rad/s, τ ±50 N·m on the six joints (0 on the base), each with
      q̈ of ABA (no external force) and the planar kinematics (centre of mass and its velocity,
      knees, ankles, sole corners heel then toe and their velocities, per leg A then B).
  pantin simbicon trace [--gait NAME] [--seconds S] [--every K] [--dt DT] [--set name=value,...]
                       [--push T:FX:DUR,...] [--slope DEG] [--step-down H@X] [--torque-limit N]
      Runs the walker as `simbicon run` (same options; default 3 s) and prints every K-th step
      (default 10), plus the steps at which the FSM changes state and the step before each:
      step, t, the state q, q̇ the step started from, the FSM state after its transitions,
      the contact flags of each foot, and the controller's read-outs (stance leg, d, v,
      targets, τ_torso, the six joint torques after the limit); then the configuration, every
      transition (step, state, cause) and how the run ended (JSON).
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
            if k.trim() == "model" {
                return usage("--set: choose the model with --model");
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
            "skeleton",
        ],
        "simbicon run",
    )?;
    let _seed: u64 = o.num("seed", 0)?;
    let seconds: f64 = o.num("seconds", 20.0)?;
    if !(seconds > 0.0 && seconds <= 3600.0) {
        return usage("--seconds must be in (0, 3600]");
    }
    match o.get("model").unwrap_or("2d") {
        "2d" if o.get("skeleton").is_some() => return usage("--skeleton: for --model 3d"),
        "2d" => {}
        "3d" => return super::cli3d::run(&o, seconds),
        m => return usage(format!("--model must be 2d or 3d, got '{m}'")),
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

fn kin_json(k: &Kin) -> Value {
    json!({
        "com": k.com,
        "com_v": k.com_v,
        "knee": k.knee,
        "ankle": k.ankle,
        "sole": k.sole,
        "sole_v": k.sole_v,
        "link": k.link,
        "link_w": k.link_w,
    })
}

fn cmd_dynamics(args: &[String]) -> CliResult<()> {
    let o = options(args, &["states", "seed", "gravity"], "simbicon dynamics")?;
    let states: usize = o.num("states", 10)?;
    if states > 1000 {
        return usage("--states must be at most 1000");
    }
    let seed: u64 = o.num("seed", 1)?;
    let g: f64 = o.num("gravity", 9.81)?;
    if !g.is_finite() {
        return usage("--gravity must be finite");
    }
    let model = biped::model(g);
    let bodies: Vec<Value> = model
        .bodies
        .iter()
        .map(|b| {
            let (kind, axis) = match b.joint {
                Joint::Hinge(a) => ("hinge", a),
                Joint::Prismatic(a) => ("prismatic", a),
                Joint::Ball => ("ball", glam::DVec3::ZERO),
            };
            json!({
                "name": b.name,
                "parent": b.parent.map(|p| p as i64).unwrap_or(-1),
                "joint": kind,
                "axis": axis.to_array(),
                "origin": b.origin.to_array(),
                "mass": b.mass,
                "com": b.com.to_array(),
                "inertia_zz": b.inertia.z_axis.z,
                "q_index": b.q_index,
            })
        })
        .collect();
    let coordinates: Vec<&str> = ["x", "y", "trunk"].into_iter().chain(JOINT_NAMES).collect();
    let mut rng = Rng::new(seed);
    // the walker's own engine (its q̈ equals the 6-D ABA's: core-rs/tests/simbicon.rs)
    let planar = PlanarModel::from_model(&model).map_err(crate::common::cli::run_error)?;
    let mut ws = PlanarWorkspace::new(&planar);
    let standing = biped::THIGH_LENGTH + biped::SHANK_LENGTH + biped::FOOT_HEIGHT;
    let mut out = Vec::with_capacity(states);
    for _ in 0..states {
        let mut q = vec![0.0; NQ];
        q[biped::X] = rng.sym();
        q[biped::Y] = standing + 0.1 * rng.sym();
        for x in q.iter_mut().skip(biped::TRUNK) {
            *x = 0.5 * rng.sym();
        }
        let qd: Vec<f64> = (0..NQ).map(|_| 2.0 * rng.sym()).collect();
        let mut tau = vec![0.0; NQ];
        for x in tau.iter_mut().skip(3) {
            *x = 50.0 * rng.sym();
        }
        let mut qdd = vec![0.0; NQ];
        planar.aba(&q, &qd, &tau, &[], &mut ws, &mut qdd);
        let k = kinematics(&q, &qd);
        out.push(json!({"q": q, "qd": qd, "tau": tau, "qdd": qdd, "kinematics": kin_json(&k)}));
    }
    emit(
        &json!({
            "chapter": "simbicon",
            "gravity": g,
            "constants": {
                "trunk_mass": biped::TRUNK_MASS,
                "trunk_length": biped::TRUNK_LENGTH,
                "thigh_mass": biped::THIGH_MASS,
                "thigh_length": biped::THIGH_LENGTH,
                "shank_mass": biped::SHANK_MASS,
                "shank_length": biped::SHANK_LENGTH,
                "foot_mass": biped::FOOT_MASS,
                "foot_length": biped::FOOT_LENGTH,
                "foot_height": biped::FOOT_HEIGHT,
                "heel": biped::HEEL,
            },
            "coordinates": coordinates,
            "bodies": bodies,
            "seed": seed,
            "states": out,
        }),
        None,
    )
}

fn cmd_trace(args: &[String]) -> CliResult<()> {
    let o = options(
        args,
        &[
            "gait",
            "seconds",
            "every",
            "dt",
            "set",
            "push",
            "slope",
            "step-down",
            "torque-limit",
        ],
        "simbicon trace",
    )?;
    let seconds: f64 = o.num("seconds", 3.0)?;
    if !(seconds > 0.0 && seconds <= 60.0) {
        return usage("--seconds must be in (0, 60]");
    }
    let every: u64 = o.num("every", 10)?;
    if every == 0 {
        return usage("--every must be at least 1");
    }
    let c = config_of(&o)?;
    let mut w = Walker::new(c);
    let n = (seconds / w.config.dt).round() as u64;
    let mut records: Vec<Value> = Vec::new();
    // the last step's record, kept until the next step says whether it began a transition
    let mut last: Option<Value> = None;
    while w.steps < n && !w.ended() {
        let (step, q, qd) = (w.steps, w.q.clone(), w.qd.clone());
        let transitions = w.transitions.len();
        w.step();
        if w.steps == step {
            break; // a fall, found before the step
        }
        let c = &w.control;
        let rec = json!({
            "step": step,
            "t": step as f64 * w.config.dt,
            "q": q,
            "qd": qd,
            "state": w.state,
            "contact": w.contact,
            "stance": c.stance,
            "d": c.d,
            "v": c.v,
            "targets": c.targets,
            "torso": c.torso,
            "tau": c.tau,
        });
        let changed = w.transitions.len() > transitions;
        if changed {
            records.extend(last.take());
        }
        if changed || step % every == 0 {
            records.push(rec);
            last = None;
        } else {
            last = Some(rec);
        }
    }
    let cfg = &w.config;
    let rows: Vec<Value> = cfg.rows[..cfg.n_rows]
        .iter()
        .map(|r| {
            json!({
                "dt": match r.dt { Duration::Timed(t) => json!(t), Duration::FootContact => json!("fc") },
                "cd": r.cd, "cv": r.cv, "tor": r.tor, "swh": r.swh,
                "swk": r.swk, "swa": r.swa, "stk": r.stk, "sta": r.sta,
            })
        })
        .collect();
    let transitions: Vec<Value> = w
        .transitions
        .iter()
        .map(|t| json!({"step": t.step, "time": t.time, "state": t.state, "cause": t.cause.name()}))
        .collect();
    emit(
        &json!({
            "chapter": "simbicon",
            "gait": cfg.gait,
            "config": {
                "dt": cfg.dt, "kp": cfg.kp, "kd": cfg.kd, "torque_limit": cfg.torque_limit,
                "gravity": cfg.gravity, "balance_feedback": cfg.balance_feedback,
                "world_frame": cfg.world_frame, "stance_hip_rule": cfg.stance_hip_rule,
                "rows": rows,
            },
            "every": every,
            "steps": w.steps,
            "fall": w.fall.as_ref().map(|f| json!({"time": f.time, "state": f.state, "reason": f.reason})),
            "stopped": w.stopped,
            "transitions": transitions,
            "records": records,
        }),
        None,
    )
}

/// `pantin simbicon ...`.
pub fn run(args: &[String]) -> CliResult<()> {
    match args.first().map(String::as_str) {
        Some("run") => cmd_run(&args[1..]),
        Some("gaits") => cmd_gaits(&args[1..]),
        Some("dynamics") => cmd_dynamics(&args[1..]),
        Some("trace") => cmd_trace(&args[1..]),
        Some(c) => usage(format!(
            "unknown simbicon command '{c}' (run, gaits, dynamics, trace, params)"
        )),
        None => usage("simbicon needs a command: run, gaits, dynamics, trace or params"),
    }
}
