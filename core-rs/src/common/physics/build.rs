//! From a skeleton to a ragdoll description: which joints get a body, capsules, masses and
//! inertias, joint frames and limits, and the pairs of bodies that must not collide.
//!
//! Frames (see the crate's ARCHITECTURE notes):
//! - world: metres, Y up ([`Units`] turns the file's units and up axis into these);
//! - a body's frame has its origin at the capsule centre and +Y along the capsule; a body
//!   moves rigidly with its skeleton joint: `R_body = R_joint · B`, `p_body = p_joint + R_joint · c`
//!   (`B` and `c` fixed, in the joint's local frame);
//! - a joint frame (on each side of a ragdoll joint) is the child body's frame at the skeleton's
//!   rest pose, moved to the anchor (the child joint's position): y along the child bone, x the
//!   hinge axis (knees, elbows) or the body's lateral axis. The relative rotation
//!   `q = (R_parent·F_parent)⁻¹ (R_child·F_child)` is the identity at rest; limits bound it.

use glam::{DMat3, DQuat, DVec3};

use super::segment::{classify_skeleton, mass_fraction, mass_group, side, Segment, Side};
use crate::common::skeleton::units::Units;
use crate::common::skeleton::{Clip, Pose};

/// Most joints a skeleton may have to get a ragdoll.
pub const MAX_JOINTS: usize = 200;

/// Options of [`build`].
#[derive(Clone, Debug, PartialEq)]
pub struct BuildOptions {
    /// Multiplies every capsule radius of the segment table.
    pub radius_scale: f64,
    /// Density (kg/m³) for bodies whose mass comes from their volume.
    pub density: f64,
    /// Total body mass (kg); `None`: 70 kg × (height / 1.75 m)³.
    pub total_mass: Option<f64>,
    /// Frame of the clip that gives the build pose (clamped to the clip).
    pub frame: usize,
}

impl Default for BuildOptions {
    fn default() -> Self {
        BuildOptions {
            radius_scale: 1.0,
            density: 1000.0,
            total_mass: None,
            frame: 0,
        }
    }
}

/// Joint kind.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointKind {
    Ball,
    Hinge,
}

/// Angular limits in the joint frame (rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Limits {
    /// `|angle about x| ≤ swing[0]`, `|angle about z| ≤ swing[1]`, `twist[0] ≤ angle about y ≤ twist[1]`.
    Ball { swing: [f64; 2], twist: [f64; 2] },
    /// `lo ≤ angle about x ≤ hi`.
    Hinge([f64; 2]),
}

impl Limits {
    /// The per-axis box (x, y, z) of the angles `2·atan2(q_a, q_w)`: lower and upper bounds
    /// (a hinge's y and z are held at 0).
    pub fn boxed(&self) -> ([f64; 3], [f64; 3]) {
        match *self {
            Limits::Ball { swing, twist } => (
                [-swing[0], twist[0], -swing[1]],
                [swing[0], twist[1], swing[1]],
            ),
            Limits::Hinge([a, b]) => ([a, 0.0, 0.0], [b, 0.0, 0.0]),
        }
    }
}

/// A rigid body of the ragdoll: one capsule.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyDesc {
    /// Name of the skeleton joint that moves it.
    pub name: String,
    /// That joint's index in the skeleton.
    pub joint: usize,
    /// Parent body (`None` for a root).
    pub parent: Option<usize>,
    pub segment: Segment,
    pub side: Side,
    /// Capsule radius (m).
    pub radius: f64,
    /// Half the distance between the capsule's sphere centres (m), along body-local +Y.
    pub half_height: f64,
    /// Mass (kg).
    pub mass: f64,
    /// Principal moments of inertia about the body axes (kg·m²), (x, y, z).
    pub inertia: [f64; 3],
    /// Build-pose world position of the capsule centre (m).
    pub position: DVec3,
    /// Build-pose world rotation.
    pub rotation: DQuat,
    /// `B`: rotation from the body frame to the joint's local frame.
    pub local_rotation: DQuat,
    /// `c`: capsule centre in the joint's local frame (m).
    pub local_centre: DVec3,
    /// "table" when the mass came from the anthropometric table, "volume" otherwise.
    pub mass_source: &'static str,
}

