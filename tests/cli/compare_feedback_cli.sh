#!/usr/bin/env bash
# mocca compare-feedback without runs (--gains-only): the LQR's standing poles, the matched PD,
# the generated controller descriptions and K(t) over the stepping-stones plan (CSV, PNG); an
# unknown robot or layout exits 2 naming the option.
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
csv="$tmp/g/gains-humanoid-stepping-stones.csv"
check "K(t) over the stepping stones: the CSV with the named columns" "head -1 \"$csv\" | grep -q '^t_s,active_contacts,load_left_foot,load_right_foot,kw_fx_rx,' && head -1 \"$csv\" | grep -q ',kdot_y_rx_nm_per_m,'"
check "K(t): one row per 10 ms of the 16.4 s plan" "[ \$(wc -l <\"$csv\") -eq 1642 ]"
check "K(t): the PNG of the CoM->kappa-dot entries" "[ -s \"$tmp/g/gains-humanoid-stepping-stones.png\" ]"
check "no runs with --gains-only" "[ ! -e \"$tmp/g/runs\" ]"
err=$("$mocca" compare-feedback --out "$tmp/b" --robots atlas 2>&1 >/dev/null); code=$?
check "unknown robot: exit 2 naming --robots" "[ $code -eq 2 ] && grep -q -- '--robots' <<<\"\$err\" && grep -q atlas <<<\"\$err\""
err=$("$mocca" compare-feedback --out "$tmp/b" --layouts paper 2>&1 >/dev/null); code=$?
check "unknown layout: exit 2 naming --layouts" "[ $code -eq 2 ] && grep -q -- '--layouts' <<<\"\$err\""
exit $fail
