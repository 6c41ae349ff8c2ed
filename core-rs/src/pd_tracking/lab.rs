//! The PD tracking lab: a ragdoll (rapier3d, built by [`crate::ragdoll`]) whose joints track
//! a clip, with explicit PD torques or rapier's motors, and the root held by the hand of god
//! or left physical. One `PdLab` is what the CLI (`pantin pd_tracking track`) and the WASM façade
//! (`PdTrackerJs`) run, so both give the same trajectory and hash.
//!
//! One step (dt):
//! 1. the mocap targets at the current time t (θd, θ̇d of every joint, the root's pose and
//!    velocity);
//! 2. explicit: τ of every joint from the bodies' state now ([`Controller::torques`]),
//!    applied as +τ on the child and −τ on the parent; motors: the same kp, kd and target
//!    handed to rapier's joint motors, which the solver meets implicitly;
//! 3. hand of god: a PD force and torque on the root body ([`Controller::root_wrench`]);
//! 4. rapier steps dt; t += dt; the joint-angle errors of the new state are recorded and
//!    the state's bits are hashed.
//!
//! A state with a non-finite number, a body faster than [`RUNAWAY_SPEED`] or spinning faster
//! than [`RUNAWAY_SPIN`] stops the lab with a message (explicit PD past its dt limit).

use super::controller::{BodyState, Controller};
use super::engine::{Engine, MotorTarget};
use super::gains::{explicit_dt_limit, JointGroup};
use super::metrics::TrackingStats;
use super::params::{Mode, PdParams, Root};
use super::pd::{motor_axis_limit, Dof};
use super::reference::Reference;
use crate::common::bvh::Bvh;
use crate::common::hash::Fnv64;
use crate::ragdoll::Formulation;

/// A body faster than this (m/s) is a blow-up.
pub const RUNAWAY_SPEED: f64 = 100.0;
/// A body spinning faster than this (rad/s) is a blow-up.
pub const RUNAWAY_SPIN: f64 = 500.0;

/// The lab (see the module documentation).
pub struct PdLab {
    pub params: PdParams,
    bvh: Bvh,
    motors_on: bool,
    /// Motor targets of the last step (per joint, joint-frame angles and velocities).
    targets: Vec<MotorTarget>,
    pub reference: Reference,
    pub controller: Controller,
    engine: Engine,
    states: Vec<BodyState>,
    t: f64,
    t0: f64,
    steps: u64,
    stats: TrackingStats,
    /// Mean |τ| per group in the last step (N·m).
    torque: [f64; 9],
    hash: Fnv64,
    exploded: Option<String>,
    root_min: f64,
    warnings: Vec<String>,
}

impl PdLab {
    /// A lab tracking `bvh` (metres and Y-up after unit detection).
    pub fn new(bvh: &Bvh, params: PdParams) -> Result<PdLab, String> {
        let reference = Reference::from_bvh(bvh)?;
        let (engine, controller, warnings) = Self::build(bvh, &reference, &params)?;
        let mut lab = PdLab {
            params,
            bvh: bvh.clone(),
            motors_on: false,
            targets: Vec::new(),
            reference,
            controller,
            engine,
            states: Vec::new(),
            t: 0.0,
            t0: 0.0,
            steps: 0,
            stats: TrackingStats::new(),
            torque: [0.0; 9],
            hash: Fnv64::new(),
            exploded: None,
            root_min: f64::INFINITY,
            warnings,
        };
        lab.restart_at(0.0);
        Ok(lab)
    }

    fn build(
        bvh: &Bvh,
        reference: &Reference,
        params: &PdParams,
    ) -> Result<(Engine, Controller, Vec<String>), String> {
        let formulation = if params.multibody {
            Formulation::Multibody
        } else {
            Formulation::Impulse
        };
        let (engine, bodies, joints, warnings) = Engine::new(bvh, formulation)?;
        let build = reference.fk(&reference.pose_at(0.0, params.looped));
        let controller = Controller::new(bodies, joints, &build, params)?;
        Ok((engine, controller, warnings))
    }

