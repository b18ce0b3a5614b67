// The wbik trajectory viewer: the robot from the file's URDF, moved sample by sample, with the
// recorded task frames, box and cone intervals (and the command inside them), a joint-limit panel
// and the cost over time. The scene uses the robot's own axes: z up.

import * as THREE from 'three';
import {OrbitControls} from 'three/addons/controls/OrbitControls.js';
import URDFLoader from 'urdf-loader';

import {CostPlot} from './cost_plot.js';
import {checkTrajectoryFile, limitState, sampleIndexAt} from './trajectory.js';

const NEAR_LIMIT = 0.05;  // fraction of a joint's range at either end that is shown red
const CONE_HEIGHT = 0.15;  // length of the drawn cone and axes [m]
const COMMAND_COLOUR = 0xe03131;
const ACTUAL_COLOUR = 0x1971c2;

const $ = (id) => document.getElementById(id);

// ---------------------------------------------------------------------------- scene and view

const container = $('scene');
const renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
renderer.setPixelRatio(window.devicePixelRatio);
container.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xf4f5f7);
const camera = new THREE.PerspectiveCamera(35, 1, 0.05, 50);
camera.up.set(0, 0, 1);
camera.position.set(2.4, -1.7, 1.7);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.set(0.15, 0, 0.8);
controls.update();
controls.addEventListener('change', () => render());

scene.add(new THREE.HemisphereLight(0xffffff, 0x8d8d8d, 2.0));
const sun = new THREE.DirectionalLight(0xffffff, 2.0);
sun.position.set(2, -1.5, 4);
scene.add(sun);
const grid = new THREE.GridHelper(4, 20, 0xbbbbbb, 0xdddddd);
grid.rotation.x = Math.PI / 2;  // the grid's plane is x-z; the floor is x-y
scene.add(grid);

function resize() {
  const w = container.clientWidth;
  const h = container.clientHeight;
  renderer.setSize(w, h);
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
  render();
}
window.addEventListener('resize', resize);

function render() {
  renderer.render(scene, camera);
}

// ------------------------------------------------------------------------------------ overlays

function translucent(colour, opacity) {
  return new THREE.MeshBasicMaterial({
    color: colour, transparent: true, opacity, depthWrite: false, side: THREE.DoubleSide});
}

function point(colour, radius) {
  return new THREE.Mesh(new THREE.SphereGeometry(radius, 16, 12),
                        new THREE.MeshBasicMaterial({color: colour}));
}

function vector3(a) {
  return new THREE.Vector3(a[0], a[1], a[2]);
}

const finite = (a) => Array.isArray(a) && a.every((v) => typeof v === 'number');

/// A box interval: translucent faces, edges, the command point and the actual point.
class BoxOverlay {
  constructor() {
    this.group = new THREE.Group();
    const unit = new THREE.BoxGeometry(1, 1, 1);
    this.box = new THREE.Group();
    this.box.add(new THREE.Mesh(unit, translucent(0xf59f00, 0.22)));
    this.box.add(new THREE.LineSegments(new THREE.EdgesGeometry(unit),
                                        new THREE.LineBasicMaterial({color: 0xe8590c})));
    this.command = point(COMMAND_COLOUR, 0.007);
    this.actual = point(ACTUAL_COLOUR, 0.005);
    this.group.add(this.box, this.command, this.actual);
  }

  update(shape) {
    this.group.visible = !!shape && finite(shape.centre);
    if (!this.group.visible) return;
    this.box.position.copy(vector3(shape.centre));
    if (finite(shape.orientation)) this.box.quaternion.fromArray(shape.orientation);
    // An unbounded axis (null) is drawn 1 m long; a zero extent (exact tracking) as a thin slab.
    const size = shape.half_sizes.map((h) => (typeof h === 'number' ? Math.max(2 * h, 0.002) : 1));
    this.box.scale.set(size[0], size[1], size[2]);
    this.command.visible = finite(shape.command);
    if (this.command.visible) this.command.position.copy(vector3(shape.command));
    this.actual.visible = finite(shape.actual);
    if (this.actual.visible) this.actual.position.copy(vector3(shape.actual));
  }
}

