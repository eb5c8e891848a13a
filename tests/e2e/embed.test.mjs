// Embedding: the <wholetone-image> element on web/embed-example.html, and the
// `npm pack` tarball unpacked under a scratch site that imports the package's
// exports (through an import map built from its package.json) and uses both
// the element and the createWholetone() API.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { copyFileSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { openApp, canvasStats, assertBw as assertBwIn } from './support.mjs';
import { root } from '../node/support.mjs';

const assertBw = (page, selector) => assertBwIn(assert, page, selector);
const waitDone = (page, selector, timeout = 25000) =>
  page.waitForSelector(`${selector}[state="done"]`, { timeout });
// Sets (or, for null, removes) attributes of an element and resolves with the detail of the next
// wholetone-done (or -error) event it dispatches.
const change = (page, id, attrs) =>
  page.evaluate(
    ([id, attrs]) =>
      new Promise((resolve) => {
        const el = document.getElementById(id);
        const on = (e) => {
          el.removeEventListener('wholetone-done', on);
          el.removeEventListener('wholetone-error', on);
          resolve({
            type: e.type,
            message: e.detail.message,
            regions: e.detail.regions,
            segmented: e.detail.segmented,
          });
        };
        el.addEventListener('wholetone-done', on);
        el.addEventListener('wholetone-error', on);
        for (const [k, v] of Object.entries(attrs))
          v === null ? el.removeAttribute(k) : el.setAttribute(k, v);
      }),
    [id, attrs],
  );

test('embed example: both elements render black and white, with no console errors', async (t) => {
  const { page, problems } = await openApp(t, '/embed-example.html');
  await waitDone(page, '#cat');
  await waitDone(page, '#coffee');
  const cat = await assertBw(page, '#cat canvas');
  assert.deepEqual([cat.width, cat.height], [451, 300]);
  const coffee = await assertBw(page, '#coffee canvas');
  assert.deepEqual([coffee.width, coffee.height], [600, 400]);
  // The canvas is scaled by CSS to its element's box.
  const box = await page.locator('#coffee canvas').boundingBox();
  const host = await page.locator('#coffee').boundingBox();
  assert.ok(box.width <= host.width + 1, `canvas ${box.width} fits its element ${host.width}`);
  assert.equal(await page.isHidden('#cat .error'), true);
  assert.deepEqual(problems, []);
});

test('embed example: changing attributes re-renders', async (t) => {
  const { page, problems } = await openApp(t, '/embed-example.html');
  await waitDone(page, '#cat');
  const before = await assertBw(page, '#cat canvas');

  // A live parameter: much more black, on the same segmentation (a fresh run
  // from the seed, so going back gives the first picture exactly).
  let r = await change(page, 'cat', { 'target-area': '0.9' });
  assert.equal(r.type, 'wholetone-done');
  assert.equal(r.segmented, false, 'a live change does not re-segment');
  const dark = await assertBw(page, '#cat canvas');
  assert.ok(dark.black > before.black + 10000, `more black: ${before.black} -> ${dark.black}`);
  r = await change(page, 'cat', { 'target-area': '0.4' });
  assert.equal(r.segmented, false);
  assert.deepEqual(await canvasStats(page, '#cat canvas'), before);
  // A picture parameter redraws; a segment parameter re-segments.
  r = await change(page, 'cat', { open: '2' });
  assert.equal(r.segmented, false);
  assert.notDeepEqual(await canvasStats(page, '#cat canvas'), before);
  r = await change(page, 'cat', { open: null, hs: '12' });
  assert.equal(r.type, 'wholetone-done');
  assert.equal(r.segmented, true, 'a segmentation parameter re-segments');

  // Another photo and segmenter at once (changes in one task make one render).
  r = await change(page, 'cat', { src: 'samples/coffee.png', method: 'slic', 'slic-region-size': '20' });
  assert.equal(r.type, 'wholetone-done');
  assert.ok(r.regions > 300, `slic regions ${r.regions}`);
  const coffee = await assertBw(page, '#cat canvas');
  assert.deepEqual([coffee.width, coffee.height], [600, 400]);
  assert.deepEqual(problems, []);
});

