//! `pantin mocap ...`: the BVH tools of the native CLI (info, forward kinematics, export,
//! parse-throughput benchmark). `bin/pantin.rs` only dispatches here.

use std::hint::black_box;
use std::time::Instant;

use serde_json::{json, Value};

use super::units::Units;
use super::Clip;
use crate::common::bvh;
use crate::common::cli::{options, run_error, usage, usage_error, CliResult};

/// Help text of the subcommand (included in `pantin help`).
pub const HELP: &str = "\
  pantin mocap info FILE
      Parses a BVH file and prints JSON: joints (names, parents, offsets, channels), end
      sites, frames, frame_time, warnings, detected unit and up axis.

  pantin mocap fk FILE [--stride N] [--out FILE]
      Forward kinematics of every N-th frame (default 1): JSON with frame indices and world
      positions of the joints then the end sites, in file units, frame-major.

  pantin mocap export FILE [--start A] [--end B] --out FILE
      Writes frames A..B (default: all) back as BVH.

  pantin mocap bench FILE [--seconds S]
      Parses FILE repeatedly for about S seconds (default 2) after one warm-up parse and
      prints JSON {\"name\", \"mb_per_s\", \"bytes\", \"parses\", \"seconds\"} (1 MB = 1e6 bytes).
";

type R<T> = CliResult<T>;

fn load(path: &str) -> R<(String, bvh::Bvh)> {
    let text =
        std::fs::read_to_string(path).map_err(|e| run_error(format!("cannot read {path}: {e}")))?;
    let b = bvh::parse(&text).map_err(|e| run_error(format!("{path}: {e}")))?;
    Ok((text, b))
}

fn emit(v: &Value, out: Option<&str>) -> R<()> {
    let s = v.to_string();
    match out {
        Some(p) => {
            std::fs::write(p, s + "\n").map_err(|e| run_error(format!("cannot write {p}: {e}")))
        }
        None => {
            println!("{s}");
            Ok(())
        }
    }
}

/// Runs `pantin mocap <args>`.
pub fn run(args: &[String]) -> R<()> {
    let Some(cmd) = args.first() else {
        return usage("mocap needs a command: info, fk, export or bench");
    };
    let Some(file) = args.get(1) else {
        return usage(format!("mocap {cmd} needs a BVH file"));
    };
    let rest = &args[2..];
    match cmd.as_str() {
        "info" => {
            options(rest, &[], "this mocap command")?;
            let (_, b) = load(file)?;
            let clip = Clip::from_bvh(&b);
            let u = Units::detect(&clip);
            emit(
                &json!({
                    "joints": b.joints.iter().map(|j| j.name.clone()).collect::<Vec<_>>(),
                    "parents": b.joints.iter().map(|j| j.parent.map_or(-1, |p| p as i64)).collect::<Vec<_>>(),
                    "offsets": b.joints.iter().map(|j| j.offset.to_vec()).collect::<Vec<_>>(),
                    "channels": b.joints.iter().map(|j| j.channels.iter().map(|c| c.name()).collect::<Vec<_>>()).collect::<Vec<_>>(),
                    "end_site_parents": b.end_sites.iter().map(|e| e.parent).collect::<Vec<_>>(),
                    "end_site_offsets": b.end_sites.iter().map(|e| e.offset.to_vec()).collect::<Vec<_>>(),
                    "frames": b.frames,
                    "frame_time": b.frame_time,
                    "channel_count": b.channels(),
                    "warnings": b.warnings.iter().map(|w| w.to_string()).collect::<Vec<_>>(),
                    "units": { "up": u.up.name(), "unit": u.unit, "scale": u.scale, "height": u.height },
                }),
                None,
            )
        }
        "fk" => {
            let o = options(rest, &["stride", "out"], "this mocap command")?;
            let stride: usize = o.num("stride", 1)?;
            if stride == 0 {
                return usage("--stride must be at least 1");
            }
            let (_, b) = load(file)?;
            let clip = Clip::from_bvh(&b);
            let frames: Vec<usize> = (0..clip.frames()).step_by(stride).collect();
            let mut pos =
                Vec::with_capacity(frames.len() * 3 * (b.joints.len() + b.end_sites.len()));
            for &f in &frames {
                let w = clip.fk(f);
                for p in w.position.iter().chain(&w.end_site) {
                    pos.extend_from_slice(&p.to_array());
                }
            }
            emit(
                &json!({
                    "frames": frames,
                    "joints": b.joints.len(),
                    "end_sites": b.end_sites.len(),
                    "positions": pos,
                }),
                o.get("out"),
            )
        }
        "export" => {
            let o = options(rest, &["start", "end", "out"], "this mocap command")?;
            let (_, b) = load(file)?;
            let start: usize = o.num("start", 0)?;
            let end: usize = o.num("end", b.frames)?;
            let Some(out) = o.get("out") else {
                return usage("mocap export needs --out FILE");
            };
            let part = b.slice(start, end).map_err(usage_error)?;
            std::fs::write(out, part.to_text())
                .map_err(|e| run_error(format!("cannot write {out}: {e}")))
        }
        "bench" => {
            let o = options(rest, &["seconds"], "this mocap command")?;
            let seconds: f64 = o.num("seconds", 2.0)?;
            if !(seconds.is_finite() && seconds > 0.0 && seconds <= 600.0) {
                return usage("--seconds must be in (0, 600]");
            }
            let (text, _) = load(file)?;
            let t0 = Instant::now();
            let mut parses = 0u64;
            loop {
                let b = bvh::parse(black_box(&text)).map_err(|e| run_error(e.to_string()))?;
                black_box(b);
                parses += 1;
                if t0.elapsed().as_secs_f64() >= seconds {
                    break;
                }
            }
            let s = t0.elapsed().as_secs_f64();
            let bytes = text.len() as f64;
            emit(
                &json!({
                    "name": "bvh_parse",
                    "mb_per_s": bytes * parses as f64 / s / 1e6,
                    "bytes": text.len(),
                    "parses": parses,
                    "seconds": s,
                }),
                None,
            )
        }
        other => usage(format!(
            "unknown mocap command '{other}' (expected info, fk, export or bench)"
        )),
    }
}
