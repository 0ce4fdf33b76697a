//! Issue 7: the LTC fit, `cubature+ltc` against `specular-reference`, robustness, and `shade`'s
//! `eye`/`material`. Numbers of the fit (public/ltc/ggx.bin, `polylight fit-ltc`): L¹ error
//! ∫|f̂ − D| mean 0.121 over all 64×64 cells, max 0.154 for cos θ_v ≥ 0.76, 0.272 for cos θ_v ≥ 0.51,
//! 0.90 at the grazing column (cos θ_v = 0.001).
mod common;
use common::*;
use glam::DVec3;
use polylight::luminaire::Luminaire;
use polylight::photometry::Photometry;
use polylight::shading::ggx::{self, Material};
use polylight::shading::ltc::{self, LtcTable};
use polylight::shading::{self, Method, Query, cubature_ltc, specular_reference};
use std::sync::Arc;

fn panel() -> Luminaire {
    lambert_lum(1000.0, 0.6, 0.6, DVec3::new(0.0, 0.0, 2.5))
}

#[test]
fn table_fit_error_is_bounded_and_stated() {
    let t = LtcTable::builtin();
    let n = t.n_theta;
    let mut mean = 0.0;
    for j in 0..t.n_rough {
        for i in 0..n {
            let c = t.cell(i, j);
            mean += c.err_l1;
            assert!(c.err_l1 >= 0.0 && c.err_l1 <= 1.0, "cell {i},{j}: {}", c.err_l1);
            assert!(c.norm > 0.0 && c.norm <= 1.0 + 1e-3 && c.fresnel >= 0.0 && c.fresnel <= c.norm, "cell {i},{j}: {c:?}");
            let cos_v = ltc::column_cos(i, n);
            if cos_v >= 0.75 {
                assert!(c.err_l1 <= 0.16, "cell {i},{j} (cos {cos_v}): L1 {}", c.err_l1);
            } else if cos_v >= 0.5 {
                assert!(c.err_l1 <= 0.28, "cell {i},{j} (cos {cos_v}): L1 {}", c.err_l1);
            }
        }
    }
    mean /= (n * t.n_rough) as f64;
    assert!(mean < 0.125, "mean L1 {mean}");
}

/// The table's magnitude equals an independent integration of the BRDF over the sphere (midpoint rule
/// in (cos θ, φ)), at a few cells.
#[test]
fn table_norm_matches_direct_integration() {
    let t = LtcTable::builtin();
    for &(i, j) in &[(0usize, 63usize), (20, 40), (40, 30), (50, 63)] {
        let cos_v = ltc::column_cos(i, 64);
        let alpha = ggx::alpha_from_roughness(ltc::row_roughness(j, 64));
        let v = DVec3::new((1.0 - cos_v * cos_v).sqrt(), 0.0, cos_v);
        let (nt, np) = (600, 300);
        let mut s = 0.0;
        for a in 0..nt {
            let ct = (a as f64 + 0.5) / nt as f64;
            let st = (1.0 - ct * ct).sqrt();
            for b in 0..np {
                let ph = std::f64::consts::PI * (b as f64 + 0.5) / np as f64;
                s += ggx::eval(alpha, v, DVec3::new(st * ph.cos(), st * ph.sin(), ct)).f_cos;
            }
        }
        s *= 2.0 * std::f64::consts::PI / (nt * np) as f64;
        let c = t.cell(i, j);
        assert!((c.norm - s).abs() < 5e-3 * s.max(0.1), "cell {i},{j}: table {} vs direct {s}", c.norm);
    }
}

