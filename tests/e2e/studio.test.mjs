// Issue 20: the studio for people. The picture stays in view while every
// control is used (desktop 1366x900, phone 390x844), no control is silent,
// a click-to-fix shows within a frame, a new photo shows a loading state,
// and axe-core finds nothing serious or critical. Screenshots of both sizes
// go to build/test-logs/ (studio-desktop.png, studio-phone.png, ...).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { mkdirSync, readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';
import { openApp, canvasPixels } from './support.mjs';
import { fixtures } from '../node/support.mjs';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const logs = path.join(root, 'build/test-logs');
mkdirSync(logs, { recursive: true });
const axeSource = readFileSync(createRequire(import.meta.url).resolve('axe-core/axe.min.js'), 'utf8');
const SIZES = {
  desktop: { width: 1366, height: 900 },
  phone: { width: 390, height: 844 },
};
const waitDone = (page, timeout = 30000) => page.waitForSelector('body[data-state="done"]', { timeout });

// The share of the picture's box (the canvas-wrap: what is on screen of the
// picture) inside the viewport.
const pictureInView = (page) =>
  page.evaluate(() => {
    const r = document.getElementById('drop').getBoundingClientRect();
    const w = Math.max(0, Math.min(r.right, innerWidth) - Math.max(r.left, 0));
    const h = Math.max(0, Math.min(r.bottom, innerHeight) - Math.max(r.top, 0));
    return r.width * r.height > 0 ? (w * h) / (r.width * r.height) : 0;
  });

for (const [name, viewport] of Object.entries(SIZES)) {
  test(`studio (${name} ${viewport.width}x${viewport.height}): the picture stays in view for every control; axe finds nothing serious`, async (t) => {
    const { page, problems } = await openApp(t, '/', { viewport });
    await waitDone(page);
    await page.screenshot({ path: path.join(logs, `studio-${name}.png`) });
    // Every control of the panel, the Advanced disclosure opened too.
    await page.evaluate(() => {
      for (const d of document.querySelectorAll('aside details')) d.open = true;
    });
    const ids = await page.$$eval('aside.controls :is(input, select, button, summary, a)', (els) =>
      els
        .filter((el) => el.checkVisibility() || el.classList.contains('visually-hidden'))
        .map((el, i) => {
          el.dataset.probe = String(i);
          return String(i);
        }),
    );
    assert.ok(ids.length >= 40, `${ids.length} controls in the panel`);
    const worst = { share: 1, what: 'every control' };
    for (const id of ids) {
      const sel = `[data-probe="${id}"]`;
      await page.evaluate((s) => {
        const el = document.querySelector(s);
        el.scrollIntoView({ block: 'center' });
        el.focus();
      }, sel);
      const share = await pictureInView(page);
      const onScreen = await page.$eval(sel, (el) => {
        const target = el.classList.contains('visually-hidden') ? el.nextElementSibling || el : el;
        const r = target.getBoundingClientRect();
        return r.bottom > 0 && r.top < innerHeight;
      });
      assert.ok(
        onScreen,
        `control ${await page.$eval(sel, (el) => el.id || el.outerHTML.slice(0, 80))} is on screen`,
      );
      if (share < worst.share) {
        worst.share = share;
        worst.what = await page.$eval(sel, (el) => el.id || el.textContent.trim().slice(0, 40));
      }
    }
    t.diagnostic(
      `${ids.length} controls; the least picture in view: ${(worst.share * 100).toFixed(0)} % (${worst.what})`,
    );
    assert.ok(
      worst.share >= 0.5,
      `only ${(worst.share * 100).toFixed(0)} % of the picture in view at ${worst.what}`,
    );
    // No page-level scrolling at all: the panel scrolls on its own.
    const scroll = await page.evaluate(() => ({
      x: document.documentElement.scrollWidth - innerWidth,
      y: document.documentElement.scrollHeight - innerHeight,
    }));
    assert.ok(scroll.x <= 1 && scroll.y <= 1, `the page scrolls by ${JSON.stringify(scroll)}`);
    await page.evaluate(() => document.querySelector('aside.controls').scrollTo(0, 0));
    // The toolbar by the picture: open, mode, undo/redo, before/after, downloads.
    for (const id of ['file', 'undo', 'redo', 'split-toggle', 'export-png', 'export-svg'])
      assert.equal(
        await page.$eval(`#${id}`, (el) => Boolean(el.closest('.stage'))),
        true,
        `#${id} by the picture`,
      );
    // Accessibility: axe-core, in both modes, the disclosures open.
    await page.evaluate(axeSource);
    const axe = async (label) => {
      const r = await page.evaluate(() =>
        window.axe
          .run(document, { resultTypes: ['violations'] })
          .then((res) =>
            res.violations
              .filter((v) => v.impact === 'serious' || v.impact === 'critical')
              .map((v) => `${v.id} (${v.impact}): ${v.nodes.map((n) => n.target.join(' ')).join(', ')}`),
          ),
      );
      assert.deepEqual(r, [], `axe, ${label}`);
    };
    await axe('black and white');
    await page.check('input[name=mode][value=abstract]');
    // The finished abstraction once (desktop, for its screenshot); on the phone the page as it runs.
    await page.waitForSelector(`body[data-abstract-state="${name === 'desktop' ? 'done' : 'running'}"]`, {
      timeout: 60000,
    });
    await page.screenshot({ path: path.join(logs, `studio-${name}-regions.png`) });
    await axe('flat-colour regions');
    assert.match(await page.textContent('#tagline'), /flat-colour regions/);
    assert.deepEqual(problems, []);
  });
}

