// `cubature+ltc`: twin of src/shading/cubature_ltc.rs (the default variant, `DEFAULT`). Composed
// after common.wgsl, a `ltc_table` binding and ltc.wgsl. The luminance towards the eye of a glossy
// point:
//   L = ρ·E/π + ⟨L·F⟩ · norm · ∫_P D dω,
// E from cubature-adaptive (L̄ = E / P, P the clipped polygon's projected solid angle), ∫_P D the LTC integral
// of the horizon-clipped polygon in the view frame, ⟨L·F⟩ the mean of the luminance × Schlick's
// Fresnel over the 3×3 lobe directions M·ω_o that meet the polygon (sampled where ∫_P D ≥ 0.03); where none does,
// (u·L̄ + (1 − u)·L(x_rp))·F(v·h_rp) at the representative point (the lobe's main direction M·ẑ
// meeting the light plane, clamped into the clipped polygon), u = min(1, 2·∫_P D / (D(ω_rp)·Ω_P)).
const LTC_COS_OUT_MIN: f32 = 1e-12;
const LTC_LOBE_GRID: u32 = 3u;     // cubature_ltc::LOBE_GRID
const LTC_BLEND_GAIN: f32 = 2.0;   // cubature_ltc::BLEND_GAIN
const LTC_LOBE_FF_MIN: f32 = 0.03; // cubature_ltc::LOBE_FF_MIN

struct GlossOut {
    e: f32,     // irradiance (lx), cubature-adaptive's
    spec: f32,  // specular luminance (cd/m²)
};

fn cubature_ltc(li: u32, p: vec3f, n: vec3f, lv: LtcView, f0: f32) -> GlossOut {
    var out: GlossOut;
    out.e = 0.0;
    out.spec = 0.0;
    // E: cubature-adaptive (its default budget; cubature_adaptive.wgsl composed with its
    // `method_illuminance` renamed) of the same query, whose clipped polygon stays in `clip`.
    let qy = make_query(li, p, n);
    if (!qy.valid || qy.nclip == 0u) {
        return out;
    }
    let e = ca_query_illuminance(li, qy);
    out.e = e;
    // A matte point (F₀ = 0) has no specular term, nor one seen from behind.
    if (!(f0 > 0.0) || !lv.ok) {
        return out;
    }
    out.spec = cubature_ltc_spec(li, qy, lv, f0, e);
    return out;
}

// d in the view frame (t1, t2, n).
fn ltc_local(d: vec3f, t1: vec3f, t2: vec3f, n: vec3f) -> vec3f {
    return vec3f(dot(d, t1), dot(d, t2), dot(d, n));
}

