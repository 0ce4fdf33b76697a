// `auto` (twin of src/shading/auto.rs; issue 6): a point-light pre-pass over every luminaire gives
// each one's share e_i of the pixel's illuminance E; luminaire i may then err by
// a_i = tol·E/(e_i·√n) of its own value (n luminaires with e_i > 0: independent errors of tol·E/√n
// add up to an RMS of tol·E), and gets the tier its measured model gives for the cell of
// k = |p − c|/s, its elevation bin and the largest τ ≤ a_i: the cheapest within τ, else the most
// accurate, of point (its pre-pass value), gauss4 (four nodes c ± αe₁ ± βe₂, weights ¼), gauss5
// (a degree-5 rule of 3 to 9 nodes) and cubature-adaptive with one level or with two (two closer than
// the model's grid).
// e_i = 0 (centre below the horizon or no light towards p): skipped when the bound B (auto_bound
// below) is within the allowance tol·E/√n; the clipped point (the polygon clipped by p's tangent
// plane as a point light at its centroid with the share A_c/A) when the centre is behind p's horizon
// and the model gives the point for the τ of allowance/B; else the near-field tier (one level).
// Pre-pass culling: a luminaire whose bound is below AUTO_CULL of the sum so far is skipped.
// The model per luminaire (Lum.auto_t, types.wgsl) is measured on the CPU
// (shading::auto::measure_model). Composition (src/gpu/shaders.rs): point.wgsl and
// cubature_adaptive.wgsl come before this file with their `method_illuminance` renamed to
// point_illuminance / adaptive_illuminance and their levels read from `auto_levels` (below); no illum_main.
//
// Execution: three passes per band of rows and group of ≤ 32 luminaires (src/gpu/mod.rs,
// `Renderer::dispatch_auto`), not one kernel with a branch per tier. `auto_classify` (per pixel)
// runs the pre-pass, adds the point-tier luminaires' e_i to the accumulator and appends the pixel,
// with bit masks of its luminaires per tier, to the Gauss-rule (gauss4 and gauss5), clipped-point and
// near-field lists;
// `auto_args` turns the lists' lengths into indirect dispatch sizes; `auto_gauss`, `auto_clipped` and
// `auto_near` (one invocation per listed pixel, so one writer per pixel per pass) evaluate only the
// listed luminaires. Why: a SIMD software rasteriser (lavapipe's gallivm; SwiftShader is built alike, not measured) executes both sides
// of every branch under a lane mask, so in one kernel every pixel paid for gauss4 and the adaptive
// cubature even where no luminaire needed them — measured on lavapipe, office-24 at 256×144 with
// every tier forced to point: 751 ms against `point`'s 74 ms, 186 ms with the gauss4 and
// cubature-adaptive code removed (examples/auto_speed.rs). On a GPU the lists also keep the warps
// of the expensive tiers full.
const AUTO_CULL: f32 = 2e-4;
// The tolerance (0.01 for `auto`, T/100 for `auto:T`): frame.method.y, so that one pipeline serves every T.
fn auto_tol() -> f32 {
    return bitcast<f32>(frame.method.y);
}

// The bound dimming·I_max·min(1, h/d)/d², d = |p − c| − R − ε, h = n·(c − p) + R·|n_⊥| + ε, with
// I_max towards p's side of the light plane and R the circumradius (gauss_u.w)
// (shading::auto::bound); 3e38 closer than R, 0 when the polygon is behind p's tangent plane.
// nu is p's unit normal and hp = (p − luminous centre)·nadir, p's height over the light plane.
// (|n_⊥| = √(1 − (n·nadir)²) for unit n and nadir.)
fn auto_bound_at(li: u32, p: vec3f, nu: vec3f, hp: f32, dim: f32) -> f32 {
    var imax = max(lums[li].c0.w, lums[li].c90.w);
    if (hp > 0.0) {
        imax = lums[li].c0.w;
    } else if (hp < 0.0) {
        imax = lums[li].c90.w;
    }
    let c = lums[li].centroid.xyz;
    let r = lums[li].gauss_u.w;
    let eps = lums[li].centroid.w;
    let nd = dot(nu, lums[li].nadir.xyz);
    let h = dot(nu, c - p) + r * sqrt(max(1.0 - nd * nd, 0.0)) + eps;
    if (!(imax > 0.0) || !(h > 0.0)) {
        return 0.0;
    }
    let dd = length(p - c) - r - eps;
    if (dd <= 0.0) {
        return 3.0e38;
    }
    return dim * imax * min(1.0, h / dd) / (dd * dd);
}

