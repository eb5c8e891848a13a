// Issue 20: an exported SVG looks like the PNG on any background: a white
// rectangle under the black shapes by default, none with --svg-background
// transparent (for cutters and plotters); the same bytes natively and in
// wasm, and the same bytes run after run.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { fixtures, runCli } from './support.mjs';

const small = path.join(fixtures, 'small.png');

test('threshold --svg: a white background rectangle by default, none when transparent', (t) => {
  const dir = mkdtempSync(path.join(tmpdir(), 'wt-svgbg-'));
  t.after(() => rmSync(dir, { recursive: true, force: true }));
  const svgOf = (kind, name, extra = []) => {
    const out = path.join(dir, `${kind}-${name}.svg`);
    const r = runCli(kind, [
      'threshold',
      small,
      '-o',
      path.join(dir, `${kind}-${name}.png`),
      '--svg',
      out,
      ...extra,
    ]);
    assert.equal(r.status, 0, r.stderr.toString());
    return readFileSync(out, 'utf8');
  };
  const white = svgOf('native', 'white');
  const m = /viewBox="0 0 (\d+) (\d+)">\n<rect width="(\d+)" height="(\d+)" fill="#fff"\/>\n<g /.exec(white);
  assert.ok(m, white.slice(0, 300));
  assert.equal(m[3], m[1]);
  assert.equal(m[4], m[2]);
  const transparent = svgOf('native', 'transparent', ['--svg-background', 'transparent']);
  assert.doesNotMatch(transparent, /<rect /);
  // The rectangle is the only difference.
  assert.equal(white.replace(/<rect [^>]*\/>\n/, ''), transparent);
  assert.equal(svgOf('native', 'again'), white, 'deterministic');
  assert.equal(svgOf('wasm', 'white'), white, 'wasm writes the same bytes');
  const bad = runCli('native', [
    'threshold',
    small,
    '-o',
    path.join(dir, 'x.png'),
    '--svg-background',
    'pink',
  ]);
  assert.equal(bad.status, 2);
  assert.match(bad.stderr.toString(), /svg-background.*white\|transparent/);
});
