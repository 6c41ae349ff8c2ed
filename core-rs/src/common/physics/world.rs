//! The rapier3d world that simulates ragdolls: ground, balls, obstacles, two joint
//! formulations, hand-over from the mocap ("go limp"), joint drift, state hash, and the joint
//! read-outs, torques and motors the PD controllers use.
//!
//! Formulations (slide 23):
//! - [`Formulation::Impulse`]: every body is a free rigid body (maximal coordinates) and the
//!   joints are constraints solved for their impulses each step — the Lagrange-multiplier
//!   family (Baraff 1996). The joints can drift apart; the drift is measured.
//! - [`Formulation::Multibody`]: each body tree is one multibody in reduced coordinates (joint
//!   angles), Featherstone's articulated-body formulation; the joints cannot separate.
//!
//! Ball-joint limits. The limit region is the per-axis box `lo_a ≤ θ_a ≤ hi_a` with
//! `θ_a = 2·atan2(q_a, q_w)` in the joint frame ([`RagdollDesc::limit_violation`]).
//! - Impulse formulation: rapier's own per-axis angular limits on the joint, plus the limit
//!   rows below on a limit-only joint. rapier's limits measure that `θ_a` (every substep) but
//!   push along the fixed joint-frame axis `a` and hold only the velocity along it, while
//!   `θ̇_a` also takes the other axes' angular velocities (the coupling terms of the gradient
//!   below): a joint held at one limit can slide past another, and after a hard landing a
//!   foot folded under the shin rests far past its box. The rows push along the true
//!   gradient and pull a joint deep past its box back; rapier's limits stay for the impact
//!   (they are measured every substep, the rows once per step). Alone, the rows let more
//!   joints through than rapier's limits do; together, fewer joints end more than 0.05 rad
//!   past after 3 s than with rapier's limits alone (`tests/ragdoll.rs`: 12 against 18 of the
//!   library's and corpus' 668 joints, and 40–85 % fewer in each of five perturbed scenes:
//!   drops of 0.3 and 0.6 m, 6 and 12 iterations, friction 0.5).
//! - Multibody formulation: rapier limits a multibody ball joint on its integrated angular
//!   coordinates, which are not these angles at all, so its links carry no rapier limits;
//!   instead each ball joint has a limit-only impulse joint between the two links whose frame
//!   is re-linearised before a step at the current rotation, one row per limit: a limit
//!   within reach (0.05 rad plus the angle turned in one step) gets a row along the exact
//!   gradient of its `θ_a`, bounded by the linearised distance to it (rapier switches it on in
//!   the substep the limit is crossed); a joint more than 0.2 rad past gets one row back along
//!   the shortest rotation to the nearest rotation of the box, at most 0.02 rad per step (the
//!   whole way at once made pinned feet jitter against the ground).
//!
//! Hinges keep rapier's own limit, exact for one degree of freedom.
//!
//! After each step, joints still past their limits are projected back inside
//! (`RagdollWorld::project_limits`; multibody ball joints only outside impacts): the
//! velocity-level rows cannot free a joint jammed by ground contact and friction.

use glam::{DQuat, DVec3, Quat, Vec3};
use rapier3d::prelude::*;

use super::build::{clamp_box, JointDesc, JointKind, Limits, RagdollDesc};
use crate::common::hash::Fnv64;

/// Joint formulation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Formulation {
    /// Maximal coordinates, constraint impulses (rapier `ImpulseJointSet`).
    Impulse,
    /// Reduced coordinates (rapier `MultibodyJointSet`).
    Multibody,
}

impl Formulation {
    pub fn name(self) -> &'static str {
        match self {
            Formulation::Impulse => "impulse",
            Formulation::Multibody => "multibody",
        }
    }

    pub fn parse(s: &str) -> Result<Formulation, String> {
        match s {
            "impulse" => Ok(Formulation::Impulse),
            "multibody" => Ok(Formulation::Multibody),
            other => Err(format!(
                "unknown formulation '{other}' (expected impulse or multibody)"
            )),
        }
    }
}

/// Parameters of a world (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldParams {
    /// Gravity (m/s², downwards).
    pub gravity: f64,
    /// Friction coefficient of every collider.
    pub friction: f64,
    /// Restitution of every collider.
    pub restitution: f64,
    /// Solver iterations per step.
    pub iterations: usize,
    /// Time step (s).
    pub dt: f64,
    /// Angular damping of ragdoll bodies (1/s): passive joint friction.
    pub damping: f64,
    pub formulation: Formulation,
}

impl Default for WorldParams {
    fn default() -> Self {
        WorldParams {
            gravity: 9.81,
            friction: 0.8,
            restitution: 0.0,
            iterations: 8,
            dt: 1.0 / 60.0,
            damping: 0.5,
            formulation: Formulation::Impulse,
        }
    }
}

/// Ranges accepted by [`WorldParams::check`] (min, max), also used to clamp URL parameters.
pub const GRAVITY_RANGE: (f64, f64) = (0.0, 30.0);
pub const FRICTION_RANGE: (f64, f64) = (0.0, 2.0);
pub const RESTITUTION_RANGE: (f64, f64) = (0.0, 1.0);
pub const ITERATIONS_RANGE: (usize, usize) = (1, 64);
pub const DT_RANGE: (f64, f64) = (1e-4, 0.05);
pub const DAMPING_RANGE: (f64, f64) = (0.0, 20.0);

impl WorldParams {
    /// Checks every field against its range.
    pub fn check(&self) -> Result<(), String> {
        let f = |name: &str, v: f64, r: (f64, f64)| {
            if v.is_finite() && v >= r.0 && v <= r.1 {
                Ok(())
            } else {
                Err(format!("{name} must be in [{}, {}], got {v}", r.0, r.1))
            }
        };
        f("gravity", self.gravity, GRAVITY_RANGE)?;
        f("friction", self.friction, FRICTION_RANGE)?;
        f("restitution", self.restitution, RESTITUTION_RANGE)?;
        f("dt", self.dt, DT_RANGE)?;
        f("damping", self.damping, DAMPING_RANGE)?;
        if self.iterations < ITERATIONS_RANGE.0 || self.iterations > ITERATIONS_RANGE.1 {
            return Err(format!(
                "iterations must be in [{}, {}], got {}",
                ITERATIONS_RANGE.0, ITERATIONS_RANGE.1, self.iterations
            ));
        }
        Ok(())
    }
}

/// A body's pose (world, m) and velocities (linear of the centre of mass, angular; world).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyState {
    pub position: DVec3,
    pub rotation: DQuat,
    pub linvel: DVec3,
    pub angvel: DVec3,
}

#[derive(Clone, Copy, Debug)]
enum JointHandle {
    Impulse(ImpulseJointHandle),
    Multibody(MultibodyJointHandle),
    /// rapier refused the multibody link (never expected for a tree).
    None,
}

