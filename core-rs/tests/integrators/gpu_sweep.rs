//! Runs the stability sweep `web/src/demos/integrators/sweep.wgsl` on the available wgpu
//! adapter (a GPU, or lavapipe on a CPU-only machine) and compares it with its CPU twin
//! `pantin_core::integrators::sweep::sweep_cpu`, for all 5 methods × both systems.
//!
//! No adapter is a failure with the install hint, never a skip.
//!
//! # How GPU and CPU results are compared
//!
//! Both evaluate the same f32 expressions in the same order, so they differ only by rounding
//! (a fused multiply-add the GPU compiler may form, and sin, which WGSL computes in its own
//! way). The scale of a state is its amplitude A = √(x² + (v/ω)²), so x and v are compared on
//! the scale of the whole orbit, not of a coordinate that happens to cross zero:
//!
//! * |x_gpu − x_cpu| ≤ TOL · (A0 + A_cpu) and |v_gpu − v_cpu| ≤ TOL · ω (A0 + A_cpu),
//!   with A0 the initial amplitude. This holds for stable runs and for runs that grow
//!   without bound alike: a linear recurrence grows its rounding errors no faster than its
//!   solution, and a run stopped by the |x| ≤ 1e30 guard stops at the same step on both sides.
//! * It is required only of *well-conditioned* runs. Some runs are not determined by their
//!   inputs to f32 precision: large steps turn the pendulum into a chaotic map (symplectic
//!   Euler on the pendulum is Chirikov's standard map), energy gain brings it near the
//!   separatrix, and an unstable run may stop at the guard one step earlier or later. The
//!   test finds them with the CPU twin itself: it reruns each sweep from x0 + δ A0 and from
//!   v0 + δ ω A0 (δ = 1e-6, about 16 f32 ulps), the two columns of a finite-difference
//!   Jacobian of the end state, so the larger of the two moves bounds the run's sensitivity
//!   in every direction within √2. A run with both moves ≤ TOL/4 is well-conditioned.
//!   The others must still stay finite and inside the guard, and must agree on "blew up"
//!   (A > 1e6·A0) whenever the three CPU runs agree on it.
//! * The pendulum needs sin, which WGSL only promises to 2^-11 absolute and real GPUs often
//!   evaluate with a fast approximation (lavapipe's is close to f32 rounding). The test
//!   measures the adapter's sin error ε on [−4, 4] and widens the pendulum's tolerance to
//!   max(TOL, 1000 ε): a sin error ε per step moves v by (g/l) ε dt, ω²εT over the run, that is
//!   ωTε ≈ 126 ε in the scaled measure, and the factor 8 on top covers the phase drift of the
//!   nonlinear pendulum (its period depends on its amplitude).
//! * The test also fails if fewer than 3/4 of a sweep's runs are well-conditioned, or if any
//!   run with ω dt ≤ SMALL_STEP is not, so the strict comparison cannot quietly cover nothing.
//!
//! validation/integrators/sweep.py (`Comparison`) applies the same design to the OpenCL port.

use pantin_core::common::gpu::{workgroups_for, Dispatch, GpuContext};
use pantin_core::integrators::gpu::run_sweep_on;
use pantin_core::integrators::sweep::{method, sweep_cpu, system, SweepParams, X_MAX};

/// Relative tolerance of the GPU–CPU comparison, on the scale A0 + A (see the file comment).
const TOL: f64 = 1e-4;
/// Number of time steps in a sweep.
const N_DT: usize = 256;
/// Simulated time, in periods 2π/ω.
const PERIODS: f64 = 20.0;
/// Size of the perturbations of x0 (times A0) and v0 (times ω A0) that measure conditioning.
const PERTURBATION: f64 = 1e-6;
/// Every run with ω dt up to this must be well-conditioned. (Not much more: explicit Euler and
/// RK2 gain energy on the pendulum, which brings some runs near the separatrix at ω dt ≈ 0.1.)
const SMALL_STEP: f64 = 0.05;
/// A run "blew up" when its amplitude exceeds this many times the initial amplitude.
const BLOWN: f64 = 1e6;

fn context() -> GpuContext {
    GpuContext::new().unwrap_or_else(|e| panic!("this test needs a wgpu adapter: {e}"))
}

/// Probe of the adapter's `sin` (test-only; the product's shaders live in web/).
const SIN_PROBE_WGSL: &str = "
@group(0) @binding(0) var<storage, read> a: array<f32>;
@group(0) @binding(1) var<storage, read_write> s: array<f32>;
@compute @workgroup_size(64)
fn probe(@builtin(global_invocation_id) gid: vec3<u32>) {
    if (gid.x < arrayLength(&a)) {
        s[gid.x] = sin(a[gid.x]);
    }
}
";

