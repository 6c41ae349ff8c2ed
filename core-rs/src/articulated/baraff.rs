//! Baraff's linear-time method (Baraff 1996, "Linear-time dynamics using Lagrange
//! multipliers"): every body is free (maximal coordinates: 6 per body), every joint is a set of
//! constraint rows `J v = 0` (3 for a ball joint, 5 for a hinge), and the accelerations and
//! multipliers solve
//!
//! ```text
//! [ M  Jᵀ ] [  a ]   [ f            ]
//! [ J  0  ] [ −λ ] = [ −J̇v − stab.  ]
//! ```
//!
//! The matrix's graph (a node per body and per joint, an edge between a joint and each of its
//! two bodies) is the mechanism's tree, so it factors as `Lᵀ D L` with no fill-in when nodes are
//! eliminated leaves first (Baraff's `factor` and `solve`): O(n) with blocks of at most 6 × 6.
//! The joints drift apart as the integration error accumulates: Baumgarte's feedback
//! (`−2β Ċ − β² C` on the right) or post-stabilisation (Cline and Pai 2003: after each step,
//! project the positions and then the velocities back onto the constraints with the same
//! factorisation) pulls them back.

use glam::{DMat3, DQuat, DVec3};

use super::dynamics::BodyWorld;
use super::model::{Joint, Model};
use super::small::Blk;
use super::spatial::{quat_exp, skew};

/// How the joints' drift is corrected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stabilise {
    /// Nothing: the drift grows.
    None,
    /// Baumgarte: `C̈ + 2β Ċ + β² C = 0`.
    Baumgarte,
    /// Post-stabilisation: one projection of positions, then of velocities, after each step.
    Post,
}

impl Stabilise {
    pub const NAMES: [&'static str; 3] = ["none", "baumgarte", "post"];
    pub fn parse(s: &str) -> Option<Stabilise> {
        match s {
            "none" | "off" => Some(Stabilise::None),
            "baumgarte" | "on" => Some(Stabilise::Baumgarte),
            "post" => Some(Stabilise::Post),
            _ => None,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Stabilise::None => "none",
            Stabilise::Baumgarte => "baumgarte",
            Stabilise::Post => "post",
        }
    }
}

/// The maximal-coordinate state: per body, centre of mass, orientation, velocities (world).
#[derive(Clone, Debug, PartialEq)]
pub struct MaxState {
    pub x: Vec<DVec3>,
    pub rot: Vec<DQuat>,
    pub v: Vec<DVec3>,
    pub w: Vec<DVec3>,
}

impl MaxState {
    /// From forward kinematics of a reduced state.
    pub fn from_bodies(b: &[BodyWorld]) -> MaxState {
        MaxState {
            x: b.iter().map(|w| w.com).collect(),
            rot: b
                .iter()
                .map(|w| DQuat::from_mat3(&w.rot).normalize())
                .collect(),
            v: b.iter().map(|w| w.v_com).collect(),
            w: b.iter().map(|w| w.omega).collect(),
        }
    }
}

/// Per joint: its constraint rows at the current state.
#[derive(Clone, Debug)]
struct Rows {
    m: usize,
    /// `J` of the child body (m × 6, columns: linear then angular).
    jc: Blk,
    /// `J` of the parent body (m × 6; unused for a joint to the world).
    jp: Blk,
    /// `J̇ v`.
    jdv: [f64; 6],
    /// Position error `C`.
    c: [f64; 6],
}

/// Baraff's solver for one model: the rows, the factor, and scratch (no allocation per step).
#[derive(Clone, Debug)]
pub struct Baraff {
    rows: Vec<Rows>,
    /// Body nodes: `D⁻¹` and `L = D⁻¹ J_cᵀ`.
    db_inv: Vec<Blk>,
    lb: Vec<Blk>,
    /// Joint nodes: `D⁻¹` and `L = D⁻¹ J_p`.
    dj_inv: Vec<Blk>,
    lj: Vec<Blk>,
    /// Mass blocks and the accumulated `Σ J_pᵀ D⁻¹ J_p` of children.
    mb: Vec<Blk>,
    acc: Vec<Blk>,
    /// Right-hand sides and solution (bodies, joints).
    rb: Vec<[f64; 6]>,
    rj: Vec<[f64; 6]>,
    /// Two perpendicular unit vectors to each hinge's axis, in the parent's frame.
    perp: Vec<[DVec3; 2]>,
}

/// The parent-side data of a joint: (world anchor relative to the parent's COM, parent's
/// rotation), or the world itself.
fn anchor_parent(model: &Model, s: &MaxState, i: usize) -> (Option<usize>, DVec3, DMat3) {
    let b = &model.bodies[i];
    match b.parent {
        Some(p) => {
            let rp = DMat3::from_quat(s.rot[p]);
            (Some(p), rp * (b.origin - model.bodies[p].com), rp)
        }
        None => (None, b.origin, DMat3::IDENTITY),
    }
}

fn perpendiculars(a: DVec3) -> [DVec3; 2] {
    let h = if a.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
    let t1 = (h - a * a.dot(h)).normalize();
    [t1, a.cross(t1)]
}

impl Baraff {
    pub fn new(model: &Model) -> Baraff {
        let n = model.bodies.len();
        let rows = model
            .bodies
            .iter()
            .map(|b| {
                let m = match b.joint {
                    Joint::Hinge(_) => 5,
                    Joint::Ball => 3,
                    Joint::Prismatic(_) => {
                        unimplemented!("Baraff's method here joins bodies by hinges and balls only")
                    }
                };
                Rows {
                    m,
                    jc: Blk::zeros(m, 6),
                    jp: Blk::zeros(m, 6),
                    jdv: [0.0; 6],
                    c: [0.0; 6],
                }
            })
            .collect();
        let perp = model
            .bodies
            .iter()
            .map(|b| match b.joint {
                Joint::Hinge(axis) => perpendiculars(b.tree * axis),
                Joint::Ball => [DVec3::X, DVec3::Y],
                Joint::Prismatic(_) => {
                    unimplemented!("Baraff's method here joins bodies by hinges and balls only")
                }
            })
            .collect();
        Baraff {
            rows,
            db_inv: vec![Blk::zeros(6, 6); n],
            lb: vec![Blk::zeros(6, 6); n],
            dj_inv: vec![Blk::zeros(6, 6); n],
            lj: vec![Blk::zeros(6, 6); n],
            mb: vec![Blk::zeros(6, 6); n],
            acc: vec![Blk::zeros(6, 6); n],
            rb: vec![[0.0; 6]; n],
            rj: vec![[0.0; 6]; n],
            perp,
        }
    }

