//! Skeletons and clips built from a BVH file: local joint transforms per frame as
//! quaternions, forward kinematics, slerp sampling between frames, retiming, root motion, and
//! unit/axis detection ([`units`]).
//!
//! Conventions (those of MotionBuilder, Blender and the CMU conversions):
//! - a joint's local transform is `M = T(t) · R`, with `t` its OFFSET where it has no position
//!   channel and the channel value where it has one (a position channel *replaces* that axis
//!   of the offset: Mixamo and Bandai files store the offset again in every frame);
//! - `R` is the product of the rotation channels in the order listed:
//!   `CHANNELS 3 Zrotation Xrotation Yrotation` gives `R = Rz(a) · Rx(b) · Ry(c)`;
//! - forward kinematics (slide 20): `R_j = R_parent · r_j`, `p_j = p_parent + R_parent · t_j`.
//!
//! Everything is `f64` and in file units; [`units::Units`] says how to scale and turn it to
//! metres and Y-up.

use glam::{DQuat, DVec3};

use crate::common::bvh::{Bvh, Channel};

pub mod units;

/// A joint of the skeleton.
#[derive(Clone, Debug, PartialEq)]
pub struct SkeletonJoint {
    /// Name from the file.
    pub name: String,
    /// Parent joint; `None` for a root. Parents come before their children.
    pub parent: Option<usize>,
    /// Rest translation in the parent's frame (file units).
    pub offset: DVec3,
    /// The joint's channels in file order (the channel layout of a frame).
    pub channels: Vec<Channel>,
    /// Index of the first channel of this joint in a frame's values.
    pub channel_start: usize,
}

impl SkeletonJoint {
    /// Number of rotational degrees of freedom stored (0..=3).
    pub fn rotation_dofs(&self) -> usize {
        self.channels.iter().filter(|c| c.is_rotation()).count()
    }

    /// True when the joint stores at least one translation channel.
    pub fn has_position(&self) -> bool {
        self.channels.iter().any(|c| !c.is_rotation())
    }
}

/// The tip of a leaf bone, fixed in its parent joint's frame.
#[derive(Clone, Debug, PartialEq)]
pub struct SkeletonEnd {
    pub parent: usize,
    /// Offset in the parent's frame (file units).
    pub offset: DVec3,
}

/// The far end of a bone.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BoneEnd {
    Joint(usize),
    EndSite(usize),
}

/// A bone: a segment from a joint to one of its children (or end sites), rigid in the
/// joint's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bone {
    /// The joint that moves the bone.
    pub joint: usize,
    pub end: BoneEnd,
    /// The bone's vector in the joint's frame (file units): the child's offset.
    pub offset: DVec3,
}

/// The joint hierarchy: names, parents, offsets and channel layout.
#[derive(Clone, Debug, PartialEq)]
pub struct Skeleton {
    pub joints: Vec<SkeletonJoint>,
    pub end_sites: Vec<SkeletonEnd>,
}

fn v3(a: [f64; 3]) -> DVec3 {
    DVec3::new(a[0], a[1], a[2])
}

impl Skeleton {
    /// The hierarchy of a parsed file.
    pub fn from_bvh(b: &Bvh) -> Skeleton {
        Skeleton {
            joints: b
                .joints
                .iter()
                .map(|j| SkeletonJoint {
                    name: j.name.clone(),
                    parent: j.parent,
                    offset: v3(j.offset),
                    channels: j.channels.clone(),
                    channel_start: j.channel_start,
                })
                .collect(),
            end_sites: b
                .end_sites
                .iter()
                .map(|e| SkeletonEnd {
                    parent: e.parent,
                    offset: v3(e.offset),
                })
                .collect(),
        }
    }

    /// Number of joints (end sites not counted).
    pub fn len(&self) -> usize {
        self.joints.len()
    }

    /// True for a skeleton without joints.
    pub fn is_empty(&self) -> bool {
        self.joints.is_empty()
    }

