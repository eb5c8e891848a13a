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

export async function openApp(t, urlPath = '/', options = {}) {
  const server = await startServer(0, '127.0.0.1', options.root);
  const origin = `http://127.0.0.1:${server.address().port}`;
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
    server.close();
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
