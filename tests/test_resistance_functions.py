"""Two-sphere resistance functions (sd.nearfield.resistance_functions) vs published tables and
exact forms.

References: shared tables two_sphere_resistance_equal_A.csv (Townsend 2023 near-contact forms
for s <= 2.01; Wilson 2013 Lamb's-solution code for s >= 2.025) and _B.csv (JO 1984 series via
libstokes).  Every table check evaluates the solver path (resistance_scalars_array); table
entries are set aside only on the word of reference.bispherical (exact A, B, C functions; the
direct sd-vs-exact comparison is in tests/test_bispherical.py).
"""

from __future__ import annotations

import numpy as np
import pytest

from reference.two_sphere import load_table
from sd.nearfield import resistance_functions as rf

A = "two_sphere_resistance_equal_A.csv"
B = "two_sphere_resistance_equal_B.csv"
# Absolute floor of the relative error: the tables' own near-contact accuracy is ~1e-4
# absolute (their contact constants come from 100-200-term sums that differ by up to 5e-4
# for X^M; several functions cross zero, e.g. Y^M_12 near s = 2.001, Y^H_11 near 2.12).
FLOOR = 0.1


def _err(value: np.ndarray, ref: np.ndarray) -> np.ndarray:
    return np.abs(value - ref) / np.maximum(np.abs(ref), FLOOR)


def test_lamb_rows_of_table_A_away_from_contact():
    """Table A rows 2.2 <= s <= 4 (Lamb's solution, stated tol 1e-8) vs the solver path.

    Away from contact both are converged far below the 1e-3 requirement: 2e-5 (measured
    <= 1.3e-7), Z^M 1e-4 (measured 5.4e-5 at s = 2.2, where tables A and B themselves
    differ by 3.8e-5 for Z^M_12 and 1.2e-4 for Y^M_12).  Rows closer to contact are checked,
    entry by entry, in test_table_entries_checked.
    """
    tab = load_table(A)
    m = (tab["s"] >= 2.2 - 1e-9) & (tab["s"] <= 4.0 + 1e-9)
    me = rf.resistance_scalars_array(tab["s"][m])
    ref = np.column_stack([tab[n][m] for n in rf.NAMES])
    e2 = _err(me, ref).max(axis=0)
    assert e2[:20].max() < 2e-5 and e2[20:].max() < 1e-4


@pytest.fixture(scope="module")
def entries() -> dict:
    """Table entries classified without sd (benchmarks.cases.two_sphere.classify_table_entries)."""
    from benchmarks.cases.two_sphere import classify_table_entries

    return classify_table_entries()


@pytest.mark.parametrize("table", ["A", "B"])
def test_table_entries_checked(entries, table):
    """Every *checked* entry of the table vs the solver path, 1e-3 (floored relative).

    Entries are set aside only by reference.bispherical (A, B, C functions: the table deviates
    from the exact solution by > 1e-3) or, for G, H, M (no exact solution), left unverified
    where tables A and B do not agree to 1e-4 = TOL/10 (see classify_table_entries).  This
    replaces the previous B_DISPUTED list, which rested on sd's own image series.
    """
    d = entries[table]
    for name in rf.NAMES:
        ok = d["status"][name] == "checked"
        assert ok.sum() >= 4, name  # the check must not be emptied (Y^M_12 in B: 4 rows)
        e = d["sd_err"][name][ok]
        assert e.max() < 1e-3, (name, d["s"][ok][np.argmax(e)], e.max())


def test_set_aside_entries_are_off_the_exact_solution(entries):
    """The set-aside A, B, C entries: bispherical says the table is off by > 1e-3 there, and
    the solver is much closer to the exact value than the table (so setting them aside hides
    no sd error).  They are table A's near-contact asymptotic rows (s = 2.005-2.02, O(xi)
    terms dropped) and table B's X^C_12 (s = 2.001) and Y^C_12 (s <= 2.05)."""
    from benchmarks.cases.two_sphere import EXACT_NAMES, SET_ASIDE

    n_aside = 0
    for d in entries.values():
        for name in EXACT_NAMES:
            aside = d["status"][name] == SET_ASIDE
            n_aside += int(aside.sum())
            for i in np.flatnonzero(aside):
                ex = d["exact"][i][name]
                assert abs(d["sd"][name][i] - ex) < 0.1 * abs(d["table"][name][i] - ex), name
    assert n_aside > 0
    b = entries["B"]
    assert set(b["s"][b["status"]["XC12"] != "checked"]) == {2.001}
    assert set(b["s"][b["status"]["YC12"] != "checked"]) == {2.001, 2.005, 2.01, 2.02, 2.05}


