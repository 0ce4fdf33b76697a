// Display pass: a full-screen triangle reads the accumulated illuminance E (lux) per pixel and shows
//   shaded:      diffuse radiance L = ρE/π (cd/m², Lambertian BRDF ρ/π), × exposure, tone map
//                1 − e^(−x), sRGB encoding (IEC 61966-2-1) unless the target format is *Srgb;
//   illuminance: false colour of E / scale (the colour map of src/gpu/colormap.rs);
//   luminance:   false colour of the shaded view's L (ρE/π + the glossy methods' specular term, cd/m²) / scale,
//                and where a luminaire is seen in front of the surface its own luminance towards the
//                camera (lum_seen, shaders/luminaire_luminance.wgsl), on the same scale;
//   difference:  signed relative difference (E − E_ref) / max(E_ref, floor), black at 0,
//                red for more light than the reference, blue for less, full colour at ±scale;
//   (both false-colour views on a linear scale 0 … scale, or on a logarithmic one over disp.b.w decades
//   below the scale: scale_position; with disp.c.x = 1 contour lines where the value crosses a tenth
//   of the linear scale or a 1–2–5 step of the logarithmic one, drawn at a quarter of the colour);
//   tiers:       `auto`'s choice (auto_tiers, shaders/auto.wgsl): over a dim shaded picture, green ∝
//                the luminaires a Gauss rule took, red ∝ the near field's (cubature-adaptive), blue ∝
//                the clipped point's, each full at 4; plain grey where every luminaire was a point.
// In the shaded view the luminaires' polygons in front of the visible surface are drawn white (a
// marker, not their photometric luminance); the luminance view shows their photometric luminance; the
// other views show the surfaces' values only.

struct Display {
    size: vec4u,   // width, height, mode (0 shaded, 1 illuminance, 2 difference, 3 tiers, 4 luminance), 1 when the target is *Srgb
    a: vec4f,      // exposure, 1/frames, 1/reference frames, false-colour scale (lux; cd/m² in the luminance view)
    b: vec4f,      // difference scale, difference floor (lux), split x in pixels (0: no split), log decades (0: linear scale)
    c: vec4f,      // 1: contour lines in the false-colour views (0: none), unused ×3
};

@group(0) @binding(0) var<uniform> disp: Display;
@group(0) @binding(1) var<storage, read> accum: array<f32>;
@group(0) @binding(2) var<storage, read> ref_accum: array<f32>;
@group(0) @binding(3) var<storage, read> gbuf_pos: array<vec4f>;
@group(0) @binding(4) var<storage, read> lums: array<Lum>;
@group(0) @binding(5) var<uniform> frame: Frame;
@group(0) @binding(6) var<storage, read> spec_accum: array<f32>; // specular luminance (cd/m²), cubature+ltc / specular-reference; 0 otherwise
@group(0) @binding(7) var<storage, read> auto_tiers: array<u32>; // auto's tier counts (tiers view); 0 for other methods
@group(0) @binding(8) var<storage, read> lum_seen: array<f32>; // luminance view: the luminaire seen there, cd/m² (−1: none)

// The position of v (lux or cd/m²) on the false-colour scale (twin of colormap::scale_position):
// v / top, or over d = disp.b.w > 0 decades 1 + log₁₀(v / top)/d — 0 at top/10^d, 1 at the top,
// v ≤ 0 at 0 (falsecolour clamps).
fn scale_position(v: f32) -> f32 {
    let top = max(disp.a.w, 1e-30);
    if (disp.b.w > 0.0) {
        if (!(v > 0.0)) {
            return 0.0;
        }
        return 1.0 + log2(v / top) * 0.30102999566 / disp.b.w;
    }
    return v / top;
}

