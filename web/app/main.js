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
import { createFeaturePainter, SWATCHES, checkRle, decodeRle, colourOf } from './features.js';
import { createHistory } from './history.js';
import { savePhoto, loadPhoto, saveOpening, loadOpening, forgetOpening } from './photo-store.js';

const $ = (id) => document.getElementById(id);
const view = $('view'),
  marks = $('marks');

const state = {
  photo: null, // {kind: 'bytes', bytes, name} | {kind: 'pixels', pixels, width, height, name}
  values: {}, // parameters the user changed: {name: value}
  fixes: [], // [{x, y, value}]
  featureFixes: [], // [{feature, value}]: every region of a feature pinned (issue 17)
  featureIds: [], // the feature map's ids, as the engine has them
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
// A whole number with thousands separators ("12,000,000"), as
// toLocaleString('en') writes it, without its first call's cost (about 30 ms
// of ICU set-up on the main thread, on the first picture's path).
const grouped = (n) => String(Math.round(n)).replace(/\B(?=(\d{3})+(?!\d))/g, ',');
const ADVANCED_KEY = 'wholetone-advanced'; // the "Advanced" disclosure open or shut
// Started at once, while the worker and its wasm start (issue 20: the first
// picture under a second): the stored photo (IndexedDB) and the sample.
performance.mark('wt:main');
const early = {
  stored: loadPhoto().then(
    (rec) => (performance.mark('wt:stored-read'), rec),
    (err) => ({ error: err }),
  ),
  opening: loadOpening(), // a file that was still being opened when the page closed
  sample: null,
};
early.sample = {
  url: $('sample').value,
  bytes: fetchBytes($('sample').value).then((b) => (performance.mark('wt:sample-fetched'), b)),
};
early.sample.bytes.catch(() => {}); // reported when used
async function fetchBytes(url) {
  const res = await fetch(url);
  if (!res.ok) throw new Error(`HTTP ${res.status}`);
  return res.arrayBuffer();
}
let pendingFixes = null; // fixes from saved settings, applied once their photo is segmented
let pendingFeatureFixes = null; // fixes by feature from saved settings or a link, likewise

// What the saved settings say of the photo (its name and size, its fixes and
// fixes by feature) belongs to the adopted photo, the one IndexedDB holds
// (adoptPhoto). Only while the photo on screen is settled (adopted, its saved
// fixes applied) is `state` that photo's truth; while a new photo is being
// opened, or the saved one is not open (not yet, or its opening was
// cancelled), the part saved before is kept, so a reload finds the stored
// photo with its own fixes (issue 21: nothing lost).
let settled = false;
let savedBound = { photo: null, width: 0, height: 0, fixes: [], featureFixes: [] };
function boundPart() {
  if (settled)
    savedBound = {
      photo: state.photo ? { name: state.photo.name } : null,
      width: state.width,
      height: state.height,
      fixes: state.fixes,
      featureFixes: state.featureFixes,
    };
  return savedBound;
}
// A user's cancel of the saved photo's opening holds it: the next reload
// offers it instead of opening it again (issue 21: a reload never restarts
// a run the user cancelled).
const HELD_KEY = 'wholetone-photo-held';
function holdSavedPhoto(held) {
  try {
    if (held) localStorage.setItem(HELD_KEY, '1');
    else localStorage.removeItem(HELD_KEY);
  } catch {
    /* storage disabled */
  }
}

// shown: values on screen that the engine has not answered yet (issue 21:
// saved as shown, not when a long call lets the engine answer); so are the
// values sent and not yet answered (inFlight, applyValues) and those still
// waiting to be sent (segBatch, sendBatch), which any other save meanwhile
// must not drop (found by the random-interaction test).
// Nothing is saved until the start-up has read what was saved before (the
// abstraction mode restoring itself while the controls are built would
// otherwise save the defaults over it: found by the random-interaction test).
let persistReady = false;
const inFlight = {}; // name -> value sent by applyValues, not answered yet
// An undo/redo (every value) or "keep the last settings" (the segmentation
// values) replaced values: answers to them sent before are stale.
const nameEpoch = {};
const bumpEpoch = (name) => {
  nameEpoch[name] = (nameEpoch[name] || 0) + 1;
  delete inFlight[name];
};
function persist(shown = null) {
  if (!persistReady) return;
  try {
    const abstractValues = abstractMode ? abstractMode.getValues() : null;
    // Everything shown: applied, sent, or waiting (a segmentation's debounce,
    // the next animation frame's batch).
    const values = { ...state.values, ...inFlight, ...segBatch, ...sendBatch, ...(shown || {}) };
    const saved = { ...boundPart(), values };
    localStorage.setItem(STORAGE_KEY, serialiseSettings(saved, abstractValues));
    history.replaceState(null, '', hashFromValues(saved.values, abstractValues, saved.featureFixes));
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
let asking = null; // {resolve} while the long-segmentation question is on screen
const status = (t) => {
  $('status').textContent = t;
};
// The loading state over the picture: a photo being opened covers the
// previous one until its own first picture is drawn (or it is refused).
function showLoading(text) {
  $('loading-text').textContent = text;
  $('loading').hidden = false;
  document.body.dataset.loading = '1';
}
function hideLoading() {
  $('loading').hidden = true;
  delete document.body.dataset.loading;
}
const count = (name) => {
  document.body.dataset[name] = String(Number(document.body.dataset[name] || 0) + 1);
};

// ---- the engine ------------------------------------------------------------
// After a crash the client starts a new worker by itself (respawn), and
// onReady restores photo, parameters, segmentation and fixes in it.
const engine = createEngineClient({
  workerUrl: new URL('../worker/worker.js', import.meta.url),
  // The worker boot.js started while the modules loaded, the first time; new ones after.
  createWorker: (url) => window.wholetoneBoot?.take(url) || new Worker(url),
  respawn: true,
  onReady: (info, restart) => (restart ? restoreEngine(restart) : startStudio(info)),
  onProgress,
  onSegmentProgress,
  onFrame: drawFrame,
  onAbstractProgress: (msg) =>
    document.dispatchEvent(new CustomEvent('wholetone:abstract-progress', { detail: msg })),
  onAbstractPicture: (msg) =>
    document.dispatchEvent(new CustomEvent('wholetone:abstract-picture', { detail: msg })),
  onError: (err) => showError(`The optimiser stopped: ${err.message}`),
  onCrash: (err) => {
    if (engine.alive) {
      holdCalls(); // the new worker gets the photo back first (restoreEngine)
      return showError(`${err.message}; restarting it and restoring your work…`);
    }
    releaseCalls(); // nothing will restore: they reject, as the engine is gone
    status('The engine could not start.');
    hideLoading();
    showError(`${err.message}. Reload the page to try again.`);
  },
});
// Every request goes through here. While a new worker is given back the
// photo, parameters and fixes (restoreEngine, after a Cancel or a crash),
// the page's other requests wait for that to end: sent at once, they would
// reach a worker without the photo ("no photo loaded") or have their values
// overwritten by the restore's (found by the random-interaction test: an
// undo during a long segmentation, then Cancel). restoreEngine's own
// requests use rawCall.
let callsHeld = null; // {promise, release} from the old worker's end until restoreEngine's
let workerGen = 0; // counts workers replaced: only the newest one's restore releases the calls
function holdCalls() {
  ++workerGen;
  if (callsHeld) return;
  let release;
  const promise = new Promise((r) => (release = r));
  callsHeld = { promise, release };
}
function releaseCalls() {
  const held = callsHeld;
  callsHeld = null;
  if (held) held.release();
}
// Resolves once no new worker is being restored (at once when none is).
async function restored() {
  while (callsHeld) await callsHeld.promise;
}
function call(type, fields, transfer) {
  if (callsHeld) return callsHeld.promise.then(() => call(type, fields, transfer));
  return rawCall(type, fields, transfer);
}
// Long requests show Cancel, and finished segmentations are counted
// (document.body.dataset.segmentations, for tests).
function rawCall(type, fields, transfer) {
  const promise = engine.call(type, fields, transfer);
  // (an undo or redo that segments again is as long as a segmentation)
  if (LONG_CALLS.has(type) || (type === 'restore' && fields.resegment)) watchLongCall(promise, type);
  if (type === 'segment' || (type === 'restore' && fields.resegment))
    promise.then(
      () => count('segmentations'),
      () => {},
    );
  return promise;
}

// A first visit (no saved settings, features or photo, no settings in the
// link) opens the sample with the defaults: its decoding and segmentation
// are sent as soon as its bytes are here, before the engine is even up (the
// worker keeps requests until then), so they run right after the wasm
// starts instead of after the page has built its controls. openUrl and
// segment() take these replies instead of asking again.
early.headStart = (async () => {
  try {
    if (localStorage.getItem(STORAGE_KEY) || localStorage.getItem('wholetone-features')) return null;
  } catch {
    return null;
  }
  if (/^#settings=/.test(location.hash)) return null;
  // Not waiting for IndexedDB (on a new profile it answers after 150-250 ms,
  // often after the engine is up): a stored photo without saved settings
  // happens only where localStorage failed to save, and then the stored
  // photo simply opens after the sample's head start.
  if (!early.sample) return null;
  const { url } = early.sample;
  const bytes = await early.sample.bytes;
  if (openSeq !== 0) return null;
  performance.mark('wt:head-start');
  const load = call('load', { bytes: bytes.slice(0) });
  const seg = call('segment', {});
  load.catch(() => {});
  seg.catch(() => {});
  return { url, bytes, load, segment: seg };
})().catch(() => null);
let headStartSegment = null; // the head start's segment reply, for segment()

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
let longCalls = new Map(), // promises of long calls in flight -> {type, t0}
  cancelTimer = null;
function watchLongCall(promise, type) {
  if (longCalls.size === 0)
    cancelTimer = setTimeout(() => {
      $('cancel').hidden = false;
    }, 250);
  longCalls.set(promise, { type, t0: performance.now() });
  const done = () => {
    if (longCalls.delete(promise) && longCalls.size === 0) {
      clearTimeout(cancelTimer);
      $('cancel').hidden = true;
    }
  };
  promise.then(done, done);
}
// What a long call in flight is doing, in words (null when none is).
function busyWith() {
  const types = engine.inFlight();
  if (types.includes('load') || types.includes('setImage')) return 'the photo being opened';
  if (types.includes('segment') || (types.includes('restore') && restoreResegments))
    return 'the segmentation';
  if (types.includes('export') || types.includes('exportAbstraction')) return 'the export';
  return null;
}
let restoreResegments = false; // an undo/redo in flight segments again
// An action asked for while a long call runs waits for it in the worker's
// queue: the page says so (issue 21: nothing waits silently), and the action
// says when it is done.
function sayQueued(action) {
  const what = busyWith();
  if (what) status(`${action} will run when ${what} is finished…`);
  return Boolean(what);
}
// Nothing is open (a cancelled first opening): actions say so instead of
// asking the engine.
function needPhoto(action) {
  if (state.photo) return true;
  status(`Open a photo first: there is nothing to ${action}.`);
  return false;
}
// A newly opened photo replaces the previous one (and its fixes) only once
// its segmentation has finished; until then Cancel goes back to it.
function keepPrevious() {
  settled = false;
  if (!state.previous)
    state.previous = {
      photo: state.photo,
      fixes: state.fixes,
      featureFixes: state.featureFixes,
      featureIds: state.featureIds,
      width: state.width,
      height: state.height,
      workingWidth: state.workingWidth,
      workingHeight: state.workingHeight,
    };
}
function cancelWork() {
  if (asking) answerLong('cancelled'); // a question about work being cancelled goes too
  const segmenting = engine.inFlight().includes('segment') || restoreResegments;
  const cancelledOpen = opening; // a photo being opened, if any
  opening = null;
  approvedSeg = null; // a long segmentation cancelled is asked for again
  stopWorker();
  if (cancelledOpen) {
    ++openSeq; // its reply, if one was on its way, is not taken
    if (!cancelledOpen.saved) rememberOpening(null);
  }
  // Back to the segmentation settings that last finished (the others are kept).
  if (segmenting && state.segmentedWith) showSegValues(lastWorkingSegValues());
  if (state.previous && state.previous.photo) {
    previousFeatures(state.previous);
    Object.assign(state, state.previous);
    state.previous = null;
    settled = true; // the previous photo was adopted
    painter.setOverlaySize(state.workingWidth, state.workingHeight);
    applyBrushRadius();
    drawMarks();
    updateFixCount();
  } else if (!state.photo || !settled) {
    // Nothing to go back to: the first photo of this page (the saved one
    // after a reload, or the very first) was being opened. No photo is
    // open now; what is stored (the photo, its fixes, features and fixes by
    // feature) stays as it was, and the photo is offered again.
    const rec = cancelledOpen?.record || (state.photo && state.photo === storedPhoto ? storedPhoto : null);
    noPhoto();
    if (rec && (cancelledOpen?.saved || rec === storedPhoto)) holdSavedPhoto(true);
    if (rec) offerReopen(rec, `Opening ${rec.name} was cancelled${keptText(rec)}.`);
    hideLoading();
    status('Cancelled: no photo is open.');
    count('cancels');
    return;
  }
  hideLoading();
  status('Cancelled; restoring the previous state…');
  count('cancels');
}
// Replaces the worker at once (its calls in flight reject as cancelled).
function stopWorker() {
  if (!skipRestore) holdCalls(); // restoreEngine gives the new worker the photo first
  longCalls = new Map();
  clearTimeout(cancelTimer);
  $('cancel').hidden = true;
  engine.cancel();
}
// A new request that supersedes a long call replaces it at once instead of
// waiting behind it (issue 21: nothing waits silently): a new photo, or a
// new segmentation, while the engine has been busy for over a second (a
// shorter call ends sooner than a new worker starts). The new worker is not
// restored: the photo's opening (or restoreEngine, with the new values)
// gives it what it needs.
const SUPERSEDE_AFTER_MS = 1000;
// How long the oldest long call has run, if every long call in flight is
// one of types (an export is never dropped for a newer request).
function supersedable(types) {
  let ms = 0;
  for (const c of longCalls.values()) {
    if (!types.includes(c.type)) return 0;
    ms = Math.max(ms, performance.now() - c.t0);
  }
  return ms;
}
let skipRestore = false; // the next worker gets a new photo, not the old state
let quietRestore = false; // the next restore is a segmentation's replacement: nothing to announce
function supersedeForPhoto() {
  if (supersedable(['load', 'setImage', 'segment']) < SUPERSEDE_AFTER_MS) return false;
  skipRestore = true;
  clearNotice();
  stopWorker();
  call('setParams', { values: state.values }).catch(() => {});
  count('supersedes');
  return true;
}
// No photo open (a cancelled first opening): the engine gets none either.
function noPhoto() {
  state.previous = null;
  state.photo = null;
  state.fixes = [];
  state.featureFixes = [];
  state.featureIds = [];
  state.width = state.height = state.workingWidth = state.workingHeight = 0;
  settled = false;
  pendingFeatures = readStoredFeatures(); // consumed when the photo was decoded: kept for it
  if (savedBound.photo)
    pendingFixes = {
      fixes: savedBound.fixes,
      photo: { ...savedBound.photo, width: savedBound.width, height: savedBound.height },
    };
  if (savedBound.featureFixes.length) pendingFeatureFixes = savedBound.featureFixes;
  painter.reset(0, 0); // first: with no size, the overlay is not redrawn at the photo's size
  painter.setOverlaySize(0, 0);
  timeline.clear();
  view.getContext('2d').clearRect(0, 0, view.width, view.height);
  drawMarks();
  renderFeatureFixes();
  updateFixCount();
  updateFeatureCount();
  document.body.dataset.state = 'empty';
}
// ", with its 2 fixed regions (kept)": what the saved settings hold for rec.
function keptText(rec) {
  const b = savedBound;
  if (!b.photo || b.photo.name !== rec.name) return '';
  const n = b.fixes.length + b.featureFixes.length;
  return n ? `; its ${n} fix${n === 1 ? '' : 'es'} and your settings are kept` : '; your settings are kept';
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
  const limits = details($('photo-controls'), 'Decoding limits');
  shown.filter(nextPhoto).forEach((s) => add(limits, s));
  // Segmentation: the segmenter, each segmenter's own parameters (shown while
  // it is chosen), then the rest that re-segments.
  const seg = $('segment-controls');
  const method = shown.find((s) => s.name === 'method');
  add(seg, method);
  shown.filter((s) => s.methods.length > 0).forEach((s) => add(seg, s));
  shown
    .filter((s) => resegments(s) && s.methods.length === 0 && s !== method && s.group !== 'working')
    .forEach((s) => add(seg, s));
  // Style, optimiser, post-processing, vector options.
  shown.filter((s) => s.group === 'energy').forEach((s) => add($('energy-controls'), s));
  const anneal = $('anneal-controls');
  const basic = ['subgraph', 'seed'];
  const annealMore = details(anneal, 'More optimiser settings');
  for (const s of shown.filter((p) => p.group === 'anneal')) {
    if (basic.includes(s.name)) add(anneal, s, anneal.querySelector('.buttons'));
    else add(annealMore, s);
  }
  shown.filter((s) => s.group === 'post').forEach((s) => add($('post-controls'), s));
  const connectSummary = $('connect-summary');
  shown.filter((s) => s.group === 'connect').forEach((s) => add($('connect-controls'), s, connectSummary));
  shown.filter((s) => s.group === 'trace').forEach((s) => add($('trace-controls'), s));
  for (const p of specs.presets) $('preset').append(new Option(p.name, p.name));
  showMethodParams();
}
// The "Advanced" disclosure (segmentation) keeps its state in this browser.
{
  const adv = $('advanced');
  try {
    adv.open = localStorage.getItem(ADVANCED_KEY) === 'open';
  } catch {
    /* storage disabled: shut */
  }
  adv.addEventListener('toggle', () => {
    try {
      localStorage.setItem(ADVANCED_KEY, adv.open ? 'open' : 'shut');
    } catch {
      /* storage disabled */
    }
  });
}

// ---- no silent controls (issue 20) ------------------------------------------------
// A change either alters the picture or its control says why not, in its
// .why line: at once when the page knows the change cannot show (no
// features yet, clean-up switched off, a downloads-only or next-photo
// setting), otherwise once the run it started has finished with the same
// picture as before.
const current = (name) => {
  const c = controls.get(name);
  return Number(enumText(c.spec, name in state.values ? state.values[name] : defaultValue(c.spec)));
};
// "Hold together" on (connect black or white)?
const connectOn = () => {
  const c = controls.get('connect');
  return (
    !!c &&
    enumText(c.spec, 'connect' in state.values ? state.values.connect : defaultValue(c.spec)) !== 'none'
  );
};
function clearWhys() {
  for (const el of document.querySelectorAll('.param .why')) el.textContent = '';
  pendingExplain = null;
}
function say(name, text) {
  const el = controls.get(name)?.element.querySelector('.why');
  if (el) el.textContent = text;
}
// Why a change cannot alter the picture right now; '' when it can.
function cannotShow(spec) {
  const name = spec.name;
  if (name === 'physical-width' && connectOn() && current('bridge-mm') > 0) return ''; // sets the bridges' width
  if (spec.apply === 'export')
    return 'Changes only the downloads (the SVG and the full-size PNG); the picture on screen stays as it is.';
  if (spec.apply === 'load') return 'Applies to the next photo you open.';
  if (
    name === 'working-pixels' &&
    state.width &&
    current(name) !== 0 &&
    current(name) >= state.width * state.height
  )
    return `No effect on this photo: it has only ${grouped(state.width * state.height)} pixels, so it is optimised at full size.`;
  if ((name === 'w-group' || name === 'p') && !painter.hasFeatures())
    return 'No effect until there are features: paint some (Features) or load a label image.';
  if (
    (name === 'area-threshold' || name === 'edge-threshold') &&
    current('open') === 0 &&
    current('close') === 0
  )
    return 'No effect while "Remove black specks" and "Fill white holes" are both 0.';
  if (name === 'line-width' && current('edge-lines') >= 1)
    return 'No effect while "Outline edges" is 1 (no lines).';
  if (['frame', 'bridge-width', 'bridge-mm'].includes(name) && !connectOn())
    return 'No effect while "Hold together" is none.';
  if (name === 'bridge-mm' && current('physical-width') === 0)
    return 'No effect while "Width (mm)" (Vector and PNG options) is 0: there is no print size to measure millimetres in.';
  if (name === 'bridge-width' && connectOn() && current('bridge-mm') > 0 && current('physical-width') > 0)
    return 'No effect while "Bridge width (mm)" is set: the bridges are measured in millimetres.';
  if (name.startsWith('ms-edge-') && current('ms-synergy') === 0)
    return 'No effect while "Edge-guided mean shift" is off.';
  return '';
}
const SAME_PICTURE = {
  energy: 'Same picture: on this photo the other terms still outweigh this change; try a bigger step.',
  anneal: 'Same picture: this changes how the optimiser searches, and it found the same answer.',
  post: 'Same picture: no region of this photo is affected at this value.',
  segment: 'Same picture: the new regions came out black and white as before.',
};
let pendingExplain = null; // {names, before, armed} for the change in flight
function watchChange(names) {
  const unexplained = names.filter((n) => {
    const why = cannotShow(controls.get(n).spec);
    say(n, why);
    return !why;
  });
  if (unexplained.length === 0) return;
  if (pendingExplain && !pendingExplain.armed)
    pendingExplain.names = [...new Set([...pendingExplain.names, ...unexplained])];
  else pendingExplain = { names: unexplained, before: state.resultHash, armed: false };
}
// The engine has the change (its reply came): the next finished run shows its effect.
function armExplain() {
  if (pendingExplain) pendingExplain.armed = true;
}
let explainDue = false;
function explainPending() {
  explainDue = false;
  const pe = pendingExplain;
  if (!pe || !pe.armed) return;
  pendingExplain = null;
  const same = pe.before !== undefined && pe.before === state.resultHash;
  for (const n of pe.names) {
    const spec = controls.get(n).spec;
    const kind =
      spec.apply === 'segment'
        ? 'segment'
        : ['energy', 'anneal', 'post'].includes(spec.group)
          ? spec.group
          : spec.group === 'connect'
            ? 'post'
            : 'anneal';
    say(n, same ? SAME_PICTURE[kind] : '');
  }
  document.body.dataset.explained = String(Number(document.body.dataset.explained || 0) + 1);
}
// Target black area on its own: with the strength at 0 the target would do
// nothing, so moving it turns the strength on at 1, the weight the paper's
// Figure 9 uses with its targets (and the presets here), and says so.
function targetNeedsStrength(name, batch) {
  if (name !== 'target-area' || current('w-area') !== 0 || 'w-area' in batch) return false;
  controls.get('w-area').set(1);
  batch['w-area'] = 1;
  say(
    'w-area',
    'Turned on (1) because you moved "Target black area": at 0 the target has no effect. Set it back to 0 to ignore the target.',
  );
  return true;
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
let segTimer = null,
  segBatch = {}; // segmentation changes within the debounce: all of them, not the last
let gestureOpen = false; // a slider drag is one undo step
function onParamChange(name, value, committed) {
  const spec = controls.get(name).spec;
  // A "change" to the value in force, with nothing of this control waiting,
  // is no change: no undo step, no segmentation. A number box fires one
  // when it loses focus after a value was typed and already applied (found
  // by the random-interaction test: that late change, landing during an
  // undo, was kept in the segmentation's batch and applied after the step,
  // so the box showed the step's value and the engine had the other).
  if (
    committed &&
    !gestureOpen &&
    !(name in segBatch || name in sendBatch || name in inFlight) &&
    sameValue(spec, value, name in state.values ? state.values[name] : defaultValue(spec))
  )
    return;
  if (!gestureOpen) timeline.record();
  gestureOpen = !committed;
  if (name === 'method') showMethodParams();
  if (sendsAtOnce(spec)) {
    sendBatch[name] = value;
    targetNeedsStrength(name, sendBatch);
    if (committed) {
      watchChange([name]);
      // Saved as shown at once, not at the next animation frame's send (a
      // reload right after a change lost it: the long-settings test).
      persist();
    }
    if (!sendTimer) sendTimer = requestAnimationFrame(sendNow);
  } else if (committed && resegments(spec)) {
    clearTimeout(segTimer);
    segBatch[name] = value;
    watchChange([name]);
    persist(segBatch);
    segTimer = setTimeout(() => {
      const batch = segBatch;
      segBatch = {};
      applyAndSegment(batch);
    }, 200);
  } else if (committed && nextPhoto(spec)) {
    say(name, cannotShow(spec));
    applyForNextPhoto(spec, value);
  }
}
async function sendNow() {
  sendTimer = null;
  const batch = sendBatch;
  sendBatch = {};
  if (await applyValues(batch)) {
    document.body.dataset.lastChange = String(performance.now());
    armExplain();
  }
}
// setParams, all or nothing: on success the values become the state, on a
// refusal the controls go back and the engine's message is shown.
async function applyValues(batch) {
  const epochs = Object.fromEntries(Object.keys(batch).map((k) => [k, nameEpoch[k] || 0]));
  const stale = (k) => (nameEpoch[k] || 0) !== epochs[k];
  Object.assign(inFlight, batch);
  const answered = () => {
    for (const [k, v] of Object.entries(batch)) if (inFlight[k] === v) delete inFlight[k];
  };
  persist(); // as shown, before the engine (maybe busy) answers
  try {
    await call('setParams', { values: batch });
  } catch (err) {
    answered();
    const own = Object.fromEntries(Object.entries(batch).filter(([k]) => !stale(k)));
    if (!Object.keys(own).length) return false; // an undo/redo or a keep has set them since
    showError(err);
    revertControls(own);
    persist(); // refused: what is shown again
    return false;
  }
  answered();
  for (const [k, v] of Object.entries(batch)) if (!stale(k)) state.values[k] = v; // else the step's value stands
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
  if (state.photo && settled && supersedable(['segment']) >= SUPERSEDE_AFTER_MS) {
    // A long segmentation replaced at once by one with the new values: a
    // new worker, which restoreEngine gives the photo, these values and the
    // fixes (a value it refuses sends it back to the ones that last worked).
    Object.assign(state.values, batch);
    persist();
    quietRestore = true;
    stopWorker();
    count('supersedes');
    status('Segmenting again with the new settings…');
    document.body.dataset.state = 'segmenting';
    return;
  }
  if ((await applyValues(batch)) && state.photo) {
    await segment();
  }
}
async function applyForNextPhoto(spec, value) {
  if (await applyValues({ [spec.name]: value }))
    status(`${spec.label}: ${value}; it applies to the next photo you open.`);
}

// ---- photo, segmentation, frames ------------------------------------------------
// A photo being opened: {record, saved} from its bytes arriving until it is
// adopted (its segmentation finished), refused or cancelled. saved: it is
// the stored photo reopened (a reload), whose saved fixes wait for it.
let opening = null;
// The file being opened is kept in IndexedDB too, so a reload during its
// opening can offer it (null: forget it). Writes go in order.
let openingWrites = Promise.resolve();
function rememberOpening(rec) {
  openingWrites = openingWrites.then(() => (rec ? saveOpening(rec) : forgetOpening()));
}
// options: saved (the stored photo, reopened), head (the start-up's head
// start: its load and segment replies), remember (a file the user opened:
// offered after a reload during its opening).
async function openBytes(bytes, name, { saved = false, head = null, remember = false } = {}) {
  if (!head) supersedeForPhoto();
  if (asking) answerLong('superseded'); // the question was about the previous photo
  status(`Decoding ${name}…`);
  showLoading(`Opening ${name}…`);
  const record = { kind: 'bytes', bytes, name };
  const mine = (opening = { record, saved });
  if (remember) rememberOpening(record);
  try {
    performance.mark('wt:photo-read');
    const loaded = await (head ? head.load : call('load', { bytes: bytes.slice(0) }));
    if (head) headStartSegment = head.segment;
    performance.mark('wt:photo-decoded');
    keepPrevious();
    state.photo = record;
    if (saved) storedPhoto = state.photo;
    await afterLoad(loaded, name);
    return true;
  } catch (err) {
    if (isCancelled(err)) return 'cancelled';
    if (opening === mine) opening = null;
    if (remember) rememberOpening(null);
    hideLoading();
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
  state.featureFixes = []; // the engine drops them with the photo's features
  clearWhys();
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
  segment(`${name}: ${sizeText()}${turned}. `);
  // For the viewport and the abstraction: the working copy's pixels and size.
  const detail = { width: loaded.workingWidth, height: loaded.workingHeight, pixels: loaded.pixels };
  document.dispatchEvent(new CustomEvent('wholetone:photo', { detail }));
}
// ---- long segmentations (issue 21: no allowed setting hangs the page) -----
// Before each segmentation the engine estimates its time (segment/cost.h,
// request estimateSegment). One estimated above ASK_ABOVE_S is asked for
// first: run it (with progress and Cancel), or keep the settings that last
// worked. The estimate is the reference machine's native time, so it is
// scaled by what this page measured (segRate: measured / estimated, over
// the segmentations long enough to tell). A reload asks again: the answer
// is not saved, so a reload never starts a long run by itself.
const ASK_ABOVE_S = 10;
let segRate = 1.5; // wasm in a browser against the native reference, until measured
let estimated = null; // {seconds} of the segmentation about to run, scaled
let approvedSeg = null; // the segmentation settings the user said to run
let segmenting = null; // {what, t0} while a segmentation runs (its progress)
// The segmentation values in force, with `changed` over them (every
// control that re-segments), and the same as a key.
const segValuesWith = (changed = {}) =>
  Object.fromEntries(
    [...controls]
      .filter(([, c]) => resegments(c.spec))
      .map(([name, c]) => [
        name,
        name in changed ? changed[name] : name in state.values ? state.values[name] : c.spec.default,
      ]),
  );
const segValuesKey = (changed = {}) =>
  JSON.stringify(
    Object.entries(segValuesWith(changed)).map(([n, v]) => [n, enumText(controls.get(n).spec, v)]),
  );
// The long-segmentation question for these values (null: the ones in
// force; else the changed ones over them, estimated on a copy in the
// engine): 'run' when short or approved (an approval is kept for these
// settings, this photo and this working size), else the user's answer
// ('keep', or 'superseded' by a newer question or photo). estimate(seconds)
// gets the engine's estimate before anything is asked.
// via: the request function (restoreEngine passes rawCall, see call()).
async function askIfLong(values, via = call, estimate = () => {}) {
  const est = await via('estimateSegment', values ? { values } : {});
  estimate(est.seconds);
  const seconds = est.seconds * segRate;
  const key = `${segValuesKey(values || {})} ${state.photo?.name} ${est.cause}`;
  if (seconds <= ASK_ABOVE_S || approvedSeg === key) return 'run';
  const answer = await askLongSegmentation(seconds, est.cause);
  if (answer === 'run') approvedSeg = key;
  return answer;
}
// Before a segmentation with the values in force: true to run it; "keep"
// goes back to the settings that last worked and asks again for them.
async function mayRunSegmentation(via = call) {
  for (;;) {
    const answer = await askIfLong(null, via, (seconds) => (estimated = { seconds }));
    if (answer === 'run') return true;
    if (answer !== 'keep') return false;
    await keepLastSegmentation(via);
  }
}
function durationText(s) {
  if (s < 90) return `${Math.round(s)} seconds`;
  if (s < 5400) return `${Math.round(s / 60)} minutes`;
  return `${(s / 3600).toFixed(1)} hours`;
}
// An undo or redo that changes segmentation values: false when not approved
// ("keep" leaves the step undone: restoreState keeps the values in force).
async function mayRestoreSegmentation(values) {
  const answer = await askIfLong(values);
  // Not run: the page shows what the optimiser does again (its reports
  // were held back while the question was on screen).
  if (answer === 'keep' && lastProgress) showProgress(lastProgress);
  return answer === 'run';
}
function askLongSegmentation(seconds, cause) {
  if (asking) asking.resolve('superseded');
  asking = null;
  $('long-text').textContent =
    `This segmentation would take about ${durationText(seconds)} (${cause}). ` +
    'Run it, or keep the settings that last worked?';
  $('long-keep').textContent = state.segmentedWith ? 'Keep the last settings' : 'Use the default settings';
  $('long-offer').hidden = false;
  hideLoading();
  status(`Waiting for your answer: a segmentation of about ${durationText(seconds)}.`);
  document.body.dataset.state = 'asking';
  return new Promise((resolve) => {
    asking = { resolve };
  });
}
function answerLong(answer) {
  const a = asking;
  asking = null;
  $('long-offer').hidden = true;
  if (a) a.resolve(answer);
}
$('long-run').addEventListener('click', () => answerLong('run'));
$('long-keep').addEventListener('click', () => answerLong('keep'));
// The segmentation settings back to those that last finished (or the
// defaults when none has, e.g. long settings saved before a reload).
// Segmentation changes still waiting (the debounce) or on their way are
// kept out too: they would otherwise be applied after this and saved while
// the controls show the kept values (found by the random-interaction test).
async function keepLastSegmentation(via = call) {
  clearTimeout(segTimer);
  segBatch = {};
  for (const [name, c] of controls) if (resegments(c.spec)) bumpEpoch(name); // answers sent before: stale
  const batch = {};
  for (const [name, want] of Object.entries(lastWorkingSegValues())) {
    const c = controls.get(name);
    const have = name in state.values ? state.values[name] : c.spec.default;
    if (enumText(c.spec, want) !== enumText(c.spec, have) || !sameValue(c.spec, c.get(), want))
      batch[name] = want;
  }
  await via('setParams', { values: batch });
  showSegValues(batch);
}
// The segmentation values that last finished (state.segmentedWith; the
// defaults where it has none, or when nothing has finished yet).
function lastWorkingSegValues() {
  const out = {};
  for (const [name, c] of controls)
    if (resegments(c.spec))
      out[name] =
        state.segmentedWith && name in state.segmentedWith ? state.segmentedWith[name] : c.spec.default;
  return out;
}
// Segmentation values become the state and are shown and saved (a value
// equal to its default is kept as "not changed").
function showSegValues(values) {
  for (const [name, v] of Object.entries(values)) {
    const c = controls.get(name);
    if (enumText(c.spec, v) === enumText(c.spec, c.spec.default)) delete state.values[name];
    else state.values[name] = v;
    c.set(v);
  }
  showMethodParams();
  persist();
}
// A segmentation's progress: the status says how far it is and, once it
// can tell, how long is left.
function onSegmentProgress(msg) {
  if (!segmenting || asking) return; // (an undo's question stays the status)
  const pct = Math.round(msg.done * 100);
  const elapsed = (performance.now() - segmenting.t0) / 1000;
  const left = msg.done > 0.05 ? (elapsed * (1 - msg.done)) / msg.done : null;
  status(
    `${segmenting.what} … ${pct} %` + (left !== null && left > 5 ? `, about ${durationText(left)} left` : ''),
  );
  document.body.dataset.segmentProgress = String(pct);
}
function calibrate(ms) {
  const est = estimated;
  estimated = null;
  if (!est || !(est.seconds > 0.2) || !(ms > 0)) return;
  const rate = ms / 1000 / est.seconds;
  segRate = Math.min(10, Math.max(0.3, 0.5 * segRate + 0.5 * rate));
}
let segmentGen = 0; // the newest segment() call; an older one's question is dropped
async function segment(prefix = '') {
  const t0 = performance.now();
  const gen = ++segmentGen;
  if (asking) answerLong('superseded'); // its answer no longer applies: this one asks anew
  document.body.dataset.state = 'segmenting';
  const w = state.workingWidth || state.width,
    h = state.workingHeight || state.height;
  const what = `${prefix}Segmenting ${grouped(w)} × ${grouped(h)}`;
  status(`${what} …`);
  try {
    const head = headStartSegment;
    headStartSegment = null;
    if (!head && !(await mayRunSegmentation())) return; // a newer photo or question took over
    if (gen !== segmentGen) return; // a newer segmentation was asked for meanwhile
    if (!asking) {
      // (an undo's question asked meanwhile stays on screen and in the status)
      document.body.dataset.state = 'segmenting';
      status(`${what} …`);
    }
    chart.reset();
    segmenting = { what, t0: performance.now() };
    const r = await (head || call('segment', {})).finally(() => {
      segmenting = null;
    });
    calibrate(r.ms);
    // The fix points the engine kept: one per region of the new segmentation.
    if (r.fixes && r.fixes.length !== state.fixes.length) {
      state.fixes = r.fixes;
      updateFixCount();
    }
    performance.mark('wt:segmented');
    firstFrameDue = true;
    armExplain(); // a change that re-segmented: the run that starts now shows its effect
    state.workingWidth = r.workingWidth; // "working-pixels" may have changed
    state.workingHeight = r.workingHeight;
    drawMarks();
    applyBrushRadius();
    painter.setOverlaySize(r.workingWidth, r.workingHeight);
    const lanes = r.lanes > 1 ? `, grown in ${r.lanes} lanes` : '';
    document.body.dataset.segmentLanes = String(r.lanes || 1);
    // (an undo's question asked meanwhile stays the status)
    if (!asking) status(`Optimising ${grouped(r.regions)} regions…`);
    $('status-numbers').textContent =
      `${r.regions} regions, segmented in ${r.ms.toFixed(0)} ms${lanes}; ${sizeText()}.`;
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
    if (pendingFeatureFixes) {
      const list = pendingFeatureFixes;
      pendingFeatureFixes = null;
      const missing = [];
      for (const f of list)
        if (state.featureIds.includes(f.feature)) await fixFeature(f.feature, f.value, false);
        else missing.push(f.feature);
      if (missing.length)
        showNotice(
          `The saved fix of feature ${missing.join(', ')} is waiting: paint or load ${
            missing.length > 1 ? 'those features' : 'that feature'
          } (Features) and set it again.`,
        );
    }
    state.segmentedWith = Object.assign({}, state.values);
    failedRestores = 0; // this photo segments: worth restoring after a crash
    state.previous = null; // the new photo is adopted
    adoptPhoto();
    settle();
    document.body.dataset.regions = r.regions;
    document.body.dataset.segmentMs = (performance.now() - t0).toFixed(1);
    if (state.view !== 'result') await call('view', { view: state.view }).then(drawFrame);
  } catch (err) {
    if (isCancelled(err)) return;
    if (err && err.superseded) return; // a newer segmentation (regiongrowth in lanes) took over
    hideLoading();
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
  const pixels = new Uint8ClampedArray(msg.pixels);
  view.getContext('2d').putImageData(new ImageData(pixels, msg.width, msg.height), 0, 0);
  if ('connect' in msg) showConnect(msg.connect);
  if (firstFrameDue) {
    firstFrameDue = false;
    hideLoading();
  }
  if (msg.view === 'result') {
    state.resultHash = hashPixels(pixels);
    document.body.dataset.resultHash = state.resultHash;
    if (explainDue) explainPending();
    if (msg.fixed && fixClickAt) {
      // Click -> the fixed region drawn (the worker's frame right after the fix).
      document.body.dataset.fixLatency = (performance.now() - fixClickAt).toFixed(1);
      fixClickAt = 0;
    }
  }
  document.body.dataset.frames = String(Number(document.body.dataset.frames || 0) + 1);
  document.body.dataset.lastFrame = String(performance.now());
}
// What "Hold together" did to the picture on screen (the frame's `connect`,
// report.h): islands found, bridges laid, in words under the controls; the
// Islands view is offered while it is on.
function showConnect(c) {
  const n = (k, one, many) => `${grouped(k)} ${k === 1 ? one : many}`;
  let text = '';
  if (c) {
    const colour = c.colour === 'black' ? 'black' : 'white';
    text =
      c.islands === 0
        ? `All ${colour} is already one piece: no bridges needed.`
        : `${n(c.islands, 'island', 'islands')} of ${colour} found and joined by ${n(c.bridges, 'bridge', 'bridges')}, ${n(c.bridgeLength, 'pixel', 'pixels')} long in all` +
          (c.regionFlips > 0
            ? `, and ${n(c.regionFlips, 'small region', 'small regions')} turned ${colour}.`
            : '.');
    if (c.thinPixels > 0)
      text += ` ${n(c.thinPixels, 'pixel', 'pixels')} of ${colour} narrower than 2 pixels removed (too thin to cut).`;
  }
  $('connect-summary').textContent = text;
  $('islands-view').hidden = !c && state.view !== 'islands';
  document.body.dataset.connectIslands = c ? String(c.islands) : '';
  document.body.dataset.connectBridges = c ? String(c.bridges) : '';
  document.body.dataset.connectPieces = c ? String(c.pieces) : '';
  document.body.dataset.connectWidth = c ? String(c.bridgeWidth) : '';
}
// FNV-1a over every 4th byte of a frame: tells the page (and its tests)
// whether a change altered the picture.
function hashPixels(px) {
  let h = 0x811c9dc5;
  for (let i = 0; i < px.length; i += 4) h = Math.imul(h ^ (px[i] + 3 * px[i + 1]), 16777619);
  return (h >>> 0).toString(16);
}
let fixClickAt = 0; // performance.now() of the last click-to-fix, until its frame is drawn
let firstFrameDue = false; // the loading state goes when the new photo's first picture is drawn
// How far the run has cooled: the schedule goes from the starting
// temperature down to a ten-thousandth of it (threshold/schedule.h), so
// log10(T0 / T) / 4 is the share of the way, on the temperature's own scale.
function coolingShare(p) {
  const t0 = Number(state.values['initial-temperature'] ?? specOf('initial-temperature')?.default ?? 100);
  const share = Math.log10(t0 / Math.max(1e-300, p.temperature)) / 4;
  return Math.max(0, Math.min(0.99, share));
}
let lastProgress = null; // the optimiser's latest report (shown again after a question)
function onProgress(p) {
  chart.add(p);
  document.body.dataset.chartPoints = String(chart.length);
  lastProgress = p;
  showProgress(p);
  count('progress');
  if (p.done) explainDue = true; // once its frame is drawn (it follows the progress)
}
function showProgress(p) {
  // A report the optimiser sent before the engine took up a long call (a
  // photo, a segmentation) does not overwrite what the page says it is
  // doing: the status never says "Done" while the engine is busy.
  if (busyWith()) return;
  // Nor while the page asks about a long segmentation (an undo's, asked
  // while the optimiser finishes its run): the question stays the status.
  if (asking) return;
  const e = p.best;
  const phase = p.done
    ? 'converged'
    : p.running
      ? p.phase === 'polish'
        ? 'polishing'
        : 'annealing'
      : 'paused';
  const words = p.done
    ? 'Done'
    : !p.running
      ? 'Paused'
      : p.phase === 'polish'
        ? 'Optimising — final polish'
        : `Optimising — cooling ${Math.round(coolingShare(p) * 100)} %`;
  status(words + (hasWorkingCopy() ? ` (${sizeText()})` : ''));
  $('status-numbers').textContent =
    `Temperature ${p.temperature.toPrecision(3)} · energy ${e.total.toFixed(5)} (colour ${e.col.toFixed(3)}, ` +
    `area ${e.area.toFixed(3)}, edges ${e.alike.toFixed(3)}, similar ${e.opp.toFixed(3)}, features ${e.group.toFixed(3)})` +
    ` · ${p.steps} steps · ${phase}` +
    (p.run ? ` · run ${p.run + 1}` : '');
  document.body.dataset.state = p.done ? 'done' : p.running ? 'running' : 'paused';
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
  if (document.activeElement === view && state.width) {
    // The keyboard's cross-hair (see the picture's keydown handler).
    const p = cursorPoint();
    const cx = (p.x + 0.5) * sx,
      cy = (p.y + 0.5) * sy,
      arm = rad * 3;
    ctx.lineWidth = Math.max(1, rad / 2);
    for (const [colour, width] of [
      ['#fff', ctx.lineWidth * 3],
      ['#1f4fd1', ctx.lineWidth],
    ]) {
      ctx.strokeStyle = colour;
      ctx.lineWidth = width;
      ctx.beginPath();
      ctx.moveTo(cx - arm, cy);
      ctx.lineTo(cx + arm, cy);
      ctx.moveTo(cx, cy - arm);
      ctx.lineTo(cx, cy + arm);
      ctx.stroke();
    }
  }
}
function updateFixCount() {
  const n = state.fixes.length;
  const byFeature = state.featureFixes.map((f) => `feature ${f.feature} ${f.value}`).join(', ');
  $('fix-count').textContent =
    (n ? `${n} fixed region${n > 1 ? 's' : ''} (marked with red rings).` : 'No fixed regions.') +
    (byFeature ? ` Fixed by feature: ${byFeature}.` : '');
  document.body.dataset.featureFixes = JSON.stringify(state.featureFixes);
  document.body.dataset.photo = state.photo?.name ?? ''; // for tests: the photo shown
}
// Fixing by feature (issue 17; the paper's fixed foreground): every region of
// the feature keeps the colour, through re-segmentations too. record: an
// undo step (not when settings are being applied).
async function fixFeature(feature, value, record = true) {
  try {
    if (record) timeline.record();
    const r = await call('fixFeature', { feature, value });
    state.featureFixes = r.featureFixes.map((f) => ({ feature: f.feature, value: f.value }));
    clearError();
    persist();
  } catch (err) {
    showError(err);
  }
  renderFeatureFixes();
  updateFixCount();
}
// One row per feature: its colour, its id, and Free / Black / White.
const MAX_FEATURE_ROWS = 64;
function renderFeatureFixes() {
  const box = $('feature-fixes');
  box.replaceChildren();
  const ids = state.featureIds.slice(0, MAX_FEATURE_ROWS);
  $('feature-fix-help').hidden = ids.length === 0;
  for (const id of ids) {
    const row = document.createElement('div');
    row.className = 'feature-fix';
    const swatch = document.createElement('span');
    swatch.className = 'feature-fix-swatch';
    swatch.style.setProperty('--swatch', `rgb(${colourOf(id).join(', ')})`);
    const label = document.createElement('label');
    label.htmlFor = `feature-fix-${id}`;
    label.textContent = `Feature ${id}`;
    const select = document.createElement('select');
    select.id = `feature-fix-${id}`;
    select.dataset.feature = String(id);
    for (const [v, text] of [
      ['free', 'Free'],
      ['black', 'Black'],
      ['white', 'White'],
    ]) {
      const o = document.createElement('option');
      o.value = v;
      o.textContent = text;
      select.append(o);
    }
    select.value = state.featureFixes.find((f) => f.feature === id)?.value || 'free';
    select.addEventListener('change', () => fixFeature(id, select.value));
    row.append(swatch, label, select);
    box.append(row);
  }
  if (state.featureIds.length > MAX_FEATURE_ROWS) {
    const more = document.createElement('p');
    more.className = 'hint';
    more.textContent = `${state.featureIds.length - MAX_FEATURE_ROWS} more features (fix them with a settings file).`;
    box.append(more);
  }
}

// ---- wiring -------------------------------------------------------------------------
// The first worker is up: build the controls from its registry, apply the
// saved settings and open the stored photo (or the sample).
async function startStudio(info) {
  performance.mark('wt:engine-ready'); // the start-up's stages, for scripts/bench/web.mjs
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
    if (stored && stored.photo)
      savedBound = {
        photo: { name: stored.photo.name },
        width: stored.photo.width,
        height: stored.photo.height,
        fixes: stored.fixes,
        featureFixes: stored.featureFixes,
      };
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
  ) {
    if (stored) pendingFixes = { fixes: stored.fixes, photo: stored.photo };
    if (chosen.featureFixes.length) pendingFeatureFixes = chosen.featureFixes;
  }
  persistReady = true; // what was saved is applied (or refused, with a message): save from now on
  pendingFeatures = readStoredFeatures();
  const offered = offerUnfinishedOpening(); // shown while the saved photo opens
  if (await early.headStart) {
    // A first visit (no saved settings): the sample's decoding and
    // segmentation are in the engine already, so it opens at once, without
    // waiting for IndexedDB (on a new profile its answer often comes after
    // the engine is up, issue 20). A stored photo there all the same (kept
    // where localStorage could not save) opens after it, unless the user
    // has opened something meanwhile.
    await openUrl($('sample').value);
    const seq = openSeq;
    if ((await early.stored) && seq === openSeq) await openStoredPhoto();
  } else if (!(await openStoredPhoto())) await openUrl($('sample').value);
  await offered;
  showStartupNotes();
}
// A new worker after a crash or a cancel: restore photo, parameters,
// segmentation and fixes (state holds what last worked).
// A photo that crashes the engine every time would restart it forever: after
// two restores in a row that failed, the new engine is left empty.
let failedRestores = 0;
let alsoCancelled = null; // "Undo was cancelled.": said again with what is back
async function restoreEngine(restart = { reason: 'crash' }) {
  const gen = workerGen;
  try {
    await restoreEngineNow(restart);
  } finally {
    // The requests that waited go to the restored worker, in order (unless a
    // newer worker replaced it meanwhile: its restore releases them).
    if (gen === workerGen) releaseCalls();
  }
}
async function restoreEngineNow(restart) {
  if (skipRestore) {
    skipRestore = false; // a new photo took over (supersedeForPhoto)
    document.dispatchEvent(new CustomEvent('wholetone:restored', { detail: {} }));
    return;
  }
  if (failedRestores >= 2) {
    status('The engine was restarted without your photo.');
    showError('Restoring your work failed twice (the engine crashed again); open a photo to go on.');
    document.dispatchEvent(new CustomEvent('wholetone:restored', { detail: { failed: true } }));
    return;
  }
  try {
    // The parameters first, so the photo is decoded and its working copy
    // made as before (orientation, working size). Refused (new values that
    // replaced a long segmentation): back to the ones that last worked.
    let refused = null;
    try {
      await rawCall('setParams', { values: state.values });
    } catch (err) {
      if (isCancelled(err) || !state.segmentedWith) throw err;
      refused = `${err.message}; back to the settings that last worked.`;
      state.values = { ...state.segmentedWith };
      for (const [name, c] of controls) c.set(name in state.values ? state.values[name] : c.spec.default);
      showMethodParams();
      persist();
      await rawCall('setParams', { values: state.values });
    }
    let loaded = null; // the photo as the new worker decoded it
    if (state.photo?.kind === 'bytes') loaded = await rawCall('load', { bytes: state.photo.bytes.slice(0) });
    else if (state.photo)
      loaded = await rawCall('setImage', {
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
      const featureFixes = state.featureFixes; // the new engine has none yet
      if (painter.hasFeatures()) await pushFeatures(rawCall);
      if (!(await mayRunSegmentation(rawCall))) return; // a newer photo took over
      segmenting = { what: `Restoring ${state.photo.name}: segmenting`, t0: performance.now() };
      const r = await rawCall('segment', {}).finally(() => {
        segmenting = null;
      });
      calibrate(r.ms);
      document.body.dataset.regions = r.regions;
      for (const f of featureFixes) await rawCall('fixFeature', f);
      state.featureFixes = featureFixes;
      renderFeatureFixes();
      updateFixCount();
      for (const f of state.fixes) await rawCall('fix', f);
      if (state.view !== 'result') drawFrame(await rawCall('view', { view: state.view }));
      // It segments: adopted, as a finished opening would be.
      state.previous = null;
      adoptPhoto();
      settle();
    }
    failedRestores = 0;
    if (refused) showError(refused);
    else clearError();
    // Say what is back (issue 21: never "restored" over an empty engine).
    const n = state.fixes.length + state.featureFixes.length;
    const what = state.photo
      ? `${state.photo.name} is back${n ? ` with its ${n} fix${n === 1 ? '' : 'es'}` : ''}.`
      : 'no photo is open.';
    // In the notice line: the status line goes on with what the optimiser does.
    let said = restart.reason === 'cancel' ? `Cancelled; ${what}` : `The engine was restarted; ${what}`;
    if (alsoCancelled) said += ` ${alsoCancelled}`; // an undo that waited for the cancelled call
    alsoCancelled = null;
    if (quietRestore) quietRestore = false;
    else if (state.photo) showNotice(said);
    else status(said);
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
  const name = url.split('/').pop();
  showLoading(`Opening ${name}…`);
  try {
    const headStart = early.headStart;
    early.headStart = null;
    const head = headStart ? await headStart : null;
    if (head && head.url === url && seq === openSeq) {
      early.sample = null;
      await openBytes(head.bytes, name, { head });
      return;
    }
    const prefetched = early.sample && early.sample.url === url ? early.sample.bytes : null;
    early.sample = null;
    const bytes = await (prefetched || fetchBytes(url));
    if (seq === openSeq) await openBytes(bytes, name);
  } catch (err) {
    hideLoading();
    showError(`${url}: ${err.message}`);
  }
}
async function openFile(file) {
  if (!file) return;
  hideReopen();
  const seq = ++openSeq;
  showLoading(`Opening ${file.name}…`);
  const bytes = await file.arrayBuffer();
  if (seq === openSeq) await openBytes(bytes, file.name, { remember: true });
}

$('sample').addEventListener('change', (e) => {
  hideReopen();
  openUrl(e.target.value);
});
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
  fixClickAt = performance.now();
  timeline.record();
  fixAt(x, y, 'cycle');
});
// Keyboard: a cross-hair on the focused picture (photo pixels; it starts
// at the centre). Shift+arrows move it by a fiftieth of the picture (with
// Alt, a pixel); Enter or Space fixes the region under it, or, while
// painting features, paints a dab of the brush there. Plain arrows pan
// (viewport.js).
const cursor = { x: -1, y: -1 };
function cursorPoint() {
  if (cursor.x < 0 || cursor.x >= state.width || cursor.y >= state.height) {
    cursor.x = state.width >> 1;
    cursor.y = state.height >> 1;
  }
  return { x: cursor.x, y: cursor.y };
}
view.addEventListener('keydown', (ev) => {
  if (!state.width) return;
  const arrows = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, -1], ArrowDown: [0, 1] };
  if (arrows[ev.key] && ev.shiftKey) {
    ev.preventDefault();
    const p = cursorPoint();
    const step = ev.altKey ? 1 : Math.max(1, Math.round(Math.max(state.width, state.height) / 50));
    cursor.x = Math.max(0, Math.min(state.width - 1, p.x + arrows[ev.key][0] * step));
    cursor.y = Math.max(0, Math.min(state.height - 1, p.y + arrows[ev.key][1] * step));
    drawMarks();
  } else if (ev.key === 'Enter' || ev.key === ' ') {
    ev.preventDefault();
    const p = cursorPoint();
    if (painter.isActive()) return painter.dabAt(p);
    fixClickAt = performance.now();
    timeline.record();
    fixAt(p.x, p.y, 'cycle');
  }
});
view.addEventListener('focus', () => drawMarks());
view.addEventListener('blur', () => drawMarks());
$('clear-fixes').addEventListener('click', async () => {
  timeline.record();
  try {
    await call('clearFixes', {});
    state.fixes = [];
    state.featureFixes = [];
    drawMarks();
    renderFeatureFixes();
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
  $('preset-help').textContent = preset ? preset.description : '';
  timeline.record();
  try {
    await call('preset', { name });
    // The registry lists every value a preset sets: the sliders show exactly those.
    for (const [pname, v] of Object.entries(preset.values)) {
      controls.get(pname)?.set(v);
      state.values[pname] = enumText(specOf(pname), v);
    }
    clearWhys();
    clearError();
    persist();
  } catch (err) {
    showError(err);
  }
});
// The view comes back after a reload (issue 21: saved as shown); the worker
// is told after the first segmentation (segment()).
const VIEW_KEY = 'wholetone-view';
try {
  const saved = localStorage.getItem(VIEW_KEY);
  const radio = saved && document.querySelector(`input[name=view][value="${CSS.escape(saved)}"]`);
  if (radio) {
    radio.checked = true;
    state.view = saved;
  }
} catch {
  /* storage disabled */
}
for (const r of document.querySelectorAll('input[name=view]')) {
  r.addEventListener('change', async () => {
    state.view = r.value;
    try {
      localStorage.setItem(VIEW_KEY, r.value);
    } catch {
      /* storage disabled */
    }
    if (!state.photo) return; // drawn when a photo is open
    try {
      drawFrame(await call('view', { view: r.value }));
    } catch (err) {
      showError(err);
    }
  });
}
// Exports: at the photo's full size; one asked for during a long call says
// it waits for it, and a Cancel that drops it says so.
async function exportPicture(format) {
  if (!needPhoto('export')) return;
  const kind = format.toUpperCase();
  try {
    if (!sayQueued(`The ${kind} export`) && hasWorkingCopy())
      status(`${format === 'png' ? 'Rendering' : 'Tracing'} the ${kind} at ${state.width}×${state.height}…`);
    const r = await call('export', { format });
    const name = `${baseName()}-black-and-white.${format}`;
    download(new Blob([format === 'png' ? r.bytes : r.text], { type: r.mime }), name);
    if (!busyWith()) status(`Exported ${name}.`);
  } catch (err) {
    if (isCancelled(err)) showNotice(`The ${kind} export was cancelled.`);
    else showError(err);
  }
}
$('export-png').addEventListener('click', () => exportPicture('png'));
$('export-svg').addEventListener('click', () => exportPicture('svg'));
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
    state.featureFixes = [];
    for (const fx of parsed.fixes) await fixAt(fx.x, fx.y, fx.value);
    if (features !== undefined) await importFeatures(features);
    for (const ff of parsed.featureFixes)
      if (state.featureIds.includes(ff.feature)) await fixFeature(ff.feature, ff.value, false);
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
    clearWhys();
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
async function pushFeatures(via = call) {
  const m = painter.map();
  if (m) {
    const copy = m.slice();
    const r = await via('setFeatures', { values: copy.buffer, width: state.width, height: state.height }, [
      copy.buffer,
    ]);
    featuresInEngine(r);
  } else {
    await via('clearFeatures', {});
    featuresInEngine({ ids: [], featureFixes: [] });
  }
}
// The engine's feature ids and the fixes by feature it kept (those whose
// feature is still in the map).
function featuresInEngine(r) {
  state.featureIds = r.ids || [];
  state.featureFixes = (r.featureFixes || []).map((f) => ({ feature: f.feature, value: f.value }));
  renderFeatureFixes();
  updateFixCount();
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
    const photo = state.photo;
    openingWrites = openingWrites.then(() => savePhoto(photo)); // before the opening copy is forgotten
  }
}
// The photo on screen is adopted and its saved fixes applied: from now on
// the saved settings follow `state` (boundPart), and a file kept while it
// was being opened is forgotten.
function settle() {
  if (!state.photo) return;
  const wasOpening = opening;
  opening = null;
  settled = true;
  holdSavedPhoto(false);
  if (wasOpening && !wasOpening.saved) rememberOpening(null);
  persist();
}
async function openStoredPhoto() {
  const seq = ++openSeq;
  let rec;
  try {
    rec = await early.stored;
    if (rec && rec.error) throw rec.error;
  } catch (err) {
    startupNotes.push(`The stored photo was ignored (${err.message}); showing the sample.`);
    return seq !== openSeq; // the user opened a photo meanwhile: no sample
  }
  if (seq !== openSeq) return true;
  if (!rec) return false;
  storedPhoto = rec;
  let held = false;
  try {
    held = localStorage.getItem(HELD_KEY) === '1';
  } catch {
    /* storage disabled */
  }
  if (held) {
    // Its opening was cancelled before the reload: offered, not opened again.
    status('No photo is open.');
    hideLoading();
    document.body.dataset.state = 'empty';
    offerReopen(rec, `${rec.name} was not opened again, because its opening was cancelled${keptText(rec)}.`);
    return true;
  }
  const opened = await openRecord(rec, { saved: true });
  if (opened) return true;
  startupNotes.push(`The stored photo ${rec.name} could not be opened; showing the sample.`);
  return false;
}
// Opens a stored record (the saved photo, or one offered again): true, or
// 'cancelled', or false when the engine refused it.
async function openRecord(rec, { saved = false, remember = false } = {}) {
  if (rec.kind === 'bytes') return openBytes(rec.bytes, rec.name, { saved, remember });
  status(`Opening ${rec.name}…`);
  showLoading(`Opening ${rec.name}…`);
  supersedeForPhoto();
  const mine = (opening = { record: rec, saved });
  try {
    const loaded = await call('setImage', {
      pixels: rec.pixels.slice(0),
      width: rec.width,
      height: rec.height,
    });
    keepPrevious();
    state.photo = rec;
    if (saved) storedPhoto = rec;
    await afterLoad(loaded, rec.name);
    return true;
  } catch (err) {
    if (isCancelled(err)) return 'cancelled';
    if (opening === mine) opening = null;
    hideLoading();
    showError(`${rec.name}: ${err.message}`);
    return false;
  }
}
// A photo the page did not open (its opening cancelled, or still going on
// when the page was closed), offered again: "Open it" opens it, "Not now"
// lets it go (a file that was still opening is forgotten; the saved photo
// stays saved).
let reopenRecord = null;
function offerReopen(rec, text) {
  reopenRecord = rec;
  $('reopen-text').textContent = text;
  $('reopen-offer').hidden = false;
}
function hideReopen() {
  reopenRecord = null;
  $('reopen-offer').hidden = true;
}
$('reopen').addEventListener('click', () => {
  const rec = reopenRecord;
  hideReopen();
  if (!rec) return;
  ++openSeq;
  holdSavedPhoto(false);
  const saved = rec === storedPhoto;
  openRecord(rec, { saved, remember: !saved });
});
$('reopen-dismiss').addEventListener('click', () => {
  const rec = reopenRecord;
  hideReopen();
  if (rec && rec !== storedPhoto) rememberOpening(null);
  if (!state.photo) status('No photo is open: open one, or choose a sample.');
});
// A file that was still being opened when the page closed: offered beside
// the photo that came back (unless it is that photo).
async function offerUnfinishedOpening() {
  const [rec, stored] = await Promise.all([early.opening, early.stored]);
  if (!rec) return;
  const last = stored && !stored.error ? stored : null;
  const same =
    last &&
    last.name === rec.name &&
    last.kind === rec.kind &&
    (rec.kind === 'bytes' ? last.bytes.byteLength === rec.bytes.byteLength : true);
  if (same) return rememberOpening(null);
  if (reopenRecord) return; // the saved photo's own offer comes first
  offerReopen(rec, `${rec.name} was still being opened when the page was closed.`);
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
// The brush's controls say so when they cannot act yet.
function brushWhy() {
  $('brush-why').textContent = painter.isActive()
    ? ''
    : 'The brush and the eraser act while "Paint features" is on.';
}
for (const id of ['brush-size', 'eraser']) $(id).addEventListener('change', brushWhy);
$('paint-mode').addEventListener('change', brushWhy);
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
    featuresInEngine(r);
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
    featureFixes: state.featureFixes.map((f) => ({ ...f })),
    features: painter.snapshot(),
  };
  return call('snapshot', {}).then(
    (r) => ({ ...snap, assignment: r.assignment }),
    () => ({ ...snap, assignment: null }),
  );
}
// The feature ids (>= 0) of a run-length encoded map, ascending.
function featureIdsOf(rle) {
  if (!rle) return [];
  const ids = new Set();
  for (let k = 0; k < rle.runs.length; k += 2) if (rle.runs[k] >= 0) ids.add(rle.runs[k]);
  return [...ids].sort((a, b) => a - b);
}
// A control's shown value equals v (numbers, 0/1 or true/false, choice names).
function sameValue(spec, shown, v) {
  if (spec.type === 'enum') return String(enumText(spec, shown)) === String(enumText(spec, v));
  if (spec.type === 'bool') return Boolean(Number(shown)) === (v === true || Number(v) === 1);
  // Within what the number box can show (its step), so a rounding of the
  // display never counts as a change.
  return Math.abs(Number(shown) - Number(v)) <= (spec.step || 0) / 2 + 1e-9 * Math.abs(Number(v));
}
async function restoreState(s) {
  if (!s || s.photo !== state.photo) return;
  // A new worker being given back the last state that worked (after a
  // Cancel or a crash) changes the values in force: the step is worked out
  // against what that leaves (found by the long-settings test: an undo
  // waiting behind a cancelled long segmentation was estimated against the
  // values the Cancel then took back, and ran the long one unasked).
  await restored();
  clearTimeout(featureTimer);
  featureTimer = null;
  // Changes not applied yet (debounced, or sent and not answered) belong to
  // the present this step leaves: dropped, and compared by what the controls
  // show, so none of them comes back after the step (found by the random-
  // interaction test: an undo within a segmentation's debounce).
  // A value sent and not answered may already be in the engine: it gets the
  // step's value too.
  const sent = new Set(Object.keys(inFlight));
  const pending = [...Object.keys(segBatch), ...Object.keys(sendBatch), ...sent];
  clearTimeout(segTimer);
  segBatch = {};
  sendBatch = {};
  for (const name of controls.keys()) bumpEpoch(name);
  const stepDiff = () => {
    const diff = {};
    let resegment = false;
    for (const name of new Set([...Object.keys(state.values), ...Object.keys(s.values), ...pending])) {
      const c = controls.get(name);
      if (!c) continue;
      const want = enumText(c.spec, name in s.values ? s.values[name] : c.spec.default);
      const have = enumText(c.spec, name in state.values ? state.values[name] : c.spec.default);
      if (want === have && sameValue(c.spec, c.get(), want) && !sent.has(name)) continue;
      diff[name] = want; // (also a control showing a change not applied yet: it goes back)
      if (resegments(c.spec) && (want !== have || sent.has(name))) resegment = true;
    }
    return { diff, resegment };
  };
  let { diff, resegment } = stepDiff();
  // A step back to segmentation settings estimated as long is asked for
  // first, as any segmentation is (issue 21). "Keep" leaves the step undone:
  // the controls show the values in force (a change not applied yet was
  // dropped above, so it goes back too: saved as shown).
  const segDiff = Object.fromEntries(
    Object.entries(diff).filter(
      ([n]) =>
        resegments(controls.get(n).spec) &&
        !sameValue(controls.get(n).spec, state.values[n] ?? controls.get(n).spec.default, diff[n]),
    ),
  );
  if (Object.keys(segDiff).length) {
    // Estimated with every segmentation value the step leaves, so the
    // estimate does not depend on what the engine holds meanwhile.
    if (!(await mayRestoreSegmentation(segValuesWith(segDiff)))) {
      revertControls(Object.fromEntries(pending.filter((n) => controls.has(n)).map((n) => [n, 0])));
      persist();
      throw Object.assign(new Error('kept the last settings'), { kept: true });
    }
    await restored();
    ({ diff, resegment } = stepDiff()); // against the values in force now
  }
  const featuresDiffer = s.features !== painter.snapshot();
  // The worker keeps the assignment buffer of a snapshot: send a copy.
  const fields = {
    values: diff,
    fixes: s.fixes,
    featureFixes: s.featureFixes,
    resegment: resegment || featuresDiffer,
    assignment: s.assignment ? s.assignment.slice(0) : null,
  };
  if (featuresDiffer) {
    fields.features = s.features
      ? { values: decodeRle(s.features).buffer, width: s.features.width, height: s.features.height }
      : null;
  }
  if (fields.resegment) chart.reset();
  restoreResegments = fields.resegment;
  if (fields.resegment) segmenting = { what: 'Segmenting again for the step', t0: performance.now() };
  const r = await call('restore', fields).finally(() => {
    restoreResegments = false;
    if (fields.resegment) segmenting = null;
  });
  // What the optimiser reported while the step was in flight was held back
  // (busyWith); with a tiny graph it may have finished then, so it is shown
  // now (else the page stayed "segmenting": random-interaction seed 11).
  if (lastProgress && !busyWith() && !asking) showProgress(lastProgress);
  state.values = { ...s.values };
  // A change made while the step was in flight is newer than the step: it
  // stays shown and is applied after it (its batch or its call is on the
  // way), so what is shown, saved and applied agree.
  const newer = new Set([
    ...Object.keys(segBatch),
    ...Object.keys(sendBatch),
    ...Object.keys(inFlight).filter((n) => !sent.has(n)),
  ]);
  setControls(Object.fromEntries(Object.entries(diff).filter(([n]) => !newer.has(n))));
  state.fixes = s.fixes.map((f) => ({ ...f }));
  state.featureFixes = s.featureFixes.map((f) => ({ ...f }));
  if (featuresDiffer) state.featureIds = featureIdsOf(s.features);
  drawMarks();
  renderFeatureFixes();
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
  if (!needPhoto(kind)) return;
  sayQueued(kind === 'undo' ? 'Undo' : 'Redo');
  timeline[kind]().then(
    (done) => {
      if (done) status(kind === 'undo' ? 'Undone.' : 'Redone.');
    },
    (err) =>
      isCancelled(err)
        ? showNotice((alsoCancelled = `${kind === 'undo' ? 'Undo' : 'Redo'} was cancelled.`))
        : err.kept
          ? showNotice(`${kind === 'undo' ? 'Undo' : 'Redo'} not done: kept the last settings.`)
          : showError(`${kind} failed: ${err.message}`),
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
