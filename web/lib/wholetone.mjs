// wholetone.mjs - the embedding API: the engine in its own Web Worker, behind
// promise methods. It talks to the worker (web/worker/worker.js, protocol in
// web/protocol.js) through engine-client.mjs, the same client the studio
// uses. The worker is the module worker ../worker/worker.mjs, started by
// `new Worker(new URL('../worker/worker.mjs', import.meta.url), {type:
// 'module'})` written inline, the one form bundlers (Vite, webpack) follow
// and copy; served without a bundler, it is found next to this file, so the
// package works from any folder it is served from (same origin as the page).
// Importing this file touches no browser global (safe under server-side
// rendering); only createWholetone() needs a Worker.
//
//   import { createWholetone } from './lib/wholetone.mjs';
//   const wt = createWholetone();
//   await wt.load('photo.jpg');                    // URL, Blob, ArrayBuffer, typed array, ImageData
//                                                  // -> {width, height, orientation, oriented, warning}
//   await wt.segment({ method: 'slic' });          // optional parameters first
//   await wt.optimise({ onProgress, signal });     // resolves with the final progress
//   await wt.render(canvas);                       // draws the result
//   const png = await wt.exportPng();              // a Blob (exportSvg() too)
//   wt.terminate();
//
// Every method returns a promise. A request the engine refuses rejects with an
// Error whose message is the engine's one-line message (naming the parameter
// or file at fault); the session is then unchanged. optimise() rejects with a
// DOMException named 'AbortError' when its signal aborts (the optimiser is
// paused). After terminate(), or if the engine crashes (a wasm trap: the
// worker reports a fatal error), every call rejects and `alive` is false;
// create a new instance to go on.
import { createEngineClient } from './engine-client.mjs';

function abortError(signal) {
  const reason = signal && signal.reason;
  if (reason instanceof Error && reason.name === 'AbortError') return reason;
  return new DOMException('the optimisation was aborted', 'AbortError');
}

// Reads any supported photo source into either {bytes} (an encoded file the
// engine decodes) or {pixels, width, height} (RGBA already decoded).
async function readSource(source) {
  if (typeof source === 'string' || source instanceof URL) {
    const url = new URL(String(source), globalThis.document ? document.baseURI : globalThis.location.href);
    let res;
    try {
      res = await fetch(url);
    } catch (err) {
      throw new Error(`${url.href}: ${err.message}`);
    }
    if (!res.ok) throw new Error(`${url.href}: HTTP ${res.status}`);
    return { bytes: await res.arrayBuffer() };
  }
  if (typeof Blob !== 'undefined' && source instanceof Blob) return { bytes: await source.arrayBuffer() };
  if (source instanceof ArrayBuffer) return { bytes: source.slice(0) };
  if (ArrayBuffer.isView(source)) {
    const b = source.buffer.slice(source.byteOffset, source.byteOffset + source.byteLength);
    return { bytes: b };
  }
  if (typeof ImageData !== 'undefined' && source instanceof ImageData) {
    return { pixels: source.data.slice().buffer, width: source.width, height: source.height };
  }
  if (
    source &&
    typeof source === 'object' &&
    'width' in source &&
    'height' in source &&
    typeof OffscreenCanvas !== 'undefined' &&
    ((typeof ImageBitmap !== 'undefined' && source instanceof ImageBitmap) ||
      (typeof HTMLImageElement !== 'undefined' && source instanceof HTMLImageElement) ||
      (typeof HTMLCanvasElement !== 'undefined' && source instanceof HTMLCanvasElement) ||
      source instanceof OffscreenCanvas)
  ) {
    const w = source.naturalWidth || source.width,
      h = source.naturalHeight || source.height;
    if (!w || !h) throw new Error('the image has no pixels (not loaded yet?)');
    const c = new OffscreenCanvas(w, h);
    const ctx = c.getContext('2d');
    ctx.drawImage(source, 0, 0);
    return { pixels: ctx.getImageData(0, 0, w, h).data.buffer, width: w, height: h };
  }
  throw new Error(
    'load() needs a URL, Blob, ArrayBuffer, typed array, ImageData, ImageBitmap, image or canvas',
  );
}

function draw(target, frame) {
  const canvas =
    target && target.canvas && typeof target.putImageData === 'function' ? target.canvas : target;
  if (!canvas || typeof canvas.getContext !== 'function') throw new Error('render() needs a canvas');
  if (canvas.width !== frame.width) canvas.width = frame.width;
  if (canvas.height !== frame.height) canvas.height = frame.height;
  const ctx = canvas.getContext('2d');
  ctx.putImageData(new ImageData(new Uint8ClampedArray(frame.pixels), frame.width, frame.height), 0, 0);
}

