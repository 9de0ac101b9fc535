r"""The paper's wall cell: two walls of fixed spheres, a pure-fluid layer, Couette shear.

Model (the paper, section 2, Fig 1; Nott & Brady 1994; Singh & Nott 2000):

* Each wall is a row of touching (``spacing`` 2) spheres that moves rigidly with the
  wall's prescribed velocity, lower wall −U, upper +U along x, no rotation.  The
  wall planes are y = 0 and y = H; the wall spheres sit *outside* the gap, tangent to
  their plane: lower row centres at y = −1, upper at y = H + 1 (CONVENTIONS.md), at
  x_k = (k + ½) spacing ∓ U t.  A mobile sphere touching the lower plane (centre
  y = 1) then also touches the wall sphere below it.
* Periodicity: below the lower row a layer of pure fluid of thickness
  ``fluid_layer`` separates it from the image of the upper row, so the cell is
  periodic in y with Ly = H + 4 + fluid_layer (paper: "a layer of fluid below the
  lower wall"), periodic in x with Lx = ``length`` and in z with Lz = ``depth``
  (the monolayer and the wall rows are replicated in z; see the ``wall_cell_z`` case
  for how Lz was chosen).  The far field is the Ewald-summed M∞ of :mod:`sd.farfield.ewald`.
* Mixed problem (paper eqs 4–6): the walls' velocities are given and their forces
  unknown, the particles' forces are given and their velocities unknown.  No ambient
  flow is imposed: the walls drive the flow, γ̇ = 2U/H (paper eq 10).
* Exact sphere–wall interaction (Durlofsky & Brady 1989: "the wall is a plane" for the
  near field).  For a mobile sphere i at gap δ from a plane, the far field alone gives,
  with the walls' velocities prescribed, the force f_i = R_ss (v_i − u_bg) where
  R_ss = (M_ii − M_iW M_WW⁻¹ M_Wi)⁻¹ is its resistance next to the wall spheres W and
  u_bg = M_iW M_WW⁻¹ v_W the wall-driven background flow, both from the same M∞.  The
  exact sphere–plane result is f_i = R_ex (v_i − v_c) − R_ex,E e_c, with R_ex from
  :mod:`sd.nearfield.sphere_plane` (Brenner 1961; O'Neill 1964; Dean & O'Neill 1963; Goldman,
  Cox & Brenner 1967) and (v_c, e_c) the Couette flow u_c(y) = U(2y/H − 1),
  Ω_c = −γ̇/2, E_c = γ̇/2 (e_x e_y + e_y e_x), which satisfies no-slip on both planes.
  The double-counting rule: the difference

      R_wall − R_wall,∞ = w(δ) (R_ex − R_ss)        on (U_x, U_y, Ω_z)
      f_wall            = w(δ) [−R_ex v_c − R_ex,E e_c + R_ss u_bg]

  is added (R_wall,∞ = R_ss − R_alone is the wall interaction M∞ already holds through
  the wall spheres, R_wall = R_ex − R_alone the exact one), so that a lone sphere near
  the wall feels exactly the plane wall.  The taper w(δ) = 1 for δ ≤ δ₁, a half cosine
  down to 0 at δ_c (``WALL_INNER``, ``WALL_CUTOFF``) makes the correction vanish away
  from the wall, where the bumpy wall is left as the paper has it.  Pair lubrication
  between a mobile sphere and a wall sphere is not used (the wall is a plane for
  lubrication), and pair lubrication between mobile spheres acts on the motion relative
  to the Couette flow.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from sd.bodies.system import Fiber, Sphere
    from sd.boundaries.base import WallOverlap

__all__ = [
    "Walls",
    "PlaneWall",
    "MODELS",
    "DEFAULT_FLUID_LAYER",
    "DEFAULT_DEPTH",
    "DEFAULT_LENGTH",
    "NominalLength",
    "WALL_CUTOFF",
    "WALL_INNER",
    "plane_resistance",
    "taper",
    "check_gap_bodies",
    "gap_overlap",
    "wall_shear_stress",
    "couette_wall_shares",
]

#: Default thickness of the pure-fluid layer below the lower wall (units of a), from the
#: ``wall_cell_z`` case: the probe profile between the walls does not change with it.
DEFAULT_FLUID_LAYER = 40.0
#: Default z period of the cell (units of a), see the ``wall_cell_z`` case.
DEFAULT_DEPTH = 8.0
#: Default x period L_x of the row cell, and the nominal L_x of isolated planes (the wall
#: area A_W = L_x L_z per body that turns their excess wall force into η_r).
DEFAULT_LENGTH = 80.0


class NominalLength(float):
    """The L_x of isolated planes (``Walls(model="plane", length=None)``): a plain float
    (the nominal :data:`DEFAULT_LENGTH`, for the wall area A_W) marked so that the cell
    stays isolated when the Walls are copied (``dataclasses.replace``)."""

    def __repr__(self) -> str:
        return "None"
#: The exact sphere–plane correction acts fully for gaps δ ≤ WALL_INNER and is tapered
#: to zero at δ = WALL_CUTOFF (units of a); see the ``free_sphere_wall`` case.
WALL_INNER = 2.0
WALL_CUTOFF = 4.0
#: Wall models of :class:`Walls`: the paper's rows of spheres, or smooth no-slip planes.
MODELS = ("spheres", "plane")


def _num(name: str, value: object, owner: str = "Walls") -> float:
    """``value`` as a finite float; a ValueError naming ``owner.name`` otherwise."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{owner}.{name} must be a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{owner}.{name} must be finite, got {value!r}")
    return v


