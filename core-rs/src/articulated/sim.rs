//! Time stepping of one mechanism by one method: the reduced-coordinate methods (ABA, the
//! dense CRBA solve) with semi-implicit Euler or RK4 on `(q, q̇)`, and Baraff's maximal
//! coordinates with the same two integrators on the bodies' states. An optional ground acts
//! by penalty on the capsules' end spheres.

use glam::{DMat3, DQuat, DVec3};

use super::baraff::{
    joint_accelerations, joint_torques, reduced_from_max, Baraff, MaxState, Stabilise,
};
use super::dynamics::{aba, crba_forward, energy, world_bodies, BodyWorld, Workspace};
use super::model::{ball_quat, Joint, Model};
use super::spatial::{quat_exp, Force};

/// Integrator of the equations of motion (the vocabulary of the integrators chapter).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Integrator {
    /// `q̇ += h q̈; q += h q̇` (symplectic Euler).
    SemiImplicitEuler,
    /// Classical Runge–Kutta 4 (quaternions integrated in ℝ⁴ and normalised).
    Rk4,
}

impl Integrator {
    pub const NAMES: [&'static str; 2] = ["symplectic_euler", "rk4"];
    pub fn parse(s: &str) -> Option<Integrator> {
        match s {
            "symplectic_euler" | "semi_implicit_euler" | "euler" => {
                Some(Integrator::SemiImplicitEuler)
            }
            "rk4" => Some(Integrator::Rk4),
            _ => None,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Integrator::SemiImplicitEuler => "symplectic_euler",
            Integrator::Rk4 => "rk4",
        }
    }
}

/// A ground plane acting by penalty: a spring–damper on each capsule end sphere below it, and
/// viscous friction bounded by Coulomb's cone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ground {
    /// Height of the plane (m).
    pub height: f64,
    /// Stiffness (N/m).
    pub stiffness: f64,
    /// Normal damping (N·s/m).
    pub damping: f64,
    /// Friction coefficient μ.
    pub friction: f64,
}

/// World force and torque about the centre of mass on each body from the ground.
pub fn ground_wrenches(
    model: &Model,
    bodies: &[BodyWorld],
    g: &Ground,
    out: &mut [(DVec3, DVec3)],
) {
    for ((b, w), o) in model.bodies.iter().zip(bodies).zip(out.iter_mut()) {
        *o = (DVec3::ZERO, DVec3::ZERO);
        let (e0, e1, r) = b.shape;
        for e in [e0, e1] {
            let p = w.origin + w.rot * e;
            let depth = g.height - (p.y - r);
            if depth <= 0.0 {
                continue;
            }
            let contact = DVec3::new(p.x, p.y - r, p.z);
            let vel = w.v_com + w.omega.cross(contact - w.com);
            let fn_ = (g.stiffness * depth - g.damping * vel.y).max(0.0);
            let vt = DVec3::new(vel.x, 0.0, vel.z);
            let ft_want = vt * (-g.damping);
            let cap = g.friction * fn_;
            let ft = if ft_want.length() > cap {
                ft_want * (cap / ft_want.length())
            } else {
                ft_want
            };
            let f = DVec3::new(ft.x, fn_, ft.z);
            o.0 += f;
            o.1 += (contact - w.com).cross(f);
        }
    }
}

/// Which reduced-coordinate solver gives q̈.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reduced {
    Aba,
    Crba,
}

/// A mechanism stepped in reduced coordinates.
#[derive(Clone, Debug)]
pub struct ReducedSim {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub solver: Reduced,
    pub integrator: Integrator,
    pub ground: Option<Ground>,
    ws: Workspace,
    tau: Vec<f64>,
    qdd: Vec<f64>,
    fext: Vec<Force>,
    world: Vec<BodyWorld>,
    wrench: Vec<(DVec3, DVec3)>,
}