/// A cone interval: the cone around the reference axis, and arrows for the command and the
/// actual axis. A half-angle of 85 deg or more is drawn as a spherical cap.
class ConeOverlay {
  constructor() {
    this.group = new THREE.Group();
    this.cone = new THREE.Group();  // apex at the origin, opening along +y
    this.material = translucent(0x37b24d, 0.25);
    this.rimMaterial = new THREE.LineBasicMaterial({color: 0x2b8a3e});
    this.halfAngle = null;
    this.command = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(),
                                         CONE_HEIGHT * 1.15, COMMAND_COLOUR, 0.025, 0.012);
    this.actual = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(),
                                        CONE_HEIGHT, ACTUAL_COLOUR, 0.02, 0.01);
    this.group.add(this.cone, this.command, this.actual);
  }

  shape(halfAngle) {
    if (halfAngle === this.halfAngle) return;
    this.halfAngle = halfAngle;
    for (const child of [...this.cone.children]) {
      this.cone.remove(child);
      child.geometry.dispose();
    }
    const angle = Math.min(Math.max(halfAngle, 1e-3), Math.PI);
    let surface;
    let rimRadius;
    let rimHeight;
    if (angle < (85 * Math.PI) / 180) {
      const radius = CONE_HEIGHT * Math.tan(angle);
      surface = new THREE.ConeGeometry(radius, CONE_HEIGHT, 48, 1, true);
      surface.rotateX(Math.PI);  // apex down ...
      surface.translate(0, CONE_HEIGHT / 2, 0);  // ... at the origin
      rimRadius = radius;
      rimHeight = CONE_HEIGHT;
    } else {
      surface = new THREE.SphereGeometry(CONE_HEIGHT, 48, 24, 0, 2 * Math.PI, 0, angle);
      rimRadius = CONE_HEIGHT * Math.sin(angle);
      rimHeight = CONE_HEIGHT * Math.cos(angle);
    }
    const rim = [];
    for (let k = 0; k <= 64; ++k) {
      const a = (2 * Math.PI * k) / 64;
      rim.push(new THREE.Vector3(rimRadius * Math.cos(a), rimHeight, rimRadius * Math.sin(a)));
    }
    this.cone.add(new THREE.Mesh(surface, this.material));
    this.cone.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(rim), this.rimMaterial));
  }

  update(shape) {
    this.group.visible = !!shape && finite(shape.apex) && finite(shape.axis);
    if (!this.group.visible) return;
    this.shape(shape.half_angle);
    const apex = vector3(shape.apex);
    this.cone.position.copy(apex);
    this.cone.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0),
                                            vector3(shape.axis).normalize());
    for (const [arrow, axis] of [[this.command, shape.command], [this.actual, shape.actual]]) {
      arrow.visible = finite(axis);
      if (!arrow.visible) continue;
      arrow.position.copy(apex);
      arrow.setDirection(vector3(axis).normalize());
    }
  }
}

/// The recorded world pose of a task frame, drawn as a small triad.
class FrameOverlay {
  constructor() {
    this.group = new THREE.AxesHelper(0.06);
  }

  update(pose) {
    this.group.visible = !!pose && finite(pose.position) && finite(pose.orientation);
    if (!this.group.visible) return;
    this.group.position.copy(vector3(pose.position));
    this.group.quaternion.fromArray(pose.orientation);
  }
}

// ------------------------------------------------------------------------------------- state

const state = {
  file: null,
  robot: null,
  current: 0,
  time: 0,
  playing: false,
  speed: 1,
  overlays: {boxes: new Map(), cones: new Map(), frames: new Map()},
  overlayRoot: new THREE.Group(),
  limitRows: [],
};
scene.add(state.overlayRoot);
const plot = new CostPlot($('cost-plot'), (t) => seek(t));

function showMessage(text) {
  const m = $('message');
  m.textContent = text;
  m.hidden = !text;
}

function trajectory() {
  return state.file.trajectories[state.current];
}

function duration() {
  const samples = trajectory().samples;
  return {start: samples[0].t, end: samples[samples.length - 1].t};
}

// ------------------------------------------------------------------------------------ loading

