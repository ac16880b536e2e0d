#!/usr/bin/python3
"""Performance: memory bandwidth, LB kernels, structured and coupled scenes, DEM throughput.

What runs
    lbde_bench (solver/bench, Google Benchmark) measures in one process and one run:
    (1) the machine's memory bandwidth: a STREAM-style copy (McCalpin, "Copy") with ordinary and
        with non-temporal stores, arrays four times the last-level cache, 1 and 2 threads;
    (2) the LB step on a doubly periodic 2048 x 2048 lattice, BGK and TRT in double precision:
        in place (AA pattern, one array), two lattices with ordinary / with streaming stores, and
        "automatic" (what a solver run chooses: in place here), 1 and 2 threads; and BGK against the
        lattice size (64^2 .. 4096^2: cache-resident to memory-bound);
    (3) scenes with structure: a channel (walls, Zou-He ends, 4096 x 1024), the disk-drag scene
        (Schaefer & Turek 1996 geometry, a fixed disk through the coupling, 200 nodes across the
        disk) and a HET-like coupled scene (600 x 200, several hundred free bonded disks), whole
        steps and a split of the step into mapping, collide-stream, boundaries, disk links, forces
        and DEM, timed from outside through the public APIs (solver/bench/scenes.hpp);
    (4) DEM throughput on dense bonded packings at rest (coordination about 4) of 1e3, 1e4, 1e5
        disks, 1 and 2 threads;
    and checks that the LB state after N steps is bitwise identical with 1 and 2 threads.

Derived quantities (each with its source)
    MLUPS = lattice nodes x steps / wall time / 1e6 (all nodes, solid ones included).
    Roofline MLUPS = B_nt / 144 B: measured non-temporal copy bandwidth over 9 reads + 9 writes
        of 8 B per node (Williams, Waterman & Patterson, CACM 52(4) 2009, roofline; Wellein et al.,
        Comput. Fluids 35 (2006) for the LB byte count).
    Bytes per update: the sweep's own traffic model (lb::sweep_traffic: lines read, lines written
        whole with streaming stores, ordinary lines with their write-allocate read;
        lb::sweep_traffic_in_place: each line read once and written back once, 144 B).
    Effective bandwidth = MLUPS x bytes per update; its ratio to the measured copy bandwidth.
    Copy bandwidth counted as STREAM does: 16 B per element (write-allocate not counted).
    Disk-steps per second = disks x DE steps / wall time; cost per disk-step = its inverse.

Noise
    The machine is shared. Every measurement is repeated (full: 10 to 40 repetitions) and the best
    (shortest) repetition is reported; the copy, the periodic kernels, the scenes and the DEM run
    in two passes (before and after the size sweep), their repetitions pooled, with the median, the spread between them, the 1-minute
    load average at each repetition and the CPU share = process CPU time / (threads x wall time)
    of the best repetition (1 when the process had its cores all the time).

Thresholds (judged)
    Only correctness: the benchmark ran and wrote its JSON; every determinism check (1 vs 2 threads,
    streaming vs ordinary stores) is bitwise identical. Timing targets are measured and tabulated
    (met / not met), never judged.

Modes
    gate: lbde_bench --smoke (small sizes, one repetition: checks that it runs, not the numbers);
    full: the whole benchmark (a few minutes).

lbde_bench is looked up next to lbde: Path(--lbde).parent / "bench" / "lbde_bench" (the build
tree's layout: build/<preset>/solver/lbde and build/<preset>/solver/bench/lbde_bench), or taken
from the environment variable LBDE_BENCH. The raw JSON is kept as lbde_bench.json in the report
folder. Reproduce: build/release/solver/bench/lbde_bench --json out.json (see solver/bench/README.md).
"""
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from harness import baseline as bl  # noqa: E402
from harness import Case  # noqa: E402
from harness import thresholds as th  # noqa: E402

from performance import user_runs  # noqa: E402
from performance.bench import (best, best_rep, counter, cpu_share, find, find_all, loads,  # noqa: E402
                               median, merged, mlups, piece, run_bench, spread)

