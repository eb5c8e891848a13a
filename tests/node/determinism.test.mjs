// Native vs wasm: the same CLI command on the same photos gives
// byte-identical output files and stdout, and the same command twice gives
// the same bytes. Each case lists the command and the files it writes.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { runCli, dataDir, needData, fixtures } from './support.mjs';

// {name, args(photo, out) -> argv, files: [suffixes written under out], stdout: compare stdout?}
export const cases = [
  { name: 'info', args: (p) => ['info', p, '--json'], files: [], stdout: true },
  {
    name: 'blur (decode, CIELAB, Gaussian, back to sRGB)',
    args: (p, out) => ['blur', p, '--sigma', '2.5', '-o', out + '.png'],
    files: ['.png'],
  },
  { name: 'resize', args: (p, out) => ['resize', p, '97x61', '-o', out + '.png'], files: ['.png'] },
  ...['meanshift', 'fh', 'slic', 'slico', 'quickshift', 'regiongrowth'].map((m) => ({
    name: `segment --method ${m}`,
    args: (p, out) => [
      'segment',
      p,
      '--method',
      m,
      '-o',
      out + '.png',
      ...(m === 'regiongrowth' ? ['--growth-budget', '3000'] : []),
    ],
    files: ['.png'],
  })),
  ...[1, 2, 3].map((seed) => ({
    name: `threshold (mean shift regions) --seed ${seed}`,
    args: (p, out) => ['threshold', p, '--seed', String(seed), '-o', out + '.png', '--report', out + '.json'],
    files: ['.png'],
    compare: (a, b) => assert.deepEqual(JSON.parse(b).assignment, JSON.parse(a).assignment),
    extra: ['.json'],
  })),
  {
    name: 'threshold --svg with graph OPEN/CLOSE and edge lines',
    args: (p, out) => [
      'threshold',
      p,
      '-o',
      out + '.png',
      '--svg',
      out + '.svg',
      '--open',
      '1',
      '--close',
      '1',
      '--edge-lines',
      '0.3',
    ],
    files: ['.png', '.svg'],
  },
  ...['black', 'white'].map((colour) => ({
    name: `threshold --connect ${colour} (frame, bridges; PNG, SVG, report)`,
    args: (p, out) => [
      'threshold',
      p,
      '--connect',
      colour,
      '--frame',
      '2',
      '--edge-lines',
      '0.3',
      '-o',
      out + '.png',
      '--svg',
      out + '.svg',
      '--report',
      out + '.json',
    ],
    files: ['.png', '.svg'],
    compare: (a, b) => assert.deepEqual(JSON.parse(b).connect, JSON.parse(a).connect),
    extra: ['.json'],
  })),
  {
    name: 'trace (Selinger tracer: SVG, PNG from the vector at 2x, PBM)',
    args: (p, out) => [
      'trace',
      p,
      '-o',
      out + '.svg',
      '--png',
      out + '.png',
      '--scale',
      '2',
      '--pbm',
      out + '.pbm',
    ],
    files: ['.svg', '.png', '.pbm'],
  },
  // Region growth (GI 2020) with a growth budget so the photos take a second,
  // not minutes (the paper-exact path is the same code without the cap).
  {
    name: 'abstract rdp + svg + overlay (region growth, budget 3000)',
    args: (p, out) => [
      'abstract',
      p,
      '--style',
      'rdp',
      '--growth-budget',
      '3000',
      '-o',
      out + '.png',
      '--svg',
      out + '.svg',
      '--regions-overlay',
      out + '-regions.png',
    ],
    files: ['.png', '.svg', '-regions.png'],
  },
  {
    name: 'abstract palette from the photo itself (region growth, budget 3000)',
    args: (p, out) => [
      'abstract',
      p,
      '--style',
      'palette',
      '--palette-from',
      p,
      '--k',
      '5',
      '--growth-budget',
      '3000',
      '-o',
      out + '.png',
    ],
    files: ['.png'],
  },
];

// A landscape and a portrait BSDS photo and the tiny rose; the whole
// corpus runs in the reliability tier (see README).
const photos = dataDir
  ? ['imagemagick_rose.png', 'bsds_3096.jpg', 'bsds_189080.jpg'].map((f) => path.join(dataDir, f))
  : [];

function runCase(kind, c, photo, dir) {
  const out = path.join(dir, kind);
  const r = runCli(kind, c.args(photo, out), { timeout: 300000 });
  assert.equal(r.status, 0, `${kind} ${c.name} ${photo}: ${r.stderr}`);
  return {
    stdout: r.stdout,
    files: c.files.map((s) => readFileSync(out + s)),
    extra: (c.extra || []).map((s) => readFileSync(out + s, 'utf8')),
  };
}

for (const c of cases) {
  test(`native and wasm give identical bytes: ${c.name}`, (t) => {
    const inputs = [path.join(fixtures, 'small.png')];
    if (needData(t)) inputs.push(...photos);
    const dir = mkdtempSync(path.join(tmpdir(), 'wt-det-'));
    t.after(() => rmSync(dir, { recursive: true, force: true }));
    for (const photo of inputs) {
      const a = runCase('native', c, photo, dir);
      const b = runCase('wasm', c, photo, dir);
      if (c.stdout) assert.equal(b.stdout.toString(), a.stdout.toString(), `${c.name} ${photo}`);
      c.files.forEach((s, i) => assert.ok(a.files[i].equals(b.files[i]), `${c.name} ${photo} ${s}`));
      if (c.compare) c.compare(a.extra[0], b.extra[0]);
      if (photo === inputs[0]) {
        const again = runCase('native', c, photo, dir);
        c.files.forEach((s, i) => assert.ok(a.files[i].equals(again.files[i]), `rerun ${s}`));
      }
    }
  });
}
