#!/usr/bin/env python3
"""Hole Erosion Test validation (paper sections 2.4 and 3): runs and report.

Modes
  smoke    (ctest, label `validation`): the whole chain on a small box for a few LB steps: no
           NaN, the mass of the sample accounted for (remaining + removed = M0), eroded disks
           removed. A sink laid over part of the sample forces removals to happen.
  reduced  (ci/report default): the paper's geometry and dP for the three cohesions over
           REDUCED_TIME = 40 s, with the scene's damping (Cundall local damping 0.2, YADE's
           default), plus the damping study: the same three samples undamped over STUDY_TIME;
           then every cohesion that did not erode at the paper's dP (final Me/M0 < 1 %) once more
           at ONSET_FACTOR x dP over STUDY_TIME, the onset study's point (about 11 minutes).
  full     (ci/report --full): the same over FULL_TIME, the damping study over FULL_TIME / 2,
           plus the onset study: a sweep in dP (ONSET_DP) for every cohesion. A study run the
           solver stops as diverged is kept as a point of its study (e.g. dP beyond the lattice's
           low-Mach range).
Usage: case.py --lbde PATH --reports DIR --mode smoke|reduced|full --work DIR
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import run_het  # noqa: E402

REDUCED_TIME = 40.0        # s simulated per run (ci/report default)
STUDY_TIME = 20.0          # s simulated per undamped run of the damping study (ci/report default)
FULL_TIME = 80.0           # s simulated per run (ci/report --full)
STUDY_DAMPING = 0.0        # the damping study's runs: Cundall local damping off
ONSET_DP = (0.1, 0.4, 0.8)  # Pa: the dP sweep of the onset study (plus the paper's 0.2), every cohesion
ONSET_FACTOR = 2.0         # reduced mode: a cohesion that does not erode at dP is run at 2 dP
ONSET_FRACTION = 0.01      # "does not erode": final Me/M0 below 1 % (report.py, the same level)


def smoke(lbde: str, work: Path) -> int:
    """A few LB steps of the full chain on a 6 mm x 2 mm box; returns the number of failed checks."""
    l, H = 0.006, 0.002
    sample = run_het.prepare_sample(lbde, work, l, H)
    xs = sample["x_in"] + 0.25 * sample["L"]
    sets = ["output.vtk=false", "output.monitor_every=1", "output.particle_series_every=10",
            "output.fields_csv_every=10",
            # the inlet guard sink widened over the first quarter of the sample: those disks must go
            f"sinks.1.max=[{xs!r}, {H!r}]"]
    out = run_het.run_het(lbde, work, sample, 0.25, 0.2, 0.01, "smoke", extra_sets=sets)  # 20 LB steps
    return check_smoke(out, sample, xs)


def check_smoke(out: Path, sample: dict, xs: float) -> int:
    s = json.loads((out / "summary.json").read_text())
    with open(out / "timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    with open(out / "particles_final.csv") as f:
        parts = list(csv.DictReader(f))
    fails = 0

    def check(ok, what):
        nonlocal fails
        print(f"[het smoke] {'PASS' if ok else 'FAIL'}  {what}")
        fails += not ok

    check(s["status"] == "ok", f"run status ok ({s['status']})")
    finite = all(math.isfinite(float(v)) for r in rows for v in r.values())
    check(finite, "every time-series value finite")
    rho_s, t = sample["rho_s"], sample["thickness"]
    remaining = sum(rho_s * math.pi * float(p["radius"]) ** 2 * t for p in parts if int(p["motion"]) != 3)
    removed = float(rows[-1]["removed_mass"])
    check(abs(remaining + removed - sample["M0"]) <= 1e-12 * sample["M0"],
          f"mass accounted: remaining {remaining:.6e} + removed {removed:.6e} = M0 {sample['M0']:.6e} kg")
    n_removed = sum(1 for p in parts if int(p["motion"]) == 3)
    check(n_removed == int(float(rows[-1]["removed_count"])) and n_removed > 0,
          f"eroded disks removed: {n_removed} disks inactive, {rows[-1]['removed_count']} counted")
    return fails


def final_fraction(out: Path) -> float:
    """Me/M0 at the end of a HET run (the last row of timeseries.csv, M0 from het_meta.json)."""
    row = run_het.last_row(out / "timeseries.csv")
    m0 = json.loads((out / "het_meta.json").read_text())["M0"]
    return float(row["removed_mass"]) / float(m0) if row else 0.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lbde", required=True)
    ap.add_argument("--reports", required=True, type=Path)
    ap.add_argument("--mode", choices=("smoke", "reduced", "full"), default="reduced")
    ap.add_argument("--work", required=True, type=Path)
    a = ap.parse_args()
    a.work = a.work.resolve()  # scene paths resolve against the scene's folder, so pass absolute ones
    a.work.mkdir(parents=True, exist_ok=True)
    if a.mode == "smoke":
        sys.exit(1 if smoke(a.lbde, a.work) else 0)
    T = REDUCED_TIME if a.mode == "reduced" else FULL_TIME
    T_study = STUDY_TIME if a.mode == "reduced" else FULL_TIME / 2.0
    sample = run_het.prepare_sample(a.lbde, a.work, run_het.L_BOX, run_het.L_BOX / 3.0)
    jobs = run_het.default_jobs()  # concurrent runs, each single-threaded when more than one
    thr = 1 if jobs > 1 else None
    dp0 = run_het.DP_PAPER
    calls = [lambda C=C: run_het.run_het(a.lbde, a.work, sample, C, dp0, T, f"C{C:g}_dP{dp0:g}", threads=thr)
             for C in run_het.COHESIONS]
    # Damping study: the same samples with the DE damping off (every cohesion, the paper's dP).
    calls += [lambda C=C: run_het.run_het(a.lbde, a.work, sample, C, dp0, T_study, f"C{C:g}_dP{dp0:g}_undamped",
                                          extra_sets=[f"dem.local_damping={STUDY_DAMPING!r}"], threads=thr,
                                          allow_diverged=True)
              for C in run_het.COHESIONS]
    if a.mode == "full":
        calls += [lambda C=C, dp=dp: run_het.run_het(a.lbde, a.work, sample, C, dp, T, f"C{C:g}_dP{dp:g}",
                                                     threads=thr, allow_diverged=True)
                  for C in run_het.COHESIONS for dp in ONSET_DP]
    outs = run_het.parallel_runs(jobs, calls)
    runs, extra = outs[:len(run_het.COHESIONS)], outs[len(run_het.COHESIONS):]
    if a.mode == "reduced":  # the onset study's point for each cohesion that did not erode
        idle = [C for C, out in zip(run_het.COHESIONS, runs) if final_fraction(out) < ONSET_FRACTION]
        dp1 = ONSET_FACTOR * dp0
        extra += run_het.parallel_runs(jobs, [
            lambda C=C: run_het.run_het(a.lbde, a.work, sample, C, dp1, T_study, f"C{C:g}_dP{dp1:g}", threads=thr,
                                        allow_diverged=True) for C in idle])
    cmd = [sys.executable, str(HERE / "report.py"), "--runs", *map(str, runs), "--extra-runs", *map(str, extra),
           "--reports", str(a.reports), "--mode", a.mode]
    sys.exit(subprocess.run(cmd).returncode)


if __name__ == "__main__":
    main()
