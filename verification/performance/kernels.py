"""The performance report's machine and kernel tables: memory bandwidth (STREAM copy), the doubly
periodic kernels against the roofline, the row loop's instruction set, MLUPS against lattice size."""
from __future__ import annotations

from performance.bench import best, best_rep, counter, cpu_share, find, find_all, loads, median, merged, mlups, spread
from performance.targets import BYTES_PER_UPDATE_MIN, TARGET_ROOFLINE


def gib(x):
    return x / 2**30


def bandwidth(data, threads):
    """The copy bandwidth table; bw and bw_share: GB/s and CPU share per (store, threads)."""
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
    variants = []
    variants.append({"name": "Memory bandwidth: STREAM copy, best of a pass before and a pass after the other "
                             "measurements (wall time per copy; iterations of the best repetition)", "rows": rows,
                     "headers": {"N": None, "steps": "iterations"}})
    return variants[0], bw, bw_share


def periodic_kernels(data, threads, bw, bw_share):
    """Periodic BGK/TRT MLUPS against the roofline B_nt / 144 B; periodic MLUPS and CPU share per
    (kernel, store, threads); the roofline targets."""
    targets = []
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
    variants = []
    variants.append({"name": f"Doubly periodic {n_periodic}^2 lattice, double precision "
                             "(wall time per step; automatic = the solver's choice)", "rows": rows,
                     "headers": {"N": "threads", "steps": "iterations"}})
    return variants[0], periodic, periodic_share, targets


def isa_rows(data, bld):
    """The build's own row loop instruction set against the run-time choice."""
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
    variants = []
    variants.append({"name": "Row loop instruction set in this build: the build's own (KernelIsa::baseline) "
                             "against the run-time choice (same bits)", "rows": rows,
                     "headers": {"N": "nodes per side", "steps": "iterations"}})
    return variants[0]


def size_sweep(data):
    """BGK MLUPS against the lattice size; sweep: (cells, MLUPS, working set) per (store, threads)."""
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
    variants = []
    variants.append({"name": "BGK step against the lattice size", "rows": rows,
                     "headers": {"N": "nodes per side", "steps": "iterations"}})
    return variants[0], sweep
