"""The ragdoll benchmark's third runner: the ragdoll of ``pantin ragdoll describe`` (contract 2 of
the ragdoll work) rebuilt in pybullet 3.2.7 (Bullet, the engine of the course's practical), dropped
and stepped like ``pantin ragdoll bench``.

``python -m validation ragdoll bench --describe ragdoll.json --count N --seconds S
[--formulation multibody|maximal] [--iterations K] [--dt 1/60] [--friction 0.8] [--damping 0.5]`` prints one JSON
object with the fields of ``pantin ragdoll bench`` (``ms_per_step, count, bodies, formulation,
iterations, steps, hash``) plus ``engine`` and ``min_height``.

What is the same as in the Rust core:
- one capsule per body, radius and half-height from the description (Bullet's capsules lie along
  their local Z: the collision shape is turned by -90° about x so that it lies along the body's +Y);
- each body's mass and principal inertia (set with ``changeDynamics(localInertiaDiagonal)``; the
  inertial frame is the body frame, so the diagonal is in the body's axes);
- the world pose of every body; gravity 9.81 m/s² along -Y; a static ground plane y = 0;
- N ragdolls on a square grid 1.5 m apart, lifted 1 m, passive, time step ``dt``;
- solver iterations (``setPhysicsEngineParameter(numSolverIterations=K)``, no sub-steps);
- restitution 0, no linear damping (pybullet's default 0.04 is set to 0), and the core's
  angular damping of the bodies (``WorldParams::damping``, 0.5 1/s by default: rapier scales ω
  by 1 / (1 + d·dt) per step). Bullet's rigid bodies scale ω by (1 − b)^dt, so b = 1 − e^(−d)
  gives the same decay rate; Bullet's multibody links use b in their own law (a torque
  −I·ω·b·(1 + |ω|) in btMultiBody), so there it matches only at low speed.

What differs, honestly:
- ``multibody`` (default; rapier's multibody joints): one ``createMultiBody`` per ragdoll, the root
  body as its base, ``JOINT_SPHERICAL`` for ball joints and ``JOINT_REVOLUTE`` about the joint
  frame's x for hinges: reduced coordinates, Featherstone's algorithm, like rapier's multibodies.
  Hinge limits are set with ``changeDynamics(jointLowerLimit, jointUpperLimit)``; Bullet's
  multibody limit constraint is soft: after the impact a DeepMimic elbow can rest 0.6 rad past
  its limit at 4 solver iterations (the pytest reports the worst violation). pybullet's API
  has no limit for spherical joints of a multibody made by ``createMultiBody`` (Bullet's
  ``btMultiBodySphericalJointLimit`` is only reachable from the URDF/MJCF importers), so the ball
  joints' cone-twist limits are NOT applied here. The hinges' default velocity motors are switched
  off (force 0) so the joints are passive; spherical joints get no motor (pybullet makes one only on
  ``setJointMotorControlMultiDof``, and one with zero gains and force still blew the ragdoll up).
  The links of one multibody do not collide with each other (pybullet's default without
  ``URDF_USE_SELF_COLLISION``), while rapier only filters the pairs of bodies joined by a joint.
- ``maximal`` (rapier's impulse joints): one rigid body per capsule, joined by
  ``createConstraint(JOINT_POINT2POINT)`` (ball) and by two point-to-point constraints 0.05 m on
  either side of the anchor along the hinge axis (a hinge: pybullet's ``createConstraint`` offers
  no revolute joint between two rigid bodies). pybullet's constraints have no angle limits, so no
  limit is applied in this formulation. The two bodies of each joint do not collide
  (``setCollisionFilterPair``); other pairs of one ragdoll do.
- Friction (0.8 by default, the core's default): Bullet multiplies the two bodies' coefficients,
  rapier averages them (its default rule); every body and the ground get √μ so that the product
  is μ on contact with the ground (and between ragdolls).
- Bullet's contact model (ERP/CFM split impulse, contact breaking threshold) is its own.

The hash is an FNV-1a 64 of the final body positions and rotations (float64, little endian): it is
reproducible between pybullet runs, not comparable with the Rust core's hash.
"""

from __future__ import annotations

import json
import math
import struct
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..common.bullet import direct_client

