//! `cubature+ltc`: the luminance a glossy surface point sends towards the eye from a photometric
//! polygonal light (Luksch, Prost, Wimmer 2020, §5: LTC for the specular lobe, a cubature for the
//! diffuse term and the photometric variation).
//!
//! L_out = ρ·E/π + ⟨L·F⟩_lobe · norm · ∫_P D dω
//!
//! - E: the diffuse term, `cubature-adaptive` (its default budget, [`cubature_adaptive::eval`]) at the
//!   point; ρ the albedo. ([`Diffuse::Cubature`] takes the paper's cubature, Eq. 10, instead.)
//! - ∫_P D dω: the LTC integral ([`ltc::integrate_polygon`]) of the horizon-clipped polygon, expressed in
//!   the shading frame (t1, t2, n) with the view in the t1–n plane ([`ggx::view_frame`]), transformed by
//!   M⁻¹ of the table cell at (cos θ_v, roughness), clipped at z = 0 in the LTC space and summed over
//!   its edges; `norm` from the same cell.
//! - ⟨L·F⟩_lobe, the luminance × Schlick's Fresnel (F₀ = `specular`) averaged over the part of the
//!   lobe the polygon covers, ∫_P L·F·D dω / ∫_P D dω, estimated by LTC importance sampling with a fixed
//!   pattern ([`lobe_mean`]): the [`LOBE_GRID`]² = 9 directions ω = M·ω_o of a stratified grid of
//!   cosine directions ω_o (Malley's method; M·ω_o is D-distributed, Heitz et al. 2016 §3) that meet
//!   the clipped polygon, each with L(ω) = I(−ω)/(A·|cos θ_out|) and F(v·h_ω). As the directions are
//!   D-distributed over the whole sphere, those that hit P are D-distributed over P: the mean over the
//!   hits is a (ratio) estimate of exactly that average; deterministic (no noise; a pixel whose sample
//!   crosses the polygon's edge steps by one sample's share). Sampled only where ∫_P D dω ≥
//!   [`LOBE_FF_MIN`] (below, the 9 directions would rarely meet the polygon).
//! - Otherwise, or where no direction meets the polygon (a polygon small against the lobe, or one
//!   that catches only the lobe's tail): L = u·L̄ + (1 − u)·L(x_rp) and F = F(v·h_rp) at the
//!   *representative point* x_rp — where the lobe's main direction M·ẑ meets the light plane, clamped
//!   into the clipped polygon. L̄ = E / P is the diffuse term's mean luminance (P = Σ_T P_T the
//!   clipped polygon's projected solid angle; for [`Diffuse::Cubature`] Σ L·G / Σ G with
//!   G_T = Ω_T·mean cos θ_in, [`cubature::eval_with_weight`]; both exact for a uniform emitter),
//!   u = min(1, k·∫_P D dω / (D(ω_rp)·Ω_P)) ([`fallback_blend`], k = [`BLEND_GAIN`]): the mean of D over
//!   the polygon against its value towards x_rp — 1 where D is nearly uniform over P (L̄ is then the
//!   lobe's mean), → 0 where the polygon catches only the tail next to x_rp (L(x_rp) is).
//!
//! # Why (measured; `cargo run --release --example ltc_nearfield -- 64`: all 57 files of tests/data and
//! # ../shared/photometry + a Lambertian panel on the bench's near-field glossy set, reference noise
//! # NRMSE 0.0025; docs/ltc.md has the tables)
//! The estimate L̄·F(x_rp) with the cubature's L̄ (`MEAN_LUMINANCE`) has specular NRMSE 0.794
//! there (34 at roughness 0.1, 88°; 10 at 0.1, 30°): in the near field L̄ is dominated by the
//! directions near the normal, while the lobe of an oblique view sees another part of the polygon, and
//! a directional file's L differs there by orders of magnitude (tight_focused.ies 4.6 cm under its
//! polygon, view 88°, roughness 0.1: L̄ = 1.07e5 cd/m², the reference reflection 41 cd/m², L̄·LTC 8.1e4).
//! Not a table bug: for the Lambertian panel (L̄ exact) the same set gives 0.13 (0.064 with the lobe
//! samples). The default: 0.090 (L at x_rp alone 0.244; the luminance in the mirror direction 0.314;
//! Σ_T L̄_T·LTC(T) over the cubature's fan triangles 0.68; the fan subdivided into 4⁴ triangles per
//! triangle with F per triangle — the LTC's own limit — 0.102). The luminance (albedo 0.5): 0.119
//! against 0.846 (`MEAN_LUMINANCE`) and 0.770 for the diffuse-only ρE/π of `cubature` (0.437 for that
//! of `cubature-adaptive`); with the lobe samples but the cubature's E, 0.640 — the rest is the
//! cubature's near-field E. In the far field (`examples/ltc_compare.rs`, 6 files × F₀ 1 / 0.04) the
//! specular NRMSE is as good or better in every case (e.g. rtappl_MIREL 0.0896 → 0.0880, display.ies
//! 0.0767 → 0.0742) and the luminance's too but for bollard.ies at F₀ 0.04 (0.0052 → 0.0053).
//! - Fresnel at x_rp rather than the table's split-sum term F₀·norm + (1 − F₀)·fresnel (Hill & Heitz
//!   2016): the split sum over-estimates the reflection of a polygon that catches only the tail of a
//!   grazing lobe, where v·h is far larger than at the lobe's peak (`ltc_compare -- "" 0.04`, Lambertian
//!   0.6 m panel, 360 cases: NRMSE 0.64 split sum, 0.094 F at x_rp).
//! A view below the surface (n·v ≤ 0) gets no specular term (the surface is opaque and one-sided);
//! views closer to grazing than the table's COS_THETA_MIN read its grazing column.
use super::ggx::{self, Material};
use super::ltc::{self, LtcTable};
use super::{COS_OUT_MIN, Query, cubature, cubature_adaptive, geometry};
use glam::{DMat3, DVec3};
use std::f64::consts::PI;

