#!/usr/bin/env bash
# mocca model info / bad input, end to end: figures, exit codes and one-line errors.
# Usage: model_cli.sh MOCCA SOURCE_DIR
set -u
mocca="$1"; src="$2"
# shellcheck source=../support/cli.sh
source "$src/tests/support/cli.sh"

out=$("$mocca" model info "$src/robots/humanoid.yaml")
check "humanoid info exits 0" "[ $? -eq 0 ]"
check "humanoid nv = 30, 24 actuated" "grep -q 'nv = 30, actuated = 24' <<<\"\$out\""
check "humanoid mass 73.6 kg" "grep -q '73.6 kg' <<<\"\$out\""
check "humanoid soles listed" "grep -q 'sole half-extents 0.110 x 0.060 m' <<<\"\$out\""
json=$("$mocca" model info "$src/robots/humanoid.yaml" --json)
check "json has total_mass_kg" "grep -q '\"total_mass_kg\": 73.6' <<<\"\$json\""

if [ -d "$src/../shared/robots/talos" ]; then
  out=$("$mocca" model info "$src/robots/talos.yaml")
  check "talos reduced nv = 36, 94.0 kg" "grep -q 'nv = 36' <<<\"\$out\" && grep -q '94.0 kg' <<<\"\$out\""
  out=$("$mocca" model info "$src/robots/talos_full.yaml")
  check "talos full nv = 50, 12 passive" "grep -q 'nv = 50, actuated = 32, passive joints = 12' <<<\"\$out\""
else
  echo "skip: ../shared absent, TALOS not checked"
fi

bad() {  # bad NAME YAML EXPECTED-FRAGMENT
  printf '%s\n' "$2" >"$tmp/$1.yaml"
  err=$("$mocca" model info "$tmp/$1.yaml" 2>&1 >/dev/null); code=$?
  check "$1: exit 2" "[ $code -eq 2 ]"
  check "$1: one line naming file and '$3'" "[ \$(wc -l <<<\"\$err\") -eq 1 ] && grep -q \"$tmp/$1.yaml\" <<<\"\$err\" && grep -q -- \"$3\" <<<\"\$err\""
}
model="$src/models/humanoid/humanoid.xml"
feet="feet:
  - name: left_foot
    site: left_sole
    half_extents: [0.1, 0.05]"
bad unknown_key "name: r
model: $model
base: pelvis
colour: red
$feet" "unknown key 'colour'"
bad wrong_type "name: r
model: $model
base: pelvis
$feet
    friction: lots" "feet\[0\].friction: expected a number, got 'lots'"
bad missing_field "name: r
model: $model
$feet" "base: missing required field"
bad unknown_body "name: r
model: $model
base: hips
$feet" "'hips' is not in the model (it has: world, pelvis"
bad bad_sole "name: r
model: $model
base: pelvis
feet:
  - name: left_foot
    site: left_sole
    half_extents: [0.0, 0.05]" "half_extents: sole half-extents must be positive"
bad missing_model "name: r
model: nothere.xml
base: pelvis
$feet" "model file not found"
printf '<mujoco><worldbody><body>\n' >"$tmp/broken.xml"
bad malformed_model "name: r
model: broken.xml
base: pelvis
$feet" "MuJoCo cannot load the model"
printf 'name: [r\n' >"$tmp/malformed.yaml"
err=$("$mocca" model info "$tmp/malformed.yaml" 2>&1 >/dev/null); code=$?
check "malformed yaml: exit 2 with line number" "[ $code -eq 2 ] && grep -q 'malformed YAML at line' <<<\"\$err\""
err=$("$mocca" model info "$tmp/none.yaml" 2>&1 >/dev/null); code=$?
check "missing file: exit 2" "[ $code -eq 2 ] && grep -q 'no such file' <<<\"\$err\""
"$mocca" frobnicate >/dev/null 2>&1; code=$?
check "unknown command: exit 2" "[ $code -eq 2 ]"
"$mocca" --help >/dev/null; code=$?
check "--help: exit 0" "[ $code -eq 0 ]"
exit $fail
