//! Compares cubature+ltc (its default, the lobe-sampled L·F; "mean" = the cubature's mean luminance
//! L̄ = Σ L·G / Σ G, `cubature_ltc::MEAN_LUMINANCE`; "rp" = the luminance at the representative point)
//! with specular-reference.
//! cargo run --release --example ltc_compare [FILE|"" (Lambertian 0.6 m panel)] [F0 (default 1)] [v (print each case)]
//! SPLIT=1: "mean" and "rp" with the split-sum Fresnel instead of Fresnel at the representative point.
//! LOBE_FB=mean|rp: the default's fallback L̄ or L(x_rp) instead of their blend; DIFFUSE=cubature: its E
//! and L̄ from the cubature; OLD=1: the "ltc" column and the total by `MEAN_LUMINANCE` (the old default).
//! 360 cases: roughness 0.1-0.9, points 0-3 m off-axis on the floor under a luminaire at 2.5 m, eyes from grazing to steep.
use glam::DVec3;
use polylight::luminaire::Luminaire;
use polylight::photometry::Photometry;
use polylight::shading::ggx::Material;
use polylight::shading::ltc::LtcTable;
use polylight::shading::{Query, cubature_ltc, specular_reference};
use std::sync::Arc;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let ph = match args.first() {
        Some(p) if !p.is_empty() => Photometry::load(std::path::Path::new(p)).unwrap(),
        _ => Photometry::lambertian(1000.0, 0.6, 0.6),
    };
    let f0: f64 = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(1.0);
    let lum = Luminaire::new(Arc::new(ph), DVec3::new(0.0, 0.0, 2.5), DVec3::NEG_Z, DVec3::X, None, 16).unwrap();
    let t = LtcTable::builtin();
    let (mut se, mut se_rp, mut sr2, mut n, mut maxr, mut maxr_rp) = (0.0, 0.0, 0.0, 0, 0.0f64, 0.0f64);
    let (mut se_m, mut maxr_m) = (0.0, 0.0f64);
    let fr = std::env::var("SPLIT").is_err();
    // LOBE_FB=mean / rp: the lobe samples' fallback is L̄ / L at x_rp (default: the blend of both).
    let mut dv = cubature_ltc::DEFAULT;
    match std::env::var("LOBE_FB").as_deref() {
        Ok("mean") => (dv.lobe_blend, dv.luminance_at_rp) = (false, false),
        Ok("rp") => (dv.lobe_blend, dv.luminance_at_rp) = (false, true),
        _ => {}
    }
    // DIFFUSE=cubature: E and L̄ from the cubature (Eq. 10) instead of cubature-adaptive.
    if std::env::var("DIFFUSE").map(|s| s == "cubature").unwrap_or(false) {
        dv.diffuse = cubature_ltc::Diffuse::Cubature;
    }
    // OLD=1: the "ltc" column and the total with the estimate (`MEAN_LUMINANCE`: the cubature's E and L̄).
    if std::env::var("OLD").is_ok() {
        dv = cubature_ltc::MEAN_LUMINANCE;
    }
    let (mut te, mut tr2, mut tmax, mut tn) = (0.0, 0.0, 0.0f64, 0);
    for &r in &[0.1, 0.2, 0.3, 0.5, 0.7, 0.9] {
        for &px in &[0.0, 0.5, 1.5, 3.0] {
            for &ex in &[-4.0, -2.0, -0.5, 1.0, 3.0] {
                for &ez in &[0.3, 1.5, 3.0] {
                    let p = DVec3::new(px, 0.3, 0.0);
                    let eye = DVec3::new(ex, -0.4, ez);
                    let mat = Material { albedo: 0.5, roughness: r, specular: f0 };
                    let q = Query::new(&lum, p, DVec3::Z).unwrap();
                    let v = eye - p;
                    let sref = specular_reference::specular(&q, v, &mat, 96);
                    let sl = cubature_ltc::specular(&q, v, &mat, t, dv);
                    let sm = cubature_ltc::specular(&q, v, &mat, t, cubature_ltc::Variant { fresnel_at_rp: fr, ..cubature_ltc::MEAN_LUMINANCE });
                    let srp = cubature_ltc::specular(&q, v, &mat, t, cubature_ltc::Variant { fresnel_at_rp: fr, luminance_at_rp: true, lobe_samples: false, lobe_blend: false, diffuse: cubature_ltc::Diffuse::Cubature });
                    let (lbar, _) = cubature_ltc::mean_luminance(&q);
                    let cos_v = v.normalize().z;
                    let c = t.lookup(cos_v, r);
                    let bound = lbar * c.norm * c.err_l1;
                    // = shading::luminance(Method::CubatureLtc, ..) for the default
                    let tl = 0.5 * cubature_ltc::mean_luminance_by(&q, dv.diffuse).1 / std::f64::consts::PI + sl;
                    let tr = 0.5 * polylight::shading::illuminance(polylight::shading::Method::Reference, &lum, p, DVec3::Z) / std::f64::consts::PI + sref;
                    if tr > 0.0 {
                        te += (tl - tr).powi(2);
                        tr2 += tr * tr;
                        tn += 1;
                        tmax = tmax.max((tl - tr).abs() / tr);
                    }
                    if sref > 1e-5 * lbar {
                        se += (sl - sref).powi(2);
                        se_rp += (srp - sref).powi(2);
                        se_m += (sm - sref).powi(2);
                        maxr_m = maxr_m.max((sm - sref).abs() / sref);
                        sr2 += sref * sref;
                        n += 1;
                        maxr = maxr.max((sl - sref).abs() / sref);
                        maxr_rp = maxr_rp.max((srp - sref).abs() / sref);
                    }
                    if args.len() > 2 {
                        println!("r {r} p {px} eye {ex},{ez}: ref {sref:.4} ltc {sl:.4} mean {sm:.4} rp {srp:.4} bound {bound:.4} {}", if (sl - sref).abs() > bound { "OVER" } else { "" });
                    }
                }
            }
        }
    }
    let rms = (sr2 / n as f64).sqrt();
    println!("total (albedo 0.5 + specular), n {tn}: NRMSE {:.4}, max rel {:.3}", (te / tn as f64).sqrt() / (tr2 / tn as f64).sqrt(), tmax);
    println!(
        "specular only, n {n}: NRMSE ltc {:.4} mean {:.4} rp {:.4}; max rel ltc {:.3} mean {:.3} rp {:.3}",
        (se / n as f64).sqrt() / rms,
        (se_m / n as f64).sqrt() / rms,
        (se_rp / n as f64).sqrt() / rms,
        maxr,
        maxr_m,
        maxr_rp
    );
}
