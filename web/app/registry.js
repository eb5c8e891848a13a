// registry.js - what the studio reads from the engine's parameter registry
// (paramSpecs(): every parameter's name, type, default, range, label, help,
// group, `apply`, `methods` and `styles`). The studio decides from these
// alone what a control does; nothing here restates which parameter is which.
// DOM-free, so node tests import it (tests/node/studio-modules.test.mjs).
//
// spec.apply says how a change takes effect:
//   live     the running optimisation at once, with a reheat (energy, optimiser options)
//   restart  a new optimisation run on the same segmentation at once (seed, algorithm, ...)
//   picture  only the finished picture (post-processing): the next frame
//   export   only the traced SVG (the tracer's options): the next Download SVG
//   segment  needs a new segmentation (the segmenter and its parameters, region limits)
//   load     the next photo (decoding limits)
//   abstraction  only the region-abstraction mode's styles
// spec.methods: the segmenters a parameter belongs to (empty: not a segmenter's own).
// spec.styles: the abstraction styles that read it (empty: none).

// What the studio does with a change, by `apply`: send it to the engine at
// once (coalesced per animation frame), re-segment after it, or keep it for
// the next photo. Abstraction parameters belong to the abstraction mode.
export const sendsAtOnce = (spec) => ['live', 'restart', 'picture', 'export'].includes(spec.apply);
export const resegments = (spec) => spec.apply === 'segment';
export const nextPhoto = (spec) => spec.apply === 'load';

// What "Reset to defaults" resets: everything that changes the optimisation
// or the picture of the current segmentation (not the segmenter, not limits).
export const resetByDefaults = sendsAtOnce;

// The note each control shows, so a user knows what moving it does.
export const APPLY_NOTES = {
  live: { text: 'applies live', title: 'Changes the running optimisation at once (with a small reheat).' },
  restart: { text: 'restarts the run', title: 'Starts a new optimisation run on the same segmentation.' },
  picture: {
    text: 'redraws the result',
    title: 'Changes only the finished picture; the optimisation is kept.',
  },
  export: { text: 'downloads', title: 'Changes only the downloads (the traced SVG and the full-size PNG).' },
  segment: { text: 're-segments', title: 'Segments the photo again, then optimises anew.' },
  load: { text: 'next photo', title: 'Takes effect when the next photo is opened.' },
};

// The wasm engine has no threads: the native CLI's thread count ("threads"
// group) would only make the page's abstraction grow in one lane, so the
// studio shows no control for it.
export const shownInStudio = (spec) => spec.group !== 'threads';

// The region-abstraction mode's parameters: those its styles read.
export const isAbstractionParam = (spec) => spec.styles.length > 0 && shownInStudio(spec);

// A segmenter's own parameters show only while that segmenter is chosen.
export const belongsToMethod = (spec, method) => spec.methods.length === 0 || spec.methods.includes(method);

// The default as the studio keeps values: enum choices by name, numbers as numbers.
export const defaultValue = (spec) => (spec.type === 'enum' ? spec.choices[spec.default] : spec.default);
export const enumText = (spec, v) => (spec.type === 'enum' && typeof v === 'number' ? spec.choices[v] : v);
