// Issue 21 in the browser: no allowed setting hangs the page. A
// segmentation the engine estimates as long (segment/cost.h; here mean
// shift with speed-up "none" and a spatial bandwidth of 96, minutes on the
// sample) is asked for first, a reload asks again instead of running it,
// "Run it" shows progress and can be cancelled, an export asked for
// meanwhile says it waits, and a new photo replaces the long run at once.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, clickCancelTimed } from './support.mjs';

const text = (page, id) => page.textContent(`#${id}`);
const waitDone = (page, timeout = 60000) => page.waitForSelector('body[data-state="done"]', { timeout });
async function setLongSettings(page) {
  await page.fill('[data-param="hs"] input[type=number]', '96');
  await page.dispatchEvent('[data-param="hs"] input[type=number]', 'change');
  await page.selectOption('[data-param="ms-speedup"] select', 'none');
}
const shownValue = (page, name) =>
  page.$eval(`[data-param="${name}"] input, [data-param="${name}"] select`, (e) => e.value);

test('long settings: asked for first, asked again after a reload, progress, Cancel, a new photo replaces the run', async (t) => {
  const { page, problems } = await openApp(t);
  await waitDone(page);
  const openAdvanced = () => page.$eval('#advanced', (d) => (d.open = true)); // the segmentation controls
  await openAdvanced();
  const segs = Number(await page.getAttribute('body', 'data-segmentations'));

  // 1. The question, with the estimate and the cause in the registry's words;
  // nothing runs meanwhile and the picture stays.
  await setLongSettings(page);
  await page.waitForSelector('#long-offer:not([hidden])', { timeout: 30000 });
  assert.match(
    await text(page, 'long-text'),
    /about \d+ (minutes|seconds|hours) \(Spatial bandwidth 96 with Mean shift speed-up none at 451x300 pixels\)/,
  );
  assert.equal(await page.getAttribute('body', 'data-state'), 'asking');
  assert.match(await text(page, 'status'), /Waiting for your answer/);
  assert.equal(Number(await page.getAttribute('body', 'data-segmentations')), segs);

  // 2. A reload asks again (the settings were saved as shown), it does not run.
  await page.reload();
  await page.waitForSelector('#long-offer:not([hidden])', { timeout: 30000 });
  await openAdvanced();
  assert.equal(await shownValue(page, 'hs'), '96');
  assert.equal(await shownValue(page, 'ms-speedup'), 'none');
  assert.match(await text(page, 'long-keep'), /Use the default settings/); // nothing segmented yet
  await page.click('#long-keep');
  await waitDone(page);
  assert.equal(await shownValue(page, 'hs'), '7');
  assert.equal(await shownValue(page, 'ms-speedup'), 'high');
  assert.ok(await page.isHidden('#error'), await text(page, 'error'));

  // 3. Run it: progress in the status, an export asked for meanwhile says it
  // waits, Cancel within a second goes back to the settings that finished.
  await setLongSettings(page);
  await page.waitForSelector('#long-offer:not([hidden])', { timeout: 30000 });
  assert.match(await text(page, 'long-keep'), /Keep the last settings/);
  await page.click('#long-run');
  await page.waitForFunction(
    () => /Segmenting 451 × 300 … \d+ %/.test(document.getElementById('status').textContent),
    null,
    { timeout: 30000 },
  );
  await page.click('#export-png');
  await page.waitForFunction(() =>
    /The PNG export will run when the segmentation is finished/.test(
      document.getElementById('status').textContent,
    ),
  );
  await page.waitForFunction(() => !document.getElementById('cancel').hidden);
  const ms = await clickCancelTimed(page);
  assert.ok(ms < 1000, `cancel took ${ms} ms`);
  await page.waitForFunction(() =>
    /The PNG export was cancelled/.test(document.getElementById('notice').textContent),
  );
  await waitDone(page);
  assert.equal(await shownValue(page, 'hs'), '7');
  assert.equal(await shownValue(page, 'ms-speedup'), 'high');

  // 4. Run it again, then open the other sample: the long run is replaced at
  // once (not waited for), and the new photo asks for itself.
  await setLongSettings(page);
  await page.waitForSelector('#long-offer:not([hidden])', { timeout: 30000 });
  await page.click('#long-run');
  await page.waitForFunction(() =>
    /Segmenting 451 × 300 … \d+ %/.test(document.getElementById('status').textContent),
  );
  await page.waitForTimeout(1200); // long enough to be replaced rather than waited for
  const t0 = Date.now();
  await page.selectOption('#sample', 'samples/coffee.png');
  await page.waitForSelector('#long-offer:not([hidden])', { timeout: 30000 });

  t.diagnostic(`new photo asked for its segmentation after ${Date.now() - t0} ms`);
  assert.ok(Date.now() - t0 < 15000);
  assert.equal(await page.getAttribute('body', 'data-supersedes'), '1');
  await page.click('#long-keep');
  await waitDone(page);
  assert.equal(await page.$eval('#view', (c) => c.width), 600); // coffee, segmented
  assert.equal(await shownValue(page, 'hs'), '7');
  assert.ok(await page.isHidden('#error'), await text(page, 'error'));
  assert.deepEqual(problems, []);
});

