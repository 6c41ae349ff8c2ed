//! Shallow water against analytic results, run natively through the browser's WGSL (wgpu):
//! standing-wave period, lake at rest, volume conservation and positivity, auto-dt dam break,
//! a wave leaving an open box (and reflecting off walls), and bad input (malformed scenarios name the wrong field).

use std::path::Path;

use pantin_core::common::gpu::GpuContext;
use pantin_core::shallow_water::runner::{stat, WaterGpu};
use pantin_core::shallow_water::scenario::{Fields, Scenario};
use pantin_core::shallow_water::SCHEMES;

fn context() -> GpuContext {
    GpuContext::new().unwrap_or_else(|e| panic!("this test needs a wgpu adapter: {e}"))
}

/// A scenario with the given fields: nx × ny cells of dx, step dt, scheme.
fn scenario(nx: usize, ny: usize, dx: f32, dt: f32, scheme: u32, f: Fields) -> Scenario {
    Scenario::with_fields(nx, ny, dx, dt, scheme, f)
}

/// Cell centres (x, y) (m) of cell k.
fn centre(k: usize, nx: usize, dx: f32) -> (f32, f32) {
    (((k % nx) as f32 + 0.5) * dx, ((k / nx) as f32 + 0.5) * dx)
}

/// Period (s) of the first standing mode cos(πx/L) in a closed 1-D box of length L = 1 m and
/// depth H = 1 m on nx cells, measured from the zero crossings of the mode's amplitude; and
/// the period that the scheme's discrete dispersion relation predicts.
///
/// Linearised, both schemes step η' = η − Δt·H·Dv then v' = v − Δt·a·Gη' (symplectic Euler in
/// time, staggered centred differences in space), so a mode of wavenumber k obeys
/// cos(ωΔt) = 1 − (ω_s Δt)²/2 with ω_s = √(aH)·(2/dx)·sin(k dx/2).
fn standing_wave(ctx: &GpuContext, nx: usize, scheme: u32) -> (f64, f64) {
    let (h, eps, a) = (1.0_f64, 5e-3_f64, 9.81_f64);
    let l = 1.0_f64;
    let dx = (l / nx as f64) as f32;
    let c = (a * h).sqrt();
    let dt = (0.2 * dx as f64 / c) as f32;
    let ny = 2;
    let mut f = Fields::zeros(nx, ny);
    let k = std::f64::consts::PI / l;
    let modes: Vec<f64> = (0..nx * ny)
        .map(|q| (k * centre(q, nx, dx).0 as f64).cos())
        .collect();
    for (q, e) in f.eta.iter_mut().enumerate() {
        *e = (h + eps * modes[q]) as f32;
    }
    let s = scenario(nx, ny, dx, dt, scheme, f);
    let mut w = WaterGpu::new(ctx, &s).unwrap();
    let t_cont = 2.0 * l / c;
    let steps = (3.2 * t_cont / dt as f64) as usize;
    let amp = |f: &Fields| -> f64 {
        f.eta
            .iter()
            .zip(&modes)
            .map(|(&e, &m)| (e as f64 - h) * m)
            .sum()
    };
    let mut prev = amp(&w.read().unwrap());
    let mut crossings = Vec::new();
    for n in 1..=steps {
        w.step(1).unwrap();
        let p = amp(&w.read().unwrap());
        if prev.signum() != p.signum() && p != 0.0 {
            // linear interpolation of the crossing time
            crossings.push((n as f64 - 1.0 + prev / (prev - p)) * dt as f64);
        }
        prev = p;
    }
    assert!(
        crossings.len() >= 5,
        "nx {nx}: only {} zero crossings",
        crossings.len()
    );
    let half = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let dt = dt as f64;
    let dx = dx as f64;
    let ws = c * 2.0 / dx * (k * dx / 2.0).sin();
    let wd = (1.0 - (ws * dt).powi(2) / 2.0).acos() / dt;
    (2.0 * half, 2.0 * std::f64::consts::PI / wd)
}

