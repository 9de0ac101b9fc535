"""The periodic no-slip plane cell (issue 19): API, configuration, and exact properties of its
far field (:mod:`sd.farfield.periodic_slab`).

The validation against independent references (isolated planes, Faxén, the direct image sum,
the BEM) is the ``periodic_plane_cell`` benchmark case; here: what must hold exactly.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import sd
from sd.boundaries.periodic_planes import PeriodicPlanes
from sd.boundaries.planes import Planes
from sd.farfield import periodic_slab as ps


def test_length_selects_the_periodic_cell() -> None:
    """``length`` given: periodic; None: isolated planes (whose nominal L_x stays 80 for
    the wall area), and a copy keeps the choice."""
    iso = sd.Walls(gap=20.0, model="plane")
    per = sd.Walls(gap=20.0, model="plane", length=30.0, depth=6.0)
    assert not iso.periodic and per.periodic
    assert iso.length == 80.0 and iso.area == 80.0 * 8.0
    assert not dataclasses.replace(iso, gap=30.0).periodic
    assert dataclasses.replace(per, gap=30.0).periodic
    assert sd.Walls(gap=20.0).length == 80.0 and sd.Walls(gap=20.0).periodic
    body = [sd.Fiber(2, (5.0, 5.0))]
    assert type(sd.System(fibers=body, walls=iso).boundary) is Planes
    assert type(sd.System(fibers=body, walls=per).boundary) is PeriodicPlanes


def test_bad_period_is_refused_with_a_hint() -> None:
    with pytest.raises(ValueError, match="length=None gives isolated planes"):
        sd.Walls(gap=20.0, model="plane", length=1.5)


def test_toml_plane_length_is_periodic(tmp_path) -> None:
    from sd.runs.config import load_config

    p = tmp_path / "c.toml"
    t = '[time]\nt_end = 1.0\ndt = 0.5\n'
    p.write_text(t + '[walls]\ngap = 20.0\nmodel = "plane"\nlength = 30.0\ndepth = 6.0\n'
                 '[[fibers]]\nn_spheres = 3\ncenter = [10.0, 8.0]\n')
    cfg = load_config(p)
    assert cfg.build_system().walls.periodic
    p.write_text(t + '[walls]\ngap = 20.0\nmodel = "plane"\n'
                 '[[fibers]]\nn_spheres = 3\ncenter = [10.0, 8.0]\n')
    assert not load_config(p).build_system().walls.periodic


def _cloud(n: int, H: float, Lx: float, Lz: float, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(-Lx, 2 * Lx, n), rng.uniform(1.05, H - 1.05, n),
                            rng.uniform(0, Lz, n)])


def test_periodic_kernel_is_symmetric_periodic_and_split_free() -> None:
    """Reciprocity (M = Mᵀ), invariance under moving a sphere by a period, and no
    dependence on the split width: each fails if a piece of the Ewald sum is wrong."""
    H, Lx, Lz = 10.0, 20.0, 8.0
    x = _cloud(5, H, Lx, Lz, 1)
    a = ps.periodic_oseen(x, ps.SlabSplit(H, Lx, Lz, 0.4))
    b = ps.periodic_oseen(x, ps.SlabSplit(H, Lx, Lz, 1.0))
    scale = np.abs(a).max()
    assert np.abs(a - a.T).max() < 1e-14 * 1e3 * scale  # round-off
    assert np.abs(a - b).max() < 1e-8 * scale  # tol 1e-9 tails
    x2 = x.copy()
    x2[2, 0] += Lx
    x2[3, 2] -= 2 * Lz
    c = ps.periodic_oseen(x2, ps.SlabSplit(H, Lx, Lz, 0.4))
    assert np.abs(a - c).max() < 1e-10 * scale


def test_mean_flow_of_a_net_force() -> None:
    """The k = 0 term: a force F_x on each sphere of a cell (nothing else) gives the
    lattice the mean flow F y_<(H − y_>)/(H A) per sphere between walls at rest — the
    in-plane average of the periodic kernel over one source's images (exact, Poisson)."""
    H, Lx, Lz = 10.0, 12.0, 8.0
    y, y0 = 3.0, 6.5
    src = np.array([0.0, y0, 0.0])
    # average the field over a fine grid of one period at height y
    nx, nz = 48, 32
    gx, gz = np.meshgrid((np.arange(nx) + 0.5) * Lx / nx, (np.arange(nz) + 0.5) * Lz / nz)
    pts = np.column_stack([gx.ravel(), np.full(gx.size, y), gz.ravel()])
    sp = ps.SlabSplit(H, Lx, Lz, 0.8)
    P = ps.periodic_oseen(np.vstack([src, pts]), sp)
    uxx = P[3::3, 0]
    # the grid average of a smooth periodic field is its k = 0 coefficient (trapezoid rule
    # is spectrally accurate; the near-singular part is ~1 a away from every grid point)
    assert np.mean(uxx) == pytest.approx(y * (H - y0) / (H * Lx * Lz), rel=2e-3)


