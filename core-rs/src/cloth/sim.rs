//! The cloth lab: state, the three solvers' steps, metrics, explosion detection, grabbing, the
//! one-iteration-at-a-time debug mode and the trace hash.

use std::cell::RefCell;

use super::collide::{
    generate_contacts, project_contact, project_particle, velocity_update, Contact, Obstacles,
};
use super::hash_grid::HashGrid;
use super::integrate::{step_ode, OdeScratch};
use super::mass_spring::{flat_to_planar, planar_to_flat, SpringModel};
use super::mesh::{Colour, Grid, LinkKind, Links};
use super::params::{ClothParams, Solver};
use super::pbd::{correct_stiffness, damp_velocities, project_distance, project_links};
use super::sweep::{any_longer, lengths, sweep, to_flat, to_soa, Pbd, Points, Soa, Xpbd};
use super::xpbd;
use crate::collisions::Response;
use crate::common::hash::Fnv64;
use crate::integrators::Method;

/// A link stretched to more than this many times its rest length means the state exploded.
pub const STRETCH_LIMIT: f32 = 10.0;
/// The per-step runaway test looks at links with l² > STRETCH_MARGIN·(STRETCH_LIMIT·l0)².
const STRETCH_MARGIN: f32 = 0.998;

/// The stretch metrics of x and their work arrays (see [`Cloth::measure`]).
#[derive(Clone, Debug, Default)]
struct StretchCache {
    /// The values below are not those of the current x.
    stale: bool,
    max_stretch: f32,
    rms: f32,
    xs: Soa,
    lens: Vec<f32>,
}

/// Max structural stretch, RMS constraint error and (largest l/l0, its colour) of the link
/// lengths `lens` (link order): per colour (one rest length each) the longest link and
/// Σ (l − l0)², in four interleaved partial sums (a fixed order: the same bits everywhere).
fn stretch_stats(colours: &[Colour], links: &Links, lens: &[f32]) -> (f32, f32, (f32, usize)) {
    let mut max_s = 0.0f32;
    let mut worst = (0.0f32, 0usize);
    let mut sum2 = [0.0f64; 4];
    let mut off = 0;
    for (ci, col) in colours.iter().enumerate() {
        let ls = &lens[off..off + col.len()];
        let l0 = col.rest;
        let mut lmax = [0.0f32; 4];
        let (quads, rest) = ls.as_chunks::<4>();
        for q in quads {
            for t in 0..4 {
                lmax[t] = if q[t] > lmax[t] { q[t] } else { lmax[t] };
                let e = f64::from(q[t] - l0);
                sum2[t] += e * e;
            }
        }
        for (t, &l) in rest.iter().enumerate() {
            lmax[t] = if l > lmax[t] { l } else { lmax[t] };
            let e = f64::from(l - l0);
            sum2[t] += e * e;
        }
        let lm = lmax.iter().fold(0.0f32, |m, &l| if l > m { l } else { m });
        // max of l/l0 = (max l)/l0: division by l0 > 0 is monotonic
        let ratio = lm / l0;
        if ratio > worst.0 {
            worst = (ratio, ci);
        }
        if col.kind == LinkKind::Structural && ratio - 1.0 > max_s {
            max_s = ratio - 1.0;
        }
        off += col.len();
    }
    let total = (sum2[0] + sum2[1]) + (sum2[2] + sum2[3]);
    let rms = if links.is_empty() {
        0.0
    } else {
        f64::sqrt(total / links.len() as f64) as f32
    };
    (max_s, rms, worst)
}
/// Most self-collision partners of one particle per step.
const SELF_PAIRS_PER_PARTICLE: usize = 8;
/// Largest coordinate (m) of a grab target, in units of the cloth size, around the origin.
const GRAB_BOX: f32 = 3.0;
/// Largest speed (m/s) of a grabbed vertex: a drag faster than the cloth can follow would
/// stretch the links past the explosion limit.
const GRAB_SPEED: f32 = 5.0;

/// Where the debug mode stands inside a step: substep s (XPBD; PBD has one) and the number of
/// solver iterations already done in it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DebugProjection {
    /// Substep being solved (0-based).
    pub substep: u32,
    /// Iterations done in this substep.
    pub iteration: u32,
}

