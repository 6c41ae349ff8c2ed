//! The constraint projections of PBD and XPBD, one link at a time ([`pbd_pair`],
//! [`xpbd_pair`]), and the fast Gauss–Seidel sweep over a grid's colours ([`sweep`]).
//!
//! The fast sweep runs on predicted positions stored as three arrays x, y, z ([`Soa`]) and
//! loops over runs of consecutive particles ([`super::mesh::Colour`]): no per-link branch on
//! the kind, no index array, no bounds check inside a run, so LLVM vectorises the runs
//! (SSE natively, simd128 in WASM). The projection of one link is branch-free (the cases where
//! nothing may move select a zero correction) and uses only IEEE `+ − × ÷ √` on `f32`, without
//! FMA: the vectorised loops, the scalar debug sweep ([`super::pbd::project_links`],
//! [`super::xpbd::project_links`]), the native build and the WASM build compute the same bits.

use super::mesh::{Colour, Pattern};

/// Positions stored as three arrays: `p[0][i]`, `p[1][i]`, `p[2][i]` are x, y, z of particle i.
pub type Soa = [Vec<f32>; 3];

/// Read and write access to particle positions (or velocities), whether flat xyz (`[f32]`,
/// `x[3 i..3 i + 3]`) or [`Soa`].
pub trait Points {
    /// The three coordinates of particle i.
    fn get(&self, i: usize) -> [f32; 3];
    /// Sets the three coordinates of particle i.
    fn set(&mut self, i: usize, p: [f32; 3]);
    /// Number of particles.
    fn count(&self) -> usize;
}

impl Points for [f32] {
    #[inline(always)]
    fn get(&self, i: usize) -> [f32; 3] {
        [self[3 * i], self[3 * i + 1], self[3 * i + 2]]
    }
    #[inline(always)]
    fn set(&mut self, i: usize, p: [f32; 3]) {
        self[3 * i..3 * i + 3].copy_from_slice(&p);
    }
    fn count(&self) -> usize {
        self.len() / 3
    }
}

impl Points for Vec<f32> {
    #[inline(always)]
    fn get(&self, i: usize) -> [f32; 3] {
        Points::get(self.as_slice(), i)
    }
    #[inline(always)]
    fn set(&mut self, i: usize, p: [f32; 3]) {
        Points::set(self.as_mut_slice(), i, p)
    }
    fn count(&self) -> usize {
        self.len() / 3
    }
}

impl Points for Soa {
    #[inline(always)]
    fn get(&self, i: usize) -> [f32; 3] {
        [self[0][i], self[1][i], self[2][i]]
    }
    #[inline(always)]
    fn set(&mut self, i: usize, p: [f32; 3]) {
        self[0][i] = p[0];
        self[1][i] = p[1];
        self[2][i] = p[2];
    }
    fn count(&self) -> usize {
        self[0].len()
    }
}

/// Flat xyz → [`Soa`] (resizing `out`).
pub fn to_soa(flat: &[f32], out: &mut Soa) {
    let n = flat.len() / 3;
    for (a, o) in out.iter_mut().enumerate() {
        o.clear();
        o.extend(flat.chunks_exact(3).map(|q| q[a]));
        debug_assert_eq!(o.len(), n);
    }
}

/// [`Soa`] → flat xyz (`flat` keeps its length, 3 per particle).
pub fn to_flat(p: &Soa, flat: &mut [f32]) {
    for (i, q) in flat.chunks_exact_mut(3).enumerate() {
        q[0] = p[0][i];
        q[1] = p[1][i];
        q[2] = p[2][i];
    }
}

