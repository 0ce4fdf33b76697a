// Shared by every illuminance pipeline: the frame, the luminaires, the intensity profiles, the
// G-buffer and the geometry helpers (luminaire frame, horizon clip, solid angle). The methods'
// files (point.wgsl, cubature.wgsl, …) are concatenated after this one, then illum_main.wgsl.
// Conventions: docs/conventions.md (Z up, metres; luminaire frame x = C0, y = C90, z = −nadir).

// The constants and the Frame and Lum structs are in types.wgsl (prepended by the composition).

@group(0) @binding(0) var<uniform> frame: Frame;
// `lums`, the luminaire records, is declared by the composition (src/gpu/shaders.rs, `common`): a
// uniform array (binding 12) when the scene has at most LUMS_UNIFORM_CAP luminaires, else the storage
// array at binding 1. The count lums_len() comes from binding 1's arrayLength in both kinds (never a
// constant: see lum_count below). Why: on lavapipe (Mesa 22.3) an indexed load from a storage buffer
// costs several times one from a uniform buffer, and every lookup reads a dozen fields of its
// record. Measured in office-24 at 256×144 with the same values: `point` 146 → 30 ms, `cubature`
// 1640 → 540 ms, `auto` 532 → 175 ms (docs/methods.md, "The luminaire records").
@group(0) @binding(2) var profiles: texture_2d_array<f32>;
@group(0) @binding(3) var<storage, read> gbuf_pos: array<vec4f>;   // xyz world point; w = reflectance, < 0: no surface
@group(0) @binding(4) var<storage, read> gbuf_nrm: array<vec4f>;   // xyz unit normal
@group(0) @binding(5) var<storage, read_write> accum: array<f32>;  // Σ over frames of E (lux)
@group(0) @binding(6) var profile_axes: texture_2d<f32>;           // rows 2k, 2k+1: C and γ angles of layer k

// The luminaire count and this dispatch's luminaire range [x, y), bounded by the luminaire buffer.
// Every loop over luminaires takes its bounds from these, never from `frame` alone, and no `if`
// tests a value of `frame` alone: lavapipe (Mesa 22.3, lvp_inline_uniforms.c) treats a loop bound or
// an `if` condition that depends only on uniform-buffer values as "inlinable" and then, at every
// dispatch, clones the shader with those values as constants and compiles it again (LLVM; its disk
// cache only hides the cost where the values repeat). Measured with MESA_SHADER_CACHE_DISABLE=true
// at 32×18 (examples/pipeline_compiles.rs): every `cubature+ltc` frame took 12 s and every
// `specular-reference` frame 5 s (its frame index changes each frame, so not even the cache helped);
// bounded by arrayLength, which it cannot inline, 15 ms and 0.4 s after the first. Same values.
fn lum_count() -> u32 {
    return min(frame.size.z, lums_len());
}
fn lum_range() -> vec2u {
    let n = lums_len();
    return vec2u(min(frame.lrange.x, n), min(frame.lrange.y, n));
}

// World direction → luminaire frame (x = C0, y = C90, z = −nadir).
fn to_local(li: u32, d: vec3f) -> vec3f {
    return vec3f(dot(d, lums[li].c0.xyz), dot(d, lums[li].c90.xyz), -dot(d, lums[li].nadir.xyz));
}

