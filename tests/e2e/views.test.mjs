// The studio's views (before/after split, zoom and pan, light/dark
// background; web/app/viewport.js) and its region-abstraction mode
// (web/app/abstract-mode.js), in Debian's Chromium.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { readFileSync } from 'node:fs';
import { openApp } from './support.mjs';
import { fixtures, root, loadModule } from '../node/support.mjs';
import { decodePng as readPng, rgba } from '../node/png.mjs';

const M = await loadModule();

const waitDone = (page, timeout = 30000) => page.waitForSelector('body[data-state="done"]', { timeout });
const runs = async (page) => Number((await page.getAttribute('body', 'data-abstract-runs')) || 0);
const waitRuns = (page, n, timeout = 20000) =>
  page.waitForFunction(
    (k) =>
      Number(document.body.dataset.abstractRuns || 0) >= k && document.body.dataset.abstractState === 'done',
    n,
    { timeout },
  );

// An 8-bit PNG as {width, height, data: RGBA} (tests/node/png.mjs).
const decodePng = (buf) => {
  const png = readPng(buf);
  return { width: png.width, height: png.height, data: rgba(png) };
};
// A canvas's RGBA pixels, sent as base64 (far faster than a JSON array of numbers).
async function canvasPixels(page, selector) {
  const { width, height, b64 } = await page.$eval(selector, (c) => {
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let bin = '';
    for (let i = 0; i < d.length; i += 0x8000)
      bin += String.fromCharCode.apply(null, d.subarray(i, i + 0x8000));
    return { width: c.width, height: c.height, b64: btoa(bin) };
  });
  return { width, height, data: new Uint8Array(Buffer.from(b64, 'base64')) };
}
const px = (img, x, y) => img.data.slice((y * img.width + x) * 4, (y * img.width + x) * 4 + 3);
const near = (a, b, tol) => a.every((v, i) => Math.abs(v - b[i]) <= tol);

