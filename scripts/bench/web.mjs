// web.mjs - the studio's speed in Debian's Chromium (a benchmark, not a test),
// measured through the page's UI as a user would meet it:
//   page opened: navigation -> the sample's first black-and-white picture
//   (from performance.timeOrigin; cold and warm);
//   small photos: photo chosen -> first black-and-white frame on screen
//   (481x321, 1024x680, mean shift included); slider change -> first updated
//   frame; the longest main-thread task while optimising; the .wasm + JS size
//   gzipped; the exact region-growth abstraction of the 481x321 tiger in one
//   lane vs the worker's lane workers (one per core), which must give the
//   same PNG.
//   phone and camera photos (issue 15, item 5), made by tests/e2e/big-photo.mjs
//   and cached under build/photos/: a 12 MP (4000x3000, EXIF orientation 6)
//   and a 40 MP (7300x5470) JPEG -> first B/W frame (decode included); the
//   slider at the 12 MP photo's working size; the 12 MP photo's SVG and PNG
//   exports, click -> download saved; the longest main-thread task while the
//   12 MP photo loads; the tab's peak memory; Cancel during a decode, a
//   segmentation and an export.
//   node scripts/bench/web.mjs [reps] [--big-reps=N] [--only=small,big,cancel] [--working-pixels=N]
// reps (default 3, or BENCH_REPS) for the small photos, --big-reps (default 3,
// or BENCH_BIG_REPS) for the big ones; --working-pixels sets the studio's
// working size (Photo › Working size) before the big photos, to find the size
// that meets the goals (the default is the registry's).
//
// How each figure is taken:
// - "first frame": from the file input's change event to the first frame the
//   page draws after the new photo's segmentation started (body data-state
//   'segmenting' then data-frames counting up; the time is data-last-frame,
//   set right after putImageData). The optimiser has converged (data-state
//   'done') before each measurement starts.
// - "slider": an input event on the w-alike slider of a converged run -> the
//   next frame drawn.
// - exports: the button's click -> Playwright's download saved to disk.
// - Cancel: clicked (in the page, as soon as the button shows in the phase
//   wanted) -> the Cancel button hidden, the status saying "Cancelled", the
//   previous photo's picture on the canvas, and the next animation frame
//   (the page answers). "engine back" goes on until the new worker has
//   re-decoded and re-segmented the previous photo (data-respawns counts up).
// - memory: the renderer process that runs the tab (the page's main thread,
//   the engine worker and its lane workers; with --disable-gpu the canvases
//   live there too): peak resident set size (VmHWM in /proc/PID/status, reset
//   with clear_refs at each phase, Linux only); the page's JS heap (CDP
//   Performance.getMetrics JSHeapUsedSize, sampled every 200 ms) and its
//   ArrayBuffer backing stores (Runtime.getHeapUsage); the engine worker's
//   JS heap (Runtime.getHeapUsage in the worker's CDP target, sampled too).
//   The worker's WebAssembly memory is in the renderer's RSS only: it is
//   outside the JS heap, and Runtime.queryObjects, which would find it,
//   crashed the renderer. performance.measureUserAgentSpecificMemory needs a
//   cross-origin-isolated page, which the studio is not.
import { chromium } from 'playwright-core';
import {
  mkdtempSync,
  readFileSync,
  readdirSync,
  statSync,
  writeFileSync,
  mkdirSync,
  existsSync,
} from 'node:fs';
import { spawnSync } from 'node:child_process';
import { gzipSync } from 'node:zlib';
import { tmpdir, loadavg } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { startServer } from '../serve.mjs';
import { CHROMIUM_ARGS } from '../../tests/e2e/support.mjs';
import { bigJpeg } from '../../tests/e2e/big-photo.mjs';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const dataDir = path.resolve(root, '../shared/data');
const flags = Object.fromEntries(
  process.argv
    .slice(2)
    .filter((a) => a.startsWith('--'))
    .map((a) => a.slice(2).split('=')),
);
const positional = process.argv.slice(2).filter((a) => !a.startsWith('--'));
const reps = Number(positional[0] || process.env.BENCH_REPS || 3);
const bigReps = Number(flags['big-reps'] || process.env.BENCH_BIG_REPS || 3);
// Parts: small (the old lines), big (12 and 40 MP: frames, slider, exports),
// cancel; --only=big,cancel runs those.
const only = (flags.only || 'small,big,cancel').split(',');
const wants = (part) => only.includes(part);
const progress = (what) =>
  process.stderr.write(`web bench: ${what} (${((Date.now() - t0Bench) / 1000).toFixed(0)} s)\n`);
