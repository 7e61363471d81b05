#!/usr/bin/env bash
# Serves the replay page for one output directory of mrnav-experiment (run with --mcap) or of the
# stack on localhost (docs/viewer.md):
#   tools/viewer/serve.sh OUTDIR [PORT]     (default port 8765; 0 picks a free one)
# then open the printed URL (?run=K picks run K). Needs tools/viewer/install.sh to have run.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
[ $# -ge 1 ] || { echo "usage: $0 OUTDIR [PORT]" >&2; exit 2; }
[ -d "$1" ] || { echo "$0: $1: no such directory" >&2; exit 2; }
ls "$1"/scene_*.json > /dev/null 2>&1 || echo "$0: warning: $1 has no scene_<run>.json (run mrnav-experiment with --mcap)" >&2
[ -f "$here/node_modules/three/build/three.module.js" ] || { echo "$0: three.js is not installed: run $here/install.sh" >&2; exit 1; }
exec node "$here/serve.mjs" "$1" "${2:-8765}"
