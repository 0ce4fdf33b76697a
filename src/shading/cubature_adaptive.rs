//! `cubature-adaptive`: the paper's cubature with the geometric term taken exactly and the fan
//! triangles bisected, greedily, where the luminance varies (issue 6, item 4; past Luksch, Prost,
//! Wimmer 2020).
//!
//! E = ∫ L(ω) cos θ_in dω over the horizon-clipped polygon, L(ω) = I(ω)/(A·|cos θ_out|).
//! 1. Clip, clamp the foot into the clipped polygon and fan-triangulate around it — the cubature's
//!    steps 1–3 ([`super::cubature`], [`geometry::fan`]). One profile lookup per node (q and each
//!    clipped vertex), shared by the triangles that meet there.
//! 2. Per triangle T with corner directions uᵢ (unit, from p) take Lᵢ = Iᵢ/(A·cᵢ),
//!    cᵢ = max(|cos θ_out,i|, COS_OUT_MIN), and instead of Eq. 10's mean(cos θ_in)·Ω_T the *exact*
//!    geometric term: the projected solid angle P_T = ∫_T cos θ_in dω by Lambert's edge sum
//!    P_T = ½ |Σ_e Θ_e n·Γ_e| (Lambert 1760; Arvo 1995), Θ_e = ∠(uₐ, u_b) = atan2(|uₐ × u_b|, uₐ·u_b),
//!    Γ_e = uₐ × u_b / |uₐ × u_b|. E_T = L̄_T · P_T with L̄_T = Σ Iᵢ / (A·Σ cᵢ), the corners'
//!    luminance weighted by |cos θ_out,i|: a corner seen at grazing, whose L grows as 1/cos θ_out
//!    while its share of the projected solid angle vanishes, does not dominate the triangle; exact
//!    for a Lambertian luminaire (I ∝ cos θ_out) at any distance. (Measured on the near-field set,
//!    `examples/adaptive_tune.rs`: the plain mean of L gives 1.40× cubature's NRMSE, the cos θ_in
//!    weighted mean 1.09×, this one 0.81×.) The edge terms are kept per edge: the fan's radial
//!    edges q→vᵢ are shared by two triangles (with opposite signs), so the fan costs 2n terms.
//! 3. Refinement, greedy: every triangle has an indicator — (Lmax − Lmin)·P_T when its corners
//!    differ by more than [`SPLIT_CONTRAST`] of Lmax, and at least E_T when one of its edges spans
//!    more than [`SPLIT_SPAN`] rad (three corners cannot see a profile's variation inside 20°) —
//!    and while the largest indicator exceeds [`SPLIT_REL_TOL`] of the unsplit estimate
//!    E₀ = Σ_T E_T and the budget of extra lookups (`levels` per fan triangle, rounded up;
//!    `cubature-adaptive:N`, default [`DEFAULT_LEVELS`]) lasts, that triangle is bisected: the edge
//!    with the largest |Lₐ − L_b|·Θ_e is cut at its angular midpoint u_m = (uₐ + u_b)/|uₐ + u_b|
//!    (the profile is a function of ω, so the cut follows the direction, not the area; in the near
//!    field it moves the nodes towards the foot where a narrow beam peaks) and the two halves
//!    replace it. The midpoint lies on the great circle of the cut edge, so each half edge carries
//!    exactly half its edge term and angle; only the new edge u_m→u_c is computed, once for both
//!    halves (with opposite signs). The lookup at u_m is shared with the neighbour across the cut
//!    edge when it is cut too (same u_m bit for bit). At most [`MAX_TRIANGLES`] triangles.
//!    The triangles live in a list of at most [`MAX_ACTIVE`]: when it is full, the one with the
//!    smallest indicator (the first of equals) — one the order would never pick if it is within the
//!    tolerance, else the last it would — is made final (its E_T summed) before the next split or
//!    fan triangle. So the WGSL twin, whose private array is that list, makes the same triangles.
//!    Measured (`examples/adaptive_tune.rs`, near-field set): the same NRMSE to three digits as an
//!    unbounded list (0.237 / 0.089 of cubature's at one / two levels). The former twin stopped at 24
//!    triangles: it refined the office's 16-gon luminaires half as far (a CPU variant stopped alike,
//!    not kept: 0.428 / 0.390) and dropped the fan triangles past the 24th of polygons with more
//!    vertices.
//!    Bisection spends one lookup per step where the paper-era split in four spent three, and the
//!    greedy order spends them on the triangles that carry the largest luminance contrast × P_T
//!    (measured, `cargo run --release --example adaptive_tune`, docs/methods.md).
//! 4. E = Σ_T E_T over the final triangles, each with the *intensity-linear* model where it applies:
//!    L̄_T·P_T is exact when I ∝ cos θ_out (Lambertian) but underrates a triangle whose intensity
//!    falls more slowly than cos θ_out towards grazing — for a constant I, L ∝ 1/c and
//!    P_T·ΣI/(AΣc) = P_T·I/(A·c̄) < ∫ I/(A c) cos θ_in dω (Jensen); a 4 m × 2 m nearly isotropic
//!    opening (synthetic_metres.ies) missed its work-plane Eavg by 5.7 %. So where the corners'
//!    cᵢ spread by more than [`LINEAR_SPREAD`] (and every cᵢ and cₘ below is at least
//!    [`LINEAR_MIN_COS`]: without that floor, points within 1 mm of the light plane, whose outer
//!    corners lie on its horizon, made the mean light-plane NRMSE of the bench 1361 instead of
//!    0.96), fit the least-squares line Jᵢ ≈ α + β·cᵢ through the
//!    corners (J = I/A) and, where α > 0 (β clamped at 0, then α = mean J), take
//!    E_T = α·G_T + β·P_T with G_T = ∫_T cos θ_in/c dω, the illuminance kernel of a constant intensity.
//!    G_T by the edge-midpoint rule G_T ≈ P_T·Σₘ kₘ/cₘ / Σₘ kₘ (uₘ the three edge midpoints,
//!    kₘ = max(n·uₘ, 0), no lookups); exactly (Gauss's theorem on the plane, [`Model::LinearExact`])
//!    it costs a solid angle and three logarithms per triangle: measured (`adaptive_tune`, one level),
//!    NRMSE× 0.237 at 1.40× cubature's time (midpoint rule) against 0.227 at 1.59× (exact), against
//!    0.264 at 1.33× before (the luminance model alone). α ≤ 0 (I falling faster than cos θ_out, a narrow
//!    beam) keeps L̄_T·P_T, which is then the line through the origin, so E_T is continuous there.
//!    `cubature-adaptive:0` (no budget) is `cubature-dotout` with this model.
//! For an angularly tiny triangle the edge sum loses digits to cancellation (each term is O(θ), the
//! sum O(θ²)): harmless in f64 (1e-16/θ relative), not in f32 (1e-7/θ² relative), so the WGSL twin
//! takes P_T = Ω_T·mean(cos θ_in,i) where every edge of T spans less than [`SMALL_CHORD`] rad, which
//! agrees with the edge sum to O(θ²) ≈ 4e-4 relative (cos θ_in is linear in ω: the mean of its corners
//! is its mean over the planar triangle, and the spherical one differs from it at second order in the
//! triangle's angular size θ). It does the same for a triangle seen edge-on from a point near its light
//! plane (at a height h, distance r: every corner's |cos θ_out| ≤ [`EDGE_ON_COS`]) whose sum is at most
//! [`EDGE_CANCEL`] of the sum of its terms' magnitudes (terms O(θ), sum O(θ·h/r)); the dot-out's
//! luminance ΣI/(A·Σc) grows as r/h there and multiplies the lost digits. At h/r = 5·10⁻⁶ (a wall point 14 µm
//! off a tilted luminaire's plane, 2.7 m away) f32 gave that luminaire 1.9 lx against 0.42
//! (docs/methods.md, "Robustness"); Ω_T by Van Oosterom–Strackee's triple product is O(h) itself and
//! keeps its digits: 0.412 lx there now.
//! The WGSL twin (`shaders/cubature_adaptive.wgsl`) runs the same steps with fixed arrays (the
//! list of at most [`MAX_ACTIVE`] triangles, step 3).
use super::{COS_OUT_MIN, Query};
use glam::DVec3;

