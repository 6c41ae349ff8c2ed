//! The controller of one ragdoll: which bodies carry which skeleton joints, the gains of
//! every joint, and the torques of the PD law from the bodies' state and the mocap's.
//!
//! This file knows nothing of the physics engine: it reads [`BodyState`]s and returns
//! world torques, so it is checked without one. `super::tracker` connects it to rapier.
//!
//! Frames. A body's world rotation `Q_b` differs from the world rotation `R_j` of its
//! skeleton joint by a constant turn fixed at build time (the capsule's axis is the body's
//! +Y, not the joint's): `Q_b = R_j · A_b`, so `R_j = Q_b · A_b⁻¹`. A ragdoll joint links a
//! parent body (skeleton joint p) and a child body (skeleton joint c); its rotation is
//! `q = R_p⁻¹·R_c`, the mocap's `q_d = R_d,p⁻¹·R_d,c` (the skeleton's local rotation when p
//! is c's parent, the product along the chain when bones were merged), and its rate
//! `ω = R_p⁻¹·(ω_c − ω_p)`, all in the parent joint's frame. The torque of
//! [`super::pd::pd_torque`] is turned to world axes, `R_p·τ`, and applied as `+τ` on the
//! child and `−τ` on the parent.

use glam::{DQuat, DVec3};

use super::gains::{joint_gains, JointGroup};
use super::params::PdParams;
use super::pd::{pd_torque, rotation_error, Dof, PdGains};
use super::rotation::log;
use crate::common::skeleton::WorldPose;

/// Position, rotation and velocities of one rigid body (world, SI units): the ragdoll
/// world's own state type.
pub use crate::ragdoll::BodyState;

/// What the controller needs of a ragdoll body.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyInfo {
    /// The skeleton joint whose bone the body is.
    pub joint: usize,
    /// Parent body, `None` for the root body.
    pub parent: Option<usize>,
    pub mass: f64,
    /// Principal moments of inertia (kg·m²).
    pub inertia: DVec3,
    /// World position of the centre at build time (for the inertia estimates).
    pub position: DVec3,
    /// `B`: the body frame in its joint's frame (`Q_b = R_j·B`).
    pub align: DQuat,
    /// `c`: the body's centre in its joint's frame (m).
    pub offset: DVec3,
}

/// What the controller needs of a ragdoll joint.
#[derive(Clone, Debug, PartialEq)]
pub struct JointInfo {
    pub name: String,
    pub parent_body: usize,
    pub child_body: usize,
    /// The hinge axis in the parent body's frame, `None` for a ball joint.
    pub hinge_axis: Option<DVec3>,
    /// The joint's anchor in world at build time.
    pub anchor: DVec3,
    pub group: JointGroup,
}

/// One controlled joint with its gains.
#[derive(Clone, Debug, PartialEq)]
pub struct Tracked {
    pub info: JointInfo,
    pub dof: Dof,
    /// Inertia (kg·m²) about the joint of the child body and its descendants.
    pub inertia: f64,
    pub gains: PdGains,
}

/// The controller of one ragdoll.
#[derive(Clone, Debug, PartialEq)]
pub struct Controller {
    pub bodies: Vec<BodyInfo>,
    pub joints: Vec<Tracked>,
    /// `A_b`: body frame in its joint's frame (`Q_b = R_j·A_b`).
    pub align: Vec<DQuat>,
    /// Each body's centre in its joint's frame (constant).
    pub offset: Vec<DVec3>,
    /// The root body.
    pub root: usize,
    pub total_mass: f64,
    /// Inertia of the whole body about the root (kg·m², a scalar estimate).
    pub total_inertia: f64,
}

/// What the mocap asks for at one instant, in world terms.
#[derive(Clone, Debug, PartialEq)]
pub struct WorldTargets {
    pub pose: WorldPose,
    /// World angular velocity of every skeleton joint (rad/s).
    pub angvel: Vec<DVec3>,
    /// World linear velocity of every skeleton joint (m/s).
    pub linvel: Vec<DVec3>,
}

/// Torques of one step.
#[derive(Clone, Debug, PartialEq)]
pub struct Torques {
    /// World torque on the child of every joint (the parent gets the opposite).
    pub joint: Vec<DVec3>,
    /// Joint-angle error of every joint (rad).
    pub error: Vec<f64>,
}

impl Controller {
    /// Builds the controller: `build_pose` is the skeleton pose the bodies were built in.
    pub fn new(
        bodies: Vec<BodyInfo>,
        joints: Vec<JointInfo>,
        build_pose: &WorldPose,
        params: &PdParams,
    ) -> Result<Controller, String> {
        if bodies.is_empty() {
            return Err("the ragdoll has no bodies".into());
        }
        let root = bodies
            .iter()
            .position(|b| b.parent.is_none())
            .ok_or("the ragdoll has no root body")?;
        let align: Vec<DQuat> = bodies.iter().map(|b| b.align).collect();
        let offset: Vec<DVec3> = bodies.iter().map(|b| b.offset).collect();
        let rb = &bodies[root];
        let total_mass: f64 = bodies.iter().map(|b| b.mass).sum();
        let x_root = build_pose.position[rb.joint];
        let total_inertia = bodies
            .iter()
            .map(|b| b.mass * (b.position - x_root).length_squared() + mean(b.inertia))
            .sum();
        let mut c = Controller {
            joints: joints
                .into_iter()
                .map(|info| {
                    let inertia = subtree_inertia(&bodies, info.child_body, info.anchor);
                    Tracked {
                        dof: Dof::Ball,
                        inertia,
                        gains: PdGains {
                            kp: 0.0,
                            kd: 0.0,
                            tau_max: 0.0,
                        },
                        info,
                    }
                })
                .collect(),
            bodies,
            align,
            offset,
            root,
            total_mass,
            total_inertia,
        };
        for t in &mut c.joints {
            t.dof = match t.info.hinge_axis {
                None => Dof::Ball,
                // body-frame axis → parent joint frame: R_p⁻¹·Q_p·a = A_p·a
                Some(a) => Dof::Hinge {
                    axis: (c.align[t.info.parent_body] * a).normalize(),
                },
            };
        }
        c.set_gains(params);
        Ok(c)
    }

