// Plays a .glb's animation with three.js's own AnimationMixer (the release smd-view embeds) inside
// headless Chromium and prints where each character's skeleton root is at the given times, in world
// space, as JSON on stdout:
//   { "file", "animation", "duration",
//     "samples": [{ "t": seconds, "roots": { "<character node name>": [x, y, z] } }],
//     "error": null | "why", "console_errors", "page_errors" }
// Characters are the nodes with extras {"smd":"character"}; a character's skeleton root is the
// first bone found under it. Exits 1 when the file does not load or has no such animation.
//   node tests/js/three_motion.mjs FILE.glb [--animation scene] [--step 0.25]
import path from 'node:path';
import { inThreePage, readGlb } from './chromium.mjs';

const tool = 'three_motion.mjs';
const args = process.argv.slice(2);
const usage = 'usage: node three_motion.mjs FILE.glb [--animation NAME] [--step SECONDS]';
if (args.includes('--help') || args.includes('-h')) {
  console.log(usage);
  process.exit(0);
}
let file = null;
let animationName = 'scene';
let step = 0.25;
for (let i = 0; i < args.length; ++i) {
  if (args[i] === '--animation' && i + 1 < args.length) animationName = args[++i];
  else if (args[i] === '--step' && i + 1 < args.length) step = Number(args[++i]);
  else if (file === null) file = args[i];
  else {
    console.error(usage);
    process.exit(2);
  }
}
if (file === null || !(step > 0)) {
  console.error(usage);
  process.exit(2);
}
const bytes = readGlb(tool, file);

const result = await inThreePage(
  tool,
  
    async ({ base64, name, dt }) => {
      const loaded = await window.smdLoadGlb(base64);
      if (loaded.error) return { error: loaded.error };
      const { gltf, root } = loaded;
      const clip = gltf.animations.find((a) => a.name === name);
      if (!clip) return { error: `no animation '${name}' (has ${gltf.animations.map((a) => a.name).join(', ')})` };
      const characters = [];
      root.traverse((o) => {
        if (o.userData && o.userData.smd === 'character') {
          let bone = null;
          o.traverse((c) => {
            if (!bone && c.isBone) bone = c;
          });
          if (bone) characters.push({ name: o.name, bone });
        }
      });
      const mixer = new THREE.AnimationMixer(root);
      mixer.clipAction(clip).play();
      const samples = [];
      const v = new THREE.Vector3();
      for (let t = 0; t <= clip.duration + 1e-9; t += dt) {
        mixer.setTime(Math.min(t, clip.duration));
        root.updateMatrixWorld(true);
        const roots = {};
        for (const c of characters) {
          c.bone.getWorldPosition(v);
          roots[c.name] = [v.x, v.y, v.z];
        }
        samples.push({ t, roots });
      }
      return { animation: name, duration: clip.duration, samples, error: null };
    },
    { base64: bytes.toString('base64'), name: animationName, dt: step },
  );
const out = {
  file: path.resolve(file),
  ...result,
};
console.log(JSON.stringify(out));
process.exit(out.error || out.console_errors.length || out.page_errors.length ? 1 : 0);
