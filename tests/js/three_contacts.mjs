// Checks the contacts a transferred scene records (docs/formats.md, "Transferred scene": the `scene`
// animation's extras.interactions[].contacts, [{t, a: {node}, b: {node}}]) with three.js's own
// evaluation of the animation: in headless Chromium, three.js's GLTFLoader loads the file, its
// AnimationMixer is set to each contact's time, and the world distance between the two named nodes
// is measured. Prints JSON on stdout:
//   { "file", "contacts": [{ "interaction", "t", "a", "b", "distance" }], "max_distance",
//     "error": null | "why", "console_errors", "page_errors" }
// Exits 1 when the file does not load, has no `scene` animation, records no contact, names a node
// the file does not have, or a distance exceeds --max (metres; default 0.03).
//   node tests/js/three_contacts.mjs FILE.glb [--max 0.03]
import path from 'node:path';
import { inThreePage, readGlb } from './chromium.mjs';

const tool = 'three_contacts.mjs';
const args = process.argv.slice(2);
const usage = 'usage: node three_contacts.mjs FILE.glb [--max METRES]';
if (args.includes('--help') || args.includes('-h')) {
  console.log(usage);
  process.exit(0);
}
let file = null;
let max = 0.03;
for (let i = 0; i < args.length; ++i) {
  if (args[i] === '--max' && i + 1 < args.length) max = Number(args[++i]);
  else if (file === null) file = args[i];
  else {
    console.error(usage);
    process.exit(2);
  }
}
if (file === null || !(max > 0)) {
  console.error(usage);
  process.exit(2);
}
const bytes = readGlb(tool, file);

// The glTF JSON chunk, read here rather than through three.js, which does not keep an animation's
// extras.
function gltfJson(buffer) {
  if (buffer.length < 20 || buffer.readUInt32LE(0) !== 0x46546c67) throw new Error('not a binary glTF (.glb)');
  const length = buffer.readUInt32LE(12);
  if (buffer.readUInt32LE(16) !== 0x4e4f534a || 20 + length > buffer.length) throw new Error('no JSON chunk');
  return JSON.parse(buffer.subarray(20, 20 + length).toString('utf8'));
}

function fail(why) {
  console.log(JSON.stringify({ file: path.resolve(file), error: why }));
  process.exit(1);
}

let doc;
try {
  doc = gltfJson(bytes);
} catch (e) {
  fail(`${file}: ${e.message}`);
}
const scene = (doc.animations || []).find((a) => a.name === 'scene');
if (!scene) fail(`${file}: no animation 'scene'`);
const interactions = (scene.extras && scene.extras.interactions) || [];
const wanted = [];
for (const i of interactions)
  for (const c of i.contacts || [])
    wanted.push({ interaction: i.interaction, t: c.t, a: c.a && c.a.node, b: c.b && c.b.node });
if (wanted.length === 0) fail(`${file}: the scene's extras record no contact`);

const result = await inThreePage(
  tool,
  
    async ({ base64, contacts }) => {
      const loaded = await window.smdLoadGlb(base64);
      if (loaded.error) return { error: loaded.error };
      const { gltf, root } = loaded;
      const clip = gltf.animations.find((a) => a.name === 'scene');
      if (!clip) return { error: "three.js found no animation 'scene'" };
      const mixer = new THREE.AnimationMixer(root);
      mixer.clipAction(clip).play();
      const pa = new THREE.Vector3();
      const pb = new THREE.Vector3();
      const out = [];
      for (const c of contacts) {
        const a = root.getObjectByName(THREE.PropertyBinding.sanitizeNodeName(String(c.a)));
        const b = root.getObjectByName(THREE.PropertyBinding.sanitizeNodeName(String(c.b)));
        if (!a || !b) return { error: `no node '${a ? c.b : c.a}' in the file (contact at ${c.t} s)` };
        mixer.setTime(c.t);
        root.updateMatrixWorld(true);
        a.getWorldPosition(pa);
        b.getWorldPosition(pb);
        out.push({ ...c, distance: pa.distanceTo(pb) });
      }
      return { contacts: out, error: null };
    },
    { base64: bytes.toString('base64'), contacts: wanted },
  );
const distances = (result.contacts || []).map((c) => c.distance);
const out = {
  file: path.resolve(file),
  ...result,
  max_distance: distances.length ? Math.max(...distances) : null,
};
if (!out.error && out.max_distance > max)
  out.error = `contact nodes ${out.max_distance.toFixed(4)} m apart (more than ${max} m)`;
console.log(JSON.stringify(out));
process.exit(out.error || out.console_errors.length || out.page_errors.length ? 1 : 0);
