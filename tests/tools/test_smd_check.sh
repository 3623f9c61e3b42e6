#!/usr/bin/env bash
# smd-check as a library author meets it: the default library's actions are clean (their prefix
# relations fail only with --strict), a library with overlapping actions or roles exits 3 with a
# witness, state problems (§6.3.3: irreversible changes, unreachable actions) exit 3, bad input
# exits 1.
#   test_smd_check.sh TOOLS_DIR DATA_DIR
set -uo pipefail
check=$1/smd-check
data=$2
library=$data/../../data/actions/default.library.json
source "$(dirname "${BASH_SOURCE[0]}")/tool_support.sh"

"$check" --help | grep -q -- "--strict" || fail "--help does not list --strict"
"$check" >/dev/null 2>&1; rc=$?
[[ $rc -eq 2 ]] || fail "no library should be a usage error (2), got $rc"

# The default library's actions are clean: only prefix relations, which fail only with --strict.
# (Its interactions' roles are checked below on a library of this test's own.)
"$check" --no-roles "$library" >"$scratch/report" || fail "default library's actions should pass (exit 0)"
grep -q "9 prefix relations" "$scratch/report" || fail "default library report: $(head -1 "$scratch/report")"
"$check" --strict --no-roles "$library" >/dev/null; rc=$?
[[ $rc -eq 3 ]] || fail "--strict on the default library should exit 3, got $rc"
"$check" --no-prefixes --no-roles "$library" | grep -q "No overlaps" || fail "--no-prefixes should report no overlaps"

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

# Interaction roles are checked against the actions (except the one each performs) and against the
# roles of other interactions (not their own interaction's), and listed as "Interaction/role k".
cat >"$scratch/roles.library.json" <<'JSON'
{"format": "smd-library/1", "actions": [
  {"name": "Greet", "pattern": "T_X T_N_X"},
  {"name": "Hop", "pattern": "T_Y+"}],
 "interactions": [
  {"name": "Meet", "roles": [{"action": "Greet", "pattern": "T_X T_N_X"}, {"action": "Greet", "pattern": "T_X T_N_X"}]},
  {"name": "Leap", "roles": [{"action": "Hop", "pattern": "T_X T_N_X"}, {"action": "Hop", "pattern": "T_Y+"}]}]}
JSON
"$check" --json --no-prefixes "$scratch/roles.library.json" >"$scratch/roles.json"; rc=$?
[[ $rc -eq 3 ]] || fail "overlapping roles should exit 3, got $rc"
pairs=$(jq -c '[.findings[] | "\(.kind) \(.a) | \(.b)"]' "$scratch/roles.json")
expected='["equal Greet | Leap/role 0","equal Meet/role 0 | Leap/role 0","equal Meet/role 1 | Leap/role 0"]'
[[ "$pairs" == "$expected" ]] || fail "role findings: $pairs, expected $expected"
"$check" --no-prefixes "$scratch/roles.library.json" >"$scratch/roles.txt"
grep -q "equal: 'Greet' and 'Leap/role 0' accept the same words" "$scratch/roles.txt" ||
  fail "role findings not listed by name: $(cat "$scratch/roles.txt")"
"$check" --no-roles "$scratch/roles.library.json" >"$scratch/roles.txt"; rc=$?
[[ $rc -eq 0 ]] || fail "--no-roles should leave the roles out (exit 0), got $rc: $(cat "$scratch/roles.txt")"
grep -q "No overlaps" "$scratch/roles.txt" || fail "--no-roles report: $(cat "$scratch/roles.txt")"