/// The projection both rules share, for C = |p1 − p2| − l0:
///
/// s = (−k C − α̃ λ) / ((w1 + w2 + α̃) |p1 − p2|),  p1 += w1 s (p1 − p2),  p2 −= w2 s (p1 − p2),
///
/// with s = 0 when w1 + w2 + α̃ = 0 or the particles coincide (w, α̃, l ≥ 0). Returns
/// (p1', p2', C, s, |p1 − p2|). PBD is α̃ = λ = 0 with its stiffness k; XPBD is k = 1. One
/// division per link.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn distance_pair(
    a: [f32; 3],
    b: [f32; 3],
    wa: f32,
    wb: f32,
    rest: f32,
    k: f32,
    at: f32,
    lambda: f32,
) -> ([f32; 3], [f32; 3], f32, f32, f32) {
    // p1 − p2
    let dx = a[0] - b[0];
    let dy = a[1] - b[1];
    let dz = a[2] - b[2];
    let l = f32::sqrt(dx * dx + dy * dy + dz * dz);
    let c = l - rest;
    let den = (wa + wb + at) * l;
    let s = (-k * c - at * lambda) / den;
    let s = if den > 0.0 { s } else { 0.0 };
    let (ka, kb) = (wa * s, wb * s);
    (
        [a[0] + ka * dx, a[1] + ka * dy, a[2] + ka * dz],
        [b[0] - kb * dx, b[1] - kb * dy, b[2] - kb * dz],
        c,
        s,
        l,
    )
}

/// PBD projection of the distance constraint C(p1, p2) = |p1 − p2| − d with stiffness k
/// (Müller 2007, §3.3, Eq. 10–11):
///
/// Δp1 = −k w1/(w1 + w2) C (p1 − p2)/|p1 − p2|,  Δp2 = +k w2/(w1 + w2) C (p1 − p2)/|p1 − p2|,
///
/// i.e. `distance_pair` with α̃ = λ = 0. Returns (p1 + Δp1, p2 + Δp2, C). Nothing moves
/// (Δp = 0) when w1 + w2 = 0 or the particles coincide.
#[inline(always)]
pub fn pbd_pair(
    a: [f32; 3],
    b: [f32; 3],
    wa: f32,
    wb: f32,
    rest: f32,
    k: f32,
) -> ([f32; 3], [f32; 3], f32) {
    let (a, b, c, _, _) = distance_pair(a, b, wa, wb, rest, k, 0.0, 0.0);
    (a, b, c)
}

/// XPBD projection of the distance constraint C = |p1 − p2| − l0 with α̃ = α/h² (Macklin 2016,
/// Eq. 18):
///
/// Δλ = (−C − α̃ λ) / (w1 + w2 + α̃),  p1 += w1 Δλ ∇C1,  p2 −= w2 Δλ ∇C1,  λ += Δλ,
/// ∇C1 = (p1 − p2)/|p1 − p2|.
///
/// Computed by `distance_pair` with k = 1 as s = Δλ/|p1 − p2|, Δλ = s |p1 − p2|. Returns
/// (p1', p2', λ'). Nothing moves (Δλ = 0) when w1 + w2 + α̃ = 0 or the particles coincide.
#[inline(always)]
pub fn xpbd_pair(
    a: [f32; 3],
    b: [f32; 3],
    wa: f32,
    wb: f32,
    lambda: f32,
    rest: f32,
    at: f32,
) -> ([f32; 3], [f32; 3], f32) {
    let (a, b, _, s, l) = distance_pair(a, b, wa, wb, rest, 1.0, at, lambda);
    (a, b, lambda + s * l)
}

/// One projection rule of the fast sweep: PBD with stiffness k' or XPBD with α̃.
pub trait Project: Copy {
    /// Projects one link: (p1, p2, w1, w2, λ, l0) → (p1', p2', λ').
    fn pair(
        self,
        a: [f32; 3],
        b: [f32; 3],
        wa: f32,
        wb: f32,
        lambda: f32,
        rest: f32,
    ) -> ([f32; 3], [f32; 3], f32);
}

/// PBD with stiffness k (λ unused, left as it is).
#[derive(Clone, Copy, Debug)]
pub struct Pbd(pub f32);

/// XPBD with α̃ = α/h² (1/kg).
#[derive(Clone, Copy, Debug)]
pub struct Xpbd(pub f32);

