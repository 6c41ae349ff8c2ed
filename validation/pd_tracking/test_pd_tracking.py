"""The PD tracking chapter: the per-joint gains and explicit-PD dt limits that the panel shows
(``pantin pd_tracking track --gains``), and one PD joint's step response (``pantin pd_tracking
track`` on a two-body knee), against the independent reference of
validation/pd_tracking/reference.py.

Tolerances.

- Gains, inertias, τmax (relative 1e-12): both sides evaluate the documented formulas in float64
  from the same printed description (``pantin ragdoll describe``; serde_json prints the shortest
  decimal that round-trips and Python parses it exactly). They differ only in operation order and
  in how a quaternion rotates the anchor: a few ulps per term, I a sum of at most 13 terms of
  m·r² and inertias, so ≲ 13 × 10 ε ≈ 3e-14 relative; 1e-12 (≈ 4500 ε) is the bound.
- dt limits (relative 1e-9): the closed form against the spectral-radius bisection (stopped at
  1e-13 relative); the radius is continuous in dt, and rounding in the 2×2 eigenvalues near
  |z| = 1 moves the crossing by ~1e-13 relative.
- The knee's response (degrees). The lab (rapier, float32 bodies) steps with a first-order
  scheme; the exact response is the reduced equation's (RK4, 40 substeps a step). A correct lab
  departs from it by the order of a first-order discretisation: E_h, the largest departure of
  the same equation stepped with the chapter's documented scheme (explicit torque, symplectic
  Euler), computed in the test (0.07° for the 25° step at dt = 1/2000 s), plus float32 rounding
  of the bodies' state, at most one ε₃₂ (1.2e-7 rad) per step accumulated: N ε₃₂. The closed
  form of the small step is exact up to the change of I_eff over the step, bounded by its RK4
  departure, added to the tolerance. Halving of the error with dt (first order) is checked too,
  and the oscillator the gains were tuned for (fixed parent) is shown to miss by ten tolerances,
  so the check can fail.
"""

from __future__ import annotations

import json
import math
import subprocess
from pathlib import Path

import numpy as np
import pytest

from validation.common import pantin
from validation.pd_tracking import reference as ref

WALK = pantin.ROOT / "web" / "public" / "motions" / "walk.bvh"
#: relative tolerance of the gains (module documentation)
GAINS_REL = 1e-12
#: relative tolerance of the dt limits
DT_LIMIT_REL = 1e-9
#: float32 unit roundoff (rapier's bodies), rad per step at most
EPS32 = 2.0**-23
#: the lab's dt for the knee (the chapter's default, s)
DT = 1 / 2000
#: steps after which the knee's error is compared (2.5 ms … 0.3 s)
SAMPLES = [5, 10, 20, 40, 100, 200, 400, 600]
#: the knee runs free: gravity off, root physical, the slide's −kd·θ̇ (no velocity target), the
#: clip held at its last frame, and τmax × 100 (92 N·m) so that the torque never clamps (≤ 4 N·m)
KNEE_PARAMS = {"gravity": 0, "root": 1, "velocity_target": 0, "looped": 0, "tau_knees": 100}


def pantin_json(*args: str) -> dict:
    cmd = [str(pantin.pantin_cli()), *args]
    out = subprocess.run(cmd, capture_output=True, text=True)
    assert out.returncode == 0, f"{' '.join(cmd)}: {out.stderr}"
    return json.loads(out.stdout)


def track(bvh: Path, steps: int, params: dict | None = None, gains: bool = False) -> dict:
    args = ["pd_tracking", "track", "--bvh", str(bvh), "--steps", str(steps)]
    if params:
        args += ["--params", json.dumps(params)]
    got = pantin_json(*args, *(["--gains"] if gains else []))
    assert got["steps"] == steps and got["exploded"] is None, got["exploded"]
    return got


