//! Body segments: a classifier by joint name, and the per-segment tables (capsule radius,
//! anthropometric mass fraction).
//!
//! Mass fractions: de Leva (1996), "Adjustments to Zatsiorsky–Seluyanov's segment inertia
//! parameters", J. Biomechanics 29(9):1223–1230, Table 4 (male). Head 6.94 % (head + neck),
//! trunk 43.46 % (upper 15.96, middle 16.33, lower 11.17), upper arm 2.71, forearm 1.62,
//! hand 0.61, thigh 14.16, shank 4.33, foot 1.37 (per side). They add up to 100 %.
//! A group (segment and side) with several bodies (a CMU spine of three bones) shares its
//! fraction among them in proportion to capsule volume. Radii are this module's choice
//! (rounded adult segment half-widths for a 1.75 m person), scaled with body height.

use std::fmt;

/// What a joint moves, as far as its name tells.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Segment {
    /// Root / pelvis / hips (lower trunk).
    Pelvis,
    /// Spine, abdomen, chest, torso (middle and upper trunk).
    Spine,
    /// Clavicle / collar (part of the upper trunk).
    Clavicle,
    Neck,
    Head,
    /// Hip joint: moves the thigh.
    Thigh,
    /// Knee: moves the shank.
    Shin,
    /// Ankle: moves the foot.
    Foot,
    Toe,
    /// Shoulder joint: moves the upper arm.
    UpperArm,
    /// Elbow: moves the forearm.
    Forearm,
    /// Wrist: moves the hand.
    Hand,
    /// Fingers, thumbs, eyes, head-top helpers: merged into their parent's body.
    Finger,
    /// Unrecognised: mass from volume × density.
    Other,
}

impl Segment {
    pub const ALL: [Segment; 14] = [
        Segment::Pelvis,
        Segment::Spine,
        Segment::Clavicle,
        Segment::Neck,
        Segment::Head,
        Segment::Thigh,
        Segment::Shin,
        Segment::Foot,
        Segment::Toe,
        Segment::UpperArm,
        Segment::Forearm,
        Segment::Hand,
        Segment::Finger,
        Segment::Other,
    ];

    /// Lower-case name (JSON, PD joint groups).
    pub fn name(self) -> &'static str {
        match self {
            Segment::Pelvis => "pelvis",
            Segment::Spine => "spine",
            Segment::Clavicle => "clavicle",
            Segment::Neck => "neck",
            Segment::Head => "head",
            Segment::Thigh => "thigh",
            Segment::Shin => "shin",
            Segment::Foot => "foot",
            Segment::Toe => "toe",
            Segment::UpperArm => "upper_arm",
            Segment::Forearm => "forearm",
            Segment::Hand => "hand",
            Segment::Finger => "finger",
            Segment::Other => "other",
        }
    }

    /// Capsule radius for a 1.75 m adult (m), before the radius-scale slider.
    pub fn radius(self) -> f64 {
        match self {
            Segment::Pelvis => 0.12,
            Segment::Spine => 0.11,
            Segment::Clavicle => 0.045,
            Segment::Neck => 0.05,
            Segment::Head => 0.095,
            Segment::Thigh => 0.07,
            Segment::Shin => 0.05,
            Segment::Foot => 0.04,
            Segment::Toe => 0.03,
            Segment::UpperArm => 0.045,
            Segment::Forearm => 0.038,
            Segment::Hand => 0.035,
            Segment::Finger => 0.012,
            Segment::Other => 0.04,
        }
    }

    /// Ball joint limits at the joint that moves this segment: swing about joint-frame x and
    /// z (symmetric, rad) and twist about y (the bone) — anatomical ranges rounded from
    /// clinical range-of-motion tables, widened a little since the joint frame's neutral is
    /// the file's rest pose, not the anatomical position.
    pub fn ball_limits(self) -> ([f64; 2], [f64; 2]) {
        let d = |a: f64| a.to_radians();
        match self {
            Segment::Thigh => ([d(100.0), d(60.0)], [d(-40.0), d(40.0)]),
            Segment::UpperArm | Segment::Clavicle => ([d(110.0), d(110.0)], [d(-90.0), d(90.0)]),
            Segment::Spine | Segment::Pelvis => ([d(35.0), d(30.0)], [d(-30.0), d(30.0)]),
            Segment::Neck | Segment::Head => ([d(50.0), d(45.0)], [d(-60.0), d(60.0)]),
            Segment::Foot | Segment::Toe => ([d(60.0), d(35.0)], [d(-30.0), d(30.0)]),
            Segment::Hand | Segment::Finger => ([d(70.0), d(45.0)], [d(-60.0), d(60.0)]),
            // a knee or elbow stored with three channels still becomes a hinge (see build)
            Segment::Shin | Segment::Forearm => ([d(10.0), d(10.0)], [d(-10.0), d(10.0)]),
            Segment::Other => ([d(60.0), d(60.0)], [d(-45.0), d(45.0)]),
        }
    }

    /// Hinge limits (rad) about the anatomical flexion axis, flexion positive.
    pub fn hinge_limits(self) -> [f64; 2] {
        match self {
            Segment::Shin => [(-5.0f64).to_radians(), 150.0f64.to_radians()],
            _ => [(-5.0f64).to_radians(), 150.0f64.to_radians()],
        }
    }

    /// True for the segments that get a hinge (knees, elbows).
    pub fn is_hinge(self) -> bool {
        matches!(self, Segment::Shin | Segment::Forearm)
    }
}