test('studio: every visible control changes the picture or says why not', async (t) => {
  const { page, problems } = await openApp(t, '/', { viewport: SIZES.desktop });
  await waitDone(page);
  const params = await page.$$eval('aside.controls .param:not(#abstract-controls *)', (els) =>
    els.filter((el) => el.checkVisibility()).map((el) => el.dataset.param),
  );
  assert.ok(params.length >= 15, `${params.length} visible controls`);
  // Target black area on its own: the strength was 0, moving the target turns it on, visibly.
  assert.equal(await page.inputValue('[data-param="w-area"] input[type=number]'), '0');
  const plain = await page.getAttribute('body', 'data-result-hash');
  await page.fill('[data-param="target-area"] input[type=number]', '0.8');
  await page.locator('[data-param="target-area"] input[type=number]').blur();
  assert.equal(await page.inputValue('[data-param="w-area"] input[type=number]'), '1');
  assert.match(await page.textContent('[data-param="w-area"] .why'), /Target black area/);
  await page.waitForFunction(
    (h) => document.body.dataset.state === 'done' && document.body.dataset.resultHash !== h,
    plain,
    {
      timeout: 30000,
    },
  );
  await page.click('#reset');
  await waitDone(page);
  assert.equal(await page.inputValue('[data-param="w-area"] input[type=number]'), '0');
  const report = [];
  for (const name of params) {
    const sel = `aside [data-param="${name}"]:not(#abstract-controls *)`;
    const before = await page.evaluate(() => ({
      hash: document.body.dataset.resultHash,
      progress: Number(document.body.dataset.progress || 0),
      segs: Number(document.body.dataset.segmentations || 0),
      explained: Number(document.body.dataset.explained || 0),
    }));
    const kind = await page.$eval(sel, (el) =>
      el.querySelector('select') ? 'select' : el.querySelector('input[type=checkbox]') ? 'bool' : 'number',
    );
    if (kind === 'select') {
      const other = await page.$eval(`${sel} select`, (s) => [...s.options].find((o) => !o.selected).value);
      await page.selectOption(`${sel} select`, other);
    } else if (kind === 'bool') {
      await page.click(`${sel} input[type=checkbox]`);
    } else {
      // A decided move: a third of the range away (what a user dragging would do).
      const box = `${sel} input[type=number]`;
      const next = await page.$eval(box, (b) => {
        const v = Number(b.value),
          min = Number(b.min),
          max = Number(b.max),
          step = Number(b.step) || 1;
        const span = Math.min(max - min, Math.max(10 * step, (max - min) / 3));
        const to = max - v >= v - min ? Math.min(max, v + span) : Math.max(min, v - span);
        return String(Math.round(to / step) * step);
      });
      await page.fill(box, next);
      await page.locator(box).blur();
    }
    if (process.env.WT_VERBOSE) console.error(`moving ${name}`);
    // Either the message says why at once, or the run finishes and the
    // picture changed or the message says why.
    await page.waitForFunction(
      ({ s, b }) => {
        const el = document.querySelector(s);
        const why = el.querySelector('.why').textContent;
        const d = document.body.dataset;
        if (why && Number(d.explained || 0) === b.explained) return true; // said at once
        return d.state === 'done' && Number(d.explained || 0) > b.explained;
      },
      { s: sel, b: before },
      { timeout: 30000 },
    );
    const after = await page.evaluate(
      (s) => ({
        hash: document.body.dataset.resultHash,
        why: document.querySelector(s).querySelector('.why').textContent,
      }),
      sel,
    );
    const changed = after.hash !== before.hash;
    assert.ok(changed || after.why, `${name}: neither the picture nor a message changed`);
    report.push(`${name}: ${changed ? 'picture changed' : `says "${after.why}"`}`);
    if (process.env.WT_VERBOSE) console.error(report.at(-1));
  }
  for (const line of report) t.diagnostic(line);
  assert.deepEqual(problems, []);
});

