// The studio's DOM-free modules: the feature map encoding (features.js), the
// undo history (history.js) and the stored-photo validation (photo-store.js).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { root } from './support.mjs';

const load = (f) => import(pathToFileURL(path.join(root, 'web/app', f)).href);
const { encodeRle, decodeRle, checkRle } = await load('features.js');
const { createHistory } = await load('history.js');
const { checkPhotoRecord } = await load('photo-store.js');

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
