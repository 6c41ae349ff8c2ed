"""The shallow-water schemes against SWASHES's analytic solutions (issue 17; swashes.py).

Each scheme of water.py runs through its numpy reference (``step_numpy``, the float32
expressions of the kernels) on SWASHES's cases, beside fv1d.py's independent first-order
finite volumes; the tables of error norms, orders, Stoker's shock and plateau and Ritter's front
are printed in the summary ("oracle numbers"). What each test asserts is what was measured:
a scheme that fails a case has a test named for the failure, which asserts that it fails.

The core's analytic solutions (core-rs/src/shallow_water/analytic.rs, which the page draws)
are compared with SWASHES's executable through ``pantin shallow_water analytic``.
"""

import json
import math
import subprocess

import numpy as np
import pytest

from validation.common.pantin import pantin_cli
from validation.shallow_water import fv1d
from validation.shallow_water import swashes as S

EPS32 = float(np.finfo(np.float32).eps)
SCHEMES = S.schemes()
TEST_RES = {c: S.CASES[c].resolutions for c in S.CASES}


def run(case: str, scheme: str, nx: int) -> S.Run:
    return S.simulate(case, scheme, nx)


# --- SWASHES itself and the analytic quantities of swashes.py --------------------------------


def test_swashes_prints_each_case_at_the_cell_centres():
    for case in S.CASES.values():
        sol = S.solution(case, 100)
        assert sol.header["version"] == S.SWASHES_VERSION
        assert sol.data.shape[0] == 100, case.name
        dx = sol.length / 100
        np.testing.assert_allclose(sol.x, (np.arange(100) + 0.5) * dx, rtol=1e-6, err_msg=case.name)
        assert np.all(sol.h >= 0), case.name


def test_swashes_refuses_a_case_that_does_not_exist():
    with pytest.raises(S.SwashesError, match="does not exist"):
        S.run_swashes(1, 3, 1, 9, 10)


def test_stoker_plateau_and_shock_of_swashes_match_the_bisection():
    sol = S.solution(S.CASES["stoker"], 800)
    st = S.stoker(float(sol.h[0]), float(sol.h[-1]))
    t, x0, dx = sol.time, sol.number("Position of the dam"), sol.length / 800
    inside = (sol.x > x0 + st.tail * t + dx) & (sol.x < x0 + st.s * t - dx)
    assert inside.sum() > 100
    np.testing.assert_allclose(sol.h[inside], st.hm, atol=2e-8)  # SWASHES prints 7 digits
    # the shock lies in SWASHES's last cell above hr
    last = sol.x[np.nonzero(sol.h > st.hr + 1e-9)[0][-1]]
    assert abs(last - (x0 + st.s * t)) <= dx
    # Rankine–Hugoniot across the shock, and the rarefaction's Riemann invariant
    g = S.GRAVITY
    assert st.s * (st.hm - st.hr) == pytest.approx(st.hm * st.um, rel=1e-12)
    flux = st.hm * st.um**2 + 0.5 * g * st.hm**2 - 0.5 * g * st.hr**2
    assert st.s * st.hm * st.um == pytest.approx(flux, rel=1e-12)
    assert st.um + 2 * math.sqrt(g * st.hm) == pytest.approx(2 * math.sqrt(g * st.hl), rel=1e-12)


def test_thacker_of_swashes_is_five_periods_and_the_parabolic_cap():
    sol = S.solution(S.CASES["thacker"], 200)
    h0, a = sol.number("Topography", "h0"), sol.number("Topography", "a")
    # SWASHES prints the time to 6 digits
    assert sol.time / S.thacker_period(h0, a) == pytest.approx(5, abs=1e-4)
    xi = sol.x - sol.length / 2
    # at a whole number of periods, h = h0 − (h0/a²)(ξ + 1/2)² where positive, u = 0
    np.testing.assert_allclose(sol.h, np.maximum(0, h0 - h0 / a**2 * (xi + 0.5) ** 2), atol=1e-6)
    np.testing.assert_allclose(sol.z, h0 * (xi**2 / a**2 - 1), atol=1e-6)
    assert np.abs(sol.u).max() < 1e-6


