r"""Two-sphere resistance matrix assembled block by block from the tensor forms (no mirroring).

An independent builder of the 22 × 22 pair matrix [F1,F2,T1,T2,S1,S2] × [U1,U2,W1,W2,−E1,−E2]
(CONVENTIONS.md layout) from the 22 scalar functions (X^A_11, X^A_12, ..., Z^M_12 in the
Kim & Karrila normalisation): EVERY block is written from its own formula (Kim & Karrila
1991 ch. 11; Jeffrey & Onishi 1984; Jeffrey 1992), the upper ones (F←W = B̃, F←E = G̃,
T←E = H̃) included, with the unit vector d from sphere 1 to sphere 2 held fixed and the
2↔1 relabelling done on the functions (JO 1984: Y^B, X^G, Y^G change sign).  The
reciprocal theorem (R = Rᵀ) then relates two independently written sets of formulas, so a
check of it can fail.  NumPy only; never imports ``sd``.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["BASIS", "EPS", "FAMILIES", "SWAP", "independent_pair_matrix"]

_S2, _S6 = math.sqrt(2.0), math.sqrt(6.0)
#: the orthonormal basis b1..b5 of CONVENTIONS.md, written out again (not imported)
BASIS = np.zeros((5, 3, 3))
BASIS[0] = np.diag([1.0, -1.0, 0.0]) / _S2
BASIS[1] = np.diag([1.0, 1.0, -2.0]) / _S6
BASIS[2][0, 1] = BASIS[2][1, 0] = 1 / _S2
BASIS[3][0, 2] = BASIS[3][2, 0] = 1 / _S2
BASIS[4][1, 2] = BASIS[4][2, 1] = 1 / _S2
EPS = np.zeros((3, 3, 3))
for _i, _j, _k in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
    EPS[_i, _j, _k], EPS[_j, _i, _k] = 1.0, -1.0
I3 = np.eye(3)

#: function families in the 22-vector (rf.NAMES order: XA11, XA12, YA11, YA12, ...)
FAMILIES = ("XA", "YA", "YB", "XC", "YC", "XG", "YG", "YH", "XM", "YM", "ZM")
#: JO 1984: f_{3-α,3-β} = ± f_αβ for two equal spheres (d fixed); − for Y^B, X^G, Y^G
RELABEL_SIGN = {"YB": -1.0, "XG": -1.0, "YG": -1.0}


def _functions(f: np.ndarray) -> dict[str, np.ndarray]:
    """{family: 2 × 2 array of f_αβ} (α, β = 0, 1 for spheres 1, 2) from the 22 functions."""
    out = {}
    for q, fam in enumerate(FAMILIES):
        f11, f12 = f[2 * q], f[2 * q + 1]
        s = RELABEL_SIGN.get(fam, 1.0)
        out[fam] = np.array([[f11, f12], [s * f12, s * f11]])
    return out


def _tensors(d: np.ndarray, g: dict[str, float]) -> dict[str, np.ndarray]:
    """KK/JO tensors for one sphere pair (α, β) with functions g, unit vector d (1 → 2)."""
    dd = np.outer(d, d)
    ed = np.einsum("ijk,k->ij", EPS, d)  # ε_ijk d_k
    A = 6 * math.pi * (g["XA"] * dd + g["YA"] * (I3 - dd))
    B = 4 * math.pi * g["YB"] * ed  # T_i <- U_j
    C = 8 * math.pi * (g["XC"] * dd + g["YC"] * (I3 - dd))
    G = 4 * math.pi * (  # S_ij <- U_k
        g["XG"] * np.einsum("ij,k->ijk", dd - I3 / 3, d)
        + g["YG"] * (np.einsum("i,jk->ijk", d, I3) + np.einsum("j,ik->ijk", d, I3)
                     - 2 * np.einsum("i,j,k->ijk", d, d, d))
    )
    H = 8 * math.pi * g["YH"] * (  # S_ij <- Ω_k
        np.einsum("i,jk->ijk", d, ed) + np.einsum("j,ik->ijk", d, ed)
    )
    d0 = 1.5 * np.einsum("ij,kl->ijkl", dd - I3 / 3, dd - I3 / 3)
    d1 = 0.5 * (np.einsum("i,jl,k->ijkl", d, I3, d) + np.einsum("j,il,k->ijkl", d, I3, d)
                + np.einsum("i,jk,l->ijkl", d, I3, d) + np.einsum("j,ik,l->ijkl", d, I3, d)
                - 4 * np.einsum("i,j,k,l->ijkl", d, d, d, d))
    d2 = 0.5 * (np.einsum("ik,jl->ijkl", I3, I3) + np.einsum("jk,il->ijkl", I3, I3)
                - np.einsum("ij,kl->ijkl", I3, I3) + np.einsum("ij,kl->ijkl", dd, I3)
                + np.einsum("ij,kl->ijkl", I3, dd) - np.einsum("i,jl,k->ijkl", d, I3, d)
                - np.einsum("j,il,k->ijkl", d, I3, d) - np.einsum("i,jk,l->ijkl", d, I3, d)
                - np.einsum("j,ik,l->ijkl", d, I3, d) + np.einsum("i,j,k,l->ijkl", d, d, d, d))
    M = (20 * math.pi / 3) * (g["XM"] * d0 + g["YM"] * d1 + g["ZM"] * d2)
    return {"A": A, "B": B, "C": C, "G": G, "H": H, "M": M}


def _upper_tensors(d: np.ndarray, g: dict[str, float], flip: str | None = None
                   ) -> dict[str, np.ndarray]:
    """B̃, G̃, H̃ of the pair (α, β) written out, with g the functions of the pair (β, α).

    Reciprocal theorem (KK 1991 §7.2): B̃^αβ_ij = B^βα_ji, G̃^αβ_kij = G^βα_ijk,
    H̃^αβ_kij = H^βα_ijk.  Written out (not transposed arrays):
      B̃_ij  = −4π Y^B_βα ε_ijk d_k                                     F_i <- Ω_j
      G̃_kij = 4π [X^G_βα (d_i d_j − δ_ij/3) d_k
                  + Y^G_βα (d_i δ_jk + d_j δ_ik − 2 d_i d_j d_k)]         F_k <- E_ij
      H̃_kij = 8π Y^H_βα (d_i ε_jkl d_l + d_j ε_ikl d_l)                 T_k <- E_ij
    ``flip`` (test only) flips the sign of one of them: a mutation of this builder.
    """
    dd = np.outer(d, d)
    Bt = -4 * math.pi * g["YB"] * np.einsum("ijk,k->ij", EPS, d)
    Gt = 4 * math.pi * (
        g["XG"] * np.einsum("k,ij->kij", d, dd - I3 / 3)
        + g["YG"] * (np.einsum("i,jk->kij", d, I3) + np.einsum("j,ik->kij", d, I3)
                     - 2 * np.einsum("k,i,j->kij", d, d, d))
    )
    Ht = 8 * math.pi * g["YH"] * (np.einsum("i,jkl,l->kij", d, EPS, d)
                                  + np.einsum("j,ikl,l->kij", d, EPS, d))
    out = {"Bt": Bt, "Gt": Gt, "Ht": Ht}
    if flip is not None:
        out[flip] = -out[flip]
    return out


def independent_pair_matrix(r_vec: np.ndarray, f: np.ndarray, flip: str | None = None
                            ) -> np.ndarray:
    """22 × 22 pair matrix [F1,F2,T1,T2,S1,S2] × [U1,U2,W1,W2,−E1,−E2], every block from
    its own formula (no mirroring); f the 22 functions in rf.NAMES order."""
    d = np.asarray(r_vec, dtype=float) / np.linalg.norm(r_vec)
    fn = _functions(np.asarray(f, dtype=float))
    R = np.zeros((22, 22))
    for a in range(2):
        for b in range(2):
            lo = _tensors(d, {k: v[a, b] for k, v in fn.items()})
            up = _upper_tensors(d, {k: v[b, a] for k, v in fn.items()}, flip)
            F, U = slice(3 * a, 3 * a + 3), slice(3 * b, 3 * b + 3)
            T, W = slice(6 + 3 * a, 9 + 3 * a), slice(6 + 3 * b, 9 + 3 * b)
            S, E = slice(12 + 5 * a, 17 + 5 * a), slice(12 + 5 * b, 17 + 5 * b)
            R[F, U] = lo["A"]
            R[T, U] = lo["B"]
            R[T, W] = lo["C"]
            R[S, U] = np.einsum("mij,ijk->mk", BASIS, lo["G"])
            R[S, W] = np.einsum("mij,ijk->mk", BASIS, lo["H"])
            R[S, E] = np.einsum("mij,ijkl,nkl->mn", BASIS, lo["M"], BASIS)
            R[F, W] = up["Bt"]
            R[F, E] = np.einsum("kij,nij->kn", up["Gt"], BASIS)
            R[T, E] = np.einsum("kij,nij->kn", up["Ht"], BASIS)
    return R


#: the permutation of the 22 layout that swaps the sphere labels 1 ↔ 2
SWAP = np.r_[3:6, 0:3, 9:12, 6:9, 17:22, 12:17]


#: the permutation of the 22 layout that swaps the sphere labels 1 ↔ 2
SWAP = np.r_[3:6, 0:3, 9:12, 6:9, 17:22, 12:17]
