"""The committed shallow-water scenarios and their golden results.

``python -m validation.shallow_water.scenarios`` rewrites
``validation/shallow_water/scenarios/*.json`` (+ .npy fields) and the golden fields
``validation/shallow_water/scenarios/golden/<name>/<scheme>/step_<n>/`` that
the OpenCL oracle produces for each scheme after each checkpoint (1, 10, 200 steps).
``core-rs/tests/water_oracle.rs`` (native wgpu) and ``tests/shallow_water.spec.ts`` (browser
WGSL) compare against these files; ``validation/shallow_water/test_water.py`` checks that the oracle
still reproduces them, so they cannot go stale silently.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np

from ..common import cl as vcl
from . import water as W

SCENARIOS = Path(__file__).resolve().parent / "scenarios"
GOLDEN = SCENARIOS / "golden"
CHECKPOINTS = [1, 10, 200]


def _grid(nx, ny, dx):
    jj, ii = np.meshgrid(np.arange(ny), np.arange(nx), indexing="ij")
    return (ii + 0.5) * dx, (jj + 0.5) * dx


def scenarios() -> dict[str, W.Scenario]:
    out = {}
    # a drop in a pool over a submerged bump
    nx, ny, dx = 32, 24, 0.1
    x, y = _grid(nx, ny, dx)
    g = 0.3 * np.exp(-((x - 1.6) ** 2 + (y - 1.2) ** 2) / 0.2)
    eta = np.maximum(1.0 + 0.1 * np.exp(-((x - 1.0) ** 2 + (y - 0.8) ** 2) / 0.05) - g, 0)
    out["drop_bump"] = W.Scenario(nx=nx, ny=ny, dx=dx, dt=0.01, eta=eta.astype(np.float32), g=g.astype(np.float32))
    # a dam break onto shallow water, with arbitrary initial velocities
    nx, ny, dx = 40, 16, 0.1
    x, y = _grid(nx, ny, dx)
    rng = np.random.default_rng(3)
    eta = np.where(x < 1.3, 1.0, 0.2)
    v1 = 0.05 * rng.standard_normal((ny, nx + 1))
    v1[:, 0] = v1[:, -1] = 0
    v2 = 0.05 * rng.standard_normal((ny + 1, nx))
    v2[0, :] = v2[-1, :] = 0
    out["dam_break"] = W.Scenario(
        nx=nx,
        ny=ny,
        dx=dx,
        dt=0.008,
        eta=eta.astype(np.float32),
        g=np.zeros((ny, nx), np.float32),
        v1=v1.astype(np.float32),
        v2=v2.astype(np.float32),
    )
    # a high lake floods a dry valley with an island
    nx, ny, dx = 32, 32, 0.1
    x, y = _grid(nx, ny, dx)
    g = 0.4 * np.abs(y - 1.6) / 1.6 + 0.5 * np.exp(-((x - 2.2) ** 2 + (y - 1.6) ** 2) / 0.08)
    eta = np.where(x < 0.8, np.maximum(0.6 - g, 0), 0.0)
    out["flood_island"] = W.Scenario(nx=nx, ny=ny, dx=dx, dt=0.008, eta=eta.astype(np.float32), g=g.astype(np.float32))
    # waves from a drop leave through open sides; a shore rises out of the water in one corner
    # (dry cells on two sides) and the water starts moving
    nx, ny, dx = 36, 21, 0.1
    x, y = _grid(nx, ny, dx)
    g = 0.9 * np.clip((x - 2.4) / 1.2 + (y - 1.2) / 0.9, 0, None) ** 2
    eta = np.maximum(0.8 + 0.15 * np.exp(-((x - 1.2) ** 2 + (y - 1.0) ** 2) / 0.08) - g, 0)
    rng = np.random.default_rng(5)
    v1 = 0.05 * rng.standard_normal((ny, nx + 1))
    v2 = 0.05 * rng.standard_normal((ny + 1, nx))
    out["wave_open"] = W.Scenario(
        nx=nx,
        ny=ny,
        dx=dx,
        dt=0.01,
        boundary=1,
        eta=eta.astype(np.float32),
        g=g.astype(np.float32),
        v1=v1.astype(np.float32),
        v2=v2.astype(np.float32),
    )
    for s in out.values():
        s.steps = CHECKPOINTS[-1]
        s.checkpoints = CHECKPOINTS
        for k in ("v1", "v2"):
            if getattr(s, k) is None:
                setattr(s, k, np.zeros(W.field_shapes(s.nx, s.ny)[k], np.float32))
    return out


def golden_dir(name: str, scheme: str) -> Path:
    return GOLDEN / name / scheme


def write_all() -> None:
    dev = vcl.pocl_device()
    SCENARIOS.mkdir(exist_ok=True)
    if GOLDEN.exists():
        shutil.rmtree(GOLDEN)
    for name, s in scenarios().items():
        W.save_scenario(SCENARIOS / f"{name}.json", s)
        s = W.load_scenario(SCENARIOS / f"{name}.json")
        for scheme in W.SCHEMES:
            res, _ = W.run_cl(dev, s.with_scheme(scheme), CHECKPOINTS)
            for n, f in res.items():
                d = golden_dir(name, scheme) / f"step_{n}"
                d.mkdir(parents=True)
                for k in ("eta", "v1", "v2"):
                    np.save(d / f"{k}.npy", f[k])
        print(f"{name}: {s.nx}×{s.ny}, goldens for {', '.join(W.SCHEMES)} at {CHECKPOINTS}")


if __name__ == "__main__":
    write_all()
