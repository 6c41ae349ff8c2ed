"""The benchmark's numpy step: the slides scheme of :func:`water.step_numpy` (walls, fixed dt),
written for speed rather than for reading, with the same float32 operations in the same order
(so the same results, bit for bit; ``test_water.py`` checks it against ``step_numpy``).

What makes it faster than ``step_numpy`` (which stays the readable reference that the OpenCL
oracle is compared with): everything that depends only on the grid is computed once (the
face and cell coordinates, the indices and weights of the four-point means whose sample points
are fixed, and the buffers); the bilinear samples gather with ``np.take`` from flat indices
``j·w + i`` into the flattened field (its neighbours from the views shifted by 1, w, w + 1)
instead of 2-D fancy indexing with two index arrays; every operation writes into a preallocated
array (``out=``), and the clamps are ``np.clip`` with scalar bounds (``np.maximum`` and
``np.minimum`` with a scalar ran 8× slower than an add in numpy 2.4). The slides scheme with
walls and a fixed dt only: what the benchmark runs (``bench.py``; other cases use step_numpy).
"""

from __future__ import annotations

import numpy as np

from . import water as W

F = np.float32


class _Sampler:
    """Buffers of one bilinear sample of a field with rows of width ``w`` (``water._sample``
    with the clamp bounds hx, lx along x and hy, ly along y), for arrays of ``shape``."""

    def __init__(self, shape, w, hx, lx, hy, ly):
        self.w, self.hx, self.lx, self.hy, self.ly = w, F(hx), F(lx), F(hy), F(ly)
        self.t = [np.empty(shape, F) for _ in range(6)]
        self.k = np.empty(shape, np.intp)

    def __call__(self, q, u, v, out):
        """Bilinear sample of the flat field q at (u, v) into out; u, v are overwritten."""
        uc, vc = u, v
        i0, j0, a, b = self.t[:4]
        # water._cell_of; floor(uc) ≥ 0, so min(floor, lo) = clip(floor, 0, lo)
        np.clip(uc, F(0), self.hx, out=uc)
        np.floor(uc, out=i0)
        np.clip(i0, F(0), self.lx, out=i0)
        np.subtract(uc, i0, out=uc)  # fx
        np.clip(vc, F(0), self.hy, out=vc)
        np.floor(vc, out=j0)
        np.clip(j0, F(0), self.ly, out=j0)
        np.subtract(vc, j0, out=vc)  # fy
        np.multiply(j0, F(self.w), out=j0)  # exact: j0·w + i0 < 2²⁴
        np.add(j0, i0, out=j0)
        k = self.k
        k[...] = j0
        fx, fy = uc, vc
        w = self.w
        _lerp_take(q, q[1:], k, fx, a, b, i0)  # bottom → a
        _lerp_take(q[w:], q[w + 1 :], k, fx, b, out, j0)  # top → b
        # (1 − fy)·bottom + fy·top
        np.subtract(F(1), fy, out=i0)
        np.multiply(i0, a, out=i0)
        np.multiply(fy, b, out=out)
        np.add(i0, out, out=out)
        return out


def _lerp_take(q0, q1, k, f, out, t1, t2):
    """out = (1 − f)·q0[k] + f·q1[k] (t1, t2: scratch of out's shape)."""
    np.take(q0, k, out=t1)
    np.subtract(F(1), f, out=t2)
    np.multiply(t2, t1, out=t2)
    np.take(q1, k, out=t1)
    np.multiply(f, t1, out=out)
    np.add(t2, out, out=out)


