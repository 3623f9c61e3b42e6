#!/usr/bin/env bash
# smd-check as a library author meets it: the default library is clean (its prefix relations fail
# only with --strict), a library with overlapping actions exits 3 with a witness, bad input exits 1.
#   test_smd_check.sh TOOLS_DIR DATA_DIR
set -uo pipefail
check=$1/smd-check
data=$2
library=$data/../../data/actions/default.library.json
source "$(dirname "${BASH_SOURCE[0]}")/tool_support.sh"

"$check" --help | grep -q -- "--strict" || fail "--help does not list --strict"
"$check" >/dev/null 2>&1; rc=$?
[[ $rc -eq 2 ]] || fail "no library should be a usage error (2), got $rc"

"$check" "$library" >"$scratch/report" || fail "default library should pass (exit 0)"
grep -q "9 prefix relations" "$scratch/report" || fail "default library report: $(head -1 "$scratch/report")"
"$check" --strict "$library" >/dev/null; rc=$?
[[ $rc -eq 3 ]] || fail "--strict on the default library should exit 3, got $rc"
"$check" --no-prefixes "$library" | grep -q "No overlaps" || fail "--no-prefixes should report no overlaps"

# Two actions sharing words: Walk-like and a forward stroke that Walk's first token already is.
cat >"$scratch/overlap.library.json" <<'JSON'
{"format": "smd-library/1", "actions": [
  {"name": "Walk", "pattern": "T_Z* T_Y+ T_X*"},
  {"name": "Hop", "pattern": "T_Z* T_Y+"}]}
JSON
"$check" --json "$scratch/overlap.library.json" >"$scratch/report.json"; rc=$?
[[ $rc -eq 3 ]] || fail "overlapping library should exit 3, got $rc"
jq -e '.clean == false and ([.findings[] | select(.kind == "subset" and .a == "Hop" and .b == "Walk")] | length == 1)' \
  "$scratch/report.json" >/dev/null || fail "expected Hop ⊂ Walk: $(cat "$scratch/report.json")"
jq -e '[.findings[] | select(.kind == "subset")][0].witness == ["T_Y"]' "$scratch/report.json" >/dev/null ||
  fail "expected the shortest witness T_Y"

printf '{"format": "smd-library/1", "actions": [{"name": "Walk", "pattern": "(T_Z"}]}' >"$scratch/bad.library.json"
"$check" "$scratch/bad.library.json" -o "$scratch/never" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] || fail "bad pattern should exit 1, got $rc"
grep -q "bad.library.json.*action 'Walk'" "$scratch/err" || fail "bad pattern message: $(cat "$scratch/err")"
[[ -e "$scratch/never" ]] && fail "a failed run left its report file"

echo "smd-check: $failures failure(s)"
[[ $failures -eq 0 ]]