const workingPixels = flags['working-pixels'] ? Number(flags['working-pixels']) : null;
const PHOTO_12MP = { width: 4000, height: 3000, orientation: 6 };
// 7300x5480 would be 40,004,000 pixels, above the default max-pixels
// (40,000,000): the studio refuses it. 7300x5470 (39.9 MP) is the largest
// photo of that width it accepts.
const PHOTO_40MP = { width: 7300, height: 5470, orientation: 1 };

const tmp = mkdtempSync(path.join(tmpdir(), 'wt-webbench-'));
const median = (xs) => {
  const s = xs.filter((x) => Number.isFinite(x)).sort((a, b) => a - b);
  if (!s.length) return null;
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};
const max = (xs) => (xs.filter(Number.isFinite).length ? Math.max(...xs.filter(Number.isFinite)) : null);
const loadStart = loadavg();
const t0Bench = Date.now();

const server = await startServer(0);
const origin = `http://127.0.0.1:${server.address().port}/`;
const profile = mkdtempSync(path.join(tmp, 'profile-'));
const context = await chromium.launchPersistentContext(profile, {
  executablePath: '/usr/bin/chromium',
  headless: true,
  acceptDownloads: true,
  args: CHROMIUM_ARGS,
});
const page = context.pages()[0] ?? (await context.newPage());
const problems = [];
page.on('pageerror', (e) => problems.push(`pageerror: ${e.message}`));
page.on('crash', () => problems.push('the page crashed'));
// In the page: long tasks, the moment a file is chosen, every frame drawn
// (with the canvas size) and every data-state / data-respawns change, from
// the body's data-* attributes that web/app/main.js sets.
await page.addInitScript(() => {
  window.__longTasks = [];
  window.__frames = [];
  window.__states = [];
  window.__respawns = [];
  window.__chosenAt = null;
  new PerformanceObserver((list) => {
    for (const e of list.getEntries()) window.__longTasks.push({ start: e.startTime, duration: e.duration });
  }).observe({ entryTypes: ['longtask'] });
  document.addEventListener(
    'change',
    (e) => {
      if (e.target && e.target.id === 'file') window.__chosenAt = performance.now();
    },
    true,
  );
  document.addEventListener('DOMContentLoaded', () => {
    const body = document.body,
      view = document.getElementById('view');
    new MutationObserver((records) => {
      for (const r of records) {
        const now = performance.now();
        if (r.attributeName === 'data-frames')
          window.__frames.push({ t: Number(body.dataset.lastFrame), w: view.width, h: view.height });
        else if (r.attributeName === 'data-state')
          window.__states.push({ t: now, state: body.dataset.state });
        else if (r.attributeName === 'data-respawns') window.__respawns.push(now);
      }
    }).observe(body, { attributes: true, attributeFilter: ['data-frames', 'data-state', 'data-respawns'] });
  });
});
// Navigation -> the first black-and-white picture on screen (issue 20): the
// first frame's data-last-frame is performance.now(), whose origin
// (performance.timeOrigin) is the navigation's start, so the figure covers
// the HTML, the scripts, the worker and its wasm, fetching and decoding the
// sample and segmenting it. The first load is cold (a new profile); the
// reloads below, after emptying the page's storage (so the sample opens as
// on a first visit, not the stored photo), are warm (the HTTP cache).
const firstPicture = async () =>
  (
    await page.waitForFunction(() => (window.__frames.length ? window.__frames[0].t : null), null, {
      timeout: 60000,
      polling: 20,
    })
  ).jsonValue();
