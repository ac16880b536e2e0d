#!/usr/bin/python3
"""A local stand-in for Slurm's sbatch and sacct (the cluster code path of the HET workflow in the tests).

    fake_slurm.py sbatch [OPTIONS] JOBSCRIPT   runs JOBSCRIPT in the background, prints its job id
    fake_slurm.py sacct -j ID ...              prints PENDING/RUNNING, COMPLETED or FAILED
State in $FAKE_SLURM_DIR: submitted.log (one line per submission: id and options), ID.rc."""
import os
import subprocess
import sys
from pathlib import Path

D = Path(os.environ["FAKE_SLURM_DIR"])


def sbatch(args):
    D.mkdir(parents=True, exist_ok=True)
    script = args[-1]
    opts = args[:-1]
    for o in opts:  # the options a Slurm profile must give
        if o.startswith("--time=") and not o[7:].isdigit():
            sys.exit(f"fake sbatch: bad --time {o}")
    counter = D / "counter"
    n = int(counter.read_text()) + 1 if counter.is_file() else 1
    counter.write_text(str(n))
    with open(D / "submitted.log", "a") as f:
        f.write(f"{n} {' '.join(opts)} {script}\n")
    out = next((o.split("=", 1)[1].replace("%j", str(n)) for o in opts if o.startswith("--output=")), os.devnull)
    subprocess.Popen(["bash", "-c", f"bash {script}; echo $? > {D}/{n}.rc.tmp; mv {D}/{n}.rc.tmp {D}/{n}.rc"],
                     stdout=open(out, "w"), stderr=subprocess.STDOUT, start_new_session=True)
    print(n)


def sacct(args):
    jid = args[args.index("-j") + 1]
    rc = D / f"{jid}.rc"
    if not rc.is_file():
        print("RUNNING")
    else:
        print("COMPLETED" if rc.read_text().strip() == "0" else "FAILED")


if __name__ == "__main__":
    {"sbatch": sbatch, "sacct": sacct}[sys.argv[1]](sys.argv[2:])