test('studio: a click-to-fix shows within a frame; a new photo shows a loading state, never the old picture', async (t) => {
  const { page, problems } = await openApp(t, '/', { viewport: SIZES.desktop });
  await waitDone(page);
  const box = await page.locator('#view').boundingBox();
  const latencies = [];
  for (const [fx, fy] of [
    [0.5, 0.5],
    [0.3, 0.6],
    [0.7, 0.4],
  ]) {
    const before = await canvasPixels(page, '#view');
    const n = Number(await page.getAttribute('body', 'data-frames'));
    await page.evaluate(() => delete document.body.dataset.fixLatency);
    await page.locator('#view').click({ position: { x: box.width * fx, y: box.height * fy } });
    await page.waitForFunction(() => document.body.dataset.fixLatency !== undefined, null, { timeout: 5000 });
    const ms = Number(await page.getAttribute('body', 'data-fix-latency'));
    latencies.push(ms);
    assert.ok(Number(await page.getAttribute('body', 'data-frames')) > n);
    // The region under the click has the fixed colour in that very frame
    // (cycle: free -> black), unless it was black already.
    const px = await canvasPixels(page, '#view');
    const x = Math.floor(px.width * fx),
      y = Math.floor(px.height * fy);
    assert.equal(
      px.data[4 * (y * px.width + x)],
      0,
      `fixed region drawn black (was ${before.data[4 * (y * px.width + x)]})`,
    );
  }
  t.diagnostic(
    `click-to-fix latencies (click -> frame drawn): ${latencies.map((m) => m.toFixed(1)).join(', ')} ms`,
  );
  assert.ok(Math.max(...latencies) < 100, `latencies ${latencies}`);
  await waitDone(page);
  // A new photo: the old picture is covered from the moment it is chosen
  // until the new one is drawn, and the status never names the new photo over the old picture.
  await page.evaluate(() => {
    window.__overOld = [];
    window.__loadingShown = false;
    new MutationObserver(() => {
      if (!document.getElementById('loading').hidden) window.__loadingShown = true;
    }).observe(document.getElementById('loading'), { attributes: true });
    const obs = new MutationObserver(() => {
      const s = document.getElementById('status').textContent;
      if (
        /small\.png/.test(s) &&
        document.getElementById('loading').hidden &&
        document.getElementById('view').width !== 64
      )
        window.__overOld.push(s);
    });
    obs.observe(document.getElementById('status'), { childList: true, characterData: true, subtree: true });
  });
  await page.setInputFiles('#file', path.join(fixtures, 'small.png'));
  await page.waitForFunction(
    () => document.getElementById('view').width === 64 && document.body.dataset.state === 'done',
    null,
    {
      timeout: 30000,
    },
  );
  assert.equal(await page.isVisible('#loading'), false);
  assert.equal(await page.evaluate(() => window.__loadingShown), true, 'a loading state was shown');
  assert.deepEqual(await page.evaluate(() => window.__overOld), []);
  // A refused photo: the loading state goes, the previous picture stays, the message says why.
  await page.setInputFiles('#file', {
    name: 'broken.png',
    mimeType: 'image/png',
    buffer: Buffer.from('not a png at all'),
  });
  await page.waitForSelector('#error:not([hidden])');
  assert.match(await page.textContent('#error'), /broken\.png/);
  await page.waitForFunction(() => document.getElementById('loading').hidden);
  assert.equal(await page.inputValue('#file'), '', 'the file field does not keep the refused file');
  assert.deepEqual(problems, []);
});

test('studio: keyboard fixes and paints on the picture; the Advanced disclosure remembers its state', async (t) => {
  const { page, problems } = await openApp(t, '/', { viewport: SIZES.phone });
  await waitDone(page);
  await page.focus('#view');
  await page.keyboard.press('Shift+ArrowLeft');
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => /1 fixed region/.test(document.getElementById('fix-count').textContent));
  // The brush by keyboard.
  await page.check('#paint-mode');
  await page.focus('#view');
  await page.keyboard.press('Shift+ArrowUp');
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => Number(document.body.dataset.features || 0) === 1, null, {
    timeout: 30000,
  });
  // The split divider by keyboard.
  await page.click('#split-toggle');
  await page.focus('#split-divider');
  await page.keyboard.press('Home');
  assert.equal(await page.getAttribute('#split-divider', 'aria-valuenow'), '0');
  // Advanced: shut by default, opened, still open after a reload.
  assert.equal(await page.$eval('#advanced', (d) => d.open), false);
  await page.click('#advanced > summary');
  await page.reload();
  await waitDone(page);
  assert.equal(await page.$eval('#advanced', (d) => d.open), true);
  assert.deepEqual(problems, []);
});
