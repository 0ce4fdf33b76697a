// Unit tests of <polylight-viewer>'s pure logic (web/src/embed/logic.ts).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  ROOMS, isPreset, roomFromScene, parseNumberAttr, parseCountAttr, parseAngleAttr, parseSpacing, layout, mountingZ, parseOrbit,
  formatOrbit, maxInside, resolveOrbit, cameraFor, autoExposure, parseView, parseScale, parseFlag, parseInteraction, parseLoading, type Vec3,
} from '../../src/embed/logic.ts';

test('room presets: office, corridor, shop; boxes inside the room', () => {
  assert.deepEqual(Object.keys(ROOMS).sort(), ['corridor', 'office', 'shop']);
  assert.ok(isPreset('shop'));
  assert.ok(!isPreset('toString'));
  assert.ok(!isPreset('https://example.com/scene.json'));
  for (const r of Object.values(ROOMS)) {
    for (const b of r.boxes) {
      for (let k = 0; k < 3; k++) {
        assert.ok(b.min[k]! >= 0 && b.max[k]! <= r.size[k]! && b.min[k]! < b.max[k]!, JSON.stringify(b));
      }
    }
  }
});

test('a scene URL gives the room; bad sizes are one clear error', () => {
  const r = roomFromScene({ room: { size: [5, 3, 2.5], reflectance: { floor: 0.3 } }, boxes: [{ min: [0, 0, 0], max: [1, 1, 1], reflectance: 0.5 }] });
  assert.deepEqual(r.size, [5, 3, 2.5]);
  assert.equal(r.reflectance.floor, 0.3);
  assert.equal(r.reflectance.walls, 0.5);
  assert.equal(r.boxes.length, 1);
  assert.throws(() => roomFromScene({ room: { size: [5, -3, 2] } }), /room\.size/);
  assert.throws(() => roomFromScene({}), /room\.size/);
});

test('rotation and tilt: degrees or radians, absent is 0, anything else one error naming the attribute', () => {
  assert.equal(parseAngleAttr('tilt', null), 0);
  assert.equal(parseAngleAttr('tilt', ''), 0);
  assert.equal(parseAngleAttr('tilt', '30'), 30);
  assert.equal(parseAngleAttr('tilt', ' -12.5deg '), -12.5);
  assert.ok(Math.abs(parseAngleAttr('rotation', '0.5rad') - 28.64788975654116) < 1e-12);
  assert.throws(() => parseAngleAttr('tilt', 'steep'), /^Error: tilt="steep": not an angle/);
  assert.throws(() => parseAngleAttr('rotation', '1e999'), /rotation="1e999"/);
  assert.throws(() => parseAngleAttr('tilt', '30 deg'), /tilt="30 deg"/);
});

test('number, count and spacing attributes', () => {
  assert.equal(parseNumberAttr('mounting-height', null), null);
  assert.equal(parseNumberAttr('mounting-height', ' '), null);
  assert.equal(parseNumberAttr('mounting-height', '2.5'), 2.5);
  assert.equal(parseNumberAttr('mounting-height', '2.5m'), 2.5);
  assert.throws(() => parseNumberAttr('mounting-height', 'high'), /mounting-height="high"/);
  assert.equal(parseCountAttr('rows', '3'), 3);
  assert.throws(() => parseCountAttr('rows', '0'), /rows="0"/);
  assert.throws(() => parseCountAttr('cols', '2.5'), /cols="2.5"/);
  assert.throws(() => parseCountAttr('cols', '21'), /1 to 20/);
  assert.deepEqual(parseSpacing('2'), [2, 2]);
  assert.deepEqual(parseSpacing('2.4 1.8'), [2.4, 1.8]);
  assert.deepEqual(parseSpacing('2.4m,1.8m'), [2.4, 1.8]);
  assert.equal(parseSpacing(null), null);
  assert.throws(() => parseSpacing('0'), /spacing="0"/);
  assert.throws(() => parseSpacing('1 2 3'), /spacing/);
});

test('array layout: even fill without spacing, centred at the pitch with one, inside the walls', () => {
  const size: Vec3 = [6, 4, 2.8];
  const even = layout(size, 2, 3, 2.7, null);
  assert.equal(even.length, 6);
  assert.deepEqual(even[0], [1, 1, 2.7]);
  assert.deepEqual(even[5], [5, 3, 2.7]);
  const pitched = layout(size, 1, 3, 2.7, [1.5, 1.5]);
  assert.deepEqual(pitched.map((p) => p[0]), [1.5, 3, 4.5]);
  assert.deepEqual(pitched.map((p) => p[1]), [2, 2, 2]);
  // too wide a pitch: kept 5 cm inside the walls
  const wide = layout(size, 1, 2, 2.7, [10, 1]);
  assert.deepEqual(wide.map((p) => p[0]), [0.05, 5.95]);
});

