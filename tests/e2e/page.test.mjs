// The studio page, served as `npm start` serves it, in Debian's Chromium.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { readFileSync } from 'node:fs';
import { openApp, canvasPixels } from './support.mjs';
import { fixtures } from '../node/support.mjs';
import { decodePng as readPng, rgba } from '../node/png.mjs';

const waitDone = (page, timeout = 30000) => page.waitForSelector('body[data-state="done"]', { timeout });
const progressCount = async (page) => Number(await page.getAttribute('body', 'data-progress'));
// Waits for a run that reports progress after `since` to finish.
const waitNewRunDone = (page, since, timeout = 30000) =>
  page.waitForFunction(
    (n) => Number(document.body.dataset.progress) > n && document.body.dataset.state === 'done',
    since,
    { timeout },
  );

function bw(px) {
  let black = 0,
    white = 0,
    other = 0;
  for (let i = 0; i < px.data.length; i += 4) {
    const v = px.data[i];
    if (v === 0) black++;
    else if (v === 255) white++;
    else other++;
  }
  return { black, white, other };
}
function differing(a, b) {
  let n = 0;
  for (let i = 0; i < a.data.length; i += 4) n += a.data[i] !== b.data[i];
  return n;
}

// An 8-bit PNG as {width, height, data: RGBA array} (tests/node/png.mjs).
const decodePng = (buf) => {
  const png = readPng(buf);
  return { width: png.width, height: png.height, data: Array.from(rgba(png)) };
};

test('studio: sample, live slider, click-to-fix, export, bad file, upload', async (t) => {
  const { page, problems } = await openApp(t);

  // 1. The sample is segmented and optimised to a non-blank B/W result.
  await waitDone(page);
  const first = await canvasPixels(page, '#view');
  assert.equal(first.width, 451);
  assert.equal(first.height, 300);
  const c1 = bw(first);
  assert.equal(c1.other, 0, 'pure black and white');
  assert.ok(c1.black > 2000 && c1.white > 2000, JSON.stringify(c1));
  assert.ok(Number(await page.getAttribute('body', 'data-regions')) > 50);
  // The energy chart plotted the run.
  assert.ok(Number(await page.getAttribute('body', 'data-chart-points')) >= 2);
  const chartPx = await canvasPixels(page, '#chart');
  assert.ok(
    chartPx.data.some((v, i) => i % 4 === 3 && v > 0),
    'the chart has ink',
  );

  // 2. Moving a weight slider changes the picture (live, with reheat).
  let since = await progressCount(page);
  await page.fill('[data-param="w-area"] input[type=number]', '5');
  await page.dispatchEvent('[data-param="w-area"] input[type=number]', 'change');
  await page.fill('[data-param="target-area"] input[type=number]', '0.9');
  await page.dispatchEvent('[data-param="target-area"] input[type=number]', 'change');
  await waitNewRunDone(page, since);
  const dark = await canvasPixels(page, '#view');
  const c2 = bw(dark);
  assert.ok(c2.black > c1.black + 10000, `more black after target 0.9: ${c1.black} -> ${c2.black}`);

  // 3. Click a white region to fix it black: it stays black after more optimisation.
  let wx = -1,
    wy = -1;
  for (let i = 0; i < dark.data.length; i += 4 * 97) {
    if (dark.data[i] === 255) {
      wx = (i / 4) % 451;
      wy = Math.floor(i / 4 / 451);
      break;
    }
  }
  assert.ok(wx >= 0, 'found a white pixel');
  const box = await page.locator('#view').boundingBox();
  await page
    .locator('#view')
    .click({ position: { x: ((wx + 0.5) * box.width) / 451, y: ((wy + 0.5) * box.height) / 300 } });
  await page.waitForFunction(() => /1 fixed region/.test(document.getElementById('fix-count').textContent));
  await waitDone(page);
  // more optimisation: a new seed
  since = await progressCount(page);
  await page.click('#restart');
  await waitNewRunDone(page, since);
  const fixed = await canvasPixels(page, '#view');
  assert.equal(fixed.data[(wy * 451 + wx) * 4], 0, 'the fixed region stays black');

  // 4. Export: the downloaded PNG equals the canvas.
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-png')]);
  const png = decodePng(readFileSync(await download.path()));
  assert.equal(png.width, 451);
  assert.equal(differing(png, fixed), 0, 'exported PNG matches the canvas');
  const [svgDownload] = await Promise.all([page.waitForEvent('download'), page.click('#export-svg')]);
  const svg = readFileSync(await svgDownload.path(), 'utf8');
  assert.match(svg, /^<\?xml[^>]*>\s*<svg[^>]*viewBox="0 0 451 300"/);
  assert.match(svg, /<path /);
  assert.doesNotMatch(svg, /<script|href=|xlink/i);

  // 5. A corrupt file: an error, and the previous photo and result stay.
  await page.setInputFiles('#file', path.join(fixtures, 'bad/truncated.png'));
  await page.waitForSelector('#error:not([hidden])', { timeout: 10000 });
  assert.match(
    await page.textContent('#error'),
    /truncated\.png: truncated or corrupt png.*kept the previous photo/,
  );
  const still = await canvasPixels(page, '#view');
  assert.equal(differing(still, fixed), 0);

  // 6. Upload a good file with setInputFiles.
  await page.setInputFiles('#file', path.join(fixtures, 'small.png'));
  await page.waitForFunction(() => document.getElementById('view').width === 64, null, { timeout: 20000 });
  await waitDone(page);
  assert.equal(bw(await canvasPixels(page, '#view')).other, 0);
  assert.deepEqual(problems, []);
});