/// Relative luminance contrast of a triangle's corners above which it is a candidate for a split.
pub const SPLIT_CONTRAST: f64 = 0.1;
/// Splitting stops when the largest indicator is below this fraction of the unsplit estimate E₀.
pub const SPLIT_REL_TOL: f64 = 0.03;
/// A triangle one of whose edges spans more than this angle (rad) seen from p is a candidate
/// whatever its corners say (0: never).
pub const SPLIT_SPAN: f64 = 0.35;
/// Extra profile lookups per fan triangle of `cubature-adaptive` (each bisects one triangle);
/// `cubature-adaptive:N` selects N (0 to [`MAX_LEVELS`]). The default is 2, the least that keeps
/// the work-plane Eavg within 1 % of `reference` for every luminaire of the bench (at 1 a 1 m × 13 mm
/// linear luminaire, rtappl_LINETIK-S, misses it by 1.6 %: its profile falls from 669 to 134 cd
/// within 8° of γ, and four extra lookups cannot follow it); `cubature-adaptive:1` is the cheaper
/// one (docs/methods.md measures both against issue 6's goals).
pub const DEFAULT_LEVELS: u32 = 2;
pub const MAX_LEVELS: u32 = 4;
/// Most triangles the refinement makes (a stop, counted over the final triangles and those in the list).
pub const MAX_TRIANGLES: usize = 64;
/// Most triangles kept at once (module step 3; a full list makes its smallest-indicator triangle
/// final): the length of the WGSL twin's private array — one of 64 triangles takes lavapipe's
/// shader compiler more than 15 minutes (42 s at 24).
pub const MAX_ACTIVE: usize = 24;
/// Most midpoint lookups remembered for sharing between neighbours.
pub const MID_CACHE: usize = 16;
/// Chord (≈ angle, rad) below which every edge of a triangle must lie for the WGSL twin to take its
/// projected solid angle as Ω·mean(cos θ_in).
pub const SMALL_CHORD: f64 = 0.02;
/// Ratio |Σ terms| / Σ |terms| of a triangle's Lambert edge sum at or below which the WGSL twin takes
/// its projected solid angle as Ω·mean(cos θ_in) (module comment; f32 keeps about 10⁻⁶ of the terms).
pub const EDGE_CANCEL: f64 = 1e-5;
/// Largest corner |cos θ_out| of a triangle that the WGSL twin counts as seen edge-on ([`EDGE_CANCEL`]).
/// (Without it the ratio alone also took the ceiling 10 cm over round luminaires, where f32 holds and
/// Ω·mean(cos θ_in) erred by 1 %: tests/gpu_adaptive_auto.rs, round luminaires.)
pub const EDGE_ON_COS: f64 = 1e-4;

