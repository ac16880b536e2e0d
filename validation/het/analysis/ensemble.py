"""The paper's findings (a)-(e) judged on an ensemble of samples (seeds x cohesions, paired).

Each finding is a statistic of the ensemble, its bootstrap interval over the seeds (stats.py) and a
criterion; the verdict is "reproduced" (the whole interval meets it), "not reproduced" (none of it
does) or "undecided" (the interval straddles the limit, or the statistic cannot be measured). The
limits are those of findings.py (the single-sample checks), next to the paper's statements there;
this module adds only what an ensemble needs:

(a)  Me/M0 increases and levels off below 1 (Fig. 5): the share of runs with a final Me/M0 in
     [FINAL_MIN, 1) and an end rate <= LEVEL_OFF_MAX x peak; criterion: > SHARE_MIN (most samples).
(a') cohesion delays but does not limit erosion: the delay is finite if every cohesion's samples
     reach Me/M0 = 0.25 within T; statistic: the smallest share over the cohesions; > SHARE_MIN.
     A run that does not reach it within T is censored (t > T): not reproduced only if the runs
     that miss it have levelled off (or never eroded); undecided while one of them is still eroding.
(b)  higher cohesion delays erosion (Figs. 5, 6): over the seeds, the adjacent cohesion pairs and the
     levels 0.25 and 0.5, the share of paired comparisons in which the higher cohesion reaches the
     level later (stats.later: censored observations count where they decide, 0.5 where they do
     not); criterion: > 1/2. Beside it, the Kaplan-Meier medians of t(0.25), t(0.5) per cohesion.
(c)  the rate grows while the hole widens (Fig. 6): the mean over the eroding runs of the smaller of
     the two Spearman correlations (rate, t) and (D, t); criterion >= GROWTH_MIN.
(d)  the linear law eq. 9 holds (Fig. 7): the mean R^2 of the fits; criterion >= R2_MIN.
(e)  similar k_d (Fig. 7): the spread max/min over the cohesions of the geometric-mean k_d of each
     cohesion (each cohesion with at least MIN_FITS fitted samples); criterion <= SPREAD_MAX.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import stats
from .findings import FINAL_MIN, GROWTH_MIN, LEVEL_OFF_MAX, R2_MIN, SPREAD_MAX

SHARE_MIN = 0.5   # (a), (a'): "most samples" behave so
LATER_MIN = 0.5   # (b): more paired comparisons later than earlier
MIN_FITS = 2      # (e): fitted samples a cohesion needs to enter the k_d spread
LEVELS = ("t25", "t50")
QUANTITIES = (  # key, label, unit
    ("t25", "t(Me/M0 = 0.25)", "s"), ("t50", "t(Me/M0 = 0.5)", "s"), ("final_fraction", "Me/M0 at the end", "-"),
    ("peak_rate", "peak erosion rate", "kg m^-2 s^-1"), ("k_d", "k_d", "s/m"), ("tau_c", "tau_c", "Pa"),
    ("r2", "R² of the fit", "-"), ("near_hole_share", "share of bond failures near the hole walls", "-"),
    ("bonds_broken", "bonds broken", "-"))


def still_eroding(r: dict) -> bool:
    """The run's rate at the end is above LEVEL_OFF_MAX x its peak (it has not levelled off)."""
    end = r.get("end_rate_ratio")
    return end is not None and end > LEVEL_OFF_MAX


@dataclass
class EnsembleFinding:
    key: str
    statement: str
    ci: stats.Interval
    criterion: stats.Criterion
    verdict: str
    details: str

    def threshold(self) -> dict:
        """One row of result.json["thresholds"] (pass = reproduced)."""
        return {"name": f"({self.key}) {self.statement}", "value": self.ci.value, "lo": self.ci.lo,
                "hi": self.ci.hi, "limit": self.criterion.text(), "verdict": self.verdict,
                "pass": self.verdict == stats.REPRODUCED}


