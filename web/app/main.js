// main.js - the live artistic-thresholding studio. It talks to the engine
// only through the engine client (web/lib/engine-client.mjs: the worker,
// protocol in web/protocol.js) and keeps the user's state (photo bytes,
// changed parameters, fixes) so a crashed or cancelled worker is replaced and
// restored without a reload. What each control does comes from the
// parameter registry (registry.js: `apply`, `methods`, `styles`).
import { createEngineClient, isCancelled } from '../lib/engine-client.mjs';
import { createControl } from './controls.js';
import {
  APPLY_NOTES,
  belongsToMethod,
  defaultValue,
  enumText,
  nextPhoto,
  resegments,
  resetByDefaults,
  sendsAtOnce,
  shownInStudio,
} from './registry.js';
import { parseSettings, serialiseSettings, hashFromValues, textFromHash } from './settings.js';
import { createEnergyChart } from './chart.js';
import { initViewport } from './viewport.js';
import { initAbstractMode } from './abstract-mode.js';
import { createFeaturePainter, SWATCHES, checkRle, decodeRle } from './features.js';
import { createHistory } from './history.js';
import { savePhoto, loadPhoto } from './photo-store.js';

const $ = (id) => document.getElementById(id);
const view = $('view'),
  marks = $('marks');

const state = {
  photo: null, // {kind: 'bytes', bytes, name} | {kind: 'pixels', pixels, width, height, name}
  values: {}, // parameters the user changed: {name: value}
  fixes: [], // [{x, y, value}]
  view: 'result',
  width: 0,
  height: 0,
  paused: false,
  specs: null, // the registry: {version, params, presets}
};
const controls = new Map(); // name -> control
const specOf = (name) => state.specs.params.find((p) => p.name === name);
const chart = createEnergyChart(document.getElementById('chart'), document.getElementById('chart-legend'));
const STORAGE_KEY = 'wholetone-settings';
let pendingFixes = null; // fixes from saved settings, applied once their photo is segmented

function persist() {
  try {
    const abstractValues = abstractMode ? abstractMode.getValues() : null;
    localStorage.setItem(STORAGE_KEY, serialiseSettings(state, abstractValues));
    history.replaceState(null, '', hashFromValues(state.values, abstractValues));
  } catch {
    /* storage may be full or disabled: settings still work in this page */
  }
}
function setControls(values) {
  for (const [name, v] of Object.entries(values)) controls.get(name)?.set(v);
  showMethodParams();
}
// Applies a settings object all-or-nothing; returns false (with a message) if rejected.
// report: how to tell the user (at start-up the message waits for the photo,
// whose loading clears errors).
async function applySettings(parsed, source, report = showError) {
  try {
    await call('setParams', { values: parsed.values });
  } catch (err) {
    if (!isCancelled(err)) report(`${source} rejected: ${err.message}; your current settings are unchanged.`);
    return false;
  }
  Object.assign(state.values, parsed.values);
  setControls(parsed.values);
  if (parsed.abstract) abstractMode.setValues(parsed.abstract.values);
  return true;
}

// An Error or a message; the user's own Cancel is not an error.
function showError(what) {
  if (isCancelled(what)) return;
  const el = $('error');
  el.textContent = what instanceof Error ? what.message : what;
  el.hidden = false;
}
function clearError() {
  $('error').hidden = true;
}
// A notice: something the user should know that is not an error (a photo's
// malformed EXIF, ignored). It stays until the next photo.
function showNotice(text) {
  const el = $('notice');
  el.textContent = text;
  el.hidden = false;
}
function clearNotice() {
  $('notice').hidden = true;
}
const status = (t) => {
  $('status').textContent = t;
};
const count = (name) => {
  document.body.dataset[name] = String(Number(document.body.dataset[name] || 0) + 1);
};

// ---- the engine ------------------------------------------------------------
// After a crash the client starts a new worker by itself (respawn), and
// onReady restores photo, parameters, segmentation and fixes in it.
const engine = createEngineClient({
  workerUrl: new URL('../worker/worker.js', import.meta.url),
  respawn: true,
  onReady: (info, restart) => (restart ? restoreEngine() : startStudio(info)),
  onProgress,
  onFrame: drawFrame,
  onAbstractProgress: (msg) =>
    document.dispatchEvent(new CustomEvent('wholetone:abstract-progress', { detail: msg })),
  onAbstractPicture: (msg) =>
    document.dispatchEvent(new CustomEvent('wholetone:abstract-picture', { detail: msg })),
  onError: (err) => showError(`The optimiser stopped: ${err.message}`),
  onCrash: (err) => {
    if (engine.alive) return showError(`${err.message}; restarting it and restoring your work…`);
    status('The engine could not start.');
    showError(`${err.message}. Reload the page to try again.`);
  },
});
// Every request goes through here: long ones show Cancel, and finished
// segmentations are counted (document.body.dataset.segmentations, for tests).
function call(type, fields, transfer) {
  const promise = engine.call(type, fields, transfer);
  if (LONG_CALLS.has(type)) watchLongCall(promise);
  if (type === 'segment' || (type === 'restore' && fields.resegment))
    promise.then(
      () => count('segmentations'),
      () => {},
    );
  return promise;
}