struct Instance {
    desc: RagdollDesc,
    bodies: Vec<RigidBodyHandle>,
    joints: Vec<JointHandle>,
    /// Per joint: the limit-only impulse joint of a ball joint (`None` for hinges).
    limits: Vec<Option<LimitJoint>>,
    /// Per joint: the bodies its child carries (the child and its descendants).
    subtree: Vec<Vec<usize>>,
    /// Whether its joints are multibody joints (its formulation when it was added).
    multibody: bool,
}

/// The limit-only joint of a ball joint (see the module docs and [`limit_rows`]).
#[derive(Clone, Copy, Debug)]
struct LimitJoint {
    handle: ImpulseJointHandle,
    /// Rotation the rows were linearised at, and which limits they hold (bit 2a: lower limit
    /// of axis a, bit 2a + 1: upper); `None`: no rows.
    at: Option<(DQuat, u8)>,
}

/// Joint rotations within this angle (rad) of a limit, plus the angle the joint turns in one
/// step, get a limit row.
const LIMIT_REACH: f64 = 0.05;
/// A joint's limit rows are linearised again when its rotation has moved this far (rad).
const LIMIT_RELINEARISE: f64 = 0.05;

/// One limit row: unit direction (joint frame of the parent, right-perturbation coordinates of
/// the linearisation point), bound along it (rad; negative: violated by that much), and its
/// bit in [`LimitJoint::at`].
#[derive(Clone, Copy, Debug, PartialEq)]
struct LimitRow {
    dir: DVec3,
    bound: f64,
    bit: u8,
}

/// The limit rows of a ball joint at rotation `q` (joint frame, `q_w ≥ 0`): every limit `a`
/// within `reach` of `q`. With `θ_a = 2·atan2(q_a, q_w)` and `q(δ) = q·exp(δ)`, the gradient
/// is `∂θ_a/∂δ = g_a / (q_a² + q_w²)`, where (cyclic in x, y, z)
/// `g_x = (w² + x², xy − wz, xz + wy)`, so the limit `θ_a ≤ hi_a` reads, to first order,
/// `ĝ·δ ≤ (hi_a − θ_a) / |∇θ_a|` (and `lo_a` the same with `−ĝ`). Sorted most violated first.
/// Pure arithmetic, `f64::sqrt` and `libm::atan2`: WASM and native agree bit for bit.
fn limit_rows(
    q: DQuat,
    lo: &[f64; 3],
    hi: &[f64; 3],
    reach: f64,
    deep_step: f64,
) -> ([LimitRow; 3], usize) {
    let (x, y, z, w) = (q.x, q.y, q.z, q.w);
    let c = [x, y, z];
    let g = [
        DVec3::new(w * w + x * x, x * y - w * z, x * z + w * y),
        DVec3::new(x * y + w * z, w * w + y * y, y * z - w * x),
        DVec3::new(x * z - w * y, y * z + w * x, w * w + z * z),
    ];
    let mut rows = [LimitRow {
        dir: DVec3::ZERO,
        bound: 0.0,
        bit: 0,
    }; 3];
    let mut n = 0;
    for a in 0..3 {
        let den = c[a] * c[a] + w * w;
        if den < 1e-12 {
            continue; // a half-turn about an axis orthogonal to a: θ_a is not defined
        }
        let theta = 2.0 * libm::atan2(c[a], w);
        let grad = g[a] / den;
        let norm = grad.length();
        if norm < 1e-9 {
            continue;
        }
        // at most one side of an axis is in reach (ranges are wider than twice the reach)
        let (bound, dir, bit) = if hi[a] - theta < reach {
            ((hi[a] - theta) / norm, grad / norm, 2 * a as u8 + 1)
        } else if theta - lo[a] < reach {
            ((theta - lo[a]) / norm, -grad / norm, 2 * a as u8)
        } else {
            continue;
        };
        rows[n] = LimitRow { dir, bound, bit };
        n += 1;
    }
    rows[..n].sort_by(|a, b| a.bound.total_cmp(&b.bound));
    if n > 0 && rows[0].bound < -DEEP {
        // deep past a limit: one row back along the shortest rotation to the nearest allowed
        // rotation of the box (the per-axis gradients are a poor guide that far out)
        if let Some((axis, angle)) = axis_angle(q.inverse() * clamp_box(q, lo, hi)) {
            // at most `deep_step` per step: a jammed joint (a foot pinned under the body) is
            // freed gently instead of being kicked against the ground every step
            rows[0] = LimitRow {
                dir: -axis,
                bound: -angle.min(deep_step),
                bit: DEEP_BIT,
            };
            return (rows, 1);
        }
    }
    (rows, n)
}

/// Impulse joints past their limits by more than this (rad, [`RagdollDesc::limit_violation`])
/// are projected back after the step ([`RagdollWorld::project_limits`]). A hinge carries a
/// small solver error on its locked axes under load (the per-axis measure magnifies it near
/// full flexion, by 1/cos(θ/2)): projecting it every step at 0.01 rad fought the contacts and
/// kept landed ragdolls rocking (jump.bvh still moving at 0.8 m/s after 3 s); at 0.025 they
/// settle as often as they do without projection.
const PROJECT_TOL: f64 = 0.025;
/// How far the projection turns a joint in one step at most (rad): a jammed foot must be
/// turned out in one go (0.05 and 0.1 rad per step left the solver pushing it back).
const PROJECT_STEP: f64 = 1.0;

/// Multibody joints are projected only while every body of their ragdoll turns slower than
/// this (rad/s): a joint turned in the middle of an impact keeps its velocity and comes back
/// out faster. Projected through impacts, the corpus' thin test rod (twist inertia 1/1000 of
/// its swing inertia) went non-finite and a 23-joint spine chain dropped from 0.6 m ran away
/// at 4000 m/s; with this guard, no ragdoll passed 20 m/s over ten perturbed settle scenes
/// (docs/benchmarks.md, "Ragdoll: multibody joint-limit projection").
const MB_REST_SPIN: f64 = 10.0;

/// Violations deeper than this (rad, along the gradient) pull back along the shortest rotation.
const DEEP: f64 = 0.2;
/// The [`LimitRow::bit`] of that row.
const DEEP_BIT: u8 = 6;
/// How far that row turns a joint back in one step at most (rad): the whole way at once made
/// feet pinned under the body jitter against the ground.
const DEEP_STEP: f64 = 0.02;

