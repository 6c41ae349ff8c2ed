"""The oracle's device: PoCL's CPU device must be there (a missing one fails, never skips)."""

import pytest

from validation.common import cl as vcl


def test_pocl_cpu_device_is_found(pocl, report):
    cl = vcl.pyopencl()
    assert vcl.is_pocl(pocl.platform), pocl.platform.name
    assert pocl.device.type & cl.device_type.CPU
    report(f"OpenCL device: {pocl.describe()}")


def test_missing_pocl_is_an_error_with_the_install_hint(monkeypatch):
    cl = vcl.pyopencl()
    monkeypatch.setattr(cl, "get_platforms", lambda: [])
    with pytest.raises(vcl.PoclNotFound, match="pip install pocl-binary-distribution"):
        vcl.find_pocl()


def test_a_broken_kernel_is_a_build_error_naming_the_file(pocl, tmp_path, monkeypatch):
    (tmp_path / "broken.cl").write_text("__kernel void k(__global float* a) { a[0] = b; }\n")
    monkeypatch.setattr(vcl, "KERNELS_CL", tmp_path)
    with pytest.raises(RuntimeError, match="broken.cl"):
        pocl.build("broken.cl")
