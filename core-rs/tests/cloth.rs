#![allow(clippy::needless_range_loop)]
//! Cloth chapter: PBD/XPBD properties from the papers, the mass-spring stability limit,
//! collisions, determinism and bad input.

use pantin_core::cloth::sweep::{sweep, to_flat, to_soa, Pbd, Xpbd};
use pantin_core::cloth::{
    correct_stiffness, pbd_project_links, project_distance, xpbd_project_links, Cloth, ClothParams,
    Colour, Grid, LinkKind, Links, Pin, Soa, Solver,
};
use pantin_core::cloth::{spring_forces, spring_forces_runs, SpringScratch};
use pantin_core::integrators::Method;

/// A small deterministic pseudo-random generator (LCG), uniform in [−1, 1).
struct Lcg(u32);
impl Lcg {
    fn next(&mut self) -> f32 {
        self.0 = self.0.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        (self.0 >> 8) as f32 / (1u32 << 23) as f32 - 1.0
    }
}

fn params(solver: Solver, n: usize) -> ClothParams {
    ClothParams {
        solver,
        nx: n,
        ny: n,
        ..ClothParams::default()
    }
}

/// Internal constraints conserve momentum (Müller 2007, §3.3): each projection has
/// Σ m Δp = 0 and Σ m p × Δp = 0, and a whole Gauss–Seidel sweep keeps Σ m p.
#[test]
fn pbd_projection_preserves_linear_and_angular_momentum() {
    let grid = Grid::new(12, 9, 1.0).unwrap();
    let links = Links::build(&grid);
    let n = grid.len();
    let mut rng = Lcg(7);
    let mut p = grid.rest_positions(1.0);
    for a in p.iter_mut() {
        *a += 0.03 * rng.next();
    }
    // unequal masses: w varies per particle (all free: internal constraints only)
    let w: Vec<f32> = (0..n).map(|_| 1.0 / (0.5 + 0.4 * rng.next())).collect();
    let m: Vec<f64> = w.iter().map(|&w| 1.0 / f64::from(w)).collect();
    let total = |p: &[f32]| {
        let mut s = [0.0f64; 3];
        for i in 0..n {
            for a in 0..3 {
                s[a] += m[i] * f64::from(p[3 * i + a]);
            }
        }
        s
    };
    let before = total(&p);
    let (mut worst_lin, mut worst_ang, mut scale) = (0.0f64, 0.0f64, 0.0f64);
    for c in 0..links.len() {
        let (i, j) = (links.i[c] as usize, links.j[c] as usize);
        let b: Vec<f64> = [3 * i, 3 * i + 1, 3 * i + 2, 3 * j, 3 * j + 1, 3 * j + 2]
            .iter()
            .map(|&k| f64::from(p[k]))
            .collect();
        project_distance(&mut p, &w, i, j, links.rest[c], 0.7);
        let a: Vec<f64> = [3 * i, 3 * i + 1, 3 * i + 2, 3 * j, 3 * j + 1, 3 * j + 2]
            .iter()
            .map(|&k| f64::from(p[k]))
            .collect();
        // impulses m Δp of both particles
        let di: Vec<f64> = (0..3).map(|k| m[i] * (a[k] - b[k])).collect();
        let dj: Vec<f64> = (0..3).map(|k| m[j] * (a[3 + k] - b[3 + k])).collect();
        let lin = (0..3).map(|k| (di[k] + dj[k]).abs()).fold(0.0, f64::max);
        let cross = |r: &[f64], d: &[f64]| {
            [
                r[1] * d[2] - r[2] * d[1],
                r[2] * d[0] - r[0] * d[2],
                r[0] * d[1] - r[1] * d[0],
            ]
        };
        let ti = cross(&a[0..3], &di);
        let tj = cross(&a[3..6], &dj);
        let ang = (0..3).map(|k| (ti[k] + tj[k]).abs()).fold(0.0, f64::max);
        let mag = (0..3).map(|k| di[k].abs()).fold(0.0, f64::max);
        worst_lin = worst_lin.max(lin);
        worst_ang = worst_ang.max(ang);
        scale = scale.max(mag);
    }
    assert!(
        scale > 1e-3,
        "the projections must move something ({scale})"
    );
    assert!(
        worst_lin <= 1e-5 * scale,
        "Σ m Δp = {worst_lin} (scale {scale})"
    );
    assert!(
        worst_ang <= 1e-5 * scale,
        "Σ m p × Δp = {worst_ang} (scale {scale})"
    );
    // a whole sweep at stiffness 1 keeps the centre of mass
    pbd_project_links(&links, [1.0, 1.0, 1.0], &mut p, &w, None);
    let after = total(&p);
    let mtot: f64 = m.iter().sum();
    for a in 0..3 {
        assert!(
            ((after[a] - before[a]) / mtot).abs() < 1e-5,
            "centre of mass moved along {a}: {} → {}",
            before[a],
            after[a]
        );
    }
}

