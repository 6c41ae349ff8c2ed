"""A ragdoll description in the format of ``pantin ragdoll describe`` (contract 2 of the ragdoll
work), made here from a BVH with the numpy reader of validation/mocap/bvh_fk.py, so that the pybullet
builder is tested on its own. It is a test fixture, not the core's ragdoll: one capsule per joint
from the joint to the mean of its children (or its end site), radius 0.05 m (0.09 m for the
root), density 1000 kg/m³, hinges where the BVH joint has one rotation channel (axis = that
channel's axis), ball joints elsewhere, joint frames equal on both sides in the given frame."""

from __future__ import annotations

import math

import numpy as np

from ..mocap import bvh_fk
from .bullet import qaxis, qinv, qmul, qrot

DENSITY = 1000.0


def _mat_to_quat(m: np.ndarray) -> np.ndarray:
    t = np.trace(m)
    if t > 0:
        s = math.sqrt(t + 1.0) * 2
        q = [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, 0.25 * s]
    else:
        i = int(np.argmax(np.diag(m)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = math.sqrt(1.0 + m[i, i] - m[j, j] - m[k, k]) * 2
        q = [0.0, 0.0, 0.0, (m[k, j] - m[j, k]) / s]
        q[i] = 0.25 * s
        q[j] = (m[j, i] + m[i, j]) / s
        q[k] = (m[k, i] + m[i, k]) / s
    q = np.array(q)
    return q / np.linalg.norm(q)


def _world(m: bvh_fk.Motion, frame: int):
    """World positions and rotation matrices of the joints, and end-site positions per joint."""
    v = m.values[frame]
    pos, rot = [], []
    for j in m.joints:
        t = j.offset.copy()
        r = np.eye(3)
        for k, ch in enumerate(j.channels):
            if ch.endswith("position"):
                t["xyz".index(ch[0])] = v[j.first + k]
            else:
                r = r @ bvh_fk._axis_matrices(ch[0], np.array([v[j.first + k]]))[0]
        if j.parent < 0:
            pos.append(t)
            rot.append(r)
        else:
            pos.append(pos[j.parent] + rot[j.parent] @ t)
            rot.append(rot[j.parent] @ r)
    ends: dict[int, list[np.ndarray]] = {}
    for e in m.ends:
        ends.setdefault(e.parent, []).append(pos[e.parent] + rot[e.parent] @ e.offset)
    return pos, rot, ends


def _capsule_inertia(r: float, hh: float, mass: float) -> list[float]:
    """Principal inertia of a solid capsule along y (cylinder + two hemispheres), scaled to mass."""
    mc = math.pi * r * r * 2 * hh
    ms = 4.0 / 3.0 * math.pi * r**3
    tot = mc + ms
    mc, ms = mass * mc / tot, mass * ms / tot
    iy = mc * r * r / 2 + ms * 2 * r * r / 5
    ix = mc * (3 * r * r + 4 * hh * hh) / 12 + ms * (2 * r * r / 5 + hh * hh + 3 * hh * r / 4)
    return [ix, iy, ix]


def describe(text: str, name: str, frame: int = 0) -> dict:
    m = bvh_fk.read(text)
    pos, rot, ends = _world(m, frame)
    kids: dict[int, list[int]] = {}
    for i, j in enumerate(m.joints):
        if j.parent >= 0:
            kids.setdefault(j.parent, []).append(i)
    bodies, joints, quats = [], [], []
    for i, j in enumerate(m.joints):
        tips = [pos[c] for c in kids.get(i, [])] + ends.get(i, [])
        end = np.mean(tips, axis=0) if tips else pos[i] + rot[i] @ np.array([0, 0.1, 0])
        bone = end - pos[i]
        length = float(np.linalg.norm(bone))
        r = 0.09 if j.parent < 0 else 0.05
        hh = max(length / 2 - r, 0.02)
        # body rotation: the joint's world rotation, then the shortest turn of its +Y onto the bone
        qj = _mat_to_quat(rot[i])
        y = qrot(qj, [0, 1, 0])
        d = bone / length if length > 1e-9 else y
        ax = np.cross(y, d)
        s = float(np.linalg.norm(ax))
        ang = math.atan2(s, float(np.dot(y, d)))
        qb = qmul(qaxis(ax, ang), qj) if s > 1e-12 else qj
        mass = DENSITY * (math.pi * r * r * 2 * hh + 4 / 3 * math.pi * r**3)
        center = pos[i] + bone / 2
        bodies.append(
            {
                "name": j.name,
                "joint": i,
                "parent": j.parent,
                "segment": "other",
                "radius": r,
                "half_height": hh,
                "mass": mass,
                "inertia": _capsule_inertia(r, hh, mass),
                "position": center.tolist(),
                "rotation": qb.tolist(),
            }
        )
        quats.append(qb)
        if j.parent >= 0:
            rots = [c for c in j.channels if c.endswith("rotation")]
            hinge = len(rots) == 1
            w = qj
            if hinge:  # joint-frame x = the channel's axis (in the joint's frame)
                w = qmul(
                    qj,
                    {
                        "x": np.array([0, 0, 0, 1.0]),
                        "y": qaxis([0, 0, 1], math.pi / 2),
                        "z": qaxis([0, 1, 0], -math.pi / 2),
                    }[rots[0][0]],
                )
            pp = bodies[j.parent]
            anchor = pos[i]
            joints.append(
                {
                    "name": j.name,
                    "parent": j.parent,
                    "child": i,
                    "kind": "hinge" if hinge else "ball",
                    "anchor_parent": qrot(qinv(quats[j.parent]), anchor - np.asarray(pp["position"])).tolist(),
                    "anchor_child": qrot(qinv(qb), anchor - center).tolist(),
                    "frame_parent": qmul(qinv(quats[j.parent]), w).tolist(),
                    "frame_child": qmul(qinv(qb), w).tolist(),
                    "limits": {"hinge": [-2.4, 0.2]} if hinge else {"swing": [0.9, 0.9], "twist": [-0.6, 0.6]},
                }
            )
    return {
        "skeleton": name,
        "up": "y",
        "units": "m",
        "mass_table": f"test fixture: capsules of density {DENSITY:g} kg/m³",
        "warnings": [],
        "bodies": bodies,
        "joints": joints,
    }
