//! The glossy CPU cases of `polylight bench` (issue 7, item 7): the near-field set seen by an eye on
//! glossy materials, and the luminance of `cubature+ltc` (and, for contrast, the diffuse-only ρE/π of
//! `cubature`) against the converged `specular-reference`.
//!
//! # The near-field glossy set
//! Every point (p, n) of the near-field set ([`super::sets::near_field_set`]: 2 cm to 1.5 m from the
//! luminous polygon, normals within 20° of facing it) is seen from the views of [`views`] — the
//! *mirror* view v_m = 2(n·w)n − w, w the unit direction from p to the polygon's closest point (the
//! reflection of the luminaire's nearest part lies in the peak of the GGX lobe), and views at
//! θ_v = 30°, 70° and 88° (grazing) from the normal in the plane of n and v_m, on v_m's side — for each
//! material of [`ROUGHNESS`] (perceptual roughness, GGX α = r², `shading::ggx`) with F₀ = [`F0`] and
//! albedo [`ALBEDO`]. The eye is 1 m from p along the view.
//!
//! Luminance towards the eye (cd/m², `shading::luminance`): L = ρE/π + the GGX specular term.
//! - `near-field-glossy`: L of `cubature+ltc`, ρE/π of `cubature` (no specular term: what a matte
//!   method misses), against `specular-reference` (ρ·E_reference/π + the converged MC specular term).
//! - `near-field-specular`: the specular term alone (albedo 0) of `cubature+ltc` against that of
//!   `specular-reference` — the error of the LTC × mean-luminance approximation itself.
use super::sets::{self, Errors};
use crate::luminaire::Luminaire;
use crate::shading::{self, Method, Query, ggx::Material, reference, specular_reference};
use glam::DVec3;
use std::f64::consts::PI;
use std::time::Instant;

/// Perceptual roughness of the glossy materials.
pub const ROUGHNESS: [f64; 3] = [0.1, 0.3, 0.6];
/// Schlick's F₀ of the glossy materials (a dielectric: floor paint, lacquered desk).
pub const F0: f64 = 0.04;
/// Diffuse albedo of the glossy materials.
pub const ALBEDO: f64 = 0.5;
/// The views' names: the mirror view, then θ_v from the normal ([`VIEW_DEG`]).
pub const VIEW_NAMES: [&str; 4] = ["mirror", "30°", "70°", "88°"];
/// Polar angles (degrees from the normal) of the views after the mirror view.
pub const VIEW_DEG: [f64; 3] = [30.0, 70.0, 88.0];

/// One luminance evaluation of the set: point, normal, eye, view index (into [`VIEW_NAMES`]),
/// roughness index (into [`ROUGHNESS`]).
#[derive(Clone, Copy, Debug)]
pub struct Item {
    pub p: DVec3,
    pub n: DVec3,
    pub eye: DVec3,
    pub view: usize,
    pub rough: usize,
}

impl Item {
    pub fn material(&self) -> Material {
        Material { albedo: ALBEDO, roughness: ROUGHNESS[self.rough], specular: F0 }
    }
}

/// The unit views from p (module comment): the mirror view of the direction to the polygon's
/// closest point, then θ_v = 30°, 70°, 88° on its side (view indices 0..4).
pub fn views(lum: &Luminaire, p: DVec3, n: DVec3) -> Vec<DVec3> {
    let n = n.normalize_or(DVec3::Z);
    let (c, d) = sets::closest_on_polygon(lum, p);
    let w = if d > 0.0 { (c - p) / d } else { n };
    let cw = n.dot(w);
    let vm = if cw > 0.0 { (n * (2.0 * cw) - w).normalize_or(n) } else { n };
    // the azimuth of the mirror view in the tangent plane (any tangent when v_m = n)
    let t = vm - n * n.dot(vm);
    let a = if t.length() > 1e-9 { t.normalize() } else { n.any_orthonormal_pair().0 };
    let mut out = vec![vm];
    for deg in VIEW_DEG {
        let th = deg.to_radians();
        out.push((n * th.cos() + a * th.sin()).normalize());
    }
    out
}