/// A cloth under one solver.
#[derive(Clone, Debug)]
pub struct Cloth {
    p: ClothParams,
    grid: Grid,
    links: Links,
    /// The links as colours of runs (same order), for the fast sweep.
    colours: Vec<Colour>,
    /// Particle mass m (kg).
    m: f32,
    /// Inverse masses from the pinning preset (1/kg).
    w_pin: Vec<f32>,
    /// Inverse masses used by the solvers (w_pin, with the grabbed particle at 0).
    w: Vec<f32>,
    /// Positions x (m), flat xyz.
    x: Vec<f32>,
    /// Velocities v (m/s), flat xyz.
    v: Vec<f32>,
    /// Verlet's x_{n−1} (m).
    x_prev: Vec<f32>,
    verlet_ready: bool,
    /// Predicted positions p (m) of PBD/XPBD.
    pred: Soa,
    /// x and v as three arrays each while a PBD/XPBD step runs (copied from and back to
    /// `x`, `v` around the step and after each substep in debug mode).
    xs: Soa,
    vs: Soa,
    /// Flat copy of `pred` for the spatial hash (self-collision).
    pred_flat: Vec<f32>,
    /// Link lengths (m), in link order (scratch of `measure`).
    lens: Vec<f32>,
    /// The stretch metrics, computed from x when read rather than every step.
    stretch: RefCell<StretchCache>,
    /// XPBD multipliers λ, one per link.
    lambda: Vec<f32>,
    contacts: Vec<Contact>,
    pairs: Vec<(u32, u32)>,
    hash: HashGrid,
    ode: OdeScratch,
    /// The mass-spring state during a step, planar (all x, then all y, then all z): x, v,
    /// Verlet's x_{n−1}; converted from and back to the flat arrays once per step.
    ms_x: Vec<f32>,
    ms_v: Vec<f32>,
    ms_prev: Vec<f32>,
    /// Flat work arrays of the link-by-link force fallback.
    ms_flat: [Vec<f32>; 3],
    grab: Option<(usize, [f32; 3])>,
    t: f64,
    steps: u64,
    trace: Fnv64,
    trace_on: bool,
    exploded: Option<String>,
    notices: Vec<String>,
    debug: Option<DebugProjection>,
    debug_dp: Vec<f32>,
}

impl Cloth {
    /// A cloth at rest in its start pose. Grid sizes out of range are clamped (see
    /// [`Cloth::take_notices`]); other bad parameters are errors.
    pub fn new(mut params: ClothParams) -> Result<Cloth, String> {
        let mut notices = Vec::new();
        for name in ["nx", "ny"] {
            let v = params.get(name)?;
            if let Some(n) = params.set(name, v)? {
                notices.push(n);
            }
        }
        let grid = Grid::new(params.nx, params.ny, params.size)?;
        let mut c = Cloth {
            p: params,
            grid,
            links: Links::default(),
            colours: Vec::new(),
            m: 0.0,
            w_pin: Vec::new(),
            w: Vec::new(),
            x: Vec::new(),
            v: Vec::new(),
            x_prev: Vec::new(),
            verlet_ready: false,
            pred: Default::default(),
            xs: Default::default(),
            vs: Default::default(),
            pred_flat: Vec::new(),
            lens: Vec::new(),
            stretch: RefCell::default(),
            lambda: Vec::new(),
            contacts: Vec::new(),
            pairs: Vec::new(),
            hash: HashGrid::new(),
            ode: OdeScratch::default(),
            ms_x: Vec::new(),
            ms_v: Vec::new(),
            ms_prev: Vec::new(),
            ms_flat: Default::default(),
            grab: None,
            t: 0.0,
            steps: 0,
            trace: Fnv64::new(),
            trace_on: false,
            exploded: None,
            notices,
            debug: None,
            debug_dp: Vec::new(),
        };
        c.rebuild_links();
        c.reset();
        Ok(c)
    }

    /// Back to the start pose at rest, t = 0; the trace hash restarts, the grab is released.
    pub fn reset(&mut self) {
        let n = self.grid.len();
        self.m = self.p.mass / n as f32;
        let w = 1.0 / self.m;
        self.w_pin = (0..n)
            .map(|i| {
                if self.grid.pinned(self.p.pin, i) {
                    0.0
                } else {
                    w
                }
            })
            .collect();
        self.w = self.w_pin.clone();
        self.x = self.grid.rest_positions(self.p.height);
        self.v = vec![0.0; 3 * n];
        self.x_prev = self.x.clone();
        self.verlet_ready = false;
        to_soa(&self.x, &mut self.pred);
        to_soa(&self.x, &mut self.xs);
        to_soa(&self.v, &mut self.vs);
        self.pred_flat = self.x.clone();
        self.lambda = vec![0.0; self.links.len()];
        self.debug_dp = vec![0.0; self.links.len()];
        self.grab = None;
        self.t = 0.0;
        self.steps = 0;
        self.trace = Fnv64::new();
        self.exploded = None;
        self.debug = None;
        self.measure(false);
    }

    /// Sets one parameter by name (see [`super::PARAM_NAMES`]). Mesh parameters (nx, ny, size,
    /// height, pin) rebuild and reset the cloth. Returns a notice when a grid size was clamped.
    pub fn set_param(&mut self, name: &str, value: f64) -> Result<Option<String>, String> {
        let mut p = self.p;
        let notice = p.set(name, value)?;
        if ClothParams::rebuilds(name) {
            let grid = Grid::new(p.nx, p.ny, p.size)?;
            self.p = p;
            if grid != self.grid {
                self.grid = grid;
                self.rebuild_links();
            }
            self.reset();
        } else {
            if name == "mass" {
                // keep the state, rescale the masses
                let n = self.grid.len();
                self.m = p.mass / n as f32;
                let w = 1.0 / self.m;
                for i in 0..n {
                    self.w_pin[i] = if self.w_pin[i] > 0.0 { w } else { 0.0 };
                    self.w[i] = if self.w[i] > 0.0 { w } else { 0.0 };
                }
            }
            if name == "solver" || name == "dt" {
                self.verlet_ready = false;
                self.debug = None;
            }
            self.p = p;
        }
        if let Some(n) = &notice {
            self.notices.push(n.clone());
        }
        Ok(notice)
    }

