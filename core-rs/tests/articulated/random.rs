//! Seeded random trees and states.

use glam::{DMat3, DVec3};
use pantin_core::articulated::model::{Body, Joint, Model};
use pantin_core::articulated::spatial::axis_angle;

pub use pantin_core::articulated::random::{state, Rng};

pub fn vec(rng: &mut Rng) -> DVec3 {
    DVec3::new(rng.sym(), rng.sym(), rng.sym())
}

pub fn unit(rng: &mut Rng) -> DVec3 {
    loop {
        let v = vec(rng);
        if v.length() > 0.2 {
            return v.normalize();
        }
    }
}

pub fn rotation(rng: &mut Rng) -> DMat3 {
    let axis = unit(rng);
    axis_angle(axis, 3.0 * rng.sym())
}

/// A random tree of `n` bodies with random joints, placements and inertias.
pub fn tree(rng: &mut Rng, n: usize) -> Model {
    let bodies = (0..n)
        .map(|i| {
            let parent = if i == 0 {
                None
            } else {
                Some((rng.uniform() * i as f64) as usize)
            };
            let joint = if rng.uniform() < 0.5 {
                Joint::Hinge(unit(rng))
            } else {
                Joint::Ball
            };
            let r = rotation(rng);
            let d = DVec3::new(
                0.05 + rng.uniform(),
                0.05 + rng.uniform(),
                0.05 + rng.uniform(),
            ) * 0.2;
            Body {
                name: format!("b{i}"),
                parent,
                joint,
                origin: vec(rng) * 0.5,
                tree: rotation(rng),
                mass: 0.5 + 2.0 * rng.uniform(),
                com: vec(rng) * 0.3,
                inertia: r * DMat3::from_diagonal(d) * r.transpose(),
                q_index: 0,
                v_index: 0,
                shape: (DVec3::ZERO, DVec3::Y, 0.02),
            }
        })
        .collect();
    Model::new(
        bodies,
        DVec3::new(0.0, -9.81, 0.0),
        format!("random tree {n}"),
    )
}