/// A joint between two bodies.
#[derive(Clone, Debug, PartialEq)]
pub struct JointDesc {
    /// Name of the skeleton joint (the child's).
    pub name: String,
    /// Skeleton joint index (the child body's joint).
    pub joint: usize,
    pub parent: usize,
    pub child: usize,
    pub kind: JointKind,
    /// Anchor in the parent body's frame (m).
    pub anchor_parent: DVec3,
    /// Anchor in the child body's frame (m).
    pub anchor_child: DVec3,
    /// Joint frame rotation in the parent body's frame.
    pub frame_parent: DQuat,
    /// Joint frame rotation in the child body's frame.
    pub frame_child: DQuat,
    pub limits: Limits,
    pub segment: Segment,
}

/// A ragdoll built from a skeleton.
#[derive(Clone, Debug, PartialEq)]
pub struct RagdollDesc {
    /// Skeleton name (the file's, or what the caller gave).
    pub skeleton: String,
    pub bodies: Vec<BodyDesc>,
    /// One per non-root body, parents before children.
    pub joints: Vec<JointDesc>,
    /// "de Leva 1996" when the names mapped to a human, "volume × density" otherwise.
    pub mass_table: String,
    pub warnings: Vec<String>,
    /// Body per skeleton joint (`None`: merged into an ancestor's body or skipped).
    pub body_of_joint: Vec<Option<usize>>,
    /// `no_collide[a * n + b]`: bodies a and b never collide (parent–child, siblings, pairs
    /// that overlap in the rest pose).
    pub no_collide: Vec<bool>,
    /// Metres per file unit and the file's up axis.
    pub units: Units,
    /// Total mass (kg).
    pub total_mass: f64,
}

impl RagdollDesc {
    /// Number of bodies.
    pub fn len(&self) -> usize {
        self.bodies.len()
    }

    /// True without bodies (never returned by [`build`]).
    pub fn is_empty(&self) -> bool {
        self.bodies.is_empty()
    }

    /// True when bodies `a` and `b` may collide with each other.
    pub fn may_collide(&self, a: usize, b: usize) -> bool {
        let n = self.bodies.len();
        a != b && a < n && b < n && !self.no_collide[a * n + b]
    }

    /// World poses of every body for a skeleton pose (file units; the ragdoll's units
    /// turn it into metres, Y up), before any projection onto the joints.
    pub fn body_poses_raw(&self, clip: &Clip, pose: &Pose) -> Vec<(DVec3, DQuat)> {
        let w = clip.skeleton.fk(pose);
        let ur = self.units.rotation();
        self.bodies
            .iter()
            .map(|b| {
                let p = self.units.point(w.position[b.joint]);
                let r = (ur * w.rotation[b.joint]).normalize();
                (p + r * b.local_centre, (r * b.local_rotation).normalize())
            })
            .collect()
    }

    /// Relative rotation of each joint, `(R_p F_p)⁻¹ (R_c F_c)`, from body rotations.
    pub fn joint_rotations(&self, rot: &[DQuat]) -> Vec<DQuat> {
        self.joints
            .iter()
            .map(|j| {
                let a = rot[j.parent] * j.frame_parent;
                let b = rot[j.child] * j.frame_child;
                (a.inverse() * b).normalize()
            })
            .collect()
    }

    /// The body poses the ragdoll can take that are nearest the given ones: joint rotations
    /// kept (hinges projected onto their axis: swing–twist decomposition), then the bodies
    /// placed again from each root outwards so that every anchor pair coincides.
    pub fn project(&self, poses: &[(DVec3, DQuat)]) -> Vec<(DVec3, DQuat)> {
        let rot: Vec<DQuat> = poses.iter().map(|p| p.1).collect();
        let mut q = self.joint_rotations(&rot);
        for (j, qj) in self.joints.iter().zip(q.iter_mut()) {
            *qj = clamp_to_limits(*qj, &j.limits);
        }
        self.compose(poses, &q)
    }

