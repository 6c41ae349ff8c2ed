//! Property tests of the scenario reader (issue 19, part 5): random mutations of a scenario's
//! `.npy` bytes and of its JSON never make the reader panic; what it accepts is consistent (the
//! fields have the grid's shapes, the numbers are finite), what it refuses says why.
//!
//! 3000 mutations of each by default; `PANTIN_FUZZ_ITERS=200000 cargo test --release -p
//! pantin-core --test shallow_water scenario_fuzz` runs longer. The iteration and the input are
//! printed on failure.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

use pantin_core::shallow_water::npy;
use pantin_core::shallow_water::scenario::Scenario;
use serde_json::{json, Value};

use super::xorshift::Rng;

fn iterations() -> usize {
    std::env::var("PANTIN_FUZZ_ITERS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3000)
}

fn scenarios() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../validation/shallow_water/scenarios")
}

#[test]
fn mutated_npy_files_are_read_or_refused_never_a_panic() {
    let seed = std::fs::read(scenarios().join("dam_break_eta.npy")).unwrap();
    assert!(npy::parse(&seed).is_ok());
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let (mut ok, mut refused) = (0, 0);
    for i in 0..iterations() {
        let mut b = seed.clone();
        for _ in 0..1 + rng.below(4) {
            if b.is_empty() {
                break;
            }
            match rng.below(5) {
                // a byte of the header (most of the format's decisions are there)
                0 => {
                    let k = rng.below(b.len().min(128));
                    b[k] = rng.next() as u8;
                }
                1 => {
                    let k = rng.below(b.len());
                    b[k] = rng.next() as u8;
                }
                2 => b.truncate(rng.below(b.len() + 1)),
                3 => {
                    let k = rng.below(b.len() + 1);
                    let junk: Vec<u8> = (0..rng.below(16)).map(|_| rng.next() as u8).collect();
                    b.splice(k..k, junk);
                }
                _ => {
                    // a digit of the shape
                    if let Some(k) = b[..b.len().min(128)].iter().position(|&c| c == b'(') {
                        let d = (k + 1 + rng.below(6)).min(b.len() - 1);
                        b[d] = b"0123456789,) -"[rng.below(14)];
                    }
                }
            }
        }
        let r = catch_unwind(AssertUnwindSafe(|| npy::parse(&b)));
        match r {
            Err(_) => panic!(
                "iteration {i}: npy::parse panicked on {:?}",
                &b[..b.len().min(160)]
            ),
            Ok(Ok(a)) => {
                ok += 1;
                let n: usize = a.shape.iter().product();
                assert_eq!(n, a.data.len(), "iteration {i}: shape {:?}", a.shape);
            }
            Ok(Err(e)) => {
                refused += 1;
                assert!(!e.is_empty(), "iteration {i}: an empty message");
            }
        }
    }
    assert!(
        ok > 0 && refused > 0,
        "{ok} read, {refused} refused: the mutations test nothing"
    );
}

/// Hostile JSON values.
fn hostile(rng: &mut Rng) -> Value {
    let pick = [
        json!(null),
        json!(-1),
        json!(0),
        json!(1e308),
        json!(-1e308),
        json!(1e39),
        json!(1e-320),
        json!(1.5),
        json!(4_294_967_297u64),
        json!(u64::MAX),
        json!("NaN"),
        json!(""),
        json!("x".repeat(5000)),
        json!([]),
        json!([1, 2, 3]),
        json!({}),
        json!(true),
        json!("../../etc/passwd"),
        json!("dam_break_eta.npy"),
        json!("drop_bump_eta.npy"),
    ];
    pick[rng.below(pick.len())].clone()
}

#[test]
fn mutated_scenario_json_is_read_or_refused_never_a_panic() {
    let dir = scenarios();
    let text = std::fs::read_to_string(dir.join("dam_break.json")).unwrap();
    let seed: Value = serde_json::from_str(&text).unwrap();
    Scenario::from_json(&seed, &dir).unwrap();
    let keys = [
        "format",
        "nx",
        "ny",
        "dx",
        "dt",
        "scheme",
        "boundary",
        "gravity",
        "damping",
        "auto_dt",
        "cfl",
        "steps",
        "checkpoints",
        "fields",
    ];
    let fields = ["eta", "g", "v1", "v2", "h"];
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    let (mut ok, mut refused) = (0, 0);
    for i in 0..iterations() {
        let mut d = seed.clone();
        for _ in 0..1 + rng.below(3) {
            let m = d.as_object_mut().unwrap();
            match rng.below(4) {
                0 => {
                    m.remove(keys[rng.below(keys.len())]);
                }
                1 => {
                    m.insert(keys[rng.below(keys.len())].into(), hostile(&mut rng));
                }
                2 => {
                    if let Some(Value::Object(f)) = m.get_mut("fields") {
                        f.insert(fields[rng.below(fields.len())].into(), hostile(&mut rng));
                    }
                }
                _ => {
                    m.insert(format!("extra{}", rng.below(3)), hostile(&mut rng));
                }
            }
        }
        let r = catch_unwind(AssertUnwindSafe(|| Scenario::from_json(&d, &dir)));
        match r {
            Err(_) => panic!("iteration {i}: Scenario::from_json panicked on {d}"),
            Ok(Ok(s)) => {
                ok += 1;
                s.fields
                    .check(s.nx, s.ny)
                    .unwrap_or_else(|e| panic!("iteration {i}: accepted, but {e}: {d}"));
                assert!(s.dx > 0.0 && s.dx.is_finite(), "iteration {i}: dx {}", s.dx);
                assert!(s.dt > 0.0 && s.dt.is_finite(), "iteration {i}: dt {}", s.dt);
                for (k, x) in [
                    ("gravity", s.gravity),
                    ("cfl", s.cfl),
                    ("damping", s.damping),
                ] {
                    assert!(x.is_finite() && x >= 0.0, "iteration {i}: {k} {x}");
                }
            }
            Ok(Err(e)) => {
                refused += 1;
                assert!(!e.is_empty(), "iteration {i}: an empty message");
            }
        }
    }
    assert!(
        ok > 0 && refused > 0,
        "{ok} read, {refused} refused: the mutations test nothing"
    );
}
