//! The analytic solutions the page draws (`pantin_core::shallow_water::analytic`) against their
//! own physics: the shock's Rankine–Hugoniot jumps, the equations' residual by finite
//! differences, mass, the t = 0 profiles (the page's `bowl` preset is Thacker's plane), the time
//! each stays valid in a walled box, and bad input. No GPU (`validation/shallow_water/
//! test_swashes.py` compares the same numbers with the SWASHES executable).

use pantin_core::shallow_water::analytic::{Solution, Stoker, Thacker, CASES, GRAVITY};

const G: f64 = GRAVITY;

fn solution(case: &str, params: &[(&str, f64)]) -> Solution {
    Solution::new(case, params).unwrap_or_else(|e| panic!("{case}: {e}"))
}

/// ∫ h dx over [a, b] by the midpoint rule on n cells.
fn mass(s: &Solution, a: f64, b: f64, t: f64, n: usize) -> f64 {
    let dx = (b - a) / n as f64;
    (0..n)
        .map(|i| s.depth(a + (i as f64 + 0.5) * dx, t))
        .sum::<f64>()
        * dx
}

/// Residuals of the mass and momentum equations, h_t + (hu)_x and
/// (hu)_t + (hu² + g h²/2)_x + g h G_x, by centred differences at (x, t).
fn residual(s: &Solution, x: f64, t: f64, e: f64) -> (f64, f64) {
    let h = |x: f64, t: f64| s.depth(x, t);
    let q = |x: f64, t: f64| s.depth(x, t) * s.velocity(x, t);
    let f = |x: f64, t: f64| {
        let (h, u) = (s.depth(x, t), s.velocity(x, t));
        h * u * u + 0.5 * G * h * h
    };
    let d = |fun: &dyn Fn(f64, f64) -> f64, dx: f64, dt: f64| {
        (fun(x + dx, t + dt) - fun(x - dx, t - dt)) / (2.0 * e)
    };
    let slope = (s.ground(x + e) - s.ground(x - e)) / (2.0 * e);
    (
        d(&h, 0.0, e) + d(&q, e, 0.0),
        d(&q, 0.0, e) + d(&f, e, 0.0) + G * h(x, t) * slope,
    )
}

#[test]
fn stoker_satisfies_the_shock_jumps_and_the_rarefaction_invariant() {
    for &(hl, hr) in &[(1.5, 0.3), (0.005, 0.001), (1.0, 0.01), (2.0, 1.9)] {
        let s = Stoker::new(hl, hr, 5.0, G).unwrap();
        assert!(hr < s.hm && s.hm < hl, "{hl} {hr}: hm = {}", s.hm);
        // mass and momentum across the shock (right state at rest)
        let mass_jump = s.s * (s.hm - hr) - s.hm * s.um;
        let flux = s.hm * s.um * s.um + 0.5 * G * (s.hm * s.hm - hr * hr);
        let momentum_jump = s.s * s.hm * s.um - flux;
        assert!(
            mass_jump.abs() <= 1e-12 * s.hm * s.um,
            "{hl} {hr}: {mass_jump}"
        );
        assert!(
            momentum_jump.abs() <= 1e-12 * flux,
            "{hl} {hr}: {momentum_jump}"
        );
        // the plateau is reached from the reservoir along u + 2c = 2·cl
        let inv = s.um + 2.0 * (G * s.hm).sqrt() - 2.0 * (G * hl).sqrt();
        assert!(inv.abs() <= 1e-12, "{hl} {hr}: {inv}");
        // and the profile shows it on either side of the shock
        let sol = Solution::Stoker(s);
        let (t, xs) = (0.5, 5.0 + s.s * 0.5);
        assert_eq!(sol.depth(xs - 1e-9, t), s.hm);
        assert_eq!(sol.velocity(xs - 1e-9, t), s.um);
        assert_eq!(sol.depth(xs + 1e-9, t), hr);
        assert_eq!(sol.velocity(xs + 1e-9, t), 0.0);
    }
    // SWASHES's case (printed to 7 digits by the executable: 0.002539365)
    let s = Stoker::new(0.005, 0.001, 5.0, G).unwrap();
    assert!((s.hm - 0.002_539_36).abs() < 2e-8, "{}", s.hm);
}

