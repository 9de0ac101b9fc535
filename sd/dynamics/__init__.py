"""Solving and stepping: the one solver path (configuration → body velocities), the time
integrators, the paper's penalty rigidity scheme and the inter-particle forces."""
