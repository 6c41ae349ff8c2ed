"""The native CLI (`pantin`) that the chapters' tests run, shared by the oracle's tests."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def pantin_cli() -> Path:
    """The native CLI the tests compare against: the newer of target/release and target/debug."""
    exes = [ROOT / "target" / prof / "pantin" for prof in ("release", "debug")]
    exes = [e for e in exes if e.exists()]
    if exes:
        return max(exes, key=lambda e: e.stat().st_mtime)
    pytest.fail("target/debug/pantin is missing: run `cargo build --bin pantin`", pytrace=False)
