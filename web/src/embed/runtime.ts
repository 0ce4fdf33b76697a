// What every <polylight-viewer> on a page shares: one wasm module (the app's, public/pkg), one
// WebGPU device (src/web.rs `GpuDevice`; each viewer's `App` is made on it by `App.createShared`),
// one fetch per photometry URL, and one animation-frame loop that draws only the viewers that are
// visible and have something new to show, within a time budget per frame so that many viewers never
// block the page. Module scope only: nothing is put on `window`.
import init, { App, GpuDevice, photometryInfo, polarSamplesOf, colormapStops, aimedPose } from '../../../public/pkg/polylight.js';

export { App, photometryInfo, polarSamplesOf, colormapStops, aimedPose };

let wasmUrl: string | URL | null = null;
let wasmReady: Promise<void> | null = null;

/** Where the wasm module is fetched from; by default next to this script (`polylight_bg.wasm`). */
export function setWasmUrl(u: string | URL): void {
  wasmUrl = u;
}
export function defaultWasmUrl(): URL {
  return new URL('./polylight_bg.wasm', import.meta.url);
}

/** The GGX LTC table of the glossy methods (logic.ts `isGlossyMethod`): `ggx.bin` next to the
 * wasm module (web/build.sh copies public/ltc/ggx.bin there), fetched once per page on first use. */
export function ltcUrl(): string {
  return new URL('./ggx.bin', wasmUrl ?? defaultWasmUrl()).href;
}

/** Instantiates the wasm once per page. */
export function loadWasm(): Promise<void> {
  if (!wasmReady) {
    wasmReady = init({ module_or_path: wasmUrl ?? defaultWasmUrl() }).then(
      () => undefined,
      (e: unknown) => {
        wasmReady = null;
        throw new Error(`cannot load the polylight wasm module: ${e instanceof Error ? e.message : String(e)}`);
      },
    );
  }
  return wasmReady;
}

/** True when the browser exposes WebGPU at all (an adapter may still be refused). */
export function hasWebGpu(): boolean {
  return typeof navigator !== 'undefined' && 'gpu' in navigator && !!(navigator as { gpu?: unknown }).gpu;
}

let device: GpuDevice | null = null;
let devicePending: Promise<GpuDevice> | null = null;
let software = false;

/**
 * True when the adapter is a software one (`isFallbackAdapter`, e.g. SwiftShader): the viewers then
 * draw at half resolution, since every pixel costs the CPU.
 */
export function softwareAdapter(): boolean {
  return software;
}

/** The page's one WebGPU device (a new one after a loss). */
export function sharedDevice(): Promise<GpuDevice> {
  if (device && !device.deviceLost()) return Promise.resolve(device);
  if (!devicePending) {
    devicePending = (async () => {
      await loadWasm();
      try {
        const a = (await (navigator as unknown as { gpu: { requestAdapter(): Promise<{ isFallbackAdapter?: boolean; info?: { isFallbackAdapter?: boolean } } | null> } }).gpu.requestAdapter());
        software = !!(a?.info?.isFallbackAdapter ?? a?.isFallbackAdapter);
      } catch {
        software = false;
      }
      const d = await GpuDevice.create();
      device = d;
      devicePending = null;
      return d;
    })();
    devicePending.catch(() => { devicePending = null; });
  }
  return devicePending;
}

/** The device, when there is one now (for the loop's loss check). */
export function currentDevice(): GpuDevice | null {
  return device;
}

/** Destroys the shared device, as a driver reset would (for testing recovery). */
export function loseSharedDevice(): void {
  device?.loseDevice();
  wake();
}

// ---------- photometry fetches, one per URL ----------
const fetches = new Map<string, Promise<Uint8Array>>();

