//! Spatial hash for cloth self-collision (Teschner et al. 2003, "Optimized Spatial Hashing for
//! Collision Detection of Deformable Objects"): space is cut into cubic cells of side h, a cell
//! (ix, iy, iz) goes to bucket (ix·73856093 xor iy·19349663 xor iz·83492791) mod T, and a
//! particle's neighbours within h are found in the 27 cells around it. The table is dense
//! (counting sort), so building it allocates nothing after the first step.

/// The hash table: `start[b]..start[b + 1]` indexes `entries`, the particles of bucket b.
#[derive(Clone, Debug, Default)]
pub struct HashGrid {
    /// Cell side h (m).
    spacing: f32,
    /// Bucket count T (2 × the particle count).
    start: Vec<u32>,
    entries: Vec<u32>,
}

fn cell(x: f32, h: f32) -> i32 {
    libm::floorf(x / h) as i32
}

fn bucket(ix: i32, iy: i32, iz: i32, t: usize) -> usize {
    // (ix·p1 xor iy·p2 xor iz·p3) mod T
    let hsh = (ix.wrapping_mul(73_856_093))
        ^ (iy.wrapping_mul(19_349_663))
        ^ (iz.wrapping_mul(83_492_791));
    (hsh.unsigned_abs() as usize) % t
}

impl HashGrid {
    /// An empty table.
    pub fn new() -> HashGrid {
        HashGrid::default()
    }

    /// Fills the table with the particles at `p` (flat xyz) in cells of side `h` (m).
    pub fn build(&mut self, p: &[f32], h: f32) {
        let n = p.len() / 3;
        let t = 2 * n.max(1);
        self.spacing = h;
        self.start.clear();
        self.start.resize(t + 1, 0);
        self.entries.clear();
        self.entries.resize(n, 0);
        for i in 0..n {
            let b = bucket(
                cell(p[3 * i], h),
                cell(p[3 * i + 1], h),
                cell(p[3 * i + 2], h),
                t,
            );
            self.start[b] += 1;
        }
        // prefix sums: start[b] = end of bucket b
        let mut acc = 0;
        for s in self.start.iter_mut() {
            acc += *s;
            *s = acc;
        }
        for i in 0..n {
            let b = bucket(
                cell(p[3 * i], h),
                cell(p[3 * i + 1], h),
                cell(p[3 * i + 2], h),
                t,
            );
            self.start[b] -= 1;
            self.entries[self.start[b] as usize] = i as u32;
        }
    }

    /// Pairs (i, j), i < j, of particles closer than `max_dist` (≤ the cell side), skipping
    /// those for which `skip(i, j)` holds; at most `per_particle` partners per i. The order is
    /// deterministic (by i, then by bucket scan).
    pub fn pairs(
        &self,
        p: &[f32],
        max_dist: f32,
        per_particle: usize,
        skip: impl Fn(usize, usize) -> bool,
        out: &mut Vec<(u32, u32)>,
    ) {
        out.clear();
        let n = p.len() / 3;
        let t = self.start.len().saturating_sub(1);
        if t == 0 {
            return;
        }
        let h = self.spacing;
        let d2max = max_dist * max_dist;
        for i in 0..n {
            let (x, y, z) = (p[3 * i], p[3 * i + 1], p[3 * i + 2]);
            let (cx, cy, cz) = (cell(x, h), cell(y, h), cell(z, h));
            let mut found = 0;
            'cells: for ix in cx - 1..=cx + 1 {
                for iy in cy - 1..=cy + 1 {
                    for iz in cz - 1..=cz + 1 {
                        let b = bucket(ix, iy, iz, t);
                        for e in self.start[b]..self.start[b + 1] {
                            let j = self.entries[e as usize] as usize;
                            if j <= i || skip(i, j) {
                                continue;
                            }
                            let (dx, dy, dz) = (p[3 * j] - x, p[3 * j + 1] - y, p[3 * j + 2] - z);
                            if dx * dx + dy * dy + dz * dz < d2max
                                && !out.contains_last(i as u32, j as u32)
                            {
                                out.push((i as u32, j as u32));
                                found += 1;
                                if found >= per_particle {
                                    break 'cells;
                                }
                            }
                        }
                    }
                }
            }
        }
    }
}

/// Two cells can hash to the same bucket, so one pair may be seen twice; pairs of one i are
/// pushed together, so only the tail of `out` needs checking.
trait ContainsLast {
    fn contains_last(&self, i: u32, j: u32) -> bool;
}

impl ContainsLast for Vec<(u32, u32)> {
    fn contains_last(&self, i: u32, j: u32) -> bool {
        self.iter().rev().take_while(|q| q.0 == i).any(|q| q.1 == j)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hash finds exactly the pairs a brute-force search finds.
    #[test]
    fn matches_brute_force() {
        let mut p = Vec::new();
        let mut s = 12345u32;
        for _ in 0..300 {
            for _ in 0..3 {
                s = s.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
                p.push((s >> 8) as f32 / (1u32 << 24) as f32);
            }
        }
        let h = 0.08;
        let mut g = HashGrid::new();
        g.build(&p, h);
        let mut got = Vec::new();
        g.pairs(&p, h, usize::MAX, |_, _| false, &mut got);
        let mut want = Vec::new();
        for i in 0..300 {
            for j in i + 1..300 {
                let d: f32 = (0..3).map(|a| (p[3 * i + a] - p[3 * j + a]).powi(2)).sum();
                if d < h * h {
                    want.push((i as u32, j as u32));
                }
            }
        }
        got.sort();
        assert!(!want.is_empty());
        assert_eq!(got, want);
    }
}
