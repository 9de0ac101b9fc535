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
  for how Lz was chosen).  The far field is the Ewald-summed M∞ of :mod:`sd.ewald`.
* Mixed problem (paper eqs 4–6): the walls' velocities are given and their forces
  unknown, the particles' forces are given and their velocities unknown.  No ambient
  flow is imposed: the walls drive the flow, γ̇ = 2U/H (paper eq 10).
* Lubrication with the wall (Durlofsky & Brady 1989: "the wall is a plane"): a mobile
  sphere at gap δ = y − 1 (or H − 1 − y) gets the singular sphere–plane resistance of
  translation and rotation, relative to the Couette flow u_c(y) = U(2y/H − 1) and
  Ω_c = −γ̇/2 that satisfies no-slip on both planes.  As forces/torque exerted on the
  fluid (CONVENTIONS.md), above the lower plane,

      F_y = 6π [1/δ + (1/5) ℓ] U_y                                  (Brenner 1961)
      F_x = 6π (8/15) ℓ (U_x − u_c) + (4π/5) ℓ (Ω_z − Ω_c)
      T_z = (4π/5) ℓ (U_x − u_c) + 8π (2/5) ℓ (Ω_z − Ω_c)         (Goldman, Cox &
                                                              Brenner 1967, I, 2.65, 3.13)

  with ℓ = ln(1/δ); the upper plane is the mirror image (the coupling changes sign). Each
  singular function taken minus its value at the wall cut-off δ_c so that the
  correction vanishes continuously there.  This is the double-counting rule: the far
  field M∞ already holds the sphere's interaction with the wall spheres (regular in
  δ), so only the singular near-contact terms, which no far-field sum produces, are
  added.  The regular O(1) parts of the exact sphere–plane functions are left to the
  bumpy wall's far field; the ``free_sphere_wall`` case measures what that costs
  against Goldman, Cox & Brenner.  No pair lubrication is used between a mobile
  sphere and a wall sphere (the paper treats the wall as a plane for lubrication).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "Walls",
    "DEFAULT_FLUID_LAYER",
    "DEFAULT_DEPTH",
    "WALL_CUTOFF",
    "wall_lubrication",
]

#: Default thickness of the pure-fluid layer below the lower wall (units of a), from the
#: ``wall_cell_z`` case: the probe profile between the walls does not change with it.
DEFAULT_FLUID_LAYER = 10.0
#: Default z period of the cell (units of a), see the ``wall_cell_z`` case.
DEFAULT_DEPTH = 4.0
#: Sphere–plane lubrication acts for gaps δ < WALL_CUTOFF (units of a).
WALL_CUTOFF = 2.5


