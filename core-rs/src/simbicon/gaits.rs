//! The gaits of the paper's Table 1 (Yin, Loken & van de Panne 2007), as the paper prints
//! them: per gait, one row per pair of mirrored FSM states (`k` with leg A in stance,
//! `k + N` the same with the legs swapped), each with the state's duration (or "ends at
//! swing-foot contact"), the balance-feedback gains and six target angles.
//!
//! Angles (rad) follow the paper: torso and swing hip in the world frame (0: upright, positive
//! swings the thigh forward and leans the trunk back), knees and ankles relative to their
//! parent link (a negative knee angle bends it). A walk has N = 2 rows (states 0–3); the fast
//! run N = 1 (states 0, 1, both timed); skipping N = 4 (states 0–7).

/// How a state ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Duration {
    /// After this many seconds (0: at once).
    Timed(f64),
    /// When the swing foot touches the ground ("fc" in the paper).
    FootContact,
}

/// One row of Table 1: a state and its mirror.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    pub dt: Duration,
    /// Balance feedback on the swing hip: θd = θd0 + cd·d + cv·v.
    pub cd: f64,
    pub cv: f64,
    /// Torso target, world frame.
    pub tor: f64,
    /// Swing-hip target θd0, world frame.
    pub swh: f64,
    /// Swing knee, swing ankle, stance knee, stance ankle: local targets.
    pub swk: f64,
    pub swa: f64,
    pub stk: f64,
    pub sta: f64,
}

impl Row {
    /// Sets the gain or target called `field` (`cd`, `cv`, `tor`, `swh`, `swk`, `swa`, `stk`,
    /// `sta`: the parameter names' suffixes) to `x`; false for another name.
    pub fn set(&mut self, field: &str, x: f64) -> bool {
        let slot = match field {
            "cd" => &mut self.cd,
            "cv" => &mut self.cv,
            "tor" => &mut self.tor,
            "swh" => &mut self.swh,
            "swk" => &mut self.swk,
            "swa" => &mut self.swa,
            "stk" => &mut self.stk,
            "sta" => &mut self.sta,
            _ => return false,
        };
        *slot = x;
        true
    }
}

/// A gait: its name (snake case, as the CLI and the page spell it), the paper's name for it,
/// and its rows (at most [`MAX_ROWS`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gait {
    pub name: &'static str,
    pub paper: &'static str,
    pub rows: &'static [Row],
}

/// The most rows of any gait (skipping).
pub const MAX_ROWS: usize = 4;

const fn row(dt: Duration, g: [f64; 8]) -> Row {
    Row {
        dt,
        cd: g[0],
        cv: g[1],
        tor: g[2],
        swh: g[3],
        swk: g[4],
        swa: g[5],
        stk: g[6],
        sta: g[7],
    }
}

use Duration::{FootContact as FC, Timed as T};

