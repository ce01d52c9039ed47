// SPDX-License-Identifier: MIT
// fling's viewer: plays a result folder's index.html (the data is inlined in the page, see data.js).
// Hash options (data.js): #render&overlay=0,10,20 for `fling render`, #view=convergence for the plot alone.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import css from './style.css';
import { frameOfStep, hashOptions, readData } from './data.js';
import { Body, Cables, Links, Predictions, Targets, planes, sceneBox } from './world.js';
import { convergencePlot } from './plot.js';

const style = document.createElement('style');
style.textContent = css;
document.head.appendChild(style);

const data = readData();
const options = hashOptions();
document.body.classList.toggle('render', options.render);
const lastStep = data.frames.steps[data.frames.count - 1];

function html(tag, attrs = {}, text = '') {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  e.textContent = text;
  return e;
}

function plotTitle() {
  return `${data.name}: convergence (${data.convergence.length - 1} iterations)`;
}

function showConvergenceOnly() {
  document.body.classList.add('plot-only');
  if (!data.convergence) {
    document.body.appendChild(html('p', { class: 'note' }, 'No convergence log: this result comes from `fling simulate`.'));
  } else {
    // Redrawn on resize: headless Chromium starts with a smaller viewport than its --window-size.
    let plot = null;
    const draw = () => {
      plot?.remove();
      plot = document.body.appendChild(convergencePlot(data.convergence, innerWidth, innerHeight, plotTitle()));
    };
    draw();
    addEventListener('resize', draw);
  }
  window.flingViewer = { ready: true, view: 'convergence', iterations: data.convergence ? data.convergence.length : 0 };
}

function start3d() {
  const view = html('div', { id: 'view' });
  document.body.appendChild(view);
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(devicePixelRatio);
  renderer.setSize(innerWidth, innerHeight);
  view.appendChild(renderer.domElement);

  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf4f4f2);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8577, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 2.2);
  sun.position.set(1.5, -2, 3);
  scene.add(sun);

  const box = sceneBox(data);
  const center = box.getCenter(new THREE.Vector3());
  const radius = Math.max(0.2, 0.5 * box.getSize(new THREE.Vector3()).length());
  const camera = new THREE.PerspectiveCamera(35, innerWidth / innerHeight, 0.01, 100);
  camera.up.set(0, 0, 1);  // z up, as in the scenes
  // The bounding sphere fits the view's height; a wide window has room to spare, a tall one needs more.
  const fit = (radius / Math.sin(THREE.MathUtils.degToRad(35 / 2))) * (innerWidth < innerHeight ? 1.3 : 0.85);
  camera.position.copy(center).addScaledVector(new THREE.Vector3(0.45, -1, 0.3).normalize(), fit);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.copy(center);
  controls.update();

  scene.add(planes(data, box));
  const body = new Body(data);
  const links = data.links ? new Links(data) : null;
  const targets = new Targets(data);
  const cables = new Cables(data);
  const predictions = new Predictions(data);
  scene.add(body.group, targets.group, cables.group, predictions.group);
  if (links) scene.add(links.group);

  const state = { frame: 0, playing: false, speed: 1, overlay: [], clock: 0 };
  let ghosts = [];
  const draw = () => renderer.render(scene, camera);

  const ui = buildControls(state);

  function setFrame(i) {
    state.frame = Math.max(0, Math.min(data.frames.count - 1, Math.round(i)));
    body.show(state.frame);
    if (links) links.show(state.frame);
    cables.show(state.frame);
    targets.show(state.frame);
    predictions.show(state.frame);
    ui.update();
    draw();
  }

  // Ghosted copies at other frames (the paper's Fig. 6): more opaque towards the current frame.
  function setOverlay(steps) {
    for (const g of ghosts) scene.remove(g);
    ghosts = [];
    state.overlay = [...new Set(steps.map((s) => frameOfStep(data, s)))].sort((a, b) => a - b);
    const others = state.overlay.filter((f) => f !== state.frame);
    others.forEach((f, k) => {
      const opacity = 0.2 + (0.4 * (k + 1)) / others.length;
      const g = new THREE.Group();
      const b = new Body(data, opacity);
      b.show(f);
      const c = new Cables(data, opacity);
      c.show(f);
      g.add(b.group, c.group);
      if (links) {
        const l = new Links(data, opacity);
        l.show(f);
        g.add(l.group);
      }
      ghosts.push(g);
      scene.add(g);
    });
    draw();
  }

  function tick(now) {
    if (!state.playing) return;
    const dt = state.last === undefined ? 0 : (now - state.last) / 1000;
    state.last = now;
    state.clock += dt * state.speed;
    const times = data.frames.times;
    if (state.clock > times[times.length - 1]) state.clock = 0;  // loop
    let i = 0;
    while (i + 1 < times.length && times[i + 1] <= state.clock) ++i;
    if (i !== state.frame) setFrame(i);
    requestAnimationFrame(tick);
  }
  function play() {
    if (state.playing) return;
    state.playing = true;
    state.last = undefined;
    state.clock = state.frame === data.frames.count - 1 ? 0 : data.frames.times[state.frame];
    ui.update();
    requestAnimationFrame(tick);
  }
  function pause() {
    state.playing = false;
    ui.update();
  }
  ui.bind({ setFrame, setOverlay, play, pause });

  controls.addEventListener('change', draw);
  addEventListener('resize', () => {
    camera.aspect = innerWidth / innerHeight;
    camera.updateProjectionMatrix();
    renderer.setSize(innerWidth, innerHeight);
    draw();
  });

  // The first picture is drawn before the load event, so a headless screenshot (fling render) sees it.
  const first = options.frame !== null ? frameOfStep(data, options.frame)
    : options.overlay.length ? frameOfStep(data, Math.max(...options.overlay)) : 0;
  setFrame(first);
  if (options.overlay.length) setOverlay(options.overlay);
  if (options.render) document.body.appendChild(caption(state));

  // For tests and scripts (web/viewer/test/e2e.mjs).
  window.flingViewer = {
    ready: true,
    view: '3d',
    get frame() { return state.frame; },
    get step() { return data.frames.steps[state.frame]; },
    get time() { return data.frames.times[state.frame]; },
    get playing() { return state.playing; },
    get overlay() { return state.overlay.map((f) => data.frames.steps[f]); },
    frameCount: data.frames.count,
    frameStride: data.frames.stride,
    meshNodes: data.mesh.nodes,
    meshTriangles: data.mesh.triangles.length / 3,
    robotLinks: links ? links.shapes : 0,
    cables: cables.cables.length,
    tautCables: () => cables.taut.filter(Boolean).length,
    targets: data.targets.length,
    hasConvergencePlot: Boolean(document.querySelector('#side svg.plot')),
    setFrame, setOverlay, play, pause,
    meshChecksum: () => body.checksum(),
  };
}

