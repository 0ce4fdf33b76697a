//! `auto+ltc`: `auto`'s level of detail for glossy surfaces (issues 6 and 7). The luminance towards
//! the eye is
//!
//!   L = ρ·E/π + Σ_luminaires dimming·S,
//!
//! E `auto`'s illuminance (its tiers, budget and tolerance, [`super::auto`]), S each luminaire's
//! specular term by the cheaper of two tiers:
//!
//! - **point**: the luminaire as a point light at its luminous centre (distance d, unit direction ω
//!   from the point) through the LTC: S = norm·F(v·h_ω)·D(ω)·I(−ω)/d², D the LTC density of the
//!   view's table cell ([`ltc::ltc_eval`]: D_o(M⁻¹ω/|M⁻¹ω|)·|det M⁻¹|/|M⁻¹ω|³, D_o = max(z, 0)/π) —
//!   the LTC integral ∫_P D dω taken as D(ω)·Ω_P, and L·Ω_P = I/d². One profile lookup, no clipping.
//! - **full**: `cubature+ltc`'s specular term ([`cubature_ltc::specular_lazy`]: the LTC integral of the
//!   horizon-clipped polygon, its lobe samples or its fallback), whose mean luminance L̄ = E/P comes
//!   from `auto`'s own E for the luminaire ([`auto::eval_tol`]) and only where its fallback needs it.
//!
//! # The point's error
//! ∫_P D dω is D_o integrated over the polygon's image P' = M⁻¹P on the sphere. A cap of angular radius
//! β = R/(d − R) about ω (R the polygon's circumradius about its centroid, d the distance from it)
//! holds the polygon; its image lies within about β' = β·σ of M⁻¹ω/|M⁻¹ω|, σ the Frobenius norm of
//! the normalised map's derivative on the tangent plane at ω ([`stretch`]). On the image the clamped
//! cosine is smooth where the cap stays above its horizon (z' > sin β', z' the image's height), and
//! D(ω)·Ω_P errs by O(β'²) from the cap's curvature and the Jacobian's variation, more close to the
//! horizon (β'/z'); the luminance's variation over the polygon is what `auto`'s error model measures for
//! the point: e_L, the smallest of its error levels τ at which it takes the point for E at p. The
//! estimate of S's relative error is e_L + 2β'² + (β'/z')² (measured: never exceeded against the full
//! tier over 1 095 cases of 7 luminaires, floor and wall points, roughness 0.1–0.9, F₀ = 1; worst
//! error / estimate 0.94; tests/shading_auto_ltc.rs). Where the cap reaches below the horizon the error
//! is bounded by S itself at the cap's highest D_o and largest Jacobian. The point is no candidate
//! where the polygon is not wholly in front of the surface (n·(c − p) < R), where β' > [`BETA_MAX`] or
//! where the model never takes the point: there the full tier is taken.
//!
//! # The budget (per pixel, as `auto`'s)
//! L̂ = ρE/π + Σ dimming·S over the point candidates is what the cheap terms tell of the pixel's
//! luminance; a luminaire takes its point candidate where dimming × its error estimate is within
//! tol·L̂/√N (N luminaires: independent errors add up to tol·L̂), else the full tier. So a narrow lobe
//! (a polished floor) sends the luminaires it mirrors to the full tier and keeps the point for the
//! others, whose tail is smooth and small; a rough wall keeps the point nearly everywhere.
//! Measured in the glossy office (`cargo run --release --example auto_ltc`, 128×72): 63 % of the glossy
//! luminaire-pixels by the point, the specular term's NRMSE against `cubature+ltc` 0.0044 over the
//! frame (the luminance's 0.0054, most of it `auto`'s E against `cubature-adaptive`'s).
//! The WGSL twin (shaders/auto_ltc.wgsl) runs the full tier over a work list, as `auto` does its tiers.
use super::auto;
use super::cubature_ltc;
use super::ggx::{self, Material};
use super::ltc::{self, LtcTable};
use super::Query;
use crate::luminaire::Luminaire;
use glam::{DMat3, DVec3};

/// Largest stretched angular radius β' (radians) of the polygon's image for the point tier.
pub const BETA_MAX: f64 = 0.5;
/// The point tier's relative error estimate is e_L + BETA_GAIN·β'² + (β'/z')² (module comment).
pub const BETA_GAIN: f64 = 2.0;

