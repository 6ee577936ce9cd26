#!/usr/bin/env bash
# mocca plan end to end: outputs of a solved plan, exit codes of a bad and an infeasible plan.
# Usage: plan.sh MOCCA_BINARY SOURCE_DIR
set -euo pipefail
mocca="$1"
src="$2"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$mocca" plan "$src/plans/jump.yaml" --out "$out/jump" || fail "jump did not solve"
for f in metrics.json trajectory.csv com.png momentum.png forces.png cops.png; do
  [[ -s "$out/jump/$f" ]] || fail "missing $f"
done
grep -q '"success": true' "$out/jump/metrics.json" || fail "success not true"
grep -q '"status": "solved"' "$out/jump/metrics.json" || fail "status not solved"
head -1 "$out/jump/trajectory.csv" | grep -q '^t_s,com_x_m,' || fail "bad CSV header"
head -1 "$out/jump/trajectory.csv" | grep -q ",l_x_ns,l_y_ns,l_z_ns,kappa_x_nms,kappa_y_nms,kappa_z_nms,ldot_x_n," \
  || fail "the momentum columns are not named as in a simulated run's log (l_x_ns, kappa_x_nms, ldot_x_n)"
rows=$(($(wc -l < "$out/jump/trajectory.csv") - 1))
[[ "$rows" -eq 4001 ]] || fail "expected 4001 rows at 1 kHz over 4 s, got $rows"

# The CSV's last row is at T, never past it (where every foot would show inactive), also when T is
# not a multiple of 1 ms: 2.9999999995 s (1 ms steps would overshoot it) and 2.0005 s.
for T in 2.9999999995 2.0005; do
  cat > "$out/t.yaml" <<YAML
mass_kg: 70
duration_s: $T
effectors:
  - name: left_foot
    half_extents_m: [0.11, 0.06]
    contacts: [{start_s: 0, end_s: $T, position_m: [0, 0.1, 0]}]
  - name: right_foot
    half_extents_m: [0.11, 0.06]
    contacts: [{start_s: 0, end_s: $T, position_m: [0, -0.1, 0]}]
YAML
  "$mocca" plan "$out/t.yaml" --out "$out/t" 2> /dev/null || fail "T = $T did not solve"
  csv="$out/t/trajectory.csv"
  rows=$(($(wc -l < "$csv") - 1))
  want=$([[ "$T" == 2.0005 ]] && echo 2002 || echo 3001)
  [[ "$rows" -eq "$want" ]] || fail "T = $T: $rows rows, expected $want"
  awk -F, -v T="$T" 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i ~ /_active$/) a[i] = 1; next }
    { last = $0; t = $1 } END { split(last, f, ",");
      if (t + 0 > T + 0 || (T - t) > 1e-9) { print "last t_s " t " vs T " T; exit 1 }
      for (i in a) if (f[i] != 1) { print "column " i " inactive in the last row"; exit 1 } }' \
    "$csv" || fail "T = $T: bad last row"
done

# Bad input: exit code 2 and a message naming the field.
cat > "$out/bad.yaml" <<'YAML'
mass_kg: 70
duration_s: 1.0
effectors:
  - name: left_foot
    half_extents_m: [0.1, 0.05]
    contacts: [{start_s: 0, end_s: 2, position_m: [0, 0, 0]}]
YAML
set +e
msg=$("$mocca" plan "$out/bad.yaml" --out "$out/bad" 2>&1)
code=$?
set -e
[[ "$code" -eq 2 ]] || fail "bad plan: exit code $code, expected 2"
echo "$msg" | grep -q 'effectors\[0\] (left_foot).contacts\[0\].end_s' || fail "bad plan message: $msg"

# A plan for the humanoid whose sole differs from the robot's: exit code 2, the field named.
cat > "$out/sole.yaml" <<YAML
robot: $src/robots/humanoid.yaml
duration_s: 1.0
effectors:
  - name: left_foot
    half_extents_m: [0.11, 0.06]
    contacts: [{start_s: 0, end_s: 1, position_m: [0, 0.1, 0]}]
  - name: right_foot
    half_extents_m: [0.13, 0.06]
    contacts: [{start_s: 0, end_s: 1, position_m: [0, -0.1, 0]}]
YAML
set +e
msg=$("$mocca" plan "$out/sole.yaml" --out "$out/sole" 2>&1)
code=$?
set -e
[[ "$code" -eq 2 ]] || fail "sole mismatch: exit code $code, expected 2"
echo "$msg" | grep -q 'effectors\[1\] (right_foot).contacts\[0\].half_extents_m' ||
  fail "sole mismatch message: $msg"
grep -q '"plan_alignment"' "$out/jump/metrics.json" || fail "jump: no plan_alignment"
grep -q '"max_hip_distance_above_m"' "$out/jump/metrics.json" || fail "jump: no hip check"

# Infeasible: exit code 1, success false, worst constraints named, no trajectory.
cat > "$out/infeasible.yaml" <<'YAML'
mass_kg: 70
duration_s: 2.0
effectors:
  - name: left_foot
    half_extents_m: [0.11, 0.06]
    friction: 0.3
    contacts: [{start_s: 0, end_s: 2, position_m: [0, 0, 0], rpy_rad: [0, 0.8727, 0]}]
YAML
set +e
"$mocca" plan "$out/infeasible.yaml" --out "$out/inf" 2> /dev/null
code=$?
set -e
[[ "$code" -eq 1 ]] || fail "infeasible plan: exit code $code, expected 1"
grep -q '"success": false' "$out/inf/metrics.json" || fail "infeasible: success not false"
grep -q '"status": "infeasible"' "$out/inf/metrics.json" || fail "infeasible: wrong status"
grep -q '"constraint":' "$out/inf/metrics.json" || fail "infeasible: no constraint named"
[[ ! -e "$out/inf/trajectory.csv" ]] || fail "infeasible: a trajectory was written"
echo "plan.sh: ok"
