# snakemake --profile workflow/profiles/slurm --config sweep=FILE
# Each job is one sbatch submission: cores (--cpus-per-task) from the rule's threads, memory
# (--mem) and time (-t) from the run's size as `aerofrac sweep --plan` estimates them. Add your
# site's account and partition here (default-resources: slurm_account=..., slurm_partition=...)
# or leave them out to use the cluster's defaults.
# Before you start: Snakemake's Slurm executor (Snakemake 7) reads $USER, which a cron job or a
# container may not set (`export USER=$(id -un)`), and follows its jobs with `sacct`, so the
# cluster must keep Slurm's job accounting (slurmdbd). Where `sacct` answers that accounting is
# disabled, use workflow/profiles/local inside one allocation (salloc, or an sbatch script)
# instead of this profile.
slurm: true
jobs: 64
latency-wait: 60
rerun-incomplete: true
keep-going: true
printshellcmds: true
# Snakemake 7 checks every running job once per interval. Above 1 a second it replaces the value
# with 0.03 (a check every 33 s, whatever is written here); 0.1 is a check every 10 s.
max-status-checks-per-second: 0.1
