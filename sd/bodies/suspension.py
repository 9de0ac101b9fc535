r"""Random suspensions: fibers and free spheres placed at random in the wall cell or a box.

:func:`random_suspension` builds an :class:`sd.System` by random sequential placement
(random sequential addition, RSA): bodies are drawn one after the other at uniformly
random positions and in-plane orientations and kept when they overlap nothing placed
before; fibers first (the larger bodies), then free spheres.  Everything is drawn from
``numpy.random.default_rng(seed)`` in a fixed order, so a seed fixes the configuration.

Areal fraction (paper eq 12)::

    phi = N_I pi a^2 / (H L_x)

with N_I the number of *mobile* spheres — free spheres plus the spheres of every fiber
(a fiber of aspect ratio a_r counts a_r spheres); the wall spheres are not counted —
H the gap (``Walls.gap``) and L_x the cell length (``Walls.length``).  In a periodic
box (``walls=None, box=Box(...)``), H L_x is replaced by the cell area lx·ly.
:func:`areal_fraction` returns it for any system.
"""

from __future__ import annotations

import math

import numpy as np

from sd.bodies.system import Box, Fiber, Sphere, System
from sd.boundaries.walls import Walls

__all__ = ["random_suspension", "areal_fraction", "cell_area", "DEFAULT_MARGIN"]

#: Default smallest surface gap (units of a) between placed bodies and between a sphere
#: and a wall plane: sphere centres lie at least 1 + margin from the planes.
DEFAULT_MARGIN = 0.05

#: Candidates tried per batch (the batch is tested at once; the first valid one is kept,
#: so the result depends on the seed only, not on timing).
_BATCH = 64


def cell_area(walls: Walls | None, box: Box | None) -> float:
    """The area in the denominator of phi: H·Lx with walls, lx·ly in a periodic box."""
    if walls is not None:
        return float(walls.gap * walls.length)
    if box is not None:
        return float(box.lx * box.ly)
    raise ValueError("an areal fraction needs a cell: give walls=sd.Walls(...) or box=sd.Box(...)")


def areal_fraction(system: System) -> float:
    """phi = N_I pi / A of a system with walls or a box (N_I: all mobile spheres, fiber
    spheres included, wall spheres excluded; A = H·Lx or lx·ly; paper eq 12)."""
    return system.n_spheres * math.pi / cell_area(system.walls, system.box)


def _int_or_none(name: str, v: object, lo: int) -> int | None:
    if v is None:
        return None
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < lo:
        raise ValueError(f"random_suspension: {name} must be an integer >= {lo}, got {v!r}")
    return int(v)


def _counts(
    n_fibers: int | None, n_spheres: int | None, aspect_ratio: int, phi: float | None,
    area: float,
) -> tuple[int, int]:
    """Resolve (n_fibers, n_spheres) from the given counts and/or areal fraction."""
    if phi is None:
        nf, ns = n_fibers or 0, n_spheres or 0
        if nf + ns == 0:
            raise ValueError("random_suspension: give areal_fraction, or n_fibers and/or "
                             "n_spheres (at least one body)")
        return nf, ns
    if n_fibers is not None and n_spheres is not None:
        raise ValueError("random_suspension: give at most two of n_fibers, n_spheres and "
                         "areal_fraction (with all three the fraction is over-determined)")
    n_target = phi * area / math.pi  # mobile spheres wanted (N_I)
    if n_fibers is not None:  # the rest as free spheres
        nf = n_fibers
        ns = int(round(n_target - nf * aspect_ratio))
        if ns < 0:
            raise ValueError(
                f"random_suspension: n_fibers = {nf} of aspect ratio {aspect_ratio} already "
                f"exceed areal_fraction = {phi:g} ({nf * aspect_ratio} > {n_target:.4g} "
                "spheres); lower n_fibers or raise areal_fraction")
    elif n_spheres is not None:  # the rest as fibers
        if aspect_ratio == 1:
            raise ValueError("random_suspension: with aspect_ratio = 1 (free spheres only) give "
                             "n_spheres or areal_fraction, not both")
        ns = n_spheres
        nf = int(round((n_target - ns) / aspect_ratio))
        if nf < 0:
            raise ValueError(
                f"random_suspension: n_spheres = {ns} already exceed areal_fraction = {phi:g} "
                f"({ns} > {n_target:.4g} spheres); lower n_spheres or raise areal_fraction")
    elif aspect_ratio == 1:  # free spheres only
        nf, ns = 0, int(round(n_target))
    else:  # fibers only
        nf, ns = int(round(n_target / aspect_ratio)), 0
    if nf + ns == 0:
        raise ValueError(f"random_suspension: areal_fraction = {phi:g} is less than one body "
                         f"in this cell (area {area:g}); raise it or enlarge the cell")
    return nf, ns


