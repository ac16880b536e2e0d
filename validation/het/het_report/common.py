"""Helpers of the HET report: number formats, summary.json access, the run's label, loadings."""
from __future__ import annotations

import math

from analysis import erosion
from analysis.pipeline import RunAnalysis


ONSET_FRACTION = 0.01  # extra runs: a run "erodes" when its final Me/M0 reaches 1 %


COLOURS = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown"]


def num(v, spec=".4g", none="–") -> str:
    if v is None:
        return none
    if isinstance(v, float) and not math.isfinite(v):
        return "nan"
    return format(v, spec)


def get(d: dict, *keys, default=None):
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return default
        d = d[k]
    return d


def last(ts: dict, col: str):
    """Last value of a timeseries column as an int, None if absent or empty."""
    return int(ts[col][-1]) if col in ts and ts[col].size else None


def label(a: RunAnalysis) -> str:
    return f"C/d = {a.cohesion:g} N/m"


def de_steps_per_s(summary: dict) -> float:
    """DE steps per wall-clock second: dem_steps / wall_time_s (or the summary's own value); without
    dem_steps, LB steps x DE substeps (the coupling's sub-cycling, paper section 2.3)."""
    if "dem_steps_per_s" in summary:
        return float(summary["dem_steps_per_s"])
    steps, wall = summary.get("dem_steps"), summary.get("wall_time_s")
    if steps is None and get(summary, "dem", "substeps") is not None:
        steps = summary.get("steps", 0) * get(summary, "dem", "substeps")  # dt = n dt_DE, paper 2.3
    return float(steps) / float(wall) if steps is not None and wall else float("nan")


def force_ratio(meta: dict) -> float:
    """tau0 t / (C/d): initial wall shear force on one grain, tau0 d t with tau0 = (d_h/2) dP / L
    (eq. 10), over its bond strength C = (C/d) d; d cancels."""
    tau0 = erosion.shear_stress(float(meta["d_h"]), float(meta["dP"]), float(meta["L"]))  # eq. 10
    c = float(meta["cohesion_over_d"])
    return float(tau0) * float(meta["thickness"]) / c if c > 0 else float("inf")


def run_damping(r) -> float:
    """The run's Cundall local damping coefficient (het_meta.json, else the scene in summary.json)."""
    v = r.meta.get("local_damping", get(r.summary, "scene", "dem", "local_damping", default=0.0))
    return float(v or 0.0)


def study_groups(extra: list, key: str, fixed: tuple) -> dict:
    """Runs grouped by the values of `fixed` (keys), each group sorted by `key`; groups of one run dropped."""
    groups = {}
    for e in extra:
        groups.setdefault(tuple(e[k] for k in fixed), []).append(e)
    return {g: sorted(es, key=lambda e: e[key]) for g, es in sorted(groups.items())
            if len({e[key] for e in es}) > 1}
