r"""Exact grand resistance of one isolated rigid chain of touching or separated spheres.

Problem
-------
One rigid body made of N equal spheres (radius a = 1, viscosity μ = 1) with centres
x_k = (k − (N−1)/2) s e_x (s ≥ 2; s = 2 is the touching chain of the paper's fibers) in
unbounded Stokes flow.  Its *grand resistance* R (11 × 11, body frame, about the centroid)
maps the generalised velocity [U − u∞(0), Ω − Ω∞, −E∞] to [F, T, S], the force, torque and
stresslet the body exerts on the fluid (CONVENTIONS.md; S, E in the orthonormal basis
``sd.farfield.mobility.BASIS``), so that a single sphere has R_FU = 6π I, R_TΩ = 8π I,
R_SE = (20/3)π I.

Method: axisymmetric single-layer boundary integral equation
-----------------------------------------------------------
The disturbance flow of a rigid body is a single-layer potential of the force density f the
body exerts on the fluid (Pozrikidis 1992, *Boundary Integral and Singularity Methods for
Linearized Viscous Flow*, §§ 4.2, 7),

    u(x) = (1/8π) ∫_S G(x − y) · f(y) dS_y,     G(r) = I/|r| + r r/|r|³,

and on the surface u equals the prescribed rigid/strain velocity

    u_b(x) = (U − u∞(0)) + (Ω − Ω∞) × x + (−E∞) · x        (x ∈ S).      (first kind)

Then F = ∫ f dS, T = ∫ x × f dS, S_m = BASIS_m : ∫ x f dS.  The single layer has a null
space of one normal density n per closed sphere surface (∫_S G · n dS = 0 inside and out);
it exerts no force, torque or traceless stresslet, and it is removed by the completion
u_i ← u_i + n_i(x) (1/4π) ∫_{S_k} n · f dS on each sphere S_k (which fixes ∫_{S_k} n·f = 0
without changing F, T, S).

The chain is a body of revolution about x.  In cylindrical coordinates (x, ρ, φ) with the
local basis (e_x, e_ρ(φ), e_φ(φ)), a density f = Σ_m f̂_m(α) e^{imφ} (cylindrical
components) gives a velocity of the same form, mode by mode:

    û_m,a(α₀) = Σ_b ∫ dα ρ(α) ∫_{−π}^{π} dφ  e_a(0) · G(x₀ − y(α, φ)) · e_b(φ) e^{imφ}
                 f̂_m,b(α) / 8π,

so the 3-D equation splits into independent 1-D equations on the generating contour — N
semicircles x = x_k + cos α, ρ = sin α, α ∈ [0, π] — for the azimuthal modes |m| ≤ 2,
which are all that rigid motion and linear strain excite.  The mode −m is the complex
conjugate of mode m (G is real and even in φ ↔ −φ up to the parity of the basis).

Discretisation (Nyström / collocation, written for this module):

* each semicircle is cut into panels, uniform in α (``resolution`` panels of width π/n)
  and geometrically graded (ratio 1/2) towards the poles that face a neighbour, down to the
  scale of the gap, √(s − 2)/4, or for touching spheres to π/n · 2^(−n_grade) with
  n_grade growing with the resolution; f̂ is the Lagrange interpolant of its values at the
  p Gauss–Legendre nodes of each panel; collocation at the nodes;
* a source panel far from the target (distance ≥ η × its length): the panel's Gauss rule in
  α × a Gauss rule in φ graded geometrically from the peak width d/√(ρρ₀) of the kernel;
* a near or self panel: the parameter rectangle [α_a, α_b] × [−φ_c, φ_c] (φ_c ≈ panel
  length / ρ*) is split at the point (α*, 0) closest to the target into triangles with that
  apex, each Duffy-transformed (the 1/|r| singularity cancels against the Jacobian) and,
  for a target off the panel (distance d > 0, e.g. across a near-contact gap), graded
  geometrically in the radial Duffy variable down to d; the rest of the φ range by a
  graded Gauss rule.

The discrete R is not exactly symmetric; its antisymmetric part (an O(discretisation)
error, reported as ``asymmetry``) is dropped, R ← (R + Rᵀ)/2.  Positive definiteness is
checked (smallest eigenvalue reported).  Three resolutions n, 2n, 4n are computed; the
result is the finest one and its error estimate the last level-to-level change.

Convergence (measured, docs/exact_body_notes.md).  The density is smooth on every sphere —
also for touching spheres (s = 2): the flow entering the cusp-shaped gap at the contact
point decays faster than any power of the distance to it, and the graded panels resolve
the rest — so the Nyström error falls exponentially with the Gauss order p (relative
error of B ≈ 3e-5, 3e-8, 5e-9 at p = 4, 6, 8 with n = 1) and the default
(p = 8, n = 1, 2, 4) is converged to ~1e-10 at s = 2 as at s = 2.05; the floor (~1e-11)
is the fixed quadrature (Duffy and φ rules).  Two-sphere functions (Wilson's
Lamb-solution table, s ≥ 2.05): agreement ≤ 1e-9.  A rigid multiblob (RPY blobs on
icospheres, 42/162/642 blobs per sphere) was measured for the s = 2.05 doublet at
Ω(0) errors of −3.1 %, −0.9 %, −0.2 %: first-to-second order and too slow, hence this method.

Use
---
``isolated_body_resistance(N, s)`` returns a :class:`BodyResistance` (cached on disk by
:mod:`sd.cache`, keyed by this file's source and the inputs).  Free-body observables:
in shear u∞ = γ̇ y e_x a torque-free chain at axis angle θ spins at
Ω_z(θ) = −γ̇/2 (1 − B cos 2θ) (Bretherton 1962) with B = √2 R_T_zS_3 / R_T_zΩ_z
(:meth:`BodyResistance.jeffery_b`).

The discretisation is :mod:`sd.bodies.axisymmetric_bie`; neither module uses the SD
solver (numpy, scipy, numba, :mod:`sd.cache` and ``sd.farfield.mobility.BASIS`` only).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from sd.bodies import axisymmetric_bie
from sd.bodies.axisymmetric_bie import (
    N_DUFFY,
    N_PHI,
    NEAR_ETA,
    P_NODES,
    PI,
    _grade_levels,
    chain_contour,
    resistance_at_level,
)
from sd.cache import cache_file, load_arrays, save_arrays, source_key

__all__ = [
    "BodyResistance",
    "DEFAULT_LEVELS",
    "chain_contour",
    "isolated_body_resistance",
    "resistance_at_level",
    "richardson",
]

#: default resolutions (uniform panels per semicircle) for the extrapolation
DEFAULT_LEVELS = (1, 2, 4)


# ----------------------------------------------------------------------------------------
# extrapolation and the public result
# ----------------------------------------------------------------------------------------


def richardson(q: np.ndarray, ratio: float = 2.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Elementwise Richardson extrapolation of three levels q[0], q[1], q[2] (refined by
    ``ratio``): (value, error estimate, observed order).  Where the sequence is not
    monotone or the observed order is outside [1, 12], the finest value is kept and the
    error estimate is |q2 − q1|."""
    q = np.asarray(q, dtype=float)
    d1 = q[1] - q[0]
    d2 = q[2] - q[1]
    with np.errstate(divide="ignore", invalid="ignore"):
        r = d1 / d2
        order = np.where(r > 0, np.log(np.abs(r)) / math.log(ratio), np.nan)
        ok = np.isfinite(order) & (order >= 1.0) & (order <= 12.0)
        step = np.where(ok, d2 / (ratio ** np.where(ok, order, 1.0) - 1.0), 0.0)
    value = np.where(ok, q[2] + step, q[2])
    err = np.where(ok, np.abs(step), np.abs(d2))
    tiny = np.abs(q[2]) < 1e-12 * np.max(np.abs(q[2]))
    err = np.where(tiny, np.abs(d2), err)
    return value, err, order


