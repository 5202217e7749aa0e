# snakemake --profile workflow/profiles/slurm --config sweep=FILE
# Each job is one sbatch submission: cores (--cpus-per-task) from the rule's threads, memory
# (--mem) and time (-t) from the run's size as `aerofrac sweep --plan` estimates them. Add your
# site's account and partition here (default-resources: slurm_account=..., slurm_partition=...)
# or leave them out to use the cluster's defaults.
slurm: true
jobs: 64
latency-wait: 60
rerun-incomplete: true
keep-going: true
printshellcmds: true
max-status-checks-per-second: 2
