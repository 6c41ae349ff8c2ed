//! The physics side of the PD lab: one ragdoll of [`crate::ragdoll`] in a
//! [`RagdollWorld`] (rapier3d), seen through the controller's types.
//!
//! Built from the clip's skeleton in its first frame ([`ragdoll::build()`](crate::ragdoll::build())); the bodies'
//! frames relative to their skeleton joints (`B`, `c` of [`ragdoll::BodyDesc`]) are what
//! [`Controller`] uses to read joint rotations from body rotations.

use glam::{DQuat, DVec3};

use super::controller::{BodyInfo, BodyState, Controller, JointInfo, WorldTargets};
use super::gains::JointGroup;
use super::pd::{motor_axis_limit, PdGains};
use crate::common::bvh::Bvh;
use crate::common::skeleton::Clip;
use crate::ragdoll::{
    self, BuildOptions, Formulation, JointKind, RagdollDesc, RagdollWorld, Segment, WorldParams,
};

/// The PD group of a ragdoll joint, from the segment its child body is.
pub fn group_of(s: Segment) -> JointGroup {
    match s {
        Segment::Thigh => JointGroup::Hips,
        Segment::Shin => JointGroup::Knees,
        Segment::Foot | Segment::Toe => JointGroup::Ankles,
        Segment::Pelvis | Segment::Spine => JointGroup::Spine,
        Segment::Neck | Segment::Head => JointGroup::Neck,
        Segment::Clavicle | Segment::UpperArm => JointGroup::Shoulders,
        Segment::Forearm => JointGroup::Elbows,
        Segment::Hand => JointGroup::Wrists,
        Segment::Finger | Segment::Other => JointGroup::Other,
    }
}

/// What [`Engine::new`] returns: the engine, the controller's view of its bodies and
/// joints, and the build warnings.
pub type Built = (Engine, Vec<BodyInfo>, Vec<JointInfo>, Vec<String>);

/// One ragdoll in its world.
pub struct Engine {
    world: RagdollWorld,
    desc: RagdollDesc,
    params: WorldParams,
}

impl Engine {
    /// Builds the ragdoll of `bvh`'s skeleton and the controller's view of it.
    pub fn new(bvh: &Bvh, formulation: Formulation) -> Result<Built, String> {
        let clip = Clip::from_bvh(bvh);
        let desc = ragdoll::build("clip", &clip, &BuildOptions::default())?;
        let params = WorldParams {
            formulation,
            ..WorldParams::default()
        };
        let mut world = RagdollWorld::new(params)?;
        let poses: Vec<(DVec3, DQuat)> = desc
            .bodies
            .iter()
            .map(|b| (b.position, b.rotation))
            .collect();
        world.add_ragdoll(&desc, &poses, None)?;
        let bodies = desc
            .bodies
            .iter()
            .map(|b| BodyInfo {
                joint: b.joint,
                parent: b.parent,
                mass: b.mass,
                inertia: DVec3::from_array(b.inertia),
                position: b.position,
                align: b.local_rotation,
                offset: b.local_centre,
            })
            .collect();
        let joints = desc
            .joints
            .iter()
            .map(|j| {
                let p = &desc.bodies[j.parent];
                JointInfo {
                    name: j.name.clone(),
                    parent_body: j.parent,
                    child_body: j.child,
                    // joint-frame x is the hinge axis
                    hinge_axis: (j.kind == JointKind::Hinge).then(|| j.frame_parent * DVec3::X),
                    anchor: p.position + p.rotation * j.anchor_parent,
                    group: group_of(j.segment),
                }
            })
            .collect();
        let warnings = desc.warnings.clone();
        Ok((
            Engine {
                world,
                desc,
                params,
            },
            bodies,
            joints,
            warnings,
        ))
    }

    /// The ragdoll's description (bodies, joints, frames, limits).
    pub fn desc(&self) -> &RagdollDesc {
        &self.desc
    }

    /// Puts the bodies in the given states; the poses are first projected onto the joints
    /// (hinges on their axis, limits, anchors together), the velocities kept.
    pub fn set_states(&mut self, s: &[BodyState]) -> Result<(), String> {
        let poses: Vec<(DVec3, DQuat)> = s.iter().map(|b| (b.position, b.rotation)).collect();
        let poses = self.desc.project(&poses);
        let vels: Vec<(DVec3, DVec3)> = s.iter().map(|b| (b.linvel, b.angvel)).collect();
        self.world.set_state(0, &poses, &vels)
    }

    /// The bodies' states.
    pub fn states(&self, out: &mut Vec<BodyState>) {
        out.clear();
        out.extend(self.world.bodies(0));
    }