@dataclass(frozen=True)
class Walls:
    """Two plane walls at y = 0 (moving at −U) and y = H (at +U), each a row of spheres.

    ``gap`` H, ``speed`` U (γ̇ = 2U/H), ``length`` Lx of the periodic cell (a multiple
    of ``spacing``), ``spacing`` centre distance of the wall spheres (≥ 2),
    ``fluid_layer`` thickness of the pure-fluid layer below the lower wall row
    (None: :data:`DEFAULT_FLUID_LAYER`), ``depth`` the cell's z period Lz (None:
    :data:`DEFAULT_DEPTH`).

    ``model="spheres"`` (default) is the paper's cell.  ``model="plane"`` is two smooth
    no-slip planes y = 0, y = H moving at ∓U (Couette flow between them) with the
    Rotne–Prager–Blake far field (:mod:`sd.farfield.blake`, the two walls superposed) and the
    exact sphere–plane near field (:mod:`sd.boundaries.planes`): no wall spheres, no fluid layer and
    no periodic cell — the bodies' hydrodynamics is unbounded along the walls.  For
    the plane model ``length`` × ``depth`` is only the nominal wall area A_W per cell
    that turns the excess wall force into η_r (a dilute periodic array's area per
    cell); ``spacing`` and ``fluid_layer`` are unused.

    ``speed`` 0 (walls at rest, no shear) is allowed for the plane model only: there the
    bodies' motion and the wall forces are still computed and η_r (both estimates) is
    NaN, as it has no shear to be defined by.  The sphere-row model needs U > 0 (its
    η_r divides by the sheared empty cell's stress, and its time unit is a/U).
    """

    gap: float = 40.0
    speed: float = 1.0
    length: float | None = None
    spacing: float = 2.0
    fluid_layer: float | None = None
    depth: float | None = None
    model: str = "spheres"

    def __post_init__(self) -> None:
        setf = object.__setattr__
        gap = _num("gap", self.gap)
        if gap < 4.0:
            raise ValueError(f"Walls.gap must be >= 4 (room for one sphere diameter), got {gap!r}")
        setf(self, "gap", gap)
        speed = _num("speed", self.speed)
        if speed < 0.0:
            raise ValueError(f"Walls.speed must be >= 0, got {speed!r}")
        if speed == 0.0 and self.model == "spheres":
            raise ValueError(
                "Walls.speed must be > 0 with model='spheres': the paper's cell is sheared "
                "by its walls and η_r is normalised by the empty cell's wall stress, which "
                "vanishes at rest; for two walls at rest use model='plane' (η_r is then "
                f"NaN), got speed {speed!r}")
        setf(self, "speed", speed)
        spacing = _num("spacing", self.spacing)
        if spacing < 2.0:
            raise ValueError(f"Walls.spacing must be >= 2 (wall spheres may not overlap), "
                             f"got {spacing!r}")
        setf(self, "spacing", spacing)
        if self.model == "plane" and (self.length is None
                                      or isinstance(self.length, NominalLength)):
            setf(self, "length", NominalLength(DEFAULT_LENGTH))  # isolated planes
        else:
            length = DEFAULT_LENGTH if self.length is None else _num("length", self.length)
            if self.model == "plane":
                if length <= 2.0:
                    raise ValueError(f"Walls.length (the x period of the periodic plane cell) "
                                     f"must be > 2 (one sphere diameter), got {length!r}; "
                                     "length=None gives isolated planes")
            else:
                n = length / spacing
                if length < 2 * spacing or abs(n - round(n)) > 1e-9 * n:
                    raise ValueError(
                        f"Walls.length must be a multiple (>= 2) of Walls.spacing so the wall "
                        f"rows are periodic, got length {length!r} with spacing {spacing!r}"
                    )
            setf(self, "length", length)
        layer = DEFAULT_FLUID_LAYER if self.fluid_layer is None else _num(
            "fluid_layer", self.fluid_layer)
        if layer < 0.0:
            raise ValueError(f"Walls.fluid_layer must be >= 0, got {layer!r}")
        setf(self, "fluid_layer", layer)
        depth = DEFAULT_DEPTH if self.depth is None else _num("depth", self.depth)
        if depth <= 2.0:
            raise ValueError(f"Walls.depth must be > 2 (one sphere diameter), got {depth!r}")
        setf(self, "depth", depth)
        if self.model not in MODELS:
            raise ValueError(f"Walls.model must be 'spheres' (the paper's rows of spheres) or "
                             f"'plane' (smooth no-slip planes), got {self.model!r}")

    # -- geometry ---------------------------------------------------------------------
    @property
    def shear_rate(self) -> float:
        """γ̇ = 2U/H (paper eq 10)."""
        return 2.0 * self.speed / self.gap

    @property
    def periodic(self) -> bool:
        """Whether the bodies see a periodic cell along the walls (the row cell, and planes
        given a ``length``); False for isolated planes."""
        return not isinstance(self.length, NominalLength)

    @property
    def n_per_wall(self) -> int:
        """Number of spheres in each wall row (per cell); 0 for the plane model."""
        if self.model == "plane":
            return 0
        return int(round(self.length / self.spacing))

    @property
    def cell(self) -> np.ndarray | None:
        """Periodic cell (Lx, Ly, Lz): Ly = H + 4 + fluid_layer; None for the plane model."""
        if self.model == "plane":
            return None
        return np.array([self.length, self.gap + 4.0 + self.fluid_layer, self.depth])

    @property
    def planes(self) -> tuple[tuple[float, int], ...]:
        """The wall planes as (y, side): side +1 for fluid above (lower wall), −1 below."""
        return ((0.0, 1), (self.gap, -1))

    @property
    def area(self) -> float:
        """Area A_W of either wall in one cell, Lx·Lz (paper eq 9)."""
        return self.length * self.depth

    def wall_positions(self, t: float = 0.0, x_ref: float | None = None) -> np.ndarray:
        """Wall-sphere centres (2·n, 3) at time t: lower row first, then upper (none for
        the plane model).

        ``x_ref``: the rows are given as the periodic images within ±Lx/2 of it (the
        torque reference, see :meth:`wall_velocities`); default Lx/2.
        """
        n = self.n_per_wall
        base = (np.arange(n) + 0.5) * self.spacing
        L = self.length
        xr = 0.5 * L if x_ref is None else float(x_ref)
        out = np.zeros((2 * n, 3))
        for w, (sign, y) in enumerate(((-1.0, -1.0), (1.0, self.gap + 1.0))):
            x = base + sign * self.speed * t
            x = xr - 0.5 * L + np.mod(x - (xr - 0.5 * L), L)
            out[w * n : (w + 1) * n, 0] = x
            out[w * n : (w + 1) * n, 1] = y
        return out

    def wall_velocities(self) -> np.ndarray:
        """Prescribed body velocities (Ux, Uy, Ωz) of the lower and upper wall (2, 3)."""
        return np.array([[-self.speed, 0.0, 0.0], [self.speed, 0.0, 0.0]])

    def plane_y(self) -> np.ndarray:
        """The wall planes (y = 0, y = H)."""
        return np.array([0.0, self.gap])

    def couette(self, y: np.ndarray) -> np.ndarray:
        """Couette velocity u_c(y) = U (2y/H − 1) (no slip on both planes)."""
        return self.speed * (2.0 * np.asarray(y, dtype=float) / self.gap - 1.0)

    def outside(self, y: np.ndarray, min_gap: float = 0.0) -> np.ndarray:
        """Indices of the sphere centres (radius 1) closer than ``min_gap`` to a wall plane."""
        y = np.asarray(y, dtype=float)
        lo, hi = 1.0 + min_gap - 1e-12, self.gap - 1.0 - min_gap + 1e-12
        return np.flatnonzero((y < lo) | (y > hi))


