r"""Simulation configs as data: one TOML file describes one run (``sdfiber simulate``).

Schema (every table and key optional unless marked *required*; defaults in brackets)::

    seed = 0                       # integer >= 0: random suspension placement; recorded
    [walls]                        # the wall cell (sd.Walls); excludes [box] and [flow]
    gap = 40.0                     #   H >= 4
    speed = 1.0                    #   U >= 0 (gamma_dot = 2U/H)
    length = 80.0                  #   Lx, a multiple of spacing [80]; model = "plane":
                                   #   the x period of a periodic plane cell (absent:
                                   #   isolated planes)
    spacing = 2.0                  #   wall-sphere spacing >= 2
    fluid_layer = 40.0             #   pure-fluid layer below the lower wall
    depth = 8.0                    #   Lz (planes: the z period with length)
    model = "spheres"              #   "spheres" (the paper's rows) | "plane" (smooth planes)
    [plane_wall]                   # one smooth plane y = 0 (sd.PlaneWall); excludes [walls]
    shear_rate = 1.0               #   u = shear_rate * y above it
    [box]                          # triply periodic cell (sd.Box): lx, ly, lz *required*;
                                   #   with [flow] a sheared Lees-Edwards cell
    [flow]                         # simple shear: unbounded, or in a [box]
    rate = 1.0                     #   gamma_dot >= 0
    [[fibers]]                     # explicit fibers (sd.Fiber), repeat the table
    n_spheres = 4                  #   *required*, integer >= 1
    center = [40.0, 6.0]           #   *required*
    angle = 0.0, spacing = 2.0, force = [0, 0], torque = 0.0
    [[spheres]]                    # explicit free spheres (sd.Sphere)
    center = [10.0, 20.0]          #   *required*; force = [0, 0], torque = 0.0
    [suspension]                   # random suspension (sd.random_suspension); excludes
    areal_fraction = 0.1           #   explicit fibers/spheres; needs [walls] or [box]
    n_fibers = 10, n_spheres = 0, aspect_ratio = 4, margin = 0.05, max_attempts = 20000
    [repulsion]                    # paper eq 7 (sd.Repulsion); absent: no repulsion
    F0 = 0.01, tau = 100.0, walls = false
    [solver]
    lubrication = true             #   near-field lubrication on/off
    lubrication_cutoff = 4.5, lubrication_floor = 1e-6, min_gap = 0.0, ewald_tolerance = 1e-6
    body_correction = "exact"      #   "exact" | "none" | "no_intra" | "nearest" (a fiber's own
                                   #   near field, sd.bodies.body_correction)
    [time]                         # *required*
    t_end = 10.0                   #   *required*, > 0 (units 1/gamma_dot)
    dt = 0.1                       #   *required*, 0 < dt <= t_end
    method = "rk4"                 #   "rk4" | "ab2" | "euler"
    save_every = 1                 #   save every N steps
    rigidity = "exact"             #   "exact" (rigid bodies) | "paper" (sd.dynamics.penalty: free
                                   #   spheres + forces, torques, straight-line correction;
                                   #   method "euler" or "rk4")
    [rigidity]                     # the paper scheme's parameters (sd.PaperRigidity); only
    F0 = 0.01, tau = 100.0         #   with time.rigidity = "paper"
    gap_floor = 1e-3               #   gap where eq 7 is evaluated for touching spheres
    torque = "internal"            #   "internal" | "hold" | "drag" | "none"
    [output]
    folder = "runs/NAME"           #   results folder (relative paths: to the working
                                   #   directory) [runs/<config file stem>]
    formats = ["npz", "vtu"]       #   any of "npz", "vtu" (VTU series + .pvd), "xdmf", "csv"
    checkpoint_every = 100         #   steps between checkpoints (>= 1)
    wall_spheres = false           #   include the wall spheres in the VTU/XDMF output

Validation happens on load: an unknown key, a wrong type or an impossible value is a
``ValueError`` naming the key with its table path (e.g. ``walls.gap``) and what is
allowed; the physics objects (:class:`sd.Walls`, :class:`sd.Repulsion`, ...) are built
once at load so that their own range checks run too.  What needs the whole system
(overlaps, an unreachable areal fraction) is checked by :meth:`RunConfig.build_system`.
TOML is read with :mod:`tomllib` (Python >= 3.11) or ``tomli`` (3.10).
"""