// The contour band of v (lux or cd/m²) on the current scale (twin of colormap::contour_level):
// linear, tenths of the top (⌊10·v/top⌋, 10 from the top on); logarithmic, the 1–2–5 steps
// (3k, 3k + 1, 3k + 2 for v in [1, 2), [2, 5), [5, 10) × 10^k), the top's band above the top and
// one band (LEVEL_BELOW) below the scale's bottom. A contour line is drawn where a pixel's band
// differs from its right or lower neighbour's.
const LEVEL_BELOW: i32 = -1000000;
fn contour_level(v: f32) -> i32 {
    let top = max(disp.a.w, 1e-30);
    if (disp.b.w > 0.0) {
        let bottom = top * exp2(-disp.b.w * 3.321928095);
        if (!(v >= bottom)) {
            return LEVEL_BELOW;
        }
        let l = log2(min(v, top)) * 0.30102999566;
        let k = floor(l);
        let f = l - k;
        return i32(k) * 3 + select(select(0, 1, f >= 0.30103), 2, f >= 0.69897);
    }
    return i32(floor(10.0 * min(max(v, 0.0) / top, 1.0)));
}

// The value a false-colour view shows at pixel i (the illuminance, or in the luminance view the
// surface's luminance ρE/π + the specular term, or the luminaire's seen there), from the method's
// accumulator or (split) the reference's.
fn shown_value(i: u32, split: bool) -> f32 {
    var e = max(accum[i] * disp.a.y, 0.0);
    if (split) {
        e = max(ref_accum[i] * disp.a.z, 0.0);
    }
    if (disp.size.z != 4u) {
        return e;
    }
    let ls = lum_seen[i];
    if (ls >= 0.0) {
        return ls;
    }
    return gbuf_pos[i].w * e / 3.14159265358979 + max(spec_accum[i] * disp.a.y, 0.0);
}

// Whether pixel (x, y) (index i, value v) lies on a contour: its band differs from that of its
// right or its lower neighbour where that one shows a surface (colormap::on_contour).
fn on_contour(x: u32, y: u32, i: u32, split: bool, v: f32) -> bool {
    let lv = contour_level(v);
    if (x + 1u < disp.size.x && gbuf_pos[i + 1u].w >= 0.0 && contour_level(shown_value(i + 1u, split)) != lv) {
        return true;
    }
    if (y + 1u < disp.size.y && gbuf_pos[i + disp.size.x].w >= 0.0 && contour_level(shown_value(i + disp.size.x, split)) != lv) {
        return true;
    }
    return false;
}

// Whether the primary ray of pixel (x, y) (camera_ray.wgsl) meets a luminaire polygon before
// distance t_max (inclusive, so a polygon flush with a surface is drawn; luminaire_hit.wgsl).
fn sees_luminaire(x: u32, y: u32, t_max: f32) -> bool {
    let w = frame.size.x;
    let h = frame.size.y;
    if (w != disp.size.x || h != disp.size.y) {
        return false;
    }
    let o = frame.cam_pos.xyz;
    let d = camera_ray(x, y);
    for (var li = 0u; li < frame.size.z; li = li + 1u) {
        let t = luminaire_hit(li, o, d);
        if (t > 0.0 && t <= surface_reach(t_max)) {
            return true;
        }
    }
    return false;
}

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    let x = f32((i << 1u) & 2u) * 2.0 - 1.0;
    let y = f32(i & 2u) * 2.0 - 1.0;
    return vec4f(x, y, 0.0, 1.0);
}

fn srgb_decode(c: f32) -> f32 {
    if (c <= 0.04045) {
        return c / 12.92;
    }
    return pow((c + 0.055) / 1.055, 2.4);
}

fn srgb_encode(c: f32) -> f32 {
    if (c <= 0.0031308) {
        return 12.92 * c;
    }
    return 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}

