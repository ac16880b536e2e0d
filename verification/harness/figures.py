"""Matplotlib helpers shared by the cases. Every helper returns a Figure; png_bytes() renders it.

Series are plain dicts so cases stay readable:
    profile:     {"label", "x", "y"}                 numerical values (markers)
    analytic:    {"label", "x", "y"}                 reference (line)
    convergence: {"label", "N", "error", "order"}    order=None: no fitted slope in legend
    work:        {"label", "wall", "error"}
"""
from __future__ import annotations

import io
import os

os.environ.setdefault("MPLBACKEND", "Agg")
import matplotlib  # noqa: E402

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

MARKERS = "osD^v<>ph*"
TINY = 1e-17  # floor for log plots of exact (round-off level) errors


def label_axes(ax, xlabel: str, ylabel: str, title: str, title_size: float = 10, legend_size: float = 8,
               which: str = "major"):
    """Axis labels, the title, a light grid and the legend: the finish of most report figures."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=title_size)
    ax.grid(True, which=which, alpha=0.3)
    ax.legend(fontsize=legend_size)


def png_bytes(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    return buf.getvalue()


def _new(title: str | None):
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    if title:
        ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    return fig, ax


def profile_figure(numerical: list, analytic: list, xlabel: str, ylabel: str,
                   title: str | None = None):
    """Numerical values as markers against analytic curves as lines."""
    fig, ax = _new(title)
    for k, a in enumerate(analytic):
        ax.plot(a["x"], a["y"], "-", color="0.2" if k == 0 else None, lw=1.2, label=a["label"])
    for k, s in enumerate(numerical):
        ax.plot(s["x"], s["y"], MARKERS[k % len(MARKERS)], ms=4, mfc="none", label=s["label"])
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=8, framealpha=0.85)
    return fig


def residual_figure(series: list, xlabel: str, ylabel: str, title: str | None = None):
    """|numerical - analytic| (already scaled) on a log axis, one marker line per series."""
    fig, ax = _new(title)
    for k, s in enumerate(series):
        ax.semilogy(s["x"], np.maximum(np.abs(s["y"]), TINY), MARKERS[k % len(MARKERS)] + "-",
                    ms=4, lw=0.8, mfc="none", label=s["label"])
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=8, framealpha=0.85)
    return fig


def convergence_figure(series: list, xlabel: str = "resolution N (cells across H) [-]",
                       ylabel: str = "relative L2 error [-]", guide_order: float | None = 2.0,
                       title: str | None = None):
    """Error against resolution, log-log; the fitted LSQ slope goes into the legend."""
    fig, ax = _new(title)
    for k, s in enumerate(series):
        n = np.asarray(s["N"], dtype=float)
        e = np.maximum(np.asarray(s["error"], dtype=float), TINY)
        label = s["label"]
        if s.get("order") is not None:
            label += f"  (LSQ slope {-s['order']:.3f})"
        ax.loglog(n, e, MARKERS[k % len(MARKERS)] + "-", ms=5, mfc="none", label=label)
    fitted = [s for s in series if s.get("order") is not None]
    if guide_order is not None and fitted:  # guide through the first fitted series' coarsest point
        n = np.asarray(fitted[0]["N"], dtype=float)
        e0 = max(float(fitted[0]["error"][0]), TINY)
        ax.loglog(n, e0 * (n / n[0]) ** (-guide_order), "k:", lw=1,
                  label=f"slope -{guide_order:g} guide")
    if series:
        ticks = sorted({int(v) for s in series for v in s["N"]})
        ax.set_xticks(ticks)
        ax.set_xticklabels([str(t) for t in ticks])
        ax.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=8, framealpha=0.85)
    return fig


def work_precision_figure(series: list, xlabel: str = "wall time [s]",
                          ylabel: str = "relative L2 error [-]", title: str | None = None):
    """Error against wall time (work-precision), log-log, one line per variant."""
    fig, ax = _new(title)
    for k, s in enumerate(series):
        w = np.maximum(np.asarray(s["wall"], dtype=float), 1e-6)
        e = np.maximum(np.asarray(s["error"], dtype=float), TINY)
        ax.loglog(w, e, MARKERS[k % len(MARKERS)] + "-", ms=5, mfc="none", label=s["label"])
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=8, framealpha=0.85)
    return fig
