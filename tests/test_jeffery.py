"""Analytic Jeffery references against independent numerics (solve_ivp, quadrature)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp

from reference import jeffery


@pytest.mark.parametrize("r_e", [1.0, 1.7, 3.5, 8.0])
@pytest.mark.parametrize("theta0", [0.0, 0.4, math.pi / 2, -1.2, 2.9])
def test_closed_form_angle_matches_ode(r_e: float, theta0: float) -> None:
    """Eq 2 (unwrapped) against solve_ivp of eq 1 over more than 3 periods."""
    g = 1.3
    T = jeffery.period(r_e, g)
    t = np.linspace(0.0, 3.3 * T, 400)
    sol = solve_ivp(
        lambda _t, y: jeffery.angular_velocity(y, r_e, g),
        (0.0, t[-1]),
        [theta0],
        t_eval=t,
        rtol=1e-12,
        atol=1e-12,
        method="DOP853",
    )
    closed = jeffery.angle(t, r_e, g, theta0)
    # rtol 1e-10 as the issue asks; the ODE is solved at 1e-12 so its own error is smaller
    np.testing.assert_allclose(closed, sol.y[0], rtol=1e-10, atol=1e-10)
    # continuity: no jumps of ~π anywhere
    assert np.max(np.abs(np.diff(closed))) < 0.5
    # after one period the angle has decreased by exactly 2π (eq 2 at the eq 3 period;
    # the period itself is checked by quadrature in the next test)
    assert jeffery.angle(T, r_e, g, theta0) == pytest.approx(theta0 - 2 * math.pi, abs=1e-12)


@pytest.mark.parametrize("r_e", [1.0, 2.0, 5.0, 20.0])
def test_period_equals_integral_of_inverse_rate(r_e: float) -> None:
    """Eq 3 against ∫₀^{2π} dθ/|θ̇| by adaptive quadrature (tolerance: quad's 1e-12)."""
    g = 0.7
    val, _ = quad(lambda th: 1.0 / abs(jeffery.angular_velocity(th, r_e, g)), 0, 2 * math.pi,
                  epsabs=1e-13, epsrel=1e-13, limit=200)
    assert val == pytest.approx(jeffery.period(r_e, g), rel=1e-11)


def test_sphere_rotates_at_half_shear_rate() -> None:
    """r_e = 1 (a sphere) rotates uniformly at -γ̇/2 (exact)."""
    th = np.linspace(-3, 3, 13)
    np.testing.assert_allclose(jeffery.angular_velocity(th, 1.0, 2.4), -1.2, rtol=1e-15)
    assert jeffery.period(1.0, 2.0) == pytest.approx(2 * math.pi, rel=1e-15)


def test_equivalent_aspect_ratios() -> None:
    """Harris–Pitman (eq 11), Cox, Bretherton against numbers from outside the code.

    harris_pitman and cox are transcriptions of published fits (1.14 a_r^0.844;
    1.24 a_r/√ln a_r); re-typing the same expression here would compare the code with
    itself.  What is checked instead: the issue's quoted a_r = 2 Jeffery + Harris–Pitman
    period 15.93/γ̇ (4 significant figures, so ±5e-3), and Bretherton's B against the
    angular velocity written differently (eq 1 = −(γ̇/2)(1 − B cos 2θ)).  Cox's fit has
    no number from outside the code here: its line is information, not a check.
    """
    assert jeffery.period(jeffery.harris_pitman(2.0)) == pytest.approx(15.93, abs=5e-3)
    # information, not a check: at a_r = e (ln e = 1) the fit is its own constant, 1.24 e
    assert jeffery.cox(math.e) == pytest.approx(1.24 * math.e, rel=1e-15)
    assert jeffery.bretherton(1.0) == 0.0
    r, th = 3.0, np.linspace(0, 3, 7)
    B = jeffery.bretherton(r)
    np.testing.assert_allclose(jeffery.angular_velocity(th, r), -0.5 * (1 - B * np.cos(2 * th)),
                               rtol=1e-14)
    # the inverse of eq 3, against eq 3 (a round trip: catches the wrong root)
    assert jeffery.aspect_ratio_from_period(jeffery.period(4.2)) == pytest.approx(4.2, rel=1e-13)


@pytest.mark.parametrize(
    "call",
    [
        lambda: jeffery.period(-1.0),
        lambda: jeffery.period(2.0, shear_rate=-1.0),
        lambda: jeffery.angle(1.0, float("nan")),
        lambda: jeffery.harris_pitman(0.5),
        lambda: jeffery.cox(1.0),
    ],
)
def test_bad_input_raises(call) -> None:
    with pytest.raises(ValueError):
        call()
