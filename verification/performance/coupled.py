"""The performance report's scene and DEM tables: structured and coupled scenes (whole steps and
their split), DEM throughput, strong scaling 1 -> 2 threads."""
from __future__ import annotations

from performance import user_runs
from performance.bench import best, best_rep, counter, cpu_share, find, find_all, loads, median, merged, mlups, piece, spread
from performance.targets import (TARGET_DEM_1, TARGET_DEM_2, TARGET_DEM_SPREAD, TARGET_HET_LATTICE,
                                 TARGET_SCENE)


def scene_rows(data, threads, periodic, periodic_share):
    """Scenes against the periodic BGK kernel and the step split; split: the parts per (scene, threads)."""
    variants, targets = [], []
    # Scenes: whole steps, ratios, split.
    rows, split_rows, split = [], [], {}
    for name in ("channel", "drag", "het", *user_runs.SCENES):
        for t in threads:
            b = find(data, "scene", scene=name, threads=t)
            s = find(data, "scene_split", scene=name, threads=t)
            if not b:
                continue
            ref = periodic.get(("bgk", "automatic", t))
            ref_share = periodic_share.get(("bgk", "automatic", t), 1.0)
            mu = mlups(b)
            corr = (mu / cpu_share(b)) / (ref / ref_share) if ref else float("nan")
            row = {"N": int(counter(b, "cells")), "steps": int(best_rep(b)["iterations"]), "wall_time_s": best(b),
                   "mlups": mu, "scene": name, "threads": t,
                   "lattice": f"{int(counter(b, 'nx'))} x {int(counter(b, 'ny'))}",
                   "in place": bool(counter(b, "in_place")), "streams": bool(counter(b, "streaming")),
                   "free disks": int(counter(b, "free_disks")),
                   "DE sub-steps": int(counter(b, "substeps")), "links": int(counter(b, "links")),
                   "/ periodic BGK": mu / ref if ref else float("nan"), "spread": spread(b), "CPU share": cpu_share(b),
                   "MLUPS / CPU share": mu / cpu_share(b)}
            if s:
                parts = {k: piece(s, k + "_s") for k in
                         ("mapping", "collide_stream", "boundaries", "links", "forces", "dem", "fluid_step")}
                split[(name, t)] = parts
                lattice = parts["fluid_step"]  # the real Fluid::step: sweep with fused links + boundaries
                row["lattice-part MLUPS"] = counter(b, "cells") / lattice / 1e6  # nodes / lattice time
                row["lattice part / periodic BGK"] = row["lattice-part MLUPS"] / ref if ref else float("nan")
                total = sum(parts[k] for k in ("mapping", "collide_stream", "boundaries", "links", "forces", "dem"))
                split_rows.append({"N": int(counter(b, "cells")), "wall_time_s": total, "scene": name, "threads": t,
                                   **{f"{k} ms": parts[k] * 1e3 for k in
                                      ("mapping", "collide_stream", "boundaries", "links", "forces", "dem")},
                                   "forces (links + hand-over) ms": (parts["links"] + parts["forces"]) * 1e3,
                                   "sum ms": total * 1e3, "whole step ms": best(b) * 1e3,
                                   "Fluid::step ms": parts["fluid_step"] * 1e3,
                                   **{f"{k} %": 100 * parts[k] / total for k in ("mapping", "collide_stream", "dem")}})
            rows.append(row)
            if ref and name in ("channel", "drag"):
                targets.append({"N": t, "target": f"{name} scene, {t} thread(s): MLUPS / periodic BGK MLUPS",
                                "measured": mu / ref, "limit": f">= {TARGET_SCENE}", "met": mu / ref >= TARGET_SCENE,
                                "CPU-share corrected": corr})
            if ref and name == "het" and "lattice part / periodic BGK" in row:
                v = row["lattice part / periodic BGK"]
                targets.append({"N": t, "target": f"HET-like, {t} thread(s): lattice part MLUPS / periodic BGK MLUPS",
                                "measured": v, "limit": f">= {TARGET_HET_LATTICE}", "met": v >= TARGET_HET_LATTICE,
                                "CPU-share corrected": None})  # the split's parts carry no CPU time
    variants.append({"name": "Scenes: whole steps (MLUPS over all nodes; wall time per step)",
                     "rows": rows, "headers": {"N": "lattice nodes", "steps": "iterations"}})
    variants.append({"name": "Step split (best per part over the repetitions; wall time = sum of the parts)",
                     "rows": split_rows, "headers": {"N": "lattice nodes"}})
    return variants, split, targets


