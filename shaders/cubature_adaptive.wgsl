// `cubature-adaptive` (twin of src/shading/cubature_adaptive.rs; issue 6): the fan of the clipped
// polygon around q, one profile lookup per node; per triangle E_T = L̄_T · P_T with
// L̄_T = Σ Iᵢ / (A·Σ cᵢ), cᵢ = max(|cos θ_out,i|, 1e-6), and P_T the exact projected solid angle by
// Lambert's edge sum ½|Σ Θ_e n·Γ_e| from per-edge terms (the fan's radial edges shared by two
// triangles; Ω·mean(cos θ_in) where every edge spans < 0.02 rad, or where a triangle seen edge-on
// from near its light plane (every |cos θ_out| ≤ 1e-4) has a sum ≤ 1e-5 of its terms' magnitudes,
// where f32 loses the edge sum to cancellation). Greedy refinement: while the largest indicator — (Lmax − Lmin)·P_T when the
// corners differ by > 10 % of Lmax, at least E_T when an edge spans > 0.35 rad — exceeds 3 % of the
// unsplit estimate E₀ and the budget of ca_levels() extra lookups per fan triangle lasts, bisect
// that triangle at the angular midpoint u_m = normalize(uₐ + u_b) of its edge with the largest
// |Lₐ − L_b|·Θ; each half edge keeps half the cut edge's term and angle, the new edge u_m→u_c is
// computed once for both halves, and the lookup at u_m is shared with a neighbour that cuts the same
// edge. Then each final triangle whose corners' |cos θ_out| spread by more than 0.05 (and are, with
// its edge midpoints', all ≥ 0.05: towards the light plane's horizon 1/c is singular) takes the
// least-squares line J = I/A ≈ α + β·c through its corners: where α > 0 (β clamped at 0),
// E_T = α·G_T + β·P_T with G_T = ∫_T cos θ_in/cos θ_out dω ≈ P_T · Σ kₘ/cₘ / Σ kₘ over the edge
// midpoints m (kₘ = max(n·uₘ, 0)) — exact for a Lambertian (α = 0) and nearly so for a constant
// intensity, whose L ∝ 1/cos θ_out the luminance model underrates. The triangles live in ca_tris,
// at most CA_MAX_ACTIVE = 24 (MAX_ACTIVE): a full list makes its smallest-indicator triangle final
// (summed into `done`) before the next split or fan triangle (the CPU's step 3, so both make the same
// triangles); at most CA_MAX_TRIS = 64 triangles are made.
// (A private array of 64 triangles takes lavapipe's shader compiler more than 15 minutes: 42 s at
// 24, 84 s at 32, measured with tests/gpu_adaptive_auto.rs.)
// ca_levels(), the level count, is defined by the composition (src/gpu/shaders.rs): frame.method.x for
// `cubature-adaptive:N` (one pipeline serves every N), auto.wgsl's auto_levels in auto's near field,
// the default in cubature+ltc's.
const CA_COS_OUT_MIN: f32 = 1e-6;
const CA_SPLIT: f32 = 0.1;
const CA_REL_TOL: f32 = 0.03;
const CA_SPAN: f32 = 0.35;
const CA_SMALL_CHORD: f32 = 0.02;
const CA_LINEAR_SPREAD: f32 = 0.05;
const CA_LINEAR_MIN_COS: f32 = 0.05;
const CA_MAX_TRIS: u32 = 64u;
const CA_MAX_ACTIVE: u32 = 24u;
const CA_MID_CACHE: u32 = 16u;

struct CaTri {
    ua: vec3f,
    ub: vec3f,
    uc: vec3f,
    l: vec3f,   // corner luminances
    w: vec3f,   // their weights |cos θ_out|
    t: vec3f,   // signed Lambert terms of the edges a→b, b→c, c→a
    th: vec3f,  // their angles
    est: f32,
    ind: f32,
};

var<private> ca_tris: array<CaTri, 24>;
// A clipped vertex's node: its direction u, (L, c), and the radial edge term q→v (term, angle). The
// fan loop carries the nodes of its triangle's two vertices from one step to the next (as cubature.wgsl
// does its corners) instead of keeping them in private arrays: lavapipe lowers a dynamically indexed
// private array to an if-ladder over all its elements at every access.
struct CaNode {
    u: vec3f,
    l: vec2f,
    rad: vec2f,
};
var<private> ca_mid_u: array<vec3f, 16>;
var<private> ca_mid_l: array<vec2f, 16>;

