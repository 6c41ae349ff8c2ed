//! Ragdolls built from every skeleton of the motion library (web/public/motions) and of the
//! BVH corpus ($PANTIN_SHARED/data/mocap, all but the malformed file), for both joint
//! formulations: they settle on the ground within 3 s without exploding, joints inside their
//! limits; going limp hands over pose and velocities; joint drift is measured.

use std::path::PathBuf;

use glam::DVec3;
use pantin_core::common::physics::clip_pose::{placement, poses_at, state_at};
use pantin_core::common::skeleton::Clip;
use pantin_core::ragdoll::{
    build, BuildOptions, Formulation, RagdollDesc, RagdollWorld, WorldParams, MAX_JOINTS,
};

const MALFORMED: &str = "alderson_kick_singleline_TESTONLY.bvh";

fn shared_dir() -> PathBuf {
    let candidates: Vec<PathBuf> = match std::env::var("PANTIN_SHARED") {
        Ok(s) => vec![PathBuf::from(s)],
        Err(_) => vec![
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared"),
            PathBuf::from("/work/shared"),
        ],
    };
    for c in &candidates {
        if c.join("data/mocap/MANIFEST.txt").is_file() {
            return c.clone();
        }
    }
    panic!("BVH corpus not found in {candidates:?} (set PANTIN_SHARED to the shared folder)");
}

fn bvh_files(dir: &std::path::Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "bvh"))
        .filter(|p| p.file_name().unwrap() != MALFORMED)
        .collect();
    v.sort();
    v
}

