// grasp teach's page: the view's points and the hand in three.js, the hand placed with a
// TransformControls gizmo and the keyboard, every placement judged by the library's fit check
// (POST /api/fit), and the teaching steps sent to `grasp teach` (tools/grasp/cmd_teach.cpp),
// which keeps the session: this page holds no state the command does not, so a reload or a
// second tab shows the same session (it polls /api/state).
//
// Frames: the base frame (z up, metres). The hand is grasp's tool frame (z the approach, from
// the palm towards the object; y the closing axis; x = y × z; the origin at the palm face's
// centre); a pose is its 4×4 matrix, row-major, as the dataset stores it.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { TransformControls } from 'three/addons/controls/TransformControls.js';

const $ = (id) => document.getElementById(id);
const STEP = 0.005;                 // m per arrow key
const TURN = (5 * Math.PI) / 180;   // rad per rotation key

// GET without a body, POST with one (a JSON object).
async function api(path, body) {
  const init = body === undefined ? {} : { method: 'POST', headers: { 'Content-Type': 'application/json' },
                                           body: JSON.stringify(body) };
  const r = await fetch(path, init);
  const j = await r.json().catch(() => ({ error: `${path}: ${r.status} ${r.statusText}` }));
  if (!r.ok) throw new Error(j.error || r.statusText);
  return j;
}

// The scene.
const view = $('view');
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(1);
view.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xeeeeee);
const camera = new THREE.PerspectiveCamera(50, 1, 0.01, 20);
camera.up.set(0, 0, 1);
scene.add(new THREE.AmbientLight(0xffffff, 0.9));
const sun = new THREE.DirectionalLight(0xffffff, 1.2);
sun.position.set(1, -1, 2);
scene.add(sun);
const orbit = new OrbitControls(camera, renderer.domElement);
const gizmo = new TransformControls(camera, renderer.domElement);
gizmo.setSize(1);
scene.add(gizmo.getHelper());
gizmo.addEventListener('dragging-changed', (e) => { orbit.enabled = !e.value; });

let points = null;      // THREE.Points of the shown frame
let hand = null;        // the hand being placed (a Group in the tool frame)
let ghosts = [];        // the current view's recorded demonstrations
let handGeometry = null;
let state = null;
let fitSeq = 0, fitTimer = null, lastFit = null;

function resize() {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', resize);

// The hand's parts in the tool frame: the palm behind z = 0, the finger plates ahead, at
// ±(max_aperture/2 + thickness/2) along y; an approach line behind the palm.
function makeHand(g, material) {
  const group = new THREE.Group();
  const box = (sx, sy, sz, x, y, z) => {
    const m = new THREE.Mesh(new THREE.BoxGeometry(sx, sy, sz), material);
    m.position.set(x, y, z);
    group.add(m);
    return m;
  };
  box(g.palm_width, g.max_aperture + 2 * g.finger_thickness, g.palm_depth, 0, 0, -g.palm_depth / 2);
  const off = g.max_aperture / 2 + g.finger_thickness / 2;
  group.userData.fingers = [box(g.finger_width, g.finger_thickness, g.finger_length, 0, off, g.finger_length / 2),
                            box(g.finger_width, g.finger_thickness, g.finger_length, 0, -off, g.finger_length / 2)];
  const line = new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(0, 0, -0.15), new THREE.Vector3(0, 0, 0)]);
  group.add(new THREE.Line(line, new THREE.LineBasicMaterial({ color: 0xcc2200 })));
  return group;
}

// The hand's pose: row-major 16 numbers.
function poseOf(object) {
  object.updateMatrix();
  return new THREE.Matrix4().copy(object.matrix).transpose().toArray();
}
function setPose(object, rowMajor) {
  const m = new THREE.Matrix4().fromArray(rowMajor).transpose();
  m.decompose(object.position, object.quaternion, object.scale);
  object.updateMatrix();
}

function showPose() {
  const p = poseOf(hand);
  const rows = [0, 1, 2, 3].map((r) => p.slice(4 * r, 4 * r + 4).map((v) => v.toFixed(4).padStart(8)).join(' '));
  $('pose').textContent = rows.join('\n');
  $('pose').dataset.pose = JSON.stringify(p);
}

function changed() {
  showPose();
  clearTimeout(fitTimer);
  fitTimer = setTimeout(checkFit, 60);
}

