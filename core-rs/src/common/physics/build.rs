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
use crate::common::skeleton::{Clip, Pose, Skeleton, WorldPose};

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

/// Builds the ragdoll of `clip`'s skeleton in the pose of frame `opts.frame`: the list of
/// its phases, each a function below (in this order).
///
/// Errors: no joints, more than [`MAX_JOINTS`] joints, no body left, bad options.
pub fn build(name: &str, clip: &Clip, opts: &BuildOptions) -> Result<RagdollDesc, String> {
    check_options(clip, opts)?;
    let units = Units::detect(clip);
    let pose = build_pose(clip, opts.frame)?;
    let skel = Skel::new(clip, units);
    let mut warnings = Vec::new();
    let links = rigid_links(clip, &pose, &skel, &mut warnings);
    let ends = bone_ends(&skel, &links);
    let has_body = joints_with_bodies(&skel, &links, &ends, &mut warnings);
    let (body_of_joint, order) = body_order(&has_body)?;
    let parents = body_parents(&skel, &links, &body_of_joint, &order, &mut warnings);
    let rest_w = skel.sk.fk(&rest_pose(&skel, &links, &pose));
    let (left, forward) = anatomical_axes(&skel, &rest_w);
    let human = is_human(&skel, &order);
    let shape = Shape {
        human,
        radius_scale: opts.radius_scale,
        left,
        forward,
    };
    let mut bodies = body_descs(&skel, &order, &parents, &ends, &shape);
    let total_mass = set_masses(&mut bodies, &skel, human, opts)?;
    let rest_body = rest_body_poses(&bodies, &skel, &rest_w);
    let joints = joint_descs(&bodies, &skel, &rest_w, &rest_body);
    let no_collide = no_collide_pairs(&bodies, &rest_body);
    let mut desc = RagdollDesc {
        skeleton: name.to_string(),
        bodies,
        joints,
        mass_table: mass_table(human).into(),
        warnings,
        body_of_joint,
        no_collide,
        units,
        total_mass,
    };
    place_in_pose(&mut desc, clip, &pose);
    Ok(desc)
}

/// The skeleton as the phases of [`build`] read it: its joints, their names and segments, the
/// file's units and the figure's size.
struct Skel<'a> {
    sk: &'a Skeleton,
    /// Number of joints.
    n: usize,
    names: Vec<String>,
    segs: Vec<Segment>,
    units: Units,
    /// Metres per file unit.
    s: f64,
    /// Height of the figure (m).
    height_m: f64,
    /// Height / 1.75 m: scales the segment table's radii and the default mass.
    size: f64,
}