impl ReducedSim {
    pub fn new(
        model: &Model,
        q: Vec<f64>,
        qd: Vec<f64>,
        solver: Reduced,
        integrator: Integrator,
    ) -> ReducedSim {
        let n = model.bodies.len();
        ReducedSim {
            q,
            qd,
            solver,
            integrator,
            ground: None,
            ws: Workspace::new(model),
            tau: vec![0.0; model.nv],
            qdd: vec![0.0; model.nv],
            fext: vec![Force::ZERO; n],
            world: Vec::with_capacity(n),
            wrench: vec![(DVec3::ZERO, DVec3::ZERO); n],
        }
    }

    /// q̈ at (q, q̇) with the joint damping and the ground, into `self.qdd`.
    fn accel(&mut self, model: &Model, q: &[f64], qd: &[f64]) -> Result<(), String> {
        for (t, v) in self.tau.iter_mut().zip(qd) {
            *t = -model.damping * v;
        }
        let fext: &[Force] = match self.ground {
            Some(g) => {
                world_bodies(model, q, qd, &mut self.world);
                ground_wrenches(model, &self.world, &g, &mut self.wrench);
                for ((f, w), (force, torque)) in
                    self.fext.iter_mut().zip(&self.world).zip(&self.wrench)
                {
                    let rt = w.rot.transpose();
                    *f = Force {
                        ang: rt * (*torque + (w.com - w.origin).cross(*force)),
                        lin: rt * *force,
                    };
                }
                &self.fext
            }
            None => &[],
        };
        match self.solver {
            Reduced::Aba => {
                aba(model, q, qd, &self.tau, fext, &mut self.ws, &mut self.qdd);
                Ok(())
            }
            Reduced::Crba => {
                crba_forward(model, q, qd, &self.tau, fext, &mut self.ws, &mut self.qdd)
            }
        }
    }

    /// One step of `h` seconds.
    pub fn step(&mut self, model: &Model, h: f64) -> Result<(), String> {
        match self.integrator {
            Integrator::SemiImplicitEuler => {
                let (q, qd) = (std::mem::take(&mut self.q), std::mem::take(&mut self.qd));
                let r = self.accel(model, &q, &qd);
                self.q = q;
                self.qd = qd;
                r?;
                for (v, a) in self.qd.iter_mut().zip(&self.qdd) {
                    *v += h * a;
                }
                advance(model, &mut self.q, &self.qd, h);
            }
            Integrator::Rk4 => self.rk4(model, h)?,
        }
        check_rates(
            self.q.iter().chain(&self.qd).copied(),
            self.qd.iter().copied(),
        )
    }

    fn rk4(&mut self, model: &Model, h: f64) -> Result<(), String> {
        let (q0, qd0) = (self.q.clone(), self.qd.clone());
        let mut kq: [Vec<f64>; 4] = std::array::from_fn(|_| vec![0.0; model.nq]);
        let mut kv: [Vec<f64>; 4] = std::array::from_fn(|_| vec![0.0; model.nv]);
        let mut qs = q0.clone();
        let mut vs = qd0.clone();
        for stage in 0..4 {
            if stage > 0 {
                let c = if stage == 3 { h } else { 0.5 * h };
                for i in 0..model.nq {
                    qs[i] = q0[i] + c * kq[stage - 1][i];
                }
                for i in 0..model.nv {
                    vs[i] = qd0[i] + c * kv[stage - 1][i];
                }
                normalise_balls(model, &mut qs);
            }
            self.accel(model, &qs, &vs)?;
            qdot(model, &qs, &vs, &mut kq[stage]);
            kv[stage].copy_from_slice(&self.qdd);
        }
        for i in 0..model.nq {
            self.q[i] = q0[i] + h / 6.0 * (kq[0][i] + 2.0 * kq[1][i] + 2.0 * kq[2][i] + kq[3][i]);
        }
        for i in 0..model.nv {
            self.qd[i] = qd0[i] + h / 6.0 * (kv[0][i] + 2.0 * kv[1][i] + 2.0 * kv[2][i] + kv[3][i]);
        }
        normalise_balls(model, &mut self.q);
        Ok(())
    }

    /// World poses and velocities of the bodies.
    pub fn bodies(&mut self, model: &Model) -> Vec<BodyWorld> {
        let mut out = Vec::with_capacity(model.bodies.len());
        world_bodies(model, &self.q, &self.qd, &mut out);
        out
    }