// ---- cancel -------------------------------------------------------------------
// Decoding, segmenting and exporting are single calls into the engine that
// cannot be interrupted from inside (a 40-megapixel mean shift takes minutes).
// Cancel therefore replaces the worker (engine.cancel(): terminated at once,
// its pending calls reject with a CancelledError, a fresh one starts), and
// onReady restores the last state that worked: the previous photo (a photo
// whose decoding was cancelled was never adopted) and, when a segmentation
// was cancelled, the segmentation settings it last finished with. The page's
// own thread never waits on the engine, so it stays usable.
const LONG_CALLS = new Set(['load', 'setImage', 'segment', 'export', 'exportAbstraction']);
let longCalls = new Set(),
  cancelTimer = null; // promises of long calls in flight
function watchLongCall(promise) {
  if (longCalls.size === 0)
    cancelTimer = setTimeout(() => {
      $('cancel').hidden = false;
    }, 250);
  longCalls.add(promise);
  const done = () => {
    if (longCalls.delete(promise) && longCalls.size === 0) {
      clearTimeout(cancelTimer);
      $('cancel').hidden = true;
    }
  };
  promise.then(done, done);
}
// A newly opened photo replaces the previous one (and its fixes) only once
// its segmentation has finished; until then Cancel goes back to it.
function keepPrevious() {
  if (!state.previous)
    state.previous = {
      photo: state.photo,
      fixes: state.fixes,
      width: state.width,
      height: state.height,
      workingWidth: state.workingWidth,
      workingHeight: state.workingHeight,
    };
}
function cancelWork() {
  const segmenting = engine.inFlight().includes('segment');
  longCalls = new Set();
  clearTimeout(cancelTimer);
  $('cancel').hidden = true;
  engine.cancel();
  if (segmenting && state.segmentedWith) {
    // Back to the segmentation settings that last finished (the others are kept).
    for (const [name, c] of controls) {
      if (!resegments(c.spec)) continue;
      if (name in state.segmentedWith) state.values[name] = state.segmentedWith[name];
      else delete state.values[name];
      c.set(name in state.values ? state.values[name] : c.spec.default);
    }
    showMethodParams();
    persist();
  }
  if (state.previous) {
    previousFeatures(state.previous);
    Object.assign(state, state.previous);
    state.previous = null;
    painter.setOverlaySize(state.workingWidth, state.workingHeight);
    applyBrushRadius();
    drawMarks();
    updateFixCount();
  }
  status('Cancelled; restoring the previous state…');
  count('cancels');
}
$('cancel').addEventListener('click', cancelWork);

// ---- controls -----------------------------------------------------------------
// Built from the registry: each parameter's group says where its control
// sits; its `apply` what a change does and the note it shows; its `methods`
// when it shows. The abstraction mode builds its own (abstract-mode.js).
function buildControls(specs) {
  const shown = specs.params.filter((s) => shownInStudio(s) && s.apply !== 'abstraction');
  const add = (parent, spec, before = null) => {
    const c = createControl(spec, onParamChange, { note: APPLY_NOTES[spec.apply] });
    controls.set(spec.name, c);
    parent.insertBefore(c.element, before);
  };
  const details = (parent, summary) => {
    const d = document.createElement('details');
    const s = document.createElement('summary');
    s.textContent = summary;
    d.append(s);
    parent.append(d);
    return d;
  };
  // Photo: the working size (the "working" group) in view, then the
  // parameters that apply to the next photo (the pixel limit, the EXIF
  // orientation).
  shown.filter((s) => s.group === 'working').forEach((s) => add($('photo-controls'), s));
  const limits = details($('photo-controls'), 'Decoding');
  shown.filter(nextPhoto).forEach((s) => add(limits, s));
  // Segmentation: the segmenter, each segmenter's own parameters (shown while
  // it is chosen), then the rest that re-segments.
  const seg = $('segment-controls');
  const method = shown.find((s) => s.name === 'method');
  add(seg, method);
  shown.filter((s) => s.methods.length > 0).forEach((s) => add(seg, s));
  const segMore = details(seg, 'Advanced');
  shown
    .filter((s) => resegments(s) && s.methods.length === 0 && s !== method && s.group !== 'working')
    .forEach((s) => add(segMore, s));
  // Style, optimiser, post-processing, vector options.
  shown.filter((s) => s.group === 'energy').forEach((s) => add($('energy-controls'), s));
  const anneal = $('anneal-controls');
  const basic = ['subgraph', 'seed'];
  const annealMore = details(anneal, 'Advanced');
  for (const s of shown.filter((p) => p.group === 'anneal')) {
    if (basic.includes(s.name)) add(anneal, s, anneal.querySelector('.buttons'));
    else add(annealMore, s);
  }
  shown.filter((s) => s.group === 'post').forEach((s) => add($('post-controls'), s));
  shown.filter((s) => s.group === 'trace').forEach((s) => add($('trace-controls'), s));
  for (const p of specs.presets) $('preset').append(new Option(p.name, p.name));
  showMethodParams();
}
function showMethodParams() {
  const method = controls.get('method').get();
  for (const [, c] of controls) c.element.hidden = !belongsToMethod(c.spec, method);
}

// A change, by the parameter's `apply`: live, restart and picture ones go
// to the engine at once (slider motion coalesced into one message per
// animation frame) and the optimisation goes on without a new segmentation;
// segment ones re-segment once the control is let go (debounced); load ones
// wait for the next photo.
let sendTimer = null,
  sendBatch = {};