impl<'a> Skel<'a> {
    fn new(clip: &'a Clip, units: Units) -> Skel<'a> {
        let sk = &clip.skeleton;
        let s = units.scale;
        let height_m = (units.height * s).max(1e-3);
        let names: Vec<String> = sk.joints.iter().map(|j| j.name.clone()).collect();
        let parents: Vec<Option<usize>> = sk.joints.iter().map(|j| j.parent).collect();
        let segs = classify_skeleton(&names, &parents);
        Skel {
            sk,
            n: sk.len(),
            names,
            segs,
            units,
            s,
            height_m,
            size: height_m / 1.75,
        }
    }
}

/// Which links are rigid bones, and each joint's bone vector.
struct Links {
    /// Per joint: held by a bone to its parent (roots: false).
    rigid: Vec<bool>,
    /// Per joint: its translation in its parent's frame (file units).
    bone_vec: Vec<DVec3>,
}

impl Links {
    /// A body-tree root: no parent, or a non-rigid link above.
    fn is_tree_root(&self, sk: &Skeleton, j: usize) -> bool {
        sk.joints[j].parent.is_none() || !self.rigid[j]
    }
}

/// The options, and the skeleton's size and frame count.
fn check_options(clip: &Clip, opts: &BuildOptions) -> Result<(), String> {
    let n = clip.skeleton.len();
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
    Ok(())
}

/// The pose of the build frame (clamped to the clip), which must be finite.
fn build_pose(clip: &Clip, frame: usize) -> Result<Pose, String> {
    let frame = frame.min(clip.frames() - 1);
    let pose = clip.pose(frame);
    for (j, t) in pose.translation.iter().enumerate() {
        let r = pose.rotation[j];
        if !(t.is_finite() && r.is_finite()) {
            return Err(format!(
                "frame {frame}, joint '{}': the motion data is not finite",
                clip.skeleton.joints[j].name
            ));
        }
    }
    Ok(pose)
}

/// Rigid links: a joint with position channels whose translation moves over the clip
/// (Bandai's Hips under a ground-projected joint_Root) is not held by a bone.
fn rigid_links(clip: &Clip, pose: &Pose, skel: &Skel, warnings: &mut Vec<String>) -> Links {
    let (sk, n, s) = (skel.sk, skel.n, skel.s);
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
            rigid[c] = dev * s <= 0.01 * skel.height_m;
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
    Links { rigid, bone_vec }
}

/// Shorter bones (m) count as zero-length.
const MIN_BONE: f64 = 0.005;

/// The bone ends of each joint, in its local frame (file units): rigid children and
/// end sites.
fn bone_ends(skel: &Skel, links: &Links) -> Vec<Vec<DVec3>> {
    let (sk, s) = (skel.sk, skel.s);
    let mut ends: Vec<Vec<DVec3>> = vec![Vec::new(); skel.n];
    for c in 0..skel.n {
        if let Some(p) = sk.joints[c].parent {
            if links.rigid[c] && links.bone_vec[c].length() * s >= MIN_BONE {
                ends[p].push(links.bone_vec[c]);
            }
        }
    }
    for e in &sk.end_sites {
        if e.offset.length() * s >= MIN_BONE {
            ends[e.parent].push(e.offset);
        }
    }
    ends
}

/// Which joints get a body: those with bone ends (finger, eye and end joints merge
/// into their parent's body), and a tree root without bones of its own but with bodies below
/// it (CMU Hips: a sphere).
fn joints_with_bodies(
    skel: &Skel,
    links: &Links,
    ends: &[Vec<DVec3>],
    warnings: &mut Vec<String>,
) -> Vec<bool> {
    let (sk, n, segs) = (skel.sk, skel.n, &skel.segs);
    let is_tree_root = |j: usize| links.is_tree_root(sk, j);
    let rigid = &links.rigid;
    let children: Vec<Vec<usize>> = (0..n).map(|j| sk.children(j)).collect();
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
    has_body
}

/// The bodies in joint order: body per joint, and joint per body.
fn body_order(has_body: &[bool]) -> Result<(Vec<Option<usize>>, Vec<usize>), String> {
    let mut body_of_joint: Vec<Option<usize>> = vec![None; has_body.len()];
    let mut order = Vec::new();
    for (j, &has) in has_body.iter().enumerate() {
        if has {
            body_of_joint[j] = Some(order.len());
            order.push(j);
        }
    }
    if order.is_empty() {
        return Err("no bone of the skeleton is longer than 5 mm: no ragdoll".into());
    }
    Ok((body_of_joint, order))
}

/// Each body's parent body, the nearest ancestor with a body through rigid links
/// (`None`: the root of a body tree), with a warning when there are several trees.
fn body_parents(
    skel: &Skel,
    links: &Links,
    body_of_joint: &[Option<usize>],
    order: &[usize],
    warnings: &mut Vec<String>,
) -> Vec<Option<usize>> {
    let sk = skel.sk;
    let body_parent = |j: usize| -> Option<usize> {
        let mut c = j;
        loop {
            if !links.rigid[c] {
                return None;
            }
            let p = sk.joints[c].parent?;
            if let Some(b) = body_of_joint[p] {
                return Some(b);
            }
            c = p;
        }
    };
    let parents: Vec<Option<usize>> = order.iter().map(|&j| body_parent(j)).collect();
    let roots = parents.iter().filter(|p| p.is_none()).count();
    if roots > 1 {
        warnings.push(format!(
            "{roots} separate body trees (links that are not rigid bones split the skeleton)"
        ));
    }
    parents
}

/// The rest pose (identity rotations, rigid bone vectors) the joint frames are set
/// in; a non-rigid link keeps its build-pose translation.
fn rest_pose(skel: &Skel, links: &Links, pose: &Pose) -> Pose {
    let sk = skel.sk;
    let mut rest = sk.rest_pose();
    for c in 0..skel.n {
        if sk.joints[c].parent.is_some() {
            rest.translation[c] = if links.rigid[c] {
                links.bone_vec[c]
            } else {
                pose.translation[c]
            };
        }
    }
    rest
}

/// Anatomical axes from the rest pose (world): left from the hips (or shoulders, or
/// shins) named right and left, forward = left × up (up is +Y).
fn anatomical_axes(skel: &Skel, rest_w: &WorldPose) -> (DVec3, DVec3) {
    let (segs, names) = (&skel.segs, &skel.names);
    let find_mean = |seg: &[Segment], sd: Side| -> Option<DVec3> {
        let pts: Vec<DVec3> = (0..skel.n)
            .filter(|&j| seg.contains(&segs[j]) && side(&names[j]) == sd)
            .map(|j| skel.units.point(rest_w.position[j]))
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
    (left, forward)
}

/// A human when the names give legs and a trunk or head; otherwise every body is
/// "other" for radius and mass (a root is not a pelvis in a chain of rods).
fn is_human(skel: &Skel, order: &[usize]) -> bool {
    let present = |s: Segment| order.iter().any(|&j| skel.segs[j] == s);
    present(Segment::Thigh)
        && present(Segment::Shin)
        && (present(Segment::Spine) || present(Segment::Head) || present(Segment::Pelvis))
}

/// What shapes the capsules of [`body_descs`].
struct Shape {
    /// Segment table radii for a human, "other" for every body otherwise.
    human: bool,
    radius_scale: f64,
    /// Anatomical axes (world, rest pose).
    left: DVec3,
    forward: DVec3,
}

/// Bodies: a capsule from each joint to the mean of its bone ends, its x axis the
/// hinge (flexion) axis for knees and elbows, else the lateral axis (masses come next).
fn body_descs(
    skel: &Skel,
    order: &[usize],
    parents: &[Option<usize>],
    ends: &[Vec<DVec3>],
    shape: &Shape,
) -> Vec<BodyDesc> {
    let (sk, segs, names, s) = (skel.sk, &skel.segs, &skel.names, skel.s);
    let ur = skel.units.rotation();
    let (left, forward) = (shape.left, shape.forward);
    let mut bodies = Vec::new();
    for (&j, &parent) in order.iter().zip(parents) {
        let seg = segs[j];
        let sd = side(&names[j]);
        let table = if shape.human { seg } else { Segment::Other };
        let radius = table.radius() * skel.size * shape.radius_scale;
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
        // at rest joint rotations are the identity
        let y_world = ur * y_local;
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
            parent,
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
    bodies
}

/// Masses: a human's bodies share the de Leva fractions of the total mass by
/// volume within each (segment group, side); other bodies get volume × density (or their
/// share of a given total). Then the capsules' inertias. Returns the total mass.
fn set_masses(
    bodies: &mut [BodyDesc],
    skel: &Skel,
    human: bool,
    opts: &BuildOptions,
) -> Result<f64, String> {
    let auto_mass = 70.0 * skel.size.powi(3);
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
    for b in bodies.iter_mut() {
        b.mass = b.mass.max(1e-3);
        b.inertia = capsule_inertia(b.mass, b.radius, b.half_height);
    }
    Ok(bodies.iter().map(|b| b.mass).sum())
}

/// Every body's pose (world, m) in the rest pose.
fn rest_body_poses(bodies: &[BodyDesc], skel: &Skel, rest_w: &WorldPose) -> Vec<(DVec3, DQuat)> {
    let ur = skel.units.rotation();
    bodies
        .iter()
        .map(|b| {
            let p = skel.units.point(rest_w.position[b.joint]);
            let r = ur * rest_w.rotation[b.joint];
            (p + r * b.local_centre, (r * b.local_rotation).normalize())
        })
        .collect()
}

/// Joints: one per non-root body (parents come first since joints are in file
/// order), a hinge for knees and elbows (and one-rotation joints), a ball otherwise; the
/// joint frame is the child body's rest frame, so the joint rotation is the identity at rest.
fn joint_descs(
    bodies: &[BodyDesc],
    skel: &Skel,
    rest_w: &WorldPose,
    rest_body: &[(DVec3, DQuat)],
) -> Vec<JointDesc> {
    let sk = skel.sk;
    let mut joints = Vec::new();
    for (ci, b) in bodies.iter().enumerate() {
        let Some(pi) = b.parent else { continue };
        let anchor_w = skel.units.point(rest_w.position[b.joint]);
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
    joints
}

/// The pairs that never collide (`no_collide[a * n + b]`): parent–child,
/// grandparent–grandchild, siblings, and capsules that overlap at rest.
fn no_collide_pairs(bodies: &[BodyDesc], rest_body: &[(DVec3, DQuat)]) -> Vec<bool> {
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
    no_collide
}

/// Where the masses came from ([`RagdollDesc::mass_table`]).
fn mass_table(human: bool) -> &'static str {
    if human {
        "de Leva 1996 (Zatsiorsky–Seluyanov adjusted), male fractions; unmapped bodies volume × density"
    } else {
        "volume × density (joint names do not map to a human)"
    }
}

/// The bodies' poses in the build pose.
fn place_in_pose(desc: &mut RagdollDesc, clip: &Clip, pose: &Pose) {
    let raw = desc.body_poses_raw(clip, pose);
    for (b, (p, r)) in desc.bodies.iter_mut().zip(raw) {
        b.position = p;
        b.rotation = r;
    }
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