/// The frame of a joint's limit rows: an orthonormal frame `R` whose columns `e_k` follow the
/// row directions (Gram–Schmidt in row order), then turned by `E` so that each row's bound
/// becomes the constant limit 0 of its axis (`[-2, 0]`, or `[0, 2]` for a row that ends up as
/// a lower limit): rapier takes the sine and cosine of a limit range's centre with the
/// platform's maths, so the ranges stay the same few constants and WASM keeps native's bits.
/// With `ĝ_k = Σ_{j≤k} L_kj e_j`, the rows `ĝ_k·δ ≤ b_k` meet where `L d = b` (forward
/// substitution): `E` has per-axis angles `d`, so the frame's per-axis limits share their
/// corner with the rows' (exact for one row, first order at a corner). A row within ~20° of
/// the span of earlier ones is left to them: its corner would lie far away. Returns `R`, `E`,
/// the limits and how many axes carry one.
fn limit_frame(rows: &[LimitRow]) -> (DQuat, DQuat, [[f32; 2]; 3], usize) {
    let mut cols: [DVec3; 3] = [DVec3::ZERO; 3];
    let mut d = [0.0f64; 3];
    let mut k = 0;
    for r in rows {
        let mut v = r.dir;
        let mut rhs = r.bound;
        for j in 0..k {
            let l = r.dir.dot(cols[j]);
            v -= cols[j] * l;
            rhs -= l * d[j];
        }
        let l = v.length();
        if l < 0.35 {
            continue;
        }
        cols[k] = v / l;
        d[k] = (rhs / l).clamp(-1.5, 1.5);
        k += 1;
    }
    let mut lims = [[-2.0f32, 0.0]; 3];
    if k == 0 {
        return (DQuat::IDENTITY, DQuat::IDENTITY, lims, 0);
    }
    if k == 1 {
        let a = cols[0];
        let h = if a.x.abs() < 0.6 { DVec3::X } else { DVec3::Y };
        let b = h - a * h.dot(a);
        cols[1] = b / b.length();
    }
    let third = cols[0].cross(cols[1]);
    if k == 3 && third.dot(cols[2]) < 0.0 {
        // a right-handed frame has −e_3 as its third axis: the row becomes a lower limit
        lims[2] = [0.0, 2.0];
        d[2] = -d[2];
    }
    cols[2] = third;
    let r = DQuat::from_mat3(&glam::DMat3::from_cols(cols[0], cols[1], cols[2])).normalize();
    let t = |x: f64| libm::tan(0.5 * x);
    let e = DQuat::from_xyzw(t(d[0]), t(d[1]), t(d[2]), 1.0).normalize();
    (r, e, lims, k)
}

/// Collision filter: bodies of one ragdoll listed in its `no_collide` never touch.
struct Filter {
    /// no_collide tables per ragdoll (copied from the descriptions).
    tables: Vec<(usize, Vec<bool>)>,
}

const RAGDOLL_FLAG: u128 = 1 << 127;

fn tag(ragdoll: usize, body: usize) -> u128 {
    RAGDOLL_FLAG | ((ragdoll as u128) << 32) | body as u128
}

fn untag(d: u128) -> Option<(usize, usize)> {
    (d & RAGDOLL_FLAG != 0).then_some((
        ((d >> 32) & 0xffff_ffff) as usize,
        (d & 0xffff_ffff) as usize,
    ))
}

impl PhysicsHooks for Filter {
    fn filter_contact_pair(&self, ctx: &PairFilterContext) -> Option<SolverFlags> {
        let a = untag(ctx.colliders[ctx.collider1].user_data);
        let b = untag(ctx.colliders[ctx.collider2].user_data);
        if let (Some((ra, ba)), Some((rb, bb))) = (a, b) {
            if ra == rb {
                let (n, t) = &self.tables[ra];
                if t[ba * n + bb] {
                    return None;
                }
            }
        }
        Some(SolverFlags::COMPUTE_RIGID_IMPULSES)
    }
}

/// What a picking ray hit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Hit {
    /// Ragdoll `ragdoll`, body `body`.
    Body { ragdoll: usize, body: usize },
    /// The ground, a ball or an obstacle.
    Scenery,
}

/// A world of ragdolls on a ground plane (y = 0), with balls and obstacles.
pub struct RagdollWorld {
    params: WorldParams,
    world: PhysicsWorld,
    filter: Filter,
    ragdolls: Vec<Instance>,
    balls: Vec<RigidBodyHandle>,
    obstacles: Vec<RigidBodyHandle>,
    steps: u64,
    /// Buffer of [`RagdollWorld::multibody_damping`]: link, damping torque, the link's own torque.
    damping: Vec<(RigidBodyHandle, Vec3, Vec3)>,
}

fn v3(v: DVec3) -> Vec3 {
    Vec3::new(v.x as f32, v.y as f32, v.z as f32)
}

fn q4(q: DQuat) -> Quat {
    Quat::from_xyzw(q.x as f32, q.y as f32, q.z as f32, q.w as f32).normalize()
}

fn dv(v: Vec3) -> DVec3 {
    DVec3::new(v.x as f64, v.y as f64, v.z as f64)
}

fn dq(q: Quat) -> DQuat {
    DQuat::from_xyzw(q.x as f64, q.y as f64, q.z as f64, q.w as f64)
}

/// The joint frames of `jd` in the world (parent's, child's) and the joint rotation between
/// them, `q = fp⁻¹ fc` with `q_w ≥ 0`.
fn joint_frames(bp: &RigidBody, bc: &RigidBody, jd: &JointDesc) -> (DQuat, DQuat, DQuat) {
    let fp = dq(*bp.rotation()) * jd.frame_parent;
    let fc = dq(*bc.rotation()) * jd.frame_child;
    let q = (fp.inverse() * fc).normalize();
    (fp, fc, if q.w < 0.0 { -q } else { q })
}

/// Unit axis and angle (rad, in [0, π]) of the shortest rotation `q` or `−q` stands for;
/// `None` for (nearly) no rotation. `libm`, as all maths here: WASM = native.
fn axis_angle(q: DQuat) -> Option<(DVec3, f64)> {
    let q = if q.w < 0.0 { -q } else { q };
    let v = DVec3::new(q.x, q.y, q.z);
    let sn = v.length();
    (sn >= 1e-12).then(|| (v / sn, 2.0 * libm::atan2(sn, q.w)))
}

/// Turns a multibody ball joint by `d` (joint frame of the parent, on the left of its
/// rotation, which is how rapier keeps it): its coordinates move by d's rotation vector.
fn turn_ball(joint: &mut MultibodyJoint, d: DQuat) {
    if let Some((axis, angle)) = axis_angle(d.normalize()) {
        let s = axis * angle;
        joint.apply_displacement(&[s.x as f32, s.y as f32, s.z as f32]);
    }
}

fn pose(p: DVec3, q: DQuat) -> Pose {
    Pose::from_parts(v3(p), q4(q))
}

