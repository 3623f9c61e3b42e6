#!/usr/bin/env bash
# smd-synth --effort as a classifier author meets it: a small Effort-labelled dataset whose manifest
# (smd-laban-dataset/1) lists every take written, with valid labels and ranges; the same seed gives
# the same bytes, another seed other gestures; bad arguments are usage errors (2) that write nothing;
# a script with efforts on its actions still synthesizes.
#   test_smd_synth_effort.sh TOOLS_DIR DATA_DIR
set -uo pipefail
tools=$1
synth=$tools/smd-synth
source "$(dirname "${BASH_SOURCE[0]}")/tool_support.sh"

"$synth" --help | grep -q -- "--effort" || fail "--help does not list --effort"
"$synth" --help | grep -q -- "--performers" || fail "--help does not list --performers"

"$synth" --effort "$scratch/a" --performers 2 --repetitions 1 --free 1 --seed 7 -q 2>"$scratch/err" ||
  fail "--effort failed: $(cat "$scratch/err")"
[[ -s "$scratch/err" ]] && fail "-q printed: $(cat "$scratch/err")"
manifest=$scratch/a/dataset.json
jq -e '.format == "smd-laban-dataset/1"' "$manifest" >/dev/null || fail "the manifest is not smd-laban-dataset/1"
# 2 performers × 8 Drives × (11 patterns × 1 + 1 free curve)
n=$(jq '.examples | length' "$manifest")
[[ $n -eq 192 ]] || fail "expected 192 examples, got $n"
files=$(cd "$scratch/a" && find . -name '*.smd.json' | sed 's|^\./||' | sort)
listed=$(jq -r '.examples[].take' "$manifest" | sort)
[[ "$files" == "$listed" ]] || fail "the manifest does not list exactly the takes written"
[[ $(echo "$files" | grep -c '^p1/') -eq 96 ]] || fail "p1 should have 96 takes"
[[ -s "$scratch/a/p2/circle-punch-1.smd.json" ]] || fail "missing p2/circle-punch-1.smd.json"
[[ -s "$scratch/a/p1/free-float-1.smd.json" ]] || fail "missing p1/free-float-1.smd.json"
jq -e '[.examples[] | (.space, .time, .weight) | select(. != 1 and . != -1)] | length == 0' "$manifest" >/dev/null ||
  fail "every example should be labelled ±1 on Space, Time and Weight"
jq -e '[.examples[] | select(.first >= .last)] | length == 0' "$manifest" >/dev/null || fail "an empty range"
jq -e '[.examples[] | . as $e | select($e.take | startswith($e.performer + "/" + $e.shape + "-") | not)] | length == 0' \
  "$manifest" >/dev/null || fail "take names do not follow <performer>/<shape>-<drive>-<k>"
# Each take's range lies inside its track, which the take holds alone.
take=$scratch/a/p1/circle-press-1.smd.json
last=$(jq '.examples[] | select(.take == "p1/circle-press-1.smd.json") | .last' "$manifest")
jq -e --argjson last "$last" '.format == "smd-take/1" and (.tracks | length) == 1 and .tracks[0].id == "prop"
  and (.tracks[0].samples | length) > $last' "$take" >/dev/null || fail "circle-press-1 does not hold its range"
jq -e '[.examples[] | select(.take == "p1/circle-press-1.smd.json")][0] |
  .space == 1 and .time == -1 and .weight == 1 and .flow == 0' "$manifest" >/dev/null || fail "press is Direct Sustained Strong"
"$tools/smd-info" "$take" >/dev/null 2>&1 || fail "smd-info rejects a written take"

# Determinism: the same seed gives the same bytes; another seed, other gestures.
"$synth" --effort "$scratch/b" --performers 2 --repetitions 1 --free 1 --seed 7 -q || fail "second run failed"
diff -r "$scratch/a" "$scratch/b" >/dev/null || fail "the same seed gave different files"
"$synth" --effort "$scratch/c" --performers 1 --repetitions 1 --free 0 --seed 8 -q || fail "seed 8 failed"
cmp -s "$scratch/a/p1/circle-punch-1.smd.json" "$scratch/c/p1/circle-punch-1.smd.json" &&
  fail "another seed gave the same gesture"
# --rate is honoured.
"$synth" --effort "$scratch/r" --performers 1 --repetitions 1 --free 0 --rate 250 -q || fail "--rate 250 failed"
jq -e '.rate_hz == 250' "$scratch/r/p1/line-dab-1.smd.json" >/dev/null || fail "--rate 250 not in the take"

# Usage errors: exit 2, nothing written.
for args in "--performers 0" "--repetitions -1" "--rate 0" "--performers x" "--repetitions 0 --free 0"; do
  # shellcheck disable=SC2086
  "$synth" --effort "$scratch/bad" $args -q >/dev/null 2>"$scratch/err"; rc=$?
  [[ $rc -eq 2 ]] || fail "--effort $args should exit 2, got $rc: $(cat "$scratch/err")"
  [[ -e "$scratch/bad" ]] && fail "--effort $args wrote $scratch/bad"
done
"$synth" --effort "$scratch/bad" "$2/../../data/examples/main.script.json" >/dev/null 2>&1; rc=$?
[[ $rc -eq 2 ]] || fail "--effort with a SCRIPT should exit 2, got $rc"
"$synth" --effort >/dev/null 2>&1; rc=$?
[[ $rc -eq 2 ]] || fail "--effort without DIR should exit 2, got $rc"

# A script whose actions carry efforts still synthesizes; a bad effort is bad input (1) naming the place.
cat >"$scratch/story.script.json" <<'JSON'
{"format": "smd-script/1", "tracks": [{"id": "hero", "actions": [
  {"action": "Idle", "duration": 0.5},
  {"action": "Stomp", "duration": 0.6, "effort": {"time": 1, "weight": 1}},
  {"action": "Idle", "duration": 0.5}]}]}
JSON
"$synth" "$scratch/story.script.json" -o "$scratch/story.smd.json" || fail "a script with efforts failed"
"$tools/smd-recognize" "$scratch/story.smd.json" | jq -e '[.tracks[0].actions[].action] == ["Idle", "Stomp", "Idle"]' \
  >/dev/null || fail "the script with efforts is not recognized as Idle, Stomp, Idle"
sed 's/"time": 1,/"time": 3,/' "$scratch/story.script.json" >"$scratch/bad.script.json"
"$synth" "$scratch/bad.script.json" -o "$scratch/never.smd.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] || fail "a bad effort should exit 1, got $rc"
grep -q "bad.script.json: line 3, column 59: track 1, action 2: effort 'time' must be a number in \[-1, 1\]" "$scratch/err" ||
  fail "bad effort message: $(cat "$scratch/err")"
[[ -e "$scratch/never.smd.json" ]] && fail "a failed run wrote its take"

echo "smd-synth --effort: $failures failure(s)"
[[ $failures -eq 0 ]]
