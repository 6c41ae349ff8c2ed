"""Cloth: the numpy reference (validation/cloth/reference.py) against the Rust core through
`pantin cloth step`, to 1e-5: spring forces, one PBD step, one XPBD step."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

from validation.cloth import reference as ref
from validation.common.pantin import pantin_cli

ROOT = Path(__file__).resolve().parents[2]
TOL = 1e-5


cli = pantin_cli


BASE = {
    "nx": 7,
    "ny": 5,
    "size": 0.6,
    "height": 0.02,
    "pin": 1,
    "mass": 0.35,
    "g": 9.81,
    "k": 30.0,
    "nu": 0.07,
    "bending": 0.3,
    "air": 0.4,
    "wind_x": 1.5,
    "wind_y": 0.0,
    "wind_z": -0.5,
    "dt": 1 / 120,
    "iterations": 6,
    "stiffness": 0.8,
    "stiffness_correction": 1,
    "compliance": 1e-4,
    "substeps": 3,
    "damping": 0.1,
    "ground": 1,
    "response": 1,
    "restitution": 0.4,
    "friction": 0.3,
    "sphere": 0,
    "capsule": 0,
    "self_collision": 0,
}


def state(seed: int):
    """A deformed, moving cloth near the ground (some particles will cross y = 0)."""
    rng = np.random.default_rng(seed)
    nx, ny = BASE["nx"], BASE["ny"]
    s = BASE["size"] / (max(nx, ny) - 1)
    r, c = np.divmod(np.arange(nx * ny), nx)
    x = np.stack([(c - (nx - 1) / 2) * s, np.full(nx * ny, BASE["height"]), (r - (ny - 1) / 2) * s], axis=1)
    x += 0.01 * rng.standard_normal(x.shape)
    v = 0.5 * rng.standard_normal(x.shape)
    v[:, 1] -= 1.0
    w = ref.inverse_masses(BASE)
    x[w == 0] = np.stack([(c - (nx - 1) / 2) * s, np.full(nx * ny, BASE["height"]), (r - (ny - 1) / 2) * s], axis=1)[
        w == 0
    ]
    v[w == 0] = 0.0
    # what the core will hold: f32
    return x.astype(np.float32).astype(float), v.astype(np.float32).astype(float)


def run_cli(tmp_path: Path, solver: str, x, v, extra=None) -> dict:
    params = dict(BASE, **(extra or {}))
    f = tmp_path / f"state_{solver}.json"
    f.write_text(json.dumps({"params": params, "x": x.ravel().tolist(), "v": v.ravel().tolist()}))
    out = subprocess.run(
        [str(cli()), "cloth", "step", "--state", str(f), "--solver", solver], capture_output=True, text=True, check=True
    )
    return json.loads(out.stdout)


def test_links_match_the_documented_order(tmp_path):
    x, v = state(1)
    got = run_cli(tmp_path, "pbd", x, v)
    i, j, rest, kind = ref.build_links(BASE["nx"], BASE["ny"], BASE["size"])
    assert got["links"]["i"] == i.tolist()
    assert got["links"]["j"] == j.tolist()
    assert got["links"]["kind"] == kind.tolist()
    np.testing.assert_allclose(got["links"]["rest"], rest, rtol=1e-6)


@pytest.mark.parametrize("nx,ny", [(7, 5), (2, 9), (12, 12)])
def test_colours_are_independent_and_cover_every_link(nx, ny):
    """No two links of one colour share a particle, so the order inside a colour cannot matter;
    together the colours hold every structural, shear and bending link once."""
    cols = ref.build_colours(nx, ny, 1.0)
    for col in cols:
        ends = [p for (i, j, _, _) in col for p in (i, j)]
        assert len(ends) == len(set(ends))
    links = {(i, j) for col in cols for (i, j, _, _) in col}
    assert len(links) == sum(len(c) for c in cols)
    want = ny * (nx - 1) + (ny - 1) * nx + 2 * (nx - 1) * (ny - 1) + ny * max(0, nx - 2) + max(0, ny - 2) * nx
    assert len(links) == want


def test_spring_forces_match_slide_8(tmp_path, report):
    x, v = state(2)
    got = run_cli(tmp_path, "pbd", x, v)
    links = ref.build_links(BASE["nx"], BASE["ny"], BASE["size"])
    want = ref.spring_forces(BASE, links, x, v)
    f = np.array(got["forces"]).reshape(-1, 3)
    err = np.abs(f - want).max() / max(1.0, np.abs(want).max())
    report(f"cloth spring forces: max |Δf|/max(1,|f|) = {err:.2e} (|f| up to {np.abs(want).max():.3g} N)")
    assert np.abs(want).max() > 1.0  # the state is deformed: forces are not trivially zero
    assert err < TOL


@pytest.mark.parametrize("solver", ["pbd", "xpbd"])
def test_one_step_matches_the_reference(tmp_path, solver, report):
    x, v = state(3)
    got = run_cli(tmp_path, solver, x, v)
    links = ref.build_links(BASE["nx"], BASE["ny"], BASE["size"])
    step = ref.pbd_step if solver == "pbd" else ref.xpbd_step
    xw, vw = step(BASE, links, x, v)
    xg = np.array(got["x"]).reshape(-1, 3)
    vg = np.array(got["v"]).reshape(-1, 3)
    ex = np.abs(xg - xw).max()
    ev = np.abs(vg - vw).max() * BASE["dt"]  # velocity error as a position error over dt
    report(f"cloth {solver} step vs numpy: max |Δx| = {ex:.2e} m, max |Δv|·dt = {ev:.2e} m")
    # the step did something: particles moved, some hit the ground
    assert np.abs(xw - x).max() > 1e-3
    assert (x[:, 1] + BASE["dt"] * v[:, 1] < 0).any()
    assert (xg[:, 1] >= 0).all()
    assert ex < TOL and ev < TOL
