"""The boundary-model interface (issue: one interface for boundary models).

These are structural checks of the code's architecture, not physics: each public
configuration resolves to exactly one model; the solver and the integrators name no
boundary model; ``sd`` has no import cycles; the old flat module names still import.  The
physics of each model is checked against its references elsewhere (test_walls, test_plane,
test_lees_edwards, test_ewald, test_sd_unbounded).
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import numpy as np
import pytest

import sd
from sd.boundaries import MODELS, resolve
from sd.boundaries.box import PeriodicBox
from sd.boundaries.lees_edwards import LeesEdwards
from sd.boundaries.periodic_planes import PeriodicPlanes
from sd.boundaries.planes import Planes
from sd.boundaries.rows import RowCell
from sd.boundaries.unbounded import Unbounded

ROOT = Path(__file__).resolve().parents[1]
SD = ROOT / "sd"


@pytest.mark.parametrize(("kwargs", "model"), [
    ({}, Unbounded),
    ({"box": sd.Box(20, 20, 20)}, PeriodicBox),
    ({"box": sd.Box(20, 20, 20), "flow": sd.SimpleShear(1.0)}, LeesEdwards),
    ({"walls": sd.Walls(gap=20.0, length=20.0)}, RowCell),
    ({"walls": sd.Walls(gap=20.0, model="plane")}, Planes),
    ({"walls": sd.Walls(gap=20.0, length=20.0, model="plane")}, PeriodicPlanes),
    ({"walls": sd.PlaneWall(shear_rate=1.0)}, Planes),
])
def test_each_configuration_resolves_to_one_model(kwargs: dict, model: type) -> None:
    """A wrong registration order (e.g. the periodic box before Lees–Edwards) or a wrong
    ``applies`` picks another model; exactly one model must claim each configuration."""
    system = sd.System(fibers=[sd.Fiber(2, center=(5.0, 5.0))], **kwargs)
    assert type(system.boundary) is model
    assert type(resolve(system)) is model
    claims = [name for name, applies, _ in MODELS if applies(system)]
    assert len(claims) == 1, claims


_MODEL_WORDS = re.compile(r"\bwalls\b|model ==|\bplane\b|lees_edwards|\.box\b|PlaneWall|"
                          r"isinstance\(.*Walls")


def _code_lines(path: Path) -> list[str]:
    """The code of a module without its docstrings and comments."""
    tree = ast.parse(path.read_text())
    doc_lines: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.FunctionDef, ast.ClassDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                doc_lines.update(range(body[0].lineno, body[0].end_lineno + 1))
    out = []
    for i, line in enumerate(path.read_text().splitlines(), 1):
        if i in doc_lines:
            continue
        out.append(line.split("#", 1)[0])
    return out


@pytest.mark.parametrize("name", ["dynamics/solver.py", "dynamics/integrate.py",
                                  "dynamics/stepping.py", "dynamics/penalty.py"])
def test_solver_and_integrators_name_no_boundary_model(name: str) -> None:
    """Fails when a boundary-model branch (``walls``, ``model == "plane"``, ``lees_edwards``,
    the box) is written back into the solver or the time integration instead of the model's
    module."""
    hits = [line for line in _code_lines(SD / name) if _MODEL_WORDS.search(line)]
    assert hits == []


def _imports(path: Path, modules: set[str]) -> set[str]:
    """The sd modules ``path`` imports at run time (TYPE_CHECKING blocks excluded)."""
    tree = ast.parse(path.read_text())
    skip: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.dump(node.test):
            skip |= {id(x) for b in node.body for x in ast.walk(b)}
    out: set[str] = set()
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("sd"):
            subs = {f"{node.module}.{a.name}" for a in node.names} & modules
            out |= subs if subs else {node.module}
        elif isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.startswith("sd")}
    return out & modules


def test_sd_has_no_import_cycles() -> None:
    """Every import inside ``sd/`` (module level or inside a function) as a graph: it must be
    acyclic (a cycle such as integrate ↔ penalty makes the import order matter)."""
    files = {}
    for p in SD.rglob("*.py"):
        name = ".".join(p.relative_to(ROOT).with_suffix("").parts)
        files[name.removesuffix(".__init__")] = p
    graph = {m: _imports(p, set(files)) - {m} for m, p in files.items()}
    state: dict[str, int] = {}
    cycle: list[str] = []

    def visit(m: str, stack: list[str]) -> bool:
        state[m] = 1
        for d in sorted(graph[m]):
            if state.get(d) == 1:
                cycle.extend(stack[stack.index(d):] + [d])
                return True
            if d not in state and visit(d, stack + [d]):
                return True
        state[m] = 2
        return False

    for m in sorted(graph):
        if m not in state and visit(m, [m]):
            break
    assert cycle == []


def test_no_sd_file_over_650_lines() -> None:
    """The layout keeps modules small enough to read (~600 lines)."""
    long = {str(p.relative_to(ROOT)): n for p in SD.rglob("*.py")
            if (n := len(p.read_text().splitlines())) > 650}
    assert long == {}


def test_old_module_names_are_the_new_modules() -> None:
    """Code written against the flat layout (``sd.solver``, ``sd.ewald``, ``sd.walls`` …)
    gets the very module of the new layout."""
    import importlib

    for old, new in (("sd.solver", "sd.dynamics.solver"), ("sd.ewald", "sd.farfield.ewald"),
                     ("sd.walls", "sd.boundaries.walls"), ("sd.plane", "sd.boundaries.planes"),
                     ("sd.integrate", "sd.dynamics.integrate"),
                     ("sd.config", "sd.runs.config")):
        assert importlib.import_module(old) is importlib.import_module(new)
    assert callable(sd.runs.run_simulation) and callable(sd.runs.run_sweep)


def test_a_registered_model_is_used_without_a_solver_edit() -> None:
    """A new model is a module plus its registration: a fake model registered first takes
    over a configuration, and ``sd.solve`` uses its far field (here: the unbounded one
    scaled by 2, so the resistance halves and the force-driven part of the motion doubles
    while the shear-driven part stays — a solver that bypassed the model would not).
    Exact linear algebra; 1e-10 is round-off."""
    import types

    from sd.boundaries import register
    from sd.boundaries.unbounded import Unbounded as Base

    class Doubled(Base):
        name = "doubled"

        def mobility(self, x, components, monolayer, t):  # noqa: ANN001, ANN201
            return 2.0 * super().mobility(x, components, monolayer, t)

    mod = types.SimpleNamespace(NAME="test-doubled",
                                applies=lambda s: s.walls is None and s.box is None
                                and s.min_gap == 0.125,
                                build=lambda s: Doubled(s.flow))
    fiber = sd.Fiber(3, angle=0.3, force=(1.0, 0.5))
    # without the one-body correction, whose exact part does not scale with the far field
    plain = sd.solve(sd.System(fibers=[fiber], min_gap=0.25, body_correction="none"),
                     lubrication=False)
    register(mod, first=True)
    try:
        system = sd.System(fibers=[fiber], min_gap=0.125, body_correction="none")
        assert isinstance(system.boundary, Doubled)
        doubled = sd.solve(system, lubrication=False)
    finally:
        MODELS[:] = [m for m in MODELS if m[0] != "test-doubled"]
    # the imposed shear's part of the motion is unchanged (M and its inverse cancel), the
    # forced part halves: compare the force-driven difference with the force-free solve
    free = sd.solve(sd.System(fibers=[sd.Fiber(3, angle=0.3)], min_gap=0.25,
                              body_correction="none"), lubrication=False)
    np.testing.assert_allclose(doubled.fiber_velocity - free.fiber_velocity,
                               2.0 * (plain.fiber_velocity - free.fiber_velocity), rtol=1e-10)
