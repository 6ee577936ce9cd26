#!/usr/bin/env bash
# Sweeps through a real single-node Slurm (tests/support/slurm.sh: munged, slurmctld, slurmd as
# root in a temporary folder): a 2-direction × 2-bisection push sweep on scenarios/push.yaml and
# a 2-run Monte-Carlo sweep, each run locally (process pool) and through sbatch (job arrays, the
# merge a dependent job), give byte-identical merged outputs; asking Slurm again with everything
# cached submits the merge alone. Skips (exit 77) where Slurm cannot start (not root, no packages).
# Usage: slurm_sweep_cli.sh MOCCA SOURCE_DIR
set -u
mocca="$1"; src="$2"
# shellcheck source=../support/cli.sh
source "$src/tests/support/cli.sh"
# shellcheck source=../support/slurm.sh
source "$src/tests/support/slurm.sh"
trap 'slurm_stop; rm -rf "$tmp"' EXIT
if ! slurm_start >"$tmp/slurm-start.txt"; then
  echo "SKIP: cannot start a single-node Slurm here: $(cat "$tmp/slurm-start.txt")"
  exit 77
fi
echo "slurm up: $(sinfo -h -o '%P %T %N')"

sed -e "s#robot: ../robots/humanoid.yaml#robot: $src/robots/humanoid.yaml#" \
    -e "s#description: ../controllers/#description: $src/controllers/#" \
    "$src/scenarios/push.yaml" >"$tmp/push.yaml"
sweep=(push-sweep "$tmp/push.yaml" --directions 2 --bisections 2 --duration 1.5 --quiet)
"$mocca" "${sweep[@]}" --out "$tmp/local" --jobs 2 >/dev/null 2>"$tmp/local.err"; lcode=$?
"$mocca" "${sweep[@]}" --out "$tmp/slurm" --slurm --wait --sbatch-arg=--partition=test \
    >/dev/null 2>"$tmp/slurm.err"; scode=$?
cat "$tmp/slurm.err"
check "local sweep exits 0 or 1 (got $lcode)" "[ $lcode -eq 0 ] || [ $lcode -eq 1 ]"
check "Slurm sweep's merge job exits as the local one ($scode)" "[ $scode -eq $lcode ]"
check "two arrays submitted (unpushed run; 2 directions)" \
  "grep -q 'stage 0: 1 jobs' \"$tmp/slurm.err\" && grep -q 'stage 1: 2 jobs' \"$tmp/slurm.err\""
for f in metrics.json sweep.csv; do
  check "$f identical locally and on Slurm" "cmp \"$tmp/local/$f\" \"$tmp/slurm/$f\""
done
check "the Slurm jobs' results are in its cache (3)" \
  "[ \$(ls \"$tmp\"/slurm/cache/*/result.json | wc -l) -eq 3 ]"
check "Slurm task logs written" "ls \"$tmp\"/slurm/slurm/stage1_*_1.out >/dev/null"
"$mocca" "${sweep[@]}" --out "$tmp/slurm" --slurm --wait >/dev/null 2>"$tmp/again.err"
check "asked again: the merge alone (every job cached)" \
  "grep -q 'every job is cached' \"$tmp/again.err\" && ! grep -q 'stage' \"$tmp/again.err\""
check "merged again: identical" "cmp \"$tmp/local/metrics.json\" \"$tmp/slurm/metrics.json\""

mc=(monte-carlo "$tmp/push.yaml" --runs 2 --duration 1.5 --quiet)
"$mocca" "${mc[@]}" --out "$tmp/mc-local" --jobs 2 >/dev/null 2>&1; lcode=$?
"$mocca" "${mc[@]}" --out "$tmp/mc-slurm" --slurm --wait >/dev/null 2>&1; scode=$?
check "Monte-Carlo: both complete (exit 0: $lcode, $scode)" "[ $lcode -eq 0 ] && [ $scode -eq 0 ]"
for f in metrics.json monte_carlo.csv; do
  check "Monte-Carlo $f identical locally and on Slurm" \
    "cmp \"$tmp/mc-local/$f\" \"$tmp/mc-slurm/$f\""
done
exit $fail
