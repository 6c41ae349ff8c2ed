//! Unit and up-axis detection: is the file in metres, centimetres, inches or CMU units, and
//! is it Y-up or Z-up?
//!
//! Up: when the rest pose (offsets only) stands, i.e. its extent along Y or Z is at least half
//! that along X, the larger of the two is up (X is never up: it is the arm span of a T-pose).
//! Otherwise (Bandai's rest pose lies along X) the motion decides: forward kinematics of up to
//! 32 frames spread over the clip, the per-frame extent of the body along Y and along Z, and
//! the larger median over frames. Root joints are left out of the extents. The height `h` in file units
//! then picks the unit whose metre value is nearest, on a log scale, to a person of 1.5 m (children and adults,
//! 1.0–1.9 m, all land on the right unit in the test corpus).

use glam::{DQuat, DVec3};

use super::Clip;

/// The vertical axis of a file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UpAxis {
    Y,
    Z,
}

impl UpAxis {
    /// Axis index: 1 for Y, 2 for Z.
    pub fn index(self) -> usize {
        match self {
            UpAxis::Y => 1,
            UpAxis::Z => 2,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            UpAxis::Y => "Y",
            UpAxis::Z => "Z",
        }
    }
}

/// Length units met in BVH files, with their size in metres.
pub const UNITS: [(&str, f64); 5] = [
    ("m", 1.0),
    ("cm", 0.01),
    ("mm", 0.001),
    ("inch", 0.0254),
    // CMU's ASF files use "length 0.45": one unit is 1/0.45 inch
    ("cmu", 0.0254 / 0.45),
];

/// What the detection found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Units {
    pub up: UpAxis,
    /// Body height: median per-frame extent along the up axis (file units).
    pub height: f64,
    /// Name of the detected unit (one of [`UNITS`]).
    pub unit: &'static str,
    /// Metres per file unit.
    pub scale: f64,
}

/// Reference body height for the unit choice (m).
const PERSON_M: f64 = 1.5;

impl Units {
    /// Detects up axis and unit from a clip (a clip without frames gives Y-up metres).
    pub fn detect(clip: &Clip) -> Units {
        let frames = clip.frames();
        if frames == 0 || clip.skeleton.is_empty() {
            return Units {
                up: UpAxis::Y,
                height: 0.0,
                unit: "m",
                scale: 1.0,
            };
        }
        let k = frames.min(32);
        let mut ext_y = Vec::with_capacity(k);
        let mut ext_z = Vec::with_capacity(k);
        for i in 0..k {
            let f = i * (frames - 1) / (k - 1).max(1);
            let w = clip.fk(f);
            let mut lo = DVec3::splat(f64::INFINITY);
            let mut hi = DVec3::splat(f64::NEG_INFINITY);
            // roots are left out: some files keep a ground-projection root at the origin
            // while the body walks away from it (Bandai's joint_Root)
            let body = w
                .position
                .iter()
                .zip(&clip.skeleton.joints)
                .filter(|(_, j)| j.parent.is_some() || clip.skeleton.len() == 1)
                .map(|(p, _)| p);
            for p in body.chain(&w.end_site) {
                lo = lo.min(*p);
                hi = hi.max(*p);
            }
            ext_y.push(hi.y - lo.y);
            ext_z.push(hi.z - lo.z);
        }
        let (my, mz) = (median(&mut ext_y), median(&mut ext_z));
        // The rest pose decides when it stands (most files: T-pose or A-pose), since the
        // motion may lie on the ground (crawl, get-up clips); it does not stand when its
        // bones lie along X (Bandai), and then the motion decides.
        let rest = rest_extent(clip);
        let (up, height) = if rest.y.max(rest.z) >= 0.5 * rest.x {
            if rest.z > rest.y {
                (UpAxis::Z, rest.z)
            } else {
                (UpAxis::Y, rest.y)
            }
        } else if mz > my {
            (UpAxis::Z, mz)
        } else {
            (UpAxis::Y, my)
        };
        Self::from_height(up, height)
    }

    /// The unit whose metre height is nearest 1.5 m on a log scale.
    pub fn from_height(up: UpAxis, height: f64) -> Units {
        let mut best = ("m", 1.0);
        let mut best_d = f64::INFINITY;
        if height.is_finite() && height > 0.0 {
            for (name, s) in UNITS {
                // distance |ln(h·s / 1.5 m)|
                let d = (height * s / PERSON_M).ln().abs();
                if d < best_d {
                    best_d = d;
                    best = (name, s);
                }
            }
        }
        Units {
            up,
            height,
            unit: best.0,
            scale: best.1,
        }
    }

    /// Turns a file-space point into metres, Y-up: scale, then for Z-up a −90° turn about X,
    /// (x, y, z) ↦ (x, z, −y).
    pub fn point(&self, p: DVec3) -> DVec3 {
        let p = p * self.scale;
        match self.up {
            UpAxis::Y => p,
            UpAxis::Z => DVec3::new(p.x, p.z, -p.y),
        }
    }

    /// The rotation that takes file axes to Y-up world axes.
    pub fn rotation(&self) -> DQuat {
        match self.up {
            UpAxis::Y => DQuat::IDENTITY,
            UpAxis::Z => DQuat::from_rotation_x(-std::f64::consts::FRAC_PI_2),
        }
    }
}

/// Extent of the rest pose (offsets only) along each axis, roots left out as in `detect`.
fn rest_extent(clip: &Clip) -> DVec3 {
    let s = &clip.skeleton;
    let w = s.fk(&s.rest_pose());
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    let body = w
        .position
        .iter()
        .zip(&s.joints)
        .filter(|(_, j)| j.parent.is_some() || s.len() == 1)
        .map(|(p, _)| p);
    for p in body.chain(&w.end_site) {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    (hi - lo).max(DVec3::ZERO)
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}
