// `reference` (twin of src/shading/reference.rs): E = (1/A) ∫_A I(ω_x)·cos θ_in / r² dA over the
// horizon-clipped polygon, fan-triangulated around q (the foot clamped into the polygon), each
// triangle (q, a, b) swept by rays from q to the edge point e(s) = a + s(b − a) and along each ray by
// the CPU's logarithmic substitution ρ² = s_q²·expm1(w·λ), λ = ln1p(R²/s_q²), s_q = |p − q|:
//   E_T = ∫₀¹∫₀¹ (1/A)·I(ω)·cos θ_in/r² · 2A_T/R² · (ρ² + s_q²) · λ/2  dw ds,
// a bounded, smooth integrand ((ρ² + s_q²)/r² ∈ [½, 1]).
// The CPU integrates adaptively (Gauss–Kronrod, a heap of regions, to 1e-4) with the ray's angle ψ
// about q as outer variable; a GPU thread has no heap, so each frame applies a fixed composite
// 4-point Gauss–Legendre rule, REF_PANELS panels per direction, whose panel grid is shifted by a
// per-frame offset (frame 0: none; first and last panels partial), and the frames are averaged.
// As the CPU seeds its regions so that none spans more than 20° seen from p (a narrow beam cannot fall
// between the nodes unseen), each triangle gets at least REF_PANELS panels per direction and more
// where it spans more than REF_PANEL_MAX_RAD = 5° per panel seen from p, up to REF_MAX_PANELS
// (measured on the narrow-beam files near a wall, tests/gpu_methods.rs: 10° per panel left 7e-3
// after 2 frames, 5° 3.8e-3; after 4 frames 2e-3).
// For a fixed rule the edge parameter s is the better outer variable (measured, tests/gpu_methods.rs
// and gpu_scenes.rs, 4 frames: worst 3.9e-4 against the CPU with s, 4.2e-3 with ψ); both
// parametrise the same integral.

const REF_PANELS: u32 = 2u;
const REF_MAX_PANELS: u32 = 12u;
const REF_PANEL_MAX_RAD: f32 = 0.08726646; // 5°

// expm1 and ln1p for f32 with small-argument care (the plain forms lose all digits near 0).
fn expm1_f(x: f32) -> f32 {
    if (abs(x) < 1e-3) {
        return x * (1.0 + x * (0.5 + x / 6.0));
    }
    return exp(x) - 1.0;
}

fn ln1p_f(x: f32) -> f32 {
    if (abs(x) < 1e-3) {
        return x * (1.0 - x * (0.5 - x / 3.0));
    }
    // log(1 + x) corrected by the rounding of 1 + x (Goldberg 1991, "What every computer scientist
    // should know about floating-point arithmetic", Theorem 4).
    let u = 1.0 + x;
    if (u == 1.0) {
        return x;
    }
    return log(u) * x / (u - 1.0);
}

fn normalize_or_zero(v: vec3f) -> vec3f {
    let l = length(v);
    if (l > 0.0) {
        return v / l;
    }
    return vec3f(0.0);
}

struct RefTri {
    q: vec3f,
    a: vec3f,
    ab: vec3f,
    two_area: f32, // 2·area of the triangle
    ok: bool,
};

fn ref_tri(q: vec3f, a: vec3f, b: vec3f) -> RefTri {
    var t: RefTri;
    t.q = q;
    t.a = a;
    t.ab = b - a;
    t.two_area = length(cross(a - q, t.ab));
    t.ok = t.two_area > 0.0;
    return t;
}

// One exit, no early `return` (see the loops of method_illuminance): 0 where the node is degenerate
// or below the horizon.
fn ref_g(li: u32, qy: Query, t: RefTri, sq2: f32, s: f32, w: f32) -> f32 {
    let e = t.a + t.ab * s;
    let qe = e - t.q;
    let r2_edge = dot(qe, qe);
    var out = 0.0;
    if (r2_edge > 0.0) {
        let lambda = ln1p_f(r2_edge / sq2);
        let rho2 = sq2 * expm1_f(w * lambda);
        let frac = sqrt(clamp(rho2 / r2_edge, 0.0, 1.0));
        let x = t.q + qe * frac;
        let v = x - qy.p;
        let r2 = dot(v, v);
        if (r2 > 0.0) {
            let r = sqrt(r2);
            let cos_in = dot(qy.n, v) / r;
            if (cos_in > 0.0) {
                let i = intensity_towards(li, -v / r);
                out = i * cos_in / r2 * t.two_area / r2_edge * (rho2 + sq2) * 0.5 * lambda;
            }
        }
    }
    return out;
}

