"""Shallow water (chapter ``shallow_water``): scenario files, the OpenCL runner and the numpy
reference.

The kernels are ``web/src/demos/shallow_water/{water,stats}.wgsl``; their hand ports to OpenCL
C are ``kernels-cl/shallow_water/{water,stats}.cl``. :func:`step_numpy` is the vectorised numpy
version of one step: the same float32 expressions in the same order, so the three agree to
rounding (see README "Scenario files" for the format read here, by ``pantin water`` and by the
browser).

Fields, all float32 (``ny`` rows):
  ``eta`` (ny, nx) depth η (m) · ``g`` (ny, nx) ground (m) ·
  ``v1`` (ny, nx+1) x velocity on x-faces (m/s) · ``v2`` (ny+1, nx) y velocity on y-faces (m/s).
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from ..common import cl as vcl

#: The kernels' interface (web/src/demos/shallow_water/kernels.json), shared with the page and
#: the native runner: the fields of the uniform ``Params``, each file's bindings, constants and
#: entry points, the passes of each scheme and the bytes they move per cell.
KERNELS = vcl.kernel_interface("shallow_water")
_WATER, _STATS = KERNELS["modules"]["water"], KERNELS["modules"]["stats"]
#: Scheme codes (``Params.scheme``), indexed by code.
SCHEMES = tuple(s["name"] for s in KERNELS["schemes"])
#: Old scheme names still accepted by :func:`scheme_code` (old → current): "course" was the
#: slides' scheme until it was renamed (it read as "coarse"); "conservative" was the volume
#: scheme's until the momentum scheme came (it conserves the volume, not the momentum).
SCHEME_ALIASES = {old: s["name"] for s in KERNELS["schemes"] for old in s["old_names"]}
#: Boundary codes (``Params.boundary``): reflecting walls (default) or open (absorbing).
BOUNDARIES = ("walls", "open")
#: Format tag of a scenario file.
FORMAT = "pantin.water/1"
#: Dry threshold of the volume scheme (``DRY`` in water.wgsl), m.
DRY = np.float32(1e-4)
#: Dry threshold of the momentum scheme (``DRY_MOMENTUM`` in water.wgsl), m.
DRY_MOMENTUM = np.float32(1e-6)
#: Names of the 8 values of the ``stats`` buffer (stats.wgsl).
STATS = tuple(v["name"] for v in KERNELS["stats"]["values"])

#: The WGSL uniform ``Params`` (64 bytes), its fields as kernels.json declares them.
PARAMS_DTYPE = vcl.struct_dtype(KERNELS["params"]["fields"])
assert PARAMS_DTYPE.itemsize == KERNELS["params"]["bytes"]


def pack_params(values: dict) -> np.ndarray:
    """The uniform block from name → value (every field of kernels.json, nothing else)."""
    return vcl.pack_struct(KERNELS["params"]["fields"], values)


def bytes_per_cell_step(scheme: int, auto_dt: bool = False) -> int:
    """Bytes moved per cell per step, counted from the kernels: the ``bytes_per_cell`` of the
    scheme's passes (and of the auto dt passes) in kernels.json."""
    per = {e["name"]: e["bytes_per_cell"] for m in (_WATER, _STATS) for e in m["entries"]}
    passes = KERNELS["schemes"][scheme]["passes"] + (KERNELS["auto_dt"]["passes"] if auto_dt else [])
    return sum(per[e] for e in passes)


class ScenarioError(ValueError):
    """A malformed scenario file; the message names the field that is wrong."""


@dataclass
class Scenario:
    """A shallow-water run: grid, parameters, initial fields and checkpoints."""

    nx: int
    ny: int
    dx: float
    dt: float
    scheme: int = 0
    boundary: int = 0
    gravity: float = 9.81
    damping: float = 0.0
    auto_dt: bool = False
    cfl: float = 0.5
    steps: int = 1
    checkpoints: list[int] = field(default_factory=list)
    eta: np.ndarray | None = None
    g: np.ndarray | None = None
    v1: np.ndarray | None = None
    v2: np.ndarray | None = None
    name: str = "scenario"

    def params(self, **over) -> np.ndarray:
        """The 64 bytes of the uniform as a one-element structured array (``over``: other values
        by field name)."""
        values = {
            "nx": self.nx,
            "ny": self.ny,
            "scheme": self.scheme,
            "auto_dt": int(self.auto_dt),
            "dx": self.dx,
            "dt": self.dt,
            "a": self.gravity,
            "damping": self.damping,
            "cfl": self.cfl,
            "level": 0.0,
            "brush_mode": 0,
            "boundary": self.boundary,
            "brush_x": 0.0,
            "brush_y": 0.0,
            "brush_r": 0.0,
            "brush_amount": 0.0,
        }
        unknown = set(over) - set(values)
        if unknown:
            raise ValueError(f"Params has no field {sorted(unknown)}")
        return pack_params(values | over)

    def fields(self) -> dict[str, np.ndarray]:
        return {"eta": self.eta, "g": self.g, "v1": self.v1, "v2": self.v2}

    def with_scheme(self, scheme: str | int) -> Scenario:
        return replace(self, scheme=scheme_code(scheme))


