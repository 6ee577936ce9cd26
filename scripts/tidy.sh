#!/usr/bin/env bash
# clang-tidy (checks in .clang-tidy) on mocca's translation units, with the compile commands of a
# configured build (CMake writes BUILD/compile_commands.json; default build/).
#   bash scripts/tidy.sh [-p BUILD]             the files this change touches (CI): the .cpp files
#                                               changed since the base, and for each changed header
#                                               one translation unit that includes it
#   bash scripts/tidy.sh [-p BUILD] --all       every translation unit of compile_commands.json
#   bash scripts/tidy.sh [-p BUILD] --base REV  the change since REV
# The base is the merge base with origin/main when HEAD is not on it, else HEAD~1 (on main, the
# last commit); with neither (one commit, a shallow clone) every unit is checked.
# Exits 1 on any finding (WarningsAsErrors) or clang-tidy error.
# CLANG_TIDY=path picks another binary (default clang-tidy-14, else clang-tidy).
set -euo pipefail
cd "$(dirname "$(readlink -f "$0")")/.."

build=build
mode=changed
base=""
while [ $# -gt 0 ]; do
  case "$1" in
    -p) build="$2"; shift 2 ;;
    --all) mode=all; shift ;;
    --base) base="$2"; shift 2 ;;
    *) echo "usage: bash scripts/tidy.sh [-p BUILD] [--all | --base REV]" >&2; exit 2 ;;
  esac
done

ct="${CLANG_TIDY:-}"
if [ -z "$ct" ]; then
  ct=clang-tidy
  command -v clang-tidy-14 >/dev/null && ct=clang-tidy-14
fi
command -v "$ct" >/dev/null || { echo "tidy: $ct not found (bash scripts/setup.sh test installs clang-tidy)" >&2; exit 1; }
db="$build/compile_commands.json"
[ -f "$db" ] || { echo "tidy: $db missing (configure the build first: cmake -S . -B $build)" >&2; exit 1; }

# Every translation unit of the build, relative to the source tree.
root="$(pwd)"
mapfile -t units < <(python3 - "$db" "$root" <<'PY'
import json, os, sys
db, root = sys.argv[1], sys.argv[2]
for e in json.load(open(db)):
    f = os.path.normpath(os.path.join(e["directory"], e["file"]))
    if f.startswith(root + os.sep):
        print(os.path.relpath(f, root))
PY
)

if [ "$mode" = changed ] && [ -z "$base" ]; then
  if git rev-parse -q --verify origin/main >/dev/null &&
     [ "$(git merge-base HEAD origin/main)" != "$(git rev-parse HEAD)" ]; then
    base="$(git merge-base HEAD origin/main)"
  elif git rev-parse -q --verify HEAD~1 >/dev/null; then
    base=HEAD~1
  else
    echo "tidy: no base to compare with (a single commit, or a shallow clone): checking every unit" >&2
    mode=all
  fi
fi
if [ "$mode" = all ]; then
  files=("${units[@]}")
else
  mapfile -t changed < <(git diff --name-only --diff-filter=d "$base" -- src include apps tests bench |
                         grep -E '\.(cpp|hpp|h)$' || true)
  declare -A pick=()
  for f in "${changed[@]}"; do
    case "$f" in
      *.cpp)
        for u in "${units[@]}"; do [ "$u" = "$f" ] && pick["$f"]=1; done ;;
      *)
        # A header: the .cpp of the same name next to it or in src/ if there is one, else the first
        # unit that includes it by name (its findings show through HeaderFilterRegex).
        stem="$(basename "${f%.*}")"
        found=""
        for u in "${units[@]}"; do
          if [ "$(basename "${u%.cpp}")" = "$stem" ] && [[ "$u" == src/* || "$u" == "$(dirname "$f")"/* ]]; then
            found="$u"; break
          fi
        done
        if [ -z "$found" ]; then
          inc="${f#include/}"
          for u in "${units[@]}"; do
            if grep -qF -e "\"$inc\"" -e "/$(basename "$f")\"" -e "\"$(basename "$f")\"" "$u"; then found="$u"; break; fi
          done
        fi
        if [ -n "$found" ]; then pick["$found"]=1; else echo "tidy: no unit includes $f" >&2; fi ;;
    esac
  done
  files=("${!pick[@]}")
  echo "tidy: ${#changed[@]} changed sources since $(git rev-parse --short "$base"), ${#files[@]} units to check" >&2
fi

[ ${#files[@]} -gt 0 ] || { echo "tidy: nothing to check" >&2; exit 0; }
jobs=$(nproc 2>/dev/null || echo 2)
printf '%s\0' "${files[@]}" | sort -z |
  xargs -0 -n 1 -P "$jobs" "$ct" -p "$build" --quiet || {
    echo "tidy: findings above (checks in .clang-tidy)" >&2
    exit 1
  }
echo "tidy: ${#files[@]} units clean" >&2