// (L, c) towards p from the polygon along −u (u unit, from p).
fn ca_look(li: u32, u: vec3f) -> vec2f {
    let c = max(abs(dot(u, lums[li].nadir.xyz)), CA_COS_OUT_MIN);
    return vec2f(intensity_towards(li, -u) / (lums[li].nadir.w * c), c);
}

fn ca_dir(p: vec3f, x: vec3f) -> vec3f {
    let v = x - p;
    let r = length(v);
    if (!(r > 0.0)) {
        return vec3f(0.0, 0.0, 0.0);
    }
    return v / r;
}

// Lambert's term Θ·n·Γ of the edge a→b (unit vectors) and its angle Θ.
fn ca_edge(a: vec3f, b: vec3f, n: vec3f) -> vec2f {
    let cr = cross(a, b);
    let s = length(cr);
    let th = atan2(s, dot(a, b));
    if (s > 0.0) {
        return vec2f(th * dot(n, cr) / s, th);
    }
    return vec2f(0.0, th);
}

// E_T and the split indicator.
fn ca_finish(t0: CaTri, n: vec3f) -> CaTri {
    var t = t0;
    let thmax = max(t.th.x, max(t.th.y, t.th.z));
    let sum = t.t.x + t.t.y + t.t.z;
    var psa = 0.5 * abs(sum);
    // Ω·mean(cos θ_in) also where the triangle is seen edge-on and its edge sum is lost to f32
    let lost = edge_sum_lost(sum, abs(t.t.x) + abs(t.t.y) + abs(t.t.z), max(t.w.x, max(t.w.y, t.w.z)));
    if (thmax < CA_SMALL_CHORD || lost) {
        let k = max(dot(n, t.ua), 0.0) + max(dot(n, t.ub), 0.0) + max(dot(n, t.uc), 0.0);
        psa = solid_angle(t.ua, t.ub, t.uc) * k / 3.0;
    }
    let cs = t.w.x + t.w.y + t.w.z;
    var lbar = 0.0;
    if (cs > 0.0) {
        lbar = dot(t.l, t.w) / cs;
    }
    t.est = lbar * psa;
    let lmax = max(t.l.x, max(t.l.y, t.l.z));
    let lmin = min(t.l.x, min(t.l.y, t.l.z));
    let spread = lmax - lmin;
    t.ind = 0.0;
    if (spread > CA_SPLIT * lmax) {
        t.ind = spread * psa;
    }
    if (thmax > CA_SPAN) {
        t.ind = max(t.ind, t.est);
    }
    return t;
}

// E_T of a final triangle: the intensity-linear model where it applies (header; CPU final_estimate).
fn ca_final(t: CaTri, n: vec3f, nadir: vec3f) -> f32 {
    let cmax = max(t.w.x, max(t.w.y, t.w.z));
    let cmin = min(t.w.x, min(t.w.y, t.w.z));
    if (!(cmax - cmin > CA_LINEAR_SPREAD) || !(cmin >= CA_LINEAR_MIN_COS)) {
        return t.est;
    }
    let j = t.l * t.w;
    let cb = (t.w.x + t.w.y + t.w.z) / 3.0;
    let jb = (j.x + j.y + j.z) / 3.0;
    let dc = t.w - vec3f(cb);
    var beta = dot(dc, j - vec3f(jb)) / dot(dc, dc);
    var alpha = jb - beta * cb;
    if (!(alpha > 0.0)) {
        return t.est;
    }
    if (beta < 0.0) {
        beta = 0.0;
        alpha = jb;
    }
    let psa = 0.5 * abs(t.t.x + t.t.y + t.t.z);
    let m0 = ca_dir(vec3f(0.0), t.ua + t.ub);
    let m1 = ca_dir(vec3f(0.0), t.ub + t.uc);
    let m2 = ca_dir(vec3f(0.0), t.uc + t.ua);
    let k = vec3f(max(dot(n, m0), 0.0), max(dot(n, m1), 0.0), max(dot(n, m2), 0.0));
    let c = abs(vec3f(dot(m0, nadir), dot(m1, nadir), dot(m2, nadir)));
    let sk = k.x + k.y + k.z;
    if (!(sk > 0.0) || !(min(c.x, min(c.y, c.z)) >= CA_LINEAR_MIN_COS)) {
        return t.est;
    }
    return (alpha * dot(k, 1.0 / c) / sk + beta) * psa;
}

