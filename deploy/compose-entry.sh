#!/usr/bin/env bash
# Entry point of the containers of deploy/docker-compose.yml: writes the QoS profiles with the
# compose network's initial peers, then runs the recorder, deploy/world.sh or deploy/robot.sh.
#
#   deploy/compose-entry.sh recorder|world|robot [ROBOT_ID]
#
# Environment: MRNAV_SCENARIO, MRNAV_LINK_PROFILE, MRNAV_DOMAIN, MRNAV_PEERS (comma-separated),
# MRNAV_RUN_DIR (shared output volume), MRNAV_BIN, MRNAV_SECURITY_DIR (team directory holding this
# container's identity, docker-compose.secure.yml; empty = no DDS security).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${MRNAV_BIN:-$repo/build/bin}"
role="$1"
out="${MRNAV_RUN_DIR:-/out}"
mkdir -p "$out/logs" "$out/pids" "$out/status"
qos="$(mktemp -d)"
# MRNAV_LINK_PROFILE is the radio between robots; on-board traffic stays on clean UDP
# (docs/links.md, "Radio and on-board links").
onboard=mrnav_link_clean_udp
listing="$(python3 "$repo/deploy/lib/write_profiles.py" "$onboard,$MRNAV_LINK_PROFILE" "$qos" "${MRNAV_PEERS:-}")"
mapfile -t files <<< "$listing"
args=(--profile "$onboard" --radio-profile "$MRNAV_LINK_PROFILE" --domain "${MRNAV_DOMAIN:-7}")
if [ -n "${MRNAV_SECURITY_DIR:-}" ]; then
  args+=(--security "$MRNAV_SECURITY_DIR")
fi
for f in "${files[@]}"; do
  args+=(--profile-file "$f")
done
scenario="$repo/$MRNAV_SCENARIO"
case "$role" in
  recorder) exec "$bin/mrnav-record" --scenario "$scenario" --out "$out/recording.jsonl" "${args[@]}" ;;
  world) exec "$repo/deploy/world.sh" "$scenario" --expect-readers 1 "${args[@]}" ;;
  robot) exec "$repo/deploy/robot.sh" "$scenario" "$2" "${args[@]}" ;;
  *) echo "compose-entry.sh: unknown role '$role'" >&2; exit 2 ;;
esac