test('studio: views and segmenter choice', async (t) => {
  const { page, problems } = await openApp(t);
  await waitDone(page);
  await page.check('input[name=view][value=segments]');
  await page.waitForFunction(() => {
    const c = document.getElementById('view').getContext('2d').getImageData(0, 0, 451, 300).data;
    for (let i = 0; i < c.length; i += 4) if (c[i] === 230 && c[i + 1] === 20 && c[i + 2] === 20) return true;
    return false;
  });
  await page.click('#advanced > summary'); // the segmentation is under "Advanced"
  await page.selectOption('[data-param="method"] select', 'slic');
  await page.waitForFunction(() => document.body.dataset.regions > 800, null, { timeout: 20000 });
  await page.fill('[data-param="slic-region-size"] input[type=number]', '20');
  await page.dispatchEvent('[data-param="slic-region-size"] input[type=number]', 'change');
  await page.waitForFunction(() => document.body.dataset.regions < 500, null, { timeout: 20000 });
  await page.check('input[name=view][value=result]');
  await waitDone(page, 90000);
  assert.equal(bw(await canvasPixels(page, '#view')).other, 0);
  // Out-of-range typed value: an error, and the control goes back.
  await page.fill('[data-param="w-col"] input[type=number]', '-3');
  await page.dispatchEvent('[data-param="w-col"] input[type=number]', 'change');
  await page.waitForSelector('#error:not([hidden])');
  assert.match(await page.textContent('#error'), /w-col/);
  assert.equal(await page.inputValue('[data-param="w-col"] input[type=number]'), '1');
  assert.deepEqual(problems, []);
});

test('studio: a crashed engine is respawned and the work restored', async (t) => {
  const { page, problems } = await openApp(t);
  await waitDone(page);
  // Some work to keep: a changed weight and a fix.
  await page.fill('[data-param="w-alike"] input[type=number]', '2');
  await page.dispatchEvent('[data-param="w-alike"] input[type=number]', 'change');
  await page.locator('#view').click({ position: { x: 20, y: 20 } });
  await page.waitForFunction(() => /1 fixed region/.test(document.getElementById('fix-count').textContent));
  await waitDone(page);
  const before = await canvasPixels(page, '#view');
  // The engine traps (as a crash inside wasm would); the page must recover by itself.
  await page.evaluate(() => window.wholetoneSelfTest());
  await page.waitForFunction(() => document.body.dataset.respawns === '1', null, { timeout: 30000 });
  await waitDone(page, 60000);
  assert.match(await page.textContent('#status'), /.+/);
  assert.match(await page.textContent('#fix-count'), /1 fixed region/);
  assert.equal(await page.inputValue('[data-param="w-alike"] input[type=number]'), '2');
  const after = await canvasPixels(page, '#view');
  assert.equal(after.width, before.width);
  // The restored run replays the settings from a fresh start, not the live
  // history (which depends on when each change arrived), so the picture may
  // be another near-optimum; the fixed region keeps its colour.
  const fixedPx = ((20 * 451) / (await page.locator('#view').boundingBox()).width) | 0;
  const c = bw(after);
  assert.equal(c.other, 0);
  assert.ok(c.black > 2000 && c.white > 2000, JSON.stringify(c));
  assert.equal(after.data[(fixedPx * 451 + fixedPx) * 4], before.data[(fixedPx * 451 + fixedPx) * 4]);
  // The only console noise allowed is the trap we caused.
  assert.deepEqual(
    problems.filter((p) => !/unreachable|RuntimeError/.test(p)),
    [],
  );
});

