"""The disk caches notice edits of the code that computes them (:mod:`sd.cache`).

The mutation this guards against: with a warm cache keyed by a version number, an edit of
``sd/nearfield/sphere_plane.py`` passed the sphere-plane benchmark, because the table was read from
the old file.  Here the ``sd`` package is copied to a temporary folder, a numeric literal of
the computing code is edited there for real, and fresh interpreters (``PYTHONPATH`` = the
copy, one shared ``SDFIBER_CACHE_DIR``) show that the edited module recomputes.

To stay fast the subprocesses run with ``NUMBA_DISABLE_JIT=1`` (no compilation in the
copy), the two-sphere coefficients at kmax = 12 and the sphere-plane table on 5 nodes
(``_table_nodes`` replaced in the subprocess: the nodes are part of the key).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import sd.nearfield.resistance_functions as rf
import sd.nearfield.sphere_plane as sp
from sd import cache

ROOT = Path(__file__).resolve().parent.parent

# one numeric literal in the code each cache computes from (each must occur exactly once)
RF_EDIT = ("xg = _series_from(Pxa, 2, kmax, 0.75)", "xg = _series_from(Pxa, 2, kmax, 0.7501)")
SP_EDIT = ("fx[0] / (6 * math.pi), ty[0]", "fx[0] / (6.01 * math.pi), ty[0]")

_SCRIPT = """
import json, sys
import numpy as np
import sd.nearfield.resistance_functions as rf
import sd.nearfield.sphere_plane as sp

sp._table_nodes = lambda: np.linspace(-3.0, 0.0, 5)   # small table, fast build
def _recomputed(*args, **kwargs):
    raise AssertionError("recomputed although the cache should be warm")
if "rf" in sys.argv[1:]:
    rf._compute_coefficients = _recomputed
if "sp" in sys.argv[1:]:
    sp._build_table = _recomputed