// A luminaire's point estimate (dimming included) at p with unit normal nu, when it is positive and
// finite; else −B, minus its bound (auto_bound_at, ≤ 0: the classify loop's unlit case needs it, so it
// is computed once here), or AUTO_CULLED when culled against `sum`: point.wgsl's method_illuminance
// with the normal normalised by the caller and p's height over the light plane shared by the bound
// and the guard (the pre-pass runs it for every luminaire and pixel).
const AUTO_CULLED: f32 = -3.4e38; // below −B for every bound B ≤ 3e38
fn auto_point(li: u32, p: vec3f, nu: vec3f, sum: f32) -> f32 {
    let dim = lums[li].pos.w;
    if (!(dim > 0.0)) {
        return AUTO_CULLED;
    }
    let pos = lums[li].pos.xyz;
    let nadir = lums[li].nadir.xyz;
    let hp = dot(p - pos, nadir);
    let b = auto_bound_at(li, p, nu, hp, dim);
    if (sum > 0.0 && b < AUTO_CULL * sum) {
        return AUTO_CULLED;
    }
    let g = guard_point_at(li, p, nu, hp);
    let e = dim * point_light_at(li, g.xyz, nu, pos, 1.0);
    if (sane(e)) {
        return e;
    }
    return -b;
}

// Node k of gauss4 (offset from the centroid, weight): c ± α e₁ ± β e₂, ¼ each (shading::auto::gauss4).
fn auto_gauss4_node(li: u32, k: u32) -> vec4f {
    let u = select(-1.0, 1.0, (k & 1u) != 0u) * lums[li].gauss_u.xyz;
    let v = select(-1.0, 1.0, (k & 2u) != 0u) * lums[li].gauss_v.xyz;
    return vec4f(u + v, 0.25);
}

// Node k of gauss5 (shading::auto::gauss5_node): code 0 Stroud's seven-node disc rule on the axes
// g5_u, g5_v; code n = 1, 2, 3 the product of 3-node Gauss–Legendre along g5_u and n nodes across.
// w = 0 past the last node.
fn auto_gauss5_node(li: u32, k: u32) -> vec4f {
    let u = lums[li].g5_u.xyz;
    let v = lums[li].g5_v.xyz;
    let code = u32(lums[li].g5_u.w);
    if (code == 0u) {
        if (k == 0u) {
            return vec4f(0.0, 0.0, 0.0, 0.25);
        }
        if (k > 6u) {
            return vec4f(0.0);
        }
        let a = f32(k - 1u) * (PI / 3.0);
        return vec4f((u * cos(a) + v * sin(a)) * 0.81649658, 0.125);
    }
    let nn = min(code, 3u);
    if (k >= 3u * nn) {
        return vec4f(0.0);
    }
    let i = k / nn;
    let j = k % nn;
    let x = (f32(i) - 1.0) * 0.77459667;
    let wx = select(5.0 / 18.0, 8.0 / 18.0, i == 1u);
    var y = 0.0;
    var wy = 1.0;
    if (nn == 2u) {
        y = (f32(j) * 2.0 - 1.0) * 0.57735027;
        wy = 0.5;
    } else if (nn == 3u) {
        y = (f32(j) - 1.0) * 0.77459667;
        wy = select(5.0 / 18.0, 8.0 / 18.0, j == 1u);
    }
    return vec4f(u * x + v * y, wx * wy);
}

// gauss4 (five = false) or gauss5 (shading::auto::gauss4, gauss5): Σ w_k · the point light at c + o_k.
// One loop for both, so that the lanes of a SIMD rasteriser that hold either run the same code.
fn auto_gauss_rule(li: u32, p: vec3f, n: vec3f, five: bool) -> f32 {
    let nl = length(n);
    if (!(nl > 0.0)) {
        return 0.0;
    }
    let nu = n / nl;
    let g = guard_point(li, p, nu);
    let c = lums[li].centroid.xyz;
    var e = 0.0;
    for (var k = 0u; k < 9u; k = k + 1u) {
        var o = vec4f(0.0);
        if (five) {
            o = auto_gauss5_node(li, k);
        } else if (k < 4u) {
            o = auto_gauss4_node(li, k);
        }
        if (!(o.w > 0.0)) {
            break;
        }
        e = e + point_light_at(li, g.xyz, nu, c + o.xyz, o.w);
    }
    return e;
}

