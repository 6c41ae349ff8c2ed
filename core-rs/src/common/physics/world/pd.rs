//! The interface of the PD controllers: joint read-outs (relative rotation and angular
//! velocity in the joint frame, multibody coordinates), joint and root torques, and rapier's
//! joint motors.

use glam::{DQuat, DVec3};
use rapier3d::prelude::*;

use super::super::build::JointKind;
use super::maths::v3;
use super::{JointHandle, RagdollWorld};

impl RagdollWorld {
    /// Joint `j` of ragdoll `r`: the child's rotation relative to the parent in the joint frame,
    /// `q = (R_p F_p)⁻¹ (R_c F_c)`, and the relative angular velocity `ω_c − ω_p` expressed in
    /// the parent's joint frame `R_p F_p`.
    pub fn joint_state(&self, r: usize, j: usize) -> (DQuat, DVec3) {
        let inst = &self.ragdolls[r];
        let jd = &inst.desc.joints[j];
        let p = self.body(r, jd.parent);
        let c = self.body(r, jd.child);
        let fp = p.rotation * jd.frame_parent;
        let fc = c.rotation * jd.frame_child;
        (
            (fp.inverse() * fc).normalize(),
            fp.inverse() * (c.angvel - p.angvel),
        )
    }

    /// Adds torque `tau` (world, N·m) to the child of joint `j` and `−tau` to its parent.
    /// rapier keeps user forces and torques on the bodies until they are cleared: call
    /// [`Self::clear_forces`] after each step to apply a torque for one step only.
    pub fn apply_joint_torque(&mut self, r: usize, j: usize, tau: DVec3) {
        let inst = &self.ragdolls[r];
        let jd = &inst.desc.joints[j];
        let (hp, hc) = (inst.bodies[jd.parent], inst.bodies[jd.child]);
        self.world.bodies[hc].add_torque(v3(tau), true);
        self.world.bodies[hp].add_torque(v3(-tau), true);
    }

    /// Adds force and torque (world) at the root body's centre of mass ("hand of god").
    pub fn apply_root_wrench(&mut self, r: usize, force: DVec3, torque: DVec3) {
        let inst = &self.ragdolls[r];
        let Some(root) = inst.desc.bodies.iter().position(|b| b.parent.is_none()) else {
            return;
        };
        let h = inst.bodies[root];
        self.world.bodies[h].add_force(v3(force), true);
        self.world.bodies[h].add_torque(v3(torque), true);
    }

    /// Clears the forces and torques added by [`Self::apply_joint_torque`] and
    /// [`Self::apply_root_wrench`] (they stay on the bodies until cleared).
    pub fn clear_forces(&mut self, r: usize) {
        for &h in &self.ragdolls[r].bodies {
            let b = &mut self.world.bodies[h];
            b.reset_forces(false);
            b.reset_torques(false);
        }
    }

    /// rapier's joint motor on joint `j` (implicit PD): per joint-frame axis (x, y, z; a hinge
    /// uses x only) the target angle and target relative angular velocity, stiffness and
    /// damping (N·m/rad, N·m·s/rad), and the largest torque per axis (N·m; infinite for none).
    /// Stiffness and damping 0 switch the motor off.
    #[allow(clippy::too_many_arguments)]
    pub fn set_joint_motor(
        &mut self,
        r: usize,
        j: usize,
        target: [f64; 3],
        target_vel: [f64; 3],
        stiffness: f64,
        damping: f64,
        max_torque: f64,
    ) {
        let inst = &self.ragdolls[r];
        let kind = inst.desc.joints[j].kind;
        let axes: &[(JointAxis, usize)] = match kind {
            JointKind::Ball => &[
                (JointAxis::AngX, 0),
                (JointAxis::AngY, 1),
                (JointAxis::AngZ, 2),
            ],
            JointKind::Hinge => &[(JointAxis::AngX, 0)],
        };
        let max = if max_torque.is_finite() {
            max_torque.max(0.0) as f32
        } else {
            f32::MAX
        };
        let apply = |g: &mut GenericJoint| {
            for &(ax, i) in axes {
                g.set_motor_model(ax, MotorModel::ForceBased);
                g.set_motor(
                    ax,
                    target[i] as f32,
                    target_vel[i] as f32,
                    stiffness as f32,
                    damping as f32,
                );
                g.set_motor_max_force(ax, max);
            }
        };
        match inst.joints[j] {
            JointHandle::Impulse(h) => {
                if let Some(jt) = self.world.impulse_joints.get_mut(h, true) {
                    apply(&mut jt.data);
                }
            }
            JointHandle::Multibody(h) => {
                if let Some((mb, id)) = self.world.multibody_joints.get_mut(h) {
                    if let Some(link) = mb.link_mut(id) {
                        apply(&mut link.joint.data);
                    }
                }
            }
            JointHandle::None => {}
        }
    }

    /// rapier's joint coordinates of a multibody joint (ball: its integrated angular
    /// coordinates, which are not the per-axis angles and carry no limits here; hinge: the
    /// angle, which rapier limits), `None` for impulse joints.
    pub fn multibody_coords(&self, r: usize, j: usize) -> Option<[f64; 3]> {
        match self.ragdolls[r].joints[j] {
            JointHandle::Multibody(h) => {
                let (mb, id) = self.world.multibody_joints.get(h)?;
                let c = mb.link(id)?.joint().coords();
                Some([c[3] as f64, c[4] as f64, c[5] as f64])
            }
            _ => None,
        }
    }
}
