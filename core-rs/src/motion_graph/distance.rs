//! The frame distance of Kovar et al. (2002, §3.1) and the distance matrix.
//!
//! `D(a, b)` compares the window of k frames starting at frame a (a..a+k−1) with the window
//! starting at b: the joint positions of each window form a point cloud, and
//! `D = min over (θ, x0, z0) of Σᵢ wᵢ ‖pᵢ − T(θ, x0, z0) p′ᵢ‖²`, with `T` a turn by θ about the
//! vertical followed by a shift (x0, z0) in the ground plane ([`super::db::Planar`]). With
//! weighted sums over the window (W = Σw, x̄ = Σ w x, ...):
//!
//! ```text
//! A = Σ w (x x′ + z z′) − (x̄ x̄′ + z̄ z̄′)/W      B = Σ w (x z′ − z x′) − (x̄ z̄′ − z̄ x̄′)/W
//! θ = atan2(B, A)       x0 = (x̄ − x̄′ cos θ − z̄′ sin θ)/W      z0 = (z̄ + x̄′ sin θ − z̄′ cos θ)/W
//! ```
//!
//! (atan2, not atan: θ anywhere on the circle). At the optimum the cost needs no trigonometry:
//! `D = Σ w ‖p‖² + Σ w ‖p′‖² − ‖(x̄, z̄)‖²/W − ‖(x̄′, z̄′)‖²/W − 2 √(A² + B²) − 2 Σ w y y′`.
//!
//! Every sum is a sum over the window of per-frame terms (Σ w x) or of per-frame-pair terms
//! (Σ w x x′ of frames a+p and b+p): along a diagonal of the matrix (b − a fixed) the pair terms
//! of consecutive windows share k − 1 frame pairs, so each diagonal is a sliding window over one
//! array of pair terms: O(n² J) for the matrix instead of O(n² k J). The matrix is stored as
//! the RMS aligned distance `√(D/W)` in metres (W = k Σ w).

use glam::DVec3;

use super::db::{Database, Planar};

/// The optimal alignment of two windows and their distance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Alignment {
    /// Σ w ‖p − T p′‖² at the optimum (m²).
    pub d: f64,
    /// Total weight W.
    pub weight: f64,
    pub theta: f64,
    pub x0: f64,
    pub z0: f64,
}

impl Alignment {
    /// The RMS distance √(D/W) (m).
    pub fn rms(&self) -> f64 {
        (self.d.max(0.0) / self.weight).sqrt()
    }

    /// The motion `T` that takes the second cloud onto the first.
    pub fn planar(&self) -> Planar {
        Planar::new(self.theta, self.x0, self.z0)
    }
}