impl Project for Pbd {
    #[inline(always)]
    fn pair(
        self,
        a: [f32; 3],
        b: [f32; 3],
        wa: f32,
        wb: f32,
        lambda: f32,
        rest: f32,
    ) -> ([f32; 3], [f32; 3], f32) {
        let (a, b, _) = pbd_pair(a, b, wa, wb, rest, self.0);
        (a, b, lambda)
    }
}

impl Project for Xpbd {
    #[inline(always)]
    fn pair(
        self,
        a: [f32; 3],
        b: [f32; 3],
        wa: f32,
        wb: f32,
        lambda: f32,
        rest: f32,
    ) -> ([f32; 3], [f32; 3], f32) {
        xpbd_pair(a, b, wa, wb, lambda, rest, self.0)
    }
}

/// One Gauss–Seidel sweep over every link of `colours` (the grid's, in link order), with rule
/// `rule[kind]` per link kind (`None`: that kind is skipped). `lambda` holds one λ per link, in
/// link order. `first`: the first sweep of a substep, which takes λ = 0 without reading
/// `lambda` (and sets the λ of skipped kinds to 0), as if `lambda` had been reset. Gives the
/// same bits as the link-by-link debug sweep in the same order.
pub fn sweep<P: Project>(
    colours: &[Colour],
    rule: [Option<P>; 3],
    p: &mut Soa,
    w: &[f32],
    lambda: &mut [f32],
    first: bool,
) {
    if first {
        sweep_colours::<P, true>(colours, rule, p, w, lambda);
    } else {
        sweep_colours::<P, false>(colours, rule, p, w, lambda);
    }
}

fn sweep_colours<P: Project, const FIRST: bool>(
    colours: &[Colour],
    rule: [Option<P>; 3],
    p: &mut Soa,
    w: &[f32],
    lambda: &mut [f32],
) {
    let mut off = 0;
    for col in colours {
        let n = col.len();
        if let Some(r) = rule[col.kind as usize] {
            let mut o = off;
            for run in &col.runs {
                let (s, len) = (run.start as usize, run.len as usize);
                let lam = &mut lambda[o..o + len];
                match col.pattern {
                    Pattern::Offset(d) => offset_run::<P, FIRST>(r, p, w, lam, s, d, col.rest),
                    Pattern::Pairs => pairs_run::<P, FIRST>(r, p, w, lam, s, col.rest),
                    Pattern::Quads => quads_run::<P, FIRST>(r, p, w, lam, s, col.rest),
                }
                o += len;
            }
        } else if FIRST {
            lambda[off..off + n].fill(0.0);
        }
        off += n;
    }
}

/// λ before the projection: 0 in the first sweep of a substep.
#[inline(always)]
fn lam_in<const FIRST: bool>(l: &f32) -> f32 {
    if FIRST {
        0.0
    } else {
        *l
    }
}

/// `v[s..s + n]` and `v[s + d..s + d + n]` (n ≤ d), both mutable.
#[inline(always)]
fn two(v: &mut [f32], s: usize, d: usize, n: usize) -> (&mut [f32], &mut [f32]) {
    let (lo, hi) = v[s..s + d + n].split_at_mut(d);
    (&mut lo[..n], hi)
}

/// Links (s + k, s + d + k), k < lam.len().
#[inline(always)]
fn offset_run<P: Project, const FIRST: bool>(
    r: P,
    p: &mut Soa,
    w: &[f32],
    lam: &mut [f32],
    s: usize,
    d: usize,
    rest: f32,
) {
    let n = lam.len();
    let [px, py, pz] = p;
    let (xa, xb) = two(px, s, d, n);
    let (ya, yb) = two(py, s, d, n);
    let (za, zb) = two(pz, s, d, n);
    let (wa, wb) = (&w[s..s + n], &w[s + d..s + d + n]);
    for k in 0..n {
        let (a, b, l) = r.pair(
            [xa[k], ya[k], za[k]],
            [xb[k], yb[k], zb[k]],
            wa[k],
            wb[k],
            lam_in::<FIRST>(&lam[k]),
            rest,
        );
        (xa[k], ya[k], za[k]) = (a[0], a[1], a[2]);
        (xb[k], yb[k], zb[k]) = (b[0], b[1], b[2]);
        lam[k] = l;
    }
}