// The list full: its triangle with the smallest indicator (the first of equals) is made final — its
// E_T returned — and the last takes its place.
fn ca_evict(nt: ptr<function, u32>, n: vec3f, nadir: vec3f) -> f32 {
    var wi = 0u;
    var wv = 3.4e38;
    for (var i = 0u; i < *nt; i = i + 1u) {
        if (ca_tris[i].ind < wv) {
            wv = ca_tris[i].ind;
            wi = i;
        }
    }
    let e = ca_final(ca_tris[wi], n, nadir);
    *nt = *nt - 1u;
    ca_tris[wi] = ca_tris[*nt];
    return e;
}

// The triangle with its corners rotated by one: (a, b, c) → (b, c, a).
fn ca_rot(t: CaTri) -> CaTri {
    return CaTri(t.ub, t.uc, t.ua, t.l.yzx, t.w.yzx, t.t.yzx, t.th.yzx, t.est, t.ind);
}

fn method_illuminance(li: u32, p: vec3f, n: vec3f, rng: ptr<function, u32>) -> f32 {
    return ca_query_illuminance(li, make_query(li, p, n));
}

// The node of clipped vertex k (q's own (L, c) where the vertex is q), counting its lookup.
fn ca_node(li: u32, qy: Query, uq: vec3f, lq: vec2f, k: u32, lookups: ptr<function, u32>) -> CaNode {
    var o: CaNode;
    let x = clip[k];
    o.u = ca_dir(qy.p, x);
    if (all(x == qy.q)) {
        o.l = lq;
    } else if (any(o.u != vec3f(0.0, 0.0, 0.0))) {
        o.l = ca_look(li, o.u);
        *lookups = *lookups + 1u;
    } else {
        o.l = vec2f(0.0, 0.0);
    }
    o.rad = ca_edge(uq, o.u, qy.n);
    return o;
}

