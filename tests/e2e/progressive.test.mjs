// Progressive region abstraction in the studio (issue 16; web/app/abstract-mode.js,
// the worker's abstractPicture events): the first picture soon after the request
// (481x321 under 0.3 s, 1024x680 under 1 s), labelled "preview k of n", replaced by
// better ones and finally by the exact picture (byte for byte the node module's),
// a parameter change during a run restarting from the first stage, in Chromium.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { loadavg, tmpdir } from 'node:os';
import { openApp } from './support.mjs';
import { dataDir, root, loadModule, runCli } from '../node/support.mjs';

const M = await loadModule();

async function canvasPixels(page, selector) {
  const b64 = await page.$eval(selector, (c) => {
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let bin = '';
    for (let i = 0; i < d.length; i += 0x8000)
      bin += String.fromCharCode.apply(null, d.subarray(i, i + 0x8000));
    return btoa(bin);
  });
  return new Uint8Array(Buffer.from(b64, 'base64'));
}

// Opens `file`, switches to abstraction mode and waits for the first picture.
async function firstPicture(page, file, width) {
  await page.waitForSelector('[data-param="method"]', { state: 'attached' }); // the registry's controls are built
  await page.setInputFiles('#file', file);
  await page.waitForFunction((w) => document.getElementById('view').width === w, width, { timeout: 60000 });
  // The thresholding of the new photo first (the worker does one thing at a time).
  await page.waitForSelector('body[data-state="done"]', { timeout: 120000 });
  await page.check('input[name=mode][value=abstract]');
  await page.waitForFunction(() => document.body.dataset.abstractStage === 'preview 1 of 4', null, {
    timeout: 30000,
  });
  return Number(await page.getAttribute('body', 'data-abstract-first-picture-ms'));
}

test('progressive: previews labelled in order, a change restarts, the exact picture last', async (t) => {
  const photo = dataDir ? path.join(dataDir, 'bsds_108005.jpg') : path.join(root, 'web/samples/chelsea.png');
  const W = dataDir ? 481 : 451;
  const { page, problems } = await openApp(t);
  // Every label the page shows, in order.
  await page.evaluate(() => {
    window.__stages = [];
    new MutationObserver(() => {
      const s = document.body.dataset.abstractStage;
      if (s && window.__stages.at(-1) !== s) window.__stages.push(s);
    }).observe(document.body, { attributes: true, attributeFilter: ['data-abstract-stage'] });
  });
  const ms = await firstPicture(page, photo, W);
  const load = loadavg()[0];
  t.diagnostic(`first picture at ${W} px wide: ${ms} ms after the request (load average ${load.toFixed(2)})`);
  // The goal (< 0.3 s on this 2-core machine) is measured by the benchmark,
  // not asserted here: a test's wall clock stretches with whatever else runs.
  // The bound below only catches a first picture that waits for the exact run
  // (about 10 s on this photo).
  assert.ok(ms < 1500, `first picture after ${ms} ms (goal < 300 ms; load average ${load.toFixed(2)})`);
  assert.match(await page.textContent('#abstract-stage'), /preview 1 of 4/);
  // A change during the run: it restarts from the first stage at once.
  await page.waitForFunction(() => document.body.dataset.abstractStage === 'preview 2 of 4', null, {
    timeout: 30000,
  });
  await page.fill('#abstract-controls [data-param=hops] input[type=number]', '6');
  await page.dispatchEvent('#abstract-controls [data-param=hops] input[type=number]', 'change');
  await page.waitForFunction(
    () => window.__stages.lastIndexOf('preview 1 of 4') > window.__stages.indexOf('preview 2 of 4'),
    null,
    { timeout: 5000 },
  );
  // Then every stage in order, ending with the exact picture.
  await page.waitForFunction(() => document.body.dataset.abstractState === 'done', null, { timeout: 180000 });
  const seq = await page.evaluate(() => window.__stages);
  const tail = seq.slice(seq.lastIndexOf('preview 1 of 4'));
  assert.deepEqual(tail, ['preview 1 of 4', 'preview 2 of 4', 'preview 3 of 4', 'exact'], seq.join(' | '));
  assert.match(await page.textContent('#abstract-stage'), /exact/);
  const shown = await canvasPixels(page, '#view');
  const exact = M.abstract(readFileSync(photo), 'modal', { hops: 6 });
  assert.equal(shown.length, exact.pixels.length);
  assert.ok(Buffer.from(shown).equals(Buffer.from(exact.pixels)), 'the exact picture, byte for byte');
  assert.deepEqual(problems, []);
});

