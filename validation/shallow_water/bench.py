"""Shallow-water benchmark of the oracle side: ``python -m validation.shallow_water.bench
--n N [--numpy] [--seconds S]`` prints JSON with steps/s, Mcell-steps/s, bytes/cell/step and
the fraction of a copy's bandwidth on the same device (copy.cl on PoCL, ``np.copyto`` for
numpy). The scenario is the drop in a pool of ``pantin water --bench`` (slides scheme, fixed dt).
numpy runs fast_numpy.SlidesNumpy for the slides scheme (the same results as the reference
step_numpy, 2-3× as fast) and step_numpy for the others."""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from ..common import cl as vcl
from . import water as W
from .fast_numpy import SlidesNumpy


def drop_in_pool(n: int, scheme: int) -> W.Scenario:
    dx = 8.0 / n
    jj, ii = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    x, y = (ii + 0.5) * dx - 4, (jj + 0.5) * dx - 4
    eta = (1 + 0.1 * np.exp(-(x * x + y * y) / 0.3)).astype(np.float32)
    z = lambda s: np.zeros(s, np.float32)  # noqa: E731
    return W.Scenario(
        nx=n,
        ny=n,
        dx=dx,
        dt=0.2 * dx / np.sqrt(9.81 * 1.1),
        scheme=scheme,
        eta=eta,
        g=z((n, n)),
        v1=z((n, n + 1)),
        v2=z((n + 1, n)),
    )


def timed(fn, seconds: float) -> tuple[int, float]:
    fn(1)
    steps, t0 = 0, time.perf_counter()
    batch = 1
    while time.perf_counter() - t0 < seconds:
        fn(batch)
        steps += batch
        batch = min(batch * 2, 64)
    return steps, time.perf_counter() - t0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m validation.shallow_water.bench")
    ap.add_argument("--n", type=int, default=256)
    ap.add_argument(
        "--scheme",
        default="slides",
        help="slides, volume or momentum (old names: course = slides, conservative = volume)",
    )
    ap.add_argument("--seconds", type=float, default=2.0)
    ap.add_argument("--numpy", action="store_true")
    a = ap.parse_args(argv)
    scheme = W.scheme_code(a.scheme)
    s = drop_in_pool(a.n, scheme)
    cells = a.n * a.n
    nbytes = W.bytes_per_cell_step(scheme)  # counted from the kernels (kernels.json)
    copy_n = cells * nbytes // 2 // 4  # floats moved one way
    if a.numpy:
        if scheme == 0:
            # the fastest numpy of the slides step that we have (fast_numpy: same results as
            # step_numpy, bit for bit; test_water.py checks it)
            fast = SlidesNumpy(s)
            run, fields = fast.step, fast.fields
            runner = "numpy (vectorised)"
        else:
            p = s.params()
            st = [s.eta, s.v1, s.v2]

            def run(k):
                for _ in range(k):
                    st[0], st[1], st[2], _ = W.step_numpy(p, s.g, *st)

            fields = lambda: st  # noqa: E731
            runner = "numpy (vectorised, the reference step_numpy)"
        steps, secs = timed(run, a.seconds)
        src, dst = np.ones(copy_n, np.float32), np.zeros(copy_n, np.float32)
        best = min(_t(lambda: np.copyto(dst, src)) for _ in range(5))
        device = f"numpy {np.__version__}"
        finite = bool(np.isfinite(fields()[0]).all())
    else:
        cl = vcl.pyopencl()
        dev = vcl.pocl_device()
        r = W.ClWater(dev, s)
        steps, secs = timed(lambda k: r.step(k), a.seconds)
        prog = dev.build("shallow_water/copy.cl")
        mf = cl.mem_flags
        n4 = max(1, copy_n // 4)
        src = cl.Buffer(dev.context, mf.READ_WRITE, 16 * n4)
        dst = cl.Buffer(dev.context, mf.READ_WRITE, 16 * n4)

        kcopy = cl.Kernel(prog, "copy")
        kcopy.set_args(src, dst)

        def copy():
            cl.enqueue_nd_range_kernel(dev.queue, kcopy, (n4,), None)
            dev.queue.finish()

        copy()
        best = min(_t(copy) for _ in range(5))
        copy_n = 4 * n4
        runner, device = "OpenCL (PoCL)", dev.describe()
        finite = bool(np.isfinite(r.read()["eta"]).all())
    sps = steps / secs
    copy_bw = 2 * 4 * copy_n / best
    print(
        json.dumps(
            {
                "runner": runner,
                "device": device,
                "n": a.n,
                "scheme": W.SCHEMES[scheme],
                "steps": steps,
                "seconds": secs,
                "steps_per_s": sps,
                "mcell_steps_per_s": sps * cells / 1e6,
                "bytes_per_cell_step": nbytes,
                "bandwidth_bytes_per_s": sps * cells * nbytes,
                "copy_bandwidth_bytes_per_s": copy_bw,
                "fraction_of_copy": sps * cells * nbytes / copy_bw,
                "finite": finite,
            }
        )
    )
    return 0


def _t(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


if __name__ == "__main__":
    raise SystemExit(main())
