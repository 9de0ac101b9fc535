r"""Rigid-body constraints and the monolayer component set.

Sphere i of body b moves rigidly (no springs): U_i = U_b + Ω_b × d_i and
Ω_i = Ω_b with d_i = x_i − X_b.  Collecting the sphere kinematics as
``v = Σ q`` (q: body velocities), the force- and torque-balance of each body,
Σᵀ f = F_ext, with f = R (Σ q − v∞) − R_KE E∞ the forces the spheres exert on
the fluid, gives the body resistance problem

    (Σᵀ R_KK Σ) q = F_ext + Σᵀ R_KK v∞ + Σᵀ R_KE e∞.

Monolayer (all centres at z = 0): reflection z → −z decouples the even set
(Ux, Uy, Ωz, b1, b2, b3) from the odd set exactly, so only the even set is kept
(6 unknowns a sphere instead of 11) and each body has dof (Ux, Uy, Ωz).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sps

__all__ = [
    "MONOLAYER_E",
    "MONOLAYER_U",
    "MONOLAYER_W",
    "active_index",
    "component_index",
    "constraint_matrix",
]

#: In-plane (z-even) components kept by the monolayer solve.
MONOLAYER_U = (0, 1)  # Ux, Uy
MONOLAYER_W = (2,)  # Ωz
MONOLAYER_E = (0, 1, 2)  # b1, b2, b3


def component_index(n: int, monolayer: bool) -> tuple[np.ndarray, np.ndarray]:
    """Indices into the 11N grand vector: (kinematic U,Ω rows, strain E rows).

    Kinematic rows are ordered [U of all spheres | Ω of all spheres], each sphere's
    components contiguous, as in the full layout restricted to the active set.
    """
    if monolayer:
        uc, wc, ec = MONOLAYER_U, MONOLAYER_W, MONOLAYER_E
    else:
        uc, wc, ec = (0, 1, 2), (0, 1, 2), (0, 1, 2, 3, 4)
    i = np.arange(n)[:, None]
    iu = (3 * i + np.asarray(uc)).ravel()
    iw = (3 * n + 3 * i + np.asarray(wc)).ravel()
    ie = (6 * n + 5 * i + np.asarray(ec)).ravel()
    return np.concatenate([iu, iw]), ie


def active_index(n: int, monolayer: bool) -> np.ndarray:
    """All active rows in solver order: kinematic (U, Ω) then strain (E) indices."""
    return np.concatenate(component_index(n, monolayer))


def constraint_matrix(
    x: np.ndarray, body: np.ndarray, centers: np.ndarray, monolayer: bool
) -> sps.csr_matrix:
    """Σ (sparse CSR) mapping body velocities to sphere (U, Ω) in the active kinematic set.

    ``x`` sphere centres (N, 3), ``body`` owner index (N,), ``centers`` body
    centroids (n_b, 2 or 3).  Body dof per body: (Ux, Uy, Ωz) in a monolayer,
    (Ux, Uy, Uz, Ωx, Ωy, Ωz) otherwise; rows as in :func:`component_index`.
    """
    n = x.shape[0]
    nb = centers.shape[0]
    c3 = np.zeros((nb, 3))
    c3[:, : centers.shape[1]] = centers
    d = x - c3[body]
    i = np.arange(n)
    if monolayer:
        # U_i = U_b + Ω_b ẑ × d_i = (Ux − Ω d_y, Uy + Ω d_x);  Ωz_i = Ωz_b
        rows = np.concatenate([2 * i, 2 * i + 1, 2 * i, 2 * i + 1, 2 * n + i])
        cols = np.concatenate([3 * body, 3 * body + 1, 3 * body + 2, 3 * body + 2, 3 * body + 2])
        vals = np.concatenate([np.ones(n), np.ones(n), -d[:, 1], d[:, 0], np.ones(n)])
        return sps.csr_matrix((vals, (rows, cols)), shape=(3 * n, 3 * nb))
    rows_l, cols_l, vals_l = [], [], []
    for k in range(3):
        rows_l += [3 * i + k, 3 * n + 3 * i + k]
        cols_l += [6 * body + k, 6 * body + 3 + k]
        vals_l += [np.ones(n), np.ones(n)]
    # Ω × d: (Ω × d)_k = ε_klm Ω_l d_m
    for k in range(3):
        for l in range(3):
            m = 3 - k - l
            if k == l or m < 0 or m > 2:
                continue
            sign = 1.0 if (k, l, m) in ((0, 1, 2), (1, 2, 0), (2, 0, 1)) else -1.0
            rows_l.append(3 * i + k)
            cols_l.append(6 * body + 3 + l)
            vals_l.append(sign * d[:, m])
    return sps.csr_matrix(
        (np.concatenate(vals_l), (np.concatenate(rows_l), np.concatenate(cols_l))),
        shape=(6 * n, 6 * nb),
    )
