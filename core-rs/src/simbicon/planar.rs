//! Featherstone's articulated-body algorithm in the plane: the ABA of
//! [`crate::articulated::dynamics::aba`] with 3-D planar spatial vectors and 3 × 3 inertias,
//! for a tree of hinges (about z) and prismatic joints (along an axis in the x–y plane).
//!
//! Planar spatial algebra (Featherstone 2008, *Rigid Body Dynamics Algorithms*, §2.16): when
//! every body moves in the x–y plane, a spatial vector keeps only its in-plane part.
//!
//! - A motion `m = (ω, vₓ, v_y)`: the rate about z and the velocity of the body-fixed point at
//!   the frame's origin. A force `f = (n, fₓ, f_y)`: the moment about z at the origin and the
//!   force. Power is `m · f = ω n + vₓ fₓ + v_y f_y`.
//! - A transform `ᴮX_A` from A to B coordinates, B turned by θ from A and B's origin at `r` (A
//!   coordinates), is `[1 0; e E]` with `E = [c s; −s c]` (`c, s` = cos θ, sin θ) and
//!   `e = E (−r_y, rₓ)`: `X m = (ω, e ω + E v)`. Its transpose takes a force back from B to A:
//!   `Xᵀ f = (n + e · f, Eᵀ f)`.
//! - The cross products: `m ×ₘ m' = (0, −ω v'_y + v_y ω', ω v'ₓ − vₓ ω')` and
//!   `m ×* f = (vₓ f_y − v_y fₓ, −ω f_y, ω fₓ)`.
//! - An inertia is a symmetric 3 × 3 matrix `[a bᵀ; b D]` (`b`, a 2-vector, couples the turn and
//!   the translation; `D` is 2 × 2). A rigid body of mass `m`, centre of mass `c` and rotational
//!   inertia `I_c` about it has `a = I_c + m |c|²`, `b = m (−c_y, cₓ)`, `D = m 1`. In the parent's
//!   coordinates it is `Xᵀ I X = [a + b · e + e · w, (Eᵀ w)ᵀ; Eᵀ w, Eᵀ D E]` with `w = b + D e`.
//!
//! The algorithm is the 6-D one, pass for pass: velocities and velocity products root to
//! leaves, articulated inertias and bias forces leaves to root, accelerations root to leaves.
//! A hinge's motion subspace is `S = (1, 0, 0)`, so its `U = Iᴬ S` is `Iᴬ`'s first column and the
//! inertia it hands on, `Iᴬ − U Uᵀ / D`, has a zero first row and column (a hinge transmits no
//! moment); a prismatic joint's is `S = (0, sₓ, s_y)`. Out-of-plane parts of a [`Model`] (the
//! z offsets of origins and centres of mass, the inertias' products with x and y) do not act
//! on planar motion and are not read. Plain `+ − × ÷` and `libm::sincos`, as everywhere in the
//! core: the WASM build gives the same bits as the native one.

use crate::articulated::model::{Joint, Model};

/// A planar motion vector (ω, vₓ, v_y).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    pub w: f64,
    pub x: f64,
    pub y: f64,
}

/// A planar force vector (n, fₓ, f_y): the moment about z at the frame's origin, the force.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Force {
    pub n: f64,
    pub x: f64,
    pub y: f64,
}

impl Motion {
    pub const ZERO: Motion = Motion {
        w: 0.0,
        x: 0.0,
        y: 0.0,
    };
    pub fn new(w: f64, x: f64, y: f64) -> Motion {
        Motion { w, x, y }
    }
    /// `self ×ₘ m`.
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion {
            w: 0.0,
            x: self.y * m.w - self.w * m.y,
            y: self.w * m.x - self.x * m.w,
        }
    }
    /// `self ×* f`.
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            n: self.x * f.y - self.y * f.x,
            x: -(self.w * f.y),
            y: self.w * f.x,
        }
    }
    /// `m · f`: power.
    pub fn dot(&self, f: &Force) -> f64 {
        self.w * f.n + self.x * f.x + self.y * f.y
    }
}

impl std::ops::Add for Motion {
    type Output = Motion;
    fn add(self, o: Motion) -> Motion {
        Motion {
            w: self.w + o.w,
            x: self.x + o.x,
            y: self.y + o.y,
        }
    }
}

impl Force {
    pub const ZERO: Force = Force {
        n: 0.0,
        x: 0.0,
        y: 0.0,
    };
}

impl std::ops::Add for Force {
    type Output = Force;
    fn add(self, o: Force) -> Force {
        Force {
            n: self.n + o.n,
            x: self.x + o.x,
            y: self.y + o.y,
        }
    }
}

