"""What slurm_submit.py and slurm_status.py share: the profile's settings, the Slurm commands, a
job's state as the scheduler knows it, and the job's own record in the campaign's log folder.

A job J of the campaign leaves, in LOG_DIR (settings.yaml `log_dir`, relative to the campaign's work
folder, where Snakemake runs these scripts):
    <name>-J.out     Slurm's stdout + stderr of the job (sbatch --output)
    <name>-J.start   written by the job when it starts: the epoch second and the node
    <name>-J.exit    written by the job when it ends: its exit status (0: success)
    jobs/J.json      written at submission: rule, wildcards, time limit, the paths above (and, by
                     slurm_status.py, since when no source has known the job)
    active/<key>     the job id last submitted for one job of the workflow (rule, wildcards, input,
                     output, params): a restarted campaign adopts a job still queued or running
                     instead of submitting it twice
    status.log       one line per job that ended: its state and which source said so
The commands are $HET_SBATCH, $HET_SACCT, $HET_SCONTROL, $HET_SCANCEL when set (the stand-in of the
tests, workflow/tests/fake_slurm.py), else sbatch, sacct, scontrol, scancel.
"""
from __future__ import annotations

import json
import os
import subprocess
import time
from pathlib import Path

PROFILE = Path(__file__).resolve().parent
SETTINGS_FILE = PROFILE / "settings.yaml"
DEFAULTS = {"partition": "", "account": "", "qos": "", "mem_factor": 1.0, "time_factor": 1.0,
            "min_time": 5, "job_name": "het-{rule}-{wildcards}", "log_dir": "logs/slurm",
            "sbatch_extra": [], "status_grace_s": 180}
# keys a campaign may override with --config slurm_<key>=VALUE (they reach the job as resources)
OVERRIDABLE = ("partition", "account", "qos", "mem_factor", "time_factor", "min_time", "job_name")

# Slurm job states (squeue(1) "JOB STATE CODES"): the ended ones, success or not; any other is alive.
SUCCESS = ("COMPLETED",)
FAILED = ("FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "OUT_OF_MEMORY", "PREEMPTED", "BOOT_FAIL",
          "DEADLINE", "REVOKED", "SPECIAL_EXIT")
# alive but not running: no time limit counts yet
WAITING = ("PENDING", "REQUEUED", "REQUEUE_FED", "REQUEUE_HOLD", "RESV_DEL_HOLD", "SUSPENDED", "STOPPED")


class SettingsError(Exception):
    pass


def load_settings(path: Path = SETTINGS_FILE, overrides: dict | None = None) -> dict:
    """settings.yaml over DEFAULTS, then the campaign's slurm_<key> overrides (resources)."""
    import yaml
    s = dict(DEFAULTS)
    try:
        s.update(yaml.safe_load(path.read_text()) or {})
    except (OSError, yaml.YAMLError) as e:
        raise SettingsError(f"{path}: cannot read the profile's settings ({e})")
    for k, v in (overrides or {}).items():
        if k.startswith("slurm_") and k[6:] in OVERRIDABLE:
            s[k[6:]] = v
    unknown = sorted(set(s) - set(DEFAULTS))
    if unknown:
        raise SettingsError(f"{path}: key {unknown[0]}: unknown (known: {', '.join(sorted(DEFAULTS))})")
    for k in ("mem_factor", "time_factor", "min_time", "status_grace_s"):
        try:
            s[k] = float(s[k])
        except (TypeError, ValueError):
            raise SettingsError(f"{path}: key {k}: {s[k]!r} is not a number")
        if s[k] < 0 or (s[k] == 0 and k != "mem_factor"):
            raise SettingsError(f"{path}: key {k}: {s[k]!r} must be positive"
                                + (" (or 0: no --mem)" if k == "mem_factor" else ""))
    if isinstance(s["sbatch_extra"], str):
        s["sbatch_extra"] = s["sbatch_extra"].split()
    for k in ("partition", "account", "qos", "job_name", "log_dir"):
        s[k] = "" if s[k] is None else str(s[k])
    if not s["log_dir"]:
        raise SettingsError(f"{path}: key log_dir: empty")
    return s


def tool(name: str) -> list:
    return [os.environ.get(f"HET_{name.upper()}", name)]


def run(cmd: list, timeout: float = 60.0) -> tuple[int, str, str]:
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        return p.returncode, p.stdout, p.stderr
    except (OSError, subprocess.TimeoutExpired) as e:
        return 127, "", str(e)


