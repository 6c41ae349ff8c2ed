//! The motion database: clips of one skeleton (same joint names and parents; bone lengths may
//! differ, each clip keeps its own), turned to metres and Y-up with the units detected on the
//! first clip, resampled to one frame rate, looping library clips unrolled to two cycles (so
//! that their own loop is a transition the distance can find), and their joint world positions
//! by forward kinematics: the point clouds of the frame distance.

use glam::{DQuat, DVec3};

use super::distance;
use crate::common::bvh;
use crate::common::skeleton::units::Units;
use crate::common::skeleton::{Clip, Pose, WorldPose};

/// One input file: its name (for messages), its BVH text, and whether it loops (the frame
/// after the last is the first, as the library's `loop: wrap` clips).
#[derive(Clone, Debug)]
pub struct Source {
    pub name: String,
    pub text: String,
    pub looped: bool,
}

/// A leg for foot locking: hip, knee and ankle joints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Leg {
    pub hip: usize,
    pub knee: usize,
    pub ankle: usize,
}

/// The clips, their frames and their point clouds.
#[derive(Clone, Debug)]
pub struct Database {
    /// Clip names (the file names given).
    pub names: Vec<String>,
    /// The clips: metres, Y-up, `frame_time` s per frame, loops unrolled.
    pub clips: Vec<Clip>,
    /// Index of each clip's first frame in the database's frame numbering.
    pub start: Vec<usize>,
    /// Seconds per frame (every clip).
    pub frame_time: f64,
    /// Joints per frame.
    pub joints: usize,
    /// World joint positions (m, Y-up), `[frame * joints + joint]`.
    pub positions: Vec<DVec3>,
    /// Per-joint weights of the distance.
    pub weights: Vec<f64>,
    /// The two legs (left, right) when the names tell them, for foot locking.
    pub legs: Option<[Leg; 2]>,
    /// Foot contact per frame and leg, from ankle height and horizontal speed.
    pub contact: Vec<[bool; 2]>,
    /// What was detected on the first file: unit name and metres per unit.
    pub unit: &'static str,
    pub scale: f64,
    /// What was changed on the way in (a dropped rest-pose frame), one line each.
    pub notes: Vec<String>,
}

/// Drops a leading rest pose (CMU's cgspeed conversions start with a T-pose frame): frame 0
/// goes when its largest joint jump to frame 1 is more than 10 times the median one of the
/// clip. Returns whether it did.
fn drop_rest_frame(c: &mut Clip) -> bool {
    let n = c.frames();
    let j = c.skeleton.len();
    if n < 4 {
        return false;
    }
    let w: Vec<WorldPose> = (0..n).map(|f| c.fk(f)).collect();
    let jump = |a: &WorldPose, b: &WorldPose| {
        a.position
            .iter()
            .zip(&b.position)
            .map(|(p, q)| p.distance(*q))
            .fold(0.0, f64::max)
    };
    let mut jumps: Vec<f64> = w.windows(2).map(|p| jump(&p[0], &p[1])).collect();
    let first = jumps[0];
    jumps.sort_by(|a, b| a.total_cmp(b));
    let median = jumps[jumps.len() / 2];
    if first > 10.0 * median && first > 0.0 {
        c.translation.drain(..j);
        c.rotation.drain(..j);
        true
    } else {
        false
    }
}

/// The quaternion of a turn by `a` rad about +Y (libm: the same bits natively and in WASM).
pub fn yaw_quat(a: f64) -> DQuat {
    let h = 0.5 * a;
    DQuat::from_xyzw(0.0, libm::sin(h), 0.0, libm::cos(h))
}

/// A rigid motion of the ground plane: a turn by `theta` about +Y, then a shift (x0, z0):
/// (x, y, z) ↦ (x cos θ + z sin θ + x0, y, −x sin θ + z cos θ + z0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Planar {
    pub theta: f64,
    pub x0: f64,
    pub z0: f64,
    pub cos: f64,
    pub sin: f64,
}

impl Planar {
    pub const IDENTITY: Planar = Planar {
        theta: 0.0,
        x0: 0.0,
        z0: 0.0,
        cos: 1.0,
        sin: 0.0,
    };

    pub fn new(theta: f64, x0: f64, z0: f64) -> Planar {
        Planar {
            theta,
            x0,
            z0,
            cos: libm::cos(theta),
            sin: libm::sin(theta),
        }
    }

