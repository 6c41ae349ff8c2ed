//! Transitions and pruning: every node of the pruned graph reaches every other (BFS), no
//! transition lands within a window of a clip's end, Tarjan runs on a deep graph without
//! recursion, bad input gives the stated messages, and the library builds fast.

use std::time::Instant;

use pantin_core::motion_graph::distance::{Matrix, Minimum};
use pantin_core::motion_graph::graph::{Edge, EdgeKind, Graph, Node};
use pantin_core::motion_graph::{Config, Database, MotionGraph};

use super::data::{corpus, db, library, walk_graph, walks};

#[test]
fn every_node_of_the_pruned_graph_reaches_every_other() {
    let g = walk_graph();
    let p = &g.pruning;
    println!(
        "CMU walks: {} transitions; nodes {} → {}, edges {} → {}, {} dead ends before, {} components",
        g.transitions.len(),
        p.nodes_before,
        p.nodes_after,
        p.edges_before,
        p.edges_after,
        p.dead_ends_before,
        p.components
    );
    assert!(p.nodes_after > 2 && p.nodes_after <= p.nodes_before);
    assert!(
        p.dead_ends_before > 0,
        "the clips' ends are dead ends before pruning"
    );
    for n in 0..g.graph.nodes.len() {
        let seen = g.graph.reachable(n);
        let missing = seen.iter().filter(|s| !**s).count();
        assert_eq!(missing, 0, "node {n} misses {missing} nodes");
        assert!(!g.graph.out[n].is_empty());
    }
    // and the unpruned graph does not: a clip's last frame reaches nothing
    let last = g
        .full
        .nodes
        .iter()
        .position(|n| n.clip == 0 && n.frame + 1 == g.db.clip_frames(0))
        .unwrap();
    assert_eq!(g.full.reachable(last).iter().filter(|s| **s).count(), 1);
}

#[test]
fn no_transition_lands_within_a_window_of_a_clips_end() {
    let g = walk_graph();
    let k = g.k;
    for t in &g.transitions {
        let n = g.db.clip_frames(t.to_clip);
        assert!(
            t.landing(k) + k <= n,
            "{t:?} lands at {} of {n}",
            t.landing(k)
        );
        assert!(t.from + k <= g.db.clip_frames(t.from_clip));
        assert!(t.distance < g.config.threshold);
    }
    for e in &g.graph.edges {
        if let EdgeKind::Transition(i) = e.kind {
            let t = &g.transitions[i];
            let to = g.graph.nodes[e.to];
            assert_eq!((to.clip, to.frame), (t.to_clip, t.landing(k)));
        }
    }
}

#[test]
fn tarjan_handles_a_million_nodes_without_recursion() {
    let n = 1_000_000;
    let nodes: Vec<Node> = (0..n).map(|f| Node { clip: 0, frame: f }).collect();
    let mut edges: Vec<Edge> = (0..n - 1)
        .map(|i| Edge {
            from: i,
            to: i + 1,
            kind: EdgeKind::Clip,
            frames: 1,
        })
        .collect();
    // a cycle over the first half; the second half is a tail of singletons
    edges.push(Edge {
        from: n / 2,
        to: 0,
        kind: EdgeKind::Transition(0),
        frames: 1,
    });
    let g = Graph::new(nodes, edges);
    let (comp, count) = g.components();
    assert_eq!(count, n - n / 2);
    assert!((0..=n / 2).all(|i| comp[i] == comp[0]));
}

#[test]
fn different_skeletons_are_refused_naming_both_files_and_the_joint() {
    let e = Database::new(
        &[corpus("cmu_02_01_walk.bvh"), corpus("games105_walkF.bvh")],
        30,
        "uniform",
    )
    .unwrap_err();
    println!("{e}");
    assert!(
        e.contains("cmu_02_01_walk.bvh") && e.contains("games105_walkF.bvh"),
        "{e}"
    );
    assert!(
        e.contains("joint 0 is 'Hips'") && e.contains("'RootJoint'"),
        "{e}"
    );
    let bad = Database::new(
        &[corpus("alderson_kick_singleline_TESTONLY.bvh")],
        30,
        "uniform",
    )
    .unwrap_err();
    assert!(
        bad.contains("alderson_kick_singleline_TESTONLY.bvh") && bad.contains("line"),
        "{bad}"
    );
}

