"""Pantin's oracle: OpenCL ports of the WGSL kernels run on PoCL, numpy references, pytest.

One package per chapter id, its tests beside it: ``integrators``, ``collisions``, ``cloth``,
``shallow_water``, ``mocap``, ``ragdoll``; what several chapters share is in ``common`` (the
PoCL device, the native CLI, the kernel-port and device tests).

Run ``python -m validation --help`` for the command line, ``python -m pytest validation -q``
for the tests.
"""
