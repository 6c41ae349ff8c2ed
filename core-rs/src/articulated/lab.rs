//! The chapter's lab: one mechanism, several methods stepped side by side from the same
//! state, and what the page and the CLI read out (energy, joint drift, joint coordinates,
//! body poses, a hash of the state).

use glam::{DMat3, DVec3};

use super::baraff::{MaxState, Stabilise};
use super::dynamics::{energy, world_bodies, BodyWorld};
use super::model::{Joint, Mechanism, Model};
use super::rapier::RapierSim;
use super::sim::{Ground, Integrator, MaxSim, Reduced, ReducedSim};
use super::spatial::axis_angle;
use crate::common::hash::Fnv64;
use crate::common::physics::build::RagdollDesc;

/// A way to simulate the mechanism.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Featherstone's articulated-body algorithm.
    Aba,
    /// Baraff's linear-time Lagrange multipliers.
    Baraff,
    /// The dense joint-space solve (CRBA + Cholesky).
    Crba,
    /// rapier's multibody joints.
    RapierMultibody,
    /// rapier's impulse joints.
    RapierImpulse,
}

impl Method {
    pub const ALL: [Method; 5] = [
        Method::Aba,
        Method::Baraff,
        Method::Crba,
        Method::RapierMultibody,
        Method::RapierImpulse,
    ];
    pub const NAMES: [&'static str; 5] = [
        "aba",
        "baraff",
        "crba",
        "rapier-multibody",
        "rapier-impulse",
    ];
    pub fn name(self) -> &'static str {
        Method::NAMES[self as usize]
    }
    pub fn parse(s: &str) -> Option<Method> {
        let s = s.replace('_', "-");
        Method::NAMES
            .iter()
            .position(|n| *n == s)
            .map(|k| Method::ALL[k])
    }
    /// Whether its joints cannot drift apart (reduced coordinates).
    pub fn reduced(self) -> bool {
        matches!(self, Method::Aba | Method::Crba | Method::RapierMultibody)
    }
}

/// What to simulate and how.
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    pub dt: f64,
    pub integrator: Integrator,
    pub stabilise: Stabilise,
    /// Baumgarte's β (1/s).
    pub beta: f64,
    pub ground: Option<Ground>,
    /// Angle the root joint starts at (rad): about its hinge axis, or for a ball joint about z
    /// and then a third of it about x (so that a ball chain swings out of plane).
    pub initial_angle: f64,
    /// rapier's solver iterations.
    pub iterations: usize,
}

impl Default for Config {
    fn default() -> Config {
        Config {
            dt: 1e-3,
            integrator: Integrator::SemiImplicitEuler,
            stabilise: Stabilise::Baumgarte,
            beta: 20.0,
            ground: None,
            initial_angle: 1.0,
            iterations: 4,
        }
    }
}

enum Runner {
    Reduced(ReducedSim),
    Max(MaxSim),
    Rapier(Box<RapierSim>),
}

/// One method's run.
pub struct Run {
    pub method: Method,
    runner: Runner,
    /// Energy at the start (J).
    pub e0: f64,
    /// Largest joint drift seen (m, rad).
    pub max_drift: (f64, f64),
    /// Why it stopped (a non-finite state), if it did.
    pub failed: Option<String>,
    pub steps: u64,
}

/// A read-out of one run.
#[derive(Clone, Debug, PartialEq)]
pub struct Readout {
    pub method: Method,
    pub energy: f64,
    /// `(E − E₀) / |E₀|` (E₀ nonzero), else `E − E₀`.
    pub energy_drift: f64,
    /// Current joint drift: anchor separation (m), hinge-axis misalignment (rad).
    pub drift: (f64, f64),
    pub max_drift: (f64, f64),
    pub failed: Option<String>,
}

/// The lab.
pub struct Lab {
    pub model: Model,
    pub config: Config,
    pub runs: Vec<Run>,
    /// The initial reduced state.
    pub q0: Vec<f64>,
    pub qd0: Vec<f64>,
}

