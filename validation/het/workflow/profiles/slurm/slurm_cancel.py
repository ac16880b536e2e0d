#!/usr/bin/python3
"""Snakemake cluster-cancel script: `slurm_cancel.py JOBID...` cancels the campaign's jobs (scancel,
or $HET_SCANCEL); Snakemake calls it when it is stopped by Ctrl-C or SIGTERM."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import slurm_common as sc  # noqa: E402

if __name__ == "__main__":
    ids = [a.split(";")[0] for a in sys.argv[1:] if a.strip()]
    rc = sc.run(sc.tool("scancel") + ids, timeout=30)[0] if ids else 0
    sys.exit(rc)
