//! The indicators against independent computations.

use glam::DVec3;
use pantin_core::balance::indicators::{
    capture_point, centre_of_pressure, convex_hull, lip_omega, signed_distance, P2,
};
use pantin_core::balance::Controller;
use pantin_core::simbicon::body3d;

use super::{config, stander};

/// Gift wrapping (Jarvis march), written here: the hull's corners, counter-clockwise.
fn gift_wrap(p: &[P2]) -> Vec<P2> {
    let mut pts = p.to_vec();
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: P2, a: P2, b: P2| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    let d2 = |a: P2, b: P2| (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2);
    let start = pts[0];
    let mut hull = vec![];
    let mut cur = start;
    loop {
        hull.push(cur);
        let mut next = if pts[0] == cur { pts[1] } else { pts[0] };
        for &q in &pts {
            if q == cur {
                continue;
            }
            let c = cross(cur, next, q);
            // q is to the right of cur → next (clockwise), or collinear and farther
            if c < 0.0 || (c == 0.0 && d2(cur, q) > d2(cur, next)) {
                next = q;
            }
        }
        cur = next;
        if cur == start || hull.len() > pts.len() {
            break;
        }
    }
    hull
}

fn same_cycle(a: &[P2], b: &[P2]) -> bool {
    if a.len() != b.len() {
        return false;
    }
    let Some(k) = b.iter().position(|p| *p == a[0]) else {
        return false;
    };
    (0..a.len()).all(|i| a[i] == b[(i + k) % b.len()])
}

#[test]
fn the_hull_is_the_gift_wrapping_hull_of_random_points() {
    let mut x: u64 = 88172645463325252;
    let mut rnd = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x % 10_000) as f64 / 10_000.0 - 0.5
    };
    for n in [1, 2, 3, 4, 5, 8, 16, 40] {
        for _ in 0..50 {
            let p: Vec<P2> = (0..n).map(|_| [rnd(), rnd()]).collect();
            let (a, b) = (convex_hull(&p), gift_wrap(&p));
            assert!(same_cycle(&a, &b), "{p:?}: {a:?} vs {b:?}");
            // every point is inside or on it
            if a.len() >= 3 {
                for q in &p {
                    assert!(signed_distance(&a, *q).unwrap() >= -1e-12);
                }
            }
        }
    }
    // a square: the distance from the centre is half the side, outside it is negative
    let sq = convex_hull(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]]);
    assert_eq!(sq.len(), 4);
    assert!((signed_distance(&sq, [0.5, 0.5]).unwrap() - 0.5).abs() < 1e-12);
    assert!((signed_distance(&sq, [2.0, 0.5]).unwrap() + 1.0).abs() < 1e-12);
    assert!(signed_distance(&[], [0.0, 0.0]).is_none());
}

