//! Reduced-coordinate dynamics of a [`Model`]: forward kinematics, Featherstone's
//! articulated-body algorithm (ABA, O(n)), the recursive Newton–Euler inverse dynamics (RNEA)
//! and the composite-rigid-body algorithm (CRBA) with a dense Cholesky solve (O(n³)).
//!
//! Notation of Featherstone 2008 (*Rigid Body Dynamics Algorithms*): `ⁱX_λ` the transform
//! from the parent λ(i) to body i, `S_i` the joint's motion subspace, `vᵢ`, `aᵢ` spatial
//! velocities and accelerations in body coordinates, `Iᴬᵢ`, `pᴬᵢ` the articulated inertias
//! and bias forces. Gravity enters as the base's acceleration `a₀ = −g`.

use glam::{DMat3, DVec3};

use super::model::{Joint, Model};
use super::spatial::{Force, Inertia, Motion, Xform};

/// Scratch arrays of one mechanism (reused between steps: no allocation per step).
#[derive(Clone, Debug, Default)]
pub struct Workspace {
    /// `ⁱX_λ`.
    pub xup: Vec<Xform>,
    /// Body velocities (body coordinates).
    pub v: Vec<Motion>,
    /// Velocity-product accelerations `cᵢ = vᵢ ×ₘ S q̇`.
    c: Vec<Motion>,
    /// Articulated inertias (ABA) or composite inertias (CRBA).
    ia: Vec<Inertia>,
    /// Articulated bias forces (ABA) or body forces (RNEA).
    pa: Vec<Force>,
    /// Body accelerations.
    a: Vec<Motion>,
    /// ABA per joint: `U = Iᴬ S` of a hinge (a ball's `U` is read from `Iᴬ`).
    u_force: Vec<Force>,
    /// ABA per joint: `D⁻¹` (a hinge's in `[0][0]`).
    dinv: Vec<DMat3>,
    /// ABA per joint: `u = τ − Sᵀ pᴬ` (a hinge's in `.x`).
    u: Vec<DVec3>,
    /// CRBA: the joint-space mass matrix, row-major nv × nv.
    pub mass: Vec<f64>,
    /// CRBA: the bias `C(q, q̇)` and the right-hand side.
    pub bias: Vec<f64>,
}

impl Workspace {
    pub fn new(model: &Model) -> Workspace {
        let n = model.bodies.len();
        Workspace {
            xup: vec![Xform::IDENTITY; n],
            v: vec![Motion::ZERO; n],
            c: vec![Motion::ZERO; n],
            ia: vec![Inertia::ZERO; n],
            pa: vec![Force::ZERO; n],
            a: vec![Motion::ZERO; n],
            u_force: vec![Force::ZERO; n],
            dinv: vec![DMat3::ZERO; n],
            u: vec![DVec3::ZERO; n],
            mass: vec![0.0; model.nv * model.nv],
            bias: vec![0.0; model.nv],
        }
    }
}

/// `S q̇` of body i's joint.
fn joint_motion(j: &Joint, qd: &[f64], k: usize) -> Motion {
    match j.unit_motion() {
        Some(s) => s * qd[k],
        None => Motion::new(DVec3::new(qd[k], qd[k + 1], qd[k + 2]), DVec3::ZERO),
    }
}

/// Pass 1 of every algorithm: `ⁱX_λ`, `vᵢ` and `cᵢ` (and `Iᵢ` into `ws.ia`).
fn velocities(model: &Model, q: &[f64], qd: &[f64], ws: &mut Workspace) {
    for (i, b) in model.bodies.iter().enumerate() {
        let rel = b.tree * model.joint_rotation(i, q);
        ws.xup[i] = Xform {
            e: rel.transpose(),
            r: model.joint_origin(i, q),
        };
        let vj = joint_motion(&b.joint, qd, b.v_index);
        ws.v[i] = match b.parent {
            Some(p) => ws.xup[i].motion(&ws.v[p]) + vj,
            None => vj,
        };
        ws.c[i] = ws.v[i].cross_motion(&vj);
        ws.ia[i] = Inertia::rigid(b.mass, b.com, b.inertia);
    }
}

fn base_acceleration(model: &Model) -> Motion {
    Motion::new(DVec3::ZERO, -model.gravity)
}

