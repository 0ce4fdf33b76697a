//! The paper's cubature (Luksch, Prost, Wimmer 2020): `cubature-eq9`, `cubature` (Eq. 10, the
//! default) and `cubature-dotout`.
//!
//! 1. Clip the polygon at p's tangent plane (Sutherland–Hodgman, [`geometry::clip_halfspace`]).
//! 2. Take the closest point of the light plane to p (the foot) and clamp it into the clipped polygon
//!    (inside / edge / vertex case): the point q where 1/r² and cos θ_in peak.
//! 3. Fan-triangulate the clipped polygon around q (n, n − 1 or n − 2 triangles, [`geometry::fan`]).
//! 4. Per triangle T with corners xᵢ (i = 1..3): solid angle Ω_T (Van Oosterom–Strackee,
//!    [`geometry::solid_angle`]), ωᵢ = (p − xᵢ)/rᵢ, Iᵢ = I(ωᵢ), cᵢ = max(|cos θ_out,i|, [`COS_OUT_MIN`]),
//!    Lᵢ = Iᵢ/(A·cᵢ), kᵢ = max(0, cos θ_in,i), and
//!    - Eq. 9:   E_T = Ω_T/3 · Σᵢ Lᵢ·kᵢ                    (per-corner product)
//!    - Eq. 10:  E_T = Ω_T · (Σᵢ Lᵢ/3) · (Σᵢ kᵢ/3)          (product of means)
//!    - dot-out: E_T = P_T · (Σᵢ Iᵢ) / (A·Σᵢ cᵢ)
//!      The luminance is the mean intensity over the mean |cos θ_out| (the 1/cos θ_out taken out of the
//!      corner mean: a corner seen at grazing, whose L = I/(A·cos θ_out) blows up while its share of the
//!      solid angle vanishes, no longer dominates the triangle — robust in the extreme near field). The
//!      cosine factor is the triangle's exact projected solid angle P_T = ∫_T cos θ_in dω (Lambert's edge
//!      sum, [`geometry::projected_solid_angle`]) instead of a corner mean of cos θ_in: any corner rule for
//!      cos θ_in fails where the light plane is nearly edge-on (a point just under the polygon, close to
//!      its edge, whose normal faces the edge: every corner has cos θ_in ≈ 0 while the triangle's
//!      interior spans the half-hemisphere in front of the normal). So dot-out is exact for a Lambertian
//!      luminaire (I ∝ cos θ_out makes ΣI/Σc exact) at any distance, and its near-field error comes only
//!      from the intensity varying over a triangle (a narrow beam seen from close by). The WGSL twin
//!      takes P_T = Ω_T·mean(kᵢ) for a triangle seen edge-on from near the light plane (every cᵢ ≤
//!      [`super::cubature_adaptive::EDGE_ON_COS`]) whose edge sum has cancelled to ≤
//!      [`super::cubature_adaptive::EDGE_CANCEL`] of its terms, which f32 cannot resolve (as
//!      `cubature-adaptive`'s twin does).
//! 5. E = Σ_T E_T.
//!
//! Exact in the limit of small triangles (far field); errors come from the luminance varying over a
//! large triangle in the near field. At grazing corners Eq. 9/10 can over-estimate by orders of magnitude
//! (their L has the 1/cos θ_out factor per corner); the light-plane guard keeps them finite (mod.rs).
use super::{COS_OUT_MIN, Query, geometry};

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Weighting {
    Eq9,
    Eq10,
    DotOut,
}

pub fn eval(q: &Query, w: Weighting) -> f64 {
    eval_with_weight(q, w).0
}

/// (E, G): the cubature's irradiance E = Σ_T G_T·L̄_T and its geometric weight G = Σ_T G_T, where
/// G_T is the triangle's factor without the luminance — Ω_T·(Σᵢ kᵢ/3) for Eq. 10, Ω_T/3·Σᵢ kᵢ for Eq. 9
/// (the same), the triangle's projected solid angle for dot-out. E/G is the cubature's mean luminance Σ L·G / Σ G, which
/// `cubature+ltc` multiplies with the LTC integral (Luksch et al. 2020, §5). For Eq. 9 the mean
/// luminance is weighted per corner, E/G all the same.
pub fn eval_with_weight(q: &Query, w: Weighting) -> (f64, f64) {
    if q.clipped.is_empty() {
        return (0.0, 0.0);
    }
    let mut g = 0.0;
    let lum = q.lum;
    let a_inv = 1.0 / lum.area_m2;
    let mut e = 0.0;
    for tri in geometry::fan(q.q, &q.clipped, lum.nadir) {
        let v = [tri[0] - q.p, tri[1] - q.p, tri[2] - q.p];
        let omega = geometry::solid_angle(v[0], v[1], v[2]);
        if !(omega > 0.0) {
            continue;
        }
        let mut i_ = [0.0; 3];
        let mut c_ = [0.0; 3];
        let mut k_ = [0.0; 3];
        for j in 0..3 {
            let r = v[j].length();
            if !(r > 0.0) {
                continue;
            }
            let d = v[j] / r; // from p towards the corner; the light leaves along −d
            i_[j] = lum.intensity_towards(-d);
            c_[j] = d.dot(lum.nadir).abs().max(COS_OUT_MIN);
            k_[j] = q.n.dot(d).max(0.0);
        }
        g += match w {
            Weighting::Eq9 | Weighting::Eq10 => omega * (k_[0] + k_[1] + k_[2]) / 3.0,
            Weighting::DotOut => geometry::projected_solid_angle(&v, q.n),
        };
        e += match w {
            Weighting::Eq9 => omega / 3.0 * (0..3).map(|j| i_[j] * a_inv / c_[j] * k_[j]).sum::<f64>(),
            Weighting::Eq10 => {
                let lm = (0..3).map(|j| i_[j] * a_inv / c_[j]).sum::<f64>() / 3.0;
                let km = (k_[0] + k_[1] + k_[2]) / 3.0;
                omega * lm * km
            }
            Weighting::DotOut => {
                let cs = c_[0] + c_[1] + c_[2];
                let proj = geometry::projected_solid_angle(&v, q.n);
                proj * (i_[0] + i_[1] + i_[2]) * a_inv / cs
            }
        };
    }
    (e, g)
}
