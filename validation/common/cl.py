"""OpenCL on PoCL's CPU device: the oracle's only device.

The oracle runs the hand ports in ``kernels-cl/`` on PoCL ("Portable Computing Language"), a
CPU implementation of OpenCL that ``pip install pocl-binary-distribution`` installs beside
pyopencl. Other platforms (a GPU driver's) are ignored on purpose: the oracle is meant to be
the same everywhere.
"""

from __future__ import annotations

import json
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

#: Root of the OpenCL C ports (``kernels-cl/<demo_id>/*.cl``).
KERNELS_CL = Path(__file__).resolve().parents[2] / "kernels-cl"
#: Root of the chapters' web sources: a chapter's WGSL, and the ``kernels.json`` beside it that
#: declares the kernels' interface where a chapter has one.
DEMOS = Path(__file__).resolve().parents[2] / "web" / "src" / "demos"

#: numpy dtypes of the scalar types of a kernels.json uniform (4 bytes each, little-endian).
SCALAR_DTYPES = {"u32": "<u4", "f32": "<f4"}

_CL_KERNEL = re.compile(r"__kernel\s+void\s+(\w+)\s*\(([^)]*)\)", re.S)

#: Build options of every oracle kernel: IEEE division and square root (OpenCL allows
#: 2.5 ulp by default), no fast math.
BUILD_OPTIONS = ["-cl-fp32-correctly-rounded-divide-sqrt"]

INSTALL_HINT = (
    "install PoCL beside pyopencl with `pip install pocl-binary-distribution` "
    "(the versions are pinned in validation/requirements.txt)"
)


class PoclNotFound(RuntimeError):
    """No PoCL platform or no PoCL device is visible to pyopencl."""


def pyopencl():
    """The pyopencl module, or :class:`PoclNotFound` with the install hint."""
    try:
        import pyopencl as cl
    except ImportError as e:
        raise PoclNotFound(f"pyopencl is not importable ({e}); `pip install pyopencl` and {INSTALL_HINT}") from e
    return cl


def is_pocl(platform) -> bool:
    """Whether an OpenCL platform is PoCL."""
    name = f"{platform.name} {platform.vendor}".lower()
    return "portable computing language" in name or "pocl" in name


@dataclass
class ClDevice:
    """A PoCL device with its context and a profiling queue."""

    platform: object
    device: object
    context: object
    queue: object

    def describe(self) -> str:
        """One line: device, platform and their versions."""
        d, p = self.device, self.platform
        return f"{d.name.strip()} ({p.name}, {p.version}; {d.version}, {d.max_compute_units} compute units)"

    def info(self) -> dict:
        """The device as a JSON-friendly dict."""
        d, p = self.device, self.platform
        return {
            "platform": p.name,
            "platform_version": p.version,
            "device": d.name.strip(),
            "device_version": d.version,
            "compute_units": d.max_compute_units,
            "global_mem_bytes": d.global_mem_size,
        }

    def build(self, relpath: str):
        """Builds ``kernels-cl/<relpath>`` with :data:`BUILD_OPTIONS`."""
        cl = pyopencl()
        path = KERNELS_CL / relpath
        try:
            source = path.read_text(encoding="utf-8")
        except OSError as e:
            raise FileNotFoundError(f"OpenCL kernel {path}: {e}") from e
        try:
            return cl.Program(self.context, source).build(options=BUILD_OPTIONS)
        except cl.Error as e:
            raise RuntimeError(f"building {path} failed:\n{e}") from e


def find_pocl():
    """The first PoCL platform and its first CPU device; :class:`PoclNotFound` if none."""
    cl = pyopencl()
    try:
        platforms = cl.get_platforms()
    except cl.Error as e:  # no ICD at all
        platforms = []
        detail = f" (get_platforms failed: {e})"
    else:
        detail = ""
    seen = [p.name for p in platforms]
    for platform in platforms:
        if not is_pocl(platform):
            continue
        try:
            devices = platform.get_devices(device_type=cl.device_type.CPU)
        except cl.Error:
            devices = []
        if devices:
            return platform, devices[0]
    raise PoclNotFound(f"no PoCL CPU device among the OpenCL platforms {seen}{detail}: {INSTALL_HINT}")


@cache
def pocl_device() -> ClDevice:
    """The shared PoCL device (context and profiling queue are made once per process)."""
    cl = pyopencl()
    platform, device = find_pocl()
    context = cl.Context([device])
    queue = cl.CommandQueue(context, properties=cl.command_queue_properties.PROFILING_ENABLE)
    return ClDevice(platform, device, context, queue)


@cache
def kernel_interface(demo_id: str) -> dict:
    """``web/src/demos/<demo_id>/kernels.json``: the kernels' interface that the page, the native
    runner and this oracle's host share (the uniform's fields, bindings, passes, ...)."""
    path = DEMOS / demo_id / "kernels.json"
    return json.loads(path.read_text(encoding="utf-8"))


def struct_dtype(fields: Sequence[Mapping]) -> np.dtype:
    """The numpy dtype of a kernels.json uniform: its fields in order, each of its type."""
    try:
        return np.dtype([(f["name"], SCALAR_DTYPES[f["type"]]) for f in fields])
    except KeyError as e:
        raise ValueError(f"kernels.json: a field of unknown type {e} (known: {sorted(SCALAR_DTYPES)})") from None


def pack_struct(fields: Sequence[Mapping], values: Mapping[str, float | int]) -> np.ndarray:
    """The uniform block (a one-element structured array of :func:`struct_dtype`) from name →
    value, walking the declared fields in order. Every field needs a value and every value a
    field (``ValueError`` names the odd one)."""
    names = [f["name"] for f in fields]
    missing = [n for n in names if n not in values]
    unknown = [n for n in values if n not in names]
    if missing or unknown:
        raise ValueError(f"uniform values: missing {missing}, no such field {unknown}")
    block = np.zeros(1, struct_dtype(fields))
    for name in names:
        block[name] = values[name]
    return block


def kernel_args(source: str) -> dict[str, list[str]]:
    """Argument names of each ``__kernel`` of an OpenCL C source (comments removed)."""
    source = re.sub(r"/\*.*?\*/", "", source, flags=re.S)
    source = re.sub(r"//[^\n]*", "", source)
    return {
        name: [re.findall(r"\w+", a)[-1] for a in args.split(",") if a.strip()]
        for name, args in _CL_KERNEL.findall(source)
    }