test('views: before/after split, zoom with exact click-to-fix, pan, light/dark background', async (t) => {
  const { page, problems } = await openApp(t);
  await waitDone(page);
  const W = 451,
    H = 300;

  // 1. Split at 1:1: screen pixels left of the divider are the original's, right of it the result's.
  await page.click('#zoom-1');
  await page.waitForFunction(() => document.getElementById('drop').dataset.scale === '1');
  await page.click('#split-toggle');
  assert.equal(await page.getAttribute('#split-toggle', 'aria-pressed'), 'true');
  const result = await canvasPixels(page, '#view');
  const original = await canvasPixels(page, '#split-original');
  assert.equal(original.width, W);
  const geo = await page.evaluate(() => ({
    view: document.getElementById('view').getBoundingClientRect().toJSON(),
    divider: document.getElementById('split-divider').getBoundingClientRect().toJSON(),
  }));
  assert.equal(Math.round(geo.view.width), W, 'scale 1: one image pixel per screen pixel');
  const shot = decodePng(
    await page.screenshot({
      clip: { x: Math.ceil(geo.view.x), y: Math.ceil(geo.view.y), width: W - 2, height: H - 2 },
    }),
  );
  const ox = Math.ceil(geo.view.x) - geo.view.x,
    oy = Math.ceil(geo.view.y) - geo.view.y;
  const divX = geo.divider.x + geo.divider.width / 2 - Math.ceil(geo.view.x);
  let left = 0,
    leftOk = 0,
    right = 0,
    rightOk = 0,
    leftColour = 0;
  for (let y = 2; y < shot.height - 2; y += 3)
    for (let x = 2; x < shot.width - 2; x += 3) {
      if (Math.abs(x - divX) < 18) continue; // the divider line and its handle
      const s = px(shot, x, y),
        ix = Math.round(x + ox),
        iy = Math.round(y + oy);
      if (x < divX) {
        left++;
        leftOk += near(s, px(original, ix, iy), 6);
        leftColour += new Set(s).size > 1;
      } else {
        right++;
        rightOk += near(s, px(result, ix, iy), 6);
      }
    }
  assert.ok(left > 2000 && right > 2000, `${left} ${right}`);
  assert.ok(leftOk / left > 0.97, `original left of the divider: ${leftOk}/${left}`);
  assert.ok(leftColour / left > 0.5, 'the left side is in colour');
  assert.ok(rightOk / right > 0.97, `result right of the divider: ${rightOk}/${right}`);
  // The divider: keyboard and drag.
  await page.focus('#split-divider');
  assert.equal(await page.getAttribute('#split-divider', 'aria-valuenow'), '50');
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('Shift+ArrowRight');
  assert.equal(await page.getAttribute('#split-divider', 'aria-valuenow'), '61');
  const wrapBox = await page.locator('#drop').boundingBox();
  const d = await page.locator('#split-divider').boundingBox();
  await page.mouse.move(d.x + d.width / 2, d.y + d.height / 2);
  await page.mouse.down();
  await page.mouse.move(wrapBox.x + wrapBox.width * 0.25, d.y + d.height / 2, { steps: 4 });
  await page.mouse.up();
  assert.equal(await page.getAttribute('#split-divider', 'aria-valuenow'), '25');
  assert.match(
    await page.textContent('#fix-count'),
    /No fixed regions/,
    'dragging the divider fixes nothing',
  );
  await page.click('#split-toggle');

  // 2. Zoom with the wheel around image pixel (300, 100), then click it: the fix lands on that pixel.
  await page.click('#zoom-fit');
  const screenOf = async (x, y) => {
    const b = await page.locator('#view').boundingBox();
    return { x: b.x + ((x + 0.5) * b.width) / W, y: b.y + ((y + 0.5) * b.height) / H, scale: b.width / W };
  };
  const fitPos = await screenOf(300, 100);
  await page.mouse.move(fitPos.x, fitPos.y);
  for (let i = 0; i < 4; ++i) await page.mouse.wheel(0, -200);
  await page.waitForFunction(
    (s) => Number(document.getElementById('drop').dataset.scale) > s * 3,
    fitPos.scale,
  );
  const zoomed = await screenOf(300, 100);
  assert.ok(zoomed.scale > fitPos.scale * 3, `scale ${fitPos.scale} -> ${zoomed.scale}`);
  assert.ok(
    Math.abs(zoomed.x - fitPos.x) < zoomed.scale && Math.abs(zoomed.y - fitPos.y) < zoomed.scale,
    'the wheel zooms around the pointer',
  );
  const since = Number(await page.getAttribute('body', 'data-progress'));
  await page.mouse.click(zoomed.x, zoomed.y);
  await page.waitForFunction(() => /1 fixed region/.test(document.getElementById('fix-count').textContent));
  const saved = await page.evaluate(() => JSON.parse(localStorage.getItem('wholetone-settings')).fixes);
  assert.deepEqual(saved, [{ x: 300, y: 100, value: 'black' }]);
  await page.waitForFunction(
    (k) => Number(document.body.dataset.progress) > k && document.body.dataset.state === 'done',
    since,
  );
  assert.equal(px(await canvasPixels(page, '#view'), 300, 100)[0], 0, 'the fixed region is black');
  const marks = await canvasPixels(page, '#marks');
  assert.ok(marks.data[(100 * W + 300) * 4 + 3] > 0, 'the mark is drawn on that pixel');

  // 3. Pan: holding Space over the picture, or with the pan tool, a drag moves it and fixes nothing.
  const held = await page.locator('#view').boundingBox();
  await page.mouse.move(wrapBox.x + 300, wrapBox.y + 200);
  await page.keyboard.down(' ');
  await page.mouse.down();
  await page.mouse.move(wrapBox.x + 240, wrapBox.y + 170, { steps: 5 });
  await page.mouse.up();
  await page.keyboard.up(' ');
  const moved = await page.locator('#view').boundingBox();
  assert.ok(
    Math.abs(moved.x - held.x + 60) <= 1 && Math.abs(moved.y - held.y + 30) <= 1,
    `space-panned by ${moved.x - held.x}, ${moved.y - held.y}`,
  );
  await page.click('#pan-tool');
  const before = await page.locator('#view').boundingBox();
  await page.mouse.move(wrapBox.x + 300, wrapBox.y + 200);
  await page.mouse.down();
  await page.mouse.move(wrapBox.x + 380, wrapBox.y + 250, { steps: 5 });
  await page.mouse.up();
  const after = await page.locator('#view').boundingBox();
  assert.ok(
    Math.abs(after.x - before.x - 80) <= 1 && Math.abs(after.y - before.y - 50) <= 1,
    `panned by ${after.x - before.x}, ${after.y - before.y}`,
  );
  assert.match(await page.textContent('#fix-count'), /1 fixed region/, 'panning fixes nothing');
  assert.equal(
    (await page.evaluate(() => JSON.parse(localStorage.getItem('wholetone-settings')).fixes)).length,
    1,
  );
  await page.click('#pan-tool');
  // Keyboard: 0 fits, + zooms.
  await page.focus('#view');
  await page.keyboard.press('0');
  const fitScale = Number(await page.getAttribute('#drop', 'data-scale'));
  await page.keyboard.press('+');
  assert.ok(Number(await page.getAttribute('#drop', 'data-scale')) > fitScale);

  // Touch: a two-finger pinch zooms (and is not a tap that fixes).
  await page.keyboard.press('0');
  const cdp = await page.context().newCDPSession(page);
  const cx = wrapBox.x + wrapBox.width / 2,
    cy = wrapBox.y + wrapBox.height / 2;
  const fingers = (d) => [
    { x: cx - d, y: cy, id: 1 },
    { x: cx + d, y: cy, id: 2 },
  ];
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: fingers(50) });
  for (let d = 60; d <= 150; d += 10)
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: fingers(d) });
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  const pinched = Number(await page.getAttribute('#drop', 'data-scale'));
  assert.ok(Math.abs(pinched / fitScale - 3) < 0.1, `pinch x3: ${fitScale} -> ${pinched}`);
  assert.match(await page.textContent('#fix-count'), /1 fixed region/, 'a pinch fixes nothing');

  // 4. Dark background, kept across a reload.
  const bg = () =>
    page.evaluate(() => [
      getComputedStyle(document.body).backgroundColor,
      getComputedStyle(document.getElementById('drop')).backgroundColor,
    ]);
  const light = await bg();
  await page.click('#background-toggle');
  const dark = await bg();
  const lum = (c) =>
    c
      .match(/\d+/g)
      .slice(0, 3)
      .reduce((a, v) => a + Number(v), 0);
  assert.ok(lum(light[0]) > 600 && lum(dark[0]) < 150, `${light[0]} -> ${dark[0]}`);
  assert.ok(lum(dark[1]) < lum(light[1]), 'the picture background is darker too');
  await page.reload();
  await page.waitForSelector('[data-param="w-col"]'); // the page is up (no need to wait for the run)
  assert.deepEqual(await bg(), dark);
  assert.equal(await page.getAttribute('#background-toggle', 'aria-pressed'), 'true');
  await page.click('#background-toggle');
  assert.deepEqual(await bg(), light);
  assert.deepEqual(problems, []);
});