/// Featherstone's articulated-body algorithm: `q̈` for generalized forces `tau` and external
/// forces `fext` (body coordinates, about each body's origin; empty: none). O(n).
pub fn aba(
    model: &Model,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    fext: &[Force],
    ws: &mut Workspace,
    qdd: &mut [f64],
) {
    velocities(model, q, qd, ws);
    for i in 0..model.bodies.len() {
        let iv = ws.ia[i].mul(&ws.v[i]);
        ws.pa[i] = ws.v[i].cross_force(&iv);
        if let Some(f) = fext.get(i) {
            ws.pa[i] = ws.pa[i] - *f;
        }
    }
    // pass 2, leaves to root: articulated inertias and bias forces
    for (i, b) in model.bodies.iter().enumerate().rev() {
        let k = b.v_index;
        let (ia, pa) = match b.joint {
            Joint::Hinge(_) | Joint::Prismatic(_) => {
                // one degree of freedom: U = Iᴬ S, D = Sᵀ U, u = τ − Sᵀ pᴬ
                let sm = b.joint.unit_motion().expect("a one-dof joint");
                let ia = ws.ia[i];
                let uf = ia.mul(&sm);
                let d = sm.dot(&uf);
                let u = tau[k] - sm.dot(&ws.pa[i]);
                ws.u_force[i] = uf;
                ws.dinv[i].x_axis.x = 1.0 / d;
                ws.u[i].x = u;
                if b.parent.is_none() {
                    continue;
                }
                let ia_a = ia.minus_outer(&uf, d);
                let pa_a = ws.pa[i] + ia_a.mul(&ws.c[i]) + uf * (u / d);
                (ia_a, pa_a)
            }
            Joint::Ball => {
                let ia = ws.ia[i];
                let dinv = ia.a.inverse();
                let u = DVec3::new(tau[k], tau[k + 1], tau[k + 2]) - ws.pa[i].ang;
                ws.dinv[i] = dinv;
                ws.u[i] = u;
                if b.parent.is_none() {
                    continue;
                }
                // Iᵃ = Iᴬ − U D⁻¹ Uᵀ with U = [A; Bᵀ]: only the linear block is left
                let bt = ia.b.transpose();
                let ia_a = Inertia {
                    a: DMat3::ZERO,
                    b: DMat3::ZERO,
                    d: ia.d - bt * dinv * ia.b,
                };
                let pa_a = ws.pa[i]
                    + ia_a.mul(&ws.c[i])
                    + Force {
                        ang: u,
                        lin: bt * (dinv * u),
                    };
                (ia_a, pa_a)
            }
        };
        let p = b.parent.expect("roots continue above");
        let x = ws.xup[i];
        ws.ia[p] = ws.ia[p].add(&ia.to_parent(&x));
        let f = x.transpose_force(&pa);
        ws.pa[p] += f;
    }
    // pass 3, root to leaves: accelerations
    let a0 = base_acceleration(model);
    for (i, b) in model.bodies.iter().enumerate() {
        let k = b.v_index;
        let ap = match b.parent {
            Some(p) => ws.a[p],
            None => a0,
        };
        let a1 = ws.xup[i].motion(&ap) + ws.c[i];
        match b.joint {
            Joint::Hinge(_) | Joint::Prismatic(_) => {
                let uf = ws.u_force[i];
                let x =
                    (ws.u[i].x - (uf.ang.dot(a1.ang) + uf.lin.dot(a1.lin))) * ws.dinv[i].x_axis.x;
                qdd[k] = x;
                ws.a[i] = a1 + b.joint.unit_motion().expect("a one-dof joint") * x;
            }
            Joint::Ball => {
                let ia = ws.ia[i];
                let x = ws.dinv[i] * (ws.u[i] - (ia.a * a1.ang + ia.b * a1.lin));
                qdd[k..k + 3].copy_from_slice(&[x.x, x.y, x.z]);
                ws.a[i] = a1 + Motion::new(x, DVec3::ZERO);
            }
        }
    }
}

