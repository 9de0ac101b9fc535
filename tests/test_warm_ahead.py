"""The main job's compile-ahead helper (benchmarks.warm_ahead): when it starts, where it
stops, and that it leaves nothing behind."""

from __future__ import annotations

from pathlib import Path

from benchmarks import warm_ahead as wa


def test_helper_is_not_started_when_it_cannot_help(tmp_path: Path, monkeypatch) -> None:
    progress = tmp_path / "p"
    assert wa.start(["only_one"], progress) is None
    monkeypatch.setenv(wa.ENV_SWITCH, "0")
    assert wa.start(["a", "b"], progress) is None


def test_helper_stops_where_the_main_process_is(tmp_path: Path, monkeypatch) -> None:
    """It walks the cases backwards and stops at the first the main process has started;
    unknown names are skipped; nothing is run here (the main process is 'at' case 2 of 2,
    or the names are unknown)."""
    import benchmarks.runner as runner

    ran: list[str] = []
    monkeypatch.setattr(runner, "run_case", lambda case, ctx: ran.append(case.name))
    progress = tmp_path / "p"
    wa.mark(progress, 2)
    assert wa.main([str(progress), "quick", "jeffery_unbounded", "ewald_hasimoto"]) == 0
    assert ran == []
    wa.mark(progress, 1)
    assert wa.main([str(progress), "quick", "jeffery_unbounded", "ewald_hasimoto"]) == 0
    assert ran == ["ewald_hasimoto"]
    assert wa.main([str(progress), "quick", "no_such_case", "nor_this"]) == 0
    wa.stop(None, progress)
    assert not progress.exists()