    /// Channels per frame.
    pub fn channels(&self) -> usize {
        self.joints.iter().map(|j| j.channels.len()).sum()
    }

    /// Index of the joint named `name`.
    pub fn find(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Child joints of `j`, in file order.
    pub fn children(&self, j: usize) -> Vec<usize> {
        (0..self.joints.len())
            .filter(|&c| self.joints[c].parent == Some(j))
            .collect()
    }

    /// Every bone: joint → child joint, and joint → end site.
    pub fn bones(&self) -> Vec<Bone> {
        let mut out = Vec::new();
        for (c, joint) in self.joints.iter().enumerate() {
            if let Some(p) = joint.parent {
                out.push(Bone {
                    joint: p,
                    end: BoneEnd::Joint(c),
                    offset: joint.offset,
                });
            }
        }
        for (e, site) in self.end_sites.iter().enumerate() {
            out.push(Bone {
                joint: site.parent,
                end: BoneEnd::EndSite(e),
                offset: site.offset,
            });
        }
        out
    }

    /// The local pose of one frame of channel values (`values.len() == self.channels()`).
    pub fn pose_from_channels(&self, values: &[f64]) -> Pose {
        let mut pose = Pose {
            translation: Vec::with_capacity(self.joints.len()),
            rotation: Vec::with_capacity(self.joints.len()),
        };
        for j in &self.joints {
            let (t, r) = joint_local(
                j,
                &values[j.channel_start..j.channel_start + j.channels.len()],
            );
            pose.translation.push(t);
            pose.rotation.push(r);
        }
        pose
    }

    /// The rest pose: offsets, no rotation.
    pub fn rest_pose(&self) -> Pose {
        Pose {
            translation: self.joints.iter().map(|j| j.offset).collect(),
            rotation: vec![DQuat::IDENTITY; self.joints.len()],
        }
    }

    /// Forward kinematics of a local pose: world position and rotation of every joint and the
    /// world position of every end site.
    pub fn fk(&self, pose: &Pose) -> WorldPose {
        let n = self.joints.len();
        let mut w = WorldPose {
            position: Vec::with_capacity(n),
            rotation: Vec::with_capacity(n),
            end_site: Vec::with_capacity(self.end_sites.len()),
        };
        for (j, joint) in self.joints.iter().enumerate() {
            let (t, r) = (pose.translation[j], pose.rotation[j]);
            match joint.parent {
                // p_j = p_parent + R_parent · t_j,  R_j = R_parent · r_j
                Some(p) => {
                    let rp = w.rotation[p];
                    w.position.push(w.position[p] + rp * t);
                    w.rotation.push((rp * r).normalize());
                }
                None => {
                    w.position.push(t);
                    w.rotation.push(r);
                }
            }
        }
        for e in &self.end_sites {
            w.end_site
                .push(w.position[e.parent] + w.rotation[e.parent] * e.offset);
        }
        w
    }

    /// The channel values that give `pose` (inverse of [`Skeleton::pose_from_channels`]).
    /// Exact for joints with 0, 1 or 3 rotation channels; a joint with 2 rotation channels
    /// keeps the best two-axis approximation.
    pub fn channels_from_pose(&self, pose: &Pose, out: &mut Vec<f64>) {
        for (j, joint) in self.joints.iter().enumerate() {
            let rot: Vec<Channel> = joint
                .channels
                .iter()
                .copied()
                .filter(|c| c.is_rotation())
                .collect();
            let angles = euler_angles(&rot, pose.rotation[j]);
            let mut k = 0;
            for c in &joint.channels {
                if c.is_rotation() {
                    out.push(angles[k]);
                    k += 1;
                } else {
                    out.push(pose.translation[j][c.axis()]);
                }
            }
        }
    }
}

/// A joint's local translation and rotation from its channel values (see the module docs).
pub fn joint_local(j: &SkeletonJoint, values: &[f64]) -> (DVec3, DQuat) {
    let mut t = j.offset;
    let mut r = DQuat::IDENTITY;
    for (c, &v) in j.channels.iter().zip(values) {
        if c.is_rotation() {
            // R = R_1 · R_2 · R_3 in the order the channels are listed
            r *= axis_rotation(c.axis(), v.to_radians());
        } else {
            t[c.axis()] = v;
        }
    }
    (t, r)
}

fn axis_rotation(axis: usize, a: f64) -> DQuat {
    match axis {
        0 => DQuat::from_rotation_x(a),
        1 => DQuat::from_rotation_y(a),
        _ => DQuat::from_rotation_z(a),
    }
}

/// Euler angles (degrees) of `q` for the listed rotation channels, such that the product of
/// the axis rotations in that order gives `q` (exact for 1 or 3 distinct axes).
pub fn euler_angles(order: &[Channel], q: DQuat) -> Vec<f64> {
    match order.len() {
        0 => Vec::new(),
        1 => {
            let a = order[0].axis();
            let (s, c) = (q.to_array()[a], q.w);
            vec![(2.0 * s.atan2(c)).to_degrees()]
        }
        _ => {
            // complete a 2-axis order with the missing axis, decompose, drop it
            let mut axes: Vec<usize> = order.iter().map(|c| c.axis()).collect();
            if axes.len() == 2 {
                let missing = 3 - axes[0] - axes[1];
                axes.push(missing);
            }
            let a = euler3(axes[0], axes[1], axes[2], q);
            a[..order.len()].iter().map(|x| x.to_degrees()).collect()
        }
    }
}

/// Angles (a, b, c) in radians with R = R_i(a) · R_j(b) · R_k(c), i, j, k distinct axes.
fn euler3(i: usize, j: usize, k: usize, q: DQuat) -> [f64; 3] {
    let m = glam::DMat3::from_quat(q);
    let e = |r: usize, c: usize| m.col(c)[r];
    // sign of the permutation (i, j, k): +1 for cyclic (x y z), -1 otherwise
    let s = if (j + 3 - i) % 3 == 1 { 1.0 } else { -1.0 };
    // For R = Ri(a) Rj(b) Rk(c): R[i][k] = s·sin(b); R[j][k], R[k][k] give a; R[i][j], R[i][i] give c
    let sb = (s * e(i, k)).clamp(-1.0, 1.0);
    let b = sb.asin();
    if sb.abs() < 1.0 - 1e-12 {
        let a = (-s * e(j, k)).atan2(e(k, k));
        let c = (-s * e(i, j)).atan2(e(i, i));
        [a, b, c]
    } else {
        // gimbal lock: put everything in a
        let a = (s * e(k, j)).atan2(e(j, j));
        [a, b, 0.0]
    }
}

/// Local joint transforms of one frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Pose {
    /// Local translation per joint (file units).
    pub translation: Vec<DVec3>,
    /// Local rotation per joint.
    pub rotation: Vec<DQuat>,
}

