#!/usr/bin/env bash
# Installs the Debian 12 packages kickdyn's builds need, only those missing. Usage: install-deps.sh [ci] [nao-v5]
#   (no argument)  compiler, CMake, Eigen, Catch2, Google Benchmark, CLI11, nlohmann-json, urdfdom, KDL, gnuplot,
#                  MuJoCo 2.2.2 (the optional kickdyn::sim; its CMake config needs qhull and the OpenGL headers;
#                  EGL and Mesa's software renderer for nao_kick_sim --png)
#   ci             also clang 14 (the sanitizer build)
#   nao-v5         also g++-multilib and qemu-user (the 32-bit NAO V5 build run under qemu-i386 -cpu n270)
set -euo pipefail
packages=(g++ cmake make libeigen3-dev catch2 libbenchmark-dev libcli11-dev nlohmann-json3-dev liburdfdom-dev
          liborocos-kdl-dev gnuplot-nox libmujoco-dev libqhull-dev libgl-dev libopengl-dev
          libegl-dev libegl-mesa0 libgl1-mesa-dri)
for extra in "$@"; do
  case "$extra" in
    ci) packages+=(clang libclang-rt-14-dev) ;;
    nao-v5) packages+=(g++-multilib qemu-user) ;;
    *) echo "install-deps.sh: unknown argument '$extra' (ci, nao-v5)" >&2; exit 2 ;;
  esac
done
missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if ((${#missing[@]})); then
  sudo_cmd=()
  [[ $(id -u) -eq 0 ]] || sudo_cmd=(sudo)
  echo "kickdyn: installing ${missing[*]}"
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
