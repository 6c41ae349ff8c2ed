//! Angular damping of multibody links: rapier's multibodies ignore their links' angular
//! damping, so the world applies the torque a free body's damping would give, for one step.

use glam::{DVec3, Vec3};
use rapier3d::prelude::*;

use super::maths::{dq, dv, v3};
use super::RagdollWorld;

impl RagdollWorld {
    /// The damping torques of multibody links for the coming step, with each link's torque
    /// before them: rapier's multibodies ignore their links' angular damping, so each link
    /// gets the torque `−c·I·ω` (world inertia, world angular velocity) that the rate `c`
    /// ([`WorldParams::damping`]) gives a free body, explicitly (`c·dt ≤ 20/60` over the
    /// parameter range: stable). Impulse bodies keep rapier's own damping, `ω ← ω / (1 + c·dt)`
    /// per step.
    ///
    /// [`WorldParams::damping`]: super::WorldParams::damping
    pub(super) fn multibody_damping(&self, out: &mut Vec<(RigidBodyHandle, Vec3, Vec3)>) {
        out.clear();
        let c = self.params.damping;
        if c == 0.0 {
            return;
        }
        for inst in self.ragdolls.iter().filter(|i| i.multibody) {
            for (b, &h) in inst.bodies.iter().enumerate() {
                let rb = &self.world.bodies[h];
                let r = dq(*rb.rotation());
                let i = inst.desc.bodies[b].inertia;
                let w = r.inverse() * dv(rb.angvel());
                let t = r * DVec3::new(i[0] * w.x, i[1] * w.y, i[2] * w.z) * -c;
                out.push((h, v3(t), rb.user_torque()));
            }
        }
    }
}
