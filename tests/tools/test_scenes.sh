#!/usr/bin/env bash
# Takes with several props as scenes (thesis ch. 6):
#  - one clock: two tracks, the second the first moved 2 m and started 3 s later, transferred; in
#    three.js's own playback of the `scene` animation the scene lasts the whole take, the late
#    character stands still until its track starts and then moves as the first did 3 s earlier,
#    2 m away (checked in headless Chromium; skipped, saying so, without it);
#  - the Contexter on the bundled examples: the Kiss and the Slap found with their tracks in role
#    order, each track's list holding the role's action; none in the Don Juan scene;
#  - the Contexter on random scenes (tests/tools/interaction_scenes.py): ≥ 90 % of the Kisses and
#    Slaps performed close and facing found, none when far apart, turned away or seconds apart;
#  - contacts (thesis §6.2.2 method 2): the bundled Kiss and Slap and the first random close scenes
#    transferred with the default library give valid files (Khronos validator) whose `scene` extras
#    record each interaction with its contacts, and in three.js's own evaluation of the animation
#    the two contact nodes are within 3 cm of each other at every contact time; the bundled ones
#    have two skinned characters in three.js and import into Blender as two armatures whose contact
#    bones are within 3 cm at the contact times in Blender's evaluation (tests/tools/blender_check.py;
#    skipped, saying so, without blender).
#   test_scenes.sh TOOLS_DIR DATA_DIR
set -uo pipefail
tools=$1
data=$2
examples=$data/../../data/examples
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/glb_support.sh"
need_python
have_three=0
[[ -x /usr/bin/chromium || -n ${SMD_CHROMIUM:-} ]] && [[ -d $data/../js/node_modules/playwright-core ]] && have_three=1

# --- the Contexter on the bundled examples -------------------------------------------------------
check_example() { # NAME INTERACTION TRACK0 ACTION0 TRACK1 ACTION1
  "$tools/smd-recognize" "$examples/$1.smd.json" -o "$scratch/$1.actions.json" 2>"$scratch/err" ||
    { fail "$1: smd-recognize failed: $(cat "$scratch/err")"; return; }
  jq -e --arg i "$2" --arg a "$3" --arg b "$5" \
    '[.interactions[] | select(.interaction == $i and .tracks == [$a, $b])] | length == 1' \
    "$scratch/$1.actions.json" >/dev/null || fail "$1: no $2 of [$3, $5]: $(jq -c .interactions "$scratch/$1.actions.json")"
  for pair in "$3=$4" "$5=$6"; do
    jq -e --arg t "${pair%%=*}" --arg x "${pair#*=}" '[.tracks[] | select(.id == $t) | .actions[] | select(.action == $x)] | length == 1' \
      "$scratch/$1.actions.json" >/dev/null || fail "$1: track ${pair%%=*} does not hold one '${pair#*=}'"
  done
  "$tools/smd-info" "$scratch/$1.actions.json" >"$scratch/info.txt" 2>&1 || fail "$1: smd-info failed"
  grep -q "interaction '$2'" "$scratch/info.txt" || fail "$1: smd-info does not show the $2: $(head -5 "$scratch/info.txt")"
}
check_example kiss Kiss knight Kiss witch Kiss
check_example slap Slap colombine Slap pierrot Slapped
"$tools/smd-recognize" "$examples/donjuan.smd.json" -o "$scratch/donjuan.actions.json" 2>"$scratch/err" ||
  fail "donjuan: smd-recognize failed: $(cat "$scratch/err")"
jq -e '(.interactions // []) | length == 0' "$scratch/donjuan.actions.json" >/dev/null ||
  fail "donjuan: an interaction was found in two independent characters"

# --- the Contexter on random scenes ---------------------------------------------------------------
"$py" "$(dirname "${BASH_SOURCE[0]}")/interaction_scenes.py" "$tools" "$scratch/scenes" --scenes 10 \
  >"$scratch/rates.txt" 2>&1 || fail "interaction rates: $(cat "$scratch/rates.txt")"
cat "$scratch/rates.txt"

