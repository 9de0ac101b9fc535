r"""A sphere between two parallel plane walls: published drag series (no ``sd`` import).

Faxén's method-of-reflections results for a sphere of radius a translating parallel to two
plane walls (gap H), as quoted by Happel & Brenner (1965), *Low Reynolds Number
Hydrodynamics*, §7-4, eq 7-4.28 and the quarter-plane formula beside it, with the drag
F = 6 pi mu a U K and lambda = a/l:

* midplane, l = H/2 (distance to either wall)::

      K = 1 / [1 - 1.004 λ + 0.418 λ³ + 0.21 λ⁴ - 0.169 λ⁵]

* quarter plane, l = H/4 (distance to the nearer wall; the farther one at 3 l)::

      K = 1 / [1 - 0.6526 λ + 0.1475 λ³ - 0.131 λ⁴ - 0.0644 λ⁵]

Provenance and status.  The coefficients are those of the project brief, attributed there
to Faxén (1923) via Happel & Brenner §7-4.  Neither Happel & Brenner nor Faxén's paper was
available to the search tool in this session (the two-wall paper is dated 1923 in the
brief and "Faxén 1924" in Bhattacharya, Bławzdziewicz & Wajnryb, arXiv cond-mat/0508309),
so the transcription of the higher-order coefficients (λ³ … λ⁵) is **unverified**.  The
first-order coefficients are confirmed independently: they are the exact two-wall
Stokeslet's reflected field at the source point (Oseen level), which ``sd.farfield.slab`` derives
from scratch as 1.004121 (midplane) and 0.652625 (quarter plane); Faxén gives 1.004 and
0.6526.  Superposing two single-wall (Lorentz 1907; Faxén) first-order terms instead gives
2 × 9/16 = 1.125 and (9/16)(1 + 1/3) = 0.75.

Normal (wall-perpendicular) motion between two walls: no verified published series or table
was found (Ganatos, Pfeffer & Weinbaum 1980, J. Fluid Mech. 99, Part 1 "Perpendicular
motion" p. 739, would be the source; its tables could not be consulted), so none is given
here.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

__all__ = [
    "FAXEN_MIDPLANE",
    "FAXEN_QUARTER",
    "faxen_midplane_parallel",
    "faxen_quarter_parallel",
    "superposition_first_order",
]

#: Coefficients (c1, c2, c3, c4, c5) of K = 1/(1 - c1 λ + c2 λ² + c3 λ³ + c4 λ⁴ + c5 λ⁵),
#: midplane, λ = a/l, l = H/2 (Faxén, via Happel & Brenner 1965 eq 7-4.28).
FAXEN_MIDPLANE = (1.004, 0.0, 0.418, 0.21, -0.169)
#: Same form, quarter plane, λ = a/l with l = H/4 the distance to the nearer wall.
FAXEN_QUARTER = (0.6526, 0.0, 0.1475, -0.131, -0.0644)


def _series(lam: ArrayLike, coeffs: tuple[float, ...]) -> np.ndarray:
    x = np.asarray(lam, float)
    if np.any(x < 0.0) or np.any(x >= 1.0):
        raise ValueError("two_walls: λ = a/l must lie in [0, 1)")
    c1, c2, c3, c4, c5 = coeffs
    return 1.0 / (1.0 - c1 * x + c2 * x**2 + c3 * x**3 + c4 * x**4 + c5 * x**5)


def faxen_midplane_parallel(lam: ArrayLike) -> np.ndarray:
    """Drag factor K = F/(6 pi mu a U), sphere midway between two walls, moving parallel.

    Parameters
    ----------
    lam : array_like
        λ = a/l with l = H/2, 0 <= λ < 1.
    """
    return _series(lam, FAXEN_MIDPLANE)


def faxen_quarter_parallel(lam: ArrayLike) -> np.ndarray:
    """Drag factor K, sphere at the quarter plane (l = H/4 from the nearer wall), moving parallel.

    Parameters
    ----------
    lam : array_like
        λ = a/l with l = H/4, 0 <= λ < 1.
    """
    return _series(lam, FAXEN_QUARTER)


def superposition_first_order(l_near: float, l_far: float, normal: bool = False) -> float:
    """First-order coefficient c (K ≈ 1/(1 - c a/l_near)) from superposing two single walls.

    c = (9/16)(1 + l_near/l_far) parallel, (9/8)(1 + l_near/l_far) normal (Lorentz 1907;
    Faxén 1921; Happel & Brenner §7-4): the value an image-superposition far field gives.
    """
    if l_near <= 0.0 or l_far <= 0.0:
        raise ValueError("two_walls: distances must be positive")
    base = 9.0 / 8.0 if normal else 9.0 / 16.0
    return base * (1.0 + l_near / l_far)