#[test]
fn standing_wave_period_follows_the_discrete_dispersion_relation_and_converges() {
    let ctx = context();
    let t_cont = 2.0 / 9.81_f64.sqrt();
    for scheme in [0, 1] {
        let mut errors = Vec::new();
        for nx in [16, 32, 64] {
            let (measured, discrete) = standing_wave(&ctx, nx, scheme);
            let rel = (measured / discrete - 1.0).abs();
            let to_cont = (measured / t_cont - 1.0).abs();
            eprintln!(
                "scheme {scheme} nx {nx:>3}: T = {measured:.6} s, discrete {discrete:.6} s \
                 (rel {rel:.1e}), 2L/√(aH) = {t_cont:.6} s (rel {to_cont:.1e})"
            );
            assert!(
                rel < 1e-3,
                "scheme {scheme} nx {nx}: |T/T_discrete − 1| = {rel:.2e}"
            );
            errors.push(to_cont);
        }
        assert!(
            errors[0] > errors[1] && errors[1] > errors[2],
            "scheme {scheme}: the period does not approach 2L/√(aH): {errors:?}"
        );
        assert!(
            errors[2] < 5e-4,
            "scheme {scheme}: nx 64 still {:.1e} off",
            errors[2]
        );
    }
}

/// Still water of surface 1 m over a bump of height `bump` (m), 32 × 32 cells.
fn lake(bump: f32, scheme: u32) -> Scenario {
    let (n, dx) = (32, 0.1_f32);
    let mut f = Fields::zeros(n, n);
    for q in 0..n * n {
        let (x, y) = centre(q, n, dx);
        let r2 = (x - 1.6).powi(2) + (y - 1.6).powi(2);
        f.g[q] = bump * (-r2 / 0.3).exp();
        f.eta[q] = (1.0 - f.g[q]).max(0.0);
    }
    scenario(n, n, dx, 0.01, scheme, f)
}

#[test]
fn lake_at_rest_stays_at_rest_for_1000_steps() {
    let ctx = context();
    // the slides scheme over a submerged bump; volume and momentum over the same and over an
    // island (g = 1.4 m)
    for (bump, scheme, name) in [
        (0.5, 0, "slides, submerged bump"),
        (0.5, 1, "volume, submerged bump"),
        (1.4, 1, "volume, emerging bump"),
        (0.5, 2, "momentum, submerged bump"),
        (1.4, 2, "momentum, emerging bump"),
    ] {
        let s = lake(bump, scheme);
        assert!(bump < 1.0 || s.fields.eta.contains(&0.0));
        let mut w = WaterGpu::new(&ctx, &s).unwrap();
        w.step(1000).unwrap();
        let st = w.stats().unwrap();
        eprintln!(
            "{name}: max |v| after 1000 steps = {:.2e} m/s",
            st[stat::VMAX]
        );
        assert!(
            st[stat::VMAX] < 1e-5,
            "{name}: max |v| = {:e}",
            st[stat::VMAX]
        );
        assert_eq!(st[stat::NON_FINITE], 0.0);
    }
}

#[test]
fn volume_and_momentum_schemes_conserve_volume_and_keep_depth_non_negative() {
    let ctx = context();
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../validation/shallow_water/scenarios");
    for (scheme, file) in [1, 2]
        .into_iter()
        .flat_map(|c| ["flood_island", "dam_break", "drop_bump"].map(|n| (c, n)))
    {
        let name = format!("{} {file}", SCHEMES[scheme as usize]);
        let mut s = Scenario::load(&dir.join(format!("{file}.json"))).unwrap();
        s.scheme = scheme;
        let v0 = s.fields.volume(s.dx as f64);
        let mut w = WaterGpu::new(&ctx, &s).unwrap();
        let mut min_depth = f32::INFINITY;
        for _ in 0..1000 {
            w.step(1).unwrap();
            let st = w.stats().unwrap();
            min_depth = min_depth.min(st[stat::HMIN]);
            assert_eq!(st[stat::NON_FINITE], 0.0, "{name}: non-finite values");
        }
        let drift = (w.read().unwrap().volume(s.dx as f64) / v0 - 1.0).abs();
        eprintln!("{name}: relative volume drift {drift:.2e} over 1000 steps, min η {min_depth:e}");
        assert!(drift <= 1e-5, "{name}: volume drift {drift:e}");
        assert!(min_depth >= 0.0, "{name}: η went negative ({min_depth})");
    }
}