#[derive(Clone, Copy, Default)]
struct Tri {
    /// corner directions (unit, from p)
    u: [DVec3; 3],
    /// corner luminances and their weights |cos θ_out|
    l: [f64; 3],
    c: [f64; 3],
    /// signed Lambert terms Θ·n·Γ of the edges 0→1, 1→2, 2→0, and their angles Θ
    t: [f64; 3],
    th: [f64; 3],
    est: f64,
    ind: f64,
}

/// Lambert's term Θ·n·Γ of the edge a→b (unit vectors) and its angle Θ.
#[inline]
fn edge_term(a: DVec3, b: DVec3, n: DVec3) -> (f64, f64) {
    let cr = a.cross(b);
    let s = cr.length();
    let th = s.atan2(a.dot(b));
    if s > 0.0 { (th * n.dot(cr) / s, th) } else { (0.0, th) }
}

#[derive(Clone, Copy)]
struct Params {
    contrast: f64,
    span: f64,
}

/// E_T and the split indicator of a triangle whose corners and edge terms are set (module step 3).
#[inline]
fn finish(t: &mut Tri, p: Params) {
    let psa = 0.5 * (t.t[0] + t.t[1] + t.t[2]).abs();
    let cs = t.c[0] + t.c[1] + t.c[2];
    let lbar = if cs > 0.0 { (t.l[0] * t.c[0] + t.l[1] * t.c[1] + t.l[2] * t.c[2]) / cs } else { 0.0 };
    t.est = lbar * psa;
    let lmax = t.l[0].max(t.l[1]).max(t.l[2]);
    let lmin = t.l[0].min(t.l[1]).min(t.l[2]);
    let spread = lmax - lmin;
    t.ind = if spread > p.contrast * lmax { spread * psa } else { 0.0 };
    if p.span > 0.0 && t.th[0].max(t.th[1]).max(t.th[2]) > p.span {
        t.ind = t.ind.max(t.est);
    }
}

pub fn eval(q: &Query, levels: u32) -> f64 {
    eval_with(q, levels).0
}