// Interval index (x) and fraction (y, as bits) of a value on a profile axis of n nodes (row `row`
// of the axes texture): arithmetic when the axis is equidistant (step > 0), else binary search
// (src/gpu/profile.rs, ProfileLayer::bracket).
// AXES_SEARCHED, a constant of the composition (src/gpu/shaders.rs, `common`), is false when every
// profile of the scene has equidistant axes (the renderer keeps a pipeline of each kind): the search
// is then compiled out. lavapipe runs both sides of the `if` under a lane mask, so the search's
// texture loads cost every lookup even where no lane takes them: compiled out, `point` 24–36 → 17–22
// ms, `cubature` 534–673 → 438–442 (office-24, 256×144; docs/methods.md, "The intensity lookup",
// where the browser's SwiftShader gains too).
fn axis_bracket(row: i32, n: u32, start: f32, step: f32, x: f32) -> vec2f {
    if (n < 2u) {
        return vec2f(0.0, 0.0);
    }
    if (step > 0.0 || !AXES_SEARCHED) {
        let u = clamp((x - start) / select(1.0, step, step > 0.0), 0.0, f32(n - 1u));
        let i = min(u32(floor(u)), n - 2u);
        return vec2f(f32(i), u - f32(i));
    }
    let a0 = textureLoad(profile_axes, vec2i(0, row), 0).x;
    let an = textureLoad(profile_axes, vec2i(i32(n - 1u), row), 0).x;
    let xc = clamp(x, a0, an);
    // the bracket by binary search: axis_search.wgsl, or axis_search_unrolled.wgsl in `reference`
    let b = axis_search(row, n, xc);
    let lo = b.x;
    let hi = b.y;
    let al = textureLoad(profile_axes, vec2i(i32(lo), row), 0).x;
    let ah = textureLoad(profile_axes, vec2i(i32(hi), row), 0).x;
    return vec2f(f32(lo), clamp((xc - al) / (ah - al), 0.0, 1.0));
}

// I(C, γ) in candela: Photometry::intensity's bilinear interpolation on the file's own grid
// (src/gpu/profile.rs describes the textures: texel (i, j) = I(C_i, γ_j), column nc = the wrap to
// C_0 + 360°). 0 outside the stored γ range, never negative.
fn profile_cgamma(li: u32, c_deg: f32, gamma_deg: f32) -> f32 {
    let grid = lums[li].grid;
    let info = lums[li].info;
    let ng = info.z;
    let nc = info.y;
    let g_end = lums[li].extra.x;
    if (gamma_deg < grid.z - 2e-5 || gamma_deg > g_end + 2e-5) {
        return 0.0;
    }
    var c = c_deg - grid.x;
    c = c - 360.0 * floor(c / 360.0);
    let layer = i32(info.x);
    // equidistant C (grid.y > 0): arithmetic from 0 on the shifted angle; else the search on the
    // file's own angles. One call, its arguments chosen (two calls under an `if` would both run on
    // a SIMD software rasteriser, which executes both sides of a branch under a lane mask).
    let c_eq = grid.y > 0.0;
    let cb = axis_bracket(2 * layer, nc + 1u, 0.0, select(0.0, grid.y, c_eq), select(c + grid.x, c, c_eq));
    let i0 = u32(cb.x);
    let tu = cb.y;
    var j0 = 0u;
    var tv = 0.0;
    if (ng > 1u) {
        let gb = axis_bracket(2 * layer + 1, ng, grid.z, grid.w, gamma_deg);
        j0 = u32(gb.x);
        tv = gb.y;
    }
    let j1 = min(j0 + 1u, ng - 1u);
    let a0 = textureLoad(profiles, vec2i(i32(i0), i32(j0)), layer, 0).x;
    let a1 = textureLoad(profiles, vec2i(i32(i0 + 1u), i32(j0)), layer, 0).x;
    let b0 = textureLoad(profiles, vec2i(i32(i0), i32(j1)), layer, 0).x;
    let b1 = textureLoad(profiles, vec2i(i32(i0 + 1u), i32(j1)), layer, 0).x;
    let a = a0 + (a1 - a0) * tu;
    let b = b0 + (b1 - b0) * tu;
    return max(a + (b - a) * tv, 0.0);
}

