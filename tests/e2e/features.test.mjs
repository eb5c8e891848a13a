// The studio's high-level features (paper section 2), undo/redo and the
// persistence of features, fixes and the uploaded photo, in Debian's Chromium.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { writeFileSync, readFileSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { openApp, FAST, snap, differing } from './support.mjs';
import { fixtures, dataDir, needData } from '../node/support.mjs';
import { encodeGreyPng } from '../node/png.mjs';

const regions = async (page) => Number(await page.getAttribute('body', 'data-regions'));
const progressCount = async (page) => Number(await page.getAttribute('body', 'data-progress'));
const waitDone = (page, timeout = 30000) => page.waitForSelector('body[data-state="done"]', { timeout });
// Waits for a run that reports progress after `since` to finish.
const waitNewRunDone = (page, since, timeout = 30000) =>
  page.waitForFunction(
    (n) => Number(document.body.dataset.progress) > n && document.body.dataset.state === 'done',
    since,
    { timeout },
  );
const waitRestores = (page, n) =>
  page.waitForFunction(
    (k) => Number(document.body.dataset.restores) === k && document.body.dataset.state === 'done',
    n,
    { timeout: 30000 },
  );
const pixel = (page, name, i) => page.evaluate(([n, i]) => window.wtSnaps[n][i], [name, i]);
// A horizontal brush stroke across the picture at height fraction fy.
async function stroke(page, fy, fx0 = 0.1, fx1 = 0.9) {
  await page.locator('#view').scrollIntoViewIfNeeded();
  const box = await page.locator('#view').boundingBox();
  const y = box.y + box.height * fy;
  await page.mouse.move(box.x + box.width * fx0, y);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width * fx1, y, { steps: 25 });
  await page.mouse.up();
}
const fixCount = (page, re) =>
  page.waitForFunction(
    (src) => new RegExp(src).test(document.getElementById('fix-count').textContent),
    re.source,
  );