def scheme_code(s: str | int) -> int:
    if isinstance(s, (int, np.integer)) and 0 <= int(s) < len(SCHEMES):
        return int(s)
    s = SCHEME_ALIASES.get(s, s) if isinstance(s, str) else s
    if s in SCHEMES:
        return SCHEMES.index(s)
    raise ScenarioError(f"scheme: {s!r} is not one of {', '.join(SCHEMES)}")


def field_shapes(nx: int, ny: int) -> dict[str, tuple[int, int]]:
    """Expected array shape of each field (rows = y)."""
    return {"eta": (ny, nx), "g": (ny, nx), "v1": (ny, nx + 1), "v2": (ny + 1, nx)}


def check_fields(nx: int, ny: int, fields: dict, where: str = "fields") -> dict[str, np.ndarray]:
    """float32 copies of the fields; zeros for missing g, v1, v2; ScenarioError naming the field."""
    out = {}
    for name, shape in field_shapes(nx, ny).items():
        a = fields.get(name)
        if a is None:
            if name == "eta":
                raise ScenarioError(f"{where}.eta: missing (the depth field is required)")
            out[name] = np.zeros(shape, np.float32)
            continue
        a = np.asarray(a)
        if a.shape != shape and a.size == shape[0] * shape[1] and a.ndim == 1:
            a = a.reshape(shape)
        if a.shape != shape:
            raise ScenarioError(f"{where}.{name}: shape {a.shape}, expected {shape} for nx={nx}, ny={ny}")
        if not np.issubdtype(a.dtype, np.floating):
            raise ScenarioError(f"{where}.{name}: dtype {a.dtype}, expected float32 (or float64)")
        a = a.astype(np.float32)
        if not np.all(np.isfinite(a)):
            k = np.argwhere(~np.isfinite(a))[0]
            raise ScenarioError(f"{where}.{name}: non-finite value {a[tuple(k)]} at row {k[0]}, column {k[1]}")
        if name == "eta" and np.any(a < 0):
            k = np.argwhere(a < 0)[0]
            raise ScenarioError(f"{where}.eta: negative depth {a[tuple(k)]} at row {k[0]}, column {k[1]}")
        out[name] = np.ascontiguousarray(a)
    return out