// The specular term of a valid query with clipped polygon (in `clip`) for F₀ > 0, seen as the pixel's
// LtcView lv (ok, from the query's unit normal); `e` its E, or < 0:
// the E of the composition's `ltc_lazy_e` (cubature+ltc: cubature-adaptive's, the same value; auto+ltc:
// auto's) is then computed only where the estimate needs L̄, in the fallback
// (cubature_ltc::specular_lazy).
fn cubature_ltc_spec(li: u32, qy: Query, lv: LtcView, f0: f32, e_in: f32) -> f32 {
    var e = e_in;
    let nadir = lums[li].nadir.xyz;
    let a_inv = 1.0 / lums[li].nadir.w;
    let m = qy.nclip;
    let vn = lv.vn;
    let t1 = lv.t1;
    let t2 = lv.t2;
    let cell = lv.cell;
    // ∫_P D dω of the clipped polygon in the view frame, its vertices streamed (ltc.wgsl)
    var acc = ltc_sum_new();
    if (m >= 3u) {
        let v0 = ltc_transform(cell.minv, ltc_local(clip[0] - qy.p, t1, t2, qy.n));
        var a = v0;
        for (var i = 0u; i < m; i = i + 1u) {
            var b = v0;
            if (i + 1u < m) {
                b = ltc_transform(cell.minv, ltc_local(clip[i + 1u] - qy.p, t1, t2, qy.n));
            }
            ltc_clip_edge(&acc, a, b);
            a = b;
        }
    }
    let ff = ltc_integral(acc);
    if (!(ff > 0.0)) {
        return 0.0;
    }
    let mm = lv.m;
    let pos = lums[li].pos.xyz;
    // Lobe samples: the LTC_LOBE_GRID² directions M·ω_o of the stratified grid on Malley's disk that
    // meet the clipped polygon; the mean of L·F over them.
    var ls = 0.0;
    var hits = 0u;
    var grid = LTC_LOBE_GRID;
    if (!(ff >= LTC_LOBE_FF_MIN)) {
        grid = 0u;
    }
    for (var i = 0u; i < grid; i = i + 1u) {
        for (var j = 0u; j < grid; j = j + 1u) {
            let u0 = (f32(i) + 0.5) / f32(LTC_LOBE_GRID);
            let u1 = (f32(j) + 0.5) / f32(LTC_LOBE_GRID);
            let rr = sqrt(u0);
            let ph = 6.283185307179586 * u1;
            let wl = mm * vec3f(rr * cos(ph), rr * sin(ph), sqrt(max(1.0 - u0, 0.0)));
            var w = t1 * wl.x + t2 * wl.y + qy.n * wl.z;
            let wlen = length(w);
            if (!(wlen > 0.0)) {
                continue;
            }
            w = w / wlen;
            if (!(dot(w, qy.n) > 0.0)) {
                continue;
            }
            let den = dot(w, nadir);
            var ts = -1.0;
            if (den != 0.0) {
                ts = dot(pos - qy.p, nadir) / den;
            }
            if (!sane(ts)) {
                continue;
            }
            if (!inside_clip(m, nadir, qy.p + w * ts)) {
                continue;
            }
            let h = normalize(vn + w);
            let lw = intensity_towards(li, -w) * a_inv / max(abs(dot(w, nadir)), LTC_COS_OUT_MIN);
            ls = ls + lw * ltc_fresnel_schlick(f0, max(dot(vn, h), 0.0));
            hits = hits + 1u;
        }
    }
    if (hits > 0u) {
        return max(ls / f32(hits), 0.0) * cell.norm * ff;
    }
    // No sample met the polygon: the representative point x_rp (M·ẑ = the third column of M meeting
    // the light plane, clamped into the clipped polygon), L = u·L̄ + (1 − u)·L(x_rp),
    // u = min(1, BLEND_GAIN·ff / (D(ω_rp)·Ω_P)), F at x_rp.
    let tol = fan_tol(li);
    // Ω_P = Σ Ω_T over the fan (the fallback's blend) and P = the clipped polygon's projected solid
    // angle (Lambert's edge sum): L̄ = E / P.
    var omega_p = 0.0;
    var psum = 0.0;
    for (var t = 0u; t < m; t = t + 1u) {
        let b = clip[select(t + 1u, 0u, t + 1u == m)] - qy.p;
        psum = psum + lambert_edge(clip[t] - qy.p, b, qy.n);
        if (!(fan_area2(qy.q, m, t, nadir) > tol)) {
            continue;
        }
        let omega = solid_angle(qy.q - qy.p, clip[t] - qy.p, b);
        if (omega > 0.0) {
            omega_p = omega_p + omega;
        }
    }
    let pp = 0.5 * abs(psum);
    if (e < 0.0) {
        e = ltc_lazy_e(li, qy);
    }
    var lbar = 0.0;
    if (e > 0.0 && sane(pp)) {
        lbar = e / pp;
    }
    let dl = mm[2];
    var dir = t1 * dl.x + t2 * dl.y + qy.n * dl.z;
    dir = dir / max(length(dir), 1e-30);
    let den = dot(dir, nadir);
    var tt = -1.0;
    if (den != 0.0) {
        tt = dot(pos - qy.p, nadir) / den;
    }
    var hit = qy.p + dir * (1e3 * max(lums[li].extra.z, 1.0));
    if (sane(tt)) {
        hit = qy.p + dir * tt;
    }
    let foot = hit - nadir * dot(hit - pos, nadir);
    let x = closest_point_clip(m, nadir, foot);
    let w = x - qy.p;
    let wl = length(w);
    if (!(wl > 0.0)) {
        return lbar * (f0 * cell.norm + (1.0 - f0) * cell.fresnel) * ff;
    }
    let wu = w / wl;
    let h = normalize(vn + wu);
    let mag = cell.norm * ltc_fresnel_schlick(f0, max(dot(vn, h), 0.0));
    // D(ω_rp) of the LTC: D_o(M⁻¹ω/|M⁻¹ω|)·|det M⁻¹|/|M⁻¹ω|³
    let wo = cell.minv * vec3f(dot(wu, t1), dot(wu, t2), dot(wu, qy.n));
    let lo = length(wo);
    var u = 1.0;
    if (lo > 0.0 && wo.z > 0.0) {
        let d_rp = wo.z / lo / 3.141592653589793 * abs(determinant(cell.minv)) / (lo * lo * lo);
        let uu = LTC_BLEND_GAIN * ff / (d_rp * omega_p);
        if (uu == 0.0 || sane(uu)) {
            u = min(uu, 1.0);
        }
    }
    let lrp = intensity_towards(li, -wu) * a_inv / max(abs(dot(wu, nadir)), LTC_COS_OUT_MIN);
    return (u * lbar + (1.0 - u) * lrp) * max(mag, 0.0) * ff;
}

// Entry point of the `cubature+ltc` pipeline (src/gpu/mod.rs composes COMMON, the bindings below'
// declarations, ltc.wgsl and this file): per pixel, Σ over luminaires (× dimming) of the cubature's
// E into `accum` (lux, as every method) and of the specular luminance into `spec_accum` (cd/m²), with
// the eye at the camera and the pixel's material from its triangle (gbuf_nrm.w = triangle index;
// tris[i].v1.w = roughness, tris[i].v2.w = specular F₀).
@compute @workgroup_size(8, 8)
fn gloss_main(@builtin(global_invocation_id) gid: vec3u) {
    let pix = surface_pixel(gid);
    if (pix < 0) {
        return;
    }
    let idx = u32(pix);
    let p = gbuf_pos[idx].xyz;
    let gn = gbuf_nrm[idx];
    let n = gn.xyz;
    let mat = gloss_material(gn.w);
    let rough = mat.x;
    let f0 = mat.y;
    // The view, once per pixel, from the unit normal every luminaire's make_query computes alike.
    let nl = length(n);
    var lv: LtcView;
    lv.ok = false;
    if (nl > 0.0) {
        lv = ltc_view(p, n / nl, frame.cam_pos.xyz, rough);
    }
    var e = 0.0;
    var s = 0.0;
    let nlum = lum_count();
    for (var li = 0u; li < nlum; li = li + 1u) {
        let g = cubature_ltc(li, p, n, lv, f0);
        let dim = lums[li].pos.w;
        if (sane(g.e)) {
            e = e + g.e * dim;
        }
        if (sane(g.spec)) {
            s = s + g.spec * dim;
        }
    }
    accum[idx] = accum[idx] + e;
    spec_accum[idx] = spec_accum[idx] + s;
}
