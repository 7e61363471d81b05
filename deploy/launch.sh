#!/usr/bin/env bash
# Runs the MRNAV stack for one scenario: the recorder, the world (deploy/world.sh) and one process
# set per robot (deploy/robot.sh), supervised, stopped cleanly on the world's end, a died process,
# --duration or Ctrl-C; logs, recording.jsonl, processes.json, summary.json and launch.json land in
# --out. Usage and options: docs/deploy.md, or deploy/launch.sh --help.
#
#   deploy/launch.sh SCENARIO.yaml [--link clean|lossy|lossy_fast|PROFILE] [--transport shm|udp]
#                    [--duration S] [--out DIR] [--domain N] [--trace] [--bin DIR]
#                    [--secure [--security-dir TEAM]]   (DDS Security, docs/security.md)
set -euo pipefail
exec python3 "$(dirname "${BASH_SOURCE[0]}")/lib/launch.py" "$@"
