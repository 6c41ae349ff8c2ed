//! `pantin balance ...`: the standing character headless.

use serde_json::json;

use super::params::{Config, Controller, Push};
use super::report::{self, PushTest};
use super::stander::{body_index, body_names, Stander};
use crate::common::cli::{emit, options, usage, usage_error, CliResult, Options};
use crate::simbicon::body3d::Body3d;
use crate::simbicon::cli3d::load_desc;

pub const HELP: &str = "\
balance — standing balance of the DeepMimic humanoid (simbicon's 3D biped): support
polygon, centre of pressure, capture point, stability margin; controllers none | ankle |
hip | step | optimise; the one-foot state machine; pushes

  pantin balance run [--controller none|ankle|hip|step|optimise] [--seconds S]
                     [--push T:FX,FY,FZ:DUR:BODY,...] [--one-foot T] [--set name=value,...]
                     [--skeleton FILE.bvh] [--out FILE]
      run S seconds (default 5); prints JSON: fell, fall_time, fall (reason, margins),
      min_margin_com / min_margin_capture (m, signed distance to the support polygon,
      positive inside), margins (every 0.05 s), states taken, steps_taken, the optimiser's
      objective per iteration at the last control step, hash (of every step's state bits;
      the page's is the same). A push: at T s, force (FX, FY, FZ) N in the world (+x the
      facing direction at the start, +y up) for DUR s on BODY (chest, pelvis or root, neck
      or head, thigh_r, ...). --one-foot T starts the sequence double support → shift
      weight → lift foot → single support (one_foot_hold s) → put down at T s. --set
      takes the parameters of `pantin balance params`; a value out of range is clamped,
      with a note on stderr and in the JSON's notes.
  pantin balance push-test [--controller C] [--duration DUR] [--body B] [--max N]
                     [--iters K] [--seeds N] [--set ...] [--out FILE]
      for 8 directions 45° apart (0 forward, 90 to the right), the largest push (N) of DUR
      s (default 0.2) on B (default chest), 0.5 s after the start, recovered (no fall in
      3 s after it), by bisection on [0, max] (default 1000 N, 8 halvings); with --seeds N
      the median over seeds 1..N of the noise (--set noise=...; default 0.002 then).
";

/// The pushes of `--push` (see [`HELP`]); the message names the push and the field.
pub fn parse_pushes(s: &str) -> Result<Vec<Push>, String> {
    let s = s.replace(';', ",");
    let form = "T:FX,FY,FZ:DUR:BODY (T ≥ 0 s, DUR > 0 s), several separated by commas";
    let parts: Vec<&str> = s.split(':').collect();
    let num = |k: usize, field: &str, x: &str| -> Result<f64, String> {
        x.trim()
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| {
                format!(
                    "--push: push {k}: field {field}: '{}' is not a finite number ({form})",
                    x.trim()
                )
            })
    };
    let mut out = vec![];
    let mut time_text = parts[0].to_string();
    let mut i = 1;
    loop {
        let k = out.len() + 1;
        if time_text.trim().is_empty() && i >= parts.len() && k > 1 {
            break;
        }
        let t = num(k, "T", &time_text)?;
        if t < 0.0 {
            return Err(format!(
                "--push: push {k}: field T: {t} is negative ({form})"
            ));
        }
        let (Some(f), Some(d), Some(b)) = (parts.get(i), parts.get(i + 1), parts.get(i + 2)) else {
            let missing = ["FX,FY,FZ", "DUR", "BODY"][(parts.len().saturating_sub(i)).min(2)];
            return Err(format!(
                "--push: push {k}: field {missing} is missing ({form})"
            ));
        };
        let fs: Vec<&str> = f.split(',').collect();
        if fs.len() != 3 {
            return Err(format!(
                "--push: push {k}: field FX,FY,FZ: '{f}' is not three numbers ({form})"
            ));
        }
        let force = [
            num(k, "FX", fs[0])?,
            num(k, "FY", fs[1])?,
            num(k, "FZ", fs[2])?,
        ];
        let dur = num(k, "DUR", d)?;
        if dur <= 0.0 {
            return Err(format!(
                "--push: push {k}: field DUR: {dur} is not positive ({form})"
            ));
        }
        let (body, next) = match b.split_once(',') {
            Some((b, n)) => (b, Some(n)),
            None => (*b, None),
        };
        if body.trim().is_empty() {
            return Err(format!("--push: push {k}: field BODY is empty ({form})"));
        }
        out.push(Push {
            time: t,
            force,
            duration: dur,
            body: body.trim().to_string(),
        });
        i += 3;
        match next {
            Some(n) if !n.trim().is_empty() => time_text = n.to_string(),
            _ if i < parts.len() => {
                return Err(format!(
                    "--push: push {}: a comma must separate it from push {k} ({form})",
                    k + 1
                ))
            }
            _ => break,
        }
    }
    Ok(out)
}

