//! What the subcommands of the native CLI share (`bin/pantin.rs` and each topic's `cli.rs`):
//! one error type carrying the exit code, and the parsing of `--name value` / `--name=value`
//! options against the names a command accepts.

use std::collections::BTreeMap;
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