// Piecewise-linear colour map, dark blue → blue → cyan → green → yellow → red → white
// (the same stops as src/gpu/colormap.rs).
fn falsecolour(t0: f32) -> vec3f {
    let t = clamp(t0, 0.0, 1.0) * 6.0;
    var stops = array<vec3f, 7>(
        vec3f(0.0, 0.0, 0.3), vec3f(0.0, 0.2, 1.0), vec3f(0.0, 0.8, 1.0), vec3f(0.0, 0.85, 0.2),
        vec3f(1.0, 0.9, 0.0), vec3f(1.0, 0.1, 0.0), vec3f(1.0, 1.0, 1.0));
    let i = min(u32(floor(t)), 5u);
    let f = t - f32(i);
    return mix(stops[i], stops[i + 1u], f);
}

@fragment
fn fs_main(@builtin(position) pos: vec4f) -> @location(0) vec4f {
    let x = min(u32(pos.x), disp.size.x - 1u);
    let y = min(u32(pos.y), disp.size.y - 1u);
    let idx = y * disp.size.x + x;
    let gp = gbuf_pos[idx];
    if (disp.size.z == 0u) {
        var t_max = 3.0e38;
        if (gp.w >= 0.0) {
            t_max = length(gp.xyz - frame.cam_pos.xyz);
        }
        if (sees_luminaire(x, y, t_max)) {
            return vec4f(1.0, 1.0, 1.0, 1.0);
        }
    }
    if (gp.w < 0.0) {
        return vec4f(0.0, 0.0, 0.0, 1.0);
    }
    // split view (browser): right of the divider the reference accumulator, in the same view
    let split = disp.b.z > 0.0 && pos.x >= disp.b.z;
    if (disp.b.z > 0.0 && abs(pos.x - disp.b.z) < 0.5) {
        return vec4f(1.0, 1.0, 1.0, 1.0);
    }
    var e = max(accum[idx] * disp.a.y, 0.0);
    if (split) {
        e = max(ref_accum[idx] * disp.a.z, 0.0);
    }
    var c = vec3f(0.0);
    if (disp.size.z == 0u) {
        let l = gp.w * e / 3.14159265358979 + max(spec_accum[idx] * disp.a.y, 0.0);
        let v = 1.0 - exp(-l * disp.a.x);
        // linear radiance: encode unless the target format encodes itself
        if (disp.size.w == 1u) {
            return vec4f(v, v, v, 1.0);
        }
        let s = srgb_encode(v);
        return vec4f(s, s, s, 1.0);
    } else if (disp.size.z == 1u || disp.size.z == 4u) {
        let v = shown_value(idx, split);
        c = falsecolour(scale_position(v));
        // contour lines: a quarter of the colour
        if (disp.c.x > 0.0 && on_contour(x, y, idx, split, v)) {
            c = 0.25 * c;
        }
    } else if (disp.size.z == 3u) {
        let t = auto_tiers[idx];
        let k = min(vec3f(f32((t >> 10u) & 1023u), f32(t & 1023u), f32((t >> 20u) & 1023u)) * 0.25, vec3f(1.0));
        let l = gp.w * e / 3.14159265358979;
        let g = 0.35 * (1.0 - exp(-l * disp.a.x));
        c = select(vec3f(g), vec3f(0.25 * g) + 0.75 * k, max(k.x, max(k.y, k.z)) > 0.0);
        c = vec3f(srgb_encode(c.x), srgb_encode(c.y), srgb_encode(c.z));
    } else {
        let er = max(ref_accum[idx] * disp.a.z, 0.0);
        let d = (e - er) / max(er, disp.b.y);
        let s = clamp(d / max(disp.b.x, 1e-30), -1.0, 1.0);
        if (s >= 0.0) {
            c = vec3f(s, 0.25 * s, 0.0);
        } else {
            c = vec3f(0.0, 0.35 * -s, -s);
        }
    }
    // false colours are display values: undo the target's own encoding
    if (disp.size.w == 1u) {
        c = vec3f(srgb_decode(c.x), srgb_decode(c.y), srgb_decode(c.z));
    }
    return vec4f(c, 1.0);
}
