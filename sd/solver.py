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

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sps

from sd.assembly import add_pair_blocks, pair_locations, position_map
from sd.linalg import blas_threads, spd_factor_solve, spd_inverse, spd_solve
from sd.mobility import BASIS, grand_mobility
from sd.rigid import active_index, component_index, constraint_matrix
from sd.system import System, as_bool

__all__ = [
    "State",
    "far_field_mobility",
    "grand_resistance",
    "lubrication_terms",
    "solve",
    "solve_configuration",
]


@dataclass
class State:
    """Instantaneous solution for one configuration.

    Body quantities are in-plane: velocities (x, y) and angular velocity about z.
    ``stresslet`` is the hydrodynamic stresslet *on* each sphere (N, 3, 3)
    (zero components outside the active set stay zero).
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


def far_field_mobility(system: System, x: np.ndarray) -> np.ndarray:
    """M∞ in the active component set (kinematic rows first, then E): unbounded or Ewald."""
    idx = active_index(x.shape[0], system.monolayer)
    if system.box is None:
        return grand_mobility(x, components=idx)
    from sd.ewald import ewald_mobility  # periodic far field (Beenakker 1986)

    M = ewald_mobility(x, system.box.lengths, components="monolayer" if system.monolayer else None)
    return M if system.monolayer else M[np.ix_(idx, idx)]


def lubrication_terms(system: System, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pair corrections R2B − R2B∞ in the active set.

    Returns (loc, blocks): loc (npairs, 22) the active rows of each pair's
    [F1,F2,T1,T2,S1,S2] entries (−1: not in the set), blocks (npairs, 22, 22).
    """
    from sd.lubrication import lubrication_pairs

    n = x.shape[0]
    pairs, blocks = lubrication_pairs(
        x,
        cutoff=system.lubrication_cutoff,
        min_gap=system.lubrication_floor,
        box=None if system.box is None else system.box.lengths,
    )
    where = position_map(11 * n, active_index(n, system.monolayer))
    return pair_locations(pairs, n, where), blocks


