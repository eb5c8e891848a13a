// Limits (README "Limits"): the region limit (--max-regions) on both CLIs,
// and wasm allocation failure surfacing as a JS Error while the module
// stays usable. The latter uses build/wasm/wholetone_smallmem.js, the same
// embind module linked with a 64 MiB maximum memory (test only).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';
import { existsSync, readFileSync } from 'node:fs';
import { deflateSync } from 'node:zlib';
import path from 'node:path';
import { fixtures, root, runCli } from './support.mjs';

const small = path.join(fixtures, 'small.png');
const bad = (f) => path.join(fixtures, 'bad', f);

for (const kind of ['native', 'wasm']) {
  test(`${kind} CLI: segmentations above --max-regions are refused with one line`, () => {
    const cases = [
      [
        [
          'segment',
          small,
          '--method',
          'fh',
          '--fh-k',
          '0',
          '--fh-min-size',
          '0',
          '--fh-sigma',
          '0',
          '--max-regions',
          '100',
        ],
        /the fh segmentation has \d+ regions, above the limit of 100 \(--max-regions\)/,
      ],
      [
        [
          'threshold',
          bad('photo-280x250.png'),
          '--features',
          bad('features-70000.png'),
          '--method',
          'slic',
          '--max-regions',
          '50000',
          '-o',
          '/dev/null',
        ],
        /feature-split segmentation has 70000 regions, above the limit of 50000/,
      ],
      [['segment', small, '--max-regions', '0'], /max-regions/],
      [['segment', small, '--max-regions', 'NaN'], /max-regions/],
    ];
    for (const [args, re] of cases) {
      const r = runCli(kind, args, { timeout: 10000 });
      const err = r.stderr.toString();
      assert.equal(r.status, 2, `${args.join(' ')}: ${err}`);
      assert.equal(err.split('\n').filter(Boolean).length, 1, err);
      assert.match(err, re);
    }
    // At the default limit the same fine segmentation of small.png works.
    const r = runCli(
      kind,
      ['segment', small, '--method', 'fh', '--fh-k', '0', '--fh-min-size', '0', '--fh-sigma', '0', '--json'],
      { timeout: 10000 },
    );
    assert.equal(r.status, 0, r.stderr.toString());
    assert.ok(JSON.parse(r.stdout.toString()).regions > 100);
  });
}

// A w x h 8-bit grey PNG of zeros (a few KB however large).
function greyPng(w, h) {
  const crcTable = Array.from({ length: 256 }, (_, n) => {
    let c = n;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    return c >>> 0;
  });
  const crc = (b) => {
    let c = 0xffffffff;
    for (const x of b) c = crcTable[(c ^ x) & 255] ^ (c >>> 8);
    return (c ^ 0xffffffff) >>> 0;
  };
  const chunk = (type, data) => {
    const len = Buffer.alloc(4);
    len.writeUInt32BE(data.length);
    const td = Buffer.concat([Buffer.from(type), data]);
    const c = Buffer.alloc(4);
    c.writeUInt32BE(crc(td));
    return Buffer.concat([len, td, c]);
  };
  const ihdr = Buffer.alloc(13);
  ihdr.writeUInt32BE(w, 0);
  ihdr.writeUInt32BE(h, 4);
  ihdr[8] = 8;
  ihdr[9] = 0;
  const raw = Buffer.alloc((w + 1) * h); // filter byte 0 + zeros per row
  return Buffer.concat([
    Buffer.from([137, 80, 78, 71, 13, 10, 26, 10]),
    chunk('IHDR', ihdr),
    chunk('IDAT', deflateSync(raw, { level: 9 })),
    chunk('IEND', Buffer.alloc(0)),
  ]);
}

test('wasm: allocation failure is a JS Error and the module stays usable (64 MiB build)', async (t) => {
  const js = path.join(root, 'build/wasm/wholetone_smallmem.js');
  if (!existsSync(js)) {
    t.skip('SKIPPED: build/wasm/wholetone_smallmem.js not built');
    return;
  }
  const create = createRequire(import.meta.url)(js);
  const M = await create({ wasmBinary: readFileSync(js.replace(/\.js$/, '.wasm')) });
  const ok = new Uint8Array(readFileSync(small));
  assert.equal(M.decodeImage(ok).width, 64);
  // 4000x4000 RGBA is 64 MiB: the decoder's own allocation fails.
  assert.throws(
    () => M.decodeImage(new Uint8Array(greyPng(4000, 4000))),
    (e) => e instanceof Error && /out of memory/.test(e.message),
  );
  // 3000x3000 RGBA is 36 MiB: the decoder succeeds, our copy (operator new) fails.
  assert.throws(
    () => M.decodeImage(new Uint8Array(greyPng(3000, 3000))),
    (e) => e instanceof Error && /out of memory/.test(e.message),
  );
  // Still usable: decode and a whole session run.
  assert.equal(M.decodeImage(ok).height, 43);
  const s = new M.Session();
  try {
    s.loadImage(ok);
    s.segment();
    assert.ok(s.numRegions() > 1);
  } finally {
    s.delete();
  }
});
