#!/usr/bin/env bash
# Runs the DSHT reproduction of Tables 5.1 and 5.2 with the batch lab and writes the tables of
# docs/results/dsht.md (lab rows beside the dissertation's) to OUT/tables.md.
#
#   tools/experiment/reproduce_dsht.sh [--out DIR] [--runs N] [--jobs J] [--only LIST]
#                                      [--planners LIST] [--bound U] [--seed S] [--bin PATH]
#
#   --out DIR        output root (default out/dsht); one sub-directory per row and planner
#   --runs N         seeds per row (default 100; the dissertation ran 5)
#   --jobs J         worker threads per experiment (default 2)
#   --only LIST      comma-separated subset of: t51_2hz, t51_1hz, t51_05hz, exp1..exp9, exp9_bound
#                    (default all)
#   --planners LIST  comma-separated subset of bvc, async_bvc, async_rlss (default all; BVC only
#                    runs the Table 5.1 rows, as in the text)
#   --bound U        U [s] of the exp9_bound row (all messages lost, bound set; default 3)
#   --seed S         base seed: run r uses seed S + r (default: the scenarios' seed, 0)
#   --bin PATH       mrnav-experiment to run (default build/bin/mrnav-experiment)
#
# Needs build/bin/mrnav-experiment. AsyncBVC rows with long delays carry hundreds of
# hyperplanes per plan: an exp8 run takes about 6 s of CPU with AsyncBVC and minutes with
# async RLSS.
#
#   tools/experiment/reproduce_dsht.sh --stack [--runs N] [--only LIST] [...]
#       the same rows in the multi-process stack with deploy/launch.sh, one run at a time
#       (tools/experiment/dsht_stack.py; its options: --stack --help)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."

# ---- stack mode (--stack): everything is in tools/experiment/dsht_stack.py ----
for arg in "$@"; do
  if [ "$arg" = "--stack" ]; then
    args=()
    for a in "$@"; do [ "$a" = "--stack" ] || args+=("$a"); done
    exec "${MRNAV_PYTHON:-python3}" tools/experiment/dsht_stack.py "${args[@]+"${args[@]}"}"
  fi
done
# ---- end of stack mode ----

out="out/dsht"
bin=build/bin/mrnav-experiment
runs=100
jobs=2
bound=3
seed=()
only="t51_2hz,t51_1hz,t51_05hz,exp1,exp2,exp3,exp4,exp5,exp6,exp7,exp8,exp9,exp9_bound"
planners="bvc,async_bvc,async_rlss"
while [ $# -gt 0 ]; do
  case "$1" in
    --out|--runs|--jobs|--only|--planners|--bound|--seed|--bin)
      if [ $# -lt 2 ]; then
        echo "reproduce_dsht.sh: $1 needs a value (see --help)" >&2
        exit 2
      fi ;;
  esac
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --planners) planners="$2"; shift 2 ;;
    --bound) bound="$2"; shift 2 ;;
    --seed) seed=(--seed "$2"); shift 2 ;;
    --bin) bin="$2"; shift 2 ;;
    -h|--help) sed -n 2,25p "$0"; exit 0 ;;
    *) echo "reproduce_dsht.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
case "$runs" in ''|*[!0-9]*|0) echo "reproduce_dsht.sh: --runs must be a positive integer" >&2; exit 2 ;; esac
if [ ! -x "$bin" ]; then
  echo "reproduce_dsht.sh: $bin not found; build first (./tests/run.sh or ./deploy/demo.sh)" >&2
  exit 2
fi
wanted() { case ",$only," in *",$1,"*) return 0 ;; *) return 1 ;; esac; }
planner_wanted() { case ",$planners," in *",$1,"*) return 0 ;; *) return 1 ;; esac; }
registered() { "$bin" run --help 2>/dev/null | grep -q "$1"; }

run() {  # run NAME SCENARIO PLANNER [flags...]
  local name="$1" scenario="$2" planner="$3"
  shift 3
  echo "== $name: $bin run $scenario --planner $planner --runs $runs --jobs $jobs ${seed[*]} $*" >&2
  "$bin" run "$scenario" --planner "$planner" --runs "$runs" --jobs "$jobs" "${seed[@]}" --no-trajectories \
    --out "$out/$name" --progress-interval 60 "$@" >"$out/$name.log" 2>&1 ||
    { echo "reproduce_dsht.sh: $name failed, see $out/$name.log" >&2; exit 1; }
  tail -n 4 "$out/$name.log" >&2
}

mkdir -p "$out"
for f in 2hz 1hz 05hz; do
  if wanted "t51_$f"; then
    for p in bvc async_bvc async_rlss; do
      if planner_wanted "$p" && registered "$p"; then
        run "t51_${f}_$p" "deploy/scenarios/dsht/table5_1_$f.yaml" "$p"
      fi
    done
  fi
done
for k in 1 2 3 4 5 6 7 8 9; do
  if wanted "exp$k"; then
    for p in async_bvc async_rlss; do
      if planner_wanted "$p" && registered "$p"; then
        run "t52_exp${k}_$p" "deploy/scenarios/dsht/table5_2_exp$k.yaml" "$p"
      fi
    done
  fi
done
if wanted exp9_bound; then
  for p in async_bvc async_rlss; do
    if planner_wanted "$p" && registered "$p"; then
      run "t52_exp9_bound_$p" deploy/scenarios/dsht/table5_2_exp9.yaml "$p" \
        --set "simulation.dsht.max_success_interval=$bound"
    fi
  done
fi
python="${MRNAV_PYTHON:-/usr/bin/python3}"
[ -x "$python" ] || python=python3
"$python" tools/experiment/dsht_tables.py "$out" --bound "$bound" >"$out/tables.md"
echo "reproduce_dsht.sh: tables in $out/tables.md" >&2