/// The initial coordinates of [`Config::initial_angle`].
pub fn initial_q(model: &Model, angle: f64) -> Vec<f64> {
    let mut q = model.zero_q();
    if let Some(b) = model.bodies.first() {
        match b.joint {
            Joint::Hinge(_) | Joint::Prismatic(_) => q[b.q_index] = angle,
            Joint::Ball => {
                let r = axis_angle(DVec3::Z, angle) * axis_angle(DVec3::X, angle / 3.0);
                let r = glam::DQuat::from_mat3(&r).normalize();
                q[b.q_index..b.q_index + 4].copy_from_slice(&[r.x, r.y, r.z, r.w]);
            }
        }
    }
    q
}

impl Lab {
    /// A lab on `model` running `methods` from the initial state of `config`.
    pub fn new(model: Model, config: Config, methods: &[Method]) -> Result<Lab, String> {
        if !(config.dt.is_finite() && config.dt > 0.0) {
            return Err(format!("dt must be positive, got {}", config.dt));
        }
        let q0 = initial_q(&model, config.initial_angle);
        let qd0 = vec![0.0; model.nv];
        let mut lab = Lab {
            model,
            config,
            runs: Vec::new(),
            q0,
            qd0,
        };
        for &m in methods {
            lab.add(m)?;
        }
        Ok(lab)
    }

    /// A chain or tree.
    pub fn mechanism(
        m: &Mechanism,
        ball: bool,
        gravity: f64,
        damping: f64,
        config: Config,
        methods: &[Method],
    ) -> Result<Lab, String> {
        let mut model = Model::mechanism(m, ball, gravity);
        model.damping = damping;
        Lab::new(model, config, methods)
    }

    /// The ragdoll chapter's skeleton hanging from its root.
    pub fn skeleton(
        desc: &RagdollDesc,
        gravity: f64,
        damping: f64,
        config: Config,
        methods: &[Method],
    ) -> Result<Lab, String> {
        let mut model = Model::skeleton(desc, gravity, 0.3);
        model.damping = damping;
        Lab::new(model, config, methods)
    }

    fn start_bodies(&self) -> Vec<BodyWorld> {
        let mut b = Vec::new();
        world_bodies(&self.model, &self.q0, &self.qd0, &mut b);
        b
    }

    /// Adds a run of `method` from the initial state.
    pub fn add(&mut self, method: Method) -> Result<(), String> {
        let c = &self.config;
        let runner = match method {
            Method::Aba | Method::Crba => {
                let solver = if method == Method::Aba {
                    Reduced::Aba
                } else {
                    Reduced::Crba
                };
                let mut s = ReducedSim::new(
                    &self.model,
                    self.q0.clone(),
                    self.qd0.clone(),
                    solver,
                    c.integrator,
                );
                s.ground = c.ground;
                Runner::Reduced(s)
            }
            Method::Baraff => {
                let st = MaxState::from_bodies(&self.start_bodies());
                let mut s = MaxSim::new(&self.model, st, c.integrator, c.stabilise, c.beta);
                s.ground = c.ground;
                Runner::Max(s)
            }
            Method::RapierMultibody | Method::RapierImpulse => {
                let mut s = RapierSim::new(
                    &self.model,
                    &self.q0,
                    &self.start_bodies(),
                    method == Method::RapierMultibody,
                    c.dt,
                    c.iterations,
                )?;
                s.ground = c.ground;
                Runner::Rapier(Box::new(s))
            }
        };
        let e0 = {
            let (k, p) = energy(&self.model, &self.start_bodies());
            k + p
        };
        self.runs.push(Run {
            method,
            runner,
            e0,
            max_drift: (0.0, 0.0),
            failed: None,
            steps: 0,
        });
        Ok(())
    }