    /// The constraint rows, `J̇v` and `C` at state `s`, and the mass blocks.
    fn assemble(&mut self, model: &Model, s: &MaxState) {
        for (i, b) in model.bodies.iter().enumerate() {
            let rc_m = DMat3::from_quat(s.rot[i]);
            let r_c = rc_m * (-b.com);
            let (p, r_p, rp_m) = anchor_parent(model, s, i);
            let (xp, wp) = match p {
                Some(p) => (s.x[p], s.w[p]),
                None => (DVec3::ZERO, DVec3::ZERO),
            };
            let wc = s.w[i];
            let row = &mut self.rows[i];
            row.jc = Blk::zeros(row.m, 6);
            row.jp = Blk::zeros(row.m, 6);
            // point rows: C = (x_p + r_p) − (x_c + r_c)
            let sc = skew(r_c);
            let sp = skew(r_p);
            for k in 0..3 {
                row.jc.set(k, k, -1.0);
                row.jp.set(k, k, 1.0);
                for j in 0..3 {
                    row.jc.set(k, 3 + j, sc.col(j)[k]);
                    row.jp.set(k, 3 + j, -sp.col(j)[k]);
                }
            }
            let jdv = wp.cross(wp.cross(r_p)) - wc.cross(wc.cross(r_c));
            let c = (xp + r_p) - (s.x[i] + r_c);
            row.jdv[..3].copy_from_slice(&jdv.to_array());
            row.c[..3].copy_from_slice(&c.to_array());
            if let Joint::Hinge(axis) = b.joint {
                let a_w = rp_m * (b.tree * axis);
                let a_c = rc_m * axis;
                for (k, t) in self.perp[i].iter().enumerate() {
                    let u = rp_m * *t;
                    for j in 0..3 {
                        row.jc.set(3 + k, 3 + j, u[j]);
                        row.jp.set(3 + k, 3 + j, -u[j]);
                    }
                    row.jdv[3 + k] = wp.cross(u).dot(wc - wp);
                    row.c[3 + k] = u.dot(a_w.cross(a_c));
                }
            }
            // mass block: diag(m 1₃, R I Rᵀ)
            let iw = rc_m * b.inertia * rc_m.transpose();
            let mb = &mut self.mb[i];
            *mb = Blk::zeros(6, 6);
            for k in 0..3 {
                mb.set(k, k, b.mass);
                for j in 0..3 {
                    mb.set(3 + k, 3 + j, iw.col(j)[k]);
                }
            }
        }
    }

