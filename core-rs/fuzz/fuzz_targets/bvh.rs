//! libFuzzer target: any bytes as BVH text (UTF-8, invalid sequences replaced as a file reader
//! would) must never make the parser panic, and must keep the invariants of the property test
//! (tests/mocap/bvh_invariants.rs): one-shot and streamed parses agree, an accepted file is
//! consistent and round-trips, a rejected one names a line and column inside the text.
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "../../tests/mocap/bvh_invariants.rs"]
mod bvh_invariants;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    // where the stream is cut: from the input itself, so that a crash reproduces
    let cut = data
        .iter()
        .fold(0usize, |h, &b| h.wrapping_mul(31).wrapping_add(b as usize))
        % (text.len() + 1);
    let _ = bvh_invariants::check(&text, cut, "fuzz input");
});
