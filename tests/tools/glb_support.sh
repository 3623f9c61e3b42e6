# Shared by the tool tests that write .glb files (sourced, not run; CTest runs only test_*.sh): what
# tool_support.sh gives, the Khronos validator, and the glb's JSON.
# Expects $data (tests/data) to be set by the sourcing script.
source "$(dirname "${BASH_SOURCE[0]}")/tool_support.sh"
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
# The clip's amount of motion: over every rotation channel of the glb's animations, the largest
# angle (radians) between a key and the channel's first key, summed. Float VEC4 outputs only.
rotation_amplitude() { node -e '
  const fs = require("fs"); const b = fs.readFileSync(process.argv[1]);
  const jsonLength = b.readUInt32LE(12);
  const json = JSON.parse(b.subarray(20, 20 + jsonLength).toString());
  const bin = b.subarray(20 + jsonLength + 8);
  let total = 0;
  for (const a of json.animations) for (const c of a.channels) {
    if (c.target.path !== "rotation") continue;
    const acc = json.accessors[a.samplers[c.sampler].output];
    if (acc.componentType !== 5126 || acc.type !== "VEC4") throw new Error("rotation output is not float VEC4");
    const view = json.bufferViews[acc.bufferView];
    const q = new Float32Array(bin.buffer, bin.byteOffset + (view.byteOffset || 0) + (acc.byteOffset || 0), acc.count * 4);
    let most = 0;
    for (let k = 1; k < acc.count; ++k) {
      let dot = 0; for (let i = 0; i < 4; ++i) dot += q[i] * q[4 * k + i];
      most = Math.max(most, 2 * Math.acos(Math.min(1, Math.abs(dot))));
    }
    total += most;
  }
  console.log(total.toFixed(4));' "$1"; }
