//! PD tracking of the walk with the ragdoll (rapier3d): with the hand of god the mean
//! joint-angle error stays below a stated bound at the default gains (and exceeds it without
//! stiffness, so the check can fail); without the hand of god the ragdoll falls; explicit PD
//! with stiff ankles blows up at 60 Hz where rapier's motors hold.
//!
//! The bound: measured 3.13° (2 s, dt = 1/2000 s, impulse joints, default gains) on the
//! development machine; `BOUND_DEG` = 5° leaves 60 % margin for solver changes while a
//! controller that does not track (kp = 0: 25.7°) or a sign error fails it.

use pantin_core::common::bvh;
use pantin_core::pd_tracking::lab::PdLab;
use pantin_core::pd_tracking::params::PdParams;
use pantin_core::pd_tracking::JointGroup;

/// The stated bound on the mean joint-angle error of the walk at the default gains (degrees).
pub const BOUND_DEG: f64 = 5.0;

fn walk() -> bvh::Bvh {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../web/public/motions/walk.bvh"
    );
    let text =
        std::fs::read_to_string(path).expect("walk.bvh (run node scripts/motion-library.mjs)");
    bvh::parse(&text).unwrap()
}

fn run(params: PdParams, seconds: f64) -> PdLab {
    let mut lab = PdLab::new(&walk(), params).unwrap();
    let n = (seconds / lab.params.dt).round() as u64;
    lab.step(n);
    lab
}

#[test]
fn hand_of_god_tracks_the_walk_within_the_bound_at_default_gains() {
    let lab = run(PdParams::default(), 2.0);
    assert!(lab.exploded().is_none(), "{:?}", lab.exploded());
    let e = lab.stats().mean_all();
    println!("mean joint-angle error {e:.3}° over {} steps", lab.steps());
    for g in lab.groups() {
        println!("  {}: {:.3}°", g.name(), lab.stats().mean(g).unwrap());
    }
    assert!(
        e > 0.0 && e < BOUND_DEG,
        "mean error {e}° (bound {BOUND_DEG}°)"
    );
    // the hand of god holds the root near the mocap's height (0.85 m)
    assert!(lab.root_min() > 0.75, "root dropped to {}", lab.root_min());
    // every group the walk has is tracked
    for g in [
        JointGroup::Hips,
        JointGroup::Knees,
        JointGroup::Ankles,
        JointGroup::Spine,
        JointGroup::Shoulders,
        JointGroup::Elbows,
    ] {
        assert!(lab.stats().mean(g).is_some(), "{g:?}");
    }
}

#[test]
fn without_stiffness_the_same_run_misses_the_bound() {
    let mut p = PdParams::default();
    for g in JointGroup::ALL {
        p.set(&format!("kp_{}", g.name()), 0.0).unwrap();
    }
    let lab = run(p, 2.0);
    let e = lab.stats().mean_all();
    assert!(e > BOUND_DEG, "kp = 0 still tracks: {e}°");
}

#[test]
fn without_the_hand_of_god_the_ragdoll_falls() {
    let mut p = PdParams::default();
    p.set("root", 1.0).unwrap();
    let lab = run(p, 2.0);
    let start = lab.reference.world_targets(0.0, true).pose.position[0].y;
    assert!(lab.exploded().is_none(), "{:?}", lab.exploded());
    assert!(
        lab.root_min() < 0.5 * start,
        "root {start} → {} m",
        lab.root_min()
    );
}

