//! Chapter `simbicon`: the planar SIMBICON walker (Yin, Loken & van de Panne 2007, §7) — the
//! engine (ABA with the planar floating base, and the planar ABA the walker steps with), the
//! FSM's timing, the paper's 2D results, and every gait of Table 1; the page's walkers
//! ([`lab`]) and the 3D walk ([`walker3d`]). Where a result of the paper is not reproduced, the
//! test is named for it and asserts what happens instead (see README, "SIMBICON").

use std::path::PathBuf;

#[path = "common/pantin_cli.rs"]
mod pantin_cli;

use pantin_core::articulated::dynamics::{aba, crba_forward, world_bodies, Workspace};
use pantin_core::articulated::random::{state, Rng};
use pantin_core::articulated::spatial::Force;
use pantin_core::simbicon::biped::{self, kinematics};
use pantin_core::simbicon::gaits::{self, Duration, GAITS};
use pantin_core::simbicon::planar::{self, PlanarModel, PlanarWorkspace};
use pantin_core::simbicon::walker::{paper_pushes, Cause, Push};
use pantin_core::simbicon::{apply_text, report, Config, Walker};
use serde_json::Value;

fn config(gait: &str, set: &[(&str, &str)]) -> Config {
    let mut c = Config::paper(gaits::gait(gait).expect("a gait of Table 1"));
    for (k, v) in set {
        apply_text(&mut c, k, v).unwrap();
    }
    c
}

/// Runs `gait` for `seconds` with the settings `set` and the pushes; the JSON summary.
fn run(gait: &str, seconds: f64, set: &[(&str, &str)], pushes: &[Push]) -> Value {
    let mut c = config(gait, set);
    c.pushes = pushes.to_vec();
    let mut w = Walker::new(c);
    report::run(&mut w, seconds)
}

fn describe(v: &Value) -> String {
    format!(
        "{} fell {} at {} ({}), distance {:.2} m, speed {:.3} m/s, step {} m, stopped {}",
        v["gait"],
        v["fell"],
        v["fall_time"],
        v["fall"]["reason"],
        v["distance"].as_f64().unwrap(),
        v["mean_speed"].as_f64().unwrap(),
        v["step_length"],
        v["stopped"]
    )
}

fn walks(v: &Value) -> bool {
    v["fell"] == false && v["stopped"].is_null()
}

// ---- the engine -------------------------------------------------------------------------

#[test]
fn aba_with_the_prismatic_base_agrees_with_the_dense_solve() {
    let model = biped::model(9.81);
    assert_eq!((model.nq, model.nv), (biped::NQ, biped::NQ));
    let mut rng = Rng::new(15);
    let mut ws = Workspace::new(&model);
    for _ in 0..20 {
        let (q, qd, tau) = state(&mut rng, &model);
        let (mut a, mut b) = (vec![0.0; model.nv], vec![0.0; model.nv]);
        aba(&model, &q, &qd, &tau, &[], &mut ws, &mut a);
        crba_forward(&model, &q, &qd, &tau, &[], &mut ws, &mut b).unwrap();
        for i in 0..model.nv {
            assert!(
                (a[i] - b[i]).abs() < 1e-8 * (1.0 + b[i].abs()),
                "q̈[{i}]: ABA {} CRBA {}",
                a[i],
                b[i]
            );
        }
    }
}

