//! `pantin motion_graph ...`: build a graph from BVH files or the motion library, walk it, and
//! the distance matrix alone for the oracle. `bin/pantin.rs` only dispatches here.

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde_json::{json, Value};

use super::blend;
use super::db::{Database, Planar, Source};
use super::distance::Matrix;
use super::graph::{build_graph, prune, EdgeKind, MotionGraph, Transition};
use super::walk::Walker;
use super::Config;
use crate::common::cli::{emit, options_with_flags, run_error, usage, usage_error, CliResult};

/// Help text of the subcommand (included in `pantin help`).
pub const HELP: &str = "\
  pantin motion_graph build [--bvh FILE ...] [--library] [--library-dir DIR] [--fps N]
                            [--window K | --window Ss] [--threshold T] [--weights W] --out DIR
      Builds a motion graph (Kovar, Gleicher & Pighin 2002) from BVH files of one skeleton
      (--bvh, repeated) and/or the motion library's clips (--library: web/public/motions,
      index.json; looping clips unrolled to two cycles). --window: K frames, or S seconds
      with a trailing s (default: the window parameter, 1/3 s); --fps 0 keeps the files' rate.
      Writes DIR/distance.npy (windows × windows, RMS aligned distance in m, float64) up to
      3000 windows, else DIR/distance_tiles.npy (the display matrix: minimum over square
      tiles), DIR/transitions.json, DIR/graph.json (sources, parameters, nodes, edges,
      component sizes, counts before and after pruning), and prints a summary JSON: frames,
      clips, k, windows, seconds {load, matrix, graph}, minima, transitions, pruning {nodes,
      edges, dead ends before; components; nodes, edges after}, pops {inside, blended, cut}
      (m per frame). Exit 1 when no transition is under the threshold (the message suggests
      one) or the graph prunes to nothing.

  pantin motion_graph walk --graph DIR [--seconds S] [--seed N] [--target X,Z]
                           [--curvature K] [--foot-lock true|false] [--blend true|false]
      Walks the graph DIR built (the sources are read again): a seeded random walk, or
      steering toward the ground point (X, Z) in m with --target. Prints JSON: frames, edges
      taken (edge, kind, clip, frame, to clip, to frame), distance {start, end, min} to the
      target (m), pop {transition, clip} (largest joint jump per frame, m), skate
      {cm_per_contact, contacts}, and hash (FNV-1a of every frame's positions).

  pantin motion_graph matrix --bvh FILE [--bvh FILE ...] [--fps N] [--window K] [--weights W]
                             --out FILE.npy
      The distance matrix alone (whole, up to 3000 windows), as float64 .npy; prints JSON
      {size, k, frame_time, clips: [{name, frames, first_window}], seconds}.
";

type R<T> = CliResult<T>;

/// Splits the repeated `--bvh FILE` / `--bvh=FILE` out of the arguments.
fn take_bvh(args: &[String]) -> R<(Vec<String>, Vec<String>)> {
    let (mut files, mut rest) = (Vec::new(), Vec::new());
    let mut i = 0;
    while i < args.len() {
        if args[i] == "--bvh" {
            let Some(f) = args.get(i + 1) else {
                return usage("option --bvh needs a value");
            };
            files.push(f.clone());
            i += 2;
        } else if let Some(f) = args[i].strip_prefix("--bvh=") {
            files.push(f.to_string());
            i += 1;
        } else {
            rest.push(args[i].clone());
            i += 1;
        }
    }
    Ok((files, rest))
}

fn library_dir(given: Option<&str>) -> R<PathBuf> {
    let candidates: Vec<PathBuf> = match given {
        Some(d) => vec![PathBuf::from(d)],
        None => vec![
            PathBuf::from("web/public/motions"),
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../web/public/motions"),
        ],
    };
    candidates
        .into_iter()
        .find(|d| d.join("index.json").is_file())
        .ok_or_else(|| {
            run_error("the motion library (web/public/motions/index.json) is missing: npm run setup writes it")
        })
}

/// The library's clips (in index.json order): (path, looped).
fn library(dir: &Path) -> R<Vec<(PathBuf, bool)>> {
    let p = dir.join("index.json");
    let text = std::fs::read_to_string(&p)
        .map_err(|e| run_error(format!("cannot read {}: {e}", p.display())))?;
    let v: Value =
        serde_json::from_str(&text).map_err(|e| run_error(format!("{}: {e}", p.display())))?;
    let clips = v["clips"]
        .as_array()
        .ok_or_else(|| run_error(format!("{}: no clips", p.display())))?;
    Ok(clips
        .iter()
        .filter_map(|c| {
            let f = c["file"].as_str()?;
            Some((dir.join(f), c["loop"].as_str() == Some("wrap")))
        })
        .collect())
}

fn read_sources(files: &[(PathBuf, bool)]) -> R<Vec<Source>> {
    files
        .iter()
        .map(|(p, looped)| {
            let text = std::fs::read_to_string(p)
                .map_err(|e| run_error(format!("cannot read {}: {e}", p.display())))?;
            Ok(Source {
                name: p.file_name().map_or(p.display().to_string(), |n| {
                    n.to_string_lossy().into_owned()
                }),
                text,
                looped: *looped,
            })
        })
        .collect()
}

/// `--window K` (frames) or `--window Ss` (seconds): the window in frames at `ft` s per frame.
fn window_frames(v: Option<&str>, config: &Config, ft: f64) -> R<usize> {
    match v {
        None => Ok(config.window_frames(ft)),
        Some(s) => {
            let k = if let Some(sec) = s.strip_suffix('s') {
                let x: f64 = sec
                    .parse()
                    .map_err(|_| usage_error(format!("--window: bad number '{s}'")))?;
                (x / ft).round()
            } else {
                s.parse::<f64>()
                    .map_err(|_| usage_error(format!("--window: bad number '{s}'")))?
            };
            if !(2.0..=10_000.0).contains(&k) || k.fract() != 0.0 {
                return usage(format!(
                    "--window must give a whole number of frames in [2, 10000], got {s}"
                ));
            }
            Ok(k as usize)
        }
    }
}

fn set(config: &mut Config, name: &str, v: Value) -> R<()> {
    config.set_value(name, &v).map_err(usage_error)
}

fn num_value(s: &str, name: &str) -> R<Value> {
    s.parse::<f64>()
        .map(Value::from)
        .map_err(|_| usage_error(format!("--{name}: bad number '{s}'")))
}

fn bool_value(s: &str, name: &str) -> R<Value> {
    match s {
        "true" | "on" | "1" => Ok(Value::Bool(true)),
        "false" | "off" | "0" => Ok(Value::Bool(false)),
        _ => usage(format!("--{name} takes true or false, got '{s}'")),
    }
}

/// Writes a float64 `.npy` array.
pub fn write_npy(path: &Path, shape: &[usize], data: &[f64]) -> R<()> {
    let dims: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
    let shape_s = if dims.len() == 1 {
        format!("({},)", dims[0])
    } else {
        format!("({})", dims.join(", "))
    };
    let mut header = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': {shape_s}, }}");
    let total = 10 + header.len() + 1;
    header.push_str(&" ".repeat(total.div_ceil(64) * 64 - total));
    header.push('\n');
    let mut bytes = Vec::with_capacity(10 + header.len() + 8 * data.len());
    bytes.extend_from_slice(b"\x93NUMPY\x01\x00");
    bytes.extend_from_slice(&(header.len() as u16).to_le_bytes());
    bytes.extend_from_slice(header.as_bytes());
    for x in data {
        bytes.extend_from_slice(&x.to_le_bytes());
    }
    std::fs::write(path, bytes)
        .map_err(|e| run_error(format!("cannot write {}: {e}", path.display())))
}

fn write_json(path: &Path, v: &Value) -> R<()> {
    std::fs::write(path, v.to_string() + "\n")
        .map_err(|e| run_error(format!("cannot write {}: {e}", path.display())))
}

fn config_json(c: &Config) -> Value {
    json!({
        "fps": c.fps, "window": c.window, "threshold": c.threshold, "weights": c.weights,
        "blend": c.blend, "contact_height": c.contact_height, "contact_speed": c.contact_speed,
        "lock_release": c.lock_release,
    })
}

fn transition_json(t: &Transition, k: usize, db: &Database) -> Value {
    let bits: Vec<String> = [t.align.theta, t.align.x0, t.align.z0]
        .iter()
        .map(|x| format!("{:016x}", x.to_bits()))
        .collect();
    json!({
        "from_clip": t.from_clip, "from": t.from, "to_clip": t.to_clip, "to": t.to,
        "landing": t.landing(k), "distance": t.distance,
        "theta": t.align.theta, "x0": t.align.x0, "z0": t.align.z0,
        // the exact bits, for `walk` (JSON decimals need not round-trip in every parser)
        "align_bits": bits,
        "from_name": db.names[t.from_clip], "to_name": db.names[t.to_clip],
    })
}

/// Runs `pantin motion_graph <args>`.
pub fn run(args: &[String]) -> R<()> {
    let Some(cmd) = args.first() else {
        return usage("motion_graph needs a command: build, walk or matrix");
    };
    match cmd.as_str() {
        "build" => build(&args[1..]),
        "walk" => walk(&args[1..]),
        "matrix" => matrix(&args[1..]),
        other => usage(format!(
            "unknown motion_graph command '{other}' (expected build, walk, matrix or params)"
        )),
    }
}

fn load_db(files: &[(PathBuf, bool)], config: &Config) -> R<Database> {
    let sources = read_sources(files)?;
    Database::new(&sources, config.fps, &config.weights).map_err(run_error)
}

fn build(args: &[String]) -> R<()> {
    let (bvh, rest) = take_bvh(args)?;
    let o = options_with_flags(
        &rest,
        &[
            "library",
            "library-dir",
            "fps",
            "window",
            "threshold",
            "weights",
            "out",
        ],
        &["library"],
        "motion_graph build",
    )?;
    let Some(out) = o.get("out") else {
        return usage("motion_graph build needs --out DIR");
    };
    let mut config = Config::default();
    if let Some(v) = o.get("fps") {
        set(&mut config, "fps", num_value(v, "fps")?)?;
    }
    if let Some(v) = o.get("threshold") {
        set(&mut config, "threshold", num_value(v, "threshold")?)?;
    }
    if let Some(v) = o.get("weights") {
        set(&mut config, "weights", Value::from(v))?;
    }
    let mut files: Vec<(PathBuf, bool)> = Vec::new();
    if o.has("library") || o.has("library-dir") {
        files.extend(library(&library_dir(o.get("library-dir"))?)?);
    }
    files.extend(bvh.iter().map(|f| (PathBuf::from(f), false)));
    if files.is_empty() {
        return usage("motion_graph build needs --bvh FILE (repeated) or --library");
    }
    let t0 = Instant::now();
    let db = load_db(&files, &config)?;
    let k = window_frames(o.get("window"), &config, db.frame_time)?;
    super::distance::check_size(&db, k).map_err(run_error)?;
    let t1 = Instant::now();
    let m = Matrix::compute(&db, k);
    let t2 = Instant::now();
    let dir = PathBuf::from(out);
    std::fs::create_dir_all(&dir)
        .map_err(|e| run_error(format!("cannot create {}: {e}", dir.display())))?;
    let matrix_file = if let Some(f) = &m.full {
        write_npy(&dir.join("distance.npy"), &[m.size, m.size], f)?;
        "distance.npy"
    } else {
        let d: Vec<f64> = m.display.iter().map(|&x| f64::from(x)).collect();
        write_npy(&dir.join("distance_tiles.npy"), &[m.tiles, m.tiles], &d)?;
        "distance_tiles.npy"
    };
    let (size, tiles, tile, minima) = (m.size, m.tiles, m.tile, m.minima.len());
    let frames = db.frames();
    let clips = db.clips.len();
    let mg = MotionGraph::from_matrix(db, &config, m).map_err(run_error)?;
    let t3 = Instant::now();
    let pops = blend::pops(&mg);
    let db = &mg.db;
    let transitions: Vec<Value> = mg
        .transitions
        .iter()
        .map(|t| transition_json(t, k, db))
        .collect();
    write_json(
        &dir.join("transitions.json"),
        &json!({ "k": k, "transitions": transitions }),
    )?;
    let p = &mg.pruning;
    let pruning = json!({
        "nodes_before": p.nodes_before, "edges_before": p.edges_before,
        "transitions_before": p.transitions_before, "dead_ends_before": p.dead_ends_before,
        "components": p.components, "largest": p.sizes.first(),
        "nodes_after": p.nodes_after, "edges_after": p.edges_after,
        "transitions_after": p.transitions_after,
    });
    let g = &mg.graph;
    let abs = |p: &PathBuf| std::fs::canonicalize(p).unwrap_or_else(|_| p.clone());
    let graph = json!({
        "format": "pantin.motion_graph/1",
        "sources": files.iter().map(|(p, l)| json!({"path": abs(p).display().to_string(), "looped": l})).collect::<Vec<_>>(),
        "params": config_json(&config),
        "k": k,
        "frame_time": db.frame_time,
        "clips": (0..clips).map(|c| json!({"name": db.names[c], "frames": db.clip_frames(c), "first_window": mg.matrix.offset[c]})).collect::<Vec<_>>(),
        "nodes": g.nodes.iter().map(|n| json!([n.clip, n.frame])).collect::<Vec<_>>(),
        "edges": g.edges.iter().map(|e| match e.kind {
            EdgeKind::Clip => json!({"from": e.from, "to": e.to, "frames": e.frames, "kind": "clip"}),
            EdgeKind::Transition(i) => json!({"from": e.from, "to": e.to, "frames": e.frames, "kind": "transition", "transition": i}),
        }).collect::<Vec<_>>(),
        "component_sizes": p.sizes,
        "pruning": pruning,
    });
    write_json(&dir.join("graph.json"), &graph)?;
    emit(
        &json!({
            "frames": frames,
            "clips": clips,
            "joints": db.joints,
            "frame_time": db.frame_time,
            "k": k,
            "window_s": k as f64 * db.frame_time,
            "windows": size,
            "matrix": {"file": matrix_file, "kind": if matrix_file == "distance.npy" {"full"} else {"tiles"}, "size": if matrix_file == "distance.npy" {size} else {tiles}, "tile": tile},
            "seconds": {"load": (t1 - t0).as_secs_f64(), "matrix": (t2 - t1).as_secs_f64(), "graph": (t3 - t2).as_secs_f64()},
            "minima": minima,
            "threshold": config.threshold,
            "transitions": mg.transitions.len(),
            "pruning": pruning,
            "pops": {"inside": pops.inside, "blended": pops.blended, "cut": pops.cut, "transitions": pops.transitions, "ratio_blended": pops.ratio_blended, "ratio_cut": pops.ratio_cut},
            "notes": db.notes,
            "unit": db.unit,
            "legs": db.legs.is_some(),
        }),
        None,
    )
}

/// The graph a `build` wrote: sources read again, the transitions of transitions.json.
pub fn load_graph(dir: &Path, config: &mut Config) -> R<MotionGraph> {
    let read = |name: &str| -> R<Value> {
        let p = dir.join(name);
        let text = std::fs::read_to_string(&p)
            .map_err(|e| run_error(format!("cannot read {}: {e}", p.display())))?;
        serde_json::from_str(&text).map_err(|e| run_error(format!("{}: {e}", p.display())))
    };
    let g = read("graph.json")?;
    if g["format"] != "pantin.motion_graph/1" {
        return Err(run_error(format!(
            "{}: not a motion graph (format pantin.motion_graph/1)",
            dir.join("graph.json").display()
        )));
    }
    if let Some(p) = g["params"].as_object() {
        for (k, v) in p {
            config.set_value(k, v).map_err(run_error)?;
        }
    }
    let files: Vec<(PathBuf, bool)> = g["sources"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|s| Some((PathBuf::from(s["path"].as_str()?), s["looped"].as_bool()?)))
                .collect()
        })
        .unwrap_or_default();
    let mut db = load_db(&files, config)?;
    db.contact = db.contacts(config.contact_height, config.contact_speed);
    let t = read("transitions.json")?;
    let k = t["k"].as_u64().unwrap_or(0) as usize;
    let bad = || run_error("transitions.json: malformed transition");
    let mut transitions = Vec::new();
    for v in t["transitions"].as_array().ok_or_else(bad)? {
        let u = |n: &str| v[n].as_u64().map(|x| x as usize).ok_or_else(bad);
        let f = |n: &str| v[n].as_f64().ok_or_else(bad);
        let exact = |i: usize, n: &str| -> R<f64> {
            match v["align_bits"][i].as_str() {
                Some(h) => u64::from_str_radix(h, 16)
                    .map(f64::from_bits)
                    .map_err(|_| bad()),
                None => f(n),
            }
        };
        let tr = Transition {
            from_clip: u("from_clip")?,
            from: u("from")?,
            to_clip: u("to_clip")?,
            to: u("to")?,
            distance: f("distance")?,
            align: Planar::new(exact(0, "theta")?, exact(1, "x0")?, exact(2, "z0")?),
        };
        let ok = |c: usize, f: usize| c < db.clips.len() && f + k <= db.clip_frames(c);
        if !ok(tr.from_clip, tr.from) || !ok(tr.to_clip, tr.landing(k)) {
            return Err(run_error(
                "transitions.json does not fit the sources (were they changed?)",
            ));
        }
        transitions.push(tr);
    }
    let full = build_graph(&db, k, &transitions);
    let (graph, pruning) = prune(&full);
    if graph.nodes.is_empty() {
        return Err(run_error("the graph prunes to nothing"));
    }
    Ok(MotionGraph {
        db,
        config: config.clone(),
        k,
        matrix: Matrix {
            k,
            offset: Vec::new(),
            size: 0,
            full: None,
            tiles: 0,
            tile: 1,
            display: Vec::new(),
            minima: Vec::new(),
        },
        transitions,
        full,
        graph,
        pruning,
    })
}

