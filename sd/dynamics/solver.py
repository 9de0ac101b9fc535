r"""One solver path: configuration → grand resistance → rigid-body velocities.

Stokesian dynamics (Brady & Bossis 1988): the grand resistance is

    R = (M∞)⁻¹ + (R2B − R2B∞)          (lubrication on)
    R = (M∞)⁻¹                         (far-field only)

with M∞ the far-field FTS mobility (:mod:`sd.farfield.mobility`; Ewald-summed in a
periodic box) and R2B − R2B∞ the pairwise near-field correction
(:mod:`sd.nearfield.lubrication`).  The rigid-body problem (:mod:`sd.bodies.rigid`) is then a
small dense solve.  All hydrodynamic matrices are in the active component set
(monolayer: in-plane set; else full 3D).
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sps

from sd.bodies.body_correction import BodyTerms, body_terms, keep_pairs
from sd.bodies.rigid import active_index, component_index, constraint_matrix
from sd.bodies.stresslet import body_moment
from sd.bodies.system import System, as_bool
from sd.boundaries.base import SolveContext
from sd.dynamics.assembly import add_pair_blocks, pair_locations, position_map, sphere_rows
from sd.dynamics.linalg import blas_threads, spd_factor_solve, spd_inverse, spd_solve
from sd.dynamics.state import State
from sd.farfield.mobility import BASIS

__all__ = [
    "State",
    "far_field_mobility",
    "grand_resistance",
    "lubrication_terms",
    "solve",
    "solve_configuration",
    "sphere_rows",
]


#: The dense routes of :func:`solve_at` ("auto" picks by cost).
ROUTES = ("auto", "factor", "schur", "mixed", "inverse")


def far_field_mobility(system: System, x: np.ndarray, t: float = 0.0) -> np.ndarray:
    """M∞ in the active component set (kinematic rows first, then E) of the system's
    boundary model (:attr:`sd.System.boundary`: unbounded, Ewald, Blake, …).

    ``x`` holds every sphere of the cell (with prescribed bodies, e.g. the paper's wall
    rows, their spheres too); ``t`` the time (e.g. the Lees–Edwards offset of a sheared box).
    """
    idx = active_index(x.shape[0], system.monolayer)
    return system.boundary.mobility(x, idx, system.monolayer, t)


def lubrication_terms(
    system: System, x: np.ndarray, n_mobile: int | None = None, t: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """Pair corrections R2B − R2B∞ in the active set.

    ``x`` all spheres; the first ``n_mobile`` (default all) are the mobile ones, and only
    their pairs are lubricated (a wall is a plane for lubrication: its exact terms are the
    boundary model's near field).  The boundary model says how the pair search sees the
    cell (:meth:`sd.boundaries.base.Boundary.pair_rules`: periodic images, the shear
    offset at time ``t``, nearest image only).  Returns (loc, blocks): loc (npairs, 22)
    the active rows of each pair's [F1,F2,T1,T2,S1,S2] entries (−1: not in the set),
    blocks (npairs, 22, 22).
    """
    from sd.nearfield.lubrication import lubrication_pairs

    n = x.shape[0]
    nm = n if n_mobile is None else n_mobile
    where = position_map(11 * n, active_index(n, system.monolayer))
    pairs, blocks = lubrication_pairs(
        x[:nm],
        cutoff=system.lubrication_cutoff,
        min_gap=system.lubrication_floor,
        **system.boundary.pair_rules(t),
    )
    # the body-correction modes that drop pairs inside a body (sd.bodies.body_correction)
    keep = keep_pairs(system.body_correction, pairs, system.body_of_sphere)
    if keep is not None:
        pairs, blocks = pairs[keep], blocks[keep]
    return pair_locations(pairs, n, where), blocks


def _schur_route(
    M: np.ndarray,
    nk: int,
    P: np.ndarray | sps.csr_matrix,
    w: np.ndarray,
    F_ext: np.ndarray,
    loc: np.ndarray,
    blocks: np.ndarray | None,
    f_c: np.ndarray,
    bt: BodyTerms | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Body velocities q and forces f = R(Pq + w) + f_c through the Schur complement of M∞
    (``bt``: the bodies' one-body corrections, :func:`_body_solve`).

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
        # Mee = UᵀU: W = U⁻ᵀ Mek (one triangular solve), S = Mkk − WᵀW (a symmetric rank-k
        # update, half a product), and Zᵀv = Wᵀ U⁻ᵀ v for the few vectors that need Z
        W = sla.solve_triangular(cf_e[0], Mek, trans="T", lower=False, check_finite=False)
        S = sla.blas.dsyrk(-1.0, W, beta=1.0, c=Mkk, trans=1, lower=0)
        Rkk_ff = spd_inverse(S)  # kinematic block of M∞⁻¹ (the upper triangle of S is read)

    def zt(v: np.ndarray) -> np.ndarray:
        return W.T @ sla.solve_triangular(cf_e[0], v, trans="T", lower=False,
                                          check_finite=False)
    L = _lubrication_sparse(loc, blocks, na) if len(loc) else None
    Rkk = Rkk_ff
    if L is not None:
        Rkk = Rkk_ff.copy()
        add_pair_blocks(Rkk, np.where(loc < nk, loc, -1), blocks)
    Pk = P[:nk]
    w_k, w_e = w[:nk], w[nk:]
    Rw_k = Rkk_ff @ (w_k - zt(w_e))
    if L is not None:
        Rw_k += (L @ w)[:nk]
    Rw_k += f_c[:nk]
    perm = _permutation(Pk)
    if perm is not None:  # free spheres: the bodies' rows are the kinematic rows
        A = Rkk[np.ix_(perm, perm)]
    else:
        RPk = np.asarray((Pk.T @ Rkk).T)  # Rkk symmetric
        A = np.asarray(Pk.T @ RPk)
    q = _body_solve(0.5 * (A + A.T), F_ext - Pk.T @ Rw_k, bt)
    v = np.asarray(P @ q).ravel() + w
    # far-field forces f_ff = M⁻¹ v from the Schur pieces, then the lubrication part
    f_k = Rkk_ff @ (v[:nk] - zt(v[nk:]))
    f_e = sla.cho_solve(cf_e, v[nk:] - Mek @ f_k, check_finite=False)
    f = np.concatenate([f_k, f_e])
    if L is not None:
        f += L @ v
    return q, f + f_c


#: Schur-route systems from this many active rows on are factored in single precision and
#: refined in double (:func:`_mixed_schur_route`): the factors cost half the time of
#: float64 ones (AVX-512 OpenBLAS, n = 3000: potrf, trsm, syrk 2.3–2.8× faster)
MIXED_MIN_ROWS = 1200
#: refinement steps before the mixed route gives up and the float64 route solves instead
MIXED_MAX_STEPS = 12


def _spd_inverse32(S: np.ndarray) -> np.ndarray:
    """Inverse of a float32 SPD matrix whose upper triangle holds it (potrf/potri), in
    the upper triangle of the result (the lower one is not set: read it with symv)."""
    c, info = sla.lapack.spotrf(S, lower=False, clean=False, overwrite_a=True)
    if info != 0:
        raise np.linalg.LinAlgError(f"Schur complement not positive definite (info={info})")
    inv, info = sla.lapack.spotri(c, lower=False, overwrite_c=True)
    if info != 0:
        raise np.linalg.LinAlgError(f"spotri failed (info={info})")
    return inv


def _mixed_schur_route(
    M: np.ndarray,
    nk: int,
    P: np.ndarray | sps.csr_matrix,
    w: np.ndarray,
    F_ext: np.ndarray,
    loc: np.ndarray,
    blocks: np.ndarray | None,
    f_c: np.ndarray,
    bt: BodyTerms | None = None,
    max_steps: int = MIXED_MAX_STEPS,
) -> tuple[np.ndarray, np.ndarray, dict] | None:
    """The Schur route (:func:`_schur_route`) with single-precision factors and iterative
    refinement in double precision (Moler 1967; Langou et al. 2006, LAPACK's dsposv).

    The system solved is the one of every route, written with the far-field forces g:

        M g − P q = w,        Pᵀ (g + L (P q + w) + f_c) + ΔK q = F_ext − Δb,

    (v = P q + w the sphere velocities, f = g + L v + f_c the forces on the fluid).  Its
    residuals are computed in float64 with M, L and P themselves; each correction solves
    the same system with M replaced by M̃, the float32 block factorisation
    (Mee = UᵀU, W = U⁻ᵀ Mek, S̃ = Mkk − WᵀW, S̃⁻¹ explicit), and the body matrix
    Ã = Pᵀ(S̃⁻¹ + L)P + ΔK factored in float32.  The error contracts by ~κ·u₃₂ per step,
    so a few steps reach float64 accuracy; the loop stops when the normwise backward error
    of both block rows is below √n u₆₄ (dsposv's test).  Returns None if it has not after
    ``max_steps`` steps (or a float32 factor fails): the caller then takes the float64
    route.  The third value says what was done (``State.solve_info``).
    """
    na = M.shape[0]
    k = P.shape[1]
    eps = np.finfo(float).eps * math.sqrt(na)
    # float32 copies of the blocks, C-ordered: Mee and Mkk are symmetric and Mkeᵀ = Mek, so
    # their transposes are the Fortran-ordered operands LAPACK takes without another copy
    Mee = np.ascontiguousarray(M[nk:, nk:], dtype=np.float32)
    Mke = np.ascontiguousarray(M[:nk, nk:], dtype=np.float32)
    Mkk = np.ascontiguousarray(M[:nk, :nk], dtype=np.float32)
    with blas_threads(na):
        U, info = sla.lapack.spotrf(Mee.T, lower=0, clean=0, overwrite_a=1)  # Mee = UᵀU
        if info != 0:
            return None
        W = sla.blas.strsm(1.0, U, Mke.T, side=0, lower=0, trans_a=1)  # U⁻ᵀ Mek
        S = sla.blas.ssyrk(-1.0, W, beta=1.0, c=Mkk.T, trans=1, lower=0, overwrite_c=1)
        try:
            Sinv = _spd_inverse32(S)
        except np.linalg.LinAlgError:
            return None
    del Mee, Mkk, S

    def m_inv(r: np.ndarray) -> np.ndarray:
        """M̃⁻¹ r from the float32 blocks (module docstring of _schur_route)."""
        r32 = r.astype(np.float32)
        y = sla.solve_triangular(U, r32[nk:], trans="T", lower=False, check_finite=False)
        g_k = sla.blas.ssymv(1.0, Sinv, r32[:nk] - W.T @ y, lower=0)
        g_e = sla.cho_solve((U, False), r32[nk:] - Mke.T @ g_k, check_finite=False)
        return np.concatenate([g_k, g_e]).astype(float)

    L = _lubrication_sparse(loc, blocks, na) if len(loc) else None
    Lkk = L[:nk, :nk].tocoo() if L is not None else None
    Pk = P[:nk]
    perm = _permutation(Pk)
    dK, b2 = None, F_ext
    if bt is not None:
        dK, db = bt.matrix_and_rhs(k)
        b2 = F_ext - db
    # the body matrix Ã = Pᵀ(S̃⁻¹ + L)P + ΔK, factored in float32 (its upper triangle)
    if perm is not None:
        # free spheres: Pᵀ A P q = r  ⇔  A (P q) = P r, so A is factored in the kinematic
        # rows' order as it is (no gather of the dense matrix); its upper triangle is read
        A = Sinv.copy(order="F")
        if Lkk is not None:
            np.add.at(A, (Lkk.row, Lkk.col), Lkk.data.astype(np.float32))
        if dK is not None:
            A[np.ix_(perm, perm)] += dK
    else:
        Rkk = Sinv.astype(float)
        Rkk = np.triu(Rkk) + np.triu(Rkk, 1).T
        if Lkk is not None:
            np.add.at(Rkk, (Lkk.row, Lkk.col), Lkk.data)
        A = np.asarray(Pk.T @ np.asarray((Pk.T @ Rkk).T))
        del Rkk
        if dK is not None:
            A += dK
        A = np.asfortranarray(A, dtype=np.float32)
    with blas_threads(na):
        cb, info = sla.lapack.spotrf(A, lower=0, clean=0, overwrite_a=1)
    if info != 0:
        return None

    def body_inv(r: np.ndarray) -> np.ndarray:
        """Ã⁻¹ r (float32 factor)."""
        if perm is None:
            return sla.cho_solve((cb, False), r.astype(np.float32),
                                 check_finite=False).astype(float)
        z = np.empty(k, dtype=np.float32)
        z[perm] = r
        return sla.cho_solve((cb, False), z, check_finite=False)[perm].astype(float)

    # norms for the backward errors (∞-norms; L's and ΔK's from their entries)
    # (LAPACK wrappers copy C-ordered arrays: Mᵀ is M's Fortran view, ‖Mᵀ‖₁ = ‖M‖∞)
    nM = float(sla.lapack.dlange("1", M.T))
    nP = float(abs(Pk).sum(axis=1).max()) if k else 0.0
    nL = float(abs(L).sum(axis=1).max()) if L is not None else 0.0
    nK = float(np.abs(dK).sum(axis=1).max()) if dK is not None and k else 0.0
    q, g = np.zeros(k), np.zeros(na)
    for step in range(max_steps + 1):
        v = np.asarray(P @ q).ravel() + w
        r1 = v - M @ g if step else v.copy()  # (g = 0 at the start)
        f = g + f_c
        if L is not None:
            f = f + L @ v
        r2 = b2 - np.asarray(Pk.T @ f[:nk]).ravel()
        if dK is not None:
            r2 -= dK @ q
        n_g, n_q, n_v = (float(np.abs(a).max()) if a.size else 0.0 for a in (g, q, v))
        be1 = float(np.abs(r1).max()) / max(nM * n_g + nP * n_q + np.abs(w).max(), 1e-300)
        be2 = (float(np.abs(r2).max()) if k else 0.0) / max(
            nP * (n_g + nL * n_v + float(np.abs(f_c).max())) + nK * n_q
            + (float(np.abs(b2).max()) if k else 0.0), 1e-300)
        be = max(be1, be2)
        if be <= eps:
            return q, f, {"route": "mixed", "steps": step, "backward_error": be}
        if step == max_steps:
            break
        h = m_inv(r1)
        dq = body_inv(r2 - np.asarray(Pk.T @ h[:nk]).ravel()) if k else np.zeros(0)
        dv = np.asarray(P @ dq).ravel()
        q = q + dq
        g = g + m_inv(r1 + dv)
    return None


def _permutation(P: np.ndarray | sps.spmatrix) -> np.ndarray | None:
    """perm with P[perm[c], c] = 1 the only non-zeros, if the projection P is a permutation
    (every body a free sphere); then Pᵀ R P = R[perm][:, perm], and the products, ~0.5 s
    at 1000 spheres, are skipped.  None otherwise."""
    if P.shape[0] != P.shape[1]:
        return None
    c = sps.csc_matrix(P)
    n = P.shape[0]
    c.eliminate_zeros()
    if c.nnz != n or not np.array_equal(c.indptr, np.arange(n + 1)) or np.any(c.data != 1.0):
        return None
    perm = c.indices
    if np.unique(perm).size != n:
        return None
    return perm


def _body_solve(A: np.ndarray, rhs: np.ndarray, bt: BodyTerms | None) -> np.ndarray:
    """q from the body balance A q = rhs, with the one-body corrections ΔK q + Δb of
    ``bt`` added to it (:mod:`sd.bodies.body_correction`)."""
    if bt is None:
        return spd_solve(A, rhs)
    dK, db = bt.matrix_and_rhs(A.shape[0])
    return spd_solve(A + dK, rhs - db)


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

    ``t`` is the time, which places the bodies of prescribed motion (the paper's wall rows)
    or the Lees–Edwards images (sheared box: offset s(t) = (γ̇ t Ly) mod Lx of the image
    row above).  ``route`` picks the dense algebra ("factor", "schur", "mixed",
    "inverse"; "auto" by cost, see :func:`solve_at`); all give the same result to
    round-off (the mixed route to a backward error of √n u₆₄).
    """
    if route not in ROUTES:
        raise ValueError(
            f"route must be one of {', '.join(map(repr, ROUTES))}, got {route!r}"
        )
    # overlapping bodies have no Stokes solution: refuse rather than evaluate the
    # lubrication functions at the floor (raises sd.OverlapError, a ValueError)
    t = float(t)
    if not math.isfinite(t):
        raise ValueError(f"t must be a finite time, got {t!r}")
    system.check_overlaps(centers, angles, t)
    x = system.sphere_positions(centers, angles)
    n = x.shape[0]
    body = system.body_of_sphere()
    # one BLAS threading decision for the whole solve (see sd.dynamics.linalg)
    with blas_threads((6 if system.monolayer else 11)
                      * (n + system.boundary.n_prescribed_spheres)):
        f_rep, virial = system.repulsion_on_spheres(centers, angles, virial=True, t=t)
        loads = system.loads(centers, angles, t, f_rep)
        return solve_at(system, x, centers, body, lubrication, route, t, loads,
                        (f_rep, virial))


def solve_at(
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
    strain block (:func:`_schur_route`), from ``MIXED_MIN_ROWS`` rows on with float32
    factors refined in float64 (:func:`_mixed_schur_route`, the float64 route if it
    stalls; ``State.solve_info`` says which ran); the explicit inverse (n³) is kept as a
    check. The lubrication part L is added as a sparse product or scattered.

    The boundary model (:attr:`sd.System.boundary`) supplies the rest: bodies of
    prescribed motion (paper eqs 4–6: the wall rows, appended after the mobile spheres,
    their kinematics in w and their forces from f), the ambient flow, M∞, the pair-search
    rules, its own near-field terms and its observables.  This is the solver's one path;
    the paper's rigidity scheme calls it with every sphere a body (no overlap check).
    """
    n_m = x.shape[0]
    nb = system.n_bodies
    mono = system.monolayer
    bnd = system.boundary
    # the fibers' one-body corrections (sd.bodies.body_correction), added at body level
    bt = body_terms(system, x, centers, body, lubrication)
    pres = bnd.prescribed(centers, t)
    if pres is not None:
        x = np.vstack([x, pres.x])
        body = np.concatenate([body, nb + pres.body])
        centers = np.vstack([centers[:, :2], pres.centers])
    n = x.shape[0]
    kin, strain = component_index(n, mono)
    nk = kin.size
    M = far_field_mobility(system, x, t)
    na = M.shape[0]
    # imposed flow at the sphere centres, in the active set.  In a Lees–Edwards cell the
    # unknowns are the lab velocities U and the Ewald sums give U − u∞(x), periodic on the
    # sheared lattice: a body one row up (x + a2) has u∞ larger by γ̇ Ly e_x at every
    # sphere and so the same disturbance, whichever image of it is passed in
    w = -bnd.ambient(x)[active_index(n, mono)]
    S = constraint_matrix(x, body, centers, mono)
    S_pres = None
    if pres is not None:
        S_pres = S[:, 3 * nb :]
        S = S[:, : 3 * nb]
        w[:nk] += S_pres @ pres.velocity.ravel()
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
    ctx = SolveContext(system=system, x=x, n_mobile=n_m, n_bodies=nb, body=body,
                       centers=centers, M=M, w=w, nk=nk, t=t, prescribed=pres,
                       S_prescribed=S_pres)
    if lubrication:
        loc, blocks = lubrication_terms(system, x, n_m, t)
        loc, blocks, f_c = bnd.near_field(ctx, loc, blocks, np.zeros(na))
    else:
        loc, blocks, f_c = np.zeros((0, 22)), None, np.zeros(na)
    if route == "auto":
        route = "factor" if 3 * (k + 1) < na else (
            "mixed" if na >= MIXED_MIN_ROWS else "schur")
    info: dict = {"route": route}
    schur = _schur_route
    if route == "mixed":
        def schur(*args: object) -> tuple[np.ndarray, np.ndarray]:
            """The mixed-precision route, the float64 one if its refinement stalls."""
            out = _mixed_schur_route(*args)  # type: ignore[arg-type]
            if out is None:
                info.update(route="schur", fallback="mixed route did not converge")
                return _schur_route(*args)  # type: ignore[arg-type]
            info.update(out[2])
            return out[0], out[1]
    if na == 0:  # an empty cell: nothing to solve, the boundary's observables are its own
        q, f = np.zeros(k), np.zeros(0)
    elif route in ("schur", "mixed") and pres is not None:
        # the prescribed bodies' kinematic rows are known: eliminate them with the strain
        # rows, so the Schur complement is taken on the mobile spheres' rows only (~10 %
        # fewer flops at 300 spheres + 80 wall spheres)
        keep = sphere_rows(n, np.arange(n_m))[:, :3].ravel()
        rest = np.setdiff1d(np.arange(na), keep, assume_unique=True)
        perm = np.concatenate([keep, rest])
        inv = np.empty_like(perm)
        inv[perm] = np.arange(na)
        loc_p = np.where(loc >= 0, inv[np.maximum(loc, 0)], -1) if len(loc) else loc
        q, f_p = schur(M[np.ix_(perm, perm)], keep.size, P[perm], w[perm], F_ext,
                       loc_p, blocks, f_c[perm], bt)
        f = np.empty(na)
        f[perm] = f_p
    elif route in ("schur", "mixed"):
        q, f = schur(M, nk, P, w, F_ext, loc, blocks, f_c, bt)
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
        q = _body_solve(0.5 * (A + A.T), F_ext - P.T @ Yw, bt) if k else np.zeros(0)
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
    if bt is not None:
        # what the corrections exert on the fluid: their stresslets join the bodies', and
        # the boundary model passes all of it on to the walls (ctx.body_multipoles)
        bt_kin, bt_strain = bt.on_fluid(q)
        body_s[bt.bodies] += bt.stresslets(bt_strain)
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
        solve_info=info,
    )
    # the bodies' particle stress Σ_b [S_b − x_b F_b^P]_xy (stresslets with the force
    # dipole of a fiber's spheres, and the repulsion's), for the models' stress theorems
    ctx.f, ctx.q, ctx.P = f, q, P
    if bt is not None:
        ctx.body_multipoles = (bt.centers, bt_kin, bt_strain)
    ctx.stress_xy = float(body_s[:, 0, 1].sum()) + _repulsion_stress_xy(
        x[:n_m], body[:n_m], centers[:nb], repulsion)
    bnd.observe(ctx, state)
    return state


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


def solve(system: System, lubrication: bool = True, body_correction: str | None = None
          ) -> State:
    """Instantaneous rigid-body velocities of every fiber and free sphere.

    ``lubrication=True`` (default) adds the exact two-sphere near-field correction
    (R2B − R2B∞) to the far-field resistance; ``False`` is the far-field FTS model.
    ``body_correction`` overrides ``System.body_correction`` (:mod:`sd.bodies.body_correction`:
    ``"exact"``, ``"none"``, ``"no_intra"``, ``"nearest"``).
    """
    if not isinstance(system, System):
        raise ValueError(f"system must be an sd.System, got {type(system).__name__}")
    lubrication = as_bool("lubrication", lubrication)
    if body_correction is not None and body_correction != system.body_correction:
        from dataclasses import replace

        system = replace(system, body_correction=body_correction)
    return solve_configuration(system, system.body_centers(), system.body_angles(), lubrication)
