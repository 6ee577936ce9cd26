#!/usr/bin/env bash
# Set up, build and run mocca on Debian 12.
#   bash scripts/setup.sh demo   install what is missing, build (Release), run the main demo
#   bash scripts/setup.sh test   install what is missing, build (Release), run the whole test suite
#   bash scripts/setup.sh build  install what is missing and build
# Installing is idempotent and quiet when everything is there already.
set -euo pipefail

cd "$(dirname "$(readlink -f "$0")")/.."
what="${1:-build}"

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libmujoco-dev libqhull-dev libgl-dev libegl-dev libgl1-mesa-dri libegl-mesa0
  coinor-libipopt-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev libpng-dev libssl-dev
  gnuplot-nox ffmpeg
  slurm-wlm munge
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$jobs"

case "$what" in
  build) ;;
  demo)
    ./build/mocca sim scenarios/walk.yaml --out out/demo --video
    echo "demo: outputs in out/demo (metrics.json, log.csv, PNG plots, video.mp4)" >&2
    ;;
  test)
    ctest --test-dir build --output-on-failure -j"$jobs"
    ;;
  *)
    echo "usage: bash scripts/setup.sh [demo|test|build]" >&2
    exit 2
    ;;
esac
