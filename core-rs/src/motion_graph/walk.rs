//! Walking the pruned graph, one database frame at a time.
//!
//! - Random walk: at each node an edge out is drawn uniformly by a SplitMix64 generator
//!   seeded by the user (no hash map, no thread, no platform math: libm for the
//!   trigonometry, so the same seed gives the same frames natively and in WASM).
//! - Steering (Kovar et al. 2002, §5): at each node, a depth-first branch and bound over graph
//!   paths at least `horizon` long; a path's error is the mean ground distance from the root
//!   to the target over the horizon (a sum over frames, so a partial path's error only grows:
//!   a partial path worse than the best complete one is cut). The first edge of the best path
//!   is taken, and the search runs again at the next node.
//! - Path editing: while steering, the root path of the current clip is bent toward the
//!   target: a turn about the vertical through the root of `κ · ds` per frame (ds the ground
//!   distance the root moved, |κ| ≤ `curvature`), accumulated in a ground-plane transform
//!   applied over the graph's own.
//! - Foot locking: a foot in contact in the database frame (ankle low and slow) is held where
//!   the contact began by a two-bone IK (hip, knee, ankle: knee angle by the law of cosines,
//!   then the hip turned to aim), eased out over `lock_release` after the contact.
//! - Measures: foot skate (ground distance an ankle slides while in contact, cm per contact),
//!   the largest joint jump per frame (across transitions, inside clip edges), the root's
//!   distance to the target, a FNV-1a hash of every frame's positions.

use glam::{DQuat, DVec3};

use super::blend;
use super::db::{Leg, Planar};
use super::graph::{EdgeKind, MotionGraph};
use crate::common::hash::Fnv64;
use crate::common::skeleton::{Pose, WorldPose};

/// The walk modes.
pub const MODES: [&str; 2] = ["random", "steer"];

/// SplitMix64 (Steele, Lea & Flood 2014).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// A whole number in [0, n) (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        ((u128::from(self.next_u64()) * n as u128) >> 64) as usize
    }
}

#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Foot {
    in_contact: bool,
    lock: DVec3,
    last: DVec3,
    slide: f64,
    /// Frames of easing left after a contact, and the IK offset being eased out.
    release: usize,
    offset: DVec3,
}

/// A walker on a built graph.
#[derive(Clone, Debug)]
pub struct Walker {
    /// Current edge of the pruned graph and frames of it played.
    pub edge: usize,
    pub pos: usize,
    /// The graph's ground-plane transform of the current clip (the source's during a
    /// transition) and the path editing's, over it.
    graph_t: Planar,
    edit_t: Planar,
    rng: SplitMix64,
    pub random: bool,
    pub target: [f64; 2],
    pub blend: bool,
    pub foot_lock: bool,
    pub curvature: f64,
    pub horizon: f64,
    pub budget: usize,
    release_frames: usize,
    /// Frames played.
    pub frames: u64,
    /// Edges taken, in order.
    pub taken: Vec<usize>,
    /// The last frame: local pose (root in world) and world positions.
    pub pose: Pose,
    pub world: Option<WorldPose>,
    prev: Vec<DVec3>,
    feet: [Foot; 2],
    /// Completed contacts and their total slide (m).
    pub contacts: u64,
    pub skate: f64,
    /// Largest joint jump per frame: across transitions and elsewhere (m).
    pub jump_transition: f64,
    pub jump_clip: f64,
    /// Root distance to the target: at the start, now and smallest (m).
    pub distance_start: f64,
    pub distance_min: f64,
    hash: Fnv64,
    acc: f64,
    /// Edges the steering search expanded in all.
    pub expanded: u64,
}

fn ground(p: DVec3) -> DVec3 {
    DVec3::new(p.x, 0.0, p.z)
}

fn axis_angle(axis: DVec3, a: f64) -> DQuat {
    let h = 0.5 * a;
    let s = libm::sin(h);
    DQuat::from_xyzw(axis.x * s, axis.y * s, axis.z * s, libm::cos(h)).normalize()
}

