#!/usr/bin/env bash
# Builds examples/consumer three ways, as users adopt kickdyn: against an installed tree (find_package), as a
# subdirectory (add_subdirectory), and with no CMake at all from a plain copy of include/kickdyn.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$(pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cmake -S . -B "$work/kickdyn-build" -DKICKDYN_BUILD_TESTS=OFF -DKICKDYN_BUILD_EXAMPLES=OFF \
  -DKICKDYN_BUILD_BENCHMARKS=OFF -DCMAKE_INSTALL_PREFIX="$work/prefix" >/dev/null
cmake --install "$work/kickdyn-build" >/dev/null

cmake -S examples/consumer -B "$work/installed" -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/installed" >/dev/null
"$work/installed/consumer"
echo "consumer via find_package: ok"

cmake -S examples/consumer -B "$work/subdirectory" -DKICKDYN_CONSUMER_SOURCE_DIR="$root" >/dev/null
cmake --build "$work/subdirectory" >/dev/null
"$work/subdirectory/consumer"
echo "consumer via add_subdirectory: ok"

mkdir -p "$work/copy/third_party"
cp -r include/kickdyn "$work/copy/third_party/"
c++ -std=c++17 -O2 -Wall -Wextra -Wpedantic -Wconversion -Werror -I"$work/copy/third_party" -isystem /usr/include/eigen3 \
  examples/consumer/main.cpp -o "$work/copy/consumer"
"$work/copy/consumer"
echo "consumer from a plain copy of include/kickdyn: ok"
