//! The mechanisms of the chapter: a tree of rigid bodies, each joined to its parent (or to the
//! fixed world) by a hinge or a ball joint, in the frames of Featherstone's algorithms.
//!
//! Frames: a body's frame has its origin at its joint (the point it turns about). Its pose in
//! its parent's frame is `(origin, R_tree · R_joint(q))`: `origin` and `R_tree` fixed, `R_joint`
//! a rotation about the hinge `axis` (in the body frame) by the angle `q`, or the ball joint's
//! quaternion. World: metres, Y up; the root's parent frame is the world.
//!
//! Coordinates: `q` holds one angle per hinge and a unit quaternion (x, y, z, w) per ball joint;
//! `qd` one rate per hinge and, per ball joint, the angular velocity of the body relative to its
//! parent, in the body's own frame. A ball joint's motion subspace is then `S = [1₃; 0]`, a
//! hinge's `S = [axis; 0]`, both constant in the body frame. A prismatic joint (a slide along
//! `axis` by `q` metres, no rotation) has `S = [0; axis]`.

use glam::{DMat3, DQuat, DVec3};

use super::spatial::Motion;
use crate::common::physics::build::{JointKind, RagdollDesc};

/// A joint's type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Joint {
    /// One rotation about a unit axis of the body frame.
    Hinge(DVec3),
    /// Free rotation about the origin.
    Ball,
    /// One translation along a unit axis of the body frame (the planar floating base of the
    /// `simbicon` chapter: two of them and a hinge).
    Prismatic(DVec3),
}

impl Joint {
    /// Degrees of freedom (length in `qd`).
    pub fn nv(&self) -> usize {
        match self {
            Joint::Hinge(_) | Joint::Prismatic(_) => 1,
            Joint::Ball => 3,
        }
    }
    /// Length in `q`.
    pub fn nq(&self) -> usize {
        match self {
            Joint::Hinge(_) | Joint::Prismatic(_) => 1,
            Joint::Ball => 4,
        }
    }
    /// The motion subspace `S` of a one-degree-of-freedom joint as a unit motion (a hinge turns
    /// about its axis, a prismatic joint slides along it); `None` for a ball.
    pub fn unit_motion(&self) -> Option<Motion> {
        match *self {
            Joint::Hinge(axis) => Some(Motion::new(axis, DVec3::ZERO)),
            Joint::Prismatic(axis) => Some(Motion::new(DVec3::ZERO, axis)),
            Joint::Ball => None,
        }
    }
    pub fn name(&self) -> &'static str {
        match self {
            Joint::Hinge(_) => "hinge",
            Joint::Ball => "ball",
            Joint::Prismatic(_) => "prismatic",
        }
    }
}

/// One rigid body with the joint to its parent.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    pub name: String,
    /// Parent body; `None`: joined to the fixed world.
    pub parent: Option<usize>,
    pub joint: Joint,
    /// The joint's position (this body's frame origin) in the parent's frame (m).
    pub origin: DVec3,
    /// `R_tree`: this frame's orientation in the parent's frame at zero joint coordinates.
    pub tree: DMat3,
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the body frame (m).
    pub com: DVec3,
    /// Rotational inertia about the centre of mass, body axes (kg·m²).
    pub inertia: DMat3,
    /// Offsets of this joint's coordinates in `q` and `qd`.
    pub q_index: usize,
    pub v_index: usize,
    /// Drawn as a capsule from `shape.0` to `shape.1` (body frame) of radius `shape.2`.
    pub shape: (DVec3, DVec3, f64),
}

/// A tree of bodies, parents before children.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    pub bodies: Vec<Body>,
    /// Gravity (m/s², world).
    pub gravity: DVec3,
    /// Joint damping b: τ = −b·q̇ (N·m·s/rad).
    pub damping: f64,
    pub nq: usize,
    pub nv: usize,
    /// Children of each body.
    pub children: Vec<Vec<usize>>,
    /// What it is, for the read-outs (`chain:5 hinge`, `skeleton walk`).
    pub label: String,
}

/// A mechanism of the chapter, as the CLI and the panel name it.
#[derive(Clone, Debug, PartialEq)]
pub enum Mechanism {
    /// `chain:N`: N links in a line hanging from a fixed point.
    Chain(usize),
    /// `tree:N`: N links, each link's parent the link (i − 1) / 2: a binary tree.
    Tree(usize),
}

