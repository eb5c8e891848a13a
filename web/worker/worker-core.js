// worker-core.js - the worker's logic, separate from its message wiring so
// node tests drive it with the real wasm module (tests/node/worker-core.test.mjs).
//
// createWorkerCore(Module, post, Protocol, env) -> {handle(msg), ready()}
//   post(msg, transfer)  sends a message to the page
//   env.now()            milliseconds (performance.now in the worker)
//   env.schedule(fn)     runs fn after pending messages (setTimeout 0 in the worker)
//   env.lanes            optional: {count, run(request, onProgress) -> Promise<lane
//                        result>}, the region-growth lanes of an abstraction grown
//                        in parallel (worker.js: createLanePool below, one lane
//                        worker per core, each running createLaneCore);
//                        request = {pixels: ArrayBuffer, width, height, style,
//                        values, lane, lanes}
//
// createLanePool(startWorker, count) -> env.lanes: lane workers started on
// first use by startWorker() (a Worker running lane-worker.js), one per lane,
// reused, and replaced after a failure; they end with the worker that owns
// them (cancelling replaces it).
//
// createLaneCore(Module, post) -> {handle(msg)}: a lane worker's logic. Request
// {id, pixels, width, height, style, values, lane, lanes}; replies {id, type:
// 'progress', done, total}, then {id, type: 'lane', result} or {id, type:
// 'error', message, fatal} (fatal: the engine trapped). A rejection from
// env.lanes.run with `laneWorkerFailed` set (a lane worker that cannot start
// or crashed) makes the worker grow that abstraction itself, in one lane.
//
// The optimiser runs in slices of about env.sliceMs (10 ms): each slice is
// session.step(budget) with a budget in region visits, adapted from the
// measured speed, and the worker yields between slices, so setParams, fix
// and pause apply mid-run. A frame is sent at most every env.frameMs (90 ms)
// and when the run ends. Every failure becomes an `error` reply carrying the
// engine's message, and the session is unchanged by a failed request.
(function (root) {
  function createWorkerCore(Module, post, Protocol, env) {
    const now = env && env.now ? env.now : () => Date.now();
    const schedule = env && env.schedule ? env.schedule : (fn) => setTimeout(fn, 0);
    const sliceMs = (env && env.sliceMs) || 10;
    const frameMs = (env && env.frameMs) || 90;
    const session = new Module.Session();
    // How each parameter takes effect (the registry's `apply`): after a
    // setParams with a live, restart or picture one, the optimiser runs again
    // (a reheat, a fresh run, or just the new picture in the next frame).
    const applyOf = new Map(Module.paramSpecs().params.map((p) => [p.name, p.apply]));
    // The print width is a download option, except that it sets the bridges'
    // width in pixels while "Bridge width (mm)" is on (connect.h): then it
    // redraws the picture too.
    const redraws = (name) =>
      ['live', 'restart', 'picture'].includes(applyOf.get(name)) ||
      (name === 'physical-width' && session.getParam('connect') !== 0 && session.getParam('bridge-mm') > 0);
    const rerunsOptimiser = (values) => Object.keys(values).some(redraws);
    let running = false;
    let loopQueued = false;
    let budget = 200; // region visits per slice, adapted
    let lastFrame = -Infinity;
    let frameCost = 0; // ms the last result frame took to render and send
    let view = 'result';
    let photoGen = 0; // counts photos, so a lane result never meets another photo
    let lanesBroken = false; // a lane worker could not run: one lane from then on

    // session.segment() in this worker, posting `segmentProgress` (how far
    // the segmenter is) at most every 100 ms from inside the call.
    function segmentHere() {
      let last = now();
      return session.segmentWithProgress((done) => {
        const t = now();
        if (t - last < 100) return;
        last = t;
        send('segmentProgress', 0, { done });
      });
    }
    function send(type, id, fields, transfer) {
      post(Object.assign({ v: Protocol.VERSION, id, type }, fields || {}), transfer || []);
    }
    // The views the optimiser redraws as it runs: the result, and the
    // islands view (connect: the islands before bridging, the bridges).
    const liveView = (v) => v === 'result' || v === 'islands';
    // What "connect" did to the picture just rendered (report.h's "connect"
    // object), or null when connect is none.
    const connectOf = (v) => (liveView(v) ? JSON.parse(session.connectJson()) : null);
    function sendFrame(id, which) {
      const v = which || view;
      const pixels = session.render(v); // a copy, never a view of wasm memory
      send(
        'frame',
        id,
        {
          width: session.workingWidth(),
          height: session.workingHeight(),
          view: v,
          pixels: pixels.buffer,
          connect: connectOf(v),
        },
        [pixels.buffer],
      );
    }
    function sendProgress(p) {
      send('progress', 0, Object.assign({ running }, p));
    }
    function fixList() {
      return session.fixes();
    }
    // The picture with fixed regions in their new colour at once (a fix sets
    // them in the best assignment), before the optimiser carries on.
    function sendFixedFrame() {
      if (!liveView(view)) return;
      const pixels = session.render(view);
      send(
        'frame',
        0,
        {
          width: session.workingWidth(),
          height: session.workingHeight(),
          view,
          fixed: true,
          pixels: pixels.buffer,
          connect: connectOf(view),
        },
        [pixels.buffer],
      );
      lastFrame = now();
    }

    function loop() {
      loopQueued = false;
      if (!running) return;
      const t0 = now();
      let p;
      try {
        p = session.step(budget);
      } catch (e) {
        running = false;
        const fatal = typeof WebAssembly !== 'undefined' && e instanceof WebAssembly.RuntimeError;
        send('error', 0, { message: e instanceof Error ? e.message : String(e), fatal });
        return;
      }
      const dt = Math.max(0.05, now() - t0);
      // Aim at sliceMs per slice; change the budget by at most 2x per slice.
      budget = Math.max(1, Math.min(budget * 2, Math.max(budget / 2, Math.round((budget * sliceMs) / dt))));
      if (p.done) running = false;
      const t = now();
      // Frames at most every frameMs, and rarer for big photos: rendering
      // (e.g. 40 MP, a few hundred ms) takes at most a fifth of the time, so
      // the optimiser keeps going and messages are answered promptly.
      if (p.done || t - lastFrame >= Math.max(frameMs, 4 * frameCost)) {
        lastFrame = t;
        sendProgress(p);
        if (liveView(view)) {
          sendFrame(0);
          frameCost = now() - t;
        }
      }
      if (running) queueLoop();
    }
    function queueLoop() {
      if (!loopQueued) {
        loopQueued = true;
        schedule(loop);
      }
    }
    function start(fresh) {
      if (!session.isSegmented()) throw new Error('segment the photo first');
      // A new segmentation starts from a small slice again: the budget
      // learnt on the previous graph may be far too large for this one.
      if (fresh) budget = 200;
      running = true;
      lastFrame = -Infinity;
      queueLoop();
    }

    const handlers = {
      load(msg) {
        // Decoded as the registry's max-pixels and orientation say; the
        // EXIF orientation and any warning (malformed EXIF, ignored) go back.
        const r = session.loadImage(new Uint8Array(msg.bytes));
        ++photoGen;
        running = false;
        sendFrameOriginal(msg.id, 'loaded', {
          orientation: r.orientation,
          oriented: r.oriented,
          warning: r.warning,
        });
      },
      setImage(msg) {
        session.setImage(new Uint8Array(msg.pixels), msg.width, msg.height);
        ++photoGen;
        running = false;
        sendFrameOriginal(msg.id, 'loaded', { orientation: 0, oriented: false, warning: null });
      },
      setParams(msg) {
        const values = msg.values || {};
        session.setParams(values); // validated together, all or nothing
        send('ok', msg.id);
        // Segment and load parameters wait for the next segment or photo.
        if (session.isSegmented() && rerunsOptimiser(values)) start();
      },
      // segment/cost.h: how long `segment` would take with the current
      // parameters (the page asks before a long one).
      estimateSegment(msg) {
        if (
          msg.values !== undefined &&
          (typeof msg.values !== 'object' || msg.values === null || Array.isArray(msg.values))
        )
          throw new Error('estimateSegment: values must be an object of {name: value}');
        send('estimate', msg.id, session.estimateSegmentation(msg.values === undefined ? null : msg.values));
      },
      preset(msg) {
        session.applyPreset(String(msg.name));
        send('ok', msg.id);
        if (session.isSegmented()) start();
      },
      // With --method regiongrowth and lane workers, the region growth runs
      // in the lanes (as an abstraction's does; Session.segmentFromLanes gives
      // segment()'s segmentation) and the reply comes when they are done; a
      // newer segment request or photo meanwhile wins (this one is answered
      // with an error marked superseded). Lane workers that cannot run: here.
      segment(msg) {
        running = false;
        const gen = ++segmentGen;
        const lanes = session.canSegmentFromLanes() ? laneCount({}) : 1;
        // fixes: the fix points kept (one per region of the new segmentation).
        const finish = (r, n) => {
          send('segmented', msg.id, Object.assign(r, sizes(), { lanes: n, fixes: fixList() }));
          if (!liveView(view)) sendFrame(0);
          start(true);
        };
        if (lanes <= 1) {
          try {
            finish(segmentHere(), 1);
          } finally {
            settleSegment(gen);
          }
          return;
        }
        segmentPending = gen; // requests that need the segmentation wait for it
        const t0 = now();
        const values = {};
        for (const name of regionGrowthSegmentParams) values[name] = session.getParam(name);
        const photo = session.render('original');
        const pgen = photoGen;
        const stale = () => gen !== segmentGen || pgen !== photoGen;
        Promise.all(
          Array.from({ length: lanes }, (_, lane) =>
            env.lanes.run(
              {
                pixels: photo.buffer.slice(0),
                width: session.workingWidth(),
                height: session.workingHeight(),
                style: 'modal',
                values,
                lane,
                lanes,
              },
              () => {},
            ),
          ),
        )
          .then((results) => {
            if (stale())
              throw Object.assign(new Error('superseded by a newer segment request or photo'), {
                superseded: true,
              });
            // ms: the whole segmentation, lanes included (the engine's is the merge and graph).
            finish(Object.assign(session.segmentFromLanes(results), { ms: now() - t0 }), lanes);
            settleSegment(gen);
          })
          .catch((e) => {
            try {
              if (e && e.laneWorkerFailed && !stale()) {
                lanesBroken = true;
                finish(segmentHere(), 1);
                settleSegment(gen);
                return;
              }
            } catch (e2) {
              e = e2;
            }
            const fatal = typeof WebAssembly !== 'undefined' && e instanceof WebAssembly.RuntimeError;
            send(
              'error',
              msg.id,
              Object.assign(
                { message: e instanceof Error ? e.message : String(e), fatal },
                e && e.superseded ? { superseded: true } : {},
              ),
            );
            settleSegment(gen);
          });
      },
      anneal(msg) {
        start();
        send('ok', msg.id);
      },
      pause(msg) {
        running = false;
        sendProgress(session.progress());
        send('ok', msg.id);
      },
      // Diagnostics: a deliberate wasm trap, to exercise the page's recovery.
      selfTest(msg) {
        if (msg.kind === 'trap') Module.selfTestTrap();
        send('ok', msg.id);
      },
      restart(msg) {
        const seed = Number(msg.seed);
        session.restart(seed);
        send('ok', msg.id);
        start();
      },
      fix(msg) {
        const x = Math.floor(Number(msg.x)),
          y = Math.floor(Number(msg.y));
        let value = msg.value;
        if (value === 'cycle') {
          const current = session.fixedValue(session.regionAt(x, y));
          value = current === -1 ? 'black' : current === 1 ? 'white' : 'free';
        }
        if (!(value in Protocol.fixValues))
          throw new Error(`fix value must be black, white, free or cycle, not '${value}'`);
        const region = session.fixAt(x, y, Protocol.fixValues[value]);
        sendFixedFrame();
        send('fixed', msg.id, { region, value, fixes: fixList(), featureFixes: session.featureFixes() });
        start();
      },
      // Every region of a feature (issue 17): kept by id through re-segmentations.
      fixFeature(msg) {
        const value = msg.value;
        if (!(value in Protocol.fixValues))
          throw new Error(`fix value must be black, white or free, not '${value}'`);
        session.fixFeature(Number(msg.feature), Protocol.fixValues[value]);
        if (session.isSegmented()) sendFixedFrame();
        send('fixed', msg.id, {
          region: -1,
          feature: Number(msg.feature),
          value,
          fixes: fixList(),
          featureFixes: session.featureFixes(),
        });
        if (session.isSegmented()) start();
      },
      // A whole fix list (threshold/fixes.h: {x, y | region | feature, value}
      // entries) replacing every fix: a fresh run with them pinned.
      setFixes(msg) {
        if (!Array.isArray(msg.fixes)) throw new Error('setFixes needs a list of fixes');
        session.setFixes(msg.fixes);
        send('fixed', msg.id, {
          region: -1,
          value: 'list',
          fixes: fixList(),
          featureFixes: session.featureFixes(),
        });
        start();
      },
      clearFixes(msg) {
        session.clearFixes();
        send('fixed', msg.id, { region: -1, value: 'free', fixes: [], featureFixes: [] });
        if (session.isSegmented()) start();
      },
      view(msg) {
        if (!Protocol.views.includes(msg.view)) throw new Error(`unknown view '${msg.view}'`);
        view = msg.view;
        sendFrame(msg.id);
      },
      // Region-growth abstraction of the current photo (GI 2020), progressive
      // (issue 16; abstract/abstraction.h): "preview-stages" previews (growth
      // budgets from abstractStageBudget), each an `abstractPicture` event (id
      // 0, request = this id), then the exact run, the `abstracted` reply.
      // Each stage grows in the lane workers when there are any (this worker
      // stays free), else here in one wasm call per stage, with a yield between
      // stages. A newer `abstract` request supersedes this one at once: its
      // lane workers are stopped, it is answered with an error marked
      // `superseded`, and the new one starts from its first stage. While a
      // stage grows, `abstractProgress` events report its regions grown, at
      // most every 100 ms and once at the end. The optimiser's state is untouched.
      abstract(msg) {
        if (!Protocol.abstractStyles.includes(msg.style))
          throw new Error(`style must be one of ${Protocol.abstractStyles.join('|')}, not '${msg.style}'`);
        if (
          msg.values !== undefined &&
          (typeof msg.values !== 'object' || msg.values === null || Array.isArray(msg.values))
        )
          throw new Error('abstract: values must be an object of {name: value}');
        if (msg.reference != null && !(msg.reference instanceof ArrayBuffer))
          throw new Error("abstract: reference must be the image file's bytes (ArrayBuffer)");
        // Previews only when the values ask for them (the page, the element and
        // the API send their interactive default, 3).
        const values = Object.assign({}, msg.values || {});
        const reference = msg.reference != null ? new Uint8Array(msg.reference) : null;
        // Fail fast, before superseding anything: every value and the stage
        // count are checked by asking for the first budget; the reference is
        // only read at the end of a stage, so it is checked here.
        const previews =
          values['preview-stages'] === undefined ? 0 : Math.round(Number(values['preview-stages']));
        if (msg.style === 'palette') {
          if (!reference) throw new Error('the palette style needs a reference image');
          try {
            Module.decodeImage(reference);
          } catch (e) {
            throw new Error(`reference image: ${e.message}`);
          }
        }
        if (abstractRun) supersede(abstractRun);
        const run = (abstractRun = { id: msg.id, cancelled: false, gen: photoGen });
        const stages = previews + 1;
        const records = [];
        let lastSent = -Infinity;
        const progress = (done, total) => {
          if (run.cancelled) return;
          const t = now();
          if (done < total && t - lastSent < 100) return;
          lastSent = t;
          send('abstractProgress', 0, { request: msg.id, done, total });
        };
        const fail = (e) => {
          if (run.cancelled) return;
          if (abstractRun === run) abstractRun = null;
          const fatal = typeof WebAssembly !== 'undefined' && e instanceof WebAssembly.RuntimeError;
          send('error', msg.id, { message: e instanceof Error ? e.message : String(e), fatal });
        };
        // The stage after k, after a yield (messages between two stages are
        // answered, and a newer request supersedes this one).
        const next = (k) =>
          schedule(() => {
            try {
              stage(k + 1);
            } catch (e) {
              fail(e);
            }
          });
        // A preview's record joins the report's stages; its picture goes out
        // as an abstractPicture event (pixels transferred).
        const showPreview = (rec, pic) => {
          records.push(rec);
          send(
            'abstractPicture',
            0,
            Object.assign(
              { request: msg.id, width: pic.width, height: pic.height, pixels: pic.pixels.buffer },
              rec,
            ),
            [pic.pixels.buffer],
          );
        };
        // Stage k; the first runs within this request (an error is its reply).
        const stage = (k) => {
          if (run.cancelled) return;
          const exact = k === previews;
          const t0 = now();
          // The first preview grows here and at once (AbstractSession::preview:
          // only the picture), while the lane workers start, so it never waits
          // for them; so do all previews without lanes.
          if (!exact && (k === 0 || laneCount(values) <= 1)) {
            if (k === 0 && env && env.lanes && env.lanes.warm && laneCount(values) > 1) env.lanes.warm();
            const p = session.abstractPreview(msg.style, values, reference, k);
            const rec = {
              stage: p.stage,
              of: p.of,
              exact: false,
              budget: p.budget,
              workWidth: p.width,
              workHeight: p.height,
              seeds: p.seeds,
              pixelsVisited: p.pixelsVisited,
              ms: now() - t0,
              lanes: 1,
            };
            showPreview(rec, p);
            next(k);
            return;
          }
          let budget = Number(values['growth-budget'] || 0);
          if (!exact) budget = session.abstractStageBudget(values, k);
          // A stage is an abstraction with its budget and no previews of its own.
          const stageValues = Object.assign({}, values, { 'preview-stages': 0 });
          if (!exact) stageValues['growth-budget'] = budget;
          const done = (r, lanes) => {
            if (run.cancelled) return;
            const rec = {
              stage: k + 1,
              of: stages,
              exact,
              budget,
              workWidth: r.width,
              workHeight: r.height,
              seeds: r.report.seeds.count,
              pixelsVisited: r.report.pixelsVisited,
              ms: now() - t0,
              lanes,
            };
            if (!exact) {
              showPreview(rec, r);
              next(k);
              return;
            }
            records.push(rec);
            abstractRun = null;
            r.report.lanes = lanes;
            r.report.stages = records;
            send(
              'abstracted',
              msg.id,
              {
                width: r.width,
                height: r.height,
                pixels: r.pixels.buffer,
                png: r.png.buffer,
                svg: r.svg,
                report: r.report,
                warning: r.warning,
              },
              [r.pixels.buffer, r.png.buffer],
            );
          };
          growStage(run, msg.style, stageValues, reference, progress, done, fail);
        };
        try {
          stage(0);
        } catch (e) {
          if (abstractRun === run) abstractRun = null;
          throw e;
        }
      },
      export(msg) {
        if (msg.format === 'png') {
          const bytes = session.exportPng();
          send('exported', msg.id, { format: 'png', mime: 'image/png', bytes: bytes.buffer }, [bytes.buffer]);
        } else if (msg.format === 'svg') {
          const text = session.exportSvg();
          send('exported', msg.id, { format: 'svg', mime: 'image/svg+xml', text });
        } else {
          throw new Error(`unknown export format '${msg.format}' (png or svg)`);
        }
      },
      // The last abstraction at the photo's full size (its result came at the
      // working size); a new photo or a new worker has none.
      exportAbstraction(msg) {
        if (msg.format === 'png') {
          const bytes = session.exportAbstraction('png');
          send('exported', msg.id, { format: 'png', mime: 'image/png', bytes: bytes.buffer }, [bytes.buffer]);
        } else if (msg.format === 'svg') {
          const text = session.exportAbstraction('svg');
          send('exported', msg.id, { format: 'svg', mime: 'image/svg+xml', text });
        } else {
          throw new Error(`unknown export format '${msg.format}' (png or svg)`);
        }
      },
      // ---- high-level features and undo (protocol.js) ----
      setFeatures(msg) {
        session.setFeatures(int32From(msg.values, 'values'), msg.width, msg.height);
        send('ok', msg.id, { ids: session.featureIds(), featureFixes: session.featureFixes() });
      },
      loadFeatures(msg) {
        if (!(msg.bytes instanceof ArrayBuffer)) throw new Error('loadFeatures needs bytes (an ArrayBuffer)');
        const f = session.loadFeatures(new Uint8Array(msg.bytes));
        send(
          'features',
          msg.id,
          {
            width: f.width,
            height: f.height,
            values: f.values.buffer,
            warning: f.warning,
            ids: session.featureIds(),
            featureFixes: session.featureFixes(),
          },
          [f.values.buffer],
        );
      },
      clearFeatures(msg) {
        session.clearFeatures();
        send('ok', msg.id);
      },
      snapshot(msg) {
        const assignment = session.isSegmented() ? session.bestAssignment().buffer : null;
        send(
          'snapshot',
          msg.id,
          { assignment, regions: session.numRegions() },
          assignment ? [assignment] : [],
        );
      },
      restore(msg) {
        if (msg.fixes !== undefined && !Array.isArray(msg.fixes))
          throw new Error('restore: fixes must be a list');
        if (msg.assignment != null && !(msg.assignment instanceof ArrayBuffer))
          throw new Error('restore: assignment must be an ArrayBuffer or null');
        const fixes = msg.fixes || [];
        for (const f of fixes)
          if (!f || !(f.value in Protocol.fixValues) || f.value === 'free')
            throw new Error('restore: each fix needs x, y and value black or white');
        if (msg.featureFixes !== undefined && !Array.isArray(msg.featureFixes))
          throw new Error('restore: featureFixes must be a list');
        const featureFixes = msg.featureFixes || [];
        for (const f of featureFixes)
          if (!f || !Number.isInteger(f.feature) || !(f.value in Protocol.fixValues) || f.value === 'free')
            throw new Error('restore: each feature fix needs a feature id and value black or white');
        running = false;
        session.setParams(msg.values || {});
        if (msg.features === null) session.clearFeatures();
        else if (msg.features !== undefined)
          session.setFeatures(
            int32From(msg.features.values, 'features.values'),
            msg.features.width,
            msg.features.height,
          );
        if (msg.resegment || !session.isSegmented()) segmentHere();
        session.clearFixes();
        for (const f of featureFixes) session.fixFeature(f.feature, Protocol.fixValues[f.value]);
        for (const f of fixes)
          session.fixAt(Math.floor(Number(f.x)), Math.floor(Number(f.y)), Protocol.fixValues[f.value]);
        let exact = false;
        if (msg.assignment && msg.assignment.byteLength === session.numRegions()) {
          session.restoreBest(new Uint8Array(msg.assignment));
          exact = true;
        }
        if (exact) {
          // the picture first, so it is drawn when the reply arrives
          sendProgress(session.progress());
          sendFrame(0);
        }
        send('restored', msg.id, { regions: session.numRegions(), exact });
        if (!exact) start();
      },
    };
    // Counts segment requests (a regiongrowth segmentation in lanes answers
    // only if no newer one came), and the registry's regiongrowth segmenter
    // parameters the lanes need.
    let segmentGen = 0;
    let segmentPending = 0; // the gen of a segmentation growing in lanes, else 0
    const deferred = []; // requests that arrived meanwhile (see handle)
    // A segmentation ended: the requests that waited for it run now, in order.
    function settleSegment(gen) {
      if (gen !== segmentGen) return; // a newer segment request settles instead
      segmentPending = 0;
      while (deferred.length && !segmentPending) api.handle(deferred.shift());
    }
    const regionGrowthSegmentParams = Module.paramSpecs()
      .params.filter((p) => (p.methods || []).includes('regiongrowth') && p.name !== 'growth-threads')
      .map((p) => p.name);
    // The abstraction running (abstract requests): {id, cancelled, gen}.
    let abstractRun = null;
    function supersede(run) {
      run.cancelled = true;
      abstractRun = null;
      // Lane workers busy with it cannot be interrupted: they are stopped
      // (and started again on the next use).
      if (env && env.lanes && env.lanes.cancel) env.lanes.cancel();
      send('error', run.id, { message: 'superseded by a newer abstract request', superseded: true });
    }
    // One stage's growth: in the lane workers (the same result as one lane,
    // abstract/lanes.h) or here; done(result, lanes) or fail(error).
    function growStage(run, style, values, reference, progress, done, fail) {
      const lanes = laneCount(values);
      if (lanes <= 1) {
        // One wasm call (stages after the first come after a yield, see stage()).
        done(session.abstractWithProgress(style, values, reference, progress), 1);
        return;
      }
      const photo = session.render('original');
      const doneL = new Array(lanes).fill(0),
        total = new Array(lanes).fill(0);
      Promise.all(
        Array.from({ length: lanes }, (_, lane) =>
          env.lanes.run(
            {
              pixels: photo.buffer.slice(0),
              width: session.workingWidth(),
              height: session.workingHeight(),
              style,
              values,
              lane,
              lanes,
            },
            (d, t) => {
              doneL[lane] = d;
              total[lane] = t;
              const sum = (a) => a.reduce((x, y) => x + y, 0);
              if (total.every((t) => t > 0)) progress(sum(doneL), sum(total));
            },
          ),
        ),
      )
        .then((results) => {
          if (run.cancelled) return;
          if (run.gen !== photoGen) throw new Error('the photo changed while its abstraction was running');
          done(session.abstractFromLanes(style, values, reference, results), lanes);
        })
        .catch((e) => {
          if (run.cancelled) return;
          try {
            // Lane workers that cannot start or that crashed: the same stage in
            // this worker, and one lane from now on (the picture on screen stays).
            if (e && e.laneWorkerFailed && run.gen === photoGen) {
              lanesBroken = true;
              done(session.abstractWithProgress(style, values, reference, progress), 1);
              return;
            }
          } catch (e2) {
            e = e2;
          }
          fail(e);
        });
    }
    // Lanes for an abstraction: one per lane worker, none when growth-threads
    // is given, and fewer for big photos (each lane holds its own copy: about
    // 60 bytes per pixel, at most 8 M pixel-lanes in all).
    function laneCount(values) {
      if (!env || !env.lanes || env.lanes.count <= 1 || lanesBroken) return 1;
      if (values['growth-threads'] !== undefined) return 1;
      const pixels = session.workingWidth() * session.workingHeight();
      return Math.max(1, Math.min(env.lanes.count, Math.floor(8e6 / Math.max(1, pixels))));
    }
    function int32From(buf, what) {
      if (!(buf instanceof ArrayBuffer) || buf.byteLength % 4)
        throw new Error(`${what} must be an ArrayBuffer of 32-bit ids`);
      return new Int32Array(buf);
    }
    // The photo's size (every coordinate in the protocol is the photo's) and
    // the working copy's, whose pixels these are.
    function sizes() {
      return {
        width: session.width(),
        height: session.height(),
        workingWidth: session.workingWidth(),
        workingHeight: session.workingHeight(),
      };
    }
    function sendFrameOriginal(id, type, fields) {
      const pixels = session.render('original');
      send(type, id, Object.assign(sizes(), { pixels: pixels.buffer }, fields), [pixels.buffer]);
    }

    const api = {
      handle(msg) {
        // While a regiongrowth segmentation grows in lanes, the requests that
        // work on the segmentation wait (a new photo or segment go ahead and win).
        if (segmentPending && msg && !['segment', 'load', 'setImage', 'selfTest'].includes(msg.type)) {
          deferred.push(msg);
          return;
        }
        try {
          if (!msg || msg.v !== Protocol.VERSION)
            throw new Error(`unsupported protocol version ${msg && msg.v}`);
          const h = handlers[msg.type];
          if (!h) throw new Error(`unknown request type '${msg.type}'`);
          h(msg);
        } catch (e) {
          // A trap (RuntimeError) leaves the wasm instance unusable: the page
          // must replace the worker, so the error is marked fatal.
          const fatal = typeof WebAssembly !== 'undefined' && e instanceof WebAssembly.RuntimeError;
          if (fatal) running = false;
          send('error', msg && msg.id, { message: e instanceof Error ? e.message : String(e), fatal });
        }
      },
      // The registry as the page sees it: this worker's session starts from
      // the interactive defaults (params.h interactiveDefaults, e.g. a working
      // copy of about a megapixel), so they are the defaults the page shows.
      ready() {
        const specs = Module.paramSpecs();
        for (const p of specs.params)
          if (p.interactiveDefault !== undefined) p.default = p.interactiveDefault;
        send('ready', 0, { version: Module.version(), params: specs });
      },
      isRunning() {
        return running;
      },
      session,
    };
    return api;
  }

  function createLaneCore(Module, post) {
    return {
      handle(msg) {
        try {
          const result = Module.abstractLane(
            { pixels: new Uint8Array(msg.pixels), width: msg.width, height: msg.height },
            msg.style,
            msg.values || {},
            msg.lane,
            msg.lanes,
            (done, total) => post({ id: msg.id, type: 'progress', done, total }),
          );
          const transfer = [result.owner.buffer, result.ownerSize.buffer, result.sizes.buffer];
          if (result.shapes)
            for (const k of ['region', 'area', 'colour', 'contours', 'hole', 'points', 'xy'])
              transfer.push(result.shapes[k].buffer);
          post({ id: msg.id, type: 'lane', result }, transfer);
        } catch (e) {
          // A trap leaves this lane worker's engine unusable: `fatal` asks for a new one.
          const fatal = typeof WebAssembly !== 'undefined' && e instanceof WebAssembly.RuntimeError;
          post({ id: msg.id, type: 'error', message: e instanceof Error ? e.message : String(e), fatal });
        }
      },
    };
  }

  // Region-growth lanes in lane workers (see the top of this file).
  function createLanePool(startWorker, count) {
    const laneWorkers = [];
    let laneSeq = 0;
    const laneFailure = (message) => Object.assign(new Error(message), { laneWorkerFailed: true });
    const pending = new Map(); // lane -> reject of the request it runs
    // A lane worker's uncaught error (a script that failed to load, or was
    // aborted because the lane was stopped while it loaded) is the pool's to
    // handle. Not cancelled, it would be reported in this worker's own scope
    // as if the engine had crashed, and the page would replace this worker
    // and drop the abstraction it runs (seen after a reload in abstraction
    // mode). A request in flight on it rejects (run's onError); an idle lane
    // worker is dropped and started again when next asked for.
    const start = (lane) => {
      const w = startWorker();
      w.addEventListener('error', (e) => {
        if (e && e.preventDefault) e.preventDefault();
        if (laneWorkers[lane] === w && !pending.has(lane)) {
          w.terminate();
          laneWorkers[lane] = undefined;
        }
      });
      return w;
    };
    return {
      count,
      // Starts the lane workers that are not running yet (they load the
      // engine in parallel), so the next run does not wait for them.
      warm() {
        for (let lane = 0; lane < count; ++lane)
          if (!laneWorkers[lane])
            try {
              laneWorkers[lane] = start(lane);
            } catch (e) {
              return; // run() reports it when a lane is asked for
            }
      },
      // Stops every lane worker that is growing (a superseded abstraction);
      // their requests reject with `superseded`, and the next run starts new ones.
      cancel() {
        for (const [lane, reject] of pending) {
          const w = laneWorkers[lane];
          if (w) w.terminate();
          laneWorkers[lane] = undefined;
          reject(Object.assign(new Error('superseded'), { superseded: true }));
        }
        pending.clear();
      },
      run(request, onProgress) {
        const id = ++laneSeq;
        let w;
        try {
          w = laneWorkers[request.lane] || (laneWorkers[request.lane] = start(request.lane));
        } catch (e) {
          return Promise.reject(laneFailure('a region-growth lane worker could not start: ' + e.message));
        }
        const drop = () => {
          // a broken lane worker is replaced next time
          w.terminate();
          if (laneWorkers[request.lane] === w) laneWorkers[request.lane] = undefined;
        };
        return new Promise((resolve0, reject0) => {
          const settle = (f) => (v) => {
            if (pending.get(request.lane) === reject0) pending.delete(request.lane);
            f(v);
          };
          const resolve = settle(resolve0),
            reject = settle(reject0);
          pending.set(request.lane, reject0);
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
  }

  // The worker's message wiring, shared by the classic workers (worker.js,
  // lane-worker.js: the studio) and the module workers (worker.mjs,
  // lane-worker.mjs: the npm package). `engine` is a promise of the wasm
  // Module; messages that come before it are kept and handled in order.
  //   runWorker(scope, engine, Protocol, startLane): startLane() -> a Worker
  //   running a lane worker (one per core, up to 8; one lane, this worker,
  //   where workers cannot start workers).
  //   runLaneWorker(scope, engine)
  function runWorker(scope, engine, Protocol, startLane) {
    const queue = [];
    let core = null;
    scope.onmessage = (e) => (core ? core.handle(e.data) : queue.push(e.data));
    const laneCount =
      typeof Worker === 'undefined'
        ? 1
        : Math.max(1, Math.min(8, (scope.navigator && scope.navigator.hardwareConcurrency) || 1));
    const lanes = createLanePool(startLane, laneCount);
    engine.then(
      (Module) => {
        const post = (msg, transfer) => scope.postMessage(msg, transfer || []);
        core = createWorkerCore(Module, post, Protocol, { lanes });
        core.ready();
        while (queue.length) core.handle(queue.shift());
      },
      (err) => {
        const message = 'the engine failed to load: ' + (err && err.message ? err.message : String(err));
        scope.postMessage({ v: Protocol.VERSION, id: 0, type: 'error', message });
      },
    );
  }
  function runLaneWorker(scope, engine) {
    const queue = [];
    let core = null;
    scope.onmessage = (e) => (core ? core.handle(e.data) : queue.push(e.data));
    engine.then(
      (Module) => {
        core = createLaneCore(Module, (msg, transfer) => scope.postMessage(msg, transfer || []));
        while (queue.length) core.handle(queue.shift());
      },
      (err) => {
        // fatal: the lane worker is of no use; the engine worker drops it and
        // grows the abstraction itself.
        const message =
          'the engine failed to load in a lane worker: ' + (err && err.message ? err.message : String(err));
        for (const m of queue) scope.postMessage({ id: m.id, type: 'error', message, fatal: true });
        queue.length = 0;
        scope.onmessage = (e) => scope.postMessage({ id: e.data.id, type: 'error', message, fatal: true });
      },
    );
  }

  const api = { createWorkerCore, createLaneCore, createLanePool, runWorker, runLaneWorker };
  // module.exports for node's require; globals for importScripts and for ES
  // modules that import this file for its effect (worker.mjs). Both, since a
  // bundler gives every file a `module`.
  if (typeof module === 'object' && module.exports) module.exports = api;
  Object.assign(root, api);
})(typeof self !== 'undefined' ? self : globalThis);