/// A hump of height A = 0.02 m on still water of depth 1 m in the middle of a 8 m × 0.2 m
/// channel splits into two waves of height A/2 that reach the ends at t_hit = (L/2)/√(aH). At
/// 1.5·t_hit the largest |η − H| is the reflected waves' (walls: ≈ A/2) or what the open ends
/// sent back; at 3·t_hit the excess volume of the hump is still in the box (walls) or gone (open).
/// Returns (largest |η − H| at 1.5·t_hit, excess volume at 3·t_hit / initial excess volume).
fn wave_leaving_the_box(ctx: &GpuContext, scheme: u32, boundary: u32) -> (f64, f64) {
    let (nx, ny, dx, amp) = (160, 4, 0.05_f32, 0.02_f32);
    let l = nx as f32 * dx;
    let c = 9.81_f32.sqrt();
    let dt = 0.25 * dx / c;
    let mut f = Fields::zeros(nx, ny);
    for (k, e) in f.eta.iter_mut().enumerate() {
        let (x, _) = centre(k, nx, dx);
        *e = 1.0 + amp * (-(x - l / 2.0).powi(2) / 0.1).exp();
    }
    let excess =
        |f: &Fields| f.eta.iter().map(|&e| e as f64 - 1.0).sum::<f64>() * (dx as f64).powi(2);
    let e0 = excess(&f);
    let mut s = scenario(nx, ny, dx, dt, scheme, f);
    s.boundary = boundary;
    let mut w = WaterGpu::new(ctx, &s).unwrap();
    let t_hit = (l / 2.0) / c;
    let n_half = (1.5 * t_hit / dt).round() as u64;
    w.step(n_half).unwrap();
    let f = w.read().unwrap();
    let reflected = f
        .eta
        .iter()
        .map(|&e| (e as f64 - 1.0).abs())
        .fold(0.0, f64::max);
    w.step(2 * n_half - n_half).unwrap();
    let left = excess(&w.read().unwrap()) / e0;
    (reflected, left)
}

#[test]
fn a_wave_leaves_an_open_box_and_reflects_off_walls() {
    let ctx = context();
    for (scheme, name) in [(0, "slides"), (1, "volume"), (2, "momentum")] {
        let (walls, walls_left) = wave_leaving_the_box(&ctx, scheme, 0);
        let (open, open_left) = wave_leaving_the_box(&ctx, scheme, 1);
        eprintln!(
            "{name}: |η − H| max after the ends, walls {walls:.2e}, open {open:.2e} ({:.1} %); \
             excess volume left at 3 t_hit: walls {walls_left:.3}, open {open_left:.3}",
            100.0 * open / walls
        );
        // walls reflect about all of each half wave (A/2 = 0.01); the open ends under 5 % of it
        assert!(walls > 0.008, "{name}: walls reflected only {walls}");
        assert!(
            open < 0.05 * walls,
            "{name}: open ends reflected {open} (walls {walls})"
        );
        // the hump's volume stays with walls (slides: to 3 %, conservative: exactly), and leaves
        // through the open ends (under 5 % left)
        assert!(
            (walls_left - 1.0).abs() < 0.03,
            "{name}: walls lost volume ({walls_left})"
        );
        assert!(
            open_left.abs() < 0.05,
            "{name}: {open_left} of the excess volume is still in the open box"
        );
    }
}