GRID_SPACING_M = 1.5
DROP_HEIGHT_M = 1.0
GRAVITY = 9.81
#: half the distance between the two point-to-point constraints of a hinge (maximal formulation)
HINGE_HALF_SPAN_M = 0.05
FORMULATIONS = ("multibody", "maximal")
#: the Rust core's defaults (ragdoll::world::WorldParams), which `pantin ragdoll bench` uses
DEFAULT_FRICTION = 0.8
DEFAULT_DAMPING = 0.5
#: the Rust core's names for the same two formulations
ALIASES = {"impulse": "maximal"}


# --- quaternions [x, y, z, w] (pybullet's order) ------------------------------------------------


def qmul(a, b) -> np.ndarray:
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return np.array(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ]
    )


def qinv(q) -> np.ndarray:
    q = np.asarray(q, float)
    return np.array([-q[0], -q[1], -q[2], q[3]]) / float(q @ q)


def qrot(q, v) -> np.ndarray:
    """Rotates vector ``v`` by unit quaternion ``q``."""
    p = qmul(qmul(q, [v[0], v[1], v[2], 0.0]), qinv(q))
    return p[:3]


def qaxis(axis, angle) -> np.ndarray:
    axis = np.asarray(axis, float)
    axis = axis / np.linalg.norm(axis)
    s = math.sin(angle / 2)
    return np.array([axis[0] * s, axis[1] * s, axis[2] * s, math.cos(angle / 2)])


#: turns a Bullet capsule (along its local Z) to lie along the body's +Y: -90° about x maps z to y
CAPSULE_Z_TO_Y = qaxis([1, 0, 0], -math.pi / 2)


@dataclass
class Frame:
    """A rigid transform: world (or parent) position and rotation."""

    p: np.ndarray
    q: np.ndarray

    def __mul__(self, o: Frame) -> Frame:
        return Frame(self.p + qrot(self.q, o.p), qmul(self.q, o.q))

    def inv(self) -> Frame:
        qi = qinv(self.q)
        return Frame(-qrot(qi, self.p), qi)


def _f(p, q=(0.0, 0.0, 0.0, 1.0)) -> Frame:
    q = np.asarray(q, float)
    return Frame(np.asarray(p, float), q / np.linalg.norm(q))


# --- the description ----------------------------------------------------------------------------


def check_description(desc: dict) -> None:
    """Raises ValueError when ``desc`` does not follow contract 2."""
    for k in ("bodies", "joints", "up", "units"):
        if k not in desc:
            raise ValueError(f"ragdoll description: missing field {k!r}")
    if desc["up"] != "y" or desc["units"] != "m":
        raise ValueError(f"ragdoll description: expected up 'y' and units 'm', got {desc['up']!r}, {desc['units']!r}")
    bodies, joints = desc["bodies"], desc["joints"]
    if not bodies:
        raise ValueError("ragdoll description: no bodies")
    roots = [i for i, b in enumerate(bodies) if b["parent"] < 0]
    if len(roots) != 1:
        raise ValueError(f"ragdoll description: expected one root body, found {len(roots)}")
    for i, b in enumerate(bodies):
        if b["parent"] >= len(bodies) or b["parent"] == i:
            raise ValueError(f"ragdoll description: body {i} ({b['name']}) has parent {b['parent']}")
        vals = [b["radius"], b["half_height"], b["mass"], *b["inertia"], *b["position"], *b["rotation"]]
        if not all(math.isfinite(v) for v in vals) or b["radius"] <= 0 or b["mass"] <= 0 or min(b["inertia"]) <= 0:
            raise ValueError(f"ragdoll description: body {i} ({b['name']}) has a non-finite or non-positive value")
    if len(tree_order(desc)) != len(bodies):
        raise ValueError("ragdoll description: the bodies' parents do not make one tree")
    children = {j["child"] for j in joints}
    if len(children) != len(joints) or children != {i for i in range(len(bodies)) if i not in roots}:
        raise ValueError("ragdoll description: every non-root body needs exactly one joint to its parent")
    for j in joints:
        if bodies[j["child"]]["parent"] != j["parent"]:
            raise ValueError(
                f"ragdoll description: joint {j['name']} joins {j['parent']}–{j['child']}, not the child's parent"
            )
        if j["kind"] not in ("ball", "hinge"):
            raise ValueError(f"ragdoll description: joint {j['name']} has unknown kind {j['kind']!r}")