from __future__ import annotations

import copy
import dataclasses
import math
import sys
import types
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from sd.bodies.body_correction import BODY_CORRECTIONS, DEFAULT_BODY_CORRECTION

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python 3.10 only
    import tomli as tomllib

__all__ = [
    "RunConfig",
    "WallsConfig",
    "BoxConfig",
    "FlowConfig",
    "FiberConfig",
    "SphereConfig",
    "SuspensionConfig",
    "RepulsionConfig",
    "SolverConfig",
    "TimeConfig",
    "RigidityConfig",
    "OutputConfig",
    "load_config",
    "config_from_dict",
    "apply_overrides",
    "FORMATS",
]

#: Output formats ``[output] formats`` accepts.
FORMATS = ("npz", "vtu", "xdmf", "csv")
_METHODS = ("rk4", "ab2", "euler")
# copies of sd.dynamics.penalty's RIGIDITY, TORQUES and PAPER_METHODS (tests/test_penalty.py checks
# they agree), so that the schema reads without importing the solver
_RIGIDITY = ("exact", "paper")
#: System.body_correction
_BODY_CORRECTIONS = BODY_CORRECTIONS
_TORQUES = ("hold", "drag", "internal", "none")
_PAPER_METHODS = ("euler", "rk4")


def _c(**kw: Any) -> dict:
    """Field metadata: constraints gt / ge / le / lt / choices / each (for lists)."""
    return kw


# ----------------------------------------------------------------------------------------
# The tables
# ----------------------------------------------------------------------------------------


@dataclass(frozen=True)
class WallsConfig:
    """``[walls]``: the fields of :class:`sd.Walls` (ranges checked by it)."""

    gap: float = field(default=40.0, metadata=_c(ge=4.0))
    speed: float = field(default=1.0, metadata=_c(ge=0.0))
    length: float | None = field(default=None, metadata=_c(gt=0.0))
    spacing: float = field(default=2.0, metadata=_c(ge=2.0))
    fluid_layer: float | None = field(default=None, metadata=_c(ge=0.0))
    depth: float | None = field(default=None, metadata=_c(gt=2.0))
    model: str = field(default="spheres", metadata=_c(choices=("spheres", "plane")))

    def build(self) -> Any:
        """The :class:`sd.Walls`."""
        from sd.boundaries.walls import Walls

        return Walls(**dataclasses.asdict(self))


@dataclass(frozen=True)
class PlaneWallConfig:
    """``[plane_wall]``: one smooth no-slip plane y = 0 under u = γ̇ y (:class:`sd.PlaneWall`)."""

    shear_rate: float = field(default=1.0, metadata=_c(ge=0.0))

    def build(self) -> Any:
        """The :class:`sd.PlaneWall`."""
        from sd.boundaries.walls import PlaneWall

        return PlaneWall(self.shear_rate)


@dataclass(frozen=True)
class BoxConfig:
    """``[box]``: a triply periodic cell :class:`sd.Box` (with ``[flow]``: a sheared
    Lees–Edwards cell)."""

    lx: float = field(metadata=_c(gt=2.0))
    ly: float = field(metadata=_c(gt=2.0))
    lz: float = field(metadata=_c(gt=2.0))

    def build(self) -> Any:
        """The :class:`sd.Box`."""
        from sd.bodies.system import Box

        return Box(self.lx, self.ly, self.lz)


