#!/usr/bin/env python3
"""Markdown tables of stack runs for docs/stack.md: end-to-end latency per topic (from runs made
with deploy/launch.sh --trace), the control loop's odometry -> motor command latency (rigid-body
runs) and CPU / peak RSS per process, read from each run's summary.json.

  tools/report/stack_figures.py LABEL=RUN_DIR [LABEL=RUN_DIR ...]
"""

import json
import sys
from pathlib import Path

TOPICS = ["mrnav/odometry", "mrnav/reference_trajectory"]


def main(argv):
    runs = []
    for arg in argv:
        label, _, path = arg.partition("=")
        summary = json.loads((Path(path) / "summary.json").read_text())
        runs.append((label, summary))
    if not runs:
        print(__doc__, file=sys.stderr)
        return 2
    print("| run | topic | published | delivered | p50 [ms] | p99 [ms] | max [ms] |")
    print("|---|---|---|---|---|---|---|")
    for label, s in runs:
        for topic in TOPICS:
            lat = s["stack"]["latency"].get(topic)
            if not lat or not lat.get("count"):
                continue
            print(f"| {label} | {topic} | {lat['published']} | {lat['delivered']} | {lat['p50_ms']:.3f} | "
                  f"{lat['p99_ms']:.3f} | {lat['max_ms']:.3f} |")
    control = [(label, s["stack"]["latency"].get("odometry_to_motor_speeds")) for label, s in runs]
    control = [(label, lat) for label, lat in control if lat and lat.get("count")]
    if control:
        print()
        print("| run | motor commands | paired with their odometry | p50 [ms] | p90 [ms] | p99 [ms] | max [ms] |")
        print("|---|---|---|---|---|---|---|")
        for label, lat in control:
            print(f"| {label} | {lat['motor_commands']} | {lat['count']} | {lat['p50_ms']:.3f} | {lat['p90_ms']:.3f} | "
                  f"{lat['p99_ms']:.3f} | {lat['max_ms']:.3f} |")
    print()
    print("| run | process | count | CPU [s] (mean) | CPU [% of run wall time] (mean) | peak RSS [MB] (max) |")
    print("|---|---|---|---|---|---|")
    for label, s in runs:
        wall = s.get("wall_time_s") or 0.0
        by_process = {}
        for p in s["stack"]["processes"] or []:
            by_process.setdefault(p["process"], []).append(p)
        for name, ps in sorted(by_process.items()):
            cpu = sum(p["cpu_s"] for p in ps) / len(ps)
            rss = max(p["rss_peak_kb"] for p in ps) / 1024.0
            share = 100.0 * cpu / wall if wall > 0 else float("nan")
            print(f"| {label} | {name} | {len(ps)} | {cpu:.2f} | {share:.1f} | {rss:.1f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
