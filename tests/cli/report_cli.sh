#!/usr/bin/env bash
# mocca report, reduced (the humanoid, 2 directions × 1 bisection, 2 Monte-Carlo runs, no video):
# report.html and report.md are written with every claim row and a verdict, the figures the page
# links exist, a re-run with the warm cache runs no job and is much faster, and bad input exits 2.
# Usage: report_cli.sh MOCCA SOURCE_DIR
set -u
mocca="$1"; src="$2"
# shellcheck source=../support/cli.sh
source "$src/tests/support/cli.sh"
export MOCCA_SOURCE_DIR="$src"

args=(report --quick --robots humanoid --directions 2 --bisections 1 --mc-runs 2 --no-videos
      --jobs 2 --out "$tmp/r")
t0=$(date +%s.%N)
"$mocca" "${args[@]}" >"$tmp/1.out" 2>"$tmp/1.err"; code=$?
t1=$(date +%s.%N)
check "report exits 0 (got $code)" "[ $code -eq 0 ]"
for f in report.html report.md report.json; do check "$f written" "[ -s \"$tmp/r/$f\" ]"; done
for claim in "Momentum plan from a naive start" "as ratios to the capture-point bound" \
             "LQR recovers the CoM better than PD" "Single-leg balance" "Rolling platform" \
             "Tilting platform" "Stepping stones" "off-diagonal terms" "Monte-Carlo robustness"; do
  check "row '$claim' in report.md with a verdict" \
    "grep -F \"$claim\" \"$tmp/r/report.md\" | grep -Eq '\\*\\*(pass|fail|partly|not run|not yet|incomplete)\\*\\*'"
  check "row '$claim' in report.html" "grep -Fq \"$claim\" \"$tmp/r/report.html\""
done
check "no incomplete row" "! grep -q '\\*\\*incomplete\\*\\*' \"$tmp/r/report.md\""
check "polar plot written" "[ -s \"$tmp/r/figures/polar-humanoid-double.png\" ]"
# Every image the page shows exists, relative to the page.
missing=0
for f in $(grep -o 'img src="[^"]*"' "$tmp/r/report.html" | sed 's/img src="//; s/"$//'); do
  [ -s "$tmp/r/$f" ] || { echo "missing $f"; missing=1; }
done
check "every <img> exists under DIR" "[ $missing -eq 0 ]"
check "progress bar on stderr" "grep -q 'jobs, ' \"$tmp/1.err\""

cp "$tmp/r/report.md" "$tmp/first.md"
"$mocca" "${args[@]}" >"$tmp/2.out" 2>"$tmp/2.err"; code=$?
t2=$(date +%s.%N)
check "warm re-run exits 0 (got $code)" "[ $code -eq 0 ]"
check "warm re-run runs no job" "grep -q ', 0 ran,' \"$tmp/2.err\""
cold=$(awk "BEGIN{print $t1 - $t0}"); warm=$(awk "BEGIN{print $t2 - $t1}")
check "warm re-run much faster (cold $cold s, warm $warm s)" \
  "awk 'BEGIN{exit !($warm * 4 < $cold)}'"
check "same verdicts from the cache" "diff <(grep -o '\\*\\*[a-z ]*\\*\\*' \"$tmp/first.md\") \
  <(grep -o '\\*\\*[a-z ]*\\*\\*' \"$tmp/r/report.md\")"

# Without ../shared the TALOS rows read "not run: ../shared absent" (nothing runs).
MOCCA_SHARED_DIR="$tmp/no-shared" "$mocca" report --robots talos --quiet --out "$tmp/t" \
  >/dev/null 2>"$tmp/t.err"; code=$?
check "TALOS absent: exits 0 (got $code)" "[ $code -eq 0 ]"
check "TALOS absent: its row says so" \
  "grep -F 'not run: ../shared absent' \"$tmp/t/report.md\" | grep -q '\\*\\*not run\\*\\*'"

"$mocca" report --robots nobody --out "$tmp/bad" >/dev/null 2>"$tmp/bad.err"; code=$?
check "unknown robot exits 2 (got $code)" "[ $code -eq 2 ]"
check "the error names the option" "grep -q -- '--robots' \"$tmp/bad.err\""
exit $fail
