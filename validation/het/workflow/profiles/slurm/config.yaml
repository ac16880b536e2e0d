# Snakemake 7 profile for a Slurm cluster: every job (sample, run, analyse, report) is one sbatch job.
#   validation/het/case.py ... --profile validation/het/workflow/profiles/slurm        (from the repository root)
#   snakemake ... --profile $PWD/validation/het/workflow/profiles/slurm   (snakemake alone: an absolute path,
#                 since Snakemake resolves the scripts against the campaign's --directory)
# The keys a user adapts (partition, account, memory and time factors, job name, log folder) are in
# settings.yaml. Each HET run is single-threaded (lbde run --threads 1); its time limit comes from the
# rule's `runtime` resource (workflow/campaign.py: the LB steps at the configured cost per step, x 3).
# The scripts call $HET_SBATCH, $HET_SACCT, $HET_SCONTROL, $HET_SCANCEL when set (the stand-in of
# workflow/tests/test_het_workflow.py), else sbatch, sacct, scontrol, scancel.
cluster: "slurm_submit.py"
cluster-status: "slurm_status.py"
cluster-cancel: "slurm_cancel.py"   # Snakemake stopped by Ctrl-C / SIGTERM cancels its jobs
jobs: 200                           # jobs queued or running at once (case.py --cores N sets N)
latency-wait: 60                    # s to wait for a job's outputs on a shared file system
max-status-checks-per-second: 2
restart-times: 1                    # a failed job (cancelled, timed out, lost node) is resubmitted once:
                                    # a run continues from its checkpoint
rerun-incomplete: true
keep-going: true
printshellcmds: false