// The clipped point (shading::auto::clipped_point): the polygon clipped by p's tangent plane, of area
// A_c and centroid c_c (fan from its first vertex), as a point light at c_c with the share A_c/A.
fn auto_clipped_point(li: u32, p: vec3f, n: vec3f) -> f32 {
    let qy = make_query(li, p, n);
    let area = lums[li].nadir.w;
    if (!qy.valid || qy.nclip < 3u || !(area > 0.0)) {
        return 0.0;
    }
    let nadir = lums[li].nadir.xyz;
    let o = clip[0];
    var c = vec3f(0.0);
    var w = 0.0;
    for (var i = 1u; i + 1u < qy.nclip; i = i + 1u) {
        let a = 0.5 * dot(cross(clip[i] - o, clip[i + 1u] - o), nadir);
        c = c + (o + clip[i] + clip[i + 1u]) * (a / 3.0);
        w = w + a;
    }
    if (!(abs(w) > 0.0)) {
        return 0.0;
    }
    return point_light(li, qy, c / w, min(abs(w) / area, 1.0));
}

// cubature-adaptive's levels in the near-field pass (its ca_levels() in this composition).
var<private> auto_levels: u32 = 1u;
const AUTO_K0: f32 = 0.25;  // shading::auto::K0
const AUTO_CELLS: u32 = 17u; // shading::auto::CELLS

