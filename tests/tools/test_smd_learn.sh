#!/usr/bin/env bash
# smd-learn as a library author meets it: three example takes teach a new action (pattern printed,
# library written, the new action recognized), replacing an action that would shadow another is
# refused (exit 3, nothing written) unless --force, bad input names the file, and `eval` reports a
# few-shot accuracy with a confusion matrix.
#   test_smd_learn.sh TOOLS_DIR DATA_DIR
set -uo pipefail
tools=$1
learn=$tools/smd-learn
data=$2
library=$data/../../data/actions/default.library.json
source "$(dirname "${BASH_SOURCE[0]}")/tool_support.sh"

"$learn" --help | grep -q -- "--force" || fail "--help does not list --force"
"$learn" eval --help | grep -q -- "--shots" || fail "eval --help does not list --shots"
"$learn" --name X >/dev/null 2>&1; rc=$?
[[ $rc -eq 2 ]] || fail "no examples should be a usage error (2), got $rc"

# Examples from two simulated users: a gesture the default library lacks, Stomp and Side Walk Left.
cat >"$scratch/gestures.library.json" <<'JSON'
{"format": "smd-library/1", "actions": [
  {"name": "Zigzag", "pattern": "(T_X_Y)+ (T_N_X_Y)+ (T_X_Y)+"},
  {"name": "Stomp", "pattern": "(T_Y)+ (T_N_Y)+"},
  {"name": "Side Walk Left", "pattern": "(T_X)+", "cyclic": true}]}
JSON
"$tools/smd-synth" dataset --users 2 --examples 4 --seed 3 --library "$scratch/gestures.library.json" \
  -o "$scratch/data" || fail "smd-synth dataset failed"
zigzag=("$scratch/data/user1/Zigzag/1.smd.json" "$scratch/data/user1/Zigzag/2.smd.json" "$scratch/data/user1/Zigzag/3.smd.json")
stomp=("$scratch/data/user1/Stomp/1.smd.json" "$scratch/data/user1/Stomp/2.smd.json" "$scratch/data/user1/Stomp/3.smd.json")
for f in "${zigzag[@]}" "${stomp[@]}"; do [[ -s $f ]] || fail "dataset lacks $f"; done

"$learn" --name Zigzag --in-place "${zigzag[@]}" --library "$library" -o "$scratch/mine.library.json" \
  2>"$scratch/report"; rc=$?
[[ $rc -eq 0 ]] || fail "learning Zigzag should succeed, got $rc: $(cat "$scratch/report")"
grep -q "^Added Zigzag: T_" "$scratch/report" || fail "report lacks the learned pattern: $(head -3 "$scratch/report")"
jq -e '.actions | length == 29 and .[-1].name == "Zigzag" and .[-1].in_place == true' \
  "$scratch/mine.library.json" >/dev/null || fail "library should end with Zigzag (in place)"
# It keeps one template path per example (32 points of 6 numbers), none with --no-templates.
jq -e '.actions[-1].templates | length == 3 and all(length == 32 and all(length == 6))' \
  "$scratch/mine.library.json" >/dev/null || fail "Zigzag should keep 3 templates of 32 points"
"$learn" --name Zigzag --no-templates "${zigzag[@]}" --library "$library" -o "$scratch/plain.library.json" 2>/dev/null ||
  fail "learning with --no-templates failed"
jq -e '.actions[-1] | has("templates") | not' "$scratch/plain.library.json" >/dev/null ||
  fail "--no-templates should write no templates"
# The fourth, unseen example is recognized as the learned action.
"$tools/smd-recognize" "$scratch/data/user1/Zigzag/4.smd.json" --library "$scratch/mine.library.json" |
  jq -e '[.tracks[0].actions[].action] | index("Zigzag") != null' >/dev/null ||
  fail "the held-out example is not recognized as Zigzag"
# The same gesture learned again under a new name is never recognized (Zigzag takes its words).
"$learn" --name "Zigzag 2" "${zigzag[@]}" --library "$scratch/mine.library.json" -o "$scratch/never" \
  2>"$scratch/err"; rc=$?
[[ $rc -eq 3 ]] && grep -q "Never recognized: every doodle of Zigzag 2 also reads as Zigzag" "$scratch/err" ||
  fail "a shadowed new action should be refused: $rc $(head -3 "$scratch/err")"