async function checkFit() {
  const seq = ++fitSeq;
  const el = $('fit');
  try {
    const f = await api('/api/fit', { pose: poseOf(hand) });
    if (seq !== fitSeq) return;  // a later placement is being judged
    lastFit = f;
    let text, cls;
    const cm = (v) => (v * 100).toFixed(1) + ' cm';
    if (!f.object) {
      text = 'no object near the hand';
      cls = 'misses';
    } else if (f.fits) {
      text = `fits: ${cm(f.width)} of the object between the plates (opening ${cm(f.aperture)}); the palm meets it ${cm(f.advance)} ahead`;
      cls = 'fits';
    } else {
      const half = f.aperture / 2;
      text = !f.touches ? "does not fit: the palm's path meets no point of the object"
           : f.width > f.aperture ? `does not fit: ${cm(f.width)} between the plates, wider than the opening ${cm(f.aperture)}`
           : (f.y_min < -half || f.y_max > half) ? 'does not fit: a finger would land on the object (centre it between the plates)'
           : !f.facing ? 'does not fit: a plate meets the surface outside the friction cone'
           : 'does not fit';
      cls = 'misses';
    }
    el.textContent = text;
    el.className = cls;
    const colour = cls === 'fits' ? 0x22aa22 : 0xcc3322;
    for (const finger of hand.userData.fingers) finger.material.color.setHex(colour);
    el.dataset.seq = String(seq);
  } catch (e) {
    if (seq === fitSeq) { el.textContent = e.message; el.className = 'misses'; }
  }
}

async function loadPoints() {
  const r = await fetch('/api/points');
  const data = new Float32Array(await r.arrayBuffer());
  const n = data.length / 6;
  const xyz = new Float32Array(3 * n), rgb = new Float32Array(3 * n);
  for (let i = 0; i < n; ++i) {
    xyz.set(data.subarray(6 * i, 6 * i + 3), 3 * i);
    rgb.set(data.subarray(6 * i + 3, 6 * i + 6), 3 * i);
  }
  if (points) { scene.remove(points); points.geometry.dispose(); }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(xyz, 3));
  geometry.setAttribute('color', new THREE.BufferAttribute(rgb, 3));
  points = new THREE.Points(geometry, new THREE.PointsMaterial({ size: 0.003, vertexColors: true }));
  scene.add(points);
  // The object: what stands above the table (z > 1.5 cm), its middle and its top.
  let sx = 0, sy = 0, count = 0, top = 0;
  for (let i = 0; i < n; ++i) {
    const z = xyz[3 * i + 2];
    if (z > 0.015 && z < 0.6) { sx += xyz[3 * i]; sy += xyz[3 * i + 1]; ++count; top = Math.max(top, z); }
  }
  return count ? { x: sx / count, y: sy / count, top } : { x: 0.6, y: 0, top: 0.1 };
}

function place(object) {
  // Straight down over the object, the palm 4 cm above its top (the plates' middle near it, so
  // that the fit check finds the object), closing along y.
  setPose(hand, [-1, 0, 0, object.x, 0, 1, 0, object.y, 0, 0, -1, object.top + 0.04, 0, 0, 0, 1]);
  orbit.target.set(object.x, object.y, object.top / 2);
  camera.position.set(object.x - 0.45, object.y - 0.35, object.top + 0.35);
  orbit.update();
}

function drawGhosts() {
  for (const g of ghosts) scene.remove(g);
  ghosts = [];
  if (!state || !state.captured) return;
  for (const pose of state.current_poses) {
    const g = makeHand(handGeometry, new THREE.MeshStandardMaterial({ color: 0x3355aa, transparent: true, opacity: 0.25 }));
    g.matrixAutoUpdate = false;
    setPose(g, pose);
    scene.add(g);
    ghosts.push(g);
  }
}

function showState(s) {
  const frameChanged = !state || s.frame_revision !== state.frame_revision;
  state = s;
  $('dataset').textContent = `${s.dataset}: ${s.views.length} views, ${s.demonstrations} demonstrations` +
                             (s.table_frame ? ' (base frame: the table)' : '');
  const rows = s.views.map((v, i) => `<tr><td>${i}</td><td>${v.class}</td><td>${v.alpha_deg.toFixed(1)}</td>` +
                                     `<td>${v.demonstrations}</td></tr>`);
  document.querySelector('#views tbody').innerHTML = rows.join('');
  $('captured').textContent = s.captured ? `captured as view ${s.current_view}: record its grasps`
                                         : 'not captured yet: name the object and capture it';
  if (s.views.length && !$('class').value) {  // the last view's class and α, to go on from
    const last = s.views[s.views.length - 1];
    $('class').value = last.class;
    $('alpha').value = String(Math.round(last.alpha_deg * 10) / 10);
  }
  $('record').disabled = !s.captured;
  $('capture').disabled = s.captured;
  drawGhosts();
  return frameChanged;
}

