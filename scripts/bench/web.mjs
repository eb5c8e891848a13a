// web.mjs - the studio's speed in Debian's Chromium (a benchmark, not a test):
//   photo chosen -> first black-and-white frame on screen (481x321, 1024x680,
//   mean shift included); slider change -> first updated frame; the longest
//   main-thread task while optimising; the .wasm + JS size gzipped; the exact
//   region-growth abstraction of the 481x321 tiger in one lane vs the worker's
//   lane workers (one per core), which must give the same PNG.
//   node scripts/bench/web.mjs [reps]
import { chromium } from 'playwright-core';
import { mkdtempSync, readFileSync, readdirSync, statSync, writeFileSync, mkdirSync } from 'node:fs';
import { spawnSync } from 'node:child_process';
import { gzipSync } from 'node:zlib';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { startServer } from '../serve.mjs';
import { CHROMIUM_ARGS } from '../../tests/e2e/support.mjs';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const dataDir = path.resolve(root, '../shared/data');
const reps = Number(process.argv[2] || process.env.BENCH_REPS || 3);
const tmp = mkdtempSync(path.join(tmpdir(), 'wt-webbench-'));
const big = path.join(tmp, 'chelsea-1024x680.png');
spawnSync(path.join(root, 'build/native/wholetone'), [
  'resize',
  path.join(dataDir, 'skimage_chelsea.png'),
  '1024x680',
  '-o',
  big,
]);

const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const server = await startServer(0);
const origin = `http://127.0.0.1:${server.address().port}/`;
const context = await chromium.launchPersistentContext(mkdtempSync(path.join(tmp, 'profile-')), {
  executablePath: '/usr/bin/chromium',
  headless: true,
  args: CHROMIUM_ARGS,
});
const page = context.pages()[0] ?? (await context.newPage());
await page.addInitScript(() => {
  window.__longTasks = [];
  new PerformanceObserver((list) => {
    for (const e of list.getEntries()) window.__longTasks.push(e.duration);
  }).observe({ entryTypes: ['longtask'] });
});
await page.goto(origin);
await page.waitForSelector('body[data-state="done"]', { timeout: 60000 });

async function firstFrame(file) {
  const before = Number(await page.getAttribute('body', 'data-frames'));
  const t0 = await page.evaluate(() => performance.now());
  await page.setInputFiles('#file', file);
  await page.waitForFunction(
    (n) => Number(document.body.dataset.frames) > n && document.body.dataset.regions,
    before,
    { timeout: 60000 },
  );
  const t1 = Number(await page.getAttribute('body', 'data-last-frame'));
  await page.waitForSelector('body[data-state="done"]', { timeout: 60000 });
  return t1 - t0;
}
async function sliderLatency() {
  await page.evaluate(() => {
    window.__longTasks = [];
  });
  const before = Number(await page.getAttribute('body', 'data-frames'));
  const t0 = await page.evaluate(() => {
    const r = document.querySelector('[data-param="w-alike"] input[type=range]');
    r.value = String(Number(r.value) === 1 ? 1.5 : 1);
    const t = performance.now();
    r.dispatchEvent(new Event('input', { bubbles: true }));
    return t;
  });
  await page.waitForFunction((n) => Number(document.body.dataset.frames) > n, before, { timeout: 10000 });
  const t1 = Number(await page.getAttribute('body', 'data-last-frame'));
  await page.waitForSelector('body[data-state="done"]', { timeout: 60000 });
  const longest = await page.evaluate(() => Math.max(0, ...window.__longTasks));
  return { latency: t1 - t0, longest };
}

