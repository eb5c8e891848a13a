// abstract-mode.js - the "Flat-colour regions" mode of the studio (GI 2020,
// "Image Abstraction through Overlapping Region Growth"; engine:
// abstract/abstraction.h abstractImage). The mode switch picks artistic
// thresholding or region abstraction; in abstraction mode the style
// (modal | rdp | fourier | bw | palette) and its parameters come from the
// registry: the parameters the styles read (`styles`; sliders generated like
// every other control, each shown while a style that reads it is chosen),
// the palette style takes an uploaded reference image, and the
// result is shown in the result view and exported as PNG (and SVG for rdp /
// fourier). The engine runs in the worker (protocol request `abstract`); one
// run is a single wasm call that cannot be interrupted, so Cancel replaces
// the worker (main.js's crash-recovery respawn restores photo, parameters,
// segmentation and fixes) and the previous result stays on screen.
import { createControl } from './controls.js';
import { defaultValue, isAbstractionParam } from './registry.js';

const STORE_KEY = 'wholetone-abstract';

export function initAbstractMode(app) {
  const $ = (id) => document.getElementById(id);
  const box = $('abstract-controls'),
    wrap = $('drop');
  const controls = new Map();
  const saved = loadSaved();
  const values = saved.values; // parameters changed by the user (validated by the engine)
  let active = false;
  let result = null; // the last abstraction: {width, height, pixels, png, svg, report}
  let resultPhoto = null; // the photo it belongs to
  let photo = null; // the current photo {key, width, height, pixels}; key: main's state.photo
  let reference = null; // {name, bytes} used by the palette style
  let running = null; // {id, started, timer, request} while a run is in the worker
  let again = false; // a change arrived while restoring: run once more after it
  let preview = null; // the latest preview picture of the running abstraction
  let restoring = false; // after Cancel, until the new worker has the photo again
  let debounce = null;
  let resumeOptimiser = false;
  // A run the user cancelled is not started again by a reload (issue 21): the
  // restored photo waits for a change or Run. Saved as `cancelled`.
  let lastCancelled = false;
  let holdAtStart = saved.mode === 'abstract' && saved.cancelled;

  const setState = (s) => {
    document.body.dataset.abstractState = s;
  };
  const status = (t) => {
    $('abstract-status').textContent = t;
  };

  // ---- controls from the registry -----------------------------------------
  function build(specs) {
    const own = specs.params.filter(isAbstractionParam);
    const styleSpec = own.find((s) => s.name === 'style');
    const host = $('abstract-params');
    for (const spec of [styleSpec, ...own.filter((s) => s !== styleSpec)]) {
      // The segmenter's "regiongrowth" controls use the same names: these get ids of their own.
      const c = createControl(spec, onChange, { idPrefix: 'abs-' });
      if (spec.name in values) c.set(values[spec.name]);
      if (spec.name === 'palette-k') $('abstract-palette').prepend(c.element);
      else host.append(c.element);
      controls.set(spec.name, c);
    }
    showStyleParams();
    // The mode shown before a reload comes back (issue 21: saved as shown).
    if (saved.mode === 'abstract') {
      const r = document.querySelector('input[name=mode][value=abstract]');
      if (r) r.checked = true;
      setMode(true);
    }
  }
  const style = () => controls.get('style').get();
  function showStyleParams() {
    const s = style();
    for (const [, c] of controls) c.element.hidden = !c.spec.styles.includes(s);
    $('abstract-palette').hidden = s !== 'palette';
    updateExport();
  }
  function onChange(name, value, committed) {
    if (name === 'style') showStyleParams();
    if (!committed) return;
    const spec = controls.get(name).spec;
    const def = defaultValue(spec);
    const previous = name in values ? values[name] : def;
    if (value === def) delete values[name];
    else values[name] = value;
    saveState(); // saved as shown, not when the run it starts finishes (issue 21)
    schedule({ name, previous });
  }
  function schedule(change) {
    clearTimeout(debounce);
    debounce = setTimeout(() => run(change), 150);
  }
  // The run a photo or the mode switch starts by itself; after a reload that
  // followed a Cancel, the page says so instead.
  function autoRun() {
    if (!holdAtStart || !photo) return run(null);
    holdAtStart = false;
    status('The last abstraction was cancelled before the page was reloaded: press Run to start it again.');
    setState('cancelled');
  }

  // ---- runs -------------------------------------------------------------------
  async function run(change) {
    if (!active || !photo) return;
    if (restoring) {
      again = true;
      return;
    }
    // A change during a run restarts from the first stage at once: the worker
    // supersedes the running request (its reply is an error marked
    // `superseded`, ignored below) and stops its lane workers.
    if (running) clearInterval(running.timer);
    if (style() === 'palette' && !reference) {
      setState('needs-reference');
      status('The palette style needs a reference image: choose one below.');
      return;
    }
    holdAtStart = false;
    if (lastCancelled) {
      lastCancelled = false;
      saveState();
    }
    const id = Symbol('run');
    const started = performance.now();
    const runPhoto = photo;
    const label = `${photo.width}×${photo.height}, ${style()}`;
    running = { id, started, grown: null, request: null, timer: setInterval(() => showRunning(label), 500) };
    preview = null;
    showStage(hasResult() ? 'the previous result (new pictures follow)' : null);
    delete document.body.dataset.abstractProgress;
    setState('running');
    status(`Abstracting ${label}…`);
    $('abstract-cancel').hidden = false;
    const sentValues = Object.assign({}, values);
    // Progressive: the previews the control says (its interactive default, 3,
    // is not among the changed values), so the first picture comes at once.
    if (!('preview-stages' in sentValues) && controls.has('preview-stages'))
      sentValues['preview-stages'] = defaultValue(controls.get('preview-stages').spec);
    try {
      const fields = { style: style(), values: sentValues };
      const transfer = [];
      if (style() === 'palette') {
        fields.reference = reference.bytes.slice(0);
        transfer.push(fields.reference);
      }
      const call = app.call('abstract', fields, transfer);
      running.request = call.requestId;
      const r = await call;
      if (running?.id !== id) return; // cancelled or superseded meanwhile
      result = r;
      resultPhoto = runPhoto.key;
      preview = null;
      showResult();
      const stages = r.report.stages || [];
      showStage(stages.length ? `exact (stage ${stages.length} of ${stages.length})` : 'exact');
      app.clearError();
      if (r.warning) app.showNotice(`Region abstraction: ${r.warning}`);
      const rep = r.report;
      const secs = ((performance.now() - started) / 1000).toFixed(1);
      status(
        `Done — ${rep.style} look, ${rep.regions.afterFlattening.toLocaleString('en')} regions, ${secs} s.`,
      );
      $('abstract-numbers').textContent =
        `${rep.style}: ${rep.seeds.count} seeds, ${rep.regions.beforeFlattening} regions → ` +
        `${rep.regions.afterFlattening} after flattening, ${rep.pixelsVisited.toLocaleString('en')} pixels ` +
        `visited (×${rep.averageOverlap.toFixed(0)} overlap)${rep.lanes > 1 ? `, grown in ${rep.lanes} lanes` : ''}, ` +
        `${((performance.now() - started) / 1000).toFixed(2)} s.`;
      showPalette(rep.palette);
      setState('done');
      document.body.dataset.abstractRuns = String(Number(document.body.dataset.abstractRuns || 0) + 1);
      saveState();
    } catch (err) {
      if (running?.id !== id || err.superseded) return;
      if (err.cancelled) {
        cancelled();
        return;
      } // the page's other Cancel replaced the worker
      // The engine refused (all or nothing): the control goes back, the result stays.
      if (change && change.name && controls.has(change.name)) {
        const spec = controls.get(change.name).spec;
        const def = defaultValue(spec);
        if (change.previous === def) delete values[change.name];
        else values[change.name] = change.previous;
        controls.get(change.name).set(change.previous);
        if (change.name === 'style') showStyleParams();
        saveState(); // what is shown again
      }
      if (change && change.reference) reference = change.previous;
      showReferenceName();
      app.showError(`Region abstraction: ${err.message}${result ? ' — the previous result is kept.' : ''}`);
      status(result ? 'Kept the previous result.' : 'No result.');
      setState('error');
    } finally {
      if (running?.id === id) finish();
    }
  }
  // While a run goes on: elapsed time and, once the worker reports it, the
  // regions grown so far with a rough time left (regions are not all equally
  // costly, so the estimate is a guide; it improves as the run goes on).
  function showRunning(label) {
    const secs = (performance.now() - running.started) / 1000;
    const g = running.grown;
    let text = `Abstracting ${label}… ${secs.toFixed(0)} s`;
    if (preview) text += ` (refining to stage ${preview.stage + 1} of ${preview.of})`;
    if (g && g.total > 0) {
      const pct = Math.floor((100 * g.done) / g.total);
      text += `: ${pct} % of the regions grown (${g.done.toLocaleString('en')} of ${g.total.toLocaleString('en')})`;
      if (g.done > 0 && g.done < g.total && g.secs > 1) {
        const left = (g.secs * (g.total - g.done)) / g.done;
        text += `, about ${left < 90 ? `${Math.max(1, Math.round(left))} s` : `${Math.round(left / 60)} min`} left`;
      }
      text += '. Cancel stops it.';
      document.body.dataset.abstractProgress = String(pct);
    } else {
      text += ' (region growth at full size can take a while; Cancel stops it).';
    }
    status(text);
  }
  // Progressive abstraction (issue 16): each preview replaces the picture
  // shown, labelled "preview k of n", until the exact one arrives.
  document.addEventListener('wholetone:abstract-picture', (e) => {
    const d = e.detail;
    if (!running || d.request !== running.request || !active) return;
    if (!preview)
      document.body.dataset.abstractFirstPictureMs = String(Math.round(performance.now() - running.started));
    preview = d;
    running.grown = null; // the next stage's progress starts now
    running.stageStarted = performance.now();
    app.resultOverride = { view: 'result', width: d.width, height: d.height, pixels: d.pixels };
    if (app.state.view === 'result') app.drawFrame(app.resultOverride);
    showStage(`preview ${d.stage} of ${d.of}`);
    document.body.dataset.abstractPreviews = String(Number(document.body.dataset.abstractPreviews || 0) + 1);
  });
  function showStage(text) {
    const el = $('abstract-stage');
    el.textContent = text ? `Showing: ${text}` : '';
    el.hidden = !text;
    if (text) document.body.dataset.abstractStage = text.split(' (')[0];
    else delete document.body.dataset.abstractStage;
  }
  document.addEventListener('wholetone:abstract-progress', (e) => {
    if (!running || (e.detail.request !== undefined && e.detail.request !== running.request)) return;
    const { done, total } = e.detail;
    running.grown = {
      done,
      total,
      secs: (performance.now() - (running.stageStarted || running.started)) / 1000,
    };
  });
  function finish() {
    clearInterval(running.timer);
    running = null;
    $('abstract-cancel').hidden = true;
    if (again) {
      again = false;
      schedule(null);
    }
  }
  function cancel() {
    if (!running) return;
    // The wasm call cannot be interrupted: replace the worker. main.js's
    // cancelWork restores the last good photo, parameters, segmentation and
    // fixes in the new one (and 'wholetone:restored' follows).
    cancelled();
    app.cancelWork();
  }
  function cancelled() {
    const secs = ((performance.now() - running.started) / 1000).toFixed(1);
    again = false;
    clearInterval(running.timer);
    running = null;
    restoring = true;
    lastCancelled = true;
    saveState();
    $('abstract-cancel').hidden = true;
    status(`Cancelled after ${secs} s.` + (result ? ' The previous result is kept.' : ''));
    setState('cancelled');
    showResult();
  }

  // ---- showing and exporting -------------------------------------------------
  function showResult() {
    // The running abstraction's latest preview, else the result, else the photo.
    const r = running && preview ? preview : hasResult() ? result : photo;
    app.resultOverride =
      active && r ? { view: 'result', width: r.width, height: r.height, pixels: r.pixels } : null;
    if (app.resultOverride && app.state.view === 'result') app.drawFrame(app.resultOverride);
    updateExport();
  }
  const hasResult = () => Boolean(result && photo && resultPhoto === photo.key);
  function updateExport() {
    const has = hasResult();
    $('abstract-export-png').disabled = !has;
    $('abstract-export-svg').disabled = !has || (!result.svg && !workingCopy());
  }
  function showPalette(palette) {
    const el = $('abstract-swatches');
    el.replaceChildren();
    for (const hex of palette?.colours || []) {
      const s = document.createElement('span');
      s.className = 'swatch';
      s.title = hex;
      s.dataset.colour = hex;
      s.style.background = hex;
      el.append(s);
    }
  }
  function showReferenceName() {
    $('abstract-reference-name').textContent = reference
      ? `Reference: ${reference.name}`
      : 'No reference image yet.';
  }
  const fileBase = () => `${app.baseName()}-flat-colour-regions-${result?.report.style || style()}`;
  // Downloads come at the photo's full size, drawn by the engine from the
  // last abstraction's vectors (the result shown is at the working size).
  async function exportAbstraction(format) {
    if (!result) return;
    try {
      if (workingCopy())
        app.status(`Drawing the ${format.toUpperCase()} at ${result.report.width}×${result.report.height}…`);
      const r = await app.call('exportAbstraction', { format });
      app.download(new Blob([r.bytes || r.text], { type: r.mime }), `${fileBase()}.${format}`);
    } catch (err) {
      app.showError(err);
    }
  }
  const workingCopy = () =>
    result &&
    (result.report.workingWidth !== result.report.width ||
      result.report.workingHeight !== result.report.height);
  $('abstract-export-png').addEventListener('click', () => exportAbstraction('png'));
  $('abstract-export-svg').addEventListener('click', () => exportAbstraction('svg'));
  $('abstract-cancel').addEventListener('click', cancel);
  $('abstract-run').addEventListener('click', () => run(null));
  $('abstract-reference').addEventListener('change', async (e) => {
    const f = e.target.files[0];
    e.target.value = '';
    if (!f) return;
    const previous = reference;
    reference = { name: f.name, bytes: await f.arrayBuffer() };
    showReferenceName();
    if (style() === 'palette') run({ reference: true, previous });
  });

  // ---- the mode switch ----------------------------------------------------------
  // What belongs to the black-and-white mode only (marked in index.html).
  const thresholdOnly = () => [...document.querySelectorAll('[data-threshold-only]')];
  // The header follows the mode.
  const HEADERS = {
    threshold: [
      'wholetone — black-and-white studio',
      'Photographs into black-and-white art, optimised live while you move the sliders.',
    ],
    abstract: [
      'wholetone — flat-colour regions studio',
      'Photographs into flat-colour regions: an abstraction that keeps the shapes that matter.',
    ],
  };
  async function setMode(abstract) {
    if (abstract === active) return;
    active = abstract;
    document.body.dataset.mode = abstract ? 'abstract' : 'threshold';
    box.hidden = !abstract;
    for (const f of thresholdOnly()) f.hidden = abstract;
    $('status').hidden = abstract;
    $('abstract-bar').hidden = !abstract;
    $('abstract-exports').hidden = !abstract;
    const [title, tagline] = HEADERS[abstract ? 'abstract' : 'threshold'];
    document.title = title;
    $('tagline').textContent = tagline;
    for (const r of document.querySelectorAll('input[name=view]')) {
      r.disabled = abstract && (r.value === 'segments' || r.value === 'mean' || r.value === 'islands');
      if (r.disabled && r.checked) {
        const res = document.querySelector('input[name=view][value=result]');
        res.checked = true;
        res.dispatchEvent(new Event('change'));
      }
    }
    if (abstract) {
      // The optimiser rests while the abstraction owns the result view.
      resumeOptimiser = !app.state.paused;
      app.call('pause', {}).catch(() => {});
      showResult();
      if (!hasResult()) autoRun();
      else setState('done');
    } else {
      if (running) cancel();
      app.resultOverride = null;
      setState('off');
      try {
        app.drawFrame(await app.call('view', { view: app.state.view }));
      } catch {
        /* not segmented yet */
      }
      if (resumeOptimiser) app.call('anneal', {}).catch(() => {});
    }
    saveState();
  }
  for (const r of document.querySelectorAll('input[name=mode]'))
    r.addEventListener('change', () => {
      if (r.checked) setMode(r.value === 'abstract');
    });
  // Clicks, pointer strokes and Enter/Space on the picture fix (or paint) thresholding
  // regions: not in this mode. (Zoom and pan listen on the wrapper itself and still work.)
  wrap.addEventListener(
    'click',
    (e) => {
      if (active) e.stopPropagation();
    },
    true,
  );
  wrap.addEventListener(
    'pointerdown',
    (e) => {
      if (active && e.target.id !== 'split-divider') e.stopPropagation();
    },
    true,
  );
  wrap.addEventListener(
    'keydown',
    (e) => {
      if (active && (e.key === 'Enter' || e.key === ' ')) e.stopPropagation();
    },
    true,
  );

  // ---- photo and worker events ------------------------------------------------------
  document.addEventListener('wholetone:photo', (e) => {
    photo = Object.assign({ key: app.state.photo }, e.detail);
    if (!active) return;
    app.call('pause', {}).catch(() => {}); // after the segment request main.js sent
    showResult();
    autoRun();
  });
  document.addEventListener('wholetone:restored', (e) => {
    restoring = false;
    // A cancelled photo change goes back to the previous photo.
    const p = e.detail?.photo;
    if (p) photo = Object.assign({ key: app.state.photo }, p);
    if (again) {
      again = false;
      schedule(null);
    }
    if (!active) return;
    app.call('pause', {}).catch(() => {});
    showResult();
  });

  function saveState() {
    try {
      localStorage.setItem(
        STORE_KEY,
        JSON.stringify({ values, mode: active ? 'abstract' : 'threshold', cancelled: lastCancelled }),
      );
    } catch {
      /* storage disabled */
    }
    if (app.onAbstractChange) app.onAbstractChange(); // the settings file and the link carry them too
  }
  // For the settings file and the link: the changed values, and replacing
  // them (already validated by settings.js).
  function getValues() {
    return Object.assign({}, values);
  }
  // A run starts only when the values change: at start-up the saved
  // settings set the values this mode already restored, and a second run
  // there superseded the photo's own (its lane workers stopped mid-load).
  function setValues(next) {
    const same = (a, b) =>
      Object.keys(a).length === Object.keys(b).length && Object.keys(a).every((k) => a[k] === b[k]);
    const changed = !same(values, next);
    for (const k of Object.keys(values)) delete values[k];
    Object.assign(values, next);
    for (const [name, c] of controls) c.set(name in values ? values[name] : c.spec.default);
    showStyleParams();
    saveState();
    if (active && changed) schedule(null);
  }
  setState('off');
  showReferenceName();
  return {
    build,
    get active() {
      return active;
    },
    getValues,
    setValues,
  };
}

function loadSaved() {
  const out = { values: {}, mode: 'threshold', cancelled: false };
  try {
    const s = JSON.parse(localStorage.getItem(STORE_KEY) || '{}');
    if (s && s.mode === 'abstract') out.mode = 'abstract';
    out.cancelled = Boolean(s && s.cancelled === true);
    if (s && s.values && typeof s.values === 'object' && !Array.isArray(s.values))
      for (const [k, v] of Object.entries(s.values))
        if ((typeof v === 'number' && Number.isFinite(v)) || typeof v === 'string') out.values[k] = v;
  } catch {
    /* malformed: defaults */
  }
  return out;
}
