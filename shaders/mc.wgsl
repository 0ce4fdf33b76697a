// `mc` (twin of src/shading/mc.rs): Monte Carlo estimate of E = ∫ L(ω) cos θ_in dω with N samples
// (frame.params.y), L = I(−ω)/(A·|cos θ_out|).
// - unclipped rectangle: Ureña, Fajardo, King 2013 spherical-rectangle sampling;
// - else the fan of the clipped polygon around q, a triangle with probability Ω_T/Ω, then Arvo 1995
//   spherical-triangle sampling;
// - Ω < 3e-4 sr (or a failed spherical sample): uniform area sampling of the clipped polygon.
// The random stream is the CPU's: SplitMix64 (Steele, Lea, Flood 2014) seeded by mc::seed_for from the
// IEEE-754 double bits of p and n (the G-buffer's f32 values widened exactly), with 64-bit integers
// emulated as vec2u (x = low word, y = high word). Frame f uses salt f, so frame 0 is the CPU's `mc`
// estimate and the accumulation over frames is the mean of independent CPU estimates.

const AREA_SAMPLING_BELOW_SR: f32 = 3e-4;

fn add64(a: vec2u, b: vec2u) -> vec2u {
    let lo = a.x + b.x;
    let carry = select(0u, 1u, lo < a.x);
    return vec2u(lo, a.y + b.y + carry);
}

// Low 64 bits of a·b.
fn mul64(a: vec2u, b: vec2u) -> vec2u {
    let x0 = a.x & 0xffffu;
    let x1 = a.x >> 16u;
    let y0 = b.x & 0xffffu;
    let y1 = b.x >> 16u;
    let p00 = x0 * y0;
    let p01 = x0 * y1;
    let p10 = x1 * y0;
    let p11 = x1 * y1;
    let mid = p01 + p10;
    let carry_mid = select(0u, 1u, mid < p01);
    let lo = p00 + (mid << 16u);
    let carry_lo = select(0u, 1u, lo < p00);
    let hi = p11 + (mid >> 16u) + (carry_mid << 16u) + carry_lo + a.x * b.y + a.y * b.x;
    return vec2u(lo, hi);
}

// a >> k for 0 < k < 32.
fn shr64(a: vec2u, k: u32) -> vec2u {
    return vec2u((a.x >> k) | (a.y << (32u - k)), a.y >> k);
}

fn rotl64_23(a: vec2u) -> vec2u {
    return vec2u((a.x << 23u) | (a.y >> 9u), (a.y << 23u) | (a.x >> 9u));
}

var<private> sm_state: vec2u;

fn sm_next_u64() -> vec2u {
    sm_state = add64(sm_state, vec2u(0x7F4A7C15u, 0x9E3779B9u));
    var z = sm_state;
    z = mul64(z ^ shr64(z, 30u), vec2u(0x1CE4E5B9u, 0xBF58476Du));
    z = mul64(z ^ shr64(z, 27u), vec2u(0x133111EBu, 0x94D049BBu));
    return z ^ shr64(z, 31u);
}

// Uniform in [0, 1): the CPU's 53-bit value truncated to f32's 24 bits.
fn sm_next_f() -> f32 {
    let z = sm_next_u64();
    return f32(z.y >> 8u) * (1.0 / 16777216.0);
}

// The IEEE-754 binary64 bits of an f32 value (exact widening; subnormals read as zero).
fn f64_bits(x: f32) -> vec2u {
    let b = bitcast<u32>(x);
    let s = b & 0x80000000u;
    let e = (b >> 23u) & 0xffu;
    let m = b & 0x7fffffu;
    if (e == 0u) {
        return vec2u(0u, s);
    }
    if (e == 255u) {
        return vec2u(m << 29u, s | 0x7ff00000u | (m >> 3u));
    }
    return vec2u(m << 29u, s | ((e + 896u) << 20u) | (m >> 3u));
}

