// corpus.mjs - issue 9's determinism check over the whole photo corpus:
// every photo in ../shared/data, every segmenter, and thresholding with three
// seeds, run by the native CLI and by the wasm CLI under node; the output
// PNGs must be byte-identical and the reports' assignments identical, and the
// same native command twice must give the same bytes. Two test files share
// this (determinism-photos: the small photos; determinism-large: the 2-4 MP
// wallpapers), so node's test runner spreads them over both cores.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import { mkdtempSync, readFileSync, readdirSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { dataDir, needData, nativeCli, wasmCli, root } from './support.mjs';

export const SEGMENTERS = ['meanshift', 'fh', 'slic', 'slico', 'quickshift', 'regiongrowth'];
export const SEEDS = [1, 2, 3];

// Every photo (not the ground-truth label maps) in ../shared/data.
export function corpusPhotos() {
  if (!dataDir) return [];
  return readdirSync(dataDir)
    .filter((f) => /\.(jpe?g|png)$/i.test(f) && !/_gt\d+\.png$/.test(f))
    .sort();
}

function run(kind, args) {
  const cmd = kind === 'native' ? nativeCli : process.execPath;
  const argv = kind === 'native' ? args : [wasmCli, ...args];
  return new Promise((resolve) => {
    const p = spawn(cmd, argv, { cwd: root, env: process.env });
    let stderr = '';
    p.stderr.on('data', (d) => {
      stderr += d;
    });
    p.stdout.resume();
    const timer = setTimeout(() => p.kill('SIGKILL'), 600000);
    p.on('close', (status, signal) => {
      clearTimeout(timer);
      resolve({ status, signal, stderr });
    });
  });
}

// Native and wasm side by side (two processes at once).
async function both(args, out, label) {
  const [a, b] = await Promise.all([run('native', args(out + '-native')), run('wasm', args(out + '-wasm'))]);
  assert.equal(a.status, 0, `native ${label}: ${a.signal ?? ''} ${a.stderr}`);
  assert.equal(b.status, 0, `wasm ${label}: ${b.signal ?? ''} ${b.stderr}`);
}

// extra: {segmenter: [more CLI args]} (the large photos cap region growth).
export function defineCorpusTests(photos, extra = {}) {
  for (const photo of photos) {
    test(`native and wasm give identical bytes on ${photo}: every segmenter, threshold with 3 seeds`, async (t) => {
      if (!needData(t)) return;
      const input = path.join(dataDir, photo);
      const dir = mkdtempSync(path.join(tmpdir(), 'wt-corpus-'));
      t.after(() => rmSync(dir, { recursive: true, force: true }));
      for (const m of SEGMENTERS) {
        const out = path.join(dir, m);
        await both(
          (o) => ['segment', input, '--method', m, '-o', o + '.png', ...(extra[m] || [])],
          out,
          `${photo} ${m}`,
        );
        assert.ok(
          readFileSync(out + '-native.png').equals(readFileSync(out + '-wasm.png')),
          `${photo} segment --method ${m}: native and wasm label PNGs differ`,
        );
      }
      for (const seed of SEEDS) {
        const out = path.join(dir, `seed${seed}`);
        await both(
          (o) => ['threshold', input, '--seed', String(seed), '-o', o + '.png', '--report', o + '.json'],
          out,
          `${photo} threshold --seed ${seed}`,
        );
        assert.ok(
          readFileSync(out + '-native.png').equals(readFileSync(out + '-wasm.png')),
          `${photo} threshold --seed ${seed}: native and wasm PNGs differ`,
        );
        const ra = JSON.parse(readFileSync(out + '-native.json', 'utf8'));
        const rb = JSON.parse(readFileSync(out + '-wasm.json', 'utf8'));
        assert.ok(Array.isArray(ra.assignment) && ra.assignment.length === ra.regions);
        assert.deepEqual(
          rb.assignment,
          ra.assignment,
          `${photo} threshold --seed ${seed}: assignments differ`,
        );
      }
      // The same command twice gives the same bytes.
      const again = path.join(dir, 'again');
      const r = await run('native', ['threshold', input, '--seed', '1', '-o', again + '.png']);
      assert.equal(r.status, 0, r.stderr);
      assert.ok(
        readFileSync(again + '.png').equals(readFileSync(path.join(dir, 'seed1-native.png'))),
        `${photo}: the same threshold command twice gave different bytes`,
      );
    });
  }
}
