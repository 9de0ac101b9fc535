"""sdfiber's Stokesian-dynamics solver for rigid fibers (chains of spheres).

Public API (a contract with users and the validation suite)::

    import sd
    fiber = sd.Fiber(n_spheres=4, center=(0.0, 0.0), angle=np.pi / 2)
    system = sd.System(fibers=[fiber], flow=sd.SimpleShear(rate=1.0))
    state = sd.solve(system)              # state.fiber_velocity, state.fiber_omega
    cell = sd.System(fibers=[fiber_in_gap], walls=sd.Walls(gap=40.0, speed=1.0))
    sd.solve(cell).wall_force, .wall_torque, .viscosity   # the paper's wall cell
    sd.Walls(gap=40.0, speed=1.0, model="plane")          # smooth no-slip planes instead
    sd.PlaneWall(shear_rate=1.0)                          # one plane y = 0 under u = γ̇ y
    bulk = sd.System(fibers=[...], box=sd.Box(40, 40, 40), flow=sd.SimpleShear(1.0))
    # ^ a Lees-Edwards cell: sd.dynamics.solver.solve_configuration(bulk, c, a, t=t) at strain γ̇t,
    #   state.viscosity_stresslet the bulk eta_r
    traj = sd.simulate(system, t_end=100.0, dt=0.05)
    sd.simulate(system, t_end=100.0, dt=0.05, method="euler", rigidity="paper")  #
    sd.dynamics.penalty
    sd.rotation_period(traj)

Conventions (units a = μ = 1, shear u = γ̇ y e_x, θ from +x, θ̇ < 0): see
CONVENTIONS.md at the top of the repository.
"""

import os as _os
import sys as _sys

# numba's OpenMP workers spin after each parallel kernel and then compete with
# OpenBLAS on small machines (3–7× slower builds measured at N = 50–100 on 2 cores);
# passive waiting avoids that. Set before any parallel kernel runs; a user's
# explicit setting wins.
_os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

from sd.bodies.suspension import random_suspension
from sd.bodies.system import Box, Fiber, OverlapError, SimpleShear, Sphere, System
from sd.boundaries.walls import PlaneWall, Walls
from sd.dynamics.forces import Repulsion
from sd.dynamics.integrate import METHODS, SimulationError, Trajectory, simulate
from sd.dynamics.penalty import PaperRigidity
from sd.dynamics.solver import State, solve
from sd.runs.observables import body_stresslet, half_turn_times, rotation_period

# The layout before sd/ had sub-packages (one flat folder): the old module names keep
# working for code written against them (``import sd.solver``, ``sd.ewald.ewald_mobility``),
# each an alias of its module in the new layout (README "Layout").
_MOVED = {
    "mobility": "farfield.mobility", "ewald": "farfield.ewald", "blake": "farfield.blake",
    "slab": "farfield.slab", "resistance_functions": "nearfield.resistance_functions",
    "lubrication": "nearfield.lubrication", "sphere_plane": "nearfield.sphere_plane",
    "walls": "boundaries.walls", "plane": "boundaries.planes",
    "lees_edwards": "boundaries.lees_edwards", "system": "bodies.system",
    "rigid": "bodies.rigid", "suspension": "bodies.suspension", "stresslet": "bodies.stresslet",
    "solver": "dynamics.solver", "assembly": "dynamics.assembly", "linalg": "dynamics.linalg",
    "integrate": "dynamics.integrate", "penalty": "dynamics.penalty",
    "forces": "dynamics.forces", "config": "runs.config", "timeseries": "runs.timeseries",
    "observables": "runs.observables",
}


class _MovedFinder:
    """Import hook: ``sd.<old>`` resolves to (and is the same object as) ``sd.<new>``."""

    @staticmethod
    def find_spec(fullname: str, path: object = None, target: object = None) -> object:
        import importlib.util

        head, _, leaf = fullname.partition(".")
        if head != "sd" or leaf not in _MOVED:
            return None
        return importlib.util.spec_from_loader(fullname, _MovedLoader())


class _MovedLoader:
    """Loads an old module name as its new module (see :class:`_MovedFinder`)."""

    @staticmethod
    def create_module(spec: object) -> object:
        import importlib

        new = importlib.import_module("sd." + _MOVED[spec.name.partition(".")[2]])
        _sys.modules[spec.name] = new
        return new

    @staticmethod
    def exec_module(module: object) -> None:
        return None


if not any(isinstance(f, _MovedFinder) for f in _sys.meta_path):
    _sys.meta_path.append(_MovedFinder())

__version__ = "0.1.0"

__all__ = [
    "Box",
    "Fiber",
    "METHODS",
    "OverlapError",
    "PaperRigidity",
    "PlaneWall",
    "Repulsion",
    "SimpleShear",
    "SimulationError",
    "Sphere",
    "State",
    "System",
    "Trajectory",
    "Walls",
    "body_stresslet",
    "half_turn_times",
    "random_suspension",
    "rotation_period",
    "simulate",
    "solve",
]
