"""The articulated chapter against Bullet: ``pantin articulated dynamics`` (Featherstone's ABA,
the composite-rigid-body dense solve and Baraff's method in the Rust core) at its seeded random
states, and the same mechanism rebuilt in pybullet 3.2.7 by validation/articulated/bullet.py.

What answers, and for which joints (why: bullet.py's module documentation):

- pybullet's ``calculateMassMatrix`` and ``calculateInverseDynamics`` (btInverseDynamics):
  hinge mechanisms only. For ball joints pybullet refuses quaternions in inverse dynamics and,
  given its own Euler angles, computes the mechanism with every ball joint moved onto its
  parent's frame origin; both are tested here as facts about pybullet 3.2.7, so that a pybullet
  that changes them is noticed.
- Bullet's simulator (btMultiBody, Featherstone's ABA; one ``stepSimulation`` gives qdd): hinge
  and ball mechanisms, qdd directly, M and C through M⁻¹ (unit torques).
- A numpy mass matrix from the bodies' Jacobians (validation/articulated/fixture.py), no pybullet.

Also: both of pybullet's builders (createMultiBody, URDF), its default joint motors (off, and
inert at 0 solver iterations), the limits of its client API (128 positions, velocities, links)
and the benchmark's command.

Tolerances (all float64 on both sides; the errors measured are 1e-16 to 3e-12, printed under
"oracle numbers"):

- M: 1e-9 relative to the matrix's largest entry. Both sides sum O(N²) products of O(1)
  numbers; cond(M) (≤ 1e5 at these states) enters only where Bullet's M is the inverse of its
  measured M⁻¹, the worst case (2e-12).
- tau (inverse dynamics at qdd_aba) and the bias C: 1e-8 relative to the equation's scale
  s = max(max|tau|, max|C|) (|M·qdd| ≤ 2s), i.e. an absolute 1e-8·s, not relative per entry:
  a small torque is the difference of large terms.
- qdd: 1e-9 relative to max|qdd| of the state, for Bullet's ABA against each of the three
  in-house methods and for the in-house methods against each other; Bullet's qdd is read as
  (qd_after − qd)/dt, one rounding of qd_after, ≈ |qd|·ε/dt ≈ 3e-14 (|qd| ≤ 2 rad/s).
- M·qdd + C = tau in the CLI's own numbers: 1e-9 relative to s.
"""

from __future__ import annotations

import copy
import functools
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from validation.articulated import bullet as ab
from validation.articulated import fixture as fx
from validation.common import pantin

#: the CLI's mechanisms tested, each with hinges and with ball joints
MECHANISMS = ["chain:2", "chain:7", "chain:12", "tree:2", "tree:7", "tree:12"]
#: the ragdoll chapter's skeleton (``--mechanism bvh:FILE``): 13 bodies, ball joints and hinges
#: (the hinges' axes are the joint frames' x), off-diagonal inertias, a ball joint at the root
WALK = pantin.ROOT / "web" / "public" / "motions" / "walk.bvh"
#: every case: "<mechanism> <joint>", and the skeleton
CASES = [f"{m} {j}" for m in MECHANISMS for j in ("hinge", "ball")] + ["skeleton walk"]
SEED = 7
STATES = 4
M_REL = 1e-9
TAU_REL = 1e-8
QDD_REL = 1e-9
METHODS = ("aba", "crba", "baraff")


@functools.cache
def _dynamics(mechanism: str, joint: str | None, gravity: float | None = None) -> str:
    cmd = [str(pantin.pantin_cli()), "articulated", "dynamics", "--mechanism", mechanism]
    cmd += ["--seed", str(SEED), "--states", str(STATES)]
    if joint is not None:
        cmd += ["--joint", joint]
    if gravity is not None:
        cmd += ["--gravity", str(gravity)]
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        pytest.fail(f"{' '.join(cmd)} failed ({out.returncode}): {out.stderr.strip()}", pytrace=False)
    return out.stdout