def rel_err(a: float, b: float) -> float:
    return abs(a - b) / max(abs(b), 1e-300)


@pytest.fixture(scope="module")
def walk() -> Path:
    if not WALK.exists():
        pytest.fail(f"{WALK} is missing: run `node scripts/motion-library.mjs`", pytrace=False)
    return WALK


@pytest.fixture(scope="module")
def walk_desc(walk) -> dict:
    return pantin_json("ragdoll", "describe", "--bvh", str(walk))


# --- gains -----------------------------------------------------------------------------------


def check_gains(desc: dict, got: dict, scale: dict[str, float]) -> float:
    """Asserts the printed gains are the reference's; returns the largest relative difference."""
    want = ref.expected_gains(desc, scale)
    rows = got["gains"]
    assert [r["name"] for r in rows] == [w["name"] for w in want]
    assert got["total_mass"] == pytest.approx(sum(b["mass"] for b in desc["bodies"]), rel=GAINS_REL)
    worst = 0.0
    for r, w in zip(rows, want, strict=True):
        assert (r["group"], r["kind"]) == (w["group"], w["kind"]), r["name"]
        for k in ("inertia", "kp", "kd", "tau_max", "dt_limit"):
            if w[k] == 0.0 or math.isinf(w[k]):
                assert r[k] == w[k] or (r[k] is None and math.isinf(w[k])), (r["name"], k, r[k], w[k])
                continue
            e = rel_err(r[k], w[k])
            assert e <= GAINS_REL, f"{r['name']} {k}: {r[k]} vs {w[k]} ({e:.2e})"
            worst = max(worst, e)
    return worst


def test_the_description_closes_every_joint(walk_desc):
    """The anchors the reference measures r from: the same point from both bodies of a joint."""
    assert len(walk_desc["joints"]) == len(walk_desc["bodies"]) - 1
    for j in walk_desc["joints"]:
        a, b = ref.joint_anchor(walk_desc, j)
        assert np.linalg.norm(a - b) < 1e-9, (j["name"], a, b)


def test_gains_follow_the_documented_formulas(walk, walk_desc, report):
    got = track(walk, 1, gains=True)
    worst = check_gains(walk_desc, got, {})
    groups = {r["group"] for r in got["gains"]}
    assert {"hips", "knees", "ankles", "spine", "neck", "shoulders", "elbows"} <= groups
    knee = next(r for r in got["gains"] if r["group"] == "knees")
    report(
        f"pd_tracking gains (walk, {len(got['gains'])} joints): worst relative difference {worst:.1e}; "
        f"knee I = {knee['inertia']:.4f} kg·m², kp = {knee['kp']:.1f} N·m/rad, kd = {knee['kd']:.2f} N·m·s/rad"
    )


def test_the_multipliers_scale_each_group_alone(walk, walk_desc):
    scale = {"kp_knees": 2.0, "kd_elbows": 0.5, "tau_hips": 3.0, "kp_spine": 0.0, "kd_neck": 7.5}
    check_gains(walk_desc, track(walk, 1, scale, gains=True), scale)


# --- the stability limit of explicit PD ------------------------------------------------------


def test_the_closed_form_limit_is_where_symplectic_euler_turns_unstable():
    for omega, zeta, inertia in [(30.0, 1.0, 1.0), (30.0, 1.0, 0.005), (10.0, 0.3, 2.0), (80.0, 3.0, 0.1)]:
        kp, kd = omega**2 * inertia, 2 * zeta * omega * inertia
        lim = ref.dt_limit_closed_form(kp, kd, inertia)
        assert rel_err(ref.dt_limit_spectral(kp, kd, inertia), lim) < DT_LIMIT_REL, (omega, zeta)
        assert ref.spectral_radius(ref.step_matrix(kp, kd, inertia, 0.999 * lim)) <= 1.0
        assert ref.spectral_radius(ref.step_matrix(kp, kd, inertia, 1.001 * lim)) > 1.0
    # "with ζ = 1 that is dt < 0.83/ω" (gains.rs): 2/(1 + √2) = 0.8284, 0.83 to two digits
    assert abs(ref.dt_limit_closed_form(900.0, 60.0, 1.0) * 30.0 - 0.83) <= 0.005


