//! Scenery besides the ground: balls thrown at the ragdolls, fixed boxes, and the picking ray
//! that finds which body (or scenery) is under the pointer.

use glam::DVec3;
use rapier3d::prelude::*;

use super::filter::untag;
use super::maths::{dv, v3};
use super::{Hit, RagdollWorld};

impl RagdollWorld {
    /// Adds a ball (radius m, density kg/m³) with a velocity; returns its index.
    pub fn add_ball(&mut self, position: DVec3, velocity: DVec3, radius: f64, mass: f64) -> usize {
        let h = self.world.insert_body(
            RigidBodyBuilder::dynamic()
                .translation(v3(position))
                .linvel(v3(velocity))
                .can_sleep(false)
                .ccd_enabled(true)
                .build(),
        );
        let vol = 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3);
        self.world.insert_collider(
            ColliderBuilder::ball(radius as f32)
                .density((mass / vol) as f32)
                .friction(self.params.friction as f32)
                .restitution(self.params.restitution as f32)
                .build(),
            Some(h),
        );
        self.balls.push(h);
        self.balls.len() - 1
    }

    /// Ball positions (m).
    pub fn balls(&self) -> Vec<DVec3> {
        self.balls
            .iter()
            .map(|&h| dv(self.world.bodies[h].translation()))
            .collect()
    }

    /// Adds a fixed box (centre, half extents, m); returns its index.
    pub fn add_box(&mut self, centre: DVec3, half: DVec3) -> usize {
        let h = self
            .world
            .insert_body(RigidBodyBuilder::fixed().translation(v3(centre)).build());
        self.world.insert_collider(
            ColliderBuilder::cuboid(half.x as f32, half.y as f32, half.z as f32)
                .friction(self.params.friction as f32)
                .restitution(self.params.restitution as f32)
                .build(),
            Some(h),
        );
        self.obstacles.push(h);
        self.obstacles.len() - 1
    }

    /// Removes every ball and box.
    pub fn clear_scenery(&mut self) {
        for h in self.balls.drain(..).chain(self.obstacles.drain(..)) {
            self.world.remove_body_with_colliders(h, true);
        }
    }

    /// First thing a ray hits (origin, direction; world), with the distance along the ray.
    /// Every collider is tested at its body's current pose (so bodies placed since the last
    /// step count too).
    pub fn cast_ray(&self, origin: DVec3, dir: DVec3, max: f64) -> Option<(Hit, f64)> {
        let d = dir.normalize_or_zero();
        if d == DVec3::ZERO {
            return None;
        }
        let ray = Ray::new(v3(origin), v3(d));
        let mut best: Option<(u128, f32)> = None;
        for (_, c) in self.world.colliders.iter() {
            let pos = match c.parent() {
                Some(h) => {
                    let body = *self.world.bodies[h].position();
                    match c.position_wrt_parent() {
                        Some(rel) => body * *rel,
                        None => body,
                    }
                }
                None => *c.position(),
            };
            if let Some(toi) = c.shape().cast_ray(&pos, &ray, max as f32, true) {
                if best.is_none_or(|(_, b)| toi < b) {
                    best = Some((c.user_data, toi));
                }
            }
        }
        let (data, toi) = best?;
        let hit = match untag(data) {
            Some((ragdoll, body)) => Hit::Body { ragdoll, body },
            None => Hit::Scenery,
        };
        Some((hit, toi as f64))
    }
}
