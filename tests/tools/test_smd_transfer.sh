#!/usr/bin/env bash
# smd-transfer as users meet it: the bundled doodle becomes a .glb the Khronos validator accepts, with
# one character, its sequence and a "scene" animation lasting as long as the take, segments in the
# extras; recognizing inline and from a written action list give the same file; editing the list
# (renaming an action, moving a boundary, changing an effort) changes the output; bad input names
# the file and leaves nothing behind. A take whose tracks name different characters (the mannequin
# and the puppet) plays each on its own, and --character TRACK=FILE overrides one track's. With
# ../shared/data present, RobotExpressive plays a library that maps some actions to its own clips
# (the others fall back, with warnings).
#   test_smd_transfer.sh TOOLS_DIR DATA_DIR
set -uo pipefail
tools=$1
data=$2
transfer=$tools/smd-transfer
recognize=$tools/smd-recognize
root=$data/../..
source "$(dirname "${BASH_SOURCE[0]}")/glb_support.sh"
# Duration of an animation by name.
duration_of() { gltf_json "$1" | jq --arg n "$2" '[.animations[] | select(.name == $n) | .samplers[].input] as $i
  | [.accessors[$i[]].max[0]] | max'; }

take=$root/data/examples/main.smd.json
"$transfer" --help | grep -q -- "--ground" || fail "--help does not list --ground"
"$transfer" >/dev/null 2>&1; rc=$?
[[ $rc -eq 2 ]] || fail "no TAKE should be a usage error (2), got $rc"

"$transfer" "$take" -o "$scratch/main.glb" 2>"$scratch/log" || fail "transfer of the bundled doodle failed: $(cat "$scratch/log")"
validate "$scratch/main.glb"
take_duration=$(jq '[.tracks[0].samples[-1][0] - .tracks[0].samples[0][0]] | .[0]' "$take")
scene=$(duration_of "$scratch/main.glb" scene)
jq -n --argjson a "$scene" --argjson b "$take_duration" '($a - $b) | fabs < 0.05' | grep -q true ||
  fail "scene animation lasts $scene s, the take $take_duration s"
gltf_json "$scratch/main.glb" >"$scratch/main.json"
[[ $(jq '[.animations[] | select(.name == "scene")] | length' "$scratch/main.json") == 1 ]] || fail "no single 'scene' animation"
[[ $(jq '[.skins[]] | length' "$scratch/main.json") -ge 1 ]] || fail "no skin"
[[ $(jq '[.animations[] | select(.name == "scene") | .extras.segments[]] | length' "$scratch/main.json") -ge 5 ]] ||
  fail "the scene's extras do not list the segments"
jq -e '[.animations[] | select(.name == "scene") | .extras.segments[].action] | index("Jump") != null' \
  "$scratch/main.json" >/dev/null || fail "the main example's Jump is not in the segments"

# A real consumer: three.js's GLTFLoader in headless Chromium finds one skinned mesh for the one
# character and the scene animation lasting as long as the take.
three_ok=0
if [[ -x /usr/bin/chromium || -n ${SMD_CHROMIUM:-} ]] && [[ -d $data/../js/node_modules/playwright-core ]]; then
  three_ok=1
  three_check() { # FILE SKINNED_MESHES_PER_CHARACTER(or 'any')
    timeout 180 node "$data/../js/three_load.mjs" "$1" >"$scratch/three.json" 2>"$scratch/three.err" ||
      { fail "three.js could not load $1: $(tail -3 "$scratch/three.err")"; return; }
    [[ $(jq '.characters | length' "$scratch/three.json") == 1 ]] || fail "three.js sees $(jq '.characters | length' "$scratch/three.json") characters in $1"
    if [[ $2 != any ]]; then
      [[ $(jq '.characters[0].skinned_meshes' "$scratch/three.json") == "$2" ]] ||
        fail "three.js finds $(jq '.characters[0].skinned_meshes' "$scratch/three.json") skinned meshes in $1, expected $2"
    fi
    jq -e --argjson d "$take_duration" '[.animations[] | select(.name == "scene") | .duration - $d | fabs < 0.05] | .[0]' \
      "$scratch/three.json" >/dev/null || fail "three.js: no scene animation of the take's duration in $1"
  }
  three_check "$scratch/main.glb" 1
  three_check_two() {
    timeout 180 node "$data/../js/three_load.mjs" "$scratch/two.glb" >"$scratch/three2.json" 2>"$scratch/three.err" ||
      { fail "three.js could not load two.glb: $(tail -3 "$scratch/three.err")"; return; }
    [[ $(jq '[.characters[] | select(.skinned_meshes == 1)] | length' "$scratch/three2.json") == 2 ]] ||
      fail "three.js should find 2 characters with one skinned mesh each: $(jq -c .characters "$scratch/three2.json")"
  }
else
  echo "SKIP (part): chromium or playwright-core missing (scripts/deps, scripts/js-deps): three.js loading not checked"
fi

# Two tracks of the same character: two characters (named after the tracks), "scene" plays both.
jq '.tracks += [.tracks[0] | .id = "sidekick" | .samples |= map(.[1] += 2)]' "$take" >"$scratch/two.smd.json"
"$transfer" "$scratch/two.smd.json" -o "$scratch/two.glb" 2>/dev/null || fail "two-track transfer failed"
validate "$scratch/two.glb"
((three_ok)) && three_check_two
gltf_json "$scratch/two.glb" >"$scratch/two.json"
[[ $(jq '[.animations[] | select(.name != "scene")] | length' "$scratch/two.json") == 2 ]] ||
  fail "two tracks should give two character animations: $(jq -c '[.animations[].name]' "$scratch/two.json")"
[[ $(jq '[.skins[]] | length' "$scratch/two.json") == 2 ]] || fail "two tracks should give two skins"
[[ $(jq '[.animations[] | select(.name == "scene") | .extras.segments[].character] | unique | length' "$scratch/two.json") == 2 ]] ||
  fail "the scene's segments should name both characters"

# Inline recognition = recognizing first (with the default Laban model) and passing the list; with
# --laban none the segments stay neutral, as a list recognized without --laban.
"$recognize" "$take" --laban default -o "$scratch/main.actions.json" || fail "recognize failed"
"$transfer" "$take" --actions "$scratch/main.actions.json" -o "$scratch/listed.glb" 2>/dev/null || fail "transfer with --actions failed"
cmp -s "$scratch/main.glb" "$scratch/listed.glb" || fail "inline recognition and --actions give different files"
[[ $(jq '[.tracks[].actions[] | select(.effort != null)] | length' "$scratch/main.actions.json") -gt 0 ]] ||
  fail "the default Laban model gave no segment an effort"
"$recognize" "$take" -o "$scratch/neutral.actions.json" || fail "recognize (no Laban) failed"
"$transfer" "$take" --laban none -o "$scratch/neutral.glb" 2>/dev/null || fail "transfer --laban none failed"
"$transfer" "$take" --actions "$scratch/neutral.actions.json" -o "$scratch/neutral-listed.glb" 2>/dev/null ||
  fail "transfer of the neutral list failed"
cmp -s "$scratch/neutral.glb" "$scratch/neutral-listed.glb" || fail "--laban none and a neutral list give different files"

# Edits of the action list change the output.
edit() { jq "$1" "$scratch/main.actions.json" >"$scratch/edited.json" &&
  "$transfer" "$take" --actions "$scratch/edited.json" -o "$scratch/edited.glb" 2>/dev/null ||
  fail "transfer of the edited list ($1) failed"
  cmp -s "$scratch/main.glb" "$scratch/edited.glb" && fail "editing the list ($1) did not change the output"; }
scene_segments() { gltf_json "$scratch/edited.glb" | jq -c '[.animations[] | select(.name == "scene") | .extras.segments[]]'; }
idle=$(jq '[.tracks[0].actions[].action] | index("Idle")' "$scratch/main.actions.json")
edit ".tracks[0].actions[$idle].action = \"Greet\""
[[ $(scene_segments | jq -r ".[$idle].action") == Greet ]] || fail "the renamed segment does not play Greet: $(scene_segments)"
edit '.tracks[0].actions[1].first += 20 | .tracks[0].actions[0].last += 20'
moved=$(scene_segments | jq '.[1].t0')
original=$(gltf_json "$scratch/main.glb" | jq '[.animations[] | select(.name == "scene") | .extras.segments[1].t0][0]')
jq -n --argjson m "$moved" --argjson o "$original" '($m - $o - 20 / 90) | fabs < 0.02' | grep -q true ||
  fail "moving the boundary by 20 samples moved segment 1 from $original s to $moved s"
# The samples decide a segment's times (docs/formats.md): the boundary moved above left t1 of segment 1
# and t0 of segment 2 stale, which is corrected with a warning naming the file, the track, the segment
# and both values, and plays as the list with the right times does.
secs() { printf '%.4f' "$1" | sed -E 's/0+$//; s/\.$//'; }
jq '.tracks[0].actions[1].first += 20 | .tracks[0].actions[0].last += 20' "$scratch/main.actions.json" >"$scratch/stale.json"
jq --slurpfile t "$take" '.tracks[0].actions |= map(.t0 = $t[0].tracks[0].samples[.first][0] |
  .t1 = $t[0].tracks[0].samples[.last][0])' "$scratch/stale.json" >"$scratch/fresh.json"
