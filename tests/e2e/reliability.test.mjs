// Issue 9 in the browser: the studio works under its own Content-Security-
// Policy (and the policy is really enforced), and a long engine call on a
// 40-megapixel photo can be cancelled from the page within a second without
// losing the work that was there before.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, canvasPixels, openHugePhoto, clickCancelTimed } from './support.mjs';

const waitDone = (page, timeout = 30000) => page.waitForSelector('body[data-state="done"]', { timeout });

// Collects securitypolicyviolation events from the first script on.
async function openWithCspLog(t) {
  const app = await openApp(t);
  await app.page.addInitScript(() => {
    window.cspViolations = [];
    document.addEventListener('securitypolicyviolation', (e) =>
      window.cspViolations.push(`${e.violatedDirective} ${e.blockedURI}`),
    );
  });
  await app.page.reload();
  return app;
}

test('studio: works under its Content-Security-Policy, which is enforced', async (t) => {
  const { page, problems } = await openWithCspLog(t);
  await waitDone(page);
  // The whole default flow (engine in a worker, wasm, sample photo, frames,
  // a live change) ran without a single violation.
  await page.fill('[data-param="w-opp"] input[type=number]', '0.5');
  await page.dispatchEvent('[data-param="w-opp"] input[type=number]', 'change');
  await page.waitForFunction(() => document.body.dataset.lastChange);
  await waitDone(page);
  const px = await canvasPixels(page, '#view');
  assert.ok(px.width === 451 && px.height === 300);
  assert.deepEqual(await page.evaluate(() => window.cspViolations), []);
  const csp = await page.$eval('meta[http-equiv="Content-Security-Policy"]', (m) => m.content);
  assert.match(csp, /default-src 'self'/);

  // The policy is in force: an injected inline script does not run, and a
  // request to another origin is refused before it reaches the network.
  const outcome = await page.evaluate(async () => {
    const s = document.createElement('script');
    s.textContent = 'window.inlineRan = true;';
    document.head.append(s);
    let fetched = 'allowed';
    try {
      await fetch('http://127.0.0.2:9/x');
    } catch {
      fetched = 'refused';
    }
    await new Promise((r) => setTimeout(r, 100));
    return { inlineRan: window.inlineRan === true, fetched, violations: window.cspViolations };
  });
  assert.equal(outcome.inlineRan, false);
  assert.equal(outcome.fetched, 'refused');
  assert.ok(
    outcome.violations.some((v) => /^script-src/.test(v)),
    outcome.violations.join('; '),
  );
  assert.ok(
    outcome.violations.some((v) => /^connect-src|^default-src/.test(v)),
    outcome.violations.join('; '),
  );
  // Chromium logs the refusals we provoked on purpose; nothing else.
  assert.deepEqual(
    problems.filter((p) => !/Content Security Policy|Failed to fetch|127\.0\.0\.2/.test(p)),
    [],
  );
});

test('studio: decoding and segmenting a 40 MP photo can be cancelled within 1 s; nothing is lost', async (t) => {
  const { page, problems } = await openApp(t);
  await waitDone(page);
  // Some work to keep: a fix on the sample (and the run it starts, finished).
  const runs = Number(await page.getAttribute('body', 'data-progress'));
  await page.locator('#view').click({ position: { x: 20, y: 20 } });
  await page.waitForFunction(() => /1 fixed region/.test(document.getElementById('fix-count').textContent));
  await page.waitForFunction(
    (n) => Number(document.body.dataset.progress) > n && document.body.dataset.state === 'done',
    runs,
    { timeout: 30000 },
  );
  const before = await canvasPixels(page, '#view');
  const regions = await page.getAttribute('body', 'data-regions');

  const cancelAndTime = async () => {
    await page.waitForFunction(() => !document.getElementById('cancel').hidden, null, { timeout: 60000 });
    // Stopped: the Cancel button is gone and the page says so, and the page
    // answers (its thread never waited on the engine). The time is the
    // user's: from the click's input event to the next frame drawn.
    const ms = await clickCancelTimed(page);
    await page.waitForFunction(
      () =>
        document.getElementById('cancel').hidden &&
        /Cancelled/.test(document.getElementById('status').textContent),
      null,
      { timeout: 5000 },
    );
    assert.ok(ms < 1000, `cancel took ${ms} ms`);
    return ms;
  };

  // 1. Cancel while the 7300x5470 JPEG (39.9 MP) is being decoded or segmented.
  await openHugePhoto(page, 7300, 5470);
  await page.waitForFunction(() => /huge\.jpg/.test(document.getElementById('status').textContent), null, {
    timeout: 60000,
  });
  t.diagnostic(`cancel during decoding: ${await cancelAndTime()} ms`);
  // The previous photo, its segmentation and its fix come back.
  await page.waitForFunction(
    (n) =>
      document.body.dataset.cancels === '1' &&
      document.body.dataset.state === 'done' &&
      document.getElementById('view').width === 451 &&
      document.body.dataset.regions === n,
    regions,
    { timeout: 60000 },
  );
  assert.match(await page.textContent('#fix-count'), /1 fixed region/);
  const restored = await canvasPixels(page, '#view');
  const fixedPx = ((20 * 451) / (await page.locator('#view').boundingBox()).width) | 0;
  assert.equal(restored.data[(fixedPx * 451 + fixedPx) * 4], before.data[(fixedPx * 451 + fixedPx) * 4]);
  assert.ok(await page.isHidden('#error'), await page.textContent('#error'));

  // 2. Cancel once the huge photo is decoded and its segmentation is running:
  // at full resolution (a working copy of the default megapixel segments in
  // a few hundred ms, too fast to catch).
  const segs = Number(await page.getAttribute('body', 'data-segmentations'));
  await page.fill('[data-param="working-pixels"] input[type=number]', '0');
  await page.dispatchEvent('[data-param="working-pixels"] input[type=number]', 'change');
  await page.waitForFunction(
    (n) => Number(document.body.dataset.segmentations) > n && document.body.dataset.state === 'done',
    segs,
    { timeout: 60000 },
  );
  await openHugePhoto(page, 7300, 5470);
  // Every pixel of 40 MP is a long segmentation: the page asks first (issue 21).
  await page.waitForSelector('#long-offer:not([hidden])', { timeout: 120000 });
  assert.match(await page.textContent('#long-text'), /at 7300x5470 pixels/);
  await page.click('#long-run');
  await page.waitForSelector('body[data-state="segmenting"]', { timeout: 120000 });
  await page.waitForFunction(() =>
    /huge\.jpg: .*7300×5470/.test(document.getElementById('status').textContent),
  );
  t.diagnostic(`cancel during segmentation: ${await cancelAndTime()} ms`);
  await page.waitForFunction(
    () =>
      document.body.dataset.cancels === '2' &&
      document.body.dataset.state === 'done' &&
      document.getElementById('view').width === 451,
    null,
    { timeout: 60000 },
  );
  assert.match(await page.textContent('#fix-count'), /1 fixed region/);
  assert.ok(await page.isHidden('#error'), await page.textContent('#error'));
  assert.deepEqual(problems, []);
});

