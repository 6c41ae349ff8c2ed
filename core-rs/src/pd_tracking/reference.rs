//! The mocap as a PD target: local joint rotations θd(t) and their rates θ̇d(t).
//!
//! Built from a parsed BVH in metres and Y-up (the unit and axis detection of
//! [`crate::common::skeleton::units`]), with every rotation computed by `libm` (see
//! [`super::rotation`]) so the targets have the same bits natively and in WASM. Sampling
//! is the skeleton's: slerp between the two nearest frames ([`crate::common::skeleton::Clip::sample`]),
//! and in a loop the root's horizontal displacement is added once per completed cycle
//! ([`crate::common::skeleton::Clip::sample_looped`]).
//!
//! θ̇d is a central finite difference of the sampled pose, `log(q(t+h)·q(t−h)⁻¹) / 2h`,
//! an angular velocity in the parent frame (world axes for a root).

use glam::{DQuat, DVec3};

use super::controller::WorldTargets;
use super::rotation::{angular_velocity, axis_rotation};
use crate::common::bvh::Bvh;
use crate::common::skeleton::units::{Units, UpAxis};
use crate::common::skeleton::{slerp, Clip, Pose, Skeleton, WorldPose};

/// The half-width of the finite difference, as a fraction of the frame time.
pub const FD_FRACTION: f64 = 0.25;

/// A clip ready to be tracked (metres, Y-up).
#[derive(Clone, Debug, PartialEq)]
pub struct Reference {
    /// The skeleton with offsets in metres (joint frames unchanged).
    pub skeleton: Skeleton,
    pub frame_time: f64,
    /// Local translations, frame-major (`[f * joints + j]`, metres; roots in world axes).
    pub translation: Vec<DVec3>,
    /// Local rotations, frame-major (roots in world axes, Y-up).
    pub rotation: Vec<DQuat>,
    /// What the detection found in the file.
    pub units: Units,
}

/// Desired state of every joint at one instant.
#[derive(Clone, Debug, PartialEq)]
pub struct Targets {
    /// The local pose: θd per joint, and the root's position.
    pub pose: Pose,
    /// θ̇d per joint: angular velocity of the joint relative to its parent, parent frame
    /// (rad/s); world axes for a root.
    pub omega: Vec<DVec3>,
    /// Root velocity per joint (m/s, world; zero for non-roots).
    pub velocity: Vec<DVec3>,
}

impl Reference {
    /// The motion of `b` in metres and Y-up (unit and up axis detected).
    pub fn from_bvh(b: &Bvh) -> Result<Reference, String> {
        let clip = Clip::from_bvh(b);
        Self::with_units(b, Units::detect(&clip))
    }

    /// The motion of `b` with the given units.
    pub fn with_units(b: &Bvh, units: Units) -> Result<Reference, String> {
        let mut skeleton = Skeleton::from_bvh(b);
        if skeleton.is_empty() {
            return Err("the BVH file has no joints".into());
        }
        if b.frames == 0 {
            return Err("the BVH file has no frames".into());
        }
        if !(b.frame_time.is_finite() && b.frame_time > 0.0) {
            return Err(format!("frame time {} s is not positive", b.frame_time));
        }
        let s = units.scale;
        for j in &mut skeleton.joints {
            j.offset *= s;
        }
        for e in &mut skeleton.end_sites {
            e.offset *= s;
        }
        // Z-up files: a −90° turn about X takes the file's axes to Y-up
        let up = match units.up {
            UpAxis::Y => DQuat::IDENTITY,
            UpAxis::Z => axis_rotation(0, -std::f64::consts::FRAC_PI_2),
        };
        let n = skeleton.len();
        let c = b.channels();
        let mut translation = Vec::with_capacity(b.frames * n);
        let mut rotation = Vec::with_capacity(b.frames * n);
        for f in 0..b.frames {
            let values = &b.motion[f * c..(f + 1) * c];
            for j in &skeleton.joints {
                let mut t = j.offset;
                let mut r = DQuat::IDENTITY;
                for (k, ch) in j.channels.iter().enumerate() {
                    let v = values[j.channel_start + k];
                    if ch.is_rotation() {
                        // R = R_1 · R_2 · R_3 in the order listed (skeleton's convention)
                        r *= axis_rotation(ch.axis(), v * (std::f64::consts::PI / 180.0));
                    } else {
                        t[ch.axis()] = v * s;
                    }
                }
                if j.parent.is_none() {
                    t = up * t;
                    r = up * r;
                }
                translation.push(t);
                rotation.push(r);
            }
        }
        Ok(Reference {
            skeleton,
            frame_time: b.frame_time,
            translation,
            rotation,
            units,
        })
    }

    /// Number of frames.
    pub fn frames(&self) -> usize {
        self.translation.len() / self.skeleton.len()
    }

