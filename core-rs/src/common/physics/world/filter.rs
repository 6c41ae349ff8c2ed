//! The contact filter: bodies of one ragdoll listed in its description's `no_collide` never
//! touch (parent–child, grandparent, siblings, pairs that overlap at rest). rapier skips the
//! contacts of two bodies joined by any impulse joint with contacts disabled, enabled or not
//! (`ImpulseJointSet::joints_between` in its narrow phase): the ragdoll's own joints cover
//! parent–child pairs, and every other pair gets a disabled joint without axes, which the
//! solver and the islands never see ([`filter_joints`]). A physics hook did this before;
//! rapier calls a hook for every pair of a hooked collider in every step and never recycles
//! such pairs' contacts, so every ragdoll–ground pair was recomputed every step. Each ragdoll
//! collider also carries its (ragdoll, body) in its user data for the picking ray; scenery
//! carries none.

use rapier3d::prelude::*;

use super::super::build::RagdollDesc;

const RAGDOLL_FLAG: u128 = 1 << 127;

pub(super) fn tag(ragdoll: usize, body: usize) -> u128 {
    RAGDOLL_FLAG | ((ragdoll as u128) << 32) | body as u128
}

pub(super) fn untag(d: u128) -> Option<(usize, usize)> {
    (d & RAGDOLL_FLAG != 0).then_some((
        ((d >> 32) & 0xffff_ffff) as usize,
        (d & 0xffff_ffff) as usize,
    ))
}

/// Inserts a disabled, axis-free impulse joint with contacts disabled between every pair of
/// `bodies` that `desc.no_collide` lists and no joint of `desc` joins (those joints already
/// disable their pair's contacts).
pub(super) fn filter_joints(
    joints: &mut ImpulseJointSet,
    desc: &RagdollDesc,
    bodies: &[RigidBodyHandle],
) {
    let n = desc.len();
    for a in 0..n {
        for b in a + 1..n {
            let joined = desc
                .joints
                .iter()
                .any(|j| (j.parent, j.child) == (a, b) || (j.parent, j.child) == (b, a));
            if !desc.no_collide[a * n + b] || joined {
                continue;
            }
            let mut g = GenericJointBuilder::new(JointAxesMask::empty())
                .contacts_enabled(false)
                .build();
            g.set_enabled(false);
            joints.insert(bodies[a], bodies[b], g, false);
        }
    }
}
