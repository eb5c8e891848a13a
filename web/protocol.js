// protocol.js - the page <-> worker message protocol, version 1.
//
// Every request is {v: 1, id, type, ...}; a reply carries the id of the
// request it answers. Messages without a request (progress while the
// optimiser runs) carry id 0. web/lib/engine-client.mjs is the one client of
// this protocol (the studio and the embedding API both use it).
//
// Pausing and cancelling are different things: `pause` stops the optimiser
// after its current slice (the session keeps everything; `anneal` resumes).
// There is no cancel request: a long single engine call (decoding,
// segmenting, exporting, an abstraction) cannot be interrupted from inside,
// so the client cancels by terminating the worker and starting a new one
// (engine-client.mjs cancel()), and restores what it needs in the new one.
//
// Requests (page -> worker)
//   configure  {wasmUrl?}                           the module worker (worker.mjs) only, its
//                                                   first message (id 0, no reply): where
//                                                   the engine's .wasm is (default: next to
//                                                   the worker, ../engine/wholetone.wasm)
//   load       {bytes: ArrayBuffer}                 decode a photo (the max-pixels limit
//                                                   applies, and the EXIF orientation unless
//                                                   the orientation parameter is 'ignore')
//   setImage   {pixels: ArrayBuffer, width, height} an RGBA photo decoded by the page
//   setParams  {values: {name: value}}              registry parameters, all-or-nothing;
//                                                   each takes effect as its registry
//                                                   entry's `apply` says: live (the running
//                                                   optimisation at once, with a reheat),
//                                                   restart (a new run on the same
//                                                   segmentation at once), picture (the
//                                                   next frame), segment (the next
//                                                   segment), load (the next photo),
//                                                   abstraction (abstract requests only).
//                                                   When segmented and a live, restart
//                                                   or picture value is among them, the
//                                                   optimiser runs again afterwards
//                                                   (progress and frames follow)
//   preset     {name}                               apply a named preset (Figure 9)
//   segment    {}                                   segment + build the graph, then anneal;
//                                                   with the regiongrowth segmenter and lane
//                                                   workers the growth runs in the lanes
//                                                   (reply `segmented` with lanes: N; the
//                                                   requests that need the segmentation wait
//                                                   for it; a newer segment or photo wins:
//                                                   error with superseded: true)
//   estimateSegment {values?}                       how long `segment` would take now,
//                                                   or with values changed (an undo's;
//                                                   the session keeps its own) (reply
//                                                   `estimate`), so the page can ask
//                                                   before a long one (issue 21)
//   anneal     {}                                   start or resume the optimiser
//   pause      {}                                   stop the optimiser after the current
//                                                   slice; replies after a `progress`
//                                                   with running: false
//   restart    {seed}                               new random start with this seed
//   fix        {x, y, value}                        pin the region under (x, y):
//                                                   'black' | 'white' | 'free' | 'cycle'
//   fixFeature {feature, value}                    pin every region of high-level feature
//                                                   `feature` (an id of the feature map):
//                                                   'black' | 'white' | 'free'; kept by id
//                                                   through re-segmentations (issue 17)
//   setFixes   {fixes: [{x, y | region | feature, value}]}  replace every fix (a fix
//                                                   list, threshold/fixes.h) and start a
//                                                   fresh run with them pinned
//   clearFixes {}                                   every fix, by point and by feature
//   view       {view}                               'result' | 'segments' | 'mean' | 'original' |
//                                                   'islands' (connect: islands before
//                                                   bridging red, bridges and frame blue)
//   export     {format}                             'png' | 'svg', at the photo's full size
//   exportAbstraction {format}                      the last abstraction of this photo at
//                                                   the photo's full size: 'png' | 'svg'
//                                                   (every style has an SVG when the photo
//                                                   has a working copy; else rdp/fourier)
//   selfTest   {kind: 'trap'}                       diagnostics: a deliberate wasm trap
//   abstract   {style, values, reference?}          region-growth abstraction (GI 2020) of
//                                                   the current photo: style modal|rdp|
//                                                   fourier|bw|palette, values = registry
//                                                   parameters (group "regiongrowth"),
//                                                   reference = image bytes (ArrayBuffer)
//                                                   for the palette style. The worker grows
//                                                   the regions in lane workers (one per
//                                                   core; not when values set growth-
//                                                   threads) or here, one call per stage:
//                                                   "preview-stages" previews
//                                                   (abstractPicture events), then the
//                                                   exact picture (the reply). A newer
//                                                   abstract request supersedes a running
//                                                   one at once (its reply: an error with
//                                                   superseded: true). Cancel replaces the
//                                                   worker. The session is unchanged.
//                                                   report.lanes: lanes used;
//                                                   report.stages: [{stage, of, exact,
//                                                   budget, ms, seeds, pixelsVisited, lanes}].
//   setFeatures {values: ArrayBuffer (Int32), width, height}  high-level feature map
//                                                   (paper section 2; negative = none);
//                                                   takes effect at the next segment;
//                                                   replies ok {ids, featureFixes}
//   loadFeatures {bytes: ArrayBuffer}               decode a label image (each distinct
//                                                   colour or grey id = one feature) and
//                                                   make it the feature map
//   clearFeatures {}
//   snapshot   {}                                   the optimiser's best assignment
//   restore    {values, fixes, featureFixes, features, resegment, assignment}  undo/
//                                                   redo: set the changed values, the
//                                                   feature map (undefined: keep, null:
//                                                   none), re-segment if asked, replace the
//                                                   fixes (points and features),
//                                                   then show `assignment` exactly
//                                                   (ends the run) or optimise anew;
//                                                   not atomic: on an error part-way the
//                                                   page keeps its own state and says so
// Replies and events (worker -> page)
//   ready      {version, params}                    once, when the module is up (id 0);
//                                                   params = paramSpecs() with each
//                                                   row's default replaced by its
//                                                   interactiveDefault where it has one
//                                                   (the worker's session starts there)
//   loaded     {width, height, workingWidth, workingHeight, pixels, orientation, oriented,
//              warning}
//                                                   width x height: the photo as displayed
//                                                   (EXIF orientation applied); pixels: its
//                                                   working copy (RGBA, workingWidth x
//                                                   workingHeight, at most the
//                                                   "working-pixels" parameter);
//                                                   orientation: the file's EXIF
//                                                   Orientation (1..8, 0 none; 0 after
//                                                   setImage); oriented: the pixels were
//                                                   turned by it; warning: one line
//                                                   (malformed EXIF, ignored: the photo is
//                                                   used as stored) or null
//   segmented  {regions, edges, ms, width, height, workingWidth, workingHeight, lanes}
//   segmentProgress {done}                          id 0, during a `segment` (or a `restore`
//                                                   that segments): how far the segmenter
//                                                   is, done in [0, 1], at most every 100 ms
//   estimate   {seconds, cause}                     segment/cost.h: seconds on one native
//                                                   core of the reference machine (the page
//                                                   scales it by what it measures); cause:
//                                                   the settings that make it long, in the
//                                                   registry's words
//   progress   {temperature, energy, best, steps, visits, phase, done, running}
//   frame      {width, height, pixels, view, connect}  an image to draw (transferred copy), at
//                                                   the working size; `connect` (result and
//                                                   islands views): the report's "connect"
//                                                   object, or null; `fixed: true` on the
//                                                   result frame sent right after a fix
//                                                   (before its `fixed` reply)
// Coordinates: every x, y in requests and replies (fix, fixed, restore's
// fixes) is in the photo's pixels, whatever the working size, so fixes
// survive a change of "working-pixels". Feature maps (setFeatures) may be
// the photo's size or the working size. Exports (export) come at the
// photo's full size.
//   fixed      {region, value, fixes, featureFixes} fixes: [{x, y, value}]; featureFixes:
//                                                   [{feature, value, regions}]
//   features   {width, height, values, warning, ids, featureFixes}  a decoded feature
//                                                   map (Int32 buffer; oriented as a photo;
//                                                   warning as loaded; ids: its feature ids;
//                                                   featureFixes: those kept, whose id it has)
//   snapshot   {assignment: ArrayBuffer | null, regions}
//   restored   {regions, exact}                     exact: the assignment was shown as is
//   exported   {format, mime, bytes | text}          PNG bytes, or SVG text
//   abstracted {width, height, pixels, png, svg, report, warning}  RGBA + PNG bytes,
//                                                   SVG text (rdp/fourier, else null), JSON
//                                                   report; warning: the reference image's
//                                                   decoding warning, or null
//   abstractProgress {request, done, total}         id 0, during an `abstract` request
//                                                   (request = its id): regions grown so
//                                                   far of all in the current stage, at
//                                                   most every 100 ms
//   abstractPicture {request, stage, of, exact: false, budget, ms, width, height,
//                    pixels, seeds, pixelsVisited, lanes}
//                                                   id 0: progressive abstraction (issue
//                                                   16), preview `stage` of `of` (RGBA of
//                                                   the working size), before the exact
//                                                   picture (stage `of`), which is the
//                                                   `abstracted` reply (report.stages:
//                                                   every stage's record). Events of one
//                                                   request come in stage order, before
//                                                   its reply
//   ok         {}                                   a request that has no other reply
//   error      {message, fatal, superseded?}        the request failed; nothing changed.
//                                                   superseded: an `abstract` request
//                                                   replaced by a newer one (which
//                                                   starts from its first stage at once).
//                                                   fatal: the engine trapped and the page
//                                                   must replace the worker (state is kept
//                                                   by the page and restored)
(function (root) {
  const WholetoneProtocol = {
    VERSION: 1,
    requests: [
      'configure',
      'load',
      'setImage',
      'setParams',
      'preset',
      'segment',
      'estimateSegment',
      'anneal',
      'pause',
      'restart',
      'fix',
      'fixFeature',
      'setFixes',
      'clearFixes',
      'view',
      'export',
      'selfTest',
      'abstract',
      'exportAbstraction',
      'setFeatures',
      'loadFeatures',
      'clearFeatures',
      'snapshot',
      'restore',
    ],
    replies: [
      'ready',
      'loaded',
      'segmented',
      'segmentProgress',
      'estimate',
      'progress',
      'frame',
      'fixed',
      'exported',
      'ok',
      'error',
      'abstracted',
      'abstractProgress',
      'abstractPicture',
      'features',
      'snapshot',
      'restored',
    ],
    abstractStyles: ['modal', 'rdp', 'fourier', 'bw', 'palette'],
    views: ['result', 'segments', 'mean', 'original', 'islands'],
    fixValues: { free: -1, white: 0, black: 1 },
    // Builds a request; throws on an unknown type so typos fail loudly.
    request(type, id, fields) {
      if (!WholetoneProtocol.requests.includes(type)) throw new Error(`unknown request type '${type}'`);
      return Object.assign({ v: WholetoneProtocol.VERSION, id, type }, fields);
    },
  };
  // A global for classic scripts, the worker and ES modules that import this
  // file for its effect (engine-client.mjs); module.exports for node's require.
  root.WholetoneProtocol = WholetoneProtocol;
  if (typeof module === 'object' && module.exports) module.exports = WholetoneProtocol;
})(typeof self !== 'undefined' ? self : globalThis);