class Ensemble:
    """Runs (analysis.json dicts) indexed by seed and cohesion."""

    def __init__(self, records: list, resamples: int = 4000, level: float = 0.95, seed: int = 0):
        self.records = list(records)
        self.seeds = sorted({int(r["seed"]) for r in records})
        self.cohesions = sorted({float(r["C"]) for r in records})
        self.by = {(int(r["seed"]), float(r["C"])): r for r in records}
        self.resamples, self.level, self.seed = resamples, level, seed

    def get(self, s, C):
        return self.by.get((s, C))

    def boot(self, stat) -> stats.Interval:
        """stat(list of seeds, repetitions allowed) -> float, bootstrapped over the seeds."""
        seeds = np.array(self.seeds)
        return stats.bootstrap_units(lambda ix: stat(list(seeds[ix])), len(seeds), self.resamples,
                                     self.level, self.seed)

    # ------------------------------------------------------------------ quantities
    def values(self, key: str, C: float, seeds=None) -> list:
        out = []
        for s in (self.seeds if seeds is None else seeds):
            r = self.get(s, C)
            if r is None:
                continue
            v = r.get(key)
            if isinstance(v, dict):  # a censored time: the bound (a lower bound when censored)
                v = v["bound"]
            out.append(np.nan if v is None else float(v))
        return out

    def quantity(self, key: str, C: float) -> dict:
        """n, mean, sd, bootstrap interval of the mean; for times also the censored count and the
        Kaplan-Meier median with its interval (censored times enter the mean at their bound, so
        that mean is a lower bound when any is censored)."""
        vals = self.values(key, C)
        d = stats.describe(vals, self.resamples, self.level, self.seed)
        if key in LEVELS:
            obs = [self.get(s, C)[key] for s in self.seeds if self.get(s, C)]
            d["censored"] = sum(1 for o in obs if o["censored"])
            d["km_median"] = self.km(key, C, self.seeds)
            ci = self.boot(lambda ss: self.km(key, C, ss))
            d["km_lo"], d["km_hi"] = ci.lo, ci.hi
            d["bound_T"] = max((o["bound"] for o in obs if o["censored"]), default=None)
        return d

    def km(self, key, C, seeds) -> float:
        obs = [self.get(s, C)[key] for s in seeds if self.get(s, C)]
        return stats.km_median([o["bound"] for o in obs], [o["censored"] for o in obs])

    # ------------------------------------------------------------------ statistics of a set of seeds
    @staticmethod
    def _levels_off(r) -> bool:
        fin, end = r.get("final_fraction"), r.get("end_rate_ratio")
        return fin is not None and end is not None and FINAL_MIN <= fin < 1.0 and end <= LEVEL_OFF_MAX

    def stat_a(self, ss) -> float:
        v = [self._levels_off(self.get(s, C)) for s in ss for C in self.cohesions if self.get(s, C)]
        return float(np.mean(v)) if v else float("nan")

    def stat_a_finite(self, ss) -> float:
        v = [np.mean([not self.get(s, C)["t25"]["censored"] for s in ss if self.get(s, C)])
             for C in self.cohesions if any(self.get(s, C) for s in ss)]
        return float(min(v)) if v else float("nan")

    def stat_b(self, ss) -> float:
        v = []
        for s in ss:
            for c0, c1 in zip(self.cohesions, self.cohesions[1:]):
                r0, r1 = self.get(s, c0), self.get(s, c1)
                if r0 is None or r1 is None:
                    continue
                for key in LEVELS:
                    v.append(stats.later((r0[key]["bound"], r0[key]["censored"]),
                                         (r1[key]["bound"], r1[key]["censored"])))
        return float(np.mean(v)) if v else float("nan")

    @staticmethod
    def _growth(r):
        a, b = r.get("rho_rate_t"), r.get("rho_D_t")
        return min(a, b) if a is not None and b is not None else None

    def stat_c(self, ss) -> float:
        v = [self._growth(self.get(s, C)) for s in ss for C in self.cohesions if self.get(s, C)]
        v = [x for x in v if x is not None]
        return float(np.mean(v)) if v else float("nan")

    def stat_d(self, ss) -> float:
        v = [self.get(s, C).get("r2") for s in ss for C in self.cohesions if self.get(s, C)]
        v = [x for x in v if x is not None]
        return float(np.mean(v)) if v else float("nan")

    def stat(self, key: str):
        return {"a": self.stat_a, "a'": self.stat_a_finite, "b": self.stat_b, "c": self.stat_c,
                "d": self.stat_d, "e": self.kd_spread}[key]

    def effect(self, other: "Ensemble", key: str) -> stats.Interval:
        """Change of finding `key`'s statistic from this ensemble to `other` on their common seeds,
        paired (the same resampled seeds in both), with its bootstrap interval."""
        seeds = np.array(sorted(set(self.seeds) & set(other.seeds)))
        f0, f1 = self.stat(key), other.stat(key)
        return stats.bootstrap_units(lambda ix: f1(list(seeds[ix])) - f0(list(seeds[ix])), len(seeds),
                                     self.resamples, self.level, self.seed)

    # ------------------------------------------------------------------ findings
    def finding_a(self) -> EnsembleFinding:
        good = self._levels_off

        ci = self.boot(self.stat_a)
        crit = stats.Criterion(">", SHARE_MIN)
        per = ", ".join(f"C/d = {C:g}: {sum(good(self.get(s, C)) for s in self.seeds if self.get(s, C))}"
                        f"/{sum(1 for s in self.seeds if self.get(s, C))}" for C in self.cohesions)
        return EnsembleFinding("a", "Me/M0 increases and levels off below 1: share of runs with a final "
                               f"Me/M0 in [{FINAL_MIN:g}, 1) and an end rate <= {LEVEL_OFF_MAX:g} x peak",
                               ci, crit, stats.verdict(ci, crit), f"runs satisfying it: {per}")

    def finding_a_finite(self) -> EnsembleFinding:
        def reached(s, C):
            return not self.get(s, C)["t25"]["censored"]
        ci = self.boot(self.stat_a_finite)
        crit = stats.Criterion(">", SHARE_MIN)
        per = []
        for C in self.cohesions:
            n = [s for s in self.seeds if self.get(s, C)]
            k = sum(reached(s, C) for s in n)
            T = max(self.get(s, C)["t25"]["bound"] for s in n) if n else float("nan")
            per.append(f"C/d = {C:g}: {k}/{len(n)} reach 0.25 (censored: t > {T:.3g} s)" if k < len(n)
                       else f"C/d = {C:g}: {k}/{len(n)} reach 0.25")
        v = stats.verdict(ci, crit)
        # a censored run still eroding at T may reach the level later: it cannot refute a finite delay
        eroding = [self.get(s, C) for s in self.seeds for C in self.cohesions
                   if self.get(s, C) and not reached(s, C) and still_eroding(self.get(s, C))]
        if v == stats.NOT_REPRODUCED and eroding:
            v = stats.UNDECIDED
            per.append(f"{len(eroding)} censored run(s) still eroding at T (end rate > {LEVEL_OFF_MAX:g} x "
                       "peak): a longer T decides")
        return EnsembleFinding("a'", "cohesion delays but does not limit erosion (the delay is finite): "
                               "smallest share over the cohesions of samples reaching Me/M0 = 0.25 within T",
                               ci, crit, v, "; ".join(per))

    def finding_b(self) -> EnsembleFinding:
        ci = self.boot(self.stat_b)
        crit = stats.Criterion(">", LATER_MIN)
        parts = []
        for key, lv in zip(LEVELS, ("0.25", "0.5")):
            meds = []
            for C in self.cohesions:
                m = self.km(key, C, self.seeds)
                meds.append(f"{m:.3g} s" if math.isfinite(m) else "> T")
            parts.append(f"KM median t({lv}) = " + ", ".join(meds))
        return EnsembleFinding("b", "higher cohesion delays erosion: share of paired comparisons (seed, "
                               "adjacent cohesions, levels 0.25 and 0.5) in which the higher cohesion is later",
                               ci, crit, stats.verdict(ci, crit),
                               f"for C/d = {', '.join(f'{c:g}' for c in self.cohesions)} N/m: " + "; ".join(parts)
                               + " (censored runs enter as t > T)")

    def finding_c(self) -> EnsembleFinding:
        ci = self.boot(self.stat_c)
        n = sum(1 for r in self.records if self._growth(r) is not None)
        crit = stats.Criterion(">=", GROWTH_MIN)
        return EnsembleFinding("c", "the rate grows while the hole widens: mean over eroding runs of min "
                               "Spearman (rate, t), (D, t)", ci, crit, stats.verdict(ci, crit),
                               f"{n} of {len(self.records)} runs measurable")

    def finding_d(self) -> EnsembleFinding:
        ci = self.boot(self.stat_d)
        n = sum(1 for r in self.records if r.get("r2") is not None)
        crit = stats.Criterion(">=", R2_MIN)
        return EnsembleFinding("d", "the linear erosion law (eq. 9) holds: mean R² of the fits", ci, crit,
                               stats.verdict(ci, crit), f"{n} of {len(self.records)} runs fitted")

    def kd_spread(self, ss) -> float:
        gm = []
        for C in self.cohesions:
            k = [self.get(s, C).get("k_d") for s in ss if self.get(s, C)]
            k = [x for x in k if x is not None and x > 0]
            if len(k) >= MIN_FITS:
                gm.append(math.exp(float(np.mean(np.log(k)))))
        return max(gm) / min(gm) if len(gm) >= 2 else float("nan")

    def finding_e(self) -> EnsembleFinding:
        ci = self.boot(self.kd_spread)
        crit = stats.Criterion("<=", SPREAD_MAX)
        parts = []
        for C in self.cohesions:
            k = [x for x in self.values("k_d", C) if math.isfinite(x) and x > 0]
            gm = math.exp(float(np.mean(np.log(k)))) if k else float("nan")
            parts.append(f"C/d = {C:g}: geometric mean k_d = {gm:.3g} s/m over {len(k)} fits")
        note = "" if math.isfinite(ci.value) else f" (fewer than two cohesions with >= {MIN_FITS} fits)"
        return EnsembleFinding("e", "similar k_d across cohesions: spread max/min of the geometric-mean "
                               "k_d per cohesion", ci, crit, stats.verdict(ci, crit), "; ".join(parts) + note)

    def findings(self) -> list:
        return [self.finding_a(), self.finding_a_finite(), self.finding_b(), self.finding_c(),
                self.finding_d(), self.finding_e()]