@dataclass(frozen=True)
class FlowConfig:
    """``[flow]``: unbounded simple shear u = rate·y e_x."""

    rate: float = field(default=1.0, metadata=_c(ge=0.0))

    def build(self) -> Any:
        """The :class:`sd.SimpleShear`."""
        from sd.bodies.system import SimpleShear

        return SimpleShear(self.rate)


@dataclass(frozen=True)
class FiberConfig:
    """One ``[[fibers]]`` entry: the fields of :class:`sd.Fiber`."""

    n_spheres: int = field(metadata=_c(ge=1))
    center: tuple[float, float]
    angle: float = 0.0
    spacing: float = field(default=2.0, metadata=_c(ge=2.0))
    force: tuple[float, float] = (0.0, 0.0)
    torque: float = 0.0

    def build(self) -> Any:
        """The :class:`sd.Fiber`."""
        from sd.bodies.system import Fiber

        return Fiber(**dataclasses.asdict(self))


@dataclass(frozen=True)
class SphereConfig:
    """One ``[[spheres]]`` entry: the fields of :class:`sd.Sphere`."""

    center: tuple[float, float]
    force: tuple[float, float] = (0.0, 0.0)
    torque: float = 0.0

    def build(self) -> Any:
        """The :class:`sd.Sphere`."""
        from sd.bodies.system import Sphere

        return Sphere(**dataclasses.asdict(self))


@dataclass(frozen=True)
class SuspensionConfig:
    """``[suspension]``: the arguments of :func:`sd.random_suspension` (seed: top level)."""

    areal_fraction: float | None = field(default=None, metadata=_c(gt=0.0, lt=1.0))
    n_fibers: int | None = field(default=None, metadata=_c(ge=0))
    n_spheres: int | None = field(default=None, metadata=_c(ge=0))
    aspect_ratio: int = field(default=4, metadata=_c(ge=1))
    margin: float = field(default=0.05, metadata=_c(ge=0.0))
    max_attempts: int = field(default=20000, metadata=_c(ge=1))


@dataclass(frozen=True)
class RepulsionConfig:
    """``[repulsion]``: paper eq 7, :class:`sd.Repulsion` (F0 > 0, tau > 0)."""

    F0: float = field(default=0.01, metadata=_c(gt=0.0))
    tau: float = field(default=100.0, metadata=_c(gt=0.0))
    walls: bool = False

    def build(self) -> Any:
        """The :class:`sd.Repulsion`."""
        from sd.dynamics.forces import Repulsion

        return Repulsion(F0=self.F0, tau=self.tau, walls=self.walls)


@dataclass(frozen=True)
class SolverConfig:
    """``[solver]``: lubrication on/off and the :class:`sd.System` numerical settings."""

    lubrication: bool = True
    lubrication_cutoff: float = field(default=4.5, metadata=_c(gt=2.0))
    lubrication_floor: float = field(default=1e-6, metadata=_c(gt=0.0, lt=1.0))
    min_gap: float = field(default=0.0, metadata=_c(ge=0.0))
    ewald_tolerance: float = field(default=1e-6, metadata=_c(gt=0.0, le=1e-2))
    body_correction: str = field(default=DEFAULT_BODY_CORRECTION,
                                 metadata=_c(choices=_BODY_CORRECTIONS))


@dataclass(frozen=True)
class TimeConfig:
    """``[time]``: the time stepping of :func:`sd.simulate`."""

    t_end: float = field(metadata=_c(gt=0.0))
    dt: float = field(metadata=_c(gt=0.0))
    method: str = field(default="rk4", metadata=_c(choices=_METHODS))
    save_every: int = field(default=1, metadata=_c(ge=1))
    rigidity: str = field(default="exact", metadata=_c(choices=_RIGIDITY))