@dataclass(frozen=True)
class BodyResistance:
    """Grand resistance of one isolated rigid chain (body frame, about its centroid).

    ``R`` (11 × 11, symmetric positive definite): [F, T, S] = R · [U − u∞(0), Ω − Ω∞, −E∞]
    for what the body exerts on the fluid, S and E in ``sd.farfield.mobility.BASIS`` components,
    chain axis along x, centroid at the origin.  ``R`` is the finest level; ``error`` its
    elementwise error estimate |R(finest) − R(previous level)| (the convergence is
    spectral, so this bounds the error of the finest level with a wide margin); ``order``
    the observed algebraic order of the three levels (information only; NaN where the
    changes are not monotone); ``levels``/``level_values`` the resolutions (uniform panels
    per semicircle) and their symmetrised matrices; ``asymmetry`` max|R_raw − R_rawᵀ|/max|R|
    per level (discretisation error of the Nyström matrix); ``min_eigenvalue`` of ``R``;
    ``wall_time_s`` of the computation (of the run that filled the cache, when cached).
    """

    n_spheres: int
    spacing: float
    R: np.ndarray
    error: np.ndarray
    order: np.ndarray
    levels: tuple[int, ...]
    level_values: np.ndarray
    asymmetry: tuple[float, ...]
    min_eigenvalue: float
    wall_time_s: float
    params: dict[str, Any] = field(default_factory=dict)

    @property
    def FU(self) -> np.ndarray:
        """6 × 6 block [F, T] ← [U, Ω]."""
        return self.R[:6, :6]

    @property
    def FE(self) -> np.ndarray:
        """6 × 5 block [F, T] ← −E∞."""
        return self.R[:6, 6:]

    @property
    def SU(self) -> np.ndarray:
        """5 × 6 block S ← [U, Ω]."""
        return self.R[6:, :6]

    @property
    def SE(self) -> np.ndarray:
        """5 × 5 block S ← −E∞."""
        return self.R[6:, 6:]

    def jeffery_b(self) -> float:
        """Bretherton's constant B of Ω_z(θ) = −γ̇/2 (1 − B cos 2θ)."""
        return jeffery_b(self.R)

    def omega(self, theta: float, rate: float = 1.0) -> float:
        """Spin Ω_z of the free body at axis angle θ in u∞ = γ̇ y e_x."""
        return -0.5 * rate * (1.0 - self.jeffery_b() * math.cos(2.0 * theta))

    def period(self, rate: float = 1.0) -> float:
        """Jeffery-like rotation period 4π/(γ̇ √(1 − B²))."""
        b = self.jeffery_b()
        return 4.0 * PI / (rate * math.sqrt(1.0 - b * b))

    def free_stresslet(self, E: np.ndarray) -> np.ndarray:
        """Stresslet (BASIS components) the force- and torque-free body exerts on the
        fluid in an ambient strain E (BASIS components, body frame)."""
        return free_stresslet(self.R, E)


