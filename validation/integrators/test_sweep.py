"""kernels-cl/integrators/sweep.cl against the numpy reference, all methods × both systems.

Tolerance and the well-/ill-conditioned split are documented in
``validation.integrators.sweep.Comparison`` (the same design as core-rs/tests/wgpu_sweep.rs).
"""

import re
from pathlib import Path

import numpy as np
import pytest

from validation.common.sources import rust_struct_body
from validation.integrators import sweep as integ

ROOT = Path(__file__).resolve().parents[2]

#: The two systems of the sweep with their initial state (x0, v0), as in wgpu_sweep.rs.
SYSTEMS = {
    # undamped spring, ω = 2 rad/s
    "spring": (integ.SweepParams(0, 0, k_over_m=4.0), 1.0, 0.5),
    # lightly damped pendulum, ω = √9.81 rad/s
    "pendulum": (integ.SweepParams(0, 1, c_over_m=0.2, g_over_l=9.81), 1.0, 0.5),
}

#: Every run with ω dt up to this must be well-conditioned. (Not much more: explicit Euler and
#: RK2 gain energy on the pendulum, which brings some runs near the separatrix at ω dt ≈ 0.1.)
SMALL_STEP = 0.05


@pytest.fixture(scope="module")
def cl_sweep(pocl):
    return integ.ClSweep(pocl)


@pytest.mark.parametrize("method", integ.METHODS)
@pytest.mark.parametrize("system", SYSTEMS)
def test_opencl_sweep_matches_numpy(cl_sweep, system, method, report):
    base, x0, v0 = SYSTEMS[system]
    p = integ.SweepParams(integ.METHODS.index(method), base.system, base.k_over_m, base.c_over_m, base.g_over_l)
    dt, nsteps = integ.sweep_grid(p.omega)
    n = dt.size
    x, v, seconds = cl_sweep.run(p, dt, nsteps, np.full(n, x0), np.full(n, v0))
    cmp = integ.compare_with_numpy(p, dt, nsteps, x0, v0, x, v)
    report(
        f"{cmp.name:<26} well-conditioned {int(cmp.well.sum()):>3}/{n}, blown up {int(cmp.blown_ref.sum()):>3}, "
        f"max scaled |CL - numpy| {cmp.max_diff:.2e} (tol {cmp.tol:.0e}), "
        f"{int(nsteps.astype(np.int64).sum())} steps in {seconds * 1e3:.1f} ms on PoCL"
    )
    assert not cmp.failures(), "\n".join(cmp.failures())
    # the strict comparison must cover most of the sweep, and every small step
    assert cmp.well.sum() * 4 >= n * 3, f"only {cmp.well.sum()} of {n} runs well-conditioned"
    assert cmp.well[cmp.omega_dt <= SMALL_STEP].all(), f"a run with ω dt ≤ {SMALL_STEP} is ill-conditioned"


def test_unstable_runs_stop_at_their_last_bounded_state(cl_sweep):
    # symplectic Euler on the spring blows up for ω dt > 2; give it far more steps than needed
    p = integ.SweepParams(1, 0, k_over_m=4.0)
    dt = np.array([1.5, 0.1], np.float32)  # ω dt = 3 (unstable), 0.2 (stable)
    nsteps = np.array([100_000, 1000], np.uint32)
    x, v, _ = cl_sweep.run(p, dt, nsteps, np.ones(2), np.zeros(2))
    xr, vr = integ.sweep_numpy(p, dt, nsteps, np.ones(2), np.zeros(2))
    assert np.all(np.isfinite(x)) and np.all(np.abs(x) <= integ.X_MAX) and np.all(np.abs(v) <= integ.X_MAX)
    assert max(abs(x[0]), abs(v[0])) > 1e27, "stopped long before the guard"
    assert abs(x[1]) < 2 and abs(v[1]) < 4
    np.testing.assert_array_equal(x, xr)
    np.testing.assert_array_equal(v, vr)


def test_bad_input_is_a_value_error():
    p = integ.SweepParams(4, 0, k_over_m=1.0)
    one = np.ones(1)
    with pytest.raises(ValueError, match="dt"):
        integ.sweep_numpy(p, [0.0], [1], one, one)
    with pytest.raises(ValueError, match="shape"):
        integ.sweep_numpy(p, [0.1, 0.1], [1], one, one)
    with pytest.raises(ValueError, match="method"):
        integ.sweep_numpy(integ.SweepParams(7, 0), [0.1], [1], one, one)
    with pytest.raises(ValueError, match="integers"):
        integ.sweep_numpy(p, [0.1], [1.5], one, one)


def test_params_layout_is_the_same_in_wgsl_cl_rust_and_numpy():
    wgsl = (ROOT / "web/src/demos/integrators/sweep.wgsl").read_text()
    cl = (ROOT / "kernels-cl/integrators/sweep.cl").read_text()
    wgsl_fields = re.findall(r"^\s*(\w+)\s*:", re.search(r"struct SweepParams \{(.*?)\}", wgsl, re.S).group(1), re.M)
    cl_fields = re.findall(r"(\w+)\s*;", re.search(r"typedef struct \{(.*?)\} SweepParams;", cl, re.S).group(1))
    rust_fields = re.findall(r"pub (\w+):", rust_struct_body("SweepParams"))
    assert wgsl_fields == list(integ.PARAMS_DTYPE.names)
    assert cl_fields == wgsl_fields
    assert rust_fields == wgsl_fields
