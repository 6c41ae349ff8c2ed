//! Adding a ragdoll to the world: one dynamic body and capsule collider per body of the
//! description, one joint per joint in the world's formulation (with rapier's limits where
//! they hold) and, for ball joints, the limit-only joint of `limits.rs`.

use glam::{DQuat, DVec3, Vec3};
use rapier3d::prelude::*;

use super::super::build::{JointKind, Limits, RagdollDesc};
use super::filter::{filter_joints, tag};
use super::limits::LimitJoint;
use super::maths::pose;
use super::{Formulation, Instance, JointHandle, RagdollWorld};

impl RagdollWorld {
    /// Adds a ragdoll in the given body poses (world, m) and velocities, with the world's
    /// formulation; returns its index. The poses are used as given: pass them through
    /// [`RagdollDesc::project`] first when they come from a mocap pose.
    pub fn add_ragdoll(
        &mut self,
        desc: &RagdollDesc,
        poses: &[(DVec3, DQuat)],
        vels: Option<&[(DVec3, DVec3)]>,
    ) -> Result<usize, String> {
        if poses.len() != desc.len() {
            return Err(format!("{} poses for {} bodies", poses.len(), desc.len()));
        }
        let r = self.ragdolls.len();
        let mut bodies = Vec::with_capacity(desc.len());
        for (i, b) in desc.bodies.iter().enumerate() {
            let (p, q) = poses[i];
            let rb = RigidBodyBuilder::dynamic()
                .pose(pose(p, q))
                .angular_damping(self.params.damping as f32)
                .can_sleep(false)
                .build();
            let h = self.world.insert_body(rb);
            let mp = MassProperties::new(
                Vec3::ZERO,
                b.mass as f32,
                Vec3::new(
                    b.inertia[0] as f32,
                    b.inertia[1] as f32,
                    b.inertia[2] as f32,
                ),
            );
            let col = ColliderBuilder::capsule_y(b.half_height as f32, b.radius as f32)
                .mass_properties(mp)
                .friction(self.params.friction as f32)
                .restitution(self.params.restitution as f32)
                .user_data(tag(r, i))
                .build();
            self.world.insert_collider(col, Some(h));
            bodies.push(h);
        }
        let mut joints = Vec::with_capacity(desc.joints.len());
        let mut limits = Vec::with_capacity(desc.joints.len());
        let mut rapier_limits = Vec::with_capacity(desc.joints.len());
        for j in &desc.joints {
            let mask = match j.kind {
                JointKind::Ball => JointAxesMask::LOCKED_SPHERICAL_AXES,
                JointKind::Hinge => JointAxesMask::LOCKED_REVOLUTE_AXES,
            };
            let mut g = GenericJointBuilder::new(mask)
                .local_frame1(pose(j.anchor_parent, j.frame_parent))
                .local_frame2(pose(j.anchor_child, j.frame_child))
                .contacts_enabled(false);
            if let Limits::Hinge([lo, hi]) = j.limits {
                g = g.limits(JointAxis::AngX, [lo as f32, hi as f32]);
            }
            // impulse ball joints also keep rapier's per-axis limits (see `limits.rs`: switched
            // off while the joint is far from them)
            rapier_limits.push(!matches!(
                (j.limits, self.params.formulation),
                (Limits::Ball { .. }, Formulation::Multibody)
            ));
            if let (Limits::Ball { .. }, Formulation::Impulse) = (j.limits, self.params.formulation)
            {
                let (lo, hi) = j.limits.boxed();
                g = g
                    .limits(JointAxis::AngX, [lo[0] as f32, hi[0] as f32])
                    .limits(JointAxis::AngZ, [lo[2] as f32, hi[2] as f32])
                    .limits(JointAxis::AngY, [lo[1] as f32, hi[1] as f32]);
            }
            let g = g.build();
            let (b1, b2) = (bodies[j.parent], bodies[j.child]);
            // both formulations: a limit-only joint for the geometric limit rows (impulse
            // ball joints keep rapier's per-axis limits as well, see `limits.rs`)
            limits.push(match j.limits {
                Limits::Ball { .. } => {
                    // disabled while it has no rows (see `update_limits`)
                    let mut lj = GenericJointBuilder::new(JointAxesMask::empty())
                        .local_frame1(pose(j.anchor_parent, j.frame_parent))
                        .local_frame2(pose(j.anchor_child, j.frame_child))
                        .contacts_enabled(false)
                        .build();
                    lj.set_enabled(false);
                    Some(LimitJoint {
                        handle: self.world.impulse_joints.insert(b1, b2, lj, true),
                        at: None,
                    })
                }
                _ => None,
            });
            joints.push(match self.params.formulation {
                Formulation::Impulse => {
                    JointHandle::Impulse(self.world.impulse_joints.insert(b1, b2, g, true))
                }
                Formulation::Multibody => match self.world.multibody_joints.insert(b1, b2, g, true)
                {
                    Some(h) => JointHandle::Multibody(h),
                    None => JointHandle::None,
                },
            });
        }
        filter_joints(&mut self.world.impulse_joints, desc, &bodies);
        let subtree = desc
            .joints
            .iter()
            .map(|j| {
                (0..desc.len())
                    .filter(|&b| {
                        let mut c = Some(b);
                        while let Some(i) = c {
                            if i == j.child {
                                return true;
                            }
                            c = desc.bodies[i].parent;
                        }
                        false
                    })
                    .collect()
            })
            .collect();
        let project_bounds = desc
            .joints
            .iter()
            .map(|j| {
                let (lo, hi) = j.limits.boxed();
                super::projection::project_bounds(&lo, &hi)
            })
            .collect();
        let multibody = joints
            .iter()
            .any(|j| matches!(j, JointHandle::Multibody(_)));
        self.ragdolls.push(Instance {
            desc: desc.clone(),
            bodies,
            joints,
            limits,
            rapier_limits,
            project_bounds,
            subtree,
            multibody,
        });
        let zero = vec![(DVec3::ZERO, DVec3::ZERO); desc.len()];
        self.set_state(r, poses, vels.unwrap_or(&zero))?;
        Ok(r)
    }
}