    /// Sets a parameter by name (see [`PdParams::set`]); gains are recomputed at once, a
    /// new formulation rebuilds the ragdoll (and restarts it).
    pub fn set_param(&mut self, name: &str, v: f64) -> Result<Option<String>, String> {
        let before = self.params;
        let n = self.params.set(name, v)?;
        if self.params.multibody != before.multibody {
            // a new formulation is a new ragdoll: check it builds before restarting on it
            if let Err(e) = Self::build(&self.bvh, &self.reference, &self.params) {
                self.params = before;
                return Err(e);
            }
            self.restart_at(0.0);
        }
        self.controller.set_gains(&self.params);
        Ok(n)
    }

    /// Back to the start: the ragdoll on the mocap at time 0, with its velocities.
    pub fn reset(&mut self) {
        self.restart_at(0.0);
    }

    /// The ragdoll on the mocap pose and velocities at `t`; statistics and hash restart.
    ///
    /// The rapier world is built anew: moving the old bodies back would keep rapier's contact
    /// and warm-start caches and its motors of the previous run, and a restarted run would
    /// then differ from a new lab's (it did: motors, physical root, dt 1/60 s gave a new hash
    /// after every restart). A reset is the start of a run, the same bits every time.
    pub fn restart_at(&mut self, t: f64) {
        let t = if t.is_finite() { t.max(0.0) } else { 0.0 };
        match Self::build(&self.bvh, &self.reference, &self.params) {
            Ok((e, c, w)) => {
                self.engine = e;
                self.controller = c;
                self.warnings = w;
                self.motors_on = false;
            }
            // it built before from the same inputs; keep the old world if it ever does not
            Err(e) => self
                .warnings
                .push(format!("restart kept the previous world: {e}")),
        }
        let w = self.reference.world_targets(t, self.params.looped);
        let s = self.controller.states_from(&w);
        let set = self.engine.set_states(&s);
        self.engine.states(&mut self.states);
        self.t = t;
        self.t0 = t;
        self.steps = 0;
        self.stats = TrackingStats::new();
        self.torque = [0.0; 9];
        self.hash = Fnv64::new();
        self.exploded = set.err();
        self.root_min = self.root_height();
    }

    /// Advances up to `n` steps (none once exploded); returns the steps taken.
    pub fn step(&mut self, n: u64) -> u64 {
        for k in 0..n {
            if self.exploded.is_some() {
                return k;
            }
            self.step_once();
        }
        n
    }

