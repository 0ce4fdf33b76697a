//! `auto`'s tiers against `reference` with the error model's own directions (src/shading/auto.rs,
//! measure_model: 9 per elevation bin and side, normal facing the centroid), RMS relative error per
//! (side, bin, k), and the time to measure each file's model.
//! cargo run --release --example auto_gauss5 -- FILE...   (default: the office's two luminaires)
use glam::DVec3;
use polylight::luminaire::Luminaire;
use polylight::photometry::Photometry;
use polylight::shading::{Query, auto, cubature_adaptive, point, reference, sanitize};
use std::sync::Arc;

fn main() {
    let mut files: Vec<String> = std::env::args().skip(1).collect();
    if files.is_empty() {
        let root = env!("CARGO_MANIFEST_DIR");
        files = ["eulumdat-luminance_sample_06.ldt", "eulumdat-luminance_sample_01.ldt"].iter().map(|f| format!("{root}/public/luminaires/{f}")).collect();
    }
    for f in files {
        let ph = Arc::new(Photometry::load(std::path::Path::new(&f)).unwrap());
        let lum = Luminaire::new(ph, DVec3::ZERO, DVec3::NEG_Z, DVec3::X, None, 16).unwrap();
        let (s, c) = (lum.diameter(), lum.centroid());
        let t0 = std::time::Instant::now();
        let _ = auto::measure_model(&lum);
        println!("{f}: {} vertices, size {s:.3} m, gauss5 rule {}, model measured in {:.3} s", lum.polygon.len(), auto::gauss5_rule(&lum).2, t0.elapsed().as_secs_f64());
        let (down, up) = lum.max_cd_down_up;
        for side in 0..2 {
            if !([down, up][side] > 0.0) {
                continue;
            }
            for (bin, hi) in auto::BINS_DEG.iter().enumerate() {
                let lo = if bin == 0 { 0.0 } else { auto::BINS_DEG[bin - 1] };
                let dirs = auto::model_directions(&lum, side, bin);
                for k in [0.5, 0.71, 1.0, 1.41, 2.0] {
                    let mut v = vec![];
                    for d in &dirs {
                        let Some(q) = Query::new(&lum, c + *d * (k * s), -*d) else { continue };
                        let t = sanitize(reference::eval_with(&q, 1e-3, 400).0);
                        let e = [point::eval(&q), auto::gauss4(&q), auto::gauss5(&q), cubature_adaptive::eval(&q, 1), cubature_adaptive::eval(&q, 2)];
                        v.push((t, e.map(sanitize)));
                    }
                    let tmax = v.iter().map(|x| x.0).fold(0.0, f64::max);
                    let lit: Vec<_> = v.iter().filter(|x| x.0 > 0.01 * tmax).collect();
                    let r = |t: usize| 100.0 * (lit.iter().map(|x| ((x.1[t] - x.0) / x.0).powi(2)).sum::<f64>() / lit.len().max(1) as f64).sqrt();
                    println!(
                        "  side {side} {lo:>2}–{hi:<2}° k {k:<4}: point {:6.2} % gauss4 {:6.2} % gauss5 {:6.2} % one level {:6.2} % two levels {:6.2} %",
                        r(0),
                        r(1),
                        r(2),
                        r(3),
                        r(4)
                    );
                }
            }
        }
    }
}
