#!/usr/bin/env bash
# smd-stylize and smd-extract as users meet them: a BVH punch stylized Sudden/Strong becomes a .glb
# the Khronos validator accepts with a different duration; neutral keeps it; the stages file is
# honoured; a joint's trajectory comes out as a take; bad input names the file and leaves nothing.
# With ../shared/data present, RobotExpressive (glTF with 752 bad weights) goes through as well.
#   test_smd_stylize.sh TOOLS_DIR DATA_DIR
set -uo pipefail
tools=$1
data=$2
stylize=$tools/smd-stylize
extract=$tools/smd-extract
source "$(dirname "${BASH_SOURCE[0]}")/glb_support.sh"
duration() { node -e '
  const fs = require("fs"); const b = fs.readFileSync(process.argv[1]);
  const json = JSON.parse(b.subarray(20, 20 + b.readUInt32LE(12)).toString());
  let d = 0; for (const a of json.animations) for (const s of a.samplers) d = Math.max(d, json.accessors[s.input].max[0]);
  console.log(d.toFixed(4));' "$1"; }

bvh=$data/bvh/humanoid_punch.bvh
"$stylize" --help | grep -q -- "--weight" || fail "--help does not list --weight"
"$stylize" "$bvh" -o "$scratch/x.glb" >/dev/null 2>&1; rc=$?
[[ $rc -eq 2 ]] || fail "no --animation should be a usage error (2), got $rc"

"$stylize" "$bvh" -a humanoid_punch -o "$scratch/neutral.glb" || fail "neutral stylize failed"
"$stylize" "$bvh" -a humanoid_punch -t 1 -w 1 -o "$scratch/sudden_strong.glb" || fail "sudden strong failed"
"$stylize" "$bvh" -a humanoid_punch -t -1 -o "$scratch/sustained.glb" || fail "sustained failed"
"$stylize" "$bvh" -a humanoid_punch -t 1 -o "$scratch/sudden.glb" || fail "sudden failed"
"$stylize" "$bvh" -a humanoid_punch -w -1 -o "$scratch/light.glb" || fail "light failed"
"$stylize" "$bvh" -a humanoid_punch -w 1 -o "$scratch/strong.glb" || fail "strong failed"
for f in neutral sudden sudden_strong sustained light strong; do validate "$scratch/$f.glb"; done
n=$(duration "$scratch/neutral.glb")
[[ $n == 1.3000 ]] || fail "neutral duration $n, expected the BVH's 1.3 s"
[[ $(duration "$scratch/light.glb") == "$n" ]] || fail "Weight must keep the duration: $(duration "$scratch/light.glb")"
# Time's direction (§5.4.3): Sudden (+1) shortens the execution and lengthens the anticipation,
# Sustained (-1) the reverse; the stage lengths are read from the extras' stage ends.
stage_length() { # GLB STAGE-INDEX (1 anticipation, 2 execution)
  gltf_json "$1" | jq --argjson k "$2" '.animations[0].extras.stylized.stages as $e | $e[$k] - $e[$k - 1]'; }
for k in 1 2; do
  declare "neutral_$k=$(stage_length "$scratch/neutral.glb" $k)"
  declare "sudden_$k=$(stage_length "$scratch/sudden.glb" $k)"
  declare "sustained_$k=$(stage_length "$scratch/sustained.glb" $k)"
done
awk -v s="$sudden_2" -v n="$neutral_2" -v t="$sustained_2" 'BEGIN { exit !(s < n && t > n) }' ||
  fail "execution: Sudden $sudden_2 s, neutral $neutral_2 s, Sustained $sustained_2 s (Sudden shorter, Sustained longer)"
awk -v s="$sudden_1" -v n="$neutral_1" -v t="$sustained_1" 'BEGIN { exit !(s > n && t < n) }' ||
  fail "anticipation: Sudden $sudden_1 s, neutral $neutral_1 s, Sustained $sustained_1 s (Sudden longer, Sustained shorter)"
cmp -s "$scratch/neutral.glb" "$scratch/light.glb" && fail "Weight -1 left the clip unchanged"
# Weight's direction (§5.4.3: the motion scaled about the first frame by 1/2 for Light, 2 for
# Strong): Light moves the joints less far from their first pose than neutral, Strong farther.
amp_light=$(rotation_amplitude "$scratch/light.glb")
amp_neutral=$(rotation_amplitude "$scratch/neutral.glb")
amp_strong=$(rotation_amplitude "$scratch/strong.glb")
awk -v l="$amp_light" -v n="$amp_neutral" -v s="$amp_strong" 'BEGIN { exit !(l < 0.9 * n && s > 1.1 * n) }' ||
  fail "Weight's direction: rotation amplitude Light $amp_light, neutral $amp_neutral, Strong $amp_strong"
cat >"$scratch/punch.stages.json" <<'JSON'
{"format": "smd-stages/1", "clips": [{"clip": "humanoid_punch", "preparation": 0.1, "anticipation": 0.45,
  "execution": 0.72, "follow_through": 1.05, "transition": 1.3}]}
JSON
"$stylize" "$bvh" -a humanoid_punch -t 1 --stages "$scratch/punch.stages.json" -o "$scratch/staged.glb" ||
  fail "--stages failed"
[[ $(duration "$scratch/staged.glb") != $(duration "$scratch/sudden_strong.glb") ]] ||
  fail "hand-given stages should change the result"

# The bundled mannequin: its stages file beside the .glb is used when --stages is not given.
mannequin=$data/../../data/characters/mannequin
"$stylize" "$mannequin.glb" -a Punch -t 1 -w 0.5 -o "$scratch/m1.glb" || fail "mannequin Punch failed"
"$stylize" "$mannequin.glb" -a Punch -t 1 -w 0.5 --stages "$mannequin.stages.json" -o "$scratch/m2.glb" ||
  fail "mannequin Punch with --stages failed"
cmp -s "$scratch/m1.glb" "$scratch/m2.glb" || fail "the .stages.json beside the .glb was not used"
validate "$scratch/m1.glb"

# A joint's trajectory as a take.
"$extract" "$bvh" --joint RightHand -o "$scratch/hand.smd.json" || fail "extract failed"
jq -e '.format == "smd-take/1" and .tracks[0].id == "RightHand" and (.tracks[0].samples | length) == 40' \
  "$scratch/hand.smd.json" >/dev/null || fail "extracted take: $(head -c 200 "$scratch/hand.smd.json")"
"$tools/smd-info" "$scratch/hand.smd.json" >/dev/null || fail "the extracted take does not validate"

# Bad input: unknown animation and joint, a truncated file, an unknown stages clip.
"$stylize" "$bvh" -a Nope -o "$scratch/never.glb" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] && grep -q "humanoid_punch.bvh: has no animation 'Nope' (it has 'humanoid_punch')" "$scratch/err" ||
  fail "unknown animation: $rc $(cat "$scratch/err")"
