//! JS wrapper of [`crate::motion_graph`] (chapter `motion_graph`): a graph built from BVH
//! texts (the library clips the page fetched, or the user's files) and a walker on it. Arrays
//! come back as copies; every error is a thrown `Error` with the core's message.

use wasm_bindgen::prelude::*;

use super::*;
use crate::motion_graph::blend;
use crate::motion_graph::graph::EdgeKind;
use crate::motion_graph::{Config, MotionGraph, Source, Walker};

/// A motion graph and its walker, for JS.
#[wasm_bindgen]
pub struct MotionGraphJs {
    sources: Vec<Source>,
    mg: MotionGraph,
    walker: Walker,
}

fn sources(names: Vec<String>, texts: Vec<String>, loops: &[u8]) -> Result<Vec<Source>, String> {
    if names.len() != texts.len() {
        return Err(format!(
            "motion_graph: {} names for {} BVH texts",
            names.len(),
            texts.len()
        ));
    }
    Ok(names
        .into_iter()
        .zip(texts)
        .enumerate()
        .map(|(i, (name, text))| Source {
            name,
            text,
            looped: loops.get(i).is_some_and(|&l| l != 0),
        })
        .collect())
}

#[wasm_bindgen]
impl MotionGraphJs {
    /// The graph of BVH `texts` (one skeleton; `names` for the messages; `loops[i]` = 1 for a
    /// clip whose last frame is followed by its first, as the library's `loop: wrap`), with
    /// the chapter's parameters (a JSON object by name, absent ones at their defaults).
    /// Throws with the core's message: different skeletons (both files and the first differing
    /// joint), no transition under the threshold (and one that gives some), a graph that
    /// prunes to nothing.
    #[wasm_bindgen(constructor)]
    pub fn new(
        names: Vec<String>,
        texts: Vec<String>,
        loops: Vec<u8>,
        params_json: &str,
    ) -> Result<MotionGraphJs, JsError> {
        let sources = sources(names, texts, &loops).map_err(js_err)?;
        let config = Config::from_json(params_json).map_err(js_err)?;
        let mg = MotionGraph::from_sources(&sources, &config).map_err(js_err)?;
        let walker = Walker::new(&mg);
        Ok(MotionGraphJs {
            sources,
            mg,
            walker,
        })
    }

    /// Builds again with new parameters (only the transitions and the graph when fps, window
    /// and weights are unchanged); the walker restarts. On error the old graph stays.
    pub fn rebuild(&mut self, params_json: &str) -> Result<(), JsError> {
        let config = Config::from_json(params_json).map_err(js_err)?;
        let c = &self.mg.config;
        let mg = if config.fps == c.fps && config.window == c.window && config.weights == c.weights
        {
            MotionGraph::from_matrix(self.mg.db.clone(), &config, self.mg.matrix.clone())
        } else {
            MotionGraph::from_sources(&self.sources, &config)
        }
        .map_err(js_err)?;
        self.walker = Walker::new(&mg);
        self.mg = mg;
        Ok(())
    }

    /// Changes a walk parameter live (value as JSON text: `0.3`, `true`, `"steer"`): mode,
    /// seed (restarts the walk), target_x, target_z, horizon, search_budget, curvature,
    /// foot_lock, blend. Others need `rebuild`.
    pub fn set(&mut self, name: &str, value_json: &str) -> Result<(), JsError> {
        let v: serde_json::Value = serde_json::from_str(value_json)
            .map_err(|e| js_err(format!("motion_graph parameter {name}: {e}")))?;
        let mut c = self.mg.config.clone();
        c.set_value(name, &v).map_err(js_err)?;
        let w = &mut self.walker;
        match name {
            "mode" => w.random = c.random,
            "target_x" | "target_z" => w.target = c.target,
            "horizon" => w.horizon = c.horizon,
            "search_budget" => w.budget = c.search_budget,
            "curvature" => w.curvature = c.curvature,
            "foot_lock" => w.foot_lock = c.foot_lock,
            "blend" => w.blend = c.blend,
            "seed" => {}
            _ => {
                return Err(js_err(format!(
                    "motion_graph parameter {name} rebuilds the graph: call rebuild"
                )))
            }
        }
        self.mg.config = c;
        if name == "seed" {
            self.reset_walker();
        }
        Ok(())
    }

    /// A new walker at the graph's first node (the parameters as set).
    pub fn reset_walker(&mut self) {
        let (target, random) = (self.walker.target, self.walker.random);
        self.walker = Walker::new(&self.mg);
        self.walker.target = target;
        self.walker.random = random;
    }

    /// Windows per side of the whole matrix.
    pub fn windows(&self) -> u32 {
        self.mg.matrix.size as u32
    }

    /// Window length (frames) and frame time (s).
    pub fn window_frames(&self) -> u32 {
        self.mg.k as u32
    }
    pub fn frame_time(&self) -> f64 {
        self.mg.db.frame_time
    }

    /// Side of the display matrix ([`MotionGraphJs::matrix`]) and windows per tile.
    pub fn matrix_size(&self) -> u32 {
        self.mg.matrix.tiles as u32
    }
    pub fn matrix_tile(&self) -> u32 {
        self.mg.matrix.tile as u32
    }

    /// The display matrix, row-major `matrix_size()²`: each entry the smallest RMS aligned
    /// distance (m) over its tile of windows.
    pub fn matrix(&self) -> Vec<f32> {
        self.mg.matrix.display.clone()
    }

