#!/usr/bin/env bash
# Runs nao_kick_sim over the kick matrix and the robustness variations of docs/simulation.md and prints one
# Markdown table row per run (the JSON fields of nao_kick_sim). Usage: tools/sim_matrix.sh PATH/TO/nao_kick_sim
# [matrix|robustness|slow|all]. Each run takes about a second; the whole set about two minutes on one core. "slow":
# the 0° kicks with the kick-foot motion time T = 1.2 and 1.3 s instead of the paper's 0.9 s (docs/simulation.md).
# KICKDYN_SIM_ARGS: extra nao_kick_sim options for every run, e.g. "--motor effort" (the servo model before
# 2026-12-15: URDF5 effort limits, no back-EMF) or "--gear-efficiency 1" or engine settings such as
# "--lqr-error-weight 100" or "--set-down-height 0 --set-down-duration 0 --set-down-hold 0" (the paper's end pose,
# the engine before its set-down, docs/simulation.md). KICKDYN_SIM_ROBUSTNESS_KICK: the kick of the robustness set (default: the 0° kick,
# right foot, ball (0.15, -0.09)), e.g. "--direction 25 --ball 0.15,-0.08". The matrix and robustness sets with the
# defaults are also ctest cases (label sim, tests/test_sim_matrix.cpp); keep their balls the same.
set -euo pipefail
sim=${1:?usage: sim_matrix.sh PATH/TO/nao_kick_sim [matrix|robustness|slow|all]}
what=${2:-all}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
field() { sed -n "s/.*\"$1\":\([^,}]*\).*/\1/p" <<<"$2" | tr -d '"'; }
run() {  # label, then nao_kick_sim arguments
  local label=$1
  shift
  local json
  # shellcheck disable=SC2086  # the extra options split into words on purpose
  json=$("$sim" --out "$out" "$@" ${KICKDYN_SIM_ARGS:-} 2>/dev/null || true)
  printf '| %s | %s | %s | %s | %s | %.1f | %.4f | %.4f | %.2f | %.1f | %.2f |\n' "$label" "$*" \
    "$(field status "$json")" "$(field fell "$json")" "$(field fall_reason "$json")" \
    "$(field max_tilt_deg "$json")" "$(field min_cop_margin_m "$json" | sed 's/null/nan/')" \
    "$(field zmp_vs_cop_rms_m "$json")" "$(field ball_distance_m "$json")" \
    "$(field ball_direction_deg "$json")" "$(field ball_speed_mps "$json")"
}
echo "| set | arguments | status | fell | reason | max tilt [°] | min COP margin [m] | ZMP−COP RMS [m] | ball [m] | ball dir [°] | ball speed [m/s] |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
# Balls per direction (right foot; mirrored for the left): where the engine accepts kicks of that direction.
balls_for() {
  case $1 in
    0) echo "0.15,-0.09 0.16,-0.10 0.15,-0.10" ;;
    25) echo "0.15,-0.08 0.155,-0.08 0.165,-0.08" ;;
    50) echo "${KICKDYN_SIM_BALLS_50:-0.21,-0.06 0.20,-0.06}" ;;
    80) echo "${KICKDYN_SIM_BALLS_80:-0.155,-0.06 0.16,-0.06 0.165,-0.0575}" ;;
  esac
}
if [[ $what == matrix || $what == all ]]; then
  for balancer in preview lqr; do
    for foot in right left; do
      for direction in 0 25 50 80; do
        for ball in $(balls_for "$direction"); do
          run matrix --balancer "$balancer" --foot "$foot" --direction "$direction" --ball "$ball"
        done
      done
    done
  done | tee "$out/matrix.md"
  # Per demanded direction, over the kicks the engine started: falls, and the ball direction's error (mean, σ).
  echo
  echo "| direction [°] | kicks started | falls | ball moved ≥ 0.3 m | direction error mean [°] | σ [°] |"
  echo "|---|---|---|---|---|---|"
  awk -F'|' '$5 ~ /true|false/ {
      split($3, a, " "); for (i = 1; i <= length(a); ++i) if (a[i] == "--direction") d = a[i + 1];
      n[d]++; if ($5 ~ /true/) f[d]++; if ($10 + 0 >= 0.3) { m[d]++; e = $11 - d; s[d] += e; q[d] += e * e }
    } END {
      for (d in n) { k = m[d] + 0; mean = k ? s[d] / k : 0; sd = k > 1 ? sqrt((q[d] - k * mean * mean) / (k - 1)) : 0;
        printf "| %s | %d | %d | %d | %.1f | %.1f |\n", d, n[d], f[d] + 0, k, mean, sd } }' "$out/matrix.md" | sort -t'|' -k2 -n
fi
if [[ $what == robustness || $what == all ]]; then
  # shellcheck disable=SC2206  # the kick's options split into words on purpose
  kick=(${KICKDYN_SIM_ROBUSTNESS_KICK:-})
  for balancer in preview lqr; do
    for mass in 0.9 1.1; do run mass --balancer "$balancer" "${kick[@]}" --mass-scale "$mass"; done
    for delay in 1 2 3 4; do run delay --balancer "$balancer" "${kick[@]}" --delay "$delay"; done
    for friction in 0.5 0.8 1.0 1.2; do run friction --balancer "$balancer" "${kick[@]}" --friction "$friction"; done
    run torque --balancer "$balancer" "${kick[@]}" --torque-scale 0.8
  done
fi
if [[ $what == slow || $what == all ]]; then
  for duration in 1.2 1.3; do
    for balancer in preview lqr; do
      for foot in right left; do
        for ball in 0.15,-0.09 0.15,-0.10; do
          run slow --duration "$duration" --balancer "$balancer" --foot "$foot" --ball "$ball"
        done
      done
    done
  done
fi
