"""What several chapters of the oracle share: the PoCL device (:mod:`.cl`), the native CLI
runner (:mod:`.pantin`) and the repository root; its tests check the device and that every
WGSL compute kernel has its OpenCL port."""

from __future__ import annotations

from pathlib import Path

#: The repository root (validation/common/ is two levels below it).
ROOT = Path(__file__).resolve().parents[2]