def _num(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"Walls.{name} must be a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"Walls.{name} must be finite, got {value!r}")
    return v


@dataclass(frozen=True)
class Walls:
    """Two plane walls at y = 0 (moving at −U) and y = H (at +U), each a row of spheres.

    ``gap`` H, ``speed`` U (γ̇ = 2U/H), ``length`` Lx of the periodic cell (a multiple
    of ``spacing``), ``spacing`` centre distance of the wall spheres (≥ 2),
    ``fluid_layer`` thickness of the pure-fluid layer below the lower wall row
    (None: :data:`DEFAULT_FLUID_LAYER`), ``depth`` the cell's z period Lz (None:
    :data:`DEFAULT_DEPTH`).  Only ``model="spheres"`` (the paper's) exists.
    """

    gap: float = 40.0
    speed: float = 1.0
    length: float = 80.0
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
        setf(self, "speed", speed)
        spacing = _num("spacing", self.spacing)
        if spacing < 2.0:
            raise ValueError(f"Walls.spacing must be >= 2 (wall spheres may not overlap), "
                             f"got {spacing!r}")
        setf(self, "spacing", spacing)
        length = _num("length", self.length)
        n = length / spacing
        if length < 2 * spacing or abs(n - round(n)) > 1e-9 * n:
            raise ValueError(
                f"Walls.length must be a multiple (>= 2) of Walls.spacing so the wall rows are "
                f"periodic, got length {length!r} with spacing {spacing!r}"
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
        if self.model != "spheres":
            raise ValueError(f"Walls.model must be 'spheres' (the paper's), got {self.model!r}")

    # -- geometry ---------------------------------------------------------------------
    @property
    def shear_rate(self) -> float:
        """γ̇ = 2U/H (paper eq 10)."""
        return 2.0 * self.speed / self.gap

    @property
    def n_per_wall(self) -> int:
        """Number of spheres in each wall row (per cell)."""
        return int(round(self.length / self.spacing))

    @property
    def cell(self) -> np.ndarray:
        """Periodic cell (Lx, Ly, Lz): Ly = H + 4 + fluid_layer."""
        return np.array([self.length, self.gap + 4.0 + self.fluid_layer, self.depth])

    @property
    def area(self) -> float:
        """Area A_W of either wall in one cell, Lx·Lz (paper eq 9)."""
        return self.length * self.depth

    def wall_positions(self, t: float = 0.0, x_ref: float | None = None) -> np.ndarray:
        """Wall-sphere centres (2·n, 3) at time t: lower row first, then upper.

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

    def check_inside(self, y: np.ndarray, min_gap: float = 0.0) -> None:
        """``ValueError`` if a sphere centre (radius 1) crosses a wall plane."""
        y = np.asarray(y, dtype=float)
        lo, hi = 1.0 + min_gap - 1e-12, self.gap - 1.0 - min_gap + 1e-12
        bad = np.flatnonzero((y < lo) | (y > hi))
        if bad.size:
            i = int(bad[0])
            raise ValueError(
                f"sphere {i} at y = {y[i]:.6g} overlaps a wall plane: sphere centres must lie in "
                f"[{1 + min_gap:g}, {self.gap - 1 - min_gap:g}] (radius 1 + System.min_gap "
                f"from y = 0 and y = H = {self.gap:g})"
            )


# -------------------------------------------------------------------------------------
# Sphere–plane lubrication (singular terms, minus their value at the cut-off)
# -------------------------------------------------------------------------------------


def _singular(delta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """1/δ + (1/5) ln(1/δ) (normal) and ln(1/δ) (tangential), minus their values at δ_c."""
    d = np.asarray(delta, dtype=float)
    dc = WALL_CUTOFF
    normal = (1.0 / d + 0.2 * np.log(1.0 / d)) - (1.0 / dc + 0.2 * math.log(1.0 / dc))
    tang = np.log(dc / d)
    return normal, tang


def wall_lubrication(
    y: np.ndarray, walls: Walls, floor: float = 1e-6
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Sphere–plane lubrication blocks of the mobile spheres (monolayer set).

    For sphere centres at heights ``y`` (n,), returns ``(idx, L, vc)``: the indices of
    the spheres within :data:`WALL_CUTOFF` of a plane, their 3 × 3 resistance blocks
    acting on (U_x, U_y, Ω_z) (forces/torque exerted on the fluid; symmetric positive
    semi-definite), and the Couette kinematics (u_c, 0, Ω_c) they are relative to.
    Gaps below ``floor`` are evaluated at the floor.  Both planes are summed.
    """
    y = np.asarray(y, dtype=float)
    n = y.size
    blocks = np.zeros((n, 3, 3))
    near = np.zeros(n, dtype=bool)
    for plane, sgn in ((0.0, 1.0), (walls.gap, -1.0)):
        delta = sgn * (y - plane) - 1.0
        m = delta < WALL_CUTOFF
        if not m.any():
            continue
        near |= m
        dn, lt = _singular(np.maximum(delta[m], floor))
        b = np.zeros((int(m.sum()), 3, 3))
        b[:, 1, 1] = 6 * math.pi * dn
        b[:, 0, 0] = 6 * math.pi * (8.0 / 15.0) * lt
        b[:, 2, 2] = 8 * math.pi * (2.0 / 5.0) * lt
        # coupling T_z <- U_x and F_x <- Ω_z: 6π (2/15) = 8π (1/10) = 4π/5 (reciprocal
        # theorem).  GCB's (x, y, z) with z normal is our (x, −z, y): their rolling torque
        # T_y = 8π Tt U > 0 on a sphere translating +x is our T_z < 0 on the sphere, so
        # the torque it exerts on the fluid is +(4π/5) ℓ U_x above the lower wall; the
        # upper wall is the mirror y -> −y, which flips Ω_z and hence the coupling.
        b[:, 0, 2] = b[:, 2, 0] = sgn * (4.0 * math.pi / 5.0) * lt
        blocks[m] += b
    idx = np.flatnonzero(near)
    vc = np.zeros((idx.size, 3))
    vc[:, 0] = walls.couette(y[idx])
    vc[:, 2] = -0.5 * walls.shear_rate
    return idx, blocks[idx], vc
