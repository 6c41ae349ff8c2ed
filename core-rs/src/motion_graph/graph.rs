//! Transitions, the graph and its pruning (Kovar et al. 2002, §3.2 and §4).
//!
//! A transition from window `a` of clip A to window `b` of clip B (a local minimum of the
//! matrix under the threshold) plays k blended frames (A's a..a+k−1 fading into B's b..b+k−1,
//! B aligned onto A by the window pair's (θ, x0, z0)) and lands at frame b + k of B. None lands
//! within the window of a clip's end (b + k + k ≤ frames of B), so that after landing there is
//! room for another window.
//!
//! Nodes: each clip's first and last frame, every frame where a transition leaves, every
//! frame where one lands. Edges: the clip between two consecutive nodes of a clip (its frames
//! played as they are), and each transition. Pruning keeps the largest strongly connected
//! component (Tarjan, iterative) — no dead ends, no sinks, every node reaches every other.

use super::db::{Database, Planar};
use super::distance::{window_alignment, Matrix, Minimum};
use super::Config;

/// A transition between windows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transition {
    pub from_clip: usize,
    /// First frame of the source window (the blend starts here).
    pub from: usize,
    pub to_clip: usize,
    /// First frame of the destination window.
    pub to: usize,
    /// RMS aligned distance (m).
    pub distance: f64,
    /// The motion that takes B onto A (p_A ≈ T p_B).
    pub align: Planar,
}

impl Transition {
    /// The frame of B where the walk goes on after the blend.
    pub fn landing(&self, k: usize) -> usize {
        self.to + k
    }
}

/// What an edge plays.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EdgeKind {
    /// Frames `from..to` of the clip (the nodes' frames).
    Clip,
    /// Transition number i of [`MotionGraph::transitions`].
    Transition(usize),
}

/// A node: a frame of a clip.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Node {
    pub clip: usize,
    pub frame: usize,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Edge {
    pub from: usize,
    pub to: usize,
    pub kind: EdgeKind,
    /// Frames the edge plays.
    pub frames: usize,
}

/// A directed graph of nodes and edges; `out[n]` lists the edges leaving node n in edge order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Graph {
    pub nodes: Vec<Node>,
    pub edges: Vec<Edge>,
    pub out: Vec<Vec<usize>>,
}

impl Graph {
    /// The graph of `nodes` and `edges` (edges name nodes by index).
    pub fn new(nodes: Vec<Node>, edges: Vec<Edge>) -> Graph {
        let mut out = vec![Vec::new(); nodes.len()];
        for (i, e) in edges.iter().enumerate() {
            out[e.from].push(i);
        }
        Graph { nodes, edges, out }
    }

    /// Nodes with no edge out.
    pub fn dead_ends(&self) -> usize {
        self.out.iter().filter(|o| o.is_empty()).count()
    }

    /// Transition edges.
    pub fn transitions(&self) -> usize {
        self.edges
            .iter()
            .filter(|e| matches!(e.kind, EdgeKind::Transition(_)))
            .count()
    }

    /// Strongly connected components (Tarjan's algorithm with an explicit stack: no recursion,
    /// any depth): a component number per node, components numbered in the order Tarjan
    /// closes them.
    pub fn components(&self) -> (Vec<usize>, usize) {
        let n = self.nodes.len();
        const NONE: usize = usize::MAX;
        let mut index = vec![NONE; n];
        let mut low = vec![0; n];
        let mut on_stack = vec![false; n];
        let mut comp = vec![NONE; n];
        let mut stack: Vec<usize> = Vec::new();
        let mut next = 0;
        let mut count = 0;
        // call stack: (node, position in its out list)
        let mut calls: Vec<(usize, usize)> = Vec::new();
        for root in 0..n {
            if index[root] != NONE {
                continue;
            }
            calls.push((root, 0));
            index[root] = next;
            low[root] = next;
            next += 1;
            stack.push(root);
            on_stack[root] = true;
            while let Some(&mut (v, ref mut pos)) = calls.last_mut() {
                if let Some(&e) = self.out[v].get(*pos) {
                    *pos += 1;
                    let w = self.edges[e].to;
                    if index[w] == NONE {
                        index[w] = next;
                        low[w] = next;
                        next += 1;
                        stack.push(w);
                        on_stack[w] = true;
                        calls.push((w, 0));
                    } else if on_stack[w] {
                        low[v] = low[v].min(index[w]);
                    }
                } else {
                    calls.pop();
                    if let Some(&(u, _)) = calls.last() {
                        low[u] = low[u].min(low[v]);
                    }
                    if low[v] == index[v] {
                        while let Some(w) = stack.pop() {
                            on_stack[w] = false;
                            comp[w] = count;
                            if w == v {
                                break;
                            }
                        }
                        count += 1;
                    }
                }
            }
        }
        (comp, count)
    }

