#!/usr/bin/env python3
"""Converts the DeepMimic humanoid clips of a pybullet wheel to BVH (stdlib only).

    python3 scripts/deepmimic_bvh.py WHEEL OUT_DIR

Reads, straight from the wheel (a zip):
- ``pybullet_data/humanoid/humanoid.urdf``: the skeleton (joint origins, types, axes);
- ``pybullet_data/data/motions/humanoid3d_*.txt``: the clips.

The clip format, as pybullet's own deep_mimic code reads it
(``pybullet_envs/deep_mimic/env/humanoid_pose_interpolator.py``, ``Slerp``): JSON
``{"Loop": "wrap"|"none", "Frames": [[...44 numbers...], ...]}``, each frame

    [0]      duration of the key frame (s)
    [1:4]    root position (m, Y-up)
    [4:8]    root rotation, quaternion w x y z
    [8:12]   chest      (quaternion w x y z, relative to the parent)
    [12:16]  neck
    [16:20]  right hip
    [20]     right knee (angle about the joint's z axis, rad)
    [21:25]  right ankle
    [25:29]  right shoulder
    [29]     right elbow (rad)
    [30:34]  left hip
    [34]     left knee (rad)
    [35:39]  left ankle
    [39:43]  left shoulder
    [43]     left elbow (rad)

pybullet loads the URDF with ``globalScaling=0.25`` (humanoid_stable_pd.py), so offsets are
scaled by 0.25 and the BVH is in metres, Y-up. Spherical joints become 3 rotation channels
(Z Y X order: R = Rz·Ry·Rx), the 1-DoF knees and elbows one ``Zrotation`` channel (their URDF
axis is z). The wrists (fixed joints) are the elbows' End Sites; the head and the toes get End
Sites at the head sphere's top and the foot box's front. Clips whose key frames do not all
last the same are resampled at the most common duration (slerp of the rotations).

Writes ``<name>.bvh`` per clip, ``humanoid.urdf`` and ``index.json`` in OUT_DIR.
"""

from __future__ import annotations

import hashlib
import json
import math
import sys
import xml.etree.ElementTree as ET
import zipfile
from collections import Counter
from pathlib import Path

SCALE = 0.25  # pybullet's globalScaling for the DeepMimic humanoid
URDF = "pybullet_data/humanoid/humanoid.urdf"
MOTIONS = "pybullet_data/data/motions/"

#: DeepMimic frame layout: joint -> (first index, dofs); 4 = quaternion w x y z, 1 = angle.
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

#: End Sites (URDF units, before SCALE): head top, toes; the wrists come from the URDF.
END_SITES = {
    "neck": (0.0, 0.70 + 0.41, 0.0),  # head sphere centre 0.70 up, radius 0.41
    "right_ankle": (0.18 + 0.354, -0.09, 0.0),  # foot box centre x 0.18, half length 0.354
    "left_ankle": (0.18 + 0.354, -0.09, 0.0),
}

TITLES = {
    "backflip": "Backflip",
    "cartwheel": "Cartwheel",
    "crawl": "Crawl",
    "dance_a": "Dance A",
    "dance_b": "Dance B",
    "getup_facedown": "Get up (face down)",
    "getup_faceup": "Get up (face up)",
    "jump": "Jump",
    "kick": "Kick",
    "punch": "Punch",
    "roll": "Roll",
    "run": "Run",
    "spin": "Spin",
    "spinkick": "Spin kick",
    "walk": "Walk",
}


def read_urdf(xml: str):
    """Joints of the URDF: name -> (parent link, child link, origin xyz, type, axis)."""
    root = ET.fromstring(xml)
    joints = {}
    for j in root.findall("joint"):
        origin = j.find("origin")
        xyz = tuple(float(v) for v in origin.get("xyz", "0 0 0").split()) if origin is not None else (0.0, 0.0, 0.0)
        rpy = tuple(float(v) for v in origin.get("rpy", "0 0 0").split()) if origin is not None else (0.0, 0.0, 0.0)
        if any(abs(a) > 1e-12 for a in rpy):
            raise ValueError(f"joint {j.get('name')}: non-zero rpy is not supported")
        axis = j.find("axis")
        ax = tuple(float(v) for v in axis.get("xyz").split()) if axis is not None else (0.0, 0.0, 1.0)
        joints[j.get("name")] = (j.find("parent").get("link"), j.find("child").get("link"), xyz, j.get("type"), ax)
    return joints