def dynamics(mechanism: str, joint: str | None, gravity: float | None = None) -> dict:
    """``pantin articulated dynamics`` parsed (a fresh copy; the CLI runs once per arguments)."""
    return json.loads(_dynamics(mechanism, joint, gravity))


def case_dynamics(case: str) -> dict:
    """The CLI's output for a case of :data:`CASES`."""
    if case == "skeleton walk":
        if not WALK.exists():
            pytest.fail(f"{WALK} is missing: run `node scripts/motion-library.mjs`", pytrace=False)
        return dynamics(f"bvh:{WALK}", None)
    mechanism, joint = case.split()
    return dynamics(mechanism, joint)


def rel(a, b, scale=None) -> float:
    """max |a − b| / scale (default: max |b|)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    scale = np.abs(b).max() if scale is None else scale
    return float(np.abs(a - b).max() / scale)


def eq_scale(s: dict) -> float:
    return float(max(np.abs(s["tau"]).max(), np.abs(s["bias"]).max()))


# --- the CLI's output -----------------------------------------------------------------------------


@pytest.mark.parametrize("joint", ab.JOINTS)
@pytest.mark.parametrize("mechanism", MECHANISMS)
def test_the_cli_output_follows_the_contract(mechanism, joint):
    d = dynamics(mechanism, joint)
    model = d["model"]
    ab.check_model(model)
    n = int(mechanism.split(":")[1])
    assert len(model["bodies"]) == n
    assert all(b["joint"] == joint for b in model["bodies"])
    assert model["gravity"] == pytest.approx([0, -9.81, 0], abs=1e-12)
    assert (model["nq"], model["nv"]) == ((n, n) if joint == "hinge" else (4 * n, 3 * n))
    if mechanism.startswith("chain"):
        assert [b["parent"] for b in model["bodies"]] == list(range(-1, n - 1))
    else:  # a binary heap
        assert [b["parent"] for b in model["bodies"]] == [-1] + [(i - 1) // 2 for i in range(1, n)]
    assert len(d["states"]) == STATES
    nq, nv = model["nq"], model["nv"]
    for s in d["states"]:
        assert len(s["q"]) == nq and len(s["qd"]) == nv and len(s["tau"]) == nv and len(s["bias"]) == nv
        assert set(s["qdd"]) == set(METHODS) and all(len(s["qdd"][k]) == nv for k in METHODS)
        m = np.asarray(s["mass_matrix"])
        assert m.shape == (nv, nv)
        assert np.abs(m - m.T).max() <= 1e-14 * np.abs(m).max(), "mass matrix not symmetric"
        assert np.linalg.eigvalsh(m).min() > 0, "mass matrix not positive definite"
        for b in model["bodies"]:
            if b["joint"] == "ball":
                k = b["q_index"]
                assert np.linalg.norm(s["q"][k : k + 4]) == pytest.approx(1, abs=1e-12)
    # the states are seeded: a second run prints the same
    assert _dynamics.__wrapped__(mechanism, joint) == _dynamics(mechanism, joint)


@pytest.mark.parametrize("case", ["chain:7 hinge", "chain:7 ball", "tree:7 hinge", "tree:7 ball", "skeleton walk"])
def test_pybullet_builds_the_cli_mechanism_in_place(case):
    """Every body's centre of mass and frame (pybullet's link state) where the model's forward
    kinematics (numpy) puts them, and every body's angular velocity, at each state: the builder,
    the link renumbering of trees, the inertial frames and the state mapping are right."""
    d = case_dynamics(case)
    model = d["model"]
    with ab.BulletMechanism(model) as bm:
        for s in d["states"]:
            bm.set_state(s["q"], s["qd"])
            ref = ab.world_com_frames(model, s["q"])
            for (pos, rot), (pos_ref, rot_ref) in zip(bm.com_frames(), ref, strict=True):
                assert np.abs(pos - pos_ref).max() < 1e-12
                assert np.abs(rot - rot_ref).max() < 1e-12
            w_ref = _world_angular_velocities(model, s["q"], s["qd"])
            for w, wr in zip(bm.world_angular_velocities(), w_ref, strict=True):
                assert np.abs(w - wr).max() < 1e-12


def _world_angular_velocities(model, q, qd) -> list[np.ndarray]:
    out: list[np.ndarray] = []
    for b, (_, r) in zip(model["bodies"], ab.world_com_frames(model, q), strict=True):
        w = np.zeros(3) if b["parent"] < 0 else out[b["parent"]]
        v = b["v_index"]
        out.append(w + (r @ np.asarray(b["axis"]) * qd[v] if b["joint"] == "hinge" else r @ np.asarray(qd[v : v + 3])))
    return out


# --- pybullet's calculateMassMatrix and calculateInverseDynamics (hinges) -------------------------


@pytest.mark.parametrize("mechanism", MECHANISMS)
def test_mass_matrix_and_inverse_dynamics_match_pybullet(mechanism, report):
    d = dynamics(mechanism, "hinge")
    worst_m = worst_tau = worst_c = 0.0
    with ab.BulletMechanism(d["model"]) as bm:
        for k, s in enumerate(d["states"]):
            e = rel(bm.mass_matrix(s["q"]), s["mass_matrix"])
            assert e <= M_REL, f"state {k}: calculateMassMatrix differs from mass_matrix by {e:.3g} (relative)"
            sc = eq_scale(s)
            et = rel(bm.inverse_dynamics(s["q"], s["qd"], s["qdd"]["aba"]), s["tau"], sc)
            assert et <= TAU_REL, f"state {k}: calculateInverseDynamics(q, qd, qdd_aba) − tau = {et:.3g}·s"
            ec = rel(bm.inverse_dynamics(s["q"], s["qd"], np.zeros(bm.nv)), s["bias"], sc)
            assert ec <= TAU_REL, f"state {k}: calculateInverseDynamics(q, qd, 0) − bias = {ec:.3g}·s"
            worst_m, worst_tau, worst_c = max(worst_m, e), max(worst_tau, et), max(worst_c, ec)
    report(
        f"articulated {mechanism} hinge vs pybullet btInverseDynamics: M {worst_m:.1e} (rel. max|M|), "
        f"ID(qdd_aba) − tau {worst_tau:.1e}, ID(0) − bias {worst_c:.1e} (rel. max(|tau|, |C|))"
    )


def test_gravity_reaches_the_bias():
    """--gravity changes C as pybullet's inverse dynamics with that gravity says (M unchanged)."""
    d, d0 = dynamics("chain:7", "hinge", 3.7), dynamics("chain:7", "hinge")
    assert d["model"]["gravity"] == pytest.approx([0, -3.7, 0], abs=1e-12)
    with ab.BulletMechanism(d["model"]) as bm:
        for s, s0 in zip(d["states"], d0["states"], strict=True):
            assert s["q"] == s0["q"] and s["mass_matrix"] == s0["mass_matrix"]
            assert rel(bm.inverse_dynamics(s["q"], s["qd"], np.zeros(bm.nv)), s["bias"], eq_scale(s)) <= TAU_REL
            assert rel(s["bias"], s0["bias"]) > 1e-3


