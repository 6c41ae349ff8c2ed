//! The cloth grid: particle layout, the links (springs or distance constraints) between
//! particles, the pinning presets and the render triangles.
//!
//! Particle (r, c) — row r in 0..ny, column c in 0..nx — has index i = r·nx + c. The cloth
//! starts flat and horizontal at height `height`, centred on x = z = 0: x = (c − (nx−1)/2)·s,
//! z = (r − (ny−1)/2)·s, with spacing s = size/(max(nx, ny) − 1). Row 0 is the "top" edge
//! (the one the top-edge preset pins).
//!
//! Links come in twelve *colours* (graph colouring: no two links of one colour share a
//! particle), in a fixed order which the Gauss–Seidel solvers follow and `validation/cloth/reference.py`
//! rebuilds independently. Within a colour, links are listed row-major (by the row of their
//! first particle, then by column):
//!
//! 1. structural along rows, (r, c)–(r, c+1), c even; 2. the same, c odd;
//! 3. structural along columns, (r, c)–(r+1, c), r even; 4. the same, r odd;
//! 5. shear (r, c)–(r+1, c+1), r even; 6. the same, r odd;
//! 7. shear (r, c+1)–(r+1, c), r even; 8. the same, r odd;
//! 9. bending along rows, (r, c)–(r, c+2), c mod 4 ∈ {0, 1}; 10. the same, c mod 4 ∈ {2, 3};
//! 11. bending along columns, (r, c)–(r+2, c), r mod 4 ∈ {0, 1}; 12. the same, r mod 4 ∈ {2, 3}.
//!
//! Since the links of one colour are independent, projecting them in any order gives the same
//! bits: the fast sweep ([`super::sweep`]) runs each colour as contiguous, vectorisable loops
//! over runs of particles ([`Colour`]), the debug sweep link by link, with the same result.

/// Smallest grid side (particles).
pub const GRID_MIN: usize = 2;
/// Largest grid side (particles).
pub const GRID_MAX: usize = 256;

/// What a link models.
#[repr(u8)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LinkKind {
    /// Between grid neighbours (rest length s): resists stretch.
    Structural = 0,
    /// Across a cell's diagonals (rest length s·√2): resists shear.
    Shear = 1,
    /// Between particles two apart along a row or column (rest length 2 s): resists bending.
    Bending = 2,
}

/// Pinning preset: which particles have infinite mass (w = 0).
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Pin {
    /// Nothing pinned: the cloth falls.
    None = 0,
    /// The two corners of row 0.
    Corners = 1,
    /// The whole of row 0.
    TopEdge = 2,
}

impl Pin {
    /// The preset with code `code` (0 none, 1 corners, 2 top edge), or `None`.
    pub fn from_u32(code: u32) -> Option<Pin> {
        [Pin::None, Pin::Corners, Pin::TopEdge]
            .get(code as usize)
            .copied()
    }
    /// snake_case name.
    pub fn name(self) -> &'static str {
        match self {
            Pin::None => "none",
            Pin::Corners => "corners",
            Pin::TopEdge => "top_edge",
        }
    }
}

/// Grid dimensions and spacing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// Particles per row (N), in [GRID_MIN, GRID_MAX].
    pub nx: usize,
    /// Rows (M), in [GRID_MIN, GRID_MAX].
    pub ny: usize,
    /// Rest distance s (m) between grid neighbours.
    pub spacing: f32,
}

impl Grid {
    /// A grid of nx × ny particles whose longer side measures `size` metres.
    pub fn new(nx: usize, ny: usize, size: f32) -> Result<Grid, String> {
        for (name, n) in [("N (nx)", nx), ("M (ny)", ny)] {
            if !(GRID_MIN..=GRID_MAX).contains(&n) {
                return Err(format!(
                    "grid size {name} must be in {GRID_MIN}..={GRID_MAX}, got {n}"
                ));
            }
        }
        if !(size.is_finite() && size > 0.0) {
            return Err(format!(
                "cloth size must be a finite number > 0 m, got {size}"
            ));
        }
        let spacing = size / (nx.max(ny) - 1) as f32;
        Ok(Grid { nx, ny, spacing })
    }

    /// Number of particles nx·ny.
    pub fn len(&self) -> usize {
        self.nx * self.ny
    }

    /// Always false (a grid has at least 2×2 particles); for clippy's `len_without_is_empty`.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Index of particle (row r, column c).
    pub fn index(&self, r: usize, c: usize) -> usize {
        r * self.nx + c
    }

    /// Rest positions (flat xyz, m): flat, horizontal at height `height`, centred on x = z = 0.
    pub fn rest_positions(&self, height: f32) -> Vec<f32> {
        let s = self.spacing;
        let cx = 0.5 * (self.nx - 1) as f32;
        let cz = 0.5 * (self.ny - 1) as f32;
        let mut x = Vec::with_capacity(3 * self.len());
        for r in 0..self.ny {
            for c in 0..self.nx {
                x.push((c as f32 - cx) * s);
                x.push(height);
                x.push((r as f32 - cz) * s);
            }
        }
        x
    }