impl RagdollWorld {
    /// An empty world with a ground plane.
    pub fn new(params: WorldParams) -> Result<RagdollWorld, String> {
        params.check()?;
        let mut world = PhysicsWorld::new();
        world.gravity = Vec3::new(0.0, -(params.gravity as f32), 0.0);
        world.integration_parameters.dt = params.dt as f32;
        world.integration_parameters.num_solver_iterations = params.iterations;
        let ground =
            world.insert_body(RigidBodyBuilder::fixed().translation(Vec3::new(0.0, -0.5, 0.0)));
        world.insert_collider(
            ColliderBuilder::cuboid(200.0, 0.5, 200.0)
                .friction(params.friction as f32)
                .restitution(params.restitution as f32)
                .build(),
            Some(ground),
        );
        Ok(RagdollWorld {
            params,
            world,
            filter: Filter { tables: Vec::new() },
            ragdolls: Vec::new(),
            balls: Vec::new(),
            obstacles: Vec::new(),
            steps: 0,
            damping: Vec::new(),
        })
    }

    pub fn params(&self) -> WorldParams {
        self.params
    }

    /// Changes gravity, friction, restitution, iterations, dt and damping at once (the
    /// formulation of existing ragdolls stays; it applies to ragdolls added later).
    pub fn set_params(&mut self, p: WorldParams) -> Result<(), String> {
        p.check()?;
        self.params = p;
        self.world.gravity = Vec3::new(0.0, -(p.gravity as f32), 0.0);
        self.world.integration_parameters.dt = p.dt as f32;
        self.world.integration_parameters.num_solver_iterations = p.iterations;
        for (_, c) in self.world.colliders.iter_mut() {
            c.set_friction(p.friction as f32);
            c.set_restitution(p.restitution as f32);
        }
        for inst in &self.ragdolls {
            for &h in &inst.bodies {
                self.world.bodies[h].set_angular_damping(p.damping as f32);
            }
        }
        Ok(())
    }

    /// Number of ragdolls.
    pub fn ragdoll_count(&self) -> usize {
        self.ragdolls.len()
    }

    /// The description of ragdoll `r`.
    pub fn desc(&self, r: usize) -> &RagdollDesc {
        &self.ragdolls[r].desc
    }

    /// Total number of ragdoll bodies.
    pub fn body_count(&self) -> usize {
        self.ragdolls.iter().map(|i| i.bodies.len()).sum()
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Simulated time (s) at the current dt.
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.params.dt
    }

    /// Adds a ragdoll in the given body poses (world, m) and velocities, with the world's
    /// formulation; returns its index. The poses are used as given: pass them through
    /// [`RagdollDesc::project`] first when they come from a mocap pose.
    pub fn add_ragdoll(
        &mut self,
        desc: &RagdollDesc,
        poses: &[(DVec3, DQuat)],
        vels: Option<&[(DVec3, DVec3)]>,
    ) -> Result<usize, String> {
        if poses.len() != desc.len() {
            return Err(format!("{} poses for {} bodies", poses.len(), desc.len()));
        }
        let r = self.ragdolls.len();
        let mut bodies = Vec::with_capacity(desc.len());
        for (i, b) in desc.bodies.iter().enumerate() {
            let (p, q) = poses[i];
            let rb = RigidBodyBuilder::dynamic()
                .pose(pose(p, q))
                .angular_damping(self.params.damping as f32)
                .can_sleep(false)
                .build();
            let h = self.world.insert_body(rb);
            let mp = MassProperties::new(
                Vec3::ZERO,
                b.mass as f32,
                Vec3::new(
                    b.inertia[0] as f32,
                    b.inertia[1] as f32,
                    b.inertia[2] as f32,
                ),
            );
            let col = ColliderBuilder::capsule_y(b.half_height as f32, b.radius as f32)
                .mass_properties(mp)
                .friction(self.params.friction as f32)
                .restitution(self.params.restitution as f32)
                .user_data(tag(r, i))
                .active_hooks(ActiveHooks::FILTER_CONTACT_PAIRS)
                .build();
            self.world.insert_collider(col, Some(h));
            bodies.push(h);
        }
        let mut joints = Vec::with_capacity(desc.joints.len());
        let mut limits = Vec::with_capacity(desc.joints.len());
        for j in &desc.joints {
            let mask = match j.kind {
                JointKind::Ball => JointAxesMask::LOCKED_SPHERICAL_AXES,
                JointKind::Hinge => JointAxesMask::LOCKED_REVOLUTE_AXES,
            };
            let mut g = GenericJointBuilder::new(mask)
                .local_frame1(pose(j.anchor_parent, j.frame_parent))
                .local_frame2(pose(j.anchor_child, j.frame_child))
                .contacts_enabled(false);
            if let Limits::Hinge([lo, hi]) = j.limits {
                g = g.limits(JointAxis::AngX, [lo as f32, hi as f32]);
            }
            // impulse ball joints also keep rapier's per-axis limits (see the module docs)
            if let (Limits::Ball { .. }, Formulation::Impulse) = (j.limits, self.params.formulation)
            {
                let (lo, hi) = j.limits.boxed();
                g = g
                    .limits(JointAxis::AngX, [lo[0] as f32, hi[0] as f32])
                    .limits(JointAxis::AngZ, [lo[2] as f32, hi[2] as f32])
                    .limits(JointAxis::AngY, [lo[1] as f32, hi[1] as f32]);
            }
            let g = g.build();
            let (b1, b2) = (bodies[j.parent], bodies[j.child]);
            // both formulations: a limit-only joint for the geometric limit rows (impulse
            // ball joints keep rapier's per-axis limits as well, see the module docs)
            limits.push(match j.limits {
                Limits::Ball { .. } => {
                    let lj = GenericJointBuilder::new(JointAxesMask::empty())
                        .local_frame1(pose(j.anchor_parent, j.frame_parent))
                        .local_frame2(pose(j.anchor_child, j.frame_child))
                        .contacts_enabled(false)
                        .build();
                    Some(LimitJoint {
                        handle: self.world.impulse_joints.insert(b1, b2, lj, true),
                        at: None,
                    })
                }
                _ => None,
            });
            joints.push(match self.params.formulation {
                Formulation::Impulse => {
                    JointHandle::Impulse(self.world.impulse_joints.insert(b1, b2, g, true))
                }
                Formulation::Multibody => match self.world.multibody_joints.insert(b1, b2, g, true)
                {
                    Some(h) => JointHandle::Multibody(h),
                    None => JointHandle::None,
                },
            });
        }
        self.filter
            .tables
            .push((desc.len(), desc.no_collide.clone()));
        let subtree = desc
            .joints
            .iter()
            .map(|j| {
                (0..desc.len())
                    .filter(|&b| {
                        let mut c = Some(b);
                        while let Some(i) = c {
                            if i == j.child {
                                return true;
                            }
                            c = desc.bodies[i].parent;
                        }
                        false
                    })
                    .collect()
            })
            .collect();
        let multibody = joints
            .iter()
            .any(|j| matches!(j, JointHandle::Multibody(_)));
        self.ragdolls.push(Instance {
            desc: desc.clone(),
            bodies,
            joints,
            limits,
            subtree,
            multibody,
        });
        let zero = vec![(DVec3::ZERO, DVec3::ZERO); desc.len()];
        self.set_state(r, poses, vels.unwrap_or(&zero))?;
        Ok(r)
    }