def _schur_route(
    M: np.ndarray,
    nk: int,
    P: np.ndarray | sps.csr_matrix,
    w: np.ndarray,
    F_ext: np.ndarray,
    loc: np.ndarray,
    blocks: np.ndarray | None,
) -> tuple[np.ndarray, np.ndarray]:
    """Body velocities q and forces f = R(Pq + w) through the Schur complement of M∞.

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
    return q, f


def _lubrication_sparse(loc: np.ndarray, blocks: np.ndarray, size: int) -> sps.csr_matrix:
    rows = np.repeat(loc, 22, axis=1).ravel()
    cols = np.tile(loc, (1, 22)).ravel()
    keep = (rows >= 0) & (cols >= 0)
    return sps.csr_matrix((blocks.ravel()[keep], (rows[keep], cols[keep])), shape=(size, size))


def grand_resistance(system: System, x: np.ndarray, lubrication: bool) -> np.ndarray:
    """Grand resistance R = M∞⁻¹ (+ Σ(R2B − R2B∞)) in the active component set."""
    R = spd_inverse(far_field_mobility(system, x))
    if lubrication:
        loc, blocks = lubrication_terms(system, x)
        if len(loc):
            add_pair_blocks(R, loc, blocks)
    return R


def solve_configuration(
    system: System,
    centers: np.ndarray,
    angles: np.ndarray,
    lubrication: bool = False,
    route: str = "auto",
) -> State:
    """Solve the force/torque balance of every body at the given centres and angles.

    ``route`` picks the dense algebra ("factor", "schur", "inverse"; "auto" by
    cost, see :func:`_solve_at`); all give the same result to round-off.
    """
    if route not in ("auto", "factor", "schur", "inverse"):
        raise ValueError(
            f"route must be 'auto', 'factor', 'schur' or 'inverse', got {route!r}"
        )
    # overlapping bodies have no Stokes solution: refuse rather than evaluate the
    # lubrication functions at the floor (raises sd.OverlapError, a ValueError)
    system.check_overlaps(centers, angles)
    x = system.sphere_positions(centers, angles)
    n = x.shape[0]
    mono = system.monolayer
    body = system.body_of_sphere()
    # one BLAS threading decision for the whole solve (see sd.linalg)
    with blas_threads((6 if mono else 11) * n):
        return _solve_at(system, x, centers, body, lubrication, route)


def _solve_at(
    system: System,
    x: np.ndarray,
    centers: np.ndarray,
    body: np.ndarray,
    lubrication: bool,
    route: str,
) -> State:
    """Body balance Pᵀ R (P q + w) = F_ext with v = P q + w the generalised velocity.

    P = [Σ; 0] maps body velocities to sphere kinematics, w = [−v∞; −e∞]. Equivalent
    routes, R = M∞⁻¹ + L: with few body dof (3(k+1) < rows) a Cholesky factor of M∞
    and k+1 solves (n³/3 + 2n²k flops), otherwise the Schur complement of the
    strain block (:func:`_schur_route`); the explicit inverse (n³) is kept as a
    check. The lubrication part L is added as a sparse product or scattered.
    """
    n = x.shape[0]
    nb = system.n_bodies
    mono = system.monolayer
    kin, strain = component_index(n, mono)
    nk = kin.size
    M = far_field_mobility(system, x)
    na = M.shape[0]
    # imposed flow at the sphere centres, in the active set
    flow = system.flow
    full = np.zeros(11 * n)
    full[: 3 * n] = flow.velocity(x).ravel()
    full[3 * n : 6 * n] = np.tile(flow.omega, n)
    full[6 * n :] = np.tile(np.einsum("mij,ij->m", BASIS, flow.strain), n)
    w = -full[active_index(n, mono)]
    S = constraint_matrix(x, body, centers, mono)
    k = S.shape[1]
    # small systems: dense P (scipy.sparse's per-call overhead dominates below ~2000 rows)
    small = na <= 2000
    if small:
        P = np.zeros((na, k))
        P[:nk] = S.toarray()
    else:
        P = sps.vstack([S, sps.csr_matrix((na - nk, k))]).tocsr()
    loads = system.external_loads()
    if mono:
        F_ext = loads.ravel()
    else:
        F_ext = np.zeros((nb, 6))
        F_ext[:, 0:2] = loads[:, 0:2]
        F_ext[:, 5] = loads[:, 2]
        F_ext = F_ext.ravel()
    loc, blocks = lubrication_terms(system, x) if lubrication else (np.zeros((0, 22)), None)
    if route == "auto":
        route = "factor" if 3 * (k + 1) < na else "schur"
    if route == "schur":
        q, f = _schur_route(M, nk, P, w, F_ext, loc, blocks)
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
        YP, Yw = Y[:, :k], Y[:, k]
        A = np.asarray(P.T @ YP)
        q = spd_solve(0.5 * (A + A.T), F_ext - P.T @ Yw)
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
    nf = len(system.fibers)
    return State(
        fiber_velocity=bv[:nf].copy(),
        fiber_omega=bw[:nf].copy(),
        sphere_velocity=bv[nf:].copy(),
        sphere_omega=bw[nf:].copy(),
        body_velocity=bv.copy(),
        body_omega=bw.copy(),
        positions=x,
        stresslet=stresslet,
        body_velocity_3d=q6,
    )


def solve(system: System, lubrication: bool = True) -> State:
    """Instantaneous rigid-body velocities of every fiber and free sphere.

    ``lubrication=True`` (default) adds the exact two-sphere near-field correction
    (R2B − R2B∞) to the far-field resistance; ``False`` is the far-field FTS model.
    """
    if not isinstance(system, System):
        raise ValueError(f"system must be an sd.System, got {type(system).__name__}")
    lubrication = as_bool("lubrication", lubrication)
    return solve_configuration(system, system.body_centers(), system.body_angles(), lubrication)
