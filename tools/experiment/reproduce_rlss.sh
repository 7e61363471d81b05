#!/usr/bin/env bash
# Runs the RLSS reproduction of Tables 4.2 and 4.3 with the batch lab and writes the tables of
# docs/results/rlss.md (our rows beside the dissertation's) to OUT/tables.md.
#
#   tools/experiment/reproduce_rlss.sh [--out DIR] [--ablation-runs N] [--jobs J] [--only LIST]
#                                      [--bin PATH] [--seed S] [--runs N] [--set KEY=VALUE ...]
#
#   --out DIR            output root (default out/rlss); one sub-directory per experiment
#   --ablation-runs N    maze seeds per Table 4.2 variant (default 10, as in the dissertation)
#   --jobs J             worker threads per experiment (default 2)
#   --only LIST          comma-separated subset of: exp1..exp10, ebvc (all ten eBVC rows) or
#                        exp1_ebvc..exp10_ebvc, ablation (all four variants) or ablation_full,
#                        ablation_no_pref, ablation_no_prepend, ablation_neither (default all)
#   --bin PATH           mrnav-experiment to run (default build/bin/mrnav-experiment; a copy
#                        lets you rebuild while a long reproduction runs)
#   --seed S             first seed of every Table 4.3 run (default: the scenario's; seeds not
#                        used in tuning measure the defaults on unseen cases)
#   --runs N             runs (seeds S..S+N-1) per Table 4.3 experiment (default 1)
#   --set KEY=VALUE      scenario override passed to every run (repeatable), e.g.
#                        --set planner.rlss.preset=dissertation for the published algorithm
#
# Needs build/bin/mrnav-experiment (./tests/run.sh or ./deploy/demo.sh builds it). Table 4.3
# (RLSS and eBVC) takes about 35 min on a 2-core machine; the ablation's maze runs take 4-12
# min each, so its default 40 runs take hours (--ablation-runs 2 for a short version). Every
# experiment prints its own progress lines.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."

out="out/rlss"
bin=build/bin/mrnav-experiment
ablation_runs=10
jobs=2
only="exp1,exp2,exp3,exp4,exp5,exp6,exp7,exp8,exp9,exp10,ebvc,ablation"
sets=()
table_flags=()
while [ $# -gt 0 ]; do
  case "$1" in
    --out|--ablation-runs|--jobs|--only|--bin|--set|--seed|--runs)
      if [ $# -lt 2 ]; then
        echo "reproduce_rlss.sh: $1 needs a value (see --help)" >&2
        exit 2
      fi ;;
  esac
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --ablation-runs) ablation_runs="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --bin) bin="$2"; shift 2 ;;
    --set) sets+=(--set "$2"); shift 2 ;;
    --seed) table_flags+=(--seed "$2"); shift 2 ;;
    --runs) table_flags+=(--runs "$2"); shift 2 ;;
    -h|--help) sed -n 2,26p "$0"; exit 0 ;;
    *) echo "reproduce_rlss.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
case "$ablation_runs" in ''|*[!0-9]*|0) echo "reproduce_rlss.sh: --ablation-runs must be a positive integer" >&2; exit 2 ;; esac
if [ ! -x "$bin" ]; then
  echo "reproduce_rlss.sh: $bin not found; build first (./tests/run.sh or ./deploy/demo.sh)" >&2
  exit 2
fi
wanted() { case ",$only," in *",$1,"*) return 0 ;; *) return 1 ;; esac; }

run() {  # run NAME SCENARIO [flags...]
  local name="$1" scenario="$2"
  shift 2
  echo "== $name: $bin run $scenario --jobs $jobs --out $out/$name ${sets[*]} $*" >&2
  "$bin" run "$scenario" --jobs "$jobs" --out "$out/$name" --progress-interval 30 \
    ${sets[@]+"${sets[@]}"} "$@" >"$out/$name.log" 2>&1 ||
    { echo "reproduce_rlss.sh: $name failed, see $out/$name.log" >&2; exit 1; }
  tail -n 5 "$out/$name.log" >&2
}

mkdir -p "$out"
for k in 1 2 3 4 5 6 7 8 9 10; do
  if wanted "exp$k"; then
    run "exp$k" "deploy/scenarios/rlss/table4_3_exp$k.yaml" ${table_flags[@]+"${table_flags[@]}"}
  fi
  if wanted ebvc || wanted "exp${k}_ebvc"; then
    run "exp${k}_ebvc" "deploy/scenarios/rlss/table4_3_exp$k.yaml" --planner ebvc \
      ${table_flags[@]+"${table_flags[@]}"}
  fi
done
for v in full no_pref no_prepend neither; do
  if wanted ablation || wanted "ablation_$v"; then
    run "ablation_$v" "deploy/scenarios/rlss/table4_2_$v.yaml" --runs "$ablation_runs"
  fi
done
python="${MRNAV_PYTHON:-/usr/bin/python3}"
[ -x "$python" ] || python=python3
"$python" tools/experiment/rlss_tables.py "$out" >"$out/tables.md"
echo "reproduce_rlss.sh: tables in $out/tables.md" >&2
