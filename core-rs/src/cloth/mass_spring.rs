//! Mass-spring cloth (slide 8): viscoelastic springs along the links, gravity, air drag
//! toward the wind and, in penalty mode, contact springs; integrated by any method of the
//! integrators chapter through [`super::integrate::step_ode`].
//!
//! [`spring_forces`] visits the links one by one; [`spring_forces_runs`] computes the same
//! sum over the grid's colours ([`Colour`]), as loops over runs of consecutive particles on
//! three arrays x, y, z, which LLVM vectorises (SSE natively, simd128 in WASM). The links of a
//! colour share no particle and the colours are in link order, so every particle receives its
//! link forces in the same order with the same operations ([`link_force`]): both give the
//! same bits.

use super::collide::{add_penalty, Obstacles};
use super::mesh::{Colour, Links, Pattern};
use super::sweep::Soa;

/// Adds the viscoelastic spring forces (N) of every link to `f` (flat xyz), slide 8:
///
/// f1 = (k·(|q2 − q1| − l0)/l0 + ν·(q̇2 − q̇1)·n12)·n12,  f2 = −f1,  n12 = (q2 − q1)/|q2 − q1|.
///
/// `k[kind]` (N per unit strain) and `nu[kind]` (N·s/m) are indexed by the link kind
/// (structural, shear, bending). Links of zero length exert no force (n12 is taken as 0).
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
        let [fx, fy, fz] = link_force(
            [x[i], x[i + 1], x[i + 2]],
            [x[j], x[j + 1], x[j + 2]],
            [v[i], v[i + 1], v[i + 2]],
            [v[j], v[j + 1], v[j + 2]],
            links.rest[c],
            kc,
            nuc,
        );
        f[i] += fx;
        f[i + 1] += fy;
        f[i + 2] += fz;
        f[j] -= fx;
        f[j + 1] -= fy;
        f[j + 2] -= fz;
    }
}

/// f1, the force of one link on its first particle (the second gets −f1), slide 8; zero for a
/// link of zero length. One reciprocal and no branch, so that loops over links vectorise.
#[inline(always)]
fn link_force(
    a: [f32; 3],
    b: [f32; 3],
    va: [f32; 3],
    vb: [f32; 3],
    l0: f32,
    kc: f32,
    nuc: f32,
) -> [f32; 3] {
    // q2 − q1
    let dx = b[0] - a[0];
    let dy = b[1] - a[1];
    let dz = b[2] - a[2];
    let l = f32::sqrt(dx * dx + dy * dy + dz * dz);
    // n12 = (q2 − q1)/|q2 − q1|, or 0 when q1 = q2
    let r = if l > 0.0 { 1.0 / l } else { 0.0 };
    let (nx, ny, nz) = (dx * r, dy * r, dz * r);
    // (q̇2 − q̇1)·n12
    let vrel = (vb[0] - va[0]) * nx + (vb[1] - va[1]) * ny + (vb[2] - va[2]) * nz;
    // |f1| = k (|q2 − q1| − l0)/l0 + ν (q̇2 − q̇1)·n12
    let s = kc * (l - l0) / l0 + nuc * vrel;
    [s * nx, s * ny, s * nz]
}

/// x, v and f of the particles, as three arrays each.
#[derive(Clone, Debug, Default)]
pub struct SpringScratch {
    /// Positions (m).
    pub x: Soa,
    /// Velocities (m/s).
    pub v: Soa,
    /// Forces (N).
    pub f: Soa,
}

/// One colour's spring constants: rest length l0 (m), stiffness k (N), viscosity ν (N·s/m).
#[derive(Clone, Copy)]
struct Spring {
    l0: f32,
    kc: f32,
    nuc: f32,
}

