"""Command line of the oracle: ``python -m validation <command> ...``.

Commands:
  info    print the PoCL device the oracle runs on
  sweep   run the integrators' stability sweep (kernels-cl/integrators/sweep.cl) and write
          its arrays (.npy) and a JSON summary to --out
  water   run a shallow-water scenario (kernels-cl/shallow_water/*.cl) and write its fields
  ragdoll-bench  time the ragdoll of `pantin ragdoll describe` rebuilt in pybullet (Bullet)

A new command is a function ``cmd_<name>(args) -> int`` plus one ``add_parser`` block in
:func:`parser`.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from . import cl as vcl
from . import integrators as integ


def cmd_info(args) -> int:
    dev = vcl.pocl_device()
    if args.json:
        print(json.dumps(dev.info(), indent=2))
    else:
        print(dev.describe())
    return 0


def _code(value: str, names: tuple[str, ...], what: str) -> int:
    """A method or system given by name or by code."""
    if value.isdigit() and int(value) < len(names):
        return int(value)
    if value in names:
        return names.index(value)
    raise argparse.ArgumentTypeError(f"unknown {what} {value!r}: one of {', '.join(names)} (or 0..{len(names) - 1})")


def cmd_sweep(args) -> int:
    p = integ.SweepParams(
        method=_code(args.method, integ.METHODS, "method"),
        system=_code(args.system, integ.SYSTEMS, "system"),
        k_over_m=args.k_over_m,
        c_over_m=args.c_over_m,
        g_over_l=args.g_over_l,
    )
    dt, nsteps = integ.sweep_grid(p.omega, args.n_dt, args.dt_min, args.dt_max, args.periods)
    x0 = np.full(dt.size, args.x0, np.float32)
    v0 = np.full(dt.size, args.v0, np.float32)
    dev = vcl.pocl_device()
    x, v, seconds = integ.ClSweep(dev).run(p, dt, nsteps, x0, v0)

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    arrays = {"dt": dt, "nsteps": nsteps, "x0": x0, "v0": v0, "x": x, "v": v}
    summary = {
        "kernel": "kernels-cl/integrators/sweep.cl:sweep_step",
        "device": dev.info(),
        "params": p.to_json(),
        "omega": p.omega,
        "n": int(dt.size),
        "periods": args.periods,
        "total_steps": int(nsteps.astype(np.int64).sum()),
        "kernel_seconds": seconds,
        "arrays": {k: f"{k}.npy" for k in arrays},
    }
    if args.check:
        cmp = integ.compare_with_numpy(p, dt, nsteps, args.x0, args.v0, x, v)
        summary["check"] = {
            "tolerance": cmp.tol,
            "well_conditioned_runs": int(cmp.well.sum()),
            "max_scaled_diff_well_conditioned": cmp.max_diff,
            "max_scaled_diff_all": float(cmp.diff.max()),
            "failures": cmp.failures(),
        }
    for name, a in arrays.items():
        np.save(out / f"{name}.npy", a)
    (out / "sweep.json").write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
    print(
        f"{integ.SYSTEMS[p.system]}/{integ.METHODS[p.method]}: {dt.size} runs, "
        f"{summary['total_steps']} steps in {seconds * 1e3:.1f} ms on {dev.describe()} -> {out}"
    )
    if args.check:
        c = summary["check"]
        print(
            f"vs numpy: {c['well_conditioned_runs']}/{dt.size} runs well-conditioned, max scaled difference "
            f"{c['max_scaled_diff_well_conditioned']:.3e} (tolerance {c['tolerance']:.0e}), "
            f"{len(c['failures'])} failures"
        )
        for f in c["failures"]:
            print(f"  {f}")
        return 1 if c["failures"] else 0
    return 0


def cmd_water(args) -> int:
    from .water_cli import main_water

    return main_water(args)


def cmd_ragdoll_bench(args) -> int:
    from . import ragdoll_pybullet as rp

    if args.describe:
        desc = json.loads(Path(args.describe).read_text(encoding="utf-8"))
    else:
        cli = Path(args.pantin) if args.pantin else Path(__file__).resolve().parent.parent / "target" / "release" / "pantin"
        desc = rp.describe_from_cli(cli, Path(args.bvh), args.frame)
    out = rp.bench(desc, args.count, args.seconds, args.formulation, args.iterations, args.dt, args.friction, args.damping)
    print(json.dumps(out))
    return 0


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="python -m validation", description="Pantin's oracle (pyopencl on PoCL, numpy).")
    sub = ap.add_subparsers(dest="command", required=True)

    info = sub.add_parser("info", help="print the PoCL device")
    info.add_argument("--json", action="store_true", help="print the device as JSON")
    info.set_defaults(func=cmd_info)

    sw = sub.add_parser("sweep", help="run the integrators' stability sweep on PoCL")
    sw.add_argument("--method", default="symplectic_euler", help=f"one of {', '.join(integ.METHODS)} (or a code)")
    sw.add_argument("--system", default="spring", help=f"one of {', '.join(integ.SYSTEMS)} (or a code)")
    sw.add_argument("--k-over-m", type=float, default=4.0, help="spring k/m (1/s²), default 4")
    sw.add_argument("--c-over-m", type=float, default=0.0, help="damping c/m (1/s), default 0")
    sw.add_argument("--g-over-l", type=float, default=9.81, help="pendulum g/l (1/s²), default 9.81")
    sw.add_argument("--x0", type=float, default=1.0, help="initial x (m or rad), default 1")
    sw.add_argument("--v0", type=float, default=0.5, help="initial v (m/s or rad/s), default 0.5")
    sw.add_argument("--n-dt", type=int, default=256, help="number of time steps in the sweep, default 256")
    sw.add_argument("--dt-min", type=float, default=0.01, help="smallest ω dt, default 0.01")
    sw.add_argument("--dt-max", type=float, default=3.5, help="largest ω dt, default 3.5")
    sw.add_argument("--periods", type=float, default=20.0, help="simulated time in periods 2π/ω, default 20")
    sw.add_argument("--check", action="store_true", help="also run the numpy reference and report the difference")
    sw.add_argument("--out", required=True, help="output folder (created)")
    sw.set_defaults(func=cmd_sweep)

    wa = sub.add_parser("water", help="run a shallow-water scenario (kernels-cl/shallow_water) on PoCL")
    wa.add_argument("--scenario", required=True, help="scenario JSON file (README: Scenario files)")
    wa.add_argument("--steps", type=int, help="steps (default: the file's; replaces its checkpoints)")
    wa.add_argument("--checkpoints", help="comma-separated step counts at which to write the fields")
    wa.add_argument("--scheme", help="course or conservative (default: the file's)")
    wa.add_argument("--boundary", choices=["walls", "open"], help="walls or open (default: the file's)")
    wa.add_argument("--numpy", action="store_true", help="run the numpy reference instead of OpenCL")
    wa.add_argument("--out", required=True, help="output folder: step_<n>/{eta,g,v1,v2}.npy, result.json")
    wa.set_defaults(func=cmd_water)

    rb = sub.add_parser("ragdoll-bench", help="time N ragdolls of `pantin ragdoll describe` in pybullet (Bullet)")
    src = rb.add_mutually_exclusive_group(required=True)
    src.add_argument("--describe", help="a JSON file written by `pantin ragdoll describe`")
    src.add_argument("--bvh", help="a BVH file: runs `pantin ragdoll describe --bvh FILE` (see --pantin)")
    rb.add_argument("--pantin", help="the CLI to run with --bvh (default target/release/pantin)")
    rb.add_argument("--frame", type=int, default=0, help="the clip's frame the ragdoll starts in (with --bvh), default 0")
    rb.add_argument("--count", type=int, default=1, help="ragdolls on a grid 1.5 m apart, default 1")
    rb.add_argument("--seconds", type=float, default=2.0, help="simulated seconds (steps = seconds / dt), default 2")
    rb.add_argument("--formulation", default="multibody", help="multibody (reduced coordinates) or maximal (constraints), default multibody")
    rb.add_argument("--iterations", type=int, default=4, help="solver iterations, default 4 (rapier's default)")
    rb.add_argument("--dt", type=float, default=1 / 60, help="time step (s), default 1/60")
    rb.add_argument("--friction", type=float, default=0.8, help="friction coefficient, default 0.8 (the core's default)")
    rb.add_argument("--damping", type=float, default=0.5, help="angular damping of the bodies (1/s), default 0.5 (the core's default)")
    rb.set_defaults(func=cmd_ragdoll_bench)
    return ap


def main(argv: list[str] | None = None) -> int:
    ap = parser()
    args = ap.parse_args(argv)
    try:
        return args.func(args)
    except argparse.ArgumentTypeError as e:
        ap.error(str(e))
    except (vcl.PoclNotFound, ValueError, RuntimeError, FileNotFoundError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
