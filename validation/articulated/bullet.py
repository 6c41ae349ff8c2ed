"""The articulated chapter's independent oracle: the mechanism of ``pantin articulated dynamics``
(its ``model``) rebuilt as a pybullet 3.2.7 multibody (Bullet, the engine of the course's
practical), and Bullet's own answers for the CLI's states.

Two of Bullet's implementations answer, independent of each other and of the Rust core:

- ``btMultiBody`` (src/BulletDynamics/Featherstone): Bullet's simulator, Featherstone's
  articulated-body algorithm. :meth:`BulletMechanism.forward` reads its joint accelerations from
  one ``stepSimulation``: the step first sets ``qd += dt · qdd(q, qd, tau)`` from the state at the
  start of the step (semi-implicit Euler; no contact, no constraint acts here), so
  ``(qd_after − qd) / dt`` is its ``qdd`` up to one rounding of ``qd_after`` (|qd|·ε / dt ≈ 1e-14
  at dt = 1/64 s). Unit torques give the columns of M⁻¹ (the response is linear in tau), hence
  :meth:`forward_mass_matrix` and :meth:`forward_bias`. This works for hinges and ball joints.
- ``btInverseDynamics::MultiBodyTree`` (src/BulletInverseDynamics), which pybullet's
  ``calculateMassMatrix`` and ``calculateInverseDynamics`` use (flags = 0): a recursive
  Newton–Euler and a composite-body mass matrix. :meth:`mass_matrix` and
  :meth:`inverse_dynamics` call them, **for hinge mechanisms only**, because of what follows.

What pybullet 3.2.7 does with spherical (ball) joints in those two calls (read in its source,
bullet3 at 6c888f4, and measured by validation/articulated/test_bullet.py):

- ``calculateInverseDynamics(body, objPositions, objVelocities, objAccelerations)`` refuses a
  quaternion: for a fixed base the server wants exactly ``getNumDofs()`` positions (3 per ball
  joint, not 4), otherwise it answers "Error in calculateInverseDynamics, please check
  arguments." (raised as ``pybullet.error``, wrapped in a ``SystemError`` by CPython because the
  binding returns None with the error set).
- ``calculateMassMatrix(body, objPositions, flags=0)`` takes a list of any length and reads its
  first ``getNumDofs()`` numbers: no error with quaternions, a wrong answer.
- Both read a ball joint's 3 positions as x-y-z Euler angles (MultiBodyTree.hpp:
  ``R_joint = Rz(c)·Ry(b)·Rx(a)`` after the zero rotation), and both put every ball joint at its
  parent's frame origin: MultiBodyTreeImpl.cpp's ``calculateKinematics`` sets a spherical body's
  ``m_parent_pos_parent_body`` to zero (a block marked "todo: review"), dropping the joint's
  offset from its parent. Their answers for a ball chain are those of the same chain with every
  ``origin`` set to zero (``test_pybullet_tree_puts_ball_joints_at_the_parents_origin``),
  wrong by tens of per cent. So ball mechanisms are checked against ``btMultiBody`` only.

Bullet's conventions (checked by the tests on hand-made mechanisms with off-diagonal inertias,
and on the ragdoll skeleton of ``--mechanism bvh:FILE``):

- A multibody's link frame in Bullet is its inertial frame (centre of mass, principal axes:
  ``btMultiBody`` stores a diagonal inertia only). ``createMultiBody`` takes URDF-style frames:
  ``linkPositions``/``linkOrientations`` give the joint (= link) frame in the parent's link frame,
  ``linkInertialFramePositions``/``Orientations`` the inertial frame in the link frame, and
  ``linkJointAxis`` the hinge axis in the link frame. The body frame of the CLI is that link
  frame, so ``origin``, ``rotation``, ``com`` and ``axis`` go in as they are; the inertia is
  diagonalised here (numpy ``eigh``; kept as it is when already diagonal) and set with
  ``changeDynamics(localInertiaDiagonal)``, its principal axes ``Rc`` as the inertial frame's
  orientation (createMultiBody with no collision shape makes a zero inertia until it is set).
- createMultiBody takes fewer than 128 links; larger models are written as a URDF (:func:`urdf`,
  the same frames, the inertia given already diagonal in its principal axes since Bullet's
  importer diagonalises with a 1e-6 threshold) and loaded with ``useFixedBase=True`` and
  ``URDF_USE_INERTIA_FROM_FILE``; the tests check that both builders give the same dynamics.
- Quaternions are [x, y, z, w] everywhere in pybullet. ``resetJointStateMultiDof`` of a ball
  joint takes the rotation of the child's inertial frame relative to its zero pose, in that
  frame (body frame in the parent = R_tree · R_q, the CLI's order), and its velocity is the
  child's angular velocity relative to its parent **in the child's (inertial) frame**; joint
  torques likewise. With ``Rc = I`` (diagonal inertias: the chains and trees of the CLI) these
  are exactly the CLI's ball coordinates; otherwise Bullet's are ``Rc^T·R_q·Rc``, ``Rc^T·qd``,
  ``Rc^T·tau`` (converted here, :meth:`BulletMechanism.to_bullet_v`).
- Bullet numbers a multibody's links depth first from the base, children in the order given
  (:func:`bullet_order`; the URDF builder reads the numbering back from the link names); a
  ``tree:N`` of the CLI (a binary heap, breadth first) is renumbered.
- ``getLinkState``'s link frame (items 4, 5) is only float accurate (errors ~1e-7 here); its
  centre-of-mass frame (items 0, 1) is float64: the tests compare those.
- pybullet's client API (SharedMemoryCommands.h) has room for 128 positions (the fixed base's 7
  first), 128 velocities/torques (the base's 6 first) and 128 links: a joint past them can be
  neither set nor switched off (``resetJointState`` does not even check, it writes past the
  command's array), no state at all is read back from a multibody of 128 links or more, and the
  server, which walks every joint when it applies a reset or a motor command, reads the flags of
  the joints past the arrays out of bounds (a reset of the root alone of a 40-link ball chain
  turned links 35-39 into NaN). :class:`BulletMechanism` sends such a model no per-joint command
  and refuses to set or read its state (the benchmark only steps it).

Passive joints: damping 0 (link and joint), no joint limits, sleeping disabled, no collision
shape at all, and no motor. pybullet gives every joint a motor when it builds a multibody
(``createJointMotors``, also for createMultiBody): a velocity motor of max impulse 1 N·m·s per
step per hinge, and a ``btMultiBodySphericalJointMotor`` of max impulse 1000 per ball joint that
holds the joint still (a ball pendulum with a horizontal arm hangs motionless under gravity).
They are switched off (zero maximum force: ``VELOCITY_CONTROL`` for a hinge, ``POSITION_CONTROL``
with zero gains for a ball joint, whose ``setJointMotorControlMultiDof`` refuses
``VELOCITY_CONTROL``), and the solver runs 0 iterations by default: there is no constraint to
solve, and at 0 iterations even a motor left on applies nothing (measured: Bullet's qdd equal to
the passive ABA with every motor on at full force; at 1 iteration the motors change qdd by O(1)).
"""