/// Two-bone IK: turns the hip and knee of `leg` in `pose` (local) so that the ankle reaches
/// `target` as near as the bone lengths allow; the foot keeps its world orientation. `w` is
/// the FK of `pose`.
pub fn two_bone_ik(
    pose: &mut Pose,
    w: &WorldPose,
    parents: &[Option<usize>],
    leg: Leg,
    target: DVec3,
) {
    let Some(hp) = parents[leg.hip] else { return };
    let (h, kn, a) = (
        w.position[leg.hip],
        w.position[leg.knee],
        w.position[leg.ankle],
    );
    let (u, v) = (h - kn, a - kn);
    let (l1, l2) = (u.length(), v.length());
    let reach = target - h;
    if l1 < 1e-9 || l2 < 1e-9 || reach.length() < 1e-9 {
        return;
    }
    let d = reach.length().clamp((l1 - l2).abs() + 1e-6, l1 + l2 - 1e-6);
    let cur = libm::acos((u.dot(v) / (l1 * l2)).clamp(-1.0, 1.0));
    let want = libm::acos(((l1 * l1 + l2 * l2 - d * d) / (2.0 * l1 * l2)).clamp(-1.0, 1.0));
    let mut n = u.cross(v);
    if n.length() < 1e-9 * l1 * l2 {
        // a straight leg: bend about the knee's own x axis
        n = w.rotation[leg.knee] * DVec3::X;
    }
    let n = n.normalize();
    // a turn about u × v takes u toward v: turning v by +δ opens the knee
    let q1 = axis_angle(n, want - cur);
    let a1 = kn + q1 * v;
    let (from, to) = ((a1 - h).normalize(), reach.normalize());
    let q2 = DQuat::from_rotation_arc(from, to);
    let r_hip = (q2 * w.rotation[leg.hip]).normalize();
    let r_knee = (q2 * q1 * w.rotation[leg.knee]).normalize();
    pose.rotation[leg.hip] = (w.rotation[hp].inverse() * r_hip).normalize();
    pose.rotation[leg.knee] = (r_hip.inverse() * r_knee).normalize();
    pose.rotation[leg.ankle] = (r_knee.inverse() * w.rotation[leg.ankle]).normalize();
}

/// A partial path of the steering search.
#[derive(Clone, Copy)]
struct Partial {
    node: usize,
    g: Planar,
    frames: usize,
    cost: f64,
    first: usize,
}

impl Walker {
    /// A walker at the first node of the pruned graph, with `mg.config`'s walk parameters.
    pub fn new(mg: &MotionGraph) -> Walker {
        let c = &mg.config;
        let mut w = Walker {
            edge: 0,
            pos: 0,
            graph_t: Planar::IDENTITY,
            edit_t: Planar::IDENTITY,
            rng: SplitMix64(c.seed),
            random: c.random,
            target: c.target,
            blend: c.blend,
            foot_lock: c.foot_lock,
            curvature: c.curvature,
            horizon: c.horizon,
            budget: c.search_budget,
            release_frames: (c.lock_release / mg.db.frame_time).round() as usize,
            frames: 0,
            taken: Vec::new(),
            pose: mg.db.pose(0, 0),
            world: None,
            prev: Vec::new(),
            feet: [Foot::default(); 2],
            contacts: 0,
            skate: 0.0,
            jump_transition: 0.0,
            jump_clip: 0.0,
            distance_start: f64::NAN,
            distance_min: f64::INFINITY,
            hash: Fnv64::new(),
            acc: 0.0,
            expanded: 0,
        };
        let e = w.choose(mg, 0);
        w.enter(e);
        w
    }

    fn enter(&mut self, e: usize) {
        self.edge = e;
        self.pos = 0;
        self.taken.push(e);
    }

    /// Sets the steering target (and steering mode).
    pub fn set_target(&mut self, x: f64, z: f64) {
        self.target = [x, z];
        self.random = false;
    }

    /// The root's ground distance to the target now (m).
    pub fn distance(&self) -> f64 {
        let r = self.pose.translation[0];
        ((r.x - self.target[0]).powi(2) + (r.z - self.target[1]).powi(2)).sqrt()
    }

    /// Foot skate: mean ground slide of an ankle per contact (cm), the contact under way
    /// counted; 0 before any contact.
    pub fn skate_cm(&self) -> f64 {
        let (mut s, mut n) = (self.skate, self.contacts);
        for f in &self.feet {
            if f.in_contact {
                s += f.slide;
                n += 1;
            }
        }
        if n == 0 {
            0.0
        } else {
            100.0 * s / n as f64
        }
    }

    /// Contacts completed or under way.
    pub fn contact_count(&self) -> u64 {
        self.contacts + self.feet.iter().filter(|f| f.in_contact).count() as u64
    }

    /// The hash of every frame's positions so far (16 hex digits).
    pub fn hash(&self) -> String {
        self.hash.hex()
    }

    /// World positions of the joints then the end sites of the last frame (m, Y-up).
    pub fn positions(&self) -> Vec<f64> {
        let mut out = Vec::new();
        if let Some(w) = &self.world {
            for p in w.position.iter().chain(&w.end_site) {
                out.extend_from_slice(&p.to_array());
            }
        }
        out
    }