/// Most links of a chain or tree.
pub const MAX_LINKS: usize = 200;
/// Total length of a chain (m), whatever its number of links.
pub const CHAIN_LENGTH: f64 = 1.5;
/// Mass of each link of a chain or tree (kg).
pub const LINK_MASS: f64 = 1.0;
/// Radius of the rods (m): the links are solid cylinders.
pub const LINK_RADIUS: f64 = 0.02;
/// Height of the fixed point a chain or tree hangs from (m).
pub const HANG_HEIGHT: f64 = 2.0;

impl Mechanism {
    /// `chain:N` or `tree:N`.
    pub fn parse(s: &str) -> Result<Mechanism, String> {
        let (kind, n) = s
            .split_once(':')
            .ok_or_else(|| format!("mechanism '{s}': expected chain:N, tree:N or bvh:FILE"))?;
        let n: usize = n
            .parse()
            .map_err(|_| format!("mechanism '{s}': N must be a whole number"))?;
        if n == 0 || n > MAX_LINKS {
            return Err(format!("mechanism '{s}': N must be 1..={MAX_LINKS}"));
        }
        match kind {
            "chain" => Ok(Mechanism::Chain(n)),
            "tree" => Ok(Mechanism::Tree(n)),
            _ => Err(format!(
                "mechanism '{s}': expected chain:N, tree:N or bvh:FILE"
            )),
        }
    }
}

fn rod_inertia(m: f64, l: f64, r: f64) -> DMat3 {
    let t = m * (3.0 * r * r + l * l) / 12.0;
    DMat3::from_diagonal(DVec3::new(t, m * r * r / 2.0, t))
}

impl Model {
    /// A model from its bodies (parents before children): fills the coordinate offsets and
    /// the children lists.
    pub fn new(mut bodies: Vec<Body>, gravity: DVec3, label: String) -> Model {
        let (mut nq, mut nv) = (0, 0);
        let mut children = vec![Vec::new(); bodies.len()];
        for (i, b) in bodies.iter_mut().enumerate() {
            b.q_index = nq;
            b.v_index = nv;
            nq += b.joint.nq();
            nv += b.joint.nv();
            if let Some(p) = b.parent {
                assert!(p < i, "parents before children");
                children[p].push(i);
            }
        }
        Model {
            bodies,
            gravity,
            damping: 0.0,
            nq,
            nv,
            children,
            label,
        }
    }

    /// A chain or tree of rods with hinge (about z, and x on odd depths of a tree) or ball
    /// joints. A chain's links share [`CHAIN_LENGTH`]; a tree's links are 1.2 m / depth long.
    pub fn mechanism(m: &Mechanism, ball: bool, gravity: f64) -> Model {
        let g = DVec3::new(0.0, -gravity, 0.0);
        let jname = if ball { "ball" } else { "hinge" };
        // link i of length l: a rod hanging along −y from its joint, the root at HANG_HEIGHT
        let rod = |i: usize, parent: Option<usize>, axis: DVec3, tree: DMat3, l: f64| Body {
            name: format!("link{i}"),
            parent,
            joint: if ball {
                Joint::Ball
            } else {
                Joint::Hinge(axis)
            },
            origin: match parent {
                None => DVec3::new(0.0, HANG_HEIGHT, 0.0),
                Some(_) => DVec3::new(0.0, -l, 0.0),
            },
            tree,
            mass: LINK_MASS,
            com: DVec3::new(0.0, -0.5 * l, 0.0),
            inertia: rod_inertia(LINK_MASS, l, LINK_RADIUS),
            q_index: 0,
            v_index: 0,
            shape: (DVec3::ZERO, DVec3::new(0.0, -l, 0.0), LINK_RADIUS),
        };
        match *m {
            Mechanism::Chain(n) => {
                let l = CHAIN_LENGTH / n as f64;
                let bodies = (0..n)
                    .map(|i| rod(i, i.checked_sub(1), DVec3::Z, DMat3::IDENTITY, l))
                    .collect();
                Model::new(bodies, g, format!("chain:{n} {jname}"))
            }
            Mechanism::Tree(n) => {
                let depth = |i: usize| (usize::BITS - (i + 1).leading_zeros()) as usize; // 1 for the root
                let l = 1.2 / depth(n - 1) as f64;
                let bodies = (0..n)
                    .map(|i| {
                        let d = depth(i);
                        let parent = if i == 0 { None } else { Some((i - 1) / 2) };
                        // children spread ±25° about z, alternately turned about y
                        let side = if i % 2 == 1 { 1.0 } else { -1.0 };
                        let tree = if i == 0 {
                            DMat3::IDENTITY
                        } else {
                            super::spatial::axis_angle(DVec3::Y, 0.5 * (d % 2) as f64)
                                * super::spatial::axis_angle(DVec3::Z, side * 0.436)
                        };
                        let axis = if d % 2 == 1 { DVec3::Z } else { DVec3::X };
                        rod(i, parent, axis, tree, l)
                    })
                    .collect();
                Model::new(bodies, g, format!("tree:{n} {jname}"))
            }
        }
    }