// The timeline (slider, play/pause, speed, hit moments), the overlay input and the convergence plot.
function buildControls(state) {
  const bar = html('div', { id: 'bar' });
  const playButton = html('button', { id: 'play', title: 'play / pause (space)' }, '▶');
  const track = html('div', { class: 'track' });
  const slider = html('input', { id: 'timeline', type: 'range', min: 0, max: data.frames.count - 1, step: 1, value: 0 });
  const marks = html('div', { class: 'marks' });
  for (const t of data.targets) {
    const f = frameOfStep(data, t.step);
    const mark = html('span', { class: `mark ${t.kind}`, title: `${t.name} (${t.kind}) at step ${t.step}, t = ${t.time.toFixed(3)} s` });
    mark.style.left = `${(100 * f) / Math.max(1, data.frames.count - 1)}%`;
    marks.appendChild(mark);
  }
  track.append(slider, marks);
  const speed = html('select', { id: 'speed', title: 'playback speed' });
  for (const s of [0.1, 0.25, 0.5, 1, 2]) {
    const o = html('option', { value: s }, `${s}×`);
    if (s === 1) o.selected = true;
    speed.appendChild(o);
  }
  const label = html('span', { id: 'time' });
  bar.append(playButton, track, speed, label);

  const hud = html('div', { id: 'hud' });
  hud.append(html('h1', {}, `${data.name}`), html('p', { class: 'desc' }, data.description));
  if (data.frames.stride > 1)
    hud.append(html('p', { class: 'note' }, `Every ${data.frames.stride}-th of ${data.frames.total} frames (and the last): the mesh is large.`));

  const side = html('div', { id: 'side' });
  const overlayOn = html('input', { id: 'overlay-on', type: 'checkbox' });
  const defaults = [0, 0.25, 0.5, 0.75, 1].map((a) => Math.round(a * lastStep));
  const overlayList = html('input', { id: 'overlay-steps', type: 'text', value: (state.overlay.length ? state.overlay : defaults).join(',') });
  const row = html('label', {}, ' overlay steps ');
  row.prepend(overlayOn);
  side.append(row, overlayList);
  if (data.convergence) side.append(convergencePlot(data.convergence, 300, 200, 'convergence'));
  document.body.append(hud, side, bar);

  let api;
  const steps = () => overlayList.value.split(',').map((s) => Number(s.trim())).filter((v) => Number.isInteger(v) && v >= 0);
  return {
    bind(a) {
      api = a;
      slider.addEventListener('input', () => {
        const frame = Number(slider.value);  // before pause(), which redraws the controls at the old frame
        api.pause();
        api.setFrame(frame);
      });
      playButton.addEventListener('click', () => (state.playing ? api.pause() : api.play()));
      speed.addEventListener('change', () => (state.speed = Number(speed.value)));
      const overlay = () => api.setOverlay(overlayOn.checked ? steps() : []);
      overlayOn.addEventListener('change', overlay);
      overlayList.addEventListener('change', () => { if (overlayOn.checked) overlay(); });
      addEventListener('keydown', (e) => {
        if (e.target instanceof HTMLInputElement) return;  // the slider and the text field have their own keys
        if (e.key === ' ') e.preventDefault(), state.playing ? api.pause() : api.play();
        if (e.key === 'ArrowRight') api.pause(), api.setFrame(state.frame + 1);
        if (e.key === 'ArrowLeft') api.pause(), api.setFrame(state.frame - 1);
      });
    },
    update() {
      slider.value = state.frame;
      playButton.textContent = state.playing ? '❚❚' : '▶';
      const step = data.frames.steps[state.frame];
      label.textContent = `t = ${data.frames.times[state.frame].toFixed(3)} s · step ${step}/${lastStep}`;
      if (state.overlay.length) {
        overlayOn.checked = true;
        overlayList.value = state.overlay.map((f) => data.frames.steps[f]).join(',');
      }
    },
  };
}

// What a still picture says: the scene, which moments are drawn, the task markers' colours.
function caption(state) {
  const frames = state.overlay.length ? state.overlay : [state.frame];
  const c = html('div', { id: 'caption' });
  c.append(html('b', {}, data.name), document.createTextNode(
    `  ·  t = ${frames.map((f) => data.frames.times[f].toFixed(2)).join(', ')} s` +
    (frames.length > 1 ? ' (earlier frames fainter)' : '')));
  for (const t of data.targets)
    c.append(html('span', { class: `key ${t.kind}` }, `${t.name} at t = ${t.time.toFixed(2)} s`));
  return c;
}

if (options.view === 'convergence') showConvergenceOnly();
else start3d();