def test_momentum_balance_of_pulled_bodies() -> None:
    """The two walls take the net force on the fluid (exact)."""
    w = sd.Walls(gap=16.0, speed=1.0, model="plane", length=24.0, depth=8.0)
    s = sd.System(fibers=[sd.Fiber(3, (5.0, 5.0), 0.3, force=(0.4, 0.0))],
                  spheres=[sd.Sphere((15.0, 9.0), force=(0.1, -0.2))], walls=w)
    st = sd.solve(s)
    base = 2.0 * w.speed * w.area / w.gap
    assert (st.wall_force[0, 0] - base) + (st.wall_force[1, 0] + base) == pytest.approx(0.5,
                                                                                        abs=1e-10)


def test_empty_cell_is_couette() -> None:
    st = sd.solve(sd.System(walls=sd.Walls(gap=16.0, model="plane", length=24.0)))
    assert st.viscosity == pytest.approx(1.0, abs=1e-14)
    assert st.viscosity_stresslet == pytest.approx(1.0, abs=1e-14)


def test_centres_must_be_between_the_planes() -> None:
    with pytest.raises(ValueError, match="strictly between the planes"):
        ps.periodic_rpb(np.array([[0.0, 12.0, 0.0]]), 10.0, 20.0, 8.0)


def test_split_choice_is_sane() -> None:
    sp = ps.choose_split(40.0, 80.0, 8.0)
    assert 0.1 < sp.w < 4.0 and sp.rho_c == pytest.approx(2 * sp.c / sp.w)
    assert sp.k_max >= -math.log(sp.tol) / 40.0


@pytest.mark.parametrize("mono", [True, False])
def test_nearest_image_rpb_two_ways(mono: bool) -> None:
    """The threaded nearest-image kernel and the copies of the unbounded-plane kernels
    give the same matrix (two codes, one definition)."""
    from sd.bodies.rigid import active_index

    rng = np.random.default_rng(0)
    n, H, Lx, Lz = 30, 10.0, 20.0, 8.0
    x = np.column_stack([rng.uniform(-5, 25, n), rng.uniform(1.1, 8.9, n),
                         np.zeros(n) if mono else rng.uniform(0, 8, n)])
    c = active_index(n, True) if mono else None
    a = ps.periodic_rpb(x, H, Lx, Lz, c, kernel=True)
    b = ps.periodic_rpb(x, H, Lx, Lz, c, kernel=False)
    assert np.abs(a - b).max() < 1e-12 * np.abs(a).max()


# ------------------------------------------------------------------ the per-cell table
def _monolayer(H: float, Lx: float, Lz: float, n: int, seed: int) -> np.ndarray:
    walls = sd.Walls(gap=H, model="plane", length=Lx, depth=Lz)
    return sd.random_suspension(walls=walls, aspect_ratio=1, n_spheres=n,
                                seed=seed).sphere_positions()


