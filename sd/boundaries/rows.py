r"""The paper's row cell as a boundary model: two walls of fixed spheres, a pure-fluid
layer, periodic in x, y and z (the geometry, the Couette flow and the exact sphere–plane
correction are described in :mod:`sd.boundaries.walls`).

Per solve (paper eqs 4–6):

* the wall spheres are two extra rigid bodies with prescribed velocities ∓U e_x
  (:meth:`RowCell.prescribed`), appended after the mobile spheres; their kinematics enter
  the generalised velocity w, their forces follow from the solve;
* no ambient flow: the walls drive it, γ̇ = 2U/H;
* M∞ is Ewald-summed in the cell (L_x, H + 4 + fluid layer, L_z);
* the pair search is periodic in x and y and takes each pair once, at its nearest image
  (z-images, further x-images and a sphere's own images are left to the far field);
* the near field: pair lubrication acts on the motion relative to the wall-driven
  background u_bg = M_iW M_WW⁻¹ v_W (:func:`wall_background`), and each mobile sphere near
  a wall gets w(δ)(R_ex − R_ss) and its constant force (:func:`wall_terms`);
* observables: the force and torque on each wall (the exact sphere–plane terms exchange
  momentum with the plane, so their reaction is passed to the wall), η_r = σ_xy / σ_xy of
  the particle-free cell (paper eq 9) and the stresslet η_r with V = H L_x L_z.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import scipy.linalg as sla

from sd.bodies.rigid import active_index, constraint_matrix
from sd.boundaries.base import Boundary, Prescribed, SolveContext, WallOverlap, grand_flow
from sd.boundaries.box import ewald_far_field
from sd.boundaries.walls import (
    Walls,
    check_gap_bodies,
    couette_wall_shares,
    gap_overlap,
    plane_resistance,
    taper,
    wall_shear_stress,
)
from sd.dynamics.assembly import apply_pair_blocks, sphere_rows
from sd.dynamics.linalg import blas_threads, spd_factor_solve

if TYPE_CHECKING:
    from sd.bodies.system import Fiber, SimpleShear, Sphere, System
    from sd.dynamics.state import State

__all__ = ["RowCell", "WallBackground", "WallTerms", "wall_background", "wall_terms",
           "empty_cell_stress", "empty_cell_torque"]


@dataclass
class WallBackground:
    """The wall-driven flow of the far field at the mobile spheres.

    With the walls' generalised velocities v_W prescribed, the far field gives a mobile
    sphere i the force R_ss (v_i − u_bg,i) with u_bg = M_iW M_WW⁻¹ v_W: the background
    (velocity, rotation and strain rows; the strain rows hold +E of the background) that
    the wall forces produce where the sphere is, as M∞ sees it.  ``factor`` is the
    Cholesky factor of M_WW, ``W`` the wall rows (six per wall sphere), ``u`` u_bg in
    the active layout (zero on the wall rows).
    """

    factor: tuple
    W: np.ndarray
    u: np.ndarray


def wall_background(M: np.ndarray, w: np.ndarray, n: int, n_mobile: int) -> WallBackground:
    """u_bg = M_iW M_WW⁻¹ v_W for the mobile spheres (see :class:`WallBackground`)."""
    W = sphere_rows(n, np.arange(n_mobile, n)).ravel()
    cf = sla.cho_factor(M[np.ix_(W, W)], lower=False, check_finite=False)
    g = sla.cho_solve(cf, w[W], check_finite=False)
    mob = sphere_rows(n, np.arange(n_mobile)).ravel()
    u = np.zeros(M.shape[0])
    u[mob] = M[np.ix_(mob, W)] @ g
    return WallBackground(cf, W, u)


class WallTerms(NamedTuple):
    """The exact sphere–plane terms of :func:`wall_terms`."""

    loc: np.ndarray  #: (m, 22) active rows, as lubrication_terms
    blocks: np.ndarray  #: (m, 22, 22), w(δ)(R_ex − R_ss) on (U_x, U_y, Ω_z)
    f: np.ndarray  #: (na,) constant force vector w(δ)[−R_ex v_c − R_ex,E e_c + R_ss u_bg]
    sphere: np.ndarray  #: (m,) index of each near sphere
    wall: np.ndarray  #: (m,) its wall: 0 lower, 1 upper


def wall_terms(
    system: System, x: np.ndarray, n_mobile: int, M: np.ndarray, bg: WallBackground
) -> WallTerms:
    """Exact sphere–plane corrections of the mobile spheres near a wall
    (:mod:`sd.boundaries.walls`).

    ``x`` all spheres (mobile first, then the wall rows), ``M`` the active far-field
    mobility, ``bg`` the wall background (:func:`wall_background`).
    Returns :class:`WallTerms`: one 22 × 22 "pair" per near sphere holding
    w(δ)(R_ex − R_ss) on its (U_x, U_y, Ω_z) rows, the constant force vector, and which
    sphere and wall each term belongs to.
    """
    walls = system.walls
    n = x.shape[0]
    na = M.shape[0]
    y = x[:n_mobile, 1]
    d_lo, d_up = y - 1.0, walls.gap - 1.0 - y
    upper = d_up < d_lo
    delta = np.maximum(np.minimum(d_lo, d_up), system.lubrication_floor)
    wt = taper(delta)
    near = np.flatnonzero(wt > 0.0)
    if near.size == 0:
        none = np.zeros(0, dtype=np.int64)
        return WallTerms(np.zeros((0, 22), dtype=np.int64), np.zeros((0, 22, 22)),
                         np.zeros(na), none, none)
    Rs = sphere_rows(n, near)  # (m, 6)
    M_iW = M[Rs.ravel()][:, bg.W]  # (6m, nW)
    Z = sla.cho_solve(bg.factor, M_iW.T, check_finite=False)  # M_WW⁻¹ M_Wi
    kk_ex, ke_ex = plane_resistance(delta[near], upper[near])
    loc = np.full((near.size, 22), -1, dtype=np.int64)
    loc[:, [0, 1, 8]] = Rs[:, :3]
    blocks = np.zeros((near.size, 22, 22))
    f = np.zeros(na)
    sel = np.ix_([0, 1, 8], [0, 1, 8])
    e3 = 0.5 * walls.shear_rate * math.sqrt(2.0)  # e_3 of E_c in the orthonormal basis
    for k, i in enumerate(near):
        r6 = Rs[k]
        blk = slice(6 * k, 6 * k + 6)
        S = M[np.ix_(r6, r6)] - M_iW[blk] @ Z[:, blk]
        R_ss = np.linalg.inv(0.5 * (S + S.T))
        R_ss = 0.5 * (R_ss + R_ss.T)
        v_c = np.array([walls.couette(y[i]), 0.0, -0.5 * walls.shear_rate])
        blocks[k][sel[0], sel[1]] = wt[i] * (kk_ex[k] - R_ss[:3, :3])
        f[r6[:3]] += wt[i] * (-kk_ex[k] @ v_c - ke_ex[k] * e3 + (R_ss @ bg.u[r6])[:3])
    return WallTerms(loc, blocks, f, near, upper[near].astype(np.int64))


def _near_wall_reaction(terms: WallTerms, v: np.ndarray, x: np.ndarray,
                        wall_ref: np.ndarray) -> np.ndarray:
    """(2, 3) force (F_x, F_y) and torque T_z on each wall from the exact sphere–plane
    terms: each near sphere's Δf = blocks·v + f (exerted on the fluid), applied at its
    centre, moment about the wall's reference point ``wall_ref`` (2, 2)."""
    out = np.zeros((2, 3))
    sel = np.ix_([0, 1, 8], [0, 1, 8])
    for k in range(len(terms.loc)):
        r3 = terms.loc[k, [0, 1, 8]]
        df = terms.blocks[k][sel[0], sel[1]] @ v[r3] + terms.f[r3]
        wi = terms.wall[k]
        d = x[terms.sphere[k], :2] - wall_ref[wi]
        out[wi, :2] += df[:2]
        out[wi, 2] += d[0] * df[1] - d[1] * df[0] + df[2]
    return out


