//! Collisions with the ground plane y = 0, a sphere and a capsule, by either response of the
//! collisions chapter ([`crate::collisions::Response`]):
//!
//! - penalty: while a particle penetrates to depth d > 0 along the surface normal n, the force
//!   f = k_pen d n − c_pen (v·n) n acts on it (slide 16);
//! - projection: the particle is put back on the surface and, when approaching, its normal
//!   velocity is mirrored with restitution r and its tangential velocity scaled by (1 − μ)
//!   (slide 17). PBD and XPBD do the same through collision constraints C(p) = (p − q)·n ≥ 0
//!   (Müller et al. 2007, §3.4) and friction and restitution in `velocityUpdate`.

use super::params::ClothParams;
use super::sweep::Points;

/// The active obstacles, copied from the parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Obstacles {
    /// Ground plane y = 0 on.
    pub ground: bool,
    /// Sphere (centre (m), radius (m)) when on.
    pub sphere: Option<([f32; 3], f32)>,
    /// Capsule (axis ends a, b (m), radius (m)) when on.
    pub capsule: Option<([f32; 3], [f32; 3], f32)>,
}

/// A collision constraint of PBD (Algorithm 1 line 6): particle i must stay on the positive
/// side of the plane through q with unit normal n.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Particle index.
    pub i: u32,
    /// Surface point q (m).
    pub q: [f32; 3],
    /// Unit outward normal n.
    pub n: [f32; 3],
    /// Normal velocity v·n (m/s) of the particle when the constraint was generated (< 0:
    /// approaching); restitution mirrors it in `velocityUpdate`.
    pub vn: f32,
}

fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

impl Obstacles {
    /// The obstacles that `p` turns on.
    pub fn from_params(p: &ClothParams) -> Obstacles {
        Obstacles {
            ground: p.ground,
            sphere: p.sphere.then_some((p.sphere_c, p.sphere_r)),
            capsule: p.capsule.then_some((p.capsule_a, p.capsule_b, p.capsule_r)),
        }
    }

