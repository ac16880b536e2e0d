"""Rendering of the verdicts (analysis/verdicts.py) and of the per-run measurements they rest on
(analysis/measure.py, the analysis.json "judge" block): the first screen's tally, the findings table,
the per-run table and the figures. Numbers only come from the analysis; nothing is judged here."""
from __future__ import annotations

import math

import numpy as np

from harness import figures as _hfig  # noqa: F401  (sets the Agg backend before pyplot)

import matplotlib.pyplot as plt  # noqa: E402

from analysis import measure, verdicts  # noqa: E402

from .common import COLOURS  # noqa: E402


def _f(v, spec=".3g"):
    if v is None:
        return "–"
    v = float(v)
    if math.isnan(v):
        return "nan"
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    return format(v, spec)


def tally_line(vs: list) -> str:
    t = verdicts.tally(vs)
    return (f"{t[verdicts.REPRODUCED]} reproduced, {t[verdicts.NOT_REPRODUCED]} not reproduced, "
            f"{t[verdicts.UNDECIDED]} undecided of {len(vs)}")


def findings_table(vs: list):
    head = ["finding (paper section 3)", "verdict", "test (alpha = 0.05)", "n (seeds)", "statistic and interval / p",
            "smallest effect this n decides"]
    rows = [[f"({v.key}) {v.statement}", v.verdict.upper(), v.test, v.n, v.statistic, v.smallest_effect] for v in vs]
    return head, rows


def criteria_text() -> str:
    return " ".join(verdicts.__doc__.split("\n\n", 1)[1].split())


def measurement_text() -> str:
    return " ".join(measure.__doc__.split())


def _j(r):
    return r.get("judge") or {}


def run_rows(recs: list) -> tuple[list, list]:
    head = ["run", "status", "Me/M0 at T", "class (a)", "grain left in the last quarter", "residue on walls",
            "lag Me - M_s [s]", "dP_s/dP at the fit window's start / end / last", "fit windows (end)", "max u/C in fit", "max u/C",
            "k_d [s/m] [95 % block bootstrap]", "tau_c [Pa] [95 %]", "R²", "m", "Bonelli k_d [s/m]",
            "Bonelli tau_c [Pa]", "Spearman(rate, D)", "end rate / peak"]
    rows = []
    for r in sorted(recs, key=lambda x: (x["C"], x["seed"])):
        j = _j(r)
        ln, pw, bo = j.get("line") or {}, j.get("power") or {}, j.get("bonelli") or {}
        sn = j.get("snap") or {}
        ts, q = _arr(sn.get("t")), _arr(sn.get("dps_over_dP"))
        ok = np.isfinite(ts) & np.isfinite(q)
        ft = [x for x in (j.get("fit_t") or []) if x is not None]
        dps = ([float(np.interp(x, ts[ok], q[ok])) for x in ft] + [float(q[ok][-1])]) if ok.any() and ft else []
        pk, end = j.get("peak_rate"), j.get("end_rate")
        rows.append([r["tag"], r.get("status"), _f(j.get("fraction_T")), verdicts.run_class_a(r),
                     "– (emptied)" if r.get("emptied_at") is not None and r["emptied_at"] < 0.75 * r["T"]
                     else {None: "–", True: "yes", False: "no"}[j.get("left_last_quarter")],
                     {None: "–", True: "yes", False: "no"}[j.get("residue_on_walls")], _f(j.get("lag")),
                     (" / ".join(_f(x) for x in dps) if dps else "–") + (" (imposed)" if j.get("dps_source") == "imposed" else ""),
                     f"{j.get('fit_windows', 0)} ({j.get('fit_end_reason') or '–'})", _f(j.get("fit_max_u_over_c")),
                     _f(j.get("max_u_over_c")),
                     f"{_f(ln.get('k_d'))} [{_f(ln.get('k_d_lo'))}, {_f(ln.get('k_d_hi'))}]" if ln.get("ok")
                     else f"– ({ln.get('reason', '')})",
                     f"{_f(ln.get('tau_c'))} [{_f(ln.get('tau_c_lo'))}, {_f(ln.get('tau_c_hi'))}]" if ln.get("ok") else "–",
                     _f(ln.get("r2"), ".3f"), _f(pw.get("m")) if pw.get("ok") else "–",
                     _f(bo.get("k_d")) if bo.get("ok") else "–", _f(bo.get("tau_c")) if bo.get("ok") else "–",
                     _f(j.get("spearman_rate_D"), ".2f"),
                     _f(end / pk, ".2f") if pk and end is not None else "–"])
    return head, rows