test('studio: a preset sets the sliders and changes the result; Reset to defaults restores them', async (t) => {
  const { page, problems } = await openApp(t);
  await waitDone(page);
  const value = (name) => page.inputValue(`[data-param="${name}"] input[type=number]`);
  const before = await canvasPixels(page, '#view');
  const progress = Number(await page.getAttribute('body', 'data-progress'));
  await page.selectOption('#preset', 'Colour, boundary, 86% black');
  await page.waitForFunction(
    (n) => Number(document.body.dataset.progress) > n && document.body.dataset.state === 'done',
    progress,
    { timeout: 60000 },
  );
  assert.equal(await value('w-area'), '1');
  assert.equal(await value('target-area'), '0.86');
  assert.equal(await value('w-alike'), '1');
  const after = await canvasPixels(page, '#view');
  let black0 = 0,
    black1 = 0;
  for (let i = 0; i < after.data.length; i += 4) {
    black0 += before.data[i] === 0;
    black1 += after.data[i] === 0;
  }
  // The paper's 86%-black preset really darkens the picture.
  assert.ok(
    black1 / (after.width * after.height) > 0.7,
    `black share ${black1 / (after.width * after.height)}`,
  );
  assert.ok(black1 > black0);
  await page.click('#reset');
  await page.waitForFunction(
    () => document.querySelector('[data-param="w-area"] input[type=number]').value === '0',
  );
  assert.equal(await value('target-area'), '0.5');
  assert.deepEqual(problems, []);
});

test("studio: the abstraction mode's settings travel in the settings file and the link; bad ones are refused", async (t) => {
  const { page, origin, problems } = await openApp(t);
  await waitDone(page);
  const absValue = (p, name) => p.inputValue(`#abstract-params [data-param="${name}"] input[type=number]`);
  const file = (obj) => ({
    name: 'look.json',
    mimeType: 'application/json',
    buffer: Buffer.from(
      JSON.stringify({ format: 'wholetone-settings', version: 1, values: { 'w-opp': 0.6 }, ...obj }),
    ),
  });
  // Imported from a file: the abstraction control shows it, the thresholding value too.
  await page.setInputFiles('#import-settings', file({ abstract: { values: { 'rdp-epsilon': 7.5 } } }));
  await page.waitForFunction(
    () =>
      document.querySelector('#abstract-params [data-param="rdp-epsilon"] input[type=number]').value ===
      '7.5',
  );
  assert.equal(await page.inputValue('[data-param="w-opp"] input[type=number]'), '0.6');
  // Out of range: refused with a message, nothing changes.
  await page.setInputFiles(
    '#import-settings',
    file({ values: { 'w-opp': 0.9 }, abstract: { values: { 'rdp-epsilon': -1 } } }),
  );
  await page.waitForSelector('#error:not([hidden])');
  assert.match(await page.textContent('#error'), /abstraction parameter 'rdp-epsilon'.*unchanged/);
  assert.equal(await absValue(page, 'rdp-epsilon'), '7.5');
  assert.equal(await page.inputValue('[data-param="w-opp"] input[type=number]'), '0.6');
  // Exported with the file, and carried by the link into a fresh profile.
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-settings')]);
  const { readFileSync } = await import('node:fs');
  const saved = JSON.parse(readFileSync(await download.path(), 'utf8'));
  assert.deepEqual(saved.abstract, { values: { 'rdp-epsilon': 7.5 } });
  const link = page.url();
  assert.match(link, /#settings=/);
  const { page: other } = await openApp(t, link.slice(origin.length));
  await other.waitForSelector('body[data-state="done"]', { timeout: 30000 });
  assert.equal(await absValue(other, 'rdp-epsilon'), '7.5');
  assert.deepEqual(problems, []);
});
