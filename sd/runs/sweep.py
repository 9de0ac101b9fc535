r"""Sweeps: many runs of :func:`sd.runs.run.run_simulation` on Dask.

A sweep (:func:`load_sweep`, :func:`run_sweep`, ``sdfiber sweep SWEEP.toml``) is a list
of such runs built from a base config and overrides, run on Dask (a ``LocalCluster``
of single-threaded worker processes by default, or an existing scheduler).  Runs whose
folder has the marker are skipped and unfinished ones resume from their checkpoint, so
a sweep killed midway and restarted loses nothing and redoes nothing.

Sweep file::

    base = "dilute_fibers.toml"      # the base config (path relative to this file), or a
                                     # [base] table holding a whole config
    folder = "sweeps/phi"            # runs go to FOLDER/<run name> [sweeps/<file stem>]
    [overrides]                      # dotted keys set in every run
    "time.t_end" = 20.0
    [grid]                           # the Cartesian product of these lists
    "suspension.areal_fraction" = [0.05, 0.1]
    seed = [1, 2]
    [[runs]]                         # and/or explicit runs (overrides; "name" optional)
    name = "spheres"
    "suspension.aspect_ratio" = 1
"""

from __future__ import annotations

import itertools
import json
import math
import os
import re
import time
import uuid
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from sd.dynamics.integrate import (
    CheckpointWarning,
)
from sd.runs.config import RunConfig, apply_overrides, config_from_dict
from sd.runs.run import (
    SCHEDULER_TIMEOUT,
    WORKER_ENV,
    _version,
    atomic_write_text,
    is_complete,
    run_simulation,
)

__all__ = ["Sweep", "SweepRun", "load_sweep", "run_sweep", "sweep_from_dict", "summarise"]


# ----------------------------------------------------------------------------------------
# Sweeps
# ----------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SweepRun:
    """One run of a sweep: its ``name``, ``folder``, the ``overrides`` applied to the base
    config and the resulting config ``data`` (a parsed-TOML dict, validated)."""

    name: str
    folder: Path
    overrides: dict
    data: dict
    source: str | None = None

    def config(self) -> RunConfig:
        """The validated :class:`RunConfig`."""
        return config_from_dict(self.data, source=self.source)


@dataclass(frozen=True)
class Sweep:
    """A list of independent runs (see the module docstring for the file format)."""

    runs: tuple[SweepRun, ...]
    folder: Path
    source: str | None = None


_SWEEP_KEYS = ("base", "folder", "grid", "runs", "overrides")


def _slug(v: Any) -> str:
    s = "-".join(str(x) for x in v) if isinstance(v, (list, tuple)) else str(v)
    return re.sub(r"[^A-Za-z0-9.+-]", "_", s)


