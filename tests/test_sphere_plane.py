"""sd.nearfield.sphere_plane (exact sphere-wall resistance) vs references independent of its code.

The published table reference/data/sphere_wall_resistance_GCB1967.csv (GCB 1967 I and II;
Brenner 1961), the method-of-reflections far fields, the lubrication asymptotes, and two
internal consistency checks that can fail: truncation convergence and the reciprocal theorem
(force on a rotating sphere = torque on a translating one, from different solves).
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from sd.nearfield import sphere_plane as sp

CSV = Path(__file__).resolve().parents[1] / "reference" / "data" / (
    "sphere_wall_resistance_GCB1967.csv"
)


def _rows() -> tuple[list[str], np.ndarray]:
    with CSV.open() as f:
        lines = [ln for ln in f if not ln.startswith("#")]
    reader = csv.reader(lines)
    head = next(reader)
    data = [[float(x) if x not in ("", "inf") else (np.inf if x == "inf" else np.nan)
             for x in r] for r in reader if r]
    return head, np.array(data)


@pytest.fixture(scope="module")
def table():
    head, data = _rows()
    data = data[np.isfinite(data[:, 0])]
    # GCB tabulate at alpha = 3, 2, 1.5, 1, 0.5, 0.3, 0.1, 0.08 (h = cosh alpha); the printed
    # h is rounded (1.0453 for cosh 0.3 = 1.045339 shifts Ft by 5e-4), so use h = cosh(alpha).
    alpha = np.round(np.arccosh(data[:, 0]), 2)
    delta = np.cosh(alpha) - 1.0
    return head, data, delta, sp.exact(delta)


def test_gcb_part1_and_fs_columns(table):
    """Ft, Tt, Fr, Tr (GCB I) and Fs (GCB II), 4-5 significant digits: relative 1e-4.

    A wrong sign, normalisation (6 pi vs 8 pi, h in Fs) or boundary condition shows up at the
    1e-2 level or worse; measured max relative error 5.8e-5 (Fs), 3.9e-5 (Ft).
    """
    head, data, _, me = table
    for j, name in enumerate(("Ft", "Tt", "Fr", "Tr", "Fs")):
        ref = data[:, head.index(name)]
        np.testing.assert_allclose(me[:, j], ref, rtol=1e-4, err_msg=name)


def test_gcb_part2_torque(table):
    """Ts (GCB II as transcribed): absolute 5e-5.

    Our Ts is below the table by 1-4e-5 in four rows (e.g. 0.999826 vs 0.99981 at h = 10.07),
    i.e. 2-4 units of the last printed digit, while Fs (same solve) matches to all digits and
    the large-h limit 1 - 3/16 h^-3 holds; we attribute it to GCB's 1967 truncation.
    A real bug (rotation part of the shear boundary condition) would be >= 1e-3.
    """
    head, data, _, me = table
    ref = data[:, head.index("Ts")]
    assert np.max(np.abs(me[:, 5] - ref)) < 5e-5


def test_brenner_normal_column(table):
    """Fn vs Brenner's eq 2.19 summed (8 digits): relative 2e-7; vs his Table 1: 1e-5.

    The table column differs from the series itself by 8e-6 at h = 3.7622 (typo in the
    source or the transcription); a wrong term of the series would be >= 1e-3.
    """
    head, data, _, me = table
    ser = data[:, head.index("Brenner_lambda_series_computed")]
    np.testing.assert_allclose(me[:, 6], ser, rtol=2e-7)
    tab = data[:, head.index("Brenner61_table")]
    ok = np.isfinite(tab)
    np.testing.assert_allclose(me[ok, 6], tab[ok], rtol=1e-5)


def test_far_field_limits():
    """Large gaps: Faxen (Ft) to 1e-7 relative at h >= 21 (error O(h^-6)); Brenner's
    1 + 9/8 h^-1 + (9/8)^2 h^-2 (Fn) to 2 h^-3; Tr = -1 - 5/16 h^-3 and Cn = 1 + 1/8 h^-3
    to 2% of the h^-3 term; Tt ~ 3/32 h^-4 to 5%.  Catches wrong coefficients in the
    image terms (e.g. a 1/2 in the rotlet image would fail Tr by 100%)."""
    d = np.array([20.0, 50.0, 100.0])
    h = 1 + d
    r = 1 / h
    me = sp.exact(d, include_cn=True)
    faxen = -1 / (1 - 9 / 16 * r + r**3 / 8 - 45 / 256 * r**4 - r**5 / 16)
    np.testing.assert_allclose(me[:, 0], faxen, rtol=1e-7)
    assert np.all(np.abs(me[:, 6] - (1 + 9 / 8 * r + (9 / 8 * r) ** 2)) < 2 * r**3)
    np.testing.assert_allclose((me[:, 3] + 1) * h**3, -5 / 16, rtol=2e-2)
    np.testing.assert_allclose((me[:, 7] - 1) * h**3, 1 / 8, rtol=2e-2)
    np.testing.assert_allclose(me[:, 1] * h**4, 3 / 32, rtol=5e-2)
    # the far-field branch of resistance() joins the exact values at DELTA_MAX
    ff = sp.far_field(d)
    assert np.max(np.abs(ff - me) / np.maximum(np.abs(me), 1)) < 3e-5
    assert np.max(np.abs(ff[1] - me[1]) / np.maximum(np.abs(me[1]), 1)) < 1e-7


def test_contact_asymptotes():
    """delta = 1e-4: regular parts vs the published constants (GCB I eqs 2.65, 3.13; Fs, Ts
    GCB II; Cox & Brenner for Fn) within 0.012 (GCB's constants are fits to a few
    bispherical values: ours differ by 4.5e-3 (Ft) .. 1.1e-2 (Tr)), and vs this module's
    own CONTACT within O(delta ln delta) = 1e-3.  A wrong log coefficient would fail by
    > 0.05 (it is multiplied by ln 1e-4 = -9.2)."""
    d = 1e-4
    me = sp.exact([d])[0]
    reg = me - sp.LOG_COEF[:7] * np.log(d)
    reg[6] -= 1 / d
    for j, name in enumerate(sp.NAMES):
        assert abs(reg[j] - sp.CONTACT_GCB[name]) < 1.2e-2, name
        assert abs(reg[j] - sp.CONTACT[name]) < 1e-3, name


@pytest.mark.parametrize("delta", [1e-4, 1e-3, 1e-2, 1.0, 10.0])
def test_truncation_convergence(delta):
    """N(delta) and 2 N(delta) terms agree to 1e-8 (relative to max(|F|, 1)): the default
    truncation is converged; a too-small N at small gaps fails by 1e-5 .. 1e-2."""
    a = sp.exact_m1(delta)
    b = sp.exact_m1(delta, 2 * sp.n_terms(delta))
    assert np.max(np.abs(a - b) / np.maximum(np.abs(b), 1.0)) < 1e-8


@pytest.mark.parametrize("delta", [1e-4, 1e-2, 0.5, 5.0])
def test_reciprocity(delta):
    """6 Fr = 8 Tt (F = 6 pi a^2 Omega Fr, T = 8 pi a^2 U Tt): Fr comes from the rotation
    solve's force, Tt from the translation solve's torque, i.e. from different right-hand
    sides and different post-processing (monopole vs antisymmetric dipole): 1e-7 relative."""
    v = sp.exact_m1(delta)
    np.testing.assert_allclose(6 * v[2], 8 * v[1], rtol=1e-7)


def test_table_vs_exact():
    """Spline table vs the exact evaluator at random mid-node gaps: < 1e-6 (measured 8e-8);
    plus the shape/order contract of resistance()."""
    assert sp.table_interpolation_error(n_check=25) < 1e-6
    d = np.geomspace(1e-6, 1e3, 100)
    out = sp.resistance(d)
    assert out.shape == (100, 7) and np.all(np.isfinite(out))
    assert sp.resistance(d, include_cn=True).shape == (100, 8)
    # below DELTA_MIN the fitted contact form vs exact at 3e-6 (exact itself good to ~1e-6)
    e = sp.exact([3e-6])[0]
    assert np.max(np.abs(sp.resistance([3e-6])[0] - e) / np.maximum(np.abs(e), 1)) < 3e-6


def test_bad_input():
    with pytest.raises(ValueError, match="delta"):
        sp.resistance([0.1, -1.0])
    with pytest.raises(ValueError, match="delta"):
        sp.exact_m1(0.0)
