//! `pantin simbicon run --model 3d`: the 3D walker headless.

use serde_json::json;

use super::report3d;
use super::walker3d::{paper_pushes_3d, Config3d, Push3d, Walker3d, PAPER_MASS};
use crate::common::cli::{emit, usage, usage_error, CliResult, Options};
use crate::common::physics::build::{build, BuildOptions, RagdollDesc};

/// The ragdoll description of `path` (default: the motion library's walk clip).
pub fn load_desc(path: Option<&str>) -> Result<RagdollDesc, String> {
    let default = [
        "web/public/motions/walk.bvh".to_string(),
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../web/public/motions/walk.bvh"
        )
        .to_string(),
    ];
    let file = match path {
        Some(p) => p.to_string(),
        None => default
            .iter()
            .find(|p| std::path::Path::new(p).is_file())
            .cloned()
            .ok_or("the motion library's walk.bvh is missing (npm run setup writes it)")?,
    };
    let clip = crate::ragdoll::cli::load_clip(&file)?;
    let name = std::path::Path::new(&file)
        .file_stem()
        .map_or("walk".into(), |s| s.to_string_lossy().into_owned());
    build(&name, &clip, &BuildOptions::default())
}

fn parse_pushes(s: &str, mass: f64) -> CliResult<Vec<Push3d>> {
    if let Some(rest) = s.strip_prefix("paper3d") {
        let scale = match rest.strip_prefix(':') {
            Some(x) => x
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && *x >= 0.0)
                .ok_or_else(|| usage_error(format!("--push: bad scale in '{s}'")))?,
            None if rest.is_empty() => mass / PAPER_MASS,
            None => return usage(format!("--push: '{s}' is not paper3d[:SCALE]")),
        };
        return Ok(paper_pushes_3d(scale));
    }
    s.split(',')
        .filter(|x| !x.trim().is_empty())
        .map(|item| {
            let (body, phase) = match item.trim().split_once('@') {
                Some((b, p)) => (b, Some(p)),
                None => (item.trim(), None),
            };
            let bad = || {
                usage_error(format!(
                    "--push: '{item}' is not T:FX:DUR or T:FLAT:FSAG:DUR[@PHASE] (T ≥ 0 s, DUR > 0 s, PHASE in [0, 1))"
                ))
            };
            let n: Vec<f64> = body
                .split(':')
                .map(|p| p.parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|_| bad())?;
            let phase = match phase {
                Some(p) => Some(
                    p.parse::<f64>()
                        .ok()
                        .filter(|x| (0.0..1.0).contains(x))
                        .ok_or_else(bad)?,
                ),
                None => None,
            };
            let (t, lat, sag, dur) = match n[..] {
                [t, fx, d] => (t, 0.0, fx, d),
                [t, fl, fs, d] => (t, fl, fs, d),
                _ => return Err(bad()),
            };
            if !(n.iter().all(|x| x.is_finite()) && t >= 0.0 && dur > 0.0) {
                return Err(bad());
            }
            Ok(Push3d {
                time: t,
                lateral: lat,
                sagittal: sag,
                duration: dur,
                phase,
            })
        })
        .collect()
}

/// The 3D walker of the options.
pub fn walker_of(o: &Options) -> CliResult<Walker3d> {
    match o.get("gait").unwrap_or("walk") {
        "walk" => {}
        g => {
            return usage(format!(
                "--model 3d: only the 3D walk is built (gait walk), got '{g}'"
            ))
        }
    }
    for opt in ["slope", "step-down"] {
        if o.get(opt).is_some() {
            return usage(format!("--{opt}: the 3D walker has flat ground only"));
        }
    }
    let mut c = Config3d::walk();
    if let Some(v) = o.get("dt") {
        c.set("dt", v)
            .map_err(|e| usage_error(format!("--dt: {e}")))?;
    }
    if let Some(v) = o.get("torque-limit") {
        let lim: f64 = v.parse().ok().filter(|x: &f64| *x > 0.0).ok_or_else(|| {
            usage_error(format!("--torque-limit: '{v}' is not a positive number"))
        })?;
        let g = &mut c.gains;
        for p in [
            &mut g.hip,
            &mut g.knee,
            &mut g.ankle,
            &mut g.waist,
            &mut g.neck,
            &mut g.shoulder,
            &mut g.elbow,
        ] {
            p.limit = p.limit.min(lim);
        }
    }
    if let Some(list) = o.get("set") {
        for item in list.split(',').filter(|x| !x.trim().is_empty()) {
            let (k, v) = item
                .split_once('=')
                .ok_or_else(|| usage_error(format!("--set: '{item}' is not name=value")))?;
            c.set(k.trim(), v.trim())
                .map_err(|e| usage_error(format!("--set: {e}")))?;
        }
    }
    let desc = load_desc(o.get("skeleton")).map_err(usage_error)?;
    let w = Walker3d::new(c.clone(), &desc).map_err(usage_error)?;
    if let Some(p) = o.get("push") {
        c.pushes = parse_pushes(p, w.body.mass)?;
        return Ok(Walker3d::with_body(c, w.body));
    }
    Ok(w)
}

/// Runs the 3D walker for `seconds` and prints its summary.
pub fn run(o: &Options, seconds: f64) -> CliResult<()> {
    let mut w = walker_of(o)?;
    let start = std::time::Instant::now();
    let mut v = report3d::run(&mut w, seconds);
    let wall = start.elapsed().as_secs_f64();
    v["wall_s"] = json!(wall);
    v["realtime_factor"] = json!(if wall > 0.0 { w.time() / wall } else { 0.0 });
    emit(&v, o.get("out"))
}