# --- contacts held (method 2), checked in three.js ------------------------------------------------
contact_check() { # TAKE ACTIONS NAME CHARACTERS(or 'any')
  "$tools/smd-transfer" -q "$1" -a "$2" -o "$scratch/$3.glb" 2>"$scratch/err" ||
    { fail "$3: smd-transfer failed: $(cat "$scratch/err")"; return; }
  validate "$scratch/$3.glb"
  gltf_json "$scratch/$3.glb" | jq -e '[.animations[] | select(.name == "scene") | .extras.interactions[]
      | select(.method == "contacts" and (.contacts | length) > 0)] | length > 0' >/dev/null ||
    fail "$3: the scene's extras record no interaction played with contacts"
  [[ $have_three == 1 ]] || return
  timeout 180 node "$data/../js/three_contacts.mjs" "$scratch/$3.glb" --max 0.03 >"$scratch/contacts.json" 2>"$scratch/err" ||
    { fail "$3: three.js: $(jq -r .error "$scratch/contacts.json" 2>/dev/null) $(tail -2 "$scratch/err")"; return; }
  echo "$3: contacts $(jq -c '[.contacts[] | {(.a + "-" + .b): (.distance * 1000 | round / 1000)}]' "$scratch/contacts.json") m apart in three.js"
  if [[ $4 != any ]]; then
    timeout 180 node "$data/../js/three_load.mjs" "$scratch/$3.glb" >"$scratch/three.json" 2>"$scratch/err" ||
      { fail "$3: three.js could not load it: $(tail -2 "$scratch/err")"; return; }
    [[ $(jq '[.characters[] | select(.skinned_meshes > 0)] | length' "$scratch/three.json") == "$4" ]] ||
      fail "$3: three.js finds $(jq -c '[.characters[] | {name, skinned_meshes}]' "$scratch/three.json") skinned characters, expected $4"
    # smd-view: both characters, each track's doodle, a timeline row per character and the interaction's.
    "$tools/smd-view" "$scratch/$3.glb" --take "$1" -o "$scratch/$3.html" 2>"$scratch/err" ||
      { fail "$3: smd-view failed: $(cat "$scratch/err")"; return; }
    timeout 180 node "$data/../js/view_check.mjs" "$scratch/$3.html" "$scratch/$3.png" >"$scratch/view.json" 2>"$scratch/err" ||
      { fail "$3: view_check: $(cat "$scratch/err") $(head -c 400 "$scratch/view.json")"; return; }
    jq -e --argjson n "$4" '.stats.doodle_tracks == $n and .stats.trajectories == $n and .stats.timeline_rows == $n + 1'       "$scratch/view.json" >/dev/null || fail "$3: the viewer shows $(jq -c .stats "$scratch/view.json")"
    # Blender: one armature per character, and the contacts hold in its own evaluation too.
    if command -v blender >/dev/null; then
      timeout 300 blender -b --factory-startup --python "$here/blender_check.py" -- "$scratch/$3.glb" "$4" 0.03 \
        >"$scratch/blender.out" 2>&1 || fail "$3: Blender: $(grep '^{' "$scratch/blender.out" | tail -1) $(grep -i error "$scratch/blender.out" | head -3)"
      echo "$3: Blender $(grep '^{"armatures' "$scratch/blender.out" | jq -c '{armatures, contacts: [.contacts[] | .distance * 1000 | round / 1000]}')"
    else
      echo "SKIP (part): blender missing (scripts/deps installs it): $3 not imported in Blender"
    fi
  fi
}
contact_check "$examples/kiss.smd.json" "$scratch/kiss.actions.json" kiss 2
contact_check "$examples/slap.smd.json" "$scratch/slap.actions.json" slap 2
# Method 1 (§6.2.2 placement): the bundled Kiss with the Witch walked to the Kiss's relative place
# first; the scene records it as placed, and the contacts still meet in three.js.
"$tools/smd-transfer" -q "$examples/kiss.smd.json" -a "$scratch/kiss.actions.json" --interactions placement \
  -o "$scratch/kiss-placed.glb" 2>"$scratch/err" || fail "kiss --interactions placement: $(cat "$scratch/err")"
validate "$scratch/kiss-placed.glb"
gltf_json "$scratch/kiss-placed.glb" | jq -e '[.animations[] | select(.name == "scene") | .extras.interactions[]
    | select(.method == "placement" and (.contacts | length) > 0)] | length == 1' >/dev/null ||
  fail "kiss --interactions placement: the scene's extras do not record the Kiss as placed"