/// Re-running the first cells of the fit's sweep (the roughest row from normal incidence, starting
/// at M = I, each from the previous solution — what `fit-ltc --size 64` does first) reproduces the
/// committed table's cells to f32 precision: the table is our code's deterministic output.
#[test]
fn fit_reproduces_committed_cells() {
    let t = LtcTable::builtin();
    let alpha = ggx::alpha_from_roughness(1.0);
    let mut p = [1.0, 1.0, 0.0];
    for i in 0..3 {
        let (cell, np) = ltc::fit_cell(alpha, ltc::column_cos(i, 64), p, t.samples as usize);
        p = np;
        let want = t.cell(i, 63);
        for k in 0..4 {
            assert!((cell.minv[k] - want.minv[k]).abs() <= 1e-6 * want.minv[k].abs().max(1.0), "cell {i}: {cell:?} vs {want:?}");
        }
        assert!((cell.norm - want.norm).abs() < 1e-6 && (cell.err_l1 - want.err_l1).abs() < 1e-6);
    }
}

/// `polylight fit-ltc` writes a valid table, and the same bytes twice.
#[test]
fn fit_ltc_cli_is_deterministic() {
    let dir = std::env::temp_dir().join(format!("polylight-fit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut outs = Vec::new();
    for k in 0..2 {
        let out = dir.join(format!("t{k}.bin"));
        let st = std::process::Command::new(env!("CARGO_BIN_EXE_polylight"))
            .args(["fit-ltc", "--size", "4", "--samples", "6", "--out", out.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
        outs.push(std::fs::read(&out).unwrap());
    }
    assert_eq!(outs[0], outs[1]);
    let t = LtcTable::from_bytes(&outs[0]).unwrap();
    assert_eq!((t.n_theta, t.n_rough, t.samples), (4, 4, 6));
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_polylight")).args(["fit-ltc", "--size", "x"]).output().unwrap();
    assert!(!bad.status.success() && String::from_utf8_lossy(&bad.stderr).contains("--size"));
    let _ = std::fs::remove_dir_all(&dir);
}

fn cases() -> Vec<(f64, DVec3, DVec3)> {
    let mut v = Vec::new();
    for &r in &[0.15, 0.3, 0.5, 0.8] {
        for &px in &[0.0, 0.8, 2.0] {
            for &(ex, ez) in &[(-3.0, 1.0), (-0.8, 2.0), (1.5, 2.5), (3.0, 0.6)] {
                v.push((r, DVec3::new(px, 0.2, 0.0), DVec3::new(ex, -0.3, ez)));
            }
        }
    }
    v
}

/// For a uniform (Lambertian) emitter L̄ is exact, so with F = 1 (F₀ = 1) the LTC's only error is the
/// fit's: |LTC − exact| ≤ L̄·norm·∫|f̂ − D| (the L¹ error of the cell; + 2 % for the table's bilinear
/// interpolation and the reference's noise). Also the NRMSE over the cases (measured 0.086 on the 360
/// cases of examples/ltc_compare.rs).
#[test]
fn lambertian_ltc_agrees_with_reference_within_fit_error() {
    let lum = panel();
    let t = LtcTable::builtin();
    let (mut se, mut s2) = (0.0, 0.0);
    for (r, p, eye) in cases() {
        let mat = Material { albedo: 0.5, roughness: r, specular: 1.0 };
        let q = Query::new(&lum, p, DVec3::Z).unwrap();
        let v = eye - p;
        let sref = specular_reference::specular(&q, v, &mat, 64);
        let sl = cubature_ltc::specular(&q, v, &mat, t, cubature_ltc::DEFAULT);
        let (lbar, _) = cubature_ltc::mean_luminance(&q);
        assert!((lbar - 1000.0 / 0.36).abs() < 1e-4 * lbar, "L̄ {lbar}");
        let c = t.lookup(v.normalize().z, r);
        let bound = lbar * c.norm * (c.err_l1 + 0.02) + 0.02 * sref;
        assert!((sl - sref).abs() <= bound, "r {r} p {p} eye {eye}: ltc {sl} ref {sref} bound {bound}");
        se += (sl - sref).powi(2);
        s2 += sref * sref;
    }
    let nrmse = (se / s2).sqrt();
    eprintln!("Lambertian panel, F0 = 1: specular NRMSE {nrmse:.4}");
    assert!(nrmse < 0.12, "NRMSE {nrmse}");
}

/// The reference is converged: doubling the strata changes it by < 1 % where the highlight is, and a
/// Lambertian emitter covering the whole sky gives L·∫ f cos dω (the table's independent magnitude).
#[test]
fn specular_reference_converges() {
    let lum = panel();
    let mat = Material { albedo: 0.5, roughness: 0.3, specular: 0.04 };
    for (p, eye) in [(DVec3::new(0.5, 0.2, 0.0), DVec3::new(-1.0, 0.0, 1.5)), (DVec3::new(0.0, 0.0, 0.0), DVec3::new(0.3, 0.2, 3.0))] {
        let q = Query::new(&lum, p, DVec3::Z).unwrap();
        let a = specular_reference::specular(&q, eye - p, &mat, 64);
        let b = specular_reference::specular(&q, eye - p, &mat, 128);
        assert!(a > 0.0 && (a - b).abs() < 0.01 * b, "{a} vs {b}");
    }
    // A 2 km Lambertian ceiling 1 m above: the whole upper hemisphere at L = I0/A.
    let sky = lambert_lum(1e9, 2000.0, 2000.0, DVec3::new(0.0, 0.0, 1.0));
    let t = LtcTable::builtin();
    for &(r, cos_v) in &[(0.3, 0.9), (0.6, 0.5), (1.0, 0.95)] {
        let mat = Material { albedo: 0.0, roughness: r, specular: 1.0 };
        let v = DVec3::new((1.0f64 - cos_v * cos_v).sqrt(), 0.0, cos_v);
        let q = Query::new(&sky, DVec3::ZERO, DVec3::Z).unwrap();
        let l = 1e9 / (2000.0 * 2000.0);
        let want = l * t.lookup(cos_v, r).norm;
        let got = specular_reference::specular(&q, v, &mat, 64);
        assert!((got - want).abs() < 0.01 * want, "r {r} cos {cos_v}: {got} vs {want}");
        let ltc = cubature_ltc::specular(&q, v, &mat, t, cubature_ltc::DEFAULT);
        // The LTC's mass below the horizon is lost: within the cell's L¹ error.
        assert!((ltc - want).abs() <= want * (t.lookup(cos_v, r).err_l1 + 0.01), "LTC {ltc} vs {want}");
    }
}

/// Real files (albedo 0.5, F₀ 0.04): the specular part of cubature+ltc is within 15 % of the reference's
/// total luminance (the diffuse part's error is the cubature's, issue 3), and within a factor 2 of the
/// reference's specular part where that matters (≥ 5 % of the total).
#[test]
fn real_files_error_is_bounded() {
    let files = real_files();
    assert!(!files.is_empty());
    let mut worst: f64 = 0.0;
    for f in &files {
        let ph = match Photometry::load(f) {
            Ok(p) => Arc::new(p),
            Err(_) => continue,
        };
        let Ok(lum) = Luminaire::new(ph, DVec3::new(0.0, 0.0, 2.5), DVec3::NEG_Z, DVec3::X, None, 16) else { continue };
        for (k, (r, p, eye)) in cases().into_iter().enumerate() {
            if k % 4 != 0 {
                continue;
            }
            let mat = Material { albedo: 0.5, roughness: r, specular: 0.04 };
            let q = Query::new(&lum, p, DVec3::Z).unwrap();
            let e_cub = shading::illuminance(Method::Cubature, &lum, p, DVec3::Z);
            let spec_ref = specular_reference::specular(&q, eye - p, &mat, 40);
            // The total of the reference, with the cubature's E for speed (its diffuse part only scales the bound).
            let l = [0.0, 0.5 * e_cub / std::f64::consts::PI + spec_ref];
            let spec_ltc = cubature_ltc::specular(&q, eye - p, &mat, LtcTable::builtin(), cubature_ltc::DEFAULT);
            if l[1] > 0.0 {
                let rel = (spec_ltc - spec_ref).abs() / l[1];
                worst = worst.max(rel);
                assert!(rel < 0.15, "{}: r {r} p {p} eye {eye}: specular ltc {spec_ltc} ref {spec_ref}, total ref {}", f.display(), l[1]);
                if spec_ref > 0.05 * l[1] {
                    assert!(spec_ltc < 2.0 * spec_ref && spec_ltc > 0.5 * spec_ref, "{}: specular ltc {spec_ltc} ref {spec_ref}", f.display());
                }
            }
        }
    }
    eprintln!("real files: worst specular error relative to the total luminance {worst:.3}");
}

/// No NaN, Inf or negative: grazing views, roughness 0 / 1e-4 / 1, the eye in the light plane, points
/// on the light plane, the eye below the surface, the view along the normal.
#[test]
fn no_nan_in_adversarial_cases() {
    let mut lums = vec![panel()];
    for f in real_files().iter().take(12) {
        if let Ok(ph) = Photometry::load(f) {
            if let Ok(l) = Luminaire::new(Arc::new(ph), DVec3::new(0.0, 0.0, 2.5), DVec3::NEG_Z, DVec3::X, None, 16) {
                lums.push(l);
            }
        }
    }
    let pts = [
        (DVec3::new(0.0, 0.0, 0.0), DVec3::Z),
        (DVec3::new(0.1, 0.1, 2.5), DVec3::Z),
        (DVec3::new(0.1, 0.1, 2.5), DVec3::NEG_Z),
        (DVec3::new(1.0, 0.0, 2.5 - 1e-7), DVec3::X),
        (DVec3::new(0.2, 0.0, 2.5 + 1e-7), DVec3::new(0.0, 1.0, 1e-9)),
        (DVec3::new(0.0, 0.0, 2.4), DVec3::Z),
        (DVec3::new(3.0, 0.0, 0.0), DVec3::new(-1.0, 0.0, 1e-6)),
    ];
    let eyes = [DVec3::new(5.0, 0.0, 2.5), DVec3::new(0.0, 0.0, 10.0), DVec3::new(-4.0, 0.0, 1e-9), DVec3::new(0.0, 0.0, -3.0), DVec3::new(0.3, 0.3, 2.5)];
    for lum in &lums {
        for &(p, n) in &pts {
            for &eye in &eyes {
                for &r in &[0.0, 1e-4, 0.03, 0.5, 1.0] {
                    for &f0 in &[0.0, 0.04, 1.0] {
                        let mat = Material { albedo: 0.5, roughness: r, specular: f0 };
                        let Some(q) = Query::new(lum, p, n) else { continue };
                        let v = eye - p;
                        let a = cubature_ltc::luminance(&q, v, &mat, LtcTable::builtin());
                        let b = specular_reference::specular(&q, v, &mat, 8);
                        for (name, x) in [("cubature+ltc", a), ("specular-reference", b)] {
                            assert!(x.is_finite() && x >= 0.0, "{name}: {x} at p {p} n {n} eye {eye} r {r} f0 {f0}");
                        }
                    }
                }
            }
        }
    }
}

/// The bench's near-field glossy set (src/bench/glossy.rs; examples/ltc_nearfield.rs) for a narrow
/// beam seen from 2 cm to 1.5 m: the cubature's mean luminance L̄ = Σ L·G / Σ G (the issue's estimate,
/// `MEAN_LUMINANCE`) is dominated by the directions near the normal — straight into the beam — while a
/// view at 30°–88° sees the beam's dark flank in its lobe; it over-estimates those reflections by up to
/// 2000× (measured over the set's 12 points: specular NRMSE 3.95). The default samples the luminance
/// in the LTC lobe (0.059). This test takes the set's 12 points at roughness 0.1 (48 items).
#[test]
fn near_field_specular_follows_the_lobe() {
    use polylight::bench::{glossy, sets};
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/tight_focused.ies");
    let lum = sets::posed(&Arc::new(Photometry::load(&path).unwrap()));
    let pts = sets::near_field_set(&lum, 12, 0x676c_6f73);
    let items: Vec<glossy::Item> = glossy::items(&lum, &pts, false).into_iter().filter(|it| it.rough == 0).collect();
    let t = LtcTable::builtin();
    let (mut r, mut d, mut m) = (Vec::new(), Vec::new(), Vec::new());
    for it in &items {
        let mat = it.material();
        let q = Query::new(&lum, it.p, it.n).unwrap();
        let v = it.eye - it.p;
        r.push(specular_reference::specular(&q, v, &mat, 24));
        d.push(cubature_ltc::specular(&q, v, &mat, t, cubature_ltc::DEFAULT));
        m.push(cubature_ltc::specular(&q, v, &mat, t, cubature_ltc::MEAN_LUMINANCE));
    }
    let (ed, em) = (sets::errors(&d, &r), sets::errors(&m, &r));
    eprintln!("tight_focused.ies near field, {} items: specular NRMSE default {:.3} (mean rel {:.3}), mean luminance {:.3} (mean rel {:.3})", items.len(), ed.nrmse, ed.mean_rel, em.nrmse, em.mean_rel);
    // measured: default NRMSE 0.012, mean rel 0.023; mean luminance NRMSE 3.70, mean rel 0.415
    assert!(ed.nrmse < 0.05 && ed.mean_rel < 0.08, "default: {ed:?}");
    assert!(em.nrmse > 1.0, "the mean luminance's failure is not reproduced: {em:?}");
}

#[test]
fn shade_answers_luminance_with_eye_and_material() {
    let file = real_files().into_iter().next().unwrap();
    let mut cache = polylight::cli::shade::Cache::default();
    let base = format!(
        r#""photometry": {:?}, "luminaire": {{"position": [0, 0, 2.5]}}, "point": [0.5, 0.2, 0], "normal": [0, 0, 1]"#,
        file.to_str().unwrap()
    );
    let plain = polylight::cli::shade::answer(&format!("{{{base}}}"), &mut cache).unwrap();
    assert!(!plain.contains("luminance_cd_m2"));
    let line = format!(r#"{{{base}, "methods": ["all"], "eye": [-1, 0, 1.5], "material": {{"albedo": 0.5, "roughness": 0.3, "specular": 0.04}}}}"#);
    let out: serde_json::Value = serde_json::from_str(&polylight::cli::shade::answer(&line, &mut cache).unwrap()).unwrap();
    let il = out["illuminance_lx"].as_object().unwrap();
    assert_eq!(il.len(), polylight::shading::Method::all().len(), "illuminance_lx keeps every diffuse method of \"all\"");
    let lm = out["luminance_cd_m2"].as_object().unwrap();
    assert_eq!(lm.len(), polylight::shading::Method::all().len() + 2, "diffuse methods + cubature+ltc + specular-reference");
    for (k, e) in il {
        let l = lm[k].as_f64().unwrap();
        assert!((l - 0.5 * e.as_f64().unwrap() / std::f64::consts::PI).abs() <= 1e-12 * l.abs().max(1.0), "{k}");
    }
    let (ltc, rf) = (lm["cubature+ltc"].as_f64().unwrap(), lm["specular-reference"].as_f64().unwrap());
    assert!(ltc > lm["cubature"].as_f64().unwrap() && rf > lm["reference"].as_f64().unwrap(), "{lm:?}");
    // Errors name the field; the next line is still answered by the CLI loop.
    for (bad, field) in [
        (format!(r#"{{{base}, "eye": [1, 2], "material": {{}}}}"#), "eye"),
        (format!(r#"{{{base}, "eye": [1, 2, 3], "material": {{"roughness": 2}}}}"#), "material.roughness"),
        (format!(r#"{{{base}, "eye": [1, 2, 3], "material": {{"shiny": 1}}}}"#), "material.shiny"),
        (format!(r#"{{{base}, "material": {{"albedo": 0.3}}}}"#), "material"),
        (format!(r#"{{{base}, "eye": [0.5, 0.2, 0]}}"#), "eye"),
    ] {
        let e = polylight::cli::shade::answer(&bad, &mut cache).unwrap_err();
        assert!(e.contains(field), "{bad}: {e}");
    }
}
