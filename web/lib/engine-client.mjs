// engine-client.mjs - the one client of the engine's worker, used by the
// studio (web/app/main.js) and the embedding API (web/lib/wholetone.mjs).
// It owns the worker and protocol version 1 (web/protocol.js): request ids
// and their pending promises, the events the worker sends by itself
// (progress, frames, abstraction progress), cancelling (terminate the worker
// and start a new one) and crashes (a fatal error, a worker error, a failed
// start), after which it either starts a new worker (respawn: true, the
// studio, which then restores its state in onReady) or is finished
// (respawn: false, the embedding API: every call rejects from then on).
//
//   const client = createEngineClient({
//     workerUrl,          // the worker script (the studio: web/worker/worker.js)
//     createWorker(url),  // returns a Worker (default: new Worker(url)); the
//                         // embedding API starts its module worker here
//     configure,          // if set, the first message to each worker:
//                         // `configure` {wasmUrl} (worker.mjs waits for it)
//     respawn: false,     // after a crash: start a new worker (true) or die (false)
//     onReady(info, restart),  // each worker is up: info {version, params, presets}
//                              // (params: the registry, paramSpecs().params);
//                              // restart: null for the first worker, else
//                              // {reason: 'cancel' | 'crash', error}
//     onProgress(p),      // the optimiser's progress (protocol `progress`)
//     onSegmentProgress(e),  // {done} how far a running segmentation is (0..1)
//     onFrame(frame),     // a picture the optimiser pushed (`frame`, id 0)
//     onAbstractProgress(e),  // {request, done, total} while `abstract` runs
//     onAbstractPicture(e),   // {request, stage, of, exact, budget, ms, width,
//                             // height, pixels} a preview of a running `abstract`
//     onError(err),       // the optimiser stopped on an error (id 0, not fatal);
//                         // the engine stays usable
//     onCrash(err),       // the engine died by itself (not after terminate())
//   });
//   client.ready          // a promise of the first worker's info; rejects if it
//                         // cannot start
//   client.call(type, fields, transfer)  // a request; resolves with its reply,
//                         // rejects with an Error carrying the engine's message
//                         // (superseded: true for an abstraction a newer one
//                         // replaced); promise.requestId is the request's id
//   client.cancel()       // terminates the worker now (pending calls reject with
//                         // a CancelledError) and starts a new one
//   client.terminate(message)  // finished for good; pending and later calls reject
//   client.inFlight()     // the types of the requests waiting for a reply
//   client.alive          // false once terminated, or crashed without respawn
//   client.failure        // then the Error every call rejects with (else null)
//
// A worker that fails before it is ready (the engine cannot load) is never
// respawned: that would fail the same way forever; the client is finished.
import '../protocol.js'; // a classic script: defines globalThis.WholetoneProtocol

// The rejection of calls that were in flight when cancel() replaced the worker.
export class CancelledError extends Error {
  constructor(message = 'cancelled') {
    super(message);
    this.name = 'CancelledError';
    this.cancelled = true;
  }
}
export const isCancelled = (err) => Boolean(err && err.cancelled === true);

