// Papercut and stencil (issue 19 item 1) in the studio, in Debian's Chromium:
// turning "Hold together" on shows the bridges live (the picture changes,
// its chosen colour is one 4-connected piece), the summary says how many
// islands and bridges, the Islands view marks them, and turning it off gives
// the picture back exactly.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, FAST, snap, differing } from './support.mjs';

const waitDone = (page, timeout = 30000) => page.waitForSelector('body[data-state="done"]', { timeout });

// 4-connected components of black (or white) pixels of #view.
const components = (page, black) =>
  page.$eval(
    '#view',
    (c, black) => {
      const W = c.width,
        H = c.height;
      const d = c.getContext('2d').getImageData(0, 0, W, H).data;
      const on = new Uint8Array(W * H);
      for (let i = 0; i < on.length; ++i) on[i] = d[4 * i] < 128 === black ? 1 : 0;
      const seen = new Uint8Array(W * H);
      let n = 0;
      const stack = [];
      for (let s = 0; s < on.length; ++s) {
        if (!on[s] || seen[s]) continue;
        ++n;
        seen[s] = 1;
        stack.push(s);
        while (stack.length) {
          const p = stack.pop(),
            x = p % W;
          for (const q of [x > 0 ? p - 1 : -1, x + 1 < W ? p + 1 : -1, p - W, p + W])
            if (q >= 0 && q < on.length && on[q] && !seen[q]) {
              seen[q] = 1;
              stack.push(q);
            }
        }
      }
      return n;
    },
    black,
  );
// Pixels of #view in the islands view's colours: red islands, blue bridges.
const marked = (page) =>
  page.$eval('#view', (c) => {
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let red = 0,
      blue = 0;
    for (let i = 0; i < d.length; i += 4) {
      if (d[i] === 230 && d[i + 1] === 30 && d[i + 2] === 30) red++;
      if (d[i] === 20 && d[i + 1] === 110 && d[i + 2] === 240) blue++;
    }
    return { red, blue };
  });

test('connect: toggling Hold together shows bridges live; one piece; the Islands view marks them; off restores the picture', async (t) => {
  const { page, problems } = await openApp(t, FAST);
  await waitDone(page);
  await snap(page, 'before');
  assert.equal(await page.isHidden('#islands-view'), true, 'no Islands view while connect is none');
  const before = await components(page, true);
  assert.ok(before > 1, `the sample falls apart in black: ${before} pieces`);

  await page.selectOption('#p-connect', 'black');
  await page.waitForFunction(() => document.body.dataset.connectPieces === '1', null, { timeout: 20000 });
  await waitDone(page);
  await snap(page, 'black');
  assert.ok((await differing(page, 'before', 'black')) > 0, 'the bridges show');
  assert.equal(await components(page, true), 1, 'black is one piece on screen');
  const islands = Number(await page.getAttribute('body', 'data-connect-islands'));
  const bridges = Number(await page.getAttribute('body', 'data-connect-bridges'));
  assert.ok(islands > 0 && bridges > 0 && bridges <= islands, `${islands} islands, ${bridges} bridges`);
  assert.match(
    await page.textContent('#connect-summary'),
    /^\d[\d,]* islands? of black found and joined by \d[\d,]* bridges?, \d[\d,]* pixels? long in all(, and \d[\d,]* small regions? turned black)?\./,
  );

  // Bridges in millimetres: no effect without a print width, then the
  // print width sets them (wider bridges, redrawn at once).
  await page.fill('#p-bridge-mm-number', '4');
  await page.press('#p-bridge-mm-number', 'Enter');
  await page.waitForFunction(() =>
    /No effect while "Width \(mm\)"/.test(
      document.querySelector('[data-param="bridge-mm"] .why').textContent,
    ),
  );
  await page.evaluate(() => (document.getElementById('trace-controls').open = true));
  const painted = await page.getAttribute('body', 'data-connect-bridges');
  await page.fill('[data-param="physical-width"] input[type=number]', '40');
  await page.press('[data-param="physical-width"] input[type=number]', 'Enter');
  await page.waitForFunction(
    (before) => document.body.dataset.connectBridges !== before || document.body.dataset.connectWidth !== '3',
    painted,
    { timeout: 20000 },
  );
  assert.notEqual(
    await page.getAttribute('body', 'data-connect-width'),
    '3',
    'the bridges are measured in mm',
  );
  await page.fill('[data-param="physical-width"] input[type=number]', '0');
  await page.press('[data-param="physical-width"] input[type=number]', 'Enter');
  await page.fill('#p-bridge-mm-number', '0');
  await page.press('#p-bridge-mm-number', 'Enter');
  await page.waitForFunction(() => document.body.dataset.connectWidth === '3', null, { timeout: 20000 });
  await waitDone(page);

  await page.check('input[name=view][value=islands]');
  await page.waitForFunction(
    () => {
      const c = document.getElementById('view');
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      for (let i = 0; i < d.length; i += 4)
        if (d[i] === 20 && d[i + 1] === 110 && d[i + 2] === 240) return true;
      return false;
    },
    null,
    { timeout: 10000 },
  );
  const m = await marked(page);
  assert.ok(m.red > 0 && m.blue > 0, `islands ${m.red} px red, bridges ${m.blue} px blue`);
  await page.check('input[name=view][value=result]');

  await page.selectOption('#p-connect', 'white');
  await page.waitForFunction(
    () => /of white/.test(document.getElementById('connect-summary').textContent),
    null,
    {
      timeout: 20000,
    },
  );
  await waitDone(page);
  await page.waitForFunction(() => document.body.dataset.connectPieces === '1');
  assert.equal(await components(page, false), 1, 'white is one piece on screen');

  await page.selectOption('#p-connect', 'none');
  await page.waitForFunction(() => document.getElementById('connect-summary').textContent === '', null, {
    timeout: 20000,
  });
  await waitDone(page);
  await snap(page, 'off');
  assert.equal(await differing(page, 'before', 'off'), 0, 'off: the picture as before');
  // A frame without Hold together says why it does nothing.
  await page.fill('#p-frame-number', '5');
  await page.press('#p-frame-number', 'Enter');
  await page.waitForFunction(() =>
    /No effect while "Hold together" is none/.test(
      document.querySelector('[data-param="frame"] .why').textContent,
    ),
  );
  assert.deepEqual(problems, []);
});

