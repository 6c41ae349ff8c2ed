//! Seeded random trees and states.

use glam::{DMat3, DQuat, DVec3};
use pantin_core::articulated::model::{Body, Joint, Model};
use pantin_core::articulated::spatial::axis_angle;

/// xorshift64*: deterministic, no dependency.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn sym(&mut self) -> f64 {
        2.0 * self.next() - 1.0
    }
    pub fn vec(&mut self) -> DVec3 {
        DVec3::new(self.sym(), self.sym(), self.sym())
    }
    pub fn unit(&mut self) -> DVec3 {
        loop {
            let v = self.vec();
            if v.length() > 0.2 {
                return v.normalize();
            }
        }
    }
    pub fn rotation(&mut self) -> DMat3 {
        axis_angle(self.unit(), 3.0 * self.sym())
    }
}

/// A random tree of `n` bodies with random joints, placements and inertias.
pub fn tree(rng: &mut Rng, n: usize) -> Model {
    let bodies = (0..n)
        .map(|i| {
            let parent = if i == 0 {
                None
            } else {
                Some((rng.next() * i as f64) as usize)
            };
            let joint = if rng.next() < 0.5 {
                Joint::Hinge(rng.unit())
            } else {
                Joint::Ball
            };
            let r = rng.rotation();
            let d = DVec3::new(0.05 + rng.next(), 0.05 + rng.next(), 0.05 + rng.next()) * 0.2;
            Body {
                name: format!("b{i}"),
                parent,
                joint,
                origin: rng.vec() * 0.5,
                tree: rng.rotation(),
                mass: 0.5 + 2.0 * rng.next(),
                com: rng.vec() * 0.3,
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

/// A random state and joint torques.
pub fn state(rng: &mut Rng, m: &Model) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut q = m.zero_q();
    for b in &m.bodies {
        match b.joint {
            Joint::Hinge(_) => q[b.q_index] = 3.0 * rng.sym(),
            Joint::Ball => {
                let r = DQuat::from_mat3(&rng.rotation()).normalize();
                q[b.q_index..b.q_index + 4].copy_from_slice(&[r.x, r.y, r.z, r.w]);
            }
        }
    }
    let qd = (0..m.nv).map(|_| 2.0 * rng.sym()).collect();
    let tau = (0..m.nv).map(|_| 3.0 * rng.sym()).collect();
    (q, qd, tau)
}
