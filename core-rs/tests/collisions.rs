//! Collisions chapter: restitution and rebound heights, ground non-penetration, the penalty
//! contact's energy and blow-up, thin-wall tunnelling with discrete vs swept detection,
//! state I/O and determinism.

use pantin_core::collisions::{
    CollisionLab, CollisionParams, Detection, LaneKind, Response, LANES, LANE_KINDS, STATE_LEN,
};

const PENALTY: usize = 0;
const PROJECTION: usize = 1;
const TOI: usize = 2;
const DISCRETE: usize = 3;
const SWEPT: usize = 4;

/// Steps until `lane` has `contacts` ground contacts (at most `max_steps`); returns the lab.
fn run_until_contacts(
    p: CollisionParams,
    lane: usize,
    contacts: u64,
    max_steps: u64,
) -> CollisionLab {
    let mut lab = CollisionLab::new(p).unwrap();
    let mut n = 0;
    while lab.contacts(lane).unwrap() < contacts {
        lab.step(1);
        n += 1;
        assert!(
            n <= max_steps,
            "lane {lane}: no contact {contacts} within {max_steps} steps"
        );
    }
    lab
}

#[test]
fn lanes_are_laid_out_as_documented() {
    assert_eq!(LANE_KINDS[PENALTY], LaneKind::Ground(Response::Penalty));
    assert_eq!(
        LANE_KINDS[PROJECTION],
        LaneKind::Ground(Response::Projection)
    );
    assert_eq!(LANE_KINDS[TOI], LaneKind::Ground(Response::TimeOfImpact));
    assert_eq!(LANE_KINDS[DISCRETE], LaneKind::Wall(Detection::Discrete));
    assert_eq!(LANE_KINDS[SWEPT], LaneKind::Wall(Detection::Swept));
    let p = CollisionParams::default();
    let lab = CollisionLab::new(p).unwrap();
    let s = lab.state();
    assert_eq!(s.len(), STATE_LEN);
    assert_eq!(s.len(), 38);
    assert_eq!(&s[0..9], &[-1.5, 2.0, 0.0, 0.0, 2.0, 0.0, 1.5, 2.0, 0.0]);
    assert_eq!(&s[9..15], &[-3.0, 1.0, 2.0, -3.0, 1.0, 3.0]);
    assert_eq!(&s[15..24], &[0.0; 9]);
    assert_eq!(&s[24..30], &[30.0, 0.0, 0.0, 30.0, 0.0, 0.0]);
    // E = m g h0 for the dropped particles, ½ m u² for the wall lanes
    assert_eq!(s[30], 9.81 * 2.0);
    assert_eq!(s[34], 0.5 * 900.0);
    assert_eq!(&s[35..38], &[0.0, 0.0, 0.0]);
}

#[test]
fn time_of_impact_rebound_is_r_squared_h() {
    // the first rebound of the time-of-impact lane reaches r² h0 (to 1%; in fact ~1e-5,
    // the apex being sampled once per step)
    for r in [0.3, 0.5, 0.8, 0.95] {
        let p = CollisionParams {
            r,
            ..Default::default()
        };
        let lab = run_until_contacts(p, TOI, 2, 10_000);
        let h = lab.last_rebound(TOI).unwrap();
        let expected = r * r * p.h0;
        let rel = (h - expected).abs() / expected;
        assert!(
            rel < 0.01,
            "r = {r}: rebound {h}, r² h0 = {expected} (rel. error {rel:.2e})"
        );
        assert!(
            rel < 1e-4,
            "r = {r}: TOI rebound error {rel:.2e} larger than the sampling error"
        );
    }
}

