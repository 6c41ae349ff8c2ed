"""An independent BVH reader and forward kinematics in numpy, written from the BVH format
description (Biovision; Meredith & Maddock, "Motion capture file formats explained", 2001),
not from the Rust core.

Conventions checked against the core (the ones the core documents):
- a joint's local transform is ``T(t) · R``; ``t`` is the OFFSET with every axis that has a
  position channel replaced by that channel's value;
- ``R`` is the product of the rotation channels' matrices in the order listed (degrees);
- world: ``W_j = W_parent · L_j`` with 4×4 homogeneous matrices, vectorised over frames.

The core uses quaternions; this file uses rotation matrices, so an agreement checks both.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class Node:
    name: str
    parent: int  # -1 for a root
    offset: np.ndarray
    channels: list[str] = field(default_factory=list)
    first: int = 0  # index of its first channel in a frame


@dataclass
class Motion:
    joints: list[Node]
    ends: list[Node]  # end sites: parent joint + offset
    frame_time: float
    values: np.ndarray  # (frames, channels)


def read(text: str) -> Motion:
    """Reads a BVH file. Whitespace-separated tokens for the hierarchy; one frame per data line."""
    head, sep, tail = text.partition("MOTION")
    if not sep:
        raise ValueError("no MOTION section")
    tokens = head.replace("{", " { ").replace("}", " } ").split()
    joints: list[Node] = []
    ends: list[Node] = []
    stack: list[tuple[str, int]] = []  # ("joint", index) or ("end", index)
    nchan = 0
    i = 0
    assert tokens[0] == "HIERARCHY", tokens[0]
    i = 1
    while i < len(tokens):
        t = tokens[i]
        if t in ("ROOT", "JOINT"):
            name = tokens[i + 1]
            parent = stack[-1][1] if stack else -1
            joints.append(Node(name, parent, np.zeros(3), [], nchan))
            # names may hold spaces: skip to the brace
            while tokens[i] != "{":
                i += 1
            stack.append(("joint", len(joints) - 1))
            i += 1
        elif t == "End":
            ends.append(Node("end", stack[-1][1], np.zeros(3)))
            while tokens[i] != "{":
                i += 1
            stack.append(("end", len(ends) - 1))
            i += 1
        elif t == "OFFSET":
            off = np.array([float(x) for x in tokens[i + 1 : i + 4]])
            kind, k = stack[-1]
            (joints if kind == "joint" else ends)[k].offset = off
            i += 4
        elif t == "CHANNELS":
            n = int(tokens[i + 1])
            k = stack[-1][1]
            joints[k].channels = [c.lower() for c in tokens[i + 2 : i + 2 + n]]
            joints[k].first = nchan
            nchan += n
            i += 2 + n
        elif t == "}":
            stack.pop()
            i += 1
        else:
            raise ValueError(f"unexpected token {t!r}")
    meta, rows = [], []
    for line in tail.splitlines():
        s = line.strip()
        if not s:
            continue
        if len(meta) < 2:
            meta.append(s.split(":", 1)[1])
            continue
        rows.append(s.split())
    frames = int(meta[0])
    frame_time = float(meta[1])
    rows = [r for r in rows if len(r) == nchan][:frames]
    values = np.array(rows, dtype=np.float64).reshape(len(rows), nchan)
    return Motion(joints, ends, frame_time, values)


def _axis_matrices(axis: str, deg: np.ndarray) -> np.ndarray:
    """(frames, 3, 3) rotation matrices about x, y or z by ``deg`` degrees."""
    a = np.radians(deg)
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    if axis == "x":
        m = [[o, z, z], [z, c, -s], [z, s, c]]
    elif axis == "y":
        m = [[c, z, s], [z, o, z], [-s, z, c]]
    else:
        m = [[c, -s, z], [s, c, z], [z, z, o]]
    return np.moveaxis(np.array(m), (0, 1), (-2, -1))


def fk(m: Motion, frames: np.ndarray | None = None) -> np.ndarray:
    """World positions ``(frames, joints + end sites, 3)`` of the joints then the end sites."""
    v = m.values if frames is None else m.values[frames]
    nf = v.shape[0]
    world: list[np.ndarray] = []
    for j in m.joints:
        local = np.tile(np.eye(4), (nf, 1, 1))
        t = np.tile(j.offset, (nf, 1))
        r = np.tile(np.eye(3), (nf, 1, 1))
        for k, ch in enumerate(j.channels):
            col = v[:, j.first + k]
            if ch.endswith("position"):
                t[:, "xyz".index(ch[0])] = col
            else:
                r = r @ _axis_matrices(ch[0], col)
        local[:, :3, :3] = r
        local[:, :3, 3] = t
        world.append(local if j.parent < 0 else world[j.parent] @ local)
    pts = [w[:, :3, 3] for w in world]
    for e in m.ends:
        w = world[e.parent]
        pts.append(w[:, :3, 3] + np.einsum("fij,j->fi", w[:, :3, :3], e.offset))
    return np.stack(pts, axis=1)


def height(pos: np.ndarray) -> float:
    """Median per-frame extent of the body along Y or Z, whichever is larger (file units)."""
    ext = pos.max(axis=1) - pos.min(axis=1)
    return float(max(np.median(ext[:, 1]), np.median(ext[:, 2])))