# --- Bullet's simulator (btMultiBody): forward dynamics, hinges and ball joints -------------------


@pytest.mark.parametrize("case", CASES)
def test_accelerations_mass_matrix_and_bias_match_btmultibody(case, report):
    d = case_dynamics(case)
    model = d["model"]
    worst = dict.fromkeys(("qdd", "M", "C", "M_jac"), 0.0)
    with ab.BulletMechanism(model) as bm:
        for k, s in enumerate(d["states"]):
            qdd = bm.forward(s["q"], s["qd"], s["tau"])
            for method in METHODS:
                e = rel(s["qdd"][method], qdd)
                assert e <= QDD_REL, f"state {k}: qdd {method} differs from btMultiBody's by {e:.3g} (relative)"
                worst["qdd"] = max(worst["qdd"], e)
            m_inv = bm.forward_mass_matrix_inverse(s["q"], s["qd"])
            e = rel(np.linalg.inv(m_inv), s["mass_matrix"])
            assert e <= M_REL, f"state {k}: btMultiBody's M differs from mass_matrix by {e:.3g} (relative)"
            ec = rel(bm.forward_bias(s["q"], s["qd"], m_inv), s["bias"], eq_scale(s))
            assert ec <= TAU_REL, f"state {k}: btMultiBody's C differs from bias by {ec:.3g}·s"
            ej = rel(fx.jacobian_mass_matrix(model, s["q"]), s["mass_matrix"])
            assert ej <= M_REL, f"state {k}: the Jacobians' M differs from mass_matrix by {ej:.3g} (relative)"
            worst["M"], worst["C"], worst["M_jac"] = max(worst["M"], e), max(worst["C"], ec), max(worst["M_jac"], ej)
    report(
        f"articulated {case} vs btMultiBody: qdd (aba, crba, baraff) {worst['qdd']:.1e} (rel. max|qdd|), "
        f"M {worst['M']:.1e}, C {worst['C']:.1e}; numpy Jacobian M {worst['M_jac']:.1e}"
    )


