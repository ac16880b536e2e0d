#!/usr/bin/python3
"""A local stand-in for Slurm's sbatch, sacct, scontrol and scancel: the code paths of the cluster
profile that a one-node test cluster cannot produce (an accounting database, a controller that
cannot be reached), in the tests of workflow/tests.

    fake_slurm.py sbatch [OPTIONS] [JOBSCRIPT]   runs the batch script (JOBSCRIPT, else stdin) in the
                                                 background with SLURM_JOB_ID set, prints its job id
    fake_slurm.py sacct -j ID ...                PENDING/RUNNING, COMPLETED, FAILED or CANCELLED
    fake_slurm.py scontrol show job -o ID        one line JobId=ID JobState=... StartTime=... TimeLimit=...
    fake_slurm.py scancel ID...                  kills the job's processes, state CANCELLED
State in $FAKE_SLURM_DIR: submitted.log (one line per submission: id and options), ID.pid, ID.rc,
ID.cancelled, ID.limit. Behaviour ($FAKE_SLURM_...=1): ACCOUNTING_OFF (sacct: "Slurm accounting
storage is disabled", exit 1), FORGET (scontrol: "Invalid job id specified" for ended jobs, as after
MinJobAge), DOWN (scontrol: the controller cannot be reached)."""
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

def D() -> Path:
    return Path(os.environ["FAKE_SLURM_DIR"])


def flag(name: str) -> bool:
    return os.environ.get(f"FAKE_SLURM_{name}") == "1"


def sbatch(args):
    D().mkdir(parents=True, exist_ok=True)
    opts = [a for a in args if a.startswith("-")]
    files = [a for a in args if not a.startswith("-")]
    for o in opts:  # the options a Slurm profile must give
        if o.startswith("--time=") and not o[7:].isdigit():
            sys.exit(f"fake sbatch: bad --time {o}")
    script_text = Path(files[-1]).read_text() if files else sys.stdin.read()
    counter = D() / "counter"
    n = int(counter.read_text()) + 1 if counter.is_file() else 1
    counter.write_text(str(n))
    script = D() / f"{n}.batch"
    script.write_text(script_text)
    with open(D() / "submitted.log", "a") as f:
        f.write(f"{n} {' '.join(opts)}\n")
    limit = next((o.split("=", 1)[1] for o in opts if o.startswith("--time=")), "60")
    (D() / f"{n}.limit").write_text(limit)
    out = next((o.split("=", 1)[1].replace("%j", str(n)) for o in opts if o.startswith("--output=")), os.devnull)
    env = dict(os.environ, SLURM_JOB_ID=str(n))
    p = subprocess.Popen(["bash", "-c", f"bash {script}; echo $? > {D()}/{n}.rc.tmp; mv {D()}/{n}.rc.tmp {D()}/{n}.rc"],
                         stdout=open(out, "a"), stderr=subprocess.STDOUT, start_new_session=True, env=env)
    (D() / f"{n}.pid").write_text(str(p.pid))
    print(n)


def state(jid: str) -> str | None:
    if (D() / f"{jid}.cancelled").is_file():
        return "CANCELLED"
    rc = D() / f"{jid}.rc"
    if rc.is_file():
        return "COMPLETED" if rc.read_text().strip() == "0" else "FAILED"
    pid = D() / f"{jid}.pid"
    if pid.is_file():
        return "RUNNING" if alive(int(pid.read_text())) else "NODE_FAIL"  # killed with its rc writer
    return None


def alive(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] not in ("Z", "X")
    except (OSError, IndexError):
        return False


def sacct(args):
    if flag("ACCOUNTING_OFF"):
        print("Slurm accounting storage is disabled", file=sys.stderr)
        sys.exit(1)
    jid = args[args.index("-j") + 1]
    st = state(jid)
    if st:
        print(st)


def scontrol(args):
    jid = args[-1]
    if flag("DOWN"):
        print("slurm_load_jobs error: Unable to contact slurm controller (connect failure)", file=sys.stderr)
        sys.exit(1)
    st = state(jid)
    if st is None or (flag("FORGET") and st not in ("RUNNING", "PENDING")):
        print("slurm_load_jobs error: Invalid job id specified", file=sys.stderr)
        sys.exit(1)
    pid = D() / f"{jid}.pid"
    start = time.strftime("%Y-%m-%dT%H:%M:%S", time.localtime(pid.stat().st_mtime))
    start = os.environ.get("FAKE_SLURM_START", start)
    m = int((D() / f"{jid}.limit").read_text())
    print(f"JobId={jid} JobName=fake JobState={st} Reason=None ExitCode=0:0 "
          f"TimeLimit={m // 60:02d}:{m % 60:02d}:00 StartTime={start}")


def scancel(args):
    for jid in args:
        pid = D() / f"{jid}.pid"
        if pid.is_file() and not (D() / f"{jid}.rc").is_file():
            (D() / f"{jid}.cancelled").write_text("")
            try:
                os.killpg(int(pid.read_text()), signal.SIGTERM)
            except ProcessLookupError:
                pass


if __name__ == "__main__":
    {"sbatch": sbatch, "sacct": sacct, "scontrol": scontrol, "scancel": scancel}[sys.argv[1]](sys.argv[2:])