/// The view's LTC setup at a point: unit view, shading frame (t1, t2), the table cell's M⁻¹ and
/// |det M⁻¹|.
pub struct View {
    pub vn: DVec3,
    pub t1: DVec3,
    pub t2: DVec3,
    pub cell: ltc::Cell,
    pub minv: DMat3,
    pub det: f64,
}

/// The view at unit normal `n` towards `v` (from the point to the eye, any length); None where
/// the eye is not in front of the surface.
pub fn view(n: DVec3, v: DVec3, mat: &Material, table: &LtcTable) -> Option<View> {
    let l = v.length();
    if !(l > 0.0) || !l.is_finite() {
        return None;
    }
    let vn = v / l;
    let cos_v = n.dot(vn);
    if !(cos_v > 0.0) {
        return None;
    }
    let (t1, t2) = ggx::view_frame(n, vn);
    let cell = table.lookup(cos_v, mat.roughness);
    let minv = cell.minv_mat();
    Some(View { vn, t1, t2, det: minv.determinant().abs(), minv, cell })
}

/// β' = R/(d − R)·σ and the image's z'/|M⁻¹ω| for the unit direction `w` (world) from the point
/// towards the luminaire (module comment): σ the Frobenius norm of the normalised map ω ↦ M⁻¹ω/|M⁻¹ω|'s
/// derivative on the tangent plane at ω, (I − ŵ'ŵ'ᵀ)·M⁻¹·[e₁ e₂]/|M⁻¹ω| (ŵ' the image, e₁, e₂ ⟂ ω), so
/// that a cap of angular radius β about ω maps into one of about β·σ.
pub fn stretch(vw: &View, n: DVec3, w: DVec3, r: f64, d: f64) -> (f64, f64) {
    let wl = DVec3::new(w.dot(vw.t1), w.dot(vw.t2), w.dot(n));
    let wo = vw.minv * wl;
    let lo = wo.length();
    if !(lo > 0.0) {
        return (f64::INFINITY, 0.0);
    }
    let u = wo / lo;
    let (e1, e2) = wl.any_orthonormal_pair();
    let tang = |e: DVec3| {
        let m = vw.minv * e;
        (m - u * m.dot(u)) / lo
    };
    let sigma = (tang(e1).length_squared() + tang(e2).length_squared()).sqrt();
    (r / (d - r) * sigma, u.z)
}

/// The point tier's candidate for luminaire `q.lum` (module comment): its S (undimmed) and an estimate
/// of its absolute error — (e_L + BETA_GAIN·β'² + (β'/z')²)·S where the image's cap lies above the
/// LTC's horizon (z' its centre's height there, the second term for a cap close to it),
/// else the bound of S with D_o at the cap's highest point and the Jacobian at its largest,
/// norm·F·I/d²·(z' + sin β')/π·|det M⁻¹|/(|M⁻¹ω|(1 − β'))³ —, or None where the point cannot hold (no
/// specular layer, the polygon not wholly in front, β' > [`BETA_MAX`], or no error level of `auto`'s
/// model takes the point for the diffuse term here).
pub fn point_candidate(q: &Query, vw: &View, mat: &Material) -> Option<(f64, f64)> {
    if !(mat.specular > 0.0) || q.clipped.is_empty() {
        return None;
    }
    let lum = q.lum;
    let r = auto::circumradius(lum);
    let dc = lum.centroid() - q.p;
    let d = dc.length();
    if !(d > r) || !(q.n.dot(dc) >= r) {
        return None;
    }
    let (beta, z) = stretch(vw, q.n, dc / d, r, d);
    if !(beta <= BETA_MAX) {
        return None;
    }
    // e_L: the smallest error level at which the model takes the point for E here
    let e_l = auto::TAUS.iter().copied().find(|t| auto::tier(lum, q.p, *t) == auto::Tier::Point)?;
    let (s, bound) = point_specular(q, vw, mat, beta);
    let sb = beta.sin();
    Some((s, if z > sb { s * (e_l + BETA_GAIN * beta * beta + (beta / z).powi(2)) } else { bound }))
}

