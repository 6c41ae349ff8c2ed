"""Independent numpy reference of the cloth chapter (slides 7–17), written from the papers,
not from the Rust code:

- the viscoelastic spring force of slide 8,
  f1 = (k (|q2 − q1| − l0)/l0 + ν (q̇2 − q̇1)·n12) n12, f2 = −f1;
- one PBD step, Müller et al. 2007, Algorithm 1 (external forces, §3.5 damping, prediction,
  ground collision constraints, ns Gauss–Seidel iterations with k' = 1 − (1 − k)^(1/ns),
  velocity update with friction and restitution);
- one XPBD step, Macklin et al. 2016 (compliance α, α̃ = α/h², λ accumulator, substeps).

Grid conventions (documented in core-rs/src/cloth/mesh.rs and the README): particle
(r, c) has index r·nx + c, starts at ((c − (nx−1)/2) s, height, (r − (ny−1)/2) s) with
s = size/(max(nx, ny) − 1). The Gauss–Seidel sweeps visit the links in twelve colours (no two
links of a colour share a particle), each listed row-major: structural along rows with c even,
then c odd; structural along columns with r even, then r odd; shear (r, c)–(r+1, c+1) with r
even, then odd; shear (r, c+1)–(r+1, c) with r even, then odd; bending along rows with
c mod 4 in {0, 1}, then {2, 3}; bending along columns with r mod 4 in {0, 1}, then {2, 3}.
The sweeps below go through them one link at a time. Everything here is float64.
"""

from __future__ import annotations

import numpy as np

STRUCTURAL, SHEAR, BENDING = 0, 1, 2


def build_colours(nx: int, ny: int, size: float):
    """The twelve colours (see above), each a list of links (i, j, rest, kind); empty ones dropped."""
    s = size / (max(nx, ny) - 1)
    idx = lambda r, c: r * nx + c  # noqa: E731
    d = s * np.sqrt(2.0)
    cols = []
    for par in (0, 1):  # structural along rows, by the parity of c
        cols.append(
            [(idx(r, c), idx(r, c + 1), s, STRUCTURAL) for r in range(ny) for c in range(nx - 1) if c % 2 == par]
        )
    for par in (0, 1):  # structural along columns, by the parity of r
        cols.append(
            [(idx(r, c), idx(r + 1, c), s, STRUCTURAL) for r in range(ny - 1) if r % 2 == par for c in range(nx)]
        )
    for par in (0, 1):  # shear "\"
        cols.append(
            [(idx(r, c), idx(r + 1, c + 1), d, SHEAR) for r in range(ny - 1) if r % 2 == par for c in range(nx - 1)]
        )
    for par in (0, 1):  # shear "/"
        cols.append(
            [(idx(r, c + 1), idx(r + 1, c), d, SHEAR) for r in range(ny - 1) if r % 2 == par for c in range(nx - 1)]
        )
    for q in ((0, 1), (2, 3)):  # bending along rows, by c mod 4
        cols.append(
            [(idx(r, c), idx(r, c + 2), 2 * s, BENDING) for r in range(ny) for c in range(nx - 2) if c % 4 in q]
        )
    for q in ((0, 1), (2, 3)):  # bending along columns, by r mod 4
        cols.append(
            [(idx(r, c), idx(r + 2, c), 2 * s, BENDING) for r in range(ny - 2) if r % 4 in q for c in range(nx)]
        )
    return [c for c in cols if c]


def build_links(nx: int, ny: int, size: float):
    """(i, j, rest, kind) arrays of every link, in the solver order (the colours, one after the other)."""
    out = [link for col in build_colours(nx, ny, size) for link in col]
    i, j, rest, kind = (np.array(a) for a in zip(*out, strict=True))
    return i.astype(int), j.astype(int), rest.astype(float), kind.astype(int)


def inverse_masses(p: dict) -> np.ndarray:
    """w = 1/m for free particles, 0 for the pinned ones (pin 0 none, 1 corners, 2 top edge)."""
    nx, ny = int(p["nx"]), int(p["ny"])
    w = np.full(nx * ny, nx * ny / p["mass"])
    if p["pin"] == 1:
        w[[0, nx - 1]] = 0.0
    elif p["pin"] == 2:
        w[:nx] = 0.0
    return w


