#!/usr/bin/env bash
# Runs that must fail, end to end on the humanoid (short cases): each exits 1 and its status
# names the criterion that failed, while a control run differing in the one cause passes that
# criterion. A push far beyond the bound falls; a sole on a low-friction tilted stone slips; a
# hierarchy without a contact task falls back once a foot is released; an arm held aside at the
# end leaves the posture twisted. Then a push sweep with real bisections: every impulse its
# bisection tried is re-run with `mocca sim` and must pass (exit 0) where the sweep says
# "survived" and fail (exit 1) where it says "failed". And --bodies names the option.
# Usage: verdicts_cli.sh MOCCA SOURCE_DIR
set -u
mocca="$1"; src="$2"
# shellcheck source=../support/cli.sh
source "$src/tests/support/cli.sh"

paths() {
  sed -e "s#robot: ../robots/humanoid.yaml#robot: $src/robots/humanoid.yaml#" \
      -e "s#description: ../controllers/#description: $src/controllers/#" "$@"
}
status() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["status"])' "$1/metrics.json"; }
# criterion DIR NAME: prints "pass" or "fail" for the criterion's verdict in DIR/metrics.json.
criterion() {
  python3 -c 'import json,sys
m = json.load(open(sys.argv[1]))
print(next("pass" if c["pass"] else "fail" for c in m["criteria"] if c["name"] == sys.argv[2]))' \
      "$1/metrics.json" "$2"
}

# humanoid_case NAME DURATION WORLD: runs $tmp/NAME.yaml, the humanoid with the default controller
# for DURATION s in the world whose YAML lines (indented by two) are WORLD; its exit code.
humanoid_case() {
  cat >"$tmp/$1.yaml" <<EOF
name: $1
robot: $src/robots/humanoid.yaml
duration_s: $2
world:
$3
controller:
  type: wbc
  description: $src/controllers/default.yaml
EOF
  "$mocca" sim "$tmp/$1.yaml" --out "$tmp/$1" >/dev/null 2>&1
}

# 1. A push far beyond the bound (150 N·s where the forward bound is ~ 25 N·s): a fall.
paths -e 's/^duration_s: .*/duration_s: 2.0/' -e 's/peak_n: 150.0/peak_n: 1500.0/' \
    "$src/scenarios/push.yaml" >"$tmp/far.yaml"
"$mocca" sim "$tmp/far.yaml" --out "$tmp/far" >/dev/null 2>&1; code=$?
check "far push: exit 1 (got $code)" "[ $code -eq 1 ]"
check "far push: status says it fell ($(status "$tmp/far"))" \
    "status \"$tmp/far\" | grep -q '^failed: fell at '"
check "far push: success false" "grep -q '\"success\": false' \"$tmp/far/metrics.json\""


# 2. Slip: the robot stands on a stone tilted 0.01 rad; with friction 0.002 (the stone's own,
#    by geom priority) its soles slide, with friction 1 they hold.
slip_case() {  # NAME FRICTION
  humanoid_case "$1" 1.0 "  ground: false
  stones:
    - {top_center_m: [0.0, 0.0, 0.0], half_extents_m: [1.0, 1.0, 0.1], rpy_rad: [0.0, 0.01, 0.0], friction: $2}"
}
slip_case slippery 0.002; code=$?
check "slip: exit 1 (got $code)" "[ $code -eq 1 ]"
check "slip: status names foot_slip_m ($(status "$tmp/slippery"))" \
    "status \"$tmp/slippery\" | grep -q 'foot_slip_m = '"
slip_case grippy 1.0
check "slip control (friction 1): foot_slip_m passes" "[ \"$(criterion "$tmp/grippy" foot_slip_m)\" = pass ]"

# 3. Fallback: a hierarchy without contact task and wrench cone lets a released contact carry a
#    wrench; a single-leg schedule releases the right foot at 0.75 s. The default hierarchy
#    does not fall back on the same schedule.
sed -e '/- type: contact$/,+2d' -e '/- type: wrench_cone$/,+1d' -e 's/^name: .*/name: no-contact-task/' \
    "$src/controllers/default.yaml" >"$tmp/no_contact.yaml"
check "the impossible hierarchy has no contact task" "! grep -q 'type: contact' \"$tmp/no_contact.yaml\""
fallback_case() {  # NAME DESCRIPTION
  paths -e 's/^duration_s: .*/duration_s: 1.0/' -e 's/shift_start_s: .*/shift_start_s: 0.1/' \
      -e 's/shift_duration_s: .*/shift_duration_s: 0.5/' -e 's/unload_duration_s: .*/unload_duration_s: 0.1/' \
      -e '/{body: base/d' -e 's/^  pushes:$/  pushes: []/' "$src/scenarios/single-leg.yaml" |
      sed "s#description: .*#description: $2#" >"$tmp/$1.yaml"
  "$mocca" sim "$tmp/$1.yaml" --out "$tmp/$1" >/dev/null 2>&1
}
fallback_case fallback "$tmp/no_contact.yaml"; code=$?
check "fallback: exit 1 (got $code)" "[ $code -eq 1 ]"
check "fallback: status names fallback_ticks and the reason ($(status "$tmp/fallback"))" \
    "status \"$tmp/fallback\" | grep -q 'fallback_ticks = [1-9][0-9]* (needs <= 0), first: an inactive contact carries a wrench'"