@dataclass(frozen=True)
class RigidityConfig:
    """``[rigidity]``: parameters of the paper's rigidity scheme, :class:`sd.PaperRigidity`."""

    F0: float = field(default=0.01, metadata=_c(ge=0.0))
    tau: float = field(default=100.0, metadata=_c(gt=0.0))
    gap_floor: float = field(default=1e-3, metadata=_c(gt=0.0))
    torque: str = field(default="internal", metadata=_c(choices=_TORQUES))

    def build(self) -> Any:
        """The :class:`sd.PaperRigidity`."""
        from sd.dynamics.penalty import PaperRigidity

        return PaperRigidity(**dataclasses.asdict(self))


@dataclass(frozen=True)
class OutputConfig:
    """``[output]``: where and what to write, checkpoint interval."""

    folder: str | None = None
    formats: tuple[str, ...] = field(default=("npz", "vtu"), metadata=_c(each=FORMATS))
    checkpoint_every: int = field(default=100, metadata=_c(ge=1))
    wall_spheres: bool = False


_TABLES: dict[str, type] = {
    "walls": WallsConfig, "plane_wall": PlaneWallConfig, "box": BoxConfig, "flow": FlowConfig,
    "suspension": SuspensionConfig,
    "repulsion": RepulsionConfig, "solver": SolverConfig, "time": TimeConfig,
    "rigidity": RigidityConfig, "output": OutputConfig,
}
_LISTS: dict[str, type] = {"fibers": FiberConfig, "spheres": SphereConfig}
_TOP = ("seed",)