"$transfer" "$take" --actions "$scratch/stale.json" -o "$scratch/stale.glb" -q 2>"$scratch/err" ||
  fail "transfer of a list with stale times failed: $(cat "$scratch/err")"
"$transfer" "$take" --actions "$scratch/fresh.json" -o "$scratch/fresh.glb" -q 2>"$scratch/fresh.err" ||
  fail "transfer of the list with the samples' times failed"
cmp -s "$scratch/stale.glb" "$scratch/fresh.glb" || fail "stale t0 / t1 changed the output: the samples must decide"
[[ ! -s $scratch/fresh.err ]] || fail "a list whose times agree with its samples warned: $(cat "$scratch/fresh.err")"
stale_warning() { # SEGMENT(from 0) t0|t1 first|last
  local k=$1 name=$2 which=$3 sample written actual
  sample=$(jq ".tracks[0].actions[$k].$which" "$scratch/stale.json")
  written=$(jq ".tracks[0].actions[$k].$name" "$scratch/stale.json")
  actual=$(jq ".tracks[0].samples[$sample][0]" "$take")
  echo "smd-transfer: warning: $scratch/stale.json: track 'hero', segment $((k + 1)) ('$(jq -r ".tracks[0].actions[$k].action" \
"$scratch/stale.json")'): $name is $(secs "$written") s, but its $which sample ($sample) is at $(secs "$actual") s: using \
$(secs "$actual") s (the samples decide; edit first / last to move a boundary)"
}
expected=$(stale_warning 0 t1 last; stale_warning 1 t0 first)
[[ $(cat "$scratch/err") == "$expected" ]] || fail "stale times: expected
$expected
got
$(cat "$scratch/err")"
edit '.tracks[0].actions[1].effort = {"time": 1, "weight": 1}'
[[ $(scene_segments | jq '.[1].effort.time == 1 and .[1].effort.weight == 1') == true ]] || fail "the effort is not in the segments: $(scene_segments | jq -c '.[1]')"
[[ $(duration_of "$scratch/edited.glb" scene) == $(duration_of "$scratch/main.glb" scene) ]] ||
  fail "an effort must not change the scene's duration (the take's)"

