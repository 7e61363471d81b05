#!/usr/bin/env bash
# Installs the replay page's npm packages (three.js; @mcap/core and playwright-core for the tests)
# from package-lock.json into tools/viewer/node_modules, when they are missing or older than the
# lock file. Called by deploy/install-deps.sh; nothing is fetched at run time.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
command -v npm > /dev/null || { echo "$0: npm is missing (Debian: apt-get install nodejs npm)" >&2; exit 1; }
stamp=node_modules/.package-lock.json
if [ -f "$stamp" ] && [ "$stamp" -nt package-lock.json ] && [ -f node_modules/three/build/three.module.js ]; then
  exit 0
fi
npm ci --no-audit --no-fund