let segTimer = null;
let gestureOpen = false; // a slider drag is one undo step
function onParamChange(name, value, committed) {
  const spec = controls.get(name).spec;
  if (!gestureOpen) timeline.record();
  gestureOpen = !committed;
  if (name === 'method') showMethodParams();
  if (sendsAtOnce(spec)) {
    sendBatch[name] = value;
    if (!sendTimer) sendTimer = requestAnimationFrame(sendNow);
  } else if (committed && resegments(spec)) {
    clearTimeout(segTimer);
    const batch = { [name]: value };
    segTimer = setTimeout(() => applyAndSegment(batch), 200);
  } else if (committed && nextPhoto(spec)) {
    applyForNextPhoto(spec, value);
  }
}
async function sendNow() {
  sendTimer = null;
  const batch = sendBatch;
  sendBatch = {};
  if (await applyValues(batch)) document.body.dataset.lastChange = String(performance.now());
}
// setParams, all or nothing: on success the values become the state, on a
// refusal the controls go back and the engine's message is shown.
async function applyValues(batch) {
  try {
    await call('setParams', { values: batch });
  } catch (err) {
    showError(err);
    revertControls(batch);
    return false;
  }
  Object.assign(state.values, batch);
  clearError();
  persist();
  return true;
}
function revertControls(batch) {
  for (const name of Object.keys(batch)) {
    const spec = controls.get(name).spec;
    controls.get(name).set(name in state.values ? state.values[name] : spec.default);
  }
  showMethodParams();
}
async function applyAndSegment(batch) {
  if ((await applyValues(batch)) && state.photo) segment();
}
async function applyForNextPhoto(spec, value) {
  if (await applyValues({ [spec.name]: value }))
    status(`${spec.label}: ${value}; it applies to the next photo you open.`);
}

// ---- photo, segmentation, frames ------------------------------------------------
async function openBytes(bytes, name, restored) {
  status(`Decoding ${name}…`);
  try {
    const loaded = await call('load', { bytes: bytes.slice(0) });
    keepPrevious();
    state.photo = { kind: 'bytes', bytes, name };
    if (restored) storedPhoto = state.photo;
    await afterLoad(loaded, name);
    return true;
  } catch (err) {
    if (isCancelled(err)) return;
    const tooLarge = /above the limit/.test(err.message);
    showError(`${name}: ${err.message}` + (state.photo ? ' — kept the previous photo.' : ''));
    status(state.photo ? `Kept ${state.photo.name}.` : 'No photo.');
    if (tooLarge) offerDownscale(bytes, name);
    return false;
  }
}
function offerDownscale(bytes, name) {
  const maxPixels = state.values['max-pixels'] ?? controls.get('max-pixels')?.spec.default ?? 40e6;
  $('downscale-text').textContent =
    `${name} is larger than the engine's limit of ${(maxPixels / 1e6).toFixed(0)} megapixels.`;
  $('downscale-offer').hidden = false;
  $('downscale').onclick = async () => {
    $('downscale-offer').hidden = true;
    try {
      const bitmap = await createImageBitmap(new Blob([bytes]));
      const s = Math.sqrt(maxPixels / (bitmap.width * bitmap.height)) * 0.999;
      const w = Math.max(1, Math.floor(bitmap.width * s)),
        h = Math.max(1, Math.floor(bitmap.height * s));
      const small = await createImageBitmap(bitmap, {
        resizeWidth: w,
        resizeHeight: h,
        resizeQuality: 'high',
      });
      const c = new OffscreenCanvas(w, h);
      const ctx = c.getContext('2d');
      ctx.drawImage(small, 0, 0);
      const pixels = ctx.getImageData(0, 0, w, h).data.buffer;
      const loaded = await call('setImage', { pixels: pixels.slice(0), width: w, height: h });
      keepPrevious();
      state.photo = { kind: 'pixels', pixels, width: w, height: h, name };
      await afterLoad(loaded, `${name} (downscaled to ${w}×${h})`);
    } catch (err) {
      if (!isCancelled(err)) showError(`${name}: ${err.message}`);
    }
  };
}
async function afterLoad(loaded, name) {
  clearError();
  // The engine's decoding warning (malformed EXIF: the photo is used as stored).
  if (loaded.warning) showNotice(`${name}: ${loaded.warning}`);
  else clearNotice();
  document.body.dataset.orientation = String(loaded.orientation || 0);
  $('downscale-offer').hidden = true;
  state.width = loaded.width; // the photo: every coordinate (fixes, features) is in its pixels
  state.height = loaded.height;
  state.workingWidth = loaded.workingWidth; // the working copy: frames and views
  state.workingHeight = loaded.workingHeight;
  applyBrushRadius();
  painter.setOverlaySize(loaded.workingWidth, loaded.workingHeight);
  state.fixes = [];
  await featuresForNewPhoto();
  drawMarks();
  updateFixCount();
  if (state.view === 'original')
    drawFrame({
      view: 'original',
      width: loaded.workingWidth,
      height: loaded.workingHeight,
      pixels: loaded.pixels,
    });
  const turned = loaded.oriented ? ` (turned as its EXIF orientation ${loaded.orientation} says)` : '';
  status(`${name}: ${sizeText()}${turned}. Segmenting…`);
  segment();
  // For the viewport and the abstraction: the working copy's pixels and size.
  const detail = { width: loaded.workingWidth, height: loaded.workingHeight, pixels: loaded.pixels };
  document.dispatchEvent(new CustomEvent('wholetone:photo', { detail }));
}
async function segment() {
  const t0 = performance.now();
  document.body.dataset.state = 'segmenting';
  try {
    chart.reset();
    const r = await call('segment', {});
    state.workingWidth = r.workingWidth; // "working-pixels" may have changed
    state.workingHeight = r.workingHeight;
    drawMarks();
    applyBrushRadius();
    painter.setOverlaySize(r.workingWidth, r.workingHeight);
    const lanes = r.lanes > 1 ? `, grown in ${r.lanes} lanes` : '';
    document.body.dataset.segmentLanes = String(r.lanes || 1);
    status(`${r.regions} regions (${r.ms.toFixed(0)} ms${lanes}; ${sizeText()}). Optimising…`);
    if (
      pendingFixes &&
      pendingFixes.photo &&
      pendingFixes.photo.name === state.photo?.name &&
      pendingFixes.photo.width === state.width &&
      pendingFixes.photo.height === state.height
    ) {
      const fixes = pendingFixes.fixes;
      pendingFixes = null;
      for (const f of fixes) await fixAt(f.x, f.y, f.value);
    }
    pendingFixes = null;
    state.segmentedWith = Object.assign({}, state.values);
    failedRestores = 0; // this photo segments: worth restoring after a crash
    state.previous = null; // the new photo is adopted
    adoptPhoto();
    document.body.dataset.regions = r.regions;
    document.body.dataset.segmentMs = (performance.now() - t0).toFixed(1);
    if (state.view !== 'result') await call('view', { view: state.view }).then(drawFrame);
  } catch (err) {
    if (isCancelled(err)) return;
    if (err && err.superseded) return; // a newer segmentation (regiongrowth in lanes) took over
    showError(err);
    document.body.dataset.state = 'error';
  }
}
function drawFrame(msg) {
  if (msg.view !== state.view) return;
  if (msg.view === 'result' && app.resultOverride) msg = app.resultOverride; // abstraction mode
  if (view.width !== msg.width || view.height !== msg.height) {
    view.width = marks.width = msg.width;
    view.height = marks.height = msg.height;
    drawMarks();
  }
  view
    .getContext('2d')
    .putImageData(new ImageData(new Uint8ClampedArray(msg.pixels), msg.width, msg.height), 0, 0);
  document.body.dataset.frames = String(Number(document.body.dataset.frames || 0) + 1);
  document.body.dataset.lastFrame = String(performance.now());
}
function onProgress(p) {
  chart.add(p);
  document.body.dataset.chartPoints = String(chart.length);
  const e = p.best;
  const phase = p.done
    ? 'converged'
    : p.running
      ? p.phase === 'polish'
        ? 'polishing'
        : 'annealing'
      : 'paused';
  status(
    `T = ${p.temperature.toPrecision(3)} · energy ${e.total.toFixed(5)} (colour ${e.col.toFixed(3)}, ` +
      `area ${e.area.toFixed(3)}, alike ${e.alike.toFixed(3)}, opposite ${e.opp.toFixed(3)}, group ${e.group.toFixed(3)})` +
      ` · ${p.steps} steps · ${phase}` +
      (hasWorkingCopy() ? ` · ${sizeText()}` : ''),
  );
  document.body.dataset.state = p.done ? 'done' : p.running ? 'running' : 'paused';
  count('progress');
}

