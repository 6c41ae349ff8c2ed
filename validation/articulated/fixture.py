"""Hand-made mechanisms in the format of ``pantin articulated dynamics`` (its ``model`` and
``states``), for testing the pybullet side without the CLI:

- :func:`double_pendulum`: two hinges about z hanging from a fixed point, every state's mass
  matrix, bias and accelerations from the closed form of the planar double pendulum;
- :func:`twisted`: a small tree with a ball joint, turned joint frames, tilted hinge axes,
  off-diagonal inertias and offset centres of mass (no closed form: it checks frames and
  conventions).
"""

from __future__ import annotations

import math

import numpy as np

from validation.articulated.bullet import axis_angle_matrix, quat_matrix

#: the double pendulum: link lengths, centre-of-mass distances from the joints, masses, and
#: inertias about the centres of mass (z: the hinge axis), SI units
L1 = 0.7
C1, C2 = 0.3, 0.45
M1, M2 = 1.3, 0.8
I1 = [0.03, 0.004, 0.031]
I2 = [0.02, 0.003, 0.021]
G = 9.81


def _body(name, parent, joint, axis, origin, rotation, mass, com, inertia, q_index, v_index) -> dict:
    return {
        "name": name,
        "parent": parent,
        "joint": joint,
        "axis": list(axis),
        "origin": list(origin),
        "rotation": list(rotation),
        "mass": mass,
        "com": list(com),
        "inertia": np.asarray(inertia, float).tolist(),
        "q_index": q_index,
        "v_index": v_index,
    }


def double_pendulum_dynamics(q, qd, g: float = G) -> tuple[np.ndarray, np.ndarray]:
    """(M, C) of the planar double pendulum: θ1 of the upper link from hanging down, θ2 of the
    lower relative to the upper, both about +z; y up, gravity −g·y."""
    t1, t2 = q
    w1, w2 = qd
    c, s = math.cos(t2), math.sin(t2)
    a = I1[2] + M1 * C1**2 + I2[2] + M2 * (L1**2 + C2**2)
    b = M2 * L1 * C2
    d = I2[2] + M2 * C2**2
    m = np.array([[a + 2 * b * c, d + b * c], [d + b * c, d]])
    coriolis = np.array([-b * s * (2 * w1 * w2 + w2**2), b * s * w1**2])
    gravity = g * np.array(
        [M1 * C1 * math.sin(t1) + M2 * (L1 * math.sin(t1) + C2 * math.sin(t1 + t2)), M2 * C2 * math.sin(t1 + t2)]
    )
    return m, coriolis + gravity


def double_pendulum(states: int = 4, seed: int = 1) -> dict:
    rng = np.random.default_rng(seed)
    model = {
        "gravity": [0.0, -G, 0.0],
        "nq": 2,
        "nv": 2,
        "bodies": [
            _body("upper", -1, "hinge", [0, 0, 1], [0, 2, 0], [0, 0, 0, 1], M1, [0, -C1, 0], np.diag(I1), 0, 0),
            _body("lower", 0, "hinge", [0, 0, 1], [0, -L1, 0], [0, 0, 0, 1], M2, [0, -C2, 0], np.diag(I2), 1, 1),
        ],
    }
    out = []
    for _ in range(states):
        q, qd, tau = rng.uniform(-math.pi, math.pi, 2), rng.uniform(-3, 3, 2), rng.uniform(-2, 2, 2)
        m, c = double_pendulum_dynamics(q, qd)
        qdd = np.linalg.solve(m, tau - c).tolist()
        out.append(
            {
                "q": q.tolist(),
                "qd": qd.tolist(),
                "tau": tau.tolist(),
                "qdd": {"aba": qdd, "crba": qdd, "baraff": qdd},
                "mass_matrix": m.tolist(),
                "bias": c.tolist(),
            }
        )
    return {"model": model, "states": out}


def _unit(v) -> list[float]:
    v = np.asarray(v, float)
    return (v / np.linalg.norm(v)).tolist()


def _quat(axis, angle) -> list[float]:
    a = np.asarray(_unit(axis))
    return [*(a * math.sin(angle / 2)), math.cos(angle / 2)]


