"""The balance indicators of ``pantin balance run`` recomputed with numpy from the run's own
bodies and contacts, in standing, pushed and one-foot states (see ``__init__``)."""

from __future__ import annotations

import functools
import json
import subprocess

import numpy as np
import pytest

from validation.common import pantin

#: the core and this check do the same arithmetic in another order
TIGHT = 1e-12
#: the indicators are taken at the last control step; the bodies at the last step (a few
#: simulation steps later, at most 10 of 0.2 ms at the quiet stance's speeds)
CONTROL_LAG = 1e-3

RUNS = {
    "standing (ankle)": ["--seconds", "1"],
    "standing (none)": ["--controller", "none", "--seconds", "1"],
    "pushed forward, hip": ["--controller", "hip", "--seconds", "0.8", "--push", "0.5:60,0,0:0.2:chest"],
    "pushed sideways": ["--seconds", "0.75", "--push", "0.5:0,0,50:0.2:pelvis"],
    "one foot": ["--seconds", "5", "--one-foot", "0.2"],
}


@functools.cache
def run(name: str) -> dict:
    cmd = [str(pantin.pantin_cli()), "balance", "run", *RUNS[name]]
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        pytest.fail(f"{' '.join(cmd)} failed ({out.returncode}): {out.stderr.strip()}", pytrace=False)
    return json.loads(out.stdout)


def hull(points: np.ndarray) -> np.ndarray:
    """The convex hull of 2D points, counter-clockwise, collinear points dropped (monotone chain)."""
    pts = sorted({(float(x), float(z)) for x, z in points})
    if len(pts) <= 2:
        return np.array(pts)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def signed_distance(poly: np.ndarray, p: np.ndarray) -> float:
    """Distance from p to the boundary of the convex polygon, positive inside."""
    a = poly
    b = np.roll(poly, -1, axis=0)
    ab = b - a
    t = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.einsum("ij,ij->i", ab, ab), 0.0, 1.0)
    d = np.min(np.linalg.norm(a + t[:, None] * ab - p, axis=1))
    # inside a counter-clockwise polygon: left of every edge
    left = ab[:, 0] * (p[1] - a[:, 1]) - ab[:, 1] * (p[0] - a[:, 0])
    return float(d if np.all(left >= 0) else -d)


def same_polygon(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal as sets of vertices (either may start anywhere)."""
    if a.shape != b.shape:
        return False
    key = lambda v: sorted(map(tuple, np.round(v, 12)))  # noqa: E731
    return key(a) == key(b)


@pytest.mark.parametrize("name", list(RUNS))
def test_the_centre_of_mass_is_the_mass_weighted_mean_of_the_bodies(name, report):
    r = run(name)
    m = np.array([b["mass"] for b in r["bodies"]])
    c = np.array([b["com"] for b in r["bodies"]])
    com = (m[:, None] * c).sum(axis=0) / m.sum()
    assert m.sum() == pytest.approx(r["mass"], rel=TIGHT)
    assert np.allclose(com, r["bodies_com"], atol=TIGHT, rtol=0), (com, r["bodies_com"])
    lag = float(np.max(np.abs(np.array(r["com"]) - com)))
    assert lag < CONTROL_LAG, f"{name}: the indicators' COM is {lag} m from the bodies'"
    err = np.max(np.abs(com - r["bodies_com"]))
    report(f"balance {name}: COM from {len(m)} bodies ({m.sum():.2f} kg) = core to {err:.1e} m")


@pytest.mark.parametrize("name", list(RUNS))
def test_the_polygon_is_the_hull_of_the_contacts_and_holds_the_centre_of_pressure(name, report):
    r = run(name)
    contacts = np.array(r["contacts"], dtype=float)
    assert len(contacts) >= 3, f"{name}: {len(contacts)} contact points"
    pts, f = contacts[:, :2], contacts[:, 2]
    assert np.all(f > 0)
    poly = np.array(r["polygon"], dtype=float)
    assert same_polygon(hull(pts), poly), (hull(pts), poly)
    cop = (f[:, None] * pts).sum(axis=0) / f.sum()
    assert np.allclose(cop, r["centre_of_pressure"], atol=TIGHT, rtol=0)
    # the feet only push: the centre of pressure is a convex combination of the contacts
    assert signed_distance(poly, cop) >= -TIGHT
    inside = signed_distance(poly, cop) * 100
    report(f"balance {name}: {len(pts)} contacts, polygon of {len(poly)}, COP {inside:.2f} cm inside")


@pytest.mark.parametrize("name", list(RUNS))
def test_the_capture_point_and_the_margins(name, report):
    r = run(name)
    com = np.array(r["com"])
    v = np.array(r["com_velocity"])
    omega = np.sqrt(r["gravity"] / com[1])
    assert r["omega"] == pytest.approx(omega, rel=TIGHT)
    capture = com[[0, 2]] + v[[0, 2]] / omega
    assert np.allclose(capture, r["capture_point"], atol=TIGHT, rtol=0)
    poly = np.array(r["polygon"], dtype=float)
    m_com = signed_distance(poly, com[[0, 2]])
    m_cap = signed_distance(poly, capture)
    assert r["margin_com"] == pytest.approx(m_com, abs=1e-12)
    assert r["margin_capture"] == pytest.approx(m_cap, abs=1e-12)
    report(f"balance {name}: margins COM {m_com * 100:.2f} cm, capture point {m_cap * 100:.2f} cm")


def test_one_foot_stands_on_one_sole_and_a_push_moves_the_capture_point_ahead():
    one = run("one foot")
    xs = np.array(one["polygon"], dtype=float)
    # one sole: 0.23 m long and 0.09 m wide at most
    assert np.ptp(xs[:, 1]) < 0.1, one["polygon"]
    assert one["state"] == "single_support", one["state"]
    pushed = run("pushed forward, hip")
    # 0.1 s after a forward push ends the body still moves forward: the capture point leads
    assert pushed["capture_point"][0] > pushed["com"][0]