async function loadRobot(file, baseUrl) {
  const loader = new URDFLoader();
  // The primitives of <visual> need no loading; meshes are looked up relative to the URDF.
  if (typeof file.model.urdf === 'string') return loader.parse(file.model.urdf, baseUrl || '');
  if (!baseUrl) throw new Error('the file names its URDF by path ("urdf_path"); open it by URL');
  const url = new URL(file.model.urdf_path, baseUrl).href;
  const response = await fetch(url);
  if (!response.ok) throw new Error(`cannot load the URDF ${url}: ${response.status}`);
  return loader.parse(await response.text(), THREE.LoaderUtils.extractUrlBase(url));
}

function buildOverlays() {
  state.overlayRoot.clear();
  for (const map of Object.values(state.overlays)) map.clear();
  const names = {boxes: new Set(), cones: new Set(), frames: new Set()};
  for (const t of state.file.trajectories) for (const key of Object.keys(names)) t[key].forEach((n) => names[key].add(n));
  const kinds = {boxes: BoxOverlay, cones: ConeOverlay, frames: FrameOverlay};
  for (const [key, set] of Object.entries(names))
    for (const name of set) {
      const overlay = new kinds[key]();
      state.overlays[key].set(name, overlay);
      state.overlayRoot.add(overlay.group);
    }
}

function buildLimitPanel() {
  const panel = $('limits');
  panel.replaceChildren();
  state.limitRows = state.file.coordinates.names.map((name, i) => {
    const row = document.createElement('div');
    row.className = 'limit';
    row.dataset.coordinate = name;
    const label = document.createElement('span');
    label.className = 'name';
    label.textContent = name;
    const bar = document.createElement('span');
    bar.className = 'bar';
    const mark = document.createElement('span');
    mark.className = 'mark';
    bar.appendChild(mark);
    const value = document.createElement('span');
    value.className = 'value';
    row.append(label, bar, value);
    panel.appendChild(row);
    return {row, mark, value, lower: state.file.coordinates.lower[i],
            upper: state.file.coordinates.upper[i]};
  });
}

async function open(file, baseUrl) {
  checkTrajectoryFile(file);
  const robot = await loadRobot(file, baseUrl);
  if (state.robot) scene.remove(state.robot);
  state.file = file;
  state.robot = robot;
  scene.add(robot);
  const select = $('case');
  select.replaceChildren(...file.trajectories.map((t, i) => new Option(t.name || `#${i + 1}`, `${i}`)));
  state.current = 0;
  buildOverlays();
  buildLimitPanel();
  plot.setTrajectories(file.trajectories);
  $('title').textContent = `${file.model.name || 'robot'}: ${file.trajectories.length} trajectories`;
  $('drop-hint').hidden = true;
  showMessage('');
  selectCase(0);
}

async function openUrl(url) {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`cannot load ${url}: ${response.status} ${response.statusText}`);
  await open(await response.json(), response.url);
}

async function openLocalFile(blob) {
  await open(JSON.parse(await blob.text()), null);
}

// ------------------------------------------------------------------------------------ showing

function selectCase(index) {
  state.current = index;
  $('case').value = `${index}`;
  const {start, end} = duration();
  const slider = $('time');
  slider.min = `${start}`;
  slider.max = `${end}`;
  $('description').textContent = trajectory().description || '';
  seek(Math.min(Math.max(state.time, start), end));
}

function seek(t) {
  state.time = t;
  $('time').value = `${t}`;
  update();
}

