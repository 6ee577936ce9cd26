#!/usr/bin/env bash
# scripts/check_deps.py fails on each kind of difference it promises to find (run on a copy of
# the tree with one difference injected at a time) and passes on the tree itself.
# Usage: bash deps_check.sh <path-to-mocca> <source-dir>
set -u
fail() { echo "FAIL: $*" >&2; exit 1; }
src="$2"
design="$src/../shared/DESIGN.md"
[[ -f "$design" ]] || { echo "SKIP: ../shared/DESIGN.md absent"; exit 0; }
check() { python3 "$src/scripts/check_deps.py" --root "$1" --design "$design"; }
check "$src" > /dev/null || fail "the tree itself has differences"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fresh() { rm -rf "$tmp/t"; mkdir -p "$tmp/t"; cp -r "$src/CMakeLists.txt" "$src/include" "$src/src" "$src/apps" "$tmp/t/"; }
expect() {  # expect MESSAGE: the check fails and says MESSAGE
  local out
  if out=$(check "$tmp/t"); then fail "no failure for: $1"; fi
  grep -qF "$1" <<< "$out" || fail "expected \"$1\", got: $out"
}
# An include the layering forbids (and that is not declared).
fresh; echo '#include "mocca/wbc/controller.hpp"' >> "$tmp/t/src/robot/robot_data.cpp"
expect "mocca_module(robot): includes mocca/wbc/, which DESIGN.md's layering does not allow"
expect "mocca_module(robot): includes mocca/wbc/ without declaring mocca_wbc"
# A link nothing includes (sim linked io without including it).
fresh; sed -i 's/^mocca_module(sim DEPS mocca_contact mocca_robot/& mocca_io/' "$tmp/t/CMakeLists.txt"
expect "mocca_module(sim): links mocca_io but includes none of its headers"
# PUBLIC where only sources include it.
fresh; sed -i 's/^mocca_module(sim DEPS mocca_contact mocca_robot PRIVATE_DEPS mocca_common)/mocca_module(sim DEPS mocca_contact mocca_robot mocca_common)/' "$tmp/t/CMakeLists.txt"
expect "mocca_module(sim): only its sources include mocca/common/: mocca_common belongs in PRIVATE_DEPS"
# An external package dragged in unused (io and MuJoCo).
fresh; sed -i 's/^mocca_module(io DEPS Eigen3::Eigen/& mujoco::mujoco/' "$tmp/t/CMakeLists.txt"
expect "mocca_module(io): links mujoco::mujoco but includes none of its headers"
# A test fixture in a product module.
fresh; echo '#include "mocca/testing/random_problems.hpp"' >> "$tmp/t/src/wbc/controller.cpp"
expect "mocca_module(wbc): includes mocca/testing/, which DESIGN.md's layering does not allow"
echo "deps_check: ok"