    fn rebuild_links(&mut self) {
        self.colours = Colour::build(&self.grid);
        self.links = Links::from_colours(&self.colours);
    }

    /// The value of one parameter (see [`ClothParams::get`]).
    pub fn param(&self, name: &str) -> Result<f64, String> {
        self.p.get(name)
    }

    /// All parameters.
    pub fn params(&self) -> &ClothParams {
        &self.p
    }

    /// Notices produced since the last call (clamped grid sizes), oldest first.
    pub fn take_notices(&mut self) -> Vec<String> {
        std::mem::take(&mut self.notices)
    }

    /// Advances `n` steps of Δt; stops early when the state explodes. Returns the steps taken.
    /// A debug step in progress is finished first (and counts as one).
    pub fn step(&mut self, n: u64) -> u64 {
        let mut done = 0;
        while done < n && self.exploded.is_none() {
            if self.debug.is_some() {
                while self.debug.is_some() && self.exploded.is_none() {
                    let _ = self.debug_iterate();
                }
            } else {
                self.step_once();
            }
            done += 1;
        }
        done
    }

    fn step_once(&mut self) {
        match self.p.solver {
            Solver::MassSpring(method) => {
                self.apply_grab();
                self.mass_spring_step(method);
                self.finish_step(false);
            }
            Solver::Pbd | Solver::Xpbd => {
                let (subs, iters) = self.substeps_iterations();
                self.apply_grab();
                self.load_soa();
                for _ in 0..subs {
                    self.begin_substep(false);
                    for k in 0..iters {
                        self.iterate(false, k == 0);
                    }
                    self.end_substep();
                }
                self.store_soa();
                self.finish_step(true);
            }
        }
    }

    /// x, v → the three-array copies the position-based step works on.
    fn load_soa(&mut self) {
        to_soa(&self.x, &mut self.xs);
        to_soa(&self.v, &mut self.vs);
    }

    /// The three-array copies → x, v.
    fn store_soa(&mut self) {
        to_flat(&self.xs, &mut self.x);
        to_flat(&self.vs, &mut self.v);
    }

    /// (substeps, iterations) of the position-based solvers: PBD takes one substep.
    fn substeps_iterations(&self) -> (u32, u32) {
        match self.p.solver {
            Solver::Xpbd => (self.p.substeps, self.p.iterations),
            _ => (1, self.p.iterations),
        }
    }

    /// Substep length h (s): Δt for PBD and mass-spring, Δt/substeps for XPBD.
    fn h(&self) -> f32 {
        match self.p.solver {
            Solver::Xpbd => self.p.dt / self.p.substeps as f32,
            _ => self.p.dt,
        }
    }

    /// Moves the grabbed particle toward its target by at most min(one grid spacing,
    /// GRAB_SPEED·Δt) and holds it there (w = 0, v = 0).
    fn apply_grab(&mut self) {
        let Some((i, target)) = self.grab else {
            return;
        };
        let o = 3 * i;
        let d = [
            target[0] - self.x[o],
            target[1] - self.x[o + 1],
            target[2] - self.x[o + 2],
        ];
        let l = f32::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        let reach = self.grid.spacing.min(GRAB_SPEED * self.p.dt);
        let s = if l > reach { reach / l } else { 1.0 };
        for a in 0..3 {
            self.x[o + a] += s * d[a];
            self.v[o + a] = 0.0;
            self.x_prev[o + a] = self.x[o + a];
        }
    }