// Where the engine's files are, for every instance created afterwards that
// does not say (createWholetone's workerUrl and wasmUrl; the element's
// worker-url and wasm-url attributes win too). For a bundler that does not
// follow `new Worker(new URL(...))` (esbuild, Rollup): see the README.
const defaults = { workerUrl: null, wasmUrl: null };
export function setDefaults({ workerUrl, wasmUrl } = {}) {
  if (workerUrl !== undefined) defaults.workerUrl = workerUrl || null;
  if (wasmUrl !== undefined) defaults.wasmUrl = wasmUrl || null;
}

// createWholetone(options?) -> the API object (synchronously; the engine loads
// in the background and every method waits for it; `ready` resolves with
// {version, params, presets} or rejects if the engine cannot load).
//   options.workerUrl  where web/worker/worker.mjs is (default: next to this
//                      file, as the bundler placed it); e.g. for a bundler that
//                      does not follow workers (esbuild, Rollup: see README)
//   options.wasmUrl    where web/engine/wholetone.wasm is (default: next to
//                      the worker, as the bundler placed it)
//   options.onFrame    called with {width, height, view, pixels} for every
//                      frame the optimiser pushes while it runs (the live view)
//   options.onCrash    called with an Error when the engine dies by itself
//                      (a wasm trap, a failed start), not after terminate()
export function createWholetone(options = {}) {
  const progressListeners = new Set(); // the optimise() calls waiting for convergence
  const abstractListeners = new Map(); // request id -> {onPicture, onProgress} of abstract()
  const safely = (fn, arg) => {
    if (!fn) return;
    try {
      fn(arg);
    } catch (err) {
      setTimeout(() => {
        throw err;
      });
    }
  };
  const failListeners = (err) => {
    for (const l of [...progressListeners]) l.fail(err);
  };
  const base = () => (globalThis.document ? document.baseURI : globalThis.location?.href);
  const absolute = (u) => (u ? new URL(String(u), base()).href : null);
  const workerUrl = absolute(options.workerUrl || defaults.workerUrl);
  const wasmUrl = absolute(options.wasmUrl || defaults.wasmUrl);
  const client = createEngineClient({
    workerUrl,
    createWorker:
      options.createWorker || // tests only: a Worker stand-in
      (workerUrl
        ? (url) => new Worker(url, { type: 'module' })
        : () => new Worker(new URL('../worker/worker.mjs', import.meta.url), { type: 'module' })),
    configure: { wasmUrl },
    respawn: false, // a crash finishes this instance: create a new one to go on
    onProgress: (p) => {
      for (const l of [...progressListeners]) l.progress(p);
    },
    onFrame: (frame) => {
      if (options.onFrame) options.onFrame(frame);
    },
    onAbstractPicture: (m) => {
      const l = abstractListeners.get(m.request);
      if (l)
        safely(l.onPicture, {
          stage: m.stage,
          of: m.of,
          exact: false,
          budget: m.budget,
          ms: m.ms,
          width: m.width,
          height: m.height,
          image: new ImageData(new Uint8ClampedArray(m.pixels), m.width, m.height),
        });
    },
    onAbstractProgress: (m) => {
      const l = abstractListeners.get(m.request);
      if (l) safely(l.onProgress, { done: m.done, total: m.total });
    },
    // The optimiser stopped on an error (the instance stays usable): optimise() rejects.
    onError: failListeners,
    onCrash: (err) => {
      failListeners(err);
      if (options.onCrash) setTimeout(() => options.onCrash(err));
    },
  });
  const ready = client.ready;
  const call = client.call;

  const api = {
    ready,
    // Decodes a photo (or takes decoded RGBA), turned as its EXIF
    // Orientation tag says unless the 'orientation' parameter is 'ignore'.
    // Resolves {width, height, workingWidth, workingHeight, orientation,
    // oriented, warning}: the size as displayed (every coordinate, e.g. of
    // fix(), is in its pixels; exports come at this size), the size the
    // optimiser works at and frames come in (the "working-pixels"
    // parameter, about a megapixel by default), the file's EXIF tag (1..8,
    // 0 for none or decoded pixels), whether the pixels were turned, and a
    // one-line warning (malformed EXIF, ignored: the photo is used as
    // stored) or null. A failure keeps the previous photo.
    async load(source) {
      if (client.failure) throw client.failure;
      const s = await readSource(source);
      const r = s.bytes
        ? await call('load', { bytes: s.bytes }, [s.bytes])
        : await call('setImage', { pixels: s.pixels, width: s.width, height: s.height }, [s.pixels]);
      return {
        width: r.width,
        height: r.height,
        workingWidth: r.workingWidth,
        workingHeight: r.workingHeight,
        orientation: r.orientation || 0,
        oriented: Boolean(r.oriented),
        warning: r.warning || null,
      };
    },
    // Registry parameters {name: value} (numbers, or strings as on the CLI,
    // e.g. {method: 'slic'}); validated together, all or nothing. Each takes
    // effect as its registry entry's `apply` says ((await wt.ready).params):
    // 'live' ones change a running optimisation at once (it reheats),
    // 'restart' ones start a new run on the same segmentation, 'picture' ones
    // change only the finished picture, 'export' ones only exportSvg(),
    // 'segment' ones wait for the next
    // segment(), 'load' ones for the next load().
    async setParams(values) {
      await call('setParams', { values: values || {} });
    },
    // A named preset (the paper's Figure 9 rows; see (await wt.ready).presets).
    async preset(name) {
      await call('preset', { name: String(name) });
    },
    // Segments with the current parameters (after applying `params`, if
    // given), builds the region graph and starts the optimiser. Resolves
    // {regions, edges, ms, workingWidth, workingHeight}.
    async segment(params) {
      if (params && Object.keys(params).length) await api.setParams(params);
      const r = await call('segment', {});
      return {
        regions: r.regions,
        edges: r.edges,
        ms: r.ms,
        workingWidth: r.workingWidth,
        workingHeight: r.workingHeight,
      };
    },
    // Runs (or resumes) the optimiser until it converges; resolves with the
    // final progress {temperature, energy, best, steps, visits, phase, done}.
    // onProgress(progress) is called about every 90 ms. Parameter changes and
    // fixes made meanwhile reheat the same run, which then converges again.
    optimise({ onProgress, signal } = {}) {
      if (client.failure) return Promise.reject(client.failure);
      if (signal && signal.aborted) return Promise.reject(abortError(signal));
      return new Promise((resolve, reject) => {
        let started = false; // progress before the 'anneal' reply is from an older run
        const listener = {
          progress(p) {
            if (!started) return;
            if (onProgress) {
              try {
                onProgress(p);
              } catch (err) {
                setTimeout(() => {
                  throw err;
                });
              }
            }
            if (p.done) finish(null, p);
          },
          fail(err) {
            finish(err);
          },
        };
        const onAbort = () => {
          finish(abortError(signal));
          call('pause', {}).catch(() => {});
        };
        function finish(err, p) {
          progressListeners.delete(listener);
          if (signal) signal.removeEventListener('abort', onAbort);
          if (err) reject(err);
          else resolve(p);
        }
        progressListeners.add(listener);
        if (signal) signal.addEventListener('abort', onAbort, { once: true });
        call('anneal', {}).then(
          () => {
            started = true;
          },
          (err) => finish(err),
        );
      });
    },
    // Region abstraction (GI 2020) of the loaded photo, progressive (issue
    // 16): onPicture({stage, of, exact, budget, ms, width, height, image:
    // ImageData}) is called with each preview ("preview-stages" of them, 3
    // unless `values` says otherwise) and finally with the exact picture,
    // which is also what the promise resolves with: {width, height, image,
    // png: Blob, svg (rdp/fourier, else null), report, warning}.
    // onProgress({done, total}): regions grown in the current stage. style:
    // modal | rdp | fourier | bw | palette (which needs `reference`, the image
    // file's bytes as an ArrayBuffer or Blob); values: the registry's
    // "regiongrowth" parameters. A newer abstract() call supersedes a running
    // one at once: the older promise rejects with an Error whose
    // `superseded` is true.
    async abstract({ style = 'modal', values = {}, reference, onPicture, onProgress } = {}) {
      const specs = (await ready).params;
      const stages = specs.find((p) => p.name === 'preview-stages');
      const v = Object.assign({}, values);
      if (!('preview-stages' in v) && stages)
        v['preview-stages'] = stages.interactiveDefault ?? stages.default;
      const fields = { style, values: v };
      const transfer = [];
      if (reference != null) {
        fields.reference = reference instanceof Blob ? await reference.arrayBuffer() : reference.slice(0);
        transfer.push(fields.reference);
      }
      const p = call('abstract', fields, transfer);
      abstractListeners.set(p.requestId, { onPicture, onProgress });
      try {
        const r = await p;
        const image = new ImageData(new Uint8ClampedArray(r.pixels), r.width, r.height);
        const stagesDone = r.report.stages || [];
        safely(onPicture, {
          stage: stagesDone.length || 1,
          of: stagesDone.length || 1,
          exact: true,
          budget: Number(v['growth-budget'] || 0),
          ms: stagesDone.length ? stagesDone.at(-1).ms : r.report.timings.abstract,
          width: r.width,
          height: r.height,
          image,
        });
        return {
          width: r.width,
          height: r.height,
          image,
          png: new Blob([r.png], { type: 'image/png' }),
          svg: r.svg,
          report: r.report,
          warning: r.warning,
        };
      } finally {
        abstractListeners.delete(p.requestId);
      }
    },
    // Stops the optimiser after its current slice; resolves when it has.
    async pause() {
      await call('pause', {});
    },
    // A new random start with this seed (the photo stays segmented).
    async restart(seed) {
      await call('restart', { seed: Number(seed) });
    },
    // Pins the region under pixel (x, y): 'black' | 'white' | 'free' | 'cycle'.
    // Resolves {region, value, fixes, featureFixes}.
    async fix(x, y, value = 'cycle') {
      const r = await call('fix', { x, y, value });
      return { region: r.region, value: r.value, fixes: r.fixes, featureFixes: r.featureFixes };
    },
    // High-level features (paper section 2): a label image (URL, Blob,
    // ArrayBuffer or typed array of a PNG/JPEG file: each distinct grey or
    // colour is one feature), or {width, height, values: Int32Array} (one id
    // per pixel, negative = none), at the photo's size; null removes them.
    // They take effect at the next segment(). Resolves {ids, featureFixes}:
    // the map's feature ids, and the fixes by feature kept (those whose id
    // the new map has).
    async setFeatures(source) {
      if (source === null || source === undefined) {
        await call('clearFeatures', {});
        return { ids: [], featureFixes: [] };
      }
      if (source && typeof source === 'object' && source.values instanceof Int32Array) {
        const values = source.values.slice().buffer;
        const r = await call('setFeatures', { values, width: source.width, height: source.height }, [values]);
        return { ids: r.ids, featureFixes: r.featureFixes };
      }
      const s = await readSource(source);
      if (!s.bytes)
        throw new Error('setFeatures() needs a label image file or {width, height, values: Int32Array}');
      const r = await call('loadFeatures', { bytes: s.bytes }, [s.bytes]);
      return { ids: r.ids, featureFixes: r.featureFixes };
    },
    // Pins every region of feature `id` (an id of the feature map):
    // 'black' | 'white' | 'free'; kept by id, so it holds through
    // re-segmentations (the paper's fixed foreground). Live: the running
    // optimisation reheats. Resolves {feature, value, fixes, featureFixes}.
    async fixFeature(id, value) {
      const r = await call('fixFeature', { feature: id, value });
      return { feature: r.feature, value: r.value, fixes: r.fixes, featureFixes: r.featureFixes };
    },
    // Replaces every fix with a fix list ([{x, y, value} | {region, value} |
    // {feature, value}], value 'black' | 'white' | 'free', the CLI's --fix
    // format) and starts a fresh run with them pinned; all or nothing.
    // Resolves {fixes, featureFixes}.
    async setFixes(list) {
      const r = await call('setFixes', { fixes: list });
      return { fixes: r.fixes, featureFixes: r.featureFixes };
    },
    // Drops every fix (by point and by feature).
    async clearFixes() {
      await call('clearFixes', {});
    },
    // The current picture as ImageData: 'result' | 'segments' | 'mean' | 'original' | 'islands'.
    async frame(view = 'result') {
      const f = await call('view', { view });
      return new ImageData(new Uint8ClampedArray(f.pixels), f.width, f.height);
    },
    // Draws the current picture into a canvas (HTMLCanvasElement,
    // OffscreenCanvas or a 2D context), resizing it to the photo.
    // Resolves {width, height, view, connect}: connect (views 'result' and
    // 'islands') is what "connect" did - islands, bridges, their length -
    // or null when it is none.
    async render(canvas, view = 'result') {
      const f = await call('view', { view });
      draw(canvas, f);
      return { width: f.width, height: f.height, view: f.view, connect: f.connect ?? null };
    },
    // The current result as a PNG Blob (post-processing applied).
    async exportPng() {
      const r = await call('export', { format: 'png' });
      return new Blob([r.bytes], { type: r.mime });
    },
    // The current result traced to an SVG Blob (image/svg+xml).
    async exportSvg() {
      const r = await call('export', { format: 'svg' });
      return new Blob([r.text], { type: r.mime });
    },
    // False once terminated or crashed (every call then rejects).
    get alive() {
      return client.alive;
    },
    // Stops the worker; pending and later calls reject.
    terminate() {
      client.terminate('this wholetone instance was terminated');
      failListeners(client.failure);
    },
    // Diagnostics: makes the engine trap, as a crash inside wasm would (the
    // instance dies; tests use it to exercise recovery).
    async selfTest(kind = 'trap') {
      await call('selfTest', { kind });
    },
  };
  return api;
}
