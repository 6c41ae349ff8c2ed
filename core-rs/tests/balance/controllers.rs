//! The controllers under 0.2 s chest pushes, the one-foot sequence, a non-finite state.
//!
//! The push numbers are medians over 3 seeds of a small noise (±0.002 rad/s on the initial
//! joint rates, ±4 % ground stiffness), by bisection on [0, 400] N in 4 halvings (25 N
//! resolution). They are computed once and shared by the tests below.

use std::sync::OnceLock;

use pantin_core::balance::report::{largest, median, PushTest};
use pantin_core::balance::{Config, Controller, State};

use super::{body, config, stander};

const CONTROLLERS: [Controller; 5] = [
    Controller::None,
    Controller::Ankle,
    Controller::Hip,
    Controller::Step,
    Controller::Optimise,
];

/// Per controller: the largest recovered forward (+x) and backward push (N), medians.
fn pushes() -> &'static Vec<(Controller, f64, f64)> {
    static R: OnceLock<Vec<(Controller, f64, f64)>> = OnceLock::new();
    R.get_or_init(|| {
        let b = body();
        let mut t = PushTest::eight(0.2, "chest");
        t.max = 400.0;
        t.iters = 4;
        t.seeds = vec![1, 2, 3];
        let mut out = vec![];
        for c in CONTROLLERS {
            let cfg = Config {
                noise: 0.002,
                ..config(c)
            };
            let mut row = [0.0; 2];
            for (k, dir) in [0.0, 180.0].into_iter().enumerate() {
                let per: Vec<f64> = t
                    .seeds
                    .iter()
                    .map(|&s| largest(&cfg, &b, &t, dir, s).unwrap())
                    .collect();
                row[k] = median(&per);
                eprintln!("{:>8} {dir:>5}°: {per:?} N, median {}", c.name(), row[k]);
            }
            out.push((c, row[0], row[1]));
        }
        out
    })
}

fn forward(c: Controller) -> f64 {
    pushes().iter().find(|r| r.0 == c).unwrap().1
}

#[test]
fn the_pd_hold_topples_at_a_finite_sagittal_push_and_the_ankle_strategy_survives_it_and_50_n() {
    let none = forward(Controller::None);
    let ankle = forward(Controller::Ankle);
    eprintln!(
        "smallest toppling forward push, none: ({none}, {}] N",
        none + 25.0
    );
    assert!(none < 400.0, "the PD hold recovers every push up to 400 N");
    assert!(ankle > none, "ankle {ankle} N vs none {none} N");
    assert!(ankle >= 50.0, "ankle {ankle} N");
}

/// Not reached: the issue asks hip > ankle and step > hip. Here the virtual COM force of
/// the hip strategy (Jᵀ F on the waist, shoulders and planted hips, fought by the stiff PD
/// hold) adds nothing measurable at 25 N resolution, and the recovery step (IK swing under
/// the capture point, legs then held where they landed) falls at pushes the ankle strategy
/// survives: its swing unloads one foot while the push is still on, the single-foot polygon
/// is too small, and the landing pose is not re-balanced. The test asserts what happens.
#[test]
fn hip_does_not_beat_ankle_and_step_falls_earlier_the_issues_ordering_is_not_reached() {
    let (a, h, s) = (
        forward(Controller::Ankle),
        forward(Controller::Hip),
        forward(Controller::Step),
    );
    for r in pushes() {
        eprintln!(
            "push test (0.2 s, chest): {:>8} forward {} N, backward {} N",
            r.0.name(),
            r.1,
            r.2
        );
    }
    assert!(h >= a - 25.0, "hip {h} vs ankle {a}");
    assert!(
        s <= h,
        "step {s} vs hip {h}: if step now beats hip, rename this test"
    );
}

#[test]
fn optimise_is_reported_and_recovers_small_pushes() {
    let o = forward(Controller::Optimise);
    eprintln!(
        "optimise: forward {o} N (none {})",
        forward(Controller::None)
    );
    assert!(o > 0.0);
    // its objective per iteration does not grow in a quiet stance
    let mut s = stander(config(Controller::Optimise));
    s.run_for(1.0);
    let obj = &s.objective;
    assert_eq!(obj.len(), s.config.opt_iters as usize + 1);
    assert!(obj.last().unwrap() <= &(obj[0] + 1e-12), "{obj:?}");
}

/// Not reached: the issue asks for 10 s on one foot. The sequence runs (double support →
/// shift weight → lift foot → single support), but the weight shift never settles within
/// 1 cm (it moves on at its 4 s time-out) and the body falls 3.4 s into single support: the
/// stance ankle's roll gain is capped at the explicit-PD stability limit of the light foot
/// on its ground springs (kp 5.3e3 N·m/rad about x against 4.3e4 about z), too soft to hold
/// the lateral sway on one 9 cm wide sole. The test asserts what happens.
#[test]
fn one_foot_reaches_single_support_but_falls_before_10_s_not_reached() {
    let mut c = config(Controller::Ankle);
    c.one_foot = Some(0.5);
    c.one_foot_hold = 10.0;
    let mut s = stander(c);
    let mut single = 0.0;
    while s.time() < 18.0 && !s.ended() {
        s.run_for(0.1);
        if s.state == State::SingleSupport && !s.w.contact[1] {
            single += 0.1;
        }
    }
    let names: Vec<&str> = s.states.iter().map(|x| x.1.name()).collect();
    eprintln!(
        "one foot: states {:?}, {single:.1} s on the right foot, fall {:?}",
        s.states, s.fall
    );
    assert_eq!(
        names[..4],
        [
            "double_support",
            "shift_weight",
            "lift_foot",
            "single_support"
        ]
    );
    assert!(single >= 2.0, "{single} s");
    assert!(
        s.fall.is_some() && single < 10.0,
        "it now stands 10 s on one foot: rename this test ({single} s)"
    );
}

#[test]
fn a_non_finite_state_stops_the_run_and_a_run_is_deterministic() {
    let mut s = stander(config(Controller::Hip));
    s.run_for(0.2);
    let mut t = s.clone();
    t.run_for(0.3);
    let mut u = s.clone();
    u.run_for(0.3);
    assert_eq!(t.hash, u.hash);
    s.w.qd[5] = f64::NAN;
    s.step();
    assert!(
        s.stopped.as_deref().unwrap_or("").contains("non-finite"),
        "{:?}",
        s.stopped
    );
}
