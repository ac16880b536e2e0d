"""Ensemble statistics: bootstrap intervals, censored times, verdicts, and the findings on ensembles
with known answers."""
import math

import numpy as np
import pytest

from analysis import ensemble, stats


# ----------------------------------------------------------------------------- bootstrap

def test_bootstrap_is_reproducible_and_seeded():
    v = np.random.default_rng(1).normal(size=12)
    a = stats.bootstrap_mean(v, resamples=500, seed=3)
    b = stats.bootstrap_mean(v, resamples=500, seed=3)
    c = stats.bootstrap_mean(v, resamples=500, seed=4)
    assert (a.lo, a.hi) == (b.lo, b.hi)
    assert (a.lo, a.hi) != (c.lo, c.hi)
    assert a.lo < np.mean(v) < a.hi
    assert a.value == pytest.approx(np.mean(v))


def test_bootstrap_interval_covers_the_mean_about_95_percent():
    rng = np.random.default_rng(11)
    hits = 0
    trials = 300
    for k in range(trials):
        ci = stats.bootstrap_mean(rng.normal(2.0, 1.0, size=30), resamples=400, seed=k)
        hits += ci.lo <= 2.0 <= ci.hi
    # percentile bootstrap of a mean of 30 normals: coverage a little below 95 %
    assert 0.88 <= hits / trials <= 0.98


def test_bootstrap_width_shrinks_with_the_sample():
    rng = np.random.default_rng(5)
    small = stats.bootstrap_mean(rng.normal(size=10), resamples=800, seed=0)
    large = stats.bootstrap_mean(rng.normal(size=1000), resamples=800, seed=0)
    assert (large.hi - large.lo) < 0.25 * (small.hi - small.lo)


def test_constant_sample_has_a_point_interval_and_nan_is_dropped():
    ci = stats.bootstrap_mean([2.0, 2.0, None, float("nan"), 2.0])
    assert ci.n == 3 and ci.lo == ci.hi == ci.value == 2.0
    d = stats.describe([1.0, 2.0, 3.0, None])
    assert d["n"] == 3 and d["mean"] == 2.0 and d["sd"] == pytest.approx(1.0)


def test_undefined_resamples_are_counted():
    v = np.array([1.0, np.nan, np.nan, np.nan])
    ci = stats.bootstrap_units(lambda ix: v[ix][np.isfinite(v[ix])].mean() if np.isfinite(v[ix]).any()
                               else float("nan"), 4, resamples=2000, seed=0)
    assert ci.lo == ci.hi == 1.0
    assert ci.undefined_share == pytest.approx((3 / 4) ** 4, abs=0.03)


# ----------------------------------------------------------------------------- censoring

def test_km_median_without_censoring_is_a_median_and_censoring_raises_it():
    assert stats.km_median([3.0, 1.0, 2.0], [False] * 3) == 2.0
    # the two largest censored at 2.5 and 2.6: KM survival 1 -> 2/3 at 1 -> 1/3 at 2: median 2
    assert stats.km_median([1.0, 2.0, 2.5, 2.6], [False, False, True, True]) == 2.0
    # a censored observation is not missing: dropping it would give the median 1.5 of (1, 2)
    assert stats.km_median([1.0, 2.0, 40.0, 40.0], [False, False, True, True]) == 2.0
    assert stats.km_median([1.0, 40.0, 40.0], [False, True, True]) == math.inf
    assert stats.km_median([40.0] * 4, [True] * 4) == math.inf


def test_later_uses_censoring_where_it_decides():
    assert stats.later((13.7, False), (21.8, False)) == 1.0
    assert stats.later((21.8, False), (13.7, False)) == 0.0
    assert stats.later((21.8, False), (40.0, True)) == 1.0   # t > 40 s after 21.8 s: later
    assert stats.later((40.0, True), (21.8, False)) == 0.0   # the first later than 40 s: second earlier
    assert stats.later((40.0, True), (40.0, True)) == 0.5    # both beyond T: undetermined
    assert stats.later((30.0, False), (13.0, True)) == 0.5   # second stopped (diverged) before 30 s


# ----------------------------------------------------------------------------- verdicts

@pytest.mark.parametrize("lo,hi,crit,expected", [
    (1.2, 1.5, stats.Criterion(">", 1.0), stats.REPRODUCED),
    (0.8, 1.5, stats.Criterion(">", 1.0), stats.UNDECIDED),
    (0.2, 0.9, stats.Criterion(">", 1.0), stats.NOT_REPRODUCED),
    (0.5, 0.5, stats.Criterion(">", 0.5), stats.UNDECIDED),      # on the limit: cannot tell
    (0.8, 0.9, stats.Criterion(">=", 0.8), stats.REPRODUCED),
    (1.1, 1.9, stats.Criterion("<=", 2.0), stats.REPRODUCED),
    (1.5, 3.0, stats.Criterion("<=", 2.0), stats.UNDECIDED),
    (2.5, 3.0, stats.Criterion("<=", 2.0), stats.NOT_REPRODUCED),
    (0.6, 1.9, stats.Criterion("within", 0.5, 2.0), stats.REPRODUCED),
    (0.3, 1.9, stats.Criterion("within", 0.5, 2.0), stats.UNDECIDED),
    (2.1, 3.0, stats.Criterion("within", 0.5, 2.0), stats.NOT_REPRODUCED),
])
def test_verdict(lo, hi, crit, expected):
    assert stats.verdict(stats.Interval(0.5 * (lo + hi), lo, hi, 5), crit) == expected


