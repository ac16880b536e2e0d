"""The HET campaign on a real Slurm (ctest validation.het.slurm; LBDE = the lbde binary): a one-node
cluster from Debian's packages in a temporary folder (slurm_cluster.py: munged, slurmctld, slurmd,
no accounting storage), started and stopped by the test. Skipped, with the reason, without root or
the packages.

1. The README's command (section "Running the HET campaign on a Slurm cluster"), as written: from
   the repository root, the profile by its relative path, the smoke campaign. It completes, passes
   case.py's checks and equals a local run of the same campaign (the HET baseline's deterministic
   quantities: samples, bonds, DE steps; and every run's series byte for byte).
2. Faults, in one campaign of two longer runs: Ctrl-C (the campaign cancels its jobs; started
   again, it continues); a run cancelled with scancel mid-run (reported failed, resubmitted,
   continues from its checkpoint); slurmd restarted under running jobs; Snakemake killed (SIGKILL,
   with case.py) and the same command run again (it adopts the jobs still running and continues).
   The finished campaign equals an uninterrupted local one. Then, once the controller has forgotten
   them, the status of two ended jobs from their exit records."""
import json
import os
import re
import shlex
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
WF = HERE.parent
HET = WF.parent
ROOT = HET.parent.parent
PY = "/usr/bin/python3"
LBDE = os.environ.get("LBDE")
PROFILE = "validation/het/workflow/profiles/slurm"   # as the README writes it: relative to the root
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HET))
sys.path.insert(0, str(WF))
import slurm_cluster  # noqa: E402

WHY_NOT = slurm_cluster.missing() or (None if LBDE else "LBDE (the lbde binary) not set")
pytestmark = pytest.mark.skipif(WHY_NOT is not None, reason=f"no real Slurm: {WHY_NOT}")

# Files of a run that the code determines exactly (bitwise for any thread count, and after a resume)
RUN_FILES = ("timeseries.csv", "particles_series.csv", "bond_breaks.csv", "removed.csv", "particles_final.csv")
# The fault campaign: the smoke box, one seed at two cohesions, runs long enough (about 10-20 s each
# on the 2-core CI machine) to be cancelled, to outlive a slurmd restart and a Snakemake kill.
FAULT_CONFIG = ["geometry={l: 0.006, H: 0.002}", "seeds=[2011]", "cohesions=[0.25, 2.53]", "T=100.0",
                "fields_seeds=0", "checkpoint_minutes=0", "ms_per_step=0.5",
                'extra_sets=["output.monitor_every=50", "output.particle_series_every=1000", '
                '"run.stop_when_empty=false", "output.checkpoint_every=4000"]']
TIMEOUT = 900


@pytest.fixture(scope="module")
def cluster():
    with slurm_cluster.SlurmCluster() as c:
        yield c


def env_of(cluster) -> dict:
    return cluster.env(dict(os.environ, MPLBACKEND="Agg", OMP_NUM_THREADS="1", CI="true"))  # CI: 1 s polls


def readme_command() -> list:
    """The README's smoke command on a Slurm cluster, as a list of arguments."""
    text = (ROOT / "README.md").read_text()
    head = "## Running the HET campaign on a Slurm cluster"
    assert head in text, f"README.md has no section {head!r}"
    section = text[text.index(head):]
    section = section[:section.find("\n## ", len(head))]
    blocks = [b for b in re.findall(r"```\n(.*?)```", section, re.S) if "--mode smoke" in b]
    assert len(blocks) == 1, blocks
    return shlex.split(blocks[0].replace("\\\n", " "))


def set_arg(argv: list, key: str, value) -> list:
    i = argv.index(key)
    return argv[:i + 1] + [str(value)] + argv[i + 2:]


def run_local(argv: list, cwd=ROOT) -> None:
    r = subprocess.run(argv, cwd=cwd, capture_output=True, text=True, timeout=TIMEOUT,
                       env=dict(os.environ, MPLBACKEND="Agg", OMP_NUM_THREADS="1"))
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]