#[test]
fn explicit_pd_needs_a_small_dt_and_the_motors_do_not() {
    let stiff = |mode: f64, dt: f64| {
        let mut p = PdParams::default();
        for (k, v) in [
            ("kp_ankles", 100.0),
            ("kd_ankles", 100.0),
            ("tau_ankles", 100.0),
            ("mode", mode),
            ("dt", dt),
        ] {
            p.set(k, v).unwrap();
        }
        p
    };
    let mut lab = PdLab::new(&walk(), stiff(0.0, 1.0 / 60.0)).unwrap();
    let worst = lab.worst_dt_limit().unwrap();
    assert!(worst.1 < 1.0 / 60.0, "{worst:?}");
    assert!(lab.step(120) < 120, "explicit PD at 60 Hz did not blow up");
    let why = lab.exploded().unwrap().to_string();
    assert!(
        why.contains("spins") || why.contains("m/s") || why.contains("finite"),
        "{why}"
    );
    assert!(
        lab.stability_hint().contains("kd"),
        "{}",
        lab.stability_hint()
    );
    let mut m = PdLab::new(&walk(), stiff(1.0, 1.0 / 60.0)).unwrap();
    assert_eq!(m.step(120), 120, "motors: {:?}", m.exploded());
    assert!(m.stats().mean_all() < 30.0);
}

#[test]
fn runs_are_deterministic_and_reset_restarts() {
    let mut a = PdLab::new(&walk(), PdParams::default()).unwrap();
    a.step(200);
    let h = a.hash().hex();
    a.reset();
    a.step(200);
    assert_eq!(a.hash().hex(), h);
    let b = run(PdParams::default(), 0.1);
    assert_eq!(b.hash().hex(), h);
    // bad parameters are refused or clamped, nothing changes
    assert!(a.set_param("kp_elbows", f64::NAN).is_err());
    assert!(a.set_param("bogus", 1.0).is_err());
    assert!(a.set_param("dt", 10.0).unwrap().is_some());
    assert_eq!(a.params.dt, 1.0 / 20.0);
}

/// A reset is a new run, whatever ran before: after motors with a physical root at 60 Hz (contacts,
/// warm-started impulses and motors in rapier's caches), resetting gives the hash of a new lab
/// with the same parameters, twice.
#[test]
fn a_reset_after_another_run_is_a_new_lab() {
    let mut p = PdParams::default();
    p.set("mode", 1.0).unwrap();
    p.set("root", 1.0).unwrap();
    p.set("dt", 1.0 / 60.0).unwrap();
    let mut fresh = PdLab::new(&walk(), p).unwrap();
    fresh.step(120);
    let h = fresh.hash().hex();
    let mut a = PdLab::new(&walk(), PdParams::default()).unwrap();
    a.step(300);
    for (k, v) in [("mode", 1.0), ("root", 1.0), ("dt", 1.0 / 60.0)] {
        a.set_param(k, v).unwrap();
    }
    for round in 0..2 {
        a.reset();
        a.step(120);
        assert_eq!(a.hash().hex(), h, "reset {round}");
    }
}

/// rapier's motors track the walk with the hand of god, and better with the mocap's rates as
/// velocity targets than damping toward rest; a low torque limit (the groups' τmax × 0.05) binds (the motors cannot
/// follow, so the error rises).
#[test]
fn motors_track_with_velocity_targets_and_respect_the_torque_limit() {
    let motors = |velocity_target: bool, tau: Option<f64>| {
        let mut p = PdParams::default();
        p.set("mode", 1.0).unwrap();
        p.set("dt", 1.0 / 240.0).unwrap();
        p.set("velocity_target", f64::from(u8::from(velocity_target)))
            .unwrap();
        if let Some(t) = tau {
            for g in JointGroup::ALL {
                p.set(&format!("tau_{}", g.name()), t).unwrap();
            }
        }
        let lab = run(p, 2.0);
        assert!(lab.exploded().is_none(), "{:?}", lab.exploded());
        lab.stats().mean_all()
    };
    let with_rates = motors(true, None);
    let toward_rest = motors(false, None);
    let weak = motors(true, Some(0.05));
    println!("motors: {with_rates:.3}° with rates, {toward_rest:.3}° toward rest, {weak:.3}° with τmax × 0.05");
    assert!(
        with_rates < BOUND_DEG,
        "motors miss the bound: {with_rates}°"
    );
    assert!(
        with_rates <= toward_rest,
        "velocity targets made tracking worse: {with_rates}° vs {toward_rest}°"
    );
    assert!(
        weak > 2.0 * with_rates,
        "τmax × 0.05 did not bind: {weak}° vs {with_rates}°"
    );
}
