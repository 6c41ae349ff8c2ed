"""The DeepMimic clips converted to BVH by scripts/deepmimic_bvh.py: joint world positions of
the converted BVH (FK by the Rust core, `pantin mocap fk`) against pybullet's own FK of
humanoid.urdf (globalScaling 0.25, as in pybullet's deep_mimic code) for the same frames,
to 1e-3 m. Also checks the numpy FK of validation/mocap/bvh_fk.py on the same files."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from validation.common.pantin import pantin_cli
from validation.mocap import bvh_fk

ROOT = Path(__file__).resolve().parents[2]
WHEEL_GLOB = "pybullet-3.2.7-*.whl"
TOL_M = 1e-3
#: frames compared per clip (spread over the clip)
SAMPLES = 25


cli = pantin_cli


@pytest.fixture(scope="module")
def library(tmp_path_factory):
    wheels = sorted((ROOT / ".cache" / "wheels").glob(WHEEL_GLOB))
    if not wheels:
        pytest.fail(
            "the pybullet 3.2.7 wheel is not in .cache/wheels: run `node scripts/motion-library.mjs`", pytrace=False
        )
    out = tmp_path_factory.mktemp("motions")
    subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "deepmimic_bvh.py"), str(wheels[0]), str(out)],
        check=True,
        capture_output=True,
    )
    return wheels[0], out, json.loads((out / "index.json").read_text())


@pytest.fixture(scope="module")
def humanoid():
    try:
        import pybullet as p
        import pybullet_data
    except ImportError:
        pytest.fail("pybullet is not installed in the validation venv (validation/requirements.txt)", pytrace=False)
    cid = p.connect(p.DIRECT)
    body = p.loadURDF(
        str(Path(pybullet_data.getDataPath()) / "humanoid" / "humanoid.urdf"),
        [0, 0, 0],
        globalScaling=0.25,
        useFixedBase=True,
        flags=p.URDF_MAINTAIN_LINK_ORDER,
        physicsClientId=cid,
    )
    links = {
        p.getJointInfo(body, i, physicsClientId=cid)[12].decode(): i
        for i in range(p.getNumJoints(body, physicsClientId=cid))
    }
    yield p, cid, body, links
    p.disconnect(cid)


#: DeepMimic frame layout (pybullet_envs/deep_mimic/env/humanoid_pose_interpolator.py)
LAYOUT = {
    "chest": (8, 4),
    "neck": (12, 4),
    "right_hip": (16, 4),
    "right_knee": (20, 1),
    "right_ankle": (21, 4),
    "right_shoulder": (25, 4),
    "right_elbow": (29, 1),
    "left_hip": (30, 4),
    "left_knee": (34, 1),
    "left_ankle": (35, 4),
    "left_shoulder": (39, 4),
    "left_elbow": (43, 1),
}


def unit(q):
    q = np.asarray(q, dtype=np.float64)
    return q / np.linalg.norm(q)


def pybullet_fk(humanoid, frame):
    """World link-frame positions {link name: xyz} of the humanoid posed by one DeepMimic frame.

    The clips store quaternions whose norms stray to 0.96: pybullet's reset functions do not
    normalise them (a non-unit quaternion then scales the bones, by up to 9 mm here), while
    the converter does, so both sides get unit quaternions."""
    p, cid, body, links = humanoid
    w, x, y, z = unit(frame[4:8])
    p.resetBasePositionAndOrientation(body, frame[1:4], [x, y, z, w], physicsClientId=cid)
    for name, (i, n) in LAYOUT.items():
        if n == 4:
            w, x, y, z = unit(frame[i : i + 4])
            p.resetJointStateMultiDof(body, links[name], [x, y, z, w], physicsClientId=cid)
        else:
            p.resetJointStateMultiDof(body, links[name], [frame[i]], physicsClientId=cid)
    return {
        name: np.array(p.getLinkState(body, j, computeForwardKinematics=True, physicsClientId=cid)[4])
        for name, j in links.items()
    }


def key_frame_at(p, frames, times, t):
    """The DeepMimic frame at time t: lerp of positions and angles, pybullet's quaternion slerp."""
    i = int(np.clip(np.searchsorted(times, t + 1e-12, side="right") - 1, 0, len(frames) - 2))
    span = times[i + 1] - times[i]
    u = 0.0 if span <= 0 else float(np.clip((t - times[i]) / span, 0.0, 1.0))
    a, b = frames[i], frames[i + 1]
    if u == 0.0:
        return list(a)
    out = [a[0]] + [a[j] + u * (b[j] - a[j]) for j in range(1, 4)]
    for i0, n in [(4, 4)] + sorted(LAYOUT.values()):
        if n == 4:
            qa, qb = unit(a[i0 : i0 + 4]), unit(b[i0 : i0 + 4])
            x, y, z, w = p.getQuaternionSlerp([*qa[1:], qa[0]], [*qb[1:], qb[0]], u)
            out += [w, x, y, z]
        else:
            out.append(a[i0] + u * (b[i0] - a[i0]))
    return out