    /// Applies the motion to a point.
    pub fn apply(&self, p: DVec3) -> DVec3 {
        DVec3::new(
            p.x * self.cos + p.z * self.sin + self.x0,
            p.y,
            -p.x * self.sin + p.z * self.cos + self.z0,
        )
    }

    /// Turns a direction (no shift).
    pub fn turn(&self, p: DVec3) -> DVec3 {
        DVec3::new(
            p.x * self.cos + p.z * self.sin,
            p.y,
            -p.x * self.sin + p.z * self.cos,
        )
    }

    /// `self ∘ other`: first `other`, then `self`.
    pub fn then(&self, other: &Planar) -> Planar {
        let t = self.apply(DVec3::new(other.x0, 0.0, other.z0));
        Planar::new(self.theta + other.theta, t.x, t.z)
    }

    /// The turn by `a` about the vertical through `c`, after `self`.
    pub fn turned_about(&self, c: DVec3, a: f64) -> Planar {
        let r = Planar::new(a, 0.0, 0.0);
        let back = r.apply(DVec3::new(self.x0 - c.x, 0.0, self.z0 - c.z));
        Planar::new(self.theta + a, back.x + c.x, back.z + c.z)
    }

    /// A local pose with its root moved by this motion (root joint 0).
    pub fn pose(&self, p: &Pose) -> Pose {
        let mut out = p.clone();
        out.translation[0] = self.apply(p.translation[0]);
        out.rotation[0] = (yaw_quat(self.theta) * p.rotation[0]).normalize();
        out
    }
}

fn lower(s: &str) -> String {
    s.to_ascii_lowercase()
}

/// The first difference between two hierarchies, in words, or `None` when they match.
fn hierarchy_difference(a: &Clip, an: &str, b: &Clip, bn: &str) -> Option<String> {
    let (ja, jb) = (&a.skeleton.joints, &b.skeleton.joints);
    for i in 0..ja.len().max(jb.len()) {
        match (ja.get(i), jb.get(i)) {
            (Some(x), Some(y)) if x.name != y.name => {
                return Some(format!(
                    "{an} and {bn} have different skeletons: joint {i} is '{}' in {an} but '{}' in {bn}",
                    x.name, y.name
                ))
            }
            (Some(x), Some(y)) if x.parent != y.parent => {
                let name = |c: &Clip, p: Option<usize>| {
                    p.map_or("none (a root)".to_string(), |p| {
                        format!("'{}'", c.skeleton.joints[p].name)
                    })
                };
                return Some(format!(
                    "{an} and {bn} have different skeletons: joint {i} '{}' has parent {} in {an} but {} in {bn}",
                    x.name,
                    name(a, x.parent),
                    name(b, y.parent)
                ));
            }
            (Some(x), None) => {
                return Some(format!(
                    "{an} and {bn} have different skeletons: joint {i} '{}' of {an} is missing in {bn} ({} joints)",
                    x.name,
                    jb.len()
                ))
            }
            (None, Some(y)) => {
                return Some(format!(
                    "{an} and {bn} have different skeletons: joint {i} '{}' of {bn} is missing in {an} ({} joints)",
                    y.name,
                    ja.len()
                ))
            }
            _ => {}
        }
    }
    None
}

/// The clip in metres and Y-up: offsets and translations scaled, the root turned to Y-up.
fn to_metres_y_up(clip: &Clip, u: &Units) -> Clip {
    let mut c = clip.clone();
    let s = u.scale;
    for j in &mut c.skeleton.joints {
        j.offset *= s;
    }
    for e in &mut c.skeleton.end_sites {
        e.offset *= s;
    }
    let n = c.skeleton.len();
    let up = u.rotation();
    for (i, t) in c.translation.iter_mut().enumerate() {
        if i % n == 0 {
            *t = u.point(*t);
        } else {
            *t *= s;
        }
    }
    if up != DQuat::IDENTITY {
        for q in c.rotation.iter_mut().step_by(n) {
            *q = (up * *q).normalize();
        }
    }
    c
}

/// Joint world positions of every frame of a clip.
fn clip_positions(c: &Clip) -> Vec<DVec3> {
    let mut out = Vec::with_capacity(c.frames() * c.skeleton.len());
    for f in 0..c.frames() {
        out.extend(c.fk(f).position);
    }
    out
}

