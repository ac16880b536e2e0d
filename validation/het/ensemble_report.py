#!/usr/bin/python3
"""HET validation report of a campaign (the workflow's `report` rule): the paper's findings judged on
the ensemble of samples, the studies of the choices the paper leaves open, grid convergence, the
regime map, the Mach and Reynolds numbers reached.

    ensemble_report.py --work CAMPAIGN_DIR --config-json JSON --reports REPORTS

Reads CAMPAIGN_DIR/runs/<tag>/analysis.json (analyse_run.py) for every run of the configuration
(workflow/campaign.py) and writes REPORTS/validation/het/: result.json (the harness schema, kind
"validation"), report.md, report.html (figures inlined) and the figures. The findings' verdicts
(analysis/verdicts.py) are in result.json "findings" and on the first screen; the case's verdict is
the pipeline's (every run analysed, every run ok or diverged), never a finding's; the exit status is
0 whenever the report was written.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import platform
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE / "workflow"))
sys.path.insert(0, str(HERE.parents[1] / "verification"))
import campaign as campaign_mod  # noqa: E402
import het_baseline  # noqa: E402
from analysis import ensemble, findings, rundata, stats, verdicts  # noqa: E402
from analysis.pipeline import analyse_run  # noqa: E402
from harness import figures as hfig  # noqa: E402
from harness import report as hreport  # noqa: E402
from het_report import figures as single_fig  # noqa: E402  (the single-run report's figures)
from het_report.common import COLOURS, ONSET_FRACTION  # noqa: E402
from het_report.prose import REFERENCE  # noqa: E402
from het_report import verdict_report as vrep  # noqa: E402

import matplotlib.pyplot as plt  # noqa: E402

CASE = "het"
TITLE = "Hole Erosion Test: piping erosion of a cohesive 2D disk packing, judged on an ensemble of samples"
COLLAPSE_BINS = 8       # regime map: quantile bins of a candidate loading for the collapse score
MACH_MAX = 0.3          # lattice Mach beyond which the LB's compressibility error, O(Ma^2), exceeds ~10 %:
                        # a run past it has left the resolved (low-Mach) regime


def _f(v, spec=".3g"):
    if v is None:
        return "–"
    v = float(v)
    if math.isnan(v):
        return "nan"
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    return format(v, spec)


def _ci(d, spec=".3g"):
    return f"{_f(d['mean'], spec)} ± {_f(d['sd'], '.2g')} [{_f(d['lo'], spec)}, {_f(d['hi'], spec)}]"


def load(work: Path, tags) -> dict:
    out = {}
    for t in tags:
        p = work / "runs" / t / "analysis.json"
        out[t] = json.loads(p.read_text())
    return out


def ens(recs, boot) -> ensemble.Ensemble:
    return ensemble.Ensemble(recs, resamples=int(boot.get("resamples", 4000)),
                             level=float(boot.get("level", 0.95)), seed=int(boot.get("seed", 0)))


# ----------------------------------------------------------------------------- figures

def _bands(curves):
    a = np.array([[np.nan if v is None else v for v in c] for c in curves], dtype=float)
    with np.errstate(all="ignore"):
        import warnings
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            return (np.nanmedian(a, axis=0), np.nanpercentile(a, 10, axis=0), np.nanpercentile(a, 90, axis=0))


def fig_band(e: ensemble.Ensemble, key: str, ylabel: str, title: str):
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    drawn = False
    for k, C in enumerate(e.cohesions):
        rs = [e.get(s, C) for s in e.seeds if e.get(s, C) and key in e.get(s, C)["series"]]
        if not rs:
            continue
        t = np.array(rs[0]["series"]["t"], dtype=float)
        med, p10, p90 = _bands([r["series"][key] for r in rs])
        c = COLOURS[k % 6]
        ax.fill_between(t, p10, p90, color=c, alpha=0.25, lw=0)
        ax.plot(t, med, "-", color=c, lw=1.5, label=f"C/d = {C:g} N/m: median of {len(rs)} samples, 10-90 % band")
        drawn = True
    if not drawn:
        plt.close(fig)
        return None
    ax.set_xlabel("time t [s]")
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    return fig


def _binned(x, y, nbins=10):
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y)
    x, y = x[ok], y[ok]
    if x.size < 3:
        return None
    edges = np.unique(np.quantile(x, np.linspace(0, 1, nbins + 1)))
    if edges.size < 2:
        return None
    k = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, edges.size - 2)
    xc, med, lo, hi = [], [], [], []
    for b in range(edges.size - 1):
        sel = k == b
        if sel.sum() >= 2:
            xc.append(np.median(x[sel]))
            med.append(np.median(y[sel]))
            lo.append(np.percentile(y[sel], 10))
            hi.append(np.percentile(y[sel], 90))
    return np.array(xc), np.array(med), np.array(lo), np.array(hi)


def snap_points(recs, xkey, max_d_over_h=0.75):
    xs, ys = [], []
    for r in recs:
        sn = r.get("snap")
        if not sn:
            continue
        x = np.array([np.nan if v is None else v for v in sn[xkey]], float)
        y = np.array([np.nan if v is None else v for v in sn["rate"]], float)
        dh = np.array([np.nan if v is None else v for v in sn["D_over_H"]], float)
        ok = np.isfinite(x) & np.isfinite(y) & (dh <= max_d_over_h)
        xs.append(x[ok])
        ys.append(y[ok])
    return (np.concatenate(xs), np.concatenate(ys)) if xs else (np.zeros(0), np.zeros(0))


def fig_rate_vs(e_recs_by_C: dict, xkey: str, xlabel: str, title: str, logx=False):
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    drawn = False
    for k, (C, recs) in enumerate(sorted(e_recs_by_C.items())):
        x, y = snap_points(recs, xkey)
        b = _binned(x, y)
        if b is None:
            continue
        c = COLOURS[k % 6]
        ax.plot(x, y, ".", color=c, ms=2, alpha=0.3)
        ax.fill_between(b[0], b[2], b[3], color=c, alpha=0.25, lw=0)
        ax.plot(b[0], b[1], "o-", color=c, ms=3, lw=1.4, label=f"C/d = {C:g} N/m: binned median, 10-90 %")
        drawn = True
    if not drawn:
        plt.close(fig)
        return None
    if logx:
        ax.set_xscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("erosion rate [kg m$^{-2}$ s$^{-1}$]")
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    return fig


def collapse_score(recs, xkey) -> tuple[float, int]:
    """eta^2 of log10(rate) explained by COLLAPSE_BINS quantile bins of log10(loading), pooled over every
    cohesion and dP: 1 when one curve of the loading holds every run, 0 when the loading says nothing."""
    x, y = snap_points(recs, xkey)
    ok = (x > 0) & (y > 0)
    x, y = np.log10(x[ok]), np.log10(y[ok])
    if x.size < 2 * COLLAPSE_BINS:
        return float("nan"), int(x.size)
    edges = np.unique(np.quantile(x, np.linspace(0, 1, COLLAPSE_BINS + 1)))
    k = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, max(0, edges.size - 2))
    within = sum(float(np.sum((y[k == b] - y[k == b].mean()) ** 2)) for b in np.unique(k))
    total = float(np.sum((y - y.mean()) ** 2))
    return (1.0 - within / total if total > 0 else float("nan")), int(x.size)


# ----------------------------------------------------------------------------- sections

def quantity_rows(e: ensemble.Ensemble) -> list:
    rows = []
    for key, label, unit in ensemble.QUANTITIES:
        for C in e.cohesions:
            d = e.quantity(key, C)
            extra = ""
            if key in ensemble.LEVELS:
                km = f"{_f(d['km_median'])} [{_f(d['km_lo'])}, {_f(d['km_hi'])}]"
                extra = (f"censored (t > {_f(d['bound_T'])} s): {d['censored']} of {d['n']}; KM median {km}"
                         if d["censored"] else f"KM median {km}")
            rows.append([f"{label} [{unit}]", f"{C:g}", d["n"], _f(d["mean"]), _f(d["sd"], ".2g"),
                         f"[{_f(d['lo'])}, {_f(d['hi'])}]", extra])
    return rows


def mach_crossing(r: dict):
    """(max Ma while D/H <= 0.75, D/H and tau at the first snapshot with Ma > MACH_MAX or None)."""
    sn = r.get("snap")
    if not sn:
        return None, None
    ma = np.array([np.nan if v is None else v for v in sn["mach"]], float)
    dh = np.array([np.nan if v is None else v for v in sn["D_over_H"]], float)
    tau = np.array([np.nan if v is None else v for v in sn["tau"]], float)
    fit = np.isfinite(ma) & (dh <= 0.75)
    over = np.flatnonzero(ma > MACH_MAX)
    cross = (float(dh[over[0]]), float(tau[over[0]])) if over.size else None
    return (float(np.max(ma[fit])) if fit.any() else None), cross


def resolution_rows(e: ensemble.Ensemble) -> list:
    rows = []
    for C in e.cohesions:
        rs = [e.get(s, C) for s in e.seeds if e.get(s, C)]
        mc = [mach_crossing(r) for r in rs]
        ma_fit = [m for m, _ in mc if m is not None]
        cross = [c for _, c in mc if c is not None]
        ma = [r.get("max_mach") for r in rs if r.get("max_mach") is not None]
        re_ = [r.get("max_reynolds") for r in rs if r.get("max_reynolds") is not None]
        div = [r for r in rs if r.get("status") == "diverged"]
        rows.append([f"{C:g}", len(rs), _f(np.mean(ma)) if ma else "–", _f(max(ma)) if ma else "–",
                     sum(1 for m in ma if m > MACH_MAX), _f(max(ma_fit)) if ma_fit else "–",
                     (f"{len(cross)}: D/H = {_f(np.median([c[0] for c in cross]), '.2f')}, tau = "
                      f"{_f(np.median([c[1] for c in cross]))} Pa (medians)") if cross else "none",
                     _f(np.mean(re_)) if re_ else "–", _f(max(re_)) if re_ else "–",
                     f"{len(div)}" + ("" if not div else " (" + "; ".join(
                         f"s{r['seed']}: t = {_f(r['t_end'])} s, tau = {_f(r.get('tau_end_mass'))} Pa, "
                         f"Ma = {_f(r.get('mach_end'))}" for r in div) + ")")])
    return rows


def study_section(name, st, runs, boot) -> tuple[list, list]:
    """One row per level: each finding's verdict (analysis/verdicts.py) on that level's ensemble and
    its tally."""
    head = ["level", "runs", "tally"] + [f"({k})" for k in verdicts.KEYS]
    rows = []
    for lv in st["levels"]:
        vs = verdicts.judge([runs[t] for t in lv["tags"]], boot)
        rows.append([lv["label"], len(lv["tags"]), vrep.tally_line(vs)] + [v.verdict for v in vs])
    return head, rows


def _arr(v):
    return np.array([np.nan if x is None else x for x in v], float)


def grid_compare(base, fine, runs, boot) -> dict:
    """Paired changes from the default grid level to a finer one, per seed and cohesion: relative
    change of t(0.25) (pairs where both reach it) and of k_d (both fitted), the hole diameter history
    (mean |D_fine - D_base| / H over the common snapshot times) and |Me/M0| difference at the end of
    the finer run (which may be shorter)."""
    rb = {(runs[t]["seed"], runs[t]["C"]): runs[t] for t in base["tags"]}
    rf = {(runs[t]["seed"], runs[t]["C"]): runs[t] for t in fine["tags"]}
    d_t25, d_kd, d_D, d_fr = [], [], [], []
    for k in sorted(set(rb) & set(rf)):
        a, b = rb[k], rf[k]
        if not a["t25"]["censored"] and not b["t25"]["censored"]:
            d_t25.append(b["t25"]["value"] / a["t25"]["value"] - 1.0)
        if a.get("k_d") and b.get("k_d"):
            d_kd.append(b["k_d"] / a["k_d"] - 1.0)
        if a.get("snap") and b.get("snap"):
            ta, tb = _arr(a["snap"]["t"]), _arr(b["snap"]["t"])
            Da, Db = _arr(a["snap"]["D_over_H"]), _arr(b["snap"]["D_over_H"])
            tc = ta[(ta >= tb.min()) & (ta <= tb.max())] if tb.size else np.zeros(0)
            if tc.size:
                diff = np.abs(np.interp(tc, tb, Db) - np.interp(tc, ta, Da))
                if np.isfinite(diff).any():
                    d_D.append(float(np.nanmean(diff)))
        tA, fA = _arr(a["series"]["t"]), _arr(a["series"]["fraction"])
        te = min(a["t_end"], b["t_end"])
        okA = np.isfinite(fA)
        if okA.any() and b.get("final_fraction") is not None and b["t_end"] <= a["t_end"] + 1e-9:
            d_fr.append(abs(b["final_fraction"] - float(np.interp(te, tA[okA], fA[okA]))))
    r = int(boot.get("resamples", 4000)), float(boot.get("level", 0.95)), int(boot.get("seed", 0))
    return {"t25": stats.describe(d_t25, *r), "k_d": stats.describe(d_kd, *r), "D": stats.describe(d_D, *r),
            "fraction": stats.describe(d_fr, *r)}


def cost_compare(base, other, runs) -> dict:
    """The cost of one level against another over the pairs (seed, cohesion) both ran: sums of run wall
    time (one thread per run: core-seconds), of LB steps and of DE steps, and their ratios other / base."""
    rb = {(runs[t]["seed"], runs[t]["C"]): runs[t] for t in base["tags"]}
    ro = {(runs[t]["seed"], runs[t]["C"]): runs[t] for t in other["tags"]}
    keys = sorted(set(rb) & set(ro))

    def total(rs, key):
        v = [r.get(key) for r in rs]
        return float(sum(v)) if v and all(x is not None for x in v) else float("nan")

    out = {"pairs": len(keys)}
    for key, name in (("wall_time_s", "wall"), ("steps", "lb_steps"), ("dem_steps", "de_steps")):
        b, o = total([rb[k] for k in keys], key), total([ro[k] for k in keys], key)
        out[name] = (b, o, o / b if b > 0 else float("nan"))
    return out


def cost_text(c: dict, base_label: str, other_label: str) -> str:
    w, lb, de = c["wall"], c["lb_steps"], c["de_steps"]
    return (f"cost of {other_label} against {base_label} over the {c['pairs']} paired runs: run wall time "
            f"{_f(w[1], '.4g')} s against {_f(w[0], '.4g')} s (one thread per run: core-seconds), ratio {_f(w[2])}; "
            f"LB steps ratio {_f(lb[2])}, DE steps ratio {_f(de[2])}")


def grid_section(g, runs, boot) -> tuple[list, list, dict]:
    """Each finer level against the default one (grid_compare), and the Mach numbers reached."""
    levels = g["levels"]
    base = levels[0]
    head = ["quantity", "pairs", "mean ± sd [95 % CI]"]
    rows, first = [], None
    for fine in levels[1:]:
        out = grid_compare(base, fine, runs, boot)
        first = first or out
        tag = f"{base['label']} -> {fine['label']}"
        rows += [[f"relative change of t(Me/M0 = 0.25), {tag}", out["t25"]["n"], _ci(out["t25"])],
                 [f"relative change of k_d, {tag}", out["k_d"]["n"], _ci(out["k_d"])],
                 [f"mean |D_fine - D_base| / H over the common snapshots, {tag}", out["D"]["n"], _ci(out["D"])],
                 [f"|Me/M0 difference| at the end of the finer run, {tag}", out["fraction"]["n"],
                  _ci(out["fraction"])]]
    for lv in levels:
        recs = [runs[t] for t in lv["tags"]]
        ma = [x["max_mach"] for x in recs if x.get("max_mach") is not None]
        rows.append([f"max lattice Mach, {lv['label']}", len(recs), _f(max(ma)) if ma else "–"])
    return head, rows, first


def regime_section(rg, runs, boot) -> tuple[list, list, list]:
    recs = [runs[t] for t in rg["tags"]]
    e_all = {}
    for r in recs:
        e_all.setdefault((r["dP"], r["C"]), []).append(r)
    rr = int(boot.get("resamples", 4000)), float(boot.get("level", 0.95)), int(boot.get("seed", 0))
    rows = []
    for (dP, C), rs in sorted(e_all.items()):
        onset = [1.0 if (x.get("final_fraction") or 0) >= ONSET_FRACTION else 0.0 for x in rs]
        po = stats.bootstrap_mean(onset, *rr)
        kd = stats.describe([x.get("k_d") for x in rs], *rr)
        tc = stats.describe([x.get("tau_c") for x in rs], *rr)
        div = [x for x in rs if x.get("status") == "diverged"]
        ma = [x["max_mach"] for x in rs if x.get("max_mach") is not None]
        rows.append([f"{dP:g}", f"{C:g}", len(rs), po.text(".2f"), _ci(kd), _ci(tc), _f(max(ma)) if ma else "–",
                     f"{len(div)}" + ("" if not div else " (at t = " + ", ".join(_f(x["t_end"]) for x in div)
                                      + " s; tau = " + ", ".join(_f(x.get("tau_end_mass")) for x in div)
                                      + " Pa; Ma = " + ", ".join(_f(x.get("mach_end")) for x in div) + ")")])
    return rows, collapse_rows(recs), recs


LOADINGS = (("tau", "tau = R dP / L (eq. 10)"),
            ("tau_over_cohesion", "tau t / (C/d): shear force on a grain over its bond strength"),
            ("drag_over_bond", "mean hydrodynamic force per grain over its bond strength C = (C/d) d"))


def collapse_rows(recs) -> list:
    rows = []
    for key, label in LOADINGS:
        sc, n = collapse_score(recs, key)
        rows.append([label, n, _f(sc, ".3f")])
    return rows


def _emptied_note(runs: dict) -> str:
    """How many runs ended when their last free grain left (run.stop_when_empty), and when."""
    at = sorted(r["emptied_at"] for r in runs.values() if r.get("emptied_at") is not None)
    if not at:
        return ""
    return (f" {len(at)} of {len(runs)} runs ended when their last free grain left the sample (run.stop_when_empty, "
            f"at t = {at[0]:.3g} to {at[-1]:.3g} s); their record reads Me = M0 from then to T.")


def machine() -> str:
    cpu = ""
    try:
        for ln in Path("/proc/cpuinfo").read_text().splitlines():
            if ln.startswith("model name"):
                cpu = ln.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{platform.node()}: {cpu or platform.processor()}, {os.cpu_count()} cores, {platform.system()} {platform.release()}"


# ----------------------------------------------------------------------------- main

def build(work: Path, cfg: dict):
    camp = campaign_mod.Campaign(cfg)
    runs = load(work, camp.runs)
    boot = cfg.get("bootstrap") or {}
    main_recs = [runs[t] for t in camp.groups["main"]]
    e = ens(main_recs, boot)
    found = e.findings()  # the earlier bootstrap statistics, kept as quantities below the verdicts
    vs = verdicts.judge(main_recs, boot)
    pngs, figs = {}, []

    def add(name, fig, caption):
        if fig is not None:
            pngs[name] = hfig.png_bytes(fig)
            plt.close(fig)
            figs.append({"file": name, "caption": caption})

    n_seeds = len(e.seeds)
    add("band_eroded_fraction.png", fig_band(e, "fraction", "eroded fraction Me / M0 [-]",
                                             "Fig. 5 analogue on the ensemble: Me/M0(t)"),
        f"Eroded fraction Me/M0 against time per cohesion: median (line) and 10-90 % band over the {n_seeds} "
        "samples (paired: the same packings for every cohesion).")
    add("band_rate_time.png", fig_band(e, "rate", "erosion rate (1/A) dMe/dt [kg m$^{-2}$ s$^{-1}$]",
                                       "Fig. 6 analogue on the ensemble: rate against t"),
        "Erosion rate per unit pipe area against time: median and 10-90 % band over the samples.")
    byC = {C: [e.get(s, C) for s in e.seeds if e.get(s, C)] for C in e.cohesions}
    add("band_rate_tau.png", fig_rate_vs(byC, "tau", "wall shear stress tau = R dP / L [Pa]",
                                         "Fig. 7 analogue on the ensemble: rate against tau (D/H <= 0.75)"),
        "Erosion rate against the wall shear stress tau (eq. 10) at the snapshots of every sample while "
        "D/H <= 0.75 (dots), with the median and 10-90 % band in quantile bins of tau per cohesion.")

    # one sample in detail: the first seed (its runs keep the fluid fields), Figs. 4 and the bond failures
    first = []
    for C in e.cohesions:
        r = e.get(e.seeds[0], C) if e.seeds else None
        if r is not None and r.get("status") == "ok":
            try:
                first.append(analyse_run(rundata.load_run(work / "runs" / r["tag"])))
            except (rundata.RunDataError, ValueError, OSError):
                pass
    if first:
        try:
            add("fig4_snapshots.png", single_fig.fig_snapshots(first[0]),
                f"Fig. 4 analogue, one sample (seed {e.seeds[0]}, C/d = {first[0].cohesion:g} N/m): fluid speed "
                "|u| and the disks at up to four stages of erosion.")
        except Exception:  # noqa: BLE001 - no fields written (e.g. a run too short for one)
            pass
        add("bond_failures.png", single_fig.fig_bond_failures(first),
            f"One sample (seed {e.seeds[0]}): bond failures against time and position along the sample, "
            "grain-to-wall bonds (crosses) and grain-to-grain bonds (dots), per cohesion.")

    # runtime and machine
    walls = [r["wall_time_s"] or 0.0 for r in runs.values()]
    ms = [r["ms_per_step"] for r in runs.values() if r.get("ms_per_step")]
    elapsed, pieces = campaign_mod.campaign_elapsed(work)
    cores = cfg.get("cores")
    tally = vrep.tally_line(vs)
    fh, frows = vrep.findings_table(vs)
    top = [("h2", f"Findings: {tally}"),
           ("p", f"Mode `{cfg.get('mode')}`: a fixed design of {n_seeds} samples (seeds {', '.join(map(str, e.seeds))}) x "
                 f"{len(e.cohesions)} cohesions C/d = {', '.join(f'{c:g}' for c in e.cohesions)} N/m at dP = "
                 f"{_f(cfg['dP'])} Pa, T = {_f(cfg['T'])} s per run (no looking and adding). Each finding: one verdict "
                 "(reproduced / not reproduced / undecided) from an exact or equivalence test at alpha = 0.05 with "
                 "its n (distinct seeds) and the smallest effect that n can decide. The case fails only when the "
                 "pipeline or a baseline fails, never on an undecided or unreproduced finding. "
                 + ", ".join(f"({v.key}) {v.verdict}" for v in vs) + "."),
           ("table", fh, frows)]
    if camp.grid:
        gh, grow, gout = grid_section(camp.grid, runs, boot)
        num = (f"Numerical uncertainty (grid convergence, {camp.grid['levels'][0]['label']} -> "
               f"{camp.grid['levels'][1]['label']}): relative change of t(0.25) {_ci(gout['t25'])}, of k_d "
               f"{_ci(gout['k_d'])}, mean |D_fine - D_base| / H {_ci(gout['D'])}.")
    else:
        num = ("Numerical uncertainty: the grid convergence study (h = d/10 against d/14) runs in the full mode "
               "only (ci/report --full); not measured in this mode.")
    mach_studies = [n for n in camp.studies if "mach" in n.lower()]
    for name in mach_studies:  # each other bound against the default one, paired per seed and cohesion
        lv = camp.studies[name]["levels"]
        base = next((x for x in lv if x["variant"] == "base"), None)
        for other in (x for x in lv if base is not None and x is not base):
            if not all(t in runs for t in base["tags"] + other["tags"]):
                continue
            out = grid_compare(base, other, runs, boot)
            num += (f" Mach study ({name}), {other['label']} against {base['label']}: relative change of t(0.25) "
                    f"{_ci(out['t25'])}, of k_d {_ci(out['k_d'])}, mean |D - D_default| / H {_ci(out['D'])}; "
                    + cost_text(cost_compare(other, base, runs), other["label"], base["label"]) + ".")
    if not mach_studies:
        num += (" Mach study (issue 'Mach-bounded runs': the runs at another bound run.max_mach): in the full "
                "mode only (ci/report --full); not in this mode's configuration.")
    sd_t25 = [e.quantity("t25", C) for C in e.cohesions]
    spread = "; ".join(f"C/d = {C:g}: sd/mean of t(0.25) = {_f(d['sd'] / d['mean'] if d['mean'] else float('nan'), '.2f')}"
                       for C, d in zip(e.cohesions, sd_t25) if d["censored"] == 0)
    ma_all = [r.get("max_mach") for r in main_recs if r.get("max_mach") is not None]
    hi_ma = sum(1 for m in ma_all if m > MACH_MAX)
    num += (f" Lattice Mach: at most {max(ma_all):.2f}; {hi_ma} of {len(ma_all)} runs exceed {MACH_MAX:g} (left the "
            "low-Mach regime)." if ma_all else "")
    top += [("p", num + (f" Sample-to-sample spread: {spread}." if spread else "")),
            ("p", f"Runtime: {len(runs)} runs, {sum(walls) / 60:.1f} min of run wall time in total"
                  + (f", campaign elapsed {elapsed / 60:.1f} min" + (
                      f" over {pieces} invocations (each from its start to its end, or to the last run "
                      "that finished in it)" if pieces > 1 else "") if elapsed else "")
                  + (f" on {cores} core(s)" if cores else "")
                  + (f"; {np.mean(ms):.2f} ms per LB step on average (one thread per run)" if ms else "")
                  + f". Machine: {machine()}." + _emptied_note(runs))]

    ch = {}
    for r in main_recs:
        for k, v in (r.get("choices") or {}).items():
            ch.setdefault(k, set()).add(json.dumps(v))
    if ch:
        top.append(("p", "Default configuration of every main run (scene.toml; the choices the paper leaves open "
                         "follow the authors' practice, reasons in validation/het/README.md): "
                         + ", ".join(f"{k} = {' / '.join(sorted(v))}" for k, v in ch.items()) + "."))
    rh, rrows = vrep.run_rows(main_recs)
    top += [("p", vrep.mach_text(main_recs) + " " + vrep.lag_text(main_recs)),
            ("h2", "The criteria, fixed before the runs (analysis/verdicts.py)"), ("p", vrep.criteria_text()),
            ("h2", "The measurements they judge (analysis/measure.py)"), ("p", vrep.measurement_text()),
            ("h2", "Per run"), ("table", rh, rrows)]
    Hbox = float((cfg.get("geometry") or {}).get("H", 0.01))
    bound = ((main_recs[0].get("choices") or {}).get("run.max_mach") if main_recs else None)
    add("step_control.png", vrep.fig_step_control(main_recs, e.cohesions, bound),
        "u/C (the largest fluid speed over the lattice speed C = h/dt, the paper's M, bounded at 0.1 by "
        "run.max_mach), the LB step n in DE steps (the scene's: n = coupling.substeps) and lambda+ "
        "(lambda+ - 1/2 proportional to dt; TRT's Lambda = 0.36 kept) against time, every main run.")
    add("pressure_share.png", vrep.fig_pressure_share(main_recs, e.cohesions),
        "dP_s / dP against time: the share of the imposed drop that the sample carries (measured at x_in and "
        "x_out over the hole's cross-section); tau = R dP_s / L uses it.")
    add("rate_tau_windows.png", vrep.fig_rate_tau_windows(main_recs, e.cohesions),
        "Rate (from the sample's own loss M_s, non-overlapping windows) against tau with the measured drop; "
        "filled: the fit window of each run; lines: the linear fits of eq. 9, untrimmed.")
    add("bonelli_D.png", vrep.fig_bonelli(main_recs, Hbox, e.cohesions),
        "The HET interpretation model (Bonelli & Brivois 2008, 2D slot) fitted to D(t) on each run's fit window "
        "(dashed) over the measured D(t)/H (solid); its k_d and tau_c are in the per-run table.")
    blocks = top + [("h2", "Quantities per cohesion (main ensemble)"),
                    ("p", "n samples, mean, standard deviation and the 95 % bootstrap interval of the mean. A "
                          "time to a level that a run does not reach within its T is censored (t > T): it "
                          "enters the mean at T (the mean is then a lower bound) and the Kaplan-Meier median "
                          "(inf: more than half the samples beyond T)."),
                    ("table", ["quantity", "C/d [N/m]", "n", "mean", "sd", "95 % CI of the mean", "censoring"],
                     quantity_rows(e)),
                    ("h2", "Resolution: lattice Mach and Reynolds numbers in the widening hole"),
                    ("p", "Ma = u_max / c_s (lattice speed of sound c_s = (h/dt)/sqrt(3)), the largest over the "
                          "run; Re = u_max D / nu with the hole diameter D at the particle snapshots. A run the "
                          "solver stops as diverged is listed with its time, tau (from the eroded mass) and Ma "
                          "at the end: it has left the resolved regime; so has a run whose Ma exceeds "
                          f"{MACH_MAX:g} (compressibility error O(Ma²) beyond about 10 %)."),
                    ("table", ["C/d [N/m]", "runs", "mean max Ma", "max Ma", f"runs with Ma > {MACH_MAX:g}",
                               "max Ma while D/H <= 0.75 (the fit's range)",
                               f"snapshots crossing Ma = {MACH_MAX:g}: where", "mean max Re", "max Re", "diverged"],
                     resolution_rows(e))]
    blocks += [("h2", "Does tau alone carry the fluid's effect? (main ensemble, the paper's dP)"),
               ("p", "The paper's conclusion: the influence of cohesion disappears when the rate is expressed "
                     "against tau. Collapse score of each candidate loading over every snapshot of the main "
                     f"ensemble (all cohesions; D/H <= 0.75): the share of the variance of log10(rate) that "
                     f"{COLLAPSE_BINS} quantile bins of log10(loading) explain (1: one curve holds every "
                     "cohesion). The regime map (full mode) asks the same over dP x cohesion."),
               ("table", ["candidate loading", "points", "collapse score"], collapse_rows(main_recs))]
    if not camp.studies:
        blocks += [("h2", "Studies: the choices the paper leaves open, one at a time"),
                   ("p", "The studies of the choices the paper leaves open (workflow/config/full.yaml) run in the "
                         "full mode only (ci/report --full); not run in this mode.")]
    else:
        blocks += [("h2", "Studies: the choices the paper leaves open, one at a time"),
                   ("p", "Each study varies one choice on its seeds x cohesions; every other setting is the "
                         "default configuration (scene.toml). Each cell: the verdict of the finding and its "
                         "statistic [95 % CI] on that level's ensemble; for a level other than the default, "
                         "the change of the statistic from the default level, paired over the seeds [95 % CI].")]
        for name, st in camp.studies.items():
            head, rows = study_section(name, st, runs, boot)
            specs = [camp.runs[t] for lv in st["levels"] for t in lv["tags"]]
            on = (f"seeds {', '.join(str(x) for x in sorted({r['seed'] for r in specs}))}; C/d = "
                  f"{', '.join(f'{x:g}' for x in sorted({r['C'] for r in specs}))} N/m; T = "
                  f"{', '.join(f'{x:g}' for x in sorted({r['T'] for r in specs}))} s")
            blocks += [("p", f"Study `{name}`: {st['choice']} ({on})."), ("table", head, rows)]
    if camp.grid:
        blocks += [("h2", "Grid convergence"), ("p", " ".join(grid_compare.__doc__.split())),
                   ("table", gh, grow)]
    if camp.regime:
        rows, coll, rrecs = regime_section(camp.regime, runs, boot)
        blocks += [("h2", "Regime map over dP x cohesion (the paper's open question)"),
                   ("p", f"P(onset): share of samples whose final Me/M0 reaches {ONSET_FRACTION:g}, with its "
                         "bootstrap interval; k_d and tau_c of the eq. 9 fits: mean ± sd [95 % CI]."),
                   ("table", ["dP [Pa]", "C/d [N/m]", "runs", "P(onset) [95 % CI]", "k_d [s/m]", "tau_c [Pa]",
                              "max Ma", "diverged (where the run left the resolved regime)"], rows),
                   ("p", "Is tau the only fluid parameter? The collapse score is the share of the variance of "
                         "log10(rate), over every snapshot of every regime run (all dP and cohesions), that "
                         f"{COLLAPSE_BINS} quantile bins of log10(loading) explain: 1 when one curve of the "
                         "loading holds every run, 0 when it explains nothing. The loading with the highest "
                         "score collapses the cohesions and pressure drops best."),
                   ("table", ["candidate loading", "points", "collapse score"], coll)]
        scored = [(float(c[2]), c[0]) for c in coll if c[2] not in ("nan", "–")]
        if scored:
            best = max(scored)
            blocks.append(("p", f"Best collapse: {best[1]} (score {best[0]:.3f}); tau alone: "
                                f"{next((c[2] for c in coll if c[0].startswith('tau =')), '–')}."))
        byCr = {}
        for r in rrecs:
            byCr.setdefault(r["C"], []).append(r)
        add("regime_rate_tau.png", fig_rate_vs(byCr, "tau", "tau [Pa]", "Regime runs: rate against tau", logx=True),
            "Regime map runs (every dP): erosion rate against tau per cohesion.")
        add("regime_rate_drag.png", fig_rate_vs(byCr, "drag_over_bond",
                                                "mean hydrodynamic force per grain / bond strength [-]",
                                                "Regime runs: rate against drag over bond strength", logx=True),
            "Regime map runs: erosion rate against the mean hydrodynamic force per grain over its bond strength.")
    blocks += [("h2", "Performance"),
               ("table", ["run", "status", "resumed", "wall time [s]", "LB steps", "ms per LB step"],
                [[t, r["status"], "yes" if r.get("resumed") else "no", _f(r.get("wall_time_s"), ".4g"),
                  _f(r.get("steps"), ".0f"), _f(r.get("ms_per_step"))] for t, r in sorted(runs.items())]),
               ("h2", "Method"),
               ("p", "Each run is one `lbde run --threads 1` of validation/het/scene.toml on the drilled "
                     "packing of its seed (pack.py, run_het.py); the campaign is a Snakemake workflow "
                     "(validation/het/workflow). Each run is measured once (analyse_run.py): the judged measurements "
                     "in analysis/measure.py (M_s, the measured drop dP_s, the fixed fit window, non-overlapping "
                     "rate windows, block-bootstrap intervals), the figures' series in analysis/pipeline.py (Me/M0, "
                     "the hole diameter from the solid-fraction profile). The verdicts are analysis/verdicts.py, "
                     "fixed before the runs; the earlier bootstrap statistics (analysis/ensemble.py, "
                     "analysis/findings.py) remain as quantities in result.json legacy_findings and carry no verdict."),
               ("h2", "Figures")]
    blocks += [("fig", f["file"], f["caption"]) for f in figs]

    analysed = [t for t in camp.runs if "judge" in runs[t]]
    bad = [t for t in camp.runs if runs[t].get("status") not in ("ok", "diverged")]
    thresholds = [{"name": "pipeline: every run of the campaign analysed with the issue-26 measurements",
                   "value": float(len(analysed)), "limit": f"== {len(camp.runs)}", "pass": len(analysed) == len(camp.runs)},
                  {"name": "pipeline: every run ended ok or diverged (a diverged run is a result, kept)",
                   "value": float(len(bad)), "limit": "== 0", "pass": not bad}]
    params = {"mode": cfg.get("mode"), "seeds": e.seeds, "cohesions_over_d": e.cohesions, "dP": cfg["dP"],
              "T": cfg["T"], "bootstrap": boot, "runs": len(runs),
              "findings_limits": {"FINAL_MIN": findings.FINAL_MIN, "LEVEL_OFF_MAX": findings.LEVEL_OFF_MAX,
                                  "GROWTH_MIN": findings.GROWTH_MIN, "R2_MIN": findings.R2_MIN,
                                  "SPREAD_MAX": findings.SPREAD_MAX, "SHARE_MIN": ensemble.SHARE_MIN}}
    variants = [{"name": "main ensemble (N = seed, error = nan)",
                 "rows": [{"N": int(r["seed"]), "error": float("nan"), "observed_order": None,
                           "steps": int(r.get("steps") or 0), "wall_time_s": float(r.get("wall_time_s") or 0.0),
                           "mlups": 0.0, **{k: (v if not isinstance(v, dict) else v.get("value"))
                                            for k, v in r.items() if k not in ("series", "snap")}}
                          for r in main_recs]}]
    result = hreport.make_result(CASE, TITLE, REFERENCE, params, variants, thresholds, figs,
                                 str(cfg.get("mode")), kind="validation")
    result["findings"] = [v.as_dict() for v in vs]
    result["tally"] = verdicts.tally(vs)
    result["legacy_findings"] = [{"key": fd.key, "verdict": fd.verdict, "value": fd.ci.value, "lo": fd.ci.lo,
                                  "hi": fd.ci.hi, "criterion": fd.criterion.text()} for fd in found]
    return result, pngs, blocks, vs


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--work", type=Path, required=True)
    ap.add_argument("--config-json", required=True)
    ap.add_argument("--reports", type=Path, required=True)
    a = ap.parse_args(argv)
    cfg = json.loads(a.config_json)
    result, pngs, blocks, found = build(a.work, cfg)
    section = het_baseline.SECTION.get(str(cfg.get("mode")))
    if section:  # the deterministic quantities per seed, baseline and now (case.py gates on them)
        result["baseline"] = het_baseline.compare(a.work, campaign_mod.Campaign(cfg), section)
        blocks = blocks + het_baseline.report_blocks(result["baseline"])
    folder = hreport.write_report(result, pngs, a.reports, blocks=blocks, prune=True)
    for v in found:
        print(f"[het] ({v.key}) {v.verdict.upper():15s} n = {v.n}: {v.statistic[:200]}")
    print(f"[het] findings: {vrep.tally_line(found)}")
    print(f"[het] verdict {result['verdict'].upper()} -> {folder / 'report.html'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