test('mounting height: recessed by default, must lie inside the room', () => {
  assert.equal(mountingZ(null, [6, 4, 2.8]), 2.798);
  assert.equal(mountingZ(2.2, [6, 4, 2.8]), 2.2);
  assert.throws(() => mountingZ(3.5, [6, 4, 2.8]), /mounting-height="3.5"/);
  assert.throws(() => mountingZ(0, [6, 4, 2.8]), /mounting-height/);
});

test('camera-orbit parsing and formatting', () => {
  assert.deepEqual(parseOrbit('-35deg 20deg 4m'), { yawDeg: -35, pitchDeg: 20, distance: 4 });
  assert.deepEqual(parseOrbit('30 auto'), { yawDeg: 30, pitchDeg: null, distance: null });
  const r = parseOrbit(`${Math.PI / 2}rad 0deg`);
  assert.ok(Math.abs(r.yawDeg! - 90) < 1e-9);
  assert.deepEqual(parseOrbit(null), { yawDeg: null, pitchDeg: null, distance: null });
  assert.throws(() => parseOrbit('left 20deg'), /yaw "left"/);
  assert.throws(() => parseOrbit('0deg 0deg -2m'), /distance/);
  assert.throws(() => parseOrbit('1 2 3 4'), /camera-orbit/);
  assert.equal(formatOrbit({ target: [0, 0, 0], yawDeg: 12.345, pitchDeg: -3, distance: 2 }), '12.3deg -3.0deg 2.00m');
});

test('the camera stays inside the room', () => {
  assert.ok(Math.abs(maxInside([3, 2, 1], [1, 0, 0], [6, 4, 3], 0.1) - 2.9) < 1e-12);
  assert.ok(Math.abs(maxInside([3, 2, 1], [0, 0, -1], [6, 4, 3], 0.1) - 0.9) < 1e-12);
  for (const room of Object.values(ROOMS)) {
    for (const yaw of [0, 45, 135, -90, 200]) {
      const o = resolveOrbit(room, { yawDeg: yaw, pitchDeg: 30, distance: 100 });
      const c = cameraFor(room, o);
      for (let k = 0; k < 3; k++) assert.ok(c.position[k]! > 0 && c.position[k]! < room.size[k]!, `${yaw}: ${c.position}`);
      assert.deepEqual(c.target, o.target);
    }
    // a short distance is kept
    assert.equal(resolveOrbit(room, { yawDeg: 0, pitchDeg: 0, distance: 0.5 }).distance, 0.5);
  }
});

test('auto exposure: a brighter luminaire or a lower mounting gets less exposure', () => {
  const e = autoExposure(1000, 2.8, 0.2);
  assert.ok(e > 0 && Number.isFinite(e));
  assert.ok(autoExposure(2000, 2.8, 0.2) < e);
  assert.ok(autoExposure(1000, 1.5, 0.2) < e);
  // the target: x = ρ·E/π·exposure = 0.9 at E = I/h²
  assert.ok(Math.abs((0.2 * (1000 / 2.8 ** 2)) / Math.PI * e - 0.9) < 1e-12);
  assert.ok(Number.isFinite(autoExposure(0, 0, 0)));
});

test('view and interaction attributes', () => {
  assert.equal(parseView(null), 'shaded');
  assert.equal(parseView('polar'), 'polar');
  assert.equal(parseView('luminance'), 'luminance');
  assert.throws(() => parseView('wireframe'), /view="wireframe"/);
  assert.equal(parseInteraction(null), true);
  assert.equal(parseInteraction('none'), false);
  assert.throws(() => parseInteraction('bogus'), /interaction="bogus"/);
  assert.equal(parseLoading(null), 'lazy');
  assert.equal(parseLoading(' Eager '), 'eager');
  assert.equal(parseScale(null), 'linear');
  assert.equal(parseScale(' LOG '), 'log');
  assert.throws(() => parseScale('ln'), /scale="ln": expected linear or log/);
  assert.equal(parseFlag(null), false);
  assert.equal(parseFlag(''), true);
  assert.equal(parseFlag('contours'), true);
  assert.equal(parseFlag(' False '), false);
  assert.equal(parseFlag('off'), false);
  assert.throws(() => parseLoading('bogus'), /loading="bogus": expected lazy or eager/);
  assert.equal(parseInteraction('OFF'), false);
  assert.throws(() => parseInteraction('maybe'), /interaction/);
});