@dataclass(frozen=True)
class RunConfig:
    """One simulation, as validated from a TOML file (see the module docstring).

    ``source`` is the file it came from (None if built from a dict) and ``raw`` the
    parsed TOML as given, both recorded with every output.
    """

    time: TimeConfig
    seed: int = 0
    walls: WallsConfig | None = None
    plane_wall: PlaneWallConfig | None = None
    box: BoxConfig | None = None
    flow: FlowConfig | None = None
    fibers: tuple[FiberConfig, ...] = ()
    spheres: tuple[SphereConfig, ...] = ()
    suspension: SuspensionConfig | None = None
    repulsion: RepulsionConfig | None = None
    rigidity: RigidityConfig | None = None
    solver: SolverConfig = SolverConfig()
    output: OutputConfig = OutputConfig()
    source: str | None = None
    raw: dict = field(default_factory=dict, compare=False)

    def to_dict(self) -> dict:
        """The normalised config (all defaults filled in) as plain JSON-able data."""
        d = dataclasses.asdict(self)
        d.pop("raw")
        d.pop("source")
        return d

    @property
    def rigidity_scheme(self) -> Any:
        """The ``rigidity`` argument of :func:`sd.simulate`: ``"exact"``, or the
        :class:`sd.PaperRigidity` of ``[rigidity]`` (defaults without the table)."""
        if self.time.rigidity == "exact":
            return "exact"
        return (self.rigidity or RigidityConfig()).build()

    @property
    def boundary(self) -> str:
        """What bounds and drives the flow, in words (recorded in ``run.json``).

        Mirrors :class:`sd.System`'s defaults: without ``[walls]``, ``[plane_wall]``,
        ``[box]`` and ``[flow]`` the run is in unbounded simple shear of rate 1; a
        ``[box]`` without ``[flow]`` is a periodic box with no imposed flow.
        """
        if self.walls is not None:
            w = self.walls
            if w.speed == 0.0:  # plane model only (sd.Walls refuses sphere rows at rest)
                return (f"two walls at rest ([walls], model {w.model!r}): gap {w.gap:g}, "
                        "speed 0, no shear (η_r is NaN: no Couette stress to compare)")
            return (f"two walls ([walls], model {w.model!r}): gap {w.gap:g}, speed {w.speed:g}, "
                    f"shear rate 2U/H = {2.0 * w.speed / w.gap:g}")
        if self.plane_wall is not None:
            return (f"one plane wall y = 0 ([plane_wall]) under simple shear, rate "
                    f"{self.plane_wall.shear_rate:g}")
        if self.box is not None:
            if self.flow is None:
                return "periodic box at rest (default: [box] without [flow], no imposed flow)"
            return f"sheared periodic (Lees-Edwards) box, rate {self.flow.rate:g}"
        if self.flow is None:
            return ("unbounded simple shear, rate 1 (default: no [walls], [plane_wall], [box] "
                    "or [flow])")
        return f"unbounded simple shear ([flow]), rate {self.flow.rate:g}"

    @property
    def boundary_note(self) -> str | None:
        """A one-line notice when the flow was not asked for but defaulted (else None):
        ``sdfiber simulate`` prints it first, so a forgotten ``[walls]`` is not silent."""
        if self.walls is None and self.plane_wall is None and self.flow is None:
            if self.box is None:
                return ("no [walls] and no [flow]: unbounded simple shear, rate 1 "
                        "(CONVENTIONS.md)")
            return "[box] without [flow]: a periodic box at rest, no imposed flow"
        return None

    @property
    def name(self) -> str:
        """The run's name: the config file's stem (``run`` without a file)."""
        return Path(self.source).stem if self.source else "run"

    @property
    def folder(self) -> Path:
        """The output folder: ``output.folder`` or ``runs/<name>``."""
        return Path(self.output.folder or f"runs/{self.name}")

    def build_system(self) -> Any:
        """The :class:`sd.System` this config describes (a random suspension is placed
        with ``seed``).  Overlaps and an unreachable areal fraction raise ``ValueError``."""
        from sd.bodies.system import System

        kw: dict[str, Any] = {
            "lubrication_cutoff": self.solver.lubrication_cutoff,
            "lubrication_floor": self.solver.lubrication_floor,
            "min_gap": self.solver.min_gap,
            "ewald_tolerance": self.solver.ewald_tolerance,
            "body_correction": self.solver.body_correction,
            "repulsion": None if self.repulsion is None else self.repulsion.build(),
        }
        walls = None if self.walls is None else self.walls.build()
        if self.plane_wall is not None:
            walls = self.plane_wall.build()
        box = None if self.box is None else self.box.build()
        where = f"{self.source}: " if self.source else ""
        if self.suspension is not None:
            from sd.bodies.suspension import random_suspension

            s = self.suspension
            try:
                return random_suspension(
                    walls=walls, box=box, n_fibers=s.n_fibers, n_spheres=s.n_spheres,
                    aspect_ratio=s.aspect_ratio, areal_fraction=s.areal_fraction,
                    seed=self.seed, margin=s.margin, max_attempts=s.max_attempts, **kw)
            except ValueError as exc:
                exc.args = (f"{where}[suspension]: {exc}",)
                raise
        if self.flow is not None:
            kw["flow"] = self.flow.build()
        try:
            return System(fibers=[f.build() for f in self.fibers],
                          spheres=[s.build() for s in self.spheres], walls=walls, box=box, **kw)
        except ValueError as exc:  # keep the type (e.g. sd.OverlapError), name the place
            exc.args = (f"{where}bodies: {exc}",)
            raise


# ----------------------------------------------------------------------------------------
# Validation
# ----------------------------------------------------------------------------------------


