r"""Smooth plane walls: the near field and the wall observables of the plane model.

The plane model (``sd.Walls(..., model="plane")``, two planes y = 0, y = H moving at
∓U; ``sd.PlaneWall(shear_rate)``, one plane y = 0 at rest under u = γ̇ y e_x) takes
the ambient flow u∞ = the Couette (or simple-shear) flow, which satisfies no slip on
the planes exactly, and the grand resistance (Swan & Brady 2007, Phys. Fluids 19,
113306, eq 14; Swan & Brady 2010, Phys. Fluids 22, 103301 for two walls)

    R = (M_RPB)⁻¹ + Σ_pairs (R2B − R2B∞) + Σ_{i, p} w(δ_ip) (R_ex(δ_ip) − R_1,p(δ_ip)),

with M_RPB the Rotne–Prager–Blake far field (:mod:`sd.farfield.blake`; the single-wall image
corrections of both planes superposed), R2B − R2B∞ the two-sphere lubrication of
:mod:`sd.nearfield.lubrication`, and for every sphere i and plane p at surface gap δ:

* R_ex(δ): the exact resistance of one sphere next to one plane (Brenner 1961;
  Goldman, Cox & Brenner 1967; :mod:`sd.nearfield.sphere_plane`, mapped to the cell's frame by
  :func:`sd.boundaries.walls.plane_resistance`): the (U_x, U_y, Ω_z) block and its coupling to
  the shear strain e₃ (the rows and columns the exact solutions give);
* R_1,p(δ) = [M_RPB of the one sphere and the plane p alone]⁻¹: what the far field
  already holds of the same sphere–plane interaction (the "double counting" removed,
  as R2B∞ is for pairs).  So a lone sphere next to one plane feels exactly the exact
  plane in the rows where R_ex is known; the stresslet–strain entry e₃e₃ is set so
  that the free sphere's stresslet (the Schur complement of that entry) keeps its
  far-field value (the exact one is not in the tables; keeping the far field's R_ee
  itself beside the exact log(1/δ) shear coupling would make R indefinite).
* w(δ): 1 for δ ≤ :data:`PLANE_INNER`, a half cosine to 0 at :data:`PLANE_CUTOFF`
  (the difference has decayed there: see the ``plane_sphere_wall`` case).

Observables (reciprocal theorem; e.g. Batchelor 1970 for the stress).  With F_i, T_i,
S_i the force, torque and stresslet sphere i exerts on the fluid, and û the flow with
one wall moving at unit speed e_x and the other at rest (û = (1 − y/H) e_x for the lower
wall, y/H e_x for the upper), the excess x force on that wall is exactly

    ΔF_x^w = Σ_i [F_i·û(x_i) + T_i·ω̂ + S_i : ê],

ω̂_z = ±1/(2H), ê_xy = ∓1/(2H) (lower/upper).  For force- and torque-free bodies the
mean of both walls reduces to −(1/H) Σ_b S_b,xy, the bodies' stresslets, so the two
viscosity estimates agree.  The normal force on one of two infinite plates and the
wall torque are not fixed by such an identity (the auxiliary flows would need fluid
to escape at infinity) and are reported as NaN; on a single plane (PlaneWall) the
auxiliary flow is a uniform translation, so the net force on the plane is Σ_i F_i
exactly — zero for force-free bodies, whatever their position.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from sd.bodies.rigid import active_index
from sd.boundaries.base import Boundary, SolveContext, WallOverlap
from sd.boundaries.walls import (
    PlaneWall,
    Walls,
    check_gap_bodies,
    couette_wall_shares,
    gap_overlap,
    plane_resistance,
    wall_shear_stress,
)
from sd.dynamics.assembly import position_map, sphere_rows
from sd.farfield.mobility import grand_mobility

if TYPE_CHECKING:
    from sd.bodies.system import Fiber, SimpleShear, Sphere, System
    from sd.dynamics.state import State

__all__ = ["PLANE_INNER", "PLANE_CUTOFF", "Planes", "plane_terms", "plane_wall_force",
           "one_sphere_far", "plane_mobility", "slab_correction"]

#: The exact-minus-far-field sphere–plane correction acts fully for gaps δ ≤ PLANE_INNER
#: and is tapered to zero at δ = PLANE_CUTOFF (units of a); see ``plane_sphere_wall``.
PLANE_INNER = 4.0
PLANE_CUTOFF = 8.0

#: Slots of one sphere's monolayer rows (U_x, U_y, Ω_z, e1, e2, e3) in the 22-entry
#: pair layout [F1, F2, T1, T2, S1, S2] of :mod:`sd.nearfield.lubrication`.
_SLOTS = np.array([0, 1, 8, 12, 13, 14])


def slab_correction(x: np.ndarray, H: float, components: np.ndarray) -> np.ndarray:
    """The Oseen-level residual of the slab Green's function against the superposed
    single-wall images (:mod:`sd.farfield.slab`), on the U–F rows of the active set ``components``.

    Superposing two Blake images is wrong at first order in a/H (a sphere at the
    midplane: 2·9/16 instead of Faxén's 1.004) and, for pairs far apart (ρ ≫ H), leaves
    −J/8π where the slab's coupling decays like a Hele-Shaw dipole (superposition is then
    not even positive definite); the residual G_slab − G∞ − W_lower − W_upper restores
    both at the point-force level.  Its Faxén-Laplacian terms, O((a/H)³), are left out.
    """
    from sd.farfield.slab import pair_residual, self_residual

    n = x.shape[0]
    where = position_map(11 * n, components)
    r_par, r_perp = self_residual(x[:, 1], H)
    big = np.zeros((3 * n, 3 * n))
    for i in range(n):
        big[3 * i : 3 * i + 3, 3 * i : 3 * i + 3] = np.diag([r_par[i], r_perp[i], r_par[i]])
    if n > 1:
        i, j = np.triu_indices(n, 1)
        blk = pair_residual(x[i, 0] - x[j, 0], x[i, 2] - x[j, 2], x[i, 1], x[j, 1], H)
        for k in range(i.size):
            a, b = 3 * i[k], 3 * j[k]
            big[a : a + 3, b : b + 3] = blk[k]
            big[b : b + 3, a : a + 3] = blk[k].T  # reciprocity: M_ji = M_ijᵀ
    rows = where[: 3 * n]
    keep = np.flatnonzero(rows >= 0)
    out = np.zeros((components.size, components.size))
    out[np.ix_(rows[keep], rows[keep])] = big[np.ix_(keep, keep)]
    return out


def plane_mobility(walls, x: np.ndarray, components: np.ndarray) -> np.ndarray:
    """The plane model's far field: RPB with each plane's image correction (Swan & Brady
    2007), and for two planes the slab residual (:func:`slab_correction`)."""
    from sd.farfield.blake import blake_mobility

    M = blake_mobility(x, walls.planes, components=components)
    if len(walls.planes) == 2:
        M += slab_correction(x, walls.gap, components)
    return M


def plane_taper(delta: np.ndarray) -> np.ndarray:
    """w(δ): 1 for δ ≤ PLANE_INNER, half cosine to 0 at PLANE_CUTOFF, 0 beyond."""
    d = np.asarray(delta, dtype=float)
    s = np.clip((d - PLANE_INNER) / (PLANE_CUTOFF - PLANE_INNER), 0.0, 1.0)
    return 0.5 * (1.0 + np.cos(math.pi * s))


def one_sphere_far(y: float, plane_y: float, side: int) -> np.ndarray:
    """R_1: the 6 × 6 monolayer far-field resistance of one sphere at height y next to
    the plane (plane_y, side) alone, inverse of its RPB mobility (rows U_x, U_y, Ω_z,
    e1, e2, e3)."""
    from sd.farfield.blake import wall_correction

    x = np.array([[0.0, y, 0.0]])
    idx = active_index(1, True)
    M = grand_mobility(x, components=idx) + wall_correction(x, plane_y, side, components=idx)
    R = np.linalg.inv(0.5 * (M + M.T))
    return 0.5 * (R + R.T)


def _strain_entry(R1: np.ndarray, kk: np.ndarray, ke: np.ndarray) -> float:
    """The e₃–e₃ entry that keeps the far field's free-sphere stresslet.

    The exact solutions give R_KK and R_Ke (K = U_x, U_y, Ω_z) but not the stresslet
    R_ee; keeping the far field's R_ee beside the exact R_Ke, whose shear coupling grows
    like log(1/δ), makes R indefinite near contact.  We keep instead the far field's
    Schur complement R_ee − R_eK R_KK⁻¹ R_Ke — the stresslet of a force- and torque-free
    sphere held in the strain, positive — so R_ee = S_far + R_ex,eK R_ex,KK⁻¹ R_ex,Ke.
    """
    K = slice(0, 3)
    s_far = R1[5, 5] - R1[5, K] @ np.linalg.solve(R1[K, K], R1[K, 5])
    return float(s_far + ke @ np.linalg.solve(kk, ke))


def plane_terms(walls, x: np.ndarray, where: np.ndarray, floor: float
                ) -> tuple[np.ndarray, np.ndarray]:
    """Sphere–plane corrections w(δ)(R_ex − R_1) as one-sphere "pairs" (loc, blocks).

    ``x`` the sphere centres (n, 3), ``where`` the map from the 11n grand layout to the
    active rows (:func:`sd.dynamics.assembly.position_map`), ``floor`` the smallest gap used
    (``System.lubrication_floor``).  Returns loc (m, 22) and blocks (m, 22, 22) in the
    layout of :func:`sd.dynamics.solver.lubrication_terms` (the second sphere's slots −1).
    """
    n = x.shape[0]
    locs, blks = [], []
    for plane_y, side in walls.planes:
        d = side * (x[:, 1] - plane_y) - 1.0
        near = np.flatnonzero(d < PLANE_CUTOFF)
        if near.size == 0:
            continue
        delta = np.maximum(d[near], floor)
        wt = plane_taper(delta)
        kk, ke = plane_resistance(delta, np.full(near.size, side < 0))
        for k, i in enumerate(near):
            R1 = one_sphere_far(plane_y + side * (1.0 + delta[k]), plane_y, side)
            D = np.zeros((6, 6))
            D[:3, :3] = kk[k] - R1[:3, :3]
            D[:3, 5] = ke[k] - R1[:3, 5]
            D[5, :3] = D[:3, 5]
            D[5, 5] = _strain_entry(R1, kk[k], ke[k]) - R1[5, 5]
            blk = np.zeros((22, 22))
            blk[np.ix_(_SLOTS, _SLOTS)] = wt[k] * D
            loc = np.full(22, -1, dtype=np.int64)
            loc[_SLOTS] = [where[3 * i], where[3 * i + 1], where[3 * n + 3 * i + 2],
                           where[6 * n + 5 * i], where[6 * n + 5 * i + 1],
                           where[6 * n + 5 * i + 2]]
            locs.append(loc)
            blks.append(blk)
    if not locs:
        return np.zeros((0, 22), dtype=np.int64), np.zeros((0, 22, 22))
    return np.array(locs), np.array(blks)


def plane_wall_force(walls, y: np.ndarray, F: np.ndarray, T_z: np.ndarray,
                     s3: np.ndarray) -> np.ndarray:
    """Hydrodynamic force (F_x, F_y) of the fluid on each plane (2, 2), see the module
    docstring: per sphere ``y`` its height, ``F`` (n, 2) the force and ``T_z`` the torque
    it exerts on the fluid, ``s3`` its stresslet's e₃ coordinate (on the fluid).

    Two planes (``sd.Walls``): row 0 lower, row 1 upper, x components include the
    particle-free Couette force ±2U A_W/H (A_W = length·depth), y components NaN.
    One plane (``sd.PlaneWall``): row 0 = (Σ F_x, Σ F_y), the disturbance's net force
    on the plane; row 1 NaN.
    """
    out = np.full((2, 2), np.nan)
    if walls.planes == ((0.0, 1),):  # one plane at rest: uniform auxiliary flows
        out[0] = F.sum(axis=0)
        return out
    H = walls.gap
    base = 2.0 * walls.speed * walls.area / H
    lower, upper = couette_wall_shares(y, F[:, 0], T_z, s3, H)
    out[0, 0] = base + lower
    out[1, 0] = -base + upper
    return out


@dataclass(frozen=True)
class Planes(Boundary):
    """Smooth no-slip planes (module docstring): ``walls`` is an :class:`sd.Walls` with
    ``model="plane"`` (two planes at ∓U) or an :class:`sd.PlaneWall` (one plane at rest)."""

    walls: Walls | PlaneWall
    shear: SimpleShear  #: the Couette flow's shear, γ̇ of the walls
    name = "smooth planes"
    series = {"wall_force": (2, 2), "wall_torque": (2,), "viscosity": (),
              "viscosity_stresslet": ()}
    #: none: the model reports the undefined ones (normal force, torque, η_r at rest) as NaN
    finite_series = ()

    @property
    def flow(self) -> SimpleShear:
        """The shear of the Couette (or simple-shear) ambient flow."""
        return self.shear

    @property
    def reference_speed(self) -> float:
        """γ̇ a above one plane, the wall speed U between two."""
        return self.walls.shear_rate if isinstance(self.walls, PlaneWall) else self.walls.speed

    def validate(self, fibers: tuple[Fiber, ...], spheres: tuple[Sphere, ...], system: System
                 ) -> tuple[tuple[Fiber, ...], tuple[Sphere, ...]]:
        """Centroids in the fluid (above y = 0; two planes: inside the gap, fibers shorter
        than the nominal L_x)."""
        if isinstance(self.walls, PlaneWall):
            for i, b in enumerate(list(fibers) + list(spheres)):
                if not b.center[1] > 0.0:
                    raise ValueError(f"body {i} has its centroid at y = {b.center[1]:g}, below "
                                     "the wall plane y = 0 (PlaneWall: fluid at y > 0)")
        else:
            check_gap_bodies(self.walls, fibers, spheres)
        return fibers, spheres

    def wall_overlap(self, y: np.ndarray, min_gap: float) -> WallOverlap | None:
        """A sphere closer than ``min_gap`` to a plane."""
        if not isinstance(self.walls, PlaneWall):
            return gap_overlap(self.walls, y, min_gap)
        bad = self.walls.outside(y, min_gap)
        if not bad.size:
            return None
        i = int(bad[0])
        return WallOverlap(
            i, f"sphere {i} at y = {y[i]:.6g} overlaps the wall plane: sphere centres must lie "
            f"at y >= {1 + min_gap:g} (radius 1 + System.min_gap from y = 0)", float(y[i]))

    def repulsion_planes(self) -> tuple[float, ...]:
        """The planes' y."""
        return tuple(self.walls.plane_y())

    def ambient_velocity(self, x: np.ndarray) -> np.ndarray:
        """u∞ = the Couette flow (two planes) or γ̇ y (one plane at rest): no slip on the
        planes."""
        u = np.zeros_like(x, dtype=float)
        u[:, 0] = self.walls.couette(x[:, 1])
        return u

    def mobility(self, x: np.ndarray, components: np.ndarray, monolayer: bool,
                 t: float) -> np.ndarray:
        """Rotne–Prager–Blake with the slab residual (:func:`plane_mobility`)."""
        return plane_mobility(self.walls, x, components)

    def pair_rules(self, t: float) -> dict:
        """Unbounded along the planes; each pair once."""
        return {"box": None, "nearest_image_only": True, "shear": 0.0}

    def near_field(self, ctx: SolveContext, loc: np.ndarray, blocks: np.ndarray,
                   f_c: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The sphere–plane corrections (:func:`plane_terms`) beside the pairs."""
        x = ctx.x
        n = x.shape[0]
        where = position_map(11 * n, active_index(n, ctx.system.monolayer))
        p_loc, p_blocks = plane_terms(self.walls, x, where, ctx.system.lubrication_floor)
        if len(p_loc):
            loc = np.vstack([loc.reshape(-1, 22), p_loc])
            blocks = np.concatenate([blocks.reshape(-1, 22, 22), p_blocks])
        return loc, blocks, f_c

    @staticmethod
    def fluid_loads(ctx: SolveContext) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                 np.ndarray]:
        """(y, F, T_z, s3) of everything that acts on the fluid: per sphere its height, the
        force (x, y) and torque it exerts on the fluid and its stresslet's e₃ coordinate,
        then the bodies' one-body corrections at their centroids."""
        x, f = ctx.x, ctx.f
        n = x.shape[0]
        rows = sphere_rows(n, np.arange(n))
        y, F, T_z, s3 = x[:, 1], f[rows[:, :2]], f[rows[:, 2]], f[rows[:, 5]]
        if ctx.body_multipoles is not None:
            # the one-body corrections exert their force, torque and stresslet on the fluid
            # at the bodies' centroids: the same reciprocal identity counts them there
            X, kin, strain = ctx.body_multipoles
            y = np.concatenate([y, X[:, 1]])
            F = np.vstack([F, kin[:, :2]])
            T_z = np.concatenate([T_z, kin[:, 2]])
            s3 = np.concatenate([s3, strain[:, 2]])
        return y, F, T_z, s3

    def observe(self, ctx: SolveContext, state: State) -> None:
        """Wall force, η_r and the stresslet η_r (module docstring)."""
        pw = self.walls
        force = plane_wall_force(pw, *self.fluid_loads(ctx))
        state.wall_force = force
        state.wall_torque = np.full(2, np.nan)
        state.wall_positions = np.zeros((0, 3))
        if pw.planes == ((0.0, 1),) or pw.shear_rate == 0.0:  # no Couette stress to compare
            state.viscosity = state.viscosity_stresslet = float("nan")
            return
        stress = wall_shear_stress(pw, force)
        state.viscosity = stress / (pw.shear_rate * 1.0)  # particle-free: μ γ̇ (μ = 1)
        state.viscosity_stresslet = 1.0 + ctx.stress_xy / (pw.gap * pw.area * pw.shear_rate)


#: The model's name in :data:`sd.boundaries.MODELS`.
NAME = "smooth planes"


def applies(system: System) -> bool:
    """Whether ``system``'s fields describe this model: planes without a period (a periodic
    cell, ``length`` given, is :mod:`sd.boundaries.periodic_planes`)."""
    w = system.walls
    return w is not None and w.model == "plane" and not w.periodic


def build(system: System) -> Planes:
    """The model of ``system``."""
    return Planes(system.walls, type(system.flow)(system.walls.shear_rate))
