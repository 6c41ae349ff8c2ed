"""``python -m validation shallow_water`` (old name ``water``): a scenario through the OpenCL
oracle (or numpy), written in the layout of ``pantin water`` (DIR/step_<n>/{eta,g,v1,v2}.npy and
DIR/result.json); ``python -m validation shallow_water swashes``: the schemes against SWASHES's
analytic solutions, as markdown tables (swashes.py)."""

from __future__ import annotations

import argparse
import json
from dataclasses import replace
from pathlib import Path

from ..common import cl as vcl
from . import swashes
from . import water as W


def add_arguments(wa: argparse.ArgumentParser) -> None:
    sub = wa.add_subparsers(dest="water_command", metavar="{swashes}")
    sw = sub.add_parser(
        "swashes",
        help="the schemes (numpy) against SWASHES's analytic solutions: error norms, orders, shocks, fronts",
        description="Runs each scheme's numpy reference and fv1d on SWASHES's cases at several resolutions "
        "and prints markdown tables (docs/benchmarks.md): L1, L2, L∞ of the depth error and their orders, "
        "Stoker's shock and plateau, Ritter's front.",
    )
    swashes.add_arguments(sw)
    sw.set_defaults(func=swashes.main)
    wa.add_argument("--scenario", help="scenario JSON file (README: Scenario files); required without a subcommand")
    wa.add_argument("--steps", type=int, help="steps (default: the file's; replaces its checkpoints)")
    wa.add_argument("--checkpoints", help="comma-separated step counts at which to write the fields")
    wa.add_argument(
        "--scheme",
        help="slides, volume or momentum (old names: course = slides, conservative = volume; default: the file's)",
    )
    wa.add_argument("--boundary", choices=["walls", "open"], help="walls or open (default: the file's)")
    wa.add_argument("--numpy", action="store_true", help="run the numpy reference instead of OpenCL")
    wa.add_argument("--out", help="output folder: step_<n>/{eta,g,v1,v2}.npy, result.json (required with --scenario)")


def main(args) -> int:
    missing = [f"--{k}" for k in ("scenario", "out") if not getattr(args, k)]
    if missing:
        raise argparse.ArgumentTypeError(f"shallow_water: {' and '.join(missing)} required (or the swashes subcommand)")
    s = W.load_scenario(args.scenario)
    if args.scheme:
        s = s.with_scheme(args.scheme)
    if getattr(args, "boundary", None):
        s = replace(s, boundary=W.BOUNDARIES.index(args.boundary))
    cps = s.checkpoints
    if args.steps is not None:
        if args.steps < 0:
            raise ValueError(f"--steps {args.steps} must be ≥ 0")
        cps = [args.steps]
    if args.checkpoints:
        try:
            cps = sorted({int(c) for c in args.checkpoints.split(",")})
        except ValueError:
            raise ValueError(f"--checkpoints {args.checkpoints!r} is not a list of step counts") from None
    meta = {
        "scenario": str(args.scenario),
        "nx": s.nx,
        "ny": s.ny,
        "dx": s.dx,
        "dt": s.dt,
        "auto_dt": s.auto_dt,
        "scheme": W.SCHEMES[s.scheme],
        "boundary": W.BOUNDARIES[s.boundary],
        "initial_volume": float(s.eta.astype("float64").sum() * s.dx**2),
    }
    if args.numpy:
        results, done, t = {}, 0, 0.0
        p = s.params()
        eta, v1, v2 = s.eta.copy(), s.v1.copy(), s.v2.copy()
        for n in cps:
            for _ in range(n - done):
                eta, v1, v2, dt = W.step_numpy(p, s.g, eta, v1, v2)
                t += float(dt)
            done = n
            results[n] = {"eta": eta, "g": s.g, "v1": v1, "v2": v2, "time": t}
        meta["runner"] = "numpy"
    else:
        dev = vcl.pocl_device()
        results, _ = W.run_cl(dev, s, cps)
        meta["runner"] = "OpenCL on PoCL"
        meta["device"] = dev.describe()
    W.write_checkpoints(Path(args.out), results, meta)
    print(json.dumps(json.loads((Path(args.out) / "result.json").read_text()), indent=2))
    return 0