    /// Sets every body's pose and velocities (go limp). Impulse formulation: the bodies take
    /// them as given. Multibody: the root takes its pose and velocity, each joint the relative
    /// rotation and angular velocity of its two bodies (hinges: about their axis), and the
    /// rigid bodies are placed again from the joint coordinates.
    pub fn set_state(
        &mut self,
        r: usize,
        poses: &[(DVec3, DQuat)],
        vels: &[(DVec3, DVec3)],
    ) -> Result<(), String> {
        let inst = self
            .ragdolls
            .get(r)
            .ok_or_else(|| format!("no ragdoll {r}"))?;
        if poses.len() != inst.bodies.len() || vels.len() != inst.bodies.len() {
            return Err("pose/velocity count differs from the body count".into());
        }
        for (i, &h) in inst.bodies.iter().enumerate() {
            let b = &mut self.world.bodies[h];
            b.set_position(pose(poses[i].0, poses[i].1), true);
            b.set_linvel(v3(vels[i].0), true);
            b.set_angvel(v3(vels[i].1), true);
            b.reset_forces(false);
            b.reset_torques(false);
        }
        if inst.multibody {
            let rot: Vec<DQuat> = poses.iter().map(|p| p.1).collect();
            let q = inst.desc.joint_rotations(&rot);
            for (k, j) in inst.desc.joints.iter().enumerate() {
                let JointHandle::Multibody(h) = inst.joints[k] else {
                    continue;
                };
                let Some((mb, link_id)) = self.world.multibody_joints.get_mut(h) else {
                    continue;
                };
                let link = mb.link_mut(link_id).expect("link of a joint handle");
                let jr = dq(link.joint.joint_rot());
                let (wp, wc) = (vels[j.parent].1, vels[j.child].1);
                let frame_w = rot[j.parent] * j.frame_parent;
                let w_rel = frame_w.inverse() * (wc - wp);
                let assembly = link.assembly_id();
                match j.kind {
                    JointKind::Ball => {
                        turn_ball(&mut link.joint, q[k] * jr.inverse());
                        let mut gv = mb.generalized_velocity_mut();
                        gv[assembly] = w_rel.x as f32;
                        gv[assembly + 1] = w_rel.y as f32;
                        gv[assembly + 2] = w_rel.z as f32;
                    }
                    JointKind::Hinge => {
                        let t = super::build::twist_about(q[k], DVec3::X);
                        let t = if t.w < 0.0 { -t } else { t };
                        let angle = 2.0 * t.x.atan2(t.w);
                        let cur = link.joint.coords()[3] as f64;
                        link.joint.apply_displacement(&[(angle - cur) as f32]);
                        let mut gv = mb.generalized_velocity_mut();
                        gv[assembly] = w_rel.x as f32;
                    }
                }
            }
            // root velocities (free joint: world linear velocity of the centre of mass, then
            // world angular velocity) and forward kinematics, once per multibody
            for (i, b) in inst.desc.bodies.iter().enumerate() {
                if b.parent.is_some() {
                    continue;
                }
                let Some(k) = inst.desc.joints.iter().position(|j| j.parent == i) else {
                    continue;
                };
                let JointHandle::Multibody(h) = inst.joints[k] else {
                    continue;
                };
                let Some((mb, _)) = self.world.multibody_joints.get_mut(h) else {
                    continue;
                };
                {
                    let mut gv = mb.generalized_velocity_mut();
                    let (l, a) = vels[i];
                    if gv.len() >= 6 {
                        for (d, x) in [l.x, l.y, l.z, a.x, a.y, a.z].iter().enumerate() {
                            gv[d] = *x as f32;
                        }
                    }
                }
                mb.forward_kinematics(&self.world.bodies, true);
                mb.update_rigid_bodies(&mut self.world.bodies, false);
            }
        }
        Ok(())
    }

    /// Advances one step.
    pub fn step(&mut self) {
        self.update_limits();
        // the multibody damping torques act for this step only: each link's own torque (the
        // PD controllers') is put back exactly afterwards
        let mut damping = std::mem::take(&mut self.damping);
        self.multibody_damping(&mut damping);
        for &(h, t, _) in &damping {
            self.world.bodies[h].add_torque(t, true);
        }
        self.world.step_with_events(&self.filter, &());
        for &(h, _, user) in &damping {
            let rb = &mut self.world.bodies[h];
            rb.reset_torques(false);
            rb.add_torque(user, false);
        }
        self.damping = damping;
        self.project_limits();
        self.steps += 1;
    }

    /// The damping torques of multibody links for the coming step, with each link's torque
    /// before them: rapier's multibodies ignore their links' angular damping, so each link
    /// gets the torque `−c·I·ω` (world inertia, world angular velocity) that the rate `c`
    /// ([`WorldParams::damping`]) gives a free body, explicitly (`c·dt ≤ 20/60` over the
    /// parameter range: stable). Impulse bodies keep rapier's own damping, `ω ← ω / (1 + c·dt)`
    /// per step.
    fn multibody_damping(&self, out: &mut Vec<(RigidBodyHandle, Vec3, Vec3)>) {
        out.clear();
        let c = self.params.damping;
        if c == 0.0 {
            return;
        }
        for inst in self.ragdolls.iter().filter(|i| i.multibody) {
            for (b, &h) in inst.bodies.iter().enumerate() {
                let rb = &self.world.bodies[h];
                let r = dq(*rb.rotation());
                let i = inst.desc.bodies[b].inertia;
                let w = r.inverse() * dv(rb.angvel());
                let t = r * DVec3::new(i[0] * w.x, i[1] * w.y, i[2] * w.z) * -c;
                out.push((h, v3(t), rb.user_torque()));
            }
        }
    }

