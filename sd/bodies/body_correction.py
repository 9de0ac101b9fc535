r"""One-body correction: a rigid fiber as accurate as the exact isolated body.

SD's near field is a pairwise sum, R = M∞⁻¹ + Σ_pairs (R2B − R2B∞), exact for two spheres.
Inside one rigid chain of N ≥ 3 spheres the pair corrections over-count what the many-body
inversion of M∞ already supplies (measured against the 3-D BEM: −0.9 % … −3.2 % in the
period of free chains at s = 2.05, N = 3 … 8; the ``bem_sd_chains_table`` case).  The
correction adds to every fiber its exact isolated grand resistance minus SD's own,

    ΔR_b = R_exact(N, s) − Σᵀ R_SD,isolated(N, s) Σ              (11 × 11, body frame),

computed once per shape (N, s) and per near-field setting (cut-off, floor, lubrication on or
off) — R_exact by :func:`sd.bodies.exact_body.isolated_body_resistance` (an axisymmetric
boundary-integral solve), R_SD by SD's own far field and pair lubrication for the chain
alone, Σ the rigid-body map [U − u∞(X), Ω − Ω∞, −E∞] → sphere kinematics about the centroid
X — rotated to the body's angle θ each solve, T ΔR Tᵀ with T = diag(Q, Q, D(Q)), and added
to the body's resistance:

    ΔF_b = ΔR_b,kk (V_b − v_loc(X_b)) + ΔR_b,ke (−e_loc),   ΔS_b = ΔR_b,ek (…) + ΔR_b,ee (…),

relative to the flow the body would see without itself (the boundary model's
``undisturbed_flow``: the imposed shear, or the Couette flow between walls).  An isolated
fiber is then exact (to the exact body's accuracy, ~1e-9); fiber–fiber, fiber–wall and
many-body interactions keep SD's far field and pairwise lubrication between different
bodies.  For N = 2 SD is exact, so ΔR vanishes to the two-sphere functions' accuracy.

Options (``System(body_correction=...)``, ``sd.solve(..., body_correction=...)``, TOML
``[solver] body_correction``): ``"exact"`` (the correction above), ``"none"`` (plain pairwise
SD), ``"no_intra"`` (no lubrication between spheres of one body), ``"nearest"`` (within a
body, only adjacent spheres lubricated).  Their accuracy against the BEM is measured in the
``body_correction_bem`` case, which chose the default.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from sd.cache import cache_file, load_arrays, save_arrays, source_key
from sd.farfield.mobility import BASIS

__all__ = ["BODY_CORRECTIONS", "DEFAULT_BODY_CORRECTION", "BodyCorrection", "BodyTerms",
           "body_correction", "body_terms", "sd_isolated_resistance", "rotation_11",
           "keep_pairs", "MONO"]

#: The options of ``System.body_correction`` (module docstring).
BODY_CORRECTIONS = ("exact", "none", "no_intra", "nearest")
#: The default: the most accurate against the BEM (``body_correction_bem`` case).
DEFAULT_BODY_CORRECTION = "exact"
#: Body-level 11-vector [U(3), Ω(3), E(5)] rows of the monolayer set (U_x, U_y, Ω_z, e1..e3).
MONO = np.array([0, 1, 5, 6, 7, 8])


def keep_pairs(mode: str, pairs: np.ndarray, body: Callable[[], np.ndarray]
               ) -> np.ndarray | None:
    """Which lubricated pairs (npairs, 2) of spheres a mode keeps: None for all
    (``"exact"``, ``"none"``), else a boolean mask; ``body()`` gives the body labels (only
    called when needed)."""
    if mode in ("exact", "none") or len(pairs) == 0:
        return None
    labels = body()
    same = labels[pairs[:, 0]] == labels[pairs[:, 1]]
    if mode == "no_intra":
        return ~same
    if mode == "nearest":  # spheres of one body are stored in chain order
        return ~same | (np.abs(pairs[:, 0] - pairs[:, 1]) == 1)
    raise ValueError(f"body_correction must be one of {BODY_CORRECTIONS}, got {mode!r}")


def _rigid_map(d: np.ndarray) -> np.ndarray:
    """Σ (11 n × 11): body [u, ω, e] → the spheres' [U − u∞(x_i), Ω − Ω∞, −E∞] in the grand
    layout [U of all | Ω of all | E of all], d (n, 3) the offsets from the centroid:
    U_i = u + ω × d_i + e·d_i, Ω_i = ω, E_i = e."""
    n = d.shape[0]
    S = np.zeros((11 * n, 11))
    for i in range(n):
        S[3 * i : 3 * i + 3, 0:3] = np.eye(3)
        x, y, z = d[i]
        S[3 * i : 3 * i + 3, 3:6] = np.array([[0.0, z, -y], [-z, 0.0, x], [y, -x, 0.0]])
        S[3 * i : 3 * i + 3, 6:11] = np.einsum("mab,b->am", BASIS, d[i])
        S[3 * n + 3 * i : 3 * n + 3 * i + 3, 3:6] = np.eye(3)
        S[6 * n + 5 * i : 6 * n + 5 * i + 5, 6:11] = np.eye(5)
    return S


def sd_isolated_resistance(n_spheres: int, spacing: float, lubrication: bool, cutoff: float,
                           floor: float, mode: str = "exact") -> np.ndarray:
    """SD's grand resistance of the chain alone (11 × 11, body frame, about its centroid):
    Σᵀ (M∞⁻¹ + L) Σ with the unbounded far field and the pair lubrication of ``mode``."""
    from sd.dynamics.assembly import add_pair_blocks
    from sd.farfield.mobility import grand_mobility
    from sd.nearfield.lubrication import global_indices, lubrication_pairs

    k = np.arange(n_spheres) - 0.5 * (n_spheres - 1)
    x = np.zeros((n_spheres, 3))
    x[:, 0] = k * spacing
    R = np.linalg.inv(grand_mobility(x))
    R = 0.5 * (R + R.T)
    if lubrication and n_spheres > 1:
        pairs, blocks = lubrication_pairs(x, cutoff=cutoff, min_gap=floor)
        keep = keep_pairs(mode, pairs, lambda: np.zeros(n_spheres, dtype=np.int64))
        if keep is not None:
            pairs, blocks = pairs[keep], blocks[keep]
        add_pair_blocks(R, global_indices(pairs, n_spheres), blocks)
    S = _rigid_map(x)
    out = S.T @ R @ S
    return 0.5 * (out + out.T)


@dataclass(frozen=True)
class BodyCorrection:
    """ΔR = R_exact − R_SD of one body shape (body frame, 11 × 11), with both parts."""

    n_spheres: int
    spacing: float
    delta: np.ndarray
    R_exact: np.ndarray
    R_sd: np.ndarray
    exact_error: float  #: the exact body's error estimate (max |ΔR_exact| over entries)


def _cache(n: int, s: float, lubrication: bool, cutoff: float, floor: float) -> Path | None:
    from sd.bodies import axisymmetric_bie, exact_body
    from sd.farfield import mobility
    from sd.nearfield import lubrication as lub
    from sd.nearfield import resistance_functions

    key = source_key(Path(__file__), exact_body, axisymmetric_bie, mobility, lub,
                     resistance_functions, inputs={"N": n, "s": s, "lub": lubrication,
                                                   "cutoff": cutoff, "floor": floor})
    return cache_file(f"body_correction_N{n}", key)


@lru_cache(maxsize=64)
def body_correction(n_spheres: int, spacing: float, lubrication: bool = True,
                    cutoff: float = 4.5, floor: float = 1e-6) -> BodyCorrection:
    """ΔR of a chain of ``n_spheres`` at centre spacing ``spacing`` for SD with these
    near-field settings (module docstring); cached in memory and on disk (source-keyed)."""
    from sd.bodies.exact_body import isolated_body_resistance

    n, s = int(n_spheres), float(spacing)
    path = _cache(n, s, bool(lubrication), float(cutoff), float(floor))
    got = load_arrays(path, ("delta", "R_exact", "R_sd", "err"))
    if got is not None:
        return BodyCorrection(n, s, got["delta"], got["R_exact"], got["R_sd"],
                              float(got["err"]))
    ex = isolated_body_resistance(n, s)
    R_sd = sd_isolated_resistance(n, s, bool(lubrication), float(cutoff), float(floor))
    delta = ex.R - R_sd
    delta = 0.5 * (delta + delta.T)
    err = float(np.max(ex.error))
    save_arrays(path, delta=delta, R_exact=ex.R, R_sd=R_sd, err=np.asarray(err))
    return BodyCorrection(n, s, delta, ex.R, R_sd, err)


def rotation_11(theta: float) -> np.ndarray:
    """T (11 × 11) = diag(Q, Q, D(Q)) of the rotation by θ about z: a body-frame generalised
    vector [U, Ω, E] becomes T·v in the lab, and a resistance T R Tᵀ
    (D_mn = BASIS_m : Q BASIS_n Qᵀ)."""
    c, s = math.cos(theta), math.sin(theta)
    Q = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    T = np.zeros((11, 11))
    T[0:3, 0:3] = Q
    T[3:6, 3:6] = Q
    T[6:, 6:] = np.einsum("mab,ac,ncd,bd->mn", BASIS, Q, BASIS, Q)
    return T


@dataclass
class BodyTerms:
    """The corrections of one solve, in the solver's body layout: for each corrected body,
    its index, its kinematic columns in q, its lab-frame ΔR on the active body components
    (kinematic then strain) and the undisturbed flow's generalised velocity w there."""

    bodies: np.ndarray  #: (m,) body indices
    delta: np.ndarray  #: (m, a, a) lab-frame ΔR, a = 6 (monolayer) or 11
    w: np.ndarray  #: (m, a) −[u_loc(X_b), Ω_loc, e_loc] in the same components
    nk: int  #: kinematic components per body (3 monolayer, 6 full)
    centers: np.ndarray  #: (m, 3) the corrected bodies' centroids

    def matrix_and_rhs(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """(ΔK (k, k), Δb (k,)): the body balance gains ΔK q + Δb."""
        nk = self.nk
        dK = np.zeros((k, k))
        db = np.zeros(k)
        for j, b in enumerate(self.bodies):
            c = slice(nk * b, nk * b + nk)
            D, w = self.delta[j], self.w[j]
            dK[c, c] += D[:nk, :nk]
            db[c] += D[:nk, :nk] @ w[:nk] + D[:nk, nk:] @ w[nk:]
        return dK, db

    def on_fluid(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """What the corrections exert on the fluid at body velocities ``q``: (kinematic rows
        (m, nk): force and torque, strain rows (m, a − nk): the stresslet in BASIS)."""
        nk = self.nk
        kin = np.zeros((len(self.bodies), nk))
        strain = np.zeros((len(self.bodies), self.delta.shape[1] - nk))
        for j, b in enumerate(self.bodies):
            D, w = self.delta[j], self.w[j]
            v = np.concatenate([q[nk * b : nk * b + nk] + w[:nk], w[nk:]])
            f = D @ v
            kin[j], strain[j] = f[:nk], f[nk:]
        return kin, strain

    @staticmethod
    def stresslets(strain: np.ndarray) -> np.ndarray:
        """The correction's particle stresslets (m, 3, 3) (Batchelor's sign: minus the one
        exerted on the fluid) from the strain rows of :meth:`on_fluid`."""
        comps = np.arange(strain.shape[1])  # the active BASIS components, in order
        return -np.einsum("km,mij->kij", strain, BASIS[comps])


def body_terms(system: object, x: np.ndarray, centers: np.ndarray, body: np.ndarray,
               lubrication: bool) -> BodyTerms | None:
    """The one-body corrections of ``system``'s fibers (``System.body_correction ==
    "exact"``) at sphere centres ``x`` (mobile first), body ``centers`` and labels ``body``;
    None when nothing is corrected."""
    if system.body_correction != "exact":
        return None
    fibers = [(b, f) for b, f in enumerate(system.fibers) if f.n_spheres >= 2]
    if not fibers:
        return None
    mono = system.monolayer
    comps = MONO if mono else np.arange(11)
    nk = 3 if mono else 6
    X = np.zeros((len(fibers), 3))
    X[:, :2] = np.asarray(centers, dtype=float)[[b for b, _ in fibers], :2]
    full = system.boundary.undisturbed_flow(X)
    m = len(fibers)
    flow = np.concatenate([full[: 3 * m].reshape(m, 3), full[3 * m : 6 * m].reshape(m, 3),
                           full[6 * m :].reshape(m, 5)], axis=1)  # (m, 11) per body
    deltas = np.zeros((m, comps.size, comps.size))
    for j, (b, f) in enumerate(fibers):
        idx = np.flatnonzero(body == b)
        e = x[idx[-1], :2] - x[idx[0], :2]
        theta = math.atan2(e[1], e[0])
        bc = body_correction(f.n_spheres, f.spacing, bool(lubrication),
                             system.lubrication_cutoff, system.lubrication_floor)
        T = rotation_11(theta)
        deltas[j] = (T @ bc.delta @ T.T)[np.ix_(comps, comps)]
    w = -flow[:, comps]
    return BodyTerms(np.array([b for b, _ in fibers]), deltas, w, nk, X)
