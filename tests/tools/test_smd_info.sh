#!/usr/bin/env bash
# smd-info as a user meets it: help and version, exit codes, stdin, JSON output, an action list's
# interactions, and for every bad input file of tests/data/bad a non-zero exit with a message naming
# the file and the place.
#   test_smd_info.sh TOOLS_DIR DATA_DIR
set -uo pipefail
tools=$1
data=$2
info=$tools/smd-info
source "$(dirname "${BASH_SOURCE[0]}")/tool_support.sh"

"$info" --help >"$scratch/out" 2>&1 || fail "--help exits non-zero"
grep -q -- "--json" "$scratch/out" || fail "--help does not list --json"
"$info" --version >"$scratch/out" 2>&1 || fail "--version exits non-zero"
grep -qE '^smd-info [0-9]+\.[0-9]+' "$scratch/out" || fail "--version prints no version: $(cat "$scratch/out")"
"$info" >/dev/null 2>&1; rc=$?
[[ $rc -eq 2 ]] || fail "no argument should be a usage error (2), got $rc"
"$info" --no-such-flag x >/dev/null 2>&1; rc=$?
[[ $rc -eq 2 ]] || fail "unknown flag should be a usage error (2), got $rc"

for good in "$data"/golden/*.json "$data"/golden/*.jsonl; do
  [[ -e "$good" ]] || continue
  "$info" "$good" >"$scratch/out" 2>"$scratch/err" || fail "$good rejected: $(cat "$scratch/err")"
  "$info" --json "$good" >"$scratch/out.json" 2>"$scratch/err" || fail "$good --json rejected"
  jq -e '.format == "smd-info/1"' "$scratch/out.json" >/dev/null || fail "$good --json is not smd-info/1 JSON"
done

take=$data/golden/take.smd.json
if [[ -f "$take" ]]; then
  "$info" - <"$take" >"$scratch/out" 2>&1 || fail "reading a take from stdin failed"
  grep -q "track '" "$scratch/out" || fail "stdin summary lists no track"
  samples=$(jq '[.tracks[].samples | length] | add' "$take")
  reported=$("$info" --json "$take" | jq '[.tracks[].samples] | add')
  [[ "$samples" == "$reported" ]] || fail "sample count $reported, file has $samples"
else
  fail "missing $take"
fi

# An action list with an interaction: each track's actions, then each interaction found with its
# span and its tracks in role order (here not the order of the tracks in the file).
cat >"$scratch/kiss.actions.json" <<'JSON'
{"format": "smd-actions/1", "take": "kiss.smd.json",
 "tracks": [
  {"id": "knight", "actions": [
    {"action": "Walk", "first": 0, "last": 89, "t0": 0.0, "t1": 1.0, "match": "exact"},
    {"action": "Kiss", "first": 90, "last": 224, "t0": 1.0, "t1": 2.5, "match": "approximate", "distance": 1.5}]},
  {"id": "witch", "actions": [
    {"action": "Kiss", "first": 90, "last": 224, "t0": 1.0, "t1": 2.5, "match": "exact"}]}],
 "interactions": [{"interaction": "Kiss", "tracks": ["witch", "knight"], "t0": 1.0, "t1": 2.5}]}
JSON
"$info" "$scratch/kiss.actions.json" >"$scratch/out" 2>"$scratch/err" || fail "action list rejected: $(cat "$scratch/err")"
cat >"$scratch/expected" <<'TEXT'
actions: 2 track(s), 1 interaction(s), from kiss.smd.json
track 'knight': 2 segment(s)
  0.000–1.000 s  Walk (exact)
  1.000–2.500 s  Kiss (approximate, distance 1.500)
track 'witch': 1 segment(s)
  1.000–2.500 s  Kiss (exact)
interaction 'Kiss' 1.000–2.500 s: role 0 'witch', role 1 'knight'
TEXT
diff "$scratch/expected" "$scratch/out" >"$scratch/diff" || fail "action list summary differs: $(cat "$scratch/diff")"
"$info" --json "$scratch/kiss.actions.json" >"$scratch/out.json" || fail "action list --json rejected"
jq -e '.kind == "actions" and .interactions == [{"interaction": "Kiss", "tracks": ["witch", "knight"], "t0": 1.0, "t1": 2.5}]
       and ([.tracks[] | {id, segments, actions}] == [{"id": "knight", "segments": 2, "actions": {"Kiss": 1, "Walk": 1}},
                                                       {"id": "witch", "segments": 1, "actions": {"Kiss": 1}}])' \
  "$scratch/out.json" >/dev/null || fail "action list --json: $(cat "$scratch/out.json")"

# With --take, the list as smd-transfer reads it: times from the samples (a boundary moved by `last`
# and the next `first` alone is a warning per stale time), ranges checked against the take.
cat >"$scratch/ten.smd.json" <<'JSON'
{"format": "smd-take/1", "rate_hz": 10, "tracks": [{"id": "pen", "samples": [
  [0.0, 0, 1, 0, 1, 0, 0, 0], [0.1, 0.1, 1, 0, 1, 0, 0, 0], [0.2, 0.2, 1, 0, 1, 0, 0, 0], [0.3, 0.3, 1, 0, 1, 0, 0, 0],
  [0.4, 0.4, 1, 0, 1, 0, 0, 0], [0.5, 0.5, 1, 0, 1, 0, 0, 0], [0.6, 0.6, 1, 0, 1, 0, 0, 0], [0.7, 0.7, 1, 0, 1, 0, 0, 0]]}]}
JSON
cat >"$scratch/moved.actions.json" <<'JSON'
{"format": "smd-actions/1", "take": "ten.smd.json", "tracks": [{"id": "pen", "actions": [
  {"action": "Idle", "first": 0, "last": 5, "t0": 0.0, "t1": 0.3},
  {"action": "Walk", "first": 5, "last": 7, "t0": 0.3, "t1": 0.7}]}]}
JSON
"$info" "$scratch/moved.actions.json" --take "$scratch/ten.smd.json" >"$scratch/out" 2>"$scratch/err" ||
  fail "--take rejected the list: $(cat "$scratch/err")"
cat >"$scratch/expected" <<TEXT
smd-info: warning: $scratch/moved.actions.json: track 'pen', segment 1 ('Idle'): t1 is 0.3 s, but its last sample (5) is at 0.5 s: using 0.5 s (the samples decide; edit first / last to move a boundary)
smd-info: warning: $scratch/moved.actions.json: track 'pen', segment 2 ('Walk'): t0 is 0.3 s, but its first sample (5) is at 0.5 s: using 0.5 s (the samples decide; edit first / last to move a boundary)
TEXT
diff "$scratch/expected" "$scratch/err" >"$scratch/diff" || fail "--take warnings differ: $(cat "$scratch/diff")"
cat >"$scratch/expected" <<'TEXT'
actions: 1 track(s), 0 interaction(s), from ten.smd.json
track 'pen': 2 segment(s)
  0.000–0.500 s  Idle (exact)
  0.500–0.700 s  Walk (exact)
TEXT
diff "$scratch/expected" "$scratch/out" >"$scratch/diff" || fail "--take summary differs: $(cat "$scratch/diff")"
"$info" "$scratch/moved.actions.json" >"$scratch/out" 2>"$scratch/err" && grep -q "0.000–0.300 s  Idle" "$scratch/out" &&
  [[ ! -s $scratch/err ]] || fail "without --take the list is shown as written, quietly"
jq '.tracks[0].actions[1].last = 8' "$scratch/moved.actions.json" >"$scratch/long.actions.json"
"$info" "$scratch/long.actions.json" --take "$scratch/ten.smd.json" >"$scratch/out" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 && ! -s $scratch/out && $(cat "$scratch/err") == "smd-info: error: $scratch/long.actions.json: track 'pen', \
segment 2 ('Walk'): covers samples 5–8, outside the track's 8 samples" ]] || fail "--take, range outside: $rc $(cat "$scratch/err")"
"$info" "$scratch/ten.smd.json" --take "$scratch/ten.smd.json" >/dev/null 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] && grep -qF "ten.smd.json: --take goes with an action list (smd-actions/1), and this is not one" "$scratch/err" ||
  fail "--take with a take: $rc $(cat "$scratch/err")"

# A file that is not JSON says what it is, what was expected and what reads it.
printf 'glTF\002\000\000\000' >"$scratch/scene.glb"
printf 'HIERARCHY\nROOT Hips\n' >"$scratch/walk.bvh"
printf '\211PNG\r\n' >"$scratch/picture.png"
expected_of() {
  local what="an smd file (a JSON take, stream, library or action list)"
  case $1 in
  scene.glb) echo "smd-info: error: $scratch/scene.glb: is a binary glTF (.glb), not $what; a .glb holds characters or \
an animated scene (smd-view shows it; smd-stylize, smd-extract and smd-transfer --character read it)" ;;
  walk.bvh) echo "smd-info: error: $scratch/walk.bvh: is a BVH motion capture, not $what; smd-stylize and smd-extract \
read BVH (smd-extract FILE --joint NAME writes a joint's path as a take)" ;;
  picture.png) echo "smd-info: error: $scratch/picture.png: is binary data, not $what; byte 0x89 at offset 0 is not \
UTF-8 text (is this the file you meant?)" ;;
  esac
}
for name in scene.glb walk.bvh picture.png; do
  "$info" "$scratch/$name" >"$scratch/out" 2>"$scratch/err"; rc=$?
  [[ $rc -eq 1 && ! -s $scratch/out && $(cat "$scratch/err") == "$(expected_of $name)" ]] ||
    fail "$name: exit $rc, message $(cat "$scratch/err")"
done
message=$("$info" "$data/../../data/characters/mannequin.glb" 2>&1)
[[ $message == *"mannequin.glb: is a binary glTF (.glb), not "* ]] ||
  fail "the bundled mannequin.glb is not recognized as a binary glTF: $message"

"$info" "$scratch/does-not-exist.json" >/dev/null 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] || fail "missing file should exit 1, got $rc"
grep -q "does-not-exist.json" "$scratch/err" || fail "missing file not named: $(cat "$scratch/err")"

# Every bad file: exit 1, stderr names the file and contains the expected place/reason.
manifest=$data/bad/README.md
[[ -f "$manifest" ]] || fail "missing $manifest"
count=0
while IFS=$'\t' read -r name expected; do
  [[ "$name" =~ ^[A-Za-z0-9_.-]+$ && -n "$expected" ]] || continue
  count=$((count + 1))
  "$info" "$data/bad/$name" >"$scratch/out" 2>"$scratch/err"; rc=$?
  [[ $rc -eq 1 ]] || fail "$name: expected exit 1, got $rc"
  grep -qF "$name" "$scratch/err" || fail "$name: message does not name the file: $(cat "$scratch/err")"
  grep -qF -- "$expected" "$scratch/err" || fail "$name: message lacks '$expected': $(cat "$scratch/err")"
  [[ -s "$scratch/out" ]] && fail "$name: printed a summary although invalid"
done <"$manifest"
[[ $count -ge 10 ]] || fail "only $count bad-input cases in $manifest"

echo "smd-info: $count bad inputs checked, $failures failure(s)"
[[ $failures -eq 0 ]]