test('progressive: the first picture of a 1024x680 photo under 1 s', async (t) => {
  const dir = mkdtempSync(path.join(tmpdir(), 'wt-prog-'));
  t.after(() => rmSync(dir, { recursive: true, force: true }));
  const src = dataDir ? path.join(dataDir, 'bsds_108005.jpg') : path.join(root, 'web/samples/chelsea.png');
  const big = path.join(dir, 'photo-1024x680.png');
  const r = runCli('native', ['resize', src, '1024x680', '-o', big]);
  assert.equal(r.status, 0, String(r.stderr));
  const { page, problems } = await openApp(t);
  const ms = await firstPicture(page, big, 1024);
  t.diagnostic(`first picture at 1024x680: ${ms} ms after the request`);
  assert.ok(ms < 1000, `first picture after ${ms} ms (goal < 1 s)`);
  // Cancel stops every stage within a second.
  const t0 = Date.now();
  await page.click('#abstract-cancel');
  await page.waitForFunction(() => document.body.dataset.abstractState === 'cancelled', null, {
    timeout: 5000,
  });
  const cancelMs = Date.now() - t0;
  t.diagnostic(`cancelled in ${cancelMs} ms`);
  assert.ok(cancelMs < 1000, `cancel took ${cancelMs} ms`);
  // A reload does not start the cancelled run again (issue 21): the restored
  // photo waits, the page says why, and Run starts it.
  await page.waitForFunction(
    () => document.body.dataset.state === 'done' || document.body.dataset.state === 'paused',
    null,
    {
      timeout: 30000,
    },
  );
  await page.reload();
  await page.waitForFunction(() => document.body.dataset.abstractState === 'cancelled', null, {
    timeout: 30000,
  });
  await page.waitForTimeout(1000);
  assert.equal(await page.getAttribute('body', 'data-abstract-state'), 'cancelled');
  assert.equal(await page.getAttribute('body', 'data-abstract-previews'), null, 'no run started');
  assert.match(await page.textContent('#abstract-status'), /cancelled before the page was reloaded/);
  assert.equal(await page.$eval('#view', (c) => c.width), 1024, 'the restored photo is shown');
  await page.click('#abstract-run');
  await page.waitForFunction(() => Number(document.body.dataset.abstractPreviews || 0) >= 1, null, {
    timeout: 10000,
  });
  await page.click('#abstract-cancel');
  await page.waitForFunction(() => document.body.dataset.abstractState === 'cancelled', null, {
    timeout: 5000,
  });
  assert.deepEqual(problems, []);
});

