//! `cubature-adaptive` (issue 6): exact for a Lambertian emitter at any distance (exact projected
//! solid angle × constant luminance), and on the near-field set of real files well below the
//! paper's cubature in NRMSE (the bench measures all files; this guards the method against
//! regressions on three of them).
use polylight::bench::sets;
use polylight::photometry::Photometry;
use polylight::shading::{self, Method};
use std::sync::Arc;

#[test]
fn exact_for_a_lambertian_emitter_in_the_near_field() {
    let lum = sets::posed(&Arc::new(Photometry::lambertian(1000.0, 0.6, 0.3)));
    let pts = sets::near_field_set(&lum, 60, 11);
    assert_eq!(pts.len(), 60);
    let mut worst: f64 = 0.0;
    for (p, n) in &pts {
        let lam = shading::illuminance(Method::Lambert, &lum, *p, *n);
        for levels in 0..=2 {
            let e = shading::illuminance(Method::CubatureAdaptive { levels }, &lum, *p, *n);
            if lam > 0.0 {
                worst = worst.max((e - lam).abs() / lam);
            } else {
                assert_eq!(e, 0.0);
            }
        }
    }
    eprintln!("cubature-adaptive vs lambert, Lambertian near field: worst {worst:.2e}");
    // the table's own interpolation (0.25° steps) is the only difference
    assert!(worst < 1e-4, "{worst}");
}

#[test]
fn exact_for_a_lambertian_32_gon_more_fan_triangles_than_candidates() {
    // A 32-gon: its fan has more triangles than the candidate list holds (MAX_ACTIVE), so the fan
    // itself makes candidates final (step 3); every one of them must still count.
    use glam::DVec3;
    let ph = Arc::new(Photometry::lambertian(1000.0, 0.6, 0.6));
    let poly: Vec<DVec3> = (0..32).map(|i| {
        let a = -(i as f64) / 32.0 * std::f64::consts::TAU;
        DVec3::new(0.3 * a.cos(), 0.3 * a.sin(), 3.0)
    }).collect();
    let lum = polylight::luminaire::Luminaire::new(ph, DVec3::new(0.0, 0.0, 3.0), DVec3::NEG_Z, DVec3::X, Some(poly), 16).unwrap();
    assert_eq!(lum.polygon.len(), 32);
    assert!(lum.polygon.len() > shading::cubature_adaptive::MAX_ACTIVE);
    let mut worst: f64 = 0.0;
    for (p, n) in sets::near_field_set(&lum, 40, 3) {
        let lam = shading::illuminance(Method::Lambert, &lum, p, n);
        for levels in 0..=2 {
            let e = shading::illuminance(Method::CubatureAdaptive { levels }, &lum, p, n);
            if lam > 0.0 {
                worst = worst.max((e - lam).abs() / lam);
            }
        }
    }
    eprintln!("32-gon: worst {worst:.2e}");
    assert!(worst < 1e-4, "{worst}");
}

#[test]
fn near_field_nrmse_well_below_cubature() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let files = ["eulumdat-luminance_sample_01.ldt", "eulumdat-luminance_sample_06.ldt", "tight_focused.ies"];
    let (mut sum_c, mut sum_a, mut sum_a2) = (0.0, 0.0, 0.0);
    for f in files {
        let ph = Arc::new(Photometry::load(&root.join("tests/data").join(f)).expect(f));
        let lum = sets::posed(&ph);
        let pts = sets::near_field_set(&lum, 16, 5);
        let refs: Vec<f64> = pts.iter().map(|(p, n)| shading::illuminance(Method::Reference, &lum, *p, *n)).collect();
        let ev = |m: Method| -> f64 { sets::errors(&pts.iter().map(|(p, n)| shading::illuminance(m, &lum, *p, *n)).collect::<Vec<_>>(), &refs).nrmse };
        let (c, a, a2) = (ev(Method::Cubature), ev(Method::CubatureAdaptive { levels: 1 }), ev(Method::CubatureAdaptive { levels: 2 }));
        eprintln!("{f}: NRMSE cubature {c:.3}, cubature-adaptive {a:.3}, :2 {a2:.3}");
        assert!(a < c && a2 < c, "{f}: cubature-adaptive {a} / :2 {a2} not below cubature {c}");
        sum_c += c;
        sum_a += a;
        sum_a2 += a2;
    }
    // (the goals — half of cubature's mean NRMSE over all 57 luminaires at one extra lookup per fan
    // triangle, a quarter at two — are measured by examples/adaptive_tune.rs and the bench: 0.26× and
    // 0.11×; on these three files with 16 points tight_focused.ies dominates: 0.66× and 0.27×)
    assert!(sum_a <= 0.75 * sum_c, "cubature-adaptive {sum_a} vs cubature {sum_c}");
    assert!(sum_a2 <= 0.4 * sum_c, "cubature-adaptive:2 {sum_a2} vs cubature {sum_c}");
    assert!(sum_a2 <= sum_a * 1.05, "two levels {sum_a2} worse than one {sum_a}");
}

