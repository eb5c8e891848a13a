// wholetone-image.mjs - the <wholetone-image> custom element, defined by
// importing this module:
//
//   <wholetone-image src="photo.jpg" preset="Colour and boundary" w-area="1" target-area="0.4">
//   </wholetone-image>
//
// It renders the black-and-white result in place, in a canvas (in its open
// shadow root, part "canvas") sized to the photo and scaled by CSS
// (max-width: 100%; style it with wholetone-image::part(canvas)).
// Attributes: src (the photo, relative to the page), preset (a Figure 9
// preset name), and any registry parameter by its CLI name (method, seed,
// w-alike, target-area, slic-region-size, ...; values as on the CLI, a bare
// boolean attribute means 1). Parameters not given are the engine's defaults,
// a preset's values sit between the defaults and the attributes, so the
// picture depends only on the attributes. Changing any of them re-renders
// (a run in progress is abandoned), doing only what the change needs, as
// each parameter's registry entry (`apply`) says: a new photo or a 'load'
// parameter (max-pixels) loads the photo again; a 'segment' parameter
// re-segments; a 'live' or 'restart' parameter starts a fresh optimisation
// from the seed on the same segmentation (never a reheat of the old run,
// whose result would depend on the order of the changes); a 'picture'
// parameter only redraws; an 'export' one (the tracer's) changes only what
// exportSvg() writes.
//
// High-level features (paper section 2): features="labels.png" (a label
// image, relative to the page: each distinct grey or colour is one feature)
// and fix-features="1=white,2=black" (every region of those features pinned;
// the paper's fixed white foreground, e.g. with preset="Colour, 80% black,
// boundary, fixed white foreground"). A change of features re-segments; a
// change of fix-features starts a fresh run with the pins.
//
// mode="abstract" shows the region abstraction (GI 2020) instead, in the
// style of abstract-style (modal, rdp, fourier, bw; default modal) with the
// registry's "regiongrowth" parameters as attributes: progressive (issue 16),
// each picture drawn as it comes, previews ("preview-stages", 3 by default)
// then the exact one ('wholetone-picture' {detail: {stage, of, exact}} for
// each; state "abstracting" meanwhile).
// Events (bubbling, composed): 'wholetone-done' {detail: {width, height,
// regions, progress, segmented, warning, connect}} after each render
// (segmented: whether this render segmented the photo anew; warning: the
// photo's decoding warning, e.g. malformed EXIF that was ignored, or null;
// connect: what the `connect` attribute did, islands and bridges, or null);
// 'wholetone-error' {detail:
// {message, error}} when the engine refuses the photo or a parameter - the
// message is also shown as text inside the element, and the previous picture
// stays. The element's `state` attribute is one of empty (no src), loading,
// segmenting, optimising, abstracting, done, error (for CSS or tests). Each element runs its own
// engine worker; removing the element from the page terminates it. If the
// engine crashes, the element starts a new one and renders again (once; a
// second crash before a good render shows the error, and the next attribute
// change tries again).
// worker-url and wasm-url (createWholetone's workerUrl and wasmUrl) say where
// the engine's files are when a bundler did not place them (esbuild, Rollup;
// see the README); read when the element starts its engine.
//
// Importing this module outside a browser (server-side rendering in Node)
// defines nothing and touches no browser global: the element registers
// itself only where customElements exists.
import { createWholetone } from './wholetone.mjs';

const OWN_ATTRIBUTES = new Set(['state', 'worker-url', 'wasm-url']);

let sheet = null;
function styles() {
  if (sheet || typeof CSSStyleSheet === 'undefined' || !('replaceSync' in CSSStyleSheet.prototype))
    return sheet;
  sheet = new CSSStyleSheet();
  sheet.replaceSync(`
    :host { display: inline-block; max-width: 100%; vertical-align: top; }
    :host([hidden]) { display: none; }
    canvas { display: block; max-width: 100%; height: auto; }
    canvas[hidden] { display: none; }
    .error { margin: 0.25em 0; color: #b00020; font: inherit; white-space: pre-wrap; }
    .error[hidden] { display: none; }
  `);
  return sheet;
}