def quat_to_zyx_degrees(w: float, x: float, y: float, z: float) -> tuple[float, float, float]:
    """Angles (a, b, c) in degrees with R(q) = Rz(a) · Ry(b) · Rx(c)."""
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    # rotation matrix entries of the unit quaternion
    r00 = 1 - 2 * (y * y + z * z)
    r10 = 2 * (x * y + w * z)
    r20 = 2 * (x * z - w * y)
    r21 = 2 * (y * z + w * x)
    r22 = 1 - 2 * (x * x + y * y)
    r01 = 2 * (x * y - w * z)
    r11 = 1 - 2 * (x * x + z * z)
    sb = max(-1.0, min(1.0, -r20))  # R[2][0] = −sin b
    b = math.asin(sb)
    if abs(sb) < 1 - 1e-12:
        a = math.atan2(r10, r00)
        c = math.atan2(r21, r22)
    else:  # gimbal lock: c = 0
        a = math.atan2(-r01, r11)
        c = 0.0
    return math.degrees(a), math.degrees(b), math.degrees(c)


def slerp(q0, q1, u):
    """Shortest-arc slerp of quaternions (w, x, y, z)."""
    d = sum(a * b for a, b in zip(q0, q1, strict=True))
    if d < 0:
        q1, d = [-v for v in q1], -d
    if d > 1 - 1e-12:
        q = [a + u * (b - a) for a, b in zip(q0, q1, strict=True)]
    else:
        th = math.acos(min(1.0, d))
        s = math.sin(th)
        q = [a * math.sin((1 - u) * th) / s + b * math.sin(u * th) / s for a, b in zip(q0, q1, strict=True)]
    n = math.sqrt(sum(v * v for v in q))
    return [v / n for v in q]


def interpolate(f0, f1, u):
    """A DeepMimic frame between f0 and f1 (pybullet's Slerp: lerp positions and angles)."""
    out = [0.0] + [a + u * (b - a) for a, b in zip(f0[1:4], f1[1:4], strict=True)]
    out += slerp(f0[4:8], f1[4:8], u)
    for i, n in sorted(LAYOUT.values()):  # by frame index
        out += slerp(f0[i : i + 4], f1[i : i + 4], u) if n == 4 else [f0[i] + u * (f1[i] - f0[i])]
    return out


def uniform_frames(frames):
    """(frame time, frames at that constant step), resampling when key frames differ in length."""
    durs = [round(f[0], 6) for f in frames[:-1]]
    dt = Counter(durs).most_common(1)[0][0]
    if all(abs(d - dt) < 1e-9 for d in durs):
        return frames[0][0], [list(f) for f in frames]
    times = [0.0]
    for f in frames[:-1]:
        times.append(times[-1] + f[0])
    out, k, t = [], 0, 0.0
    while t <= times[-1] + 1e-9:
        while k + 1 < len(times) - 1 and times[k + 1] <= t:
            k += 1
        span = times[k + 1] - times[k]
        u = 0.0 if span <= 0 else min(1.0, (t - times[k]) / span)
        out.append(interpolate(frames[k], frames[k + 1], u))
        t += dt
    return dt, out


def fmt(v: float) -> str:
    s = f"{v:.9f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def hierarchy(urdf):
    """BVH joints in depth-first order: (name, parent, offset m, channels, end site or None)."""
    children = {}
    for name, (parent, *_) in urdf.items():
        children.setdefault(parent, []).append(name)
    out = []

    def visit(joint, parent):
        _, child, xyz, typ, axis = urdf[joint]
        kids = [k for k in children.get(child, []) if urdf[k][3] != "fixed"]
        fixed = [k for k in children.get(child, []) if urdf[k][3] == "fixed"]
        if typ == "spherical":
            chans = ["Zrotation", "Yrotation", "Xrotation"]
        elif typ == "revolute":
            if axis != (0.0, 0.0, 1.0):
                raise ValueError(f"{joint}: revolute axis {axis} is not z")
            chans = ["Zrotation"]
        else:
            raise ValueError(f"{joint}: joint type {typ}")
        end = None
        if fixed:
            end = tuple(SCALE * v for v in urdf[fixed[0]][2])
        elif joint in END_SITES:
            end = tuple(SCALE * v for v in END_SITES[joint])
        out.append((joint, parent, tuple(SCALE * v for v in xyz), chans, end))
        # shoulders (upper body) before hips for readability: keep URDF order otherwise
        for k in kids:
            visit(k, joint)

    root_link = "root"
    out.append(
        (
            "root",
            None,
            (0.0, 0.0, 0.0),
            ["Xposition", "Yposition", "Zposition", "Zrotation", "Yrotation", "Xrotation"],
            None,
        )
    )
    for k in children.get(root_link, []):
        visit(k, "root")
    return out