# --- fv1d, the reference of the dry front -------------------------------------------------------


def test_fv1d_is_positive_conservative_and_well_balanced():
    sol = S.solution(S.CASES["ritter"], 400)
    st = S.setup(S.CASES["ritter"], sol)
    r = fv1d.run(100 * st.h0, st.z, st.dx, st.t_end / 10)
    assert r.clipped == 0.0 and r.h.min() >= 0
    assert r.h.sum() == pytest.approx(100 * st.h0.sum(), rel=1e-13)
    for name in ("lake_emerged", "lake_immersed"):
        st = S.setup(S.CASES[name], S.solution(S.CASES[name], 200))
        r = fv1d.run(st.h0, st.z, st.dx, st.t_end)
        assert np.abs(r.h - st.h0).max() <= 1e-15, name
        assert np.abs(r.u).max() <= 1e-14, name


def test_fv1d_converges_to_stoker_and_ritter(report):
    for case in ("stoker", "ritter"):
        e = [run(case, S.REFERENCE, n).norms()["L1"] for n in TEST_RES[case]]
        orders = [S.order(e[k], e[k + 1], TEST_RES[case][k], TEST_RES[case][k + 1]) for k in range(len(e) - 1)]
        report(f"swashes {case:<7} fv1d L1 {', '.join(f'{v:.2e}' for v in e)}, orders {orders}")
        assert all(o >= 0.6 for o in orders), (case, orders)
    f = S.stoker_features(run("stoker", S.REFERENCE, 800))
    assert f.shock_error <= 0.01 and f.plateau_error <= 0.01


# --- the tables -------------------------------------------------------------------------------


def test_norms_of_every_scheme_on_every_case(report):
    names = list(S.CASES)
    for line in S.norms_table(names, SCHEMES, TEST_RES).splitlines():
        report(f"swashes {line}")
    for line in S.features_table(SCHEMES, TEST_RES).splitlines():
        report(f"swashes {line}")
    seconds = sum(run(c, s, n).seconds for c in names for s in SCHEMES for n in TEST_RES[c])
    report(f"swashes runs: {seconds:.1f} s of numpy")
    for c in names:
        for s in SCHEMES:
            for n in TEST_RES[c]:
                r = run(c, s, n)
                assert r.t == pytest.approx(S.setup(S.CASES[c], S.solution(S.CASES[c], n)).t_end, rel=1e-5)
                # a 1D case stays uniform across the channel
                assert r.spread <= 1e-7, (c, s, n, r.spread)


# --- Stoker: the wet dam break --------------------------------------------------------------


def test_momentum_scheme_places_the_stoker_shock_and_plateau():
    for n in TEST_RES["stoker"]:
        f = S.stoker_features(run("stoker", "momentum", n))
        assert f.shock_error <= 0.03, (n, f)
        assert f.plateau_error <= 0.03, (n, f)
    e = [run("stoker", "momentum", n).norms()["L1"] for n in TEST_RES["stoker"]]
    assert e[0] > e[1] > e[2], e


def assert_misses_the_stoker_shock(scheme: str) -> None:
    """Measured: the shock 15–24 % short of its run from the dam, the plateau 5–9 % too deep, at
    every resolution; L1 does not converge (order < 0.2 from nx = 200 to 800)."""
    e = []
    for n in TEST_RES["stoker"]:
        r = run("stoker", scheme, n)
        f = S.stoker_features(r)
        assert f.shock_error > 0.10 and f.shock < f.shock_ref, (n, f)
        assert f.plateau_error > 0.03, (n, f)
        e.append(r.norms()["L1"])
    assert S.order(e[0], e[-1], TEST_RES["stoker"][0], TEST_RES["stoker"][-1]) < 0.2, e


