// The studio's DOM-free modules: the feature map encoding (features.js), the
// undo history (history.js), the stored-photo validation (photo-store.js) and
// what the studio reads from the parameter registry (registry.js), with the
// engine's real registry.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { root, loadModule } from './support.mjs';

const load = (f) => import(pathToFileURL(path.join(root, 'web/app', f)).href);
const { encodeRle, decodeRle, checkRle } = await load('features.js');
const { createHistory } = await load('history.js');
const { checkPhotoRecord } = await load('photo-store.js');
const registry = await load('registry.js');
const { parseSettings } = await load('settings.js');

test('feature maps: run-length encoding round-trips and is compact', () => {
  const w = 50,
    h = 20,
    m = new Int32Array(w * h).fill(-1);
  for (let y = 5; y < 9; ++y) m.fill(3, y * w + 10, y * w + 40);
  m[0] = 2147483647;
  m[w * h - 1] = -2147483648;
  const rle = encodeRle(m, w, h);
  assert.ok(Object.isFrozen(rle) && Object.isFrozen(rle.runs));
  assert.ok(rle.runs.length <= 2 * 12, `${rle.runs.length / 2} runs`);
  assert.deepEqual(decodeRle(rle), m);
  assert.deepEqual(decodeRle(checkRle(JSON.parse(JSON.stringify(rle)))), m);
});

test('feature maps: malformed stored maps are refused with a message', () => {
  const bad = [
    [null, /not an object/],
    [{ width: 0, height: 2, runs: [] }, /positive integers/],
    [{ width: 2, height: 2, runs: [1] }, /pairs/],
    [{ width: 2, height: 2, runs: [1.5, 4] }, /32-bit/],
    [{ width: 2, height: 2, runs: [1, 0, 2, 4] }, /positive integer/],
    [{ width: 2, height: 2, runs: [1, 3] }, /cover 3 pixels, not 2x2/],
    [{ width: 2, height: 2, runs: ['1', 4] }, /32-bit/],
  ];
  for (const [obj, re] of bad) assert.throws(() => checkRle(obj), re);
});

test('history: undo and redo restore snapshots in order; a new change drops the redo steps', async () => {
  let value = 0;
  const restored = [];
  const h = createHistory({
    capture: () => Promise.resolve(value),
    restore: async (v) => {
      restored.push(v);
      value = v;
    },
    limit: 3,
  });
  assert.equal(await h.undo(), false, 'nothing to undo');
  for (const next of [1, 2, 3, 4]) {
    h.record();
    value = next;
  }
  assert.equal(h.depth(), 3, 'at most `limit` steps');
  // Two quick undos run one after the other.
  const a = h.undo(),
    b = h.undo();
  assert.deepEqual([await a, await b], [true, true]);
  assert.equal(value, 2);
  assert.equal(await h.redo(), true);
  assert.equal(value, 3);
  h.record();
  value = 9;
  assert.equal(h.canRedo(), false);
  assert.equal(await h.undo(), true);
  assert.equal(value, 3);
  assert.equal(await h.undo(), true);
  assert.equal(value, 2);
  assert.equal(await h.undo(), true);
  assert.equal(value, 1);
  assert.equal(await h.undo(), false, 'the oldest step was dropped');
  assert.deepEqual(restored, [3, 2, 3, 3, 2, 1]);
});

test('history: a failed restore keeps both stacks as they were', async () => {
  let value = 1;
  const h = createHistory({
    capture: () => Promise.resolve(value),
    restore: async (v) => {
      if (v === 0) throw new Error('engine gone');
      value = v;
    },
  });
  value = 0;
  h.record();
  value = 1;
  await assert.rejects(h.undo(), /engine gone/);
  assert.equal(h.canUndo(), true);
  assert.equal(h.canRedo(), false);
  assert.equal(value, 1);
});

