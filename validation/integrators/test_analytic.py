"""Analytic checks of the OpenCL sweep (independent of the numpy reference).

A sweep whose thread j takes j steps of the same dt samples one trajectory: its end states
are the states after 0, 1, 2, ... steps.
"""

import math

import numpy as np
import pytest

from validation.integrators import sweep as integ

OMEGA = 2.0  # rad/s, spring k/m = ω²
X0, V0 = 1.0, 0.5


@pytest.fixture(scope="module")
def cl_sweep(pocl):
    return integ.ClSweep(pocl)


def trajectory(cl_sweep, method: int, z: float, n: int):
    """States after 0..n−1 steps of ω dt = z on the undamped spring (float64 copies)."""
    p = integ.SweepParams(method, 0, k_over_m=OMEGA**2)
    dt = np.full(n, z / OMEGA, np.float32)
    x, v, _ = cl_sweep.run(p, dt, np.arange(n, dtype=np.uint32), np.full(n, X0), np.full(n, V0))
    return float(dt[0]), x.astype(np.float64), v.astype(np.float64)


# (not ω dt = 1: its orbit has period 6 steps exactly and visits only 6 energies)
@pytest.mark.parametrize("z", [0.1, 1.3, 1.9])
def test_symplectic_euler_energy_stays_within_the_modified_energy_bounds(cl_sweep, z, report):
    # Symplectic Euler conserves I = v² + ω²x² − ω² dt x v exactly. With u = ωx, I is the
    # quadratic form of [[1, −z/2], [−z/2, 1]] (z = ω dt < 2), eigenvalues 1 ± z/2, so
    # E = (v² + u²)/2 stays within [I / (2 (1 + z/2)), I / (2 (1 − z/2))].
    dt, x, v = trajectory(cl_sweep, 1, z, 4000)
    invariant = v**2 + OMEGA**2 * x**2 - OMEGA**2 * dt * x * v
    energy = 0.5 * (v**2 + OMEGA**2 * x**2)
    i0 = invariant[0]
    lo, hi = i0 / (2 * (1 + z / 2)), i0 / (2 * (1 - z / 2))
    drift = np.abs(invariant / i0 - 1).max()
    assert drift <= 1e-4, f"modified energy drifts by {drift:.2e}"
    assert energy.min() >= lo * (1 - 1e-4) and energy.max() <= hi * (1 + 1e-4)
    # and the bound is the right one: the energy comes close to both ends
    span = hi - lo
    assert energy.min() - lo <= 0.02 * span and hi - energy.max() <= 0.02 * span
    report(
        f"symplectic Euler ω dt = {z}: E/E_mod in [{energy.min() / (i0 / 2):.4f}, {energy.max() / (i0 / 2):.4f}], "
        f"bounds [{lo / (i0 / 2):.4f}, {hi / (i0 / 2):.4f}], drift of I {drift:.1e}"
    )


@pytest.mark.parametrize("z", [0.01, 0.1, 0.5, 1.0, 2.0, 3.5])
def test_explicit_euler_energy_grows_by_one_plus_omega_dt_squared_per_step(cl_sweep, z, report):
    # E_n = E0 (1 + ω² dt²)^n for x' = x + v dt, v' = v − ω² x dt (exact arithmetic);
    # n is kept where the amplitude stays below 1e15 and below 1000 steps.
    n = min(1000, int(2 * 15 * math.log(10) / math.log1p(z * z)))
    dt, x, v = trajectory(cl_sweep, 0, z, n)
    energy = 0.5 * (v**2 + OMEGA**2 * x**2)
    z32 = OMEGA * dt  # the ω dt the float32 kernel really used
    expected = energy[0] * (1 + z32 * z32) ** np.arange(n)
    rel = np.abs(energy / expected - 1).max()
    assert rel <= 1e-4, f"max relative error {rel:.2e} over {n} steps"
    report(f"explicit Euler ω dt = {z}: E_n / (E0 (1 + ω²dt²)^n) - 1 ≤ {rel:.1e} over {n} steps")


@pytest.mark.parametrize(
    "method, order, steps",
    [(0, 1, (64, 128)), (1, 1, (64, 128)), (2, 2, (32, 64)), (3, 2, (32, 64)), (4, 4, (8, 16))],
)
def test_convergence_order_on_the_spring(cl_sweep, method, order, steps, report):
    # error at T = 1 s against x = x0 cos ωt + v0/ω sin ωt; halving dt divides it by 2^order.
    # T is not a whole number of periods: there symplectic Euler's first-order error (its v
    # lags half a step) cancels between start and end and it looks second order.
    t_end = 1.0
    p = integ.SweepParams(method, 0, k_over_m=OMEGA**2)
    dt = np.array([t_end / s for s in steps], np.float32)
    nsteps = np.array(steps, np.uint32)
    x, v, _ = cl_sweep.run(p, dt, nsteps, np.full(2, X0), np.full(2, V0))
    t = dt.astype(np.float64) * nsteps  # the time the float32 steps really reached
    xe = X0 * np.cos(OMEGA * t) + V0 / OMEGA * np.sin(OMEGA * t)
    ve = -X0 * OMEGA * np.sin(OMEGA * t) + V0 * np.cos(OMEGA * t)
    err = np.hypot(x - xe, (v - ve) / OMEGA)
    measured = math.log2(err[0] / err[1])
    assert abs(measured - order) <= 0.25, f"{integ.METHODS[method]}: order {measured:.2f}, errors {err}"
    report(
        f"{integ.METHODS[method]:<17} convergence order {measured:.2f} (expected {order}), "
        f"errors {err[0]:.2e} → {err[1]:.2e}"
    )
