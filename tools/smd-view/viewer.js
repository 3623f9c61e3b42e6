// The smd-view page: plays the embedded .glb with three.js (global THREE: the UMD build and the
// non-module GLTFLoader / OrbitControls inlined before this script), draws the doodle of the take
// coloured by action, the characters' ground-projected trajectories, and a timeline of the action
// segments with a playhead. Everything it needs is in the page: no request leaves it.
//
// Data (the #smd-data JSON, written by smd-view): { title, animation, animation_index, segments, take,
// actions }.
// The page clock loops over the longest of the played animation, the take and the action list; the
// animation loops on its own inside it. When the glb is loaded and a frame drawn, it sets
// window.smdViewReady = true and window.smdView = { stats } (what tests/js/view_check.mjs reads);
// a failure sets window.smdViewError and logs it with console.error.
(function () {
  'use strict';

  const data = JSON.parse(document.getElementById('smd-data').textContent);
  const background = 0x1d2127;
  const neutralColour = '#9aa4b1';
  window.smdViewReady = false;

  function fail(message) {
    window.smdViewError = String(message);
    console.error('smd-view: ' + message);
    const status = document.getElementById('status');
    status.textContent = String(message);
    status.className = 'error';
  }

  // One colour per action of the page, distinct for every action it shows: the k-th action met
  // takes hue k × the golden ratio (a new hue always lands in the widest gap left), lightness
  // cycling over three steps. (Hashing names to hues gave two actions of one scene the same
  // colour.) The timeline's rows are read first, so the colours follow their order.
  const colourCache = new Map();
  function actionColour(name) {
    if (!name) return neutralColour;
    let colour = colourCache.get(name);
    if (colour) return colour;
    const k = colourCache.size;
    const hue = ((k * 0.618033988749895 + 0.08) % 1) * 360;
    const lightness = 52 + (k % 3) * 8;
    colour = 'hsl(' + hue.toFixed(1) + ', 70%, ' + lightness + '%)';
    colourCache.set(name, colour);
    return colour;
  }
  function threeColour(css) {
    return new THREE.Color().setStyle(css).convertSRGBToLinear();
  }

  function decodeBase64(text) {
    const binary = atob(text.replace(/\s+/g, ''));
    const bytes = new Uint8Array(binary.length);
    for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
    return bytes.buffer;
  }

  // --- renderer, scene, camera ------------------------------------------------------------------
  const container = document.getElementById('view');
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    fail('WebGL is not available: ' + (e && e.message ? e.message : e));
    return;
  }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.outputEncoding = THREE.sRGBEncoding;
  container.appendChild(renderer.domElement);

  const scene = new THREE.Scene();
  scene.background = new THREE.Color(background);
  const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 1000);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.enableDamping = true;

  scene.add(new THREE.HemisphereLight(0xdfe8ff, 0x404040, 0.9));
  const sun = new THREE.DirectionalLight(0xffffff, 0.9);
  sun.position.set(3, 6, 4);
  scene.add(sun);

  // --- timeline rows: the played animation's segments, then each track of the action list -------
  // A scene's segments name their character: one row each, then one row per interaction played
  // (its span, with a tick at each contact).
  const rows = [];
  if (data.segments && data.segments.length) {
    const characters = [...new Set(data.segments.map((s) => s.character).filter((c) => c))];
    if (characters.length === 0) rows.push({ label: 'animation ' + data.animation, segments: data.segments });
    for (const c of characters)
      rows.push({ label: c, segments: data.segments.filter((s) => s.character === c) });
  }
  for (const i of data.interactions || [])
    rows.push({ label: i.interaction + ' (' + i.tracks.join(', ') + ')', interaction: true,
                contacts: (i.contacts || []).map((c) => c.t),
                segments: [{ action: i.interaction + (i.method === 'contacts' ? ' \u00b7 contacts' : ''), t0: i.t0, t1: i.t1 }] });
  if (data.actions) {
    for (const track of data.actions.tracks) rows.push({ label: 'track ' + track.id, segments: track.segments });
  }
  // Segments that name no character but overlap in time (several characters' animations without
  // their names) are split into rows, each segment on the first row it does not overlap.
  for (let r = 0; r < rows.length; ++r) {
    const row = rows[r];
    if (row.interaction || !row.label.startsWith('animation ')) continue;
    const lanes = [];
    for (const s of [...row.segments].sort((a, b) => a.t0 - b.t0)) {
      let lane = lanes.find((l) => l[l.length - 1].t1 <= s.t0 + 1e-6);
      if (!lane) lanes.push(lane = []);
      lane.push(s);
    }
    if (lanes.length > 1)
      rows.splice(r, 1, ...lanes.map((l, i) => ({ label: row.label + ' ' + (i + 1), segments: l })));
  }
  for (const row of rows) for (const s of row.segments) if (!row.interaction) actionColour(s.action);

  const title = document.getElementById('title');
  title.textContent = data.title;

  // --- the doodle: each track's positions, coloured by the action list's segments ----------------
  const sceneBox = new THREE.Box3();
  // A line through `positions` coloured per vertex, added to the scene and to its bounding box.
  function addColouredLine(positions, colours, name) {
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    geometry.setAttribute('color', new THREE.BufferAttribute(colours, 3));
    geometry.computeBoundingBox();
    sceneBox.union(geometry.boundingBox);
    const line = new THREE.Line(geometry, new THREE.LineBasicMaterial({ vertexColors: true }));
    line.name = name;
    scene.add(line);
    return line;
  }
  const markers = [];
  const segmentsByTrack = new Map();
  if (data.actions) for (const track of data.actions.tracks) segmentsByTrack.set(track.id, track.segments);
  let doodleTracks = 0;
  if (data.take) {
    for (const track of data.take.tracks) {
      const n = track.t.length;
      if (n === 0) continue;
      const positions = new Float32Array(track.p);
      const colours = new Float32Array(3 * n);
      const base = threeColour(neutralColour);
      for (let i = 0; i < n; ++i) base.toArray(colours, 3 * i);
      for (const segment of segmentsByTrack.get(track.id) || []) {
        const c = threeColour(actionColour(segment.action));
        for (let i = segment.first; i <= Math.min(segment.last, n - 1); ++i) c.toArray(colours, 3 * i);
      }
      addColouredLine(positions, colours, 'doodle ' + track.id);
      const marker = new THREE.Mesh(new THREE.SphereGeometry(0.04, 16, 8),
                                    new THREE.MeshBasicMaterial({ color: 0xffffff }));
      marker.name = 'now ' + track.id;
      scene.add(marker);
      markers.push({ track, marker });
      ++doodleTracks;
    }
  }

  function trackPosition(track, t, out) {
    const times = track.t;
    const n = times.length;
    if (t <= times[0]) return out.fromArray(track.p, 0);
    if (t >= times[n - 1]) return out.fromArray(track.p, 3 * (n - 1));
    let lo = 0, hi = n - 1;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (times[mid] <= t) lo = mid; else hi = mid;
    }
    const f = (t - times[lo]) / (times[hi] - times[lo] || 1);
    const p = track.p;
    return out.set(p[3 * lo] + f * (p[3 * hi] - p[3 * lo]), p[3 * lo + 1] + f * (p[3 * hi + 1] - p[3 * lo + 1]),
                   p[3 * lo + 2] + f * (p[3 * hi + 2] - p[3 * lo + 2]));
  }

  function segmentAt(segments, t) {
    for (const s of segments) if (t >= s.t0 && t <= s.t1) return s;
    return null;
  }

  // --- the page clock ----------------------------------------------------------------------------
  let mixer = null;
  let clip = null;
  let duration = 0;
  let clock = 0;
  let paused = false;
  function extendDuration() {
    if (clip) duration = Math.max(duration, clip.duration);
    if (data.take) for (const track of data.take.tracks) if (track.t.length) duration = Math.max(duration, track.t[track.t.length - 1]);
    for (const row of rows) for (const s of row.segments) duration = Math.max(duration, s.t1);
  }

  // --- the timeline --------------------------------------------------------------------------------
  const timeline = document.getElementById('timeline');
  const rowHeight = 20;
  const labelWidth = 150;
  function drawTimeline() {
    const ratio = window.devicePixelRatio || 1;
    const width = timeline.clientWidth;
    const height = Math.max(1, rows.length) * rowHeight + 22;
    if (timeline.width !== Math.round(width * ratio) || timeline.height !== Math.round(height * ratio)) {
      timeline.width = Math.round(width * ratio);
      timeline.height = Math.round(height * ratio);
      timeline.style.height = height + 'px';
      container.style.bottom = height + 'px';  // the 3D view ends where the timeline starts
      resize();
    }
    const g = timeline.getContext('2d');
    g.setTransform(ratio, 0, 0, ratio, 0, 0);
    g.clearRect(0, 0, width, height);
    const x0 = labelWidth, x1 = width - 12, span = Math.max(duration, 1e-6);
    const x = (t) => x0 + (x1 - x0) * (t / span);
    g.font = '12px system-ui, sans-serif';
    g.textBaseline = 'middle';
    if (rows.length === 0) {
      g.fillStyle = '#8b949e';
      g.fillText('no action segments (none in the animation\u2019s extras, no --actions)', x0, rowHeight / 2 + 4);
    }
    rows.forEach((row, r) => {
      const y = 4 + r * rowHeight;
      g.fillStyle = '#c9d1d9';
      g.fillText(row.label, 8, y + rowHeight / 2 - 1, labelWidth - 14);
      for (const s of row.segments) {
        const a = x(s.t0), b = Math.max(x(s.t1), a + 1);
        g.fillStyle = row.interaction ? '#f2a7c3' : actionColour(s.action);
        g.fillRect(a, y + 1, b - a, rowHeight - 4);
        if (b - a > 40) {
          g.fillStyle = '#111';
          g.fillText(s.action, a + 3, y + rowHeight / 2 - 1, b - a - 6);
        }
      }
    });
    rows.forEach((row, r) => { // contact ticks
      g.fillStyle = '#ffffff';
      for (const t of row.contacts || []) g.fillRect(x(t) - 1, 4 + r * rowHeight, 3, rowHeight - 2);
    });
    const axis = 4 + Math.max(1, rows.length) * rowHeight + 8;
    g.fillStyle = '#8b949e';
    const step = span > 60 ? 10 : span > 20 ? 5 : span > 5 ? 1 : 0.5;
    for (let t = 0; t <= span + 1e-9; t += step) {
      g.fillRect(x(t), axis - 8, 1, 5);
      g.fillText(t.toFixed(step < 1 ? 1 : 0) + ' s', x(t) + 3, axis + 2);
    }
    g.fillStyle = '#ffffff';
    g.fillRect(x(clock) - 1, 0, 2, height);
  }
  timeline.addEventListener('click', (event) => {
    const rect = timeline.getBoundingClientRect();
    const f = (event.clientX - rect.left - labelWidth) / (rect.width - 12 - labelWidth);
    if (f >= 0 && f <= 1) clock = f * duration;
  });
  window.addEventListener('keydown', (event) => {
    if (event.code === 'Space') { paused = !paused; event.preventDefault(); }
  });

  function updateNow() {
    const lines = ['t = ' + clock.toFixed(2) + ' / ' + duration.toFixed(2) + ' s' + (paused ? '  (paused)' : '')];
    for (const row of rows) {
      const s = segmentAt(row.segments, clock);
      lines.push(row.label + ': ' + (s ? s.action : '\u2013'));
    }
    document.getElementById('now').textContent = lines.join('\n');
  }

  function resize() {
    const width = container.clientWidth, height = container.clientHeight;
    renderer.setSize(width, height);
    camera.aspect = width / Math.max(1, height);
    camera.updateProjectionMatrix();
  }
  window.addEventListener('resize', resize);
  resize();

  // --- the characters' ground-projected trajectories ---------------------------------------------
  // A character is a node with extras {"smd":"character"} (how smd writes them), or else the whole
  // scene; its trajectory follows the hips (a joint named hips or pelvis, else its topmost joint).
  function characterRoots(root) {
    const found = [];
    root.traverse((o) => { if (o.userData && o.userData.smd === 'character') found.push(o); });
    return found.length ? found : [root];
  }
  function hipsOf(character, skinned) {
    const bones = [];
    for (const mesh of skinned) for (const bone of mesh.skeleton.bones) {
      let inside = false;
      for (let o = bone; o; o = o.parent) if (o === character) { inside = true; break; }
      if (inside) bones.push(bone);
    }
    if (bones.length === 0) return null;
    const named = bones.find((b) => /(^|[^a-z])(hips|pelvis)$/i.test(b.name)) || bones.find((b) => /hips|pelvis/i.test(b.name));
    if (named) return named;
    return bones.find((b) => !(b.parent && b.parent.isBone)) || bones[0];
  }
  function trajectories(root, skinned) {
    let count = 0;
    if (!mixer || !clip || clip.duration <= 0) return count;
    const samples = Math.min(3000, Math.max(2, Math.ceil(clip.duration * 30) + 1));
    for (const character of characterRoots(root)) {
      const hips = hipsOf(character, skinned);
      if (!hips) continue;
      const own = (data.segments || []).filter((s) => !s.character || s.character === character.name);
      const positions = new Float32Array(3 * samples);
      const colours = new Float32Array(3 * samples);
      const v = new THREE.Vector3();
      for (let i = 0; i < samples; ++i) {
        const t = Math.min(clip.duration * i / (samples - 1), clip.duration - 1e-4);
        mixer.setTime(t);
        root.updateMatrixWorld(true);
        hips.getWorldPosition(v);
        positions.set([v.x, 0.004, v.z], 3 * i);
        const s = segmentAt(own, t);
        threeColour(s ? actionColour(s.action) : '#f0f0f0').toArray(colours, 3 * i);
      }
      addColouredLine(positions, colours, 'trajectory ' + (character.name || 'character'));
      ++count;
    }
    mixer.setTime(0);
    return count;
  }

  function frame(root) {
    const box = sceneBox.clone();
    if (box.isEmpty()) box.set(new THREE.Vector3(-1, 0, -1), new THREE.Vector3(1, 2, 1));
    const size = box.getSize(new THREE.Vector3());
    const centre = box.getCenter(new THREE.Vector3());
    const radius = Math.max(0.5, 0.5 * size.length());
    const distance = radius / Math.sin(THREE.MathUtils.degToRad(camera.fov / 2));
    camera.position.set(centre.x + 0.55 * distance, centre.y + 0.45 * distance, centre.z + 0.7 * distance);
    camera.near = Math.max(0.01, distance / 200);
    camera.far = distance * 20;
    camera.updateProjectionMatrix();
    controls.target.copy(centre);
    controls.update();
    const extent = Math.max(4, Math.ceil(Math.max(size.x, size.z) + 2));
    const cells = extent % 2 ? extent + 1 : extent;
    const grid = new THREE.GridHelper(cells, cells, 0x6e7681, 0x3b424c);
    grid.position.set(Math.round(centre.x), 0, Math.round(centre.z));
    scene.add(grid);
  }

  // --- load ----------------------------------------------------------------------------------------
  const stats = { skinned_meshes: 0, meshes: 0, lines: 0, animation: null, duration: 0,
                  doodle_tracks: doodleTracks, trajectories: 0, timeline_rows: rows.length,
                  segments: rows.reduce((n, r) => n + r.segments.length, 0),
                  colours: Object.fromEntries(colourCache) };
  let loaded = false;
  const glbText = document.getElementById('smd-glb').textContent;
  const loader = new THREE.GLTFLoader();
  try {
    loader.parse(decodeBase64(glbText), '', (gltf) => {
      try {
        const root = gltf.scene || (gltf.scenes && gltf.scenes[0]);
        if (!root) throw new Error('the glb has no scene');
        scene.add(root);
        const skinned = [];
        root.traverse((o) => {
          if (o.isSkinnedMesh) skinned.push(o);
          if (o.isMesh) ++stats.meshes;
          if (o.isLine) ++stats.lines;
          if (o.isMesh) o.frustumCulled = false;  // skinned bounds are the bind pose's
        });
        stats.skinned_meshes = skinned.length;
        root.updateMatrixWorld(true);
        sceneBox.union(new THREE.Box3().setFromObject(root));
        clip = data.animation_index >= 0 ? gltf.animations[data.animation_index] || null : null;
        if (clip) {
          mixer = new THREE.AnimationMixer(root);
          mixer.clipAction(clip).play();
          stats.animation = clip.name;
          stats.duration = clip.duration;
        }
        stats.trajectories = trajectories(root, skinned);
        extendDuration();
        frame(root);
        document.getElementById('status').textContent =
          (clip ? 'playing \u201c' + clip.name + '\u201d (' + clip.duration.toFixed(2) + ' s)' : 'no animation') +
          ' \u00b7 ' + skinned.length + ' skinned mesh' + (skinned.length === 1 ? '' : 'es') +
          (doodleTracks ? ' \u00b7 doodle: ' + doodleTracks + ' track' + (doodleTracks === 1 ? '' : 's') : '');
        loaded = true;
      } catch (e) {
        fail('cannot show the glb: ' + (e && e.message ? e.message : e));
      }
    }, (error) => fail('cannot load the glb: ' + (error && error.message ? error.message : error)));
  } catch (e) {
    fail('cannot load the glb: ' + (e && e.message ? e.message : e));
  }

  // --- the loop ----------------------------------------------------------------------------------
  const timer = new THREE.Clock();
  const p = new THREE.Vector3();
  function animate() {
    requestAnimationFrame(animate);
    const dt = Math.min(timer.getDelta(), 0.1);
    if (!paused && duration > 0) clock = (clock + dt) % duration;
    if (mixer && clip && clip.duration > 0) mixer.setTime(clock % clip.duration);
    for (const { track, marker } of markers) {
      marker.position.copy(trackPosition(track, clock, p));
      const segments = segmentsByTrack.get(track.id);
      const s = segments ? segmentAt(segments, clock) : null;
      marker.material.color.copy(threeColour(s ? actionColour(s.action) : '#ffffff'));
    }
    controls.update();
    renderer.render(scene, camera);
    drawTimeline();
    updateNow();
    if (loaded && !window.smdViewReady) {
      // seek(t): pause at t seconds (tests/js/view_check.mjs --at).
      window.smdView = { stats, seek: (t) => { clock = Math.max(0, Math.min(Number(t) || 0, duration)); paused = true; } };
      window.smdViewReady = true;
    }
  }
  animate();
})();
