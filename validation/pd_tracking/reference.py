"""Independent reference of the PD tracking chapter's gains and of one PD joint's response, in
numpy, written from the formulas the chapter documents and from rigid-body mechanics, not from
the Rust code.

Gains (README.md, "PD tracking"; core-rs/src/pd_tracking/gains.rs, module documentation). Every
joint of group g gets, from the group's natural frequency ω and damping ratio ζ (30 rad/s and 1
for every group) and from I, the inertia about the joint of everything it moves:

    kp = s_kp · ω² · I,   kd = s_kd · 2ζω · I,   τmax = s_τ · (τmax per kg)_g · M

with M the whole ragdoll's mass, s_* the student's multipliers (``kp_<g>``, ``kd_<g>``,
``tau_<g>``, default 1) and the torque limits per kg of the README: hips, knees, spine 3;
ankles 2; shoulders 1.5; elbows, neck 1; wrists 0.5 N·m/kg (``other``, joints of no group: 0.5,
the table of gains.rs; the walk has none). I is "the child body and its descendants: Σ m·r² +
the bodies' own inertia" (gains.rs), the own inertia being the mean of the principal moments
(the documentation of ``subtree_inertia`` in controller.rs), r the distance of a body's centre
from the joint's anchor in the build pose. A joint's group is that of the segment its child body
is (the hip joint moves the thigh): :data:`GROUP_OF_SEGMENT`.

Stability of explicit PD (gains.rs): one joint alone, θ̈ = −(kp·θ + kd·θ̇)/I stepped with
symplectic Euler (velocity first, torque from the step's start), is stable only for
dt < 4 / (kd/I + √((kd/I)² + 4·kp/I)), "with ζ = 1 that is dt < 0.83/ω". Here that limit is found
without the closed form, as the largest dt whose step matrix has spectral radius ≤ 1
(:func:`dt_limit_spectral`, by bisection), and the closed form is :func:`dt_limit_closed_form`.

One joint's response (:func:`hinge_bvh`, :class:`TwoBodyHinge`). A ragdoll of two capsules
linked by a knee hinge, gravity off, root physical (nothing but the joint torque acts), starts at
rest with the knee at θ0 while the clip's knee angle ramps to θ1 over one frame. Both bodies'
centres lie on their capsule axes, in the plane normal to the hinge axis, which is a principal
axis of both (capsules: equal transverse moments J), so the motion stays planar. With the
centre of mass fixed and zero angular momentum (Routh's reduction of the cyclic orientation), the
knee angle φ is a one-degree-of-freedom system

    I_eff(φ) φ̈ + ½ I_eff'(φ) φ̇² = τ = kp·(φd(t) − φ) − kd·φ̇   (velocity targets off)

    I_eff = (M11·M22 − M12²) / (M11 + 2·M12 + M22),   M11 = J1 + μ r1²,   M22 = J2 + μ r2²,
    M12 = μ r1 r2 cos φ,   μ = m1 m2 / (m1 + m2)

(r1, r2: distances of the centres from the anchor; φ = 0 is the straight leg). The parent is free,
so I_eff is several times smaller than the I of the gains (which assumes a fixed parent): the
joint is stiffer and more damped than the ω, ζ it was tuned for. For a small step I_eff is
constant and the response is the damped oscillator's, in closed form
(:meth:`TwoBodyHinge.linear_error`); for a large one the reduced equation is integrated with RK4
(:meth:`TwoBodyHinge.rk4_error`). :meth:`TwoBodyHinge.euler_error` steps the same equation with
the chapter's documented explicit scheme, to size the discretisation error a correct lab shows.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: (ω rad/s, ζ, τmax per kg of body mass N·m/kg) of every joint group (README, "PD tracking").
GROUP_DEFAULTS: dict[str, tuple[float, float, float]] = {
    "hips": (30.0, 1.0, 3.0),
    "knees": (30.0, 1.0, 3.0),
    "ankles": (30.0, 1.0, 2.0),
    "spine": (30.0, 1.0, 3.0),
    "neck": (30.0, 1.0, 1.0),
    "shoulders": (30.0, 1.0, 1.5),
    "elbows": (30.0, 1.0, 1.0),
    "wrists": (30.0, 1.0, 0.5),
    "other": (30.0, 1.0, 0.5),
}

#: The joint group of a ragdoll joint from the segment of its child body (``pantin ragdoll
#: describe`` names the segments): a joint is named by what it moves.
GROUP_OF_SEGMENT: dict[str, str] = {
    "thigh": "hips",
    "shin": "knees",
    "foot": "ankles",
    "toe": "ankles",
    "pelvis": "spine",
    "spine": "spine",
    "neck": "neck",
    "head": "neck",
    "clavicle": "shoulders",
    "upper_arm": "shoulders",
    "forearm": "elbows",
    "hand": "wrists",
}


def qrot(q, v) -> np.ndarray:
    """v rotated by the unit quaternion q = [x, y, z, w] (the order of ``pantin ragdoll describe``)."""
    u, w = np.asarray(q[:3], dtype=float), float(q[3])
    v = np.asarray(v, dtype=float)
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def joint_anchor(desc: dict, j: dict) -> tuple[np.ndarray, np.ndarray]:
    """World anchor of joint j in the build pose, from its parent body and from its child body."""
    p, c = desc["bodies"][j["parent"]], desc["bodies"][j["child"]]
    from_parent = np.asarray(p["position"]) + qrot(p["rotation"], j["anchor_parent"])
    from_child = np.asarray(c["position"]) + qrot(c["rotation"], j["anchor_child"])
    return from_parent, from_child


def subtree(desc: dict, b: int) -> list[int]:
    """Body b and every body below it."""
    return [k for k in range(len(desc["bodies"])) if _descends(desc, k, b)]


def _descends(desc: dict, k: int, b: int) -> bool:
    while k >= 0:
        if k == b:
            return True
        k = desc["bodies"][k]["parent"]
    return False


def subtree_inertia(desc: dict, b: int, anchor: np.ndarray) -> float:
    """Σ over body b and its descendants of m·|x − anchor|² + the mean principal moment (kg·m²)."""
    total = 0.0
    for k in subtree(desc, b):
        body = desc["bodies"][k]
        r = np.asarray(body["position"]) - anchor
        total += body["mass"] * float(r @ r) + sum(body["inertia"]) / 3.0
    return total


def expected_gains(desc: dict, scale: dict[str, float] | None = None) -> list[dict]:
    """The gains of every joint of ``desc`` (a ``pantin ragdoll describe`` JSON), multipliers
    ``scale`` (``kp_<group>`` … as in ``--params``, default 1), in the description's joint order."""
    scale = scale or {}
    mass = sum(b["mass"] for b in desc["bodies"])
    rows = []
    for j in desc["joints"]:
        group = GROUP_OF_SEGMENT.get(desc["bodies"][j["child"]]["segment"], "other")
        omega, zeta, tau_per_kg = GROUP_DEFAULTS[group]
        anchor, _ = joint_anchor(desc, j)
        inertia = subtree_inertia(desc, j["child"], anchor)
        kp = scale.get(f"kp_{group}", 1.0) * omega**2 * inertia
        kd = scale.get(f"kd_{group}", 1.0) * 2.0 * zeta * omega * inertia
        rows.append(
            {
                "name": j["name"],
                "group": group,
                "kind": j["kind"],
                "inertia": inertia,
                "kp": kp,
                "kd": kd,
                "tau_max": scale.get(f"tau_{group}", 1.0) * tau_per_kg * mass,
                "dt_limit": dt_limit_closed_form(kp, kd, inertia),
            }
        )
    return rows


