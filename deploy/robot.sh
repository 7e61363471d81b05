#!/usr/bin/env bash
# Starts the process set of one robot and supervises it: when a module exits on its own (or dies),
# the others are stopped and the script exits non-zero; SIGINT/SIGTERM stop every module cleanly.
#
#   deploy/robot.sh SCENARIO.yaml ROBOT_ID [common service options...] [--trace-dir DIR]
#
# Modules (App. C), as the scenario selects them (service_kit::robotModules, "robot_modules" of
# --describe-config): medium_horizon_planner, and safe_controller when the world runs rigid-body
# dynamics (only safe_controller when stack.controller.reference is `desired`, planner bypassed).
# The world stands in for state_broadcaster and object_tracker; in the kinematic world it follows
# the reference trajectory itself until the commander exists.
# MRNAV_BIN: executables (default build/bin); MRNAV_RUN_DIR: launcher run directory, where
# pids/robot_<id>.<module>.pid and status/robot_<id>.<module>.exit are written.
set -uo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${MRNAV_BIN:-$repo/build/bin}"
scenario="$1"
robot="$2"
shift 2
trace_dir=""
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --trace-dir) trace_dir="$2"; shift 2 ;;
    *) args+=("$1"); shift ;;
  esac
done
run_dir="${MRNAV_RUN_DIR:-}"
describe_args=()
for ((i = 0; i < ${#args[@]}; i++)); do
  case "${args[$i]}" in
    --profile-file) describe_args+=(--profile-file "${args[$((i + 1))]}"); i=$((i + 1)) ;;
    --seed) describe_args+=(--seed "${args[$((i + 1))]}"); i=$((i + 1)) ;;
  esac
done
describe="$("$bin/mrnav-world" --scenario "$scenario" --describe-config --log-level warn "${describe_args[@]}" | tail -n 1)" || {
  echo "robot.sh: robot $robot: cannot read the scenario's module list" >&2
  exit 2
}
mapfile -t modules < <(python3 -c 'import json, sys; print("\n".join(json.loads(sys.argv[1])["robot_modules"]))' "$describe")
if [ "${#modules[@]}" -eq 0 ]; then
  echo "robot.sh: robot $robot: the scenario selects no modules" >&2
  exit 2
fi

declare -A name_of
stopping=0
status=0
stop_modules() {
  stopping=1
  for pid in "${!name_of[@]}"; do
    kill -TERM "$pid" 2>/dev/null || true
  done
}
trap stop_modules TERM INT

for module in "${modules[@]}"; do
  extra=()
  if [ -n "$trace_dir" ]; then
    extra=(--trace "$trace_dir/robot_${robot}.${module}.jsonl")
  fi
  "$bin/mrnav-${module//_/-}" --scenario "$scenario" --robot "$robot" "${args[@]}" "${extra[@]}" &
  pid=$!
  name_of[$pid]="$module"
  if [ -n "$run_dir" ]; then
    echo "$pid" > "$run_dir/pids/robot_${robot}.${module}.pid"
  fi
done

remaining=${#name_of[@]}
while [ "$remaining" -gt 0 ]; do
  finished=""
  wait -n -p finished
  rc=$?
  if [ -z "${finished:-}" ]; then
    continue  # a trapped signal interrupted wait
  fi
  module="${name_of[$finished]}"
  unset "name_of[$finished]"
  remaining=$((remaining - 1))
  if [ -n "$run_dir" ]; then
    echo "$rc" > "$run_dir/status/robot_${robot}.${module}.exit"
  fi
  if [ "$stopping" -eq 0 ]; then
    echo "robot.sh: robot $robot: $module (pid $finished) exited on its own with code $rc: stopping the robot" >&2
    status=1
    stop_modules
  elif [ "$rc" -ne 0 ]; then
    echo "robot.sh: robot $robot: $module exited with code $rc while stopping" >&2
    status=1
  fi
done
exit "$status"