def _arr(v):
    return np.array([np.nan if x is None else x for x in (v or [])], float)


def fig_pressure_share(recs: list, cohesions: list):
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    drawn = False
    for r in recs:
        sn = _j(r).get("snap") or {}
        t, q = _arr(sn.get("t")), _arr(sn.get("dps_over_dP"))
        if t.size and np.isfinite(q).any() and _j(r).get("dps_source") == "measured":
            k = cohesions.index(r["C"]) if r["C"] in cohesions else 0
            ax.plot(t, q, "-", color=COLOURS[k % 6], lw=0.8, alpha=0.7,
                    label=f"C/d = {r['C']:g} N/m" if r["seed"] == min(x["seed"] for x in recs if x["C"] == r["C"]) else None)
            drawn = True
    if not drawn:
        plt.close(fig)
        return None
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("dP_s / dP [-]")
    ax.set_title("Measured drop across the sample (mean p over the hole at x_in minus x_out) over the imposed dP",
                 fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    return fig


def fig_step_control(recs: list, cohesions: list, bound):
    """u/C, the LB step n (in DE steps) and lambda+ against time for every run (run.max_mach)."""
    series = [(r, (r.get("series") or {})) for r in recs]
    series = [(r, s) for r, s in series if s.get("u_over_C")]
    if not series:
        return None
    fig, axes = plt.subplots(3, 1, figsize=(6.4, 7.2), sharex=True)
    for r, s in series:
        k = cohesions.index(r["C"]) if r["C"] in cohesions else 0
        first = r["seed"] == min(x["seed"] for x, _ in series if x["C"] == r["C"])
        t = _arr(s.get("t"))
        for ax, key in zip(axes, ("u_over_C", "lb_n", "lambda_plus")):
            y = _arr(s.get(key))
            if y.size == t.size:
                ax.plot(t, y, "-", color=COLOURS[k % 6], lw=0.8, alpha=0.7,
                        label=f"C/d = {r['C']:g} N/m" if first and key == "u_over_C" else None)
    if bound:
        axes[0].axhline(bound, color="k", ls=":", lw=1, label=f"run.max_mach = {bound:g}")
    for ax, lab in zip(axes, ("u/C = u_max / (h/dt) [-]", "LB step n = dt_LB / dt_DE [-]", "lambda+ [-]")):
        ax.set_ylabel(lab)
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=7)
    axes[0].set_title("The paper's Mach number M = u/C and the adaptive LB step that holds it", fontsize=9)
    axes[-1].set_xlabel("time t [s]")
    return fig


