"""Runs as data: TOML configurations, restartable runs and Dask sweeps (:mod:`sd.runs.run`),
the time series and the trajectory observables (rotation period, half turns)."""

from typing import Any


def __getattr__(name: str) -> Any:
    """The historical ``sd.runs.X`` names (``sd.runs`` was one module): :mod:`sd.runs.run`'s
    and :mod:`sd.runs.sweep`'s,
    imported on first use so that ``import sd.runs.config`` stays light."""
    import importlib

    for mod in ("sd.runs.run", "sd.runs.sweep"):
        m = importlib.import_module(mod)
        if name in m.__all__ or name == "CHECKPOINT_BAD":
            return getattr(m, name)
    raise AttributeError(f"module 'sd.runs' has no attribute {name!r}")
