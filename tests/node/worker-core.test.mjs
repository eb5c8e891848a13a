// The worker's logic (web/worker/worker-core.js) driven directly with the
// real wasm module, as the Web Worker drives it. The scheduler is manual, so
// the tests decide when slices run and can interleave requests mid-run.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { loadModule, fixtures } from './support.mjs';
import { workerHarness, Protocol } from './worker-harness.mjs';

const M = await loadModule();
const harness = () => workerHarness(M);
const bytes = (name) => new Uint8Array(readFileSync(path.join(fixtures, name))).buffer;

async function segmented() {
  const h = harness();
  h.req('load', { bytes: bytes('small.png') });
  h.req('setParams', { values: { method: 'slic', 'slic-region-size': 6 } });
  h.req('segment', {});
  return h;
}

test('ready announces the version and the parameter registry', () => {
  const { core, out } = harness();
  core.ready();
  assert.equal(out[0].type, 'ready');
  assert.ok(out[0].params.params.length > 10);
});

test('load, segment, then progress and frames until done', async () => {
  const h = await segmented();
  assert.equal(h.out[0].type, 'loaded');
  assert.equal(h.out[0].pixels.byteLength, 64 * 43 * 4);
  const seg = h.last('segmented');
  assert.ok(seg.regions > 20, `regions ${seg.regions}`);
  h.runSlices();
  const p = h.last('progress');
  assert.equal(p.done, true);
  assert.equal(p.running, false);
  assert.ok(p.best.total >= 0 && p.temperature >= 0);
  const f = h.last('frame');
  assert.equal(f.view, 'result');
  const px = new Uint8Array(f.pixels);
  assert.ok(px.every((v, i) => (i % 4 === 3 ? v === 255 : v === 0 || v === 255)));
});

test('loaded carries the EXIF orientation and the warning; features are oriented too', () => {
  const h = harness();
  h.req('load', { bytes: bytes('exif/orientation-6.png') });
  let l = h.last('loaded');
  assert.deepEqual([l.width, l.height, l.orientation, l.oriented, l.warning], [43, 64, 6, true, null]);
  assert.equal(l.pixels.byteLength, 43 * 64 * 4);
  // A label map with the same EXIF tag lines up with the photo.
  h.req('loadFeatures', { bytes: bytes('exif/orientation-6.png') });
  const f = h.last('features');
  assert.deepEqual([f.width, f.height, f.warning], [43, 64, null]);
  h.req('load', { bytes: bytes('exif/bad-crc.png') });
  l = h.last('loaded');
  assert.deepEqual([l.width, l.height, l.orientation, l.oriented], [64, 43, 0, false]);
  assert.match(l.warning, /^EXIF orientation ignored.*CRC/);
  h.req('setParams', { values: { orientation: 'ignore' } });
  h.req('load', { bytes: bytes('exif/orientation-6.png') });
  l = h.last('loaded');
  assert.deepEqual([l.width, l.height, l.orientation, l.oriented, l.warning], [64, 43, 6, false, null]);
  h.req('setImage', { pixels: new Uint8Array(4).buffer, width: 1, height: 1 });
  l = h.last('loaded');
  assert.deepEqual([l.orientation, l.oriented, l.warning], [0, false, null]);
  assert.equal(h.out.filter((m) => m.type === 'error').length, 0);
});

test('pause stops the loop and a fix made mid-run holds', async () => {
  const h = await segmented();
  h.runSlices(2);
  h.req('pause', {});
  assert.equal(h.core.isRunning(), false);
  h.runSlices(); // nothing scheduled runs work now
  // Fix the brightest pixel's region black, then optimise to the end.
  h.req('fix', { x: 10, y: 10, value: 'black' });
  const fixed = h.last('fixed');
  assert.equal(fixed.value, 'black');
  assert.deepEqual(fixed.fixes, [{ x: 10, y: 10, value: 'black' }]);
  h.runSlices();
  assert.equal(h.last('progress').done, true);
  const f = new Uint8Array(h.last('frame').pixels);
  assert.equal(f[(10 * 64 + 10) * 4], 0, 'the fixed region is black');
  // cycle: black -> white -> free
  h.req('fix', { x: 10, y: 10, value: 'cycle' });
  assert.equal(h.last('fixed').value, 'white');
  h.req('fix', { x: 10, y: 10, value: 'cycle' });
  assert.equal(h.last('fixed').value, 'free');
  assert.deepEqual(h.last('fixed').fixes, []);
});

