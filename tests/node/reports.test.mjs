// One pipeline, one report writer: the CLI's `threshold` and the wasm
// Session (what the page and the embedding API run) give the same report for
// the same inputs - fixes from a file, given labels, features - apart from
// wall-clock timings. (threshold/report.h, threshold/session.h)
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { loadModule, fixtures, runCli } from './support.mjs';

const M = await loadModule();
const small = readFileSync(path.join(fixtures, 'small.png'));

function withoutClock(report) {
  const r = structuredClone(report);
  delete r.timings;
  delete r.cpuTimings;
  return r;
}

// The CLI's report and the wasm session's, for the same parameters and
// inputs; `prepare(session)` does in wasm what `cliArgs` does on the CLI.
function bothReports(t, cliArgs, values, prepare) {
  const dir = mkdtempSync(path.join(tmpdir(), 'wt-reports-'));
  t.after(() => rmSync(dir, { recursive: true, force: true }));
  const args = cliArgs(dir);
  const flags = Object.entries(values).flatMap(([k, v]) => [`--${k}`, String(v)]);
  const cli = runCli('native', [
    'threshold',
    path.join(fixtures, 'small.png'),
    ...flags,
    ...args,
    '-o',
    path.join(dir, 'bw.png'),
    '--report',
    path.join(dir, 'report.json'),
  ]);
  assert.equal(cli.status, 0, cli.stderr.toString());
  const s = new M.Session();
  try {
    s.loadImage(small);
    s.setParams(values);
    prepare(s, dir);
    while (!s.step(1e9).done);
    return {
      cli: JSON.parse(readFileSync(path.join(dir, 'report.json'), 'utf8')),
      wasm: JSON.parse(s.reportJson()),
      png: readFileSync(path.join(dir, 'bw.png')),
      wasmPng: Buffer.from(s.exportPng()),
    };
  } finally {
    s.delete();
  }
}

const values = { method: 'slic', 'slic-region-size': 6, 'w-area': 1, 'target-area': 0.4 };

test('threshold --fix: CLI and wasm give the same report and picture', (t) => {
  const fixes = JSON.stringify({
    fixes: [
      { region: 0, value: 'black' },
      { x: 40, y: 20, value: 'white' },
    ],
  });
  const r = bothReports(
    t,
    (dir) => {
      writeFileSync(path.join(dir, 'fixes.json'), fixes);
      return ['--fix', path.join(dir, 'fixes.json')];
    },
    values,
    (s) => {
      s.segment();
      s.setFixes(fixes);
    },
  );
  assert.equal(r.wasm.fixes.length, 2);
  assert.equal(r.wasm.assignment[0], 1);
  assert.deepEqual(withoutClock(r.cli), withoutClock(r.wasm));
  assert.ok(r.png.equals(r.wasmPng), 'the same PNG');
});

test('threshold --labels: CLI and wasm give the same report', (t) => {
  const r = bothReports(
    t,
    (dir) => {
      const labels = path.join(dir, 'labels.png');
      assert.equal(
        runCli('native', ['segment', path.join(fixtures, 'small.png'), '--method', 'fh', '-o', labels])
          .status,
        0,
      );
      return ['--labels', labels];
    },
    values,
    (s, dir) => {
      s.useLabels(readFileSync(path.join(dir, 'labels.png')));
      s.segment();
    },
  );
  assert.equal(r.wasm.segmenter, 'labels');
  assert.deepEqual(withoutClock(r.cli), withoutClock(r.wasm));
});

test('fix lists through wasm: malformed or out-of-range lists are JS Errors and change nothing', () => {
  const s = new M.Session();
  try {
    s.loadImage(small);
    s.setParams(values);
    assert.throws(() => s.setFixes('[]'), /not segmented/);
    s.segment();
    s.setFixes([{ region: 1, value: 1 }]);
    for (const [list, re] of [
      ['[{"region":99999,"value":1}]', /fixes: fix 0: region 99999 is outside 0\.\.\d+/],
      ['[{"x":64,"y":0,"value":0}]', /pixel \(64, 0\) is outside the 64x43 image/],
      ['[{"region":1}]', /fix 0 has no "value"/],
      ['{', /fixes: /],
      [[{ region: 1, value: 'grey' }], /"value" must be/],
    ]) {
      assert.throws(
        () => s.setFixes(list),
        (e) => e instanceof Error && re.test(e.message),
        String(list),
      );
      assert.deepEqual(
        s.fixes().map((f) => f.value),
        ['black'],
        'the earlier fixes stay',
      );
    }
  } finally {
    s.delete();
  }
});
