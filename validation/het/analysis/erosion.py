"""Erosion measurements on time series: eroded fraction, erosion rate per unit pipe area, times to
reach a fraction, and the wall shear stress of the 2D pipe.

Definitions (paper section 3):
    Me(t)      cumulative mass of the eroded disks (disks taken out at the outlet), kg, with the
               disk mass convention m = rho_s pi r^2 thickness;
    Me/M0      eroded fraction, M0 the mass of the initial (drilled) sample;
    rate(t)    eroded mass per unit pipe area and time, (1/A) dMe/dt, kg m^-2 s^-1, with
               A = 2 L thickness: both walls of the 2D slot over the sample length L. In a slot the
               wall area does not change as the hole widens, so A is a constant;
    tau        wall shear stress tau = R dP / L, R = D/2 (paper eq. 10: pressure force 2R dP on the
               slot section balances the shear on its two walls 2 L tau, per unit depth).

Differentiation: Me(t) of discrete grains is a staircase, so dMe/dt is the slope of a least-squares
line (linefit, numpy) through the samples of Me in a centred time window [t - W/2, t + W/2]; it is evaluated
only where the whole window lies inside the record (no one-sided estimates at the ends). For a smooth
Me the bias of this estimate is Me''' Sum(s^4) / (6 Sum(s^2)) (s: offsets in the window), second
order in W. The default W (default_window) spans 1/20 of the active erosion period, so that about
5 % of the eroded grains fall in one window, and at least 5 samples.
"""
from __future__ import annotations

import math

import numpy as np

from . import linefit

DEFAULT_WINDOW_FRACTION = 1.0 / 20.0  # W = this x (time to 95 % of the final Me - onset time)
MIN_WINDOW_SAMPLES = 5                # ... and at least this many sample intervals


def eroded_fraction(me, m0: float):
    """Me(t) / M0 (paper Fig. 5)."""
    if not (m0 > 0):
        raise ValueError(f"initial sample mass M0 must be > 0, got {m0}")
    return np.asarray(me, dtype=float) / m0  # eroded fraction Me/M0, paper section 3


def pipe_area(length: float, thickness: float) -> float:
    """Wall area of the 2D slot over the sample: A = 2 L thickness (both walls)."""
    return 2.0 * length * thickness  # "per unit pipe area" (paper section 3): the slot's two walls, L x t each


def shear_stress(diameter, dP: float, length: float):
    """tau = R dP / L with R = D / 2 (paper eq. 10)."""
    return 0.5 * np.asarray(diameter, dtype=float) * dP / length  # paper eq. 10, R = D/2


def onset_time(t, me) -> float | None:
    """Time of the first sample with Me > 0 (None if nothing eroded)."""
    t = np.asarray(t, dtype=float)
    k = np.flatnonzero(np.asarray(me, dtype=float) > 0)
    return float(t[k[0]]) if k.size else None


def time_to_fraction(t, fraction, level: float) -> float | None:
    """First time the fraction reaches `level`, linearly interpolated between the two samples that
    bracket the crossing; None if it never does."""
    t = np.asarray(t, dtype=float)
    f = np.asarray(fraction, dtype=float)
    k = np.flatnonzero(f >= level)
    if k.size == 0:
        return None
    k = int(k[0])
    if k == 0:
        return float(t[0])
    f0, f1 = f[k - 1], f[k]
    return float(t[k - 1] + (level - f0) / (f1 - f0) * (t[k] - t[k - 1]))  # linear interpolation


def default_window(t, me) -> float | None:
    """Window W for the local slope: DEFAULT_WINDOW_FRACTION of the active erosion period (onset to
    95 % of the final eroded mass), at least MIN_WINDOW_SAMPLES sample intervals; None if Me stays 0."""
    t = np.asarray(t, dtype=float)
    me = np.asarray(me, dtype=float)
    t0 = onset_time(t, me)
    if t0 is None or me[-1] <= 0:
        return None
    t95 = time_to_fraction(t, me / me[-1], 0.95)
    dt = float(np.median(np.diff(t))) if t.size > 1 else 0.0
    span = max((t95 or t[-1]) - t0, 0.0)
    return max(DEFAULT_WINDOW_FRACTION * span, MIN_WINDOW_SAMPLES * dt)


def local_slope(t, y, t_eval, window: float, min_points: int = 3):
    """dy/dt at each t_eval: slope of the least-squares line (linefit) through the samples with
    |t - t_eval| <= W/2. NaN where the window leaves the record or holds < min_points samples."""
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    te = np.atleast_1d(np.asarray(t_eval, dtype=float))
    out = np.full(te.shape, np.nan)
    if not (window > 0) or t.size < min_points:
        return out
    half = 0.5 * window
    eps = 1e-9 * max(window, abs(t[-1] - t[0]))  # tolerance on the window edges (round-off of times)
    lo = np.searchsorted(t, te - half - eps, side="left")
    hi = np.searchsorted(t, te + half + eps, side="right")
    for k, (a, b) in enumerate(zip(lo, hi)):
        if te[k] - half < t[0] - eps or te[k] + half > t[-1] + eps or b - a < min_points:
            continue
        ys = y[a:b]
        if np.all(ys == ys[0]):
            out[k] = 0.0  # flat stretch of the staircase: no erosion in the window
            continue
        out[k] = linefit.slope(t[a:b] - te[k], ys)  # slope of the local least-squares line
    return out if np.ndim(t_eval) else out[0]


def erosion_rate(t, me, t_eval, area: float, window: float):
    """rate = (1/A) dMe/dt, kg m^-2 s^-1 (paper Fig. 6), dMe/dt from local_slope."""
    return local_slope(t, me, t_eval, window) / area  # rate per unit pipe area, paper section 3


def spearman(a, b) -> float:
    """Spearman rank correlation of two series (NaN pairs dropped; NaN if < 3 pairs)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    ok = np.isfinite(a) & np.isfinite(b)
    if ok.sum() < 3 or np.ptp(a[ok]) == 0 or np.ptp(b[ok]) == 0:
        return float("nan")  # undefined for a constant series
    from scipy.stats import spearmanr
    rho = spearmanr(a[ok], b[ok]).correlation
    return float(rho) if rho is not None and math.isfinite(rho) else float("nan")
