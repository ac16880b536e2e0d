"""The numpy least-squares line (analysis/linefit.py): exact data, numpy.polyfit, and the GSL results
it replaced on a fixed data set."""
import numpy as np
import pytest

from analysis import linefit

# A fixed data set and what gsl_fit_linear (GSL 2.7.1, Debian 12, through the former ctypes wrapper
# analysis/gsl_fit.py of commit 4ffb73e) returned for it: c0, c1, cov00, cov01, cov11, sumsq, and
# R^2 = 1 - sumsq / SS_tot.
FIXED_X = [0.0, 0.5, 1.25, 2.0, 3.5, 4.0, 5.75, 7.0]
FIXED_Y = [1.02, 1.93, 3.61, 4.87, 8.2, 8.96, 12.9, 15.4]
GSL = dict(c0=0.9200318696883851, c1=2.0637393767705383, cov00=0.0064488578335533285,
           cov01=-0.001332810230400688, cov11=0.0004442700768002293, sumsq=0.11762050283286071,
           r2=0.9993745150244358)


def test_fixed_data_set_gives_the_gsl_results_to_round_off():
    fit = linefit.linear(FIXED_X, FIXED_Y)
    for key, value in GSL.items():
        assert getattr(fit, key) == pytest.approx(value, rel=1e-13), key
    assert fit.n == 8


def test_matches_polyfit_coefficients_and_covariance():
    rng = np.random.default_rng(3)
    x = np.sort(rng.uniform(-2.0, 5.0, 40))
    y = 1.7 - 0.45 * x + rng.normal(0.0, 0.3, x.size)
    fit = linefit.linear(x, y)
    (c1, c0), cov = np.polyfit(x, y, 1, cov=True)  # cov scaled by sumsq / (n - 2)
    assert fit.c0 == pytest.approx(c0, rel=1e-12)
    assert fit.c1 == pytest.approx(c1, rel=1e-12)
    assert fit.cov11 == pytest.approx(cov[0, 0], rel=1e-10)
    assert fit.cov00 == pytest.approx(cov[1, 1], rel=1e-10)
    assert fit.cov01 == pytest.approx(cov[0, 1], rel=1e-10)
    resid = y - (c0 + c1 * x)
    assert fit.sumsq == pytest.approx(np.sum(resid**2), rel=1e-12)
    assert fit.r2 == pytest.approx(1.0 - np.sum(resid**2) / np.sum((y - y.mean()) ** 2), rel=1e-12)
    assert fit.se_c1 == pytest.approx(np.sqrt(cov[0, 0]), rel=1e-10)


def test_exact_line():
    x = np.arange(7.0)
    fit = linefit.linear(x, 4.0 - 2.5 * x)
    assert (fit.c0, fit.c1) == (pytest.approx(4.0, abs=1e-14), pytest.approx(-2.5, abs=1e-14))
    assert fit.sumsq == pytest.approx(0.0, abs=1e-24) and fit.r2 == pytest.approx(1.0, abs=1e-14)
    assert np.allclose(fit(x), 4.0 - 2.5 * x)
    assert linefit.slope(x, 4.0 - 2.5 * x) == pytest.approx(-2.5, abs=1e-14)


def test_exact_covariance_of_three_points():
    # x = 0, 1, 2 and y = 0, 2, 1: c1 = 1/2, c0 = 1/2, sumsq = 3/2, s^2 = 3/2, Sxx = 2, xbar = 1
    fit = linefit.linear([0.0, 1.0, 2.0], [0.0, 2.0, 1.0])
    assert (fit.c0, fit.c1, fit.sumsq) == (pytest.approx(0.5), pytest.approx(0.5), pytest.approx(1.5))
    assert fit.cov11 == pytest.approx(1.5 / 2.0)                  # s^2 / Sxx
    assert fit.cov00 == pytest.approx(1.5 * (1.0 / 3.0 + 1.0 / 2.0))  # s^2 (1/n + xbar^2 / Sxx)
    assert fit.cov01 == pytest.approx(-1.5 / 2.0)                 # -s^2 xbar / Sxx
    assert fit.r2 == pytest.approx(1.0 - 1.5 / 2.0)


@pytest.mark.parametrize("x,y", [([1.0, 2.0], [1.0, 2.0]), ([1.0, 2.0, np.nan], [1.0, 2.0, 3.0]),
                                 ([1.0, 2.0, 3.0], [1.0, 2.0])])
def test_bad_input_is_rejected(x, y):
    with pytest.raises(ValueError):
        linefit.linear(x, y)


def test_constant_x_is_an_arithmetic_error():
    with pytest.raises(ArithmeticError):
        linefit.linear([1.0, 1.0, 1.0], [1.0, 2.0, 3.0])