from __future__ import annotations

import importlib.metadata
import json
import math
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from ..common.bullet import direct_client

#: the time step of :meth:`BulletMechanism.forward` (s): a power of two, so that qd + dt·qdd is
#: undone by one division; any dt gives the same qdd (the step's velocity update is explicit)
FD_DT = 2.0**-6
#: pybullet's client API (SharedMemoryCommands.h, MAX_DEGREE_OF_FREEDOM): at most 128 links in
#: createMultiBody (fewer, in fact: numLinks < 128), and 128 entries in the arrays of positions
#: (the fixed base's 7 first), velocities and torques (the base's 6 first) of every command
API_MAX = 128
#: Bullet clamps joint velocities to 100 rad/s by default (``maxJointVelocity``); far above here
MAX_JOINT_VELOCITY = 1e9
JOINTS = ("hinge", "ball")


def engine() -> str:
    return f"pybullet {importlib.metadata.version('pybullet')}"


# --- rotations: quaternions [x, y, z, w] ---------------------------------------------------------


def quat_matrix(q) -> np.ndarray:
    """The rotation matrix of quaternion ``q`` = [x, y, z, w] (normalised first)."""
    x, y, z, w = np.asarray(q, float) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def matrix_quat(r) -> np.ndarray:
    """The unit quaternion [x, y, z, w] (w ≥ 0) of rotation matrix ``r``: the largest of the four
    squared components first, so that no division is by a small number."""
    r = np.asarray(r, float)
    t = np.trace(r)
    sq = [1 + 2 * r[0, 0] - t, 1 + 2 * r[1, 1] - t, 1 + 2 * r[2, 2] - t, 1 + t]  # 4·x², 4·y², 4·z², 4·w²
    k = int(np.argmax(sq))
    s = 2.0 * math.sqrt(sq[k])  # 4·|component k|
    if k == 3:
        q = [(r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s, s / 4]
    elif k == 0:
        q = [s / 4, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s, (r[2, 1] - r[1, 2]) / s]
    elif k == 1:
        q = [(r[0, 1] + r[1, 0]) / s, s / 4, (r[1, 2] + r[2, 1]) / s, (r[0, 2] - r[2, 0]) / s]
    else:
        q = [(r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, s / 4, (r[1, 0] - r[0, 1]) / s]
    q = np.array(q)
    return -q if q[3] < 0 else q


def axis_angle_matrix(axis, angle: float) -> np.ndarray:
    """Rotation by ``angle`` (rad) about unit ``axis`` (Rodrigues)."""
    a = np.asarray(axis, float)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * (k @ k)


def euler_xyz_tree(r) -> np.ndarray:
    """The three numbers (a, b, c) with ``r = Rz(c)·Ry(b)·Rx(a)``: how pybullet's
    calculateMassMatrix / calculateInverseDynamics read a ball joint's position (see the module)."""
    r = np.asarray(r, float)
    return np.array(
        [math.atan2(r[2, 1], r[2, 2]), -math.asin(max(-1.0, min(1.0, r[2, 0]))), math.atan2(r[1, 0], r[0, 0])]
    )


# --- the model of `pantin articulated dynamics` --------------------------------------------------


def check_model(model: dict) -> None:
    """Raises ValueError when ``model`` does not follow the CLI's contract."""
    for k in ("gravity", "nq", "nv", "bodies"):
        if k not in model:
            raise ValueError(f"articulated model: missing field {k!r}")
    bodies = model["bodies"]
    if not bodies:
        raise ValueError("articulated model: no bodies")
    nq = nv = 0
    for i, b in enumerate(bodies):
        name = f"articulated model: body {i} ({b.get('name')})"
        if not -1 <= b["parent"] < i:
            raise ValueError(f"{name}: parent {b['parent']} is not -1 or an earlier body")
        if b["joint"] not in JOINTS:
            raise ValueError(f"{name}: unknown joint {b['joint']!r}")
        if (b["q_index"], b["v_index"]) != (nq, nv):
            raise ValueError(f"{name}: q_index/v_index {b['q_index']}/{b['v_index']}, expected {nq}/{nv}")
        nq += 1 if b["joint"] == "hinge" else 4
        nv += 1 if b["joint"] == "hinge" else 3
        vals = [b["mass"], *b["axis"], *b["origin"], *b["rotation"], *b["com"], *np.ravel(b["inertia"])]
        if not all(math.isfinite(v) for v in vals) or b["mass"] <= 0:
            raise ValueError(f"{name}: a non-finite value or a non-positive mass")
        if b["joint"] == "hinge" and abs(np.linalg.norm(b["axis"]) - 1) > 1e-12:
            raise ValueError(f"{name}: hinge axis {b['axis']} is not a unit vector")
        inertia = np.asarray(b["inertia"], float)
        if inertia.shape != (3, 3) or not np.allclose(inertia, inertia.T, rtol=0, atol=1e-15 * np.abs(inertia).max()):
            raise ValueError(f"{name}: inertia is not a symmetric 3x3 matrix")
    if (model["nq"], model["nv"]) != (nq, nv):
        raise ValueError(f"articulated model: nq/nv {model['nq']}/{model['nv']}, the joints make {nq}/{nv}")


def bullet_order(model: dict) -> list[int]:
    """The model's bodies in the order of the multibody's links: depth first from the fixed base,
    each body's children in index order (Bullet's numbering, whatever order they are given in)."""
    kids: dict[int, list[int]] = {}
    for i, b in enumerate(model["bodies"]):
        kids.setdefault(b["parent"], []).append(i)
    order: list[int] = []
    todo = list(reversed(kids.get(-1, [])))
    while todo:
        i = todo.pop()
        order.append(i)
        todo.extend(reversed(kids.get(i, [])))
    return order


def principal_axes(inertia) -> tuple[np.ndarray, np.ndarray]:
    """(diagonal, Rc): ``inertia = Rc · diag · Rc^T``, Rc a rotation; Rc = I when already diagonal."""
    inertia = np.asarray(inertia, float)
    if not np.any(inertia - np.diag(np.diag(inertia))):
        return np.diag(inertia).copy(), np.eye(3)
    w, v = np.linalg.eigh(0.5 * (inertia + inertia.T))
    if np.linalg.det(v) < 0:
        v[:, 2] = -v[:, 2]
    return w, v


def world_com_frames(model: dict, q) -> list[tuple[np.ndarray, np.ndarray]]:
    """The model's forward kinematics (numpy, not pybullet): per body, the world position of its
    centre of mass and the rotation of its body frame, at coordinates ``q``."""
    q = np.asarray(q, float)
    frames: list[tuple[np.ndarray, np.ndarray]] = []
    out = []
    for b in model["bodies"]:
        o_p, r_p = (np.zeros(3), np.eye(3)) if b["parent"] < 0 else frames[b["parent"]]
        k = b["q_index"]
        rj = axis_angle_matrix(b["axis"], q[k]) if b["joint"] == "hinge" else quat_matrix(q[k : k + 4])
        o = o_p + r_p @ np.asarray(b["origin"], float)
        r = r_p @ quat_matrix(b["rotation"]) @ rj
        frames.append((o, r))
        out.append((o + r @ np.asarray(b["com"], float), r))
    return out


def rpy(r) -> np.ndarray:
    """URDF's roll, pitch, yaw of rotation ``r``: ``r = Rz(yaw)·Ry(pitch)·Rx(roll)``."""
    r = np.asarray(r, float)
    return np.array(
        [math.atan2(r[2, 1], r[2, 2]), math.atan2(-r[2, 0], math.hypot(r[2, 1], r[2, 2])), math.atan2(r[1, 0], r[0, 0])]
    )


def urdf(model: dict) -> str:
    """The model as a URDF: a massless fixed base link at the world origin, a link ``b<i>`` per
    body (link frame = body frame), joint origin = ``origin`` and ``rotation``, ``continuous``
    (no limit) about ``axis`` for a hinge, ``spherical`` for a ball joint; the inertia about the
    centre of mass is given diagonal, in its principal axes (the inertial origin's rpy), so that
    Bullet's importer (which diagonalises with a 1e-6 threshold) has nothing to do. Numbers are
    written with 17 significant digits (they read back exactly)."""

    def v(x) -> str:
        return " ".join(repr(float(c)) for c in x)

    lines = ['<?xml version="1.0"?>', '<robot name="pantin_articulated">', '  <link name="base">']
    # the base is fixed (useFixedBase): a zero inertial, only so that the importer does not warn
    lines += ['    <inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>']
    lines += ["  </link>"]
    for i, b in enumerate(model["bodies"]):
        d, rc = principal_axes(b["inertia"])
        parent = "base" if b["parent"] < 0 else f"b{b['parent']}"
        lines += [
            f'  <link name="b{i}">',
            "    <inertial>",
            f'      <origin xyz="{v(b["com"])}" rpy="{v(rpy(rc))}"/>',
            f'      <mass value="{float(b["mass"])!r}"/>',
            f'      <inertia ixx="{d[0]!r}" ixy="0" ixz="0" iyy="{d[1]!r}" iyz="0" izz="{d[2]!r}"/>',
            "    </inertial>",
            "  </link>",
            f'  <joint name="j{i}" type="{"continuous" if b["joint"] == "hinge" else "spherical"}">',
            f'    <parent link="{parent}"/>',
            f'    <child link="b{i}"/>',
            f'    <origin xyz="{v(b["origin"])}" rpy="{v(rpy(quat_matrix(b["rotation"])))}"/>',
        ]
        # a spherical joint has no axis; one is written so that the importer does not warn
        lines.append(f'    <axis xyz="{v(b["axis"]) if b["joint"] == "hinge" else "1 0 0"}"/>')
        lines.append("  </joint>")
    lines.append("</robot>")
    return "\n".join(lines) + "\n"


def connect(dt: float = FD_DT, iterations: int = 0):
    """A DIRECT pybullet client (its own, so that several can live side by side): no gravity yet,
    time step ``dt``, ``iterations`` solver iterations, no sub-steps."""
    p = direct_client()
    p.setPhysicsEngineParameter(fixedTimeStep=dt, numSolverIterations=iterations, numSubSteps=0)
    return p


class UnsupportedJoint(NotImplementedError):
    """pybullet's calculateMassMatrix / calculateInverseDynamics and ball joints (see the module)."""


class BulletMechanism:
    """The model as a fixed-base pybullet multibody in its own DIRECT client; every vector in and
    out of the methods is in the CLI's order and coordinates."""

    def __init__(self, model: dict, dt: float = FD_DT, iterations: int = 0, builder: str = "auto"):
        """``builder``: ``create`` (createMultiBody, fewer than 128 links), ``urdf`` (a URDF
        written to a temporary file, any size) or ``auto`` (create when it can)."""
        check_model(model)
        self.model = model
        bodies = model["bodies"]
        n = len(bodies)
        self.nq, self.nv = model["nq"], model["nv"]
        self.dt = dt
        self.has_ball = any(b["joint"] == "ball" for b in bodies)
        if builder == "auto":
            builder = "create" if n < API_MAX else "urdf"
        if builder not in ("create", "urdf"):
            raise ValueError(f"builder {builder!r}: create, urdf or auto")
        if builder == "create" and n >= API_MAX:
            raise ValueError(f"pybullet's createMultiBody takes fewer than {API_MAX} links, the model has {n}")
        self.builder = builder
        # pybullet's client API carries at most API_MAX positions (the base's 7 first), velocities
        # (the base's 6 first) and links. Past them nothing can be set or read, and worse: the
        # server walks every joint of the multibody when it applies a reset or a motor command,
        # reading each joint's "has a value" flag from those arrays, past their end for the
        # joints beyond (a reset of the root alone of a 40-link ball chain turned links 35-39
        # into NaN). Such a model gets no per-joint command at all: its motors stay on, inert at
        # 0 solver iterations (see the module), and its state is neither set nor read.
        self.fits_api = n < API_MAX and 7 + self.nq <= API_MAX and 6 + self.nv <= API_MAX
        if not self.fits_api and iterations > 0:
            raise ValueError(
                f"articulated model of {n} bodies (nq {self.nq}, nv {self.nv}): past pybullet's API arrays "
                f"({API_MAX}) its motors cannot be switched off, so only 0 solver iterations keep it passive"
            )
        axes = [principal_axes(b["inertia"]) for b in bodies]
        self.rc = [rc for _, rc in axes]
        self.p = p = connect(dt, iterations)
        try:
            self._build(axes)
        except BaseException:
            p.disconnect()
            raise

    def _build(self, axes) -> None:
        p, bodies, n, builder = self.p, self.model["bodies"], len(self.model["bodies"]), self.builder
        g = self.model["gravity"]
        p.setGravity(float(g[0]), float(g[1]), float(g[2]))
        self.uid = self._create(p) if builder == "create" else self._load_urdf(p)
        if self.uid < 0:
            raise RuntimeError(f"pybullet could not build the multibody ({builder})")
        if p.getNumJoints(self.uid) != n:
            raise RuntimeError(f"pybullet multibody has {p.getNumJoints(self.uid)} links, the model {n} bodies")
        if builder == "urdf":  # links named after the bodies: read Bullet's numbering back
            self.link = {int(p.getJointInfo(self.uid, k)[12].decode()[1:]): k for k in range(n)}
        self.order = sorted(range(n), key=self.link.__getitem__)
        # Bullet's dofs, in link order: model dof index of each, and the CLI → Bullet rotation
        self.perm = np.array(
            [bodies[i]["v_index"] + d for i in self.order for d in range(1 if bodies[i]["joint"] == "hinge" else 3)]
        )
        # v_model[perm] = T · v_bullet, T block diagonal: 1 per hinge, Rc per ball joint
        self.t = np.eye(self.nv)
        k = 0
        for i in self.order:
            if bodies[i]["joint"] == "ball":
                self.t[k : k + 3, k : k + 3] = self.rc[i]
            k += 1 if bodies[i]["joint"] == "hinge" else 3
        p.changeDynamics(
            self.uid,
            -1,
            linearDamping=0.0,
            angularDamping=0.0,
            maxJointVelocity=MAX_JOINT_VELOCITY,
            activationState=p.ACTIVATION_STATE_DISABLE_SLEEPING,
        )
        for i in self.order:
            link = self.link[i]
            p.changeDynamics(self.uid, link, localInertiaDiagonal=axes[i][0].tolist(), jointDamping=0.0)
            if not self.fits_api:
                continue
            # pybullet's default motors (see the module): off by a zero maximum force
            if bodies[i]["joint"] == "hinge":
                p.setJointMotorControl2(self.uid, link, p.VELOCITY_CONTROL, targetVelocity=0, force=0)
            else:
                # scalar gains: the server then sets the motor's scalar max impulse (0: the motor
                # makes no solver row); per-axis gains set only a per-axis one, and the motor
                # keeps making rows (zero-impulse, but each costs O(n) to set up every step)
                p.setJointMotorControlMultiDof(
                    self.uid,
                    link,
                    p.POSITION_CONTROL,
                    targetPosition=[0, 0, 0, 1],
                    targetVelocity=[0, 0, 0],
                    positionGain=0,
                    velocityGain=0,
                    force=[0, 0, 0],
                )

    @property
    def motors_on(self) -> int:
        """Joints whose default motor is left on (all of them when the model does not fit
        pybullet's API arrays; inert at 0 solver iterations)."""
        return 0 if self.fits_api else len(self.order)

    def _require_reachable(self) -> None:
        if not self.fits_api:
            raise ValueError(
                f"articulated model of {len(self.order)} bodies (nq {self.nq}, nv {self.nv}): pybullet's client "
                f"API has room for fewer than {API_MAX} links, 7 + nq positions and 6 + nv velocities up to "
                f"{API_MAX}: its state can be neither set nor read"
            )

    def _create(self, p) -> int:
        bodies = self.model["bodies"]
        order = bullet_order(self.model)
        if sorted(order) != list(range(len(bodies))):
            raise ValueError("articulated model: the bodies do not make one tree")
        self.link = {body: k for k, body in enumerate(order)}
        n = len(order)
        return p.createMultiBody(
            baseMass=0,
            baseCollisionShapeIndex=-1,
            baseVisualShapeIndex=-1,
            basePosition=[0, 0, 0],
            baseOrientation=[0, 0, 0, 1],
            linkMasses=[float(bodies[i]["mass"]) for i in order],
            linkCollisionShapeIndices=[-1] * n,
            linkVisualShapeIndices=[-1] * n,
            linkPositions=[[float(x) for x in bodies[i]["origin"]] for i in order],
            linkOrientations=[
                (np.asarray(bodies[i]["rotation"], float) / np.linalg.norm(bodies[i]["rotation"])).tolist()
                for i in order
            ],
            linkInertialFramePositions=[[float(x) for x in bodies[i]["com"]] for i in order],
            linkInertialFrameOrientations=[matrix_quat(self.rc[i]).tolist() for i in order],
            linkParentIndices=[0 if bodies[i]["parent"] < 0 else self.link[bodies[i]["parent"]] + 1 for i in order],
            linkJointTypes=[p.JOINT_REVOLUTE if bodies[i]["joint"] == "hinge" else p.JOINT_SPHERICAL for i in order],
            linkJointAxis=[
                [float(x) for x in bodies[i]["axis"]] if bodies[i]["joint"] == "hinge" else [0, 0, 1] for i in order
            ],
        )

    def _load_urdf(self, p) -> int:
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "mechanism.urdf"
            path.write_text(urdf(self.model), encoding="utf-8")
            return p.loadURDF(str(path), useFixedBase=True, flags=p.URDF_USE_INERTIA_FROM_FILE)

    def close(self) -> None:
        self.p.disconnect()

    def __enter__(self) -> BulletMechanism:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # --- coordinates ---

    def to_bullet_v(self, v) -> np.ndarray:
        """A velocity, acceleration or torque of the CLI (nv, model order) in Bullet's dofs."""
        return self.t.T @ np.asarray(v, float)[self.perm]

    def from_bullet_v(self, vb) -> np.ndarray:
        out = np.empty(self.nv)
        out[self.perm] = self.t @ np.asarray(vb, float)
        return out

    def from_bullet_matrix(self, mb) -> np.ndarray:
        """A Bullet mass matrix (or its inverse: the same change of basis, T orthogonal) in the CLI's dofs."""
        m = self.t @ np.asarray(mb, float) @ self.t.T
        out = np.empty((self.nv, self.nv))
        out[np.ix_(self.perm, self.perm)] = m
        return out

    def _ball_quat(self, i: int, q) -> np.ndarray:
        """Body i's ball quaternion in Bullet's coordinates (its inertial frame)."""
        k = self.model["bodies"][i]["q_index"]
        rq = quat_matrix(q[k : k + 4])
        rc = self.rc[i]
        if not np.any(rc - np.eye(3)):
            return np.asarray(q[k : k + 4], float) / np.linalg.norm(q[k : k + 4])
        return matrix_quat(rc.T @ rq @ rc)

    def set_state(self, q, qd) -> None:
        self._require_reachable()
        q = np.asarray(q, float)
        qdb = self.to_bullet_v(qd)
        k = 0
        for i in self.order:
            b = self.model["bodies"][i]
            link = self.link[i]
            if b["joint"] == "hinge":
                self.p.resetJointState(self.uid, link, float(q[b["q_index"]]), float(qdb[k]))
                k += 1
            else:
                self.p.resetJointStateMultiDof(self.uid, link, self._ball_quat(i, q).tolist(), qdb[k : k + 3].tolist())
                k += 3

    def com_frames(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """Per model body: the world position of its centre of mass and the rotation of its body
        frame (inertial frame · Rc^T), from pybullet's getLinkState (float64 items)."""
        self._require_reachable()
        out = []
        for i in range(len(self.model["bodies"])):
            s = self.p.getLinkState(self.uid, self.link[i], computeForwardKinematics=1)
            out.append((np.array(s[0]), quat_matrix(s[1]) @ self.rc[i].T))
        return out

    def world_angular_velocities(self) -> list[np.ndarray]:
        """Per model body: its world angular velocity (getLinkState)."""
        self._require_reachable()
        out = []
        for i in range(len(self.model["bodies"])):
            s = self.p.getLinkState(self.uid, self.link[i], computeLinkVelocity=1, computeForwardKinematics=1)
            out.append(np.array(s[7]))
        return out

    def _velocities(self) -> np.ndarray:
        vb = []
        for i in self.order:
            link = self.link[i]
            if self.model["bodies"][i]["joint"] == "hinge":
                vb.append(self.p.getJointState(self.uid, link)[1])
            else:
                vb.extend(self.p.getJointStateMultiDof(self.uid, link)[1])
        return np.array(vb)

    # --- btMultiBody (the simulator): forward dynamics ---

    def forward(self, q, qd, tau) -> np.ndarray:
        """Joint accelerations of Bullet's articulated-body algorithm (btMultiBody) at (q, qd)
        with joint torques ``tau``, from one step of dt (see the module)."""
        p = self.p
        self.set_state(q, qd)
        qdb = self._velocities()
        taub = self.to_bullet_v(tau)
        k = 0
        for i in self.order:
            link = self.link[i]
            if self.model["bodies"][i]["joint"] == "hinge":
                p.setJointMotorControl2(self.uid, link, p.TORQUE_CONTROL, force=float(taub[k]))
                k += 1
            else:
                p.setJointMotorControlMultiDof(self.uid, link, p.TORQUE_CONTROL, force=taub[k : k + 3].tolist())
                k += 3
        p.stepSimulation()
        return self.from_bullet_v((self._velocities() - qdb) / self.dt)

    def forward_mass_matrix_inverse(self, q, qd=None) -> np.ndarray:
        """M⁻¹(q) of btMultiBody, one column per unit torque: qdd(e_j) − qdd(0)."""
        qd = np.zeros(self.nv) if qd is None else qd
        base = self.forward(q, qd, np.zeros(self.nv))
        cols = [self.forward(q, qd, e) - base for e in np.eye(self.nv)]
        return np.array(cols).T

    def forward_mass_matrix(self, q) -> np.ndarray:
        """M(q) of btMultiBody: the inverse of :meth:`forward_mass_matrix_inverse`."""
        return np.linalg.inv(self.forward_mass_matrix_inverse(q))

    def forward_bias(self, q, qd, m_inv=None) -> np.ndarray:
        """C(q, qd) of btMultiBody: qdd(0) = −M⁻¹·C, so C = −M·qdd(0) (M⁻¹ from unit torques)."""
        m_inv = self.forward_mass_matrix_inverse(q, qd) if m_inv is None else m_inv
        return -np.linalg.solve(m_inv, self.forward(q, qd, np.zeros(self.nv)))

    # --- btInverseDynamics (pybullet's calculateMassMatrix, calculateInverseDynamics) ---

    def tree_q(self, q) -> list[float]:
        """The positions pybullet's MultiBodyTree reads: one angle per hinge, x-y-z Euler angles
        per ball joint (in Bullet's inertial frame), in link order."""
        q = np.asarray(q, float)
        out: list[float] = []
        for i in self.order:
            b = self.model["bodies"][i]
            if b["joint"] == "hinge":
                out.append(float(q[b["q_index"]]))
            else:
                out.extend(euler_xyz_tree(quat_matrix(self._ball_quat(i, q))).tolist())
        return out

    def _hinges_only(self, what: str) -> None:
        self._require_reachable()
        if self.has_ball:
            raise UnsupportedJoint(
                f"pybullet {what} with ball joints: it refuses or misreads quaternions and drops the "
                "joints' offsets (see validation/articulated/bullet.py)"
            )

    def tree_mass_matrix(self, q) -> np.ndarray:
        """pybullet's calculateMassMatrix at ``q``, in the CLI's dofs, ball joints or not (for ball
        joints, wrong: see the module)."""
        self._require_reachable()
        return self.from_bullet_matrix(self.p.calculateMassMatrix(self.uid, self.tree_q(q)))

    def tree_inverse_dynamics(self, q, qd, qdd) -> np.ndarray:
        """pybullet's calculateInverseDynamics, in the CLI's dofs, ball joints or not (ditto)."""
        self._require_reachable()
        tau = self.p.calculateInverseDynamics(
            self.uid, self.tree_q(q), self.to_bullet_v(qd).tolist(), self.to_bullet_v(qdd).tolist()
        )
        return self.from_bullet_v(tau)

    def mass_matrix(self, q) -> np.ndarray:
        """pybullet's calculateMassMatrix (btInverseDynamics): hinge mechanisms only."""
        self._hinges_only("calculateMassMatrix")
        return self.tree_mass_matrix(q)

    def inverse_dynamics(self, q, qd, qdd) -> np.ndarray:
        """pybullet's calculateInverseDynamics (gravity of the world, no damping): hinges only."""
        self._hinges_only("calculateInverseDynamics")
        return self.tree_inverse_dynamics(q, qd, qdd)


# --- the CLI -------------------------------------------------------------------------------------


def dynamics_from_cli(
    cli: Path, mechanism: str, joint: str = "hinge", seed: int | None = None, states: int | None = None
) -> dict:
    """``pantin articulated dynamics --mechanism M --joint J [--seed S] [--states K]`` parsed."""
    cmd = [str(cli), "articulated", "dynamics", "--mechanism", mechanism, "--joint", joint]
    if seed is not None:
        cmd += ["--seed", str(seed)]
    if states is not None:
        cmd += ["--states", str(states)]
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed: {out.stderr.strip()}")
    return json.loads(out.stdout)
