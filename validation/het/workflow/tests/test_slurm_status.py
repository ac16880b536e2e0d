"""The Slurm profile's job states and submissions against the stand-in (fake_slurm.py), for the
sources a one-node test cluster cannot show (test_real_slurm.py runs a real Slurm): an accounting
database, a controller that cannot be reached, a job no source knows, a job past its time limit,
and the adoption of a job still running when the campaign is restarted."""
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

WF = Path(__file__).resolve().parents[1]
PROFILE = WF / "profiles" / "slurm"
PY = "/usr/bin/python3"
sys.path.insert(0, str(PROFILE))
sys.path.insert(0, str(Path(__file__).resolve().parent))
import slurm_common as sc  # noqa: E402
import slurm_status  # noqa: E402
from test_het_workflow import fake_slurm_env  # noqa: E402


@pytest.fixture
def cluster(tmp_path, monkeypatch):
    """The stand-in's environment; the campaign's folder (where Snakemake runs the scripts) is tmp_path/w."""
    for k, v in fake_slurm_env(tmp_path).items():
        monkeypatch.setenv(k, v)
    work = tmp_path / "w"
    work.mkdir()
    monkeypatch.chdir(work)
    return tmp_path


def jobscript(path: Path, body: str, rule="run", tag="t1", runtime=10) -> Path:
    props = {"type": "single", "rule": rule, "wildcards": {"tag": tag}, "input": ["in"], "output": [f"runs/{tag}/x"],
             "params": {}, "threads": 1, "resources": {"mem_mb": 100, "runtime": runtime}, "jobid": 7}
    path.write_text(f"#!/bin/sh\n# properties = {json.dumps(props)}\n{body}\n")
    return path


def submit(script: Path) -> subprocess.CompletedProcess:
    return subprocess.run([PY, str(PROFILE / "slurm_submit.py"), str(script)], capture_output=True, text=True,
                          timeout=60)


def wait_ended(cluster, jid, timeout=30):
    import fake_slurm
    t0 = time.time()
    while fake_slurm.state(jid) == "RUNNING":
        assert time.time() - t0 < timeout, f"job {jid} did not end"
        time.sleep(0.05)


def settings():
    return sc.load_settings()


def status_log(cluster):
    return (cluster / "w" / "logs" / "slurm" / "status.log").read_text().splitlines()


def test_states_from_each_source(cluster, monkeypatch):
    ok = submit(jobscript(cluster / "ok.sh", "exit 0", tag="ok"))
    bad = submit(jobscript(cluster / "bad.sh", "exit 3", tag="bad"))
    assert ok.returncode == 0 and bad.returncode == 0, ok.stderr + bad.stderr
    j_ok, j_bad = ok.stdout.strip(), bad.stdout.strip()
    wait_ended(cluster, j_ok)
    wait_ended(cluster, j_bad)
    s = settings()
    # 1. accounting
    assert slurm_status.state(j_ok, s) == "success"
    assert slurm_status.state(j_bad, s) == "failed"
    # 2. no accounting: the controller
    monkeypatch.setenv("FAKE_SLURM_ACCOUNTING_OFF", "1")
    assert slurm_status.state(j_ok, s) == "success"
    assert slurm_status.state(j_bad, s) == "failed"
    # 3. forgotten by the controller (MinJobAge), or the controller down: the job's exit record
    for mode in ("FAKE_SLURM_FORGET", "FAKE_SLURM_DOWN"):
        monkeypatch.setenv(mode, "1")
        assert slurm_status.state(j_ok, s) == "success"
        assert slurm_status.state(j_bad, s) == "failed"
        monkeypatch.delenv(mode)
    sources = [ln.split(": ", 1)[1] for ln in status_log(cluster)]
    expected = ["success (sacct)", "failed (sacct): Slurm state FAILED", "success (scontrol)",
                "failed (scontrol): Slurm state FAILED", "success (exit record)",
                "failed (exit record): the job script exited 3"] + \
               ["success (exit record)", "failed (exit record): the job script exited 3"]
    assert len(sources) == len(expected) and all(a.startswith(e) for a, e in zip(sources, expected)), sources
    # the record lies next to Slurm's log of the job
    rec = sc.read_record(s, j_ok)
    assert Path(rec["out"]).is_file() and Path(rec["exit"]).read_text().strip() == "0"
    assert Path(rec["exit"]).parent == Path(rec["out"]).parent