// "working at 1154×866 of 4000×3000" (or just the photo's size when it is
// its own working copy).
const hasWorkingCopy = () =>
  Boolean(state.workingWidth) && (state.workingWidth !== state.width || state.workingHeight !== state.height);
function sizeText() {
  const photo = `${state.width}×${state.height}`;
  return hasWorkingCopy() ? `working at ${state.workingWidth}×${state.workingHeight} of ${photo}` : photo;
}

// ---- fixes ------------------------------------------------------------------------
// A pointer position in the photo's pixels (the picture shows the working
// copy; fixes and features are kept in photo coordinates).
function imagePoint(ev) {
  const r = view.getBoundingClientRect();
  const clamp = (v, n) => Math.max(0, Math.min(n - 1, v));
  return {
    x: clamp(Math.floor(((ev.clientX - r.left) / r.width) * state.width), state.width),
    y: clamp(Math.floor(((ev.clientY - r.top) / r.height) * state.height), state.height),
  };
}
async function fixAt(x, y, value) {
  try {
    const r = await call('fix', { x, y, value });
    state.fixes = r.fixes;
    drawMarks();
    updateFixCount();
    clearError();
    persist();
  } catch (err) {
    showError(err);
  }
}
function drawMarks() {
  const ctx = marks.getContext('2d');
  ctx.clearRect(0, 0, marks.width, marks.height);
  const rad = Math.max(3, Math.round(Math.min(marks.width, marks.height) / 80));
  const sx = marks.width / (state.width || marks.width),
    sy = marks.height / (state.height || marks.height); // photo -> working pixels
  for (const f of state.fixes) {
    ctx.beginPath();
    ctx.arc((f.x + 0.5) * sx, (f.y + 0.5) * sy, rad, 0, 2 * Math.PI);
    ctx.fillStyle = f.value === 'black' ? '#000' : '#fff';
    ctx.fill();
    ctx.lineWidth = Math.max(1, rad / 3);
    ctx.strokeStyle = '#e0201b';
    ctx.stroke();
  }
}
function updateFixCount() {
  const n = state.fixes.length;
  $('fix-count').textContent = n
    ? `${n} fixed region${n > 1 ? 's' : ''} (marked with red rings).`
    : 'No fixed regions.';
}

