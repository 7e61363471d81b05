#!/usr/bin/env bash
# Installs every Debian package MRNAV builds, tests and runs with.
# Idempotent: does nothing when all packages are present; runs `apt-get update` only when needed.
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake pkg-config git
  # middleware
  libfastrtps-dev libfastcdr-dev libtinyxml2-dev fastddsgen fastdds-tools default-jre-headless
  # DDS Security: credential checks (libssl-dev) and deploy/security/make-team.sh (openssl)
  libssl-dev openssl
  # math, geometry, physics, optimisation
  libeigen3-dev liboctomap-dev libfcl-dev libccd-dev libbullet-dev libceres-dev libalglib-dev
  # configuration, logging, CLI, serialisation
  libyaml-cpp-dev libspdlog-dev libfmt-dev libcli11-dev nlohmann-json3-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  # plots and process-level tests
  python3 python3-matplotlib python3-numpy iproute2 procps
  # replay page tests (headless)
  chromium
)
# The replay page (tools/viewer) needs node and npm; Debian's when none is installed.
if ! command -v node > /dev/null || ! command -v npm > /dev/null; then
  packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

viewer_packages() {
  # three.js and the page's test tools from tools/viewer/package-lock.json (npm ci when missing).
  "$(dirname "${BASH_SOURCE[0]}")/../tools/viewer/install.sh"
}

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  viewer_packages
  exit 0
fi

echo "install-deps: installing ${#missing[@]} missing packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
# Update the package lists only when they are absent or a first install attempt fails.
if ! ls /var/lib/apt/lists/*_Packages >/dev/null 2>&1; then
  $SUDO apt-get update
fi
if ! $SUDO apt-get install -y --no-install-recommends "${missing[@]}"; then
  $SUDO apt-get update
  $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi
viewer_packages
