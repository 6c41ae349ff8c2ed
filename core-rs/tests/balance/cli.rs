//! `pantin balance`: the run's JSON, the library's run bit for bit, bad input.

use pantin_core::balance::cli::parse_pushes;
use pantin_core::balance::report;
use pantin_core::balance::{Config, Controller, Push};

use super::{pantin_cli, stander};

#[test]
fn pantin_balance_run_prints_the_summary_and_matches_the_library() {
    let v = pantin_cli::json_of(&[
        "balance",
        "run",
        "--controller",
        "hip",
        "--seconds",
        "1",
        "--push",
        "0.3:40,0,0:0.2:chest,0.6:0,0,-30:0.1:root",
    ]);
    for k in [
        "fell",
        "fall_time",
        "min_margin_com",
        "min_margin_capture",
        "states",
        "steps_taken",
        "hash",
        "polygon",
        "capture_point",
    ] {
        assert!(v.get(k).is_some(), "no {k} in {v}");
    }
    assert_eq!(v["controller"], "hip");
    assert_eq!(v["fell"], false);
    let c = Config {
        controller: Controller::Hip,
        pushes: vec![
            Push {
                time: 0.3,
                force: [40.0, 0.0, 0.0],
                duration: 0.2,
                body: "chest".into(),
            },
            Push {
                time: 0.6,
                force: [0.0, 0.0, -30.0],
                duration: 0.1,
                body: "root".into(),
            },
        ],
        ..Config::default()
    };
    let mut s = stander(c);
    assert_eq!(report::run(&mut s, 1.0)["hash"], v["hash"]);
    let p = pantin_cli::json_of(&["balance", "params"]);
    assert_eq!(p["chapter"], "balance");
    assert!(pantin_cli::pantin(&["balance", "--help"]).status.success());
}

#[test]
fn out_of_range_values_are_clamped_with_a_note_and_a_malformed_push_is_refused_naming_the_field() {
    let out = pantin_cli::pantin(&[
        "balance",
        "run",
        "--seconds",
        "0.1",
        "--set",
        "ankle_kp=500,control_every=0",
    ]);
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("ankle_kp") && err.contains("clamped to 200"),
        "{err}"
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["notes"].as_array().unwrap().len(), 2, "{v}");
    let mut c = Config::default();
    assert!(c.set("dt", "1").unwrap().unwrap().contains("clamped"));
    assert_eq!(c.dt, 5e-4);
    assert!(c.set("controller", "moonwalk").is_err());
    assert!(c.set("nope", "1").is_err());
    assert!(c.set("dt", "NaN").is_err());
    for (bad, field) in [
        ("1:100,0:0.2:chest", "FX,FY,FZ"),
        ("x:100,0,0:0.2:chest", "field T"),
        ("1:100,0,zz:0.2:chest", "field FZ"),
        ("1:100,0,0:-1:chest", "field DUR"),
        ("1:100,0,0", "DUR"),
        ("1:100,0,0:0.2", "BODY"),
        ("1:100,0,0:0.2:chest,2:1,1,1", "push 2"),
        ("-1:100,0,0:0.2:chest", "field T"),
    ] {
        let e = parse_pushes(bad).unwrap_err();
        assert!(e.contains(field), "{bad}: {e}");
        let out = pantin_cli::pantin(&["balance", "run", "--seconds", "0.1", "--push", bad]);
        assert_eq!(out.status.code(), Some(2), "{bad}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("--push"));
    }
    let out = pantin_cli::pantin(&["balance", "run", "--push", "1:1,0,0:0.1:tail"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("tail"));
    for bad in [
        vec!["balance", "run", "--controller", "jump"],
        vec!["balance", "run", "--one-foot", "-3"],
        vec!["balance", "fly"],
        vec!["balance", "push-test", "--body", "tail"],
    ] {
        assert_eq!(pantin_cli::pantin(&bad).status.code(), Some(2), "{bad:?}");
    }
}