// ---- wiring -------------------------------------------------------------------------
// The first worker is up: build the controls from its registry, apply the
// saved settings and open the stored photo (or the sample).
async function startStudio(info) {
  state.specs = info;
  buildControls(info);
  abstractMode.build(info);
  status(`Engine ${info.version} ready.`);
  // Restore: parameters from a link's #settings= first, else from what this
  // browser kept; fixes (which belong to a photo) from what this browser kept.
  let stored = null,
    linked = null;
  try {
    const text = localStorage.getItem(STORAGE_KEY);
    if (text) stored = parseSettings(text, info);
  } catch (err) {
    startupNotes.push(`The saved settings were ignored: ${err.message}.`);
  }
  try {
    const text = textFromHash(location.hash);
    if (text) linked = parseSettings(text, info);
  } catch (err) {
    startupNotes.push(`${err.message}; using the saved settings or the defaults.`);
  }
  const chosen = linked || stored;
  if (
    chosen &&
    (await applySettings(chosen, linked ? 'the settings in the link' : 'the saved settings', (m) =>
      startupNotes.push(m),
    ))
  )
    if (stored) pendingFixes = { fixes: stored.fixes, photo: stored.photo };
  pendingFeatures = readStoredFeatures();
  if (!(await openStoredPhoto())) await openUrl($('sample').value);
  showStartupNotes();
}
// A new worker after a crash or a cancel: restore photo, parameters,
// segmentation and fixes (state holds what last worked).
// A photo that crashes the engine every time would restart it forever: after
// two restores in a row that failed, the new engine is left empty.
let failedRestores = 0;
async function restoreEngine() {
  if (failedRestores >= 2) {
    status('The engine was restarted without your photo.');
    showError('Restoring your work failed twice (the engine crashed again); open a photo to go on.');
    document.dispatchEvent(new CustomEvent('wholetone:restored', { detail: { failed: true } }));
    return;
  }
  try {
    // The parameters first, so the photo is decoded and its working copy
    // made as before (orientation, working size).
    await call('setParams', { values: state.values });
    let loaded = null; // the photo as the new worker decoded it
    if (state.photo?.kind === 'bytes') loaded = await call('load', { bytes: state.photo.bytes.slice(0) });
    else if (state.photo)
      loaded = await call('setImage', {
        pixels: state.photo.pixels.slice(0),
        width: state.photo.width,
        height: state.photo.height,
      });
    // For the viewport and the abstraction: the working copy's pixels and size.
    const restored = loaded && {
      width: loaded.workingWidth,
      height: loaded.workingHeight,
      pixels: loaded.pixels,
    };
    if (loaded) {
      state.workingWidth = loaded.workingWidth;
      state.workingHeight = loaded.workingHeight;
      painter.setOverlaySize(loaded.workingWidth, loaded.workingHeight);
    }
    if (state.photo) {
      if (painter.hasFeatures()) await pushFeatures();
      document.body.dataset.regions = (await call('segment', {})).regions;
      for (const f of state.fixes) await call('fix', f);
      if (state.view !== 'result') drawFrame(await call('view', { view: state.view }));
    }
    failedRestores = 0;
    clearError();
    status('The engine was restarted; your work is restored.');
    count('respawns');
    document.dispatchEvent(new CustomEvent('wholetone:restored', { detail: { photo: restored } }));
  } catch (err) {
    if (isCancelled(err)) return; // cancelled meanwhile: the next worker restores
    ++failedRestores;
    showError(`could not restore after a restart: ${err.message}`);
    document.dispatchEvent(new CustomEvent('wholetone:restored', { detail: { failed: true } }));
  }
}
// The photo asked for last wins: reading bytes (a fetch, a file, IndexedDB)
// takes a while, so a photo opened meanwhile must not be overtaken by an
// earlier, slower read (e.g. the start-up sample after a quick upload).
let openSeq = 0;
async function openUrl(url) {
  const seq = ++openSeq;
  try {
    const res = await fetch(url);
    if (!res.ok) throw new Error(`HTTP ${res.status}`);
    const bytes = await res.arrayBuffer();
    if (seq === openSeq) await openBytes(bytes, url.split('/').pop());
  } catch (err) {
    showError(`${url}: ${err.message}`);
  }
}
async function openFile(file) {
  if (!file) return;
  const seq = ++openSeq;
  const bytes = await file.arrayBuffer();
  if (seq === openSeq) await openBytes(bytes, file.name);
}

