//! `pantin pd_tracking bench` (the binary): it times the run `pantin pd_tracking track` makes
//! with the same options — same steps, same hash — in both torque modes and both roots, and
//! refuses what `track` refuses and a run that blows up.

use crate::pantin_cli::{json_of, pantin};

const WALK: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../web/public/motions/walk.bvh"
);

#[test]
fn bench_times_the_run_track_makes() {
    assert!(
        std::path::Path::new(WALK).exists(),
        "{WALK} is missing (run node scripts/motion-library.mjs)"
    );
    let cases: [&[&str]; 4] = [
        // the chapter's default: explicit PD at dt = 1/2000 s, hand of god
        &["--steps", "300"],
        // rapier's motors at 240 Hz, physical root, with a --params multiplier and a start
        &[
            "--steps",
            "240",
            "--mode",
            "motors",
            "--root",
            "physical",
            "--dt",
            "0.004166666666666667",
            "--start",
            "0.25",
            "--params",
            r#"{"kp_knees": 2}"#,
        ],
        // --seconds is simulated time, as in track: 0.1 s at 1/2000 s = 200 steps
        &["--seconds", "0.1"],
        // the ragdoll falls and lies on the ground: a lab restarted after the warm-up keeps
        // rapier's contact caches and gave another hash on every run; a new lab gives track's
        &[
            "--steps",
            "240",
            "--mode",
            "motors",
            "--root",
            "physical",
            "--dt",
            "0.016666666666666666",
        ],
    ];
    for extra in cases {
        let with = |cmd: &str| {
            let mut a = vec!["pd_tracking", cmd, "--bvh", WALK];
            a.extend_from_slice(extra);
            json_of(&a)
        };
        let b = with("bench");
        let t = with("track");
        assert_eq!(b["name"], "pd_tracking", "{b}");
        assert!(t["exploded"].is_null(), "{extra:?}: {}", t["exploded"]);
        assert_eq!(b["steps"], t["steps"], "{extra:?}");
        assert!(b["steps"].as_u64().unwrap() >= 200, "{b}");
        // the same work: every step's body states hash to track's
        assert_eq!(b["hash"], t["hash"], "{extra:?}: bench and track differ");
        assert_eq!(b["mode"], t["mode"]);
        assert_eq!(b["root"], t["root"]);
        assert_eq!(b["dt"], t["dt"]);
        let steps = b["steps"].as_f64().unwrap();
        let seconds = b["seconds"].as_f64().unwrap();
        let rate = b["steps_per_s"].as_f64().unwrap();
        let ms = b["ms_per_step"].as_f64().unwrap();
        assert!(seconds > 0.0 && rate > 0.0 && ms > 0.0, "{b}");
        assert!((rate * seconds / steps - 1.0).abs() < 1e-9, "{b}");
        assert!((rate * ms / 1e3 - 1.0).abs() < 1e-9, "{b}");
        // the warm-up ran (0.5 s of stepping) and was not timed in
        assert!(b["warmup_steps"].as_u64().unwrap() > 0, "{b}");
        assert_eq!(
            b["build"],
            if cfg!(debug_assertions) {
                "debug"
            } else {
                "release"
            }
        );
        println!(
            "pd_tracking bench {extra:?}: {steps} steps, {ms:.4} ms/step ({} build)",
            b["build"]
        );
    }
}

#[test]
fn bench_refuses_what_track_refuses_and_a_blow_up() {
    for (args, code, needle) in [
        (
            &["pd_tracking", "bench"][..],
            2,
            "pd_tracking bench needs --bvh FILE",
        ),
        (
            &["pd_tracking", "bench", "--bvh", WALK, "--gains", "1"],
            2,
            "unknown option --gains for pd_tracking bench",
        ),
        (
            &["pd_tracking", "bench", "--bvh", WALK, "--mode", "implicit"],
            2,
            "--mode",
        ),
        (
            &["pd_tracking", "bench", "--bvh", WALK, "--steps", "-1"],
            2,
            "--steps",
        ),
        (
            &["pd_tracking", "trot", "--bvh", WALK],
            2,
            "expected track or bench",
        ),
        // explicit PD with stiff ankles at 60 Hz blows up (tests/pd_tracking/track.rs): a
        // bench of it would time less than it was asked to
        (
            &[
                "pd_tracking",
                "bench",
                "--bvh",
                WALK,
                "--steps",
                "120",
                "--dt",
                "0.016666666666666666",
                "--params",
                r#"{"kp_ankles": 100, "kd_ankles": 100, "tau_ankles": 100}"#,
            ],
            1,
            "blew up after",
        ),
    ] {
        let out = pantin(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "pantin {args:?}: {err}");
        assert!(
            err.contains(needle),
            "pantin {args:?}: {err:?} lacks {needle:?}"
        );
        assert!(out.stdout.is_empty(), "pantin {args:?} printed to stdout");
    }
}
