#!/usr/bin/python3
"""Snakemake cluster-status script for Slurm: prints running, success or failed for a job id.

Asks sacct when accounting is available, else scontrol (which knows finished jobs for
MinJobAge seconds, 300 by default); a job that neither knows any more counts as failed only
after both have been asked several times, so a busy controller does not fail a running case.
"""
import subprocess
import sys
import time

RUNNING = {"PENDING", "CONFIGURING", "COMPLETING", "RUNNING", "SUSPENDED", "PREEMPTED",
           "RESIZING", "REQUEUED", "REQUEUE_FED", "REQUEUE_HOLD", "SIGNALING", "STAGE_OUT",
           "STOPPED"}


def state_sacct(job):
    try:
        r = subprocess.run(["sacct", "-P", "-n", "-X", "-j", job, "-o", "State"],
                           capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired):
        return None
    if r.returncode != 0:
        return None
    lines = [s.split()[0] for s in r.stdout.split("\n") if s.strip()]
    return lines[0] if lines else None


def state_scontrol(job):
    try:
        r = subprocess.run(["scontrol", "-o", "show", "job", job], capture_output=True,
                           text=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired):
        return None
    if r.returncode != 0:
        return None
    for tok in r.stdout.split():
        if tok.startswith("JobState="):
            return tok.split("=", 1)[1]
    return None


def main():
    job = sys.argv[1]
    for attempt in range(5):
        st = state_scontrol(job) or state_sacct(job)
        if st:
            break
        time.sleep(2)
    if st is None:
        print("failed")
    elif st == "COMPLETED":
        print("success")
    elif st in RUNNING:
        print("running")
    else:
        print("failed")


if __name__ == "__main__":
    main()
