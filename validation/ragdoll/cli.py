"""``python -m validation ragdoll bench`` (old name ``ragdoll-bench``): times N ragdolls of
``pantin ragdoll describe`` rebuilt in pybullet (Bullet), see :mod:`.bullet`."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from ..common import ROOT


def add_bench_arguments(rb: argparse.ArgumentParser) -> None:
    src = rb.add_mutually_exclusive_group(required=True)
    src.add_argument("--describe", help="a JSON file written by `pantin ragdoll describe`")
    src.add_argument("--bvh", help="a BVH file: runs `pantin ragdoll describe --bvh FILE` (see --pantin)")
    rb.add_argument("--pantin", help="the CLI to run with --bvh (default target/release/pantin)")
    rb.add_argument(
        "--frame", type=int, default=0, help="the clip's frame the ragdoll starts in (with --bvh), default 0"
    )
    rb.add_argument("--count", type=int, default=1, help="ragdolls on a grid 1.5 m apart, default 1")
    rb.add_argument("--seconds", type=float, default=2.0, help="simulated seconds (steps = seconds / dt), default 2")
    rb.add_argument(
        "--formulation",
        default="multibody",
        help="multibody (reduced coordinates) or maximal (constraints), default multibody",
    )
    rb.add_argument("--iterations", type=int, default=4, help="solver iterations, default 4 (rapier's default)")
    rb.add_argument("--dt", type=float, default=1 / 60, help="time step (s), default 1/60")
    rb.add_argument(
        "--friction", type=float, default=0.8, help="friction coefficient, default 0.8 (the core's default)"
    )
    rb.add_argument(
        "--damping",
        type=float,
        default=0.5,
        help="angular damping of the bodies (1/s), default 0.5 (the core's default)",
    )


def main_bench(args) -> int:
    from . import bullet as rp  # pybullet is imported only by this command

    if args.describe:
        desc = json.loads(Path(args.describe).read_text(encoding="utf-8"))
    else:
        cli = Path(args.pantin) if args.pantin else ROOT / "target" / "release" / "pantin"
        desc = rp.describe_from_cli(cli, Path(args.bvh), args.frame)
    out = rp.bench(
        desc, args.count, args.seconds, args.formulation, args.iterations, args.dt, args.friction, args.damping
    )
    print(json.dumps(out))
    return 0
