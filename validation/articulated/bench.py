"""pybullet's forward simulation of the articulated chapter's chains, for the chapter's
benchmark: the mechanism of ``pantin articulated dynamics --mechanism chain:N --states 1`` (its
model) built from a URDF by :class:`validation.articulated.bullet.BulletMechanism` (any N:
pybullet's createMultiBody stops at 127 links), fixed base, no collision shape at all (so no
contact), passive joints (no damping, no motor), the model's gravity, stepped with
``stepSimulation`` at ``setTimeStep(dt)``, no sub-steps and 0 solver iterations (there is no
constraint to solve).

Each row starts from rest with the root joint turned by ``--angle`` (1 rad, about its hinge axis,
or about the root body's z for a ball joint; the start of ``pantin articulated run``), built into
the model (the root's zero pose turned) so that no reset command is needed. A repeat builds the
multibody afresh (outside the timing) and times ``steps`` steps in one ``time.perf_counter``
span; a row keeps the best of ``repeats``. Two ways to step, both timed where both work:

- ``api``: the multibody as pybullet's API builds it, its default motors switched off (a
  switched-off motor makes no solver row). Only for a model that fits pybullet's API arrays
  (128 positions and velocities, the fixed base's 7 and 6 first: up to 121 hinges or 30 ball
  joints): past them the motors cannot be switched off, and each motor left on costs the solver
  an O(n) row every step even at 0 iterations (an n = 200 hinge chain: ~4 ms a step instead of
  ~0.3), see bullet.py.
- ``loadBullet``: the same multibody saved by ``saveBullet`` before its first step and loaded
  into a fresh world by ``loadBullet``, which rebuilds it without pybullet's motors (and without
  a body id: pybullet then reads nothing of it, so its state is not checked, and it keeps
  btMultiBody's default damping 0.04, which btMultiBody's serialisation does not carry: the same
  arithmetic, a slightly different motion). Where both run they time the same within noise.

``ms_per_step`` is the ``api`` time where it runs, else the ``loadBullet`` one (``path`` says
which). ``mass_matrix_ms``: one ``calculateMassMatrix`` call (best over the steps' count of
calls, at zero coordinates; for ball chains pybullet's answer is wrong, see bullet.py, the cost is
that of the same algorithm), where the model fits the API. The timings include pybullet's own
per-step overhead (command processing, its joint-damping loop, the empty collision pipeline).
"""

from __future__ import annotations

import copy
import tempfile
import time
from pathlib import Path

import numpy as np

from . import bullet as ab

#: the root joint's start angle (rad), as ``pantin articulated run``'s default --angle
ROOT_ANGLE = 1.0


def released(model: dict, angle: float) -> dict:
    """The model with its root joint's zero pose turned by ``angle`` (about its hinge axis, or
    about the root body's z for a ball joint): built so, it starts from rest at that angle
    without a reset command (which pybullet mishandles past its API arrays, see bullet.py)."""
    m = copy.deepcopy(model)
    root = m["bodies"][0]
    axis = root["axis"] if root["joint"] == "hinge" else [0.0, 0.0, 1.0]
    r = ab.quat_matrix(root["rotation"]) @ ab.axis_angle_matrix(axis, angle)
    root["rotation"] = ab.matrix_quat(r).tolist()
    return m


def _time_steps(p, steps: int) -> float:
    t0 = time.perf_counter()
    for _ in range(steps):
        p.stepSimulation()
    return time.perf_counter() - t0


def _time_loaded(path: Path, gravity, steps: int, dt: float) -> float:
    """``steps`` steps of the multibody of a .bullet file, loaded into a fresh world."""
    p = ab.connect(dt, 0)
    try:
        p.setGravity(*(float(g) for g in gravity))
        p.loadBullet(str(path))
        return _time_steps(p, steps)
    finally:
        p.disconnect()


def bench_row(model: dict, steps: int, dt: float, repeats: int = 3, angle: float = ROOT_ANGLE) -> dict:
    """One row: the best of ``repeats`` timings of ``steps`` steps through pybullet's API (when
    the model fits its arrays) and through a .bullet file (always), see the module."""
    if steps < 1 or dt <= 0 or repeats < 1:
        raise ValueError("articulated bench: steps, dt and repeats must be positive")
    api = loaded = mm = float("inf")
    start = released(model, angle)
    with tempfile.TemporaryDirectory() as tmp:
        saved = Path(tmp) / "mechanism.bullet"
        for k in range(repeats):
            with ab.BulletMechanism(start, dt=dt, iterations=0, builder="urdf") as bm:
                if k == 0:
                    bm.p.saveBullet(str(saved))  # before any step: the released pose, at rest
                fits = bm.fits_api
                if not fits:
                    continue
                p, uid = bm.p, bm.uid
                api = min(api, _time_steps(p, steps))
                if not all(np.all(np.isfinite(pos)) for pos, _ in bm.com_frames()):
                    raise RuntimeError("articulated bench: the pybullet chain blew up (non-finite state)")
                zero = [0.0] * model["nv"]  # the tree's coordinates: angles, Euler angles
                t0 = time.perf_counter()
                for _ in range(steps):
                    p.calculateMassMatrix(uid, zero)
                mm = min(mm, time.perf_counter() - t0)
        for _ in range(repeats):
            loaded = min(loaded, _time_loaded(saved, model["gravity"], steps, dt))
    return {
        "n": len(model["bodies"]),
        "joint": model["bodies"][0]["joint"],
        "nv": model["nv"],
        "ms_per_step": (api if fits else loaded) * 1e3 / steps,
        "path": "api" if fits else "loadBullet",
        "ms_per_step_api": api * 1e3 / steps if fits else None,
        "ms_per_step_loadbullet": loaded * 1e3 / steps,
        "mass_matrix_ms": mm * 1e3 / steps if fits else None,
        "steps": steps,
        "dt": dt,
        "repeats": repeats,
    }


def bench(
    cli: Path,
    mechanism: str,
    joint: str,
    ns: list[int],
    steps: int,
    dt: float,
    repeats: int = 3,
    angle: float = ROOT_ANGLE,
) -> dict:
    """One row per N of ``ns``, the model of the CLI's ``{mechanism}:{N}``."""
    rows = []
    for n in ns:
        d = ab.dynamics_from_cli(cli, f"{mechanism}:{n}", joint, states=1)
        rows.append(bench_row(d["model"], steps, dt, repeats, angle))
    return {"engine": ab.engine(), "mechanism": mechanism, "rows": rows}