# Replacing Walk (first in the library) by a sideways stroke shadows Side Walk Left: refused.
side=("$scratch/data/user1/Side Walk Left/1.smd.json" "$scratch/data/user1/Side Walk Left/2.smd.json")
"$learn" --name Walk "${side[@]}" --library "$library" -o "$scratch/refused.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 3 ]] || fail "shadowing Side Walk Left should be refused with 3, got $rc"
grep -q "Unrecognizable: every doodle of Side Walk Left now reads as Walk" "$scratch/err" ||
  fail "refusal message: $(cat "$scratch/err")"
[[ -e "$scratch/refused.json" ]] && fail "a refused run wrote its library"
"$learn" --name Walk "${side[@]}" --library "$library" -o "$scratch/forced.json" --force 2>/dev/null ||
  fail "--force should write the library"
jq -e '.actions[0].name == "Walk" and .actions[0].clip.animation == "Walk" and .actions[0].cyclic == false' \
  "$scratch/forced.json" >/dev/null || fail "a replaced action keeps its place and clip"

# Bad input: one example, a motionless take, a library that does not parse, different lengths.
"$learn" --name A "${stomp[0]}" --library "$library" >/dev/null 2>&1; rc=$?
[[ $rc -eq 2 ]] || fail "a single example should be a usage error (2), got $rc"
jq '.tracks[0].samples |= map(.[1:4] = [0.1, 1.0, 0.2] | .[4:8] = [1, 0, 0, 0])' "${stomp[0]}" >"$scratch/still.smd.json"
"$learn" --name A "$scratch/still.smd.json" "${stomp[1]}" --library "$library" -o "$scratch/never" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] || fail "a motionless example should exit 1, got $rc"
grep -q "still.smd.json.*no motion" "$scratch/err" || fail "no-motion message: $(cat "$scratch/err")"
printf '{"format": "smd-library/1", "actions": [' >"$scratch/broken.library.json"
"$learn" --name A "${stomp[@]}" --library "$scratch/broken.library.json" -o "$scratch/never" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] || fail "a library that does not parse should exit 1, got $rc"
grep -q "broken.library.json" "$scratch/err" || fail "bad library message: $(cat "$scratch/err")"
[[ -e "$scratch/never" ]] && fail "a failed run left its output"
jq '.tracks[0].samples |= map(.[0] *= 3)' "${stomp[1]}" >"$scratch/slow.smd.json"
"$learn" --name Slow "${stomp[0]}" "$scratch/slow.smd.json" --library "$library" -o "$scratch/mixed.json" 2>"$scratch/err"
grep -q "warning: .*lasts .* very different lengths" "$scratch/err" || fail "no length warning: $(cat "$scratch/err")"

# Takes with several tracks: the gesture's track is named with --track.
for k in 1 2; do
  # "other" holds the prop still where the gesture starts: nothing to learn there.
  jq '.tracks += [.tracks[0] | .id = "other" | .samples |= (.[0] as $f | map(.[1] = $f[1] | .[2] = $f[2] | .[3] = $f[3] | .[4] = $f[4] | .[5] = $f[5] | .[6] = $f[6] | .[7] = $f[7]))] | .tracks[0].id = "pen"' \
    "${zigzag[$k]}" >"$scratch/two$k.smd.json"
done
"$learn" --name Z2 "$scratch/two1.smd.json" "$scratch/two2.smd.json" --library "$library" -o "$scratch/never" \
  2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] && grep -q "two1.smd.json: has 2 tracks ('pen', 'other'); name one with --track" "$scratch/err" ||
  fail "two tracks without --track: $rc $(cat "$scratch/err")"
"$learn" --name Z2 "$scratch/two1.smd.json" "$scratch/two2.smd.json" --track pn --library "$library" -o "$scratch/never" \
  2>"$scratch/err"; rc=$?
[[ $rc -eq 1 && ! -e $scratch/never && $(cat "$scratch/err") == "smd-learn: error: $scratch/two1.smd.json: no track 'pn' \
(did you mean 'pen'? its tracks are 'pen', 'other')" ]] || fail "a misspelt --track: $rc $(cat "$scratch/err")"
"$learn" --name Z2 "$scratch/two1.smd.json" "$scratch/two2.smd.json" --track pen --library "$library" \
  -o "$scratch/z2.json" 2>/dev/null || fail "--track pen should work"
"$learn" --name Z2 "${zigzag[1]}" "${zigzag[2]}" --library "$library" -o "$scratch/z1.json" 2>/dev/null ||
  fail "learning the one-track takes failed"
