"""``python -m validation articulated bench``: times pybullet's forward simulation of the chains
of ``pantin articulated dynamics`` (see :mod:`.bench`) and prints one JSON object
``{"engine", "mechanism", "rows": [{"n", "joint", "nv", "ms_per_step", "mass_matrix_ms", "motors_on",
...}]}``."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from ..common import ROOT


def _ns(s: str) -> list[int]:
    try:
        ns = [int(x) for x in s.split(",") if x.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"--n {s!r}: expected whole numbers separated by commas") from None
    if not ns or min(ns) < 1:
        raise argparse.ArgumentTypeError(f"--n {s!r}: expected positive numbers of links")
    return ns


def default_cli() -> Path:
    """The newer of target/release/pantin and target/debug/pantin."""
    exes = [ROOT / "target" / prof / "pantin" for prof in ("release", "debug")]
    exes = [e for e in exes if e.exists()]
    if not exes:
        raise FileNotFoundError(
            "target/release/pantin and target/debug/pantin are missing: run `cargo build --bin pantin`"
        )
    return max(exes, key=lambda e: e.stat().st_mtime)


def add_arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument(
        "--mechanism",
        default="chain",
        help="chain or tree (a chain:N or tree:N gives N when --n is not given), default chain",
    )
    ap.add_argument("--joint", default="hinge", choices=["hinge", "ball"], help="joint type, default hinge")
    ap.add_argument("--n", type=_ns, default=None, help="numbers of links, comma separated, default 10,50,200")
    ap.add_argument("--steps", type=int, default=200, help="steps timed per repeat, default 200")
    ap.add_argument("--dt", type=float, default=0.001, help="time step (s), default 0.001")
    ap.add_argument("--repeats", type=int, default=3, help="repeats, the best is kept, default 3")
    ap.add_argument("--angle", type=float, default=1.0, help="the root joint's start angle (rad), from rest, default 1")
    ap.add_argument("--pantin", help="the CLI (default: the newer of target/release and target/debug)")


def main(args) -> int:
    from . import bench  # pybullet is imported only by this command

    kind, _, n = args.mechanism.partition(":")
    if kind not in ("chain", "tree"):
        raise argparse.ArgumentTypeError(f"--mechanism {args.mechanism!r}: expected chain, tree, chain:N or tree:N")
    ns = args.n if args.n is not None else (_ns(n) if n else [10, 50, 200])
    cli = Path(args.pantin) if args.pantin else default_cli()
    out = bench.bench(cli, kind, args.joint, ns, args.steps, args.dt, args.repeats, args.angle)
    print(json.dumps(out))
    return 0