// mc::seed_for(p, n, salt).
fn seed_for(p: vec3f, n: vec3f, salt: u32) -> vec2u {
    sm_state = vec2u(salt, 0u) ^ vec2u(0xD1CE4E5Bu, 0x5DEECE66u);
    var h = vec2u(0u, 0u);
    var vals = array<f32, 6>(p.x, p.y, p.z, n.x, n.y, n.z);
    for (var i = 0u; i < 6u; i = i + 1u) {
        h = rotl64_23(h ^ f64_bits(vals[i]));
        sm_state = sm_state ^ h;
        h = h ^ sm_next_u64();
    }
    return h;
}

fn normalize_or(v: vec3f, fb: vec3f) -> vec3f {
    let l = length(v);
    if (sane(l)) {
        return v / l;
    }
    return fb;
}

// L(ω)·cos θ_in for a direction d from p towards the polygon (pdf 1/Ω).
fn radiance_term(li: u32, qy: Query, d: vec3f) -> f32 {
    let k = dot(qy.n, d);
    let c = abs(dot(d, lums[li].nadir.xyz));
    if (!(k > 0.0) || !(c > 0.0)) {
        return 0.0;
    }
    return intensity_towards(li, -d) / lums[li].nadir.w / c * k;
}

// Arvo 1995, "Stratified sampling of spherical triangles" (geometry::sample_spherical_triangle).
// Returns (direction, area) in xyz, w; w ≤ 0 when it fails.
fn sample_sph_tri(a: vec3f, b: vec3f, c: vec3f, u0: f32, u1: f32) -> vec4f {
    let cab = cross(a, b);
    let cbc = cross(b, c);
    let cca = cross(c, a);
    if (dot(cab, cab) == 0.0 || dot(cbc, cbc) == 0.0 || dot(cca, cca) == 0.0) {
        return vec4f(0.0, 0.0, 0.0, -1.0);
    }
    let n_ab = normalize(cab);
    let n_bc = normalize(cbc);
    let n_ca = normalize(cca);
    let alpha = angle_between(n_ab, -n_ca);
    let beta = angle_between(n_bc, -n_ab);
    let gamma = angle_between(n_ca, -n_bc);
    let area = alpha + beta + gamma - PI;
    if (!(area > 0.0)) {
        return vec4f(0.0, 0.0, 0.0, -1.0);
    }
    let a_hat = u0 * area;
    let s = sin(a_hat - alpha);
    let t = cos(a_hat - alpha);
    let cos_alpha = cos(alpha);
    let sin_alpha = sin(alpha);
    let cos_c = dot(a, b);
    let uu = t - cos_alpha;
    let vv = s + sin_alpha * cos_c;
    let den = (vv * s + uu * t) * sin_alpha;
    var q = 1.0;
    if (den != 0.0) {
        q = clamp(((vv * t - uu * s) * cos_alpha - vv) / den, -1.0, 1.0);
    }
    let c_perp = normalize_or(c - a * dot(c, a), c);
    let c_hat = a * q + c_perp * sqrt(max(1.0 - q * q, 0.0));
    let z = clamp(1.0 - u1 * (1.0 - dot(c_hat, b)), -1.0, 1.0);
    let ch_perp = normalize_or(c_hat - b * dot(c_hat, b), c_hat);
    let dir = normalize_or(b * z + ch_perp * sqrt(max(1.0 - z * z, 0.0)), normalize_or(a + b + c, vec3f(0.0, 0.0, 1.0)));
    return vec4f(dir, area);
}

// Ureña, Fajardo, King 2013 (geometry::SphericalRect): the rectangle s0 + [0,1]ex + [0,1]ey seen from o.
struct SphRect {
    o: vec3f,
    x: vec3f,
    y: vec3f,
    z: vec3f,
    z0: f32,
    x0: f32,
    x1: f32,
    y0: f32,
    y1: f32,
    b0: f32,
    b1: f32,
    k: f32,
    s: f32, // solid angle; ≤ 0 when degenerate
};

