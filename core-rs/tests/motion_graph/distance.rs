//! The aligned frame distance: the closed-form alignment recovers a known ground-plane motion
//! over the whole circle, D(i, i) = 0, D is symmetric and blind to moving a clip in the ground
//! plane, the running-sum matrix equals the window-by-window one, a walk's minima sit at its
//! gait period.

use pantin_core::common::bvh;
use pantin_core::common::skeleton::Clip;
use pantin_core::motion_graph::db::Planar;
use pantin_core::motion_graph::distance::{align, naive_block, windows, Frames, Matrix};
use pantin_core::motion_graph::{DVec3, Database, Source};

use super::data::{corpus, db, walks};
use super::xorshift::Rng;

fn uniform(r: &mut Rng) -> f64 {
    (r.next() >> 11) as f64 / (1u64 << 53) as f64
}

#[test]
fn alignment_recovers_a_known_motion_over_the_whole_circle() {
    let mut r = Rng(0x5eed_1234);
    let mut worst: f64 = 0.0;
    for case in 0..200 {
        let n = 5 + r.below(40);
        let w: Vec<f64> = (0..7).map(|_| 0.2 + uniform(&mut r)).collect();
        let b: Vec<DVec3> = (0..n * 7)
            .map(|_| {
                DVec3::new(
                    4.0 * uniform(&mut r) - 2.0,
                    2.0 * uniform(&mut r),
                    4.0 * uniform(&mut r) - 2.0,
                )
            })
            .collect();
        // θ over the whole circle, |θ| > π/2 included
        let theta = (uniform(&mut r) * 2.0 - 1.0) * std::f64::consts::PI * 0.999;
        let t = Planar::new(
            theta,
            20.0 * uniform(&mut r) - 10.0,
            20.0 * uniform(&mut r) - 10.0,
        );
        let a: Vec<DVec3> = b.iter().map(|p| t.apply(*p)).collect();
        let al = align(&a, &b, &w);
        let dth = (al.theta - theta + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        let err = dth
            .abs()
            .max((al.x0 - t.x0).abs())
            .max((al.z0 - t.z0).abs());
        worst = worst.max(err);
        assert!(
            err < 1e-9,
            "case {case}: θ {theta} → {}, error {err}",
            al.theta
        );
        assert!(al.rms() < 1e-9, "case {case}: residual {}", al.rms());
    }
    println!("alignment: worst error {worst:.2e} over 200 random clouds and motions");
}

#[test]
fn distance_is_zero_on_the_diagonal_and_symmetric() {
    let d = db(&walks(), 30);
    let k = 10;
    let m = Matrix::compute(&d, k);
    let full = m.full.as_ref().unwrap();
    let n = m.size;
    for i in 0..n {
        assert!(full[i * n + i] < 1e-6, "D({i},{i}) = {}", full[i * n + i]);
        for j in 0..n {
            assert_eq!(full[i * n + j], full[j * n + i]);
        }
    }
    // the window-by-window distance, computed both ways round
    let ab = naive_block(&d, k, 0, 1);
    let ba = naive_block(&d, k, 1, 0);
    let (m0, m1) = (windows(d.clip_frames(0), k), windows(d.clip_frames(1), k));
    let mut worst: f64 = 0.0;
    for i in 0..m0 {
        for j in 0..m1 {
            worst = worst.max((ab[i * m1 + j] - ba[j * m0 + i]).abs());
        }
    }
    assert!(worst < 1e-9, "naive D(a,b) − D(b,a) up to {worst}");
}

#[test]
fn fast_matrix_equals_the_window_by_window_one() {
    let d = db(&walks(), 30);
    let mut worst: f64 = 0.0;
    for k in [2, 7, 10] {
        let f = Frames::new(&d);
        for (c1, c2) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
            let fast = f.block(&d, k, c1, c2, c1 == c2);
            let slow = naive_block(&d, k, c1, c2);
            assert_eq!(fast.len(), slow.len());
            for (a, b) in fast.iter().zip(&slow) {
                // compare D/W (m²): √ magnifies rounding near 0
                worst = worst.max((a * a - b * b).abs());
            }
        }
    }
    println!("fast vs naive: largest |ΔD/W| {worst:.2e} m²");
    assert!(
        worst < 1e-10,
        "fast and naive matrices differ by {worst} m²"
    );
}

