//! Position-based dynamics, Müller, Heidelberger, Hennix, Ratcliff 2007 ("Position Based
//! Dynamics"), the constraint projections of Algorithm 1 and the velocity damping of §3.5.
//! The step itself (lines 1–12) is [`super::Cloth::step`]'s PBD branch, which calls these.

use super::mesh::Links;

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

/// Projects the distance constraint C(p1, p2) = |p1 − p2| − d with stiffness k (§3.3, Eq. 10–11):
///
/// Δp1 = −k w1/(w1 + w2) (|p1 − p2| − d) (p1 − p2)/|p1 − p2|,
/// Δp2 = +k w2/(w1 + w2) (|p1 − p2| − d) (p1 − p2)/|p1 − p2|.
///
/// `p` is the flat xyz array of predicted positions, `w` the inverse masses. Returns C before
/// the projection (m); nothing moves when w1 + w2 = 0 or the particles coincide.
pub fn project_distance(p: &mut [f32], w: &[f32], i: usize, j: usize, d: f32, k: f32) -> f32 {
    let (w1, w2) = (w[i], w[j]);
    let (a, b) = (3 * i, 3 * j);
    // p1 − p2
    let dx = p[a] - p[b];
    let dy = p[a + 1] - p[b + 1];
    let dz = p[a + 2] - p[b + 2];
    let l = f32::sqrt(dx * dx + dy * dy + dz * dz);
    let c = l - d;
    let ws = w1 + w2;
    if ws == 0.0 || l <= 0.0 {
        return c;
    }
    // s = k (|p1 − p2| − d) / ((w1 + w2) |p1 − p2|)
    let s = k * c / (ws * l);
    p[a] -= w1 * s * dx;
    p[a + 1] -= w1 * s * dy;
    p[a + 2] -= w1 * s * dz;
    p[b] += w2 * s * dx;
    p[b + 1] += w2 * s * dy;
    p[b + 2] += w2 * s * dz;
    c
}

/// One Gauss–Seidel sweep (Algorithm 1, line 8) over every link, with stiffness `k[kind]`
/// (already corrected for ns). Links whose stiffness is 0 are skipped. When `dp` is given it
/// receives |Δp1| + |Δp2| of each link (the debug view).
pub fn project_links(
    links: &Links,
    k: [f32; 3],
    p: &mut [f32],
    w: &[f32],
    mut dp: Option<&mut [f32]>,
) {
    for c in 0..links.len() {
        let kc = k[links.kind[c] as usize];
        if kc == 0.0 {
            continue;
        }
        let (i, j) = (links.i[c] as usize, links.j[c] as usize);
        let before = dp.as_ref().map(|_| {
            [
                p[3 * i],
                p[3 * i + 1],
                p[3 * i + 2],
                p[3 * j],
                p[3 * j + 1],
                p[3 * j + 2],
            ]
        });
        project_distance(p, w, i, j, links.rest[c], kc);
        if let (Some(out), Some(b)) = (dp.as_deref_mut(), before) {
            out[c] = moved(p, i, j, &b);
        }
    }
}

/// |Δp1| + |Δp2| (m) of one projection, from the positions `b` before it.
pub(crate) fn moved(p: &[f32], i: usize, j: usize, b: &[f32; 6]) -> f32 {
    let d = |o: usize, k: usize| {
        let (x, y, z) = (p[o] - b[k], p[o + 1] - b[k + 1], p[o + 2] - b[k + 2]);
        f32::sqrt(x * x + y * y + z * z)
    };
    d(3 * i, 0) + d(3 * j, 3)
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
pub fn damp_velocities(x: &[f32], v: &mut [f32], w: &[f32], k_damping: f32) {
    if k_damping <= 0.0 {
        return;
    }
    let free = || (0..w.len()).filter(|&i| w[i] > 0.0);
    let count = free().count();
    if count == 0 {
        return;
    }
    let inv = 1.0 / count as f64;
    let (mut xc, mut vc) = ([0.0f64; 3], [0.0f64; 3]);
    for i in free() {
        for a in 0..3 {
            xc[a] += f64::from(x[3 * i + a]);
            vc[a] += f64::from(v[3 * i + a]);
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
        let r = [
            f64::from(x[3 * i]) - xc[0],
            f64::from(x[3 * i + 1]) - xc[1],
            f64::from(x[3 * i + 2]) - xc[2],
        ];
        let vi = [
            f64::from(v[3 * i]),
            f64::from(v[3 * i + 1]),
            f64::from(v[3 * i + 2]),
        ];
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
        let r = [
            f64::from(x[3 * i]) - xc[0],
            f64::from(x[3 * i + 1]) - xc[1],
            f64::from(x[3 * i + 2]) - xc[2],
        ];
        // ω × r
        let wr = [
            omega[1] * r[2] - omega[2] * r[1],
            omega[2] * r[0] - omega[0] * r[2],
            omega[0] * r[1] - omega[1] * r[0],
        ];
        for a in 0..3 {
            let vi = f64::from(v[3 * i + a]);
            // Δv = v_cm + ω × r − v;  v ← v + k Δv
            v[3 * i + a] = (vi + k * (vc[a] + wr[a] - vi)) as f32;
        }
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
