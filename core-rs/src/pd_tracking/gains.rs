//! Joint groups and their default gains, scaled by the segment masses.
//!
//! Every joint gets its gains from its group's natural frequency ω (rad/s) and damping
//! ratio ζ and from `I`, the moment of inertia about the joint of everything it moves (the
//! child body and its descendants: Σ m·r² + the bodies' own inertia):
//!
//! kp = ω²·I,   kd = 2ζω·I,   τmax = (τmax per kg) · M  (M: the whole body's mass)
//!
//! so a light wrist and a heavy hip respond alike (each joint alone would be a damped
//! oscillator of frequency ω and damping ratio ζ), and the torque limits follow the
//! order of magnitude of human peak joint torques per kilogram of body mass (about 2–3
//! N·m/kg at the hips and knees, 1.5 at the ankles, 1 at the shoulders, less at the
//! elbows, neck and wrists; rounded values, not a table of one study). A student scales
//! each group with the multipliers of [`GroupScale`].
//!
//! Explicit PD is stable (symplectic Euler on θ̈ = −(kp·θ + kd·θ̇)/I) only when
//! ω²·dt² + 2·(kd/I)·dt < 4, i.e. dt < 4 / (kd/I + √((kd/I)² + 4·kp/I))
//! ([`explicit_dt_limit`]): with ζ = 1 that is dt < 0.83/ω.

use super::pd::PdGains;

/// PD joint groups (the panel has one set of sliders per group).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum JointGroup {
    Hips,
    Knees,
    Ankles,
    Spine,
    Neck,
    Shoulders,
    Elbows,
    Wrists,
    /// Joints whose names map to no group (toes, fingers, unknown names).
    Other,
}

impl JointGroup {
    /// Every group, in the panel's order.
    pub const ALL: [JointGroup; 9] = [
        JointGroup::Hips,
        JointGroup::Knees,
        JointGroup::Ankles,
        JointGroup::Spine,
        JointGroup::Neck,
        JointGroup::Shoulders,
        JointGroup::Elbows,
        JointGroup::Wrists,
        JointGroup::Other,
    ];

    /// Lower-case name (URL keys `kp_<name>`, CLI, JSON).
    pub fn name(self) -> &'static str {
        match self {
            JointGroup::Hips => "hips",
            JointGroup::Knees => "knees",
            JointGroup::Ankles => "ankles",
            JointGroup::Spine => "spine",
            JointGroup::Neck => "neck",
            JointGroup::Shoulders => "shoulders",
            JointGroup::Elbows => "elbows",
            JointGroup::Wrists => "wrists",
            JointGroup::Other => "other",
        }
    }

    /// The group named `s` (see [`JointGroup::name`]).
    pub fn parse(s: &str) -> Option<JointGroup> {
        JointGroup::ALL.into_iter().find(|g| g.name() == s)
    }

    /// Index in [`JointGroup::ALL`].
    pub fn index(self) -> usize {
        JointGroup::ALL.iter().position(|g| *g == self).unwrap_or(8)
    }

    /// Default natural frequency ω (rad/s), damping ratio ζ and torque limit per kg of body
    /// mass (N·m/kg) of the group.
    pub fn defaults(self) -> GroupGains {
        let (omega, zeta, tau_per_kg) = match self {
            JointGroup::Hips => (30.0, 1.0, 3.0),
            JointGroup::Knees => (30.0, 1.0, 3.0),
            JointGroup::Ankles => (30.0, 1.0, 2.0),
            JointGroup::Spine => (30.0, 1.0, 3.0),
            JointGroup::Neck => (30.0, 1.0, 1.0),
            JointGroup::Shoulders => (30.0, 1.0, 1.5),
            JointGroup::Elbows => (30.0, 1.0, 1.0),
            JointGroup::Wrists => (30.0, 1.0, 0.5),
            JointGroup::Other => (30.0, 1.0, 0.5),
        };
        GroupGains {
            omega,
            zeta,
            tau_per_kg,
        }
    }
}

/// The defaults of a group (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroupGains {
    /// Natural frequency (rad/s).
    pub omega: f64,
    /// Damping ratio (1 = critical).
    pub zeta: f64,
    /// Torque limit per kilogram of body mass (N·m/kg).
    pub tau_per_kg: f64,
}

/// A student's multipliers of a group's defaults (1 = default).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroupScale {
    pub kp: f64,
    pub kd: f64,
    pub tau: f64,
}

impl Default for GroupScale {
    fn default() -> Self {
        GroupScale {
            kp: 1.0,
            kd: 1.0,
            tau: 1.0,
        }
    }
}

/// Range of the multipliers (the façades clamp to it).
pub const SCALE_RANGE: (f64, f64) = (0.0, 100.0);

/// The gains of one joint: `inertia` (kg·m²) about the joint of what it moves, `body_mass`
/// (kg) of the whole character.
pub fn joint_gains(group: JointGroup, scale: &GroupScale, inertia: f64, body_mass: f64) -> PdGains {
    let d = group.defaults();
    PdGains {
        kp: scale.kp * d.omega * d.omega * inertia,
        kd: scale.kd * 2.0 * d.zeta * d.omega * inertia,
        tau_max: scale.tau * d.tau_per_kg * body_mass,
    }
}

/// Largest stable dt (s) of explicit PD on one joint of inertia `inertia` (see the module
/// documentation); `f64::INFINITY` when the joint has no gains.
pub fn explicit_dt_limit(g: &PdGains, inertia: f64) -> f64 {
    if inertia <= 0.0 {
        return 0.0;
    }
    let c = g.kd / inertia;
    let w2 = g.kp / inertia;
    let den = c + (c * c + 4.0 * w2).sqrt();
    if den <= 0.0 {
        f64::INFINITY
    } else {
        4.0 / den
    }
}