#[test]
fn level_zero_is_dotout_and_the_budget_bounds_the_lookups() {
    use polylight::shading::{Query, cubature_adaptive};
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut split_seen = false;
    for f in ["tight_focused.ies", "eulumdat-luminance_sample_06.ldt"] {
        let ph = Arc::new(Photometry::load(&root.join("tests/data").join(f)).expect(f));
        let lum = sets::posed(&ph);
        for (p, n) in sets::near_field_set(&lum, 24, 9) {
            // level 0 with the luminance model alone (no intensity-linear final triangles) is dot-out
            let d = shading::illuminance(Method::CubatureDotout, &lum, p, n);
            let q = Query::new(&lum, p, n).unwrap();
            let (a0, _) = cubature_adaptive::eval_model(&q, 0, cubature_adaptive::SPLIT_CONTRAST, cubature_adaptive::SPLIT_REL_TOL, cubature_adaptive::SPLIT_SPAN, cubature_adaptive::Model::Luminance, 0.0);
            assert!((a0 - d).abs() <= 1e-9 * d.abs().max(1e-300), "{f}: level 0 {a0} vs dot-out {d}");
            let (_, l0) = cubature_adaptive::eval_with(&q, 0);
            // level 0: one lookup per node of the fan (q and the clipped vertices)
            assert!(l0 as usize <= q.clipped.len() + 1, "{f}: {l0} lookups for {} nodes", q.clipped.len() + 1);
            let tris = polylight::shading::geometry::fan(q.q, &q.clipped, lum.nadir).len() as u32;
            for levels in 1..=cubature_adaptive::MAX_LEVELS {
                let (e, l) = cubature_adaptive::eval_with(&q, levels);
                assert!(e.is_finite() && e >= 0.0);
                assert!(l >= l0 && l <= l0 + levels * tris, "{f}: level {levels}: {l} lookups, base {l0}, {tris} triangles");
                split_seen |= l > l0;
            }
        }
    }
    assert!(split_seen, "no point was refined");
}

#[test]
fn work_plane_eavg_within_one_percent_where_cubature_misses_it() {
    // the bench's work plane (the luminaire 2 m above a 4 m × 4 m plane, 9 × 9 points); cubature
    // misses these four by 1.7–2.9 % (docs/benchmarks.md)
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    for f in ["tight_focused.ies", "eulumdat-luminance_sample_06.ldt", "eulumdat-analysis_sample_20.ldt", "pear.ies"] {
        let ph = Arc::new(Photometry::load(&root.join("tests/data").join(f)).expect(f));
        let (lum, pts) = polylight::bench::run::work_plane(&ph, 9);
        let sum = |m: Method| -> f64 { pts.iter().map(|(p, n)| shading::illuminance(m, &lum, *p, *n)).sum() };
        let r = sum(Method::Reference);
        let (c, a) = (sum(Method::Cubature), sum(Method::CubatureAdaptive { levels: 1 }));
        let (ec, ea) = ((c - r).abs() / r, (a - r).abs() / r);
        eprintln!("{f}: work-plane Eavg error cubature {:.2} %, cubature-adaptive {:.2} %", 100.0 * ec, 100.0 * ea);
        assert!(ea <= 0.01, "{f}: cubature-adaptive Eavg off by {:.2} %", 100.0 * ea);
    }
}

/// A luminaire of constant intensity (isotropic below its plane) with a 2 m × 1 m opening.
fn constant_intensity() -> Photometry {
    let ies = "IESNA:LM-63-2002\n[TEST] constant intensity\nTILT=NONE\n1 -1 1 3 1 1 2 2 1 0\n1 1 0\n0 45 90\n0\n500 500 500\n";
    Photometry::parse(ies.as_bytes()).expect("constant-intensity IES")
}

