// The paper's cubature (twin of src/shading/cubature.rs; Luksch, Prost, Wimmer 2020, §4). The
// variant is METHOD_VARIANT, set by the composition (src/gpu/shaders.rs): 0 = `cubature-eq9`,
// 1 = `cubature` (Eq. 10), 2 = `cubature-dotout`.
// Fan of the clipped polygon around q; per triangle: Ω_T (Van Oosterom–Strackee), per corner
// Iᵢ = I(ωᵢ), cᵢ = max(|cos θ_out,i|, 1e-6), Lᵢ = Iᵢ/(A·cᵢ), kᵢ = max(0, cos θ_in,i);
//   Eq. 9:   E_T = Ω_T/3 · Σ Lᵢkᵢ;   Eq. 10: E_T = Ω_T · mean(L) · mean(k);
//   dot-out: E_T = P_T · Σ Iᵢ / (A·Σ cᵢ), P_T = ∫_T cos θ_in dω the triangle's exact projected solid
//            angle (Lambert's edge sum): the mean intensity over the mean |cos θ_out|.
// COS_OUT_MIN is shading::COS_OUT_MIN (a last safety net; the light-plane guard bounds 1/|cos θ_out|).
const COS_OUT_MIN: f32 = 1e-12;

// One corner of a fan triangle: v = x − p, I = I(ω) towards p, c = max(|cos θ_out|, COS_OUT_MIN),
// k = max(0, cos θ_in); zero (c = 1) when x = p.
struct CubCorner {
    v: vec3f,
    i: f32,
    c: f32,
    k: f32,
};

fn cub_corner(li: u32, qy: Query, x: vec3f) -> CubCorner {
    var o: CubCorner;
    o.v = x - qy.p;
    o.i = 0.0;
    o.c = 1.0;
    o.k = 0.0;
    let r = length(o.v);
    if (r > 0.0) {
        let d = o.v / r;
        o.i = intensity_towards(li, -d);
        o.c = max(abs(dot(d, lums[li].nadir.xyz)), COS_OUT_MIN);
        o.k = max(dot(qy.n, d), 0.0);
    }
    return o;
}

// Fan triangle t = (q, clip[t], clip[t + 1 mod m]) with its corners looked up (cq at q, cn, cb).
fn cub_triangle(qy: Query, m: u32, t: u32, cq: CubCorner, cn: CubCorner, cb: CubCorner, a_inv: f32, nadir: vec3f, tol: f32) -> f32 {
    if (!(fan_area2(qy.q, m, t, nadir) > tol)) {
        return 0.0;
    }
    let omega = solid_angle(cq.v, cn.v, cb.v);
    if (!(omega > 0.0)) {
        return 0.0;
    }
    if (METHOD_VARIANT == 0u) {
        return omega / 3.0 * (cq.i * a_inv / cq.c * cq.k + cn.i * a_inv / cn.c * cn.k + cb.i * a_inv / cb.c * cb.k);
    } else if (METHOD_VARIANT == 1u) {
        let lm = (cq.i * a_inv / cq.c + cn.i * a_inv / cn.c + cb.i * a_inv / cb.c) / 3.0;
        let km = (cq.k + cn.k + cb.k) / 3.0;
        return omega * lm * km;
    }
    let cs = cq.c + cn.c + cb.c;
    let e0 = lambert_edge(cq.v, cn.v, qy.n);
    let e1 = lambert_edge(cn.v, cb.v, qy.n);
    let e2 = lambert_edge(cb.v, cq.v, qy.n);
    let sum = e0 + e1 + e2;
    var proj = 0.5 * abs(sum);
    // seen edge-on from near the light plane the terms cancel to O(h), which f32 cannot keep:
    // Ω·mean(cos θ_in) there (Ω is O(h) itself)
    if (edge_sum_lost(sum, abs(e0) + abs(e1) + abs(e2), max(cq.c, max(cn.c, cb.c)))) {
        proj = omega * (cq.k + cn.k + cb.k) / 3.0;
    }
    return proj * (cq.i + cn.i + cb.i) * a_inv / cs;
}

// Each corner is looked up once, not once per triangle: the fan's centre q once and every clipped
// vertex once, carried from one triangle to the next — m + 1 lookups for m triangles instead of 3m,
// with the same values; the last triangle (q, clip[m − 1], clip[0]) takes vertex 0's corner from the
// first, after the loop. One lookup call site in one loop: a SIMD software rasteriser pays for every
// lookup written in the code (both sides of a branch run), and the shader compiler for every
// inlined copy (the triangle's arithmetic, without a lookup, is written twice).
fn method_illuminance(li: u32, p: vec3f, n: vec3f, rng: ptr<function, u32>) -> f32 {
    let qy = make_query(li, p, n);
    if (!qy.valid || qy.nclip == 0u) {
        return 0.0;
    }
    let nadir = lums[li].nadir.xyz;
    let a_inv = 1.0 / lums[li].nadir.w;
    let m = qy.nclip;
    let tol = fan_tol(li);
    var cq: CubCorner;
    var c0: CubCorner;
    var ca: CubCorner;
    var e = 0.0;
    // s = 0: q; s ≥ 1: vertex s − 1, the far corner of fan triangle s − 2
    for (var s = 0u; s < m + 1u; s = s + 1u) {
        var x = qy.q;
        if (s >= 1u) {
            x = clip[s - 1u];
        }
        let cb = cub_corner(li, qy, x);
        let cn = ca;
        ca = cb;
        if (s == 0u) {
            cq = cb;
        }
        if (s == 1u) {
            c0 = cb;
        }
        if (s >= 2u) {
            e = e + cub_triangle(qy, m, s - 2u, cq, cn, cb, a_inv, nadir, tol);
        }
    }
    return e + cub_triangle(qy, m, m - 1u, cq, ca, c0, a_inv, nadir, tol);
}