test('studio: settings and fixes persist across reloads; bad settings are refused', async (t) => {
  const { page, origin, problems } = await openApp(t);
  await waitDone(page);
  await page.fill('[data-param="w-opp"] input[type=number]', '0.7');
  await page.dispatchEvent('[data-param="w-opp"] input[type=number]', 'change');
  await page.waitForFunction(() => /#settings=/.test(location.hash));
  await page.locator('#view').click({ position: { x: 30, y: 30 } });
  await page.waitForFunction(() => /1 fixed region/.test(document.getElementById('fix-count').textContent));
  const link = page.url();
  await page.reload();
  await waitDone(page);
  assert.equal(await page.inputValue('[data-param="w-opp"] input[type=number]'), '0.7');
  await page.waitForFunction(() => /1 fixed region/.test(document.getElementById('fix-count').textContent));

  // A malformed settings file: an error, and nothing changes.
  const bad = path.join(fixtures, 'bad/text.png');
  await page.setInputFiles('#import-settings', bad);
  await page.waitForSelector('#error:not([hidden])');
  assert.match(await page.textContent('#error'), /malformed JSON.*unchanged/);
  assert.equal(await page.inputValue('[data-param="w-opp"] input[type=number]'), '0.7');

  // A link carries the settings into a fresh browser profile's page.
  const { page: other } = await openApp(t, link.slice(origin.length));
  await other.waitForSelector('body[data-state="done"]', { timeout: 30000 });
  assert.equal(await other.inputValue('[data-param="w-opp"] input[type=number]'), '0.7');
  // A hash with an out-of-range value is refused with a message; defaults stay.
  const { page: third } = await openApp(
    t,
    '/#settings=' +
      Buffer.from(
        JSON.stringify({ format: 'wholetone-settings', version: 1, values: { 'w-col': -4 } }),
      ).toString('base64url'),
  );
  await third.waitForSelector('#error:not([hidden])', { timeout: 30000 });
  assert.match(await third.textContent('#error'), /rejected.*w-col/);
  assert.equal(await third.inputValue('[data-param="w-col"] input[type=number]'), '1');
  assert.deepEqual(problems, []);
});

// Issue 20: a first visit opens the sample without waiting for IndexedDB
// (decided from localStorage alone). A photo stored there without saved
// settings (localStorage cleared or unable to save) is not lost: it opens
// after the sample.
test('studio: a stored photo without saved settings still opens after a reload', async (t) => {
  const { page, problems } = await openApp(t);
  await waitDone(page);
  await page.setInputFiles('#file', path.join(fixtures, 'small.png'));
  await page.waitForFunction(
    () => document.body.dataset.photo === 'small.png' && document.body.dataset.state === 'done',
  );
  await page.evaluate(() => localStorage.clear());
  await page.goto(page.url().replace(/#.*$/, ''));
  await page.waitForFunction(
    () => document.body.dataset.photo === 'small.png' && document.body.dataset.state === 'done',
    null,
    {
      timeout: 30000,
    },
  );
  assert.equal(await page.evaluate(() => document.getElementById('view').width), 64);
  assert.deepEqual(problems, []);
});

test('studio: a photo above the pixel limit is refused with an offer to downscale', async (t) => {
  // A link that lowers the engine's pixel limit below the sample's 451x300.
  const hash = Buffer.from(
    JSON.stringify({ format: 'wholetone-settings', version: 1, values: { 'max-pixels': 100000 } }),
  ).toString('base64url');
  const { page, problems } = await openApp(t, '/#settings=' + hash);
  await page.waitForSelector('#downscale-offer:not([hidden])', { timeout: 30000 });
  assert.match(await page.textContent('#error'), /above the limit of 100000 pixels/);
  assert.match(await page.textContent('#downscale-text'), /larger than the engine's limit/);
  await page.click('#downscale');
  await waitDone(page);
  const px = await canvasPixels(page, '#view');
  assert.ok(px.width * px.height <= 100000 && px.width > 300, `${px.width}x${px.height}`);
  assert.match(await page.textContent('#status'), /^Done/);
  assert.deepEqual(problems, []);
});

test('studio: works at phone width (no horizontal scroll, tap to fix)', async (t) => {
  const { page, problems } = await openApp(t);
  await page.setViewportSize({ width: 390, height: 844 });
  await waitDone(page);
  const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
  assert.ok(overflow <= 1, `page is ${overflow}px wider than the phone`);
  const box = await page.locator('#view').boundingBox();
  assert.ok(box.width <= 390 && box.width > 300, `canvas ${box.width}px wide`);
  await page.locator('#view').click({ position: { x: box.width / 2, y: box.height / 2 } });
  await page.waitForFunction(() => /1 fixed region/.test(document.getElementById('fix-count').textContent));
  // Every control has a label (keyboard and screen-reader use).
  const unlabelled = await page.evaluate(() =>
    [...document.querySelectorAll('input, select, button')]
      .filter(
        (el) =>
          !el.classList.contains('visually-hidden') &&
          el.type !== 'radio' &&
          el.type !== 'file' &&
          !(el.labels && el.labels.length) &&
          !el.getAttribute('aria-label') &&
          !(el.tagName === 'BUTTON' && el.textContent.trim()),
      )
      .map((el) => el.id || el.outerHTML.slice(0, 60)),
  );
  assert.deepEqual(unlabelled, []);
  assert.deepEqual(problems, []);
});
