"""``python -m validation integrators`` (old name ``sweep``): the integrators' stability sweep
(kernels-cl/integrators/sweep.cl) on PoCL; writes its arrays (.npy) and a JSON summary to --out."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from ..common import cl as vcl
from . import sweep as integ


def _code(value: str, names: tuple[str, ...], what: str) -> int:
    """A method or system given by name or by code."""
    if value.isdigit() and int(value) < len(names):
        return int(value)
    if value in names:
        return names.index(value)
    raise argparse.ArgumentTypeError(f"unknown {what} {value!r}: one of {', '.join(names)} (or 0..{len(names) - 1})")


def add_arguments(sw: argparse.ArgumentParser) -> None:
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


def main(args) -> int:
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
