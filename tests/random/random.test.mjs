// Issue 21: a seeded, replayable random-interaction run over the studio.
// Every visible control of the panel (random values over its whole range),
// fixes on the picture, mode and view switches, undo/redo, uploads of good
// and bad files, exports, Cancel at random moments, the page's questions
// and offers, and reloads. It asserts: no page or console error; after
// every action, within a bound, a picture on screen (or a question or an
// offer the page shows); after each reload, the state shown before it (every
// control's value, mode, view, fixes, photo); a flat JS heap between reloads.
//
//   npm run test:random        (or WT_RANDOM_SEED=N WT_RANDOM_ACTIONS=M node --test tests/random/)
//
// replays a run (a failure prints that command with its seed, every action
// and the page's state). `npm test` runs it as its own tier (seed 20261223,
// 120 actions, about 4-5 minutes). A seed replays the same actions; their
// interleaving with the engine depends on timing.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { openApp } from '../e2e/support.mjs';

const SEED = Number(process.env.WT_RANDOM_SEED || 20261223);
const ACTIONS = Number(process.env.WT_RANDOM_ACTIONS || 120);
// A picture (or a question, or an offer) on screen within SETTLE_MS; a run
// still going after PATIENCE_MS is cancelled, as a user who waited would
// (some allowed values make an abstraction or a segmentation long: those
// show progress and Cancel, which is what the page owes them).
const SETTLE_MS = 60000;
const PATIENCE_MS = 20000;
const HEAP_GROWTH = 40 << 20; // bytes of JS heap a reload-free stretch may gain
const coffee = readFileSync(new URL('../../web/samples/coffee.png', import.meta.url));

// mulberry32: a small seeded generator (the test's own; the engine has its own).
function generator(seed) {
  let a = seed >>> 0;
  const next = () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  return { next, int: (n) => Math.floor(next() * n), pick: (list) => list[Math.floor(next() * list.length)] };
}

// What the page shows when nothing is running: 'threshold' | 'abstract' (a
// picture), 'ask' | 'offer' (a question or an offer), or false (busy).
function settledState() {
  const b = document.body.dataset;
  const shown = (id) => !document.getElementById(id).hidden;
  if (shown('long-offer')) return 'ask';
  if (b.state === 'empty') return shown('reopen-offer') ? 'offer' : 'empty';
  if (shown('cancel') || b.loading) return false;
  const view = document.getElementById('view');
  if (!view.width) return false;
  if (document.querySelector('input[name=mode][value=abstract]').checked)
    return ['done', 'cancelled', 'error', 'needs-reference'].includes(b.abstractState) ? 'abstract' : false;
  // Optimising counts: the picture is on screen and improves while it runs.
  return ['done', 'paused', 'running', 'error'].includes(b.state) ? 'threshold' : false;
}
// The thresholding controls whose shown value is not the saved one
// (localStorage), given the values a fresh page showed (the defaults).
function unsaved(defaults) {
  const saved = JSON.parse(localStorage.getItem('wholetone-settings') || '{}').values || {};
  const out = [];
  for (const wrap of document.querySelectorAll('.controls [data-param]')) {
    const el = wrap.querySelector('input[type=number], select, input[type=checkbox]');
    if (!el || el.id.startsWith('abs-')) continue;
    const name = wrap.dataset.param;
    const shown = el.type === 'checkbox' ? el.checked : el.value;
    const want = name in saved ? saved[name] : defaults[el.id];
    const same =
      el.type === 'number'
        ? Math.abs(Number(shown) - Number(want)) <= 1e-9 * Math.max(1, Math.abs(Number(want)))
        : String(shown) === String(want) || (el.type === 'checkbox' && Boolean(shown) === Boolean(want));
    if (!same) out.push(`${name}: shown ${shown}, saved ${want}`);
  }
  return out;
}
// The state a reload must bring back.
function shownState() {
  const values = {};
  for (const el of document.querySelectorAll(
    '[data-param] input[type=number], [data-param] select, [data-param] input[type=checkbox]',
  ))
    values[el.id] = el.type === 'checkbox' ? el.checked : el.value;
  return {
    values,
    mode: document.querySelector('input[name=mode]:checked')?.value,
    view: document.querySelector('input[name=view]:checked')?.value,
    fixes: document.getElementById('fix-count').textContent,
    photo: document.body.dataset.photo,
  };
}