    /// The subgraph of the nodes with `keep[n]`, edges between kept nodes; node order kept.
    pub fn restrict(&self, keep: &[bool]) -> Graph {
        let mut map = vec![usize::MAX; self.nodes.len()];
        let mut nodes = Vec::new();
        for (i, n) in self.nodes.iter().enumerate() {
            if keep[i] {
                map[i] = nodes.len();
                nodes.push(*n);
            }
        }
        let edges = self
            .edges
            .iter()
            .filter(|e| keep[e.from] && keep[e.to])
            .map(|e| Edge {
                from: map[e.from],
                to: map[e.to],
                ..*e
            })
            .collect();
        Graph::new(nodes, edges)
    }

    /// Nodes reachable from `start` (breadth first).
    pub fn reachable(&self, start: usize) -> Vec<bool> {
        let mut seen = vec![false; self.nodes.len()];
        let mut queue = std::collections::VecDeque::from([start]);
        seen[start] = true;
        while let Some(v) = queue.pop_front() {
            for &e in &self.out[v] {
                let w = self.edges[e].to;
                if !seen[w] {
                    seen[w] = true;
                    queue.push_back(w);
                }
            }
        }
        seen
    }
}

/// Counts before and after pruning.
#[derive(Clone, Debug, PartialEq)]
pub struct Pruning {
    pub nodes_before: usize,
    pub edges_before: usize,
    pub transitions_before: usize,
    pub dead_ends_before: usize,
    pub components: usize,
    /// Component sizes (nodes), largest first.
    pub sizes: Vec<usize>,
    pub nodes_after: usize,
    pub edges_after: usize,
    pub transitions_after: usize,
}

/// The built motion graph: database, matrix, transitions, graph before and after pruning.
#[derive(Clone, Debug)]
pub struct MotionGraph {
    pub db: Database,
    pub config: Config,
    /// Window (frames).
    pub k: usize,
    pub matrix: Matrix,
    /// Transitions below the threshold (all of them, before pruning).
    pub transitions: Vec<Transition>,
    /// The graph before pruning.
    pub full: Graph,
    /// The largest strongly connected component.
    pub graph: Graph,
    pub pruning: Pruning,
}

/// The transitions among the minima: below `threshold`, landing at least a window before
/// the end of their clip.
pub fn select(db: &Database, k: usize, minima: &[Minimum], threshold: f64) -> Vec<Transition> {
    minima
        .iter()
        .filter(|m| m.value < threshold && m.to + 2 * k <= db.clip_frames(m.to_clip))
        .map(|m| {
            let a = window_alignment(db, k, m.from_clip, m.from, m.to_clip, m.to);
            Transition {
                from_clip: m.from_clip,
                from: m.from,
                to_clip: m.to_clip,
                to: m.to,
                distance: m.value,
                align: a.planar(),
            }
        })
        .collect()
}

