// SPDX-License-Identifier: MIT
// Opens a volsig study report (REPORT_DIR/index.html) from disk in Debian's headless
// Chromium and fails when the page logs a console error, throws, requests anything that
// does not load, or shows an image that did not load. Never downloads a browser: it drives
// /usr/bin/chromium (or $VOLSIG_CHROMIUM) through playwright-core.
//
//   node check_report.mjs REPORT_DIR [--screenshot FILE.png]
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

function fail(message) {
  console.error(`check_report: ${message}`);
  process.exit(1);
}

const args = process.argv.slice(2);
let screenshot = null;
const positional = [];
for (let i = 0; i < args.length; ++i) {
  if (args[i] === '--screenshot') screenshot = args[++i];
  else positional.push(args[i]);
}
if (positional.length !== 1 || (screenshot !== null && !screenshot))
  fail('usage: node check_report.mjs REPORT_DIR [--screenshot FILE.png]');

const index = path.resolve(positional[0], 'index.html');
if (!fs.existsSync(index)) fail(`${index} does not exist`);
const executablePath = process.env.VOLSIG_CHROMIUM || '/usr/bin/chromium';
if (!fs.existsSync(executablePath)) fail(`${executablePath} is absent (apt-get install chromium)`);

const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'volsig-chromium-'));
const problems = [];
let browser = null;
try {
  // A new, empty profile (--user-data-dir): playwright takes it as launchPersistentContext's
  // first argument rather than in args.
  browser = await chromium.launchPersistentContext(profile, {
    executablePath,
    headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
    viewport: { width: 1280, height: 900 },
  });
  const page = await browser.newPage();
  page.on('console', (msg) => {
    if (msg.type() === 'error') problems.push(`console error: ${msg.text()}`);
  });
  page.on('pageerror', (err) => problems.push(`page error: ${err.message}`));
  page.on('requestfailed', (req) =>
    problems.push(`request failed: ${req.url()} (${req.failure()?.errorText ?? 'unknown'})`));
  page.on('request', (req) => {
    const url = req.url();
    if (!url.startsWith('file:') && !url.startsWith('data:'))
      problems.push(`not self-contained: requests ${url}`);
  });

  const response = await page.goto(pathToFileURL(index).href, { waitUntil: 'load' });
  if (response && !response.ok()) problems.push(`index.html: status ${response.status()}`);

  const images = await page.$$eval('img', (imgs) =>
    imgs.map((img) => ({ src: img.getAttribute('src'), alt: img.alt, complete: img.complete,
      width: img.naturalWidth, height: img.naturalHeight })));
  if (images.length === 0) problems.push('the report shows no images');
  for (const img of images) {
    if (!img.complete || img.width <= 0 || img.height <= 0)
      problems.push(`image did not load: ${img.src}`);
    if (!img.alt) problems.push(`image without alt text: ${img.src}`);
  }
  const sections = await page.$$eval('main section[id]', (s) => s.map((e) => e.id));
  if (sections.length === 0) problems.push('the report has no sections');
  const links = await page.$$eval('nav a[href^="#"]', (a) => a.map((e) => e.getAttribute('href')));
  for (const href of links)
    if (!sections.includes(href.slice(1))) problems.push(`contents link ${href} has no target`);

  if (screenshot) await page.screenshot({ path: screenshot, fullPage: true });
  console.log(`check_report: ${index}: ${sections.length} sections, ${images.length} images`);
} catch (err) {
  problems.push(`browser: ${err.message}`);
} finally {
  if (browser) await browser.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
if (problems.length > 0) fail(`${problems.length} problem(s):\n  ${problems.join('\n  ')}`);