export function createEngineClient(options = {}) {
  const P = options.protocol || globalThis.WholetoneProtocol;
  if (!P) throw new Error('web/protocol.js is not loaded');
  // No default URL written here: a bundler would copy the file it names.
  const workerUrl = options.workerUrl || null;
  const createWorker =
    options.createWorker ||
    ((url) => {
      if (!url) throw new Error('no workerUrl given');
      return new Worker(url);
    });
  const notify = (name, ...args) => {
    const fn = options[name];
    if (fn) fn(...args);
  };

  let worker = null; // the current worker
  let workerReady = false; // it sent `ready`
  let restart = null; // why the current worker was started (null: no worker was ready before)
  let everReady = false; // some worker sent `ready`
  let pending = new Map(); // id -> {type, resolve, reject}
  let nextId = 1;
  let dead = null; // an Error once finished
  let resolveReady, rejectReady;
  const ready = new Promise((resolve, reject) => {
    resolveReady = resolve;
    rejectReady = reject;
  });
  ready.catch(() => {}); // each call reports the failure too

  function start(why) {
    restart = why;
    workerReady = false;
    let w;
    try {
      w = createWorker(workerUrl);
    } catch (err) {
      // e.g. no Worker here, or a Content-Security-Policy that forbids it
      worker = null;
      dead = new Error(`the engine could not start (${err.message})`);
      rejectReady(dead);
      const failure = dead;
      queueMicrotask(() => notify('onCrash', failure)); // after createEngineClient returns
      return;
    }
    worker = w;
    if (options.configure) {
      try {
        w.postMessage(P.request('configure', 0, options.configure));
      } catch (err) {
        queueMicrotask(() => crash(new Error(`the engine could not start (${err.message})`)));
      }
    }
    // Messages and errors of a worker that was replaced are ignored.
    w.onmessage = (e) => {
      if (w === worker) onMessage(e.data);
    };
    w.onerror = (e) => {
      if (e && e.preventDefault) e.preventDefault();
      if (w !== worker) return;
      if (workerReady || everReady) {
        crash(new Error(`the engine stopped (${(e && e.message) || 'the worker failed'})`));
        return;
      }
      // The script did not start: a wrong workerUrl, a 404, a type that is not
      // JavaScript (a server's HTML fallback page) or a CSP. An error event
      // says none of that, so ask the server what it sends there.
      const said = (e && e.message) || 'the worker failed';
      workerProblem(workerUrl, said).then((why) => {
        if (w === worker) crash(new Error(`the engine's worker could not start: ${why}`));
      });
    };
    w.onmessageerror = () => {
      if (w === worker) crash(new Error('the engine sent a message that cannot be read'));
    };
  }

  // Why a worker script at url did not start, as far as a fetch can tell.
  async function workerProblem(url, said) {
    if (!url || typeof fetch !== 'function') return said;
    const href = String(url);
    try {
      const res = await fetch(href, { cache: 'no-store' });
      if (!res.ok) return `${href}: HTTP ${res.status} (is workerUrl right?)`;
      const type = (res.headers.get('content-type') || '').split(';')[0].trim();
      if (!/javascript|ecmascript/i.test(type))
        return `${href} is served as ${type || 'no type'}, not JavaScript (is workerUrl right?)`;
      return `${href}: ${said} (a script error, or a Content-Security-Policy forbidding it)`;
    } catch (err) {
      return `${href} could not be fetched (${err.message}; the worker said: ${said})`;
    }
  }

  // Ends the current worker and rejects every pending call with err.
  function stopWorker(err) {
    if (worker) worker.terminate();
    worker = null;
    const calls = pending;
    pending = new Map();
    for (const p of calls.values()) p.reject(err);
  }

  function crash(err) {
    if (dead) return;
    const wasReady = workerReady;
    stopWorker(err);
    if (options.respawn && wasReady) {
      notify('onCrash', err);
      start({ reason: 'crash', error: err });
      return;
    }
    dead = err;
    rejectReady(err);
    notify('onCrash', err);
  }

  function onMessage(msg) {
    if (!msg || msg.v !== P.VERSION) {
      return crash(new Error(`the worker speaks protocol ${msg && msg.v}, not ${P.VERSION}`));
    }
    if (msg.type === 'ready') {
      workerReady = true;
      const info = { version: msg.version, params: msg.params.params, presets: msg.params.presets };
      if (everReady) return notify('onReady', info, restart);
      everReady = true; // the first engine up (even if a cancel replaced an earlier worker)
      resolveReady(info);
      return notify('onReady', info, null);
    }
    if (msg.type === 'error' && msg.fatal) {
      // The engine trapped: its wasm instance is unusable.
      return crash(new Error(`the engine crashed (${msg.message})`));
    }
    if (msg.id === 0) {
      if (msg.type === 'progress') return notify('onProgress', msg);
      if (msg.type === 'segmentProgress') return notify('onSegmentProgress', msg);
      if (msg.type === 'frame') return notify('onFrame', msg);
      if (msg.type === 'abstractProgress') return notify('onAbstractProgress', msg);
      if (msg.type === 'abstractPicture') return notify('onAbstractPicture', msg);
      if (msg.type === 'error') {
        // Before `ready`: the engine could not load. After: the optimiser
        // stopped on an error and the engine stays usable.
        if (!workerReady) return crash(new Error(msg.message));
        return notify('onError', new Error(msg.message));
      }
      return;
    }
    const p = pending.get(msg.id);
    if (!p) return;
    pending.delete(msg.id);
    if (msg.type === 'error')
      p.reject(Object.assign(new Error(msg.message), msg.superseded ? { superseded: true } : {}));
    else p.resolve(msg);
  }

  // Requests go to the worker at once: it keeps them until its engine is up.
  function call(type, fields, transfer) {
    if (dead) return Promise.reject(dead);
    let request;
    try {
      request = P.request(type, nextId++, fields);
    } catch (err) {
      return Promise.reject(err);
    }
    const promise = new Promise((resolve, reject) => {
      pending.set(request.id, { type, resolve, reject });
      try {
        worker.postMessage(request, transfer || []);
      } catch (err) {
        // e.g. a value that cannot be cloned, or a buffer transferred twice
        pending.delete(request.id);
        reject(err);
      }
    });
    // The request's id, which the events it causes name (`request`, e.g. an
    // abstraction's pictures and progress).
    promise.requestId = request.id;
    return promise;
  }

  function cancel() {
    if (dead) return;
    stopWorker(new CancelledError());
    start({ reason: 'cancel', error: null });
  }

  function terminate(message = 'the engine was terminated') {
    if (dead) return;
    dead = new Error(message);
    stopWorker(dead);
    rejectReady(dead);
  }

  start(null);
  return {
    ready,
    call,
    cancel,
    terminate,
    inFlight: () => [...pending.values()].map((p) => p.type),
    get alive() {
      return !dead;
    },
    get failure() {
      return dead;
    },
  };
}