async function refresh() {
  try {
    const s = await api('/api/state');
    if (state && s.revision === state.revision) return;
    if (showState(s)) place(await loadPoints());
  } catch (e) {
    $('message').textContent = e.message;
  }
}

async function step(path, body, done) {
  $('message').textContent = '';
  $('message').className = '';
  try {
    const r = await api(path, body);
    const s = r.state || r;
    if (s.revision !== undefined && showState(s)) place(await loadPoints());
    if (done) $('message').textContent = done(r);
    changed();
  } catch (e) {
    $('message').textContent = e.message;
    $('message').className = 'error';
  }
}

const record = () => step('/api/record', { pose: poseOf(hand) },
                          (s) => `recorded demonstration ${s.demonstrations} (fit check: ${lastFit && lastFit.fits ? 'fits' : 'does not fit'})`);
$('record').addEventListener('click', record);
$('undo').addEventListener('click', () => step('/api/undo', {}, (r) => `undid: ${r.undid}`));
$('capture').addEventListener('click', () =>
  step('/api/capture', { class: $('class').value.trim(), alpha_deg: Number($('alpha').value) },
       (s) => `captured view ${s.current_view}`));
$('next').addEventListener('click', () => step('/api/next', {}, () => 'the next view'));
$('save').addEventListener('click', () => step('/api/save', {},
                                                 (r) => `on disk: ${r.views} views, ${r.demonstrations} demonstrations`));

window.addEventListener('keydown', (e) => {
  if (e.target instanceof HTMLInputElement) return;
  const moves = { ArrowUp: [1, 0, 0], ArrowDown: [-1, 0, 0], ArrowLeft: [0, 1, 0], ArrowRight: [0, -1, 0],
                  PageUp: [0, 0, 1], PageDown: [0, 0, -1] };
  const turns = { '[': [0, 0, 1], ']': [0, 0, -1], ',': [0, 1, 0], '.': [0, -1, 0], ';': [1, 0, 0], "'": [-1, 0, 0] };
  if (moves[e.key]) {
    hand.position.add(new THREE.Vector3(...moves[e.key]).multiplyScalar(STEP));
  } else if (turns[e.key]) {
    const [x, y, z] = turns[e.key];
    hand.rotateOnAxis(new THREE.Vector3(Math.abs(x), Math.abs(y), Math.abs(z)), (x + y + z) * TURN);
  } else if (e.key === 'w' || e.key === 'W') {
    gizmo.setMode('translate');
    return;
  } else if (e.key === 'e' || e.key === 'E') {
    gizmo.setMode('rotate');
    return;
  } else if (e.key === 'Enter') {
    e.preventDefault();
    if (state && state.captured) record();
    return;
  } else {
    return;
  }
  e.preventDefault();
  changed();
});
gizmo.addEventListener('objectChange', changed);

// For scripts driving the page (tests/web): where on the screen the gizmo's handle for `axis`
// ('X', 'Y', 'Z': translate mode's arrows) is, in CSS pixels.
function handleOnScreen(axis) {
  const dir = { X: [1, 0, 0], Y: [0, 1, 0], Z: [0, 0, 1] }[axis];
  const factor = hand.position.distanceTo(camera.position) *
                 Math.min((1.9 * Math.tan((Math.PI * camera.fov) / 360)) / camera.zoom, 7);
  const p = hand.position.clone().add(new THREE.Vector3(...dir).multiplyScalar((0.3 * factor * gizmo.size) / 4));
  p.project(camera);
  const r = renderer.domElement.getBoundingClientRect();
  return { x: r.left + ((p.x + 1) / 2) * r.width, y: r.top + ((1 - p.y) / 2) * r.height };
}

async function start() {
  resize();
  const s = await api('/api/state');
  handGeometry = s.hand;
  hand = makeHand(handGeometry, new THREE.MeshStandardMaterial({ color: 0x999999, transparent: true, opacity: 0.7 }));
  hand.userData.fingers.forEach((f) => { f.material = f.material.clone(); });
  scene.add(hand);
  gizmo.attach(hand);
  showState(s);
  place(await loadPoints());
  changed();
  setInterval(refresh, 1000);
  renderer.setAnimationLoop(() => renderer.render(scene, camera));
  window.teach = { ready: true, pose: () => poseOf(hand), handleOnScreen, state: () => state, fit: () => lastFit };
}
start().catch((e) => { $('message').textContent = e.message; });
