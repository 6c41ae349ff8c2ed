//! The BVH corpus of `../shared/data/mocap` (path: env `PANTIN_SHARED`, default `../shared`
//! beside the repository): every file parses (except the malformed one, which fails with its
//! line), the counts agree with the corpus MANIFEST.txt, writing and parsing again gives the
//! same FK, and the unit/axis detection finds what the MANIFEST says.

use std::collections::HashMap;
use std::path::PathBuf;

use pantin_core::common::bvh::{self, Bvh};
use pantin_core::common::skeleton::units::{Units, UpAxis};
use pantin_core::common::skeleton::Clip;

const MALFORMED: &str = "alderson_kick_singleline_TESTONLY.bvh";

fn corpus_dir() -> PathBuf {
    let shared = std::env::var("PANTIN_SHARED")
        .map(PathBuf::from)
        .unwrap_or_else(|_| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared"));
    let dir = shared.join("data/mocap");
    assert!(
        dir.join("MANIFEST.txt").is_file(),
        "BVH corpus not found at {} (set PANTIN_SHARED to the shared folder)",
        dir.display()
    );
    dir
}

fn corpus() -> Vec<(String, String)> {
    let dir = corpus_dir();
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "bvh"))
        .collect();
    files.sort();
    assert!(
        files.len() >= 20,
        "only {} BVH files in {}",
        files.len(),
        dir.display()
    );
    files
        .into_iter()
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read_to_string(&p).unwrap())
        })
        .collect()
}

/// `name -> {frames, joints, end_sites, channels_total}` from MANIFEST.txt.
fn manifest() -> HashMap<String, HashMap<String, usize>> {
    let text = std::fs::read_to_string(corpus_dir().join("MANIFEST.txt")).unwrap();
    let mut out = HashMap::new();
    let mut cur: Option<String> = None;
    for line in text.lines() {
        if let Some(n) = line.strip_prefix("== ") {
            cur = Some(n.trim().to_string());
            continue;
        }
        let Some(name) = &cur else { continue };
        let entry: &mut HashMap<String, usize> = out.entry(name.clone()).or_default();
        for word in line.split_whitespace() {
            if let Some((k, v)) = word.split_once('=') {
                if ["frames", "joints", "end_sites", "channels_total"].contains(&k) {
                    if let Ok(v) = v.parse() {
                        entry.insert(k.to_string(), v);
                    }
                }
            }
        }
    }
    out
}