    /// Steps run `k` by `n` steps (a failed run stays where it failed).
    pub fn step_run(&mut self, k: usize, n: u64) {
        let dt = self.config.dt;
        let model = &self.model;
        let Some(run) = self.runs.get_mut(k) else {
            return;
        };
        for _ in 0..n {
            if run.failed.is_some() {
                return;
            }
            let r = match &mut run.runner {
                Runner::Reduced(s) => s.step(model, dt),
                Runner::Max(s) => {
                    let r = s.step(model, dt);
                    let d = s.max_drift;
                    run.max_drift = (run.max_drift.0.max(d.0), run.max_drift.1.max(d.1));
                    r
                }
                Runner::Rapier(s) => s.step(model),
            };
            match r {
                Ok(()) => run.steps += 1,
                Err(e) => {
                    let advice = match run.method {
                        Method::RapierMultibody | Method::RapierImpulse => {
                            "lower dt or raise rapier's iterations"
                        }
                        Method::Baraff => {
                            "lower dt (keep β·dt well below 1), choose RK4, or add joint damping"
                        }
                        _ => "lower dt, choose RK4, or add joint damping",
                    };
                    run.failed = Some(format!(
                        "{} stopped at t = {:.3} s (step {}): {e}. The integration is unstable \
                         here: {advice}.",
                        run.method.name(),
                        run.steps as f64 * dt,
                        run.steps + 1
                    ))
                }
            }
        }
    }

    /// Steps every run by `n` steps.
    pub fn step(&mut self, n: u64) {
        for k in 0..self.runs.len() {
            self.step_run(k, n);
        }
    }

    /// Body world poses of run `k`.
    pub fn bodies(&mut self, k: usize) -> Vec<BodyWorld> {
        let model = &self.model;
        match &mut self.runs[k].runner {
            Runner::Reduced(s) => s.bodies(model),
            Runner::Max(s) => s.bodies(model),
            Runner::Rapier(s) => s.bodies(model),
        }
    }

    /// Joint coordinates and rates of run `k`.
    pub fn coordinates(&self, k: usize) -> (Vec<f64>, Vec<f64>) {
        match &self.runs[k].runner {
            Runner::Reduced(s) => (s.q.clone(), s.qd.clone()),
            Runner::Max(s) => s.reduced(&self.model),
            Runner::Rapier(s) => s.reduced(&self.model),
        }
    }

    /// Joint drift of run `k` now (m, rad): Baraff's and rapier's impulse joints can drift.
    pub fn drift(&mut self, k: usize) -> (f64, f64) {
        let model = &self.model;
        match &mut self.runs[k].runner {
            Runner::Max(s) => s.drift(model),
            Runner::Rapier(s) => s.drift(model),
            Runner::Reduced(_) => (0.0, 0.0),
        }
    }

    pub fn readout(&mut self, k: usize) -> Readout {
        let bodies = self.bodies(k);
        let (ke, pe) = energy(&self.model, &bodies);
        let e = ke + pe;
        let drift = self.drift(k);
        let run = &mut self.runs[k];
        if !run.method.reduced() {
            run.max_drift = (run.max_drift.0.max(drift.0), run.max_drift.1.max(drift.1));
        }
        Readout {
            method: run.method,
            energy: e,
            energy_drift: if run.e0.abs() > 1e-12 {
                (e - run.e0) / run.e0.abs()
            } else {
                e - run.e0
            },
            drift,
            max_drift: run.max_drift,
            failed: run.failed.clone(),
        }
    }

    /// FNV-1a 64 of run `k`'s joint coordinates and rates (bit patterns).
    pub fn hash(&self, k: usize) -> u64 {
        let (q, qd) = self.coordinates(k);
        let mut h = Fnv64::new();
        for x in q.iter().chain(&qd) {
            h.write_f64(*x);
        }
        h.value()
    }

    /// Simulated time of run `k` (s).
    pub fn time(&self, k: usize) -> f64 {
        self.runs[k].steps as f64 * self.config.dt
    }
}

/// World end points of each body's capsule (for drawing and for the CLI's poses).
pub fn capsule_ends(model: &Model, bodies: &[BodyWorld]) -> Vec<(DVec3, DVec3, f64)> {
    model
        .bodies
        .iter()
        .zip(bodies)
        .map(|(b, w)| {
            (
                w.origin + w.rot * b.shape.0,
                w.origin + w.rot * b.shape.1,
                b.shape.2,
            )
        })
        .collect()
}

/// A rotation matrix as a unit quaternion (x, y, z, w).
pub fn quat_of(m: &DMat3) -> [f64; 4] {
    let q = glam::DQuat::from_mat3(m).normalize();
    [q.x, q.y, q.z, q.w]
}