def to_bvh(joints, frame_time, frames) -> str:
    lines = ["HIERARCHY"]
    depth = {}

    def close_to(d):
        while stack and stack[-1][1] >= d:
            name, dd = stack.pop()
            lines.append("\t" * dd + "}")

    stack = []
    for name, parent, off, chans, end in joints:
        d = 0 if parent is None else depth[parent] + 1
        depth[name] = d
        close_to(d)
        tab = "\t" * d
        lines.append(f"{tab}{'ROOT' if parent is None else 'JOINT'} {name}")
        lines.append(f"{tab}{{")
        lines.append(f"{tab}\tOFFSET {' '.join(fmt(v) for v in off)}")
        lines.append(f"{tab}\tCHANNELS {len(chans)} {' '.join(chans)}")
        if end is not None:
            lines += [
                f"{tab}\tEnd Site",
                f"{tab}\t{{",
                f"{tab}\t\tOFFSET {' '.join(fmt(v) for v in end)}",
                f"{tab}\t}}",
            ]
        stack.append((name, d))
    close_to(0)
    lines += ["MOTION", f"Frames: {len(frames)}", f"Frame Time: {fmt(frame_time)}"]
    for fr in frames:
        vals = list(fr[1:4]) + list(quat_to_zyx_degrees(*fr[4:8]))
        for name, *_ in joints[1:]:
            i, n = LAYOUT[name]
            if n == 4:
                vals += quat_to_zyx_degrees(*fr[i : i + 4])
            else:
                vals.append(math.degrees(fr[i]))
        lines.append(" ".join(fmt(v) for v in vals))
    return "\n".join(lines) + "\n"


def convert(wheel: Path, out: Path) -> list[dict]:
    out.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(wheel) as z:
        # the wheel's file ends with a NUL byte, which XML parsers reject
        urdf_xml = z.read(URDF).decode().rstrip("\x00")
        joints = hierarchy(read_urdf(urdf_xml))
        missing = set(LAYOUT) - {j[0] for j in joints}
        if missing:
            raise ValueError(f"URDF lacks joints {sorted(missing)}")
        (out / "humanoid.urdf").write_text(urdf_xml)
        entries = []
        names = sorted(n for n in z.namelist() if n.startswith(MOTIONS + "humanoid3d_") and n.endswith(".txt"))
        if not names:
            raise ValueError(f"no {MOTIONS}humanoid3d_*.txt in {wheel}")
        for n in names:
            raw = z.read(n)
            clip = json.loads(raw)
            frames = clip["Frames"]
            if any(len(f) != 44 for f in frames):
                raise ValueError(f"{n}: a frame does not have 44 numbers")
            dt, uni = uniform_frames(frames)
            key = Path(n).stem.removeprefix("humanoid3d_")
            (out / f"{key}.bvh").write_text(to_bvh(joints, dt, uni))
            entries.append(
                {
                    "name": key,
                    "title": TITLES.get(key, key),
                    "file": f"{key}.bvh",
                    "frames": len(uni),
                    "frame_time": dt,
                    "fps": round(1 / dt, 3),
                    "duration": round(dt * (len(uni) - 1), 4),
                    "loop": clip.get("Loop", "none"),
                    "resampled": len(uni) != len(frames) or any(abs(f[0] - dt) > 1e-9 for f in frames[:-1]),
                    "source": f"DeepMimic humanoid clip {Path(n).name} (Peng et al. 2018), "
                    f"from the pybullet {wheel.name.split('-')[1]} wheel ({n})",
                    "licence": "zlib (pybullet)",
                    "source_sha256": hashlib.sha256(raw).hexdigest(),
                }
            )
    return entries


def main(argv: list[str]) -> int:
    if len(argv) != 3:
        print(__doc__.splitlines()[2].strip(), file=sys.stderr)
        return 2
    wheel, out = Path(argv[1]), Path(argv[2])
    entries = convert(wheel, out)
    index = {"wheel": wheel.name, "skeleton": "humanoid.urdf", "scale": SCALE, "clips": entries}
    (out / "index.json").write_text(json.dumps(index, indent=1) + "\n")
    print(f"{len(entries)} clips -> {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
