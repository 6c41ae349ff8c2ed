"""The pybullet side of the ragdoll benchmark (validation/ragdoll/bullet.py): the ragdoll it
builds from a description in the format of `pantin ragdoll describe` has the description's bodies,
masses, inertias and poses, and a dropped ragdoll comes to rest on the ground, finite and above the
plane, in both formulations. The description is the fixture of validation/ragdoll/fixture.py, made from the
DeepMimic walk (web/public/motions, built by `node scripts/motion-library.mjs`)."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from validation.ragdoll import bullet as rp
from validation.ragdoll import fixture as ragdoll_fixture

ROOT = Path(__file__).resolve().parents[2]
WALK = ROOT / "web" / "public" / "motions" / "walk.bvh"
#: Bullet lets contacts sink (split impulse, 4 solver iterations: ~5–14 mm here); less than half
#: the limbs' radius (0.05 m), so not falling through, m
PENETRATION_M = 0.02
#: at rest after 6 s: every body slower than this (Bullet's ragdolls jitter at a few cm/s with 4
#: iterations; the impact is at 4.4 m/s), m/s
REST_SPEED = 0.2


@pytest.fixture(scope="module")
def desc() -> dict:
    if not WALK.exists():
        pytest.fail(f"{WALK} is missing: run `node scripts/motion-library.mjs`", pytrace=False)
    d = ragdoll_fixture.describe(WALK.read_text(encoding="utf-8"), "walk")
    rp.check_description(d)
    return d


def _world(desc, count, formulation, iterations=10):
    p = rp.new_world(1 / 60, iterations)
    rp.add_ground(p, rp.DEFAULT_FRICTION)
    return p, rp.Ragdolls(p, desc, count, formulation, rp.DEFAULT_FRICTION, rp.DEFAULT_DAMPING)


@pytest.mark.parametrize("formulation", rp.FORMULATIONS)
def test_builder_matches_the_description(desc, formulation):
    p, rag = _world(desc, 4, formulation)
    try:
        nb = len(desc["bodies"])
        assert nb == 13
        assert len(rag.units) == 4 and all(len(u) == nb for u in rag.units)
        assert p.getNumBodies() == 1 + (4 if formulation == "multibody" else 4 * nb)  # + the ground
        masses = [[p.getDynamicsInfo(u, link)[0] for u, link in unit] for unit in rag.units]
        assert sum(masses[0]) == pytest.approx(rp.total_mass(desc), rel=1e-12)
        for unit in rag.units:
            for (u, link), b in zip(unit, desc["bodies"], strict=True):
                info = p.getDynamicsInfo(u, link)
                assert info[0] == pytest.approx(b["mass"], rel=1e-12)
                assert np.allclose(info[2], b["inertia"], rtol=1e-9)
        # the poses are the description's, lifted 1 m and moved onto the 1.5 m grid
        poses = rag.poses()
        ref = np.array([b["position"] for b in desc["bodies"]])
        for r in range(4):
            d = poses[r, :, :3] - ref
            assert np.allclose(d - d[0], 0, atol=1e-9), "a ragdoll is not rigidly moved"
            assert d[0, 1] == pytest.approx(rp.DROP_HEIGHT_M, abs=1e-9)
        offs = sorted((poses[r, 0, 0] - ref[0, 0], poses[r, 0, 2] - ref[0, 2]) for r in range(4))
        assert np.allclose(np.diff([o[0] for o in offs])[[1]], rp.GRID_SPACING_M)
        for r in range(4):
            for i, b in enumerate(desc["bodies"]):
                q = np.asarray(b["rotation"])
                assert min(np.abs(poses[r, i, 3:] - q).max(), np.abs(poses[r, i, 3:] + q).max()) < 1e-9
        # the capsules lie along the bodies' +Y: the lowest point of the first ragdoll
        lowest = min(
            b["position"][1] - abs(rp.qrot(b["rotation"], [0, 1, 0])[1]) * b["half_height"] - b["radius"]
            for b in desc["bodies"]
        )
        aabb_low = min(p.getAABB(u, link)[0][1] for u, link in rag.units[0])
        assert aabb_low == pytest.approx(lowest + rp.DROP_HEIGHT_M, abs=0.05)  # Bullet's AABB margins
    finally:
        p.disconnect()


@pytest.mark.parametrize("formulation", rp.FORMULATIONS)
def test_a_dropped_ragdoll_comes_to_rest_on_the_ground(desc, formulation, report):
    p, rag = _world(desc, 1, formulation, iterations=4)
    try:
        for _ in range(360):  # 6 s at 60 Hz (a free foot of the maximal one spins for 5 s)
            p.stepSimulation()
        poses = rag.poses()
        assert np.all(np.isfinite(poses))
        low = rag.lowest_point()
        assert low > -PENETRATION_M, f"sank {-low:.3f} m into the ground"
        assert low < 0.02, f"does not touch the ground: lowest point at {low:.3f} m"
        speeds = []
        for u, link in rag.units[0]:
            v = p.getBaseVelocity(u)[0] if link < 0 else p.getLinkState(u, link, computeLinkVelocity=1)[6]
            speeds.append(math.dist(v, (0, 0, 0)))
        assert max(speeds) < REST_SPEED, f"still moving at {max(speeds):.3f} m/s after 6 s"
        worst = 0.0  # hinge limit violation (multibody only: pybullet's constraints have no limits)
        if formulation == "multibody":
            for j in desc["joints"]:
                if j["kind"] == "hinge":
                    lo, hi = j["limits"]["hinge"]
                    a = p.getJointState(rag.units[0][0][0], rag.units[0][j["child"]][1])[0]
                    worst = max(worst, lo - a, a - hi)
        report(
            f"pybullet {formulation}: DeepMimic walk ragdoll at rest after 6 s, lowest point {low * 1e3:.1f} mm, "
            f"max speed {max(speeds):.4f} m/s, worst hinge limit violation {worst:.2f} rad"
        )
    finally:
        p.disconnect()


def test_cli_prints_the_bench_fields(desc, tmp_path):
    f = tmp_path / "walk.json"
    f.write_text(json.dumps(desc), encoding="utf-8")
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "validation",
            "ragdoll",
            "bench",
            "--describe",
            str(f),
            "--count",
            "2",
            "--seconds",
            "0.5",
            "--formulation",
            "impulse",
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    )
    r = json.loads(out.stdout)
    assert {"ms_per_step", "count", "bodies", "formulation", "iterations", "steps", "hash"} <= r.keys()
    assert (r["count"], r["bodies"], r["formulation"], r["iterations"], r["steps"]) == (2, 26, "maximal", 4, 30)
    assert r["ms_per_step"] > 0 and math.isfinite(r["ms_per_step"])


def test_a_description_that_breaks_the_contract_is_refused(desc):
    bad = json.loads(json.dumps(desc))
    bad["joints"][3]["parent"] = 0  # not the child's parent
    with pytest.raises(ValueError, match="not the child's parent"):
        rp.check_description(bad)
    bad = json.loads(json.dumps(desc))
    bad["bodies"][2]["mass"] = float("nan")
    with pytest.raises(ValueError, match="non-finite"):
        rp.check_description(bad)


@pytest.mark.parametrize("formulation", rp.FORMULATIONS)
def test_bodies_in_any_order(desc, formulation):
    """A description whose bodies are listed children first still builds, each body in place
    (pybullet numbers a multibody's links depth first whatever the order given)."""
    n = len(desc["bodies"])
    perm = list(reversed(range(n)))  # new index k holds old body perm[k]
    new_of = {old: k for k, old in enumerate(perm)}
    d = json.loads(json.dumps(desc))
    d["bodies"] = [dict(desc["bodies"][old], parent=new_of.get(desc["bodies"][old]["parent"], -1)) for old in perm]
    for j in d["joints"]:
        j["parent"], j["child"] = new_of[j["parent"]], new_of[j["child"]]
    rp.check_description(d)
    p, rag = _world(d, 2, formulation)
    try:
        poses = rag.poses()
        ref = np.array([b["position"] for b in d["bodies"]])
        for r in range(2):
            off = poses[r, :, :3] - ref
            assert np.allclose(off, off[0], atol=1e-9)
        assert sum(p.getDynamicsInfo(u, link)[0] for u, link in rag.units[0]) == pytest.approx(
            rp.total_mass(desc), rel=1e-12
        )
    finally:
        p.disconnect()