def test_unverified_stresslet_entries_are_reported(entries):
    """G, H, M entries the two tables do not confirm (to TOL/10): unverified, reported as info.

    E.g. Y^M_12 at s <= 2.2 (A and B differ by up to 1.2e-2 near contact, 1.2e-4 at 2.2),
    Z^M_12 at s = 2.025 (A only; A and B disagree on both sides), the rows below s = 2.001
    (table A only), and s = 2.005 where A and B agree to 7e-4-9e-4 but sd differs from both
    by 1.2e-3 (Y^G_12, Y^H_11) to 2.4e-3 (Z^M_12) -- there the tables' A, B, C entries are
    off the exact solution by up to 1.3e-3, so their agreement does not certify 1e-3.
    All unverified entries lie at s <= 2.4.
    """
    from benchmarks.cases.two_sphere import UNVERIFIED

    unverified = {}
    for key, d in entries.items():
        for name in rf.NAMES[10:]:
            bad = d["status"][name] == UNVERIFIED
            assert np.all(np.isfinite(d["sd_err"][name][bad]))
            if bad.any():
                unverified[(key, name)] = d["s"][bad].tolist()
    assert 2.1 in unverified[("B", "YM12")] and 2.025 in unverified[("A", "ZM12")]
    assert 2.005 in unverified[("B", "ZM12")]
    assert all(s <= 2.4 + 1e-9 for v in unverified.values() for s in v)


def test_contact_xc_closed_form():
    """X^C at contact: zeta(3, 1/2)/8 = 7 zeta(3)/8 and -zeta(3)/8 (JO 1984 eq 6.x).

    Solver path at xi = 1e-6: the next term (1/8) xi log(1/xi) is 1.7e-6, the series
    truncation ~2e-6, hence 5e-6.  The stored contact constants must agree too.
    """
    z3 = 1.2020569031595942
    v = rf.resistance_scalars(2.000001)
    assert abs(v[6] - 7 * z3 / 8) < 5e-6 and abs(v[7] + z3 / 8) < 5e-6
    c = rf.contact_constants()
    assert abs(c[6] - 7 * z3 / 8) < 5e-6 and abs(c[7] + z3 / 8) < 5e-6


def test_series_low_orders_closed_form():
    """Leading far-field coefficients (JO 1984; Kim & Karrila Table 11.x), exact rationals:
    X^A_11 = 1 + 9/4 t^2/4..., i.e. X^A_11 = 1 + (9/4) s^-2 ... in t = 2/s: c2 = 9/16;
    X^A_12 = -(3/2) s^-1 -> c1 = 3/4 with sign -1; Y^A_12 = -(3/4) s^-1 -> c1 = 3/8."""
    c = rf.coefficients()
    assert c[0, 2] == pytest.approx(9 / 16, abs=1e-14)
    assert c[1, 1] == pytest.approx(3 / 4, abs=1e-14)
    assert c[3, 1] == pytest.approx(3 / 8, abs=1e-14)
    assert c[6, 0] == 1.0 and c[7, 3] == pytest.approx(-1 / 8, abs=1e-14)  # XC12 = -s^-3


def test_join_is_seamless():
    """Singular-subtracted and plain series agree at the switch point to rounding."""
    assert rf.join_error() < 1e-12


def test_truncation_converged():
    """Contact constants with 150 vs 200 terms: changes < 2e-4 (the documented truncation)."""
    d = np.abs(rf.contact_constants(150) - rf.contact_constants(200))
    assert d.max() < 2e-4


def test_numba_kernel_matches_wrapper():
    """The njit kernel used by the pair loops equals the vectorised wrapper."""
    c, r, h = rf.kernel_tables()
    out = np.empty(22)
    for s in (2.0005, 2.3, 3.7):
        rf.eval_scalars(s, c, r, h, out)
        assert np.array_equal(out, rf.resistance_scalars(s))