fn library() -> Vec<PathBuf> {
    let v = bvh_files(&PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../web/public/motions"));
    assert!(
        v.len() >= 15,
        "motion library incomplete: {} clips (run set-up)",
        v.len()
    );
    v
}

fn corpus() -> Vec<PathBuf> {
    let v = bvh_files(&shared_dir().join("data/mocap"));
    assert!(v.len() >= 25, "BVH corpus incomplete: {} files", v.len());
    v
}

fn load(p: &std::path::Path) -> Clip {
    let text = std::fs::read_to_string(p).unwrap();
    let b =
        pantin_core::common::bvh::parse(&text).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    Clip::from_bvh(&b)
}

fn params(f: Formulation) -> WorldParams {
    WorldParams {
        formulation: f,
        ..WorldParams::default()
    }
}

/// Limit tolerance (rad) after 3 s, in the per-axis measure the limits are defined in
/// ([`RagdollDesc::limit_violation`]), for both formulations.
const LIMIT_TOL: f64 = 0.05;
/// Share of the joints of a set (library or corpus) allowed past [`LIMIT_TOL`]: impulse, and
/// multibody. Joints are projected back inside their limits after each step
/// (`RagdollWorld::project_limits`; multibody ball joints outside impacts): none may end out.
/// Without the projection, 12 of the 668 impulse joints ended out (worst 0.81 rad) and 4 of
/// the 668 multibody joints (worst 0.15 rad).
const LIMIT_OUT_SHARE: [f64; 2] = [0.0, 0.0];
/// No joint ends farther than this past a limit (rad): impulse, multibody.
const LIMIT_WORST: [f64; 2] = [LIMIT_TOL, LIMIT_TOL];

struct Settle {
    max_speed_end: f64,
    max_speed_run: f64,
    lowest_end: f64,
    highest_end: f64,
    highest_start: f64,
    limit_viol: f64,
    /// Joints past their limit by more than LIMIT_TOL, and all joints.
    limit_out: usize,
    joints: usize,
    drift_max: f64,
    /// Fraction of steps whose largest joint separation exceeded 1e-4 m.
    drift_steps: f64,
}

/// The settle scene (`pantin_core::ragdoll::settle`): a drop of 0.2 m at the default world.
fn settle(desc: &RagdollDesc, clip: &Clip, f: Formulation) -> Settle {
    let s = pantin_core::ragdoll::settle::settle(desc, clip, params(f), 0.2).unwrap();
    assert!(
        s.non_finite_at.is_none(),
        "{}: non-finite state ({})",
        desc.skeleton,
        f.name()
    );
    // the limits bound the per-axis angle 2·atan2(q_a, q_w) of the joint rotation (what
    // `limit_violation` measures), for both formulations
    let viol = &s.limit_violation;
    Settle {
        max_speed_end: s.max_speed_end,
        max_speed_run: s.max_speed_run,
        lowest_end: s.lowest_end,
        highest_end: s.highest_end,
        highest_start: s.highest_start,
        limit_viol: viol.iter().copied().fold(0.0, f64::max),
        limit_out: viol.iter().filter(|&&v| v > LIMIT_TOL).count(),
        joints: viol.len(),
        drift_max: s.drift_max,
        drift_steps: s.drift_steps,
    }
}

fn check_all(files: &[PathBuf]) {
    let mut failures = Vec::new();
    // per formulation: joints past LIMIT_TOL, joints, worst violation
    let mut limits = [(0usize, 0usize, 0.0f64); 2];
    for p in files {
        let clip = load(p);
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        let desc = match build(&name, &clip, &BuildOptions::default()) {
            Ok(d) => d,
            Err(e) => {
                failures.push(format!("{name}: no ragdoll: {e}"));
                continue;
            }
        };
        for f in [Formulation::Impulse, Formulation::Multibody] {
            let s = settle(&desc, &clip, f);
            eprintln!(
                "{name:48} {:9} bodies {:2} speed end {:.3} run {:.2} low {:+.3} high {:.2}/{:.2} limits {:.3} drift {:.2e} ({:.0}% of steps > 0.1 mm)",
                f.name(), desc.len(), s.max_speed_end, s.max_speed_run, s.lowest_end, s.highest_end, s.highest_start, s.limit_viol, s.drift_max, 100.0 * s.drift_steps
            );
            let mut why = Vec::new();
            let size = (desc.units.height * desc.units.scale / 1.75).max(1.0);
            if s.max_speed_run > 20.0 * size.sqrt() {
                why.push(format!("speed {:.1} m/s during the fall", s.max_speed_run));
            }
            if s.max_speed_end > 0.5 {
                why.push(format!(
                    "still moving at {:.2} m/s after 3 s",
                    s.max_speed_end
                ));
            }
            if s.lowest_end < -0.05 {
                why.push(format!("sunk {:.3} m into the ground", -s.lowest_end));
            }
            if s.highest_end > s.highest_start + 0.05 {
                why.push(format!(
                    "rose to {:.2} m from {:.2} m",
                    s.highest_end, s.highest_start
                ));
            }
            let fi = (f == Formulation::Multibody) as usize;
            let l = &mut limits[fi];
            l.0 += s.limit_out;
            l.1 += s.joints;
            l.2 = l.2.max(s.limit_viol);
            if s.limit_viol > LIMIT_WORST[fi] {
                why.push(format!("a joint {:.3} rad past its limit", s.limit_viol));
            }
            // multibody joints cannot separate: rapier rebuilds the bodies from the joint
            // coordinates every step (a body in a new ground contact can be off for one
            // step, then comes back: allowed in 5 % of the steps, max 8 cm — 5.2 cm on the 15 m rod since
            // the ball-joint limits became impulse rows between the links); impulse joints
            // drift under load, by up to a few centimetres at the impact
            let bad_drift = match f {
                Formulation::Multibody => s.drift_steps > 0.05 || s.drift_max > 0.08,
                Formulation::Impulse => s.drift_max > 0.1,
            };
            if bad_drift {
                why.push(format!(
                    "joint drift {:.2e} m in {:.0}% of the steps",
                    s.drift_max,
                    100.0 * s.drift_steps
                ));
            }
            if !why.is_empty() {
                failures.push(format!("{name} ({}): {}", f.name(), why.join("; ")));
            }
        }
    }
    for (fi, (f, (out, joints, worst))) in ["impulse", "multibody"].iter().zip(limits).enumerate() {
        eprintln!(
            "{f} joints past their limits by more than {LIMIT_TOL} rad after 3 s: {out} of {joints} (worst {worst:.3} rad)"
        );
        if out as f64 > LIMIT_OUT_SHARE[fi] * joints as f64 {
            failures.push(format!(
                "{f} formulation: {out} of {joints} joints more than {LIMIT_TOL} rad past their limits (more than {:.0} %)",
                100.0 * LIMIT_OUT_SHARE[fi]
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "ragdolls that did not settle:\n{}",
        failures.join("\n")
    );
}

#[test]
fn library_ragdolls_settle_both_formulations() {
    check_all(&library());
}

#[test]
fn corpus_ragdolls_settle_both_formulations() {
    check_all(&corpus());
}

/// Go limp in the middle of the walk: right after the hand-over the bodies have the mocap's
/// poses and finite-difference velocities; one step later nothing jumped.
#[test]
fn go_limp_hands_over_pose_and_velocities() {
    for clip_name in ["walk.bvh", "run.bvh", "cartwheel.bvh"] {
        let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../web/public/motions")
            .join(clip_name);
        let clip = load(&p);
        let desc = build(clip_name, &clip, &BuildOptions::default()).unwrap();
        for f in [Formulation::Impulse, Formulation::Multibody] {
            let prm = params(f);
            let t = 0.55;
            let st = state_at(&desc, &clip, t, prm.dt, DVec3::new(0.0, 0.05, 0.0));
            let mut w = RagdollWorld::new(prm).unwrap();
            w.add_ragdoll(&desc, &st.poses, Some(&st.vels)).unwrap();
            let before = w.bodies(0);
            let (mut dp, mut dv, mut dw) = (0.0f64, 0.0f64, 0.0f64);
            for (b, ((p, q), (v, om))) in before.iter().zip(st.poses.iter().zip(&st.vels)) {
                dp = dp
                    .max((b.position - *p).length())
                    .max((b.rotation.dot(*q).abs() - 1.0).abs());
                dv = dv.max((b.linvel - *v).length());
                dw = dw.max((b.angvel - *om).length());
            }
            eprintln!(
                "{clip_name} {}: hand-over |Δp| {dp:.2e} |Δv| {dv:.2e} |Δω| {dw:.2e}",
                f.name()
            );
            // f32 storage: positions to 1e-5 m; velocities to 1e-3 (multibody rebuilds body
            // velocities from joint rates: they agree with the differences to O(h²))
            assert!(
                dp < 1e-4,
                "{clip_name} {}: pose moved by {dp} at the hand-over",
                f.name()
            );
            assert!(
                dv < 0.02,
                "{clip_name} {}: linear velocity off by {dv} m/s",
                f.name()
            );
            assert!(
                dw < 0.02,
                "{clip_name} {}: angular velocity off by {dw} rad/s",
                f.name()
            );
            // one step: each body moves by about v·dt (gravity adds g·dt²), no pop
            w.step();
            let after = w.bodies(0);
            let mut jump = 0.0f64;
            for ((a, b), (v, _)) in after.iter().zip(&before).zip(&st.vels) {
                let expect = b.position + *v * prm.dt;
                jump = jump.max((a.position - expect).length());
            }
            eprintln!(
                "{clip_name} {}: first step off the ballistic prediction by {jump:.2e} m",
                f.name()
            );
            assert!(
                jump < 0.01,
                "{clip_name} {}: a body jumped {jump} m in the first step",
                f.name()
            );
        }
    }
}

/// Multibody joints cannot separate; impulse joints drift a little, and the drift is what the
/// chapter plots. Per-step largest separation over 2 s of a backflip handed over mid-air.
#[test]
fn joint_drift_multibody_zero_impulse_small() {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../web/public/motions/backflip.bvh");
    let clip = load(&p);
    let desc = build("backflip", &clip, &BuildOptions::default()).unwrap();
    let mut med = [0.0f64; 2];
    let mut max = [0.0f64; 2];
    for (k, f) in [Formulation::Impulse, Formulation::Multibody]
        .into_iter()
        .enumerate()
    {
        let prm = params(f);
        let st = state_at(&desc, &clip, 0.8, prm.dt, DVec3::new(0.0, 0.3, 0.0));
        let mut w = RagdollWorld::new(prm).unwrap();
        w.add_ragdoll(&desc, &st.poses, Some(&st.vels)).unwrap();
        let mut d = Vec::new();
        for _ in 0..120 {
            w.step();
            d.push(w.joint_drift().0);
        }
        max[k] = d.iter().copied().fold(0.0, f64::max);
        d.sort_by(f64::total_cmp);
        med[k] = d[d.len() / 2];
    }
    eprintln!(
        "backflip drift per step, median (max): impulse {:.3e} ({:.3e}) m, multibody {:.3e} ({:.3e}) m",
        med[0], max[0], med[1], max[1]
    );
    // multibody: rounding only (f32), except a body that meets the ground can be off for a
    // step (measured 6.5 cm once the ball-joint limits became impulse rows between the
    // links, 5.0 cm before); impulse: millimetres, centimetres at impacts
    assert!(med[1] < 1e-5, "multibody median drift {}", med[1]);
    assert!(max[1] < 0.08, "multibody drift {}", max[1]);
    assert!(max[0] < 0.1, "impulse drift {}", max[0]);
    assert!(
        med[0] > 10.0 * med[1],
        "impulse joints should drift more than multibody ones"
    );
}

/// Same parameters, same hash; a different formulation, a different trajectory.
#[test]
fn deterministic_hash() {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../web/public/motions/walk.bvh");
    let clip = load(&p);
    let desc = build("walk", &clip, &BuildOptions::default()).unwrap();
    let run = |f| {
        let mut w = pantin_core::common::physics::clip_pose::grid_world(&desc, &clip, 2, params(f))
            .unwrap();
        for _ in 0..30 {
            w.step();
        }
        w.hash()
    };
    assert_eq!(run(Formulation::Impulse), run(Formulation::Impulse));
    assert_ne!(run(Formulation::Impulse), run(Formulation::Multibody));
}

fn synthetic(joints: usize, zero_every: usize) -> String {
    let mut s = String::from("HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n");
    for i in 1..joints {
        let len = if zero_every > 0 && i % zero_every == 0 {
            0.0
        } else {
            0.1
        };
        s += &format!(
            "JOINT j{i}\n{{\n OFFSET 0 {len} 0\n CHANNELS 3 Zrotation Xrotation Yrotation\n"
        );
    }
    s += "End Site\n{\n OFFSET 0 0.1 0\n}\n";
    for _ in 1..joints {
        s += "}\n";
    }
    s += "}\nMOTION\nFrames: 2\nFrame Time: 0.0333333\n";
    let ch = 6 + 3 * (joints - 1);
    for _ in 0..2 {
        let mut line = vec!["0".to_string(); ch];
        line[1] = "1".into();
        s += &(line.join(" ") + "\n");
    }
    s
}

#[test]
fn bad_input_zero_length_bones_and_too_many_joints() {
    // zero-length bones: merged with a warning, and the ragdoll still simulates
    let b = pantin_core::common::bvh::parse(&synthetic(12, 3)).unwrap();
    let clip = Clip::from_bvh(&b);
    let d = build("zero", &clip, &BuildOptions::default()).unwrap();
    assert!(
        d.warnings.iter().any(|w| w.contains("zero-length")),
        "{:?}",
        d.warnings
    );
    assert!(
        d.len() < 12,
        "zero-length bones should not get bodies: {} bodies",
        d.len()
    );
    let mut w = RagdollWorld::new(WorldParams::default()).unwrap();
    let base = poses_at(&d, &clip, 0.0, DVec3::ZERO);
    w.add_ragdoll(&d, &base, None).unwrap();
    for _ in 0..60 {
        w.step();
    }
    assert!(w.explosion().is_none());
    // more than MAX_JOINTS: a clear refusal
    let b = pantin_core::common::bvh::parse(&synthetic(MAX_JOINTS + 1, 0)).unwrap();
    let err = build("big", &Clip::from_bvh(&b), &BuildOptions::default()).unwrap_err();
    assert!(err.contains("at most 200"), "{err}");
    // bad options and parameters
    assert!(build(
        "x",
        &clip,
        &BuildOptions {
            radius_scale: f64::NAN,
            ..Default::default()
        }
    )
    .is_err());
    assert!(RagdollWorld::new(WorldParams {
        iterations: 0,
        ..Default::default()
    })
    .is_err());
    assert!(RagdollWorld::new(WorldParams {
        dt: f64::INFINITY,
        ..Default::default()
    })
    .is_err());
}

/// A ray from above hits the ragdoll, a ray beside it the ground; a ball thrown at the chest
/// pushes it.
#[test]
fn picking_ray_and_ball() {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../web/public/motions/walk.bvh");
    let clip = load(&p);
    let desc = build("walk", &clip, &BuildOptions::default()).unwrap();
    let mut w = RagdollWorld::new(WorldParams::default()).unwrap();
    let base = poses_at(&desc, &clip, 0.0, DVec3::ZERO);
    let off = placement(&desc, &base, 0.0, 0.0, 0.0);
    let poses: Vec<_> = base.iter().map(|(p, q)| (*p + off, *q)).collect();
    w.add_ragdoll(&desc, &poses, None).unwrap();
    // no step yet: the query structures are refreshed on demand
    let chest = desc.bodies.iter().position(|b| b.name == "chest").unwrap();
    let c = w.body(0, chest).position;
    let hit = w.cast_ray(
        c + DVec3::new(0.0, 0.0, 3.0),
        DVec3::new(0.0, 0.0, -1.0),
        100.0,
    );
    assert!(
        matches!(
            hit,
            Some((pantin_core::ragdoll::Hit::Body { ragdoll: 0, .. }, _))
        ),
        "{hit:?}"
    );
    let miss = w.cast_ray(DVec3::new(5.0, 2.0, 5.0), DVec3::new(0.0, -1.0, 0.0), 100.0);
    assert!(
        matches!(miss, Some((pantin_core::ragdoll::Hit::Scenery, d)) if (d - 2.0).abs() < 1e-3),
        "{miss:?}"
    );
    let v0 = w.body(0, chest).linvel;
    w.add_ball(
        c + DVec3::new(0.0, 0.0, 1.0),
        DVec3::new(0.0, 0.0, -12.0),
        0.08,
        2.0,
    );
    for _ in 0..15 {
        w.step();
    }
    let v1 = w.body(0, chest).linvel;
    assert!(
        (v1.z - v0.z) < -0.3,
        "the ball did not push the chest: {v0} -> {v1}"
    );
}