/// The configuration of the options (`--controller`, `--set`), with the clamping notes.
pub fn config_of(o: &Options) -> CliResult<(Config, Vec<String>)> {
    let mut c = Config::default();
    let mut notes = vec![];
    if let Some(list) = o.get("set") {
        notes = c
            .set_list(list)
            .map_err(|e| usage_error(format!("--set: {e}")))?;
    }
    if let Some(k) = o.get("controller") {
        c.controller = Controller::parse(k).ok_or_else(|| {
            usage_error(format!(
                "--controller: '{k}' is not one of none, ankle, hip, step, optimise"
            ))
        })?;
    }
    for n in &notes {
        eprintln!("pantin: note: {n}");
    }
    Ok((c, notes))
}

fn body_of(o: &Options, c: &Config) -> CliResult<Body3d> {
    let desc = load_desc(o.get("skeleton")).map_err(usage_error)?;
    Body3d::new(&desc, c.gravity).map_err(usage_error)
}

pub fn run(args: &[String]) -> CliResult<()> {
    let Some(cmd) = args.first() else {
        return usage("balance needs a command: run, push-test or params");
    };
    match cmd.as_str() {
        "run" => {
            let o = options(
                &args[1..],
                &[
                    "controller",
                    "seconds",
                    "push",
                    "one-foot",
                    "set",
                    "skeleton",
                    "out",
                ],
                "balance run",
            )?;
            let (mut c, notes) = config_of(&o)?;
            let seconds: f64 = o.num("seconds", 5.0)?;
            if !(seconds.is_finite() && seconds >= 0.0) {
                return usage(format!("--seconds: {seconds} is not a duration ≥ 0"));
            }
            if let Some(p) = o.get("push") {
                c.pushes = parse_pushes(p).map_err(usage_error)?;
            }
            if let Some(t) = o.get("one-foot") {
                let t: f64 = t
                    .parse()
                    .ok()
                    .filter(|t: &f64| t.is_finite() && *t >= 0.0)
                    .ok_or_else(|| usage_error(format!("--one-foot: '{t}' is not a time ≥ 0 s")))?;
                c.one_foot = Some(t);
            }
            let body = body_of(&o, &c)?;
            let mut s = Stander::with_body(c, body).map_err(usage_error)?;
            s.notes.extend(notes);
            let start = std::time::Instant::now();
            let mut v = report::run(&mut s, seconds);
            let wall = start.elapsed().as_secs_f64();
            v["wall_s"] = json!(wall);
            v["realtime_factor"] = json!(if wall > 0.0 { s.time() / wall } else { 0.0 });
            emit(&v, o.get("out"))
        }
        "push-test" => {
            let o = options(
                &args[1..],
                &[
                    "controller",
                    "duration",
                    "body",
                    "max",
                    "iters",
                    "seeds",
                    "set",
                    "skeleton",
                    "out",
                ],
                "balance push-test",
            )?;
            let (mut c, _) = config_of(&o)?;
            let dur: f64 = o.num("duration", 0.2)?;
            if !(dur.is_finite() && dur > 0.0 && dur <= 2.0) {
                return usage(format!("--duration: {dur} is not in (0, 2] s"));
            }
            let body = body_of(&o, &c)?;
            let bname = o.get("body").unwrap_or("chest");
            if body_index(&body, bname).is_none() {
                return usage(format!(
                    "--body: no body '{bname}' (bodies: {})",
                    body_names(&body).join(", ")
                ));
            }
            let mut t = PushTest::eight(dur, bname);
            t.max = o.num("max", 1000.0)?;
            if !(t.max.is_finite() && t.max > 0.0) {
                return usage("--max: a force > 0 N");
            }
            t.iters = o.num("iters", 8u32)?.min(20);
            let seeds: u64 = o.num("seeds", 0u64)?;
            if seeds > 0 {
                t.seeds = (1..=seeds.min(50)).collect();
                if c.noise == 0.0 {
                    c.noise = 0.002;
                }
            }
            let start = std::time::Instant::now();
            let mut v = report::push_test(&c, &body, &t).map_err(usage_error)?;
            v["wall_s"] = json!(start.elapsed().as_secs_f64());
            emit(&v, o.get("out"))
        }
        other => usage(format!(
            "unknown balance command '{other}' (run, push-test, params)"
        )),
    }
}
