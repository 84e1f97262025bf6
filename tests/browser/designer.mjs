// SPDX-License-Identifier: MIT
// The designer page (web/designer/) in Debian's headless Chromium, used as a person would
// (docs/DESIGNER.md), against a real `volsig serve` on the built-in demo data: the views
// draw; a rectangle drawn on the value × |∇f| histogram and a dragged 1D opacity point
// change the picture; Ctrl+Z gives back the earlier picture bit for bit and Ctrl+Shift+Z
// the later one; a reload and a killed-and-restarted server find the same document; the
// output node exports as a ParaView preset (written for run_designer.sh to load into
// ParaView); and the tetrahedral mesh takes a widget edit too. A screenshot after each
// step goes to OUT_DIR. Never downloads a browser: it drives /usr/bin/chromium (or
// $VOLSIG_CHROMIUM) through playwright-core.
//
//   node designer.mjs VOLSIG OUT_DIR
// The server keeps its demo data in $XDG_CACHE_HOME/volsig/demo: run_designer.sh points
// XDG_CACHE_HOME into OUT_DIR, so the data root (and its autosave) is the test's own.
import { chromium } from 'playwright-core';
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { isDeepStrictEqual } from 'node:util';

const [volsig, outDir] = process.argv.slice(2);
if (!volsig || !outDir) {
  console.error('usage: node designer.mjs VOLSIG OUT_DIR');
  process.exit(2);
}
const executablePath = process.env.VOLSIG_CHROMIUM || '/usr/bin/chromium';
fs.mkdirSync(outDir, { recursive: true });

// Layout constants of the page's plots (web/designer/js/plot.js MARGIN, curve.js rects()):
// where data coordinates land inside the canvases' CSS boxes.
const HIST_MARGIN = { left: 62, right: 12, top: 8, bottom: 34 };
const CURVE_PLOT = { left: 62, right: 12, top: 6, bottom: 52 };
const WAIT_MS = 120000; // a hang guard for one step, not a timing check

class Failure extends Error {}
function check(condition, message) {
  if (!condition) throw new Failure(message);
}

// --- the server -------------------------------------------------------------------------

let server = null;
let serverLog = null;

function startServer() {
  return new Promise((resolve, reject) => {
    serverLog = fs.createWriteStream(path.join(outDir, 'serve.log'), { flags: 'a' });
    const proc = spawn(volsig, ['serve', '--port', '0'], { stdio: ['ignore', 'pipe', 'pipe'], env: process.env });
    let out = '';
    let done = false;
    proc.stderr.on('data', (d) => serverLog.write(d));
    proc.stdout.on('data', (d) => {
      serverLog.write(d);
      out += d.toString();
      const m = /(http:\/\/[^\s]*[?&]token=[0-9a-fA-F]+)/.exec(out);
      if (m && !done) {
        done = true;
        resolve({ proc, url: m[1] });
      }
    });
    proc.on('exit', (code, signal) => {
      if (!done) {
        done = true;
        reject(new Failure(`volsig serve exited (${code ?? signal}) before printing its URL; see serve.log`));
      }
    });
  });
}

function killServer(signal = 'SIGKILL') {
  return new Promise((resolve) => {
    if (!server || server.proc.exitCode !== null || server.proc.signalCode !== null) {
      resolve();
      return;
    }
    server.proc.once('exit', () => resolve());
    server.proc.kill(signal);
  });
}

// --- the page ---------------------------------------------------------------------------

const problems = [];
let outage = false; // console errors while the server is down are expected
let page = null;
let shot = 0;

async function screenshot(name) {
  shot += 1;
  const file = path.join(outDir, `${String(shot).padStart(2, '0')}-${name}.png`);
  await page.screenshot({ path: file });
  return file;
}

// Every message the page shows in its alert areas (#error and the .msg boxes).
async function alerts() {
  return page.evaluate(() =>
    [...document.querySelectorAll('[role=alert]')]
      .map((e) => `${e.id}: ${e.textContent.trim()}`)
      .filter((t) => !t.endsWith(': ')));
}

async function waitReady() {
  await page.waitForFunction(() => window.volsigDesigner && window.volsigDesigner.ready === true, null, { timeout: WAIT_MS });
}