def random_suspension(
    walls: Walls | None = None,
    n_fibers: int | None = None,
    aspect_ratio: int = 4,
    n_spheres: int | None = None,
    areal_fraction: float | None = None,
    seed: int = 0,
    *,
    box: Box | None = None,
    margin: float = DEFAULT_MARGIN,
    max_attempts: int = 20000,
    **system_kwargs: object,
) -> System:
    """A random, non-overlapping suspension of fibers and/or free spheres.

    ``walls``: the wall cell (:class:`sd.Walls`) — bodies go between the planes
    y = 0 and y = H, every sphere centre in [1 + margin, H − 1 − margin], centroids x in
    [0, Lx) (periodic in x: overlaps use the minimum image).  Or ``walls=None`` with a
    periodic ``box`` (:class:`sd.Box`, no flow; periodic in x and y) for a monolayer
    unbounded in the wall-normal direction.

    Bodies: fibers are chains of ``aspect_ratio`` touching spheres (an integer >= 2;
    ``aspect_ratio=1`` means free spheres) at a uniformly random in-plane angle
    θ ∈ [0, π) (with walls, angles at which the fiber cannot fit the gap are redrawn);
    free spheres are single spheres.  Counts, from what is given:

    * ``areal_fraction`` alone: only fibers (``aspect_ratio`` >= 2) or only free spheres
      (``aspect_ratio=1``), as many as give the fraction;
    * ``areal_fraction`` with ``n_fibers``: that many fibers, free spheres fill the rest;
      with ``n_spheres``: that many free spheres, fibers fill the rest;
    * ``n_fibers`` and/or ``n_spheres`` without ``areal_fraction``: those counts (read the
      fraction back with :func:`areal_fraction`).

    The number of spheres is rounded to whole bodies, so the realised fraction differs
    from the requested one by less than half a body (:func:`areal_fraction` of the
    result gives it exactly).  phi = N_I π a² / (H Lx) (paper eq 12), N_I = all mobile
    spheres (free spheres plus fiber spheres; wall spheres excluded); in a box H·Lx →
    lx·ly.

    ``margin`` (>= 0; default :data:`DEFAULT_MARGIN`, raised to ``min_gap`` if that is
    larger) is the smallest surface gap between bodies and between spheres and the
    planes.  Each body gets at most ``max_attempts`` random tries; a body that still
    finds no room raises ``ValueError`` naming the requested phi and the phi reached
    by the placement (the reachable maximum for this cell, seed and number of
    attempts — random sequential placement jams well below close packing).

    ``seed`` fixes the configuration (same seed → same system).  ``system_kwargs`` go
    to :class:`sd.System` (``repulsion``, ``min_gap``, ``lubrication_cutoff``, ...).
    """
    if walls is not None and not isinstance(walls, Walls):
        raise ValueError(f"random_suspension: walls must be an sd.Walls or None, got {walls!r}")
    if box is not None and not isinstance(box, Box):
        raise ValueError(f"random_suspension: box must be an sd.Box or None, got {box!r}")
    if (walls is None) == (box is None):
        raise ValueError("random_suspension: give exactly one of walls=sd.Walls(...) and "
                         "box=sd.Box(...) (the cell that defines the areal fraction)")
    ar = _int_or_none("aspect_ratio", aspect_ratio, 1)
    n_fibers = _int_or_none("n_fibers", n_fibers, 0)
    n_spheres = _int_or_none("n_spheres", n_spheres, 0)
    if n_fibers and ar < 2:
        raise ValueError(f"random_suspension: fibers need aspect_ratio >= 2, got {ar} "
                         "(aspect_ratio=1 means free spheres: use n_spheres)")
    phi = None
    if areal_fraction is not None:
        if (isinstance(areal_fraction, bool)
                or not isinstance(areal_fraction, (int, float, np.floating))
                or not math.isfinite(areal_fraction) or not 0 < areal_fraction < 1):
            raise ValueError(f"random_suspension: areal_fraction must be a number in (0, 1), "
                             f"got {areal_fraction!r}")
        phi = float(areal_fraction)
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"random_suspension: seed must be an integer >= 0, got {seed!r}")
    if (isinstance(margin, bool) or not isinstance(margin, (int, float, np.floating))
            or not math.isfinite(margin) or margin < 0):
        raise ValueError(f"random_suspension: margin must be a finite number >= 0, "
                         f"got {margin!r}")
    max_attempts = _int_or_none("max_attempts", max_attempts, 1)
    min_gap = system_kwargs.get("min_gap", 0.0)
    if isinstance(min_gap, (int, float)) and not isinstance(min_gap, bool):
        margin = max(float(margin), float(min_gap) + 1e-9)

    area = cell_area(walls, box)
    nf, ns = _counts(n_fibers, n_spheres, ar, phi, area)
    if walls is not None:
        Lx, Ly, y_range = walls.length, None, (1.0 + margin, walls.gap - 1.0 - margin)
        if y_range[1] < y_range[0]:
            raise ValueError(f"random_suspension: the gap H = {walls.gap:g} leaves no room for "
                             f"a sphere with margin {margin:g}")
    else:
        Lx, Ly, y_range = box.lx, box.ly, (0.0, box.ly)
    fiber_len = 2.0 * ar
    if nf and fiber_len > Lx:
        raise ValueError(f"random_suspension: a fiber of aspect ratio {ar} (length "
                         f"{fiber_len:g}) does not fit the cell length Lx = {Lx:g}")
    if nf and Ly is not None and fiber_len > Ly:
        raise ValueError(f"random_suspension: a fiber of aspect ratio {ar} (length "
                         f"{fiber_len:g}) does not fit the box (ly = {Ly:g})")

    rng = np.random.default_rng(int(seed))
    reach2 = (2.0 + margin) ** 2
    placed = np.zeros((0, 2))  # sphere centres placed so far
    offs = (np.arange(ar) - 0.5 * (ar - 1)) * 2.0  # fiber sphere offsets along its axis
    fibers: list[Fiber] = []
    spheres: list[Sphere] = []
    half_y = 0.5 * (y_range[1] - y_range[0])

    def candidates(n_sph: int, k: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """k random candidates of a body of n_sph spheres: centres (k,2), angles, spheres."""
        theta = rng.uniform(0.0, math.pi, k) if n_sph > 1 else np.zeros(k)
        ext = 0.5 * (n_sph - 1) * 2.0 * np.abs(np.sin(theta))  # half extent in y
        u = rng.uniform(0.0, 1.0, (k, 2))
        x = u[:, 0] * Lx
        if walls is not None:
            lo = y_range[0] + ext
            y = lo + u[:, 1] * np.maximum(2.0 * (half_y - ext), 0.0)
            fits = ext <= half_y
        else:
            y = u[:, 1] * Ly
            fits = np.ones(k, dtype=bool)
        o = offs if n_sph > 1 else np.zeros(1)
        sph = np.stack([x[:, None] + o[None, :] * np.cos(theta)[:, None],
                        y[:, None] + o[None, :] * np.sin(theta)[:, None]], axis=-1)
        return np.column_stack([x, y]), np.where(fits, theta, np.nan), sph

    def place(n_sph: int) -> tuple[np.ndarray, float] | None:
        nonlocal placed
        tried = 0
        while tried < max_attempts:
            k = min(_BATCH, max_attempts - tried)
            tried += k
            cen, theta, sph = candidates(n_sph, k)
            ok = ~np.isnan(theta)
            if placed.shape[0] and ok.any():
                d = sph[:, :, None, :] - placed[None, None, :, :]  # (k, n_sph, N, 2)
                d[..., 0] -= Lx * np.round(d[..., 0] / Lx)
                if Ly is not None:
                    d[..., 1] -= Ly * np.round(d[..., 1] / Ly)
                ok &= ((d**2).sum(-1) >= reach2).all(axis=(1, 2))
            hit = np.flatnonzero(ok)
            if hit.size:
                i = int(hit[0])
                placed = np.concatenate([placed, sph[i]])
                return cen[i], float(theta[i])
        return None

    todo = [ar] * nf + [1] * ns
    for b, n_sph in enumerate(todo):
        got = place(n_sph)
        if got is None:
            reached = placed.shape[0] * math.pi / area
            want = (nf * ar + ns) * math.pi / area
            kind = f"fiber (aspect ratio {ar})" if n_sph > 1 else "free sphere"
            raise ValueError(
                f"random_suspension: areal fraction phi = {want:.4g} is out of reach: random "
                f"sequential placement found no room for {kind} {b + 1} of {len(todo)} in "
                f"{max_attempts} attempts, at phi = {reached:.4g} (the reachable maximum for "
                f"this cell, seed and margin {margin:g}); lower areal_fraction or the counts, "
                "or raise max_attempts")
        cen, theta = got
        if n_sph > 1:
            fibers.append(Fiber(n_spheres=ar, center=(float(cen[0]), float(cen[1])),
                                angle=theta))
        else:
            spheres.append(Sphere(center=(float(cen[0]), float(cen[1]))))
    return System(fibers=fibers, spheres=spheres, walls=walls, box=box, **system_kwargs)
