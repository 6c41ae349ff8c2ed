"""The distance matrix of two CMU walks (``$PANTIN_SHARED/data/mocap``): the core's
(`pantin motion_graph matrix`, float64 .npy) against :mod:`.distance` on the numpy FK of
validation/mocap/bvh_fk.py, to 1e-9 m² on D/W, and spot checks by a weighted 2D Kabsch
alignment; a known ground-plane motion recovered by the Kabsch alignment itself."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from validation.common.pantin import pantin_cli
from validation.mocap import bvh_fk
from validation.motion_graph import distance

ROOT = Path(__file__).resolve().parents[2]
FILES = ["cmu_02_01_walk.bvh", "cmu_12_01_walk.bvh"]
#: CMU's ASF unit: 1/0.45 inch
CMU_M = 0.0254 / 0.45
K = 40  # 1/3 s at 120 Hz
TOL = 1e-9  # m², on D/W (the squared RMS)


def corpus_dir() -> Path:
    shared = Path(os.environ.get("PANTIN_SHARED", ROOT.parent / "shared"))
    d = shared / "data" / "mocap"
    if not (d / "MANIFEST.txt").is_file():
        pytest.fail(f"BVH corpus not found at {d} (set PANTIN_SHARED)", pytrace=False)
    return d


def positions(path: Path) -> np.ndarray:
    """Joint world positions (frames, joints, 3) in metres, a leading rest-pose frame dropped as
    the core documents (its largest joint jump to the next frame over 10× the median)."""
    m = bvh_fk.read(path.read_text())
    p = bvh_fk.fk(m)[:, : len(m.joints)] * CMU_M
    jumps = np.linalg.norm(np.diff(p, axis=0), axis=-1).max(axis=1)
    if jumps[0] > 10 * np.sort(jumps)[len(jumps) // 2]:
        p = p[1:]
    return p


@pytest.fixture(scope="module")
def core(tmp_path_factory):
    out = tmp_path_factory.mktemp("mg") / "distance.npy"
    args = [str(pantin_cli()), "motion_graph", "matrix", "--fps", "0", "--window", str(K), "--out", str(out)]
    for f in FILES:
        args += ["--bvh", str(corpus_dir() / f)]
    run = subprocess.run(args, capture_output=True, text=True, check=True)
    return json.loads(run.stdout), np.load(out)


def test_core_matrix_matches_numpy(core, report):
    info, d = core
    assert info["k"] == K and info["unit"] == "cmu" and abs(info["scale"] - CMU_M) < 1e-15
    clouds = [positions(corpus_dir() / f) for f in FILES]
    assert [c["frames"] for c in info["clips"]] == [len(c) for c in clouds]
    w = np.array(info["weights"])
    assert np.all(w == 1.0)
    off = [c["first_window"] for c in info["clips"]] + [info["size"]]
    assert d.shape == (info["size"], info["size"])
    worst = 0.0
    for i, a in enumerate(clouds):
        for j, b in enumerate(clouds):
            ref = distance.matrix(a, b, w, K)
            got = d[off[i] : off[i + 1], off[j] : off[j + 1]]
            assert got.shape == ref.shape
            worst = max(worst, float(np.abs(got**2 - ref**2).max()))
    report(f"motion_graph matrix {d.shape[0]}² windows of {K}: max |ΔD/W| core − numpy {worst:.2e} m² (tol {TOL})")
    assert worst < TOL
    assert np.abs(np.diag(d)).max() < 1e-6
    assert np.array_equal(d, d.T)


def test_spot_checks_by_kabsch(core, report):
    info, d = core
    clouds = [positions(corpus_dir() / f) for f in FILES]
    w = np.array(info["weights"])
    off = [c["first_window"] for c in info["clips"]]
    rng = np.random.default_rng(14)
    worst = 0.0
    for _ in range(40):
        i, j = rng.integers(0, 2, size=2)
        a0 = int(rng.integers(0, len(clouds[i]) - K + 1))
        b0 = int(rng.integers(0, len(clouds[j]) - K + 1))
        a = clouds[i][a0 : a0 + K].reshape(-1, 3)
        b = clouds[j][b0 : b0 + K].reshape(-1, 3)
        rms, _, _ = distance.kabsch(a, b, np.tile(w, K))
        worst = max(worst, abs(rms**2 - d[off[i] + a0, off[j] + b0] ** 2))
    report(f"motion_graph Kabsch spot checks: max |ΔD/W| {worst:.2e} m²")
    assert worst < TOL


def test_kabsch_recovers_a_known_motion():
    rng = np.random.default_rng(3)
    for theta in np.linspace(-3.1, 3.1, 13):
        b = rng.normal(size=(50, 3))
        c, s = np.cos(theta), np.sin(theta)
        r = np.array([[c, s], [-s, c]])  # (x, z) ↦ (x c + z s, −x s + z c)
        a = b.copy()
        a[:, [0, 2]] = b[:, [0, 2]] @ r.T + [1.5, -2.0]
        rms, got, t = distance.kabsch(a, b, np.ones(50))
        assert rms < 1e-12 and np.allclose(got, r) and np.allclose(t, [1.5, -2.0])
