// Issue 21 in the browser: Cancel keeps a consistent state at every point
// (the first decoding and segmentation after a reload, a restore, twice in a
// row), and a photo still being opened at a reload is offered, not lost.
// After a Cancel either the previous photo is fully back (with its fixes) or
// no photo is open and the page says so and offers it; never "restored" over
// an empty engine. The photos are a 40 MP JPEG made in the page, so decoding
// and segmenting take long enough to be caught.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, openHugePhoto, clickCancelTimed } from './support.mjs';

const W = 7300,
  H = 5470;
const text = (page, id) => page.textContent(`#${id}`);
const waitDone = (page, timeout = 60000) => page.waitForSelector('body[data-state="done"]', { timeout });

// The name in IndexedDB under key ('last': the adopted photo; 'opening').
function storedName(page, key) {
  return page.evaluate(
    (k) =>
      new Promise((resolve) => {
        const req = indexedDB.open('wholetone', 1);
        req.onupgradeneeded = () => req.result.createObjectStore('photo');
        req.onsuccess = () => {
          const db = req.result;
          const get = db.transaction('photo', 'readonly').objectStore('photo').get(k);
          get.onsuccess = () => {
            db.close();
            resolve(get.result ? get.result.name : null);
          };
          get.onerror = () => resolve(null);
        };
        req.onerror = () => resolve(null);
      }),
    key,
  );
}
async function waitStored(page, key, name) {
  for (let i = 0; i < 200; ++i) {
    if ((await storedName(page, key)) === name) return;
    await page.waitForTimeout(100);
  }
  assert.fail(`IndexedDB '${key}' never became ${name}`);
}
// The 40 MP photo's picture is there ("Done (working at WxH of 7300×5470)").
const waitHugeDone = (page) =>
  page.waitForFunction(
    () =>
      document.body.dataset.state === 'done' &&
      /of 7300×5470/.test(document.getElementById('status').textContent),
    null,
    { timeout: 120000 },
  );
// Opens the 40 MP photo, waits until it is adopted, and fixes one region.
async function hugeWithFix(page) {
  await openHugePhoto(page, W, H);
  await waitHugeDone(page);
  await waitStored(page, 'last', 'huge.jpg');
  await page.locator('#view').click({ position: { x: 30, y: 30 } });
  await page.waitForFunction(() => /1 fixed region/.test(document.getElementById('fix-count').textContent));
  await page.waitForFunction(() => JSON.parse(localStorage.getItem('wholetone-settings')).fixes.length === 1);
}
async function cancelNow(page) {
  await page.waitForFunction(() => !document.getElementById('cancel').hidden, null, { timeout: 60000 });
  const ms = await clickCancelTimed(page);
  assert.ok(ms < 1000, `cancel took ${ms} ms`);
  return ms;
}

test('cancel: the first decoding and segmentation after a reload; nothing stored is lost', async (t) => {
  const { page, problems } = await openApp(t);
  await waitDone(page);
  await hugeWithFix(page);

  // 1. Reload, Cancel while the saved photo is decoded again: no photo is
  // open, the page says so and offers it, and the saved fix stays saved.
  await page.reload();
  await page.waitForFunction(
    () => /Decoding huge\.jpg/.test(document.getElementById('status').textContent),
    null,
    {
      timeout: 60000,
    },
  );
  t.diagnostic(`cancel during the first decoding: ${await cancelNow(page)} ms`);
  await page.waitForFunction(
    () =>
      /no photo is open/i.test(document.getElementById('status').textContent) &&
      document.body.dataset.cancels,
  );
  await page.waitForSelector('#reopen-offer:not([hidden])');
  assert.match(
    await text(page, 'reopen-text'),
    /Opening huge\.jpg was cancelled; its 1 fix and your settings are kept/,
  );
  assert.doesNotMatch(await text(page, 'status'), /restored|is back/);
  assert.match(await text(page, 'fix-count'), /No fixed regions/);
  assert.ok(await page.isHidden('#error'), await text(page, 'error'));
  // The engine restarts with no photo: the status still says so.
  await page.waitForFunction(() => Number(document.body.dataset.respawns) >= 1);
  assert.match(await text(page, 'status'), /no photo is open/);
  assert.equal(await storedName(page, 'last'), 'huge.jpg');
  assert.equal(
    (await page.evaluate(() => JSON.parse(localStorage.getItem('wholetone-settings')))).fixes.length,
    1,
    'the saved fix is kept',
  );

  // 2. A reload does not start the cancelled opening again: it offers it.
  await page.reload();
  await page.waitForSelector('#reopen-offer:not([hidden])', { timeout: 30000 });
  assert.match(await text(page, 'reopen-text'), /huge\.jpg was not opened again.*its 1 fix/);
  assert.match(await text(page, 'status'), /No photo is open/);
  await page.waitForTimeout(500);
  assert.equal(await page.getAttribute('body', 'data-state'), 'empty');

  // 3. "Open it": the photo with its fix. Then a larger working copy, so
  // its segmentation takes long enough to be caught after the next reload.
  await page.click('#reopen');
  await waitDone(page);
  await page.waitForFunction(() => /1 fixed region/.test(document.getElementById('fix-count').textContent));
  const segs = Number(await page.getAttribute('body', 'data-segmentations'));
  await page.fill('[data-param="working-pixels"] input[type=number]', '6000000');
  await page.dispatchEvent('[data-param="working-pixels"] input[type=number]', 'change');
  await page.waitForFunction(
    (n) => Number(document.body.dataset.segmentations) > n && document.body.dataset.state === 'done',
    segs,
    { timeout: 120000 },
  );
  assert.match(await text(page, 'fix-count'), /1 fixed region/);

  // 4. Reload, Cancel during the first segmentation: the same.
  await page.reload();
  await page.waitForSelector('body[data-state="segmenting"]', { timeout: 60000 });
  t.diagnostic(`cancel during the first segmentation: ${await cancelNow(page)} ms`);
  await page.waitForSelector('#reopen-offer:not([hidden])');
  assert.match(await text(page, 'reopen-text'), /Opening huge\.jpg was cancelled; its 1 fix/);
  assert.match(await text(page, 'status'), /no photo is open/);
  // An export or a view change with no photo: a plain message, not an engine error.
  await page.click('#export-png');
  await page.waitForFunction(() => /Open a photo first/.test(document.getElementById('status').textContent));
  assert.ok(await page.isHidden('#error'), await text(page, 'error'));

  // 5. A reload offers it; "Open it" brings it back with its fix and the larger working copy.
  await page.reload();
  await page.waitForSelector('#reopen-offer:not([hidden])', { timeout: 30000 });
  await page.click('#reopen');
  await waitDone(page, 120000);
  assert.match(await text(page, 'fix-count'), /1 fixed region/);
  assert.match(await text(page, 'status'), /working at \d+×\d+ of 7300×5470/);
  assert.deepEqual(problems, []);
});

