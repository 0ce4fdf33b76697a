//! `auto`'s clipped-point tier (src/shading/auto.rs, module comment): a luminaire whose centre is
//! behind p's horizon while part of its polygon is in front, evaluated as the clipped polygon's
//! centroid carrying the share A_c/A. Against `reference` on random horizon-clipped poses (the centre
//! 0 to ½ diameter/distance behind the tangent plane, elevations 5–85° below the light plane) of five
//! profiles, per distance k = d/size: the error relative to the bound B (auto::bound; the tier is
//! chosen for the allowance allowed/B) and to the value, and how often the error exceeded the τ that
//! the point's model admits at that pose (must be never).
//! cargo run --release --example auto_clipped
use glam::DVec3;
use polylight::luminaire::Luminaire;
use polylight::photometry::Photometry;
use polylight::shading::{Query, auto, reference};
use std::sync::Arc;

fn main() {
    let files = ["eulumdat-luminance_sample_06.ldt", "eulumdat-luminance_sample_01.ldt", "synthetic_metres.ies", "eulumdat-luminance_sample_03.ldt", "pear.ies"];
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    for f in files {
        let ph = Arc::new(Photometry::load(&root.join(f)).unwrap());
        let lum = Luminaire::new(ph, DVec3::new(0.0, 0.0, 3.0), DVec3::NEG_Z, DVec3::X, None, 16).unwrap();
        let c = lum.centroid();
        let s = lum.diameter();
        let mut x = 12345u64;
        let mut rnd = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        println!("{f}: size {s:.2} m");
        println!("  k     poses  max |err|/B  max rel  RMS rel  admitted  over τ");
        for k in [1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0] {
            let (mut worst_b, mut worst_rel, mut n, mut rms, mut over, mut admitted) = (0.0f64, 0.0f64, 0, 0.0, 0, 0);
            for _ in 0..200 {
                let el = (5.0 + 80.0 * rnd()).to_radians();
                let az = rnd() * std::f64::consts::TAU;
                let p = c + DVec3::new(el.cos() * az.cos(), el.cos() * az.sin(), -el.sin()) * (k * s);
                let to_c = (c - p).normalize();
                let perp = to_c.cross(DVec3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5)).normalize();
                let behind = -(rnd() * 0.5 / k).min(0.99);
                let nrm = (to_c * behind + perp * (1.0 - behind * behind).sqrt()).normalize();
                let Some(q) = Query::new(&lum, p, nrm) else { continue };
                let t = reference::eval_with(&q, 1e-4, 2000).0;
                if q.clipped.len() < 3 || !(t > 0.0) {
                    continue;
                }
                let est = auto::clipped_point(&q);
                let b = auto::bound(&lum, 1.0, p, nrm);
                n += 1;
                worst_b = worst_b.max((est - t).abs() / b);
                worst_rel = worst_rel.max((est - t).abs() / t);
                rms += ((est - t) / t).powi(2);
                if let Some(ti) = (0..auto::TAUS.len()).find(|&i| auto::tier(&lum, p, auto::TAUS[i]) == auto::Tier::Point) {
                    admitted += 1;
                    if (est - t).abs() / b > auto::TAUS[ti] {
                        over += 1;
                    }
                }
            }
            println!("  {k:<5} {n:5}  {worst_b:11.2e}  {worst_rel:7.3}  {:7.3}  {admitted:8}  {over:6}", (rms / n.max(1) as f64).sqrt());
        }
    }
}
