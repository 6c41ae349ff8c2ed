"""The SIMBICON chapter against an independent numpy oracle: the planar biped's Lagrangian
dynamics and kinematics (validation/simbicon/biped.py) against ``pantin simbicon dynamics``
(the articulated chapter's ABA on the biped of core-rs/src/simbicon/biped.rs), and the
SIMBICON law (validation/simbicon/controller.py, from the paper) against the torques, targets and
FSM transitions of a walk traced by ``pantin simbicon trace``.

The oracle is told only the model's constants (masses, lengths, foot height, heel offset) and
the inertias about z that the CLI prints (checked against biped.rs's documented formulas); the
geometry, the coordinates' meaning and the equations are its own.

Tolerances (measured errors under "oracle numbers"):

- q̈ (relative 1e-10 of max|q̈| of the state): the CLI's ABA and the oracle's M⁻¹(τ − C q̇ − G)
  are two float64 computations of the same solution; cond(M) ≤ 2e4 at these states, so the
  rounding bound is cond·ε·(a few) ≈ 1e-11. Measured: ~1e-15.
- The oracle's own forms (complex-step Lagrange against d'Alembert's J̇ q̇ by hand, hand
  Jacobians against complex-step ones, G against ∂V/∂q): 1e-12 relative of the term's scale.
- Kinematics (absolute 1e-12 m, m/s): sums of a few O(1) products. Measured: ~1e-16.
- Torques (absolute 1e-9 · max(1, |τ|) N·m), d, v, targets (1e-12): the same formulas on the
  same float64 state; the PD's kp = 300 amplifies an angle rounding of 1e-16 to 3e-14 N·m.
- Flight (no foot touching): (q̇ₙ₊₁ − q̇ₙ)/h against the oracle's q̈ at (qₙ, q̇ₙ, τₙ): 1e-8 relative
  of max|q̈| plus 2e-11 m/s² of rounding of q̇ over h = 1e-4 s (ε·|q̇|/h).
- The FSM: exact, in steps.

Each comparison is also made against a wrong model or a wrong law, to show the tolerance would
catch it: q̈ of a foot's inertia taken about the ankle, a heel offset of 0.06 m, a trunk 2 %
heavier, g = 9.8; the centre of mass of a trunk hanging down from the hip; torques without the
feedback, without the limit, without the stance-hip rule, in the joints' frames, with kd = 29,
and with the stance hip compensating the swing hip's unlimited torque; flight
steps computed without the joint torques; explicit instead of symplectic Euler.
"""

from __future__ import annotations

import dataclasses
import functools
import json
import subprocess

import numpy as np
import pytest

from validation.common import pantin
from validation.simbicon import controller as ctl
from validation.simbicon.biped import LINKS, NQ, Biped

SEED = 5
STATES = 50
QDD_REL = 1e-10
SELF_REL = 1e-12
KIN_ABS = 1e-12
TAU_REL = 1e-9
READ_ABS = 1e-12
FLIGHT_REL = 1e-8
#: the paper's §7 gains at every joint; the chapter's default torque limit
PAPER = ctl.Gains(kp=300.0, kd=30.0, limit=1000.0)


def pantin_json(*args: str) -> dict:
    cmd = [str(pantin.pantin_cli()), *args]
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        pytest.fail(f"{' '.join(cmd)} failed ({out.returncode}): {out.stderr.strip()}", pytrace=False)
    return json.loads(out.stdout)


@functools.cache
def dynamics(gravity: float) -> dict:
    return pantin_json("simbicon", "dynamics", "--states", str(STATES), "--seed", str(SEED), "--gravity", str(gravity))


@functools.cache
def gaits() -> dict:
    table = pantin_json("simbicon", "gaits")["gaits"]
    return {g["name"]: [{k: v for k, v in r.items() if k != "states"} for r in g["rows"]] for g in table}


@functools.cache
def trace(gait: str, sets: tuple[tuple[str, str], ...] = (), seconds: float = 3.0, every: int = 10) -> dict:
    args = ["simbicon", "trace", "--gait", gait, "--seconds", str(seconds), "--every", str(every)]
    if sets:
        args += ["--set", ",".join(f"{k}={v}" for k, v in sets)]
    return pantin_json(*args)


