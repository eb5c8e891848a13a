// worker.js - the Web Worker shell: loads the wasm module and wires messages
// to worker-core.js (createWorkerCore; region-growth lanes: createLanePool).
// No logic lives here.
/* global createWholetone, createWorkerCore, createLanePool, WholetoneProtocol */
const base = self.location.href.replace(/worker\/worker\.js.*$/, '');
importScripts(base + 'protocol.js', base + 'worker/worker-core.js', base + 'engine/wholetone.js');

const queue = [];
let core = null;
self.onmessage = (e) => (core ? core.handle(e.data) : queue.push(e.data));

// One lane worker per core, up to 8; one lane (this worker) where workers
// cannot start workers.
const laneCount =
  typeof Worker === 'undefined' ? 1 : Math.max(1, Math.min(8, self.navigator.hardwareConcurrency || 1));
const lanes = createLanePool(() => new Worker(base + 'worker/lane-worker.js'), laneCount);

createWholetone({ locateFile: (p) => base + 'engine/' + p }).then(
  (Module) => {
    const post = (msg, transfer) => self.postMessage(msg, transfer || []);
    core = createWorkerCore(Module, post, WholetoneProtocol, { lanes });
    core.ready();
    while (queue.length) core.handle(queue.shift());
  },
  (err) => {
    const message = 'the engine failed to load: ' + (err && err.message ? err.message : String(err));
    self.postMessage({ v: WholetoneProtocol.VERSION, id: 0, type: 'error', message });
  },
);
