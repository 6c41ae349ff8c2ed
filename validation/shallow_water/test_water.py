"""kernels-cl/shallow_water against the numpy reference, the committed golden files, the
scenario format's error messages and the layout of Params in WGSL, OpenCL C, Rust and numpy.

Tolerance CL vs numpy: both evaluate the same float32 expressions in the same order (the CL is
built with FP_CONTRACT OFF and correctly rounded division and sqrt), so they agree to 1e-6 of
the field's scale (measured: bit for bit on PoCL 3.0). Goldens: regenerated on PoCL they must
match to the same 1e-6 (they were written by this oracle).
"""

import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from validation.common.pantin import pantin_cli
from validation.common.sources import rust_struct_body
from validation.shallow_water import scenarios as WS
from validation.shallow_water import water as W

ROOT = Path(__file__).resolve().parents[2]
NAMES = list(WS.scenarios())
TOL = 1e-6


def scaled_diffs(a: dict, b: dict, gravity: float) -> dict:
    hmax = max(float(b["eta"].max()), 1e-6)
    c = (gravity * hmax) ** 0.5
    return {
        k: float(np.abs(a[k].astype(np.float64) - b[k]).max()) / s for k, s in (("eta", hmax), ("v1", c), ("v2", c))
    }


@pytest.mark.parametrize("scheme", W.SCHEMES)
@pytest.mark.parametrize("name", NAMES)
def test_opencl_matches_numpy_and_the_goldens(pocl, name, scheme, report):
    s = W.load_scenario(WS.SCENARIOS / f"{name}.json").with_scheme(scheme)
    res, runner = W.run_cl(pocl, s, WS.CHECKPOINTS)
    p = s.params()
    eta, v1, v2 = s.eta.copy(), s.v1.copy(), s.v2.copy()
    done = 0
    worst = 0.0
    for n in WS.CHECKPOINTS:
        for _ in range(n - done):
            eta, v1, v2, _dt = W.step_numpy(p, s.g, eta, v1, v2)
        done = n
        d = scaled_diffs(res[n], {"eta": eta, "v1": v1, "v2": v2}, s.gravity)
        assert max(d.values()) <= TOL, f"step {n}: CL vs numpy {d}"
        gdir = WS.golden_dir(name, scheme) / f"step_{n}"
        gold = {k: np.load(gdir / f"{k}.npy") for k in ("eta", "v1", "v2")}
        dg = scaled_diffs(res[n], gold, s.gravity)
        assert max(dg.values()) <= TOL, f"step {n}: oracle no longer reproduces {gdir}: {dg}"
        worst = max(worst, *d.values())
    report(f"water {name:<13} {scheme:<12} CL vs numpy max scaled diff {worst:.1e} over {WS.CHECKPOINTS}")
    # the GPU reductions agree with numpy
    st = runner.read_stats()
    ref = W.stats_numpy(p, *(res[WS.CHECKPOINTS[-1]][k] for k in ("eta", "v1", "v2")))
    np.testing.assert_allclose(st[[1, 2, 3, 4, 5, 6]], ref[[1, 2, 3, 4, 5, 6]], rtol=1e-6)
    np.testing.assert_allclose(st[0], ref[0], rtol=1e-5)


@pytest.mark.parametrize("name", [n for n in NAMES if W.load_scenario(WS.SCENARIOS / f"{n}.json").boundary == 0])
def test_the_benchmarks_fast_numpy_step_is_step_numpy(name, report):
    """fast_numpy.SlidesNumpy (the numpy of bench.py) gives step_numpy's fields: the same float32
    operations in the same order (measured: bit for bit), on non-square grids, over 200 steps;
    and on the benchmark's drop in a pool."""
    from validation.shallow_water.bench import drop_in_pool
    from validation.shallow_water.fast_numpy import SlidesNumpy

    s = W.load_scenario(WS.SCENARIOS / f"{name}.json").with_scheme("slides")
    worst = 0.0
    for case in (s, drop_in_pool(48, 0)):
        fast = SlidesNumpy(case)
        p = case.params()
        f = (case.eta.copy(), case.v1.copy(), case.v2.copy())
        for k in range(200):
            f = W.step_numpy(p, case.g, *f)[:3]
            fast.step()
            names = ("eta", "v1", "v2")
            got, want = dict(zip(names, fast.fields(), strict=True)), dict(zip(names, f, strict=True))
            d = scaled_diffs(got, want, case.gravity)
            assert max(d.values()) <= TOL, f"step {k + 1}: fast numpy vs step_numpy {d}"
            worst = max(worst, *d.values())
    report(f"water {name:<13} slides       fast numpy vs step_numpy max scaled diff {worst:.1e} over 200 steps")


@pytest.mark.parametrize("scheme", ["volume", "momentum"])
def test_flux_schemes_conserve_volume_and_positivity_on_opencl(pocl, scheme):
    s = W.load_scenario(WS.SCENARIOS / "flood_island.json").with_scheme(scheme)
    r = W.ClWater(pocl, s)
    v0 = float(s.eta.astype(np.float64).sum())
    for _ in range(10):
        r.step(100)
        f = r.read()
        assert f["eta"].min() >= 0
    drift = abs(float(f["eta"].astype(np.float64).sum()) / v0 - 1)
    assert drift <= 1e-5, drift
    assert np.abs(f["v1"]).max() > 0.05, "the flood did not move"


