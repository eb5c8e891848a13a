// EXIF orientation (core/exif.h) on every surface: the committed fixtures
// are what scripts/make-exif-fixtures.mjs makes; the native and the wasm CLI
// decode each oriented fixture to the same bytes (and the wasm module's
// decodeImage to the same pixels), `info` prints the tag and the displayed
// size, a malformed one gives one `warning: FILE: ...` line and a picture as
// stored, and `--orientation ignore` keeps the stored pixels.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { spawnSync } from 'node:child_process';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { loadModule, fixtures, runCli, root } from './support.mjs';
import { decodePng, rgba } from './png.mjs';

const M = await loadModule();
const exif = (name) => path.join(fixtures, 'exif', name);
const ORIENTED = [...[1, 2, 3, 4, 5, 6, 7, 8].map((v) => `orientation-${v}.jpg`), 'orientation-6.png'];
const BAD = [
  'bad-truncated.jpg',
  'bad-offset.jpg',
  'bad-loop.jpg',
  'bad-count.jpg',
  'bad-type.jpg',
  'bad-value-0.jpg',
  'bad-value-9.jpg',
  'bad-crc.png',
];
const tagOf = (name) => Number(/orientation-(\d)/.exec(name)[1]);

function scratch(t) {
  const dir = mkdtempSync(path.join(tmpdir(), 'wt-exif-'));
  t.after(() => rmSync(dir, { recursive: true, force: true }));
  return dir;
}

test('the committed fixtures are what make-exif-fixtures.mjs makes', () => {
  const r = spawnSync(process.execPath, [path.join(root, 'scripts/make-exif-fixtures.mjs'), '--check']);
  assert.equal(r.status, 0, r.stderr.toString());
});

test('native and wasm decode every oriented fixture to the same bytes, as displayed', (t) => {
  const dir = scratch(t);
  for (const name of ORIENTED) {
    const v = tagOf(name);
    const [w, h] = v >= 5 ? [43, 64] : [64, 43];
    // resize to the displayed size is a copy: the decoded pixels as a PNG.
    const outs = {};
    for (const kind of ['native', 'wasm']) {
      const out = path.join(dir, `${kind}-${name}.png`);
      const r = runCli(kind, ['resize', exif(name), `${w}x${h}`, '-o', out]);
      assert.equal(r.status, 0, `${kind} ${name}: ${r.stderr}`);
      assert.equal(r.stderr.toString(), '', `${kind} ${name}: no warning`);
      outs[kind] = readFileSync(out);
    }
    assert.ok(outs.native.equals(outs.wasm), `${name}: native and wasm PNGs differ`);
    const png = decodePng(outs.native);
    assert.deepEqual([png.width, png.height], [w, h], name);
    const img = M.decodeImage(readFileSync(exif(name)));
    assert.deepEqual(
      [img.width, img.height, img.orientation, img.oriented, img.warning],
      [w, h, v, v !== 1, null],
    );
    assert.ok(
      Buffer.from(rgba(png)).equals(Buffer.from(img.pixels)),
      `${name}: module pixels differ from the CLI's`,
    );
  }
});

test('threshold on an oriented photo: native and wasm write the same portrait PNG', (t) => {
  const dir = scratch(t);
  const outs = {};
  for (const kind of ['native', 'wasm']) {
    const out = path.join(dir, `${kind}.png`);
    const r = runCli(kind, ['threshold', exif('orientation-6.jpg'), '--method', 'slic', '-o', out]);
    assert.equal(r.status, 0, r.stderr.toString());
    outs[kind] = readFileSync(out);
  }
  assert.ok(outs.native.equals(outs.wasm));
  const png = decodePng(outs.native);
  assert.deepEqual([png.width, png.height], [43, 64]);
  const ignored = path.join(dir, 'ignored.png');
  const r = runCli('native', [
    'threshold',
    exif('orientation-6.jpg'),
    '--method',
    'slic',
    '--orientation',
    'ignore',
    '-o',
    ignored,
  ]);
  assert.equal(r.status, 0, r.stderr.toString());
  const p = decodePng(readFileSync(ignored));
  assert.deepEqual([p.width, p.height], [64, 43]);
});

