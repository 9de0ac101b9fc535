"""Dense linear algebra of the solver, with BLAS threading matched to the size.

Measured on the 2-core target machine: OpenBLAS's worker threads wake, spin and
compete with numba's kernels; for matrices of a few hundred rows a threaded
Cholesky was 10–100× *slower* than a single-threaded one (15 ms instead of 0.1 ms
for 24×24 under load).  Below ``THREADED_MIN_SIZE`` rows the BLAS is limited to
one thread; above it the BLAS keeps its own setting (``SDFIBER_BLAS_THREADS``
overrides both).
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator

import numba
import numpy as np
import scipy.linalg as sla
from threadpoolctl import ThreadpoolController

__all__ = [
    "THREADED_MIN_SIZE",
    "blas_threads",
    "spd_factor_solve",
    "spd_inverse",
    "spd_solve",
]

#: Matrices with fewer rows than this use a single BLAS thread.
THREADED_MIN_SIZE = 2000

_CONTROLLER: ThreadpoolController | None = None


@contextlib.contextmanager
def blas_threads(n_rows: int) -> Iterator[None]:
    """Context limiting BLAS threads for a dense operation on ``n_rows`` rows."""
    global _CONTROLLER
    env = os.environ.get("SDFIBER_BLAS_THREADS")
    limit: int | None
    if env:
        limit = max(1, int(env))
    else:
        limit = 1 if n_rows < THREADED_MIN_SIZE else None
    if limit is None:
        yield
        return
    if _CONTROLLER is None:
        _CONTROLLER = ThreadpoolController()
    with _CONTROLLER.limit(limits=limit, user_api="blas"):
        yield


def spd_inverse(M: np.ndarray) -> np.ndarray:
    """Inverse of a symmetric positive definite matrix by Cholesky (LAPACK potrf/potri).

    About n³ flops, a third of a general inverse; raises ``numpy.linalg.LinAlgError``
    if M is not positive definite (e.g. overlapping spheres).
    """
    with blas_threads(M.shape[0]):
        c, info = sla.lapack.dpotrf(M, lower=False, clean=False, overwrite_a=False)
        if info != 0:
            raise np.linalg.LinAlgError(
                f"mobility matrix not positive definite (potrf info={info})"
            )
        inv, info = sla.lapack.dpotri(c, lower=False, overwrite_c=True)
    if info != 0:
        raise np.linalg.LinAlgError(f"potri failed (info={info})")
    _mirror_upper(inv)
    return inv


@numba.njit(cache=True)
def _mirror_upper(a: np.ndarray) -> None:
    """Copy the upper triangle onto the lower one in place (potri fills only the upper)."""
    n = a.shape[0]
    for i in range(n):
        for j in range(i):
            a[i, j] = a[j, i]


def spd_factor_solve(M: np.ndarray, B: np.ndarray) -> np.ndarray:
    """M⁻¹ B for symmetric positive definite M by one Cholesky factorisation."""
    with blas_threads(M.shape[0]):
        c = sla.cho_factor(M, lower=False, check_finite=False)
        return sla.cho_solve(c, B, check_finite=False)


def spd_solve(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Solve A x = b for symmetric positive definite A."""
    with blas_threads(A.shape[0]):
        return sla.solve(A, b, assume_a="pos", check_finite=False)