test('cancel: twice in a row (during the restore the first one started); the previous photo is fully back', async (t) => {
  const { page, problems } = await openApp(t);
  await waitDone(page);
  await hugeWithFix(page);
  // A second photo, cancelled while it decodes: the huge photo is restored,
  // which takes a while (it is decoded and segmented again)...
  await openHugePhoto(page, W - 100, H - 100);
  await page.waitForFunction(
    () => /Decoding huge\.jpg/.test(document.getElementById('status').textContent),
    null,
    {
      timeout: 60000,
    },
  );
  t.diagnostic(`first cancel: ${await cancelNow(page)} ms`);
  // ... and Cancel during that restore: restored again, with its fix.
  t.diagnostic(`second cancel, during the restore: ${await cancelNow(page)} ms`);
  await page.waitForFunction(
    () =>
      document.body.dataset.cancels === '2' &&
      /Cancelled; huge\.jpg is back with its 1 fix/.test(document.getElementById('notice').textContent),
    null,
    { timeout: 120000 },
  );
  await waitDone(page);
  assert.match(await text(page, 'fix-count'), /1 fixed region/);
  assert.ok(await page.isHidden('#error'), await text(page, 'error'));
  assert.ok(await page.isHidden('#reopen-offer'));
  assert.equal(await storedName(page, 'last'), 'huge.jpg');
  assert.deepEqual(problems, []);
});

test('reload while a photo is still being opened: the previous photo comes back and the new one is offered', async (t) => {
  const { page, problems } = await openApp(t);
  await waitDone(page);
  await page.locator('#view').click({ position: { x: 20, y: 20 } });
  await page.waitForFunction(() => /1 fixed region/.test(document.getElementById('fix-count').textContent));
  await waitStored(page, 'last', 'chelsea.png');
  await openHugePhoto(page, W, H);
  await page.waitForFunction(() => /huge\.jpg/.test(document.getElementById('status').textContent), null, {
    timeout: 60000,
  });
  await waitStored(page, 'opening', 'huge.jpg');
  await page.reload();
  await waitDone(page);
  await page.waitForSelector('#reopen-offer:not([hidden])');
  assert.match(await text(page, 'reopen-text'), /huge\.jpg was still being opened when the page was closed/);
  assert.match(await text(page, 'fix-count'), /1 fixed region/, 'the previous photo came back with its fix');
  // Not now: forgotten, and not offered again.
  await page.click('#reopen-dismiss');
  assert.ok(await page.isHidden('#reopen-offer'));
  for (let i = 0; i < 50 && (await storedName(page, 'opening')); ++i) await page.waitForTimeout(100);
  await page.reload();
  await waitDone(page);
  await page.waitForTimeout(300);
  assert.ok(await page.isHidden('#reopen-offer'));
  // Again, and this time "Open it": the new photo opens and is adopted.
  await openHugePhoto(page, W, H);
  await waitStored(page, 'opening', 'huge.jpg');
  await page.reload();
  await page.waitForSelector('#reopen-offer:not([hidden])', { timeout: 60000 });
  await page.click('#reopen');
  await waitHugeDone(page);
  await waitStored(page, 'last', 'huge.jpg');
  for (let i = 0; i < 50 && (await storedName(page, 'opening')); ++i) await page.waitForTimeout(100);
  assert.equal(await storedName(page, 'opening'), null);
  assert.deepEqual(problems, []);
});