    /// Whether particle i is pinned by `pin`.
    pub fn pinned(&self, pin: Pin, i: usize) -> bool {
        let (r, c) = (i / self.nx, i % self.nx);
        match pin {
            Pin::None => false,
            Pin::Corners => r == 0 && (c == 0 || c == self.nx - 1),
            Pin::TopEdge => r == 0,
        }
    }

    /// Triangle indices (two per cell) for rendering, counter-clockwise seen from +y.
    pub fn triangles(&self) -> Vec<u32> {
        let mut t = Vec::with_capacity(6 * (self.nx - 1) * (self.ny - 1));
        for r in 0..self.ny - 1 {
            for c in 0..self.nx - 1 {
                let a = self.index(r, c) as u32;
                let b = self.index(r, c + 1) as u32;
                let d = self.index(r + 1, c) as u32;
                let e = self.index(r + 1, c + 1) as u32;
                t.extend_from_slice(&[a, d, b, b, d, e]);
            }
        }
        t
    }

    /// Rest distance (m) between particles i and j measured in the flat grid.
    pub fn rest_distance(&self, i: usize, j: usize) -> f32 {
        let dr = (i / self.nx) as f32 - (j / self.nx) as f32;
        let dc = (i % self.nx) as f32 - (j % self.nx) as f32;
        self.spacing * f32::sqrt(dr * dr + dc * dc)
    }
}

/// The links, structure of arrays: link c joins particles `i[c]` and `j[c]` with rest length
/// `rest[c]` (m).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Links {
    /// First particle of each link.
    pub i: Vec<u32>,
    /// Second particle of each link.
    pub j: Vec<u32>,
    /// Rest length l0 (m).
    pub rest: Vec<f32>,
    /// Kind of each link ([`LinkKind`] code).
    pub kind: Vec<u8>,
}

impl Links {
    /// Every link of `grid`, in the documented colour order (module docs). Rest lengths are
    /// s, s·√2 and 2 s.
    pub fn build(grid: &Grid) -> Links {
        Links::from_colours(&Colour::build(grid))
    }

    /// The links of `colours`, in order.
    pub fn from_colours(colours: &[Colour]) -> Links {
        let mut l = Links::default();
        for col in colours {
            for run in &col.runs {
                for k in 0..run.len as usize {
                    let (a, b) = col.pattern.pair(run.start as usize, k);
                    l.i.push(a as u32);
                    l.j.push(b as u32);
                    l.rest.push(col.rest);
                    l.kind.push(col.kind as u8);
                }
            }
        }
        l
    }

    /// Number of links.
    pub fn len(&self) -> usize {
        self.i.len()
    }

    /// True when there is no link.
    pub fn is_empty(&self) -> bool {
        self.i.is_empty()
    }
}

/// How the links of one run lie, from the run's first particle s (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pattern {
    /// Link k joins s + k and s + d + k (k < len ≤ d): two stretches of consecutive particles,
    /// d apart (links between rows).
    Offset(usize),
    /// Link k joins s + 2k and s + 2k + 1 (grid neighbours along a row, every other pair).
    Pairs,
    /// Link k joins s + q and s + q + 2 with q = 4⌊k/2⌋ + (k mod 2) (skip-one links along a row,
    /// two in every four particles).
    Quads,
}

impl Pattern {
    /// Particles (i, j) of link k of a run that starts at particle `start`.
    pub fn pair(self, start: usize, k: usize) -> (usize, usize) {
        match self {
            Pattern::Offset(d) => (start + k, start + d + k),
            Pattern::Pairs => (start + 2 * k, start + 2 * k + 1),
            Pattern::Quads => {
                let q = 4 * (k / 2) + k % 2;
                (start + q, start + q + 2)
            }
        }
    }
}

/// `len` links laid out by the colour's [`Pattern`] from particle `start`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Run {
    /// First particle.
    pub start: u32,
    /// Number of links.
    pub len: u32,
}

/// One colour: links of one kind and rest length, no two sharing a particle, as runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Colour {
    /// Kind of every link of the colour.
    pub kind: LinkKind,
    /// Rest length l0 (m) of every link of the colour.
    pub rest: f32,
    /// Layout of each run.
    pub pattern: Pattern,
    /// The runs, in link order.
    pub runs: Vec<Run>,
}

