"""Every WGSL compute kernel has its OpenCL port, with the same name and argument order.

For web/src/demos/<id>/<stem>.wgsl the port is kernels-cl/<id>/<stem>.cl. Each
``@compute fn name`` needs a ``__kernel void name(...)`` whose argument names are the WGSL
bindings in binding order (all of them when the file has one entry point; an ordered subset
when several entry points share the file's bindings).
"""

import re
from pathlib import Path

import pytest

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
