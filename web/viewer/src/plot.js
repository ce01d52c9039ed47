// SPDX-License-Identifier: MIT
// The convergence plot: objective and |dO/dU| per iteration on a log scale, as plain SVG.

const NS = 'http://www.w3.org/2000/svg';

function el(name, attrs, parent) {
  const e = document.createElementNS(NS, name);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (parent) parent.appendChild(e);
  return e;
}

function text(parent, x, y, s, attrs = {}) {
  el('text', { x, y, ...attrs }, parent).textContent = s;
}

// Ticks at powers of ten, with 2 and 5 between them when the range is under two decades.
function logTicks(lo, hi) {
  const ticks = [];
  const few = hi - lo < 2;
  for (let e = Math.floor(lo); e <= Math.ceil(hi); ++e)
    for (const m of few ? [1, 2, 5] : [1]) {
      const v = Math.log10(m) + e;
      if (v >= lo - 1e-9 && v <= hi + 1e-9) ticks.push({ v, label: m === 1 ? `1e${e}` : `${m}e${e}` });
    }
  return ticks;
}

/** An SVG element (width × height px) plotting `log` ([{iteration, objective, gradient_norm}]). */
export function convergencePlot(log, width, height, title) {
  const svg = el('svg', { width, height, viewBox: `0 0 ${width} ${height}`, class: 'plot' });
  const m = { left: 64, right: 16, top: 30, bottom: 40 };
  const w = width - m.left - m.right;
  const h = height - m.top - m.bottom;
  const series = [
    { key: 'objective', label: 'objective O', cls: 'objective' },
    { key: 'gradient_norm', label: '|dO/dU|', cls: 'gradient' },
  ];
  const logs = series.flatMap((s) => log.map((l) => l[s.key]).filter((v) => v > 0).map(Math.log10));
  let lo = Math.min(...logs);
  let hi = Math.max(...logs);
  if (hi - lo < 1e-6) (lo -= 0.5), (hi += 0.5);
  const iters = log.map((l) => l.iteration);
  const x0 = Math.min(...iters);
  const x1 = Math.max(x0 + 1, ...iters);
  const X = (i) => m.left + ((i - x0) / (x1 - x0)) * w;
  const Y = (v) => m.top + (1 - (v - lo) / (hi - lo)) * h;

  text(svg, m.left, 18, title, { class: 'title' });
  for (const t of logTicks(lo, hi)) {
    el('line', { x1: m.left, x2: m.left + w, y1: Y(t.v), y2: Y(t.v), class: 'grid' }, svg);
    text(svg, m.left - 6, Y(t.v) + 4, t.label, { 'text-anchor': 'end' });
  }
  const step = Math.max(1, Math.ceil((x1 - x0) / 8));
  for (let i = x0; i <= x1; i += step) text(svg, X(i), m.top + h + 16, String(i), { 'text-anchor': 'middle' });
  text(svg, m.left + w / 2, height - 6, 'iteration', { 'text-anchor': 'middle' });
  el('rect', { x: m.left, y: m.top, width: w, height: h, class: 'frame' }, svg);
  series.forEach((s, k) => {
    const pts = log.filter((l) => l[s.key] > 0).map((l) => `${X(l.iteration)},${Y(Math.log10(l[s.key]))}`);
    el('polyline', { points: pts.join(' '), class: `line ${s.cls}` }, svg);
    const lx = m.left + w - 120;
    const ly = m.top + 16 + 16 * k;
    el('line', { x1: lx, x2: lx + 20, y1: ly - 4, y2: ly - 4, class: `line ${s.cls}` }, svg);
    text(svg, lx + 26, ly, s.label);
  });
  return svg;
}