test('pause stops a run mid-way with a progress that says so; anneal resumes it to the end', async () => {
  const h = await segmented();
  h.runSlices(1);
  h.req('pause', {});
  assert.equal(h.out.at(-1).type, 'ok', 'the reply comes after the progress');
  assert.equal(h.core.isRunning(), false);
  const p = h.last('progress');
  assert.equal(p.running, false);
  assert.equal(p.done, false, 'paused before convergence');
  h.req('anneal', {});
  h.runSlices();
  assert.equal(h.last('progress').done, true);
});

test('cancel is not a request: cancelling is the client replacing the worker', () => {
  assert.equal(Protocol.requests.includes('cancel'), false);
  assert.throws(() => Protocol.request('cancel', 1, {}), /unknown request type 'cancel'/);
  const { core, out } = harness();
  core.handle({ v: 1, id: 7, type: 'cancel' });
  assert.equal(out[0].type, 'error');
  assert.equal(out[0].id, 7);
  assert.match(out[0].message, /unknown request type 'cancel'/);
});

// Every parameter the studio sends at once (registry apply live, restart or
// picture) changes a segmented session without a new segmentation: the
// optimiser runs again and a new frame follows; segment parameters wait.
test('setParams by apply: live/restart/picture run again on the same segmentation, segment ones wait', async () => {
  const specs = M.paramSpecs().params;
  const probe = (s) => {
    if (s.type === 'enum') return (s.default + 1) % s.choices.length;
    if (s.type === 'bool') return 1 - s.default;
    const up = s.default + 3 * s.step;
    return up <= s.max ? up : s.default - 3 * s.step;
  };
  const h = await segmented();
  h.runSlices();
  const regions = h.core.session.numRegions();
  for (const s of specs.filter((p) => ['live', 'restart', 'picture'].includes(p.apply))) {
    const n = h.out.length;
    h.req('setParams', { values: { [s.name]: probe(s) } });
    assert.equal(h.out[n].type, 'ok', `${s.name}: ${h.out[n].message}`);
    h.runSlices();
    const after = h.out.slice(n);
    assert.ok(
      after.some((m) => m.type === 'progress' && m.done),
      `${s.name}: the run ends again`,
    );
    assert.ok(
      after.some((m) => m.type === 'frame' && m.id === 0),
      `${s.name}: a new frame`,
    );
    assert.equal(after.filter((m) => m.type === 'segmented').length, 0, `${s.name}: no new segmentation`);
    h.req('setParams', { values: { [s.name]: s.default } });
    h.runSlices();
  }
  assert.equal(h.core.session.numRegions(), regions);
  // Segment and load parameters are kept for the next segment or photo: the
  // graph stays and the optimiser does not run.
  const n = h.out.length;
  h.req('setParams', { values: { 'slic-region-size': 12, 'max-pixels': 1e6 } });
  h.runSlices();
  assert.deepEqual(
    h.out.slice(n).map((m) => m.type),
    ['ok'],
  );
  assert.equal(h.core.session.numRegions(), regions);
  h.req('segment', {});
  assert.ok(h.last('segmented').regions < regions, 'larger regions at the next segment');
});

// What <wholetone-image> relies on: sending the seed (a restart parameter)
// with changed live values gives exactly the picture of a new segmentation
// with those values, whatever ran before.
test('restart parameters start a fresh run: the same picture as a new segmentation', async () => {
  const values = { 'w-area': 1, 'target-area': 0.8, cooling: 0.95 };
  const a = await segmented();
  a.runSlices(3); // mid-run
  a.req('setParams', { values: { 'w-alike': 3 } }); // a live change the next one replaces
  a.runSlices(2);
  a.req('setParams', { values: { ...values, 'w-alike': 1, seed: 1 } });
  a.runSlices();
  const b = harness();
  b.req('load', { bytes: bytes('small.png') });
  b.req('setParams', { values: { method: 'slic', 'slic-region-size': 6, ...values } });
  b.req('segment', {});
  b.runSlices();
  assert.deepEqual(new Uint8Array(a.last('frame').pixels), new Uint8Array(b.last('frame').pixels));
  assert.equal(a.last('progress').steps, b.last('progress').steps);
});