const navigation = { cold: null, warm: [], stages: [] };
// The first time each start-up stage was reached (main.js's performance marks), ms from navigation.
const stages = () =>
  page.evaluate(() => {
    const first = (n) => performance.getEntriesByName(n)[0]?.startTime;
    const t = (n) => (first(n) === undefined ? '?' : first(n).toFixed(0));
    return `main.js ${t('wt:main')}, stored photo read ${t('wt:stored-read')}, sample fetched ${t('wt:sample-fetched')}, head start sent ${t('wt:head-start')}, engine ready ${t('wt:engine-ready')}, photo read ${t('wt:photo-read')}, decoded ${t('wt:photo-decoded')}, segmented ${t('wt:segmented')}`;
  });
await page.goto(origin);
navigation.cold = await firstPicture();
navigation.stages.push(`cold: ${await stages()}, first picture ${navigation.cold.toFixed(0)}`);
const waitDone = (timeout = 180000) => page.waitForSelector('body[data-state="done"]', { timeout });
await waitDone(60000);
for (let i = 0; i < reps; ++i) {
  await page.evaluate(async () => {
    localStorage.clear();
    await new Promise((resolve) => {
      const r = indexedDB.deleteDatabase('wholetone');
      r.onsuccess = r.onerror = r.onblocked = resolve;
    });
  });
  await page.reload();
  navigation.warm.push(await firstPicture());
  navigation.stages.push(`warm: ${await stages()}, first picture ${navigation.warm.at(-1).toFixed(0)}`);
  await waitDone(60000);
}

// ---- memory: the tab's renderer process, the page's and the worker's JS heaps ----
const cdp = await context.newCDPSession(page);
await cdp.send('Performance.enable');
// The page's workers as CDP targets (non-flattened: messages go through
// Target.sendMessageToTarget), to read the engine worker's JS heap.
const workerTargets = new Map(); // sessionId -> url
const pendingTarget = new Map();
let targetMsgId = 1;
cdp.on('Target.attachedToTarget', (e) => workerTargets.set(e.sessionId, e.targetInfo.url));
cdp.on('Target.detachedFromTarget', (e) => workerTargets.delete(e.sessionId));
cdp.on('Target.receivedMessageFromTarget', (e) => {
  const m = JSON.parse(e.message);
  if (m.id && pendingTarget.has(m.id)) {
    pendingTarget.get(m.id)(m);
    pendingTarget.delete(m.id);
  }
});
await cdp.send('Target.setAutoAttach', { autoAttach: true, waitForDebuggerOnStart: false, flatten: false });
function sendToTarget(sessionId, method, params = {}) {
  return new Promise((resolve) => {
    const id = targetMsgId++;
    const timer = setTimeout(() => {
      pendingTarget.delete(id);
      resolve({ error: 'timeout' });
    }, 10000);
    pendingTarget.set(id, (m) => {
      clearTimeout(timer);
      resolve(m);
    });
    cdp
      .send('Target.sendMessageToTarget', { sessionId, message: JSON.stringify({ id, method, params }) })
      .catch(() => resolve({ error: 'gone' }));
  });
}
// The renderer process of the tab: among this profile's renderers (not the
// browser's own WebUI), the one that has used the most CPU (it runs the page
// and the engine worker).
function procStatus(pid) {
  try {
    const st = readFileSync(`/proc/${pid}/status`, 'utf8');
    const kb = (k) => Number(new RegExp(`${k}:\\s+(\\d+)`).exec(st)?.[1] || 0) * 1024;
    return { rss: kb('VmRSS'), hwm: kb('VmHWM') };
  } catch {
    return null;
  }
}
function tabRenderer() {
  if (!existsSync('/proc/self/status')) return null;
  let best = null;
  for (const pid of readdirSync('/proc').filter((d) => /^\d+$/.test(d))) {
    try {
      const cmd = readFileSync(`/proc/${pid}/cmdline`, 'utf8');
      if (!cmd.includes('--type=renderer') || !cmd.includes(profile) || cmd.includes('--top-chrome-webui'))
        continue;
      const stat = readFileSync(`/proc/${pid}/stat`, 'utf8').split(') ')[1].split(' ');
      const cpu = Number(stat[11]) + Number(stat[12]);
      if (!best || cpu > best.cpu) best = { pid, cpu };
    } catch {
      /* gone meanwhile */
    }
  }
  return best?.pid ?? null;
}
let rendererPid = tabRenderer();
const memory = {}; // phase -> {rendererPeak, jsHeapPeak, backingStorePeak, workerHeapPeak} (bytes)
let phase = null;
function startPhase(name) {
  phase = name;
  memory[name] = { rendererPeak: 0, jsHeapPeak: 0, backingStorePeak: 0, workerHeapPeak: 0 };
  rendererPid = tabRenderer() ?? rendererPid;
  try {
    if (rendererPid) writeFileSync(`/proc/${rendererPid}/clear_refs`, '5'); // VmHWM := VmRSS
  } catch {
    /* not allowed: the samples below still give a peak */
  }
}
async function endPhase() {
  const m = memory[phase];
  await sampleMemory();
  const s = rendererPid && procStatus(rendererPid);
  if (s) m.rendererPeak = Math.max(m.rendererPeak, s.hwm);
  phase = null;
}
let sampling = false;
async function sampleMemory() {
  if (!phase || sampling) return;
  sampling = true;
  try {
    const m = memory[phase];
    const s = rendererPid && procStatus(rendererPid);
    if (s) m.rendererPeak = Math.max(m.rendererPeak, s.rss, s.hwm);
    const metrics = (await cdp.send('Performance.getMetrics')).metrics;
    const heap = metrics.find((x) => x.name === 'JSHeapUsedSize')?.value || 0;
    m.jsHeapPeak = Math.max(m.jsHeapPeak, heap);
    const usage = await cdp.send('Runtime.getHeapUsage');
    m.backingStorePeak = Math.max(m.backingStorePeak, usage.backingStorageSize || 0);
    for (const [sid, url] of workerTargets) {
      if (!/worker\/worker\.js/.test(url)) continue;
      const w = await sendToTarget(sid, 'Runtime.getHeapUsage');
      m.workerHeapPeak = Math.max(m.workerHeapPeak, w.result?.usedSize || 0);
    }
  } catch {
    /* the page is busy navigating or closing */
  } finally {
    sampling = false;
  }
}
const sampler = setInterval(sampleMemory, 200);

