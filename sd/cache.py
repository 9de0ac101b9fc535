"""On-disk caches keyed by the source that computes them.

Some tables are too slow to compute at every start (the two-sphere series coefficients of
:mod:`sd.nearfield.resistance_functions`, ~20 s; the sphere-plane table of
:mod:`sd.nearfield.sphere_plane`,
~125 bispherical solves), so they are written once to ``.npz`` files.  A cache keyed by a
hand-bumped version number hides an edit of the code behind it: with a warm cache, a mutated
solver still passes every check that reads the table.  Hence the DEVELOPERS standard
"Caches are keyed by the source that computes them": :func:`source_key` hashes (sha256) the
*text* of the whole module files that compute the data (read from the ``.py`` file, not the
bytecode; list every ``sd`` module the computation imports from), this module's own text (it
fixes the file format), and the inputs (table sizes, grids, tolerances, library versions).
The key is part of the file name (:func:`cache_file`), so any edit of that source, or any
change of an input, gives a new file and a recomputation; it is never hidden.

Files live in ``sd/__pycache__/`` or in ``$SDFIBER_CACHE_DIR`` when that is set;
``SDFIBER_NO_COEFF_CACHE`` (any non-empty value) turns the disk caches off.  Files of other
keys are left in place (a folder shared by several checkouts would otherwise thrash); they
are small and can be deleted at any time.  :func:`load_arrays` treats an unreadable file as a
miss, and callers validate shapes and finiteness, so a corrupt file is recomputed and
overwritten, never trusted; :func:`save_arrays` writes atomically (temp file + rename).
"""

from __future__ import annotations

import hashlib
import inspect
import json
import os
import tempfile
import types
import zipfile
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["KEY_LENGTH", "cache_dir", "cache_file", "load_arrays", "save_arrays", "source_key"]

#: hex digits of the sha256 kept in a key (64 bits: collisions are not a concern here)
KEY_LENGTH = 16


def _source_path(obj: types.ModuleType | Callable[..., Any] | str | os.PathLike) -> Path:
    if isinstance(obj, (str, os.PathLike)):
        return Path(obj)
    src = inspect.getsourcefile(obj)
    if src is None:
        raise ValueError(f"no source file for {obj!r}")
    return Path(src)


def _encode(value: Any) -> Any:
    """JSON stand-in for values json cannot write (arrays go in by dtype, shape and hash)."""
    if isinstance(value, np.ndarray):
        a = np.ascontiguousarray(value)
        return {"dtype": a.dtype.str, "shape": list(a.shape),
                "sha256": hashlib.sha256(a.tobytes()).hexdigest()}
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, (set, frozenset)):
        return sorted(value)
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"cannot key an input of type {type(value).__name__}: {value!r}")


def source_key(
    *sources: types.ModuleType | Callable[..., Any] | str | os.PathLike,
    inputs: Mapping[str, Any] | None = None,
) -> str:
    """Short sha256 hex key of the source files of ``sources`` and of ``inputs``.

    Each source (a module, a function or class defined in a module, or a path) stands for its
    whole ``.py`` file, read from disk: pass every module whose code computes the cached data.
    This module's file is always included.  ``inputs`` (str keys; values json can write, numpy
    scalars or arrays) is serialised with sorted keys, so equal inputs give equal keys in any
    process.  Only the text matters: the key does not depend on where the files lie.
    """
    paths = {_source_path(s).resolve() for s in sources}
    paths.add(Path(__file__).resolve())
    h = hashlib.sha256()
    for p in sorted(paths, key=lambda q: (q.name, str(q))):
        data = p.read_bytes()
        h.update(f"{p.name}\0{len(data)}\0".encode())
        h.update(data)
    h.update(json.dumps(dict(inputs or {}), sort_keys=True, default=_encode).encode())
    return h.hexdigest()[:KEY_LENGTH]


def cache_dir() -> Path | None:
    """Folder of the disk caches: ``$SDFIBER_CACHE_DIR``, else ``sd/__pycache__``; ``None``
    when ``SDFIBER_NO_COEFF_CACHE`` is set (caches off)."""
    if os.environ.get("SDFIBER_NO_COEFF_CACHE"):
        return None
    env = os.environ.get("SDFIBER_CACHE_DIR")
    return Path(env) if env else Path(__file__).resolve().parent / "__pycache__"


def cache_file(stem: str, key: str) -> Path | None:
    """Path ``<cache_dir>/<stem>-<key>.npz`` (``None`` when caches are off)."""
    d = cache_dir()
    return None if d is None else d / f"{stem}-{key}.npz"


def load_arrays(path: Path | None, names: tuple[str, ...]) -> dict[str, np.ndarray] | None:
    """The arrays ``names`` of the ``.npz`` file ``path``, or ``None`` on a miss.

    A missing, unreadable or truncated file, or one that lacks a name, is a miss (the caller
    recomputes and overwrites it).  Pickled objects are refused.  The caller still checks
    shapes and values.
    """
    if path is None or not path.is_file():
        return None
    try:
        with np.load(path, allow_pickle=False) as z:
            return {n: np.array(z[n]) for n in names}
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile):
        return None


def save_arrays(path: Path | None, **arrays: np.ndarray) -> None:
    """Write ``arrays`` to the ``.npz`` file ``path`` atomically (temp file in the same
    folder, then rename); a folder that cannot be written is skipped silently."""
    if path is None:
        return
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=".tmp", dir=path.parent)
        with os.fdopen(fd, "wb") as f:
            np.savez(f, **arrays)
        os.replace(tmp, path)
        tmp = None
    except OSError:
        pass
    finally:
        if tmp is not None:
            try:
                os.unlink(tmp)
            except OSError:
                pass