// The tier (the model's codes, shading::auto::Tier::code: 0 point, 1 gauss4, 2 gauss5, 3 near field
// with one level, 4 with two; 5 is the clipped point's, chosen by the caller) for an allowed relative
// error a (shading::auto::tier).
fn auto_tier(li: u32, p: vec3f, a: f32) -> u32 {
    // (no square root or logarithm: the bins by squares, the cell by the float exponent)
    let d = p - lums[li].centroid.xyz;
    let d2 = dot(d, d);
    let h = dot(d, lums[li].nadir.xyz);
    // elevation bins 0–20°, 20–50°, 50–90° by the sine: sin² 20° = 0.11697778, sin² 50° = 0.58682409
    // (d = 0 is the top bin)
    var b = 2u;
    if (h * h < 0.11697778 * d2) {
        b = 0u;
    } else if (h * h < 0.58682409 * d2) {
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
    // the distance cell (shading::auto::cell) ⌊2·log₂(k/K0)⌋ = ⌊log₂ x⌋, x = (k/K0)² = d²/(K0·s)²,
    // the exponent of x as an f32; closer than the grid (x < 1, or NaN): two levels
    let ks = AUTO_K0 * lums[li].extra.z;
    let x = d2 / (ks * ks);
    if (!(x >= 1.0)) {
        return 4u;
    }
    let cell = min((bitcast<u32>(x) >> 23u) - 127u, AUTO_CELLS - 1u);
    let w = (b * 4u + t) * 2u + cell / 10u;
    return min((lums[li].auto_t[w / 4u][w % 4u] >> (3u * (cell % 10u))) & 7u, 4u);
}

// The work lists of one band and luminaire group: n1, n2, n3 the lengths of the Gauss-rule,
// near-field and clipped-point lists; items[0, cap) the Gauss-rule list, items[cap, 2·cap) the
// near-field list, items[2·cap, 3·cap) the clipped-point list (cap = a third of the array), each item
// (pixel index, bit mask of the group's luminaires in that tier, a second mask, 0): in the
// Gauss-rule list the masks of gauss4's and of gauss5's luminaires, in the near-field list the mask
// of those of them with two levels.
struct AutoWork {
    n1: atomic<u32>,
    n2: atomic<u32>,
    n3: atomic<u32>,
    pad0: u32,
    items: array<vec4u>,
};
@group(0) @binding(7) var<storage, read_write> auto_work: AutoWork;
// Indirect dispatch sizes: [0..3) the Gauss-rule pass, [4..7) the near-field pass, [8..11) the
// clipped-point pass.
@group(0) @binding(8) var<storage, read_write> auto_args: array<u32, 12>;
// The tiers view (src/gpu/mod.rs, View::Tiers): per pixel, how many luminaires a Gauss rule (bits
// 0–9), the near field (10–19) and the clipped point (20–29) evaluated — shading::auto::Stats's gauss4 +
// gauss5, near and clipped —, added up over the luminaire groups (each frame starts at 0).
@group(0) @binding(13) var<storage, read_write> auto_tiers: array<u32>;

const AUTO_GROUP: u32 = 32u;
// The pre-pass values of the group's luminaires (auto_point: e_i, −B or AUTO_CULLED) for the tier loop.
// A private array indexed only by the luminaire loops' counter, the same in every lane: lavapipe
// lowers it to an if-ladder whose branches every lane of a SIMD group takes alike, so each access
// costs a few uniform branches. It held them in workgroup memory before (auto_e[lix·32 + i]), whose
// per-lane accesses cost more: office-24 at 256×144, `auto_speed` with the list passes skipped
// (a scratch switch), the classify pass 23.4 → 20.5 ms against `point`'s 13.9; whole frames `auto`
// 89 → 84 ms, `auto:50` 39 → 35 (docs/methods.md).
var<private> auto_e: array<f32, 32>;

@compute @workgroup_size(8, 8)
fn auto_classify(@builtin(global_invocation_id) gid: vec3u) {
    let pix = surface_pixel(gid);
    if (pix < 0) {
        return;
    }
    let idx = u32(pix);
    let p = gbuf_pos[idx].xyz;
    let n = gbuf_nrm[idx].xyz;
    let nl = length(n);
    if (!(nl > 0.0)) {
        return;
    }
    let nu = n / nl;
    let lr = lum_range();
    let l0 = lr.x;
    let l1 = min(lr.y, l0 + AUTO_GROUP);
    // the pre-pass over every luminaire (the allowance needs the whole E), culling against the
    // running sum; the group's e_i kept
    var sum = 0.0;
    var lit = 0.0;
    let nlum = lum_count();
    for (var i = 0u; i < nlum; i = i + 1u) {
        let e = auto_point(i, p, nu, sum);
        if (i >= l0 && i < l1) {
            auto_e[i - l0] = e;
        }
        if (e > 0.0) {
            sum = sum + e;
            lit = lit + 1.0;
        }
    }
    let allow = auto_tol() * sum / sqrt(max(lit, 1.0));
    var acc = 0.0;
    var m1 = 0u;
    var m2 = 0u;
    var m3 = 0u;
    var m4 = 0u;
    var m5 = 0u;
    for (var i = l0; i < l1; i = i + 1u) {
        let ei = auto_e[i - l0];
        if (ei <= AUTO_CULLED) {
            continue;
        }
        // one auto_tier call for both cases (shading::auto::tier, tier_unlit): the relative allowance
        // is allow/e_i for a lit centre, allow/B for an unlit one (B = −e_i, auto_point)
        let b = max(-ei, 0.0);
        let a = allow / select(max(b, 1e-30), ei, ei > 0.0);
        var tier = auto_tier(i, p, a);
        if (!(ei > 0.0)) {
            if (b <= allow) {
                tier = 0u;
            } else if (allow > 0.0 && tier == 0u && b < 3.0e38 && dot(n, lums[i].pos.xyz - p) <= 0.0) {
                tier = 5u;
            } else {
                tier = 3u;
            }
        }
        let bit = 1u << (i - l0);
        if (tier == 0u) {
            // (ei includes the dimming; shading::sanitize as in illum_main)
            if (sane(ei)) {
                acc = acc + ei;
            }
        } else if (tier == 1u) {
            m1 = m1 | bit;
        } else if (tier == 2u) {
            m5 = m5 | bit;
        } else if (tier == 5u) {
            m3 = m3 | bit;
        } else {
            m2 = m2 | bit;
            if (tier == 4u) {
                m4 = m4 | bit;
            }
        }
    }
    accum[idx] = accum[idx] + acc;
    auto_tiers[idx] = auto_tiers[idx] + (countOneBits(m1 | m5) | (countOneBits(m2) << 10u) | (countOneBits(m3) << 20u));
    let cap = arrayLength(&auto_work.items) / 3u;
    if ((m1 | m5) != 0u) {
        let k = atomicAdd(&auto_work.n1, 1u);
        if (k < cap) {
            auto_work.items[k] = vec4u(idx, m1, m5, 0u);
        }
    }
    if (m2 != 0u) {
        let k = atomicAdd(&auto_work.n2, 1u);
        if (k < cap) {
            auto_work.items[cap + k] = vec4u(idx, m2, m4, 0u);
        }
    }
    if (m3 != 0u) {
        let k = atomicAdd(&auto_work.n3, 1u);
        if (k < cap) {
            auto_work.items[2u * cap + k] = vec4u(idx, m3, 0u, 0u);
        }
    }
}

// The lists' lengths as workgroup counts of the two list passes (64 items a workgroup).
@compute @workgroup_size(1)
fn auto_dispatch_args() {
    let cap = arrayLength(&auto_work.items) / 3u;
    auto_args[0] = (min(atomicLoad(&auto_work.n1), cap) + 63u) / 64u;
    auto_args[1] = 1u;
    auto_args[2] = 1u;
    auto_args[4] = (min(atomicLoad(&auto_work.n2), cap) + 63u) / 64u;
    auto_args[5] = 1u;
    auto_args[6] = 1u;
    auto_args[8] = (min(atomicLoad(&auto_work.n3), cap) + 63u) / 64u;
    auto_args[9] = 1u;
    auto_args[10] = 1u;
}

// Item k of a list (tier 1 the Gauss rules, 2 near field, 3 clipped point): (pixel index, luminaire
// mask, second mask, 0); masks 0 past its end.
fn auto_item(k: u32, tier: u32) -> vec4u {
    let cap = arrayLength(&auto_work.items) / 3u;
    if (tier == 1u) {
        if (k < min(atomicLoad(&auto_work.n1), cap)) {
            return auto_work.items[k];
        }
    } else if (tier == 2u) {
        if (k < min(atomicLoad(&auto_work.n2), cap)) {
            return auto_work.items[cap + k];
        }
    } else if (k < min(atomicLoad(&auto_work.n3), cap)) {
        return auto_work.items[2u * cap + k];
    }
    return vec4u(0u);
}

// The listed pixel k of tier `tier`'s list (1 the Gauss rules — gauss4, or gauss5 for the
// luminaires of the item's second mask —, 2 near field — cubature-adaptive, one level or, for the
// luminaires of the item's second mask, two —, 3 clipped point): its luminaires of that tier, dimmed
// and sanitised, added to its accumulator. Each entry point below passes its tier as a constant, so
// once the call is inlined it holds only its own tier's code (see the execution note above).
fn auto_list_pass(k: u32, tier: u32) {
    let it = auto_item(k, tier);
    let p = gbuf_pos[it.x].xyz;
    let n = gbuf_nrm[it.x].xyz;
    var rng = pcg(it.x ^ pcg(frame.size.w * 9781u + frame.params.z));
    var m = it.y;
    if (tier == 1u) {
        m = it.y | it.z;
    }
    let m0 = m;
    var acc = 0.0;
    while (m != 0u) {
        let bi = firstTrailingBit(m);
        let li = frame.lrange.x + bi;
        m = m & (m - 1u);
        var v = 0.0;
        if (tier == 1u) {
            v = auto_gauss_rule(li, p, n, ((it.z >> bi) & 1u) != 0u);
        } else if (tier == 3u) {
            v = auto_clipped_point(li, p, n);
        } else {
            auto_levels = select(1u, 2u, ((it.z >> bi) & 1u) != 0u);
            v = adaptive_illuminance(li, p, n, &rng);
        }
        if (sane(v)) {
            acc = acc + v * lums[li].pos.w;
        }
    }
    if (m0 != 0u) {
        accum[it.x] = accum[it.x] + acc;
    }
}

@compute @workgroup_size(64)
fn auto_gauss(@builtin(global_invocation_id) gid: vec3u) {
    auto_list_pass(gid.x, 1u);
}

@compute @workgroup_size(64)
fn auto_clipped(@builtin(global_invocation_id) gid: vec3u) {
    auto_list_pass(gid.x, 3u);
}

@compute @workgroup_size(64)
fn auto_near(@builtin(global_invocation_id) gid: vec3u) {
    auto_list_pass(gid.x, 2u);
}