impl std::ops::Sub for Force {
    type Output = Force;
    fn sub(self, o: Force) -> Force {
        Force {
            n: self.n - o.n,
            x: self.x - o.x,
            y: self.y - o.y,
        }
    }
}

/// A planar transform `ᴮX_A = [1 0; e E]`, `E = [c s; −s c]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Xform {
    pub c: f64,
    pub s: f64,
    /// `e = E (−r_y, rₓ)`, `r` B's origin in A coordinates.
    pub ex: f64,
    pub ey: f64,
}

impl Xform {
    pub const IDENTITY: Xform = Xform {
        c: 1.0,
        s: 0.0,
        ex: 0.0,
        ey: 0.0,
    };
    /// B turned by θ (`sin θ`, `cos θ` = `s`, `c`) from A, its origin at `(rx, ry)` in A.
    pub fn new(s: f64, c: f64, rx: f64, ry: f64) -> Xform {
        Xform {
            c,
            s,
            ex: s * rx - c * ry,
            ey: c * rx + s * ry,
        }
    }
    /// `X m`: a motion from A to B coordinates.
    pub fn motion(&self, m: &Motion) -> Motion {
        Motion {
            w: m.w,
            x: self.ex * m.w + (self.c * m.x + self.s * m.y),
            y: self.ey * m.w + (self.c * m.y - self.s * m.x),
        }
    }
    /// `Xᵀ f`: a force from B back to A coordinates.
    pub fn transpose_force(&self, f: &Force) -> Force {
        Force {
            n: f.n + (self.ex * f.x + self.ey * f.y),
            x: self.c * f.x - self.s * f.y,
            y: self.s * f.x + self.c * f.y,
        }
    }
}

/// A symmetric planar inertia `[a bx by; bx dxx dxy; by dxy dyy]` (rigid or articulated).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inertia {
    pub a: f64,
    pub bx: f64,
    pub by: f64,
    pub dxx: f64,
    pub dxy: f64,
    pub dyy: f64,
}

impl Inertia {
    pub const ZERO: Inertia = Inertia {
        a: 0.0,
        bx: 0.0,
        by: 0.0,
        dxx: 0.0,
        dxy: 0.0,
        dyy: 0.0,
    };
    /// A rigid body's inertia about its frame's origin: mass `m`, centre of mass `(cx, cy)`,
    /// rotational inertia `izz` about the centre of mass.
    pub fn rigid(m: f64, cx: f64, cy: f64, izz: f64) -> Inertia {
        Inertia {
            a: izz + m * (cx * cx + cy * cy),
            bx: -(m * cy),
            by: m * cx,
            dxx: m,
            dxy: 0.0,
            dyy: m,
        }
    }
    /// `I m`.
    pub fn mul(&self, m: &Motion) -> Force {
        Force {
            n: self.a * m.w + self.bx * m.x + self.by * m.y,
            x: self.bx * m.w + self.dxx * m.x + self.dxy * m.y,
            y: self.by * m.w + self.dxy * m.x + self.dyy * m.y,
        }
    }
    /// `self + Xᵀ o X`: `o` (in B coordinates) added to this inertia (in A coordinates).
    fn add_from_child(&mut self, o: &Inertia, x: &Xform) {
        let (c, s, ex, ey) = (x.c, x.s, x.ex, x.ey);
        let wx = o.bx + (o.dxx * ex + o.dxy * ey);
        let wy = o.by + (o.dxy * ex + o.dyy * ey);
        self.a += o.a + (o.bx * ex + o.by * ey) + (ex * wx + ey * wy);
        self.bx += c * wx - s * wy;
        self.by += s * wx + c * wy;
        // Eᵀ D E, with D E = [p q; r t]
        let p = o.dxx * c - o.dxy * s;
        let q = o.dxx * s + o.dxy * c;
        let r = o.dxy * c - o.dyy * s;
        let t = o.dxy * s + o.dyy * c;
        self.dxx += c * p - s * r;
        self.dxy += c * q - s * t;
        self.dyy += s * q + c * t;
    }
}

/// A planar joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PlanarJoint {
    /// A turn about z: `S = (1, 0, 0)`.
    Hinge,
    /// A slide along the unit axis `(x, y)` of the body (and parent) frame: `S = (0, x, y)`.
    Slide { x: f64, y: f64 },
}