# --- the stability limit of explicit PD ----------------------------------------------------


def step_matrix(kp: float, kd: float, inertia: float, dt: float) -> np.ndarray:
    """(θ, θ̇) → next (θ, θ̇) of symplectic Euler on θ̈ = −(kp θ + kd θ̇)/I (velocity first)."""
    a = np.array([[0.0, 1.0], [-kp / inertia, -kd / inertia]])  # θ̈ = a[1] · (θ, θ̇)
    vel = np.array([[1.0, 0.0], [dt * a[1, 0], 1.0 + dt * a[1, 1]]])  # θ̇ ← θ̇ + dt θ̈
    pos = np.array([[1.0, dt], [0.0, 1.0]])  # θ ← θ + dt θ̇ (the new θ̇)
    return pos @ vel


def spectral_radius(m: np.ndarray) -> float:
    return float(max(abs(np.linalg.eigvals(m))))


def dt_limit_spectral(kp: float, kd: float, inertia: float, rel: float = 1e-13) -> float:
    """The largest dt with spectral radius ≤ 1, by bisection (the radius grows past the limit)."""
    if kp <= 0 and kd <= 0:
        return math.inf
    lo, hi = 0.0, 1e-6
    while spectral_radius(step_matrix(kp, kd, inertia, hi)) <= 1.0:
        lo, hi = hi, 2.0 * hi
    while hi - lo > rel * hi:
        mid = 0.5 * (lo + hi)
        if spectral_radius(step_matrix(kp, kd, inertia, mid)) <= 1.0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def dt_limit_closed_form(kp: float, kd: float, inertia: float) -> float:
    """4 / (kd/I + √((kd/I)² + 4 kp/I)) (gains.rs)."""
    c, w2 = kd / inertia, kp / inertia
    den = c + math.sqrt(c * c + 4.0 * w2)
    return math.inf if den <= 0 else 4.0 / den