for (const kind of ['native', 'wasm']) {
  test(`${kind} CLI: info prints the EXIF tag and the displayed size`, () => {
    let r = runCli(kind, ['info', exif('orientation-6.jpg')]);
    assert.equal(r.status, 0);
    assert.match(
      r.stdout.toString(),
      /jpeg 64x43, .*EXIF orientation 6 \(turned 90 degrees clockwise\), displayed 43x64/,
    );
    r = runCli(kind, ['info', exif('orientation-6.png'), '--json']);
    const j = JSON.parse(r.stdout.toString());
    assert.deepEqual(
      [
        j.width,
        j.height,
        j.orientation,
        j.orientationApplied,
        j.displayWidth,
        j.displayHeight,
        j.exifWarning,
      ],
      [64, 43, 6, true, 43, 64, ''],
    );
    r = runCli(kind, ['info', exif('orientation-8.jpg'), '--orientation', 'ignore', '--json']);
    assert.equal(JSON.parse(r.stdout.toString()).orientationApplied, false);
    r = runCli(kind, ['info', path.join(fixtures, 'small.jpg')]);
    assert.match(r.stdout.toString(), /no EXIF orientation/);
  });

  test(`${kind} CLI: malformed EXIF is one warning line, and the photo is used as stored`, () => {
    for (const name of BAD) {
      const r = runCli(kind, ['info', exif(name), '--json'], { timeout: 5000 });
      assert.equal(r.status, 0, `${name}: ${r.stderr}`);
      const lines = r.stderr.toString().split('\n').filter(Boolean);
      assert.equal(lines.length, 1, `${name}: ${r.stderr}`);
      assert.ok(lines[0].startsWith(`warning: ${exif(name)}: EXIF orientation ignored`), lines[0]);
      const j = JSON.parse(r.stdout.toString());
      assert.deepEqual([j.orientation, j.displayWidth, j.displayHeight], [0, 64, 43], name);
      assert.equal(j.exifWarning, lines[0].slice(`warning: ${exif(name)}: `.length));
      const quiet = runCli(kind, ['info', exif(name), '--orientation', 'ignore']);
      assert.equal(quiet.stderr.toString(), '', `${name}: ignore warns of nothing`);
    }
  });
}

test('the wasm module: probeImage, decodeImage options, sessions and their warnings', () => {
  const bytes = (name) => readFileSync(exif(name));
  const info = M.probeImage(bytes('orientation-5.jpg'));
  assert.deepEqual(
    [info.width, info.height, info.orientation, info.displayWidth, info.displayHeight],
    [64, 43, 5, 43, 64],
  );
  assert.equal(info.exifWarning, null);
  assert.match(M.probeImage(bytes('bad-offset.jpg')).exifWarning, /outside/);
  const stored = M.decodeImage(readFileSync(path.join(fixtures, 'small.jpg')));
  const ignored = M.decodeImage(bytes('orientation-7.jpg'), undefined, 'ignore');
  assert.deepEqual([ignored.width, ignored.oriented, ignored.orientation], [64, false, 7]);
  assert.ok(Buffer.from(ignored.pixels).equals(Buffer.from(stored.pixels)));
  assert.throws(() => M.decodeImage(bytes('orientation-7.jpg'), null, 'sideways'), /orientation/);
  const bad = M.decodeImage(bytes('bad-loop.jpg'));
  assert.match(bad.warning, /^EXIF orientation ignored.*loops/);
  assert.ok(Buffer.from(bad.pixels).equals(Buffer.from(stored.pixels)));

  const s = new M.Session();
  try {
    const r = s.loadImage(bytes('orientation-6.png'));
    assert.deepEqual(r, { width: 43, height: 64, orientation: 6, oriented: true, warning: null });
    assert.match(s.loadImage(bytes('bad-value-9.jpg')).warning, /value 9/);
    s.setParams({ orientation: 'ignore' });
    assert.deepEqual(s.loadImage(bytes('orientation-6.png')), {
      width: 64,
      height: 43,
      orientation: 6,
      oriented: false,
      warning: null,
    });
  } finally {
    s.delete();
  }
  // The abstraction's result carries the reference image's warning.
  const a = M.abstract(
    bytes('orientation-6.jpg'),
    'palette',
    { 'growth-budget': 200, 'palette-k': 2 },
    bytes('bad-type.jpg'),
  );
  assert.deepEqual([a.width, a.height], [43, 64]);
  assert.match(a.warning, /^reference image: EXIF orientation ignored/);
});
