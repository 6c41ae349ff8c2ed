//! The cloth grid: particle layout, the links (springs or distance constraints) between
//! particles, the pinning presets and the render triangles.
//!
//! Particle (r, c) — row r in 0..ny, column c in 0..nx — has index i = r·nx + c. The cloth
//! starts flat and horizontal at height `height`, centred on x = z = 0: x = (c − (nx−1)/2)·s,
//! z = (r − (ny−1)/2)·s, with spacing s = size/(max(nx, ny) − 1). Row 0 is the "top" edge
//! (the one the top-edge preset pins).
//!
//! Links come in a fixed order, which the Gauss–Seidel solvers follow and `validation/cloth.py`
//! rebuilds independently:
//! 1. structural, along rows: (r, c)–(r, c+1), row-major;
//! 2. structural, along columns: (r, c)–(r+1, c);
//! 3. shear: (r, c)–(r+1, c+1), then (r, c+1)–(r+1, c), per cell, row-major;
//! 4. bending (skip-one springs): (r, c)–(r, c+2), then (r, c)–(r+2, c).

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
    /// Every link of `grid`, in the documented order (module docs). Rest lengths are
    /// s, s·√2 and 2 s.
    pub fn build(grid: &Grid) -> Links {
        let (nx, ny) = (grid.nx, grid.ny);
        let s = grid.spacing;
        let diag = s * f32::sqrt(2.0);
        let mut l = Links::default();
        let mut push = |a: usize, b: usize, rest: f32, kind: LinkKind| {
            l.i.push(a as u32);
            l.j.push(b as u32);
            l.rest.push(rest);
            l.kind.push(kind as u8);
        };
        for r in 0..ny {
            for c in 0..nx - 1 {
                push(
                    grid.index(r, c),
                    grid.index(r, c + 1),
                    s,
                    LinkKind::Structural,
                );
            }
        }
        for r in 0..ny - 1 {
            for c in 0..nx {
                push(
                    grid.index(r, c),
                    grid.index(r + 1, c),
                    s,
                    LinkKind::Structural,
                );
            }
        }
        for r in 0..ny - 1 {
            for c in 0..nx - 1 {
                push(
                    grid.index(r, c),
                    grid.index(r + 1, c + 1),
                    diag,
                    LinkKind::Shear,
                );
                push(
                    grid.index(r, c + 1),
                    grid.index(r + 1, c),
                    diag,
                    LinkKind::Shear,
                );
            }
        }
        for r in 0..ny {
            for c in 0..nx.saturating_sub(2) {
                push(
                    grid.index(r, c),
                    grid.index(r, c + 2),
                    2.0 * s,
                    LinkKind::Bending,
                );
            }
        }
        for r in 0..ny.saturating_sub(2) {
            for c in 0..nx {
                push(
                    grid.index(r, c),
                    grid.index(r + 2, c),
                    2.0 * s,
                    LinkKind::Bending,
                );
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
