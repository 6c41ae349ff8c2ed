//! The 3D biped of the chapter's second scene: the ragdoll chapter's description of the
//! DeepMimic humanoid ([`RagdollDesc`], built by [`crate::common::physics::build::build`] from
//! the motion library's `walk` clip) turned into an articulated [`Model`] standing upright.
//!
//! What comes from the description: the 13 bodies (pelvis, chest, neck, upper arms, forearms,
//! thighs, shanks, feet), their masses (52.0 kg in all for `walk`) and capsule inertias, the
//! bone lengths (thigh 0.422 m, shank 0.410 m, ...) and the joint offsets (hip half-width
//! 0.085 m, shoulders 0.183 m), and the joint types (ball joints, hinge knees and elbows).
//! What is ours: the rest pose — every body frame aligned with the world at zero coordinates,
//! standing straight, arms hanging, left and right made exactly symmetric — and each foot as a
//! box (its mass and the capsule's size: ankle [`FootBox::height`] above the sole) whose four
//! sole corners touch the ground.
//!
//! World (as the planar biped's): x forward, y up, z to the character's right, so a rotation
//! about +z by a positive angle swings a thigh forward, leans the trunk back, lifts a toe, and
//! a negative knee angle bends the knee — the paper's signs.
//!
//! Coordinates: a floating base of three massless prismatic joints (x, y, z: the pelvis's
//! position) carrying the pelvis on a ball joint (its world orientation), then ball joints at
//! the waist, neck, shoulders, hips and ankles and hinges (about z) at the elbows and knees.

use glam::{DMat3, DVec3};

use crate::articulated::model::{Body, Joint, Model};
use crate::common::physics::build::{BodyDesc, RagdollDesc};
use crate::common::physics::segment::{Segment, Side};

/// Body indices.
pub const SLIDE_X: usize = 0;
pub const PELVIS: usize = 3;
pub const CHEST: usize = 4;
pub const NECK: usize = 5;
/// Upper arm of side `s` (0: right, 1: left); the forearm is the next body.
pub const fn upper_arm(s: usize) -> usize {
    6 + 2 * s
}
/// Thigh of leg `l` (0: right, the stance leg of state 0; 1: left); shank +1, foot +2.
pub const fn thigh(l: usize) -> usize {
    10 + 3 * l
}
pub const fn shank(l: usize) -> usize {
    11 + 3 * l
}
pub const fn foot(l: usize) -> usize {
    12 + 3 * l
}
pub const N_BODIES: usize = 16;

/// The actuated joints, named by the body they move (the report's `max_torque` keys).
pub const JOINT_NAMES: [&str; 12] = [
    "waist",
    "neck",
    "shoulder_r",
    "elbow_r",
    "shoulder_l",
    "elbow_l",
    "hip_r",
    "knee_r",
    "ankle_r",
    "hip_l",
    "knee_l",
    "ankle_l",
];
/// The body moved by each of [`JOINT_NAMES`].
pub const JOINT_BODIES: [usize; 12] = [4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15];

/// The foot's contact box, in the foot frame (origin at the ankle, x forward, y up).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootBox {
    /// Heel: this far behind the ankle (m).
    pub heel: f64,
    /// Toe: this far ahead of the ankle (m).
    pub toe: f64,
    /// Half the width (m).
    pub half_width: f64,
    /// The ankle's height above the sole (m).
    pub height: f64,
}

impl FootBox {
    /// The four sole corners (heel right, heel left, toe right, toe left) in the foot frame.
    pub fn corners(&self) -> [DVec3; 4] {
        let (y, w) = (-self.height, self.half_width);
        [
            DVec3::new(-self.heel, y, w),
            DVec3::new(-self.heel, y, -w),
            DVec3::new(self.toe, y, w),
            DVec3::new(self.toe, y, -w),
        ]
    }
}

/// The 3D biped: its model and the sizes the controller reads.
#[derive(Clone, Debug, PartialEq)]
pub struct Body3d {
    pub model: Model,
    pub foot: FootBox,
    /// The pelvis origin's height when standing straight, soles flat on y = 0 (m).
    pub stand_height: f64,
    /// Total mass (kg).
    pub mass: f64,
    /// The chest's centre of mass in the chest frame (where pushes act).
    pub chest_com: DVec3,
}

fn find(desc: &RagdollDesc, seg: Segment, side: Side) -> Result<usize, String> {
    desc.bodies
        .iter()
        .position(|b| b.segment == seg && b.side == side)
        .ok_or_else(|| {
            format!(
                "skeleton '{}': no {seg:?} body on the {side:?} side (the 3D walker needs the DeepMimic humanoid's 13 bodies)",
                desc.skeleton
            )
        })
}

