"""The collisions chapter: ``pantin collisions`` (the native lab) against the independent
reference of validation/collisions/reference.py.

Tolerances, from the physics and from float64 rounding, not fitted to the output:

- the time-of-impact lane is the exact bouncing ball: its state at any step is the analytic
  trajectory up to rounding, and its sampled apexes are r^(2k) h0 minus at most g dt²/8 (the
  nearest step end is dt/2 from the apex);
- the projection lane's rebound heights stay inside the bounds derived from symplectic
  Euler's invariant (:func:`reference.projection_apex_bounds`): 1–4 % below r² h here;
- the swept wall lane never tunnels, whatever u dt / wall_w, and follows the analytic
  piecewise-linear motion; the discrete lane never tunnels while u dt < wall_w and otherwise
  tunnels exactly as often as the documented rule gives in the reference.

Rounding: both sides evaluate float64 expressions for n steps; each step adds a few ulps of the
quantities in play (positions up to the lane's length scale, speeds times the elapsed time), so
they differ by less than :func:`rounding_tol` = 64 n ε × scale, which is still ~1e-9 m or less,
millions of times below every physical effect checked.
"""

from __future__ import annotations

import json
import math
import subprocess
from dataclasses import replace

import pytest

from validation.collisions import reference as ref
from validation.common import pantin

EPS = 2.0**-52
PROJECTION, TOI, DISCRETE, SWEPT = 1, 2, 3, 4


def run(p: ref.Params, steps: int) -> dict:
    """``pantin collisions --steps N`` with every parameter of p; the JSON it prints."""
    cmd = [str(pantin.pantin_cli()), "collisions", *p.cli_args(), "--steps", str(steps)]
    out = subprocess.run(cmd, capture_output=True, text=True)
    assert out.returncode == 0, f"{' '.join(cmd)}: {out.stderr}"
    got = json.loads(out.stdout)
    assert len(got["state"]) == ref.STATE_LEN
    assert got["broken"] == [None] * 5, got["broken"]
    return got


def pos(got: dict, lane: int) -> list[float]:
    return got["state"][3 * lane : 3 * lane + 3]


def vel(got: dict, lane: int) -> list[float]:
    return got["state"][15 + 3 * lane : 18 + 3 * lane]


def rounding_tol(steps: int, scale: float) -> float:
    """64 n ε × scale: the float64 rounding two evaluations of n steps can accumulate."""
    return 64 * max(steps, 1) * EPS * scale


def arcs_to_check(p: ref.Params, longest: int = 6) -> int:
    """The bounces whose following arc lasts at least 40 steps (enough to sample it)."""
    u, k = math.sqrt(2 * p.g * p.h0), 0
    while k < longest and 2 * (u * p.r) / p.g >= 40 * p.dt:
        u *= p.r
        k += 1
    return k


def sample_steps(p: ref.Params, k: int) -> int:
    """A step three quarters into the arc after impact k: past its apex, before impact k+1."""
    tk = ref.impact_times(p, k)[-1]
    u = p.r**k * math.sqrt(2 * p.g * p.h0)
    return round((tk + 0.75 * 2 * u / p.g) / p.dt)


# --- the reference alone --------------------------------------------------------------------


@pytest.mark.parametrize("r", [0.5, 0.8, 0.95, 1.0])
def test_projection_bounds_hold_for_the_documented_integrator(r):
    """The derivation of projection_apex_bounds, checked on the lane's documented update."""
    p = ref.Params(r=r)
    n = arcs_to_check(p)
    apexes, _ = ref.projection_drop(p, sample_steps(p, n) + 200)
    assert len(apexes) >= n + 1
    for h, h_next in zip(apexes[:n], apexes[1 : n + 1], strict=True):
        lo, hi = ref.projection_apex_bounds(p, h)
        assert lo < h_next <= hi, (h, h_next, lo, hi)
        assert hi - lo < 0.03 * h  # the bound is tight enough to mean something