    /// The joint accelerations at the current state (no damping or ground: for comparisons).
    pub fn qdd_now(&mut self, model: &Model, tau: &[f64]) -> Result<Vec<f64>, String> {
        let mut qdd = vec![0.0; model.nv];
        match self.solver {
            Reduced::Aba => aba(model, &self.q, &self.qd, tau, &[], &mut self.ws, &mut qdd),
            Reduced::Crba => {
                crba_forward(model, &self.q, &self.qd, tau, &[], &mut self.ws, &mut qdd)?
            }
        }
        Ok(qdd)
    }
}

/// `dq/dt` from `q̇` (a ball's quaternion: ½ q ⊗ (ω, 0), ω in the child frame).
pub fn qdot(model: &Model, q: &[f64], qd: &[f64], out: &mut [f64]) {
    for b in &model.bodies {
        match b.joint {
            Joint::Hinge(_) | Joint::Prismatic(_) => out[b.q_index] = qd[b.v_index],
            Joint::Ball => {
                let r = ball_quat(q, b.q_index);
                let w = DQuat::from_xyzw(qd[b.v_index], qd[b.v_index + 1], qd[b.v_index + 2], 0.0);
                let d = r * w;
                let k = b.q_index;
                out[k..k + 4].copy_from_slice(&[0.5 * d.x, 0.5 * d.y, 0.5 * d.z, 0.5 * d.w]);
            }
        }
    }
}

fn normalise_balls(model: &Model, q: &mut [f64]) {
    for b in &model.bodies {
        if b.joint == Joint::Ball {
            let r = ball_quat(q, b.q_index).normalize();
            q[b.q_index..b.q_index + 4].copy_from_slice(&[r.x, r.y, r.z, r.w]);
        }
    }
}

/// `q ← q ⊕ h q̇` on the joints' own spaces (a ball's rotation by the exponential map).
pub fn advance(model: &Model, q: &mut [f64], qd: &[f64], h: f64) {
    for b in &model.bodies {
        let (k, v) = (b.q_index, b.v_index);
        match b.joint {
            Joint::Hinge(_) | Joint::Prismatic(_) => q[k] += h * qd[v],
            Joint::Ball => {
                let r = ball_quat(q, k) * quat_exp(DVec3::new(qd[v], qd[v + 1], qd[v + 2]) * h);
                let r = r.normalize();
                q[k..k + 4].copy_from_slice(&[r.x, r.y, r.z, r.w]);
            }
        }
    }
}

/// A mechanism stepped in maximal coordinates by Baraff's method.
#[derive(Clone, Debug)]
pub struct MaxSim {
    pub state: MaxState,
    pub integrator: Integrator,
    pub stabilise: Stabilise,
    /// Baumgarte's rate β (1/s).
    pub beta: f64,
    pub ground: Option<Ground>,
    /// The largest joint drift (m, rad) seen at the start of a step, from the constraint rows
    /// the step assembles anyway.
    pub max_drift: (f64, f64),
    work: MaxWork,
}

/// Baraff's solver and the per-body scratch of [`MaxSim`] (no allocation per step).
#[derive(Clone, Debug)]
struct MaxWork {
    solver: Baraff,
    f: Vec<(DVec3, DVec3)>,
    acc: Vec<(DVec3, DVec3)>,
    world: Vec<BodyWorld>,
}

impl MaxWork {
    /// Body accelerations at state `s` into `self.acc`: the ground, joint torques and
    /// damping, gravity, and the constraints (with `stab`).
    fn accel(
        &mut self,
        model: &Model,
        s: &MaxState,
        ground: Option<Ground>,
        stab: Stabilise,
        beta: f64,
    ) -> Result<(), String> {
        match ground {
            Some(g) => {
                bodies_of(model, s, &mut self.world);
                ground_wrenches(model, &self.world, &g, &mut self.f);
            }
            None => self
                .f
                .iter_mut()
                .for_each(|x| *x = (DVec3::ZERO, DVec3::ZERO)),
        }
        joint_torques(model, s, &[], model.damping, &mut self.f);
        self.solver
            .accelerations(model, s, &self.f, stab, beta, &mut self.acc)
    }
}

