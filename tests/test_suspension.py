"""Random suspensions (sd.random_suspension): seeded, non-overlapping, at the asked fraction."""

from __future__ import annotations

import math

import numpy as np
import pytest

import sd
from sd.bodies.suspension import areal_fraction, cell_area

WALLS = sd.Walls(gap=20.0, speed=1.0, length=40.0)


def _min_distance(system: sd.System) -> float:
    """Smallest centre distance between spheres of different bodies (minimum image)."""
    x = system.sphere_positions()[:, :2]
    body = system.body_of_sphere()
    L = system.cell[:2]
    d = x[:, None, :] - x[None, :, :]
    d[..., 0] -= L[0] * np.round(d[..., 0] / L[0])
    if system.box is not None:
        d[..., 1] -= L[1] * np.round(d[..., 1] / L[1])
    r = np.sqrt((d**2).sum(-1))
    r[body[:, None] == body[None, :]] = np.inf
    return float(r.min())


def test_same_seed_same_configuration() -> None:
    """Reproducibility is the point of a seed: equal seeds give bit-equal systems, another
    seed gives another configuration."""
    a = sd.random_suspension(walls=WALLS, aspect_ratio=4, areal_fraction=0.1, seed=7)
    b = sd.random_suspension(walls=WALLS, aspect_ratio=4, areal_fraction=0.1, seed=7)
    c = sd.random_suspension(walls=WALLS, aspect_ratio=4, areal_fraction=0.1, seed=8)
    assert np.array_equal(a.body_centers(), b.body_centers())
    assert np.array_equal(a.body_angles(), b.body_angles())
    assert not np.array_equal(a.body_centers(), c.body_centers())


@pytest.mark.parametrize("ar, phi", [(4, 0.2), (1, 0.3), (6, 0.1)])
def test_no_overlap_inside_gap_at_requested_fraction(ar: int, phi: float) -> None:
    """Every surface gap >= margin (1e-9 slack for the round-off of rebuilding sphere
    centres from centroid + angle), every centre >= 1 + margin from the planes, and phi
    within half a body of the request (counts are whole bodies)."""
    margin = 0.05
    s = sd.random_suspension(walls=WALLS, aspect_ratio=ar, areal_fraction=phi, seed=3,
                             margin=margin)
    y = s.sphere_positions()[:, 1]
    assert y.min() >= 1 + margin - 1e-9 and y.max() <= WALLS.gap - 1 - margin + 1e-9
    assert _min_distance(s) >= 2 + margin - 1e-9
    got = areal_fraction(s)
    assert abs(got - phi) <= 0.5 * ar * math.pi / cell_area(WALLS, None) + 1e-12
    assert (len(s.fibers) == 0) == (ar == 1)  # aspect_ratio 1 means free spheres


def test_areal_fraction_definition() -> None:
    """phi = N_I pi / (H Lx) with N_I counting fiber spheres and free spheres (paper eq 12),
    wall spheres excluded: checked on a hand-counted mixture (exact arithmetic)."""
    s = sd.random_suspension(walls=WALLS, n_fibers=3, aspect_ratio=5, n_spheres=4, seed=1)
    assert len(s.fibers) == 3 and len(s.spheres) == 4
    assert areal_fraction(s) == pytest.approx((3 * 5 + 4) * math.pi / (20.0 * 40.0), rel=1e-15)


def test_counts_from_fraction_and_fibers() -> None:
    """With n_fibers and areal_fraction, free spheres fill the rest (rounded to a sphere)."""
    s = sd.random_suspension(walls=WALLS, n_fibers=4, aspect_ratio=4, areal_fraction=0.15,
                             seed=2)
    target = 0.15 * 800.0 / math.pi
    assert len(s.fibers) == 4 and len(s.spheres) == round(target - 16)


def test_unreachable_fraction_names_phi_and_reachable_maximum() -> None:
    """phi = 0.6 exceeds random sequential placement's jamming (~0.55 for discs in the
    plane, less with walls and a margin): the error names the request and the phi the
    placement reached, which must lie between a loose 0.3 and the request."""
    small = sd.Walls(gap=10.0, speed=1.0, length=16.0)
    with pytest.raises(ValueError, match=r"phi = 0\.6.*out of reach") as ei:
        sd.random_suspension(walls=small, aspect_ratio=1, areal_fraction=0.6, seed=0,
                             max_attempts=2000)
    msg = str(ei.value)
    assert "reachable maximum" in msg
    reached = float(msg.split("at phi = ")[1].split(" ")[0])
    assert 0.3 < reached < 0.6


def test_periodic_box_monolayer() -> None:
    """walls=None with a box: periodic in x and y, no overlap with the minimum image in
    both directions, phi against lx*ly."""
    box = sd.Box(30.0, 30.0, 12.0)
    s = sd.random_suspension(box=box, n_fibers=6, aspect_ratio=4, n_spheres=30, seed=5)
    assert s.walls is None and s.box == box
    assert _min_distance(s) >= 2.05 - 1e-9
    assert areal_fraction(s) == pytest.approx((24 + 30) * math.pi / 900.0, rel=1e-15)


def test_orientations_uniform() -> None:
    """Angles uniform in [0, pi): the mean of cos 2theta over 200 fibers has standard
    deviation sqrt(1/2/200) = 0.05; the bound 0.2 is 4 sigma."""
    box = sd.Box(120.0, 120.0, 12.0)
    s = sd.random_suspension(box=box, n_fibers=200, aspect_ratio=3, seed=11)
    th = s.body_angles()
    assert np.all((th >= 0) & (th < math.pi))
    assert abs(np.cos(2 * th).mean()) < 0.2


def test_system_kwargs_forwarded() -> None:
    """Extra keywords reach sd.System (here the repulsion and min_gap)."""
    rep = sd.Repulsion(F0=0.02, tau=50.0, walls=True)
    s = sd.random_suspension(walls=WALLS, n_spheres=10, seed=1, repulsion=rep, min_gap=0.1)
    assert s.repulsion == rep and s.min_gap == 0.1
    assert _min_distance(s) >= 2.1  # margin raised to min_gap


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({}, "exactly one of walls"),
        ({"walls": WALLS, "box": sd.Box(30, 30, 12), "n_spheres": 2}, "exactly one of walls"),
        ({"walls": WALLS, "aspect_ratio": 0, "n_spheres": 2}, "aspect_ratio"),
        ({"walls": WALLS, "n_fibers": 1, "n_spheres": 1, "areal_fraction": 0.1}, "at most two"),
        ({"walls": WALLS, "areal_fraction": 1.5}, "areal_fraction"),
        ({"walls": WALLS, "n_fibers": 2, "aspect_ratio": 1}, "aspect_ratio >= 2"),
        ({"walls": WALLS, "n_spheres": 2, "seed": -1}, "seed"),
        ({"walls": WALLS, "n_fibers": 1, "aspect_ratio": 30}, "does not fit"),
    ],
)
def test_bad_arguments(kwargs: dict, match: str) -> None:
    """Bad input is a ValueError naming the argument, before any placement."""
    with pytest.raises(ValueError, match=match):
        sd.random_suspension(**kwargs)