def sweep_from_dict(doc: dict, root: Path = Path("."), source: str | None = None) -> Sweep:
    """Validate a parsed sweep file; every run's config is validated too."""
    from sd.runs.config import _flatten, read_toml

    where = f"{source}: " if source else ""
    unknown = sorted(set(doc) - set(_SWEEP_KEYS))
    if unknown:
        raise ValueError(f"{where}{unknown[0]}: unknown key; allowed: {', '.join(_SWEEP_KEYS)}")
    if "base" not in doc:
        raise ValueError(f"{where}base is required: a config file name or a [base] table")
    base = doc["base"]
    base_source = source
    if isinstance(base, str):
        p = root / base
        try:
            base = read_toml(p)
        except ValueError as exc:
            raise ValueError(f"{where}base: {exc}") from None
        base_source = str(p)
    elif not isinstance(base, dict):
        raise ValueError(f"{where}base must be a file name or a table, got {base!r}")
    folder = doc.get("folder", f"sweeps/{Path(source).stem if source else 'sweep'}")
    if not isinstance(folder, str):
        raise ValueError(f"{where}folder must be a string, got {folder!r}")
    fixed = doc.get("overrides", {})
    grid = doc.get("grid", {})
    explicit = doc.get("runs", [])
    if not isinstance(fixed, dict):
        raise ValueError(f"{where}overrides must be a table, got {fixed!r}")
    if not isinstance(grid, dict):
        raise ValueError(f"{where}grid must be a table of lists, got {grid!r}")
    if not isinstance(explicit, list) or not all(isinstance(r, dict) for r in explicit):
        raise ValueError(f"{where}runs must be an array of tables ([[runs]])")
    grid = _flatten(grid)
    for k, v in grid.items():
        if not isinstance(v, list) or not v:
            raise ValueError(f"{where}grid.{k} must be a non-empty list of values, got {v!r}")
    combos: list[tuple[str | None, dict]] = []
    if grid:
        keys = list(grid)
        leaves = [k.split(".")[-1] for k in keys]
        labels = [leaf if leaves.count(leaf) == 1 else k for k, leaf in zip(keys, leaves,
                                                                            strict=True)]
        for values in itertools.product(*(grid[k] for k in keys)):
            combos.append(("__".join(f"{lab}-{_slug(v)}" for lab, v in
                                     zip(labels, values, strict=True)),
                           dict(zip(keys, values, strict=True))))
    for i, r in enumerate(explicit):
        r = dict(r)
        name = r.pop("name", None)
        if name is not None and not isinstance(name, str):
            raise ValueError(f"{where}runs[{i}].name must be a string, got {name!r}")
        combos.append((_slug(name) if name else f"run-{i:03d}", _flatten(r)))
    if not combos:
        combos.append(("base", {}))
    runs = []
    seen: set[str] = set()
    for name, over in combos:
        if name in seen:
            raise ValueError(f"{where}two runs are named {name!r}; give the [[runs]] names")
        seen.add(name)
        run_folder = Path(folder) / name
        merged = dict(_flatten(fixed), **over)
        data = apply_overrides(base, dict(merged, **{"output.folder": str(run_folder)}))
        try:
            config_from_dict(data, source=base_source)
        except ValueError as exc:
            raise ValueError(f"{where}run {name}: {exc}") from None
        runs.append(SweepRun(name, run_folder, merged, data, base_source))
    return Sweep(tuple(runs), Path(folder), source)


def load_sweep(path: str | Path) -> Sweep:
    """Read and validate a sweep file (TOML)."""
    from sd.runs.config import read_toml

    p = Path(path)
    doc = read_toml(p, "sweep")
    return sweep_from_dict(doc, root=p.parent, source=str(p))


def _run_one(data: dict, source: str | None, worker: bool = True) -> dict:
    """Worker task: run (or resume) one sweep run; never raises (status "failed").

    ``worker=False`` (runs in the calling process): leave its environment and thread
    pools alone (a NUMBA_NUM_THREADS set after numba started breaks later compilations).
    """
    if worker:
        for k, v in WORKER_ENV.items():
            os.environ.setdefault(k, v)
        try:
            import numba

            numba.set_num_threads(1)
        except Exception:  # pragma: no cover - numba missing or thread pool fixed
            pass
    w0 = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", CheckpointWarning)
        try:
            cfg = config_from_dict(data, source=source)
            res = run_simulation(cfg, resume=True, progress=False)
            out = {"folder": str(res.folder), "status": res.status, "message": res.message}
        except Exception as exc:  # a bad run must not take the sweep down
            out = {"folder": str(data.get("output", {}).get("folder")), "status": "failed",
                   "message": f"{type(exc).__name__}: {exc}"}
    # a checkpoint fallback happened in the worker: say so in the result
    out["warnings"] = [str(w.message) for w in caught if issubclass(w.category,
                                                                    CheckpointWarning)]
    out["wall_time"] = time.perf_counter() - w0
    return out


