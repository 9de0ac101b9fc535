"""Compile ahead: a helper process that runs a suite's cases from the last one backwards,
its results discarded, while the main process runs them forwards.

On a fresh clone most of the quick suite's wall time is numba compiling kernels the first
time a case calls them (≈ 180 of 240 s on two cores); the compiler is single-threaded.
The helper compiles the later cases' kernels on the second core, and numba caches them on
disk (atomic writes, keyed by the source: ``numba.core.caching``), so when the main process
reaches those cases it loads them.  The helper stops at the first case the main process has
already started (a progress file), so the two never run the same case twice, and it runs
with one numba/BLAS thread so it takes one core.  Results, checks and their outcomes are the
main process's only; the helper changes nothing but the caches, which hold the same compiled
code either way.  Timings of the main process are noisier while the helper runs; timings
are information outside the perf suite, and the perf suite does not use the helper.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

__all__ = ["start", "stop", "mark", "main"]

#: set to "0" to run the main job without the helper
ENV_SWITCH = "SDFIBER_WARM_AHEAD"


def start(names: list[str], progress: Path, suite: str = "quick") -> subprocess.Popen | None:
    """Start the helper for the cases ``names`` (in run order) of ``suite``; None when it
    cannot help (one case, one core) or is switched off (``SDFIBER_WARM_AHEAD=0``)."""
    if len(names) < 2 or (os.cpu_count() or 1) < 2 or os.environ.get(ENV_SWITCH) == "0":
        return None
    mark(progress, 0)
    env = dict(os.environ, NUMBA_NUM_THREADS="1", OMP_NUM_THREADS="1",
               OPENBLAS_NUM_THREADS="1", MKL_NUM_THREADS="1", **{ENV_SWITCH: "0"})
    cmd = [sys.executable, "-m", "benchmarks.warm_ahead", str(progress), suite, *names]
    try:
        return subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                env=env, start_new_session=True)
    except OSError:
        return None


def mark(progress: Path, index: int) -> None:
    """Record that the main process starts case ``index`` (1-based run order)."""
    try:
        tmp = progress.with_suffix(".tmp")
        tmp.write_text(str(index))
        os.replace(tmp, progress)
    except OSError:
        pass


def _main_at(progress: Path) -> int:
    try:
        return int(progress.read_text().strip() or 0)
    except (OSError, ValueError):
        return 10**9  # no progress file: the main process is gone, stop


def stop(proc: subprocess.Popen | None, progress: Path) -> None:
    """End the helper (its whole process group) and remove the progress file."""
    if proc is not None and proc.poll() is None:
        try:
            os.killpg(proc.pid, signal.SIGTERM)
            proc.wait(timeout=10)
        except (OSError, subprocess.TimeoutExpired):
            proc.kill()
    try:
        progress.unlink()
    except OSError:
        pass


def main(argv: list[str] | None = None) -> int:
    """The helper: ``python -m benchmarks.warm_ahead PROGRESS SUITE NAME…`` runs the named
    cases from the last backwards until it reaches one the main process has started."""
    from benchmarks.registry import RunContext, load_cases
    from benchmarks.runner import run_case

    args = sys.argv[1:] if argv is None else argv
    progress, suite, names = Path(args[0]), args[1], args[2:]
    cases = load_cases()
    ctx = RunContext(suite=suite, verbose=False)
    for j in range(len(names), 0, -1):
        if _main_at(progress) >= j:
            break
        case = cases.get(names[j - 1])
        if case is None:
            continue
        try:
            run_case(case, ctx)
        except BaseException:  # noqa: BLE001  (the helper's results are discarded)
            continue
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
