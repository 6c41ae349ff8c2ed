//! The page's walker (`simbicon::lab`): the parameters as the page sends them (every row, in
//! any order) give the CLI's configuration, a gait's rows follow it as defaults, the page's
//! stepping gives the CLI's run, and what it draws is where the walker is.

use pantin_core::common::params::{find, table_json};
use pantin_core::simbicon::gaits::{Duration, GAITS};
use pantin_core::simbicon::lab::{config_from_json, Lab};
use pantin_core::simbicon::{apply_text, report, Config, Walker, PARAMS};
use serde_json::{json, Map, Value};

/// Every parameter at its default for `gait` (as the page holds them: the rows of the gait).
fn page_values(gait: &str) -> Map<String, Value> {
    let t: Value = serde_json::from_str(&table_json("simbicon", PARAMS)).unwrap();
    let mut m = Map::new();
    for p in t["params"].as_array().unwrap() {
        let name = p["name"].as_str().unwrap();
        let d = p["default_by"]["values"]
            .get(gait)
            .cloned()
            .unwrap_or_else(|| p["default"].clone());
        m.insert(name.to_string(), d);
    }
    m.insert("gait".into(), json!(gait));
    m
}

#[test]
fn every_gaits_rows_are_the_defaults_that_follow_the_gait() {
    for g in &GAITS {
        let c = config_from_json(&Value::Object(page_values(g.name)).to_string()).unwrap();
        let paper = Config::paper(g);
        assert_eq!(c.n_rows, g.rows.len(), "{}", g.name);
        assert_eq!(c.rows[..c.n_rows], paper.rows[..c.n_rows], "{}", g.name);
        assert_eq!(c, paper, "{}: every other parameter at the paper's", g.name);
    }
}

#[test]
fn a_rows_dt_is_kept_while_it_ends_at_contact_whatever_the_order() {
    let g = GAITS.iter().find(|g| g.name == "walk").unwrap();
    assert_eq!(g.rows[1].dt, Duration::FootContact);
    // the page may send fc before or after dt
    for order in [["s1_dt", "s1_fc"], ["s1_fc", "s1_dt"]] {
        let mut c = Config::paper(g);
        for k in order {
            let v = if k == "s1_dt" { "0.25" } else { "off" };
            apply_text(&mut c, k, v).unwrap();
        }
        assert_eq!(c.rows[1].dt, Duration::Timed(0.25), "{order:?}");
    }
    let mut c = Config::paper(g);
    apply_text(&mut c, "s1_dt", "0.25").unwrap();
    assert_eq!(c.rows[1].dt, Duration::FootContact, "dt alone keeps fc on");
    apply_text(&mut c, "s1_fc", "off").unwrap();
    assert_eq!(c.rows[1].dt, Duration::Timed(0.25));
    apply_text(&mut c, "s1_fc", "on").unwrap();
    assert_eq!(c.rows[1].dt, Duration::FootContact);
}