def test_the_panel_limits_are_the_step_matrix_limits(walk):
    got = track(walk, 1, {"kp_ankles": 100, "kd_ankles": 100, "kp_spine": 0}, gains=True)
    for r in got["gains"]:
        lim = ref.dt_limit_spectral(r["kp"], r["kd"], r["inertia"])
        assert rel_err(r["dt_limit"], lim) < DT_LIMIT_REL, (r["name"], r["dt_limit"], lim)
    # ω and ζ are the same for every group, so every default limit is 0.8284/30 s, whatever I
    for r in track(walk, 1, gains=True)["gains"]:
        assert rel_err(r["dt_limit"], 2 / (30 * (1 + math.sqrt(2)))) < GAINS_REL, r["name"]


# --- one PD joint: the two-body knee ---------------------------------------------------------


def knee(tmp_path: Path, theta0: float, theta1: float) -> tuple[Path, ref.TwoBodyHinge, dict]:
    """The knee BVH, its reduced model from ``pantin ragdoll describe`` and its printed gains,
    after checking the geometry the model assumes."""
    bvh = tmp_path / f"knee_{theta0:g}_{theta1:g}.bvh"
    bvh.write_text(ref.hinge_bvh(theta0, theta1), encoding="utf-8")
    desc = pantin_json("ragdoll", "describe", "--bvh", str(bvh))
    assert [b["segment"] for b in desc["bodies"]] == ["pelvis", "shin"]
    (j,) = desc["joints"]
    assert j["kind"] == "hinge"
    lo, hi = j["limits"]["hinge"]
    assert lo < math.radians(min(theta0, theta1)) and math.radians(max(theta0, theta1)) < hi
    p, c = desc["bodies"]
    anchor, other = ref.joint_anchor(desc, j)
    assert np.linalg.norm(anchor - other) < 1e-9
    a1, a2 = np.asarray(p["position"]) - anchor, np.asarray(c["position"]) - anchor
    r1, r2 = float(np.linalg.norm(a1)), float(np.linalg.norm(a2))
    # the centres are on the capsule axes (body +y), the hinge axis (joint-frame x) is normal to
    # both and a principal axis of both (equal transverse moments): the motion is planar
    axis = ref.qrot(p["rotation"], ref.qrot(j["frame_parent"], [1.0, 0.0, 0.0]))
    assert abs(axis @ a1) < 1e-9 * r1 and abs(axis @ a2) < 1e-9 * r2
    for b in (p, c):
        assert b["inertia"][0] == pytest.approx(b["inertia"][2], rel=1e-12)
    # the bones' angle at the build pose is π − θ0 (φ = 0 is the straight leg)
    assert math.acos(a1 @ a2 / (r1 * r2)) == pytest.approx(math.pi - math.radians(theta0), abs=1e-9)
    (g,) = track(bvh, 1, KNEE_PARAMS, gains=True)["gains"]
    model = ref.TwoBodyHinge(
        m1=p["mass"],
        m2=c["mass"],
        j1=p["inertia"][0],
        j2=c["inertia"][0],
        r1=r1,
        r2=r2,
        kp=g["kp"],
        kd=g["kd"],
        theta0=math.radians(theta0),
        theta1=math.radians(theta1),
    )
    return bvh, model, g


def perp(v: np.ndarray) -> np.ndarray:
    """ẑ × v in the plane of the knee."""
    return np.array([-v[1], v[0]])


def cross(r: np.ndarray, v: np.ndarray) -> float:
    """(r × v)·ẑ."""
    return float(r[0] * v[1] - r[1] * v[0])


