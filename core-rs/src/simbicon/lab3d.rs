//! The page's 3D walker (the chapter's second scene, `model=3d`): a [`Walker3d`] on the ragdoll
//! of a clip (the motion library's walk), built from the chapter's parameters by name. The 3D
//! walk takes the parameters the two scenes share — the balance feedback, the ground, the time
//! step, gravity, the fall thresholds, the initial speed, the pushes — and its own rows and
//! gains (the paper's 3D walk, [`Config3d::walk`]); the planar biped's gait, gains, torque limit,
//! rows and frame ablations are not used (the page says so).

use glam::DVec3;
use serde_json::Value;

use super::body3d;
use super::params::PARAMS;
use super::report3d;
use super::walker3d::{Config3d, Push3d, Walker3d};
use crate::articulated::lab::capsule_ends;
use crate::common::bvh;
use crate::common::params::find;
use crate::common::physics::build::{build, BuildOptions};
use crate::common::skeleton::Clip;

/// The parameters of the table the 3D walk reads (the others are the planar biped's).
pub const USED_3D: [&str; 13] = [
    "model",
    "balance_feedback",
    "friction",
    "ground_stiffness",
    "ground_damping",
    "dt",
    "gravity",
    "initial_speed",
    "fall_height",
    "fall_angle",
    "push_force",
    "push_duration",
    "push_direction",
];

/// The 3D configuration of a JSON object of the chapter's parameters (each checked against the
/// table; absent ones at their 3D defaults).
pub fn config_from_json(params_json: &str) -> Result<Config3d, String> {
    let map = super::lab::params_object(params_json)?;
    let mut c = Config3d::walk();
    for (k, x) in &map {
        set_value(&mut c, k, x)?;
    }
    Ok(c)
}

/// Sets the 3D walk's `name` from the table's value `x` (checked against the table); a
/// parameter the 3D walk does not read is accepted and left alone.
fn set_value(c: &mut Config3d, name: &str, x: &Value) -> Result<(), String> {
    let def = find(PARAMS, name).ok_or_else(|| format!("simbicon has no parameter '{name}'"))?;
    if !USED_3D.contains(&name) || name.starts_with("push_") || name == "model" {
        return Ok(());
    }
    let n = match x {
        Value::Bool(b) => f64::from(u8::from(*b)),
        Value::Number(n) => n.as_f64().unwrap_or(f64::NAN),
        _ => return Err(format!("simbicon: {name} = {x} is not a number or a flag")),
    };
    let n = def.check("simbicon", n)?;
    match name {
        "balance_feedback" => c.balance_feedback = n != 0.0,
        "friction" => c.ground.friction = n,
        "ground_stiffness" => c.ground.stiffness = n,
        "ground_damping" => c.ground.damping = n,
        "dt" => c.dt = n,
        "gravity" => c.gravity = n,
        "initial_speed" => c.initial_speed = n,
        "fall_height" => c.fall_height = n,
        "fall_angle" => c.fall_angle = n,
        _ => unreachable!("every used parameter is set above"),
    }
    Ok(())
}

/// The 3D walker of the page.
pub struct Lab3d {
    pub walker: Walker3d,
}

impl Lab3d {
    /// The walker on the ragdoll of the clip `name` (BVH text), with the parameters.
    pub fn from_json(params_json: &str, name: &str, bvh_text: &str) -> Result<Lab3d, String> {
        let config = config_from_json(params_json)?;
        let b = bvh::parse(bvh_text).map_err(|e| format!("{name}: {e}"))?;
        let desc = build(name, &Clip::from_bvh(&b), &BuildOptions::default())?;
        Ok(Lab3d {
            walker: Walker3d::new(config, &desc)?,
        })
    }

    /// Changes a parameter of the running walker (one that does not reset).
    pub fn set(&mut self, name: &str, value_json: &str) -> Result<(), String> {
        let def =
            find(PARAMS, name).ok_or_else(|| format!("simbicon has no parameter '{name}'"))?;
        if def.resets {
            return Err(format!(
                "simbicon: {name} rebuilds the walker: make a new one"
            ));
        }
        let x: Value = serde_json::from_str(value_json)
            .map_err(|e| format!("simbicon: {name} = {value_json}: {e}"))?;
        set_value(&mut self.walker.config, name, &x)
    }