    /// Plays the frames due after `dt` more seconds (at most 10 000); returns how many.
    pub fn step(&mut self, mg: &MotionGraph, dt: f64) -> usize {
        if !(dt.is_finite() && dt > 0.0) {
            return 0;
        }
        self.acc += dt;
        let ft = mg.db.frame_time;
        let mut n = 0;
        while self.acc + 1e-9 * ft >= ft && n < 10_000 {
            self.acc -= ft;
            self.advance(mg);
            n += 1;
        }
        if n == 10_000 {
            self.acc = 0.0;
        }
        n
    }

    /// The next edge out of `node`: drawn (random) or by the steering search.
    fn choose(&mut self, mg: &MotionGraph, node: usize) -> usize {
        let out = &mg.graph.out[node];
        if out.len() == 1 {
            return out[0];
        }
        if self.random {
            return out[self.rng.below(out.len())];
        }
        self.search(mg, node)
    }

    /// Root (world, after both transforms) of frame p of edge e when the edge starts with graph
    /// transform g.
    fn edge_root(&self, mg: &MotionGraph, e: usize, p: usize, g: &Planar) -> DVec3 {
        let edge = &mg.graph.edges[e];
        let node = mg.graph.nodes[edge.from];
        let db = &mg.db;
        let local = match edge.kind {
            EdgeKind::Clip => g.apply(db.cloud(node.clip, node.frame + p)[0]),
            EdgeKind::Transition(i) => {
                let t = &mg.transitions[i];
                let a = g.apply(db.cloud(t.from_clip, t.from + p)[0]);
                let b = g.then(&t.align).apply(db.cloud(t.to_clip, t.to + p)[0]);
                let w = blend::weight(p, mg.k, self.blend);
                a * w + b * (1.0 - w)
            }
        };
        self.edit_t.apply(local)
    }

    /// Branch and bound over paths from `node` (see the module docs): the first edge of the
    /// best path.
    fn search(&mut self, mg: &MotionGraph, node: usize) -> usize {
        let horizon = ((self.horizon / mg.db.frame_time).round() as usize).max(1);
        let target = DVec3::new(self.target[0], 0.0, self.target[1]);
        const STRIDE: usize = 2;
        let g0 = self.graph_t;
        let mut best = f64::INFINITY;
        let mut best_first = mg.graph.out[node][0];
        let mut best_partial = (f64::INFINITY, best_first);
        let mut stack: Vec<Partial> = vec![Partial {
            node,
            g: g0,
            frames: 0,
            cost: 0.0,
            first: usize::MAX,
        }];
        let mut expanded = 0;
        while let Some(s) = stack.pop() {
            if s.cost >= best {
                continue;
            }
            let mut children: Vec<Partial> = Vec::new();
            for &e in &mg.graph.out[s.node] {
                if expanded >= self.budget {
                    break;
                }
                expanded += 1;
                let edge = &mg.graph.edges[e];
                let mut cost = s.cost;
                let mut p = (STRIDE - s.frames % STRIDE) % STRIDE;
                while p < edge.frames && s.frames + p < horizon {
                    let r = self.edge_root(mg, e, p, &s.g);
                    cost += ground(r).distance(target) * STRIDE as f64;
                    p += STRIDE;
                }
                let first = if s.first == usize::MAX { e } else { s.first };
                let g = match edge.kind {
                    EdgeKind::Clip => s.g,
                    EdgeKind::Transition(i) => s.g.then(&mg.transitions[i].align),
                };
                let frames = s.frames + edge.frames;
                if frames >= horizon {
                    if cost < best {
                        best = cost;
                        best_first = first;
                    }
                } else if cost < best {
                    let per = cost / frames.max(1) as f64;
                    if per < best_partial.0 {
                        best_partial = (per, first);
                    }
                    children.push(Partial {
                        node: edge.to,
                        g,
                        frames,
                        cost,
                        first,
                    });
                }
            }
            // most promising child last: popped first
            children.sort_by(|a, b| {
                let ka = a.cost / a.frames.max(1) as f64;
                let kb = b.cost / b.frames.max(1) as f64;
                kb.total_cmp(&ka)
            });
            stack.extend(children);
            if expanded >= self.budget {
                break;
            }
        }
        self.expanded += expanded as u64;
        if best.is_finite() {
            best_first
        } else {
            best_partial.1
        }
    }

