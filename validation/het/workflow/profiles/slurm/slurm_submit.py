#!/usr/bin/python3
"""Snakemake cluster-submit script for Slurm: `slurm_submit.py JOBSCRIPT` submits one job of the
campaign with sbatch and prints its job id.

The sbatch options come from the job (its rule's threads, resources mem_mb and runtime in minutes)
and the profile's settings.yaml (partition, account, qos, mem_factor, time_factor, min_time,
job_name, log_dir, sbatch_extra), which a campaign overrides with --config slurm_<key>=VALUE:
    --job-name  job_name with {rule} and {wildcards} (the wildcard values joined by "_")
    --cpus-per-task threads   --mem  ceil(mem_mb x mem_factor) MB
    --time  max(min_time, ceil(runtime x time_factor)) minutes
    --output  LOG_DIR/<job name>-<job id>.out
The batch script runs Snakemake's job script and writes the exit status next to the log
(slurm_common.py), which slurm_status.py reads when the scheduler has forgotten the job.

A campaign restarted while its jobs still run (Snakemake killed, the login node rebooted) finds, for
each job it would submit, the job id submitted before (LOG_DIR/active/<key>): if that job is still
queued or running, it is adopted (its id printed, nothing submitted), so that no run executes twice.
"""
import hashlib
import json
import math
import re
import shlex
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import slurm_common as sc  # noqa: E402

BATCH = """#!/bin/bash
# A job of the HET campaign (validation/het/workflow/profiles/slurm/slurm_submit.py): runs Snakemake's
# job script and writes its exit status to {base_q}-$SLURM_JOB_ID.exit (read by slurm_status.py).
base={base_q}-"$SLURM_JOB_ID"
rm -f "$base.exit"
printf '%s %s\\n' "$(date +%s)" "$(hostname)" > "$base.start.tmp" && mv -f "$base.start.tmp" "$base.start"
IFS= read -r -d '' snakejob <<'HET_SNAKEJOB_END' || true
{jobscript}
HET_SNAKEJOB_END
/bin/sh -c "$snakejob" &
child=$!
trap 'kill -TERM "$child" 2>/dev/null' TERM INT
wait "$child"; rc=$?
while kill -0 "$child" 2>/dev/null; do wait "$child"; rc=$?; done
printf '%s\\n' "$rc" > "$base.exit.tmp" && mv -f "$base.exit.tmp" "$base.exit"
exit "$rc"
"""


def die(msg: str) -> None:
    print(f"slurm_submit: {msg}", file=sys.stderr)
    sys.exit(1)


def job_key(props: dict) -> str:
    """One job of the workflow, whatever Snakemake's internal job number: its rule, wildcards, files
    and params (a changed spec is another job)."""
    ident = {k: props.get(k) for k in ("rule", "wildcards", "input", "output", "params")}
    return hashlib.sha1(json.dumps(ident, sort_keys=True, default=str).encode()).hexdigest()[:20]


def job_name(pattern: str, props: dict) -> str:
    wc = "_".join(str(v) for v in (props.get("wildcards") or {}).values()) or "all"
    try:
        name = pattern.format(rule=props.get("rule", props.get("groupid", "group")), wildcards=wc)
    except (KeyError, IndexError, ValueError) as e:
        die(f"{sc.SETTINGS_FILE}: key job_name: {pattern!r} cannot be formatted ({e}; fields: {{rule}}, {{wildcards}})")
    return re.sub(r"[^A-Za-z0-9._+=-]", "_", name)[:180]


def sbatch_options(settings: dict, props: dict, name: str, out: str) -> tuple[list, float]:
    res = props.get("resources") or {}
    threads = int(props.get("threads", 1) or 1)
    runtime = float(res.get("runtime", 60) or 60)
    minutes = max(int(settings["min_time"]), int(math.ceil(runtime * settings["time_factor"])))
    opts = ["--parsable", f"--job-name={name}", f"--cpus-per-task={threads}", f"--time={minutes}",
            f"--output={out}", "--open-mode=append"]
    if res.get("mem_mb") and settings["mem_factor"] > 0:  # mem_factor 0: the cluster's default memory
        opts.append(f"--mem={int(math.ceil(float(res['mem_mb']) * settings['mem_factor']))}")
    for k in ("partition", "account", "qos"):
        if settings[k]:
            opts.append(f"--{k}={settings[k]}")
    return opts + [str(o) for o in settings["sbatch_extra"]], 60.0 * minutes


def main(argv) -> int:
    if len(argv) != 2:
        die("usage: slurm_submit.py JOBSCRIPT")
    from snakemake.utils import read_job_properties
    jobscript = Path(argv[1])
    props = read_job_properties(str(jobscript)) or {}
    try:
        settings = sc.load_settings(overrides=props.get("resources") or {})
    except sc.SettingsError as e:
        die(str(e))
    logs = sc.log_dir(settings)
    (logs / "active").mkdir(parents=True, exist_ok=True)
    key = job_key(props)
    active = logs / "active" / key
    name = job_name(settings["job_name"], props)

    if active.is_file():  # submitted by an earlier campaign: adopt it while it is queued or running
        old = active.read_text().strip()
        if old and sc.scheduler_alive(old):
            sc.log_line(settings, f"job {old} ({name}): adopted, still queued or running from an earlier campaign")
            print(f"slurm_submit: adopting job {old} ({name}), still queued or running", file=sys.stderr)
            print(old)
            return 0

    base = logs / name
    opts, limit_s = sbatch_options(settings, props, name, f"{base}-%j.out")
    script = BATCH.format(base_q=shlex.quote(str(base)), jobscript=jobscript.read_text().rstrip("\n"))
    rc, out, err = _sbatch(opts, script)
    if rc != 0:
        die(f"sbatch {' '.join(opts)} failed ({rc}): {(err or out).strip()[:2000]}")
    jobid = out.strip().splitlines()[0].split(";")[0].strip() if out.strip() else ""
    if not jobid.isdigit():
        die(f"sbatch printed no job id: {out.strip()[:200]!r}")
    sc.write_record(settings, jobid, {
        "jobid": jobid, "rule": props.get("rule"), "wildcards": props.get("wildcards"), "name": name,
        "key": key, "submitted": time.time(), "time_limit_s": limit_s, "sbatch": opts,
        "out": f"{base}-{jobid}.out", "start": f"{base}-{jobid}.start", "exit": f"{base}-{jobid}.exit"})
    tmp = active.with_suffix(".tmp")
    tmp.write_text(jobid + "\n")
    tmp.rename(active)
    print(jobid)
    return 0


def _sbatch(opts: list, script: str):
    """sbatch reads the batch script from stdin (it stores its own copy: nothing left to clean up)."""
    import subprocess
    try:
        p = subprocess.run(sc.tool("sbatch") + opts, input=script, capture_output=True, text=True, timeout=120)
        return p.returncode, p.stdout, p.stderr
    except (OSError, subprocess.TimeoutExpired) as e:
        return 127, "", str(e)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