if [[ $have_three == 1 ]]; then
  timeout 180 node "$data/../js/three_contacts.mjs" "$scratch/kiss-placed.glb" --max 0.03 >"$scratch/contacts.json" 2>"$scratch/err" ||
    fail "kiss --interactions placement: three.js: $(jq -r .error "$scratch/contacts.json" 2>/dev/null) $(tail -2 "$scratch/err")"
fi
for n in 0 1 2; do
  for i in Kiss Slap; do
    base=$scratch/scenes/$i-close-$n
    jq -e --arg i "$i" '[.interactions // [] | .[] | select(.interaction == $i)] | length > 0' "$base.actions.json" >/dev/null ||
      continue # a miss is counted by the rates above
    contact_check "$base.smd.json" "$base.actions.json" "$i-close-$n" any
  done
done
[[ $have_three == 1 ]] || echo "SKIP (part): chromium or playwright-core missing (scripts/js-deps): contact distances not checked in three.js"

# --- one clock, one space (three.js) --------------------------------------------------------------
cat >"$scratch/late.script.json" <<'EOF'
{ "format": "smd-script/1", "rate_hz": 90, "tracks": [
  { "id": "first", "start": { "p": [0, 1, 0], "yaw": 1.5708 },
    "actions": [ { "action": "Idle", "duration": 1.0 }, { "action": "Walk", "duration": 2.0, "target": [1.5, 1, 0] },
                 { "action": "Idle", "duration": 1.0 } ] },
  { "id": "late", "start": { "p": [0, 1, 2], "yaw": 1.5708, "t": 3.0 },
    "actions": [ { "action": "Idle", "duration": 1.0 }, { "action": "Walk", "duration": 2.0, "target": [1.5, 1, 2] },
                 { "action": "Idle", "duration": 1.0 } ] } ] }
EOF
"$tools/smd-synth" "$scratch/late.script.json" -o "$scratch/late.smd.json" 2>"$scratch/err" ||
  fail "smd-synth on the two-track script: $(cat "$scratch/err")"
"$tools/smd-transfer" -q "$scratch/late.smd.json" -o "$scratch/late.glb" 2>"$scratch/err" ||
  fail "smd-transfer on the two-track take: $(cat "$scratch/err")"
span=$(jq '[.tracks[].samples[][0]] | max - min' "$scratch/late.smd.json")
if [[ $have_three == 1 ]]; then
  timeout 180 node "$data/../js/three_motion.mjs" "$scratch/late.glb" --step 0.1 >"$scratch/motion.json" 2>"$scratch/err" ||
    fail "three.js could not play late.glb: $(tail -3 "$scratch/err") $(head -c 300 "$scratch/motion.json")"
  jq -e --argjson d "$span" '.duration - $d | fabs < 0.05' "$scratch/motion.json" >/dev/null ||
    fail "three.js: the scene lasts $(jq .duration "$scratch/motion.json") s, the take $span s"
  # The late character holds still until 3 s, then moves as the first did 3 s earlier, 2 m along +Z.
  jq -e '[.samples[] | select(.t < 2.95) | .roots.late] as $before
         | ([$before[] | (.[0] - $before[0][0]) | fabs] | max) < 0.02' "$scratch/motion.json" >/dev/null ||
    fail "three.js: the late character moves before its track starts"
  jq -e '(.samples | map({key: (.t * 10 | round | tostring), value: .roots}) | from_entries) as $at
         | [range(0; 40) | tostring as $k | (. + 30 | tostring) as $l | select($at[$l] != null)
            | ($at[$l].late[0] - $at[$k].first[0] | fabs) < 0.05 and (($at[$l].late[2] - $at[$k].first[2]) - 2 | fabs) < 0.05]
         | all and length > 30' "$scratch/motion.json" >/dev/null ||
    fail "three.js: the late character does not play the first one's motion 3 s later, 2 m away"
  jq -e '[.samples[] | .roots.first[0]] | (max - min) > 1.0' "$scratch/motion.json" >/dev/null ||
    fail "three.js: the first character does not walk"
else
  echo "SKIP (part): chromium or playwright-core missing (scripts/js-deps): the three.js clock check did not run"
fi

[[ $failures -eq 0 ]] || { echo "$failures failure(s)"; exit 1; }
echo "ok"
