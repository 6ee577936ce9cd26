#!/usr/bin/env bash
# clang-format over the C++ sources (src include apps tests bench), style in .clang-format.
#   bash scripts/format.sh           reformat every file in place
#   bash scripts/format.sh --check   change nothing; list every file and line that is not
#                                    formatted and exit 1 if there is one (CI, scripts/setup.sh test)
# The style is clang-format 14's (Debian 12's `clang-format`); other versions break some lines
# differently. CLANG_FORMAT=path picks another binary.
set -euo pipefail
cd "$(dirname "$(readlink -f "$0")")/.."

mode="${1:-apply}"
case "$mode" in
  apply | --check) ;;
  *)
    echo "usage: bash scripts/format.sh [--check]" >&2
    exit 2
    ;;
esac

cf="${CLANG_FORMAT:-}"
if [ -z "$cf" ]; then
  cf=clang-format
  command -v clang-format-14 >/dev/null && cf=clang-format-14
fi
command -v "$cf" >/dev/null || {
  echo "format: $cf not found (bash scripts/setup.sh test installs clang-format)" >&2
  exit 1
}

dirs=(src include apps tests bench)
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files -- "${dirs[@]}" | grep -E '\.(cpp|hpp|h)$')
else
  mapfile -t files < <(find "${dirs[@]}" -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) | sort)
fi
[ ${#files[@]} -gt 0 ] || { echo "format: no sources found" >&2; exit 1; }

if [ "$mode" = --check ]; then
  if ! "$cf" --dry-run -Werror "${files[@]}"; then
    echo "format: files above are not formatted; run bash scripts/format.sh ($("$cf" --version))" >&2
    exit 1
  fi
  echo "format: ${#files[@]} files formatted" >&2
else
  "$cf" -i "${files[@]}"
fi