/// The graph of `transitions` over the clips of `db` (see the module docs).
pub fn build_graph(db: &Database, k: usize, transitions: &[Transition]) -> Graph {
    let mut nodes: Vec<Node> = Vec::new();
    for c in 0..db.clips.len() {
        let n = db.clip_frames(c);
        nodes.push(Node { clip: c, frame: 0 });
        nodes.push(Node {
            clip: c,
            frame: n - 1,
        });
    }
    for t in transitions {
        nodes.push(Node {
            clip: t.from_clip,
            frame: t.from,
        });
        nodes.push(Node {
            clip: t.to_clip,
            frame: t.landing(k),
        });
    }
    nodes.sort();
    nodes.dedup();
    let id = |n: Node| nodes.binary_search(&n).unwrap_or(0);
    let mut edges = Vec::new();
    for w in 0..nodes.len().saturating_sub(1) {
        let (a, b) = (nodes[w], nodes[w + 1]);
        if a.clip == b.clip {
            edges.push(Edge {
                from: w,
                to: w + 1,
                kind: EdgeKind::Clip,
                frames: b.frame - a.frame,
            });
        }
    }
    for (i, t) in transitions.iter().enumerate() {
        edges.push(Edge {
            from: id(Node {
                clip: t.from_clip,
                frame: t.from,
            }),
            to: id(Node {
                clip: t.to_clip,
                frame: t.landing(k),
            }),
            kind: EdgeKind::Transition(i),
            frames: k,
        });
    }
    Graph::new(nodes, edges)
}

/// Keeps the largest strongly connected component (ties: the first closed by Tarjan).
pub fn prune(g: &Graph) -> (Graph, Pruning) {
    let (comp, count) = g.components();
    let mut sizes = vec![0usize; count];
    for &c in &comp {
        sizes[c] += 1;
    }
    let mut best = 0;
    for c in 0..count {
        if sizes[c] > sizes[best] {
            best = c;
        }
    }
    // a single node is a component only with an edge to itself
    let alive = count > 0
        && (sizes[best] > 1
            || g.edges
                .iter()
                .any(|e| e.from == e.to && comp[e.from] == best));
    let keep: Vec<bool> = comp.iter().map(|&c| alive && c == best).collect();
    let pruned = g.restrict(&keep);
    let mut sorted = sizes.clone();
    sorted.sort_by(|a, b| b.cmp(a));
    let p = Pruning {
        nodes_before: g.nodes.len(),
        edges_before: g.edges.len(),
        transitions_before: g.transitions(),
        dead_ends_before: g.dead_ends(),
        components: count,
        sizes: sorted,
        nodes_after: pruned.nodes.len(),
        edges_after: pruned.edges.len(),
        transitions_after: pruned.transitions(),
    };
    (pruned, p)
}

impl MotionGraph {
    /// Builds the graph of `db` with `config`, windows of `k` frames. Errors: no transition
    /// under the threshold (with a threshold that gives some), nothing left after pruning.
    pub fn build(db: Database, config: &Config, k: usize) -> Result<MotionGraph, String> {
        let k = k.max(2);
        super::distance::check_size(&db, k)?;
        let matrix = Matrix::compute(&db, k);
        if matrix.size == 0 {
            return Err(format!(
                "every clip is shorter than the window ({k} frames = {:.3} s): shorten the window",
                k as f64 * db.frame_time
            ));
        }
        Self::from_matrix(db, config, matrix)
    }

    /// The graph from an already computed matrix (a new threshold needs no new matrix); the
    /// foot contacts are labelled again with `config`'s thresholds.
    pub fn from_matrix(
        mut db: Database,
        config: &Config,
        matrix: Matrix,
    ) -> Result<MotionGraph, String> {
        db.contact = db.contacts(config.contact_height, config.contact_speed);
        let k = matrix.k;
        let transitions = select(&db, k, &matrix.minima, config.threshold);
        if transitions.is_empty() {
            return Err(no_transition_message(&db, &matrix, config.threshold));
        }
        let full = build_graph(&db, k, &transitions);
        let (graph, pruning) = prune(&full);
        if graph.nodes.is_empty() || graph.transitions() == 0 {
            let hint = suggest(&db, &matrix, config.threshold)
                .map(|t| format!("; a threshold of {t:.3} m gives more transitions"))
                .unwrap_or_default();
            return Err(format!(
                "the graph prunes to nothing: the {} transitions under {} m leave no cycle (largest strongly connected component: {} node{}){hint}",
                transitions.len(),
                config.threshold,
                pruning.sizes.first().copied().unwrap_or(0),
                if pruning.sizes.first() == Some(&1) { "" } else { "s" }
            ));
        }
        Ok(MotionGraph {
            db,
            config: config.clone(),
            k,
            matrix,
            transitions,
            full,
            graph,
            pruning,
        })
    }
}

