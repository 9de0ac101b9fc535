r"""Rigid bodies in Stokes flow by the first-kind (single-layer) boundary-integral equation.

Formulation (Pozrikidis 1992, *Boundary Integral and Singularity Methods*, §2.3 and §6.1;
Youngren & Acrivos 1975).  For rigid particles with surfaces S_b, translational velocity
**U**_b and angular velocity **Ω**_b about their reference points **c**_b, in an ambient
Stokes flow **u**∞ (here simple shear :math:`u_\infty = \dot\gamma y\,\mathbf e_x`, which
also satisfies no-slip on the wall y = 0), the double-layer potential of the rigid-body
surface velocity vanishes identically, and the velocity on the surfaces is

.. math::  \mathbf U_b + \boldsymbol\Omega_b\times(\mathbf x - \mathbf c_b)
           - \mathbf u_\infty(\mathbf x)
           = -\frac{1}{8\pi\mu} \sum_{b'} \int_{S_{b'}} G(\mathbf x, \mathbf y)\cdot
             \mathbf f(\mathbf y)\, dS(\mathbf y), \qquad \mathbf x \in S_b,

with **f** = σ·**n** the traction the fluid exerts on the body (**n** out of the body) and
G the free-space Stokeslet or Blake's tensor for the no-slip plane y = 0
(:mod:`reference.bem.greens`).  Outputs (on body b, about **c**_b; the hydrodynamic
force, torque and stresslet *on* the body — e.g. F = −6πμaU for a translating sphere):

.. math::  \mathbf F = \int \mathbf f\, dS,\quad
           \mathbf T = \int (\mathbf x - \mathbf c)\times\mathbf f\, dS,\quad
           S_{ij} = \int \big[\tfrac12 (r_i f_j + r_j f_i) - \tfrac13\delta_{ij}\,\mathbf r\cdot
           \mathbf f\big] dS

(the stresslet's velocity term μ∫(u_i n_j + u_j n_i)dS vanishes for rigid-body motion).

*Why first kind.* The single-layer operator has the weakest kernel (1/r), so the singular
(Duffy) and near-singular (subdivision) integrations across gaps of 0.05 a are those of a
1/r kernel, not of the 1/r² double-layer kernel of the second-kind completed double-layer
formulation (Power & Miranda 1987), and the traction, force, torque and stresslet come out
directly. Its known defect is a one-dimensional null space per closed surface: f = **n**
(a pressure constant inside) gives ∫ G·**n** dS = 0 everywhere (the flux of a Stokeslet
through a closed surface vanishes). It does not touch rigid-body problems: the right-hand
side (a rigid motion minus a solenoidal flow) has zero flux through every surface, and the
null-space component of **f** exerts no force, torque or traceless stresslet. Measured
(:meth:`BemSolver.condition`): the discrete matrix has one small singular value per
surface (1e-4, 2e-5, 3e-6 of the largest for a sphere at levels 0, 1, 2), the next ones ≈
1e-2 (7e-4 for a pair at gap 0.05), so the 2-norm condition number is 1e4–3e5 from that
mode alone; the LU loses those digits only in the null-space component.

*Discretisation.*  Isoparametric quadratic triangles (:mod:`reference.bem.mesh`),
traction interpolated with the same quadratic shape functions, collocation at the nodes;
the collocation matrix is dense and LU-factorised once, so every resistance mode and the
ambient flow are cheap extra right-hand sides.  All bodies here are symmetric about
z = 0 (the monolayer plane): the even problems (U_x, U_y, Ω_z, in-plane shear) and the
odd ones (U_z, Ω_x, Ω_y) are solved on the upper half of the nodes only, with mirrored
columns folded with the parity signs — a 4× smaller matrix, 8× cheaper LU.

*Mobility.*  With R the resistance matrix of the rigid modes (hydrodynamic force/torque
per unit velocity) and F∞ the force/torque with the bodies held fixed in u∞, a body with
external force/torque F_ext moves with V = −R⁻¹ (F∞ + F_ext).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla

from .assembly import assemble, potential
from .mesh import SurfaceMesh
from .quadrature import element_moments, gauss_legendre01, triangle_rule

#: rigid modes per parity: (kind, axis) with kind "U" (translation) or "W" (rotation)
MODES = {
    "even": (("U", 0), ("U", 1), ("W", 2)),
    "odd": (("U", 2), ("W", 0), ("W", 1)),
    "full": (("U", 0), ("U", 1), ("U", 2), ("W", 0), ("W", 1), ("W", 2)),
}
_SIGN = {"even": np.array([1.0, 1.0, -1.0]), "odd": np.array([-1.0, -1.0, 1.0])}


@dataclass
class Quadrature:
    """Quadrature settings (see :mod:`reference.bem.quadrature`)."""

    n_regular: int = 3      # conical n×n rule for regular elements and subdivision leaves
    n_singular: int = 8     # Gauss–Legendre n×n on each Duffy square
    eta_far: float = 2.0    # regular rule when distance > eta_far × element size
    max_depth: int = 10     # subdivision depth limit


@dataclass
class BemSolver:
    """Single-layer BEM for rigid bodies made of one or more closed surfaces.

    Parameters
    ----------
    surfaces : the meshes (already placed).
    body_of : body index of each surface.
    centers : (n_bodies, 3) reference points of the bodies (torques, rotations about them).
    wall : no-slip plane y = 0 (Blake's tensor) if True, else free space.
    parity : ``"even"``, ``"odd"`` (z-mirror symmetric / antisymmetric problems) or
        ``"full"`` (no symmetry used; every mode).
    quad : quadrature settings.
    """

    surfaces: list[SurfaceMesh]
    body_of: list[int]
    centers: np.ndarray
    wall: bool = False
    parity: str = "even"
    quad: Quadrature = field(default_factory=Quadrature)

    def __post_init__(self) -> None:
        self.centers = np.atleast_2d(np.asarray(self.centers, float))
        offs = np.cumsum([0] + [len(s.nodes) for s in self.surfaces])
        self.X = np.vstack([s.nodes for s in self.surfaces])
        self.T = np.vstack([s.tri + o for s, o in zip(self.surfaces, offs[:-1], strict=True)])
        self.T = np.ascontiguousarray(self.T, dtype=np.int64)
        mirror = np.concatenate([s.mirror + o for s, o in zip(self.surfaces, offs[:-1],
                                                              strict=True)])
        self.node_body = np.concatenate([np.full(len(s.nodes), b) for s, b in
                                         zip(self.surfaces, self.body_of, strict=True)])
        if self.wall and self.X[:, 1].min() <= 0.0:
            raise ValueError("surfaces must lie above the wall y = 0")
        n = len(self.X)
        colmap = -np.ones((n, 3), dtype=np.int64)
        colsign = np.ones((n, 3))
        if self.parity == "full":
            rows = np.arange(n)
            colmap[:] = np.arange(3 * n).reshape(n, 3)
        elif self.parity in _SIGN:
            sig = _SIGN[self.parity]
            z = self.X[:, 2]
            rows = np.flatnonzero(z >= 0.0)
            k = 0
            for i in rows:
                for c in range(3):
                    if z[i] > 0.0 or sig[c] > 0.0:
                        colmap[i, c] = k
                        k += 1
            low = np.flatnonzero(z < 0.0)
            colmap[low] = colmap[mirror[low]]
            colsign[low] = sig
        else:
            raise ValueError(f"parity must be 'even', 'odd' or 'full', got {self.parity!r}")
        self.rows, self.colmap, self.colsign = rows, colmap, colsign
        self.n_red = int(colmap.max()) + 1
        self._lu = None
        w0, w1, _, _ = element_moments(self.X, self.T)
        self.w0, self.w1 = w0, w1
        self.areas = np.array([element_moments(s.nodes, s.tri)[2] for s in self.surfaces])

    # --------------------------------------------------------------------------------
    def factorize(self) -> None:
        """Assemble L = −A/(8π) and LU-factorise it (done on first use)."""
        if self._lu is not None:
            return
        A = self.matrix()
        self._lu = sla.lu_factor(A, overwrite_a=True, check_finite=False)

    def matrix(self) -> np.ndarray:
        """The reduced collocation matrix L = −A/(8π) (assembled afresh; for diagnostics)."""
        q = self.quad
        qp, qw = triangle_rule(q.n_regular)
        gx, gw = gauss_legendre01(q.n_singular)
        A = assemble(self.X, self.T, self.rows, self.colmap, self.colsign, bool(self.wall),
                     qp, qw, gx, gw, float(q.eta_far), int(q.max_depth), self.n_red)
        return A * (-1.0 / (8.0 * math.pi))

    def condition(self) -> float:
        """2-norm condition number of the collocation matrix (SVD: small problems only)."""
        return float(np.linalg.cond(self.matrix()))

    def _restrict(self, v: np.ndarray) -> np.ndarray:
        """Nodal field (n, 3[, k]) -> reduced right-hand side at the collocation rows."""
        out = np.zeros((self.n_red,) + v.shape[2:])
        for c in range(3):
            idx = self.colmap[self.rows, c]
            ok = idx >= 0
            out[idx[ok]] = v[self.rows[ok], c]
        return out

    def _expand(self, f: np.ndarray) -> np.ndarray:
        """Reduced traction (n_red[, k]) -> nodal traction (n, 3[, k])."""
        cm = np.maximum(self.colmap, 0)
        full = f[cm] * (self.colsign * (self.colmap >= 0)).reshape(
            self.colsign.shape + (1,) * (f.ndim - 1))
        return full

    def traction(self, velocity: np.ndarray) -> np.ndarray:
        """Nodal traction for the surface velocity (minus ambient) ``velocity`` (n, 3[, k])."""
        self.factorize()
        rhs = self._restrict(velocity)
        return self._expand(sla.lu_solve(self._lu, rhs, check_finite=False))

    def velocity(self, points: np.ndarray, f: np.ndarray,
                 u_inf: np.ndarray | None = None) -> np.ndarray:
        """Fluid velocity u∞ − (1/8πμ)∫G·f dS at ``points`` (m, 3) off the surfaces, for the
        nodal traction ``f`` (n, 3) of one solve (the rigid-body double layer vanishes
        there); ``u_inf`` are the ambient values at the points (default zero)."""
        q = self.quad
        qp, qw = triangle_rule(q.n_regular)
        P = np.ascontiguousarray(np.atleast_2d(points), dtype=float)
        u = -potential(P, self.X, self.T, np.ascontiguousarray(f, float), bool(self.wall),
                       qp, qw, float(q.eta_far), int(q.max_depth)) / (8.0 * math.pi)
        return u if u_inf is None else u + u_inf

    def moments(self, f: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Force (nb, 3[, k]), torque (nb, 3[, k]) and stresslet (nb, 3, 3[, k]) per body."""
        nb_ = len(self.centers)
        tail = f.shape[2:]
        F = np.zeros((nb_, 3) + tail)
        M = np.zeros((nb_, 3, 3) + tail)
        for b in range(nb_):
            sel = self.node_body == b
            F[b] = np.tensordot(self.w0[sel], f[sel], axes=(0, 0))
            M[b] = np.tensordot(self.w1[sel], f[sel], axes=(0, 0))    # ∫ y_i f_k
            c = self.centers[b].reshape((3, 1) + (1,) * len(tail))
            M[b] -= c * F[b][None]
        T = np.stack([M[:, 1, 2] - M[:, 2, 1], M[:, 2, 0] - M[:, 0, 2],
                      M[:, 0, 1] - M[:, 1, 0]], axis=1)
        S = 0.5 * (M + np.swapaxes(M, 1, 2))
        tr = (S[:, 0, 0] + S[:, 1, 1] + S[:, 2, 2]) / 3.0
        for i in range(3):
            S[:, i, i] -= tr
        return F, T, S

    def mode_velocities(self) -> np.ndarray:
        """Surface velocities (n, 3, n_bodies·n_modes) of the unit rigid modes."""
        modes = MODES[self.parity]
        nb_ = len(self.centers)
        V = np.zeros((len(self.X), 3, nb_ * len(modes)))
        for b in range(nb_):
            sel = self.node_body == b
            r = self.X[sel] - self.centers[b]
            for m, (kind, ax) in enumerate(modes):
                k = b * len(modes) + m
                if kind == "U":
                    V[sel, ax, k] = 1.0
                else:
                    e = np.zeros(3)
                    e[ax] = 1.0
                    V[sel, :, k] = np.cross(e, r)
        return V

    def generalized(self, F: np.ndarray, T: np.ndarray) -> np.ndarray:
        """Stack the force/torque components of the parity's modes, body by body."""
        rows = []
        for b in range(len(self.centers)):
            for kind, ax in MODES[self.parity]:
                rows.append(F[b, ax] if kind == "U" else T[b, ax])
        return np.array(rows)

    def resistance(self) -> dict[str, np.ndarray]:
        """Resistance of the rigid modes: R (hydrodynamic force/torque per unit velocity)
        and the stresslets per unit velocity, ``S`` (nb, 3, 3, n_modes)."""
        f = self.traction(self.mode_velocities())
        F, T, S = self.moments(f)
        return {"R": self.generalized(F, T), "F": F, "T": T, "S": S, "f": f}

    def ambient(self, u_inf: np.ndarray) -> dict[str, np.ndarray]:
        """Bodies held fixed in the ambient flow with nodal values ``u_inf`` (n, 3)."""
        f = self.traction(-u_inf)
        F, T, S = self.moments(f)
        return {"G": self.generalized(F, T), "F": F, "T": T, "S": S, "f": f}

    def mobility(self, u_inf: np.ndarray | None = None,
                 external: np.ndarray | None = None) -> dict[str, np.ndarray]:
        """Rigid velocities of the bodies with external force/torque ``external``
        (generalised vector in the parity's mode order; default force- and torque-free)
        in the ambient flow ``u_inf`` (nodal values; default none).

        Returns ``V`` (mode velocities, body by body) and the stresslet ``S`` (nb, 3, 3).
        """
        res = self.resistance()
        nm = res["R"].shape[0]
        rhs = np.zeros(nm) if external is None else -np.asarray(external, float)
        S = np.zeros((len(self.centers), 3, 3))
        if u_inf is not None:
            amb = self.ambient(u_inf)
            rhs = rhs - amb["G"]
            S = amb["S"]
        V = np.linalg.solve(res["R"], rhs)
        S = S + np.tensordot(res["S"], V, axes=(3, 0))
        return {"V": V, "S": S, "R": res["R"]}


def shear_field(X: np.ndarray, rate: float = 1.0) -> np.ndarray:
    """u∞ = γ̇ y e_x at the points X (n, 3)."""
    u = np.zeros_like(X)
    u[:, 0] = rate * X[:, 1]
    return u
