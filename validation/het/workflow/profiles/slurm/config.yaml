# Snakemake 7 profile for a Slurm cluster: every job (sample, run, analyse, report) one sbatch job.
#   case.py --mode full --profile validation/het/workflow/profiles/slurm ...   (or snakemake --profile)
# Each HET run is single-threaded (lbde run --threads 1); its time limit comes from the rule's
# `runtime` resource (workflow/campaign.py: the LB steps at the configured cost per step, x 3).
# slurm_submit.sh calls $HET_SBATCH (default sbatch) and slurm_status.py $HET_SACCT (default sacct),
# so that a local stand-in can replace both (analysis/tests/test_het_workflow.py).
cluster: "slurm_submit.sh --parsable --job-name=het-{rule} --cpus-per-task={threads} --mem={resources.mem_mb} --time={resources.runtime} --output=logs/slurm-%j.out"
cluster-status: "slurm_status.py"
cluster-cancel: "scancel"
jobs: 200
latency-wait: 60
max-status-checks-per-second: 2
restart-times: 1
rerun-incomplete: true
keep-going: true
printshellcmds: false