def _correction_reaction(multipoles: tuple[np.ndarray, np.ndarray, np.ndarray],
                         H: float) -> np.ndarray:
    """(2, 3) force on each wall from the one-body corrections' force, torque and stresslet
    on the fluid (:mod:`sd.bodies.body_correction`), which the wall rows do not see through
    M∞: passed on by the reciprocal identity of two smooth planes
    (:mod:`sd.boundaries.planes`; the x force exactly for planes, the y force split in the
    same proportions (1 − y/H, y/H); no torque)."""
    X, kin, strain = multipoles
    y = X[:, 1]
    out = np.zeros((2, 3))
    out[0, 0], out[1, 0] = couette_wall_shares(y, kin[:, 0], kin[:, 2], strain[:, 2], H)
    out[0, 1] = np.sum(kin[:, 1] * (1.0 - y / H))
    out[1, 1] = np.sum(kin[:, 1] * (y / H))
    return out


@lru_cache(maxsize=256)
def _empty_cell(walls: Walls, offset: float, tol: float) -> tuple[float, tuple[float, float]]:
    """(σ_xy, wall torques) of the particle-free cell, upper row shifted by ``offset``."""
    x = walls.wall_positions(0.0)
    n = walls.n_per_wall
    x[n:, 0] += offset  # only the relative shift of the two rows matters (periodic in x)
    M = ewald_far_field(x, walls.cell, tol, active_index(x.shape[0], True), True)
    body = np.repeat([0, 1], n)
    xr = 0.5 * walls.length
    centers = np.array([[xr, -1.0], [xr, walls.gap + 1.0]])
    S = constraint_matrix(x, body, centers, True)
    nk = S.shape[0]
    w = np.zeros(M.shape[0])
    w[:nk] = S @ walls.wall_velocities().ravel()
    with blas_threads(M.shape[0]):
        f = spd_factor_solve(M, w[:, None])[:, 0]
    on_wall = -np.asarray(S.T @ f[:nk]).reshape(2, 3)
    return wall_shear_stress(walls, on_wall[:, :2]), (float(on_wall[0, 2]), float(on_wall[1, 2]))


