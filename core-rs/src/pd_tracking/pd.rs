//! The explicit PD law of slide 26, one joint at a time:
//!
//! τ = kp·(θd ⊖ θ) + kd·(θ̇d − θ̇)
//!
//! - θ is the joint's local rotation `q` (the child's rotation in the parent's frame, the
//!   `Pose::rotation` of the skeleton), θd the mocap's `q_d`;
//! - θd ⊖ θ is the rotation error as a rotation vector: `log(q_d·q⁻¹)` on the shortest arc,
//!   expressed in the **parent** frame (q_d·q⁻¹ is applied on the left of q);
//! - θ̇ is the child's angular velocity relative to the parent, in the parent frame; θ̇d the
//!   mocap's (zero gives the slide's −kd·θ̇ exactly);
//! - a hinge (knee, elbow) keeps only the components along its axis;
//! - the result is clamped to the joint's torque limit: |τ| ≤ τmax (the norm is scaled,
//!   the direction kept).
//!
//! The torque is in the parent frame: the caller turns it to world axes (R_parent·τ) and
//! applies +τ to the child and −τ to the parent, so the pair adds no net torque.

use glam::{DQuat, DVec3};

use super::rotation::log;

/// Rotational degrees of freedom of a joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Dof {
    /// Three rotational DoF (hips, shoulders, spine, neck, ankles).
    Ball,
    /// One rotational DoF about `axis` (unit, in the parent frame): knees, elbows.
    Hinge { axis: DVec3 },
}

/// Gains and torque limit of one joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PdGains {
    /// Stiffness (N·m/rad).
    pub kp: f64,
    /// Damping (N·m·s/rad).
    pub kd: f64,
    /// Largest torque norm (N·m); `f64::INFINITY` for none.
    pub tau_max: f64,
}

/// θd ⊖ θ: the rotation vector of `q_d·q⁻¹` (rad, parent frame, |·| ≤ π).
pub fn rotation_error(q_d: DQuat, q: DQuat) -> DVec3 {
    log(q_d * q.conjugate())
}

/// `v` scaled down to norm `max` when it is longer (a non-finite or negative `max` clamps
/// to zero, so a bad limit never amplifies).
pub fn clamp_norm(v: DVec3, max: f64) -> DVec3 {
    if max.is_nan() || max <= 0.0 {
        return DVec3::ZERO;
    }
    let n = v.length();
    if n > max {
        v * (max / n)
    } else {
        v
    }
}

/// The torque of slide 26 (N·m, parent frame): see the module documentation.
pub fn pd_torque(
    dof: Dof,
    g: &PdGains,
    q_d: DQuat,
    q: DQuat,
    omega_d: DVec3,
    omega: DVec3,
) -> DVec3 {
    let e = rotation_error(q_d, q);
    let de = omega_d - omega;
    let tau = match dof {
        Dof::Ball => e * g.kp + de * g.kd,
        Dof::Hinge { axis } => axis * (g.kp * e.dot(axis) + g.kd * de.dot(axis)),
    };
    clamp_norm(tau, g.tau_max)
}

/// The torque limit of each motor axis (rapier's joint motors clamp every axis on its own):
/// τmax/√3 for each of a ball joint's three axes, so that the torque's norm stays within τmax as
/// the explicit PD's clamp keeps it, and τmax for a hinge's one axis. The motors and the lab's
/// estimate of their torque both use it.
pub fn motor_axis_limit(dof: Dof, tau_max: f64) -> f64 {
    match dof {
        Dof::Ball => tau_max / 3f64.sqrt(),
        Dof::Hinge { .. } => tau_max,
    }
}

/// The same law for the root's "hand of god" force: F = kp·(x_d − x) + kd·(v_d − v),
/// clamped to `f_max` (N).
pub fn pd_force(kp: f64, kd: f64, f_max: f64, x_d: DVec3, x: DVec3, v_d: DVec3, v: DVec3) -> DVec3 {
    clamp_norm((x_d - x) * kp + (v_d - v) * kd, f_max)
}