def test_slides_scheme_misses_the_stoker_shock():
    assert_misses_the_stoker_shock("slides")


def test_volume_scheme_misses_the_stoker_shock():
    assert_misses_the_stoker_shock("volume")


# --- Ritter: the dry dam break --------------------------------------------------------------


def ritter_cells_from_fv1d(scheme: str, n: int) -> float:
    f = S.ritter_features(run("ritter", scheme, n))
    ref = S.ritter_features(run("ritter", S.REFERENCE, n))
    return (f.front - ref.front) / f.dx


def test_momentum_scheme_ritter_front_within_3_cells_of_fv1d():
    for n in TEST_RES["ritter"]:
        cells = ritter_cells_from_fv1d("momentum", n)
        assert abs(cells) <= 3, (n, cells)


def assert_lags_the_ritter_front(scheme: str) -> None:
    """Measured: 23–26 cells (0.6 m) behind fv1d's front at nx = 200, 100–115 cells at 800."""
    for n in TEST_RES["ritter"]:
        cells = ritter_cells_from_fv1d(scheme, n)
        assert cells < -20 and cells * run("ritter", scheme, n).dx < -0.5, (n, cells)


def test_slides_scheme_lags_the_ritter_front():
    assert_lags_the_ritter_front("slides")


def test_volume_scheme_lags_the_ritter_front():
    assert_lags_the_ritter_front("volume")


# --- Thacker: the oscillation in a parabola -------------------------------------------------------


def thacker_h0() -> float:
    return S.solution(S.CASES["thacker"], 50).number("Topography", "h0")


def test_momentum_scheme_follows_thackers_oscillation():
    """Measured: L∞ 8 % then 6 % of h0 at nx = 50, 100 (3.4 % at 200), the water's centre
    after five periods at −0.461 m and −0.491 m for −0.5 m; volume to rounding."""
    e = [run("thacker", "momentum", n).norms() for n in TEST_RES["thacker"]]
    assert e[-1]["Linf"] <= 0.1 * thacker_h0() and e[1]["L1"] < e[0]["L1"], e
    r = run("thacker", "momentum", TEST_RES["thacker"][-1])
    assert r.h.sum() == pytest.approx(r.h_ref.sum(), rel=1e-5)
    centre = ((r.x - 2) * r.h).sum() / r.h.sum()
    assert abs(centre + 0.5) <= 0.02, centre


def test_volume_scheme_damps_thackers_oscillation():
    """Measured: the volume is kept, but after five periods the water's centre is at −0.13 m
    (nx = 50) and −0.29 m (100) instead of −0.5 m, and L∞ is 30 % and 21 % of h0 against the
    momentum scheme's 8 % and 6 %; finer grids stall near 0.16·h0 (nx = 800)."""
    for n in TEST_RES["thacker"]:
        r = run("thacker", "volume", n)
        assert r.h.sum() == pytest.approx(r.h_ref.sum(), rel=1e-5)
        assert r.norms()["Linf"] >= 0.3 * thacker_h0(), n
        centre = ((r.x - 2) * r.h).sum() / r.h.sum()
        assert centre > -0.4, (n, centre)


def test_slides_scheme_loses_the_water_of_thackers_oscillation():
    """Measured: nothing is left after five periods (the slides' scheme does not conserve volume)."""
    for n in TEST_RES["thacker"]:
        r = run("thacker", "slides", n)
        assert r.h.sum() < 0.01 * r.h_ref.sum(), n


# --- lakes at rest ------------------------------------------------------------------------------


def lake_level(case: str) -> float:
    return S.solution(S.CASES[case], 100).number("Initial condition", "h+z")


