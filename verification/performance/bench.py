"""The performance case's benchmark: running lbde_bench and reading its JSON (solver/bench/README.md
describes the schema). Nothing here judges or reports."""
from __future__ import annotations

import json
import os
import statistics
import subprocess
from pathlib import Path

from performance import user_runs


def bench_path(lbde: Path) -> Path:
    """lbde_bench next to lbde (build/<preset>/solver/bench/lbde_bench), or $LBDE_BENCH."""
    env = os.environ.get("LBDE_BENCH")
    path = Path(env) if env else Path(lbde).parent / "bench" / "lbde_bench"
    if not path.is_file() or not os.access(path, os.X_OK):
        raise FileNotFoundError(f"lbde_bench not found or not executable: {path} "
                                "(built with Google Benchmark, libbenchmark-dev; or set LBDE_BENCH)")
    return path


def find(data, group, **params):
    found = find_all(data, group, **params)
    return merged(found)  # the passes of one benchmark (first, last) as one


def find_all(data, group, **params):
    return [b for b in data["benchmarks"]
            if b["group"] == group and all(b["params"].get(k) == v for k, v in params.items())]


def merged(bs):
    """One benchmark entry holding the repetitions of several (the two passes of the copy, the
    periodic kernels, the scenes and the DEM)."""
    if not bs:
        return None
    strip = [{k: v for k, v in b["params"].items() if k != "pass"} for b in bs]
    if any(p != strip[0] for p in strip) or len({b["group"] for b in bs}) != 1:
        raise ValueError(f"merged: entries differ in more than their pass: {[b['name'] for b in bs]}")
    return {"name": bs[0]["name"], "group": bs[0]["group"],
            "params": {k: v for k, v in bs[0]["params"].items() if k != "pass"},
            "repetitions": [r for b in bs for r in b["repetitions"]]}


def times(b):
    return [r["seconds_per_iteration"] for r in b["repetitions"] if r["seconds_per_iteration"] > 0]


def best_rep(b):
    return min((r for r in b["repetitions"] if r["seconds_per_iteration"] > 0),
               key=lambda r: r["seconds_per_iteration"])


def best(b):
    return min(times(b))


def median(b):
    return statistics.median(times(b))


def counter(b, key, default=None):
    return b["repetitions"][0]["counters"].get(key, default)


def piece(b, key):
    """Best (smallest) per-step time of one part of the split over the repetitions."""
    return min(r["counters"][key] for r in b["repetitions"])


def cpu_share(b):
    r = best_rep(b)
    return r["cpu_seconds_per_iteration"] / (b["params"].get("threads", 1) * r["seconds_per_iteration"])


def loads(b):
    ls = [r["counters"].get("load1", float("nan")) for r in b["repetitions"]]
    return min(ls), max(ls)


def spread(b):
    """(median - best) / best: how much the repetitions disagree."""
    return median(b) / best(b) - 1.0


def mlups(b, t=None):
    # MLUPS = nodes x steps / wall time / 1e6 (one iteration = one step; all nodes counted)
    return counter(b, "cells") / (best(b) if t is None else t) / 1e6


def run_bench(case):
    exe = bench_path(case.lbde)
    out = case.work / "lbde_bench.json"
    log = case.work / "lbde_bench.log"
    cmd = [str(exe), "--json", str(out)] + (["--smoke"] if case.mode == "gate" else [])
    # the users' scenes, assembled as lbde run assembles them (the run keys stay the scene's)
    for name, (scene, sets) in user_runs.scenes(str(case.lbde), case.work / "user_runs").items():
        cmd += ["--scene", f"{name}={scene}"]
        cmd += [f"--scene-set={name}={x}" for x in sets if not x.startswith("--unset=")]
    with open(log, "w") as f:
        proc = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT,
                              timeout=900 if case.mode == "gate" else 7200)
    if not out.is_file():
        raise RuntimeError(f"lbde_bench wrote no JSON (exit {proc.returncode}); log: {log}")
    return exe, cmd, proc.returncode, json.loads(out.read_text()), out


