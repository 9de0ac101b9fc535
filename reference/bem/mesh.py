r"""Curved quadratic surface meshes (gmsh, read with meshio) of spheres and spheroids.

Every body used by :mod:`reference.bem` is mirror-symmetric about the plane z = 0 (the
monolayer plane of CONVENTIONS.md).  gmsh meshes the *upper half* z ≥ 0 of the surface
(OpenCASCADE hemisphere, dilated to a spheroid if needed) with second-order triangles
(``triangle6``; gmsh puts the mid-edge nodes on the CAD surface, so the isoparametric
surface is O(h³) from the exact one); the lower half is its mirror image, so that the mesh
is exactly symmetric and the solver may fold the z-reflection (:mod:`reference.bem.solve`).

Mesh size (lengths in sphere radii a = 1, or the semi-minor axis b = 1 of a spheroid):

.. math::  h(\mathbf x) = f \,\min\Big(h_0,\;
           \min_k \big(h_k + g\,|\mathbf x - \mathbf p_k|\big)\Big),
           \qquad f = 2^{-\ell/2},

with the grading points :math:`\mathbf p_k` at near contacts (the points of a sphere that
face a neighbour sphere of the chain or the wall), local sizes :math:`h_k` set by the gap
(:func:`contact_size`), growth g = 0.5, and the level factor f (``level`` ℓ: every level
divides all sizes by √2; two levels halve h).  Spheroids add gmsh's curvature sizing
(``Mesh.MeshSizeFromCurvature``) so that the tips are resolved.
"""

from __future__ import annotations

import contextlib
import io
import math
import os
import tempfile
from dataclasses import dataclass
from functools import lru_cache

import gmsh
import meshio
import numpy as np


@dataclass(frozen=True)
class SurfaceMesh:
    """A closed quadratic triangle mesh of one surface, symmetric about z = 0.

    Attributes
    ----------
    nodes : (n, 3) node coordinates.
    tri : (m, 6) ``triangle6`` connectivity (gmsh order: 3 vertices, then the mid-edge
        nodes of edges 01, 12, 20); elements oriented with the normal out of the body.
    mirror : (n,) index of the mirror image (z -> -z) of every node (itself on z = 0).
    """

    nodes: np.ndarray
    tri: np.ndarray
    mirror: np.ndarray

    def transformed(self, center: tuple[float, float, float], angle: float) -> SurfaceMesh:
        """The mesh rotated by ``angle`` about +z, then translated to ``center``."""
        c, s = math.cos(angle), math.sin(angle)
        R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        return SurfaceMesh(self.nodes @ R.T + np.asarray(center, float), self.tri, self.mirror)


def contact_size(gap: float) -> float:
    """Local element size at a near contact of gap ``gap`` (before the level factor).

    The single-layer traction varies over the lubrication length √(2 a δ) in the gap;
    h = 0.6 √δ (capped at 0.35) puts about four elements across it.
    """
    return float(min(0.35, 0.6 * math.sqrt(max(gap, 1e-4))))


def _gmsh_init() -> None:
    if not gmsh.isInitialized():
        gmsh.initialize(interruptible=False)
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.option.setNumber("General.Verbosity", 0)