    /// Body poses from the roots' poses and the joint rotations.
    pub fn compose(&self, roots: &[(DVec3, DQuat)], q: &[DQuat]) -> Vec<(DVec3, DQuat)> {
        let mut out: Vec<(DVec3, DQuat)> = roots.to_vec();
        for (j, qj) in self.joints.iter().zip(q) {
            let (pp, rp) = out[j.parent];
            // R_c = R_p F_p q F_c⁻¹ ; anchor: p_p + R_p a_p = p_c + R_c a_c
            let rc = (rp * j.frame_parent * *qj * j.frame_child.inverse()).normalize();
            let anchor = pp + rp * j.anchor_parent;
            out[j.child] = (anchor - rc * j.anchor_child, rc);
        }
        out
    }

    /// Lowest point of the capsules for the given body poses (m, world y).
    pub fn lowest_point(&self, poses: &[(DVec3, DQuat)]) -> f64 {
        let mut lo = f64::INFINITY;
        for (b, (p, r)) in self.bodies.iter().zip(poses) {
            let axis = *r * DVec3::Y * b.half_height;
            lo = lo.min((p.y + axis.y).min(p.y - axis.y) - b.radius);
        }
        lo
    }

    /// Per-joint angles in the joint frame, measured like rapier's impulse-joint limits:
    /// `θ_a = 2·atan2(q_a, q_w)` with `q_w ≥ 0`, for a = x, y, z.
    pub fn joint_angles(q: DQuat) -> [f64; 3] {
        let q = if q.w < 0.0 { -q } else { q };
        [
            2.0 * q.x.atan2(q.w),
            2.0 * q.y.atan2(q.w),
            2.0 * q.z.atan2(q.w),
        ]
    }

    /// How far the rotation `q` of joint `j` lies outside its limits (rad, 0 inside), with
    /// the per-axis measure of [`RagdollDesc::joint_angles`].
    pub fn limit_violation(&self, j: usize, q: DQuat) -> f64 {
        let a = Self::joint_angles(q);
        let out = |x: f64, lo: f64, hi: f64| (lo - x).max(x - hi).max(0.0);
        match self.joints[j].limits {
            Limits::Ball { swing, twist } => out(a[0], -swing[0], swing[0])
                .max(out(a[2], -swing[1], swing[1]))
                .max(out(a[1], twist[0], twist[1])),
            Limits::Hinge([lo, hi]) => out(a[0], lo, hi).max(a[1].abs()).max(a[2].abs()),
        }
    }
}

/// The rotation nearest `q` (per axis, in the measure of [`RagdollDesc::joint_angles`]) that
/// lies inside `limits`: a hinge keeps its twist about x only; then each ratio `q_a / q_w`
/// is clamped to `[tan(lo_a / 2), tan(hi_a / 2)]`.
pub fn clamp_to_limits(q: DQuat, limits: &Limits) -> DQuat {
    let q = if q.w < 0.0 { -q } else { q };
    let (lo, hi) = limits.boxed();
    let q = match limits {
        Limits::Hinge(_) => twist_about(q, DVec3::X),
        _ => q,
    };
    clamp_box(q, &lo, &hi)
}

/// The rotation of the per-axis box `[lo, hi]` nearest `q` (`q_w ≥ 0`; the measure of
/// [`RagdollDesc::joint_angles`]): each ratio `q_a / q_w` clamped to
/// `[tan(lo_a / 2), tan(hi_a / 2)]` (`libm`: WASM = native).
pub fn clamp_box(q: DQuat, lo: &[f64; 3], hi: &[f64; 3]) -> DQuat {
    let w = q.w.max(1e-9);
    let r = [q.x / w, q.y / w, q.z / w];
    let mut c = [0.0; 3];
    for a in 0..3 {
        c[a] = r[a].clamp(libm::tan(lo[a] * 0.5), libm::tan(hi[a] * 0.5));
    }
    DQuat::from_xyzw(c[0], c[1], c[2], 1.0).normalize()
}