/// The alignment of cloud `b` onto cloud `a` (same length, a multiple of `w.len()`: point `i`
/// has weight `w[i % w.len()]`), in closed form, and the distance after it (computed
/// explicitly from the aligned points, not from the closed-form cost).
pub fn align(a: &[DVec3], b: &[DVec3], w: &[f64]) -> Alignment {
    let j = w.len().max(1);
    let (mut sw, mut ax, mut az, mut bx, mut bz, mut sa, mut sb) =
        (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for (i, (p, q)) in a.iter().zip(b).enumerate() {
        let wi = w.get(i % j).copied().unwrap_or(1.0);
        sw += wi;
        ax += wi * p.x;
        az += wi * p.z;
        bx += wi * q.x;
        bz += wi * q.z;
        sa += wi * (p.x * q.x + p.z * q.z);
        sb += wi * (p.x * q.z - p.z * q.x);
    }
    if sw <= 0.0 {
        return Alignment {
            d: 0.0,
            weight: 1.0,
            theta: 0.0,
            x0: 0.0,
            z0: 0.0,
        };
    }
    let ac = sa - (ax * bx + az * bz) / sw;
    let bc = sb - (ax * bz - az * bx) / sw;
    let theta = libm::atan2(bc, ac);
    let (s, c) = (libm::sin(theta), libm::cos(theta));
    let x0 = (ax - bx * c - bz * s) / sw;
    let z0 = (az + bx * s - bz * c) / sw;
    let t = Planar {
        theta,
        x0,
        z0,
        cos: c,
        sin: s,
    };
    let mut d = 0.0;
    for (i, (p, q)) in a.iter().zip(b).enumerate() {
        let wi = w.get(i % j).copied().unwrap_or(1.0);
        d += wi * (*p - t.apply(*q)).length_squared();
    }
    Alignment {
        d,
        weight: sw,
        theta,
        x0,
        z0,
    }
}

/// The alignment of window `j` of clip `c2` onto window `i` of clip `c1` (k frames each).
pub fn window_alignment(
    db: &Database,
    k: usize,
    c1: usize,
    i: usize,
    c2: usize,
    j: usize,
) -> Alignment {
    align(db.window(c1, i, k), db.window(c2, j, k), &db.weights)
}

/// Number of windows of k frames in a clip of n frames.
pub fn windows(n: usize, k: usize) -> usize {
    (n + 1).saturating_sub(k)
}

/// The block of the matrix between the windows of clips c1 (rows) and c2 (columns), computed
/// window by window with [`align`]: O(m₁ m₂ k J), the reference of the fast computation.
pub fn naive_block(db: &Database, k: usize, c1: usize, c2: usize) -> Vec<f64> {
    let (m1, m2) = (
        windows(db.clip_frames(c1), k),
        windows(db.clip_frames(c2), k),
    );
    let mut out = Vec::with_capacity(m1 * m2);
    for i in 0..m1 {
        for j in 0..m2 {
            out.push(window_alignment(db, k, c1, i, c2, j).rms());
        }
    }
    out
}

/// Joints padded to a multiple of this, for the four-lane sums.
const LANES: usize = 4;

/// The per-frame data of the fast matrix: per frame `[x, y, z, w x, w y, w z]`, each padded
/// to `jp` joints (weight 0), positions centred per clip on the clip's mean root (the
/// distance does not change when a clip moves in the ground plane; smaller numbers round
/// less), and prefix sums over each clip of Σ w x, Σ w z and Σ w ‖p‖².
pub struct Frames {
    jp: usize,
    data: Vec<f64>,
    /// Prefix sums per clip, one more entry than frames: `[start + c + f]`.
    px: Vec<f64>,
    pz: Vec<f64>,
    p2: Vec<f64>,
    /// Σ w over the joints.
    wsum: f64,
}

impl Frames {
    pub fn new(db: &Database) -> Frames {
        let j = db.joints;
        let jp = j.div_ceil(LANES) * LANES;
        let n = db.frames();
        let mut data = vec![0.0; n * 6 * jp];
        let nc = db.clips.len();
        let mut px = Vec::with_capacity(n + nc);
        let mut pz = Vec::with_capacity(n + nc);
        let mut p2 = Vec::with_capacity(n + nc);
        for c in 0..nc {
            let m = db.clip_frames(c);
            let mut centre = DVec3::ZERO;
            for f in 0..m {
                centre += db.cloud(c, f)[0];
            }
            centre /= m.max(1) as f64;
            centre.y = 0.0;
            let (mut sx, mut sz, mut s2) = (0.0, 0.0, 0.0);
            px.push(0.0);
            pz.push(0.0);
            p2.push(0.0);
            for f in 0..m {
                let g = db.start[c] + f;
                let row = &mut data[g * 6 * jp..(g + 1) * 6 * jp];
                let (mut fx, mut fz, mut f2) = (0.0, 0.0, 0.0);
                for (i, p) in db.cloud(c, f).iter().enumerate() {
                    let p = *p - centre;
                    let w = db.weights[i];
                    row[i] = p.x;
                    row[jp + i] = p.y;
                    row[2 * jp + i] = p.z;
                    row[3 * jp + i] = w * p.x;
                    row[4 * jp + i] = w * p.y;
                    row[5 * jp + i] = w * p.z;
                    fx += w * p.x;
                    fz += w * p.z;
                    f2 += w * p.length_squared();
                }
                sx += fx;
                sz += fz;
                s2 += f2;
                px.push(sx);
                pz.push(sz);
                p2.push(s2);
            }
        }
        Frames {
            jp,
            data,
            px,
            pz,
            p2,
            wsum: db.weights.iter().sum(),
        }
    }

    /// Σ w (x x′ + z z′), Σ w (x z′ − z x′), Σ w y y′ of global frames a and b.
    #[inline]
    fn pair(&self, a: usize, b: usize) -> [f64; 3] {
        let jp = self.jp;
        let fa = &self.data[a * 6 * jp..(a + 1) * 6 * jp];
        let fb = &self.data[b * 6 * jp..(b + 1) * 6 * jp];
        let (wxa, wya, wza) = (&fa[3 * jp..4 * jp], &fa[4 * jp..5 * jp], &fa[5 * jp..]);
        let (xb, yb, zb) = (&fb[..jp], &fb[jp..2 * jp], &fb[2 * jp..3 * jp]);
        let mut sa = [0.0; LANES];
        let mut sb = [0.0; LANES];
        let mut sy = [0.0; LANES];
        for c in 0..jp / LANES {
            for l in 0..LANES {
                let i = c * LANES + l;
                sa[l] += wxa[i] * xb[i] + wza[i] * zb[i];
                sb[l] += wxa[i] * zb[i] - wza[i] * xb[i];
                sy[l] += wya[i] * yb[i];
            }
        }
        let sum = |s: [f64; LANES]| (s[0] + s[1]) + (s[2] + s[3]);
        [sum(sa), sum(sb), sum(sy)]
    }

    /// The block between clips c1 and c2 (row-major, windows of c1 × windows of c2), by
    /// running sums along its diagonals; `upper` computes only j ≥ i (a clip with itself: the
    /// caller mirrors).
    pub fn block(&self, db: &Database, k: usize, c1: usize, c2: usize, upper: bool) -> Vec<f64> {
        let (n1, n2) = (db.clip_frames(c1), db.clip_frames(c2));
        let (m1, m2) = (windows(n1, k), windows(n2, k));
        let mut out = vec![0.0; m1 * m2];
        if m1 == 0 || m2 == 0 {
            return out;
        }
        let (g1, g2) = (db.start[c1], db.start[c2]);
        // prefix index of frame f of clip c: start + c + f
        let (q1, q2) = (g1 + c1, g2 + c2);
        let w = self.wsum * k as f64;
        let lo = if upper { 0 } else { -(m1 as isize - 1) };
        let mut terms: Vec<[f64; 3]> = Vec::with_capacity(n1.max(n2));
        for d in lo..m2 as isize {
            // frames i of c1 and i + d of c2, i from i0 while both exist
            let i0 = (-d).max(0) as usize;
            let i1 = n1.min((n2 as isize - d) as usize);
            if i1 < i0 + k {
                continue;
            }
            terms.clear();
            for i in i0..i1 {
                terms.push(self.pair(g1 + i, g2 + (i as isize + d) as usize));
            }
            let (mut sa, mut sb, mut sy) = (0.0, 0.0, 0.0);
            for t in &terms[..k] {
                sa += t[0];
                sb += t[1];
                sy += t[2];
            }
            let mut i = i0;
            loop {
                let j = (i as isize + d) as usize;
                if i < m1 && j < m2 {
                    let ax = self.px[q1 + i + k] - self.px[q1 + i];
                    let az = self.pz[q1 + i + k] - self.pz[q1 + i];
                    let a2 = self.p2[q1 + i + k] - self.p2[q1 + i];
                    let bx = self.px[q2 + j + k] - self.px[q2 + j];
                    let bz = self.pz[q2 + j + k] - self.pz[q2 + j];
                    let b2 = self.p2[q2 + j + k] - self.p2[q2 + j];
                    let ac = sa - (ax * bx + az * bz) / w;
                    let bc = sb - (ax * bz - az * bx) / w;
                    let dd = a2 + b2
                        - (ax * ax + az * az) / w
                        - (bx * bx + bz * bz) / w
                        - 2.0 * (ac * ac + bc * bc).sqrt()
                        - 2.0 * sy;
                    out[i * m2 + j] = (dd.max(0.0) / w).sqrt();
                }
                let t = i - i0;
                if t + k >= terms.len() {
                    break;
                }
                let (o, n) = (terms[t], terms[t + k]);
                sa += n[0] - o[0];
                sb += n[1] - o[1];
                sy += n[2] - o[2];
                i += 1;
            }
        }
        if upper && c1 == c2 {
            for i in 0..m1 {
                for j in 0..i {
                    out[i * m2 + j] = out[j * m2 + i];
                }
            }
        }
        out
    }
}

/// A local minimum of the matrix: rows are source windows, columns destination windows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Minimum {
    pub from_clip: usize,
    pub from: usize,
    pub to_clip: usize,
    pub to: usize,
    /// RMS aligned distance (m).
    pub value: f64,
}