/// Positions and velocities of particles `s..s + n` (offset runs) or `s..s + m n` (pairs,
/// quads), read only.
struct Side<'a> {
    x: [&'a [f32]; 3],
    v: [&'a [f32]; 3],
}

impl<'a> Side<'a> {
    fn new(x: Planes<'a>, v: Planes<'a>, s: usize, n: usize) -> Side<'a> {
        Side {
            x: [&x[0][s..s + n], &x[1][s..s + n], &x[2][s..s + n]],
            v: [&v[0][s..s + n], &v[1][s..s + n], &v[2][s..s + n]],
        }
    }
}

/// Links (s + t, s + d + t), t < n: particle t of `a` with particle t of `b`. The force
/// arrays are separate `&mut` arguments so that the compiler knows they alias nothing else
/// and vectorises the loop (checked: LLVM's loop vectoriser takes it, width 4, natively and
/// with simd128).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn offset_run(
    sp: Spring,
    a: &Side,
    b: &Side,
    fxa: &mut [f32],
    fya: &mut [f32],
    fza: &mut [f32],
    fxb: &mut [f32],
    fyb: &mut [f32],
    fzb: &mut [f32],
) {
    let n = fxa.len();
    let (fya, fza, fxb, fyb, fzb) = (
        &mut fya[..n],
        &mut fza[..n],
        &mut fxb[..n],
        &mut fyb[..n],
        &mut fzb[..n],
    );
    let [xa, ya, za] = a.x.map(|c| &c[..n]);
    let [va, wa, ua] = a.v.map(|c| &c[..n]);
    let [xb, yb, zb] = b.x.map(|c| &c[..n]);
    let [vb, wb, ub] = b.v.map(|c| &c[..n]);
    for t in 0..n {
        let g = link_force(
            [xa[t], ya[t], za[t]],
            [xb[t], yb[t], zb[t]],
            [va[t], wa[t], ua[t]],
            [vb[t], wb[t], ub[t]],
            sp.l0,
            sp.kc,
            sp.nuc,
        );
        fxa[t] += g[0];
        fya[t] += g[1];
        fza[t] += g[2];
        fxb[t] -= g[0];
        fyb[t] -= g[1];
        fzb[t] -= g[2];
    }
}

/// Links (q + P, q + P + D) within chunks q of C particles, for each pair (P, D) of `pairs`
/// (pairs: C = 2, (0, 1); quads: C = 4, (0, 2) and (1, 2)). `p` covers the chunks.
#[inline(always)]
fn chunk_run<const C: usize>(
    sp: Spring,
    p: &Side,
    pairs: &[(usize, usize)],
    fx: &mut [[f32; C]],
    fy: &mut [[f32; C]],
    fz: &mut [[f32; C]],
) {
    let m = fx.len();
    let (fy, fz) = (&mut fy[..m], &mut fz[..m]);
    let [x, y, z] = p.x.map(|a| &a.as_chunks::<C>().0[..m]);
    let [vx, vy, vz] = p.v.map(|a| &a.as_chunks::<C>().0[..m]);
    for q in 0..m {
        for &(i, d) in pairs {
            let j = i + d;
            let g = link_force(
                [x[q][i], y[q][i], z[q][i]],
                [x[q][j], y[q][j], z[q][j]],
                [vx[q][i], vy[q][i], vz[q][i]],
                [vx[q][j], vy[q][j], vz[q][j]],
                sp.l0,
                sp.kc,
                sp.nuc,
            );
            fx[q][i] += g[0];
            fy[q][i] += g[1];
            fz[q][i] += g[2];
            fx[q][j] -= g[0];
            fy[q][j] -= g[1];
            fz[q][j] -= g[2];
        }
    }
}

/// `f[s..s + len]` as chunks of C.
#[inline(always)]
fn chunks_mut<const C: usize>(f: &mut [f32], s: usize, len: usize) -> &mut [[f32; C]] {
    f[s..s + len].as_chunks_mut::<C>().0
}

/// `v[s..s + n]` and `v[s + d..s + d + n]` (n ≤ d), both mutable.
#[inline(always)]
fn two_mut(v: &mut [f32], s: usize, d: usize, n: usize) -> (&mut [f32], &mut [f32]) {
    let (lo, hi) = v[s..s + d + n].split_at_mut(d);
    (&mut lo[..n], hi)
}

