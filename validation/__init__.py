"""Pantin's oracle: OpenCL ports of the WGSL kernels run on PoCL, numpy references, pytest.

Run ``python -m validation --help`` for the command line, ``python -m pytest validation -q``
for the tests.
"""