    /// Recomputes every joint's gains from the group multipliers of `params`.
    pub fn set_gains(&mut self, params: &PdParams) {
        for t in &mut self.joints {
            t.gains = joint_gains(
                t.info.group,
                &params.scale[t.info.group.index()],
                t.inertia,
                self.total_mass,
            );
        }
    }

    /// World rotation of the skeleton joint of body `b`: `R_j = Q_b·A_b⁻¹`.
    pub fn joint_rotation(&self, b: usize, s: &BodyState) -> DQuat {
        s.rotation * self.align[b].conjugate()
    }

    /// World position of the root joint.
    pub fn root_position(&self, s: &[BodyState]) -> DVec3 {
        let r = &s[self.root];
        r.position - self.joint_rotation(self.root, r) * self.offset[self.root]
    }

    /// The PD torques of every joint (world, on the child) and the joint-angle errors.
    pub fn torques(&self, s: &[BodyState], w: &WorldTargets, velocity_target: bool) -> Torques {
        let mut out = Torques {
            joint: Vec::with_capacity(self.joints.len()),
            error: Vec::with_capacity(self.joints.len()),
        };
        for t in &self.joints {
            let (p, c) = (t.info.parent_body, t.info.child_body);
            let (jp, jc) = (self.bodies[p].joint, self.bodies[c].joint);
            let rp = self.joint_rotation(p, &s[p]);
            let rc = self.joint_rotation(c, &s[c]);
            let q = rp.conjugate() * rc;
            let (dp, dc) = (w.pose.rotation[jp], w.pose.rotation[jc]);
            let q_d = dp.conjugate() * dc;
            let omega = rp.conjugate() * (s[c].angvel - s[p].angvel);
            let omega_d = if velocity_target {
                dp.conjugate() * (w.angvel[jc] - w.angvel[jp])
            } else {
                DVec3::ZERO
            };
            let tau = pd_torque(t.dof, &t.gains, q_d, q, omega_d, omega);
            out.joint.push(rp * tau);
            out.error.push(rotation_error(q_d, q).length());
        }
        out
    }

    /// The hand of god: world force and torque on the root body pulling the root joint toward
    /// the mocap's, with natural frequency `omega` for the whole body's mass M and inertia I
    /// (kp = ω²·M, kd = 2ω·M; ω²·I and 2ω·I for the torque), plus the body's weight (so the
    /// PD does not have to sag to hold it). It acts on the root body alone, whose mass m and
    /// inertia i are much smaller than M and I, so it is evaluated implicitly (backward Euler
    /// of that one body over `dt`): F = (kp·e + a·(v_d − v)) / (1 + a·dt/m) with
    /// a = kp·dt + kd, stable at any dt.
    pub fn root_wrench(
        &self,
        s: &[BodyState],
        w: &WorldTargets,
        omega: f64,
        gravity: f64,
        dt: f64,
    ) -> (DVec3, DVec3) {
        let r = &s[self.root];
        let body = &self.bodies[self.root];
        let j = body.joint;
        let x = self.root_position(s);
        // velocity of the root joint's point, not of the body's centre
        let v = r.linvel + r.angvel.cross(x - r.position);
        let implicit = |big: f64, own: f64, e: DVec3, de: DVec3| {
            let (kp, kd) = (omega * omega * big, 2.0 * omega * big);
            let a = kp * dt + kd;
            (e * kp + de * a) / (1.0 + a * dt / own.max(1e-9))
        };
        let force = implicit(
            self.total_mass,
            body.mass,
            w.pose.position[j] - x,
            w.linvel[j] - v,
        ) + DVec3::new(0.0, self.total_mass * gravity, 0.0);
        let rot = self.joint_rotation(self.root, r);
        let torque = implicit(
            self.total_inertia,
            mean(body.inertia),
            log(w.pose.rotation[j] * rot.conjugate()),
            w.angvel[j] - r.angvel,
        );
        (force, torque)
    }

    /// Body states that put the ragdoll exactly in the world pose `w` with its velocities
    /// (for tests and for starting on the mocap).
    pub fn states_from(&self, w: &WorldTargets) -> Vec<BodyState> {
        self.bodies
            .iter()
            .enumerate()
            .map(|(b, info)| {
                let j = info.joint;
                let rj = w.pose.rotation[j];
                let r = rj * self.offset[b];
                let angvel = w.angvel[j];
                BodyState {
                    position: w.pose.position[j] + r,
                    rotation: (rj * self.align[b]).normalize(),
                    linvel: w.linvel[j] + angvel.cross(r),
                    angvel,
                }
            })
            .collect()
    }
}

fn mean(v: DVec3) -> f64 {
    (v.x + v.y + v.z) / 3.0
}

/// Σ over body `b` and its descendants of m·|x − anchor|² + the mean principal inertia.
fn subtree_inertia(bodies: &[BodyInfo], b: usize, anchor: DVec3) -> f64 {
    let mut sum = 0.0;
    for (k, body) in bodies.iter().enumerate() {
        let mut a = Some(k);
        while let Some(i) = a {
            if i == b {
                sum += body.mass * (body.position - anchor).length_squared() + mean(body.inertia);
                break;
            }
            a = bodies[i].parent;
        }
    }
    sum
}
