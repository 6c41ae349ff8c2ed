//! The `pantin` command line: JSON output, bit-exact state, determinism, exit codes.

use serde_json::Value;

#[path = "common/pantin_cli.rs"]
mod pantin_cli;
use pantin_cli::{json_of, pantin};

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

/// Checks that `state_bits` are the f64 bits of `state` and `trace_hash` is 16 hex digits.
fn check_bits(j: &Value, len: usize) {
    let state = floats(&j["state"]);
    assert_eq!(state.len(), len);
    let bits: Vec<&str> = j["state_bits"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b.as_str().unwrap())
        .collect();
    assert_eq!(bits.len(), len);
    for (x, b) in state.iter().zip(&bits) {
        assert_eq!(b.len(), 16);
        // serde_json's default parser is not correctly rounded (it can be 1 ulp off; Python's
        // and JavaScript's are exact), so the bits are checked exactly against the library
        // in the tests below and only to 1 ulp against the parsed decimal here
        let exact = f64::from_bits(u64::from_str_radix(b, 16).unwrap());
        let ulps = (exact.to_bits() as i64 - x.to_bits() as i64).abs();
        assert!(ulps <= 1, "state_bits {b} = {exact} vs printed {x}");
    }
    let h = j["trace_hash"].as_str().unwrap();
    assert!(
        h.len() == 16
            && h.chars()
                .all(|c| c.is_ascii_hexdigit() && !c.is_ascii_uppercase())
    );
}

#[test]
fn integrators_json_is_complete_and_matches_the_library() {
    let j = json_of(&["integrators", "--steps", "250", "--dt", "0.02", "--k", "4"]);
    check_bits(&j, 17);
    assert_eq!(j["steps"], 250);
    assert_eq!(j["broken"].as_array().unwrap().len(), 5);
    assert!(j["broken"].as_array().unwrap().iter().all(Value::is_null));
    // the same run through the library gives the same bits and hash
    use pantin_core::integrators::{IntegratorLab, System};
    let mut lab = IntegratorLab::new(
        System::Spring {
            k: 4.0,
            m: 1.0,
            c: 0.0,
        },
        1.0,
        0.0,
        0.02,
    )
    .unwrap();
    lab.step(250);
    let bits: Vec<String> = lab
        .state()
        .iter()
        .map(|x| format!("{:016x}", x.to_bits()))
        .collect();
    assert_eq!(
        j["state_bits"],
        serde_json::json!(bits),
        "CLI and library differ in some bit"
    );
    assert_eq!(j["trace_hash"], format!("{:016x}", lab.trace_hash()));
    // analytic solution present for the spring
    assert_eq!(floats(&j["analytic"]).len(), 2);
}

#[test]
fn integrators_reports_broken_methods_and_pendulum_options() {
    let j = json_of(&[
        "integrators",
        "--system",
        "pendulum",
        "--g",
        "9.81",
        "--l",
        "1",
        "--x0=0.5",
        "--dt",
        "0.7",
        "--steps",
        "300",
    ]);
    check_bits(&j, 17);
    let broken = j["broken"].as_array().unwrap();
    assert!(
        broken[0]["step"].as_u64().unwrap() >= 1,
        "explicit Euler must break at ω dt ≈ 2.2"
    );
    assert!(j["system"] == "pendulum");
}

#[test]
fn same_command_same_trace_hash() {
    let args = [
        "integrators",
        "--system",
        "pendulum",
        "--x0",
        "2.5",
        "--c",
        "0.1",
        "--steps",
        "5000",
    ];
    let a = json_of(&args);
    let b = json_of(&args);
    assert_eq!(a["trace_hash"], b["trace_hash"]);
    assert_eq!(a["state_bits"], b["state_bits"]);
    let c = json_of(&["collisions", "--steps", "3000", "--r", "0.6"]);
    let d = json_of(&["collisions", "--steps", "3000", "--r", "0.6"]);
    assert_eq!(c["trace_hash"], d["trace_hash"]);
}

