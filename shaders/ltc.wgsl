// LTC maths in WGSL, the twin of src/shading/ltc.rs (Heitz, Dupuy, Hill, Neubelt 2016): the table
// lookup, the integral of the transformed clamped cosine over a polygon (clip to z ≥ 0 in the LTC
// space, Lambert's edge sum), Schlick's Fresnel and the view frame. Self-contained (no binding of
// common.wgsl): the composing module declares, before this file,
//   var<storage, read> ltc_table: array<vec4f>;
// filled from LtcTable::gpu_words(): vec4 0 = (n_theta, n_rough, 0, 0); then per cell
// (i_theta, j_rough), at 1 + 2·(j·n_theta + i): (a, b, c, d) of M⁻¹ = [[a,0,b],[0,1,0],[c,0,d]]
// (row-major), then (norm, fresnel, L¹ fit error, 0). Columns: x = sqrt(1 − cos θ_v) uniform in
// [0, 1]; rows: perceptual roughness uniform in [0, 1]; bilinear interpolation.

struct LtcCell {
    minv: mat3x3f,
    norm: f32,
    fresnel: f32,
};

fn ltc_fetch(i: u32, j: u32, nt: u32, k: u32) -> vec4f {
    return ltc_table[1u + 2u * (j * nt + i) + k];
}

fn ltc_lookup(cos_v: f32, rough: f32) -> LtcCell {
    let nt = u32(ltc_table[0].x);
    let nr = u32(ltc_table[0].y);
    let x = sqrt(max(1.0 - clamp(cos_v, 0.0, 1.0), 0.0));
    let fx = x * f32(nt - 1u);
    let fy = clamp(rough, 0.0, 1.0) * f32(nr - 1u);
    let i0 = min(u32(floor(fx)), nt - 2u);
    let j0 = min(u32(floor(fy)), nr - 2u);
    let tx = fx - f32(i0);
    let ty = fy - f32(j0);
    let w00 = (1.0 - tx) * (1.0 - ty);
    let w10 = tx * (1.0 - ty);
    let w01 = (1.0 - tx) * ty;
    let w11 = tx * ty;
    let m = w00 * ltc_fetch(i0, j0, nt, 0u) + w10 * ltc_fetch(i0 + 1u, j0, nt, 0u) + w01 * ltc_fetch(i0, j0 + 1u, nt, 0u) + w11 * ltc_fetch(i0 + 1u, j0 + 1u, nt, 0u);
    let s = w00 * ltc_fetch(i0, j0, nt, 1u) + w10 * ltc_fetch(i0 + 1u, j0, nt, 1u) + w01 * ltc_fetch(i0, j0 + 1u, nt, 1u) + w11 * ltc_fetch(i0 + 1u, j0 + 1u, nt, 1u);
    var out: LtcCell;
    // Column-major: columns (a, 0, c), (0, 1, 0), (b, 0, d).
    out.minv = mat3x3f(vec3f(m.x, 0.0, m.z), vec3f(0.0, 1.0, 0.0), vec3f(m.y, 0.0, m.w));
    out.norm = s.x;
    out.fresnel = s.y;
    return out;
}

// The angle between two vectors by atan2(|a × b|, a·b): accurate in f32 for small and near-π angles.
fn ltc_angle(a: vec3f, b: vec3f) -> f32 {
    return atan2(length(cross(a, b)), dot(a, b));
}

// ∫_P D dω = (1/2π)·|Σ Θᵢ ẑ·Γᵢ| over M⁻¹P clipped to z ≥ 0 (ltc::integrate_polygon), in [0, 1], as a
// stream: the caller transforms each vertex of P (relative to the shading point, in the shading frame)
// by ltc_transform and hands every edge a→b of the transformed polygon, in order, to ltc_clip_edge
// (Sutherland–Hodgman against z ≥ 0), which hands the clipped polygon's vertices to the edge sum; then
// ltc_integral closes the sum. Nothing is kept in arrays: lavapipe lowers a dynamically indexed private
// array to an if-ladder over all its elements at every access. The sum runs over the same edges in the
// same order as the CPU's loop over the clipped polygon.
struct LtcSum {
    s: f32,
    k: u32,      // the clipped polygon's vertices so far
    first: vec3f,
    prev: vec3f,
};

fn ltc_sum_new() -> LtcSum {
    return LtcSum(0.0, 0u, vec3f(0.0), vec3f(0.0));
}

// M⁻¹v normalised (normalising keeps f32 in range; the edge sum only needs directions).
fn ltc_transform(minv: mat3x3f, v: vec3f) -> vec3f {
    let t = minv * v;
    let l = length(t);
    return select(t, t / l, l > 0.0);
}