/// The shading frame and the clipped polygon in it; None when nothing is visible or the view is below.
pub fn setup(q: &Query, v: DVec3) -> Option<(f64, DVec3, DVec3, Vec<DVec3>)> {
    if q.clipped.is_empty() || !v.is_finite() {
        return None;
    }
    let vl = v.length();
    if !(vl > 0.0) {
        return None;
    }
    let v = v / vl;
    let cos_v = q.n.dot(v);
    if !(cos_v > 0.0) {
        return None;
    }
    let (t1, t2) = ggx::view_frame(q.n, v);
    let local = q.clipped.iter().map(|x| {
        let d = *x - q.p;
        DVec3::new(d.dot(t1), d.dot(t2), d.dot(q.n))
    });
    Some((cos_v, t1, t2, local.collect()))
}

/// How the specular term gets its Fresnel factor and its luminance (module comment; the default is
/// [`DEFAULT`], the original estimate [`MEAN_LUMINANCE`]; all are measured in
/// `examples/ltc_nearfield.rs` and `examples/ltc_compare.rs`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variant {
    /// true: Schlick's F(v·h_rp) at the half vector of the view and the representative point x_rp;
    /// false: the split-sum term F₀·norm + (1 − F₀)·fresnel of the table cell (Hill & Heitz 2016).
    /// With `lobe_samples` it applies only where no sample meets the polygon.
    pub fresnel_at_rp: bool,
    /// true: L̄ = the luminance of x_rp; false: the cubature's Σ L·G / Σ G. With `lobe_samples` it
    /// applies only where no sample meets the polygon (then L and F are taken at x_rp).
    pub luminance_at_rp: bool,
    /// true: the mean of L·F over the [`LOBE_GRID`]² lobe directions that meet the polygon
    /// ([`lobe_mean`]) replaces L̄·F.
    pub lobe_samples: bool,
    /// With `lobe_samples`, where no sample meets the polygon: L = u·L̄ + (1 − u)·L(x_rp) with
    /// u = ∫_P D dω / (D(ω_rp)·Ω_P) ∈ [0, 1] ([`fallback_blend`]) instead of `luminance_at_rp`'s choice.
    pub lobe_blend: bool,
    /// Where E (the diffuse term) and L̄ come from.
    pub diffuse: Diffuse,
}