def biped_of(d: dict, **change) -> Biped:
    inertia = tuple(b["inertia_zz"] for b in d["bodies"] if b["mass"] > 0)
    b = Biped.from_constants(d["constants"], d["gravity"], inertia)
    return dataclasses.replace(b, **change) if change else b


def arrays(d: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    s = d["states"]
    return tuple(np.array([x[k] for x in s]) for k in ("q", "qd", "tau", "qdd"))


def qdd_error(b: Biped, d: dict) -> float:
    q, qd, tau, qdd = arrays(d)
    return float((np.abs(b.qdd(q, qd, tau) - qdd).max(-1) / np.abs(qdd).max(-1)).max())


# --- the model -----------------------------------------------------------------------------------


def test_the_cli_prints_the_documented_biped():
    d = dynamics(9.81)
    c = d["constants"]
    # the paper's masses and lengths (§7)
    paper = {"trunk": (70.0, 0.48), "thigh": (5.0, 0.45), "shank": (4.0, 0.45), "foot": (1.0, 0.20)}
    for link, (m, length) in paper.items():
        assert (c[f"{link}_mass"], c[f"{link}_length"]) == (m, length), link
    bodies = [b for b in d["bodies"] if b["mass"] > 0]
    assert [b["name"] for b in bodies] == LINKS
    assert [b["q_index"] for b in d["bodies"]] == list(range(NQ))
    got = np.array([b["inertia_zz"] for b in bodies])
    want = np.array(Biped.documented_inertia(c))
    assert np.abs(got / want - 1).max() < SELF_REL
    assert all(s["tau"][:3] == [0.0, 0.0, 0.0] for s in d["states"])


def test_the_oracle_forms_agree_with_each_other(report):
    d = dynamics(9.81)
    b = biped_of(d)
    q, qd, _, _ = arrays(d)
    lag, dal = b.bias(q, qd), b.bias_dalembert(q, qd)
    e_bias = float((np.abs(lag - dal).max(-1) / np.abs(dal).max(-1)).max())
    # hand Jacobians against the complex step of the positions; G against ∂V/∂q likewise
    names = [*b.COMS, "heel_a", "toe_b", "ankle_b"]
    h = 1e-30
    jc, vc = [], []
    for k in range(NQ):
        z = q.astype(complex)
        z[:, k] += 1j * h
        jc.append(b.positions(z, names).imag / h)
        vc.append(b.potential(z).imag / h)
    e_jac = float(np.abs(np.stack(jc, axis=-1) - b.jacobians(q, names)).max())
    e_g = float(np.abs(np.stack(vc, axis=-1) - b.gravity_vector(q)).max() / np.abs(b.gravity_vector(q)).max())
    # M is symmetric positive definite and its base block is the total mass
    m = b.mass_matrix(q)
    assert np.abs(m - np.swapaxes(m, -1, -2)).max() < SELF_REL * np.abs(m).max()
    assert np.all(np.linalg.eigvalsh(m) > 0)
    assert np.abs(m[:, :2, :2] - b.total_mass * np.eye(2)).max() < SELF_REL * b.total_mass
    report(f"simbicon oracle: Lagrange vs d'Alembert bias {e_bias:.1e}, Jacobians {e_jac:.1e}, G {e_g:.1e}")
    assert e_bias < SELF_REL and e_jac < SELF_REL and e_g < SELF_REL


@pytest.mark.parametrize("gravity", [9.81, 0.0])
def test_the_accelerations_are_the_lagrangian(gravity, report):
    d = dynamics(gravity)
    b = biped_of(d)
    assert b.gravity == gravity
    q, *_ = arrays(d)
    cond = float(np.linalg.cond(b.mass_matrix(q)).max())
    err = qdd_error(b, d)
    report(
        f"simbicon q̈ (g = {gravity}): {STATES} states, max rel err {err:.1e} (tol {QDD_REL:g}), cond(M) ≤ {cond:.1e}"
    )
    assert cond * 1e-16 < 0.1 * QDD_REL
    assert err < QDD_REL


def test_a_wrong_model_is_caught(report):
    d = dynamics(9.81)
    inertia = list(biped_of(d).inertia)
    lf, hh = d["constants"]["foot_length"], d["constants"]["foot_height"]
    # the foot's inertia about the ankle instead of its centre (parallel axis: + m r²)
    about_ankle = list(inertia)
    for i in (3, 6):
        about_ankle[i] += (0.5 * lf - d["constants"]["heel"]) ** 2 + (0.5 * hh) ** 2
    wrong = {
        "foot inertia about the ankle": biped_of(d, inertia=tuple(about_ankle)),
        "heel offset 0.06 m": biped_of(d, heel=0.06),
        "trunk 2 % heavier": biped_of(d, trunk_mass=1.02 * d["constants"]["trunk_mass"]),
        "gravity 9.8": biped_of(d, gravity=9.8),
    }
    errs = {k: qdd_error(b, d) for k, b in wrong.items()}
    report("simbicon q̈ of wrong models: " + ", ".join(f"{k} {e:.1e}" for k, e in errs.items()))
    assert min(errs.values()) > 1e3 * QDD_REL


def test_the_kinematics_agree(report):
    d = dynamics(9.81)
    b = biped_of(d)
    q, qd, _, _ = arrays(d)
    k = b.kinematics(q, qd)
    errs = {}
    for key in ("com", "com_v", "knee", "ankle", "sole", "sole_v", "link", "link_w"):
        got = np.array([s["kinematics"][key] for s in d["states"]])
        assert got.shape == k[key].shape, key
        errs[key] = float(np.abs(got - k[key]).max())
    report("simbicon kinematics: max abs err " + ", ".join(f"{k} {e:.0e}" for k, e in errs.items()))
    assert max(errs.values()) < KIN_ABS
    # a trunk hanging down from the hip (its centre of mass L/2 below it) would be 70·0.48/90 m off
    cli = np.array([s["kinematics"]["com"] for s in d["states"]])
    up = np.stack([-np.sin(q[:, 2]), np.cos(q[:, 2])], -1)
    hanging = k["com"] - b.trunk_mass * b.trunk_length / b.total_mass * up
    assert np.linalg.norm(cli - hanging, axis=-1).min() > 1e9 * KIN_ABS


# --- the controller ------------------------------------------------------------------------------

#: (gait, --set) of the traced runs: the paper's walk, run (a timed 0 s state), fast run (one row,
#: at the torque limit), skipping (four rows; it falls), a walk with a torque limit that binds,
#: and the ablations
CASES = [
    ("walk", ()),
    ("run", ()),
    ("fast_run", ()),
    ("skipping", ()),
    ("walk", (("torque_limit", "150"),)),
    ("walk", (("kp", "400"), ("kd", "25"))),
    ("in_place_walk", (("balance_feedback", "off"),)),
    ("walk", (("world_frame", "off"),)),
    ("walk", (("stance_hip_rule", "off"),)),
]


def case_id(c) -> str:
    return c[0] + "".join(f" {k}={v}" for k, v in c[1])


def gains_of(sets) -> ctl.Gains:
    kw = {}
    names = {"torque_limit": "limit", "kp": "kp", "kd": "kd"}
    for k, v in sets:
        kw[names.get(k, k)] = float(v) if k in names else v == "on"
    return dataclasses.replace(PAPER, **kw)


def biped_model() -> Biped:
    return biped_of(dynamics(9.81))


def traced(tr: dict) -> dict[str, np.ndarray]:
    """The trace's records as arrays."""
    recs = tr["records"]
    keys = ("step", "t", "q", "qd", "state", "contact", "stance", "d", "v", "targets", "torso", "tau")
    return {k: np.array([r[k] for r in recs]) for k in keys}


def tau_error(got: np.ndarray, want: np.ndarray) -> np.ndarray:
    return np.abs(got - want) / np.maximum(1.0, np.abs(want))


@pytest.mark.parametrize("case", CASES, ids=case_id)
def test_the_torques_are_the_simbicon_law(case, report):
    gait, sets = case
    tr = trace(gait, sets)
    rows = gaits()[gait]
    g = gains_of(sets)
    cfg = tr["config"]
    assert cfg["rows"] == rows, "the run's rows are not Table 1's"
    assert (cfg["kp"], cfg["kd"], cfg["torque_limit"]) == (g.kp, g.kd, g.limit)
    r = traced(tr)
    assert len(r["step"]) > 100
    want = ctl.torques(biped_model(), r["q"], r["qd"], r["state"], rows, g)
    assert np.array_equal(r["stance"], want["stance"])
    e_tau = float(tau_error(r["tau"], want["tau"]).max())
    e_torso = float(tau_error(r["torso"], want["torso"]).max())
    e_read = max(float(np.abs(r[k] - want[k]).max()) for k in ("d", "v", "targets"))
    clamped = int(np.any(np.abs(want["tau"]) >= g.limit, axis=-1).sum())
    n = len(rows)
    cd = np.array([x["cd"] for x in rows])[r["state"] % n]
    cv = np.array([x["cv"] for x in rows])[r["state"] % n]
    feedback = float(np.abs(cd * want["d"] + cv * want["v"]).max()) if g.balance_feedback else 0.0
    report(
        f"simbicon torques, {case_id(case)}: {len(r['step'])} steps to t = {r['t'][-1]:.2f} s"
        f"{' (fell)' if tr['fall'] else ''}, max rel err {e_tau:.1e} (tol {TAU_REL:g}),"
        f" d/v/targets {e_read:.1e}, {clamped} steps at the limit, largest feedback {feedback:.2f} rad"
    )
    assert e_tau < TAU_REL and e_torso < TAU_REL
    assert e_read < READ_ABS
    if g.limit < 1000:
        assert clamped > 0, "the limit never binds: the case tests nothing"
    if g.balance_feedback:
        # the feedback moves the target by more than the tolerance could hide (kp · 0.01 rad = 3 N·m)
        assert feedback > 0.01


def test_a_wrong_law_is_caught(report):
    """The same comparison against laws that differ from SIMBICON's in one point."""
    b = biped_model()
    rows = gaits()["walk"]
    limited = (("torque_limit", "150"),)
    cases = {
        "no feedback": ((), dataclasses.replace(PAPER, balance_feedback=False)),
        "no limit": (limited, dataclasses.replace(PAPER, limit=1e9)),
        "hip rule off": ((), dataclasses.replace(PAPER, stance_hip_rule=False)),
        "joints' frames": ((), dataclasses.replace(PAPER, world_frame=False)),
        "kd 29": ((), dataclasses.replace(PAPER, kd=29.0)),
    }
    errs = {}
    for name, (sets, wrong) in cases.items():
        r = traced(trace("walk", sets))
        want = ctl.torques(b, r["q"], r["qd"], r["state"], rows, wrong)["tau"]
        errs[name] = float(tau_error(r["tau"], want).max())
    # the stance hip compensating the swing hip's unlimited torque, not the applied one
    r = traced(trace("walk", limited))
    out = ctl.torques(b, r["q"], r["qd"], r["state"], rows, dataclasses.replace(gains_of(limited), limit=1e9))
    i = np.arange(len(r["step"]))
    st = out["stance"]
    alt = np.clip(-out["torso"] - out["tau"][i, 3 * (1 - st)], -150, 150)
    errs["stance hip from the unlimited swing torque"] = float(tau_error(r["tau"][i, 3 * st], alt).max())
    report("simbicon torques of wrong laws: " + ", ".join(f"{k} {e:.1e}" for k, e in errs.items()))
    assert min(errs.values()) > 1e3 * TAU_REL


def touching(b: Biped, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Whether a corner of each foot is below the (flat, y = 0) ground ((..., 2)), and whether
    that is decided beyond rounding (no corner within 1e-12 m of it; (...))."""
    y = b.kinematics(q, np.zeros_like(q))["sole"][..., 1]
    return (y < 0).any(-1), np.abs(y).min(axis=(-1, -2)) > 1e-12


@pytest.mark.parametrize("gait", ["walk", "run", "skipping", "fast_run"])
def test_the_fsm_follows_its_rows(gait, report):
    tr = trace(gait)
    rows = gaits()[gait]
    n = len(rows)
    h = tr["config"]["dt"]
    b = biped_model()
    ts = tr["transitions"]
    r = traced(tr)
    on, sure = touching(b, r["q"])
    at = {int(s): i for i, s in enumerate(r["step"])}
    assert ts[0] == {"step": 0, "time": 0.0, "state": 0, "cause": "start"}
    # every traced step's state is the last one entered, its contact flags the soles below ground
    starts = np.array([t["step"] for t in ts])
    entered = np.array([t["state"] for t in ts])[np.searchsorted(starts, r["step"], side="right") - 1]
    assert np.array_equal(r["state"], entered)
    assert np.array_equal(r["contact"][sure], on[sure])
    timed = contact = 0
    for k, t in enumerate(ts):
        row = rows[t["state"] % n]
        sw = 1 - t["state"] // n
        end = ts[k + 1] if k + 1 < len(ts) else None
        assert end is None or end["state"] == (t["state"] + 1) % (2 * n)
        if row["dt"] != "fc":
            steps = round(row["dt"] / h)
            if end is None:
                assert tr["steps"] - t["step"] <= steps
                continue
            assert end["cause"] == "timer" and end["step"] - t["step"] == steps
            assert abs((end["step"] - t["step"]) * h - row["dt"]) <= 0.5 * h
            timed += 1
        else:
            last = end["step"] if end else tr["steps"]
            # the swing foot clear of the ground at every traced step of the state…
            inside = (r["step"] >= t["step"]) & (r["step"] < last) & sure
            assert not on[inside, sw].any(), (
                f"state {t['state']} from step {t['step']} went on with the swing foot down"
            )
            if end is None:
                continue
            # …and down at the step that ended it (the trace holds it, and the step before)
            assert end["cause"] == "contact"
            assert on[at[end["step"]], sw]
            if end["step"] > t["step"]:
                assert end["step"] - 1 in at
            contact += 1
    report(
        f"simbicon FSM, {gait}: {timed} timed states of exactly dt, {contact} contact-ended states,"
        f" {int(sure.sum())} contact flags checked"
    )
    assert timed + contact >= 3
    if any(row["dt"] == "fc" for row in rows):
        assert contact >= 1


def test_flight_follows_the_dynamics(report):
    """A running trace, every step: with no foot touching (and no push), one symplectic Euler step
    of the oracle's q̈ at the traced state and torques gives the next traced velocity, and every
    step's q advances by h times the new velocity."""
    tr = trace("run", seconds=1.5, every=1)
    h = tr["config"]["dt"]
    b = biped_model()
    r = traced(tr)
    q, qd = r["q"], r["qd"]
    assert np.all(np.diff(r["step"]) == 1)
    # q_{n+1} = q_n + h q̇_{n+1} (symplectic Euler), to a few ulps
    e_pos = np.abs(q[1:] - q[:-1] - h * qd[1:]).max()
    alt = np.abs(q[1:] - q[:-1] - h * qd[:-1]).max()
    assert e_pos < 1e-14 < 1e-3 * alt
    on, sure = touching(b, q)
    idx = np.flatnonzero(~r["contact"][:-1].any(-1) & ~on[:-1].any(-1) & sure[:-1])
    assert len(idx) > 500
    tau = np.zeros((len(idx), NQ))
    tau[:, 3:] = r["tau"][idx]
    want = b.qdd(q[idx], qd[idx], tau)
    got = (qd[idx + 1] - qd[idx]) / h
    scale = np.abs(want).max(-1, keepdims=True)
    rounding = 4e-16 * np.abs(qd[idx + 1]).max(-1, keepdims=True) / h
    e = (np.abs(got - want) / (FLIGHT_REL * scale + rounding)).max()
    rel = float((np.abs(got - want) / scale).max())
    report(
        f"simbicon flight: {len(idx)} steps, max rel err of q̈ {rel:.1e} (tol {FLIGHT_REL:g} + rounding),"
        f" q update {e_pos:.0e} m"
    )
    assert e < 1
    # the joint torques do enter: without them the velocities miss
    zero = b.qdd(q[idx], qd[idx], np.zeros_like(tau))
    assert (np.abs(got - zero) / scale).max() > 1e3 * FLIGHT_REL