test(`random interaction: seed ${SEED}, ${ACTIONS} actions`, async (t) => {
  const { page, problems } = await openApp(t);
  const cdp = await page.context().newCDPSession(page);
  const heap = async () => {
    await cdp.send('HeapProfiler.collectGarbage');
    return (await cdp.send('Runtime.getHeapUsage')).usedSize;
  };
  const r = generator(SEED);
  const log = [];
  const settle = async () => {
    let handle;
    try {
      handle = await page.waitForFunction(settledState, null, { timeout: PATIENCE_MS, polling: 100 });
    } catch {
      for (const id of ['cancel', 'abstract-cancel'])
        if (await page.isVisible(`#${id}`)) await page.click(`#${id}`);
      log.push('  (still running after 20 s: cancelled)');
      handle = await page.waitForFunction(settledState, null, {
        timeout: SETTLE_MS - PATIENCE_MS,
        polling: 100,
      });
    }
    const s = await handle.jsonValue();
    if (s === 'threshold' || s === 'abstract') {
      // A picture was drawn: the canvas is not transparent (an all-black or
      // all-white result is a picture; weights can ask for one).
      const drawn = await page.$eval('#view', (c) => {
        const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
        for (let i = 3; i < d.length; i += 4 * 97) if (d[i] > 0) return true;
        return false;
      });
      assert.ok(drawn, 'no picture on screen');
    }
    return s;
  };

  // Sets a random visible control of the panel to a random value of its range.
  const moveControl = async () => {
    const controls = await page.$$eval('.controls [data-param]', (els) =>
      els
        .map((e) => {
          const seen = (el) => el && el.checkVisibility({ checkVisibilityCSS: true }) && !el.disabled;
          const num = e.querySelector('input[type=number]');
          const sel = e.querySelector('select');
          const box = e.querySelector('input[type=checkbox]');
          if (seen(num))
            return { id: num.id, kind: 'number', min: +num.min, max: +num.max, step: +num.step || 1 };
          if (seen(sel)) return { id: sel.id, kind: 'select', options: [...sel.options].map((o) => o.value) };
          if (seen(box)) return { id: box.id, kind: 'checkbox' };
          return null;
        })
        .filter(Boolean),
    );
    if (!controls.length) return 'no control visible';
    const c = r.pick(controls);
    if (c.kind === 'number') {
      // The photo limit stays at 1 MP or more: below it the saved photo
      // itself is refused at the next reload (a documented refusal, not what
      // this run checks).
      const min = /max-pixels/.test(c.id) ? Math.max(c.min, 1e6) : c.min;
      const steps = Math.floor((c.max - min) / c.step);
      const v = +(min + r.int(steps + 1) * c.step).toPrecision(12);
      await page.fill(`#${c.id}`, String(v));
      await page.dispatchEvent(`#${c.id}`, 'change');
      return `${c.id} = ${v}`;
    }
    if (c.kind === 'select') {
      const v = r.pick(c.options);
      await page.selectOption(`#${c.id}`, v);
      return `${c.id} = ${v}`;
    }
    await page.click(`#${c.id}`);
    return `${c.id} toggled`;
  };
  const clickPicture = async () => {
    const box = await page.locator('#view').boundingBox();
    if (!box) return 'no picture';
    const x = 1 + r.int(Math.max(1, box.width - 2)),
      y = 1 + r.int(Math.max(1, box.height - 2));
    await page.mouse.click(box.x + x, box.y + y);
    return `click at ${x},${y}`;
  };
  const upload = async (good) => {
    const name = good ? 'coffee.png' : 'broken.jpg';
    const bytes = good ? coffee : Buffer.from(Array.from({ length: 4096 }, () => r.int(256)));
    await page.setInputFiles('#file', { name, mimeType: good ? 'image/png' : 'image/jpeg', buffer: bytes });
    return `upload ${name}`;
  };
  // One of the enabled, shown choices of a radio group (the views are
  // disabled in the abstraction mode; the Islands view shows only while
  // "Hold together" is on).
  const clickRadio = async (name) => {
    const values = await page.$$eval(`input[name=${name}]:not(:disabled)`, (els) =>
      els.filter((e) => e.getClientRects().length > 0).map((e) => e.value),
    );
    if (!values.length) return `no ${name} enabled`;
    const v = r.pick(values);
    await page.click(`input[name=${name}][value=${v}]`);
    return `${name} ${v}`;
  };
  const clickIfShown = async (id) => {
    if (!(await page.isVisible(`#${id}`))) return `${id} not shown`;
    // It may go between the look and the click (a Cancel whose call ended).
    const done = await page.click(`#${id}`, { timeout: 2000 }).then(
      () => true,
      () => false,
    );
    return done ? `clicked ${id}` : `${id} went before the click`;
  };
  // The long-segmentation question: mostly "keep"; else "run", then Cancel
  // after a moment (a run of minutes is not waited for).
  const answerQuestion = async () => {
    if (!(await page.isVisible('#long-offer'))) return 'no question';
    if (r.next() < 0.7) {
      await page.click('#long-keep');
      return 'question: keep';
    }
    await page.click('#long-run');
    await page.waitForTimeout(300 + r.int(1500));
    await clickIfShown('cancel');
    return 'question: run, then cancel';
  };
  const reload = async () => {
    // A reload at a settled moment brings back what was shown.
    const s = await settle();
    if (s === 'ask') await page.click('#long-keep'); // the question itself is not saved
    if (s === 'ask') await settle();
    const before = await page.evaluate(shownState);
    assert.deepEqual(
      await page.evaluate(unsaved, defaults),
      [],
      'before the reload: a value shown is not saved',
    );
    await page.reload();
    const after = await settle();
    if (after !== 'ask') {
      const shown = await page.evaluate(shownState);
      const said = `${await page.textContent('#error')} ${await page.textContent('#notice')}`;
      assert.deepEqual(
        shown,
        before,
        `the reload did not bring back what was shown (the page said: ${said})`,
      );
    }
    heapStart = await heap();
    return 'reload';
  };
  const actions = [
    [30, moveControl],
    [10, clickPicture],
    [4, () => clickRadio('mode')],
    [4, () => clickRadio('view')],
    [6, () => page.keyboard.press('Control+z').then(() => 'undo')],
    [3, () => page.keyboard.press('Control+y').then(() => 'redo')],
    [3, () => upload(true)],
    [2, () => upload(false)],
    [3, () => clickIfShown('export-png')],
    [6, () => page.waitForTimeout(r.int(400)).then(() => clickIfShown('cancel'))],
    [4, answerQuestion],
    [2, () => clickIfShown('advanced > summary')], // the segmentation controls (black and white only)
    [2, () => clickIfShown('reopen')],
    [4, reload],
  ];
  const total = actions.reduce((s, [w]) => s + w, 0);
  const choose = () => {
    let k = r.int(total);
    for (const [w, fn] of actions) {
      if (k < w) return fn;
      k -= w;
    }
    return actions[0][1];
  };

  let heapStart = 0;
  let defaults = {};
  try {
    await settle();
    heapStart = await heap();
    defaults = (await page.evaluate(shownState)).values; // a fresh profile: the defaults
    for (let i = 0; i < ACTIONS; ++i) {
      const what = await choose()();
      log.push(`${i}: ${what}`);
      await page.waitForTimeout(r.int(300));
      if (r.next() < 0.6 || i === ACTIONS - 1) {
        const s = await settle();
        // Answer what the page asks, as a user would, before going on.
        if (s === 'ask') await page.click('#long-keep');
        // Saved as shown, after every action that settled.
        assert.deepEqual(
          await page.evaluate(unsaved, defaults),
          [],
          'a control shows a value that is not saved',
        );
        const used = await heap();
        assert.ok(
          used - heapStart < HEAP_GROWTH,
          `the JS heap grew by ${((used - heapStart) / 1e6).toFixed(1)} MB`,
        );
      }
      assert.deepEqual(problems, [], 'page or console errors');
    }
    await settle();
    t.diagnostic(`${ACTIONS} actions, JS heap ${((await heap()) / 1e6).toFixed(1)} MB at the end`);
  } catch (err) {
    // The page's state and the last actions first: a summary that keeps
    // only the first lines of a failure still says what went wrong where.
    const state = await page
      .evaluate(() =>
        JSON.stringify({
          dataset: { ...document.body.dataset },
          cancel: !document.getElementById('cancel').hidden,
          view: document.getElementById('view').width,
          abstractStatus: document.getElementById('abstract-status').textContent,
          error: document.getElementById('error').textContent,
          notice: document.getElementById('notice').textContent,
        }),
      )
      .catch(() => '?');
    err.message +=
      `\n  replay: WT_RANDOM_SEED=${SEED} WT_RANDOM_ACTIONS=${ACTIONS} node --test tests/random/` +
      `\n  status: ${await page.textContent('#status').catch(() => '?')}` +
      `\n  page: ${state}` +
      `\n  last actions (of ${log.length}):\n    ${log.slice(-25).join('\n    ')}`;
    t.diagnostic(`every action:\n${log.join('\n')}`);
    throw err;
  }
  assert.deepEqual(problems, []);
});