@pytest.mark.parametrize("r", [0.5, 0.8, 0.95])
def test_sample_points_fall_inside_their_arcs_for_both_ground_lanes(r):
    """The CLI test below samples each arc three quarters in; the projection lane's arcs are a
    little lower and shorter than the exact ones, and must still be inside arc k there."""
    p = ref.Params(r=r)
    for k in range(1, arcs_to_check(p) + 1):
        n = sample_steps(p, k)
        assert ref.bouncing_ball(p, n * p.dt)[2] == k
        assert ref.projection_drop(p, n)[1] == k


def test_the_bouncing_ball_is_continuous_at_its_impacts():
    p = ref.Params(h0=1.7, r=0.7)
    for k, tk in enumerate(ref.impact_times(p, 4), start=1):
        y0, v0, n0 = ref.bouncing_ball(p, tk * (1 - 1e-12))
        y1, v1, n1 = ref.bouncing_ball(p, tk * (1 + 1e-12))
        assert (n0, n1) == (k - 1, k)
        assert abs(y0) < 1e-9 and abs(y1) < 1e-9
        assert v1 == pytest.approx(-p.r * v0, rel=1e-9)


# --- against the native CLI -----------------------------------------------------------------


@pytest.mark.parametrize("r", [0.5, 0.8, 0.95])
def test_rebound_heights_are_r_squared(r, report):
    p = ref.Params(r=r)
    n_arcs = arcs_to_check(p)
    assert n_arcs >= 2
    want = ref.apex_heights(p, n_arcs)
    h_prev = p.h0
    worst_toi = worst_proj = 0.0
    for k in range(1, n_arcs + 1):
        steps = sample_steps(p, k)
        got = run(p, steps)
        assert got["contacts"][TOI] == k
        assert got["contacts"][PROJECTION] == k
        # time of impact: r^(2k) h0, sampled at most g dt²/8 below the apex
        h_toi = got["max_rebound"][TOI]
        tol = rounding_tol(steps, p.h0)
        assert want[k - 1] - ref.apex_sampling_error(p) - tol <= h_toi <= want[k - 1] + tol, (k, h_toi, want[k - 1])
        worst_toi = max(worst_toi, abs(h_toi / want[k - 1] - 1))
        # projection: inside the bounds derived from its integrator, arc after arc
        h = got["max_rebound"][PROJECTION]
        lo, hi = ref.projection_apex_bounds(p, h_prev)
        assert lo - tol < h <= hi + tol, f"arc {k}: rebound {h}, bounds ({lo}, {hi}) from {h_prev}"
        assert got["last_rebound"][PROJECTION] == h_prev  # the arc before, as it ended
        worst_proj = max(worst_proj, abs(h / (r * r * h_prev) - 1))
        h_prev = h
        # the dropped particles move only along y
        assert pos(got, PROJECTION)[0::2] == [0.0, 0.0] and pos(got, TOI)[0::2] == [1.5, 0.0]
    report(
        f"collisions r = {r}: {n_arcs} rebounds, time of impact max |H/(r^2k h0) − 1| {worst_toi:.1e}, "
        f"projection max |H'/(r² H) − 1| {worst_proj:.1e}"
    )


def test_time_of_impact_lane_hits_the_ground_at_the_analytic_times():
    """Just before and just after each of the first impacts the lane's state is the analytic
    bouncing ball's, and its contact count says the impact fell in that step."""
    p = ref.Params(h0=1.7, r=0.7)
    for k, tk in enumerate(ref.impact_times(p, 4), start=1):
        frac = tk / p.dt - math.floor(tk / p.dt)
        assert 1e-6 < frac < 1 - 1e-6, "the impact falls on a step end: the scene is degenerate"
        for steps, impacts in ((math.floor(tk / p.dt), k - 1), (math.floor(tk / p.dt) + 1, k)):
            got = run(p, steps)
            y, v, n = ref.bouncing_ball(p, steps * p.dt)
            assert n == impacts
            assert got["contacts"][TOI] == impacts
            speed = math.sqrt(2 * p.g * p.h0)
            tol = rounding_tol(steps, p.h0 + speed * steps * p.dt)
            assert abs(pos(got, TOI)[1] - y) <= tol, (steps, pos(got, TOI)[1], y)
            assert abs(vel(got, TOI)[1] - v) <= tol, (steps, vel(got, TOI)[1], v)


