// Phone-sized photos in the studio (issue 15): a 12 MP JPEG whose EXIF says
// "rotate 90° clockwise" (orientation 6) opens in portrait, is optimised at
// a working copy of about a megapixel, exports at its full 3000x4000 size,
// and a fix made before a change of the working size still holds after it.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { openApp, canvasPixels } from './support.mjs';
import { bigJpeg } from './big-photo.mjs';

const waitDone = (page, timeout = 120000) => page.waitForSelector('body[data-state="done"]', { timeout });
const pngSize = (buf) => ({ width: buf.readUInt32BE(16), height: buf.readUInt32BE(20) });

test('studio: a 12 MP EXIF-rotated JPEG, working copy, full-size export, fixes across working sizes', async (t) => {
  const { page, problems } = await openApp(t);
  await waitDone(page);
  const { file } = await bigJpeg(page, { width: 4000, height: 3000, orientation: 6 });

  await page.setInputFiles('#file', file);
  await page.waitForFunction(() => /working at/.test(document.getElementById('status').textContent), null, {
    timeout: 60000,
  });
  await waitDone(page);
  const view = await canvasPixels(page, '#view');
  assert.ok(view.height > view.width, `portrait: ${view.width}x${view.height}`);
  assert.ok(view.width * view.height <= 1e6, `about a megapixel: ${view.width}x${view.height}`);
  assert.ok(view.width * view.height > 0.9e6);
  assert.match(
    await page.textContent('#status'),
    new RegExp(`working at ${view.width}×${view.height} of 3000×4000`),
  );

  // Fix a region black near the middle (a click cycles free -> black).
  const box = await page.locator('#view').boundingBox();
  const at = { x: box.width * 0.5, y: box.height * 0.55 };
  const runs = Number(await page.getAttribute('body', 'data-progress'));
  await page.locator('#view').click({ position: at });
  await page.waitForFunction(() => /1 fixed region/.test(document.getElementById('fix-count').textContent));
  // The run the fix reheats, to its end (not the 'done' of the run before).
  await page.waitForFunction(
    (n) => Number(document.body.dataset.progress) > n && document.body.dataset.state === 'done',
    runs,
    { timeout: 120000 },
  );
  const blackAt = async () => {
    const px = await canvasPixels(page, '#view');
    const x = Math.floor((at.x / box.width) * px.width),
      y = Math.floor((at.y / box.height) * px.height);
    return px.data[(y * px.width + x) * 4] === 0;
  };
  assert.ok(await blackAt(), 'the fixed region is black');

  // A smaller working size: re-segmented, the fix (in photo pixels) holds.
  const frames = Number(await page.getAttribute('body', 'data-frames'));
  await page.fill('[data-param="working-pixels"] input[type=number]', '250000');
  await page.dispatchEvent('[data-param="working-pixels"] input[type=number]', 'change');
  await page.waitForFunction(
    (n) =>
      Number(document.body.dataset.frames) > n &&
      document.getElementById('view').width * document.getElementById('view').height <= 250000,
    frames,
    { timeout: 60000 },
  );
  await waitDone(page);
  const small = await canvasPixels(page, '#view');
  assert.ok(small.width * small.height <= 250000, `${small.width}x${small.height}`);
  assert.match(await page.textContent('#fix-count'), /1 fixed region/);
  assert.ok(await blackAt(), 'the fix survived the new working size');

  // Exports come at the photo's full, displayed size.
  const [png] = await Promise.all([page.waitForEvent('download'), page.click('#export-png')]);
  assert.deepEqual(pngSize(readFileSync(await png.path())), { width: 3000, height: 4000 });
  const [svg] = await Promise.all([page.waitForEvent('download'), page.click('#export-svg')]);
  assert.match(readFileSync(await svg.path(), 'utf8'), /viewBox="0 0 3000 4000"/);
  assert.deepEqual(problems, []);
});