/// The diffuse term's method and the mean luminance L̄ that goes with it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Diffuse {
    /// `cubature` (Eq. 10): E = Σ_T G_T·L̄_T, L̄ = E / Σ_T G_T, G_T = Ω_T·mean cos θ_in.
    Cubature,
    /// `cubature-adaptive` (its default budget): E = Σ_T P_T·L̄_T, L̄ = E / P, P the clipped polygon's
    /// projected solid angle ([`geometry::projected_solid_angle`], = Σ_T P_T).
    Adaptive,
}

/// The default: the lobe-sampled L·F (module comment).
pub const DEFAULT: Variant = Variant { fresnel_at_rp: true, luminance_at_rp: true, lobe_samples: true, lobe_blend: true, diffuse: Diffuse::Adaptive };
/// The estimate of the issue (the default until the near-field study): the cubature's E and
/// L̄ = Σ L·G / Σ G, Fresnel at x_rp.
pub const MEAN_LUMINANCE: Variant = Variant { fresnel_at_rp: true, luminance_at_rp: false, lobe_samples: false, lobe_blend: false, diffuse: Diffuse::Cubature };
/// The gain k of the fallback's blend weight u = k·∫_P D / (D(ω_rp)·Ω_P) (measured with the cubature's
/// L̄ and without [`LOBE_FF_MIN`]: k = 1, 2, 4 give near-field specular NRMSE 0.092, 0.094, 0.096; the
/// far-field `display.ies` at F₀ = 1: 0.085, 0.077, 0.077 — 0.077 being the mean luminance's own).
pub const BLEND_GAIN: f64 = 2.0;
/// The lobe is sampled only where ∫_P D dω ≥ this: the 9 directions would meet a polygon holding
/// less of the lobe's mass less than ~0.3 times on average (measured: the far-field specular NRMSE
/// of rtappl_MIREL at F₀ = 1 is 0.0907 without the threshold, 0.0880 with it, the near field's the
/// same; and the GPU skips the sample loop for most pixels of a room).
pub const LOBE_FF_MIN: f64 = 0.03;
/// Directions per axis of the lobe sample grid.
pub const LOBE_GRID: usize = 3;

/// The representative point x_rp: where the lobe's main direction M·ẑ (world: t1·x + t2·y + n·z)
/// meets the light plane, clamped into the clipped polygon (when the direction points away from the
/// plane: the polygon point closest to its far-out projection). Returns the unit direction p → x_rp,
/// and whether the lobe direction reached the plane.
pub fn representative(q: &Query, t1: DVec3, t2: DVec3, cell: &ltc::Cell) -> Option<(DVec3, bool)> {
    let dl = cell.minv_mat().inverse().z_axis;
    let dir = (t1 * dl.x + t2 * dl.y + q.n * dl.z).normalize_or_zero();
    let lum = q.lum;
    let denom = dir.dot(lum.nadir);
    let t = if denom != 0.0 { (lum.position - q.p).dot(lum.nadir) / denom } else { -1.0 };
    let reached = t > 0.0 && t.is_finite();
    let hit = if reached { q.p + dir * t } else { q.p + dir * (1e3 * lum.diameter().max(1.0)) };
    let foot = hit - lum.nadir * (hit - lum.position).dot(lum.nadir);
    let (x, _) = geometry::closest_point_convex(&q.clipped, lum.nadir, foot);
    let d = x - q.p;
    let r = d.length();
    if r > 0.0 && r.is_finite() { Some((d / r, reached)) } else { None }
}

/// The luminance L(w) = I(−w)/(A·|cos θ_out|) (cd/m²) that the polygon sends along −w towards p, for a
/// unit direction w from p.
fn luminance_towards(q: &Query, w: DVec3) -> f64 {
    q.lum.intensity_towards(-w) / (q.lum.area_m2 * w.dot(q.lum.nadir).abs().max(COS_OUT_MIN))
}