#: (u m/s, wall_w m, dt s, wall_x m): u dt from 0.04 to 5 m, against slabs of 1–50 mm; the
#: faces are placed so that no step end comes within 0.5 mm of one (checked below)
WALLS = [
    (10.0, 0.05, 1 / 240, 1.0),
    (27.3, 0.05, 1 / 240, 1.0137),
    (120.0, 0.001, 1 / 240, 0.6137),
    (300.0, 0.05, 1 / 60, 0.77),
]
#: the defaults: u dt = 0.125 m, a 50 mm slab at x = 1
DEFAULT_WALL = (30.0, 0.05, 1 / 240, 1.0)


@pytest.mark.parametrize("u, w, dt, xw", [*WALLS, DEFAULT_WALL])
def test_the_swept_lane_never_tunnels_and_moves_as_analysed(u, w, dt, xw, report):
    p = replace(ref.Params(), wall_u=u, wall_w=w, dt=dt, wall_x=xw)
    steps = 1500
    got = run(p, steps)
    assert got["tunnel_count_swept"] == 0
    x, vx = ref.swept_wall(p, steps * dt)
    length = xw - ref.LEFT_LAUNCHER_X
    tol = rounding_tol(steps, length + u * steps * dt)
    assert ref.LEFT_LAUNCHER_X <= pos(got, SWEPT)[0] <= xw
    assert abs(pos(got, SWEPT)[0] - x) <= tol, (pos(got, SWEPT)[0], x, tol)
    assert vel(got, SWEPT)[0] == pytest.approx(vx, rel=1e-12)
    assert pos(got, SWEPT)[1:] == [1.0, 3.0]
    report(f"collisions swept wall u dt = {u * dt:.3g} m vs w = {w:g} m: 0 tunnels in {steps} steps")


@pytest.mark.parametrize("u, w, dt, xw", WALLS)
def test_the_discrete_lane_tunnels_only_when_a_step_jumps_the_slab(u, w, dt, xw, report):
    p = replace(ref.Params(), wall_u=u, wall_w=w, dt=dt, wall_x=xw)
    steps = 1500
    got = run(p, steps)
    tunnels = got["tunnel_count_discrete"]
    if u * dt < w:
        # a step cannot go from x ≤ wall_x to x ≥ wall_x + w: every pass is caught
        assert tunnels == 0
        assert pos(got, DISCRETE)[0] <= xw
        report(f"collisions discrete wall u dt = {u * dt:.3g} m < w = {w:g} m: 0 tunnels")
        return
    want = ref.discrete_wall(p, steps)
    # no step end near a face, so rounding cannot put it on another side than the reference's
    assert want.margin > 1e-6, f"a step ends {want.margin:.1e} m from a face: the scene is degenerate"
    assert want.tunnels > 0  # the scene does tunnel
    assert tunnels == want.tunnels
    tol = rounding_tol(steps, xw - ref.LEFT_LAUNCHER_X + u * steps * dt)
    assert abs(pos(got, DISCRETE)[0] - want.x) <= tol, (pos(got, DISCRETE)[0], want.x)
    assert vel(got, DISCRETE)[0] == pytest.approx(want.vx, rel=1e-12)
    report(
        f"collisions discrete wall u dt = {u * dt:.3g} m vs w = {w:g} m: {tunnels} tunnels, "
        f"{want.catches} catches in {steps} steps (= reference)"
    )


def test_the_default_scene_tunnels_twice_then_is_caught_on_every_pass():
    """As documented in core-rs/src/collisions/mod.rs: 5 m legs at 30 and 24 m/s are 40 and 50
    steps exactly, so the phase repeats; the 0.125 m steps from x = −3 land on the face x = 1
    itself (not inside: contact tests are strict), tunnel twice, and are caught ever after. The
    reference stepped by the same rules agrees."""
    steps = 3000
    got = run(ref.Params(), steps)
    want = ref.discrete_wall(ref.Params(), steps)
    assert want.tunnels == 2 and want.catches > 20
    assert got["tunnel_count_discrete"] == 2
    assert got["tunnel_count_swept"] == 0
