# Snakemake profile for running a gmix study on Slurm (gmix study STUDY.yaml --slurm, or
# snakemake --profile apps/study/slurm ...). One Slurm job per case: tasks = the study's MPI
# processes per case (tasks:, 1 by default), CPUs per task = its threads, time and memory from the
# case's predicted cost (study file: slurm:). Slurm sends
# SIGTERM at the time limit (or at scancel) and SIGKILL KillWait seconds later; gmix writes its
# checkpoint on SIGTERM and stops, the job fails, and Snakemake resubmits it (retries: set by
# gmix study from the number of allocations a case needs); the new job continues from the
# checkpoint. The config's periodic checkpoints (checkpoint: wall_minutes) cover a SIGKILL.
cluster: "sbatch --parsable --job-name=gmix-{wildcards.case} --ntasks={resources.tasks} --cpus-per-task={resources.cpus_per_task} --time={resources.runtime} --mem={resources.mem_mb} --output=cases/{wildcards.case}/slurm-%j.out {resources.slurm_extra}"
cluster-status: "slurm-status.py"
cluster-cancel: "scancel"
jobs: 200
latency-wait: 60
max-status-checks-per-second: 2
max-jobs-per-second: 5
local-cores: 1
default-resources: ["runtime=15", "mem_mb=2000", "slurm_extra=''", "tasks=1", "cpus_per_task=1"]
