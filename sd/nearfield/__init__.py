"""The near field: the exact two-sphere resistance functions, the pairwise lubrication
correction R2B − R2B∞ (Jeffrey & Onishi 1984; Townsend 2023) and the exact sphere–plane
resistance (Brenner 1961; Goldman, Cox & Brenner 1967)."""
