#!/usr/bin/env bash
# Submits one Snakemake job script: `sbatch ARGS JOBSCRIPT`, printing the job id (--parsable).
# $HET_SBATCH replaces sbatch (a local stand-in in the tests).
set -euo pipefail
mkdir -p logs
exec "${HET_SBATCH:-sbatch}" "$@"
