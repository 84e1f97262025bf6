// SPDX-License-Identifier: MIT
// A hand tool for developing the designer page (not a test): opens it in Debian's headless
// Chromium at 1280×800, drives a few gestures and saves screenshots to look at.
//   node web/dev/drive.mjs URL_WITH_TOKEN OUT_DIR [basic|more|files]
import { chromium } from '../../tests/browser/node_modules/playwright-core/index.mjs';

const [url, out = '/tmp/page-shots', scenario = 'basic'] = process.argv.slice(2);
const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run', '--disable-background-networking',
    '--disable-component-update', '--disable-sync'],
});
const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
const log = [];
page.on('console', (m) => log.push(`console.${m.type()}: ${m.text()}`));
page.on('pageerror', (e) => log.push(`pageerror: ${e.message}`));
page.on('requestfailed', (r) => log.push(`requestfailed: ${r.url()} ${r.failure()?.errorText}`));
const shot = async (name) => page.screenshot({ path: `${out}/${name}.png` });
const state = () => page.evaluate(() => ({
  ready: window.volsigDesigner?.ready,
  revision: window.volsigDesigner?.revision,
  error: document.getElementById('error').textContent,
  kind: document.getElementById('histogram-canvas').dataset.kind,
  samples: document.getElementById('histogram-canvas').dataset.samples,
  frames: document.getElementById('render-canvas').dataset.frames,
  quality: document.getElementById('render-canvas').dataset.quality,
  points: document.getElementById('curve-canvas').dataset.points,
  undo: document.getElementById('undo').title,
  status: document.getElementById('status').textContent,
  ms: document.getElementById('frame-ms').textContent,
}));

async function basic() {
  // Draw a rectangle widget on the 2D histogram.
  const h = await page.locator('#histogram-canvas').boundingBox();
  await page.click('#tool-rectangle');
  await page.mouse.move(h.x + h.width * 0.3, h.y + h.height * 0.3);
  await page.mouse.down();
  for (let i = 1; i <= 8; ++i) await page.mouse.move(h.x + h.width * (0.3 + 0.03 * i), h.y + h.height * (0.3 + 0.03 * i));
  await page.mouse.up();
  await page.waitForTimeout(1500);
  console.log('after widget', await state());
  await page.mouse.move(h.x + h.width * 0.5, h.y + h.height * 0.7);
  await shot('02-widget');

  // Add an opacity point on the curve and drag it.
  const c = await page.locator('#curve-canvas').boundingBox();
  await page.mouse.move(c.x + c.width * 0.5, c.y + 40);
  await page.mouse.down();
  for (let i = 1; i <= 6; ++i) await page.mouse.move(c.x + c.width * 0.5 + 4 * i, c.y + 40 - 2 * i);
  await page.mouse.up();
  await page.waitForTimeout(1500);
  console.log('after curve', await state());
  await shot('03-curve');

  // Orbit the render view.
  const r = await page.locator('#render-canvas').boundingBox();
  await page.mouse.move(r.x + r.width / 2, r.y + r.height / 2);
  await page.mouse.down();
  for (let i = 1; i <= 10; ++i) await page.mouse.move(r.x + r.width / 2 + 8 * i, r.y + r.height / 2 + 3 * i);
  await page.mouse.up();
  await page.waitForTimeout(2500);
  console.log('after orbit', await state());
  await shot('04-orbit');

  await page.keyboard.press('Control+z');
  await page.waitForTimeout(1000);
  console.log('after undo', await state());

  await page.selectOption('#hist-kind', 'value');
  await page.waitForTimeout(1500);
  await shot('05-value');
  await page.click('#presets');
  await page.waitForTimeout(500);
  await shot('06-presets');
  await page.keyboard.press('Escape');
  await page.click('#tab-estimator');
  await shot('07-estimator');
  await page.click('#tab-info');
  await shot('08-info');
}

