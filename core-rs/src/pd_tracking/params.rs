//! Parameters of the PD tracking lab, addressed by name: the WASM façade, the CLI's
//! `--params` JSON and the chapter's sliders all use the names of [`param_names`].

use super::gains::{GroupScale, JointGroup, SCALE_RANGE};
use crate::common::params::{ParamDef, LIBRARY};

/// How joint torques are produced.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// τ computed from the state at the start of the step and applied as a torque pair
    /// (slide 26): needs dt below [`super::gains::explicit_dt_limit`].
    Explicit,
    /// rapier's joint motors: the same kp and kd as stiffness and damping, solved inside the
    /// constraint solver with the new velocities (implicit in the spring and damper), stable
    /// at any dt.
    Motors,
}

/// How the root (pelvis) is held.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Root {
    /// A virtual PD force and torque pull the root toward the mocap root ("hand of god").
    HandOfGod,
    /// Nothing holds it: the ragdoll falls unless the joint torques balance it.
    Physical,
}

impl Mode {
    pub fn name(self) -> &'static str {
        match self {
            Mode::Explicit => "explicit",
            Mode::Motors => "motors",
        }
    }
    pub fn parse(s: &str) -> Option<Mode> {
        match s {
            "explicit" => Some(Mode::Explicit),
            "motors" => Some(Mode::Motors),
            _ => None,
        }
    }
}

impl Root {
    pub fn name(self) -> &'static str {
        match self {
            Root::HandOfGod => "hand_of_god",
            Root::Physical => "physical",
        }
    }
    pub fn parse(s: &str) -> Option<Root> {
        match s {
            "hand_of_god" => Some(Root::HandOfGod),
            "physical" => Some(Root::Physical),
            _ => None,
        }
    }
}

/// Every parameter of the lab.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PdParams {
    /// `mode`: 0 explicit PD torques, 1 rapier motors. Default explicit.
    pub mode: Mode,
    /// `root`: 0 hand of god, 1 physical. Default hand of god.
    pub root: Root,
    /// `formulation`: 0 impulse joints (maximal coordinates), 1 multibody (reduced
    /// coordinates); changing it rebuilds the ragdoll. Default impulse.
    pub multibody: bool,
    /// `dt`: fixed step (s), [`DT_RANGE`]. Default 1/2000 s (explicit PD at the default
    /// gains tracks the walk within 5° there; see `tests/pd_track.rs`).
    pub dt: f64,
    /// `gravity` (m/s², along −y), 0..=30. Default 9.81.
    pub gravity: f64,
    /// `looped`: the clip loops with root motion (1) or holds its last frame (0). Default 1.
    pub looped: bool,
    /// `velocity_target`: 1 damps toward the mocap's rate, kd·(θ̇d − θ̇); 0 is the slide's
    /// −kd·θ̇. Default 1.
    pub velocity_target: bool,
    /// `root_omega`: natural frequency (rad/s) of the hand of god, for the whole body's mass
    /// and inertia (kp = ω²·M, kd = 2ω·M; the same for the torque with the inertia),
    /// 0..=100. Default 10.
    pub root_omega: f64,
    /// `kp_<group>`, `kd_<group>`, `tau_<group>`: multipliers of the group's mass-scaled
    /// defaults ([`super::gains`]), [`SCALE_RANGE`]. Default 1.
    pub scale: [GroupScale; 9],
}

/// Range of `dt` (s).
pub const DT_RANGE: (f64, f64) = (1.0 / 8000.0, 1.0 / 20.0);
/// Range of `gravity` (m/s²).
pub const GRAVITY_RANGE: (f64, f64) = (0.0, 30.0);
/// Range of `root_omega` (rad/s), the hand of god's stiffness.
pub const ROOT_OMEGA_RANGE: (f64, f64) = (0.0, 100.0);

impl Default for PdParams {
    fn default() -> Self {
        PdParams {
            mode: Mode::Explicit,
            root: Root::HandOfGod,
            multibody: false,
            dt: 1.0 / 2000.0,
            gravity: 9.81,
            looped: true,
            velocity_target: true,
            root_omega: 10.0,
            scale: [GroupScale::default(); 9],
        }
    }
}