/// `(joint anchor in the parent's capsule frame, own anchor in the child's capsule frame)` of
/// the joint that moves body `child`.
fn anchors(desc: &RagdollDesc, child: usize) -> Result<(DVec3, DVec3), String> {
    desc.joints
        .iter()
        .find(|j| j.child == child)
        .map(|j| (j.anchor_parent, j.anchor_child))
        .ok_or_else(|| format!("body '{}' has no joint", desc.bodies[child].name))
}

/// A trunk capsule frame (x left, y up, z forward) in ours (x forward, y up, z right).
fn trunk_axes(v: DVec3) -> DVec3 {
    DVec3::new(v.z, v.y, -v.x)
}

fn diag(i: [f64; 3]) -> DMat3 {
    DMat3::from_diagonal(DVec3::from(i))
}

impl Body3d {
    /// The standing biped of `desc` (the DeepMimic humanoid), gravity `g` (m/s²).
    pub fn new(desc: &RagdollDesc, g: f64) -> Result<Body3d, String> {
        use Segment::*;
        use Side::{Centre, Left, Right};
        let pelvis = find(desc, Pelvis, Centre)?;
        let chest = find(desc, Spine, Centre)?;
        let neck = find(desc, Neck, Centre)?;
        let sides = [Right, Left];
        let per_side = |seg: Segment| -> Result<[usize; 2], String> {
            Ok([find(desc, seg, sides[0])?, find(desc, seg, sides[1])?])
        };
        let (upper, fore) = (per_side(UpperArm)?, per_side(Forearm)?);
        let (thighs, shanks, feet) = (per_side(Thigh)?, per_side(Shin)?, per_side(Foot)?);
        let b = |i: usize| -> &BodyDesc { &desc.bodies[i] };
        let len = |v: DVec3| v.length();
        // offsets from each parent joint (our frames; a body's origin is its joint)
        let (ap_chest, ac_chest) = anchors(desc, chest)?;
        let (ap_neck, ac_neck) = anchors(desc, neck)?;
        let central = |v: DVec3| {
            let t = trunk_axes(v);
            DVec3::new(t.x, t.y, 0.0)
        };
        let chest_at = central(ap_chest);
        let chest_com = central(-ac_chest);
        let neck_at = central(ap_neck - ac_chest);
        let neck_com = central(-ac_neck);
        // bilateral offsets: the mean of both sides, mirrored
        let mirror = |r: DVec3, l: DVec3| {
            let (r, l) = (trunk_axes(r), trunk_axes(l));
            DVec3::new(
                0.5 * (r.x + l.x),
                0.5 * (r.y + l.y),
                0.5 * (r.z - l.z).abs(),
            )
        };
        let mut shoulder = [DVec3::ZERO; 2];
        let mut hip = [DVec3::ZERO; 2];
        for s in 0..2 {
            shoulder[s] = anchors(desc, upper[s])?.0 - ac_chest;
            hip[s] = anchors(desc, thighs[s])?.0;
        }
        let shoulder_at = mirror(shoulder[0], shoulder[1]);
        let hip_at = mirror(hip[0], hip[1]);
        let mean = |f: &dyn Fn(usize) -> Result<f64, String>| -> Result<f64, String> {
            Ok(0.5 * (f(0)? + f(1)?))
        };
        let upper_com = mean(&|s| Ok(len(anchors(desc, upper[s])?.1)))?;
        let upper_len = mean(&|s| Ok(len(anchors(desc, fore[s])?.0 - anchors(desc, upper[s])?.1)))?;
        let fore_com = mean(&|s| Ok(len(anchors(desc, fore[s])?.1)))?;
        let thigh_com = mean(&|s| Ok(len(anchors(desc, thighs[s])?.1)))?;
        let thigh_len = mean(&|s| {
            Ok(len(
                anchors(desc, shanks[s])?.0 - anchors(desc, thighs[s])?.1
            ))
        })?;
        let shank_com = mean(&|s| Ok(len(anchors(desc, shanks[s])?.1)))?;
        let shank_len =
            mean(&|s| Ok(len(anchors(desc, feet[s])?.0 - anchors(desc, shanks[s])?.1)))?;
        let fb = b(feet[0]);
        let foot = FootBox {
            heel: fb.radius + 0.02,
            toe: 2.0 * fb.half_height + fb.radius,
            half_width: 1.25 * fb.radius,
            height: 2.0 * fb.radius,
        };
        let foot_mass = 0.5 * (fb.mass + b(feet[1]).mass);
        let (fl, fh, fw) = (foot.heel + foot.toe, foot.height, 2.0 * foot.half_width);
        let foot_inertia = DMat3::from_diagonal(DVec3::new(
            foot_mass * (fh * fh + fw * fw) / 12.0,
            foot_mass * (fl * fl + fw * fw) / 12.0,
            foot_mass * (fl * fl + fh * fh) / 12.0,
        ));
        let foot_com = DVec3::new(0.5 * (foot.toe - foot.heel), -0.5 * foot.height, 0.0);

        let down = |l: f64| DVec3::new(0.0, -l, 0.0);
        let part = |name: &str,
                    parent: usize,
                    joint: Joint,
                    origin: DVec3,
                    mass: f64,
                    com: DVec3,
                    inertia: DMat3,
                    radius: f64,
                    half: DVec3| Body {
            name: name.to_string(),
            parent: Some(parent),
            joint,
            origin,
            tree: DMat3::IDENTITY,
            mass,
            com,
            inertia,
            q_index: 0,
            v_index: 0,
            shape: (com - half, com + half, radius),
        };
        let slide = |name: &str, parent: Option<usize>, axis: DVec3| Body {
            name: name.to_string(),
            parent,
            joint: Joint::Prismatic(axis),
            origin: DVec3::ZERO,
            tree: DMat3::IDENTITY,
            mass: 0.0,
            com: DVec3::ZERO,
            inertia: DMat3::ZERO,
            q_index: 0,
            v_index: 0,
            shape: (DVec3::ZERO, DVec3::ZERO, 0.0),
        };
        let up = |h: f64| DVec3::new(0.0, h, 0.0);
        let pb = b(pelvis);
        let mut bodies = vec![
            slide("slide_x", None, DVec3::X),
            slide("slide_y", Some(0), DVec3::Y),
            slide("slide_z", Some(1), DVec3::Z),
            part(
                "pelvis",
                2,
                Joint::Ball,
                DVec3::ZERO,
                pb.mass,
                DVec3::ZERO,
                diag(pb.inertia),
                pb.radius,
                up(pb.half_height),
            ),
            part(
                "chest",
                PELVIS,
                Joint::Ball,
                chest_at,
                b(chest).mass,
                chest_com,
                diag(b(chest).inertia),
                b(chest).radius,
                up(b(chest).half_height),
            ),
            part(
                "neck",
                CHEST,
                Joint::Ball,
                neck_at,
                b(neck).mass,
                neck_com,
                diag(b(neck).inertia),
                b(neck).radius,
                up(b(neck).half_height),
            ),
        ];
        let side_z = [1.0, -1.0];
        let names = ["r", "l"];
        for s in 0..2 {
            let at = DVec3::new(shoulder_at.x, shoulder_at.y, side_z[s] * shoulder_at.z);
            let (u, f) = (b(upper[s]), b(fore[s]));
            let ui = bodies.len();
            bodies.push(part(
                &format!("upper_arm_{}", names[s]),
                CHEST,
                Joint::Ball,
                at,
                u.mass,
                down(upper_com),
                diag(u.inertia),
                u.radius,
                up(u.half_height),
            ));
            bodies.push(part(
                &format!("forearm_{}", names[s]),
                ui,
                Joint::Hinge(DVec3::Z),
                down(upper_len),
                f.mass,
                down(fore_com),
                diag(f.inertia),
                f.radius,
                up(f.half_height),
            ));
        }
        for l in 0..2 {
            let at = DVec3::new(hip_at.x, hip_at.y, side_z[l] * hip_at.z);
            let (t, k) = (b(thighs[l]), b(shanks[l]));
            bodies.push(part(
                &format!("thigh_{}", names[l]),
                PELVIS,
                Joint::Ball,
                at,
                t.mass,
                down(thigh_com),
                diag(t.inertia),
                t.radius,
                up(t.half_height),
            ));
            bodies.push(part(
                &format!("shank_{}", names[l]),
                thigh(l),
                Joint::Hinge(DVec3::Z),
                down(thigh_len),
                k.mass,
                down(shank_com),
                diag(k.inertia),
                k.radius,
                up(k.half_height),
            ));
            bodies.push(part(
                &format!("foot_{}", names[l]),
                shank(l),
                Joint::Ball,
                down(shank_len),
                foot_mass,
                foot_com,
                foot_inertia,
                0.5 * foot.height,
                DVec3::new(0.5 * fl - 0.5 * foot.height, 0.0, 0.0),
            ));
        }
        debug_assert_eq!(bodies.len(), N_BODIES);
        let model = Model::new(
            bodies,
            DVec3::new(0.0, -g, 0.0),
            format!("simbicon biped 3d ({})", desc.skeleton),
        );
        let stand_height = -hip_at.y + thigh_len + shank_len + foot.height;
        Ok(Body3d {
            mass: model.total_mass(),
            model,
            foot,
            stand_height,
            chest_com,
        })
    }
}
