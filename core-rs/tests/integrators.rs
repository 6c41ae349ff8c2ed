//! Integrators chapter: convergence orders, energy behaviour, amplification factors and
//! stability limits, exact solutions (damped spring, elliptic pendulum), the lab's breakage
//! detection, state I/O and determinism.
//!
//! The stability sweep on the GPU against its CPU twin: [`gpu_sweep`].

#[path = "integrators/gpu_sweep.rs"]
mod gpu_sweep;

use pantin_core::integrators::{
    analytic, elliptic_k, energy, jacobi_sn_cn_dn, reference, stability_limit, step, IntegratorLab,
    Method, Oscillator, System, STATE_LEN,
};

const UNIT_SPRING: System = System::Spring {
    k: 1.0,
    m: 1.0,
    c: 0.0,
};

/// Runs `n` steps of `dt` from (x0, v0).
fn run(method: Method, s: &System, x0: f64, v0: f64, dt: f64, n: u64) -> (f64, f64) {
    let mut o = Oscillator::new(s, x0, v0, dt);
    for _ in 0..n {
        step(method, s, &mut o, dt);
    }
    (o.x, o.v)
}

/// Least-squares slope of log(err) against log(dt).
fn slope(dts: &[f64], errs: &[f64]) -> f64 {
    let xs: Vec<f64> = dts.iter().map(|d| d.ln()).collect();
    let ys: Vec<f64> = errs.iter().map(|e| e.ln()).collect();
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

/// Global error at T (phase-space distance to the exact solution) for dt = T/n0, T/(2 n0),
/// … (`halvings` halvings); returns (dts, errors).
fn errors_at_t(
    method: Method,
    s: &System,
    t_end: f64,
    n0: u64,
    halvings: u32,
) -> (Vec<f64>, Vec<f64>) {
    let (x0, v0) = (1.0, 0.0);
    let (xa, va) = analytic(s, x0, v0, t_end).expect("spring has a closed form");
    let mut dts = Vec::new();
    let mut errs = Vec::new();
    for j in 0..=halvings {
        let n = n0 << j;
        let dt = t_end / n as f64;
        let (x, v) = run(method, s, x0, v0, dt, n);
        dts.push(dt);
        errs.push(((x - xa) * (x - xa) + (v - va) * (v - va)).sqrt());
    }
    (dts, errs)
}

#[test]
fn convergence_orders_on_the_unit_spring() {
    // spring k = m = 1, x0 = 1, v0 = 0, T = 10; dt halved 4 times inside the asymptotic range
    // (first-order methods need small dt for their O(dt²) terms to fade)
    let cases = [
        (Method::ExplicitEuler, 8000, 1.0),
        (Method::SymplecticEuler, 8000, 1.0),
        (Method::Verlet, 1000, 2.0),
        (Method::Rk2, 1000, 2.0),
        (Method::Rk4, 100, 4.0),
    ];
    for (method, n0, expected) in cases {
        let (dts, errs) = errors_at_t(method, &UNIT_SPRING, 10.0, n0, 4);
        let p = slope(&dts, &errs);
        assert!(
            (p - expected).abs() <= 0.2,
            "{}: order {p:.3}, expected {expected} ± 0.2 (dt {dts:?}, errors {errs:?})",
            method.name()
        );
    }
}

#[test]
fn verlet_stays_second_order_with_damping() {
    // the central velocity estimate in a = f(x) − (c/m) v keeps the order at 2
    let s = System::Spring {
        k: 4.0,
        m: 1.0,
        c: 0.5,
    };
    for (method, expected) in [(Method::Verlet, 2.0), (Method::Rk4, 4.0)] {
        let n0 = if method == Method::Rk4 { 200 } else { 1000 };
        let (dts, errs) = errors_at_t(method, &s, 10.0, n0, 4);
        let p = slope(&dts, &errs);
        assert!(
            (p - expected).abs() <= 0.2,
            "damped {}: order {p:.3} (errors {errs:?})",
            method.name()
        );
    }
}

/// (ωx, v)-energy ratio E₁/E₀ of one step of `method` on the unit spring at ω dt = z.
fn one_step_energy_ratio(method: Method, z: f64, x: f64, v: f64) -> f64 {
    let (x1, v1) = run(method, &UNIT_SPRING, x, v, z, 1);
    energy(&UNIT_SPRING, x1, v1) / energy(&UNIT_SPRING, x, v)
}

#[test]
fn amplification_factors_of_the_one_step_methods() {
    // on x'' = −ω² x a one-step method multiplies (ωx + i v) by g(z), z = ω dt, so the
    // energy ratio of one step is |g|², whatever the state:
    //   explicit Euler |g|² = 1 + z², RK2 1 + z⁴/4, RK4 1 − z⁶/72 + z⁸/576
    for z in [0.01, 0.1, 0.5, 1.0, 2.0, 2.8] {
        for (x, v) in [(1.0, 0.0), (0.3, -0.7), (-2.0, 1.5)] {
            let z2 = z * z;
            let cases = [
                (Method::ExplicitEuler, 1.0 + z2),
                (Method::Rk2, 1.0 + z2 * z2 / 4.0),
                (
                    Method::Rk4,
                    1.0 - z2 * z2 * z2 / 72.0 + z2 * z2 * z2 * z2 / 576.0,
                ),
            ];
            for (method, g2) in cases {
                let r = one_step_energy_ratio(method, z, x, v);
                assert!(
                    (r - g2).abs() <= 1e-12 * g2.max(1.0),
                    "{} at z = {z}, state ({x}, {v}): E1/E0 = {r}, |g|² = {g2}",
                    method.name()
                );
            }
        }
    }
}

#[test]
fn explicit_euler_energy_grows_and_symplectic_euler_stays_bounded() {
    // ω = 1, dt = 0.01, 10⁵ steps (T = 1000)
    let (dt, n) = (0.01, 100_000u64);
    let e0 = energy(&UNIT_SPRING, 1.0, 0.0);
    // explicit Euler: E_n = E0 (1 + ω² dt²)^n exactly (up to rounding)
    let (x, v) = run(Method::ExplicitEuler, &UNIT_SPRING, 1.0, 0.0, dt, n);
    let growth = energy(&UNIT_SPRING, x, v) / e0;
    let expected = (1.0 + dt * dt).powi(n as i32);
    assert!(
        growth > 2.0 && (growth / expected - 1.0).abs() < 1e-9,
        "explicit Euler E/E0 = {growth}, expected (1 + dt²)^n = {expected}"
    );
    // symplectic Euler (v first) conserves Q = v² + ω² x² − ω² dt x v exactly. With
    // 2|ω x v| ≤ v² + ω² x² and ε = ω dt/2, Q/(1 + ε) ≤ 2E ≤ Q/(1 − ε): from any start
    // |E/E0 − 1| ≤ 2ε/(1 − ε) = ω dt/(1 − ω dt/2) ≈ ω dt; from v0 = 0 (Q = 2 E0) the tighter
    // E/E0 ∈ [1/(1 + ε), 1/(1 − ε)], i.e. |E/E0 − 1| ≤ ε/(1 − ε).
    let eps = 0.5 * dt;
    let bound = eps / (1.0 - eps);
    assert!(bound <= dt);
    let mut o = Oscillator::new(&UNIT_SPRING, 1.0, 0.0, dt);
    let q = |o: &Oscillator| o.v * o.v + o.x * o.x - dt * o.x * o.v;
    let q0 = q(&o);
    let mut worst: f64 = 0.0;
    for _ in 0..n {
        step(Method::SymplecticEuler, &UNIT_SPRING, &mut o, dt);
        worst = worst.max((energy(&UNIT_SPRING, o.x, o.v) / e0 - 1.0).abs());
        assert!(
            (q(&o) - q0).abs() < 1e-9,
            "modified energy Q drifted: {}",
            q(&o)
        );
    }
    assert!(
        worst <= bound * (1.0 + 1e-9),
        "symplectic Euler |E/E0 − 1| reached {worst}, bound ε/(1 − ε) = {bound}"
    );
    // and the bound is reached: it is the right size, not a loose one
    assert!(
        worst > 0.999 * bound,
        "worst drift {worst} unexpectedly far below {bound}"
    );
}

/// Largest E/E0 over `n` steps of `method` on the unit spring from (1, 0) at dt.
fn max_energy_ratio(method: Method, dt: f64, n: u64) -> f64 {
    let mut o = Oscillator::new(&UNIT_SPRING, 1.0, 0.0, dt);
    let e0 = energy(&UNIT_SPRING, 1.0, 0.0);
    let mut worst: f64 = 1.0;
    for _ in 0..n {
        step(method, &UNIT_SPRING, &mut o, dt);
        let r = energy(&UNIT_SPRING, o.x, o.v) / e0;
        if !r.is_finite() {
            return f64::INFINITY;
        }
        worst = worst.max(r);
    }
    worst
}

#[test]
fn stability_limits_are_where_the_theory_says() {
    let w = UNIT_SPRING.omega();
    assert_eq!(
        stability_limit(Method::ExplicitEuler, &UNIT_SPRING),
        Some(0.0)
    );
    assert_eq!(stability_limit(Method::Rk2, &UNIT_SPRING), Some(0.0));
    let se = stability_limit(Method::SymplecticEuler, &UNIT_SPRING).unwrap();
    let vv = stability_limit(Method::Verlet, &UNIT_SPRING).unwrap();
    let rk4 = stability_limit(Method::Rk4, &UNIT_SPRING).unwrap();
    assert_eq!(se, 2.0 / w);
    assert_eq!(vv, 2.0 / w);
    assert!((rk4 - 2.0 * 2f64.sqrt() / w).abs() < 1e-15);
    let n = 2000;
    // symplectic Euler: just below 2/ω the orbit is a very flat ellipse but bounded by
    // E/E0 ≤ 1/(1 − ω dt/2) = 100 (from the invariant Q, started at v = 0); just above it grows
    let below = max_energy_ratio(Method::SymplecticEuler, 0.99 * se, n);
    assert!(
        below <= 100.0 * (1.0 + 1e-9),
        "symplectic Euler at 0.99 limit: max E/E0 = {below}"
    );
    let above = max_energy_ratio(Method::SymplecticEuler, 1.01 * se, n);
    assert!(
        above > 1e50,
        "symplectic Euler at 1.01 limit: max E/E0 = {above}"
    );
    // Verlet: same limit
    let below = max_energy_ratio(Method::Verlet, 0.99 * vv, n);
    assert!(below < 1e3, "Verlet at 0.99 limit: max E/E0 = {below}");
    let above = max_energy_ratio(Method::Verlet, 1.01 * vv, n);
    assert!(above > 1e50, "Verlet at 1.01 limit: max E/E0 = {above}");
    // RK4: |g| < 1 below 2√2/ω (the energy decays), > 1 above
    let below = max_energy_ratio(Method::Rk4, 0.99 * rk4, n);
    assert!(below <= 1.0, "RK4 at 0.99 limit: max E/E0 = {below}");
    let above = max_energy_ratio(Method::Rk4, 1.01 * rk4, n);
    assert!(above > 1e50, "RK4 at 1.01 limit: max E/E0 = {above}");
    // explicit Euler and RK2 grow at any dt, even a small one
    for method in [Method::ExplicitEuler, Method::Rk2] {
        let r = max_energy_ratio(method, 0.05, 20_000);
        assert!(
            r > 1.0 + 1e-6,
            "{} at dt = 0.05: max E/E0 = {r}",
            method.name()
        );
    }
}

#[test]
fn the_lab_marks_broken_methods_and_freezes_them() {
    // ω dt = 2.1: above the limits of explicit Euler, RK2, symplectic Euler and Verlet,
    // below RK4's 2√2 ≈ 2.83
    let mut lab = IntegratorLab::new(UNIT_SPRING, 1.0, 0.0, 2.1).unwrap();
    lab.step(200);
    for method in [
        Method::ExplicitEuler,
        Method::SymplecticEuler,
        Method::Verlet,
        Method::Rk2,
    ] {
        let (t, step) = lab
            .broken(method)
            .unwrap_or_else(|| panic!("{} should be broken", method.name()));
        assert!((1..=200).contains(&step) && (t - 2.1 * step as f64).abs() < 1e-9);
        let o = *lab.oscillator(method);
        assert!(o.x.is_finite() && o.v.is_finite());
        lab.step(10);
        assert_eq!(
            *lab.oscillator(method),
            o,
            "a broken oscillator must not move"
        );
        assert_eq!(
            lab.broken(method),
            Some((t, step)),
            "the break point must not move"
        );
        lab.step(0);
    }
    assert_eq!(lab.broken(Method::Rk4), None, "RK4 is stable at ω dt = 2.1");
    assert!(lab.energy(Method::Rk4) < lab.initial_energy());
    // a stable dt: nobody breaks, explicit Euler's drift is the theoretical one
    let mut lab = IntegratorLab::new(UNIT_SPRING, 1.0, 0.0, 0.01).unwrap();
    lab.step(1000);
    for m in Method::ALL {
        assert_eq!(lab.broken(m), None, "{} broke at dt = 0.01", m.name());
    }
    let expected = (1.0f64 + 1e-4).powi(1000) - 1.0;
    let d = lab.energy_drift(Method::ExplicitEuler);
    assert!(
        (d - expected).abs() < 1e-9,
        "explicit Euler drift {d}, expected {expected}"
    );
    assert!(lab.max_energy_drift(Method::ExplicitEuler) >= d);
    assert!(lab.max_energy_drift(Method::Rk4) < 1e-9);
    // reset clears everything
    let mut lab2 = IntegratorLab::new(UNIT_SPRING, 1.0, 0.0, 2.1).unwrap();
    lab2.step(50);
    lab2.reset();
    assert!(Method::ALL.iter().all(|&m| lab2.broken(m).is_none()));
    assert_eq!((lab2.t(), lab2.steps()), (0.0, 0));
}

#[test]
fn runaway_without_overflow_is_caught_by_the_energy_rule() {
    // explicit Euler at ω dt = 0.5 grows by 1.25 per step: E passes 100 E0 after
    // ln 100 / ln 1.25 ≈ 20.6 steps, long before any overflow
    let mut lab = IntegratorLab::new(UNIT_SPRING, 1.0, 0.0, 0.5).unwrap();
    lab.step(100);
    assert_eq!(lab.broken(Method::ExplicitEuler).map(|b| b.1), Some(21));
    let e = lab.energy(Method::ExplicitEuler);
    assert!(e > 100.0 * lab.initial_energy() && e < 200.0 * lab.initial_energy());
}

#[test]
fn jacobi_functions_satisfy_their_identities() {
    for k in [0.0, 0.1, 0.5, 0.9, 0.99, 0.999_999] {
        let kk = elliptic_k(k);
        for i in 0..50 {
            let u = -20.0 + 0.83 * i as f64;
            let (sn, cn, dn) = jacobi_sn_cn_dn(u, k);
            assert!(
                (sn * sn + cn * cn - 1.0).abs() < 1e-13,
                "sn²+cn² at k={k}, u={u}"
            );
            assert!(
                (dn * dn + k * k * sn * sn - 1.0).abs() < 1e-13,
                "dn² + k² sn² at k={k}"
            );
            // period 4K
            let (sn4, cn4, _) = jacobi_sn_cn_dn(u + 4.0 * kk, k);
            assert!(
                (sn4 - sn).abs() < 1e-10 && (cn4 - cn).abs() < 1e-10,
                "period at k={k}"
            );
        }
        let (sn, cn, dn) = jacobi_sn_cn_dn(kk, k);
        assert!(
            (sn - 1.0).abs() < 1e-12 && cn.abs() < 1e-6,
            "sn(K) = {sn}, cn(K) = {cn}"
        );
        assert!((dn - (1.0 - k * k).sqrt()).abs() < 1e-6);
    }
    // K(0) = π/2; K(1/√2) = Γ(1/4)²/(4√π) = 1.854074677301372
    assert!((elliptic_k(0.0) - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    assert!((elliptic_k(std::f64::consts::FRAC_1_SQRT_2) - 1.854_074_677_301_372).abs() < 1e-14);
}

#[test]
fn elliptic_pendulum_matches_rk4_at_large_amplitude() {
    // θ0 = 2.5 rad (143°), far from the small-angle regime; RK4 at dt = 1e-3
    let s = System::Pendulum {
        g: 9.81,
        l: 1.0,
        m: 1.0,
        c: 0.0,
    };
    let dt = 1e-3;
    for (x0, v0) in [
        (2.5, 0.0),
        (-1.0, 3.0),
        (0.3 + 4.0 * std::f64::consts::PI, -2.0),
    ] {
        let mut o = Oscillator::new(&s, x0, v0, dt);
        let mut worst: f64 = 0.0;
        for n in 1..=5000u64 {
            step(Method::Rk4, &s, &mut o, dt);
            if n % 250 == 0 {
                let (xa, va) = analytic(&s, x0, v0, n as f64 * dt).expect("below the separatrix");
                worst = worst
                    .max((o.x - xa).abs())
                    .max((o.v - va).abs() / s.omega());
            }
        }
        assert!(
            worst < 1e-8,
            "elliptic solution vs RK4 from ({x0}, {v0}): {worst}"
        );
    }
    // the period is 4 K(sin(θ0/2)) / ω
    let k = (1.25f64).sin();
    let period = 4.0 * elliptic_k(k) / s.omega();
    let (x, v) = analytic(&s, 2.5, 0.0, period).unwrap();
    assert!(
        (x - 2.5).abs() < 1e-12 && v.abs() < 1e-10,
        "after one period: ({x}, {v})"
    );
    // no closed form: damped, whirling, on the separatrix
    let damped = System::Pendulum {
        g: 9.81,
        l: 1.0,
        m: 1.0,
        c: 0.1,
    };
    assert!(analytic(&damped, 1.0, 0.0, 1.0).is_none());
    assert!(analytic(&s, 0.0, 2.0 * s.omega() + 0.1, 1.0).is_none());
    assert!(analytic(&s, std::f64::consts::PI, 0.0, 1.0).is_none());
}

#[test]
fn damped_spring_closed_forms_match_rk4() {
    // under-, critically and over-damped (ω = 2, γ = c/2m = 0.5, 2, 5) and near-critical
    for c in [1.0, 4.0, 10.0, 4.0 + 1e-9] {
        let s = System::Spring { k: 4.0, m: 1.0, c };
        let (x0, v0) = (1.0, -0.5);
        for t in [0.0, 0.7, 3.0, 10.0] {
            let (xa, va) = analytic(&s, x0, v0, t).unwrap();
            let (xr, vr) = reference(&s, x0, v0, t, 1e-3).unwrap();
            assert!(
                (xa - xr).abs() < 1e-10 && (va - vr).abs() < 1e-10,
                "c = {c}, t = {t}: analytic ({xa}, {va}), RK4 ({xr}, {vr})"
            );
        }
    }
}

#[test]
fn reference_converges_where_there_is_no_closed_form() {
    let s = System::Pendulum {
        g: 9.81,
        l: 1.0,
        m: 1.0,
        c: 0.3,
    };
    let a = reference(&s, 3.0, 0.0, 5.0, 0.01 / 64.0).unwrap();
    let b = reference(&s, 3.0, 0.0, 5.0, 0.01 / 128.0).unwrap();
    assert!(
        (a.0 - b.0).abs() < 1e-11 && (a.1 - b.1).abs() < 1e-10,
        "{a:?} vs {b:?}"
    );
    assert!(reference(&s, 3.0, 0.0, 5.0, 0.0).is_err());
    assert!(reference(&s, 3.0, 0.0, f64::NAN, 0.01).is_err());
    assert!(reference(&s, 3.0, 0.0, 1e9, 1e-6).is_err());
    assert_eq!(reference(&s, 3.0, 0.5, 0.0, 0.01).unwrap(), (3.0, 0.5));
}

#[test]
fn state_round_trips_and_bad_state_is_rejected() {
    let mut lab = IntegratorLab::new(UNIT_SPRING, 1.0, 0.0, 0.05).unwrap();
    lab.step(37);
    let s = lab.state();
    assert_eq!(s.len(), STATE_LEN);
    assert_eq!(s.len(), 17);
    for m in Method::ALL {
        let o = lab.oscillator(m);
        assert_eq!(s[m.index()], o.x);
        assert_eq!(s[5 + m.index()], o.v);
        assert_eq!(s[10 + m.index()], lab.energy(m));
    }
    assert_eq!(s[15], lab.t());
    assert_eq!(s[16], lab.initial_energy());
    let mut other = IntegratorLab::new(UNIT_SPRING, 0.2, 0.1, 0.05).unwrap();
    other.set_state(&s).unwrap();
    assert_eq!(other.state(), s);
    // one-step methods continue exactly as the original
    lab.step(5);
    other.step(5);
    for m in [
        Method::ExplicitEuler,
        Method::SymplecticEuler,
        Method::Rk2,
        Method::Rk4,
    ] {
        assert_eq!(lab.oscillator(m).x, other.oscillator(m).x, "{}", m.name());
    }
    let before = other.state();
    let err = other.set_state(&s[..16]).unwrap_err();
    assert!(err.contains("17 entries"), "{err}");
    let mut bad = s.clone();
    bad[3] = f64::NAN;
    let err = other.set_state(&bad).unwrap_err();
    assert!(
        err.contains("entry 3") && err.contains("not finite"),
        "{err}"
    );
    bad[3] = 0.0;
    bad[16] = -1.0;
    assert!(other.set_state(&bad).unwrap_err().contains("E0"));
    assert_eq!(
        other.state(),
        before,
        "a rejected state must leave the lab unchanged"
    );
}

#[test]
fn bad_parameters_are_errors_not_panics() {
    assert!(IntegratorLab::new(UNIT_SPRING, 1.0, 0.0, 0.0).is_err());
    assert!(IntegratorLab::new(UNIT_SPRING, 1.0, 0.0, f64::INFINITY).is_err());
    assert!(IntegratorLab::new(UNIT_SPRING, f64::NAN, 0.0, 0.01).is_err());
    let neg = System::Spring {
        k: -1.0,
        m: 1.0,
        c: 0.0,
    };
    assert!(IntegratorLab::new(neg, 1.0, 0.0, 0.01)
        .unwrap_err()
        .contains("k"));
    let bad = System::Pendulum {
        g: 9.81,
        l: 0.0,
        m: 1.0,
        c: 0.0,
    };
    assert!(IntegratorLab::new(bad, 1.0, 0.0, 0.01).is_err());
    let mut lab = IntegratorLab::new(UNIT_SPRING, 1.0, 0.0, 0.01).unwrap();
    assert!(lab.set_dt(-0.1).is_err());
    assert_eq!(lab.dt(), 0.01);
    assert_eq!(Method::from_u32(5), None);
    assert_eq!(Method::from_u32(2), Some(Method::Verlet));
    assert_eq!(Method::from_name("rk4"), Some(Method::Rk4));
    for m in Method::ALL {
        assert_eq!(Method::from_u32(m as u32), Some(m));
        assert_eq!(Method::from_name(m.name()), Some(m));
    }
}

#[test]
fn same_inputs_give_the_same_trace_hash() {
    let s = System::Pendulum {
        g: 9.81,
        l: 0.7,
        m: 2.0,
        c: 0.05,
    };
    let run_lab = |dt: f64| {
        let mut lab = IntegratorLab::new(s, 2.0, 0.5, dt).unwrap();
        lab.step(3000);
        lab.set_dt(dt / 2.0).unwrap();
        lab.step(1000);
        lab.trace_hash()
    };
    let a = run_lab(0.01);
    assert_eq!(a, run_lab(0.01));
    assert_ne!(
        a,
        run_lab(0.010000000000000002),
        "one ulp of dt must change the hash"
    );
    assert_ne!(
        a,
        IntegratorLab::new(s, 2.0, 0.5, 0.01).unwrap().trace_hash()
    );
}

#[test]
fn set_dt_restarts_verlet_consistently() {
    // changing dt mid-run must not kick Verlet: its energy stays near E0
    let mut lab = IntegratorLab::new(UNIT_SPRING, 1.0, 0.0, 0.01).unwrap();
    lab.step(500);
    lab.set_dt(0.02).unwrap();
    lab.step(500);
    let d = lab.max_energy_drift(Method::Verlet);
    assert!(d < 1e-4, "Verlet drift after a dt change: {d}");
    let (xa, _) = lab.analytic_now().unwrap();
    assert!((lab.oscillator(Method::Verlet).x - xa).abs() < 1e-3);
}

#[test]
fn lab_reference_continues_incrementally_and_matches_a_fresh_one() {
    let s = System::Pendulum {
        g: 9.81,
        l: 1.0,
        m: 1.0,
        c: 0.3,
    };
    let dt = 0.01;
    let mut lab = IntegratorLab::new(s, 3.0, 0.0, dt).unwrap();
    for _ in 0..300 {
        lab.step(1);
        lab.reference_now(dt / 64.0).unwrap(); // once per frame, as the page does
    }
    let inc = lab.reference_now(dt / 64.0).unwrap();
    let fresh = reference(&s, 3.0, 0.0, lab.t(), dt / 64.0).unwrap();
    assert!(
        (inc.0 - fresh.0).abs() < 1e-11 && (inc.1 - fresh.1).abs() < 1e-10,
        "{inc:?} vs {fresh:?}"
    );
    // going back in time (reset) or changing dt_ref restarts from t = 0
    lab.reset();
    assert_eq!(lab.reference_now(dt / 64.0).unwrap(), (3.0, 0.0));
    lab.step(10);
    let a = lab.reference_now(dt / 32.0).unwrap();
    assert_eq!(a, reference(&s, 3.0, 0.0, lab.t(), dt / 32.0).unwrap());
}
