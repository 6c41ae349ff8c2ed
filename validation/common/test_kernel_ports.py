"""Every WGSL compute kernel has its OpenCL port, with the same name and argument order.

For web/src/demos/<id>/<stem>.wgsl the port is kernels-cl/<id>/<stem>.cl. Each
``@compute fn name`` needs a ``__kernel void name(...)`` whose argument names are the WGSL
bindings in binding order (all of them when the file has one entry point; an ordered subset
when several entry points share the file's bindings).

Where a chapter declares its kernels' interface in web/src/demos/<id>/kernels.json (read by the
page, the native runner and the oracle's host), the OpenCL C ports must match it: the uniform
struct's fields (names and types, in order), each module's named constants (``#define``), and
its entry points, each a ``__kernel`` taking an ordered subset of the declared bindings. The
WGSL side is compared with the same file by naga (core-rs/tests/shallow_water/interface.rs).
"""

import json
import re
from pathlib import Path

import pytest

from validation.common import cl as vcl

ROOT = Path(__file__).resolve().parents[2]
DEMOS = ROOT / "web" / "src" / "demos"
KERNELS_CL = ROOT / "kernels-cl"

BINDING = re.compile(r"@group\((\d+)\)\s*@binding\((\d+)\)\s*var(?:<[^>]*>)?\s+(\w+)")
COMPUTE = re.compile(r"@compute\b[^{;]*?\bfn\s+(\w+)", re.S)
CL_KERNEL = re.compile(r"__kernel\s+void\s+(\w+)\s*\(([^)]*)\)", re.S)


def strip_comments(src: str) -> str:
    src = re.sub(r"/\*.*?\*/", "", src, flags=re.S)
    return re.sub(r"//[^\n]*", "", src)


def wgsl_compute_files():
    return sorted(p for p in DEMOS.rglob("*.wgsl") if COMPUTE.search(strip_comments(p.read_text())))


def test_there_is_at_least_one_compute_kernel():
    assert wgsl_compute_files(), f"no WGSL compute shader under {DEMOS}"


@pytest.mark.parametrize("wgsl", wgsl_compute_files(), ids=lambda p: str(p.relative_to(DEMOS)))
def test_compute_kernel_has_its_opencl_port(wgsl: Path):
    src = strip_comments(wgsl.read_text())
    bindings = [name for _, _, name in sorted((int(g), int(b), n) for g, b, n in BINDING.findall(src))]
    entries = COMPUTE.findall(src)
    port = KERNELS_CL / wgsl.parent.name / (wgsl.stem + ".cl")
    assert port.is_file(), f"{wgsl.relative_to(ROOT)} has no OpenCL port {port.relative_to(ROOT)}"
    kernels = {
        name: [re.findall(r"\w+", a)[-1] for a in args.split(",") if a.strip()]
        for name, args in CL_KERNEL.findall(strip_comments(port.read_text()))
    }
    for entry in entries:
        assert entry in kernels, f"{port.relative_to(ROOT)} lacks __kernel {entry} (has {sorted(kernels)})"
        args = kernels[entry]
        if len(entries) == 1:
            assert args == bindings, f"{entry}: CL arguments {args} != WGSL bindings {bindings}"
        else:
            it = iter(bindings)
            assert all(a in it for a in args), f"{entry}: CL arguments {args} not in the WGSL binding order {bindings}"


#: OpenCL C spelling of the scalar types of a kernels.json uniform.
CL_TYPES = {"u32": "uint", "f32": "float"}
CL_FIELD = re.compile(r"^\s*(\w+)\s+(\w+)\s*;", re.M)
CL_DEFINE = re.compile(r"^\s*#define\s+(\w+)\s+(\S+)", re.M)


def interfaces():
    return sorted(DEMOS.glob("*/kernels.json"))


def cl_struct(src: str, name: str) -> list[tuple[str, str]]:
    """(type, name) of each field line of ``typedef struct { ... } <name>;`` in OpenCL C."""
    m = re.search(rf"typedef\s+struct\s*\{{(.*?)\}}\s*{re.escape(name)}\s*;", strip_comments(src), re.S)
    assert m, f"no `typedef struct {{...}} {name};`"
    return CL_FIELD.findall(m.group(1))


