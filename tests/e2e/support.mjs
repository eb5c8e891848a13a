// support.mjs - Playwright (playwright-core + Debian's /usr/bin/chromium)
// against the page served exactly as `npm start` serves it.
import { chromium } from 'playwright-core';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { startServer } from '../../scripts/serve.mjs';

// options.root serves another folder instead of web/ (e.g. an unpacked tarball);
// options.viewport: the window's size ({width, height}; Playwright's 1280x720 if unset).
// Debian's Chromium, headless, without the background connections this
// machine's closed network refuses (docs/toolchain.md).
export const CHROMIUM_ARGS = [
  '--headless',
  '--no-sandbox',
  '--disable-gpu',
  '--disable-quic',
  '--no-first-run',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
];

// options.origin: open a page of a server already running there (e.g. a
// bundler's dev server) instead of starting one; options.serve: extra options
// for startServer (headers, MIME types).
// A page path whose settings (in the link) make a quicker optimiser (fewer
// sweeps): each run takes about a second, for tests about what changes
// rather than about the best picture.
export const FAST =
  '/#settings=' +
  Buffer.from(
    JSON.stringify({
      format: 'wholetone-settings',
      version: 1,
      values: { cooling: 0.95, patience: 40, restarts: 0 },
    }),
  ).toString('base64url');

export async function openApp(t, urlPath = '/', options = {}) {
  const server = options.origin ? null : await startServer(0, '127.0.0.1', options.root, options.serve);
  const origin = options.origin || `http://127.0.0.1:${server.address().port}`;
  const profile = mkdtempSync(path.join(tmpdir(), 'wt-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: '/usr/bin/chromium',
    headless: true,
    acceptDownloads: true,
    args: CHROMIUM_ARGS,
    ...(options.viewport ? { viewport: options.viewport } : {}),
  });
  const page = context.pages()[0] ?? (await context.newPage());
  const problems = []; // console errors, page errors, foreign requests
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(`console: ${m.text()}`);
  });
  page.on('pageerror', (e) => problems.push(`pageerror: ${e.message}`));
  context.on('request', (r) => {
    const u = r.url();
    if (!u.startsWith(origin) && !u.startsWith('blob:') && !u.startsWith('data:'))
      problems.push(`foreign request: ${u}`);
  });
  t.after(async () => {
    await context.close();
    if (server) server.close();
    rmSync(profile, { recursive: true, force: true });
  });
  await page.goto(origin + urlPath);
  return { page, origin, problems };
}

// Reads a canvas back as {width, height, data: number[]} (RGBA).
export function canvasPixels(page, selector) {
  return page.$eval(selector, (c) => {
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    return { width: c.width, height: c.height, data: Array.from(d) };
  });
}

// Counts black, white and other pixels of a canvas in the page (reading the
// pixels back into node is slow) plus a checksum to compare pictures.
export const canvasStats = (page, selector) =>
  page.$eval(selector, (c) => {
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let black = 0,
      white = 0,
      other = 0,
      hash = 2166136261;
    for (let i = 0; i < d.length; i += 4) {
      if (d[i] === 0 && d[i + 1] === 0 && d[i + 2] === 0) black++;
      else if (d[i] === 255 && d[i + 1] === 255 && d[i + 2] === 255) white++;
      else other++;
      hash = Math.imul(hash ^ d[i], 16777619) >>> 0;
    }
    return { width: c.width, height: c.height, black, white, other, hash };
  });

// Asserts that a canvas holds a black-and-white picture (each at least 5%).
export async function assertBw(assert, page, selector) {
  const c = await canvasStats(page, selector);
  assert.equal(c.other, 0, `${selector}: pure black and white`);
  const n = c.width * c.height;
  assert.ok(n > 0 && c.black > n / 20 && c.white > n / 20, `${selector}: not blank ${JSON.stringify(c)}`);
  return c;
}

// Builds a ~40 MP JPEG in the page (the sample drawn large, with grain so the
// segmenter has real work) and opens it through the file input.
export async function openHugePhoto(page, width, height) {
  await page.evaluate(
    async ([w, h]) => {
      const img = await createImageBitmap(await (await fetch('samples/chelsea.png')).blob());
      const c = new OffscreenCanvas(w, h);
      const ctx = c.getContext('2d');
      ctx.drawImage(img, 0, 0, w, h);
      const blob = await c.convertToBlob({ type: 'image/jpeg', quality: 0.92 });
      const dt = new DataTransfer();
      dt.items.add(new File([blob], 'huge.jpg', { type: 'image/jpeg' }));
      const input = document.getElementById('file');
      input.files = dt.files;
      input.dispatchEvent(new Event('change'));
    },
    [width, height],
  );
}

// Clicks the studio's Cancel button and resolves the milliseconds from the
// click's input event (its timeStamp) to the next frame the page drew: what
// the user waits for, without the test driver's own latency.
export async function clickCancelTimed(page, selector = '#cancel') {
  await page.evaluate((sel) => {
    window.__cancelLatency = new Promise((resolve) => {
      const el = document.querySelector(sel);
      el.addEventListener(
        'click',
        (e) => setTimeout(() => requestAnimationFrame(() => resolve(performance.now() - e.timeStamp)), 0),
        { once: true, capture: true },
      );
    });
  }, selector);
  await page.click(selector);
  return Math.round(await page.evaluate(() => window.__cancelLatency));
}

// Pictures stay in the page (reading a whole canvas out through the
// devtools protocol costs seconds): snap() keeps the red channel of #view
// under a name, differing() counts the pixels where two snaps differ.
export const snap = (page, name) =>
  page.$eval(
    '#view',
    (c, n) => {
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      const r = new Uint8Array(d.length / 4);
      for (let i = 0; i < r.length; ++i) r[i] = d[4 * i];
      (window.wtSnaps ||= {})[n] = r;
      return { width: c.width, height: c.height };
    },
    name,
  );
export const differing = (page, a, b) =>
  page.evaluate(
    ([a, b]) => {
      const x = window.wtSnaps[a],
        y = window.wtSnaps[b];
      if (x.length !== y.length) return -1;
      let n = 0;
      for (let i = 0; i < x.length; ++i) n += x[i] !== y[i];
      return n;
    },
    [a, b],
  );