def deterministic(work: Path, camp) -> dict:
    """The HET baseline's quantities (het_baseline.figures) and every run's exact files."""
    import het_baseline
    out = {f["name"]: f["value"] for f in het_baseline.figures(work, camp)}
    for tag in camp.runs:
        for f in RUN_FILES:
            p = work / "runs" / tag / f
            out[f"{tag}/{f}"] = p.read_bytes() if p.is_file() else None
    for s in sorted({camp.runs[t]["seed"] for t in camp.runs}):
        out[f"sample {s}"] = (work / "samples" / f"s{s}" / "particles.csv").read_bytes()
    return out


def assert_same(a: dict, b: dict, what: str) -> int:
    assert a.keys() == b.keys(), (what, sorted(set(a) ^ set(b)))
    differ = [k for k in a if a[k] != b[k]]
    assert not differ, f"{what}: differ from the local run: {differ[:10]}"
    assert all(v is not None for k, v in a.items() if k.endswith(RUN_FILES[0])), what
    return len(a)


def status_lines(work: Path) -> list:
    f = work / "logs" / "slurm" / "status.log"
    return f.read_text().splitlines() if f.is_file() else []


def test_readme_smoke_campaign_on_slurm(cluster, tmp_path):
    import case
    argv = readme_command()
    assert argv[argv.index("--profile") + 1] == PROFILE, argv
    assert argv[argv.index("--mode") + 1] == "smoke", argv
    argv = set_arg(set_arg(set_arg(argv, "--work", tmp_path / "slurm"), "--reports", tmp_path / "slurm-reports"),
                   "--lbde", LBDE)
    t0 = time.time()
    r = subprocess.run(argv, cwd=ROOT, env=env_of(cluster), capture_output=True, text=True, timeout=TIMEOUT)
    t_slurm = time.time() - t0
    assert r.returncode == 0, r.stdout[-4000:] + r.stderr[-4000:] + cluster.logs()
    assert "baseline pass" in r.stdout, r.stdout[-2000:]
    # every job went through Slurm and ended success; which source said so (scontrol, or the job's
    # exit record once the controller had forgotten it: MinJobAge 10 s)
    camp = case.load_campaign("smoke")
    n_jobs = len({s["seed"] for s in camp.runs.values()}) + 2 * len(camp.runs) + 1
    ended = status_lines(tmp_path / "slurm")
    assert len(ended) == n_jobs and all(re.search(r": success \((scontrol|exit record)\)$", ln) for ln in ended), ended
    outs = list((tmp_path / "slurm" / "logs" / "slurm").glob("het-*.out"))
    assert len(outs) == n_jobs, outs
    # the same campaign locally
    t0 = time.time()
    run_local([PY, str(HET / "case.py"), "--lbde", LBDE, "--reports", str(tmp_path / "local-reports"),
               "--mode", "smoke", "--work", str(tmp_path / "local"), "--cores", "2"])
    t_local = time.time() - t0
    n = assert_same(deterministic(tmp_path / "slurm", camp), deterministic(tmp_path / "local", camp), "smoke on Slurm")
    by = {src: sum(f"({src})" in ln for ln in ended) for src in ("scontrol", "exit record")}
    print(f"[real slurm] smoke campaign: {n_jobs} jobs on Slurm in {t_slurm:.0f} s (local {t_local:.0f} s), "
          f"{n} deterministic quantities and files equal; states from {by}")


def _job(cluster, pattern: str, states=("RUNNING",)):
    return next((j for j in cluster.jobs() if re.fullmatch(pattern, j["name"]) and j["state"] in states), None)


def _started(work: Path, jobid: str):
    """When the job's script started (its start record, slurm_common.py), or None."""
    try:
        rec = json.loads((work / "logs" / "slurm" / "jobs" / f"{jobid}.json").read_text())
        return float(Path(rec["start"]).read_text().split()[0])
    except (OSError, ValueError, KeyError, IndexError):
        return None


def _wait(cond, what: str, proc=None, timeout: float = 300):
    t0 = time.time()
    while True:
        v = cond()
        if v:
            return v
        if proc is not None and proc.poll() is not None:
            raise AssertionError(f"the campaign ended (exit {proc.returncode}) before {what}: lengthen its runs (T)")
        if time.time() - t0 > timeout:
            raise AssertionError(f"no {what} after {timeout:.0f} s")
        time.sleep(0.2)


