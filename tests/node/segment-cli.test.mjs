// wholetone segment (issue 3, seg-core): native and wasm CLIs give
// byte-identical label PNGs, overlays and JSON (timings and memory aside)
// for FH and SLIC/SLICO, and bad feature / ground-truth maps fail with one
// line and exit status 2.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { runCli, dataDir, needData, fixtures } from './support.mjs';

const methods = [
  ['fh'],
  ['fh', '--fh-graph', '4-connected'],
  ['slic'],
  ['slico'],
  ['slic', '--slic-merge', 'similar'],
];

const stable = (stdout) => {
  const j = JSON.parse(stdout.toString());
  delete j.timings;
  delete j.cpuTimings;
  delete j.peakRssKb;
  return j;
};

test('segment: native and wasm give identical labels, overlays and JSON', (t) => {
  const inputs = [[path.join(fixtures, 'small.png'), null]];
  if (needData(t)) {
    inputs.push([path.join(dataDir, 'bsds_3096.jpg'), path.join(dataDir, 'bsds_3096_gt1.png')]);
  }
  const dir = mkdtempSync(path.join(tmpdir(), 'wt-seg-'));
  t.after(() => rmSync(dir, { recursive: true, force: true }));
  for (const [photo, gt] of inputs) {
    for (const m of methods) {
      const outs = {};
      for (const kind of ['native', 'wasm']) {
        const out = path.join(dir, kind);
        const args = [
          'segment',
          photo,
          '--method',
          ...m,
          '--json',
          '-o',
          `${out}-l.png`,
          '--overlay',
          `${out}-o.png`,
          ...(gt ? ['--eval', gt, '--features', gt] : []),
        ];
        const r = runCli(kind, args, { timeout: 300000 });
        assert.equal(r.status, 0, `${kind} ${args.join(' ')}: ${r.stderr}`);
        outs[kind] = {
          json: stable(r.stdout),
          labels: readFileSync(`${out}-l.png`),
          overlay: readFileSync(`${out}-o.png`),
        };
      }
      const what = `${m.join(' ')} on ${path.basename(photo)}`;
      assert.deepEqual(outs.wasm.json, outs.native.json, what);
      assert.ok(outs.wasm.labels.equals(outs.native.labels), `labels ${what}`);
      assert.ok(outs.wasm.overlay.equals(outs.native.overlay), `overlay ${what}`);
      assert.ok(outs.native.json.regions >= 1 && outs.native.json.edges >= 0, what);
    }
  }
});

test('segment: wrong-sized or unreadable feature and ground-truth maps exit 2 with one line', (t) => {
  if (!needData(t)) return;
  const photo = path.join(dataDir, 'bsds_3096.jpg');
  const portrait = path.join(dataDir, 'bsds_189080_gt1.png'); // 321x481, photo is 481x321
  const cases = [
    [['--features', portrait], /feature map is 321x481 but the image is 481x321/],
    [['--eval', portrait], /ground truth is 321x481 but the image is 481x321/],
    [['--features', path.join(fixtures, 'bad/truncated.png')], /truncated\.png/],
    [['--eval', path.join(fixtures, 'bad/text.png')], /text\.png/],
    [['--eval', path.join(dataDir, 'no-such-file.png')], /no-such-file\.png/],
    [['--method', 'slic', '--slic-region-size', '0'], /slic-region-size/],
    [['--fh-k', '-1'], /fh-k/],
  ];
  for (const [extra, re] of cases) {
    for (const kind of ['native', 'wasm']) {
      const r = runCli(kind, ['segment', photo, '--method', 'fh', ...extra]);
      const err = r.stderr.toString();
      assert.equal(r.status, 2, `${kind} ${extra.join(' ')}: status ${r.status} ${err}`);
      assert.match(err, re, `${kind} ${extra.join(' ')}`);
      assert.equal(err.trim().split('\n').length, 1, `one line: ${err}`);
    }
  }
});
