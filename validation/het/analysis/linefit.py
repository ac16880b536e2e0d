"""Least-squares straight line y = c0 + c1 x with the covariance of (c0, c1), in numpy.

    fit = linear(x, y)   # fit.c0, fit.c1, fit.cov00, fit.cov01, fit.cov11, fit.sumsq, fit.r2, fit.n

Ordinary least squares in closed form about the mean of x (the formulas of the GSL manual,
"Linear regression", gsl_fit_linear): c1 = Sxy / Sxx, c0 = ybar - c1 xbar, the covariances scaled by
the residual variance s^2 = sumsq / (n - 2).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class LinearFit:
    """y = c0 + c1 x with the covariance of (c0, c1)."""

    c0: float
    c1: float
    cov00: float
    cov01: float
    cov11: float
    sumsq: float     # sum of squared residuals
    n: int
    r2: float        # coefficient of determination 1 - SS_res / SS_tot

    @property
    def se_c0(self) -> float:
        return math.sqrt(self.cov00) if self.cov00 >= 0 else float("nan")

    @property
    def se_c1(self) -> float:
        return math.sqrt(self.cov11) if self.cov11 >= 0 else float("nan")

    def __call__(self, x):
        return self.c0 + self.c1 * np.asarray(x, dtype=float)


def _prepare(x, y):
    x = np.asarray(x, dtype=float).ravel()
    y = np.asarray(y, dtype=float).ravel()
    if x.shape != y.shape:
        raise ValueError(f"x and y differ in length: {x.size} vs {y.size}")
    if x.size < 3:
        raise ValueError(f"a straight-line fit with standard errors needs >= 3 points, got {x.size}")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise ValueError("non-finite values in the fit data")
    return x, y


def linear(x, y) -> LinearFit:
    """Unweighted least-squares line (the module docstring's formulas)."""
    x, y = _prepare(x, y)
    n = x.size
    xbar, ybar = float(np.mean(x)), float(np.mean(y))
    dx, dy = x - xbar, y - ybar
    sxx = float(np.dot(dx, dx))
    if not sxx > 0:
        raise ArithmeticError("a straight-line fit needs at least two distinct x")
    c1 = float(np.dot(dx, dy)) / sxx                   # OLS slope Sxy / Sxx (GSL manual, Linear regression)
    c0 = ybar - c1 * xbar
    res = y - (c0 + c1 * x)
    sumsq = float(np.dot(res, res))
    s2 = sumsq / (n - 2)                               # residual variance
    cov00 = s2 * (1.0 / n + xbar * xbar / sxx)         # var(c0) = s^2 (1/n + xbar^2 / Sxx)
    cov01 = -s2 * xbar / sxx                           # cov(c0, c1) = -s^2 xbar / Sxx
    cov11 = s2 / sxx                                   # var(c1) = s^2 / Sxx
    ss_tot = float(np.dot(dy, dy))
    r2 = 1.0 - sumsq / ss_tot if ss_tot > 0 else float("nan")  # R^2 = 1 - SS_res / SS_tot
    return LinearFit(c0, c1, cov00, cov01, cov11, sumsq, int(n), r2)


def slope(x, y) -> float:
    """Only the slope c1 of the line (used for local derivatives)."""
    return linear(x, y).c1
