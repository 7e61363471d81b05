#!/usr/bin/env bash
# Opt-in container smoke test (docs/deploy.md, "Containers"; not part of ctest): builds the image
# with podman and runs deploy/docker-compose.yml (recorder, world, 2 robots) through
# podman-compose on this kind of host (platform-notes.md: private mount namespace, cgroup v2
# hybrid mount unmounted, cgroups disabled, cgroupfs manager), then checks the recording with
# mrnav-report inside the image.
#
#   deploy/compose-smoke.sh [--rebuild]
#
# Exit codes: 0 pass, 1 fail, 77 podman / podman-compose / debootstrap not installed.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"
rebuild=0
[ "${1:-}" = "--rebuild" ] && rebuild=1
packages="podman podman-compose debootstrap golang-github-containernetworking-plugin-dnsname"
for tool in podman podman-compose debootstrap unshare; do
  if ! command -v "$tool" >/dev/null; then
    echo "compose-smoke: $tool not installed (apt-get install $packages): skipped"
    exit 77
  fi
done
# Containers find their peers by service name: the CNI backend needs the dnsname plugin.
if [ ! -x /usr/lib/cni/dnsname ] && ! command -v aardvark-dns >/dev/null && [ ! -x /usr/lib/podman/aardvark-dns ]; then
  echo "compose-smoke: no container name resolution (apt-get install $packages): skipped"
  exit 77
fi
out="$repo/out/compose"
rm -rf "$out"
mkdir -p "$out"

# Everything podman does runs inside one private mount namespace (platform-notes.md). The inner
# script arrives on stdin, so every podman command gets /dev/null as its stdin.
unshare -m bash -euo pipefail -s "$repo" "$out" "$rebuild" <<'INNER'
repo="$1"; out="$2"; rebuild="$3"
umount /sys/fs/cgroup/unified 2>/dev/null || true
podman=(podman --cgroup-manager=cgroupfs)
if ! "${podman[@]}" image exists localhost/mrnav-base:bookworm; then
  rootfs="$(mktemp -d)"
  debootstrap --variant=minbase bookworm "$rootfs"
  tar -C "$rootfs" -c . | "${podman[@]}" import - localhost/mrnav-base:bookworm
  rm -rf "$rootfs"
fi
if [ "$rebuild" = 1 ] || ! "${podman[@]}" image exists localhost/mrnav:latest; then
  "${podman[@]}" build --isolation=chroot --build-arg BASE_IMAGE=localhost/mrnav-base:bookworm \
    -t localhost/mrnav:latest -f "$repo/deploy/Dockerfile" "$repo"
fi
cd "$repo/deploy"
# podman-compose 1.0.3 returns as soon as one container (the world, at the end of the run) exits
# and leaves the others running; `down` then stops them with SIGTERM (the recorder writes its
# final line) and removes them.
MRNAV_OUT="$out" timeout 600 podman-compose --podman-args="--cgroup-manager=cgroupfs" \
  --podman-run-args="--cgroups=disabled" -f docker-compose.yml up --abort-on-container-exit </dev/null || true
MRNAV_OUT="$out" podman-compose --podman-args="--cgroup-manager=cgroupfs" -f docker-compose.yml \
  down --timeout 10 </dev/null || true
"${podman[@]}" run --rm --cgroups=disabled --ulimit nofile=4096:4096 --ulimit nproc=4096:4096 \
  -v "$out:/out" localhost/mrnav:latest </dev/null \
  build/bin/mrnav-report --recording /out/recording.jsonl \
  --scenario deploy/scenarios/stack/kinematic_2.yaml --out /out/summary.json
INNER

python3 - "$out/summary.json" <<'CHECK'
import json, sys
s = json.load(open(sys.argv[1]))
ok = s["robots"] == 2 and s["deadlocked_robots"] == 0 and s["stack"]["world"]["end_reason"] == "all_at_goal"
print(f"compose-smoke: {s['robots']} robots, {s['deadlocked_robots']} deadlocked, "
      f"{s['colliding_robots']} colliding, end {s['stack']['world'].get('end_reason')}: {'PASS' if ok else 'FAIL'}")
sys.exit(0 if ok else 1)
CHECK
