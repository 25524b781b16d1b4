#!/usr/bin/env python3
"""Snakemake --cluster-status for Slurm: JOBID (what `sbatch --parsable` printed) -> running,
success or failed. sacct first; squeue and scontrol for a job too new for the accounting
database (or a cluster without one)."""
import subprocess
import sys

RUNNING = {"PENDING", "CONFIGURING", "RUNNING", "COMPLETING", "REQUEUED", "RESIZING", "SUSPENDED"}


def words(cmd):
    try:
        return subprocess.run(cmd, capture_output=True, text=True, timeout=30).stdout.split()
    except (OSError, subprocess.SubprocessError):
        return []


job = sys.argv[1].split(";")[0]
found = words(["sacct", "-j", job, "-X", "--noheader", "--parsable2", "--format=State"])
found = found or words(["squeue", "-h", "-j", job, "-o", "%T"])
found = found or [
    w.split("=", 1)[1] for w in words(["scontrol", "show", "job", job, "-o"]) if w.startswith("JobState=")
]
s = found[0].rstrip("+") if found else ""
# No one knows the job yet (just submitted) or the query failed: Snakemake asks again later.
if not s or s in RUNNING:
    print("running")
elif s == "COMPLETED":
    print("success")
else:
    print("failed")
