r"""Lees–Edwards geometry of a sheared periodic cell (Lees & Edwards 1972).

A periodic cell of sides (Lx, Ly, Lz) in simple shear u∞ = γ̇ y e_x is tiled by the
*sheared* lattice

    a1 = (Lx, 0, 0),   a2 = (s, Ly, 0),   a3 = (0, 0, Lz),   s(t) = (γ̇ t Ly) mod Lx,

the image row above the cell sliding at γ̇ Ly.  The disturbance velocity u − u∞ is
periodic on that lattice at each instant (Brady, Phillips, Lester & Bossis 1988); a
point at y + Ly is the same point as (x − s, y) one row down.  Only s mod Lx matters
(a2 − a1 is also a lattice vector).

Every lattice vector n1 a1 + n2 a2 + n3 a3 other than 0 has |n2| Ly ≥ Ly in y, or (n2 = 0)
the orthorhombic length ≥ min(Lx, Lz), so the lattice's shortest vector is ≥ min(L) at
any s: a cut-off below min(L)/2 sees at most one image of each pair, found by
:func:`minimum_image`.

This module holds the geometry — the offset, the minimum image, wrapping into the primary
cell, the pair search, unwrapping a saved trajectory — and the boundary model
:class:`LeesEdwards` (``System(box=sd.Box(...), flow=sd.SimpleShear(rate > 0))``).  Positions may be
(N, 2) (x, y) or (N, 3); the lengths then (2,) or (3,).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from sd.boundaries.box import PeriodicBox
from sd.nearfield import periodic_wrap

if TYPE_CHECKING:
    from sd.bodies.system import System
    from sd.boundaries.base import SolveContext
    from sd.dynamics.state import State

__all__ = ["offset", "minimum_image", "wrap", "pairs_within", "unwrap", "LeesEdwards"]


def offset(rate: float, t: float, lx: float, ly: float) -> float:
    """Lees–Edwards offset s = (γ̇ t Ly) mod Lx ∈ [0, Lx) of the image row above."""
    s = math.fmod(float(rate) * float(t) * float(ly), float(lx))
    if s < 0.0:
        s += lx
    return 0.0 if s >= lx else s


def _check(name: str, s: float) -> float:
    v = float(s)
    if not math.isfinite(v):
        raise ValueError(f"{name} (the Lees-Edwards offset) must be finite, got {s!r}")
    return v


def minimum_image(d: np.ndarray, lengths: np.ndarray, shear: float = 0.0) -> np.ndarray:
    """Reduce separations ``d`` (..., 2 or 3) by lattice vectors into the box |d_k| ≤ L_k/2.

    First whole rows in y (each row carries the offset ``shear`` in x), then x and z.
    The result is the nearest image whenever any image is nearer than min(L)/2 (module
    docstring); with shear = 0 it is the usual orthorhombic minimum image.
    """
    s = _check("shear", shear)
    L = np.asarray(lengths, dtype=float)
    out = np.array(d, dtype=float, copy=True)
    n2 = np.round(out[..., 1] / L[1])
    out[..., 1] -= L[1] * n2
    if s != 0.0:
        out[..., 0] -= s * n2
    out[..., 0] -= L[0] * np.round(out[..., 0] / L[0])
    if out.shape[-1] > 2:
        out[..., 2:] -= L[2:] * np.round(out[..., 2:] / L[2:])
    return out


def wrap(x: np.ndarray, lengths: np.ndarray, shear: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Points ``x`` (..., 2 or 3) moved by lattice vectors into [0, L) (the primary cell).

    A point that leaves through y = Ly re-enters at (x − s, y − Ly) (through y = 0 at
    (x + s, y + Ly)).  Returns (wrapped points, n2) with n2 the number of rows each
    point was moved down (the y-image it came from); x_wrapped = x − n2 a2 − n1 a1 − n3 a3.
    """
    s = _check("shear", shear)
    L = np.asarray(lengths, dtype=float)
    out = np.array(x, dtype=float, copy=True)
    n2 = np.floor(out[..., 1] / L[1])
    y = out[..., 1] - L[1] * n2
    # round-off: y − n2 Ly may land on Ly or just below 0
    hi = y >= L[1]
    n2 = n2 + hi
    y = np.where(hi, y - L[1], y)
    lo = y < 0.0
    n2 = n2 - lo
    y = np.where(lo, y + L[1], y)
    top = y >= L[1]  # a tiny negative y + Ly rounded to Ly: y = 0 of the row above
    n2 = n2 + top
    out[..., 1] = np.where(top, 0.0, y)
    if s != 0.0:
        out[..., 0] -= s * n2
    for k in [0] + list(range(2, out.shape[-1])):
        out[..., k] = periodic_wrap(out[..., k], L[k])
    return out, n2.astype(np.int64)


