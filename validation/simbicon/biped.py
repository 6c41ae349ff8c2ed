"""The planar 7-link biped of SIMBICON's §7 (Yin, Loken & van de Panne 2007) in numpy, from the
physics: forward kinematics of every link and the Lagrangian equations of motion.

Model. Seven rigid links in the sagittal plane (x forward, y up, angles counter-clockwise seen
from +z): a trunk, and per leg (A, then B) a thigh, a shank and a foot. The trunk's lower end is
the hip, the joint of both thighs; a thigh's lower end is its knee, a shank's its ankle. A link's
direction is the unit vector u(a) = (sin a, −cos a) at its world angle a (0: hanging straight
down); the trunk goes up from the hip, along −u. A foot is a box of length ``foot_length`` and
height ``foot_height`` whose top face holds the ankle, ``heel`` from its back edge: in the foot's
frame, forward f(a) = (cos a, sin a) and down u(a), its sole corners are the heel at
(−heel along f, foot_height along u) and the toe at (foot_length − heel, foot_height), its
centre of mass at (foot_length / 2 − heel, foot_height / 2).

Coordinates q (9): the hip's x and y, the trunk's world angle, then per leg the hip, knee and
ankle angles, each relative to the parent link: thigh = trunk + hip, shank = thigh + knee,
foot = shank + ankle. Every link's world angle is then a fixed linear map φ = A q of q.

Dynamics. With each link's centre-of-mass Jacobian J_v(q) (2 × 9) and angular Jacobian A_i (a
constant row), the kinetic energy is T = ½ q̇ᵀ M(q) q̇, M = Σ m J_vᵀ J_v + I A_iᵀ A_i, and the
potential V = g Σ m y. Lagrange's equations M q̈ + C(q, q̇) q̇ + G(q) = τ with
C(q, q̇) q̇ = Ṁ q̇ − ½ ∂(q̇ᵀ M q̇)/∂q = Σ_k q̇_k (∂M/∂q_k) q̇ − ½ [q̇ᵀ (∂M/∂q_k) q̇]_k and G = ∂V/∂q.
∂M/∂q_k is taken by the complex step (M is analytic in q: Im M(q + i h e_k) / h, exact to
rounding for h = 1e-30), so no derivative of M is derived by hand. τ holds the generalised
forces: 0 on the base, and a joint torque (child + τ, parent − τ) is exactly the generalised force
on its relative angle (its virtual work τ·δ(relative angle)).

An independent second form of the same bias, Σ m J_vᵀ J̇_v q̇ + G (the d'Alembert form,
J̇_v q̇ by hand), is :meth:`Biped.bias_dalembert`; the tests check the two agree.

Everything takes a batch: ``q`` of shape (..., 9).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

NQ = 9
#: links, in this order
LINKS = ["trunk", "thigh_a", "shank_a", "foot_a", "thigh_b", "shank_b", "foot_b"]
#: first coordinate of leg l (hip; +1 knee, +2 ankle)
LEG = (3, 6)


def angle_map() -> np.ndarray:
    """A (7 × 9): the links' world angles φ = A q."""
    a = np.zeros((7, NQ))
    a[0, 2] = 1.0
    for leg in range(2):
        j = LEG[leg]
        for k in range(3):  # thigh, shank, foot
            a[1 + 3 * leg + k, 2] = 1.0
            a[1 + 3 * leg + k, j : j + k + 1] = 1.0
    return a