import matplotlib.pyplot as plt  # noqa: E402  (figures set the Agg backend)

TITLE = "Performance: memory bandwidth, LB kernels, scenes and DEM throughput"
BYTES_PER_UPDATE_MIN = 144.0  # 9 reads + 9 writes of 8 B per node (D2Q9, double)

# Targets of the issue: measured and reported, never asserted.
TARGET_ROOFLINE = 0.70      # periodic BGK/TRT MLUPS >= 70 % of B_nt / 144 B
TARGET_SCENE = 0.85         # channel and drag MLUPS >= 85 % of the periodic kernel's
TARGET_HET_LATTICE = 0.70   # HET-like lattice part >= 70 % of the periodic kernel's MLUPS
TARGET_DEM_1 = 1.5e7        # disk-steps/s, 1e4 bonded disks, one core
TARGET_DEM_2 = 3.0e7        # disk-steps/s, 1e4 bonded disks, two cores
TARGET_DEM_SPREAD = 0.25    # cost per disk-step from 1e3 to 1e5 disks within 25 %
# Through `lbde run`, one thread, same-run ratios (user_runs.py; issue "every run as fast as the
# benchmark says"): the YADE-sized scene's MLUPS against its periodic lattice; the real HET scene's
# lattice part against its periodic lattice, its DE part, its whole step; two threads; neighbours.
TARGET_USER_YADE = 0.70
TARGET_USER_HET_LATTICE = 0.80
TARGET_USER_HET_DEM = 3.0e7    # disk-steps/s
TARGET_USER_HET_STEP_MS = 1.0  # ms per LB step, one thread
TARGET_USER_SPEEDUP = 1.6      # two threads against one, each scene
TARGET_USER_SIDE = 0.90        # two --threads 1 runs side by side: each keeps 90 % of one alone
TARGET_USER_BUSY = 1.0         # a 2-thread run beside a process holding a core: not slower than 1 thread

REFERENCE = {
    "description": "Measured throughput of the solver's kernels against the machine's measured "
                   "memory bandwidth (roofline), of structured and coupled scenes against the "
                   "periodic kernel, and of the DEM engine against the targets of the performance "
                   "issue; split of a coupled step into its parts. Timings are reported, never judged.",
    "source": "McCalpin, STREAM benchmark (Copy kernel); Williams, Waterman & Patterson, Roofline, "
              "CACM 52(4) 2009; Wellein, Zeiser, Hager & Donath, Comput. Fluids 35 (2006) (LB "
              "bytes per update); Schaefer & Turek (1996) 2D-1 geometry",
}


