"""Ensemble statistics of the HET campaign: bootstrap confidence intervals over samples (seeds),
censored times (a level not reached within the run's time T is the observation t > T), and the
three-way verdict of a statistic against a criterion.

Bootstrap: the units are the samples (seeds); a resample draws as many seeds as there are, with
replacement, and keeps every cohesion of a drawn seed together (the cohesions run on the same
packings: paired). The interval is the percentile interval of the statistic over the resamples, from
a generator seeded by the campaign's configuration, so that a report is reproducible. Resamples in
which the statistic is undefined (e.g. no fit in any drawn seed) are dropped; their share is given.

Censoring: a time to a level is (bound, censored): observed at `bound`, or known only to exceed it.
    km_median      Kaplan-Meier estimate of the median time (inf when the survival curve does not
                   fall to 1/2 within the observed times);
    later          who of two paired observations reaches the level later: 1 (the second), 0 (the
                   first), 0.5 when the censoring leaves it undetermined (both censored, or one
                   censored below the other's time).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

REPRODUCED, NOT_REPRODUCED, UNDECIDED = "reproduced", "not reproduced", "undecided"


@dataclass(frozen=True)
class Interval:
    value: float          # the statistic on the full ensemble
    lo: float             # percentile interval over the resamples
    hi: float
    n: int                # units (seeds) in the ensemble
    undefined_share: float = 0.0  # share of resamples where the statistic was undefined

    def text(self, spec: str = ".3g") -> str:
        def f(v):
            return "nan" if not math.isfinite(v) else ("inf" if v == math.inf else format(v, spec))
        return f"{f(self.value)} [{f(self.lo)}, {f(self.hi)}]"


def _finite(values) -> np.ndarray:
    v = np.asarray([np.nan if x is None else float(x) for x in values], dtype=float)
    return v[np.isfinite(v)]


def bootstrap_units(stat, n_units: int, resamples: int = 4000, level: float = 0.95, seed: int = 0) -> Interval:
    """Percentile bootstrap of stat(indices) over n_units units (indices drawn with replacement).
    stat returns a float (nan or inf allowed: nan = undefined, dropped; inf is kept as a value). A
    statistic undefined on the sample itself (nan) has no interval."""
    value = float(stat(np.arange(n_units))) if n_units else float("nan")
    if n_units == 0:
        return Interval(value, float("nan"), float("nan"), 0, 1.0)
    if math.isnan(value):  # undefined on the sample itself: no interval (resamples repeating a unit
        return Interval(value, float("nan"), float("nan"), n_units, 1.0)  # could define it spuriously)
    rng = np.random.default_rng(seed)
    draws = rng.integers(0, n_units, size=(resamples, n_units))
    vals = np.array([float(stat(ix)) for ix in draws])
    ok = ~np.isnan(vals)
    if not ok.any():
        return Interval(value, float("nan"), float("nan"), n_units, 1.0)
    a = 100.0 * (1.0 - level) / 2.0
    lo, hi = np.percentile(vals[ok], [a, 100.0 - a], method="linear") if np.all(np.isfinite(vals[ok])) \
        else _percentile_with_inf(vals[ok], a)
    return Interval(value, float(lo), float(hi), n_units, float(1.0 - ok.mean()))


def _percentile_with_inf(v: np.ndarray, a: float):
    """Percentiles of values that may hold +inf (a censored median): order statistics, no interpolation."""
    s = np.sort(v)
    k_lo = int(math.floor(a / 100.0 * (s.size - 1)))
    k_hi = int(math.ceil((1.0 - a / 100.0) * (s.size - 1)))
    return s[k_lo], s[k_hi]


def bootstrap_mean(values, resamples: int = 4000, level: float = 0.95, seed: int = 0) -> Interval:
    """Mean of the finite values and its bootstrap interval (units: the values)."""
    v = _finite(values)
    return bootstrap_units(lambda ix: float(np.mean(v[ix])) if v.size else float("nan"), v.size,
                           resamples, level, seed)


def describe(values, resamples: int = 4000, level: float = 0.95, seed: int = 0) -> dict:
    """n, mean, standard deviation (ddof 1) and the bootstrap interval of the mean of the finite values."""
    v = _finite(values)
    ci = bootstrap_mean(v, resamples, level, seed)
    return {"n": int(v.size), "mean": float(np.mean(v)) if v.size else float("nan"),
            "sd": float(np.std(v, ddof=1)) if v.size > 1 else float("nan"), "lo": ci.lo, "hi": ci.hi}


def km_median(bounds, censored) -> float:
    """Kaplan-Meier median of times `bounds` with `censored` flags (True: only t > bound is known).
    Returns inf when the estimated survival stays above 1/2; nan for no observation."""
    b = np.asarray(bounds, dtype=float)
    c = np.asarray(censored, dtype=bool)
    if b.size == 0:
        return float("nan")
    order = np.lexsort((c, b))  # by time; at equal times, events before censorings (the KM convention)
    b, c = b[order], c[order]
    surv, at_risk = 1.0, b.size
    k = 0
    while k < b.size:
        t = b[k]
        same = (b == t)
        d = int(np.count_nonzero(same & ~c))
        n_t = int(np.count_nonzero(same))
        if d:
            new = surv * (1.0 - d / at_risk)
            if new <= 0.5 + 1e-12:
                return float(t)
            surv = new
        at_risk -= n_t
        k += n_t
    return float("inf")


def later(first: tuple, second: tuple) -> float:
    """1 if `second` certainly reaches the level later than `first`, 0 if certainly earlier (or at the
    same time), 0.5 if the censoring leaves it open. Each observation is (bound, censored)."""
    (b1, c1), (b2, c2) = first, second
    if not c1 and not c2:
        return 1.0 if b2 > b1 else 0.0
    if c1 and c2:
        return 0.5
    if c2:                       # second > b2, first = b1
        return 1.0 if b2 >= b1 else 0.5
    return 0.0 if b1 >= b2 else 0.5  # first > b1, second = b2


@dataclass(frozen=True)
class Criterion:
    """What the paper's statement requires of a statistic: kind '>' or '>=' (above `a`), '<' or '<='
    (below `a`), or 'within' ([a, b])."""
    kind: str
    a: float
    b: float = float("nan")

    def text(self) -> str:
        return f"in [{self.a:g}, {self.b:g}]" if self.kind == "within" else f"{self.kind} {self.a:g}"

    def holds(self, v: float) -> bool:
        if not math.isfinite(v) and v != math.inf:
            return False
        return {">": v > self.a, ">=": v >= self.a, "<": v < self.a, "<=": v <= self.a,
                "within": self.a <= v <= self.b}[self.kind]


def verdict(ci: Interval, crit: Criterion) -> str:
    """reproduced: the whole interval satisfies the criterion; not reproduced: none of it does;
    undecided: the interval straddles the criterion's limit, or the statistic is undefined."""
    lo, hi = ci.lo, ci.hi
    if math.isnan(lo) or math.isnan(hi) or math.isnan(ci.value):
        return UNDECIDED
    if crit.kind == "within":
        if lo >= crit.a and hi <= crit.b:
            return REPRODUCED
        if hi < crit.a or lo > crit.b:
            return NOT_REPRODUCED
        return UNDECIDED
    if crit.holds(lo) and crit.holds(hi):
        return REPRODUCED
    fails_all = hi < crit.a if crit.kind in (">", ">=") else lo > crit.a  # the whole interval on the wrong side
    return NOT_REPRODUCED if fails_all else UNDECIDED