fn sph_rect(o: vec3f, s0: vec3f, ex: vec3f, ey: vec3f) -> SphRect {
    var r: SphRect;
    r.s = -1.0;
    let exl = length(ex);
    let eyl = length(ey);
    if (!(exl > 0.0 && eyl > 0.0)) {
        return r;
    }
    let x = ex / exl;
    let y = ey / eyl;
    var z = cross(x, y);
    let d = s0 - o;
    var z0 = dot(d, z);
    if (z0 > 0.0) {
        z = -z;
        z0 = -z0;
    }
    if (!(z0 < 0.0)) {
        return r;
    }
    let x0 = dot(d, x);
    let y0 = dot(d, y);
    let x1 = x0 + exl;
    let y1 = y0 + eyl;
    let n0 = normalize(vec3f(0.0, z0, -y0));
    let n1 = normalize(vec3f(-z0, 0.0, x1));
    let n2 = normalize(vec3f(0.0, -z0, y1));
    let n3 = normalize(vec3f(z0, 0.0, -x0));
    // gᵢ = acos(−nᵢ·nᵢ₊₁) as atan2(|nᵢ × nᵢ₊₁|, −nᵢ·nᵢ₊₁): the same value, but acos near ±1 (a
    // rectangle seen at grazing) loses most of f32's digits.
    let g0 = atan2(length(cross(n0, n1)), -dot(n0, n1));
    let g1 = atan2(length(cross(n1, n2)), -dot(n1, n2));
    let g2 = atan2(length(cross(n2, n3)), -dot(n2, n3));
    let g3 = atan2(length(cross(n3, n0)), -dot(n3, n0));
    let k = 2.0 * PI - g2 - g3;
    let s = g0 + g1 - k;
    if (!(s > 0.0)) {
        return r;
    }
    r.o = o;
    r.x = x;
    r.y = y;
    r.z = z;
    r.z0 = z0;
    r.x0 = x0;
    r.x1 = x1;
    r.y0 = y0;
    r.y1 = y1;
    r.b0 = n0.z;
    r.b1 = n2.z;
    r.k = k;
    r.s = s;
    return r;
}

fn sph_rect_sample(r: SphRect, u0: f32, u1: f32) -> vec3f {
    let au = u0 * r.s + r.k;
    let fu = (cos(au) * r.b0 - r.b1) / sin(au);
    var cu = 1.0 / sqrt(fu * fu + r.b0 * r.b0);
    if (fu < 0.0) {
        cu = -cu;
    }
    cu = clamp(cu, -1.0, 1.0);
    var xu = -(cu * r.z0) / sqrt(max(1.0 - cu * cu, 1e-30));
    xu = clamp(xu, r.x0, r.x1);
    let d = sqrt(xu * xu + r.z0 * r.z0);
    let h0 = r.y0 / sqrt(d * d + r.y0 * r.y0);
    let h1 = r.y1 / sqrt(d * d + r.y1 * r.y1);
    let hv = h0 + u1 * (h1 - h0);
    let hv2 = hv * hv;
    var yv = r.y1;
    if (hv2 < 1.0 - 1e-12) {
        yv = (hv * d) / sqrt(1.0 - hv2);
    }
    yv = clamp(yv, r.y0, r.y1);
    let pt = r.o + r.x * xu + r.y * yv + r.z * r.z0;
    return normalize(pt - r.o);
}