$('sample').addEventListener('change', (e) => openUrl(e.target.value));
$('file').addEventListener('change', (e) => {
  const f = e.target.files[0];
  e.target.value = ''; // choosing the same file again (e.g. after Cancel) opens it again
  openFile(f);
});
const drop = $('drop');
drop.addEventListener('dragover', (e) => {
  e.preventDefault();
  drop.classList.add('dragging');
});
drop.addEventListener('dragleave', () => drop.classList.remove('dragging'));
drop.addEventListener('drop', (e) => {
  e.preventDefault();
  drop.classList.remove('dragging');
  openFile(e.dataTransfer.files[0]);
});
document.addEventListener('paste', (e) => {
  const item = [...(e.clipboardData?.items || [])].find((i) => i.type.startsWith('image/'));
  if (item) openFile(item.getAsFile());
});
view.addEventListener('click', (ev) => {
  if (!state.width || painter.isActive()) return;
  const { x, y } = imagePoint(ev);
  timeline.record();
  fixAt(x, y, 'cycle');
});
view.addEventListener('keydown', (ev) => {
  // Keyboard: Enter/Space fixes the region at the centre of the picture.
  if ((ev.key === 'Enter' || ev.key === ' ') && state.width) {
    ev.preventDefault();
    timeline.record();
    fixAt(state.width >> 1, state.height >> 1, 'cycle');
  }
});
$('clear-fixes').addEventListener('click', async () => {
  timeline.record();
  try {
    await call('clearFixes', {});
    state.fixes = [];
    drawMarks();
    updateFixCount();
    persist();
  } catch (err) {
    showError(err);
  }
});
$('pause').addEventListener('click', async () => {
  state.paused = !state.paused;
  $('pause').textContent = state.paused ? 'Resume' : 'Pause';
  try {
    await call(state.paused ? 'pause' : 'anneal', {});
  } catch (err) {
    showError(err);
  }
});
$('restart').addEventListener('click', async () => {
  timeline.record();
  const seedCtl = controls.get('seed');
  const seed = (Number(seedCtl.get()) + 1) % 2147483647;
  seedCtl.set(seed);
  state.values.seed = seed;
  state.paused = false;
  $('pause').textContent = 'Pause';
  try {
    await call('restart', { seed });
  } catch (err) {
    showError(err);
  }
});
$('preset').addEventListener('change', async (e) => {
  const name = e.target.value;
  if (!name) return;
  const preset = state.specs.presets.find((p) => p.name === name);
  timeline.record();
  try {
    await call('preset', { name });
    // The registry lists every value a preset sets: the sliders show exactly those.
    for (const [pname, v] of Object.entries(preset.values)) {
      controls.get(pname)?.set(v);
      state.values[pname] = enumText(specOf(pname), v);
    }
    clearError();
    persist();
  } catch (err) {
    showError(err);
  }
});
for (const r of document.querySelectorAll('input[name=view]')) {
  r.addEventListener('change', async () => {
    state.view = r.value;
    try {
      drawFrame(await call('view', { view: r.value }));
    } catch (err) {
      showError(err);
    }
  });
}
$('export-png').addEventListener('click', async () => {
  try {
    if (hasWorkingCopy()) status(`Rendering the PNG at ${state.width}×${state.height}…`);
    const r = await call('export', { format: 'png' });
    download(new Blob([r.bytes], { type: r.mime }), `${baseName()}-wholetone.png`);
  } catch (err) {
    showError(err);
  }
});
$('export-svg').addEventListener('click', async () => {
  try {
    if (hasWorkingCopy()) status(`Tracing the SVG at ${state.width}×${state.height}…`);
    const r = await call('export', { format: 'svg' });
    download(new Blob([r.text], { type: r.mime }), `${baseName()}-wholetone.svg`);
  } catch (err) {
    showError(err);
  }
});
$('export-settings').addEventListener('click', () => {
  download(
    new Blob([settingsFileText()], { type: 'application/json' }),
    `${baseName()}-wholetone-settings.json`,
  );
});
$('import-settings').addEventListener('change', async (e) => {
  const f = e.target.files[0];
  e.target.value = '';
  if (!f) return;
  let parsed, features;
  try {
    const text = await f.text();
    parsed = parseSettings(text, state.specs);
    features = featuresFromSettings(text);
  } catch (err) {
    showError(`${f.name}: ${err.message}; your current settings are unchanged.`);
    return;
  }
  const before = timeline.capture();
  if (!(await applySettings(parsed, f.name))) return;
  timeline.record(before);
  clearError();
  if (parsed.photo && parsed.photo.name === state.photo?.name && parsed.photo.width === state.width) {
    await call('clearFixes', {});
    state.fixes = [];
    for (const fx of parsed.fixes) await fixAt(fx.x, fx.y, fx.value);
    if (features !== undefined) await importFeatures(features);
  }
  if (state.photo) segment();
  persist();
});
$('reset').addEventListener('click', async () => {
  // The optimiser, energy and picture parameters (registry.js resetByDefaults).
  const values = {};
  for (const [name, c] of controls) if (resetByDefaults(c.spec)) values[name] = defaultValue(c.spec);
  timeline.record();
  if (await applySettings({ values }, 'the defaults')) {
    clearError();
    persist();
  }
});
function baseName() {
  return (state.photo?.name || 'image').replace(/\.[^.]+$/, '');
}
function download(blob, name) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 10000);
}

