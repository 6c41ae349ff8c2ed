//! Transition blending (Kovar et al. 2002, §3.3) and the "pop" it removes.
//!
//! Frame p (0 ≤ p < k) of a transition from window a of A to window b of B mixes A's frame
//! a + p with B's frame b + p moved by the transition's alignment: root position (height
//! included) interpolated, root and joint rotations slerped, with the weight on A
//! `α(p) = 2((p+1)/k)³ − 3((p+1)/k)² + 1` (C¹, 1 before the window, 0 at its last frame). Without
//! blending the transition is a hard cut at mid-window (A's frames, then B's aligned ones).
//!
//! The pop: the largest joint displacement between consecutive frames (m per frame), across a
//! transition (from the frame before the window to two frames after landing), against the
//! largest between consecutive frames inside the clips.

use glam::DVec3;

use super::db::{Database, Planar};
use super::graph::{EdgeKind, MotionGraph, Transition};
use crate::common::skeleton::Pose;

/// Kovar's weight on the source at frame p of a k-frame blend.
pub fn alpha(p: usize, k: usize) -> f64 {
    let u = (p + 1) as f64 / k as f64;
    2.0 * u * u * u - 3.0 * u * u + 1.0
}

/// The weight on the source at frame p: [`alpha`] when blending, else a cut at k/2.
pub fn weight(p: usize, k: usize, blend: bool) -> f64 {
    if blend {
        alpha(p, k)
    } else if p < k / 2 {
        1.0
    } else {
        0.0
    }
}

/// Frame p of transition `t` with the source placed by `g` (the destination by g ∘ align).
pub fn frame(db: &Database, t: &Transition, k: usize, p: usize, g: &Planar, blend: bool) -> Pose {
    let a = g.pose(&db.pose(t.from_clip, t.from + p));
    let gb = g.then(&t.align);
    let b = gb.pose(&db.pose(t.to_clip, t.to + p));
    // Pose::interpolate: lerp of translations (root height included), slerp of rotations
    a.interpolate(&b, 1.0 - weight(p, k, blend))
}

/// The largest distance between the same joint in two frames.
pub fn max_jump(a: &[DVec3], b: &[DVec3]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| p.distance(*q))
        .fold(0.0, f64::max)
}

/// The largest joint jump per frame inside the clips.
pub fn inside_jump(db: &Database) -> f64 {
    let mut m: f64 = 0.0;
    for c in 0..db.clips.len() {
        for f in 1..db.clip_frames(c) {
            m = m.max(max_jump(db.cloud(c, f - 1), db.cloud(c, f)));
        }
    }
    m
}

/// The largest joint jump per frame across transition `t`: the source frame before the window
/// (if any), the k transition frames, the landing frame and the next one.
pub fn transition_jump(db: &Database, t: &Transition, k: usize, blend: bool) -> f64 {
    let g = Planar::IDENTITY;
    let gb = g.then(&t.align);
    let mut seq: Vec<Vec<DVec3>> = Vec::with_capacity(k + 3);
    if t.from > 0 {
        seq.push(db.cloud(t.from_clip, t.from - 1).to_vec());
    }
    for p in 0..k {
        seq.push(db.fk(&frame(db, t, k, p, &g, blend)).position);
    }
    let n = db.clip_frames(t.to_clip);
    for f in [t.landing(k), t.landing(k) + 1] {
        if f < n {
            seq.push(
                db.cloud(t.to_clip, f)
                    .iter()
                    .map(|p| gb.apply(*p))
                    .collect(),
            );
        }
    }
    seq.windows(2)
        .map(|w| max_jump(&w[0], &w[1]))
        .fold(0.0, f64::max)
}

/// The pops of a graph's transitions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pops {
    /// Largest joint jump per frame inside the clips (m).
    pub inside: f64,
    /// Largest across the pruned graph's transitions, blended (m).
    pub blended: f64,
    /// The same with hard cuts (m).
    pub cut: f64,
    /// Transitions measured.
    pub transitions: usize,
    /// The largest ratio, over transitions, of the jump across it to the largest jump of its
    /// two clips around it (A from the frame before the window to its end, B from the frame
    /// before its window to two frames after landing): blended and cut.
    pub ratio_blended: f64,
    pub ratio_cut: f64,
}

/// The largest joint jump per frame in clip c between frames a and b (inclusive, clamped).
fn local_jump(db: &Database, c: usize, a: usize, b: usize) -> f64 {
    let b = b.min(db.clip_frames(c) - 1);
    (a.max(1)..=b)
        .map(|f| max_jump(db.cloud(c, f - 1), db.cloud(c, f)))
        .fold(0.0, f64::max)
}

/// The largest jump of a transition's two clips around it (see [`Pops::ratio_blended`]).
pub fn around_jump(db: &Database, t: &Transition, k: usize) -> f64 {
    local_jump(db, t.from_clip, t.from, t.from + k).max(local_jump(
        db,
        t.to_clip,
        t.to,
        t.landing(k) + 1,
    ))
}

/// The pops of the pruned graph's transitions.
pub fn pops(mg: &MotionGraph) -> Pops {
    let (mut blended, mut cut, mut n) = (0.0f64, 0.0f64, 0);
    let (mut rb, mut rc) = (0.0f64, 0.0f64);
    for e in &mg.graph.edges {
        if let EdgeKind::Transition(i) = e.kind {
            let t = &mg.transitions[i];
            let (b, c) = (
                transition_jump(&mg.db, t, mg.k, true),
                transition_jump(&mg.db, t, mg.k, false),
            );
            let around = around_jump(&mg.db, t, mg.k).max(1e-9);
            blended = blended.max(b);
            cut = cut.max(c);
            rb = rb.max(b / around);
            rc = rc.max(c / around);
            n += 1;
        }
    }
    Pops {
        inside: inside_jump(&mg.db),
        blended,
        cut,
        transitions: n,
        ratio_blended: rb,
        ratio_cut: rc,
    }
}
