r"""A body's stresslet from its spheres' moments (Batchelor 1970).

The stresslet of a rigid body made of spheres k is the symmetric, traceless first moment of
the traction over its surface; about a point c (the centroid),

    S_b = Σ_k [ S_k + ½ (d_k F_k + F_k d_k) − ⅓ (d_k · F_k) I ],   d_k = x_k − c,

with S_k the sphere's own stresslet and F_k the hydrodynamic force on it (in a rigid fiber
balanced by the constraint forces, whose force dipole so enters the fiber's stress).  One
implementation, used by the solver (``State.body_stresslet``) and by
:func:`sd.runs.observables.body_stresslet`.
"""

from __future__ import annotations

import numpy as np

__all__ = ["body_moment"]


def body_moment(stresslet: np.ndarray, d: np.ndarray, f: np.ndarray, body: np.ndarray,
                n_bodies: int) -> np.ndarray:
    """S_b (n_bodies, 3, 3) from sphere stresslets (N, 3, 3), lever arms d (N, 3) from each
    owner's reference point, hydrodynamic forces f (N, 3) on the spheres, owners ``body``."""
    dip = 0.5 * (d[:, :, None] * f[:, None, :] + f[:, :, None] * d[:, None, :])
    dip -= np.einsum("ki,ki->k", d, f)[:, None, None] / 3.0 * np.eye(3)
    out = np.zeros((n_bodies, 3, 3))
    np.add.at(out, np.asarray(body, dtype=np.int64), stresslet + dip)
    return out
