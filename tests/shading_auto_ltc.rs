//! `auto+ltc` (src/shading/auto_ltc.rs): its point tier against the full tier (`cubature+ltc`'s specular
//! term) where its error estimate admits it, its luminance against `cubature+ltc`'s, and no NaN.
mod common;
use common::*;
use glam::DVec3;
use polylight::luminaire::Luminaire;
use polylight::photometry::Photometry;
use polylight::shading::ggx::Material;
use polylight::shading::ltc::LtcTable;
use polylight::shading::{self, Method, Query, auto_ltc, cubature_ltc};
use std::sync::Arc;

/// Luminaires 2.7 m up: a Lambertian 0.6 m panel and the first real files.
fn luminaires() -> Vec<Luminaire> {
    let mut v = vec![lambert_lum(1000.0, 0.6, 0.6, DVec3::new(0.0, 0.0, 2.7))];
    for f in real_files().iter().step_by(7).take(6) {
        if let Ok(ph) = Photometry::load(f) {
            if let Ok(l) = Luminaire::new(Arc::new(ph), DVec3::new(0.0, 0.0, 2.7), DVec3::NEG_Z, DVec3::X, None, 16) {
                v.push(l);
            }
        }
    }
    v
}

/// Points on a floor and a wall, eyes and roughness from a fixed pseudo-random sequence.
fn cases(n: usize) -> Vec<(DVec3, DVec3, DVec3, f64)> {
    let mut rnd = xorshift(0x9e3779b97f4a7c15);
    (0..n)
        .map(|_| {
            let (p, nn) = if rnd() < 0.5 {
                (DVec3::new((rnd() - 0.5) * 12.0, (rnd() - 0.5) * 12.0, 0.0), DVec3::Z)
            } else {
                (DVec3::new(0.5 + rnd() * 5.0, (rnd() - 0.5) * 8.0, rnd() * 2.6), DVec3::NEG_X)
            };
            let eye = p + DVec3::new((rnd() - 0.5) * 8.0, (rnd() - 0.5) * 8.0, 0.2 + rnd() * 2.0);
            let r = [0.1, 0.2, 0.3, 0.5, 0.7, 0.9][(rnd() * 6.0) as usize];
            (p, nn, eye, r)
        })
        .collect()
}

/// Where the point tier's candidate exists with the cap above the LTC's horizon, its error against the
/// full tier is within its estimate (e_L + 2(β'² + (β'/z')²))·S in ≥ 95 % of the cases and within 3× it in all
/// (F₀ = 1, so Fresnel's variation adds nothing the estimate leaves out).
#[test]
fn the_point_tiers_error_is_within_its_estimate() {
    let t = LtcTable::builtin();
    let (mut n, mut within, mut worst) = (0usize, 0usize, 0.0f64);
    for lum in luminaires() {
        for (p, nn, eye, r) in cases(400) {
            let mat = Material { albedo: 0.5, roughness: r, specular: 1.0 };
            let Some(q) = Query::new(&lum, p, nn) else { continue };
            let Some(vw) = auto_ltc::view(q.n, eye - p, &mat, t) else { continue };
            let Some((s, a)) = auto_ltc::point_candidate(&q, &vw, &mat) else { continue };
            let c = lum.centroid() - q.p;
            let (beta, z) = auto_ltc::stretch(&vw, q.n, c.normalize(), polylight::shading::auto::circumradius(&lum), c.length());
            if !(z > beta.sin()) || !(s > 0.0) {
                continue;
            }
            let full = cubature_ltc::specular(&q, eye - p, &mat, t, cubature_ltc::DEFAULT);
            let err = (s - full).abs();
            n += 1;
            if err <= a {
                within += 1;
            }
            if err / a > 1.0 {
                eprintln!("  error / estimate {:.2}: S {s:.4e} full {full:.4e} beta' {beta:.3} z' {z:.3} roughness {r} k {:.2} p {p} eye {eye}", err / a, c.length() / lum.diameter());
            }
            worst = worst.max(err / a);
        }
    }
    eprintln!("point tier: {n} cases, {within} within the estimate, worst error / estimate {worst:.2}");
    assert!(n > 500, "only {n} cases");
    assert!(within as f64 >= 0.95 * n as f64, "{within} of {n} within the estimate");
    assert!(worst <= 3.0, "worst error / estimate {worst}");
}

/// `auto+ltc`'s luminance against `cubature+ltc`'s (same table, same lobe estimate where the full tier
/// is taken; `auto`'s E for the diffuse term and L̄): RMS relative difference ≤ 1.5 % over glossy
/// cases (F₀ 0.04, albedo 0.5) — its tolerance is 1 % — and both tiers used.
#[test]
fn auto_ltc_is_cubature_ltc_to_its_tolerance() {
    let t = LtcTable::builtin();
    let (mut se, mut s2) = (0.0, 0.0);
    let (mut pts, mut full) = (0, 0);
    for lum in luminaires() {
        for (p, nn, eye, r) in cases(150) {
            let mat = Material { albedo: 0.5, roughness: r, specular: 0.04 };
            let a = shading::luminance(Method::AutoLtc { tol_permille: 10 }, &lum, p, nn, eye, &mat);
            let b = shading::luminance(Method::CubatureLtc, &lum, p, nn, eye, &mat);
            let (_, st) = auto_ltc::luminance_scene(&[(&lum, 1.0)], p, nn, eye, &mat, t, 0.01);
            pts += st.point;
            full += st.full;
            se += (a - b).powi(2);
            s2 += b * b;
        }
    }
    let nrmse = (se / s2).sqrt();
    eprintln!("auto+ltc against cubature+ltc: luminance NRMSE {nrmse:.4}; {pts} by the point, {full} full");
    assert!(pts > 100 && full > 50, "both tiers: {pts} point, {full} full");
    assert!(nrmse <= 0.015, "NRMSE {nrmse}");
}

/// No NaN, Inf or negative: grazing views, roughness 0 and 1, the eye in the light plane or behind
/// the surface, points on the light plane.
#[test]
fn no_nan_in_adversarial_cases() {
    let pts = [
        (DVec3::new(0.0, 0.0, 0.0), DVec3::Z),
        (DVec3::new(0.1, 0.1, 2.7), DVec3::Z),
        (DVec3::new(0.1, 0.1, 2.7), DVec3::NEG_Z),
        (DVec3::new(1.0, 0.0, 2.7 - 1e-7), DVec3::X),
        (DVec3::new(0.0, 0.0, 2.6), DVec3::Z),
        (DVec3::new(3.0, 0.0, 0.0), DVec3::new(-1.0, 0.0, 1e-6)),
    ];
    let eyes = [DVec3::new(5.0, 0.0, 2.7), DVec3::new(0.0, 0.0, 10.0), DVec3::new(-4.0, 0.0, 1e-9), DVec3::new(0.0, 0.0, -3.0)];
    for lum in luminaires().iter().take(4) {
        for &(p, n) in &pts {
            for &eye in &eyes {
                for &r in &[0.0, 1e-4, 0.5, 1.0] {
                    for &f0 in &[0.0, 0.04, 1.0] {
                        let mat = Material { albedo: 0.5, roughness: r, specular: f0 };
                        for tol in [1, 100] {
                            let x = shading::luminance(Method::AutoLtc { tol_permille: tol }, lum, p, n, eye, &mat);
                            assert!(x.is_finite() && x >= 0.0, "{x} at p {p} n {n} eye {eye} r {r} f0 {f0}");
                        }
                    }
                }
            }
        }
    }
}