/// With the correction k' = 1 − (1 − k)^(1/ns), ns projections of one distance constraint
/// leave the residual (1 − k)·e0, for ns = 1, 4 and 16.
#[test]
fn single_constraint_residual_is_one_minus_k_times_e0() {
    for k in [0.1f32, 0.5, 0.9] {
        for ns in [1u32, 4, 16] {
            let mut p = vec![0.0, 0.0, 0.0, 1.3, 0.0, 0.0];
            let w = [1.0, 2.0];
            let d = 1.0;
            let e0 = 0.3f32;
            let kp = correct_stiffness(k, ns, true);
            let mut c = 0.0;
            for _ in 0..ns {
                c = project_distance(&mut p, &w, 0, 1, d, kp);
            }
            let _ = c;
            let e = (p[3] - p[0]) - d;
            let want = (1.0 - k) * e0;
            assert!(
                (e - want).abs() < 2e-6,
                "k {k}, ns {ns}: residual {e}, want {want}"
            );
            // without the correction the residual is (1 − k)^ns e0 instead
            if ns > 1 {
                let mut q = vec![0.0, 0.0, 0.0, 1.3, 0.0, 0.0];
                for _ in 0..ns {
                    project_distance(&mut q, &w, 0, 1, d, k);
                }
                let raw = (q[3] - q[0]) - d;
                assert!((raw - (1.0 - k).powi(ns as i32) * e0).abs() < 2e-6);
                assert!((raw - want).abs() > 1e-3);
            }
        }
    }
}