test('abstraction mode: every style, palette from a reference, exports, bad reference, cancel', async (t) => {
  const { page, problems } = await openApp(t);
  await page.waitForSelector('[data-param="w-col"]');
  await page.setInputFiles('#file', path.join(fixtures, 'small.png'));
  await page.waitForFunction(() => document.getElementById('view').width === 64);
  await waitDone(page);
  const photo = await canvasPixels(page, '#split-original'); // the engine's decoded photo
  assert.equal(photo.width, 64);

  // Mode switch: the abstraction's controls come from the registry group "regiongrowth".
  await page.check('input[name=mode][value=abstract]');
  assert.equal(await page.isVisible('#energy-controls'), false, 'thresholding controls are hidden');
  const styles = await page.$$eval('#abstract-controls [data-param=style] option', (o) =>
    o.map((x) => x.value),
  );
  // (Once, in a clean-clone run, there were no options here: the page's errors say why.)
  assert.deepEqual(
    styles,
    ['modal', 'rdp', 'fourier', 'bw', 'palette'],
    `page problems: ${problems.join(' | ')}`,
  );
  assert.equal(
    await page.getAttribute('#abstract-controls [data-param=hops] input[type=range]', 'max'),
    '255',
  );
  await waitRuns(page, 1);
  const modal = await canvasPixels(page, '#view');
  assert.equal(modal.width, 64);
  let changed = 0;
  for (let i = 0; i < modal.data.length; i += 4) changed += modal.data[i] !== photo.data[i];
  assert.ok(changed > 500, `modal colours differ from the photo (${changed} pixels)`);
  assert.match(await page.textContent('#abstract-numbers'), /modal: \d+ seeds/);
  const [pngDl] = await Promise.all([page.waitForEvent('download'), page.click('#abstract-export-png')]);
  const pngBytes = readFileSync(await pngDl.path());
  assert.deepEqual(decodePng(pngBytes), modal, 'the PNG is the shown result');
  // The worker grew the regions in lanes, one lane worker per core (this
  // machine's Chromium reports its cores); the PNG is byte for byte the
  // one-lane result of the same module in node.
  const lanes = await page.evaluate(() => Math.min(8, navigator.hardwareConcurrency || 1));
  if (lanes > 1)
    assert.match(await page.textContent('#abstract-numbers'), new RegExp(`grown in ${lanes} lanes`));
  t.diagnostic(`abstraction lanes in the page: ${lanes}`);
  assert.ok(
    Buffer.from(M.abstract(readFileSync(path.join(fixtures, 'small.png')), 'modal', {}).png).equals(pngBytes),
    'the lanes give the one-lane PNG',
  );
  assert.equal(await page.isDisabled('#abstract-export-svg'), true, 'no SVG for modal colours');

  // The before/after split works in this mode too (the divider drags; the picture is not clickable).
  await page.click('#split-toggle');
  const wb = await page.locator('#drop').boundingBox(),
    db = await page.locator('#split-divider').boundingBox();
  await page.mouse.move(db.x + db.width / 2, db.y + db.height / 2);
  await page.mouse.down();
  await page.mouse.move(wb.x + wb.width * 0.3, db.y + db.height / 2, { steps: 3 });
  await page.mouse.up();
  assert.equal(await page.getAttribute('#split-divider', 'aria-valuenow'), '30');
  await page.click('#split-toggle');
  await page.mouse.click(wb.x + wb.width * 0.7, wb.y + wb.height / 2);
  assert.match(await page.textContent('#fix-count'), /No fixed regions/);
  const select = '#abstract-controls [data-param=style] select';
  let n = await runs(page);
  for (const style of ['rdp', 'fourier', 'bw']) {
    await page.selectOption(select, style);
    await waitRuns(page, ++n);
    const img = await canvasPixels(page, '#view');
    assert.match(await page.textContent('#abstract-numbers'), new RegExp(`^${style}: `));
    if (style === 'bw')
      assert.ok(
        img.data.every((v, i) => i % 4 === 3 || v === 0 || v === 255),
        'black and white',
      );
    if (style === 'rdp' || style === 'fourier') {
      const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#abstract-export-svg')]);
      const svg = readFileSync(await dl.path(), 'utf8');
      assert.match(svg, /<svg[^>]*viewBox="0 0 64 43"/);
      assert.match(svg, /<path /);
      assert.doesNotMatch(svg, /<script/i);
      assert.match(dl.suggestedFilename(), new RegExp(`small-flat-colour-regions-${style}\\.svg`));
      // Grown in lanes that traced their own contours: the one-lane SVG exactly.
      if (lanes > 1)
        assert.match(await page.textContent('#abstract-numbers'), new RegExp(`grown in ${lanes} lanes`));
      assert.equal(
        svg,
        M.abstract(readFileSync(path.join(fixtures, 'small.png')), style, {}).svg,
        `${style}: the one-lane SVG`,
      );
    }
  }
  // A slider change re-runs; an out-of-range typed value is refused and the control goes back.
  await page.selectOption(select, 'rdp');
  await waitRuns(page, ++n);
  await page.fill('#abstract-controls [data-param=rdp-epsilon] input[type=number]', '1');
  await page.dispatchEvent('#abstract-controls [data-param=rdp-epsilon] input[type=number]', 'change');
  await waitRuns(page, ++n);
  const eps1 = await canvasPixels(page, '#view');
  await page.fill('#abstract-controls [data-param=rdp-epsilon] input[type=number]', '-2');
  await page.dispatchEvent('#abstract-controls [data-param=rdp-epsilon] input[type=number]', 'change');
  await page.waitForSelector('#error:not([hidden])');
  assert.match(await page.textContent('#error'), /rdp-epsilon.*previous result is kept/);
  assert.equal(await page.inputValue('#abstract-controls [data-param=rdp-epsilon] input[type=number]'), '1');
  assert.deepEqual(await canvasPixels(page, '#view'), eps1);

  // Palette: needs a reference; its k-means colours are the only colours of the result.
  await page.selectOption(select, 'palette');
  await page.waitForSelector('body[data-abstract-state="needs-reference"]');
  await page.setInputFiles('#abstract-reference', path.join(root, 'web/samples/coffee.png'));
  await waitRuns(page, ++n);
  const swatches = await page.$$eval('#abstract-swatches .swatch', (s) => s.map((x) => x.dataset.colour));
  assert.equal(swatches.length, 6, 'palette-k defaults to 6');
  const pal = await canvasPixels(page, '#view');
  const hex = (i) => '#' + [0, 1, 2].map((c) => pal.data[i + c].toString(16).padStart(2, '0')).join('');
  for (let i = 0; i < pal.data.length; i += 4)
    assert.ok(swatches.includes(hex(i)), `${hex(i)} not in ${swatches}`);
  await page.fill('#abstract-controls [data-param=palette-k] input[type=number]', '3');
  await page.dispatchEvent('#abstract-controls [data-param=palette-k] input[type=number]', 'change');
  await waitRuns(page, ++n);
  assert.equal(await page.locator('#abstract-swatches .swatch').count(), 3);
  const pal3 = await canvasPixels(page, '#view');

  // A bad reference image: an error, and the current result and reference stay.
  await page.setInputFiles('#abstract-reference', path.join(fixtures, 'bad/truncated.png'));
  await page.waitForSelector('body[data-abstract-state="error"]');
  assert.match(
    await page.textContent('#error'),
    /reference image: truncated or corrupt png.*previous result is kept/,
  );
  assert.deepEqual(await canvasPixels(page, '#view'), pal3);
  assert.match(await page.textContent('#abstract-reference-name'), /coffee\.png/);

  // Cancel a long run (a larger photo, growth flooding everything): the page is usable within 1 s.
  await page.selectOption(select, 'modal');
  await waitRuns(page, ++n);
  await page.fill('#abstract-controls [data-param=growth-k] input[type=number]', '1000000');
  await page.dispatchEvent('#abstract-controls [data-param=growth-k] input[type=number]', 'change');
  await waitRuns(page, ++n);
  await page.setInputFiles('#file', path.join(root, 'web/samples/chelsea.png'));
  await page.waitForSelector('body[data-abstract-state="running"]');
  await page.waitForTimeout(300);
  assert.equal(
    await page.getAttribute('body', 'data-abstract-state'),
    'running',
    'still running after 300 ms',
  );
  // The worker reports the regions grown while the one engine call goes on.
  await page.waitForFunction(
    () =>
      Number(document.body.dataset.abstractProgress) >= 1 &&
      /\d+ % of the regions grown \(\d+ of \d+\)/.test(
        document.getElementById('abstract-status').textContent,
      ),
    null,
    { timeout: 10000 },
  );
  t.diagnostic(`progress shown: ${await page.textContent('#abstract-status')}`);
  assert.equal(await page.getAttribute('body', 'data-abstract-state'), 'running');
  const t0 = Date.now();
  await page.click('#abstract-cancel');
  // Stopped within 1 s: the page says so, Cancel is gone and the page answers (its thread
  // never waits on the engine); the new worker then restores photo and settings.
  await page.waitForFunction(
    () =>
      document.body.dataset.abstractState === 'cancelled' &&
      document.getElementById('abstract-cancel').hidden &&
      /Cancelled after/.test(document.getElementById('abstract-status').textContent),
    null,
    { timeout: 5000 },
  );
  const usableMs = Date.now() - t0;
  assert.ok(usableMs < 1000, `cancel took ${usableMs} ms`);
  t.diagnostic(`abstraction cancelled in ${usableMs} ms`);
  assert.equal(await page.getAttribute('body', 'data-cancels'), '1');
  await page.waitForFunction(() => document.body.dataset.respawns === '1', null, { timeout: 30000 });
  assert.equal(await page.isVisible('#error'), false, 'a cancel is not an error');
  // The restored engine abstracts again (a region budget keeps this run short).
  await page.fill('#abstract-controls [data-param=growth-budget] input[type=number]', '1000');
  await page.dispatchEvent('#abstract-controls [data-param=growth-budget] input[type=number]', 'change');
  await waitRuns(page, ++n, 30000);
  assert.match(await page.textContent('#abstract-numbers'), /^modal: \d+ seeds/);
  // And back to thresholding, which finishes on the new photo.
  await page.check('input[name=mode][value=threshold]');
  // (If the photo's own segmentation was still running, Cancel went back to the previous photo.)
  await page.waitForFunction(
    () =>
      document.body.dataset.state === 'done' &&
      document.getElementById('view').width === document.getElementById('split-original').width,
    null,
    { timeout: 30000 },
  );
  assert.ok([451, 64].includes(await page.$eval('#view', (c) => c.width)));
  const bw = await canvasPixels(page, '#view');
  assert.ok(bw.data.every((v, i) => i % 4 === 3 || v === 0 || v === 255));
  assert.deepEqual(problems, []);
});

