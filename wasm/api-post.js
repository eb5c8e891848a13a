// api-post.js - JS-side conveniences of the embind module. Embind functions
// demand an exact argument count; these wrappers make trailing options
// optional and are the names the worker and tests call.
Module['decodeImage'] = function (bytes, maxPixels) {
  return Module['decodeImageRaw'](bytes, maxPixels === undefined ? null : maxPixels);
};
// abstract(photo, style?, values?, reference?, onProgress?): region-growth
// abstraction (bindings.cpp); photo: image bytes or {pixels, width, height};
// onProgress(done, total) is called with the regions grown so far.
// An exception from onProgress is kept and thrown after the engine returns,
// never through the engine's frames.
Module['abstract'] = function (photo, style, values, reference, onProgress) {
  const opt = (v) => (v === undefined ? null : v);
  let thrown = null;
  const cb = typeof onProgress !== 'function' ? opt(onProgress) : (done, total) => {
    if (thrown) return;
    try { onProgress(done, total); } catch (e) { thrown = { e }; }
  };
  const r = Module['abstractRaw'](photo, opt(style), opt(values), opt(reference), cb);
  if (thrown) throw thrown.e;
  return r;
};
