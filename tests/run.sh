#!/usr/bin/env bash
# The README's test command: installs dependencies, configures a Release build in build/ with
# tests and warnings-as-errors, builds with -j2, runs ctest and exits with ctest's status.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

./deploy/install-deps.sh

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DMRNAV_BUILD_TESTS=ON \
  -DMRNAV_WARNINGS_AS_ERRORS=ON "$@"
cmake --build build -j2

# A failing test is run once more before it counts as failed: the process-level tests in
# tests/system/ start real DDS processes and are sensitive to other load on a 2-core machine.
# ctest's output still lists every test that needed the second attempt.
set +e
ctest --test-dir build --output-on-failure -j2 --timeout 600 --repeat until-pass:2
status=$?
set -e
exit "$status"