def test_a_job_no_source_knows_fails_after_the_grace_period(cluster, monkeypatch, capfd):
    """A job killed with its job script (no exit record), forgotten by the controller, no accounting."""
    r = submit(jobscript(cluster / "lost.sh", "sleep 30", tag="lost"))
    jid = r.stdout.strip()
    s = settings()
    rec = sc.read_record(s, jid)
    t0 = time.time()
    while not Path(rec["start"]).is_file():
        assert time.time() - t0 < 30
        time.sleep(0.05)
    pid = int((cluster / "slurm" / f"{jid}.pid").read_text())
    os.killpg(pid, 9)  # the whole job at once: no exit record
    wait_ended(cluster, jid)
    assert not Path(rec["exit"]).is_file()
    monkeypatch.setenv("FAKE_SLURM_ACCOUNTING_OFF", "1")
    monkeypatch.setenv("FAKE_SLURM_FORGET", "1")
    now = time.time()
    assert slurm_status.state(jid, s, now) == "running"
    assert slurm_status.state(jid, s, now + s["status_grace_s"] - 1) == "running"
    assert slurm_status.state(jid, s, now + s["status_grace_s"] + 1) == "failed"
    err = capfd.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"job {jid}" in err[0] and "no source has known the job" in err[0] and \
        "Invalid job id" not in err[0] and "forgotten" in err[0], err


def test_running_past_the_time_limit_is_failed_and_cancelled(cluster, monkeypatch, capfd):
    r = submit(jobscript(cluster / "hang.sh", "sleep 60", tag="hang", runtime=1))
    jid = r.stdout.strip()
    s = settings()
    limit = sc.read_record(s, jid)["time_limit_s"]
    assert limit == 60.0 * s["min_time"]  # runtime 1 min, raised to min_time
    monkeypatch.setenv("FAKE_SLURM_ACCOUNTING_OFF", "1")
    assert slurm_status.state(jid, s) == "running"
    later = time.time() + limit + s["status_grace_s"] + 5
    assert slurm_status.state(jid, s, later) == "failed"
    assert (cluster / "slurm" / f"{jid}.cancelled").is_file()
    wait_ended(cluster, jid)
    assert "past its time limit" in capfd.readouterr().err


def test_restarted_campaign_adopts_a_running_job(cluster):
    script = jobscript(cluster / "long.sh", "sleep 60", tag="long")
    first = submit(script)
    again = submit(script)  # the same job of the workflow, submitted by a restarted campaign
    assert first.returncode == 0 and again.returncode == 0, first.stderr + again.stderr
    assert again.stdout.strip() == first.stdout.strip()
    assert "adopting job" in again.stderr
    assert len((cluster / "slurm" / "submitted.log").read_text().splitlines()) == 1
    other = submit(jobscript(cluster / "other.sh", "exit 0", tag="other"))  # another job: submitted
    assert other.stdout.strip() != first.stdout.strip()
    subprocess.run([os.environ["HET_SCANCEL"], first.stdout.strip()], check=True)
    wait_ended(cluster, first.stdout.strip())
    third = submit(script)  # ended: submitted anew
    assert third.stdout.strip() not in (first.stdout.strip(), other.stdout.strip())


def test_settings_and_overrides(cluster, tmp_path):
    r = submit(jobscript(cluster / "o.sh", "exit 0", tag="o"))
    line = (cluster / "slurm" / "submitted.log").read_text().splitlines()[-1]
    assert "--partition" not in line and "--account" not in line and "--mem=100" in line and "--time=10" in line
    assert "--job-name=het-run-o" in line, line
    props = {"type": "single", "rule": "run", "wildcards": {"tag": "p"}, "input": [], "output": ["p"], "params": {},
             "threads": 1, "resources": {"mem_mb": 1000, "runtime": 10, "slurm_partition": "short",
                                         "slurm_account": "proj7", "slurm_mem_factor": "1.5",
                                         "slurm_time_factor": "2", "slurm_job_name": "x{rule}"}}
    (cluster / "p.sh").write_text(f"#!/bin/sh\n# properties = {json.dumps(props)}\nexit 0\n")
    assert submit(cluster / "p.sh").returncode == 0
    line = (cluster / "slurm" / "submitted.log").read_text().splitlines()[-1]
    for o in ("--partition=short", "--account=proj7", "--mem=1500", "--time=20", "--job-name=xrun"):
        assert o in line.split(), (o, line)
    props["resources"]["slurm_mem_factor"] = "0"  # the partition's default memory
    (cluster / "p.sh").write_text(f"#!/bin/sh\n# properties = {json.dumps(props)}\nexit 0\n")
    assert submit(cluster / "p.sh").returncode == 0
    line = (cluster / "slurm" / "submitted.log").read_text().splitlines()[-1]
    assert "--mem" not in line, line
    wait_ended(cluster, r.stdout.strip())
    bad = tmp_path / "bad.yaml"
    bad.write_text("partition: x\nmem_factr: 2\n")
    with pytest.raises(sc.SettingsError, match="mem_factr: unknown"):
        sc.load_settings(bad)
    bad.write_text("time_factor: fast\n")
    with pytest.raises(sc.SettingsError, match="time_factor: 'fast' is not a number"):
        sc.load_settings(bad)
