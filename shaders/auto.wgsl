// `auto` (twin of src/shading/auto.rs; issue 6): a point-light pre-pass over every luminaire gives
// each one's share e_i of the pixel's illuminance E; luminaire i may then err by
// a_i = tol·E/(e_i·√n) of its own value (n luminaires with e_i > 0: independent errors of tol·E/√n
// add up to an RMS of tol·E), and gets the first tier whose measured k(τ) ≤ k = |p − c|/s for the
// largest τ ≤ a_i: point (its pre-pass value), gauss4 (four nodes c ± αe₁ ± βe₂, weights ¼), else
// cubature-adaptive with one level. e_i = 0 (centre below the horizon or no light towards p): the
// near-field tier unless the bound dimming·I_max/(|p − c| − s)² (I_max towards p's side of the light
// plane) is within the allowance tol·E/√n.
// Pre-pass culling: a luminaire whose bound is below AUTO_CULL of the sum so far is skipped.
// The model per luminaire (Lum.auto_k[(side·3 + bin)·2 + tier], τ = 1, 3, 10, 30 %) is measured on the CPU
// (shading::auto::measure_model). Composition (src/gpu/shaders.rs): point.wgsl and
// cubature_adaptive.wgsl come before this file with their `method_illuminance` renamed to
// point_illuminance / adaptive_illuminance, METHOD_VARIANT = 1 (one level).
const AUTO_CULL: f32 = 2e-4;
const AUTO_TOL: f32 = 0.01;

// Pre-pass results of this pixel: the allowance tol·E/√n, and the running sum of the second pass
// (which recomputes each e_i, with the same culling decisions, rather than keeping them: lavapipe
// lowers a dynamically indexed private array to if-ladders, which cost more than the lookup).
var<private> auto_allow: f32;
var<private> auto_run: f32;

// The bound dimming·I_max/(|p − c| − s)² with I_max towards p's side of the light plane
// (shading::auto::bound); 3e38 closer than the diameter.
fn auto_bound(li: u32, p: vec3f, dim: f32) -> f32 {
    let h = dot(p - lums[li].pos.xyz, lums[li].nadir.xyz);
    var imax = max(lums[li].c0.w, lums[li].c90.w);
    if (h > 0.0) {
        imax = lums[li].c0.w;
    } else if (h < 0.0) {
        imax = lums[li].c90.w;
    }
    if (!(imax > 0.0)) {
        return 0.0;
    }
    let dd = length(p - lums[li].centroid.xyz) - lums[li].extra.z;
    if (dd <= 0.0) {
        return 3.0e38;
    }
    return dim * imax / (dd * dd);
}

// A luminaire's point estimate (dimming included) or −1 when culled against `sum`.
fn auto_point(li: u32, p: vec3f, n: vec3f, sum: f32) -> f32 {
    let dim = lums[li].pos.w;
    if (!(dim > 0.0)) {
        return -1.0;
    }
    if (sum > 0.0 && auto_bound(li, p, dim) < AUTO_CULL * sum) {
        return -1.0;
    }
    var r = 0u;
    let e = dim * point_illuminance(li, p, n, &r);
    if (e > 0.0 && e < 3.0e38) {
        return e;
    }
    return 0.0;
}

fn auto_prepass(p: vec3f, n: vec3f) {
    var sum = 0.0;
    var lit = 0.0;
    for (var i = 0u; i < frame.size.z; i = i + 1u) {
        let e = auto_point(i, p, n, sum);
        if (e > 0.0) {
            sum = sum + e;
            lit = lit + 1.0;
        }
    }
    auto_allow = AUTO_TOL * sum / sqrt(max(lit, 1.0));
    auto_run = 0.0;
}

// gauss4 (shading::auto::gauss4).
fn auto_gauss4(li: u32, p: vec3f, n: vec3f) -> f32 {
    let nl = length(n);
    if (!(nl > 0.0)) {
        return 0.0;
    }
    let nu = n / nl;
    let g = guard_point(li, p, nu);
    let c = lums[li].centroid.xyz;
    let u = lums[li].gauss_u.xyz;
    let v = lums[li].gauss_v.xyz;
    return point_light_at(li, g.xyz, nu, c + u + v, 0.25) + point_light_at(li, g.xyz, nu, c + u - v, 0.25)
        + point_light_at(li, g.xyz, nu, c - u + v, 0.25) + point_light_at(li, g.xyz, nu, c - u - v, 0.25);
}

// The tier (0 point, 1 gauss4, 2 near field) for an allowed relative error a (shading::auto::tier).
fn auto_tier(li: u32, p: vec3f, a: f32) -> u32 {
    let d = p - lums[li].centroid.xyz;
    let dl = length(d);
    let k = dl / lums[li].extra.z;
    let h = dot(d, lums[li].nadir.xyz);
    // elevation bins 0–20°, 20–50°, 50–90° by the sine (no asin): sin 20° = 0.34202, sin 50° = 0.76604
    var se = 1.0;
    if (dl > 0.0) {
        se = abs(h) / dl;
    }
    var b = 2u;
    if (se < 0.34202014) {
        b = 0u;
    } else if (se < 0.76604444) {
        b = 1u;
    }
    if (h < 0.0) {
        b = b + 3u;
    }
    // largest τ ≤ a (the smallest when a is below it)
    var t = 0u;
    if (a >= 0.3) {
        t = 3u;
    } else if (a >= 0.1) {
        t = 2u;
    } else if (a >= 0.03) {
        t = 1u;
    }
    if (k >= lums[li].auto_k[b * 2u][t]) {
        return 0u;
    }
    if (k >= lums[li].auto_k[b * 2u + 1u][t]) {
        return 1u;
    }
    return 2u;
}

fn method_illuminance(li: u32, p: vec3f, n: vec3f, rng: ptr<function, u32>) -> f32 {
    if (li == 0u) {
        auto_prepass(p, n);
    }
    let dim = lums[li].pos.w;
    if (!(dim > 0.0)) {
        return 0.0;
    }
    // e_i again, culled exactly as in the pre-pass (same running sum)
    let ei = auto_point(li, p, n, auto_run);
    if (ei < 0.0) {
        return 0.0;
    }
    auto_run = auto_run + ei;
    var tier = 0u;
    if (ei > 0.0) {
        tier = auto_tier(li, p, auto_allow / ei);
    } else if (auto_bound(li, p, dim) > auto_allow) {
        tier = 2u;
    }
    if (tier == 0u) {
        return ei / dim;
    }
    if (tier == 1u) {
        return auto_gauss4(li, p, n);
    }
    return adaptive_illuminance(li, p, n, rng);
}
