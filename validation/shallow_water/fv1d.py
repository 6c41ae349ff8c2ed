"""An independent 1D shallow-water reference: first-order finite volumes, HLL flux, hydrostatic
reconstruction, reflecting walls (numpy, float64).

Written for issue 17 from the textbook method, not from the chapter's kernels: it shares no
code and no discretisation with ``water.py`` (collocated cells holding (h, q = h·u) instead of
a staggered grid; a Riemann solver instead of face velocities). ``test_swashes.py`` uses it as
the reference of the dry dam break's front (Ritter): a first-order scheme at the same
resolution tells how far a front can be expected to lag the analytic one, which depends on the
resolution and on where the front is read, not on the physics.

The method (Audusse, Bouchut, Bristeau, Klein & Perthame 2004, SIAM J. Sci. Comput. 25(6)):

* At the face i+1/2 between cells i and i+1, the bottom is z* = max(z_i, z_{i+1}) and the
  depths are reconstructed hydrostatically, h⁻ = max(0, h_i + z_i − z*),
  h⁺ = max(0, h_{i+1} + z_{i+1} − z*), with the cells' velocities u_i, u_{i+1}.
* The flux of (h, q) across the face is HLL's (Harten, Lax & van Leer 1983) between those two
  states, with Davis's wave-speed bounds S⁻ = min(u⁻ − c⁻, u⁺ − c⁺), S⁺ = max(u⁻ + c⁻, u⁺ + c⁺)
  (c = √(g·h)); beside a dry state the bound on that side is the dry front's speed u ± 2c.
* The cell update adds the reconstruction's pressure correction, which balances the bottom
  slope exactly at rest:
  q_i ← q_i − Δt/Δx·(F_{i+1/2} + g/2·(h_i² − (h⁻_{i+1/2})²) − F_{i−1/2} − g/2·(h_i² − (h⁺_{i−1/2})²)).
* Walls: a mirror ghost cell on each side (same h and z, opposite u).
* Δt = C·Δx / max(|u| + c), C = 0.45 (HLL with the hydrostatic reconstruction keeps h ≥ 0
  for C ≤ 1/2), shortened so that the run lands on t_end.

The scheme is positive (h ≥ 0 up to rounding, which is clipped at 0 and counted), well balanced
(a lake at rest, dry islands included, stays at rest exactly) and conservative (Σ h·Δx is
constant to rounding with walls).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Courant number of the time step (the positivity bound is 1/2).
CFL = 0.45
#: Depth below which a cell's velocity is taken as 0 (m).
H_EPS = 1e-12


@dataclass
class Result:
    """State after :func:`run`: depth, discharge, velocity per cell; steps taken; time reached;
    the largest negative rounding clipped from h (m, 0 when none)."""

    h: np.ndarray
    q: np.ndarray
    u: np.ndarray
    steps: int
    t: float
    clipped: float


def _velocity(h: np.ndarray, q: np.ndarray) -> np.ndarray:
    wet = h > H_EPS
    return np.where(wet, q / np.where(wet, h, 1.0), 0.0)


def _hll(hl, ul, hr, ur, g):
    """HLL flux (mass, momentum) between the left states (hl, ul) and the right (hr, ur)."""
    cl, cr = np.sqrt(g * hl), np.sqrt(g * hr)
    sl = np.minimum(ul - cl, ur - cr)
    sr = np.maximum(ul + cl, ur + cr)
    dry_l, dry_r = hl <= H_EPS, hr <= H_EPS
    # beside a dry state the wave on that side is the front of a rarefaction onto dry ground
    sl = np.where(dry_l, ur - 2 * cr, np.where(dry_r, ul - cl, sl))
    sr = np.where(dry_r, ul + 2 * cl, np.where(dry_l, ur + cr, sr))
    ql, qr = hl * ul, hr * ur
    fl = (ql, ql * ul + 0.5 * g * hl * hl)
    fr = (qr, qr * ur + 0.5 * g * hr * hr)
    both_dry = dry_l & dry_r
    den = np.where(both_dry | (sr - sl <= 0), 1.0, sr - sl)
    out = []
    for f_l, f_r, u_l, u_r in ((fl[0], fr[0], hl, hr), (fl[1], fr[1], ql, qr)):
        mid = (sr * f_l - sl * f_r + sl * sr * (u_r - u_l)) / den
        f = np.where(sl >= 0, f_l, np.where(sr <= 0, f_r, mid))
        out.append(np.where(both_dry, 0.0, f))
    return out[0], out[1]


def max_speed(h: np.ndarray, q: np.ndarray, g: float = 9.81) -> float:
    """max(|u| + √(g·h)) over the cells (m/s)."""
    return float(np.max(np.abs(_velocity(h, q)) + np.sqrt(g * np.maximum(h, 0))))


def step(h: np.ndarray, q: np.ndarray, z: np.ndarray, dx: float, dt: float, g: float = 9.81):
    """One step of length dt; returns the new (h, q) and the most negative h clipped (≤ 0)."""
    u = _velocity(h, q)
    # mirror ghost cells: walls at both ends
    hg = np.concatenate(([h[0]], h, [h[-1]]))
    ug = np.concatenate(([-u[0]], u, [-u[-1]]))
    zg = np.concatenate(([z[0]], z, [z[-1]]))
    zs = np.maximum(zg[:-1], zg[1:])  # one per face, n + 1 faces
    hm = np.maximum(0.0, hg[:-1] + zg[:-1] - zs)  # left state of each face
    hp = np.maximum(0.0, hg[1:] + zg[1:] - zs)  # right state of each face
    fh, fq = _hll(hm, ug[:-1], hp, ug[1:], g)
    s = dt / dx
    h_new = h - s * (fh[1:] - fh[:-1])
    # face i+1/2 is index i+1; the cell's own reconstructed depths on its right and left faces
    right = fq[1:] + 0.5 * g * (h * h - hm[1:] ** 2)
    left = fq[:-1] + 0.5 * g * (h * h - hp[:-1] ** 2)
    q_new = q - s * (right - left)
    clipped = float(min(0.0, h_new.min()))
    h_new = np.maximum(h_new, 0.0)
    q_new = np.where(h_new > H_EPS, q_new, 0.0)
    return h_new, q_new, clipped


def run(
    h0: np.ndarray,
    z: np.ndarray,
    dx: float,
    t_end: float,
    q0: np.ndarray | None = None,
    g: float = 9.81,
    cfl: float = CFL,
    max_steps: int = 10_000_000,
) -> Result:
    """Advances (h0, q0) over the bottom z (cells of dx) from t = 0 to t_end."""
    h = np.asarray(h0, np.float64).copy()
    q = np.zeros_like(h) if q0 is None else np.asarray(q0, np.float64).copy()
    z = np.asarray(z, np.float64)
    if h.shape != z.shape or h.ndim != 1:
        raise ValueError(f"h0 {h.shape} and z {z.shape} must be the same 1-D shape")
    if np.any(h < 0):
        raise ValueError("h0 must be ≥ 0")
    t, n, worst = 0.0, 0, 0.0
    while t < t_end:
        speed = max_speed(h, q, g)
        dt = t_end - t if speed == 0 else min(cfl * dx / speed, t_end - t)
        h, q, clipped = step(h, q, z, dx, dt, g)
        worst = min(worst, clipped)
        t = t_end if dt == t_end - t else t + dt
        n += 1
        if n >= max_steps:
            raise RuntimeError(f"fv1d: {max_steps} steps before t = {t_end} (t = {t})")
    return Result(h=h, q=q, u=_velocity(h, q), steps=n, t=t, clipped=worst)