// The newest full frame shows the document's current revision (at least `min`), and it
// stays so: no drag edit or newer frame is still on its way.
async function settledFrame(min = 0) {
  let last = null;
  for (let i = 0; i < 100; ++i) {
    try {
      await page.waitForFunction((m) => {
        const d = window.volsigDesigner;
        const c = document.getElementById('render-canvas');
        return d && d.ready && d.revision >= m && c.dataset.quality === 'full' &&
          Number(c.dataset.revision) === d.revision;
      }, min, { timeout: WAIT_MS });
    } catch (e) {
      // What the page had when it gave up: which half of the condition never came true.
      const state = await page.evaluate(() => {
        const d = window.volsigDesigner;
        const c = document.getElementById('render-canvas');
        return `document revision ${d && d.revision}, ready ${d && d.ready}; last frame: ` +
          `${c.dataset.quality} of revision ${c.dataset.revision}, ${c.dataset.frames} frames`;
      }).catch(() => 'unreadable');
      throw new Failure(`no full frame of revision ≥ ${min} within ${WAIT_MS} ms (${state}): ${e.message}`);
    }
    const now = await page.evaluate(() => {
      const c = document.getElementById('render-canvas');
      return `${window.volsigDesigner.revision}/${c.dataset.frames}/${c.dataset.revision}`;
    });
    if (now === last) return page.evaluate(() => window.volsigDesigner.revision);
    last = now;
    await page.waitForTimeout(500);
  }
  throw new Failure('the render view never settled on one frame');
}

async function histogramKind(kind) {
  await page.selectOption('#hist-kind', kind);
  await page.waitForFunction((k) => {
    const c = document.getElementById('histogram-canvas');
    return c.dataset.kind === k && Number(c.dataset.samples) > 0;
  }, kind, { timeout: WAIT_MS });
}

// A canvas's pixels (its backing store, copied through a 2D canvas so any context works):
// size, a SHA-256 of the RGBA bytes, the number of distinct colours and the bytes.
async function pixels(selector) {
  const p = await page.evaluate(async (sel) => {
    const src = document.querySelector(sel);
    const c = document.createElement('canvas');
    c.width = src.width;
    c.height = src.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(src, 0, 0);
    const data = ctx.getImageData(0, 0, c.width, c.height).data;
    const digest = new Uint8Array(await crypto.subtle.digest('SHA-256', data));
    const colours = new Set();
    for (let i = 0; i < data.length; i += 4) colours.add((data[i] << 16) | (data[i + 1] << 8) | data[i + 2]);
    let bin = '';
    for (let i = 0; i < data.length; i += 0x8000) bin += String.fromCharCode.apply(null, data.subarray(i, i + 0x8000));
    return {
      width: c.width,
      height: c.height,
      hash: [...digest].map((b) => b.toString(16).padStart(2, '0')).join(''),
      colours: colours.size,
      b64: btoa(bin),
    };
  }, selector);
  p.bytes = Buffer.from(p.b64, 'base64');
  delete p.b64;
  return p;
}

function differingPixels(a, b) {
  check(a.width === b.width && a.height === b.height, `frames of different sizes: ${a.width}×${a.height} and ${b.width}×${b.height}`);
  let n = 0;
  for (let i = 0; i < a.bytes.length; i += 4) {
    if (a.bytes[i] !== b.bytes[i] || a.bytes[i + 1] !== b.bytes[i + 1] || a.bytes[i + 2] !== b.bytes[i + 2] || a.bytes[i + 3] !== b.bytes[i + 3]) ++n;
  }
  return n;
}

async function designerDocument() {
  return page.evaluate(() => JSON.parse(JSON.stringify(window.volsigDesigner.document)));
}

// What the server holds (the page's cookie carries the token).
async function serverDocument() {
  return page.evaluate(async () => {
    const r = await fetch('/api/document', { credentials: 'same-origin' });
    if (!r.ok) throw new Error(`GET /api/document: ${r.status}`);
    return r.json();
  });
}

async function expectInStep(what) {
  const server = await serverDocument();
  const local = await designerDocument();
  check(isDeepStrictEqual(server.document, local), `${what}: the page's document is not the server's`);
  const revision = await page.evaluate(() => window.volsigDesigner.revision);
  check(server.revision === revision, `${what}: page at revision ${revision}, server at ${server.revision}`);
  return server;
}

// A point of a canvas's plot area, in page coordinates, from fractions of the plot (fy
// upward from the bottom, as the data axes run).
async function plotPoint(selector, margin, fx, fy) {
  const box = await page.locator(selector).boundingBox();
  check(box, `${selector} is not visible`);
  const w = box.width - margin.left - margin.right;
  const h = box.height - margin.top - margin.bottom;
  return { x: box.x + margin.left + fx * w, y: box.y + margin.top + (1 - fy) * h, h };
}

async function drag(from, to) {
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  await page.mouse.move(to.x, to.y, { steps: 12 });
  await page.mouse.up();
}