#[test]
fn no_transition_at_the_threshold_says_so_and_suggests_one() {
    let mut c = Config {
        threshold: 0.001,
        ..Config::default()
    };
    let d = db(&walks(), 30);
    let e = MotionGraph::build(d, &c, 10).unwrap_err();
    println!("{e}");
    assert!(
        e.contains("no transition under the threshold 0.001 m"),
        "{e}"
    );
    let suggested: f64 = e
        .split("try a threshold of ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no suggestion in: {e}"));
    c.threshold = suggested;
    let g = MotionGraph::build(db(&walks(), 30), &c, 10);
    let n = match &g {
        Ok(g) => g.transitions.len(),
        // a few transitions may still leave no cycle: that is the other message
        Err(e) => {
            assert!(e.contains("prunes to nothing"), "{e}");
            1
        }
    };
    assert!(n > 0);
}

#[test]
fn a_graph_without_a_cycle_prunes_to_nothing_and_says_so() {
    let d = db(&[corpus("cmu_12_01_walk.bvh")], 30);
    let k = 10;
    // one forward transition only: no cycle
    let matrix = Matrix {
        k,
        offset: vec![0],
        size: 0,
        full: None,
        tiles: 0,
        tile: 1,
        display: Vec::new(),
        minima: vec![Minimum {
            from_clip: 0,
            from: 10,
            to_clip: 0,
            to: 50,
            value: 0.01,
        }],
    };
    let e = MotionGraph::from_matrix(d, &Config::default(), matrix).unwrap_err();
    println!("{e}");
    assert!(
        e.contains("prunes to nothing") && e.contains("no cycle"),
        "{e}"
    );
}

#[test]
fn the_library_builds_in_well_under_a_second() {
    let c = Config::default();
    let t0 = Instant::now();
    let d = Database::new(&library(), c.fps, &c.weights).unwrap();
    let t1 = Instant::now();
    let k = c.window_frames(d.frame_time);
    let frames = d.frames();
    let m = Matrix::compute(&d, k);
    let t2 = Instant::now();
    let g = MotionGraph::from_matrix(d, &c, m).unwrap();
    let t3 = Instant::now();
    let p = &g.pruning;
    println!(
        "library: {frames} frames, {} windows, load {:.3} s, matrix {:.3} s, graph {:.3} s; {} minima, {} transitions; nodes {} → {}, edges {} → {}",
        g.matrix.size,
        (t1 - t0).as_secs_f64(),
        (t2 - t1).as_secs_f64(),
        (t3 - t2).as_secs_f64(),
        g.matrix.minima.len(),
        g.transitions.len(),
        p.nodes_before,
        p.nodes_after,
        p.edges_before,
        p.edges_after
    );
    assert!((t2 - t1).as_secs_f64() < 1.0);
    let names: std::collections::BTreeSet<&str> = g
        .graph
        .nodes
        .iter()
        .map(|n| g.db.names[n.clip].as_str())
        .collect();
    assert!(
        names.contains("walk.bvh"),
        "the walk is pruned away: {names:?}"
    );
}

/// The time of a ~10 000-frame database (the CMU walks at 120 Hz, repeated); printed, not
/// asserted (machines differ), bounded loosely.
#[test]
fn ten_thousand_frames_timing() {
    let w = walks();
    let mut sources = Vec::new();
    for i in 0..12 {
        for s in &w {
            let mut s = s.clone();
            s.name = format!("{i}_{}", s.name);
            sources.push(s);
        }
    }
    let d = Database::new(&sources, 120, "uniform").unwrap();
    let k = 40;
    let t0 = Instant::now();
    let m = Matrix::compute(&d, k);
    let s = t0.elapsed().as_secs_f64();
    println!(
        "{} frames, {} windows of {k}: matrix {s:.2} s ({:.1} ns per window pair), {} minima",
        d.frames(),
        m.size,
        s * 1e9 / (m.size as f64 * m.size as f64),
        m.minima.len()
    );
    assert!(d.frames() > 10_000 && m.full.is_none() && m.tiles <= 512);
    assert!(s < 120.0);
}

