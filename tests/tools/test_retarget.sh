#!/usr/bin/env bash
# Bring your own character (issue 21): the bundled doodle played by third-party humanoids
# (../shared/data/gltf: RobotExpressive, two Quaternius characters; skipped, saying so, when absent)
# with `smd-transfer --character FILE` alone — their own clips matched by name, the rest retargeted
# from the mannequin's —:
#  - a valid .glb (Khronos validator), the scale rule's warning for the oversized files, and the note
#    of what is matched and retargeted;
#  - three.js loads one skinned character;
#  - smd-view shows it (not blank: the screenshot is checked, and kept beside the scratch as a PNG
#    when SMD_KEEP_SCREENSHOTS names a folder);
#  - Blender imports it as one armature (skipped, saying so, without blender).
# The attachments (the IK feet on the shins) are measured by tests/story/test_third_party_rigs.cpp.
set -u
tools=$1
data=$2
examples=$data/../../data/examples
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/glb_support.sh"
shared=$data/../../../shared/data/gltf
have_three=0
[[ -x /usr/bin/chromium || -n ${SMD_CHROMIUM:-} ]] && [[ -d $data/../js/node_modules/playwright-core ]] && have_three=1

checked=0
for file in threejs_RobotExpressive/RobotExpressive.glb quaternius_showcase/cyberpunk_pack_Character.glb \
  quaternius_showcase/platformer_game_pack_Character.glb; do
  character=$shared/$file
  name=$(basename "$file" .glb)
  if [[ ! -f $character ]]; then
    echo "SKIP (part): $file not found beside the project (../shared/data/gltf)"
    continue
  fi
  checked=$((checked + 1))
  "$tools/smd-transfer" "$examples/main.smd.json" --character "$character" -o "$scratch/$name.glb" \
    >"$scratch/out" 2>&1 || { fail "$name: smd-transfer failed: $(cat "$scratch/out")"; continue; }
  validate "$scratch/$name.glb"
  grep -q "clips retargeted onto it" "$scratch/out" || fail "$name: no note of the retargeted clips: $(cat "$scratch/out")"
  grep -q "falls back\|has no clip" "$scratch/out" && fail "$name: an action fell back: $(grep 'has no clip' "$scratch/out")"
  case $name in
    RobotExpressive | platformer_game_pack_Character)
      grep -q "its skeleton is .* m tall in its file's units" "$scratch/out" ||
        fail "$name: no scale warning for an oversized file: $(cat "$scratch/out")" ;;
    *)
      grep -q "m tall" "$scratch/out" && fail "$name: a person-sized character got a scale warning" ;;
  esac
  echo "$name: $(grep -o 'plays .*' "$scratch/out" | head -1 | cut -c1-160)"
  # smd-character map prints the choices as a library to edit; played as it is, it gives the same.
  "$tools/smd-character" map "$character" -o "$scratch/$name.library.json" 2>"$scratch/map" ||
    { fail "$name: smd-character map failed: $(cat "$scratch/map")"; continue; }
  grep -q "^  Walk: its own '" "$scratch/map" || fail "$name: map does not say Walk plays its own clip: $(head -3 "$scratch/map")"
  grep -q "^  Stomp: 'Stomp' retargeted from .*mannequin.glb$" "$scratch/map" ||
    fail "$name: map does not say Stomp is retargeted: $(grep Stomp "$scratch/map")"
  grep -q "^  bones: pelvis .*left upper arm .*right lower leg " "$scratch/map" || fail "$name: map lists no bones"
  jq -e --arg f "$(basename "$character")" '[.actions[] | select(.name == "Walk") | .clip.file | endswith($f)] == [true]' \
    "$scratch/$name.library.json" >/dev/null || fail "$name: the mapped Walk does not name the character's file"
  "$tools/smd-transfer" -q "$examples/main.smd.json" --library "$scratch/$name.library.json" --character "$character" \
    -o "$scratch/$name-mapped.glb" >"$scratch/out2" 2>&1 || fail "$name: the mapped library does not play: $(cat "$scratch/out2")"
  grep -q "has no clip" "$scratch/out2" && fail "$name: with the mapped library an action fell back: $(grep 'has no clip' "$scratch/out2")"
  if ((have_three)); then
    timeout 180 node "$data/../js/three_load.mjs" "$scratch/$name.glb" >"$scratch/three.json" 2>"$scratch/err" ||
      { fail "$name: three.js could not load it: $(tail -2 "$scratch/err")"; continue; }
    [[ $(jq '[.characters[] | select(.skinned_meshes > 0)] | length' "$scratch/three.json") == 1 ]] ||
      fail "$name: three.js finds $(jq -c '[.characters[] | {name, skinned_meshes}]' "$scratch/three.json")"
    "$tools/smd-view" "$scratch/$name.glb" --take "$examples/main.smd.json" -o "$scratch/$name.html" 2>"$scratch/err" ||
      { fail "$name: smd-view failed: $(cat "$scratch/err")"; continue; }
    timeout 180 node "$data/../js/view_check.mjs" --at 8.6 "$scratch/$name.html" "$scratch/$name.png" \
      >"$scratch/view.json" 2>"$scratch/err" || fail "$name: view_check: $(head -c 400 "$scratch/view.json")"
    [[ -n ${SMD_KEEP_SCREENSHOTS:-} ]] && cp "$scratch/$name.png" "$SMD_KEEP_SCREENSHOTS/"
  else
    echo "SKIP (part): chromium or playwright-core missing (scripts/deps, scripts/js-deps): $name not checked in three.js"
  fi
  if command -v blender >/dev/null; then
    timeout 300 blender -b --factory-startup --python "$here/blender_check.py" -- "$scratch/$name.glb" 1 \
      >"$scratch/blender.out" 2>&1 || fail "$name: Blender: $(grep '^{' "$scratch/blender.out" | tail -1)"
    echo "$name: Blender $(grep '^{"armatures' "$scratch/blender.out" | jq -c '{armatures, skinned_meshes}')"
  else
    echo "SKIP (part): blender missing (scripts/deps installs it): $name not imported in Blender"
  fi
done

if ((checked == 0)); then
  echo "SKIP: no third-party character in ../shared/data/gltf"
  exit 77
fi
if ((failures > 0)); then
  echo "$failures failure(s)"
  exit 1
fi
echo "all retarget checks passed"
