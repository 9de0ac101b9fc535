"""Scatter of pair blocks into a grand matrix restricted to an active component set."""

from __future__ import annotations

import numba
import numpy as np

from sd.bodies.rigid import active_index

__all__ = ["add_pair_blocks", "apply_pair_blocks", "pair_locations", "position_map",
           "sphere_rows"]


def position_map(size: int, idx: np.ndarray) -> np.ndarray:
    """``where`` (size,) with where[idx[i]] = i and −1 elsewhere (full → active rows)."""
    where = np.full(size, -1, dtype=np.int64)
    where[np.asarray(idx, dtype=np.int64)] = np.arange(len(idx))
    return where


def pair_locations(pairs: np.ndarray, n: int, where: np.ndarray) -> np.ndarray:
    """(npairs, 22) rows of each pair's local [F1,F2,T1,T2,S1,S2] entries (−1: dropped).

    ``where[k]`` is the row in the active matrix of full-layout index k (−1 if
    not kept), see :func:`sd.farfield.mobility.grand_mobility`.
    """
    a = pairs[:, 0:1]
    b = pairs[:, 1:2]
    i3 = np.arange(3)[None, :]
    i5 = np.arange(5)[None, :]
    full = np.hstack([3 * a + i3, 3 * b + i3, 3 * n + 3 * a + i3, 3 * n + 3 * b + i3,
                      6 * n + 5 * a + i5, 6 * n + 5 * b + i5])
    return where[full]


@numba.njit(cache=True)
def add_pair_blocks(R: np.ndarray, loc: np.ndarray, blocks: np.ndarray) -> None:
    """R[loc[k, i], loc[k, j]] += blocks[k, i, j] for kept (≥ 0) locations."""
    for k in range(loc.shape[0]):
        for i in range(22):
            gi = loc[k, i]
            if gi < 0:
                continue
            for j in range(22):
                gj = loc[k, j]
                if gj >= 0:
                    R[gi, gj] += blocks[k, i, j]


def apply_pair_blocks(loc: np.ndarray, blocks: np.ndarray, v: np.ndarray, size: int
                      ) -> np.ndarray:
    """L v for the pair blocks (loc, blocks) without assembling L (one product only)."""
    keep = loc >= 0
    vv = np.where(keep, v[np.maximum(loc, 0)], 0.0)
    out = np.zeros(size)
    np.add.at(out, loc[keep], np.einsum("kij,kj->ki", blocks, vv)[keep])
    return out


def sphere_rows(n: int, i: np.ndarray) -> np.ndarray:
    """Active monolayer rows (U_x, U_y, Ω_z, e1, e2, e3) of spheres ``i`` among n, (..., 6)."""
    where = position_map(11 * n, active_index(n, True))
    i = np.asarray(i)
    return np.stack([where[3 * i], where[3 * i + 1], where[3 * n + 3 * i + 2],
                     where[6 * n + 5 * i], where[6 * n + 5 * i + 1],
                     where[6 * n + 5 * i + 2]], axis=-1)