impl Pose {
    /// Interpolates two poses: lerp of translations, slerp of rotations (shortest arc), `u` in [0, 1].
    pub fn interpolate(&self, other: &Pose, u: f64) -> Pose {
        Pose {
            translation: self
                .translation
                .iter()
                .zip(&other.translation)
                .map(|(a, b)| a.lerp(*b, u))
                .collect(),
            rotation: self
                .rotation
                .iter()
                .zip(&other.rotation)
                .map(|(a, b)| slerp(*a, *b, u))
                .collect(),
        }
    }
}

/// Spherical linear interpolation on the shortest arc:
/// q(u) = sin((1−u)θ)/sin θ · a + sin(uθ)/sin θ · b, with cos θ = |a·b|.
/// Written with `libm` so that native and WASM builds give the same bits (std's `sin` and
/// `acos` are the platform's libm natively and a Rust port of musl on wasm32).
pub fn slerp(a: DQuat, b: DQuat, u: f64) -> DQuat {
    let mut d = a.dot(b);
    let b = if d < 0.0 {
        d = -d;
        -b
    } else {
        b
    };
    if d > 1.0 - 1e-12 {
        return (a + (b - a) * u).normalize();
    }
    let th = libm::acos(d.min(1.0));
    let s = libm::sin(th);
    (a * (libm::sin((1.0 - u) * th) / s) + b * (libm::sin(u * th) / s)).normalize()
}

