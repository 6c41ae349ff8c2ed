//! Position-based dynamics, Müller, Heidelberger, Hennix, Ratcliff 2007 ("Position Based
//! Dynamics"), the constraint projections of Algorithm 1 and the velocity damping of §3.5.
//! The step itself (lines 1–12) is [`super::Cloth::step`]'s PBD branch, which calls these.

use super::mesh::Links;
use super::sweep::{pbd_pair, Points};

/// The iteration-count correction of §3.3: with k' = 1 − (1 − k)^(1/ns), ns projections leave
/// the error (1 − k'^)^ns = (1 − k)·e0 of one projection at stiffness k, so the material
/// stiffness no longer depends on ns. `correct = false` returns k unchanged.
pub fn correct_stiffness(k: f32, ns: u32, correct: bool) -> f32 {
    if !correct || ns <= 1 {
        return k;
    }
    // k' = 1 − (1 − k)^(1/ns)
    1.0 - libm::powf(1.0 - k, 1.0 / ns as f32)
}

/// Projects the distance constraint C(p1, p2) = |p1 − p2| − d with stiffness k (§3.3, Eq. 10–11,
/// [`pbd_pair`]):
///
/// Δp1 = −k w1/(w1 + w2) (|p1 − p2| − d) (p1 − p2)/|p1 − p2|,
/// Δp2 = +k w2/(w1 + w2) (|p1 − p2| − d) (p1 − p2)/|p1 − p2|.
///
/// `p` holds the predicted positions (flat xyz or [`super::sweep::Soa`]), `w` the inverse
/// masses. Returns C before the projection (m); nothing moves when w1 + w2 = 0 or the particles
/// coincide.
pub fn project_distance<P: Points + ?Sized>(
    p: &mut P,
    w: &[f32],
    i: usize,
    j: usize,
    d: f32,
    k: f32,
) -> f32 {
    let (a, b, c) = pbd_pair(p.get(i), p.get(j), w[i], w[j], d, k);
    p.set(i, a);
    p.set(j, b);
    c
}

/// One Gauss–Seidel sweep (Algorithm 1, line 8) over every link in link order, one at a time,
/// with stiffness `k[kind]` (already corrected for ns). Links whose stiffness is 0 are skipped.
/// When `dp` is given it receives |Δp1| + |Δp2| of each link (the debug view). On a grid's
/// links this gives the same bits as the fast sweep [`super::sweep::sweep`].
pub fn project_links<P: Points + ?Sized>(
    links: &Links,
    k: [f32; 3],
    p: &mut P,
    w: &[f32],
    mut dp: Option<&mut [f32]>,
) {
    for c in 0..links.len() {
        let kc = k[links.kind[c] as usize];
        if kc == 0.0 {
            continue;
        }
        let (i, j) = (links.i[c] as usize, links.j[c] as usize);
        let before = (p.get(i), p.get(j));
        project_distance(p, w, i, j, links.rest[c], kc);
        if let Some(out) = dp.as_deref_mut() {
            out[c] = moved(p, i, j, before);
        }
    }
}

/// |Δp1| + |Δp2| (m) of one projection, from the positions `b` before it.
pub(crate) fn moved<P: Points + ?Sized>(p: &P, i: usize, j: usize, b: ([f32; 3], [f32; 3])) -> f32 {
    let d = |q: [f32; 3], o: [f32; 3]| {
        let (x, y, z) = (q[0] - o[0], q[1] - o[1], q[2] - o[2]);
        f32::sqrt(x * x + y * y + z * z)
    };
    d(p.get(i), b.0) + d(p.get(j), b.1)
}

/// dampVelocities (§3.5, Algorithm 1 line 4): removes a fraction k_damping of each particle's
/// velocity deviation from the rigid motion of the whole cloth, keeping its linear and angular
/// momentum:
///
/// x_cm = Σ m x / Σ m,  v_cm = Σ m v / Σ m,  L = Σ r × m v,  I = Σ m r̃ r̃ᵀ,  ω = I⁻¹ L,
/// Δv = v_cm + ω × r − v,  v ← v + k_damping Δv,  with r = x − x_cm.
///
/// Only free particles (w > 0, all of mass `m`) take part. When I is singular (fewer than
/// three non-collinear particles) ω = 0. Sums are taken in `f64`.
pub fn damp_velocities<P: Points + ?Sized>(x: &P, v: &mut P, w: &[f32], k_damping: f32) {
    if k_damping <= 0.0 {
        return;
    }
    let free = || (0..w.len()).filter(|&i| w[i] > 0.0);
    let count = free().count();
    if count == 0 {
        return;
    }
    let inv = 1.0 / count as f64;
    let f64s = |q: [f32; 3]| [f64::from(q[0]), f64::from(q[1]), f64::from(q[2])];
    let (mut xc, mut vc) = ([0.0f64; 3], [0.0f64; 3]);
    for i in free() {
        let (xi, vi) = (f64s(x.get(i)), f64s(v.get(i)));
        for a in 0..3 {
            xc[a] += xi[a];
            vc[a] += vi[a];
        }
    }
    for a in 0..3 {
        // x_cm, v_cm (equal masses: plain means)
        xc[a] *= inv;
        vc[a] *= inv;
    }
    let mut l = [0.0f64; 3];
    let mut m = [[0.0f64; 3]; 3];
    for i in free() {
        let xi = f64s(x.get(i));
        let r = [xi[0] - xc[0], xi[1] - xc[1], xi[2] - xc[2]];
        let vi = f64s(v.get(i));
        // L += r × v (unit masses: the common m cancels in ω = I⁻¹ L)
        l[0] += r[1] * vi[2] - r[2] * vi[1];
        l[1] += r[2] * vi[0] - r[0] * vi[2];
        l[2] += r[0] * vi[1] - r[1] * vi[0];
        // I += r̃ r̃ᵀ = |r|² 1 − r rᵀ
        let r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        for a in 0..3 {
            for b in 0..3 {
                m[a][b] -= r[a] * r[b];
            }
            m[a][a] += r2;
        }
    }
    let omega = solve3(&m, &l).unwrap_or([0.0; 3]);
    let k = f64::from(k_damping);
    for i in free() {
        let xi = f64s(x.get(i));
        let r = [xi[0] - xc[0], xi[1] - xc[1], xi[2] - xc[2]];
        // ω × r
        let wr = [
            omega[1] * r[2] - omega[2] * r[1],
            omega[2] * r[0] - omega[0] * r[2],
            omega[0] * r[1] - omega[1] * r[0],
        ];
        let vi = f64s(v.get(i));
        let mut out = [0.0f32; 3];
        for a in 0..3 {
            // Δv = v_cm + ω × r − v;  v ← v + k Δv
            out[a] = (vi[a] + k * (vc[a] + wr[a] - vi[a])) as f32;
        }
        v.set(i, out);
    }
}

/// Solves the 3×3 system M y = b by Cramer's rule; `None` when M is (nearly) singular.
fn solve3(m: &[[f64; 3]; 3], b: &[f64; 3]) -> Option<[f64; 3]> {
    let det = |a: &[[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d = det(m);
    let scale = m[0][0] + m[1][1] + m[2][2];
    if d.is_nan() || d.abs() <= 1e-12 * scale * scale * scale {
        return None;
    }
    let mut y = [0.0; 3];
    for (c, yc) in y.iter_mut().enumerate() {
        let mut mc = *m;
        for r in 0..3 {
            mc[r][c] = b[r];
        }
        *yc = det(&mc) / d;
    }
    Some(y)
}