/// The lobe-sampled mean of L·F (module comment): the [`LOBE_GRID`]² directions ω_o of the stratified
/// grid on Malley's disk (u₀, u₁) = ((i + ½)/k, (j + ½)/k), ω_o = (√u₀ cos 2πu₁, √u₀ sin 2πu₁, √(1 − u₀)),
/// mapped to the lobe by ω = M·ω_o (world: t1·x + t2·y + n·z), kept when ω is above the surface and
/// meets the clipped polygon; each adds L(ω)·F(v·h_ω), h_ω = (v + ω)/|v + ω|. None when none is kept.
/// `vn` the unit view, `m` the cell's M (any scale).
pub fn lobe_mean(q: &Query, vn: DVec3, t1: DVec3, t2: DVec3, m: &DMat3, f0: f64) -> (f64, u32) {
    let lum = q.lum;
    let k = LOBE_GRID;
    let (mut s, mut hits) = (0.0, 0u32);
    for i in 0..k {
        for j in 0..k {
            let u0 = (i as f64 + 0.5) / k as f64;
            let u1 = (j as f64 + 0.5) / k as f64;
            let r = u0.sqrt();
            let ph = 2.0 * PI * u1;
            let wl = *m * DVec3::new(r * ph.cos(), r * ph.sin(), (1.0 - u0).max(0.0).sqrt());
            let w = (t1 * wl.x + t2 * wl.y + q.n * wl.z).normalize_or_zero();
            if !(w.dot(q.n) > 0.0) {
                continue;
            }
            let den = w.dot(lum.nadir);
            let t = if den != 0.0 { (lum.position - q.p).dot(lum.nadir) / den } else { -1.0 };
            if !(t > 0.0 && t.is_finite()) {
                continue;
            }
            let x = q.p + w * t;
            if geometry::closest_point_convex(&q.clipped, lum.nadir, x).1 != geometry::Contact::Inside {
                continue;
            }
            let h = (vn + w).normalize_or_zero();
            s += luminance_towards(q, w) * ggx::fresnel_schlick(f0, vn.dot(h).max(0.0));
            hits += 1;
        }
    }
    (s, hits)
}

/// How many of the lobe's directions meet the polygon for the default (0: the fallback is taken) —
/// for tests that must cover both paths.
pub fn lobe_hits(q: &Query, v: DVec3, mat: &Material, table: &LtcTable) -> u32 {
    let Some((cos_v, t1, t2, local)) = setup(q, v) else { return 0 };
    let cell = table.lookup(cos_v, mat.roughness);
    let minv = cell.minv_mat();
    if !(mat.specular > 0.0) || !(ltc::integrate_polygon(&minv, &local) >= LOBE_FF_MIN) {
        return 0;
    }
    lobe_mean(q, v.normalize(), t1, t2, &minv.inverse(), mat.specular).1
}

/// The specular luminance (cd/m²) towards `v` (from the point to the eye) with the cubature's mean
/// luminance `lbar` given, by `variant`.
pub fn specular_with(q: &Query, v: DVec3, mat: &Material, table: &LtcTable, lbar: f64, variant: Variant) -> f64 {
    specular_lazy(q, v, mat, table, variant, || lbar)
}

/// [`specular_with`] with the mean luminance computed by `lbar` only where the estimate needs it (the
/// fallback; `auto+ltc` saves the diffuse cubature elsewhere). The same value.
pub fn specular_lazy(q: &Query, v: DVec3, mat: &Material, table: &LtcTable, variant: Variant, lbar: impl FnOnce() -> f64) -> f64 {
    if !(mat.specular > 0.0) {
        return 0.0;
    }
    let Some((cos_v, t1, t2, local)) = setup(q, v) else { return 0.0 };
    let cell = table.lookup(cos_v, mat.roughness);
    let minv = cell.minv_mat();
    let ff = ltc::integrate_polygon(&minv, &local);
    if !(ff > 0.0) {
        return 0.0;
    }
    let vn = v.normalize();
    let (ls, hits) = if variant.lobe_samples && ff >= LOBE_FF_MIN { lobe_mean(q, vn, t1, t2, &minv.inverse(), mat.specular) } else { (0.0, 0) };
    if hits > 0 {
        return (ls / hits as f64).max(0.0) * cell.norm * ff;
    }
    let rp = if variant.fresnel_at_rp || variant.luminance_at_rp { representative(q, t1, t2, &cell) } else { None };
    let l = match rp {
        Some((w, _)) if variant.lobe_samples && variant.lobe_blend => {
            let u = fallback_blend(q, &minv, t1, t2, w, ff);
            u * lbar() + (1.0 - u) * luminance_towards(q, w)
        }
        // with lobe samples (none met the polygon: it catches the lobe's tail only) x_rp also where
        // the lobe direction does not reach the light plane
        Some((w, reached)) if variant.luminance_at_rp && (reached || variant.lobe_samples) => luminance_towards(q, w),
        _ => lbar(),
    };
    let mag = match rp {
        Some((w, _)) if variant.fresnel_at_rp => {
            let h = (vn + w).normalize_or_zero();
            cell.norm * ggx::fresnel_schlick(mat.specular, vn.dot(h).max(0.0))
        }
        _ => mat.specular * cell.norm + (1.0 - mat.specular) * cell.fresnel,
    };
    l * mag.max(0.0) * ff
}