// Lambert's term Θ·ẑ·Γ of the clipped polygon's edge a→b.
fn ltc_edge_z(a: vec3f, b: vec3f) -> f32 {
    let c = cross(a, b);
    let cl = length(c);
    if (cl > 0.0) {
        return ltc_angle(a, b) * c.z / cl;
    }
    return 0.0;
}

// The next vertex of the clipped polygon.
fn ltc_emit(acc: ptr<function, LtcSum>, v: vec3f) {
    if ((*acc).k == 0u) {
        (*acc).first = v;
    } else {
        (*acc).s = (*acc).s + ltc_edge_z((*acc).prev, v);
    }
    (*acc).prev = v;
    (*acc).k = (*acc).k + 1u;
}

// One edge a→b of the transformed polygon against z ≥ 0.
fn ltc_clip_edge(acc: ptr<function, LtcSum>, a: vec3f, b: vec3f) {
    if (a.z >= 0.0) {
        ltc_emit(acc, a);
    }
    if ((a.z > 0.0 && b.z < 0.0) || (a.z < 0.0 && b.z > 0.0)) {
        let t = a.z / (a.z - b.z);
        ltc_emit(acc, a + (b - a) * t);
    }
}

// The integral from the streamed edges: 0 where fewer than three vertices are above the horizon.
fn ltc_integral(acc: LtcSum) -> f32 {
    if (acc.k < 3u) {
        return 0.0;
    }
    let s = acc.s + ltc_edge_z(acc.prev, acc.first);
    let e = abs(s) / (2.0 * 3.14159265358979);
    if (!sane(e)) {
        return 0.0;
    }
    return clamp(e, 0.0, 1.0);
}

fn ltc_fresnel_schlick(f0: f32, c: f32) -> f32 {
    let m = clamp(1.0 - c, 0.0, 1.0);
    let m2 = m * m;
    return f0 + (1.0 - f0) * m2 * m2 * m;
}

// The inverse of a 3×3 matrix by its cofactors (glam's DMat3::inverse): M = (M⁻¹)⁻¹ from the cell.
fn ltc_inverse(a: mat3x3f) -> mat3x3f {
    let c0 = cross(a[1], a[2]);
    let c1 = cross(a[2], a[0]);
    let c2 = cross(a[0], a[1]);
    let det = dot(a[0], c0);
    return transpose(mat3x3f(c0, c1, c2)) * (1.0 / det);
}

// A pixel's view in the LTC's terms: the unit view vn, the view frame (t1, t2, n), the table's cell
// for (cos θ_v, roughness) and its M = (M⁻¹)⁻¹. None of it depends on the luminaire, so a pixel
// computes it once (ltc_view) and every luminaire's specular term reuses it — the cell's eight
// storage reads and the inverse were per luminaire and pixel before. ok = false where the eye is on or
// behind the surface (no specular term).
struct LtcView {
    ok: bool,
    vn: vec3f,
    t1: vec3f,
    t2: vec3f,
    cell: LtcCell,
    m: mat3x3f,
};

// The view of the point p with unit normal n (as make_query normalises it) from the eye.
fn ltc_view(p: vec3f, n: vec3f, eye: vec3f, rough: f32) -> LtcView {
    var o: LtcView;
    o.ok = false;
    let vw = eye - p;
    let vl = length(vw);
    if (!(vl > 0.0)) {
        return o;
    }
    o.vn = vw / vl;
    let cos_v = dot(n, o.vn);
    if (!(cos_v > 0.0)) {
        return o;
    }
    let fr = ltc_view_frame(n, o.vn);
    o.t1 = fr[0];
    o.t2 = fr[1];
    o.cell = ltc_lookup(cos_v, rough);
    o.m = ltc_inverse(o.cell.minv);
    o.ok = true;
    return o;
}

// The shading frame (t1, t2) with the view in the t1–n plane (ggx::view_frame).
fn ltc_view_frame(n: vec3f, v: vec3f) -> mat2x3f {
    let t = v - n * dot(v, n);
    let tl = length(t);
    var t1: vec3f;
    if (tl > 1e-6 * max(length(v), 1e-30)) {
        t1 = t / tl;
    } else {
        let s = select(-1.0, 1.0, n.z >= 0.0);
        let a = -1.0 / (s + n.z);
        let b = n.x * n.y * a;
        t1 = vec3f(1.0 + s * n.x * n.x * a, s * b, -s * n.x);
    }
    return mat2x3f(t1, cross(n, t1));
}
