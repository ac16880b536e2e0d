"""The cost of the Mach bound: the HET scene (validation/het/scene.toml: TRT, run.max_mach = 0.1) against the
same scene at today's fixed step (BGK, lambda = 1.1, no bound), two `lbde run --threads 1` side by side over
the same simulated time, the sample of user_runs.het_scene (seed 2011, C/d = 1.01 N/m, dP = 0.2 Pa).

Measured (never judged): each run's core-seconds of stepping (summary.json step_time_s, one thread), LB and
DE steps, the largest u/C of its time series and the smallest n of its adaptive step; the ratio of the
bounded run's core-seconds to the fixed step's (issue 27's goal: at most 2).
"""
from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np

from performance import user_runs

SIM_TIME = {"gate": 0.2, "full": 20.0}  # s simulated: full reaches the widening hole (u/C past 0.1 at the fixed step)
FIXED = ["collision.model=\"bgk\"", "--unset=collision.magic", "--unset=run.max_mach"]  # today's fixed step


def command(lbde, scene, sets, out, sim_time):
    cmd = [str(lbde), "run", str(scene), "--out", str(out), "--threads", "1", "--quiet"]
    for s in sets:
        cmd += ["--unset", s[len("--unset="):]] if s.startswith("--unset=") else ["--set", s]
    return cmd + ["--set", f"run.time={sim_time!r}"]


def measure(lbde: str, work: Path, mode: str) -> list:
    """Rows {run, core-seconds, ...} of the bounded and the fixed-step run, started together."""
    work.mkdir(parents=True, exist_ok=True)
    scene, sets = user_runs.het_scene(lbde, work)
    sets = sets + user_runs.QUIET_OUTPUT + ["output.monitor_every=20"]
    variants = {"max_mach = 0.1 (TRT, the HET scene)": sets, "fixed step (BGK, lambda = 1.1)": sets + FIXED}
    outs = {name: work / f"mach_cost_{k}" for k, name in enumerate(variants)}
    procs = {name: subprocess.Popen(command(lbde, scene, s, outs[name], SIM_TIME[mode]), stdout=subprocess.PIPE,
                                    stderr=subprocess.PIPE, text=True) for name, s in variants.items()}
    rows = []
    for name, p in procs.items():
        s = user_runs.finish(p, outs[name])
        ts = np.genfromtxt(outs[name] / "timeseries.csv", delimiter=",", names=True)
        ad = s.get("adaptive_step") or {}
        rows.append({"run": name, "simulated s": s["time"], "LB steps": s["steps"], "DE steps": s["dem_steps"],
                     "core-seconds": s["step_time_s"], "wall s": s["wall_time_s"],
                     "max u/C": float(np.max(ts["max_mach"])), "n min": ad.get("n_min", s["coupling"]["substeps"]),
                     "removed kg": float(ts["removed_mass"][-1]) if "removed_mass" in ts.dtype.names else 0.0})
    rows[0]["core-seconds / fixed"] = rows[0]["core-seconds"] / rows[1]["core-seconds"]
    return rows


if __name__ == "__main__":  # by hand: python3 -m performance.mach_cost LBDE WORK [gate|full]
    import sys
    print(json.dumps(measure(sys.argv[1], Path(sys.argv[2]), sys.argv[3] if len(sys.argv) > 3 else "full"), indent=1))
