#!/usr/bin/env bash
# End-to-end test of `mocca qp solve`, `mocca qp fuzz` and `mocca bench hqp`: exit codes and
# outputs.
# Usage: bash qp_cli.sh <path-to-mocca> <source-dir>
set -u
MOCCA="$1"
SRC="$2"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

out="$("$MOCCA" qp solve "$SRC/examples/hqp/two_tasks.json")" || fail "solve of the example exited $?"
grep -q '^status: optimal' <<<"$out" || fail "no 'status: optimal' in: $out"
# The lexicographic optimum is (1, −9, 8); printed to 17 digits, so compared to rounding.
awk '/^x: / { ok = ($2 - 1)^2 + ($3 + 9)^2 + ($4 - 8)^2 < 1e-24 } END { exit !ok }' <<<"$out" ||
  fail "unexpected solution in: $out"
[ "$(grep -c '^[123] ' <<<"$out")" = 3 ] || fail "expected 3 level rows in: $out"

json="$("$MOCCA" qp solve --json --reference "$SRC/examples/hqp/two_tasks.json")" || fail "--json exited $?"
python3 - "$json" <<'PY' || fail "bad --json output"
import json, sys
j = json.loads(sys.argv[1])
assert j["status"] == "optimal" and j["success"] is True
assert len(j["levels"]) == 3 and len(j["x"]) == 3
assert j["lexicographic_error"] < 1e-9
PY

# A bad file: exit code 2 and a message naming the field.
printf '{"format": "mocca-hqp", "version": 1, "n": 2, "levels": [{"equalities": {"A": [[1, 2, 3]], "b": [1]}}]}' >"$TMP/bad.json"
"$MOCCA" qp solve "$TMP/bad.json" 2>"$TMP/err" && fail "bad file accepted"
"$MOCCA" qp solve "$TMP/bad.json" 2>/dev/null; [ $? -eq 2 ] || fail "bad file: exit code not 2"
grep -q 'levels\[0\].equalities.A\[0\]' "$TMP/err" || fail "message does not name the field: $(cat "$TMP/err")"
# NaN in the matrix: loads, rejected by the solver with exit code 2.
printf '{"format": "mocca-hqp", "version": 1, "n": 2, "levels": [{"equalities": {"A": [[1, "nan"]], "b": [1]}}]}' >"$TMP/nan.json"
"$MOCCA" qp solve "$TMP/nan.json" 2>"$TMP/err2"; [ $? -eq 2 ] || fail "NaN file: exit code not 2"
grep -q 'bad_input' "$TMP/err2" || fail "NaN file: no bad_input in $(cat "$TMP/err2")"
"$MOCCA" qp solve "$TMP/missing.json" 2>/dev/null; [ $? -eq 2 ] || fail "missing file: exit code not 2"

# The benchmark prints the pinned JSON (a short run).
bench="$("$MOCCA" bench hqp --cold 5 --ticks 20 --oracle-every 5)" || fail "bench exited $?"
python3 - "$bench" <<'PY' || fail "bad bench JSON: $bench"
import json, sys
j = json.loads(sys.argv[1])
assert j["benchmark"] == "hqp"
for case, n in (("cold", 5), ("warm", 20), ("warm_from_solution", 20), ("cold_saturated", 5),
                ("warm_saturated", 20)):
    c = j["cases"][case]
    assert set(c) == {"median_us", "p99_us", "max_us", "n", "mean_iterations"}, c
    assert c["n"] == n and 0 < c["median_us"] <= c["p99_us"] <= c["max_us"]
assert 0 <= j["max_lexicographic_error"] < 1e-8
for key in ("warm_levels", "warm_from_solution_levels", "warm_saturated_levels"):
    assert [lv["level"] for lv in j[key]][-1] == "minimal norm", j[key]
PY
# The fuzzer: its default run (200 degenerate hierarchies × 100 ticks, warm against cold and
# the reference cascade) finds nothing wrong and says what it compared; bad counts exit 2.
fuzz="$("$MOCCA" qp fuzz --fail-dir "$TMP/fuzz")" || fail "qp fuzz exited $?: $fuzz"
python3 - "$fuzz" <<'PY' || fail "bad fuzz JSON: $fuzz"
import json, sys
j = json.loads(sys.argv[1])
assert j["fuzz"] == "hqp" and j["trials"] == 200 and j["ticks"] == 20000, j
assert j["wrong_ticks"] == 0 and j["first_wrong"] == [], j
assert j["oracle_compared"] + j["ill_conditioned_compared"] == 800 and j["oracle_failures"] == 0, j
assert 0 <= j["max_warm_cold_difference"] < 1e-8 and 0 <= j["max_lexicographic_error"] < 1e-7, j
PY
[ -z "$(ls -A "$TMP/fuzz")" ] || fail "qp fuzz wrote problem files without a wrong tick"
"$MOCCA" qp fuzz --trials 0 2>/dev/null; [ $? -eq 2 ] || fail "qp fuzz --trials 0: exit code not 2"
"$MOCCA" qp fuzz --max-variables 2 2>/dev/null; [ $? -eq 2 ] || fail "qp fuzz --max-variables 2: exit code not 2"
# Larger hierarchies, a short run: up to 40 variables and 6 levels.
big="$("$MOCCA" qp fuzz --trials 40 --ticks 30 --max-variables 40 --max-levels 6)" || fail "qp fuzz (40 variables) exited $?: $big"
grep -q '"wrong_ticks": 0' <<<"$big" || fail "qp fuzz (40 variables): $big"
echo "qp_cli: ok"