#[test]
fn projection_rebound_is_r_squared_h_only_at_small_dt() {
    // Projection loses the penetration of the contact step (the particle is put back on the
    // ground instead of bouncing inside the step) and symplectic Euler's O(dt) energy error:
    // measured relative errors of the first rebound against r² h0 (h0 = 2 m):
    //   dt = 1/240: r 0.3 −2.5%, r 0.5 −1.6%, r 0.8 −1.1%, r 0.95 −1.0%
    //   dt = 1/1000: r 0.3 −0.38%, r 0.5 −0.17%, r 0.8 −0.055%, r 0.95 −0.024%
    // The time-of-impact lane is at ~1e-6 at both.
    for (dt, tol) in [(1.0 / 1000.0, 0.005), (1.0 / 240.0, 0.03)] {
        for r in [0.3, 0.5, 0.8, 0.95] {
            let p = CollisionParams {
                r,
                dt,
                ..Default::default()
            };
            let lab = run_until_contacts(p, PROJECTION, 2, 100_000);
            let h = lab.last_rebound(PROJECTION).unwrap();
            let rel = (h - r * r * p.h0) / (r * r * p.h0);
            assert!(
                rel.abs() < tol,
                "projection, dt = {dt}, r = {r}: rel. error {rel:.3e}"
            );
            // it always rebounds too low: the penetration is lost, never gained
            assert!(
                rel < 0.0,
                "projection rebound above r² h0 at dt = {dt}, r = {r}"
            );
        }
    }
    // and the error shrinks with dt
    let err = |dt: f64| {
        let p = CollisionParams {
            r: 0.5,
            dt,
            ..Default::default()
        };
        let lab = run_until_contacts(p, PROJECTION, 2, 100_000);
        (lab.last_rebound(PROJECTION).unwrap() / (0.25 * p.h0) - 1.0).abs()
    };
    assert!(err(1.0 / 2000.0) < err(1.0 / 240.0) / 4.0);
}

#[test]
fn no_particle_below_ground_after_projection_and_toi_steps() {
    for (r, friction, dt) in [
        (0.8, 0.0, 1.0 / 240.0),
        (0.3, 0.5, 1.0 / 60.0),
        (1.0, 0.1, 0.01),
        (0.0, 1.0, 1.0 / 240.0),
    ] {
        let p = CollisionParams {
            r,
            friction,
            dt,
            ..Default::default()
        };
        let mut lab = CollisionLab::new(p).unwrap();
        // give them a sideways velocity too
        let mut s = lab.state();
        s[15 + 3 * PROJECTION] = 1.0;
        s[15 + 3 * TOI] = -1.0;
        lab.set_state(&s).unwrap();
        for _ in 0..3000 {
            lab.step(1);
            for lane in [PROJECTION, TOI] {
                let y = lab.particle(lane).unwrap().p[1];
                assert!(
                    y >= 0.0,
                    "lane {lane} below ground: y = {y} (r {r}, dt {dt})"
                );
            }
        }
        assert!(lab.broken(PROJECTION).is_none() && lab.broken(TOI).is_none());
        if r < 1.0 {
            // the time-of-impact lane comes to rest exactly on the ground
            let q = lab.particle(TOI).unwrap();
            assert_eq!((q.p[1], q.v[1]), (0.0, 0.0), "TOI lane not at rest (r {r})");
            assert_eq!(lab.energy(TOI).unwrap(), 0.5 * q.v[0] * q.v[0] * p.mass);
        }
        // friction slowed the sideways motion at every impact
        let vx = lab.particle(TOI).unwrap().v[0];
        if friction > 0.0 {
            assert!(vx.abs() < 1.0, "friction {friction} left vx = {vx}");
        } else {
            assert_eq!(vx, -1.0);
        }
    }
}

#[test]
fn toi_energy_is_exact_between_impacts() {
    // free flight is exact ballistic motion: E = ½ m v² + m g y stays m g h0 to rounding
    // until the first impact, then r² of it
    let p = CollisionParams::default();
    let mut lab = CollisionLab::new(p).unwrap();
    let e0 = p.mass * p.g * p.h0;
    while lab.contacts(TOI).unwrap() == 0 {
        let e = lab.energy(TOI).unwrap();
        assert!(
            (e - e0).abs() < 1e-12 * e0,
            "E = {e} before impact, E0 = {e0}"
        );
        lab.step(1);
    }
    let e = lab.energy(TOI).unwrap();
    assert!(
        (e - p.r * p.r * e0).abs() < 1e-12 * e0,
        "E after impact {e}, r² E0 = {}",
        p.r * p.r * e0
    );
}