@pytest.mark.parametrize("case", CASES)
def test_the_three_in_house_methods_agree(case, report):
    d = case_dynamics(case)
    worst = worst_eq = 0.0
    for k, s in enumerate(d["states"]):
        qdd = {m: np.asarray(s["qdd"][m]) for m in METHODS}
        for a, b in [("crba", "aba"), ("baraff", "aba"), ("baraff", "crba")]:
            e = rel(qdd[a], qdd[b])
            assert e <= QDD_REL, f"state {k}: qdd {a} and {b} differ by {e:.3g} (relative)"
            worst = max(worst, e)
        # the CLI's own numbers satisfy M·qdd + C = tau
        lhs = np.asarray(s["mass_matrix"]) @ qdd["aba"] + np.asarray(s["bias"])
        e = rel(lhs, s["tau"], eq_scale(s))
        assert e <= QDD_REL, f"state {k}: M·qdd_aba + bias − tau = {e:.3g}·s"
        worst_eq = max(worst_eq, e)
    report(f"articulated {case}: aba/crba/baraff spread {worst:.1e}, M·qdd + C − tau {worst_eq:.1e}")


# --- what pybullet 3.2.7 does with ball joints (facts the oracle relies on) ------------------------


def _error_chain(e: BaseException) -> str:
    parts = []
    while e is not None:
        parts.append(str(e))
        e = e.__cause__ or e.__context__
    return " | ".join(parts)


def test_pybullet_inverse_dynamics_refuses_quaternions():
    import pybullet

    d = dynamics("chain:2", "ball")
    s = d["states"][0]
    with ab.BulletMechanism(d["model"]) as bm:
        with pytest.raises((SystemError, pybullet.error)) as e:
            bm.p.calculateInverseDynamics(bm.uid, list(s["q"]), list(s["qd"]), [0.0] * bm.nv)
        assert "Error in calculateInverseDynamics, please check arguments" in _error_chain(e.value)
        with pytest.raises(ab.UnsupportedJoint):
            bm.inverse_dynamics(s["q"], s["qd"], s["qdd"]["aba"])
        with pytest.raises(ab.UnsupportedJoint):
            bm.mass_matrix(s["q"])


def _ball_joints_at_parent_origin(model: dict) -> dict:
    z = copy.deepcopy(model)
    for b in z["bodies"]:
        if b["joint"] == "ball":
            b["origin"] = [0.0, 0.0, 0.0]
    return z


