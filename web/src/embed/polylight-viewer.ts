// <polylight-viewer>: one tag that shows a luminaire (an LDT or IES file) lighting a room, rendered by
// the same wasm and wgpu renderer as the app (src/web.rs). Issue 8; docs/embedding.md documents every
// attribute, event and part. Nothing here computes light: this file turns attributes into a scene
// JSON for the wasm `App` and shows what it draws.
import { orbitDrag, orbitZoom, polarPath, formatLux, formatLuminance, isGlossyMethod, type Orbit } from '../logic.ts';
import {
  App, loadWasm, hasWebGpu, sharedDevice, fetchBytes, register, unregister, wake, setWasmUrl, loseSharedDevice, ltcUrl,
  polarSamplesOf, photometryInfo, colormapStops, aimedPose, softwareAdapter, type Drawable,
} from './runtime.ts';
import {
  ROOMS, isPreset, roomFromScene, parseNumberAttr, parseCountAttr, parseAngleAttr, angleDeg, parseSpacing, layout, mountingZ, parseOrbit,
  resolveOrbit, cameraFor, autoExposure, parseView, parseScale, parseFlag, parseInteraction, parseLoading, formatOrbit, maxInside, type Room, type Vec3,
} from './logic.ts';
import { CSS } from './style.ts';

/** Photometry info as `polylight info --json` prints it (the fields the viewer uses). */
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

export interface PolylightLoadDetail { src: string; info: PhotometryInfo; luminaires: number; method: string }
export interface PolylightErrorDetail { message: string; kind: 'src' | 'room' | 'attribute' | 'webgpu' | 'device' }
export interface PolylightChangeDetail { source: 'attribute' | 'interaction'; cameraOrbit: string; view: string; method: string }

const ATTRS = [
  'src', 'room', 'mounting-height', 'spacing', 'rows', 'cols', 'view', 'method', 'camera-orbit', 'poster',
  'loading', 'interaction', 'rotation', 'tilt', 'scale', 'contours',
] as const;

let sheet: CSSStyleSheet | null = null;
function styles(): CSSStyleSheet {
  if (!sheet) {
    sheet = new CSSStyleSheet();
    sheet.replaceSync(CSS);
  }
  return sheet;
}

// Shared observers: "near" starts loading (lazy), "visible" decides who is drawn.
let nearObs: IntersectionObserver | null = null;
let visObs: IntersectionObserver | null = null;
function observers(): { near: IntersectionObserver; vis: IntersectionObserver } {
  nearObs ??= new IntersectionObserver((es) => {
    for (const e of es) if (e.isIntersecting) (e.target as PolylightViewer)._near();
  }, { rootMargin: '300px' });
  visObs ??= new IntersectionObserver((es) => {
    for (const e of es) (e.target as PolylightViewer)._visible(e.isIntersecting);
  });
  return { near: nearObs, vis: visObs };
}

function errText(e: unknown): string {
  return e instanceof Error ? e.message : String(e);
}

/** The last path component of a URL, for naming the file (`…/a.ldt?x` → `a.ldt`). */
function fileName(url: string): string {
  try {
    const p = new URL(url, document.baseURI).pathname;
    return decodeURIComponent(p.slice(p.lastIndexOf('/') + 1)) || 'photometry';
  } catch {
    return 'photometry';
  }
}

interface SceneLum { photometry: string; position: Vec3; nadir: Vec3; c0: Vec3; dimming?: number; polygon?: Vec3[] }

export class PolylightViewer extends HTMLElement implements Drawable {
  static get observedAttributes(): readonly string[] {
    return ATTRS;
  }

  /** Where the shared wasm module comes from (default: `polylight_bg.wasm` next to this script). Set before the first viewer loads. */
  static set wasmUrl(u: string) {
    setWasmUrl(u);
  }

  /** Destroys the page's shared GPU device, as a driver reset would: every viewer shows the loss and recovers. For tests. */
  static simulateDeviceLoss(): void {
    loseSharedDevice();
  }