def tree_order(desc: dict) -> list[int]:
    """The bodies depth first from the root, children in index order (those reachable from it).
    A multibody made by ``createMultiBody`` numbers its links in this order whatever the order
    given (pybullet walks the tree as its URDF importer does), so the links are given in it."""
    bodies = desc["bodies"]
    kids: dict[int, list[int]] = {}
    for i, b in enumerate(bodies):
        kids.setdefault(b["parent"], []).append(i)
    order, todo = [], list(kids.get(-1, []))[:1]
    while todo:
        i = todo.pop()
        order.append(i)
        todo.extend(reversed(kids.get(i, [])))
    return order


def total_mass(desc: dict) -> float:
    return float(sum(b["mass"] for b in desc["bodies"]))


def _joint_by_child(desc: dict) -> dict[int, dict]:
    return {j["child"]: j for j in desc["joints"]}


# --- building -----------------------------------------------------------------------------------


class Ragdolls:
    """N copies of one description in a pybullet world (DIRECT)."""

    def __init__(self, p, desc: dict, count: int, formulation: str, friction: float, damping: float = 0.0):
        formulation = ALIASES.get(formulation, formulation)
        if formulation not in FORMULATIONS:
            raise ValueError(f"formulation {formulation!r}: one of {', '.join(FORMULATIONS)}")
        check_description(desc)
        self.p, self.desc, self.formulation = p, desc, formulation
        self.mu = math.sqrt(max(friction, 0.0))  # Bullet multiplies the pair's coefficients
        # angular damping: rate d (1/s) as Bullet's coefficient (see the module's notes)
        self.damping = damping if formulation == "multibody" else 1.0 - math.exp(-damping)
        # rigid bodies and a multibody's base: the shape in the body frame; a multibody's links:
        # in the link frame (the joint frame on the child side, C), i.e. at C⁻¹
        jc = _joint_by_child(desc)
        self.shapes = [self._capsule(b) for b in desc["bodies"]]
        self.link_shapes = [
            self._capsule(b, _f(jc[i]["anchor_child"], jc[i]["frame_child"]).inv()) if i in jc else self.shapes[i]
            for i, b in enumerate(desc["bodies"])
        ]
        side = max(1, math.ceil(math.sqrt(count)))
        self.units: list[list[tuple[int, int]]] = []  # per ragdoll: (body id, link index) per description body
        for k in range(count):
            gx, gz = k % side, k // side
            offset = np.array(
                [(gx - (side - 1) / 2) * GRID_SPACING_M, DROP_HEIGHT_M, (gz - (side - 1) / 2) * GRID_SPACING_M]
            )
            self.units.append(self._multibody(offset) if formulation == "multibody" else self._maximal(offset))
        # every body where the description puts it (this also catches a link numbering that
        # differs from the one assumed)
        ref = np.array([b["position"] for b in desc["bodies"]])
        for r, pose in enumerate(self.poses()):
            d = pose[:, :3] - ref
            if not np.allclose(d, d[0], atol=1e-6):
                raise RuntimeError(
                    f"pybullet ragdoll {r}: bodies not where the description puts them "
                    f"(max error {np.abs(d - d[0]).max():.3g} m)"
                )

    def _capsule(self, b: dict, at: Frame | None = None) -> int:
        at = at or _f([0, 0, 0])
        return self.p.createCollisionShape(
            self.p.GEOM_CAPSULE,
            radius=b["radius"],
            height=2.0 * b["half_height"],  # Bullet's height is the segment between the two caps
            collisionFramePosition=at.p.tolist(),
            collisionFrameOrientation=qmul(at.q, CAPSULE_Z_TO_Y).tolist(),
        )

    def _dynamics(self, body: int, link: int, b: dict) -> None:
        self.p.changeDynamics(
            body,
            link,
            mass=b["mass"],
            localInertiaDiagonal=list(b["inertia"]),
            lateralFriction=self.mu,
            restitution=0.0,
            linearDamping=0.0,
            angularDamping=self.damping,
        )

    def _multibody(self, offset: np.ndarray) -> list[tuple[int, int]]:
        p, bodies = self.p, self.desc["bodies"]
        jc = _joint_by_child(self.desc)
        world = [_f(np.asarray(b["position"]) + offset, b["rotation"]) for b in bodies]
        root = next(i for i, b in enumerate(bodies) if b["parent"] < 0)
        # link frame of each body: the base's is its body frame, a link's is its joint frame on the
        # child side; the child's body (= inertial) frame relative to it is C⁻¹
        link_of_body: dict[int, Frame] = {root: _f([0, 0, 0])}  # body frame relative to its link frame
        order = tree_order(self.desc)[1:]  # a multibody's links come after their parents
        index = {b: k for k, b in enumerate(order)}
        masses, shapes, pos, orn, ipos, iorn, parents, types, axes = [], [], [], [], [], [], [], [], []
        for i in order:
            j = jc[i]
            P = _f(j["anchor_parent"], j["frame_parent"])  # joint frame in the parent body
            C = _f(j["anchor_child"], j["frame_child"])  # joint frame in the child body
            link_of_body[i] = C.inv()
            rel = link_of_body[j["parent"]] * P  # joint zero frame in the parent's link frame
            body_in_link = C.inv()
            masses.append(bodies[i]["mass"])
            shapes.append(self.link_shapes[i])
            pos.append(rel.p.tolist())
            orn.append(rel.q.tolist())
            ipos.append(body_in_link.p.tolist())
            iorn.append(body_in_link.q.tolist())
            parents.append(0 if j["parent"] == root else index[j["parent"]] + 1)
            types.append(p.JOINT_SPHERICAL if j["kind"] == "ball" else p.JOINT_REVOLUTE)
            axes.append([1, 0, 0])  # joint-frame x is the hinge axis
        base = world[root]
        uid = p.createMultiBody(
            baseMass=bodies[root]["mass"],
            baseCollisionShapeIndex=self.shapes[root],
            baseVisualShapeIndex=-1,
            basePosition=base.p.tolist(),
            baseOrientation=base.q.tolist(),
            linkMasses=masses,
            linkCollisionShapeIndices=shapes,
            linkVisualShapeIndices=[-1] * len(order),
            linkPositions=pos,
            linkOrientations=orn,
            linkInertialFramePositions=ipos,
            linkInertialFrameOrientations=iorn,
            linkParentIndices=parents,
            linkJointTypes=types,
            linkJointAxis=axes,
        )
        if uid < 0:
            raise RuntimeError("pybullet createMultiBody failed")
        self._dynamics(uid, -1, bodies[root])
        handles = {root: (uid, -1)}
        for i in order:
            link = index[i]
            handles[i] = (uid, link)
            self._dynamics(uid, link, bodies[i])
            j = jc[i]
            # initial joint configuration: the child's joint frame relative to the parent's
            q = qmul(
                qinv((world[j["parent"]] * _f(j["anchor_parent"], j["frame_parent"])).q),
                (world[i] * _f(j["anchor_child"], j["frame_child"])).q,
            )
            if j["kind"] == "ball":
                p.resetJointStateMultiDof(
                    uid, link, targetValue=(q / np.linalg.norm(q)).tolist(), targetVelocity=[0.0, 0.0, 0.0]
                )
                # passive as it is: a spherical joint has no motor until setJointMotorControlMultiDof
                # makes one, and one with zero gains and zero force still blew the ragdoll up here
            else:
                angle = 2.0 * math.atan2(q[0], q[3])  # twist about x
                p.resetJointState(uid, link, angle, 0.0)
                p.setJointMotorControl2(uid, link, p.VELOCITY_CONTROL, targetVelocity=0, force=0)
                lo, hi = j["limits"]["hinge"]
                p.changeDynamics(uid, link, jointLowerLimit=lo, jointUpperLimit=hi)
        return [handles[i] for i in range(len(bodies))]

    def _maximal(self, offset: np.ndarray) -> list[tuple[int, int]]:
        p, bodies = self.p, self.desc["bodies"]
        ids = []
        for i, b in enumerate(bodies):
            uid = p.createMultiBody(
                baseMass=b["mass"],
                baseCollisionShapeIndex=self.shapes[i],
                baseVisualShapeIndex=-1,
                basePosition=(np.asarray(b["position"]) + offset).tolist(),
                baseOrientation=b["rotation"],
                useMaximalCoordinates=1,
            )
            if uid < 0:
                raise RuntimeError("pybullet createMultiBody failed")
            self._dynamics(uid, -1, b)
            ids.append(uid)
        for j in self.desc["joints"]:
            a, c = ids[j["parent"]], ids[j["child"]]
            p.setCollisionFilterPair(a, c, -1, -1, 0)
            pts = [(0.0, 0.0, 0.0)]
            if j["kind"] == "hinge":
                pts = [(-HINGE_HALF_SPAN_M, 0.0, 0.0), (HINGE_HALF_SPAN_M, 0.0, 0.0)]
            P = _f(j["anchor_parent"], j["frame_parent"])
            C = _f(j["anchor_child"], j["frame_child"])
            for d in pts:
                # points on the hinge axis (joint-frame x), expressed in each body
                pa = (P * _f(d)).p
                pc = (C * _f(d)).p
                cid = p.createConstraint(a, -1, c, -1, p.JOINT_POINT2POINT, [0, 0, 0], pa.tolist(), pc.tolist())
                p.changeConstraint(cid, maxForce=1e30)
        return [(u, -1) for u in ids]

    # --- reading ---

    def poses(self) -> np.ndarray:
        """(ragdolls, bodies, 7): world position and rotation [x, y, z, w] of every body."""
        p = self.p
        out = np.zeros((len(self.units), len(self.desc["bodies"]), 7))
        for r, unit in enumerate(self.units):
            for i, (uid, link) in enumerate(unit):
                if link < 0:
                    pos, orn = p.getBasePositionAndOrientation(uid)
                else:
                    pos, orn = p.getLinkState(uid, link, computeForwardKinematics=1)[:2]
                out[r, i, :3] = pos
                out[r, i, 3:] = orn
        return out

    def lowest_point(self) -> float:
        """The lowest y of any capsule surface (from the poses: Bullet's AABBs carry margins)."""
        poses = self.poses()
        lo = math.inf
        for r in range(poses.shape[0]):
            for i, b in enumerate(self.desc["bodies"]):
                axis_y = qrot(poses[r, i, 3:], [0.0, 1.0, 0.0])[1]
                lo = min(lo, poses[r, i, 1] - abs(axis_y) * b["half_height"] - b["radius"])
        return float(lo)


