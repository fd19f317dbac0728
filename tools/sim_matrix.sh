#!/usr/bin/env bash
# Runs nao_kick_sim over the kick matrix and the robustness variations of docs/simulation.md and prints one
# Markdown table row per run (the JSON fields of nao_kick_sim). Usage: tools/sim_matrix.sh PATH/TO/nao_kick_sim
# [matrix|robustness|all]. Each run takes about a second; the whole set about two minutes on one core.
set -euo pipefail
sim=${1:?usage: sim_matrix.sh PATH/TO/nao_kick_sim [matrix|robustness|all]}
what=${2:-all}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
field() { sed -n "s/.*\"$1\":\([^,}]*\).*/\1/p" <<<"$2" | tr -d '"'; }
run() {  # label, then nao_kick_sim arguments
  local label=$1
  shift
  local json
  json=$("$sim" --out "$out" "$@" 2>/dev/null || true)
  printf '| %s | %s | %s | %s | %s | %.1f | %.4f | %.4f | %.2f | %.1f | %.2f |\n' "$label" "$*" \
    "$(field status "$json")" "$(field fell "$json")" "$(field fall_reason "$json")" \
    "$(field max_tilt_deg "$json")" "$(field min_cop_margin_m "$json" | sed 's/null/nan/')" \
    "$(field zmp_vs_cop_rms_m "$json")" "$(field ball_distance_m "$json")" \
    "$(field ball_direction_deg "$json")" "$(field ball_speed_mps "$json")"
}
echo "| set | arguments | status | fell | reason | max tilt [°] | min COP margin [m] | ZMP−COP RMS [m] | ball [m] | ball dir [°] | ball speed [m/s] |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
if [[ $what == matrix || $what == all ]]; then
  for balancer in preview lqr; do
    for foot in right left; do
      for direction in 0 25 50 80; do
        for ball in 0.15,-0.09 0.17,-0.09 0.15,-0.11; do
          run matrix --balancer "$balancer" --foot "$foot" --direction "$direction" --ball "$ball"
        done
      done
    done
  done
fi
if [[ $what == robustness || $what == all ]]; then
  for balancer in preview lqr; do
    for mass in 0.9 1.1; do run mass --balancer "$balancer" --mass-scale "$mass"; done
    for delay in 1 2 3 4; do run delay --balancer "$balancer" --delay "$delay"; done
    for friction in 0.5 0.8 1.0 1.2; do run friction --balancer "$balancer" --friction "$friction"; done
    run torque --balancer "$balancer" --torque-scale 0.8
  done
fi
