r"""Rotne–Prager–Blake far-field FTS mobility of spheres next to no-slip plane walls.

The wall correction ΔM to the unbounded grand mobility M∞ (sd/farfield/mobility.py) for spheres of
radius a = 1 in fluid of viscosity 1 bounded by a no-slip plane (Swan & Brady 2007, Phys.
Fluids 19, 113306), and the two-wall superposition M∞ + ΔM_lower + ΔM_upper of Swan & Brady
2010 (Phys. Fluids 22, 103301).  Geometry (CONVENTIONS.md): the wall normal is **y**; a wall
is a plane y = y_w, with the fluid at y > y_w (``side=+1``, a lower wall) or y < y_w
(``side=-1``, an upper wall).

Image system.  For a wall y = 0 and a point force F on the fluid at y (height h = y₁ > 0)
the velocity at x is u = G·F with Blake's (1971) tensor, r = x − y, R = x − P y,
P = diag(1, −1, 1):

    8π G_ij = J_ij(r) − J_ij(R) + 2h P_jk ∂/∂R_k [ h R_i/|R|³ − J_i1(R) ],
    J_ij(r) = δ_ij/|r| + r_i r_j/|r|³

(Stokeslet, image Stokeslet, and the Stokes- and source-doublet terms of the image).

Far-field blocks.  Exactly as M∞ is built, the source sphere β acts through Faxén
operators on the source point y and the receiver sphere α through Faxén laws on x:

    F_j: (1 + ∇_y²/6) G_ij,   T_l: ½ ε_lpj ∂_{y_p} G_ij,   S_m: (1 + ∇_y²/10) (b_m)_jk ∂_{y_k} G_ij
    U = (1 + ∇_x²/6) u,   Ω = ½ ∇_x × u,   E_m = (1 + ∇_x²/10) b_m : ∇_x u,

(b1..b5 the orthonormal strain basis).  The J(r) part gives M∞'s pair block; the rest is
the wall correction ΔM_αβ, for α = β too (the sphere and its own image, regular there), so

    M_RPB = M∞ + ΔM,    ΔM_αβ = L_α L_β [G − J(r)/8π] |_{x = x_α, y = x_β}.

Reciprocity G_ij(x, y) = G_ji(y, x) gives ΔM_βα = ΔM_αβᵀ, so M_RPB is symmetric (the
assembly evaluates each unordered pair once and transposes); it is positive definite for
non-overlapping spheres at heights ≥ a (Swan & Brady 2007; observed smallest eigenvalue
× 6π ≈ 0.085–0.14 with spheres touching the wall and each other).

Closed forms.  ΔM_αβ depends on R = x_α − P x_β and h = y_β.  In the frame rotated about
the wall normal so that R lies in the x–y plane (R = |R|(e₀, e₁, 0)), each of the 61 nonzero
entries is a polynomial Σ_f s^f p_f(e₀, e₁, t) in

    e = R/|R|,   t = h/|R|,   s = a/|R|        (f = 1 … 7),

with rational coefficients; z-reflection symmetry of that frame makes the even set
(U_x, U_y, Ω_z, b1, b2, b3) and the odd set decouple, as in the monolayer.  The lab-frame
block is Tᵀ ΔM' T with T = diag(Q, Q, Q₅), Q the rotation about y taking R into the x–y
plane and Q₅ its action on b1..b5 (skipped when R_z = 0, the monolayer case, where the
planar forms hold for either sign of e₀).  Self terms: e = (0, 1, 0), t = ½, s = 1/(2h),
which reproduce the published single-sphere forms (ξ = a/h, n the normal into the fluid):

    6π M_UF:  1 − 9/16 ξ + 1/8 ξ³ − 1/16 ξ⁵ (∥),   1 − 9/8 ξ + 1/2 ξ³ − 1/8 ξ⁵ (⊥),
    8π M_ΩT:  1 − 5/16 ξ³ (∥),   1 − 1/8 ξ³ (⊥),
    6π M_{Ω_i F_j} = −(3/32) ξ⁴ ε_nij   (a force along the wall turns the sphere in the
                                          rolling sense).

The polynomials were obtained by exact symbolic differentiation of the image system
(sympy polynomial algebra in reference/blake.py, which prints them with
``python -m reference.blake``); the text between the GENERATED markers is that output,
verbatim (a test checks it).  They are checked against an independent derivative-free
evaluation (Faxén laws as surface moments of G over both spheres, quadrature) and against
published single-sphere results (tests/test_blake.py).

Swan & Brady's printed formulas were not used.  Their single-sphere terms, as transcribed
in a public code (stochasticHydroTools/RigidMultiblobsWall, selfMobilitySwanBradyWithStresslet
.py), compare as follows (tests/test_blake.py asserts each finding): UF, ΩT and ΩF agree
exactly; EF and ET are both the negative of ours (one overall sign of the E rows/S columns,
a similarity that changes no eigenvalue: a convention difference or a shared slip; in this
code's conventions the exact shear data of Goldman, Cox & Brenner 1967 fix our sign); ES
agrees in its m = ±1, ±2 modes about the normal but not in the axisymmetric m = 0 mode,
which matches only with the nnnn coefficient doubled, −(3/40)(20ξ³ − 24ξ⁵ + 9ξ⁷) instead of
the printed −(3/80)(…).  Whether that is a misprint of the paper or of the transcription
cannot be told from here; the derivation is checked independently of both.

Two walls.  The superposition M∞ + ΔM_lower + ΔM_upper is symmetric, and positive definite
for one sphere anywhere in the channel, but it is *not* positive definite in general: it
equals G_lower + G_upper − J, and for lateral separations ρ ≫ H both wall tensors decay
(ρ⁻³) while −J/8π does not, a long-range coupling of the wrong sign.  Rows of spheres near
a wall lose SPD (a chain of 10 touching spheres on the lower wall: smallest eigenvalue
× 6π ≈ −0.78 at H = 10, −0.11 at H = 40; one wall alone +0.12).

Upper walls use the reflection y → 2y_w − y: ΔM(x) = D ΔM⁺(x′) D with D the parity of each
component (vectors (+, −, +), pseudovectors (−, +, −), b1..b5 (+, +, −, +, −)).

Layout as in ``sd.farfield.mobility.grand_mobility``: generalised force [F (3N) | T (3N) | S (5N)],
velocity [U − u∞ | Ω − Ω∞ | −E∞]; ``components`` selects rows and columns (e.g.
``sd.bodies.rigid.active_index(n, True)`` for the monolayer).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numba
import numpy as np

from sd.dynamics.assembly import position_map
from sd.farfield.mobility import BASIS, grand_mobility

__all__ = ["SIGNS", "blake_mobility", "wall_block", "wall_correction"]

_S2, _S6 = math.sqrt(2.0), math.sqrt(6.0)
_NORM = np.array([_S2, _S6, _S2, _S2, _S2])
#: 1/(8π) and the strain-basis normalisation of the generated (integer-basis) entries
_SCALE = np.outer(np.r_[np.ones(6), 1 / _NORM], np.r_[np.ones(6), 1 / _NORM]) / (8 * math.pi)
#: parity of the 11 components (U | Ω | b1..b5) under the reflection y → −y
SIGNS = np.array([1, -1, 1, -1, 1, -1, 1, 1, -1, 1, -1], dtype=float)


@numba.njit(cache=True)
def _frame_block(e0: float, e1: float, t: float, s: float, out: np.ndarray) -> None:
    """Raw planar-frame wall block (integer strain basis, without 1/8π) into out (11, 11)."""
    s1 = s
    s2 = s * s
    s3 = s2 * s
    s4 = s2 * s2
    s5 = s4 * s
    s6 = s4 * s2
    s7 = s6 * s
    for i in range(11):
        for j in range(11):
            out[i, j] = 0.0
    # BEGIN GENERATED (python -m reference.blake)
    out[0, 0] = (  # UF
        s1*(-2 - 4*t**2 + 4*e1*t + e1**2 + 6*e1**2*t**2 - 6*e1**3*t)
        + s3*(4/3 - 10*e1**2 + 10*e1**4)
        + s5*(-8/3 + 70/3*e1**2 - 70/3*e1**4)
    )
    out[0, 1] = (  # UF
        s1*(2*e0*t - e0*e1 + 6*e0*e1*t**2 - 6*e0*e1**2*t)
        + s3*(-2*e0*e1 + 10*e0*e1**3)
        + s5*(10*e0*e1 - 70/3*e0*e1**3)
    )
    out[0, 5] = s2*(4*t - 5*e1 - 6*e1**2*t + 6*e1**3) + s4*(8*e1 - 10*e1**3)  # UT
    out[0, 6] = (  # US
        s2*(-3*e0 - 18*e0*t**2 + 18*e0*e1*t + 6*e0*e1**2 + 60*e0*e1**2*t**2 - 60*e0*e1**3*t)
        + s4*(24/5*e0 - 28*e0*e1*t - 58*e0*e1**2 + 56*e0*e1**3*t + 84*e0*e1**4)
        + s6*(-14*e0 + 182*e0*e1**2 - 252*e0*e1**4)
    )
    out[0, 7] = (  # US
        s2*(-3*e0 - 18*e0*t**2 + 18*e0*e1*t)
        + s4*(24/5*e0 - 12*e0*e1*t - 18*e0*e1**2)
        + s6*(-6*e0 + 42*e0*e1**2)
    )
    out[0, 8] = (  # US
        s2*(6*e1 + 48*e1*t**2 - 48*e1**2*t - 6*e1**3 - 60*e1**3*t**2 + 60*e1**4*t)
        + s4*(-32/5*t - 112/5*e1 + 56*e1**2*t + 100*e1**3 - 56*e1**4*t - 84*e1**5)
        + s6*(72*e1 - 308*e1**3 + 252*e1**5)
    )
    out[1, 0] = (  # UF
        s1*(2*e0*t - e0*e1 - 6*e0*e1*t**2 + 6*e0*e1**2*t)
        + s3*(2*e0*e1 - 10*e0*e1**3)
        + s5*(-10*e0*e1 + 70/3*e0*e1**3)
    )
    out[1, 1] = (  # UF
        s1*(-1 - 2*t**2 + 2*e1*t - e1**2 + 6*e1**2*t**2 - 6*e1**3*t)
        + s3*(-2/3 - 4*e1**2 + 10*e1**4)
        + s5*(-2 + 20*e1**2 - 70/3*e1**4)
    )
    out[1, 5] = s2*(-e0 + 6*e0*e1*t - 6*e0*e1**2) + s4*(-2*e0 + 10*e0*e1**2)  # UT
    out[1, 6] = (  # US
        s2*(6*t - 3*e1 - 42*e1*t**2 + 30*e1**2*t + 6*e1**3 + 60*e1**3*t**2 - 60*e1**4*t)
        + s4*(28/5*t + 56/5*e1 - 52*e1**2*t - 82*e1**3 + 56*e1**4*t + 84*e1**5)
        + s6*(-66*e1 + 294*e1**3 - 252*e1**5)
    )
    out[1, 7] = (  # US
        s2*(6*t - 3*e1 - 18*e1*t**2 + 18*e1**2*t)
        + s4*(12/5*t + 24/5*e1 - 12*e1**2*t - 18*e1**3)
        + s6*(-18*e1 + 42*e1**3)
    )
    out[1, 8] = (  # US
        s2*(-12*e0*t**2 + 6*e0*e1**2 + 60*e0*e1**2*t**2 - 60*e0*e1**3*t)
        + s4*(4/5*e0 - 24*e0*e1*t - 40*e0*e1**2 + 56*e0*e1**3*t + 84*e0*e1**4)
        + s6*(-12*e0 + 168*e0*e1**2 - 252*e0*e1**4)
    )
    out[2, 2] = s1*(-1 + 2*t**2 - 2*e1*t) + s3*(-2/3 + 2*e1**2) + s5*(2/3 - 10/3*e1**2)  # UF
    out[2, 3] = s2*(2*t - e1) + s4*(2*e1)  # UT
    out[2, 4] = s2*(e0)  # UT
    out[2, 9] = (  # US
        s2*(12*e0*t**2 - 12*e0*e1*t)
        + s4*(-16/5*e0 + 8*e0*e1*t + 12*e0*e1**2)
        + s6*(4*e0 - 28*e0*e1**2)
    )
    out[2, 10] = (  # US
        s2*(-12*e1*t**2 + 12*e1**2*t)
        + s4*(8/5*t + 28/5*e1 - 8*e1**2*t - 12*e1**3)
        + s6*(-12*e1 + 28*e1**3)
    )
    out[3, 2] = s2*(-2*t + e1) + s4*(2*e1)  # WF
    out[3, 3] = s3*(-1 - 3/2*e1**2)  # WT
    out[3, 4] = s3*(-3/2*e0*e1)  # WT
    out[3, 9] = s3*(-12*e0*t + 3*e0*e1) + s5*(12*e0*e1)  # WS
    out[3, 10] = s3*(12*e1*t - 3*e1**2) + s5*(12/5 - 12*e1**2)  # WS
    out[4, 2] = s2*(-e0)  # WF
    out[4, 3] = s3*(3/2*e0*e1)  # WT
    out[4, 4] = s3*(1/2 - 3/2*e1**2)  # WT
    out[4, 9] = s3*(-3 + 3*e1**2)  # WS
    out[4, 10] = s3*(3*e0*e1)  # WS
    out[5, 0] = s2*(-4*t - e1 + 6*e1**2*t) + s4*(8*e1 - 10*e1**3)  # WF
    out[5, 1] = s2*(e0 + 6*e0*e1*t) + s4*(2*e0 - 10*e0*e1**2)  # WF
    out[5, 5] = s3*(7/2 - 6*e1**2)  # WT
    out[5, 6] = s3*(-18*e0*t - 6*e0*e1 + 60*e0*e1**2*t) + s5*(42*e0*e1 - 84*e0*e1**3)  # WS
    out[5, 7] = s3*(-18*e0*t) + s5*(18*e0*e1)  # WS
    out[5, 8] = s3*(-3 + 48*e1*t + 6*e1**2 - 60*e1**3*t) + s5*(48/5 - 84*e1**2 + 84*e1**4)  # WS
    out[6, 0] = (  # EF
        s2*(3*e0 + 18*e0*t**2 - 18*e0*e1*t - 6*e0*e1**2 - 60*e0*e1**2*t**2 + 60*e0*e1**3*t)
        + s4*(-24/5*e0 - 28*e0*e1*t + 86*e0*e1**2 + 56*e0*e1**3*t - 140*e0*e1**4)
        + s6*(14*e0 - 182*e0*e1**2 + 252*e0*e1**4)
    )
    out[6, 1] = (  # EF
        s2*(-6*t + 3*e1 - 42*e1*t**2 + 54*e1**2*t - 6*e1**3 + 60*e1**3*t**2 - 60*e1**4*t)
        + s4*(-28/5*t + 84/5*e1 + 52*e1**2*t - 134*e1**3 - 56*e1**4*t + 140*e1**5)
        + s6*(-66*e1 + 294*e1**3 - 252*e1**5)
    )
    out[6, 5] = (  # ET
        s3*(-18*e0*t + 24*e0*e1 + 60*e0*e1**2*t - 60*e0*e1**3)
        + s5*(-42*e0*e1 + 84*e0*e1**3)
    )
    out[6, 6] = (  # ES
        s3*(9 + 114*t**2 - 114*e1*t - 60*e1**2 - 840*e1**2*t**2 + 840*e1**3*t + 60*e1**4
            + 840*e1**4*t**2 - 840*e1**5*t)
        + s5*(-114/5 + 618*e1**2 - 2016*e1**4 + 1512*e1**6)
        + s7*(90 - 8694/5*e1**2 + 24192/5*e1**4 - 16632/5*e1**6)
    )
    out[6, 7] = (  # ES
        s3*(9 + 90*t**2 - 90*e1*t - 18*e1**2 - 180*e1**2*t**2 + 180*e1**3*t)
        + s5*(-18 + 198*e1**2 - 252*e1**4)
        + s7*(162/5 - 378*e1**2 + 2268/5*e1**4)
    )
    out[6, 8] = (  # ES
        s3*(-30*e0*e1 - 420*e0*e1*t**2 + 420*e0*e1**2*t + 60*e0*e1**3 + 840*e0*e1**3*t**2
            - 840*e0*e1**4*t)
        + s5*(168*e0*e1 - 1260*e0*e1**3 + 1512*e0*e1**5)
        + s7*(-2772/5*e0*e1 + 15876/5*e0*e1**3 - 16632/5*e0*e1**5)
    )
    out[7, 0] = (  # EF
        s2*(3*e0 + 18*e0*t**2 - 18*e0*e1*t)
        + s4*(-24/5*e0 - 12*e0*e1*t + 30*e0*e1**2)
        + s6*(6*e0 - 42*e0*e1**2)
    )
    out[7, 1] = (  # EF
        s2*(-6*t + 3*e1 - 18*e1*t**2 + 18*e1**2*t)
        + s4*(-12/5*t + 36/5*e1 + 12*e1**2*t - 30*e1**3)
        + s6*(-18*e1 + 42*e1**3)
    )
    out[7, 5] = s3*(-18*e0*t + 18*e0*e1) + s5*(-18*e0*e1)  # ET
    out[7, 6] = (  # ES
        s3*(9 + 90*t**2 - 90*e1*t - 18*e1**2 - 180*e1**2*t**2 + 180*e1**3*t)
        + s5*(-18 + 198*e1**2 - 252*e1**4)
        + s7*(162/5 - 378*e1**2 + 2268/5*e1**4)
    )
    out[7, 7] = (  # ES
        s3*(9 + 162*t**2 - 162*e1*t)
        + s5*(-162/5 + 162*e1**2)
        + s7*(162/5 - 1134/5*e1**2)
    )
    out[7, 8] = (  # ES
        s3*(-18*e0*e1 - 180*e0*e1*t**2 + 180*e0*e1**2*t)
        + s5*(72*e0*e1 - 252*e0*e1**3)
        + s7*(-756/5*e0*e1 + 2268/5*e0*e1**3)
    )
    out[8, 0] = (  # EF
        s2*(6*e1 + 48*e1*t**2 - 48*e1**2*t - 6*e1**3 - 60*e1**3*t**2 + 60*e1**4*t)
        + s4*(32/5*t - 144/5*e1 - 56*e1**2*t + 156*e1**3 + 56*e1**4*t - 140*e1**5)
        + s6*(72*e1 - 308*e1**3 + 252*e1**5)
    )
    out[8, 1] = (  # EF
        s2*(12*e0*t**2 - 24*e0*e1*t + 6*e0*e1**2 - 60*e0*e1**2*t**2 + 60*e0*e1**3*t)
        + s4*(-4/5*e0 - 24*e0*e1*t + 64*e0*e1**2 + 56*e0*e1**3*t - 140*e0*e1**4)
        + s6*(12*e0 - 168*e0*e1**2 + 252*e0*e1**4)
    )
    out[8, 5] = (  # ET
        s3*(-3 - 48*e1*t + 54*e1**2 + 60*e1**3*t - 60*e1**4)
        + s5*(48/5 - 84*e1**2 + 84*e1**4)
    )
    out[8, 6] = (  # ES
        s3*(30*e0*e1 + 420*e0*e1*t**2 - 420*e0*e1**2*t - 60*e0*e1**3 - 840*e0*e1**3*t**2
            + 840*e0*e1**4*t)
        + s5*(-168*e0*e1 + 1260*e0*e1**3 - 1512*e0*e1**5)
        + s7*(2772/5*e0*e1 - 15876/5*e0*e1**3 + 16632/5*e0*e1**5)
    )
    out[8, 7] = (  # ES
        s3*(18*e0*e1 + 180*e0*e1*t**2 - 180*e0*e1**2*t)
        + s5*(-72*e0*e1 + 252*e0*e1**3)
        + s7*(756/5*e0*e1 - 2268/5*e0*e1**3)
    )
    out[8, 8] = (  # ES
        s3*(6 + 96*t**2 - 96*e1*t - 60*e1**2 - 840*e1**2*t**2 + 840*e1**3*t + 60*e1**4
            + 840*e1**4*t**2 - 840*e1**5*t)
        + s5*(-96/5 + 600*e1**2 - 2016*e1**4 + 1512*e1**6)
        + s7*(432/5 - 8568/5*e1**2 + 24192/5*e1**4 - 16632/5*e1**6)
    )
    out[9, 2] = (  # EF
        s2*(-12*e0*t**2 + 12*e0*e1*t)
        + s4*(16/5*e0 + 8*e0*e1*t - 20*e0*e1**2)
        + s6*(-4*e0 + 28*e0*e1**2)
    )
    out[9, 3] = s3*(-12*e0*t + 9*e0*e1) + s5*(-12*e0*e1)  # ET
    out[9, 4] = s3*(-3 + 3*e1**2)  # ET
    out[9, 9] = (  # ES
        s3*(-6 - 96*t**2 + 96*e1*t + 6*e1**2 + 120*e1**2*t**2 - 120*e1**3*t)
        + s5*(96/5 - 168*e1**2 + 168*e1**4)
        + s7*(-144/5 + 1512/5*e1**2 - 1512/5*e1**4)
    )
    out[9, 10] = (  # ES
        s3*(6*e0*e1 + 120*e0*e1*t**2 - 120*e0*e1**2*t)
        + s5*(-48*e0*e1 + 168*e0*e1**3)
        + s7*(504/5*e0*e1 - 1512/5*e0*e1**3)
    )
    out[10, 2] = (  # EF
        s2*(-12*e1*t**2 + 12*e1**2*t)
        + s4*(-8/5*t + 36/5*e1 + 8*e1**2*t - 20*e1**3)
        + s6*(-12*e1 + 28*e1**3)
    )
    out[10, 3] = s3*(-12*e1*t + 9*e1**2) + s5*(12/5 - 12*e1**2)  # ET
    out[10, 4] = s3*(-3*e0*e1)  # ET
    out[10, 9] = (  # ES
        s3*(-6*e0*e1 - 120*e0*e1*t**2 + 120*e0*e1**2*t)
        + s5*(48*e0*e1 - 168*e0*e1**3)
        + s7*(-504/5*e0*e1 + 1512/5*e0*e1**3)
    )
    out[10, 10] = (  # ES
        s3*(-24*t**2 + 24*e1*t + 6*e1**2 + 120*e1**2*t**2 - 120*e1**3*t)
        + s5*(24/5 - 96*e1**2 + 168*e1**4)
        + s7*(-72/5 + 1008/5*e1**2 - 1512/5*e1**4)
    )
    # END GENERATED


@numba.njit(cache=True)
def _rotation(c: float, sn: float, basis: np.ndarray, T: np.ndarray) -> None:
    """T = diag(Q, Q, Q₅) (11×11) for the rotation about y, Q = [[c,0,sn],[0,1,0],[−sn,0,c]]."""
    for i in range(11):
        for j in range(11):
            T[i, j] = 0.0
    Q = np.zeros((3, 3))
    Q[0, 0] = c
    Q[0, 2] = sn
    Q[1, 1] = 1.0
    Q[2, 0] = -sn
    Q[2, 2] = c
    for o in (0, 3):
        for i in range(3):
            for j in range(3):
                T[o + i, o + j] = Q[i, j]
    B = np.empty((3, 3))
    for n in range(5):  # Q b_n Qᵀ projected on b_m
        for i in range(3):
            for j in range(3):
                acc = 0.0
                for k in range(3):
                    for l in range(3):
                        acc += Q[i, k] * basis[n, k, l] * Q[j, l]
                B[i, j] = acc
        for m in range(5):
            acc = 0.0
            for i in range(3):
                for j in range(3):
                    acc += basis[m, i, j] * B[i, j]
            T[6 + m, 6 + n] = acc


_OFF = np.array([0, 0, 0, 3, 3, 3, 6, 6, 6, 6, 6], dtype=np.int64)
_LEN = np.array([3, 3, 3, 3, 3, 3, 5, 5, 5, 5, 5], dtype=np.int64)


@numba.njit(cache=True)
def _wall_block(xa: np.ndarray, xb: np.ndarray, basis: np.ndarray, scale: np.ndarray,
                out: np.ndarray, work: np.ndarray) -> None:
    """ΔM_αβ (11×11) for a wall y = 0 with both centres at y > 0 (lower-wall frame).

    ``work`` is scratch (3, 11, 11).
    """
    R0 = xa[0] - xb[0]
    R1 = xa[1] + xb[1]
    R2 = xa[2] - xb[2]
    h = xb[1]
    rho2 = R0 * R0 + R2 * R2
    s = 1.0 / math.sqrt(rho2 + R1 * R1)
    if R2 == 0.0:
        _frame_block(R0 * s, R1 * s, h * s, s, out)
        for i in range(11):
            for j in range(11):
                out[i, j] *= scale[i, j]
        return
    rho = math.sqrt(rho2)
    F = work[0]
    T = work[1]
    tmp = work[2]
    _frame_block(rho * s, R1 * s, h * s, s, F)
    for i in range(11):
        for j in range(11):
            F[i, j] *= scale[i, j]
    _rotation(R0 / rho, R2 / rho, basis, T)
    for i in range(11):  # tmp = F T
        for j in range(11):
            acc = 0.0
            o = _OFF[j]
            for k in range(o, o + _LEN[j]):
                acc += F[i, k] * T[k, j]
            tmp[i, j] = acc
    for i in range(11):  # out = Tᵀ tmp
        o = _OFF[i]
        for j in range(11):
            acc = 0.0
            for k in range(o, o + _LEN[i]):
                acc += T[k, i] * tmp[k, j]
            out[i, j] = acc


@numba.njit(cache=True)
def _scatter(M: np.ndarray, blk: np.ndarray, a: int, b: int, n: int, where: np.ndarray,
             transpose: bool) -> None:
    """M[rows of a, cols of b] += blk (or blkᵀ of the (b, a) block when ``transpose``)."""
    ro = (3 * a, 3 * n + 3 * a, 6 * n + 5 * a)
    co = (3 * b, 3 * n + 3 * b, 6 * n + 5 * b)
    sz = (3, 3, 5)
    bo = (0, 3, 6)
    for p in range(3):
        for i in range(sz[p]):
            I = where[ro[p] + i]
            if I < 0:
                continue
            for q in range(3):
                for j in range(sz[q]):
                    J = where[co[q] + j]
                    if J >= 0:
                        if transpose:
                            M[I, J] += blk[bo[q] + j, bo[p] + i]
                        else:
                            M[I, J] += blk[bo[p] + i, bo[q] + j]


@numba.njit(cache=True)
def _correction(x: np.ndarray, signs: np.ndarray, basis: np.ndarray, scale: np.ndarray,
                where: np.ndarray, size: int) -> np.ndarray:
    """Σ ΔM over pairs a ≤ b (lower-wall frame x, heights > 0), parities ``signs``."""
    n = x.shape[0]
    M = np.zeros((size, size))
    blk = np.empty((11, 11))
    work = np.empty((3, 11, 11))
    for a in range(n):
        for b in range(a, n):
            _wall_block(x[a], x[b], basis, scale, blk, work)
            for i in range(11):
                for j in range(11):
                    blk[i, j] *= signs[i] * signs[j]
            _scatter(M, blk, a, b, n, where, False)
            if b != a:  # reciprocity: ΔM_ba = ΔM_abᵀ
                _scatter(M, blk, b, a, n, where, True)
    return M


def _lower_frame(x: np.ndarray, plane_y: float, side: int) -> tuple[np.ndarray, np.ndarray]:
    if side not in (1, -1):
        raise ValueError(f"side must be +1 or -1, got {side!r}")
    x = np.array(x, dtype=float)
    if x.ndim != 2 or x.shape[1] != 3:
        raise ValueError(f"positions must have shape (N, 3), got {x.shape}")
    x[:, 1] = side * (x[:, 1] - plane_y)
    if np.any(x[:, 1] <= 0.0):
        raise ValueError("every centre must lie on the fluid side of the wall (side * (y - "
                         "plane_y) > 0)")
    signs = np.ones(11) if side == 1 else SIGNS.copy()
    return x, signs


def wall_block(xa: np.ndarray, xb: np.ndarray, plane_y: float = 0.0, side: int = 1
               ) -> np.ndarray:
    """The 11×11 wall correction ΔM_αβ (rows U,Ω,E of α; columns F,T,S of β); α = β allowed."""
    x, signs = _lower_frame(np.vstack([xa, xb]), plane_y, side)
    out = np.empty((11, 11))
    _wall_block(x[0], x[1], BASIS, _SCALE, out, np.empty((3, 11, 11)))
    return out * np.outer(signs, signs)


def wall_correction(x: np.ndarray, plane_y: float, side: int = 1,
                    components: np.ndarray | None = None) -> np.ndarray:
    """Image correction ΔM to add to M∞ for spheres at ``x`` (N, 3) next to the wall y = plane_y.

    ``side`` = +1: fluid at y > plane_y (a lower wall); −1: fluid at y < plane_y (an upper
    wall).  Self (sphere–own image) and pair terms; rows/columns in the layout and order
    of :func:`sd.farfield.mobility.grand_mobility` with the same ``components``, so
    ``grand_mobility(x, components=c) + wall_correction(x, y0, s, components=c)`` is the
    Rotne–Prager–Blake grand mobility.  Every centre must be on the fluid side.
    """
    xl, signs = _lower_frame(x, plane_y, side)
    n = xl.shape[0]
    c = np.arange(11 * n) if components is None else np.asarray(components, dtype=np.int64)
    where = position_map(11 * n, c)
    return _correction(xl, signs, BASIS, _SCALE, where, c.size)


def blake_mobility(x: np.ndarray, planes: Sequence[tuple[float, int]],
                   components: np.ndarray | None = None) -> np.ndarray:
    """M∞ + Σ_walls ΔM for walls ``planes`` = [(plane_y, side), ...] (Swan & Brady 2010).

    One wall: the Rotne–Prager–Blake mobility; two walls (e.g. ``[(0, 1), (H, -1)]``): the
    superposition of the two single-wall corrections.
    """
    M = grand_mobility(np.asarray(x, dtype=float), components=components)
    for plane_y, side in planes:
        M += wall_correction(x, plane_y, side, components=components)
    return M
