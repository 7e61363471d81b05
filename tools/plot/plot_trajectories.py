#!/usr/bin/env python3
"""Plot executed trajectories of one run over its obstacle map, from above and from the side
(as in Fig. 4.8 of the dissertation), from the files `mrnav-experiment run` writes.

Needs python3 with matplotlib (Debian: python3-matplotlib). Reads OUT_DIR/summary.json,
obstacles.csv, trajectories.csv, robots.csv and (with --desired) desired.csv.
"""

import argparse
import csv
import json
import os
import sys


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def load_run(out_dir, run, map_name):
    boxes = []
    for row in read_csv(os.path.join(out_dir, "obstacles.csv")):
        if int(row["run"]) == run and row["map"] == map_name:
            boxes.append(tuple(float(row[k]) for k in ("min_x", "min_y", "min_z", "max_x", "max_y", "max_z")))

    def tracks(file_name):
        result = {}
        path = os.path.join(out_dir, file_name)
        if not os.path.exists(path):
            return result
        for row in read_csv(path):
            if int(row["run"]) != run:
                continue
            result.setdefault(int(row["robot"]), []).append(
                (float(row["t"]), float(row["x"]), float(row["y"]), float(row["z"])))
        for samples in result.values():
            samples.sort()
        return result

    robots = [r for r in read_csv(os.path.join(out_dir, "robots.csv")) if int(r["run"]) == run]
    return boxes, tracks("trajectories.csv"), tracks("desired.csv"), robots


def draw_boxes(ax, boxes, axes, color):
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Rectangle

    a, b = axes
    patches = [Rectangle((box[a], box[b]), box[a + 3] - box[a], box[b + 3] - box[b]) for box in boxes]
    if patches:
        ax.add_collection(PatchCollection(patches, facecolor=color, edgecolor="none", alpha=0.35, zorder=1))


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("out_dir", help="output directory of mrnav-experiment run")
    parser.add_argument("--run", type=int, default=0, help="run index K (default 0)")
    parser.add_argument("-o", "--output", help="PNG file (default OUT_DIR/trajectories_run<K>.png)")
    parser.add_argument("--desired", action="store_true", help="also draw the desired trajectories (dashed)")
    parser.add_argument("--prior", action="store_true", help="draw the prior map instead of the real one")
    args = parser.parse_args(argv)

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("plot_trajectories.py: matplotlib is missing (Debian: apt-get install python3-matplotlib)",
              file=sys.stderr)
        return 1

    summary_path = os.path.join(args.out_dir, "summary.json")
    if not os.path.exists(summary_path):
        print(f"plot_trajectories.py: {summary_path} not found", file=sys.stderr)
        return 2
    with open(summary_path) as f:
        summary = json.load(f)
    if not 0 <= args.run < int(summary["runs"]):
        print(f"plot_trajectories.py: --run must be in [0, {summary['runs'] - 1}]", file=sys.stderr)
        return 2

    map_name = "prior" if args.prior else "obstacles"
    boxes, executed, desired, robots = load_run(args.out_dir, args.run, map_name)
    if args.prior and not boxes:
        boxes, _, _, _ = load_run(args.out_dir, args.run, "obstacles")
    lo = summary["workspace"]["min"]
    hi = summary["workspace"]["max"]

    fig, (top, side) = plt.subplots(
        2, 1, figsize=(8, 11), gridspec_kw={"height_ratios": [3, 1]})
    count = max(1, len(robots))
    palette = plt.get_cmap("tab10" if count <= 10 else "hsv")

    def cmap(fraction):
        return palette(fraction * count % 10 / 10.0 + 0.05) if count <= 10 else palette(fraction * count / (count + 1))

    for ax, (a, b), labels in ((top, (0, 1), ("x [m]", "y [m]")), (side, (0, 2), ("x [m]", "z [m]"))):
        draw_boxes(ax, boxes, (a, b), "0.3")
        for robot in sorted(executed):
            color = cmap(robot / count)
            samples = executed[robot]
            ax.plot([s[1 + a] for s in samples], [s[1 + b] for s in samples], color=color, linewidth=0.9, zorder=3)
            if args.desired and robot in desired:
                d = desired[robot]
                ax.plot([s[1 + a] for s in d], [s[1 + b] for s in d], color=color, linewidth=0.6,
                        linestyle="--", zorder=2)
        for r in robots:
            color = cmap(int(r["robot"]) / count)
            start = [float(r["start_x"]), float(r["start_y"]), float(r["start_z"])]
            goal = [float(r["goal_x"]), float(r["goal_y"]), float(r["goal_z"])]
            ax.plot(start[a], start[b], "o", color=color, markersize=3, zorder=4)
            ax.plot(goal[a], goal[b], "x", color=color, markersize=4, zorder=4)
            if r["collided"] == "1":
                final = [float(r["final_x"]), float(r["final_y"]), float(r["final_z"])]
                ax.plot(final[a], final[b], "s", markerfacecolor="none", markeredgecolor="red", zorder=5)
        ax.set_xlim(lo[a], hi[a])
        ax.set_ylim(lo[b], hi[b])
        if ax is top:
            ax.set_aspect("equal")
        ax.set_xlabel(labels[0])
        ax.set_ylabel(labels[1])
    top.set_title(f"{summary['scenario']} ({summary['planner']}), run {args.run}: top view")
    side.set_title("side view")
    fig.tight_layout()
    output = args.output or os.path.join(args.out_dir, f"trajectories_run{args.run}.png")
    fig.savefig(output, dpi=150)
    print(output)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
