#!/usr/bin/env python3
"""Hole Erosion Test validation (paper sections 2.4 and 3): the campaign of runs and its report.

Runs the Snakemake workflow validation/het/workflow/Snakefile on the configuration of the mode:
  smoke    (ctest, label `validation`): config/smoke.yaml, the whole workflow (every rule, a study,
           a grid level, a dP sweep) on a 6 mm x 2 mm box for 20 LB steps, then checks each main
           run: no NaN, the mass of the sample accounted for (remaining + removed = M0), eroded
           disks removed (a sink laid over part of the sample forces removals), and the report.
  reduced  (ci/report): config/default.yaml, the ensemble (seeds x cohesions at the paper's dP).
  full     (ci/report --full): config/full.yaml, more seeds, the studies, grid convergence, the
           regime map.
An interrupted campaign resumes with the same command: finished runs are kept, a killed run continues
from its checkpoint. While it runs, a line every PROGRESS_EVERY s: runs done / total and the ETA.
Usage: case.py --lbde PATH --reports DIR --mode smoke|reduced|full --work DIR [--cores N]
               [--profile DIR] [--config KEY=VALUE ...]
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
WORKFLOW = HERE / "workflow"
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(WORKFLOW))
import campaign  # noqa: E402
import het_baseline  # noqa: E402

CONFIGS = {"smoke": "smoke.yaml", "reduced": "default.yaml", "full": "full.yaml"}
JOBS_GIVEN = True      # main(): --cores given on the command line
PROGRESS_EVERY = 60.0  # s of wall time between campaign progress lines
SNAKEMAKE = ["/usr/bin/python3", "-m", "snakemake"]


def snakemake_cmd(lbde: str, work: Path, reports: Path, mode: str, cores: int, profile=None, extra=(),
                  jobs_given: bool = True) -> list:
    cfg = WORKFLOW / "config" / CONFIGS[mode]
    cmd = SNAKEMAKE + ["-s", str(WORKFLOW / "Snakefile"), "--directory", str(work), "--configfile", str(cfg),
                       "--config", f"lbde={Path(lbde).resolve()}", f"reports={reports.resolve()}",
                       f"cores={cores}", *extra,
                       "--rerun-incomplete", "--rerun-triggers", "mtime", "params", "input", "--keep-going",
                       "--forcerun", "report",  # the report anew every time (it states the campaign's time)
                       "--quiet", "rules"]
    if profile:  # jobs at once: the profile's, unless --cores was given; absolute: Snakemake resolves
        # the profile's scripts against the profile's path, and runs them in the campaign's folder
        cmd += ["--profile", str(Path(profile).resolve())] + (["--jobs", str(cores)] if jobs_given else [])
    else:
        cmd += ["--cores", str(cores)]
    return cmd


def campaign_config(mode: str, extra=(), cores: int = 1) -> dict:
    cfg = campaign.load_config([WORKFLOW / "config" / CONFIGS[mode]])
    import yaml
    for kv in extra:  # the --config overrides, as snakemake reads them
        k, v = kv.split("=", 1)
        cfg[k] = yaml.safe_load(v)
    cfg["cores"] = cores
    return cfg


def load_campaign(mode: str, extra=(), cores: int = 1):
    return campaign.Campaign(campaign_config(mode, extra, cores))


def run_campaign(lbde: str, work: Path, reports: Path, mode: str, cores: int, profile=None, extra=()) -> int:
    """Snakemake in a subprocess; a progress line (runs done / total, ETA) every PROGRESS_EVERY s."""
    work.mkdir(parents=True, exist_ok=True)
    t0 = time.time()
    campaign.start_invocation(work, mode, cores, t0)
    camp = load_campaign(mode, extra, cores)
    cfg = camp.cfg
    cmd = snakemake_cmd(lbde, work, reports, mode, cores, profile, extra, JOBS_GIVEN)
    steps = sum(camp.planned_cost(t) for t in camp.runs)
    est = steps * float(cfg.get("ms_per_step", 4.0)) / 1000.0 / max(1, cores) / 60.0
    print(f"[het campaign] mode {mode}: {len(camp.runs)} runs on {cores} core(s), about {est:.0f} min at "
          f"{cfg.get('ms_per_step', 4.0)} ms per LB step; " + " ".join(cmd), flush=True)
    if (work / ".snakemake" / "locks").is_dir() and any((work / ".snakemake" / "locks").iterdir()):
        # a campaign killed without its clean-up (SIGKILL, a lost node) leaves its lock behind
        subprocess.run([c for c in cmd if c not in ("--quiet", "rules")] + ["--unlock"], capture_output=True)
    with subprocess.Popen(cmd) as proc:
        while True:
            try:
                proc.wait(timeout=PROGRESS_EVERY)
                break
            except subprocess.TimeoutExpired:
                print(campaign.progress(camp, work, time.time() - t0), flush=True)
    print(campaign.progress(camp, work, time.time() - t0), flush=True)
    campaign.end_invocation(work)
    print(f"[het campaign] snakemake exit {proc.returncode} after {time.time() - t0:.0f} s", flush=True)
    return proc.returncode


def smoke(lbde: str, work: Path, reports: Path, cores: int, profile=None, extra=()) -> int:
    """The smoke campaign, from scratch, and its checks; returns the number of failed checks.
    extra: only slurm_<key>=VALUE (the cluster profile's settings), which change no result."""
    import shutil
    shutil.rmtree(work, ignore_errors=True)  # a test: every rule runs every time
    rc = run_campaign(lbde, work, reports, "smoke", cores, profile, extra)
    fails = int(rc != 0)
    if rc != 0:
        print(f"[het smoke] FAIL  snakemake exit {rc}")
    camp = campaign.Campaign(campaign.load_config([WORKFLOW / "config" / CONFIGS["smoke"]]))
    for tag in camp.groups["main"]:
        spec = camp.runs[tag]
        sample_file = work / "samples" / f"s{spec['seed']}" / "sample.json"
        out = work / "runs" / tag
        if not (out / "het_meta.json").is_file() or not sample_file.is_file():
            print(f"[het smoke] FAIL  {tag}: no finished run")
            fails += 1
            continue
        fails += check_smoke(out, json.loads(sample_file.read_text()), tag)
    res = reports / "validation" / "het" / "result.json"
    ok = res.is_file() and len(json.loads(res.read_text()).get("findings", [])) == 8
    print(f"[het smoke] {'PASS' if ok else 'FAIL'}  ensemble report written with eight findings ({res})")
    return fails + (not ok)


def check_smoke(out: Path, sample: dict, tag: str = "") -> int:
    s = json.loads((out / "summary.json").read_text())
    with open(out / "timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    with open(out / "particles_final.csv") as f:
        parts = list(csv.DictReader(f))
    fails = 0

    def check(ok, what):
        nonlocal fails
        print(f"[het smoke] {'PASS' if ok else 'FAIL'}  {tag}: {what}")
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


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lbde", required=True)
    ap.add_argument("--reports", required=True, type=Path)
    ap.add_argument("--mode", choices=tuple(CONFIGS), default="reduced")
    ap.add_argument("--work", required=True, type=Path)
    ap.add_argument("--cores", type=int, help="concurrent runs (each one `lbde run --threads 1`); default "
                    "$LBDE_HET_CORES or the machine's cores; with --profile: jobs at once (default: the profile's)")
    ap.add_argument("--profile", type=Path, help="a Snakemake profile (e.g. workflow/profiles/slurm)")
    ap.add_argument("--config", nargs="*", default=[], help="further KEY=VALUE for snakemake --config")
    ap.add_argument("--update-baseline", action="store_true",
                    help="write the mode's regression baseline (het_baseline.py) from this campaign, then compare")
    a = ap.parse_args()
    a.work = a.work.resolve()  # scene paths resolve against the scene's folder, so pass absolute ones
    a.reports = a.reports.resolve()
    global JOBS_GIVEN
    JOBS_GIVEN = a.cores is not None
    if a.cores is None:
        a.cores = int(os.environ.get("LBDE_HET_CORES", os.cpu_count() or 1))
    update = a.update_baseline or os.environ.get("LBDE_UPDATE_BASELINES") == "1"
    extra = [*a.config] if a.config else []
    changing = [kv for kv in extra if not kv.startswith("slurm_")]  # slurm_<key>: where, not what, runs
    if a.mode == "smoke":
        if changing:
            sys.exit(f"case.py: --config {changing[0]}: the smoke mode takes only slurm_<key>=VALUE entries")
        fails = smoke(a.lbde, a.work, a.reports, a.cores, a.profile, extra)
    else:
        fails = run_campaign(a.lbde, a.work, a.reports, a.mode, a.cores, a.profile, extra)
    # the deterministic quantities per seed against the committed baseline (not with --config overrides)
    if not changing:
        fails += het_baseline.check(a.work, load_campaign(a.mode, extra, a.cores), a.mode, a.reports, update)
    sys.exit(1 if fails else 0)


if __name__ == "__main__":
    main()