test('a live weight change mid-run changes the result', async () => {
  const h = await segmented();
  h.req('preset', { name: 'Colour only' });
  h.runSlices();
  const before = new Uint8Array(h.last('frame').pixels);
  // Only C_alike: a busy near-2-colouring, unlike the luminance threshold.
  h.req('setParams', { values: { 'w-col': 0, 'w-alike': 1 } });
  h.runSlices();
  const after = new Uint8Array(h.last('frame').pixels);
  assert.notDeepEqual(after, before);
  const values = new Set(after.filter((_, i) => i % 4 === 0));
  assert.equal(values.size, 2, 'C_alike alone uses both colours');
});

test('bad requests give error replies and keep the state', async () => {
  const h = await segmented();
  h.runSlices();
  const frame = new Uint8Array(h.last('frame').pixels);
  const n = h.out.length;
  h.req('load', { bytes: bytes('bad/truncated.jpg') });
  h.req('setParams', { values: { 'w-col': 0.5, 'w-alike': -1 } });
  h.req('setParams', { values: { 'w-col': NaN } });
  h.req('fix', { x: 999, y: 0, value: 'black' });
  h.req('fix', { x: 1, y: 1, value: 'grey' });
  h.req('view', { view: 'upside-down' });
  h.req('export', { format: 'gif' });
  const errors = h.out
    .slice(n)
    .filter((m) => m.type === 'error')
    .map((m) => m.message);
  assert.equal(errors.length, 7, errors.join('\n'));
  assert.match(errors[0], /truncated or corrupt jpeg/);
  assert.match(errors[1], /w-alike/);
  assert.match(errors[2], /w-col/);
  assert.match(errors[3], /outside/);
  assert.equal(h.core.session.getParam('w-col'), 1, 'all-or-nothing setParams');
  h.req('view', { view: 'result' });
  assert.deepEqual(new Uint8Array(h.last('frame').pixels), frame);
  h.req('export', { format: 'png' });
  const png = new Uint8Array(h.last('exported').bytes);
  assert.deepEqual([...png.slice(1, 4)].map((c) => String.fromCharCode(c)).join(''), 'PNG');
});

test('protocol errors: wrong version, unknown type, segment before load', () => {
  const { core, out } = harness();
  core.handle({ v: 99, id: 1, type: 'load' });
  core.handle({ v: 1, id: 2, type: 'explode' });
  core.handle(Protocol.request('segment', 3, {}));
  assert.deepEqual(
    out.map((m) => m.type),
    ['error', 'error', 'error'],
  );
  assert.match(out[0].message, /protocol version/);
  assert.match(out[1].message, /unknown request type/);
  assert.match(out[2].message, /no photo loaded/);
  assert.throws(() => Protocol.request('explode', 1, {}), /unknown request type/);
});

// Issue 21: an undo that segments again is estimated before it runs, with
// its values on a copy (the session keeps its own).
test('estimateSegment: now, or with values changed on a copy; bad values are refused', async () => {
  const h = harness();
  h.req('load', { bytes: bytes('small.png') });
  h.req('estimateSegment', {});
  const now = h.last('estimate');
  assert.ok(now.seconds > 0 && typeof now.cause === 'string');
  h.req('estimateSegment', { values: { hs: 96, 'ms-speedup': 'none' } });
  const long = h.last('estimate');
  assert.ok(long.seconds > 50 * now.seconds, `${long.seconds} vs ${now.seconds}`);
  assert.match(long.cause, /Spatial bandwidth 96/);
  h.req('estimateSegment', {});
  assert.equal(h.last('estimate').seconds, now.seconds, 'the session kept its values');
  h.req('estimateSegment', { values: { hs: -1 } });
  assert.match(h.last('error').message, /hs/);
  h.req('estimateSegment', { values: 7 });
  assert.match(h.last('error').message, /values must be an object/);
});