    /// `(frames − 1)·frame_time` (s).
    pub fn duration(&self) -> f64 {
        self.frames().saturating_sub(1) as f64 * self.frame_time
    }

    fn frame(&self, f: usize) -> (&[DVec3], &[DQuat]) {
        let n = self.skeleton.len();
        (
            &self.translation[f * n..(f + 1) * n],
            &self.rotation[f * n..(f + 1) * n],
        )
    }

    /// The pose at `t` in [0, duration] (clamped): slerp between the nearest frames.
    pub fn sample(&self, t: f64) -> Pose {
        let last = self.frames() - 1;
        let u = if t.is_finite() {
            (t / self.frame_time).clamp(0.0, last as f64)
        } else {
            0.0
        };
        let f0 = (libm::floor(u) as usize).min(last);
        let f1 = (f0 + 1).min(last);
        let a = u - f0 as f64;
        let (t0, r0) = self.frame(f0);
        if f1 == f0 || a == 0.0 {
            return Pose {
                translation: t0.to_vec(),
                rotation: r0.to_vec(),
            };
        }
        let (t1, r1) = self.frame(f1);
        Pose {
            translation: t0.iter().zip(t1).map(|(p, q)| *p + (*q - *p) * a).collect(),
            rotation: r0.iter().zip(r1).map(|(p, q)| slerp(*p, *q, a)).collect(),
        }
    }

    /// The pose at `t` with the clip looped (root motion carried over each cycle, Y-up) or
    /// clamped to its last frame.
    pub fn pose_at(&self, t: f64, looped: bool) -> Pose {
        let d = self.duration();
        if !looped || d <= 0.0 || !t.is_finite() {
            return self.sample(t);
        }
        let cycles = libm::floor(t / d);
        let mut pose = self.sample(t - cycles * d);
        let n = self.skeleton.len();
        let last = self.frames() - 1;
        for (j, joint) in self.skeleton.joints.iter().enumerate() {
            if joint.parent.is_none() {
                let mut shift = self.translation[last * n + j] - self.translation[j];
                shift.y = 0.0;
                pose.translation[j] += shift * cycles;
            }
        }
        pose
    }

    /// θd, θ̇d and root velocities at `t` (see the module documentation).
    pub fn targets(&self, t: f64, looped: bool) -> Targets {
        let h = FD_FRACTION * self.frame_time;
        let (ta, tb) = if looped {
            (t - h, t + h)
        } else {
            let d = self.duration();
            ((t - h).max(0.0), (t + h).min(d))
        };
        let pose = self.pose_at(t, looped);
        let a = self.pose_at(ta, looped);
        let b = self.pose_at(tb, looped);
        let span = tb - ta;
        let omega = a
            .rotation
            .iter()
            .zip(&b.rotation)
            .map(|(qa, qb)| angular_velocity(*qa, *qb, span))
            .collect();
        let velocity = self
            .skeleton
            .joints
            .iter()
            .enumerate()
            .map(|(j, joint)| {
                if joint.parent.is_none() && span > 0.0 {
                    (b.translation[j] - a.translation[j]) / span
                } else {
                    DVec3::ZERO
                }
            })
            .collect();
        Targets {
            pose,
            omega,
            velocity,
        }
    }

    /// Forward kinematics of a pose of this reference (metres, Y-up).
    pub fn fk(&self, pose: &Pose) -> WorldPose {
        self.skeleton.fk(pose)
    }

    /// World linear and angular velocities of every joint at `t` (central differences of the
    /// forward kinematics; what a ragdoll needs to take over with the motion's velocities).
    pub fn world_velocities(&self, t: f64, looped: bool) -> (Vec<DVec3>, Vec<DVec3>) {
        let h = FD_FRACTION * self.frame_time;
        let (ta, tb) = if looped {
            (t - h, t + h)
        } else {
            ((t - h).max(0.0), (t + h).min(self.duration()))
        };
        let span = tb - ta;
        let wa = self.fk(&self.pose_at(ta, looped));
        let wb = self.fk(&self.pose_at(tb, looped));
        if span <= 0.0 {
            let n = self.skeleton.len();
            return (vec![DVec3::ZERO; n], vec![DVec3::ZERO; n]);
        }
        let v = wa
            .position
            .iter()
            .zip(&wb.position)
            .map(|(a, b)| (*b - *a) / span)
            .collect();
        let w = wa
            .rotation
            .iter()
            .zip(&wb.rotation)
            .map(|(a, b)| angular_velocity(*a, *b, span))
            .collect();
        (v, w)
    }

    /// The world pose and world velocities of every joint at `t` (what
    /// [`super::controller::Controller`] tracks).
    pub fn world_targets(&self, t: f64, looped: bool) -> WorldTargets {
        let pose = self.fk(&self.pose_at(t, looped));
        let (linvel, angvel) = self.world_velocities(t, looped);
        WorldTargets {
            pose,
            angvel,
            linvel,
        }
    }
}