def spring_forces(p: dict, links, x: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Slide 8 forces (N), shape (n, 3)."""
    i, j, rest, kind = links
    k = np.where(kind == BENDING, p["k"] * p["bending"], p["k"])
    nu = np.where(kind == BENDING, p["nu"] * p["bending"], p["nu"])
    d = x[j] - x[i]
    length = np.linalg.norm(d, axis=1)
    n12 = d / length[:, None]
    vrel = np.einsum("ij,ij->i", v[j] - v[i], n12)
    f1 = (k * (length - rest) / rest + nu * vrel)[:, None] * n12
    f = np.zeros_like(x)
    np.add.at(f, i, f1)
    np.add.at(f, j, -f1)
    return f


def damp_velocities(x, v, w, kd):
    """§3.5: v ← v + kd (v_cm + ω × r − v) over the free particles (equal masses)."""
    if kd <= 0:
        return v
    free = w > 0
    xc = x[free].mean(axis=0)
    vc = v[free].mean(axis=0)
    r = x[free] - xc
    L = np.cross(r, v[free]).sum(axis=0)
    inertia = sum(np.dot(ri, ri) * np.eye(3) - np.outer(ri, ri) for ri in r)
    omega = np.linalg.solve(inertia, L)
    v = v.copy()
    v[free] += kd * (vc + np.cross(omega, r) - v[free])
    return v


def _predict(p, x, v, w, h, kd):
    """Lines 3–6 with the ground plane y = 0: returns (v, p, contacts = [(i, vn)])."""
    free = w > 0
    a = -p["air"] * (v - np.array([p["wind_x"], p["wind_y"], p["wind_z"]]))
    a[:, 1] -= p["g"]
    v = v.copy()
    v[free] += h * a[free]
    v = damp_velocities(x, v, w, kd)
    pr = x + h * v
    contacts = [(i, v[i, 1]) for i in range(len(w)) if p["ground"] and w[i] > 0 and pr[i, 1] < 0]
    return v, pr, contacts


def _finish(p, x, pr, w, h, contacts):
    """Lines 10–11: v = (p − x)/h, x = p; friction and restitution for contacts."""
    free = w > 0
    v = np.zeros_like(x)
    v[free] = (pr[free] - x[free]) / h
    x = x.copy()
    x[free] = pr[free]
    for i, vn0 in contacts:
        vn = v[i, 1]
        vt = v[i].copy()
        vt[1] = 0.0
        v[i] = (1 - p["friction"]) * vt
        v[i, 1] = -p["restitution"] * vn0 if vn0 < 0 else vn
    return x, v


def pbd_step(p: dict, links, x, v):
    """One step of Müller 2007 Algorithm 1."""
    i_, j_, rest, kind = links
    w = inverse_masses(p)
    dt, ns = p["dt"], int(p["iterations"])

    def corr(k):
        return 1 - (1 - k) ** (1 / ns) if p["stiffness_correction"] and ns > 1 else k

    ks = np.where(kind == BENDING, corr(p["stiffness"] * p["bending"]), corr(p["stiffness"]))
    v, pr, contacts = _predict(p, x, v, w, dt, p["damping"])
    for _ in range(ns):
        for c in range(len(rest)):
            if ks[c] == 0:
                continue
            a, b = i_[c], j_[c]
            ws = w[a] + w[b]
            d = pr[a] - pr[b]
            length = np.linalg.norm(d)
            if ws == 0 or length == 0:
                continue
            # Δp1 = −k w1/(w1+w2) (|p1−p2| − d) n,  Δp2 = +k w2/(w1+w2) (...) n
            s = ks[c] * (length - rest[c]) / (ws * length)
            pr[a] -= w[a] * s * d
            pr[b] += w[b] * s * d
        for i, _ in contacts:
            pr[i, 1] = max(pr[i, 1], 0.0)
    return _finish(p, x, pr, w, dt, contacts)


def xpbd_step(p: dict, links, x, v):
    """One step of XPBD with `substeps` substeps of `iterations` Gauss–Seidel sweeps."""
    i_, j_, rest, kind = links
    w = inverse_masses(p)
    subs, ns = int(p["substeps"]), int(p["iterations"])
    h = p["dt"] / subs
    kd = 1 - (1 - p["damping"]) ** (1 / subs) if subs > 1 else p["damping"]
    at = p["compliance"] / h**2
    atb = at / p["bending"] if p["bending"] > 0 else None
    for _ in range(subs):
        v, pr, contacts = _predict(p, x, v, w, h, kd)
        lam = np.zeros(len(rest))
        for _ in range(ns):
            for c in range(len(rest)):
                alpha = atb if kind[c] == BENDING else at
                if alpha is None:
                    continue
                a, b = i_[c], j_[c]
                ws = w[a] + w[b] + alpha
                d = pr[a] - pr[b]
                length = np.linalg.norm(d)
                if ws == 0 or length == 0:
                    continue
                C = length - rest[c]
                # Δλ = (−C − α̃ λ)/(w1 + w2 + α̃);  Δp = ±w Δλ ∇C
                dl = (-C - alpha * lam[c]) / ws
                lam[c] += dl
                pr[a] += w[a] * dl * d / length
                pr[b] -= w[b] * dl * d / length
            for i, _ in contacts:
                pr[i, 1] = max(pr[i, 1], 0.0)
        x, v = _finish(p, x, pr, w, h, contacts)
    return x, v