// Under server-side rendering there is no HTMLElement: the class is then
// defined on an empty base and never registered.
const Base = typeof HTMLElement === 'undefined' ? class {} : HTMLElement;

export class WholetoneImage extends Base {
  constructor() {
    super();
    const root = this.attachShadow({ mode: 'open' });
    const s = styles();
    if (s) root.adoptedStyleSheets = [s];
    this._canvas = document.createElement('canvas');
    this._canvas.setAttribute('part', 'canvas');
    this._canvas.width = 0;
    this._canvas.height = 0;
    this._canvas.hidden = true;
    this._error = document.createElement('p');
    this._error.className = 'error';
    this._error.setAttribute('part', 'error');
    this._error.setAttribute('role', 'alert');
    this._error.hidden = true;
    root.append(this._canvas, this._error);
    this._wt = null;
    this._specs = null; // {params, presets} once the engine is up
    this._forget();
    this._dirty = false;
    this._busy = false;
    this._abort = null;
    this._optimising = false;
    this._recovered = false; // a crash was recovered from since the last good render
    this._observer = new MutationObserver((records) => {
      if (records.some((r) => this._relevant(r.attributeName))) this._schedule();
    });
  }

  connectedCallback() {
    this._observer.observe(this, { attributes: true });
    this._schedule();
  }

  disconnectedCallback() {
    this._observer.disconnect();
    if (this._abort) this._abort.abort();
    if (this._wt) this._wt.terminate();
    this._wt = null;
    this._forget();
  }

  // The engine instance (see wholetone.mjs), e.g. for fix() or exportSvg().
  get wholetone() {
    return this._wt;
  }
  get canvas() {
    return this._canvas;
  }
  exportPng() {
    return this._wt
      ? this._wt.exportPng()
      : Promise.reject(new Error('the element has no engine (not on a page?)'));
  }
  exportSvg() {
    return this._wt
      ? this._wt.exportSvg()
      : Promise.reject(new Error('the element has no engine (not on a page?)'));
  }

  _relevant(name) {
    if (
      name === 'src' ||
      name === 'preset' ||
      name === 'mode' ||
      name === 'abstract-style' ||
      name === 'features' ||
      name === 'fix-features'
    )
      return true;
    if (OWN_ATTRIBUTES.has(name) || name.startsWith('data-') || name.startsWith('aria-')) return false;
    return this._specs ? this._specs.params.some((p) => p.name === name) : true;
  }

  _schedule() {
    this._dirty = true;
    if (this._abort) this._abort.abort();
    if (!this._busy) queueMicrotask(() => this._pump());
  }

  async _pump() {
    if (this._busy) return;
    this._busy = true;
    try {
      while (this._dirty && this.isConnected) {
        this._dirty = false;
        await this._render();
      }
    } finally {
      this._busy = false;
    }
  }

  _setState(s) {
    if (this.getAttribute('state') !== s) this.setAttribute('state', s);
  }

  // Every registry parameter: the default, else the preset's value, else the attribute.
  _values() {
    const values = {};
    for (const p of this._specs.params) values[p.name] = p.default;
    const presetName = this.getAttribute('preset');
    if (presetName) {
      const preset = this._specs.presets.find((p) => p.name === presetName);
      if (!preset) {
        throw new Error(
          `unknown preset '${presetName}' (one of: ${this._specs.presets.map((p) => p.name).join('; ')})`,
        );
      }
      Object.assign(values, preset.values);
    }
    for (const p of this._specs.params) {
      if (!this.hasAttribute(p.name)) continue;
      const v = this.getAttribute(p.name).trim();
      values[p.name] = p.type === 'bool' && v === '' ? 1 : v; // strings: the engine parses them as the CLI does
    }
    return values;
  }

