"""The paper's HET findings as tests with exact or equivalence statistics (issue 26, item 2), on the
per-run records of analyse_run.py (record["judge"], from measure.py). The criteria are fixed here,
before any run, and never tuned; alpha = ALPHA; each finding gets one verdict (reproduced / not
reproduced / undecided) with its statistic, its interval or p-value, its n, and the smallest effect
that n could have decided. The units are the samples (seeds): every cohesion of a seed runs on the
same packing (paired); a seed counts once, however often it appears.

(a)  not limited: per cohesion, the share of samples with Me/M0 >= 0.9 at T. A run below 0.9 counts
     as limited only if no grain left the sample over its last quarter; otherwise (or a diverged run,
     or one without particle data) it is censored. Reproduced: the one-sided 95 % Clopper-Pearson lower
     bound of the share (censored = failures) > 0.5 for every cohesion; not reproduced: for some
     cohesion the upper bound (censored = successes) < 0.5.
(a2) the residue the paper describes: per cohesion, the share of runs whose Me/M0 at T is in
     [0.9, 1) with every grain left touching a wall; the same bounds and rule as (a) (runs censored
     for (a) are failures for the lower, successes for the upper bound). This suite's rule: the issue
     asks for the share, not for a verdict.
(b)  the delay grows with cohesion: for each adjacent pair of cohesions, per seed, is t(Me/M0 = 0.25)
     later at the higher cohesion (higher censored, lower observed: later; lower censored, higher
     observed: earlier; both censored, or equal: left out)? Exact one-sided sign test; reproduced when
     p < 0.05 for every pair, not reproduced when the opposite test gives p < 0.05 for a pair. Beside
     it: the ratio of Kaplan-Meier median times with its bootstrap interval over the seeds.
(c)  the rate grows while the pipe widens (Spearman of rate and D over the fit window > 0) and falls
     when the stock vanishes (mean rate over the last 10 % of M_s < 0.5 x peak): per cohesion and part,
     the exact sign test over the seeds (a run without the measure counts as a failure); reproduced
     when both parts give p < 0.05 for every cohesion, not reproduced when the opposite test gives
     p < 0.05 for a part of some cohesion. Beside it (this suite's, no verdict): the fit window ends at
     the rate's peak, so the rate rises across it by construction; the count of seeds with
     Spearman(rate, D) > 0 over the windows up to D/H > 0.75 or u/C > 0.1 only, past the peak.
(d)  the law is linear: the exponent m of rate = k (tau - tau_c)^m per run; per cohesion the
     distribution-free 95 % interval of the median m over the seeds (order statistics of the binomial;
     a run with no fit enters as +inf: it counts against); reproduced when every cohesion's interval
     lies in [2/3, 3/2], not reproduced when some cohesion's lies outside it.
(e)  one relation for all cohesions: per seed and pair of cohesions, log(k_d(C_i) / k_d(C_j));
     reproduced when every pair's 90 % t-interval over the seeds lies within +-log 1.5 (TOST at 5 %)
     and no seed of the pair lacks a positive fit; not reproduced when some pair's 95 % t-interval lies
     entirely outside it. (e') the same for tau_c(C_i) - tau_c(C_j) with the margin 0.25 x the mean
     tau of the pair's fit windows.
(f)  the paper's open question, which loading collapses the cohesions: per seed, the collapse score of
     each candidate (the share of the variance of log10(rate) over the fit windows of every cohesion
     that COLLAPSE_BINS quantile bins of log10(loading) explain), its t-interval over the seeds and
     the paired differences between candidates; reproduced (tau carries the fluid's effect) when tau's
     paired difference from every other candidate has a 95 % interval above 0, not reproduced when
     some candidate's difference from tau has one above 0.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy import stats as sps

from . import stats

ALPHA = 0.05
SUCCESS_FRACTION = 0.9     # (a) "the whole granular assembly is eroded": Me/M0 >= 0.9 by T
SHARE = 0.5                # (a), (a2): most samples
M_LO, M_HI = 2.0 / 3.0, 1.5  # (d) linear: the exponent within [2/3, 3/2]
KD_MARGIN = math.log(1.5)  # (e) k_d equal within a factor 1.5
TAUC_MARGIN = 0.25         # (e') tau_c equal within 0.25 x the mean tau of the fit windows
END_DROP = 0.5             # (c) the rate falls: the last 10 % of M_s at < 0.5 x peak
COLLAPSE_BINS = 8
LOADINGS = ("tau", "tau_over_cohesion", "drag_over_bond")
REPRODUCED, NOT_REPRODUCED, UNDECIDED = stats.REPRODUCED, stats.NOT_REPRODUCED, stats.UNDECIDED
KEYS = ("a", "a2", "b", "c", "d", "e", "e'", "f")


@dataclass
class Verdict:
    key: str
    statement: str
    verdict: str
    test: str
    n: int                        # distinct seeds
    statistic: str                # the numbers, as text
    smallest_effect: str          # what this n can decide
    parts: list = field(default_factory=list)   # per cohesion / pair: dicts of numbers

    def as_dict(self) -> dict:
        return {"key": self.key, "statement": self.statement, "verdict": self.verdict, "test": self.test,
                "n": self.n, "statistic": self.statistic, "smallest_effect": self.smallest_effect,
                "parts": self.parts}


# ----------------------------------------------------------------------------- exact tools

def cp_lower(k: int, n: int, level: float = 1 - ALPHA) -> float:
    """One-sided Clopper-Pearson lower bound of a binomial share (Clopper & Pearson 1934)."""
    return 0.0 if k <= 0 or n == 0 else float(sps.beta.ppf(1 - level, k, n - k + 1))


def cp_upper(k: int, n: int, level: float = 1 - ALPHA) -> float:
    """One-sided Clopper-Pearson upper bound."""
    return 1.0 if k >= n or n == 0 else float(sps.beta.ppf(level, k + 1, n - k))


def sign_p(k: int, n: int) -> float:
    """Exact one-sided sign test: P(Bin(n, 1/2) >= k)."""
    return float(sps.binom.sf(k - 1, n, 0.5)) if n > 0 else 1.0


def sign_min_k(n: int) -> int | None:
    """The fewest successes of n that the one-sided sign test decides at ALPHA (None: none can)."""
    for k in range(n + 1):
        if sign_p(k, n) < ALPHA:
            return k
    return None


def cp_min_k(n: int) -> int | None:
    """The fewest successes of n whose one-sided lower bound exceeds SHARE."""
    for k in range(n + 1):
        if cp_lower(k, n) > SHARE:
            return k
    return None


def median_interval(values, level: float = 1 - ALPHA):
    """Distribution-free interval [x_(r), x_(n+1-r)] of the median with coverage >= level (order
    statistics, binomial; e.g. Conover 1999, Practical Nonparametric Statistics, 3.2); values may hold
    +inf. Returns (median, lo, hi, coverage)."""
    x = np.sort(np.asarray(values, float))
    n = x.size
    if n == 0:
        return float("nan"), float("nan"), float("nan"), 0.0
    med = float(np.median(x)) if np.all(np.isfinite(x)) else float(x[(n - 1) // 2] if n % 2 else
                                                                     0.5 * (x[n // 2 - 1] + x[n // 2]))
    best = None
    for r in range(1, n // 2 + 1):  # coverage of [x_(r), x_(n+1-r)]: 1 - 2 P(Bin(n, 1/2) <= r - 1)
        cov = 1.0 - 2.0 * float(sps.binom.cdf(r - 1, n, 0.5))
        if cov >= level:
            best = (r, cov)
    if best is None:
        return med, -math.inf, math.inf, 1.0
    r, cov = best
    return med, float(x[r - 1]), float(x[n - r]), cov


def t_interval(d, level: float):
    """Two-sided t-interval of the mean of d (Student)."""
    d = np.asarray(d, float)
    n = d.size
    if n < 2:
        return float(np.mean(d)) if n else float("nan"), float("nan"), float("nan")
    m, se = float(np.mean(d)), float(np.std(d, ddof=1)) / math.sqrt(n)
    q = float(sps.t.ppf(0.5 + level / 2.0, n - 1))
    return m, m - q * se, m + q * se


# ----------------------------------------------------------------------------- records

class Records:
    """Run records (analysis.json dicts with a "judge" block) by seed and cohesion; one per pair."""

    def __init__(self, records: list):
        self.by = {}
        for r in records:
            self.by[(int(r["seed"]), float(r["C"]))] = r
        self.seeds = sorted({s for s, _ in self.by})
        self.cohesions = sorted({c for _, c in self.by})

    def runs(self, C):
        return [(s, self.by[(s, C)]) for s in self.seeds if (s, C) in self.by]

    def get(self, s, C):
        return self.by.get((s, C))


def _j(r) -> dict:
    return r.get("judge") or {}


def run_class_a(r) -> str:
    """'success' (Me/M0 >= 0.9 at T), 'limited' (below, and no grain left the sample over the last
    quarter) or 'censored' (below, still eroding, diverged, or unknown)."""
    j = _j(r)
    f = j.get("fraction_T")
    if f is not None and f >= SUCCESS_FRACTION:
        return "success"
    if r.get("status") != "ok" or f is None or j.get("left_last_quarter") is None:
        return "censored"
    return "censored" if j["left_last_quarter"] else "limited"


def _share_verdict(key, statement, R: Records, success) -> Verdict:
    parts, lows, ups = [], [], []
    for C in R.cohesions:
        runs = R.runs(C)
        cls = [run_class_a(r) for _, r in runs]
        k = sum(1 for (_, r), c in zip(runs, cls) if success(r, c))
        cen = sum(1 for (_, r), c in zip(runs, cls) if c == "censored" and not success(r, c))
        n = len(runs)
        lo, up = cp_lower(k, n), cp_upper(k + cen, n)
        lows.append(lo)
        ups.append(up)
        parts.append({"C": C, "n": n, "successes": k, "censored": cen, "lower": lo, "upper": up})
    if lows and all(lo > SHARE for lo in lows):
        v = REPRODUCED
    elif any(u < SHARE for u in ups):
        v = NOT_REPRODUCED
    else:
        v = UNDECIDED
    n = len(R.seeds)
    km = cp_min_k(n)
    text = "; ".join(f"C/d = {p['C']:g}: {p['successes']}/{p['n']} (+{p['censored']} censored), one-sided 95 % "
                     f"CP bounds [{p['lower']:.3f}, {p['upper']:.3f}]" for p in parts)
    eff = (f"at n = {n} per cohesion the lower bound exceeds {SHARE:g} only with >= {km}/{n} successes "
           f"(share {km / n:.2f})" if km is not None else f"n = {n} cannot decide")
    return Verdict(key, statement, v, f"one-sided 95 % Clopper-Pearson bounds of the share vs {SHARE:g}",
                   n, text, eff, parts)


def finding_a(R: Records) -> Verdict:
    return _share_verdict("a", "cohesion delays erosion but does not limit it: share of samples with "
                          f"Me/M0 >= {SUCCESS_FRACTION:g} at T, per cohesion", R, lambda r, c: c == "success")


def finding_a2(R: Records) -> Verdict:
    def residue(r, c):
        j = _j(r)
        f = j.get("fraction_T")
        return f is not None and SUCCESS_FRACTION <= f < 1.0 and bool(j.get("residue_on_walls"))
    return _share_verdict("a2", f"the residue: share of runs ending with Me/M0 in [{SUCCESS_FRACTION:g}, 1) and "
                          "every grain left touching a wall, per cohesion", R, residue)


def later_sign(lo: dict, hi: dict):
    """+1: the higher cohesion later; -1: earlier; None: left out (both censored, or equal)."""
    (b0, c0), (b1, c1) = (lo["bound"], lo["censored"]), (hi["bound"], hi["censored"])
    if c0 and c1:
        return None
    if c1 and not c0:
        return 1 if b1 >= b0 else None
    if c0 and not c1:
        return -1 if b1 <= b0 else None
    return 1 if b1 > b0 else (-1 if b1 < b0 else None)


def _km(R, C, seeds):
    obs = [R.get(s, C)["t25"] for s in seeds if R.get(s, C)]
    return stats.km_median([o["bound"] for o in obs], [o["censored"] for o in obs])


def finding_b(R: Records, boot: dict | None = None) -> Verdict:
    boot = boot or {}
    parts, vs = [], []
    for c0, c1 in zip(R.cohesions, R.cohesions[1:]):
        signs = [later_sign(R.get(s, c0)["t25"], R.get(s, c1)["t25"]) for s in R.seeds
                 if R.get(s, c0) and R.get(s, c1)]
        n = sum(1 for x in signs if x is not None)
        k = sum(1 for x in signs if x == 1)
        p, p_opp = sign_p(k, n), sign_p(n - k, n)
        seeds = np.array(R.seeds)

        def ratio(ix, c0=c0, c1=c1):
            ss = list(seeds[ix])
            a, b = _km(R, c0, ss), _km(R, c1, ss)
            if not math.isfinite(a) or a <= 0:
                return float("nan")
            return b / a

        ci = stats.bootstrap_units(ratio, len(seeds), int(boot.get("resamples", 2000)), 0.95,
                                   int(boot.get("seed", 0)))
        parts.append({"pair": [c0, c1], "n": n, "later": k, "left_out": len(signs) - n, "p": p, "p_opposite": p_opp,
                      "median_ratio": ci.value, "ratio_lo": ci.lo, "ratio_hi": ci.hi})
        vs.append(REPRODUCED if p < ALPHA else NOT_REPRODUCED if p_opp < ALPHA else UNDECIDED)
    v = (REPRODUCED if vs and all(x == REPRODUCED for x in vs) else
         NOT_REPRODUCED if any(x == NOT_REPRODUCED for x in vs) else UNDECIDED)
    n = len(R.seeds)
    km = sign_min_k(n)
    text = "; ".join(f"C/d {p['pair'][0]:g} -> {p['pair'][1]:g}: later in {p['later']}/{p['n']} seeds "
                     f"({p['left_out']} left out), p = {p['p']:.4f} (opposite {p['p_opposite']:.4f}); ratio of KM "
                     f"median t(0.25) {stats.Interval(p['median_ratio'], p['ratio_lo'], p['ratio_hi'], n).text()}"
                     for p in parts)
    eff = (f"n = {n} seeds per pair: the sign test decides with >= {km}/{n} seeds agreeing "
           f"(p = {sign_p(km, n):.4f})" if km is not None else f"n = {n} seeds cannot reach p < {ALPHA:g}")
    return Verdict("b", "higher cohesion delays erosion: t(Me/M0 = 0.25) later at the higher of two adjacent "
                   "cohesions, per seed", v, "exact one-sided sign test per adjacent pair", n, text, eff, parts)


def finding_c(R: Records) -> Verdict:
    parts, vs = [], []
    for C in R.cohesions:
        runs = R.runs(C)
        n = len(runs)
        rho = [_j(r).get("spearman_rate_D") for _, r in runs]
        grow = sum(1 for x in rho if x is not None and x > 0)
        fall = 0
        for _, r in runs:
            j = _j(r)
            pk, end = j.get("peak_rate"), j.get("end_rate")
            fall += pk is not None and end is not None and pk > 0 and end < END_DROP * pk
        rho_u = [_j(r).get("spearman_rate_D_unstopped") for _, r in runs]
        grow_u = sum(1 for x in rho_u if x is not None and x > 0)
        pg, pf = sign_p(grow, n), sign_p(fall, n)
        pg_o, pf_o = sign_p(n - grow, n), sign_p(n - fall, n)
        parts.append({"C": C, "n": n, "grows": grow, "falls": fall, "p_grow": pg, "p_fall": pf,
                      "grows_past_peak": grow_u, "p_grow_past_peak": sign_p(grow_u, n),
                      "p_grow_opposite": pg_o, "p_fall_opposite": pf_o})
        vs.append(REPRODUCED if pg < ALPHA and pf < ALPHA else
                  NOT_REPRODUCED if pg_o < ALPHA or pf_o < ALPHA else UNDECIDED)
    v = (REPRODUCED if vs and all(x == REPRODUCED for x in vs) else
         NOT_REPRODUCED if any(x == NOT_REPRODUCED for x in vs) else UNDECIDED)
    n = len(R.seeds)
    km = sign_min_k(n)
    text = "; ".join(f"C/d = {p['C']:g}: Spearman(rate, D) > 0 in {p['grows']}/{p['n']} (p = {p['p_grow']:.4f}), "
                     f"end rate < {END_DROP:g} x peak in {p['falls']}/{p['n']} (p = {p['p_fall']:.4f}); beside it, not "
                     f"stopped at the peak: Spearman > 0 in {p['grows_past_peak']}/{p['n']} (p = {p['p_grow_past_peak']:.4f})"
                     for p in parts)
    eff = (f"per cohesion and part, >= {km}/{n} seeds" if km is not None else f"n = {n} cannot decide")
    return Verdict("c", "the rate grows while the pipe widens and falls when the stock vanishes", v,
                   "exact one-sided sign tests over the seeds, per cohesion and part", n, text, eff, parts)


def finding_d(R: Records) -> Verdict:
    parts, vs = [], []
    for C in R.cohesions:
        runs = R.runs(C)
        ms = []
        for _, r in runs:
            pw = _j(r).get("power") or {}
            ms.append(float(pw["m"]) if pw.get("ok") and pw.get("m") is not None else math.inf)
        med, lo, hi, cov = median_interval(ms)
        lin = [_j(r).get("line") or {} for _, r in runs]
        ok = [x for x in lin if x.get("ok")]
        parts.append({"C": C, "n": len(runs), "m": [None if not math.isfinite(x) else x for x in ms],
                      "median_m": med, "lo": lo, "hi": hi, "coverage": cov, "no_fit": sum(1 for x in ms if math.isinf(x)),
                      "k_d_median": float(np.median([x["k_d"] for x in ok])) if ok else None,
                      "tau_c_median": float(np.median([x["tau_c"] for x in ok])) if ok else None,
                      "r2_median": float(np.median([x["r2"] for x in ok])) if ok else None, "line_fits": len(ok)})
        vs.append(REPRODUCED if M_LO <= lo and hi <= M_HI else
                  NOT_REPRODUCED if hi < M_LO or lo > M_HI else UNDECIDED)
    v = (REPRODUCED if vs and all(x == REPRODUCED for x in vs) else
         NOT_REPRODUCED if any(x == NOT_REPRODUCED for x in vs) else UNDECIDED)
    n = len(R.seeds)

    def f(x):
        return "inf" if x == math.inf else "-inf" if x == -math.inf else f"{x:.3g}"
    text = "; ".join(f"C/d = {p['C']:g}: median m = {f(p['median_m'])} [{f(p['lo'])}, {f(p['hi'])}] "
                     f"({p['no_fit']} without a fit); linear fit: median k_d = "
                     + (f"{p['k_d_median']:.3g} s/m, tau_c = {p['tau_c_median']:.3g} Pa, R² = {p['r2_median']:.3f}"
                        if p["line_fits"] else "–") + f" ({p['line_fits']}/{p['n']} fits)" for p in parts)
    _, lo6, hi6, cov = median_interval(np.arange(n)) if n else (0, 0, 0, 0)
    eff = (f"at n = {n} the interval of the median runs from the {int(lo6) + 1}-th to the {int(hi6) + 1}-th "
           f"smallest m (coverage {cov:.3f}): every seed but {int(lo6)} on each side must lie in "
           f"[{M_LO:.3g}, {M_HI:g}]" if n and math.isfinite(lo6) else f"n = {n} gives no 95 % interval of the median")
    return Verdict("d", "the erosion law is linear: exponent m of rate = k (tau - tau_c)^m", v,
                   "distribution-free 95 % interval of the median m per cohesion vs [2/3, 3/2]", n, text, eff, parts)


def _pair_diffs(R: Records, value, i, j):
    """Per seed value(r_i) - value(r_j) where both exist; and the seeds missing one."""
    d, missing = [], 0
    for s in R.seeds:
        a, b = R.get(s, i), R.get(s, j)
        if a is None or b is None:
            continue
        va, vb = value(a), value(b)
        if va is None or vb is None:
            missing += 1
        else:
            d.append(va - vb)
    return np.array(d, float), missing


def _equivalence(key, statement, R: Records, value, margin_of, unit_text) -> Verdict:
    parts, vs = [], []
    cs = R.cohesions
    for a in range(len(cs)):
        for b in range(a + 1, len(cs)):
            d, missing = _pair_diffs(R, value, cs[b], cs[a])
            margin = margin_of(cs[a], cs[b])
            m90 = t_interval(d, 0.90)
            m95 = t_interval(d, 0.95)
            equiv = (missing == 0 and d.size >= 2 and math.isfinite(margin) and -margin < m90[1] and m90[2] < margin)
            outside = d.size >= 2 and math.isfinite(margin) and (m95[1] > margin or m95[2] < -margin)
            vs.append(REPRODUCED if equiv else NOT_REPRODUCED if outside else UNDECIDED)
            parts.append({"pair": [cs[a], cs[b]], "n": int(d.size), "missing": missing, "mean": m90[0],
                          "ci90": [m90[1], m90[2]], "ci95": [m95[1], m95[2]], "margin": margin})
    v = (REPRODUCED if vs and all(x == REPRODUCED for x in vs) else
         NOT_REPRODUCED if any(x == NOT_REPRODUCED for x in vs) else UNDECIDED)
    n = len(R.seeds)
    text = "; ".join(f"C/d {p['pair'][1]:g} vs {p['pair'][0]:g}: mean {p['mean']:.3g}, 90 % CI "
                     f"[{p['ci90'][0]:.3g}, {p['ci90'][1]:.3g}], 95 % [{p['ci95'][0]:.3g}, {p['ci95'][1]:.3g}], "
                     f"margin ±{p['margin']:.3g}{unit_text}; {p['n']} seeds, {p['missing']} without a fit" for p in parts)
    q = float(sps.t.ppf(0.95, n - 1)) if n >= 2 else float("nan")
    eff = (f"at n = {n}, equivalence needs |mean| + {q:.2f} sd/sqrt({n}) < margin: with mean 0 an sd below "
           f"{math.sqrt(n) / q:.2f} x margin" if n >= 2 else f"n = {n} cannot decide")
    return Verdict(key, statement, v, "TOST: 90 % t-interval within ±margin (reproduced), 95 % t-interval outside "
                   "(not reproduced), per pair of cohesions over the seeds", n, text, eff, parts)


def _line(r):
    return _j(r).get("line") or {}


def finding_e(R: Records) -> Verdict:
    def value(r):
        f = _line(r)
        return math.log(f["k_d"]) if f.get("ok") and f.get("k_d") and f["k_d"] > 0 else None
    return _equivalence("e", "one relation for all cohesions: log(k_d(C_i) / k_d(C_j)) per seed", R, value,
                        lambda a, b: KD_MARGIN, " (log 1.5)")


def finding_e_tauc(R: Records) -> Verdict:
    def value(r):
        f = _line(r)
        return float(f["tau_c"]) if f.get("ok") and f.get("tau_c") is not None else None

    def margin(a, b):
        taus = [_j(r).get("tau_mean_fit") for C in (a, b) for _, r in R.runs(C)]
        taus = [t for t in taus if t is not None and math.isfinite(t)]
        return TAUC_MARGIN * float(np.mean(taus)) if taus else float("nan")
    return _equivalence("e'", "one relation for all cohesions: tau_c(C_i) - tau_c(C_j) per seed [Pa]", R, value,
                        margin, f" Pa ({TAUC_MARGIN:g} x mean tau of the fit windows)")


def collapse_score(x, y, bins: int = COLLAPSE_BINS):
    """eta^2 of log10(y) explained by `bins` quantile bins of log10(x) (1: one curve holds every point)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
    x, y = np.log10(x[ok]), np.log10(y[ok])
    if x.size < 2 * bins:
        return float("nan")
    edges = np.unique(np.quantile(x, np.linspace(0, 1, bins + 1)))
    k = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, max(0, edges.size - 2))
    within = sum(float(np.sum((y[k == b] - y[k == b].mean()) ** 2)) for b in np.unique(k))
    total = float(np.sum((y - y.mean()) ** 2))
    return 1.0 - within / total if total > 0 else float("nan")


