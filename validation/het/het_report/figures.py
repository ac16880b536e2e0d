"""Figures of the HET report: the paper's Figs. 4-7 analogues, hole diameter, profiles, bond failures, studies."""
from __future__ import annotations

import numpy as np

from analysis import law, rundata
from analysis.bonds import read_bond_breaks
from analysis.pipeline import RunAnalysis
from harness import figures as hfig  # sets the Agg backend before pyplot

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402

from .common import COLOURS, ONSET_FRACTION, get, label, study_groups


def fig_eroded_fraction(runs):
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for k, a in enumerate(runs):
        ax.plot(a.t, a.fraction, "-", color=COLOURS[k % 6], lw=1.4, label=label(a))
        for lv, mk in ((0.25, "o"), (0.5, "s")):
            t = a.times_to.get(lv)
            if t is not None:
                ax.plot([t], [lv], mk, color=COLOURS[k % 6], mfc="none", ms=6)
    ax.axhline(1.0, color="0.5", lw=0.8, ls=":")
    for lv in (0.25, 0.5):
        ax.axhline(lv, color="0.7", lw=0.6, ls="--")
    hfig.label_axes(ax, "time t [s]", "eroded fraction Me / M0 [-]", "Fig. 5 analogue: eroded mass fraction")
    return fig


def fig_diameter(runs):
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for k, a in enumerate(runs):
        c = COLOURS[k % 6]
        ax.plot(a.t_snap, a.D / a.H, "o-", color=c, ms=3, lw=1, label=f"{label(a)}: profile")
        ax.plot(a.t_snap, a.D_mass / a.H, "--", color=c, lw=1, label=f"{label(a)}: from Me")
    ax.axhline(law.MAX_D_OVER_H, color="0.4", ls=":", lw=1, label="D/H = 0.75 (end of eq. 10 use)")
    hfig.label_axes(ax, "time t [s]", "hole diameter D / H [-]",
                    "Mean hole diameter: solid-fraction profile vs. eroded mass", legend_size=7)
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
    hfig.label_axes(ax, "y / H [-]", "solid fraction phi_w(y) over the sample length [-]",
                    f"Cross-section profiles, {label(a)} (band w = d_mean)", legend_size=7)
    return fig


def _stage_fields(a: RunAnalysis, n: int = 4) -> list:
    """Up to n (step, path) fields files at the stages closest to 0, 1/3, 2/3, 1 of the final Me."""
    files = list(a.run.fields_files)
    final = a.run.path / "fields_final.csv"
    if final.is_file():
        files.append((int(a.run.summary.get("steps", files[-1][0] + 1 if files else 0)), final))
    if len(files) <= n:
        return files
    dt = float(a.run.summary.get("dt") or get(a.run.summary, "lattice", "dt", default=0) or 0)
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
    lx = float(get(a.run.summary, "scene", "domain", "lx", default=0) or 0)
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
    fig.suptitle(f"Fig. 4 analogue: fluid speed and disks, {label(a)}", fontsize=10)
    fig.tight_layout()
    return fig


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
        ax.set_title(label(a), fontsize=9)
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
    groups = study_groups(extra, "dP [Pa]", ("C/d [N/m]", "local damping"))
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