/// The usable minima (landing room), sorted by value.
fn usable(db: &Database, matrix: &Matrix) -> Vec<f64> {
    let k = matrix.k;
    let mut v: Vec<f64> = matrix
        .minima
        .iter()
        .filter(|m| m.to + 2 * k <= db.clip_frames(m.to_clip))
        .map(|m| m.value)
        .collect();
    v.sort_by(|a, b| a.total_cmp(b));
    v
}

/// A threshold above `threshold` that gives at least a few more transitions (the value just
/// above the 10th smallest usable minimum, or above the largest).
pub fn suggest(db: &Database, matrix: &Matrix, threshold: f64) -> Option<f64> {
    let v = usable(db, matrix);
    let above: Vec<f64> = v.into_iter().filter(|&x| x >= threshold).collect();
    let pick = above.get(9).or(above.last())?;
    Some((pick * 1.01).max(pick + 1e-4))
}

fn no_transition_message(db: &Database, matrix: &Matrix, threshold: f64) -> String {
    let v = usable(db, matrix);
    match (v.first(), suggest(db, matrix, threshold)) {
        (Some(min), Some(t)) => format!(
            "no transition under the threshold {threshold} m ({} local minima of the distance, the smallest {min:.4} m): try a threshold of {t:.3} m",
            v.len()
        ),
        _ => format!(
            "no transition under the threshold {threshold} m: the distance matrix has no local minimum that leaves a window before a clip's end (clips too short for windows of {} frames?)",
            matrix.k
        ),
    }
}

impl MotionGraph {
    /// The database of `sources` and its graph, windows from `config.window` (s).
    pub fn from_sources(
        sources: &[super::db::Source],
        config: &Config,
    ) -> Result<MotionGraph, String> {
        let db = Database::new(sources, config.fps, &config.weights)?;
        let k = config.window_frames(db.frame_time);
        MotionGraph::build(db, config, k)
    }

    /// The pruned graph as JSON: `{k, clips: [{name, frames}], nodes: [[clip, frame]],
    /// edges: [{from, to, frames, kind, transition?}], component_sizes, pruning: {...}}`.
    pub fn graph_json(&self) -> serde_json::Value {
        let g = &self.graph;
        let p = &self.pruning;
        serde_json::json!({
            "k": self.k,
            "frame_time": self.db.frame_time,
            "clips": (0..self.db.clips.len()).map(|c| serde_json::json!({"name": self.db.names[c], "frames": self.db.clip_frames(c)})).collect::<Vec<_>>(),
            "nodes": g.nodes.iter().map(|n| serde_json::json!([n.clip, n.frame])).collect::<Vec<_>>(),
            "edges": g.edges.iter().map(|e| match e.kind {
                EdgeKind::Clip => serde_json::json!({"from": e.from, "to": e.to, "frames": e.frames, "kind": "clip"}),
                EdgeKind::Transition(i) => serde_json::json!({"from": e.from, "to": e.to, "frames": e.frames, "kind": "transition", "transition": i}),
            }).collect::<Vec<_>>(),
            "component_sizes": p.sizes,
            "pruning": {
                "nodes_before": p.nodes_before, "edges_before": p.edges_before,
                "transitions_before": p.transitions_before, "dead_ends_before": p.dead_ends_before,
                "components": p.components, "nodes_after": p.nodes_after,
                "edges_after": p.edges_after, "transitions_after": p.transitions_after,
            },
        })
    }
}