impl MaxSim {
    pub fn new(
        model: &Model,
        state: MaxState,
        integrator: Integrator,
        stabilise: Stabilise,
        beta: f64,
    ) -> MaxSim {
        let n = model.bodies.len();
        MaxSim {
            state,
            integrator,
            stabilise,
            beta,
            ground: None,
            max_drift: (0.0, 0.0),
            work: MaxWork {
                solver: Baraff::new(model),
                f: vec![(DVec3::ZERO, DVec3::ZERO); n],
                acc: vec![(DVec3::ZERO, DVec3::ZERO); n],
                world: Vec::with_capacity(n),
            },
        }
    }

    /// Notes the drift of the rows just assembled for the state at the start of a step.
    fn note_drift(&mut self) {
        let d = self.work.solver.row_drift();
        self.max_drift = (self.max_drift.0.max(d.0), self.max_drift.1.max(d.1));
    }

    pub fn step(&mut self, model: &Model, h: f64) -> Result<(), String> {
        match self.integrator {
            Integrator::SemiImplicitEuler => {
                let (ground, stab, beta) = (self.ground, self.stabilise, self.beta);
                self.work.accel(model, &self.state, ground, stab, beta)?;
                self.note_drift();
                let st = &mut self.state;
                for (i, a) in self.work.acc.iter().enumerate() {
                    st.v[i] += a.0 * h;
                    st.w[i] += a.1 * h;
                    st.x[i] += st.v[i] * h;
                    st.rot[i] = (quat_exp(st.w[i] * h) * st.rot[i]).normalize();
                }
            }
            Integrator::Rk4 => {
                // RK4 on (x, q, v, ω), the quaternions in ℝ⁴ (q̇ = ½ (ω, 0) ⊗ q), normalised
                // at each stage and at the end
                let s0 = self.state.clone();
                let n = s0.x.len();
                // per stage and body: (ẋ, q̇) and (v̇, ω̇)
                let mut kx: Vec<Vec<(DVec3, DQuat)>> = Vec::with_capacity(4);
                let mut kv: Vec<Vec<(DVec3, DVec3)>> = Vec::with_capacity(4);
                let mut s = s0.clone();
                for stage in 0..4 {
                    if stage > 0 {
                        let c = if stage == 3 { h } else { 0.5 * h };
                        for i in 0..n {
                            let (dx, dq) = kx[stage - 1][i];
                            let (dv, dw) = kv[stage - 1][i];
                            s.x[i] = s0.x[i] + dx * c;
                            s.rot[i] = (s0.rot[i] + dq * c).normalize();
                            s.v[i] = s0.v[i] + dv * c;
                            s.w[i] = s0.w[i] + dw * c;
                        }
                    }
                    self.work
                        .accel(model, &s, self.ground, self.stabilise, self.beta)?;
                    if stage == 0 {
                        self.note_drift();
                    }
                    kx.push(
                        (0..n)
                            .map(|i| (s.v[i], quat_rate(s.rot[i], s.w[i])))
                            .collect(),
                    );
                    kv.push(self.work.acc.clone());
                }
                let st = &mut self.state;
                let w6 = h / 6.0;
                for i in 0..n {
                    let (k0, k1, k2, k3) = (kx[0][i], kx[1][i], kx[2][i], kx[3][i]);
                    let (a0, a1, a2, a3) = (kv[0][i], kv[1][i], kv[2][i], kv[3][i]);
                    st.x[i] = s0.x[i] + (k0.0 + k1.0 * 2.0 + k2.0 * 2.0 + k3.0) * w6;
                    st.rot[i] =
                        (s0.rot[i] + (k0.1 + k1.1 * 2.0 + k2.1 * 2.0 + k3.1) * w6).normalize();
                    st.v[i] = s0.v[i] + (a0.0 + a1.0 * 2.0 + a2.0 * 2.0 + a3.0) * w6;
                    st.w[i] = s0.w[i] + (a0.1 + a1.1 * 2.0 + a2.1 * 2.0 + a3.1) * w6;
                }
            }
        }
        if self.stabilise == Stabilise::Post {
            self.work.solver.project(model, &mut self.state)?;
        }
        check_max_state(&self.state)
    }