    /// Joint-limit projection after the solver (the position-level pass PhysX calls joint
    /// projection, Box2D's non-linear Gauss–Seidel position step): every joint more than
    /// [`PROJECT_TOL`] past its limits ([`RagdollDesc::limit_violation`]) turns to the nearest
    /// rotation inside them ([`clamp_box`]; at most [`PROJECT_STEP`] in one step). The child's
    /// whole subtree turns rigidly about the joint's anchor, so no other joint of the tree
    /// moves. The velocity-level limits alone left joints jammed past their limits where
    /// ground contact and friction hold both bodies (a foot folded under the shin after a
    /// landing).
    /// - Impulse joints: the subtree's bodies are turned, and their velocities with them. In
    ///   `tests/ragdoll.rs`, 12 of the 668 library and corpus joints ended more than 0.05 rad
    ///   out after 3 s, worst 0.81 rad; with the projection none (worst 0.024), for drops of
    ///   0.15 to 0.6 m, 4 iterations and friction 0.5 as well.
    /// - Multibody ball joints: the joint's own rotation is turned (rapier's joint
    ///   coordinates, its relative velocity kept) and forward kinematics places the subtree;
    ///   only outside impacts ([`MB_REST_SPIN`]). Hinges have one degree of
    ///   freedom, which rapier limits exactly.
    fn project_limits(&mut self) {
        let mut moved = Vec::new();
        let mut multibodies: Vec<MultibodyJointHandle> = Vec::new();
        for (r, inst) in self.ragdolls.iter().enumerate() {
            // multibody joints are turned only outside impacts (see `MB_REST_SPIN`)
            let at_rest = inst.multibody
                && inst
                    .bodies
                    .iter()
                    .all(|&h| dv(self.world.bodies[h].angvel()).length() <= MB_REST_SPIN);
            for (k, jd) in inst.desc.joints.iter().enumerate() {
                let multibody = match inst.joints[k] {
                    JointHandle::Impulse(_) => None,
                    // a multibody hinge has one degree of freedom, limited exactly by rapier
                    JointHandle::Multibody(h) if jd.kind == JointKind::Ball => Some(h),
                    _ => continue,
                };
                let bp = &self.world.bodies[inst.bodies[jd.parent]];
                let bc = &self.world.bodies[inst.bodies[jd.child]];
                let (fp, fc, q) = joint_frames(bp, bc, jd);
                if multibody.is_some() && !at_rest {
                    continue;
                }
                if inst.desc.limit_violation(k, q) <= PROJECT_TOL {
                    continue;
                }
                moved.push((r, k));
                // the correction (joint frame, right of q): unit axis and angle
                let (lo, hi) = jd.limits.boxed();
                let Some((axis, angle)) = axis_angle(q.inverse() * clamp_box(q, &lo, &hi)) else {
                    continue;
                };
                let half = 0.5 * angle.min(PROJECT_STEP);
                let a = axis * libm::sin(half);
                let target = (q * DQuat::from_xyzw(a.x, a.y, a.z, libm::cos(half))).normalize();
                if let Some(h) = multibody {
                    // reduced coordinates: the joint's rotation (rapier keeps it in the
                    // parent's joint frame) turns by target·q⁻¹, on the left; its velocity
                    // (relative, same frame) stays; forward kinematics moves the subtree below
                    let Some((mb, id)) = self.world.multibody_joints.get_mut(h) else {
                        continue;
                    };
                    let Some(link) = mb.link_mut(id) else {
                        continue;
                    };
                    turn_ball(&mut link.joint, target * q.inverse());
                    if !multibodies.contains(&h) {
                        multibodies.push(h);
                    }
                    continue;
                }
                // world turn d with d·fc = fp·target, about the parent's anchor
                let d = (fp * target * fc.inverse()).normalize();
                let anchor = dv(bp.translation()) + dq(*bp.rotation()) * jd.anchor_parent;
                for &b in &inst.subtree[k] {
                    let rb = &mut self.world.bodies[inst.bodies[b]];
                    let p = anchor + d * (dv(rb.translation()) - anchor);
                    let r = (d * dq(*rb.rotation())).normalize();
                    let (lv, av) = (d * dv(rb.linvel()), d * dv(rb.angvel()));
                    rb.set_position(pose(p, r), true);
                    rb.set_linvel(v3(lv), true);
                    rb.set_angvel(v3(av), true);
                }
            }
        }
        // the turned multibodies' links take their poses from the joints; `set_position` (not
        // rapier's `update_rigid_bodies`) so that their colliders move with them before the
        // next collision detection
        for h in multibodies {
            let Some((mb, _)) = self.world.multibody_joints.get_mut(h) else {
                continue;
            };
            mb.forward_kinematics(&self.world.bodies, true);
            for link in mb.links() {
                let p = *link.local_to_world();
                self.world.bodies[link.rigid_body_handle()].set_position(p, true);
            }
        }
        // the joint's limit rows were linearised at its rotation before the turn: the next
        // step sets them again (no row set has every bit, see `update_limits`)
        for (r, k) in moved {
            if let Some(lj) = self.ragdolls[r].limits[k].as_mut() {
                lj.at = Some((DQuat::IDENTITY, u8::MAX));
            }
        }
    }

    /// Sets the rows of every ball joint's limit joint for the coming step (see the module
    /// docs). A joint whose rows and linearisation point still hold is not touched (rapier
    /// rebuilds its joint assembly after any change).
    fn update_limits(&mut self) {
        let dt = self.params.dt;
        let relin = (0.5 * LIMIT_RELINEARISE) * (0.5 * LIMIT_RELINEARISE);
        for inst in &mut self.ragdolls {
            for (k, jd) in inst.desc.joints.iter().enumerate() {
                let Some(lj) = inst.limits[k].as_mut() else {
                    continue;
                };
                let bp = &self.world.bodies[inst.bodies[jd.parent]];
                let bc = &self.world.bodies[inst.bodies[jd.child]];
                let (fp, _, q) = joint_frames(bp, bc, jd);
                let w_rel = fp.inverse() * (dv(bc.angvel()) - dv(bp.angvel()));
                let reach = (LIMIT_REACH + w_rel.length() * dt).min(0.5);
                let (lo, hi) = jd.limits.boxed();
                let (rows, n) = limit_rows(q, &lo, &hi, reach, DEEP_STEP);
                let bits = rows[..n].iter().fold(0u8, |m, r| m | 1 << r.bit);
                let keep = match lj.at {
                    None => n == 0,
                    // a deep row moves its target every step
                    Some((q0, b0)) => {
                        let d = q0.inverse() * q;
                        b0 == bits
                            && n > 0
                            && b0 & (1 << DEEP_BIT) == 0
                            && DVec3::new(d.x, d.y, d.z).length_squared() < relin
                    }
                };
                if keep {
                    continue;
                }
                let Some(joint) = self.world.impulse_joints.get_mut(lj.handle, false) else {
                    continue;
                };
                let data = &mut joint.data;
                data.limit_axes = JointAxesMask::empty();
                if n == 0 {
                    lj.at = None;
                    continue;
                }
                // frame₁⁻¹ frame₂ = E⁻¹ R⁻¹ (q⁻¹ q_now) R: per-axis angles `e_k·δ − d_k`
                let (r, e, lims, kept) = limit_frame(&rows[..n]);
                data.set_local_frame1(pose(jd.anchor_parent, jd.frame_parent * q * r * e));
                data.set_local_frame2(pose(jd.anchor_child, jd.frame_child * r));
                for (axis, l) in [JointAxis::AngX, JointAxis::AngY, JointAxis::AngZ]
                    .into_iter()
                    .zip(lims)
                    .take(kept)
                {
                    data.set_limits(axis, l);
                }
                lj.at = Some((q, bits));
            }
        }
    }

