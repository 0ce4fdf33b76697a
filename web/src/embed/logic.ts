// Pure logic of <polylight-viewer> (no DOM, no wasm): attribute parsing, room presets, the array
// layout, the camera orbit and the exposure. Unit-tested in web/test/unit/embed.test.ts.
// Nothing here computes light; the wasm `App` (src/web.rs) does. World frame: Z up, metres, the room
// from the origin (docs/conventions.md).
import { arrayPositions, clamp, orbitCamera, PITCH_LIMIT_DEG, type Camera, type Orbit } from '../logic.ts';

export type Vec3 = [number, number, number];

export interface Box { min: Vec3; max: Vec3; reflectance: number }

/** The room part of a scene (src/scene.rs) plus the viewer's defaults for it. */
export interface Room {
  size: Vec3;
  reflectance: { floor: number; walls: number; ceiling: number };
  boxes: Box[];
  /** default array: rows along Y, columns along X */
  rows: number;
  cols: number;
  /** default camera: yaw and pitch (degrees) about the room's centre; the distance is as far as the room allows */
  yawDeg: number;
  pitchDeg: number;
  targetZ: number;
  fovYDeg: number;
}

/** The presets of the `room` attribute. */
export const ROOMS: Record<'office' | 'corridor' | 'shop', Room> = {
  // the app's office (public/scenes/office.json): a desk and a cabinet
  office: {
    size: [6, 4, 2.8],
    reflectance: { floor: 0.2, walls: 0.5, ceiling: 0.7 },
    boxes: [
      { min: [2.2, 1.4, 0], max: [3.8, 2.2, 0.75], reflectance: 0.45 },
      { min: [0.1, 3.45, 0], max: [1.5, 3.95, 1.1], reflectance: 0.6 },
    ],
    rows: 2, cols: 2, yawDeg: -35, pitchDeg: 22, targetZ: 0.6, fovYDeg: 70,
  },
  // a 2.2 m wide, 12 m long corridor, seen from one end
  corridor: {
    size: [2.2, 12, 2.7],
    reflectance: { floor: 0.3, walls: 0.6, ceiling: 0.7 },
    boxes: [],
    rows: 4, cols: 1, yawDeg: -90, pitchDeg: 12, targetZ: 0.8, fovYDeg: 70,
  },
  // a 10 m × 8 m shop, 3.5 m high: two shelves, a table and a counter
  shop: {
    size: [10, 8, 3.5],
    reflectance: { floor: 0.35, walls: 0.6, ceiling: 0.7 },
    boxes: [
      { min: [1.2, 1.2, 0], max: [1.8, 6, 1.8], reflectance: 0.5 },
      { min: [3.4, 1.2, 0], max: [4.0, 6, 1.8], reflectance: 0.5 },
      { min: [6, 1.5, 0], max: [8, 3, 0.8], reflectance: 0.55 },
      { min: [6.5, 5.6, 0], max: [9.2, 6.3, 1.0], reflectance: 0.4 },
    ],
    rows: 3, cols: 3, yawDeg: -40, pitchDeg: 20, targetZ: 0.8, fovYDeg: 70,
  },
};

export function isPreset(name: string): name is keyof typeof ROOMS {
  return Object.prototype.hasOwnProperty.call(ROOMS, name);
}

/** The viewer's room from a scene file's JSON (`room`, `boxes`, `camera` fields as src/scene.rs reads them). */
export function roomFromScene(scene: unknown): Room {
  const s = scene as { room?: { size?: unknown; reflectance?: Record<string, unknown> }; boxes?: unknown[] };
  const size = s?.room?.size;
  if (!Array.isArray(size) || size.length !== 3 || !size.every((v) => typeof v === 'number' && v > 0)) {
    throw new Error('room.size: expected 3 positive numbers');
  }
  const r = s.room?.reflectance ?? {};
  const num = (v: unknown, d: number): number => (typeof v === 'number' && Number.isFinite(v) ? v : d);
  return {
    size: size as Vec3,
    reflectance: { floor: num(r.floor, 0.2), walls: num(r.walls, 0.5), ceiling: num(r.ceiling, 0.7) },
    boxes: Array.isArray(s.boxes) ? (s.boxes as Box[]) : [],
    rows: 1, cols: 1, yawDeg: -35, pitchDeg: 20, targetZ: Math.min(0.8, size[2] / 3), fovYDeg: 70,
  };
}

/** A number attribute: null (absent or empty) → null; otherwise a finite number or an error naming it. */
export function parseNumberAttr(name: string, v: string | null): number | null {
  if (v === null || v.trim() === '') return null;
  const n = Number(v.trim().replace(/m$/, ''));
  if (!Number.isFinite(n)) throw new Error(`${name}="${v}": not a number`);
  return n;
}

