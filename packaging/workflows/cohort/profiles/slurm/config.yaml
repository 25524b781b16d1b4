# Snakemake 7 profile for a Slurm cluster: Snakemake runs on the login node and submits every
# step of every study as one sbatch job (no scheduler of our own):
#   snakemake -s packaging/workflows/cohort/Snakefile --directory RUN --configfile RUN/config.yaml \
#       --profile packaging/workflows/cohort/profiles/slurm
# The run folder, the studies and viren-cli must be on a file system the nodes share; the nodes
# need Xvfb for the report's key images (scripts/headless.sh). Add --partition=... / --account=...
# to `cluster` as the site asks. `snakemake --unlock` (same options) after a killed run.
cluster: >-
  mkdir -p logs/slurm &&
  sbatch
  --parsable
  --job-name=viren-{rule}-{jobid}
  --cpus-per-task={threads}
  --mem={resources.mem_mb}
  --time={resources.runtime}
  --output=logs/slurm/{rule}-{jobid}-%j.out
# Jobs killed by Slurm (time limit, memory) are seen as failed, not waited for.
cluster-status: status.py
# Ctrl-C on Snakemake cancels the submitted jobs.
cluster-cancel: scancel
jobs: 100
max-jobs-per-second: 10
max-status-checks-per-second: 2
# The shared file system may show a node's output late.
latency-wait: 60
keep-going: true
rerun-incomplete: true
restart-times: 1
printshellcmds: true
# Per job: memory (MB) and time limit (minutes). The steps of the 96 x 96 x 72 test studies take
# 0.1 to 3 s and well under 1 GB; a 512 x 512 x 600 CT colonography needs a few GB for segment,
# centerline and profile.
default-resources:
  - mem_mb=4000
  - runtime=30
set-resources:
  - centerline:mem_mb=8000
  - profile:mem_mb=8000
  - pacs_get:runtime=60