@pytest.mark.parametrize("mechanism", ["chain:7", "tree:7"])
def test_pybullet_tree_puts_ball_joints_at_the_parents_origin(mechanism, report):
    """pybullet's calculateMassMatrix / calculateInverseDynamics of a ball mechanism (positions as
    its Euler angles) are those of the mechanism with every ball joint's origin zeroed (to ~1e-14),
    far from the CLI's and from btMultiBody's: why ball mechanisms are checked against btMultiBody."""
    d = dynamics(mechanism, "ball")
    model = d["model"]
    off = 0.0
    with ab.BulletMechanism(model) as bm, ab.BulletMechanism(_ball_joints_at_parent_origin(model)) as bz:
        for s in d["states"]:
            mt = bm.tree_mass_matrix(s["q"])
            assert rel(mt, bz.forward_mass_matrix(s["q"])) < 1e-9
            assert rel(mt, fx.jacobian_mass_matrix(_ball_joints_at_parent_origin(model), s["q"])) < 1e-9
            c = bm.tree_inverse_dynamics(s["q"], s["qd"], np.zeros(bm.nv))
            assert rel(c, bz.forward_bias(s["q"], s["qd"])) < 1e-8
            off = max(off, rel(mt, s["mass_matrix"]))
    assert off > 0.1
    report(
        f"articulated {mechanism} ball: pybullet's calculateMassMatrix is off by {off:.2f} (rel.) "
        "= the same mechanism with its ball joints at the parents' origins"
    )


# --- the pybullet side on hand-made mechanisms (no CLI) --------------------------------------------


def test_double_pendulum_closed_form():
    """pybullet (both implementations) on a planar double pendulum, against its closed form."""
    d = fx.double_pendulum(states=6)
    with ab.BulletMechanism(d["model"]) as bm:
        for s in d["states"]:
            sc = eq_scale(s)
            assert rel(bm.mass_matrix(s["q"]), s["mass_matrix"]) < 1e-12
            assert rel(bm.inverse_dynamics(s["q"], s["qd"], s["qdd"]["aba"]), s["tau"], sc) < 1e-12
            assert rel(bm.inverse_dynamics(s["q"], s["qd"], [0, 0]), s["bias"], sc) < 1e-12
            assert rel(bm.forward(s["q"], s["qd"], s["tau"]), s["qdd"]["aba"]) < 1e-12
            # no torque is left over from the step before
            assert (
                rel(bm.forward(s["q"], s["qd"], [0, 0]), np.linalg.solve(s["mass_matrix"], -np.array(s["bias"])))
                < 1e-12
            )
            assert rel(bm.forward_mass_matrix(s["q"]), s["mass_matrix"]) < 1e-12
            assert rel(bm.forward_bias(s["q"], s["qd"]), s["bias"], sc) < 1e-12


@pytest.mark.parametrize("ball", [True, False], ids=["ball", "hinge"])
def test_frames_and_conventions_on_a_twisted_tree(ball):
    """Turned joint frames, tilted hinge axes, off-diagonal inertias (Bullet's inertial frame ≠ the
    body frame), offset centres of mass and a renumbered tree: pybullet's poses, angular
    velocities and btMultiBody's M⁻¹ against numpy's forward kinematics and Jacobians."""
    model = fx.twisted(ball)
    rng = np.random.default_rng(11)
    with ab.BulletMechanism(model) as bm:
        assert bm.order == [0, 1, 3, 2]
        assert any(np.any(rc - np.eye(3)) for rc in bm.rc)
        for _ in range(3):
            q, qd, tau = fx.random_state(model, rng)
            bm.set_state(q, qd)
            for (pos, rot), (pos_ref, rot_ref) in zip(bm.com_frames(), ab.world_com_frames(model, q), strict=True):
                assert np.abs(pos - pos_ref).max() < 1e-12 and np.abs(rot - rot_ref).max() < 1e-12
            for w, wr in zip(bm.world_angular_velocities(), _world_angular_velocities(model, q, qd), strict=True):
                assert np.abs(w - wr).max() < 1e-12
            m_inv = bm.forward_mass_matrix_inverse(q, qd)
            assert rel(m_inv, m_inv.T) < 1e-12, "btMultiBody's M⁻¹ is not symmetric: a motor or a frame is off"
            assert rel(np.linalg.inv(m_inv), fx.jacobian_mass_matrix(model, q)) < 1e-12
            if not ball:
                assert rel(bm.mass_matrix(q), fx.jacobian_mass_matrix(model, q)) < 1e-12
                qdd = bm.forward(q, qd, tau)
                assert rel(bm.inverse_dynamics(q, qd, qdd), tau, max(np.abs(tau).max(), 1.0)) < 1e-12


