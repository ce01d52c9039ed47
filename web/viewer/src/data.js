// SPDX-License-Identifier: MIT
// The page's data (written by src/fling/io/viewer_page.cpp) and the URL-hash options of the page.

/** Reads the JSON document inlined in the page; frames' node positions become Float32Arrays once. */
export function readData(doc = document) {
  const data = JSON.parse(doc.getElementById('fling-data').textContent);
  data.mesh.positions = data.mesh.positions.map((p) => Float32Array.from(p));
  if (data.links) data.links.frames = data.links.frames.map((f) => Float32Array.from(f));
  return data;
}

/** The kept frame closest to step k (frames may be subsampled: data.frames.steps lists their steps). */
export function frameOfStep(data, step) {
  const steps = data.frames.steps;
  let best = 0;
  for (let i = 1; i < steps.length; ++i) if (Math.abs(steps[i] - step) < Math.abs(steps[best] - step)) best = i;
  return best;
}

/** Mean position of `nodes` in frame i. */
export function meanOf(data, i, nodes) {
  const x = data.mesh.positions[i];
  const m = [0, 0, 0];
  for (const n of nodes) for (let c = 0; c < 3; ++c) m[c] += x[3 * n + c] / nodes.length;
  return m;
}

/**
 * Options from the URL hash, e.g. `#render&overlay=0,10,20` (steps) or `#view=convergence`:
 * render (no controls, a caption; for `fling render`), overlay, frame (a step), view ("3d" or "convergence").
 */
export function hashOptions(hash = location.hash) {
  const p = new URLSearchParams(hash.replace(/^#/, ''));
  const list = (s) => (s ? s.split(',').map(Number).filter((v) => Number.isInteger(v) && v >= 0) : []);
  return {
    render: p.has('render'),
    overlay: list(p.get('overlay')),
    frame: p.has('frame') ? Number(p.get('frame')) : null,
    view: p.get('view') || '3d',
  };
}