def kinetic_energy(m: ref.TwoBodyHinge, phi: float, rate: float) -> float:
    """The two bodies' kinetic energy from their own motion, for the knee opening at `rate` with
    zero angular momentum about the fixed centre of mass (the parent's rate solved from it)."""
    a1 = np.array([0.0, m.r1])  # anchor → parent centre; the child's at the angle π − φ from it
    a2 = m.r2 * np.array([math.sin(math.pi - phi), math.cos(math.pi - phi)])
    com = (m.m1 * a1 + m.m2 * a2) / (m.m1 + m.m2)

    def momentum_and_energy(w1: float) -> tuple[float, float]:
        w2 = w1 + rate
        # the anchor moves so that the centre of mass stays: m1 (va + w1 a1⊥) + m2 (va + w2 a2⊥) = 0
        va = -(m.m1 * w1 * perp(a1) + m.m2 * w2 * perp(a2)) / (m.m1 + m.m2)
        v1, v2 = va + w1 * perp(a1), va + w2 * perp(a2)
        ang = m.j1 * w1 + m.j2 * w2 + m.m1 * cross(a1 - com, v1) + m.m2 * cross(a2 - com, v2)
        return ang, 0.5 * (m.j1 * w1**2 + m.j2 * w2**2 + m.m1 * v1 @ v1 + m.m2 * v2 @ v2)

    l0, _ = momentum_and_energy(0.0)
    l1, _ = momentum_and_energy(1.0)
    w1 = -l0 / (l1 - l0)  # the momentum is affine in the parent's rate
    assert abs(momentum_and_energy(w1)[0]) < 1e-12
    return momentum_and_energy(w1)[1]


def test_the_reduced_inertia_is_the_two_bodies_kinetic_energy():
    """Routh's reduction checked on its own: ½ I_eff φ̇² is the kinetic energy of the two bodies
    moving with zero angular momentum, and the slope is I_eff's derivative."""
    m = ref.TwoBodyHinge(m1=0.7, m2=0.3, j1=0.004, j2=0.001, r1=0.2, r2=0.25, kp=1.0, kd=0.1, theta0=0, theta1=1)
    for phi in np.linspace(0.0, 2.5, 11):
        assert kinetic_energy(m, phi, 2.0) == pytest.approx(0.5 * m.inertia(phi) * 4.0, rel=1e-12)
        h = 1e-6
        slope = (m.inertia(phi + h) - m.inertia(phi - h)) / (2 * h)
        assert m.inertia_slope(phi) == pytest.approx(slope, rel=1e-6, abs=1e-12)
    # a parent of huge mass and inertia is a fixed base: I_eff → J2 + m2 r2²
    fixed = ref.TwoBodyHinge(m1=1e9, m2=0.3, j1=1e9, j2=0.001, r1=0.2, r2=0.25, kp=1.0, kd=0.1, theta0=0, theta1=1)
    assert fixed.inertia(0.7) == pytest.approx(0.001 + 0.3 * 0.25**2, rel=1e-6)


def lab_errors(bvh: Path, dt: float, steps: list[int]) -> tuple[np.ndarray, np.ndarray]:
    """The knee's error after each of `steps` (last_deg) and its mean over them (mean_deg)."""
    last, mean = [], []
    for n in steps:
        got = track(bvh, n, {**KNEE_PARAMS, "dt": dt})
        assert got["dt"] == dt
        k = got["groups"]["knees"]
        last.append(k["last_deg"])
        mean.append(k["mean_deg"])
    return np.array(last), np.array(mean)