  private root: ShadowRoot;
  private gpuCanvas: HTMLCanvasElement;
  private polarCanvas: HTMLCanvasElement;
  private posterImg: HTMLImageElement;
  private statusEl: HTMLElement;
  private errorEl: HTMLElement;
  private legendEl: HTMLElement;
  private app: App | null = null;
  private started = false;
  private isVisible = false;
  private dirty = false;
  private accumulating = false;
  private owesFirstFrame = false;
  private applying: Promise<void> | null = null;
  private reapply = false;
  private pendingEvent: 'load' | 'change' | null = null;
  private loadedKey = '';
  private orbit: Orbit | null = null;
  private roomDef: Room = ROOMS.office;
  private lumName = '';
  private polar: Float64Array | null = null;
  private polarMax = 1;
  private fallback = false;
  private _info: PhotometryInfo | null = null;
  private _method = 'cubature';
  private frames = 0;
  private drag: { x: number; y: number; id: number } | null = null;
  private ro: ResizeObserver;

  constructor() {
    super();
    this.root = this.attachShadow({ mode: 'open' });
    this.root.adoptedStyleSheets = [styles()];
    const wrap = document.createElement('div');
    wrap.className = 'wrap';
    wrap.setAttribute('part', 'container');
    this.gpuCanvas = document.createElement('canvas');
    this.gpuCanvas.className = 'gpu';
    this.gpuCanvas.setAttribute('part', 'canvas');
    this.gpuCanvas.setAttribute('role', 'img');
    this.gpuCanvas.tabIndex = 0;
    this.polarCanvas = document.createElement('canvas');
    this.polarCanvas.className = 'polar';
    this.polarCanvas.setAttribute('part', 'polar');
    this.polarCanvas.setAttribute('role', 'img');
    this.polarCanvas.hidden = true;
    this.posterImg = document.createElement('img');
    this.posterImg.className = 'poster';
    this.posterImg.setAttribute('part', 'poster');
    this.posterImg.alt = '';
    this.posterImg.hidden = true;
    this.legendEl = document.createElement('div');
    this.legendEl.className = 'legend';
    this.legendEl.setAttribute('part', 'legend');
    this.legendEl.hidden = true;
    this.statusEl = document.createElement('div');
    this.statusEl.className = 'status';
    this.statusEl.setAttribute('part', 'status');
    this.statusEl.setAttribute('role', 'status');
    this.statusEl.hidden = true;
    this.errorEl = document.createElement('div');
    this.errorEl.className = 'error';
    this.errorEl.setAttribute('part', 'error');
    this.errorEl.setAttribute('role', 'alert');
    this.errorEl.hidden = true;
    wrap.append(this.gpuCanvas, this.polarCanvas, this.posterImg, this.legendEl, this.statusEl, this.errorEl);
    this.root.append(wrap);
    this.ro = new ResizeObserver(() => this.resize());
    this.wireInteraction();
  }