/// World transforms of one frame.
#[derive(Clone, Debug, PartialEq)]
pub struct WorldPose {
    /// World position per joint (file units).
    pub position: Vec<DVec3>,
    /// World rotation per joint.
    pub rotation: Vec<DQuat>,
    /// World position per end site (file units).
    pub end_site: Vec<DVec3>,
}

/// A skeleton and its motion: local transforms per frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Clip {
    pub skeleton: Skeleton,
    /// Seconds between frames.
    pub frame_time: f64,
    /// Local translation, frame-major: `[f * joints + j]` (file units).
    pub translation: Vec<DVec3>,
    /// Local rotation, frame-major: `[f * joints + j]`.
    pub rotation: Vec<DQuat>,
}

impl Clip {
    /// The skeleton and motion of a parsed file.
    pub fn from_bvh(b: &Bvh) -> Clip {
        let mut clip = Clip::empty_for(b);
        clip.push_bvh_frames(b, b.frames);
        clip
    }

    /// The skeleton of a parsed file without frames yet (room reserved for all of them), to be
    /// filled by [`Clip::push_bvh_frames`] a slice at a time.
    pub fn empty_for(b: &Bvh) -> Clip {
        let skeleton = Skeleton::from_bvh(b);
        let n = skeleton.len();
        Clip {
            frame_time: b.frame_time,
            translation: Vec::with_capacity(b.frames * n),
            rotation: Vec::with_capacity(b.frames * n),
            skeleton,
        }
    }

    /// Appends up to `count` of the file's frames after those already in the clip; returns how
    /// many were added (0 once the clip holds them all).
    pub fn push_bvh_frames(&mut self, b: &Bvh, count: usize) -> usize {
        let c = b.channels();
        let from = self.frames();
        let to = (from + count).min(b.frames);
        if self.skeleton.is_empty() {
            return 0;
        }
        for f in from..to {
            let values = &b.motion[f * c..(f + 1) * c];
            for j in &self.skeleton.joints {
                let (t, r) = joint_local(
                    j,
                    &values[j.channel_start..j.channel_start + j.channels.len()],
                );
                self.translation.push(t);
                self.rotation.push(r);
            }
        }
        to - from
    }

    /// Number of frames.
    pub fn frames(&self) -> usize {
        self.translation.len() / self.skeleton.len().max(1)
    }

    /// Time from the first to the last frame (s): `(frames − 1) · frame_time`.
    pub fn duration(&self) -> f64 {
        self.frames().saturating_sub(1) as f64 * self.frame_time
    }

    /// The local pose of frame `f` (clamped to the last frame).
    pub fn pose(&self, f: usize) -> Pose {
        let n = self.skeleton.len();
        let f = f.min(self.frames().saturating_sub(1));
        Pose {
            translation: self.translation[f * n..(f + 1) * n].to_vec(),
            rotation: self.rotation[f * n..(f + 1) * n].to_vec(),
        }
    }

    /// Forward kinematics of frame `f`.
    pub fn fk(&self, f: usize) -> WorldPose {
        self.skeleton.fk(&self.pose(f))
    }

