"""Least-squares fit of the erosion law rate = k_d (tau - tau_c) for tau > tau_c (paper eq. 9).

Points used (paper section 3):
  * only while D/H <= 0.75 (the paper evaluates tau with eq. 10 only until the hole reaches 75 % of
    the channel height, to avoid the vanishing of the granular stock);
  * only the first, increasing part of the rate: samples up to the time of the largest rate among
    the points above ("only the first increasing part of erosion rate is considered");
  * rate > 0, and tau > tau_c: the fit is repeated without the points at tau <= tau_c of the previous
    fit until the selection no longer changes (eq. 9 holds only above tau_c).
The line rate = c0 + c1 tau is fitted by ordinary least squares (linefit.linear): k_d = c1,
tau_c = -c0 / c1; the standard error of tau_c propagates the covariance of (c0, c1) to first order
(delta method).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import linefit

MAX_D_OVER_H = 0.75
MAX_ITERATIONS = 20


@dataclass
class LawFit:
    ok: bool
    reason: str = ""
    k_d: float = float("nan")          # erosion coefficient [kg m^-2 s^-1 Pa^-1 = s/m]
    tau_c: float = float("nan")        # critical shear stress [Pa]
    se_k_d: float = float("nan")
    se_tau_c: float = float("nan")
    r2: float = float("nan")
    n: int = 0
    selected: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=bool))
    line: linefit.LinearFit | None = None

    def as_dict(self) -> dict:
        return {"ok": self.ok, "reason": self.reason, "k_d": self.k_d, "tau_c": self.tau_c,
                "se_k_d": self.se_k_d, "se_tau_c": self.se_tau_c, "r2": self.r2, "n": self.n}


def tau_c_and_error(line: linefit.LinearFit) -> tuple[float, float]:
    """tau_c = -c0 / c1 (paper eq. 9 written as rate = c0 + c1 tau) and its standard error from
    var = cov00 / c1^2 - 2 c0 cov01 / c1^3 + c0^2 cov11 / c1^4 (first-order propagation)."""
    c0, c1 = line.c0, line.c1
    tau_c = -c0 / c1  # intercept of eq. 9: rate = k_d tau - k_d tau_c
    var = line.cov00 / c1**2 - 2.0 * c0 * line.cov01 / c1**3 + c0**2 * line.cov11 / c1**4  # delta method
    return tau_c, math.sqrt(var) if var >= 0 else float("nan")


def select_increasing(t, rate, d_over_h, max_d_over_h: float = MAX_D_OVER_H) -> np.ndarray:
    """Mask of the samples with finite rate, D/H <= max_d_over_h, rate > 0, up to the rate peak."""
    t = np.asarray(t, dtype=float)
    rate = np.asarray(rate, dtype=float)
    dh = np.asarray(d_over_h, dtype=float)
    ok = np.isfinite(rate) & np.isfinite(dh) & (dh <= max_d_over_h)
    if not ok.any():
        return ok
    t_peak = t[ok][int(np.argmax(rate[ok]))]
    return ok & (t <= t_peak) & (rate > 0)


def fit_erosion_law(t, tau, rate, d_over_h, max_d_over_h: float = MAX_D_OVER_H) -> LawFit:
    """Fit eq. 9 on the first increasing part of the rate (see the module docstring)."""
    tau = np.asarray(tau, dtype=float)
    rate = np.asarray(rate, dtype=float)
    sel = select_increasing(t, rate, d_over_h, max_d_over_h) & np.isfinite(tau)
    if sel.sum() < 3:
        return LawFit(False, f"only {int(sel.sum())} points with rate > 0 on the increasing part "
                             f"while D/H <= {max_d_over_h:g} (need >= 3)", selected=sel)
    if np.ptp(tau[sel]) == 0:
        return LawFit(False, "tau is constant over the selected points (the hole did not widen)",
                      selected=sel)
    base = sel.copy()
    for _ in range(MAX_ITERATIONS):
        line = linefit.linear(tau[sel], rate[sel])
        if not line.c1 > 0:
            return LawFit(False, f"fitted slope k_d = {line.c1:.3g} is not positive", selected=sel,
                          line=line, n=int(sel.sum()), k_d=line.c1, r2=line.r2)
        tau_c, _ = tau_c_and_error(line)
        new = base & (tau > tau_c)
        if np.array_equal(new, sel) or new.sum() < 3:
            break
        sel = new
    tau_c, se_tau_c = tau_c_and_error(line)
    return LawFit(True, "", k_d=line.c1, tau_c=tau_c, se_k_d=line.se_c1, se_tau_c=se_tau_c,
                  r2=line.r2, n=line.n, selected=sel, line=line)