def user_tables(m):
    """Tables and target rows of user_runs.measure (runs through lbde run)."""
    runs = [{"N": r["threads"], **r} for r in m["runs"]]
    side = [{"N": 1, "scene": r["scene"], "alone steps/s": r["alone steps/s"],
             "side by side steps/s": r["side by side steps/s"], "kept (slower of the two / alone)": r["kept"]}
            for r in m["side_by_side"]]
    busy = [{"N": 2, **r} for r in m["busy"]]
    variants = [
        {"name": "Runs through lbde run (N = threads; best of the repetitions; parts from summary.json "
                 "step_parts_ms_per_step; periodic = the doubly periodic BGK lattice of the same size, run "
                 "in the same session)", "rows": runs},
        {"name": "Two lbde run --threads 1 side by side, each against one alone", "rows": side},
        {"name": "lbde run beside another process holding one core (a 1-thread periodic run): 2 threads "
                 "against 1 thread", "rows": busy}]
    t = []

    def target(text, value, limit, met):
        t.append({"N": 1, "target": text, "measured": value, "limit": limit, "met": bool(met),
                  "CPU-share corrected": None})

    by = {(r["scene"], r["threads"]): r for r in m["runs"]}
    if ("het_like_yade", 1) in by:
        v = by[("het_like_yade", 1)]["/ periodic"]
        target("lbde run, YADE-sized HET-like scene, 1 thread: MLUPS / periodic lattice", v,
               f">= {TARGET_USER_YADE}", v >= TARGET_USER_YADE)
    if ("het", 1) in by:
        h = by[("het", 1)]
        v = h.get("lattice part / periodic", float("nan"))
        target("lbde run, HET scene, 1 thread: lattice part MLUPS / periodic lattice", v,
               f">= {TARGET_USER_HET_LATTICE}", v >= TARGET_USER_HET_LATTICE)
        v = h.get("DE disk-steps/s", float("nan"))
        target("lbde run, HET scene, 1 thread: DE sub-steps, disk-steps/s", v, f">= {TARGET_USER_HET_DEM:g}",
               v >= TARGET_USER_HET_DEM)
        v = h["ms per step"]
        target("lbde run, HET scene, 1 thread: whole step, ms", v, f"<= {TARGET_USER_HET_STEP_MS}",
               v <= TARGET_USER_HET_STEP_MS)
    for name in user_runs.SCENES:
        if (name, 1) in by and (name, 2) in by:
            v = by[(name, 2)]["steps/s"] / by[(name, 1)]["steps/s"]
            target(f"lbde run, {name}: 2 threads / 1 thread, steps/s", v, f">= {TARGET_USER_SPEEDUP}",
                   v >= TARGET_USER_SPEEDUP)
    for r in m["side_by_side"]:
        target(f"lbde run, {r['scene']}: two --threads 1 runs side by side, each / one alone", r["kept"],
               f">= {TARGET_USER_SIDE}", r["kept"] >= TARGET_USER_SIDE)
    for r in m["busy"]:
        target(f"lbde run, {r['scene']}: 2 threads / 1 thread beside a process holding a core", r["2 / 1"],
               f">= {TARGET_USER_BUSY}", r["2 / 1"] >= TARGET_USER_BUSY)
    return variants, t


def gib(x):
    return x / 2**30