test('stored photo records are validated', () => {
  const bytes = new Uint8Array([1, 2, 3]).buffer;
  assert.deepEqual(checkPhotoRecord({ kind: 'bytes', name: 'a.png', bytes }), {
    kind: 'bytes',
    name: 'a.png',
    bytes,
  });
  const pixels = new ArrayBuffer(2 * 3 * 4);
  assert.equal(checkPhotoRecord({ kind: 'pixels', name: 'b', width: 2, height: 3, pixels }).width, 2);
  assert.throws(() => checkPhotoRecord(undefined), /not a record/);
  assert.throws(() => checkPhotoRecord({ kind: 'bytes', name: 5, bytes }), /no name/);
  assert.throws(() => checkPhotoRecord({ kind: 'bytes', name: 'a', bytes: new ArrayBuffer(0) }), /no bytes/);
  assert.throws(
    () => checkPhotoRecord({ kind: 'pixels', name: 'b', width: 3, height: 3, pixels }),
    /do not match its size/,
  );
  assert.throws(() => checkPhotoRecord({ kind: 'nope', name: 'c' }), /unknown kind 'nope'/);
});

test('registry: every parameter says how it applies, and the studio knows what to do with each', async () => {
  const M = await loadModule();
  const { params, presets } = M.paramSpecs();
  const applies = new Set(params.map((p) => p.apply));
  assert.deepEqual([...applies].sort(), [
    'abstraction',
    'export',
    'live',
    'load',
    'picture',
    'restart',
    'segment',
  ]);
  for (const p of params) {
    assert.ok(Array.isArray(p.methods) && Array.isArray(p.styles), p.name);
    const does = [
      registry.sendsAtOnce(p),
      registry.resegments(p),
      registry.nextPhoto(p),
      p.apply === 'abstraction',
    ];
    assert.equal(does.filter(Boolean).length, 1, `${p.name}: exactly one behaviour`);
    if (p.apply !== 'abstraction') assert.ok(registry.APPLY_NOTES[p.apply].text, `${p.name}: a note`);
  }
  const names = (f) => params.filter(f).map((p) => p.name);
  // The drift issue 14 names: the whole optimiser group is not one kind.
  assert.ok(names(registry.sendsAtOnce).includes('cooling'));
  assert.deepEqual(names((p) => p.apply === 'restart').sort(), ['algorithm', 'initial-temperature', 'seed']);
  // Segmenters' own parameters show only for their segmenter (slico shares slic's).
  const slic = params.find((p) => p.name === 'slic-region-size');
  assert.ok(registry.belongsToMethod(slic, 'slico') && !registry.belongsToMethod(slic, 'fh'));
  assert.ok(
    registry.belongsToMethod(
      params.find((p) => p.name === 'w-col'),
      'fh',
    ),
  );
  // The abstraction mode: the parameters its styles read, not the native thread count.
  const abstraction = names(registry.isAbstractionParam);
  assert.ok(
    abstraction.includes('style') && abstraction.includes('rdp-epsilon') && abstraction.includes('hops'),
  );
  assert.ok(!abstraction.includes('growth-threads') && !abstraction.includes('w-col'));
  // Reset to defaults covers the optimiser, energy and picture parameters only.
  const reset = names(registry.resetByDefaults);
  for (const n of ['w-col', 'subgraph', 'seed', 'cooling', 'open', 'turdsize'])
    assert.ok(reset.includes(n), n);
  for (const n of ['method', 'hs', 'max-pixels', 'max-regions', 'style']) assert.ok(!reset.includes(n), n);
  // Presets list every value they set: the energy and post-processing parameters.
  for (const preset of presets) {
    for (const p of params.filter((q) => q.group === 'energy' || q.group === 'post'))
      assert.ok(p.name in preset.values, `${preset.name} sets ${p.name}`);
  }
  const method = params.find((p) => p.name === 'method');
  assert.equal(registry.defaultValue(method), 'meanshift');
  assert.equal(registry.enumText(method, 2), 'slic');
  // Settings files: abstraction values are those the styles read.
  const text = (abstract) =>
    JSON.stringify({ format: 'wholetone-settings', version: 1, values: {}, abstract });
  assert.equal(
    parseSettings(text({ values: { 'rdp-epsilon': 5 } }), { params }).abstract.values['rdp-epsilon'],
    5,
  );
  assert.throws(
    () => parseSettings(text({ values: { 'w-col': 1 } }), { params }),
    /unknown abstraction parameter 'w-col'/,
  );
  assert.throws(
    () => parseSettings(text({ values: { 'growth-threads': 2 } }), { params }),
    /unknown abstraction/,
  );
});