function widgetsOf(doc, spaceKind) {
  const space = doc.spaces.find((s) => s.axes.map((a) => a.quantity).join('-') === spaceKind);
  const tf = space && doc.tfs.find((t) => t.kind === 'widgets' && t.space === space.id);
  return tf ? tf.widgets : null;
}

// Draws a rectangle across the top of the value × |∇f| histogram, where the sphere's
// boundary arc peaks (the arc runs along the histogram's edge: its inside is empty), and
// waits for the full frame of the edit; returns the frame's pixels.
async function drawRectangle(before) {
  await histogramKind('value-gradmag');
  const widgets0 = widgetsOf(await designerDocument(), 'value-gradmag');
  check(widgets0, 'the document has no widget TF over value-gradmag');
  const revision0 = await page.evaluate(() => window.volsigDesigner.revision);
  await page.click('#tool-rectangle');
  const a = await plotPoint('#histogram-canvas', HIST_MARGIN, 0.25, 0.75);
  const b = await plotPoint('#histogram-canvas', HIST_MARGIN, 0.75, 0.99);
  await drag(a, b);
  await settledFrame(revision0 + 1);
  const widgets1 = widgetsOf(await designerDocument(), 'value-gradmag');
  check(widgets1.length === widgets0.length + 1, `the drag made ${widgets1.length - widgets0.length} widgets, not 1`);
  check(widgets1[widgets1.length - 1].shape === 'rectangle', 'the new widget is not a rectangle');
  await expectInStep('after drawing a rectangle');
  const after = await pixels('#render-canvas');
  const changed = differingPixels(before, after);
  check(changed > 0, 'the rectangle widget did not change the picture');
  console.log(`designer: rectangle widget: ${changed} pixels changed`);
  return after;
}

const steps = [];
async function step(name, fn) {
  console.log(`designer: ${name}`);
  await fn();
  const bad = await alerts();
  check(bad.length === 0, `${name}: the page shows errors:\n    ${bad.join('\n    ')}`);
  steps.push(await screenshot(name));
}