  // What the engine holds: nothing (a new engine, or none).
  _forget() {
    this._loadedSrc = null; // the photo loaded
    this._warning = null; // the loaded photo's decoding warning (malformed EXIF), or null
    this._applied = null; // the parameter values it has, {name: value}
    this._regions = null; // the regions of its segmentation (null: not segmented)
    this._features = null; // the features attribute it has loaded (null: none)
    this._fixFeatures = '[]'; // the fix-features it has applied (JSON of the list)
  }

  // fix-features="1=white,2=black" as a fix list; throws on bad text.
  _featureFixList() {
    const text = (this.getAttribute('fix-features') || '').trim();
    if (!text) return [];
    return text.split(',').map((item) => {
      const m = /^\s*(\d{1,10})\s*=\s*(black|white|free)\s*$/.exec(item);
      if (!m)
        throw new Error(
          `fix-features needs ID=black, ID=white or ID=free, separated by commas, not '${item.trim()}'`,
        );
      return { feature: Number(m[1]), value: m[2] };
    });
  }

  // What it takes to show these values of this photo, from each changed
  // parameter's `apply` (see the top of this file): {load, segment, send},
  // send = the values to set first.
  _plan(values, src) {
    const applied = this._applied;
    const changed = this._specs.params.filter(
      (p) => !applied || String(values[p.name]) !== String(applied[p.name]),
    );
    const needs = (apply) => changed.some((p) => p.apply === apply);
    const load = src !== this._loadedSrc || needs('load');
    const segment = load || this._regions === null || needs('segment');
    const send = {};
    for (const p of changed) send[p.name] = values[p.name];
    // The seed applies as 'restart': sent, it starts a fresh run on the same segmentation.
    if (!segment && (needs('live') || needs('restart'))) send.seed = values.seed;
    return { load, segment, send };
  }

  // The engine died by itself: start a new one and render again, once per
  // successful render (a photo that crashes the engine every time shows the error).
  _onCrash(wt, err) {
    if (this._wt !== wt) return;
    this._wt = null;
    this._forget();
    if (!this.isConnected) return;
    if (this._recovered) {
      this._showError(err);
      return;
    }
    this._recovered = true;
    this._schedule();
  }

  _showError(error) {
    const message = error && error.message ? error.message : String(error);
    this._error.textContent = `wholetone: ${message}`;
    this._error.hidden = false;
    this._setState('error');
    this.dispatchEvent(
      new CustomEvent('wholetone-error', {
        bubbles: true,
        composed: true,
        detail: { message, error },
      }),
    );
  }

  // mode="abstract": the region abstraction (GI 2020) of the photo, its
  // pictures drawn as they come (progressive, issue 16: previews, then the
  // exact one), each announced by 'wholetone-picture' {detail: {stage, of,
  // exact}}; 'wholetone-done' then carries {width, height, stages, warning}.
  async _abstract(wt, values) {
    this._setState('abstracting');
    const own = {};
    for (const p of this._specs.params)
      if (p.group === 'regiongrowth' && p.name !== 'style' && this.hasAttribute(p.name))
        own[p.name] = values[p.name];
    const r = await wt.abstract({
      style: this.getAttribute('abstract-style') || 'modal',
      values: own,
      onPicture: (pic) => {
        if (this._dirty || !this.isConnected) return;
        this._draw({ width: pic.width, height: pic.height, pixels: pic.image.data });
        this.dispatchEvent(
          new CustomEvent('wholetone-picture', {
            bubbles: true,
            composed: true,
            detail: { stage: pic.stage, of: pic.of, exact: pic.exact },
          }),
        );
      },
    });
    if (this._dirty) return;
    this._error.hidden = true;
    this._error.textContent = '';
    this._recovered = false;
    this._setState('done');
    this.dispatchEvent(
      new CustomEvent('wholetone-done', {
        bubbles: true,
        composed: true,
        detail: { width: r.width, height: r.height, stages: r.report.stages, warning: r.warning || null },
      }),
    );
  }

