//! The rapier3d world that simulates ragdolls ([`RagdollWorld`]): ground, balls, obstacles,
//! two joint formulations, hand-over from the mocap ("go limp"), joint drift, state hash, and
//! the joint read-outs, torques and motors the PD controllers use.
//!
//! Formulations (slide 23):
//! - [`Formulation::Impulse`]: every body is a free rigid body (maximal coordinates) and the
//!   joints are constraints solved for their impulses each step — the Lagrange-multiplier
//!   family (Baraff 1996). The joints can drift apart; the drift is measured.
//! - [`Formulation::Multibody`]: each body tree is one multibody in reduced coordinates (joint
//!   angles), Featherstone's articulated-body formulation; the joints cannot separate.
//!
//! One step ([`RagdollWorld::step`]): the ball joints' limit rows are set for the coming step
//! (`limits.rs`), the multibody links get their damping torques (`damping.rs`), rapier steps
//! (pairs of `no_collide` bodies are kept apart by the joints of `filter.rs`), and joints left
//! past their limits are projected back (`projection.rs`).
//!
//! Files, one concern each: `params.rs` (world parameters and their ranges), `maths.rs`
//! (f64 ↔ rapier's f32, joint-rotation helpers), `limits.rs` (ball-joint limit rows),
//! `filter.rs` (which bodies may touch), `add_ragdoll.rs` (bodies, colliders and joints of a
//! ragdoll), `limp.rs` (setting a ragdoll's state: go limp), `damping.rs` (multibody damping),
//! `projection.rs` (joint-limit projection), `pd.rs` (joint read-outs, torques, motors),
//! `scenery.rs` (balls, boxes, picking rays), `diagnostics.rs` (joint drift, speeds,
//! explosion, state hash); this file holds the world itself, its parameters' setters, the
//! step and the body read-outs.

mod add_ragdoll;
mod damping;
mod diagnostics;
mod filter;
mod limits;
mod limp;
mod maths;
mod params;
mod pd;
mod projection;
mod scenery;

use glam::{DQuat, DVec3, Vec3};
use rapier3d::prelude::*;

use super::build::RagdollDesc;
use limits::LimitJoint;
use maths::{dq, dv};

pub use params::{
    Formulation, WorldParams, DAMPING_RANGE, DT_RANGE, FRICTION_RANGE, GRAVITY_RANGE,
    ITERATIONS_RANGE, RESTITUTION_RANGE,
};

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
    /// Per joint: whether rapier's own per-axis limits are on the joint now (impulse ball
    /// joints carry them only near a limit, see `limits.rs`; hinges always; multibody never).
    rapier_limits: Vec<bool>,
    /// Per joint: [`projection::project_bounds`] of its limit box.
    project_bounds: Vec<[[f64; 2]; 3]>,
    /// Per joint: the bodies its child carries (the child and its descendants).
    subtree: Vec<Vec<usize>>,
    /// Whether its joints are multibody joints (its formulation when it was added).
    multibody: bool,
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
    ragdolls: Vec<Instance>,
    balls: Vec<RigidBodyHandle>,
    obstacles: Vec<RigidBodyHandle>,
    steps: u64,
    /// Buffer of [`RagdollWorld::multibody_damping`]: link, damping torque, the link's own torque.
    damping: Vec<(RigidBodyHandle, Vec3, Vec3)>,
}

impl RagdollWorld {
    /// An empty world with a ground plane.
    pub fn new(params: WorldParams) -> Result<RagdollWorld, String> {
        params.check()?;
        let mut world = PhysicsWorld::new();
        world.gravity = Vec3::new(0.0, -(params.gravity as f32), 0.0);
        world.integration_parameters.dt = params.dt as f32;
        world.integration_parameters.num_solver_iterations = params.iterations;
        // the ground plane y = 0 as a half-space: its contact with a capsule is two
        // point–plane tests, where the 400 m × 1 m box it replaces took a polygonal-feature
        // contact per ragdoll body and step (8 % of the instructions of 100 ragdolls)
        let ground = world.insert_body(RigidBodyBuilder::fixed());
        world.insert_collider(
            ColliderBuilder::halfspace(rapier3d::na::Unit::new_unchecked(Vec3::Y))
                .friction(params.friction as f32)
                .restitution(params.restitution as f32)
                .build(),
            Some(ground),
        );
        Ok(RagdollWorld {
            params,
            world,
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
        self.world.step_with_events(&(), &());
        for &(h, _, user) in &damping {
            let rb = &mut self.world.bodies[h];
            rb.reset_torques(false);
            rb.add_torque(user, false);
        }
        self.damping = damping;
        self.project_limits();
        self.steps += 1;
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
}
