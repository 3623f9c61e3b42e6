#!/usr/bin/env bash
# Few-shot learning of mid-air gestures drawn by other people: 26 letters drawn in the air by
# simulated people as fingertip positions only (airwriting.py: their own sizes, slants, speeds,
# rates and 1.5 mm tracker noise), each letter learned by `smd-learn eval` from 3 people and
# recognized in the others' takes. With the template check (the default) the learned library must
# read at least 95 % of them; by the patterns alone it reads far fewer (printed, and asserted lower,
# so the check is what carries the figure). Moving every take rigidly, or scaling them all by 0.25 or
# 4, must not change a single prediction.
#   test_smd_learn_airwriting.sh TOOLS_DIR DATA_DIR
set -uo pipefail
tools=$1
learn=$tools/smd-learn
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$(dirname "${BASH_SOURCE[0]}")/tool_support.sh"
py=/usr/bin/python3
"$py" -c "import numpy" 2>/dev/null || { echo "SKIP: /usr/bin/python3 with numpy (python3-numpy) is not installed"; exit 77; }

for variant in none rigid small large; do
  "$py" "$here/airwriting.py" "$scratch/$variant" --people 10 --seed 5 --transform "$variant" ||
    fail "airwriting.py --transform $variant failed"
done

"$learn" eval "$scratch/none" -k 3 -q --json -o "$scratch/none.json" || fail "smd-learn eval failed"
"$learn" eval "$scratch/none" -k 3 -q --json --no-templates -o "$scratch/patterns.json" ||
  fail "smd-learn eval --no-templates failed"
with=$(jq '.accuracy' "$scratch/none.json")
without=$(jq '.accuracy' "$scratch/patterns.json")
echo "air-written letters, 3 shots, 26 letters x 7 people: $with with templates, $without by patterns alone"
"$py" -c "import sys; sys.exit(0 if float(sys.argv[1]) >= 0.95 else 1)" "$with" ||
  fail "accuracy with templates $with < 0.95"
"$py" -c "import sys; sys.exit(0 if float(sys.argv[1]) < float(sys.argv[2]) - 0.1 else 1)" "$without" "$with" ||
  fail "patterns alone ($without) should read clearly fewer letters than with templates ($with)"
jq -e '.total == 182' "$scratch/none.json" >/dev/null || fail "expected 182 recognized takes, got $(jq .total "$scratch/none.json")"

predictions() { jq -r '.predictions[] | "\(.label) \(.predicted)"' "$1"; }
for variant in rigid small large; do
  "$learn" eval "$scratch/$variant" -k 3 -q --json -o "$scratch/$variant.json" || fail "eval of $variant failed"
  diff <(predictions "$scratch/none.json") <(predictions "$scratch/$variant.json") >"$scratch/diff" ||
    fail "$variant takes change predictions: $(head -5 "$scratch/diff")"
done

if [[ $failures -ne 0 ]]; then echo "smd-learn air-writing: $failures failure(s)"; exit 1; fi
echo "smd-learn air-writing: ok"