def jeffery_b(R: np.ndarray) -> float:
    """B = √2 R[T_z, S_3] / R[T_z, Ω_z] (S_3 the b3 = (xy + yx)/√2 component).

    Torque balance on z at θ = 0: R_TzΩz (Ω_z + γ̇/2) + R_TzS3 (−E_3) = 0 with
    E_3 = γ̇/√2, so Ω_z = −γ̇/2 + γ̇ R_TzS3/(√2 R_TzΩz) = −γ̇/2 (1 − B).
    """
    return float(math.sqrt(2.0) * R[5, 8] / R[5, 5])


def free_stresslet(R: np.ndarray, E: np.ndarray) -> np.ndarray:
    """S of the free body: S = (R_SE − R_SF R_FF⁻¹ R_FE)(−E)."""
    e = -np.asarray(E, dtype=float)
    return R[6:, 6:] @ e - R[6:, :6] @ np.linalg.solve(R[:6, :6], R[:6, 6:] @ e)


def _cache_path(n_spheres: int, spacing: float, levels: tuple[int, ...]) -> Path | None:
    key = source_key(Path(__file__), axisymmetric_bie, inputs={
        "N": int(n_spheres), "s": float(spacing), "levels": list(levels),
        "p": P_NODES, "eta": NEAR_ETA, "nphi": N_PHI, "nduffy": N_DUFFY,
        "numpy": np.__version__.split(".")[0],
    })
    return cache_file(f"exact_body_N{int(n_spheres)}", key)