class _Mean:
    """A bilinear sample at fixed points (the means of water._sample whose coordinates depend on
    the grid only): flat indices and weights computed once, the values gathered per step."""

    def __init__(self, h, w, u, v):
        hx, lx, hy, ly = F(w - 1), F(w - 2), F(h - 1), F(h - 2)
        uc = np.clip(u, F(0), hx)
        i0 = np.minimum(np.floor(uc), lx)
        vc = np.clip(v, F(0), hy)
        j0 = np.minimum(np.floor(vc), ly)
        self.fx, self.fy = (uc - i0).astype(F), (vc - j0).astype(F)
        self.gx, self.gy = F(1) - self.fx, F(1) - self.fy
        self.k = (j0.astype(np.intp) * w + i0.astype(np.intp)).ravel()
        self.w = w
        self.t = [np.empty(u.shape, F) for _ in range(3)]

    def __call__(self, qflat, out):
        a, b, t = self.t
        k, w = self.k, self.w
        sh = out.shape
        np.take(qflat, k, out=a.reshape(-1))
        np.multiply(self.gx, a, out=a)
        np.take(qflat[1:], k, out=t.reshape(-1))
        np.multiply(self.fx, t, out=t)
        np.add(a, t, out=a)  # bottom
        np.take(qflat[w:], k, out=b.reshape(-1))
        np.multiply(self.gx, b, out=b)
        np.take(qflat[w + 1 :], k, out=t.reshape(-1))
        np.multiply(self.fx, t, out=t)
        np.add(b, t, out=b)  # top
        np.multiply(self.gy, a, out=a)
        np.multiply(self.fy, b, out=out.reshape(sh))
        np.add(a, out, out=out)
        return out