fn mc_estimate(li: u32, qy: Query, samples: u32) -> f32 {
    let n_s = f32(samples);
    let m = lums[li].info.w;
    let nclip = qy.nclip;
    // Rectangle (flagged on the CPU in f64) and nothing clipped away: every vertex above the horizon.
    if (lums[li].extra.w > 0.5 && nclip == 4u) {
        var all_above = true;
        for (var i = 0u; i < m; i = i + 1u) {
            if (dot(qy.n, lums[li].verts[i].xyz - qy.p) < 0.0) {
                all_above = false;
            }
        }
        if (all_above) {
            let v0 = lums[li].verts[0].xyz;
            let r = sph_rect(qy.p, v0, lums[li].verts[1].xyz - v0, lums[li].verts[3].xyz - v0);
            if (r.s >= AREA_SAMPLING_BELOW_SR) {
                var s = 0.0;
                for (var i = 0u; i < samples; i = i + 1u) {
                    let u0 = sm_next_f();
                    let u1 = sm_next_f();
                    s = s + radiance_term(li, qy, sph_rect_sample(r, u0, u1));
                }
                return s * r.s / n_s;
            }
        }
    }
    // The fan around q: solid angles and areas of its triangles.
    let nadir = lums[li].nadir.xyz;
    let tol = fan_tol(li);
    var tri_i = array<u32, 33>();
    var omegas = array<f32, 33>();
    var areas = array<f32, 33>();
    var nt = 0u;
    var total = 0.0;
    var a_clip = 0.0;
    for (var t = 0u; t < nclip; t = t + 1u) {
        if (!(fan_area2(qy.q, nclip, t, nadir) > tol)) {
            continue;
        }
        let a = clip[t];
        let b = clip[select(t + 1u, 0u, t + 1u == nclip)];
        tri_i[nt] = t;
        omegas[nt] = solid_angle(qy.q - qy.p, a - qy.p, b - qy.p);
        areas[nt] = 0.5 * length(cross(a - qy.q, b - qy.q));
        total = total + omegas[nt];
        a_clip = a_clip + areas[nt];
        nt = nt + 1u;
    }
    if (nt == 0u) {
        return 0.0;
    }
    // The fallback below restarts the stream where the CPU's does: after the spherical attempt's draws.
    if (total >= AREA_SAMPLING_BELOW_SR) {
        var s = 0.0;
        var ok = true;
        for (var i = 0u; i < samples; i = i + 1u) {
            var x = sm_next_f() * total;
            var k = nt - 1u;
            for (var j = 0u; j < nt; j = j + 1u) {
                if (x < omegas[j]) {
                    k = j;
                    break;
                }
                x = x - omegas[j];
            }
            let t = tri_i[k];
            let a = normalize_or(qy.q - qy.p, vec3f(0.0));
            let b = normalize_or(clip[t] - qy.p, vec3f(0.0));
            let c = normalize_or(clip[select(t + 1u, 0u, t + 1u == nclip)] - qy.p, vec3f(0.0));
            let u0 = sm_next_f();
            let u1 = sm_next_f();
            let smp = sample_sph_tri(a, b, c, u0, u1);
            if (smp.w <= 0.0) {
                ok = false;
                break;
            }
            s = s + radiance_term(li, qy, smp.xyz);
        }
        if (ok) {
            return s * total / n_s;
        }
    }
    if (!(a_clip > 0.0)) {
        return 0.0;
    }
    var s = 0.0;
    for (var i = 0u; i < samples; i = i + 1u) {
        var x = sm_next_f() * a_clip;
        var k = nt - 1u;
        for (var j = 0u; j < nt; j = j + 1u) {
            if (x < areas[j]) {
                k = j;
                break;
            }
            x = x - areas[j];
        }
        var u = sm_next_f();
        var v = sm_next_f();
        if (u + v > 1.0) {
            u = 1.0 - u;
            v = 1.0 - v;
        }
        let t = tri_i[k];
        let p0 = qy.q;
        let p1 = clip[t];
        let p2 = clip[select(t + 1u, 0u, t + 1u == nclip)];
        s = s + point_light(li, qy, p0 + (p1 - p0) * u + (p2 - p0) * v, 1.0);
    }
    return s * a_clip / lums[li].nadir.w / n_s;
}

fn method_illuminance(li: u32, p: vec3f, n: vec3f, rng: ptr<function, u32>) -> f32 {
    let qy = make_query(li, p, n);
    if (!qy.valid || qy.nclip == 0u) {
        return 0.0;
    }
    let seed = seed_for(qy.p, qy.n, frame.size.w);
    sm_state = seed;
    return mc_estimate(li, qy, max(frame.params.y, 1u));
}