    fn step_once(&mut self) {
        let p = self.params;
        let w = self.reference.world_targets(self.t, p.looped);
        let tq = self.controller.torques(&self.states, &w, p.velocity_target);
        self.engine.clear_forces();
        let mut sum = [0.0; 9];
        let mut count = [0u32; 9];
        match p.mode {
            Mode::Explicit => {
                if self.motors_on {
                    self.engine.motors_off();
                    self.motors_on = false;
                }
                for (k, (j, tau)) in self.controller.joints.iter().zip(&tq.joint).enumerate() {
                    self.engine.joint_torque(k, *tau);
                    let g = j.info.group.index();
                    sum[g] += tau.length();
                    count[g] += 1;
                }
            }
            Mode::Motors => {
                self.targets.clear();
                for k in 0..self.controller.joints.len() {
                    let g = self.controller.joints[k].gains;
                    let t = self
                        .engine
                        .set_motor(&self.controller, k, &w, &g, p.velocity_target);
                    self.targets.push(t);
                }
                self.motors_on = true;
            }
        }
        if p.root == Root::HandOfGod {
            let (f, m) =
                self.controller
                    .root_wrench(&self.states, &w, p.root_omega, p.gravity, p.dt);
            self.engine.root_wrench(f, m);
        }
        if let Err(e) = self.engine.step(p.dt, p.gravity) {
            self.exploded = Some(e);
            return;
        }
        self.engine.states(&mut self.states);
        if p.mode == Mode::Motors {
            // the motors' spring and damper at the end of the step, as rapier measures the
            // angles (2·asin of the joint-frame quaternion's components), each axis clamped to
            // the motor's torque limit as rapier clamps its impulse
            for (k, j) in self.controller.joints.iter().enumerate() {
                let (q, w_rel) = self.engine.joint_state(k);
                let q = if q.w < 0.0 { -q } else { q };
                let t = self.targets[k];
                let axes: &[usize] = if matches!(j.dof, Dof::Ball) {
                    &[0, 1, 2]
                } else {
                    &[0]
                };
                let per_axis = motor_axis_limit(j.dof, j.gains.tau_max);
                let mut tau2 = 0.0;
                for &i in axes {
                    let angle = 2.0 * libm::asin(q.to_array()[i].clamp(-1.0, 1.0));
                    let ti = j.gains.kp * (t.angle[i] - angle)
                        + j.gains.kd * (t.velocity[i] - w_rel.to_array()[i]);
                    let ti = ti.max(-per_axis).min(per_axis);
                    tau2 += ti * ti;
                }
                let g = j.info.group.index();
                sum[g] += tau2.sqrt();
                count[g] += 1;
            }
        }
        for g in 0..9 {
            self.torque[g] = if count[g] > 0 {
                sum[g] / count[g] as f64
            } else {
                f64::NAN
            };
        }
        self.t += p.dt;
        self.steps += 1;
        let w = self.reference.world_targets(self.t, p.looped);
        let e = self.controller.torques(&self.states, &w, p.velocity_target);
        self.stats.begin_sample();
        for (j, err) in self.controller.joints.iter().zip(&e.error) {
            self.stats.add(j.info.group, err.to_degrees());
        }
        for s in &self.states {
            for x in [s.position, s.linvel, s.angvel] {
                for c in x.to_array() {
                    self.hash.write_f64(c);
                }
            }
            for c in s.rotation.to_array() {
                self.hash.write_f64(c);
            }
        }
        self.root_min = self.root_min.min(self.root_height());
        self.exploded = self.check();
    }

    fn check(&self) -> Option<String> {
        if let Some(e) = self.engine.explosion() {
            return Some(e);
        }
        for (b, s) in self.states.iter().enumerate() {
            let finite = s.position.is_finite()
                && s.rotation.is_finite()
                && s.linvel.is_finite()
                && s.angvel.is_finite();
            let body = &self.controller.bodies[b];
            let name = &self.reference.skeleton.joints[body.joint].name;
            if !finite {
                return Some(format!(
                    "non-finite state of body '{name}' at t = {:.4} s",
                    self.t
                ));
            }
            if s.linvel.length() > RUNAWAY_SPEED {
                return Some(format!(
                    "body '{name}' runs away at {:.0} m/s (t = {:.4} s)",
                    s.linvel.length(),
                    self.t
                ));
            }
            if s.angvel.length() > RUNAWAY_SPIN {
                return Some(format!(
                    "body '{name}' spins at {:.0} rad/s (t = {:.4} s)",
                    s.angvel.length(),
                    self.t
                ));
            }
        }
        None
    }

