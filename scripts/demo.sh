#!/usr/bin/env bash
# The README's first quick-start command: installs what is missing (Debian 12), builds only the kick-trajectory
# example (Release, g++) and runs it on a default kick: the right foot kicks a ball 15 cm ahead, 10° to the right,
# asking for 2.5 m/s at contact in 0.9 s, which is more than the leg can reach, so the speed gets reduced.
# Prints the JSON on stdout and draws the paper's Fig. 2 into out/kick_trajectory.png.
# Any arguments replace the default request, e.g. ./scripts/demo.sh --ball 0.15,-0.1 --direction 0 --speed 1
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target kick_trajectory -j "$(nproc)" >/dev/null
mkdir -p out
rm -f out/kick_trajectory.png
if (($#)); then
  request=("$@")
else
  request=(--ball 0.15,-0.1 --direction -10 --duration 0.9 --speed 2.5 --foot right)
fi
set +e
build/release/examples/kick_trajectory "${request[@]}" --plot out/kick_trajectory.png
status=$?
set -e
if [[ -s out/kick_trajectory.png && $status -eq 0 ]]; then
  echo "kickdyn demo: plot written to $(pwd)/out/kick_trajectory.png" >&2
fi
exit "$status"
