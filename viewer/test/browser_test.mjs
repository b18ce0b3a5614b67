#!/usr/bin/env node
// The viewer in a real browser: headless Chromium driven by puppeteer-core loads the pouring
// trajectory and checks that the page raises no console error, that the robot's visual meshes
// are all there, that stepping the time slider to 1 s, 4 s and 6 s changes the rendered image,
// and that the box and the cone are drawn (the image changes when each is switched off).
// Screenshots go to the output directory. Exits 77 (skipped) when Chromium or puppeteer-core is
// missing; stops its server and browser in every case.
//
//   node viewer/test/browser_test.mjs --pouring build/release/examples/pouring --out DIR
//                                     [--screenshots docs/img] [--chromium /usr/bin/chromium]

import {execFileSync} from 'node:child_process';
import {existsSync, mkdirSync, writeFileSync} from 'node:fs';
import path from 'node:path';

import {startServer} from '../serve.mjs';

const SKIP = 77;
const WATCHDOG_MS = 75000;
// Fraction of the scene's pixels that must change between two instants, and when an overlay is
// hidden. Measured at 900 x 560: 1.2 % (4 s to 6 s, the bottle dwells upside down) to 5.1 % (1 s
// to 4 s); 0.19 % for the box and 0.23 % for the cone. A still robot or a missing overlay changes
// none.
const MOTION_BOUND = 0.005;
const OVERLAY_BOUND = 0.0005;
const PIXEL_THRESHOLD = 24;  // a pixel differs when a channel differs by more than this

function parseArguments(argv) {
  const a = {pouring: null, out: null, screenshots: null,
             chromium: process.env.CHROMIUM || '/usr/bin/chromium'};
  for (let i = 0; i < argv.length; ++i) {
    const key = argv[i].replace(/^--/, '');
    if (!(key in a) || i + 1 >= argv.length) {
      console.error(`browser_test: unknown or incomplete option '${argv[i]}'`);
      process.exit(2);
    }
    a[key] = argv[++i];
  }
  if (!a.pouring || !a.out) {
    console.error('browser_test: --pouring BINARY and --out DIR are required');
    process.exit(2);
  }
  return a;
}

const args = parseArguments(process.argv.slice(2));
if (!existsSync(args.chromium)) {
  console.log(`browser_test: skipped, no Chromium at ${args.chromium}`);
  process.exit(SKIP);
}
let puppeteer;
try {
  puppeteer = (await import('puppeteer-core')).default;
} catch {
  console.log('browser_test: skipped, puppeteer-core is not installed (npm ci in viewer/)');
  process.exit(SKIP);
}

const failures = [];
const startTime = Date.now();
function check(condition, message) {
  const seconds = ((Date.now() - startTime) / 1000).toFixed(1);
  console.log(`${condition ? 'ok  ' : 'FAIL'} ${message} [${seconds} s]`);
  if (!condition) failures.push(message);
}

/// Copies the rendered scene under `name` inside the page (no image crosses the protocol).
function capture(page, name) {
  return page.evaluate((key) => {
    const source = document.querySelector('#scene canvas');
    const canvas = document.createElement('canvas');
    canvas.width = source.width;
    canvas.height = source.height;
    const context = canvas.getContext('2d');
    context.drawImage(source, 0, 0);
    window.testCaptures = window.testCaptures || {};
    window.testCaptures[key] = context.getImageData(0, 0, canvas.width, canvas.height).data;
  }, name);
}

/// Fraction of pixels of two captures in which some channel differs by more than the threshold.
function changedFraction(page, a, b) {
  return page.evaluate((keyA, keyB, threshold) => {
    const x = window.testCaptures[keyA];
    const y = window.testCaptures[keyB];
    if (!x || !y || x.length !== y.length || x.length === 0) return NaN;
    let changed = 0;
    for (let i = 0; i < x.length; i += 4)
      if (Math.abs(x[i] - y[i]) > threshold || Math.abs(x[i + 1] - y[i + 1]) > threshold ||
          Math.abs(x[i + 2] - y[i + 2]) > threshold)
        ++changed;
    return changed / (x.length / 4);
  }, a, b, PIXEL_THRESHOLD);
}