/// One body of a [`PlanarModel`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanarBody {
    pub parent: Option<usize>,
    pub joint: PlanarJoint,
    /// The joint's position in the parent's frame (at zero slide).
    pub ox: f64,
    pub oy: f64,
    /// The body's rigid inertia about its frame's origin (constant: computed once).
    pub inertia: Inertia,
    /// The joint's coordinate in `q` and `q̇`.
    pub index: usize,
}

/// A planar tree of hinges and slides, read from an articulated [`Model`].
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarModel {
    pub bodies: Vec<PlanarBody>,
    /// The base's acceleration `a₀ = −g` (planar motion).
    pub a0: Motion,
}

/// Scratch arrays of the planar ABA (no allocation per step).
#[derive(Clone, Debug, Default)]
pub struct PlanarWorkspace {
    /// `ⁱX_λ`.
    pub x: Vec<Xform>,
    /// Body velocities (body coordinates).
    pub v: Vec<Motion>,
    /// Velocity products `cᵢ = vᵢ ×ₘ S q̇`.
    c: Vec<Motion>,
    /// Articulated inertias and bias forces.
    ia: Vec<Inertia>,
    pa: Vec<Force>,
    /// Body accelerations.
    a: Vec<Motion>,
    /// `U = Iᴬ S`, `1 / D` and `u = τ − Sᵀ pᴬ` of each joint.
    uf: Vec<Force>,
    dinv: Vec<f64>,
    u: Vec<f64>,
}

impl PlanarWorkspace {
    pub fn new(model: &PlanarModel) -> PlanarWorkspace {
        let n = model.bodies.len();
        PlanarWorkspace {
            x: vec![Xform::IDENTITY; n],
            v: vec![Motion::ZERO; n],
            c: vec![Motion::ZERO; n],
            ia: vec![Inertia::ZERO; n],
            pa: vec![Force::ZERO; n],
            a: vec![Motion::ZERO; n],
            uf: vec![Force::ZERO; n],
            dinv: vec![0.0; n],
            u: vec![0.0; n],
        }
    }
}

impl PlanarModel {
    /// The planar model of `m`: every joint a hinge about +z or a slide along an axis in the
    /// x–y plane, every `R_tree` the identity, gravity in the plane; an error otherwise.
    pub fn from_model(m: &Model) -> Result<PlanarModel, String> {
        if m.gravity.z != 0.0 {
            return Err("gravity out of the x–y plane".into());
        }
        let bodies = m
            .bodies
            .iter()
            .map(|b| {
                let joint = match b.joint {
                    Joint::Hinge(a) if a == glam::DVec3::Z => PlanarJoint::Hinge,
                    Joint::Prismatic(a) if a.z == 0.0 => PlanarJoint::Slide { x: a.x, y: a.y },
                    j => {
                        return Err(format!(
                            "body '{}': a {} joint about {:?} is not planar",
                            b.name,
                            j.name(),
                            j.unit_motion().map(|s| s.ang + s.lin)
                        ))
                    }
                };
                if b.tree != glam::DMat3::IDENTITY {
                    return Err(format!("body '{}': R_tree is not the identity", b.name));
                }
                Ok(PlanarBody {
                    parent: b.parent,
                    joint,
                    ox: b.origin.x,
                    oy: b.origin.y,
                    inertia: Inertia::rigid(b.mass, b.com.x, b.com.y, b.inertia.z_axis.z),
                    index: b.v_index,
                })
            })
            .collect::<Result<Vec<_>, String>>()?;
        Ok(PlanarModel {
            bodies,
            a0: Motion {
                w: 0.0,
                x: -m.gravity.x,
                y: -m.gravity.y,
            },
        })
    }

    /// The articulated-body algorithm: `q̈` for joint forces `tau` and external forces `fext`
    /// (body coordinates, about each body's origin; empty: none). O(n), one `sincos` per hinge.
    pub fn aba(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        fext: &[Force],
        ws: &mut PlanarWorkspace,
        qdd: &mut [f64],
    ) {
        let sincos = |k: usize| {
            let (s, c) = libm::sincos(q[k]);
            [s, c]
        };
        self.run(q, qd, sincos, tau, fext, ws, qdd);
    }