    fn mass_spring_step(&mut self, method: Method) {
        let p = self.p;
        let dt = p.dt;
        let obs = Obstacles::from_params(&p);
        let mut model = SpringModel {
            links: &self.links,
            colours: &self.colours,
            flat: &mut self.ms_flat,
            k: [p.k, p.k, p.k * p.bending],
            nu: [p.nu, p.nu, p.nu * p.bending],
            m: self.m,
            w: &self.w,
            g: p.g,
            air: p.air,
            wind: p.wind,
            penalty: (p.response == Response::Penalty).then_some((obs, p.k_pen, p.c_pen)),
        };
        // the state in planar layout for the whole step (every formula below and in step_ode
        // works component by component: the same bits as on flat xyz)
        flat_to_planar(&self.x, &mut self.ms_x);
        flat_to_planar(&self.v, &mut self.ms_v);
        let verlet = method == Method::Verlet;
        if verlet && !self.verlet_ready {
            // x_{−1} = x_0 − v_0 dt + ½ a_0 dt²
            let mut a = vec![0.0; self.x.len()];
            model.accel(&self.ms_x, &self.ms_v, &mut a);
            self.ms_prev.resize(self.x.len(), 0.0);
            for i in 0..self.x.len() {
                self.ms_prev[i] = self.ms_x[i] - self.ms_v[i] * dt + 0.5 * a[i] * dt * dt;
            }
            self.verlet_ready = true;
        } else if verlet {
            flat_to_planar(&self.x_prev, &mut self.ms_prev);
        }
        if !verlet {
            self.verlet_ready = false;
        }
        step_ode(
            method,
            &mut self.ms_x,
            &mut self.ms_v,
            &mut self.ms_prev,
            dt,
            &mut self.ode,
            |x, v, a| model.accel(x, v, a),
        );
        planar_to_flat(&self.ms_x, &mut self.x);
        planar_to_flat(&self.ms_v, &mut self.v);
        if verlet {
            planar_to_flat(&self.ms_prev, &mut self.x_prev);
        }
        let n = self.grid.len();
        if p.response == Response::Projection {
            for i in 0..n {
                if self.w[i] == 0.0 {
                    continue;
                }
                let o = 3 * i;
                if project_particle(
                    &obs,
                    p.restitution,
                    p.friction,
                    &mut self.x[o..o + 3],
                    &mut self.v[o..o + 3],
                ) {
                    for a in 0..3 {
                        // keep Verlet consistent: x_{n−1} = x_n − v_n dt
                        self.x_prev[o + a] = self.x[o + a] - self.v[o + a] * dt;
                    }
                }
            }
        }
        if p.self_collision {
            self.find_self_pairs(false);
            let h = p.thickness;
            for k in 0..self.pairs.len() {
                let (i, j) = (self.pairs[k].0 as usize, self.pairs[k].1 as usize);
                let (a, b) = (3 * i, 3 * j);
                let d = [
                    self.x[a] - self.x[b],
                    self.x[a + 1] - self.x[b + 1],
                    self.x[a + 2] - self.x[b + 2],
                ];
                let l = f32::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
                if l >= h || l <= 0.0 {
                    continue;
                }
                project_distance(&mut self.x, &self.w, i, j, h, 1.0);
                // remove the approaching part of the relative normal velocity (inelastic)
                let n = [d[0] / l, d[1] / l, d[2] / l];
                let vr = (self.v[a] - self.v[b]) * n[0]
                    + (self.v[a + 1] - self.v[b + 1]) * n[1]
                    + (self.v[a + 2] - self.v[b + 2]) * n[2];
                let ws = self.w[i] + self.w[j];
                if vr < 0.0 && ws > 0.0 {
                    for c in 0..3 {
                        self.v[a + c] -= self.w[i] / ws * vr * n[c];
                        self.v[b + c] += self.w[j] / ws * vr * n[c];
                    }
                }
                for c in 0..3 {
                    self.x_prev[a + c] = self.x[a + c] - self.v[a + c] * dt;
                    self.x_prev[b + c] = self.x[b + c] - self.v[b + c] * dt;
                }
            }
        }
    }

    /// Self-collision candidates from the predicted positions (PBD/XPBD) or from x
    /// (mass-spring): pairs closer than the thickness h, except grid neighbours whose rest
    /// distance is below 1.5 h.
    fn find_self_pairs(&mut self, predicted: bool) {
        let h = self.p.thickness;
        if predicted {
            to_flat(&self.pred, &mut self.pred_flat);
        }
        let pos = if predicted { &self.pred_flat } else { &self.x };
        self.hash.build(pos, h);
        let grid = self.grid;
        self.hash.pairs(
            pos,
            h,
            SELF_PAIRS_PER_PARTICLE,
            |i, j| grid.rest_distance(i, j) < 1.5 * h,
            &mut self.pairs,
        );
    }

    /// Algorithm 1, lines 3–6 (XPBD: the same per substep of length h), on `xs`, `vs`, `pred`.
    ///
    /// `reset_lambda`: set every λ to 0 (the debug path); the fast path instead lets its first
    /// sweep of the substep take λ = 0 ([`sweep`]).
    fn begin_substep(&mut self, reset_lambda: bool) {
        let p = self.p;
        let h = self.h();
        let n = self.grid.len();
        let obs = Obstacles::from_params(&p);
        let penalty = p.response == Response::Penalty;
        if penalty {
            for i in 0..n {
                let wi = self.w[i];
                if wi == 0.0 {
                    continue;
                }
                let (xi, mut vi) = (self.xs.get(i), self.vs.get(i));
                // f_ext/m = g + (−air (v − wind)) + w·penalty
                let mut f = [0.0f32; 3];
                super::collide::add_penalty(&obs, p.k_pen, p.c_pen, xi, vi, &mut f);
                for c in 0..3 {
                    let g = if c == 1 { -p.g } else { 0.0 };
                    let a = g - p.air * (vi[c] - p.wind[c]) + wi * f[c];
                    // (3) v_i ← v_i + Δt w_i f_ext(x_i)
                    vi[c] += h * a;
                }
                self.vs.set(i, vi);
            }
        } else {
            for c in 0..3 {
                let g = if c == 1 { -p.g } else { 0.0 };
                external_forces(&mut self.vs[c], &self.w, h, g, p.air, p.wind[c]);
            }
        }
        // (4) dampVelocities(v_1, …, v_N); XPBD spreads k_damping over its substeps
        let kd = match p.solver {
            Solver::Xpbd => correct_stiffness(p.damping, p.substeps, true),
            _ => p.damping,
        };
        damp_velocities(&self.xs, &mut self.vs, &self.w, kd);
        for c in 0..3 {
            predict(&mut self.pred[c], &self.xs[c], &self.vs[c], h);
        }
        // (6) generateCollisionConstraints(x_i → p_i)
        self.contacts.clear();
        if !penalty && (obs.ground || obs.sphere.is_some() || obs.capsule.is_some()) {
            let ground_only = obs.sphere.is_none() && obs.capsule.is_none();
            let (pred, vs, out) = (&self.pred, &self.vs, &mut self.contacts);
            // with the ground alone, a branch-free (vectorised) pass first: any free particle
            // below y = 0?
            let any_below = !ground_only
                || (self.w.iter().zip(&pred[1]))
                    .fold(false, |acc, (&wi, &y)| acc | ((wi != 0.0) & (y < 0.0)));
            let scan = if any_below { self.w.len() } else { 0 };
            for (i, (&wi, &y)) in self.w[..scan].iter().zip(&pred[1]).enumerate() {
                // with the ground alone, only particles below y = 0 can collide
                let below = y < 0.0;
                if wi == 0.0 || (ground_only && !below) {
                    continue;
                }
                generate_contacts(&obs, i, pred.get(i), vs.get(i), out);
            }
        }
        if p.self_collision {
            self.find_self_pairs(true);
        } else {
            self.pairs.clear();
        }
        // XPBD: λ ← 0 at the start of the substep
        if reset_lambda {
            self.lambda.fill(0.0);
        }
    }

