#!/usr/bin/env python3
"""Stack mode of tools/experiment/reproduce_dsht.sh (--stack): runs the rows of Tables 5.1 and
5.2 (Sec. 5.6.5-5.6.6) in the multi-process stack with deploy/launch.sh, one run at a time, and
writes OUT/stack_tables.md (colliding robots, deadlocked robots, robots at goal, makespan,
planning time per row, means over the runs) from every run's summary.json.

  reproduce_dsht.sh --stack [--out DIR] [--runs N] [--first-seed S] [--only LIST]
                            [--planners LIST] [--bound U] [--wall S] [--tables-only]

  --out DIR         output root (default out/dsht_stack); OUT/<row>_<planner>/seed_<s>/ per run
  --runs N          runs per row, seeds S .. S+N-1 (default 5, as the dissertation)
  --first-seed S    first seed (default 0)
  --only LIST       comma-separated subset of t51_2hz, t51_1hz, t51_05hz, exp1..exp9, exp9_bound
  --planners LIST   subset of bvc, async_bvc, async_rlss (default bvc,async_bvc; BVC runs only
                    the Table 5.1 rows; the text has no async RLSS rows, its text column is "-")
  --bound U         U [s] of the exp9_bound row (simulation.dsht.max_success_interval, default 3)
  --wall S          wall-time limit of one run [s] (launch.sh --duration; default per row: 90 s,
                    140 s for exp6-exp7, 200 s for exp8, 60 s for exp9); a run that reaches it ends with its robots
                    where they are (deadlocked robots count as such)
  --tables-only     only rebuild the table from the runs already in OUT

A run whose summary.json exists is not run again. The planner and U of a row are set in a copy
of the row's scenario in the run directory (planner.name, simulation.dsht.max_success_interval);
everything else is the file in deploy/scenarios/dsht/. Every run: --transport udp, --link the
row's profile (deploy/qos/link_table5_2.xml, clean for row 1 and Table 5.1), --seed s.
"""

import argparse
import json
import math
import subprocess
import sys
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[2]
SCENARIOS = REPO / "deploy" / "scenarios" / "dsht"

# name -> (scenario file, link, text rows {planner: (coll, deadlocks, goal, makespan)})
ROWS = {
    "t51_2hz": ("table5_1_2hz.yaml", "clean", {"bvc": (0, 0, 4, None), "async_bvc": (0, 0, 4, None)}),
    "t51_1hz": ("table5_1_1hz.yaml", "clean", {"bvc": (2, 0.4, 3.6, None), "async_bvc": (0, 0, 4, None)}),
    "t51_05hz": ("table5_1_05hz.yaml", "clean", {"bvc": (2.4, 2.2, 1.8, None), "async_bvc": (0, 0, 4, None)}),
    "exp1": ("table5_2_exp1.yaml", "clean", {"async_bvc": (0, 0, 4, 20.82)}),
    "exp2": ("table5_2_exp2.yaml", "mrnav_link_t52_exp2", {"async_bvc": (0, 0, 4, 25.57)}),
    "exp3": ("table5_2_exp3.yaml", "mrnav_link_t52_exp3", {"async_bvc": (0, 0, 4, 26.68)}),
    "exp4": ("table5_2_exp4.yaml", "mrnav_link_t52_exp4", {"async_bvc": (0, 0, 4, 28.31)}),
    "exp5": ("table5_2_exp5.yaml", "mrnav_link_t52_exp5", {"async_bvc": (0, 0, 4, 28.92)}),
    "exp6": ("table5_2_exp6.yaml", "mrnav_link_t52_exp6", {"async_bvc": (0, 0, 4, 40.88)}),
    "exp7": ("table5_2_exp7.yaml", "mrnav_link_t52_exp7", {"async_bvc": (0, 0, 4, 48.04)}),
    "exp8": ("table5_2_exp8.yaml", "mrnav_link_t52_exp8", {"async_bvc": (0, 0, 4, 92.26)}),
    "exp9": ("table5_2_exp9.yaml", "mrnav_link_t52_exp9", {"async_bvc": (0, 4, 0, math.inf)}),
    "exp9_bound": ("table5_2_exp9.yaml", "mrnav_link_t52_exp9", {"async_bvc": (None, None, None, None)}),
}
ORDER = list(ROWS)
PLANNERS = {"bvc": "BVC", "async_bvc": "AsyncBVC", "async_rlss": "async RLSS"}
WALL_S = {"exp6": 140.0, "exp7": 140.0, "exp8": 200.0, "exp9": 60.0}  # default 90 s