// ---- views (zoom, pan, split, background) and region abstraction ------------------
// What the two modules may use; resultOverride (set by the abstraction mode)
// replaces the thresholding result in the result view.
const app = {
  call,
  state,
  showError,
  clearError,
  showNotice,
  status,
  drawFrame,
  download,
  baseName,
  cancelWork,
  resultOverride: null,
};
const viewport = initViewport();
const abstractMode = initAbstractMode(app);
app.onAbstractChange = () => persist();
// ---- high-level features (paper section 2), undo/redo, the stored photo ----------
// Painting lives in features.js (on the overlay, in the page); the label map
// goes to the worker when a stroke ends, then the photo is re-segmented.
const FEATURES_KEY = 'wholetone-features';
let pendingFeatures = null; // {rle, photo} from localStorage, for the photo it belongs to
const startupNotes = []; // messages about stored values that were ignored
let featureTimer = null;
const painter = createFeaturePainter({
  overlay: $('feature-overlay'),
  target: view,
  toImage: imagePoint,
  onStrokeStart: () => {
    clearTimeout(featureTimer);
    timeline.record();
  },
  onStrokeEnd: () => {
    clearTimeout(featureTimer);
    featureTimer = setTimeout(featuresChanged, 250);
  },
});
// The viewport lays every picture canvas out by its size: tell it when the overlay's changes.
new MutationObserver(() => viewport.layout()).observe($('feature-overlay'), {
  attributes: true,
  attributeFilter: ['width', 'height'],
});
async function pushFeatures() {
  const m = painter.map();
  if (m) {
    const copy = m.slice();
    await call('setFeatures', { values: copy.buffer, width: state.width, height: state.height }, [
      copy.buffer,
    ]);
  } else {
    await call('clearFeatures', {});
  }
}
async function featuresChanged() {
  featureTimer = null;
  try {
    await pushFeatures();
  } catch (err) {
    showError(err);
    return;
  }
  persistFeatures();
  updateFeatureCount();
  if (state.photo) await segment();
}
function updateFeatureCount() {
  const n = painter.count();
  $('feature-count').textContent = painter.hasFeatures()
    ? `${n} feature${n === 1 ? '' : 's'}; regions are split along their boundaries.`
    : 'No features.';
  document.body.dataset.features = String(n);
}
function persistFeatures(
  photo = { name: state.photo?.name ?? '', width: state.width, height: state.height },
) {
  try {
    const snap = painter.snapshot();
    if (!snap) localStorage.removeItem(FEATURES_KEY);
    else
      localStorage.setItem(
        FEATURES_KEY,
        JSON.stringify({
          format: 'wholetone-features',
          version: 1,
          photo,
          width: snap.width,
          height: snap.height,
          runs: snap.runs,
        }),
      );
  } catch {
    /* storage full or disabled: the features still work in this page */
  }
}
function readStoredFeatures() {
  try {
    const text = localStorage.getItem(FEATURES_KEY);
    if (!text) return null;
    let obj;
    try {
      obj = JSON.parse(text);
    } catch (e) {
      throw new Error(`malformed JSON (${e.message})`);
    }
    if (!obj || obj.format !== 'wholetone-features' || obj.version !== 1)
      throw new Error('expected format "wholetone-features" version 1');
    const photo =
      obj.photo && typeof obj.photo === 'object'
        ? {
            name: String(obj.photo.name ?? ''),
            width: Number(obj.photo.width) | 0,
            height: Number(obj.photo.height) | 0,
          }
        : null;
    return { rle: checkRle(obj), photo };
  } catch (err) {
    startupNotes.push(`The saved features were ignored: ${err.message}.`);
    return null;
  }
}
// A new photo: no features, unless the saved ones belong to it. The previous
// photo's features go with state.previous, for Cancel (previousFeatures).
async function featuresForNewPhoto() {
  if (state.previous && !('features' in state.previous)) state.previous.features = painter.snapshot();
  painter.reset(state.width, state.height);
  timeline.clear();
  const p = pendingFeatures;
  pendingFeatures = null;
  if (
    p &&
    p.photo &&
    p.photo.name === state.photo?.name &&
    p.photo.width === state.width &&
    p.photo.height === state.height &&
    p.rle.width === state.width &&
    p.rle.height === state.height
  ) {
    painter.restore(p.rle);
    try {
      await pushFeatures();
    } catch (err) {
      startupNotes.push(`The saved features were ignored: ${err.message}.`);
      painter.clear();
    }
  }
  persistFeatures();
  updateFeatureCount();
}
// Settings files carry the feature map too ("features": {width, height, runs}).
function settingsFileText() {
  const obj = JSON.parse(serialiseSettings(state, abstractMode.getValues()));
  const snap = painter.snapshot();
  if (snap) obj.features = { width: snap.width, height: snap.height, runs: snap.runs };
  return JSON.stringify(obj);
}
// undefined when the file has none; throws when it is malformed.
function featuresFromSettings(text) {
  const obj = JSON.parse(text);
  return obj.features === undefined ? undefined : checkRle(obj.features);
}
async function importFeatures(rle) {
  if (rle.width !== state.width || rle.height !== state.height) return;
  painter.restore(rle);
  await pushFeatures();
  persistFeatures();
  updateFeatureCount();
}
function previousFeatures(prev) {
  if (!('features' in prev)) return;
  painter.reset(prev.width, prev.height);
  painter.restore(prev.features);
  delete prev.features;
  persistFeatures({ name: prev.photo?.name ?? '', width: prev.width, height: prev.height });
  updateFeatureCount();
}
// The photo in IndexedDB is the last one whose segmentation finished.
let storedPhoto = null;
function adoptPhoto() {
  if (state.photo && state.photo !== storedPhoto) {
    storedPhoto = state.photo;
    savePhoto(state.photo);
  }
}
async function openStoredPhoto() {
  const seq = ++openSeq;
  let rec;
  try {
    rec = await loadPhoto();
  } catch (err) {
    startupNotes.push(`The stored photo was ignored (${err.message}); showing the sample.`);
    return seq !== openSeq; // the user opened a photo meanwhile: no sample
  }
  if (seq !== openSeq) return true;
  if (!rec) return false;
  if (rec.kind === 'bytes') {
    if (await openBytes(rec.bytes, rec.name, true)) return true;
  } else {
    try {
      const loaded = await call('setImage', {
        pixels: rec.pixels.slice(0),
        width: rec.width,
        height: rec.height,
      });
      state.photo = storedPhoto = rec;
      await afterLoad(loaded, rec.name);
      return true;
    } catch {
      /* fall through to the sample */
    }
  }
  startupNotes.push(`The stored photo ${rec.name} could not be opened; showing the sample.`);
  return false;
}
function showStartupNotes() {
  if (startupNotes.length) showError(startupNotes.splice(0).join(' '));
}

