#!/usr/bin/env python3
"""Tables 6.16 and 6.17 (Sec. 6.4.3) from a reproduce_dream.sh output directory.

Usage: dream_tables.py OUT_DIR

Reads OUT_DIR/exp<K>_<planner>/summary.json (key `table6`, the nine metrics of Sec. 6.4.1.3)
and prints Markdown tables with the dissertation's rows ("text") beside ours ("lab"). RMADER
has no implementation here: its rows are the text's only. Missing lab rows are left out.
"""
import json
import os
import sys

COLUMNS = ["succ_rate", "coll_rate", "deadl_rate", "s_coll_rate", "d_coll_rate", "t_coll_rate",
           "avg_nav_dur_s", "pl_fail_rate", "avg_pl_dur_ms"]
HEADER = ["succ. rate", "coll. rate", "deadl. rate", "s. coll. rate", "d. coll. rate",
          "t. coll. rate", "avg. nav. dur. [s]", "pl. fail rate", "avg. pl. dur. [ms]"]

# Experiment -> (rho, #D, #R); Tables 6.16 and 6.17.
EXPERIMENTS = {93: (0.0, 15, 1), 94: (0.1, 15, 1), 95: (0.2, 15, 1), 96: (0.2, 25, 1),
               97: (0.2, 50, 1), 98: (0.3, 50, 1), 99: (0.2, 25, 16), 100: (0.2, 25, 32),
               101: (0.3, 25, 16), 102: (0.3, 25, 32), 103: (0.3, 50, 16), 104: (0.3, 50, 32)}

# The dissertation's rows (Tables 6.16 and 6.17), in COLUMNS order; "<0.001" kept as text.
TEXT = {
    93: {"SBC": "0.992 0.008 0.000 0.000 0.008 0.000 33.96 0.001 0.26",
         "RMADER": "0.960 0.036 0.008 0.000 0.036 0.000 25.31 0.100 19.24",
         "RLSS": "0.776 0.224 0.012 0.000 0.224 0.000 26.80 0.052 6.69",
         "DREAM": "0.984 0.016 0.000 0.000 0.016 0.000 26.67 0.008 13.93"},
    94: {"SBC": "0.352 0.648 0.236 0.648 0.004 0.000 34.46 0.006 0.73",
         "RMADER": "0.756 0.096 0.212 0.000 0.096 0.000 38.17 0.313 341.14",
         "RLSS": "0.816 0.184 0.008 0.000 0.184 0.000 27.26 0.034 28.37",
         "DREAM": "0.984 0.016 0.000 0.000 0.016 0.000 27.47 0.025 21.09"},
    95: {"SBC": "0.072 0.928 0.564 0.928 0.044 0.000 35.25 0.011 1.47",
         "RMADER": "0.456 0.204 0.516 0.000 0.204 0.000 49.74 0.470 769.83",
         "RLSS": "0.780 0.204 0.036 0.000 0.204 0.000 28.36 0.088 48.07",
         "DREAM": "0.988 0.012 0.000 0.000 0.012 0.000 28.31 0.043 25.56"},
    96: {"SBC": "0.080 0.920 0.560 0.920 0.068 0.000 37.09 0.019 1.47",
         "RMADER": "0.400 0.264 0.568 0.000 0.264 0.000 50.77 0.535 751.45",
         "RLSS": "0.752 0.228 0.044 0.000 0.228 0.000 28.66 0.095 35.59",
         "DREAM": "0.956 0.040 0.008 0.000 0.040 0.000 28.28 0.059 31.54"},
    97: {"SBC": "0.056 0.944 0.556 0.944 0.144 0.000 42.23 0.032 1.42",
         "RMADER": "0.116 0.632 0.844 0.000 0.632 0.000 49.79 0.755 890.89",
         "RLSS": "0.536 0.448 0.064 0.000 0.448 0.000 29.33 0.151 52.93",
         "DREAM": "0.900 0.100 0.008 0.000 0.100 0.000 28.46 0.073 47.02"},
    98: {"SBC": "0.008 0.992 0.788 0.992 0.212 0.000 48.75 0.041 1.92",
         "RMADER": "0.092 0.536 0.904 0.000 0.536 0.000 56.68 0.745 1217.24",
         "RLSS": "0.536 0.436 0.160 0.000 0.436 0.000 31.28 0.237 171.81",
         "DREAM": "0.884 0.116 0.000 0.000 0.116 0.000 30.25 0.080 48.10"},
    99: {"SBC": "0.059 0.941 0.483 0.941 0.126 0.004 38.82 0.021 1.58",
         "RMADER": "0.116 0.551 0.870 0.000 0.551 0.001 60.90 0.932 813.71",
         "RLSS": "0.488 0.508 0.039 0.000 0.428 0.134 34.95 0.259 97.78",
         "DREAM": "0.960 0.036 0.005 0.003 0.035 0.000 40.77 0.014 123.68"},
    100: {"SBC": "0.061 0.938 0.450 0.937 0.121 0.003 39.13 0.018 1.62",
          "RMADER": "0.112 0.520 0.868 <0.001 0.514 0.008 62.82 0.923 912.37",
          "RLSS": "0.471 0.521 0.059 0.000 0.373 0.225 35.53 0.354 90.16",
          "DREAM": "0.841 0.097 0.069 0.006 0.074 0.026 60.31 0.014 185.87"},
    101: {"SBC": "0.006 0.994 0.691 0.994 0.184 0.001 42.68 0.028 1.78",
          "RMADER": "0.054 0.534 0.935 0.000 0.533 0.003 68.67 0.952 1457.58",
          "RLSS": "0.591 0.396 0.056 0.000 0.332 0.093 38.47 0.324 300.33",
          "DREAM": "0.941 0.051 0.011 0.005 0.044 0.003 42.53 0.020 120.33"},
    102: {"SBC": "0.006 0.993 0.669 0.993 0.191 0.006 40.40 0.031 1.79",
          "RMADER": "0.027 0.449 0.973 0.000 0.449 0.004 64.90 0.934 1675.96",
          "RLSS": "0.503 0.486 0.064 0.000 0.343 0.209 39.10 0.440 282.33",
          "DREAM": "0.782 0.108 0.127 0.014 0.081 0.025 58.04 0.019 178.71"},
    103: {"SBC": "0.006 0.994 0.636 0.993 0.318 0.003 47.60 0.046 1.96",
          "RMADER": "0.042 0.726 0.959 0.000 0.726 0.000 58.19 0.937 1396.72",
          "RLSS": "0.402 0.592 0.073 0.000 0.533 0.116 39.15 0.375 354.34",
          "DREAM": "0.864 0.128 0.012 0.006 0.122 0.008 43.30 0.023 128.87"},
    104: {"SBC": "0.006 0.993 0.646 0.992 0.348 0.011 44.82 0.050 2.01",
          "RMADER": "0.047 0.516 0.938 0.000 0.516 0.000 63.68 0.909 1086.02",
          "RLSS": "0.357 0.634 0.098 0.000 0.540 0.197 39.77 0.475 325.69",
          "DREAM": "0.712 0.216 0.093 0.018 0.183 0.046 59.46 0.028 189.06"},
}
PLANNERS = [("SBC", "sbc"), ("RMADER", None), ("RLSS", "rlss"), ("DREAM", "dream")]


