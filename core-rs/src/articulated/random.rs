//! Seeded random states for the checks (`pantin articulated dynamics`, the tests): the same
//! seed gives the same states natively and in WASM.

use glam::DQuat;

use super::model::{Joint, Model};

/// xorshift64*: deterministic, no dependency.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [−1, 1).
    pub fn sym(&mut self) -> f64 {
        2.0 * self.uniform() - 1.0
    }
}

/// A random state and joint torques: hinge angles in ±2.5 rad, ball joints anywhere (a
/// normalised random 4-vector), rates in ±2 rad/s, torques in ±3 N·m.
pub fn state(rng: &mut Rng, model: &Model) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut q = model.zero_q();
    for b in &model.bodies {
        match b.joint {
            Joint::Hinge(_) | Joint::Prismatic(_) => q[b.q_index] = 2.5 * rng.sym(),
            Joint::Ball => {
                let r = DQuat::from_xyzw(rng.sym(), rng.sym(), rng.sym(), rng.sym()).normalize();
                q[b.q_index..b.q_index + 4].copy_from_slice(&[r.x, r.y, r.z, r.w]);
            }
        }
    }
    let qd = (0..model.nv).map(|_| 2.0 * rng.sym()).collect();
    let tau = (0..model.nv).map(|_| 3.0 * rng.sym()).collect();
    (q, qd, tau)
}