test('embed example: bad attributes show an error in the element and keep the picture; a crash recovers', async (t) => {
  const { page, problems } = await openApp(t, '/embed-example.html');
  await waitDone(page, '#cat');
  const first = await assertBw(page, '#cat canvas');

  let r = await change(page, 'cat', { src: 'samples/missing.png' });
  assert.equal(r.type, 'wholetone-error');
  assert.match(r.message, /missing\.png: HTTP 404/);
  assert.equal(await page.getAttribute('#cat', 'state'), 'error');
  assert.deepEqual(await canvasStats(page, '#cat canvas'), first);

  // Out of range: the engine's own message (naming the parameter) inside the element.
  r = await change(page, 'cat', { src: 'samples/chelsea.png', 'w-col': '-3' });
  assert.equal(r.type, 'wholetone-error');
  assert.match(r.message, /w-col/);
  assert.match(await page.textContent('#cat .error'), /w-col/);
  assert.deepEqual(await canvasStats(page, '#cat canvas'), first);
  r = await change(page, 'cat', { preset: 'No such preset' });
  assert.equal(r.type, 'wholetone-error');
  assert.match(r.message, /unknown preset 'No such preset'/);

  // Back to the original attributes: the error goes, and the picture is the
  // first one again (it depends only on the attributes).
  r = await change(page, 'cat', { 'w-col': null, preset: 'Colour and boundary' });
  assert.equal(r.type, 'wholetone-done');
  assert.equal(await page.isHidden('#cat .error'), true);
  assert.deepEqual(await canvasStats(page, '#cat canvas'), first);

  // The engine crashes (a wasm trap): the element starts a new one and
  // renders the same picture again by itself.
  r = await page.evaluate(
    () =>
      new Promise((resolve) => {
        const el = document.getElementById('cat');
        const old = el.wholetone;
        el.addEventListener(
          'wholetone-done',
          () => resolve({ replaced: el.wholetone !== old, oldAlive: old.alive }),
          { once: true },
        );
        el.addEventListener('wholetone-error', (e) => resolve({ error: e.detail.message }), { once: true });
        old.selfTest('trap').catch(() => {});
      }),
  );
  assert.deepEqual(r, { replaced: true, oldAlive: false });
  assert.deepEqual(await canvasStats(page, '#cat canvas'), first);
  // Chromium logs the failed fetch of the missing photo (and possibly the
  // trap we caused); nothing else.
  assert.deepEqual(
    problems.filter((p) => !/unreachable|RuntimeError/.test(p)),
    ['console: Failed to load resource: the server responded with a status of 404 (Not Found)'],
  );
});