def pairs_within(
    x: np.ndarray, cutoff: float, lengths: np.ndarray, shear: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """Pairs (i < j) whose nearest Lees–Edwards image is closer than ``cutoff``.

    Returns (pairs (m, 2), separations x_j − x_i at that image (m, d)).  Requires
    cutoff < min(L)/2 (one image per pair).  The periodic k-d tree (scipy) is
    orthorhombic, so the y-boundary is handled by ghosts: each point within ``cutoff``
    of y = 0 gets a copy one row up, at (x + s, y + Ly); the tree is periodic in x and z
    and, in y, has a period Ly + 2 cutoff + 1 that no ghost pair can wrap through.  A
    pair whose image crosses y = Ly is found once, as (upper point, lower point's ghost).
    """
    s = _check("shear", shear)
    L = np.asarray(lengths, dtype=float)
    x = np.asarray(x, dtype=float)
    d = x.shape[-1]
    c = float(cutoff)
    if c >= 0.5 * L.min():
        raise ValueError(f"cutoff {c} must be < half the smallest cell length {L.min()}")
    xw, _ = wrap(x, L, s)
    low = np.flatnonzero(xw[:, 1] < c)
    ghost = xw[low].copy()
    ghost[:, 1] += L[1]
    ghost[:, 0] = periodic_wrap(ghost[:, 0] + s, L[0])
    pts = np.vstack([xw, ghost])
    owner = np.concatenate([np.arange(x.shape[0]), low])
    box = L.copy()
    box[1] = L[1] + 2.0 * c + 1.0
    from scipy.spatial import cKDTree  # imported on first use: keeps `import sd` light

    tree = cKDTree(pts, boxsize=box)
    p = tree.query_pairs(c, output_type="ndarray").astype(np.int64)
    if len(p) == 0:
        return np.zeros((0, 2), dtype=np.int64), np.zeros((0, d))
    i, j = owner[p[:, 0]], owner[p[:, 1]]
    keep = i != j  # a point and its own ghost are ≥ Ly > 2 cutoff apart: never, kept safe
    pairs = np.unique(np.sort(np.stack([i[keep], j[keep]], axis=1), axis=1), axis=0)
    rvec = minimum_image(x[pairs[:, 1]] - x[pairs[:, 0]], L, s)
    return pairs, rvec


def unwrap(t: np.ndarray, centers: np.ndarray, lengths: np.ndarray, rate: float) -> np.ndarray:
    """Continuous trajectory from wrapped body centres of a Lees–Edwards run.

    ``t`` (nt,), ``centers`` (nt, nb, 2 or 3) as saved by :func:`sd.simulate` (wrapped
    into the cell at each step).  A body wrapped n2 rows down at time t_k is, in the
    unbounded picture, at x + n2 a2(t) with the *unreduced* a2(t) = (γ̇ t Ly, Ly): its
    lab velocity carries the extra γ̇ n2 Ly of u∞ one row up.  So the continuous
    centre is X = X_w + N2 (γ̇ t Ly, Ly) + N1 Lx e_x, with the integers N1, N2 chosen
    so that successive saved centres move by less than half a cell.
    """
    t = np.asarray(t, dtype=float)
    c = np.asarray(centers, dtype=float)
    L = np.asarray(lengths, dtype=float)
    out = c.copy()
    n2 = np.zeros(c.shape[1:-1])
    n1 = np.zeros(c.shape[1:-1])
    n3 = np.zeros(c.shape[1:-1]) if c.shape[-1] > 2 else None
    for k in range(c.shape[0]):
        sx = float(rate) * t[k] * L[1]
        if k:
            y = c[k, ..., 1] + n2 * L[1]
            n2 = n2 + np.round((out[k - 1, ..., 1] - y) / L[1])
            x = c[k, ..., 0] + n2 * sx + n1 * L[0]
            n1 = n1 + np.round((out[k - 1, ..., 0] - x) / L[0])
            if n3 is not None:
                z = c[k, ..., 2] + n3 * L[2]
                n3 = n3 + np.round((out[k - 1, ..., 2] - z) / L[2])
        out[k, ..., 1] = c[k, ..., 1] + n2 * L[1]
        out[k, ..., 0] = c[k, ..., 0] + n2 * sx + n1 * L[0]
        if n3 is not None:
            out[k, ..., 2] = c[k, ..., 2] + n3 * L[2]
    return out


@dataclass(frozen=True)
class LeesEdwards(PeriodicBox):
    r"""A sheared periodic box (module docstring): the Ewald sums on the sheared lattice of
    offset s(t), the pair search at the sheared minimum image, centres re-wrapped after each
    step, and the bulk viscosity from the volume-average stress theorem (Batchelor 1970):
    the mean velocity gradient is the imposed one, so σ_xy = μγ̇ + (1/V) Σ_b S_b,xy, i.e.

        η_r = 1 + Σ_b S_b,xy / (V γ̇),   V = L_x L_y L_z

    (the monolayer's bodies in one periodic layer of depth L_z).
    """

    name = "Lees–Edwards cell"
    series = {"viscosity_stresslet": ()}
    finite_series = ("viscosity_stresslet",)

    def strain_offset(self, t: float) -> float:
        """s(t) = (γ̇ t L_y) mod L_x."""
        return offset(self.shear.rate, t, self.box.lx, self.box.ly)

    def rewrap(self, centers: np.ndarray, t: float) -> tuple[np.ndarray, np.ndarray | None]:
        """A centre that left through y = L_y re-enters at (x − s, y − L_y) (through y = 0 at
        (x + s, y + L_y)) with s = s(t).  The solve sees only the disturbance U − u∞, the same
        at either image, so the motion is continuous; the re-entered body's lab velocity is
        lower by n₂ γ̇ L_y e_x (u∞ one row down): that is the returned jump."""
        c, n2 = wrap(np.asarray(centers, dtype=float)[:, :2], self.box.lengths[:2],
                     self.strain_offset(t))
        if not np.any(n2):
            return c, None
        jump = np.zeros_like(c)
        jump[:, 0] = -(n2 * self.shear.rate * self.box.ly)
        return c, jump

    def observe(self, ctx: SolveContext, state: State) -> None:
        """The stresslet η_r of the sheared cell (class docstring)."""
        state.viscosity_stresslet = 1.0 + ctx.stress_xy / (self.box.volume * self.shear.rate)


#: The model's name in :data:`sd.boundaries.MODELS`.
NAME = "Lees–Edwards cell"


def applies(system: System) -> bool:
    """Whether ``system``'s fields describe this model."""
    return system.box is not None and system.flow.rate != 0.0


def build(system: System) -> LeesEdwards:
    """The model of ``system``."""
    return LeesEdwards(system.box, system.flow, system.ewald_tolerance)