/// Links (s + 2k, s + 2k + 1), k < lam.len().
#[inline(always)]
fn pairs_run<P: Project, const FIRST: bool>(
    r: P,
    p: &mut Soa,
    w: &[f32],
    lam: &mut [f32],
    s: usize,
    rest: f32,
) {
    let n = lam.len();
    let [px, py, pz] = p;
    let (xs, _) = px[s..s + 2 * n].as_chunks_mut::<2>();
    let (ys, _) = py[s..s + 2 * n].as_chunks_mut::<2>();
    let (zs, _) = pz[s..s + 2 * n].as_chunks_mut::<2>();
    let (ws, _) = w[s..s + 2 * n].as_chunks::<2>();
    let (xs, ys, zs, ws) = (&mut xs[..n], &mut ys[..n], &mut zs[..n], &ws[..n]);
    for k in 0..n {
        let (x, y, z) = (&mut xs[k], &mut ys[k], &mut zs[k]);
        let (a, b, l) = r.pair(
            [x[0], y[0], z[0]],
            [x[1], y[1], z[1]],
            ws[k][0],
            ws[k][1],
            lam_in::<FIRST>(&lam[k]),
            rest,
        );
        (x[0], y[0], z[0]) = (a[0], a[1], a[2]);
        (x[1], y[1], z[1]) = (b[0], b[1], b[2]);
        lam[k] = l;
    }
}

/// Links (s + q, s + q + 2), q = 4⌊k/2⌋ + (k mod 2), k < lam.len().
#[inline(always)]
fn quads_run<P: Project, const FIRST: bool>(
    r: P,
    p: &mut Soa,
    w: &[f32],
    lam: &mut [f32],
    s: usize,
    rest: f32,
) {
    let n = lam.len();
    let full = n / 2;
    {
        let [px, py, pz] = &mut *p;
        let (xs, _) = px[s..s + 4 * full].as_chunks_mut::<4>();
        let (ys, _) = py[s..s + 4 * full].as_chunks_mut::<4>();
        let (zs, _) = pz[s..s + 4 * full].as_chunks_mut::<4>();
        let (ws, _) = w[s..s + 4 * full].as_chunks::<4>();
        let (ls, _) = lam[..2 * full].as_chunks_mut::<2>();
        let (xs, ys, zs, ws, ls) = (
            &mut xs[..full],
            &mut ys[..full],
            &mut zs[..full],
            &ws[..full],
            &mut ls[..full],
        );
        for m in 0..full {
            let (x, y, z, wq, l) = (&mut xs[m], &mut ys[m], &mut zs[m], &ws[m], &mut ls[m]);
            for t in 0..2 {
                let (a, b, lt) = r.pair(
                    [x[t], y[t], z[t]],
                    [x[t + 2], y[t + 2], z[t + 2]],
                    wq[t],
                    wq[t + 2],
                    lam_in::<FIRST>(&l[t]),
                    rest,
                );
                (x[t], y[t], z[t]) = (a[0], a[1], a[2]);
                (x[t + 2], y[t + 2], z[t + 2]) = (b[0], b[1], b[2]);
                l[t] = lt;
            }
        }
    }
    if n % 2 == 1 {
        // the last link alone: (s + 4 full, s + 4 full + 2)
        let (i, j) = (s + 4 * full, s + 4 * full + 2);
        let l0 = lam_in::<FIRST>(&lam[n - 1]);
        let (a, b, l) = r.pair(p.get(i), p.get(j), w[i], w[j], l0, rest);
        p.set(i, a);
        p.set(j, b);
        lam[n - 1] = l;
    }
}

