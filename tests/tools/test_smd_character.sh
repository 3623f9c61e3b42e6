#!/usr/bin/env bash
# The bundled mannequin (data/characters/mannequin.glb and .stages.json) is what smd-character
# builds from its readable sources (rig.json, clips/*.clip.json): rebuilding gives the same bytes,
# the file passes the Khronos validator, and every library action has its animation.
#   test_smd_character.sh TOOLS_DIR DATA_DIR
set -uo pipefail
tools=$1
data=$2
characters=$data/../../data/characters
library=$data/../../data/actions/default.library.json
source "$(dirname "${BASH_SOURCE[0]}")/glb_support.sh"

"$tools/smd-character" "$characters/mannequin" -o "$scratch/mannequin.glb" --stages "$scratch/mannequin.stages.json" \
  2>/dev/null || fail "smd-character failed"
cmp -s "$scratch/mannequin.glb" "$characters/mannequin.glb" ||
  fail "data/characters/mannequin.glb is stale: rebuild it with smd-character data/characters/mannequin -o data/characters/mannequin.glb --stages data/characters/mannequin.stages.json"
cmp -s "$scratch/mannequin.stages.json" "$characters/mannequin.stages.json" || fail "mannequin.stages.json is stale"
node "$data/../js/validate.mjs" "$scratch/mannequin.glb" >"$scratch/report" 2>&1 || fail "validator: $(tail -5 "$scratch/report")"
grep -q ": 0 errors, 0 warnings" "$scratch/report" || fail "validator: $(tail -1 "$scratch/report")"
missing=$(node -e '
  const fs = require("fs"); const b = fs.readFileSync(process.argv[1]);
  const json = JSON.parse(b.subarray(20, 20 + b.readUInt32LE(12)).toString());
  const have = new Set(json.animations.map(a => a.name));
  const lib = JSON.parse(fs.readFileSync(process.argv[2]));
  console.log(lib.actions.filter(a => !have.has(a.name)).map(a => a.name).join(","));' "$scratch/mannequin.glb" "$library")
[[ -z $missing ]] || fail "actions without an animation: $missing"
"$tools/smd-character" "$characters/nope" -o "$scratch/never.glb" 2>/dev/null; rc=$?
[[ $rc -eq 2 ]] || fail "a missing folder should be a usage error, got $rc"
[[ -e "$scratch/never.glb" ]] && fail "a failed run left its output"

echo "smd-character: $failures failure(s)"
[[ $failures -eq 0 ]]