impl fmt::Display for Segment {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Body side from the name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Side {
    Left,
    Right,
    Centre,
}

/// Mass fraction of a whole (segment, side) group (de Leva 1996, male; see the module docs).
/// Neck and head share the head-and-neck fraction; spine and clavicles share the upper and
/// middle trunk; toes share the foot's. `None` for fingers (merged) and unknown segments.
pub fn mass_fraction(s: Segment) -> Option<f64> {
    Some(match s {
        Segment::Pelvis => 0.1117,
        Segment::Spine | Segment::Clavicle => 0.1596 + 0.1633,
        Segment::Neck | Segment::Head => 0.0694,
        Segment::Thigh => 0.1416,
        Segment::Shin => 0.0433,
        Segment::Foot | Segment::Toe => 0.0137,
        Segment::UpperArm => 0.0271,
        Segment::Forearm => 0.0162,
        Segment::Hand => 0.0061,
        Segment::Finger | Segment::Other => return None,
    })
}

/// The group a segment's mass is shared in (segments that share one fraction map to one).
pub fn mass_group(s: Segment) -> Segment {
    match s {
        Segment::Clavicle => Segment::Spine,
        Segment::Neck => Segment::Head,
        Segment::Toe => Segment::Foot,
        other => other,
    }
}

/// The name without a namespace (`mixamorig:LeftArm` → `LeftArm`).
fn bare(name: &str) -> &str {
    name.rsplit(':').next().unwrap_or(name)
}

/// Side of a joint from its name: `Left…`, `left_…`, `l…` before a capital (`lHip`,
/// `LHipJoint`), `….L` / `…_L` / `…_l`, and the same for right.
pub fn side(name: &str) -> Side {
    let b = bare(name);
    let low = b.to_ascii_lowercase();
    if low.contains("left") {
        return Side::Left;
    }
    if low.contains("right") {
        return Side::Right;
    }
    let bytes = b.as_bytes();
    if bytes.len() >= 2 && bytes[1].is_ascii_uppercase() {
        match bytes[0] {
            b'l' | b'L' => return Side::Left,
            b'r' | b'R' => return Side::Right,
            _ => {}
        }
    }
    for suffix in [".l", "_l", "-l"] {
        if low.ends_with(suffix) {
            return Side::Left;
        }
    }
    for suffix in [".r", "_r", "-r"] {
        if low.ends_with(suffix) {
            return Side::Right;
        }
    }
    Side::Centre
}

/// The segment a joint moves, from its name alone (`is_root`: the joint has no parent).
/// Case-insensitive; namespaces dropped. Conventions differ between exporters ("Shoulder" is
/// the upper-arm joint in DeepMimic and CMU/3ds Max, the clavicle in Mixamo):
/// [`classify_skeleton`] resolves that from the children.
pub fn classify(name: &str, is_root: bool) -> Segment {
    let low = bare(name).to_ascii_lowercase();
    let has = |s: &str| low.contains(s);
    if [
        "thumb", "index", "middle", "ring", "pinky", "finger", "handend", "hand_end", "eye",
        "headtop", "head_end", "headend", "site",
    ]
    .iter()
    .any(|s| has(s))
    {
        return Segment::Finger;
    }
    if has("toe") {
        return Segment::Toe;
    }
    if has("forearm") || has("lowarm") || has("lowerarm") || has("elbow") {
        return Segment::Forearm;
    }
    if has("hand") || has("wrist") {
        return Segment::Hand;
    }
    if has("collar") || has("clavicle") {
        return Segment::Clavicle;
    }
    if has("uparm") || has("upperarm") || has("upper_arm") || has("shoulder") || has("arm") {
        return Segment::UpperArm;
    }
    if has("hips") || has("pelvis") || has("hipjoint") || has("root") {
        return Segment::Pelvis;
    }
    if has("upleg") || has("upperleg") || has("thigh") || has("hip") {
        return Segment::Thigh;
    }
    if has("knee") || has("shin") || has("lowerleg") || has("lowleg") || has("calf") || has("leg") {
        return Segment::Shin;
    }
    if has("ankle") || has("foot") {
        return Segment::Foot;
    }
    if has("neck") {
        return Segment::Neck;
    }
    if has("head") || has("face") || has("skull") {
        return Segment::Head;
    }
    if has("spine")
        || has("back")
        || has("chest")
        || has("torso")
        || has("abdomen")
        || has("thorax")
        || low == "ab"
        || has("waist")
    {
        return Segment::Spine;
    }
    if is_root {
        return Segment::Pelvis;
    }
    Segment::Other
}

/// Segments of every joint of a skeleton (names and parents): [`classify`], then a
/// "shoulder" whose child is an upper arm is a clavicle (Mixamo's LeftShoulder → LeftArm).
pub fn classify_skeleton(names: &[String], parents: &[Option<usize>]) -> Vec<Segment> {
    let mut seg: Vec<Segment> = names
        .iter()
        .zip(parents)
        .map(|(n, p)| classify(n, p.is_none()))
        .collect();
    let raw = seg.clone();
    for (c, p) in parents.iter().enumerate() {
        if let Some(p) = *p {
            if raw[p] == Segment::UpperArm && raw[c] == Segment::UpperArm {
                seg[p] = Segment::Clavicle;
            }
        }
    }
    seg
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_from_the_corpus() {
        let c = |n: &str| classify(n, false);
        assert_eq!(c("right_knee"), Segment::Shin);
        assert_eq!(c("LeftUpLeg"), Segment::Thigh);
        assert_eq!(c("mixamorig:LeftForeArm"), Segment::Forearm);
        assert_eq!(c("lHip"), Segment::Thigh);
        assert_eq!(c("LHipJoint"), Segment::Pelvis);
        assert_eq!(c("thigh.L"), Segment::Thigh);
        assert_eq!(c("LeftHandIndex1"), Segment::Finger);
        assert_eq!(c("Chest2"), Segment::Spine);
        assert_eq!(c("LowerLeg_L"), Segment::Shin);
        assert_eq!(side("lHip"), Side::Left);
        assert_eq!(side("UpperArm_R"), Side::Right);
        assert_eq!(side("thigh.L"), Side::Left);
        assert_eq!(side("Hips"), Side::Centre);
        let total: f64 = [Segment::Pelvis, Segment::Spine, Segment::Head]
            .iter()
            .map(|s| mass_fraction(*s).unwrap())
            .sum::<f64>()
            + 2.0
                * [
                    Segment::Thigh,
                    Segment::Shin,
                    Segment::Foot,
                    Segment::UpperArm,
                    Segment::Forearm,
                    Segment::Hand,
                ]
                .iter()
                .map(|s| mass_fraction(*s).unwrap())
                .sum::<f64>();
        assert!((total - 1.0).abs() < 1e-9, "{total}");
        let names: Vec<String> = ["Hips", "LeftShoulder", "LeftArm"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let seg = classify_skeleton(&names, &[None, Some(0), Some(1)]);
        assert_eq!(seg[1], Segment::Clavicle);
        assert_eq!(seg[2], Segment::UpperArm);
    }
}
