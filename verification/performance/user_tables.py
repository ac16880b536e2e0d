"""The performance report's tables of the runs through lbde run (user_runs.measure) and their targets."""
from __future__ import annotations

from performance import user_runs
from performance.targets import (TARGET_USER_BUSY, TARGET_USER_HET_DEM, TARGET_USER_HET_LATTICE,
                                 TARGET_USER_HET_STEP_MS, TARGET_USER_SIDE, TARGET_USER_SPEEDUP, TARGET_USER_YADE)


def user_tables(m):
    """Tables and target rows of user_runs.measure (runs through lbde run)."""
    runs = [{"N": r["threads"], **r} for r in m["runs"]]
    side = [{"N": 1, "scene": r["scene"], "alone steps/s": r["alone steps/s"],
             "side by side steps/s": r["side by side steps/s"], "kept (slower of the two / alone)": r["kept"]}
            for r in m["side_by_side"]]
    busy = [{"N": 2, **r} for r in m["busy"]]
    variants = [
        {"name": "Runs through lbde run (best of the repetitions; parts from summary.json "
                 "step_parts_ms_per_step; periodic = the doubly periodic BGK lattice of the same size, run "
                 "in the same session)", "rows": runs, "headers": {"N": None}},
        {"name": "Two lbde run --threads 1 side by side, each against one alone", "rows": side,
         "headers": {"N": None}},
        {"name": "lbde run beside another process holding one core (a 1-thread periodic run): 2 threads "
                 "against 1 thread", "rows": busy, "headers": {"N": None}}]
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
