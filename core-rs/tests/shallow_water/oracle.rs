//! Native wgpu (the browser's WGSL through wgpu) against the OpenCL oracle, on the committed
//! scenarios of validation/shallow_water/scenarios/ (wave_open with open sides) for every scheme, after 1,
//! 10 and 200 steps.
//!
//! The oracle's results are the golden files validation/shallow_water/scenarios/golden/<name>/<scheme>/
//! written by `python -m validation.shallow_water.scenarios` (pytest checks that the oracle still
//! reproduces them). No Python is needed here.
//!
//! Tolerance. Both sides evaluate the same f32 expressions in the same order; the GPU compiler
//! may fuse a·b + c (the oracle is built with FP_CONTRACT OFF), which changes results by an ulp
//! per operation, and the flow amplifies these differences slowly (no chaos at these Reynolds
//! numbers, 200 steps). The test requires, per field and checkpoint,
//!   max |η_gpu − η_cl| ≤ TOL · max η_cl   and   max |v_gpu − v_cl| ≤ TOL · √(a · max η_cl),
//! the wave speed being the natural scale of v, with TOL = 1e-6 after 1 step, 1e-5 after 10 and
//! 1e-4 after 200. Measured on lavapipe (llvmpipe, Mesa 22.3): at most 1.2e-7 (relative) after
//! 1 step (wave_open, the open-boundary scenario: 4.6e-7, the √ of the radiation condition);
//! after 200 steps ≤ 2e-6 relative everywhere except the slides scheme on flood_island (4e-5)
//! and wave_open (8e-6): without wet/dry rules the slides scheme accelerates water down the
//! dry slopes, where rounding differences grow fastest. The momentum scheme: ≤ 1.2e-6 after 200 steps
//! (first measured 2026-12-20).

use std::path::{Path, PathBuf};

use pantin_core::common::gpu::GpuContext;
use pantin_core::shallow_water::npy;
use pantin_core::shallow_water::runner::WaterGpu;
use pantin_core::shallow_water::scenario::Scenario;
use pantin_core::shallow_water::SCHEMES;

fn scenarios_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../validation/shallow_water/scenarios")
}

fn tol(step: u64) -> f64 {
    match step {
        0..=1 => 1e-6,
        2..=10 => 1e-5,
        _ => 1e-4,
    }
}

#[test]
fn native_wgpu_matches_the_opencl_oracle_on_every_committed_scenario() {
    let ctx = GpuContext::new().unwrap_or_else(|e| panic!("this test needs a wgpu adapter: {e}"));
    let mut failures = Vec::new();
    let mut checked = 0;
    for name in ["drop_bump", "dam_break", "flood_island", "wave_open"] {
        let base = Scenario::load(&scenarios_dir().join(format!("{name}.json")))
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(base.checkpoints, vec![1, 10, 200]);
        for (code, scheme) in SCHEMES.iter().enumerate() {
            let s = Scenario {
                scheme: code as u32,
                ..base.clone()
            };
            let mut w = WaterGpu::new(&ctx, &s).unwrap_or_else(|e| panic!("{name}: {e}"));
            for &n in &s.checkpoints {
                w.step(n - w.steps).unwrap();
                let f = w.read().unwrap();
                let dir = scenarios_dir().join(format!("golden/{name}/{scheme}/step_{n}"));
                let gold = |k: &str| npy::read(&dir.join(format!("{k}.npy"))).unwrap().data;
                let eta_ref = gold("eta");
                let hmax = eta_ref.iter().fold(0.0_f32, |m, &x| m.max(x)) as f64;
                let c = (s.gravity as f64 * hmax).sqrt();
                let mut line = format!("{name:<13} {scheme:<12} step {n:>3}:");
                for (k, scale) in [("eta", hmax), ("v1", c), ("v2", c)] {
                    let r = gold(k);
                    let got = f.get(k);
                    assert_eq!(got.len(), r.len(), "{name} {k}: size");
                    let d = got
                        .iter()
                        .zip(&r)
                        .map(|(&a, &b)| (a as f64 - b as f64).abs())
                        .fold(0.0, f64::max);
                    line += &format!(" {k} {d:.2e}");
                    if d.is_nan() || d > tol(n) * scale {
                        failures.push(format!(
                            "{name} {scheme} step {n}: max |Δ{k}| = {d:.3e} > {:.1e} · {scale:.3}",
                            tol(n)
                        ));
                    }
                    checked += 1;
                }
                eprintln!("{line}");
            }
        }
    }
    assert_eq!(checked, 4 * SCHEMES.len() * 3 * 3);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