/// The twist of `q` about `axis` (unit): swing–twist decomposition, q = swing · twist.
pub fn twist_about(q: DQuat, axis: DVec3) -> DQuat {
    let v = DVec3::new(q.x, q.y, q.z);
    let p = axis * v.dot(axis);
    let t = DQuat::from_xyzw(p.x, p.y, p.z, q.w);
    let n = t.length();
    if n < 1e-12 {
        DQuat::IDENTITY
    } else {
        t / n
    }
}

/// Solid capsule volume (m³): cylinder of length 2h plus a ball.
pub fn capsule_volume(radius: f64, half_height: f64) -> f64 {
    let pi = std::f64::consts::PI;
    pi * radius * radius * 2.0 * half_height + 4.0 / 3.0 * pi * radius.powi(3)
}

/// Principal inertia (x, y, z) of a solid capsule along y with mass `m`: the cylinder and
/// the two hemispheres (their centres of mass at 3r/8 beyond the segment ends), density
/// uniform.
pub fn capsule_inertia(m: f64, r: f64, h: f64) -> [f64; 3] {
    let pi = std::f64::consts::PI;
    let vc = pi * r * r * 2.0 * h;
    let vs = 4.0 / 3.0 * pi * r.powi(3);
    let rho = m / (vc + vs);
    let (mc, ms) = (rho * vc, rho * vs);
    let l = 2.0 * h;
    let iy = mc * r * r / 2.0 + ms * 2.0 * r * r / 5.0;
    // hemisphere about its own centre of mass: 83/320 m r²; shifted to the capsule centre
    let ih = 83.0 / 320.0 * r * r;
    let d = h + 3.0 * r / 8.0;
    let ix = mc * (3.0 * r * r + l * l) / 12.0 + ms * (ih + d * d);
    [ix, iy, ix]
}

/// Rotation taking +Y to `y` and +X to the part of `x_hint` perpendicular to `y` (or any
/// perpendicular when `x_hint` is parallel to `y`).
fn frame_from(y: DVec3, x_hint: DVec3) -> DQuat {
    let y = y.normalize();
    let mut x = x_hint - y * x_hint.dot(y);
    if x.length() < 1e-6 {
        for h in [DVec3::X, DVec3::Z, DVec3::Y] {
            x = h - y * h.dot(y);
            if x.length() > 1e-3 {
                break;
            }
        }
    }
    let x = x.normalize();
    let z = x.cross(y);
    DQuat::from_mat3(&DMat3::from_cols(x, y, z)).normalize()
}

