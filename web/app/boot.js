// boot.js - a classic script in the page's <head>: starts the engine's
// worker (and so its wasm) while the page's modules are still loading, so
// the first picture comes sooner (issue 20). main.js adopts that worker for
// its engine client (wholetoneBoot.take); whatever the worker said before
// main.js listened is kept and handed over, in order, when the client sets
// its handlers. A page without it, or a failed start, simply starts a
// worker in main.js as before.
(function () {
  'use strict';
  let worker = null;
  const kept = { message: [], error: [], messageerror: [] };
  const url = new URL('../worker/worker.js', document.currentScript.src).href;
  try {
    worker = new Worker(url);
    worker.onmessage = (e) => kept.message.push(e);
    worker.onerror = (e) => {
      if (e && e.preventDefault) e.preventDefault();
      kept.error.push(e);
    };
    worker.onmessageerror = (e) => kept.messageerror.push(e);
  } catch {
    worker = null;
  }
  // A Worker-like object over the early worker: setting a handler first
  // replays what was kept for it, then passes later events straight on.
  function adopt(w) {
    const proxy = {
      postMessage: (msg, transfer) => w.postMessage(msg, transfer),
      terminate: () => w.terminate(),
    };
    for (const kind of ['message', 'error', 'messageerror']) {
      Object.defineProperty(proxy, `on${kind}`, {
        set(fn) {
          w[`on${kind}`] = null;
          if (fn) for (const e of kept[kind].splice(0)) fn(e);
          w[`on${kind}`] = fn;
        },
        get: () => w[`on${kind}`],
      });
    }
    return proxy;
  }
  window.wholetoneBoot = {
    // The early worker, once, if it runs `workerUrl`; else null.
    take(workerUrl) {
      if (!worker || String(workerUrl) !== url) return null;
      const w = worker;
      worker = null;
      return adopt(w);
    },
  };
})();