  // ---------- reflected properties ----------
  get src(): string { return this.getAttribute('src') ?? ''; }
  set src(v: string) { this.setAttribute('src', v); }
  get room(): string { return this.getAttribute('room') ?? 'office'; }
  set room(v: string) { this.setAttribute('room', v); }
  get mountingHeight(): number | null { return numOrNull(this.getAttribute('mounting-height')); }
  set mountingHeight(v: number | null) { this.setOrRemove('mounting-height', v); }
  get rotation(): number | null { return angleOrNull(this.getAttribute('rotation')); }
  set rotation(v: number | null) { this.setOrRemove('rotation', v); }
  get tilt(): number | null { return angleOrNull(this.getAttribute('tilt')); }
  set tilt(v: number | null) { this.setOrRemove('tilt', v); }
  get spacing(): string { return this.getAttribute('spacing') ?? ''; }
  set spacing(v: string) { this.setOrRemove('spacing', v); }
  get rows(): number | null { return numOrNull(this.getAttribute('rows')); }
  set rows(v: number | null) { this.setOrRemove('rows', v); }
  get cols(): number | null { return numOrNull(this.getAttribute('cols')); }
  set cols(v: number | null) { this.setOrRemove('cols', v); }
  get view(): string { return this.getAttribute('view') ?? 'shaded'; }
  set view(v: string) { this.setAttribute('view', v); }
  /** The illuminance and luminance views' false-colour scale: "linear" (default) or "log". */
  get scale(): string { return this.getAttribute('scale') ?? 'linear'; }
  set scale(v: string) { this.setAttribute('scale', v); }
  /** Contour lines in the illuminance and luminance views (a boolean attribute; `contours="false"` is off). */
  get contours(): boolean { return parseFlag(this.getAttribute('contours')); }
  set contours(v: boolean) { if (v) this.setAttribute('contours', ''); else this.removeAttribute('contours'); }
  get method(): string { return this.getAttribute('method') ?? 'auto'; }
  set method(v: string) { this.setAttribute('method', v); }
  get cameraOrbit(): string { return this.getAttribute('camera-orbit') ?? ''; }
  set cameraOrbit(v: string) { this.setOrRemove('camera-orbit', v); }
  get poster(): string { return this.getAttribute('poster') ?? ''; }
  set poster(v: string) { this.setOrRemove('poster', v); }
  get loading(): 'lazy' | 'eager' { return this.getAttribute('loading') === 'eager' ? 'eager' : 'lazy'; }
  set loading(v: 'lazy' | 'eager') { this.setAttribute('loading', v); }
  get interaction(): string { return this.getAttribute('interaction') ?? 'orbit'; }
  set interaction(v: string) { this.setAttribute('interaction', v); }

  /** The loaded file's photometry (`polylight info --json`), or null. */
  get info(): PhotometryInfo | null { return this._info; }
  /** The method actually used (`auto` resolves to `cubature` where the wasm does not know it). */
  get resolvedMethod(): string { return this._method; }
  /** The camera as it is now (after the user's orbiting), in `camera-orbit` syntax. */
  get currentOrbit(): string { return this.orbit ? formatOrbit(this.orbit) : ''; }
  /** Frames drawn so far. */
  get frameCount(): number { return this.frames; }
  /** "loading", "ready", "error" or "fallback" (no WebGPU). */
  get state(): string { return this.getAttribute('data-state') ?? 'idle'; }

  /** The scene the viewer shows, as the app's scene JSON (`polylight render` reads it), or null before it is loaded. */
  sceneJson(): string | null {
    return this.app && this.loadedKey ? this.app.sceneJson() : null;
  }

  /** Where world point (x, y, z) (metres, Z up) is seen, in CSS pixels from the element's top-left, or null when behind the camera. */
  projectPoint(x: number, y: number, z: number): [number, number] | null {
    const p = this.app?.project(x, y, z);
    if (!p || p.length < 2) return null;
    return [(p[0]! * this.clientWidth) / this.gpuCanvas.width, (p[1]! * this.clientHeight) / this.gpuCanvas.height];
  }

  private setOrRemove(name: string, v: string | number | null): void {
    if (v === null || v === '') this.removeAttribute(name);
    else this.setAttribute(name, String(v));
  }

  // ---------- lifecycle ----------
  connectedCallback(): void {
    const { near, vis } = observers();
    near.observe(this);
    vis.observe(this);
    this.ro.observe(this);
    register(this);
    this.updatePoster();
    if (this.loading === 'eager') this._near();
  }

  disconnectedCallback(): void {
    const { near, vis } = observers();
    near.unobserve(this);
    vis.unobserve(this);
    this.ro.unobserve(this);
    unregister(this);
    // moved within the page: keep everything; removed: give the GPU resources back
    queueMicrotask(() => {
      if (!this.isConnected && this.app) {
        this.app.free();
        this.app = null;
        this.started = false;
        this.loadedKey = '';
      }
    });
  }

  attributeChangedCallback(name: string, old: string | null, v: string | null): void {
    if (old === v) return;
    if (name === 'poster') this.updatePoster();
    if (name === 'loading' && v === 'eager' && this.isConnected) this._near();
    if (this.started) this.schedule('change');
  }

  /** Near the viewport (or eager): start loading. */
  _near(): void {
    if (this.started || !this.isConnected) return;
    this.started = true;
    this.schedule('load');
  }