/// The distance matrix over every window of the database: its local minima, a display matrix
/// (minimum over square tiles) and, up to [`FULL_LIMIT`] windows, the whole matrix.
#[derive(Clone, Debug)]
pub struct Matrix {
    /// Window length (frames).
    pub k: usize,
    /// Index of each clip's first window in the matrix.
    pub offset: Vec<usize>,
    /// Windows in all.
    pub size: usize,
    /// The whole matrix (size × size, row-major), when size ≤ [`FULL_LIMIT`].
    pub full: Option<Vec<f64>>,
    /// The display matrix: `tiles × tiles`, each entry the minimum over `tile × tile` windows.
    pub tiles: usize,
    pub tile: usize,
    pub display: Vec<f32>,
    /// Local minima (8-neighbourhood inside a clip-pair block), at least k frames off the
    /// diagonal of a clip with itself, sorted by clip and frame.
    pub minima: Vec<Minimum>,
}

/// Most windows one clip may have: a block of the matrix (two clips' windows) is held whole
/// while its minima are found (6000² entries: 288 MB).
pub const MAX_CLIP_WINDOWS: usize = 6000;

/// Refuses a database whose clips have more than [`MAX_CLIP_WINDOWS`] windows of k frames.
pub fn check_size(db: &Database, k: usize) -> Result<(), String> {
    for c in 0..db.clips.len() {
        let m = windows(db.clip_frames(c), k);
        if m > MAX_CLIP_WINDOWS {
            return Err(format!(
                "{}: {m} windows of {k} frames, more than the {MAX_CLIP_WINDOWS} one clip may have: lower the frame rate (fps) or cut the file",
                db.names[c]
            ));
        }
    }
    Ok(())
}