/// The point tier's S (module comment), from the luminous centre, and the bound of S over the cap of
/// stretched radius `beta` ([`point_candidate`]).
pub fn point_specular(q: &Query, vw: &View, mat: &Material, beta: f64) -> (f64, f64) {
    let dv = q.lum.position - q.p;
    let d2 = dv.length_squared();
    if !(d2 > 0.0) {
        return (0.0, 0.0);
    }
    let w = dv / d2.sqrt();
    if !(q.n.dot(w) > 0.0) {
        return (0.0, 0.0);
    }
    let wl = DVec3::new(w.dot(vw.t1), w.dot(vw.t2), w.dot(q.n));
    let wo = vw.minv * wl;
    let lo = wo.length();
    if !(lo > 0.0) {
        return (0.0, 0.0);
    }
    let h = (vw.vn + w).normalize_or_zero();
    let f = ggx::fresnel_schlick(mat.specular, vw.vn.dot(h).max(0.0));
    let k = vw.cell.norm * f * q.lum.intensity_towards(-w) / d2;
    // D(ω) and its bound over the cap: D_o at the cap's highest point, the Jacobian at its largest
    let dd = ltc::ltc_eval(&vw.minv, vw.det, wl);
    let up = ((wo.z / lo + beta.sin()).max(0.0)) / std::f64::consts::PI * vw.det / (lo * (1.0 - beta).max(0.05)).powi(3);
    (super::sanitize(k * dd), super::sanitize(k * up))
}

/// The full tier: `cubature+ltc`'s specular term with its mean luminance L̄ = E/P from `auto`'s own E
/// for this luminaire at `tol` ([`auto::eval_tol`]; P the clipped polygon's projected solid angle), taken
/// only where its fallback needs it.
pub fn full_specular(q: &Query, v: DVec3, mat: &Material, table: &LtcTable, tol: f64) -> f64 {
    cubature_ltc::specular_lazy(q, v, mat, table, cubature_ltc::DEFAULT, || cubature_ltc::mean_luminance_of(q, auto::eval_tol(q, tol)))
}

/// What [`luminance_scene`] found at one point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stats {
    pub specular: f64,
    pub point: usize,
    pub full: usize,
}

/// `auto+ltc` at one point of a surface of `mat` seen from `eye`, over luminaires with their dimming
/// (module comment, the budget): E by `auto` over the scene at `tol`; then each luminaire's S by the
/// point where its candidate's error e·dimming·S is within tol·L̂/√N, L̂ = ρE/π + Σ dimming·S over the
/// candidates (the pixel's luminance as far as the cheap terms tell), N the number of luminaires;
/// else by the full tier. Returns the luminance towards the eye (cd/m²) and the split.
pub fn luminance_scene(lums: &[(&Luminaire, f64)], point: DVec3, normal: DVec3, eye: DVec3, mat: &Material, table: &LtcTable, tol: f64) -> (f64, Stats) {
    let (e, _) = auto::illuminance_scene_tol(lums, point, normal, tol);
    let rho = if mat.albedo.is_finite() { mat.albedo.clamp(0.0, 1.0) } else { 0.0 };
    let diffuse = rho * super::sanitize(e) / std::f64::consts::PI;
    let mut st = Stats::default();
    let Some(vw) = view(super::geometry::unit_direction(normal).unwrap_or(DVec3::Z), eye - point, mat, table) else {
        return (diffuse, st);
    };
    if !(mat.specular > 0.0) || !point.is_finite() {
        return (diffuse, st);
    }
    let queries: Vec<Option<Query>> = lums.iter().map(|(l, _)| Query::new(l, point, normal)).collect();
    let cands: Vec<Option<(f64, f64)>> = queries.iter().map(|q| q.as_ref().and_then(|q| point_candidate(q, &vw, mat))).collect();
    let l_hat = diffuse + lums.iter().zip(&cands).map(|((_, dim), c)| c.map_or(0.0, |(s, _)| dim * s)).sum::<f64>();
    // (a candidate's error e·dimming·S — the second of its pair is already absolute)
    let allowance = tol * l_hat / (lums.len().max(1) as f64).sqrt();
    let mut spec = 0.0;
    for (((_, dim), q), c) in lums.iter().zip(&queries).zip(&cands) {
        let Some(q) = q else { continue };
        let s = match c {
            Some((s, err)) if dim * err <= allowance => {
                st.point += 1;
                *s
            }
            _ => {
                if q.clipped.is_empty() {
                    continue;
                }
                st.full += 1;
                full_specular(q, eye - point, mat, table, tol)
            }
        };
        spec += dim * super::sanitize(s);
    }
    st.specular = spec;
    (super::sanitize(diffuse + spec), st)
}