  _visible(v: boolean): void {
    this.isVisible = v;
    if (v) wake();
  }

  private setState(s: string): void {
    this.setAttribute('data-state', s);
  }

  private updatePoster(): void {
    const p = this.poster;
    if (p) {
      this.posterImg.loading = this.loading === 'eager' ? 'eager' : 'lazy';
      if (this.posterImg.getAttribute('src') !== p) this.posterImg.src = p;
    }
    this.posterImg.hidden = !p || (this.frames > 0 && !this.fallback);
  }

  // ---------- loading and applying attributes ----------
  private schedule(ev: 'load' | 'change'): void {
    if (ev === 'load' || !this.pendingEvent) this.pendingEvent = ev;
    if (this.applying) {
      this.reapply = true;
      return;
    }
    this.applying = (async () => {
      do {
        this.reapply = false;
        await Promise.resolve(); // batch attribute changes made together
        await this.apply();
      } while (this.reapply);
      this.applying = null;
    })();
  }

  private showError(kind: PolylightErrorDetail['kind'], message: string): void {
    this.errorEl.textContent = message;
    this.errorEl.hidden = false;
    this.statusEl.hidden = true;
    this.setState('error');
    this.dispatchEvent(new CustomEvent<PolylightErrorDetail>('error', { detail: { message, kind } }));
  }

  private clearError(): void {
    this.errorEl.hidden = true;
    this.errorEl.textContent = '';
  }

  private status(msg: string | null): void {
    this.statusEl.textContent = msg ?? '';
    this.statusEl.hidden = !msg;
  }