/// |p_i − p_j| of every link of `colours` (the grid's), in link order, into `out`.
pub fn lengths(colours: &[Colour], p: &Soa, out: &mut [f32]) {
    let [px, py, pz] = p;
    let mut o = 0;
    for col in colours {
        for run in &col.runs {
            let (s, n) = (run.start as usize, run.len as usize);
            let out = &mut out[o..o + n];
            match col.pattern {
                Pattern::Offset(d) => {
                    let (xa, xb) = (&px[s..s + n], &px[s + d..s + d + n]);
                    let (ya, yb) = (&py[s..s + n], &py[s + d..s + d + n]);
                    let (za, zb) = (&pz[s..s + n], &pz[s + d..s + d + n]);
                    for k in 0..n {
                        out[k] = dist([xa[k], ya[k], za[k]], [xb[k], yb[k], zb[k]]);
                    }
                }
                Pattern::Pairs => {
                    let (xs, _) = px[s..s + 2 * n].as_chunks::<2>();
                    let (ys, _) = py[s..s + 2 * n].as_chunks::<2>();
                    let (zs, _) = pz[s..s + 2 * n].as_chunks::<2>();
                    let (xs, ys, zs) = (&xs[..n], &ys[..n], &zs[..n]);
                    for k in 0..n {
                        let (x, y, z) = (xs[k], ys[k], zs[k]);
                        out[k] = dist([x[0], y[0], z[0]], [x[1], y[1], z[1]]);
                    }
                }
                Pattern::Quads => {
                    for k in 0..n {
                        let (i, j) = col.pattern.pair(s, k);
                        out[k] = dist(p.get(i), p.get(j));
                    }
                }
            }
            o += n;
        }
    }
}

/// Whether some link of `colours` has |p_i − p_j|² > `ratio2`·l0² (l0 its colour's rest
/// length): the cheap per-step runaway test (no square root, nothing stored; the squares are
/// those [`lengths`] takes the root of).
pub fn any_longer(colours: &[Colour], p: &Soa, ratio2: f32) -> bool {
    let [px, py, pz] = p;
    let mut over = false;
    for col in colours {
        let thr = ratio2 * col.rest * col.rest;
        for run in &col.runs {
            let (s, n) = (run.start as usize, run.len as usize);
            match col.pattern {
                Pattern::Offset(d) => {
                    let (xa, xb) = (&px[s..s + n], &px[s + d..s + d + n]);
                    let (ya, yb) = (&py[s..s + n], &py[s + d..s + d + n]);
                    let (za, zb) = (&pz[s..s + n], &pz[s + d..s + d + n]);
                    for k in 0..n {
                        over |= dist2([xa[k], ya[k], za[k]], [xb[k], yb[k], zb[k]]) > thr;
                    }
                }
                Pattern::Pairs => {
                    let (xs, _) = px[s..s + 2 * n].as_chunks::<2>();
                    let (ys, _) = py[s..s + 2 * n].as_chunks::<2>();
                    let (zs, _) = pz[s..s + 2 * n].as_chunks::<2>();
                    let (xs, ys, zs) = (&xs[..n], &ys[..n], &zs[..n]);
                    for k in 0..n {
                        let (x, y, z) = (xs[k], ys[k], zs[k]);
                        over |= dist2([x[0], y[0], z[0]], [x[1], y[1], z[1]]) > thr;
                    }
                }
                Pattern::Quads => {
                    for k in 0..n {
                        let (i, j) = col.pattern.pair(s, k);
                        over |= dist2(p.get(i), p.get(j)) > thr;
                    }
                }
            }
        }
    }
    over
}

#[inline(always)]
fn dist2(a: [f32; 3], b: [f32; 3]) -> f32 {
    let (dx, dy, dz) = (a[0] - b[0], a[1] - b[1], a[2] - b[2]);
    dx * dx + dy * dy + dz * dz
}

#[inline(always)]
fn dist(a: [f32; 3], b: [f32; 3]) -> f32 {
    f32::sqrt(dist2(a, b))
}
