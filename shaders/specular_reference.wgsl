// `specular-reference` on the GPU: the twin of src/shading/specular_reference.rs, accumulated over
// frames. Composed after common.wgsl, reference.wgsl (its E), the gloss bindings and ltc.wgsl
// (src/gpu/shaders.rs). Per pixel, luminaire and frame: SPEC_REF_SAMPLES light samples (uniform in the
// area of the horizon-clipped polygon, a fan triangle chosen ∝ its area: p_L = r²/(A_clip·|cos θ_out|))
// and as many GGX visible-normal samples (Heitz 2018; p_B = G₁(v)·D(h)/(4 n·v)), combined by the
// balance heuristic (Veach & Guibas 1995): each adds L·f·cos θ_in / (N·(p_L + p_B)) with the
// photometric luminance L = I/(A·|cos θ_out|) and the full GGX BRDF with Schlick's Fresnel. The mean
// over frames converges to the CPU reference (the CPU uses spherical-triangle light sampling; both are
// unbiased).
const SPEC_REF_SAMPLES: u32 = 4u;

fn ggx_d(alpha: f32, c: f32) -> f32 {
    if (c <= 0.0) {
        return 0.0;
    }
    let a2 = alpha * alpha;
    let t = c * c * (a2 - 1.0) + 1.0;
    return a2 / (PI * t * t);
}

fn ggx_lambda(alpha: f32, c: f32) -> f32 {
    let c2 = c * c;
    let t2 = max(1.0 - c2, 0.0) / c2;
    return 0.5 * (-1.0 + sqrt(1.0 + alpha * alpha * t2));
}

// (f·cos θ_l with F = 1, p_B(l), v·h) in the local frame (ggx::eval).
fn ggx_eval(alpha: f32, v: vec3f, l: vec3f) -> vec3f {
    let hs = v + l;
    let hl = length(hs);
    if (!(hl > 0.0) || !(v.z > 0.0)) {
        return vec3f(0.0);
    }
    let h = hs / hl;
    let d = ggx_d(alpha, h.z);
    let lv = ggx_lambda(alpha, v.z);
    let pdf = d / ((1.0 + lv) * 4.0 * v.z);
    var f = 0.0;
    if (l.z > 0.0) {
        f = d / ((1.0 + lv + ggx_lambda(alpha, l.z)) * 4.0 * v.z);
    }
    return vec3f(f, pdf, max(dot(v, h), 0.0));
}

// A visible normal (ggx::sample_vndf).
fn ggx_vndf(alpha: f32, v: vec3f, u: vec2f) -> vec3f {
    let vh = normalize(vec3f(alpha * v.x, alpha * v.y, v.z));
    let lensq = vh.x * vh.x + vh.y * vh.y;
    var t1 = vec3f(1.0, 0.0, 0.0);
    if (lensq > 0.0) {
        t1 = vec3f(-vh.y, vh.x, 0.0) / sqrt(lensq);
    }
    let t2 = cross(vh, t1);
    let r = sqrt(u.x);
    let phi = 2.0 * PI * u.y;
    let p1 = r * cos(phi);
    var p2 = r * sin(phi);
    let s = 0.5 * (1.0 + vh.z);
    p2 = (1.0 - s) * sqrt(max(1.0 - p1 * p1, 0.0)) + s * p2;
    let nh = t1 * p1 + t2 * p2 + vh * sqrt(max(1.0 - p1 * p1 - p2 * p2, 0.0));
    return normalize(vec3f(alpha * nh.x, alpha * nh.y, max(nh.z, 0.0)));
}

fn spec_ref_term(li: u32, qy: Query, w: vec3f, r: f32, atot: f32, alpha: f32, vl: vec3f, t1: vec3f, t2: vec3f, f0: f32) -> f32 {
    let l = vec3f(dot(w, t1), dot(w, t2), dot(w, qy.n));
    let ev = ggx_eval(alpha, vl, l);
    if (!(ev.x > 0.0)) {
        return 0.0;
    }
    let nadir = lums[li].nadir.xyz;
    let cos_out = max(abs(dot(w, nadir)), 1e-12);
    let lum = intensity_towards(li, -w) / (lums[li].nadir.w * cos_out);
    let pl = r * r / (atot * cos_out);
    let den = f32(SPEC_REF_SAMPLES) * (pl + ev.y);
    if (!(den > 0.0)) {
        return 0.0;
    }
    return lum * ev.x * ltc_fresnel_schlick(f0, ev.z) / den;
}

