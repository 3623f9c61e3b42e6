// Loads a .glb with three.js's GLTFLoader (the release smd-view embeds) inside headless Chromium and
// prints what three.js made of it as JSON on stdout:
//   { "file", "skinned_meshes": N, "meshes", "lines",
//     "characters": [{ "name", "skinned_meshes", "joints" }],   nodes with extras {"smd":"character"}
//     "skinned_meshes_by_root": { "<top-level node>": n },      by the top node their joints hang under
//     "animations": [{ "name", "duration", "tracks", "segments" }],  segments: extras.segments length
//     "error": null | "why it did not load", "console_errors", "console_warnings", "page_errors" }
// A skinned mesh belongs to the character whose node its first joint hangs under (smd writes
// skinned mesh nodes at the scene root, their skeleton under the character's placement node).
// Exits 1 when the file does not load or the page logs an error, 2 on usage errors.
//   node tests/js/three_load.mjs FILE.glb        e.g. | jq '.characters[] | .skinned_meshes'
import path from 'node:path';
import { inThreePage, readGlb } from './chromium.mjs';

const tool = 'three_load.mjs';
const args = process.argv.slice(2);
if (args.includes('--help') || args.includes('-h')) {
  console.log('usage: node three_load.mjs FILE.glb');
  process.exit(0);
}
if (args.length !== 1) {
  console.error('usage: node three_load.mjs FILE.glb');
  process.exit(2);
}
const file = args[0];
const bytes = readGlb(tool, file);

// extras.segments per animation, from the file's own JSON chunk (three.js does not keep them).
function segmentCounts(buffer) {
  try {
    if (buffer.length < 20 || buffer.toString('latin1', 0, 4) !== 'glTF') return {};
    const json = JSON.parse(buffer.subarray(20, 20 + buffer.readUInt32LE(12)).toString('utf8'));
    const counts = {};
    (json.animations || []).forEach((a, i) => {
      const s = a.extras && Array.isArray(a.extras.segments) ? a.extras.segments.length : 0;
      counts[a.name !== undefined ? a.name : `animation_${i}`] = s;
    });
    return counts;
  } catch (e) {
    return {};
  }
}

const result = await inThreePage(
  tool,
  async (base64) => {
    const loaded = await window.smdLoadGlb(base64);
    if (loaded.error) return { error: loaded.error };
    const { gltf, root } = loaded;
    root.updateMatrixWorld(true);
    const skinned = [];
    let meshes = 0;
    let lines = 0;
    root.traverse((o) => {
      if (o.isSkinnedMesh) skinned.push(o);
      if (o.isMesh) ++meshes;
      if (o.isLine) ++lines;
    });
    const topOf = (o) => {
      while (o.parent && o.parent !== root) o = o.parent;
      return o;
    };
    const characterOf = (o) => {
      for (; o; o = o.parent) if (o.userData && o.userData.smd === 'character') return o;
      return null;
    };
    const characters = [];
    root.traverse((o) => {
      if (o.userData && o.userData.smd === 'character') characters.push({ node: o, name: o.name, skinned_meshes: 0, joints: new Set() });
    });
    const byRoot = {};
    for (const mesh of skinned) {
      const anchor = mesh.skeleton && mesh.skeleton.bones.length ? mesh.skeleton.bones[0] : mesh;
      const top = topOf(anchor);
      const key = top.name || '(unnamed)';
      byRoot[key] = (byRoot[key] || 0) + 1;
      const character = characterOf(anchor);
      const entry = characters.find((c) => c.node === character);
      if (entry) {
        ++entry.skinned_meshes;
        for (const bone of mesh.skeleton.bones) entry.joints.add(bone.uuid);
      }
    }
    return {
      skinned_meshes: skinned.length,
      meshes,
      lines,
      characters: characters.map((c) => ({ name: c.name, skinned_meshes: c.skinned_meshes, joints: c.joints.size })),
      skinned_meshes_by_root: byRoot,
      animations: gltf.animations.map((a) => ({ name: a.name, duration: a.duration, tracks: a.tracks.length })),
      error: null,
    };
  }, bytes.toString('base64'));
const segments = segmentCounts(bytes);
for (const a of result.animations || []) a.segments = segments[a.name] || 0;
const out = {
  file: path.resolve(file),
  ...result,
};
console.log(JSON.stringify(out, null, 2));
process.exit(out.error || out.console_errors.length || out.page_errors.length ? 1 : 0);
