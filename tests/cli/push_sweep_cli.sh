#!/usr/bin/env bash
# mocca push-sweep on one foot, end to end on the humanoid with a quicker single-leg schedule:
# the metrics name the single support and the stance sole, every direction's bisection bracket
# lies in [0, 2 × bound] with the width one step leaves, the single-support bound is positive and
# below the double-support bound sideways; a push before the lift is an input error (exit 2).
# Usage: push_sweep_cli.sh MOCCA SOURCE_DIR
set -u
mocca="$1"; src="$2"
# shellcheck source=../support/cli.sh
source "$src/tests/support/cli.sh"

# Lifted at 0.2 + 1.0 + 0.3 + 0.05 + 0.5 = 2.05 s; the push at 2.3 s.
sed -e 's/shift_start_s: .*/shift_start_s: 0.2/' -e 's/shift_duration_s: .*/shift_duration_s: 1.0/' \
    -e 's/start_s: 4.0/start_s: 2.3/' \
    -e "s#robot: ../robots/humanoid.yaml#robot: $src/robots/humanoid.yaml#" \
    -e "s#description: ../controllers/#description: $src/controllers/#" \
    "$src/scenarios/single-leg.yaml" >"$tmp/single.yaml"
"$mocca" push-sweep "$tmp/single.yaml" --out "$tmp/single" --directions 4 --bisections 1 \
    --duration 3.0 >"$tmp/single.out" 2>"$tmp/single.err"; code=$?
check "single-leg sweep exits 0 or 1 (got $code)" "[ $code -eq 0 ] || [ $code -eq 1 ]"
for f in metrics.json sweep.csv sweep.png; do
  check "$f written" "[ -s \"$tmp/single/$f\" ]"
done
check "trial directory removed" "[ ! -e \"$tmp/single/trial\" ]"
check "sweep.csv: header and 4 rows" "[ \$(wc -l <\"$tmp/single/sweep.csv\") -eq 5 ]"

sed -e "s#robot: ../robots/humanoid.yaml#robot: $src/robots/humanoid.yaml#" \
    -e "s#description: ../controllers/#description: $src/controllers/#" \
    "$src/scenarios/push.yaml" >"$tmp/double.yaml"
"$mocca" push-sweep "$tmp/double.yaml" --out "$tmp/double" --directions 4 --bisections 0 \
    --duration 1.5 >/dev/null 2>"$tmp/double.err"; code=$?
check "double-support bounds: exits 0 or 1 (got $code)" "[ $code -eq 0 ] || [ $code -eq 1 ]"

# The unpushed single-leg run as mocca sim judges it: the sweep's first push alone, with a
# vanishing force (a file needs a positive one); 3 s as the sweep's trials.
sed -e 's/^duration_s: .*/duration_s: 3.0/' -e '/start_s: 2.3/!{/{body: base/d}' \
    -e 's/peak_n: [0-9.]*/peak_n: 1e-9/' "$tmp/single.yaml" >"$tmp/unpushed.yaml"
"$mocca" sim "$tmp/unpushed.yaml" --out "$tmp/unpushed" >/dev/null 2>&1; unpushed_code=$?
python3 - "$tmp/single/metrics.json" "$tmp/double/metrics.json" "$unpushed_code" <<'PY' || fail=1
import json, math, sys
s = json.load(open(sys.argv[1]))
d = json.load(open(sys.argv[2]))
bad = []
def need(cond, what):
    print(("ok: " if cond else "FAIL: ") + what)
    if not cond:
        bad.append(what)
need(s["support"] == "single" and s["support_soles"] == ["left_foot"], "single support on left_foot")
need(d["support"] == "double" and len(d["support_soles"]) == 2, "double support on two soles")
# The unpushed run is judged by the single-leg criteria, as `mocca sim` judges it (exit code).
unpushed_ok = int(sys.argv[3]) == 0
need(s["unpushed_survived"] == unpushed_ok,
     f"the sweep's unpushed verdict ({s['unpushed_survived']}) is mocca sim's (exit {sys.argv[3]})")
need(abs(s["push_start_s"] - 2.3) < 1e-12 and abs(s["push_duration_s"] - 0.03) < 1e-12,
     "the scenario's first push: 2.3 s, 30 ms")
need(s["trial_duration_s"] == 3.0 and s["bisections"] == 1, "trial duration and bisections")
need(s["trials"] == (1 + 4 if unpushed_ok else 1) and d["trials"] == 1,
     "trials: the unpushed run plus one per step (none when it fails)")
need(len(s["directions"]) == 4 and len(d["directions"]) == 4, "4 directions each")
for e in s["directions"]:
    b, lo, hi = e["capture_point_bound_ns"], e["survived_ns"], e["failed_ns"]
    a = e["direction_rad"]
    need(b > 0 and math.isfinite(b), f"single bound positive at {a:.2f} rad ({b:.2f} N·s)")
    if unpushed_ok:
        need(0 <= lo < hi <= 2 * b + 1e-9, f"0 <= survived < failed <= 2 bound at {a:.2f} rad")
        need(abs((hi - lo) - b) < 1e-9, f"one bisection leaves a bracket of width bound at {a:.2f}")
    else:  # nothing survives a scenario that fails without a push
        need(lo == 0 and hi == 0, f"no bisection after a failed unpushed run at {a:.2f} rad")
    need(abs(e["ratio"] - lo / b) < 1e-12, f"ratio = survived / bound at {a:.2f} rad")
for e in d["directions"]:
    need(e["survived_ns"] == 0 and e["failed_ns"] == 2 * e["capture_point_bound_ns"],
         f"no bisection: bracket [0, 2 bound] at {e['direction_rad']:.2f} rad")
# Sideways (+y, -y) the stance sole's edge is nearer than the far sole's outer edge.
for k in (1, 3):
    sb = s["directions"][k]["capture_point_bound_ns"]
    db = d["directions"][k]["capture_point_bound_ns"]
    need(0 < sb < db, f"direction {k}: single bound {sb:.2f} < double bound {db:.2f} N·s")
need(s["success"] == (unpushed_ok and min(e["ratio"] for e in s["directions"]) >= 0.5),
     "success iff the unpushed run passes and every ratio >= 0.5")
if not unpushed_ok:
    need(s["status"] == "fails without a push", "status: fails without a push")
sys.exit(1 if bad else 0)
PY

sed 's/start_s: 2.3/start_s: 1.0/' "$tmp/single.yaml" >"$tmp/early.yaml"
err=$("$mocca" push-sweep "$tmp/early.yaml" --out "$tmp/early" --directions 1 --bisections 1 \
    2>&1 >/dev/null); code=$?
check "push before the lift: exit 2" "[ $code -eq 2 ]"
check "error names file and field" "grep -q \"$tmp/early.yaml: world.pushes\[0\].start_s\" <<<\"\$err\""
check "no metrics.json after bad input" "[ ! -e \"$tmp/early/metrics.json\" ]"
exit $fail