fn spec_reference(li: u32, p: vec3f, n: vec3f, eye: vec3f, rough: f32, f0: f32, rng: ptr<function, u32>) -> f32 {
    if (!(f0 > 0.0)) {
        return 0.0;
    }
    let qy = make_query(li, p, n);
    if (!qy.valid || qy.nclip == 0u) {
        return 0.0;
    }
    let vw = eye - p;
    let vlen = length(vw);
    if (!(vlen > 0.0)) {
        return 0.0;
    }
    let vn = vw / vlen;
    let cos_v = dot(qy.n, vn);
    if (!(cos_v > 0.0)) {
        return 0.0;
    }
    let alpha = max(clamp(rough, 0.0, 1.0) * clamp(rough, 0.0, 1.0), 1e-3);
    let fr = ltc_view_frame(qy.n, vn);
    let t1 = fr[0];
    let t2 = fr[1];
    let vl = vec3f(dot(vn, t1), dot(vn, t2), cos_v);
    let m = qy.nclip;
    var atot = 0.0;
    for (var t = 1u; t + 1u < m; t = t + 1u) {
        atot = atot + 0.5 * length(cross(clip[t] - clip[0], clip[t + 1u] - clip[0]));
    }
    if (!(atot > 0.0)) {
        return 0.0;
    }
    let nadir = lums[li].nadir.xyz;
    let pos = lums[li].pos.xyz;
    var sum = 0.0;
    for (var k = 0u; k < SPEC_REF_SAMPLES; k = k + 1u) {
        // Light sample: a fan triangle ∝ area, then uniform in it.
        let pick = rand01(rng) * atot;
        var acc = 0.0;
        var ti = 1u;
        for (var t = 1u; t + 1u < m; t = t + 1u) {
            ti = t;
            let at = 0.5 * length(cross(clip[t] - clip[0], clip[t + 1u] - clip[0]));
            if (acc + at >= pick) {
                break;
            }
            acc = acc + at;
        }
        let su = sqrt(rand01(rng));
        let u1 = rand01(rng);
        let x = clip[0] * (1.0 - su) + clip[ti] * (su * (1.0 - u1)) + clip[ti + 1u] * (su * u1);
        let d = x - qy.p;
        let r = length(d);
        if (r > 0.0) {
            sum = sum + spec_ref_term(li, qy, d / r, r, atot, alpha, vl, t1, t2, f0);
        }
        // BRDF sample.
        let h = ggx_vndf(alpha, vl, vec2f(rand01(rng), rand01(rng)));
        let l = h * (2.0 * dot(vl, h)) - vl;
        if (l.z > 0.0) {
            let w = normalize(t1 * l.x + t2 * l.y + qy.n * l.z);
            let den = dot(w, nadir);
            if (den != 0.0) {
                let tt = dot(pos - qy.p, nadir) / den;
                if (sane(tt)) {
                    let xh = qy.p + w * tt;
                    var inside = true;
                    for (var i = 0u; i < m; i = i + 1u) {
                        let a = clip[i];
                        let b = clip[select(i + 1u, 0u, i + 1u == m)];
                        if (dot(cross(b - a, xh - a), nadir) < 0.0) {
                            inside = false;
                        }
                    }
                    if (inside) {
                        sum = sum + spec_ref_term(li, qy, w, tt, atot, alpha, vl, t1, t2, f0);
                    }
                }
            }
        }
    }
    return sum;
}

// Entry points of the progressive `specular-reference` pipeline: the specular MC estimate into
// `spec_accum`, E into `accum` (both Σ over frames; the display divides by the count).
// E is the reference's (reference.wgsl) on the first frame only (`spec_ref_main`): its error there,
// about 1e-3, is far below the specular estimate's noise, and it costs most of a frame (a panel rule
// over the polygon against 2·SPEC_REF_SAMPLES samples). Later frames (`spec_ref_more`) re-add the
// mean so far, accum/f (f frames before this one, all luminaires), in the dispatch of the first
// luminaire (src/gpu/mod.rs dispatches one luminaire at a time), so that the mean stays the first
// frame's E while the specular term converges.
@compute @workgroup_size(8, 8)
fn spec_ref_main(@builtin(global_invocation_id) gid: vec3u) {
    spec_ref_pixel(gid, true);
}

@compute @workgroup_size(8, 8)
fn spec_ref_more(@builtin(global_invocation_id) gid: vec3u) {
    spec_ref_pixel(gid, false);
}

// One pixel's frame: E by the reference where `with_e`, else re-added from the mean (above).
fn spec_ref_pixel(gid: vec3u, with_e: bool) {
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
    let eye = frame.cam_pos.xyz;
    // one luminaire per dispatch (frame.lrange, src/gpu/mod.rs): its index enters the seed
    var rng = pcg(idx ^ pcg(frame.size.w * 9781u + frame.params.z + frame.lrange.x * 7919u));
    var e = 0.0;
    var s = 0.0;
    let lr = lum_range();
    if (!with_e) {
        // (a select, not an `if` on values of the frame alone: common.wgsl, lum_count)
        e = select(0.0, accum[idx] / f32(max(frame.size.w, 1u)), lr.x == 0u);
    }
    for (var li = lr.x; li < lr.y; li = li + 1u) {
        let dim = lums[li].pos.w;
        if (with_e) {
            let v = method_illuminance(li, p, n, &rng);
            if (sane(v)) {
                e = e + v * dim;
            }
        }
        let sp = spec_reference(li, p, n, eye, rough, f0, &rng);
        if (sane(sp)) {
            s = s + sp * dim;
        }
    }
    accum[idx] = accum[idx] + e;
    spec_accum[idx] = spec_accum[idx] + s;
}