#[test]
fn the_planar_aba_is_the_6d_aba_on_the_biped() {
    // random states, joint torques (up to the walker's limit) and external forces on every
    // body (out-of-plane parts too, which neither ABA lets act on planar motion)
    let model = biped::model(9.81);
    let pm = PlanarModel::from_model(&model).unwrap();
    let mut rng = Rng::new(2007);
    let (mut ws, mut pws) = (Workspace::new(&model), PlanarWorkspace::new(&pm));
    let n = model.bodies.len();
    let mut worst: f64 = 0.0;
    for trial in 0..2000 {
        let (q, mut qd, mut tau) = state(&mut rng, &model);
        let scale = [1.0, 10.0, 300.0, 1000.0][trial % 4];
        for k in 0..model.nv {
            tau[k] *= scale / 3.0;
            qd[k] *= 1.0 + (trial % 3) as f64 * 2.0;
        }
        let mut r = |s: f64| s * rng.sym();
        let fext: Vec<Force> = (0..n)
            .map(|_| Force {
                ang: glam::DVec3::new(r(50.0), r(50.0), r(scale)),
                lin: glam::DVec3::new(r(3.0 * scale), r(3.0 * scale), r(500.0)),
            })
            .collect();
        let pf: Vec<planar::Force> = fext
            .iter()
            .map(|f| planar::Force {
                n: f.ang.z,
                x: f.lin.x,
                y: f.lin.y,
            })
            .collect();
        // with and without external forces
        for (f6, f3) in [(&fext[..], &pf[..]), (&[][..], &[][..])] {
            let (mut a, mut b) = (vec![0.0; model.nv], vec![0.0; model.nv]);
            aba(&model, &q, &qd, &tau, f6, &mut ws, &mut a);
            pm.aba(&q, &qd, &tau, f3, &mut pws, &mut b);
            let norm = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let err = a
                .iter()
                .zip(&b)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            assert!(
                err <= 1e-10 * norm,
                "trial {trial}: 6-D {a:?}, planar {b:?}, |error| {err:e}"
            );
            worst = worst.max(err / norm);
        }
    }
    eprintln!("planar vs 6-D ABA: worst relative error {worst:e}");
    // a model that is not planar is refused
    let tree = pantin_core::articulated::model::Model::mechanism(
        &pantin_core::articulated::model::Mechanism::Tree(3),
        false,
        9.81,
    );
    assert!(PlanarModel::from_model(&tree).is_err());
}

#[test]
fn the_planar_kinematics_are_the_articulated_forward_kinematics() {
    let model = biped::model(9.81);
    let mut rng = Rng::new(7);
    let mut out = Vec::new();
    for _ in 0..10 {
        let (q, qd, _) = state(&mut rng, &model);
        world_bodies(&model, &q, &qd, &mut out);
        let k = kinematics(&q, &qd);
        let close =
            |a: [f64; 2], b: glam::DVec3| (a[0] - b.x).abs() < 1e-12 && (a[1] - b.y).abs() < 1e-12;
        assert!(close(k.hip, out[biped::TRUNK_BODY].origin));
        let (mut m, mut mc, mut mv) = (0.0, glam::DVec3::ZERO, glam::DVec3::ZERO);
        for (b, w) in model.bodies.iter().zip(&out) {
            m += b.mass;
            mc += w.com * b.mass;
            mv += w.v_com * b.mass;
        }
        assert!(close(k.com, mc / m) && close(k.com_v, mv / m));
        for l in 0..2 {
            let t = biped::thigh_body(l);
            assert!(close(k.knee[l], out[t + 1].origin));
            assert!(close(k.ankle[l], out[t + 2].origin));
            let foot = &out[t + 2];
            for (c, along) in [(0, -biped::HEEL), (1, biped::FOOT_LENGTH - biped::HEEL)] {
                let e = glam::DVec3::new(along, -biped::FOOT_HEIGHT, 0.0);
                assert!(close(k.sole[l][c], foot.origin + foot.rot * e));
                let v = foot.v_origin + foot.omega.cross(foot.rot * e);
                assert!(close(k.sole_v[l][c], v));
            }
            assert!((k.link_w[l][2] - foot.omega.z).abs() < 1e-12);
        }
    }
}

// ---- the gait table ---------------------------------------------------------------------

fn shared_table() -> Option<String> {
    let candidates: Vec<PathBuf> = match std::env::var("PANTIN_SHARED") {
        Ok(s) => vec![PathBuf::from(s)],
        Err(_) => vec![
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared"),
            PathBuf::from("/work/shared"),
        ],
    };
    candidates
        .iter()
        .map(|c| c.join("data/simbicon/table1.csv"))
        .find(|p| p.is_file())
        .map(|p| std::fs::read_to_string(p).unwrap())
}

/// The fields of a CSV line (quotes group a field with commas).
fn fields(line: &str) -> Vec<String> {
    let (mut out, mut cur, mut quoted) = (Vec::new(), String::new(), false);
    for ch in line.chars() {
        match ch {
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut cur)),
            _ => cur.push(ch),
        }
    }
    out.push(cur);
    out
}

