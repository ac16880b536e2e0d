"""Synthetic run records (the analysis.json "judge" block the verdicts read), built so that each
finding is true, false or undecidable by construction (issue 26, item 5)."""
from __future__ import annotations

import math

import numpy as np

COHESIONS = (0.25, 1.01, 2.53)
M0 = 0.1234567  # kg, any value: the verdicts must not depend on its last bits


def record(seed, C, T=40.0, me_T=M0, m0=M0, left_last_quarter=False, residue=True, t25=10.0, t25_censored=False,
           spearman=0.8, peak=1.0, end=0.2, m=1.0, k_d=200.0, tau_c=0.01, tau_mean=0.05, points=None,
           status="ok", line_ok=True, power_ok=True):
    frac = me_T / m0
    return {"seed": seed, "C": C, "T": T, "status": status,
            "t25": {"value": None if t25_censored else t25, "censored": t25_censored, "bound": T if t25_censored else t25},
            "judge": {"fraction_T": frac, "left_last_quarter": left_last_quarter, "residue_on_walls": residue,
                      "spearman_rate_D": spearman, "peak_rate": peak, "end_rate": end,
                      "power": {"ok": power_ok, "m": m if power_ok else None},
                      "line": {"ok": line_ok, "k_d": k_d if line_ok else None, "tau_c": tau_c if line_ok else None,
                               "r2": 0.95 if line_ok else None},
                      "tau_mean_fit": tau_mean, "points": points}}


def law_points(rng, C, k_d=200.0, tau_c=0.01, scale_by_cohesion=False, n=12):
    """Fit-window points: rate = k_d (tau - tau_c) (x 1/C when the cohesion, not tau, sets the rate)."""
    tau = np.linspace(0.02, 0.08, n) * (C if scale_by_cohesion else 1.0)
    rate = k_d * (tau / (C if scale_by_cohesion else 1.0) - tau_c) * np.exp(rng.normal(0.0, 0.02, n))
    drag = tau * (1.0 + 0.5 * rng.uniform(size=n)) / C ** 0.3
    return {"rate": list(rate), "tau": list(tau), "tau_over_cohesion": list(tau / C), "drag_over_bond": list(drag)}


def ensemble_true(n_seeds=6, m0=M0):
    """Every finding true: erosion complete up to a wall residue, later with cohesion, rate up then
    down, linear, one k_d and tau_c, tau collapses best."""
    rng = np.random.default_rng(1)
    out = []
    for s in range(n_seeds):
        for k, C in enumerate(COHESIONS):
            out.append(record(2011 + s, C, me_T=0.97 * M0, m0=m0, residue=True, t25=5.0 * (k + 1) + rng.uniform(0, 1),
                              spearman=0.7, end=0.2, m=1.0 + rng.normal(0, 0.05),
                              k_d=200.0 * math.exp(rng.normal(0, 0.03)), tau_c=0.01 + rng.normal(0, 0.0005),
                              points=law_points(rng, C)))
    return out


def ensemble_false(n_seeds=6):
    """Every finding false: limited (stopped eroding at 0.5), no residue, earlier with cohesion, rate
    falling as the pipe widens and not falling at the end, exponent 3, k_d x 3 and tau_c + 0.05 Pa per
    cohesion step, tau / C collapses better than tau."""
    rng = np.random.default_rng(2)
    out = []
    for s in range(n_seeds):
        for k, C in enumerate(COHESIONS):
            out.append(record(2011 + s, C, me_T=0.5 * M0, left_last_quarter=False, residue=False,
                              t25=30.0 - 5.0 * k + rng.uniform(0, 1), spearman=-0.6, end=0.9, m=3.0 + rng.normal(0, 0.1),
                              k_d=200.0 * 3.0 ** k * math.exp(rng.normal(0, 0.03)), tau_c=0.01 + 0.05 * k,
                              points=law_points(rng, C, scale_by_cohesion=True)))
    return out


def ensemble_undecided(n_seeds=6):
    """Every finding undecidable at this n: half the samples still eroding below 0.9 at T (censored),
    the delay in 4 of 6 seeds, growth and fall in 3 of 6, exponents spread over [0.3, 3], k_d and
    tau_c scattered beyond their margins, the loadings indistinguishable."""
    rng = np.random.default_rng(3)
    out = []
    m_values = [0.3, 0.8, 1.0, 1.2, 1.6, 3.0]
    for s in range(n_seeds):
        for k, C in enumerate(COHESIONS):
            still = s % 2 == 0
            later = (s < 4)
            t25 = 10.0 + (k if later else -k) * 2.0
            # the same law for every cohesion; each seed blurs either tau or the two other loadings, in
            # turn: no loading collapses the cohesions better than another in every seed
            pts = law_points(rng, 1.0)
            tau = np.array(pts["tau"])
            blur = math.exp(rng.normal(0, 0.3))
            pts["tau_over_cohesion"] = list(tau * (blur if s % 2 else 1.0))
            pts["drag_over_bond"] = list(tau * (blur if s % 2 else 1.0))
            pts["tau"] = list(tau * (1.0 if s % 2 else blur))
            out.append(record(2011 + s, C, me_T=(0.6 if still else 0.95) * M0, left_last_quarter=still,
                              residue=not still, t25=t25, spearman=0.5 if s < 3 else -0.5, end=0.2 if s < 3 else 0.8,
                              m=m_values[(s + k) % 6], k_d=200.0 * math.exp(rng.normal(0, 0.8)),
                              tau_c=0.01 + rng.normal(0, 0.02), points=pts))
    return out