function update() {
  if (!state.file) return;
  const tr = trajectory();
  const sample = tr.samples[sampleIndexAt(tr.samples, state.time)];
  const names = state.file.coordinates.names;
  names.forEach((name, i) => {
    if (state.robot.joints[name] && typeof sample.q[i] === 'number')
      state.robot.setJointValue(name, sample.q[i]);
  });
  const show = {boxes: $('show-box').checked, cones: $('show-cone').checked,
                frames: $('show-frames').checked};
  const recorded = {boxes: sample.boxes || {}, cones: sample.cones || {}, frames: sample.frames || {}};
  for (const [key, map] of Object.entries(state.overlays))
    for (const [name, overlay] of map) {
      overlay.update(tr[key].includes(name) ? recorded[key][name] : null);
      if (!show[key]) overlay.group.visible = false;
    }
  state.limitRows.forEach((r, i) => {
    const q = sample.q[i];
    const {fraction, near} = limitState(q, r.lower, r.upper, NEAR_LIMIT);
    r.row.classList.toggle('near', near);
    r.mark.style.left = fraction === null ? '50%' : `${100 * Math.min(1, Math.max(0, fraction))}%`;
    r.value.textContent = typeof q === 'number' ? q.toFixed(3) : '–';
  });
  const status = $('status');
  status.replaceChildren();
  for (const [key, value] of Object.entries(sample.status || {})) {
    const row = status.insertRow();
    row.insertCell().textContent = key;
    row.insertCell().textContent =
        typeof value === 'number' && !Number.isInteger(value) ? value.toPrecision(4) : `${value}`;
  }
  $('time-label').textContent = `${sample.t.toFixed(2)} s`;
  plot.draw(state.current, state.time);
  render();
}

// ----------------------------------------------------------------------------------- playback

let lastFrame = null;
function animate(now) {
  if (state.playing && state.file) {
    if (lastFrame !== null) {
      const {end} = duration();
      const t = state.time + ((now - lastFrame) / 1000) * state.speed;
      if (t >= end) {
        seek(end);
        setPlaying(false);
      } else {
        seek(t);
      }
    }
    lastFrame = now;
  }
  requestAnimationFrame(animate);
}

function setPlaying(playing) {
  state.playing = playing;
  lastFrame = null;
  $('play').textContent = playing ? 'Pause' : 'Play';
  if (playing && state.file) {
    const {start, end} = duration();
    if (state.time >= end) seek(start);
  }
}

$('play').addEventListener('click', () => setPlaying(!state.playing));
$('speed').addEventListener('change', (e) => { state.speed = Number(e.target.value); });
$('time').addEventListener('input', (e) => seek(Number(e.target.value)));
$('case').addEventListener('change', (e) => selectCase(Number(e.target.value)));
for (const id of ['show-box', 'show-cone', 'show-frames']) $(id).addEventListener('change', update);
$('file-input').addEventListener('change', (e) => {
  if (e.target.files[0]) openLocalFile(e.target.files[0]).catch(reportError);
});
window.addEventListener('dragover', (e) => {
  e.preventDefault();
  document.body.classList.add('dragging');
});
window.addEventListener('dragleave', () => document.body.classList.remove('dragging'));
window.addEventListener('drop', (e) => {
  e.preventDefault();
  document.body.classList.remove('dragging');
  const f = e.dataTransfer.files[0];
  if (f) openLocalFile(f).catch(reportError);
});
window.addEventListener('keydown', (e) => {
  if (e.key === ' ' && e.target === document.body) {
    e.preventDefault();
    setPlaying(!state.playing);
  }
});

function reportError(error) {
  hook.error = String(error && error.message ? error.message : error);
  showMessage(hook.error);
  console.error(error);
}

// The hook the browser test reads; nothing in the viewer depends on it.
const hook = {
  ready: false,
  error: null,
  meshCount: () => {
    let n = 0;
    if (state.robot) state.robot.traverse((o) => { if (o.isMesh) ++n; });
    return n;
  },
  caseNames: () => (state.file ? state.file.trajectories.map((t) => t.name) : []),
  time: () => state.time,
  currentCase: () => state.current,
  overlayState: () => {
    const visible = (overlay) => {
      let o = overlay.group;
      while (o) {
        if (!o.visible) return false;
        o = o.parent;
      }
      return overlay.group.parent === state.overlayRoot;
    };
    const out = {};
    for (const [key, map] of Object.entries(state.overlays))
      out[key] = Object.fromEntries([...map].map(([name, overlay]) => [name, visible(overlay)]));
    return out;
  },
  nearLimitCount: () => state.limitRows.filter((r) => r.row.classList.contains('near')).length,
};
window.wbikViewer = hook;

resize();
requestAnimationFrame(animate);
const fileParameter = new URLSearchParams(window.location.search).get('file');
if (fileParameter) {
  openUrl(new URL(fileParameter, window.location.href).href)
      .then(() => { hook.ready = true; })
      .catch(reportError);
} else {
  hook.ready = true;
}
