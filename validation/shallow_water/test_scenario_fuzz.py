"""Property tests of the oracle's scenario reader (issue 19, part 5), the twin of
core-rs/tests/shallow_water/scenario_fuzz.rs: seeded mutations of a scenario's JSON and of its
``.npy`` bytes are read, or refused with a :class:`ScenarioError` that says why; no other
exception escapes. ``PANTIN_FUZZ_ITERS`` sets the count (default 400 of each)."""

from __future__ import annotations

import copy
import json
import os
import random
from pathlib import Path

import numpy as np
import pytest

from .water import ScenarioError, parse_scenario

SCENARIOS = Path(__file__).parent / "scenarios"
ITERS = int(os.environ.get("PANTIN_FUZZ_ITERS", "400"))
KEYS = [
    "format",
    "nx",
    "ny",
    "dx",
    "dt",
    "scheme",
    "boundary",
    "gravity",
    "damping",
    "auto_dt",
    "cfl",
    "steps",
    "checkpoints",
    "fields",
]
HOSTILE = [
    None,
    -1,
    0,
    1e308,
    -1e308,
    1e39,
    1e-320,
    1.5,
    2**32 + 1,
    2**64,
    "NaN",
    "",
    "x" * 5000,
    [],
    [1, 2],
    {},
    True,
    "../../etc/passwd",
    "dam_break_eta.npy",
    "drop_bump_eta.npy",
]


def _accepted(s, what: str) -> None:
    for k in ("eta", "g", "v1", "v2"):
        a = getattr(s, k)
        assert a is None or (a.dtype == np.float32 and np.all(np.isfinite(a))), f"{what}: {k}"
    assert s.eta.shape == (s.ny, s.nx), what
    for k in ("dx", "dt", "gravity", "cfl"):
        x = float(np.float32(getattr(s, k)))
        assert np.isfinite(x) and x > 0, f"{what}: {k} = {getattr(s, k)}"


def test_mutated_scenario_json_is_read_or_refused():
    seed = json.loads((SCENARIOS / "dam_break.json").read_text())
    parse_scenario(seed, SCENARIOS)
    rng = random.Random(20261220)
    counts = {"read": 0, "refused": 0}
    for i in range(ITERS):
        d = copy.deepcopy(seed)
        for _ in range(1 + rng.randrange(3)):
            op = rng.randrange(4)
            if op == 0:
                d.pop(rng.choice(KEYS), None)
            elif op == 1:
                d[rng.choice(KEYS)] = copy.deepcopy(rng.choice(HOSTILE))
            elif op == 2 and isinstance(d.get("fields"), dict):
                d["fields"][rng.choice(["eta", "g", "v1", "v2", "h"])] = copy.deepcopy(rng.choice(HOSTILE))
            else:
                d[f"extra{rng.randrange(3)}"] = copy.deepcopy(rng.choice(HOSTILE))
        what = f"iteration {i}: {json.dumps(d)[:300]}"
        try:
            s = parse_scenario(d, SCENARIOS)
        except ScenarioError as e:
            assert str(e), what
            counts["refused"] += 1
            continue
        _accepted(s, what)
        counts["read"] += 1
    assert counts["read"] > 0 and counts["refused"] > 0, counts


@pytest.mark.parametrize("field", ["eta", "g"])
def test_mutated_npy_fields_are_read_or_refused(tmp_path, field):
    seed_json = json.loads((SCENARIOS / "dam_break.json").read_text())
    good = (SCENARIOS / seed_json["fields"][field]).read_bytes()
    for f in seed_json["fields"].values():
        (tmp_path / f).write_bytes((SCENARIOS / f).read_bytes())
    rng = random.Random(hash(field) & 0xFFFF)
    counts = {"read": 0, "refused": 0}
    for i in range(ITERS):
        b = bytearray(good)
        for _ in range(1 + rng.randrange(4)):
            if not b:
                break
            op = rng.randrange(4)
            if op == 0:
                b[rng.randrange(min(len(b), 128))] = rng.randrange(256)
            elif op == 1:
                b[rng.randrange(len(b))] = rng.randrange(256)
            elif op == 2:
                del b[rng.randrange(len(b) + 1) :]
            else:
                k = rng.randrange(len(b) + 1)
                b[k:k] = bytes(rng.randrange(256) for _ in range(rng.randrange(16)))
        f = f"mutated_{field}.npy"
        (tmp_path / f).write_bytes(bytes(b))
        d = copy.deepcopy(seed_json)
        d["fields"][field] = f
        try:
            s = parse_scenario(d, tmp_path)
        except ScenarioError as e:
            assert str(e), f"iteration {i}"
            counts["refused"] += 1
            continue
        _accepted(s, f"iteration {i}: {bytes(b[:120])!r}")
        counts["read"] += 1
    assert counts["read"] > 0 and counts["refused"] > 0, counts
