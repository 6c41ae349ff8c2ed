"""Kovar, Gleicher & Pighin (2002) frame distance in numpy, written from the paper, not from
the Rust core.

The distance between the window of k frames starting at frame i of clip A and the window
starting at frame j of clip B is ``min over (θ, x0, z0) of Σ w ‖p − T p′‖²`` (T a turn about
the vertical and a shift in the ground plane), reported as the RMS ``√(D / W)``, W = k Σ w.

:func:`matrix` expands the cost around the optimal turn of the centred clouds,
``D = Σw‖p‖² + Σw‖p′‖² − ‖c‖²/W − ‖c′‖²/W − 2 Σw y y′ − 2 √(A² + B²)``, with every window sum
taken as a sum of k shifted slices of per-frame-pair Gram matrices (vectorised, O(n² J + n² k)).
:func:`kabsch` aligns two clouds by the SVD of their 2×2 weighted cross-covariance (rotations
only) and measures the residual point by point: a second, independent way for spot checks.
"""

from __future__ import annotations

import numpy as np


def window_sums(m: np.ndarray, k: int) -> np.ndarray:
    """``S[i, j] = Σ_{p<k} m[i+p, j+p]`` for every window start (shape (n−k+1, n′−k+1))."""
    r, c = m.shape[0] - k + 1, m.shape[1] - k + 1
    out = np.zeros((r, c))
    for p in range(k):
        out += m[p : p + r, p : p + c]
    return out


def sliding(v: np.ndarray, k: int) -> np.ndarray:
    """``s[i] = Σ_{p<k} v[i+p]``."""
    c = np.concatenate([[0.0], np.cumsum(v)])
    return c[k:] - c[:-k]


def matrix(pa: np.ndarray, pb: np.ndarray, w: np.ndarray, k: int) -> np.ndarray:
    """RMS aligned distance (m) between every window of ``pa`` (frames, joints, 3) and every
    window of ``pb``."""
    xa, ya, za = pa[..., 0], pa[..., 1], pa[..., 2]
    xb, yb, zb = pb[..., 0], pb[..., 1], pb[..., 2]
    a = window_sums((w * xa) @ xb.T + (w * za) @ zb.T, k)
    b = window_sums((w * xa) @ zb.T - (w * za) @ xb.T, k)
    y = window_sums((w * ya) @ yb.T, k)
    wt = k * w.sum()
    cxa, cza = sliding((w * xa).sum(1), k), sliding((w * za).sum(1), k)
    cxb, czb = sliding((w * xb).sum(1), k), sliding((w * zb).sum(1), k)
    s2a = sliding((w * (pa**2).sum(-1)).sum(1), k)
    s2b = sliding((w * (pb**2).sum(-1)).sum(1), k)
    ac = a - (np.outer(cxa, cxb) + np.outer(cza, czb)) / wt
    bc = b - (np.outer(cxa, czb) - np.outer(cza, cxb)) / wt
    d = (
        s2a[:, None]
        + s2b[None, :]
        - ((cxa**2 + cza**2) / wt)[:, None]
        - ((cxb**2 + czb**2) / wt)[None, :]
        - 2.0 * y
        - 2.0 * np.sqrt(ac**2 + bc**2)
    )
    return np.sqrt(np.maximum(d, 0.0) / wt)


def kabsch(a: np.ndarray, b: np.ndarray, w: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """The rotation about the vertical and the ground shift taking cloud ``b`` (points, 3) onto
    ``a``, by the SVD of the weighted 2×2 cross-covariance of the (x, z) coordinates; returns
    the RMS residual (m), the 2×2 rotation acting on (x, z) and the shift."""
    ga, gb = a[:, [0, 2]], b[:, [0, 2]]
    ca = (w[:, None] * ga).sum(0) / w.sum()
    cb = (w[:, None] * gb).sum(0) / w.sum()
    h = ((gb - cb) * w[:, None]).T @ (ga - ca)
    u, _, vt = np.linalg.svd(h)
    r = vt.T @ u.T
    if np.linalg.det(r) < 0:  # a reflection: flip the weaker axis
        vt[1] *= -1
        r = vt.T @ u.T
    t = ca - r @ cb
    moved = gb @ r.T + t
    res = (w * (((ga - moved) ** 2).sum(1) + (a[:, 1] - b[:, 1]) ** 2)).sum()
    return float(np.sqrt(res / w.sum())), r, t