def run_sweep(
    sweep: Sweep,
    scheduler: str | None = None,
    n_workers: int | None = None,
    echo: Callable[[str], None] | None = print,
    connect_timeout: float = SCHEDULER_TIMEOUT,
) -> list[dict]:
    """Run every unfinished run of ``sweep``; returns one result dict per run.

    ``scheduler``: None starts a Dask ``LocalCluster`` on this machine (``n_workers``
    processes, default the number of cores, one thread each, with :data:`WORKER_ENV`);
    an address (``tcp://host:8786``) uses that cluster (a scheduler that does not
    answer within ``connect_timeout`` seconds, :data:`SCHEDULER_TIMEOUT` by default, is a
    ``ValueError`` naming the address); ``"threads"`` an in-process
    Dask cluster (one worker thread; for tests); ``"sync"`` runs in this process
    without Dask.  Runs whose folder has the completion marker are skipped (a marker of
    another config is a ``ValueError`` before anything starts); unfinished runs resume
    from their checkpoints.  Results: ``name``, ``folder``, ``status`` ("complete",
    "skipped", "failed", ...), ``message``, ``wall_time`` and ``warnings`` (checkpoint
    fallbacks, :func:`sd.dynamics.integrate.load_checkpoint`).
    """
    if scheduler is not None and not isinstance(scheduler, str):
        raise ValueError(f"scheduler must be None, 'sync', 'threads' or a Dask scheduler "
                         f"address such as tcp://host:8786, got {scheduler!r}")
    if (isinstance(connect_timeout, bool) or not isinstance(connect_timeout, (int, float))
            or not connect_timeout > 0 or not math.isfinite(connect_timeout)):
        raise ValueError(f"connect_timeout must be a number of seconds > 0, got "
                         f"{connect_timeout!r}")
    say = echo or (lambda s: None)
    sweep.folder.mkdir(parents=True, exist_ok=True)
    atomic_write_text(sweep.folder / "sweep.json", json.dumps(
        {"source": sweep.source, "sdfiber_version": _version(),
         "runs": [{"name": r.name, "folder": str(r.folder), "overrides": r.overrides}
                  for r in sweep.runs]}, indent=2, sort_keys=True, default=str))
    results: dict[str, dict] = {}
    pending = []
    for r in sweep.runs:
        if is_complete(r.folder, r.config()):
            results[r.name] = {"name": r.name, "folder": str(r.folder), "status": "skipped",
                               "message": "already complete", "wall_time": 0.0,
                               "warnings": []}
        else:
            pending.append(r)
    say(f"sweep: {len(sweep.runs)} runs, {len(sweep.runs) - len(pending)} already complete, "
        f"{len(pending)} to run")
    if pending and scheduler == "sync":
        for r in pending:
            results[r.name] = dict(_run_one(r.data, r.source, worker=False), name=r.name)
            say(f"  {r.name}: {results[r.name]['status']}")
    elif pending:
        from dask.distributed import Client, LocalCluster, as_completed

        cluster = None
        if scheduler is None:
            n = n_workers or os.cpu_count() or 1
            cluster = LocalCluster(n_workers=min(n, len(pending)), threads_per_worker=1,
                                   processes=True, env=dict(WORKER_ENV),
                                   dashboard_address=None)
            client = Client(cluster)
        elif scheduler == "threads":
            cluster = LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                   dashboard_address=None)
            client = Client(cluster)
        else:
            try:
                client = Client(scheduler, timeout=connect_timeout)
            except (ValueError, TypeError) as exc:  # not an address Dask can parse
                raise ValueError(
                    f"--scheduler {scheduler}: not a Dask scheduler address "
                    f"({type(exc).__name__}: {exc}); give tcp://HOST:PORT of a running "
                    "`dask scheduler`, 'sync' to run in this process, or leave --scheduler "
                    "out for a LocalCluster on this machine. No run was started"
                ) from None
            except (OSError, TimeoutError) as exc:
                raise ValueError(
                    f"--scheduler {scheduler}: no Dask scheduler answered there within "
                    f"{connect_timeout:g} s ({type(exc).__name__}: {exc}); check the address "
                    "(tcp://HOST:PORT of a running `dask scheduler`), or leave --scheduler "
                    "out for a LocalCluster on this machine. No run was started"
                ) from None
        try:
            futures = client.map(_run_one, [r.data for r in pending],
                                 [r.source for r in pending],
                                 key=[f"sdfiber-{r.name}-{uuid.uuid4().hex[:8]}"
                                      for r in pending], pure=False)
            name_of = {f.key: r.name for f, r in zip(futures, pending, strict=True)}
            for fut in as_completed(futures):
                name = name_of[fut.key]
                try:
                    res = fut.result()
                except Exception as exc:  # the worker died, etc.
                    res = {"folder": "", "status": "failed", "warnings": [],
                           "message": f"{type(exc).__name__}: {exc}", "wall_time": math.nan}
                results[name] = dict(res, name=name)
                say(f"  {name}: {res['status']} ({res['wall_time']:.1f} s)")
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    return [results[r.name] for r in sweep.runs]


def summarise(results: list[dict]) -> tuple[int, str]:
    """(exit status, summary line): 1 if any run failed or is unfinished, else 0."""
    counts: dict[str, int] = {}
    for r in results:
        counts[r["status"]] = counts.get(r["status"], 0) + 1
    bad = sum(v for k, v in counts.items() if k not in ("complete", "skipped",
                                                           "already-complete"))
    line = ", ".join(f"{v} {k}" for k, v in sorted(counts.items()))
    return (1 if bad else 0), line

