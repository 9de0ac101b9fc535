"""Import guards: the references never lean on the solver, the solver never on them.

``reference/`` (every module, subpackages such as reference/fem and reference/bem
included) must not import ``sd``, ``benchmarks`` or ``report``; ``sd/`` must not import
``reference``, ``benchmarks`` or ``report``.  Two checks, because each misses what the
other sees:

* run time: a fresh interpreter (one subprocess per package) imports every module found
  by pkgutil and reports sys.modules — catches imports made through third modules;
* source: every ``import`` statement of the package's files, those inside functions
  included (a lazy import is invisible at import time) — catches what runs later.

Replaces the single-module AST guard formerly in tests/test_two_sphere_reference.py.
"""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
FORBIDDEN = {
    "reference": ("sd", "benchmarks", "report"),
    "sd": ("reference", "benchmarks", "report"),
}

_SCRIPT = """
import importlib, json, pkgutil, sys
name = sys.argv[1]
pkg = importlib.import_module(name)
mods = [name]
for info in pkgutil.walk_packages(pkg.__path__, name + "."):
    importlib.import_module(info.name)
    mods.append(info.name)
print(json.dumps({"modules": mods, "loaded": sorted({k.split(".")[0] for k in sys.modules})}))
"""


def _run(args: list[str]) -> dict:
    out = subprocess.run([sys.executable, "-c", _SCRIPT, *args], cwd=ROOT, capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-3000:]
    return json.loads(out.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_runtime_imports(package: str) -> None:
    res = _run([package])
    # the walk found the package's modules (a silent empty walk would check nothing)
    files = [p for p in (ROOT / package).rglob("*.py") if "__pycache__" not in p.parts]
    assert len(res["modules"]) == len(files), (res["modules"], files)
    bad = set(FORBIDDEN[package]) & set(res["loaded"])
    assert not bad, f"importing all of {package}/ loads {sorted(bad)}"


def _imported_roots(path: Path) -> set[str]:
    roots: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            roots.update(a.name.split(".")[0] for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            roots.add(node.module.split(".")[0])
    return roots


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_source_imports(package: str) -> None:
    files = [p for p in (ROOT / package).rglob("*.py") if "__pycache__" not in p.parts]
    assert files
    for p in files:
        bad = _imported_roots(p) & set(FORBIDDEN[package])
        assert not bad, f"{p.relative_to(ROOT)} imports {sorted(bad)}"


def test_source_guard_catches_a_lazy_import(tmp_path: Path) -> None:
    """The source check sees an import inside a function (a mutation of a module)."""
    f = tmp_path / "m.py"
    f.write_text("import math\n\ndef g():\n    from sd.farfield.mobility import BASIS\n    return "
    "BASIS\n")
    assert "sd" in _imported_roots(f)


def test_no_source_file_is_git_ignored() -> None:
    """Every ``.py``/``.json``/``.csv`` file of the packages is tracked, none hidden by a
    ``.gitignore`` pattern (``runs/`` once ignored ``sd/runs/``: a clean clone then lacked
    modules that the working tree had).  Skipped outside a git checkout."""
    import shutil
    import subprocess

    root = Path(__file__).resolve().parents[1]
    if shutil.which("git") is None or not (root / ".git").exists():
        pytest.skip("not a git checkout")
    out = []
    for which in ("--others", "--cached"):  # untracked and ignored; tracked but matching
        out += subprocess.run(["git", "-C", str(root), "ls-files", which, "--ignored",
                               "--exclude-standard", "--", "sd", "reference", "benchmarks",
                               "report", "tests", "docs", "examples"],
                              capture_output=True, text=True, timeout=60).stdout.split()
    hidden = [p for p in out if p.endswith((".py", ".json", ".csv", ".toml", ".md"))
              and "__pycache__" not in p]
    assert hidden == []