/// Largest |sin_gpu(a) − sin(a)| over 4096 points of [−4, 4] (sin in f64 as the truth).
fn adapter_sin_error(ctx: &GpuContext) -> f64 {
    let a: Vec<f32> = (0..4096).map(|i| -4.0 + 8.0 * i as f32 / 4095.0).collect();
    let kernel = ctx
        .kernel(SIN_PROBE_WGSL, "probe")
        .expect("sin probe compiles");
    let (a_buf, s_buf) = (
        ctx.storage(&a).unwrap(),
        ctx.storage(&vec![0.0_f32; a.len()]).unwrap(),
    );
    ctx.dispatch(&[Dispatch {
        kernel: &kernel,
        buffers: &[&a_buf, &s_buf],
        workgroups: [workgroups_for(a.len(), 64).unwrap(), 1, 1],
    }])
    .expect("sin probe runs");
    let s: Vec<f32> = ctx.read(&s_buf).expect("sin probe reads back");
    a.iter()
        .zip(&s)
        .map(|(&a, &s)| (s as f64 - (a as f64).sin()).abs())
        .fold(0.0, f64::max)
}

/// The two systems of the sweep, with their initial state (x0, v0).
fn systems() -> [(SweepParams, f32, f32); 2] {
    [
        // undamped spring, ω = 2 rad/s, x0 = 1 m, v0 = 0.5 m/s
        (
            SweepParams::new(N_DT as u32, 0, system::SPRING, 4.0, 0.0, 0.0),
            1.0,
            0.5,
        ),
        // lightly damped pendulum, ω = √9.81 rad/s, 1 rad from the vertical
        (
            SweepParams::new(N_DT as u32, 0, system::PENDULUM, 0.0, 0.2, 9.81),
            1.0,
            0.5,
        ),
    ]
}

/// dt log-spaced over 0.01/ω … 3.5/ω, and nsteps = ⌈T/dt⌉ for T = PERIODS · 2π/ω.
/// Total work: about 5.5e5 steps per sweep (most of it in the smallest steps).
fn sweep_steps(omega: f64) -> (Vec<f32>, Vec<u32>) {
    let (lo, hi) = ((0.01_f64).ln(), (3.5_f64).ln());
    let t_end = PERIODS * 2.0 * std::f64::consts::PI / omega;
    let dt: Vec<f32> = (0..N_DT)
        .map(|i| ((lo + (hi - lo) * i as f64 / (N_DT - 1) as f64).exp() / omega) as f32)
        .collect();
    let nsteps = dt
        .iter()
        .map(|&h| (t_end / h as f64).ceil() as u32)
        .collect();
    (dt, nsteps)
}

/// Amplitude A = √(x² + (v/ω)²).
fn amplitude(x: f32, v: f32, omega: f64) -> f64 {
    (x as f64).hypot(v as f64 / omega)
}

/// Difference of two states in units of the orbit's scale A0 + A_ref (compare with TOL).
fn scaled_diff(a: (f32, f32), r: (f32, f32), a0: f64, omega: f64) -> f64 {
    let scale = a0 + amplitude(r.0, r.1, omega);
    let dx = (a.0 as f64 - r.0 as f64).abs() / scale;
    let dv = (a.1 as f64 - r.1 as f64).abs() / (omega * scale);
    dx.max(dv)
}

/// End states of one sweep, from the CPU twin.
fn cpu(p: &SweepParams, dt: &[f32], nsteps: &[u32], x0: f32, v0: f32) -> (Vec<f32>, Vec<f32>) {
    let (mut x, mut v) = (vec![x0; dt.len()], vec![v0; dt.len()]);
    sweep_cpu(p, dt, nsteps, &mut x, &mut v).expect("valid sweep");
    (x, v)
}

