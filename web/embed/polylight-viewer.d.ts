// Types of the `polylight-viewer` package (web/embed): the custom element <polylight-viewer>.
// Importing the module defines the element (side effect); it exports the class and the event types.
// docs/embedding.md documents every attribute, property, event and part.

/** Photometry of the loaded file, as `polylight info --json` prints it (fields the viewer uses). */
export interface PhotometryInfo {
  manufacturer: string;
  luminaire: string;
  flux_lm: number;
  beam_angle_deg: number;
  max_cd: number;
  format: string;
  /** The luminous area's luminance I/(A·cos γ), cd/m²: `values[c][g]` for `c_deg` × `gamma_deg`, the largest from γ 65° (EN 12464-1's screen-work limits); null without a luminous area. */
  luminance_cd_m2: { gamma_deg: number[]; c_deg: number[]; values: number[][]; max_from_65_deg: number; max_from_65_deg_c_deg: number } | null;
}

/** `load`: the luminaire is shown (after its first frame). */
export interface PolylightLoadDetail { src: string; info: PhotometryInfo; luminaires: number; method: string }
/** `error`: a bad src, room or attribute; no WebGPU (the fallback is shown); a GPU device problem. */
export interface PolylightErrorDetail { message: string; kind: 'src' | 'room' | 'attribute' | 'webgpu' | 'device' }
/** `change`: an attribute change or the user's orbiting has been drawn. */
export interface PolylightChangeDetail { source: 'attribute' | 'interaction'; cameraOrbit: string; view: string; method: string }

export declare class PolylightViewer extends HTMLElement {
  static readonly observedAttributes: readonly string[];
  /** Where the shared wasm module comes from (default: polylight_bg.wasm next to the script). Set before the first viewer loads. */
  static set wasmUrl(u: string);
  /** Destroys the page's shared GPU device, as a driver reset would (for tests): every viewer shows it and recovers. */
  static simulateDeviceLoss(): void;

  /** LDT or IES URL (same origin, or another origin that allows CORS). */
  src: string;
  /** "office" | "corridor" | "shop" or a scene JSON URL (its room and boxes). Default "office". */
  room: string;
  /** Height of the luminous plane above the floor, metres; null: recessed in the ceiling. */
  mountingHeight: number | null;
  /** Degrees: C0 of every luminaire turned about the vertical from +X (counter-clockwise seen from above); null: 0. */
  rotation: number | null;
  /** Degrees: every luminaire's nadir tilted from straight down towards its C0 (aim a spot or a floodlight); null: 0. */
  tilt: number | null;
  /** "S" or "SX SY" metres between luminaires; "" fills the room evenly. */
  spacing: string;
  /** Luminaires along Y (1–20); null: the room's default. */
  rows: number | null;
  /** Luminaires along X (1–20); null: the room's default. */
  cols: number | null;
  /** "shaded" | "illuminance" | "luminance" | "polar". */
  view: string;
  /** The illuminance and luminance views' false-colour scale: "linear" (default) | "log" (3 decades of lux; 5 of cd/m², the surfaces and the luminaires seen). */
  scale: string;
  /** Contour lines in the illuminance and luminance views (boolean attribute `contours`): every tenth of the linear scale, at 1, 2, 5 × 10ⁿ on the log one. */
  contours: boolean;
  /** A `polylight shade` method name; default "auto" (→ "cubature" where the wasm has no "auto"). */
  method: string;
  /** "YAW PITCH DISTANCE", e.g. "-35deg 20deg 4m"; parts may be "auto". */
  cameraOrbit: string;
  /** Image URL shown until the first frame and without WebGPU. */
  poster: string;
  /** "lazy" (default: loads when near the viewport) | "eager". */
  loading: 'lazy' | 'eager';
  /** "orbit" (default) | "none". */
  interaction: string;

  /** The loaded file's photometry, or null. */
  readonly info: PhotometryInfo | null;
  /** The method in use. */
  readonly resolvedMethod: string;
  /** The camera now (after the user's orbiting), in camera-orbit syntax. */
  readonly currentOrbit: string;
  /** Frames drawn so far. */
  readonly frameCount: number;
  /** "idle" | "loading" | "ready" | "error" | "fallback" (also the `data-state` attribute). */
  readonly state: string;
  /** The scene shown, as polylight's scene JSON (for "open in the app" links), or null before loading. */
  sceneJson(): string | null;
  /** Where world point (x, y, z) (metres, Z up) is seen, in CSS pixels from the element's top-left. */
  projectPoint(x: number, y: number, z: number): [number, number] | null;

  addEventListener(type: 'load', listener: (ev: CustomEvent<PolylightLoadDetail>) => void, options?: boolean | AddEventListenerOptions): void;
  addEventListener(type: 'error', listener: (ev: CustomEvent<PolylightErrorDetail>) => void, options?: boolean | AddEventListenerOptions): void;
  addEventListener(type: 'change', listener: (ev: CustomEvent<PolylightChangeDetail>) => void, options?: boolean | AddEventListenerOptions): void;
  addEventListener(type: string, listener: EventListenerOrEventListenerObject, options?: boolean | AddEventListenerOptions): void;
}

declare global {
  interface HTMLElementTagNameMap {
    'polylight-viewer': PolylightViewer;
  }
}