@pytest.mark.parametrize("scheme", ["volume", "momentum"])
def test_auto_dt_and_brush_on_opencl(pocl, scheme):
    s = W.load_scenario(WS.SCENARIOS / "dam_break.json").with_scheme(scheme)
    s.auto_dt, s.cfl, s.dt = True, 0.4, 0.05
    r = W.ClWater(pocl, s)
    r.step(50)
    st = r.read_stats()
    assert 0 < st[4] < 0.05 and st[3] <= 0.4 * 1.0001
    # numpy agrees on the same auto-dt run, and the kernels' own clock on its time
    eta, v1, v2, t = W.run_numpy(s, 50)
    np.testing.assert_allclose(r.read()["eta"], eta, atol=1e-6)
    assert abs(r.time - t) < 1e-6
    assert abs(r.gpu_time() - t) <= 50 * np.finfo(np.float32).eps * t
    before = r.read()["eta"].astype(np.float64).sum()
    r.brush(2.0, 0.8, 0.4, 0.1)
    after = r.read()["eta"].astype(np.float64).sum()
    w = W.brush_weights(s.nx, s.ny, s.dx, 2.0, 0.8, 0.4).astype(np.float64)
    assert abs((after - before) / (0.1 * w.sum()) - 1) < 1e-5


def test_malformed_scenarios_name_the_field(tmp_path):
    np.save(tmp_path / "eta.npy", np.ones((4, 5), np.float32))
    np.save(tmp_path / "bad.npy", np.ones((4, 4), np.float32))
    np.save(tmp_path / "neg.npy", -np.ones((4, 5), np.float32))
    base = {"format": W.FORMAT, "nx": 5, "ny": 4, "dx": 0.1, "dt": 0.01}
    cases = [
        ({**base, "fields": {"eta": "eta.npy", "v1": "bad.npy"}}, "fields.v1: shape"),
        ({**base, "fields": {"g": "eta.npy"}}, "fields.eta: missing"),
        ({**base, "fields": {"eta": "neg.npy"}}, "fields.eta: negative"),
        ({**base, "dx": "a", "fields": {"eta": "eta.npy"}}, "dx:"),
        ({**base, "scheme": "x", "fields": {"eta": "eta.npy"}}, "scheme:"),
        ({**base, "boundary": "sponge", "fields": {"eta": "eta.npy"}}, "boundary: 'sponge'"),
        ({**base, "fields": {"eta": "nope.npy"}}, "fields.eta: cannot read"),
        ({**base, "format": "other", "fields": {}}, "format:"),
        ({k: v for k, v in base.items() if k != "ny"} | {"fields": {"eta": "eta.npy"}}, "ny: missing"),
    ]
    for i, (d, want) in enumerate(cases):
        p = tmp_path / f"c{i}.json"
        p.write_text(json.dumps(d))
        with pytest.raises(W.ScenarioError, match=re.escape(want)):
            W.load_scenario(p)


def test_params_layout_is_the_same_in_wgsl_cl_rust_and_numpy():
    names = list(W.PARAMS_DTYPE.names)
    for f in ("water.wgsl", "stats.wgsl"):
        src = (ROOT / "web/src/demos/shallow_water" / f).read_text()
        body = re.search(r"struct Params \{(.*?)\}", src, re.S).group(1)
        assert re.findall(r"^\s*(\w+)\s*:", body, re.M) == names, f
    for f in ("water.cl", "stats.cl"):
        src = (ROOT / "kernels-cl/shallow_water" / f).read_text()
        body = re.search(r"typedef struct \{(.*?)\} Params;", src, re.S).group(1)
        assert re.findall(r"(\w+)\s*;", body) == names, f
    assert re.findall(r"pub (\w+):", rust_struct_body("Params")) == names


def test_cli_writes_the_shared_output_layout(tmp_path):
    out = tmp_path / "o"
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "validation",
            "shallow_water",
            "--scenario",
            str(WS.SCENARIOS / "drop_bump.json"),
            "--checkpoints",
            "1,3",
            "--out",
            str(out),
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    res = json.loads((out / "result.json").read_text())
    assert [c["step"] for c in res["checkpoints"]] == [1, 3]
    assert np.load(out / "step_3" / "v1.npy").shape == (24, 33)
    bad = subprocess.run(
        [
            sys.executable,
            "-m",
            "validation",
            "shallow_water",
            "--scenario",
            str(tmp_path / "missing.json"),
            "--out",
            str(out),
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert bad.returncode == 1 and "cannot read" in bad.stderr


@pytest.mark.parametrize("old, new", sorted(W.SCHEME_ALIASES.items()))
def test_old_scheme_names_still_mean_their_scheme(tmp_path, old, new):
    # "course" was the slides' scheme's name, "conservative" the volume scheme's: scenario files
    # and both command lines still take them, and report the new name
    assert W.scheme_code(old) == W.scheme_code(new)
    d = json.loads((WS.SCENARIOS / "drop_bump.json").read_text())
    d["scheme"] = old
    d["fields"] = {k: str(WS.SCENARIOS / f) for k, f in d["fields"].items()}
    (tmp_path / "old.json").write_text(json.dumps(d))
    assert W.load_scenario(tmp_path / "old.json").scheme == W.scheme_code(new)
    scen = str(WS.SCENARIOS / "drop_bump.json")
    runs = {
        "oracle": [sys.executable, "-m", "validation", "shallow_water", "--numpy"],
        "native": [str(pantin_cli()), "shallow_water"],
    }
    for who, cmd in runs.items():
        got = {}
        for scheme in (old, new):
            out = tmp_path / f"{who}_{scheme}"
            args = ["--scenario", scen, "--scheme", scheme, "--steps", "3", "--out", str(out)]
            r = subprocess.run([*cmd, *args], cwd=ROOT, capture_output=True, text=True)
            assert r.returncode == 0, f"{who} --scheme {scheme}: {r.stderr}"
            assert json.loads((out / "result.json").read_text())["scheme"] == new, who
            got[scheme] = np.load(out / "step_3" / "eta.npy")
        assert np.array_equal(got[old], got[new]), who
