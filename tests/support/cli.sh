# Shared by the CLI tests (tests/cli/*.sh), sourced after `mocca="$1"; src="$2"`:
# check NAME EXPR records a failure in $fail; $tmp is a scratch folder removed on exit.
fail=0
check() { if ! eval "$2"; then echo "FAIL: $1"; fail=1; else echo "ok: $1"; fi; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