def test_a_large_step_follows_the_reduced_equation(tmp_path, report):
    bvh, model, g = knee(tmp_path, 20.0, 45.0)
    n = max(SAMPLES)
    exact = np.degrees(model.rk4_error(DT, n))
    euler = np.degrees(model.euler_error(DT, n))
    e_h = float(np.max(np.abs(euler - exact)))
    tol = e_h + math.degrees(n * EPS32)
    assert 0.01 < e_h < 0.5  # the discretisation is visible and small at dt = 1/2000 s
    # the ramp has not moved the knee yet after 2 steps (it starts at t = 1 ms): at rest, on target
    assert track(bvh, 2, KNEE_PARAMS)["groups"]["knees"]["last_deg"] < 1e-4
    last, mean = lab_errors(bvh, DT, SAMPLES)
    idx = np.array(SAMPLES) - 1
    dev_last = last - exact[idx]
    dev_mean = mean - np.array([exact[:k].mean() for k in SAMPLES])
    assert np.max(np.abs(dev_last)) <= tol, list(zip(SAMPLES, dev_last.round(4), strict=True))
    assert np.max(np.abs(dev_mean)) <= tol, list(zip(SAMPLES, dev_mean.round(4), strict=True))
    # first order: the early transient's departure (5 ms) shrinks with dt (×4 expected at dt/4)
    fine = 1 / 8000
    (last_fine,), _ = lab_errors(bvh, fine, [round(0.005 / fine)])
    dev_fine = abs(last_fine - np.degrees(model.rk4_error(fine, round(0.005 / fine)))[-1])
    assert dev_fine <= 0.5 * abs(dev_last[1]), (dev_fine, dev_last[1])
    # the oscillator the gains were tuned for (fixed parent, ω = 30 rad/s, ζ = 1) is not this joint
    times = np.array(SAMPLES) * DT
    tuned = np.degrees(model.linear_error(times, inertia=g["inertia"]))
    assert np.max(np.abs(last - tuned)) > 10 * tol
    report(
        f"pd_tracking knee 20°→45° (dt 1/2000 s): lab − exact ≤ {np.max(np.abs(dev_last)):.4f}° "
        f"(tolerance {tol:.4f}°: Euler {e_h:.4f}°), at 5 ms {abs(dev_last[1]):.4f}° → {dev_fine:.4f}° at dt/4; "
        f"I_eff {model.inertia(model.theta0):.5f}–{model.inertia(model.theta1):.5f} vs the gains' I "
        f"{g['inertia']:.5f} kg·m² (fixed-parent oscillator off by {np.max(np.abs(last - tuned)):.2f}°)"
    )


def test_a_small_step_follows_the_damped_oscillator_in_closed_form(tmp_path, report):
    bvh, model, _ = knee(tmp_path, 30.0, 32.0)
    n = max(SAMPLES)
    times = np.array(SAMPLES) * DT
    closed = np.degrees(model.linear_error(times))
    exact = np.degrees(model.rk4_error(DT, n))[np.array(SAMPLES) - 1]
    euler = np.degrees(model.euler_error(DT, n))[np.array(SAMPLES) - 1]
    linearisation = float(np.max(np.abs(closed - exact)))
    # I_eff changes by about ±1.5 % over 30–32°: the closed form is that close to the exact one
    assert linearisation < 0.03 * 2.0
    tol = linearisation + float(np.max(np.abs(euler - exact))) + math.degrees(n * EPS32)
    last, _ = lab_errors(bvh, DT, SAMPLES)
    dev = last - closed
    assert np.max(np.abs(dev)) <= tol, list(zip(SAMPLES, dev.round(5), strict=True))
    # overdamped with the free parent: ζ_eff = kd / (2 √(kp I_eff)) > 1
    inertia = model.inertia(math.radians(31.0))
    zeta = model.kd / (2 * math.sqrt(model.kp * inertia))
    assert zeta > 1
    report(
        f"pd_tracking knee 30°→32°: lab − closed form ≤ {np.max(np.abs(dev)):.5f}° (tolerance {tol:.5f}°), "
        f"ω_eff = {math.sqrt(model.kp / inertia):.1f} rad/s, ζ_eff = {zeta:.2f}"
    )