# The demo's page: smd-view on the transferred scene loads in Chromium without errors, not blank.
if ((three_ok)) && [[ -x $tools/smd-view ]]; then
  "$tools/smd-view" "$scratch/main.glb" --take "$take" --actions "$scratch/main.actions.json" -o "$scratch/main.html" ||
    fail "smd-view on the transferred scene failed"
  timeout 180 node "$data/../js/view_check.mjs" "$scratch/main.html" "$scratch/main.png" >"$scratch/view.json" 2>&1 ||
    fail "the transferred scene's page: $(tail -5 "$scratch/view.json")"
fi

# Debug curves: two more line-strip meshes.
"$transfer" "$take" --debug-curves -o "$scratch/curves.glb" 2>/dev/null || fail "--debug-curves failed"
validate "$scratch/curves.glb"
[[ $(gltf_json "$scratch/curves.glb" | jq '[.meshes[].primitives[] | select(.mode == 3)] | length') == 2 ]] ||
  fail "--debug-curves should add the doodle and the path as LINE_STRIPs"

# Terrain: a ground the doodle overhangs, and one it does not (the plane, with a warning).
"$transfer" "$take" --ground "$data/ground/tilted_quad.gltf" -o "$scratch/terrain.glb" 2>"$scratch/log" ||
  fail "transfer on a ground mesh failed: $(cat "$scratch/log")"
