"""The near field: the exact two-sphere resistance functions, the pairwise lubrication
correction R2B − R2B∞ (Jeffrey & Onishi 1984; Townsend 2023) and the exact sphere–plane
resistance (Brenner 1961; Goldman, Cox & Brenner 1967)."""

#: Default centre-distance cut-off of the pair corrections (units of a), also
#: ``System.lubrication_cutoff``'s: not 4a, where the second neighbours of a touching chain
#: sit (round-off would keep some of those pairs and drop others; see :class:`sd.System`).
DEFAULT_CUTOFF = 4.5
#: Default floor on the surface gap at which the pair functions are evaluated (units of a).
DEFAULT_FLOOR = 1e-6


def periodic_wrap(x, L):  # noqa: ANN001, ANN201 - numpy arrays; kept import-light
    """Coordinates ``x`` wrapped into [0, L) (per axis when ``L`` is a vector), e.g. for a
    periodic KD-tree: ``np.mod`` of a tiny negative coordinate rounds up to L itself, which
    the tree refuses."""
    import numpy as np

    xw = np.mod(x, L)
    return np.where(xw >= L, 0.0, xw)
