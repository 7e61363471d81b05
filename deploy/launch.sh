#!/usr/bin/env bash
# Runs the MRNAV stack for one scenario: the recorder, the world (deploy/world.sh) and every
# robot's modules (the process set of deploy/robot.sh), supervised with the scenario's restart
# policies (stack.restart), stopped cleanly on the world's end, a died process that is not
# restarted, --duration or Ctrl-C; logs, recording.jsonl, processes.json, summary.json and
# launch.json land in --out. Usage and options: docs/deploy.md, or deploy/launch.sh --help.
#
#   deploy/launch.sh SCENARIO.yaml [--link clean|lossy|lossy_fast|PROFILE] [--transport shm|udp]
#                    [--duration S] [--out DIR] [--domain N] [--trace] [--bin DIR]
#                    [--secure [--security-dir TEAM]]   (DDS Security, docs/security.md)
#                    [--fault SPEC ...]                  (scripted faults, docs/faults.md)
set -euo pipefail
exec python3 "$(dirname "${BASH_SOURCE[0]}")/lib/launch.py" "$@"