def test_a_model_that_breaks_the_contract_is_refused():
    model = fx.twisted(True)
    bad = copy.deepcopy(model)
    bad["bodies"][2]["parent"] = 3
    with pytest.raises(ValueError, match="earlier body"):
        ab.check_model(bad)
    bad = copy.deepcopy(model)
    bad["bodies"][1]["axis"] = [0, 0, 2]
    with pytest.raises(ValueError, match="unit"):
        ab.check_model(bad)
    bad = copy.deepcopy(model)
    bad["nv"] += 1
    with pytest.raises(ValueError, match="nq/nv"):
        ab.check_model(bad)


def test_matrix_quat_round_trips():
    rng = np.random.default_rng(2)
    for _ in range(50):
        v = rng.normal(size=4)
        q = v / np.linalg.norm(v) * (1 if v[3] >= 0 else -1)
        assert np.abs(ab.matrix_quat(ab.quat_matrix(q)) - q).max() < 1e-14
    for r in [np.diag([1.0, -1, -1]), np.diag([-1.0, 1, -1]), np.diag([-1.0, -1, 1])]:
        assert np.abs(ab.quat_matrix(ab.matrix_quat(r)) - r).max() < 1e-15


# --- the builders, the motors, pybullet's API limits -----------------------------------------------


@pytest.mark.parametrize("case", ["chain:12 ball", "tree:12 hinge", "tree:7 ball", "skeleton walk"])
def test_the_urdf_builder_builds_the_same_mechanism(case):
    """The URDF builder (needed from 128 links on) against the CLI, as createMultiBody's is."""
    d = case_dynamics(case)
    model = d["model"]
    with ab.BulletMechanism(model, builder="urdf") as bm:
        assert bm.builder == "urdf"
        for s in d["states"]:
            bm.set_state(s["q"], s["qd"])
            for (pos, rot), (pos_ref, rot_ref) in zip(bm.com_frames(), ab.world_com_frames(model, s["q"]), strict=True):
                assert np.abs(pos - pos_ref).max() < 1e-12 and np.abs(rot - rot_ref).max() < 1e-12
            assert rel(bm.forward(s["q"], s["qd"], s["tau"]), s["qdd"]["aba"]) <= QDD_REL
            assert rel(bm.forward_mass_matrix(s["q"]), s["mass_matrix"]) <= M_REL
            if not bm.has_ball:
                assert rel(bm.mass_matrix(s["q"]), s["mass_matrix"]) <= M_REL


def _motors_on(bm: ab.BulletMechanism) -> None:
    """pybullet's default motors back on (hold still, at a large force)."""
    p = bm.p
    for i in bm.order:
        if bm.model["bodies"][i]["joint"] == "hinge":
            p.setJointMotorControl2(bm.uid, bm.link[i], p.VELOCITY_CONTROL, targetVelocity=0, force=1000)
        else:
            p.setJointMotorControlMultiDof(
                bm.uid,
                bm.link[i],
                p.POSITION_CONTROL,
                targetPosition=[0, 0, 0, 1],
                targetVelocity=[0, 0, 0],
                positionGain=0.2,
                velocityGain=1.0,
                force=[1000.0] * 3,
            )