fn walk(args: &[String]) -> R<()> {
    let o = options_with_flags(
        args,
        &[
            "graph",
            "seconds",
            "seed",
            "target",
            "curvature",
            "foot-lock",
            "blend",
        ],
        &[],
        "motion_graph walk",
    )?;
    let Some(dir) = o.get("graph") else {
        return usage("motion_graph walk needs --graph DIR (written by motion_graph build)");
    };
    let seconds: f64 = o.num("seconds", 10.0)?;
    if !(seconds.is_finite() && seconds > 0.0 && seconds <= 3600.0) {
        return usage("--seconds must be in (0, 3600]");
    }
    let mut config = Config::default();
    let mut mg = load_graph(Path::new(dir), &mut config)?;
    if let Some(v) = o.get("seed") {
        set(&mut mg.config, "seed", num_value(v, "seed")?)?;
    }
    if let Some(v) = o.get("curvature") {
        set(&mut mg.config, "curvature", num_value(v, "curvature")?)?;
    }
    if let Some(v) = o.get("foot-lock") {
        set(&mut mg.config, "foot_lock", bool_value(v, "foot-lock")?)?;
    }
    if let Some(v) = o.get("blend") {
        set(&mut mg.config, "blend", bool_value(v, "blend")?)?;
    }
    if let Some(t) = o.get("target") {
        let xz: Vec<&str> = t.split(',').collect();
        if xz.len() != 2 {
            return usage(format!("--target takes X,Z (metres), got '{t}'"));
        }
        set(&mut mg.config, "target_x", num_value(xz[0], "target")?)?;
        set(&mut mg.config, "target_z", num_value(xz[1], "target")?)?;
        set(&mut mg.config, "mode", Value::from("steer"))?;
    }
    let mut w = Walker::new(&mg);
    let frames = (seconds / mg.db.frame_time).round() as usize;
    for _ in 0..frames {
        w.advance(&mg);
    }
    let edges: Vec<Value> = w
        .taken
        .iter()
        .map(|&e| {
            let edge = &mg.graph.edges[e];
            let (a, b) = (mg.graph.nodes[edge.from], mg.graph.nodes[edge.to]);
            json!({
                "edge": e,
                "kind": if matches!(edge.kind, EdgeKind::Clip) {"clip"} else {"transition"},
                "clip": mg.db.names[a.clip], "frame": a.frame,
                "to_clip": mg.db.names[b.clip], "to_frame": b.frame,
            })
        })
        .collect();
    emit(
        &json!({
            "frames": w.frames,
            "seconds": w.frames as f64 * mg.db.frame_time,
            "mode": if w.random {"random"} else {"steer"},
            "seed": mg.config.seed,
            "target": w.target,
            "edges": edges,
            "distance": {"start": w.distance_start, "end": w.distance(), "min": w.distance_min},
            "pop": {"transition": w.jump_transition, "clip": w.jump_clip},
            "skate": {"cm_per_contact": w.skate_cm(), "contacts": w.contact_count(), "foot_lock": w.foot_lock},
            "search_expanded": w.expanded,
            "hash": w.hash(),
        }),
        None,
    )
}