    /// The joint with the smallest explicit-PD dt limit, and the limit (s).
    pub fn worst_dt_limit(&self) -> Option<(String, f64, f64)> {
        self.controller
            .joints
            .iter()
            .map(|j| {
                (
                    j.info.name.clone(),
                    explicit_dt_limit(&j.gains, j.inertia),
                    j.gains.kd,
                )
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }

    /// A sentence on the explicit-PD stability limit with the current gains and dt.
    pub fn stability_hint(&self) -> String {
        match self.worst_dt_limit() {
            Some((name, lim, kd)) => format!(
                "Explicit PD is stable for dt < 4/(kd/I + √((kd/I)² + 4kp/I)): {:.3} ms at joint '{name}' (kd = {kd:.3} N·m·s/rad); dt is {:.3} ms.",
                1000.0 * lim,
                1000.0 * self.params.dt
            ),
            None => String::new(),
        }
    }

    pub fn time(&self) -> f64 {
        self.t
    }
    pub fn steps(&self) -> u64 {
        self.steps
    }
    pub fn exploded(&self) -> Option<&str> {
        self.exploded.as_deref()
    }
    pub fn stats(&self) -> &TrackingStats {
        &self.stats
    }
    pub fn hash(&self) -> &Fnv64 {
        &self.hash
    }
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }
    pub fn engine(&self) -> &Engine {
        &self.engine
    }
    pub fn states(&self) -> &[BodyState] {
        &self.states
    }
    /// Mean |τ| per group in the last step (N·m; NaN for groups without joints).
    pub fn torques_last(&self) -> [f64; 9] {
        self.torque
    }
    /// Height (m) of the root joint.
    pub fn root_height(&self) -> f64 {
        if self.states.is_empty() {
            return 0.0;
        }
        self.controller.root_position(&self.states).y
    }
    /// Lowest root height since the start (m).
    pub fn root_min(&self) -> f64 {
        self.root_min
    }
    /// The mocap's height of the root at the current time (m).
    pub fn target_root_height(&self) -> f64 {
        let w = self.reference.world_targets(self.t, self.params.looped);
        w.pose.position[self.controller.bodies[self.controller.root].joint].y
    }

    /// Groups that have at least one joint, in [`JointGroup::ALL`] order.
    pub fn groups(&self) -> Vec<JointGroup> {
        JointGroup::ALL
            .into_iter()
            .filter(|g| self.controller.joints.iter().any(|j| j.info.group == *g))
            .collect()
    }

    /// The per-joint gains as JSON rows.
    pub fn gains_json(&self) -> serde_json::Value {
        serde_json::Value::Array(
            self.controller
                .joints
                .iter()
                .map(|j| {
                    serde_json::json!({
                        "name": j.info.name,
                        "group": j.info.group.name(),
                        "kind": if matches!(j.dof, Dof::Ball) { "ball" } else { "hinge" },
                        "kp": j.gains.kp,
                        "kd": j.gains.kd,
                        "tau_max": j.gains.tau_max,
                        "inertia": j.inertia,
                        "dt_limit": explicit_dt_limit(&j.gains, j.inertia),
                    })
                })
                .collect(),
        )
    }

    /// What `pantin pd_tracking track` prints: parameters, errors per group, root heights, hash.
    pub fn summary(&self) -> serde_json::Value {
        let mut groups = serde_json::Map::new();
        for g in self.groups() {
            groups.insert(
                g.name().into(),
                serde_json::json!({
                    "mean_deg": self.stats.mean(g),
                    "max_deg": self.stats.max(g),
                    "last_deg": self.stats.last(g),
                    "torque_last": num(self.torque[g.index()]),
                    "joints": self.controller.joints.iter().filter(|j| j.info.group == g).count(),
                }),
            );
        }
        serde_json::json!({
            "mode": self.params.mode.name(),
            "root": self.params.root.name(),
            "formulation": if self.params.multibody { "multibody" } else { "impulse" },
            "dt": self.params.dt,
            "steps": self.steps,
            "t": self.t,
            "start": self.t0,
            "mean_error_deg": self.stats.mean_all(),
            "groups": groups,
            "root_height": self.root_height(),
            "root_height_min": self.root_min,
            "root_height_target": self.target_root_height(),
            "total_mass": self.controller.total_mass,
            "exploded": self.exploded,
            "hash": self.hash.hex(),
            "warnings": self.warnings,
        })
    }
}

fn num(x: f64) -> serde_json::Value {
    if x.is_finite() {
        serde_json::json!(x)
    } else {
        serde_json::Value::Null
    }
}