@pytest.mark.parametrize("scheme", ["volume", "momentum"])
def test_scheme_keeps_the_lake_with_an_emerged_bump_at_rest(scheme):
    """To float32 rounding: η + g differs from the level by an ulp in a few cells, which drives
    flows of ≤ 9e-7 m/s; the depth stays within 3.6e-8 and 6.1e-8 m of SWASHES's at nx = 100,
    200 (3 and 5 float32 ε of the 0.1 m level; asserted: 16)."""
    level = lake_level("lake_emerged")
    for n in TEST_RES["lake_emerged"]:
        r = run("lake_emerged", scheme, n)
        assert r.norms()["Linf"] <= 16 * EPS32 * level, (n, r.norms())
        assert r.vmax <= 1e-5, (n, r.vmax)


def test_slides_scheme_does_not_keep_the_lake_with_an_emerged_bump_at_rest():
    """Measured: the dry bump's ground pushes the water (no wet/dry rule): 6 cm of error,
    1.5 m/s."""
    for n in TEST_RES["lake_emerged"]:
        r = run("lake_emerged", "slides", n)
        assert r.norms()["Linf"] > 0.01, n
        assert r.vmax > 0.5, n


@pytest.mark.parametrize("scheme", [s for s in SCHEMES if s != S.REFERENCE])
def test_scheme_keeps_the_lake_over_an_immersed_bump_at_rest(scheme):
    level = lake_level("lake_immersed")
    for n in TEST_RES["lake_immersed"]:
        r = run("lake_immersed", scheme, n)
        assert r.norms()["Linf"] <= 16 * EPS32 * level, (n, r.norms())
        assert r.vmax <= 1e-5, (n, r.vmax)


# --- the core's analytic solutions (the page's curves) against SWASHES ----------------------


def core_profile(case: str, sets: dict, t: float, n: int, length: float) -> dict:
    cmd = [str(pantin_cli()), "shallow_water", "analytic", "--case", case, "--t", repr(t), "--n", str(n)]
    cmd += ["--length", repr(length), "--set", ",".join(f"{k}={v!r}" for k, v in sets.items())]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=60, check=False)
    assert r.returncode == 0, f"{' '.join(cmd)}: {r.stderr}"
    return json.loads(r.stdout)


@pytest.mark.parametrize("case", ["stoker", "ritter", "thacker"])
def test_core_analytic_profile_matches_swashes(case, report):
    n = 400
    sol = S.solution(S.CASES[case], n)
    if case == "thacker":
        h0, a = sol.number("Topography", "h0"), sol.number("Topography", "a")
        # SWASHES's shoreline starts at ξ = −a − 1/2: the core's eta (the wet centre's offset
        # at t = 0) is −1/2
        sets = {"h0": h0, "a": a, "eta": -0.5, "xc": sol.length / 2}
    else:
        sets = {"hl": float(sol.h[0]), "x0": sol.number("Position of the dam")}
        if case == "stoker":
            sets["hr"] = float(sol.h[-1])
    out = core_profile(case, sets, sol.time, n, sol.length)
    np.testing.assert_allclose(out["x"], sol.x, atol=1e-9)
    diff = float(np.abs(np.array(out["depth"]) - sol.h).max())
    report(f"swashes core analytic {case:<7} vs SWASHES (nx = {n}): max |Δh| = {diff:.1e} m")
    assert diff <= 1e-6
    if case == "thacker":
        assert out["valid_until"] is None  # the water never reaches the walls of the 4 m box
    else:
        assert out["valid_until"] > sol.time


def test_the_command_prints_the_tables(capsys):
    from validation import __main__ as cli

    argv = ["shallow_water", "swashes", "--cases", "stoker,lake_immersed", "--schemes", "momentum,fv1d", "--quick"]
    assert cli.main(argv) == 0
    out = capsys.readouterr().out
    assert "| stoker | momentum | 800 |" in out and "| lake_immersed | fv1d | 200 |" in out
    assert "| momentum | 800 | 6.25" in out  # the shock
    with pytest.raises(SystemExit) as e:
        cli.main(["shallow_water", "--out", "o"])  # a scenario run still needs its file
    assert e.value.code == 2