// Intensity (cd) towards a direction in the luminaire frame; cos γ = −z/|d|, C = atan2(y, x), and C = 0
// within photometry::POLE_AXIS_RAD = 1e-5 rad of the axis (|d_xy| ≤ 1e-5·|d_z|: on the axis C is
// undefined and f32 rounding of a direction meant to lie on it would pick a random C plane)
// (photometry::direction_to_cgamma). γ via atan2 keeps precision near the nadir; zero reads as nadir.
// One lookup written once: a second call under an `if` (for d = 0) would run on every lane of a SIMD
// software rasteriser, both sides of a branch executing under a lane mask.
fn intensity_local(li: u32, d: vec3f) -> f32 {
    let rxy = length(d.xy);
    let zero = rxy == 0.0 && d.z == 0.0;
    let g = select(degrees(atan2(rxy, -d.z)), 0.0, zero);
    var c = 0.0;
    if (rxy > 1e-5 * abs(d.z)) {
        c = degrees(atan2(d.y, d.x));
        if (c < 0.0) { c = c + 360.0; }
    }
    return profile_cgamma(li, c, g);
}

// Intensity (cd) of the luminaire towards a world direction (from the light outwards).
fn intensity_towards(li: u32, world_dir: vec3f) -> f32 {
    return intensity_local(li, to_local(li, world_dir));
}

// The pixel of a per-pixel invocation — its row offset by the band's first row (frame.params.w; the
// renderer dispatches the image in bands of rows) — or −1 outside the frame or where no surface was hit.
fn surface_pixel(gid: vec3u) -> i32 {
    let w = frame.size.x;
    let y = gid.y + frame.params.w;
    if (gid.x >= w || y >= frame.size.y) {
        return -1;
    }
    let idx = y * w + gid.x;
    if (gbuf_pos[idx].w < 0.0) {
        return -1;
    }
    return i32(idx);
}

