#!/usr/bin/env bash
# smd-view as users meet it: the bundled mannequin with the main doodle and its recognized actions
# becomes one HTML page that headless Chromium opens offline, plays and draws (not blank, no
# console errors, no request leaving the page); three.js's GLTFLoader finds the mannequin's skinned
# mesh and animations; -o - writes stdout; a page over 20 MB warns; bad input (missing, truncated or
# foreign .glb, corrupt take or action list, unknown animation) exits 1 naming the file and leaves
# nothing. Skips (77) when smd-view, chromium or the npm packages are missing (scripts/deps,
# scripts/js-deps install them).
#   test_smd_view.sh TOOLS_DIR DATA_DIR
set -uo pipefail
tools=$1
data=$2
view=$tools/smd-view
recognize=$tools/smd-recognize
js=$data/../js
root=$data/../..
source "$(dirname "${BASH_SOURCE[0]}")/tool_support.sh"

if [[ ! -x $view ]]; then
  echo "SKIP: smd-view is not built (three.js missing at configure time: run scripts/js-deps, then build)"
  exit 77
fi
mannequin=$root/data/characters/mannequin.glb
take=$root/data/examples/main.smd.json
# The mannequin's animations as its JSON chunk lists them: how many, and the first (what plays).
glb_animations() { node -e '
  const b = require("fs").readFileSync(process.argv[1]);
  const j = JSON.parse(b.subarray(20, 20 + b.readUInt32LE(12)).toString());
  console.log(j.animations.map((a) => a.name).join("\n"));' "$1"; }
mapfile -t animations < <(glb_animations "$mannequin")
((${#animations[@]} >= 2)) || fail "the mannequin lists ${#animations[@]} animations"

"$view" --help | grep -q -- "--actions" || fail "--help does not list --actions"
"$view" --version | grep -qE '^smd-view [0-9]+\..*three\.js 0\.147\.0' || fail "--version: $("$view" --version)"
"$view" >/dev/null 2>&1; rc=$?
[[ $rc -eq 2 ]] || fail "no input should be a usage error (2), got $rc"

# The page: self-contained (no src= or href= to load), the glb inside as base64.
[[ -x $recognize ]] || fail "smd-recognize is not built beside smd-view"
"$recognize" "$take" -o "$scratch/main.actions.json" || fail "smd-recognize failed"
"$view" "$mannequin" --take "$take" --actions "$scratch/main.actions.json" -o "$scratch/page.html" 2>"$scratch/err" ||
  fail "smd-view failed: $(cat "$scratch/err")"
[[ -s $scratch/err ]] && fail "smd-view printed on stderr: $(cat "$scratch/err")"
grep -qiE '<(script|link|img)[^>]* (src|href)=' "$scratch/page.html" && fail "the page loads a file: $(grep -oiE '<(script|link|img)[^>]* (src|href)=[^>]*' "$scratch/page.html" | head -3)"
grep -q 'three.js 0.147.0' "$scratch/page.html" || fail "the page does not name its three.js"
b64=$(base64 -w0 "$mannequin")
grep -qF "${b64:0:4000}" "$scratch/page.html" || fail "the page does not hold the glb as base64"
# Times from the samples, as smd-transfer reads them: a boundary moved by its samples alone is
# drawn where its samples are, with a warning naming the segment.
jq '.tracks[0].actions[0].last += 9 | .tracks[0].actions[1].first += 9' "$scratch/main.actions.json" >"$scratch/moved.json"
"$view" "$mannequin" --take "$take" --actions "$scratch/moved.json" -o "$scratch/moved.html" 2>"$scratch/err" ||
  fail "smd-view of a moved boundary failed: $(cat "$scratch/err")"
[[ $(grep -c "^smd-view: warning: $scratch/moved.json: track 'hero', segment [12] ('[A-Za-z ]*'): t[01] is " "$scratch/err") == 2 ]] ||
  fail "moved boundary: expected two warnings, got $(cat "$scratch/err")"
t1=$(jq --slurpfile a "$scratch/moved.json" '.tracks[0].samples[$a[0].tracks[0].actions[0].last][0]' "$take")
grep -qE "\"first\":0,\"last\":[0-9]+,\"match\":\"[a-z]+\",\"t0\":[-0-9.e]+,\"t1\":${t1}[,}]" "$scratch/moved.html" ||
  fail "moved boundary: the page's first segment does not end at its last sample's time ($t1)"
"$view" "$mannequin" -o - >"$scratch/stdout.html" || fail "-o - failed"
"$view" "$mannequin" -o "$scratch/file.html" || fail "-o FILE failed"
cmp -s "$scratch/stdout.html" "$scratch/file.html" || fail "-o - and -o FILE differ"
"$view" "$mannequin" --animation Walk -o "$scratch/walk.html" || fail "--animation Walk failed"
# The page plays the animation asked for (the mannequin's first is Back Flip, which plays without it).
grep -qE '"animation":"Walk","animation_index":[0-9]+' "$scratch/walk.html" ||
  fail "--animation Walk: the page does not play Walk"
grep -qE '"animation":"Walk"' "$scratch/file.html" && fail "without --animation the page should not play Walk"

# A glb as smd-transfer writes it: the animation "scene" with extras.segments (here the mannequin's
# Walk renamed, its segments given), which the page plays and shows as a timeline row of its own.
# with_json IN OUT JS: OUT is IN with its JSON chunk `j` changed by JS.
with_json() {
  node -e '
    const fs = require("fs"); const b = fs.readFileSync(process.argv[1]);
    const n = b.readUInt32LE(12); const j = JSON.parse(b.subarray(20, 20 + n).toString());
    eval(process.argv[3]);
    let text = Buffer.from(JSON.stringify(j)); text = Buffer.concat([text, Buffer.alloc((4 - text.length % 4) % 4, 32)]);
    const rest = b.subarray(20 + n); const head = Buffer.alloc(20);
    head.write("glTF", 0); head.writeUInt32LE(2, 4); head.writeUInt32LE(20 + text.length + rest.length, 8);
    head.writeUInt32LE(text.length, 12); head.writeUInt32LE(0x4E4F534A, 16);
    fs.writeFileSync(process.argv[2], Buffer.concat([head, text, rest]));' "$1" "$2" "$3"
}
with_json "$mannequin" "$scratch/scene.glb" '
  const walk = j.animations.find((a) => a.name === "Walk"); walk.name = "scene";
  walk.extras = {segments: [{action: "Walk", t0: 0, t1: 0.6, effort: {time: 0.5, weight: 0}}, {action: "Idle", t0: 0.6, t1: 1.2}]};'
"$view" "$scratch/scene.glb" --take "$take" --actions "$scratch/main.actions.json" -o "$scratch/scene.html" ||
  fail "smd-view on a glb with a scene animation failed"
with_json "$mannequin" "$scratch/badextras.glb" 'j.animations[1].extras = {segments: [{action: "Walk", t0: 1, t1: "x"}]};'

# A page over 20 MB warns: a valid glb with a 16 MB buffer.
node -e '
  const fs = require("fs");
  const json = Buffer.from(JSON.stringify({asset: {version: "2.0"}, buffers: [{byteLength: 16000000}]}).padEnd(60, " "));
  const bin = Buffer.alloc(16000000);
  const head = Buffer.alloc(12); head.write("glTF", 0); head.writeUInt32LE(2, 4);
  head.writeUInt32LE(12 + 8 + json.length + 8 + bin.length, 8);
  const chunk = (type, body) => { const h = Buffer.alloc(8); h.writeUInt32LE(body.length, 0); h.writeUInt32LE(type, 4); return Buffer.concat([h, body]); };
  fs.writeFileSync(process.argv[1], Buffer.concat([head, chunk(0x4E4F534A, json), chunk(0x004E4942, bin)]));' "$scratch/big.glb"
"$view" "$scratch/big.glb" -o "$scratch/big.html" 2>"$scratch/err" || fail "big glb failed: $(cat "$scratch/err")"
grep -q "smd-view: warning: the page is 2[0-9] MB (over 20 MB)" "$scratch/err" || fail "no size warning: $(cat "$scratch/err")"
rm -f "$scratch/big.glb" "$scratch/big.html"

# Bad input: exit 1, the file named, nothing written.
expect_bad() { # expect_bad MESSAGE-REGEX ARGS...
  local want=$1
  shift
  "$view" "$@" -o "$scratch/never.html" 2>"$scratch/err"
  local rc=$?
  [[ $rc -eq 1 ]] && grep -qE -- "$want" "$scratch/err" || fail "smd-view $*: want exit 1 and /$want/, got $rc: $(cat "$scratch/err")"
}
expect_bad "nope\.glb: cannot open" "$scratch/nope.glb"
head -c 5000 "$mannequin" >"$scratch/cut.glb"
expect_bad "cut\.glb: GLB header: truncated: the header declares [0-9]+ bytes but the file has 5000" "$scratch/cut.glb"
head -c 7 "$mannequin" >"$scratch/tiny.glb"
expect_bad "tiny\.glb: GLB header: truncated: 7 bytes, a GLB header needs 12" "$scratch/tiny.glb"
expect_bad "main\.smd\.json: GLB header: not a binary glTF \(\.glb\): no .glTF. magic" "$take"
{ printf 'glTF\001\000\000\000'; tail -c +9 "$mannequin"; } >"$scratch/v1.glb"
expect_bad "v1\.glb: GLB header: GLB version 1 \(only 2 is supported\)" "$scratch/v1.glb"
# A JSON chunk nested 100,000 levels: refused by the reading layer's bound, located, no page.
python3 - "$scratch/deep.glb" <<'EOF_PY'
import struct, sys
chunk = b'{"asset": {"version": "2.0"}, "extras": ' + b"[" * 100000 + b"]" * 100000 + b"}"
chunk += b" " * (-len(chunk) % 4)
open(sys.argv[1], "wb").write(b"glTF" + struct.pack("<II", 2, 20 + len(chunk)) + struct.pack("<II", len(chunk), 0x4E4F534A) + chunk)
EOF_PY
expect_bad "deep\.glb: line 1, column [0-9]+: JSON chunk: not valid JSON: nesting deeper than 128 levels" "$scratch/deep.glb"
[[ -e "$scratch/never.html" ]] && fail "a refused glb left a page"
head -c 3000 "$take" >"$scratch/cut.smd.json"
expect_bad "cut\.smd\.json" "$mannequin" --take "$scratch/cut.smd.json"
head -c 200 "$scratch/main.actions.json" >"$scratch/cut.actions.json"
expect_bad "cut\.actions\.json" "$mannequin" --actions "$scratch/cut.actions.json"
jq '.tracks[0].id = "villain"' "$scratch/main.actions.json" >"$scratch/villain.actions.json"
expect_bad "villain\.actions\.json: track 'villain': is not a track of .*main\.smd\.json" \
  "$mannequin" --take "$take" --actions "$scratch/villain.actions.json"
expect_bad "mannequin\.glb: has no animation 'Nope' \(it has '${animations[0]}'" "$mannequin" --animation Nope
expect_bad "badextras\.glb: animation '${animations[1]}', extras\.segments\[0\]: needs a finite number 't1'" \
  "$scratch/badextras.glb" --animation "${animations[1]}"
ls "$scratch"/never* >/dev/null 2>&1 && fail "a failed run left an output file"
ls -A "$scratch" | grep -q '\.tmp' && fail "a failed run left a temp file"

# In the browser.
chromium=${SMD_CHROMIUM:-/usr/bin/chromium}
if [[ ! -x $chromium || ! -d $js/node_modules/playwright-core ]]; then
  echo "SKIP: the browser checks (chromium or tests/js/node_modules missing: run scripts/deps and scripts/js-deps)"
  echo "smd-view: $failures failure(s)"
  [[ $failures -eq 0 ]] && exit 77
  exit 1
fi
node "$js/three_load.mjs" "$mannequin" >"$scratch/load.json" 2>"$scratch/err" ||
  fail "three_load.mjs failed: $(cat "$scratch/err") $(head -c 600 "$scratch/load.json")"
jq -e '.skinned_meshes >= 1 and (.characters | length) == 1 and .characters[0].name == "mannequin"
       and .characters[0].skinned_meshes == 1 and .skinned_meshes_by_root.mannequin == 1
       and (.animations | map(.name)) == $names
       and all(.animations[]; .duration > 0 and .tracks > 0) and (.console_errors | length) == 0' \
  --argjson names "$(printf '%s\n' "${animations[@]}" | jq -R . | jq -s .)" "$scratch/load.json" >/dev/null ||
  fail "three.js read the mannequin as: $(head -c 800 "$scratch/load.json")"
node "$js/three_load.mjs" "$scratch/cut.glb" >"$scratch/load.json" 2>&1 && fail "three_load.mjs accepted a truncated glb"

node "$js/view_check.mjs" "$scratch/page.html" "$scratch/page.png" >"$scratch/check.json" 2>"$scratch/err" ||
  fail "view_check.mjs: $(cat "$scratch/err") $(cat "$scratch/check.json")"
jq -e --arg first "${animations[0]}" '.ready and .blank == false and .stats.skinned_meshes == 1 and .stats.animation == $first
       and .stats.doodle_tracks == 1 and .stats.trajectories == 1 and .stats.timeline_rows == 1
       and .stats.segments > 5' "$scratch/check.json" >/dev/null ||
  fail "the page reported: $(cat "$scratch/check.json")"
# Every action the page shows has a colour of its own (two actions once hashed to one hue).
jq -e '.stats.colours | [.[]] | length >= 5 and length == (unique | length)' "$scratch/check.json" >/dev/null ||
  fail "actions share a colour: $(jq -c .stats.colours "$scratch/check.json")"
[[ -s $scratch/page.png ]] || fail "no screenshot"
node "$js/three_load.mjs" "$scratch/scene.glb" >"$scratch/load.json" 2>"$scratch/err" ||
  fail "three_load.mjs on scene.glb: $(cat "$scratch/err")"
jq -e '.animations | map(select(.name == "scene"))[0] | .segments == 2 and .duration > 0' "$scratch/load.json" >/dev/null ||
  fail "scene.glb read as: $(jq -c .animations "$scratch/load.json")"
node "$js/view_check.mjs" "$scratch/scene.html" "$scratch/scene.png" >"$scratch/check.json" 2>"$scratch/err" ||
  fail "view_check.mjs on scene.html: $(cat "$scratch/err") $(cat "$scratch/check.json")"
jq -e '.stats.animation == "scene" and .stats.timeline_rows == 2 and .stats.trajectories == 1' "$scratch/check.json" \
  >/dev/null || fail "the scene page reported: $(jq -c .stats "$scratch/check.json")"
if [[ -n ${SMD_VIEW_SCREENSHOTS:-} ]]; then cp "$scratch/page.png" "$scratch/scene.png" "$SMD_VIEW_SCREENSHOTS/"; fi

echo "smd-view: $failures failure(s)"
[[ $failures -eq 0 ]]