export function fetchBytes(url: string): Promise<Uint8Array> {
  let p = fetches.get(url);
  if (!p) {
    p = (async () => {
      let r: Response;
      try {
        r = await fetch(url, { mode: 'cors', credentials: 'same-origin' });
      } catch (e) {
        throw new Error(`${url}: cannot fetch (${e instanceof Error ? e.message : String(e)}; another origin must allow CORS)`);
      }
      if (!r.ok) throw new Error(`${url}: HTTP ${r.status}`);
      return new Uint8Array(await r.arrayBuffer());
    })();
    p.catch(() => fetches.delete(url));
    fetches.set(url, p);
  }
  return p;
}

// ---------- the shared frame loop ----------
/** What the loop needs from a viewer. */
export interface Drawable {
  /** true when a frame would show something new and the viewer is visible (or owes its first frame) */
  wantsFrame(): boolean;
  /** draws one frame */
  drawFrame(): void;
  /** the shared device was lost: drop the App, recreate it */
  deviceLost(): void;
  /** a Promise of the GPU finishing all work submitted so far (App.gpuDone), when the viewer has an App */
  gpuDone(): Promise<unknown> | null;
}

const drawables = new Set<Drawable>();
let queue: Drawable[] = [];
let scheduled = false;
/** Main-thread milliseconds per animation frame spent drawing before the rest waits for the next one. */
export const FRAME_BUDGET_MS = 12;
/**
 * Viewers drawn per animation frame at most: 4, and 1 on a software adapter. After a batch the loop
 * waits until the GPU has finished it (`App.gpuDone`: the device and its queue are shared, so one
 * viewer's promise covers every viewer's work) before it draws more:
 * GPU work is queued asynchronously, and a page that queued seconds of it (many viewers on a
 * software adapter) would find its own main thread blocked in the browser's next WebGPU call.
 */
export const DRAWS_PER_FRAME = 4;
let gpuBusy = false;

let lossTimer = 0;

export function register(d: Drawable): void {
  drawables.add(d);
  // a device can be lost while every viewer is idle (no frame asks for the loop): look once a second
  if (!lossTimer) lossTimer = window.setInterval(() => { if (device?.deviceLost()) wake(); }, 1000);
  wake();
}
export function unregister(d: Drawable): void {
  drawables.delete(d);
  queue = queue.filter((q) => q !== d);
  if (drawables.size === 0 && lossTimer) {
    clearInterval(lossTimer);
    lossTimer = 0;
  }
}

/** Asks for a frame (after a change). */
export function wake(): void {
  if (scheduled) return;
  scheduled = true;
  requestAnimationFrame(tick);
}

function tick(): void {
  scheduled = false;
  const dev = currentDevice();
  if (dev && dev.deviceLost()) {
    device = null;
    gpuBusy = false;
    for (const d of drawables) d.deviceLost();
    return;
  }
  // the GPU is still busy with the last batch: its promise wakes the loop
  if (gpuBusy) return;
  // round robin: the viewers not drawn last time go first
  for (const d of drawables) if (!queue.includes(d)) queue.push(d);
  const t0 = performance.now();
  const next: Drawable[] = [];
  const most = software ? 1 : DRAWS_PER_FRAME;
  let more = false;
  let drawn = 0;
  let last: Drawable | null = null;
  while (queue.length) {
    const d = queue.shift()!;
    if (!drawables.has(d)) continue;
    if (!d.wantsFrame()) {
      next.push(d);
      continue;
    }
    if (drawn >= most || performance.now() - t0 > FRAME_BUDGET_MS) {
      queue.unshift(d);
      more = true;
      break;
    }
    d.drawFrame();
    drawn++;
    last = d;
    next.push(d);
    if (d.wantsFrame()) more = true;
  }
  queue = [...queue, ...next];
  const done = drawn ? last?.gpuDone() : null;
  if (done) {
    gpuBusy = true;
    // then look again: for the rest of this batch, and for changes that came meanwhile
    const release = (): void => {
      gpuBusy = false;
      wake();
    };
    done.then(release, release);
  } else if (more) wake();
}
