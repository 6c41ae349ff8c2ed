//! The test data: CMU walks from the corpus, the motion library, graphs built from them.

use std::path::PathBuf;
use std::sync::OnceLock;

use pantin_core::motion_graph::{Config, Database, MotionGraph, Source};

pub fn corpus_dir() -> PathBuf {
    let shared = std::env::var("PANTIN_SHARED")
        .map(PathBuf::from)
        .unwrap_or_else(|_| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared"));
    let dir = shared.join("data/mocap");
    assert!(
        dir.join("MANIFEST.txt").is_file(),
        "BVH corpus not found at {} (set PANTIN_SHARED to the shared folder)",
        dir.display()
    );
    dir
}

pub fn corpus(name: &str) -> Source {
    let p = corpus_dir().join(name);
    Source {
        name: name.to_string(),
        text: std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display())),
        looped: false,
    }
}

/// The two CMU walks (subjects 02 and 12: one hierarchy, different bone lengths).
pub fn walks() -> Vec<Source> {
    vec![corpus("cmu_02_01_walk.bvh"), corpus("cmu_12_01_walk.bvh")]
}

/// The motion library's clips, looping ones flagged (index.json).
pub fn library() -> Vec<Source> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../web/public/motions");
    let index = std::fs::read_to_string(dir.join("index.json"))
        .expect("the motion library (web/public/motions, npm test's set-up writes it)");
    let v: serde_json::Value = serde_json::from_str(&index).unwrap();
    v["clips"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let f = c["file"].as_str().unwrap();
            Source {
                name: f.to_string(),
                text: std::fs::read_to_string(dir.join(f)).unwrap(),
                looped: c["loop"] == "wrap",
            }
        })
        .collect()
}

pub fn db(sources: &[Source], fps: u32) -> Database {
    Database::new(sources, fps, "uniform").unwrap()
}

/// The graph of the CMU walks at the default parameters (built once).
pub fn walk_graph() -> &'static MotionGraph {
    static G: OnceLock<MotionGraph> = OnceLock::new();
    G.get_or_init(|| {
        let c = Config::default();
        let db = db(&walks(), c.fps);
        let k = c.window_frames(db.frame_time);
        MotionGraph::build(db, &c, k).unwrap()
    })
}

/// The graph of the motion library at the default parameters (built once).
pub fn library_graph() -> &'static MotionGraph {
    static G: OnceLock<MotionGraph> = OnceLock::new();
    G.get_or_init(|| MotionGraph::from_sources(&library(), &Config::default()).unwrap())
}
