//! `pantin`: the native command line of Pantin's core. Runs a lab headless and writes JSON
//! (for the validation scripts, the WASM-vs-native determinism test and the benchmarks).
//! One subcommand per chapter, named by the chapter's id; each lives in
//! `core-rs/src/<id>/cli.rs` and this file only dispatches.
//!
//! Exit codes: 0 success, 1 run-time failure (file, GPU), 2 bad usage (unknown command or
//! option, bad number, parameter out of range).

use std::process::ExitCode;

use pantin_core::common::cli::{usage, usage_error, CliResult, USAGE};
use pantin_core::{
    articulated, balance, cloth, collisions, integrators, mocap, motion_graph, pd_tracking,
    ragdoll, shallow_water, simbicon,
};

/// A chapter's subcommand: its id, its help text and its entry point.
struct Chapter {
    id: &'static str,
    help: &'static str,
    run: fn(&[String]) -> CliResult<()>,
}

/// Every chapter with a command line, in course order.
const CHAPTERS: [Chapter; 11] = [
    Chapter {
        id: "integrators",
        help: integrators::cli::HELP,
        run: integrators::cli::run,
    },
    Chapter {
        id: "collisions",
        help: collisions::cli::HELP,
        run: collisions::cli::run,
    },
    Chapter {
        id: "cloth",
        help: cloth::cli::HELP,
        run: cloth::cli::run,
    },
    Chapter {
        id: "shallow_water",
        help: shallow_water::cli::HELP,
        run: shallow_water::cli::run,
    },
    Chapter {
        id: "mocap",
        help: mocap::cli::HELP,
        run: mocap::cli::run,
    },
    Chapter {
        id: "ragdoll",
        help: ragdoll::cli::HELP,
        run: ragdoll::cli::run,
    },
    Chapter {
        id: "articulated",
        help: articulated::cli::HELP,
        run: articulated::cli::run,
    },
    Chapter {
        id: "pd_tracking",
        help: pd_tracking::cli::HELP,
        run: pd_tracking::cli::run,
    },
    Chapter {
        id: "motion_graph",
        help: motion_graph::cli::HELP,
        run: motion_graph::cli::run,
    },
    Chapter {
        id: "balance",
        help: balance::cli::HELP,
        run: balance::cli::run,
    },
    Chapter {
        id: "simbicon",
        help: simbicon::cli::HELP,
        run: simbicon::cli::run,
    },
];

/// Old spellings, still accepted (with a notice on stderr) so scripts and notes keep working:
/// (old, chapter id, arguments put in front).
const ALIASES: [(&str, &str, Option<&str>); 4] = [
    ("water", "shallow_water", None),
    ("pd", "pd_tracking", None),
    ("sweep", "integrators", Some("sweep")),
    ("bench", "", None),
];

const HEADER: &str = "\
pantin — Pantin's simulation core, headless

USAGE:
  pantin <chapter> ...     one subcommand per chapter id, below
  pantin <chapter> --help  that chapter's part of this text
  pantin <chapter> params  that chapter's parameter table (JSON: name, unit, range, default)
  pantin help              this text

Options take a value as `--name VALUE` or `--name=VALUE`.
Old spellings still accepted: water → shallow_water, pd → pd_tracking,
sweep → integrators sweep, bench integrators|collisions → <chapter> bench.
";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err((USAGE, msg)) => {
            eprintln!("pantin: error: {msg}\nRun `pantin help` for usage.");
            ExitCode::from(USAGE)
        }
        Err((code, msg)) => {
            eprintln!("pantin: error: {msg}");
            ExitCode::from(code)
        }
    }
}

fn ids() -> String {
    CHAPTERS.iter().map(|c| c.id).collect::<Vec<_>>().join(", ")
}

fn run(args: &[String]) -> CliResult<()> {
    let Some(cmd) = args.first() else {
        return usage(format!("missing command (one of {}, or help)", ids()));
    };
    let mut rest: Vec<String> = args[1..].to_vec();
    if matches!(cmd.as_str(), "help" | "--help" | "-h") {
        print!("{HEADER}");
        for c in &CHAPTERS {
            print!("\n{}", c.help);
        }
        return Ok(());
    }
    let mut id = cmd.as_str();
    if let Some(&(old, new, front)) = ALIASES.iter().find(|a| a.0 == cmd) {
        if old == "bench" {
            // `pantin bench <chapter> ...` → `pantin <chapter> bench ...`
            let Some(target) = rest.first().cloned() else {
                return usage("bench needs a target: integrators or collisions");
            };
            if target != "integrators" && target != "collisions" {
                return usage(format!(
                    "unknown bench target '{target}' (integrators, collisions)"
                ));
            }
            rest[0] = "bench".into();
            eprintln!("pantin: note: `pantin bench {target}` is now `pantin {target} bench`");
            return dispatch(&target, &rest);
        }
        eprintln!(
            "pantin: note: `pantin {old}` is now `pantin {new}{}`",
            front.map(|f| format!(" {f}")).unwrap_or_default()
        );
        if let Some(f) = front {
            rest.insert(0, f.to_string());
        }
        id = new;
    }
    dispatch(id, &rest)
}

fn dispatch(id: &str, rest: &[String]) -> CliResult<()> {
    let Some(chapter) = CHAPTERS.iter().find(|c| c.id == id) else {
        return usage(format!(
            "unknown command '{id}' (expected one of {}, or help)",
            ids()
        ));
    };
    let asks_help = |a: &String| matches!(a.as_str(), "--help" | "-h");
    if rest.first().is_some_and(|a| a == "help") || rest.iter().any(asks_help) {
        print!("{}", chapter.help);
        return Ok(());
    }
    if rest.first().is_some_and(|a| a == "params") {
        // the chapter's parameter table, as the page reads it through WASM
        let table = pantin_core::chapters::params_of(id)
            .ok_or_else(|| usage_error(format!("{id} has no parameter table")))?;
        println!("{}", pantin_core::common::params::table_json(id, table));
        return Ok(());
    }
    (chapter.run)(rest)
}