test('npm pack: the tarball, unpacked under another site, is importable and works', async (t) => {
  const tmp = mkdtempSync(path.join(tmpdir(), 'wt-pack-'));
  t.after(() => rmSync(tmp, { recursive: true, force: true }));
  const out = execFileSync('npm', ['pack', '--silent', '--pack-destination', tmp], {
    cwd: path.join(root, 'build/package'),
    encoding: 'utf8',
  });
  const tgz = path.join(tmp, out.trim().split('\n').pop());
  const listing = execFileSync('tar', ['tzf', tgz], { encoding: 'utf8' }).split('\n');
  for (const f of [
    'package.json',
    'web/lib/wholetone.mjs',
    'web/lib/wholetone-image.mjs',
    'web/worker/worker.mjs',
    'web/worker/lane-worker.mjs',
    'web/worker/load-engine.mjs',
    'web/worker/worker-core.js',
    'web/protocol.js',
    'web/engine/wholetone.mjs',
    'web/engine/wholetone.wasm',
    'web/lib/wholetone.d.mts',
    'web/lib/wholetone-image.d.mts',
    'web/engine/params.d.mts',
    'CHANGELOG.md',
  ])
    assert.ok(listing.includes(`package/${f}`), `tarball has ${f}`);
  assert.ok(
    !listing.some((f) => f.startsWith('package/engine/') || f.startsWith('package/tests/')),
    'no sources or tests',
  );
  // Only the module workers and the ES module build: the studio's classic
  // workers and the UMD module (node, CLI) stay in the repository.
  for (const f of ['web/engine/wholetone.js', 'web/worker/worker.js', 'web/worker/lane-worker.js'])
    assert.ok(!listing.includes(`package/${f}`), `tarball has no ${f}`);

  // A scratch site: the package in node_modules, a page with an import map built from its exports.
  const site = path.join(tmp, 'site');
  const pkgDir = path.join(site, 'node_modules/wholetone');
  mkdirSync(pkgDir, { recursive: true });
  execFileSync('tar', ['xzf', tgz, '-C', pkgDir, '--strip-components=1']);
  const pkg = JSON.parse(readFileSync(path.join(pkgDir, 'package.json'), 'utf8'));
  const imports = {};
  for (const [k, v] of Object.entries(pkg.exports)) {
    const file = typeof v === 'string' ? v : v.default;
    imports[k === '.' ? 'wholetone' : `wholetone/${k.slice(2)}`] = `/node_modules/wholetone/${file.slice(2)}`;
  }
  copyFileSync(path.join(root, 'web/samples/chelsea.png'), path.join(site, 'photo.png'));
  writeFileSync(
    path.join(site, 'index.html'),
    `<!doctype html><html><head><meta charset="utf-8">
<link rel="icon" href="data:,">
<script type="importmap">${JSON.stringify({ imports })}</script>
<script type="module" src="main.mjs"></script></head>
<body><wholetone-image id="el" src="photo.png" preset="Colour only" seed="3" restarts="0"></wholetone-image>
<canvas id="api"></canvas></body></html>`,
  );
  writeFileSync(
    path.join(site, 'main.mjs'),
    `
import { createWholetone } from 'wholetone';
import 'wholetone/element';
const out = {};
try {
  const wt = createWholetone();
  const info = await wt.ready;
  out.version = info.version;
  out.presets = info.presets.length;
  out.loaded = await wt.load('photo.png');
  try { await wt.setParams({ 'w-col': -3 }); } catch (e) { out.badParam = e instanceof Error && e.message; }
  try { await wt.load(new Blob([new Uint8Array([137, 80, 78, 71, 1, 2])])); } catch (e) { out.badPhoto = e.message; }
  await wt.preset('Colour and boundary');
  out.segmented = await wt.segment({ method: 'slic', 'slic-region-size': 14, restarts: 0 });
  const ctl = new AbortController();
  const aborted = wt.optimise({ signal: ctl.signal }).catch((e) => e.name);
  ctl.abort();
  out.aborted = await aborted;
  let calls = 0;
  const p = await wt.optimise({ onProgress: () => calls++ });
  out.done = p.done;
  out.progressCalls = calls;
  out.rendered = await wt.render(document.getElementById('api'));
  const fixed = await wt.fix(10, 10, 'black');
  out.fixes = fixed.fixes.length;
  await wt.optimise();
  const png = await wt.exportPng();
  out.png = [png.type, png.size];
  const svg = await wt.exportSvg();
  out.svg = [svg.type, (await svg.text()).includes('<svg')];
  const img = await wt.frame('result');
  const again = createWholetone();
  out.fromImageData = await again.load(img);
  again.terminate();
  try { await again.segment(); } catch (e) { out.afterTerminate = e.message; }
  out.alive = [wt.alive, again.alive];
  wt.terminate();
} catch (e) {
  out.failure = String(e && e.stack || e);
}
window.__results = out;
`,
  );
  const { page, problems } = await openApp(t, '/', { root: site });
  await page.waitForFunction(() => window.__results, null, { timeout: 25000 });
  const r = await page.evaluate(() => window.__results);
  assert.equal(r.failure, undefined);
  assert.match(r.version, /\d+\.\d+/);
  assert.ok(r.presets >= 6);
  assert.deepEqual(r.loaded, {
    width: 451,
    height: 300,
    workingWidth: 451,
    workingHeight: 300,
    orientation: 0,
    oriented: false,
    warning: null,
  });
  assert.match(r.badParam, /w-col/);
  assert.match(r.badPhoto, /not a recognised image/);
  assert.ok(r.segmented.regions > 300, JSON.stringify(r.segmented));
  assert.equal(r.aborted, 'AbortError');
  assert.equal(r.done, true);
  assert.ok(r.progressCalls >= 1);
  assert.deepEqual(r.rendered, { width: 451, height: 300, view: 'result', connect: null });
  assert.equal(r.fixes, 1);
  assert.equal(r.png[0], 'image/png');
  assert.ok(r.png[1] > 500);
  assert.deepEqual(r.svg, ['image/svg+xml', true]);
  assert.deepEqual(r.alive, [true, false]);
  assert.deepEqual(r.fromImageData, {
    width: 451,
    height: 300,
    workingWidth: 451,
    workingHeight: 300,
    orientation: 0,
    oriented: false,
    warning: null,
  });
  assert.match(r.afterTerminate, /terminated/);
  await assertBw(page, '#api');
  await waitDone(page, '#el');
  await assertBw(page, '#el canvas');
  assert.deepEqual(problems, []);
});