    /// Every surface that point `p` penetrates: (surface point q, unit normal n, depth d > 0),
    /// at most three (ground, sphere, capsule), written into `out`; returns how many.
    pub fn penetrations(&self, p: [f32; 3], out: &mut [([f32; 3], [f32; 3], f32); 3]) -> usize {
        let mut k = 0;
        if self.ground && p[1] < 0.0 {
            out[k] = ([p[0], 0.0, p[2]], [0.0, 1.0, 0.0], -p[1]);
            k += 1;
        }
        if let Some((c, r)) = self.sphere {
            if let Some(h) = ball(p, c, r) {
                out[k] = h;
                k += 1;
            }
        }
        if let Some((a, b, r)) = self.capsule {
            // closest point s = a + t (b − a), t = clamp((p − a)·(b − a)/|b − a|², 0, 1)
            let ab = sub(b, a);
            let l2 = dot(ab, ab);
            let t = if l2 > 0.0 {
                (dot(sub(p, a), ab) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let s = [a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]];
            if let Some(h) = ball(p, s, r) {
                out[k] = h;
                k += 1;
            }
        }
        k
    }
}

/// Penetration of point p into the ball (c, r): (q = c + r n, n = (p − c)/|p − c|, r − |p − c|).
/// A point exactly at the centre is pushed along +y.
fn ball(p: [f32; 3], c: [f32; 3], r: f32) -> Option<([f32; 3], [f32; 3], f32)> {
    let d = sub(p, c);
    let l = f32::sqrt(dot(d, d));
    if l >= r {
        return None;
    }
    let n = if l > 1e-12 {
        [d[0] / l, d[1] / l, d[2] / l]
    } else {
        [0.0, 1.0, 0.0]
    };
    Some((
        [c[0] + r * n[0], c[1] + r * n[1], c[2] + r * n[2]],
        n,
        r - l,
    ))
}

/// Adds the penalty force f = k_pen d n − c_pen (v·n) n of every penetrated surface to `f`
/// (N), for the particle at `p` (m) with velocity `v` (m/s).
pub fn add_penalty(
    obs: &Obstacles,
    k_pen: f32,
    c_pen: f32,
    p: [f32; 3],
    v: [f32; 3],
    f: &mut [f32],
) {
    let mut hits = [([0.0; 3], [0.0; 3], 0.0); 3];
    let k = obs.penetrations(p, &mut hits);
    for &(_, n, d) in &hits[..k] {
        // f = k_pen d n − c_pen (v·n) n
        let s = k_pen * d - c_pen * dot(v, n);
        f[0] += s * n[0];
        f[1] += s * n[1];
        f[2] += s * n[2];
    }
}

/// Projection response after an integration step (mass-spring, projection mode): for every
/// penetrated surface, x ← q + (x − q)_t (back on the surface) and, when approaching,
/// v_n ← −r v_n, v_t ← (1 − μ) v_t. Returns whether the particle was moved.
pub fn project_particle(obs: &Obstacles, r: f32, mu: f32, x: &mut [f32], v: &mut [f32]) -> bool {
    let mut hits = [([0.0; 3], [0.0; 3], 0.0); 3];
    let p = [x[0], x[1], x[2]];
    let k = obs.penetrations(p, &mut hits);
    for &(_, n, d) in &hits[..k] {
        // x ← x + d n
        x[0] += d * n[0];
        x[1] += d * n[1];
        x[2] += d * n[2];
        let vn = v[0] * n[0] + v[1] * n[1] + v[2] * n[2];
        if vn < 0.0 {
            // v_t = v − v_n n;  v ← (1 − μ) v_t − r v_n n
            for a in 0..3 {
                let vt = v[a] - vn * n[a];
                v[a] = (1.0 - mu) * vt - r * vn * n[a];
            }
        }
    }
    k > 0
}

/// Algorithm 1, line 6 — generateCollisionConstraints(x_i → p_i): one [`Contact`] per surface
/// that the predicted position p penetrates; `v` is the particle's velocity after line 5.
pub fn generate_contacts(
    obs: &Obstacles,
    i: usize,
    p: [f32; 3],
    v: [f32; 3],
    out: &mut Vec<Contact>,
) {
    let mut hits = [([0.0; 3], [0.0; 3], 0.0); 3];
    let k = obs.penetrations(p, &mut hits);
    for &(q, n, _) in &hits[..k] {
        out.push(Contact {
            i: i as u32,
            q,
            n,
            vn: dot(v, n),
        });
    }
}

/// Projects one collision constraint C(p) = (p − q)·n ≥ 0 with stiffness 1: if C < 0,
/// p ← p − C n.
pub fn project_contact<P: Points + ?Sized>(c: &Contact, p: &mut P) {
    let i = c.i as usize;
    let q = p.get(i);
    // C(p) = (p − q)·n
    let cv = (q[0] - c.q[0]) * c.n[0] + (q[1] - c.q[1]) * c.n[1] + (q[2] - c.q[2]) * c.n[2];
    if cv < 0.0 {
        // Δp = −C n
        p.set(
            i,
            [q[0] - cv * c.n[0], q[1] - cv * c.n[1], q[2] - cv * c.n[2]],
        );
    }
}

/// Algorithm 1, line 11 — velocityUpdate for a colliding particle: the velocity is damped
/// along the surface, v_t ← (1 − μ) v_t, and its normal part becomes −r·v_n(before) when the
/// particle was approaching (restitution r), else it is kept.
pub fn velocity_update<P: Points + ?Sized>(c: &Contact, r: f32, mu: f32, v: &mut P) {
    let i = c.i as usize;
    let n = c.n;
    let vi = v.get(i);
    let vn = vi[0] * n[0] + vi[1] * n[1] + vi[2] * n[2];
    // v_n' = −r v_n(before) when approaching, else unchanged
    let vn_new = if c.vn < 0.0 { -r * c.vn } else { vn };
    let mut out = [0.0f32; 3];
    for a in 0..3 {
        // v = (1 − μ) v_t + v_n' n
        let vt = vi[a] - vn * n[a];
        out[a] = (1.0 - mu) * vt + vn_new * n[a];
    }
    v.set(i, out);
}
