#!/usr/bin/python3
"""Compare the study tables (table.csv, groups.csv) of two study folders value by value.

usage: compare_tables.py DIR_A DIR_B
Columns of wall and CPU time and throughput (which differ between any two runs) are not compared;
every other value must be the same text (the tables print floats with all their digits).
Exits 1 naming the differences.
"""
import csv
import sys


def timing(k):
    return k == "segments" or "wall_seconds" in k or "cpu_seconds" in k or "particle_steps_per_second" in k


def main(a, b):
    bad = 0
    for name in ("table.csv", "groups.csv"):
        A = list(csv.DictReader(open(f"{a}/{name}")))
        B = list(csv.DictReader(open(f"{b}/{name}")))
        if len(A) != len(B):
            print(f"{name}: {len(A)} rows in {a}, {len(B)} in {b}")
            bad += 1
            continue
        for ra, rb in zip(A, B):
            if set(ra) != set(rb):
                print(f"{name}: columns differ: {sorted(set(ra) ^ set(rb))}")
                bad += 1
            for k in ra:
                if not timing(k) and ra.get(k) != rb.get(k):
                    print(f"{name}: {ra.get('case', '')} {k}: {ra.get(k)} != {rb.get(k)}")
                    bad += 1
        print(f"{name}: {len(A)} rows compared")
    print(f"differences: {bad}")
    return 1 if bad else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__)
        sys.exit(2)
    sys.exit(main(sys.argv[1], sys.argv[2]))