@dataclass(frozen=True)
class Biped:
    trunk_mass: float
    trunk_length: float
    thigh_mass: float
    thigh_length: float
    shank_mass: float
    shank_length: float
    foot_mass: float
    foot_length: float
    foot_height: float
    heel: float
    #: rotational inertia of each link about its centre of mass (kg·m², LINKS order)
    inertia: tuple[float, ...]
    gravity: float = 9.81

    @staticmethod
    def documented_inertia(c: dict) -> tuple[float, ...]:
        """The inertias biped.rs documents: uniform thin rods m l² / 12 (trunk, thighs, shanks),
        a uniform box m (l² + h²) / 12 (feet)."""
        rod = [c["trunk_mass"] * c["trunk_length"] ** 2 / 12]
        leg = [
            c["thigh_mass"] * c["thigh_length"] ** 2 / 12,
            c["shank_mass"] * c["shank_length"] ** 2 / 12,
            c["foot_mass"] * (c["foot_length"] ** 2 + c["foot_height"] ** 2) / 12,
        ]
        return tuple(rod + leg + leg)

    @classmethod
    def from_constants(cls, c: dict, gravity: float, inertia: tuple[float, ...] | None = None) -> Biped:
        keys = [
            "trunk_mass",
            "trunk_length",
            "thigh_mass",
            "thigh_length",
            "shank_mass",
            "shank_length",
            "foot_mass",
            "foot_length",
            "foot_height",
            "heel",
        ]
        inertia = cls.documented_inertia(c) if inertia is None else tuple(inertia)
        return cls(**{k: float(c[k]) for k in keys}, inertia=inertia, gravity=float(gravity))

    # --- geometry -------------------------------------------------------------------------------

    @property
    def masses(self) -> np.ndarray:
        leg = [self.thigh_mass, self.shank_mass, self.foot_mass]
        return np.array([self.trunk_mass, *leg, *leg])

    @property
    def total_mass(self) -> float:
        return float(self.masses.sum())

    def _points(self) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """Every point the model needs as p = hip + Σ_j (a_j f(φ_j) + b_j u(φ_j)): its
        coefficient rows a, b over the 7 links."""
        pts: dict[str, tuple[np.ndarray, np.ndarray]] = {}

        def row(**kv):
            a, b = np.zeros(7), np.zeros(7)
            for name, (fa, ub) in kv.items():
                a[LINKS.index(name)] += fa
                b[LINKS.index(name)] += ub
            return a, b

        pts["com_trunk"] = row(trunk=(0.0, -0.5 * self.trunk_length))
        lt, ls, lf, h, hl = self.thigh_length, self.shank_length, self.foot_length, self.foot_height, self.heel
        for s in "ab":
            th, sh, ft = f"thigh_{s}", f"shank_{s}", f"foot_{s}"
            pts[f"com_{th}"] = row(**{th: (0.0, 0.5 * lt)})
            pts[f"com_{sh}"] = row(**{th: (0.0, lt), sh: (0.0, 0.5 * ls)})
            pts[f"com_{ft}"] = row(**{th: (0.0, lt), sh: (0.0, ls), ft: (0.5 * lf - hl, 0.5 * h)})
            pts[f"knee_{s}"] = row(**{th: (0.0, lt)})
            pts[f"ankle_{s}"] = row(**{th: (0.0, lt), sh: (0.0, ls)})
            pts[f"heel_{s}"] = row(**{th: (0.0, lt), sh: (0.0, ls), ft: (-hl, h)})
            pts[f"toe_{s}"] = row(**{th: (0.0, lt), sh: (0.0, ls), ft: (lf - hl, h)})
        return pts

    def _coefficients(self, names: list[str]) -> tuple[np.ndarray, np.ndarray]:
        pts = self._points()
        return np.array([pts[n][0] for n in names]), np.array([pts[n][1] for n in names])

    COMS = [f"com_{n}" for n in LINKS]

    def positions(self, q: np.ndarray, names: list[str]) -> np.ndarray:
        """World positions (..., P, 2) of the named points (works for complex q too)."""
        a, b = self._coefficients(names)
        phi = q @ angle_map().T
        c, s = np.cos(phi), np.sin(phi)
        x = q[..., :1] + c @ a.T + s @ b.T
        y = q[..., 1:2] + s @ a.T - c @ b.T
        return np.stack([x, y], axis=-1)

    def jacobians(self, q: np.ndarray, names: list[str]) -> np.ndarray:
        """∂p/∂q (..., P, 2, 9) of the named points, by hand: d/dφ f = −u, d/dφ u = f."""
        a, b = self._coefficients(names)
        phi = q @ angle_map().T
        c, s = np.cos(phi)[..., None, :], np.sin(phi)[..., None, :]
        dx = -a * s + b * c  # (..., P, 7)
        dy = a * c + b * s
        jphi = np.stack([dx, dy], axis=-2)  # (..., P, 2, 7)
        j = jphi @ angle_map()
        j[..., 0, 0] += 1.0
        j[..., 1, 1] += 1.0
        return j

    def velocities(self, q: np.ndarray, qd: np.ndarray, names: list[str]) -> np.ndarray:
        return np.einsum("...pik,...k->...pi", self.jacobians(q, names), qd)

    def kinematics(self, q: np.ndarray, qd: np.ndarray) -> dict[str, np.ndarray]:
        """Centre of mass and its velocity, knees, ankles, sole corners (per leg heel, toe) and
        their velocities, the links' world angles and rates."""
        m = self.masses
        com = np.einsum("j,...ji->...i", m, self.positions(q, self.COMS)) / m.sum()
        com_v = np.einsum("j,...ji->...i", m, self.velocities(q, qd, self.COMS)) / m.sum()
        soles = ["heel_a", "toe_a", "heel_b", "toe_b"]
        shape = q.shape[:-1] + (2, 2, 2)
        a = angle_map()
        return {
            "com": com,
            "com_v": com_v,
            "knee": self.positions(q, ["knee_a", "knee_b"]),
            "ankle": self.positions(q, ["ankle_a", "ankle_b"]),
            "sole": self.positions(q, soles).reshape(shape),
            "sole_v": self.velocities(q, qd, soles).reshape(shape),
            "link": (q @ a.T)[..., 1:].reshape(q.shape[:-1] + (2, 3)),
            "link_w": (qd @ a.T)[..., 1:].reshape(q.shape[:-1] + (2, 3)),
        }

    # --- dynamics -------------------------------------------------------------------------------

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """M(q) (..., 9, 9) = Σ m J_vᵀ J_v + I A_iᵀ A_i (analytic in q: complex q allowed)."""
        j = self.jacobians(q, self.COMS)
        a = angle_map()
        rot = np.einsum("l,lk,lm->km", np.array(self.inertia), a, a)
        return np.einsum("l,...lik,...lim->...km", self.masses, j, j) + rot

    def mass_matrix_derivatives(self, q: np.ndarray, h: float = 1e-30) -> np.ndarray:
        """∂M/∂q_k (..., 9 (k), 9, 9) by the complex step."""
        out = []
        for k in range(NQ):
            qc = q.astype(complex)
            qc[..., k] += 1j * h
            out.append(self.mass_matrix(qc).imag / h)
        return np.stack(out, axis=-3)

    def gravity_vector(self, q: np.ndarray) -> np.ndarray:
        """G = ∂V/∂q, V = g Σ m y."""
        j = self.jacobians(q, self.COMS)
        return self.gravity * np.einsum("l,...lk->...k", self.masses, j[..., 1, :])

    def potential(self, q: np.ndarray) -> np.ndarray:
        return self.gravity * np.einsum("l,...l->...", self.masses, self.positions(q, self.COMS)[..., 1])

    def coriolis(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """C(q, q̇) q̇ = Σ_k q̇_k (∂M/∂q_k) q̇ − ½ [q̇ᵀ (∂M/∂q_k) q̇]_k (Lagrange)."""
        dm = self.mass_matrix_derivatives(q)
        mdot_qd = np.einsum("...k,...kij,...j->...i", qd, dm, qd)
        grad_t = np.einsum("...i,...kij,...j->...k", qd, dm, qd)
        return mdot_qd - 0.5 * grad_t

    def bias(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """C q̇ + G (Lagrange)."""
        return self.coriolis(q, qd) + self.gravity_vector(q)

    def bias_dalembert(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """Σ m J_vᵀ J̇_v q̇ + G: J̇_v q̇ = Σ_j −(a_j f(φ_j) + b_j u(φ_j)) ω_j² (each link's term
        turns with it), the links' rotations add nothing (A constant)."""
        a, b = self._coefficients(self.COMS)
        phi, w = q @ angle_map().T, qd @ angle_map().T
        c, s = np.cos(phi)[..., None, :], np.sin(phi)[..., None, :]
        w2 = (w**2)[..., None, :]
        ax = -((a * c + b * s) * w2).sum(-1)  # (..., 7 coms)
        ay = -((a * s - b * c) * w2).sum(-1)
        acc = np.stack([ax, ay], axis=-1)
        j = self.jacobians(q, self.COMS)
        return np.einsum("l,...lik,...li->...k", self.masses, j, acc) + self.gravity_vector(q)

    def qdd(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """q̈ = M⁻¹ (τ − C q̇ − G)."""
        rhs = tau - self.bias(q, qd)
        return np.linalg.solve(self.mass_matrix(q), rhs[..., None])[..., 0]
