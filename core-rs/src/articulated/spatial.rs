//! Spatial vector algebra in Featherstone's notation (Featherstone 2008, *Rigid Body Dynamics
//! Algorithms*, ch. 2), float64, in the block form that keeps every operation on 3 × 3 blocks.
//!
//! - A motion vector `m = (ω, v)`: angular velocity and the linear velocity of the point at the
//!   frame's origin. A force vector `f = (n, f)`: moment about the origin and force.
//! - A Plücker transform `ᴮX_A` ([`Xform`]) is the pair `(E, r)`: `E` rotates A coordinates into B
//!   coordinates, `r` is B's origin in A coordinates; as a 6 × 6 matrix `[E 0; −E r× E]`.
//! - A spatial inertia (rigid or articulated) is a symmetric 6 × 6 matrix `[A B; Bᵀ D]`
//!   ([`Inertia`]), mapping a motion to a force (momentum).

use glam::{DMat3, DVec3};

/// A spatial motion vector (angular, linear).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    pub ang: DVec3,
    pub lin: DVec3,
}

/// A spatial force vector (moment, force).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Force {
    pub ang: DVec3,
    pub lin: DVec3,
}

impl Motion {
    pub const ZERO: Motion = Motion {
        ang: DVec3::ZERO,
        lin: DVec3::ZERO,
    };
    pub fn new(ang: DVec3, lin: DVec3) -> Motion {
        Motion { ang, lin }
    }
    /// `self ×ₘ m` (the derivative of a motion vector carried by a frame moving with `self`).
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion {
            ang: self.ang.cross(m.ang),
            lin: self.ang.cross(m.lin) + self.lin.cross(m.ang),
        }
    }
    /// `self ×* f`.
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            ang: self.ang.cross(f.ang) + self.lin.cross(f.lin),
            lin: self.ang.cross(f.lin),
        }
    }
    /// `mᵀ f`: power.
    pub fn dot(&self, f: &Force) -> f64 {
        self.ang.dot(f.ang) + self.lin.dot(f.lin)
    }
}

impl std::ops::Add for Motion {
    type Output = Motion;
    fn add(self, o: Motion) -> Motion {
        Motion {
            ang: self.ang + o.ang,
            lin: self.lin + o.lin,
        }
    }
}

impl std::ops::Sub for Motion {
    type Output = Motion;
    fn sub(self, o: Motion) -> Motion {
        Motion {
            ang: self.ang - o.ang,
            lin: self.lin - o.lin,
        }
    }
}

impl std::ops::Mul<f64> for Motion {
    type Output = Motion;
    fn mul(self, s: f64) -> Motion {
        Motion {
            ang: self.ang * s,
            lin: self.lin * s,
        }
    }
}

impl Force {
    pub const ZERO: Force = Force {
        ang: DVec3::ZERO,
        lin: DVec3::ZERO,
    };
}

impl std::ops::Add for Force {
    type Output = Force;
    fn add(self, o: Force) -> Force {
        Force {
            ang: self.ang + o.ang,
            lin: self.lin + o.lin,
        }
    }
}

impl std::ops::Sub for Force {
    type Output = Force;
    fn sub(self, o: Force) -> Force {
        Force {
            ang: self.ang - o.ang,
            lin: self.lin - o.lin,
        }
    }
}

impl std::ops::AddAssign for Force {
    fn add_assign(&mut self, o: Force) {
        self.ang += o.ang;
        self.lin += o.lin;
    }
}

impl std::ops::Mul<f64> for Force {
    type Output = Force;
    fn mul(self, s: f64) -> Force {
        Force {
            ang: self.ang * s,
            lin: self.lin * s,
        }
    }
}

/// The cross-product matrix: `skew(a) · b = a × b`.
pub fn skew(a: DVec3) -> DMat3 {
    DMat3::from_cols(
        DVec3::new(0.0, a.z, -a.y),
        DVec3::new(-a.z, 0.0, a.x),
        DVec3::new(a.y, -a.x, 0.0),
    )
}

/// `a bᵀ`.
pub fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// A Plücker transform `ᴮX_A = (E, r)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Xform {
    /// Rotates A coordinates into B coordinates.
    pub e: DMat3,
    /// B's origin in A coordinates.
    pub r: DVec3,
}

impl Xform {
    pub const IDENTITY: Xform = Xform {
        e: DMat3::IDENTITY,
        r: DVec3::ZERO,
    };
    /// `X m`: a motion in A coordinates to B coordinates.
    pub fn motion(&self, m: &Motion) -> Motion {
        Motion {
            ang: self.e * m.ang,
            lin: self.e * (m.lin - self.r.cross(m.ang)),
        }
    }
    /// `X⁻¹ m`: a motion in B coordinates to A coordinates.
    pub fn inv_motion(&self, m: &Motion) -> Motion {
        let ang = self.e.transpose() * m.ang;
        Motion {
            ang,
            lin: self.e.transpose() * m.lin + self.r.cross(ang),
        }
    }
    /// `X* f`: a force in A coordinates to B coordinates.
    pub fn force(&self, f: &Force) -> Force {
        Force {
            ang: self.e * (f.ang - self.r.cross(f.lin)),
            lin: self.e * f.lin,
        }
    }
    /// `Xᵀ f` (= `(X*)⁻¹ f`): a force in B coordinates to A coordinates.
    pub fn transpose_force(&self, f: &Force) -> Force {
        let lin = self.e.transpose() * f.lin;
        Force {
            ang: self.e.transpose() * f.ang + self.r.cross(lin),
            lin,
        }
    }
    /// `ᶜX_A = ᶜX_B · ᴮX_A` with `self = ᶜX_B`.
    pub fn after(&self, b_from_a: &Xform) -> Xform {
        Xform {
            e: self.e * b_from_a.e,
            r: b_from_a.r + b_from_a.e.transpose() * self.r,
        }
    }
}

