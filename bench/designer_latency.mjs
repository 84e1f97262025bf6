// SPDX-License-Identifier: MIT
// What a person waits for in the designer, measured in the browser (docs/PERFORMANCE.md
// "The designer"): from the pointer event of a widget drag to the frame drawn (the first,
// low-resolution one, and the full-quality one after release), and the histogram's
// log/linear switch. Debian's headless Chromium through playwright-core.
//   node bench/designer_latency.mjs URL DATASET LABEL
// Prints one JSON line.
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, '../tests/browser/package.json'));
const { chromium } = require('playwright-core');

const [url, dataset, label] = process.argv.slice(2);
const browser = await chromium.launch({
  executablePath: process.env.VOLSIG_CHROMIUM || '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run', '--disable-background-networking',
    '--disable-component-update', '--disable-sync'],
});
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  await page.goto(url);
  await page.waitForFunction(() => window.volsigDesigner && window.volsigDesigner.ready, null, { timeout: 120000 });
  if (dataset) {
    const current = await page.$eval('#dataset', (s) => s.value);
    if (current !== dataset) {
      const frames = await page.$eval('#render-canvas', (c) => Number(c.dataset.frames || 0));
      await page.selectOption('#dataset', dataset);
      await page.waitForFunction((f) => {
        const c = document.getElementById('render-canvas');
        return Number(c.dataset.frames || 0) > f && c.dataset.quality === 'full';
      }, frames, { timeout: 300000 });
    }
  }
  await page.selectOption('#hist-kind', 'value-gradmag');
  await page.waitForFunction(() => document.getElementById('histogram-canvas').dataset.kind === 'value-gradmag',
    null, { timeout: 120000 });
  await page.click('#tool-select');
  // As a person would: look at the histogram a moment, so that the work opening the view
  // started (finer histograms, the estimator's warm-up) is done before the drag.
  await page.waitForTimeout(3000);

  // Frames drawn and pointer events, both on the page's clock (performance.now()).
  await page.evaluate(() => {
    window.__frames = [];
    window.__moves = [];
    const canvas = document.getElementById('render-canvas');
    new MutationObserver(() => {
      window.__frames.push({ t: performance.now(), quality: canvas.dataset.quality,
        revision: Number(canvas.dataset.revision) });
    }).observe(canvas, { attributes: true, attributeFilter: ['data-frames'] });
    window.addEventListener('pointermove', (e) => { if (e.buttons) window.__moves.push(e.timeStamp); }, true);
    window.addEventListener('pointerup', (e) => { window.__up = e.timeStamp; }, true);
  });
  // The body of the first widget of TF "widgets" (the default Kniss triangle), in page pixels.
  const start = await page.evaluate(() => {
    const app = window.volsigDesigner.app;
    const tf = app.doc.tfs.find((t) => t.id === 'widgets');
    const w = tf.widgets[0];
    const f = app.hist.frame();
    const r = document.getElementById('histogram-canvas').getBoundingClientRect();
    const y = w.shape === 'triangle' ? 0.6 * w.half[1] : w.centre[1];
    return { x: r.left + f.px(w.centre[0]), y: r.top + f.py(y) };
  });
  const moves = 20;
  await page.mouse.move(start.x, start.y);
  await page.mouse.down();
  for (let i = 1; i <= moves; ++i) {
    await page.mouse.move(start.x + 3 * i, start.y);
    await page.waitForTimeout(50); // a steady hand: 20 pointer events a second
  }
  await page.mouse.up();
  const finalRevision = await page.evaluate(() => window.volsigDesigner.revision);
  await page.waitForFunction((rev) => window.__frames.some((f) => f.quality === 'full' && f.revision >= rev),
    finalRevision, { timeout: 60000 });
  const drag = await page.evaluate(() => {
    const frames = window.__frames;
    const after = (t) => frames.find((f) => f.t >= t);
    const firstFrame = after(window.__moves[0]);
    const perMove = window.__moves.map((t) => { const f = after(t); return f ? f.t - t : null; }).filter((v) => v !== null);
    const full = frames.find((f) => f.quality === 'full' && f.t >= window.__up);
    return { first_frame_ms: firstFrame ? firstFrame.t - window.__moves[0] : null, per_move_ms: perMove,
      full_after_release_ms: full ? full.t - window.__up : null, frames: frames.length };
  });

  // Log/linear: the redraw runs in the change handler; the next animation frame is when
  // it is on screen.
  const toggles = await page.evaluate(async () => {
    const box = document.getElementById('hist-log');
    const out = [];
    for (let i = 0; i < 10; ++i) {
      const t0 = performance.now();
      box.click();
      const sync = performance.now() - t0;
      await new Promise((r) => requestAnimationFrame(() => r()));
      out.push({ sync, frame: performance.now() - t0 });
    }
    return out;
  });
  const median = (a) => { const s = [...a].sort((x, y) => x - y); return s[Math.floor(s.length / 2)]; };
  console.log(JSON.stringify({
    dataset: label,
    drag_first_frame_ms: drag.first_frame_ms,
    drag_frame_median_ms: median(drag.per_move_ms),
    drag_frame_max_ms: Math.max(...drag.per_move_ms),
    full_frame_after_release_ms: drag.full_after_release_ms,
    log_switch_redraw_median_ms: median(toggles.map((t) => t.sync)),
    log_switch_to_next_frame_median_ms: median(toggles.map((t) => t.frame)),
    frames_drawn: drag.frames,
  }));
} finally {
  await browser.close();
}