def test_faults_survived(cluster, tmp_path):
    import campaign
    import case
    camp = case.load_campaign("reduced", FAULT_CONFIG, 2)
    assert len(camp.runs) == 2
    tag_a, tag_b = sorted(camp.runs)  # C0.25, C2.53
    work, env = tmp_path / "slurm", env_of(cluster)
    cmd = [PY, "validation/het/case.py", "--lbde", LBDE, "--reports", str(tmp_path / "slurm-reports"),
           "--mode", "reduced", "--work", str(work), "--cores", "2", "--profile", PROFILE, "--config", *FAULT_CONFIG]
    run_a = work / "runs" / tag_a
    pat_a = rf"het-run(_first)?-{re.escape(tag_a)}"
    # 0. Ctrl-C (SIGINT to case.py and Snakemake, as a terminal sends it) once the runs are running:
    # the campaign cancels its jobs, nothing is left on the cluster
    log0 = open(tmp_path / "campaign-0.log", "w")
    p = subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=log0, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        _wait(lambda: (run_a / "timeseries.csv").is_file() and _job(cluster, pat_a), "run A running", p)
        os.killpg(p.pid, signal.SIGINT)
        p.wait(timeout=120)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
        log0.close()
    _wait(lambda: not [j for j in cluster.jobs() if j["name"].startswith("het-")], "job left after Ctrl-C", timeout=60)
    assert not (run_a / "het_meta.json").is_file(), "run A finished before Ctrl-C: lengthen T"
    interrupted = json.loads((run_a / "summary.json").read_text())["status"]
    log1 = open(tmp_path / "campaign-1.log", "w")
    p = subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=log1, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        # 1. run A cancelled mid-run, once this attempt has written a checkpoint
        job_a = _wait(lambda: _job(cluster, pat_a), "run A running again", p)
        _wait(lambda: (started := _started(work, job_a["id"])) and (run_a / "checkpoint.bin").is_file()
              and (run_a / "checkpoint.bin").stat().st_mtime > started, "a checkpoint of run A's new attempt", p)
        cluster.cmd("scancel", job_a["id"], check=True)
        assert not (run_a / "het_meta.json").is_file(), "run A finished before it could be cancelled: lengthen T"
        # resubmitted (restart-times): a new job of run A, running
        job_a2 = _wait(lambda: (j := _job(cluster, pat_a)) and j["id"] != job_a["id"] and j, "run A resubmitted", p)
        # 2. slurmd restarted under the running jobs
        running = [j for j in cluster.jobs() if j["name"].startswith("het-run") and j["state"] == "RUNNING"]
        cluster.restart_slurmd()
        # 3. Snakemake killed (with case.py) while run A's new attempt still runs on Slurm
        assert _job(cluster, pat_a), "run A's new attempt ended before Snakemake could be killed: lengthen T"
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
        log1.close()
    # the same command again: it continues
    assert _job(cluster, pat_a), "run A's new attempt ended before the campaign was restarted: lengthen T"
    t0 = time.time()
    r = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=TIMEOUT)
    assert r.returncode == 0, r.stdout[-4000:] + r.stderr[-4000:] + cluster.logs()
    t_rerun = time.time() - t0

    lines = status_lines(work)
    def said(jobid):
        return [ln for ln in lines if f" job {jobid} (" in ln]
    # the cancelled job was reported failed by Slurm's state, the new attempt resumed from the checkpoint
    assert any(re.search(r": failed \((scontrol|exit record)\)", ln) for ln in said(job_a["id"])), said(job_a["id"])
    meta_a = json.loads((run_a / "het_meta.json").read_text())
    summary_a = json.loads((run_a / "summary.json").read_text())
    assert meta_a["resumed"] is True and summary_a.get("resumed_from_step", 0) > 0, (meta_a, summary_a)
    attempts = (run_a / "job.log").read_text()  # every attempt's lines (Snakemake deletes the rule's log)
    assert f"[Slurm job {job_a2['id']}] [het {tag_a}] resuming from" in attempts, attempts
    assert f"[Slurm job {job_a2['id']}] [het {tag_a}] finished: " in attempts, attempts
    # the jobs running at the slurmd restart ran to their end: their exit records say 0
    assert running, "no run job was running at the slurmd restart"
    for j in running:
        rec = json.loads((work / "logs" / "slurm" / "jobs" / f"{j['id']}.json").read_text())
        assert Path(rec["exit"]).read_text().strip() == "0", (j, said(j["id"]))
    # run A's attempt, running when Snakemake was killed, was adopted by the restarted campaign
    assert any("adopted" in ln for ln in said(job_a2["id"])) and any("success" in ln for ln in said(job_a2["id"])), lines
    records = [json.loads(f.read_text()) for f in (work / "logs" / "slurm" / "jobs").glob("*.json")]
    assert sum(rc["rule"] == "sample" for rc in records) == 1, "the sample was made again after the restart"
    runs_submitted = {t: sum(rc["rule"].startswith("run") and (rc["wildcards"] or {}).get("tag") == t for rc in records)
                      for t in (tag_a, tag_b)}
    # run A: the attempt stopped by Ctrl-C, the cancelled one, its resubmission (adopted, not
    # submitted again); run B: the attempt stopped by Ctrl-C, the next one, and a third only when that
    # one ended on Slurm before the restarted campaign looked (so nothing was left to adopt) without
    # Snakemake having recorded its end (killed first): its outputs are incomplete to Snakemake
    assert runs_submitted[tag_a] == 3, runs_submitted
    jobs_b = sorted((rc for rc in records if rc["rule"].startswith("run") and (rc["wildcards"] or {}).get("tag") == tag_b),
                    key=lambda rc: rc["submitted"])
    if runs_submitted[tag_b] == 3:
        prev, last = jobs_b[1], jobs_b[2]
        ended = Path(prev["exit"])
        # the restarted campaign looks for a live attempt when it submits (slurm_submit.py adopts one
        # still queued or running), not when it starts: the second attempt ended, exit 0, before the
        # third was submitted (never two at once), after the restart began or before it
        assert ended.is_file() and ended.read_text().strip() == "0", (prev, said(prev["jobid"]))
        assert ended.stat().st_mtime < last["submitted"], (prev, last, said(prev["jobid"]))
        assert not any("adopted" in ln for ln in said(prev["jobid"])), said(prev["jobid"])
        assert last["submitted"] >= t0, (last, t0)
    else:
        assert runs_submitted[tag_b] == 2, runs_submitted
    # the uninterrupted campaign, locally
    run_local([PY, str(HET / "case.py"), "--lbde", LBDE, "--reports", str(tmp_path / "local-reports"),
               "--mode", "reduced", "--work", str(tmp_path / "local"), "--cores", "2", "--config", *FAULT_CONFIG])
    n = assert_same(deterministic(work, camp), deterministic(tmp_path / "local", camp), "fault campaign")
    steps = {t: json.loads((work / "runs" / t / "summary.json").read_text())["steps"] for t in camp.runs}
    # once the controller has forgotten them (MinJobAge), the jobs' exit records answer
    sample_job = next(rc["jobid"] for rc in records if rc["rule"] == "sample")
    for jid, answer in ((sample_job, "success"), (job_a["id"], "failed")):
        _wait(lambda: "Invalid job id" in cluster.cmd("scontrol", "show", "job", jid), f"job {jid} forgotten", timeout=180)
        r = subprocess.run([PY, str(WF / "profiles" / "slurm" / "slurm_status.py"), jid], cwd=work, env=env,
                           capture_output=True, text=True, timeout=60)
        assert r.stdout.strip() == answer, (jid, r.stdout, r.stderr)
        assert re.search(rf" job {jid} \(.*\): {answer} \(exit record\)", status_lines(work)[-1]), status_lines(work)[-1]
    print(f"[real slurm] faults: Ctrl-C cancelled every job (run A's summary: {interrupted}); "
          f"job {job_a['id']} of {tag_a} cancelled and resumed (job {job_a2['id']}, from step "
          f"{summary_a['resumed_from_step']}), slurmd restarted under {[j['id'] for j in running]}, Snakemake killed "
          f"under job {job_a2['id']} (adopted; the rerun took {t_rerun:.0f} s); LB steps {steps}; "
          f"{n} deterministic quantities and files equal to the uninterrupted local campaign")
    assert campaign.status_of(run_a) == "ok"