  _onFrame(frame) {
    // The live view while the optimiser runs (frames of an abandoned run are not drawn).
    if (!this._optimising || this._dirty) return;
    this._draw(frame);
  }

  _draw(frame) {
    const c = this._canvas;
    if (c.width !== frame.width) c.width = frame.width;
    if (c.height !== frame.height) c.height = frame.height;
    c.getContext('2d').putImageData(
      new ImageData(new Uint8ClampedArray(frame.pixels), frame.width, frame.height),
      0,
      0,
    );
    c.hidden = false;
  }

  async _render() {
    const src = this.getAttribute('src');
    const ctl = new AbortController();
    this._abort = ctl;
    if (!src) {
      // nothing to show (yet)
      this._canvas.hidden = true;
      this._error.hidden = true;
      this._setState('empty');
      return;
    }
    try {
      if (!this._wt) {
        const wt = createWholetone({
          workerUrl: this.getAttribute('worker-url') || undefined,
          wasmUrl: this.getAttribute('wasm-url') || undefined,
          onFrame: (f) => this._onFrame(f),
          onCrash: (err) => this._onCrash(wt, err),
        });
        this._wt = wt;
      }
      const wt = this._wt;
      this._setState('loading');
      if (!this._specs) this._specs = await wt.ready;
      const values = this._values();
      const plan = this._plan(values, src);
      const features = this.getAttribute('features') || null;
      const fixList = this._featureFixList();
      if (Object.keys(plan.send).length) {
        await wt.setParams(plan.send); // all or nothing: on an error the engine keeps what it had
        this._applied = values;
      }
      if (plan.load) {
        this._loadedSrc = null; // until it loads: a failure is retried at the next render
        this._warning = (await wt.load(src)).warning;
        this._loadedSrc = src;
        this._regions = null;
        this._features = null; // a new photo has no features
      }
      if (this._dirty) return;
      if (features !== this._features) {
        this._features = undefined; // until it loads
        await wt.setFeatures(features === null ? null : new URL(features, document.baseURI).href);
        this._features = features;
        plan.segment = true;
      }
      if (this.getAttribute('mode') === 'abstract') {
        await this._abstract(wt, values);
        return;
      }
      if (plan.segment) {
        // A new segmentation starts the optimiser from the seed.
        this._setState('segmenting');
        this._regions = null; // on a failure, the segmentation no longer matches the values
        this._regions = (await wt.segment()).regions;
      }
      if (this._dirty) return;
      const fixText = JSON.stringify(fixList);
      if (plan.segment ? fixList.length > 0 : fixText !== this._fixFeatures) {
        this._fixFeatures = null; // until it applies
        await wt.setFixes(fixList); // a fresh run from the seed with the pins
        this._fixFeatures = fixText;
      }
      if (plan.segment && !fixList.length) this._fixFeatures = fixText;
      this._setState('optimising');
      this._optimising = true;
      const progress = await wt.optimise({ signal: ctl.signal });
      this._optimising = false;
      const shown = await wt.render(this._canvas);
      this._canvas.hidden = false;
      if (this._dirty) return;
      this._error.hidden = true;
      this._error.textContent = '';
      this._recovered = false;
      this._setState('done');
      this.dispatchEvent(
        new CustomEvent('wholetone-done', {
          bubbles: true,
          composed: true,
          detail: {
            width: shown.width,
            height: shown.height,
            regions: this._regions,
            progress,
            segmented: plan.segment,
            warning: this._warning || null,
            connect: shown.connect,
          },
        }),
      );
    } catch (error) {
      this._optimising = false;
      if ((error && (error.name === 'AbortError' || error.superseded)) || this._dirty || !this.isConnected)
        return; // superseded
      // A crash is handled by _onCrash (which renders again once).
      if (this._wt === null || !this._wt.alive) return;
      this._showError(error);
    }
  }
}

if (typeof customElements !== 'undefined' && !customElements.get('wholetone-image'))
  customElements.define('wholetone-image', WholetoneImage);
