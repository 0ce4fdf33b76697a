// Browser-test harness: serves public/ with web/serve.sh (what `make serve` runs) on a free port and
// drives Debian's Chromium through playwright-core with the flags that make WebGPU show pixels here
// (../shared/toolchain.md). Never downloads a browser. The app must have been built by web/build.sh
// (`npm test` does that first).
import { chromium } from 'playwright-core';
import { spawn, execFileSync } from 'node:child_process';
import { createServer } from 'node:net';
import { existsSync, readFileSync } from 'node:fs';
import { inflateSync } from 'node:zlib';
import { join, dirname, basename } from 'node:path';
import { fileURLToPath } from 'node:url';
import assert from 'node:assert/strict';

export const WEB = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
export const ROOT = join(WEB, '..');
export const CHROMIUM = process.env.CHROMIUM ?? '/usr/bin/chromium';
export const FLAGS = [
  '--headless=new', '--no-sandbox', '--enable-unsafe-webgpu', '--enable-features=Vulkan',
  '--use-vulkan=swiftshader', '--use-gl=angle', '--use-angle=swiftshader',
];

function freePort() {
  return new Promise((resolve, reject) => {
    const s = createServer();
    s.unref();
    s.on('error', reject);
    s.listen(0, '127.0.0.1', () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
  });
}

async function waitForServer(url, ms) {
  const end = Date.now() + ms;
  for (;;) {
    try {
      const r = await fetch(url);
      if (r.ok) return;
    } catch { /* not up yet */ }
    if (Date.now() > end) throw new Error(`server at ${url} did not come up in ${ms} ms`);
    await new Promise((r) => setTimeout(r, 100));
  }
}

/** Starts the server and the browser; returns { url, browser, close }. */
export async function start() {
  if (!existsSync(join(ROOT, 'public', 'pkg', 'polylight_bg.wasm')) || !existsSync(join(ROOT, 'public', 'app.js'))) {
    throw new Error('the app is not built: run `bash web/build.sh` (npm test does)');
  }
  if (!existsSync(CHROMIUM)) throw new Error(`no Chromium at ${CHROMIUM} (apt-get install chromium)`);
  const port = await freePort();
  const server = spawn('bash', [join(WEB, 'serve.sh'), String(port)], { stdio: ['ignore', 'ignore', 'pipe'], detached: true });
  let serverErr = '';
  server.stderr.on('data', (d) => { serverErr += d; });
  const url = `http://127.0.0.1:${port}/`;
  try {
    await waitForServer(url, 10000);
  } catch (e) {
    try { process.kill(-server.pid); } catch { /* gone */ }
    throw new Error(`${e.message}\n${serverErr}`);
  }
  const browser = await chromium.launch({ executablePath: CHROMIUM, args: FLAGS });
  return {
    url,
    browser,
    async close() {
      await browser.close();
      try { process.kill(-server.pid, 'SIGTERM'); } catch { /* gone */ }
    },
  };
}

/** Opens the app in a fresh context and waits until it has drawn a frame. Collects console errors. */
export async function openApp(env, { hash = '', width = 480, height = 300 } = {}) {
  const context = await env.browser.newContext({ viewport: { width, height } });
  const page = await context.newPage();
  // a software adapter on a busy machine can take many seconds per frame
  page.setDefaultTimeout(180000);
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()}`));
  page.on('response', (r) => { if (r.status() >= 400) errors.push(`HTTP ${r.status()}: ${r.url()}`); });
  await page.goto(env.url + hash);
  await page.waitForFunction(() => window.polylight?.ready && window.polylight.frames > 0, null, { timeout: 180000 });
  return { page, context, errors };
}

/**
 * Waits until every change has been drawn at its final resolution (for progressive methods: `n`
 * more frames), then two animation frames so that the last frame is on screen.
 */
export async function settle(page, n = 2) {
  // first the change at its final resolution (web/src/main.ts: progressive resolution), then
  // the frame drawn (or n more frames of a progressive method)
  await page.waitForFunction(() => !window.polylight.refining(), null, { timeout: 180000, polling: 'raf' });
  const f0 = await page.evaluate(() => window.polylight.frames);
  await page.waitForFunction(
    ([f, n]) => !window.polylight.busy() || window.polylight.frames >= f + n,
    [f0, n],
    { timeout: 180000, polling: 'raf' },
  );
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
}

/** Overlays on the canvas (panel, alert, lux readout, legend, error line) are hidden while the picture is captured. */
export const HIDE_OVERLAYS = '#panel, #alert, #lux, #legend, #error-stats, #overlay, #drop-hint { visibility: hidden !important; }';

/** Screenshot of the canvas (what the page shows, overlays hidden) as { width, height, rgba }. */
export async function canvasPixels(page) {
  const png = await page.locator('#viewport').screenshot({ style: HIDE_OVERLAYS, animations: 'disabled', timeout: 180000 });
  return decodePng(png);
}

/** Mean luminance (0–255) of an axis-aligned box of pixels. */
export function meanLuma(img, x0, y0, x1, y1) {
  let s = 0;
  let n = 0;
  for (let y = Math.max(0, Math.floor(y0)); y < Math.min(img.height, Math.ceil(y1)); y++) {
    for (let x = Math.max(0, Math.floor(x0)); x < Math.min(img.width, Math.ceil(x1)); x++) {
      const i = 4 * (y * img.width + x);
      s += 0.2126 * img.rgba[i] + 0.7152 * img.rgba[i + 1] + 0.0722 * img.rgba[i + 2];
      n++;
    }
  }
  return n ? s / n : 0;
}

/** Mean absolute per-channel difference of two images of the same size. */
export function meanAbsDiff(a, b) {
  if (a.width !== b.width || a.height !== b.height) throw new Error('image sizes differ');
  let s = 0;
  for (let i = 0; i < a.rgba.length; i += 4) {
    s += Math.abs(a.rgba[i] - b.rgba[i]) + Math.abs(a.rgba[i + 1] - b.rgba[i + 1]) + Math.abs(a.rgba[i + 2] - b.rgba[i + 2]);
  }
  return s / (3 * a.width * a.height);
}

/** Minimal PNG decoder (8-bit RGB/RGBA, non-interlaced: what Chromium's screenshots are). */
export function decodePng(buf) {
  const sig = [137, 80, 78, 71, 13, 10, 26, 10];
  if (!sig.every((v, i) => buf[i] === v)) throw new Error('not a PNG');
  let p = 8;
  let width = 0, height = 0, ct = 0, depth = 0, interlace = 0;
  const idat = [];
  while (p < buf.length) {
    const len = buf.readUInt32BE(p);
    const type = buf.toString('latin1', p + 4, p + 8);
    const data = buf.subarray(p + 8, p + 8 + len);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0); height = data.readUInt32BE(4);
      depth = data[8]; ct = data[9]; interlace = data[12];
    } else if (type === 'IDAT') idat.push(data);
    else if (type === 'IEND') break;
    p += 12 + len;
  }
  if (depth !== 8 || (ct !== 2 && ct !== 6) || interlace !== 0) throw new Error(`unsupported PNG (depth ${depth}, colour type ${ct})`);
  const bpp = ct === 6 ? 4 : 3;
  const raw = inflateSync(Buffer.concat(idat));
  const stride = width * bpp;
  const out = new Uint8Array(width * height * 4);
  const prev = new Uint8Array(stride);
  const cur = new Uint8Array(stride);
  for (let y = 0; y < height; y++) {
    const f = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; x++) {
      const a = x >= bpp ? cur[x - bpp] : 0;
      const b = prev[x];
      const c = x >= bpp ? prev[x - bpp] : 0;
      let v = line[x];
      if (f === 1) v += a;
      else if (f === 2) v += b;
      else if (f === 3) v += (a + b) >> 1;
      else if (f === 4) {
        const pp = a + b - c, pa = Math.abs(pp - a), pb = Math.abs(pp - b), pc = Math.abs(pp - c);
        v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      cur[x] = v & 255;
    }
    for (let x = 0; x < width; x++) {
      out[4 * (y * width + x)] = cur[x * bpp];
      out[4 * (y * width + x) + 1] = cur[x * bpp + 1];
      out[4 * (y * width + x) + 2] = cur[x * bpp + 2];
      out[4 * (y * width + x) + 3] = bpp === 4 ? cur[x * bpp + 3] : 255;
    }
    prev.set(cur);
  }
  return { width, height, rgba: out };
}

/** The native `polylight` binary (debug), built on first use with the project's target dir
 * (or $POLYLIGHT_BIN when set). */
let bin = null;
export function polylightBin() {
  if (bin) return bin;
  if (process.env.POLYLIGHT_BIN) return (bin = process.env.POLYLIGHT_BIN);
  const target = process.env.CARGO_TARGET_DIR ?? join(ROOT, 'target');
  execFileSync('cargo', ['build', '--quiet', '--bin', 'polylight'], { cwd: ROOT, stdio: 'inherit' });
  bin = join(target, 'debug', 'polylight');
  return bin;
}

export function readData(name) {
  return readFileSync(join(ROOT, 'tests', 'data', name));
}

/** Mean luminance of the (2r + 1)² box of pixels around (x, y). */
export function box(img, [x, y], r = 3) {
  return meanLuma(img, x - r, y - r, x + r + 1, y + r + 1);
}

/** Device pixel → CSS pixel of the app's canvas (the screenshot and the mouse are in CSS pixels). */
export async function toCss(page, p) {
  return page.evaluate(([x, y]) => {
    const c = document.getElementById('viewport');
    return [(x * c.clientWidth) / c.width, (y * c.clientHeight) / c.height];
  }, p);
}

/** Where world point w is seen, in CSS pixels of the app's canvas. */
export async function seen(page, w) {
  const p = await page.evaluate((w) => window.polylight.app().project(w[0], w[1], w[2]), w);
  assert.ok(p, `world point ${w} is not in view`);
  return toCss(page, [p[0], p[1]]);
}

/** The GPU's lux at world point w (App.project, App.pixelInfo), with the surface point and normal it shaded. */
export async function luxAt(page, w) {
  const dev = await page.evaluate((w) => window.polylight.app().project(w[0], w[1], w[2]), w);
  assert.ok(dev, `world point ${w} is not in view`);
  return JSON.parse(await page.evaluate(([x, y]) => window.polylight.app().pixelInfo(x, y), dev));
}

/**
 * Σ over the scene's luminaires of dimming × `polylight shade` at (point, normal) by `method`
 * (photometry paths of the scene are relative to public/scenes; library names are in public/luminaires,
 * or in tests/data for a file a test loaded).
 */
export function shadeSum(scene, point, normal, method) {
  const lines = scene.luminaires.map((l) => JSON.stringify({
    photometry: [join(ROOT, 'public', 'luminaires', basename(l.photometry)), join(ROOT, 'tests', 'data', basename(l.photometry))].find((f) => existsSync(f)),
    luminaire: { position: l.position, nadir: l.nadir, c0: l.c0, ...(l.polygon ? { polygon: l.polygon } : {}) },
    point, normal, methods: [method],
  }));
  const out = execFileSync(polylightBin(), ['shade'], { input: lines.join('\n') + '\n' }).toString().trim().split('\n');
  assert.equal(out.length, lines.length);
  return out.reduce((s, line, i) => {
    const r = JSON.parse(line);
    assert.ok(r.illuminance_lx, `polylight shade: ${line}`);
    return s + (scene.luminaires[i].dimming ?? 1) * r.illuminance_lx[method];
  }, 0);
}
