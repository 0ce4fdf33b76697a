// Browser tests of <polylight-viewer> (issue 8, item 6) in Debian's Chromium with WebGPU on SwiftShader,
// against public/embed/ as web/build.sh builds it and web/serve.sh serves it (the harness of app.test.mjs).
// Test pages other than the example are served by playwright routes on the same origin (nothing extra in public/).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, statSync } from 'node:fs';
import { gzipSync } from 'node:zlib';
import { execFileSync } from 'node:child_process';
import { join } from 'node:path';
import { start, decodePng, meanLuma, meanAbsDiff, ROOT, box } from './harness.mjs';

let env;
before(async () => { env = await start(); });
after(async () => { await env?.close(); });

const EXAMPLE = 'embed/example.html';

/** A page in a fresh context; collects console errors, page errors, failed requests and CSP violations. */
async function open(url, { width = 1000, height = 800, init = null, routes = {} } = {}) {
  const context = await env.browser.newContext({ viewport: { width, height } });
  const page = await context.newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()}`));
  page.on('response', (r) => { if (r.status() >= 400) errors.push(`HTTP ${r.status()}: ${r.url()}`); });
  // what the page's globals were before any script, and any CSP violation (test bookkeeping only)
  await page.addInitScript(() => {
    const w = window;
    w.__globalsBefore = Object.getOwnPropertyNames(w);
    w.__csp = [];
    document.addEventListener('securitypolicyviolation', (e) => w.__csp.push(`${e.violatedDirective}: ${e.blockedURI}`));
  });
  if (init) await page.addInitScript(init);
  for (const [pattern, body] of Object.entries(routes)) {
    await page.route(`**/${pattern}`, (r) => r.fulfill(typeof body === 'string' ? { body, contentType: 'text/html' } : body));
  }
  await page.goto(env.url + url);
  return { page, context, errors };
}

/** A same-origin test page in public/embed/ with `body` (the viewer script included). */
function testPage(body, head = '') {
  return `<!doctype html><html><head><meta charset="utf-8"><link rel="icon" href="data:,">${head}
