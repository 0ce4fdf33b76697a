//! Prototype of `auto`'s per-pixel budget in the 24-luminaire office (issue 6): for points on the
//! room's surfaces, the error and cost of several tier rules against `reference`.
//! cargo run --release --example auto_lod
use glam::DVec3;
use polylight::bench::run::office24;
use polylight::luminaire::Luminaire;
use polylight::scene::Scene;
use polylight::shading::{self, Query};
use std::time::Instant;

use polylight::shading::auto::gauss4;

fn main() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let base = Scene::load(&root.join("public/scenes/office.json")).unwrap();
    let sc = office24(&base);
    let lums: Vec<(Luminaire, f64)> = sc.luminaires.iter().map(|l| (l.luminaire.clone(), l.dimming)).collect();
    let sz = sc.room.size;
    let mut pts: Vec<(DVec3, DVec3)> = Vec::new();
    let n = 16;
    for i in 0..n {
        for j in 0..n {
            let (u, v) = ((i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64);
            pts.push((DVec3::new(u * sz.x, v * sz.y, 0.0), DVec3::Z));
            pts.push((DVec3::new(u * sz.x, v * sz.y, sz.z), DVec3::NEG_Z));
            pts.push((DVec3::new(0.0, u * sz.y, v * sz.z), DVec3::X));
            pts.push((DVec3::new(u * sz.x, 0.0, v * sz.z), DVec3::Y));
            pts.push((DVec3::new(2.2 + 1.6 * u, 1.4 + 0.8 * v, 0.75), DVec3::Z));
        }
    }
    println!("{} points × {} luminaires", pts.len(), lums.len());
    if std::env::var("CURVES").is_ok() {
        for (l, _) in lums.iter().take(2) {
            println!("size {:.3}", l.diameter());
            curves(l);
        }
        return;
    }
    let names = ["point", "gauss4", "cubature", "adaptive1", "reference"];
    // vals[pt][lum][method]
    let mut vals = vec![vec![[0.0f64; 5]; lums.len()]; pts.len()];
    let mut times = [0.0f64; 5];
    for (pi, (p, nn)) in pts.iter().enumerate() {
        for (li, (l, dim)) in lums.iter().enumerate() {
            let Some(q) = Query::new(l, *p, *nn) else { continue };
            let t0 = Instant::now();
            let a = shading::sanitize(shading::point::eval(&q));
            let t1 = Instant::now();
            let b = shading::sanitize(gauss4(&q));
            let t2 = Instant::now();
            let c = shading::sanitize(shading::cubature::eval(&q, shading::cubature::Weighting::Eq10));
            let t3 = Instant::now();
            let d = shading::sanitize(shading::cubature_adaptive::eval(&q, 1));
            let t4 = Instant::now();
            let r = shading::sanitize(shading::reference::eval(&q));
            let t5 = Instant::now();
            for (k, dt) in [t1 - t0, t2 - t1, t3 - t2, t4 - t3, t5 - t4].iter().enumerate() {
                times[k] += dt.as_secs_f64();
            }
            vals[pi][li] = [a * dim, b * dim, c * dim, d * dim, r * dim];
        }
    }
    let cost: Vec<f64> = times.iter().map(|t| t / times[0]).collect();
    println!("cost vs point: {:?}", names.iter().zip(&cost).collect::<Vec<_>>());
    let nrmse = |est: &dyn Fn(usize) -> f64| {
        let (mut se, mut sr) = (0.0, 0.0);
        for pi in 0..pts.len() {
            let r: f64 = vals[pi].iter().map(|v| v[4]).sum();
            let e = est(pi);
            se += (e - r) * (e - r);
            sr += r * r;
        }
        (se / sr).sqrt()
    };
    for k in 0..4 {
        println!("{}: nrmse {:.4}", names[k], nrmse(&|pi| vals[pi].iter().map(|v| v[k]).sum()));
    }
    // per-luminaire relative error curves vs k (from this data): thresholds k(tau) for point, gauss4
    let kf = |pi: usize, li: usize| (pts[pi].0 - lums[li].0.centroid()).length() / lums[li].0.diameter();
    // the model: relative error of method m for luminaire li at k: use sweep thresholds from auto's
    // self test generalised: k_m(tau) the smallest k from which the error stays within tau.
    let taus = [0.01, 0.03, 0.1, 0.3, 1.0];
    let bins: [(f64, f64); 3] = [(0.0, 20.0), (20.0, 50.0), (50.0, 90.0)];
    let mut kth = vec![[[[f64::INFINITY; 5]; 3]; 2]; lums.len()];
    for (li, (l, _)) in lums.iter().enumerate() {
        if li >= 2 {
            kth[li] = kth[li % 2];
            continue;
        }
        for mi in 0..2 {
            for bi in 0..3 {
                for (ti, tau) in taus.iter().enumerate() {
                    kth[li][mi][bi][ti] = self_test(l, mi, *tau, bins[bi]);
                }
            }
        }
    }
    println!("k thresholds lum0 point {:?} gauss {:?}", kth[0][0], kth[0][1]);
    println!("k thresholds lum1 point {:?} gauss {:?}", kth[1][0], kth[1][1]);
    let binof = |pi: usize, li: usize| {
        let l = &lums[li].0;
        let d = pts[pi].0 - l.centroid();
        let el = (d.dot(l.nadir).abs() / d.length()).asin().to_degrees();
        if el < 20.0 { 0 } else if el < 50.0 { 1 } else { 2 }
    };
    for tol in [0.01, 0.03, 0.1, 0.3, 1.0] {
        for rule in [1usize] {
            let mut c = 0.0;
            let mut counts = [0usize; 3];
            let est = |pi: usize, c: &mut f64, counts: &mut [usize; 3]| -> f64 {
                let e_tot: f64 = vals[pi].iter().map(|v| v[0]).sum();
                let nlit = vals[pi].iter().filter(|v| v[0] > 0.0).count().max(1) as f64;
                let ssq: f64 = vals[pi].iter().map(|v| v[0].sqrt()).sum();
                let mut e = 0.0;
                *c += lums.len() as f64; // pass 1: point for all
                for li in 0..lums.len() {
                    let ei = vals[pi][li][0];
                    let k = kf(pi, li);
                    // allowed relative error of this luminaire
                    let a = if ei <= 0.0 {
                        f64::INFINITY
                    } else {
                        match rule {
                            0 => tol,
                            1 => tol * e_tot / (ei * nlit.sqrt()),
                            _ => tol * e_tot * ei.sqrt() / (ssq * ei),
                        }
                    };
                    let b = binof(pi, li);
                    let ok = |mi: usize| taus.iter().enumerate().any(|(ti, t)| *t <= a && k >= kth[li][mi][b][ti]);
                    if ei <= 0.0 && k > 3.0 || a >= 3.0 || ok(0) {
                        e += vals[pi][li][0];
                        counts[0] += 1;
                    } else if ok(1) {
                        e += vals[pi][li][1];
                        *c += cost[1];
                        counts[1] += 1;
                    } else {
                        e += vals[pi][li][3];
                        *c += cost[3];
                        counts[2] += 1;
                    }
                }
                e
            };
            let (mut se, mut sr) = (0.0, 0.0);
            let mut rels = vec![Vec::new(); 5];
            for pi in 0..pts.len() {
                let r: f64 = vals[pi].iter().map(|v| v[4]).sum();
                let e = est(pi, &mut c, &mut counts);
                se += (e - r) * (e - r);
                sr += r * r;
                if r > 1.0 { rels[pi % 5].push((e - r).abs() / r); }
            }
            let rel_cost = c / (pts.len() * lums.len()) as f64;
            let nominal = 1.0 + (counts[1] as f64 * 4.0 + counts[2] as f64 * 14.0) / (pts.len() * lums.len()) as f64;
            let st: Vec<String> = rels.iter().map(|v| format!("{:.4}/{:.4}", v.iter().sum::<f64>() / v.len().max(1) as f64, v.iter().cloned().fold(0.0, f64::max))).collect();
            println!("tol {tol} rule {rule}: nrmse {:.4}, cost {:.2}× point (nominal {:.2}), tiers {:?}; mean/max rel floor,ceil,wallx,wally,desk {:?}", (se / sr).sqrt(), rel_cost, nominal, counts, st);
        }
    }
}