[[ -f $scratch/terrain.glb ]] && validate "$scratch/terrain.glb"
cmp -s "$scratch/main.glb" "$scratch/terrain.glb" && fail "the ground mesh did not change the output"
[[ $(gltf_json "$scratch/terrain.glb" | jq '[.meshes[] | select(.name == "ground") | .primitives[] | select(.mode == 4)] | length') == 1 ]] ||
  fail "the terrain is not in the output as a triangle mesh named ground"
"$transfer" "$take" --ground "$data/ground/far_quad.gltf" -o "$scratch/far.glb" 2>"$scratch/log" ||
  fail "transfer on a ground the doodle does not overhang failed: $(cat "$scratch/log")"
grep -q "does not overhang" "$scratch/log" || fail "no warning for a ground the doodle does not overhang: $(cat "$scratch/log")"
cmp -s "$scratch/main.glb" "$scratch/far.glb" || fail "a ground the doodle does not overhang should fall back to the plane"
# Enforced positioning: an in-place action (Stomp) during which the doodle moved 0.6 m ends with a
# walk to where the doodle went; without the option the character stomps in place and the rest of
# the scene is shifted back, with no walk added.
jq --slurpfile a "$scratch/neutral.actions.json" '
  ($a[0].tracks[0].actions[] | select(.action == "Stomp") | .first) as $f |
  ($a[0].tracks[0].actions[] | select(.action == "Stomp") | .last) as $l |
  .tracks[0].samples |= [to_entries[] | .key as $i | .value |
    if $i >= $f then .[1] += 0.6 * ([1, ($i - $f) / ($l - $f)] | min) else . end]' "$take" >"$scratch/moved.smd.json"
"$transfer" "$scratch/moved.smd.json" -a "$scratch/neutral.actions.json" -o "$scratch/in_place.glb" 2>/dev/null ||
  fail "transfer of the moved take failed"
"$transfer" "$scratch/moved.smd.json" -a "$scratch/neutral.actions.json" --enforce-positioning \
  -o "$scratch/enforced.glb" 2>/dev/null || fail "--enforce-positioning failed"
validate "$scratch/enforced.glb"
after_stomp() {
  gltf_json "$1" | jq -r '[.animations[] | select(.name == "scene") | .extras.segments[].action] as $s |
    [range(0; $s | length) | select($s[.] == "Stomp")] | .[0] as $k | $s[$k + 1]'
}
[[ $(after_stomp "$scratch/enforced.glb") == Walk ]] ||
  fail "--enforce-positioning: after the Stomp comes '$(after_stomp "$scratch/enforced.glb")', expected a Walk"
[[ $(after_stomp "$scratch/in_place.glb") != Walk ]] || fail "without --enforce-positioning a Walk was added"

# Bad input: clear errors naming the file, exit 1, no output.
bad() { local name=$1; shift
  rm -f "$scratch/bad.glb"
  "$transfer" "$@" -o "$scratch/bad.glb" >"$scratch/out" 2>&1; rc=$?
  [[ $rc -eq 1 ]] || fail "$name: exit $rc, expected 1 ($(cat "$scratch/out"))"
  [[ ! -e $scratch/bad.glb ]] || fail "$name: left a partial output"
  grep -q "$EXPECT" "$scratch/out" || fail "$name: message does not mention '$EXPECT': $(cat "$scratch/out")"; }
jq '.tracks[0].actions[-1].last = 999999' "$scratch/main.actions.json" >"$scratch/range.json"
EXPECT="range.json" bad "sample range out of bounds" "$take" --actions "$scratch/range.json"
jq '.tracks[0].actions[0].action = "Moonwalk"' "$scratch/main.actions.json" >"$scratch/unknown.json"
EXPECT="Moonwalk" bad "unknown action" "$take" --actions "$scratch/unknown.json"
jq '.tracks[0].id = "nobody"' "$scratch/main.actions.json" >"$scratch/track.json"
EXPECT="nobody" bad "unknown track" "$take" --actions "$scratch/track.json"
head -c 300 "$take" >"$scratch/cut.smd.json"
EXPECT="cut.smd.json" bad "truncated take" "$scratch/cut.smd.json"
jq '.actions[0].clip.file = "nowhere.glb"' "$root/data/actions/default.library.json" >"$scratch/lib.json"
EXPECT="nowhere.glb" bad "missing character file" "$take" --library "$scratch/lib.json"
[[ $(cat "$scratch/out") == "smd-transfer: error: $scratch/lib.json: action 'Walk', clip file 'nowhere.glb': not found: \
clip files are relative to the library's folder, and this one resolves to $(realpath -m "$scratch/nowhere.glb") (fix the \
path in the library, or give the character with --character FILE)" ]] ||
  fail "a missing clip file should be said to come from the library: $(cat "$scratch/out")"