// Region-growth abstraction (GI 2020, exact: no budget) of the tiger at
// 481x321 in a worker of the page's own kind, side by side: one lane in the
// worker (growth-threads 1) vs the worker's lane workers (one per core).
async function abstractionInWorker(file) {
  const b64 = readFileSync(file).toString('base64');
  return page.evaluate(async (data) => {
    const bytes = Uint8Array.from(atob(data), (c) => c.charCodeAt(0)).buffer;
    const w = new Worker('worker/worker.js');
    let nextId = 1;
    const pending = new Map();
    const ready = new Promise((res) => pending.set(0, res));
    w.onmessage = (e) => {
      const m = e.data;
      if (m.type === 'abstractProgress' || m.type === 'progress' || m.type === 'frame') return;
      const p = pending.get(m.id);
      if (p) {
        pending.delete(m.id);
        p(m);
      }
    };
    const call = (type, fields) =>
      new Promise((res) => {
        const id = nextId++;
        pending.set(id, res);
        w.postMessage(Object.assign({ v: 1, id, type }, fields));
      });
    await ready;
    await call('load', { bytes });
    const out = {};
    for (const style of ['modal', 'rdp']) {
      for (const [name, values] of [
        ['oneLane', { 'growth-threads': 1 }],
        ['lanes', {}],
      ]) {
        const t0 = performance.now();
        const r = await call('abstract', { style, values });
        if (r.type !== 'abstracted') throw new Error(r.message);
        out[`${style} ${name}`] = {
          ms: performance.now() - t0,
          lanes: r.report.lanes,
          visited: r.report.pixelsVisited,
          png: Array.from(new Uint8Array(r.png)).reduce((h, v) => (h * 31 + v) >>> 0, 7),
        };
      }
    }
    w.terminate();
    return out;
  }, b64);
}

const results = { small: [], large: [], slider: [], longest: [] };
for (let i = 0; i < reps; ++i) {
  results.small.push(await firstFrame(path.join(dataDir, 'bsds_3096.jpg')));
  for (let k = 0; k < 3; ++k) {
    const s = await sliderLatency();
    results.slider.push(s.latency);
    results.longest.push(s.longest);
  }
  results.large.push(await firstFrame(big));
  const s = await sliderLatency();
  results.slider.push(s.latency);
  results.longest.push(s.longest);
}
const abstraction = await abstractionInWorker(path.join(dataDir, 'bsds_108005.jpg'));
for (const style of ['modal', 'rdp'])
  if (abstraction[`${style} oneLane`].png !== abstraction[`${style} lanes`].png)
    throw new Error(`lanes changed the ${style} abstraction`);
await context.close();
server.close();

const gz = (f) => gzipSync(readFileSync(path.join(root, 'web', f)), { level: 9 }).length;
const webJs = [
  'protocol.js',
  'worker/worker.js',
  'worker/lane-worker.js',
  'worker/worker-core.js',
  ...readdirSync(path.join(root, 'web/app'))
    .filter((f) => f.endsWith('.js'))
    .map((f) => `app/${f}`),
];
const size = {
  wasm: gz('engine/wholetone.wasm'),
  engineJs: gz('engine/wholetone.js'),
  pageJs: webJs.reduce((a, f) => a + gz(f), 0),
  wasmRaw: statSync(path.join(root, 'web/engine/wholetone.wasm')).size,
};
const summary = {
  'photo -> first B/W frame, 481x321 (goal < 1000 ms)': median(results.small),
  'photo -> first B/W frame, 1024x680 incl. mean shift (goal < 3000 ms)': median(results.large),
  'slider -> first updated frame (goal < 100 ms)': median(results.slider),
  'longest main-thread task while optimising (goal < 50 ms)': Math.max(...results.longest),
  'wasm + engine JS gzipped, KB (goal < 400)': (size.wasm + size.engineJs) / 1024,
  'page JS gzipped, KB': size.pageJs / 1024,
  ...Object.fromEntries(
    ['modal', 'rdp'].flatMap((st) => [
      [`abstraction ${st}, tiger 481x321, exact, 1 lane in the worker, ms`, abstraction[`${st} oneLane`].ms],
      [
        `abstraction ${st}, same, ${abstraction[`${st} lanes`].lanes} lane workers, ms`,
        abstraction[`${st} lanes`].ms,
      ],
      [
        `abstraction ${st}: speed-up from the lane workers (same PNG)`,
        abstraction[`${st} oneLane`].ms / abstraction[`${st} lanes`].ms,
      ],
    ]),
  ),
};
console.log('\nwholetone studio in Chromium (medians of', reps, 'runs)');
for (const [k, v] of Object.entries(summary)) console.log(`  ${k.padEnd(72)} ${v.toFixed(1)}`);
mkdirSync(path.join(root, 'bench-results'), { recursive: true });
writeFileSync(
  path.join(root, 'bench-results', `web-${Date.now()}.json`),
  JSON.stringify({ results, size, abstraction, summary }, null, 1),
);
