r"""The boundary-model interface: what the solver asks of walls, boxes and shear cells.

The solver (:mod:`sd.dynamics.solver`) solves the body balance Pᵀ R (P q + w) = F_ext
with R = M∞⁻¹ + L (far field plus near-field corrections) for any geometry.  Everything
that depends on *where* the fluid is bounded is asked of a :class:`Boundary`:

* ``validate`` — the bodies fit the cell (and the centres as the cell stores them);
  ``wall_overlap`` — a sphere closer to a wall than allowed;
* ``prescribed`` — extra rigid bodies with prescribed motion (the paper's wall rows) at t;
* ``ambient`` — the imposed flow (u∞, Ω∞, E∞) at the sphere centres (11 n grand layout);
* ``mobility`` — the far-field mobility M∞ at time t (unbounded, Ewald, Blake, …);
* ``pair_rules`` — how the lubrication pair search sees the cell (images, shear offset,
  nearest image only);
* ``near_field`` — the near-field pieces beyond the pair lubrication (sphere–plane
  corrections and their constant force vector);
* ``observe`` — the observables the model adds to :class:`sd.State` (wall force, torque,
  η_r, the stresslet η_r) and ``series``, the ones a trajectory records per saved step;
* ``rewrap`` — moving body centres back into a periodic cell during a run.

Each model is one module of :mod:`sd.boundaries` with its registration
(:func:`sd.boundaries.register`); :class:`sd.System` resolves its public fields
(``walls``, ``box``, ``flow``) to exactly one model (``System.boundary``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from sd.farfield.mobility import BASIS

if TYPE_CHECKING:
    import scipy.sparse as sps

    from sd.bodies.system import Fiber, SimpleShear, Sphere, System
    from sd.dynamics.state import State

__all__ = ["Boundary", "Prescribed", "SolveContext", "WallOverlap", "grand_flow"]


@dataclass
class Prescribed:
    """Rigid bodies whose motion is prescribed (their forces are the unknowns).

    ``x`` (m, 3) their sphere centres, ``body`` (m,) the body (0 … k−1) of each,
    ``centers`` (k, 2) each body's reference point (torques are about it) and
    ``velocity`` (k, 3) its prescribed (U_x, U_y, Ω_z).
    """

    x: np.ndarray
    body: np.ndarray
    centers: np.ndarray
    velocity: np.ndarray


@dataclass
class WallOverlap:
    """A sphere closer to a wall than ``System.min_gap`` allows: which sphere, the message
    (after ``"body b: "``) and its centre's distance from the plane."""

    sphere: int
    message: str
    distance: float


@dataclass
class SolveContext:
    """What one solve knows, passed to the boundary model's ``near_field`` and ``observe``.

    Sphere arrays hold the mobile spheres first (``n_mobile``), then the spheres of the
    prescribed bodies; ``M`` is the active far-field mobility (``na`` rows, the first ``nk``
    kinematic), ``w`` the generalised imposed velocity (−v∞, −e∞ plus the prescribed
    bodies' kinematics), ``S_prescribed`` the prescribed bodies' columns of the constraint
    matrix.  After the solve: ``f`` the forces/torques/stresslets the spheres exert on the
    fluid, ``q`` the body velocities, ``P`` the map q → sphere kinematics, ``stress_xy`` the
    bodies' particle stress Σ_b [S_b − x_b F_b^P]_xy.  ``near`` holds whatever the model's
    ``near_field`` needs to keep for ``observe``.
    """

    system: System
    x: np.ndarray
    n_mobile: int
    n_bodies: int
    body: np.ndarray
    centers: np.ndarray
    M: np.ndarray
    w: np.ndarray
    nk: int
    t: float
    prescribed: Prescribed | None = None
    S_prescribed: sps.csr_matrix | None = None
    near: Any = None
    f: np.ndarray | None = None
    q: np.ndarray | None = None
    P: np.ndarray | sps.csr_matrix | None = None
    stress_xy: float = 0.0
    #: the one-body corrections' multipoles on the fluid (sd.bodies.body_correction), or None:
    #: (centroids (m, 3), force and torque rows (m, nk), stresslet rows (m, ·) in BASIS)
    body_multipoles: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
    extra: dict = field(default_factory=dict)


def grand_flow(u: np.ndarray, shear: SimpleShear) -> np.ndarray:
    """The 11 n grand-layout vector [u (3n) | Ω (3n) | E in BASIS (5n)] of the velocities
    ``u`` (n, 3) with the rotation and strain of the simple shear ``shear``."""
    n = u.shape[0]
    full = np.zeros(11 * n)
    full[: 3 * n] = u.ravel()
    full[3 * n : 6 * n] = np.tile(shear.omega, n)
    full[6 * n :] = np.tile(np.einsum("mij,ij->m", BASIS, shear.strain), n)
    return full