def fig_rate_tau_windows(recs: list, cohesions: list):
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    drawn = False
    for r in recs:
        j = _j(r)
        w = j.get("windows") or {}
        tau, rate = _arr(w.get("tau")), _arr(w.get("rate"))
        n = int(j.get("fit_windows") or 0)
        if not tau.size:
            continue
        k = cohesions.index(r["C"]) if r["C"] in cohesions else 0
        c = COLOURS[k % 6]
        ax.plot(tau[:n], rate[:n], "o", color=c, ms=3, alpha=0.8)
        ax.plot(tau[n:], rate[n:], "o", color=c, mfc="none", ms=3, alpha=0.3)
        ln = j.get("line") or {}
        if ln.get("ok") and n:
            tt = np.linspace(min(ln["tau_c"], np.nanmin(tau[:n])), np.nanmax(tau[:n]), 20)
            ax.plot(tt, ln["k_d"] * (tt - ln["tau_c"]), "-", color=c, lw=0.8, alpha=0.6)
        drawn = True
    if not drawn:
        plt.close(fig)
        return None
    for k, C in enumerate(cohesions):
        ax.plot([], [], "o", color=COLOURS[k % 6], label=f"C/d = {C:g} N/m")
    ax.set_xlabel("tau = R dP_s / L (measured drop) [Pa]")
    ax.set_ylabel("rate from M_s, non-overlapping windows [kg m$^{-2}$ s$^{-1}$]")
    ax.set_title("Fig. 7 analogue: filled = fit window (to the peak, D/H <= 0.75, u/C <= 0.1); lines: eq. 9 fits",
                 fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    return fig


def fig_bonelli(recs: list, H: float, cohesions: list):
    """D(t)/H measured and predicted by the Bonelli & Brivois (2008) fit, one panel per cohesion."""
    fig, axes = plt.subplots(1, max(1, len(cohesions)), figsize=(4.2 * max(1, len(cohesions)), 3.8), squeeze=False)
    drawn = False
    for ax, C in zip(axes[0], cohesions):
        for r in [x for x in recs if x["C"] == C]:
            j = _j(r)
            sn, bo = j.get("snap") or {}, j.get("bonelli") or {}
            t, dh = _arr(sn.get("t")), _arr(sn.get("D_over_H"))
            if not t.size:
                continue
            line, = ax.plot(t, dh, "-", lw=0.8, alpha=0.7)
            if bo.get("ok"):
                t0, t1 = (j.get("fit_t") or [None, None])
                if t0 is not None and t1 is not None:
                    tt = np.linspace(t0, t1, 50)
                    R = bo["R_c"] + (bo["R0"] - bo["R_c"]) * np.exp((tt - bo["t0"]) / bo["t_er"])  # Bonelli & Brivois (2008)
                    ax.plot(tt, 2 * R / H, "--", color=line.get_color(), lw=1.4)
            drawn = True
        ax.axhline(measure.MAX_D_OVER_H, color="0.5", ls=":", lw=0.8)
        ax.set_title(f"C/d = {C:g} N/m", fontsize=9)
        ax.set_xlabel("time t [s]")
        ax.set_ylabel("D / H [-]")
        ax.grid(True, alpha=0.3)
    if not drawn:
        plt.close(fig)
        return None
    fig.suptitle("Hole diameter: measured (solid) and the Bonelli & Brivois (2008) HET model fitted on the fit "
                 "window (dashed)", fontsize=9)
    fig.tight_layout()
    return fig


def lag_text(recs: list) -> str:
    lags = [(_j(r).get("lag")) for r in recs]
    lags = [x for x in lags if x is not None]
    if not lags:
        return "Lag of Me (outlet sink) behind M_s (sample): not measured."
    return (f"Lag of Me (outlet sink) behind M_s (the sample's own loss), t_Me(0.25) - t_Ms(0.25) over {len(lags)} "
            f"runs: median {_f(np.median(lags))} s, range [{_f(min(lags))}, {_f(max(lags))}] s: the transport "
            "across the outlet chamber that the rate from M_s avoids.")


def mach_text(recs: list) -> str:
    mx = [(_j(r).get("max_u_over_c")) for r in recs]
    mx = [x for x in mx if x is not None]
    fit = [(_j(r).get("fit_max_u_over_c")) for r in recs]
    fit = [x for x in fit if x is not None]
    cut = sum(1 for r in recs if (_j(r).get("fit_end_reason") or "").startswith("u/C"))
    if not mx:
        return ""
    return (f"Mach number u/C (timeseries max_mach, the paper's M): at most {_f(max(mx))} over the runs, "
            f"{sum(1 for x in mx if x > measure.MACH_MAX)} of {len(mx)} runs pass {measure.MACH_MAX:g}; inside the fit "
            f"windows at most {_f(max(fit)) if fit else '–'}; {cut} fit window(s) ended by the bound.")
