#!/usr/bin/env python3
"""Splits the failed planning calls of an mrnav-experiment output directory into those of
robots still on their way and those of robots that had already reached their goal (call time
>= the robot's navigation duration in robots.csv).

    failures_after_arrival.py OUT_DIR [OUT_DIR ...]
"""
import csv
import os
import sys


def split(directory):
    arrival = {}
    with open(os.path.join(directory, "robots.csv"), newline="") as f:
        for row in csv.DictReader(f):
            if row["reached_goal"] == "1" and row["navigation_duration_s"] not in ("", "NA"):
                arrival[(row["run"], row["robot"])] = float(row["navigation_duration_s"])
    total = 0
    after = 0
    with open(os.path.join(directory, "failures.csv"), newline="") as f:
        for row in csv.DictReader(f):
            total += 1
            t = arrival.get((row["run"], row["robot"]))
            if t is not None and float(row["t"]) >= t - 1e-9:
                after += 1
    return total, after


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    for directory in argv[1:]:
        try:
            total, after = split(directory)
        except (OSError, KeyError, ValueError) as e:
            print(f"failures_after_arrival.py: {directory}: {e}", file=sys.stderr)
            return 2
        print(f"{directory}: {total} failed calls, {total - after} before the robot's arrival, "
              f"{after} after it")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