    /// Baraff's `factor`: leaves first, each body node then its joint node.
    fn factor(&mut self, model: &Model) -> Result<(), String> {
        for a in self.acc.iter_mut() {
            *a = Blk::zeros(6, 6);
        }
        for i in (0..model.bodies.len()).rev() {
            let mut db = self.mb[i];
            db.sub_assign(&self.acc[i]);
            self.db_inv[i] = db.inverse()?;
            let row = &self.rows[i];
            self.lb[i] = self.db_inv[i].mul_t(&row.jc); // 6 × m
            let dj = row.jc.mul(&self.lb[i]).neg(); // m × m
            self.dj_inv[i] = dj.inverse()?;
            if let Some(p) = model.bodies[i].parent {
                self.lj[i] = self.dj_inv[i].mul(&row.jp); // m × 6
                let upd = row.jp.tmul(&self.lj[i]); // 6 × 6
                self.acc[p].sub_assign(&upd.neg());
            }
        }
        Ok(())
    }

    /// Baraff's `solve` on the right-hand sides in `self.rb`, `self.rj` (overwritten by the
    /// solution: body accelerations or corrections, and the joint unknowns).
    fn solve(&mut self, model: &Model) {
        let n = model.bodies.len();
        for i in (0..n).rev() {
            let t = self.lb[i].tmv(&self.rb[i]);
            for (x, y) in self.rj[i].iter_mut().zip(t.iter()).take(self.rows[i].m) {
                *x -= y;
            }
            if let Some(p) = model.bodies[i].parent {
                let t = self.lj[i].tmv(&self.rj[i]);
                for (x, y) in self.rb[p].iter_mut().zip(t.iter()) {
                    *x -= y;
                }
            }
        }
        for i in 0..n {
            self.rb[i] = self.db_inv[i].mv(&self.rb[i]);
            self.rj[i] = self.dj_inv[i].mv(&self.rj[i]);
        }
        for i in 0..n {
            if let Some(p) = model.bodies[i].parent {
                let t = self.lj[i].mv(&self.rb[p]);
                for (x, y) in self.rj[i].iter_mut().zip(t.iter()).take(self.rows[i].m) {
                    *x -= y;
                }
            }
            let t = self.lb[i].mv(&self.rj[i]);
            for (x, y) in self.rb[i].iter_mut().zip(t.iter()) {
                *x -= y;
            }
        }
    }

    /// `J v` of joint i.
    fn jv(&self, model: &Model, s: &MaxState, i: usize) -> [f64; 6] {
        let row = &self.rows[i];
        let vc = [s.v[i].x, s.v[i].y, s.v[i].z, s.w[i].x, s.w[i].y, s.w[i].z];
        let mut o = row.jc.mv(&vc);
        if let Some(p) = model.bodies[i].parent {
            let vp = [s.v[p].x, s.v[p].y, s.v[p].z, s.w[p].x, s.w[p].y, s.w[p].z];
            let t = row.jp.mv(&vp);
            for (x, y) in o.iter_mut().zip(t.iter()) {
                *x += y;
            }
        }
        o
    }