/// Period (s) of a 1 kg particle on a distance constraint of rest 1 m to a pinned anchor,
/// started 0.05 m stretched, no gravity, integrated by the PBD loop (v += 0; p = x + h v;
/// `iters` projections; v = (p − x)/h) for `t_end` seconds with `substeps` substeps of dt.
fn period(xpbd: bool, alpha: f32, k: f32, iters: u32, dt: f32, substeps: u32) -> f64 {
    let mut links = Links::default();
    links.i.push(0);
    links.j.push(1);
    links.rest.push(1.0);
    links.kind.push(LinkKind::Structural as u8);
    let w = [1.0f32, 0.0];
    let mut x = vec![1.05f32, 0.0, 0.0, 0.0, 0.0, 0.0];
    let mut v = [0.0f32; 6];
    let mut p = x.clone();
    let h = dt / substeps as f32;
    let mut lambda = [0.0f32];
    let (mut t, mut crossings) = (0.0f64, Vec::new());
    let mut prev = x[0] - 1.0;
    while crossings.len() < 7 && t < 20.0 {
        for _ in 0..substeps {
            for a in 0..6 {
                p[a] = x[a] + h * v[a];
            }
            lambda[0] = 0.0;
            for _ in 0..iters {
                if xpbd {
                    xpbd_project_links(
                        &links,
                        [Some(alpha / (h * h)); 3],
                        &mut p,
                        &w,
                        &mut lambda,
                        None,
                    );
                } else {
                    pbd_project_links(&links, [k; 3], &mut p, &w, None);
                }
            }
            for a in 0..3 {
                v[a] = (p[a] - x[a]) / h;
                x[a] = p[a];
            }
            t += f64::from(h);
            let e = x[0] - 1.0;
            if prev > 0.0 && e <= 0.0 {
                // downward zero crossing, linearly interpolated
                crossings.push(t - f64::from(h) * f64::from(e / (e - prev)));
            }
            prev = e;
        }
    }
    assert!(
        crossings.len() >= 3,
        "no oscillation (xpbd {xpbd}, iters {iters})"
    );
    (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64
}

/// XPBD (Macklin 2016): the period of a mass on a compliant constraint, 2π√(α m), stays
/// within 1 % at 1, 5 and 10 iterations (and at 1 and 4 substeps); PBD's stiffness, hence its
/// period, changes with the iteration count.
#[test]
fn xpbd_period_is_iteration_independent_pbd_is_not() {
    let alpha = 1e-3f32; // k = 1000 N/m, m = 1 kg
    let exact = 2.0 * std::f64::consts::PI * (f64::from(alpha)).sqrt();
    let dt = 1.0 / 600.0;
    let base = period(true, alpha, 0.0, 1, dt, 1);
    assert!(
        (base - exact).abs() / exact < 0.01,
        "XPBD period {base} vs 2π√(αm) = {exact}"
    );
    for iters in [1, 5, 10] {
        for subs in [1, 4] {
            let t = period(true, alpha, 0.0, iters, dt, subs);
            assert!(
                (t - base).abs() / base < 0.01,
                "XPBD {iters} iterations, {subs} substeps: {t} vs {base}"
            );
        }
    }
    let k = 0.01;
    let p1 = period(false, 0.0, k, 1, dt, 1);
    let p5 = period(false, 0.0, k, 5, dt, 1);
    let p10 = period(false, 0.0, k, 10, dt, 1);
    eprintln!(
        "XPBD period {base:.5} s (exact {exact:.5}); PBD periods {p1:.4}, {p5:.4}, {p10:.4} s"
    );
    assert!(
        p1 / p5 > 1.5 && p5 / p10 > 1.2,
        "PBD periods at 1, 5, 10 iterations: {p1}, {p5}, {p10}"
    );
}

/// A hanging cloth (top edge pinned) under XPBD with α = 0 and 20 iterations stretches at
/// most 2 %.
#[test]
fn hanging_cloth_xpbd_stretches_at_most_two_percent() {
    let mut p = params(Solver::Xpbd, 16);
    p.pin = Pin::TopEdge;
    p.compliance = 0.0;
    p.iterations = 20;
    p.dt = 1.0 / 60.0;
    p.ground = false;
    p.damping = 0.02;
    let mut c = Cloth::new(p).unwrap();
    let mut worst = 0.0f32;
    for s in 0..360 {
        c.step(1);
        if s >= 120 {
            worst = worst.max(c.max_stretch());
        }
    }
    assert!(c.exploded().is_none());
    // it did fall: the cloth hangs below its pinned row
    let min_y = c
        .positions()
        .chunks(3)
        .map(|q| q[1])
        .fold(f32::MAX, f32::min);
    assert!(min_y < p.height - 0.8, "lowest point {min_y}");
    eprintln!(
        "hanging cloth: max stretch {:.3} %, lowest point {min_y:.3} m",
        100.0 * worst
    );
    assert!(worst <= 0.02, "max stretch {:.3} %", 100.0 * worst);
}

/// Ground projection leaves no particle below the plane, for every solver.
#[test]
fn ground_projection_leaves_no_particle_below() {
    let mut solvers: Vec<Solver> = vec![Solver::Pbd, Solver::Xpbd];
    solvers.extend(Method::ALL.iter().map(|&m| Solver::MassSpring(m)));
    for s in solvers {
        let mut p = params(s, 10);
        p.pin = Pin::None;
        p.height = 0.3;
        p.restitution = 0.5;
        p.dt = if matches!(s, Solver::MassSpring(_)) {
            5e-4
        } else {
            1.0 / 120.0
        };
        p.nu = 0.5;
        let steps = (0.8 / p.dt) as usize;
        let mut c = Cloth::new(p).unwrap();
        let mut touched = false;
        for _ in 0..steps {
            c.step(1);
            let min_y = c
                .positions()
                .chunks(3)
                .map(|q| q[1])
                .fold(f32::MAX, f32::min);
            assert!(
                min_y >= 0.0,
                "{}: a particle at y = {min_y} after step {}",
                s.name(),
                c.steps()
            );
            touched |= min_y == 0.0;
        }
        assert!(c.exploded().is_none(), "{}: {:?}", s.name(), c.exploded());
        assert!(touched, "{}: the cloth never reached the ground", s.name());
    }
}

/// Mass-spring with explicit Euler: above the stability limit the explosion is detected and
/// explained (naming dt and √(m/k)); below it the run stays bounded.
#[test]
fn explicit_euler_above_the_limit_explodes_below_it_does_not() {
    let mut p = params(Solver::MassSpring(Method::ExplicitEuler), 8);
    p.dt = 5e-3;
    let mut c = Cloth::new(p).unwrap();
    let taken = c.step(2000);
    let why = c
        .exploded()
        .expect("explicit Euler at dt = 5 ms must explode");
    assert!(taken < 2000);
    assert!(why.contains("dt") && why.contains("√(m/k)"), "{why}");
    p.dt = 1e-4;
    let mut c = Cloth::new(p).unwrap();
    assert_eq!(c.step(10_000), 10_000);
    assert!(c.exploded().is_none(), "{:?}", c.exploded());
    assert!(c.max_stretch() < 0.5, "stretch {}", c.max_stretch());
}

/// Every integrator of the integrators chapter runs the hanging cloth at a small dt.
#[test]
fn every_integrator_runs_the_mass_spring_cloth() {
    for m in Method::ALL {
        let mut p = params(Solver::MassSpring(m), 8);
        p.dt = 2e-4;
        p.nu = 0.2;
        let mut c = Cloth::new(p).unwrap();
        c.step(2500);
        assert!(c.exploded().is_none(), "{m:?}: {:?}", c.exploded());
        let e = c.energy();
        assert!(e.is_finite());
        // gravity pulled the free particles down
        let y: f32 = c.positions().chunks(3).map(|q| q[1]).sum::<f32>() / 64.0;
        assert!(y < p.height - 0.05, "{m:?}: mean height {y}");
    }
}

/// Stepping one solver iteration at a time (debug mode) gives exactly the normal step, bit for
/// bit, and the trace hash is reproducible.
#[test]
fn debug_iterations_equal_the_step_and_runs_are_deterministic() {
    for s in [Solver::Pbd, Solver::Xpbd] {
        let mut p = params(s, 9);
        p.substeps = 3;
        p.iterations = 4;
        p.dt = 1.0 / 60.0;
        p.sphere = true;
        p.self_collision = true;
        p.damping = 0.05;
        let mut a = Cloth::new(p).unwrap();
        let mut b = Cloth::new(p).unwrap();
        a.set_trace(true);
        b.set_trace(true);
        for _ in 0..20 {
            a.step(1);
            let per = if s == Solver::Xpbd { 12 } else { 4 };
            for k in 0..per {
                let st = b.debug_iterate().unwrap();
                assert_eq!(st.is_none(), k == per - 1);
            }
        }
        assert_eq!(a.positions(), b.positions());
        assert_eq!(a.velocities(), b.velocities());
        assert_eq!(a.trace_hash(), b.trace_hash());
        assert!(b.debug_projections().iter().any(|&d| d > 0.0));
    }
}

/// A grabbed vertex follows its target; a target far away or inside an obstacle keeps the
/// state finite.
#[test]
fn grab_drags_a_vertex_and_stays_finite() {
    for s in [
        Solver::Xpbd,
        Solver::Pbd,
        Solver::MassSpring(Method::SymplecticEuler),
    ] {
        let mut p = params(s, 12);
        p.sphere = true;
        p.dt = if s == Solver::MassSpring(Method::SymplecticEuler) {
            5e-4
        } else {
            1.0 / 120.0
        };
        let mut c = Cloth::new(p).unwrap();
        let i = 5 * 12 + 6;
        c.grab(i, [0.2, 1.6, 0.1]).unwrap();
        c.step(400);
        let q = &c.positions()[3 * i..3 * i + 3];
        assert!(
            (q[0] - 0.2).abs() < 1e-5 && (q[1] - 1.6).abs() < 1e-5,
            "{}: {q:?}",
            s.name()
        );
        // far outside the view, then into the sphere's centre
        c.grab(i, [1e6, -1e6, f32::MAX]).unwrap();
        c.step(100);
        c.grab(i, p.sphere_c).unwrap();
        c.step(200);
        assert!(c.positions().iter().all(|a| a.is_finite()));
        c.release();
        c.step(50);
        assert!(c.grab(10_000, [0.0; 3]).is_err());
        assert!(c.grab(0, [f32::NAN, 0.0, 0.0]).is_err());
    }
}

/// Bad input: grid sizes are clamped with a notice, other bad values are errors.
#[test]
fn bad_input_is_clamped_or_refused() {
    let mut c = Cloth::new(params(Solver::Xpbd, 4)).unwrap();
    let n = c.set_param("nx", 1000.0).unwrap();
    assert!(n.unwrap().contains("clamped to 256"));
    assert_eq!(c.grid().nx, 256);
    let n = c.set_param("ny", 1.0).unwrap();
    assert!(n.is_some());
    assert_eq!(c.grid().ny, 2);
    assert_eq!(c.take_notices().len(), 2);
    assert!(c.set_param("dt", -1.0).is_err());
    assert!(c.set_param("dt", f64::NAN).is_err());
    assert!(c.set_param("solver", 9.0).is_err());
    assert!(c.set_param("response", 2.0).is_err());
    assert!(c.set_param("nope", 1.0).is_err());
    assert!(c.set_state(&[0.0; 3], &[0.0; 3]).is_err());
    let p = ClothParams {
        nx: 0,
        ny: 999,
        ..ClothParams::default()
    };
    let mut c = Cloth::new(p).unwrap();
    assert_eq!((c.grid().nx, c.grid().ny), (2, 256));
    assert_eq!(c.take_notices().len(), 2);
    assert_eq!(
        Solver::from_name("mass_spring_rk2"),
        Some(Solver::MassSpring(Method::Rk2))
    );
    assert_eq!(Solver::from_name("xpbd").map(|s| s.code()), Some(6));
}

/// The mass-spring forces summed over the colours' runs (vectorised) give the same bits as the
/// link-by-link sum, with coincident particles (no force) and a kind switched off.
#[test]
fn spring_forces_over_runs_equal_the_link_by_link_sum_bit_for_bit() {
    let mut rng = Lcg(5);
    for (nx, ny) in [(2, 2), (3, 7), (7, 3), (9, 9), (13, 6), (32, 17), (64, 64)] {
        let grid = Grid::new(nx, ny, 1.0).unwrap();
        let colours = Colour::build(&grid);
        let links = Links::from_colours(&colours);
        let n = grid.len();
        let mut x = grid.rest_positions(1.0);
        for a in x.iter_mut() {
            *a += 0.2 * grid.spacing * rng.next();
        }
        x.copy_within(0..3, 3);
        let v: Vec<f32> = (0..3 * n).map(|_| rng.next()).collect();
        let f0: Vec<f32> = (0..3 * n).map(|_| 0.1 * rng.next()).collect();
        for (k, nu) in [
            ([500.0, 400.0, 30.0], [0.5, 0.2, 0.1]),
            ([500.0, 0.0, 30.0], [0.5, 0.0, 0.0]),
        ] {
            let mut slow = f0.clone();
            spring_forces(&links, k, nu, &x, &v, &mut slow);
            let mut sc = SpringScratch::default();
            to_soa(&x, &mut sc.x);
            to_soa(&v, &mut sc.v);
            to_soa(&f0, &mut sc.f);
            spring_forces_runs(&colours, k, nu, &mut sc);
            let mut fast = vec![0.0; 3 * n];
            to_flat(&sc.f, &mut fast);
            let differ = slow
                .iter()
                .zip(&fast)
                .filter(|(a, b)| a.to_bits() != b.to_bits())
                .count();
            assert_eq!(
                differ,
                0,
                "{nx}×{ny}: {differ} of {} components differ",
                3 * n
            );
            assert!(
                slow.iter().zip(&f0).any(|(a, b)| a != b),
                "no force was added"
            );
        }
    }
}

/// The fast colour sweep (vectorised runs) gives the same bits as the link-by-link sweep in
/// link order, for PBD and XPBD, with pinned particles, coincident particles, a skipped kind,
/// and the first sweep of a substep (λ taken as 0 without reading it).
#[test]
fn fast_sweep_equals_the_link_by_link_sweep_bit_for_bit() {
    let mut rng = Lcg(11);
    for (nx, ny) in [(2, 2), (3, 7), (7, 3), (9, 9), (13, 6), (32, 17)] {
        let grid = Grid::new(nx, ny, 1.0).unwrap();
        let colours = Colour::build(&grid);
        let links = Links::build(&grid);
        assert_eq!(links, Links::from_colours(&colours));
        let n = grid.len();
        let mut p0 = grid.rest_positions(1.0);
        for a in p0.iter_mut() {
            *a += 0.2 * grid.spacing * rng.next();
        }
        // two coincident particles (nothing may move there)
        p0.copy_within(0..3, 3);
        let w: Vec<f32> = (0..n)
            .map(|i| if i % 5 == 0 { 0.0 } else { 2.0 + rng.next() })
            .collect();
        let lam0: Vec<f32> = (0..links.len()).map(|_| 1e-3 * rng.next()).collect();
        for first in [false, true] {
            for case in 0..4 {
                let mut flat = p0.clone();
                let mut soa: Soa = Default::default();
                to_soa(&flat, &mut soa);
                let mut lam_slow = if first {
                    vec![0.0; links.len()]
                } else {
                    lam0.clone()
                };
                let mut lam_fast = lam0.clone();
                for it in 0..3 {
                    // the first sweep of a substep takes λ = 0; later ones read it
                    let first = first && it == 0;
                    match case {
                        0 | 1 => {
                            let at = if case == 0 { 0.0 } else { 40.0 };
                            let ats = [Some(at), Some(at), (case == 1).then_some(3.0 * at)];
                            xpbd_project_links(&links, ats, &mut flat, &w, &mut lam_slow, None);
                            sweep(
                                &colours,
                                ats.map(|a| a.map(Xpbd)),
                                &mut soa,
                                &w,
                                &mut lam_fast,
                                first,
                            );
                        }
                        _ => {
                            let k = [0.7, 0.7, if case == 2 { 0.0 } else { 0.3 }];
                            pbd_project_links(&links, k, &mut flat, &w, None);
                            let rule = k.map(|k| (k != 0.0).then_some(Pbd(k)));
                            sweep(&colours, rule, &mut soa, &w, &mut lam_fast, first);
                        }
                    }
                }
                let mut back = vec![0.0; 3 * n];
                to_flat(&soa, &mut back);
                let bits = |v: &[f32]| v.iter().map(|a| a.to_bits()).collect::<Vec<_>>();
                assert_eq!(
                    bits(&back),
                    bits(&flat),
                    "{nx}×{ny}, case {case}, first {first}"
                );
                if case < 2 {
                    assert_eq!(bits(&lam_fast), bits(&lam_slow), "λ {nx}×{ny} case {case}");
                }
                assert!(back.iter().zip(&p0).any(|(a, b)| a != b), "nothing moved");
            }
        }
    }
}

/// Every value of the page's range sets, and what the core reads back (an f32 widened to f64)
/// sets again: the page sends the core's own read-back (`pantin cloth bench --params` from
/// the page's parameters did not, at dt = 1e-5 → 9.99999997e-6 < 1e-5).
#[test]
fn table_ranges_round_trip_through_the_core() {
    use pantin_core::common::params::Kind;
    let mut p = ClothParams::default();
    let mut checked = 0;
    for def in pantin_core::cloth::PARAMS {
        let (lo, hi) = match def.kind {
            Kind::Float { min, max, .. } => (min, max),
            Kind::Int { min, max, .. } => (min as f64, max as f64),
            _ => continue,
        };
        if p.get(def.name).is_err() {
            continue; // a page-only parameter (wind, obstacle_x, ...), mapped in main.ts
        }
        for x in [lo, hi, 0.5 * (lo + hi)] {
            let x = if matches!(def.kind, Kind::Int { .. }) {
                x.round()
            } else {
                x
            };
            p.set(def.name, x)
                .unwrap_or_else(|e| panic!("{} = {x}: {e}", def.name));
            let back = p.get(def.name).unwrap();
            p.set(def.name, back)
                .unwrap_or_else(|e| panic!("{} read back as {back}: {e}", def.name));
            checked += 1;
        }
        // above the range: refused (the grid size is clamped, with a notice)
        let above = p.set(def.name, hi + (hi - lo).max(1.0));
        match def.name {
            "nx" | "ny" => assert!(matches!(above, Ok(Some(_))), "{}: {above:?}", def.name),
            _ => assert!(above.is_err(), "{} above its range", def.name),
        }
    }
    assert!(checked >= 30, "{checked} values checked");
}