/// The clip moved by `t` in the ground plane (file units), back to BVH text.
fn moved(src: &Source, t: &Planar) -> Source {
    let b = bvh::parse(&src.text).unwrap();
    let clip = Clip::from_bvh(&b);
    let mut out = clip.clone();
    for f in 0..clip.frames() {
        let p = t.pose(&clip.pose(f));
        let j = clip.skeleton.len();
        out.translation[f * j..(f + 1) * j].copy_from_slice(&p.translation);
        out.rotation[f * j..(f + 1) * j].copy_from_slice(&p.rotation);
    }
    Source {
        name: format!("moved_{}", src.name),
        text: out.to_bvh().to_text(),
        looped: false,
    }
}

#[test]
fn moving_a_clip_in_the_ground_plane_leaves_the_matrix_unchanged() {
    let w = walks();
    let base = Matrix::compute(&db(&w, 30), 10);
    // a turn of 2.5 rad (beyond π/2) and a shift of metres (CMU units)
    let t = Planar::new(2.5, 60.0, -130.0);
    let d2 = Database::new(&[w[0].clone(), moved(&w[1], &t)], 30, "uniform").unwrap();
    let other = Matrix::compute(&d2, 10);
    let (a, b) = (base.full.unwrap(), other.full.unwrap());
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x * x - y * y).abs())
        .fold(0.0, f64::max);
    println!("moved clip: largest |ΔD/W| {worst:.2e} m²");
    assert!(worst < 1e-9, "the matrix changed by {worst} m²");
}

/// The gait period of a walk from the autocorrelation of the left ankle's height (frames):
/// the first lag after the first zero crossing where it peaks.
fn period_from_foot(d: &Database, c: usize) -> usize {
    let leg = d.legs.unwrap()[0];
    let n = d.clip_frames(c);
    let y: Vec<f64> = (0..n).map(|f| d.cloud(c, f)[leg.ankle].y).collect();
    let mean = y.iter().sum::<f64>() / n as f64;
    let y: Vec<f64> = y.iter().map(|v| v - mean).collect();
    let ac = |lag: usize| -> f64 {
        (0..n - lag).map(|i| y[i] * y[i + lag]).sum::<f64>() / (n - lag) as f64
    };
    let mut lag = 1;
    while lag < n / 2 && ac(lag) > 0.0 {
        lag += 1;
    }
    (lag..n / 2)
        .max_by(|&a, &b| ac(a).total_cmp(&ac(b)))
        .unwrap()
}

#[test]
fn a_walk_has_minima_at_its_gait_period() {
    let d = db(&[corpus("cmu_12_01_walk.bvh")], 30);
    let k = 10;
    let p = period_from_foot(&d, 0);
    let f = Frames::new(&d);
    let b = f.block(&d, k, 0, 0, true);
    let m = windows(d.clip_frames(0), k);
    // mean distance along each diagonal b − a = lag, beyond the window
    let curve: Vec<(usize, f64)> = (k..m / 2)
        .map(|lag| {
            let s: f64 = (0..m - lag).map(|i| b[i * m + i + lag]).sum();
            (lag, s / (m - lag) as f64)
        })
        .collect();
    let best = curve.iter().min_by(|a, b| a.1.total_cmp(&b.1)).unwrap().0;
    println!("gait period: {p} frames from the ankle's autocorrelation, {best} from the distance");
    assert!(
        best.abs_diff(p) <= 2,
        "distance minimum at lag {best}, foot period {p}"
    );
    // and the transitions of that clip jump by about a period
    let mm = Matrix::compute(&d, k);
    let near = mm
        .minima
        .iter()
        .filter(|x| x.value < 0.05)
        .filter(|x| {
            let lag = x.to.abs_diff(x.from);
            (1..=3).any(|c| lag.abs_diff(c * p) <= 2)
        })
        .count();
    let all = mm.minima.iter().filter(|x| x.value < 0.05).count();
    println!("{near} of {all} minima under 5 cm jump by a whole number of periods");
    assert!(all > 0 && near * 10 >= all * 8, "{near} of {all}");
}