/// A looping clip followed by a second cycle: the copy aligned (ground-plane motion of the
/// joint cloud) on the last frame, then moved on by the root's last one-frame step, so that its
/// first frame follows the last one as the loop does.
fn unroll(c: &Clip, weights: &[f64]) -> Clip {
    let n = c.frames();
    let j = c.skeleton.len();
    if n < 3 {
        return c.clone();
    }
    let last = c.fk(n - 1).position;
    let first = c.fk(0).position;
    let a = distance::align(&last, &first, weights);
    let root = c.root_trajectory();
    let step = root[n - 1] - root[n - 2];
    let t = Planar::new(a.theta, a.x0 + step.x, a.z0 + step.z);
    let mut out = c.clone();
    for f in 0..n {
        let p = t.pose(&c.pose(f));
        out.translation.extend(p.translation);
        out.rotation.extend(p.rotation);
    }
    debug_assert_eq!(out.translation.len(), 2 * n * j);
    out
}

/// Per-joint weights of scheme `scheme` (see [`super::WEIGHTS`]).
pub fn joint_weights(clip: &Clip, scheme: &str) -> Vec<f64> {
    let s = &clip.skeleton;
    let mut depth = vec![0usize; s.len()];
    for (i, j) in s.joints.iter().enumerate() {
        if let Some(p) = j.parent {
            depth[i] = depth[p] + 1;
        }
    }
    let legs = find_legs(clip);
    (0..s.len())
        .map(|i| match scheme {
            "depth" => 1.0 / (1.0 + depth[i] as f64),
            "legs" => {
                let in_leg = legs.is_some_and(|l| {
                    l.iter().any(|leg| {
                        let mut k = Some(i);
                        while let Some(x) = k {
                            if x == leg.hip {
                                return true;
                            }
                            k = s.joints[x].parent;
                        }
                        false
                    })
                });
                if in_leg {
                    2.0
                } else {
                    1.0
                }
            }
            _ => 1.0,
        })
        .collect()
}

/// The legs (left, right) by joint names: the ankle is the joint named `*ankle*` or `*foot*`
/// (not `*toe*`) of each side (`left`/`l_`/`L` prefix, `right`/`r_`/`R` prefix), the knee its
/// parent, the hip the knee's parent.
pub fn find_legs(clip: &Clip) -> Option<[Leg; 2]> {
    let s = &clip.skeleton;
    let side = |name: &str| -> Option<usize> {
        let l = lower(name);
        let c: Vec<char> = name.chars().take(2).collect();
        let prefixed = |x: char| {
            c.len() == 2
                && c[0].to_ascii_lowercase() == x
                && (c[1].is_ascii_uppercase() || c[1] == '_')
        };
        if l.starts_with("left") || prefixed('l') {
            Some(0)
        } else if l.starts_with("right") || prefixed('r') {
            Some(1)
        } else {
            None
        }
    };
    let mut legs: [Option<Leg>; 2] = [None, None];
    for (i, j) in s.joints.iter().enumerate() {
        let l = lower(&j.name);
        if !(l.contains("ankle") || l.contains("foot")) || l.contains("toe") {
            continue;
        }
        let Some(sd) = side(&j.name) else { continue };
        if legs[sd].is_some() {
            continue;
        }
        let knee = j.parent?;
        let hip = s.joints[knee].parent?;
        legs[sd] = Some(Leg {
            hip,
            knee,
            ankle: i,
        });
    }
    Some([legs[0]?, legs[1]?])
}

