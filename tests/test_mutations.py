"""The mutation runner (benchmarks/mutate.py, issue 16 §3).

The fast test keeps the mutation list from rotting: every anchor must still match exactly
one source line, so a refactor that moves a mutated line fails here, not silently in the
long run.  The slow test runs one mutation end to end on a scratch copy and requires that
the quick suite catches it (the full table: ``sdfiber bench mutate --out DIR``).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from benchmarks import mutate


def test_every_anchor_matches_one_line() -> None:
    assert len(mutate.MUTATIONS) >= 20
    names = [m.name for m in mutate.MUTATIONS]
    assert len(set(names)) == len(names)
    for m in mutate.MUTATIONS:
        assert mutate.check_anchor(m) >= 1, m.name  # a line number; raises unless unique


def test_apply_mutation_changes_exactly_one_line(tmp_path: Path) -> None:
    m = mutate.MUTATIONS[0]
    mutate.copy_tree(tmp_path)
    before = (tmp_path / m.file).read_text().splitlines()
    mutate.apply_mutation(m, tmp_path)
    after = (tmp_path / m.file).read_text().splitlines()
    assert len(before) == len(after)
    assert sum(a != b for a, b in zip(before, after, strict=True)) == 1


def test_cli_lists_and_checks(capsys: pytest.CaptureFixture[str]) -> None:
    from sdfiber_cli import main

    assert main(["bench", "mutate", "--list"]) == 0
    assert "blake_pair_s3_sign" in capsys.readouterr().out
    assert main(["bench", "mutate", "--only", "no_such_mutation"]) == 2


@pytest.mark.slow
def test_a_mutation_is_caught(tmp_path: Path) -> None:
    """The sphere-plane Ts × 1.003 mutation (issue 16: it once passed) must fail the quick
    suite; run on the cases that guard it, fastest first."""
    rc = mutate.main(["--only", "sphere_plane_Ts_scale", "--out", str(tmp_path)])
    doc = json.loads((tmp_path / "mutations.json").read_text())
    rec = doc["records"][0]
    assert rc == 0 and rec["outcome"] in mutate.CAUGHT, rec
