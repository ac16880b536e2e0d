#!/usr/bin/python3
"""Hole Erosion Test (HET) validation report: the paper's section 3 (Figs. 4-7) from lbde runs.

    /usr/bin/python3 validation/het/report.py --runs DIR1 DIR2 DIR3 [--extra-runs DIR...] \
        --reports REPORTS --mode reduced|full [--window SECONDS]

Inputs
    --runs        one run directory per cohesion C/d (the paper: 0.25, 1.01, 2.53 N/m), each written
                  by `lbde run` + validation/het/run_het.py (see analysis/rundata.py for the files).
    --extra-runs  further studies (e.g. a sweep in dP that locates the onset of erosion): tabulated,
                  and plotted as the final eroded fraction against dP and against tau0 t / (C/d).
Outputs (REPORTS/validation/het/)
    result.json (the harness schema, kind "validation"), report.md, report.html (self-contained,
    figures inlined) and the figures as PNG.

What is checked: the paper's findings (a)-(e) (analysis/findings.py), each marked reproduced or not
with its numbers; the verdict is pass only if all five are reproduced. The exit status is 0 whenever
the report was written (whatever the verdict: the caller decides what gates) and non-zero only on a
real error (unreadable input, missing files or keys: 2; anything else: 1).
"""
from __future__ import annotations

import argparse
import base64
import html
import json
import math
import re
import sys
import traceback
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parents[1] / "verification"))
from analysis import erosion, findings, law, rundata  # noqa: E402
from analysis.pipeline import RunAnalysis, analyse_run  # noqa: E402
from harness import figures as hfig  # noqa: E402
from harness import report as hreport  # noqa: E402

import matplotlib.pyplot as plt  # noqa: E402  (backend set by harness.figures)
from matplotlib.collections import EllipseCollection  # noqa: E402

CASE = "het"
TITLE = "Hole Erosion Test: piping erosion of a cohesive 2D disk packing (paper Figs. 4-7)"
ONSET_FRACTION = 0.01  # extra runs: a run "erodes" when its final Me/M0 reaches 1 %

REFERENCE = {
    "description": "Coupled LB-DE simulations of the 2D Hole Erosion Test at a fixed pressure drop "
                   "for several inter-particle cohesions C/d = Cs/d = -Cn/d, against the findings of "
                   "the paper's section 3: the eroded fraction Me/M0 against time (Fig. 5), the "
                   "erosion rate per unit pipe area against time (Fig. 6) and against the wall shear "
                   "stress tau = R dP / L (eq. 10), with the least-squares fit of the linear erosion "
                   "law rate = k_d (tau - tau_c) (eq. 9, Fig. 7), and snapshots of the flow (Fig. 4).",
    "source": "A coupled discrete element - lattice Boltzmann method to investigate internal erosion "
              "in soil, F. Lominé, L. Sibille, D. Marot, Proc. 2nd International Symposium on "
              "Computational Geomechanics (ComGeo II), Cavtat-Dubrovnik, 2011, sections 2.4 and 3, eqs. 9-10, "
              "Figs. 4-7; erosion law and HET: Wan & Fell, J. Geotech. "
              "Geoenviron. Eng. 130(4), 373-380 (2004); analytic HET solution: Bonelli & Brivois, "
              "Int. J. Numer. Anal. Meth. Geomech. 32, 1573-1595 (2008)",
}

# Wan & Fell (2004) write the erosion rate per unit area of the hole as C_e (tau - tau_c)
# [kg s^-1 m^-2] with tau in N/m^2, so C_e is in s/m, and grade soils by the erosion rate index
# I = -log10(C_e) in six groups, from I < 2 (extremely rapid) to I > 6 (extremely slow).
# k_d of eq. 9 (rate in kg m^-2 s^-1, tau in Pa) has the same unit: kg m^-2 s^-1 Pa^-1 = s/m.
WAN_FELL_CE = (1e-6, 1e-1)      # s/m: I from 6 to 1, the span of Wan & Fell's (2004) index groups
WOLF_CREEK_I = (3.5, 5.2)       # HET on 20 Wolf Creek Dam samples, Wahl & Erdogan (2008), USBR PAP-977
WAN_FELL_TEXT = (
    "Wan & Fell (2004) write the rate of erosion per unit area of the hole as C_e (tau - tau_c), in "
    "kg s^-1 m^-2 with tau in N/m^2 = Pa, so their coefficient of soil erosion C_e is in "
    "kg m^-2 s^-1 Pa^-1 = s/m, the unit of k_d here: the values compare without a conversion factor. "
    "They grade soils by the erosion rate index I = -log10(C_e), C_e in s/m, in six groups from I < 2 "
    "(extremely rapid) to I > 6 (extremely slow), so the experimental scale of their hole erosion "
    "tests runs over C_e of about 1e-6 to 1e-1 s/m (I = 6 to 1; this span is the range of their "
    "index groups, not a number re-read from their per-soil table, which this report could not "
    "consult). As one measured example in the same units, hole erosion tests on 20 samples of Wolf "
    "Creek Dam gave I from 3.5 to 5.2 (Wahl & Erdogan 2008, US Bureau of Reclamation report "
    "PAP-977), i.e. C_e from 6.3e-6 to 3.2e-4 s/m. k_d does not depend on the disk depth t (Me and "
    "A = 2 L t both scale with t) but it does on the grains' density and the 2D packing: the disks "
    "of this model are not a soil, so the comparison places the fitted values on the experimental "
    "scale as an order of magnitude; it is not a check.")


# ----------------------------------------------------------------------------- helpers

def _f(v, spec=".4g", none="–") -> str:
    if v is None:
        return none
    if isinstance(v, float) and not math.isfinite(v):
        return "nan"
    return format(v, spec)


def _pm(v, se, spec=".4g") -> str:
    return f"{_f(v, spec)} ± {_f(se, '.2g')}"


def _json_safe(obj):
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, (np.floating,)):
        return _json_safe(float(obj))
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, dict):
        return {str(k): _json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_json_safe(v) for v in obj]
    return obj


def _get(d: dict, *keys, default=None):
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return default
        d = d[k]
    return d


def _last(ts: dict, col: str):
    """Last value of a timeseries column as an int, None if absent or empty."""
    return int(ts[col][-1]) if col in ts and ts[col].size else None


def de_steps_per_s(summary: dict) -> float:
    """DE steps per wall-clock second: dem_steps / wall_time_s (or the summary's own value); without
    dem_steps, LB steps x DE substeps (the coupling's sub-cycling, paper section 2.3)."""
    if "dem_steps_per_s" in summary:
        return float(summary["dem_steps_per_s"])
    steps, wall = summary.get("dem_steps"), summary.get("wall_time_s")
    if steps is None and _get(summary, "dem", "substeps") is not None:
        steps = summary.get("steps", 0) * _get(summary, "dem", "substeps")  # dt = n dt_DE, paper 2.3
    return float(steps) / float(wall) if steps is not None and wall else float("nan")


