"""Command line of the oracle: ``python -m validation <command> ...``.

Commands, named by chapter id (the old names still work as aliases):
  info           print the PoCL device the oracle runs on
  integrators    (alias ``sweep``) run the integrators' stability sweep
                 (kernels-cl/integrators/sweep.cl) and write its arrays (.npy) and a JSON
                 summary to --out
  shallow_water  (alias ``water``) run a shallow-water scenario (kernels-cl/shallow_water/*.cl)
                 and write its fields; ``shallow_water swashes`` prints the schemes' errors
                 against SWASHES's analytic solutions (markdown)
  ragdoll bench  (alias ``ragdoll-bench``) time the ragdoll of `pantin ragdoll describe`
                 rebuilt in pybullet (Bullet)
  articulated bench
                 time pybullet's (Bullet's) forward simulation of the chains of
                 `pantin articulated dynamics --mechanism chain:N`

Each chapter's command lives in ``validation/<id>/cli.py`` as ``add_arguments(parser)`` plus
``main(args) -> int``; a new command is one ``add_parser`` block in :func:`parser`.
"""

from __future__ import annotations

import argparse
import json
import sys

from .articulated import cli as articulated_cli
from .common import cl as vcl
from .integrators import cli as integrators_cli
from .ragdoll import cli as ragdoll_cli
from .shallow_water import cli as shallow_water_cli


def cmd_info(args) -> int:
    dev = vcl.pocl_device()
    if args.json:
        print(json.dumps(dev.info(), indent=2))
    else:
        print(dev.describe())
    return 0


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="python -m validation", description="Pantin's oracle (pyopencl on PoCL, numpy).")
    sub = ap.add_subparsers(dest="command", required=True)

    info = sub.add_parser("info", help="print the PoCL device")
    info.add_argument("--json", action="store_true", help="print the device as JSON")
    info.set_defaults(func=cmd_info)

    sw = sub.add_parser("integrators", aliases=["sweep"], help="run the integrators' stability sweep on PoCL")
    integrators_cli.add_arguments(sw)
    sw.set_defaults(func=integrators_cli.main)

    wa = sub.add_parser(
        "shallow_water", aliases=["water"], help="run a shallow-water scenario (kernels-cl/shallow_water) on PoCL"
    )
    shallow_water_cli.add_arguments(wa)
    wa.set_defaults(func=shallow_water_cli.main)

    rg = sub.add_parser("ragdoll", help="the ragdoll chapter's pybullet side (see `ragdoll bench`)")
    rsub = rg.add_subparsers(dest="ragdoll_command", required=True)
    bench_help = "time N ragdolls of `pantin ragdoll describe` in pybullet (Bullet)"
    rb = rsub.add_parser("bench", help=bench_help)
    ragdoll_cli.add_bench_arguments(rb)
    rb.set_defaults(func=ragdoll_cli.main_bench)
    # the old spelling, one word: the same parser arguments
    old = sub.add_parser("ragdoll-bench", help=f"alias of `ragdoll bench`: {bench_help}")
    ragdoll_cli.add_bench_arguments(old)
    old.set_defaults(func=ragdoll_cli.main_bench)

    ar = sub.add_parser("articulated", help="the articulated chapter's pybullet side (see `articulated bench`)")
    asub = ar.add_subparsers(dest="articulated_command", required=True)
    ab = asub.add_parser("bench", help="time pybullet's forward simulation of `pantin articulated dynamics` chains")
    articulated_cli.add_arguments(ab)
    ab.set_defaults(func=articulated_cli.main)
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