  private async apply(): Promise<void> {
    const src = this.src;
    if (!src) {
      this.status('no luminaire: set the src attribute to an LDT or IES file');
      return;
    }
    if (this.frames === 0) this.setState('loading');
    this.status(this.frames === 0 ? 'loading…' : null);
    let view;
    let scale;
    try {
      view = parseView(this.getAttribute('view'));
      scale = parseScale(this.getAttribute('scale'));
      parseInteraction(this.getAttribute('interaction'));
      parseLoading(this.getAttribute('loading'));
    } catch (e) {
      this.showError('attribute', errText(e));
      return;
    }
    try {
      await loadWasm();
    } catch (e) {
      this.showError('src', errText(e));
      return;
    }
    if (!hasWebGpu() || this.fallback) {
      await this.showFallback('This browser has no WebGPU, so the lit room cannot be shown.');
      return;
    }
    // the shared device and this canvas's App
    if (!this.app) {
      try {
        const dev = await sharedDevice();
        this.resize();
        this.app = App.createShared(dev, this.gpuCanvas);
        this.loadedKey = '';
      } catch (e) {
        // (the adapter's reason is long and technical: in the status's tooltip, not its text)
        this.statusEl.title = errText(e);
        await this.showFallback('WebGPU is not usable here.');
        return;
      }
    }
    const app = this.app;
    // the photometry and the room
    let bytes: Uint8Array;
    let room: Room;
    const roomAttr = (this.getAttribute('room') ?? 'office').trim() || 'office';
    try {
      bytes = await fetchBytes(new URL(src, document.baseURI).href);
    } catch (e) {
      this.showError('src', errText(e));
      return;
    }
    try {
      if (isPreset(roomAttr)) room = ROOMS[roomAttr];
      else if (!/[/.:]/.test(roomAttr)) {
        // a bare word is a preset's name, not a URL (no request for a typo)
        throw new Error('not a preset room, nor the URL of a scene file (….json)');
      } else {
        const url = new URL(roomAttr, document.baseURI).href;
        room = roomFromScene(JSON.parse(new TextDecoder().decode(await fetchBytes(url))));
      }
    } catch (e) {
      this.showError('room', `room="${roomAttr}": ${errText(e)} (presets: office, corridor, shop)`);
      return;
    }
    if (this.app !== app) return; // replaced meanwhile (device loss)
    const name = fileName(src);
    const key = `${src}\n${name}`;
    let info: PhotometryInfo;
    try {
      info = JSON.parse(app.loadPhotometry(name, bytes)) as PhotometryInfo;
    } catch (e) {
      this.showError('src', errText(e));
      return;
    }
    // a glossy method needs the LTC table first (its own fetch, once per page)
    const wantMethod = (this.getAttribute('method') ?? '').trim();
    if (isGlossyMethod(wantMethod) && !app.hasLtcTable()) {
      try {
        app.setLtcTable(await fetchBytes(ltcUrl()));
      } catch (e) {
        this.showError('attribute', `method="${wantMethod}" needs the LTC table: ${errText(e)}`);
        return;
      }
      if (this.app !== app) return;
    }
    // the array, the camera, the method
    let scene;
    try {
      const rows = parseCountAttr('rows', this.getAttribute('rows')) ?? room.rows;
      const cols = parseCountAttr('cols', this.getAttribute('cols')) ?? room.cols;
      const z = mountingZ(parseNumberAttr('mounting-height', this.getAttribute('mounting-height')), room.size);
      const pos = layout(room.size, rows, cols, z, parseSpacing(this.getAttribute('spacing')));
      const spec = parseOrbit(this.getAttribute('camera-orbit'));
      // keep the user's orbit across other attribute changes, unless camera-orbit itself says otherwise
      const fresh = resolveOrbit(room, spec);
      if (!this.orbit || this.roomDef !== room || this.pendingEvent === 'load' || this.orbitAttr !== this.getAttribute('camera-orbit')) {
        this.orbit = fresh;
      }
      this.orbitAttr = this.getAttribute('camera-orbit');
      this.roomDef = room;
      const method = this.resolveMethod(app, this.getAttribute('method'));
      // every luminaire of the array aimed alike (docs/conventions.md, "Aiming")
      const pose = aimedPose(parseAngleAttr('rotation', this.getAttribute('rotation')), parseAngleAttr('tilt', this.getAttribute('tilt')));
      const nadir: Vec3 = [pose[0] ?? 0, pose[1] ?? 0, pose[2] ?? -1];
      const c0: Vec3 = [pose[3] ?? 1, pose[4] ?? 0, pose[5] ?? 0];
      const lums: SceneLum[] = pos.map((p) => ({ photometry: name, position: p, nadir, c0 }));
      scene = {
        room: { size: room.size, reflectance: room.reflectance },
        boxes: room.boxes,
        luminaires: lums,
        camera: cameraFor(room, this.orbit),
        exposure: autoExposure(info.max_cd, z, room.reflectance.floor),
        method,
      };
      app.setScene(JSON.stringify(scene));
      app.setView(view === 'illuminance' || view === 'luminance' ? view : 'shaded');
      app.setLogScale(scale === 'log');
      app.setContours(this.contours);
      this._method = method;
    } catch (e) {
      this.showError('attribute', errText(e));
      return;
    }
    this._info = info;
    this.lumName = name;
    if (key !== this.loadedKey) {
      this.polar = app.polarSamples(name, 181);
      this.polarMax = Math.max(info.max_cd, 1e-9);
      this.loadedKey = key;
      this.pendingEvent = 'load';
    }
    this.clearError();
    this.status(null);
    this.gpuCanvas.setAttribute('aria-label', `${info.luminaire || name} lighting a ${isPreset(roomAttr) ? roomAttr : 'room'}, ${view} view`);
    this.showView(view);
    this.dirty = true;
    this.owesFirstFrame = this.frames === 0 && this.loading === 'eager';
    // the polar view is drawn now, in 2-D: it is ready (also after an error it replaces) and its
    // event does not wait for a GPU frame
    if (view === 'polar') {
      this.setState('ready');
      this.firePending();
    }
    wake();
  }

  private orbitAttr: string | null = null;

  /** `method`: `auto` where the wasm knows it, else `cubature`; any other name must be known. */
  private resolveMethod(app: App, m: string | null): string {
    const want = (m ?? '').trim() || 'auto';
    try {
      app.setMethod(want);
      return want;
    } catch (e) {
      if (want === 'auto') {
        app.setMethod('cubature');
        return 'cubature';
      }
      throw new Error(`method="${want}": ${errText(e).replace(/^method: /, '')}`);
    }
  }