#[test]
fn the_solutions_solve_the_shallow_water_equations_where_smooth() {
    let e = 1e-6;
    // inside the rarefactions, on the plateau, over Thacker's wet interval
    let cases = [
        (solution("stoker", &[]), vec![1.0, 1.8, 2.2, 2.7, 3.4], 0.2),
        (solution("ritter", &[]), vec![1.8, 2.4, 3.1, 4.0], 0.2),
        (solution("thacker", &[]), vec![2.0, 3.3, 4.1, 5.5, 7.0], 0.7),
        (
            solution("thacker", &[("eta", -0.4)]),
            vec![1.0, 4.0, 6.5],
            2.1,
        ),
    ];
    for (s, xs, t) in &cases {
        for &x in xs {
            let (m, p) = residual(s, x, *t, e);
            let scale = s.depth(x, *t).max(1e-3) * G;
            assert!(
                m.abs() <= 1e-5 && p.abs() <= 1e-5 * scale,
                "{} at x = {x}, t = {t}: residuals {m:.2e}, {p:.2e}",
                s.case()
            );
        }
    }
}

#[test]
fn the_solutions_conserve_mass() {
    // dam breaks: what left the reservoir is downstream, while no wave has reached the ends
    let s = solution("stoker", &[]);
    for &t in &[0.0, 0.2, 0.6] {
        let m = mass(&s, 0.0, 8.0, t, 400_000);
        let want = 1.5 * 2.5 + 0.3 * 5.5;
        assert!(
            (m / want - 1.0).abs() < 1e-5,
            "stoker t = {t}: {m} vs {want}"
        );
    }
    let r = solution("ritter", &[]);
    for &t in &[0.0, 0.3, 0.6] {
        let m = mass(&r, 0.0, 8.0, t, 400_000);
        assert!((m / 2.0 - 1.0).abs() < 1e-5, "ritter t = {t}: {m}");
    }
    // Thacker: the parabolic cap holds (4/3)·h0·a whatever t
    let k = solution("thacker", &[("eta", 0.3125)]);
    let Solution::Thacker(p) = k else {
        unreachable!()
    };
    for &t in &[0.0, 0.4, 1.3, 2.9] {
        let m = mass(&k, -2.0, 10.0, t, 400_000);
        let want = 4.0 / 3.0 * p.h0 * p.a;
        assert!(
            (m / want - 1.0).abs() < 1e-6,
            "thacker t = {t}: {m} vs {want}"
        );
    }
}

#[test]
fn the_t0_profiles_are_the_presets() {
    // dam breaks: the step at x0, at rest
    let s = solution("stoker", &[("hl", 2.0), ("hr", 0.5), ("x0", 3.0)]);
    let r = solution("ritter", &[("hl", 2.0), ("x0", 3.0)]);
    for &x in &[0.1, 2.99, 3.01, 7.9] {
        let left = x < 3.0;
        assert_eq!(s.depth(x, 0.0), if left { 2.0 } else { 0.5 });
        assert_eq!(r.depth(x, 0.0), if left { 2.0 } else { 0.0 });
        assert_eq!(s.velocity(x, 0.0), 0.0);
    }
    // Thacker's defaults are the page's bowl: ground 0.08·(x − 4)², surface 1 + 0.05·(x − 4)
    let k = solution("thacker", &[]);
    assert_eq!(k, solution("bowl", &[]));
    for i in 0..=800 {
        let x = i as f64 * 0.01;
        let ground = 0.08 * (x - 4.0) * (x - 4.0);
        let preset = (1.0 + 0.05 * (x - 4.0) - ground).max(0.0);
        assert!((k.ground(x) - ground).abs() < 1e-14, "x = {x}");
        assert!((k.depth(x, 0.0) - preset).abs() < 1e-14, "x = {x}");
        assert_eq!(k.velocity(x, 0.0), 0.0);
    }
    let Solution::Thacker(p) = k else {
        unreachable!()
    };
    assert!(
        (p.h0 - 1.0078125).abs() < 1e-15 && (p.eta - 0.3125).abs() < 1e-15,
        "{p:?}"
    );
    assert!(
        (p.a * p.a - 12.597_656_25).abs() < 1e-12 && p.xc == 4.0,
        "{p:?}"
    );
    assert!((p.period() - 5.0151).abs() < 1e-3, "{}", p.period());
    // and it is periodic, the surface staying a plane
    for &x in &[2.0, 4.0, 6.0] {
        assert!((k.depth(x, p.period()) - k.depth(x, 0.0)).abs() < 1e-12);
    }
    let t = 0.3 * p.period();
    let surface = |x: f64| k.depth(x, t) + k.ground(x);
    let (s1, s2) = (surface(3.5) - surface(3.0), surface(5.0) - surface(4.5));
    assert!((s1 - s2).abs() < 1e-12, "{s1} {s2}");
}