@dataclass(frozen=True)
class PlaneWall:
    """One smooth no-slip plane y = 0 at rest with the simple shear u = γ̇ y e_x above it.

    For single-body studies near one wall (the other far away): the far field is the
    Rotne–Prager–Blake mobility (:mod:`sd.farfield.blake`), the near field the exact sphere–plane
    resistance (:mod:`sd.boundaries.planes`); no periodic cell, unbounded along the wall.
    ``State.wall_force[0]`` is then the net force (Fx, Fy) the bodies' disturbance puts
    on the plane, which momentum balance makes Σ (forces the spheres exert on the
    fluid) — zero for force-free bodies.
    """

    shear_rate: float = 1.0

    def __post_init__(self) -> None:
        rate = _num("shear_rate", self.shear_rate, owner="PlaneWall")
        object.__setattr__(self, "shear_rate", rate)

    model = "plane"
    n_per_wall = 0
    cell = None
    speed = 0.0
    periodic = False  #: unbounded along the wall (as ``Walls.periodic``)

    @property
    def planes(self) -> tuple[tuple[float, int], ...]:
        """The wall plane as (y, side): y = 0, fluid above."""
        return ((0.0, 1),)

    def plane_y(self) -> np.ndarray:
        """The wall plane (y = 0)."""
        return np.array([0.0])

    def couette(self, y: np.ndarray) -> np.ndarray:
        """The imposed shear u(y) = γ̇ y (no slip on the plane at rest)."""
        return self.shear_rate * np.asarray(y, dtype=float)

    def wall_positions(self, t: float = 0.0, x_ref: float | None = None) -> np.ndarray:
        """No wall spheres: an empty (0, 3) array."""
        return np.zeros((0, 3))

    def outside(self, y: np.ndarray, min_gap: float = 0.0) -> np.ndarray:
        """Indices of the sphere centres (radius 1) closer than ``min_gap`` to the plane."""
        y = np.asarray(y, dtype=float)
        return np.flatnonzero(y < 1.0 + min_gap - 1e-12)