def new_world(dt: float, iterations: int):
    """A DIRECT pybullet client with gravity along -Y, a ground plane y = 0, matched solver."""
    p = direct_client()
    p.setGravity(0, -GRAVITY, 0)
    p.setPhysicsEngineParameter(fixedTimeStep=dt, numSolverIterations=iterations, numSubSteps=0)
    return p


def add_ground(p, friction: float) -> int:
    plane = p.createCollisionShape(p.GEOM_PLANE, planeNormal=[0, 1, 0])
    g = p.createMultiBody(baseMass=0, baseCollisionShapeIndex=plane, basePosition=[0, 0, 0])
    p.changeDynamics(g, -1, lateralFriction=math.sqrt(max(friction, 0.0)), restitution=0.0)
    return g


def fnv1a64(data: bytes) -> str:
    h = 0xCBF29CE484222325
    for byte in data:
        h ^= byte
        h = (h * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return f"{h:016x}"


def bench(
    desc: dict,
    count: int,
    seconds: float,
    formulation: str = "multibody",
    iterations: int = 4,
    dt: float = 1 / 60,
    friction: float = DEFAULT_FRICTION,
    damping: float = DEFAULT_DAMPING,
) -> dict:
    """Builds ``count`` ragdolls, steps ``round(seconds / dt)`` times and times stepSimulation."""
    if count < 1 or seconds <= 0 or dt <= 0 or iterations < 1:
        raise ValueError("ragdoll-bench: count, seconds, dt and iterations must be positive")
    p = new_world(dt, iterations)
    try:
        add_ground(p, friction)
        rag = Ragdolls(p, desc, count, formulation, friction, damping)
        steps = max(1, round(seconds / dt))
        elapsed = 0.0
        for _ in range(steps):
            t0 = time.perf_counter()
            p.stepSimulation()
            elapsed += time.perf_counter() - t0
        poses = rag.poses()
        if not np.all(np.isfinite(poses)):
            raise RuntimeError("ragdoll-bench: the pybullet ragdoll blew up (non-finite state)")
        return {
            "ms_per_step": elapsed * 1e3 / steps,
            "count": count,
            "bodies": count * len(desc["bodies"]),
            "formulation": rag.formulation,
            "iterations": iterations,
            "steps": steps,
            "hash": fnv1a64(struct.pack(f"<{poses.size}d", *poses.ravel())),
            "engine": "pybullet 3.2.7 (Bullet)",
            "min_height": rag.lowest_point(),
        }
    finally:
        p.disconnect()


def describe_from_cli(cli: Path, bvh: Path, frame: int = 0) -> dict:
    """``pantin ragdoll describe --bvh FILE --frame F`` parsed."""
    out = subprocess.run(
        [str(cli), "ragdoll", "describe", "--bvh", str(bvh), "--frame", str(frame)], capture_output=True, text=True
    )
    if out.returncode != 0:
        raise RuntimeError(f"pantin ragdoll describe failed: {out.stderr.strip()}")
    return json.loads(out.stdout)