/// A symmetric spatial inertia `[A B; Bᵀ D]` (A: angular–angular, D: linear–linear).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    pub a: DMat3,
    pub b: DMat3,
    pub d: DMat3,
}

impl Inertia {
    pub const ZERO: Inertia = Inertia {
        a: DMat3::ZERO,
        b: DMat3::ZERO,
        d: DMat3::ZERO,
    };
    /// A rigid body's inertia about its frame's origin: mass `m`, centre of mass `c`, rotational
    /// inertia `ic` about the centre of mass (frame axes).
    pub fn rigid(m: f64, c: DVec3, ic: DMat3) -> Inertia {
        let cx = skew(c);
        Inertia {
            a: ic + cx * cx.transpose() * m,
            b: cx * m,
            d: DMat3::from_diagonal(DVec3::splat(m)),
        }
    }
    /// `I m` (a force: momentum, or the force that gives acceleration `m`).
    pub fn mul(&self, m: &Motion) -> Force {
        Force {
            ang: self.a * m.ang + self.b * m.lin,
            lin: self.b.transpose() * m.ang + self.d * m.lin,
        }
    }
    /// `Xᵀ I X` with `X = self_to_parent = ⁱX_λ`: this inertia (in i coordinates) expressed in
    /// the parent's coordinates, by blocks (`X = diag(E) · [1 0; −r× 1]`).
    pub fn to_parent(&self, x: &Xform) -> Inertia {
        let et = x.e.transpose();
        let a1 = et * self.a * x.e;
        let b1 = et * self.b * x.e;
        let d1 = et * self.d * x.e;
        let rx = skew(x.r);
        let b1r = b1 * rx;
        let rd = rx * d1;
        Inertia {
            a: a1 - b1r - b1r.transpose() - rd * rx,
            b: b1 + rd,
            d: d1,
        }
    }
    pub fn add(&self, o: &Inertia) -> Inertia {
        Inertia {
            a: self.a + o.a,
            b: self.b + o.b,
            d: self.d + o.d,
        }
    }
    /// `self − u uᵀ / s` for a force `u` (the rank-one update of a hinge in the ABA).
    pub fn minus_outer(&self, u: &Force, s: f64) -> Inertia {
        let k = 1.0 / s;
        Inertia {
            a: self.a - outer(u.ang, u.ang) * k,
            b: self.b - outer(u.ang, u.lin) * k,
            d: self.d - outer(u.lin, u.lin) * k,
        }
    }
}

/// A rotation matrix from a unit axis and an angle (libm, so WASM and native agree bit for bit).
pub fn axis_angle(axis: DVec3, angle: f64) -> DMat3 {
    let (s, c) = (libm::sin(angle), libm::cos(angle));
    let t = 1.0 - c;
    let (x, y, z) = (axis.x, axis.y, axis.z);
    DMat3::from_cols(
        DVec3::new(t * x * x + c, t * x * y + s * z, t * x * z - s * y),
        DVec3::new(t * x * y - s * z, t * y * y + c, t * y * z + s * x),
        DVec3::new(t * x * z + s * y, t * y * z - s * x, t * z * z + c),
    )
}

/// The rotation of a rotation vector `w` (angle |w| about w/|w|), libm.
pub fn exp_so3(w: DVec3) -> DMat3 {
    let a = w.length();
    if a < 1e-300 {
        return DMat3::IDENTITY;
    }
    axis_angle(w / a, a)
}

/// The unit quaternion (x, y, z, w) of a rotation vector, libm.
pub fn quat_exp(w: DVec3) -> glam::DQuat {
    let a = w.length();
    if a < 1e-300 {
        return glam::DQuat::IDENTITY;
    }
    let (s, c) = (libm::sin(0.5 * a), libm::cos(0.5 * a));
    let v = w * (s / a);
    glam::DQuat::from_xyzw(v.x, v.y, v.z, c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transpose_is_the_inverse_force_map() {
        let x = Xform {
            e: axis_angle(DVec3::new(0.3, -0.5, 0.8).normalize(), 0.9),
            r: DVec3::new(0.2, -1.0, 0.4),
        };
        let m = Motion::new(DVec3::new(1.0, 2.0, -0.5), DVec3::new(-0.3, 0.7, 1.1));
        let f = Force {
            ang: DVec3::new(0.4, -0.2, 0.9),
            lin: DVec3::new(1.5, 0.1, -0.6),
        };
        // power is invariant: (X m)·(X* f) = m·f
        assert!((x.motion(&m).dot(&x.force(&f)) - m.dot(&f)).abs() < 1e-12);
        let back = x.transpose_force(&x.force(&f));
        assert!((back.ang - f.ang).length() < 1e-12 && (back.lin - f.lin).length() < 1e-12);
        let mb = x.inv_motion(&x.motion(&m));
        assert!((mb.ang - m.ang).length() < 1e-12 && (mb.lin - m.lin).length() < 1e-12);
        // the inertia map: (Xᵀ I X) m = Xᵀ (I (X m))
        let i = Inertia::rigid(
            2.0,
            DVec3::new(0.1, 0.3, -0.2),
            DMat3::from_diagonal(DVec3::new(0.5, 0.2, 0.4)),
        );
        let lhs = i.to_parent(&x).mul(&m);
        let rhs = x.transpose_force(&i.mul(&x.motion(&m)));
        assert!((lhs.ang - rhs.ang).length() < 1e-12 && (lhs.lin - rhs.lin).length() < 1e-12);
    }
}