# -------------------------------------------------------------------------------------
# Exact sphere–plane resistance in the cell's coordinates
# -------------------------------------------------------------------------------------


def taper(delta: np.ndarray) -> np.ndarray:
    """w(δ): 1 for δ ≤ WALL_INNER, half cosine to 0 at WALL_CUTOFF, 0 beyond."""
    d = np.asarray(delta, dtype=float)
    s = np.clip((d - WALL_INNER) / (WALL_CUTOFF - WALL_INNER), 0.0, 1.0)
    return 0.5 * (1.0 + np.cos(math.pi * s))


def plane_resistance(delta: np.ndarray, upper: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Exact resistance of a sphere at gap δ from a plane, in the cell's coordinates.

    Returns (R_KK (n, 3, 3), R_KE (n, 3)): forces/torque (F_x, F_y, T_z) exerted on the
    fluid (CONVENTIONS.md) per unit (U_x, U_y, Ω_z) relative to the wall flow, and per
    unit of the shear strain component e_3 = (E_xy + E_yx)/√2 (generalised velocity −e).
    From Goldman, Cox & Brenner's functions (their (x, y, z), z normal, is our
    (x, −z, y) above the lower plane; their forces act on the sphere):
    F_x = −6π Ft U_x + 6π Fr Ω_z, T_z = 8π Tt U_x − 8π Tr Ω_z, F_y = 6π Fn U_y; and the
    sphere held fixed in the shear (F = 6π h S Fs, T = 4π S Ts) fixes the strain column
    R_xE = √2 (6π h Fs + 6π h Ft + 3π Fr), R_zE = −√2 (4π Ts + 8π h Tt + 4π Tr), which
    vanish for an isolated sphere.  The upper plane is the mirror y → −y (U_y, Ω_z and
    e_3 change sign).
    """
    from sd.nearfield.sphere_plane import resistance

    d = np.asarray(delta, dtype=float)
    Ft, Tt, Fr, Tr, Fs, Ts, Fn = resistance(d).T[:7]
    h = 1.0 + d
    pi = math.pi
    kk = np.zeros((d.size, 3, 3))
    kk[:, 0, 0] = -6 * pi * Ft
    kk[:, 1, 1] = 6 * pi * Fn
    kk[:, 2, 2] = -8 * pi * Tr
    # reciprocal theorem: 6π Fr = 8π Tt; use the mean of the two exact solutions
    c = 0.5 * (6 * pi * Fr + 8 * pi * Tt)
    kk[:, 0, 2] = kk[:, 2, 0] = c
    ke = np.zeros((d.size, 3))
    ke[:, 0] = math.sqrt(2) * (6 * pi * h * Fs + 6 * pi * h * Ft + 3 * pi * Fr)
    ke[:, 2] = -math.sqrt(2) * (4 * pi * Ts + 8 * pi * h * Tt + 4 * pi * Tr)
    up = np.asarray(upper, dtype=bool)
    if up.any():
        D = np.array([1.0, -1.0, -1.0])
        kk[up] = kk[up] * D[None, :, None] * D[None, None, :]
        ke[up] = -ke[up] * D[None, :]
    return kk, ke


# -------------------------------------------------------------------------------------
# What the two-wall models (rows and planes) share
# -------------------------------------------------------------------------------------
def check_gap_bodies(walls: Walls, fibers: tuple[Fiber, ...], spheres: tuple[Sphere, ...]
                     ) -> None:
    """Bodies fit the wall cell: inside the gap, shorter than L_x (``ValueError``); a fiber
    longer than H is allowed with a warning (it cannot turn)."""
    w = walls
    for i, f in enumerate(fibers):
        length = f.length
        if length > w.length:
            raise ValueError(
                f"System.fibers[{i}]: a fiber of length {length:g} is longer than the cell "
                f"(Walls.length = {w.length:g}); it would overlap its own periodic image"
            )
        if length > w.gap:
            warnings.warn(
                f"System.fibers[{i}] (length {length:g}) cannot turn in the gap "
                f"H = {w.gap:g}: it will stop against a wall",
                stacklevel=5,
            )
    for i, b in enumerate(list(fibers) + list(spheres)):
        if not 0.0 < b.center[1] < w.gap:
            raise ValueError(
                f"body {i} has its centroid at y = {b.center[1]:g}, outside the gap "
                f"0 < y < {w.gap:g} (Walls.gap)"
            )


def gap_overlap(walls: Walls, y: np.ndarray, min_gap: float) -> WallOverlap | None:
    """The first sphere (centre heights ``y``) closer than ``min_gap`` to y = 0 or y = H."""
    from sd.boundaries.base import WallOverlap

    bad = walls.outside(y, min_gap)
    if not bad.size:
        return None
    i = int(bad[0])
    gap = walls.gap
    return WallOverlap(
        i, f"sphere {i} at y = {y[i]:.6g} overlaps a wall plane: sphere centres must lie in "
        f"[{1 + min_gap:g}, {gap - 1 - min_gap:g}] (radius 1 + System.min_gap from y = 0 "
        f"and y = H = {gap:g})", float(min(y[i], gap - y[i])))


def couette_wall_shares(y: np.ndarray, F_x: np.ndarray, T_z: np.ndarray, s3: np.ndarray,
                        H: float) -> tuple[float, float]:
    """The excess x force on the lower and the upper plane (y = 0, H) of forces ``F_x``,
    torques ``T_z`` and stresslet e₃ coordinates ``s3`` exerted on the fluid at heights
    ``y``, by the reciprocal theorem with the auxiliary Couette flows of one plane moving
    (:mod:`sd.boundaries.planes`): Σ_i [F_i·û(y_i) + T_i·ω̂ + S_i:ê]."""
    e3 = 1.0 / (math.sqrt(2.0) * H)  # |ê| in the b3 coordinate: (xy + yx)/(2H) → √2/(2H)
    lower = np.sum(F_x * (1.0 - y / H) + T_z / (2.0 * H) - s3 * e3)
    upper = np.sum(F_x * (y / H) - T_z / (2.0 * H) + s3 * e3)
    return float(lower), float(upper)


def wall_shear_stress(walls: Walls, wall_force: np.ndarray) -> float:
    """σ_xy = F_x^W / A_W (paper eq 9), the mean of both walls (lower pushed +x, upper −x)."""
    return float(0.5 * (wall_force[0, 0] - wall_force[1, 0]) / walls.area)
