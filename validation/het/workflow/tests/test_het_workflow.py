"""The HET campaign's workflow with the solver (ctest validation.het.workflow; LBDE = the lbde binary):
the cluster code path through the shipped Slurm profile with a local stand-in for Slurm (the paths a
one-node cluster cannot produce: an accounting database; test_real_slurm.py runs a real Slurm), and
the resume of a killed run from its checkpoint."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

WF = Path(__file__).resolve().parents[1]
HET = WF.parent
LBDE = os.environ.get("LBDE")
PY = "/usr/bin/python3"
pytestmark = pytest.mark.skipif(not LBDE, reason="LBDE (the lbde binary) not set")
sys.path.insert(0, str(WF))


def fake_slurm_env(tmp_path) -> dict:
    """The environment in which the profile's scripts call the stand-in (fake_slurm.py)."""
    env = {"FAKE_SLURM_DIR": str(tmp_path / "slurm")}
    for sub in ("sbatch", "sacct", "scontrol", "scancel"):
        p = tmp_path / "bin" / sub
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(f"#!/usr/bin/env bash\nexec {PY} {WF / 'tests' / 'fake_slurm.py'} {sub} \"$@\"\n")
        p.chmod(0o755)
        env[f"HET_{sub.upper()}"] = str(p)
    return env


def test_cluster_path_through_the_slurm_profile(tmp_path):
    """snakemake --profile profiles/slurm on a two-run smoke campaign (one of them in the first tier,
    rule run_first): every job through `sbatch`, each job's state from the accounting database."""
    env = dict(os.environ, MPLBACKEND="Agg", CI="true", **fake_slurm_env(tmp_path))  # CI: 1 s polls
    over = ["seeds=[2011]", "cohesions=[0.25, 2.53]", "studies=null", "grid=null", "regime=null"]
    cmd = [PY, "-m", "snakemake", "-s", str(WF / "Snakefile"), "--directory", str(tmp_path / "w"),
           "--configfile", str(WF / "config" / "smoke.yaml"), "--config", f"lbde={LBDE}",
           f"reports={tmp_path / 'rep'}", *over, "--profile", str(WF / "profiles" / "slurm"), "--jobs", "1"]
    r = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    sub = (tmp_path / "slurm" / "submitted.log").read_text().splitlines()
    # sample, two runs (the higher cohesion's through run_first), two analyses, report: each one
    # sbatch job with a time limit and one CPU
    assert len(sub) == 6, sub
    assert all("--time=" in ln and "--cpus-per-task=1" in ln for ln in sub)
    assert sum("--job-name=het-run_first-s2011_C2.53" in ln for ln in sub) == 1, sub
    assert sum("--job-name=het-run-s2011_C0.25" in ln for ln in sub) == 1, sub
    assert all(f"--output={tmp_path / 'w' / 'logs' / 'slurm'}/het-" in ln for ln in sub), sub
    status = (tmp_path / "w" / "logs" / "slurm" / "status.log").read_text().splitlines()
    assert len(status) == 6 and all(": success (sacct)" in ln for ln in status), status
    res = json.loads((tmp_path / "rep" / "validation" / "het" / "result.json").read_text())
    assert len(res["findings"]) == 8  # analysis/verdicts.py KEYS
    assert json.loads((tmp_path / "w" / "runs" / "s2011_C0.25_dP0.2_T0.01_base" / "het_meta.json")
                      .read_text())["status"] == "ok"


def test_killed_run_resumes_from_its_checkpoint(tmp_path):
    import campaign
    work = tmp_path / "w"
    campaign.job_sample(LBDE, 2011, work / "sample", 0.006, 0.002)
    spec = {"tag": "t", "seed": 2011, "C": 0.25, "dP": 0.2, "T": 3.0, "variant": "base", "sets": [],
            "fields": False,
            "extra_sets": ["output.checkpoint_every=100", "output.particle_series_every=50"]}
    ref = tmp_path / "ref"
    assert campaign.job_run(LBDE, spec, work / "sample" / "sample.json", ref) == 0
    out = tmp_path / "killed"
    cmd = [PY, str(WF / "campaign.py"), "run", "--lbde", LBDE, "--spec", json.dumps(spec),
           "--sample", str(work / "sample" / "sample.json"), "--out", str(out)]
    p = subprocess.Popen(cmd, start_new_session=True, stdout=subprocess.PIPE, text=True)
    t0 = time.time()
    while not (out / "checkpoint.bin").is_file() and time.time() - t0 < 60:
        time.sleep(0.005)
    os.killpg(p.pid, signal.SIGKILL)  # the job and its lbde, as a cluster's time limit would
    p.wait()
    assert not (out / "het_meta.json").is_file(), "the run finished before it could be killed: lengthen it"
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert "resuming" in r.stdout
    meta = json.loads((out / "het_meta.json").read_text())
    assert meta["resumed"] is True
    assert json.loads((out / "summary.json").read_text()).get("resumed_from_step", 0) > 0
    for f in ("timeseries.csv", "particles_series.csv", "bond_breaks.csv", "removed.csv"):
        if (ref / f).is_file():
            assert (out / f).read_bytes() == (ref / f).read_bytes(), f