"$extract" "$bvh" --joint Tail -o "$scratch/never.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] && grep -q "has no joint 'Tail'" "$scratch/err" || fail "unknown joint: $rc $(cat "$scratch/err")"
head -c 900 "$bvh" >"$scratch/cut.bvh"
"$stylize" "$scratch/cut.bvh" -a cut -o "$scratch/never.glb" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] && grep -q "cut.bvh" "$scratch/err" || fail "truncated BVH: $rc $(cat "$scratch/err")"
head -c 3000 "$data/gltf/arm.glb" >"$scratch/cut.glb"
"$extract" "$scratch/cut.glb" --joint x -o "$scratch/never.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] && grep -q "cut.glb" "$scratch/err" || fail "truncated glb: $rc $(cat "$scratch/err")"
sed 's/humanoid_punch/other/' "$scratch/punch.stages.json" >"$scratch/other.stages.json"
"$stylize" "$bvh" -a humanoid_punch --stages "$scratch/other.stages.json" -o "$scratch/never.glb" 2>"$scratch/err"
grep -q "other.stages.json: has no stages for 'humanoid_punch'" "$scratch/err" || fail "stages: $(cat "$scratch/err")"
ls "$scratch"/never* >/dev/null 2>&1 && fail "a failed run left an output file"

robot=$data/../../../shared/data/gltf/threejs_RobotExpressive/RobotExpressive.glb
if [[ -f $robot ]]; then
  "$stylize" "$robot" -a Punch -t 1 -w 1 -o "$scratch/robot.glb" 2>"$scratch/err" || fail "RobotExpressive failed"
  grep -q "renormalized the skin weights of 752 vertices" "$scratch/err" || fail "repair note: $(cat "$scratch/err")"
  validate "$scratch/robot.glb"
else
  echo "SKIP: RobotExpressive (../shared/data absent)"
fi

echo "smd-stylize/smd-extract: $failures failure(s)"
[[ $failures -eq 0 ]]
