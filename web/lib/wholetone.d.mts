// Types of the embedding API (web/lib/wholetone.mjs). The parameter and
// preset names come from ../engine/params.d.mts, generated from the engine's
// parameter registry when the wasm module is built (scripts/gen-types.mjs).
import type { ParamName, ParamValues, PresetName, ParamGroup } from '../engine/params.mjs';

export type { ParamName, ParamValues, PresetName, ParamGroup };

/** How a parameter change takes effect (a registry entry's `apply`). */
export type ParamApply = 'live' | 'restart' | 'picture' | 'export' | 'segment' | 'load' | 'abstraction';

/** One registry entry, as `(await wt.ready).params` lists them. */
export interface ParamSpec {
  name: ParamName;
  type: 'int' | 'float' | 'bool' | 'enum';
  default: number;
  /** The default the page and the element use when it differs from the CLI's. */
  interactiveDefault?: number;
  min: number;
  max: number;
  step: number;
  label: string;
  help: string;
  group: ParamGroup;
  /** The choice names of an enum (its value is the index). */
  choices?: string[];
  apply: ParamApply;
  /** The segmenters this parameter belongs to (empty: not a segmenter's own). */
  methods: string[];
  /** The abstraction styles that read it (empty: none). */
  styles: string[];
}

export interface Preset {
  name: PresetName;
  description: string;
  values: Partial<Record<ParamName, number>>;
}

/** What `wt.ready` resolves with. */
export interface EngineInfo {
  version: string;
  params: ParamSpec[];
  presets: Preset[];
}

/** A photo: a URL (relative to the page), a Blob, bytes, or decoded pixels. */
export type PhotoSource =
  | string
  | URL
  | Blob
  | ArrayBuffer
  | ArrayBufferView
  | ImageData
  | ImageBitmap
  | HTMLImageElement
  | HTMLCanvasElement
  | OffscreenCanvas;

export interface LoadResult {
  /** The photo as displayed (EXIF orientation applied); every coordinate is in these pixels. */
  width: number;
  height: number;
  /** The size the optimiser works at and frames come in ("working-pixels"). */
  workingWidth: number;
  workingHeight: number;
  /** The file's EXIF Orientation tag, 1..8, or 0 for none or decoded pixels. */
  orientation: number;
  /** Whether the pixels were turned. */
  oriented: boolean;
  /** A one-line decoding warning (e.g. malformed EXIF, ignored), or null. */
  warning: string | null;
}

export interface SegmentResult {
  regions: number;
  edges: number;
  ms: number;
  workingWidth: number;
  workingHeight: number;
}

/** The energy and its terms (Xu & Kaplan 2008). */
export interface EnergyBreakdown {
  total: number;
  col: number;
  area: number;
  alike: number;
  opp: number;
  group: number;
}

/** The optimiser's progress: onProgress() gets it, optimise() resolves with the last. */
export interface Progress {
  temperature: number;
  energy: EnergyBreakdown;
  best: EnergyBreakdown;
  steps: number;
  visits: number;
  sinceBest: number;
  run: number;
  phase: string;
  /** True once converged. */
  done: boolean;
  /** Whether the optimiser is still running. */
  running: boolean;
}

export interface OptimiseOptions {
  /** Called about every 90 ms while it runs. */
  onProgress?: (progress: Progress) => void;
  /** abort() rejects the promise with a DOMException 'AbortError' and pauses the optimiser. */
  signal?: AbortSignal;
}

/** 'islands': the result with, under `connect`, the islands before bridging in red and the bridges and frame in blue. */
export type View = 'result' | 'segments' | 'mean' | 'original' | 'islands';

/** What `connect` (black or white) did to the picture: the report's "connect" object. */
export interface ConnectReport {
  colour: 'black' | 'white';
  frame: number;
  bridgeWidth: number;
  /** Pieces of the colour apart from the main one (the frame's, or the largest), before bridging. */
  islands: number;
  islandPixels: number;
  bridges: number;
  /** Pixels along the bridges' centre lines, in all. */
  bridgeLength: number;
  paintedPixels: number;
  /** Regions of the other colour turned to the colour whole, where that was cheaper than a strip. */
  regionFlips: number;
  flippedPixels: number;
  /** Pixels of the colour narrower than 2 pixels, removed. */
  thinPixels: number;
  /** Pieces after bridging: 1 (0 when the picture has none of the colour and no frame). */
  pieces: number;
  links: { from: number; to: number; length: number }[];
  flips: { region: number; from: number; to: number }[];
}
export type FixValue = 'black' | 'white' | 'free' | 'cycle';
export type AbstractStyle = 'modal' | 'rdp' | 'fourier' | 'bw' | 'palette';

export interface Fix {
  x: number;
  y: number;
  value: 'black' | 'white' | 'free';
}

/** Every region of a high-level feature pinned (fixing by feature). */
export interface FeatureFix {
  /** An id of the feature map (>= 0). */
  feature: number;
  value: 'black' | 'white';
  /** Regions of the current segmentation in the feature. */
  regions: number;
}

export interface FixResult {
  /** The region under the pixel. */
  region: number;
  /** Its value now. */
  value: 'black' | 'white' | 'free';
  /** Every fix of the session (photo pixels). */
  fixes: Fix[];
  /** Every fix by feature. */
  featureFixes: FeatureFix[];
}

export interface FixFeatureResult {
  feature: number;
  value: 'black' | 'white' | 'free';
  fixes: Fix[];
  featureFixes: FeatureFix[];
}