  private showView(view: string): void {
    const polar = view === 'polar';
    this.gpuCanvas.hidden = polar;
    this.polarCanvas.hidden = !polar;
    if (polar) this.drawPolar();
    this.legendEl.hidden = view !== 'illuminance' && view !== 'luminance';
    this.drawViewLegend();
  }

  /**
   * The false-colour views' legend: lux (illuminance) or cd/m² (luminance: the surfaces and the
   * luminaires seen), from 0 on the linear scale, from the bottom decade on the log one
   * (App.falseColourRange).
   */
  private drawViewLegend(): void {
    if (!this.app || (this.view !== 'illuminance' && this.view !== 'luminance')) return;
    const [lo = 0, hi = 0] = this.app.falseColourRange();
    const fmt = this.view === 'illuminance' ? formatLux : formatLuminance;
    this.drawLegend(lo > 0 ? fmt(lo) : '0', fmt(hi));
  }

  private drawLegend(bottom: string, top: string): void {
    const stops = colormapStops();
    const cols: string[] = [];
    const n = stops.length / 3;
    for (let k = 0; k < n; k++) {
      const c = [0, 1, 2].map((i) => Math.round(255 * Math.min(1, Math.max(0, stops[3 * k + i] ?? 0))));
      cols.push(`rgb(${c.join(',')}) ${((100 * k) / Math.max(n - 1, 1)).toFixed(1)}%`);
    }
    const bar = document.createElement('div');
    bar.className = 'bar';
    bar.style.background = `linear-gradient(to right, ${cols.join(', ')})`;
    const ticks = document.createElement('div');
    ticks.className = 'ticks';
    const a = document.createElement('span');
    a.textContent = bottom;
    const b = document.createElement('span');
    b.textContent = top;
    ticks.append(a, b);
    this.legendEl.replaceChildren(bar, ticks);
  }

  /** Without WebGPU: the poster if there is one, else the polar diagram (parsed by the wasm, drawn in 2-D), and a short message. */
  private async showFallback(message: string): Promise<void> {
    this.fallback = true;
    this.gpuCanvas.hidden = true;
    if (this.poster) {
      this.updatePoster();
      this.polarCanvas.hidden = true;
    } else {
      try {
        const src = this.src;
        const bytes = await fetchBytes(new URL(src, document.baseURI).href);
        const info = JSON.parse(photometryInfo(fileName(src), bytes)) as PhotometryInfo;
        this._info = info;
        this.polar = polarSamplesOf(fileName(src), bytes, 181);
        this.polarMax = Math.max(info.max_cd, 1e-9);
        this.polarCanvas.hidden = false;
        this.resize();
        this.drawPolar();
      } catch (e) {
        this.showError('src', errText(e));
        return;
      }
    }
    this.status(`${message} ${this.poster ? '' : 'Showing the light distribution (polar diagram) instead.'}`.trim());
    // (the state says "fallback" once the fallback and its message are shown, not while the polar
    // diagram's file is still being fetched: a page that waits for the state reads them complete)
    this.setState('fallback');
    this.dispatchEvent(new CustomEvent<PolylightErrorDetail>('error', { detail: { message, kind: 'webgpu' } }));
  }