const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'volsig-chromium-'));
let browser = null;
let failed = null;
try {
  check(fs.existsSync(executablePath), `${executablePath} is absent (apt-get install chromium)`);
  server = await startServer();
  console.log(`designer: server at ${server.url.replace(/token=.*/, 'token=…')}`);
  browser = await chromium.launchPersistentContext(profile, {
    executablePath,
    headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
    viewport: { width: 1400, height: 1000 },
    acceptDownloads: true,
  });
  page = browser.pages()[0] || (await browser.newPage());
  page.on('console', (msg) => {
    if (msg.type() === 'error' && !outage) problems.push(`console error: ${msg.text()}`);
  });
  page.on('pageerror', (err) => problems.push(`page error: ${err.message}`));
  page.on('request', (req) => {
    const url = req.url();
    if (!url.startsWith('http://127.0.0.1:') && !url.startsWith('ws://127.0.0.1:') &&
        !url.startsWith('data:') && !url.startsWith('blob:'))
      problems.push(`requests something outside the server: ${url}`);
  });

  let grid = null;
  await step('opened', async () => {
    await page.goto(server.url, { waitUntil: 'load' });
    await waitReady();
    await settledFrame();
    await expectInStep('on opening');
  });

  await step('histogram-and-render-drawn', async () => {
    await histogramKind('value-gradmag');
    const h = await pixels('#histogram-canvas');
    check(h.colours > 16, `#histogram-canvas has ${h.colours} colours: not drawn`);
    grid = await pixels('#render-canvas');
    // Reported, not thrown: the steps after it still say what else works.
    if (grid.colours < 2) problems.push(`#render-canvas is uniform on opening (${grid.colours} colour): the default document shows nothing`);
    console.log(`designer: histogram ${h.colours} colours, render ${grid.colours} colours`);
  });

  let afterRectangle = null;
  await step('rectangle-widget', async () => {
    afterRectangle = await drawRectangle(grid);
  });

  let beforeCurve = null;
  let afterCurve = null;
  let docBeforeCurve = null;
  let docAfterCurve = null;
  await step('curve-point-dragged', async () => {
    await histogramKind('value');
    await page.click('#tool-select');
    docBeforeCurve = await designerDocument();
    beforeCurve = afterRectangle;
    const tf = docBeforeCurve.tfs.find((t) => t.kind === 'curve');
    check(tf && tf.opacity.length > 0, 'the document has no curve with opacity points');
    const space = docBeforeCurve.spaces.find((s) => s.id === tf.space);
    const [x0, x1] = [space.axes[0].min, space.axes[0].max];
    const last = tf.opacity.length - 1;
    const [px, pa] = tf.opacity[last];
    const points = await page.locator('#curve-canvas').getAttribute('data-points');
    check(Number(points) === tf.opacity.length, `#curve-canvas data-points ${points}, the curve has ${tf.opacity.length}`);
    const from = await plotPoint('#curve-canvas', CURVE_PLOT, (px - x0) / (x1 - x0), pa);
    // Up by 40 % of the plot where the point is low, else down: either way a clear change.
    const up = pa < 0.5;
    const to = { x: from.x, y: from.y + (up ? -0.4 : 0.4) * from.h };
    const revision0 = await page.evaluate(() => window.volsigDesigner.revision);
    await drag(from, to);
    await settledFrame(revision0 + 1);
    docAfterCurve = await designerDocument();
    const moved = docAfterCurve.tfs.find((t) => t.id === tf.id).opacity[last];
    check(up ? moved[1] > pa + 0.2 : moved[1] < pa - 0.2,
      `the opacity point did not move ${up ? 'up' : 'down'}: ${JSON.stringify(tf.opacity[last])} → ${JSON.stringify(moved)}`);
    await expectInStep('after the curve drag');
    afterCurve = await pixels('#render-canvas');
    const changed = differingPixels(beforeCurve, afterCurve);
    check(changed > 0, 'moving the opacity point did not change the picture');
    console.log(`designer: curve point ${JSON.stringify(tf.opacity[last])} → ${JSON.stringify(moved)}: ${changed} pixels changed`);
  });

  await step('undo', async () => {
    const revision0 = await page.evaluate(() => window.volsigDesigner.revision);
    await page.keyboard.press('Control+z');
    await settledFrame(revision0 + 1);
    check(isDeepStrictEqual(await designerDocument(), docBeforeCurve), 'Ctrl+Z did not give back the document before the drag (one drag, one undo step)');
    await expectInStep('after undo');
    const undone = await pixels('#render-canvas');
    check(undone.hash === beforeCurve.hash, `after Ctrl+Z the picture differs from the one before the drag in ${differingPixels(undone, beforeCurve)} pixels`);
  });

  await step('redo', async () => {
    const revision0 = await page.evaluate(() => window.volsigDesigner.revision);
    await page.keyboard.press('Control+Shift+z');
    await settledFrame(revision0 + 1);
    check(isDeepStrictEqual(await designerDocument(), docAfterCurve), 'Ctrl+Shift+Z did not give back the dragged document');
    await expectInStep('after redo');
    const redone = await pixels('#render-canvas');
    check(redone.hash === afterCurve.hash, `after Ctrl+Shift+Z the picture differs from the dragged one in ${differingPixels(redone, afterCurve)} pixels`);
  });

  await step('reloaded', async () => {
    const before = await serverDocument();
    await page.reload({ waitUntil: 'load' });
    await waitReady();
    await settledFrame();
    const revision = await page.evaluate(() => window.volsigDesigner.revision);
    check(revision === before.revision, `after a reload: revision ${revision}, was ${before.revision}`);
    check(isDeepStrictEqual(await designerDocument(), before.document), 'after a reload the document differs');
  });

  await step('server-restarted', async () => {
    const before = await serverDocument();
    outage = true;
    await killServer('SIGKILL');
    server = await startServer();
    console.log(`designer: server restarted at ${server.url.replace(/token=.*/, 'token=…')}`);
    await page.goto(server.url, { waitUntil: 'load' });
    outage = false;
    await waitReady();
    await settledFrame();
    check(isDeepStrictEqual(await designerDocument(), before.document), 'after a restart the document was not restored');
    const after = await expectInStep('after the restart');
    check(after.can_undo === true, 'after a restart the undo history is gone');
    check(await page.locator('#undo').isEnabled(), '#undo is disabled after the restart, with history to undo');
  });

  await step('exported', async () => {
    // ParaView holds 1D maps: make the curve the output, then export it.
    const revision0 = await page.evaluate(() => window.volsigDesigner.revision);
    await page.selectOption('#output-node', 'curve');
    await settledFrame(revision0 + 1);
    check((await designerDocument()).output === 'curve', 'choosing #output-node did not set the output');
    const download = page.waitForEvent('download', { timeout: WAIT_MS });
    await page.click('#export');
    const file = path.join(outDir, 'designer-export.json');
    await (await download).saveAs(file);
    const preset = JSON.parse(fs.readFileSync(file, 'utf8'));
    const first = Array.isArray(preset) ? preset[0] : preset;
    check(first && Array.isArray(first.RGBPoints) && first.RGBPoints.length % 4 === 0 && first.RGBPoints.length >= 8,
      'the export has no RGBPoints');
    check(Array.isArray(first.Points) && first.Points.length % 4 === 0, 'the export has no opacity Points');
    console.log(`designer: exported ${first.Name}: ${first.RGBPoints.length / 4} colour, ${first.Points.length / 4} opacity points`);
  });

  await step('mesh', async () => {
    const options = await page.$$eval('#dataset option', (os) => os.map((o) => o.value));
    const mesh = options.find((v) => v.endsWith('.vtu'));
    check(mesh, `#dataset offers no .vtu mesh: ${options.join(', ')}`);
    const gridSamples = await page.locator('#histogram-canvas').getAttribute('data-samples');
    await page.selectOption('#dataset', mesh);
    await page.waitForFunction((s) => {
      const c = document.getElementById('histogram-canvas');
      return window.volsigDesigner.ready && c.dataset.samples && c.dataset.samples !== s;
    }, gridSamples, { timeout: WAIT_MS });
    await settledFrame();
    await expectInStep('after opening the mesh');
    const before = await pixels('#render-canvas');
    check(before.colours > 16, `the mesh's render has ${before.colours} colours: not drawn`);
    await drawRectangle(before);
  });

  await step('simplified', async () => {
    // The mesh simplified to a third of its tets, written beside it and offered.
    await page.fill('#simplify-target', '0.3');
    await page.fill('#simplify-path', 'simplified.vtu');
    await page.click('#simplify');
    await page.waitForFunction(() => /→/.test(document.getElementById('simplify-result').textContent)
      || document.getElementById('simplify-msg').textContent.trim() !== '', null, { timeout: 120000 });
    const text = await page.locator('#simplify-result').textContent();
    const m = /(\d+) → (\d+) tets/.exec(text);
    check(m, `no simplification result: "${text}" ${await page.locator('#simplify-msg').textContent()}`);
    check(Number(m[2]) <= 0.3 * Number(m[1]) + 1, `simplified to ${m[2]} of ${m[1]} tets, not 30 %`);
    const options = await page.$$eval('#dataset option', (os) => os.map((o) => o.value));
    check(options.includes('simplified.vtu'), `#dataset does not offer the simplified mesh: ${options.join(', ')}`);
    console.log(`designer: ${text}`);
  });

  await step('arcs-found', async () => {
    // Back on the grid: "Find arcs" adds the arcs' ensemble as the output, and the
    // rendering changes with it.
    const options = await page.$$eval('#dataset option', (os) => os.map((o) => o.value));
    const samples = await page.locator('#histogram-canvas').getAttribute('data-samples');
    await page.selectOption('#dataset', options.find((v) => v.endsWith('.nrrd')));
    await page.waitForFunction((s) => {
      const c = document.getElementById('histogram-canvas');
      return window.volsigDesigner.ready && c.dataset.samples && c.dataset.samples !== s;
    }, samples, { timeout: WAIT_MS });
    const revision = await settledFrame();
    const before = await pixels('#render-canvas');
    await page.click('#auto-arcs');
    await page.waitForFunction(() => window.volsigDesigner.document && window.volsigDesigner.document.output === 'arcs'
      || document.getElementById('arcs-msg').textContent.trim() !== '', null, { timeout: WAIT_MS });
    const state = await serverDocument();
    check(state.document.output === 'arcs',
      `the output is ${state.document.output} after "Find arcs": ${await page.locator('#arcs-msg').textContent()}`);
    await settledFrame(revision + 1);
    const after = await pixels('#render-canvas');
    check(differingPixels(before, after) > 0, 'the rendering did not change with the arcs\' TF');
    await screenshot('arcs');
  });
} catch (err) {
  failed = err;
  if (page) {
    try {
      await screenshot('failure');
      const bad = await alerts();
      if (bad.length) problems.push(`the page shows:\n    ${bad.join('\n    ')}`);
    } catch {
      // the page is gone; the error says why
    }
  }
} finally {
  if (browser) await browser.close();
  await killServer('SIGTERM');
  if (serverLog) serverLog.end();
  fs.rmSync(profile, { recursive: true, force: true });
}

if (failed) problems.unshift(failed instanceof Failure ? failed.message : `browser: ${failed.stack || failed}`);
if (problems.length > 0) {
  console.error(`designer: ${problems.length} problem(s):\n  ${problems.join('\n  ')}`);
  process.exit(1);
}
console.log(`designer: passed; screenshots in ${outDir} (${steps.length})`);