// PCG hash (O'Neill 2014, "PCG: a family of simple fast space-efficient statistically good
// algorithms for random number generation"), used as a per-pixel, per-frame random stream.
fn pcg(v: u32) -> u32 {
    let state = v * 747796405u + 2891336453u;
    let word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

fn rand01(state: ptr<function, u32>) -> f32 {
    *state = pcg(*state);
    return f32(*state >> 8u) * (1.0 / 16777216.0);
}

// ---------------------------------------------------------------------------------------------
// The shading query (twin of shading::Query): guarded point, horizon-clipped polygon, foot and its
// closest point in the clipped polygon. Geometry of src/shading/geometry.rs, in f32.

struct Query {
    p: vec3f,      // the shading point after the light-plane guard
    n: vec3f,      // unit normal
    h: f32,        // signed distance from the light plane along the nadir (|h| ≥ ε)
    foot: vec3f,   // foot of p on the light plane
    q: vec3f,      // foot clamped into the clipped polygon
    nclip: u32,    // vertices of the clipped polygon (0: nothing above the horizon)
    valid: bool,
};

// The clipped polygon of the current query (Sutherland–Hodgman output, winding kept).
var<private> clip: array<vec3f, 34>;

// The light-plane guard (shading::guard_point): p moved along the nadir so that |h| ≥ ε; a point
// exactly on the plane goes to the side its normal faces the plane from. Returns (p', h'); n unit.
fn guard_point(li: u32, point: vec3f, n: vec3f) -> vec4f {
    return guard_point_at(li, point, n, dot(point - lums[li].pos.xyz, lums[li].nadir.xyz));
}

// The same with the point's height h = (point − luminous centre)·nadir over the light plane given.
fn guard_point_at(li: u32, point: vec3f, n: vec3f, h: f32) -> vec4f {
    let nadir = lums[li].nadir.xyz;
    let eps = lums[li].centroid.w;
    if (abs(h) >= eps) {
        return vec4f(point, h);
    }
    var side = 1.0;
    if (h > 0.0) {
        side = 1.0;
    } else if (h < 0.0) {
        side = -1.0;
    } else if (dot(n, nadir) > 0.0) {
        side = -1.0;
    }
    let h2 = side * eps;
    return vec4f(point + nadir * (h2 - h), h2);
}

fn make_query(li: u32, point: vec3f, normal: vec3f) -> Query {
    var out: Query;
    out.valid = false;
    out.nclip = 0u;
    let nl = length(normal);
    if (!(nl > 0.0)) {
        return out;
    }
    let n = normal / nl;
    let nadir = lums[li].nadir.xyz;
    let g = guard_point(li, point, n);
    let p = g.xyz;
    let h = g.w;
    out.p = p;
    out.n = n;
    out.h = h;
    out.valid = true;
    // Sutherland–Hodgman against n·(x − p) ≥ 0.
    let m = lums[li].info.w;
    var k = 0u;
    var cut = false; // a vertex below the horizon: the polygon was clipped
    // (each vertex read and tested once: b and db carried to the next edge as a and da)
    var a = lums[li].verts[0].xyz;
    var da = dot(n, a - p);
    for (var i = 0u; i < m; i = i + 1u) {
        let j = select(i + 1u, 0u, i + 1u == m);
        let b = lums[li].verts[j].xyz;
        let db = dot(n, b - p);
        cut = cut || da < 0.0;
        if (da >= 0.0) {
            clip[k] = a;
            k = k + 1u;
        }
        if ((da > 0.0 && db < 0.0) || (da < 0.0 && db > 0.0)) {
            let t = da / (da - db);
            clip[k] = a + (b - a) * t;
            k = k + 1u;
        }
        a = b;
        da = db;
    }
    // Drop consecutive (and wrap-around) duplicates; fewer than 3 left: nothing visible. Only a cut
    // polygon can have them (Luminaire::new rejects a vertex that repeats the one before it), so an
    // uncut one keeps its k = m vertices without the pass: its trip count is 0 then, which costs
    // lavapipe one masked pass of the body instead of k where no lane of the group is cut (lavapipe
    // skips a branch only where no lane of the group takes it: docs/methods.md, "The luminaire
    // records").
    let tol = 1e-7 * lums[li].extra.z;
    var kk = select(0u, k, !cut);
    let kd = select(0u, k, cut);
    for (var i = 0u; i < kd; i = i + 1u) {
        if (kk == 0u || length(clip[kk - 1u] - clip[i]) > tol) {
            clip[kk] = clip[i];
            kk = kk + 1u;
        }
    }
    while (cut && kk > 1u && length(clip[0] - clip[kk - 1u]) <= tol) {
        kk = kk - 1u;
    }
    if (kk < 3u) {
        kk = 0u;
    }
    out.nclip = kk;
    out.foot = p - nadir * h;
    out.q = out.foot;
    if (kk > 0u) {
        out.q = closest_point_clip(kk, nadir, out.foot);
    }
    return out;
}

// x (a point of the light plane) inside the convex clipped polygon (counter-clockwise around `axis`;
// the inside test of geometry::closest_point_convex).
fn inside_clip(m: u32, axis: vec3f, x: vec3f) -> bool {
    var inside = true;
    for (var i = 0u; i < m; i = i + 1u) {
        let a = clip[i];
        let b = clip[select(i + 1u, 0u, i + 1u == m)];
        inside = inside && !(dot(cross(b - a, x - a), axis) < 0.0);
    }
    return inside;
}

// Closest point of the convex clipped polygon (counter-clockwise around `axis`) to x in its plane
// (geometry::closest_point_convex).
fn closest_point_clip(m: u32, axis: vec3f, x: vec3f) -> vec3f {
    if (inside_clip(m, axis, x)) {
        return x;
    }
    var best = 3.0e38;
    var bp = clip[0];
    for (var i = 0u; i < m; i = i + 1u) {
        let a = clip[i];
        let b = clip[select(i + 1u, 0u, i + 1u == m)];
        let e = b - a;
        let ee = dot(e, e);
        var t = 0.0;
        if (ee > 0.0) {
            t = clamp(dot(x - a, e) / ee, 0.0, 1.0);
        }
        let c = a + e * t;
        let d = dot(x - c, x - c);
        if (d < best) {
            best = d;
            bp = c;
        }
    }
    return bp;
}

// Twice the signed area (around `axis`) of the fan triangle (q, clip[i], clip[i+1]); the fan keeps
// the triangles with a positive value above the tolerance (geometry::fan).
fn fan_area2(q: vec3f, m: u32, i: u32, axis: vec3f) -> f32 {
    let a = clip[i];
    let b = clip[select(i + 1u, 0u, i + 1u == m)];
    return dot(cross(a - q, b - q), axis);
}

fn fan_tol(li: u32) -> f32 {
    let d = lums[li].extra.z;
    return 1e-10 * d * d;
}

// Solid angle of the triangle (a, b, c) (vectors from the shading point), Van Oosterom & Strackee
// 1983: tan(Ω/2) = |â·(b̂ × ĉ)| / (1 + â·b̂ + b̂·ĉ + ĉ·â). The triple product is taken as
// a·((b − a) × (c − a)) / (|a||b||c|), the same value, better conditioned in f32.
fn solid_angle(a: vec3f, b: vec3f, c: vec3f) -> f32 {
    let la = length(a);
    let lb = length(b);
    let lc = length(c);
    if (!(la > 0.0 && lb > 0.0 && lc > 0.0)) {
        return 0.0;
    }
    let num = abs(dot(a, cross(b - a, c - a))) / (la * lb * lc);
    let ua = a / la;
    let ub = b / lb;
    let uc = c / lc;
    let den = 1.0 + dot(ua, ub) + dot(ub, uc) + dot(uc, ua);
    return max(2.0 * atan2(num, den), 0.0);
}

// Angle between unit vectors (geometry::angle_between, which uses the half-chord form with asin), as
// atan2(|a × b|, a·b): the same value, accurate at every angle, and independent of the driver's
// asin/acos, which may be coarse approximations (Mesa lavapipe's are: measured, tests/gpu_methods.rs).
fn angle_between(a: vec3f, b: vec3f) -> f32 {
    return atan2(length(cross(a, b)), dot(a, b));
}

// Projected solid angle ∫ max(0, n·ω) dω of a polygon wholly above the tangent plane (vectors v from
// the shading point, fan or clip order): Lambert's edge sum P = ½ |Σᵢ Θᵢ · n·Γᵢ|, Θᵢ = ∠(vᵢ, vᵢ₊₁),
// Γᵢ = vᵢ × vᵢ₊₁ / |vᵢ × vᵢ₊₁| (geometry::projected_solid_angle; Lambert 1760, Arvo 1995).
// One edge's term; the caller sums and halves.
fn lambert_edge(a: vec3f, b: vec3f, n: vec3f) -> f32 {
    let c = cross(a, b);
    let cl = length(c);
    let la = length(a);
    let lb = length(b);
    if (!(cl > 0.0 && la > 0.0 && lb > 0.0)) {
        return 0.0;
    }
    return angle_between(a / la, b / lb) * dot(n, c / cl);
}

// A fan triangle's Lambert edge sum `sum` (of terms whose magnitudes add to `abs_sum`) lost to f32:
// the triangle seen edge-on (its corners' largest |cos θ_out| `cmax` ≤ 1e-4) and the sum cancelled
// to ≤ 1e-5 of its terms (O(θ) terms, an O(θ·h/r) sum). The dot-out family then takes
// Ω·mean(cos θ_in) (cubature_adaptive::EDGE_CANCEL, EDGE_ON_COS; docs/methods.md "Robustness").
fn edge_sum_lost(sum: f32, abs_sum: f32, cmax: f32) -> bool {
    return cmax <= 1e-4 && abs(sum) <= 1e-5 * abs_sum;
}

// A point light at x with scale·I(ω) (Query::point_light): scale·I(ω)·max(0, n·(x − p))/r / r².
fn point_light(li: u32, qy: Query, x: vec3f, scale: f32) -> f32 {
    return point_light_at(li, qy.p, qy.n, x, scale);
}

// The same for a guarded point p and unit normal n without a full query (no horizon clipping).
fn point_light_at(li: u32, p: vec3f, n: vec3f, x: vec3f, scale: f32) -> f32 {
    let v = x - p;
    let r2 = dot(v, v);
    if (!(r2 > 0.0)) {
        return 0.0;
    }
    let r = sqrt(r2);
    let cos_in = dot(n, v) / r;
    if (cos_in <= 0.0) {
        return 0.0;
    }
    return scale * intensity_towards(li, -v / r) * cos_in / r2;
}
