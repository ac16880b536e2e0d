"""The performance report's figures: MLUPS against size with the roofline, strong scaling, DEM cost,
the step split."""
from __future__ import annotations

from harness import figures as hfig  # sets the Agg backend before pyplot

import matplotlib.pyplot as plt  # noqa: E402

from performance.targets import BYTES_PER_UPDATE_MIN, TARGET_DEM_1, TARGET_DEM_2


def add_figures(case, m, threads, sweep, bw, scaling, dem, split):
    """The four figures of the report, added to the case."""
    caches = {c["level"]: c["size_bytes"] for c in m.get("caches", []) if c["type"] in ("Unified", "Data")}
    fig, ax = plt.subplots(figsize=(7.2, 4.6))
    for (store, t), pts in sorted(sweep.items()):
        pts.sort()
        style = {"streaming": "o-", "in_place": "D-"}.get(store, "s--")
        what = "in place (AA)" if store == "in_place" else f"two lattices, {store} stores"
        ax.semilogx([p[2] / 2**20 for p in pts], [p[1] for p in pts], style, mfc="none",
                    label=f"BGK, {what}, {t} thread(s)")
    for t in threads:
        g = bw.get(("streaming", t))
        if g:
            ax.axhline(g * 1e9 / BYTES_PER_UPDATE_MIN / 1e6, ls=":", color="C%d" % (t + 4),
                       label=f"roofline B_nt/144 B, {t} thread(s)")
    for lvl, size in sorted(caches.items()):
        if lvl >= 2:
            ax.axvline(size / 2**20, color="0.6", lw=0.8)
            ax.text(size / 2**20, ax.get_ylim()[1] * 0.97, f" L{lvl}", va="top", fontsize=8, color="0.4")
    hfig.label_axes(ax, "working set: the population array(s) the step touches [MiB]",
                    "MLUPS (best repetition)", "BGK step against the lattice size (cache-resident to memory-bound)",
                    legend_size=7, which="both")
    case.add_figure("mlups_vs_size.png", fig,
                    "MLUPS of the BGK step (doubly periodic, double) "
                 "against the size of the population arrays it touches (one in place, two otherwise): in "
                 "place (AA pattern), two lattices with ordinary and with streaming stores, 1 and 2 "
                 "threads; dotted: the roofline from the measured non-temporal copy bandwidth; vertical "
                 "lines: the L2 and L3 sizes the system reports.")

    fig, ax = plt.subplots(figsize=(7.2, 4.2))
    labels = [r["item"] for r in scaling]
    twos = [r["speed-up"] for r in scaling]
    if labels:
        y = range(len(labels))
        ax.barh(list(y), twos, color="C0")
        ax.axvline(2.0, color="k", ls=":", label="ideal (2)")
        ax.axvline(1.0, color="0.5", lw=0.8)
        ax.set_yticks(list(y))
        ax.set_yticklabels(labels, fontsize=8)
        ax.invert_yaxis()
        ax.legend(fontsize=8)
    ax.set_xlabel("speed-up from 1 to 2 threads (best repetitions)")
    ax.set_title("Strong scaling", fontsize=10)
    ax.grid(True, axis="x", alpha=0.3)
    case.add_figure("strong_scaling.png", fig,
                    "Speed-up from 1 to 2 threads of the copy, the "
                 "periodic kernels, the scenes and the DEM (ratio of best repetitions).")

    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for t in threads:
        pts = sorted((n, 1e9 / r) for (n, tt), r in dem.items() if tt == t)
        if pts:
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o-", mfc="none", label=f"{t} thread(s)")
    for t, goal in ((1, TARGET_DEM_1), (2, TARGET_DEM_2)):
        if t in threads:
            ax.axhline(1e9 / goal, ls=":", color="C%d" % (t - 1), label=f"target {goal:g} disk-steps/s ({t} thr.)")
    hfig.label_axes(ax, "disks in the bonded packing", "wall time per disk-step [ns] (log)",
                    "DEM cost per disk-step against N", which="both")
    case.add_figure("dem_cost.png", fig,
                    "Wall time per disk-step of dense bonded packings at rest "
                 "(coordination about 4) against the number of disks; dotted: the targets.")

    if split:
        fig, ax = plt.subplots(figsize=(7.2, 4.2))
        keys = ("mapping", "collide_stream", "boundaries", "links", "forces", "dem")
        labels = [f"{n}, {t} thr." for (n, t) in split]
        left = [0.0] * len(labels)
        for k, key in enumerate(keys):
            vals = [100 * split[s][key] / sum(split[s][q] for q in keys) for s in split]
            ax.barh(labels, vals, left=left, color=f"C{k}", label=key.replace("_", "-"))
            left = [a + v for a, v in zip(left, vals)]
        ax.invert_yaxis()
        ax.set_xlabel("share of the step [%]")
        ax.set_title("Step split (timed from outside through the public APIs)", fontsize=10)
        ax.legend(fontsize=7, ncol=3, loc="lower right")
        case.add_figure("step_split.png", fig,
                        "Share of each part of a step: mapping (disks -> "
                     "lattice), collide-stream, domain boundaries, disk links (bounce-back and momentum "
                     "exchange), force hand-over, DEM sub-steps.")
