//! Setting a ragdoll's state: the hand-over from the mocap ("go limp"). Maximal coordinates
//! take the body poses and velocities as given; reduced coordinates need them as joint
//! coordinates, from which rapier places the bodies again.

use glam::{DQuat, DVec3};

use super::super::build::{twist_about, JointKind};
use super::maths::{dq, pose, turn_ball, v3};
use super::{JointHandle, RagdollWorld};

impl RagdollWorld {
    /// Sets every body's pose and velocities (go limp). Impulse formulation: the bodies take
    /// them as given. Multibody: the root takes its pose and velocity, each joint the relative
    /// rotation and angular velocity of its two bodies (hinges: about their axis), and the
    /// rigid bodies are placed again from the joint coordinates.
    pub fn set_state(
        &mut self,
        r: usize,
        poses: &[(DVec3, DQuat)],
        vels: &[(DVec3, DVec3)],
    ) -> Result<(), String> {
        let inst = self
            .ragdolls
            .get(r)
            .ok_or_else(|| format!("no ragdoll {r}"))?;
        if poses.len() != inst.bodies.len() || vels.len() != inst.bodies.len() {
            return Err("pose/velocity count differs from the body count".into());
        }
        for (i, &h) in inst.bodies.iter().enumerate() {
            let b = &mut self.world.bodies[h];
            b.set_position(pose(poses[i].0, poses[i].1), true);
            b.set_linvel(v3(vels[i].0), true);
            b.set_angvel(v3(vels[i].1), true);
            b.reset_forces(false);
            b.reset_torques(false);
        }
        if inst.multibody {
            let rot: Vec<DQuat> = poses.iter().map(|p| p.1).collect();
            let q = inst.desc.joint_rotations(&rot);
            for (k, j) in inst.desc.joints.iter().enumerate() {
                let JointHandle::Multibody(h) = inst.joints[k] else {
                    continue;
                };
                let Some((mb, link_id)) = self.world.multibody_joints.get_mut(h) else {
                    continue;
                };
                let link = mb.link_mut(link_id).expect("link of a joint handle");
                let jr = dq(link.joint.joint_rot());
                let (wp, wc) = (vels[j.parent].1, vels[j.child].1);
                let frame_w = rot[j.parent] * j.frame_parent;
                let w_rel = frame_w.inverse() * (wc - wp);
                let assembly = link.assembly_id();
                match j.kind {
                    JointKind::Ball => {
                        turn_ball(&mut link.joint, q[k] * jr.inverse());
                        let mut gv = mb.generalized_velocity_mut();
                        gv[assembly] = w_rel.x as f32;
                        gv[assembly + 1] = w_rel.y as f32;
                        gv[assembly + 2] = w_rel.z as f32;
                    }
                    JointKind::Hinge => {
                        let t = twist_about(q[k], DVec3::X);
                        let t = if t.w < 0.0 { -t } else { t };
                        let angle = 2.0 * t.x.atan2(t.w);
                        let cur = link.joint.coords()[3] as f64;
                        link.joint.apply_displacement(&[(angle - cur) as f32]);
                        let mut gv = mb.generalized_velocity_mut();
                        gv[assembly] = w_rel.x as f32;
                    }
                }
            }
            // root velocities (free joint: world linear velocity of the centre of mass, then
            // world angular velocity) and forward kinematics, once per multibody
            for (i, b) in inst.desc.bodies.iter().enumerate() {
                if b.parent.is_some() {
                    continue;
                }
                let Some(k) = inst.desc.joints.iter().position(|j| j.parent == i) else {
                    continue;
                };
                let JointHandle::Multibody(h) = inst.joints[k] else {
                    continue;
                };
                let Some((mb, _)) = self.world.multibody_joints.get_mut(h) else {
                    continue;
                };
                {
                    let mut gv = mb.generalized_velocity_mut();
                    let (l, a) = vels[i];
                    if gv.len() >= 6 {
                        for (d, x) in [l.x, l.y, l.z, a.x, a.y, a.z].iter().enumerate() {
                            gv[d] = *x as f32;
                        }
                    }
                }
                mb.forward_kinematics(&self.world.bodies, true);
                mb.update_rigid_bodies(&mut self.world.bodies, false);
            }
        }
        Ok(())
    }
}