#[test]
fn collisions_json_and_out_file() {
    let dir = std::env::temp_dir().join(format!("pantin-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("collisions.json");
    let out = pantin(&[
        "collisions",
        "--steps",
        "480",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stdout.is_empty(), "with --out nothing goes to stdout");
    let j: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    check_bits(&j, 38);
    assert_eq!(j["steps"], 480);
    // 2 s of the default scene: the discrete lane has tunnelled, the swept one never
    assert!(j["tunnel_count_discrete"].as_u64().unwrap() >= 1);
    assert_eq!(j["tunnel_count_swept"], 0);
    assert_eq!(
        floats(&j["state"])[36],
        j["tunnel_count_discrete"].as_f64().unwrap()
    );
}

#[test]
fn bench_prints_a_rate() {
    let j = json_of(&["integrators", "bench", "--steps", "20000"]);
    assert_eq!(j["name"], "integrators");
    assert_eq!(j["steps"], 20000);
    let rate = j["steps_per_s"].as_f64().unwrap();
    let ns = j["ns_per_step"].as_f64().unwrap();
    assert!(rate > 0.0 && ns > 0.0 && (rate * ns / 1e9 - 1.0).abs() < 1e-9);
}

#[test]
fn cpu_sweep_finds_the_stability_limits() {
    // 512 dts in (0, 3.5]: the measured limit (E/E0 ≤ 100 after 1000 steps) sits at the
    // analytic one for symplectic Euler (bounded orbits reach E0/(1 − ω dt/2) = 100 E0 at
    // 0.99 of it), Verlet and RK4; f32 and the finite run blur it by a few grid steps
    let j = json_of(&[
        "integrators",
        "sweep",
        "--backend",
        "cpu",
        "--n",
        "512",
        "--steps",
        "1000",
    ]);
    let results = j["results"].as_array().unwrap();
    assert_eq!(results.len(), 5);
    for r in results {
        let name = r["method"].as_str().unwrap();
        let measured = r["measured_dt_limit"].as_f64().unwrap();
        let analytic = r["analytic_dt_limit"].as_f64().unwrap();
        match name {
            "symplectic_euler" | "verlet" | "rk4" => assert!(
                (measured - analytic).abs() < 0.05 * analytic,
                "{name}: measured {measured}, analytic {analytic}"
            ),
            _ => assert!(
                analytic == 0.0 && measured < 1.0,
                "{name}: measured {measured}"
            ),
        }
    }
}

#[test]
fn bad_usage_exits_with_code_2_and_a_message() {
    let cases: &[(&[&str], &str)] = &[
        (&[], "missing command"),
        (&["frobnicate"], "unknown command"),
        (
            &["integrators", "--k", "abc"],
            "--k expects a finite number",
        ),
        (&["integrators", "--k", "-1"], "stiffness k"),
        (&["integrators", "--steps"], "needs a value"),
        (&["integrators", "--steps", "-3"], "whole number"),
        (&["integrators", "--wobble", "1"], "unknown option --wobble"),
        (&["integrators", "--system", "rope"], "spring or pendulum"),
        (&["integrators", "--dt", "0"], "dt"),
        (&["integrators", "stray"], "unexpected argument"),
        (&["integrators", "--k", "1", "--k", "2"], "given twice"),
        (&["collisions", "--r", "2"], "r must be in [0, 1]"),
        (&["collisions", "--k_pen", "5"], "unknown option"),
        (&["bench"], "bench needs a target"),
        (&["bench", "cloth"], "unknown bench target"),
        (
            &[
                "integrators",
                "sweep",
                "--method",
                "leapfrog",
                "--backend",
                "cpu",
            ],
            "--method",
        ),
        (&["integrators", "sweep", "--backend", "tpu"], "--backend"),
        // the subcommands share one option parser (core-rs/src/common/cli.rs)
        (
            &["mocap", "info", "x.bvh", "--frob", "1"],
            "unknown option --frob for this mocap command",
        ),
        (&["mocap", "fk", "x.bvh", "--stride"], "needs a value"),
        (
            &["ragdoll", "describe", "--bvh", "a", "--bvh", "b"],
            "given twice",
        ),
        (
            &["pd_tracking", "track", "--gainz", "1"],
            "unknown option --gainz for pd_tracking track",
        ),
        (&["shallow_water", "stray"], "unexpected argument"),
        (&["shallow_water", "--n", "1", "--n", "2"], "given twice"),
        (
            &["cloth", "bench", "--foo", "1"],
            "unknown option --foo for cloth",
        ),
        (&["cloth", "bench", "--n", "8", "--n", "9"], "given twice"),
        (&["cloth", "bench", "--n", "-3"], "finite number >= 0"),
    ];
    for (args, needle) in cases {
        let out = pantin(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(2),
            "pantin {args:?}: exit {:?}, stderr {err}",
            out.status
        );
        assert!(
            err.contains(needle),
            "pantin {args:?}: stderr {err:?} lacks {needle:?}"
        );
        assert!(
            out.stdout.is_empty(),
            "pantin {args:?} printed to stdout on error"
        );
    }
}

/// The chapters with a command line, by id (the layout test of tests/demos.spec.ts checks
/// that every ready demo has one).
const CHAPTERS: [&str; 11] = [
    "integrators",
    "collisions",
    "cloth",
    "shallow_water",
    "mocap",
    "ragdoll",
    "articulated",
    "pd_tracking",
    "motion_graph",
    "balance",
    "simbicon",
];

#[test]
fn help_lists_every_command() {
    let out = pantin(&["help"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for cmd in CHAPTERS
        .iter()
        .chain(&["integrators sweep", "integrators bench", "help"])
    {
        assert!(text.contains(&format!("pantin {cmd}")), "help lacks {cmd}");
    }
}

#[test]
fn every_chapter_has_its_help() {
    for id in CHAPTERS {
        let out = pantin(&[id, "--help"]);
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success(),
            "pantin {id} --help: exit {:?}",
            out.status
        );
        assert!(
            text.contains(&format!("pantin {id}")),
            "pantin {id} --help: {text}"
        );
    }
}

#[test]
fn old_spellings_still_work_with_a_notice() {
    // shared links and notes used these before the commands were named by chapter id
    let a = json_of(&["sweep", "--backend", "cpu", "--n", "64", "--steps", "100"]);
    let b = json_of(&[
        "integrators",
        "sweep",
        "--backend",
        "cpu",
        "--n",
        "64",
        "--steps",
        "100",
    ]);
    let same = |r: &Value| (r["method"].clone(), r["x"].clone(), r["v"].clone());
    let (ra, rb) = (
        a["results"].as_array().unwrap(),
        b["results"].as_array().unwrap(),
    );
    assert_eq!(
        ra.iter().map(same).collect::<Vec<_>>(),
        rb.iter().map(same).collect::<Vec<_>>()
    );
    let j = json_of(&["bench", "collisions", "--steps", "1000"]);
    assert_eq!(j["name"], "collisions");
    for (old, new) in [
        (&["water", "--help"][..], "shallow_water"),
        (&["pd", "--help"][..], "pd_tracking"),
        (&["sweep", "--help"][..], "integrators sweep"),
    ] {
        let out = pantin(old);
        assert!(out.status.success(), "pantin {old:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(&format!("is now `pantin {new}`")),
            "pantin {old:?}: {err}"
        );
    }
}

#[test]
fn write_failure_is_a_runtime_error() {
    let out = pantin(&[
        "integrators",
        "--steps",
        "1",
        "--out",
        "/nonexistent-dir/x/y.json",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot write"));
}
