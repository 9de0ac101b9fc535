r"""One solver path: configuration → grand resistance → rigid-body velocities.

Stokesian dynamics (Brady & Bossis 1988): the grand resistance is

    R = (M∞)⁻¹ + (R2B − R2B∞)          (lubrication on)
    R = (M∞)⁻¹                         (far-field only)

with M∞ the far-field FTS mobility (:mod:`sd.mobility`; Ewald-summed in a
periodic box) and R2B − R2B∞ the pairwise near-field correction
(:mod:`sd.lubrication`).  The rigid-body problem (:mod:`sd.rigid`) is then a
small dense solve.  All hydrodynamic matrices are in the active component set
(monolayer: in-plane set; else full 3D).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import NamedTuple

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sps

from sd.assembly import add_pair_blocks, pair_locations, position_map
from sd.linalg import blas_threads, spd_factor_solve, spd_inverse, spd_solve
from sd.mobility import BASIS, grand_mobility
from sd.rigid import active_index, component_index, constraint_matrix
from sd.stresslet import body_moment
from sd.system import System, as_bool
from sd.walls import Walls

__all__ = [
    "State",
    "far_field_mobility",
    "grand_resistance",
    "lubrication_terms",
    "solve",
    "solve_configuration",
    "sphere_rows",
    "wall_background",
    "wall_terms",
    "empty_cell_stress",
    "empty_cell_torque",
    "wall_shear_stress",
]


@dataclass
class State:
    """Instantaneous solution for one configuration.

    Body quantities are in-plane: velocities (x, y) and angular velocity about z.
    ``stresslet`` is the particle stresslet S of each sphere (N, 3, 3) in Batchelor's
    (1970) sense — the symmetric first moment of the traction the fluid exerts on it, so a
    free sphere in shear has S = +(20/3)π E∞ and the particles add (1/V) Σ S to the bulk
    stress (zero components outside the active set stay zero).
    """

    fiber_velocity: np.ndarray  # (n_fib, 2)
    fiber_omega: np.ndarray  # (n_fib,)
    sphere_velocity: np.ndarray  # (n_free, 2)
    sphere_omega: np.ndarray  # (n_free,)
    body_velocity: np.ndarray  # (n_bodies, 2), fibers then free spheres
    body_omega: np.ndarray  # (n_bodies,)
    positions: np.ndarray  # (N, 3) sphere centres
    stresslet: np.ndarray  # (N, 3, 3)
    body_velocity_3d: np.ndarray | None = None  # (n_bodies, 6) when monolayer=False
    #: walls only: hydrodynamic force (Fx, Fy) the fluid exerts on the lower / upper wall
    wall_force: np.ndarray | None = None  # (2, 2)
    #: walls only: hydrodynamic torque Tz on each wall about the point of its row's centre
    #: line (y = −1, y = H + 1) below/above the mean centroid x of the mobile bodies
    #: (CONVENTIONS.md); it includes the particle-free cell's background (wall spheres
    #: held against rotation), :func:`empty_cell_torque`
    wall_torque: np.ndarray | None = None  # (2,)
    #: walls only: eta_r = sigma_xy / sigma_xy(particle-free cell), sigma_xy = F_x^W / A_W
    viscosity: float | None = None
    #: walls: eta_r from the sphere stresslets (volume-average stress theorem), V = H Lx Lz;
    #: sheared box (Lees–Edwards): eta_r = 1 + Σ_b S_b,xy / (V γ̇) with the body stresslets
    #: ``body_stresslet`` and V = Lx Ly Lz
    viscosity_stresslet: float | None = None
    #: particle stresslet of each body (n_bodies, 3, 3), Batchelor's sign as ``stresslet``:
    #: Σ over its spheres of S_i + sym((x_i − X_b) F_i), F_i the hydrodynamic force on
    #: sphere i and X_b the body centroid (for a rigid fiber the force dipole of the
    #: internal constraint forces is most of it; a free force-free sphere has S_b = S_i)
    body_stresslet: np.ndarray | None = None
    #: walls only: the wall-sphere centres used (2 n_per_wall, 3)
    wall_positions: np.ndarray | None = None
    #: hydrodynamic force (x, y) the fluid exerts on each mobile sphere (N, 2); with the
    #: stresslets it gives a body's stresslet (:func:`sd.observables.body_stresslet`)
    sphere_force: np.ndarray | None = None
    #: hydrodynamic torque T_z the fluid exerts on each mobile sphere (N,)
    sphere_torque: np.ndarray | None = None


def far_field_mobility(system: System, x: np.ndarray, t: float = 0.0) -> np.ndarray:
    """M∞ in the active component set (kinematic rows first, then E): unbounded or Ewald.

    ``x`` holds every sphere of the Ewald cell (with walls: the wall spheres too); ``t``
    the time, which sets the Lees–Edwards offset of a sheared box
    (:meth:`sd.System.strain_offset`).
    """
    idx = active_index(x.shape[0], system.monolayer)
    walls = system.walls
    if walls is not None and walls.model == "plane":
        from sd.plane import plane_mobility  # Rotne–Prager–Blake (Swan & Brady 2007)

        return plane_mobility(walls, x, idx)
    if system.cell is None:
        return grand_mobility(x, components=idx)
    from sd.ewald import ewald_mobility  # periodic far field (Beenakker 1986)

    M = ewald_mobility(x, system.cell, tol=system.ewald_tolerance,
                       components="monolayer" if system.monolayer else None,
                       strain_offset=system.strain_offset(t))
    return M if system.monolayer else M[np.ix_(idx, idx)]


def lubrication_terms(
    system: System, x: np.ndarray, n_mobile: int | None = None, t: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """Pair corrections R2B − R2B∞ in the active set.

    ``t`` sets the Lees–Edwards offset of a sheared box (pairs across y = Ly are found at
    their image shifted by s in x).
    ``x`` all spheres; the first ``n_mobile`` (default all) are the mobile ones, and only
    their pairs are lubricated (with walls, the wall is a plane for lubrication: its exact
    sphere–plane terms come from :func:`wall_terms`).  Returns (loc, blocks): loc
    (npairs, 22) the active rows of each pair's [F1,F2,T1,T2,S1,S2] entries (−1: not in
    the set), blocks (npairs, 22, 22).  With walls the pair search is periodic in x and y
    only and takes each pair once, at its nearest image: z-images (at ≥ Lz), further
    x-images and a sphere's own images are left to the far field — the documented rule
    for cells with Lz or Lx below two cut-offs.
    """
    from sd.lubrication import lubrication_pairs

    n = x.shape[0]
    nm = n if n_mobile is None else n_mobile
    where = position_map(11 * n, active_index(n, system.monolayer))
    cell = system.cell
    if cell is not None and system.walls is not None:
        cell = np.array([cell[0], cell[1], 1e9])  # no z-images in the pair search
    pairs, blocks = lubrication_pairs(
        x[:nm],
        cutoff=system.lubrication_cutoff,
        min_gap=system.lubrication_floor,
        box=cell,
        nearest_image_only=system.walls is not None,
        shear=system.strain_offset(t),
    )
    return pair_locations(pairs, n, where), blocks


@dataclass
class WallBackground:
    """The wall-driven flow of the far field at the mobile spheres (walls only).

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