#[test]
fn auto_dt_dam_break_stays_finite_and_bounded_for_5000_steps() {
    let ctx = context();
    let (nx, ny, dx) = (48, 16, 0.1_f32);
    for scheme in [0, 1, 2] {
        let mut f = Fields::zeros(nx, ny);
        for q in 0..nx * ny {
            // dam at x = 1.6 m: 1 m of water behind it, 0.1 m (slides) or dry (volume, momentum)
            let low = if scheme == 0 { 0.1 } else { 0.0 };
            f.eta[q] = if centre(q, nx, dx).0 < 1.6 { 1.0 } else { low };
        }
        let mut s = scenario(nx, ny, dx, 0.05, scheme, f);
        s.auto_dt = true;
        s.cfl = 0.4;
        let v0 = s.fields.volume(dx as f64);
        let mut w = WaterGpu::new(&ctx, &s).unwrap();
        for _ in 0..10 {
            w.step(500).unwrap();
            let st = w.stats().unwrap();
            assert_eq!(
                st[stat::NON_FINITE],
                0.0,
                "scheme {scheme}: non-finite at step {}",
                w.steps
            );
            // bounded: no deeper than the reservoir (with a margin for the reflected bore), slower
            // than the dam-break front speed 2√(aH) ≈ 6.3 m/s
            assert!(
                st[stat::HMAX] < 1.5,
                "scheme {scheme}: max depth {}",
                st[stat::HMAX]
            );
            assert!(
                st[stat::VMAX] < 7.0,
                "scheme {scheme}: max |v| {}",
                st[stat::VMAX]
            );
            assert!(
                st[stat::CFL] <= 0.4 * 1.0001,
                "scheme {scheme}: CFL {}",
                st[stat::CFL]
            );
        }
        let drift = w.read().unwrap().volume(dx as f64) / v0 - 1.0;
        // the GPU's own clock (f32 sum of the same dt, one rounding per step) against the
        // runner's f64 sum of the dt it read back
        let gpu = w.stats().unwrap()[stat::TIME] as f64;
        let bound = 5000.0 * f64::from(f32::EPSILON) * w.time;
        eprintln!(
            "scheme {scheme}: 5000 auto-dt steps, t = {:.2} s (GPU clock {gpu:.6} s), volume drift {drift:.1e}",
            w.time
        );
        assert!(
            (gpu - w.time).abs() <= bound,
            "scheme {scheme}: GPU time {gpu} vs {}",
            w.time
        );
        assert!(w.time > 1.0, "auto dt collapsed: t = {}", w.time);
        if scheme > 0 {
            assert!(
                drift.abs() <= 1e-5,
                "scheme {scheme}: volume drift {drift:e}"
            );
        }
    }
}

#[test]
fn brush_adds_the_expected_volume_and_init_fills_to_a_level() {
    let ctx = context();
    let s = lake(0.5, 1);
    let mut w = WaterGpu::new(&ctx, &s).unwrap();
    let v0 = w.read().unwrap().volume(0.1);
    w.brush(0, 1.0, 1.2, 0.5, 0.2).unwrap();
    let v1 = w.read().unwrap().volume(0.1);
    // Σ amount·max(0, 1 − d²/r²)·dx² in f64: close to the continuous π r² amount / 2
    let expected: f64 = (0..32 * 32)
        .map(|q| {
            let (x, y) = centre(q, 32, 0.1);
            let d2 = ((x - 1.0) as f64).powi(2) + ((y - 1.2) as f64).powi(2);
            0.2 * (1.0 - d2 / 0.25).max(0.0) * 0.01
        })
        .sum();
    assert!(
        ((v1 - v0) / expected - 1.0).abs() < 1e-5,
        "{} vs {expected}",
        v1 - v0
    );
    w.init(0.8).unwrap();
    let f = w.read().unwrap();
    for q in 0..32 * 32 {
        assert!((f.eta[q] - (0.8 - f.g[q]).max(0.0)).abs() < 1e-6);
    }
    assert!(
        w.brush(0, 1.0, 1.0, 0.0, 1.0).is_err(),
        "zero radius must be refused"
    );
    assert!(
        w.brush(2, 1.0, 1.0, 0.1, 1.0).is_err(),
        "unknown mode must be refused"
    );
    // a stroke outside the grid changes nothing
    let before = w.read().unwrap();
    w.brush(0, -10.0, -10.0, 0.5, 1.0).unwrap();
    assert_eq!(w.read().unwrap(), before);
}