@lru_cache(maxsize=64)
def _half_mesh(
    semi_axis: float,
    h0: float,
    points: tuple[tuple[float, float, float, float], ...],
    growth: float,
    curvature: int,
) -> tuple[np.ndarray, np.ndarray]:
    """gmsh mesh of the half surface z ≥ 0 of the spheroid x²/A² + y² + z² = 1.

    ``points``: (px, py, pz, h_k) grading points.  Returns (nodes, tri6) read by meshio.
    """
    _gmsh_init()
    gmsh.clear()
    gmsh.model.add("bem_half")
    occ = gmsh.model.occ
    vol = occ.addSphere(0.0, 0.0, 0.0, 1.0, angle1=0.0, angle2=0.5 * math.pi)
    if semi_axis != 1.0:
        occ.dilate([(3, vol)], 0.0, 0.0, 0.0, semi_axis, 1.0, 1.0)
    occ.synchronize()
    # the curved face: the boundary face whose centre of mass is off the plane z = 0
    faces = [t for _, t in gmsh.model.getBoundary([(3, vol)], oriented=False)]
    curved = [f for f in faces if abs(occ.getCenterOfMass(2, f)[2]) > 1e-6]
    pts = np.array([p[:3] for p in points], float).reshape(-1, 3)
    hk = np.array([p[3] for p in points], float)

    def size(dim: int, tag: int, x: float, y: float, z: float, lc: float) -> float:
        h = h0
        if len(hk):
            d = np.sqrt(((pts - (x, y, z)) ** 2).sum(axis=1))
            h = min(h, float(np.min(hk + growth * d)))
        return min(h, lc)

    gmsh.model.mesh.setSizeCallback(size)
    gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
    gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
    gmsh.option.setNumber("Mesh.MeshSizeMax", h0)
    gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", curvature)
    gmsh.option.setNumber("Mesh.Algorithm", 6)
    gmsh.option.setNumber("Mesh.ElementOrder", 2)
    gmsh.option.setNumber("Mesh.HighOrderOptimize", 0)
    gmsh.option.setNumber("Mesh.SecondOrderLinear", 0)
    gmsh.model.addPhysicalGroup(2, curved, 1)
    gmsh.model.mesh.generate(2)
    gmsh.model.mesh.setOrder(2)
    fd, path = tempfile.mkstemp(suffix=".msh")
    os.close(fd)
    try:
        gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
        gmsh.write(path)
        with contextlib.redirect_stdout(io.StringIO()):   # meshio prints a blank line
            m = meshio.read(path)
    finally:
        os.unlink(path)
        gmsh.model.mesh.removeSizeCallback()
        gmsh.clear()
    tri = np.concatenate([c.data for c in m.cells if c.type == "triangle6"])
    used = np.unique(tri)
    remap = -np.ones(len(m.points), dtype=np.int64)
    remap[used] = np.arange(len(used))
    return np.array(m.points[used], float), remap[tri]


def _orient_outward(nodes: np.ndarray, tri: np.ndarray, semi_axis: float) -> np.ndarray:
    """Flip elements whose normal points into the (star-shaped) body."""
    a, b, c = nodes[tri[:, 0]], nodes[tri[:, 1]], nodes[tri[:, 2]]
    n = np.cross(b - a, c - a)
    centre = (a + b + c) / 3.0
    grad = centre / np.array([semi_axis**2, 1.0, 1.0])
    flip = (n * grad).sum(axis=1) < 0.0
    tri = tri.copy()
    tri[flip] = tri[flip][:, [0, 2, 1, 5, 4, 3]]
    return tri


def body_mesh(
    semi_axis: float = 1.0,
    h0: float = 0.5,
    level: int = 0,
    near: tuple[tuple[tuple[float, float], float], ...] = (),
    growth: float = 0.5,
) -> SurfaceMesh:
    """Symmetric closed mesh of the spheroid x²/A² + y² + z² = 1 (A = ``semi_axis``).

    Parameters
    ----------
    semi_axis : A (1 for the unit sphere; the body axis is x).
    h0 : largest element size at level 0.
    level : refinement level ℓ; all sizes are multiplied by 2^(-ℓ/2).
    near : grading points ((dx, dy), h_k): a unit direction in the x-y plane from the
        centre (the point of the surface in that direction is graded to size h_k).
    growth : size growth g away from a grading point.
    """
    f = 2.0 ** (-0.5 * level)
    pts = []
    for (dx, dy), hk in near:
        nrm = math.hypot(dx, dy)
        ux, uy = dx / nrm, dy / nrm
        t = 1.0 / math.sqrt((ux / semi_axis) ** 2 + uy**2)   # ray to the surface
        pts.append((round(t * ux, 12), round(t * uy, 12), 0.0, round(f * hk, 12)))
    curvature = 0 if semi_axis == 1.0 else int(math.ceil(2.0 * math.pi / (f * h0)))
    nodes, tri = _half_mesh(float(semi_axis), float(f * h0), tuple(pts), float(f * growth),
                            curvature)
    nodes = nodes.copy()
    on = np.abs(nodes[:, 2]) < 1e-9
    nodes[on, 2] = 0.0
    n = len(nodes)
    off = np.flatnonzero(~on)
    # mirror: nodes off the plane are duplicated with z -> -z
    lower_id = np.empty(n, dtype=np.int64)
    lower_id[on] = np.flatnonzero(on)
    lower_id[off] = n + np.arange(len(off))
    low_nodes = nodes[off] * np.array([1.0, 1.0, -1.0])
    all_nodes = np.vstack([nodes, low_nodes])
    mirror = np.concatenate([np.arange(n), off])
    mirror[off] = lower_id[off]
    tri_low = lower_id[tri][:, [0, 2, 1, 5, 4, 3]]   # mirrored: reverse orientation
    tri_all = np.vstack([tri, tri_low])
    tri_all = _orient_outward(all_nodes, tri_all, semi_axis)
    return SurfaceMesh(all_nodes, tri_all, mirror)
