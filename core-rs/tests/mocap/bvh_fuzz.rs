//! Property test: random mutations of the corpus files never make the parser panic; what it
//! accepts is consistent, what it rejects has a line and column inside the text.
//!
//! 10 000 mutations by default (a few seconds); `PANTIN_FUZZ_ITERS=1000000 cargo test
//! --release -p pantin-core --test mocap bvh_fuzz` runs longer locally, and the cargo-fuzz target
//! core-rs/fuzz (`cargo +nightly fuzz run bvh`, README) checks the same invariants
//! (tests/mocap/bvh_invariants.rs) on inputs libFuzzer evolves. The iteration is printed on
//! failure.

use std::path::PathBuf;

use super::bvh_invariants::{check, Outcome};

use super::xorshift::Rng;

/// Header and the first few frames of every corpus file (whole files would make each
/// mutation cost megabytes).
fn seeds() -> Vec<String> {
    let shared = std::env::var("PANTIN_SHARED")
        .map(PathBuf::from)
        .unwrap_or_else(|_| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared"));
    let dir = shared.join("data/mocap");
    let mut out = Vec::new();
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("BVH corpus not found at {}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "bvh"))
        .collect();
    paths.sort();
    for p in paths {
        let text = std::fs::read_to_string(&p).unwrap();
        let mut keep = String::new();
        let mut data_lines = 0;
        let mut in_data = false;
        for line in text.split_inclusive('\n') {
            keep.push_str(line);
            if line.trim_start().starts_with("Frame Time") {
                in_data = true;
            } else if in_data {
                data_lines += 1;
                if data_lines == 4 {
                    break;
                }
            }
        }
        out.push(keep);
    }
    assert!(out.len() >= 20);
    out
}

const PIECES: [&str; 16] = [
    "{",
    "}",
    "\n",
    "\r\n",
    "\t",
    " ",
    "nan",
    "1e309",
    "-",
    "JOINT x",
    "End Site",
    "OFFSET",
    "CHANNELS 7",
    "MOTION",
    "Frames: 999999999999",
    "é",
];

fn mutate(r: &mut Rng, s: &str) -> String {
    let mut b: Vec<u8> = s.as_bytes().to_vec();
    for _ in 0..1 + r.below(3) {
        let n = b.len().max(1);
        match r.below(7) {
            0 => {
                // delete a range
                let i = r.below(n);
                let len = 1 + r.below(40);
                b.drain(i.min(b.len())..(i + len).min(b.len()));
            }
            1 => {
                // insert a piece
                let i = r.below(n).min(b.len());
                let p = PIECES[r.below(PIECES.len())].as_bytes();
                b.splice(i..i, p.iter().copied());
            }
            2 => {
                // overwrite a byte with printable ASCII
                if !b.is_empty() {
                    let i = r.below(b.len());
                    b[i] = 32 + r.below(95) as u8;
                }
            }
            3 => {
                // duplicate a range
                let i = r.below(n).min(b.len());
                let j = (i + 1 + r.below(200)).min(b.len());
                let part = b[i..j].to_vec();
                b.splice(j..j, part);
            }
            4 => {
                // truncate
                let i = r.below(n);
                b.truncate(i);
            }
            5 => {
                // swap two lines
                let text = String::from_utf8_lossy(&b).into_owned();
                let mut lines: Vec<&str> = text.split('\n').collect();
                if lines.len() > 2 {
                    let (i, j) = (r.below(lines.len()), r.below(lines.len()));
                    lines.swap(i, j);
                }
                b = lines.join("\n").into_bytes();
            }
            _ => {
                // change a digit
                let digits: Vec<usize> = (0..b.len()).filter(|&i| b[i].is_ascii_digit()).collect();
                if !digits.is_empty() {
                    let i = digits[r.below(digits.len())];
                    b[i] = b'0' + r.below(10) as u8;
                }
            }
        }
    }
    String::from_utf8_lossy(&b).into_owned()
}

#[test]
fn ten_thousand_mutations_never_panic() {
    let iters: usize = std::env::var("PANTIN_FUZZ_ITERS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(10_000);
    let seeds = seeds();
    let mut r = Rng(0x9e37_79b9_7f4a_7c15);
    let (mut ok, mut rejected) = (0, 0);
    for it in 0..iters {
        let src = &seeds[it % seeds.len()];
        let text = mutate(&mut r, src);
        let cut = r.below(text.len() + 1);
        match check(&text, cut, &format!("iteration {it}")) {
            Outcome::Accepted => ok += 1,
            Outcome::Rejected => rejected += 1,
        }
    }
    // the mutations must exercise both paths
    assert!(
        ok > iters / 20 && rejected > iters / 20,
        "{ok} accepted, {rejected} rejected"
    );
}
