"""Stability sweep of the integrators chapter: numpy reference and OpenCL runner.

The kernel is ``web/src/demos/integrators/sweep.wgsl``; its hand port to OpenCL C is
``kernels-cl/integrators/sweep.cl``. Thread i integrates one 1-D oscillator from
``(x[i], v[i])`` with step ``dt[i]`` (s) for ``nsteps[i]`` steps, in float32.

:func:`sweep_numpy` is the numpy reference, vectorised over threads. It evaluates the same
float32 expressions in the same order as the kernel, so the two agree to rounding.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ..common import cl as vcl

#: Method codes (``SweepParams.method``), indexed by code.
METHODS = ("explicit_euler", "symplectic_euler", "verlet", "rk2_midpoint", "rk4")
#: System codes (``SweepParams.system``), indexed by code.
SYSTEMS = ("spring", "pendulum")

#: A run stops when |x| or |v| would exceed this (``X_MAX`` in the kernel).
X_MAX = np.float32(1e30)
#: Most steps one oscillator may take (``MAX_STEPS`` in core-rs/src/integrators/sweep.rs).
MAX_STEPS = 10_000_000
#: Workgroup size of ``sweep_step``.
WORKGROUP_SIZE = 64

#: The WGSL uniform ``SweepParams`` (32 bytes, no padding between fields).
PARAMS_DTYPE = np.dtype(
    [
        ("n", "<u4"),
        ("method", "<u4"),
        ("system", "<u4"),
        ("_pad", "<u4"),
        ("k_over_m", "<f4"),
        ("c_over_m", "<f4"),
        ("g_over_l", "<f4"),
        ("_pad2", "<f4"),
    ]
)
assert PARAMS_DTYPE.itemsize == 32


@dataclass(frozen=True)
class SweepParams:
    """Parameters of a sweep, as in the WGSL uniform (``n`` comes from the arrays).

    ``method`` and ``system`` are codes (indices into :data:`METHODS`, :data:`SYSTEMS`);
    ``k_over_m`` is k/m (1/s²), ``c_over_m`` is c/m (1/s, both systems), ``g_over_l`` is
    g/l (1/s²).
    """

    method: int
    system: int
    k_over_m: float = 0.0
    c_over_m: float = 0.0
    g_over_l: float = 0.0

    @property
    def omega(self) -> float:
        """Angular frequency of the undamped small oscillation (rad/s), from the float32
        coefficient that the kernel sees (as core-rs's ``SweepParams::omega``)."""
        return math.sqrt(float(np.float32(self.g_over_l if self.system == 1 else self.k_over_m)))

    def packed(self, n: int) -> np.ndarray:
        """The 32 bytes of the uniform, as a one-element structured array."""
        p = np.zeros(1, PARAMS_DTYPE)
        p["n"], p["method"], p["system"] = n, self.method, self.system
        p["k_over_m"], p["c_over_m"], p["g_over_l"] = self.k_over_m, self.c_over_m, self.g_over_l
        return p

    def to_json(self) -> dict:
        return {
            "method": METHODS[self.method],
            "system": SYSTEMS[self.system],
            "k_over_m": self.k_over_m,
            "c_over_m": self.c_over_m,
            "g_over_l": self.g_over_l,
        }


def check_sweep(p: SweepParams, dt, nsteps, x, v):
    """Validates a sweep like core-rs's ``check_sweep``; returns float32/uint32 copies.

    Raises ``ValueError`` with a clear message on bad input.
    """
    dt = np.asarray(dt)
    nsteps_in = np.asarray(nsteps)
    arrays = {"dt": dt, "nsteps": nsteps_in, "x": np.asarray(x), "v": np.asarray(v)}
    n = dt.size
    for name, a in arrays.items():
        if a.ndim != 1 or a.size != n:
            raise ValueError(f"sweep: {name} has shape {a.shape}, expected ({n},)")
    if not 0 <= p.method < len(METHODS):
        raise ValueError(f"sweep: unknown method {p.method} (0..{len(METHODS)} = {METHODS})")
    if not 0 <= p.system < len(SYSTEMS):
        raise ValueError(f"sweep: unknown system {p.system} (0..{len(SYSTEMS)} = {SYSTEMS})")
    for name in ("k_over_m", "c_over_m", "g_over_l"):
        if not math.isfinite(getattr(p, name)):
            raise ValueError(f"sweep: {name} = {getattr(p, name)} is not finite")
    dt = dt.astype(np.float32)
    if not np.all(np.isfinite(dt) & (dt > 0)):
        i = int(np.argmin(np.isfinite(dt) & (dt > 0)))
        raise ValueError(f"sweep: dt[{i}] = {dt[i]} must be finite and > 0")
    if nsteps_in.size and not np.issubdtype(nsteps_in.dtype, np.integer):
        raise ValueError(f"sweep: nsteps must be integers, not {nsteps_in.dtype}")
    if nsteps_in.size and (np.any(nsteps_in < 0) or np.any(nsteps_in > MAX_STEPS)):
        raise ValueError(f"sweep: nsteps must lie in 0..{MAX_STEPS}")
    x = arrays["x"].astype(np.float32)
    v = arrays["v"].astype(np.float32)
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(v))):
        raise ValueError("sweep: the initial states must be finite")
    return dt, nsteps_in.astype(np.uint32), x, v


