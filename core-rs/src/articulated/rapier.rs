//! The same mechanism in rapier3d (f32), for comparison: each body a rigid body with the
//! model's mass, centre of mass and inertia (no collider), joined by rapier's multibody joints
//! (reduced coordinates; rapier assembles and factors the dense joint-space mass matrix every
//! substep) or its impulse joints (maximal coordinates, solved iteratively). Joint damping and
//! the penalty ground are applied as the in-house methods apply them, as forces and torques.

use glam::{DMat3, DQuat, DVec3, Mat3, Quat, Vec3};
use rapier3d::prelude::*;

use super::baraff::{joint_torques, reduced_from_max, Baraff, MaxState};
use super::dynamics::BodyWorld;
use super::model::{Joint, Model};
use super::sim::{ground_wrenches, Ground};

fn v3(v: DVec3) -> Vec3 {
    Vec3::new(v.x as f32, v.y as f32, v.z as f32)
}

fn q4(q: DQuat) -> Quat {
    Quat::from_xyzw(q.x as f32, q.y as f32, q.z as f32, q.w as f32).normalize()
}

fn dv(v: Vec3) -> DVec3 {
    DVec3::new(v.x as f64, v.y as f64, v.z as f64)
}

/// The rotation taking +X to the unit vector `a` (libm-free: built from an orthonormal frame).
fn x_to(a: DVec3) -> DQuat {
    let h = if a.y.abs() < 0.9 { DVec3::Y } else { DVec3::Z };
    let z = a.cross(h).normalize();
    let y = z.cross(a);
    DQuat::from_mat3(&DMat3::from_cols(a, y, z)).normalize()
}

/// A mechanism in a rapier world.
pub struct RapierSim {
    world: PhysicsWorld,
    bodies: Vec<RigidBodyHandle>,
    pub multibody: bool,
    pub ground: Option<Ground>,
    world_bodies: Vec<BodyWorld>,
    f: Vec<(DVec3, DVec3)>,
    /// Impulse joints: Baraff's rows, to measure their drift.
    rows: Option<Baraff>,
}

impl RapierSim {
    /// Bodies placed at `start` (world poses and velocities of the joint coordinates `q0`),
    /// joined by multibody or impulse joints; `iterations` solver iterations per step.
    ///
    /// rapier's multibody places its links from its own joint coordinates, which start at
    /// zero: so each joint's parent frame carries `R_joint(q0)`, and rapier's zero is the
    /// start pose (the same joints: no limits here). The coordinates read back
    /// ([`RapierSim::reduced`]) come from the bodies, in the model's convention.
    pub fn new(
        model: &Model,
        q0: &[f64],
        start: &[BodyWorld],
        multibody: bool,
        dt: f64,
        iterations: usize,
    ) -> Result<RapierSim, String> {
        let mut world = PhysicsWorld::new();
        world.gravity = v3(model.gravity);
        world.integration_parameters.dt = dt as f32;
        world.integration_parameters.num_solver_iterations = iterations.max(1);
        let base = world.insert_body(RigidBodyBuilder::fixed().build());
        let mut bodies = Vec::with_capacity(model.bodies.len());
        for (b, w) in model.bodies.iter().zip(start) {
            let ic = b.inertia;
            let m3 = Mat3::from_cols(v3(ic.x_axis), v3(ic.y_axis), v3(ic.z_axis));
            let mp = MassProperties::with_inertia_matrix(v3(b.com), b.mass as f32, m3);
            let rot = DQuat::from_mat3(&w.rot).normalize();
            let rb = RigidBodyBuilder::dynamic()
                .pose(Pose::from_parts(v3(w.origin), q4(rot)))
                .linvel(v3(w.v_com))
                .angvel(v3(w.omega))
                .additional_mass_properties(mp)
                .can_sleep(false)
                .build();
            bodies.push(world.insert_body(rb));
        }
        for (i, b) in model.bodies.iter().enumerate() {
            let tree = DQuat::from_mat3(&(b.tree * model.joint_rotation(i, q0))).normalize();
            let (mask, f2) = match b.joint {
                Joint::Hinge(axis) => (JointAxesMask::LOCKED_REVOLUTE_AXES, x_to(axis)),
                Joint::Ball => (JointAxesMask::LOCKED_SPHERICAL_AXES, DQuat::IDENTITY),
                Joint::Prismatic(axis) => (JointAxesMask::LOCKED_PRISMATIC_AXES, x_to(axis)),
            };
            let g = GenericJointBuilder::new(mask)
                .local_frame1(Pose::from_parts(v3(b.origin), q4(tree * f2)))
                .local_frame2(Pose::from_parts(Vec3::ZERO, q4(f2)))
                .contacts_enabled(false)
                .build();
            let parent = b.parent.map(|p| bodies[p]).unwrap_or(base);
            if multibody {
                world
                    .multibody_joints
                    .insert(parent, bodies[i], g, true)
                    .ok_or_else(|| format!("rapier refused the multibody joint of body {i}"))?;
            } else {
                world.impulse_joints.insert(parent, bodies[i], g, true);
            }
        }
        Ok(RapierSim {
            world,
            bodies,
            multibody,
            ground: None,
            world_bodies: Vec::with_capacity(model.bodies.len()),
            f: vec![(DVec3::ZERO, DVec3::ZERO); model.bodies.len()],
            rows: (!multibody).then(|| Baraff::new(model)),
        })
    }

