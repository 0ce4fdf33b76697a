// `auto+ltc`: twin of src/shading/auto_ltc.rs (issues 6 and 7). Its E is `auto`'s (auto.wgsl's passes,
// run first into `accum`); these passes add, per pixel, each luminaire's specular term into `spec_accum`:
// the point tier where its estimated error fits the pixel's budget (the luminaire as a point light
// through the LTC, S = norm·F(v·h_ω)·D(ω)·I(−ω)/d², one profile lookup; its relative error
// e_L + 2β'² + (β'/z')², e_L from auto's model, β' the polygon's angular radius stretched by the LTC's
// normalised map, z' its image's height above the LTC's horizon: auto_ltc::point_candidate), else
// `cubature+ltc`'s own (cubature_ltc_spec, with its mean luminance L̄ = E/P from auto's own E for the
// luminaire, computed only in its fallback).
// Composition (src/gpu/shaders.rs, compose_auto_ltc): auto's, with cubature+ltc's bindings moved to
// 10–11 (auto's work list and indirect sizes keep 7 and 8), ltc.wgsl, cubature_ltc.wgsl, then this file.
const AUTO_LTC_BETA_MAX: f32 = 0.5; // auto_ltc::BETA_MAX
const AUTO_LTC_BETA_GAIN: f32 = 2.0; // auto_ltc::BETA_GAIN

// cubature_ltc_spec's lazy E in the full tier: `auto` for this one luminaire at auto_tol()
// (auto::eval_tol: the point, or the tier its model gives; the near field with one level where the
// point sends nothing), of the query qy (guarded point, unit normal, clipped polygon in `clip`).
fn ltc_lazy_e(li: u32, qy: Query) -> f32 {
    let e = point_light_at(li, qy.p, qy.n, lums[li].pos.xyz, 1.0);
    var t = 3u;
    if (sane(e)) {
        t = auto_tier(li, qy.p, auto_tol());
    }
    if (t == 0u) {
        return e;
    }
    if (t == 1u || t == 2u) {
        return auto_gauss_rule(li, qy.p, qy.n, t == 2u);
    }
    auto_levels = select(2u, 1u, t == 3u);
    return ca_query_illuminance(li, qy);
}

// The point tier's candidate (auto_ltc::point_candidate) for luminaire li at the guarded point pg (unit
// normal n, the pixel's view lv, |det M⁻¹| of its cell): (S, its absolute error estimate), or y < 0 where
// the point cannot hold there.
fn auto_ltc_point(li: u32, pg: vec3f, n: vec3f, lv: LtcView, det: f32, f0: f32) -> vec2f {
    let vn = lv.vn;
    let t1 = lv.t1;
    let t2 = lv.t2;
    let cell = lv.cell;
    let none = vec2f(0.0, -1.0);
    let r = lums[li].gauss_u.w;
    let dc = lums[li].centroid.xyz - pg;
    let d = length(dc);
    if (!(d > r) || !(dot(n, dc) >= r)) {
        return none;
    }
    // β' (auto_ltc::stretch): the normalised map's derivative on the tangent plane at ω
    let wc = dc / d;
    let wl = vec3f(dot(wc, t1), dot(wc, t2), dot(wc, n));
    let woc = cell.minv * wl;
    let loc = length(woc);
    if (!(loc > 0.0)) {
        return none;
    }
    let u = woc / loc;
    let pr = auto_ltc_pair(wl);
    let m1 = cell.minv * pr[0];
    let m2 = cell.minv * pr[1];
    let g1 = (m1 - u * dot(m1, u)) / loc;
    let g2 = (m2 - u * dot(m2, u)) / loc;
    let beta = r / (d - r) * sqrt(dot(g1, g1) + dot(g2, g2));
    if (!(beta <= AUTO_LTC_BETA_MAX)) {
        return none;
    }
    // e_L: the smallest error level at which auto's model takes the point for E here
    var e_l = -1.0;
    if (auto_tier(li, pg, 0.01) == 0u) {
        e_l = 0.01;
    } else if (auto_tier(li, pg, 0.03) == 0u) {
        e_l = 0.03;
    } else if (auto_tier(li, pg, 0.1) == 0u) {
        e_l = 0.1;
    } else if (auto_tier(li, pg, 0.3) == 0u) {
        e_l = 0.3;
    }
    if (e_l < 0.0) {
        return none;
    }
    // S from the luminous centre, as `point`, and its bound over the cap
    let dv = lums[li].pos.xyz - pg;
    let d2 = dot(dv, dv);
    if (!(d2 > 0.0)) {
        return vec2f(0.0, 0.0);
    }
    let w = dv / sqrt(d2);
    if (!(dot(n, w) > 0.0)) {
        return vec2f(0.0, 0.0);
    }
    let wo = cell.minv * vec3f(dot(w, t1), dot(w, t2), dot(w, n));
    let lo = length(wo);
    if (!(lo > 0.0)) {
        return vec2f(0.0, 0.0);
    }
    let h = normalize(vn + w);
    let f = ltc_fresnel_schlick(f0, max(dot(vn, h), 0.0));
    let k = cell.norm * f * intensity_towards(li, -w) / d2 / 3.141592653589793;
    let sv = k * max(wo.z / lo, 0.0) * det / (lo * lo * lo);
    let lb = lo * max(1.0 - beta, 0.05);
    let up = k * max(wo.z / lo + sin(beta), 0.0) * det / (lb * lb * lb);
    if (u.z > sin(beta)) {
        let bz = beta / u.z;
        return vec2f(sv, sv * (e_l + AUTO_LTC_BETA_GAIN * beta * beta + bz * bz));
    }
    return vec2f(sv, up);
}