#[test]
fn penalty_contact_is_nearly_elastic_without_damping_and_explodes_when_too_stiff() {
    // c_pen = 0: the restitution that emerges is close to 1 (energy including ½ k d² is kept
    // by symplectic Euler up to an O(ω_pen dt) oscillation during contact)
    let p = CollisionParams::default();
    let lab = run_until_contacts(p, PENALTY, 2, 10_000);
    let h = lab.last_rebound(PENALTY).unwrap();
    assert!(
        (h / p.h0 - 1.0).abs() < 0.05,
        "undamped penalty rebound {h}, h0 = {}",
        p.h0
    );
    // ... and bounded over many bounces
    let mut lab = CollisionLab::new(p).unwrap();
    let e0 = p.mass * p.g * p.h0;
    for _ in 0..20 {
        lab.step(600);
        let e = lab.energy(PENALTY).unwrap();
        assert!(
            e < 1.3 * e0 && e > 0.7 * e0,
            "penalty energy {e} strayed from {e0}"
        );
    }
    // c_pen > 0 dissipates: a restitution below 1 emerges
    let damped = CollisionParams {
        c_pen: 20.0,
        ..Default::default()
    };
    let lab = run_until_contacts(damped, PENALTY, 2, 10_000);
    let h = lab.last_rebound(PENALTY).unwrap();
    assert!(h < 0.9 * p.h0 && h > 0.0, "damped penalty rebound {h}");
    // too stiff for dt: ω_pen dt = √(k/m) dt > 2 makes symplectic Euler unstable: runaway
    let stiff = CollisionParams {
        k_pen: 1e7,
        ..Default::default()
    };
    let mut lab = CollisionLab::new(stiff).unwrap();
    lab.step(2000);
    let (t, step) = lab
        .broken(PENALTY)
        .expect("a too stiff penalty contact must explode");
    assert!(t > 0.5 && step < 2000);
    let q = *lab.particle(PENALTY).unwrap();
    assert!(
        q.p.iter().chain(&q.v).all(|x| x.is_finite()),
        "broken state must stay finite"
    );
    lab.step(10);
    assert_eq!(
        *lab.particle(PENALTY).unwrap(),
        q,
        "a broken particle is frozen"
    );
    assert!(lab.broken(PROJECTION).is_none() && lab.broken(TOI).is_none());
}

/// Whether the first pass of a wall lane from x = −3 at speed u jumps over the slab:
/// positions −3 + k u dt; the discrete test sees the slab only if one lies strictly inside.
fn first_pass_tunnels(p: &CollisionParams) -> bool {
    let step = p.wall_u * p.dt;
    let mut x = -3.0;
    while x <= p.wall_x {
        x += step;
    }
    x >= p.wall_x + p.wall_w
}

#[test]
fn discrete_detection_tunnels_when_u_dt_exceeds_w_and_swept_never_does() {
    // (u, dt, w, wall_x): u dt / w from 0.4 to 10
    let cases = [
        (30.0, 1.0 / 240.0, 0.05, 1.01),
        (30.0, 1.0 / 120.0, 0.05, 1.0),
        (100.0, 1.0 / 240.0, 0.1, 1.3),
        (13.0, 1.0 / 60.0, 0.1, 0.77),
        (20.0, 1.0 / 240.0, 0.05, 1.0),
        (60.0, 1.0 / 60.0, 0.1, 2.0),
        (5.0, 1.0 / 240.0, 0.05, 1.0),
        (11.9, 1.0 / 240.0, 0.05, 1.0),
    ];
    let mut tunnelling_cases = 0;
    for (u, dt, w, wall_x) in cases {
        let p = CollisionParams {
            wall_u: u,
            dt,
            wall_w: w,
            wall_x,
            ..Default::default()
        };
        let predicted = first_pass_tunnels(&p);
        // the first pass: until the swept particle has come back to x < −2
        let mut lab = CollisionLab::new(p).unwrap();
        let mut n = 0;
        while !(lab.particle(SWEPT).unwrap().v[0] < 0.0 && lab.particle(SWEPT).unwrap().p[0] < -2.0)
        {
            lab.step(1);
            n += 1;
            assert!(n < 100_000);
        }
        let first = lab.tunnel_count_discrete();
        assert_eq!(
            first > 0,
            predicted,
            "u {u}, dt {dt}, w {w}: discrete tunnelled {first} times, predicted {predicted}"
        );
        if u * dt > w {
            tunnelling_cases += usize::from(predicted);
        } else {
            assert!(!predicted, "u dt < w can never jump over the slab");
        }
        // long run: the swept lane never tunnels, the discrete one only when u dt > w
        lab.step(20_000);
        assert_eq!(
            lab.tunnel_count_swept(),
            0,
            "swept tunnelled (u {u}, dt {dt}, w {w})"
        );
        if u * dt < w {
            assert_eq!(
                lab.tunnel_count_discrete(),
                0,
                "discrete tunnelled with u dt < w (u {u}, dt {dt})"
            );
        }
        assert!(lab.broken(DISCRETE).is_none() && lab.broken(SWEPT).is_none());
        // the swept particle is always outside the slab, on the side it started (left)
        let x = lab.particle(SWEPT).unwrap().p[0];
        assert!(
            x <= p.wall_x,
            "swept particle at x = {x}, slab at {}",
            p.wall_x
        );
    }
    assert!(
        tunnelling_cases >= 4,
        "too few cases exercised tunnelling: {tunnelling_cases}"
    );
}

