// lane-worker.js - a region-growth lane worker (started by worker.js): loads
// the wasm module and wires messages to createLaneCore in worker-core.js.
/* global createWholetone, createLaneCore */
const base = self.location.href.replace(/worker\/lane-worker\.js.*$/, '');
importScripts(base + 'worker/worker-core.js', base + 'engine/wholetone.js');

const queue = [];
let core = null;
self.onmessage = (e) => (core ? core.handle(e.data) : queue.push(e.data));

createWholetone({ locateFile: (p) => base + 'engine/' + p }).then(
  (Module) => {
    core = createLaneCore(Module, (msg, transfer) => self.postMessage(msg, transfer || []));
    while (queue.length) core.handle(queue.shift());
  },
  (err) => {
    // fatal: the lane worker is of no use; worker.js drops it and its worker
    // grows the abstraction itself.
    const message =
      'the engine failed to load in a lane worker: ' + (err && err.message ? err.message : String(err));
    for (const m of queue) self.postMessage({ id: m.id, type: 'error', message, fatal: true });
    queue.length = 0;
    self.onmessage = (e) => self.postMessage({ id: e.data.id, type: 'error', message, fatal: true });
  },
);