/// Builds the ragdoll of `clip`'s skeleton in the pose of frame `opts.frame`.
///
/// Errors: no joints, more than [`MAX_JOINTS`] joints, no body left, bad options.
pub fn build(name: &str, clip: &Clip, opts: &BuildOptions) -> Result<RagdollDesc, String> {
    let sk = &clip.skeleton;
    let n = sk.len();
    if n == 0 {
        return Err("the skeleton has no joints: no ragdoll".into());
    }
    if n > MAX_JOINTS {
        return Err(format!(
            "the skeleton has {n} joints; ragdolls are built for at most {MAX_JOINTS} (refused)"
        ));
    }
    if !(opts.radius_scale.is_finite() && opts.radius_scale > 0.0 && opts.radius_scale <= 10.0) {
        return Err(format!(
            "radius scale must be in (0, 10], got {}",
            opts.radius_scale
        ));
    }
    if !(opts.density.is_finite() && opts.density > 0.0) {
        return Err(format!("density must be positive, got {}", opts.density));
    }
    if clip.frames() == 0 {
        return Err("the clip has no frames: no pose to build the ragdoll in".into());
    }
    let units = Units::detect(clip);
    let s = units.scale;
    let frame = opts.frame.min(clip.frames() - 1);
    let pose = clip.pose(frame);
    for (j, t) in pose.translation.iter().enumerate() {
        let r = pose.rotation[j];
        if !(t.is_finite() && r.is_finite()) {
            return Err(format!(
                "frame {frame}, joint '{}': the motion data is not finite",
                sk.joints[j].name
            ));
        }
    }
    let height_m = (units.height * s).max(1e-3);
    let size = height_m / 1.75;
    let mut warnings = Vec::new();
    let names: Vec<String> = sk.joints.iter().map(|j| j.name.clone()).collect();
    let parents: Vec<Option<usize>> = sk.joints.iter().map(|j| j.parent).collect();
    let segs = classify_skeleton(&names, &parents);

    // Rigid links: a joint with position channels whose translation moves over the clip
    // (Bandai's Hips under a ground-projected joint_Root) is not held by a bone.
    let frames = clip.frames();
    let mut rigid = vec![false; n];
    let mut bone_vec = vec![DVec3::ZERO; n]; // translation of joint c in its parent's frame
    for c in 0..n {
        let j = &sk.joints[c];
        if j.parent.is_none() {
            continue;
        }
        if j.has_position() {
            let t0 = clip.translation[c];
            let k = frames.min(64);
            let mut dev: f64 = 0.0;
            for i in 0..k {
                let f = i * (frames - 1) / (k - 1).max(1);
                dev = dev.max((clip.translation[f * n + c] - t0).length());
            }
            rigid[c] = dev * s <= 0.01 * height_m;
            bone_vec[c] = pose.translation[c];
            if !rigid[c] {
                warnings.push(format!(
                    "joint '{}' moves by {:.3} m relative to its parent over the clip: no bone there, it starts a separate body tree",
                    j.name,
                    dev * s
                ));
            }
        } else {
            rigid[c] = true;
            bone_vec[c] = j.offset;
        }
    }
    let children: Vec<Vec<usize>> = (0..n).map(|j| sk.children(j)).collect();
    let min_len = 0.005; // m: shorter bones count as zero-length
                         // bone ends of each joint, in its local frame (file units): rigid children and end sites
    let mut ends: Vec<Vec<DVec3>> = vec![Vec::new(); n];
    for c in 0..n {
        if let Some(p) = sk.joints[c].parent {
            if rigid[c] && bone_vec[c].length() * s >= min_len {
                ends[p].push(bone_vec[c]);
            }
        }
    }
    for e in &sk.end_sites {
        if e.offset.length() * s >= min_len {
            ends[e.parent].push(e.offset);
        }
    }
    // body-tree roots: no parent, or a non-rigid link above
    let is_tree_root = |j: usize| sk.joints[j].parent.is_none() || !rigid[j];
    // which joints get a body
    let mut has_body = vec![false; n];
    let mut merged_zero = Vec::new();
    let mut merged_finger = 0usize;
    for j in 0..n {
        if segs[j] == Segment::Finger && !is_tree_root(j) {
            merged_finger += 1;
            continue;
        }
        if !ends[j].is_empty() {
            has_body[j] = true;
        } else if !is_tree_root(j) {
            merged_zero.push(sk.joints[j].name.clone());
        }
    }
    // a tree root without bones of its own but with bodies below it gets a sphere (CMU Hips)
    for j in 0..n {
        if has_body[j] || !is_tree_root(j) || (segs[j] == Segment::Finger && !is_tree_root(j)) {
            continue;
        }
        let mut stack: Vec<usize> = children[j].iter().copied().filter(|&c| rigid[c]).collect();
        let mut found = false;
        while let Some(c) = stack.pop() {
            if has_body[c] {
                found = true;
                break;
            }
            stack.extend(children[c].iter().copied().filter(|&d| rigid[d]));
        }
        if found {
            has_body[j] = true;
        } else {
            warnings.push(format!(
                "joint '{}' has no bone of its own and no rigid bones below it: skipped",
                sk.joints[j].name
            ));
        }
    }
    if !merged_zero.is_empty() {
        warnings.push(format!(
            "{} zero-length bone(s) (shorter than 5 mm) merged into the parent body: {}",
            merged_zero.len(),
            merged_zero.join(", ")
        ));
    }
    if merged_finger > 0 {
        warnings.push(format!(
            "{merged_finger} finger/eye/end joint(s) merged into their parent body"
        ));
    }
    let mut body_of_joint: Vec<Option<usize>> = vec![None; n];
    let mut order = Vec::new();
    for j in 0..n {
        if has_body[j] {
            body_of_joint[j] = Some(order.len());
            order.push(j);
        }
    }
    if order.is_empty() {
        return Err("no bone of the skeleton is longer than 5 mm: no ragdoll".into());
    }
    // body parent: nearest ancestor with a body through rigid links
    let body_parent = |j: usize| -> Option<usize> {
        let mut c = j;
        loop {
            if !rigid[c] {
                return None;
            }
            let p = sk.joints[c].parent?;
            if let Some(b) = body_of_joint[p] {
                return Some(b);
            }
            c = p;
        }
    };
    let roots = order.iter().filter(|&&j| body_parent(j).is_none()).count();
    if roots > 1 {
        warnings.push(format!(
            "{roots} separate body trees (links that are not rigid bones split the skeleton)"
        ));
    }

    // Rest pose (identity rotations, rigid bone vectors) for the joint frames.
    let mut rest = sk.rest_pose();
    for c in 0..n {
        if sk.joints[c].parent.is_some() {
            rest.translation[c] = if rigid[c] {
                bone_vec[c]
            } else {
                pose.translation[c]
            };
        }
    }
    let rest_w = sk.fk(&rest);
    let ur = units.rotation();
    let to_world = |p: DVec3| units.point(p);
    // Anatomical axes from the rest pose (world): up from pelvis to head, left from the hips
    // (or shoulders) named right and left, forward = left × up.
    let find_mean = |seg: &[Segment], sd: Side| -> Option<DVec3> {
        let pts: Vec<DVec3> = (0..n)
            .filter(|&j| seg.contains(&segs[j]) && side(&names[j]) == sd)
            .map(|j| to_world(rest_w.position[j]))
            .collect();
        (!pts.is_empty()).then(|| pts.iter().copied().sum::<DVec3>() / pts.len() as f64)
    };
    let mut left = DVec3::X;
    for segset in [
        &[Segment::Thigh][..],
        &[Segment::UpperArm][..],
        &[Segment::Shin][..],
    ] {
        if let (Some(l), Some(r)) = (
            find_mean(segset, Side::Left),
            find_mean(segset, Side::Right),
        ) {
            let mut d = l - r;
            d.y = 0.0;
            if d.length() > 1e-6 {
                left = d.normalize();
                break;
            }
        }
    }
    let up = DVec3::Y;
    let forward = left.cross(up).normalize();

    // A human when the names give legs and a trunk or head; otherwise every body is "other"
    // for radius and mass (a root is not a pelvis in a chain of rods).
    let present = |s: Segment| order.iter().any(|&j| segs[j] == s);
    let human = present(Segment::Thigh)
        && present(Segment::Shin)
        && (present(Segment::Spine) || present(Segment::Head) || present(Segment::Pelvis));

    // Bodies: capsule from the joint to the mean of its bone ends.
    let mut bodies = Vec::new();
    for &j in &order {
        let seg = segs[j];
        let sd = side(&names[j]);
        let table = if human { seg } else { Segment::Other };
        let radius = table.radius() * size * opts.radius_scale;
        let mean_end = if ends[j].is_empty() {
            DVec3::ZERO
        } else {
            ends[j].iter().copied().sum::<DVec3>() / ends[j].len() as f64
        };
        let c_file = mean_end * 0.5;
        let c_local = c_file * s; // the joint frame is scaled to metres
        let half_height = c_local.length();
        // direction in the joint's local frame; a sphere points up
        let y_local = if half_height > 1e-9 {
            c_local / half_height
        } else {
            ur.inverse() * DVec3::Y
        };
        let y_world = ur * y_local; // at rest joint rotations are the identity
                                    // x axis: the hinge (flexion) axis for knees and elbows, else the lateral axis
        let hinge_channel = if sk.joints[j].rotation_dofs() == 1 {
            sk.joints[j]
                .channels
                .iter()
                .find(|c| c.is_rotation())
                .map(|c| {
                    ur * DVec3::from_array({
                        let mut a = [0.0; 3];
                        a[c.axis()] = 1.0;
                        a
                    })
                })
        } else {
            None
        };
        let anat = match seg {
            Segment::Shin => left,
            Segment::Forearm => y_world.cross(forward),
            _ => left,
        };
        let x_world = match hinge_channel {
            Some(a) if seg.is_hinge() || sk.joints[j].rotation_dofs() == 1 => {
                if a.dot(anat) < 0.0 {
                    -a
                } else {
                    a
                }
            }
            _ => anat,
        };
        let body_world_rest = frame_from(y_world, x_world);
        let local_rotation = (ur.inverse() * body_world_rest).normalize();
        bodies.push(BodyDesc {
            name: names[j].clone(),
            joint: j,
            parent: body_parent(j),
            segment: seg,
            side: sd,
            radius,
            half_height,
            mass: 0.0,
            inertia: [0.0; 3],
            position: DVec3::ZERO,
            rotation: DQuat::IDENTITY,
            local_rotation,
            local_centre: c_local,
            mass_source: "volume",
        });
    }

    // Masses.
    let auto_mass = 70.0 * size.powi(3);
    let total = opts.total_mass.unwrap_or(auto_mass);
    if !(total.is_finite() && total > 0.0) {
        return Err(format!("total mass must be positive, got {total}"));
    }
    let vol: Vec<f64> = bodies
        .iter()
        .map(|b| capsule_volume(b.radius, b.half_height))
        .collect();
    if human {
        let mut groups: std::collections::BTreeMap<(Segment, Side), f64> = Default::default();
        for (b, v) in bodies.iter().zip(&vol) {
            if mass_fraction(b.segment).is_some() {
                *groups.entry(group_key(b)).or_default() += v;
            }
        }
        for (b, v) in bodies.iter_mut().zip(&vol) {
            match mass_fraction(b.segment) {
                Some(f) => {
                    let g = groups[&group_key(b)];
                    b.mass = total * f * v / g;
                    b.mass_source = "table";
                }
                None => b.mass = v * opts.density,
            }
        }
    } else {
        let vt: f64 = vol.iter().sum();
        for (b, v) in bodies.iter_mut().zip(&vol) {
            b.mass = match opts.total_mass {
                Some(m) => m * v / vt,
                None => v * opts.density,
            };
        }
    }
    for b in &mut bodies {
        b.mass = b.mass.max(1e-3);
        b.inertia = capsule_inertia(b.mass, b.radius, b.half_height);
    }
    let total_mass = bodies.iter().map(|b| b.mass).sum();

    // Joints (parents come first since joints are in file order).
    let mut joints = Vec::new();
    let rest_body: Vec<(DVec3, DQuat)> = bodies
        .iter()
        .map(|b| {
            let p = to_world(rest_w.position[b.joint]);
            let r = ur * rest_w.rotation[b.joint];
            (p + r * b.local_centre, (r * b.local_rotation).normalize())
        })
        .collect();
    for (ci, b) in bodies.iter().enumerate() {
        let Some(pi) = b.parent else { continue };
        let anchor_w = to_world(rest_w.position[b.joint]);
        let (pp, pr) = rest_body[pi];
        let (cp, cr) = rest_body[ci];
        let hinge = b.segment.is_hinge()
            || (sk.joints[b.joint].rotation_dofs() == 1 && b.segment != Segment::Finger);
        let (kind, limits) = if hinge {
            (JointKind::Hinge, Limits::Hinge(b.segment.hinge_limits()))
        } else {
            let (swing, twist) = b.segment.ball_limits();
            (JointKind::Ball, Limits::Ball { swing, twist })
        };
        joints.push(JointDesc {
            name: b.name.clone(),
            joint: b.joint,
            parent: pi,
            child: ci,
            kind,
            anchor_parent: pr.inverse() * (anchor_w - pp),
            anchor_child: cr.inverse() * (anchor_w - cp),
            frame_parent: (pr.inverse() * cr).normalize(),
            frame_child: DQuat::IDENTITY,
            limits,
            segment: b.segment,
        });
    }

    // Pairs that never collide: parent–child, siblings, and overlaps at rest.
    let nb = bodies.len();
    let mut no_collide = vec![false; nb * nb];
    let mut set = |a: usize, b: usize| {
        no_collide[a * nb + b] = true;
        no_collide[b * nb + a] = true;
    };
    for (i, b) in bodies.iter().enumerate() {
        if let Some(p) = b.parent {
            set(i, p);
            if let Some(g) = bodies[p].parent {
                set(i, g);
            }
        }
        for (k, o) in bodies.iter().enumerate().skip(i + 1) {
            if b.parent.is_some() && b.parent == o.parent {
                set(i, k);
            }
            let seg = |x: usize| {
                let (p, r) = rest_body[x];
                let a = r * DVec3::Y * bodies[x].half_height;
                (p - a, p + a)
            };
            let d = segment_distance(seg(i), seg(k));
            if d < b.radius + o.radius {
                set(i, k);
            }
        }
    }

    let mut desc = RagdollDesc {
        skeleton: name.to_string(),
        bodies,
        joints,
        mass_table: if human {
            "de Leva 1996 (Zatsiorsky–Seluyanov adjusted), male fractions; unmapped bodies volume × density".into()
        } else {
            "volume × density (joint names do not map to a human)".into()
        },
        warnings,
        body_of_joint,
        no_collide,
        units,
        total_mass,
    };
    let raw = desc.body_poses_raw(clip, &pose);
    for (b, (p, r)) in desc.bodies.iter_mut().zip(raw) {
        b.position = p;
        b.rotation = r;
    }
    Ok(desc)
}

