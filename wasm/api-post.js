// api-post.js - JS-side conveniences of the embind module. Embind functions
// demand an exact argument count; these wrappers make trailing options
// optional and are the names the worker and tests call.
// decodeImage(bytes, maxPixels?, orientation?) -> {width, height, pixels,
// orientation, oriented, warning}: orientation 'apply' (default) turns the
// pixels as the EXIF Orientation tag says, 'ignore' keeps them as stored;
// warning is one line (malformed EXIF, ignored) or null.
Module['decodeImage'] = function (bytes, maxPixels, orientation) {
  const opt = (v) => (v === undefined ? null : v);
  return Module['decodeImageRaw'](bytes, opt(maxPixels), opt(orientation));
};
// Calls run(cb) with a progress callback for the engine: onProgress wrapped
// so that an exception from it is kept and thrown after the engine returns,
// never through the engine's frames (a non-function is passed as is, for the
// engine to refuse).
function withProgress(onProgress, run) {
  if (typeof onProgress !== 'function') return run(onProgress === undefined ? null : onProgress);
  let thrown = null;
  const r = run((done, total) => {
    if (thrown) return;
    try {
      onProgress(done, total);
    } catch (e) {
      thrown = { e };
    }
  });
  if (thrown) throw thrown.e;
  return r;
}
// abstract(photo, style?, values?, reference?, onProgress?, onPicture?):
// region-growth abstraction (bindings.cpp); photo: image bytes or {pixels,
// width, height}; onProgress(done, total) is called with the regions grown so
// far; onPicture({stage, of, exact, budget, ms, width, height, pixels}) with
// each stage's picture of the progressive abstraction ("preview-stages"
// previews, then the exact one). An exception from onPicture is thrown after
// the engine returns, as for onProgress.
Module['abstract'] = function (photo, style, values, reference, onProgress, onPicture) {
  const opt = (v) => (v === undefined ? null : v);
  return withProgress(onPicture, (pic) =>
    withProgress(onProgress, (cb) =>
      Module['abstractRaw'](photo, opt(style), opt(values), opt(reference), cb, pic),
    ),
  );
};
// abstractLane(photo, style, values, lane, lanes, onProgress?): one lane of
// the abstraction's region growth for that style (for a worker of its own;
// rdp/fourier lanes carry their traced shapes); its result goes to
// Session.abstractFromLanes together with the other lanes.
Module['abstractLane'] = function (photo, style, values, lane, lanes, onProgress) {
  const opt = (v) => (v === undefined ? null : v);
  return withProgress(onProgress, (cb) =>
    Module['abstractLaneRaw'](photo, opt(style), opt(values), lane, lanes, cb),
  );
};
