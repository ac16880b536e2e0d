#!/usr/bin/python3
"""Snakemake cluster-status script for Slurm: prints success, failed or running for a job id.

The job's state from, in this order:
  1. the accounting database (sacct), when the cluster has one;
  2. the controller (scontrol show job), which forgets a job MinJobAge (300 s by default) after it ends;
  3. the job's own record: the exit status its job script writes next to its log (slurm_common.py).
It never answers "running" for ever:
  - a job that no source knows (neither sacct nor scontrol, and no exit record) for status_grace_s
    (settings.yaml) is failed, with one line saying why;
  - a job that has run longer than its time limit plus status_grace_s (by the controller's StartTime
    or the job's start record) is failed and cancelled (the scheduler should have ended it: a lost
    node, a controller that no longer answers).
A failure's reason goes to stderr (Snakemake's output) and to LOG_DIR/status.log, with the state and
source of every job that ended."""
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import slurm_common as sc  # noqa: E402


def _done(settings, jobid, rec, answer, source, why=""):
    what = f"job {jobid} ({rec.get('name', 'rule ' + str(rec.get('rule', '?')))}): {answer} ({source})"
    sc.log_line(settings, what + (f": {why}" if why else ""))
    if answer == "failed" and why:
        print(f"slurm_status: {what}: {why}; log {rec.get('out', '?')}", file=sys.stderr)
    return answer


def _overdue(settings, jobid, rec, started, limit, now):
    """'failed' (and the job cancelled) if it started more than its limit + grace ago, else None."""
    if started is None or limit is None:
        return None
    grace = settings["status_grace_s"]
    if now - started <= limit + grace:
        return None
    sc.run(sc.tool("scancel") + [jobid], timeout=30)
    return _done(settings, jobid, rec, "failed", "time limit",
                 f"still reported running {now - started:.0f} s after it started, past its time limit "
                 f"of {limit:.0f} s + {grace:.0f} s grace: cancelled (lost node or unresponsive controller?)")


def state(jobid: str, settings: dict, now: float | None = None) -> str:
    now = time.time() if now is None else now
    rec = sc.read_record(settings, jobid)
    limit = rec.get("time_limit_s")
    # 1. accounting
    st, note_acct = sc.sacct_state(jobid)
    if st is not None:
        base = st.split("+")[0]
        if base in sc.SUCCESS:
            return _done(settings, jobid, rec, "success", "sacct")
        if base in sc.FAILED:
            return _done(settings, jobid, rec, "failed", "sacct", f"Slurm state {st}")
        if base not in sc.WAITING:
            return _overdue(settings, jobid, rec, sc.read_start(rec), limit, now) or "running"
        return "running"
    # 2. the controller
    job, note_ctl = sc.scontrol_job(jobid)
    if job is not None:
        st = job.get("JobState", "UNKNOWN").split("+")[0]
        if st in sc.SUCCESS:
            return _done(settings, jobid, rec, "success", "scontrol")
        if st in sc.FAILED:
            return _done(settings, jobid, rec, "failed", "scontrol",
                         f"Slurm state {st}, reason {job.get('Reason', '?')}, exit code {job.get('ExitCode', '?')}")
        if st in sc.WAITING:
            return "running"
        lim = sc.time_limit_s(job.get("TimeLimit", "")) or limit
        return _overdue(settings, jobid, rec, sc.slurm_epoch(job.get("StartTime", "")), lim, now) or "running"
    # 3. the job's own record
    code = sc.read_exit(rec)
    if code is not None:
        if code == 0:
            return _done(settings, jobid, rec, "success", "exit record")
        return _done(settings, jobid, rec, "failed", "exit record", f"the job script exited {code}")
    started = sc.read_start(rec)
    over = _overdue(settings, jobid, rec, started, limit, now)
    if over:
        return over
    # no source knows the job: failed once the grace period has passed
    if "unknown_since" not in rec:
        rec["unknown_since"] = now
        sc.write_record(settings, jobid, rec)
    waited = now - float(rec["unknown_since"])
    if waited <= settings["status_grace_s"]:
        return "running"
    return _done(settings, jobid, rec, "failed", "no source",
                 f"no source has known the job for {waited:.0f} s (sacct: {note_acct}; scontrol: {note_ctl}; "
                 f"exit record {rec.get('exit', 'none registered')}: absent; "
                 f"{'started at ' + time.strftime('%H:%M:%S', time.localtime(started)) if started else 'never started'})")


def main(argv) -> int:
    if len(argv) != 2:
        print("usage: slurm_status.py JOBID", file=sys.stderr)
        return 2
    try:
        settings = sc.load_settings()
    except sc.SettingsError as e:
        print(f"slurm_status: {e}", file=sys.stderr)
        return 2
    print(state(argv[1].split(";")[0], settings))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