    /// Body accelerations (linear of the COM, angular; world) for applied body forces and
    /// torques `f` (world; about each COM; gravity and gyroscopic terms added here).
    pub fn accelerations(
        &mut self,
        model: &Model,
        s: &MaxState,
        f: &[(DVec3, DVec3)],
        stab: Stabilise,
        beta: f64,
        out: &mut [(DVec3, DVec3)],
    ) -> Result<(), String> {
        self.assemble(model, s);
        self.factor(model)?;
        for (i, b) in model.bodies.iter().enumerate() {
            let r = DMat3::from_quat(s.rot[i]);
            let iw = r * b.inertia * r.transpose();
            let (fe, te) = f.get(i).copied().unwrap_or((DVec3::ZERO, DVec3::ZERO));
            let force = fe + model.gravity * b.mass;
            let torque = te - s.w[i].cross(iw * s.w[i]);
            self.rb[i] = [force.x, force.y, force.z, torque.x, torque.y, torque.z];
            let m = self.rows[i].m;
            let jv = if stab == Stabilise::Baumgarte {
                self.jv(model, s, i)
            } else {
                [0.0; 6]
            };
            let row = &self.rows[i];
            let mut rj = [0.0; 6];
            for k in 0..m {
                rj[k] = -row.jdv[k];
                if stab == Stabilise::Baumgarte {
                    rj[k] -= 2.0 * beta * jv[k] + beta * beta * row.c[k];
                }
            }
            self.rj[i] = rj;
        }
        self.solve(model);
        for (o, r) in out.iter_mut().zip(self.rb.iter()) {
            *o = (DVec3::new(r[0], r[1], r[2]), DVec3::new(r[3], r[4], r[5]));
        }
        Ok(())
    }

    /// Solves `[M Jᵀ; J 0] [Δ; μ] = [0; r]` at state `s` with `r` per joint from `rhs`: the
    /// mass-weighted correction `Δ` that makes `J Δ = r` (into `self.rb`).
    fn correction(
        &mut self,
        model: &Model,
        s: &MaxState,
        rhs: impl Fn(&Self, usize) -> [f64; 6],
    ) -> Result<(), String> {
        self.assemble(model, s);
        self.factor(model)?;
        for i in 0..model.bodies.len() {
            self.rb[i] = [0.0; 6];
            let r = rhs(self, i);
            let mut rj = [0.0; 6];
            rj[..self.rows[i].m].copy_from_slice(&r[..self.rows[i].m]);
            self.rj[i] = rj;
        }
        self.solve(model);
        Ok(())
    }

    /// Post-stabilisation: positions, then velocities, projected onto the constraints (one
    /// Newton step each, mass-weighted, with the tree factorisation).
    pub fn project(&mut self, model: &Model, s: &mut MaxState) -> Result<(), String> {
        // J Δx = −C: C is (parent − child), the sign of J, so Δx solves it directly
        self.correction(model, s, |b, i| b.rows[i].c.map(|x| -x))?;
        for i in 0..model.bodies.len() {
            let d = self.rb[i];
            s.x[i] += DVec3::new(d[0], d[1], d[2]);
            s.rot[i] = (quat_exp(DVec3::new(d[3], d[4], d[5])) * s.rot[i]).normalize();
        }
        self.correction(model, s, |b, i| b.jv(model, s, i).map(|x| -x))?;
        for i in 0..model.bodies.len() {
            let d = self.rb[i];
            s.v[i] += DVec3::new(d[0], d[1], d[2]);
            s.w[i] += DVec3::new(d[3], d[4], d[5]);
        }
        Ok(())
    }

    /// The joints' drift: the largest anchor separation (m) and hinge axis misalignment (rad).
    pub fn drift(&mut self, model: &Model, s: &MaxState) -> (f64, f64) {
        self.assemble(model, s);
        self.row_drift()
    }

