#!/usr/bin/env python3
"""Hole Erosion Test driver: packing -> drilling -> relaxation -> bonded HET runs, one per cohesion.

Steps (each an `lbde run`; the scene file validation/het/scene.toml holds every physical choice):
  1. pack.py: the dense polydisperse sample of length L = 2l/3 and height H (seeded);
  2. drilling: the sample is placed between the chambers (x from l/6 to 5l/6) and every disk whose
     centre lies in the hole band |y - H/2| < d_h/2 is removed (d_h = 0.2 l/3, paper Fig. 3);
     The packing is stress-free (pack.py unloads it), so drilling sets nothing in motion;
  3. the HET itself for each cohesion C/d: bonds between all disks in contact (and the walls) at
     the start, Zou-He pressure drop dP, eroded grains removed at the outlet.
Writes het_meta.json beside each run's outputs, for the analysis.
"""
from __future__ import annotations

import argparse
import concurrent.futures
import csv
import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import pack  # noqa: E402

L_BOX = 0.03                   # m, l (paper Fig. 3)
D_MEAN = 5.06e-4               # m (paper Fig. 3)
COHESIONS = (0.25, 1.01, 2.53)  # C/d = Cs/d = -Cn/d, N/m (paper 2.4)
DP_PAPER = 0.2                 # Pa (paper section 3)
SEED = 2011


def lbde_run(lbde, scene, out, sets=(), unsets=(), threads=None, progress=None, allow_diverged=False):
    """One `lbde run`; returns its wall time. progress = (label, T simulated, M0): while it runs,
    a line every PROGRESS_EVERY s from its timeseries.csv (simulated time, eroded fraction, LB
    steps per second, ETA). allow_diverged: a run the solver stopped as diverged (exit 3, status
    "diverged" in summary.json) is kept as a result (a point of a study), not an error."""
    cmd = [lbde, "run", str(scene), "--out", str(out), "--quiet"]
    if threads:
        cmd += ["--threads", str(threads)]
    for s in sets:
        cmd += ["--set", s]
    for u in unsets:
        cmd += ["--unset", u]
    t0 = time.time()
    with subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) as proc:
        if progress:
            while True:
                try:
                    proc.wait(timeout=PROGRESS_EVERY)
                    break
                except subprocess.TimeoutExpired:
                    print_progress(Path(out), progress, time.time() - t0)
        stdout, stderr = proc.communicate()
    if proc.returncode != 0 and not (allow_diverged and proc.returncode == 3 and run_status(Path(out)) == "diverged"):
        sys.exit(f"run_het.py: lbde failed ({proc.returncode}) on {out}: {stderr.strip()}")
    if proc.returncode != 0:
        print(f"[het {Path(out).name}] diverged (kept as a study point): {stderr.strip().splitlines()[-1][:300]}",
              flush=True)
    return time.time() - t0


def steps_made(summary: dict) -> float | None:
    """LB steps an `lbde run` made, from its summary.json: the count, or the step a diverged run
    stopped at (failure.step; a diverged run writes no count); None when neither is there."""
    if summary.get("steps"):
        return float(summary["steps"])
    failure = summary.get("failure")
    step = failure.get("step") if isinstance(failure, dict) else None
    return float(step) if step else None


def run_status(out: Path) -> str | None:
    """status of a finished run's summary.json (None without one)."""
    try:
        return json.loads((out / "summary.json").read_text()).get("status")
    except (OSError, ValueError):
        return None


PROGRESS_EVERY = 30.0  # s of wall time between progress lines


def last_row(path: Path) -> dict | None:
    """The last complete row of a growing CSV (None before the first data row)."""
    try:
        with open(path, "rb") as f:
            header = f.readline().decode().strip().split(",")
            f.seek(0, 2)
            size = f.tell()
            f.seek(max(0, size - 4096))
            lines = f.read().decode(errors="replace").split("\n")
    except OSError:
        return None
    complete = [ln for ln in lines[:-1] if ln and not ln.startswith("step")]
    if not complete:
        return None
    vals = complete[-1].split(",")
    return dict(zip(header, vals)) if len(vals) == len(header) else None


def print_progress(out: Path, progress, wall: float) -> None:
    label, T, M0 = progress
    row = last_row(out / "timeseries.csv")
    if row is None:
        print(f"[het {label}] starting ({wall:.0f} s)", flush=True)
        return
    t, step, me = float(row["time"]), int(float(row["step"])), float(row["removed_mass"])
    rate = step / wall
    eta = (T - t) / t * wall if t > 0 else float("nan")
    print(f"[het {label}] t = {t:.2f} / {T:g} s  Me/M0 = {me / M0:.3f}  {rate:.0f} LB steps/s  "
          f"ETA {eta:.0f} s", flush=True)


def parallel_runs(jobs: int, calls: list) -> list:
    """Runs the calls (functions of no argument) `jobs` at a time; results in the calls' order."""
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        return list(pool.map(lambda c: c(), calls))