// ---- helpers through the page's UI ----
// The file input, emptied first: choosing the file it already holds (e.g.
// the photo whose opening was just cancelled) fires no change event.
async function chooseFile(file) {
  await page.$eval('#file', (input) => {
    input.value = '';
  });
  await page.setInputFiles('#file', file);
}
// Opens a photo with the file input and returns the ms from the change event
// to the first frame of its new segmentation, the working size that frame
// has, and the longest main-thread task from the change to convergence.
async function openPhoto(file, { wait = true } = {}) {
  await page.evaluate(() => {
    window.__frames = [];
    window.__states = [];
    window.__longTasks = [];
    window.__chosenAt = null;
  });
  await chooseFile(file);
  const first = await page.waitForFunction(
    () => {
      const seg = window.__states.find((s) => s.state === 'segmenting' && s.t >= window.__chosenAt);
      const f = seg && window.__frames.find((fr) => fr.t >= seg.t);
      return f ? { ms: f.t - window.__chosenAt, w: f.w, h: f.h, at: f.t } : null;
    },
    null,
    { timeout: 180000, polling: 50 },
  );
  const r = await first.jsonValue();
  if (wait) await waitDone();
  r.longestTask = await page.evaluate(
    (from) => Math.max(0, ...window.__longTasks.filter((e) => e.start >= from).map((e) => e.duration)),
    r.at - r.ms,
  );
  r.status = await page.textContent('#status');
  return r;
}
// An input event on the w-alike slider of a converged run -> the next frame.
async function sliderLatency() {
  await page.evaluate(() => {
    window.__longTasks = [];
    window.__frames = [];
  });
  const t0 = await page.evaluate(() => {
    const r = document.querySelector('[data-param="w-alike"] input[type=range]');
    r.value = String(Number(r.value) === 1 ? 1.5 : 1);
    const t = performance.now();
    r.dispatchEvent(new Event('input', { bubbles: true }));
    window.__sliderAt = t;
    return t;
  });
  const first = await page.waitForFunction((t) => window.__frames.find((f) => f.t > t)?.t ?? null, t0, {
    timeout: 10000,
    polling: 20,
  });
  const t1 = await first.jsonValue();
  await waitDone();
  const longest = await page.evaluate(() => Math.max(0, ...window.__longTasks.map((e) => e.duration)));
  return { latency: t1 - t0, longest };
}
// Click -> the download saved; checks the full size.
async function exportOnce(format, expect) {
  const t0 = Date.now();
  const [dl] = await Promise.all([
    page.waitForEvent('download', { timeout: 180000 }),
    page.evaluate((id) => document.getElementById(id).click(), `export-${format}`),
  ]);
  const file = await dl.path();
  const ms = Date.now() - t0;
  const buf = readFileSync(file);
  let size;
  if (format === 'png') size = `${buf.readUInt32BE(16)}x${buf.readUInt32BE(20)}`;
  else {
    const m = /viewBox="0 0 ([\d.]+) ([\d.]+)"/.exec(buf.subarray(0, 4096).toString('utf8'));
    size = m ? `${m[1]}x${m[2]}` : '?';
  }
  if (expect && !expect.includes(size))
    problems.push(`${format} export is ${size}, not ${expect.join(' or ')}`);
  return { ms, bytes: buf.length, size };
}
// Clicks Cancel as soon as it shows during `when` ('decode' | 'segment' |
// 'export') of the action started by `start`; returns the ms to a stopped,
// answering page with the previous picture, and to the engine restored.
async function cancelDuring(when, start) {
  const respawnsBefore = Number((await page.getAttribute('body', 'data-respawns')) || 0);
  await page.evaluate((when) => {
    const cancel = document.getElementById('cancel'),
      status = document.getElementById('status'),
      view = document.getElementById('view');
    const prev = { w: view.width, h: view.height };
    const inPhase = () => {
      const text = status.textContent,
        st = document.body.dataset.state;
      if (when === 'decode') return /^Decoding /.test(text) && st !== 'segmenting';
      if (when === 'segment') return st === 'segmenting' && /Segmenting/.test(text);
      return /^(Rendering the PNG|Tracing the SVG)/.test(text);
    };
    window.__cancel = null;
    window.__cancelTrace = [];
    const obs = new MutationObserver(() => {
      const tr = [
        Math.round(performance.now()),
        cancel.hidden,
        document.body.dataset.state,
        status.textContent,
      ];
      window.__cancelTrace.push(tr.join(' | ').slice(0, 120));
      if (cancel.hidden || !inPhase()) return;
      obs.disconnect();
      const seen = `${document.body.dataset.state}: ${status.textContent}`;
      const t0 = performance.now();
      cancel.click();
      const check = () => {
        if (
          cancel.hidden &&
          /Cancelled/.test(status.textContent) &&
          view.width === prev.w &&
          view.height === prev.h
        )
          window.__cancel = { ms: performance.now() - t0, at: t0, seen };
        else requestAnimationFrame(check);
      };
      requestAnimationFrame(check);
    });
    obs.observe(cancel, { attributes: true, attributeFilter: ['hidden'] });
    obs.observe(status, { childList: true, characterData: true, subtree: true });
    obs.observe(document.body, { attributes: true, attributeFilter: ['data-state'] });
  }, when);
  await start();
  let r;
  try {
    r = await (
      await page.waitForFunction(() => window.__cancel, null, { timeout: 60000, polling: 50 })
    ).jsonValue();
  } catch {
    const trace = await page.evaluate(() => window.__cancelTrace.slice(-12));
    await waitDone();
    return { ms: null, restoredMs: null, seen: `Cancel never showed during the ${when}`, trace };
  }
  await page.waitForFunction((n) => Number(document.body.dataset.respawns || 0) > n, respawnsBefore, {
    timeout: 180000,
  });
  const respawnAt = await page.evaluate(() => window.__respawns[window.__respawns.length - 1]);
  r.restoredMs = respawnAt - r.at;
  // The restored run has converged (data-state may still say 'done' from
  // before the cancel: wait for a 'done' after the restore).
  await page.waitForFunction((t) => window.__states.some((s) => s.t > t && s.state === 'done'), r.at, {
    timeout: 180000,
  });
  return r;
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

// ---- the small photos (the old lines) ----
const rows = []; // {name, value, unit, goal?: number (an upper bound)}
const row = (name, value, unit, goal) => rows.push({ name, value, unit, goal });
row('navigation -> first B/W picture, sample 451x300 (cold, new profile)', navigation.cold, 'ms', 1000);
row(`navigation -> first B/W picture, sample (warm, median of ${reps})`, median(navigation.warm), 'ms', 1000);
const results = { small: [], large: [], slider: [], longest: [] };
let abstraction = null;
if (wants('small')) {
  startPhase('small photos');
  progress('small photos and the abstraction');
  const big = path.join(tmp, 'chelsea-1024x680.png');
  spawnSync(path.join(root, 'build/native/wholetone'), [
    'resize',
    path.join(dataDir, 'skimage_chelsea.png'),
    '1024x680',
    '-o',
    big,
  ]);
  for (let i = 0; i < reps; ++i) {
    results.small.push((await openPhoto(path.join(dataDir, 'bsds_3096.jpg'))).ms);
    for (let k = 0; k < 3; ++k) {
      const s = await sliderLatency();
      results.slider.push(s.latency);
      results.longest.push(s.longest);
    }
    results.large.push((await openPhoto(big)).ms);
    const s = await sliderLatency();
    results.slider.push(s.latency);
    results.longest.push(s.longest);
  }
  abstraction = await abstractionInWorker(path.join(dataDir, 'bsds_108005.jpg'));
  for (const style of ['modal', 'rdp'])
    if (abstraction[`${style} oneLane`].png !== abstraction[`${style} lanes`].png)
      throw new Error(`lanes changed the ${style} abstraction`);
  await endPhase();
  row('photo -> first B/W frame, 481x321', median(results.small), 'ms', 1000);
  row('photo -> first B/W frame, 1024x680 incl. mean shift', median(results.large), 'ms', 3000);
  row('slider -> first updated frame (small photos)', median(results.slider), 'ms', 100);
  row('longest main-thread task while optimising (small photos)', max(results.longest), 'ms', 50);
}

// ---- phone and camera photos (issue 15, item 5) ----
const bigResults = {
  first12: [],
  first40: [],
  slider12: [],
  sliderLongest12: [],
  longestLoad12: [],
  svg: [],
  png: [],
  cancel: { decode: [], segment: [], export: [] },
};
let working12 = null,
  working40 = null;
if (wants('big') || wants('cancel')) {
  // The photos, made on a blank page (the studio's CSP refuses the data:
  // URL big-photo.mjs fetches) and cached under build/photos/.
  const maker = await context.newPage();
  const photo12 = (await bigJpeg(maker, PHOTO_12MP)).file;
  const photo40 = (await bigJpeg(maker, PHOTO_40MP)).file;
  await maker.close();
  if (workingPixels) {
    const n = Number((await page.getAttribute('body', 'data-segmentations')) || 0);
    await page.fill('[data-param="working-pixels"] input[type=number]', String(workingPixels));
    await page.dispatchEvent('[data-param="working-pixels"] input[type=number]', 'change');
    await page.waitForFunction((n) => Number(document.body.dataset.segmentations) > n, n, { timeout: 60000 });
    await waitDone();
  }
  const displayed12 = [
    `${PHOTO_12MP.height}x${PHOTO_12MP.width}`,
    `${PHOTO_12MP.width}x${PHOTO_12MP.height}`,
  ];

  if (wants('big')) {
    startPhase('12 MP');
    progress('12 MP photo: first frames, slider, exports');
    for (let i = 0; i < bigReps; ++i) {
      const r = await openPhoto(photo12);
      bigResults.first12.push(r.ms);
      bigResults.longestLoad12.push(r.longestTask);
      working12 = `${r.w}x${r.h}`;
      for (let k = 0; k < 3; ++k) {
        const s = await sliderLatency();
        bigResults.slider12.push(s.latency);
        bigResults.sliderLongest12.push(s.longest);
      }
    }
    for (let i = 0; i < bigReps; ++i) {
      bigResults.svg.push(await exportOnce('svg', displayed12));
      bigResults.png.push(await exportOnce('png', displayed12));
    }
    await endPhase();

    startPhase('40 MP');
    progress('40 MP photo: first frames');
    for (let i = 0; i < bigReps; ++i) {
      const r = await openPhoto(photo40);
      bigResults.first40.push(r.ms);
      working40 = `${r.w}x${r.h}`;
    }
    await endPhase();

    const ms = (xs) => median(xs.map((x) => x.ms));
    row(
      `12 MP JPEG (4000x3000, EXIF 6) -> first B/W frame at ${working12}`,
      median(bigResults.first12),
      'ms',
      1500,
    );
    row('  ... the first 12 MP photo opened in the tab (cold)', bigResults.first12[0], 'ms');
    row(`40 MP JPEG (7300x5470) -> first B/W frame at ${working40}`, median(bigResults.first40), 'ms', 3000);
    row('  ... the first 40 MP photo opened in the tab (cold)', bigResults.first40[0], 'ms');
    row(`slider -> updated frame at ${working12} (12 MP photo)`, median(bigResults.slider12), 'ms', 100);
    row('longest main-thread task while the slider runs (12 MP)', max(bigResults.sliderLongest12), 'ms', 50);
    row(
      'longest main-thread task while a 12 MP photo loads (to convergence)',
      max(bigResults.longestLoad12),
      'ms',
      50,
    );
    row(
      `SVG export, 12 MP at full size (${bigResults.svg[0].size}), click -> saved`,
      ms(bigResults.svg),
      'ms',
      2000,
    );
    row(
      `PNG export, 12 MP at full size (${bigResults.png[0].size}), click -> saved`,
      ms(bigResults.png),
      'ms',
      3000,
    );
  }

  if (wants('cancel')) {
    // Cancel, with the 12 MP photo as the previous one (restored after each;
    // opened again if a 40 MP photo was adopted because Cancel never showed).
    startPhase('cancel');
    progress('Cancel during a decode, a segmentation and an export');
    await openPhoto(photo12);
    const open40 = () => chooseFile(photo40);
    const again12 = async (r) => {
      if (r.ms === null && !/4000/.test(await page.textContent('#status'))) await openPhoto(photo12);
      return r;
    };
    for (let i = 0; i < bigReps; ++i) {
      bigResults.cancel.decode.push(await again12(await cancelDuring('decode', open40)));
      bigResults.cancel.segment.push(await again12(await cancelDuring('segment', open40)));
      bigResults.cancel.export.push(
        await again12(
          await cancelDuring('export', () =>
            page.evaluate(() => document.getElementById('export-png').click()),
          ),
        ),
      );
    }
    await endPhase();
    for (const [when, label] of [
      ['decode', 'during the 40 MP decode'],
      ['segment', 'during the 40 MP segmentation'],
      ['export', 'during the 12 MP PNG export'],
    ]) {
      const xs = bigResults.cancel[when];
      row(
        `Cancel ${label} -> stopped, previous picture, page answers (max)`,
        max(xs.map((x) => x.ms)),
        'ms',
        1000,
      );
      row(
        `  ... -> engine back with the previous 12 MP photo (median)`,
        median(xs.map((x) => x.restoredMs)),
        'ms',
      );
    }
  }
}
clearInterval(sampler);

// Sizes of what the page downloads.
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
const MB = 1024 * 1024;
for (const [name, m] of Object.entries(memory)) {
  if (name === 'small photos' && Object.keys(memory).length > 1) continue; // the big photos' peaks matter
  row(`memory, ${name}: tab's renderer process, peak RSS`, m.rendererPeak / MB, 'MB');
  row(
    `memory, ${name}: page JS heap, peak (+ ArrayBuffers ${(m.backingStorePeak / MB).toFixed(0)} MB)`,
    m.jsHeapPeak / MB,
    'MB',
  );
  row(`memory, ${name}: engine worker JS heap, peak (wasm memory not included)`, m.workerHeapPeak / MB, 'MB');
}
row('wasm + engine JS gzipped', (size.wasm + size.engineJs) / 1024, 'KB', 400);
row('page JS gzipped', size.pageJs / 1024, 'KB');
if (abstraction) {
  for (const st of ['modal', 'rdp']) {
    row(
      `abstraction ${st}, tiger 481x321, exact, 1 lane in the worker`,
      abstraction[`${st} oneLane`].ms,
      'ms',
    );
    row(
      `abstraction ${st}, same, ${abstraction[`${st} lanes`].lanes} lane workers`,
      abstraction[`${st} lanes`].ms,
      'ms',
    );
    row(
      `abstraction ${st}: speed-up from the lane workers (same PNG)`,
      abstraction[`${st} oneLane`].ms / abstraction[`${st} lanes`].ms,
      'x',
    );
  }
}
await context.close();
server.close();

const loadEnd = loadavg();
const la = (l) => l.map((x) => x.toFixed(2)).join(' ');
console.log(
  `\nwholetone studio in Chromium: medians of ${reps} runs (small photos), ${bigReps} (big photos)` +
    (workingPixels ? `, working-pixels ${workingPixels}` : '') +
    `; load average ${la(loadStart)} at the start, ${la(loadEnd)} at the end (2 cores); ` +
    `${((Date.now() - t0Bench) / 1000).toFixed(0)} s`,
);
console.log(`  ${'measurement'.padEnd(84)} ${'value'.padStart(9)}      ${'goal'.padEnd(9)} verdict`);
for (const r of rows) {
  const v = r.value === null || r.value === undefined ? '-' : r.value.toFixed(r.unit === 'x' ? 2 : 1);
  const goal = r.goal !== undefined ? `< ${r.goal}` : '';
  const verdict =
    r.goal === undefined ? '' : r.value === null ? 'not measured' : r.value < r.goal ? 'met' : 'MISSED';
  console.log(`  ${r.name.padEnd(84)} ${v.padStart(9)} ${r.unit.padEnd(4)} ${goal.padEnd(9)} ${verdict}`);
}
for (const when of Object.keys(bigResults.cancel))
  for (const c of bigResults.cancel[when])
    if (c.ms === null)
      console.log(`  note: cancel ${when}: ${c.seen}\n    ${(c.trace || []).join('\n    ')}`);
const problemCounts = new Map();
for (const p of problems) problemCounts.set(p, (problemCounts.get(p) || 0) + 1);
for (const [p, n] of problemCounts) console.log(`  problem${n > 1 ? ` (${n} times)` : ''}: ${p}`);
for (const line of navigation.stages) console.log(`  start-up (ms from navigation): ${line}`);
mkdirSync(path.join(root, 'bench-results'), { recursive: true });
const out = path.join(root, 'bench-results', `web-${Date.now()}.json`);
writeFileSync(
  out,
  JSON.stringify(
    {
      date: new Date().toISOString(),
      reps,
      bigReps,
      workingPixels,
      loadAverage: { start: loadStart, end: loadEnd },
      results,
      big: bigResults,
      memory,
      size,
      abstraction,
      rows,
      summary: Object.fromEntries(
        rows.map((r) => [
          `${r.name}${r.goal !== undefined ? ` (goal < ${r.goal} ${r.unit})` : ''}, ${r.unit}`,
          r.value,
        ]),
      ),
      problems,
    },
    null,
    1,
  ),
);
console.log(`\nwrote ${path.relative(root, out)}`);