    /// The maximal state read from rapier (f32 widened).
    pub fn max_state(&self) -> MaxState {
        let mut s = MaxState {
            x: Vec::with_capacity(self.bodies.len()),
            rot: Vec::with_capacity(self.bodies.len()),
            v: Vec::with_capacity(self.bodies.len()),
            w: Vec::with_capacity(self.bodies.len()),
        };
        for h in &self.bodies {
            let rb = &self.world.bodies[*h];
            let r = rb.rotation();
            s.x.push(dv(rb.center_of_mass()));
            s.rot
                .push(DQuat::from_xyzw(r.x as f64, r.y as f64, r.z as f64, r.w as f64).normalize());
            s.v.push(dv(rb.linvel()));
            s.w.push(dv(rb.angvel()));
        }
        s
    }

    pub fn step(&mut self, model: &Model) -> Result<(), String> {
        let s = self.max_state();
        self.f
            .iter_mut()
            .for_each(|x| *x = (DVec3::ZERO, DVec3::ZERO));
        if let Some(g) = self.ground {
            super::sim::bodies_of(model, &s, &mut self.world_bodies);
            ground_wrenches(model, &self.world_bodies, &g, &mut self.f);
        }
        joint_torques(model, &s, &[], model.damping, &mut self.f);
        for (h, (force, torque)) in self.bodies.iter().zip(&self.f) {
            let rb = &mut self.world.bodies[*h];
            rb.reset_forces(false);
            rb.reset_torques(false);
            rb.add_force(v3(*force), false);
            rb.add_torque(v3(*torque), false);
        }
        self.world.step();
        super::sim::check_max_state(&self.max_state())
    }

    /// The joints' drift (m, rad) measured by Baraff's constraint rows: impulse joints drift,
    /// multibody joints cannot (0).
    pub fn drift(&mut self, model: &Model) -> (f64, f64) {
        let s = self.max_state();
        match &mut self.rows {
            Some(b) => b.drift(model, &s),
            None => (0.0, 0.0),
        }
    }

    pub fn bodies(&self, model: &Model) -> Vec<BodyWorld> {
        let mut out = Vec::with_capacity(self.bodies.len());
        super::sim::bodies_of(model, &self.max_state(), &mut out);
        out
    }

    /// Joint coordinates read from the bodies.
    pub fn reduced(&self, model: &Model) -> (Vec<f64>, Vec<f64>) {
        let (mut q, mut qd) = (vec![0.0; model.nq], vec![0.0; model.nv]);
        reduced_from_max(model, &self.max_state(), &mut q, &mut qd);
        (q, qd)
    }
}