def _check_value(key: str, value: Any, hint: Any, meta: dict) -> Any:
    """``value`` converted to ``hint`` and checked against ``meta``; ValueError naming ``key``."""
    origin = typing.get_origin(hint)
    if origin in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(hint) if a is not type(None)]
        hint, origin = args[0], typing.get_origin(args[0])
    if origin is tuple:
        args = typing.get_args(hint)
        if not isinstance(value, (list, tuple)):
            raise ValueError(f"{key} must be a list, got {value!r}")
        if len(args) == 2 and args[1] is Ellipsis:
            out = tuple(_check_value(f"{key}[{i}]", v, args[0], {}) for i, v in enumerate(value))
            allowed = meta.get("each")
            for i, v in enumerate(out):
                if allowed is not None and v not in allowed:
                    raise ValueError(f"{key}[{i}] must be one of {list(allowed)}, got {v!r}")
            return out
        if len(value) != len(args):
            raise ValueError(f"{key} must be a list of {len(args)} numbers, got {value!r}")
        return tuple(_check_value(f"{key}[{i}]", v, a, {}) for i, (v, a) in
                     enumerate(zip(value, args, strict=True)))
    if hint is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(f"{key} must be a number, got {value!r}")
        value = float(value)
        if not math.isfinite(value):
            raise ValueError(f"{key} must be a finite number, got {value!r}")
    elif hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ValueError(f"{key} must be an integer, got {value!r}")
    elif hint is bool:
        if not isinstance(value, bool):
            raise ValueError(f"{key} must be true or false, got {value!r}")
    elif hint is str:
        if not isinstance(value, str):
            raise ValueError(f"{key} must be a string, got {value!r}")
    for op, test, word in (("gt", lambda v, b: v > b, ">"), ("ge", lambda v, b: v >= b, ">="),
                           ("lt", lambda v, b: v < b, "<"), ("le", lambda v, b: v <= b, "<=")):
        if op in meta and not test(value, meta[op]):
            raise ValueError(f"{key} must be {word} {meta[op]:g}, got {value!r}")
    if "choices" in meta and value not in meta["choices"]:
        raise ValueError(f"{key} must be one of {list(meta['choices'])}, got {value!r}")
    return value


def _table(cls: type, data: Any, path: str) -> Any:
    """Build the config dataclass ``cls`` from a TOML table, validating every key."""
    if not isinstance(data, dict):
        raise ValueError(f"{path} must be a table, got {data!r}")
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - set(fields))
    if unknown:
        raise ValueError(f"{path}.{unknown[0]}: unknown key; allowed keys in [{path}]: "
                         f"{', '.join(fields)}")
    kw = {}
    for name, f in fields.items():
        if name in data:
            kw[name] = _check_value(f"{path}.{name}", data[name], hints[name], dict(f.metadata))
        elif f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
            raise ValueError(f"{path}.{name} is required (keys of [{path}]: "
                             f"{', '.join(fields)})")
    obj = cls(**kw)
    if hasattr(obj, "build"):
        try:
            obj.build()  # the physics object's own range checks
        except ValueError as exc:
            raise ValueError(f"{path}: {exc}") from exc
    return obj


def config_from_dict(data: dict, source: str | None = None) -> RunConfig:
    """Validate a parsed TOML document (a dict) into a :class:`RunConfig`."""
    if not isinstance(data, dict):
        raise ValueError(f"a config must be a table, got {type(data).__name__}")
    allowed = list(_TOP) + list(_TABLES) + list(_LISTS)
    unknown = sorted(set(data) - set(allowed))
    if unknown:
        raise ValueError(f"{unknown[0]}: unknown key; allowed top-level keys and tables: "
                         f"{', '.join(allowed)}")
    kw: dict[str, Any] = {}
    if "seed" in data:
        kw["seed"] = _check_value("seed", data["seed"], int, {"ge": 0})
    for name, cls in _TABLES.items():
        if name in data:
            kw[name] = _table(cls, data[name], name)
    for name, cls in _LISTS.items():
        if name in data:
            items = data[name]
            if not isinstance(items, list):
                raise ValueError(f"{name} must be an array of tables ([[{name}]]), got {items!r}")
            kw[name] = tuple(_table(cls, it, f"{name}[{i}]") for i, it in enumerate(items))
    if "time" not in kw:
        raise ValueError("time: the [time] table is required (keys t_end, dt, method, "
                         "save_every, rigidity)")
    if kw["time"].dt > kw["time"].t_end:
        raise ValueError(f"time.dt must be <= time.t_end, got dt = {kw['time'].dt!r} > "
                         f"t_end = {kw['time'].t_end!r}")
    if kw["time"].rigidity == "paper":
        if kw["time"].method not in _PAPER_METHODS:
            raise ValueError(f"time.method must be one of {list(_PAPER_METHODS)} with "
                             f"time.rigidity = \"paper\", got {kw['time'].method!r}")
    elif "rigidity" in kw:
        raise ValueError("rigidity: the [rigidity] table holds the paper scheme's parameters "
                         "and needs time.rigidity = \"paper\" (it is \"exact\")")
    cells = [k for k in ("walls", "plane_wall", "box", "flow") if k in kw]
    if len(cells) > 1 and set(cells) != {"box", "flow"}:
        raise ValueError(f"{cells[1]}: [walls], [plane_wall] and [box] exclude each other, "
                         "and walls drive their own flow (no [flow]); [box] with [flow] is a "
                         f"sheared Lees-Edwards cell; got {' and '.join(f'[{c}]' for c in cells)}")
    if "suspension" in kw:
        if kw.get("fibers") or kw.get("spheres"):
            raise ValueError("suspension: [suspension] (random bodies) excludes explicit "
                             "[[fibers]] / [[spheres]]")
        if "walls" not in kw and "box" not in kw:
            raise ValueError("suspension: a random suspension needs a cell, [walls] or [box]")
    elif not kw.get("fibers") and not kw.get("spheres") and "walls" not in kw:
        raise ValueError("bodies: give [[fibers]] and/or [[spheres]], or a [suspension] "
                         "(only a wall cell may be empty)")
    return RunConfig(source=source, raw=copy.deepcopy(data), **kw)