def cl_mismatches(iface: dict, module: dict, src: str) -> list[str]:
    """Every way the OpenCL C port ``src`` of ``module`` differs from the interface (empty: none)."""
    out = []
    p = iface["params"]
    got = cl_struct(src, p["struct"])
    want = [(CL_TYPES[f["type"]], f["name"]) for f in p["fields"]]
    for k, (g, w) in enumerate(zip(got, want, strict=False)):
        if g != w:
            out.append(f"{p['struct']} field {k} is {' '.join(g)}, kernels.json declares {' '.join(w)}")
    if len(got) != len(want):
        out.append(f"{p['struct']} has {len(got)} fields, kernels.json declares {len(want)}")
    defines = dict(CL_DEFINE.findall(strip_comments(src)))
    for c in module["constants"]:
        v = defines.get(c["name"])
        if v is None or int(v.rstrip("uU")) != c["value"]:
            out.append(f"#define {c['name']} {v}, kernels.json says {c['value']}")
    kernels = vcl.kernel_args(src)
    bindings = [b["name"] for b in module["bindings"]]
    for e in module["entries"]:
        args = kernels.get(e["name"])
        if args is None:
            out.append(f"no __kernel {e['name']}")
            continue
        it = iter(bindings)
        if not all(a in it for a in args):
            out.append(f"{e['name']}: arguments {args} not in the declared binding order {bindings}")
        used = sorted(set(e["reads"]) | set(e["writes"]))
        if not set(used) <= set(args):
            out.append(f"{e['name']}: arguments {args} lack {sorted(set(used) - set(args))} that it reads or writes")
    return out


@pytest.mark.parametrize("path", interfaces(), ids=lambda p: p.parent.name)
def test_opencl_ports_match_the_declared_kernel_interface(path: Path):
    iface = json.loads(path.read_text(encoding="utf-8"))
    bad = []
    for module in iface["modules"].values():
        port = KERNELS_CL / path.parent.name / (Path(module["file"]).stem + ".cl")
        src = port.read_text(encoding="utf-8")
        bad += [f"{port.relative_to(ROOT)}: {m}" for m in cl_mismatches(iface, module, src)]
    assert not bad, f"the OpenCL ports vs {path.relative_to(ROOT)}:\n" + "\n".join(bad)


def test_the_interface_check_catches_swapped_fields_and_other_edits():
    """Not vacuous: copies of water.cl or of the interface with two fields swapped, a constant or a
    kernel's arguments changed, each fail the check."""
    iface = vcl.kernel_interface("shallow_water")
    water = iface["modules"]["water"]
    src = (KERNELS_CL / "shallow_water" / "water.cl").read_text(encoding="utf-8")

    def edit(text: str, a: str, b: str) -> str:
        assert text.count(a) == 1, a
        return text.replace(a, b)

    def swap(text: str, a: str, b: str) -> str:
        return edit(edit(edit(text, a, "\x01"), b, a), "\x01", b)

    assert cl_mismatches(iface, water, src) == []
    cases = [
        (swap(src, "    float dx;", "    float dt;"), "Params field 4 is float dt, kernels.json declares float dx"),
        (swap(src, "    float level;", "    uint brush_mode;"), "Params field 9 is uint brush_mode"),
        (edit(src, "#define ROWS 4u", "#define ROWS 2u"), "#define ROWS 2u, kernels.json says 4"),
        (edit(src, "void brush(PP P, F g, F eta)", "void brush(PP P, F eta, F g)"), "brush: arguments"),
    ]
    for text, want in cases:
        bad = cl_mismatches(iface, water, text)
        assert any(want in m for m in bad), (want, bad)
    fields = iface["params"]["fields"]
    swapped = dict(iface, params=dict(iface["params"], fields=[*fields[:4], fields[5], fields[4], *fields[6:]]))
    bad = cl_mismatches(swapped, water, src)
    assert any("Params field 4 is float dx, kernels.json declares float dt" in m for m in bad), bad
