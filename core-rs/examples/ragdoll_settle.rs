//! The settle scene of `tests/ragdoll.rs` (`pantin_core::ragdoll::settle`) for any BVH files and scene parameters, for the
//! measurements in docs/benchmarks.md ("Ragdoll: impulse joint-limit projection"):
//!
//! ```text
//! cargo run --release -p pantin-core --example ragdoll_settle -- \
//!     [--drop 0.2] [--iterations 8] [--friction 0.8] [--formulation impulse|multibody|both] FILE...
//! ```
//!
//! Prints every joint ending more than 0.05 rad past its limits after the settle, every
//! ragdoll still faster than 0.5 m/s or faster than 15 m/s during the fall, and per
//! formulation the joints out, the worst violation and the unsettled ragdolls.

use pantin_core::common::skeleton::Clip;
use pantin_core::ragdoll::settle::settle;
use pantin_core::ragdoll::{build, BuildOptions, Formulation, WorldParams};

fn main() {
    let mut drop = 0.2;
    let mut params = WorldParams::default();
    let mut forms = vec![Formulation::Impulse, Formulation::Multibody];
    let mut files = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || -> String { args.next().unwrap_or_else(|| panic!("{a} needs a value")) };
        match a.as_str() {
            "--drop" => drop = value().parse().expect("--drop: a number"),
            "--iterations" => params.iterations = value().parse().expect("--iterations: a count"),
            "--friction" => params.friction = value().parse().expect("--friction: a number"),
            "--formulation" => {
                forms = match value().as_str() {
                    "both" => vec![Formulation::Impulse, Formulation::Multibody],
                    f => vec![Formulation::parse(f).expect("--formulation")],
                }
            }
            _ => files.push(a),
        }
    }
    // per formulation: joints out, joints, worst violation, unsettled ragdolls
    let mut sum = [(0usize, 0usize, 0.0f64, 0usize); 2];
    for path in &files {
        let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
        let bvh = pantin_core::common::bvh::parse(&text).unwrap_or_else(|e| panic!("{path}: {e}"));
        let clip = Clip::from_bvh(&bvh);
        let name = std::path::Path::new(path)
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let desc = build(&name, &clip, &BuildOptions::default()).expect("a ragdoll");
        for &f in &forms {
            let st = settle(
                &desc,
                &clip,
                WorldParams {
                    formulation: f,
                    ..params
                },
                drop,
            )
            .expect("parameters in range");
            let s = &mut sum[(f == Formulation::Multibody) as usize];
            for (j, &v) in st.limit_violation.iter().enumerate() {
                s.1 += 1;
                s.2 = s.2.max(v);
                if v > 0.05 {
                    s.0 += 1;
                    println!(
                        "{name:45} {:9} {:16} {v:.3} rad past its limits",
                        f.name(),
                        desc.joints[j].name
                    );
                }
            }
            let end = st.max_speed_end;
            if end > 0.5 {
                s.3 += 1;
                println!("{name:45} {:9} still moving at {end:.2} m/s", f.name());
            }
            let run_max = st.max_speed_run;
            if run_max > 15.0 {
                println!("{name:45} {:9} {run_max:.1} m/s during the fall", f.name());
            }
        }
    }
    for (i, f) in ["impulse", "multibody"].iter().enumerate() {
        let (out, joints, worst, moving) = sum[i];
        if joints > 0 {
            println!(
                "{f}: {out} of {joints} joints > 0.05 rad past their limits (worst {worst:.3} rad); {moving} ragdolls faster than 0.5 m/s after the settle"
            );
        }
    }
}
