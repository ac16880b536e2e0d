#!/usr/bin/python3
"""Every measurement of one HET run as analysis.json (the campaign's `analyse` rule).

    analyse_run.py --run RUN_DIR --out RUN_DIR/analysis.json

Scalars (None where undefined), each time to a level with its censoring: a level not reached by the
end of the record is a censored observation t > t_end (t_end = T, or the time a diverged run
stopped), kept as such:
    t25, t50 {value, censored, bound}   t(Me/M0 = 0.25), t(0.5)                  [s]
    final_fraction                      Me/M0 at the end
    peak_rate                           max of (1/A) dMe/dt                       [kg m^-2 s^-1]
    k_d, tau_c, r2, se_k_d, fit_ok      eq. 9 fit (analysis/law.py)
    near_hole_share                     bond failures before t25 within 2 d_mean of the hole walls
    bonds_broken, bonds_created
    rho_rate_t, rho_D_t                 Spearman correlations of finding (c)
    end_rate_ratio                      rate at the end over the peak (finding (a))
    max_mach, max_reynolds              lattice Mach u_max / c_s (c_s = (h/dt)/sqrt(3); timeseries
                                        max_mach is u_max / (h/dt)) and the hole Reynolds number
                                        u_max D / nu at the snapshots, maxima over the run
Series, for the ensemble bands: Me/M0 and rate on a uniform time grid, the snapshots' tau, rate,
D/H, Mach and the candidate loadings of the regime map.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parents[1] / "verification"))
from analysis import erosion, measure, rundata  # noqa: E402
import run_het  # noqa: E402
from analysis.pipeline import analyse_run  # noqa: E402

GRID_POINTS = 201  # points of the uniform time grid of the series
SQRT3 = math.sqrt(3.0)


def _num(v):
    if v is None:
        return None
    v = float(v)
    return v if math.isfinite(v) else None


def _series(x):
    return [None if not math.isfinite(float(v)) else float(v) for v in np.asarray(x, dtype=float)]


def censored_time(t_level, t_end: float) -> dict:
    """A time to a level: observed, or censored at the end of the record (t > t_end)."""
    if t_level is None:
        return {"value": None, "censored": True, "bound": float(t_end)}
    return {"value": float(t_level), "censored": False, "bound": float(t_level)}


def analyse(run_dir: Path) -> dict:
    return measure_run(run_dir)[0]


def measure_run(run_dir: Path, window: float | None = None):
    """analysis.json of the run, and its pipeline analysis (analysis/pipeline.py; None without
    particle snapshots, e.g. a diverged run) for a caller that also draws it; window: the rate's
    window W [s] (default: automatic)."""
    run_dir = Path(run_dir)
    meta = json.loads((run_dir / "het_meta.json").read_text())
    summary = json.loads((run_dir / "summary.json").read_text())
    status = summary.get("status")
    out = {"tag": meta.get("tag", run_dir.name), "seed": meta.get("seed"), "C": float(meta["cohesion_over_d"]),
           "dP": float(meta["dP"]), "T": float(meta["T"]), "variant": meta.get("variant", "base"),
           "status": status, "h": _num(meta.get("h")), "resumed": meta.get("resumed", False),
           # the solver's wall time, or (a diverged run of an lbde before it wrote one) the job's own,
           # measured by the campaign (het_meta.json)
           "wall_time_s": _num(summary["wall_time_s"] if summary.get("wall_time_s") is not None
                               else meta.get("wall_time_s")),
           "steps": run_het.steps_made(summary),  # a diverged run's up to the step it diverged at
           "dem_steps": summary.get("dem_steps"),
           "local_damping": _num(meta.get("local_damping")), "radius_factor": _num(meta.get("radius_factor"))}
    sc = summary.get("scene") or {}
    dem, cpl = sc.get("dem") or {}, sc.get("coupling") or {}
    out["choices"] = {"dem.local_damping": dem.get("local_damping"), "coupling.radius_factor": cpl.get("radius_factor"),
                      "dem.bond_walls": dem.get("bond_walls"), "dem.bond_gap": dem.get("bond_gap"),
                      "dem.safety": dem.get("safety"), "domain.h": (sc.get("domain") or {}).get("h"),
                      "collision.lambda": (sc.get("collision") or {}).get("lambda"),
                      "collision.model": (sc.get("collision") or {}).get("model"),
                      "run.max_mach": (sc.get("run") or {}).get("max_mach"),
                      "dem_substeps": (summary.get("dem") or {}).get("substeps")}
    out["adaptive_step"] = summary.get("adaptive_step")  # n_min, changes, u/C at the looks (summary.json)
    out["ms_per_step"] = (1000.0 * out["wall_time_s"] / out["steps"]) if out["steps"] and out["wall_time_s"] else None
    diverged = status == "diverged"
    run = rundata.load_run(run_dir, allow_diverged=diverged)
    ts = run.timeseries
    t = np.asarray(ts["time"], dtype=float)
    t_end = float(t[-1]) if t.size else 0.0
    out["t_end"] = t_end
    m0 = float(meta["M0"])
    frac = erosion.eroded_fraction(ts["removed_mass"], m0)
    nu = float(((summary.get("scene") or {}).get("fluid") or {}).get("nu", 1e-6))
    a = None
    if run.snapshots:
        a = analyse_run(run, window=window)
    # times to the levels, censored at the end of the record
    for lv, key in ((0.25, "t25"), (0.5, "t50")):
        out[key] = censored_time(erosion.time_to_fraction(t, frac, lv), t_end)
    out["final_fraction"] = float(frac[-1]) if frac.size else None
    # tau at the end from the eroded mass, D_mass = d_h + Me / (rho_d L t) (eq. 10): defined for
    # diverged runs too, which keep no particle snapshots
    L, H, d_h, th = float(meta["L"]), float(meta["H"]), float(meta["d_h"]), float(meta["thickness"])
    rho_d = m0 / (L * (H - d_h) * th)
    me_end = float(ts["removed_mass"][-1]) if t.size else 0.0
    out["tau_end_mass"] = float(erosion.shear_stress(d_h + me_end / (rho_d * L * th), out["dP"], L))
    out["mach_end"] = None
    out["bonds_broken"] = int(ts["bonds_broken"][-1]) if "bonds_broken" in ts and t.size else None
    out["bonds_created"] = (summary.get("dem") or {}).get("bonds_created")
    mach = SQRT3 * np.asarray(ts.get("max_mach", np.zeros_like(t)), dtype=float)
    simulated = np.isfinite(mach)  # NaN where an emptied run's record was continued (rundata)
    out["max_mach"] = float(np.max(mach[simulated])) if simulated.any() else None
    out["mach_end"] = float(mach[simulated][-1]) if simulated.any() else None
    out["emptied_at"] = float(summary["time"]) if summary.get("emptied") else None
    grid = np.linspace(0.0, out["T"], GRID_POINTS)
    inside = grid <= t_end + 1e-12
    fr_grid = np.where(inside, np.interp(grid, t, frac) if t.size else 0.0, np.nan)
    out["series"] = {"t": _series(grid), "fraction": _series(fr_grid)}
    # The LB step (run.max_mach: dt = n dt_DE, timeseries dt_lb, lb_substeps, lambda) and u/C (the paper's
    # M, max_mach) on the same grid: n and lambda+ hold from one row to the next (step-wise), u/C as drawn.
    if t.size:
        row = np.clip(np.searchsorted(t, grid, side="right") - 1, 0, t.size - 1)
        uc = np.asarray(ts["max_mach"], dtype=float) if "max_mach" in ts else np.full(t.shape, np.nan)
        out["series"]["u_over_C"] = _series(np.where(inside, uc[row], np.nan))
        for col, key in (("lb_substeps", "lb_n"), ("lambda", "lambda_plus")):
            if col in ts:
                out["series"][key] = _series(np.where(inside, np.asarray(ts[col], dtype=float)[row], np.nan))
    if a is not None:
        fit = a.fit
        r_rate, r_d = a.growth_correlations()
        out.update({"peak_rate": _num(a.peak_rate), "fit_ok": bool(fit.ok), "fit_reason": fit.reason,
                    "k_d": _num(fit.k_d) if fit.ok else None, "tau_c": _num(fit.tau_c) if fit.ok else None,
                    "r2": _num(fit.r2) if fit.ok else None, "se_k_d": _num(fit.se_k_d) if fit.ok else None,
                    "rho_rate_t": _num(r_rate), "rho_D_t": _num(r_d), "end_rate_ratio": _num(a.end_rate_ratio),
                    "d_mean": float(a.d_mean), "window": _num(a.window)})
        rate_grid = np.where(inside, np.interp(grid, a.t_rate, a.rate) if a.t_rate.size else np.nan, np.nan)
        out["series"]["rate"] = _series(rate_grid)
        # snapshots: tau (eq. 10), rate, D/H, the hole's Mach and Reynolds numbers, candidate loadings
        mach_s = np.interp(a.t_snap, t, mach) if t.size else np.full(a.t_snap.size, np.nan)
        u_s = np.interp(a.t_snap, t, ts["max_velocity"]) if "max_velocity" in ts else np.nan * a.t_snap
        re_s = u_s * a.D / nu
        fx = np.abs(np.interp(a.t_snap, t, ts["hydro_fx_total"])) if "hydro_fx_total" in ts else np.nan * a.t_snap
        n_act = np.interp(a.t_snap, t, ts["particles_active"]) if "particles_active" in ts else np.nan * a.t_snap
        bond = out["C"] * a.d_mean  # bond strength C = (C/d) d, per unit depth
        drag_over_bond = fx / np.maximum(n_act, 1.0) / bond if bond > 0 else np.full(a.t_snap.size, np.nan)
        out["snap"] = {"t": _series(a.t_snap), "tau": _series(a.tau), "rate": _series(a.rate_snap),
                       "D_over_H": _series(a.d_over_h), "mach": _series(mach_s), "reynolds": _series(re_s),
                       "tau_over_cohesion": _series(a.tau * float(meta["thickness"]) / out["C"]),
                       "drag_over_bond": _series(drag_over_bond)}
        ok = np.isfinite(re_s)
        out["max_reynolds"] = float(np.max(re_s[ok])) if ok.any() else None
        try:
            from analysis.bonds import bond_mechanism  # the single-run report's bond-failure analysis
            bm = bond_mechanism(a)
        except Exception:  # noqa: BLE001 - no bond_breaks.csv or an empty one
            bm = None
        out["near_hole_share"] = _num(bm["near_hole_share"]) if bm else None
        out["near_hole_band_share"] = _num(bm["near_hole_band_share"]) if bm else None
    out["judge"] = judge_block(run, a, out, mach / SQRT3)
    if a is None:
        out.update({"peak_rate": None, "fit_ok": False, "fit_reason": "no particle snapshots (diverged run)",
                    "k_d": None, "tau_c": None, "r2": None, "se_k_d": None, "rho_rate_t": None, "rho_D_t": None,
                    "end_rate_ratio": None, "near_hole_share": None, "max_reynolds": None})
    return out, a


def judge_block(run, a, out: dict, u_over_c) -> dict:
    """The measurements the verdicts judge (analysis/measure.py, analysis/verdicts.py)."""
    j = {"fraction_T": out.get("final_fraction"), "left_last_quarter": None, "residue_on_walls": None,
         "line": {"ok": False, "reason": "no particle snapshots"}, "power": {"ok": False}, "bonelli": {"ok": False}}
    ok = np.isfinite(u_over_c)
    j["max_u_over_c"] = float(np.max(u_over_c[ok])) if ok.any() else None
    if a is None:
        return j
    m = measure.measure(run, a.D, seed=int(out.get("seed") or 0))
    sel = m.fit_mask
    j.update({
        "left_last_quarter": m.left_last_quarter, "residue_on_walls": m.residue_on_walls,
        "dps_source": m.dps_source, "lag": _num(m.lag), "onset": _num(m.t_snap[m.onset_index])
        if m.onset_index is not None else None,
        "line": {k: (_num(v) if isinstance(v, float) else v) for k, v in vars(m.line).items()},
        "power": {k: (_num(v) if isinstance(v, float) else v) for k, v in vars(m.power).items()},
        "bonelli": {k: (_num(v) if isinstance(v, float) else v) for k, v in m.bonelli.items()},
        "spearman_rate_D": _num(m.spearman_rate_D), "spearman_rate_D_unstopped": _num(m.spearman_rate_D_unstopped), "peak_rate": _num(m.peak_rate), "end_rate": _num(m.end_rate),
        "fit_windows": int(sel.sum()), "fit_end_reason": m.fit_end_reason,
        "fit_t": [_num(m.win_t0[0]) if sel.any() else None, _num(m.win_t1[m.fit_end]) if sel.any() else None],
        "fit_max_u_over_c": _num(np.nanmax(m.win_mach[sel])) if sel.any() and np.isfinite(m.win_mach[sel]).any() else None,
        "tau_mean_fit": _num(np.mean(m.win_tau[sel])) if sel.any() else None,
        "points": {"rate": _series(m.win_rate[sel]), **{k: _series(v[sel]) for k, v in m.win_load.items()}},
        "windows": {"t0": _series(m.win_t0), "t1": _series(m.win_t1), "rate": _series(m.win_rate),
                    "D_over_H": _series(m.win_D / a.H), "tau": _series(m.win_tau), "u_over_c": _series(m.win_mach)},
        "snap": {"t": _series(m.t_snap), "loss_fraction": _series(m.loss / m.ms[0] if m.ms.size and m.ms[0] > 0
                                                                 else m.loss),
                 "dps_over_dP": _series(m.dps / out["dP"]), "D_over_H": _series(m.D / a.H)},
    })
    return j


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run", type=Path, required=True)
    ap.add_argument("--out", type=Path, required=True)
    a = ap.parse_args(argv)
    res = analyse(a.run)
    tmp = a.out.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(res, allow_nan=False))
    tmp.rename(a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