/// Table 1, in the paper's order: gait name, its paper name, rows of
/// `[cd, cv, tor, swh, swk, swa, stk, sta]`.
pub const GAITS: [Gait; 12] = [
    Gait {
        name: "walk",
        paper: "walk",
        rows: &[
            row(T(0.30), [0.0, 0.20, 0.0, 0.40, -1.10, 0.20, -0.05, 0.20]),
            row(FC, [2.20, 0.0, 0.0, -0.70, -0.05, 0.20, -0.10, 0.20]),
        ],
    },
    Gait {
        name: "in_place_walk",
        paper: "in-place walk",
        rows: &[
            row(T(0.30), [0.0, 0.40, 0.0, 0.62, -1.10, 0.20, -0.05, 0.20]),
            row(FC, [1.55, 0.0, 0.0, -0.10, -0.05, 0.20, -0.10, 0.20]),
        ],
    },
    Gait {
        name: "fast_walk",
        paper: "fast walk",
        rows: &[
            row(T(0.27), [0.0, 0.20, -0.1, 0.73, -1.83, 0.20, -0.05, 0.20]),
            row(FC, [2.00, 0.0, -0.1, -0.70, -0.05, 0.20, -0.10, -0.06]),
        ],
    },
    Gait {
        name: "highstep_walk",
        paper: "highstep walk",
        rows: &[
            row(T(0.30), [0.0, 0.20, 0.0, 1.00, -2.40, 0.20, -0.05, 0.20]),
            row(FC, [2.00, 0.0, 0.0, -0.70, -0.05, 0.20, -0.10, 0.20]),
        ],
    },
    Gait {
        name: "half_bent_walk",
        paper: "half bent walk",
        rows: &[
            row(T(0.23), [0.0, 0.20, -0.2, 0.62, -1.10, 0.00, -0.05, 0.00]),
            row(FC, [0.60, 0.0, -0.2, -0.10, -0.05, 0.00, -0.10, 0.00]),
        ],
    },
    Gait {
        name: "bent_walk",
        paper: "bent walk",
        rows: &[
            row(T(0.30), [0.0, 0.20, -0.6, 0.80, -1.10, 0.00, -0.05, 0.00]),
            row(FC, [0.60, 0.0, -0.6, -0.10, -0.05, 0.00, -0.10, 0.00]),
        ],
    },
    Gait {
        name: "crouch_walk",
        paper: "crouch walk",
        rows: &[
            row(T(0.30), [0.0, 0.20, -0.2, 1.10, -2.17, 0.62, -0.97, 0.44]),
            row(FC, [2.20, 0.0, -0.3, -0.70, -0.05, 0.20, -0.92, 0.44]),
        ],
    },
    Gait {
        name: "scissor_hop",
        paper: "scissor hop",
        rows: &[
            row(T(0.27), [0.0, 0.77, -0.2, 0.70, -0.58, 0.20, -0.05, 0.09]),
            row(FC, [0.11, 0.01, -1.0, -0.82, -0.27, 0.20, -0.10, 0.12]),
        ],
    },
    Gait {
        name: "backwards_walk",
        paper: "backwards walk",
        rows: &[
            row(T(0.22), [0.0, 0.28, 0.2, 0.37, -1.41, 0.00, -0.05, 0.00]),
            row(FC, [0.60, 0.0, 0.3, -0.10, -0.05, 0.00, -0.10, 0.00]),
        ],
    },
    Gait {
        name: "run",
        paper: "run",
        rows: &[
            row(T(0.21), [0.0, 0.20, 0.0, 0.80, -1.84, 0.20, -0.05, 0.27]),
            row(T(0.00), [0.0, 0.20, -0.2, 1.08, -2.18, 0.20, -0.05, 0.27]),
        ],
    },
    Gait {
        name: "fast_run",
        paper: "fast run",
        rows: &[row(
            T(0.15),
            [0.0, 0.20, -0.2, 1.08, -2.18, 0.20, -0.05, 0.27],
        )],
    },
    Gait {
        name: "skipping",
        paper: "skipping",
        rows: &[
            row(T(0.19), [0.0, 0.40, 0.0, 1.04, -1.75, 0.20, -0.19, 0.20]),
            row(T(0.12), [0.0, 0.40, 0.0, 2.25, -2.18, 0.20, -0.05, -1.60]),
            row(T(0.26), [0.0, 0.04, 0.0, 2.44, -2.09, 0.20, -0.05, 0.20]),
            row(FC, [0.18, 0.37, 0.0, -0.46, -0.05, 0.20, -0.10, 0.20]),
        ],
    },
];

/// The snake-case names of [`GAITS`], in order (the `gait` parameter's options).
pub const NAMES: [&str; 12] = [
    "walk",
    "in_place_walk",
    "fast_walk",
    "highstep_walk",
    "half_bent_walk",
    "bent_walk",
    "crouch_walk",
    "scissor_hop",
    "backwards_walk",
    "run",
    "fast_run",
    "skipping",
];

/// The gait called `name` (snake case, or the paper's spelling).
pub fn gait(name: &str) -> Option<&'static Gait> {
    GAITS.iter().find(|g| g.name == name || g.paper == name)
}