def read_toml(path: str | Path, what: str = "config") -> dict[str, Any]:
    """The TOML document at ``path``; a missing file or bad TOML is a ``ValueError``."""
    p = Path(path)
    if p.is_dir():
        raise ValueError(f"{p}: is a folder, not a {what} file; give the path of the TOML "
                         f"{what} file itself")
    try:
        with open(p, "rb") as fh:
            return tomllib.load(fh)
    except FileNotFoundError:
        raise ValueError(f"{p}: no such {what} file") from None
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{p}: not valid TOML: {exc}") from None
    except UnicodeDecodeError as exc:
        raise ValueError(f"{p}: not a text (UTF-8) TOML file: {exc}") from None
    except OSError as exc:  # permissions, a special file, ...
        raise ValueError(f"{p}: cannot read the {what} file: "
                         f"{exc.strerror or type(exc).__name__}") from None


def load_config(path: str | Path) -> RunConfig:
    """Read and validate a TOML config file (see the module docstring for the schema)."""
    p = Path(path)
    data = read_toml(p)
    try:
        return config_from_dict(data, source=str(p))
    except ValueError as exc:
        raise ValueError(f"{p}: {exc}") from None


def _flatten(d: dict, prefix: str = "") -> dict[str, Any]:
    """Nested tables to dotted keys (``{"time": {"dt": 1}}`` → ``{"time.dt": 1}``); lists
    and scalars are leaves."""
    out: dict[str, Any] = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(_flatten(v, key + "."))
        else:
            out[key] = v
    return out


def apply_overrides(data: dict, overrides: dict[str, Any]) -> dict:
    """A copy of the parsed config ``data`` with dotted-key ``overrides`` set.

    ``{"suspension.areal_fraction": 0.1, "seed": 3}`` sets ``[suspension]
    areal_fraction`` and the top-level ``seed`` (tables are created as needed; nested
    dicts are flattened to dotted keys first).  The result still has to be validated
    (:func:`config_from_dict`).
    """
    out = copy.deepcopy(data)
    for key, value in _flatten(overrides).items():
        parts = key.split(".")
        node = out
        for i, p in enumerate(parts[:-1]):
            nxt = node.setdefault(p, {})
            if not isinstance(nxt, dict):
                raise ValueError(f"override {key}: {'.'.join(parts[:i + 1])} is not a table")
            node = nxt
        node[parts[-1]] = copy.deepcopy(value)
    return out