def sphere_rows(n: int, i: np.ndarray) -> np.ndarray:
    """Active monolayer rows (U_x, U_y, Ω_z, e1, e2, e3) of spheres ``i`` among n, (..., 6)."""
    where = position_map(11 * n, active_index(n, True))
    i = np.asarray(i)
    return np.stack([where[3 * i], where[3 * i + 1], where[3 * n + 3 * i + 2],
                     where[6 * n + 5 * i], where[6 * n + 5 * i + 1],
                     where[6 * n + 5 * i + 2]], axis=-1)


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
    """Exact sphere–plane corrections of the mobile spheres near a wall (:mod:`sd.walls`).

    ``x`` all spheres (mobile first, then the wall rows), ``M`` the active far-field
    mobility, ``bg`` the wall background (:func:`wall_background`).
    Returns :class:`WallTerms`: one 22 × 22 "pair" per near sphere holding
    w(δ)(R_ex − R_ss) on its (U_x, U_y, Ω_z) rows, the constant force vector, and which
    sphere and wall each term belongs to.
    """
    from sd.walls import plane_resistance, taper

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


def _schur_route(
    M: np.ndarray,
    nk: int,
    P: np.ndarray | sps.csr_matrix,
    w: np.ndarray,
    F_ext: np.ndarray,
    loc: np.ndarray,
    blocks: np.ndarray | None,
    f_c: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Body velocities q and forces f = R(Pq + w) + f_c through the Schur complement of M∞.

    With M = [[Mkk, Mke], [Mek, Mee]] (kinematic, strain rows), Z = Mee⁻¹ Mek and
    S = Mkk − Mke Z, the kinematic block of M⁻¹ is S⁻¹; the strain rows of f follow
    from M f_ff = v as f_e = Mee⁻¹ (v_e − Mek f_k).  For many body dof (free spheres)
    this costs ≈ 2nₑ²n_k + 2n_k²nₑ + n_k³ flops, mostly BLAS-3, instead of the
    n³ of a full inverse.  The lubrication part L is added to S⁻¹ (kinematic rows)
    and to f (all rows).
    """
    na = M.shape[0]
    Mkk, Mek, Mee = M[:nk, :nk], M[nk:, :nk], M[nk:, nk:]
    with blas_threads(na):
        cf_e = sla.cho_factor(Mee, lower=False, check_finite=False)
        Z = sla.cho_solve(cf_e, Mek, check_finite=False)
        Rkk_ff = spd_inverse(Mkk - Mek.T @ Z)  # kinematic block of M∞⁻¹
    L = _lubrication_sparse(loc, blocks, na) if len(loc) else None
    Rkk = Rkk_ff
    if L is not None:
        Rkk = Rkk_ff.copy()
        add_pair_blocks(Rkk, np.where(loc < nk, loc, -1), blocks)
    Pk = P[:nk]
    w_k, w_e = w[:nk], w[nk:]
    Rw_k = Rkk_ff @ (w_k - Z.T @ w_e)
    if L is not None:
        Rw_k += (L @ w)[:nk]
    Rw_k += f_c[:nk]
    RPk = np.asarray((Pk.T @ Rkk).T)  # Rkk symmetric
    A = np.asarray(Pk.T @ RPk)
    q = spd_solve(0.5 * (A + A.T), F_ext - Pk.T @ Rw_k)
    v = np.asarray(P @ q).ravel() + w
    # far-field forces f_ff = M⁻¹ v from the Schur pieces, then the lubrication part
    f_k = Rkk_ff @ (v[:nk] - Z.T @ v[nk:])
    f_e = sla.cho_solve(cf_e, v[nk:] - Mek @ f_k, check_finite=False)
    f = np.concatenate([f_k, f_e])
    if L is not None:
        f += L @ v
    return q, f + f_c


def _apply_blocks(loc: np.ndarray, blocks: np.ndarray, v: np.ndarray, size: int) -> np.ndarray:
    """L v for the pair blocks (loc, blocks) without assembling L (one product only)."""
    keep = loc >= 0
    vv = np.where(keep, v[np.maximum(loc, 0)], 0.0)
    out = np.zeros(size)
    np.add.at(out, loc[keep], np.einsum("kij,kj->ki", blocks, vv)[keep])
    return out


def _lubrication_sparse(loc: np.ndarray, blocks: np.ndarray, size: int) -> sps.csr_matrix:
    rows = np.repeat(loc, 22, axis=1).ravel()
    cols = np.tile(loc, (1, 22)).ravel()
    keep = (rows >= 0) & (cols >= 0)
    return sps.csr_matrix((blocks.ravel()[keep], (rows[keep], cols[keep])), shape=(size, size))


def grand_resistance(system: System, x: np.ndarray, lubrication: bool,
                     t: float = 0.0) -> np.ndarray:
    """Grand resistance R = M∞⁻¹ (+ Σ(R2B − R2B∞)) in the active component set (at time
    ``t``: the Lees–Edwards offset of a sheared box)."""
    R = spd_inverse(far_field_mobility(system, x, t))
    if lubrication:
        loc, blocks = lubrication_terms(system, x, system.n_spheres, t)
        if len(loc):
            add_pair_blocks(R, loc, blocks)
    return R


def solve_configuration(
    system: System,
    centers: np.ndarray,
    angles: np.ndarray,
    lubrication: bool = False,
    route: str = "auto",
    t: float = 0.0,
) -> State:
    """Solve the force/torque balance of every body at the given centres and angles.

    ``t`` is the time, which places the moving wall spheres (walls) or the Lees–Edwards
    images (sheared box: offset s(t) = (γ̇ t Ly) mod Lx of the image row above).
    ``route`` picks the dense algebra ("factor", "schur", "inverse"; "auto" by
    cost, see :func:`_solve_at`); all give the same result to round-off.
    """
    if route not in ("auto", "factor", "schur", "inverse"):
        raise ValueError(
            f"route must be 'auto', 'factor', 'schur' or 'inverse', got {route!r}"
        )
    # overlapping bodies have no Stokes solution: refuse rather than evaluate the
    # lubrication functions at the floor (raises sd.OverlapError, a ValueError)
    t = float(t)
    if not math.isfinite(t):
        raise ValueError(f"t must be a finite time, got {t!r}")
    system.check_overlaps(centers, angles, t)
    x = system.sphere_positions(centers, angles)
    n = x.shape[0]
    mono = system.monolayer
    body = system.body_of_sphere()
    # one BLAS threading decision for the whole solve (see sd.linalg)
    with blas_threads((6 if mono else 11) * (n + (0 if system.walls is None else
                                                   2 * system.walls.n_per_wall))):
        f_rep, virial = system.repulsion_on_spheres(centers, angles, virial=True, t=t)
        loads = system.loads(centers, angles, t, f_rep)
        return _solve_at(system, x, centers, body, lubrication, route, t, loads,
                         (f_rep, virial))


def _solve_at(
    system: System,
    x: np.ndarray,
    centers: np.ndarray,
    body: np.ndarray,
    lubrication: bool,
    route: str,
    t: float,
    loads: np.ndarray,
    repulsion: tuple[np.ndarray, np.ndarray] | None = None,
) -> State:
    """Body balance Pᵀ R (P q + w) = F_ext with v = P q + w the generalised velocity.

    P = [Σ; 0] maps body velocities to sphere kinematics, w = [−v∞; −e∞]. Equivalent
    routes, R = M∞⁻¹ + L: with few body dof (3(k+1) < rows) a Cholesky factor of M∞
    and k+1 solves (n³/3 + 2n²k flops), otherwise the Schur complement of the
    strain block (:func:`_schur_route`); the explicit inverse (n³) is kept as a
    check. The lubrication part L is added as a sparse product or scattered.

    Walls (paper eqs 4–6): the wall spheres are appended after the mobile ones as two
    rigid bodies with prescribed velocity; their kinematics enter w, and their forces
    follow from f.
    """
    n_m = x.shape[0]
    nb = system.n_bodies
    mono = system.monolayer
    walls = system.walls
    plane = walls is not None and walls.model == "plane"
    if plane:
        walls = None  # smooth planes: no wall bodies; the Couette flow is the ambient flow
    if walls is not None:
        x_ref = float(np.mean(centers[:, 0])) if nb else 0.5 * walls.length
        xw = walls.wall_positions(t, x_ref)
        x = np.vstack([x, xw])
        nw = walls.n_per_wall
        body = np.concatenate([body, np.full(nw, nb), np.full(nw, nb + 1)])
        centers = np.vstack([centers[:, :2], [[x_ref, -1.0], [x_ref, walls.gap + 1.0]]])
    n = x.shape[0]
    kin, strain = component_index(n, mono)
    nk = kin.size
    M = far_field_mobility(system, x, t)
    na = M.shape[0]
    # imposed flow at the sphere centres, in the active set.  In a Lees–Edwards cell the
    # unknowns are the lab velocities U and the Ewald sums give U − u∞(x), periodic on the
    # sheared lattice: a body one row up (x + a2) has u∞ larger by γ̇ Ly e_x at every
    # sphere and so the same disturbance, whichever image of it is passed in
    flow = system.flow
    full = np.zeros(11 * n)
    if plane:
        # u∞ = Couette (two planes) or γ̇ y (one plane at rest): no slip on the planes
        pw = system.walls
        flow = type(flow)(pw.shear_rate)
        full[: 3 * n : 3] = pw.couette(x[:, 1])
    else:
        full[: 3 * n] = flow.velocity(x).ravel()
    full[3 * n : 6 * n] = np.tile(flow.omega, n)
    full[6 * n :] = np.tile(np.einsum("mij,ij->m", BASIS, flow.strain), n)
    w = -full[active_index(n, mono)]
    S = constraint_matrix(x, body, centers, mono)
    S_wall = None
    if walls is not None:
        S_wall = S[:, 3 * nb :]
        S = S[:, : 3 * nb]
        w[:nk] += S_wall @ walls.wall_velocities().ravel()
    k = S.shape[1]
    # small systems: dense P (scipy.sparse's per-call overhead dominates below ~2000 rows)
    small = na <= 2000
    if small:
        P = np.zeros((na, k))
        P[:nk] = S.toarray()
    else:
        P = sps.vstack([S, sps.csr_matrix((na - nk, k))]).tocsr()
    if mono:
        F_ext = loads.ravel()
    else:
        F_ext = np.zeros((nb, 6))
        F_ext[:, 0:2] = loads[:, 0:2]
        F_ext[:, 5] = loads[:, 2]
        F_ext = F_ext.ravel()
    near_terms = None
    if lubrication:
        loc, blocks = lubrication_terms(system, x, n_m, t)
        f_c = np.zeros(na)
        if plane:
            from sd.plane import plane_terms

            where = position_map(11 * n, active_index(n, mono))
            p_loc, p_blocks = plane_terms(system.walls, x, where, system.lubrication_floor)
            if len(p_loc):
                loc = np.vstack([loc.reshape(-1, 22), p_loc])
                blocks = np.concatenate([blocks.reshape(-1, 22, 22), p_blocks])
        if walls is not None:
            # pair lubrication acts on the motion relative to the wall-driven background
            # flow (not the cell frame's zero); the exact wall terms relative to Couette
            bg = wall_background(M, w, n, n_m)
            if len(loc):
                f_c -= _apply_blocks(loc, blocks, bg.u, na)
            near_terms = wall_terms(system, x, n_m, M, bg)
            loc = np.vstack([loc.reshape(-1, 22), near_terms.loc])
            blocks = np.concatenate([blocks, near_terms.blocks])
            f_c += near_terms.f
    else:
        loc, blocks, f_c = np.zeros((0, 22)), None, np.zeros(na)
    if route == "auto":
        route = "factor" if 3 * (k + 1) < na else "schur"
    if route == "schur" and walls is not None:  # the rows model (plane: walls is None here)
        # the walls' kinematic rows are prescribed: eliminate them with the strain rows,
        # so the Schur complement is taken on the mobile spheres' rows only (~10 % fewer
        # flops at 300 spheres + 80 wall spheres)
        keep = sphere_rows(n, np.arange(n_m))[:, :3].ravel()
        rest = np.setdiff1d(np.arange(na), keep, assume_unique=True)
        perm = np.concatenate([keep, rest])
        inv = np.empty_like(perm)
        inv[perm] = np.arange(na)
        loc_p = np.where(loc >= 0, inv[np.maximum(loc, 0)], -1) if len(loc) else loc
        q, f_p = _schur_route(M[np.ix_(perm, perm)], keep.size, P[perm], w[perm], F_ext,
                              loc_p, blocks, f_c[perm])
        f = np.empty(na)
        f[perm] = f_p
    elif route == "schur":
        q, f = _schur_route(M, nk, P, w, F_ext, loc, blocks, f_c)
    else:
        if route == "factor":
            rhs_mat = np.column_stack([P if small else P.toarray(), w])
            Y = spd_factor_solve(M, rhs_mat)
            if len(loc) and small:
                L = np.zeros((na, na))
                add_pair_blocks(L, loc, blocks)
                Y += L @ rhs_mat
            elif len(loc):
                Y += _lubrication_sparse(loc, blocks, na) @ rhs_mat
        else:
            R = spd_inverse(M)
            if len(loc):
                add_pair_blocks(R, loc, blocks)
            Y = np.column_stack([np.asarray((P.T @ R).T), R @ w])  # R symmetric
        YP, Yw = Y[:, :k], Y[:, k] + f_c
        A = np.asarray(P.T @ YP)
        q = spd_solve(0.5 * (A + A.T), F_ext - P.T @ Yw) if k else np.zeros(0)
        # forces/stresslets exerted on the fluid; the stresslet on the particles is minus that
        f = YP @ q + Yw
    f_e = f[nk:]
    s_full = np.zeros(5 * n)
    s_full[strain - 6 * n] = -f_e
    stresslet = np.einsum("mij,nm->nij", BASIS, s_full.reshape(n, 5))
    if mono:
        q3 = q.reshape(nb, 3)
        bv, bw, q6 = q3[:, :2], q3[:, 2], None
    else:
        q6 = q.reshape(nb, 6)
        bv, bw = q6[:, :2], q6[:, 5]
    # hydrodynamic force ON each mobile sphere: minus the F rows of f (what it exerts on the
    # fluid), kinematic rows [U of all spheres | Ω of all spheres], (x, y) per sphere in the
    # monolayer set
    nu = 2 if mono else 3
    f_on = np.zeros((n_m, 3))
    f_on[:, :nu] = -f[: nu * n].reshape(n, nu)[:n_m]
    c3 = np.zeros((nb, 3))
    c3[:, :2] = centers[:nb, :2]
    d = x[:n_m] - c3[body[:n_m]]
    body_s = body_moment(stresslet[:n_m], d, f_on, body[:n_m], nb)
    nf = len(system.fibers)
    # kinematic rows: [U of every sphere (2 or 3 each) | Ω of every sphere (Ωz, or 3)]
    du, dw = (2, 1) if mono else (3, 3)
    hydro_f = -f[: du * n].reshape(n, du)[:n_m, :2]
    hydro_t = -f[du * n : (du + dw) * n].reshape(n, dw)[:n_m, -1]
    state = State(
        fiber_velocity=bv[:nf].copy(),
        fiber_omega=bw[:nf].copy(),
        sphere_velocity=bv[nf:].copy(),
        sphere_omega=bw[nf:].copy(),
        body_velocity=bv.copy(),
        body_omega=bw.copy(),
        positions=x[:n_m],
        stresslet=stresslet[:n_m],
        body_velocity_3d=q6,
        body_stresslet=body_s,
        sphere_force=hydro_f.copy(),
        sphere_torque=hydro_t.copy(),
    )
    if plane:
        _plane_observables(system, state, f, x, n, body, centers, repulsion)
    if system.lees_edwards:
        # volume-average stress theorem (Batchelor 1970) in the Lees–Edwards cell: the mean
        # velocity gradient is the imposed one, so sigma_xy = mu gamma_dot + (1/V) Σ_b S_b,xy
        # with V = Lx Ly Lz (the monolayer's bodies in one periodic layer of depth Lz)
        box = system.box
        s_xy = float(body_s[:, 0, 1].sum()) + _repulsion_stress_xy(
            x[:n_m], body[:n_m], centers[:nb], repulsion)
        state.viscosity_stresslet = 1.0 + s_xy / (box.volume * flow.rate)
    if walls is not None:
        # hydrodynamic force/torque ON each wall = minus what the wall exerts on the fluid
        on_wall = -np.asarray(S_wall.T @ f[:nk]).reshape(2, 3)
        if near_terms is not None:
            # the exact sphere–plane terms exchange momentum with the plane, not with the
            # wall spheres: the force/torque Δf a near sphere exerts on the fluid through
            # them is passed on to its wall (moment about the wall's reference point)
            v = np.asarray(P @ q).ravel() + w
            on_wall += _near_wall_reaction(near_terms, v, x, centers[nb:])
        state.wall_force = on_wall[:, :2].copy()
        state.wall_torque = on_wall[:, 2].copy()
        state.wall_positions = xw
        stress = wall_shear_stress(walls, state.wall_force)
        state.viscosity = stress / empty_cell_stress(walls, t, system.ewald_tolerance)
        # volume-average stress theorem (Batchelor 1970): sigma_xy = mu <2 E_xy> + (1/V) sum
        # S_xy, with S the particle stresslet (state.stresslet, + (20/3) pi E for a free
        # sphere) and V = H Lx Lz the volume between the planes; <2 E_xy> = 2U/H for
        # non-slipping plane walls (ours slip: see the wall_cell_z case)
        # the bodies' stresslets (State.body_stresslet: a fiber's includes the force dipole
        # of its spheres' hydrodynamic forces) and the repulsion's stress
        s_xy = float(body_s[:, 0, 1].sum()) + _repulsion_stress_xy(
            x[:n_m], body[:n_m], centers[:nb], repulsion)
        state.viscosity_stresslet = 1.0 + s_xy / (
            walls.gap * walls.area * walls.shear_rate)
    return state


def _plane_observables(system: System, state: State, f: np.ndarray, x: np.ndarray, n: int,
                       body: np.ndarray, centers: np.ndarray,
                       repulsion: tuple[np.ndarray, np.ndarray] | None = None) -> None:
    """Wall force, η_r and the stresslet η_r of the plane model (:mod:`sd.plane`)."""
    from sd.plane import plane_wall_force

    pw = system.walls
    rows = sphere_rows(n, np.arange(n))
    F = f[rows[:, :2]]
    force = plane_wall_force(pw, x[:, 1], F, f[rows[:, 2]], f[rows[:, 5]])
    state.wall_force = force
    state.wall_torque = np.full(2, np.nan)
    state.wall_positions = np.zeros((0, 3))
    if pw.planes == ((0.0, 1),) or pw.shear_rate == 0.0:  # no Couette stress to compare
        state.viscosity = state.viscosity_stresslet = float("nan")
        return
    stress = wall_shear_stress(pw, force)
    state.viscosity = stress / (pw.shear_rate * 1.0)  # particle-free: μ γ̇ (μ = 1)
    s_xy = float(state.body_stresslet[:, 0, 1].sum()) + _repulsion_stress_xy(
        x, body, centers, repulsion)
    state.viscosity_stresslet = 1.0 + s_xy / (pw.gap * pw.area * pw.shear_rate)


def _repulsion_stress_xy(x: np.ndarray, body: np.ndarray, centers: np.ndarray,
                         repulsion: tuple[np.ndarray, np.ndarray] | None) -> float:
    """The inter-particle part of Σ_b [S_b^H − x_b F_b^P]_xy beyond the hydrodynamic
    stresslets (State.body_stresslet).

    The particle stress of rigid bodies with inter-particle forces (Batchelor 1970;
    Brady & Bossis 1988) is (1/V) Σ_b [S_b^H − x_b F_b^P], F_b^P the inter-particle force
    on body b; with pair forces F_αβ, −Σ_b x_b F_b^P = −Σ_pairs sym(r_αβ F_αβ) + Σ_α
    sym((x_α − x_b) F_α^P) (the pair virial, periodic through the minimum image; free
    spheres add only the virial).  ``repulsion`` = (force on each sphere (n, 2), pair
    virial Σ r ⊗ F (2, 2)) or None.
    """
    if repulsion is None:
        return 0.0
    F, W = repulsion
    d = x[:, :2] - centers[body, :2]
    return float(0.5 * np.sum(d[:, 0] * F[:, 1] + d[:, 1] * F[:, 0]) - 0.5 * (W[0, 1] + W[1, 0]))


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


def wall_shear_stress(walls: Walls, wall_force: np.ndarray) -> float:
    """σ_xy = F_x^W / A_W (paper eq 9), the mean of both walls (lower pushed +x, upper −x)."""
    return float(0.5 * (wall_force[0, 0] - wall_force[1, 0]) / walls.area)


@lru_cache(maxsize=256)
def _empty_cell(walls: Walls, offset: float, tol: float) -> tuple[float, tuple[float, float]]:
    """(σ_xy, wall torques) of the particle-free cell, upper row shifted by ``offset``."""
    x = walls.wall_positions(0.0)
    n = walls.n_per_wall
    x[n:, 0] += offset  # only the relative shift of the two rows matters (periodic in x)
    system = System(walls=walls, ewald_tolerance=tol)
    M = far_field_mobility(system, x)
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


def solve(system: System, lubrication: bool = True) -> State:
    """Instantaneous rigid-body velocities of every fiber and free sphere.

    ``lubrication=True`` (default) adds the exact two-sphere near-field correction
    (R2B − R2B∞) to the far-field resistance; ``False`` is the far-field FTS model.
    """
    if not isinstance(system, System):
        raise ValueError(f"system must be an sd.System, got {type(system).__name__}")
    lubrication = as_bool("lubrication", lubrication)
    return solve_configuration(system, system.body_centers(), system.body_angles(), lubrication)