class SlidesNumpy:
    """Steps the slides scheme (walls, fixed dt) of a scenario in numpy, fields kept here."""

    def __init__(self, s: W.Scenario):
        if s.scheme != 0 or s.boundary != 0 or s.auto_dt:
            raise ValueError("SlidesNumpy: slides scheme, walls and a fixed dt only (else use step_numpy)")
        nx, ny = s.nx, s.ny
        self.nx, self.ny = nx, ny
        p = s.params()
        self.dx, self.a, self.damping = F(p["dx"][0]), F(p["a"][0]), F(p["damping"][0])
        self.dt = F(p["dt"][0])
        self.s = self.dt / self.dx
        self.keep = np.maximum(F(0), F(1) - self.damping * self.dt)
        self.g = np.ascontiguousarray(s.g, F)
        self.eta, self.v1, self.v2 = (np.array(a, F) for a in (s.eta, s.v1, s.v2))
        self.eta2 = np.empty_like(self.eta)
        self.v1b, self.v2b = np.empty_like(self.v1), np.empty_like(self.v2)
        # the coordinates (water.step_numpy's meshgrids) and the fixed-point means
        i1 = np.arange(nx + 1, dtype=F)[None, :]
        j1 = np.arange(ny, dtype=F)[:, None]
        self.x1 = np.broadcast_to(i1, (ny, nx + 1))
        self.y1 = np.broadcast_to(j1 + F(0.5), (ny, nx + 1))  # py of the x-faces
        self.mean_v2 = _Mean(ny + 1, nx, np.broadcast_to(i1 - F(0.5), (ny, nx + 1)), self.y1)
        i2 = np.arange(nx, dtype=F)[None, :]
        j2 = np.arange(ny + 1, dtype=F)[:, None]
        self.x2 = np.broadcast_to(i2 + F(0.5), (ny + 1, nx))  # px of the y-faces
        self.y2 = np.broadcast_to(j2, (ny + 1, nx))
        self.mean_v1 = _Mean(ny, nx + 1, self.x2, np.broadcast_to(j2 - F(0.5), (ny + 1, nx)))
        self.xc = np.broadcast_to(i2 + F(0.5), (ny, nx))  # cell centres
        self.yc = np.broadcast_to(j1 + F(0.5), (ny, nx))
        self.samp1 = _Sampler((ny, nx + 1), nx + 1, nx, nx - 1, ny - 1, ny - 2)
        self.samp2 = _Sampler((ny + 1, nx), nx, nx - 1, nx - 2, ny, ny - 1)
        self.sampc = _Sampler((ny, nx), nx, nx - 1, nx - 2, ny - 1, ny - 2)
        self.t1 = [np.empty((ny, nx + 1), F) for _ in range(3)]
        self.t2 = [np.empty((ny + 1, nx), F) for _ in range(3)]
        self.tc = [np.empty((ny, nx), F) for _ in range(4)]

    def fields(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return self.eta, self.v1, self.v2

    def step(self, n: int = 1) -> None:
        for _ in range(n):
            self._step()

    def _step(self) -> None:
        nx, ny, s, dt, dx = self.nx, self.ny, self.s, self.dt, self.dx
        eta, v1, v2 = self.eta, self.v1, self.v2
        f1, f2 = v1.reshape(-1), v2.reshape(-1)
        # advect v1: v1 at (i − s·v1, j + ½ − s·mean(v2) − ½)
        u, v, vv = self.t1
        self.mean_v2(f2, vv)
        np.multiply(s, v1, out=u)
        np.subtract(self.x1, u, out=u)
        np.multiply(s, vv, out=v)
        np.subtract(self.y1, v, out=v)
        np.subtract(v, F(0.5), out=v)
        self.samp1(f1, u, v, self.v1b)
        # advect v2: v2 at (i + ½ − s·mean(v1) − ½, j − s·v2)
        u, v, uu = self.t2
        self.mean_v1(f1, uu)
        np.multiply(s, uu, out=u)
        np.subtract(self.x2, u, out=u)
        np.subtract(u, F(0.5), out=u)
        np.multiply(s, v2, out=v)
        np.subtract(self.y2, v, out=v)
        self.samp2(f2, u, v, self.v2b)
        # advect η at the cell centres, v the means of the faces on either side
        u, v, t, div = self.tc
        np.multiply(F(0.5), v1[:, :-1], out=u)  # _lerp(a, b, ½) = (1 − ½)·a + ½·b
        np.multiply(F(0.5), v1[:, 1:], out=t)
        np.add(u, t, out=u)
        np.multiply(F(0.5), v2[:-1, :], out=v)
        np.multiply(F(0.5), v2[1:, :], out=t)
        np.add(v, t, out=v)
        np.multiply(s, u, out=u)
        np.subtract(self.xc, u, out=u)
        np.subtract(u, F(0.5), out=u)
        np.multiply(s, v, out=v)
        np.subtract(self.yc, v, out=v)
        np.subtract(v, F(0.5), out=v)
        eta2 = self.sampc(eta.reshape(-1), u, v, self.eta2)
        # height: η ← η2 − η2·div·Δt, div = ((r − l) + (t − b)) / dx
        v1b, v2b = self.v1b, self.v2b
        np.subtract(v1b[:, 1:], v1b[:, :-1], out=div)
        np.subtract(v2b[1:, :], v2b[:-1, :], out=t)
        np.add(div, t, out=div)
        np.divide(div, dx, out=div)
        np.multiply(eta2, div, out=div)
        np.multiply(div, dt, out=div)
        np.subtract(eta2, div, out=eta)  # the new η
        # velocity: v ← (v − Δt·a·(h_r − h_l)/dx)·keep on the interior faces, walls 0
        h = np.add(eta, self.g, out=u)
        c = dt * self.a
        vx = self.t1[0][:, 1:nx]
        np.subtract(h[:, 1:], h[:, :-1], out=vx)
        np.multiply(c, vx, out=vx)
        np.divide(vx, dx, out=vx)
        np.subtract(v1b[:, 1:nx], vx, out=v1[:, 1:nx])
        np.multiply(v1[:, 1:nx], self.keep, out=v1[:, 1:nx])
        vy = self.t2[0][1:ny, :]
        np.subtract(h[1:, :], h[:-1, :], out=vy)
        np.multiply(c, vy, out=vy)
        np.divide(vy, dx, out=vy)
        np.subtract(v2b[1:ny, :], vy, out=v2[1:ny, :])
        np.multiply(v2[1:ny, :], self.keep, out=v2[1:ny, :])
        v1[:, 0] = v1[:, nx] = 0
        v2[0, :] = v2[ny, :] = 0