test('features: a painted stroke splits regions and changes the result; undo/redo are exact; a wrong-size map is refused', async (t) => {
  const { page, problems } = await openApp(t, FAST);
  await waitDone(page);
  const r0 = await regions(page);
  await snap(page, 'before');

  await page.check('#paint-mode');
  await page.fill('#brush-size', '3');
  await page.dispatchEvent('#brush-size', 'input');
  await page.click('.feature-swatch[data-feature="2"]');
  let since = await progressCount(page);
  await stroke(page, 0.5);
  await page.waitForFunction((n) => Number(document.body.dataset.regions) > n, r0, { timeout: 20000 });
  await waitNewRunDone(page, since);
  const r1 = await regions(page);
  await snap(page, 'after');
  assert.ok(r1 > r0, `regions ${r0} -> ${r1}`);
  assert.ok((await differing(page, 'before', 'after')) > 0, 'the result changed');
  assert.equal(await page.getAttribute('body', 'data-features'), '1');
  assert.match(await page.textContent('#feature-count'), /1 feature/);
  // The overlay shows the feature (opaque boundary pixels in the stroke's row).
  const overlay = await page.$eval('#feature-overlay', (c) => {
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let edge = 0;
    for (let i = 3; i < d.length; i += 4) edge += d[i] === 255;
    return { width: c.width, edge };
  });
  assert.equal(overlay.width, 451);
  assert.ok(overlay.edge > 100, `feature boundaries drawn (${overlay.edge} pixels)`);
  // While painting, clicks do not fix regions.
  assert.match(await page.textContent('#fix-count'), /No fixed regions/);

  // A feature PNG of the wrong size: a clear error, and nothing changes.
  const dir = mkdtempSync(path.join(tmpdir(), 'wt-feat-'));
  t.after(() => rmSync(dir, { recursive: true, force: true }));
  const wrong = path.join(dir, 'wrong-size.png');
  writeFileSync(
    wrong,
    encodeGreyPng(40, 30, (x) => (x < 20 ? 1 : 2)),
  );
  await page.setInputFiles('#feature-file', wrong);
  await page.waitForSelector('#error:not([hidden])');
  assert.match(
    await page.textContent('#error'),
    /wrong-size\.png: feature map is 40x30 but the photo is 451x300; the features are unchanged/,
  );
  assert.equal(await regions(page), r1);
  assert.equal(await page.getAttribute('body', 'data-features'), '1');
  await snap(page, 'now');
  assert.equal(await differing(page, 'now', 'after'), 0);

  // Undo: the features go, the segmentation and the picture are exactly the earlier ones.
  await page.keyboard.press('Control+z');
  await waitRestores(page, 1);
  assert.equal(await regions(page), r0);
  assert.equal(await page.getAttribute('body', 'data-features'), '0');
  await snap(page, 'undone');
  assert.equal(await differing(page, 'undone', 'before'), 0, 'undo shows the earlier result exactly');
  // Redo: the stroke again, and the picture it gave.
  await page.keyboard.press('Control+Shift+z');
  await waitRestores(page, 2);
  assert.equal(await regions(page), r1);
  await snap(page, 'redone');
  assert.equal(await differing(page, 'redone', 'after'), 0, 'redo shows the later result exactly');
  // A crashed engine is replaced and gets the features back.
  await page.evaluate(() => {
    document.body.dataset.regions = '0';
    window.wholetoneSelfTest();
  });
  await page.waitForFunction(
    (n) =>
      document.body.dataset.respawns === '1' &&
      document.body.dataset.state === 'done' &&
      Number(document.body.dataset.regions) === n,
    r1,
    { timeout: 30000 },
  );
  // The eraser, wider, over the same path: no feature is left, the regions are whole again.
  await page.check('#eraser');
  await page.fill('#brush-size', '12');
  await page.dispatchEvent('#brush-size', 'input');
  await stroke(page, 0.5, 0.05, 0.95);
  await page.waitForFunction(
    (n) => Number(document.body.dataset.regions) === n && document.body.dataset.features === '0',
    r0,
    { timeout: 20000 },
  );
  // Clear: no feature map at all.
  await page.click('#clear-features');
  await page.waitForFunction(() => /No features/.test(document.getElementById('feature-count').textContent));
  await page.waitForFunction((n) => Number(document.body.dataset.regions) === n, r0, { timeout: 20000 });
  // The only console noise allowed is the trap we caused.
  assert.deepEqual(
    problems.filter((p) => !/unreachable|RuntimeError/.test(p)),
    [],
  );
});

test('undo: after a fix the previous assignment returns exactly, redo reapplies it; Ctrl+Z restores a slider', async (t) => {
  const { page, problems } = await openApp(t, FAST);
  await waitDone(page);
  await snap(page, 'before');
  // A white pixel: the click cycles its region to black.
  const white = await page.evaluate(() => {
    const r = window.wtSnaps.before;
    for (let i = 451 * 150 + 20; i < r.length; i += 53) if (r[i] === 255) return i;
    return -1;
  });
  assert.ok(white >= 0);
  const wx = white % 451,
    wy = Math.floor(white / 451);
  const box = await page.locator('#view').boundingBox();
  let since = await progressCount(page);
  await page
    .locator('#view')
    .click({ position: { x: ((wx + 0.5) * box.width) / 451, y: ((wy + 0.5) * box.height) / 300 } });
  await fixCount(page, /1 fixed region/);
  await waitNewRunDone(page, since);
  await snap(page, 'fixed');
  assert.equal(await pixel(page, 'fixed', white), 0, 'the fixed region is black');
  assert.ok((await differing(page, 'before', 'fixed')) > 0);

  await page.click('#undo');
  await waitRestores(page, 1);
  await fixCount(page, /No fixed regions/);
  await snap(page, 'undone');
  assert.equal(await differing(page, 'undone', 'before'), 0, 'undo restores the previous assignment');
  await page.keyboard.press('Control+Shift+z');
  await waitRestores(page, 2);
  await fixCount(page, /1 fixed region/);
  await snap(page, 'redone');
  assert.equal(await differing(page, 'redone', 'fixed'), 0, 'redo reapplies the fix and its result');

  // A slider change, then Ctrl+Z: the slider (and the picture) go back.
  since = await progressCount(page);
  await page.fill('[data-param="w-alike"] input[type=number]', '3');
  await page.dispatchEvent('[data-param="w-alike"] input[type=number]', 'change');
  await waitNewRunDone(page, since);
  await snap(page, 'slider');
  assert.ok((await differing(page, 'slider', 'fixed')) > 0, 'the slider changed the picture');
  await page.keyboard.press('Control+z');
  await waitRestores(page, 3);
  assert.equal(await page.inputValue('[data-param="w-alike"] input[type=number]'), '1');
  await snap(page, 'slider-undone');
  assert.equal(await differing(page, 'slider-undone', 'fixed'), 0);
  await page.waitForFunction(() => !/w-alike/.test(location.hash));
  assert.deepEqual(problems, []);
});

