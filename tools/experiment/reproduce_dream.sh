#!/usr/bin/env bash
# Runs the baseline comparisons of Tables 6.16 (single robot, exp. 93-98) and 6.17 (16 and 32
# robots, exp. 99-104) with the batch lab and writes our rows beside the dissertation's
# (docs/results/dream.md) to OUT/tables.md. With --only, also DREAM's parameter studies of
# Tables 6.1-6.15 (exp. 1-92, docs/results/dream_studies.md; DREAM rows only; exp. 79-86 also
# run with planner.dream.teammate_hard_constraints, the "Constraint" rows of Table 6.14).
#
#   tools/experiment/reproduce_dream.sh [--out DIR] [--runs N] [--runs-multi M] [--jobs J]
#                                       [--only LIST] [--planners LIST] [--bin PATH] [--seed S]
#
#   --out DIR        output root (default out/dream); one sub-directory per row and planner
#   --runs N         runs per single-robot row (default as in the dissertation: 250, and 1000
#                    for the studies exp. 1-78)
#   --runs-multi M   runs per multi-robot row (default 100, as in the dissertation)
#   --jobs J         worker threads per experiment (default 2; planning times are wall times,
#                    use 1 for the avg. pl. dur. column)
#   --only LIST      comma-separated experiment numbers or ranges A-B (default 93,...,104);
#                    1-92 are the studies (docs/results/dream_studies.md)
#   --planners LIST  comma-separated subset of dream, sbc, rlss (default all registered ones)
#   --bin PATH       mrnav-experiment to run (default build/bin/mrnav-experiment)
#   --seed S         base seed: run r uses S + r (default the scenarios' seed 0)
#
# SBC rows use robots of [0.1, 0.2] m (Sec. 6.4.3.3); the other rows the scenarios' [0.2, 0.3] m.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."

out="out/dream"
bin=build/bin/mrnav-experiment
runs=""
runs_multi=100
jobs=2
only="93,94,95,96,97,98,99,100,101,102,103,104"
planners="dream,sbc,rlss"
seed_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --out|--runs|--runs-multi|--jobs|--only|--planners|--bin|--seed)
      if [ $# -lt 2 ]; then
        echo "reproduce_dream.sh: $1 needs a value (see --help)" >&2
        exit 2
      fi ;;
  esac
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --runs-multi) runs_multi="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --planners) planners="$2"; shift 2 ;;
    --bin) bin="$2"; shift 2 ;;
    --seed) seed_args=(--seed "$2"); shift 2 ;;
    -h|--help) sed -n 2,22p "$0"; exit 0 ;;
    *) echo "reproduce_dream.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for n in "${runs:-1}" "$runs_multi" "$jobs"; do
  case "$n" in ''|*[!0-9]*|0) echo "reproduce_dream.sh: --runs, --runs-multi and --jobs take positive integers" >&2; exit 2 ;; esac
done
if [ ! -x "$bin" ]; then
  echo "reproduce_dream.sh: $bin not found; build first (./tests/run.sh or ./deploy/demo.sh)" >&2
  exit 2
fi
only=$(for item in ${only//,/ }; do  # expand ranges A-B
  case "$item" in
    *[!0-9-]*|-*|*-|*-*-*) echo "reproduce_dream.sh: --only takes numbers and ranges A-B, got '$item'" >&2; exit 2 ;;
    *-*) seq "${item%-*}" "${item#*-}" ;;
    *) echo "$item" ;;
  esac
done | paste -sd, -) || exit 2
wanted() { case ",$only," in *",$1,"*) return 0 ;; *) return 1 ;; esac; }
planner_wanted() { case ",$planners," in *",$1,"*) return 0 ;; *) return 1 ;; esac; }
registered() { "$bin" run --help 2>/dev/null | grep -q "$1"; }

run() {  # run NAME SCENARIO PLANNER RUNS [flags...]
  local name="$1" scenario="$2" planner="$3" n="$4"
  shift 4
  echo "== $name: $bin run $scenario --planner $planner --runs $n --jobs $jobs ${seed_args[*]-} $*" >&2
  "$bin" run "$scenario" --planner "$planner" --runs "$n" --jobs "$jobs" --no-trajectories \
    --out "$out/$name" --progress-interval 60 ${seed_args[@]+"${seed_args[@]}"} "$@" >"$out/$name.log" 2>&1 ||
    { echo "reproduce_dream.sh: $name failed, see $out/$name.log" >&2; exit 1; }
  tail -n 2 "$out/$name.log" >&2
}

mkdir -p "$out"
for k in 93 94 95 96 97 98 99 100 101 102 103 104; do
  wanted "$k" || continue
  if [ "$k" -le 98 ]; then
    scenario="deploy/scenarios/dream/table6_16_exp$k.yaml"; n="${runs:-250}"
  else
    scenario="deploy/scenarios/dream/table6_17_exp$k.yaml"; n="$runs_multi"
  fi
  for p in dream sbc rlss; do
    planner_wanted "$p" && registered "$p" || continue
    if [ "$p" = sbc ]; then
      run "exp${k}_$p" "$scenario" "$p" "$n" \
        --set "robots.shape.size=[0.1,0.1,0.1]" --set "robots.shape.size_max=[0.2,0.2,0.2]"
    else
      run "exp${k}_$p" "$scenario" "$p" "$n"
    fi
  done
done
# Parameter studies (Tables 6.1-6.15): DREAM rows only, the scenario file's planner.
for k in $(seq 1 92); do
  wanted "$k" || continue
  scenario=$(ls deploy/scenarios/dream/table6_*_exp"$k".yaml 2>/dev/null || true)
  if [ -z "$scenario" ]; then
    echo "reproduce_dream.sh: exp. $k has no scenario file (docs/results/dream_studies.md)" >&2
    continue
  fi
  if [ "$k" -le 78 ]; then n="${runs:-1000}"; else n="$runs_multi"; fi
  run "exp${k}_dream" "$scenario" dream "$n"
  if [ "$k" -ge 79 ] && [ "$k" -le 86 ]; then  # Table 6.14's "Constraint" row of the experiment
    run "exp${k}c_dream" "$scenario" dream "$n" --set planner.dream.teammate_hard_constraints=true
  fi
done
python="${MRNAV_PYTHON:-/usr/bin/python3}"
[ -x "$python" ] || python=python3
"$python" tools/experiment/dream_tables.py "$out" >"$out/tables.md"
echo "reproduce_dream.sh: tables in $out/tables.md" >&2