#[test]
fn the_gait_table_is_the_papers_table_1() {
    let Some(csv) = shared_table() else {
        eprintln!("shared/data/simbicon/table1.csv not found (set PANTIN_SHARED): skipped");
        return;
    };
    let mut seen = vec![0usize; GAITS.len()];
    for line in csv
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty() && !l.starts_with("3D"))
    {
        let f = fields(line);
        assert_eq!(f.len(), 11, "{line}");
        let gi = GAITS
            .iter()
            .position(|g| g.paper == f[0])
            .unwrap_or_else(|| panic!("no gait '{}'", f[0]));
        let g = &GAITS[gi];
        let states: Vec<usize> = f[1].split(',').map(|s| s.trim().parse().unwrap()).collect();
        let (k, n) = (states[0], g.rows.len());
        assert_eq!(states, vec![k, k + n], "{}: states {}", g.name, f[1]);
        let r = &g.rows[k];
        match (f[2].as_str(), r.dt) {
            ("fc", Duration::FootContact) => {}
            (s, Duration::Timed(t)) => {
                assert_eq!(s.parse::<f64>().unwrap(), t, "{} row {k} dt", g.name)
            }
            (s, d) => panic!("{} row {k}: dt {s} vs {d:?}", g.name),
        }
        let ours = [r.cd, r.cv, r.tor, r.swh, r.swk, r.swa, r.stk, r.sta];
        for (j, x) in ours.iter().enumerate() {
            let paper: f64 = f[3 + j].parse().unwrap();
            assert_eq!(paper, *x, "{} row {k} column {}", g.name, j + 3);
        }
        seen[gi] += 1;
    }
    for (g, s) in GAITS.iter().zip(&seen) {
        assert_eq!(*s, g.rows.len(), "{}: {} rows in the CSV", g.name, s);
    }
    assert_eq!(
        gaits::NAMES.to_vec(),
        GAITS.iter().map(|g| g.name).collect::<Vec<_>>()
    );
}

// ---- the FSM ----------------------------------------------------------------------------

#[test]
fn state_0_lasts_exactly_its_dt_state_1_ends_at_swing_foot_contact_2_and_3_mirror() {
    let c = config("walk", &[]);
    let h = c.dt;
    let mut w = Walker::new(c);
    let mut checked = 0;
    let mut prev_contact = w.contact;
    while w.time() < 4.0 && !w.ended() {
        let before = w.transitions.len();
        w.step();
        if w.transitions.len() > before {
            let t = *w.transitions.last().unwrap();
            let p = w.transitions[w.transitions.len() - 2];
            assert_eq!(t.state, (p.state + 1) % 4, "states in order");
            match p.state {
                0 | 2 => {
                    // state 0 (2): leg A (B) in stance, ends on its timer after exactly dt
                    assert_eq!(t.cause, Cause::Timer);
                    assert_eq!(t.step - p.step, (0.30 / h).round() as u64);
                    assert!((t.time - p.time - 0.30).abs() < 1e-9);
                }
                _ => {
                    // state 1 (3) ends when the swing foot (B in 1, A in 3) touches down
                    let swing = if p.state == 1 { 1 } else { 0 };
                    assert_eq!(t.cause, Cause::Contact);
                    assert!(
                        w.contact[swing] && !prev_contact[swing],
                        "a new contact of the swing foot"
                    );
                }
            }
            let stance = if t.state < 2 { 0 } else { 1 };
            assert_eq!(w.control.stance, stance);
            checked += 1;
        }
        prev_contact = w.contact;
    }
    assert!(!w.ended() && checked >= 8, "{checked} transitions");
}

// ---- the walk ---------------------------------------------------------------------------

#[test]
fn the_walk_walks_60_s_at_a_steady_speed_and_step_length() {
    let v = run("walk", 60.0, &[], &[]);
    assert!(walks(&v), "{}", describe(&v));
    let speed = v["mean_speed"].as_f64().unwrap();
    let step = v["step_length"].as_f64().unwrap();
    assert!(speed > 0.5 && step > 0.2, "{}", describe(&v));
    for win in v["windows"].as_array().unwrap() {
        let (s, l) = (
            win["speed"].as_f64().unwrap(),
            win["step_length"].as_f64().unwrap(),
        );
        assert!(
            (s / speed - 1.0).abs() < 0.2,
            "window {win}: speed {s} vs {speed}"
        );
        assert!(
            (l / step - 1.0).abs() < 0.2,
            "window {win}: step {l} vs {step}"
        );
    }
    // and the same run twice gives the same bits
    let again = run("walk", 60.0, &[], &[]);
    assert_eq!(v["hash"], again["hash"]);
}

#[test]
fn without_balance_feedback_the_walk_falls_within_10_s() {
    let v = run("walk", 10.0, &[("balance_feedback", "off")], &[]);
    assert!(
        v["fell"] == true && v["fall_time"].as_f64().unwrap() < 10.0,
        "{}",
        describe(&v)
    );
    // the same with the gains themselves set to zero
    let w = run("walk", 10.0, &[("s0_cv", "0"), ("s1_cd", "0")], &[]);
    assert_eq!(v["fall_time"], w["fall_time"]);
}