    /// Advances up to `n` steps (fewer once the run has ended); returns the steps taken. The
    /// bodies, centre of mass and distance are then those of the new state (a step computes
    /// them at its start; recomputing them changes nothing of the run), as the CLI's summary.
    pub fn step(&mut self, n: u64) -> u64 {
        let start = self.walker.steps;
        while self.walker.steps - start < n && !self.walker.ended() {
            self.walker.step();
        }
        self.walker.kinematics();
        self.walker.steps - start
    }

    /// A push on the chest from now: `sagittal` (positive forward) and `lateral` (positive to
    /// the character's right) newtons for `duration` seconds.
    pub fn push_now(&mut self, sagittal: f64, lateral: f64, duration: f64) -> Result<(), String> {
        if !(sagittal.is_finite() && lateral.is_finite() && duration.is_finite() && duration > 0.0)
        {
            return Err(format!(
                "simbicon: a push needs finite forces and a positive duration, got ({sagittal}, {lateral}) N for {duration} s"
            ));
        }
        let time = self.walker.time();
        self.walker.config.pushes.push(Push3d {
            time,
            lateral,
            sagittal,
            duration,
            phase: None,
        });
        self.walker.push_start.push(Some(time));
        Ok(())
    }

    /// The bodies' capsules now: per body a, b (world, m) and the radius, 7 numbers.
    pub fn capsules(&self) -> Vec<f64> {
        capsule_ends(&self.walker.body.model, &self.walker.bw)
            .iter()
            .filter(|(_, _, r)| *r > 0.0)
            .flat_map(|(a, b, r)| [a.x, a.y, a.z, b.x, b.y, b.z, *r])
            .collect()
    }

    /// The feet's sole corners now (world, m): 2 × 4 points, xyz.
    pub fn soles(&self) -> Vec<f64> {
        let w = &self.walker;
        (0..2)
            .flat_map(|l| {
                let f = &w.bw[body3d::foot(l)];
                w.body
                    .foot
                    .corners()
                    .map(|c| f.origin + f.rot * c)
                    .into_iter()
                    .flat_map(|p| [p.x, p.y, p.z])
            })
            .collect()
    }

    /// The pelvis's tilt from upright (rad) and its height (m).
    pub fn pelvis(&self) -> [f64; 2] {
        let p = &self.walker.bw[body3d::PELVIS];
        [libm::acos(p.rot.y_axis.y.clamp(-1.0, 1.0)), p.origin.y]
    }

    /// The chest's centre (world, m), where pushes act.
    pub fn chest(&self) -> DVec3 {
        self.walker.bw[body3d::CHEST].com
    }

    /// Each actuated joint's torque now (N·m; a ball joint's: the torque vector's length), in
    /// the order of [`body3d::JOINT_NAMES`].
    pub fn joint_torques(&self) -> Vec<f64> {
        let w = &self.walker;
        body3d::JOINT_BODIES
            .iter()
            .map(|&b| {
                let m = &w.body.model.bodies[b];
                let t = &w.tau[m.v_index..m.v_index + m.joint.nv()];
                t.iter().map(|x| x * x).sum::<f64>().sqrt()
            })
            .collect()
    }

    /// Each actuated joint's torque limit (N·m), in the order of [`body3d::JOINT_NAMES`].
    pub fn limits(&self) -> [f64; 12] {
        let g = &self.walker.config.gains;
        body3d::JOINT_NAMES.map(|n| match n.split('_').next().unwrap_or(n) {
            "waist" => g.waist.limit,
            "neck" => g.neck.limit,
            "shoulder" => g.shoulder.limit,
            "elbow" => g.elbow.limit,
            "hip" => g.hip.limit,
            "knee" => g.knee.limit,
            _ => g.ankle.limit,
        })
    }

    /// The run's summary, as `pantin simbicon run --model 3d` prints it (no wall clock).
    pub fn summary(&self) -> Value {
        report3d::summary(&self.walker)
    }
}