#[test]
fn default_scene_shows_tunnelling() {
    // u dt = 30/240 = 0.125 m > w = 0.05 m: the discrete particle lands on x = 1.0 (the face,
    // not inside) and then on 1.125: it passes through; the swept one bounces at 1.0
    let mut lab = CollisionLab::new(CollisionParams::default()).unwrap();
    lab.step(40);
    assert_eq!(lab.tunnel_count_discrete(), 1);
    assert_eq!(lab.tunnel_count_swept(), 0);
    assert!(lab.particle(DISCRETE).unwrap().p[0] > 1.05);
    let q = lab.particle(SWEPT).unwrap();
    assert!(
        q.p[0] < 1.0 && q.v[0] == -0.8 * 30.0,
        "swept lane: x {}, vx {}",
        q.p[0],
        q.v[0]
    );
    // the launchers keep the scene going at speed u
    lab.step(10_000);
    for lane in [DISCRETE, SWEPT] {
        let vx = lab.particle(lane).unwrap().v[0].abs();
        assert!(vx == 30.0 || vx == 24.0, "lane {lane} speed {vx}");
    }
}

#[test]
fn set_state_validates_and_round_trips() {
    let mut lab = CollisionLab::new(CollisionParams::default()).unwrap();
    lab.step(123);
    let s = lab.state();
    let mut other = CollisionLab::new(CollisionParams::default()).unwrap();
    other.set_state(&s).unwrap();
    assert_eq!(other.state(), s);
    lab.step(50);
    other.step(50);
    assert_eq!(lab.state(), other.state(), "same state, same future");
    let before = other.state();
    let err = other.set_state(&s[..37]).unwrap_err();
    assert!(err.contains("38 entries"), "{err}");
    let mut bad = s.clone();
    bad[16] = f64::INFINITY;
    let err = other.set_state(&bad).unwrap_err();
    assert!(
        err.contains("entry 16") && err.contains("not finite"),
        "{err}"
    );
    let mut bad = s.clone();
    bad[36] = 1.5;
    assert!(other.set_state(&bad).unwrap_err().contains("whole number"));
    bad[36] = -1.0;
    assert!(other.set_state(&bad).is_err());
    assert_eq!(
        other.state(),
        before,
        "a rejected state must leave the lab unchanged"
    );
    // a particle set below ground is lifted by projection / time of impact at the next step
    let mut s2 = s.clone();
    s2[3 * PROJECTION + 1] = -0.3;
    s2[3 * TOI + 1] = -0.3;
    other.set_state(&s2).unwrap();
    other.step(1);
    assert!(other.particle(PROJECTION).unwrap().p[1] >= 0.0);
    assert!(other.particle(TOI).unwrap().p[1] >= 0.0);
}