/// Spread of the corners' |cos θ_out| above which a final triangle takes the intensity-linear
/// model (module step 4).
pub const LINEAR_SPREAD: f64 = 0.05;
/// Least |cos θ_out| at the corners and edge midpoints of a final triangle for the intensity-linear
/// model with the edge-midpoint rule (module step 4): towards the light plane's horizon 1/c is
/// singular, and three midpoints cannot integrate it (the exact kernel needs no floor).
pub const LINEAR_MIN_COS: f64 = 0.05;

/// How a final triangle's E_T is formed (module step 4; the alternatives for the parameter studies of
/// examples/adaptive_tune.rs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Model {
    /// E_T = P_T·ΣI/(A·Σc) (the refinement's estimate; exact for a Lambertian luminaire).
    Luminance,
    /// I ≈ α + β·|cos θ_out| with G_T by the edge-midpoint rule (the default).
    Linear,
    /// The same with G_T exact (a solid angle and three logarithms per triangle).
    LinearExact,
}
pub const MODEL: Model = Model::Linear;

/// ∫ ds/r along a segment of length ℓ whose ends lie at rₐ, r_b from p:
/// ln((rₐ + r_b + ℓ)/(rₐ + r_b − ℓ)) = 2·atanh(ℓ/(rₐ + r_b)).
#[inline]
fn inv_r_line(ra: f64, rb: f64, l: f64) -> f64 {
    let s = ra + rb;
    if !(s > 0.0) {
        return 0.0;
    }
    2.0 * (l / s).min(1.0 - 1e-15).atanh()
}

/// G_T = ∫_T cos θ_in / r² dA exactly, over the plane triangle seen along t.u (wound
/// counter-clockwise around the nadir `axis`; corner k at x = p + r·u, r = |h|/|u·axis|), p at signed
/// height h (Query::h, |h| ≥ ε). With w = x − p,
/// cos θ_in/r² = n·w/r³ and w·axis = −h on the plane: the normal part is −sign(h)(n·axis)·Ω_T;
/// the in-plane part of w/r³ is −∇(1/r), which Gauss's theorem on the plane turns into
/// −Σ_e (n·ν_e)∫_e ds/r (ν_e the edge's outward normal in the plane).
fn constant_intensity_kernel(t: &Tri, n: DVec3, axis: DVec3, h: f64) -> f64 {
    let r = t.u.map(|u| h.abs() / u.dot(axis).abs());
    let w = [t.u[0] * r[0], t.u[1] * r[1], t.u[2] * r[2]];
    let mut g = -h.signum() * n.dot(axis) * super::geometry::solid_angle(w[0], w[1], w[2]);
    for k in 0..3 {
        let e = w[(k + 1) % 3] - w[k];
        let l = e.length();
        if l > 0.0 && l.is_finite() {
            g -= n.dot(e.cross(axis)) / l * inv_r_line(r[k], r[(k + 1) % 3], l);
        }
    }
    g.max(0.0)
}

/// E_T of a final triangle (module step 4).
fn final_estimate(t: &Tri, q: &Query, model: Model, min_cos: f64) -> f64 {
    let cmax = t.c[0].max(t.c[1]).max(t.c[2]);
    let cmin = t.c[0].min(t.c[1]).min(t.c[2]);
    if model == Model::Luminance || !(cmax - cmin > LINEAR_SPREAD) || (model == Model::Linear && !(cmin >= min_cos)) {
        return t.est;
    }
    // J = I/A at the corners, and the least-squares line J ≈ α + β·c through them
    let j = [t.l[0] * t.c[0], t.l[1] * t.c[1], t.l[2] * t.c[2]];
    let cb = (t.c[0] + t.c[1] + t.c[2]) / 3.0;
    let jb = (j[0] + j[1] + j[2]) / 3.0;
    let (mut var, mut cov) = (0.0, 0.0);
    for k in 0..3 {
        var += (t.c[k] - cb) * (t.c[k] - cb);
        cov += (t.c[k] - cb) * (j[k] - jb);
    }
    let mut beta = cov / var;
    let mut alpha = jb - beta * cb;
    if !(alpha > 0.0) {
        return t.est;
    }
    if beta < 0.0 {
        beta = 0.0;
        alpha = jb;
    }
    let psa = 0.5 * (t.t[0] + t.t[1] + t.t[2]).abs();
    let g = if model == Model::LinearExact {
        constant_intensity_kernel(t, q.n, q.lum.nadir, q.h)
    } else {
        // G_T/P_T = the cos θ_in-weighted mean of 1/c over T, by the edge midpoints
        let (mut sk, mut skc) = (0.0, 0.0);
        for k in 0..3 {
            let um = (t.u[k] + t.u[(k + 1) % 3]).normalize_or_zero();
            let kk = q.n.dot(um).max(0.0);
            let cm = um.dot(q.lum.nadir).abs();
            if !(cm >= min_cos) {
                return t.est;
            }
            sk += kk;
            skc += kk / cm;
        }
        if !(sk > 0.0) {
            return t.est;
        }
        psa * skc / sk
    };
    alpha * g + beta * psa
}