test('progressive: the API calls onPicture per stage; the element draws each picture', async (t) => {
  // Served from the project root, so the element can take tests/data/small.png by URL.
  const { page, problems } = await openApp(t, '/web/embed-example.html', { root });
  const small = readFileSync(path.join(root, 'tests/data/small.png')).toString('base64');
  const r = await page.evaluate(async (b64) => {
    const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
    const { createWholetone } = await import('/web/lib/wholetone.mjs');
    const wt = createWholetone();
    await wt.load(bytes);
    const seen = [];
    const res = await wt.abstract({
      style: 'bw',
      onPicture: (p) => seen.push([p.stage, p.of, p.exact, p.width]),
    });
    // A second call supersedes a running one: the first rejects, marked.
    const first = wt.abstract({ style: 'modal' });
    const second = wt.abstract({ style: 'modal', values: { hops: 8 } });
    const superseded = await first.then(
      () => false,
      (e) => e.superseded === true,
    );
    const last = await second;
    wt.terminate();
    // The element: mode="abstract" draws every picture as it comes.
    const el = document.createElement('wholetone-image');
    const pictures = [];
    el.addEventListener('wholetone-picture', (e) =>
      pictures.push([e.detail.stage, e.detail.of, e.detail.exact]),
    );
    const done = new Promise((resolve) => el.addEventListener('wholetone-done', (e) => resolve(e.detail)));
    el.setAttribute('mode', 'abstract');
    el.setAttribute('src', '/tests/data/small.png');
    document.body.append(el);
    const detail = await done;
    const c = el.canvas;
    const px = Array.from(c.getContext('2d').getImageData(0, 0, c.width, c.height).data);
    return {
      seen,
      bw: Array.from(res.image.data),
      superseded,
      lastStages: last.report.stages.length,
      pictures,
      stages: detail.stages.length,
      px,
    };
  }, small);
  assert.deepEqual(r.seen, [
    [1, 4, false, 64],
    [2, 4, false, 64],
    [3, 4, false, 64],
    [4, 4, true, 64],
  ]);
  const smallBytes = readFileSync(path.join(root, 'tests/data/small.png'));
  assert.deepEqual(Uint8Array.from(r.bw), M.abstract(smallBytes, 'bw', {}).pixels);
  assert.equal(r.superseded, true);
  assert.equal(r.lastStages, 4);
  assert.deepEqual(r.pictures, [
    [1, 4, false],
    [2, 4, false],
    [3, 4, false],
    [4, 4, true],
  ]);
  assert.equal(r.stages, 4);
  assert.deepEqual(Uint8Array.from(r.px), M.abstract(smallBytes, 'modal', {}).pixels);
  assert.deepEqual(problems, []);
});

test("lanes: --method regiongrowth as the segmenter grows in the lane workers, with the CLI's regions", async (t) => {
  const { page, problems } = await openApp(t);
  await page.waitForSelector('[data-param="method"]', { state: 'attached' });
  await page.setInputFiles('#file', path.join(root, 'tests/data/small.png'));
  await page.waitForFunction(() => document.getElementById('view').width === 64);
  await page.waitForSelector('body[data-state="done"]', { timeout: 60000 });
  const before = Number(await page.getAttribute('body', 'data-segmentations'));
  await page.click('#advanced > summary'); // the segmenter is under the Advanced disclosure
  await page.selectOption('[data-param="method"] select', 'regiongrowth');
  await page.waitForFunction(
    (b) => Number(document.body.dataset.segmentations) > b && document.body.dataset.state === 'done',
    before,
    { timeout: 60000 },
  );
  const lanes = await page.evaluate(() => Math.min(8, navigator.hardwareConcurrency || 1));
  const used = Number(await page.getAttribute('body', 'data-segment-lanes'));
  t.diagnostic(`regiongrowth segmentation grown in ${used} lanes (${lanes} cores)`);
  if (lanes > 1) assert.equal(used, lanes);
  const dir = mkdtempSync(path.join(tmpdir(), 'wt-rg-'));
  t.after(() => rmSync(dir, { recursive: true, force: true }));
  const r = runCli('native', [
    'segment',
    path.join(root, 'tests/data/small.png'),
    '--method',
    'regiongrowth',
    '-o',
    path.join(dir, 'l.png'),
    '--json',
  ]);
  assert.equal(r.status, 0, String(r.stderr));
  const regions = JSON.parse(r.stdout.toString()).regions;
  assert.equal(Number(await page.getAttribute('body', 'data-regions')), regions);
  assert.deepEqual(problems, []);
});