// Found by the random-interaction test (seed 11): an undo pressed during a
// long segmentation (one that replaced another, so it runs in a restored
// worker), then Cancel. The undo waits and says so; the newer worker gets
// the photo before any other request, then the undo runs: back to long
// settings, it asks first, and "keep" leaves the step undone and the page
// settled (before: "no photo loaded", or a page stuck "segmenting").
test('long settings: an undo during a long segmentation, then Cancel; an undo to long settings asks first', async (t) => {
  const { page, problems } = await openApp(t);
  await waitDone(page);
  await page.$eval('#advanced', (d) => (d.open = true));
  await setLongSettings(page);
  await page.waitForSelector('#long-offer:not([hidden])', { timeout: 30000 });
  await page.click('#long-run');
  await page.waitForFunction(() => /Segmenting .* \d+ %/.test(document.getElementById('status').textContent));
  // A second segmentation change replaces the long run at once, and is asked for.
  await page.waitForTimeout(1200);
  await page.fill('[data-param="ms-edge-threshold"] input[type=number]', '0.95');
  await page.dispatchEvent('[data-param="ms-edge-threshold"] input[type=number]', 'change');
  await page.waitForSelector('#long-offer:not([hidden])', { timeout: 30000 });
  await page.click('#long-run');
  await page.waitForFunction(() => /egmenting .* \d+ %/.test(document.getElementById('status').textContent));
  await page.keyboard.press('Control+z');
  await page.waitForFunction(() =>
    /Undo will run when the segmentation is finished/.test(document.getElementById('status').textContent),
  );
  await page.waitForTimeout(1000);
  await clickCancelTimed(page);
  // The undo waited for the cancelled restore (none of the page's requests
  // reaches a worker without the photo) and runs now: back to the long
  // settings, so it asks first.
  await page.waitForSelector('#long-offer:not([hidden])', { timeout: 30000 });
  assert.match(await text(page, 'long-text'), /Spatial bandwidth 96 with Mean shift speed-up none/);
  await page.waitForTimeout(500);
  assert.match(await text(page, 'status'), /Waiting for your answer/, 'the question stays the status');
  await page.click('#long-keep');
  await page.waitForFunction(() =>
    /Undo not done: kept the last settings/.test(document.getElementById('notice').textContent),
  );
  await waitDone(page);
  assert.equal(await shownValue(page, 'hs'), '7');
  assert.ok(await page.isHidden('#error'), await text(page, 'error'));
  assert.deepEqual(problems, []);
});

// Issue 21 item 2: Cancel during an import. A settings file whose
// segmentation is long is asked for; Cancel while it runs goes back to the
// segmentation that last finished and keeps the file's other values, saved
// as shown, and a reload brings back exactly that.
test('long settings: Cancel during an imported settings file keeps its other values, saved as shown', async (t) => {
  const { page, problems } = await openApp(t);
  await waitDone(page);
  await page.$eval('#advanced', (d) => (d.open = true));
  const file = {
    name: 'long.json',
    mimeType: 'application/json',
    buffer: Buffer.from(
      JSON.stringify({
        format: 'wholetone-settings',
        version: 1,
        values: { hs: 96, 'ms-speedup': 'none', 'w-col': 3 },
      }),
    ),
  };
  await page.setInputFiles('#import-settings', file);
  await page.waitForSelector('#long-offer:not([hidden])', { timeout: 30000 });
  await page.click('#long-run');
  await page.waitForFunction(() => /Segmenting .* \d+ %/.test(document.getElementById('status').textContent));
  const ms = await clickCancelTimed(page);
  assert.ok(ms < 1000, `cancel took ${ms} ms`);
  await waitDone(page);
  assert.equal(await shownValue(page, 'hs'), '7');
  assert.equal(await shownValue(page, 'ms-speedup'), 'high');
  assert.equal(await shownValue(page, 'w-col'), '3', "the file's other value stays");
  const saved = await page.evaluate(() => JSON.parse(localStorage.getItem('wholetone-settings')).values);
  assert.equal(saved['w-col'], 3);
  assert.ok(!('hs' in saved) || saved.hs === 7, `saved hs ${saved.hs}`);
  assert.ok(await page.isHidden('#error'), await text(page, 'error'));
  await page.reload();
  await waitDone(page);
  await page.$eval('#advanced', (d) => (d.open = true));
  assert.equal(await shownValue(page, 'hs'), '7');
  assert.equal(await shownValue(page, 'w-col'), '3');
  assert.ok(await page.isHidden('#long-offer'), 'nothing long to ask about');
  assert.deepEqual(problems, []);
});

// Issue 21 item 1: a slider moved while the engine is busy (here with a long
// segmentation) is saved when it is moved, not when the engine answers: a
// reload at once brings it back (and asks about the long settings again).
test('long settings: a slider moved while the engine is busy survives an immediate reload', async (t) => {
  const { page, problems } = await openApp(t);
  await waitDone(page);
  await page.$eval('#advanced', (d) => (d.open = true));
  await setLongSettings(page);
  await page.waitForSelector('#long-offer:not([hidden])', { timeout: 30000 });
  await page.click('#long-run');
  await page.waitForFunction(() => /Segmenting .* \d+ %/.test(document.getElementById('status').textContent));
  await page.fill('[data-param="w-col"] input[type=number]', '7');
  await page.dispatchEvent('[data-param="w-col"] input[type=number]', 'change');
  assert.match(await text(page, 'status'), /Segmenting .* \d+ %/, 'the engine is still busy');
  await page.reload();
  await page.waitForSelector('#long-offer:not([hidden])', { timeout: 30000 });
  await page.$eval('#advanced', (d) => (d.open = true));
  assert.equal(await shownValue(page, 'w-col'), '7');
  assert.equal(await shownValue(page, 'hs'), '96');
  await page.click('#long-keep');
  await waitDone(page);
  assert.equal(await shownValue(page, 'w-col'), '7', 'kept through "use the default settings"');
  assert.deepEqual(problems, []);
});