/// The same as [`spring_forces`] for the links of `colours` (the grid's, in link order), on
/// x, v and f held in `sc` as three arrays each. Gives the same bits.
pub fn spring_forces_runs(colours: &[Colour], k: [f32; 3], nu: [f32; 3], sc: &mut SpringScratch) {
    let SpringScratch { x, v, f } = sc;
    let [fx, fy, fz] = f;
    spring_forces_planes(
        colours,
        k,
        nu,
        planes(x),
        planes(v),
        [&mut fx[..], &mut fy[..], &mut fz[..]],
    );
}

/// Three arrays x, y, z (one entry per particle), borrowed.
type Planes<'a> = [&'a [f32]; 3];

fn planes(a: &Soa) -> Planes<'_> {
    [&a[0][..], &a[1][..], &a[2][..]]
}

/// [`spring_forces_runs`] on borrowed arrays: x, v read, f (the three force arrays) added to.
fn spring_forces_planes(
    colours: &[Colour],
    k: [f32; 3],
    nu: [f32; 3],
    x: Planes,
    v: Planes,
    f: [&mut [f32]; 3],
) {
    let [fx, fy, fz] = f;
    for col in colours {
        let kind = col.kind as usize;
        let sp = Spring {
            l0: col.rest,
            kc: k[kind],
            nuc: nu[kind],
        };
        if sp.kc == 0.0 && sp.nuc == 0.0 {
            continue;
        }
        for run in &col.runs {
            let (s, n) = (run.start as usize, run.len as usize);
            match col.pattern {
                Pattern::Offset(d) => {
                    let (a, b) = (Side::new(x, v, s, n), Side::new(x, v, s + d, n));
                    let (fxa, fxb) = two_mut(fx, s, d, n);
                    let (fya, fyb) = two_mut(fy, s, d, n);
                    let (fza, fzb) = two_mut(fz, s, d, n);
                    offset_run(sp, &a, &b, fxa, fya, fza, fxb, fyb, fzb);
                }
                Pattern::Pairs => {
                    let p = Side::new(x, v, s, 2 * n);
                    chunk_run::<2>(
                        sp,
                        &p,
                        &[(0, 1)],
                        chunks_mut(fx, s, 2 * n),
                        chunks_mut(fy, s, 2 * n),
                        chunks_mut(fz, s, 2 * n),
                    );
                }
                Pattern::Quads => {
                    // links (s + q, s + q + 2), q = 4⌊t/2⌋ + (t mod 2)
                    let full = n / 2;
                    let p = Side::new(x, v, s, 4 * full);
                    chunk_run::<4>(
                        sp,
                        &p,
                        &[(0, 2), (1, 2)],
                        chunks_mut(fx, s, 4 * full),
                        chunks_mut(fy, s, 4 * full),
                        chunks_mut(fz, s, 4 * full),
                    );
                    if n % 2 == 1 {
                        // the last link alone: (s + 4 full, s + 4 full + 2)
                        let (i, j) = (s + 4 * full, s + 4 * full + 2);
                        let at = |a: Planes, i: usize| [a[0][i], a[1][i], a[2][i]];
                        let g = link_force(
                            at(x, i),
                            at(x, j),
                            at(v, i),
                            at(v, j),
                            sp.l0,
                            sp.kc,
                            sp.nuc,
                        );
                        for (a, fa) in [&mut *fx, &mut *fy, &mut *fz].into_iter().enumerate() {
                            fa[i] += g[a];
                            fa[j] -= g[a];
                        }
                    }
                }
            }
        }
    }
}

/// Everything the acceleration a(x, v) of the mass-spring cloth depends on.
pub(crate) struct SpringModel<'a> {
    pub links: &'a Links,
    /// The same links as colours of runs, for [`spring_forces_runs`].
    pub colours: &'a [Colour],
    /// Flat xyz copies of x, v and f for the link-by-link fallback (no colouring).
    pub flat: &'a mut [Vec<f32>; 3],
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