// Issue 17, item 2: fixing by feature from the element (features and
// fix-features attributes) and from the API (setFeatures, fixFeature).
test('embed: a feature fixed white by attribute and by API; a missing feature id is one clear error', async (t) => {
  const { encodeGreyPng } = await import('../node/png.mjs');
  const { readdirSync, symlinkSync } = await import('node:fs');
  // The page's CSP allows same-origin fetches only: serve web/ with the
  // feature map beside it (a scratch root of links).
  const site = mkdtempSync(path.join(tmpdir(), 'wt-embed-features-'));
  t.after(() => rmSync(site, { recursive: true, force: true }));
  for (const name of readdirSync(path.join(root, 'web')))
    symlinkSync(path.join(root, 'web', name), path.join(site, name));
  const inDisc = (x, y) => (x - 225) ** 2 + (y - 150) ** 2 < 70 ** 2;
  writeFileSync(
    path.join(site, 'disc-features.png'),
    encodeGreyPng(451, 300, (x, y) => (inDisc(x, y) ? 1 : 0)),
  );
  const url = 'disc-features.png';
  const { page, problems } = await openApp(t, '/embed-example.html', { root: site });
  await waitDone(page, '#cat');
  const discValues = (sel) =>
    page.$eval(sel, (c) => {
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      const seen = new Set();
      for (let y = 0; y < c.height; ++y)
        for (let x = 0; x < c.width; ++x)
          if ((x - 225) ** 2 + (y - 150) ** 2 < 70 ** 2) seen.add(d[(y * c.width + x) * 4]);
      return [...seen].sort();
    });
  let r = await change(page, 'cat', {
    preset: 'Colour, 80% black, boundary, fixed white foreground',
    features: url,
    'fix-features': '1=white',
  });
  assert.equal(r.type, 'wholetone-done', r.message);
  assert.equal(r.segmented, true, 'new features re-segment');
  assert.deepEqual(await discValues('#cat canvas'), [255], 'the disc is white');
  r = await change(page, 'cat', { 'fix-features': '1=black' });
  assert.equal(r.segmented, false, 'a fix change keeps the segmentation');
  assert.deepEqual(await discValues('#cat canvas'), [0], 'the disc is black');
  r = await change(page, 'cat', { 'fix-features': '9=white' });
  assert.equal(r.type, 'wholetone-error');
  assert.equal(r.message, 'fixes: fix 0: feature 9 does not exist (the features are 0, 1)');
  assert.deepEqual(await discValues('#cat canvas'), [0], 'the picture stays');
  r = await change(page, 'cat', { 'fix-features': 'one=white' });
  assert.match(r.message, /fix-features needs ID=black, ID=white or ID=free/);

  // The API: setFeatures from values, fixFeature live, and the refusal.
  const api = await page.evaluate(async () => {
    const { createWholetone } = await import('/lib/wholetone.mjs');
    const wt = createWholetone();
    try {
      const photo = await wt.load('/samples/chelsea.png');
      const values = new Int32Array(photo.width * photo.height).fill(-1);
      for (let y = 100; y < 200; ++y) for (let x = 150; x < 300; ++x) values[y * photo.width + x] = 4;
      const set = await wt.setFeatures({ width: photo.width, height: photo.height, values });
      await wt.preset('Colour, 80% black, boundary, fixed white foreground');
      await wt.segment();
      const fixed = await wt.fixFeature(4, 'white');
      await wt.optimise();
      const img = await wt.frame('result');
      let white = 0;
      for (let y = 100; y < 200; ++y)
        for (let x = 150; x < 300; ++x) white += img.data[(y * img.width + x) * 4] === 255;
      let refused = null;
      try {
        await wt.fixFeature(5, 'white');
      } catch (err) {
        refused = err instanceof Error ? err.message : String(err);
      }
      return { ids: set.ids, fixed: fixed.featureFixes, white, refused };
    } finally {
      wt.terminate();
    }
  });
  assert.deepEqual(api.ids, [4]);
  assert.equal(api.fixed[0].feature, 4);
  assert.equal(api.fixed[0].value, 'white');
  assert.equal(api.white, 100 * 150, 'every pixel of the feature is white');
  assert.equal(api.refused, 'feature 5 does not exist (the features are 4)');
  assert.deepEqual(problems, []);
});