#[test]
fn sweep_matches_cpu_twin_for_every_method_and_system() {
    let ctx = context();
    let sin_error = adapter_sin_error(&ctx);
    eprintln!(
        "adapter: {}, max |sin error| on [-4, 4]: {sin_error:.2e}",
        ctx.adapter_info()
    );
    let mut failures = Vec::new();
    for (base, x0, v0) in systems() {
        let omega = base.omega();
        let a0 = amplitude(x0, v0, omega);
        let (dt, nsteps) = sweep_steps(omega);
        let tol = if base.system == system::PENDULUM {
            TOL.max(1000.0 * sin_error)
        } else {
            TOL
        };
        for m in 0..method::COUNT {
            let p = SweepParams { method: m, ..base };
            let name = format!(
                "{}/{}",
                system::NAMES[p.system as usize],
                method::NAMES[m as usize]
            );

            let (xc, vc) = cpu(&p, &dt, &nsteps, x0, v0);
            let (xp, vp) = cpu(&p, &dt, &nsteps, (x0 as f64 + PERTURBATION * a0) as f32, v0);
            let (xq, vq) = cpu(
                &p,
                &dt,
                &nsteps,
                x0,
                (v0 as f64 + PERTURBATION * omega * a0) as f32,
            );
            let (mut xg, mut vg) = (vec![x0; N_DT], vec![v0; N_DT]);
            let info = run_sweep_on(&ctx, &p, &dt, &nsteps, &mut xg, &mut vg)
                .unwrap_or_else(|e| panic!("{name}: {e}"));

            let (mut strict, mut max_diff, mut blown) = (0, 0.0_f64, 0);
            for i in 0..N_DT {
                let (g, c) = ((xg[i], vg[i]), (xc[i], vc[i]));
                let (moved_x, moved_v) = ((xp[i], vp[i]), (xq[i], vq[i]));
                let wdt = omega * dt[i] as f64;
                if !(g.0.abs() <= X_MAX && g.1.abs() <= X_MAX) {
                    failures.push(format!(
                        "{name} ω dt = {wdt:.4}: GPU state {g:?} outside the guard"
                    ));
                    continue;
                }
                let is_blown = |s: (f32, f32)| amplitude(s.0, s.1, omega) > BLOWN * a0;
                blown += is_blown(c) as usize;
                let sensitivity =
                    scaled_diff(moved_x, c, a0, omega).max(scaled_diff(moved_v, c, a0, omega));
                let well_conditioned = sensitivity <= TOL / 4.0;
                if well_conditioned {
                    strict += 1;
                    let d = scaled_diff(g, c, a0, omega);
                    max_diff = max_diff.max(d);
                    if d > tol {
                        failures.push(format!(
                            "{name} ω dt = {wdt:.4}: GPU {g:?} vs CPU {c:?}, scaled difference {d:.2e} > {tol:.1e}"
                        ));
                    }
                } else {
                    if wdt <= SMALL_STEP {
                        failures.push(format!(
                            "{name} ω dt = {wdt:.4}: ill-conditioned at a small step"
                        ));
                    }
                    let settled =
                        is_blown(c) == is_blown(moved_x) && is_blown(c) == is_blown(moved_v);
                    if settled && is_blown(g) != is_blown(c) {
                        failures.push(format!(
                            "{name} ω dt = {wdt:.4}: GPU {g:?} and CPU {c:?} disagree on blowing up"
                        ));
                    }
                }
            }
            if strict * 4 < N_DT * 3 {
                failures.push(format!(
                    "{name}: only {strict} of {N_DT} runs well-conditioned"
                ));
            }
            eprintln!(
                "{name:<26} well-conditioned {strict:>3}/{N_DT}, blown up {blown:>3}, \
                 max scaled |GPU − CPU| {max_diff:.2e} (tol {tol:.1e}), GPU {:.1} ms",
                info.seconds * 1e3
            );
        }
    }
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The GPU results show the textbook stability limits of the undamped spring, ω dt = 2 for
/// symplectic Euler and Verlet and 2√2 for RK4: bounded below, blown up above (20 periods
/// leave a growth factor per step of 1.2 just above the limit below the blow-up threshold,
/// hence the margins).
#[test]
fn sweep_shows_the_stability_limits_of_the_spring() {
    let ctx = context();
    let (p, x0, v0) = systems()[0];
    let omega = p.omega();
    let a0 = amplitude(x0, v0, omega);
    let (dt, nsteps) = sweep_steps(omega);
    let limits = [
        (method::SYMPLECTIC_EULER, 1.95, 2.1),
        (method::VERLET, 1.95, 2.1),
        (method::RK4, 2.75, 3.0),
    ];
    for (m, stable_below, blown_above) in limits {
        let p = SweepParams { method: m, ..p };
        let (mut x, mut v) = (vec![x0; N_DT], vec![v0; N_DT]);
        run_sweep_on(&ctx, &p, &dt, &nsteps, &mut x, &mut v).unwrap();
        for i in 0..N_DT {
            let (wdt, a) = (omega * dt[i] as f64, amplitude(x[i], v[i], omega));
            let name = method::NAMES[m as usize];
            if wdt < stable_below {
                assert!(
                    a < 10.0 * a0,
                    "{name} at ω dt = {wdt:.3} should be stable, A = {a:e}"
                );
            }
            if wdt > blown_above {
                assert!(
                    a > BLOWN * a0,
                    "{name} at ω dt = {wdt:.3} should blow up, A = {a:e}"
                );
            }
        }
    }
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let ctx = context();
    let p = SweepParams::new(2, method::RK4, system::SPRING, 1.0, 0.0, 0.0);
    let (mut x, mut v) = (vec![1.0_f32; 2], vec![0.0_f32; 2]);
    let short = run_sweep_on(&ctx, &p, &[0.1], &[10], &mut x[..1], &mut v[..1]);
    assert!(short.is_err(), "n = 2 with 1-entry arrays must be refused");
    let bad_method = SweepParams { method: 9, ..p };
    assert!(run_sweep_on(&ctx, &bad_method, &[0.1; 2], &[10; 2], &mut x, &mut v).is_err());
    let broken = ctx.kernel(
        "@compute @workgroup_size(1) fn main() { let a: f32 = 1; undefined(); }",
        "main",
    );
    assert!(broken.is_err(), "a broken shader must be a compile error");
}