  /** The polar diagram: C0–C180 (orange) and C90–C270 (blue), intensity rings at 25 % steps of the maximum. */
  private drawPolar(): void {
    const c = this.polarCanvas;
    const g = c.getContext('2d');
    if (!g || !this.polar) return;
    const w = c.width;
    const h = c.height;
    g.clearRect(0, 0, w, h);
    g.fillStyle = '#fff';
    g.fillRect(0, 0, w, h);
    const r = Math.min(w, h) * 0.42;
    const cx = w / 2;
    const cy = h / 2 - r * 0.05;
    g.strokeStyle = '#ccc';
    g.lineWidth = Math.max(1, w / 600);
    for (let k = 1; k <= 4; k++) {
      g.beginPath();
      g.arc(cx, cy, (r * k) / 4, 0, 2 * Math.PI);
      g.stroke();
    }
    for (let a = 0; a < 180; a += 30) {
      const t = (a * Math.PI) / 180;
      g.beginPath();
      g.moveTo(cx - r * Math.sin(t), cy - r * Math.cos(t));
      g.lineTo(cx + r * Math.sin(t), cy + r * Math.cos(t));
      g.stroke();
    }
    const half = this.polar.length / 2;
    // polarPath draws θ = 0 (nadir) at +y: downwards on a canvas, as photometric reports show it.
    // C90–C270 solid blue first, then C0–C180 dashed orange on top: both show where they coincide.
    const lw = Math.max(2, w / 250);
    for (const [k, colour, dash] of [[1, '#1070d0', []], [0, '#e06010', [3 * lw, 2 * lw]]] as const) {
      g.strokeStyle = colour;
      g.lineWidth = lw;
      g.setLineDash(dash);
      g.stroke(new Path2D(polarPath(this.polar.subarray(k * half, (k + 1) * half), this.polarMax, r, cx, cy)));
    }
    g.setLineDash([]);
    g.fillStyle = '#333';
    g.font = `${Math.max(10, Math.round(h / 28))}px system-ui, sans-serif`;
    g.fillText(`${this._info?.luminaire || this.lumName || ''}`.slice(0, 60), 8, h - 26);
    g.fillText(`max ${this.polarMax.toFixed(0)} cd  ·  C0–C180 orange, C90–C270 blue`, 8, h - 8);
  }

  // ---------- drawing (called by the shared loop) ----------
  wantsFrame(): boolean {
    // while an error is shown, no frame (a refinement still running would set the state back to
    // ready under the error); the next successful apply clears it and marks the viewer dirty
    if (!this.app || this.fallback || this.view === 'polar' || !this.errorEl.hidden) return false;
    return (this.dirty || this.accumulating) && (this.isVisible || this.owesFirstFrame);
  }

  drawFrame(): void {
    const app = this.app;
    if (!app) return;
    this.dirty = false;
    this.owesFirstFrame = false;
    try {
      const stats = JSON.parse(app.render()) as { frames: number; accumulating: boolean };
      this.accumulating = stats.accumulating;
    } catch (e) {
      this.accumulating = false;
      this.showError('device', errText(e));
      return;
    }
    this.frames++;
    this.setState('ready');
    this.updatePoster();
    this.drawViewLegend();
    this.firePending();
  }

  gpuDone(): Promise<unknown> | null {
    try {
      return this.app ? (this.app.gpuDone() as Promise<unknown>) : null;
    } catch {
      return null;
    }
  }

  private firePending(): void {
    const ev = this.pendingEvent;
    this.pendingEvent = null;
    if (ev === 'load' && this._info) {
      this.dispatchEvent(new CustomEvent<PolylightLoadDetail>('load', {
        detail: { src: this.src, info: this._info, luminaires: this.app?.luminaireCount() ?? 0, method: this._method },
      }));
    } else if (ev === 'change') {
      this.fireChange('attribute');
    }
  }

  private fireChange(source: 'attribute' | 'interaction'): void {
    this.dispatchEvent(new CustomEvent<PolylightChangeDetail>('change', {
      detail: { source, cameraOrbit: this.currentOrbit, view: this.view, method: this._method },
    }));
  }

  /** The shared device was lost: show it here, then make a new App on the new device. */
  deviceLost(): void {
    try {
      this.app?.free(); // its GPU objects belong to the dead device
    } catch { /* already unusable */ }
    this.app = null;
    this.loadedKey = '';
    this.status('the GPU device was lost; restoring…');
    this.setState('loading');
    if (this.started) this.schedule('change');
  }