/** A whole-number count attribute (rows, cols): 1 to 20. */
export function parseCountAttr(name: string, v: string | null): number | null {
  const n = parseNumberAttr(name, v);
  if (n === null) return null;
  if (!Number.isInteger(n) || n < 1 || n > 20) throw new Error(`${name}="${v}": expected a whole number from 1 to 20`);
  return n;
}

/** `spacing`: "S" (metres in X and Y) or "SX SY"; each > 0. */
export function parseSpacing(v: string | null): [number, number] | null {
  if (v === null || v.trim() === '') return null;
  const parts = v.trim().split(/[\s,]+/).map((p) => Number(p.replace(/m$/, '')));
  if ((parts.length !== 1 && parts.length !== 2) || !parts.every((p) => Number.isFinite(p) && p > 0)) {
    throw new Error(`spacing="${v}": expected one or two distances in metres greater than 0`);
  }
  return [parts[0]!, parts[1] ?? parts[0]!];
}

/**
 * Luminous-centre positions of the array: `rows` along Y × `cols` along X at height `z`. With a
 * spacing the array is centred in the room at that pitch; without one it fills the room evenly
 * (the app's `arrayPositions`). Positions are kept 5 cm inside the walls.
 */
export function layout(size: Vec3, rows: number, cols: number, z: number, spacing: [number, number] | null): Vec3[] {
  const pts = spacing
    ? Array.from({ length: rows * cols }, (_, k): Vec3 => {
        const i = Math.floor(k / cols);
        const j = k % cols;
        return [size[0] / 2 + (j - (cols - 1) / 2) * spacing[0], size[1] / 2 + (i - (rows - 1) / 2) * spacing[1], z];
      })
    : arrayPositions(size, rows, cols, z);
  return pts.map(([x, y, zz]) => [clamp(x, 0.05, size[0] - 0.05), clamp(y, 0.05, size[1] - 0.05), zz]);
}

/**
 * `mounting-height`: the luminous plane's height above the floor in metres; absent → recessed,
 * 2 mm under the ceiling (the app's RECESSED_OFFSET_M). It must lie inside the room.
 */
export function mountingZ(height: number | null, size: Vec3): number {
  const ceiling = size[2] - 0.002;
  if (height === null) return ceiling;
  if (!(height > 0.05) || height > ceiling) {
    throw new Error(`mounting-height="${height}": must be between 0.05 m and ${ceiling.toFixed(3)} m (just under this room's ceiling)`);
  }
  return height;
}

/**
 * `rotation` / `tilt`: an angle in degrees ("30", "30deg") or radians ("0.5rad"); absent → 0. The
 * luminaires' aim (docs/conventions.md, "Aiming"): C0 turned about the vertical from +X, then the
 * nadir tilted from straight down towards C0.
 */
export function parseAngleAttr(name: string, v: string | null): number {
  if (v === null || v.trim() === '') return 0;
  const a = angleDeg(v.trim());
  if (!Number.isFinite(a)) throw new Error(`${name}="${v}": not an angle (like 30 or 30deg)`);
  return a;
}

/** One angle token in degrees: "30", "30deg", "0.5rad"; NaN when it is none (or not finite). */
export function angleDeg(tok: string): number {
  const m = /^(-?[\d.]+(?:e-?\d+)?)(deg|rad)?$/.exec(tok);
  const v = m ? Number(m[1]) : NaN;
  if (!Number.isFinite(v)) return NaN;
  return m?.[2] === 'rad' ? (v * 180) / Math.PI : v;
}

export interface OrbitSpec { yawDeg: number | null; pitchDeg: number | null; distance: number | null }

/** One angle token: "30deg", "30", "0.5rad", "auto". */
function angle(tok: string, name: string): number | null {
  if (tok === 'auto') return null;
  const v = angleDeg(tok);
  if (!Number.isFinite(v)) throw new Error(`camera-orbit: ${name} "${tok}" is not an angle (like 30deg)`);
  return v;
}

/**
 * `camera-orbit`: "YAW PITCH DISTANCE" as model-viewer writes it, e.g. "-35deg 20deg 4m" — yaw about
 * the vertical from +X (counter-clockwise seen from above), pitch above the horizontal, distance from
 * the room's centre; any part may be "auto" or left out.
 */
export function parseOrbit(v: string | null): OrbitSpec {
  const none: OrbitSpec = { yawDeg: null, pitchDeg: null, distance: null };
  if (v === null || v.trim() === '') return none;
  const t = v.trim().split(/\s+/);
  if (t.length > 3) throw new Error(`camera-orbit="${v}": expected "yaw pitch distance", e.g. "-35deg 20deg 4m"`);
  const d = t[2];
  let distance: number | null = null;
  if (d !== undefined && d !== 'auto') {
    const m = /^([\d.]+(?:e-?\d+)?)m?$/.exec(d);
    distance = m ? Number(m[1]) : NaN;
    if (!(distance > 0)) throw new Error(`camera-orbit: distance "${d}" is not a length greater than 0 (like 4m)`);
  }
  return { yawDeg: t[0] ? angle(t[0], 'yaw') : null, pitchDeg: t[1] ? angle(t[1], 'pitch') : null, distance };
}

