// Issue 14: every control the studio shows does what the parameter registry
// says (`apply`), and says so. Live, restart and picture controls change the
// running optimisation (new progress and frames) without a new segmentation;
// segment controls re-segment; load controls wait for the next photo. The
// photo is the small fixture, so each step takes a moment.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { openApp } from './support.mjs';
import { fixtures, loadModule } from '../node/support.mjs';

const M = await loadModule();
const specs = M.paramSpecs().params;
const NOTES = {
  live: 'applies live',
  restart: 'restarts the run',
  picture: 'redraws the result',
  export: 'downloads',
  segment: 're-segments',
  load: 'next photo',
};

// The page's counters (document.body.dataset).
const counters = (page) =>
  page.evaluate(() => {
    const d = document.body.dataset;
    return {
      progress: Number(d.progress || 0),
      frames: Number(d.frames || 0),
      segmentations: Number(d.segmentations || 0),
      lastChange: d.lastChange || '',
      state: d.state,
    };
  });

// A value other than the current one, inside the range (what a user could set).
function otherValue(spec, current) {
  if (spec.type === 'enum') return spec.choices.find((c) => c !== current);
  if (spec.type === 'bool') return current === '1' ? 0 : 1;
  const v = Number(current);
  const up = Number((v + 3 * spec.step).toFixed(6));
  return up <= spec.max ? up : Number((v - 3 * spec.step).toFixed(6));
}
// Moves a control as a user would: a new value in its select, checkbox or number box.
async function move(page, spec) {
  const sel = `aside [data-param="${spec.name}"]:not(#abstract-controls *)`;
  if (spec.type === 'enum') {
    const current = await page.inputValue(`${sel} select`);
    await page.selectOption(`${sel} select`, otherValue(spec, current));
  } else if (spec.type === 'bool') {
    await page.click(`${sel} input[type=checkbox]`);
  } else {
    const box = `${sel} input[type=number]`;
    await page.fill(box, String(otherValue(spec, await page.inputValue(box))));
    await page.locator(box).blur(); // commits the value: one change event, as a user's Tab would
  }
}

async function openSmallPhoto(t) {
  const app = await openApp(t);
  const { page } = app;
  await page.waitForSelector('body[data-state="done"]', { timeout: 30000 });
  await page.setInputFiles('#file', path.join(fixtures, 'small.png'));
  await page.waitForFunction(
    () => document.getElementById('view').width === 64 && document.body.dataset.state === 'done',
    null,
    { timeout: 30000 },
  );
  // Every control reachable: open the Advanced and vector options.
  await page.evaluate(() => document.querySelectorAll('aside details').forEach((d) => (d.open = true)));
  return app;
}

test('studio: each control shows how it applies, as the registry says', async (t) => {
  const { page, problems } = await openApp(t);
  await page.waitForSelector('body[data-state="done"]', { timeout: 30000 });
  const shown = await page.$$eval('aside [data-param]:not(#abstract-controls *)', (els) =>
    els
      .map((el) => ({ name: el.dataset.param, note: el.querySelector('.apply') }))
      .map((c) => ({
        name: c.name,
        apply: c.note && c.note.dataset.apply,
        text: c.note && c.note.textContent,
      })),
  );
  const expected = specs.filter((s) => s.apply !== 'abstraction' && s.group !== 'threads');
  assert.deepEqual(shown.map((c) => c.name).sort(), expected.map((s) => s.name).sort());
  for (const c of shown) {
    const spec = specs.find((s) => s.name === c.name);
    assert.equal(c.apply, spec.apply, c.name);
    assert.equal(c.text, NOTES[spec.apply], c.name);
  }
  // Only the chosen segmenter's own parameters show (under the Advanced disclosure).
  await page.click('#advanced > summary');
  const visible = (name) => page.isVisible(`#segment-controls [data-param="${name}"]`);
  assert.equal(await visible('hs'), true);
  assert.equal(await visible('slic-region-size'), false);
  await page.selectOption('[data-param="method"] select', 'slico');
  assert.equal(await visible('slic-region-size'), true);
  assert.equal(await visible('hs'), false);
  assert.deepEqual(problems, []);
});

test('studio: every live, restart and picture control changes the running optimisation without a re-segmentation', async (t) => {
  const { page, problems } = await openSmallPhoto(t);
  const immediate = specs.filter((s) => ['live', 'restart', 'picture'].includes(s.apply));
  assert.ok(immediate.length >= 24, `${immediate.length} controls`);
  for (const spec of immediate) {
    const before = await counters(page);
    await move(page, spec);
    await page.waitForFunction(
      (b) => {
        const d = document.body.dataset;
        return (
          (d.lastChange || '') !== b.lastChange &&
          Number(d.progress) > b.progress &&
          Number(d.frames) > b.frames &&
          d.state === 'done'
        );
      },
      before,
      { timeout: 20000 },
    );
    const after = await counters(page);
    assert.equal(after.segmentations, before.segmentations, `${spec.name} (${spec.apply}) re-segmented`);
    assert.ok(await page.isHidden('#error'), `${spec.name}: ${await page.textContent('#error')}`);
  }
  assert.deepEqual(problems, []);
});

test('studio: every segmentation control re-segments; export and load controls do not run the optimiser', async (t) => {
  const { page, problems } = await openSmallPhoto(t);
  const resegmented = async (what, act) => {
    const before = await counters(page);
    await act();
    await page.waitForFunction(
      (b) =>
        Number(document.body.dataset.segmentations) > b.segmentations &&
        document.body.dataset.state === 'done',
      before,
      { timeout: 30000 },
    );
    assert.ok(await page.isHidden('#error'), `${what}: ${await page.textContent('#error')}`);
  };
  const method = specs.find((s) => s.name === 'method');
  for (const m of method.choices) {
    if ((await page.inputValue('[data-param="method"] select')) !== m)
      await resegmented(`method ${m}`, () => page.selectOption('[data-param="method"] select', m));
    const own = specs.filter((s) => s.apply === 'segment' && s.methods.includes(m) && s.group !== 'threads');
    assert.ok(own.length >= 3, `${m}: ${own.length} parameters`);
    for (const spec of own) await resegmented(`${m}: ${spec.name}`, () => move(page, spec));
  }
  // The segmentation parameters of no segmenter in particular (region limits).
  for (const spec of specs.filter(
    (s) => s.apply === 'segment' && s.methods.length === 0 && s.name !== 'method',
  ))
    await resegmented(spec.name, () => move(page, spec));

  // A load parameter: accepted, said to apply to the next photo; nothing runs.
  // An export parameter: accepted at once; it changes what Download SVG
  // writes, so nothing is segmented and the optimiser does not run.
  for (const spec of specs.filter((s) => s.apply === 'export')) {
    const before = await counters(page);
    await move(page, spec);
    await page.waitForFunction((b) => (document.body.dataset.lastChange || '') !== b.lastChange, before, {
      timeout: 10000,
    });
    const after = await counters(page);
    assert.equal(after.segmentations, before.segmentations, spec.name);
    assert.equal(after.progress, before.progress, `${spec.name}: the optimiser did not run`);
  }
  for (const spec of specs.filter((s) => s.apply === 'load')) {
    const before = await counters(page);
    await move(page, spec);
    await page.waitForFunction(
      () => /applies to the next photo/.test(document.getElementById('status').textContent),
      null,
      { timeout: 10000 },
    );
    await page.waitForTimeout(300);
    const after = await counters(page);
    assert.equal(after.segmentations, before.segmentations, spec.name);
    assert.equal(after.progress, before.progress, `${spec.name}: the optimiser did not run`);
  }
  assert.deepEqual(problems, []);
});