  private resize(): void {
    // device pixels: at most 2 per CSS pixel; on a software adapter the GPU canvas gets one per 2×2 CSS pixels
    const dpr = Math.min(window.devicePixelRatio || 1, 2);
    const size = (k: number): [number, number] => [
      Math.max(1, Math.min(Math.round(this.clientWidth * k), 1600)),
      Math.max(1, Math.min(Math.round(this.clientHeight * k), 1600)),
    ];
    const [w, h] = size(softwareAdapter() ? 0.5 : dpr);
    const [pw, ph] = size(dpr);
    const changed = this.gpuCanvas.width !== w || this.gpuCanvas.height !== h;
    if (changed) {
      this.gpuCanvas.width = w;
      this.gpuCanvas.height = h;
    }
    if (this.polarCanvas.width !== pw || this.polarCanvas.height !== ph) {
      this.polarCanvas.width = pw;
      this.polarCanvas.height = ph;
      if (!this.polarCanvas.hidden) this.drawPolar();
    }
    if (this.app && (changed || this.app.luminaireCount() === 0)) {
      try {
        this.app.resize(w, h);
      } catch (e) {
        this.showError('device', errText(e));
        return;
      }
      this.dirty = true;
      wake();
    }
  }

  // ---------- orbit interaction ----------
  private interactive(): boolean {
    try {
      return parseInteraction(this.getAttribute('interaction'));
    } catch {
      return true;
    }
  }

  private setOrbit(o: Orbit): void {
    if (!this.app) return;
    const y = (o.yawDeg * Math.PI) / 180;
    const p = (o.pitchDeg * Math.PI) / 180;
    const far = maxInside(o.target, [Math.cos(p) * Math.cos(y), Math.cos(p) * Math.sin(y), Math.sin(p)], this.roomDef.size);
    this.orbit = { ...o, distance: Math.min(o.distance, far) };
    try {
      this.app.setCamera(JSON.stringify(cameraFor(this.roomDef, this.orbit)));
    } catch {
      return;
    }
    this.dirty = true;
    wake();
  }

  private wireInteraction(): void {
    const c = this.gpuCanvas;
    c.addEventListener('pointerdown', (e) => {
      if (!this.interactive() || !this.orbit) return;
      c.setPointerCapture(e.pointerId);
      this.drag = { x: e.clientX, y: e.clientY, id: e.pointerId };
    });
    c.addEventListener('pointermove', (e) => {
      if (!this.drag || !this.orbit || e.pointerId !== this.drag.id) return;
      const dx = e.clientX - this.drag.x;
      const dy = e.clientY - this.drag.y;
      this.drag.x = e.clientX;
      this.drag.y = e.clientY;
      this.setOrbit(orbitDrag(this.orbit, dx, dy, 'rotate', c.clientHeight));
    });
    const end = (e: PointerEvent): void => {
      if (!this.drag || e.pointerId !== this.drag.id) return;
      this.drag = null;
      this.fireChange('interaction');
    };
    c.addEventListener('pointerup', end);
    c.addEventListener('pointercancel', end);
    // the wheel zooms only while the viewer has focus, so scrolling the page past it never gets caught
    c.addEventListener('wheel', (e) => {
      if (!this.interactive() || !this.orbit || this.root.activeElement !== c) return;
      e.preventDefault();
      this.setOrbit(orbitZoom(this.orbit, e.deltaY, 0.3, 50));
    }, { passive: false });
    c.addEventListener('keydown', (e) => {
      if (!this.interactive() || !this.orbit) return;
      const step: Record<string, [number, number]> = { ArrowLeft: [-10, 0], ArrowRight: [10, 0], ArrowUp: [0, -10], ArrowDown: [0, 10] };
      const s = step[e.key];
      if (!s) return;
      e.preventDefault();
      this.setOrbit(orbitDrag(this.orbit, s[0] / 0.3, s[1] / 0.3, 'rotate', c.clientHeight));
      this.fireChange('interaction');
    });
  }
}

function numOrNull(v: string | null): number | null {
  if (v === null || v.trim() === '') return null;
  const n = Number(v);
  return Number.isFinite(n) ? n : null;
}

if (!customElements.get('polylight-viewer')) customElements.define('polylight-viewer', PolylightViewer);
// (the package's types, with the HTMLElementTagNameMap entry, are web/embed/polylight-viewer.d.ts,
// checked against this class by web/test/unit/embed-types.check.ts)

/** An angle attribute in degrees (`angleDeg`), or null where it is absent or not an angle. */
function angleOrNull(v: string | null): number | null {
  const a = v === null ? NaN : angleDeg(v.trim());
  return Number.isFinite(a) ? a : null;
}
