#!/usr/bin/env bash
# Set up, build and run mocca on Debian 12.
#   bash scripts/setup.sh demo   install what is missing, build (Release), run the main demo
#   bash scripts/setup.sh test   install what is missing, build (Release), run the whole test suite,
#                                then the checks: the unit tests built with AddressSanitizer and
#                                UndefinedBehaviorSanitizer (build-asan/), clang-format
#                                (scripts/format.sh --check) and clang-tidy on the files the change
#                                touches (scripts/tidy.sh). Every part runs; it prints each part's
#                                time and verdict and exits 1 if any part failed.
#   bash scripts/setup.sh build  install what is missing and build
# Installing is idempotent and quiet when everything is there already.
set -euo pipefail

cd "$(dirname "$(readlink -f "$0")")/.."
what="${1:-build}"
SECONDS=0

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libmujoco-dev libqhull-dev libgl-dev libegl-dev libgl1-mesa-dri libegl-mesa0
  coinor-libipopt-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev libpng-dev libssl-dev
  gnuplot-nox ffmpeg
  slurm-wlm munge
)
# The checks of `test` only (the sanitizer runtimes come with gcc).
if [ "$what" = test ]; then packages+=(python3 clang-format clang-tidy); fi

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

# The unit tests (ctest label unit: not the closed-loop scenario runs, the CLI or the dependency
# check) built with -fsanitize=address,undefined in build-asan/ (gcc, -O1 -g, assertions on).
# Any report fails the test: UBSan does not recover, ASan stops at the first error, LeakSanitizer
# checks at exit. Suppressions (tests/sanitizer/lsan.supp) say why each is there.
sanitizer_tests() (
  # The environment reaches the build too: gtest_discover_tests runs each test program to list it.
  export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  export LSAN_OPTIONS="suppressions=$(pwd)/tests/sanitizer/lsan.supp:print_suppressions=0"
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
    -DMOCCA_SANITIZE=ON -DMOCCA_BUILD_BENCH=OFF >/dev/null &&
    cmake --build build-asan -j"$jobs" --target unit_tests &&
    ctest --test-dir build-asan -L '^unit$' -E '^Video[.]' --output-on-failure -j"$jobs" &&
    # The video tests with ASan and UBSan but without LeakSanitizer: Mesa's EGL driver (dlopen'ed)
    # leaves 112 bytes in 2 allocations whose stacks LSan cannot symbolise past its own calloc
    # (only libasan frames), so no suppression can name them without hiding every leak.
    ASAN_OPTIONS="detect_leaks=0:halt_on_error=1" \
      ctest --test-dir build-asan -L '^unit$' -R '^Video[.]' --output-on-failure -j"$jobs"
)

setup_s=$SECONDS
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$jobs"
build_s=$((SECONDS - setup_s))

case "$what" in
  build) ;;
  demo)
    ./build/mocca sim scenarios/walk.yaml --out out/demo --video
    echo "demo: outputs in out/demo (metrics.json, log.csv, PNG plots, video.mp4)" >&2
    ;;
  test)
    # Each part runs even when an earlier one failed (the build aside); the summary and the exit
    # status report every failure.
    summary=("setup (packages) ${setup_s}s ok" "build (Release) ${build_s}s ok")
    failed=0
    part() {
      local name="$1"
      shift
      local start=$SECONDS verdict=ok
      echo "setup: == $name" >&2
      "$@" || verdict=FAILED
      [ "$verdict" = ok ] || failed=1
      summary+=("$name $((SECONDS - start))s $verdict")
    }
    part "tests (Release, ctest)" ctest --test-dir build --output-on-failure -j"$jobs"
    part "sanitizers (unit tests)" sanitizer_tests
    part "clang-format" bash scripts/format.sh --check
    part "clang-tidy (changed files)" bash scripts/tidy.sh -p build
    echo "setup: summary (part, time, verdict):" >&2
    printf '  %s\n' "${summary[@]}" >&2
    exit "$failed"
    ;;
  *)
    echo "usage: bash scripts/setup.sh [demo|test|build]" >&2
    exit 2
    ;;
esac
