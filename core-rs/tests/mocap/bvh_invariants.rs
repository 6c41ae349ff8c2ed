//! What the BVH parser promises on any text, checked by the property test (tests/bvh_fuzz.rs)
//! and by the cargo-fuzz target (fuzz/fuzz_targets/bvh.rs), which include this file.

use pantin_core::common::bvh::{self, BvhStream};
use pantin_core::common::skeleton::Clip;

/// Whether the text was accepted or rejected.
pub enum Outcome {
    Accepted,
    Rejected,
}

/// Parses `text` in one go and as a stream cut at byte `cut` (moved back to a char boundary),
/// and panics with `what` in the message unless:
/// - both parses agree;
/// - an accepted file has `frames × channels` finite values, parents before children, FK that
///   runs on its last frame, and writes a text that parses back to the same values;
/// - a rejected file's error has a line inside the text, a column ≥ 1 and a message.
pub fn check(text: &str, cut: usize, what: &str) -> Outcome {
    let lines = text.split('\n').count();
    let one = bvh::parse(text);
    let mut s = BvhStream::new();
    let cut = (0..=cut.min(text.len()))
        .rev()
        .find(|&c| text.is_char_boundary(c))
        .unwrap_or(0);
    let streamed = s
        .push(&text[..cut])
        .and_then(|_| s.push(&text[cut..]))
        .and_then(|_| s.finish());
    assert_eq!(one, streamed, "{what}: streaming differs");
    match one {
        Ok(b) => {
            assert_eq!(b.motion.len(), b.frames * b.channels(), "{what}");
            assert!(b.motion.iter().all(|v| v.is_finite()), "{what}");
            for (i, j) in b.joints.iter().enumerate() {
                assert!(j.parent.is_none_or(|p| p < i), "{what}");
            }
            let clip = Clip::from_bvh(&b);
            if clip.frames() > 0 {
                let _ = clip.fk(clip.frames() - 1);
            }
            let again = bvh::parse(&b.to_text())
                .unwrap_or_else(|e| panic!("{what}: rewritten file fails: {e}"));
            assert_eq!(again.motion, b.motion, "{what}");
            Outcome::Accepted
        }
        Err(e) => {
            assert!(
                e.line >= 1 && e.line <= lines,
                "{what}: line {} of {lines}: {e}",
                e.line
            );
            assert!(e.column >= 1, "{what}: {e}");
            assert!(!e.message.is_empty(), "{what}");
            Outcome::Rejected
        }
    }
}
