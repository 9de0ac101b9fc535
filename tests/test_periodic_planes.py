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