# --- one PD hinge: the two-body knee --------------------------------------------------------

#: The knee's hinge BVH: root y (m, the capsules clear the ground at y = 0), bone lengths (m),
#: frame time (s) and frame count.
HINGE_ROOT_Y = 1.0
HINGE_BONE = 0.45
HINGE_FRAME_TIME = 0.001
HINGE_FRAMES = 40


def hinge_bvh(theta0_deg: float, theta1_deg: float) -> str:
    """A two-joint skeleton (root ``Hips``, ``RightKnee``, bones of HINGE_BONE m straight down):
    frames 0 and 1 have the knee at θ0 about x, frames 2… at θ1, the root fixed at HINGE_ROOT_Y.
    With ``looped`` 0 the clip holds its last frame; its knee target ramps θ0 → θ1 linearly
    between t = HINGE_FRAME_TIME and 2·HINGE_FRAME_TIME (slerp about one axis)."""
    frames = [f"0 {HINGE_ROOT_Y} 0 0 0 0 0 {theta0_deg if k < 2 else theta1_deg} 0" for k in range(HINGE_FRAMES)]
    return (
        "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n"
        "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
        f"  JOINT RightKnee\n  {{\n    OFFSET 0 {-HINGE_BONE} 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
        f"    End Site\n    {{\n      OFFSET 0 {-HINGE_BONE} 0\n    }}\n  }}\n}}\n"
        f"MOTION\nFrames: {HINGE_FRAMES}\nFrame Time: {HINGE_FRAME_TIME}\n" + "\n".join(frames) + "\n"
    )