    /// Algorithm 1, line 8: one solver iteration, projectConstraints(C_1, …, C_{M+Mcoll}, p):
    /// the links (Gauss–Seidel, PBD stiffness k' or XPBD compliance), then the collision
    /// constraints and the self-collision pairs with stiffness 1. `record` takes the debug
    /// path: link by link, recording each correction, in the same order and with the same bits
    /// as the fast colour sweep.
    ///
    /// `first`: the first iteration of the substep (the fast sweep then takes λ = 0).
    fn iterate(&mut self, record: bool, first: bool) {
        let p = self.p;
        let h = self.h();
        match p.solver {
            Solver::Pbd => {
                let ns = p.iterations;
                let k = correct_stiffness(p.stiffness, ns, p.stiffness_correction);
                let kb = correct_stiffness(p.stiffness * p.bending, ns, p.stiffness_correction);
                if record {
                    let dp = Some(&mut self.debug_dp[..]);
                    project_links(&self.links, [k, k, kb], &mut self.pred, &self.w, dp);
                } else {
                    // a kind of stiffness 0 is skipped, as project_links does
                    let rule = [k, k, kb].map(|k| (k != 0.0).then_some(Pbd(k)));
                    sweep(
                        &self.colours,
                        rule,
                        &mut self.pred,
                        &self.w,
                        &mut self.lambda,
                        first,
                    );
                }
            }
            _ => {
                // α̃ = α/h²
                let at = p.compliance / (h * h);
                let atb = (p.bending > 0.0).then(|| at / p.bending);
                let ats = [Some(at), Some(at), atb];
                if record {
                    let dp = Some(&mut self.debug_dp[..]);
                    xpbd::project_links(
                        &self.links,
                        ats,
                        &mut self.pred,
                        &self.w,
                        &mut self.lambda,
                        dp,
                    );
                } else {
                    let rule = ats.map(|a| a.map(Xpbd));
                    sweep(
                        &self.colours,
                        rule,
                        &mut self.pred,
                        &self.w,
                        &mut self.lambda,
                        first,
                    );
                }
            }
        }
        for c in &self.contacts {
            project_contact(c, &mut self.pred);
        }
        let th = p.thickness;
        for k in 0..self.pairs.len() {
            let (i, j) = (self.pairs[k].0 as usize, self.pairs[k].1 as usize);
            let (a, b) = (self.pred.get(i), self.pred.get(j));
            let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
            // C = |p_i − p_j| − h ≥ 0
            if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < th * th {
                project_distance(&mut self.pred, &self.w, i, j, th, 1.0);
            }
        }
    }

    /// Algorithm 1, lines 10–11, on `xs`, `vs`, `pred`.
    fn end_substep(&mut self) {
        let h = self.h();
        for c in 0..3 {
            update_velocities(&mut self.vs[c], &mut self.xs[c], &self.pred[c], &self.w, h);
        }
        // (11) velocityUpdate(v_1, …, v_N): friction and restitution of colliding vertices
        for c in &self.contacts {
            velocity_update(c, self.p.restitution, self.p.friction, &mut self.vs);
        }
    }

    /// Time, step count, metrics, explosion check and trace hash after a full step.
    fn finish_step(&mut self, xs_current: bool) {
        self.t += f64::from(self.p.dt);
        self.steps += 1;
        self.measure(xs_current);
        if self.trace_on {
            for &a in self.x.iter().chain(self.v.iter()) {
                self.trace.write(&a.to_bits().to_le_bytes());
            }
        }
    }

