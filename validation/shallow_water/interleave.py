"""Variants of the shallow-water step side by side in one process, interleaved (not part of
``npm run bench``; used for docs/benchmarks.md "shallow_water"):

    python -m validation.shallow_water.interleave --n 256 [--rounds 5] [--scheme slides]
        [--wg 64x4] VARIANT...

VARIANT is ``cl:new`` (kernels-cl/shallow_water/water.cl of the working tree), ``cl:<rev>``
(water.cl of a git revision), ``cl:/path/file.cl``, ``plain`` (plain_slides.cl: a
straightforward OpenCL port of the slides' step, the comparison point; ``plain:/path/file.cl``
another file with its kernels), ``numpy``
(``water.step_numpy``, the readable reference) or ``numpy-fast`` (``fast_numpy``, the
benchmark's). Each round runs every variant for about ``--seconds`` on the drop in a pool of
the benchmark, in turn; the output is, per variant, ms per step (the fastest round's wall time,
the median, and the fastest round's process CPU time, all threads), per pass for the OpenCL
ones (PoCL's profiling, fastest round), and the largest difference of its fields from the
first variant's after ``--check`` steps from the start. ``--wg`` launches the ``cl:`` variants' grid
kernels with another local size (what kernels.json declares is the default).
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import time
from pathlib import Path

import numpy as np

from ..common import cl as vcl
from . import water as W
from .bench import drop_in_pool
from .fast_numpy import SlidesNumpy

ROOT = Path(__file__).resolve().parents[2]
PLAIN = Path(__file__).with_name("plain_slides.cl")


class _Cl:
    def __init__(self, dev, s, source, wg):
        self.r = W.ClWater(dev, s, water_cl=source)
        if wg:
            wx, wy = wg
            for name, (e, kernel, args) in self.r.kernels.items():
                if e["dispatch"] == "grid":
                    self.r.kernels[name] = (e | {"workgroup_size": [wx, wy, 1]}, kernel, args)
        self.passes = {}

    def step(self, k):
        self.r.step(k)

    def profile(self):
        for name in self.r.passes:
            ev = self.r._enqueue(name)
            ev.wait()
            ms = (ev.profile.end - ev.profile.start) * 1e-6
            self.passes[name] = min(self.passes.get(name, ms), ms)

    def fields(self):
        f = self.r.read()
        return f["eta"], f["v1"], f["v2"]


class _Plain:
    """Host of plain_slides.cl: six launches per step, each over exactly its cells or faces,
    local size left to PoCL."""

    def __init__(self, dev, s, path):
        cl = vcl.pyopencl()
        self.cl, self.q = cl, dev.queue
        prog = cl.Program(dev.context, path.read_text(encoding="utf-8")).build(options=vcl.BUILD_OPTIONS)
        mf = cl.mem_flags
        flags = mf.READ_WRITE | mf.COPY_HOST_PTR
        buf = lambda a: cl.Buffer(dev.context, flags, hostbuf=np.ascontiguousarray(a, np.float32))  # noqa: E731
        self.shapes = W.field_shapes(s.nx, s.ny)
        g, eta, v1, v2 = buf(s.g), buf(s.eta), buf(s.v1), buf(s.v2)
        eta2, v1b, v2b = buf(s.eta), buf(s.v1), buf(s.v2)
        # kept here: a kernel's arguments do not keep its buffers alive
        self.bufs = {"eta": eta, "v1": v1, "v2": v2, "g": g, "eta2": eta2, "v1b": v1b, "v2b": v2b}
        nx, ny, f = np.int32(s.nx), np.int32(s.ny), np.float32
        dx, dt, a = f(s.dx), f(s.dt), f(s.gravity)
        sdt = dt / dx
        self.launches = []
        for name, size, args in (
            ("advect_eta", (s.nx, s.ny), (nx, ny, sdt, eta, v1, v2, eta2)),
            ("advect_v1", (s.nx + 1, s.ny), (nx, ny, sdt, v1, v2, v1b)),
            ("advect_v2", (s.nx, s.ny + 1), (nx, ny, sdt, v1, v2, v2b)),
            ("height", (s.nx, s.ny), (nx, dx, dt, eta2, v1b, v2b, eta)),
            ("velocity_v1", (s.nx + 1, s.ny), (nx, dx, dt, a, g, eta, v1b, v1)),
            ("velocity_v2", (s.nx, s.ny + 1), (nx, ny, dx, dt, a, g, eta, v2b, v2)),
        ):
            k = cl.Kernel(prog, name)
            k.set_args(*args)
            self.launches.append((name, k, size))
        self.passes = {}

    def step(self, k):
        for _ in range(k):
            for _name, kernel, size in self.launches:
                self.cl.enqueue_nd_range_kernel(self.q, kernel, size, None)
        self.q.finish()

    def profile(self):
        for name, kernel, size in self.launches:
            ev = self.cl.enqueue_nd_range_kernel(self.q, kernel, size, None)
            ev.wait()
            ms = (ev.profile.end - ev.profile.start) * 1e-6
            self.passes[name] = min(self.passes.get(name, ms), ms)

    def fields(self):
        out = []
        for name in ("eta", "v1", "v2"):
            a = np.empty(self.shapes[name], np.float32)
            self.cl.enqueue_copy(self.q, a, self.bufs[name])
            out.append(a)
        return tuple(out)


class _Numpy:
    def __init__(self, s):
        self.p, self.g = s.params(), s.g
        self.f = (s.eta.copy(), s.v1.copy(), s.v2.copy())
        self.passes = {}

    def step(self, k):
        for _ in range(k):
            self.f = W.step_numpy(self.p, self.g, *self.f)[:3]

    def profile(self):
        pass

    def fields(self):
        return self.f


class _FastNumpy(_Numpy):
    def __init__(self, s):
        self.r = SlidesNumpy(s)
        self.passes = {}

    def step(self, k):
        self.r.step(k)

    def fields(self):
        return self.r.fields()


def _variant(spec: str, s: W.Scenario, wg):
    if spec == "numpy":
        return _Numpy(s)
    if spec == "numpy-fast":
        return _FastNumpy(s)
    dev = vcl.pocl_device()
    if spec == "plain" or spec.startswith("plain:"):
        if s.scheme != 0:
            raise SystemExit("plain: the slides scheme only")
        return _Plain(dev, s, Path(spec[6:]) if spec.startswith("plain:") else PLAIN)
    if spec.startswith("cl:"):
        what = spec[3:]
        if what == "new":
            source = None
        elif what.startswith("/"):
            source = Path(what).read_text(encoding="utf-8")
        else:
            source = subprocess.run(
                ["git", "show", f"{what}:kernels-cl/shallow_water/water.cl"],
                cwd=ROOT,
                check=True,
                capture_output=True,
                text=True,
            ).stdout
        return _Cl(dev, s, source, wg)
    raise SystemExit(f"unknown variant {spec!r} (cl:new, cl:<rev>, cl:/path.cl, plain, numpy, numpy-fast)")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m validation.shallow_water.interleave")
    ap.add_argument("--n", type=int, default=256)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--seconds", type=float, default=0.3, help="per variant and round")
    ap.add_argument("--scheme", default="slides")
    ap.add_argument("--wg", help="local size XxY of the cl: variants' grid kernels")
    ap.add_argument("--check", type=int, default=20, help="steps after which the fields are compared")
    ap.add_argument("variants", nargs="+")
    a = ap.parse_args(argv)
    s = drop_in_pool(a.n, W.scheme_code(a.scheme))
    wg = tuple(int(x) for x in a.wg.split("x")) if a.wg else None
    runs = {v: _variant(v, s, wg) for v in a.variants}
    steps = {}
    for v, r in runs.items():  # warm-up (kernel compilation) and the steps per round
        t0 = time.perf_counter()
        r.step(1)
        steps[v] = max(1, int(a.seconds / max(time.perf_counter() - t0, 1e-6)))
    wall = {v: [] for v in runs}
    cpu = {v: [] for v in runs}
    for _ in range(a.rounds):
        for v, r in runs.items():
            k = steps[v]
            c0, t0 = time.process_time(), time.perf_counter()
            r.step(k)
            wall[v].append((time.perf_counter() - t0) / k)
            cpu[v].append((time.process_time() - c0) / k)
            r.profile()
    # the fields after the same steps from the start, on fresh runners
    fields = {}
    for v in a.variants:
        r = _variant(v, s, wg)
        r.step(a.check)
        fields[v] = [f.astype(np.float64) for f in r.fields()]
    ref = fields[a.variants[0]]
    load = " ".join(Path("/proc/loadavg").read_text().split()[:3])
    print(f"{a.n}² {a.scheme}, {a.rounds} rounds, load average {load}; fields compared after {a.check} steps")
    for v, r in runs.items():
        diff = max(float(np.abs(x - y).max()) for x, y in zip(fields[v], ref, strict=True))
        passes = ", ".join(f"{p} {ms:.2f}" for p, ms in r.passes.items())
        print(
            f"  {v:<14} {min(wall[v]) * 1e3:8.2f} ms/step (median {statistics.median(wall[v]) * 1e3:.2f}, "
            f"cpu {min(cpu[v]) * 1e3:.2f}); max |diff| vs {a.variants[0]} {diff:.1e}"
            + (f"; passes ms: {passes}" if passes else "")
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