def _number(d: dict, key: str, default=None, *, positive=False, integer=False, lo=None):
    if key not in d:
        if default is None:
            raise ScenarioError(f"{key}: missing")
        return default
    v = d[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise ScenarioError(f"{key}: {v!r} is not a finite number")
    if integer and int(v) != v:
        raise ScenarioError(f"{key}: {v!r} is not an integer")
    # the kernels take it as a float32 (as the Rust reader does): 1e308 is not finite there
    if not integer and abs(v) > float(np.finfo(np.float32).max):
        raise ScenarioError(f"{key}: {v!r} is beyond the range of the float32 fields (±3.4e38)")
    if positive and not (np.float32(v) > 0 if not integer else v > 0):
        raise ScenarioError(f"{key}: {v!r} must be > 0")
    if lo is not None and v < lo:
        raise ScenarioError(f"{key}: {v!r} must be ≥ {lo}")
    return int(v) if integer else float(v)


def load_scenario(path: str | Path) -> Scenario:
    """Reads a scenario JSON file and its .npy fields (paths relative to the JSON file)."""
    path = Path(path)
    try:
        d = json.loads(path.read_text(encoding="utf-8"))
    except OSError as e:
        raise ScenarioError(f"{path}: cannot read ({e})") from e
    except json.JSONDecodeError as e:
        raise ScenarioError(f"{path}: not JSON ({e})") from e
    try:
        return parse_scenario(d, path.parent, path.stem)
    except ScenarioError as e:
        raise ScenarioError(f"{path}: {e}") from None


def parse_scenario(d: dict, base: Path, name: str = "scenario") -> Scenario:
    if not isinstance(d, dict):
        raise ScenarioError("the top level must be a JSON object")
    if d.get("format") != FORMAT:
        raise ScenarioError(f"format: {d.get('format')!r}, expected {FORMAT!r}")
    nx = _number(d, "nx", integer=True, lo=2)
    ny = _number(d, "ny", integer=True, lo=2)
    dx = _number(d, "dx", positive=True)
    dt = _number(d, "dt", positive=True)
    steps = _number(d, "steps", 1, integer=True, lo=0)
    cps = d.get("checkpoints", [steps])
    if not isinstance(cps, list) or not all(isinstance(c, int) and not isinstance(c, bool) and c >= 0 for c in cps):
        raise ScenarioError(f"checkpoints: {cps!r} must be a list of step counts ≥ 0")
    auto = d.get("auto_dt", False)
    if not isinstance(auto, bool):
        raise ScenarioError(f"auto_dt: {auto!r} must be true or false")
    boundary = d.get("boundary", "walls")
    if boundary not in BOUNDARIES:
        raise ScenarioError(f'boundary: {boundary!r} must be "walls" or "open"')
    files = d.get("fields")
    if not isinstance(files, dict):
        raise ScenarioError("fields: missing or not an object of name → .npy file")
    unknown = set(files) - set(field_shapes(nx, ny))
    if unknown:
        raise ScenarioError(f"fields.{sorted(unknown)[0]}: unknown field (eta, g, v1, v2)")
    arrays = {}
    for k, f in files.items():
        if not isinstance(f, str):
            raise ScenarioError(f"fields.{k}: {f!r} is not a file name")
        try:
            arrays[k] = np.load(base / f, allow_pickle=False)
        # a damaged header makes numpy raise what its header parser raises (ValueError,
        # SyntaxError, tokenize.TokenError, EOFError...): every one is a file it cannot read
        except Exception as e:  # noqa: BLE001
            raise ScenarioError(f"fields.{k}: cannot read {f} ({type(e).__name__}: {e})") from e
    fl = check_fields(nx, ny, arrays)
    return Scenario(
        nx=nx,
        ny=ny,
        dx=dx,
        dt=dt,
        scheme=scheme_code(d.get("scheme", "slides")),
        boundary=BOUNDARIES.index(boundary),
        gravity=_number(d, "gravity", 9.81, positive=True),
        damping=_number(d, "damping", 0.0, lo=0.0),
        auto_dt=auto,
        cfl=_number(d, "cfl", 0.5, positive=True),
        steps=steps,
        checkpoints=sorted(set(cps)),
        name=name,
        **fl,
    )


def save_scenario(path: str | Path, s: Scenario) -> None:
    """Writes s as JSON + <stem>_<field>.npy beside it."""
    path = Path(path)
    files = {}
    for k, a in s.fields().items():
        if a is None:
            continue
        files[k] = f"{path.stem}_{k}.npy"
        np.save(path.parent / files[k], np.asarray(a, np.float32))
    d = {
        "format": FORMAT,
        "nx": s.nx,
        "ny": s.ny,
        "dx": s.dx,
        "dt": s.dt,
        "scheme": SCHEMES[s.scheme],
        "boundary": BOUNDARIES[s.boundary],
        "gravity": s.gravity,
        "damping": s.damping,
        "auto_dt": s.auto_dt,
        "cfl": s.cfl,
        "steps": s.steps,
        "checkpoints": s.checkpoints or [s.steps],
        "fields": files,
    }
    path.write_text(json.dumps(d, indent=2) + "\n", encoding="utf-8")


# --- numpy reference --------------------------------------------------------------------

F = np.float32


def _cell_of(u, m):
    uc = np.clip(u, F(0), F(m - 1))
    i0 = np.minimum(np.floor(uc), F(m - 2))
    return i0, uc - i0


def _lerp(a, b, f):
    return (F(1) - f) * a + f * b


def _sample(q, u, v):
    """Bilinear sample of q (rows = y) at sample coordinates (u, v), clamped."""
    h, w = q.shape
    i0, fx = _cell_of(u, w)
    j0, fy = _cell_of(v, h)
    i, j = i0.astype(np.int64), j0.astype(np.int64)
    bottom = _lerp(q[j, i], q[j, i + 1], fx)
    top = _lerp(q[j + 1, i], q[j + 1, i + 1], fx)
    return _lerp(bottom, top, fy)


def stats_numpy(p: np.ndarray, eta, v1, v2) -> np.ndarray:
    """The 8 values of stats.wgsl (volume in float64 here, the rest exact as on the GPU)."""
    fin = lambda a: a[np.isfinite(a)]  # noqa: E731
    e, u1, u2 = fin(eta), fin(v1), fin(v2)
    vmax = F(max(np.abs(u1).max(initial=0), np.abs(u2).max(initial=0)))
    hmax = F(e.max(initial=0))
    a, dx, dt_max, cfl = (F(p[k][0]) for k in ("a", "dx", "dt", "cfl"))
    speed = vmax + np.sqrt(a * hmax)
    dt = min(dt_max, cfl * dx / speed) if speed > 0 else dt_max
    used = dt if p["auto_dt"][0] else dt_max
    bad = (eta.size - e.size) + (v1.size - u1.size) + (v2.size - u2.size)
    return np.array(
        [
            float(e.astype(np.float64).sum()) * float(dx) ** 2,
            vmax,
            hmax,
            used * speed / dx,
            dt,
            bad,
            e.min(initial=3e38),
            0,
        ],
        np.float32,
    )


def step_numpy(p: np.ndarray, g, eta, v1, v2):
    """One step (advect, height, velocity with the walls) in float32; returns new (eta, v1, v2, dt)."""
    nx, ny = int(p["nx"][0]), int(p["ny"][0])
    scheme = int(p["scheme"][0])
    open_sides = int(p["boundary"][0]) == 1
    dx, a, damping = F(p["dx"][0]), F(p["a"][0]), F(p["damping"][0])
    dt = F(stats_numpy(p, eta, v1, v2)[4]) if p["auto_dt"][0] else F(p["dt"][0])
    s = dt / dx
    if scheme == 2:
        return _step_momentum(p, g, eta, v1, v2, dt)
    # advect — slide "advect(η), advect(v1), advect(v2)": at a face centre p the face's own
    # velocity is its stored value and the other component the bilinear mean of its four
    # neighbours (sample there, as water.wgsl's advect_v1/advect_v2); at a cell centre both are
    # the means of the two faces on either side.
    jj, ii = np.meshgrid(np.arange(ny, dtype=F), np.arange(nx + 1, dtype=F), indexing="ij")
    py = jj + F(0.5)
    v1b = _sample(v1, ii - s * v1, py - s * _sample(v2, ii - F(0.5), py) - F(0.5))
    jj, ii = np.meshgrid(np.arange(ny + 1, dtype=F), np.arange(nx, dtype=F), indexing="ij")
    px = ii + F(0.5)
    v2b = _sample(v2, px - s * _sample(v1, px, jj - F(0.5)) - F(0.5), jj - s * v2)
    if scheme == 0:
        jj, ii = np.meshgrid(np.arange(ny, dtype=F), np.arange(nx, dtype=F), indexing="ij")
        u = _lerp(v1[:, :-1], v1[:, 1:], F(0.5))
        v = _lerp(v2[:-1, :], v2[1:, :], F(0.5))
        eta2 = _sample(eta, ii + F(0.5) - s * u - F(0.5), jj + F(0.5) - s * v - F(0.5))
        # height — slide "η ← η − η·div(v)·Δt"
        div = ((v1b[:, 1:] - v1b[:, :-1]) + (v2b[1:, :] - v2b[:-1, :])) / dx
        eta_new = eta2 - eta2 * div * dt
    else:
        eta2 = eta.copy()
        fx, fy = _upwind_fluxes(eta2, v1b, v2b, open_sides, _outflow_limit(s, v1b, v2b))
        net = (fx[:, 1:] - fx[:, :-1]) + (fy[1:, :] - fy[:-1, :])
        eta_new = np.maximum(eta2 - s * net, F(0))
    # velocity — slide "v ← v − Δt·a·(h_r − h_l)/dx", damping, wet/dry rules
    h = eta_new + g
    keep = np.maximum(F(0), F(1) - damping * dt)
    v1n = v1b.copy()
    hl, hr = h[:, :-1], h[:, 1:]
    vx = (v1b[:, 1:nx] - dt * a * (hr - hl) / dx) * keep
    if scheme == 1:
        upper = np.where(hl > hr, eta_new[:, :-1], eta_new[:, 1:])
        vx = np.where(upper <= DRY, F(0), vx)
    v1n[:, 1:nx] = vx
    v2n = v2b.copy()
    hl, hr = h[:-1, :], h[1:, :]
    vy = (v2b[1:ny, :] - dt * a * (hr - hl) / dx) * keep
    if scheme == 1:
        upper = np.where(hl > hr, eta_new[:-1, :], eta_new[1:, :])
        vy = np.where(upper <= DRY, F(0), vy)
    v2n[1:ny, :] = vy
    # boundary (set by velocity_* in the kernels) — reflecting walls, or open sides: Sommerfeld
    # radiation v_b ← (v_b − r·(v_b − v_in))·keep, r = min(1, √(a·d)·Δt/dx), d the depth of the
    # cell inside (slides: η2, conservative: the new η, dry ⇒ 0), v_in the next face inwards
    v1n[:, 0] = v1n[:, nx] = 0
    v2n[0, :] = v2n[ny, :] = 0
    if open_sides:
        depth = eta2 if scheme == 0 else eta_new

        def open_face(vb, vin, d):
            r = np.minimum(F(1), np.sqrt(a * np.maximum(d, F(0))) * dt / dx)
            v = (vb - r * (vb - vin)) * keep
            return np.where(d <= DRY, F(0), v) if scheme == 1 else v

        v1n[:, 0] = open_face(v1b[:, 0], v1b[:, 1], depth[:, 0])
        v1n[:, nx] = open_face(v1b[:, nx], v1b[:, nx - 1], depth[:, nx - 1])
        v2n[0, :] = open_face(v2b[0, :], v2b[1, :], depth[0, :])
        v2n[ny, :] = open_face(v2b[ny, :], v2b[ny - 1, :], depth[ny - 1, :])
    return eta_new.astype(F), v1n.astype(F), v2n.astype(F), dt


def _outflow_limit(s, v1, v2):
    """1 / max(1, s·Σ outgoing face speeds) per cell: no cell sends out more than it holds."""
    out_speed = (
        np.maximum(v1[:, 1:], F(0))
        + np.maximum(-v1[:, :-1], F(0))
        + np.maximum(v2[1:, :], F(0))
        + np.maximum(-v2[:-1, :], F(0))
    )
    o = s * out_speed
    with np.errstate(divide="ignore"):
        return np.where(o > F(1), F(1) / np.where(o > F(1), o, F(1)), F(1)).astype(F)


def _upwind_fluxes(depth, v1, v2, open_sides, beta=None):
    """Volume fluxes per unit length (m²/s) on the x- and y-faces: v times the depth of the
    upwind cell (times that cell's outflow limit ``beta`` if given); 0 on walls, the cell inside
    upwind on open sides."""
    ny, nx = depth.shape
    up_depth = (lambda a, k: a[k] * beta[k]) if beta is not None else (lambda a, k: a[k])  # noqa: E731
    fx = np.zeros((ny, nx + 1), F)
    u = v1[:, 1:nx]
    upx = np.where(u > 0, np.arange(0, nx - 1)[None, :], np.arange(1, nx)[None, :])
    rows = np.arange(ny)[:, None]
    fx[:, 1:nx] = u * up_depth(depth, (rows, upx))
    fy = np.zeros((ny + 1, nx), F)
    w = v2[1:ny, :]
    upy = np.where(w > 0, np.arange(0, ny - 1)[:, None], np.arange(1, ny)[:, None])
    cols = np.arange(nx)[None, :]
    fy[1:ny, :] = w * up_depth(depth, (upy, cols))
    if open_sides:
        fx[:, 0] = v1[:, 0] * up_depth(depth, (slice(None), 0))
        fx[:, nx] = v1[:, nx] * up_depth(depth, (slice(None), nx - 1))
        fy[0, :] = v2[0, :] * up_depth(depth, (0, slice(None)))
        fy[ny, :] = v2[ny, :] * up_depth(depth, (ny - 1, slice(None)))
    return fx, fy


def _momentum_advection(u, qa, qb, ua, ub, qc, qd, uc, ud, hbar, dx):
    """Stelling & Duinmeijer's momentum-conservative advection (u·∇)u at a face: the upwinded
    momentum fluxes q̄·u* through the four sides of the face's control volume, less u times
    their divergence, over the mean depth h̄ (0 where h̄ is dry)."""
    num = (qb * (ub - u) - qa * (ua - u)) + (qd * (ud - u) - qc * (uc - u))
    with np.errstate(divide="ignore", invalid="ignore"):
        adv = num / (dx * hbar)
    return np.where(hbar > DRY_MOMENTUM, adv, F(0)).astype(F)


def _step_momentum(p, g, eta, v1, v2, dt):
    """Scheme 2 "momentum" (Stelling & Duinmeijer 2003, explicit, first order): the fluxes
    (fluxes_momentum), η from their divergence (height_momentum), then v from the
    momentum-conservative advection and the new surface gradient (velocity_momentum)."""
    ny, nx = eta.shape
    open_sides = int(p["boundary"][0]) == 1
    dx, a, damping = F(p["dx"][0]), F(p["a"][0]), F(p["damping"][0])
    s = dt / dx
    half = F(0.5)
    # fluxes_momentum: the depth each cell can give, η·β (β its outflow limit); height_momentum
    # and velocity_momentum then share the fluxes v·(η·β)_upwind
    avail = eta * _outflow_limit(s, v1, v2)
    fx, fy = _upwind_fluxes(avail, v1, v2, open_sides)
    net = (fx[:, 1:] - fx[:, :-1]) + (fy[1:, :] - fy[:-1, :])
    eta_new = np.maximum(eta - s * net, F(0))
    h = eta_new + g
    keep = np.maximum(F(0), F(1) - damping * dt)
    v1n = v1.copy()
    v2n = v2.copy()
    # x-faces i = 1 … nx − 1 of every row j
    u = v1[:, 1:nx]
    qa = (fx[:, 0 : nx - 1] + fx[:, 1:nx]) * half
    qb = (fx[:, 1:nx] + fx[:, 2 : nx + 1]) * half
    ua = np.where(qa > 0, v1[:, 0 : nx - 1], u)
    ub = np.where(qb > 0, u, v1[:, 2 : nx + 1])
    qc = (fy[:-1, 0 : nx - 1] + fy[:-1, 1:nx]) * half
    qd = (fy[1:, 0 : nx - 1] + fy[1:, 1:nx]) * half
    below = np.concatenate([u[:1], u[:-1]])  # row max(j, 1) − 1
    above = np.concatenate([u[1:], u[-1:]])  # row min(j + 1, ny − 1)
    uc = np.where(qc > 0, below, u)
    ud = np.where(qd > 0, u, above)
    hbar = (eta_new[:, :-1] + eta_new[:, 1:]) * half
    vb = u - dt * _momentum_advection(u, qa, qb, ua, ub, qc, qd, uc, ud, hbar, dx)
    vx = (vb - dt * a * (h[:, 1:] - h[:, :-1]) / dx) * keep
    up = np.where(vx > 0, eta_new[:, :-1], eta_new[:, 1:])
    v1n[:, 1:nx] = np.where(up <= DRY_MOMENTUM, F(0), vx)
    # y-faces j = 1 … ny − 1 of every column i
    w = v2[1:ny, :]
    qa = (fy[0 : ny - 1, :] + fy[1:ny, :]) * half
    qb = (fy[1:ny, :] + fy[2 : ny + 1, :]) * half
    wa = np.where(qa > 0, v2[0 : ny - 1, :], w)
    wb = np.where(qb > 0, w, v2[2 : ny + 1, :])
    qc = (fx[0 : ny - 1, :-1] + fx[1:ny, :-1]) * half
    qd = (fx[0 : ny - 1, 1:] + fx[1:ny, 1:]) * half
    left = np.concatenate([w[:, :1], w[:, :-1]], axis=1)  # column max(i, 1) − 1
    right = np.concatenate([w[:, 1:], w[:, -1:]], axis=1)  # column min(i + 1, nx − 1)
    wc = np.where(qc > 0, left, w)
    wd = np.where(qd > 0, w, right)
    hbar = (eta_new[:-1, :] + eta_new[1:, :]) * half
    vb = w - dt * _momentum_advection(w, qa, qb, wa, wb, qc, qd, wc, wd, hbar, dx)
    vy = (vb - dt * a * (h[1:, :] - h[:-1, :]) / dx) * keep
    up = np.where(vy > 0, eta_new[:-1, :], eta_new[1:, :])
    v2n[1:ny, :] = np.where(up <= DRY_MOMENTUM, F(0), vy)
    # the sides: walls, or the open sides' radiation condition on the old velocities, shut
    # where the cell inside is dry (as the volume scheme)
    v1n[:, 0] = v1n[:, nx] = 0
    v2n[0, :] = v2n[ny, :] = 0
    if open_sides:

        def open_face(vb, vin, d):
            r = np.minimum(F(1), np.sqrt(a * np.maximum(d, F(0))) * dt / dx)
            return np.where(d <= DRY_MOMENTUM, F(0), (vb - r * (vb - vin)) * keep)

        v1n[:, 0] = open_face(v1[:, 0], v1[:, 1], eta_new[:, 0])
        v1n[:, nx] = open_face(v1[:, nx], v1[:, nx - 1], eta_new[:, nx - 1])
        v2n[0, :] = open_face(v2[0, :], v2[1, :], eta_new[0, :])
        v2n[ny, :] = open_face(v2[ny, :], v2[ny - 1, :], eta_new[ny - 1, :])
    return eta_new.astype(F), v1n.astype(F), v2n.astype(F), dt


def run_numpy(s: Scenario, steps: int):
    """(eta, v1, v2, time) after `steps` steps of the numpy reference."""
    p = s.params()
    eta, v1, v2 = s.eta.copy(), s.v1.copy(), s.v2.copy()
    t = 0.0
    for _ in range(steps):
        eta, v1, v2, dt = step_numpy(p, s.g, eta, v1, v2)
        t += float(dt)
    return eta, v1, v2, t


def brush_weights(nx: int, ny: int, dx: float, x: float, y: float, r: float) -> np.ndarray:
    """max(0, 1 − d²/r²) per cell, as the brush kernel computes it (float32)."""
    jj, ii = np.meshgrid(np.arange(ny, dtype=F), np.arange(nx, dtype=F), indexing="ij")
    dxc = (ii + F(0.5)) * F(dx) - F(x)
    dyc = (jj + F(0.5)) * F(dx) - F(y)
    q = (dxc * dxc + dyc * dyc) / (F(r) * F(r))
    return np.maximum(F(0), F(1) - q)


# --- OpenCL runner ----------------------------------------------------------------------


class ClWater:
    """Runs kernels-cl/shallow_water/*.cl on PoCL for one scenario; fields stay on the device.

    The kernels of a step are the passes that kernels.json lists for the scheme, each given the
    buffers named by its OpenCL arguments (those are the WGSL bindings' names) and launched as
    its ``dispatch`` says."""

    def __init__(self, dev: vcl.ClDevice, s: Scenario, water_cl: str | None = None):
        """``water_cl``: OpenCL C to build instead of kernels-cl/shallow_water/water.cl (another
        revision of it, for validation/shallow_water/interleave.py)."""
        cl = vcl.pyopencl()
        self.cl, self.dev, self.s = cl, dev, s
        sources = {"stats": (vcl.KERNELS_CL / "shallow_water" / "stats.cl").read_text(encoding="utf-8")}
        sources["water"] = water_cl or (vcl.KERNELS_CL / "shallow_water" / "water.cl").read_text(encoding="utf-8")
        progs = {"stats": dev.build("shallow_water/stats.cl")}
        if water_cl is None:
            progs["water"] = dev.build("shallow_water/water.cl")
        else:
            progs["water"] = cl.Program(dev.context, water_cl).build(options=vcl.BUILD_OPTIONS)
        ctx = dev.context
        mf = cl.mem_flags
        buf = lambda a: cl.Buffer(ctx, mf.READ_WRITE | mf.COPY_HOST_PTR, hostbuf=np.ascontiguousarray(a, np.float32))  # noqa: E731
        self.g, self.eta, self.v1, self.v2 = buf(s.g), buf(s.eta), buf(s.v1), buf(s.v2)
        self.eta2, self.v1b, self.v2b = buf(s.eta), buf(s.v1), buf(s.v2)
        consts = {c["name"]: c["value"] for c in _STATS["constants"]}
        self.maxt = consts["MAXT"]
        self.partial = buf(np.zeros(consts["MAXT"] * consts["REC"], np.float32))
        self.stats = buf(np.zeros(len(STATS), np.float32))
        self.set_params(s.params())
        self.time = 0.0
        # entry point name → (its kernels.json entry, kernel, OpenCL argument names)
        self.kernels = {}
        for module, m in (("water", _WATER), ("stats", _STATS)):
            args = vcl.kernel_args(sources[module])
            for e in m["entries"]:
                self.kernels[e["name"]] = (e, getattr(progs[module], e["name"]), args[e["name"]])
        # a step (see water.wgsl): slides advect_slides, height_velocity_slides (fused);
        # conservative advect_volume, height_volume, velocity_volume
        self.passes = KERNELS["schemes"][s.scheme]["passes"]

    def set_params(self, p: np.ndarray) -> None:
        self.p = p
        self.P = self.cl.Buffer(
            self.dev.context, self.cl.mem_flags.READ_ONLY | self.cl.mem_flags.COPY_HOST_PTR, hostbuf=p
        )

    def _sizes(self, e: dict) -> tuple[tuple[int, ...], tuple[int, ...]]:
        """Global and local size of a launch of entry ``e`` (its kernels.json ``dispatch``)."""
        s, (x, y, _) = self.s, e["workgroup_size"]
        if e["dispatch"] == "grid":
            return (-(-(s.nx + 1) // x) * x, -(-(s.ny + 1) // (y * e["rows"])) * y), (x, y)
        if e["dispatch"] == "records":
            n = max((s.nx + 1) * s.ny, s.nx * (s.ny + 1))
            return (min(self.maxt, -(-n // x) * x),), (x,)  # threads() of stats.wgsl / stats.cl
        return (x,), (x,)

    def _enqueue(self, name: str):
        """Launches entry point ``name`` on the buffers its arguments name."""
        e, kernel, args = self.kernels[name]
        gsize, lsize = self._sizes(e)
        return kernel(self.dev.queue, gsize, lsize, *(self._buffer(a) for a in args))

    def _buffer(self, name: str):
        """The buffer of the binding (OpenCL argument) ``name``."""
        bufs = {"P": self.P, "g": self.g, "eta": self.eta, "v1": self.v1, "v2": self.v2, "eta2": self.eta2}
        bufs |= {"v1b": self.v1b, "v2b": self.v2b, "partial": self.partial, "stats": self.stats}
        return bufs[name]

    def enqueue_stats(self):
        for name in KERNELS["auto_dt"]["passes"]:
            ev = self._enqueue(name)
        return ev

    def enqueue_step(self):
        if self.p["auto_dt"][0]:
            self.enqueue_stats()
        for name in self.passes:
            ev = self._enqueue(name)
        return ev

    def step(self, n: int) -> float:
        """Runs n steps; returns the wall time (s). Simulated time is tracked in self.time."""
        t0 = time.perf_counter()
        auto = bool(self.p["auto_dt"][0])
        for _ in range(n):
            self.enqueue_step()
            if auto:
                self.time += float(self._stats_buffer()[STATS.index("dt_auto")])  # the dt this step used
            else:
                self.time += float(np.float32(self.p["dt"][0]))
        self.dev.queue.finish()
        return time.perf_counter() - t0

    def brush(self, x, y, r, amount, mode=0):
        p = self.p.copy()
        p["brush_x"], p["brush_y"], p["brush_r"], p["brush_amount"], p["brush_mode"] = x, y, r, amount, mode
        old = self.p
        self.set_params(p)
        self._enqueue("brush")
        self.set_params(old)

    def gpu_time(self) -> float:
        """The simulated time the kernels keep (stats ``time``: an f32 sum of each step's dt,
        added by its last pass); ``self.time`` is the host's float64 sum of the same steps."""
        return float(self._stats_buffer()[STATS.index("time")])

    def read_stats(self) -> np.ndarray:
        """Runs the reductions on the current state and reads the 8 values."""
        self.enqueue_stats()
        return self._stats_buffer()

    def _stats_buffer(self) -> np.ndarray:
        out = np.empty(8, np.float32)
        self.cl.enqueue_copy(self.dev.queue, out, self.stats)
        return out

    def read(self) -> dict[str, np.ndarray]:
        s = self.s
        shapes = field_shapes(s.nx, s.ny)
        out = {}
        for name in ("eta", "g", "v1", "v2"):
            a = np.empty(shapes[name], np.float32)
            self.cl.enqueue_copy(self.dev.queue, a, getattr(self, name))
            out[name] = a
        return out


def run_cl(dev: vcl.ClDevice, s: Scenario, checkpoints: list[int]):
    """{n: fields} at each checkpoint (steps from the start), and the runner."""
    r = ClWater(dev, s)
    out = {}
    done = 0
    for n in sorted(set(checkpoints)):
        r.step(n - done)
        done = n
        out[n] = r.read() | {"time": r.time}
    return out, r


def write_checkpoints(out_dir: Path, results: dict, meta: dict) -> None:
    """DIR/step_<n>/{eta,g,v1,v2}.npy and DIR/result.json (same layout as `pantin water`)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    cps = []
    for n, f in sorted(results.items()):
        d = out_dir / f"step_{n}"
        d.mkdir(exist_ok=True)
        for k in ("eta", "g", "v1", "v2"):
            np.save(d / f"{k}.npy", f[k])
        cps.append(
            {
                "step": n,
                "time": f["time"],
                "volume": float(f["eta"].astype(np.float64).sum() * meta["dx"] ** 2),
                "dir": f"step_{n}",
            }
        )
    (out_dir / "result.json").write_text(json.dumps(meta | {"checkpoints": cps}, indent=2) + "\n", encoding="utf-8")