def sacct_state(jobid: str) -> tuple[str | None, str]:
    """The job's state in the accounting database: (STATE, note), STATE None when accounting is
    disabled (no slurmdbd: sacct says "Slurm accounting storage is disabled"), unreachable, or does
    not know the job yet."""
    rc, out, err = run(tool("sacct") + ["-j", jobid, "-X", "--format=State", "--noheader", "--parsable2"])
    text = (out + err).strip()
    if rc != 0 or "disabled" in text:
        return None, (text.splitlines() or ["sacct failed"])[0][:200]
    states = [ln.split()[0] for ln in out.splitlines() if ln.strip()]
    return (states[0].upper(), "sacct") if states else (None, "sacct does not know the job")


def scontrol_job(jobid: str) -> tuple[dict | None, str]:
    """`scontrol show job -o J` as a dict (JobState, StartTime, TimeLimit, ...): (dict, note), dict None
    when the controller does not know the job (ended more than MinJobAge ago) or cannot be reached;
    the note says which ("forgotten" / "unreachable: ...")."""
    rc, out, err = run(tool("scontrol") + ["show", "job", "-o", jobid])
    if rc != 0 or "JobState=" not in out:
        msg = (err or out).strip()
        if "Invalid job id" in msg:
            return None, "forgotten"
        return None, "unreachable: " + (msg.splitlines() or ["scontrol failed"])[0][:200]
    fields = {}
    for tok in out.split():
        if "=" in tok:
            k, v = tok.split("=", 1)
            fields.setdefault(k, v)
    return fields, "scontrol"


def time_limit_s(text: str) -> float | None:
    """Slurm's time format [days-]hours:minutes:seconds (or minutes[:seconds]) in seconds."""
    if not text or text in ("UNLIMITED", "Partition_Limit", "NONE", "INFINITE"):
        return None
    days = 0
    if "-" in text:
        d, text = text.split("-", 1)
        days = int(d)
    parts = [int(p) for p in text.split(":")]
    if len(parts) == 3:
        h, m, s = parts
    elif len(parts) == 2:
        h, m, s = 0, parts[0], parts[1]
    else:
        h, m, s = 0, parts[0], 0
    return float(((days * 24 + h) * 60 + m) * 60 + s)


def slurm_epoch(text: str) -> float | None:
    """A Slurm timestamp (2026-12-23T15:58:12, local time) as an epoch second; None for Unknown/None."""
    try:
        return time.mktime(time.strptime(text, "%Y-%m-%dT%H:%M:%S"))
    except (TypeError, ValueError):
        return None


def scheduler_alive(jobid: str) -> bool | None:
    """True if the controller holds the job queued or running, False if it ended or is forgotten,
    None if the controller cannot be asked."""
    job, note = scontrol_job(jobid)
    if job is None:
        return False if note == "forgotten" else None
    st = job.get("JobState", "").split("+")[0]
    return not (st in SUCCESS or st in FAILED)


# ----------------------------------------------------------------------------- the job's own record

def log_dir(settings: dict) -> Path:
    return Path(settings["log_dir"]).resolve()


def record_file(settings: dict, jobid: str) -> Path:
    return log_dir(settings) / "jobs" / f"{jobid}.json"


def read_record(settings: dict, jobid: str) -> dict:
    try:
        return json.loads(record_file(settings, jobid).read_text())
    except (OSError, ValueError):
        return {"jobid": jobid}


def write_record(settings: dict, jobid: str, rec: dict) -> None:
    f = record_file(settings, jobid)
    f.parent.mkdir(parents=True, exist_ok=True)
    tmp = f.with_suffix(f".tmp{os.getpid()}")
    tmp.write_text(json.dumps(rec, indent=1))
    tmp.rename(f)


def read_exit(rec: dict) -> int | None:
    try:
        return int(Path(rec["exit"]).read_text().split()[0])
    except (KeyError, OSError, ValueError, IndexError):
        return None


def read_start(rec: dict) -> float | None:
    try:
        return float(Path(rec["start"]).read_text().split()[0])
    except (KeyError, OSError, ValueError, IndexError):
        return None


def log_line(settings: dict, line: str) -> None:
    try:
        d = log_dir(settings)
        d.mkdir(parents=True, exist_ok=True)
        with open(d / "status.log", "a") as f:
            f.write(time.strftime("%Y-%m-%dT%H:%M:%S ") + line + "\n")
    except OSError:
        pass