"$learn" --name Z2 "$scratch/two1.smd.json" "$scratch/two2.smd.json" --track other --library "$library" \
  -o "$scratch/z3.json" 2>/dev/null
pattern() { jq -r '.actions[] | select(.name == "Z2") | .pattern' "$1"; }
[[ -n $(pattern "$scratch/z2.json") && $(pattern "$scratch/z2.json") == $(pattern "$scratch/z1.json") ]] ||
  fail "--track pen did not learn the pen's gesture: '$(pattern "$scratch/z2.json")' vs '$(pattern "$scratch/z1.json")'"
[[ ! -e "$scratch/z3.json" || $(pattern "$scratch/z3.json") != $(pattern "$scratch/z1.json") ]] ||
  fail "--track other learned the pen's pattern: the track option is not used"

# Few-shot evaluation of user2 (3 shots, 1 test take per action).
"$learn" eval "$scratch/data/user2" --shots 3 --json -o "$scratch/eval.json" || fail "eval failed"
jq -e '.shots == 3 and .total == 3 and .accuracy > 0.5 and (.confusion | length) == 3 and
       (.columns | last) == "unknown"' "$scratch/eval.json" >/dev/null ||
  fail "eval JSON: $(jq -c '{shots, total, accuracy}' "$scratch/eval.json")"
"$learn" eval "$scratch/data/user2" --shots 3 -o "$scratch/eval.txt" || fail "eval (text) failed"
grep -q "Confusion matrix" "$scratch/eval.txt" || fail "eval text lacks the matrix"
"$learn" eval "$scratch/data/user2" --shots 4 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] && grep -q "no action has more than 4 takes" "$scratch/err" || fail "too many shots: $rc $(cat "$scratch/err")"

# An action whose name is a path must not make `smd-synth dataset` write outside its folder.
mkdir -p "$scratch/escape/inside"
cat >"$scratch/escape/evil.library.json" <<'JSON'
{"format": "smd-library/1", "actions": [
  {"name": "Stomp", "pattern": "(T_Y)+ (T_N_Y)+"},
  {"name": "../../escaped", "pattern": "(T_X)+"}]}
JSON
"$tools/smd-synth" dataset --users 1 --examples 1 --library "$scratch/escape/evil.library.json" \
  -o "$scratch/escape/inside/data" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] && grep -q "action '../../escaped'" "$scratch/err" ||
  fail "a path as an action name should be refused (1, naming it): $rc $(cat "$scratch/err")"
[[ -z $(find "$scratch/escape" -name '*.smd.json') ]] || fail "takes were written: $(find "$scratch/escape" -name '*.smd.json')"

# A library written into another folder keeps naming the same clip files (relative paths rebased), so
# smd-transfer plays it; on standard output, the paths are relative to the working folder.
mkdir -p "$scratch/elsewhere"
mannequin=$(realpath "$data/../../data/characters/mannequin.glb")
(cd "$scratch" && "$learn" --name Spin "${zigzag[0]}" "${zigzag[1]}" --library "$library" \
  -o elsewhere/my.library.json 2>/dev/null) || fail "learning into elsewhere/ failed"
files=$(jq -r '[.actions[].clip.file // empty] | unique | .[]' "$scratch/elsewhere/my.library.json")
[[ $files == "$(realpath -m --relative-to="$scratch/elsewhere" "$mannequin")" ]] ||
  fail "clip files not rebased to elsewhere/: $files"
[[ $(realpath -m "$scratch/elsewhere/$files") == "$mannequin" ]] || fail "rebased clip $files does not name the mannequin"
"$tools/smd-transfer" "${zigzag[2]}" --library "$scratch/elsewhere/my.library.json" -o "$scratch/spin.glb" -q \
  2>"$scratch/err" || fail "smd-transfer with the library learned elsewhere failed: $(cat "$scratch/err")"
[[ -s "$scratch/spin.glb" ]] || fail "smd-transfer wrote no .glb with the library learned elsewhere"
(cd "$scratch/elsewhere" && "$learn" --name Spin "${zigzag[0]}" "${zigzag[1]}" --library "$library" \
  >stdout.library.json 2>/dev/null) || fail "learning to standard output failed"
[[ $(jq -r '.actions[0].clip.file' "$scratch/elsewhere/stdout.library.json") == "$files" ]] ||
  fail "standard output: clip files not relative to the working folder"

echo "smd-learn: $failures failure(s)"
[[ $failures -eq 0 ]]
