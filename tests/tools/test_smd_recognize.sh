#!/usr/bin/env bash
# smd-synth and smd-recognize as a user pipes them: help and version, a synthesized story recognized
# back in order through a pipe, --tokens, calibration, and bad input (exit 1, located message, no
# partial output file).
#   test_smd_recognize.sh TOOLS_DIR DATA_DIR
set -uo pipefail
tools=$1
data=$2
synth=$tools/smd-synth
recognize=$tools/smd-recognize
source "$(dirname "${BASH_SOURCE[0]}")/tool_support.sh"
script=$data/scripts/story.script.json

for tool in "$synth" "$recognize"; do
  "$tool" --help >"$scratch/out" 2>&1 || fail "$tool --help exits non-zero"
  "$tool" --version | grep -qE '^smd-[a-z]+ [0-9]+\.' || fail "$tool --version prints no version"
  "$tool" --no-such-flag >/dev/null 2>&1; rc=$?
  [[ $rc -eq 2 ]] || fail "$tool: unknown flag should exit 2, got $rc"
done
"$recognize" >/dev/null 2>&1; rc=$?
[[ $rc -eq 2 ]] || fail "smd-recognize without a take should exit 2, got $rc"

# The story, synthesized and recognized through a pipe, comes back in order.
"$synth" "$script" | "$recognize" - --tokens >"$scratch/story.actions.json" 2>"$scratch/err" ||
  fail "synth | recognize failed: $(cat "$scratch/err")"
got=$(jq -r '.tracks[0].actions | map(.action) | join(",")' "$scratch/story.actions.json")
want=$(jq -r '.tracks[0].actions | map(.action) | join(",")' "$script")
[[ "$got" == "$want" ]] || fail "story recognized as [$got], scripted [$want]"
jq -e '.tracks[0].tokens | length > 10' "$scratch/story.actions.json" >/dev/null || fail "--tokens wrote no token stream"
# smd-synth sizes its strokes for the thesis's per-sample velocities: read that way, every match is exact.
"$synth" "$script" | "$recognize" - --velocity-window 0 >"$scratch/story0.actions.json" 2>"$scratch/err" ||
  fail "synth | recognize --velocity-window 0 failed: $(cat "$scratch/err")"
jq -e '[.tracks[0].actions[].match] | all(. == "exact")' "$scratch/story0.actions.json" >/dev/null ||
  fail "plain synthesized story has non-exact matches"
"$synth" "$script" | "$recognize" - --matcher greedy --velocity-window 0 >"$scratch/greedy.actions.json" 2>"$scratch/err" ||
  fail "synth | recognize --matcher greedy failed: $(cat "$scratch/err")"
got=$(jq -r '.tracks[0].actions | map(.action) | join(",")' "$scratch/greedy.actions.json")
[[ "$got" == "$want" ]] || fail "story recognized by the greedy matcher as [$got], scripted [$want]"

# --human doodles of the same story are recognized the same way, for several seeds.
for seed in 1 2 3; do
  "$synth" --human --seed "$seed" "$script" -o "$scratch/human.smd.json" || fail "synth --human failed"
  got=$("$recognize" "$scratch/human.smd.json" | jq -r '.tracks[0].actions | map(.action) | join(",")')
  [[ "$got" == "$want" ]] || fail "human seed $seed recognized as [$got]"
done
cmp -s <("$synth" --human --seed 5 "$script") <("$synth" --human --seed 5 "$script") || fail "--human is not deterministic per seed"

# Calibration from three gestures, then recognition with the profile.
"$synth" "$script" -o "$scratch/take.smd.json"
jq '{format, rate_hz, tracks: [.tracks[0]]}' "$scratch/take.smd.json" >"$scratch/one.smd.json"
"$recognize" calibrate --translation "$scratch/one.smd.json" --rotation "$data/golden/take_euler.smd.json" \
  --slow "$scratch/one.smd.json" --user tester -o "$scratch/me.profile.json" 2>"$scratch/err" ||
  fail "calibrate failed: $(cat "$scratch/err")"
jq -e '.format == "smd-profile/1" and .user == "tester"' "$scratch/me.profile.json" >/dev/null ||
  fail "calibrate wrote no smd-profile/1"
jq '.rate_hz = 250' "$scratch/me.profile.json" >"$scratch/fast.profile.json"
"$recognize" --profile "$scratch/fast.profile.json" "$scratch/one.smd.json" >/dev/null 2>"$scratch/err" ||
  fail "recognize with profile failed: $(cat "$scratch/err")"
grep -q "warning: .* 90 Hz but profile .* 250 Hz" "$scratch/err" || fail "no rate warning: $(cat "$scratch/err")"

