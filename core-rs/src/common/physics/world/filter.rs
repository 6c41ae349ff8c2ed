//! The contact filter: bodies of one ragdoll listed in its description's `no_collide` never
//! touch (parent–child, grandparent, siblings, pairs that overlap at rest). Each ragdoll
//! collider carries its (ragdoll, body) in its user data; scenery carries none.

use rapier3d::prelude::*;

/// Collision filter: bodies of one ragdoll listed in its `no_collide` never touch.
pub(super) struct Filter {
    /// no_collide tables per ragdoll (copied from the descriptions).
    pub(super) tables: Vec<(usize, Vec<bool>)>,
}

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

impl PhysicsHooks for Filter {
    fn filter_contact_pair(&self, ctx: &PairFilterContext) -> Option<SolverFlags> {
        let a = untag(ctx.colliders[ctx.collider1].user_data);
        let b = untag(ctx.colliders[ctx.collider2].user_data);
        if let (Some((ra, ba)), Some((rb, bb))) = (a, b) {
            if ra == rb {
                let (n, t) = &self.tables[ra];
                if t[ba * n + bb] {
                    return None;
                }
            }
        }
        Some(SolverFlags::COMPUTE_RIGID_IMPULSES)
    }
}