def dem_rows(data):
    """DEM throughput on bonded packings; dem and dem_share: disk-steps/s and CPU share per (disks, threads)."""
    variants, targets = [], []
    # DEM.
    rows, dem, dem_share = [], {}, {}
    dem_keys = sorted({(b["params"]["disks"], b["params"]["threads"]) for b in data["benchmarks"] if b["group"] == "dem"})
    for n_disks, n_threads in dem_keys:
        b = merged(find_all(data, "dem", disks=n_disks, threads=n_threads))
        p = b["params"]
        rate = p["disks"] / best(b)  # disk-steps/s = disks x DE steps / wall time (one step per iteration)
        dem[(p["disks"], p["threads"])] = rate
        dem_share[(p["disks"], p["threads"])] = cpu_share(b)
        lo, hi = loads(b)
        rows.append({"N": p["disks"], "steps": int(best_rep(b)["iterations"]), "wall_time_s": best(b),
                     "threads": p["threads"], "disk-steps/s": rate, "median disk-steps/s": p["disks"] / median(b),
                     "ns per disk-step": 1e9 / rate, "coordination": counter(b, "coordination"),
                     "bonds per disk": counter(b, "bonds_per_disk"), "spread": spread(b),
                     "CPU share": cpu_share(b), "disk-steps/s / CPU share": rate / cpu_share(b),
                     "load1": f"{lo:.2f}..{hi:.2f}"})
    variants.append({"name": "DEM: dense bonded packings at rest (wall time per DE step)", "rows": rows,
                     "headers": {"N": "disks", "steps": "iterations"}})
    for t, goal in ((1, TARGET_DEM_1), (2, TARGET_DEM_2)):
        if (10000, t) in dem:
            targets.append({"N": t, "target": f"DEM 1e4 bonded disks, {t} thread(s): disk-steps/s",
                            "measured": dem[(10000, t)], "limit": f">= {goal:g}", "met": dem[(10000, t)] >= goal,
                            "CPU-share corrected": dem[(10000, t)] / dem_share[(10000, t)]})
        costs = [1.0 / dem[(n, t)] for n in (1000, 10000, 100000) if (n, t) in dem]
        if len(costs) == 3:
            v = max(costs) / min(costs) - 1.0
            cc = [dem_share[(n, t)] / dem[(n, t)] for n in (1000, 10000, 100000)]
            targets.append({"N": t, "target": f"DEM cost per disk-step, 1e3..1e5 disks, {t} thread(s): max/min - 1",
                            "measured": v, "limit": f"<= {TARGET_DEM_SPREAD}", "met": v <= TARGET_DEM_SPREAD,
                            "CPU-share corrected": max(cc) / min(cc) - 1.0})
    return variants[0], dem, targets


def strong_scaling(data, threads, bw, periodic, dem):
    """Speed-up 1 -> 2 threads of the copy, the periodic kernels, the scenes and the DEM."""
    variants = []
    # Strong scaling 1 -> 2 threads.
    scaling = []
    if 1 in threads and 2 in threads:
        def scale(label, one, two, unit):
            if one and two:
                scaling.append({"N": 2, "item": label, "1 thread": one, "2 threads": two, "unit": unit,
                                "speed-up": two / one})
        scale("STREAM copy, non-temporal", bw.get(("streaming", 1)), bw.get(("streaming", 2)), "GB/s")
        scale("STREAM copy, ordinary", bw.get(("ordinary", 1)), bw.get(("ordinary", 2)), "GB/s")
        for k in ("bgk", "trt"):
            scale(f"periodic {k.upper()} (automatic stores)", periodic.get((k, "automatic", 1)),
                  periodic.get((k, "automatic", 2)), "MLUPS")
        for name in ("channel", "drag", "het"):
            b1, b2 = find(data, "scene", scene=name, threads=1), find(data, "scene", scene=name, threads=2)
            if b1 and b2:
                scale(f"{name} scene", mlups(b1), mlups(b2), "MLUPS")
        for n in (1000, 10000, 100000):
            scale(f"DEM {n} disks", dem.get((n, 1)), dem.get((n, 2)), "disk-steps/s")
    variants.append({"name": "Strong scaling 1 -> 2 threads", "rows": scaling, "headers": {"N": None}})
    return variants[0], scaling