mkdirSync(args.out, {recursive: true});
const trajectoryPath = path.join(args.out, 'pouring.json');
execFileSync(args.pouring, ['--trajectory', trajectoryPath], {stdio: 'inherit', timeout: 30000});

let server = null;
let browser = null;
async function stop() {
  if (browser) await browser.close().catch(() => browser.process()?.kill('SIGKILL'));
  browser = null;
  if (server) await new Promise((resolve) => server.close(resolve));
  server = null;
}
const watchdog = setTimeout(() => {
  console.error(`browser_test: no result after ${WATCHDOG_MS / 1000} s`);
  browser?.process()?.kill('SIGKILL');
  server?.close();
  process.exit(1);
}, WATCHDOG_MS);

try {
  const started = await startServer({port: 0, host: '127.0.0.1', dataDir: args.out});
  server = started.server;
  browser = await puppeteer.launch({
    executablePath: args.chromium,
    headless: true,
    args: ['--no-sandbox', '--headless=new', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
           '--disable-gpu-sandbox', '--no-first-run', '--disable-extensions'],
  });
  const page = await browser.newPage();
  await page.setViewport({width: 900, height: 560});
  const problems = [];
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()}`));
  page.on('response', (r) => { if (r.status() >= 400) problems.push(`HTTP ${r.status()}: ${r.url()}`); });
  // Any request that leaves 127.0.0.1 would be a fetch from the internet at page load.
  page.on('request', (r) => {
    if (!r.url().startsWith(started.url) && !r.url().startsWith('data:'))
      problems.push(`request outside the local server: ${r.url()}`);
  });

  check(true, 'browser started');
  await page.goto(`${started.url}index.html?file=data/pouring.json`, {waitUntil: 'load'});
  check(true, 'page loaded');
  await page.waitForFunction(() => window.wbikViewer && (window.wbikViewer.ready || window.wbikViewer.error),
                             {timeout: 20000});
  const error = await page.evaluate(() => window.wbikViewer.error);
  check(error === null, `the trajectory loads${error ? `: ${error}` : ''}`);

  const file = JSON.parse((await import('node:fs')).readFileSync(trajectoryPath, 'utf8'));
  const visuals = (file.model.urdf.replace(/<!--[\s\S]*?-->/g, '').match(/<visual\b/g) || []).length;
  const meshes = await page.evaluate(() => window.wbikViewer.meshCount());
  // 23: the count docs/viewer.md gives for asimo21.
  check(visuals === 23 && meshes === visuals, `robot meshes: ${meshes}, <visual> elements: ${visuals}`);
  const cases = await page.evaluate(() => window.wbikViewer.caseNames());
  check(JSON.stringify(cases) === JSON.stringify(['case 1', 'case 2', 'case 3', 'case 4']),
        `cases ${JSON.stringify(cases)}`);
  const limitRows = await page.$$eval('#limits .limit', (rows) => rows.length);
  check(limitRows === file.coordinates.names.length, `joint-limit panel rows: ${limitRows}`);

  const selectCase = (index) => page.select('#case', `${index}`);
  const slideTo = (t) => page.$eval('#time', (slider, value) => {
    slider.value = `${value}`;
    slider.dispatchEvent(new Event('input', {bubbles: true}));
  }, t);
  const setCheckbox = (id, on) => page.$eval(id, (box, value) => {
    box.checked = value;
    box.dispatchEvent(new Event('change', {bubbles: true}));
  }, on);

  await selectCase(3);
  for (const t of [1, 4, 6]) {
    await slideTo(t);
    const shown = await page.evaluate(() => window.wbikViewer.time());
    check(Math.abs(shown - t) < 1e-9, `the slider sets t = ${t} s (viewer at ${shown})`);
    await capture(page, `t${t}`);
    await page.screenshot({path: path.join(args.out, `case4_t${t}s.png`)});
  }
  for (const [a, b] of [[1, 4], [4, 6], [1, 6]]) {
    const f = await changedFraction(page, `t${a}`, `t${b}`);
    check(f > MOTION_BOUND, `t = ${a} s and ${b} s differ in ${(100 * f).toFixed(2)} % of pixels`);
  }

  await slideTo(4);
  const overlays = await page.evaluate(() => window.wbikViewer.overlayState());
  check(overlays.boxes.bottle_tip === true && overlays.cones.glass_axis === true,
        `case 4 shows its box and cone: ${JSON.stringify(overlays)}`);
  await capture(page, 'all');
  for (const [id, name] of [['#show-box', 'box'], ['#show-cone', 'cone']]) {
    await setCheckbox(id, false);
    await capture(page, `no ${name}`);
    const f = await changedFraction(page, 'all', `no ${name}`);
    check(f > OVERLAY_BOUND, `hiding the ${name} changes ${(100 * f).toFixed(2)} % of pixels`);
    await setCheckbox(id, true);
  }
  await selectCase(0);
  const noIntervals = await page.evaluate(() => window.wbikViewer.overlayState());
  check(noIntervals.boxes.bottle_tip === false && noIntervals.cones.glass_axis === false,
        'case 1 (no intervals) shows neither box nor cone');

  // Playing advances time (by at least 0.1 s within 10 s: a loaded machine renders slowly).
  await slideTo(2);
  await page.click('#play');
  const advanced = await page.waitForFunction(() => window.wbikViewer.time() > 2.1, {timeout: 10000})
      .then(() => true, () => false);
  await page.click('#play');
  const played = await page.evaluate(() => window.wbikViewer.time());
  check(advanced, `playing moves the time from 2 s to ${played.toFixed(3)} s`);
  const paused = await page.evaluate(() => window.wbikViewer.time());
  await new Promise((resolve) => setTimeout(resolve, 200));
  check(await page.evaluate(() => window.wbikViewer.time()) === paused, 'pausing stops the time');

  // The screenshots for the documentation show the whole joint-limit panel.
  if (args.screenshots) await page.setViewport({width: 1000, height: 880});
  const nearLimit = () => page.$$eval('#limits .limit.near', (rows) => rows.map((r) => r.dataset.coordinate));
  for (let k = 0; k < 4; ++k) {
    await selectCase(k);
    await slideTo(4.5);
    // Upside down, case 1 rides the left shoulder-yaw limit (docs/viewer.md); the intervals keep
    // every joint away from its limits.
    const near = await nearLimit();
    if (k === 0) check(JSON.stringify(near) === '["l_shoulder_yaw"]', `case 1 at 4.5 s near a limit: ${near}`);
    if (k === 3) check(near.length === 0, `case 4 at 4.5 s near a limit: ${near.length ? near : 'none'}`);
    await page.screenshot({path: path.join(args.out, `case${k + 1}.png`)});
    if (args.screenshots) {
      mkdirSync(args.screenshots, {recursive: true});
      await page.screenshot({path: path.join(args.screenshots, `viewer_case${k + 1}.png`)});
    }
  }
  check(problems.length === 0, `no console error or failed request${problems.length ? `: ${problems.join('; ')}` : ''}`);
  writeFileSync(path.join(args.out, 'result.txt'), failures.length ? failures.join('\n') : 'ok\n');
} catch (e) {
  failures.push(String(e && e.stack ? e.stack : e));
  console.error(e);
} finally {
  await stop();
  clearTimeout(watchdog);
}
if (failures.length) {
  console.error(`browser_test: ${failures.length} failure(s)`);
  process.exit(1);
}
console.log('browser_test: all checks passed');