// Issue 21 (saved as shown): the mode on screen before a reload comes back,
// with its picture; switching back is remembered too.
test('abstraction mode: a reload comes back in the mode that was shown', async (t) => {
  const { page, problems } = await openApp(t);
  await page.waitForSelector('[data-param="w-col"]');
  await page.setInputFiles('#file', path.join(fixtures, 'small.png'));
  await page.waitForFunction(() => document.getElementById('view').width === 64);
  await waitDone(page);
  await page.check('input[name=mode][value=abstract]');
  await waitRuns(page, 1);
  // An abstraction value is saved as shown: stored when it is changed, before
  // the run it starts has answered, and a reload brings it back. (This reload
  // found lane workers whose loading a superseded run aborted crashing the
  // engine worker: worker-core.js createLanePool.)
  await page.fill('#abs-p-hops-number', '17');
  await page.dispatchEvent('#abs-p-hops-number', 'change');
  assert.equal(
    await page.evaluate(() => JSON.parse(localStorage.getItem('wholetone-abstract')).values.hops),
    17,
  );
  await waitRuns(page, 2);
  // Runs started after the reload: one (the saved settings, which carry the
  // same values the mode restored, once started a second that superseded it).
  await page.addInitScript(() => {
    window.__abstractRunsStarted = 0;
    document.addEventListener('DOMContentLoaded', () =>
      new MutationObserver(() => {
        if (document.body.dataset.abstractState === 'running') window.__abstractRunsStarted += 1;
      }).observe(document.body, { attributes: true, attributeFilter: ['data-abstract-state'] }),
    );
  });
  await page.reload();
  await page.waitForFunction(() => document.body.dataset.mode === 'abstract', null, { timeout: 30000 });
  assert.equal(await page.isChecked('input[name=mode][value=abstract]'), true);
  assert.equal(await page.inputValue('#abs-p-hops-number'), '17');
  assert.equal(await page.isVisible('#energy-controls'), false, 'thresholding controls stay hidden');
  await waitRuns(page, 1); // the abstraction of the restored photo is drawn again
  assert.equal(await page.evaluate(() => window.__abstractRunsStarted), 1, 'one run after the reload');
  assert.equal(await page.evaluate(() => document.getElementById('view').width), 64);
  await page.check('input[name=mode][value=threshold]');
  await page.reload();
  await waitDone(page);
  assert.notEqual(await page.getAttribute('body', 'data-mode'), 'abstract');
  assert.equal(await page.isChecked('input[name=mode][value=threshold]'), true);
  assert.equal(await page.isVisible('#energy-controls'), true);
  // The view comes back too.
  await page.check('input[name=view][value=segments]');
  await page.reload();
  await waitDone(page);
  assert.equal(await page.isChecked('input[name=view][value=segments]'), true);
  assert.deepEqual(problems, []);
});

// Issue 21 (saved as shown): two segmentation controls changed within the
// debounce are both kept, and a value shown is saved before the engine (here
// still segmenting) answers: a reload right away shows both.
test('settings: two quick segmentation changes survive an immediate reload', async (t) => {
  const { page, problems } = await openApp(t);
  await waitDone(page);
  await page.click('#advanced > summary');
  for (const [name, value] of [
    ['hs', '9'],
    ['min-region', '40'],
  ]) {
    await page.fill(`[data-param="${name}"] input[type=number]`, value);
    await page.dispatchEvent(`[data-param="${name}"] input[type=number]`, 'change');
  }
  await page.reload(); // within the 200 ms debounce: nothing reached the engine yet
  await waitDone(page);
  assert.equal(await page.inputValue('[data-param="hs"] input[type=number]'), '9');
  assert.equal(await page.inputValue('[data-param="min-region"] input[type=number]'), '40');
  assert.deepEqual(problems, []);
});