#[test]
fn the_torso_and_swing_hip_in_the_parent_frame_fall() {
    let v = run("walk", 10.0, &[("world_frame", "off")], &[]);
    assert!(v["fell"] == true, "{}", describe(&v));
}

#[test]
fn a_plain_pd_on_the_stance_hip_falls() {
    let v = run("walk", 20.0, &[("stance_hip_rule", "off")], &[]);
    assert!(v["fell"] == true, "{}", describe(&v));
}

#[test]
fn the_papers_push_protocol_is_survived() {
    // 10 pushes 5 s apart, 0.1 s each: 600 N forward, then 500 N backward
    for f in [600.0, -500.0] {
        let v = run("walk", 54.5, &[], &paper_pushes(f));
        assert!(walks(&v), "{f} N: {}", describe(&v));
        let p = v["pushes"].as_array().unwrap();
        assert_eq!(p.len(), 10);
        assert!(p.iter().all(|p| p["survived"] == true), "{f} N: {p:?}");
    }
}

#[test]
fn slopes_from_minus_6_to_plus_6_degrees_and_a_20_cm_step_down_are_walked() {
    for s in ["-6", "6"] {
        let v = run("walk", 15.0, &[("slope", s)], &[]);
        assert!(
            walks(&v) && v["distance"].as_f64().unwrap() > 5.0,
            "slope {s}°: {}",
            describe(&v)
        );
    }
    let v = run(
        "walk",
        15.0,
        &[("step_height", "0.2"), ("step_x", "3")],
        &[],
    );
    assert!(
        walks(&v) && v["distance"].as_f64().unwrap() > 5.0,
        "step down: {}",
        describe(&v)
    );
}

#[test]
fn the_walk_holds_at_the_papers_torque_limits_of_370_and_90_n_m() {
    for lim in ["370", "90"] {
        let v = run("walk", 20.0, &[("torque_limit", lim)], &[]);
        assert!(walks(&v), "limit {lim}: {}", describe(&v));
        let most = v["max_torque"]
            .as_object()
            .unwrap()
            .values()
            .map(|x| x.as_f64().unwrap())
            .fold(0.0, f64::max);
        assert!(most <= lim.parse::<f64>().unwrap() + 1e-9);
    }
}

// ---- every gait of Table 1 --------------------------------------------------------------

/// The gaits that walk 20 s from the standing pose, at the paper's settings.
const WALK_FROM_REST: [&str; 7] = [
    "walk",
    "in_place_walk",
    "half_bent_walk",
    "crouch_walk",
    "backwards_walk",
    "run",
    "fast_run",
];

#[test]
fn these_table_1_gaits_walk_20_s_from_standing() {
    for g in WALK_FROM_REST {
        let v = run(g, 20.0, &[], &[]);
        assert!(walks(&v), "{}", describe(&v));
    }
    let back = run("backwards_walk", 20.0, &[], &[]);
    assert!(
        back["mean_speed"].as_f64().unwrap() < -0.2,
        "{}",
        describe(&back)
    );
    let place = run("in_place_walk", 20.0, &[], &[]);
    assert!(
        place["mean_speed"].as_f64().unwrap().abs() < 0.15,
        "{}",
        describe(&place)
    );
}

#[test]
fn fast_walk_and_highstep_walk_fall_from_standing_and_walk_from_0_5_m_s() {
    // not the paper's start: from rest they fall back within 2 s; launched at 0.5 m/s they walk
    for g in ["fast_walk", "highstep_walk"] {
        let v = run(g, 5.0, &[], &[]);
        assert!(v["fell"] == true, "{}", describe(&v));
        let v = run(g, 20.0, &[("initial_speed", "0.5")], &[]);
        assert!(
            walks(&v) && v["mean_speed"].as_f64().unwrap() > 0.8,
            "{}",
            describe(&v)
        );
    }
}

#[test]
fn bent_walk_scissor_hop_and_skipping_are_not_reproduced_they_fall() {
    // with our inertias, foot and start they fall within 6 s, from rest or launched
    for g in ["bent_walk", "scissor_hop", "skipping"] {
        for speed in ["0", "0.5"] {
            let v = run(g, 20.0, &[("initial_speed", speed)], &[]);
            assert!(
                v["fell"] == true && v["fall_time"].as_f64().unwrap() < 6.0,
                "{speed} m/s: {}",
                describe(&v)
            );
        }
    }
}

