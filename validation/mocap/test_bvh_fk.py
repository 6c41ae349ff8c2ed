"""FK of the BVH corpus: the Rust core (`pantin mocap fk`) against the independent numpy
reader and FK of validation/mocap/bvh_fk.py, to 1e-4 × skeleton height, every file of
``$PANTIN_SHARED/data/mocap`` (default ``../shared``) except the malformed one, which the
core must reject with a line number."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from validation.common.pantin import pantin_cli
from validation.mocap import bvh_fk

ROOT = Path(__file__).resolve().parents[2]
MALFORMED = "alderson_kick_singleline_TESTONLY.bvh"
TOL = 1e-4  # × skeleton height
#: frames compared per file (spread over the clip)
SAMPLES = 60


def corpus_dir() -> Path:
    shared = Path(os.environ.get("PANTIN_SHARED", ROOT.parent / "shared"))
    d = shared / "data" / "mocap"
    if not (d / "MANIFEST.txt").is_file():
        pytest.fail(f"BVH corpus not found at {d} (set PANTIN_SHARED)", pytrace=False)
    return d


cli = pantin_cli


FILES = sorted(
    p.name for p in (Path(os.environ.get("PANTIN_SHARED", ROOT.parent / "shared")) / "data" / "mocap").glob("*.bvh")
)


def test_corpus_is_there():
    assert len(list(corpus_dir().glob("*.bvh"))) >= 20


@pytest.mark.parametrize("name", [f for f in FILES if f != MALFORMED])
def test_core_fk_matches_numpy(name, report):
    path = corpus_dir() / name
    ref = bvh_fk.read(path.read_text())
    n = ref.values.shape[0]
    stride = max(1, n // SAMPLES)
    out = subprocess.run(
        [cli(), "mocap", "fk", str(path), "--stride", str(stride)], capture_output=True, text=True, check=True
    )
    got = json.loads(out.stdout)
    frames = np.array(got["frames"])
    assert frames.tolist() == list(range(0, n, stride))
    npts = got["joints"] + got["end_sites"]
    assert npts == len(ref.joints) + len(ref.ends)
    core = np.array(got["positions"]).reshape(len(frames), npts, 3)
    want = bvh_fk.fk(ref, frames)
    body = [i for i, j in enumerate(ref.joints) if j.parent >= 0] + list(range(len(ref.joints), npts))
    h = bvh_fk.height(want[:, body if len(body) > 1 else slice(None)])
    err = float(np.abs(core - want).max())
    report(
        f"bvh fk {name:<42} {len(frames):>4} frames × {npts:>3} points, max |core − numpy| {err:.2e} "
        f"(height {h:.3g}, tol {TOL * h:.2e})"
    )
    assert err <= TOL * h, f"{name}: max FK difference {err} > {TOL} × height {h}"


def test_malformed_file_is_rejected_with_a_line_number():
    out = subprocess.run([cli(), "mocap", "info", str(corpus_dir() / MALFORMED)], capture_output=True, text=True)
    assert out.returncode == 1, out
    assert "line 35, column 1" in out.stderr, out.stderr
