# Snakemake 7 profile for one machine:
#   snakemake -s packaging/workflows/cohort/Snakefile --directory RUN --configfile RUN/config.yaml \
#       --profile packaging/workflows/cohort/profiles/local --cores 8
# (--cores on the command line replaces the one below.)
cores: 2
# A study that fails does not stop the others; the summary lists it as failed with its log.
keep-going: true
# After a run was killed: a job that had started is redone, never taken as done.
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
