// SPDX-License-Identifier: MIT
// End-to-end check of a generated viewer page in headless Chromium (Debian's, driven by playwright-core):
//   node web/viewer/test/e2e.mjs RESULT_DIR [SCREENSHOT.png]
// The page must load with no console error and no request other than the page itself and data: URLs; show
// the mesh, the robot and the timeline; move the mesh when the timeline is scrubbed; play; overlay frames.
// CTest runs it (label "browser") on a folder that `fling solve` writes first (tests/CMakeLists.txt).
import { mkdtempSync, rmSync, existsSync, statSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';

const [dir, shot = join(dir ?? '.', 'e2e.png')] = process.argv.slice(2);
if (!dir) {
  console.error('usage: node e2e.mjs RESULT_DIR [SCREENSHOT.png]');
  process.exit(2);
}
const page_path = resolve(dir, 'index.html');
const executablePath = process.env.FLING_CHROMIUM || '/usr/bin/chromium';
if (!existsSync(page_path)) throw new Error(`${page_path}: no viewer page (run fling solve/simulate first)`);
if (!existsSync(executablePath)) throw new Error(`${executablePath}: Chromium not found (apt-get install chromium, or set FLING_CHROMIUM)`);

const failures = [];
const check = (ok, what) => {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures.push(what);
};

const profile = mkdtempSync(join(tmpdir(), 'fling-e2e-'));
// A fresh profile and no background connections: this machine's network is closed.
const context = await chromium.launchPersistentContext(profile, {
  executablePath,
  headless: true,
  viewport: { width: 1280, height: 800 },
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--enable-unsafe-swiftshader', '--disable-background-networking',
    '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic'],
});
try {
  const page = context.pages()[0] ?? (await context.newPage());
  const url = pathToFileURL(page_path).href;
  const errors = [];
  const foreign = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('request', (r) => {
    const u = r.url();
    if (!(u === url || u.startsWith(`${url}#`) || u.startsWith('data:'))) foreign.push(u);
  });

  await page.goto(url, { waitUntil: 'load' });
  await page.waitForFunction(() => window.flingViewer?.ready === true, null, { timeout: 30000 });
  const v = await page.evaluate(() => ({ ...window.flingViewer }));
  check(v.meshTriangles > 0 || v.meshNodes > 0, `mesh: ${v.meshTriangles} surface triangles, ${v.meshNodes} nodes`);
  // Every Table I scene with cables starts hanging at rest: at frame 0 each cable carries its load.
  if (v.cables > 0) {
    const taut = await page.evaluate(() => window.flingViewer.tautCables());
    check(taut === v.cables, `cables: ${v.cables} drawn, ${taut} taut at frame 0`);
  }
  check(v.robotLinks > 0, `robot: ${v.robotLinks} links drawn`);
  check(v.frameCount > 1 && (await page.locator('#timeline').count()) === 1, `timeline: ${v.frameCount} frames`);
  check(await page.locator('canvas').isVisible(), 'the 3D canvas is shown');

  const slider = page.locator('#timeline');
  const before = await page.evaluate(() => window.flingViewer.meshChecksum());
  const last = v.frameCount - 1;
  await slider.focus();
  await slider.press('End');  // as a user would, with the slider's own keys (they send its input events)
  const after = await page.evaluate(() => ({ frame: window.flingViewer.frame, sum: window.flingViewer.meshChecksum() }));
  check(after.frame === last, `scrubbing moves to the last frame (${after.frame})`);
  check(Math.abs(after.sum - before) > 1e-6 * Math.abs(before), `the mesh moves (checksum ${before.toFixed(4)} → ${after.sum.toFixed(4)})`);
  check(/step \d+\/\d+/.test(await page.locator('#time').innerText()), 'the time label shows the step');

  await slider.press('Home');
  check((await page.evaluate(() => window.flingViewer.frame)) === 0, 'back to the first frame');
  await page.locator('#play').click();
  await page.waitForFunction(() => window.flingViewer.frame > 0, null, { timeout: 20000 });
  check(true, 'play advances the frame');
  await page.locator('#play').click();
  check(!(await page.evaluate(() => window.flingViewer.playing)), 'pause stops');

  await page.locator('#overlay-steps').fill(`0,${Math.floor(last / 2)},${last}`);
  await page.locator('#overlay-on').check();
  const overlay = await page.evaluate(() => window.flingViewer.overlay);
  check(overlay.length === 3, `overlay of 3 frames (${overlay.join(',')})`);
  check(v.targets === 0 || (await page.locator('.mark').count()) === v.targets, 'hit moments marked on the timeline');
  if (v.hasConvergencePlot !== undefined) console.log(`     convergence plot: ${v.hasConvergencePlot ? 'shown' : 'none (no log)'}`);

  await page.screenshot({ path: shot });
  check(existsSync(shot) && statSync(shot).size > 10000, `screenshot ${shot}`);
  check(errors.length === 0, `no console errors${errors.length ? `: ${errors.join(' | ')}` : ''}`);
  check(foreign.length === 0, `no requests outside the page${foreign.length ? `: ${foreign.join(' ')}` : ''}`);
} finally {
  await context.close();
  rmSync(profile, { recursive: true, force: true });
}
if (failures.length) {
  console.error(`${failures.length} check(s) failed`);
  process.exit(1);
}
