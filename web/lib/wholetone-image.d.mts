// Types of the <wholetone-image> element (web/lib/wholetone-image.mjs).
import type {
  ParamName,
  PresetName,
  Progress,
  Wholetone,
  AbstractStage,
  ConnectReport,
} from './wholetone.mjs';

/** The element's `state` attribute. */
export type WholetoneImageState =
  'empty' | 'loading' | 'segmenting' | 'optimising' | 'abstracting' | 'done' | 'error';

/**
 * Its attributes (all strings, as in HTML): its own, and every registry
 * parameter under its CLI name.
 */
export type WholetoneImageAttributes = {
  src?: string;
  preset?: PresetName;
  mode?: 'abstract';
  'abstract-style'?: 'modal' | 'rdp' | 'fourier' | 'bw';
  /** Where web/worker/worker.mjs is, when a bundler did not place it. */
  'worker-url'?: string;
  /** Where web/engine/wholetone.wasm is, when a bundler did not place it. */
  'wasm-url'?: string;
  /** A label image of the photo's size (same origin): each grey or colour is one feature. */
  features?: string;
  /** "1=white,2=black": every region of those features pinned. */
  'fix-features'?: string;
  /** Set by the element. */
  state?: WholetoneImageState;
} & { [name in ParamName]?: string };

/** `wholetone-done` after a black-and-white render. */
export interface WholetoneDoneDetail {
  width: number;
  height: number;
  regions: number | null;
  progress: Progress;
  /** Whether this render segmented the photo anew. */
  segmented: boolean;
  warning: string | null;
  /** What the `connect` attribute did (islands, bridges), or null when it is none. */
  connect: ConnectReport | null;
}
/** `wholetone-done` after an abstraction (mode="abstract"). */
export interface WholetoneAbstractDoneDetail {
  width: number;
  height: number;
  stages: AbstractStage[];
  warning: string | null;
}
export interface WholetoneErrorDetail {
  message: string;
  error: unknown;
}
export interface WholetonePictureDetail {
  stage: number;
  of: number;
  exact: boolean;
}

export interface WholetoneImageEventMap extends HTMLElementEventMap {
  'wholetone-done': CustomEvent<WholetoneDoneDetail | WholetoneAbstractDoneDetail>;
  'wholetone-error': CustomEvent<WholetoneErrorDetail>;
  'wholetone-picture': CustomEvent<WholetonePictureDetail>;
}

export class WholetoneImage extends HTMLElement {
  /** The element's engine (null before it starts and after it is removed). */
  readonly wholetone: Wholetone | null;
  /** The canvas in its shadow root (part "canvas"). */
  readonly canvas: HTMLCanvasElement;
  exportPng(): Promise<Blob>;
  exportSvg(): Promise<Blob>;
  addEventListener<K extends keyof WholetoneImageEventMap>(
    type: K,
    listener: (this: WholetoneImage, ev: WholetoneImageEventMap[K]) => unknown,
    options?: boolean | AddEventListenerOptions,
  ): void;
  addEventListener(
    type: string,
    listener: EventListenerOrEventListenerObject,
    options?: boolean | AddEventListenerOptions,
  ): void;
  removeEventListener<K extends keyof WholetoneImageEventMap>(
    type: K,
    listener: (this: WholetoneImage, ev: WholetoneImageEventMap[K]) => unknown,
    options?: boolean | EventListenerOptions,
  ): void;
  removeEventListener(
    type: string,
    listener: EventListenerOrEventListenerObject,
    options?: boolean | EventListenerOptions,
  ): void;
}

declare global {
  interface HTMLElementTagNameMap {
    'wholetone-image': WholetoneImage;
  }
}
