"""pytest set-up of the oracle: import path, the PoCL device fixture, a summary of numbers."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

# `validation` is imported as a package from the repository root, whatever the cwd.
ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from validation.common import cl as vcl  # noqa: E402

_REPORT = pytest.StashKey[list]()


def pytest_configure(config):
    config.stash[_REPORT] = []


@pytest.fixture(scope="session")
def pocl() -> vcl.ClDevice:
    """The PoCL CPU device. Missing PoCL fails the test that needs it; it never skips."""
    try:
        return vcl.pocl_device()
    except vcl.PoclNotFound as e:
        pytest.fail(str(e), pytrace=False)


@pytest.fixture
def report(request):
    """``report(line)`` adds a line to the numbers printed at the end of the run."""
    return request.config.stash[_REPORT].append


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    lines = config.stash.get(_REPORT, [])
    if lines:
        terminalreporter.section("oracle numbers")
        for line in lines:
            terminalreporter.write_line(line)