def _spd(rng, scale) -> np.ndarray:
    """A random inertia tensor: principal moments satisfying the triangle inequality, turned."""
    d = scale * rng.uniform(0.5, 1.0, 3)
    d[2] = min(d[2], d[0] + d[1])
    a, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return a @ np.diag(d) @ a.T


def twisted(ball: bool = True, seed: int = 3) -> dict:
    """Four bodies: root (ball or hinge) ← two children (hinges about tilted axes), one of which
    has a child of its own (ball or hinge); body 3's parent is body 1, so Bullet renumbers
    (depth first: 0, 1, 3, 2)."""
    rng = np.random.default_rng(seed)
    j = "ball" if ball else "hinge"
    spec = [
        # name, parent, joint, axis, origin, rotation
        ("root", -1, j, _unit([0.2, 0.1, 1]), [0.1, 1.5, -0.2], _quat([1, 2, 3], 0.4)),
        ("left", 0, "hinge", _unit([0.6, 0, 0.8]), [0.1, -0.5, 0.2], _quat([0, 1, 1], -0.7)),
        ("right", 0, "hinge", _unit([0, 1, 0.3]), [-0.2, -0.4, 0.05], _quat([1, 0, 0], 0.9)),
        ("hand", 1, j, _unit([1, 1, 0]), [0.0, -0.35, 0.1], _quat([0.3, -1, 0.2], 1.2)),
    ]
    bodies, nq, nv = [], 0, 0
    for name, parent, joint, axis, origin, rot in spec:
        axis = axis if joint == "hinge" else [0.0, 0.0, 0.0]
        com = rng.uniform(-0.3, 0.3, 3).tolist()
        bodies.append(
            _body(name, parent, joint, axis, origin, rot, float(rng.uniform(0.5, 2)), com, _spd(rng, 0.05), nq, nv)
        )
        nq += 1 if joint == "hinge" else 4
        nv += 1 if joint == "hinge" else 3
    return {"gravity": [0.0, -G, 0.0], "nq": nq, "nv": nv, "bodies": bodies}


def random_state(model: dict, rng) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q, qd, tau): angles in ±π, unit quaternions, rates in ±2 rad/s, torques in ±3 N·m."""
    q = np.zeros(model["nq"])
    for b in model["bodies"]:
        k = b["q_index"]
        if b["joint"] == "hinge":
            q[k] = rng.uniform(-math.pi, math.pi)
        else:
            v = rng.normal(size=4)
            q[k : k + 4] = v / np.linalg.norm(v)
    return q, rng.uniform(-2, 2, model["nv"]), rng.uniform(-3, 3, model["nv"])


def jacobian_mass_matrix(model: dict, q) -> np.ndarray:
    """The mass matrix from the bodies' Jacobians, M = Σ m·Jvᵀ·Jv + Jwᵀ·I_world·Jw (numpy, no
    pybullet, no recursion): a hinge's column is its world axis, a ball joint's three are the
    world axes of its body frame (the CLI's velocity is in the child's frame)."""
    q = np.asarray(q, float)
    frames: list[tuple[np.ndarray, np.ndarray]] = []
    for b in model["bodies"]:
        o_p, r_p = (np.zeros(3), np.eye(3)) if b["parent"] < 0 else frames[b["parent"]]
        k = b["q_index"]
        rj = axis_angle_matrix(b["axis"], q[k]) if b["joint"] == "hinge" else quat_matrix(q[k : k + 4])
        frames.append((o_p + r_p @ np.asarray(b["origin"], float), r_p @ quat_matrix(b["rotation"]) @ rj))
    nv = model["nv"]
    m = np.zeros((nv, nv))
    for i, b in enumerate(model["bodies"]):
        o, r = frames[i]
        c = o + r @ np.asarray(b["com"], float)
        jv, jw = np.zeros((3, nv)), np.zeros((3, nv))
        j = i
        while j >= 0:  # the joints between body i and the world
            bj = model["bodies"][j]
            oj, rj = frames[j]
            cols = [rj @ np.asarray(bj["axis"], float)] if bj["joint"] == "hinge" else list(rj.T)
            for d, w in enumerate(cols):
                jw[:, bj["v_index"] + d] = w
                jv[:, bj["v_index"] + d] = np.cross(w, c - oj)
            j = bj["parent"]
        m += b["mass"] * jv.T @ jv + jw.T @ (r @ np.asarray(b["inertia"], float) @ r.T) @ jw
    return m
