// worker.js - the Web Worker shell: loads the wasm module and wires messages
// to worker-core.js. No logic lives here.
/* global createWholetone, createWorkerCore, WholetoneProtocol */
const base = self.location.href.replace(/worker\/worker\.js.*$/, '');
importScripts(base + 'protocol.js', base + 'worker/worker-core.js', base + 'engine/wholetone.js');

const queue = [];
let core = null;
self.onmessage = (e) => (core ? core.handle(e.data) : queue.push(e.data));

// Region-growth lanes in parallel: one lane worker (lane-worker.js) per core,
// up to 8, started on first use; they end with this worker (Cancel replaces it).
// Where workers cannot start workers, there is one lane (this worker).
const laneWorkers = [];
let laneSeq = 0;
const laneFailure = (message) => Object.assign(new Error(message), { laneWorkerFailed: true });
const lanes = {
  count:
    typeof Worker === 'undefined'
      ? 1
      : Math.max(1, Math.min(8, (self.navigator && self.navigator.hardwareConcurrency) || 1)),
  run(request, onProgress) {
    const id = ++laneSeq;
    let w;
    try {
      w =
        laneWorkers[request.lane] || (laneWorkers[request.lane] = new Worker(base + 'worker/lane-worker.js'));
    } catch (e) {
      return Promise.reject(laneFailure('a region-growth lane worker could not start: ' + e.message));
    }
    const drop = () => {
      // a broken lane worker is replaced next time
      w.terminate();
      if (laneWorkers[request.lane] === w) laneWorkers[request.lane] = undefined;
    };
    return new Promise((resolve, reject) => {
      const onMessage = (e) => {
        const m = e.data;
        if (!m || m.id !== id) return;
        if (m.type === 'progress') {
          onProgress(m.done, m.total);
          return;
        }
        w.removeEventListener('message', onMessage);
        w.removeEventListener('error', onError);
        if (m.type === 'lane') return resolve(m.result);
        if (m.fatal) {
          drop();
          return reject(laneFailure(m.message));
        }
        reject(new Error(m.message));
      };
      const onError = (e) => {
        w.removeEventListener('message', onMessage);
        w.removeEventListener('error', onError);
        drop();
        reject(laneFailure('a region-growth lane worker failed: ' + (e.message || 'unknown error')));
      };
      w.addEventListener('message', onMessage);
      w.addEventListener('error', onError);
      w.postMessage(Object.assign({ id }, request), [request.pixels]);
    });
  },
};

createWholetone({ locateFile: (p) => base + 'engine/' + p }).then(
  (Module) => {
    core = createWorkerCore(
      Module,
      (msg, transfer) => self.postMessage(msg, transfer || []),
      WholetoneProtocol,
      { lanes },
    );
    core.ready();
    while (queue.length) core.handle(queue.shift());
  },
  (err) => {
    self.postMessage({
      v: WholetoneProtocol.VERSION,
      id: 0,
      type: 'error',
      message: 'the engine failed to load: ' + (err && err.message ? err.message : String(err)),
    });
  },
);