    /// The explosion test (non-finite state, or a link longer than [`STRETCH_LIMIT`] × its rest
    /// length) after every step; the stretch metrics are left to be computed when read
    /// ([`Cloth::max_stretch`], [`Cloth::constraint_error`]: once per displayed frame in the
    /// page), unless some link comes near the limit, when they are computed here and name the
    /// link. `xs_current`: `xs` already holds x (after a position-based step); otherwise it is
    /// copied from x first.
    fn measure(&mut self, xs_current: bool) {
        let finite = self
            .x
            .iter()
            .chain(self.v.iter())
            .fold(true, |ok, a| ok & a.is_finite());
        if !finite {
            let i = self
                .x
                .iter()
                .chain(self.v.iter())
                .position(|a| !a.is_finite())
                .unwrap_or(0);
            let n3 = self.x.len();
            let (what, k) = if i < n3 {
                ("position", i)
            } else {
                ("velocity", i - n3)
            };
            let msg = format!("the {what} of particle {} is not finite", k / 3);
            self.stretch.get_mut().stale = true;
            self.explode(msg);
            return;
        }
        if !xs_current {
            to_soa(&self.x, &mut self.xs);
        }
        // l² ≤ 0.998 (10 l0)² gives l/l0 < 10 whatever the rounding: no link can fail the
        // exact test below, which runs only when one comes that near
        if !any_longer(
            &self.colours,
            &self.xs,
            STRETCH_MARGIN * STRETCH_LIMIT * STRETCH_LIMIT,
        ) {
            self.stretch.get_mut().stale = true;
            return;
        }
        self.lens.resize(self.links.len(), 0.0);
        lengths(&self.colours, &self.xs, &mut self.lens);
        let (max_stretch, rms, worst) = stretch_stats(&self.colours, &self.links, &self.lens);
        *self.stretch.get_mut() = StretchCache {
            stale: false,
            max_stretch,
            rms,
            ..std::mem::take(self.stretch.get_mut())
        };
        if worst.0 > STRETCH_LIMIT {
            // the first link of the worst colour with that length
            let start: usize = self.colours[..worst.1].iter().map(Colour::len).sum();
            let col = &self.colours[worst.1];
            let k = (start..start + col.len())
                .find(|&c| self.lens[c] / col.rest == worst.0)
                .unwrap_or(start);
            let kind = ["structural", "shear", "bending"][self.links.kind[k] as usize];
            let msg = format!(
                "the {kind} link between particles {} and {} is stretched to {:.1}× its rest length (limit {STRETCH_LIMIT}×)",
                self.links.i[k], self.links.j[k], worst.0
            );
            self.explode(msg);
        }
    }

    /// (max structural stretch, RMS constraint error) of the current x, computed if stale.
    fn stretch_metrics(&self) -> (f32, f32) {
        let mut c = self.stretch.borrow_mut();
        if c.stale {
            let StretchCache { xs, lens, .. } = &mut *c;
            to_soa(&self.x, xs);
            lens.resize(self.links.len(), 0.0);
            lengths(&self.colours, xs, lens);
            let (m, r, _) = stretch_stats(&self.colours, &self.links, lens);
            (c.max_stretch, c.rms, c.stale) = (m, r, false);
        }
        (c.max_stretch, c.rms)
    }

    fn explode(&mut self, what: String) {
        let p = &self.p;
        let l0 = self.grid.spacing;
        // equivalent linear stiffness of one structural spring: k/l0 (N/m)
        let keff = p.k / l0;
        let tau = f32::sqrt(self.m / keff);
        let hint = match p.solver {
            Solver::MassSpring(m) => format!(
                "Stability hint: dt = {:.3e} s against √(m/k) = √({:.3e} kg / {:.3e} N/m) = {:.3e} s (m per particle, k = k/l0 of one structural spring); {} needs dt well below √(m/k) (and enough damping ν). Lower dt or k, or raise ν, then reset.",
                p.dt, self.m, keff, tau, m.name()
            ),
            Solver::Pbd | Solver::Xpbd => format!(
                "Parameters to check: dt = {:.3e} s, iterations = {}, substeps = {}, compliance = {:.3e} m/N (a grabbed vertex dragged too fast, or a huge dt, can do this). Lower dt, then reset.",
                p.dt, p.iterations, p.substeps, p.compliance
            ),
        };
        self.exploded = Some(format!(
            "{} exploded at t = {:.4} s (step {}): {what}. {hint}",
            p.solver.name(),
            self.t,
            self.steps
        ));
        self.debug = None;
    }

    /// Debug mode: one solver iteration (PBD/XPBD only). The first call of a step performs
    /// lines 3–6 (prediction, collision constraints); each call projects every constraint once
    /// and records each link's correction |Δp1| + |Δp2| ([`Cloth::debug_projections`]); after
    /// the last iteration of the last substep the step completes exactly as [`Cloth::step`]
    /// would have done it. Returns where the debug mode stands afterwards (`None`: the step
    /// is complete).
    pub fn debug_iterate(&mut self) -> Result<Option<DebugProjection>, String> {
        if let Solver::MassSpring(_) = self.p.solver {
            return Err("the one-iteration debug mode needs the PBD or XPBD solver".into());
        }
        if let Some(e) = &self.exploded {
            return Err(e.clone());
        }
        let (subs, iters) = self.substeps_iterations();
        let mut d = match self.debug {
            Some(d) => d,
            None => {
                self.apply_grab();
                self.load_soa();
                self.begin_substep(true);
                DebugProjection {
                    substep: 0,
                    iteration: 0,
                }
            }
        };
        self.iterate(true, d.iteration == 0);
        d.iteration += 1;
        if d.iteration == iters {
            self.end_substep();
            // x, v after every substep, as the step leaves them after its last
            self.store_soa();
            d.substep += 1;
            d.iteration = 0;
            if d.substep == subs {
                self.debug = None;
                self.finish_step(true);
                return Ok(None);
            }
            self.begin_substep(true);
        }
        self.debug = Some(d);
        Ok(self.debug)
    }