export function formatOrbit(o: Orbit): string {
  return `${o.yawDeg.toFixed(1)}deg ${o.pitchDeg.toFixed(1)}deg ${o.distance.toFixed(2)}m`;
}

/**
 * The largest distance from `target` along the unit direction `dir` that stays `margin` inside the
 * box [0, size]: the camera has to stay inside the room (the walls are seen from inside).
 */
export function maxInside(target: Vec3, dir: Vec3, size: Vec3, margin = 0.08): number {
  let t = Infinity;
  for (let k = 0; k < 3; k++) {
    const d = dir[k]!;
    if (Math.abs(d) < 1e-9) continue;
    const wall = d > 0 ? size[k]! - margin : margin;
    t = Math.min(t, (wall - target[k]!) / d);
  }
  return Math.max(0.1, t);
}

/** The orbit for a room and a spec: the spec's parts, else the room's defaults; the camera inside the room. */
export function resolveOrbit(room: Room, spec: OrbitSpec): Orbit {
  const target: Vec3 = [room.size[0] / 2, room.size[1] / 2, Math.min(room.targetZ, room.size[2] * 0.9)];
  const yawDeg = spec.yawDeg ?? room.yawDeg;
  const pitchDeg = clamp(spec.pitchDeg ?? room.pitchDeg, -PITCH_LIMIT_DEG, PITCH_LIMIT_DEG);
  const y = (yawDeg * Math.PI) / 180;
  const p = (pitchDeg * Math.PI) / 180;
  const dir: Vec3 = [Math.cos(p) * Math.cos(y), Math.cos(p) * Math.sin(y), Math.sin(p)];
  const far = maxInside(target, dir, room.size);
  return { target, yawDeg, pitchDeg, distance: spec.distance === null ? far : Math.min(spec.distance, far) };
}

export function cameraFor(room: Room, o: Orbit): Camera {
  return orbitCamera(o, room.fovYDeg);
}

/**
 * Exposure for the shaded view (display.wgsl: L = ρE/π × exposure, tone map 1 − e^(−x)): the
 * floor straight below a luminaire gets about E ≈ I_max/h² (point-light estimate; h ≥ 0.5 m), and
 * that is mapped to x = 0.9 (60 % of white; several luminaires and the walls add to it), so every luminaire, 100 lm or 20 000 lm, shows its
 * distribution instead of a white or a black room.
 */
export function autoExposure(maxCd: number, h: number, floorReflectance: number): number {
  const e = Math.max(maxCd, 1e-6) / Math.max(h, 0.5) ** 2;
  return (0.9 * Math.PI) / (Math.max(floorReflectance, 0.05) * e);
}

export type ViewName = 'shaded' | 'illuminance' | 'luminance' | 'polar';

export function parseView(v: string | null): ViewName {
  const s = (v ?? '').trim() || 'shaded';
  if (s === 'shaded' || s === 'illuminance' || s === 'luminance' || s === 'polar') return s;
  throw new Error(`view="${v}": expected shaded, illuminance, luminance or polar`);
}

/** `scale`: linear (default) or log — the illuminance and luminance views' false-colour scale. */
export function parseScale(v: string | null): 'linear' | 'log' {
  const s = (v ?? '').trim().toLowerCase();
  if (s === '' || s === 'linear') return 'linear';
  if (s === 'log') return 'log';
  throw new Error(`scale="${v}": expected linear or log`);
}

/** A boolean attribute (`contours`): present is on — `""`, `contours`, `true`, `on` —, absent or `false`/`off` is off. */
export function parseFlag(v: string | null): boolean {
  if (v === null) return false;
  const s = v.trim().toLowerCase();
  return s !== 'false' && s !== 'off' && s !== '0';
}

/** `interaction`: orbit (default) | none; also on/off, true/false. */
/** `loading`: lazy (default) or eager. */
export function parseLoading(v: string | null): 'lazy' | 'eager' {
  const s = (v ?? '').trim().toLowerCase();
  if (s === '' || s === 'lazy') return 'lazy';
  if (s === 'eager') return 'eager';
  throw new Error(`loading="${v}": expected lazy or eager`);
}

export function parseInteraction(v: string | null): boolean {
  const s = (v ?? '').trim().toLowerCase();
  if (s === '' || s === 'orbit' || s === 'on' || s === 'true' || s === 'auto') return true;
  if (s === 'none' || s === 'off' || s === 'false') return false;
  throw new Error(`interaction="${v}": expected orbit or none`);
}
