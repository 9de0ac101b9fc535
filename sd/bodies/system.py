"""Configuration: fibers, free spheres, imposed flow, periodic box, the `System`.

Geometry follows CONVENTIONS.md: sphere radius a = 1, monolayer in the plane
z = 0, fiber angle θ measured from +x counter-clockwise.  A fiber is a straight
chain of ``n_spheres`` spheres with centre spacing ``spacing`` (2a = touching);
its sphere k (k = 0..n−1) sits at

    x_k = c + (k − (n − 1)/2) · spacing · (cos θ, sin θ).

Every configuration object is validated on construction; bad input raises a
``ValueError`` whose message names the field and the allowed range.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from sd.bodies.body_correction import BODY_CORRECTIONS, DEFAULT_BODY_CORRECTION
from sd.boundaries.walls import PlaneWall, Walls
from sd.dynamics.forces import Repulsion, body_loads, repulsion_forces
from sd.nearfield import DEFAULT_CUTOFF, DEFAULT_FLOOR, periodic_wrap

if TYPE_CHECKING:
    from sd.boundaries.base import Boundary

__all__ = ["Fiber", "Sphere", "SimpleShear", "Box", "System", "OverlapError"]


def _finite(name: str, value: float) -> float:
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name} must be a finite number, got {value!r}")
    return v


def _vec2(name: str, value: tuple[float, float]) -> tuple[float, float]:
    try:
        a, b = value
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a pair (x, y) of finite numbers, got {value!r}") from None
    return (_finite(f"{name}[0]", a), _finite(f"{name}[1]", b))


@dataclass(frozen=True)
class SimpleShear:
    """Imposed simple shear u∞ = rate · y · e_x (rate ≥ 0).

    Ω∞ = −rate/2 e_z and E∞ = rate/2 (e_x e_y + e_y e_x).
    """

    rate: float = 1.0

    def __post_init__(self) -> None:
        r = _finite("SimpleShear.rate", self.rate)
        if r < 0.0:
            raise ValueError(f"SimpleShear.rate must be >= 0, got {self.rate!r}")
        object.__setattr__(self, "rate", r)

    def velocity(self, x: np.ndarray) -> np.ndarray:
        """u∞ at points ``x`` (..., 3)."""
        u = np.zeros_like(x, dtype=float)
        u[..., 0] = self.rate * x[..., 1]
        return u

    @property
    def omega(self) -> np.ndarray:
        """Ω∞ (3,) = half the vorticity."""
        return np.array([0.0, 0.0, -0.5 * self.rate])

    @property
    def strain(self) -> np.ndarray:
        """E∞ (3, 3), the rate-of-strain tensor."""
        e = np.zeros((3, 3))
        e[0, 1] = e[1, 0] = 0.5 * self.rate
        return e


@dataclass(frozen=True)
class Fiber:
    """A rigid straight chain of ``n_spheres`` equal spheres (radius 1).

    ``center`` is the centroid (x, y), ``angle`` θ from +x (radians), ``spacing``
    the centre-to-centre distance (≥ 2, touching at 2), ``force`` an external force
    (x, y) and ``torque`` an external torque about +z applied to the body.
    """

    n_spheres: int = 2
    center: tuple[float, float] = (0.0, 0.0)
    angle: float = 0.0
    spacing: float = 2.0
    force: tuple[float, float] = (0.0, 0.0)
    torque: float = 0.0

    def __post_init__(self) -> None:
        n = self.n_spheres
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
            raise ValueError(f"Fiber.n_spheres must be an integer >= 1, got {n!r}")
        object.__setattr__(self, "n_spheres", int(n))
        object.__setattr__(self, "center", _vec2("Fiber.center", self.center))
        object.__setattr__(self, "angle", _finite("Fiber.angle", self.angle))
        s = _finite("Fiber.spacing", self.spacing)
        if s < 2.0:
            raise ValueError(f"Fiber.spacing must be >= 2 (touching spheres), got {s!r}")
        object.__setattr__(self, "spacing", s)
        object.__setattr__(self, "force", _vec2("Fiber.force", self.force))
        object.__setattr__(self, "torque", _finite("Fiber.torque", self.torque))

    @property
    def length(self) -> float:
        """End-to-end length 2l = (n − 1)·spacing + 2 (units of a)."""
        return (self.n_spheres - 1) * self.spacing + 2.0

    @property
    def aspect_ratio(self) -> float:
        """True aspect ratio a_r = length / diameter (= n_spheres when touching)."""
        return self.length / 2.0

    def body_offsets(self) -> np.ndarray:
        """Sphere centres relative to the centroid in the body frame, (n, 2) along +x."""
        k = np.arange(self.n_spheres) - 0.5 * (self.n_spheres - 1)
        return np.stack([k * self.spacing, np.zeros(self.n_spheres)], axis=1)


@dataclass(frozen=True)
class Sphere:
    """A free sphere (radius 1) at ``center`` (x, y), optionally forced."""

    center: tuple[float, float] = (0.0, 0.0)
    force: tuple[float, float] = (0.0, 0.0)
    torque: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "center", _vec2("Sphere.center", self.center))
        object.__setattr__(self, "force", _vec2("Sphere.force", self.force))
        object.__setattr__(self, "torque", _finite("Sphere.torque", self.torque))


@dataclass(frozen=True)
class Box:
    """Triply periodic cell of sides (lx, ly, lz), each > 2 (a sphere diameter).

    Without flow the cell is orthorhombic.  In simple shear (``System(box=..., flow=
    SimpleShear(rate))``) it is a Lees–Edwards cell: at time t the image row above is
    displaced by s(t) = (rate·t·ly) mod lx in x (:mod:`sd.boundaries.lees_edwards`).
    """

    lx: float
    ly: float
    lz: float

    def __post_init__(self) -> None:
        for name in ("lx", "ly", "lz"):
            v = _finite(f"Box.{name}", getattr(self, name))
            if v <= 2.0:
                raise ValueError(f"Box.{name} must be > 2 (one sphere diameter), got {v!r}")
            object.__setattr__(self, name, v)

    @property
    def lengths(self) -> np.ndarray:
        """Cell side lengths (3,)."""
        return np.array([self.lx, self.ly, self.lz])

    @property
    def volume(self) -> float:
        """Cell volume."""
        return self.lx * self.ly * self.lz


class OverlapError(ValueError):
    """Two bodies (or a body and a wall) overlap: names them and the centre distance.

    ``bodies`` (i, j) are body indices (fibers first, then free spheres), ``spheres``
    the sphere indices, ``distance`` the centre distance (units of a).
    """

    def __init__(self, message: str, bodies: tuple[int, int], spheres: tuple[int, int],
                 distance: float) -> None:
        super().__init__(message)
        self.bodies = bodies
        self.spheres = spheres
        self.distance = distance


def as_bool(name: str, value: object) -> bool:
    """``value`` as a bool; anything but True/False (e.g. "no", 0) is a ``ValueError``."""
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be True or False, got {value!r}")
    return bool(value)


@dataclass(frozen=True)
class System:
    """Everything the solver needs: bodies, imposed flow, optional periodic box.

    ``fibers`` and ``spheres`` are the mobile rigid bodies (a free sphere is a
    one-sphere body that may spin).  ``box=None`` means unbounded fluid.
    ``flow`` is the imposed simple shear; its default is ``SimpleShear(1.0)`` in
    unbounded fluid and no flow (rate 0) in a periodic box.  A box with a non-zero
    shear is a Lees–Edwards cell (Lees & Edwards 1972): u∞ = γ̇ y is not periodic, but
    the disturbance u − u∞ is periodic on the sheared lattice whose image row above is
    displaced by :meth:`strain_offset` s(t) = (γ̇ t Ly) mod Lx, with the Ewald sums in
    that lattice (Brady et al. 1988); the solve at time t (``solve_configuration(...,
    t=t)``) uses s(t).  In a box, body centres are wrapped into [0, L) (a fiber as a
    whole, by its centroid); :func:`sd.simulate` re-wraps them after every step with
    the Lees–Edwards shift (a centre leaving through y = Ly re-enters at (x − s, y − Ly)).
    ``monolayer=True`` (the paper's setting) solves only the in-plane set
    (Ux, Uy, Ωz and the z-even stresslet components); ``False`` solves the full
    3D problem for the same planar configuration (used to verify the reduction).
    ``min_gap`` (≥ 0) is the smallest surface gap allowed between spheres of
    different bodies.

    Lubrication (``sd.solve(..., lubrication=True)``): pairs with centre distance
    below ``lubrication_cutoff`` (default 4.5a) get the exact two-sphere correction
    R2B − R2B∞; gaps below ``lubrication_floor`` (default 1e-6 a) are evaluated at
    the floor.  Spheres of one rigid fiber touch (gap 0), so their pairs sit at the
    floor: for a rigid pair the singular 1/ξ and log ξ terms meet only relative
    motions the rigid constraint forbids (no squeeze, no slip at contact), so
    Σᵀ R Σ converges as the floor → 0 (shown in the ``lubrication_floor``
    benchmark case).  The default cut-off is not 4a because second neighbours of a
    touching chain sit at exactly 4a: round-off would keep some of those pairs and
    drop others, breaking the fiber's fore–aft symmetry.  ``ewald_tolerance`` is the
    relative accuracy of the Ewald sums in a periodic cell (:mod:`sd.farfield.ewald`).

    ``repulsion``: the paper's inter-particle force (eq 7, :class:`sd.Repulsion`),
    added to the body loads at every configuration.

    ``body_correction``: how a rigid fiber's own near field is treated
    (:mod:`sd.bodies.body_correction`): ``"exact"`` (default) adds to each fiber its exact
    isolated resistance minus SD's, so an isolated fiber is exact; ``"none"`` is plain
    pairwise SD; ``"no_intra"`` drops the lubrication between spheres of one body;
    ``"nearest"`` keeps it only between adjacent spheres.

    ``walls``: the paper's wall cell (:class:`sd.Walls`); excludes ``box`` and ``flow``
    (the walls drive the flow) and allows a cell without bodies.

    A ``System`` is immutable (frozen; ``fibers`` and ``spheres`` are tuples), so
    what the solver sees is always what was validated; build a new one (e.g. with
    :func:`dataclasses.replace`) to change it.
    """

    fibers: tuple[Fiber, ...] = ()
    spheres: tuple[Sphere, ...] = ()
    flow: SimpleShear | None = None
    box: Box | None = None
    walls: Walls | None = None
    monolayer: bool = True
    min_gap: float = 0.0
    lubrication_cutoff: float = DEFAULT_CUTOFF
    lubrication_floor: float = DEFAULT_FLOOR
    ewald_tolerance: float = 1e-6
    repulsion: Repulsion | None = None
    body_correction: str = DEFAULT_BODY_CORRECTION

    def __post_init__(self) -> None:
        setf = object.__setattr__
        try:
            setf(self, "fibers", tuple(self.fibers))
            setf(self, "spheres", tuple(self.spheres))
        except TypeError:
            raise ValueError("System.fibers and System.spheres must be sequences") from None
        for i, f in enumerate(self.fibers):
            if not isinstance(f, Fiber):
                raise ValueError(f"System.fibers[{i}] must be an sd.Fiber, got {type(f).__name__}")
        for i, s in enumerate(self.spheres):
            if not isinstance(s, Sphere):
                raise ValueError(
                    f"System.spheres[{i}] must be an sd.Sphere, got {type(s).__name__}"
                )
        if self.box is not None and not isinstance(self.box, Box):
            raise ValueError(f"System.box must be an sd.Box or None, got {self.box!r}")
        if self.walls is not None:
            if not isinstance(self.walls, (Walls, PlaneWall)):
                raise ValueError(f"System.walls must be an sd.Walls, an sd.PlaneWall or None, "
                                 f"got {self.walls!r}")
            if self.box is not None:
                raise ValueError("System.walls and System.box exclude each other: the walls "
                                 "define their own periodic cell (Walls.length, depth)")
            # (a zero shear is what this method sets itself, so dataclasses.replace works)
            if self.flow is not None and not (isinstance(self.flow, SimpleShear)
                                              and self.flow.rate == 0.0):
                raise ValueError("System.flow must be left unset with walls: the walls drive "
                                 "the flow (gamma_dot = 2 Walls.speed / Walls.gap, or "
                                 "PlaneWall.shear_rate)")
            if not self.monolayer:
                raise ValueError("System.monolayer must be True with walls (the paper's "
                                 "monolayer cell)")
            setf(self, "flow", SimpleShear(0.0))
        if self.flow is None:
            setf(self, "flow", SimpleShear(0.0 if self.box is not None else 1.0))
        if not isinstance(self.flow, SimpleShear):
            raise ValueError(f"System.flow must be an sd.SimpleShear or None, got {self.flow!r}")
        setf(self, "monolayer", as_bool("System.monolayer", self.monolayer))
        if self.n_bodies == 0 and self.walls is None:
            raise ValueError("System needs at least one fiber or sphere (fibers=[], spheres=[]); "
                             "only a wall cell may be empty")
        min_gap = _finite("System.min_gap", self.min_gap)
        if min_gap < 0.0:
            raise ValueError(f"System.min_gap must be >= 0 (no overlap), got {self.min_gap!r}")
        setf(self, "min_gap", min_gap)
        cutoff = _finite("System.lubrication_cutoff", self.lubrication_cutoff)
        if cutoff <= 2.0:
            raise ValueError(
                f"System.lubrication_cutoff must be > 2 (a centre distance), got {cutoff!r}"
            )
        setf(self, "lubrication_cutoff", cutoff)
        floor = _finite("System.lubrication_floor", self.lubrication_floor)
        if not 0.0 < floor < 1.0:
            raise ValueError(f"System.lubrication_floor must be in (0, 1), got {floor!r}")
        setf(self, "lubrication_floor", floor)
        if self.repulsion is not None and not isinstance(self.repulsion, Repulsion):
            raise ValueError(f"System.repulsion must be an sd.Repulsion or None, got "
                             f"{self.repulsion!r}")
        tol = _finite("System.ewald_tolerance", self.ewald_tolerance)
        if not 0.0 < tol <= 1e-2:
            raise ValueError(f"System.ewald_tolerance must be in (0, 1e-2], got {tol!r}")
        setf(self, "ewald_tolerance", tol)
        if self.body_correction not in BODY_CORRECTIONS:
            raise ValueError(f"System.body_correction must be one of {BODY_CORRECTIONS} "
                             f"(sd.bodies.body_correction), got {self.body_correction!r}")
        # the one boundary model these fields describe (sd.boundaries): it checks the bodies
        # fit its cell, and answers the solver's questions about the walls, box or shear
        from sd.boundaries import resolve

        setf(self, "_boundary", resolve(self))
        fibers, spheres = self._boundary.validate(self.fibers, self.spheres, self)
        setf(self, "fibers", fibers)
        setf(self, "spheres", spheres)
        self.check_overlaps(self.body_centers(), self.body_angles())

    @property
    def boundary(self) -> Boundary:
        """The boundary model of this system (:mod:`sd.boundaries`): unbounded fluid, a
        periodic box, a Lees–Edwards cell, the paper's row cell or smooth planes."""
        return self._boundary

    @property
    def lees_edwards(self) -> bool:
        """True for a sheared periodic box (a Lees–Edwards cell)."""
        return self.box is not None and self.flow.rate != 0.0

    def strain_offset(self, t: float = 0.0) -> float:
        """Lees–Edwards offset s(t) = (γ̇ t Ly) mod Lx ∈ [0, Lx) of the image row above at
        time ``t`` (finite); 0 without a sheared box (orthorhombic cell, walls, unbounded)."""
        return self._boundary.strain_offset(_finite("t", t))

    def wrap_centers(self, centers: np.ndarray, t: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """Body centres (n_b, 2) moved into the cell [0, Lx) × [0, Ly) at time ``t``.

        In a Lees–Edwards cell a centre leaving through y = Ly re-enters at (x − s, y − Ly)
        (:func:`sd.boundaries.lees_edwards.wrap`).  Returns (wrapped centres, n2): n2 (n_b,) the
        rows
        each centre was moved down (0 for all without a box)."""
        c = np.asarray(centers, dtype=float)
        if self.box is None:
            return c.copy(), np.zeros(c.shape[0], dtype=np.int64)
        from sd.boundaries.lees_edwards import wrap

        return wrap(c[:, :2], self.box.lengths[:2], self.strain_offset(t))

    @property
    def cell(self) -> np.ndarray | None:
        """The periodic cell (Lx, Ly, Lz) of the Ewald sums: the box, the walls' cell, or None."""
        return self._boundary.cell

    # -- bodies ---------------------------------------------------------------
    @property
    def n_bodies(self) -> int:
        """Number of mobile rigid bodies (fibers first, then free spheres)."""
        return len(self.fibers) + len(self.spheres)

    @property
    def n_spheres(self) -> int:
        """Total number of spheres."""
        return sum(f.n_spheres for f in self.fibers) + len(self.spheres)

    def body_of_sphere(self) -> np.ndarray:
        """Index of the body owning each sphere (n_spheres,)."""
        counts = [f.n_spheres for f in self.fibers] + [1] * len(self.spheres)
        return np.repeat(np.arange(self.n_bodies), counts)

    def body_centers(self) -> np.ndarray:
        """Body centroids (n_bodies, 2)."""
        c = [f.center for f in self.fibers] + [s.center for s in self.spheres]
        return np.asarray(c, dtype=float).reshape(-1, 2)


    def body_angles(self) -> np.ndarray:
        """Body angles θ (n_bodies,); free spheres carry their spin angle (start 0)."""
        return np.asarray([f.angle for f in self.fibers] + [0.0] * len(self.spheres), dtype=float)

    def body_offsets(self) -> list[np.ndarray]:
        """Body-frame sphere offsets (n_k, 2) for each body."""
        return [f.body_offsets() for f in self.fibers] + [np.zeros((1, 2)) for _ in self.spheres]

    def external_loads(self) -> np.ndarray:
        """External (Fx, Fy, Tz) on each body (n_bodies, 3)."""
        rows = [(*f.force, f.torque) for f in self.fibers] + [
            (*s.force, s.torque) for s in self.spheres
        ]
        return np.asarray(rows, dtype=float).reshape(-1, 3)

    @property
    def force_unit(self) -> float:
        """6πμa·U_ref in solver units, the unit of ``Repulsion.F0`` (the paper scales forces
        by 6πηaU): U_ref is the wall speed U in the wall cell, γ̇a in unbounded shear and
        above a single plane, and 1 (6πμa² per time unit) with no flow (a periodic box, or
        walls / a plane at rest: a repulsion must not vanish with the shear)."""
        u_ref = self._boundary.reference_speed
        return 6.0 * math.pi * (u_ref if u_ref > 0 else 1.0)

    def loads(self, centers: np.ndarray, angles: np.ndarray, t: float = 0.0,
              sphere_forces: np.ndarray | None = None) -> np.ndarray:
        """External (Fx, Fy, Tz) on each body at this configuration (n_bodies, 3): the
        given forces/torques plus the inter-particle repulsion (:mod:`sd.dynamics.forces`); ``t``
        places the Lees–Edwards images of a sheared box.

        ``sphere_forces``: the repulsion on each sphere if already computed
        (:meth:`repulsion_on_spheres`), so that it is evaluated once per solve.
        """
        out = self.external_loads()
        if self.repulsion is None or self.n_bodies == 0:
            return out
        if sphere_forces is None:
            sphere_forces = self.repulsion_on_spheres(centers, angles, t=t)
        x = self.sphere_positions(centers, angles)
        return out + body_loads(sphere_forces, x, self.body_of_sphere(),
                                np.asarray(centers, dtype=float)[:, :2], self.n_bodies)

    def repulsion_on_spheres(
        self, centers: np.ndarray, angles: np.ndarray, virial: bool = False, t: float = 0.0
    ) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
        """The repulsion (paper eq 7) on each sphere (n_spheres, 2); zeros without one.

        Per sphere (not summed into bodies) because the particle stress needs where on a
        body each force acts (its moment about the centroid, :mod:`sd.dynamics.solver`);
        ``virial=True`` also returns the pair virial Σ r_αβ ⊗ F_αβ (2, 2)
        (:func:`sd.dynamics.forces.repulsion_forces`).
        """
        if self.repulsion is None or self.n_bodies == 0:
            zero = np.zeros((self.n_spheres, 2))
            return (zero, np.zeros((2, 2))) if virial else zero
        x = self.sphere_positions(centers, angles)
        body = self.body_of_sphere()
        cell = None if self.cell is None else self.cell[:2]
        return repulsion_forces(x, body, self.repulsion, self.force_unit, cell,
                                self._boundary.repulsion_planes(),
                                shear=self.strain_offset(t), virial=virial)

    def sphere_positions(
        self, centers: np.ndarray | None = None, angles: np.ndarray | None = None
    ) -> np.ndarray:
        """Sphere centres (n_spheres, 3) for body centres/angles (default: initial ones)."""
        centers = self.body_centers() if centers is None else np.asarray(centers, float)
        angles = self.body_angles() if angles is None else np.asarray(angles, float)
        out = np.zeros((self.n_spheres, 3))
        i = 0
        for b, off in enumerate(self.body_offsets()):
            c, s = math.cos(angles[b]), math.sin(angles[b])
            n = off.shape[0]
            out[i : i + n, 0] = centers[b, 0] + c * off[:, 0] - s * off[:, 1]
            out[i : i + n, 1] = centers[b, 1] + s * off[:, 0] + c * off[:, 1]
            i += n
        return out

    def check_overlaps(self, centers: np.ndarray, angles: np.ndarray, t: float = 0.0) -> None:
        """Raise :class:`OverlapError` if spheres of different bodies overlap (gap < min_gap).

        Uses the minimum image in a periodic box (the Lees–Edwards image at time ``t`` in
        a sheared box).  Pairs are found with a k-d tree, so the check costs O(N log N)
        and is run by every solve.
        """
        from scipy.spatial import cKDTree

        x = self.sphere_positions(centers, angles)[:, :2]
        if not np.all(np.isfinite(x)):
            raise ValueError("body centres/angles must be finite (got NaN or inf)")
        hit = self._boundary.wall_overlap(x[:, 1], self.min_gap)
        if hit is not None:
            i = hit.sphere
            b = int(self.body_of_sphere()[i])
            raise OverlapError(f"body {b}: {hit.message}", bodies=(b, -1), spheres=(i, -1),
                               distance=hit.distance)
        if x.shape[0] < 2:
            return
        body = self.body_of_sphere()
        reach = 2.0 + self.min_gap - 1e-12
        shear = self.strain_offset(t)
        if shear != 0.0:
            from sd.boundaries.lees_edwards import pairs_within

            pairs, d = pairs_within(x, reach, self.cell[:2], shear)
            if len(pairs) == 0:
                return
            sel = body[pairs[:, 0]] != body[pairs[:, 1]]
            pairs, d = pairs[sel], d[sel]
            if len(pairs) == 0:
                return
        else:
            if self.cell is not None:
                L = self.cell[:2]
                tree = cKDTree(periodic_wrap(x, L), boxsize=L)
            else:
                tree = cKDTree(x)
            pairs = tree.query_pairs(reach, output_type="ndarray")
            if len(pairs) == 0:
                return
            pairs = pairs[body[pairs[:, 0]] != body[pairs[:, 1]]]
            if len(pairs) == 0:
                return
            d = x[pairs[:, 1]] - x[pairs[:, 0]]
            if self.cell is not None:
                d -= L * np.round(d / L)
        r = np.sqrt((d**2).sum(-1))
        k = int(np.argmin(r))
        i, j = (int(v) for v in pairs[k])
        raise OverlapError(
            f"spheres {i} (body {body[i]}) and {j} (body {body[j]}) overlap: centre "
            f"distance {r[k]:.6g} < {2.0 + self.min_gap:.6g} (2a + System.min_gap); "
            "move the fibers/spheres apart",
            bodies=(int(body[i]), int(body[j])),
            spheres=(i, j),
            distance=float(r[k]),
        )