    /// First window of each clip in the matrix.
    pub fn clip_offsets(&self) -> Vec<u32> {
        self.mg.matrix.offset.iter().map(|&o| o as u32).collect()
    }

    pub fn clip_names(&self) -> Vec<String> {
        self.mg.db.names.clone()
    }

    pub fn clip_frames(&self) -> Vec<u32> {
        (0..self.mg.db.clips.len())
            .map(|c| self.mg.db.clip_frames(c) as u32)
            .collect()
    }

    /// The transitions under the threshold (before pruning), 8 numbers each: from clip, from
    /// frame, to clip, to frame (first frames of the two windows), RMS distance (m), θ (rad),
    /// x0, z0 (m).
    pub fn transitions(&self) -> Vec<f64> {
        let mut out = Vec::with_capacity(8 * self.mg.transitions.len());
        for t in &self.mg.transitions {
            out.extend_from_slice(&[
                t.from_clip as f64,
                t.from as f64,
                t.to_clip as f64,
                t.to as f64,
                t.distance,
                t.align.theta,
                t.align.x0,
                t.align.z0,
            ]);
        }
        out
    }

    /// Local minima of the matrix (all, before the threshold).
    pub fn minima_count(&self) -> u32 {
        self.mg.matrix.minima.len() as u32
    }

    /// The pruned graph as JSON text: k, clips, nodes [[clip, frame]], edges {from, to,
    /// frames, kind, transition}, component_sizes, pruning {nodes/edges/transitions before
    /// and after, dead_ends_before, components}.
    pub fn graph_json(&self) -> String {
        self.mg.graph_json().to_string()
    }

    /// The pops of the pruned graph's transitions: inside, blended, cut (m per frame),
    /// ratioBlended, ratioCut, transitions.
    pub fn pops(&self) -> JsValue {
        let p = blend::pops(&self.mg);
        record(&[
            ("inside", p.inside.into()),
            ("blended", p.blended.into()),
            ("cut", p.cut.into()),
            ("ratioBlended", p.ratio_blended.into()),
            ("ratioCut", p.ratio_cut.into()),
            ("transitions", (p.transitions as f64).into()),
        ])
    }

    /// Advances the walker by dt seconds; returns the frames played.
    pub fn step(&mut self, dt: f64) -> u32 {
        self.walker.step(&self.mg, dt) as u32
    }

    /// Steers toward the ground point (x, z) in m.
    pub fn set_target(&mut self, x: f64, z: f64) {
        self.walker.set_target(x, z);
        self.mg.config.target = [x, z];
        self.mg.config.random = false;
    }

    /// Back to the random walk (the generator goes on from where it is).
    pub fn set_random(&mut self) {
        self.walker.random = true;
        self.mg.config.random = true;
    }

    /// The edge under way: {edge, kind ('clip' | 'transition'), clip, frame, toClip, toFrame,
    /// played (frames of it played), frames}.
    pub fn current_edge(&self) -> JsValue {
        let g = &self.mg.graph;
        let e = &g.edges[self.walker.edge];
        let (a, b) = (g.nodes[e.from], g.nodes[e.to]);
        record(&[
            ("edge", (self.walker.edge as f64).into()),
            (
                "kind",
                JsValue::from_str(if matches!(e.kind, EdgeKind::Clip) {
                    "clip"
                } else {
                    "transition"
                }),
            ),
            ("clip", (a.clip as f64).into()),
            ("frame", (a.frame as f64).into()),
            ("toClip", (b.clip as f64).into()),
            ("toFrame", (b.frame as f64).into()),
            ("played", (self.walker.pos as f64).into()),
            ("frames", (e.frames as f64).into()),
        ])
    }

    /// World positions (m, Y-up) of the joints then the end sites, x y z each, of the frame
    /// shown.
    pub fn pose(&self) -> Vec<f32> {
        self.walker.positions().iter().map(|&x| x as f32).collect()
    }

    /// Parent of each joint (−1 for the root) and of each end site, for drawing bones.
    pub fn parents(&self) -> Vec<i32> {
        self.mg.db.clips[0]
            .skeleton
            .joints
            .iter()
            .map(|j| j.parent.map_or(-1, |p| p as i32))
            .collect()
    }
    pub fn end_site_parents(&self) -> Vec<u32> {
        self.mg.db.clips[0]
            .skeleton
            .end_sites
            .iter()
            .map(|e| e.parent as u32)
            .collect()
    }

    /// Foot skate so far: cm an ankle slid per contact.
    pub fn foot_skate(&self) -> f64 {
        self.walker.skate_cm()
    }

    /// The walker now: frames, distance (to the target, m), distanceMin, jumpTransition,
    /// jumpClip (largest joint jump per frame, m), skateCm, contacts, expanded (edges the
    /// steering search expanded), random.
    pub fn readout(&self) -> JsValue {
        let w = &self.walker;
        record(&[
            ("frames", (w.frames as f64).into()),
            ("distance", w.distance().into()),
            ("distanceMin", w.distance_min.into()),
            ("jumpTransition", w.jump_transition.into()),
            ("jumpClip", w.jump_clip.into()),
            ("skateCm", w.skate_cm().into()),
            ("contacts", (w.contact_count() as f64).into()),
            ("expanded", (w.expanded as f64).into()),
            ("random", w.random.into()),
        ])
    }

    /// FNV-1a of every frame's positions so far (16 hex digits): the same seed and parameters
    /// give the same hash natively (`pantin motion_graph walk`) and here.
    pub fn hash(&self) -> String {
        self.walker.hash()
    }
}