    /// [`Baraff::drift`] of the rows last assembled (by a step or a projection).
    pub fn row_drift(&self) -> (f64, f64) {
        let (mut lin, mut ang) = (0.0f64, 0.0f64);
        for r in &self.rows {
            lin = lin.max(DVec3::new(r.c[0], r.c[1], r.c[2]).length());
            if r.m == 5 {
                ang = ang.max((r.c[3] * r.c[3] + r.c[4] * r.c[4]).sqrt());
            }
        }
        (lin, ang)
    }
}

/// Joint torques (generalized forces `tau`, ball torques in the child frame) and the joint
/// damping `damping` (the model's, or 0) as equal and opposite world torques on each joint's two bodies; `f` gets them added.
pub fn joint_torques(
    model: &Model,
    s: &MaxState,
    tau: &[f64],
    damping: f64,
    f: &mut [(DVec3, DVec3)],
) {
    for (i, b) in model.bodies.iter().enumerate() {
        let rc = DMat3::from_quat(s.rot[i]);
        let wp = b.parent.map(|p| s.w[p]).unwrap_or(DVec3::ZERO);
        let wrel = s.w[i] - wp;
        let t = match b.joint {
            Joint::Hinge(axis) => {
                let rp = b
                    .parent
                    .map(|p| DMat3::from_quat(s.rot[p]))
                    .unwrap_or(DMat3::IDENTITY);
                let a = rp * (b.tree * axis);
                let tq = tau.get(b.v_index).copied().unwrap_or(0.0) - damping * a.dot(wrel);
                a * tq
            }
            Joint::Ball => {
                let k = b.v_index;
                let tl = if tau.len() >= k + 3 {
                    DVec3::new(tau[k], tau[k + 1], tau[k + 2])
                } else {
                    DVec3::ZERO
                };
                rc * tl - wrel * damping
            }
            Joint::Prismatic(_) => unreachable!("Baraff::new refuses prismatic joints"),
        };
        f[i].1 += t;
        if let Some(p) = b.parent {
            f[p].1 -= t;
        }
    }
}

/// Joint accelerations from body accelerations (world, COM linear and angular), for the
/// comparison with the reduced-coordinate methods.
pub fn joint_accelerations(
    model: &Model,
    s: &MaxState,
    acc: &[(DVec3, DVec3)],
    qd: &[f64],
    qdd: &mut [f64],
) {
    for (i, b) in model.bodies.iter().enumerate() {
        let (wp, alpha_p, rp) = match b.parent {
            Some(p) => (s.w[p], acc[p].1, DMat3::from_quat(s.rot[p])),
            None => (DVec3::ZERO, DVec3::ZERO, DMat3::IDENTITY),
        };
        let k = b.v_index;
        match b.joint {
            Joint::Hinge(axis) => {
                let a = rp * (b.tree * axis);
                qdd[k] = a.dot(acc[i].1 - alpha_p - wp.cross(a * qd[k]));
            }
            Joint::Ball => {
                let rc = DMat3::from_quat(s.rot[i]);
                let wrel = rc * DVec3::new(qd[k], qd[k + 1], qd[k + 2]);
                let x = rc.transpose() * (acc[i].1 - alpha_p - s.w[i].cross(wrel));
                qdd[k..k + 3].copy_from_slice(&x.to_array());
            }
            Joint::Prismatic(_) => unreachable!("Baraff::new refuses prismatic joints"),
        }
    }
}

/// Reduced coordinates read from a maximal state (joint angles and rates as the
/// reduced-coordinate methods define them; the joints' drift is ignored).
pub fn reduced_from_max(model: &Model, s: &MaxState, q: &mut [f64], qd: &mut [f64]) {
    for (i, b) in model.bodies.iter().enumerate() {
        let (rp, wp) = match b.parent {
            Some(p) => (s.rot[p], s.w[p]),
            None => (DQuat::IDENTITY, DVec3::ZERO),
        };
        let tree = DQuat::from_mat3(&b.tree);
        let rel = ((rp * tree).inverse() * s.rot[i]).normalize();
        let wrel_child = s.rot[i].inverse() * (s.w[i] - wp);
        match b.joint {
            Joint::Hinge(axis) => {
                let v = DVec3::new(rel.x, rel.y, rel.z);
                q[b.q_index] = 2.0 * libm::atan2(v.dot(axis), rel.w);
                qd[b.v_index] = axis.dot(wrel_child);
            }
            Joint::Ball => {
                let r = if rel.w < 0.0 { -rel } else { rel };
                q[b.q_index..b.q_index + 4].copy_from_slice(&[r.x, r.y, r.z, r.w]);
                qd[b.v_index..b.v_index + 3].copy_from_slice(&wrel_child.to_array());
            }
            Joint::Prismatic(_) => unreachable!("Baraff::new refuses prismatic joints"),
        }
    }
}
