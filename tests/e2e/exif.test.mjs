// EXIF orientation in the browser: Chromium's own decoder (createImageBitmap,
// which honours the tag) turns every fixture of tests/data/exif/ the way the
// engine does, and the studio shows an oriented photo upright and a malformed
// one as stored with a notice.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { readFileSync } from 'node:fs';
import { openApp } from './support.mjs';
import { fixtures, loadModule } from '../node/support.mjs';

const exif = (name) => path.join(fixtures, 'exif', name);

test("the engine turns each fixture as Chromium's decoder does", async (t) => {
  const { page } = await openApp(t);
  const M = await loadModule();
  const browserDecode = (bytes, type) =>
    page.evaluate(
      async ({ bytes, type }) => {
        const bitmap = await createImageBitmap(new Blob([new Uint8Array(bytes)], { type }));
        const c = new OffscreenCanvas(bitmap.width, bitmap.height);
        c.getContext('2d').drawImage(bitmap, 0, 0);
        const d = c.getContext('2d').getImageData(0, 0, bitmap.width, bitmap.height).data;
        return { width: bitmap.width, height: bitmap.height, data: Array.from(d) };
      },
      { bytes: Array.from(bytes), type },
    );
  // Mean absolute difference per channel (JPEG decoders differ by a level or two).
  const meanDiff = (a, b) => {
    let sum = 0;
    for (let i = 0; i < a.length; i++) if (i % 4 !== 3) sum += Math.abs(a[i] - b[i]);
    return sum / ((a.length * 3) / 4);
  };
  const names = [1, 2, 3, 4, 5, 6, 7, 8].map((v) => `orientation-${v}.jpg`).concat('orientation-6.png');
  for (const name of names) {
    const bytes = readFileSync(exif(name));
    const ours = M.decodeImage(bytes);
    const theirs = await browserDecode(bytes, name.endsWith('.png') ? 'image/png' : 'image/jpeg');
    assert.deepEqual([theirs.width, theirs.height], [ours.width, ours.height], name);
    // Against ours and against every other orientation of the same pixels:
    // ours must be by far the closest.
    const d = meanDiff(ours.pixels, theirs.data);
    assert.ok(d < 3, `${name}: mean difference ${d.toFixed(2)}`);
    for (let v = 1; v <= 8; v++) {
      const other = M.decodeImage(readFileSync(exif(`orientation-${v}.jpg`)));
      if (other.width !== ours.width || v === ours.orientation) continue;
      const dv = meanDiff(other.pixels, theirs.data);
      assert.ok(
        dv > 3 * d + 5,
        `${name}: orientation ${v} is as close (${dv.toFixed(2)} vs ${d.toFixed(2)})`,
      );
    }
  }
});

test('the studio shows an oriented photo upright and a malformed one with a notice', async (t) => {
  const { page, problems } = await openApp(t);
  await page.waitForSelector('body[data-state="done"]', { timeout: 30000 });
  await page.setInputFiles('#file', exif('orientation-6.jpg'));
  await page.waitForFunction(() => document.body.dataset.orientation === '6', null, { timeout: 20000 });
  await page.waitForFunction(() => document.getElementById('view').width === 43, null, { timeout: 20000 });
  assert.equal(await page.$eval('#view', (c) => c.height), 64);
  assert.equal(await page.$eval('#notice', (n) => n.hidden), true);
  await page.setInputFiles('#file', exif('bad-loop.jpg'));
  await page.waitForFunction(() => document.getElementById('view').width === 64, null, { timeout: 20000 });
  await page.waitForSelector('#notice:not([hidden])');
  assert.match(await page.textContent('#notice'), /bad-loop\.jpg: EXIF orientation ignored.*loops/);
  assert.equal(await page.getAttribute('body', 'data-orientation'), '0');
  // The control for the parameter is there (Photo › Decoding) with both choices.
  const choices = await page.$$eval('select', (sels) =>
    sels.map((s) => Array.from(s.options, (o) => o.value).join(',')),
  );
  assert.ok(choices.includes('apply,ignore'), choices.join(' | '));
  assert.deepEqual(problems, []);
});