fn method_illuminance(li: u32, p: vec3f, n: vec3f, rng: ptr<function, u32>) -> f32 {
    let qy = make_query(li, p, n);
    let pq = qy.p - qy.q;
    let sq2 = dot(pq, pq);
    var e = 0.0;
    if (qy.valid && qy.nclip > 0u && sq2 > 0.0) {
        e = ref_sum(li, qy, sq2);
    }
    return e;
}

// The panels' sum over the fan (method_illuminance's body; one exit).
fn ref_sum(li: u32, qy: Query, sq2: f32) -> f32 {
    // 4-point Gauss–Legendre on [0, 1].
    var gx = array<f32, 4>(0.0694318442029737, 0.3300094782075719, 0.6699905217924281, 0.9305681557970263);
    var gw = array<f32, 4>(0.1739274225687269, 0.3260725774312731, 0.3260725774312731, 0.1739274225687269);
    // Panel offsets of this frame (0 for the first frame; by select, not an `if` on the frame index:
    // common.wgsl, lum_count).
    var st = pcg(frame.size.w * 7919u + 17u);
    let first = frame.size.w == 0u;
    let os = select(rand01(&st), 0.0, first);
    let ow = select(rand01(&st), 0.0, first);
    let nadir = lums[li].nadir.xyz;
    let tol = fan_tol(li);
    let m = qy.nclip;
    var e = 0.0;
    // (lavapipe caps each loop at 65535 iterations per invocation: the renderer dispatches the
    // reference one luminaire at a time and the axis search is unrolled, axis_search_unrolled.wgsl.)
    for (var ti = 0u; ti < m; ti = ti + 1u) {
        let b = clip[select(ti + 1u, 0u, ti + 1u == m)];
        let t = ref_tri(qy.q, clip[ti], b);
        if (fan_area2(qy.q, m, ti, nadir) > tol && t.ok) {
            let dq = normalize_or_zero(qy.q - qy.p);
            let da = normalize_or_zero(clip[ti] - qy.p);
            let db = normalize_or_zero(b - qy.p);
            let es = angle_between(da, db);
            let ew = max(angle_between(dq, da), angle_between(dq, db));
            let ns = clamp(u32(ceil(es / REF_PANEL_MAX_RAD)), REF_PANELS, REF_MAX_PANELS);
            let nw = clamp(u32(ceil(ew / REF_PANEL_MAX_RAD)), REF_PANELS, REF_MAX_PANELS);
            var et = 0.0;
            for (var ps = 0u; ps <= ns; ps = ps + 1u) {
                let s0 = clamp((f32(ps) - os) / f32(ns), 0.0, 1.0);
                let s1 = clamp((f32(ps) + 1.0 - os) / f32(ns), 0.0, 1.0);
                for (var pw = 0u; pw <= nw; pw = pw + 1u) {
                    let w0 = clamp((f32(pw) - ow) / f32(nw), 0.0, 1.0);
                    let w1 = clamp((f32(pw) + 1.0 - ow) / f32(nw), 0.0, 1.0);
                    if (s1 > s0 && w1 > w0) {
                        var acc = 0.0;
                        for (var i = 0u; i < 4u; i = i + 1u) {
                            let s = s0 + (s1 - s0) * gx[i];
                            var row = 0.0;
                            for (var j = 0u; j < 4u; j = j + 1u) {
                                row = row + gw[j] * ref_g(li, qy, t, sq2, s, w0 + (w1 - w0) * gx[j]);
                            }
                            acc = acc + gw[i] * row;
                        }
                        et = et + acc * (s1 - s0) * (w1 - w0);
                    }
                }
            }
            e = e + et;
        }
    }
    return e / lums[li].nadir.w;
}