# A take too short to hold a token: an empty action list, exit 0, and a warning saying why.
for n in 1 3; do
  jq ".tracks[0].samples |= .[0:$n]" "$scratch/one.smd.json" >"$scratch/short.smd.json"
  "$recognize" "$scratch/short.smd.json" -o "$scratch/short.actions.json" 2>"$scratch/err" || fail "short take should exit 0"
  jq -e '.tracks[0].actions == []' "$scratch/short.actions.json" >/dev/null || fail "short take gave actions"
  if ((n == 1)); then span="1 sample (0 s) holds"; else span="3 samples ($(printf '%.4g' "$(jq '.tracks[0].samples |
    .[-1][0] - .[0][0]' "$scratch/short.smd.json")") s) hold"; fi
  [[ $(cat "$scratch/err") == "smd-recognize: warning: $scratch/short.smd.json: track 'hero': no actions: its $span no \
motion token (a run of more than 5 samples, 0.05556 s at 90 Hz, moving one way or still)" ]] ||
    fail "$n-sample take: the warning does not say why the list is empty: $(cat "$scratch/err")"
done

# Bad input: exit 1, the message names the file and place, and no output file is left.
jq '.actions[0].pattern = "(T_Z T_W)+"' "$data/../../data/actions/default.library.json" >"$scratch/bad.library.json"
"$recognize" --library "$scratch/bad.library.json" "$scratch/one.smd.json" -o "$scratch/never.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] || fail "bad pattern should exit 1, got $rc"
grep -q "action 'Walk'.*unknown token 'T_W' at column 6" "$scratch/err" || fail "bad pattern message: $(cat "$scratch/err")"
[[ -e "$scratch/never.json" ]] && fail "a failed run left its output file"
# A token typo names the library file, the action and the column, the near tokens and how tokens are written.
tokens="(a token is T_STILL, or T_ (a translation) or R_ (a rotation) followed by the moving axes in X, Y, Z order, \
each N_-prefixed when negative: T_Z, T_N_X_Z, R_X_N_Y_Z)"
jq '.actions[1].pattern = "(T_N_Z T_X_NZ T_N_X_N_Z)+"' "$data/../../data/actions/default.library.json" >"$scratch/typo.library.json"
"$recognize" --library "$scratch/typo.library.json" "$scratch/one.smd.json" -o "$scratch/never.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 && ! -e $scratch/never.json && $(cat "$scratch/err") == "smd-recognize: error: $scratch/typo.library.json: \
action 'Walk Back': unknown token 'T_X_NZ' at column 8; did you mean 'T_X_N_Z', 'T_X_Z' or 'T_N_Z'? $tokens" ]] ||
  fail "token typo: exit $rc, $(cat "$scratch/err")"
# --laban: a file, 'default' or 'none'; anything else is named with the names and the near misses.
"$recognize" "$scratch/one.smd.json" --laban none -o "$scratch/none.actions.json" || fail "--laban none failed"
"$recognize" "$scratch/one.smd.json" --laban defualt -o "$scratch/never.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 && ! -e $scratch/never.json && $(cat "$scratch/err") == "smd-recognize: error: --laban 'defualt': neither a \
file nor a model name; did you mean 'default'? (the names are 'default', 'none'; a model file is an smd-laban/1 model, \
as 'smd-laban train' writes)" ]] || fail "--laban typo: exit $rc, $(cat "$scratch/err")"
"$recognize" "$scratch/one.smd.json" --laban nosuch -o "$scratch/never.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 && $(cat "$scratch/err") == "smd-recognize: error: --laban 'nosuch': neither a file nor a model name (the \
names are 'default', 'none'; a model file is an smd-laban/1 model, as 'smd-laban train' writes)" ]] ||
  fail "--laban nosuch: exit $rc, $(cat "$scratch/err")"
# A .glb given as the take says what it is and what reads it.
printf 'glTF\002\000\000\000' >"$scratch/scene.glb"
"$recognize" "$scratch/scene.glb" -o "$scratch/never.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 && ! -e $scratch/never.json && $(cat "$scratch/err") == "smd-recognize: error: $scratch/scene.glb: is a \
binary glTF (.glb), not a take (smd-take/1 or smd-stream/1 JSON); a .glb holds characters or an animated scene (smd-view \
shows it; smd-stylize, smd-extract and smd-transfer --character read it)" ]] || fail "a .glb take: exit $rc, $(cat "$scratch/err")"
"$recognize" "$data/bad/nonmonotonic_time.smd.json" -o "$scratch/never.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] || fail "bad take should exit 1, got $rc"
grep -q "nonmonotonic_time.smd.json.*sample 2" "$scratch/err" || fail "bad take message: $(cat "$scratch/err")"
jq '.tracks[0].actions[1].action = "Fly"' "$script" >"$scratch/fly.script.json"
"$synth" "$scratch/fly.script.json" -o "$scratch/never.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] || fail "unknown action in script should exit 1, got $rc"
grep -q "fly.script.json.*unknown action 'Fly'" "$scratch/err" || fail "unknown action message: $(cat "$scratch/err")"
[[ -e "$scratch/never.json" ]] && fail "a failed run left its output file"
# A near miss of an action's name: the library's actions, and the one it may have meant.
sed 's/"Jump"/"jmup"/' "$script" >"$scratch/jmup.script.json"
"$synth" "$scratch/jmup.script.json" -o "$scratch/never.json" 2>"$scratch/err"; rc=$?
names=$(jq -r '[.actions[].name | "'"'"'" + . + "'"'"'"] | join(", ")' "$data/../../data/actions/default.library.json")
[[ $rc -eq 1 && ! -e $scratch/never.json && $(cat "$scratch/err") == "smd-synth: error: $scratch/jmup.script.json: \
line 15, column 21: track 1, action 6 ('hero'): unknown action 'jmup' (did you mean 'Jump'? the library has $names)" ]] ||
  fail "near-miss action: exit $rc, $(cat "$scratch/err")"

echo "smd-synth/smd-recognize: $failures failure(s)"
[[ $failures -eq 0 ]]
