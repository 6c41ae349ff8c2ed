//! Rotation helpers for the controller, written with `libm` so that native and WASM builds
//! give the same bits (std's `sin`, `acos`, `atan2` are the platform's libm natively and a
//! Rust port of musl on wasm32; they can differ in the last bit).

use glam::{DQuat, DVec3};

/// Rotation about a principal axis (0 = x, 1 = y, 2 = z) by `a` radians.
pub fn axis_rotation(axis: usize, a: f64) -> DQuat {
    let (s, c) = (libm::sin(0.5 * a), libm::cos(0.5 * a));
    match axis {
        0 => DQuat::from_xyzw(s, 0.0, 0.0, c),
        1 => DQuat::from_xyzw(0.0, s, 0.0, c),
        _ => DQuat::from_xyzw(0.0, 0.0, s, c),
    }
}

/// The log map on the shortest arc: the rotation vector `θ·n` (|θ| ≤ π) of a unit
/// quaternion `q = (sin(θ/2)·n, cos(θ/2))`. `q` and `−q` give the same vector.
pub fn log(q: DQuat) -> DVec3 {
    // shortest arc: w ≥ 0 (an angle of at most π)
    let q = if q.w < 0.0 { -q } else { q };
    let v = DVec3::new(q.x, q.y, q.z);
    let s = v.length();
    if s < 1e-12 {
        // θ ≈ 2·sin(θ/2): first order, exact to O(θ³)
        return v * 2.0;
    }
    v * (2.0 * libm::atan2(s, q.w) / s)
}

/// The exponential map: the unit quaternion of the rotation vector `r`.
pub fn exp(r: DVec3) -> DQuat {
    let th = r.length();
    if th < 1e-12 {
        return DQuat::from_xyzw(0.5 * r.x, 0.5 * r.y, 0.5 * r.z, 1.0).normalize();
    }
    let s = libm::sin(0.5 * th) / th;
    DQuat::from_xyzw(r.x * s, r.y * s, r.z * s, libm::cos(0.5 * th))
}

/// Angle (rad, in [0, π]) of the rotation `q`, sign-independent.
pub fn angle(q: DQuat) -> f64 {
    log(q).length()
}

/// Angular velocity (rad/s) that turns `a` into `b` in `dt` seconds, in the frame where
/// the rotations are applied on the left: `log(b·a⁻¹) / dt`.
pub fn angular_velocity(a: DQuat, b: DQuat, dt: f64) -> DVec3 {
    if dt <= 0.0 {
        return DVec3::ZERO;
    }
    log(b * a.conjugate()) / dt
}