#[test]
fn the_run_does_not_run_forward_it_hops_back_slowly() {
    // Table 1's run has states 1 and 3 of 0.00 s, which the FSM passes through: the gait
    // alternates 0.21 s stances and drifts backwards instead of running
    let v = run("run", 20.0, &[], &[]);
    assert!(
        walks(&v) && v["mean_speed"].as_f64().unwrap() < 0.0,
        "{}",
        describe(&v)
    );
}

#[test]
fn at_370_n_m_every_gait_that_walks_still_walks_the_fast_run_too() {
    // the paper: 370 N·m is enough for every gait but the fast run; here the fast run holds too
    for g in WALK_FROM_REST {
        let v = run(g, 10.0, &[("torque_limit", "370")], &[]);
        assert!(walks(&v), "{}", describe(&v));
    }
    for g in ["fast_walk", "highstep_walk"] {
        let v = run(
            g,
            10.0,
            &[("torque_limit", "370"), ("initial_speed", "0.5")],
            &[],
        );
        assert!(walks(&v), "{}", describe(&v));
    }
}

// ---- the command line -------------------------------------------------------------------

#[test]
fn pantin_simbicon_run_prints_the_summary() {
    let v = pantin_cli::json_of(&[
        "simbicon",
        "run",
        "--gait",
        "walk",
        "--seconds",
        "2",
        "--push",
        "1:100:0.1",
        "--set",
        "kp=300,s1_cd=2.2",
        "--slope",
        "0",
        "--step-down",
        "0.1@5",
        "--torque-limit",
        "500",
    ]);
    for k in [
        "gait",
        "fell",
        "fall_time",
        "distance",
        "steps",
        "mean_speed",
        "step_length",
        "max_torque",
        "pushes",
        "states",
        "hash",
    ] {
        assert!(v.get(k).is_some(), "no {k} in {v}");
    }
    assert_eq!(v["gait"], "walk");
    assert_eq!(v["torque_limit"], 500.0);
    assert_eq!(v["states"][0]["cause"], "start");
    assert_eq!(v["states"][1]["cause"], "timer");
    assert_eq!(v["pushes"][0]["survived"], true);
    // the library's run is the CLI's, bit for bit
    let mut c = config(
        "walk",
        &[
            ("torque_limit", "500"),
            ("step_height", "0.1"),
            ("step_x", "5"),
        ],
    );
    c.pushes = vec![Push {
        time: 1.0,
        force: 100.0,
        duration: 0.1,
    }];
    let mut w = Walker::new(c);
    assert_eq!(report::run(&mut w, 2.0)["hash"], v["hash"]);
    for bad in [
        vec!["simbicon", "run", "--gait", "moonwalk"],
        vec!["simbicon", "run", "--set", "kp=-1"],
        vec!["simbicon", "run", "--push", "1:100"],
        vec!["simbicon", "run", "--model", "3d", "--gait", "run"],
    ] {
        let out = pantin_cli::pantin(&bad);
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
    }
    let v = pantin_cli::json_of(&["simbicon", "run", "--push", "paper", "--seconds", "6"]);
    let p = v["pushes"].as_array().unwrap();
    assert_eq!(p.len(), 10);
    assert_eq!(
        (p[0]["force"].as_f64(), p[0]["survived"].as_bool()),
        (Some(600.0), Some(true))
    );
    assert!(p[1..].iter().all(|p| p["survived"].is_null()), "{p:?}");
    let p = pantin_cli::json_of(&["simbicon", "params"]);
    assert_eq!(p["chapter"], "simbicon");
    assert!(p["params"]
        .as_array()
        .unwrap()
        .iter()
        .any(|x| x["name"] == "s1_cd"));
}

// ---- bad input --------------------------------------------------------------------------

#[test]
fn out_of_range_parameters_are_refused_and_a_non_finite_state_stops_the_run() {
    let mut c = config("walk", &[]);
    assert!(apply_text(&mut c, "kp", "5000").unwrap_err().contains("kp"));
    assert!(apply_text(&mut c, "s2_cd", "0.5")
        .unwrap_err()
        .contains("row"));
    assert!(apply_text(&mut c, "gait", "moonwalk").is_err());
    let mut w = Walker::new(c);
    w.run_for(0.5);
    w.qd[biped::TRUNK] = f64::NAN;
    w.step();
    assert!(
        w.stopped.as_deref().unwrap_or("").contains("non-finite"),
        "{:?}",
        w.stopped
    );
    assert!(pantin_core::chapters::params_of("simbicon").is_some());
}

#[path = "simbicon/lab.rs"]
mod lab;

#[path = "simbicon/walker3d.rs"]
mod walker3d;