    /// State of body `b` of ragdoll `r`.
    pub fn body(&self, r: usize, b: usize) -> BodyState {
        let rb = &self.world.bodies[self.ragdolls[r].bodies[b]];
        let p = rb.position();
        BodyState {
            position: dv(p.translation),
            rotation: dq(p.rotation),
            linvel: dv(rb.linvel()),
            angvel: dv(rb.angvel()),
        }
    }

    /// States of every body of ragdoll `r`.
    pub fn bodies(&self, r: usize) -> Vec<BodyState> {
        (0..self.ragdolls[r].bodies.len())
            .map(|b| self.body(r, b))
            .collect()
    }

    /// Joint drift of every ragdoll: separation of the two anchors of each joint (m), max and
    /// mean over all joints of all ragdolls.
    pub fn joint_drift(&self) -> (f64, f64) {
        let (mut max, mut sum, mut n) = (0.0f64, 0.0, 0usize);
        for (r, inst) in self.ragdolls.iter().enumerate() {
            let st = self.bodies(r);
            for j in &inst.desc.joints {
                let a = st[j.parent].position + st[j.parent].rotation * j.anchor_parent;
                let b = st[j.child].position + st[j.child].rotation * j.anchor_child;
                let d = (a - b).length();
                max = max.max(d);
                sum += d;
                n += 1;
            }
        }
        (max, if n > 0 { sum / n as f64 } else { 0.0 })
    }

    /// Joint `j` of ragdoll `r`: the child's rotation relative to the parent in the joint frame,
    /// `q = (R_p F_p)⁻¹ (R_c F_c)`, and the relative angular velocity `ω_c − ω_p` expressed in
    /// the parent's joint frame `R_p F_p`.
    pub fn joint_state(&self, r: usize, j: usize) -> (DQuat, DVec3) {
        let inst = &self.ragdolls[r];
        let jd = &inst.desc.joints[j];
        let p = self.body(r, jd.parent);
        let c = self.body(r, jd.child);
        let fp = p.rotation * jd.frame_parent;
        let fc = c.rotation * jd.frame_child;
        (
            (fp.inverse() * fc).normalize(),
            fp.inverse() * (c.angvel - p.angvel),
        )
    }

    /// Adds torque `tau` (world, N·m) to the child of joint `j` and `−tau` to its parent.
    /// rapier keeps user forces and torques on the bodies until they are cleared: call
    /// [`Self::clear_forces`] after each step to apply a torque for one step only.
    pub fn apply_joint_torque(&mut self, r: usize, j: usize, tau: DVec3) {
        let inst = &self.ragdolls[r];
        let jd = &inst.desc.joints[j];
        let (hp, hc) = (inst.bodies[jd.parent], inst.bodies[jd.child]);
        self.world.bodies[hc].add_torque(v3(tau), true);
        self.world.bodies[hp].add_torque(v3(-tau), true);
    }

    /// Adds force and torque (world) at the root body's centre of mass ("hand of god").
    pub fn apply_root_wrench(&mut self, r: usize, force: DVec3, torque: DVec3) {
        let inst = &self.ragdolls[r];
        let Some(root) = inst.desc.bodies.iter().position(|b| b.parent.is_none()) else {
            return;
        };
        let h = inst.bodies[root];
        self.world.bodies[h].add_force(v3(force), true);
        self.world.bodies[h].add_torque(v3(torque), true);
    }

    /// Clears the forces and torques added by [`Self::apply_joint_torque`] and
    /// [`Self::apply_root_wrench`] (they stay on the bodies until cleared).
    pub fn clear_forces(&mut self, r: usize) {
        for &h in &self.ragdolls[r].bodies {
            let b = &mut self.world.bodies[h];
            b.reset_forces(false);
            b.reset_torques(false);
        }
    }

    /// rapier's joint motor on joint `j` (implicit PD): per joint-frame axis (x, y, z; a hinge
    /// uses x only) the target angle and target relative angular velocity, stiffness and
    /// damping (N·m/rad, N·m·s/rad), and the largest torque per axis (N·m; infinite for none).
    /// Stiffness and damping 0 switch the motor off.
    #[allow(clippy::too_many_arguments)]
    pub fn set_joint_motor(
        &mut self,
        r: usize,
        j: usize,
        target: [f64; 3],
        target_vel: [f64; 3],
        stiffness: f64,
        damping: f64,
        max_torque: f64,
    ) {
        let inst = &self.ragdolls[r];
        let kind = inst.desc.joints[j].kind;
        let axes: &[(JointAxis, usize)] = match kind {
            JointKind::Ball => &[
                (JointAxis::AngX, 0),
                (JointAxis::AngY, 1),
                (JointAxis::AngZ, 2),
            ],
            JointKind::Hinge => &[(JointAxis::AngX, 0)],
        };
        let max = if max_torque.is_finite() {
            max_torque.max(0.0) as f32
        } else {
            f32::MAX
        };
        let apply = |g: &mut GenericJoint| {
            for &(ax, i) in axes {
                g.set_motor_model(ax, MotorModel::ForceBased);
                g.set_motor(
                    ax,
                    target[i] as f32,
                    target_vel[i] as f32,
                    stiffness as f32,
                    damping as f32,
                );
                g.set_motor_max_force(ax, max);
            }
        };
        match inst.joints[j] {
            JointHandle::Impulse(h) => {
                if let Some(jt) = self.world.impulse_joints.get_mut(h, true) {
                    apply(&mut jt.data);
                }
            }
            JointHandle::Multibody(h) => {
                if let Some((mb, id)) = self.world.multibody_joints.get_mut(h) {
                    if let Some(link) = mb.link_mut(id) {
                        apply(&mut link.joint.data);
                    }
                }
            }
            JointHandle::None => {}
        }
    }

    /// rapier's joint coordinates of a multibody joint (ball: its integrated angular
    /// coordinates, which are not the per-axis angles and carry no limits here; hinge: the
    /// angle, which rapier limits), `None` for impulse joints.
    pub fn multibody_coords(&self, r: usize, j: usize) -> Option<[f64; 3]> {
        match self.ragdolls[r].joints[j] {
            JointHandle::Multibody(h) => {
                let (mb, id) = self.world.multibody_joints.get(h)?;
                let c = mb.link(id)?.joint().coords();
                Some([c[3] as f64, c[4] as f64, c[5] as f64])
            }
            _ => None,
        }
    }