impl Database {
    /// The database of `sources` (one skeleton), at `fps` frames per second (0: the files' own
    /// rate, which must then agree), weights `scheme`. Errors name the file.
    pub fn new(sources: &[Source], fps: u32, scheme: &str) -> Result<Database, String> {
        if sources.is_empty() {
            return Err("motion_graph needs at least one clip".into());
        }
        let mut raw = Vec::with_capacity(sources.len());
        for s in sources {
            let b = bvh::parse(&s.text).map_err(|e| format!("{}: {e}", s.name))?;
            if b.joints.is_empty() || b.frames == 0 {
                return Err(format!("{}: no joints or no frames", s.name));
            }
            if b.joints.iter().skip(1).any(|j| j.parent.is_none()) {
                return Err(format!(
                    "{}: more than one root joint (the motion graph needs one skeleton tree)",
                    s.name
                ));
            }
            raw.push(Clip::from_bvh(&b));
        }
        for (i, c) in raw.iter().enumerate().skip(1) {
            if let Some(m) = hierarchy_difference(&raw[0], &sources[0].name, c, &sources[i].name) {
                return Err(m);
            }
        }
        let units = Units::detect(&raw[0]);
        let frame_time = if fps == 0 {
            let ft = raw[0].frame_time;
            for (i, c) in raw.iter().enumerate() {
                if (c.frame_time - ft).abs() > 1e-3 * ft {
                    return Err(format!(
                        "{} runs at {:.3} Hz but {} at {:.3} Hz: give a common frame rate (fps > 0)",
                        sources[0].name,
                        1.0 / ft,
                        sources[i].name,
                        1.0 / c.frame_time
                    ));
                }
            }
            ft
        } else {
            1.0 / f64::from(fps)
        };
        if !(frame_time.is_finite() && frame_time > 0.0) {
            return Err(format!(
                "{}: frame time {frame_time} s is not positive",
                sources[0].name
            ));
        }
        let weights = joint_weights(&raw[0], scheme);
        let mut clips = Vec::with_capacity(raw.len());
        let mut notes = Vec::new();
        for (c, s) in raw.iter().zip(sources) {
            let mut c = to_metres_y_up(c, &units);
            if drop_rest_frame(&mut c) {
                notes.push(format!(
                    "{}: first frame dropped (a rest pose: its jump to the next frame is more than 10 times the clip's median)",
                    s.name
                ));
            }
            // fps 0: rates within 0.1 % are one rate written with fewer digits, kept as they are
            if fps != 0 && (c.frame_time - frame_time).abs() > 1e-9 * frame_time {
                c = c
                    .retime(frame_time)
                    .map_err(|e| format!("{}: {e}", s.name))?;
            }
            c.frame_time = frame_time;
            if s.looped {
                c = unroll(&c, &weights);
            }
            clips.push(c);
        }
        let joints = raw[0].skeleton.len();
        let mut start = Vec::with_capacity(clips.len());
        let mut positions = Vec::new();
        for c in &clips {
            start.push(positions.len() / joints);
            positions.extend(clip_positions(c));
        }
        let legs = find_legs(&clips[0]);
        let mut db = Database {
            names: sources.iter().map(|s| s.name.clone()).collect(),
            clips,
            start,
            frame_time,
            joints,
            positions,
            weights,
            legs,
            contact: Vec::new(),
            unit: units.unit,
            scale: units.scale,
            notes,
        };
        db.contact = db.contacts(0.05, 0.4);
        Ok(db)
    }

    /// Total frames.
    pub fn frames(&self) -> usize {
        self.positions.len() / self.joints.max(1)
    }

    /// Frames of clip `c`.
    pub fn clip_frames(&self, c: usize) -> usize {
        self.clips[c].frames()
    }

    /// The joint positions of frame `f` of clip `c`.
    pub fn cloud(&self, c: usize, f: usize) -> &[DVec3] {
        let g = self.start[c] + f;
        &self.positions[g * self.joints..(g + 1) * self.joints]
    }

    /// The joint positions of frames f..f+k of clip `c`, frame-major.
    pub fn window(&self, c: usize, f: usize, k: usize) -> &[DVec3] {
        let g = self.start[c] + f;
        &self.positions[g * self.joints..(g + k) * self.joints]
    }

    /// Foot contacts per frame (left, right): ankle less than `height` m above the clip's lowest
    /// ankle and horizontal speed under `speed` m/s (central differences). All false without
    /// legs.
    pub fn contacts(&self, height: f64, speed: f64) -> Vec<[bool; 2]> {
        let mut out = vec![[false; 2]; self.frames()];
        let Some(legs) = self.legs else { return out };
        for c in 0..self.clips.len() {
            let n = self.clip_frames(c);
            for (s, leg) in legs.iter().enumerate() {
                let y = |f: usize| self.cloud(c, f)[leg.ankle].y;
                let ground = (0..n).map(y).fold(f64::INFINITY, f64::min);
                for f in 0..n {
                    let (a, b) = (f.saturating_sub(1), (f + 1).min(n - 1));
                    let d = self.cloud(c, b)[leg.ankle] - self.cloud(c, a)[leg.ankle];
                    let v = (d.x * d.x + d.z * d.z).sqrt()
                        / (((b - a).max(1)) as f64 * self.frame_time);
                    out[self.start[c] + f][s] = y(f) - ground < height && v < speed;
                }
            }
        }
        out
    }

    /// The local pose of frame `f` of clip `c`.
    pub fn pose(&self, c: usize, f: usize) -> Pose {
        self.clips[c].pose(f)
    }

    /// Forward kinematics of a pose with this database's hierarchy.
    pub fn fk(&self, p: &Pose) -> WorldPose {
        self.clips[0].skeleton.fk(p)
    }
}
