#!/usr/bin/env bash
# The README's main command: on a fresh Debian 12 machine, installs what MRNAV needs, builds it,
# and runs one forest experiment of Table 4.3 (32 robots swapping through a random forest with
# RLSS), printing the dissertation-style table and writing a plot.
#
#   ./deploy/demo.sh [SCENARIO.yaml] [extra mrnav-experiment flags...]
#
# Output goes to out/demo/ (summary.json, per-robot CSVs, trajectories.png, scene_0.mcap for
# Foxglove and scene_0.json for the replay page, docs/viewer.md).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

scenario="${1:-deploy/scenarios/rlss/table4_3_exp3.yaml}"
shift || true
out="out/demo"

./deploy/install-deps.sh
# Same build tree and options as tests/run.sh (only one target is built), so that running the
# demo and the tests one after the other never reconfigures and rebuilds everything.
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DMRNAV_BUILD_TESTS=ON -DMRNAV_WARNINGS_AS_ERRORS=ON
cmake --build build -j2 --target mrnav-experiment

mkdir -p "$out"
# Debian's interpreter has the matplotlib that install-deps.sh installed; a python3 earlier on
# PATH (pyenv, venv) may not.
python="${MRNAV_PYTHON:-/usr/bin/python3}"
[ -x "$python" ] || python=python3
./build/bin/mrnav-experiment run "$scenario" --runs 1 --mcap --out "$out" "$@"
"$python" tools/plot/plot_trajectories.py "$out" -o "$out/trajectories.png"
echo "demo: table above; results in $out/summary.json, plot in $out/trajectories.png"
echo "demo: replay it in a browser:  tools/viewer/serve.sh $out   (then open http://127.0.0.1:8765/?run=0)"
echo "demo: open it in Foxglove:      $out/scene_0.mcap"