# --laban: a file, 'default' or 'none'; anything else is named with the names and the near misses.
for value in nosuch defualt; do
  rm -f "$scratch/bad.glb"
  "$transfer" "$take" --laban "$value" -o "$scratch/bad.glb" >"$scratch/out" 2>&1; rc=$?
  [[ $rc -eq 1 && ! -e $scratch/bad.glb ]] || fail "--laban $value: exit $rc (expected 1), or output written"
  near=""; [[ $value == defualt ]] && near="; did you mean 'default'?"
  [[ $(cat "$scratch/out") == "smd-transfer: error: --laban '$value': neither a file nor a model name$near (the names \
are 'default', 'none'; a model file is an smd-laban/1 model, as 'smd-laban train' writes)" ]] ||
    fail "--laban $value message: $(cat "$scratch/out")"
done
# A .glb given as the take says what it is.
rm -f "$scratch/bad.glb"
"$transfer" "$scratch/main.glb" -o "$scratch/bad.glb" >"$scratch/out" 2>&1; rc=$?
[[ $rc -eq 1 && $(cat "$scratch/out") == "smd-transfer: error: $scratch/main.glb: is a binary glTF (.glb), not a take \
(smd-take/1 or smd-stream/1 JSON); a .glb holds characters or an animated scene (smd-view shows it; smd-stylize, \
smd-extract and smd-transfer --character read it)" ]] || fail "a .glb as the take: exit $rc, $(cat "$scratch/out")"

# A character per track. A two-track script whose tracks name different characters, the mannequin
# and the bundled puppet (by name, as data/characters/<name>.glb): two characters named after the
# tracks, each with its own body — three.js finds the mannequin's one skinned mesh and the puppet's
# three — and the puppet plays the default library (whose clips name mannequin.glb) with no fallback.
synth=$tools/smd-synth
characters=$root/data/characters
cat >"$scratch/duet.script.json" <<'JSON'
{ "format": "smd-script/1", "rate_hz": 90,
  "tracks": [
    { "id": "mime", "character": "mannequin", "start": { "p": [0.0, 1.0, 0.0], "yaw": 0.0 },
      "actions": [ { "action": "Idle", "duration": 0.6 },
                   { "action": "Walk", "duration": 2.0, "target": [0.0, 1.0, 1.5] },
                   { "action": "Idle", "duration": 0.6 } ] },
    { "id": "judy", "character": "puppet", "start": { "p": [1.2, 1.0, 0.0], "yaw": 0.0 },
      "actions": [ { "action": "Idle", "duration": 0.6 },
                   { "action": "Walk", "duration": 2.0, "target": [1.2, 1.0, 1.5] },
                   { "action": "Idle", "duration": 0.6 } ] } ] }
JSON
"$synth" "$scratch/duet.script.json" -o "$scratch/duet.smd.json" 2>"$scratch/log" ||
  fail "smd-synth of the two-track script failed: $(cat "$scratch/log")"
[[ $(jq -c '[.tracks[].character]' "$scratch/duet.smd.json") == '["mannequin","puppet"]' ]] ||
  fail "the synthesized take does not keep the tracks' characters: $(jq -c '[.tracks[].character]' "$scratch/duet.smd.json")"
# The body mesh of each mesh node of a written scene, by the character file it came from, in node
# order: "mannequin puppet puppet puppet" (two characters of one file share its meshes).
body_meshes() { gltf_json "$1" | jq -r '.meshes as $m | [.nodes[] | select(.mesh != null) | $m[.mesh].name |
  select(test("_body")) | sub("_body.*"; "")] | join(" ")'; }
character_nodes() { gltf_json "$1" | jq -r '[.nodes[] | select(.extras.smd == "character") | .name] | join(" ")'; }
three_characters() { # FILE: "name:skinned_meshes:joints ..." as three.js sees the characters
  timeout 180 node "$data/../js/three_load.mjs" "$1" >"$scratch/three3.json" 2>"$scratch/three.err" ||
    { echo "three.js could not load $1: $(tail -3 "$scratch/three.err")"; return; }
  jq -r '[.characters[] | "\(.name):\(.skinned_meshes):\(.joints)"] | join(" ")' "$scratch/three3.json"; }