/// `a` (3 n entries: all x, then all y, then all z) as its three arrays.
fn split3(a: &[f32]) -> Planes<'_> {
    let n = a.len() / 3;
    [&a[..n], &a[n..2 * n], &a[2 * n..3 * n]]
}

fn split3_mut(a: &mut [f32]) -> [&mut [f32]; 3] {
    let n = a.len() / 3;
    let (x, yz) = a.split_at_mut(n);
    let (y, z) = yz.split_at_mut(n);
    [x, y, &mut z[..n]]
}

/// Flat xyz → planar (all x, then all y, then all z), `out` resized to the same length.
pub(crate) fn flat_to_planar(flat: &[f32], out: &mut Vec<f32>) {
    let n = flat.len() / 3;
    out.resize(3 * n, 0.0);
    let [ox, oy, oz] = split3_mut(out);
    for (i, q) in flat.chunks_exact(3).enumerate() {
        ox[i] = q[0];
        oy[i] = q[1];
        oz[i] = q[2];
    }
}

/// Planar → flat xyz (`flat` keeps its length, 3 per particle).
pub(crate) fn planar_to_flat(p: &[f32], flat: &mut [f32]) {
    let [px, py, pz] = split3(p);
    for (i, q) in flat.chunks_exact_mut(3).enumerate() {
        q[0] = px[i];
        q[1] = py[i];
        q[2] = pz[i];
    }
}

impl SpringModel<'_> {
    /// a = w·f(x, v): springs, gravity −m g ŷ, air drag −m·air·(v − wind), penalty contacts.
    /// x, v and a are planar (all x, then all y, then all z): the integrator's state stays in
    /// that layout for a whole step, so no evaluation converts anything (the operations per
    /// component are those of the flat layout: the same bits).
    pub fn accel(&mut self, x: &[f32], v: &[f32], a: &mut [f32]) {
        let n = self.w.len();
        let (m, air, g, wind) = (self.m, self.air, self.g, self.wind);
        let (xp, vp) = (split3(x), split3(v));
        {
            let [vx, vy, vz] = vp;
            let [fx, fy, fz] = split3_mut(a);
            for i in 0..n {
                // f = m g + (−m·air·(v − wind))
                fx[i] = -m * air * (vx[i] - wind[0]);
                fy[i] = -m * g - m * air * (vy[i] - wind[1]);
                fz[i] = -m * air * (vz[i] - wind[2]);
            }
        }
        if self.colours.is_empty() {
            // no colouring (not a grid): link by link, on flat copies
            let [fx, fv, ff] = &mut *self.flat;
            for (flat, p) in [(&mut *fx, x), (&mut *fv, v), (&mut *ff, &*a)] {
                flat.resize(3 * n, 0.0);
                planar_to_flat(p, flat);
            }
            spring_forces(self.links, self.k, self.nu, fx, fv, ff);
            flat_to_planar(ff, &mut *fx);
            a.copy_from_slice(fx);
        } else {
            spring_forces_planes(self.colours, self.k, self.nu, xp, vp, split3_mut(a));
        }
        if let Some((obs, k_pen, c_pen)) = &self.penalty {
            let [ax, ay, az] = split3_mut(a);
            for i in 0..n {
                let p = [xp[0][i], xp[1][i], xp[2][i]];
                let vi = [vp[0][i], vp[1][i], vp[2][i]];
                let mut fi = [ax[i], ay[i], az[i]];
                add_penalty(obs, *k_pen, *c_pen, p, vi, &mut fi);
                (ax[i], ay[i], az[i]) = (fi[0], fi[1], fi[2]);
            }
        }
        for c in split3_mut(a) {
            for i in 0..n {
                // a = w f
                c[i] *= self.w[i];
            }
        }
    }
}