def test_table_matches_the_pair_sums_and_keeps_the_symmetries() -> None:
    """The tabulated Q of a monolayer equals the Ewald pair sums (a different evaluation of
    the same lattice sum) to its interpolation error (O(h⁸), measured 2e-8 × 1/6π at the
    default step: 1e-7 leaves a margin, a wrong sign or image is ≥ 1e-4); it is exactly
    reciprocal (Q = Qᵀ), its xz, yz blocks vanish (z → −z), and an x-reflection of the
    configuration flips exactly the odd xy, yx components."""
    H, Lx, Lz = 12.0, 30.0, 6.0
    x = _monolayer(H, Lx, Lz, 20, 2)
    sp = ps.choose_split(H, Lx, Lz)
    Qt = ps.remainder(x, sp, "table")
    Qe = ps.remainder(x, sp, "ewald")
    assert np.abs(Qt - Qe).max() * 6 * math.pi < 1e-7
    assert np.array_equal(Qt, Qt.T)
    assert np.abs(Qt[0::3, 2::3]).max() == 0.0 and np.abs(Qt[1::3, 2::3]).max() == 0.0
    xr = x.copy()
    xr[:, 0] = Lx - xr[:, 0]
    Qr = ps.remainder(xr, sp, "table")
    S = np.tile([-1.0, 1.0, 1.0], x.shape[0])
    assert np.abs(Qr - S[:, None] * Qt * S[None, :]).max() < 1e-15


def test_auto_method_and_bad_requests() -> None:
    """auto: the table for a monolayer of ≥ TABLE_MIN_SPHERES spheres, the pair sums
    otherwise (and for a non-monolayer); a table of a 3-D configuration or an unknown method
    is refused with a message that says what to use."""
    sp = ps.choose_split(10.0, 40.0, 8.0)
    x = _monolayer(10.0, 40.0, 8.0, 8, 1)
    assert np.array_equal(ps.remainder(x, sp), ps.remainder(x, sp, "ewald"))
    x3 = x.copy()
    x3[0, 2] += 0.5
    with pytest.raises(ValueError, match="method='ewald'"):
        ps.remainder(x3, sp, "table")
    with pytest.raises(ValueError, match="method must be one of"):
        ps.remainder(x, sp, "fast")
    from sd.farfield import periodic_table as pt

    with pytest.raises(ValueError, match="table step must be > 0"):
        pt.monolayer_table(sp, 0.0)
    assert ps.TABLE_MIN_SPHERES >= 2


def test_solve_with_the_table_equals_the_pair_sums() -> None:
    """The solver's result through the table path equals the pair-sum path to the table's
    error (one solve of a monolayer suspension; the boundary model's ``method``)."""
    walls = sd.Walls(gap=12.0, model="plane", length=30.0, depth=6.0)
    s = sd.random_suspension(walls=walls, aspect_ratio=2, areal_fraction=0.2, seed=6)
    out = {}
    for method in ("table", "ewald"):
        # the resolved model with its method swapped (no System field selects it)
        object.__setattr__(s, "_boundary", dataclasses.replace(s.boundary, method=method))
        out[method] = sd.solve(s)
    a, b = out["table"].body_velocity, out["ewald"].body_velocity
    assert np.abs(a - b).max() < 1e-6 * np.abs(b).max()


def test_total_normal_force_on_the_walls_is_the_bodies_push() -> None:
    """Periodic planes: both walls together take the bodies' net normal force (momentum
    balance per cell, exact); per wall it is NaN; isolated planes do not report it."""
    wb = sd.Walls(gap=20.0, speed=1.0, model="plane", length=40.0, depth=8.0)
    pushed = sd.System(fibers=[sd.Fiber(4, (10.0, 6.0), 0.4, force=(0.0, 0.3))],
                       spheres=[sd.Sphere((25.0, 12.0), force=(0.1, -0.05))], walls=wb)
    st = sd.solve(pushed)
    # exact up to the body balance's solve residual (measured 2e-10: the lubricated
    # resistance's condition number times round-off)
    assert st.wall_normal_force_total == pytest.approx(0.25, abs=1e-8)
    assert np.isnan(st.wall_force[:, 1]).all()
    iso = sd.Walls(gap=20.0, speed=1.0, model="plane")
    st_i = sd.solve(dataclasses.replace(pushed, walls=iso))
    assert st_i.wall_normal_force_total is None
