# Shared by the tool tests that write .glb files (sourced, not run; CTest runs only test_*.sh):
# failure counting, a scratch folder removed on exit, the Khronos validator, and the glb's JSON.
# Expects $data (tests/data) to be set by the sourcing script.
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
validator=$data/../js/validate.mjs
if [[ ! -d $data/../js/node_modules/gltf-validator ]]; then
  echo "FAIL: the Khronos glTF validator is not installed; run scripts/js-deps"
  exit 1
fi
# Fails the test unless the file passes the validator with no error.
validate() { node "$validator" "$1" >"$scratch/validation" 2>&1 || fail "$1 does not validate: $(tail -5 "$scratch/validation")"; }
# The glb's JSON chunk on stdout.
gltf_json() { node -e '
  const fs = require("fs"); const b = fs.readFileSync(process.argv[1]);
  process.stdout.write(b.subarray(20, 20 + b.readUInt32LE(12)).toString());' "$1"; }
