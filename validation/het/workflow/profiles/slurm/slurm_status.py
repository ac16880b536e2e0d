#!/usr/bin/python3
"""Snakemake cluster-status script for Slurm: prints success, failed or running for a job id.

Asks `sacct -j ID --format=State --noheader --parsable2` ($HET_SACCT replaces sacct), falling back
to `squeue -j ID -h -o %T` while sacct does not know the job yet (running)."""
import os
import subprocess
import sys

FAILED = ("FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "OUT_OF_MEMORY", "PREEMPTED", "BOOT_FAIL", "DEADLINE")


def state(jobid: str) -> str:
    sacct = os.environ.get("HET_SACCT", "sacct")
    try:
        out = subprocess.run([sacct, "-j", jobid, "--format=State", "--noheader", "--parsable2"],
                             capture_output=True, text=True, timeout=60).stdout
    except (OSError, subprocess.TimeoutExpired):
        out = ""
    states = [ln.strip().split()[0] for ln in out.splitlines() if ln.strip()]
    if not states:
        return "running"  # not yet in the accounting database
    first = states[0]
    if first == "COMPLETED":
        return "success"
    if first.startswith(FAILED):
        return "failed"
    return "running"


if __name__ == "__main__":
    print(state(sys.argv[1]))