test('connect: the element takes connect/frame attributes and reports islands and bridges; the API renders the islands view', async (t) => {
  const { page, problems } = await openApp(t, '/embed-example.html');
  await page.waitForSelector('#cat[state="done"]', { timeout: 30000 });
  const detail = await page.evaluate(
    () =>
      new Promise((resolve) => {
        const el = document.getElementById('cat');
        const on = (e) => {
          el.removeEventListener('wholetone-done', on);
          el.removeEventListener('wholetone-error', on);
          resolve({ type: e.type, connect: e.detail.connect, message: e.detail.message });
        };
        el.addEventListener('wholetone-done', on);
        el.addEventListener('wholetone-error', on);
        el.setAttribute('connect', 'black');
        el.setAttribute('frame', '4');
      }),
  );
  assert.equal(detail.type, 'wholetone-done', detail.message);
  assert.equal(detail.connect.colour, 'black');
  assert.equal(detail.connect.frame, 4);
  assert.equal(detail.connect.pieces, 1);
  assert.ok(detail.connect.islands > 0 && detail.connect.bridges > 0);
  assert.ok(detail.connect.bridges + detail.connect.regionFlips <= detail.connect.islands);
  assert.ok(detail.connect.bridgeLength > 0);
  // The element's canvas: black with the frame is one 4-connected piece.
  const pieces = await page.$eval('#cat canvas', (c) => {
    const W = c.width,
      H = c.height;
    const d = c.getContext('2d').getImageData(0, 0, W, H).data;
    const seen = new Uint8Array(W * H);
    const dark = (p) => d[4 * p] < 128;
    let n = 0;
    for (let s = 0; s < W * H; ++s) {
      if (!dark(s) || seen[s]) continue;
      ++n;
      seen[s] = 1;
      const stack = [s];
      while (stack.length) {
        const p = stack.pop(),
          x = p % W;
        for (const q of [x > 0 ? p - 1 : -1, x + 1 < W ? p + 1 : -1, p - W, p + W])
          if (q >= 0 && q < W * H && dark(q) && !seen[q]) {
            seen[q] = 1;
            stack.push(q);
          }
      }
    }
    return n;
  });
  assert.equal(pieces, 1);
  // The API: render() resolves the connect report, the 'islands' view marks islands.
  const api = await page.evaluate(async () => {
    const { createWholetone } = await import('/lib/wholetone.mjs');
    const wt = createWholetone();
    await wt.ready;
    await wt.load('/samples/chelsea.png');
    await wt.setParams({ connect: 'white', restarts: 0 });
    await wt.segment();
    await wt.optimise();
    const canvas = document.createElement('canvas');
    const shown = await wt.render(canvas, 'islands');
    const d = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
    let blue = 0;
    for (let i = 0; i < d.length; i += 4) blue += d[i] === 20 && d[i + 1] === 110 && d[i + 2] === 240;
    const none = await wt.setParams({ connect: 'none' }).then(() => wt.render(canvas));
    wt.terminate();
    return { connect: shown.connect, blue, off: none.connect };
  });
  assert.equal(api.connect.colour, 'white');
  assert.equal(api.connect.pieces, 1);
  assert.ok(api.blue > 0, 'bridges drawn in blue');
  assert.equal(api.off, null);
  assert.deepEqual(problems, []);
});