// Feature controls.
SWATCHES.forEach((colour, i) => {
  const b = document.createElement('button');
  b.type = 'button';
  b.className = 'feature-swatch';
  b.dataset.feature = String(i + 1);
  b.style.setProperty('--swatch', colour);
  b.setAttribute('aria-label', `Feature ${i + 1}`);
  b.setAttribute('aria-pressed', i === 0 ? 'true' : 'false');
  b.addEventListener('click', () => {
    painter.setBrush(i + 1);
    painter.setEraser(false);
    $('eraser').checked = false;
    for (const o of document.querySelectorAll('.feature-swatch'))
      o.setAttribute('aria-pressed', o === b ? 'true' : 'false');
  });
  $('feature-swatches').append(b);
});
$('paint-mode').addEventListener('change', (e) => {
  painter.setActive(e.target.checked);
  document.body.classList.toggle('painting', e.target.checked);
});
$('eraser').addEventListener('change', (e) => painter.setEraser(e.target.checked));
// The brush size is in the picture's (working copy's) pixels; the painter
// paints the photo-sized map, so it gets the radius in photo pixels.
function applyBrushRadius() {
  const scale = state.workingWidth ? state.width / state.workingWidth : 1;
  painter.setRadius(Number($('brush-size').value) * scale);
}
$('brush-size').addEventListener('input', applyBrushRadius);
applyBrushRadius();
$('show-features').addEventListener('change', (e) => painter.setVisible(e.target.checked));
$('clear-features').addEventListener('click', async () => {
  if (!painter.hasFeatures()) return;
  timeline.record();
  painter.clear();
  await featuresChanged();
});
$('feature-file').addEventListener('change', async (e) => {
  const f = e.target.files[0];
  e.target.value = '';
  if (!f || !state.width) return;
  try {
    const bytes = await f.arrayBuffer();
    const before = timeline.capture();
    const r = await call('loadFeatures', { bytes }, [bytes]);
    timeline.record(before);
    painter.setMap(new Int32Array(r.values), r.width, r.height);
    if (r.warning) showNotice(`${f.name}: ${r.warning}`);
  } catch (err) {
    if (!isCancelled(err)) showError(`${f.name}: ${err.message}; the features are unchanged.`);
    return;
  }
  clearError();
  persistFeatures();
  updateFeatureCount();
  await segment();
});

// Undo/redo (history.js): snapshots of {values, fixes, features, assignment}.
function captureState() {
  const snap = {
    photo: state.photo,
    values: { ...state.values },
    fixes: state.fixes.map((f) => ({ ...f })),
    features: painter.snapshot(),
  };
  return call('snapshot', {}).then(
    (r) => ({ ...snap, assignment: r.assignment }),
    () => ({ ...snap, assignment: null }),
  );
}
async function restoreState(s) {
  if (!s || s.photo !== state.photo) return;
  clearTimeout(featureTimer);
  featureTimer = null;
  const diff = {};
  let resegment = false;
  for (const name of new Set([...Object.keys(state.values), ...Object.keys(s.values)])) {
    const c = controls.get(name);
    if (!c) continue;
    const want = enumText(c.spec, name in s.values ? s.values[name] : c.spec.default);
    const have = enumText(c.spec, name in state.values ? state.values[name] : c.spec.default);
    if (want === have) continue;
    diff[name] = want;
    if (resegments(c.spec)) resegment = true;
  }
  const featuresDiffer = s.features !== painter.snapshot();
  // The worker keeps the assignment buffer of a snapshot: send a copy.
  const fields = {
    values: diff,
    fixes: s.fixes,
    resegment: resegment || featuresDiffer,
    assignment: s.assignment ? s.assignment.slice(0) : null,
  };
  if (featuresDiffer) {
    fields.features = s.features
      ? { values: decodeRle(s.features).buffer, width: s.features.width, height: s.features.height }
      : null;
  }
  if (fields.resegment) chart.reset();
  const r = await call('restore', fields);
  state.values = { ...s.values };
  setControls(diff);
  state.fixes = s.fixes.map((f) => ({ ...f }));
  drawMarks();
  updateFixCount();
  if (featuresDiffer) painter.restore(s.features);
  updateFeatureCount();
  document.body.dataset.regions = r.regions;
  clearError();
  persist();
  persistFeatures();
  document.body.dataset.restores = String(Number(document.body.dataset.restores || 0) + 1);
}
const timeline = createHistory({
  capture: captureState,
  restore: restoreState,
  limit: 50,
  onChange: () => {
    $('undo').disabled = !timeline.canUndo();
    $('redo').disabled = !timeline.canRedo();
    document.body.dataset.undoDepth = String(timeline.depth());
  },
});
function runHistory(kind) {
  timeline[kind]().then(
    (done) => {
      if (done) status(kind === 'undo' ? 'Undone.' : 'Redone.');
    },
    (err) => !isCancelled(err) && showError(`${kind} failed: ${err.message}`),
  );
}
$('undo').addEventListener('click', () => runHistory('undo'));
$('redo').addEventListener('click', () => runHistory('redo'));
document.addEventListener('keydown', (ev) => {
  if (!(ev.ctrlKey || ev.metaKey) || ev.altKey) return;
  const k = ev.key.toLowerCase();
  if (k !== 'z' && k !== 'y') return;
  const t = ev.target;
  if (
    t &&
    (t.tagName === 'TEXTAREA' ||
      (t.tagName === 'INPUT' && ['text', 'search', 'url', 'email'].includes(t.type)))
  )
    return;
  ev.preventDefault();
  runHistory(k === 'y' || ev.shiftKey ? 'redo' : 'undo');
});

// Diagnostics for tests: make the engine trap, as a crash would.
window.wholetoneSelfTest = () => call('selfTest', { kind: 'trap' }).catch(() => {});