fn matrix(args: &[String]) -> R<()> {
    let (bvh, rest) = take_bvh(args)?;
    let o = options_with_flags(
        &rest,
        &["fps", "window", "weights", "out"],
        &[],
        "motion_graph matrix",
    )?;
    let Some(out) = o.get("out") else {
        return usage("motion_graph matrix needs --out FILE.npy");
    };
    if bvh.is_empty() {
        return usage("motion_graph matrix needs --bvh FILE (repeated)");
    }
    let mut config = Config::default();
    if let Some(v) = o.get("fps") {
        set(&mut config, "fps", num_value(v, "fps")?)?;
    }
    if let Some(v) = o.get("weights") {
        set(&mut config, "weights", Value::from(v))?;
    }
    let files: Vec<(PathBuf, bool)> = bvh.iter().map(|f| (PathBuf::from(f), false)).collect();
    let db = load_db(&files, &config)?;
    let k = window_frames(o.get("window"), &config, db.frame_time)?;
    let size: usize = (0..db.clips.len())
        .map(|c| super::distance::windows(db.clip_frames(c), k))
        .sum();
    if size > super::distance::FULL_LIMIT {
        return Err(run_error(format!(
            "{size} windows: more than the {} a whole matrix is written for",
            super::distance::FULL_LIMIT
        )));
    }
    let t0 = Instant::now();
    let m = Matrix::compute(&db, k);
    let s = t0.elapsed().as_secs_f64();
    let Some(f) = &m.full else {
        return Err(run_error(format!(
            "{} windows: more than the {} a whole matrix is written for",
            m.size,
            super::distance::FULL_LIMIT
        )));
    };
    write_npy(Path::new(out), &[m.size, m.size], f)?;
    emit(
        &json!({
            "size": m.size,
            "k": k,
            "frame_time": db.frame_time,
            "unit": db.unit,
            "scale": db.scale,
            "weights": db.weights,
            "clips": (0..db.clips.len()).map(|c| json!({"name": db.names[c], "frames": db.clip_frames(c), "first_window": m.offset[c]})).collect::<Vec<_>>(),
            "seconds": s,
        }),
        None,
    )
}
