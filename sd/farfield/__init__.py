"""The far field: the FTS mobility M∞ of spheres, unbounded (Rotne–Prager / Durlofsky,
Brady & Bossis 1987), Ewald-summed in a periodic cell (Beenakker 1986), above one plane
(Rotne–Prager–Blake, Swan & Brady 2007) and the two-plane slab residual."""
