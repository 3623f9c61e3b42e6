// Loaded into the test pages (three_load.mjs, three_motion.mjs) after three.js and its GLTFLoader:
// window.smdLoadGlb(base64) parses a .glb with three.js's own loader and resolves to
// { gltf, root } (root: the default scene) or { error }.
window.smdLoadGlb = async (base64) => {
  const binary = atob(base64);
  const data = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; ++i) data[i] = binary.charCodeAt(i);
  let gltf;
  try {
    gltf = await new Promise((resolve, reject) => new THREE.GLTFLoader().parse(data.buffer, '', resolve, reject));
  } catch (e) {
    return { error: String(e && e.message ? e.message : e) };
  }
  const root = gltf.scene || (gltf.scenes && gltf.scenes[0]);
  if (!root) return { error: 'no scene' };
  return { gltf, root };
};