c = rf.coefficients(12)
f = sp.resistance(0.5)[0]
print(json.dumps({
    "rf_file": rf._cache_path(12).name,
    "sp_file": sp._cache_path(sp._table_nodes()).name,
    "rf_xg": float(np.abs(c[10]).sum()), "rf_xa": float(np.abs(c[0]).sum()),
    "sp_ft": float(f[0]), "sp_fn": float(f[6]),
    "sd_file": sp.__file__,
}))
"""


def _edit(path: Path, old: str, new: str) -> None:
    text = path.read_text(encoding="utf-8")
    assert text.count(old) == 1, f"{old!r} not found once in {path.name}: update the test"
    path.write_text(text.replace(old, new), encoding="utf-8")


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict:
    """Four fresh interpreters on one copy of sd and one cache folder:

    cold (fills the cache), warm (must read it: computing raises), rf (resistance_functions
    edited; sphere_plane must still read the cache), sp (resistance_functions restored,
    sphere_plane edited; resistance_functions must read the cache).
    """
    tmp = tmp_path_factory.mktemp("cache")
    src = tmp / "src"
    shutil.copytree(ROOT / "sd", src / "sd", ignore=shutil.ignore_patterns("__pycache__"))
    env = dict(os.environ, PYTHONPATH=str(src), SDFIBER_CACHE_DIR=str(tmp / "cache"),
               NUMBA_DISABLE_JIT="1")
    env.pop("SDFIBER_NO_COEFF_CACHE", None)

    def run(*hits: str) -> dict:
        out = subprocess.run([sys.executable, "-c", _SCRIPT, *hits], cwd=tmp, env=env,
                             capture_output=True, text=True, timeout=300)
        assert out.returncode == 0, out.stderr[-3000:]
        return json.loads(out.stdout.strip().splitlines()[-1])

    rf_path = src / "sd" / "nearfield" / "resistance_functions.py"
    sp_path = src / "sd" / "nearfield" / "sphere_plane.py"
    rf_text = rf_path.read_text(encoding="utf-8")
    res = {"cold": run(), "warm": run("rf", "sp")}
    _edit(rf_path, *RF_EDIT)
    res["rf"] = run("sp")
    rf_path.write_text(rf_text, encoding="utf-8")
    _edit(sp_path, *SP_EDIT)
    res["sp"] = run("rf")
    res["files"] = sorted(p.name for p in (tmp / "cache").iterdir())
    res["src"] = str(src)
    return res


def test_subprocess_uses_the_copy(runs: dict) -> None:
    """The subprocesses import the edited copy, not this checkout."""
    assert all(Path(runs[k]["sd_file"]).is_relative_to(runs["src"])
               for k in ("cold", "warm", "rf", "sp"))


def test_unchanged_source_reads_the_warm_cache(runs: dict) -> None:
    """Same source, new process: same keys and values, and no recomputation (the warm run
    replaces the computing functions by one that raises)."""
    cold, warm = runs["cold"], runs["warm"]
    assert warm == cold
    assert runs["files"].count(cold["rf_file"]) == 1
    assert runs["files"].count(cold["sp_file"]) == 1


def test_edit_of_resistance_functions_recomputes(runs: dict) -> None:
    """Editing a literal of ``_compute_coefficients`` gives a new key (file) and the new
    value; the untouched sphere-plane cache is still read."""
    cold, edited = runs["cold"], runs["rf"]
    assert edited["rf_file"] != cold["rf_file"]
    assert edited["rf_file"] in runs["files"]
    assert edited["rf_xg"] == pytest.approx(cold["rf_xg"] * 0.7501 / 0.75, rel=1e-12)
    assert edited["rf_xa"] == cold["rf_xa"]
    assert (edited["sp_file"], edited["sp_ft"]) == (cold["sp_file"], cold["sp_ft"])


def test_edit_of_sphere_plane_recomputes(runs: dict) -> None:
    """Editing a literal of the bispherical solver (``exact_m1``) gives a new key (file) and
    a changed table; the two-sphere cache (source restored) is read again."""
    cold, edited = runs["cold"], runs["sp"]
    assert edited["sp_file"] != cold["sp_file"]
    assert edited["sp_file"] in runs["files"]
    assert abs(edited["sp_ft"] / cold["sp_ft"] - 1.0) > 1e-4   # Ft regular part rescaled
    assert edited["sp_fn"] == pytest.approx(cold["sp_fn"], rel=1e-12)  # Fn: other code
    assert (edited["rf_file"], edited["rf_xg"]) == (cold["rf_file"], cold["rf_xg"])
    assert len(runs["files"]) == 4  # stale keys are left in place, none overwritten


def test_key_is_stable_and_location_free(runs: dict) -> None:
    """This checkout's own key equals the copy's (another process, another folder)."""
    assert rf._cache_path(12).name == runs["cold"]["rf_file"]
    assert sp._cache_path(np.linspace(-3.0, 0.0, 5)).name == runs["cold"]["sp_file"]


def test_source_key_tracks_text_and_inputs(tmp_path: Path) -> None:
    """Key level: one character of source, or any input, changes the key."""
    f = tmp_path / "m.py"
    f.write_text("X = 0.75\n")
    k0 = cache.source_key(f, inputs={"kmax": 12})
    assert cache.source_key(f, inputs={"kmax": 12}) == k0
    assert len(k0) == cache.KEY_LENGTH and int(k0, 16) >= 0
    assert cache.source_key(f, inputs={"kmax": 13}) != k0
    assert cache.source_key(f, inputs={"g": np.arange(3.0)}) != cache.source_key(
        f, inputs={"g": np.arange(3.0) + 1e-15})
    f.write_text("X = 0.76\n")
    assert cache.source_key(f, inputs={"kmax": 12}) != k0
    # a function stands for its whole module file
    assert cache.source_key(rf._compute_coefficients) == cache.source_key(rf)
    assert cache.source_key(rf.__file__) == cache.source_key(rf)


def test_no_cache_switch(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    """``SDFIBER_NO_COEFF_CACHE`` turns the disk caches off; ``SDFIBER_CACHE_DIR`` moves them."""
    monkeypatch.setenv("SDFIBER_CACHE_DIR", str(tmp_path))
    monkeypatch.delenv("SDFIBER_NO_COEFF_CACHE", raising=False)
    assert rf._cache_path(12).parent == tmp_path
    monkeypatch.setenv("SDFIBER_NO_COEFF_CACHE", "1")
    assert rf._cache_path(12) is None and sp._cache_path(sp._table_nodes()) is None
    cache.save_arrays(None, a=np.zeros(2))  # no-op
    assert cache.load_arrays(None, ("a",)) is None


@pytest.mark.parametrize("damage", ["garbage", "truncated", "empty", "wrong_shape", "nan"])
def test_corrupt_file_is_recomputed(damage: str, monkeypatch: pytest.MonkeyPatch,
                                    tmp_path: Path) -> None:
    """A damaged two-sphere cache file is recomputed and overwritten, never returned."""
    monkeypatch.setenv("SDFIBER_CACHE_DIR", str(tmp_path))
    monkeypatch.delenv("SDFIBER_NO_COEFF_CACHE", raising=False)
    monkeypatch.setattr(rf, "_COEFF_CACHE", {})
    kmax = 12
    good = rf._compute_coefficients(kmax)
    path = rf._cache_path(kmax)
    cache.save_arrays(path, c=good)
    raw = path.read_bytes()
    if damage == "garbage":
        path.write_bytes(b"\x00not an npz file" * 20)
    elif damage == "truncated":
        path.write_bytes(raw[: len(raw) // 2])
    elif damage == "empty":
        path.write_bytes(b"")
    elif damage == "wrong_shape":
        cache.save_arrays(path, c=good[:, :-1])
    else:
        bad = good.copy()
        bad[3, 5] = np.nan
        cache.save_arrays(path, c=bad)
    c = rf.coefficients(kmax)
    np.testing.assert_array_equal(c, good)
    np.testing.assert_array_equal(cache.load_arrays(path, ("c",))["c"], good)  # rewritten


def test_corrupt_table_is_recomputed(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    """A sphere-plane table file with a bit flipped in its data is rebuilt (small table)."""
    monkeypatch.setenv("SDFIBER_CACHE_DIR", str(tmp_path))
    monkeypatch.delenv("SDFIBER_NO_COEFF_CACHE", raising=False)
    monkeypatch.setattr(sp, "_TABLE", {})
    monkeypatch.setattr(sp, "_table_nodes", lambda: np.linspace(-3.0, 0.0, 5))
    ref = sp.resistance(0.5)
    path = sp._cache_path(sp._table_nodes())
    assert path.is_file()
    raw = bytearray(path.read_bytes())
    raw[len(raw) // 2] ^= 0xFF  # inside the stored arrays: the zip CRC check fails
    path.write_bytes(bytes(raw))
    monkeypatch.setattr(sp, "_TABLE", {})
    np.testing.assert_array_equal(sp.resistance(0.5), ref)
    assert cache.load_arrays(path, ("u", "reg")) is not None  # rewritten, readable


def test_load_arrays_misses(tmp_path: Path) -> None:
    """Unreadable, pickled or incomplete files are misses; a good file round-trips."""
    p = tmp_path / "x.npz"
    assert cache.load_arrays(p, ("a",)) is None  # missing
    cache.save_arrays(p, a=np.arange(4.0))
    np.testing.assert_array_equal(cache.load_arrays(p, ("a",))["a"], np.arange(4.0))
    assert cache.load_arrays(p, ("a", "b")) is None  # incomplete
    np.savez(p, a=np.array([{"x": 1}], dtype=object))
    assert cache.load_arrays(p, ("a",)) is None  # pickled objects refused
    assert not [q for q in tmp_path.iterdir() if q.name != "x.npz"]  # no temp files left