// Two unit vectors orthogonal to the unit a and to each other (glam's any_orthonormal_pair, Duff et al. 2017).
fn auto_ltc_pair(a: vec3f) -> mat2x3f {
    let s = select(-1.0, 1.0, a.z >= 0.0);
    let aa = -1.0 / (s + a.z);
    let b = a.x * a.y * aa;
    return mat2x3f(vec3f(1.0 + s * a.x * a.x * aa, s * b, -s * a.x), vec3f(b, s + a.y * a.y * aa, -a.y));
}

// The pixel's glossy setup: position, unit normal, the view, its frame and LTC cell; ok = false where
// there is no specular term (no G-buffer surface, matte, the eye behind it).
struct AutoLtcPix {
    ok: bool,
    p: vec3f,
    n: vec3f,
    v: LtcView,
    det: f32,
    f0: f32,
    albedo: f32,
};

fn auto_ltc_pixel(idx: u32) -> AutoLtcPix {
    var o: AutoLtcPix;
    o.ok = false;
    let gp = gbuf_pos[idx];
    let gn = gbuf_nrm[idx];
    let nl = length(gn.xyz);
    if (gp.w < 0.0 || !(nl > 0.0)) {
        return o;
    }
    o.p = gp.xyz;
    o.n = gn.xyz / nl;
    o.albedo = clamp(gp.w, 0.0, 1.0);
    let mat = gloss_material(gn.w);
    o.f0 = mat.y;
    if (!(o.f0 > 0.0)) {
        return o;
    }
    o.v = ltc_view(o.p, o.n, frame.cam_pos.xyz, mat.x);
    if (!o.v.ok) {
        return o;
    }
    o.det = abs(determinant(o.v.cell.minv));
    o.ok = true;
    return o;
}

fn auto_ltc_candidate(li: u32, x: AutoLtcPix) -> vec2f {
    return auto_ltc_point(li, guard_point(li, x.p, x.n).xyz, x.n, x.v, x.det, x.f0);
}

// Execution: after auto's passes have put E into `accum`, per band of rows and group of ≤ 32
// luminaires, auto_ltc_classify (per pixel; auto_ltc::luminance_scene): L̂ = ρE/π + Σ dimming·S over
// every luminaire's point candidate; the group's luminaires whose candidate's dimming × error is within
// tol·L̂/√N (N the luminaires) add their S to `spec_accum`, the others go, as a bit mask, into the
// list (auto's work buffer: its first list), which auto's own auto_dispatch_args turns into an indirect size and
// auto_ltc_full evaluates with cubature+ltc's specular term — a list, not a branch, for the reason
// auto.wgsl gives (a SIMD rasteriser pays for the dear branch in every lane of a group).
// The group's point candidates (S, error) of the first loop for the second (as auto_classify's auto_e: a
// private array indexed only by the loops' counter): each candidate is computed once, not again after
// the allowance is known.
var<private> auto_ltc_c: array<vec2f, 32>;

@compute @workgroup_size(8, 8)
fn auto_ltc_classify(@builtin(global_invocation_id) gid: vec3u) {
    let pix = surface_pixel(gid);
    if (pix < 0) {
        return;
    }
    let idx = u32(pix);
    let x = auto_ltc_pixel(idx);
    if (!x.ok) {
        return;
    }
    let nlum = lum_count();
    let lr = lum_range();
    let l0 = lr.x;
    let l1 = min(lr.y, l0 + AUTO_GROUP);
    var l_hat = x.albedo * max(accum[idx], 0.0) / 3.141592653589793;
    for (var li = 0u; li < nlum; li = li + 1u) {
        let c = auto_ltc_candidate(li, x);
        if (li >= l0 && li < l1) {
            auto_ltc_c[li - l0] = c;
        }
        if (c.y >= 0.0 && c.x < 3.0e38) {
            l_hat = l_hat + lums[li].pos.w * c.x;
        }
    }
    let allowance = auto_tol() * l_hat / sqrt(f32(max(nlum, 1u)));
    var s = 0.0;
    var mask = 0u;
    for (var li = l0; li < l1; li = li + 1u) {
        let dim = lums[li].pos.w;
        let c = auto_ltc_c[li - l0];
        if (c.y >= 0.0 && dim * c.y <= allowance) {
            if (sane(c.x)) {
                s = s + dim * c.x;
            }
        } else {
            mask = mask | (1u << (li - l0));
        }
    }
    if (s > 0.0) {
        spec_accum[idx] = spec_accum[idx] + s;
    }
    if (mask != 0u) {
        let k = atomicAdd(&auto_work.n1, 1u);
        if (k < arrayLength(&auto_work.items) / 3u) {
            auto_work.items[k] = vec4u(idx, mask, 0u, 0u);
        }
    }
}

@compute @workgroup_size(64)
fn auto_ltc_full(@builtin(global_invocation_id) gid: vec3u) {
    let cap = arrayLength(&auto_work.items) / 3u;
    if (gid.x >= min(atomicLoad(&auto_work.n1), cap)) {
        return;
    }
    let it = auto_work.items[gid.x];
    let idx = it.x;
    let x = auto_ltc_pixel(idx);
    if (!x.ok) {
        return;
    }
    var s = 0.0;
    var mask = it.y;
    loop {
        if (mask == 0u) {
            break;
        }
        let bi = firstTrailingBit(mask);
        mask = mask & (mask - 1u);
        let li = frame.lrange.x + bi;
        let qy = make_query(li, x.p, x.n);
        if (qy.valid && qy.nclip > 0u) {
            let v = cubature_ltc_spec(li, qy, x.v, x.f0, -1.0);
            if (sane(v)) {
                s = s + v * lums[li].pos.w;
            }
        }
    }
    spec_accum[idx] = spec_accum[idx] + s;
}
