#!/usr/bin/env bash
# Starts the world process (kinematic mode) of one run.
#
#   deploy/world.sh SCENARIO.yaml [mrnav-world options: --profile-file F --profile P --domain N ...]
#
# MRNAV_BIN: directory of the executables (default build/bin); MRNAV_RUN_DIR: run directory of
# deploy/launch.sh, where the pid is written to pids/world.world.pid.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${MRNAV_BIN:-$repo/build/bin}"
scenario="$1"
shift
if [ -n "${MRNAV_RUN_DIR:-}" ]; then
  mkdir -p "$MRNAV_RUN_DIR/pids"
  echo $$ > "$MRNAV_RUN_DIR/pids/world.world.pid"
fi
exec "$bin/mrnav-world" --scenario "$scenario" "$@"
