r"""Green's functions of Stokes flow: the free-space Stokeslet and Blake's wall tensor.

Normalisation (Pozrikidis 1992, §2.2): the velocity at **x** due to a point force **F**
at **y** in a fluid of viscosity μ is :math:`u_i = G_{ij}(\mathbf x, \mathbf y) F_j / (8\pi\mu)`.

Free space (the Stokeslet, Oseen tensor), :math:`\hat{\mathbf x} = \mathbf x - \mathbf y`,
:math:`r = |\hat{\mathbf x}|`:

.. math::  S_{ij}(\hat{\mathbf x}) = \frac{\delta_{ij}}{r} + \frac{\hat x_i \hat x_j}{r^3}.

Above a no-slip plane (Blake 1971, J. Fluid Mech. 70, 303; Pozrikidis 1992 eq 2.5.8 with
our wall normal **e**_y instead of **e**_z): with h = y_y > 0 the height of the point
force, :math:`\mathbf y^* = \mathbf y - 2h\,\mathbf e_y` its mirror image,
:math:`\mathbf X = \mathbf x - \mathbf y^*`, R = |**X**|, index e = y (the normal),
:math:`M = \operatorname{diag}(1, -1, 1)`,

.. math::  G_{ij} = S_{ij}(\hat{\mathbf x}) - S_{ij}(\mathbf X)
           + 2h\, M_{jk}\, \frac{\partial}{\partial X_k}
             \Big[ \frac{h X_i}{R^3} - \frac{\delta_{ie}}{R} - \frac{X_i X_e}{R^3} \Big],

i.e. the Stokeslet, an opposite image Stokeslet, an image Stokes doublet and an image
source dipole.  G vanishes for **x** on the wall, is divergence-free in **x**, and obeys
the reciprocity :math:`G_{ij}(\mathbf x, \mathbf y) = G_{ji}(\mathbf y, \mathbf x)`
(checked in ``tests/test_bem.py``).
"""

from __future__ import annotations

import numba as nb
import numpy as np

#: index of the wall-normal coordinate (CONVENTIONS.md: the wall is y = 0)
NORMAL = 1


@nb.njit(cache=True, inline="always")
def stokeslet_into(dx: float, dy: float, dz: float, out: np.ndarray, sign: float) -> None:
    """Add ``sign`` × S(d) to the 3×3 array ``out``."""
    r2 = dx * dx + dy * dy + dz * dz
    ri = 1.0 / np.sqrt(r2)
    r3 = ri * ri * ri * sign
    ri *= sign
    d = (dx, dy, dz)
    for i in range(3):
        for j in range(3):
            out[i, j] += d[i] * d[j] * r3
        out[i, i] += ri


@nb.njit(cache=True)
def green_into(x: np.ndarray, y: np.ndarray, wall: bool, out: np.ndarray) -> None:
    """Set ``out`` (3×3) to G(x, y): the Stokeslet, or Blake's tensor when ``wall``."""
    for i in range(3):
        for j in range(3):
            out[i, j] = 0.0
    stokeslet_into(x[0] - y[0], x[1] - y[1], x[2] - y[2], out, 1.0)
    if not wall:
        return
    h = y[1]
    X0 = x[0] - y[0]
    X1 = x[1] + y[1]
    X2 = x[2] - y[2]
    stokeslet_into(X0, X1, X2, out, -1.0)
    X = (X0, X1, X2)
    R2 = X0 * X0 + X1 * X1 + X2 * X2
    Ri = 1.0 / np.sqrt(R2)
    R3 = Ri * Ri * Ri
    R5 = R3 * Ri * Ri
    Xe = X1
    for i in range(3):
        die = 1.0 if i == 1 else 0.0
        for k in range(3):
            dik = 1.0 if i == k else 0.0
            dek = 1.0 if k == 1 else 0.0
            dP = (h * (dik * R3 - 3.0 * X[i] * X[k] * R5)
                  + die * X[k] * R3
                  - (dik * Xe + X[i] * dek) * R3
                  + 3.0 * X[i] * Xe * X[k] * R5)
            mk = -1.0 if k == 1 else 1.0
            # M_jk is diagonal: only j = k contributes
            out[i, k] += 2.0 * h * mk * dP


def green(x: np.ndarray, y: np.ndarray, wall: bool = False) -> np.ndarray:
    """G(x, y) as a 3×3 array (velocity at ``x`` per 8πμ per unit force at ``y``)."""
    out = np.zeros((3, 3))
    green_into(np.asarray(x, float), np.asarray(y, float), bool(wall), out)
    return out