#[test]
fn intensity_linear_model_for_a_constant_intensity() {
    // For constant I the luminance I/(A·cos θ_out) grows towards grazing, and the luminance model
    // P_T·ΣI/(AΣc) underrates every triangle (Jensen); the intensity-linear model takes
    // α = I/A, β = 0, so with the exact kernel G_T (Model::LinearExact) it is exact wherever the
    // corners' cos θ_out spread (step 4), and the edge-midpoint rule (the default) comes close.
    use polylight::shading::{Query, cubature_adaptive as ca};
    let lum = sets::posed(&Arc::new(constant_intensity()));
    let pts = sets::near_field_set(&lum, 48, 3);
    let (mut se, mut sl, mut sx, mut sr) = (0.0, 0.0, 0.0, 0.0);
    for (p, n) in &pts {
        let r = shading::illuminance(Method::Reference, &lum, *p, *n);
        let q = Query::new(&lum, *p, *n).unwrap();
        let ev = |m: ca::Model| ca::eval_model(&q, 2, ca::SPLIT_CONTRAST, ca::SPLIT_REL_TOL, ca::SPLIT_SPAN, m, ca::LINEAR_MIN_COS).0;
        let (lin, lum_model, exact) = (ev(ca::Model::Linear), ev(ca::Model::Luminance), ev(ca::Model::LinearExact));
        assert!(lin.is_finite() && lin >= 0.0 && exact.is_finite() && exact >= 0.0);
        se += (lin - r).powi(2);
        sl += (lum_model - r).powi(2);
        sx += (exact - r).powi(2);
        sr += r * r;
    }
    let (e_lin, e_lum, e_exact) = ((se / sr).sqrt(), (sl / sr).sqrt(), (sx / sr).sqrt());
    eprintln!("constant intensity, near field, level 2: NRMSE linear {e_lin:.4}, luminance model {e_lum:.4}, exact kernel {e_exact:.2e}");
    assert!(e_exact < 0.01, "exact kernel {e_exact}");
    assert!(e_lin < 0.5 * e_lum, "linear {e_lin} vs luminance model {e_lum}");
}

#[test]
fn default_keeps_the_work_plane_eavg_within_one_percent() {
    // synthetic_metres.ies (4 m × 2 m, I from 1000 to 1090 cd: L ∝ 1/cos θ_out) missed it by 5.7 %
    // before the intensity-linear model; rtappl_LINETIK-S (1 m × 13 mm, in ../shared) by 1.6 % at one
    // level
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = vec![root.join("tests/data/synthetic_metres.ies")];
    let linetik = root.join("../shared/photometry/rtappl_LINETIK-S_42184482.LDT");
    if linetik.is_file() {
        files.push(linetik);
    } else {
        eprintln!("NOTE: ../shared/photometry absent: rtappl_LINETIK-S_42184482.LDT not checked");
    }
    for f in files {
        let ph = Arc::new(Photometry::load(&f).expect("file"));
        let (lum, pts) = polylight::bench::run::work_plane(&ph, 9);
        let sum = |m: Method| -> f64 { pts.iter().map(|(p, n)| shading::illuminance(m, &lum, *p, *n)).sum() };
        let r = sum(Method::Reference);
        let a = sum(Method::parse("cubature-adaptive").unwrap());
        let e = (a - r).abs() / r;
        eprintln!("{}: work-plane Eavg error of cubature-adaptive {:.2} %", f.display(), 100.0 * e);
        assert!(e <= 0.01, "{}: cubature-adaptive Eavg off by {:.2} %", f.display(), 100.0 * e);
    }
}

#[test]
fn light_plane_stays_bounded() {
    // Points on and within 1 mm of the light plane, normals facing it, in it and past it (the bench's
    // light-plane set): the outer corners of the fan lie on the plane's horizon, where 1/cos θ_out is
    // singular — the intensity-linear model must leave those triangles to the luminance model
    // (LINEAR_MIN_COS). Without that floor the bench's mean NRMSE here was 1361 (dot-out: 5.0).
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut phs = vec![("constant intensity".to_string(), Arc::new(constant_intensity()))];
    for f in ["synthetic_metres.ies", "eulumdat-luminance_sample_06.ldt", "bollard.ies"] {
        phs.push((f.to_string(), Arc::new(Photometry::load(&root.join("tests/data").join(f)).expect(f))));
    }
    for (name, ph) in phs {
        let lum = sets::posed(&ph);
        let pts = sets::light_plane_set(&lum);
        let refs: Vec<f64> = pts.iter().map(|(p, n)| shading::illuminance(Method::Reference, &lum, *p, *n)).collect();
        let ev = |m: Method| -> f64 {
            let v: Vec<f64> = pts.iter().map(|(p, n)| shading::illuminance(m, &lum, *p, *n)).collect();
            assert!(v.iter().all(|x| x.is_finite() && *x >= 0.0), "{name}: {} not finite / negative", m.label());
            sets::errors(&v, &refs).nrmse
        };
        let (d, a) = (ev(Method::CubatureDotout), ev(Method::parse("cubature-adaptive").unwrap()));
        eprintln!("{name}: light-plane NRMSE dot-out {d:.3}, cubature-adaptive {a:.3}");
        assert!(a <= 1.5 * d + 0.05, "{name}: cubature-adaptive {a} against dot-out {d} on the light plane");
    }
}