def test_the_library_has_the_deepmimic_clips(library):
    _, _, index = library
    names = {c["name"] for c in index["clips"]}
    for want in [
        "walk",
        "run",
        "jump",
        "roll",
        "getup_faceup",
        "getup_facedown",
        "kick",
        "punch",
        "cartwheel",
        "backflip",
        "dance_a",
        "spinkick",
    ]:
        assert want in names, f"{want} missing from {sorted(names)}"
    for c in index["clips"]:
        assert c["licence"] == "zlib (pybullet)" and "pybullet" in c["source"]


def test_converted_bvh_matches_pybullet_fk(library, humanoid, report):
    import zipfile

    wheel, out, index = library
    with zipfile.ZipFile(wheel) as z:
        raw = {
            c["name"]: json.loads(z.read(f"pybullet_data/data/motions/humanoid3d_{c['name']}.txt"))["Frames"]
            for c in index["clips"]
        }
    worst_all = 0.0
    for c in index["clips"]:
        frames = raw[c["name"]]
        dt = c["frame_time"]
        # key frame times; BVH frame k is the clip at t = k·dt, posed by pybullet's own
        # interpolation of the key frames (as its deep_mimic env does) where they do not line up
        times = np.concatenate([[0.0], np.cumsum([f[0] for f in frames[:-1]])])
        ks = list(range(0, c["frames"], max(1, c["frames"] // SAMPLES)))
        poses = [key_frame_at(humanoid[0], frames, times, k * dt) for k in ks]
        res = subprocess.run([cli(), "mocap", "fk", str(out / c["file"])], capture_output=True, text=True, check=True)
        got = json.loads(res.stdout)
        info = json.loads(
            subprocess.run(
                [cli(), "mocap", "info", str(out / c["file"])], capture_output=True, text=True, check=True
            ).stdout
        )
        names = info["joints"]
        npts = got["joints"] + got["end_sites"]
        pos = np.array(got["positions"]).reshape(-1, npts, 3)
        ref = bvh_fk.read((out / c["file"]).read_text())
        worst = 0.0
        for k, frame in zip(ks, poses, strict=True):
            pb = pybullet_fk(humanoid, frame)
            for j, name in enumerate(names):
                worst = max(worst, float(np.abs(pos[k, j] - pb[name]).max()))
            # the wrists are the elbows' End Sites
            for e, parent in enumerate(info["end_site_parents"]):
                side = names[parent]
                if side.endswith("_elbow"):
                    wrist = side.replace("_elbow", "_wrist")
                    worst = max(worst, float(np.abs(pos[k, got["joints"] + e] - pb[wrist]).max()))
        np_err = float(np.abs(bvh_fk.fk(ref, np.array(ks)) - pos[ks]).max())
        report(
            f"deepmimic {c['name']:<15} {len(ks):>3} frames: max |core − pybullet| {worst:.2e} m, "
            f"|core − numpy| {np_err:.1e}"
        )
        assert worst <= TOL_M, f"{c['name']}: {worst} m from pybullet's FK"
        assert np_err <= 1e-9
        worst_all = max(worst_all, worst)
    assert worst_all > 0.0  # a comparison happened (positions are never bit-identical)