/// The smallest grid k from which method mi (0 point, 1 gauss4) stays within tau of adaptive:2.
fn self_test(lum: &Luminaire, mi: usize, tau: f64, bin: (f64, f64)) -> f64 {
    let ks: Vec<f64> = (0..25).map(|i| 10f64.powf(2.0 * i as f64 / 24.0)).collect();
    let s = lum.diameter();
    let c = lum.centroid();
    let mut dirs = Vec::new();
    for side in [1.0, -1.0] {
        for a in [bin.0 + 2.0, (bin.0 + bin.1) / 2.0, bin.1 - 2.0] {
            for phi in [0.0f64, 45.0, 90.0] {
                let (sa, ca) = a.to_radians().sin_cos();
                let (sp, cp) = phi.to_radians().sin_cos();
                dirs.push((lum.c0 * cp + lum.c90 * sp) * ca + lum.nadir * (side * sa));
            }
        }
    }
    let mut ok = Vec::new();
    for &k in &ks {
        let mut v = Vec::new();
        for d in &dirs {
            let p = c + *d * (k * s);
            let Some(q) = Query::new(lum, p, -*d) else { continue };
            let t = shading::sanitize(shading::cubature_adaptive::eval(&q, 2));
            let e = shading::sanitize(if mi == 0 { shading::point::eval(&q) } else { gauss4(&q) });
            v.push((t, e));
        }
        let tmax = v.iter().map(|x| x.0).fold(0.0, f64::max);
        let lit: Vec<f64> = v.iter().filter(|(t, _)| *t > 0.01 * tmax).map(|(t, e)| ((e - t) / t).powi(2)).collect();
        let rms = (lit.iter().sum::<f64>() / lit.len().max(1) as f64).sqrt();
        ok.push(if std::env::var("RMS").is_ok() { rms <= tau } else { v.iter().all(|(t, e)| !(*t > 0.01 * tmax) || (e - t).abs() / t <= tau) });
    }
    match ok.iter().rposition(|o| !o) {
        None => ks[0],
        Some(i) if i + 1 < ks.len() => ks[i + 1],
        Some(_) => f64::INFINITY,
    }
}