def force_ratio(meta: dict) -> float:
    """tau0 t / (C/d): initial wall shear force on one grain, tau0 d t with tau0 = (d_h/2) dP / L
    (eq. 10), over its bond strength C = (C/d) d; d cancels."""
    tau0 = erosion.shear_stress(float(meta["d_h"]), float(meta["dP"]), float(meta["L"]))  # eq. 10
    c = float(meta["cohesion_over_d"])
    return float(tau0) * float(meta["thickness"]) / c if c > 0 else float("inf")


# ----------------------------------------------------------------------------- figures

COLOURS = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown"]


def _label(a: RunAnalysis) -> str:
    return f"C/d = {a.cohesion:g} N/m"


def fig_eroded_fraction(runs):
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for k, a in enumerate(runs):
        ax.plot(a.t, a.fraction, "-", color=COLOURS[k % 6], lw=1.4, label=_label(a))
        for lv, mk in ((0.25, "o"), (0.5, "s")):
            t = a.times_to.get(lv)
            if t is not None:
                ax.plot([t], [lv], mk, color=COLOURS[k % 6], mfc="none", ms=6)
    ax.axhline(1.0, color="0.5", lw=0.8, ls=":")
    for lv in (0.25, 0.5):
        ax.axhline(lv, color="0.7", lw=0.6, ls="--")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("eroded fraction Me / M0 [-]")
    ax.set_title("Fig. 5 analogue: eroded mass fraction", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def fig_rate_time(runs):
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for k, a in enumerate(runs):
        ok = np.isfinite(a.rate)
        ax.plot(a.t_rate[ok], a.rate[ok], "-", color=COLOURS[k % 6], lw=1.2,
                label=f"{_label(a)} (W = {_f(a.window, '.3g')} s)")
        sel = a.fit.selected if a.fit.selected.size == a.t_snap.size else np.zeros(a.t_snap.size, bool)
        ax.plot(a.t_snap[sel], a.rate_snap[sel], "o", color=COLOURS[k % 6], ms=3)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("erosion rate (1/A) dMe/dt [kg m$^{-2}$ s$^{-1}$]")
    ax.set_title("Fig. 6 analogue: erosion rate per unit pipe area (dots: points of the fit)", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def fig_rate_tau(runs):
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for k, a in enumerate(runs):
        c = COLOURS[k % 6]
        ok = np.isfinite(a.rate_snap) & np.isfinite(a.tau) & (a.d_over_h <= law.MAX_D_OVER_H)
        sel = a.fit.selected if a.fit.selected.size == a.tau.size else np.zeros(a.tau.size, bool)
        ax.plot(a.tau[ok & ~sel], a.rate_snap[ok & ~sel], "o", color=c, mfc="none", ms=4, alpha=0.6)
        ax.plot(a.tau[sel], a.rate_snap[sel], "o", color=c, ms=4, label=_label(a))
        if a.fit.ok:
            tt = np.linspace(a.fit.tau_c, np.max(a.tau[sel]), 50)
            ax.plot(tt, a.fit.k_d * (tt - a.fit.tau_c), "-", color=c, lw=1.2,
                    label=f"fit: k_d = {a.fit.k_d:.3g} s/m, tau_c = {a.fit.tau_c:.3g} Pa, "
                          f"R² = {a.fit.r2:.3f}")
    ax.set_xlabel("wall shear stress tau = R dP / L [Pa]")
    ax.set_ylabel("erosion rate [kg m$^{-2}$ s$^{-1}$]")
    ax.set_title("Fig. 7 analogue: erosion rate against shear stress, eq. 9 fits\n"
                 "(filled: increasing part used in the fit; open: other points, D/H <= 0.75)", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    return fig


def fig_diameter(runs):
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for k, a in enumerate(runs):
        c = COLOURS[k % 6]
        ax.plot(a.t_snap, a.D / a.H, "o-", color=c, ms=3, lw=1, label=f"{_label(a)}: profile")
        ax.plot(a.t_snap, a.D_mass / a.H, "--", color=c, lw=1, label=f"{_label(a)}: from Me")
    ax.axhline(law.MAX_D_OVER_H, color="0.4", ls=":", lw=1, label="D/H = 0.75 (end of eq. 10 use)")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("hole diameter D / H [-]")
    ax.set_title("Mean hole diameter: solid-fraction profile vs. eroded mass", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    return fig


def fig_profiles(a: RunAnalysis):
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    n = len(a.run.snapshots)
    picks = sorted(set(int(round(q * (n - 1))) for q in (0.0, 0.25, 0.5, 0.75, 1.0))) if n else []
    for k in picks:
        y, phi = a.profile(k)
        ax.plot(y / a.H, phi, lw=1.1, label=f"t = {a.t_snap[k]:.3g} s, D/H = {a.D[k] / a.H:.3f}")
    ax.axhline(0.5 * a.phi_intact, color="k", ls="--", lw=0.8,
               label=f"threshold 0.5 x phi_intact = {0.5 * a.phi_intact:.3f}")
    ax.set_xlabel("y / H [-]")
    ax.set_ylabel("solid fraction phi_w(y) over the sample length [-]")
    ax.set_title(f"Cross-section profiles, {_label(a)} (band w = d_mean)", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    return fig


def _stage_fields(a: RunAnalysis, n: int = 4) -> list:
    """Up to n (step, path) fields files at the stages closest to 0, 1/3, 2/3, 1 of the final Me."""
    files = list(a.run.fields_files)
    final = a.run.path / "fields_final.csv"
    if final.is_file():
        files.append((int(a.run.summary.get("steps", files[-1][0] + 1 if files else 0)), final))
    if len(files) <= n:
        return files
    dt = float(a.run.summary.get("dt") or _get(a.run.summary, "lattice", "dt", default=0) or 0)
    times = np.array([s * dt if dt else np.nan for s, _ in files])
    if not np.all(np.isfinite(times)) or a.t.size == 0:
        idx = np.linspace(0, len(files) - 1, n).round().astype(int)
        return [files[i] for i in sorted(set(idx))]
    me = np.interp(times, a.t, a.me)
    target = np.linspace(0.0, 1.0, n) * (a.me[-1] if a.me.size else 0.0)
    chosen = []
    for tg in target:
        order = np.argsort(np.abs(me - tg) + 1e-12 * np.arange(len(files)))
        for i in order:
            if i not in chosen:
                chosen.append(int(i))
                break
    return [files[i] for i in sorted(chosen)]


def fig_snapshots(a: RunAnalysis):
    stages = _stage_fields(a)
    if not stages:
        return None
    lx = float(_get(a.run.summary, "scene", "domain", "lx", default=0) or 0)
    fig, axes = plt.subplots(len(stages), 1, figsize=(7.2, 2.0 * len(stages) + 0.6), squeeze=False)
    snaps = a.run.snapshots
    snap_steps = np.array([s.step for s in snaps]) if snaps else np.zeros(0)
    vmax = 0.0
    grids = []
    for step, path in stages:
        g = rundata.read_fields(path)
        grids.append(g)
        vmax = max(vmax, float(np.percentile(g.speed, 99.5)))
    for ax, (step, path), g in zip(axes[:, 0], stages, grids):
        h = g.x[1] - g.x[0] if g.x.size > 1 else 1.0
        extent = [g.x[0] - h / 2, g.x[-1] + h / 2, g.y[0] - h / 2, g.y[-1] + h / 2]
        im = ax.imshow(g.speed, origin="lower", extent=extent, cmap="viridis", vmin=0, vmax=vmax or None,
                       interpolation="nearest", aspect="equal")
        t_label = ""
        if snaps:
            k = int(np.argmin(np.abs(snap_steps - step)))
            s = snaps[k]
            ec = EllipseCollection(2 * s.radius, 2 * s.radius, np.zeros_like(s.radius), units="xy",
                                   offsets=np.column_stack([s.x, s.y]), offset_transform=ax.transData,
                                   facecolors="none", edgecolors="white", linewidths=0.3)
            ax.add_collection(ec)
            t_label = f", disks at t = {s.time:.3g} s"
        frac = np.interp(step * float(a.run.summary.get("dt") or 0), a.t, a.fraction) if a.t.size else 0
        ax.set_title(f"{path.name}: Me/M0 = {frac:.2f}{t_label}", fontsize=8)
        ax.set_xlim(extent[0], lx or extent[1])
        ax.set_ylim(extent[2], extent[3])
        ax.tick_params(labelsize=7)
        for xv in (float(a.run.meta["x_in"]), float(a.run.meta["x_out"])):
            ax.axvline(xv, color="w", lw=0.5, ls=":")
        cb = fig.colorbar(im, ax=ax, fraction=0.025, pad=0.01)
        cb.set_label("|u| [m/s]", fontsize=7)
        cb.ax.tick_params(labelsize=6)
    axes[-1, 0].set_xlabel("x [m]")
    fig.suptitle(f"Fig. 4 analogue: fluid speed and disks, {_label(a)}", fontsize=10)
    fig.tight_layout()
    return fig


NEAR_HOLE = 2.0  # bond failures within this many mean diameters of the initial hole walls count as "at the hole"


def read_bond_breaks(run_dir: Path) -> dict | None:
    """bond_breaks.csv of a run (step, time, i, j, wall, shear, x, y; j = -1 for a disk-wall bond)."""
    path = Path(run_dir) / "bond_breaks.csv"
    if not path.exists():
        return None
    lines = path.read_text().splitlines()[1:]
    a = np.array([[float(v) for v in ln.split(",")] for ln in lines if ln.strip()]).reshape(-1, 8)
    return {"t": a[:, 1], "wall": a[:, 3] < 0, "shear": a[:, 5] > 0.5, "x": a[:, 6], "y": a[:, 7]}


def bond_mechanism(a) -> dict | None:
    """Where and when bonds fail: the grain-to-wall bonds against the grain-to-grain ones."""
    b = read_bond_breaks(a.run.path)
    if b is None:
        return None
    x_in, L = float(a.run.meta["x_in"]), float(a.L)
    wall, grain = b["wall"], ~b["wall"]
    t25 = a.times_to.get(0.25)
    first_wall = float(b["t"][wall].min()) if wall.any() else None
    t_sorted = np.sort(b["t"])
    dem = (a.run.summary.get("scene") or {}).get("dem") or {}
    kn_d = dem.get("kn_over_d")
    early = wall & (b["t"] <= (t25 if t25 is not None else np.inf))
    # Failures near the initial hole walls: within NEAR_HOLE mean diameters of the hole band
    # |y - H/2| < d_h/2, against that band's share of the sample's height (H - d_h).
    before = b["t"] <= (t25 if t25 is not None else np.inf)
    near = np.abs(b["y"] - 0.5 * a.H) < 0.5 * a.d_h + NEAR_HOLE * a.d_mean
    return {"breaks": int(b["t"].size), "wall_breaks": int(wall.sum()), "grain_breaks": int(grain.sum()),
            "breaks_before_t25": int(before.sum()),
            "near_hole_share": float(near[before].mean()) if before.any() else None,
            "near_hole_band_share": min(1.0, 2.0 * NEAR_HOLE * a.d_mean / (a.H - a.d_h)),
            "first_wall_s": first_wall, "t25": t25,
            "wall_before_t25": int(early.sum()),
            "wall_upstream_half_before_t25": int((early & (b["x"] < x_in + 0.5 * L)).sum()),
            "t90_s": float(t_sorted[int(0.9 * (t_sorted.size - 1))]) if t_sorted.size else None,
            # tensile breaking elongation of a bond, |Cn| / kn = (C/d) / (kn/d) (paper 2.1)
            "break_elongation_m": a.cohesion / float(kn_d) if kn_d else None,
            "bonds_created": _get(a.run.summary, "dem", "bonds_created")}


def fig_bond_failures(runs):
    """Bond failures over time along the sample: wall bonds (the sample's hold) against grain bonds."""
    data = [(a, read_bond_breaks(a.run.path)) for a in runs]
    data = [(a, b) for a, b in data if b is not None]
    if not data:
        return None
    fig, axes = plt.subplots(1, len(data), figsize=(4.2 * len(data), 3.8), squeeze=False)
    for ax, (a, b) in zip(axes[0], data):
        x_in, L = float(a.run.meta["x_in"]), float(a.L)
        xi = (b["x"] - x_in) / L
        g = ~b["wall"]
        ax.plot(b["t"][g], xi[g], ".", ms=2, color="0.6", label="grain-grain bond")
        ax.plot(b["t"][b["wall"]], xi[b["wall"]], "x", ms=4, color="C3", label="grain-wall bond")
        for lv, ls in ((0.25, "--"), (0.5, ":")):
            tl = a.times_to.get(lv)
            if tl is not None:
                ax.axvline(tl, color="k", ls=ls, lw=0.8, label=f"Me/M0 = {lv:g}")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("(x - x_in) / L of the failed bond's grain [-]")
        ax.set_title(_label(a), fontsize=9)
        ax.set_ylim(-0.05, 1.05)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=6, loc="lower right")
    fig.suptitle("Bond failures along the sample (0 = upstream end, 1 = outlet end) against time", fontsize=10)
    fig.tight_layout()
    return fig


def fig_study_series(extra: list):
    """Me/M0 against time for every run of the studies: colour = cohesion, line style = damping."""
    cohs = sorted({e["C/d [N/m]"] for e in extra})
    damps = sorted({e["local damping"] for e in extra}, reverse=True)
    dps = sorted({e["dP [Pa]"] for e in extra})
    fig, ax = plt.subplots(figsize=(7.2, 4.4))
    styles = ["-", "--", ":", "-."]
    for e in extra:
        k = cohs.index(e["C/d [N/m]"])
        ls = styles[damps.index(e["local damping"]) % 4]
        lw = 0.8 + 0.8 * dps.index(e["dP [Pa]"]) / max(1, len(dps) - 1)
        ax.plot(e["_t"], e["_fraction"], ls, color=COLOURS[k % 6], lw=lw,
                label=f"C/d = {e['C/d [N/m]']:g} N/m, damping {e['local damping']:g}, dP = {e['dP [Pa]']:g} Pa")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("eroded mass fraction Me/M0 [-]")
    ax.set_ylim(-0.02, 1.05)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=6, loc="best")
    ax.set_title("Studies: Me/M0 against time (colour: cohesion; line style: Cundall local damping)", fontsize=9)
    fig.tight_layout()
    return fig


def fig_extra(extra: list):
    groups = _study_groups(extra, "dP [Pa]", ("C/d [N/m]", "local damping"))
    if not groups:
        return None
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9.6, 4.0))
    for k, ((c, dmp), es) in enumerate(groups.items()):
        dp = [e["dP [Pa]"] for e in es]
        fr = [e["final Me/M0"] for e in es]
        pi = [e["tau0 t/(C/d)"] for e in es]
        ax1.plot(dp, fr, "o-", color=COLOURS[k % 6], label=f"C/d = {c:g} N/m, damping {dmp:g}")
        ax2.plot(pi, fr, "o-", color=COLOURS[k % 6], label=f"C/d = {c:g} N/m, damping {dmp:g}")
    for ax in (ax1, ax2):
        ax.axhline(ONSET_FRACTION, color="0.5", ls=":", lw=0.8)
        ax.grid(True, which="both", alpha=0.3)
        ax.set_ylabel("final eroded fraction Me/M0 [-]")
        ax.legend(fontsize=7)
    for ax, key in ((ax1, "dP [Pa]"), (ax2, "tau0 t/(C/d)")):
        xs = np.array([e[key] for e in extra], dtype=float)
        if xs.size and np.all(np.isfinite(xs)) and np.all(xs > 0) and xs.max() > 3 * xs.min():
            ax.set_xscale("log")
    ax1.set_xlabel("pressure drop dP [Pa]")
    ax2.set_xlabel("tau0 t / (C/d) = initial shear force on a grain / bond strength [-]", fontsize=9)
    fig.suptitle("Onset study (dP sweeps): eroded fraction at the end of each run", fontsize=10)
    fig.tight_layout()
    return fig


# ----------------------------------------------------------------------------- tables and text

def extra_row(run_dir: Path) -> dict:
    r = rundata.load_run(run_dir, need_snapshots=False, allow_diverged=True)  # diverged runs: study points
    m, s, ts = r.meta, r.summary, r.timeseries
    me = ts["removed_mass"]
    frac = float(me[-1] / float(m["M0"])) if me.size else float("nan")
    tau0 = float(erosion.shear_stress(float(m["d_h"]), float(m["dP"]), float(m["L"])))  # eq. 10
    fr = ts["removed_mass"] / float(m["M0"])
    t25, t50 = (erosion.time_to_fraction(ts["time"], fr, lv) for lv in (0.25, 0.5))
    return {"run": r.name, "status": s.get("status"), "C/d [N/m]": float(m["cohesion_over_d"]),
            "dP [Pa]": float(m["dP"]), "local damping": float(run_damping(r)),
            "tau0 [Pa]": tau0, "tau0 t/(C/d)": force_ratio(m),
            "simulated time [s]": float(s.get("time") or (ts["time"][-1] if ts["time"].size else 0)),
            "final Me/M0": frac, "t(Me/M0=0.25) [s]": t25 if t25 is not None else "never",
            "t(Me/M0=0.5) [s]": t50 if t50 is not None else "never",
            "removed grains": _last(ts, "removed_count"), "bonds broken": _last(ts, "bonds_broken"),
            "bonds created": _get(s, "dem", "bonds_created"),
            "_t": ts["time"], "_fraction": fr}


def run_damping(r) -> float:
    """The run's Cundall local damping coefficient (het_meta.json, else the scene in summary.json)."""
    v = r.meta.get("local_damping", _get(r.summary, "scene", "dem", "local_damping", default=0.0))
    return float(v or 0.0)


def _study_groups(extra: list, key: str, fixed: tuple) -> dict:
    """Runs grouped by the values of `fixed` (keys), each group sorted by `key`; groups of one run dropped."""
    groups = {}
    for e in extra:
        groups.setdefault(tuple(e[k] for k in fixed), []).append(e)
    return {g: sorted(es, key=lambda e: e[key]) for g, es in sorted(groups.items())
            if len({e[key] for e in es}) > 1}


def onset_text(extra: list) -> list:
    """The dP sweeps (same cohesion and damping): between which pressure drops erosion starts."""
    out = []
    for (c, dmp), es in _study_groups(extra, "dP [Pa]", ("C/d [N/m]", "local damping")).items():
        lab = f"C/d = {c:g} N/m, local damping {dmp:g}"
        no = [e for e in es if not (e["final Me/M0"] >= ONSET_FRACTION)]
        yes = [e for e in es if e["final Me/M0"] >= ONSET_FRACTION]
        if yes and no:
            lo = max((e for e in no if e["dP [Pa]"] < yes[0]["dP [Pa]"]), key=lambda e: e["dP [Pa]"],
                     default=None)
            hi = yes[0]
            out.append(f"{lab}: erosion (final Me/M0 >= {ONSET_FRACTION:g}) starts between "
                       f"dP = {_f(lo['dP [Pa]']) if lo else '–'} Pa (tau0 t/(C/d) = "
                       f"{_f(lo['tau0 t/(C/d)'], '.3g') if lo else '–'}) and dP = {_f(hi['dP [Pa]'])} Pa "
                       f"(tau0 t/(C/d) = {_f(hi['tau0 t/(C/d)'], '.3g')}) for the simulated durations."
                       + (f" The run at dP = {_f(hi['dP [Pa]'])} Pa was stopped by the solver as diverged after "
                          f"{hi['simulated time [s]']:.3g} s (Me/M0 = {hi['final Me/M0']:.3g} by then): the "
                          "flow through the widened hole at this dP is beyond what this lattice resolves "
                          "(the solver's divergence check, summary.json failure)."
                          if hi["status"] == "diverged" else ""))
        elif yes:
            out.append(f"{lab}: every run of the sweep erodes (lowest dP = {_f(yes[0]['dP [Pa]'])} Pa).")
        else:
            out.append(f"{lab}: no run of the sweep erodes (highest dP = {_f(es[-1]['dP [Pa]'])} Pa, "
                       f"tau0 t/(C/d) = {_f(es[-1]['tau0 t/(C/d)'], '.3g')}).")
    return out


def damping_text(extra: list) -> list:
    """The damping study (same cohesion and dP, several local damping values), run by run."""
    out = []
    for (c, dp), es in _study_groups(extra, "local damping", ("C/d [N/m]", "dP [Pa]")).items():
        parts = []
        for e in es:
            t25, t50 = e["t(Me/M0=0.25) [s]"], e["t(Me/M0=0.5) [s]"]
            parts.append(f"damping {e['local damping']:g}: final Me/M0 = {e['final Me/M0']:.3g} after "
                         f"{e['simulated time [s]']:.3g} s, t(0.25) = {_f(t25, '.3g') if isinstance(t25, float) else t25}, "
                         f"t(0.5) = {_f(t50, '.3g') if isinstance(t50, float) else t50}, "
                         f"bonds broken {e['bonds broken']} of {e['bonds created']}")
        out.append(f"C/d = {c:g} N/m, dP = {dp:g} Pa: " + "; ".join(parts) + ".")
    return out


def parameters(runs) -> dict:
    a = runs[0]
    m, s = a.run.meta, a.run.summary
    sc = s.get("scene", {})
    p = {
        "cohesions C/d = Cs/d = -Cn/d [N/m]": ", ".join(f"{x.cohesion:g}" for x in runs),
        "pressure drop dP [Pa]": ", ".join(sorted({f"{x.dP:g}" for x in runs})),
        "sample length L [m]": a.L, "sample x_in, x_out [m]": f"{float(m['x_in']):g}, {float(m['x_out']):g}",
        "channel height H [m]": a.H, "initial hole diameter d_h [m]": a.d_h,
        "initial sample mass M0 [kg] (per run)": ", ".join(f"{x.m0:.5g}" for x in runs),
        "disk density rho_s [kg/m^3]": float(m["rho_s"]), "disk thickness t [m]": a.thickness,
        "dry density of the sample rho_d = M0/(L (H - d_h) t) [kg/m^3]": ", ".join(f"{x.rho_d:.5g}" for x in runs),
        "mean disk diameter d_mean [m]": a.d_mean,
        "pipe area A = 2 L t [m^2]": a.area,
        "initial wall shear tau0 = (d_h/2) dP / L [Pa] (eq. 10)":
            ", ".join(f"{float(erosion.shear_stress(x.d_h, x.dP, x.L)):.4g}" for x in runs),
        "tau0 t / (C/d) (grain shear force / bond strength)": ", ".join(f"{force_ratio(x.run.meta):.3g}" for x in runs),
    }
    pk = m.get("packing") if isinstance(m.get("packing"), dict) else {}
    for key, name in (("packing_fraction", "packing fraction of the sample before drilling (pack.py)"),
                      ("coordination_number", "coordination number before drilling (contacts per disk)"),
                      ("n", "disks packed"), ("seed", "packing seed"), ("r_mean", "mean radius r_mean [m]"),
                      ("dispersion", "radius dispersion (radii uniform in r_mean (1 +/- dispersion))"),
                      ("procedure", "packing procedure")):
        if key in pk:
            p[name] = pk[key]
    for k in ("radius_factor", "h"):
        if k in m:
            p[f"meta {k}"] = m[k]
    for k, v in sorted(m.items()):
        if k not in rundata.META_REQUIRED and k not in ("radius_factor", "h") and not isinstance(v, (dict, list)):
            p[f"meta {k}"] = v
    for key, path in (("lambda", ("collision", "lambda")), ("collision model", ("collision", "model")),
                      ("nu [m^2/s]", ("fluid", "nu")), ("rho0 [kg/m^3]", ("fluid", "rho0")),
                      ("domain lx [m]", ("domain", "lx")), ("domain ly [m]", ("domain", "ly")),
                      ("lattice h [m]", ("domain", "h")), ("kn/d [N/m^2]", ("dem", "kn_over_d")),
                      ("ks/kn", ("dem", "ks_over_kn")), ("friction angle [deg]", ("dem", "friction_deg")),
                      ("mass convention", ("dem", "mass_convention")),
                      ("local damping", ("dem", "local_damping")),
                      ("bond tolerance [m]", ("dem", "bond_tolerance")),
                      ("run time [s]", ("run", "time")),
                      ("coupling radius_factor", ("coupling", "radius_factor"))):
        v = _get(sc, *path)
        if v is not None:
            p[key] = v
    for key, v in (("LB dt [s]", s.get("dt")), ("DE dt [s]", _get(s, "dem", "dt")),
                   ("DE substeps per LB step", _get(s, "dem", "substeps")),
                   ("lattice nx x ny", f"{_get(s, 'lattice', 'nx')} x {_get(s, 'lattice', 'ny')}"
                    if _get(s, "lattice", "nx") else None),
                   ("Mach (solver estimate)", _get(s, "lattice", "mach")),
                   ("disks (per run)",
                    ", ".join(str(_get(x.run.summary, "dem", "particles", default="–")) for x in runs)),
                   ("bonds created (per run)", ", ".join(str(_get(x.run.summary, "dem", "bonds_created", default="–"))
                                                        for x in runs))):
        if v is not None:
            p[key] = v
    return p


STEP_PARTS = ("map", "collide_stream", "forces", "dem")  # summary.json step_parts_s (Coupler::timers)


def step_shares(summary: dict) -> str:
    """Share of each part of a coupled step in its timed wall time, e.g. "12 / 50 / 30 / 8 %"."""
    t = summary.get("step_parts_s")
    if not isinstance(t, dict):
        return "–"
    total = sum(float(t.get(k, 0.0)) for k in STEP_PARTS)
    return " / ".join(f"{100.0 * float(t.get(k, 0.0)) / total:.0f}" for k in STEP_PARTS) + " %" if total > 0 else "–"


def performance_rows(runs) -> list:
    rows = []
    for a in runs:
        s = a.run.summary
        rows.append([_label(a), str(s.get("status")), _f(s.get("time")), _f(s.get("wall_time_s")),
                     str(s.get("steps", "–")), _f(s.get("steps_per_s")), _f(s.get("mlups")),
                     str(s.get("dem_steps", "–")), _f(de_steps_per_s(s)), _f(s.get("dem_disk_steps_per_s")),
                     step_shares(s)])
    return rows


def fit_rows(runs) -> list:
    rows = []
    for a in runs:
        f = a.fit
        rows.append([_label(a), _pm(f.k_d, f.se_k_d) if f.ok else "–",
                     _f(-math.log10(f.k_d), ".2f") if f.ok and f.k_d > 0 else "–",
                     _pm(f.tau_c, f.se_tau_c) if f.ok else "–", _f(f.r2, ".3f") if f.ok else "–",
                     str(f.n) if f.ok else f"– ({f.reason})", _f(a.times_to[0.25]), _f(a.times_to[0.5]),
                     _f(a.final_fraction, ".3f"), _f(a.peak_rate, ".3g"), _f(a.window, ".3g")])
    return rows


def result_variants(runs, extra) -> list:
    rows = []
    for a in runs:
        s, f = a.run.summary, a.fit
        rows.append({"N": int(f.n), "error": float(f.se_k_d / f.k_d) if f.ok and f.k_d else float("nan"),
                     "observed_order": None, "steps": int(s.get("steps", 0)),
                     "wall_time_s": float(s.get("wall_time_s", 0.0)), "mlups": float(s.get("mlups", 0.0)),
                     "cohesion_over_d": a.cohesion, "dP": a.dP, "k_d": f.k_d, "se_k_d": f.se_k_d,
                     "tau_c": f.tau_c, "se_tau_c": f.se_tau_c, "r2": f.r2, "fit_ok": f.ok,
                     "fit_reason": f.reason, "t_025": a.times_to[0.25], "t_050": a.times_to[0.5],
                     "final_fraction": a.final_fraction, "peak_rate": a.peak_rate,
                     "end_rate_ratio": a.end_rate_ratio, "window_s": a.window, "phi_intact": a.phi_intact,
                     "steps_per_s": s.get("steps_per_s"), "dem_steps": s.get("dem_steps"),
                     "dem_steps_per_s": de_steps_per_s(s), "run": a.run.name})
    out = [{"name": "erosion law per cohesion (N = points in the eq. 9 fit, error = se(k_d)/k_d)",
            "rows": rows}]
    if extra:
        out.append({"name": "extra runs (N = removed grains)",
                    "rows": [{"N": int(e["removed grains"] or 0), "error": float("nan"), "observed_order": None,
                              "steps": 0, "wall_time_s": 0.0, "mlups": 0.0, **{k: v for k, v in e.items() if not k.startswith("_")}} for e in extra]})
    return out


def diagnosis(runs, found) -> list:
    """Plain statements for what did not come out."""
    out = []
    none = [a for a in runs if not (a.final_fraction > 0)]
    if none:
        for a in none:
            broken = _last(a.run.timeseries, "bonds_broken")
            tau0 = float(erosion.shear_stress(a.d_h, a.dP, a.L))  # eq. 10
            out.append(
                f"Nothing was eroded in the run {a.run.name} ({_label(a)}, dP = {a.dP:g} Pa): Me(t) = 0 "
                f"over the whole {a.t[-1] if a.t.size else 0:.3g} s simulated"
                + (f", with {broken} bond(s) broken" if broken is not None else "")
                + f". The initial wall shear stress is tau0 = (d_h/2) dP/L = {tau0:.3g} Pa, so the mean "
                f"shear force on one wall grain, of order tau0 d t = {tau0 * a.d_mean * a.thickness:.3g} N, "
                f"is {force_ratio(a.run.meta):.3g} times the bond strength C = (C/d) d = "
                f"{a.cohesion * a.d_mean:.3g} N"
                + (": the mean fluid load is below what breaks a bond, consistent with no grain "
                   "detaching at this pressure drop" if force_ratio(a.run.meta) < 1.0 else
                   ": the mean fluid load exceeds a bond's strength, yet no grain left the sample")
                + ". The findings that need erosion cannot be checked on this run.")
    for a in runs:
        if 0 < a.final_fraction < findings.FINAL_MIN:
            n_rm, broken = _last(a.run.timeseries, "removed_count"), _last(a.run.timeseries, "bonds_broken")
            created = _get(a.run.summary, "dem", "bonds_created")
            out.append(
                f"Only a small part of the sample eroded in the run {a.run.name} ({_label(a)}): final "
                f"Me/M0 = {a.final_fraction:.3g}" + (f" ({n_rm} grains)" if n_rm is not None else "")
                + f" after {a.t[-1]:.3g} s" + (f"; bonds broken: {broken}" if broken is not None else "")
                + (f" of {created} created" if created is not None else "")
                + f". The initial grain shear force over bond strength is tau0 t/(C/d) = "
                f"{force_ratio(a.run.meta):.3g}.")
    for a in runs:
        end = a.end_rate_ratio
        if a.final_fraction > 0 and math.isfinite(end) and end > findings.LEVEL_OFF_MAX:
            out.append(
                f"The run {a.run.name} ({_label(a)}) was still eroding when it ended at {a.t[-1]:.3g} s: "
                f"the rate at the end is {end:.2f} of its peak and Me/M0 = {a.final_fraction:.3g}, so the "
                "simulated time is too short to see the eroded fraction level off"
                + (" or to reach Me/M0 = 0.5" if a.times_to[0.5] is None else "") + ".")
    for a in runs:
        m = bond_mechanism(a)
        if m and m["breaks"] and m["t25"] is not None:
            near, band = m["near_hole_share"], m["near_hole_band_share"]
            at_hole = near is not None and near > 1.5 * band
            out.append(
                f"Mechanism, {_label(a)}: of {m['breaks']} bond failures, {m['wall_breaks']} are grain-to-wall "
                "bonds" + (f" (the first at {m['first_wall_s']:.3g} s)" if m["first_wall_s"] is not None else "")
                + f"; before Me/M0 = 0.25 ({m['t25']:.3g} s) {m['breaks_before_t25']} bonds had failed, "
                f"{m['wall_before_t25']} of them to the walls, and a share {near:.2f} of them lay within "
                f"{NEAR_HOLE:g} mean diameters of the initial hole walls, a band holding a share {band:.2f} of the "
                "sample's height (figure bond_failures.png); 90 % of all failures happened by "
                f"{m['t90_s']:.3g} s. "
                + ("The failures concentrate at the hole walls, as erosion by the wall shear (eq. 9) supposes."
                   if at_hole else
                   "The bonds do not fail preferentially at the hole walls: the sample loosens in its bulk and is "
                   "carried out, rather than worn from the hole walls by the wall shear stress that eq. 9 relates "
                   "the rate to; nothing then ties the rate to tau.")
                + (f" A bond breaks in tension at an elongation |Cn|/kn = (C/d)/(kn/d) = {m['break_elongation_m']:.2g} m, "
                   f"{m['break_elongation_m'] / a.d_mean:.1e} of a grain diameter: nanometres of relative displacement "
                   "between neighbours break a bond"
                   + (", and the elastic response of the undamped bonded skeleton to the seepage load (about dP x H "
                      "per metre of depth, applied at once) is of that order" if run_damping(a.run) == 0 else "")
                   + " (the damping study below compares the sample with and without damping)."
                   if m["break_elongation_m"] else ""))
    for fd in found:
        if not fd.reproduced:
            out.append(f"Finding ({fd.key}) is NOT reproduced: {fd.details}.")
    return out


def method_notes(runs) -> list:
    a = runs[0]
    return [
        "Eroded mass Me(t): the column removed_mass of timeseries.csv (cumulative mass of the disks "
        "taken out by the outlet sink, mass convention m = rho_s pi r^2 t); M0 from het_meta.json.",
        f"Erosion rate per unit pipe area: rate = (1/A) dMe/dt with A = 2 L t (both walls of the 2D "
        f"slot over the sample length; A = {a.area:.4g} m^2, constant as the slot widens). dMe/dt is the "
        "slope of the least-squares line (GSL gsl_fit_linear) through the samples of Me in a centred "
        "window of width W, evaluated only where the whole window lies in the record; W is 1/20 of the "
        "active erosion period (onset to 95 % of the final Me), at least 5 sample intervals, so that a "
        "window holds about 5 % of the eroded grains and the staircase of discrete grains is averaged.",
        "Mean hole diameter D(t): for each particles_series.csv snapshot, the solid fraction phi_w(y) of "
        "a horizontal band of height w = d_mean across the sample [x_in, x_out], computed exactly (area of "
        "each disk inside the band rectangle, closed form; no grid sampling). D is the height of the "
        "connected band around the axis y = H/2 where phi_w < 0.5 phi_intact, phi_intact being the solid "
        "fraction of the intact sample (first snapshot, the two bands between walls and hole shrunk by "
        "one d_mean); crossings are interpolated linearly. A band one diameter high crosses half the "
        "packing fraction at the grains' surface, so D is the gap between the hole's walls. For "
        "comparison the figure also shows D_mass = d_h + Me / (rho_d L t), the diameter if both walls "
        "receded evenly.",
        "Shear stress: tau = (D/2) dP / L (paper eq. 10), used while D/H <= 0.75 as in the paper.",
        "Fit of eq. 9: the rate at the snapshot times against tau, using only the first increasing part "
        "of the rate (samples up to the rate peak, D/H <= 0.75, rate > 0), then iterated to keep only "
        "tau > tau_c; GSL gsl_fit_linear gives rate = c0 + c1 tau, k_d = c1, tau_c = -c0/c1, standard "
        "errors from GSL's covariance (scaled by the residual variance), propagated to tau_c to first "
        "order. The chain is tested on the analytic 2D HET solution of Bonelli & Brivois (2008), where it "
        "recovers k_d and tau_c to 1e-6 (analysis/tests).",
    ]


# ----------------------------------------------------------------------------- rendering

def _inline_html(text: str) -> str:
    return re.sub(r"`([^`]+)`", r"<code>\1</code>", html.escape(str(text)))


def render(blocks: list, result: dict, pngs: dict) -> tuple[str, str]:
    v = result["verdict"]
    md = [f"# {result['title']}", "",
          f"**Verdict: {v.upper()}** — case `{result['case']}`, kind {result['kind']}, mode "
          f"`{result['mode']}`, generated {result['generated']}", ""]
    ht = [f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(result['title'])}</title>"
          f"<style>{hreport.CSS}</style></head><body>", f"<h1>{html.escape(result['title'])}</h1>",
          f"<p><span class='{v}'>Verdict: {v.upper()}</span> — case <code>{result['case']}</code>, kind "
          f"{result['kind']}, mode <code>{html.escape(result['mode'])}</code>, generated "
          f"{result['generated']}</p>"]
    nfig = 0
    for b in blocks:
        kind = b[0]
        if kind == "h2":
            md += [f"## {b[1]}", ""]
            ht.append(f"<h2>{html.escape(b[1])}</h2>")
        elif kind == "p":
            md += [b[1], ""]
            ht.append(f"<p>{_inline_html(b[1])}</p>")
        elif kind == "table":
            head, rows = b[1], b[2]
            md += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
            md += ["| " + " | ".join(str(c).replace("|", "\\|") for c in r) + " |" for r in rows]
            md.append("")
            ht.append("<table><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in head) + "</tr>")
            for r in rows:
                cells = []
                for c in r:
                    c = str(c)
                    cls = {"PASS": "pass", "REPRODUCED": "pass", "FAIL": "fail",
                           "NOT REPRODUCED": "fail"}.get(c)
                    cells.append(f"<td class='{cls}'>{c}</td>" if cls else f"<td>{_inline_html(c)}</td>")
                ht.append("<tr>" + "".join(cells) + "</tr>")
            ht.append("</table>")
        elif kind == "fig":
            nfig += 1
            md += [f"![Figure {nfig}]({b[1]})", "", f"*Figure {nfig}: {b[2]}*", ""]
            data = base64.b64encode(pngs[b[1]]).decode("ascii")
            ht.append(f"<figure><img alt='Figure {nfig}' src='data:image/png;base64,{data}'>"
                      f"<figcaption>Figure {nfig}: {_inline_html(b[2])}</figcaption></figure>")
    ht.append("</body></html>")
    return "\n".join(md) + "\n", "\n".join(ht) + "\n"


# ----------------------------------------------------------------------------- main

def build(run_dirs, extra_dirs, mode: str, window: float | None):
    runs = [analyse_run(rundata.load_run(d), window=window) for d in run_dirs]
    runs.sort(key=lambda a: a.cohesion)
    extra = [dict(extra_row(Path(d)), role="extra") for d in extra_dirs]
    if extra:  # the main runs are points of the same study (e.g. the paper's dP in a dP sweep)
        seen = {Path(d).resolve() for d in extra_dirs}
        extra = [dict(extra_row(Path(d)), role="main") for d in run_dirs if Path(d).resolve() not in seen] + extra
    found = findings.evaluate(runs)
    thresholds = [fd.threshold() for fd in found]

    pngs, figs = {}, []

    def add(name, fig, caption):
        if fig is not None:
            pngs[name] = hfig.png_bytes(fig)
            figs.append({"file": name, "caption": caption})

    lowest = runs[0]
    add("fig4_snapshots.png", fig_snapshots(lowest),
        f"Fig. 4 analogue, {_label(lowest)}: fluid speed |u| (colour) from the fields_<step>.csv "
        "snapshots at up to four stages of erosion, with the disks still in the domain drawn as circles "
        "of their true radius (particles_series.csv at the nearest output step); dotted lines: sample "
        "ends x_in, x_out.")
    add("fig5_eroded_fraction.png", fig_eroded_fraction(runs),
        "Fig. 5 analogue: eroded mass fraction Me/M0 against time for each cohesion; circles and "
        "squares mark the times to Me/M0 = 0.25 and 0.5 of finding (b).")
    add("fig6_rate_time.png", fig_rate_time(runs),
        "Fig. 6 analogue: erosion rate per unit pipe area (1/A) dMe/dt, A = 2 L t, from the local "
        "least-squares slope over the window W; dots: the snapshot times used in the eq. 9 fit.")
    add("fig7_rate_tau.png", fig_rate_tau(runs),
        "Fig. 7 analogue: erosion rate against the wall shear stress tau = (D/2) dP / L (eq. 10) while "
        "D/H <= 0.75, with the GSL least-squares fits of eq. 9 on the increasing part of the rate.")
    add("hole_diameter.png", fig_diameter(runs),
        "Mean hole diameter D/H from the solid-fraction profile (markers) and from the eroded mass "
        "(dashed, D_mass = d_h + Me/(rho_d L t)), with the 75 % limit of the eq. 10 evaluation.")
    if lowest.run.snapshots:
        add("profiles.png", fig_profiles(lowest),
            f"Solid-fraction profiles phi_w(y) across the sample for {_label(lowest)} at five times, and "
            "the hole threshold (half the intact solid fraction).")
    add("bond_failures.png", fig_bond_failures(runs),
        "Bond failures (bond_breaks.csv) against time and position along the sample for each cohesion: "
        "grain-to-wall bonds (crosses), which hold the sample in the box, and grain-to-grain bonds (dots); "
        "vertical lines: times to Me/M0 = 0.25 and 0.5.")
    if extra:
        add("study_eroded_fraction.png", fig_study_series(extra),
            "Studies: eroded mass fraction Me/M0 against time for the main runs and every extra run "
            "(damping study: the same samples with the DE damping off; onset study: other pressure drops).")
        add("extra_runs.png", fig_extra(extra),
            "Onset study: final eroded fraction Me/M0 against the pressure drop and against "
            f"tau0 t/(C/d), the initial wall shear force on one grain over its bond strength; dotted: "
            f"the {ONSET_FRACTION:g} level taken as onset of erosion.")

    params = parameters(runs)
    result = hreport.make_result(CASE, TITLE, REFERENCE, params, result_variants(runs, extra), thresholds,
                                 figs, mode, kind="validation")

    kd_ok = [a.fit.k_d for a in runs if a.fit.ok and a.fit.k_d > 0]
    blocks = [("h2", "What is compared"), ("p", REFERENCE["description"]),
              ("p", f"Reference: {REFERENCE['source']}"),
              ("h2", "Findings of the paper (thresholds)"),
              ("p", "Each finding of the paper's section 3 is checked on the runs; the verdict is pass "
                    "only if all are reproduced. The limits quantify the paper's qualitative statements "
                    "(analysis/findings.py)."),
              ("table", ["finding", "measured", "limit", "verdict", "numbers"],
               [[f"({fd.key}) {fd.statement}", _f(fd.value, ".4g"), fd.limit,
                 "REPRODUCED" if fd.reproduced else "NOT REPRODUCED", fd.details] for fd in found])]
    diag = diagnosis(runs, found)
    if diag:
        blocks += [("h2", "What did not come out")] + [("p", t) for t in diag]
    blocks += [("h2", "Erosion law fits (eq. 9) per cohesion"),
               ("table", ["cohesion", "k_d ± se [s/m]", "I = -log10 k_d", "tau_c ± se [Pa]", "R²",
                          "points", "t(Me/M0=0.25) [s]", "t(0.5) [s]", "final Me/M0",
                          "peak rate [kg m^-2 s^-1]", "window W [s]"], fit_rows(runs))]
    if len(kd_ok) >= 2:
        blocks.append(("p", f"Spread of k_d over the cohesions: max/min = {max(kd_ok) / min(kd_ok):.3g}."))
    blocks += [("h2", "Context: experimental erosion coefficients (Wan & Fell 2004)"),
               ("p", WAN_FELL_TEXT),
               ("table", ["quantity", "value [s/m]", "erosion rate index I"],
                [["Wan & Fell (2004): span of the erosion rate index groups",
                  f"{WAN_FELL_CE[0]:g} to {WAN_FELL_CE[1]:g}", "6 to 1"],
                 ["Wolf Creek Dam soils, HET (Wahl & Erdogan 2008)",
                  f"{10 ** -WOLF_CREEK_I[1]:.2g} to {10 ** -WOLF_CREEK_I[0]:.2g}",
                  f"{WOLF_CREEK_I[1]:g} to {WOLF_CREEK_I[0]:g}"]]
                + [[f"fitted k_d, {_label(a)}", _f(a.fit.k_d, ".3g"), _f(-math.log10(a.fit.k_d), ".2f")]
                   for a in runs if a.fit.ok and a.fit.k_d > 0])]
    if extra:
        keys = [k for k in extra[0].keys() if not k.startswith("_")]
        blocks += [("h2", "Studies (extra runs)"),
                   ("p", "Runs passed with --extra-runs, with the main runs (role main) as further points "
                         "of each study: the damping study (the same samples and dP with Cundall's local "
                         "damping off) and the onset study (reduced mode: each cohesion that does not "
                         "erode at the paper's dP once more at twice that dP; full mode: a sweep in dP for "
                         "every cohesion). tau0 = (d_h/2) dP / L (eq. 10) is the initial wall shear stress and "
                         "tau0 t/(C/d) the initial shear force on one grain, tau0 d t, over its bond "
                         "strength (C/d) d.")]
        dt_ = damping_text(extra)
        if dt_:
            blocks += [("p", "Damping study:")] + [("p", t) for t in dt_]
        blocks += [("p", t) for t in onset_text(extra)]
        blocks.append(("table", keys, [[_f(e[k]) if isinstance(e[k], float) else str(e[k]) for k in keys]
                                       for e in extra]))
    blocks += [("h2", "Performance (summary.json)"),
               ("table", ["run", "status", "simulated time [s]", "wall time [s]", "LB steps",
                          "LB steps/s", "MLUPS", "DE steps", "DE steps/s (DE steps / wall time)",
                          "DE disk-steps/s (solver)",
                          "share of a step: mapping / collide-stream / disk links and forces / DEM"],
                performance_rows(runs)),
               ("p", "Shares from the solver's timers (summary.json step_parts_s): mapping = disks on the "
                     "lattice, refill of uncovered nodes and the boundary links; collide-stream = the fluid "
                     "step with the domain boundaries; disk links and forces = bounce-back on the disk links "
                     "with the momentum exchange and the two-step force average; DEM = the DE sub-steps."),
               ("h2", "Parameters"),
               ("table", ["name", "value"], [[k, hreport.fmt(v)] for k, v in params.items()]),
               ("h2", "Method")] + [("p", t) for t in method_notes(runs)]
    blocks += [("p", "Run directories: " + ", ".join(f"`{a.run.path}`" for a in runs)
                + (("; extra: " + ", ".join(f"`{d}`" for d in extra_dirs)) if extra_dirs else "") + ".")]
    blocks.append(("h2", "Figures"))
    blocks += [("fig", f["file"], f["caption"]) for f in figs]
    return result, pngs, blocks, found


def write(result, pngs, blocks, reports_root) -> Path:
    folder = Path(reports_root) / result["kind"] / result["case"]
    folder.mkdir(parents=True, exist_ok=True)
    for old in folder.glob("*.png"):
        if old.name not in pngs:
            old.unlink()
    (folder / "result.json").write_text(json.dumps(_json_safe(result), indent=2) + "\n")
    for name, data in pngs.items():
        (folder / name).write_bytes(data)
    md, page = render(blocks, result, pngs)
    (folder / "report.md").write_text(md)
    (folder / "report.html").write_text(page)
    return folder


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", nargs="+", required=True, help="one run directory per cohesion")
    ap.add_argument("--extra-runs", nargs="*", default=[], help="further study runs (e.g. a dP sweep)")
    ap.add_argument("--reports", required=True, help="reports root; writes <root>/validation/het/")
    ap.add_argument("--mode", choices=("reduced", "full"), default="full")
    ap.add_argument("--window", type=float, help="window W [s] of the rate (default: automatic)")
    args = ap.parse_args(argv)
    try:
        result, pngs, blocks, found = build(args.runs, args.extra_runs, args.mode, args.window)
        folder = write(result, pngs, blocks, args.reports)
    except (rundata.RunDataError, json.JSONDecodeError, OSError, ValueError) as exc:
        print(f"[het] error: {exc}", file=sys.stderr)
        return 2
    except Exception:  # noqa: BLE001 - a real error: say where
        traceback.print_exc()
        return 1
    for fd in found:
        print(f"[het] {'REPRODUCED    ' if fd.reproduced else 'NOT REPRODUCED'} ({fd.key}) "
              f"{fd.statement}: {_f(fd.value, '.4g')} (limit {fd.limit})")
    print(f"[het] verdict {result['verdict'].upper()} -> {folder / 'report.html'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