    /// [`PlanarModel::aba`] with the hinges' `[sin, cos]` given (`sc[k]` of `q[k]`; the
    /// slides' entries are not read): for a caller that needs them too.
    #[allow(clippy::too_many_arguments)]
    pub fn aba_sincos(
        &self,
        q: &[f64],
        qd: &[f64],
        sc: &[[f64; 2]],
        tau: &[f64],
        fext: &[Force],
        ws: &mut PlanarWorkspace,
        qdd: &mut [f64],
    ) {
        self.run(q, qd, |k| sc[k], tau, fext, ws, qdd);
    }

    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn run(
        &self,
        q: &[f64],
        qd: &[f64],
        sincos: impl Fn(usize) -> [f64; 2],
        tau: &[f64],
        fext: &[Force],
        ws: &mut PlanarWorkspace,
        qdd: &mut [f64],
    ) {
        // pass 1, root to leaves: transforms, velocities, velocity products, bias forces
        for (i, b) in self.bodies.iter().enumerate() {
            let k = b.index;
            let (x, vj) = match b.joint {
                PlanarJoint::Hinge => {
                    let [s, c] = sincos(k);
                    (Xform::new(s, c, b.ox, b.oy), Motion::new(qd[k], 0.0, 0.0))
                }
                PlanarJoint::Slide { x, y } => (
                    Xform::new(0.0, 1.0, b.ox + x * q[k], b.oy + y * q[k]),
                    Motion::new(0.0, x * qd[k], y * qd[k]),
                ),
            };
            let v = match b.parent {
                Some(p) => x.motion(&ws.v[p]) + vj,
                None => vj,
            };
            ws.x[i] = x;
            ws.v[i] = v;
            ws.c[i] = v.cross_motion(&vj);
            ws.ia[i] = b.inertia;
            let pa = v.cross_force(&b.inertia.mul(&v));
            ws.pa[i] = match fext.get(i) {
                Some(f) => pa - *f,
                None => pa,
            };
        }
        // pass 2, leaves to root: articulated inertias and bias forces
        for (i, b) in self.bodies.iter().enumerate().rev() {
            let k = b.index;
            let ia = ws.ia[i];
            let pa = ws.pa[i];
            let (uf, dinv, u, ia_a) = match b.joint {
                PlanarJoint::Hinge => {
                    // U = Iᴬ (1, 0, 0), D = a: what is handed on has no first row and column
                    let dinv = 1.0 / ia.a;
                    let uf = Force {
                        n: ia.a,
                        x: ia.bx,
                        y: ia.by,
                    };
                    let ia_a = Inertia {
                        a: 0.0,
                        bx: 0.0,
                        by: 0.0,
                        dxx: ia.dxx - ia.bx * ia.bx * dinv,
                        dxy: ia.dxy - ia.bx * ia.by * dinv,
                        dyy: ia.dyy - ia.by * ia.by * dinv,
                    };
                    (uf, dinv, tau[k] - pa.n, ia_a)
                }
                PlanarJoint::Slide { x, y } => {
                    let uf = ia.mul(&Motion::new(0.0, x, y));
                    let dinv = 1.0 / (x * uf.x + y * uf.y);
                    let ia_a = Inertia {
                        a: ia.a - uf.n * uf.n * dinv,
                        bx: ia.bx - uf.n * uf.x * dinv,
                        by: ia.by - uf.n * uf.y * dinv,
                        dxx: ia.dxx - uf.x * uf.x * dinv,
                        dxy: ia.dxy - uf.x * uf.y * dinv,
                        dyy: ia.dyy - uf.y * uf.y * dinv,
                    };
                    (uf, dinv, tau[k] - (x * pa.x + y * pa.y), ia_a)
                }
            };
            ws.dinv[i] = dinv;
            ws.uf[i] = uf;
            ws.u[i] = u;
            let Some(p) = b.parent else { continue };
            let ud = u * dinv;
            let ic = ia_a.mul(&ws.c[i]);
            let pa_a = Force {
                n: pa.n + ic.n + uf.n * ud,
                x: pa.x + ic.x + uf.x * ud,
                y: pa.y + ic.y + uf.y * ud,
            };
            let x = ws.x[i];
            ws.ia[p].add_from_child(&ia_a, &x);
            ws.pa[p] = ws.pa[p] + x.transpose_force(&pa_a);
        }
        // pass 3, root to leaves: accelerations
        for (i, b) in self.bodies.iter().enumerate() {
            let ap = match b.parent {
                Some(p) => ws.a[p],
                None => self.a0,
            };
            let a1 = ws.x[i].motion(&ap) + ws.c[i];
            let uf = ws.uf[i];
            let qddi = (ws.u[i] - a1.dot(&uf)) * ws.dinv[i];
            qdd[b.index] = qddi;
            ws.a[i] = match b.joint {
                PlanarJoint::Hinge => Motion {
                    w: a1.w + qddi,
                    ..a1
                },
                PlanarJoint::Slide { x, y } => Motion {
                    w: a1.w,
                    x: a1.x + x * qddi,
                    y: a1.y + y * qddi,
                },
            };
        }
    }
}
