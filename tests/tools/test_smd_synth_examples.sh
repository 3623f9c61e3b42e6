#!/usr/bin/env bash
# The bundled two-character examples (data/examples/README.md) as their author regenerates them: each
# script re-performs, with the command the README gives, to exactly the bundled take; --truth lists
# what recognition should find (the Kiss and Slap occurrences with their tracks in role order, no
# interaction in the Don Juan scene, whose second track starts later); every take reads back and
# is recognized; a script naming an unknown interaction is bad input (1) located at its value.
#   test_smd_synth_examples.sh TOOLS_DIR DATA_DIR
set -uo pipefail
tools=$1
synth=$tools/smd-synth
examples=$2/../../data/examples
source "$(dirname "${BASH_SOURCE[0]}")/tool_support.sh"

"$synth" --help | grep -q -- "--truth" || fail "--help does not list --truth"

for name in kiss slap donjuan; do
  script=$examples/$name.script.json
  take=$examples/$name.smd.json
  [[ -s $script && -s $take ]] || { fail "$name: missing $name.script.json or $name.smd.json"; continue; }
  grep -q -- "smd-synth --human --seed 1 data/examples/$name.script.json -o data/examples/$name.smd.json" \
    "$examples/README.md" || fail "$name: README.md does not give the command that regenerates it"
  "$synth" --human --seed 1 "$script" -o "$scratch/$name.smd.json" --truth "$scratch/$name.truth.json" \
    2>"$scratch/err" || { fail "$name: smd-synth failed: $(cat "$scratch/err")"; continue; }
  cmp -s "$take" "$scratch/$name.smd.json" ||
    fail "$name: the bundled take differs from what its script performs now (regenerate it: see data/examples/README.md)"
  "$tools/smd-info" "$take" >/dev/null 2>&1 || fail "$name: smd-info rejects the bundled take"
  "$tools/smd-info" "$scratch/$name.truth.json" >/dev/null 2>&1 || fail "$name: smd-info rejects the truth list"
  jq -e --arg take "$name.smd.json" '.format == "smd-actions/1" and .take == $take and .library == "default.library.json"' \
    "$scratch/$name.truth.json" >/dev/null || fail "$name: truth header: $(head -c 200 "$scratch/$name.truth.json")"
  # The truth's segments tile each track of the take.
  jq -e --slurpfile take "$take" '[.tracks[] | . as $t | ($take[0].tracks[] | select(.id == $t.id) | .samples | length) as $n
      | ($t.actions[0].first == 0) and ($t.actions[-1].last == $n - 1)
      and ([range(1; $t.actions | length) | select($t.actions[.].first != $t.actions[. - 1].last + 1)] | length == 0)]
      | all' "$scratch/$name.truth.json" >/dev/null || fail "$name: the truth's segments do not tile the tracks"
  # Per-sample tokens, as the synthesizer plans them: the independent actions read back exactly.
  "$tools/smd-recognize" "$take" --velocity-window 0 -o "$scratch/$name.actions.json" 2>"$scratch/err" ||
    fail "$name: smd-recognize failed: $(cat "$scratch/err")"
done

truth=$scratch/kiss.truth.json
jq -e '.interactions == [{"interaction": "Kiss", "tracks": ["knight", "witch"], "t0": 4.4, "t1": .interactions[0].t1}]
  and (.interactions[0].t1 > 5.0 and .interactions[0].t1 < 5.1)' "$truth" >/dev/null ||
  fail "kiss: expected one Kiss of knight and witch from 4.4 s: $(jq -c .interactions "$truth")"
jq -e '[.tracks[] | .actions[] | select(.action == "Kiss")] | length == 2' "$truth" >/dev/null ||
  fail "kiss: expected one Kiss segment per track"
truth=$scratch/slap.truth.json
jq -e '(.interactions | length) == 1 and .interactions[0].interaction == "Slap"
  and .interactions[0].tracks == ["colombine", "pierrot"]' "$truth" >/dev/null ||
  fail "slap: expected one Slap, Colombine slapping Pierrot: $(jq -c .interactions "$truth")"
jq -e '[.tracks[] | select(.id == "pierrot") | .actions[] | .action] == ["Idle", "Slapped", "Despair", "Idle"]' \
  "$truth" >/dev/null || fail "slap: Pierrot should be Idle, Slapped, Despair, Idle"
truth=$scratch/donjuan.truth.json
jq -e '.interactions == null' "$truth" >/dev/null || fail "donjuan: no interaction expected"
jq -e '.tracks[1].id == "sganarelle" and .tracks[1].actions[0].t0 == 1' "$truth" >/dev/null ||
  fail "donjuan: Sganarelle's track should start at 1 s"
jq -e '[.tracks[] | select(.id == "sganarelle") | .samples[0][0]] == [1]' "$examples/donjuan.smd.json" >/dev/null ||
  fail "donjuan: Sganarelle's first sample should be at t = 1 s"
jq -e '[.tracks[] | .actions[] | .action] == ["Walk", "Idle", "Yell", "Raise One Arm", "Idle", "Walk", "Idle",
  "Idle", "Stop", "Idle", "Walk", "Idle"]' "$scratch/donjuan.actions.json" >/dev/null ||
  fail "donjuan: recognized $(jq -c '[.tracks[] | [.actions[] | .action]]' "$scratch/donjuan.actions.json")"

# Bad input: an unknown interaction, located at its value; nothing written.
printf '{"format": "smd-script/1", "tracks": [{"id": "a", "actions": [\n  {"interaction": "Hug", "role": 0, "duration": 1}]}]}\n' \
  >"$scratch/hug.script.json"
"$synth" "$scratch/hug.script.json" -o "$scratch/never.smd.json" --truth "$scratch/never.truth.json" 2>"$scratch/err"
rc=$?
[[ $rc -eq 1 ]] || fail "an unknown interaction should exit 1, got $rc"
grep -q "hug.script.json: line 2, column 19: track 1, action 1 ('a'): unknown interaction 'Hug' (the library has 'Kiss', 'Slap')" \
  "$scratch/err" || fail "unknown interaction message: $(cat "$scratch/err")"
[[ -e "$scratch/never.smd.json" || -e "$scratch/never.truth.json" ]] && fail "a failed run wrote a file"
# A near miss of an interaction's name says which it may be.
sed 's/"Hug"/"kis"/' "$scratch/hug.script.json" >"$scratch/kis.script.json"
"$synth" "$scratch/kis.script.json" -o "$scratch/never.smd.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 && ! -e $scratch/never.smd.json && $(cat "$scratch/err") == "smd-synth: error: $scratch/kis.script.json: \
line 2, column 19: track 1, action 1 ('a'): unknown interaction 'kis' (did you mean 'Kiss'? the library has 'Kiss', 'Slap')" ]] ||
  fail "near-miss interaction: exit $rc, $(cat "$scratch/err")"
# --truth belongs to a script.
"$synth" --effort "$scratch/effort" --truth "$scratch/t.json" -q >/dev/null 2>&1
rc=$?
[[ $rc -eq 2 ]] || fail "--truth with --effort should be a usage error (2), got $rc"
[[ -e "$scratch/effort" ]] && fail "--truth with --effort wrote the dataset"

echo "smd-synth examples: $failures failure(s)"
[[ $failures -eq 0 ]]
