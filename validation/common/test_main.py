"""The oracle's command line (``python -m validation``): every command is named by chapter id,
and every old name still works as an alias of the same command. No device is needed: these
tests parse arguments and print help only."""

from __future__ import annotations

import subprocess
import sys

import pytest

from validation import __main__ as cli
from validation.common import ROOT

#: (new spelling, old spelling, the arguments both need) for each renamed command
RENAMED = [
    (["integrators"], ["sweep"], ["--out", "o"]),
    (["shallow_water"], ["water"], ["--scenario", "s.json", "--out", "o"]),
    (["ragdoll", "bench"], ["ragdoll-bench"], ["--describe", "d.json"]),
]


@pytest.mark.parametrize("new, old, rest", RENAMED, ids=lambda v: " ".join(v) if isinstance(v, list) else v)
def test_old_command_names_are_aliases_of_the_chapter_ids(new, old, rest):
    ap = cli.parser()
    a, b = ap.parse_args(new + rest), ap.parse_args(old + rest)
    assert a.func is b.func
    assert {k: v for k, v in vars(a).items() if k != "command"} == {
        k: v for k, v in vars(b).items() if k != "command"
    } | ({"ragdoll_command": "bench"} if new == ["ragdoll", "bench"] else {})


def test_a_bad_method_name_is_a_usage_error(capsys):
    with pytest.raises(SystemExit) as e:
        cli.main(["integrators", "--method", "leapfrog", "--out", "o"])
    assert e.value.code == 2
    assert "unknown method 'leapfrog'" in capsys.readouterr().err


@pytest.mark.parametrize(
    "argv",
    [
        ["-m", "validation", "--help"],
        ["-m", "validation", "ragdoll", "bench", "--help"],
        ["-m", "validation.shallow_water.bench", "--help"],
    ],
    ids=lambda a: " ".join(a[1:]),
)
def test_entry_points_run_from_the_repository_root(argv):
    r = subprocess.run([sys.executable, *argv], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "usage:" in r.stdout