#[test]
fn rows_beyond_the_gait_are_ignored_and_unknown_or_bad_values_refused() {
    let mut m = page_values("fast_run");
    m.insert("s3_cd".into(), json!(0.7)); // the fast run has one row
    let c = config_from_json(&Value::Object(m.clone()).to_string()).unwrap();
    assert_eq!(c.n_rows, 1);
    m.insert("kp".into(), json!(1e6));
    let e = config_from_json(&Value::Object(m.clone()).to_string()).unwrap_err();
    assert!(e.contains("kp"), "{e}");
    let e = config_from_json(r#"{"speed": 1}"#).unwrap_err();
    assert!(e.contains("speed"), "{e}");
    let e = config_from_json(r#"{"gait": "moonwalk"}"#).unwrap_err();
    assert!(e.contains("moonwalk") && e.contains("walk"), "{e}");
    assert!(config_from_json("[1]").is_err());
}

#[test]
fn the_pages_stepping_is_the_clis_run_and_a_live_change_is_one() {
    let c = Config::paper(&GAITS[0]);
    let mut w = Walker::new(c.clone());
    let cli = report::run(&mut w, 1.0);
    let mut lab = Lab::from_json(&Value::Object(page_values("walk")).to_string()).unwrap();
    // frames of uneven sizes
    let mut left = 10_000u64;
    for n in [1, 166, 167, 999, 3000].iter().cycle() {
        let k = left.min(*n);
        assert_eq!(lab.step(k), k);
        left -= k;
        if left == 0 {
            break;
        }
    }
    let page = lab.summary();
    assert_eq!(page["hash"], cli["hash"]);
    assert_eq!(page["states"], cli["states"]);
    assert_eq!(page["windows"], cli["windows"]);
    // a live gain change is the CLI's --set from the start, and the resetting ones are refused
    let mut lab = Lab::new(c);
    lab.set("kp", "320").unwrap();
    lab.step(5000);
    let mut w = Walker::new({
        let mut c = Config::paper(&GAITS[0]);
        apply_text(&mut c, "kp", "320").unwrap();
        c
    });
    assert_eq!(lab.summary()["hash"], report::run(&mut w, 0.5)["hash"]);
    let e = lab.set("dt", "0.0002").unwrap_err();
    assert!(e.contains("new one"), "{e}");
    assert!(find(PARAMS, "dt").unwrap().resets);
}

#[test]
fn a_push_from_the_page_is_on_the_record_and_the_paper_protocol_replaces_them() {
    let mut lab = Lab::new(Config::paper(&GAITS[0]));
    lab.step(20_000);
    lab.push_now(600.0, 0.1).unwrap();
    assert_eq!(lab.walker.push_at(lab.walker.time()), 600.0);
    lab.step(1000);
    assert_eq!(lab.walker.push_at(lab.walker.time()), 0.0);
    let s = lab.summary();
    assert_eq!(s["pushes"][0]["time"], json!(2.0));
    assert!(lab.push_now(f64::NAN, 0.1).is_err());
    assert!(lab.push_now(100.0, 0.0).is_err());
    let mut t = Lab::new(Config::paper(&GAITS[0]));
    t.paper_protocol(-500.0, 0.2);
    let p = &t.walker.config.pushes;
    assert_eq!(p.len(), 10);
    assert!(p.iter().all(|p| p.force == -500.0 && p.duration == 0.2));
    assert_eq!((p[0].time, p[9].time), (5.0, 50.0));
}

#[test]
fn the_drawing_is_where_the_walker_is() {
    let mut lab = Lab::new(Config::paper(&GAITS[0]));
    lab.step(3000);
    let caps = lab.capsules();
    assert_eq!(caps.len(), 7 * 7, "trunk and two legs of three links");
    let k = &lab.walker.kin;
    // capsules are the bodies' shapes at q: the trunk's starts at the hip
    let hip = [lab.walker.q[0], lab.walker.q[1]];
    assert!((caps[0] - hip[0]).abs() < 1e-12 && (caps[1] - hip[1]).abs() < 1e-12);
    // the ghost: the stance thigh where it is, the trunk and the swing hip at their targets
    let q = lab.target_pose();
    let c = &lab.walker.control;
    let st = c.stance;
    let g = pantin_core::simbicon::biped::kinematics(&q, &[0.0; 9]);
    assert!((g.trunk - c.targets[0]).abs() < 1e-12);
    assert!((g.link[1 - st][0] - c.targets[1]).abs() < 1e-12);
    assert!((g.link[st][0] - k.link[st][0]).abs() < 1e-12);
    assert_eq!(lab.ghost().len(), caps.len());
    // the terrain: flat, then a 10° slope from 1 m and a 0.2 m step down at 3 m
    let mut c = Config::paper(&GAITS[0]);
    c.terrain.slope = 10f64.to_radians();
    c.terrain.step_height = 0.2;
    let lab = Lab::new(c);
    let p = lab.terrain(0.0, 4.0);
    let pts: Vec<(f64, f64)> = p.chunks(2).map(|c| (c[0], c[1])).collect();
    let rise = 10f64.to_radians().tan();
    assert_eq!(pts.len(), 5);
    assert_eq!(pts[0], (0.0, 0.0));
    assert_eq!(pts[1], (1.0, 0.0));
    assert!((pts[2].0 - 3.0).abs() < 1e-9 && (pts[2].1 - 2.0 * rise).abs() < 1e-6);
    assert!((pts[3].1 - (2.0 * rise - 0.2)).abs() < 1e-12);
    assert!((pts[4].1 - (3.0 * rise - 0.2)).abs() < 1e-12);
}

#[test]
fn the_pages_3d_scene_is_the_clis_3d_walk() {
    use pantin_core::simbicon::lab3d::config_from_json as config_3d;
    use pantin_core::simbicon::walker3d::Config3d;
    // every parameter at its default for model = 3d, as the page sends them
    let t: Value = serde_json::from_str(&table_json("simbicon", PARAMS)).unwrap();
    let mut m = Map::new();
    for p in t["params"].as_array().unwrap() {
        let d = p["default_by"]["values"]
            .get("3d")
            .filter(|_| p["default_by"]["param"] == "model")
            .cloned()
            .unwrap_or_else(|| p["default"].clone());
        m.insert(p["name"].as_str().unwrap().to_string(), d);
    }
    m.insert("model".into(), json!("3d"));
    assert_eq!(
        config_3d(&Value::Object(m.clone()).to_string()).unwrap(),
        Config3d::walk()
    );
    m.insert("friction".into(), json!(5.0));
    assert!(config_3d(&Value::Object(m).to_string())
        .unwrap_err()
        .contains("friction"));
}