def isolated_body_resistance(n_spheres: int, spacing: float, *,
                             resolution: tuple[int, ...] | int | None = None,
                             cache: bool = True) -> BodyResistance:
    """Exact (extrapolated) grand resistance of an isolated rigid chain.

    ``resolution``: three uniform-panel counts per semicircle, each twice the previous
    (default :data:`DEFAULT_LEVELS` = (1, 2, 4)), or one int n for (n, 2n, 4n).  The
    result (cached on disk unless ``cache=False``) is the finest level with the last
    level change as error estimate.  Measured (docs/exact_body_notes.md): the default is
    converged to ~1e-10 relative in B and the diagonal blocks for N ≤ 8, 2 ≤ s ≤ 3, and
    agrees with the exact two-sphere functions (s ≥ 2.05) to 1e-9 and with the shipped
    3-D BEM table to its accuracy floor (≤ 2e-5 in Ω(0)); cost ≤ 17 s for N = 8 on one core.
    """
    if n_spheres < 1:
        raise ValueError("n_spheres must be >= 1")
    if n_spheres > 1 and spacing < 2.0 - 1e-12:
        raise ValueError("spheres overlap: spacing must be >= 2")
    if resolution is None:
        levels = DEFAULT_LEVELS
    elif isinstance(resolution, int):
        levels = (resolution, 2 * resolution, 4 * resolution)
    else:
        levels = tuple(int(v) for v in resolution)
    pairs = zip(levels[:-1], levels[1:], strict=True)
    if len(levels) != 3 or any(b != 2 * a for a, b in pairs):
        raise ValueError("resolution: three levels, each twice the previous")
    spacing = float(spacing)
    path = _cache_path(n_spheres, spacing, levels) if cache else None
    z = load_arrays(path, ("level_values", "asymmetry", "wall_time_s"))
    if z is not None and z["level_values"].shape == (3, 11, 11) \
            and np.all(np.isfinite(z["level_values"])):
        vals, asym, wall = z["level_values"], z["asymmetry"], float(z["wall_time_s"])
    else:
        t0 = time.perf_counter()
        runs = [resistance_at_level(n_spheres, spacing, n) for n in levels]
        vals = np.stack([r["R"] for r in runs])
        asym = np.array([r["asymmetry"] for r in runs])
        wall = time.perf_counter() - t0
        save_arrays(path, level_values=vals, asymmetry=asym, wall_time_s=np.array(wall))
    # spectral convergence: keep the finest level (a genuine discretisation, symmetric
    # and positive definite) and bound its error by the last level-to-level change; the
    # observed algebraic order of the three levels is reported for information only.
    _, _, order = richardson(vals)
    value = 0.5 * (vals[-1] + vals[-1].T)
    err = np.abs(vals[-1] - vals[-2])
    lam = float(np.min(np.linalg.eigvalsh(value)))
    return BodyResistance(
        n_spheres=int(n_spheres), spacing=spacing, R=value, error=err, order=order,
        levels=levels, level_values=vals, asymmetry=tuple(float(a) for a in asym),
        min_eigenvalue=lam, wall_time_s=wall,
        params={"method": "axisymmetric single-layer BIE, Nyström; finest of three levels",
                "p_nodes": P_NODES, "near_eta": NEAR_ETA, "n_phi": N_PHI,
                "n_duffy": N_DUFFY, "levels": list(levels),
                "grade_levels": [_grade_levels(n, spacing) for n in levels]})