def fmt(value, column):
    if value is None:
        return "NA"
    digits = 2 if column in ("avg_nav_dur_s", "avg_pl_dur_ms") else 3
    return f"{value:.{digits}f}"


def lab_row(out_dir, experiment, planner):
    path = os.path.join(out_dir, f"exp{experiment}_{planner}", "summary.json")
    if not os.path.isfile(path):
        return None
    with open(path, encoding="utf-8") as f:
        summary = json.load(f)
    row = summary.get("table6")
    if row is None:
        raise SystemExit(f"dream_tables.py: {path} has no 'table6' key")
    return [fmt(row[c], c) for c in COLUMNS], summary.get("runs")


def table(out_dir, experiments, title):
    multi = EXPERIMENTS[experiments[0]][2] > 1
    lines = [f"### {title}", ""]
    head = ["Exp. #", "ρ", "#D"] + (["#R"] if multi else []) + ["Alg.", "source", "runs"] + HEADER
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|" + "---|" * len(head))
    for k in experiments:
        rho, dyn, robots = EXPERIMENTS[k]
        lead = [str(k), f"{rho:.1f}", str(dyn)] + ([str(robots)] if multi else [])
        for label, planner in PLANNERS:
            lines.append("| " + " | ".join(lead + [label, "text", "250" if robots == 1 else "100"]
                                           + TEXT[k][label].split()) + " |")
            if planner is None:
                continue
            lab = lab_row(out_dir, k, planner)
            if lab is not None:
                values, runs = lab
                lines.append("| " + " | ".join(lead + [label, "lab", str(runs)] + values) + " |")
    lines.append("")
    return lines


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    out_dir = argv[1]
    if not os.path.isdir(out_dir):
        print(f"dream_tables.py: no directory '{out_dir}'", file=sys.stderr)
        return 2
    lines = table(out_dir, [93, 94, 95, 96, 97, 98], "Table 6.16: single robot")
    lines += table(out_dir, [99, 100, 101, 102, 103, 104],
                   "Table 6.17: multiple robots (δ = 1 s, κ = 0.25)")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