// E of a prepared query (make_query; its clipped polygon in `clip`): cubature+ltc shares the query.
fn ca_query_illuminance(li: u32, qy: Query) -> f32 {
    if (!qy.valid || qy.nclip == 0u) {
        return 0.0;
    }
    let nadir = lums[li].nadir.xyz;
    let m = qy.nclip;
    let tol = fan_tol(li);
    var lookups = 0u;
    let uq = ca_dir(qy.p, qy.q);
    var lq = vec2f(0.0, 0.0);
    if (any(uq != vec3f(0.0, 0.0, 0.0))) {
        lq = ca_look(li, uq);
        lookups = 1u;
    }
    // the nodes of vertex 0 (kept for the last triangle) and of the current triangle's two vertices;
    // each vertex's node is made once, in vertex order (the lookups' count is the CPU's)
    let first = ca_node(li, qy, uq, lq, 0u, &lookups);
    var cur = first;
    var nxt = first;
    if (m > 1u) {
        nxt = ca_node(li, qy, uq, lq, 1u, &lookups);
    }
    // the list ca_tris[0, nt) and the sum `done` of the triangles made final (CPU step 3)
    // (Both loops below stop when the list is full and evict outside: on a SIMD rasteriser that runs
    // every branch under a lane mask, an eviction inside them cost every split, 20 % on lavapipe.)
    var nt = 0u;
    var done = 0.0;
    var e0 = 0.0;
    var fan = 0u;
    var i = 0u;
    loop {
        loop {
            if (i >= m) {
                break;
            }
            if (fan_area2(qy.q, m, i, nadir) > tol) {
                if (nt >= CA_MAX_ACTIVE) {
                    break; // full: evict below, then this triangle again
                }
                let b = ca_edge(cur.u, nxt.u, qy.n);
                let tr = ca_finish(CaTri(uq, cur.u, nxt.u, vec3f(lq.x, cur.l.x, nxt.l.x), vec3f(lq.y, cur.l.y, nxt.l.y),
                    vec3f(cur.rad.x, b.x, -nxt.rad.x), vec3f(cur.rad.y, b.y, nxt.rad.y), 0.0, 0.0), qy.n);
                e0 = e0 + tr.est;
                fan = fan + 1u;
                ca_tris[nt] = tr;
                nt = nt + 1u;
            }
            i = i + 1u;
            if (i < m) {
                cur = nxt;
                if (i + 1u == m) {
                    nxt = first;
                } else {
                    nxt = ca_node(li, qy, uq, lq, i + 1u, &lookups);
                }
            }
        }
        if (i >= m) {
            break;
        }
        done = done + ca_evict(&nt, qy.n, nadir);
    }
    let lim = lookups + ca_levels() * fan;
    let abs_tol = CA_REL_TOL * e0;
    var made = fan;
    var nc = 0u;
    loop {
        var full = false;
        loop {
            if (!(lookups < lim && made < CA_MAX_TRIS)) {
                break;
            }
            if (nt >= CA_MAX_ACTIVE) {
                full = true;
                break;
            }
            // the largest indicator (the first of equals) is split
            var bi = 0u;
            var bv = -1.0;
            for (var i = 0u; i < nt; i = i + 1u) {
                if (ca_tris[i].ind > bv) {
                    bv = ca_tris[i].ind;
                    bi = i;
                }
            }
            if (!(bv > abs_tol)) {
                break;
            }
            var t = ca_tris[bi];
            // the edge with the largest luminance difference × angle becomes a→b
            let w0 = abs(t.l.x - t.l.y) * t.th.x;
            let w1 = abs(t.l.y - t.l.z) * t.th.y;
            let w2 = abs(t.l.z - t.l.x) * t.th.z;
            if (!(w0 >= w1 && w0 >= w2)) {
                t = ca_rot(t);
                if (!(w1 >= w2)) {
                    t = ca_rot(t);
                }
            }
            let s = t.ua + t.ub;
            let sl = length(s);
            var um = vec3f(0.0, 0.0, 0.0);
            if (sl > 0.0) {
                um = s / sl;
            }
            var lm = vec2f(0.0, 0.0);
            var found = false;
            for (var k = 0u; k < nc; k = k + 1u) {
                if (all(ca_mid_u[k] == um)) {
                    lm = ca_mid_l[k];
                    found = true;
                    break;
                }
            }
            if (!found) {
                if (sl > 0.0) {
                    lm = ca_look(li, um);
                }
                lookups = lookups + 1u;
                if (nc < CA_MID_CACHE) {
                    ca_mid_u[nc] = um;
                    ca_mid_l[nc] = lm;
                    nc = nc + 1u;
                }
            }
            let emc = ca_edge(um, t.uc, qy.n);
            let half = 0.5 * t.t.x;
            let hth = 0.5 * t.th.x;
            // (a, m, c): edges a→m, m→c, c→a; (m, b, c): edges m→b, b→c, c→m
            let c1 = ca_finish(CaTri(t.ua, um, t.uc, vec3f(t.l.x, lm.x, t.l.z), vec3f(t.w.x, lm.y, t.w.z),
                vec3f(half, emc.x, t.t.z), vec3f(hth, emc.y, t.th.z), 0.0, 0.0), qy.n);
            let c2 = ca_finish(CaTri(um, t.ub, t.uc, vec3f(lm.x, t.l.y, t.l.z), vec3f(lm.y, t.w.y, t.w.z),
                vec3f(half, t.t.y, -emc.x), vec3f(hth, t.th.y, emc.y), 0.0, 0.0), qy.n);
            made = made + 1u;
            ca_tris[bi] = c1;
            ca_tris[nt] = c2;
            nt = nt + 1u;
        }
        if (!full) {
            break;
        }
        done = done + ca_evict(&nt, qy.n, nadir);
    }
    var e = done;
    for (var i = 0u; i < nt; i = i + 1u) {
        e = e + ca_final(ca_tris[i], qy.n, nadir);
    }
    return e;
}
