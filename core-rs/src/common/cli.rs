//! What the subcommands of the native CLI share (`bin/pantin.rs` and each topic's `cli.rs`):
//! one error type carrying the exit code, and the parsing of `--name value` / `--name=value`
//! options against the names a command accepts.

use std::collections::BTreeMap;
use std::time::Instant;

use serde_json::{json, Value};
use std::str::FromStr;

/// Exit code of bad usage (unknown command or option, bad number, value out of range).
pub const USAGE: u8 = 2;
/// Exit code of a run-time failure (file, GPU).
pub const RUN: u8 = 1;

/// A failure of a subcommand: its exit code ([`USAGE`] or [`RUN`]) and its message.
pub type CliError = (u8, String);
/// The result of a subcommand.
pub type CliResult<T> = Result<T, CliError>;

/// A usage failure (exit code 2).
pub fn usage<T>(m: impl Into<String>) -> CliResult<T> {
    Err((USAGE, m.into()))
}

/// A usage error, for `map_err`.
pub fn usage_error(m: impl Into<String>) -> CliError {
    (USAGE, m.into())
}

/// A run-time error (exit code 1), for `map_err`.
pub fn run_error(m: impl Into<String>) -> CliError {
    (RUN, m.into())
}

/// Options as given, in order, each name at most once.
#[derive(Clone, Debug, Default)]
pub struct Options {
    values: Vec<(String, String)>,
}

impl Options {
    /// The value of `--name`, if given (`"true"` for a flag).
    pub fn get(&self, name: &str) -> Option<&str> {
        self.values
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }

    /// Whether `--name` was given.
    pub fn has(&self, name: &str) -> bool {
        self.get(name).is_some()
    }

    /// The value of `--name` parsed as a number, or `default` when absent.
    pub fn num<T: FromStr>(&self, name: &str, default: T) -> CliResult<T> {
        match self.get(name) {
            None => Ok(default),
            Some(v) => v
                .parse()
                .or_else(|_| usage(format!("--{name}: bad number '{v}'"))),
        }
    }

    /// The options by name.
    pub fn into_map(self) -> BTreeMap<String, String> {
        self.values.into_iter().collect()
    }
}

/// Parses `args` (all options) against the names `allowed` for `topic` (the command, as the
/// unknown-option message names it, e.g. "pd track").
pub fn options(args: &[String], allowed: &[&str], topic: &str) -> CliResult<Options> {
    options_with_flags(args, allowed, &[], topic)
}

/// [`options`], where the names in `flags` (also in `allowed`) take no value unless written
/// `--name=value`; a flag given alone reads `"true"`.
pub fn options_with_flags(
    args: &[String],
    allowed: &[&str],
    flags: &[&str],
    topic: &str,
) -> CliResult<Options> {
    let mut values: Vec<(String, String)> = Vec::new();
    let mut i = 0;
    while i < args.len() {
        let Some(body) = args[i].strip_prefix("--") else {
            return usage(format!(
                "unexpected argument '{}' (options start with --)",
                args[i]
            ));
        };
        let (k, v) = match body.split_once('=') {
            Some((k, v)) => (k.to_string(), v.to_string()),
            None if flags.contains(&body) => (body.to_string(), "true".to_string()),
            None => {
                let Some(v) = args.get(i + 1) else {
                    return usage(format!("option --{body} needs a value"));
                };
                i += 1;
                (body.to_string(), v.clone())
            }
        };
        if !allowed.contains(&k.as_str()) {
            let accepted = if allowed.is_empty() {
                "it takes none".to_string()
            } else {
                format!("accepted: --{}", allowed.join(", --"))
            };
            return usage(format!("unknown option --{k} for {topic} ({accepted})"));
        }
        if values.iter().any(|(n, _)| *n == k) {
            return usage(format!("option --{k} given twice"));
        }
        values.push((k, v));
        i += 1;
    }
    Ok(Options { values })
}

/// Parsed `--name value` options, checked against the names a command accepts.
pub struct Opts {
    /// Option name → raw value.
    pub values: BTreeMap<String, String>,
}

impl Opts {
    /// Parses `args`, accepting only the names of `allowed`.
    pub fn parse(args: &[String], allowed: &[&str], command: &str) -> CliResult<Opts> {
        Ok(Opts {
            values: options(args, allowed, command)?.into_map(),
        })
    }