#[test]
fn malformed_scenarios_name_the_wrong_field() {
    let dir = std::env::temp_dir().join(format!("pantin-water-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = Path::new(env!("CARGO_MANIFEST_DIR")).join("../validation/shallow_water/scenarios");
    for f in ["drop_bump_eta.npy", "drop_bump_g.npy", "dam_break_v1.npy"] {
        std::fs::copy(good.join(f), dir.join(f)).unwrap();
    }
    let base = r#""format": "pantin.water/1", "ny": 24, "dx": 0.1, "dt": 0.01"#;
    let cases = [
        (
            format!(r#"{{{base}, "fields": {{"eta": "drop_bump_eta.npy"}}}}"#),
            "nx: missing",
        ),
        (
            format!(
                r#"{{{base}, "nx": 32, "fields": {{"eta": "drop_bump_eta.npy", "v1": "dam_break_v1.npy"}}}}"#
            ),
            "fields.v1: shape",
        ),
        (
            format!(r#"{{{base}, "nx": 32, "fields": {{"g": "drop_bump_g.npy"}}}}"#),
            "fields.eta: missing",
        ),
        (
            format!(r#"{{{base}, "nx": 32, "fields": {{"eta": "nope.npy"}}}}"#),
            "fields.eta: cannot read",
        ),
        (
            format!(
                r#"{{{base}, "nx": 32, "scheme": "magic", "fields": {{"eta": "drop_bump_eta.npy"}}}}"#
            ),
            "scheme:",
        ),
        (
            format!(
                r#"{{{base}, "nx": 32, "boundary": "sponge", "fields": {{"eta": "drop_bump_eta.npy"}}}}"#
            ),
            "boundary: \"sponge\"",
        ),
        (
            format!(r#"{{{base}, "nx": 32, "dt": -1, "fields": {{"eta": "drop_bump_eta.npy"}}}}"#),
            "dt:",
        ),
        (
            format!(
                r#"{{{base}, "nx": 32, "fields": {{"eta": "drop_bump_eta.npy", "h": "x.npy"}}}}"#
            ),
            "fields.h: unknown",
        ),
        (r#"{"nx": 3}"#.to_string(), "format:"),
    ];
    for (i, (json, want)) in cases.iter().enumerate() {
        let p = dir.join(format!("case{i}.json"));
        std::fs::write(&p, json).unwrap();
        let e = Scenario::load(&p).expect_err(want);
        assert!(
            e.contains(want),
            "case {i}: '{e}' does not contain '{want}'"
        );
    }
    // duplicate keys in JSON resolve to the last one ("dt": -1 above); a negative depth is refused
    let mut eta = pantin_core::shallow_water::npy::read(&dir.join("drop_bump_eta.npy")).unwrap();
    eta.data[5] = -0.1;
    pantin_core::shallow_water::npy::write(&dir.join("neg.npy"), &eta.shape, &eta.data).unwrap();
    let p = dir.join("neg.json");
    std::fs::write(
        &p,
        format!(r#"{{{base}, "nx": 32, "fields": {{"eta": "neg.npy"}}}}"#),
    )
    .unwrap();
    assert!(Scenario::load(&p)
        .unwrap_err()
        .contains("fields.eta: negative depth"));
    std::fs::remove_dir_all(&dir).ok();
}
