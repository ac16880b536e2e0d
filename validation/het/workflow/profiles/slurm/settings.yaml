# The keys a cluster user adapts (validation/het/README.md, "On a Slurm cluster"). Edit them here
# (or in a copy of this profile folder), or override one for a campaign with
#   case.py ... --config slurm_partition=short slurm_account=myproject slurm_time_factor=2
# (partition, account, qos, mem_factor, time_factor, min_time, job_name; not log_dir, which the
# status script must find).
partition: ""                 # sbatch --partition; empty: the cluster's default partition
account: ""                   # sbatch --account; empty: your default account
qos: ""                       # sbatch --qos; empty: the default QOS
mem_factor: 1.0               # --mem = ceil(mem_mb x mem_factor) MB (mem_mb: each rule's resources in the Snakefile);
                              # 0: no --mem (the partition's default memory per CPU)
time_factor: 1.0              # --time = max(min_time, ceil(runtime x time_factor)) minutes (runtime: the rule's
                              # resources; for a run, the LB steps at ms_per_step of the configuration, x 3)
min_time: 5                   # minutes: the shortest time limit asked for
job_name: "het-{rule}-{wildcards}"   # --job-name ({rule}, {wildcards}: the wildcard values joined by "_")
log_dir: "logs/slurm"         # in the campaign's work folder: <job name>-<job id>.out (.start, .exit), jobs/, status.log
sbatch_extra: []              # further sbatch options, e.g. ["--constraint=intel", "--mail-type=FAIL"]
status_grace_s: 180           # a job that no source (sacct, scontrol, its exit record) knows for this long is
                              # failed; so is one still "running" this long past its time limit