impl Colour {
    /// The twelve colours of `grid`, in the documented order (module docs); colours without
    /// links (a grid too small for them) are left out.
    pub fn build(grid: &Grid) -> Vec<Colour> {
        let (nx, ny) = (grid.nx, grid.ny);
        let s = grid.spacing;
        let diag = s * f32::sqrt(2.0);
        let mut out = Vec::new();
        let mut push = |kind, rest, pattern, runs: Vec<(usize, usize)>| {
            let runs: Vec<Run> = runs
                .into_iter()
                .filter(|&(_, len)| len > 0)
                .map(|(start, len)| Run {
                    start: start as u32,
                    len: len as u32,
                })
                .collect();
            if !runs.is_empty() {
                out.push(Colour {
                    kind,
                    rest,
                    pattern,
                    runs,
                });
            }
        };
        // links (q, q + 2) of a row segment of `len` particles with q mod 4 ∈ {0, 1}
        let quads = |len: usize| (0..len.saturating_sub(2)).filter(|q| q % 4 < 2).count();
        let rows = |first: usize, step: usize, last: usize| (first..last).step_by(step);
        for c0 in [0, 1] {
            // structural along rows: (r, c)–(r, c+1), c ≡ c0 (mod 2)
            let runs = (0..ny).map(|r| (r * nx + c0, (nx - c0) / 2)).collect();
            push(LinkKind::Structural, s, Pattern::Pairs, runs);
        }
        for r0 in [0, 1] {
            // structural along columns: (r, c)–(r+1, c), r ≡ r0 (mod 2)
            let runs = rows(r0, 2, ny - 1).map(|r| (r * nx, nx)).collect();
            push(LinkKind::Structural, s, Pattern::Offset(nx), runs);
        }
        for r0 in [0, 1] {
            // shear (r, c)–(r+1, c+1)
            let runs = rows(r0, 2, ny - 1).map(|r| (r * nx, nx - 1)).collect();
            push(LinkKind::Shear, diag, Pattern::Offset(nx + 1), runs);
        }
        for r0 in [0, 1] {
            // shear (r, c+1)–(r+1, c)
            let runs = rows(r0, 2, ny - 1).map(|r| (r * nx + 1, nx - 1)).collect();
            push(LinkKind::Shear, diag, Pattern::Offset(nx - 1), runs);
        }
        for c0 in [0, 2] {
            // bending along rows: (r, c)–(r, c+2), c mod 4 ∈ {c0, c0 + 1}
            let runs = (0..ny)
                .map(|r| (r * nx + c0, quads(nx.saturating_sub(c0))))
                .collect();
            push(LinkKind::Bending, 2.0 * s, Pattern::Quads, runs);
        }
        for r0 in [0, 2] {
            // bending along columns: (r, c)–(r+2, c), r mod 4 ∈ {r0, r0 + 1}
            let runs = (0..ny.saturating_sub(2))
                .filter(|r| r % 4 == r0 || r % 4 == r0 + 1)
                .map(|r| (r * nx, nx))
                .collect();
            push(LinkKind::Bending, 2.0 * s, Pattern::Offset(2 * nx), runs);
        }
        out
    }

    /// Number of links of the colour.
    pub fn len(&self) -> usize {
        self.runs.iter().map(|r| r.len as usize).sum()
    }

    /// Always false (empty colours are left out); for clippy's `len_without_is_empty`.
    pub fn is_empty(&self) -> bool {
        self.runs.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The colours hold every link of the grid once, and no two links of a colour share a
    /// particle.
    #[test]
    fn colours_cover_the_grid_and_are_independent() {
        for (nx, ny) in [(2, 2), (2, 7), (7, 2), (3, 3), (5, 4), (8, 9), (13, 6)] {
            let grid = Grid::new(nx, ny, 1.0).unwrap();
            let colours = Colour::build(&grid);
            let mut all = std::collections::BTreeSet::new();
            for col in &colours {
                let mut seen = std::collections::BTreeSet::new();
                for run in &col.runs {
                    for k in 0..run.len as usize {
                        let (i, j) = col.pattern.pair(run.start as usize, k);
                        assert!(i < j && j < grid.len(), "{nx}×{ny}: ({i}, {j})");
                        assert!(
                            seen.insert(i) && seen.insert(j),
                            "{nx}×{ny}: {i} or {j} twice in {col:?}"
                        );
                        let want = grid.rest_distance(i, j);
                        assert!(
                            (want - col.rest).abs() < 1e-6,
                            "{nx}×{ny}: rest of ({i}, {j})"
                        );
                        assert!(all.insert((i, j)), "{nx}×{ny}: ({i}, {j}) twice");
                    }
                }
            }
            // every neighbour pair at grid distance 1, √2 or 2 along a row or column
            let mut want = std::collections::BTreeSet::new();
            for r in 0..ny {
                for c in 0..nx {
                    let i = grid.index(r, c);
                    let mut add = |r2: usize, c2: usize| {
                        if r2 < ny && c2 < nx {
                            let j = grid.index(r2, c2);
                            want.insert((i.min(j), i.max(j)));
                        }
                    };
                    add(r, c + 1);
                    add(r + 1, c);
                    add(r + 1, c + 1);
                    add(r, c + 2);
                    add(r + 2, c);
                    if c > 0 {
                        add(r + 1, c - 1);
                    }
                }
            }
            assert_eq!(all, want, "{nx}×{ny}");
            let links = Links::build(&grid);
            assert_eq!(links.len(), want.len());
        }
    }
}