def seed_scores(R: Records, bins: int = COLLAPSE_BINS) -> dict:
    """{loading: [score per seed]} over the fit-window points of every cohesion of the seed."""
    out = {ld: [] for ld in LOADINGS}
    for s in R.seeds:
        for ld in LOADINGS:
            xs, ys = [], []
            for C in R.cohesions:
                r = R.get(s, C)
                pts = _j(r).get("points") if r else None
                if pts and pts.get(ld) is not None:
                    xs += [np.nan if v is None else v for v in pts[ld]]
                    ys += [np.nan if v is None else v for v in pts["rate"]]
            out[ld].append(collapse_score(xs, ys, bins))
    return out


def finding_f(R: Records) -> Verdict:
    sc = seed_scores(R)
    parts = []
    for ld in LOADINGS:
        v = np.array(sc[ld], float)
        v = v[np.isfinite(v)]
        m, lo, hi = t_interval(v, 0.95)
        parts.append({"loading": ld, "n": int(v.size), "mean": m, "lo": lo, "hi": hi})
    diffs = []
    for other in LOADINGS[1:]:
        a, b = np.array(sc["tau"], float), np.array(sc[other], float)
        ok = np.isfinite(a) & np.isfinite(b)
        m, lo, hi = t_interval(a[ok] - b[ok], 0.95)
        diffs.append({"pair": ["tau", other], "n": int(ok.sum()), "mean": m, "lo": lo, "hi": hi})
    better = [d for d in diffs if math.isfinite(d["lo"]) and d["lo"] > 0]
    worse = [d for d in diffs if math.isfinite(d["hi"]) and d["hi"] < 0]
    v = (REPRODUCED if diffs and len(better) == len(diffs) else NOT_REPRODUCED if worse else UNDECIDED)
    best = ("tau" if v == REPRODUCED else
            max(worse, key=lambda d: -d["mean"])["pair"][1] if worse else "undecided")
    n = len(R.seeds)
    text = ("; ".join(f"{p['loading']}: {p['mean']:.3f} [{p['lo']:.3f}, {p['hi']:.3f}] ({p['n']} seeds)" for p in parts)
            + "; paired tau - other: " + "; ".join(f"{d['pair'][1]}: {d['mean']:.3f} [{d['lo']:.3f}, {d['hi']:.3f}]"
                                                   for d in diffs) + f"; best decided: {best}")
    q = float(sps.t.ppf(0.975, n - 1)) if n >= 2 else float("nan")
    eff = (f"a paired difference is decided when |mean| > {q:.2f} sd/sqrt({n})" if n >= 2 else f"n = {n} cannot decide")
    return Verdict("f", "the paper's open question: tau collapses the cohesions best (collapse score of each "
                   "candidate loading, per seed)", v, "95 % t-intervals over the seeds of the paired score "
                   "differences", n, text, eff, parts + diffs)


def judge(records: list, boot: dict | None = None) -> list:
    """Every finding's verdict, in the order of KEYS."""
    R = Records(records)
    return [finding_a(R), finding_a2(R), finding_b(R, boot), finding_c(R), finding_d(R), finding_e(R),
            finding_e_tauc(R), finding_f(R)]


def tally(vs: list) -> dict:
    return {k: sum(1 for v in vs if v.verdict == k) for k in (REPRODUCED, NOT_REPRODUCED, UNDECIDED)}
