//! A measurement kept for the record (session 24's note on issue 6): `auto`'s per-pixel budget split
//! evenly (every lit luminaire may err by tol·E/√n, src/shading/auto.rs) against a "water-filling"
//! split that first books the luminaires whose point error — the model's smallest τ at which it
//! takes the point, × eᵢ — is within that allowance and gives what they leave of (tol·E)² to the
//! others (the same RMS bound). Over 405 points of office-24 (floor, desk height, ceiling, two walls)
//! against `reference`: NRMSE, max relative error and the work in rough cost units (point 1, gauss4 4,
//! gauss5 6, clipped 3, near field 25 / 50). Not built into `auto`: it saves 8–15 % of the work.
//! cargo run --release --example auto_budget
use glam::DVec3;
use polylight::bench::run::office24;
use polylight::luminaire::Luminaire;
use polylight::scene::Scene;
use polylight::shading::{Query, auto, auto::Tier, cubature_adaptive, reference};

fn eval_tier(t: Tier, q: &Query) -> f64 {
    match t {
        Tier::Point => polylight::shading::point::eval(q),
        Tier::Gauss4 => auto::gauss4(q),
        Tier::Gauss5 => auto::gauss5(q),
        Tier::Clipped => auto::clipped_point(q),
        Tier::Near => cubature_adaptive::eval(q, auto::NEAR_LEVELS),
        Tier::Near2 => cubature_adaptive::eval(q, auto::NEAR2_LEVELS),
    }
}

fn cost(t: Tier) -> f64 {
    match t {
        Tier::Point => 1.0,
        Tier::Gauss4 => 4.0,
        Tier::Gauss5 => 6.0,
        Tier::Clipped => 3.0,
        Tier::Near => 25.0,
        Tier::Near2 => 50.0,
    }
}

/// `auto` at one point with the even split (`water_fill` false, as src/shading/auto.rs) or the
/// water-filling one: (E, cost, tier counts point, gauss4, gauss5, clipped, near, near2).
fn scene(lums: &[(&Luminaire, f64)], p: DVec3, n: DVec3, tol: f64, water_fill: bool) -> (f64, f64, [usize; 6]) {
    let mut pre = Vec::new();
    let mut sum = 0.0;
    for (lum, dim) in lums {
        if !(*dim > 0.0) || (sum > 0.0 && auto::bound(lum, *dim, p, n) < auto::CULL_FRACTION * sum) {
            pre.push(None);
            continue;
        }
        let (g, _) = polylight::shading::guard_point(lum, p, n);
        let e = dim * polylight::shading::sanitize(polylight::shading::point_light_at(lum, g, n, lum.position, 1.0));
        sum += e;
        pre.push(Some(e));
    }
    let n_lit = pre.iter().filter(|e| e.is_some_and(|e| e > 0.0)).count().max(1) as f64;
    let mut allow = tol * sum / n_lit.sqrt();
    if water_fill {
        let budget = (tol * sum).powi(2);
        let (mut booked, mut rest) = (0.0, 0usize);
        for ((lum, _), pe) in lums.iter().zip(&pre) {
            let Some(ei) = *pe else { continue };
            if !(ei > 0.0) {
                continue;
            }
            let level = auto::TAUS.iter().position(|t| auto::tier(lum, p, *t) == Tier::Point);
            match level {
                Some(j) if ei * auto::TAUS[j] <= allow => booked += (ei * auto::TAUS[j]).powi(2),
                _ => rest += 1,
            }
        }
        if rest > 0 {
            allow = ((budget - booked).max(0.0) / rest as f64).sqrt().max(allow);
        }
    }
    let (mut e, mut c, mut counts) = (0.0, 0.0, [0usize; 6]);
    for ((lum, dim), pe) in lums.iter().zip(&pre) {
        let Some(ei) = *pe else { continue };
        let t = if ei > 0.0 { auto::tier(lum, p, allow / ei) } else { auto::tier_unlit(lum, *dim, p, n, allow) };
        counts[match t {
            Tier::Point => 0,
            Tier::Gauss4 => 1,
            Tier::Gauss5 => 2,
            Tier::Clipped => 3,
            Tier::Near => 4,
            Tier::Near2 => 5,
        }] += 1;
        c += cost(t);
        if t == Tier::Point {
            e += ei;
        } else if let Some(q) = Query::new(lum, p, n) {
            e += dim * polylight::shading::sanitize(eval_tier(t, &q));
        }
    }
    (e, c, counts)
}

fn main() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let base = Scene::load(&root.join("public/scenes/office.json")).unwrap();
    let sc = office24(&base);
    let lums: Vec<(&Luminaire, f64)> = sc.luminaires.iter().map(|l| (&l.luminaire, l.dimming)).collect();
    let sz = sc.room.size;
    let mut pts = Vec::new();
    let k = 9;
    for i in 0..k {
        for j in 0..k {
            let (u, v) = ((i as f64 + 0.5) / k as f64, (j as f64 + 0.5) / k as f64);
            pts.push((DVec3::new(u * sz.x, v * sz.y, 0.0), DVec3::Z));
            pts.push((DVec3::new(u * sz.x, v * sz.y, 0.75), DVec3::Z));
            pts.push((DVec3::new(u * sz.x, v * sz.y, sz.z), DVec3::NEG_Z));
            pts.push((DVec3::new(0.0, u * sz.y, v * sz.z), DVec3::X));
            pts.push((DVec3::new(u * sz.x, 0.0, v * sz.z), DVec3::Y));
        }
    }
    let refs: Vec<f64> = pts
        .iter()
        .map(|(p, n)| lums.iter().map(|(l, d)| Query::new(l, *p, *n).map_or(0.0, |q| d * polylight::shading::sanitize(reference::eval_with(&q, 1e-4, 2000).0))).sum())
        .collect();
    let rmax = refs.iter().cloned().fold(0.0, f64::max);
    println!("{} points of office-24", pts.len());
    for tol in [0.01, 0.03, 0.1, 0.3, 0.5] {
        for water_fill in [false, true] {
            let (mut se, mut sr, mut c, mut counts, mut mx) = (0.0, 0.0, 0.0, [0usize; 6], 0.0f64);
            for ((p, n), r) in pts.iter().zip(&refs) {
                let (e, cc, ct) = scene(&lums, *p, *n, tol, water_fill);
                c += cc;
                for i in 0..6 {
                    counts[i] += ct[i];
                }
                if *r > 0.01 * rmax {
                    se += (e - r).powi(2);
                    sr += r * r;
                    mx = mx.max((e - r).abs() / r);
                }
            }
            let np = pts.len() as f64;
            let per = |i: usize| counts[i] as f64 / np;
            println!(
                "tol {tol} {}: NRMSE {:.4}, max rel {:.4}, cost per point {:.1} (per point: point {:.2}, gauss4 {:.2}, gauss5 {:.2}, clipped {:.2}, near {:.2}, near two levels {:.2})",
                if water_fill { "water-filling" } else { "even split   " },
                (se / sr).sqrt(),
                mx,
                c / np,
                per(0),
                per(1),
                per(2),
                per(3),
                per(4),
                per(5)
            );
        }
    }
}