/// With a given budget (`levels` extra lookups per fan triangle); returns (E, profile lookups).
pub fn eval_with(q: &Query, levels: u32) -> (f64, u32) {
    eval_params(q, levels, SPLIT_CONTRAST, SPLIT_REL_TOL, SPLIT_SPAN)
}

/// With every parameter given (the examples' parameter studies).
pub fn eval_params(q: &Query, levels: u32, contrast: f64, rel_tol: f64, span: f64) -> (f64, u32) {
    eval_model(q, levels, contrast, rel_tol, span, MODEL, LINEAR_MIN_COS)
}

/// With every parameter and the final triangles' model given.
pub fn eval_model(q: &Query, levels: u32, contrast: f64, rel_tol: f64, span: f64, model: Model, min_cos: f64) -> (f64, u32) {
    let m = q.clipped.len();
    if m == 0 {
        return (0.0, 0);
    }
    let prm = Params { contrast, span };
    let lum = q.lum;
    let a_inv = 1.0 / lum.area_m2;
    let n = q.n;
    let mut lookups = 0u32;
    let look = |u: DVec3, lookups: &mut u32| -> (f64, f64) {
        *lookups += 1;
        let i = lum.intensity_towards(-u);
        let c = u.dot(lum.nadir).abs().max(COS_OUT_MIN);
        (i * a_inv / c, c)
    };
    let dir = |x: DVec3| -> DVec3 { (x - q.p).normalize_or_zero() };
    let uq = dir(q.q);
    let (lq, cq) = if uq == DVec3::ZERO { (0.0, 0.0) } else { look(uq, &mut lookups) };
    // nodes: direction, (L, c), radial edge term q→vᵢ (on the stack for up to NODES_ON_STACK
    // vertices, the usual case: this runs once per shading point)
    type Node = (DVec3, (f64, f64), (f64, f64));
    let mut stack = [Node::default(); NODES_ON_STACK];
    let mut heap: Vec<Node>;
    let nodes: &mut [Node] = if m <= NODES_ON_STACK {
        &mut stack[..m]
    } else {
        heap = vec![Node::default(); m];
        &mut heap
    };
    for (node, x) in nodes.iter_mut().zip(&q.clipped) {
        let u = dir(*x);
        let lc = if *x == q.q { (lq, cq) } else if u == DVec3::ZERO { (0.0, 0.0) } else { look(u, &mut lookups) };
        *node = (u, lc, edge_term(uq, u, n));
    }
    // the fan of geometry::fan: triangles (q, vᵢ, vᵢ₊₁) with positive area
    let scale = q.clipped.iter().map(|x| (*x - q.clipped[0]).length()).fold(0.0, f64::max);
    let tol = 1e-12 * scale * scale;
    // the list (module step 3), and the sum of the final triangles' E_T
    let mut tris = List { tri: [Tri::default(); MAX_ACTIVE], ind: [0.0; MAX_ACTIVE], len: 0 };
    let mut done = 0.0;
    let fin = |t: &Tri| final_estimate(t, q, model, min_cos);
    // the list full: the triangle with the smallest indicator (the first of equals) is made final
    let evict = |tris: &mut List, done: &mut f64| {
        if tris.len >= MAX_ACTIVE {
            let (mut wi, mut wv) = (0, f64::INFINITY);
            for (i, v) in tris.ind[..tris.len].iter().enumerate() {
                if *v < wv {
                    wv = *v;
                    wi = i;
                }
            }
            *done += fin(&tris.tri[wi]);
            tris.swap_remove(wi);
        }
    };
    let mut e0 = 0.0;
    let mut fan = 0u32;
    for i in 0..m {
        let j = if i + 1 == m { 0 } else { i + 1 };
        if !((q.clipped[i] - q.q).cross(q.clipped[j] - q.q).dot(lum.nadir) > tol) {
            continue;
        }
        let (a, b) = (&nodes[i], &nodes[j]);
        let (bt, bth) = edge_term(a.0, b.0, n);
        let mut t = Tri {
            u: [uq, a.0, b.0],
            l: [lq, a.1.0, b.1.0],
            c: [cq, a.1.1, b.1.1],
            t: [a.2.0, bt, -b.2.0],
            th: [a.2.1, bth, b.2.1],
            est: 0.0,
            ind: 0.0,
        };
        finish(&mut t, prm);
        e0 += t.est;
        fan += 1;
        evict(&mut tris, &mut done);
        tris.push(t);
    }
    let budget = levels.saturating_mul(fan);
    let lim = lookups.saturating_add(budget);
    let abs_tol = rel_tol * e0;
    let mut made = fan as usize;
    let mut cache = [(DVec3::ZERO, 0.0, 0.0); MID_CACHE];
    let mut nc = 0;
    while lookups < lim && made < MAX_TRIANGLES {
        evict(&mut tris, &mut done);
        let (mut bi, mut bv) = (0, -1.0);
        for (i, v) in tris.ind[..tris.len].iter().enumerate() {
            if *v > bv {
                bv = *v;
                bi = i;
            }
        }
        if !(bv > abs_tol) {
            break;
        }
        let t = tris.tri[bi];
        // the edge with the largest luminance difference × angle
        let w = |k: usize| (t.l[k] - t.l[(k + 1) % 3]).abs() * t.th[k];
        let k = if w(0) >= w(1) && w(0) >= w(2) {
            0
        } else if w(1) >= w(2) {
            1
        } else {
            2
        };
        let (ka, kb, kc) = (k, (k + 1) % 3, (k + 2) % 3);
        let um = (t.u[ka] + t.u[kb]).normalize_or_zero();
        let (lm, cm) = match cache[..nc].iter().find(|e| e.0 == um) {
            Some(e) => (e.1, e.2),
            None => {
                let v = if um == DVec3::ZERO {
                    lookups += 1;
                    (0.0, 0.0)
                } else {
                    look(um, &mut lookups)
                };
                if nc < MID_CACHE {
                    cache[nc] = (um, v.0, v.1);
                    nc += 1;
                }
                v
            }
        };
        let (tmc, thmc) = edge_term(um, t.u[kc], n);
        let (half, hth) = (0.5 * t.t[ka], 0.5 * t.th[ka]);
        // (a, m, c): edges a→m, m→c, c→a; (m, b, c): edges m→b, b→c, c→m
        let mut c1 = Tri { u: [t.u[ka], um, t.u[kc]], l: [t.l[ka], lm, t.l[kc]], c: [t.c[ka], cm, t.c[kc]], t: [half, tmc, t.t[kc]], th: [hth, thmc, t.th[kc]], est: 0.0, ind: 0.0 };
        let mut c2 = Tri { u: [um, t.u[kb], t.u[kc]], l: [lm, t.l[kb], t.l[kc]], c: [cm, t.c[kb], t.c[kc]], t: [half, t.t[kb], -tmc], th: [hth, t.th[kb], thmc], est: 0.0, ind: 0.0 };
        finish(&mut c1, prm);
        finish(&mut c2, prm);
        made += 1;
        tris.set(bi, c1);
        tris.push(c2);
    }
    (done + tris.tri[..tris.len].iter().map(fin).sum::<f64>(), lookups)
}

/// Clipped polygons of up to this many vertices keep their nodes on the stack.
const NODES_ON_STACK: usize = 40;

/// The list of module step 3: at most [`MAX_ACTIVE`] triangles, their indicators beside them
/// (the two scans per split read those alone), in order (the scans take the first of equals).
struct List {
    tri: [Tri; MAX_ACTIVE],
    ind: [f64; MAX_ACTIVE],
    len: usize,
}

impl List {
    fn set(&mut self, i: usize, t: Tri) {
        self.ind[i] = t.ind;
        self.tri[i] = t;
    }
    /// Appends (the caller has made room: the list is below [`MAX_ACTIVE`]).
    fn push(&mut self, t: Tri) {
        self.set(self.len, t);
        self.len += 1;
    }
    /// Removes triangle i, the last one taking its place (Vec::swap_remove's order).
    fn swap_remove(&mut self, i: usize) {
        self.len -= 1;
        self.tri[i] = self.tri[self.len];
        self.ind[i] = self.ind[self.len];
    }
}