@dataclass(frozen=True)
class TwoBodyHinge:
    """The planar two-body knee (see the module documentation), angles in radians."""

    m1: float
    m2: float
    j1: float
    j2: float
    r1: float
    r2: float
    kp: float
    kd: float
    theta0: float
    theta1: float
    ramp_start: float = HINGE_FRAME_TIME
    ramp_time: float = HINGE_FRAME_TIME

    @property
    def mu(self) -> float:
        return self.m1 * self.m2 / (self.m1 + self.m2)

    def inertia(self, phi: float) -> float:
        """I_eff(φ) (kg·m²)."""
        m11 = self.j1 + self.mu * self.r1**2
        m22 = self.j2 + self.mu * self.r2**2
        m12 = self.mu * self.r1 * self.r2 * math.cos(phi)
        return (m11 * m22 - m12 * m12) / (m11 + 2.0 * m12 + m22)

    def inertia_slope(self, phi: float) -> float:
        """dI_eff/dφ, analytic."""
        m11 = self.j1 + self.mu * self.r1**2
        m22 = self.j2 + self.mu * self.r2**2
        m12 = self.mu * self.r1 * self.r2 * math.cos(phi)
        dm12 = -self.mu * self.r1 * self.r2 * math.sin(phi)
        num, den = m11 * m22 - m12 * m12, m11 + 2.0 * m12 + m22
        return (-2.0 * m12 * dm12 * den - num * 2.0 * dm12) / den**2

    def target(self, t: float) -> float:
        """φd(t): θ0, then a linear ramp to θ1."""
        f = min(max((t - self.ramp_start) / self.ramp_time, 0.0), 1.0)
        return self.theta0 + f * (self.theta1 - self.theta0)

    def accel(self, t: float, phi: float, rate: float) -> float:
        """φ̈ of the reduced equation, τ from the target at t."""
        tau = self.kp * (self.target(t) - phi) - self.kd * rate
        return (tau - 0.5 * self.inertia_slope(phi) * rate * rate) / self.inertia(phi)

    def rk4_error(self, dt: float, steps: int, substeps: int = 40) -> np.ndarray:
        """|φd − φ| (rad) after each of `steps` steps of dt, the reduced equation by RK4."""
        phi, rate, t, h = self.theta0, 0.0, 0.0, dt / substeps
        out = np.empty(steps)
        for n in range(steps):
            for _ in range(substeps):
                k1 = (rate, self.accel(t, phi, rate))
                k2 = (rate + 0.5 * h * k1[1], self.accel(t + 0.5 * h, phi + 0.5 * h * k1[0], rate + 0.5 * h * k1[1]))
                k3 = (rate + 0.5 * h * k2[1], self.accel(t + 0.5 * h, phi + 0.5 * h * k2[0], rate + 0.5 * h * k2[1]))
                k4 = (rate + h * k3[1], self.accel(t + h, phi + h * k3[0], rate + h * k3[1]))
                phi += h / 6.0 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
                rate += h / 6.0 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
                t += h
            t = (n + 1) * dt  # no drift of the clock over the substeps
            out[n] = abs(self.target(t) - phi)
        return out

    def euler_error(self, dt: float, steps: int) -> np.ndarray:
        """The same, stepped as the chapter documents explicit PD: τ from the state and target at
        the step's start, then symplectic Euler (velocity first)."""
        phi, rate = self.theta0, 0.0
        out = np.empty(steps)
        for n in range(steps):
            rate += dt * self.accel(n * dt, phi, rate)
            phi += dt * rate
            out[n] = abs(self.target((n + 1) * dt) - phi)
        return out

    def linear_error(self, times: np.ndarray, inertia: float | None = None) -> np.ndarray:
        """|φd − φ| (rad) of the linear oscillator I φ̈ + kd φ̇ + kp φ = kp φd, in closed form (the
        ramp's response is the difference of two integrated step responses). I defaults to
        I_eff at the step's middle angle; the gains' I (a fixed parent) gives the oscillator of
        frequency ω and damping ratio ζ the gains were tuned for."""
        if inertia is None:
            inertia = self.inertia(0.5 * (self.theta0 + self.theta1))
        c, w2 = self.kd / inertia, self.kp / inertia
        disc = complex(c * c - 4.0 * w2) ** 0.5
        s1, s2 = (-c + disc) / 2.0, (-c - disc) / 2.0

        def integrated_step(t: np.ndarray) -> np.ndarray:
            """∫₀ᵗ of the unit step response 1 − (s2 e^{s1 t} − s1 e^{s2 t})/(s2 − s1); 0 for t < 0."""
            t = np.maximum(t, 0.0)
            g = t - (s2 * (np.exp(s1 * t) - 1.0) / s1 - s1 * (np.exp(s2 * t) - 1.0) / s2) / (s2 - s1)
            return g.real

        times = np.asarray(times, dtype=float)
        start, ramp = self.ramp_start, self.ramp_time
        slope = (self.theta1 - self.theta0) / ramp
        x = slope * (integrated_step(times - start) - integrated_step(times - start - ramp))
        u = np.array([self.target(t) for t in times]) - self.theta0
        return np.abs(u - x)
