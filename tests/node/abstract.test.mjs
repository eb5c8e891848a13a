// The region-growth abstraction binding (wasm/bindings.cpp: Module.abstract
// and Session.abstract) and the worker's `abstract` request, with the real
// wasm module: every style renders, the result equals the native CLI's, and
// bad input becomes a JS Error with the engine's message.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';
import { readFileSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { loadModule, fixtures, root, runCli } from './support.mjs';
import { decodePng, rgba } from './png.mjs';

const require = createRequire(import.meta.url);
const Protocol = require(path.join(root, 'web/protocol.js'));
const { createWorkerCore } = require(path.join(root, 'web/worker/worker-core.js'));
const M = await loadModule();
const small = readFileSync(path.join(fixtures, 'small.png'));
const reference = readFileSync(path.join(root, 'web/samples/coffee.png'));

// RGBA pixels of a PNG the engine wrote.
const pngPixels = (buf) => rgba(decodePng(buf));

test('abstract: every style renders the photo, PNG = pixels, SVG for rdp/fourier', () => {
  for (const style of Protocol.abstractStyles) {
    const r = M.abstract(small, style, { 'palette-k': 4 }, style === 'palette' ? reference : undefined);
    assert.equal(r.width, 64);
    assert.equal(r.height, 43);
    assert.ok(r.pixels instanceof Uint8Array && r.pixels.length === 64 * 43 * 4, style);
    assert.deepEqual(pngPixels(Buffer.from(r.png)), r.pixels, `${style}: the PNG holds the pixels`);
    assert.equal(r.report.style, style);
    assert.ok(r.report.seeds.count > 0 && r.report.regions.afterFlattening > 0, JSON.stringify(r.report));
    assert.ok(r.report.timings.abstract >= 0);
    // Regions stopped early (they own no pixel) are counted; the outline
    // styles grow every region in full.
    assert.ok(
      Number.isInteger(r.report.regions.hiddenRegions) &&
        r.report.regions.hiddenRegions >= 0 &&
        r.report.regions.hiddenRegions <= r.report.regions.beforeFlattening,
      JSON.stringify(r.report),
    );
    if (style === 'rdp' || style === 'fourier') assert.equal(r.report.regions.hiddenRegions, 0);
    if (style === 'rdp' || style === 'fourier') {
      assert.match(r.svg, /<svg[^>]*viewBox="0 0 64 43"/);
      assert.match(r.svg, /<path /);
      assert.ok(r.report.shapes > 0);
    } else {
      assert.equal(r.svg, null);
    }
    if (style === 'bw') assert.ok(r.pixels.every((v, i) => (i % 4 === 3 ? v === 255 : v === 0 || v === 255)));
    if (style === 'palette') {
      assert.equal(r.report.palette.colours.length, 4);
      const allowed = new Set(r.report.palette.colours);
      for (let i = 0; i < r.pixels.length; i += 4) {
        const hex = '#' + [0, 1, 2].map((c) => r.pixels[i + c].toString(16).padStart(2, '0')).join('');
        assert.ok(allowed.has(hex), `pixel colour ${hex} is not in the palette`);
      }
    }
  }
});

test('abstract: same result as the native CLI (determinism across targets)', (t) => {
  const dir = mkdtempSync(path.join(tmpdir(), 'wt-abs-'));
  t.after(() => rmSync(dir, { recursive: true, force: true }));
  const out = path.join(dir, 'rdp.png'),
    svg = path.join(dir, 'rdp.svg');
  const cli = runCli('native', [
    'abstract',
    path.join(fixtures, 'small.png'),
    '--style',
    'rdp',
    '--rdp-epsilon',
    '2',
    '-o',
    out,
    '--svg',
    svg,
  ]);
  assert.equal(cli.status, 0, cli.stderr.toString());
  const r = M.abstract(small, 'rdp', { 'rdp-epsilon': 2 });
  assert.deepEqual(pngPixels(readFileSync(out)), r.pixels);
  assert.equal(r.svg, readFileSync(svg, 'utf8'));
});

// Wall-clock and process fields differ between runs and hosts.
function withoutClock(report) {
  const r = structuredClone(report);
  delete r.timings;
  delete r.file;
  delete r.memory.peakBytes;
  delete r.lanes;
  return r;
}

test('abstract: the CLI and wasm reports are the same JSON (one writer)', () => {
  const png = path.join(tmpdir(), `wt-report-${process.pid}.png`);
  const ref = path.join(fixtures, 'small.jpg');
  const cases = [
    ['modal', [], {}],
    ['fourier', ['--fourier-coefficients', '5'], { 'fourier-coefficients': 5 }],
    ['palette', ['--palette-from', ref, '--k', '3'], { 'palette-k': 3 }],
  ];
  for (const [style, flags, values] of cases) {
    const cli = runCli('native', [
      'abstract',
      path.join(fixtures, 'small.png'),
      '--style',
      style,
      ...flags,
      '-o',
      png,
      '--json',
    ]);
    assert.equal(cli.status, 0, cli.stderr.toString());
    const r = M.abstract(small, style, values, style === 'palette' ? readFileSync(ref) : undefined);
    assert.deepEqual(withoutClock(r.report), withoutClock(JSON.parse(cli.stdout.toString())), style);
  }
  rmSync(png, { force: true });
});

test('abstract: growth-threads splits the work, not the result (native threads = wasm lanes)', (t) => {
  // The native CLI grows 3 lanes on threads; wasm runs them one after another.
  // Same picture as one lane, and the same work counters on both targets.
  const dir = mkdtempSync(path.join(tmpdir(), 'wt-lanes-'));
  t.after(() => rmSync(dir, { recursive: true, force: true }));
  // Chelsea at 150x100: 125 regions, most of them hidden (stopped early).
  const photo = path.join(dir, 'chelsea-150.png'),
    out = path.join(dir, 'lanes.png');
  const rs = runCli('native', ['resize', path.join(root, 'web/samples/chelsea.png'), '150x100', '-o', photo]);
  assert.equal(rs.status, 0, rs.stderr.toString());
  const cli = runCli('native', ['abstract', photo, '--growth-threads', '3', '-o', out, '--json']);
  assert.equal(cli.status, 0, cli.stderr.toString());
  const rep = JSON.parse(cli.stdout.toString());
  const bytes = readFileSync(photo);
  const three = M.abstract(bytes, 'modal', { 'growth-threads': 3 });
  const one = M.abstract(bytes, 'modal', {});
  assert.deepEqual(pngPixels(readFileSync(out)), three.pixels);
  assert.deepEqual(three.pixels, one.pixels, 'the lanes do not change the picture');
  assert.equal(three.report.pixelsVisited, rep.pixelsVisited);
  assert.equal(three.report.regions.hiddenRegions, rep.regions.hiddenRegions);
  assert.ok(one.report.regions.hiddenRegions > 0, 'the early stop is exercised');
  assert.ok(three.report.pixelsVisited >= one.report.pixelsVisited, 'lanes stop hidden regions later');
  assert.throws(
    () => M.abstract(small, 'modal', { 'growth-threads': 0 }),
    (e) => e instanceof Error && /growth-threads/.test(e.message),
  );
});

test('abstract: onProgress reports regions grown, in order, ending at the total', () => {
  const calls = [];
  const r = M.abstract(small, 'modal', {}, undefined, (done, total) => calls.push([done, total]));
  assert.ok(calls.length >= 2 && calls.length <= 101, String(calls.length));
  assert.deepEqual(calls.at(-1), [r.report.seeds.count, r.report.seeds.count]);
  for (let i = 1; i < calls.length; ++i) assert.ok(calls[i][0] > calls[i - 1][0]);
  // A throwing callback: its error comes out after the engine returns, as is.
  const oops = new Error('listener failed');
  assert.throws(
    () =>
      M.abstract(small, 'modal', {}, undefined, () => {
        throw oops;
      }),
    (e) => e === oops,
  );
  assert.throws(
    () => M.abstract(small, 'modal', {}, undefined, 42),
    (e) => e instanceof Error && /progress callback must be a function/.test(e.message),
  );
  assert.equal(M.abstract(small, 'modal', {}).width, 64, 'the module still works');
});

test('abstract: RGBA input, session photo, style from values', () => {
  const img = M.decodeImage(small);
  const a = M.abstract({ pixels: img.pixels, width: 64, height: 43 }, null, { style: 'bw' });
  const s = new M.Session();
  assert.throws(
    () => s.abstract('bw', null, null),
    (e) => e instanceof Error && /no photo loaded/.test(e.message),
  );
  s.loadImage(small);
  const b = s.abstract('bw', {}, null);
  assert.equal(a.report.style, 'bw');
  assert.deepEqual(a.pixels, b.pixels);
  s.delete();
});

test('abstract: bad input is a JS Error with the engine message', () => {
  const cases = [
    [
      () => M.abstract(small, 'watercolour'),
      /style must be one of modal\|rdp\|fourier\|bw\|palette, not 'watercolour'/,
    ],
    [() => M.abstract(small, 'palette', { 'palette-k': 0 }, reference), /palette-k.*outside its range/],
    [() => M.abstract(small, 'palette', { 'palette-k': -3 }, reference), /palette-k/],
    [
      () => M.abstract(small, 'palette', {}, new Uint8Array([1, 2, 3, 4])),
      /^reference image: not a recognised image/,
    ],
    [
      () => M.abstract(small, 'palette', {}, readFileSync(path.join(fixtures, 'bad/truncated.png'))),
      /^reference image: truncated or corrupt png/,
    ],
    [() => M.abstract(small, 'palette'), /palette style needs a reference image/],
    [() => M.abstract(small, 'modal', { hops: 0 }), /hops/],
    [() => M.abstract(small, 'modal', { 'no-such': 1 }), /unknown parameter 'no-such'/],
    [() => M.abstract(small, 'modal', [1]), /parameters must be an object/],
    [() => M.abstract(new Uint8Array(0), 'modal'), /^photo: empty file/],
    [() => M.abstract({ pixels: new Uint8Array(5), width: 2, height: 2 }, 'modal'), /expected 16/],
    [() => M.abstract(small, 42), /style must be a string/],
  ];
  for (const [f, re] of cases) assert.throws(f, (e) => e instanceof Error && re.test(e.message), re.source);
});

test('worker: abstract request replies with pixels, PNG, SVG and report; errors leave the session usable', () => {
  const out = [];
  const core = createWorkerCore(M, (msg) => out.push(msg), Protocol, { schedule: () => {}, frameMs: 0 });
  let id = 1;
  const req = (type, fields) => core.handle(Protocol.request(type, id++, fields));
  req('abstract', { style: 'modal', values: {} });
  assert.match(out.at(-1).message, /no photo loaded/);
  req('load', { bytes: new Uint8Array(small).buffer });
  const before = out.length;
  req('abstract', { style: 'fourier', values: { 'fourier-coefficients': 5 } });
  const r = out.at(-1);
  assert.equal(r.type, 'abstracted', r.message);
  // Progress events for this request (id 0, request = its id) come first and
  // end with every region grown.
  const prog = out.slice(before, -1).filter((m) => m.type === 'abstractProgress');
  assert.ok(prog.length >= 1, 'progress was reported');
  assert.ok(
    prog.every((m) => m.id === 0 && m.request === r.id && m.total === r.report.regions.beforeFlattening),
  );
  assert.deepEqual([prog.at(-1).done, prog.at(-1).total], [r.report.seeds.count, r.report.seeds.count]);
  assert.equal(r.pixels.byteLength, 64 * 43 * 4);
  assert.ok(r.png instanceof ArrayBuffer && r.png.byteLength > 100);
  assert.match(r.svg, /<path /);
  assert.equal(r.report.style, 'fourier');
  req('abstract', { style: 'palette', values: {}, reference: new Uint8Array([9, 9, 9]).buffer });
  assert.equal(out.at(-1).type, 'error');
  assert.match(out.at(-1).message, /reference image: not a recognised image/);
  assert.equal(out.at(-1).fatal, false);
  req('abstract', { style: 'sketch', values: {} });
  assert.match(out.at(-1).message, /style must be one of/);
  req('abstract', { style: 'bw', values: 'hops=3' });
  assert.match(out.at(-1).message, /values must be an object/);
  req('abstract', {
    style: 'palette',
    values: { 'palette-k': 2 },
    reference: new Uint8Array(reference).buffer,
  });
  assert.equal(out.at(-1).type, 'abstracted');
  assert.equal(out.at(-1).report.palette.colours.length, 2);
  // The thresholding session still works after all this.
  req('segment', {});
  assert.equal(out.filter((m) => m.type === 'segmented').length, 1);
});

test('worker: abstraction lanes (env.lanes, lane cores) give the one-lane result; errors reply', async () => {
  const { createLaneCore } = require(path.join(root, 'web/worker/worker-core.js'));
  // Lane workers in-process: each request runs a lane core on the same module;
  // `hold` keeps the replies back until released (to change the photo meanwhile).
  let hold = null;
  const lanes = {
    count: 3,
    run(request, onProgress) {
      return new Promise((resolve, reject) => {
        const go = () =>
          createLaneCore(M, (m) => {
            if (m.type === 'progress') onProgress(m.done, m.total);
            else if (m.type === 'lane') resolve(m.result);
            else reject(new Error(m.message));
          }).handle(Object.assign({ id: 1 }, request));
        if (hold) hold.push(go);
        else go();
      });
    },
  };
  const out = [];
  const core = createWorkerCore(M, (msg) => out.push(msg), Protocol, {
    schedule: () => {},
    frameMs: 0,
    lanes,
  });
  const plain = createWorkerCore(M, () => {}, Protocol, { schedule: () => {}, frameMs: 0 });
  let id = 1;
  const ask = async (type, fields) => {
    const n = id++;
    core.handle(Protocol.request(type, n, fields));
    for (let i = 0; i < 200 && !out.some((m) => m.id === n); ++i) await new Promise((r) => setTimeout(r, 5));
    return out.find((m) => m.id === n);
  };
  const photo = readFileSync(path.join(root, 'web/samples/chelsea.png'));
  await ask('load', { bytes: new Uint8Array(small).buffer });
  plain.handle(Protocol.request('load', 1, { bytes: new Uint8Array(small).buffer }));
  for (const style of ['modal', 'bw', 'rdp']) {
    const before = out.length;
    const r = await ask('abstract', { style, values: {} });
    assert.equal(r.type, 'abstracted', r.message);
    assert.equal(r.report.lanes, 3, `${style}: lanes`);
    const one = plain.session.abstract(style, {}, null);
    assert.deepEqual(new Uint8Array(r.pixels), one.pixels, `${style}: the lanes give the one-lane picture`);
    assert.equal(r.svg, one.svg, `${style}: and the same SVG`);
    assert.equal(r.report.regions.afterFlattening, one.report.regions.afterFlattening);
    const prog = out.slice(before).filter((m) => m.type === 'abstractProgress' && m.request === r.id);
    assert.ok(prog.length >= 1 && prog.at(-1).done === prog.at(-1).total, JSON.stringify(prog.at(-1)));
  }
  // growth-threads given: one lane, as asked.
  assert.equal((await ask('abstract', { style: 'modal', values: { 'growth-threads': 2 } })).report.lanes, 1);
  // A bad value is refused by the lanes, a bad reference before they start.
  let r = await ask('abstract', { style: 'modal', values: { 'growth-k': -1 } });
  assert.equal(r.type, 'error');
  assert.match(r.message, /growth-k/);
  r = await ask('abstract', { style: 'palette', values: {}, reference: new Uint8Array([1, 2, 3]).buffer });
  assert.equal(r.type, 'error');
  assert.match(r.message, /^reference image: /);
  // A new photo while the lanes grow: that abstraction fails, nothing mixes.
  hold = [];
  const n = id++;
  core.handle(Protocol.request('abstract', n, { style: 'modal', values: {} }));
  await ask('load', { bytes: new Uint8Array(photo).buffer });
  const held = hold;
  hold = null;
  held.forEach((go) => go());
  for (let i = 0; i < 200 && !out.some((m) => m.id === n); ++i)
    await new Promise((res) => setTimeout(res, 5));
  r = out.find((m) => m.id === n);
  assert.equal(r.type, 'error');
  assert.match(r.message, /photo changed/);
  // Lane workers that cannot run: the worker grows it in one lane itself, and
  // keeps to one lane afterwards.
  let tries = 0;
  lanes.run = () => {
    ++tries;
    return Promise.reject(Object.assign(new Error('no workers here'), { laneWorkerFailed: true }));
  };
  r = await ask('abstract', { style: 'modal', values: {} });
  assert.equal(r.type, 'abstracted', r.message);
  assert.equal(r.report.lanes, 1);
  const triesThen = tries;
  assert.ok(triesThen >= 1);
  r = await ask('abstract', { style: 'bw', values: {} });
  assert.equal(r.report.lanes, 1);
  assert.equal(tries, triesThen, 'no lane workers asked again');
});

// worker.js's lane workers (createLanePool in worker-core.js), with lane
// worker stand-ins that run createLaneCore in this process.
test('worker: createLanePool starts a lane worker per lane, reuses it, and replaces a broken one', async () => {
  const { createLanePool, createLaneCore } = require(path.join(root, 'web/worker/worker-core.js'));
  const started = [];
  let behaviour = 'lane'; // what the next lane worker does: 'lane' | 'fatal' | 'error' | 'event' | 'silent'
  class LaneWorker extends EventTarget {
    constructor() {
      super();
      this.behaviour = behaviour;
      started.push(this);
    }
    postMessage(msg) {
      const reply = (m) => setImmediate(() => this.dispatchEvent(new MessageEvent('message', { data: m })));
      setImmediate(() => {
        if (this.behaviour === 'silent') return;
        if (this.behaviour === 'lane') createLaneCore(M, reply).handle(msg);
        else if (this.behaviour === 'event') this.fail('out of memory');
        else
          reply({
            id: msg.id,
            type: 'error',
            message: 'growth-k must be positive',
            fatal: this.behaviour === 'fatal',
          });
      });
    }
    terminate() {
      this.terminated = true;
    }
    // An uncaught error in the lane worker, as a browser fires it at the
    // Worker object (cancelable: not cancelled, it would be reported in the
    // engine worker's own scope as if the engine had crashed).
    fail(message) {
      const e = Object.assign(new Event('error', { cancelable: true }), { message });
      this.dispatchEvent(e);
      (this.errors ||= []).push(e);
    }
  }
  const pool = createLanePool(() => new LaneWorker(), 2);
  assert.equal(pool.count, 2);
  const photo = M.decodeImage(small);
  const request = (lane) => ({
    pixels: photo.pixels.slice().buffer,
    width: photo.width,
    height: photo.height,
    style: 'modal',
    values: {},
    lane,
    lanes: 2,
  });
  let progress = 0;
  const results = await Promise.all([0, 1].map((lane) => pool.run(request(lane), () => ++progress)));
  assert.ok(
    results.every((r) => r.owner && r.sizes),
    'lane results',
  );
  assert.ok(progress >= 2);
  await pool.run(request(0), () => {});
  assert.equal(started.length, 2, 'one lane worker per lane, reused');
  // The engine refused (not fatal): the lane worker stays.
  started[0].behaviour = 'error';
  const refused = await pool.run(request(0), () => {}).catch((e) => e);
  assert.match(refused.message, /growth-k/);
  assert.equal(refused.laneWorkerFailed, undefined);
  assert.equal(started[0].terminated, undefined);
  // A trap in a lane worker, or the worker failing: dropped, replaced next time.
  for (const how of ['fatal', 'event']) {
    started[0].behaviour = how;
    const err = await pool.run(request(0), () => {}).catch((e) => e);
    assert.equal(err.laneWorkerFailed, true, how);
    assert.equal(started[0].terminated, true);
    if (how === 'event') assert.equal(started[0].errors[0].defaultPrevented, true, "the error is the pool's");
    behaviour = 'lane';
    const n = started.length;
    await pool.run(request(0), () => {});
    assert.equal(started.length, n + 1, `${how}: a new lane worker`);
    started.unshift(started.pop()); // the current lane 0 worker first
  }
  // A lane worker that fails while idle (warm() started it; e.g. its
  // scripts did not load) or after the pool stopped it (cancel(): its load
  // aborted): the error is cancelled, and an idle one is replaced next time.
  const idlePool = createLanePool(() => new LaneWorker(), 2);
  const before = started.length;
  idlePool.warm();
  assert.equal(started.length, before + 2, 'warm starts every lane');
  const idle = started[before];
  idle.fail("Failed to execute 'importScripts': the script failed to load");
  assert.equal(idle.errors[0].defaultPrevented, true);
  assert.equal(idle.terminated, true);
  const stopped = started[before + 1];
  stopped.behaviour = 'silent'; // a request it never answers
  const run1 = idlePool.run(request(1), () => {}).catch((e) => e);
  idlePool.cancel();
  assert.equal((await run1).superseded, true);
  stopped.fail('NetworkError: aborted');
  assert.equal(stopped.errors[0].defaultPrevented, true);
  await idlePool.run(request(0), () => {});
  assert.equal(started.length, before + 3, 'the idle lane that failed got a new worker');
  // Workers that cannot start: a failure the worker answers by growing in one lane.
  const none = createLanePool(() => {
    throw new Error('Worker is not defined');
  }, 4);
  const err = await none.run(request(0), () => {}).catch((e) => e);
  assert.equal(err.laneWorkerFailed, true);
  assert.match(err.message, /could not start: Worker is not defined/);
});

test('abstract: Module.abstractLane + Session.abstractFromLanes = Module.abstract; bad lane sets refused', () => {
  const s = new M.Session();
  s.loadImage(small);
  const L = 2;
  const lanes = [1, 0].map((l) => M.abstractLane(small, 'modal', {}, l, L));
  assert.ok(lanes[0].owner instanceof Int32Array && lanes[0].owner.length === 64 * 43);
  assert.equal(lanes[0].traced, false);
  const a = s.abstractFromLanes('modal', {}, null, lanes);
  assert.deepEqual(a.pixels, M.abstract(small, 'modal', {}).pixels);
  // Outline styles: the lanes carry their traced shapes; same picture and SVG.
  const traced = [0, 1].map((l) => M.abstractLane(small, 'fourier', { 'fourier-coefficients': 5 }, l, L));
  assert.ok(
    traced[0].traced && traced[0].shapes.xy instanceof Float64Array && traced[0].shapes.region.length > 0,
  );
  const f = s.abstractFromLanes('fourier', { 'fourier-coefficients': 5 }, null, traced);
  const f1 = M.abstract(small, 'fourier', { 'fourier-coefficients': 5 });
  assert.deepEqual(f.pixels, f1.pixels);
  assert.equal(f.svg, f1.svg);
  const cut = { ...traced[1], shapes: { ...traced[1].shapes, xy: traced[1].shapes.xy.slice(1) } };
  assert.throws(
    () => s.abstractFromLanes('fourier', {}, null, [traced[0], cut]),
    /shapes' (point counts do not fit|arrays differ)/,
  );
  const bad = (ls, re) =>
    assert.throws(
      () => s.abstractFromLanes('modal', {}, null, ls),
      (e) => e instanceof Error && re.test(e.message),
      re.source,
    );
  bad([lanes[0]], /lanes 0\.\.0 of 1/);
  bad([lanes[0], lanes[0]], /each once/);
  bad([lanes[0], { ...lanes[1], owner: [1, 2] }], /'owner' must be a Int32Array/);
  bad([lanes[0], { ...lanes[1], owner: lanes[1].owner.slice(1) }], /differ in length/);
  bad('nope', /must be an array/);
  assert.throws(() => s.abstractFromLanes('rdp', {}, null, lanes), /rdp and fourier/);
  assert.throws(() => M.abstractLane(small, 'modal', {}, 2, 2), /lane 2 is not in \[0, 1\]/);
  assert.throws(() => M.abstractLane(small, 'modal', { hops: 0 }, 0, 2), /hops/);
  s.delete();
});

// ---- progressive abstraction (issue 16) -------------------------------------------------

test('abstract: onPicture gets every stage in order, the last the exact picture', () => {
  const exact = M.abstract(small, 'modal', {});
  const seen = [];
  const r = M.abstract(small, 'modal', { 'preview-stages': 3 }, undefined, undefined, (p) => seen.push(p));
  assert.deepEqual(
    seen.map((p) => [p.stage, p.of, p.exact]),
    [
      [1, 4, false],
      [2, 4, false],
      [3, 4, false],
      [4, 4, true],
    ],
  );
  for (const p of seen) assert.equal(p.pixels.length, 64 * 43 * 4);
  assert.ok(seen[0].budget < seen[1].budget && seen[1].budget < seen[2].budget, 'each stage more work');
  assert.deepEqual(seen[3].pixels, exact.pixels, 'the last picture is the exact one');
  assert.deepEqual(r.pixels, exact.pixels);
  assert.deepEqual(Buffer.from(r.png), Buffer.from(exact.png), 'byte-identical PNG');
  assert.equal(r.report.stages.length, 4);
  assert.equal(r.report.stages[3].equalPixels, 1);
  // 2 and 5 lanes (growth-threads; wasm runs them one after another): the same stages' last picture.
  for (const lanes of [2, 5]) {
    const got = [];
    M.abstract(small, 'rdp', { 'preview-stages': 3, 'growth-threads': lanes }, undefined, undefined, (p) =>
      got.push(p),
    );
    assert.equal(got.length, 4);
    assert.deepEqual(got[3].pixels, M.abstract(small, 'rdp', {}).pixels, `${lanes} lanes: exact`);
  }
  assert.throws(
    () => M.abstract(small, 'modal', { 'preview-stages': 4 }),
    (e) => e instanceof Error && /preview-stages/.test(e.message) && !e.message.includes('\n'),
  );
  assert.throws(
    () => M.abstract(small, 'modal', { 'preview-stages': 1 }, undefined, undefined, 7),
    (e) => e instanceof Error && /picture callback must be a function/.test(e.message),
  );
});

function manualWorker(extraEnv) {
  const out = [];
  const tasks = [];
  const core = createWorkerCore(M, (msg) => out.push(msg), Protocol, {
    schedule: (fn) => tasks.push(fn),
    frameMs: 0,
    ...extraEnv,
  });
  let id = 1;
  const req = (type, fields) => {
    const n = id++;
    core.handle(Protocol.request(type, n, fields));
    return n;
  };
  const drain = () => {
    while (tasks.length) tasks.shift()();
  };
  return { out, req, drain, tasks };
}

test('worker: progressive pictures come in order, then the exact reply; a new request restarts', () => {
  const { out, req, drain } = manualWorker();
  req('load', { bytes: new Uint8Array(small).buffer });
  const exact = M.abstract(small, 'bw', {});
  let before = out.length;
  const a = req('abstract', { style: 'bw', values: { 'preview-stages': 3 } });
  // The first picture is there before the handler returns.
  assert.ok(out.slice(before).some((m) => m.type === 'abstractPicture' && m.request === a && m.stage === 1));
  drain();
  const mine = out.slice(before).filter((m) => m.request === a || m.id === a);
  const kinds = mine.map((m) =>
    m.type === 'abstractPicture' ? `p${m.stage}` : m.type === 'abstracted' ? 'x' : m.type,
  );
  const pics = kinds.filter((k) => k !== 'abstractProgress');
  assert.deepEqual(pics, ['p1', 'p2', 'p3', 'x'], kinds.join(' '));
  // Progress of each stage ends before that stage's picture.
  const last = mine.at(-1);
  assert.equal(last.type, 'abstracted');
  assert.deepEqual(new Uint8Array(last.pixels), exact.pixels, 'exact byte for byte');
  assert.deepEqual(
    last.report.stages.map((s) => [s.stage, s.of, s.exact]),
    [
      [1, 4, false],
      [2, 4, false],
      [3, 4, false],
      [4, 4, true],
    ],
  );
  for (const m of mine.filter((m) => m.type === 'abstractPicture')) {
    assert.equal(m.id, 0);
    assert.equal(m.pixels.byteLength, 64 * 43 * 4);
  }
  // A change after the first picture: the running request is superseded at
  // once and the new one starts from stage 1.
  before = out.length;
  const b = req('abstract', { style: 'modal', values: { 'preview-stages': 2 } });
  const c = req('abstract', { style: 'modal', values: { 'preview-stages': 2, hops: 8 } });
  const sup = out.find((m) => m.id === b);
  assert.equal(sup.type, 'error');
  assert.equal(sup.superseded, true);
  assert.match(sup.message, /superseded/);
  drain();
  const after = out.slice(before);
  assert.ok(!after.some((m) => m.request === b && out.indexOf(m) > out.indexOf(sup)), 'nothing more of b');
  const cPics = after.filter((m) => m.request === c && m.type === 'abstractPicture').map((m) => m.stage);
  assert.deepEqual(cPics, [1, 2]);
  const cr = after.find((m) => m.id === c);
  assert.equal(cr.type, 'abstracted');
  assert.deepEqual(new Uint8Array(cr.pixels), M.abstract(small, 'modal', { hops: 8 }).pixels);
  // Out of range: the one-line error, and nothing running is superseded by it.
  const d = req('abstract', { style: 'modal', values: { 'preview-stages': 9 } });
  const de = out.find((m) => m.id === d);
  assert.equal(de.type, 'error');
  assert.match(de.message, /preview-stages/);
  assert.ok(!de.message.includes('\n'));
});

test('worker: a storm of 50 changes leaves one run going and memory flat', () => {
  const { out, req, drain, tasks } = manualWorker();
  req('load', { bytes: new Uint8Array(small).buffer });
  // Warm up once, then measure the wasm heap across the storm.
  req('abstract', { style: 'modal', values: { 'preview-stages': 3 } });
  drain();
  const heap0 = M.HEAPU8.length;
  const ids = [];
  for (let i = 0; i < 50; ++i) {
    ids.push(req('abstract', { style: 'modal', values: { 'preview-stages': 3, 'growth-k': 50 + i } }));
    if (i % 3 === 0 && tasks.length) tasks.shift()(); // some stages run in between
  }
  drain();
  const replies = ids.map((id) => out.find((m) => m.id === id));
  assert.equal(replies.filter((m) => m.type === 'abstracted').length, 1, 'one run finished');
  assert.equal(replies.at(-1).type, 'abstracted');
  assert.ok(replies.slice(0, -1).every((m) => m.type === 'error' && m.superseded));
  assert.equal(tasks.length, 0, 'nothing left running');
  assert.ok(M.HEAPU8.length <= heap0 * 1.25 + (1 << 24), `heap ${heap0} -> ${M.HEAPU8.length}`);
});

test('worker: lanes grow every stage; a superseded run stops its lane workers', async () => {
  const { createLaneCore } = require(path.join(root, 'web/worker/worker-core.js'));
  let hold = null;
  let cancels = 0;
  const lanes = {
    count: 2,
    cancel() {
      ++cancels;
    },
    run(request, onProgress) {
      return new Promise((resolve, reject) => {
        const go = () =>
          createLaneCore(M, (m) => {
            if (m.type === 'progress') onProgress(m.done, m.total);
            else if (m.type === 'lane') resolve(m.result);
            else reject(new Error(m.message));
          }).handle(Object.assign({ id: 1 }, request));
        if (hold) hold.push(go);
        else go();
      });
    },
  };
  const out = [];
  const core = createWorkerCore(M, (msg) => out.push(msg), Protocol, {
    schedule: (fn) => setTimeout(fn, 0),
    frameMs: 0,
    lanes,
  });
  let id = 1;
  const ask = async (type, fields) => {
    const n = id++;
    core.handle(Protocol.request(type, n, fields));
    for (let i = 0; i < 400 && !out.some((m) => m.id === n); ++i) await new Promise((r) => setTimeout(r, 5));
    return out.find((m) => m.id === n);
  };
  await ask('load', { bytes: new Uint8Array(small).buffer });
  const r = await ask('abstract', { style: 'rdp', values: { 'preview-stages': 2 } });
  assert.equal(r.type, 'abstracted', r.message);
  assert.equal(r.report.lanes, 2);
  assert.deepEqual(new Uint8Array(r.pixels), M.abstract(small, 'rdp', {}).pixels);
  const pics = out.filter((m) => m.type === 'abstractPicture' && m.request === r.id);
  assert.deepEqual(
    pics.map((m) => [m.stage, m.lanes]),
    [
      [1, 1], // the first preview grows in the worker itself, while the lanes start
      [2, 2],
    ],
  );
  // The preview grown in lanes is the one-lane preview (same budget, same picture).
  const one = [];
  M.abstract(small, 'rdp', { 'preview-stages': 2 }, undefined, undefined, (p) => one.push(p));
  assert.deepEqual(new Uint8Array(pics[1].pixels), one[1].pixels);
  // Supersede while the lanes hold the first stage: cancel() is called.
  hold = [];
  const n = id++;
  core.handle(Protocol.request('abstract', n, { style: 'modal', values: { 'preview-stages': 2 } }));
  const r2 = await ask('abstract', { style: 'modal', values: { 'preview-stages': 0 } });
  assert.ok(cancels >= 1);
  assert.equal(out.find((m) => m.id === n).superseded, true);
  const held = hold;
  hold = null;
  held.forEach((go) => go()); // the old lanes' late results are ignored
  // r2's own lanes were held too: release them and wait for its reply.
  for (let i = 0; i < 400 && !(r2 && r2.type) && !out.some((m) => m.id === n + 1); ++i)
    await new Promise((res) => setTimeout(res, 5));
  const final = out.find((m) => m.id === n + 1);
  assert.equal(final.type, 'abstracted', final.message);
  assert.ok(!out.some((m) => m.type === 'abstractPicture' && m.request === n && m.stage > 1));
});

test("worker: --method regiongrowth segments in the lane workers too, with segment()'s result", async () => {
  const { createLaneCore } = require(path.join(root, 'web/worker/worker-core.js'));
  let laneCalls = 0;
  let fail = false;
  const lanes = {
    count: 2,
    run(request, onProgress) {
      ++laneCalls;
      if (fail)
        return Promise.reject(Object.assign(new Error('no lane workers'), { laneWorkerFailed: true }));
      return new Promise((resolve, reject) =>
        setTimeout(
          () =>
            createLaneCore(M, (m) => {
              if (m.type === 'progress') onProgress(m.done, m.total);
              else if (m.type === 'lane') resolve(m.result);
              else reject(new Error(m.message));
            }).handle(Object.assign({ id: 1 }, request)),
          1,
        ),
      );
    },
  };
  const out = [];
  const core = createWorkerCore(M, (msg) => out.push(msg), Protocol, {
    schedule: () => {},
    frameMs: 0,
    lanes,
  });
  const plainOut = [];
  const plain = createWorkerCore(M, (msg) => plainOut.push(msg), Protocol, {
    schedule: () => {},
    frameMs: 0,
  });
  let id = 1;
  const wait = async (n) => {
    for (let i = 0; i < 400 && !out.some((m) => m.id === n); ++i) await new Promise((r) => setTimeout(r, 5));
    return out.find((m) => m.id === n);
  };
  const photo = new Uint8Array(small);
  for (const [c, list] of [
    [core, out],
    [plain, plainOut],
  ]) {
    c.handle(Protocol.request('load', id++, { bytes: photo.slice().buffer }));
    c.handle(Protocol.request('setParams', id++, { values: { method: 'regiongrowth', hops: 6 } }));
    assert.ok(!list.some((m) => m.type === 'error'), JSON.stringify(list.find((m) => m.type === 'error')));
  }
  const s = id++;
  core.handle(Protocol.request('segment', s, {}));
  // A request that needs the segmentation waits for it, then runs.
  const v = id++;
  core.handle(Protocol.request('view', v, { view: 'segments' }));
  assert.ok(!out.some((m) => m.id === v), 'the view waits for the segmentation');
  const r = await wait(s);
  assert.equal(r.type, 'segmented', r.message);
  assert.equal(r.lanes, 2);
  assert.ok(laneCalls >= 2);
  plain.handle(Protocol.request('segment', id++, {}));
  const pr = plainOut.find((m) => m.type === 'segmented');
  assert.equal(r.regions, pr.regions);
  assert.equal(r.edges, pr.edges);
  const frame = await wait(v);
  assert.equal(frame.type, 'frame');
  assert.deepEqual(
    new Uint8Array(core.session.render('segments')),
    new Uint8Array(plain.session.render('segments')),
    'the same segmentation, pixel for pixel',
  );
  // Lane workers that fail: the worker segments itself.
  fail = true;
  const s2 = id++;
  core.handle(Protocol.request('segment', s2, {}));
  const r2 = await wait(s2);
  assert.equal(r2.type, 'segmented', r2.message);
  assert.equal(r2.lanes, 1);
  assert.equal(r2.regions, pr.regions);
});

test('worker: a lane worker that dies during a refinement: the stage grows here, the run goes on', async () => {
  const { createLaneCore } = require(path.join(root, 'web/worker/worker-core.js'));
  let calls = 0;
  const lanes = {
    count: 2,
    run(request, onProgress) {
      ++calls;
      // The first lane request (stage 2's) dies, as a crashed lane worker does.
      if (calls === 1)
        return Promise.reject(Object.assign(new Error('lane worker died'), { laneWorkerFailed: true }));
      return new Promise((resolve, reject) =>
        createLaneCore(M, (m) => {
          if (m.type === 'progress') onProgress(m.done, m.total);
          else if (m.type === 'lane') resolve(m.result);
          else reject(new Error(m.message));
        }).handle(Object.assign({ id: 1 }, request)),
      );
    },
  };
  const out = [];
  const core = createWorkerCore(M, (msg) => out.push(msg), Protocol, {
    schedule: (fn) => setTimeout(fn, 0),
    frameMs: 0,
    lanes,
  });
  core.handle(Protocol.request('load', 1, { bytes: new Uint8Array(small).buffer }));
  core.handle(Protocol.request('abstract', 2, { style: 'modal', values: { 'preview-stages': 3 } }));
  for (let i = 0; i < 400 && !out.some((m) => m.id === 2); ++i) await new Promise((r) => setTimeout(r, 5));
  const r = out.find((m) => m.id === 2);
  assert.equal(r.type, 'abstracted', r.message);
  const pics = out.filter((m) => m.type === 'abstractPicture' && m.request === 2);
  assert.deepEqual(
    pics.map((m) => m.stage),
    [1, 2, 3],
  );
  assert.ok(
    pics.every((m) => m.lanes === 1),
    'stage 2 fell back to this worker, and one lane from then on',
  );
  assert.deepEqual(new Uint8Array(r.pixels), M.abstract(small, 'modal', {}).pixels);
});

test('CLI: --preview writes the first picture, -o stays the exact one, stages in --json (native and wasm)', () => {
  const dir = mkdtempSync(path.join(tmpdir(), 'wt-preview-'));
  try {
    const photo = path.join(fixtures, 'small.png');
    for (const kind of ['native', 'wasm']) {
      const plain = path.join(dir, `${kind}-plain.png`),
        out = path.join(dir, `${kind}-out.png`),
        pre = path.join(dir, `${kind}-preview.png`);
      let r = runCli(kind, ['abstract', photo, '-o', plain]);
      assert.equal(r.status, 0, String(r.stderr));
      r = runCli(kind, ['abstract', photo, '-o', out, '--preview', pre, '--json']);
      assert.equal(r.status, 0, String(r.stderr));
      assert.ok(
        readFileSync(out).equals(readFileSync(plain)),
        `${kind}: -o is the exact picture, byte for byte`,
      );
      const p = decodePng(readFileSync(pre));
      assert.deepEqual([p.width, p.height], [64, 43]);
      const j = JSON.parse(r.stdout.toString());
      assert.deepEqual(
        j.stages.map((s) => [s.stage, s.of, s.exact]),
        [
          [1, 4, false],
          [2, 4, false],
          [3, 4, false],
          [4, 4, true],
        ],
      );
      assert.equal(j.timings.stages.length, 4);
      assert.equal(j.timings.stagesCpu.length, 4);
      // The preview file is stage 1's picture.
      const pics = [];
      M.abstract(readFileSync(photo), 'modal', { 'preview-stages': 3 }, undefined, undefined, (x) =>
        pics.push(x),
      );
      assert.deepEqual(rgba(p), pics[0].pixels, `${kind}: --preview holds stage 1`);
      r = runCli(kind, ['abstract', photo, '-o', out, '--preview-stages', '9']);
      assert.equal(r.status, 2);
      assert.match(String(r.stderr), /preview-stages/);
      assert.equal(String(r.stderr).trim().split('\n').length, 1, 'one line');
      r = runCli(kind, ['abstract', photo, '-o', out, '--preview', '']);
      assert.equal(r.status, 2);
    }
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});