/// Recursive Newton–Euler inverse dynamics: the generalized forces that give `qdd`
/// (with gravity and `fext`). O(n).
pub fn rnea(
    model: &Model,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    fext: &[Force],
    ws: &mut Workspace,
    tau: &mut [f64],
) {
    velocities(model, q, qd, ws);
    let a0 = base_acceleration(model);
    for (i, b) in model.bodies.iter().enumerate() {
        let ap = match b.parent {
            Some(p) => ws.a[p],
            None => a0,
        };
        ws.a[i] = ws.xup[i].motion(&ap) + joint_motion(&b.joint, qdd, b.v_index) + ws.c[i];
        let iv = ws.ia[i].mul(&ws.v[i]);
        ws.pa[i] = ws.ia[i].mul(&ws.a[i]) + ws.v[i].cross_force(&iv);
        if let Some(f) = fext.get(i) {
            ws.pa[i] = ws.pa[i] - *f;
        }
    }
    for (i, b) in model.bodies.iter().enumerate().rev() {
        let k = b.v_index;
        match b.joint {
            Joint::Hinge(_) | Joint::Prismatic(_) => {
                tau[k] = b
                    .joint
                    .unit_motion()
                    .expect("a one-dof joint")
                    .dot(&ws.pa[i]);
            }
            Joint::Ball => tau[k..k + 3].copy_from_slice(&ws.pa[i].ang.to_array()),
        }
        if let Some(p) = b.parent {
            let f = ws.xup[i].transpose_force(&ws.pa[i]);
            ws.pa[p] += f;
        }
    }
}

/// The columns of `S` of a joint as unit motions (one for a hinge, three for a ball).
fn subspace(j: &Joint) -> ([Motion; 3], usize) {
    let unit = |v: DVec3| Motion::new(v, DVec3::ZERO);
    match j.unit_motion() {
        Some(s) => ([s, Motion::ZERO, Motion::ZERO], 1),
        None => ([unit(DVec3::X), unit(DVec3::Y), unit(DVec3::Z)], 3),
    }
}

/// The composite-rigid-body algorithm: the joint-space mass matrix `H(q)` into `ws.mass`
/// (row-major nv × nv). O(n·d) for depth d (O(n²) on a chain).
#[allow(clippy::needless_range_loop)] // r, c index S's columns and the force columns together
pub fn crba(model: &Model, q: &[f64], ws: &mut Workspace) {
    let nv = model.nv;
    for (i, b) in model.bodies.iter().enumerate() {
        let rel = b.tree * model.joint_rotation(i, q);
        ws.xup[i] = Xform {
            e: rel.transpose(),
            r: model.joint_origin(i, q),
        };
        ws.ia[i] = Inertia::rigid(b.mass, b.com, b.inertia);
    }
    for (i, b) in model.bodies.iter().enumerate().rev() {
        if let Some(p) = b.parent {
            let ic = ws.ia[i].to_parent(&ws.xup[i]);
            ws.ia[p] = ws.ia[p].add(&ic);
        }
    }
    ws.mass.iter_mut().for_each(|x| *x = 0.0);
    for (i, b) in model.bodies.iter().enumerate() {
        let (si, ni) = subspace(&b.joint);
        let mut f = [Force::ZERO; 3];
        for c in 0..ni {
            f[c] = ws.ia[i].mul(&si[c]);
        }
        let mut j = i;
        loop {
            let bj = &model.bodies[j];
            let (sj, nj) = subspace(&bj.joint);
            for r in 0..nj {
                for c in 0..ni {
                    let h = sj[r].dot(&f[c]);
                    ws.mass[(bj.v_index + r) * nv + b.v_index + c] = h;
                    ws.mass[(b.v_index + c) * nv + bj.v_index + r] = h;
                }
            }
            match bj.parent {
                Some(p) => {
                    for fc in f.iter_mut().take(ni) {
                        *fc = ws.xup[j].transpose_force(fc);
                    }
                    j = p;
                }
                None => break,
            }
        }
    }
}

/// In-place Cholesky factorisation `H = L Lᵀ` of a symmetric positive definite row-major
/// n × n matrix (L in the lower triangle). O(n³/6). Errors when H is not positive definite.
pub fn cholesky(h: &mut [f64], n: usize) -> Result<(), String> {
    for j in 0..n {
        let mut d = h[j * n + j];
        for k in 0..j {
            d -= h[j * n + k] * h[j * n + k];
        }
        if d <= 0.0 || !d.is_finite() {
            return Err(format!("mass matrix not positive definite at column {j}"));
        }
        let d = d.sqrt();
        h[j * n + j] = d;
        for i in j + 1..n {
            let mut s = h[i * n + j];
            for k in 0..j {
                s -= h[i * n + k] * h[j * n + k];
            }
            h[i * n + j] = s / d;
        }
    }
    Ok(())
}