/// The items of the set for the near-field points `pts`: every view × roughness; `--quick` keeps the
/// mirror and the grazing view.
pub fn items(lum: &Luminaire, pts: &[(DVec3, DVec3)], quick: bool) -> Vec<Item> {
    let mut out = Vec::new();
    for (p, n) in pts {
        for (vi, v) in views(lum, *p, *n).into_iter().enumerate() {
            if quick && vi != 0 && vi != VIEW_NAMES.len() - 1 {
                continue;
            }
            for ri in 0..ROUGHNESS.len() {
                out.push(Item { p: *p, n: *n, eye: *p + v, view: vi, rough: ri });
            }
        }
    }
    out
}

/// The values of every method at every item and each method's seconds per pass over the items.
pub struct Out {
    /// `specular-reference`: ρ·E_reference/π + specular, and the specular term alone.
    pub ref_total: Vec<f64>,
    pub ref_spec: Vec<f64>,
    /// `cubature+ltc`: L, and its specular term alone (albedo 0).
    pub ltc_total: Vec<f64>,
    pub ltc_spec: Vec<f64>,
    /// `auto+ltc`: L, and its specular term alone (albedo 0).
    pub alt_total: Vec<f64>,
    pub alt_spec: Vec<f64>,
    /// `cubature`: ρE/π.
    pub cub_total: Vec<f64>,
    /// `cubature-adaptive`: ρE/π (the diffuse term `cubature+ltc` now uses, without its specular).
    pub ada_total: Vec<f64>,
    pub t_ref: f64,
    pub t_ltc: f64,
    pub t_ltc_spec: f64,
    pub t_alt: f64,
    pub t_alt_spec: f64,
    pub t_cub: f64,
    pub t_ada: f64,
}

/// Evaluates `f` at every item, repeated until ≥ `min_s` seconds; (values, seconds per pass).
fn timed(items: &[Item], min_s: f64, f: &dyn Fn(&Item) -> f64) -> (Vec<f64>, f64) {
    let t0 = Instant::now();
    let mut reps = 0u32;
    loop {
        let v: Vec<f64> = items.iter().map(f).collect();
        reps += 1;
        let t = t0.elapsed().as_secs_f64();
        if t >= min_s || reps >= 1000 {
            return (v, t / reps as f64);
        }
    }
}

/// The converged luminance of `specular-reference` at a point seen from `eye`, with `strata`² samples
/// per MC set: (ρ·E_reference/π + specular, specular) — as `shading::luminance` with `strata` =
/// `specular_reference::STRATA`.
pub fn reference_luminance(lum: &Luminaire, p: DVec3, n: DVec3, eye: DVec3, mat: &Material, strata: usize) -> (f64, f64) {
    let Some(q) = Query::new(lum, p, n) else { return (0.0, 0.0) };
    let s = shading::sanitize(specular_reference::specular(&q, eye - p, mat, strata));
    let e = shading::sanitize(reference::eval(&q));
    let rho = if mat.albedo.is_finite() { mat.albedo.clamp(0.0, 1.0) } else { 0.0 };
    (shading::sanitize(rho * e / PI + s), s)
}