def default_jobs() -> int:
    """Concurrent HET runs: $LBDE_HET_JOBS, else one per core (each run single-threaded)."""
    return int(os.environ.get("LBDE_HET_JOBS", os.cpu_count() or 1))


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in ("x", "y", "radius")}


def write_particles(path, x, y, r):
    pack.write_particles(path, x, y, r)


def prepare_sample(lbde, work: Path, l: float, H: float, seed: int = SEED) -> dict:
    """Steps 1-2: returns the drilled sample and its description (box of length l, height H)."""
    L = 2.0 * l / 3.0                           # sample length: i = 3 dP / (rho0 g 2l) implies L = 2l/3
    x_in = l / 6.0
    d_h = 0.2 * l / 3.0                         # paper Fig. 3
    info = pack.make_packing(lbde, L, H, D_MEAN / 2.0, seed, work / "pack")
    p = read_csv(work / "pack" / "packing.csv")
    keep = np.abs(p["y"] - H / 2.0) >= d_h / 2.0
    x, y, r = p["x"][keep] + x_in, p["y"][keep], p["radius"][keep]
    write_particles(work / "particles.csv", x, y, r)
    m = pack.DENSITY * math.pi * r ** 2 * 1.0   # disk convention, unit thickness (scene.toml)
    return {"l": l, "L": L, "x_in": x_in, "x_out": x_in + L, "H": H, "d_h": d_h, "packing": info,
            "n_drilled": int(len(x)), "n_removed_by_drilling": int(np.count_nonzero(~keep)), "M0": float(m.sum()),
            "rho_s": pack.DENSITY, "thickness": 1.0, "r_max": float(r.max())}


def geometry_sets(sample: dict) -> list:
    """--set overrides that fit scene.toml's box, walls and sinks to the sample's l and H."""
    l, H, rm = sample["l"], sample["H"], sample["r_max"]
    return [f"domain.lx={l!r}", f"domain.ly={H!r}", f"walls.1.point=[0.0, {H!r}]",
            f"sinks.0.min=[{l - 1.05 * rm!r}, 0.0]", f"sinks.0.max=[{l!r}, {H!r}]",  # outlet, as the original
            "sinks.1.min=[0.0, 0.0]", f"sinks.1.max=[{1.05 * rm!r}, {H!r}]",
            # the pressure across the sample's two faces, for the measured dP_s of tau = R dP_s / L (eq. 10)
            f"output.pressure_columns=[{sample['x_in']!r}, {sample['x_out']!r}]"]


def run_het(lbde, work: Path, sample: dict, C: float, dP: float, T: float, tag: str, extra_sets=(), threads=None,
            allow_diverged=False):
    out = work / tag
    l = sample["l"]
    sets = [f"dem.particles_csv={work / 'particles.csv'}", f"dem.cn_over_d={-C!r}", f"dem.cs_over_d={C!r}",
            f"boundary.left.pressure={dP!r}", f"fluid.pressure={dP!r}",
            f"fluid.pressure_gradient=[{-dP / l!r}, 0.0]", f"run.time={T!r}", *geometry_sets(sample), *extra_sets]
    wall = lbde_run(lbde, HERE / "scene.toml", out, sets, threads=threads, progress=(tag, T, sample["M0"]),
                    allow_diverged=allow_diverged)
    meta = dict(sample)
    meta.update({"cohesion_over_d": C, "dP": dP, "T": T, "wall_time_s": wall, "tag": tag})
    s = json.loads((out / "summary.json").read_text())
    meta["radius_factor"] = s["scene"]["coupling"]["radius_factor"]
    meta["h"] = s["scene"]["domain"]["h"]
    meta["local_damping"] = s["scene"]["dem"].get("local_damping", 0.0)
    (out / "het_meta.json").write_text(json.dumps(meta, indent=2))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lbde", required=True)
    ap.add_argument("--work", required=True, type=Path)
    ap.add_argument("--time", type=float, default=10.0, help="simulated time per run, s")
    ap.add_argument("--dp", type=float, default=DP_PAPER)
    ap.add_argument("--cohesions", type=float, nargs="*", default=list(COHESIONS))
    ap.add_argument("--H", type=float, default=L_BOX / 3.0)
    ap.add_argument("--set", action="append", default=[], help="extra --set for the HET runs")
    a = ap.parse_args()
    a.work = a.work.resolve()  # scene paths resolve against the scene's folder, so pass absolute ones
    a.work.mkdir(parents=True, exist_ok=True)
    sample = prepare_sample(a.lbde, a.work, L_BOX, a.H)
    print(json.dumps({k: v for k, v in sample.items() if k != "packing"}, indent=1))
    jobs = default_jobs()
    outs = parallel_runs(jobs, [lambda C=C: run_het(a.lbde, a.work, sample, C, a.dp, a.time, f"C{C:g}_dP{a.dp:g}",
                                                    a.set, threads=1 if jobs > 1 else None) for C in a.cohesions])
    for out in outs:
        print("done", out)


if __name__ == "__main__":
    main()