class Boundary:
    """One boundary model (module docstring).  The defaults are those of unbounded fluid:
    no cell, no walls, no prescribed bodies, the system's imposed flow.

    Subclasses override what differs.  Instances are immutable descriptions built from a
    validated :class:`sd.System` (``System.boundary``).
    """

    #: short name shown in messages and results
    name: str = "boundary"
    #: the time series a trajectory records per saved state: name → shape per state
    series: dict[str, tuple[int, ...]] = {}
    #: the ones among ``series`` that must be finite after every solve (a fault otherwise)
    finite_series: tuple[str, ...] = ()

    # -- the cell -------------------------------------------------------------------------
    @property
    def cell(self) -> np.ndarray | None:
        """The periodic cell (L_x, L_y, L_z) of the far field and the pair search, or None."""
        return None

    @property
    def flow(self) -> SimpleShear:
        """The imposed shear of the model's ambient flow."""
        raise NotImplementedError

    @property
    def reference_speed(self) -> float:
        """U_ref of the force unit 6πμa U_ref (wall speed, γ̇ a, …; 0 means none)."""
        return self.flow.rate

    @property
    def n_prescribed_spheres(self) -> int:
        """How many spheres the prescribed bodies add to every solve."""
        return 0

    def strain_offset(self, t: float) -> float:
        """The Lees–Edwards offset s(t) of the image row above (0 unless sheared)."""
        return 0.0

    def validate(self, fibers: tuple[Fiber, ...], spheres: tuple[Sphere, ...], system: System
                 ) -> tuple[tuple[Fiber, ...], tuple[Sphere, ...]]:
        """Check the bodies fit the cell (``ValueError`` saying what to change); returns
        the bodies as the cell stores them (e.g. centres wrapped into a periodic box)."""
        return fibers, spheres

    def wall_overlap(self, y: np.ndarray, min_gap: float) -> WallOverlap | None:
        """The first sphere (centre heights ``y``) closer than ``min_gap`` to a wall."""
        return None

    def repulsion_planes(self) -> tuple[float, ...] | None:
        """The wall planes y the inter-particle repulsion acts from (None: no walls)."""
        return None

    def rewrap(self, centers: np.ndarray, t: float) -> tuple[np.ndarray, np.ndarray | None]:
        """Body centres moved back into the cell after a step at time ``t``, and the jump of
        each body's lab velocity that the move implies (None: nothing moved)."""
        return centers, None

    # -- one solve ------------------------------------------------------------------------
    def prescribed(self, centers: np.ndarray, t: float) -> Prescribed | None:
        """Bodies with prescribed motion at time ``t`` (``centers``: the mobile bodies')."""
        return None

    def ambient(self, x: np.ndarray) -> np.ndarray:
        """The imposed flow at the sphere centres ``x`` (n, 3) in the 11 n grand layout
        [u∞ (3n) | Ω∞ (3n) | E∞ in :data:`sd.farfield.mobility.BASIS` (5n)]."""
        return grand_flow(self.ambient_velocity(x), self.flow)

    def undisturbed_flow(self, x: np.ndarray) -> np.ndarray:
        """The flow at the points ``x`` (n, 3) without the bodies, in the layout of
        :meth:`ambient`: what a body's one-body correction acts relative to
        (:mod:`sd.bodies.body_correction`).  The ambient flow unless the model's flow is
        driven otherwise (the paper's walls)."""
        return self.ambient(x)

    def ambient_velocity(self, x: np.ndarray) -> np.ndarray:
        """u∞ at the points ``x`` (n, 3)."""
        return self.flow.velocity(x)

    def mobility(self, x: np.ndarray, components: np.ndarray, monolayer: bool,
                 t: float) -> np.ndarray:
        """M∞ of the spheres ``x`` in the active ``components`` at time ``t``."""
        raise NotImplementedError

    def pair_rules(self, t: float) -> dict[str, Any]:
        """Keyword arguments of :func:`sd.nearfield.lubrication.lubrication_pairs`: the
        periodic ``box`` seen by the pair search, ``nearest_image_only`` and ``shear``."""
        return {"box": self.cell, "nearest_image_only": False, "shear": self.strain_offset(t)}

    def near_field(self, ctx: SolveContext, loc: np.ndarray, blocks: np.ndarray,
                   f_c: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The near field with the model's own terms added to the pair lubrication
        (loc, blocks) and the constant force vector ``f_c``."""
        return loc, blocks, f_c

    def observe(self, ctx: SolveContext, state: State) -> None:
        """Set the model's observables on ``state`` (after the solve)."""