fallback_case no_fallback "$src/controllers/default.yaml"
check "fallback control (default hierarchy): fallback_ticks passes" \
    "[ \"$(criterion "$tmp/no_fallback" fallback_ticks)\" = pass ]"

# 4. A twisted end posture: 30 N sideways on the left forearm from 0.3 s until after the end.
twist_case() {  # NAME PEAK
  humanoid_case "$1" 1.5 "  pushes:
    - {body: left_forearm, direction: [0.0, 1.0, 0.0], shape: rectangular, peak_n: $2, start_s: 0.3, duration_s: 2.0}"
}
twist_case twisted 30.0; code=$?
check "twisted: exit 1 (got $code)" "[ $code -eq 1 ]"
check "twisted: status names posture_error_rad and a left shoulder joint ($(status "$tmp/twisted"))" \
    "status \"$tmp/twisted\" | grep -q 'posture_error_rad = .*worst: left_shoulder'"
twist_case untwisted 0.01
check "twist control (0.01 N): posture_error_rad passes" \
    "[ \"$(criterion "$tmp/untwisted" posture_error_rad)\" = pass ]"

# 5. The push sweep's verdicts, forward and backward, 3 bisections, trials of 4.1 s (at rest
#    within 3 s of the pulse's end is judged in full). Every impulse the bisection tried is
#    re-run with mocca sim.
paths "$src/scenarios/push.yaml" >"$tmp/push.yaml"
"$mocca" push-sweep "$tmp/push.yaml" --out "$tmp/sweep" --directions 2 --bisections 3 \
    --duration 4.1 >/dev/null 2>"$tmp/sweep.err"; sweep_code=$?
check "sweep: exit 0 or 1 (got $sweep_code)" "[ $sweep_code -eq 0 ] || [ $sweep_code -eq 1 ]"
check "sweep.csv starts with direction_rad" "head -c 14 \"$tmp/sweep/sweep.csv\" | grep -q '^direction_rad,'"
python3 - "$tmp/sweep/metrics.json" "$tmp/push.yaml" "$tmp" "$mocca" "$sweep_code" <<'PY' || fail=1
import json, math, subprocess, sys
m = json.load(open(sys.argv[1])); base = open(sys.argv[2]).read(); tmp = sys.argv[3]
bad = []
def need(cond, what):
    print(("ok: " if cond else "FAIL: ") + what)
    if not cond:
        bad.append(what)
def run(angle, impulse, tag):
    # The scenario's pulse (rectangular, 0.1 s) with this impulse and direction, 4.1 s.
    text = (base.replace("duration_s: 4.0", "duration_s: 4.1")
                .replace("direction: [1.0, 0.0, 0.0]",
                         f"direction: [{math.cos(angle):.17g}, {math.sin(angle):.17g}, 0.0]")
                .replace("peak_n: 150.0", f"peak_n: {impulse / 0.1:.17g}"))
    path = f"{tmp}/rerun_{tag}.yaml"
    open(path, "w").write(text)
    return subprocess.run([sys.argv[4], "sim", path, "--out", f"{tmp}/rerun_{tag}"],
                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode
need(m["unpushed_survived"] is True, "the unpushed run passes its criteria")
need(m["trials"] == 1 + 2 * 3, "trials: the unpushed run plus 3 per direction")
passed = failed = 0
for k, d in enumerate(m["directions"]):
    b, lo, hi, a = d["capture_point_bound_ns"], d["survived_ns"], d["failed_ns"], d["direction_rad"]
    need(abs((hi - lo) - 2 * b / 8) < 1e-9, f"3 bisections leave a bracket of bound / 4 at {a:.2f} rad")
    if lo > 0:  # tried and survived
        code = run(a, lo, f"{k}_lo")
        need(code == 0, f"{a:.2f} rad, {lo:.2f} N·s (survived in the sweep): sim exits 0 (got {code})")
        passed += 1
    if hi < 2 * b - 1e-9:  # tried and failed
        code = run(a, hi, f"{k}_hi")
        need(code == 1, f"{a:.2f} rad, {hi:.2f} N·s (failed in the sweep): sim exits 1 (got {code})")
        failed += 1
need(passed >= 1 and failed >= 1, f"both verdicts exercised ({passed} survived, {failed} failed)")
ok = min(d["ratio"] for d in m["directions"]) >= 0.5
need(m["success"] == ok and int(sys.argv[5]) == (0 if ok else 1), "sweep exit code follows its verdict")
sys.exit(1 if bad else 0)
PY

# 6. An unknown --bodies entry is the command line's error, and `world` is no robot body.
err=$("$mocca" push-sweep "$tmp/push.yaml" --out "$tmp/badbody" --directions 1 --bisections 1 \
    --bodies base,tail 2>&1 >/dev/null); code=$?
check "--bodies tail: exit 2 (got $code)" "[ $code -eq 2 ]"
check "--bodies tail: the error names the option" "grep -q -- '--bodies: .tail.' <<<\"\$err\""
check "--bodies tail: world is not listed" "! grep -q 'world' <<<\"\$err\""
check "--bodies tail: no metrics.json" "[ ! -e \"$tmp/badbody/metrics.json\" ]"
echo "$err"
exit $fail