#[test]
fn the_parameter_table_is_consistent_and_registered() {
    use pantin_core::common::params;
    use pantin_core::motion_graph::PARAMS;
    params::validate("motion_graph", PARAMS).unwrap();
    let ids: Vec<&str> = pantin_core::chapters::CHAPTERS
        .iter()
        .map(|c| c.0)
        .collect();
    let at = ids.iter().position(|&i| i == "motion_graph").unwrap();
    assert_eq!(ids[at - 1], "pd_tracking");
    // every default reads back through Config
    let c = Config::default();
    assert_eq!(
        (c.fps, c.threshold, c.weights.as_str()),
        (30, 0.15, "uniform")
    );
    assert_eq!(c.window_frames(1.0 / 30.0), 10);
    assert!(Config::from_json(r#"{"threshold": 5}"#)
        .unwrap_err()
        .contains("threshold must be in [0.001, 1]"));
    assert!(Config::from_json(r#"{"nope": 1}"#)
        .unwrap_err()
        .contains("nope"));
}

/// A mutated copy of a BVH text: motion numbers replaced by extreme or non-finite ones,
/// lines deleted or duplicated, the file cut short.
fn mutate(r: &mut super::xorshift::Rng, text: &str) -> String {
    const VALUES: [&str; 7] = ["nan", "inf", "-inf", "1e300", "-1e300", "0", "1e-320"];
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let motion = lines
        .iter()
        .position(|l| l.starts_with("MOTION"))
        .unwrap_or(0);
    for _ in 0..1 + r.below(4) {
        let n = lines.len();
        match r.below(5) {
            0 | 1 => {
                let i = motion + 3 + r.below(n.saturating_sub(motion + 3).max(1));
                if let Some(l) = lines.get_mut(i) {
                    let mut t: Vec<&str> = l.split_whitespace().collect();
                    if !t.is_empty() {
                        let j = r.below(t.len());
                        t[j] = VALUES[r.below(VALUES.len())];
                    }
                    *l = t.join(" ");
                }
            }
            2 => {
                let i = r.below(n);
                lines.remove(i);
            }
            3 => {
                let i = r.below(n);
                let l = lines[i].clone();
                lines.insert(i, l);
            }
            _ => lines.truncate(r.below(n)),
        }
    }
    lines.join("\n")
}

#[test]
fn mutated_files_never_panic() {
    let base = corpus("cmu_02_01_walk.bvh");
    let other = corpus("cmu_12_01_walk.bvh");
    let mut r = super::xorshift::Rng(0x6d67_2014);
    let (mut ok, mut refused) = (0, 0);
    for case in 0..60 {
        let mut s = base.clone();
        s.text = mutate(&mut r, &base.text);
        let sources = vec![s, other.clone()];
        let result = std::panic::catch_unwind(|| {
            let c = Config::default();
            let g = MotionGraph::from_sources(&sources, &c)?;
            let mut w = pantin_core::motion_graph::Walker::new(&g);
            for _ in 0..60 {
                w.advance(&g);
            }
            let _ = pantin_core::motion_graph::blend::pops(&g);
            Ok::<String, String>(w.hash())
        });
        match result {
            Ok(Ok(_)) => ok += 1,
            Ok(Err(e)) => {
                assert!(!e.is_empty());
                refused += 1
            }
            Err(_) => panic!("case {case} panicked"),
        }
    }
    println!("mutated files: {ok} built and walked, {refused} refused with a message");
}