    pub fn bodies(&self, model: &Model) -> Vec<BodyWorld> {
        let mut out = Vec::with_capacity(model.bodies.len());
        bodies_of(model, &self.state, &mut out);
        out
    }

    /// The joints' drift (m, rad).
    pub fn drift(&mut self, model: &Model) -> (f64, f64) {
        self.work.solver.drift(model, &self.state)
    }

    /// Joint coordinates read from the bodies.
    pub fn reduced(&self, model: &Model) -> (Vec<f64>, Vec<f64>) {
        let (mut q, mut qd) = (vec![0.0; model.nq], vec![0.0; model.nv]);
        reduced_from_max(model, &self.state, &mut q, &mut qd);
        (q, qd)
    }

    /// The joint accelerations at the current state for joint torques `tau` (no damping, no
    /// ground, no stabilisation: for comparisons with the reduced methods).
    pub fn qdd_now(&mut self, model: &Model, tau: &[f64], qd: &[f64]) -> Result<Vec<f64>, String> {
        let w = &mut self.work;
        w.f.iter_mut().for_each(|x| *x = (DVec3::ZERO, DVec3::ZERO));
        joint_torques(model, &self.state, tau, 0.0, &mut w.f);
        w.solver
            .accelerations(model, &self.state, &w.f, Stabilise::None, 0.0, &mut w.acc)?;
        let mut qdd = vec![0.0; model.nv];
        joint_accelerations(model, &self.state, &w.acc, qd, &mut qdd);
        Ok(qdd)
    }
}

/// Fastest rotation a run may reach (rad/s) before it is stopped as a runaway.
pub const MAX_RATE: f64 = 1e4;

/// A state is stopped when a value is not finite or a rotation rate exceeds [`MAX_RATE`].
pub fn check_rates(
    mut all: impl Iterator<Item = f64>,
    rates: impl Iterator<Item = f64>,
) -> Result<(), String> {
    if all.any(|x| !x.is_finite()) {
        return Err("the state is no longer finite".into());
    }
    let fastest = rates.fold(0.0f64, |m, x| m.max(x.abs()));
    if fastest > MAX_RATE {
        return Err(format!(
            "runaway: a body turns at {fastest:.3e} rad/s (more than {MAX_RATE:e})"
        ));
    }
    Ok(())
}

/// [`check_rates`] of a maximal state (every coordinate; the angular velocities as rates).
pub fn check_max_state(s: &MaxState) -> Result<(), String> {
    let all =
        s.x.iter()
            .chain(&s.v)
            .chain(&s.w)
            .flat_map(|v| v.to_array());
    check_rates(all, s.w.iter().flat_map(|v| v.to_array()))
}

/// `dq/dt = ½ (ω, 0) ⊗ q` for a world angular velocity.
fn quat_rate(q: DQuat, w: DVec3) -> DQuat {
    let d = DQuat::from_xyzw(w.x, w.y, w.z, 0.0) * q;
    DQuat::from_xyzw(0.5 * d.x, 0.5 * d.y, 0.5 * d.z, 0.5 * d.w)
}

/// World bodies of a maximal state (the frame origin from the COM).
pub fn bodies_of(model: &Model, s: &MaxState, out: &mut Vec<BodyWorld>) {
    out.clear();
    for (i, b) in model.bodies.iter().enumerate() {
        let rot = DMat3::from_quat(s.rot[i]);
        let origin = s.x[i] - rot * b.com;
        out.push(BodyWorld {
            origin,
            rot,
            com: s.x[i],
            v_origin: s.v[i] + s.w[i].cross(origin - s.x[i]),
            v_com: s.v[i],
            omega: s.w[i],
        });
    }
}

/// Kinetic plus potential energy of bodies (J).
pub fn total_energy(model: &Model, bodies: &[BodyWorld]) -> f64 {
    let (k, p) = energy(model, bodies);
    k + p
}
