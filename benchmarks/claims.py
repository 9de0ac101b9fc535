"""The paper's claims, every one of section 3 and the conclusions, in one catalog.

Each entry names a claim of the source paper (``../shared/paper``: SD of short fibers
in bounded shear), the figure it rests on, and where sdfiber tests it.  A case that
tests a claim returns a :func:`benchmarks.registry.claim_metric` whose ``claim_id`` is
the entry's ``id`` and whose ``cell`` says in which cell it was measured (the paper's
row walls, smooth planes, a bulk Lees–Edwards cell, unbounded shear); the metric checks
the *recorded* outcome, so a change of outcome fails the run and must be re-argued.

The runner writes the catalog into ``results.json`` (``paper_claims``) so that the
report can list every claim, tested or not, without importing the harness.

``untestable`` gives the reason for a claim no run can decide (e.g. data the paper
does not show); ``suite`` the smallest suite whose cases test it.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any


@dataclass(frozen=True)
class Claim:
    """One claim of the paper (see the module docstring)."""

    id: str
    figure: str
    section: str
    text: str
    cases: tuple[str, ...] = ()
    suite: str = "standard"
    untestable: str = ""

    def to_json(self) -> dict[str, Any]:
        """The catalog record written into ``results.json``."""
        d = asdict(self)
        d["cases"] = list(self.cases)
        return d


WALL = ("wall_study", "wall_models")

CLAIMS: tuple[Claim, ...] = (
    Claim("far-jeffery", "Fig 3", "3.1",
          "Far from the walls (very large gap) the period matches Jeffery's orbit with the "
          "Harris-Pitman r_e = 1.14 a_r^0.844.", ("jeffery_unbounded", "wall_fiber_far"),
          suite="quick"),
    Claim("near-deviation", "Fig 3", "3.1",
          "Near the wall the period deviates significantly from Jeffery's, more so the "
          "closer the fiber.", WALL),
    Claim("near-aligned", "Fig 3", "3.1, 4",
          "Near the wall the fiber spends longer aligned with the flow (parallel to the "
          "wall).", WALL),
    Claim("period-ar", "Figs 3-4", "3.1, 4",
          "The period of rotation increases with aspect ratio.", WALL, suite="full"),
    Claim("deviation-ar", "Fig 4", "3.1",
          "At a given L/2l the orbit departs further from Jeffery's the larger a_r.", WALL,
          suite="full"),
    Claim("far-discrepancy-ends", "Fig 4", "3.1",
          "Small discrepancies from Jeffery far from the wall come from the Harris-Pitman "
          "r_e being for blunt cylinders while the chains have rounded ends.",
          ("jeffery_unbounded", "fem_period_table"), suite="quick"),
    Claim("period-rise", "Fig 4", "3.1, 4",
          "The period rises for L/2l < 1 and is very close to Jeffery's by L/2l = 2.5, at "
          "the paper's (nominal) shear rate.", WALL),
    Claim("pole-vault", "Fig 5", "3.1, 4",
          "Near the wall the centroid pole-vaults (periodic undulation in y) and the "
          "undulation fades far from the wall.", WALL),
    Claim("pole-vault-ar", "Fig 5", "3.1, 4",
          "Pole vaulting is more apparent for higher aspect ratio fibers.", WALL,
          suite="full"),
    Claim("centroid-period", "Fig 5d", "3.1",
          "The centroid's oscillation period confirms that the rotation period falls "
          "away from the wall.", WALL, suite="full"),
    Claim("lift-ar", "Fig 6", "3.2",
          "The lift F_y on the wall is larger for higher a_r at the same L/2l.", WALL,
          suite="full"),
    Claim("lift-angle", "Fig 6", "3.2",
          "F_y is least at θ = 0° and 90° and largest near θ = 60° (slightly below 60° for "
          "higher a_r).", WALL),
    Claim("torque-45", "Fig 7", "3.2",
          "|T_z| on the wall is largest at θ = 45°.", WALL),
    Claim("torque-zero-ends", "Fig 7", "3.2",
          "T_z ≈ 0 at θ = 0° and 90° for a_r = 2, 4 (slightly positive for 6, 8); negative "
          "for most θ.", WALL),
    Claim("eta-angle", "Fig 8a", "3.3",
          "η_r(θ) is largest near 45° and least at 0° and 90°.", WALL),
    Claim("eta-translational", "Fig 8a", "3.3",
          "The viscosity increase comes mainly from the translational friction; the "
          "rotational torque's share is minimal.", (),
          untestable="the paper gives no split and the wall force of a force- and "
          "torque-free fiber has no separate translational and rotational parts"),
    Claim("dilute-periodic", "Fig 8b", "3.3",
          "In the dilute limit η_r(t) is periodic with the rotation period and close to 1 "
          "(Einstein).", ("suspension_consistency",)),
    Claim("spectrum", "—", "3.3",
          "The power spectrum of η_r(t) peaks at the rotation period when dilute and has "
          "many peaks at higher φ.", (),
          untestable="the paper does not show the spectra ('not shown here')"),
    Claim("periodicity-lost", "Fig 9", "3.3, 4",
          "At higher φ the periodicity of η_r(t) is destroyed by fiber-fiber interactions.",
          ("suspension_viscosity_time",)),
    Claim("start-high", "Fig 9", "3.3",
          "At higher φ the fiber η_r starts higher (random start) and falls as fibers align.",
          ("suspension_viscosity_time",)),
    Claim("variance-phi", "Fig 9", "3.3",
          "The variance of η_r(t) grows with φ, and is larger for a_r = 4 than a_r = 2.",
          ("suspension_viscosity_time",)),
    Claim("eta-rises-phi", "Fig 10", "3.3",
          "η_r rises with the areal fraction φ.", ("suspension_viscosity_fraction",)),
    Claim("fibers-above-spheres", "Fig 10", "3.3, 4",
          "At a given φ η_r increases with elongation (fibers above spheres) over a broad "
          "range of φ.", ("suspension_viscosity_fraction", "suspension_consistency")),
    Claim("phi-primary", "Fig 10", "3.3",
          "For low a_r in the dilute to semi-concentrated regime φ matters first and a_r "
          "second.", ("suspension_viscosity_fraction",)),
    Claim("ar-fades", "Fig 10", "3.3",
          "At higher φ the fibers align and the aspect-ratio effect on η_r diminishes.",
          ("suspension_viscosity_fraction",)),
    Claim("wall-effects-ar", "—", "4",
          "Wall effects are more pronounced for higher aspect ratio fibers.", WALL,
          suite="full"),
)

CLAIM_IDS = frozenset(c.id for c in CLAIMS)


def catalog() -> list[dict[str, Any]]:
    """The catalog as JSON records (what the runner writes)."""
    return [c.to_json() for c in CLAIMS]