#[test]
fn each_solution_says_until_when_a_walled_box_holds_it() {
    let l = 8.0;
    // the page's dam break: the rarefaction reaches x = 0 first
    let s = solution("stoker", &[]);
    let Solution::Stoker(st) = s else {
        unreachable!()
    };
    let v = s.valid_until(l).unwrap();
    assert!((v - 2.5 / (G * 1.5).sqrt()).abs() < 1e-12, "{v}");
    // a dam near the right wall: the shock reaches it first
    let near = solution("stoker", &[("x0", 7.0)]);
    let Solution::Stoker(n) = near else {
        unreachable!()
    };
    assert!((near.valid_until(l).unwrap() - 1.0 / n.s).abs() < 1e-12);
    assert!(
        st.s > (G * 0.3).sqrt(),
        "the shock outruns the downstream waves"
    );
    // Ritter: the front at 2c
    let r = solution("ritter", &[("x0", 6.0)]);
    let c = (G * 1.0).sqrt();
    assert!((r.valid_until(l).unwrap() - 2.0 / (2.0 * c)).abs() < 1e-12);
    let page = solution("ritter", &[]).valid_until(l).unwrap();
    assert!((page - 2.0 / c).abs() < 1e-12, "{page}");
    // Thacker: the page's bowl (tilt 0.05) fits for ever; the steeper tilt it had (0.15) spills
    // over the wall at x = 8 from the start
    assert_eq!(solution("bowl", &[]).valid_until(l).unwrap(), f64::INFINITY);
    let b = Thacker::from_bowl(0.08, 1.0, 0.15, 4.0, G).unwrap();
    assert!((b.eta - 0.9375).abs() < 1e-15 && b.eta + b.a > 4.0);
    assert_eq!(Solution::Thacker(b).valid_until(l).unwrap(), 0.0);
    // one that reaches the left wall later: then its shoreline touches x = 0
    let k = Thacker::new(0.5, 2.0, 1.5, 3.0, G).unwrap();
    let t = Solution::Thacker(k).valid_until(l).unwrap();
    assert!(t > 0.0 && t < 0.5 * k.period(), "{t}");
    assert!((k.centre(t) - k.a).abs() < 1e-9, "{}", k.centre(t));
    let k = Thacker::new(0.5, 2.0, -1.5, 5.0, G).unwrap();
    let t = Solution::Thacker(k).valid_until(l).unwrap();
    assert!((k.centre(t) + k.a - l).abs() < 1e-9, "{}", k.centre(t));
}

#[test]
fn bad_input_is_refused_with_a_message() {
    let err = |r: Result<Solution, String>| r.expect_err("accepted");
    assert!(err(Solution::new("dam", &[])).contains("one of stoker, ritter, thacker"));
    assert!(err(Solution::new("stoker", &[("h0", 1.0)])).contains("unknown parameter 'h0'"));
    assert!(err(Solution::new("stoker", &[("hl", 1.0), ("hl", 2.0)])).contains("twice"));
    assert!(err(Solution::new("stoker", &[("hr", 2.0)])).contains("0 < hr < hl"));
    assert!(err(Solution::new("stoker", &[("hr", 0.0)])).contains("ritter"));
    assert!(err(Solution::new("ritter", &[("hl", -1.0)])).contains("hl: -1 must be > 0"));
    assert!(err(Solution::new("thacker", &[("a", f64::NAN)])).contains("a: NaN"));
    assert!(err(Solution::new("thacker", &[("g", 0.0)])).contains("g: 0 must be > 0"));
    assert!(err(Solution::from_json("ritter", "[1]")).contains("JSON object"));
    assert!(err(Solution::from_json("ritter", "{\"hl\": \"1\"}")).contains("not a number"));
    assert!(err(Solution::from_json("ritter", "{hl: 1}")).contains("not JSON"));
    let s = Solution::from_json("ritter", "{\"hl\": 0.5}").unwrap();
    assert_eq!(s.params()[0], ("hl", 0.5));
    assert_eq!(
        Solution::from_json("stoker", " ").unwrap(),
        solution("stoker", &[])
    );
    assert!(s.profile(&[1.0], -1.0).unwrap_err().contains("t: -1"));
    assert!(s
        .profile(&[f64::INFINITY], 1.0)
        .unwrap_err()
        .contains("x[0]"));
    assert!(s.valid_until(0.0).unwrap_err().contains("box length"));
    assert!(s
        .valid_until(2.0)
        .unwrap_err()
        .contains("not inside the box"));
    for case in CASES {
        let s = solution(case, &[]);
        let p = s.profile(&[0.5, 4.0, 7.5], 0.4).unwrap();
        assert!(
            p.iter().all(|h| h.is_finite() && *h >= 0.0),
            "{case}: {p:?}"
        );
    }
}
