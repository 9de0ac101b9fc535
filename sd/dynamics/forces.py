r"""Inter-particle forces: the short-range repulsion of the paper (eq 7).

Between spheres α, β of different bodies at surface gap ε = r − 2 (a = 1),

    F_αβ = F0 τ e^{−τε} / (1 − e^{−τε}) e_αβ,

the force exerted by β on α along the unit vector e_αβ from β to α (Dratler & Schowalter
1996; Nott & Brady 1994; paper eq 7), so it is repulsive and grows like F0/ε at contact.
Optionally the same law acts between a sphere and a wall plane (ε = gap to the plane).
``F0`` is given in units of 6πμa·U_ref (the paper scales forces by 6πηaU): U_ref is the
wall speed U in the wall cell and γ̇a otherwise.  The force is negligible (< 1e-12 F0 τ)
beyond ε_c = 28/τ, where pairs are cut off.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from sd.nearfield import periodic_wrap

__all__ = ["Repulsion", "repulsion_forces", "body_loads"]


@dataclass(frozen=True)
class Repulsion:
    """Paper eq 7 between spheres of different bodies: ``F0`` (> 0, units 6πμa·U_ref),
    range 1/``tau`` (> 0); ``walls=True`` also between spheres and the wall planes."""

    F0: float = 0.01
    tau: float = 100.0
    walls: bool = False

    def __post_init__(self) -> None:
        for name in ("F0", "tau"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float, np.floating)) or not (
                    math.isfinite(v) and v > 0):
                raise ValueError(f"Repulsion.{name} must be a finite number > 0, got {v!r}")
            object.__setattr__(self, name, float(v))
        if not isinstance(self.walls, (bool, np.bool_)):
            raise ValueError(f"Repulsion.walls must be True or False, got {self.walls!r}")

    @property
    def gap_cutoff(self) -> float:
        """Surface gap beyond which the force is dropped (e^{−τε} < 1e-12)."""
        return 28.0 / self.tau

    def magnitude(self, gap: np.ndarray, force_unit: float) -> np.ndarray:
        """|F| at surface gaps ``gap`` (> 0) in solver units (force_unit = 6π U_ref)."""
        e = np.exp(-self.tau * np.asarray(gap, dtype=float))
        return force_unit * self.F0 * self.tau * e / (1.0 - e)


def repulsion_forces(
    x: np.ndarray,
    body: np.ndarray,
    rep: Repulsion,
    force_unit: float,
    cell_xy: np.ndarray | None = None,
    planes: tuple[float, ...] | None = None,
    shear: float = 0.0,
    virial: bool = False,
) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    """Forces (N, 2) on the spheres at ``x`` (N, 2 or 3) from eq 7.

    Pairs of spheres of different bodies (``body`` labels) closer than the cut-off, with
    the minimum image in a periodic cell (``cell_xy``; ``shear`` its Lees–Edwards offset,
    :mod:`sd.boundaries.lees_edwards`); with ``planes`` = (y_lower, y_upper) or (y_lower,) and
    ``rep.walls`` also the sphere–plane repulsion.  Overlapping pairs (ε ≤ 0) raise
    ``ValueError``: the law is singular there.

    ``virial=True`` also returns W = Σ_pairs r_αβ ⊗ F_αβ (2, 2), r_αβ = x_α − x_β (minimum
    image) and F_αβ the force on α: the pair forces' contribution −W/V to the bulk
    stress (the sphere–plane forces are normal to the plane, applied below the sphere,
    and add nothing to its xy part).
    """
    x2 = np.asarray(x, dtype=float)[:, :2]
    n = x2.shape[0]
    f = np.zeros((n, 2))
    W = np.zeros((2, 2))
    reach = 2.0 + rep.gap_cutoff
    pairs, d = np.zeros((0, 2), dtype=np.int64), np.zeros((0, 2))
    if n > 1 and cell_xy is not None and shear != 0.0:
        from sd.boundaries.lees_edwards import pairs_within

        pairs, d = pairs_within(x2, reach, np.asarray(cell_xy, dtype=float), shear)
        d = -d  # from j to i
    elif n > 1:
        if cell_xy is not None:
            L = np.asarray(cell_xy, dtype=float)
            tree = cKDTree(periodic_wrap(x2, L), boxsize=L)
        else:
            tree = cKDTree(x2)
        pairs = tree.query_pairs(reach, output_type="ndarray")
        if len(pairs):
            d = x2[pairs[:, 0]] - x2[pairs[:, 1]]  # from j to i
            if cell_xy is not None:
                d -= L * np.round(d / L)
    if len(pairs):
        keep = body[pairs[:, 0]] != body[pairs[:, 1]]
        pairs, d = pairs[keep], d[keep]
    if len(pairs):
        r = np.sqrt((d**2).sum(1))
        gap = r - 2.0
        if np.any(gap <= 0.0):
            raise ValueError("repulsion: overlapping spheres (gap <= 0), eq 7 is singular")
        fij = (rep.magnitude(gap, force_unit) / r)[:, None] * d
        np.add.at(f, pairs[:, 0], fij)
        np.add.at(f, pairs[:, 1], -fij)
        W = d.T @ fij
    if planes is not None and rep.walls:
        # planes[0] has the fluid above it (lower wall), planes[1] (if any) below it
        for plane, sign in zip(planes, (1.0, -1.0)[: len(planes)], strict=True):
            gap = sign * (x2[:, 1] - plane) - 1.0
            m = gap < rep.gap_cutoff
            if np.any(gap[m] <= 0.0):
                raise ValueError("repulsion: a sphere overlaps a wall plane (gap <= 0)")
            f[m, 1] += sign * rep.magnitude(gap[m], force_unit)
    return (f, W) if virial else f


def body_loads(f: np.ndarray, x: np.ndarray, body: np.ndarray, centers: np.ndarray,
               n_bodies: int) -> np.ndarray:
    """Sum sphere forces (N, 2) into body loads (Fx, Fy, Tz about each centroid) (nb, 3)."""
    d = np.asarray(x, dtype=float)[:, :2] - centers[body]
    out = np.zeros((n_bodies, 3))
    np.add.at(out, body, np.column_stack([f, d[:, 0] * f[:, 1] - d[:, 1] * f[:, 0]]))
    return out