def test_verdict_of_an_undefined_statistic_is_undecided():
    assert stats.verdict(stats.Interval(float("nan"), float("nan"), float("nan"), 0),
                         stats.Criterion(">", 0.0)) == stats.UNDECIDED


# ----------------------------------------------------------------------------- findings on ensembles

def _rec(seed, C, t25, t50, T=40.0, final=0.8, end=0.1, r2=0.9, k_d=30.0, rho=0.8):
    def t(v):
        return {"value": None, "censored": True, "bound": T} if v is None else \
            {"value": v, "censored": False, "bound": v}
    return {"seed": seed, "C": C, "t25": t(t25), "t50": t(t50), "final_fraction": final,
            "end_rate_ratio": end, "r2": r2, "k_d": k_d, "rho_rate_t": rho, "rho_D_t": rho}


def test_delay_with_a_censored_highest_cohesion_is_reproduced_but_not_finite():
    # the situation of issue 15: 13.7 s < 21.8 s < (beyond 40 s), on every seed
    recs = []
    for s in range(6):
        recs += [_rec(s, 0.25, 13.7 + s * 0.1, 17.0 + s * 0.1), _rec(s, 1.01, 21.8 + s * 0.1, 30.0 + s * 0.1),
                 _rec(s, 2.53, None, None, final=0.0, r2=None, k_d=None, rho=None)]
    e = ensemble.Ensemble(recs, resamples=500, seed=1)
    b = e.finding_b()
    assert b.ci.value == 1.0 and b.verdict == stats.REPRODUCED
    fin = e.finding_a_finite()
    assert fin.ci.value == 0.0 and fin.verdict == stats.NOT_REPRODUCED
    # ... but undecided while a censored run is still eroding at T (a longer run may reach the level)
    recs2 = [dict(r, end_rate_ratio=0.9) if r["C"] == 2.53 else r for r in recs]
    assert ensemble.Ensemble(recs2, resamples=200).finding_a_finite().verdict == stats.UNDECIDED
    q = e.quantity("t25", 2.53)
    assert q["censored"] == 6 and q["km_median"] == math.inf and q["bound_T"] == 40.0


def test_no_delay_is_not_reproduced_and_mixed_is_undecided():
    def t(s, C):  # odd seeds: the higher cohesion later; even seeds: earlier
        return 10.0 + (1 if (s % 2) == (C > 1) else -1)
    same = [_rec(s, C, t(s, C), t(s, C) + 10.0) for s in range(8) for C in (0.25, 1.01)]
    e = ensemble.Ensemble(same, resamples=500, seed=2)
    b = e.finding_b()
    assert 0.0 < b.ci.lo < 0.5 < b.ci.hi and b.verdict == stats.UNDECIDED
    earlier = [_rec(s, C, 30.0 - 10 * C, 40.0 - 10 * C) for s in range(5) for C in (0.25, 1.01)]
    assert ensemble.Ensemble(earlier, resamples=200).finding_b().verdict == stats.NOT_REPRODUCED


def test_kd_spread_and_fit_quality():
    recs = [_rec(s, C, 10.0 * C, 20.0 * C, k_d=k * (1 + 0.05 * s), r2=0.9)
            for s in range(5) for C, k in ((0.25, 30.0), (1.01, 36.0))]
    e = ensemble.Ensemble(recs, resamples=500)
    fe = e.finding_e()
    assert fe.ci.value == pytest.approx(36.0 / 30.0, rel=1e-9) and fe.verdict == stats.REPRODUCED
    assert e.finding_d().verdict == stats.REPRODUCED
    far = [_rec(s, C, 10.0 * C, 20.0 * C, k_d=k, r2=0.5) for s in range(5) for C, k in ((0.25, 10.0), (1.01, 100.0))]
    e2 = ensemble.Ensemble(far, resamples=200)
    assert e2.finding_e().verdict == stats.NOT_REPRODUCED
    assert e2.finding_d().verdict == stats.NOT_REPRODUCED
    # one cohesion without fits: the spread cannot be measured
    one = [_rec(s, C, 1.0, 2.0, k_d=30.0 if C < 1 else None) for s in range(4) for C in (0.25, 1.01)]
    assert ensemble.Ensemble(one, resamples=100).finding_e().verdict == stats.UNDECIDED


def test_effect_of_a_choice_is_paired_over_the_seeds():
    base = [_rec(s, C, 10.0 * C + s, 20.0 * C + s, r2=0.8 + 0.01 * s) for s in range(6) for C in (0.25, 1.01)]
    shifted = [dict(r, r2=r["r2"] + 0.05) for r in base]   # the choice raises every R^2 by 0.05
    e0, e1 = ensemble.Ensemble(base, resamples=400), ensemble.Ensemble(shifted, resamples=400)
    d = e0.effect(e1, "d")
    # paired: the seed-to-seed spread of R^2 (0.05) cancels, the interval is the shift itself
    assert d.value == pytest.approx(0.05) and d.lo == pytest.approx(0.05) and d.hi == pytest.approx(0.05)
    unpaired = stats.bootstrap_mean([r["r2"] for r in shifted], resamples=400)
    assert unpaired.hi - unpaired.lo > 0.01


def test_a_statistic_undefined_on_the_sample_has_no_interval():
    # defined only when some unit appears twice (as a resample can make it): undefined on the sample
    def stat(ix):
        return 1.0 if len(set(ix.tolist())) < len(ix) else float("nan")
    ci = stats.bootstrap_units(stat, 3, resamples=200, seed=1)
    assert math.isnan(ci.value) and math.isnan(ci.lo) and math.isnan(ci.hi)