async function more() {
  const h = await page.locator('#histogram-canvas').boundingBox();
  const drag = async (x0, y0, x1, y1, mods = []) => {
    for (const m of mods) await page.keyboard.down(m);
    await page.mouse.move(x0, y0);
    await page.mouse.down();
    for (let i = 1; i <= 6; ++i) await page.mouse.move(x0 + ((x1 - x0) * i) / 6, y0 + ((y1 - y0) * i) / 6);
    await page.mouse.up();
    for (const m of mods) await page.keyboard.up(m);
    await page.waitForTimeout(800);
  };
  // A triangle, then an ellipse, a gaussian; move the ellipse, Alt-drag its softness.
  await page.click('#tool-triangle');
  await drag(h.x + h.width * 0.4, h.y + h.height * 0.5, h.x + h.width * 0.6, h.y + h.height * 0.2);
  await page.click('#tool-ellipse');
  await drag(h.x + h.width * 0.7, h.y + h.height * 0.2, h.x + h.width * 0.85, h.y + h.height * 0.4);
  await page.click('#tool-gaussian');
  await drag(h.x + h.width * 0.15, h.y + h.height * 0.2, h.x + h.width * 0.3, h.y + h.height * 0.45);
  await drag(h.x + h.width * 0.775, h.y + h.height * 0.3, h.x + h.width * 0.7, h.y + h.height * 0.35);
  await drag(h.x + h.width * 0.7, h.y + h.height * 0.35, h.x + h.width * 0.75, h.y + h.height * 0.35, ['Alt']);
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('Shift+ArrowUp');
  await page.waitForTimeout(800);
  console.log('widgets', await state(), await page.evaluate(() => JSON.stringify(window.volsigDesigner.document.tfs.find((t) => t.id === 'widgets').widgets)));
  await shot('11-widgets');
  // Zoom and pan the histogram.
  await page.mouse.move(h.x + h.width * 0.5, h.y + h.height * 0.5);
  await page.mouse.wheel(0, -300);
  await page.waitForTimeout(1200);
  await shot('12-zoomed');
  await page.mouse.dblclick(h.x + h.width * 0.05, h.y + h.height * 0.9);
  await page.waitForTimeout(1200);
  // A bad edit: an opacity out of [0, 1] typed into the point table.
  const c = await page.locator('#curve-canvas').boundingBox();
  await page.mouse.click(c.x + c.width - 14, c.y + 43);
  await page.fill('#pt-opacity', '7');
  await page.press('#pt-opacity', 'Enter');
  await page.waitForTimeout(800);
  console.log('bad edit', await state());
  await shot('13-error');
  // Preset, auto boundary, estimator.
  await page.click('#presets');
  await page.click('.preset-item[data-name="inferno"]');
  await page.waitForTimeout(800);
  await page.fill('#ab-emphasis', 'tent:1');
  await page.click('#auto-boundary');
  await page.waitForTimeout(3000);
  console.log('boundary', await state(), await page.evaluate(() => window.volsigDesigner.document.output));
  await shot('14-boundary');
  await page.click('#tab-estimator');
  await page.selectOption('#est-gradient', 'sobel');
  await page.fill('#est-smooth', '1');
  await page.click('#est-apply');
  await page.waitForTimeout(300);
  await shot('15-estimating');
  await page.waitForTimeout(4000);
  console.log('estimator', await state());
  await shot('16-estimated');
  await page.selectOption('#hist-kind', 'value-d2');
  await page.waitForTimeout(2000);
  await shot('17-d2');
}

async function files() {
  // Save and export are downloads; load replaces the document (one undoable edit).
  const saved = page.waitForEvent('download');
  await page.keyboard.press('Control+s');
  const d1 = await saved;
  const path = `${out}/saved.tf.json`;
  await d1.saveAs(path);
  console.log('saved', d1.suggestedFilename());
  const exported = page.waitForEvent('download', { timeout: 3000 }).catch(() => null);
  await page.click('#export');
  const d2 = await exported;
  console.log('exported', d2 ? d2.suggestedFilename() : `nothing: ${(await state()).error}`);
  const fs = await import('node:fs');
  const doc = JSON.parse(fs.readFileSync(path, 'utf8'));
  doc.name = 'loaded by drive.mjs';
  doc.output = 'curve';
  fs.writeFileSync(`${out}/load.tf.json`, JSON.stringify(doc));
  await page.setInputFiles('#load', `${out}/load.tf.json`);
  await page.waitForTimeout(1500);
  console.log('loaded file', await state(), await page.evaluate(() => [window.volsigDesigner.document.name, window.volsigDesigner.document.output]));
  fs.writeFileSync(`${out}/bad.tf.json`, JSON.stringify({ ...doc, output: 'nope' }));
  await page.setInputFiles('#load', `${out}/bad.tf.json`);
  await page.waitForTimeout(1000);
  console.log('bad file', await state());
  await page.keyboard.press('Control+z');
  await page.waitForTimeout(1000);
  console.log('undone', await page.evaluate(() => window.volsigDesigner.document.output));
  await shot('21-files');
}

try {
  await page.goto(url);
  await page.waitForFunction(() => window.volsigDesigner?.ready, null, { timeout: 30000 }).catch(() => log.push('not ready in 30 s'));
  console.log('loaded', await state());
  await shot('01-loaded');
  await ({ more, files, basic }[scenario] || basic)();
  console.log('final', await state());
} finally {
  console.log(log.join('\n'));
  await browser.close();
}