def body(case):
    exe, cmd, rc, data, raw = run_bench(case)
    smoke = data["mode"] == "smoke"
    folder = case.folder
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "lbde_bench.json").write_text(raw.read_text())
    m, bld = data["machine"], data["build"]
    threads = sorted({b["params"]["threads"] for b in data["benchmarks"] if "threads" in b["params"]})
    variants, targets = [], []

    # Memory bandwidth.
    bw, bw_share, rows = {}, {}, []
    for store in ("ordinary", "streaming"):
        for t in threads:
            passes = find_all(data, "stream_copy", store=store, threads=t)
            b = merged(passes)
            if not b:
                continue
            g = counter(b, "bytes") / best(b) / 1e9  # GB/s, STREAM's count: 16 B per element copied
            bw[(store, t)] = g
            bw_share[(store, t)] = cpu_share(b)
            lo, hi = loads(b)
            rows.append({"N": t, "steps": int(best_rep(b)["iterations"]), "wall_time_s": best(b),
                         "store": store, "threads": t, "best GB/s": g,
                         "best per pass GB/s": ", ".join(f"{p['params'].get('pass', '?')} "
                                                         f"{counter(p, 'bytes') / best(p) / 1e9:.2f}" for p in passes),
                         "median GB/s": counter(b, "bytes") / median(b) / 1e9, "spread": spread(b),
                         "CPU share": cpu_share(b), "array GiB": gib(counter(b, "array_bytes")),
                         "load1": f"{lo:.2f}..{hi:.2f}"})
    variants.append({"name": "Memory bandwidth: STREAM copy, best of a pass before and a pass after the other "
                             "measurements (N = threads; wall time per copy)", "rows": rows})

    # Periodic kernels against the roofline.
    rows, periodic, periodic_share = [], {}, {}
    n_periodic = None
    for kernel in ("bgk", "trt"):
        for store in ("in_place", "ordinary", "streaming", "automatic"):
            for t in threads:
                b = find(data, "periodic", kernel=kernel, store=store, threads=t)
                if not b:
                    continue
                n_periodic = b["params"]["n"]
                mu, bpu = mlups(b), counter(b, "bytes_per_update")
                nt_bw = bw.get(("streaming", t))
                # roofline MLUPS = B_nt / 144 B (Williams et al. 2009; 9 reads + 9 writes of 8 B per node)
                roof = nt_bw * 1e9 / BYTES_PER_UPDATE_MIN / 1e6 if nt_bw else float("nan")
                eff = mu * 1e6 * bpu / 1e9  # effective bandwidth = updates/s x bytes per update [GB/s]
                periodic[(kernel, store, t)] = mu
                periodic_share[(kernel, store, t)] = cpu_share(b)
                lo, hi = loads(b)
                rows.append({"N": t, "steps": int(best_rep(b)["iterations"]), "wall_time_s": best(b),
                             "mlups": mu, "kernel": kernel, "store": store,
                             "in place": bool(counter(b, "in_place")),
                             "streams": bool(counter(b, "streaming")), "median MLUPS": mlups(b, median(b)),
                             "bytes/update": bpu, "effective GB/s": eff,
                             "eff. / NT copy": eff / nt_bw if nt_bw else float("nan"),
                             "roofline MLUPS": roof, "MLUPS / roofline": mu / roof,
                             "CPU share": cpu_share(b), "MLUPS / CPU share": mu / cpu_share(b),
                             "load1": f"{lo:.2f}..{hi:.2f}"})
                if store == "automatic":
                    corr = (mu / cpu_share(b)) / (roof / bw_share.get(("streaming", t), 1.0))
                    targets.append({"N": t, "target": f"periodic {kernel.upper()} {n_periodic}^2, {t} thread(s): "
                                    "MLUPS / roofline (B_nt / 144 B)", "measured": mu / roof,
                                    "limit": f">= {TARGET_ROOFLINE}", "met": mu / roof >= TARGET_ROOFLINE,
                                    "CPU-share corrected": corr})
    variants.append({"name": f"Doubly periodic {n_periodic}^2 lattice, double precision "
                             "(N = threads; wall time per step; automatic = the solver's choice)", "rows": rows})

    # Instruction set of the row loop: the build's own against the run-time choice.
    rows = []
    for b in data["benchmarks"]:
        if b["group"] != "isa":
            continue
        p = b["params"]
        rows.append({"N": p["n"], "steps": int(best_rep(b)["iterations"]), "wall_time_s": best(b), "mlups": mlups(b),
                     "kernel": p["kernel"], "row loop": bld.get("kernel_isa") if p["isa"] == "automatic"
                     else bld.get("kernel_isa_baseline"), "threads": p["threads"],
                     "streams": bool(counter(b, "streaming")), "spread": spread(b), "CPU share": cpu_share(b),
                     "MLUPS / CPU share": mlups(b) / cpu_share(b)})
    variants.append({"name": "Row loop instruction set in this build: the build's own (KernelIsa::baseline) "
                             "against the run-time choice (N = nodes per side; same bits)", "rows": rows})

    # MLUPS against lattice size.
    rows, sweep = [], {}
    for b in data["benchmarks"]:
        if b["group"] != "size_sweep":
            continue
        p = b["params"]
        mu = mlups(b)
        sweep.setdefault((p["store"], p["threads"]), []).append((counter(b, "cells"), mu, counter(b, "working_set_bytes")))
        rows.append({"N": p["n"], "steps": int(best_rep(b)["iterations"]), "wall_time_s": best(b), "mlups": mu,
                     "store": p["store"], "threads": p["threads"], "working set MiB": counter(b, "working_set_bytes") / 2**20,
                     "bytes/update": counter(b, "bytes_per_update"), "spread": spread(b), "CPU share": cpu_share(b)})
    variants.append({"name": "BGK step against the lattice size (N = nodes per side)", "rows": rows})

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
    variants.append({"name": "Scenes: whole steps (N = lattice nodes; MLUPS over all nodes; wall time per step)",
                     "rows": rows})
    variants.append({"name": "Step split (best per part over the repetitions; wall time = sum of the parts)",
                     "rows": split_rows})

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
    variants.append({"name": "DEM: dense bonded packings at rest (N = disks; wall time per DE step)", "rows": rows})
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
    variants.append({"name": "Strong scaling 1 -> 2 threads (N = threads of the second column)", "rows": scaling})

    user_variants, user_targets = user_tables(user_runs.measure(str(case.lbde), case.work / "user_runs", case.mode))
    variants += user_variants
    targets += user_targets
    if smoke:
        for r in targets:
            r["target"] += " [smoke sizes: not the target's conditions]"
    variants.append({"name": "Targets of the issue (measured, never judged)", "rows": targets})
    variants.append({"name": "Determinism (bitwise comparisons of the LB state, and of the disks when coupled)",
                     "rows": [{"N": c["steps"], "steps": c["steps"], "check": c["check"],
                               "identical": c["bitwise_identical"]} for c in data["determinism"]]})

    # ---- figures ----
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
    ax.set_xlabel("working set: the population array(s) the step touches [MiB]")
    ax.set_ylabel("MLUPS (best repetition)")
    ax.set_title("BGK step against the lattice size (cache-resident to memory-bound)", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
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
    ax.set_xlabel("disks in the bonded packing")
    ax.set_ylabel("wall time per disk-step [ns] (log)")
    ax.set_title("DEM cost per disk-step against N", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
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

    # ---- thresholds: correctness only ----
    thr = [th.equal_to("lbde_bench ran to completion and wrote its JSON (1 = yes)", 1.0 if rc in (0, 1) else 0.0, 1.0),
           th.equal_to("determinism checks not bitwise identical (1 vs 2 threads, store paths)",
                       float(sum(not c["bitwise_identical"] for c in data["determinism"])), 0.0)]

    l0, l1 = data["load_average_start"], data["load_average_end"]
    all_loads = [r["counters"]["load1"] for b in data["benchmarks"] for r in b["repetitions"]
                 if "load1" in r["counters"]]
    params = {
        "CPU": m.get("cpu_model"), "logical CPUs": m.get("logical_cpus"), "physical cores": m.get("physical_cores"),
        "sockets": m.get("sockets"), "memory GiB": round(gib(m.get("memory_bytes", 0)), 1),
        "caches": ", ".join(f"L{c['level']} {c['type'][0]} {c['size_bytes'] // 1024} KiB" for c in m.get("caches", [])),
        "CPU flags": ", ".join(k for k, v in m.get("cpu_flags", {}).items() if v), "OS": m.get("os"),
        "compiler": bld.get("compiler"), "build type": bld.get("build_type"), "LBDE_NATIVE": bld.get("lbde_native"),
        "kernel row loop ISA (collision + streaming stores)": bld.get("kernel_isa"),
        "build's own ISA (KernelIsa::baseline)": bld.get("kernel_isa_baseline"),
        "copy benchmark ISA": bld.get("copy_isa"),
        "automatic streaming above (MiB)": bld.get("streaming_threshold_bytes", 0) / 2**20,
        "benchmark mode": data["mode"], "lbde_bench": str(exe), "command": " ".join(cmd),
        "started": data["started"], "finished": data["finished"],
        "load average at start (1, 5, 15 min)": ", ".join(f"{x:.2f}" for x in l0),
        "load average at end": ", ".join(f"{x:.2f}" for x in l1),
        "1-min load during the measurements": (f"{min(all_loads):.2f} .. {max(all_loads):.2f}" if all_loads else "–"),
    }
    notes = [
        "Timings are measured, never judged: the verdict covers only that the benchmark ran and that "
        "the LB state is bitwise identical with 1 and 2 threads (and with ordinary and streaming "
        "stores). The targets of the performance issue are tabulated as met / not met.",
        f"The machine is shared (1-minute load average {params['1-min load during the measurements']} "
        f"on {m.get('logical_cpus')} logical CPUs during the measurements). Each number is the best "
        "of several repetitions (for the copy, the periodic kernels, the scenes and the DEM pooled "
        "over two passes, one before and one after the size sweep: another tenant sharing the "
        "physical cores slows the cache-resident scenes and the DEM by up to 2x for minutes at a "
        "time while the memory-bound kernels barely move); 'spread' = median / best - 1 and 'CPU share' = process CPU time / "
        "(threads x wall time) of the best repetition say how noisy it was: a CPU share well below 1 "
        "means other processes held the cores.",
        "'CPU-share corrected' divides each rate by the CPU share of its measurement (the rate "
        "the process would have reached holding its cores the whole time, other tenants' memory "
        "traffic still included): an estimate shown beside the wall-clock value, which alone "
        "decides 'met'.",
        "Roofline MLUPS = (measured non-temporal copy bandwidth, same thread count) / 144 B (9 reads "
        "+ 9 writes of 8 B per node). Bytes per update come from the sweep's traffic model "
        "(lb::sweep_traffic): about 144 B in place (AA pattern: every line read once and written back "
        "once, no write-allocate) and with streaming stores (plus the partial head and tail line "
        "of each row), 216 B with ordinary stores between two lattices (write-allocate). 'eff. / NT copy' = MLUPS x bytes "
        "per update / copy bandwidth; above 1 means part of the traffic was served by the caches.",
        "Scene MLUPS count every lattice node (solid ones included). The step split times the parts "
        "of real steps from outside: Coupler::map(); Fluid::step(), the lattice part: the in-place "
        "sweep with the disk links fused into it (each disk's links run as soon as the rows of its "
        "boundary nodes are swept, while they are in cache) and the domain boundaries; inside it, "
        "the disk links (ParticleBoundary::apply_seconds(), with 2 threads the first thread's time) "
        "and the domain boundaries (timed alone on a shadow copy of the populations); collide-stream "
        "= Fluid::step - links - boundaries; a replica of the Coupler's private force hand-over; "
        "Engine::run(). 'lattice part' MLUPS = lattice nodes / Fluid::step time.",
    ]
    if smoke:
        notes.insert(0, "Gate (smoke) mode: small sizes and one repetition; it checks that the benchmark "
                     "runs and writes its JSON. The numbers are not measured under the targets' conditions.")
    case.parameters, case.variants, case.thresholds, case.notes = params, variants, thr, notes


# ---- throughput trend against the committed baseline (baseline.json): never gating ----------
# Same-run ratios only (two measurements of one run divided, so that most of the machine's speed and
# load cancels): kernel MLUPS / roofline, scene MLUPS / periodic BGK, the HET-like lattice part /
# periodic BGK, speed-up 1 -> 2 threads. Higher is better; 10 % is about the spread of one
# ratio between runs on the shared 2-core machine.
TREND_KEYS = ("MLUPS / roofline", "/ periodic BGK", "lattice part / periodic BGK", "speed-up")


def trend_figures(result, policy):
    out = []
    for var in result["variants"]:
        for r in var["rows"]:
            label = r.get("item") or ", ".join(f"{r[k]}" for k in ("kernel", "store", "scene") if k in r)
            label += f", {r['threads']} thread(s)" if "threads" in r else f", N = {r.get('N')}"
            for k in TREND_KEYS:
                v = r.get(k)
                if isinstance(v, (int, float)) and not isinstance(v, bool) and v == v:
                    out.append(bl.figure(f"{label}: {k}", v, "higher", rel=policy.rel))
    return out


BASELINE = bl.Policy(path=HERE / "baseline.json", rel=0.10, gating=False, extract=trend_figures,
                     why="Trend of the same-run ratios only (never judged); 10 % tolerance.")
CASE = Case("performance", TITLE, REFERENCE, doc=__doc__, baseline=BASELINE, kind="performance",
            completion="lbde_bench ran to completion and wrote its JSON (1 = yes)")


if __name__ == "__main__":
    sys.exit(CASE.main(body))
