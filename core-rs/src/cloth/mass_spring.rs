//! Mass-spring cloth (slide 8): viscoelastic springs along the links, gravity, air drag
//! toward the wind and, in penalty mode, contact springs; integrated by any method of the
//! integrators chapter through [`super::integrate::step_ode`].

use super::collide::{add_penalty, Obstacles};
use super::mesh::Links;

/// Adds the viscoelastic spring forces (N) of every link to `f` (flat xyz), slide 8:
///
/// f1 = (k·(|q2 − q1| − l0)/l0 + ν·(q̇2 − q̇1)·n12)·n12,  f2 = −f1,  n12 = (q2 − q1)/|q2 − q1|.
///
/// `k[kind]` (N per unit strain) and `nu[kind]` (N·s/m) are indexed by the link kind
/// (structural, shear, bending). Links of zero length exert no force.
pub fn spring_forces(
    links: &Links,
    k: [f32; 3],
    nu: [f32; 3],
    x: &[f32],
    v: &[f32],
    f: &mut [f32],
) {
    for c in 0..links.len() {
        let (i, j) = (3 * links.i[c] as usize, 3 * links.j[c] as usize);
        let kind = links.kind[c] as usize;
        let (kc, nuc) = (k[kind], nu[kind]);
        if kc == 0.0 && nuc == 0.0 {
            continue;
        }
        // q2 − q1
        let dx = x[j] - x[i];
        let dy = x[j + 1] - x[i + 1];
        let dz = x[j + 2] - x[i + 2];
        let l = f32::sqrt(dx * dx + dy * dy + dz * dz);
        if l <= 0.0 {
            continue;
        }
        // n12 = (q2 − q1)/|q2 − q1|
        let (nx, ny, nz) = (dx / l, dy / l, dz / l);
        let l0 = links.rest[c];
        // (q̇2 − q̇1)·n12
        let vrel = (v[j] - v[i]) * nx + (v[j + 1] - v[i + 1]) * ny + (v[j + 2] - v[i + 2]) * nz;
        // |f1| = k (|q2 − q1| − l0)/l0 + ν (q̇2 − q̇1)·n12
        let s = kc * (l - l0) / l0 + nuc * vrel;
        let (fx, fy, fz) = (s * nx, s * ny, s * nz);
        f[i] += fx;
        f[i + 1] += fy;
        f[i + 2] += fz;
        f[j] -= fx;
        f[j + 1] -= fy;
        f[j + 2] -= fz;
    }
}

/// Everything the acceleration a(x, v) of the mass-spring cloth depends on.
pub(crate) struct SpringModel<'a> {
    pub links: &'a Links,
    /// Stiffness per link kind (N).
    pub k: [f32; 3],
    /// Viscosity per link kind (N·s/m).
    pub nu: [f32; 3],
    /// Particle mass m (kg).
    pub m: f32,
    /// Inverse masses w = 1/m (1/kg); 0 for pinned or grabbed particles.
    pub w: &'a [f32],
    /// Gravity (m/s²) along −y.
    pub g: f32,
    /// Air damping rate (1/s).
    pub air: f32,
    /// Wind velocity (m/s).
    pub wind: [f32; 3],
    /// Obstacles felt through penalty forces (None in projection mode).
    pub penalty: Option<(Obstacles, f32, f32)>,
}

impl SpringModel<'_> {
    /// a = w·f(x, v): springs, gravity −m g ŷ, air drag −m·air·(v − wind), penalty contacts.
    pub fn accel(&self, x: &[f32], v: &[f32], a: &mut [f32]) {
        let n = self.w.len();
        for i in 0..n {
            let o = 3 * i;
            // f = m g + (−m·air·(v − wind))
            a[o] = -self.m * self.air * (v[o] - self.wind[0]);
            a[o + 1] = -self.m * self.g - self.m * self.air * (v[o + 1] - self.wind[1]);
            a[o + 2] = -self.m * self.air * (v[o + 2] - self.wind[2]);
        }
        spring_forces(self.links, self.k, self.nu, x, v, a);
        if let Some((obs, k_pen, c_pen)) = &self.penalty {
            for i in 0..n {
                let o = 3 * i;
                let p = [x[o], x[o + 1], x[o + 2]];
                let vi = [v[o], v[o + 1], v[o + 2]];
                add_penalty(obs, *k_pen, *c_pen, p, vi, &mut a[o..o + 3]);
            }
        }
        for i in 0..n {
            // a = w f
            let wi = self.w[i];
            a[3 * i] *= wi;
            a[3 * i + 1] *= wi;
            a[3 * i + 2] *= wi;
        }
    }
}
