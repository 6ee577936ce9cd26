#!/usr/bin/env bash
# mocca sim end to end on a short scenario: the run directory is complete and valid, with video;
# a bad scenario exits 2 and leaves no metrics.json.
# Usage: sim_cli.sh MOCCA SOURCE_DIR
set -u
mocca="$1"; src="$2"
# shellcheck source=../support/cli.sh
source "$src/tests/support/cli.sh"

# The push at 0.1 s: the push kind's criteria need the robot at rest by the end (it is, 0.73 s
# after the pulse).
sed -e 's/^duration_s: .*/duration_s: 1.0/' -e 's/start_s: 2.0/start_s: 0.1/' \
    -e "s#robot: ../robots/humanoid.yaml#robot: $src/robots/humanoid.yaml#" \
    -e "s#description: ../controllers/#description: $src/controllers/#" \
    -e 's/width: 800/width: 320/' -e 's/height: 600/height: 240/' \
    "$src/scenarios/demo.yaml" >"$tmp/short.yaml"
"$mocca" sim "$tmp/short.yaml" --out "$tmp/run" --video >"$tmp/stdout" 2>"$tmp/stderr"; code=$?
check "short demo exits 0" "[ $code -eq 0 ]"
for f in metrics.json log.csv com_momentum.png contacts.png torques.png base.png video.mp4; do
  check "$f written" "[ -s \"$tmp/run/$f\" ]"
done
check "success true" "grep -q '\"success\": true' \"$tmp/run/metrics.json\""
check "impulse 12 N·s" "grep -q '\"push_impulse_ns\": 12' \"$tmp/run/metrics.json\""
check "csv header starts with t_s" "head -c 4 \"$tmp/run/log.csv\" | grep -q 't_s,'"
check "csv has 1001 rows" "[ \$(wc -l <\"$tmp/run/log.csv\") -eq 1002 ]"
check "png signature" "head -c 8 \"$tmp/run/contacts.png\" | od -An -tx1 | grep -q '89 50 4e 47 0d 0a 1a 0a'"
if command -v ffprobe >/dev/null; then
  frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$tmp/run/video.mp4")
  check "video has 31 frames at 30 fps over 1 s (got $frames)" "[ \"$frames\" -ge 30 ] && [ \"$frames\" -le 31 ]"
fi

# --controller replaces the scenario's controller description (here: the LQR momentum feedback),
# on 1 s of quiet balance (whose criteria a 1 s run can meet; the pushed short demo is not at rest
# within 0.9 s of its pulse under the LQR).
sed -e 's/^duration_s: .*/duration_s: 1.0/' \
    -e "s#robot: ../robots/humanoid.yaml#robot: $src/robots/humanoid.yaml#" \
    -e "s#description: ../controllers/#description: $src/controllers/#" \
    "$src/scenarios/balance.yaml" >"$tmp/balance.yaml"
"$mocca" sim "$tmp/balance.yaml" --controller "$src/controllers/default-lqr.yaml" --out "$tmp/lqr" \
  >/dev/null 2>&1; code=$?
check "--controller default-lqr: exits 0" "[ $code -eq 0 ]"
check "--controller reaches the run" "grep -q '\"controller\": \"wbc:default-lqr\"' \"$tmp/lqr/metrics.json\""
err=$("$mocca" sim "$tmp/short.yaml" --controller "$tmp/none.yaml" --out "$tmp/nolqr" 2>&1 >/dev/null); code=$?
check "--controller missing file: exit 2 naming it" "[ $code -eq 2 ] && grep -q \"$tmp/none.yaml\" <<<\"\$err\""

sed 's/peak_n: 120.0/peak_n: -5/' "$tmp/short.yaml" >"$tmp/bad.yaml"
err=$("$mocca" sim "$tmp/bad.yaml" --out "$tmp/badrun" 2>&1 >/dev/null); code=$?
check "negative push: exit 2" "[ $code -eq 2 ]"
check "error names file and field" "grep -q \"$tmp/bad.yaml: world.pushes\[0\].peak_n\" <<<\"\$err\""
check "no metrics.json after bad input" "[ ! -e \"$tmp/badrun/metrics.json\" ]"
sed 's/body: pelvis/body: tail/' "$tmp/short.yaml" >"$tmp/bad2.yaml"
err=$("$mocca" sim "$tmp/bad2.yaml" --out "$tmp/badrun2" 2>&1 >/dev/null); code=$?
check "unknown push body: exit 2 naming the file, listing bodies" "[ $code -eq 2 ] && grep -q \"$tmp/bad2.yaml: world.pushes\\[0\\].body: .tail.\" <<<\"\$err\" && grep -q 'tail' <<<\"\$err\" && grep -q 'pelvis' <<<\"\$err\""
check "no metrics.json after unknown body" "[ ! -e \"$tmp/badrun2/metrics.json\" ]"
check "unknown push body: MuJoCo's world is not listed as a robot body" "! grep -q 'are: world' <<<\"\$err\""
exit $fail