def _offset(walls: Walls, t: float) -> float:
    return round(float(np.mod(2.0 * walls.speed * t, walls.spacing)), 12)


def empty_cell_stress(walls: Walls, t: float = 0.0, tol: float = 1e-6) -> float:
    """σ_xy of the same cell without particles at time t (its rows' relative offset).

    The two rows slide past each other at 2U, so the particle-free stress is periodic
    in t with period spacing/(2U); it normalises η_r so that the empty cell gives 1.
    """
    return _empty_cell(walls, _offset(walls, t), tol)[0]


def empty_cell_torque(walls: Walls, t: float = 0.0, tol: float = 1e-6) -> np.ndarray:
    """Wall torques (2,) of the particle-free cell at time t (the background of
    ``State.wall_torque``: the wall spheres are held against rotation in the shear)."""
    return np.array(_empty_cell(walls, _offset(walls, t), tol)[1])


@dataclass(frozen=True)
class RowCell(Boundary):
    """The paper's cell ``walls`` (``model="spheres"``), Ewald sums to ``tolerance``."""

    walls: Walls
    shear: SimpleShear  #: the ambient flow: none (rate 0), the walls drive the flow
    tolerance: float
    name = "row cell"
    series = {"wall_force": (2, 2), "wall_torque": (2,), "viscosity": (),
              "viscosity_stresslet": ()}
    finite_series = ("wall_force", "wall_torque", "viscosity", "viscosity_stresslet")

    @property
    def flow(self) -> SimpleShear:
        """No ambient flow (rate 0)."""
        return self.shear

    @property
    def cell(self) -> np.ndarray:
        """(L_x, H + 4 + fluid layer, L_z)."""
        return self.walls.cell

    @property
    def reference_speed(self) -> float:
        """The wall speed U."""
        return self.walls.speed

    @property
    def n_prescribed_spheres(self) -> int:
        """The two rows' spheres."""
        return 2 * self.walls.n_per_wall

    def validate(self, fibers: tuple[Fiber, ...], spheres: tuple[Sphere, ...], system: System
                 ) -> tuple[tuple[Fiber, ...], tuple[Sphere, ...]]:
        """Bodies inside the gap and shorter than L_x (:func:`check_gap_bodies`)."""
        check_gap_bodies(self.walls, fibers, spheres)
        return fibers, spheres

    def wall_overlap(self, y: np.ndarray, min_gap: float) -> WallOverlap | None:
        """A sphere closer than ``min_gap`` to y = 0 or y = H."""
        return gap_overlap(self.walls, y, min_gap)

    def repulsion_planes(self) -> tuple[float, ...]:
        """y = 0 and y = H."""
        return tuple(self.walls.plane_y())

    def prescribed(self, centers: np.ndarray, t: float) -> Prescribed:
        """The two rows at time ``t``, as the periodic images within ±L_x/2 of the mobile
        bodies' mean centroid x (their torque reference, CONVENTIONS.md)."""
        walls = self.walls
        x_ref = float(np.mean(centers[:, 0])) if len(centers) else 0.5 * walls.length
        nw = walls.n_per_wall
        return Prescribed(x=walls.wall_positions(t, x_ref), body=np.repeat([0, 1], nw),
                          centers=np.array([[x_ref, -1.0], [x_ref, walls.gap + 1.0]]),
                          velocity=walls.wall_velocities())

    def undisturbed_flow(self, x: np.ndarray) -> np.ndarray:
        """The nominal Couette flow between the walls (u = U(2y/H − 1), γ̇ = 2U/H)."""
        u = np.zeros_like(x, dtype=float)
        u[:, 0] = self.walls.couette(x[:, 1])
        return grand_flow(u, type(self.shear)(self.walls.shear_rate))

    def mobility(self, x: np.ndarray, components: np.ndarray, monolayer: bool,
                 t: float) -> np.ndarray:
        """The Ewald sum in the cell (mobile and wall spheres)."""
        return ewald_far_field(x, self.cell, self.tolerance, components, monolayer)

    def pair_rules(self, t: float) -> dict:
        """Periodic in x and y only, each pair once at its nearest image."""
        cell = self.cell
        return {"box": np.array([cell[0], cell[1], 1e9]), "nearest_image_only": True,
                "shear": 0.0}

    def near_field(self, ctx: SolveContext, loc: np.ndarray, blocks: np.ndarray,
                   f_c: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Pair lubrication relative to the wall-driven background flow (not the cell
        frame's zero), and the exact wall terms relative to Couette."""
        na = ctx.M.shape[0]
        bg = wall_background(ctx.M, ctx.w, ctx.x.shape[0], ctx.n_mobile)
        if len(loc):
            f_c -= apply_pair_blocks(loc, blocks, bg.u, na)
        near = wall_terms(ctx.system, ctx.x, ctx.n_mobile, ctx.M, bg)
        ctx.near = near
        loc = np.vstack([loc.reshape(-1, 22), near.loc])
        blocks = np.concatenate([blocks, near.blocks])
        f_c += near.f
        return loc, blocks, f_c

    def observe(self, ctx: SolveContext, state: State) -> None:
        """Wall force and torque, η_r (paper eq 9) and the stresslet η_r."""
        walls = self.walls
        nb, nk = ctx.n_bodies, ctx.nk
        # hydrodynamic force/torque ON each wall = minus what the wall exerts on the fluid
        on_wall = -np.asarray(ctx.S_prescribed.T @ ctx.f[:nk]).reshape(2, 3)
        if ctx.near is not None:
            # the exact sphere–plane terms exchange momentum with the plane, not with the
            # wall spheres: the force/torque Δf a near sphere exerts on the fluid through
            # them is passed on to its wall (moment about the wall's reference point)
            v = np.asarray(ctx.P @ ctx.q).ravel() + ctx.w
            on_wall += _near_wall_reaction(ctx.near, v, ctx.x, ctx.centers[nb:])
        if ctx.body_multipoles is not None:
            on_wall += _correction_reaction(ctx.body_multipoles, walls.gap)
        state.wall_force = on_wall[:, :2].copy()
        state.wall_torque = on_wall[:, 2].copy()
        state.wall_positions = ctx.prescribed.x
        stress = wall_shear_stress(walls, state.wall_force)
        state.viscosity = stress / empty_cell_stress(walls, ctx.t, self.tolerance)
        # volume-average stress theorem (Batchelor 1970): sigma_xy = mu <2 E_xy> + (1/V) sum
        # S_xy, with S the particle stresslet (+ (20/3) pi E for a free sphere) and
        # V = H Lx Lz the volume between the planes; <2 E_xy> = 2U/H for non-slipping plane
        # walls (ours slip: see the wall_cell_z case).  The bodies' stresslets (a fiber's
        # includes the force dipole of its spheres' hydrodynamic forces) and the repulsion's
        state.viscosity_stresslet = 1.0 + ctx.stress_xy / (
            walls.gap * walls.area * walls.shear_rate)


#: The model's name in :data:`sd.boundaries.MODELS`.
NAME = "row cell"


def applies(system: System) -> bool:
    """Whether ``system``'s fields describe this model."""
    return system.walls is not None and system.walls.model == "spheres"


def build(system: System) -> RowCell:
    """The model of ``system``."""
    return RowCell(system.walls, system.flow, system.ewald_tolerance)
