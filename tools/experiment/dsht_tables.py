#!/usr/bin/env python3
"""Tables 5.1 and 5.2 from the summary.json files written by reproduce_dsht.sh, with the
dissertation's values beside the lab's (means over runs; # Coll. = robots in at least one
collision, # Deadlocks = robots that did not reach their goal, of which synchronization-induced
in parentheses, Sec. 5.6.4)."""

import argparse
import json
import math
import os

# Table 5.1 (5 runs per cell): collisions, deadlocks, goal reaching.
TEXT_51 = {
    "bvc": {"2hz": (0, 0, 4), "1hz": (2, 0.4, 3.6), "05hz": (2.4, 2.2, 1.8)},
    "async_bvc": {"2hz": (0, 0, 4), "1hz": (0, 0, 4), "05hz": (0, 0, 4)},
}
# Table 5.2 (AsyncBVC, 1 Hz): mean delay, drop probability, coll., deadlocks, goal, makespan.
TEXT_52 = [
    ("0", 0, 0, 0, 4, "20.82"), ("1 s", 0, 0, 0, 4, "25.57"), ("1 s", 0.1, 0, 0, 4, "26.68"),
    ("2 s", 0.1, 0, 0, 4, "28.31"), ("2 s", 0.2, 0, 0, 4, "28.92"),
    ("10 s", 0.2, 0, 0, 4, "40.88"), ("10 s", 0.5, 0, 0, 4, "48.04"),
    ("10 s", 0.75, 0, 0, 4, "92.26"), ("-", 1.0, 0, 4, 0, "inf"),
]
LABEL = {"bvc": "BVC", "async_bvc": "AsyncBVC", "async_rlss": "async RLSS"}


def load(root, name):
    path = os.path.join(root, name, "summary.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def mean(s, key):
    v = s["table5"][key]["mean"]
    return float("nan") if v is None else v


def fmt(v, digits=2):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "NA"
    return f"{v:.{digits}f}"


def lab_cells(s):
    if s is None:
        return ["not run"] * 4
    return [fmt(mean(s, "collisions")),
            f"{fmt(mean(s, 'deadlocks'))} ({fmt(mean(s, 'sync_deadlocks'))})",
            fmt(mean(s, "goal_reaching")), str(s["runs"])]


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("root")
    ap.add_argument("--bound", default="3")
    args = ap.parse_args()
    out = ["## Table 5.1: planning start/end time mismatch (clean link)", "",
           "| Freq. | Algorithm | # Coll. (text) | # Coll. (lab) | # Deadlocks (text) | "
           "# Deadlocks (lab, sync-induced) | # Goal Reaching (text) | # Goal Reaching (lab) "
           "| runs |", "|---|---|---|---|---|---|---|---|---|"]
    for f, label in (("2hz", "2 Hz"), ("1hz", "1 Hz"), ("05hz", "0.5 Hz")):
        for p in ("bvc", "async_bvc", "async_rlss"):
            s = load(args.root, f"t51_{f}_{p}")
            text = TEXT_51.get(p, {}).get(f)
            t = [str(x) for x in text] if text else ["-", "-", "-"]
            c = lab_cells(s)
            out.append(f"| {label} | {LABEL[p]} | {t[0]} | {c[0]} | {t[1]} | {c[1]} | {t[2]} | "
                       f"{c[2]} | {c[3]} |")
    out += ["", "## Table 5.2: best-effort medium, planning at 1 Hz", "",
            "| # | 1/alpha | beta | Algorithm | # Coll. (text / lab) | # Deadlocks (text / lab) "
            "| # Goal (text / lab) | Makespan [s] (text / lab) | runs |",
            "|---|---|---|---|---|---|---|---|---|"]
    rows = [(f"exp{k}", str(k), TEXT_52[k - 1]) for k in range(1, 10)]
    rows.append(("exp9_bound", f"9, U = {args.bound} s", ("-", 1.0, "-", "-", "-", "-")))
    for name, label, text in rows:
        for p in ("async_bvc", "async_rlss"):
            s = load(args.root, f"t52_{name}_{p}")
            c = lab_cells(s)
            text_alg = text if p == "async_bvc" else ("-",) * 6
            make = "NA" if s is None else fmt(mean(s, "makespan_s"))
            out.append(f"| {label} | {text[0]} | {text[1]} | {LABEL[p]} | {text_alg[2]} / {c[0]} "
                       f"| {text_alg[3]} / {c[1]} | {text_alg[4]} / {c[2]} | "
                       f"{text_alg[5]} / {make} | {c[3]} |")
    print("\n".join(out))


if __name__ == "__main__":
    main()