# Behaviour constraints (§6.3.3): Stand, Fall, Get Up is clean; without Get Up, Fall's change is
# irreversible (exit 3); an action needing a variable nobody sets is unreachable; --no-states skips it.
stand='{"name": "Stand", "pattern": "T_STILL+", "requires": {"standing": true}}'
fall='{"name": "Fall", "pattern": "T_N_Y+", "requires": {"standing": true}, "sets": {"standing": false}}'
get_up='{"name": "Get Up", "pattern": "T_Y+", "requires": {"standing": false}, "sets": {"standing": true}}'
crawl='{"name": "Crawl", "pattern": "T_Z+", "requires": {"standing": false}}'
sit='{"name": "Sit", "pattern": "T_N_Z", "requires": {"seated": true}}'
state_library() { # FILE ACTION...
  local file=$1 list
  shift
  list=$(IFS=,; echo "$*")
  printf '{"format": "smd-library/1", "initial_state": {"standing": true}, "actions": [%s]}\n' "$list" >"$file"
}
state_library "$scratch/stand.library.json" "$stand" "$fall" "$get_up" "$crawl"
"$check" "$scratch/stand.library.json" >"$scratch/states.txt"; rc=$?
[[ $rc -eq 0 ]] || fail "Stand/Fall/Get Up should pass, got $rc: $(cat "$scratch/states.txt")"
grep -q "^States: 1 variable (exact search, 2 reachable states), no problems." "$scratch/states.txt" ||
  fail "Stand/Fall/Get Up state report: $(cat "$scratch/states.txt")"
grep -q "^States: " <("$check" --no-roles "$library") || fail "the report has no state analysis"

state_library "$scratch/fall.library.json" "$stand" "$fall" "$crawl"
"$check" "$scratch/fall.library.json" >"$scratch/states.txt"; rc=$?
[[ $rc -eq 3 ]] || fail "an irreversible change should exit 3, got $rc"
grep -q "irreversible: 'Fall' sets standing=false and no action or role sets it back to true" "$scratch/states.txt" ||
  fail "irreversible report: $(cat "$scratch/states.txt")"
grep -q "unreachable" "$scratch/states.txt" && fail "Crawl is reachable after Fall: $(cat "$scratch/states.txt")"
"$check" --json "$scratch/fall.library.json" >"$scratch/states.json"
jq -e '.clean == false and .states.exact == true and .states.variables == ["standing"] and
       .states.findings == [{"kind": "irreversible", "name": "Fall", "variable": "standing", "value": false}]' \
  "$scratch/states.json" >/dev/null || fail "irreversible JSON: $(cat "$scratch/states.json")"
"$check" --no-states "$scratch/fall.library.json" >"$scratch/states.txt"; rc=$?
[[ $rc -eq 0 ]] || fail "--no-states should leave the state problems out (exit 0), got $rc"
grep -q "States" "$scratch/states.txt" && fail "--no-states still reports states: $(cat "$scratch/states.txt")"
"$check" --json --no-states "$scratch/fall.library.json" | jq -e 'has("states") | not' >/dev/null ||
  fail "--no-states --json still has states"

state_library "$scratch/sit.library.json" "$stand" "$fall" "$get_up" "$sit"
"$check" "$scratch/sit.library.json" >"$scratch/states.txt"; rc=$?
[[ $rc -eq 3 ]] || fail "an unreachable action should exit 3, got $rc"
grep -q "unreachable: 'Sit' requires seated=true, which no character ever has: nothing sets it to true and it starts false" \
  "$scratch/states.txt" || fail "unreachable report: $(cat "$scratch/states.txt")"
"$check" --json "$scratch/sit.library.json" >"$scratch/states.json"
jq -e '.states.findings == [{"kind": "unreachable", "name": "Sit", "variable": "seated", "value": true,
          "cause": "value", "never_set": true, "requires": {"seated": true}}]' "$scratch/states.json" >/dev/null ||
  fail "unreachable JSON: $(cat "$scratch/states.json")"

printf '{"format": "smd-library/1", "actions": [{"name": "Walk", "pattern": "(T_Z"}]}' >"$scratch/bad.library.json"
"$check" "$scratch/bad.library.json" -o "$scratch/never" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] || fail "bad pattern should exit 1, got $rc"
grep -q "bad.library.json.*action 'Walk'" "$scratch/err" || fail "bad pattern message: $(cat "$scratch/err")"
[[ -e "$scratch/never" ]] && fail "a failed run left its report file"

echo "smd-check: $failures failure(s)"
[[ $failures -eq 0 ]]