/// u = ∫_P D dω / (D(ω_rp)·Ω_P), clamped to [0, 1]: the mean of the LTC density over the clipped
/// polygon (solid angle Ω_P, the fan's Σ Ω_T) relative to its value towards x_rp — 1 where D is
/// uniform over P (a polygon small against the lobe: the cubature's L̄ is the lobe's mean), → 0 where
/// the polygon catches only the lobe's tail next to x_rp (L(x_rp) is).
pub fn fallback_blend(q: &Query, minv: &DMat3, t1: DVec3, t2: DVec3, w: DVec3, ff: f64) -> f64 {
    let omega: f64 = geometry::fan(q.q, &q.clipped, q.lum.nadir).iter().map(|t| geometry::solid_angle(t[0] - q.p, t[1] - q.p, t[2] - q.p).max(0.0)).sum();
    let d = ltc::ltc_eval(minv, minv.determinant().abs(), DVec3::new(w.dot(t1), w.dot(t2), w.dot(q.n)));
    let u = BLEND_GAIN * ff / (d * omega);
    if u.is_finite() { u.clamp(0.0, 1.0) } else { 1.0 }
}

/// The cubature's mean luminance Σ L·G / Σ G (cd/m²) and its irradiance E (lx).
pub fn mean_luminance(q: &Query) -> (f64, f64) {
    mean_luminance_by(q, DEFAULT.diffuse)
}

/// The mean luminance L̄ (cd/m²) and the irradiance E (lx) of the diffuse method `d`.
pub fn mean_luminance_by(q: &Query, d: Diffuse) -> (f64, f64) {
    match d {
        Diffuse::Cubature => {
            let (e, g) = cubature::eval_with_weight(q, cubature::Weighting::Eq10);
            (if g > 0.0 && e > 0.0 { e / g } else { 0.0 }, e)
        }
        Diffuse::Adaptive => {
            let e = cubature_adaptive::eval(q, cubature_adaptive::DEFAULT_LEVELS);
            (mean_luminance_of(q, e), e)
        }
    }
}

/// L̄ = E / P (cd/m²) for an irradiance `e` of the query's clipped polygon, P its projected solid angle
/// ([`geometry::projected_solid_angle`]); 0 where either is not positive.
pub fn mean_luminance_of(q: &Query, e: f64) -> f64 {
    let v: Vec<DVec3> = q.clipped.iter().map(|x| *x - q.p).collect();
    let g = geometry::projected_solid_angle(&v, q.n);
    if g > 0.0 && e > 0.0 { e / g } else { 0.0 }
}

/// The specular luminance of `cubature+ltc` (module comment), by `variant`.
pub fn specular(q: &Query, v: DVec3, mat: &Material, table: &LtcTable, variant: Variant) -> f64 {
    let (lbar, _) = mean_luminance_by(q, variant.diffuse);
    specular_with(q, v, mat, table, lbar, variant)
}

/// L_out = ρE/π + specular (module comment).
pub fn luminance(q: &Query, v: DVec3, mat: &Material, table: &LtcTable) -> f64 {
    let (lbar, e) = mean_luminance(q);
    let rho = if mat.albedo.is_finite() { mat.albedo.clamp(0.0, 1.0) } else { 0.0 };
    rho * e.max(0.0) / PI + specular_with(q, v, mat, table, lbar, DEFAULT)
}