    /// The pose at time `t` (s), interpolated between the two nearest frames (slerp);
    /// `t` is clamped to [0, duration].
    pub fn sample(&self, t: f64) -> Pose {
        let last = self.frames().saturating_sub(1);
        let u = if t.is_finite() {
            (t / self.frame_time).clamp(0.0, last as f64)
        } else {
            0.0
        };
        let f0 = (u.floor() as usize).min(last);
        let f1 = (f0 + 1).min(last);
        let a = u - f0 as f64;
        if f1 == f0 || a == 0.0 {
            return self.pose(f0);
        }
        self.pose(f0).interpolate(&self.pose(f1), a)
    }

    /// The pose at time `t` of the clip played in a loop with root motion: each completed
    /// cycle adds the root's horizontal displacement over the clip (`up` is the vertical axis
    /// index, 1 for Y-up, 2 for Z-up).
    pub fn sample_looped(&self, t: f64, up: usize) -> Pose {
        let d = self.duration();
        if d <= 0.0 || !t.is_finite() {
            return self.sample(0.0);
        }
        let cycles = (t / d).floor();
        let mut pose = self.sample(t - cycles * d);
        let mut shift = self.root_displacement();
        shift[up] = 0.0;
        let roots: Vec<usize> = (0..self.skeleton.len())
            .filter(|&j| self.skeleton.joints[j].parent.is_none())
            .collect();
        for r in roots {
            pose.translation[r] += shift * cycles;
        }
        pose
    }

    /// World position of the first root at every frame (file units).
    pub fn root_trajectory(&self) -> Vec<DVec3> {
        let n = self.skeleton.len();
        (0..self.frames())
            .map(|f| self.translation[f * n])
            .collect()
    }

    /// Root displacement from the first frame to the last (file units).
    pub fn root_displacement(&self) -> DVec3 {
        let n = self.skeleton.len();
        let last = self.frames().saturating_sub(1);
        if n == 0 || self.translation.is_empty() {
            return DVec3::ZERO;
        }
        self.translation[last * n] - self.translation[0]
    }

    /// The same motion resampled every `frame_time` seconds (slerp between frames).
    pub fn retime(&self, frame_time: f64) -> Result<Clip, String> {
        if !(frame_time.is_finite() && frame_time > 0.0) {
            return Err(format!(
                "frame time must be a positive number of seconds, got {frame_time}"
            ));
        }
        let d = self.duration();
        let frames = (d / frame_time + 1e-9).floor() as usize + 1;
        if frames > 10_000_000 {
            return Err(format!("retiming to {frame_time} s gives {frames} frames"));
        }
        let mut out = Clip {
            skeleton: self.skeleton.clone(),
            frame_time,
            translation: Vec::with_capacity(frames * self.skeleton.len()),
            rotation: Vec::with_capacity(frames * self.skeleton.len()),
        };
        for f in 0..frames {
            let p = self.sample(f as f64 * frame_time);
            out.translation.extend(p.translation);
            out.rotation.extend(p.rotation);
        }
        Ok(out)
    }

    /// Back to BVH: channel values recomputed from the local transforms (the inverse of
    /// [`Clip::from_bvh`], exact up to rounding for 0-, 1- and 3-axis rotation joints).
    pub fn to_bvh(&self) -> Bvh {
        let s = &self.skeleton;
        let mut motion = Vec::with_capacity(self.frames() * s.channels());
        for f in 0..self.frames() {
            s.channels_from_pose(&self.pose(f), &mut motion);
        }
        Bvh {
            joints: s
                .joints
                .iter()
                .map(|j| crate::common::bvh::Joint {
                    name: j.name.clone(),
                    parent: j.parent,
                    offset: j.offset.to_array(),
                    channels: j.channels.clone(),
                    channel_start: j.channel_start,
                })
                .collect(),
            end_sites: s
                .end_sites
                .iter()
                .map(|e| crate::common::bvh::EndSite {
                    parent: e.parent,
                    offset: e.offset.to_array(),
                })
                .collect(),
            frame_time: self.frame_time,
            frames: self.frames(),
            motion,
            warnings: Vec::new(),
        }
    }
}