#[test]
fn every_corpus_file_parses_and_matches_the_manifest() {
    let man = manifest();
    for (name, text) in corpus() {
        if name == MALFORMED {
            continue;
        }
        let b = bvh::parse(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
        let m = man
            .get(&name)
            .unwrap_or_else(|| panic!("{name} not in MANIFEST"));
        assert_eq!(b.frames, m["frames"], "{name}: frames");
        assert_eq!(b.joints.len(), m["joints"], "{name}: joints");
        assert_eq!(b.end_sites.len(), m["end_sites"], "{name}: end sites");
        assert_eq!(b.channels(), m["channels_total"], "{name}: channels");
        assert_eq!(b.motion.len(), b.frames * b.channels(), "{name}");
        assert!(b.frame_time > 0.0, "{name}");
        // one warning where the header's frame count disagrees with the data, none elsewhere
        let extra = name == "assimp_Boxing_Toes_fall.bvh";
        assert_eq!(
            b.warnings.len(),
            usize::from(extra),
            "{name}: {:?}",
            b.warnings
        );
    }
}

#[test]
fn the_malformed_file_fails_with_its_line_and_column() {
    let text = std::fs::read_to_string(corpus_dir().join(MALFORMED)).unwrap();
    let e = bvh::parse(&text).expect_err("the malformed corpus file must not parse");
    // line 35 holds a lone "z" inside the hierarchy
    let line35 = text.split('\n').nth(34).unwrap().trim();
    assert_eq!(line35, "z", "the fixture changed");
    assert_eq!((e.line, e.column), (35, 1), "{e}");
    assert!(e.to_string().starts_with("line 35, column 1:"), "{e}");
    assert!(e.message.contains("'z'"), "{e}");
}

fn height(clip: &Clip) -> f64 {
    Units::detect(clip).height
}

/// Largest distance between the FK joint and end-site positions of two clips.
fn max_fk_gap(a: &Clip, b: &Clip, stride: usize) -> f64 {
    assert_eq!(a.frames(), b.frames());
    let mut worst = 0.0f64;
    for f in (0..a.frames()).step_by(stride) {
        let (wa, wb) = (a.fk(f), b.fk(f));
        for (p, q) in wa
            .position
            .iter()
            .chain(&wa.end_site)
            .zip(wb.position.iter().chain(&wb.end_site))
        {
            worst = worst.max((*p - *q).length());
        }
    }
    worst
}

#[test]
fn write_then_parse_gives_the_same_file_and_fk() {
    for (name, text) in corpus() {
        if name == MALFORMED {
            continue;
        }
        let b = bvh::parse(&text).unwrap();
        let again = bvh::parse(&b.to_text()).unwrap_or_else(|e| panic!("{name} rewritten: {e}"));
        // the writer prints shortest round-trip numbers: the values come back bit for bit
        assert_eq!(
            Bvh {
                warnings: vec![],
                ..b.clone()
            },
            again,
            "{name}"
        );
        let (c1, c2) = (Clip::from_bvh(&b), Clip::from_bvh(&again));
        let h = height(&c1);
        let gap = max_fk_gap(&c1, &c2, 7);
        assert!(gap <= 1e-5 * h, "{name}: FK gap {gap} after a round trip");
    }
}

#[test]
fn clip_to_bvh_recomputes_euler_angles_that_give_the_same_fk() {
    // local quaternions → Euler angles in each joint's own order → parse → FK
    for (name, text) in corpus() {
        if name == MALFORMED {
            continue;
        }
        let b = bvh::parse(&text).unwrap();
        let part = b.slice(0, b.frames.min(120)).unwrap();
        let c1 = Clip::from_bvh(&part);
        let back = bvh::parse(&c1.to_bvh().to_text()).unwrap();
        let c2 = Clip::from_bvh(&back);
        let h = height(&c1);
        let gap = max_fk_gap(&c1, &c2, 1);
        assert!(gap <= 1e-5 * h, "{name}: FK gap {gap} (height {h})");
    }
}

#[test]
fn crlf_and_lf_copies_give_the_same_motion() {
    let dir = corpus_dir();
    let read = |n: &str| bvh::parse(&std::fs::read_to_string(dir.join(n)).unwrap()).unwrap();
    let lf = read("bvhpython_test_freebvh_LF.bvh");
    let crlf = read("bvhtoolbox_test_freebvh_CRLF.bvh");
    assert_eq!(lf.joints, crlf.joints);
    assert_eq!(lf.motion, crlf.motion);
    assert!(
        lf.joints[0].name.contains(':'),
        "mixamorig: names keep their colon"
    );
}

#[test]
fn units_and_up_axis_are_detected() {
    let dir = corpus_dir();
    let units = |n: &str| {
        let b = bvh::parse(&std::fs::read_to_string(dir.join(n)).unwrap()).unwrap();
        Units::detect(&Clip::from_bvh(&b))
    };
    let cases = [
        ("cmu_02_01_walk.bvh", UpAxis::Y, "cmu"),
        ("cmu3dsmax_131_01_start_walk_stop.bvh", UpAxis::Y, "cmu"),
        ("games105_walkF.bvh", UpAxis::Y, "m"),
        ("bvhtools_test3_blender_style.bvh", UpAxis::Y, "m"),
        ("mixamo_Standard_Walk_TESTONLY.bvh", UpAxis::Y, "cm"),
        ("rokoko_jesse_dance_100fps.bvh", UpAxis::Y, "cm"),
        ("bvhtools_test2_lafan1_skeleton.bvh", UpAxis::Y, "cm"),
        ("bandai1_walk_normal_001_NC.bvh", UpAxis::Y, "cm"),
        ("animdrawings_fair1_zombie_walk.bvh", UpAxis::Z, "inch"),
        ("animdrawings_fair1_jumping.bvh", UpAxis::Z, "inch"),
    ];
    for (n, up, unit) in cases {
        let u = units(n);
        assert_eq!((u.up, u.unit), (up, unit), "{n}: {u:?}");
        let h_m = u.height * u.scale;
        assert!((1.0..2.0).contains(&h_m), "{n}: {h_m} m tall");
    }
}
