#!/usr/bin/env bash
# Every reader, through the tool a user runs it with, on each class of bad input (docs/reading.md):
# a file cut short, a number out of range (1e999), 100,000 levels of nesting, a value of the wrong
# type. Each must end within a few seconds in exit 1, with a message naming the file and the line
# and column, and leave no output file. Prints the messages (the table of docs/reading.md).
#   test_hostile_inputs.sh TOOLS_DIR DATA_DIR
set -uo pipefail
tools=$1
data=$2
root=$(cd "$data/../.." && pwd)
source "$(dirname "${BASH_SOURCE[0]}")/tool_support.sh"

# mutate CLASS IN OUT: writes IN changed by one class of bad input.
mutate() {
  python3 - "$1" "$2" "$3" <<'EOF'
import re, sys
kind, src, dst = sys.argv[1:]
text = open(src, encoding="utf-8").read()
if kind == "truncated":
    text = text[: len(text) * 3 // 5]
elif kind in ("overflow", "type"):
    # the first number that is a member's value (the first string after "format" where none is)
    new = "1e999" if kind == "overflow" else '"text"'
    number = r'(":\s*)-?\d+(\.\d+)?([eE][-+]?\d+)?'
    if re.search(number, text):
        text = re.sub(number, lambda m: m.group(1) + new, text, count=1)
    elif '"format"' in text:
        start = text.index('"format"') + len('"format"')
        text = text[:start] + re.sub(r'(,\s*"[^"]*":\s*)"[^"]*"', lambda m: m.group(1) + ("1e999" if kind == "overflow" else "5"), text[start:], count=1)
    else:
        # an array element
        text = re.sub(r'([\[,]\s*)-?\d+(\.\d+)?([eE][-+]?\d+)?', lambda m: m.group(1) + new, text, count=1)
elif kind == "deep":
    brace = text.index("{")
    text = text[: brace + 1] + '"deep": ' + "[" * 100000 + "]" * 100000 + ", " + text[brace + 1 :]
open(dst, "w", encoding="utf-8").write(text)
EOF
}

# check READER FILE COMMAND... : the command must fail on FILE as described above; "$out" is the
# output path the command was given.
check() {
  local reader=$1 file=$2
  shift 2
  rm -f "$out"
  timeout 10 "$@" >"$scratch/stdout" 2>"$scratch/err"
  local rc=$?
  local message
  message=$(grep -m1 -E "error|: line " "$scratch/err" | head -c 300)
  if [[ $rc -eq 124 ]]; then
    fail "$reader $(basename "$file"): still running after 10 s"
  elif [[ $rc -ne 1 ]]; then
    fail "$reader $(basename "$file"): exit $rc, expected 1: $(head -c 300 "$scratch/err")"
  elif ! grep -qE "$(basename "$file"): line [0-9]+(, column [0-9]+)?: " "$scratch/err"; then
    fail "$reader $(basename "$file"): the message does not name the file, line and column: $message"
  fi
  [[ -e "$out" ]] && fail "$reader $(basename "$file"): an output file was left"
  message=${message#*error: }
  printf '| %s | %s | `%s` |\n' "$reader" "$(basename "$file")" "${message/#$(dirname "$file")\//}" >>"$scratch/table"
}

out=$scratch/out.any
mkdir -p "$scratch/character/clips"
cp "$root/data/characters/mannequin/clips/jump.clip.json" "$scratch/character/clips/"
printf '%s\n' '{"format":"smd-profile/1","user":"a","rate_hz":90,"rho":0.3,"still_floor_speed":0.02,"still_floor_angular":0.15,"still_relative":0.1}' >"$scratch/good.profile.json"
printf '%s\n' '{"format": "smd-partition/1", "pelvis": "Hips", "chest": "Spine2", "head": "Head"}' >"$scratch/good.partition.json"
python3 - "$root/data/laban/default.laban.json" "$scratch/good.hmm.json" <<'EOF'
import json, sys
model = json.load(open(sys.argv[1]))
json.dump(model["classifier"]["models"][0], open(sys.argv[2], "w"), indent=1)
EOF
take=$data/golden/take.smd.json
glb=$root/data/characters/mannequin.glb

for kind in truncated overflow deep type; do
  d=$scratch/$kind
  mkdir -p "$d"
  mutate $kind "$data/golden/take.smd.json" "$d/$kind.smd.json"
  check take "$d/$kind.smd.json" "$tools/smd-recognize" "$d/$kind.smd.json" -o "$out"
  mutate $kind "$data/golden/stream.smd.jsonl" "$d/$kind.smd.jsonl"
  [[ $kind == truncated ]] || check stream "$d/$kind.smd.jsonl" "$tools/smd-recognize" "$d/$kind.smd.jsonl" -o "$out"
  mutate $kind "$data/golden/library.library.json" "$d/$kind.library.json"
  check library "$d/$kind.library.json" "$tools/smd-recognize" "$take" -l "$d/$kind.library.json" -o "$out"
  mutate $kind "$data/golden/actions.actions.json" "$d/$kind.actions.json"
  check actions "$d/$kind.actions.json" "$tools/smd-transfer" "$take" -a "$d/$kind.actions.json" -o "$out"
  mutate $kind "$data/scripts/story.script.json" "$d/$kind.script.json"
  check script "$d/$kind.script.json" "$tools/smd-synth" "$d/$kind.script.json" -o "$out"
  mutate $kind "$scratch/good.profile.json" "$d/$kind.profile.json"
  check profile "$d/$kind.profile.json" "$tools/smd-recognize" "$take" -p "$d/$kind.profile.json" -o "$out"
  mutate $kind "$root/data/characters/mannequin.stages.json" "$d/$kind.stages.json"
  check stages "$d/$kind.stages.json" "$tools/smd-stylize" "$glb" -a Punch -t 1 --stages "$d/$kind.stages.json" -o "$out"
  mutate $kind "$scratch/good.partition.json" "$d/$kind.partition.json"
  check partition "$d/$kind.partition.json" "$tools/smd-stylize" "$glb" -a Punch -w 1 --partition "$d/$kind.partition.json" -o "$out"
  mkdir -p "$d/character/clips"
  cp "$scratch/character/clips/jump.clip.json" "$d/character/clips/"
  mutate $kind "$root/data/characters/mannequin/rig.json" "$d/character/rig.json"
  check rig "$d/character/rig.json" "$tools/smd-character" "$d/character" -o "$out"
  mutate $kind "$root/data/laban/default.laban.json" "$d/$kind.laban.json"
  check "Laban model" "$d/$kind.laban.json" "$tools/smd-recognize" "$take" --laban "$d/$kind.laban.json" -o "$out"
  mutate $kind "$data/laban/fit_hmm_data.json" "$d/$kind.sequences.json"
  check "HMM sequences" "$d/$kind.sequences.json" "$tools/smd-laban" fit-hmm "$d/$kind.sequences.json" --states 2 --topology ergodic --iterations 1 -o "$out"
done

# Bounds a script cannot pass: repeats and durations that would allocate without limit.
sed 's/"duration": \([0-9.]*\)/"duration": 1e12/' "$data/scripts/story.script.json" >"$scratch/long.script.json"
check "script duration" "$scratch/long.script.json" "$tools/smd-synth" "$scratch/long.script.json" -o "$out"
python3 - "$data/scripts/story.script.json" "$scratch/repeat.script.json" <<'EOF'
import re, sys
text = open(sys.argv[1]).read()
open(sys.argv[2], "w").write(re.sub(r'"duration"', '"repeat": 1000000000, "duration"', text, count=1))
EOF
check "script repeat" "$scratch/repeat.script.json" "$tools/smd-synth" "$scratch/repeat.script.json" -o "$out"

echo "| reader | file | message |"
echo "|---|---|---|"
cat "$scratch/table"
((failures == 0)) || { echo "$failures failure(s)"; exit 1; }
echo "ok"