/// Largest matrix kept whole (windows); above it only the display tiles and the minima.
pub const FULL_LIMIT: usize = 3000;
/// Largest side of the display matrix.
pub const DISPLAY: usize = 512;

impl Matrix {
    /// The matrix of `db` with windows of `k` frames.
    pub fn compute(db: &Database, k: usize) -> Matrix {
        let frames = Frames::new(db);
        let nc = db.clips.len();
        let mut offset = Vec::with_capacity(nc);
        let mut size = 0;
        for c in 0..nc {
            offset.push(size);
            size += windows(db.clip_frames(c), k);
        }
        let tile = size.div_ceil(DISPLAY).max(1);
        let tiles = size.div_ceil(tile);
        let mut m = Matrix {
            k,
            offset,
            size,
            full: (size <= FULL_LIMIT).then(|| vec![0.0; size * size]),
            tiles,
            tile,
            display: vec![f32::INFINITY; tiles * tiles],
            minima: Vec::new(),
        };
        for c1 in 0..nc {
            for c2 in c1..nc {
                let b = frames.block(db, k, c1, c2, c1 == c2);
                m.take_block(db, c1, c2, &b);
                if c1 != c2 {
                    let (m1, m2) = (
                        windows(db.clip_frames(c1), k),
                        windows(db.clip_frames(c2), k),
                    );
                    let mut t = vec![0.0; b.len()];
                    for i in 0..m1 {
                        for j in 0..m2 {
                            t[j * m1 + i] = b[i * m2 + j];
                        }
                    }
                    m.take_block(db, c2, c1, &t);
                }
            }
        }
        m.minima.sort_by(|a, b| {
            (a.from_clip, a.from, a.to_clip, a.to).cmp(&(b.from_clip, b.from, b.to_clip, b.to))
        });
        m
    }

    fn take_block(&mut self, db: &Database, c1: usize, c2: usize, b: &[f64]) {
        let k = self.k;
        let (m1, m2) = (
            windows(db.clip_frames(c1), k),
            windows(db.clip_frames(c2), k),
        );
        let (o1, o2) = (self.offset[c1], self.offset[c2]);
        for i in 0..m1 {
            for j in 0..m2 {
                let v = b[i * m2 + j];
                let (r, c) = (o1 + i, o2 + j);
                if let Some(f) = self.full.as_mut() {
                    f[r * self.size + c] = v;
                }
                let t = &mut self.display[(r / self.tile) * self.tiles + c / self.tile];
                *t = t.min(v as f32);
                if c1 == c2 && i.abs_diff(j) < k {
                    continue;
                }
                let key = (v, i, j);
                let mut minimum = true;
                'n: for di in -1isize..=1 {
                    for dj in -1isize..=1 {
                        if di == 0 && dj == 0 {
                            continue;
                        }
                        let (ni, nj) = (i as isize + di, j as isize + dj);
                        if ni < 0 || nj < 0 || ni >= m1 as isize || nj >= m2 as isize {
                            continue;
                        }
                        let (ni, nj) = (ni as usize, nj as usize);
                        let nv = b[ni * m2 + nj];
                        if (nv, ni, nj) < key {
                            minimum = false;
                            break 'n;
                        }
                    }
                }
                if minimum {
                    self.minima.push(Minimum {
                        from_clip: c1,
                        from: i,
                        to_clip: c2,
                        to: j,
                        value: v,
                    });
                }
            }
        }
    }

    /// The entry of windows r and c (global indices) when the matrix is kept whole.
    pub fn get(&self, r: usize, c: usize) -> Option<f64> {
        self.full.as_ref().map(|f| f[r * self.size + c])
    }
}