    /// Adds a ball (radius m, density kg/m³) with a velocity; returns its index.
    pub fn add_ball(&mut self, position: DVec3, velocity: DVec3, radius: f64, mass: f64) -> usize {
        let h = self.world.insert_body(
            RigidBodyBuilder::dynamic()
                .translation(v3(position))
                .linvel(v3(velocity))
                .can_sleep(false)
                .ccd_enabled(true)
                .build(),
        );
        let vol = 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3);
        self.world.insert_collider(
            ColliderBuilder::ball(radius as f32)
                .density((mass / vol) as f32)
                .friction(self.params.friction as f32)
                .restitution(self.params.restitution as f32)
                .build(),
            Some(h),
        );
        self.balls.push(h);
        self.balls.len() - 1
    }

    /// Ball positions (m).
    pub fn balls(&self) -> Vec<DVec3> {
        self.balls
            .iter()
            .map(|&h| dv(self.world.bodies[h].translation()))
            .collect()
    }

    /// Adds a fixed box (centre, half extents, m); returns its index.
    pub fn add_box(&mut self, centre: DVec3, half: DVec3) -> usize {
        let h = self
            .world
            .insert_body(RigidBodyBuilder::fixed().translation(v3(centre)).build());
        self.world.insert_collider(
            ColliderBuilder::cuboid(half.x as f32, half.y as f32, half.z as f32)
                .friction(self.params.friction as f32)
                .restitution(self.params.restitution as f32)
                .build(),
            Some(h),
        );
        self.obstacles.push(h);
        self.obstacles.len() - 1
    }

    /// Removes every ball and box.
    pub fn clear_scenery(&mut self) {
        for h in self.balls.drain(..).chain(self.obstacles.drain(..)) {
            self.world.remove_body_with_colliders(h, true);
        }
    }

    /// First thing a ray hits (origin, direction; world), with the distance along the ray.
    /// Every collider is tested at its body's current pose (so bodies placed since the last
    /// step count too).
    pub fn cast_ray(&self, origin: DVec3, dir: DVec3, max: f64) -> Option<(Hit, f64)> {
        let d = dir.normalize_or_zero();
        if d == DVec3::ZERO {
            return None;
        }
        let ray = Ray::new(v3(origin), v3(d));
        let mut best: Option<(u128, f32)> = None;
        for (_, c) in self.world.colliders.iter() {
            let pos = match c.parent() {
                Some(h) => {
                    let body = *self.world.bodies[h].position();
                    match c.position_wrt_parent() {
                        Some(rel) => body * *rel,
                        None => body,
                    }
                }
                None => *c.position(),
            };
            if let Some(toi) = c.shape().cast_ray(&pos, &ray, max as f32, true) {
                if best.is_none_or(|(_, b)| toi < b) {
                    best = Some((c.user_data, toi));
                }
            }
        }
        let (data, toi) = best?;
        let hit = match untag(data) {
            Some((ragdoll, body)) => Hit::Body { ragdoll, body },
            None => Hit::Scenery,
        };
        Some((hit, toi as f64))
    }

    /// Largest body speed (m/s) and true when a body's state is not finite.
    pub fn max_speed(&self) -> (f64, bool) {
        let mut m = 0.0f64;
        let mut bad = false;
        for inst in &self.ragdolls {
            for &h in &inst.bodies {
                let b = &self.world.bodies[h];
                let v = b.linvel();
                let p = b.translation();
                if !(v.is_finite()
                    && p.is_finite()
                    && b.angvel().is_finite()
                    && b.rotation().is_finite())
                {
                    bad = true;
                } else {
                    m = m.max(v.length() as f64);
                }
            }
        }
        (m, bad)
    }

    /// Why the simulation should stop, if it should: a non-finite state, a body faster than
    /// 100 m/s, or one farther than 1 km.
    pub fn explosion(&self) -> Option<String> {
        let (v, bad) = self.max_speed();
        if bad {
            return Some(format!(
                "a body's state is not finite (NaN or infinity) after step {}",
                self.steps
            ));
        }
        if v > 100.0 {
            return Some(format!(
                "a body moves at {v:.0} m/s after step {} (runaway: limit 100 m/s)",
                self.steps
            ));
        }
        for inst in &self.ragdolls {
            for &h in &inst.bodies {
                let p = self.world.bodies[h].translation();
                if p.length() > 1000.0 {
                    return Some(format!(
                        "a body is {:.0} m from the origin after step {}",
                        p.length(),
                        self.steps
                    ));
                }
            }
        }
        None
    }

    /// FNV-1a hash of every ragdoll body's and ball's pose and velocities (f32 bit patterns).
    pub fn hash(&self) -> String {
        let mut h = Fnv64::new();
        let mut put = |v: &[f32]| {
            for x in v {
                h.write(&x.to_bits().to_le_bytes());
            }
        };
        for inst in &self.ragdolls {
            for &b in &inst.bodies {
                let rb = &self.world.bodies[b];
                let p = rb.position();
                put(&p.translation.to_array());
                put(&p.rotation.to_array());
                put(&rb.linvel().to_array());
                put(&rb.angvel().to_array());
            }
        }
        for &b in &self.balls {
            let rb = &self.world.bodies[b];
            put(&rb.translation().to_array());
            put(&rb.linvel().to_array());
        }
        h.hex()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn theta(q: DQuat) -> [f64; 3] {
        let q = if q.w < 0.0 { -q } else { q };
        [
            2.0 * q.x.atan2(q.w),
            2.0 * q.y.atan2(q.w),
            2.0 * q.z.atan2(q.w),
        ]
    }

    /// The row directions are the gradients of θ_a under q·exp(δ), checked by differences.
    #[test]
    fn limit_row_directions_are_gradients() {
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        for _ in 0..200 {
            let v = DVec3::new(rnd(), rnd(), rnd()) * 2.5;
            let q = DQuat::from_scaled_axis(v);
            let q = if q.w < 0.0 { -q } else { q };
            // every limit in reach: hi just below each θ_a
            let t = theta(q);
            let hi = [t[0] - 0.01, t[1] - 0.01, t[2] - 0.01];
            let lo = [-10.0; 3];
            let (rows, n) = limit_rows(q, &lo, &hi, 0.1, f64::INFINITY);
            for r in &rows[..n] {
                let a = (r.bit / 2) as usize;
                let eps = 1e-6;
                let mut g = DVec3::ZERO;
                for k in 0..3 {
                    let mut e = DVec3::ZERO;
                    e[k] = eps;
                    let p = theta(q * DQuat::from_scaled_axis(e))[a];
                    let m = theta(q * DQuat::from_scaled_axis(-e))[a];
                    g[k] = (p - m) / (2.0 * eps);
                }
                let err = (g.normalize() - r.dir).length();
                assert!(err < 1e-5, "q {q:?} axis {a}: {g:?} vs {:?}", r.dir);
                // the bound is the linearised distance: −0.01 / |∇θ|
                assert!((r.bound + 0.01 / g.length()).abs() < 1e-7);
            }
        }
    }
}
