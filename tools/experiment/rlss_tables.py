#!/usr/bin/env python3
"""Prints the Table 4.3 and Table 4.2 reproduction tables (markdown) from the summary.json files
that tools/experiment/reproduce_rlss.sh writes under OUT_DIR, beside the dissertation's values.

    rlss_tables.py OUT_DIR
"""
import json
import math
import os
import sys

# Table 4.3 (l. 2997-3080): (map, prior, continuity, RLSS row, eBVC row); a row is
# (deadlocks, colliding robots, avg. collision duration [s] or None, avg. nav. duration [s]
# or None, avg. computation time [ms]).
TABLE_4_3 = {
    1: ("empty", "empty", "velocity", (0, 0, None, 22.37, 107), (0, 0, None, 18.50, 106)),
    2: ("empty", "empty", "acceleration", (0, 0, None, 22.12, 110), (0, 0, None, 20.65, 161)),
    3: ("forest", "forest", "velocity", (0, 0, None, 23.11, 182), (10, 7, 0.53, 18.94, 387)),
    4: ("forest", "forest", "acceleration", (0, 0, None, 23.06, 147), (8, 13, 0.83, 21.24, 763)),
    5: ("forest", "empty", "velocity", (0, 0, None, 22.62, 192), (8, 24, 1.35, 18.54, 186)),
    6: ("forest", "empty", "acceleration", (0, 0, None, 22.72, 244), (11, 15, 0.71, 21.28, 970)),
    7: ("maze", "maze", "velocity", (0, 0, None, 25.09, 160), (21, 9, 0.67, 20.12, 145)),
    8: ("maze", "maze", "acceleration", (0, 0, None, 25.32, 170), (17, 13, 1.49, 23.80, 264)),
    9: ("maze", "empty", "velocity", (0, 0, None, 27.98, 410), (32, 0, None, None, 176)),
    10: ("maze", "empty", "acceleration", (0, 0, None, 32.04, 386), (30, 2, 3.26, 21.75, 407)),
}
# Table 4.2 (l. 2787-2800): fail rate "mean (std) / iterations mean (std)", collisions, nav.
TABLE_4_2 = {
    "full": ("RLSS", "0.89 (1.45) / 7904 (297)", "0 (0)", "24.68 (0.93)"),
    "no_pref": ("RLSS w/o pref. dist.", "4.78 (9.81) / 8194 (489)", "0.67 (1)", "25.58 (1.53)"),
    "no_prepend": ("RLSS w/o prepend", "1556 (120) / 12220 (538)", "6.78 (3.73)", "38.17 (1.68)"),
    "neither": ("RLSS with neither", "1569 (101) / 14778 (412)", "8.67 (2.87)", "46.16 (1.29)"),
}


def fmt(v, digits=2):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "NA"
    if isinstance(v, int):
        return str(v)
    return f"{v:.{digits}f}"


def load(out, name):
    path = os.path.join(out, name, "summary.json")
    if not os.path.exists(path):
        return None
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def ours(s):
    fails = f"{s['planning_failures']} / {s['planning_iterations']}"
    if s.get("planning_fallbacks"):
        fails += f" ({s['planning_fallbacks']} fallback)"
    return (s["deadlocked_robots"], s["colliding_robots"], s["avg_collision_duration_s"],
            s["avg_navigation_duration_reached_s"], s["avg_planning_ms"], s["p50_planning_ms"],
            s["p99_planning_ms"], fails, s["wall_time_s"])


def table43(out):
    lines = [
        "| Exp. | Map | Prior | Cont. | Algorithm | # Deadlocks | # Coll. Robots | Avg. Coll. Dur. [s]"
        " | Avg. Nav. Dur. [s] | Avg. Comp. [ms] | p50 / p99 [ms] | Fail rate | Wall [s] |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for k, (m, prior, cont, rlss, ebvc) in TABLE_4_3.items():
        for algo, paper, name in (("RLSS", rlss, f"exp{k}"), ("eBVC", ebvc, f"exp{k}_ebvc")):
            head = f"| {k} | {m} | {prior} | {cont} |"
            lines.append(f"{head} {algo} (dissertation) | {paper[0]} | {paper[1]} | {fmt(paper[2])}"
                         f" | {fmt(paper[3])} | {paper[4]} | – | – | – |")
            s = load(out, name)
            if s is None:
                lines.append(f"{head} {algo} (MRNAV) | not run | | | | | | | |")
                continue
            d, c, cd, nav, avg, p50, p99, fails, wall = ours(s)
            lines.append(f"{head} **{algo} (MRNAV)** | {d} | {c} | {fmt(cd)} | {fmt(nav)} |"
                         f" {fmt(avg, 1)} | {fmt(p50, 1)} / {fmt(p99, 1)} | {fails} | {fmt(wall, 0)} |")
    return "\n".join(lines)


def table42(out):
    lines = [
        "| Variant | Fail rate (dissertation) | Fail rate (MRNAV) | # Coll. (dissertation) | # Coll."
        " robots (MRNAV) | Avg. Nav. Dur. [s] (dissertation) | Avg. Nav. Dur. [s] (MRNAV) |",
        "|---|---|---|---|---|---|---|",
    ]
    for key, (label, fail, coll, nav) in TABLE_4_2.items():
        s = load(out, f"ablation_{key}")
        if s is None:
            lines.append(f"| {label} | {fail} | not run | {coll} | | {nav} | |")
            continue
        st = s["per_run_stats"]

        def ms(name, digits=2):
            v = st.get(name)
            if not isinstance(v, dict):
                return "NA"
            return f"{fmt(v.get('mean'), digits)} ({fmt(v.get('std'), digits)})"

        ours_fail = f"{ms('planning_failures')} / {ms('planning_iterations', 0)}"
        runs = f"{s['runs']} run" + ("" if s["runs"] == 1 else "s")
        lines.append(f"| {label} | {fail} | {ours_fail} ({runs}) | {coll} |"
                     f" {ms('colliding_robots')} | {nav} | {ms('avg_navigation_duration_reached_s')} |")
    return "\n".join(lines)


def main():
    if len(sys.argv) != 2 or not os.path.isdir(sys.argv[1]):
        print(__doc__, file=sys.stderr)
        return 2
    out = sys.argv[1]
    print("## Table 4.3\n")
    print(table43(out))
    print("\n## Table 4.2 (ablation, maze)\n")
    print(table42(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