test('features: a BSDS ground-truth PNG from ../shared/data loads as features', async (t) => {
  if (!needData(t)) return;
  const { page, problems } = await openApp(t, FAST);
  await waitDone(page);
  await page.setInputFiles('#file', path.join(dataDir, 'bsds_3096.jpg'));
  await page.waitForFunction(() => document.getElementById('view').width === 481, null, { timeout: 20000 });
  await waitDone(page);
  const r0 = await regions(page);
  await snap(page, 'before');
  const since = await progressCount(page);
  await page.setInputFiles('#feature-file', path.join(dataDir, 'bsds_3096_gt1.png'));
  await page.waitForFunction(() => Number(document.body.dataset.features) > 1, null, { timeout: 20000 });
  await waitNewRunDone(page, since);
  const nf = Number(await page.getAttribute('body', 'data-features'));
  assert.ok(nf >= 2, `${nf} features`);
  assert.ok((await regions(page)) > r0, `regions ${r0} -> ${await regions(page)}`);
  await snap(page, 'after');
  assert.ok((await differing(page, 'before', 'after')) > 0);
  assert.deepEqual(problems, []);
});

test('persistence: a reload restores the uploaded photo, settings, fixes and features; malformed stored values fall back with a message', async (t) => {
  const { page, problems } = await openApp(t, FAST);
  await waitDone(page);
  await page.setInputFiles('#file', path.join(fixtures, 'small.png'));
  await page.waitForFunction(() => document.getElementById('view').width === 64, null, { timeout: 20000 });
  await waitDone(page);
  await page.fill('[data-param="w-opp"] input[type=number]', '0.7');
  await page.dispatchEvent('[data-param="w-opp"] input[type=number]', 'change');
  await page.waitForFunction(() => /#settings=/.test(location.hash));
  const r0 = await regions(page);
  await page.check('#paint-mode');
  await stroke(page, 0.4);
  await page.waitForFunction((n) => Number(document.body.dataset.regions) > n, r0, { timeout: 20000 });
  await waitDone(page);
  const r1 = await regions(page);
  await page.uncheck('#paint-mode');
  await page.locator('#view').click({ position: { x: 10, y: 10 } });
  await fixCount(page, /1 fixed region/);
  await waitDone(page);

  await page.reload();
  await waitDone(page);
  assert.equal(
    await page.evaluate(() => document.getElementById('view').width),
    64,
    'the uploaded photo, not the sample',
  );
  assert.equal(await page.inputValue('[data-param="w-opp"] input[type=number]'), '0.7');
  await fixCount(page, /1 fixed region/);
  assert.equal(await page.getAttribute('body', 'data-features'), '1');
  assert.equal(await regions(page), r1, 'the features split the regions again');
  assert.equal(await page.isVisible('#error'), false);

  // A saved settings file carries the features: clear them, load the file, they are back.
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-settings')]);
  const file = await download.path();
  const saved = JSON.parse(readFileSync(file, 'utf8'));
  assert.equal(saved.features.width, 64);
  assert.ok(saved.features.runs.length >= 4);
  await page.click('#clear-features');
  await page.waitForFunction((n) => Number(document.body.dataset.regions) === n, r0, { timeout: 20000 });
  await page.setInputFiles('#import-settings', file);
  await page.waitForFunction(
    (n) => Number(document.body.dataset.regions) === n && document.body.dataset.features === '1',
    r1,
    { timeout: 20000 },
  );
  await fixCount(page, /1 fixed region/);
  // A settings file with a malformed feature map is refused as a whole.
  const badFile = path.join(path.dirname(file), 'bad-features.json');
  writeFileSync(
    badFile,
    JSON.stringify({ ...saved, values: { 'w-opp': 0.2 }, features: { width: 64, height: 43, runs: [1, 5] } }),
  );
  await page.setInputFiles('#import-settings', badFile);
  await page.waitForSelector('#error:not([hidden])');
  assert.match(
    await page.textContent('#error'),
    /bad-features\.json: features: the runs cover 5 pixels, not 64x43; your current settings are unchanged/,
  );
  assert.equal(await page.inputValue('[data-param="w-opp"] input[type=number]'), '0.7');

  // Malformed stored values: the page opens the sample and says why.
  await page.evaluate(
    () =>
      new Promise((resolve, reject) => {
        localStorage.setItem(
          'wholetone-features',
          '{"format": "wholetone-features", "version": 1, "runs": [1',
        );
        const req = indexedDB.open('wholetone', 1);
        req.onsuccess = () => {
          const tx = req.result.transaction('photo', 'readwrite');
          tx.objectStore('photo').put({ kind: 'nope', name: 'x.png' }, 'last');
          tx.oncomplete = () => {
            req.result.close();
            resolve();
          };
          tx.onerror = () => reject(tx.error);
        };
        req.onerror = () => reject(req.error);
      }),
  );
  await page.reload();
  await waitDone(page);
  assert.equal(await page.evaluate(() => document.getElementById('view').width), 451, 'the sample');
  await page.waitForSelector('#error:not([hidden])');
  const msg = await page.textContent('#error');
  assert.match(msg, /saved features were ignored: malformed JSON/);
  assert.match(
    msg,
    /stored photo was ignored \(the stored photo has an unknown kind 'nope'\); showing the sample/,
  );
  assert.equal(
    await page.inputValue('[data-param="w-opp"] input[type=number]'),
    '0.7',
    'settings still restored',
  );
  assert.deepEqual(problems, []);
});

// Issue 17, item 2: a painted feature fixed White stays white through slider
// moves, undo/redo and a reload (a re-segmentation); the settings file and
// the link carry the fix; the preset's words say how.
test('fixing by feature: a feature set to White stays white through sliders, undo, a reload and a settings file', async (t) => {
  const { page, problems } = await openApp(t, FAST);
  await waitDone(page);
  // The preset that needs it says how.
  await page.selectOption('#preset', 'Colour, 80% black, boundary, fixed white foreground');
  await page.waitForFunction(() =>
    /set it to White/.test(document.getElementById('preset-help').textContent),
  );
  await waitDone(page);
  const r0 = await regions(page);
  await page.check('#paint-mode');
  await page.fill('#brush-size', '12');
  await page.dispatchEvent('#brush-size', 'input');
  let since = await progressCount(page);
  await stroke(page, 0.5, 0.2, 0.8);
  await page.waitForFunction((n) => Number(document.body.dataset.regions) > n, r0, { timeout: 20000 });
  await waitNewRunDone(page, since);
  await page.uncheck('#paint-mode');
  assert.equal(await page.isVisible('#feature-fix-help'), true);
  // Mostly black, so the band is not white by itself.
  since = await progressCount(page);
  await page.fill('[data-param="target-area"] input[type=number]', '0.95');
  await page.dispatchEvent('[data-param="target-area"] input[type=number]', 'change');
  await page.fill('[data-param="w-area"] input[type=number]', '3');
  await page.dispatchEvent('[data-param="w-area"] input[type=number]', 'change');
  await waitNewRunDone(page, since);
  // The stroke's centre row, 25%..75% across: white everywhere?
  const bandWhite = async (name) => {
    const { width, height } = await snap(page, name);
    return page.evaluate(
      ([n, w, h]) => {
        const r = window.wtSnaps[n],
          y = Math.floor(h / 2);
        let white = 0,
          all = 0;
        for (let x = Math.floor(w * 0.25); x < Math.floor(w * 0.75); ++x, ++all)
          white += r[y * w + x] === 255;
        return white / all;
      },
      [name, width, height],
    );
  };
  assert.ok((await bandWhite('free')) < 0.9, 'the free band is mostly black');
  since = await progressCount(page);
  await page.selectOption('#feature-fix-1', 'white');
  await fixCount(page, /Fixed by feature: feature 1 white/);
  await waitNewRunDone(page, since);
  assert.equal(await bandWhite('fixed'), 1, 'the fixed feature is white');
  // A slider move: still white.
  since = await progressCount(page);
  await page.fill('[data-param="w-alike"] input[type=number]', '2');
  await page.dispatchEvent('[data-param="w-alike"] input[type=number]', 'change');
  await waitNewRunDone(page, since);
  assert.equal(await bandWhite('slider'), 1, 'white after a slider move');
  // The link carries it.
  const linked = await page.evaluate(() => {
    const b64 = location.hash.slice('#settings='.length).replace(/-/g, '+').replace(/_/g, '/');
    return JSON.parse(atob(b64 + '==='.slice((b64.length + 3) % 4))).featureFixes;
  });
  assert.deepEqual(linked, [{ feature: 1, value: 'white' }]);
  // Undo the slider and the fix, then redo the fix.
  const depth = async () => Number(await page.getAttribute('body', 'data-undo-depth'));
  const undoOnce = async (kind) => {
    const d = await depth();
    // The keys, not the buttons: a click would blur the number field, whose
    // native change event would record the slider again.
    await page.keyboard.press(kind === 'undo' ? 'Control+z' : 'Control+Shift+z');
    await page.waitForFunction(
      (n) => Number(document.body.dataset.undoDepth) === n && document.body.dataset.state === 'done',
      kind === 'undo' ? d - 1 : d + 1,
      { timeout: 30000 },
    );
  };
  let undos = 0;
  while ((await page.getAttribute('body', 'data-feature-fixes')) !== '[]' && undos < 4) {
    await undoOnce('undo');
    ++undos;
  }
  // The fix and the slider: one step each (the filled number field may record twice).
  assert.ok(undos >= 2 && undos <= 3, `${undos} undo steps back to before the fix`);
  assert.equal(await page.inputValue('[data-param="w-alike"] input[type=number]'), '1');
  await fixCount(page, /^No fixed regions\.$/);
  assert.equal(await page.inputValue('#feature-fix-1'), 'free');
  await undoOnce('redo');
  await fixCount(page, /feature 1 white/);
  assert.equal(await page.inputValue('#feature-fix-1'), 'white');
  await waitDone(page);
  assert.equal(await bandWhite('redone'), 1);
  // A reload re-segments: the feature and its fix come back.
  await page.reload();
  await waitDone(page);
  await fixCount(page, /feature 1 white/);
  assert.equal(await page.inputValue('#feature-fix-1'), 'white');
  assert.equal(await bandWhite('reloaded'), 1, 'white after a reload');
  // The settings file carries it: clear the fixes, import the file, it is back.
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-settings')]);
  const file = await download.path();
  assert.deepEqual(JSON.parse(readFileSync(file, 'utf8')).featureFixes, [{ feature: 1, value: 'white' }]);
  await page.click('#clear-fixes');
  await fixCount(page, /^No fixed regions\.$/);
  assert.equal(await page.inputValue('#feature-fix-1'), 'free');
  await page.setInputFiles('#import-settings', file);
  await fixCount(page, /feature 1 white/);
  assert.deepEqual(problems, []);
});