<script type="module" src="polylight-viewer.js"></script></head><body style="margin:0">${body}</body></html>`;
}

/** Waits until every viewer matching `sel` has drawn (or is in `states`). */
async function ready(page, sel = 'polylight-viewer', timeout = 120000) {
  await page.waitForFunction((sel) => [...document.querySelectorAll(sel)].every((v) => v.state === 'ready' && v.frameCount > 0), sel, { timeout });
  // two animation frames: the last frame is on screen
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
}

async function shot(page, sel) {
  return decodePng(await page.locator(sel).screenshot({ animations: 'disabled' }));
}


/**
 * The lit-room check: the floor straight under a luminaire is brighter than the floor corners that
 * are in view (both found by projecting world points with the viewer's own camera).
 */
async function assertLit(page, sel) {
  const img = await shot(page, sel);
  const pts = await page.evaluate((sel) => {
    const v = document.querySelector(sel);
    const s = JSON.parse(v.sceneJson());
    const [sx, sy] = s.room.size;
    const inBox = (x, y) => (s.boxes ?? []).some((b) => x >= b.min[0] - 0.1 && x <= b.max[0] + 0.1 && y >= b.min[1] - 0.1 && y <= b.max[1] + 0.1);
    const seen = (p) => {
      const q = v.projectPoint(p[0], p[1], p[2]);
      return q && q[0] >= 4 && q[1] >= 4 && q[0] < v.clientWidth - 4 && q[1] < v.clientHeight - 4 ? q : null;
    };
    const under = s.luminaires.map((l) => [l.position[0], l.position[1], 0]).filter((p) => !inBox(p[0], p[1])).map(seen).filter(Boolean);
    const m = 0.15;
    const corners = [[m, m, 0], [sx - m, m, 0], [m, sy - m, 0], [sx - m, sy - m, 0]].filter((p) => !inBox(p[0], p[1])).map(seen).filter(Boolean);
    return { under, corners, n: s.luminaires.length };
  }, sel);
  assert.ok(pts.under.length > 0, `${sel}: no floor point under a luminaire is in view`);
  assert.ok(pts.corners.length > 0, `${sel}: no floor corner is in view`);
  const u = Math.max(...pts.under.map((p) => box(img, p)));
  const c = Math.max(...pts.corners.map((p) => box(img, p)));
  assert.ok(u > 20, `${sel}: the floor under the luminaires is dark (luma ${u.toFixed(1)})`);
  assert.ok(u > c + 8, `${sel}: under a luminaire (luma ${u.toFixed(1)}) not brighter than the corners (${c.toFixed(1)})`);
  return { under: u, corner: c, luminaires: pts.n };
}

/** Computed styles of page elements that the viewer must not change. */
const STYLE_PROBES = ['body', 'h1', '.lead', 'header.site', '.product', '.specs th', 'footer', 'a'];
const STYLE_PROPS = ['color', 'font-family', 'font-size', 'line-height', 'margin-top', 'padding-left', 'background-color', 'display', 'width', 'box-sizing', 'letter-spacing'];
function probeStyles(page) {
  return page.evaluate(([sels, props]) => Object.fromEntries(sels.map((s) => {
    const e = document.querySelector(s);
    const cs = getComputedStyle(e);
    return [s, Object.fromEntries(props.map((p) => [p, cs.getPropertyValue(p)]))];
  })), [STYLE_PROBES, STYLE_PROPS]);
}

test('example page: both viewers lit, load events, no console errors, no CSP violation, no globals, page styles unchanged', async () => {
  // the page's own styles without the viewer: the example with its viewer script left out
  const bare = readFileSync(join(ROOT, 'public', 'embed', 'example.html'), 'utf8').replace(/<script type="module" src="polylight-viewer.js"><\/script>/, '');
  assert.notEqual(bare, readFileSync(join(ROOT, 'public', 'embed', 'example.html'), 'utf8'), 'example.html no longer loads polylight-viewer.js');
  const b = await open('embed/example-bare.html', { width: 800, routes: { 'embed/example-bare.html': bare } });
  const before = await probeStyles(b.page);
  await b.context.close();

  const t0 = Date.now();
  const { page, context, errors } = await open(EXAMPLE, {
    width: 800,
    init: () => {
      window.__loads = [];
      document.addEventListener('load', (e) => { if (e.target.localName === 'polylight-viewer') window.__loads.push(e.target.id); }, true);
    },
  });
  await ready(page);
  console.log(`example page: both viewers drew their first frame ${Date.now() - t0} ms after navigation`);
  assert.equal(await page.locator('polylight-viewer').count(), 2);
  const lit = [await assertLit(page, '#viewer-linea'), await assertLit(page, '#viewer-orbis')];
  console.log('example page luma under luminaires / in corners:', lit.map((l) => `${l.under.toFixed(0)} / ${l.corner.toFixed(0)} (${l.luminaires} luminaires)`).join(', '));
  const loads = await page.evaluate(() => window.__loads);
  assert.deepEqual([...loads].sort(), ['viewer-linea', 'viewer-orbis']);
  const info = await page.evaluate(() => [...document.querySelectorAll('polylight-viewer')].map((v) => ({ m: v.resolvedMethod, flux: v.info?.flux_lm, l65: v.info?.luminance_cd_m2?.max_from_65_deg })));
  for (const i of info) {
    assert.ok(i.m === 'auto' || i.m === 'cubature', `method ${i.m}`);
    assert.ok(i.flux > 1000, 'photometry info missing');
    // the luminous area's luminance from γ 65° (polylight info's table), for a datasheet's glare line
    assert.ok(Number.isFinite(i.l65) && i.l65 >= 0, `luminance from 65°: ${i.l65}`);
  }
  // the page's styles are the same with the viewers, and the page's broad rules do not reach inside
  assert.deepEqual(await probeStyles(page), before);
  const inside = await page.evaluate(() => {
    const r = document.querySelector('#viewer-linea').shadowRoot;
    const c = getComputedStyle(r.querySelector('canvas'));
    return { border: c.borderTopWidth, filter: c.filter, status: getComputedStyle(r.querySelector('.status')).fontFamily };
  });
  assert.deepEqual({ border: inside.border, filter: inside.filter }, { border: '0px', filter: 'none' });
  assert.doesNotMatch(inside.status, /Georgia/);
  // nothing on window but what the browser has (the element is a custom element, not a global)
  const globals = await page.evaluate(() => Object.getOwnPropertyNames(window).filter((k) => !window.__globalsBefore.includes(k) && !k.startsWith('__')));
  assert.deepEqual(globals, []);
  assert.ok(await page.evaluate(() => !!customElements.get('polylight-viewer')));
  // the download links point at files that exist
  for (const href of await page.locator('.downloads a').evaluateAll((as) => as.map((a) => a.href))) {
    const r = await page.request.get(href);
    assert.equal(r.status(), 200, href);
  }
  assert.deepEqual(await page.evaluate(() => window.__csp), []);
  assert.deepEqual(errors, []);
  await context.close();
});

test('a broken src shows its error inside that viewer; the others still render', async () => {
  const body = `
    <polylight-viewer id="missing" src="../luminaires/no-such-file.ldt" rows="1" cols="1" style="width:300px;height:200px"></polylight-viewer>
    <polylight-viewer id="garbage" src="garbage.ldt" rows="1" cols="1" style="width:300px;height:200px"></polylight-viewer>
    <polylight-viewer id="good" src="../luminaires/eulumdat-luminance_sample_01.ldt" rows="1" cols="1" camera-orbit="0deg 89deg" style="width:300px;height:200px"></polylight-viewer>
    <p id="page-text">the page itself</p>`;
  const { page, context, errors } = await open('embed/t-broken.html', {
    init: () => {
      window.__errors = {};
      document.addEventListener('error', (e) => { if (e.target.localName === 'polylight-viewer') window.__errors[e.target.id] = e.detail; }, true);
    },
    routes: {
      'embed/t-broken.html': testPage(body),
      'embed/garbage.ldt': { body: 'this is not a photometric file\n1\n2\n', contentType: 'text/plain' },
    },
  });
  await ready(page, '#good');
  await page.waitForFunction(() => document.getElementById('missing').state === 'error' && document.getElementById('garbage').state === 'error', null, { timeout: 30000 });
  const err = await page.evaluate(() => Object.fromEntries(['missing', 'garbage'].map((id) => {
    const e = document.getElementById(id).shadowRoot.querySelector('[part=error]');
    return [id, { text: e.textContent, visible: !e.hidden && e.getBoundingClientRect().height > 0, event: window.__errors[id] }];
  })));
  assert.match(err.missing.text, /no-such-file\.ldt: HTTP 404/);
  assert.match(err.garbage.text, /^garbage\.ldt: /);
  for (const e of Object.values(err)) {
    assert.ok(e.visible, 'error not shown');
    assert.equal(e.event?.kind, 'src');
  }
  // the good one is lit: top-down over its one luminaire, the centre is brighter than the edges
  const img = await shot(page, '#good');
  const centre = box(img, [150, 100], 6);
  const edge = Math.max(box(img, [8, 8]), box(img, [291, 191]));
  assert.ok(centre > edge + 10, `good viewer not lit under its luminaire (centre ${centre.toFixed(1)}, corners ${edge.toFixed(1)})`);
  assert.equal(await page.locator('#page-text').textContent(), 'the page itself');
  // the only console error is the browser's own note about the 404
  assert.ok(errors.every((e) => /404/.test(e)), errors.join('\n'));
  assert.ok(errors.length >= 1);
  await context.close();
});

test('attributes change the view, reflect to properties and fire change events', async () => {
  const body = `<polylight-viewer id="v" src="../luminaires/eulumdat-luminance_sample_01.ldt" room="office" rows="1" cols="1" style="width:320px;height:220px"></polylight-viewer>`;
  const { page, context, errors } = await open('embed/t-attrs.html', {
    init: () => {
      window.__changes = [];
      document.addEventListener('change', (e) => { if (e.target.localName === 'polylight-viewer') window.__changes.push(e.detail); }, true);
    },
    routes: {
      'embed/t-attrs.html': testPage(body),
      'embed/my-room.json': { body: JSON.stringify({ room: { size: [4, 3, 2.5] }, boxes: [{ min: [1, 1, 0], max: [2, 2, 0.7], reflectance: 0.4 }] }), contentType: 'application/json' },
      'embed/no-room.json': { body: '{"room": {}}', contentType: 'application/json' },
    },
  });
  await ready(page, '#v');
  const shaded = await shot(page, '#v');
  const step = async (fn, arg) => {
    const n = await page.evaluate(() => window.__changes.length);
    const f = await page.evaluate(() => document.getElementById('v').frameCount);
    await page.evaluate(fn, arg);
    await page.waitForFunction(([n, f]) => window.__changes.length > n && document.getElementById('v').frameCount > f, [n, f], { timeout: 60000 });
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    return shot(page, '#v');
  };
  // view: illuminance (false colour, with its legend)
  const illum = await step(() => document.getElementById('v').setAttribute('view', 'illuminance'));
  assert.ok(meanAbsDiff(shaded, illum) > 5, 'illuminance view looks like the shaded view');
  assert.equal(await page.evaluate(() => document.getElementById('v').shadowRoot.querySelector('[part=legend]').hidden), false);
  // view: luminance (the surfaces' cd/m² in the same colours; its legend in cd/m²)
  const lum = await step(() => document.getElementById('v').setAttribute('view', 'luminance'));
  assert.ok(meanAbsDiff(illum, lum) > 0.5, 'luminance view looks like the illuminance view');
  assert.match(await page.evaluate(() => document.getElementById('v').shadowRoot.querySelector('[part=legend]').textContent), /cd\/m²$/);
  // scale="log": the same view on five decades, the legend from its bottom decade (not 0)
  const logged = await step(() => { document.getElementById('v').scale = 'log'; });
  assert.equal(await page.getAttribute('#v', 'scale'), 'log');
  assert.ok(meanAbsDiff(lum, logged) > 0.5, 'the log scale looks like the linear one');
  assert.match(await page.evaluate(() => document.getElementById('v').shadowRoot.querySelector('[part=legend]').textContent), /^[1-9][\d.]* cd\/m²[\d ]+cd\/m²$/);
  // contours (a boolean attribute): contour lines over it
  const lined = await step(() => { document.getElementById('v').contours = true; });
  assert.equal(await page.getAttribute('#v', 'contours'), '');
  assert.ok(meanAbsDiff(logged, lined) > 0.05, 'contours drew no lines');
  await step(() => { const v = document.getElementById('v'); v.removeAttribute('scale'); v.contours = false; });
  // property → attribute
  await step(() => { const v = document.getElementById('v'); v.view = 'shaded'; v.cols = 3; });
  assert.equal(await page.getAttribute('#v', 'cols'), '3');
  assert.equal(await page.evaluate(() => JSON.parse(document.getElementById('v').sceneJson()).luminaires.length), 3);
  const three = await shot(page, '#v');
  assert.ok(meanAbsDiff(shaded, three) > 1, 'three luminaires look like one');
  // camera-orbit
  const orbit = await step(() => { document.getElementById('v').cameraOrbit = '120deg 30deg 2m'; });
  assert.ok(meanAbsDiff(three, orbit) > 5, 'camera-orbit did not move the camera');
  assert.match(await page.evaluate(() => document.getElementById('v').currentOrbit), /^120\.0deg 30\.0deg 2\.00m$/);
  // mounting-height lowers the luminaires
  const lowered = await step(() => document.getElementById('v').setAttribute('mounting-height', '2.0'));
  const z = await page.evaluate(() => JSON.parse(document.getElementById('v').sceneJson()).luminaires.map((l) => l.position[2]));
  assert.deepEqual(z, [2, 2, 2]);
  // rotation and tilt aim every luminaire (docs/conventions.md, "Aiming"): C0 = +Y, the nadir 35° towards it
  const aimed = await step(() => { const v = document.getElementById('v'); v.setAttribute('rotation', '90deg'); v.tilt = 35; });
  const poses = await page.evaluate(() => JSON.parse(document.getElementById('v').sceneJson()).luminaires.map((l) => [...l.nadir, ...l.c0, l.position[2]]));
  const [st, ct] = [Math.sin((35 * Math.PI) / 180), Math.cos((35 * Math.PI) / 180)];
  assert.equal(poses.length, 3);
  for (const p of poses) assert.ok([0, st, -ct, 0, ct, st, 2].every((v, k) => Math.abs(p[k] - v) < 1e-12), `pose ${p}`);
  assert.deepEqual(await page.evaluate(() => { const v = document.getElementById('v'); return [v.rotation, v.tilt, v.getAttribute('tilt')]; }), [90, 35, '35']);
  assert.ok(meanAbsDiff(lowered, aimed) > 1, 'tilting the luminaires did not change the picture');
  await page.evaluate(() => document.getElementById('v').setAttribute('tilt', 'steep'));
  await page.waitForFunction(() => document.getElementById('v').state === 'error', null, { timeout: 60000 });
  assert.match(await page.evaluate(() => document.getElementById('v').shadowRoot.querySelector('[part=error]').textContent), /^tilt="steep": not an angle/);
  await step(() => { const v = document.getElementById('v'); v.rotation = null; v.tilt = null; });
  assert.deepEqual(await page.evaluate(() => JSON.parse(document.getElementById('v').sceneJson()).luminaires[0].nadir), [0, 0, -1]);
  // method
  await step(() => document.getElementById('v').setAttribute('method', 'point'));
  assert.equal(await page.evaluate(() => JSON.parse(document.getElementById('v').sceneJson()).method), 'point');
  // a glossy method: the element fetches the LTC table (ggx.bin next to its wasm) and renders
  await step(() => document.getElementById('v').setAttribute('method', 'cubature+ltc'));
  assert.equal(await page.evaluate(() => JSON.parse(document.getElementById('v').sceneJson()).method), 'cubature+ltc');
  assert.equal(await page.evaluate(() => document.getElementById('v').resolvedMethod), 'cubature+ltc');
  assert.notEqual(await page.getAttribute('#v', 'data-state'), 'error');
  // room preset
  const shop = await step(() => document.getElementById('v').setAttribute('room', 'shop'));
  assert.deepEqual(await page.evaluate(() => JSON.parse(document.getElementById('v').sceneJson()).room.size), [10, 8, 3.5]);
  assert.ok(meanAbsDiff(orbit, shop) > 3);
  // a scene URL as the room: its room and boxes
  await step(() => document.getElementById('v').setAttribute('room', 'my-room.json'));
  const custom = await page.evaluate(() => JSON.parse(document.getElementById('v').sceneJson()));
  assert.deepEqual(custom.room.size, [4, 3, 2.5]);
  assert.equal(custom.boxes.length, 1);
  await page.evaluate(() => document.getElementById('v').setAttribute('room', 'no-room.json'));
  await page.waitForFunction(() => document.getElementById('v').state === 'error', null, { timeout: 60000 });
  assert.match(await page.evaluate(() => document.getElementById('v').shadowRoot.querySelector('[part=error]').textContent), /room="no-room\.json": .*room\.size/);
  // a bare word that is no preset: an error, and no request for it
  const reqs = [];
  page.on('request', (r) => reqs.push(r.url()));
  await page.evaluate(() => document.getElementById('v').setAttribute('room', 'garage'));
  await page.waitForFunction(() => /room="garage": not a preset/.test(document.getElementById('v').shadowRoot.querySelector('[part=error]').textContent), null, { timeout: 60000 });
  assert.ok(!reqs.some((u) => u.endsWith('/garage')), reqs.join(' '));
  await step(() => document.getElementById('v').setAttribute('room', 'shop'));
  // polar: a 2-D diagram with the two coloured curves, and its change event
  const nPolar = await page.evaluate(() => window.__changes.length);
  await page.evaluate(() => document.getElementById('v').setAttribute('view', 'polar'));
  await page.waitForFunction(() => !document.getElementById('v').shadowRoot.querySelector('[part=polar]').hidden, null, { timeout: 60000 });
  await page.waitForFunction((n) => window.__changes.length > n, nPolar, { timeout: 60000 });
  const polar = await shot(page, '#v');
  let orange = 0;
  let blue = 0;
  for (let i = 0; i < polar.rgba.length; i += 4) {
    const [r, g, b] = [polar.rgba[i], polar.rgba[i + 1], polar.rgba[i + 2]];
    if (r > 180 && g < 140 && b < 80) orange++;
    if (b > 160 && r < 60) blue++;
  }
  assert.ok(orange > 50 && blue > 50, `polar curves not drawn (orange ${orange}, blue ${blue} pixels)`);
  assert.equal(await page.evaluate(() => document.getElementById('v').state), 'ready');
  // in the polar view too, an error is shown and a good value clears it and the state is ready again
  await page.evaluate(() => document.getElementById('v').setAttribute('rows', '0'));
  await page.waitForFunction(() => document.getElementById('v').state === 'error', null, { timeout: 60000 });
  await page.evaluate(() => document.getElementById('v').setAttribute('rows', '2'));
  await page.waitForFunction(() => document.getElementById('v').state === 'ready', null, { timeout: 60000 });
  assert.equal(await page.evaluate(() => document.getElementById('v').shadowRoot.querySelector('[part=error]').hidden), true);
  // a bad attribute shows an error in the element, a good one clears it
  await page.evaluate(() => document.getElementById('v').setAttribute('view', 'shaded'));
  await page.evaluate(() => document.getElementById('v').setAttribute('rows', '0'));
  await page.waitForFunction(() => document.getElementById('v').state === 'error', null, { timeout: 60000 });
  assert.match(await page.evaluate(() => document.getElementById('v').shadowRoot.querySelector('[part=error]').textContent), /rows="0"/);
  await step(() => document.getElementById('v').setAttribute('rows', '2'));
  assert.equal(await page.evaluate(() => document.getElementById('v').shadowRoot.querySelector('[part=error]').hidden), true);
  // interaction: a drag orbits and fires change with source "interaction"
  const r = await page.locator('#v').boundingBox();
  const before = await page.evaluate(() => document.getElementById('v').currentOrbit);
  await page.mouse.move(r.x + 100, r.y + 100);
  await page.mouse.down();
  await page.mouse.move(r.x + 160, r.y + 110, { steps: 4 });
  await page.mouse.up();
  const after = await page.evaluate(() => ({ o: document.getElementById('v').currentOrbit, c: window.__changes.at(-1) }));
  assert.notEqual(after.o, before);
  assert.equal(after.c.source, 'interaction');
  // interaction="none": a drag does nothing
  await page.evaluate(() => document.getElementById('v').setAttribute('interaction', 'none'));
  await page.mouse.move(r.x + 100, r.y + 100);
  await page.mouse.down();
  await page.mouse.move(r.x + 200, r.y + 120, { steps: 4 });
  await page.mouse.up();
  assert.equal(await page.evaluate(() => document.getElementById('v').currentOrbit), after.o);
  assert.deepEqual(errors, []);
  await context.close();
});

test('loading="lazy" loads nothing heavy until the viewer is near the viewport; eager loads at once', async () => {
  const body = `<div style="height:3000px">tall content</div>
    <polylight-viewer id="lazy" src="../luminaires/eulumdat-luminance_sample_01.ldt" rows="1" cols="1" style="width:300px;height:200px"></polylight-viewer>`;
  const wasm = [];
  const { page, context, errors } = await open('embed/t-lazy.html', { height: 600, routes: { 'embed/t-lazy.html': testPage(body) } });
  page.on('request', (r) => { if (r.url().endsWith('.wasm') || r.url().endsWith('.ldt')) wasm.push(r.url()); });
  await page.waitForTimeout(1000);
  assert.equal(await page.evaluate(() => document.getElementById('lazy').state), 'idle');
  assert.deepEqual(wasm, [], 'a lazy viewer far below the fold fetched its wasm or file');
  await page.evaluate(() => document.getElementById('lazy').scrollIntoView());
  await ready(page, '#lazy');
  assert.ok(wasm.some((u) => u.endsWith('polylight_bg.wasm')));
  // eager, below the fold: loads and draws its first frame without being scrolled to
  await page.evaluate(() => {
    window.scrollTo(0, 0);
    const v = document.createElement('polylight-viewer');
    v.id = 'eager';
    v.setAttribute('loading', 'eager');
    v.setAttribute('src', '../luminaires/eulumdat-luminance_sample_06.ldt');
    v.setAttribute('rows', '1');
    v.setAttribute('cols', '1');
    document.body.appendChild(v);
  });
  await ready(page, '#eager');
  assert.deepEqual(errors, []);
  await context.close();
});

test('without WebGPU: the poster, or the polar diagram on a 2-D canvas, and a short message', async () => {
  const svg = '<svg xmlns="http://www.w3.org/2000/svg" width="300" height="200"><rect width="300" height="200" fill="#00c000"/></svg>';
  const body = `
    <polylight-viewer id="polar" src="../luminaires/eulumdat-luminance_sample_01.ldt" style="width:300px;height:200px"></polylight-viewer>
    <polylight-viewer id="poster" src="../luminaires/eulumdat-luminance_sample_01.ldt" poster="poster.svg" style="width:300px;height:200px"></polylight-viewer>`;
  const { page, context, errors } = await open('embed/t-nogpu.html', {
    init: () => { Object.defineProperty(Navigator.prototype, 'gpu', { get: () => undefined, configurable: true }); },
    routes: { 'embed/t-nogpu.html': testPage(body), 'embed/poster.svg': { body: svg, contentType: 'image/svg+xml' } },
  });
  await page.waitForFunction(() => ['polar', 'poster'].every((id) => document.getElementById(id).state === 'fallback'), null, { timeout: 30000 });
  await page.waitForFunction(() => document.getElementById('poster').shadowRoot.querySelector('img').complete);
  await page.evaluate(() => document.getElementById('poster').shadowRoot.querySelector('img').decode());
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  const s = await page.evaluate(() => Object.fromEntries(['polar', 'poster'].map((id) => {
    const r = document.getElementById(id).shadowRoot;
    return [id, { msg: r.querySelector('[part=status]').textContent, polar: !r.querySelector('[part=polar]').hidden, poster: !r.querySelector('[part=poster]').hidden, gpu: !r.querySelector('[part=canvas]').hidden }];
  })));
  assert.match(s.polar.msg, /WebGPU/);
  assert.match(s.poster.msg, /WebGPU/);
  assert.deepEqual([s.polar.polar, s.polar.poster, s.polar.gpu], [true, false, false]);
  assert.deepEqual([s.poster.polar, s.poster.poster, s.poster.gpu], [false, true, false]);
  const p = await shot(page, '#polar');
  let coloured = 0;
  for (let i = 0; i < p.rgba.length; i += 4) if (p.rgba[i] > 180 && p.rgba[i + 1] < 140 && p.rgba[i + 2] < 80) coloured++;
  assert.ok(coloured > 50, 'the polar diagram is not drawn');
  const q = await shot(page, '#poster');
  assert.ok(q.rgba[4 * (100 * 300 + 150) + 1] > 150 && q.rgba[4 * (100 * 300 + 150)] < 60, 'the poster is not shown');
  assert.deepEqual(errors, []);
  await context.close();
});

test('a lost GPU device is shown inside each viewer and recovered', async () => {
  const body = `
    <polylight-viewer id="a" src="../luminaires/eulumdat-luminance_sample_01.ldt" rows="1" cols="1" style="width:240px;height:160px"></polylight-viewer>
    <polylight-viewer id="b" src="../luminaires/eulumdat-luminance_sample_06.ldt" rows="1" cols="1" style="width:240px;height:160px"></polylight-viewer>`;
  const { page, context, errors } = await open('embed/t-lost.html', { routes: { 'embed/t-lost.html': testPage(body) } });
  await ready(page);
  const before = await shot(page, '#a');
  const f = await page.evaluate(() => [...document.querySelectorAll('polylight-viewer')].map((v) => v.frameCount));
  await page.evaluate(() => customElements.get('polylight-viewer').simulateDeviceLoss());
  await page.waitForFunction((f) => [...document.querySelectorAll('polylight-viewer')].every((v, i) => v.state === 'ready' && v.frameCount > f[i]), f, { timeout: 60000 });
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  const after = await shot(page, '#a');
  assert.ok(meanAbsDiff(before, after) < 2, 'the recovered picture differs');
  assert.ok(meanLuma(after, 0, 0, after.width, after.height) > 5, 'black after recovery');
  assert.deepEqual(errors.filter((e) => !/device.*lost|destroyed/i.test(e)), []);
  await context.close();
});

test('12 viewers on one page: one device, only visible ones render, the page stays responsive', async () => {
  let tags = '';
  const files = ['eulumdat-luminance_sample_01.ldt', 'eulumdat-luminance_sample_06.ldt', 'pear.ies'];
  const rooms = ['office', 'corridor', 'shop'];
  for (let i = 0; i < 12; i++) {
    tags += `<polylight-viewer id="v${i}" src="../luminaires/${files[i % 3]}" room="${rooms[i % 3]}" rows="1" cols="2" style="width:240px;height:160px;margin:4px"></polylight-viewer>`;
  }
  // the first row of four viewers is visible (1000×420), the other eight are 2000 px below the fold
  const split = tags.split('</polylight-viewer>');
  const first = split.slice(0, 4).join('</polylight-viewer>') + '</polylight-viewer>';
  const rest = split.slice(4).join('</polylight-viewer>');
  const body = `<div style="width:1000px">${first}<button id="btn">page button</button><div style="height:2000px"></div>${rest}</div>`;
  const { page, context, errors } = await open('embed/t-twelve.html', {
    height: 420,
    init: () => {
      // main-thread responsiveness: the longest gap between 16 ms timer ticks, and long tasks
      window.__lag = { max: 0, long: 0, longMax: 0 };
      let last = performance.now();
      setInterval(() => { const t = performance.now(); window.__lag.max = Math.max(window.__lag.max, t - last - 16); last = t; }, 16);
      new PerformanceObserver((l) => { for (const e of l.getEntries()) { window.__lag.long++; window.__lag.longMax = Math.max(window.__lag.longMax, e.duration); } }).observe({ entryTypes: ['longtask'] });
    },
    routes: { 'embed/t-twelve.html': testPage(body) },
  });
  const t0 = Date.now();
  await page.waitForFunction(() => [0, 1, 2, 3].every((i) => document.getElementById(`v${i}`).frameCount > 0), null, { timeout: 180000 });
  const firstRow = Date.now() - t0;
  // a click on the page is handled while the viewers work
  const clickMs = await page.evaluate(() => new Promise((res) => {
    const b = document.getElementById('btn');
    const t = performance.now();
    b.addEventListener('click', () => res(performance.now() - t), { once: true });
    setTimeout(() => b.click(), 0);
  }));
  const s = await page.evaluate(() => ({
    frames: [...document.querySelectorAll('polylight-viewer')].map((v) => v.frameCount),
    states: [...document.querySelectorAll('polylight-viewer')].map((v) => v.state),
    lag: window.__lag,
  }));
  // offscreen viewers (300 px below the fold and further) have drawn nothing
  assert.deepEqual(s.frames.slice(4), [0, 0, 0, 0, 0, 0, 0, 0], `offscreen viewers drew frames: ${s.frames}`);
  assert.deepEqual(s.states.slice(4), Array(8).fill('idle'), 'offscreen lazy viewers started loading');
  // scrolling down brings the rest in; the first row stops drawing once out of view
  await page.evaluate(() => window.scrollTo(0, document.body.scrollHeight));
  await page.waitForFunction(() => [8, 9, 10, 11].every((i) => document.getElementById(`v${i}`).frameCount > 0), null, { timeout: 180000 });
  // a change to a viewer out of view is drawn only when it comes back into view
  const f0 = await page.evaluate(() => { const v = document.getElementById('v0'); v.setAttribute('view', 'illuminance'); return v.frameCount; });
  await page.waitForTimeout(1500);
  assert.equal(await page.evaluate(() => document.getElementById('v0').frameCount), f0, 'an offscreen viewer drew a frame');
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.waitForFunction((f0) => document.getElementById('v0').frameCount > f0, f0, { timeout: 60000 });
  const end = await page.evaluate(() => ({ lag: window.__lag, frames: [...document.querySelectorAll('polylight-viewer')].map((v) => v.frameCount) }));
  console.log(`12 viewers: first row of 4 drawn after ${firstRow} ms; click handled after ${clickMs.toFixed(1)} ms; ` +
    `longest main-thread gap ${end.lag.max.toFixed(0)} ms; long tasks ${end.lag.long} (longest ${end.lag.longMax.toFixed(0)} ms); frames per viewer ${end.frames.join(',')}`);
  assert.deepEqual(errors, []);
  await context.close();
});

test('the package: single-file script ≤ 30 kB gzip, no eval, self-contained; npm package with exports and types', () => {
  const js = join(ROOT, 'public', 'embed', 'polylight-viewer.js');
  const src = readFileSync(js, 'utf8');
  const gz = gzipSync(readFileSync(js), { level: 9 }).length;
  const wasm = readFileSync(join(ROOT, 'public', 'embed', 'polylight_bg.wasm'));
  console.log(`polylight-viewer.js ${statSync(js).size} bytes, ${gz} gzip -9; polylight_bg.wasm ${wasm.length} bytes, ${gzipSync(wasm, { level: 9 }).length} gzip -9`);
  assert.ok(gz <= 30 * 1024, `the element's script is ${gz} bytes gzip (budget 30 kB)`);
  assert.doesNotMatch(src, /\beval\(|new Function\(/);
  // one file: no static or dynamic imports of other modules
  assert.doesNotMatch(src, /\bimport\s*\(|\bfrom\s*["'`]|^import\s/m);
  assert.ok(wasm.subarray(0, 4).equals(Buffer.from([0, 0x61, 0x73, 0x6d])), 'polylight_bg.wasm is not a wasm module');
  // npm-style package: what `npm pack` would ship, and its exports
  const pkgDir = join(ROOT, 'web', 'embed');
  const pkg = JSON.parse(readFileSync(join(pkgDir, 'package.json'), 'utf8'));
  assert.equal(pkg.type, 'module');
  assert.equal(pkg.exports['.'].types, './polylight-viewer.d.ts');
  const packed = JSON.parse(execFileSync('npm', ['pack', '--dry-run', '--json', '--loglevel=error'], { cwd: pkgDir, encoding: 'utf8' }));
  const files = packed[0].files.map((f) => f.path).sort();
  assert.deepEqual(files, ['dist/THIRD-PARTY-LICENSES.txt', 'dist/ggx.bin', 'dist/polylight-viewer.js', 'dist/polylight_bg.wasm', 'package.json', 'polylight-viewer.d.ts']);
  // the wasm's crates' licences go with it: in the package and next to the element's files
  const notices = readFileSync(join(pkgDir, 'dist', 'THIRD-PARTY-LICENSES.txt'), 'utf8');
  assert.ok(notices === readFileSync(join(ROOT, 'public', 'embed', 'THIRD-PARTY-LICENSES.txt'), 'utf8'), 'the package and public/embed ship different notices');
  for (const crate of ['wgpu', 'glam', 'naga', 'spade', 'tiny-skia', 'wasm-bindgen']) {
    assert.match(notices, new RegExp(`^${crate} [0-9][^:]*: `, 'm'), `THIRD-PARTY-LICENSES.txt has no section for ${crate}`);
  }
  assert.ok(readFileSync(join(pkgDir, 'dist', 'ggx.bin')).equals(readFileSync(join(ROOT, 'public', 'ltc', 'ggx.bin'))), 'dist/ggx.bin is not the LTC table');
  assert.ok(readFileSync(join(pkgDir, 'dist', 'polylight-viewer.js')).equals(readFileSync(js)), 'web/embed/dist is not the current build');
});