/// Error curves against `reference` (env CURVES=1).
pub fn curves(lum: &Luminaire) {
    let s = lum.diameter();
    let c = lum.centroid();
    for k in [1.0f64, 1.5, 2.0, 3.0, 4.5, 7.0, 10.0, 15.0, 22.0, 33.0] {
        let mut acc = [0.0f64; 4];
        let mut mx = [0.0f64; 4];
        let mut nn = 0.0;
        for a in [52.0f64, 60.0, 70.0, 80.0, 88.0] {
            for phi in [0.0f64, 30.0, 60.0, 90.0] {
                let (sa, ca) = a.to_radians().sin_cos();
                let (sp, cp) = phi.to_radians().sin_cos();
                let d = (lum.c0 * cp + lum.c90 * sp) * ca + lum.nadir * sa;
                let Some(q) = Query::new(lum, c + d * (k * s), -d) else { continue };
                let t = shading::reference::eval(&q);
                let v = [shading::point::eval(&q), gauss4(&q), shading::cubature_adaptive::eval(&q, 1), shading::cubature_adaptive::eval(&q, 2)];
                for i in 0..4 {
                    let r = ((v[i] - t) / t).abs();
                    acc[i] += r * r;
                    mx[i] = mx[i].max(r);
                }
                nn += 1.0;
            }
        }
        println!("k {k:5.1}: rms point {:.4} gauss4 {:.4} ad1 {:.4} ad2 {:.4} | max {:.4} {:.4} {:.4} {:.4}", (acc[0] / nn).sqrt(), (acc[1] / nn).sqrt(), (acc[2] / nn).sqrt(), (acc[3] / nn).sqrt(), mx[0], mx[1], mx[2], mx[3]);
    }
}