def _accel(p: SweepParams, x: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Acceleration a(x, v) of the chosen system, float32."""
    c = np.float32(p.c_over_m)
    if p.system == 1:
        # pendulum: a = −(g/l) sin x − (c/m) v
        return -np.float32(p.g_over_l) * np.sin(x) - c * v
    # spring: a = −(k/m) x − (c/m) v
    return -np.float32(p.k_over_m) * x - c * v


def step_numpy(p: SweepParams, x: np.ndarray, v: np.ndarray, dt: np.ndarray):
    """One step of size dt (s) from (x, v) with method ``p.method``, all float32 arrays."""
    h = np.float32(0.5) * dt
    a = lambda x, v: _accel(p, x, v)  # noqa: E731 (reads like the slide)
    if p.method == 0:
        # explicit Euler: x' = x + v dt, v' = v + a(x, v) dt
        acc = a(x, v)
        return x + v * dt, v + acc * dt
    if p.method == 1:
        # symplectic Euler: v' = v + a(x, v) dt, then x' = x + v' dt
        v1 = v + a(x, v) * dt
        return x + v1 * dt, v1
    if p.method == 2:
        # Verlet, velocity form; its positions are those of Störmer's x' = 2x − x_prev + a dt²
        v_half = v + h * a(x, v)  # v½ = v + a(x, v) dt/2
        x1 = x + v_half * dt  # x' = x + v½ dt
        return x1, v_half + h * a(x1, v_half)  # v' = v½ + a(x', v½) dt/2
    if p.method == 3:
        # RK2 midpoint: (x_m, v_m) = (x, v) + (v, a(x, v)) dt/2; (x', v') = (x, v) + (v_m, a(x_m, v_m)) dt
        x_mid = x + h * v
        v_mid = v + h * a(x, v)
        return x + dt * v_mid, v + dt * a(x_mid, v_mid)
    if p.method == 4:
        # RK4: k_j = f(y + c_j dt k_{j−1}), f(x, v) = (v, a(x, v)); y' = y + dt/6 (k1 + 2k2 + 2k3 + k4)
        two = np.float32(2.0)
        k1x = v
        k1v = a(x, v)
        k2x = v + h * k1v
        k2v = a(x + h * k1x, v + h * k1v)
        k3x = v + h * k2v
        k3v = a(x + h * k2x, v + h * k2v)
        k4x = v + dt * k3v
        k4v = a(x + dt * k3x, v + dt * k3v)
        sixth = dt / np.float32(6.0)
        return (
            x + sixth * (k1x + two * k2x + two * k3x + k4x),
            v + sixth * (k1v + two * k2v + two * k3v + k4v),
        )
    raise ValueError(f"unknown method {p.method}")


def _bounded(s: np.ndarray) -> np.ndarray:
    """|s| ≤ X_MAX, False for inf and NaN."""
    return np.abs(s) <= X_MAX


def sweep_numpy(p: SweepParams, dt, nsteps, x, v):
    """numpy reference of ``sweep_step``: returns the end states (x, v), float32 arrays.

    All threads advance together; thread i is frozen once it has taken ``nsteps[i]`` steps,
    or at its last state with |x|, |v| ≤ X_MAX when the next one would leave that bound.
    """
    dt, nsteps, x, v = check_sweep(p, dt, nsteps, x, v)
    running = nsteps > 0
    with np.errstate(over="ignore", invalid="ignore"):
        for s in range(int(nsteps.max(initial=0))):
            x1, v1 = step_numpy(p, x, v, dt)
            # stop early: keep the last state whose |x| and |v| are at most X_MAX
            running &= _bounded(x1) & _bounded(v1)
            x = np.where(running, x1, x)
            v = np.where(running, v1, v)
            running &= nsteps > s + 1
            if not running.any():
                break
    return x, v


@dataclass
class ClSweep:
    """A compiled ``sweep_step`` on an OpenCL device."""

    device: vcl.ClDevice

    def __post_init__(self):
        self.program = self.device.build("integrators/sweep.cl")

    def run(self, p: SweepParams, dt, nsteps, x, v):
        """Runs the sweep; returns (x, v, seconds), seconds being the kernel's profiled time."""
        cl = vcl.pyopencl()
        dt, nsteps, x, v = check_sweep(p, dt, nsteps, x, v)
        n = dt.size
        if n == 0:
            return x, v, 0.0
        ctx, queue = self.device.context, self.device.queue
        mf = cl.mem_flags
        bufs = [
            cl.Buffer(ctx, mf.READ_ONLY | mf.COPY_HOST_PTR, hostbuf=p.packed(n)),
            cl.Buffer(ctx, mf.READ_ONLY | mf.COPY_HOST_PTR, hostbuf=dt),
            cl.Buffer(ctx, mf.READ_ONLY | mf.COPY_HOST_PTR, hostbuf=nsteps),
            cl.Buffer(ctx, mf.READ_WRITE | mf.COPY_HOST_PTR, hostbuf=x),
            cl.Buffer(ctx, mf.READ_WRITE | mf.COPY_HOST_PTR, hostbuf=v),
        ]
        global_size = -(-n // WORKGROUP_SIZE) * WORKGROUP_SIZE
        kernel = cl.Kernel(self.program, "sweep_step")
        kernel.set_args(*bufs)
        start = time.perf_counter()
        event = cl.enqueue_nd_range_kernel(queue, kernel, (global_size,), (WORKGROUP_SIZE,))
        event.wait()
        wall = time.perf_counter() - start
        try:
            seconds = (event.profile.end - event.profile.start) * 1e-9
        except cl.Error:
            seconds = wall
        cl.enqueue_copy(queue, x, bufs[3])
        cl.enqueue_copy(queue, v, bufs[4])
        queue.finish()
        return x, v, seconds


def sweep_grid(omega: float, n_dt: int = 256, lo: float = 0.01, hi: float = 3.5, periods: float = 20.0):
    """dt log-spaced over lo/ω … hi/ω (s) and nsteps = ⌈T/dt⌉ for T = periods · 2π/ω."""
    if not (omega > 0 and 0 < lo < hi and n_dt >= 1 and periods >= 0):
        raise ValueError("sweep_grid: need ω > 0, 0 < lo < hi, n_dt ≥ 1, periods ≥ 0")
    dt = (np.exp(np.linspace(math.log(lo), math.log(hi), n_dt)) / omega).astype(np.float32)
    t_end = periods * 2.0 * math.pi / omega
    nsteps = np.ceil(t_end / dt.astype(np.float64)).astype(np.uint32)
    return dt, nsteps


def amplitude(x, v, omega: float) -> np.ndarray:
    """Amplitude A = √(x² + (v/ω)²), float64."""
    return np.hypot(np.asarray(x, np.float64), np.asarray(v, np.float64) / omega)


def scaled_diff(a, b, a0: float, omega: float) -> np.ndarray:
    """|a − b| per run on the scale of the orbit A0 + A_b: max(|Δx|/s, |Δv|/(ω s))."""
    (xa, va), (xb, vb) = a, b
    s = a0 + amplitude(xb, vb, omega)
    dx = np.abs(np.asarray(xa, np.float64) - xb) / s
    dv = np.abs(np.asarray(va, np.float64) - vb) / (omega * s)
    return np.maximum(dx, dv)


#: Relative tolerance of an implementation against the numpy reference, on the scale A0 + A.
TOL = 1e-4
#: Size of the perturbations of x0 (times A0) and v0 (times ω A0) that tell well- from
#: ill-conditioned runs: about 16 float32 ulps of the initial state.
PERTURBATION = 1e-6
#: A run "blew up" when its amplitude exceeds this many times the initial amplitude.
BLOWN = 1e6


@dataclass
class Comparison:
    """An implementation's end states against the numpy reference, run by run.

    Same design as core-rs/tests/wgpu_sweep.rs. Two float32 implementations of the same
    expressions differ only by rounding (here: their sin), and most runs turn that into a
    difference of the same order; but large steps make the pendulum a chaotic map, energy
    gain brings it near the separatrix, and an unstable run may stop at the |x| ≤ 1e30 guard
    on a knife edge, so for some runs the end state is not determined by f32 arithmetic.
    The reference finds them itself: it is rerun from x0 + δ A0 and from v0 + δ ω A0
    (δ = PERTURBATION), the two columns of a finite-difference Jacobian of the end state, so
    the larger of the two moves bounds its sensitivity in every direction within √2.

    * *Well-conditioned* runs (both moves ≤ tol/4, scaled by the orbit, see
      :func:`scaled_diff`) must agree with the reference within ``tol``.
    * The others must stay finite and inside the guard, and agree on "blew up"
      (A > BLOWN·A0) whenever the three reference runs agree on it.
    """

    name: str
    omega_dt: np.ndarray
    diff: np.ndarray
    sensitivity: np.ndarray
    blown_ref: np.ndarray
    blown_settled: np.ndarray
    blown_got: np.ndarray
    inside_guard: np.ndarray
    tol: float

    @property
    def well(self) -> np.ndarray:
        """The well-conditioned runs."""
        return self.sensitivity <= self.tol / 4

    @property
    def max_diff(self) -> float:
        """Largest scaled difference over the well-conditioned runs."""
        return float(self.diff[self.well].max(initial=0.0))

    def failures(self) -> list[str]:
        out = []
        for i in np.flatnonzero(~self.inside_guard):
            out.append(f"{self.name} ω dt = {self.omega_dt[i]:.4f}: state outside the guard")
        for i in np.flatnonzero(self.well & (self.diff > self.tol)):
            out.append(
                f"{self.name} ω dt = {self.omega_dt[i]:.4f}: scaled difference {self.diff[i]:.2e} > {self.tol:.1e}"
            )
        for i in np.flatnonzero(~self.well & self.blown_settled & (self.blown_got != self.blown_ref)):
            out.append(f"{self.name} ω dt = {self.omega_dt[i]:.4f}: disagrees with numpy on blowing up")
        return out


def compare_with_numpy(p: SweepParams, dt, nsteps, x0: float, v0: float, x, v, tol: float = TOL, name: str = ""):
    """Compares end states (x, v) of a sweep started at (x0, v0) with :func:`sweep_numpy`."""
    dt = np.asarray(dt, np.float32)
    omega = p.omega
    a0 = float(amplitude(x0, v0, omega))
    full = lambda value: np.full(dt.size, value, np.float32)  # noqa: E731
    ref = sweep_numpy(p, dt, nsteps, full(x0), full(v0))
    moved_x = sweep_numpy(p, dt, nsteps, full(x0 + PERTURBATION * a0), full(v0))
    moved_v = sweep_numpy(p, dt, nsteps, full(x0), full(v0 + PERTURBATION * omega * a0))
    blown = lambda s: amplitude(s[0], s[1], omega) > BLOWN * a0  # noqa: E731
    x, v = np.asarray(x), np.asarray(v)
    return Comparison(
        name=name or f"{SYSTEMS[p.system]}/{METHODS[p.method]}",
        omega_dt=omega * dt.astype(np.float64),
        diff=scaled_diff((x, v), ref, a0, omega),
        sensitivity=np.maximum(scaled_diff(moved_x, ref, a0, omega), scaled_diff(moved_v, ref, a0, omega)),
        blown_ref=blown(ref),
        blown_settled=(blown(ref) == blown(moved_x)) & (blown(ref) == blown(moved_v)),
        blown_got=blown((x, v)),
        inside_guard=(np.abs(x) <= X_MAX) & (np.abs(v) <= X_MAX),
        tol=tol,
    )