@pytest.mark.parametrize("joint", ab.JOINTS)
def test_the_motors_are_off_and_inert_at_zero_iterations(joint):
    """At 1 solver iteration the switched-off motors leave qdd passive and motors on change it by
    O(1) (so the checks can fail); at 0 iterations even motors on leave it passive."""
    d = dynamics("chain:7", joint)
    for iterations, on, passive in [(1, False, True), (1, True, False), (0, True, True)]:
        with ab.BulletMechanism(d["model"], iterations=iterations) as bm:
            if on:
                _motors_on(bm)
            for s in d["states"]:
                e = rel(bm.forward(s["q"], s["qd"], s["tau"]), s["qdd"]["aba"])
                assert (e <= QDD_REL) == passive, f"{iterations} iterations, motors {'on' if on else 'off'}: {e:.3g}"


@pytest.mark.parametrize("joint, fits, n", [("hinge", 121, 122), ("ball", 30, 31)])
def test_pybullet_api_limits(joint, fits, n):
    """A model past pybullet's API arrays (128 positions, velocities, links) is built but its state
    is neither set nor read, and it must run at 0 solver iterations (its motors stay on)."""
    small = dynamics(f"chain:{fits}", joint)
    with ab.BulletMechanism(small["model"]) as bm:
        assert bm.fits_api and bm.motors_on == 0
        s = small["states"][0]
        assert rel(bm.forward(s["q"], s["qd"], s["tau"]), s["qdd"]["aba"]) <= QDD_REL
    big = dynamics(f"chain:{n}", joint)
    with ab.BulletMechanism(big["model"]) as bm:
        assert not bm.fits_api and bm.motors_on == n
        with pytest.raises(ValueError, match="neither set nor read"):
            bm.set_state(big["states"][0]["q"], big["states"][0]["qd"])
    with pytest.raises(ValueError, match="0 solver iterations"):
        ab.BulletMechanism(big["model"], iterations=1)
    with pytest.raises(ValueError, match="fewer than 128 links"):
        ab.BulletMechanism(dynamics("chain:128", "hinge")["model"], builder="create")


def test_the_bench_releases_the_root_joint():
    """The benchmark's start (the root's zero pose turned) is the model at its zero coordinates
    with the root joint at the angle (about its hinge axis, or the root body's z)."""
    from validation.articulated import bench

    for joint in ab.JOINTS:
        model = dynamics("tree:7", joint)["model"]
        zero = np.zeros(model["nq"])
        for b in model["bodies"]:
            if b["joint"] == "ball":
                zero[b["q_index"] + 3] = 1.0
        q = zero.copy()
        if joint == "hinge":
            q[0] = 0.7
        else:
            q[:4] = [0.0, 0.0, math.sin(0.35), math.cos(0.35)]
        got = ab.world_com_frames(bench.released(model, 0.7), zero)
        for (pos, rot), (pos_ref, rot_ref) in zip(got, ab.world_com_frames(model, q), strict=True):
            assert np.abs(pos - pos_ref).max() < 1e-12 and np.abs(rot - rot_ref).max() < 1e-12


# --- the benchmark's command ----------------------------------------------------------------------


def test_bench_prints_its_rows():
    cmd = [sys.executable, "-m", "validation", "articulated", "bench", "--mechanism", "chain", "--joint", "ball"]
    cmd += ["--n", "3,31", "--steps", "20", "--repeats", "2", "--pantin", str(pantin.pantin_cli())]
    out = subprocess.run(cmd, cwd=pantin.ROOT, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    r = json.loads(out.stdout)
    assert r["engine"] == ab.engine() and [row["n"] for row in r["rows"]] == [3, 31]
    assert [row["path"] for row in r["rows"]] == ["api", "loadBullet"]
    for row in r["rows"]:
        assert row["joint"] == "ball" and row["steps"] == 20 and row["nv"] == 3 * row["n"]
        assert row["ms_per_step"] > 0 and math.isfinite(row["ms_per_step"])
        assert row["ms_per_step_loadbullet"] > 0
    assert r["rows"][0]["mass_matrix_ms"] > 0 and r["rows"][1]["mass_matrix_ms"] is None