def parse(argv):
    p = argparse.ArgumentParser(prog="reproduce_dsht.sh --stack", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default=str(REPO / "out" / "dsht_stack"))
    p.add_argument("--runs", type=int, default=5)
    p.add_argument("--first-seed", type=int, default=0)
    p.add_argument("--only", default=",".join(ORDER))
    p.add_argument("--planners", default="bvc,async_bvc")
    p.add_argument("--bound", type=float, default=3.0)
    p.add_argument("--wall", type=float, default=0.0)
    p.add_argument("--tables-only", action="store_true")
    a = p.parse_args(argv)
    a.only = [r for r in a.only.split(",") if r]
    a.planners = [x for x in a.planners.split(",") if x]
    bad = [r for r in a.only if r not in ROWS] + [x for x in a.planners if x not in PLANNERS]
    if bad or a.runs < 1 or a.bound <= 0.0 or a.wall < 0.0:
        p.error(f"bad --only/--planners entries {bad} or --runs/--bound/--wall out of range")
    return a


def jobs(a):
    """(row, planner) pairs in table order."""
    for row in ORDER:
        if row not in a.only:
            continue
        for planner in PLANNERS:
            if planner in a.planners and (planner == "async_rlss" or planner in ROWS[row][2]):
                yield row, planner


def scenario_copy(row, planner, bound, run_dir):
    data = yaml.safe_load((SCENARIOS / ROWS[row][0]).read_text())
    data["planner"]["name"] = planner
    if row == "exp9_bound":
        data["simulation"]["dsht"]["max_success_interval"] = bound
    path = run_dir / "scenario.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def run_one(a, row, planner, seed, run_dir):
    run_dir.mkdir(parents=True, exist_ok=True)
    scenario = scenario_copy(row, planner, a.bound, run_dir)
    wall = a.wall or WALL_S.get(row, 90.0)
    cmd = [str(REPO / "deploy" / "launch.sh"), str(scenario), "--transport", "udp", "--link", ROWS[row][1],
           "--seed", str(seed), "--duration", str(wall), "--out", str(run_dir)]
    print(f"== {row} {planner} seed {seed}: {' '.join(cmd[1:])}", file=sys.stderr, flush=True)
    with open(run_dir / "launch.log", "wb") as log:
        rc = subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT)
    if rc != 0:
        print(f"   launch.sh exit {rc}: see {run_dir}/launch.log", file=sys.stderr, flush=True)


def mean(values):
    values = [v for v in values if v is not None]
    return sum(values) / len(values) if values else None


def fmt(v, digits=1):
    if v is None:
        return "-"
    if isinstance(v, float) and math.isinf(v):
        return "inf"
    return f"{v:.{digits}f}" if isinstance(v, float) and not float(v).is_integer() else f"{v:g}"


def start_infeasible(run_dir, summary):
    """Deadlocked robots whose final position already violates a robot-robot plane of their
    planner (sphere centres closer than twice the planner's robot radius: no buffered Voronoi
    cell contains the sphere): the synchronization-induced deadlocks of Sec. 5.6.4. The stack's
    report cannot count them as the lab does (it does not see when each plan failed), so they
    are read off the final positions."""
    scenario = yaml.safe_load((run_dir / "scenario.yaml").read_text())
    radius = scenario["planner"].get(summary["planner"], {}).get("robot_radius")
    if radius is None:  # a planner without a sphere model (async RLSS plans with the robot's box)
        return None
    robots = summary["per_robot"]
    count = 0
    for i, r in enumerate(robots):
        if not r["deadlocked"]:
            continue
        p = r["final_position"]
        if any(math.dist(p, o["final_position"]) < 2.0 * radius for j, o in enumerate(robots) if j != i):
            count += 1
    return count