"$transfer" "$scratch/duet.smd.json" -o "$scratch/duet.glb" 2>"$scratch/log" ||
  fail "transfer of the two-character take failed: $(cat "$scratch/log")"
if [[ -f $scratch/duet.glb ]]; then
  validate "$scratch/duet.glb"
  [[ $(character_nodes "$scratch/duet.glb") == "mime judy" ]] ||
    fail "the characters should be named after the tracks: $(character_nodes "$scratch/duet.glb")"
  [[ $(gltf_json "$scratch/duet.glb" | jq -r '[.animations[].name] | sort | join(" ")') == "judy mime scene" ]] ||
    fail "expected the animations judy, mime and scene: $(gltf_json "$scratch/duet.glb" | jq -c '[.animations[].name]')"
  [[ $(body_meshes "$scratch/duet.glb") == "mannequin puppet puppet puppet" ]] ||
    fail "track mime should be the mannequin and judy the puppet: meshes $(body_meshes "$scratch/duet.glb")"
  grep -q "default for its kind" "$scratch/log" && fail "the puppet fell back to default clips: $(cat "$scratch/log")"
  [[ $(gltf_json "$scratch/duet.glb" | jq '[.animations[] | select(.name == "scene") | .extras.segments[] | select(.character == "judy" and .clip == "Walk")] | length') -ge 1 ]] ||
    fail "the puppet does not play its Walk: $(gltf_json "$scratch/duet.glb" | jq -c '[.animations[] | select(.name == "scene") | .extras.segments[]]')"
  if ((three_ok)); then
    [[ $(three_characters "$scratch/duet.glb") == "mime:1:30 judy:3:30" ]] ||
      fail "three.js should see the mannequin's one mesh and the puppet's three: $(three_characters "$scratch/duet.glb")"
  fi
fi
# --character TRACK=FILE overrides one track; --character FILE is every track's, TRACK=FILE still wins.
"$transfer" "$scratch/duet.smd.json" --character "judy=$characters/mannequin.glb" -o "$scratch/duet-m.glb" 2>"$scratch/log" ||
  fail "--character judy=mannequin.glb failed: $(cat "$scratch/log")"
[[ -f $scratch/duet-m.glb ]] && [[ $(body_meshes "$scratch/duet-m.glb") != "mannequin mannequin" ]] &&
  fail "--character judy=mannequin.glb: meshes $(body_meshes "$scratch/duet-m.glb")"
[[ -f $scratch/duet-m.glb && $(character_nodes "$scratch/duet-m.glb") != "mime judy" ]] &&
  fail "an override must not rename the track's character: $(character_nodes "$scratch/duet-m.glb")"
if ((three_ok)) && [[ -f $scratch/duet-m.glb ]]; then
  [[ $(three_characters "$scratch/duet-m.glb") == "mime:1:30 judy:1:30" ]] ||
    fail "three.js after --character judy=mannequin.glb: $(three_characters "$scratch/duet-m.glb")"
fi
"$transfer" "$scratch/duet.smd.json" --character "$characters/puppet.glb" --character "judy=$characters/mannequin.glb" \
  -o "$scratch/duet-p.glb" 2>"$scratch/log" || fail "--character FILE with TRACK=FILE failed: $(cat "$scratch/log")"
[[ -f $scratch/duet-p.glb ]] && [[ $(body_meshes "$scratch/duet-p.glb") != "puppet puppet puppet mannequin" ]] &&
  fail "--character puppet.glb --character judy=mannequin.glb: meshes $(body_meshes "$scratch/duet-p.glb")"
# A character file relative to the take's folder, and a name that is no character (a story's
# "knight"): a warning, and the track plays the library's character.
mkdir -p "$scratch/stage/cast"
cp "$characters/puppet.glb" "$characters/puppet.stages.json" "$scratch/stage/cast/"
jq '.tracks[0].character = "cast/puppet.glb" | .tracks[1].character = "knight"' "$scratch/duet.smd.json" >"$scratch/stage/duet.smd.json"
"$transfer" "$scratch/stage/duet.smd.json" -o "$scratch/stage.glb" 2>"$scratch/log" ||
  fail "a take naming a file beside it and a non-character failed: $(cat "$scratch/log")"
