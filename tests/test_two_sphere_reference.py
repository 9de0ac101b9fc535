"""reference.two_sphere: independent of sd; checks against closed forms and published values."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from reference import two_sphere as ref


def test_spline_reproduces_table_rows():
    """The log-gap spline passes through the table rows (to rounding)."""
    tab = ref.load_table("two_sphere_resistance_equal_A.csv")
    for name in ("XA11", "YB12", "YM12"):
        m = np.abs(tab["s"] - 2.02) > 1e-9
        v = ref.resistance_function(name, tab["s"][m])
        assert np.max(np.abs(v - tab[name][m]) / np.maximum(np.abs(tab[name][m]), 1.0)) < 1e-12


def test_doublet_log_singularities_cancel():
    """R_r and R_s stay finite as xi -> 0 (the log(1/xi) coefficients cancel exactly)."""
    rr, rs = ref.doublet_coefficients(np.array([2.00001, 2.0001]))
    # a leftover log would change them by c*log(10) ~ O(1); the xi log xi terms give < 1e-2
    assert abs(rr[0] - rr[1]) < 1e-2 and abs(rs[0] - rs[1]) < 1e-2


def test_doublet_contact_limit_converged():
    """Contact extrapolation insensitive to the fit window (< 1e-6 in B)."""
    _, err = ref.doublet_bretherton()
    assert err < 1e-6


def test_doublet_equivalent_aspect_ratio_literature():
    """r_e of a touching doublet ~ 1.98-2.0 (e.g. Nir & Acrivos 1973; Wang et al.); 1% band
    because the literature values are quoted to two-three digits."""
    assert abs(ref.doublet_equivalent_aspect_ratio() - 1.98) < 0.02
    # two formulas of the same B (T = 4π/√(1−B²), r_e = √((1+B)/(1−B))): a consistency
    # check of the two functions, not of the data
    T = ref.doublet_period()
    r_e = ref.doublet_equivalent_aspect_ratio()
    assert math.isclose(T, 2 * math.pi * (r_e + 1 / r_e), rel_tol=1e-12)


def test_batchelor_green_far_field_matches_table():
    """A(s) from the mobility table vs the BG far-field series at s = 4.5: 1e-4 relative
    (the series' next neglected term ~s^-13 ~ 3e-6 of A).

    Code against data: batchelor_green_AB combines the tabulated mobility functions into
    A; the series is BG 1972's.  B is not compared: _bg_far fits its s^-8 coefficient to
    the table at this very s, so B(4.5) would be the table compared with itself."""
    a_tab, _ = ref.batchelor_green_AB(np.array([4.5]))
    a_far, _ = ref._bg_far(np.array([4.5]))
    assert abs(a_tab[0] - a_far[0]) / a_far[0] < 1e-4


def test_batchelor_green_near_contact_trend():
    """A -> 1 at contact (1 - A = O(xi)): A(2.025) within 0.1 of 1, increasing as s -> 2."""
    a, b = ref.batchelor_green_AB(np.array([2.025, 2.05, 2.1]))
    assert 0.9 < a[0] < 1.0 and a[0] > a[1] > a[2]


def test_trajectory_fore_aft_symmetry():
    """Stokes flow reversibility: an open trajectory returns to its upstream offset."""
    t, r = ref.batchelor_green_trajectory(np.array([-8.0, 1.5, 0.0]), 2 * 8 / 1.5, n_out=50)
    assert abs(r[-1, 1] - 1.5) < 2e-4  # far-field offset is reached only as |x| -> inf
    assert np.linalg.norm(r, axis=1).min() > 2.025


def test_missing_data_clear_error(monkeypatch, tmp_path):
    """A missing data folder raises a FileNotFoundError naming the variable to set."""
    monkeypatch.setenv("SDFIBER_REFERENCE_DATA", str(tmp_path))
    monkeypatch.setattr(Path, "exists", lambda self: False)
    try:
        ref.reference_data_dir()
    except FileNotFoundError as exc:
        assert "SDFIBER_REFERENCE_DATA" in str(exc)
    else:
        raise AssertionError("expected FileNotFoundError")