/// Solves `L Lᵀ x = b` in place with the factor of [`cholesky`].
pub fn cholesky_solve(l: &[f64], n: usize, b: &mut [f64]) {
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i * n + k] * b[k];
        }
        b[i] = s / l[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[k * n + i] * b[k];
        }
        b[i] = s / l[i * n + i];
    }
}

/// The dense forward dynamics: `H q̈ = τ − C(q, q̇)` with `H` from the CRBA, `C` from the RNEA
/// at `q̈ = 0`, solved by Cholesky. O(n³).
pub fn crba_forward(
    model: &Model,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    fext: &[Force],
    ws: &mut Workspace,
    qdd: &mut [f64],
) -> Result<(), String> {
    let nv = model.nv;
    let zero = vec![0.0; nv];
    let mut bias = std::mem::take(&mut ws.bias);
    rnea(model, q, qd, &zero, fext, ws, &mut bias);
    crba(model, q, ws);
    for k in 0..nv {
        qdd[k] = tau[k] - bias[k];
    }
    ws.bias = bias;
    cholesky(&mut ws.mass, nv)?;
    cholesky_solve(&ws.mass, nv, qdd);
    Ok(())
}

/// A body's world pose and velocities.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyWorld {
    /// Frame origin (the joint).
    pub origin: DVec3,
    pub rot: DMat3,
    /// Centre of mass.
    pub com: DVec3,
    /// Linear velocity of the frame origin.
    pub v_origin: DVec3,
    /// Linear velocity of the centre of mass.
    pub v_com: DVec3,
    /// Angular velocity.
    pub omega: DVec3,
}

/// Forward kinematics: every body's world pose and velocities.
pub fn world_bodies(model: &Model, q: &[f64], qd: &[f64], out: &mut Vec<BodyWorld>) {
    out.clear();
    for (i, b) in model.bodies.iter().enumerate() {
        let rel = b.tree * model.joint_rotation(i, q);
        let vj = joint_motion(&b.joint, qd, b.v_index);
        let wj = vj.ang;
        let (origin, rot, omega_p, v_origin) = match (b.parent, b.joint) {
            (Some(p), Joint::Prismatic(_)) => {
                // the slide: origin and its rate in the parent frame, vj.lin in body axes
                let w = &out[p];
                let o = w.origin + w.rot * model.joint_origin(i, q);
                let rot = w.rot * rel;
                (
                    o,
                    rot,
                    w.omega,
                    w.v_origin + w.omega.cross(o - w.origin) + rot * vj.lin,
                )
            }
            (Some(p), _) => {
                let w = &out[p];
                let o = w.origin + w.rot * b.origin;
                (
                    o,
                    w.rot * rel,
                    w.omega,
                    w.v_origin + w.omega.cross(o - w.origin),
                )
            }
            (None, Joint::Prismatic(_)) => {
                (model.joint_origin(i, q), rel, DVec3::ZERO, rel * vj.lin)
            }
            (None, _) => (b.origin, rel, DVec3::ZERO, DVec3::ZERO),
        };
        let omega = omega_p + rot * wj;
        let com = origin + rot * b.com;
        out.push(BodyWorld {
            origin,
            rot,
            com,
            v_origin,
            v_com: v_origin + omega.cross(com - origin),
            omega,
        });
    }
}

/// Kinetic and potential energy of the bodies (J), potential measured from y = 0.
pub fn energy(model: &Model, bodies: &[BodyWorld]) -> (f64, f64) {
    let (mut ke, mut pe) = (0.0, 0.0);
    for (b, w) in model.bodies.iter().zip(bodies) {
        let iw = w.rot * b.inertia * w.rot.transpose();
        ke += 0.5 * b.mass * w.v_com.length_squared() + 0.5 * w.omega.dot(iw * w.omega);
        pe -= b.mass * model.gravity.dot(w.com);
    }
    (ke, pe)
}
