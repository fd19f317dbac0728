#!/usr/bin/env bash
# Builds kickdyn's tests, examples and benchmarks (Release, g++) and runs every test. The README's test command.
# Extra CMake arguments may be passed in KICKDYN_CMAKE_ARGS (CI adds -DKICKDYN_WERROR=ON).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/install-deps.sh
# shellcheck disable=SC2086
cmake --preset release ${KICKDYN_CMAKE_ARGS:-} >/dev/null
cmake --build --preset release -j "$(nproc)"
ctest --preset release -j "$(nproc)"