    /// The ragdoll of the ragdoll chapter (its bodies, masses, inertias and joints) hanging
    /// from its root body's centre, `lift` metres above its build pose. Hinges keep their axis
    /// (the joint frame's x); the joint limits are not applied (this chapter has no limits).
    pub fn skeleton(desc: &RagdollDesc, gravity: f64, lift: f64) -> Model {
        // each body's articulated frame in the world: the joint frame, on the child's side
        let mut frame: Vec<(DVec3, DQuat)> = desc
            .bodies
            .iter()
            .map(|b| (b.position, b.rotation))
            .collect();
        let mut joint_of = vec![None; desc.bodies.len()];
        for (k, j) in desc.joints.iter().enumerate() {
            let (pp, rp) = (
                desc.bodies[j.parent].position,
                desc.bodies[j.parent].rotation,
            );
            let anchor = pp + rp * j.anchor_parent;
            frame[j.child] = (
                anchor,
                (desc.bodies[j.child].rotation * j.frame_child).normalize(),
            );
            joint_of[j.child] = Some(k);
        }
        let lift = DVec3::new(0.0, lift, 0.0);
        let bodies = desc
            .bodies
            .iter()
            .enumerate()
            .map(|(i, b)| {
                let (o, r) = frame[i];
                let rm = DMat3::from_quat(r);
                let (parent, joint, origin, tree) = match joint_of[i] {
                    Some(k) => {
                        let j = &desc.joints[k];
                        let (op, rq) = frame[j.parent];
                        let rpm = DMat3::from_quat(rq);
                        let joint = match j.kind {
                            JointKind::Hinge => Joint::Hinge(DVec3::X),
                            JointKind::Ball => Joint::Ball,
                        };
                        (
                            Some(j.parent),
                            joint,
                            rpm.transpose() * (o - op),
                            rpm.transpose() * rm,
                        )
                    }
                    None => (None, Joint::Ball, o + lift, rm),
                };
                let rb = DMat3::from_quat(b.rotation);
                let rel = rm.transpose() * rb; // capsule axes in the articulated frame
                let ic = rel * DMat3::from_diagonal(DVec3::from(b.inertia)) * rel.transpose();
                let com = rm.transpose() * (b.position - o);
                let half = rel * DVec3::new(0.0, b.half_height, 0.0);
                Body {
                    name: b.name.clone(),
                    parent,
                    joint,
                    origin,
                    tree,
                    mass: b.mass,
                    com,
                    inertia: ic,
                    q_index: 0,
                    v_index: 0,
                    shape: (com - half, com + half, b.radius),
                }
            })
            .collect();
        Model::new(
            bodies,
            DVec3::new(0.0, -gravity, 0.0),
            format!("skeleton {}", desc.skeleton),
        )
    }

    /// Zero coordinates: every hinge at 0, every ball joint at the identity.
    pub fn zero_q(&self) -> Vec<f64> {
        let mut q = vec![0.0; self.nq];
        for b in &self.bodies {
            if b.joint == Joint::Ball {
                q[b.q_index + 3] = 1.0;
            }
        }
        q
    }

    /// The rotation `R_joint(q)` of body i's joint.
    pub fn joint_rotation(&self, i: usize, q: &[f64]) -> DMat3 {
        let b = &self.bodies[i];
        match b.joint {
            Joint::Hinge(axis) => super::spatial::axis_angle(axis, q[b.q_index]),
            Joint::Ball => DMat3::from_quat(ball_quat(q, b.q_index)),
            Joint::Prismatic(_) => DMat3::IDENTITY,
        }
    }

    /// The position of body i's frame origin in its parent's frame: `origin`, plus the slide
    /// `R_tree · axis · q` of a prismatic joint.
    pub fn joint_origin(&self, i: usize, q: &[f64]) -> DVec3 {
        let b = &self.bodies[i];
        match b.joint {
            Joint::Prismatic(axis) => b.origin + b.tree * (axis * q[b.q_index]),
            _ => b.origin,
        }
    }

    /// Sum of the masses (kg).
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass).sum()
    }
}

/// The unit quaternion stored at `q[k..k + 4]` (x, y, z, w).
pub fn ball_quat(q: &[f64], k: usize) -> DQuat {
    DQuat::from_xyzw(q[k], q[k + 1], q[k + 2], q[k + 3])
}