    /// Where the debug mode stands, or `None` between steps.
    pub fn debug_state(&self) -> Option<DebugProjection> {
        self.debug
    }

    /// |Δp1| + |Δp2| (m) of each link in the last debug iteration, in link order.
    pub fn debug_projections(&self) -> &[f32] {
        &self.debug_dp
    }

    /// Predicted positions p (m) of the position-based solvers, flat xyz (the debug view draws
    /// them).
    pub fn predicted(&self) -> Vec<f32> {
        let mut out = vec![0.0; 3 * self.grid.len()];
        to_flat(&self.pred, &mut out);
        out
    }

    /// Grabs particle `i` and drags it toward `target` (m), clamped to a box of ±3 cloth sizes
    /// (y from −1 size); the particle moves at most one grid spacing and at most 5 m/s·Δt per
    /// step. Replaces any previous grab.
    pub fn grab(&mut self, i: usize, target: [f32; 3]) -> Result<(), String> {
        let n = self.grid.len();
        if i >= n {
            return Err(format!("grab: particle index must be < {n}, got {i}"));
        }
        if target.iter().any(|a| !a.is_finite()) {
            return Err(format!("grab: target must be finite, got {target:?}"));
        }
        let b = GRAB_BOX * self.p.size;
        let t = [
            target[0].clamp(-b, b),
            target[1].clamp(-self.p.size, b),
            target[2].clamp(-b, b),
        ];
        if let Some((j, _)) = self.grab {
            if j != i {
                self.w[j] = self.w_pin[j];
            }
        }
        self.w[i] = 0.0;
        self.grab = Some((i, t));
        Ok(())
    }

    /// Releases the grabbed particle (it keeps its position, at rest).
    pub fn release(&mut self) {
        if let Some((i, _)) = self.grab.take() {
            self.w[i] = self.w_pin[i];
            self.verlet_ready = false;
        }
    }

    /// The grabbed particle and its (clamped) target, if any.
    pub fn grabbed(&self) -> Option<(usize, [f32; 3])> {
        self.grab
    }

    /// Sets positions and velocities (flat xyz, m and m/s, 3·N·M entries each). Clears the
    /// explosion flag and the debug step; t, the step count and the trace hash carry on.
    pub fn set_state(&mut self, x: &[f32], v: &[f32]) -> Result<(), String> {
        let n3 = 3 * self.grid.len();
        if x.len() != n3 || v.len() != n3 {
            return Err(format!(
                "cloth state needs {n3} positions and {n3} velocities (3 per particle), got {} and {}",
                x.len(),
                v.len()
            ));
        }
        if let Some(i) = x.iter().chain(v.iter()).position(|a| !a.is_finite()) {
            return Err(format!("cloth state entry {i} is not finite"));
        }
        self.x.copy_from_slice(x);
        self.v.copy_from_slice(v);
        for i in 0..self.grid.len() {
            if self.w_pin[i] == 0.0 {
                for a in 0..3 {
                    self.v[3 * i + a] = 0.0;
                }
            }
        }
        self.verlet_ready = false;
        self.exploded = None;
        self.debug = None;
        self.measure(false);
        Ok(())
    }