#[test]
fn on_the_standing_pose_the_com_is_the_mass_weighted_body_centres_and_the_polygon_the_contacts_hull(
) {
    let s = stander(config(Controller::None));
    let m = &s.w.body.model;
    // the quiet stance is the rest pose turned as a whole about the ankles by r (the feet
    // flat): a body's centre is the pelvis position plus r times the joint offsets down its
    // chain, plus its own centre offset (turned by r except on the feet)
    let r = s.stand_ankle.conjugate();
    let pelvis = DVec3::new(s.w.q[0], s.w.q[1], s.w.q[2]);
    let foot = |i: usize| i == body3d::foot(0) || i == body3d::foot(1);
    let (mut sum, mut mass) = (DVec3::ZERO, 0.0);
    for (i, b) in m.bodies.iter().enumerate() {
        let mut p = if foot(i) { b.com } else { r * b.com };
        let mut k = i;
        while k > 3 {
            p += r * m.bodies[k].origin;
            k = m.bodies[k].parent.unwrap();
        }
        sum += b.mass * (pelvis + p);
        mass += b.mass;
    }
    let com = sum / mass;
    assert!(
        (s.ind.com - com).length() < 1e-12,
        "{:?} vs {com:?}",
        s.ind.com
    );
    // ... over the middle of the soles (to 0.1 mm: the stance is set by turning the COM of
    // the rest pose rigidly, and the feet, kept flat, do not turn)
    let f = s.w.body.foot;
    let mid = s.w.ankle(0).x + 0.5 * (f.toe - f.heel);
    assert!((com.x - mid).abs() < 1e-4, "COM x {} vs {mid}", com.x);
    // after a while standing: the polygon is the hull of the contact points, the COP inside
    let mut s = stander(config(Controller::Ankle));
    let mut checked = 0;
    for _ in 0..40 {
        s.run_for(0.025);
        let pts: Vec<P2> = s.ind.contacts.iter().map(|c| c.0).collect();
        assert!(same_cycle(&s.ind.polygon, &gift_wrap(&pts)));
        if s.w.contact == [true, true] && s.ind.polygon.len() >= 3 {
            let cop = s.ind.cop.unwrap();
            let d = signed_distance(&s.ind.polygon, cop).unwrap();
            assert!(d >= -1e-9, "COP {cop:?} outside by {d} at t = {}", s.time());
            checked += 1;
        }
    }
    assert!(checked > 30, "{checked} checks with both feet down");
    // the COP is the force-weighted mean
    let c = centre_of_pressure(&[([0.0, 0.0], 1.0), ([1.0, 2.0], 3.0)]).unwrap();
    assert_eq!(c, [0.75, 1.5]);
    assert!(centre_of_pressure(&[([0.0, 0.0], 0.0)]).is_none());
}

#[test]
fn the_lip_capture_point_holds_with_the_zmp_on_it_and_diverges_as_e_to_the_omega_t_otherwise() {
    // ẍ = ω² (x − z): the linear inverted pendulum with its ZMP at z, simulated here
    let (g, h) = (9.81, 0.9);
    let w = lip_omega(g, h);
    assert!((w - (g / h).sqrt()).abs() < 1e-15);
    let dt = 1e-4;
    let run = |eps: f64, secs: f64| -> Vec<(f64, f64)> {
        let (mut x, mut v) = (0.0, 0.3);
        let z = capture_point([x, 0.0], [v, 0.0], g, h)[0] + eps;
        let mut out = vec![];
        let n = (secs / dt) as usize;
        for k in 0..n {
            // exact-enough integration (RK4)
            let f = |x: f64, v: f64| (v, w * w * (x - z));
            let (k1x, k1v) = f(x, v);
            let (k2x, k2v) = f(x + 0.5 * dt * k1x, v + 0.5 * dt * k1v);
            let (k3x, k3v) = f(x + 0.5 * dt * k2x, v + 0.5 * dt * k2v);
            let (k4x, k4v) = f(x + dt * k3x, v + dt * k3v);
            x += dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            let cp = capture_point([x, 0.0], [v, 0.0], g, h)[0];
            out.push(((k + 1) as f64 * dt, cp - z));
        }
        out
    };
    // ZMP on the capture point: it stays (and the COM converges to it)
    let on = run(0.0, 2.0);
    assert!(on.iter().all(|(_, d)| d.abs() < 1e-9), "{:?}", on.last());
    // ε off: |p_C − z| = ε e^{ωt}; the least-squares slope of log|p_C − z| is ω
    for eps in [1e-3, -2e-3] {
        let off = run(eps, 1.0);
        let (mut st, mut sy, mut stt, mut sty) = (0.0, 0.0, 0.0, 0.0);
        let n = off.len() as f64;
        for &(t, d) in &off {
            let y = d.abs().ln();
            st += t;
            sy += y;
            stt += t * t;
            sty += t * y;
        }
        let slope = (n * sty - st * sy) / (n * stt - st * st);
        let c0 = ((sy - slope * st) / n).exp();
        eprintln!("LIP ε = {eps}: growth rate {slope:.6} vs ω = {w:.6}, ε fit {c0:.3e}");
        assert!((slope / w - 1.0).abs() < 1e-4, "{slope} vs {w}");
        assert!((c0 / eps.abs() - 1.0).abs() < 1e-3);
    }
}