/// The (segment group, side) a body's mass is shared in: the trunk and head groups are
/// central whatever the side in a name (CMU's LHipJoint is pelvis, Mixamo's clavicles trunk).
fn group_key(b: &BodyDesc) -> (Segment, Side) {
    let g = mass_group(b.segment);
    match g {
        Segment::Pelvis | Segment::Spine | Segment::Head => (g, Side::Centre),
        _ => (g, b.side),
    }
}

/// Distance between two segments.
fn segment_distance(a: (DVec3, DVec3), b: (DVec3, DVec3)) -> f64 {
    let (p1, q1) = a;
    let (p2, q2) = b;
    let d1 = q1 - p1;
    let d2 = q2 - p2;
    let r = p1 - p2;
    let aa = d1.dot(d1);
    let ee = d2.dot(d2);
    let f = d2.dot(r);
    let (s, t);
    if aa <= 1e-12 && ee <= 1e-12 {
        return r.length();
    }
    if aa <= 1e-12 {
        s = 0.0;
        t = (f / ee).clamp(0.0, 1.0);
    } else {
        let c = d1.dot(r);
        if ee <= 1e-12 {
            t = 0.0;
            s = (-c / aa).clamp(0.0, 1.0);
        } else {
            let bb = d1.dot(d2);
            let denom = aa * ee - bb * bb;
            let mut s0 = if denom > 1e-12 {
                ((bb * f - c * ee) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t0 = (bb * s0 + f) / ee;
            if t0 < 0.0 {
                t0 = 0.0;
                s0 = (-c / aa).clamp(0.0, 1.0);
            } else if t0 > 1.0 {
                t0 = 1.0;
                s0 = ((bb - c) / aa).clamp(0.0, 1.0);
            }
            s = s0;
            t = t0;
        }
    }
    ((p1 + d1 * s) - (p2 + d2 * t)).length()
}