#[test]
fn bad_parameters_are_rejected_with_a_message() {
    let ok = CollisionParams::default();
    assert!(ok.validate().is_ok());
    let bad = [
        CollisionParams { dt: 0.0, ..ok },
        CollisionParams { r: 1.5, ..ok },
        CollisionParams { k_pen: -1.0, ..ok },
        CollisionParams {
            friction: f64::NAN,
            ..ok
        },
        CollisionParams { mass: 0.0, ..ok },
        CollisionParams { wall_x: -3.5, ..ok },
        CollisionParams { wall_w: 0.0, ..ok },
        CollisionParams { g: -9.81, ..ok },
    ];
    for p in bad {
        let err = CollisionLab::new(p).unwrap_err();
        assert!(err.contains("must be"), "{err}");
    }
    assert!(CollisionParams::from_slice(&[1.0; 3])
        .unwrap_err()
        .contains("12"));
    let arr = ok.to_array();
    assert_eq!(CollisionParams::from_slice(&arr).unwrap(), ok);
    // set_params keeps the state, and refuses bad parameters
    let mut lab = CollisionLab::new(ok).unwrap();
    lab.step(100);
    let s = lab.state();
    assert!(lab.set_params(CollisionParams { r: -0.1, ..ok }).is_err());
    lab.set_params(CollisionParams { r: 0.5, ..ok }).unwrap();
    assert_eq!(
        lab.state()[..35],
        s[..35],
        "set_params must keep positions and velocities"
    );
    assert_eq!(lab.params().r, 0.5);
    assert!(lab.max_rebound(3).is_none() && lab.last_rebound(7).is_none());
    assert!(lab.broken(5).is_none() && lab.energy(5).is_none());
}

#[test]
fn same_inputs_give_the_same_trace_hash() {
    let run = |r: f64| {
        let mut lab = CollisionLab::new(CollisionParams {
            r,
            c_pen: 3.0,
            friction: 0.2,
            ..Default::default()
        })
        .unwrap();
        lab.step(2000);
        (lab.trace_hash(), lab.state())
    };
    let (a, sa) = run(0.7);
    let (b, sb) = run(0.7);
    assert_eq!(a, b);
    assert_eq!(sa, sb);
    assert_ne!(a, run(0.70000001).0);
    assert_eq!(LANES, 5);
}

#[test]
fn hold_moves_one_lane_only_and_restarts_its_arc() {
    let mut lab = CollisionLab::new(CollisionParams::default()).unwrap();
    lab.step(400);
    let before = lab.state();
    lab.hold(PROJECTION, [0.5, 3.0, before[3 * PROJECTION + 2]])
        .unwrap();
    let after = lab.state();
    for (i, (a, b)) in before.iter().zip(&after).enumerate() {
        let lane_p = (3 * PROJECTION..3 * PROJECTION + 3).contains(&i);
        let lane_v = (15 + 3 * PROJECTION..15 + 3 * PROJECTION + 3).contains(&i);
        let energy = i == 30 + PROJECTION;
        if !(lane_p || lane_v || energy) {
            assert_eq!(
                a, b,
                "entry {i} changed though only lane {PROJECTION} is held"
            );
        }
    }
    assert_eq!(after[3 * PROJECTION + 1], 3.0);
    assert_eq!(
        &after[15 + 3 * PROJECTION..15 + 3 * PROJECTION + 3],
        &[0.0; 3]
    );
    assert_eq!(
        lab.max_rebound(PROJECTION),
        Some(3.0),
        "the arc restarts at the held height"
    );
    assert_eq!(lab.last_rebound(PROJECTION), None);
    // below ground is clamped; bad lanes and non-finite points are refused, changing nothing
    lab.hold(TOI, [0.0, -1.0, 0.0]).unwrap();
    assert_eq!(lab.particle(TOI).unwrap().p[1], 0.0);
    let s = lab.state();
    assert!(lab
        .hold(DISCRETE, [0.0; 3])
        .unwrap_err()
        .contains("ground lanes"));
    assert!(lab
        .hold(PENALTY, [f64::NAN, 1.0, 0.0])
        .unwrap_err()
        .contains("not finite"));
    assert_eq!(lab.state(), s);
}
