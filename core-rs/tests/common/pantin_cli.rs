//! Running the `pantin` binary from a test: its output, or its JSON on success.

use std::process::{Command, Output};

use serde_json::Value;

/// Runs `pantin args...` and returns what it printed and its status.
pub fn pantin(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pantin"))
        .args(args)
        .output()
        .expect("cannot start the pantin binary")
}

/// Runs `pantin args...`, which must succeed, and parses what it printed as JSON.
pub fn json_of(args: &[&str]) -> Value {
    let out = pantin(args);
    assert!(
        out.status.success(),
        "pantin {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "pantin {args:?} printed no valid JSON ({e}): {}",
            String::from_utf8_lossy(&out.stdout)
        )
    })
}
