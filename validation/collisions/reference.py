"""Independent reference of the collisions chapter's scene, in pure Python (float64), written
from the physics and from the scene as documented (core-rs/src/collisions/mod.rs, the doc
comments of its lab, ``pantin collisions --help``), not from the Rust code.

The scene (five lanes, one point particle each; gravity g along −y, ground y = 0):

- lane 1, projection: symplectic Euler (v −= g dt; y += v dt), then if y < 0: y ← 0 and, when
  approaching, v ← −r v. Its sampled rebound heights are not r² h exactly: the bound below
  (:func:`projection_apex_bounds`) is derived from the integrator's invariant;
- lane 2, time of impact: exact ballistic flight with every impact at its exact time, so the
  trajectory is the analytic bouncing ball (:func:`bouncing_ball`): impact k at
  t_k = t_1 (1 + 2 r + … + 2 r^(k−1)), t_1 = √(2 h0/g), leaving at u_k = r^k √(2 g h0), apex
  r^(2k) h0;
- lanes 3 and 4: a particle flying along x at u, no gravity, between launcher planes at x = −4
  and x = wall_x + wall_w + 3 that send it back at u, against a slab [wall_x, wall_x + wall_w]
  that reflects it with r. Lane 4 detects the slab swept (segment against faces, exact time of
  impact), so it never tunnels and its motion is analytic (:func:`swept_wall`); lane 3 tests
  only the end-of-step position (:func:`discrete_wall`) and tunnels when a step jumps over the
  slab, which needs u dt > wall_w.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

#: x (m) of the left launcher plane and the start x (m) of the wall lanes.
LEFT_LAUNCHER_X = -4.0
WALL_START_X = -3.0
#: distance (m) from the slab's right face to the right launcher plane
RIGHT_LAUNCHER_GAP = 3.0
#: state layout of ``pantin collisions``: p (15), v (15), E (5), t, two tunnel counts
STATE_LEN = 38


@dataclass(frozen=True)
class Params:
    """The parameters of ``pantin collisions`` (SI units), defaults as documented."""

    g: float = 9.81
    dt: float = 1 / 240
    r: float = 0.8
    k_pen: float = 1e4
    c_pen: float = 0.0
    friction: float = 0.0
    h0: float = 2.0
    mass: float = 1.0
    radius: float = 0.1
    wall_x: float = 1.0
    wall_w: float = 0.05
    wall_u: float = 30.0

    def cli_args(self) -> list[str]:
        """``--name value`` pairs for the CLI (repr round-trips every float64)."""
        return [a for k, v in asdict(self).items() for a in (f"--{k.replace('_', '-')}", repr(float(v)))]

    @property
    def right_launcher_x(self) -> float:
        return self.wall_x + self.wall_w + RIGHT_LAUNCHER_GAP


# --- lane 2: the exact bouncing ball -------------------------------------------------------


def impact_times(p: Params, n: int) -> list[float]:
    """The first n impact times (s) of a ball dropped from rest at h0 with restitution r."""
    t1 = math.sqrt(2 * p.h0 / p.g)
    out, t, u = [t1], t1, math.sqrt(2 * p.g * p.h0)
    for _ in range(n - 1):
        u *= p.r  # leaves impact k at r times the speed it arrived with
        t += 2 * u / p.g  # a symmetric arc up and down
        out.append(t)
    return out


def bouncing_ball(p: Params, t: float) -> tuple[float, float, int]:
    """(y, v, impacts so far) of the exact bouncing ball at time t (before it comes to rest)."""
    u0 = math.sqrt(2 * p.g * p.h0)
    t1 = math.sqrt(2 * p.h0 / p.g)
    if t < t1:
        return p.h0 - 0.5 * p.g * t * t, -p.g * t, 0
    tk, u, k = t1, p.r * u0, 1
    while u > 0 and t >= tk + 2 * u / p.g:
        tk += 2 * u / p.g
        u *= p.r
        k += 1
    s = t - tk
    return u * s - 0.5 * p.g * s * s, u - p.g * s, k


def apex_heights(p: Params, n: int) -> list[float]:
    """Apex (m) of the arcs after impacts 1..n: r^(2k) h0 (energy ½ m u² scales by r²)."""
    return [p.h0 * p.r ** (2 * k) for k in range(1, n + 1)]


def apex_sampling_error(p: Params) -> float:
    """How far below the true apex the highest sampled point of an exact arc can be: the
    nearest step end is at most dt/2 from the apex, where y = H − ½ g τ², so g dt²/8."""
    return p.g * p.dt**2 / 8


# --- lane 1: symplectic Euler with projection ----------------------------------------------


def projection_apex_bounds(p: Params, h: float) -> tuple[float, float]:
    """Bounds (lo, hi) on the next sampled rebound height of the projection lane after an arc
    whose highest sampled point was h (m).

    Symplectic Euler (v' = v − g dt, y' = y + v' dt) conserves M = ½ v² + g y − ½ g dt v
    exactly in free flight. Along an arc, g y_n = M + f(v_n) with f(v) = −½ v (v − g dt); the
    sampled v_n go down by g dt, so one lies in [0, g dt) where 0 ≤ f ≤ g² dt²/8: the highest
    sampled point is H ∈ [M/g, M/g + g dt²/8].

    The step that ends below ground starts at y ≥ 0 and moves by −V dt, so it ends at
    y ∈ [−V dt, 0): from M = ½ V² + g y + ½ g dt V, ½ V² ∈ (M − ½ g dt V, M + ½ g dt V].
    Projection puts y = 0, v = r V: M' = ½ r² V² − ½ g dt r V, hence
    M' − r² M ∈ (−½ g dt V r (1 + r), −½ g dt V r (1 − r)], and with the sampling of both
    apexes

        r² h − ½ dt V r (1 + r) − r² g dt²/8  <  H'  ≤  r² h − ½ dt V r (1 − r) + g dt²/8,

    with V within [√(2 g h) − g dt, √(2 g h) + g dt] (the roots of the bounds on ½ V² above,
    with g h − g² dt²/8 ≤ M ≤ g h; the lower end holds while √(2 g h) ≥ g dt/2, true for every
    arc long enough to be sampled). The lane always loses a little more than 1 − r² of the
    energy.
    """
    g, dt, r = p.g, p.dt, p.r
    v_hi = math.sqrt(2 * g * h) + g * dt
    v_lo = max(0.0, math.sqrt(2 * g * h) - g * dt)
    samp = apex_sampling_error(p)
    return r * r * h - 0.5 * dt * v_hi * r * (1 + r) - r * r * samp, r * r * h - 0.5 * dt * v_lo * r * (1 - r) + samp


def projection_drop(p: Params, steps: int) -> tuple[list[float], int]:
    """Sampled rebound heights (the drop height first) and the number of projecting steps
    after ``steps`` steps of the projection lane, stepped as documented. Used to check that
    :func:`projection_apex_bounds` holds for the integrator it is derived for."""
    y, v = p.h0, 0.0
    apexes, arc, contacts = [], p.h0, 0
    for _ in range(steps):
        v -= p.g * p.dt
        y += v * p.dt
        if y < 0:
            y = 0.0
            if v < 0:
                v = -p.r * v
            contacts += 1
            apexes.append(arc)
            arc = 0.0
        arc = max(arc, y)
    return apexes, contacts


# --- lanes 3 and 4: the thin wall ----------------------------------------------------------


def swept_wall(p: Params, t: float) -> tuple[float, float]:
    """(x, v_x) of the swept lane at time t: a piecewise-linear motion with exact events. From
    x = −3 at +u it reaches the slab's left face at t1 = (wall_x + 3)/u, goes back at r u to the
    launcher at −4, and comes back at u: period L/(r u) + L/u with L = wall_x + 4."""
    u, r, xw = p.wall_u, p.r, p.wall_x
    t1 = (xw - WALL_START_X) / u
    if t < t1:
        return WALL_START_X + u * t, u
    if r == 0:
        return xw, 0.0
    length = xw - LEFT_LAUNCHER_X
    back, forth = length / (r * u), length / u
    s = math.fmod(t - t1, back + forth)
    if s < back:
        return xw - r * u * s, -r * u
    return LEFT_LAUNCHER_X + u * (s - back), u


@dataclass
class WallRun:
    """What :func:`discrete_wall` found."""

    x: float
    vx: float
    tunnels: int
    catches: int
    #: smallest distance (m) of an end-of-step position to a slab face: well above rounding,
    #: the CLI and this reference put every step end on the same side of each face (the
    #: launchers act at the exact crossing time, so where they fall between steps is smooth)
    margin: float


def discrete_wall(p: Params, steps: int) -> WallRun:
    """The discrete lane over ``steps`` steps, from the documented rules: the particle flies
    straight; the launcher planes act at the exact time it crosses them (v_x ← ±u); only the
    end-of-step position is tested against the slab, and one strictly inside is pushed out to
    the face it came from, its depth d mirrored (x ← face ∓ r d) and v_x ← −r v_x. A step that
    starts on one side of the slab and ends on the other has tunnelled."""
    xw, xe = p.wall_x, p.wall_x + p.wall_w
    xl, xr = LEFT_LAUNCHER_X, p.right_launcher_x
    x, vx = WALL_START_X, p.wall_u
    tunnels = catches = 0
    margin = math.inf

    def side(x: float) -> int:  # −1 left (x ≤ wall_x), 0 inside, +1 right (x ≥ wall_x + wall_w)
        return -1 if x <= xw else (1 if x >= xe else 0)

    for _ in range(steps):
        start = side(x)
        # straight flight over dt, folded back at the launchers at their exact crossing times
        t_left = p.dt
        while t_left > 0:
            end = x + vx * t_left
            if vx < 0 and end < xl:
                t_left -= (xl - x) / vx
                x, vx = xl, p.wall_u
            elif vx > 0 and end > xr:
                t_left -= (xr - x) / vx
                x, vx = xr, -p.wall_u
            else:
                x, t_left = end, 0.0
        margin = min(margin, abs(x - xw), abs(x - xe))
        if side(x) == 0:
            catches += 1
            face = xw if start < 0 else xe
            x = face - p.r * (x - face)
            vx = -p.r * vx
        if start * side(x) < 0:
            tunnels += 1
    return WallRun(x, vx, tunnels, catches, margin)
