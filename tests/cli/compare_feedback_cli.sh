#!/usr/bin/env bash
# mocca compare-feedback without runs (--gains-only): the LQR's standing poles, the matched PD and
# the generated controller descriptions; an unknown robot or layout exits 2 naming the option.
# Usage: compare_feedback_cli.sh MOCCA SOURCE_DIR
set -u
mocca="$1"; src="$2"
# shellcheck source=../support/cli.sh
source "$src/tests/support/cli.sh"

"$mocca" compare-feedback --out "$tmp/g" --gains-only --robots humanoid >"$tmp/stdout" 2>"$tmp/stderr"; code=$?
check "--gains-only exits 0" "[ $code -eq 0 ]"
check "matched_pd.json has the humanoid's kp_com" "grep -q '\"kp_com\"' \"$tmp/g/matched_pd.json\""
for f in pd-default pd-level3 lqr-default lqr-level3 pd_matched-default-humanoid pd_matched-level3-humanoid; do
  check "controllers/$f.yaml written" "[ -s \"$tmp/g/controllers/$f.yaml\" ]"
done
check "level3 has all six momentum rows in one task" "grep -q 'axis_weights: \[1, 1, 1, 1, 1, 1\]' \"$tmp/g/controllers/lqr-level3.yaml\""
check "no runs with --gains-only" "[ ! -e \"$tmp/g/runs\" ]"
err=$("$mocca" compare-feedback --out "$tmp/b" --robots atlas 2>&1 >/dev/null); code=$?
check "unknown robot: exit 2 naming --robots" "[ $code -eq 2 ] && grep -q -- '--robots' <<<\"\$err\" && grep -q atlas <<<\"\$err\""
err=$("$mocca" compare-feedback --out "$tmp/b" --layouts paper 2>&1 >/dev/null); code=$?
check "unknown layout: exit 2 naming --layouts" "[ $code -eq 2 ] && grep -q -- '--layouts' <<<\"\$err\""
exit $fail