/** One entry of a fix list (the CLI's --fix format). */
export type FixListEntry =
  | { x: number; y: number; value: 'black' | 'white' | 'free' }
  | { region: number; value: 'black' | 'white' | 'free' }
  | { feature: number; value: 'black' | 'white' | 'free' };

/** A feature map: a label image file, or one id per photo pixel (negative = none). */
export type FeatureSource =
  string | URL | Blob | ArrayBuffer | ArrayBufferView | { width: number; height: number; values: Int32Array };

export interface FeaturesResult {
  /** The map's feature ids, ascending. */
  ids: number[];
  /** The fixes by feature kept (those whose id the new map has). */
  featureFixes: FeatureFix[];
}

export interface RenderResult {
  width: number;
  height: number;
  view: View;
  /** For 'result' and 'islands': what `connect` did, or null when it is none. */
  connect: ConnectReport | null;
}

/** A live frame the optimiser pushed (createWholetone's onFrame). */
export interface Frame {
  width: number;
  height: number;
  view: View;
  /** RGBA bytes. */
  pixels: ArrayBuffer;
}

/** One picture of a progressive abstraction (onPicture). */
export interface AbstractPicture {
  stage: number;
  of: number;
  /** True for the final, exact picture. */
  exact: boolean;
  budget: number;
  ms: number;
  width: number;
  height: number;
  image: ImageData;
}

/** One stage of a progressive abstraction, in its report. */
export interface AbstractStage {
  stage: number;
  of: number;
  exact: boolean;
  budget: number;
  ms: number;
  seeds: number;
  pixelsVisited: number;
  lanes?: number;
  [field: string]: unknown;
}

/** The abstraction's report (as the CLI's `--report` writes it, plus lanes and stages). */
export interface AbstractReport {
  width: number;
  height: number;
  workingWidth: number;
  workingHeight: number;
  style: AbstractStyle;
  seeds: { count: number; [field: string]: unknown };
  regions: { beforeFlattening: number; afterFlattening: number; [field: string]: unknown };
  pixelsVisited: number;
  timings: { abstract: number; [stage: string]: number | number[] };
  lanes: number;
  stages: AbstractStage[];
  [field: string]: unknown;
}

export interface AbstractOptions {
  style?: AbstractStyle;
  /** The registry's "regiongrowth" parameters. */
  values?: ParamValues;
  /** The palette style's reference image file. */
  reference?: ArrayBuffer | Blob;
  onPicture?: (picture: AbstractPicture) => void;
  onProgress?: (progress: { done: number; total: number }) => void;
}

export interface AbstractResult {
  width: number;
  height: number;
  image: ImageData;
  png: Blob;
  /** The traced SVG text (rdp and fourier styles), else null. */
  svg: string | null;
  report: AbstractReport;
  warning: string | null;
}

export interface WholetoneOptions {
  /** Where web/worker/worker.mjs is (default: next to the API, as a bundler placed it). */
  workerUrl?: string | URL;
  /** Where web/engine/wholetone.wasm is (default: next to the worker). */
  wasmUrl?: string | URL;
  /** Every frame the optimiser pushes while it runs (the live view). */
  onFrame?: (frame: Frame) => void;
  /** The engine died by itself (a wasm trap, a failed start); not after terminate(). */
  onCrash?: (error: Error) => void;
}

/** One engine in its own Web Worker. Every method returns a promise. */
export interface Wholetone {
  /** Resolves when the engine is up; rejects with the reason if it cannot start. */
  readonly ready: Promise<EngineInfo>;
  /** False once terminated or crashed (every call then rejects). */
  readonly alive: boolean;
  load(source: PhotoSource): Promise<LoadResult>;
  /** Validated together, all or nothing. */
  setParams(values: ParamValues): Promise<void>;
  preset(name: PresetName): Promise<void>;
  segment(params?: ParamValues): Promise<SegmentResult>;
  optimise(options?: OptimiseOptions): Promise<Progress>;
  abstract(options?: AbstractOptions): Promise<AbstractResult>;
  pause(): Promise<void>;
  restart(seed: number): Promise<void>;
  fix(x: number, y: number, value?: FixValue): Promise<FixResult>;
  /** High-level features for the next segment(); null removes them. */
  setFeatures(source: FeatureSource | null): Promise<FeaturesResult>;
  /** Pins every region of feature `id`, kept through re-segmentations. */
  fixFeature(id: number, value: 'black' | 'white' | 'free'): Promise<FixFeatureResult>;
  /** Replaces every fix with a fix list; a fresh run with them pinned. */
  setFixes(list: FixListEntry[]): Promise<{ fixes: Fix[]; featureFixes: FeatureFix[] }>;
  /** Drops every fix, by point and by feature. */
  clearFixes(): Promise<void>;
  frame(view?: View): Promise<ImageData>;
  render(
    canvas:
      HTMLCanvasElement | OffscreenCanvas | CanvasRenderingContext2D | OffscreenCanvasRenderingContext2D,
    view?: View,
  ): Promise<RenderResult>;
  exportPng(): Promise<Blob>;
  exportSvg(): Promise<Blob>;
  terminate(): void;
  /** Diagnostics: makes the engine trap, as a crash inside wasm would. */
  selfTest(kind?: 'trap'): Promise<void>;
}

/**
 * Where the engine's files are for every instance created afterwards that does
 * not say (for bundlers that do not follow workers: esbuild, Rollup).
 */
export function setDefaults(urls: { workerUrl?: string | URL | null; wasmUrl?: string | URL | null }): void;

/** Starts an engine (synchronously; the engine loads in the background). */
export function createWholetone(options?: WholetoneOptions): Wholetone;