    /// Positions x (m), flat xyz.
    pub fn positions(&self) -> &[f32] {
        &self.x
    }
    /// Velocities v (m/s), flat xyz.
    pub fn velocities(&self) -> &[f32] {
        &self.v
    }
    /// Inverse masses w (1/kg): 0 for pinned and grabbed particles.
    pub fn inverse_masses(&self) -> &[f32] {
        &self.w
    }
    /// Particle mass m (kg).
    pub fn particle_mass(&self) -> f32 {
        self.m
    }
    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }
    /// The links.
    pub fn links(&self) -> &Links {
        &self.links
    }
    /// XPBD multipliers λ of the last substep, one per link.
    pub fn lambdas(&self) -> &[f32] {
        &self.lambda
    }
    /// Collision constraints of the last PBD/XPBD substep.
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }
    /// Self-collision pairs found in the last step.
    pub fn self_pairs(&self) -> &[(u32, u32)] {
        &self.pairs
    }
    /// Simulated time t (s).
    pub fn t(&self) -> f64 {
        self.t
    }
    /// Steps taken since the last reset.
    pub fn steps(&self) -> u64 {
        self.steps
    }
    /// Why the state exploded (names the parameter and the stability hint), or `None`.
    pub fn exploded(&self) -> Option<&str> {
        self.exploded.as_deref()
    }
    /// Largest structural stretch (l − l0)/l0 (a fraction: 0.02 = 2 %) after the last step.
    pub fn max_stretch(&self) -> f32 {
        self.stretch_metrics().0
    }
    /// Root-mean-square constraint error √(Σ C²/n), C = |x_i − x_j| − l0 (m), over all links.
    pub fn constraint_error(&self) -> f32 {
        self.stretch_metrics().1
    }
    /// Constraint projections (or spring evaluations) of one step: the work the step costs.
    pub fn work_per_step(&self) -> u64 {
        let l = self.links.len() as u64;
        match self.p.solver {
            Solver::MassSpring(Method::Rk4) => 4 * l,
            Solver::MassSpring(Method::Rk2) => 2 * l,
            Solver::MassSpring(_) => l,
            Solver::Pbd => l * u64::from(self.p.iterations),
            Solver::Xpbd => l * u64::from(self.p.iterations) * u64::from(self.p.substeps),
        }
    }

    /// Total energy (J): kinetic ½ Σ m v², gravity Σ m g y, and the elastic energy of the
    /// solver's model — mass-spring Σ ½ (k/l0)(l − l0)², XPBD Σ ½ C²/α (α > 0), PBD none —
    /// plus ½ k_pen d² of penetrations in penalty mode. Pinned particles count too (at rest).
    pub fn energy(&self) -> f64 {
        let p = &self.p;
        let m = f64::from(self.m);
        let mut e = 0.0f64;
        let n = self.grid.len();
        for i in 0..n {
            let o = 3 * i;
            let v2: f64 = (0..3)
                .map(|a| f64::from(self.v[o + a]) * f64::from(self.v[o + a]))
                .sum();
            // ½ m v² + m g y
            e += 0.5 * m * v2 + m * f64::from(p.g) * f64::from(self.x[o + 1]);
        }
        let x = &self.x;
        for c in 0..self.links.len() {
            let (i, j) = (3 * self.links.i[c] as usize, 3 * self.links.j[c] as usize);
            let (dx, dy, dz) = (x[i] - x[j], x[i + 1] - x[j + 1], x[i + 2] - x[j + 2]);
            let l = f64::from(f32::sqrt(dx * dx + dy * dy + dz * dz));
            let l0 = f64::from(self.links.rest[c]);
            let bend = self.links.kind[c] == LinkKind::Bending as u8;
            let cc = l - l0;
            match p.solver {
                Solver::MassSpring(_) => {
                    let k = f64::from(if bend { p.k * p.bending } else { p.k });
                    // ½ (k/l0) (l − l0)²
                    e += 0.5 * k / l0 * cc * cc;
                }
                Solver::Xpbd => {
                    let a = f64::from(p.compliance);
                    let ab = if bend { a / f64::from(p.bending) } else { a };
                    if ab > 0.0 && ab.is_finite() {
                        // ½ C²/α
                        e += 0.5 * cc * cc / ab;
                    }
                }
                Solver::Pbd => {}
            }
        }
        if p.response == Response::Penalty {
            let obs = Obstacles::from_params(p);
            let mut hits = [([0.0; 3], [0.0; 3], 0.0); 3];
            for i in 0..n {
                let k = obs.penetrations([x[3 * i], x[3 * i + 1], x[3 * i + 2]], &mut hits);
                for h in &hits[..k] {
                    e += 0.5 * f64::from(p.k_pen) * f64::from(h.2) * f64::from(h.2);
                }
            }
        }
        e
    }

    /// Turns the trace hash on or off (off by default: hashing 6·N·M floats per step costs
    /// about as much as a constraint sweep). Turning it on restarts it.
    pub fn set_trace(&mut self, on: bool) {
        self.trace_on = on;
        self.trace = Fnv64::new();
    }
    /// FNV-1a 64 of the bits of x and v after every step since the trace was turned on.
    pub fn trace_hash(&self) -> u64 {
        self.trace.value()
    }
}

/// Algorithm 1 line 3 for one coordinate of every particle: v ← v + h (g − air (v − wind))
/// where w ≠ 0. Its own function so that the slices are known not to alias (vectorised).
fn external_forces(v: &mut [f32], w: &[f32], h: f32, g: f32, air: f32, wind: f32) {
    let n = v.len().min(w.len());
    let (v, w) = (&mut v[..n], &w[..n]);
    for i in 0..n {
        let nv = v[i] + h * (g - air * (v[i] - wind));
        v[i] = select(w[i] != 0.0, nv, v[i]);
    }
}

/// Algorithm 1 line 5 for one coordinate: p ← x + h v.
fn predict(p: &mut [f32], x: &[f32], v: &[f32], h: f32) {
    let n = p.len().min(x.len()).min(v.len());
    let (p, x, v) = (&mut p[..n], &x[..n], &v[..n]);
    for i in 0..n {
        p[i] = x[i] + h * v[i];
    }
}

/// Algorithm 1 line 10 for one coordinate: v ← (p − x)/h, x ← p where w ≠ 0.
fn update_velocities(v: &mut [f32], x: &mut [f32], p: &[f32], w: &[f32], h: f32) {
    let n = v.len().min(x.len()).min(p.len()).min(w.len());
    let (v, x, p, w) = (&mut v[..n], &mut x[..n], &p[..n], &w[..n]);
    for i in 0..n {
        let (free, xi, vi, pi) = (w[i] != 0.0, x[i], v[i], p[i]);
        v[i] = select(free, (pi - xi) / h, vi);
        x[i] = select(free, pi, xi);
    }
}

/// `if c { a } else { b }` as a bit mask, which LLVM keeps branch-free (an `if` that stores a
/// value back in place becomes a conditional store, which stops the vectoriser).
#[inline(always)]
fn select(c: bool, a: f32, b: f32) -> f32 {
    let m = u32::from(c).wrapping_neg();
    f32::from_bits((a.to_bits() & m) | (b.to_bits() & !m))
}