/// Every method at every item (module comment); the reference with `strata`² samples per set (one
/// timed pass), the others timed until ≥ `min_s` seconds.
pub fn evaluate(lum: &Luminaire, items: &[Item], strata: usize, min_s: f64) -> Out {
    let t0 = Instant::now();
    let refs: Vec<(f64, f64)> = items.iter().map(|it| reference_luminance(lum, it.p, it.n, it.eye, &it.material(), strata)).collect();
    let t_ref = t0.elapsed().as_secs_f64();
    let (ltc_total, t_ltc) = timed(items, min_s, &|it| shading::luminance(Method::CubatureLtc, lum, it.p, it.n, it.eye, &it.material()));
    let (ltc_spec, t_ltc_spec) = timed(items, min_s, &|it| {
        let m = Material { albedo: 0.0, ..it.material() };
        shading::luminance(Method::CubatureLtc, lum, it.p, it.n, it.eye, &m)
    });
    let alt = Method::AutoLtc { tol_permille: crate::shading::auto::DEFAULT_PERMILLE };
    let (alt_total, t_alt) = timed(items, min_s, &|it| shading::luminance(alt, lum, it.p, it.n, it.eye, &it.material()));
    let (alt_spec, t_alt_spec) = timed(items, min_s, &|it| {
        let m = Material { albedo: 0.0, ..it.material() };
        shading::luminance(alt, lum, it.p, it.n, it.eye, &m)
    });
    let (cub_total, t_cub) = timed(items, min_s, &|it| shading::luminance(Method::Cubature, lum, it.p, it.n, it.eye, &it.material()));
    let ada = Method::CubatureAdaptive { levels: crate::shading::cubature_adaptive::DEFAULT_LEVELS };
    let (ada_total, t_ada) = timed(items, min_s, &|it| shading::luminance(ada, lum, it.p, it.n, it.eye, &it.material()));
    Out { ref_total: refs.iter().map(|r| r.0).collect(), ref_spec: refs.iter().map(|r| r.1).collect(), ltc_total, ltc_spec, alt_total, alt_spec, cub_total, ada_total, t_ref, t_ltc, t_ltc_spec, t_alt, t_alt_spec, t_cub, t_ada }
}

/// The errors of one roughness and view: (roughness index, view index, `cubature+ltc` specular term,
/// `cubature+ltc` L, `cubature` ρE/π), each against the reference's.
pub type Split = (usize, usize, Errors, Errors, Errors);

/// The errors of one luminaire's set split by roughness and view ([`Split`]).
pub fn breakdown(items: &[Item], o: &Out) -> Vec<Split> {
    let mut out = Vec::new();
    for ri in 0..ROUGHNESS.len() {
        for vi in 0..VIEW_NAMES.len() {
            let idx: Vec<usize> = (0..items.len()).filter(|&k| items[k].rough == ri && items[k].view == vi).collect();
            if idx.is_empty() {
                continue;
            }
            let pick = |v: &[f64]| idx.iter().map(|&k| v[k]).collect::<Vec<f64>>();
            let (rs, rt) = (pick(&o.ref_spec), pick(&o.ref_total));
            out.push((ri, vi, sets::errors(&pick(&o.ltc_spec), &rs), sets::errors(&pick(&o.ltc_total), &rt), sets::errors(&pick(&o.cub_total), &rt)));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::photometry::Photometry;
    use std::sync::Arc;

    #[test]
    fn views_are_unit_above_the_surface_and_at_their_angles() {
        let ph = Arc::new(Photometry::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/defined.ies"))).unwrap());
        let lum = sets::posed(&ph);
        for (p, n) in sets::near_field_set(&lum, 20, 7) {
            let vs = views(&lum, p, n);
            assert_eq!(vs.len(), VIEW_NAMES.len());
            let n = n.normalize();
            // the mirror view: the same angle to the normal as the direction to the closest point
            let (c, d) = sets::closest_on_polygon(&lum, p);
            let w = (c - p) / d;
            assert!((vs[0].dot(n) - w.dot(n)).abs() < 1e-9, "{:?} {:?}", vs[0], w);
            assert!((vs[0] + w).cross(n).length() < 1e-9, "mirror view not in the plane of n and w");
            for (k, deg) in VIEW_DEG.iter().enumerate() {
                let v = vs[k + 1];
                assert!((v.length() - 1.0).abs() < 1e-12);
                assert!((v.dot(n).acos().to_degrees() - deg).abs() < 1e-6);
                // on the mirror view's side
                assert!((v - n * v.dot(n)).dot(vs[0] - n * vs[0].dot(n)) >= 0.0);
            }
        }
    }
}