[[ -f $scratch/stage.glb ]] && [[ $(body_meshes "$scratch/stage.glb") != "puppet puppet puppet mannequin" ]] &&
  fail "cast/puppet.glb beside the take, knight: meshes $(body_meshes "$scratch/stage.glb")"
grep -q "warning: .*'knight'.*neither a bundled character" "$scratch/log" ||
  fail "no warning for a character that names nothing: $(cat "$scratch/log")"
# Errors: an unknown TRACK, a missing file (named on the command line or by the take), a second
# FILE for every track (a usage error).
EXPECT="'nobody'" bad "--character for a track the take does not have" "$scratch/duet.smd.json" \
  --character "nobody=$characters/puppet.glb"
grep -q "'mime', 'judy'" "$scratch/out" || fail "the unknown track's error should list the take's tracks: $(cat "$scratch/out")"
EXPECT="the take has no track 'jduy' (did you mean 'judy'?) (its tracks: 'mime', 'judy')" \
  bad "--character for a misspelt track" "$scratch/duet.smd.json" --character "jduy=$characters/puppet.glb"
EXPECT="missing.glb" bad "--character TRACK=FILE with a missing file" "$scratch/duet.smd.json" \
  --character "judy=$scratch/missing.glb"
grep -q "track 'judy'" "$scratch/out" || fail "the missing file's error should name the track: $(cat "$scratch/out")"
head -c 2000 "$characters/puppet.glb" >"$scratch/stage/cast/cut.glb"
jq '.tracks[1].character = "cast/cut.glb"' "$scratch/duet.smd.json" >"$scratch/stage/cut.smd.json"
EXPECT="cut.glb" bad "a take naming a character file that cannot be read" "$scratch/stage/cut.smd.json"
jq '.tracks[1].character = "cast/nowhere.glb"' "$scratch/duet.smd.json" >"$scratch/stage/nowhere.smd.json"
EXPECT="nowhere.glb" bad "a take naming a missing character file" "$scratch/stage/nowhere.smd.json"
rm -f "$scratch/bad.glb"
"$transfer" "$scratch/duet.smd.json" --character "$characters/puppet.glb" --character "$characters/mannequin.glb" \
  -o "$scratch/bad.glb" >"$scratch/out" 2>&1; rc=$?
[[ $rc -eq 2 ]] || fail "two --character FILEs should be a usage error (2), got $rc: $(cat "$scratch/out")"
[[ -e $scratch/bad.glb ]] && fail "two --character FILEs left an output"

# A third-party character with its own clip names; actions without a clip fall back with a warning.
robot=$data/../../../shared/data/gltf/threejs_RobotExpressive/RobotExpressive.glb
if [[ -f $robot ]]; then
  jq --arg f "$(cd "$(dirname "$robot")" && pwd)/RobotExpressive.glb" '
    def clip(n): {"file": $f, "animation": n};
    .actions |= map(
      if .name == "Walk" then .clip = clip("Walking") elif .name == "Jump" then .clip = clip("Jump")
      elif .name == "Punch" then .clip = clip("Punch") elif .name == "Idle" then .clip = clip("Idle")
      elif .name == "Dance" then .clip = clip("Dance") elif .name == "Greet" then .clip = clip("Wave")
      else del(.clip) end)' "$root/data/actions/default.library.json" >"$scratch/robot.library.json"
  "$transfer" "$take" --library "$scratch/robot.library.json" -o "$scratch/robot.glb" 2>"$scratch/log" ||
    fail "RobotExpressive transfer failed: $(cat "$scratch/log")"
  grep -q "Side Walk" "$scratch/log" || fail "no fallback warning for Side Walk: $(cat "$scratch/log")"
  if [[ -f $scratch/robot.glb ]]; then
    validate "$scratch/robot.glb"
    ((three_ok)) && three_check "$scratch/robot.glb" any
    robot_scene=$(duration_of "$scratch/robot.glb" scene)
    jq -n --argjson a "$robot_scene" --argjson b "$take_duration" '($a - $b) | fabs < 0.05' | grep -q true ||
      fail "robot scene lasts $robot_scene s, the take $take_duration s"
  fi
else
  echo "SKIP (part): RobotExpressive.glb not found beside the project (../shared/data/gltf)"
fi

if ((failures > 0)); then
  echo "$failures failure(s)"
  exit 1
fi
echo "smd-transfer: all checks passed"
