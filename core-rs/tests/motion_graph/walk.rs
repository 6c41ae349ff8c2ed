//! Blending and walking: the pop across transitions with and without blending, the random
//! walk's determinism, steering toward a target, foot locking against skate.

use pantin_core::motion_graph::blend;
use pantin_core::motion_graph::{MotionGraph, Walker};

use super::data::walk_graph;
use super::pantin_cli::json_of;

fn walker(g: &MotionGraph, f: impl FnOnce(&mut MotionGraph)) -> (MotionGraph, Walker) {
    let mut g = g.clone();
    f(&mut g);
    let w = Walker::new(&g);
    (g, w)
}

fn run(g: &MotionGraph, w: &mut Walker, seconds: f64) {
    let frames = (seconds / g.db.frame_time).round() as usize;
    for _ in 0..frames {
        w.advance(g);
    }
}

#[test]
fn blending_keeps_the_pop_under_twice_the_clips_own_jumps() {
    let g = walk_graph();
    let p = blend::pops(g);
    println!(
        "pop (m/frame): inside the clips {:.4}, across {} transitions blended {:.4}, cut {:.4}; worst ratio to the clips around: blended {:.2}, cut {:.2}",
        p.inside, p.transitions, p.blended, p.cut, p.ratio_blended, p.ratio_cut
    );
    assert!(p.transitions > 0);
    assert!(p.blended < 2.0 * p.inside, "{p:?}");
    assert!(p.cut > p.blended, "{p:?}");
    assert!(p.ratio_cut > p.ratio_blended, "{p:?}");
}

#[test]
fn the_random_walk_is_deterministic_per_seed() {
    let g = walk_graph();
    let hashes: Vec<String> = [7, 7, 8]
        .iter()
        .map(|&seed| {
            let (g, mut w) = walker(g, |g| g.config.seed = seed);
            run(&g, &mut w, 8.0);
            assert!(w.taken.len() > 3);
            w.hash()
        })
        .collect();
    println!("random walk hashes: {hashes:?}");
    assert_eq!(hashes[0], hashes[1]);
    assert_ne!(hashes[0], hashes[2]);
    // stepping by dt gives the same frames as frame by frame
    let (g2, mut a) = walker(g, |g| g.config.seed = 7);
    for _ in 0..480 {
        a.step(&g2, 1.0 / 60.0);
    }
    assert_eq!(a.frames, 240);
    assert_eq!(a.hash(), hashes[0]);
}

#[test]
fn steering_brings_the_walker_toward_the_target() {
    let g = walk_graph();
    for target in [[3.0, -4.0], [-5.0, 1.0]] {
        let (gs, mut s) = walker(g, |g| {
            g.config.random = false;
            g.config.target = target;
        });
        run(&gs, &mut s, 12.0);
        let (gr, mut r) = walker(g, |g| g.config.target = target);
        run(&gr, &mut r, 12.0);
        println!(
            "target {target:?}: steering {:.2} → {:.2} m (closest {:.2}); random walk ends {:.2} m away",
            s.distance_start,
            s.distance(),
            s.distance_min,
            r.distance()
        );
        assert!(s.distance_min < 0.25 * s.distance_start, "never came near");
        assert!(s.distance() < s.distance_start);
        assert!(s.distance_min < r.distance_min);
    }
}

#[test]
fn foot_locking_reduces_the_skate() {
    let g = walk_graph();
    let mut skate = Vec::new();
    for lock in [false, true] {
        let (gs, mut w) = walker(g, |g| {
            g.config.random = false;
            g.config.target = [3.0, -4.0];
            g.config.foot_lock = lock;
        });
        run(&gs, &mut w, 12.0);
        assert!(w.contact_count() > 5, "{} contacts", w.contact_count());
        skate.push(w.skate_cm());
    }
    println!(
        "foot skate while steering: {:.2} cm per contact unlocked, {:.2} locked",
        skate[0], skate[1]
    );
    assert!(skate[1] < 0.5 * skate[0], "{skate:?}");
}

#[test]
fn the_cli_walk_of_a_written_graph_gives_the_same_frames() {
    let dir = std::env::temp_dir().join(format!("pantin_mg_cli_{}", std::process::id()));
    let corpus = super::data::corpus_dir();
    let (a, b) = (
        corpus.join("cmu_02_01_walk.bvh"),
        corpus.join("cmu_12_01_walk.bvh"),
    );
    let built = json_of(&[
        "motion_graph",
        "build",
        "--bvh",
        a.to_str().unwrap(),
        "--bvh",
        b.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    let g = walk_graph();
    assert_eq!(built["transitions"], g.transitions.len());
    for args in [
        vec!["--seed", "5"],
        vec!["--target", "3,-4"],
        vec!["--seed", "9", "--foot-lock", "false"],
    ] {
        let mut all = vec![
            "motion_graph",
            "walk",
            "--graph",
            dir.to_str().unwrap(),
            "--seconds",
            "10",
        ];
        all.extend(&args);
        let out = json_of(&all);
        let (gw, mut w) = walker(g, |g| match args[0] {
            "--seed" => {
                g.config.seed = args[1].parse().unwrap();
                g.config.foot_lock = args.len() < 3;
            }
            _ => {
                g.config.random = false;
                g.config.target = [3.0, -4.0];
            }
        });
        run(&gw, &mut w, 10.0);
        assert_eq!(out["hash"], w.hash(), "pantin motion_graph walk {args:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn on_the_library_graph_steering_arrives_and_locking_holds_the_feet() {
    let g = super::data::library_graph();
    let p = blend::pops(g);
    println!(
        "library pops: worst ratio to the clips around {:.2} blended, {:.2} cut",
        p.ratio_blended, p.ratio_cut
    );
    assert!(p.ratio_cut > p.ratio_blended && p.ratio_blended < 2.0);
    for target in [[3.0, -4.0], [-4.0, 2.0]] {
        let mut skate = Vec::new();
        for lock in [false, true] {
            let (gs, mut w) = walker(g, |g| {
                g.config.random = false;
                g.config.target = target;
                g.config.foot_lock = lock;
            });
            run(&gs, &mut w, 12.0);
            assert!(
                w.distance_min < 0.5,
                "{target:?}: closest {}",
                w.distance_min
            );
            assert!(w.distance() < 0.5 * w.distance_start);
            skate.push(w.skate_cm());
        }
        println!(
            "library, target {target:?}: skate {:.2} cm per contact unlocked, {:.2} locked",
            skate[0], skate[1]
        );
        assert!(skate[1] < 0.2 * skate[0], "{skate:?}");
    }
}
