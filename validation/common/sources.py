"""Reading the project's sources from the oracle's layout tests."""

from __future__ import annotations

import re

from . import ROOT

CORE_SRC = ROOT / "core-rs" / "src"


def rust_struct_body(name: str) -> str:
    """The body (between the braces) of ``pub struct <name> {...}`` in core-rs/src, wherever the
    chapter's module keeps it; exactly one file may define it."""
    pat = re.compile(rf"pub struct {re.escape(name)} \{{(.*?)\n\}}", re.S)
    hits = [(p, m) for p in sorted(CORE_SRC.rglob("*.rs")) for m in [pat.search(p.read_text(encoding="utf-8"))] if m]
    where = [str(p.relative_to(ROOT)) for p, _ in hits]
    assert len(hits) == 1, f"`pub struct {name}` should be defined once under core-rs/src, found in {where}"
    return hits[0][1].group(1)