    /// Plays one frame.
    pub fn advance(&mut self, mg: &MotionGraph) {
        let db = &mg.db;
        // at the end of the edge: arrive, choose the next
        let edge = mg.graph.edges[self.edge];
        if self.pos >= edge.frames {
            if let EdgeKind::Transition(i) = edge.kind {
                self.graph_t = self.graph_t.then(&mg.transitions[i].align);
            }
            let e = self.choose(mg, edge.to);
            self.enter(e);
        }
        let edge = mg.graph.edges[self.edge];
        let node = mg.graph.nodes[edge.from];
        let in_transition;
        let (raw, contact) = match edge.kind {
            EdgeKind::Clip => {
                in_transition = self.pos == 0 && self.frames > 0 && {
                    // the first frame after a landing belongs to the transition's pop
                    let prev = self.taken.len().checked_sub(2).map(|i| self.taken[i]);
                    prev.is_some_and(|e| matches!(mg.graph.edges[e].kind, EdgeKind::Transition(_)))
                };
                let f = node.frame + self.pos;
                (
                    self.graph_t.pose(&db.pose(node.clip, f)),
                    db.contact[db.start[node.clip] + f],
                )
            }
            EdgeKind::Transition(i) => {
                in_transition = true;
                let t = &mg.transitions[i];
                let w = blend::weight(self.pos, mg.k, self.blend);
                let c = if w >= 0.5 {
                    db.contact[db.start[t.from_clip] + t.from + self.pos]
                } else {
                    db.contact[db.start[t.to_clip] + t.to + self.pos]
                };
                (
                    blend::frame(db, t, mg.k, self.pos, &self.graph_t, self.blend),
                    c,
                )
            }
        };
        let mut pose = self.edit_t.pose(&raw);
        let root = pose.translation[0];
        // path editing: bend toward the target
        if !self.random && self.curvature > 0.0 && !self.prev.is_empty() {
            let v = ground(root - self.prev[0]);
            let to = DVec3::new(self.target[0] - root.x, 0.0, self.target[1] - root.z);
            let ds = v.length();
            if ds > 1e-9 && to.length() > 1e-6 {
                let cross = v.z * to.x - v.x * to.z;
                let err = libm::atan2(cross, v.dot(to));
                let k = self.curvature * (err / std::f64::consts::FRAC_PI_4).clamp(-1.0, 1.0);
                self.edit_t = self.edit_t.turned_about(root, k * ds);
            }
        }
        let mut w = db.fk(&pose);
        // foot locking
        if let Some(legs) = db.legs {
            let parents: Vec<Option<usize>> = db.clips[0]
                .skeleton
                .joints
                .iter()
                .map(|j| j.parent)
                .collect();
            let mut changed = false;
            let mut started = [false; 2];
            for (s, leg) in legs.iter().enumerate() {
                let ankle = w.position[leg.ankle];
                let f = &mut self.feet[s];
                let target = if contact[s] {
                    if !f.in_contact {
                        f.in_contact = true;
                        f.lock = ankle;
                        f.slide = 0.0;
                        f.release = 0;
                        started[s] = true;
                    }
                    Some(f.lock)
                } else {
                    if f.in_contact {
                        f.in_contact = false;
                        self.contacts += 1;
                        self.skate += f.slide;
                        f.release = if self.foot_lock {
                            self.release_frames
                        } else {
                            0
                        };
                        f.offset = f.last - ankle;
                    }
                    if f.release > 0 {
                        let u = f.release as f64 / (self.release_frames + 1) as f64;
                        f.release -= 1;
                        Some(ankle + f.offset * u)
                    } else {
                        None
                    }
                };
                if let (true, Some(t)) = (self.foot_lock, target) {
                    two_bone_ik(&mut pose, &w, &parents, *leg, t);
                    changed = true;
                }
            }
            if changed {
                w = db.fk(&pose);
            }
            for (s, leg) in legs.iter().enumerate() {
                let ankle = w.position[leg.ankle];
                let f = &mut self.feet[s];
                if f.in_contact && !started[s] {
                    f.slide += ground(ankle - f.last).length();
                }
                f.last = ankle;
            }
        }
        // measures
        if !self.prev.is_empty() {
            let j = blend::max_jump(&self.prev, &w.position);
            if in_transition {
                self.jump_transition = self.jump_transition.max(j);
            } else {
                self.jump_clip = self.jump_clip.max(j);
            }
        }
        for p in w.position.iter().chain(&w.end_site) {
            self.hash.write_f64(p.x);
            self.hash.write_f64(p.y);
            self.hash.write_f64(p.z);
        }
        self.prev.clone_from(&w.position);
        self.pose = pose;
        self.world = Some(w);
        let d = self.distance();
        if self.distance_start.is_nan() {
            self.distance_start = d;
        }
        self.distance_min = self.distance_min.min(d);
        self.pos += 1;
        self.frames += 1;
    }
}