def row_stats(run_dirs):
    runs = []
    for d in run_dirs:
        f = d / "summary.json"
        if not f.is_file():
            continue
        s = json.loads(f.read_text())
        launch = json.loads((d / "launch.json").read_text()) if (d / "launch.json").is_file() else {}
        planners = s.get("stack", {}).get("planners", {})
        runs.append({
            "coll": s["colliding_robots"], "dead": s["deadlocked_robots"], "sync": start_infeasible(d, s),
            "goal": s["reached_robots"],
            "makespan": s["makespan_s"] if s["reached_robots"] == s["robots"] else math.inf,
            "ms": s["avg_planning_ms"], "p99": s.get("p99_planning_ms"),
            "holds": sum(p.get("dsht_holds", 0) for p in planners.values()),
            "late": sum(p.get("late_plans", 0) for p in planners.values()),
            "violations": sum(p.get("dsht_bound_violations", 0) for p in planners.values()),
            "sent": sum(p.get("signals_sent", 0) for p in planners.values()),
            "received": sum(p.get("signals_received", 0) for p in planners.values()),
            "end": s.get("stack", {}).get("world", {}).get("end_reason"),
            "status": launch.get("status"),
        })
    return runs


def table(a):
    lines = ["| row | algorithm | link | runs | # Coll. text / stack | # Deadlocks text / stack (sync) | "
             "# Goal text / stack | makespan text / stack [s] | ms per plan (p99) | signals recv. / sent | "
             "DSHT holds | late plans | ends |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for row, planner in jobs(a):
        d = Path(a.out) / f"{row}_{planner}"
        runs = row_stats(sorted(d.glob("seed_*")))
        text = ROWS[row][2].get(planner, (None, None, None, None))
        label = PLANNERS[planner]
        if row == "exp9_bound":
            label += f", U = {a.bound:g} s"
        if not runs:
            lines.append(f"| {row} | {label} | {ROWS[row][1]} | 0 | not run | | | | | | | | |")
            continue
        finite = [r["makespan"] for r in runs if not math.isinf(r["makespan"])]
        span = "inf" if len(finite) < len(runs) and not finite else fmt(mean(finite), 2)
        if finite and len(finite) < len(runs):
            span += f" ({len(finite)} of {len(runs)} runs)"
        ends = {}
        for r in runs:
            key = f"{r['end']}/{r['status']}"
            ends[key] = ends.get(key, 0) + 1
        bound = (f"; U violations {sum(r['violations'] for r in runs)}" if row == "exp9_bound" else "")
        # BVC's signals only report successes (no DSHT): nobody receives them.
        signals = (f"{sum(r['received'] for r in runs)} / {sum(r['sent'] for r in runs)}"
                   if planner != "bvc" else "-")
        lines.append(
            f"| {row} | {label} | {ROWS[row][1]} | {len(runs)} | {fmt(text[0])} / {fmt(mean(r['coll'] for r in runs))} | "
            f"{fmt(text[1])} / {fmt(mean(r['dead'] for r in runs))} ({fmt(mean(r['sync'] for r in runs))}) | "
            f"{fmt(text[2])} / {fmt(mean(r['goal'] for r in runs))} | {fmt(text[3], 2)} / {span} | "
            f"{fmt(mean(r['ms'] for r in runs), 1)} ({fmt(max(r['p99'] or 0 for r in runs), 0)}) | "
            f"{signals} | {sum(r['holds'] for r in runs)} | {sum(r['late'] for r in runs)} | "
            f"{', '.join(f'{k} x{v}' for k, v in sorted(ends.items()))}{bound} |")
    return "\n".join(lines) + "\n"


def main(argv):
    a = parse(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    if not a.tables_only:
        for row, planner in jobs(a):
            for seed in range(a.first_seed, a.first_seed + a.runs):
                run_dir = out / f"{row}_{planner}" / f"seed_{seed}"
                if (run_dir / "summary.json").is_file():
                    continue
                run_one(a, row, planner, seed, run_dir)
    (out / "stack_tables.md").write_text(table(a))
    print(f"reproduce_dsht.sh --stack: table in {out / 'stack_tables.md'}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