    /// The raw value of `name`, or `default`.
    pub fn str_or<'a>(&'a self, name: &str, default: &'a str) -> &'a str {
        self.values.get(name).map(String::as_str).unwrap_or(default)
    }

    /// `name` as a finite number, or `default`.
    pub fn f64_or(&self, name: &str, default: f64) -> CliResult<f64> {
        match self.values.get(name) {
            None => Ok(default),
            Some(s) => match s.trim().parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                _ => usage(format!("--{name} expects a finite number, got '{s}'")),
            },
        }
    }

    /// `name` as a whole number, or `default`.
    pub fn u64_or(&self, name: &str, default: u64) -> CliResult<u64> {
        match self.values.get(name) {
            None => Ok(default),
            Some(s) => s
                .trim()
                .parse::<u64>()
                .or_else(|_| usage(format!("--{name} expects a whole number >= 0, got '{s}'"))),
        }
    }

    /// The `--out FILE` option.
    pub fn out(&self) -> Option<&str> {
        self.values.get("out").map(String::as_str)
    }
}

/// Prints `value` as pretty JSON, or writes it to `out`.
pub fn emit(value: &Value, out: Option<&str>) -> CliResult<()> {
    let text = serde_json::to_string_pretty(value)
        .map_err(|e| run_error(format!("cannot serialise JSON: {e}")))?;
    match out {
        None => {
            use std::io::Write;
            // a reader that stops early (`| head`) is no error of ours: stop quietly
            match writeln!(std::io::stdout(), "{text}") {
                Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
                    Err(run_error(format!("cannot write the JSON to stdout: {e}")))
                }
                _ => Ok(()),
            }
        }
        Some(path) => std::fs::write(path, text + "\n")
            .map_err(|e| run_error(format!("cannot write {path}: {e}"))),
    }
}

/// Each value's bits as 16 hex digits.
pub fn bits(state: &[f64]) -> Vec<String> {
    state
        .iter()
        .map(|x| format!("{:016x}", x.to_bits()))
        .collect()
}

/// `{t, step}` of a blow-up, or null.
pub fn broken_json(b: Option<(f64, u64)>) -> Value {
    match b {
        Some((t, step)) => json!({ "t": t, "step": step }),
        None => Value::Null,
    }
}

/// Steps per timed batch; the lab is reset between batches so that no method breaks
/// (explicit Euler reaches 100 E0 after ≈ 4.6 million steps at ω dt = 1e-3).
pub const BENCH_BATCH: u64 = 100_000;

/// Runs `batch(n)` for a 0.5 s warm-up, then for `seconds` (or exactly `exact_steps` steps);
/// returns (steps timed, seconds).
pub fn bench_loop(
    exact_steps: Option<u64>,
    seconds: f64,
    mut batch: impl FnMut(u64),
) -> (u64, f64) {
    let warm = Instant::now();
    while warm.elapsed().as_secs_f64() < 0.5 {
        batch(BENCH_BATCH / 10);
    }
    let start = Instant::now();
    let mut done = 0u64;
    match exact_steps {
        Some(total) => {
            while done < total {
                let n = BENCH_BATCH.min(total - done);
                batch(n);
                done += n;
            }
        }
        None => {
            while start.elapsed().as_secs_f64() < seconds {
                batch(BENCH_BATCH);
                done += BENCH_BATCH;
            }
        }
    }
    (done, start.elapsed().as_secs_f64().max(1e-9))
}

/// Prints the JSON of a step benchmark: `{name, steps, seconds, steps_per_s, ns_per_step,
/// trace_hash, build}`.
pub fn emit_bench(name: &str, steps: u64, elapsed: f64, hash: u64) -> CliResult<()> {
    let steps_per_s = steps as f64 / elapsed;
    let value = json!({
        "name": name,
        "steps": steps,
        "seconds": elapsed,
        "steps_per_s": steps_per_s,
        "ns_per_step": 1e9 / steps_per_s,
        "trace_hash": format!("{hash:016x}"),
        "build": if cfg!(debug_assertions) { "debug" } else { "release" },
    });
    emit(&value, None)
}