/// The scalar names, then `kp_<g>`, `kd_<g>`, `tau_<g>` for every group.
pub fn param_names() -> Vec<String> {
    let mut v: Vec<String> = [
        "mode",
        "root",
        "formulation",
        "dt",
        "gravity",
        "looped",
        "velocity_target",
        "root_omega",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for g in JointGroup::ALL {
        for k in ["kp", "kd", "tau"] {
            v.push(format!("{k}_{}", g.name()));
        }
    }
    v
}

fn clamp(name: &str, v: f64, lo: f64, hi: f64) -> (f64, Option<String>) {
    if v < lo {
        (lo, Some(format!("{name} = {v} is below {lo}: set to {lo}")))
    } else if v > hi {
        (hi, Some(format!("{name} = {v} is above {hi}: set to {hi}")))
    } else {
        (v, None)
    }
}

impl PdParams {
    /// Sets `name` to `v`: out-of-range values are clamped (the notice says so); an
    /// unknown name or a non-finite value is an error and changes nothing.
    pub fn set(&mut self, name: &str, v: f64) -> Result<Option<String>, String> {
        if !v.is_finite() {
            return Err(format!("{name}: {v} is not a finite number"));
        }
        let code = |n: f64| -> Result<u32, String> {
            if n == 0.0 || n == 1.0 {
                Ok(n as u32)
            } else {
                Err(format!("{name}: expected 0 or 1, got {n}"))
            }
        };
        match name {
            "mode" => {
                self.mode = if code(v)? == 0 {
                    Mode::Explicit
                } else {
                    Mode::Motors
                }
            }
            "root" => {
                self.root = if code(v)? == 0 {
                    Root::HandOfGod
                } else {
                    Root::Physical
                }
            }
            "formulation" => self.multibody = code(v)? == 1,
            "looped" => self.looped = code(v)? == 1,
            "velocity_target" => self.velocity_target = code(v)? == 1,
            "dt" => {
                let (x, n) = clamp(name, v, DT_RANGE.0, DT_RANGE.1);
                self.dt = x;
                return Ok(n);
            }
            "gravity" => {
                let (x, n) = clamp(name, v, GRAVITY_RANGE.0, GRAVITY_RANGE.1);
                self.gravity = x;
                return Ok(n);
            }
            "root_omega" => {
                let (x, n) = clamp(name, v, ROOT_OMEGA_RANGE.0, ROOT_OMEGA_RANGE.1);
                self.root_omega = x;
                return Ok(n);
            }
            _ => {
                let bad = || {
                    format!(
                        "unknown PD parameter '{name}' (known: {})",
                        param_names().join(", ")
                    )
                };
                let (k, g) = name.split_once('_').ok_or_else(bad)?;
                let g = JointGroup::parse(g).ok_or_else(bad)?;
                let (x, n) = clamp(name, v, SCALE_RANGE.0, SCALE_RANGE.1);
                let s = &mut self.scale[g.index()];
                match k {
                    "kp" => s.kp = x,
                    "kd" => s.kd = x,
                    "tau" => s.tau = x,
                    _ => return Err(bad()),
                }
                return Ok(n);
            }
        }
        Ok(None)
    }

    /// The value of `name` (codes for the enums and booleans).
    pub fn get(&self, name: &str) -> Result<f64, String> {
        Ok(match name {
            "mode" => (self.mode == Mode::Motors) as u32 as f64,
            "root" => (self.root == Root::Physical) as u32 as f64,
            "formulation" => self.multibody as u32 as f64,
            "looped" => self.looped as u32 as f64,
            "velocity_target" => self.velocity_target as u32 as f64,
            "dt" => self.dt,
            "gravity" => self.gravity,
            "root_omega" => self.root_omega,
            _ => {
                let bad = || format!("unknown PD parameter '{name}'");
                let (k, g) = name.split_once('_').ok_or_else(bad)?;
                let g = JointGroup::parse(g).ok_or_else(bad)?;
                let s = &self.scale[g.index()];
                match k {
                    "kp" => s.kp,
                    "kd" => s.kd,
                    "tau" => s.tau,
                    _ => return Err(bad()),
                }
            }
        })
    }
}

const MODE_OPTIONS: [&str; 2] = ["explicit", "motors"];
const ROOT_OPTIONS: [&str; 2] = ["hand_of_god", "physical"];

/// The pd_tracking chapter's parameters, as the page's panel and the URL show them (the only
/// definition of their names, units, ranges and defaults; labels are in
/// `web/src/demos/pd_tracking/meta.ts`).
pub const PARAMS: &[ParamDef] = &[
    ParamDef::choice("clip", &LIBRARY, "walk", "Clip").resetting(),
    ParamDef::choice("mode", &MODE_OPTIONS, "explicit", "Torques: explicit: τ from the state at the start of the step; motors: the same spring and damper solved with the new velocities"),
    ParamDef::choice("root", &ROOT_OPTIONS, "hand_of_god", "Root"),
    ParamDef::log("dt", "s", DT_RANGE.0, DT_RANGE.1, 0.0005, "Time step"),
    ParamDef::float("gravity", "m/s²", GRAVITY_RANGE.0, GRAVITY_RANGE.1, 0.01, 9.81, "Gravity"),
    ParamDef::flag("velocity_target", true, "Damp toward θ̇d: on: kd·(θ̇d − θ̇); off: the slide’s −kd·θ̇"),
    ParamDef::float("root_omega", "rad/s", ROOT_OMEGA_RANGE.0, ROOT_OMEGA_RANGE.1, 0.1, 10.0, "Hand-of-god ω"),
    ParamDef::flag("ghost", true, "Show the mocap ghost"),
    ParamDef::float("kp_hips", "×", SCALE_RANGE.0, SCALE_RANGE.1, 0.01, 1.0, "Kp scale: multiplies kp = ω²·I (I: inertia of what the joint moves)"),
    ParamDef::float("kd_hips", "×", SCALE_RANGE.0, SCALE_RANGE.1, 0.01, 1.0, "Kd scale: multiplies kd = 2ζω·I"),
    ParamDef::float("tau_hips", "×", SCALE_RANGE.0, SCALE_RANGE.1, 0.01, 1.0, "Torque limit scale: multiplies τmax (N·m per kg of body mass × mass)"),
    ParamDef::float("kp_knees", "×", SCALE_RANGE.0, SCALE_RANGE.1, 0.01, 1.0, "Kp scale: multiplies kp = ω²·I (I: inertia of what the joint moves)"),
    ParamDef::float("kd_knees", "×", SCALE_RANGE.0, SCALE_RANGE.1, 0.01, 1.0, "Kd scale: multiplies kd = 2ζω·I"),
    ParamDef::float("tau_knees", "×", SCALE_RANGE.0, SCALE_RANGE.1, 0.01, 1.0, "Torque limit scale: multiplies τmax (N·m per kg of body mass × mass)"),
    ParamDef::float("kp_ankles", "×", SCALE_RANGE.0, SCALE_RANGE.1, 0.01, 1.0, "Kp scale: multiplies kp = ω²·I (I: inertia of what the joint moves)"),
    ParamDef::float("kd_ankles", "×", SCALE_RANGE.0, SCALE_RANGE.1, 0.01, 1.0, "Kd scale: multiplies kd = 2ζω·I"),
    ParamDef::float("tau_ankles", "×", SCALE_RANGE.0, SCALE_RANGE.1, 0.01, 1.0, "Torque limit scale: multiplies τmax (N·m per kg of body mass × mass)"),
    ParamDef::float("kp_spine", "×", SCALE_RANGE.0, SCALE_RANGE.1, 0.01, 1.0, "Kp scale: multiplies kp = ω²·I (I: inertia of what the joint moves)"),
    ParamDef::float("kd_spine", "×", SCALE_RANGE.0, SCALE_RANGE.1, 0.01, 1.0, "Kd scale: multiplies kd = 2ζω·I"),
    ParamDef::float("tau_spine", "×", SCALE_RANGE.0, SCALE_RANGE.1, 0.01, 1.0, "Torque limit scale: multiplies τmax (N·m per kg of body mass × mass)"),
    ParamDef::float("kp_neck", "×", SCALE_RANGE.0, SCALE_RANGE.1, 0.01, 1.0, "Kp scale: multiplies kp = ω²·I (I: inertia of what the joint moves)"),
    ParamDef::float("kd_neck", "×", SCALE_RANGE.0, SCALE_RANGE.1, 0.01, 1.0, "Kd scale: multiplies kd = 2ζω·I"),
    ParamDef::float("tau_neck", "×", SCALE_RANGE.0, SCALE_RANGE.1, 0.01, 1.0, "Torque limit scale: multiplies τmax (N·m per kg of body mass × mass)"),
    ParamDef::float("kp_shoulders", "×", SCALE_RANGE.0, SCALE_RANGE.1, 0.01, 1.0, "Kp scale: multiplies kp = ω²·I (I: inertia of what the joint moves)"),
    ParamDef::float("kd_shoulders", "×", SCALE_RANGE.0, SCALE_RANGE.1, 0.01, 1.0, "Kd scale: multiplies kd = 2ζω·I"),
    ParamDef::float("tau_shoulders", "×", SCALE_RANGE.0, SCALE_RANGE.1, 0.01, 1.0, "Torque limit scale: multiplies τmax (N·m per kg of body mass × mass)"),
    ParamDef::float("kp_elbows", "×", SCALE_RANGE.0, SCALE_RANGE.1, 0.01, 1.0, "Kp scale: multiplies kp = ω²·I (I: inertia of what the joint moves)"),
    ParamDef::float("kd_elbows", "×", SCALE_RANGE.0, SCALE_RANGE.1, 0.01, 1.0, "Kd scale: multiplies kd = 2ζω·I"),
    ParamDef::float("tau_elbows", "×", SCALE_RANGE.0, SCALE_RANGE.1, 0.01, 1.0, "Torque limit scale: multiplies τmax (N·m per kg of body mass × mass)"),
    ParamDef::float("kp_wrists", "×", SCALE_RANGE.0, SCALE_RANGE.1, 0.01, 1.0, "Kp scale: multiplies kp = ω²·I (I: inertia of what the joint moves)"),
    ParamDef::float("kd_wrists", "×", SCALE_RANGE.0, SCALE_RANGE.1, 0.01, 1.0, "Kd scale: multiplies kd = 2ζω·I"),
    ParamDef::float("tau_wrists", "×", SCALE_RANGE.0, SCALE_RANGE.1, 0.01, 1.0, "Torque limit scale: multiplies τmax (N·m per kg of body mass × mass)"),
];