    /// Removes the torques and forces of the previous step (rapier keeps them otherwise).
    pub fn clear_forces(&mut self) {
        self.world.clear_forces(0);
    }

    /// +τ on the child of joint `k`, −τ on its parent (world, N·m).
    pub fn joint_torque(&mut self, k: usize, tau: DVec3) {
        self.world.apply_joint_torque(0, k, tau);
    }

    /// Force and torque on the root body (world).
    pub fn root_wrench(&mut self, force: DVec3, torque: DVec3) {
        self.world.apply_root_wrench(0, force, torque);
    }

    /// rapier's motors on joint `k` toward the mocap's rotation and, with `velocity_target`,
    /// its relative angular velocity (stiffness kp, damping kd, per joint-frame axis; 0 and 0
    /// switch it off), each axis limited by [`motor_axis_limit`] (τmax/√3 per ball-joint axis,
    /// τmax for a hinge). Returns the target angles and velocities.
    pub fn set_motor(
        &mut self,
        c: &Controller,
        k: usize,
        w: &WorldTargets,
        gains: &PdGains,
        velocity_target: bool,
    ) -> MotorTarget {
        let t = motor_target(c, &self.desc, k, w, velocity_target);
        let per_axis = motor_axis_limit(c.joints[k].dof, gains.tau_max);
        self.world
            .set_joint_motor(0, k, t.angle, t.velocity, gains.kp, gains.kd, per_axis);
        t
    }

    /// Switches every motor off.
    pub fn motors_off(&mut self) {
        for k in 0..self.desc.joints.len() {
            self.world
                .set_joint_motor(0, k, [0.0; 3], [0.0; 3], 0.0, 0.0, f64::INFINITY);
        }
    }

    /// The joint's rotation in its joint frame and relative angular velocity (parent joint frame).
    pub fn joint_state(&self, k: usize) -> (DQuat, DVec3) {
        self.world.joint_state(0, k)
    }

    /// Sets dt (s) and gravity (m/s²) if they changed, then steps.
    pub fn step(&mut self, dt: f64, gravity: f64) -> Result<(), String> {
        if self.params.dt != dt || self.params.gravity != gravity {
            self.params.dt = dt;
            self.params.gravity = gravity;
            self.world.set_params(self.params)?;
        }
        self.world.step();
        Ok(())
    }

    /// Why the world should stop (non-finite, runaway), if it should.
    pub fn explosion(&self) -> Option<String> {
        self.world.explosion()
    }

    pub fn radius(&self) -> Vec<f64> {
        self.desc.bodies.iter().map(|b| b.radius).collect()
    }

    pub fn half_height(&self) -> Vec<f64> {
        self.desc.bodies.iter().map(|b| b.half_height).collect()
    }

    /// The world's FNV-1a hash of the body states (f32 bits).
    pub fn world_hash(&self) -> String {
        self.world.hash()
    }
}

/// Per-axis motor targets of joint `k` (joint frame of the parent, as rapier's motor axes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotorTarget {
    /// Target angles (rad).
    pub angle: [f64; 3],
    /// Target relative angular velocities (rad/s); zero without a velocity target.
    pub velocity: [f64; 3],
}

/// Per-axis motor targets of joint `k`: the mocap's joint rotation in the joint frame,
/// `T = F_p⁻¹·B_p⁻¹·q_d·B_c·F_c` (w ≥ 0), measured as rapier measures a motor's angle,
/// `2·asin(T_i)` per axis; and, with `velocity_target`, the mocap's relative angular velocity
/// `F_p⁻¹·B_p⁻¹·(R_dp⁻¹·(ω_dc − ω_dp))` (the explicit PD's ω_d, turned into the same frame).
pub fn motor_target(
    c: &Controller,
    desc: &RagdollDesc,
    k: usize,
    w: &WorldTargets,
    velocity_target: bool,
) -> MotorTarget {
    let j = &desc.joints[k];
    let (bp, bc) = (&c.bodies[j.parent], &c.bodies[j.child]);
    let d_p = w.pose.rotation[bp.joint];
    let q_d = d_p.conjugate() * w.pose.rotation[bc.joint];
    let to_frame = j.frame_parent.conjugate() * bp.align.conjugate();
    let t = (to_frame * q_d * bc.align * j.frame_child).normalize();
    let t = if t.w < 0.0 { -t } else { t };
    let a = |x: f64| 2.0 * libm::asin(x.clamp(-1.0, 1.0));
    let velocity = if velocity_target {
        let omega_d = d_p.conjugate() * (w.angvel[bc.joint] - w.angvel[bp.joint]);
        (to_frame * omega_d).to_array()
    } else {
        [0.0; 3]
    };
    MotorTarget {
        angle: [a(t.x), a(t.y), a(t.z)],
        velocity,
    }
}
