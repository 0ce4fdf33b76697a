//! `auto` (issue 6, item 3; src/shading/auto.rs): its gauss4 and gauss5 tiers against Lambert's closed form, the
//! whole per-pixel budget against `reference` in the standard room, and the budget's monotonicity.
mod common;
mod gpu_common;
use common::xorshift;
use glam::DVec3;
use gpu_common::*;
use polylight::luminaire::Luminaire;
use polylight::scene::Scene;
use polylight::shading::{self, Method, Query, auto};
use std::sync::Arc;

#[test]
fn gauss4_converges_like_a_fourth_order_rule() {
    // A 0.6 × 0.3 m Lambertian panel: E has a closed form (`lambert`); gauss4's error must fall
    // much faster with distance than the point light's.
    let l = Luminaire::new(Arc::new(lambertian(500.0, 0.6, 0.3)), DVec3::new(0.0, 0.0, 3.0), DVec3::NEG_Z, DVec3::X, None, 16).unwrap();
    let s = l.diameter();
    let mut last = (0.0, 0.0);
    for (i, k) in [1.5f64, 3.0, 6.0].iter().enumerate() {
        for dir in [DVec3::new(0.0, 0.0, -1.0), DVec3::new(0.5, 0.3, -0.8).normalize(), DVec3::new(0.9, 0.0, -0.3).normalize()] {
            let p = l.centroid() + dir * (k * s);
            let q = Query::new(&l, p, -dir).unwrap();
            let exact = shading::lambert::eval(&q);
            let g = (auto::gauss4(&q) - exact).abs() / exact;
            let pt = (shading::point::eval(&q) - exact).abs() / exact;
            assert!(g <= 0.2 * pt + 1e-9, "k {k}: gauss4 {g:.2e} not well below point {pt:.2e}");
            eprintln!("k {k} dir {dir}: gauss4 {g:.2e} point {pt:.2e}");
            assert!(g < [1e-2, 1e-3, 1e-4][i], "k {k}: gauss4 error {g:.2e}");
            if dir.x == 0.0 {
                if i == 1 {
                    // doubling the distance: point ~4× better, gauss4 ~16× better (from k = 6 on
                    // the table's own interpolation, 1° steps of cos γ, ~4e-5, is the floor)
                    assert!(last.0 / g > 8.0 && last.1 / pt > 3.0, "k {k}: ratios {} {}", last.0 / g, last.1 / pt);
                }
                last = (g, pt);
            }
        }
    }
}

/// gauss5's rules integrate what they claim exactly: on a rectangle x^a·y^b for a ≤ 5 and b up to
/// 2n − 1 (n nodes across), on an ellipse every monomial of degree ≤ 5 (Stroud's disc rule mapped).
#[test]
fn gauss5_rules_are_exact_for_their_polynomials() {
    let (u, v) = (DVec3::new(0.6, 0.0, 0.0), DVec3::new(0.0, 0.2, 0.0));
    // the mean of x^a over [-1, 1]: 1/(a+1) for even a, 0 for odd
    let m1 = |a: u32| if a % 2 == 1 { 0.0 } else { 1.0 / (a as f64 + 1.0) };
    // the mean of x^a y^b over the unit disc: for even a, b, (a−1)!!(b−1)!! / ((a+b+2)/2)! / 2^((a+b)/2)
    let df = |n: i64| (1..=n).rev().step_by(2).map(|x| x as f64).product::<f64>();
    let fact = |n: u32| (1..=n).map(|x| x as f64).product::<f64>();
    let md = |a: u32, b: u32| if a % 2 == 1 || b % 2 == 1 { 0.0 } else { df(a as i64 - 1) * df(b as i64 - 1) / fact((a + b) / 2 + 1) / 2f64.powi(((a + b) / 2) as i32) };
    assert!((md(2, 0) - 0.25).abs() < 1e-15 && (md(4, 0) - 0.125).abs() < 1e-15 && (md(2, 2) - 1.0 / 24.0).abs() < 1e-15);
    for code in 0..=3u32 {
        let nodes: Vec<(DVec3, f64)> = (0..9).map_while(|k| auto::gauss5_node(u, v, code, k)).collect();
        assert_eq!(nodes.len(), [7, 3, 6, 9][code as usize], "code {code}");
        assert!((nodes.iter().map(|n| n.1).sum::<f64>() - 1.0).abs() < 1e-14, "code {code}: weights");
        for a in 0..=5u32 {
            for b in 0..=5u32 {
                let (exact, claimed) = if code == 0 { (md(a, b), a + b <= 5) } else { (m1(a) * m1(b), b < 2 * code) };
                let rule: f64 = nodes.iter().map(|(o, w)| w * (o.x / 0.6).powi(a as i32) * (o.y / 0.2).powi(b as i32)).sum();
                if claimed {
                    assert!((rule - exact).abs() < 1e-14, "code {code}: x^{a} y^{b}: {rule} vs {exact}");
                } else if a % 2 == 0 && b % 2 == 0 && exact > 0.0 {
                    // beyond its degree the rule does err (so the check above is not empty)
                    assert!((rule - exact).abs() > 1e-6, "code {code}: x^{a} y^{b} exact by chance");
                }
            }
        }
    }
}

#[test]
fn gauss5_converges_like_a_sixth_order_rule_and_beats_gauss4() {
    // Lambertian panels (E in closed form, `lambert`): a square (3 × 3 nodes), a 0.6 × 0.15 m strip
    // (3 × 2), a 1.2 × 0.1 m line (3 × 1) and a 16-gon disc (Stroud's rule): from k = 0.5 on, gauss5
    // is several times closer than gauss4, and doubling the distance from k = 0.35 gains > 25×
    // (measured 39–1700×; a sixth-order rule 64×, gauss4, a fourth-order one, 11× there). Beyond
    // k ≈ 0.7 gauss5 meets the table's own interpolation floor (~1e-5).
    let mut disc = polylight::photometry::Photometry::lambertian(500.0, 0.6, 0.6);
    disc.opening.shape = polylight::photometry::OpeningShape::Circle;
    let round = Luminaire::new(Arc::new(disc), DVec3::new(0.0, 0.0, 3.0), DVec3::NEG_Z, DVec3::X, None, 16).unwrap();
    assert_eq!(round.polygon.len(), 16);
    for (l, code) in [
        (Luminaire::new(Arc::new(polylight::photometry::Photometry::lambertian(500.0, 0.6, 0.6)), DVec3::new(0.0, 0.0, 3.0), DVec3::NEG_Z, DVec3::X, None, 16).unwrap(), 3),
        (Luminaire::new(Arc::new(polylight::photometry::Photometry::lambertian(500.0, 0.6, 0.15)), DVec3::new(0.0, 0.0, 3.0), DVec3::NEG_Z, DVec3::X, None, 16).unwrap(), 2),
        (Luminaire::new(Arc::new(polylight::photometry::Photometry::lambertian(500.0, 1.2, 0.1)), DVec3::new(0.0, 0.0, 3.0), DVec3::NEG_Z, DVec3::X, None, 16).unwrap(), 1),
        (round, 0),
    ] {
        assert_eq!(auto::gauss5_rule(&l).2, code);
        let s = l.diameter();
        let dir = DVec3::new(0.3, 0.2, -0.9).normalize();
        let err = |k: f64| {
            let q = Query::new(&l, l.centroid() + dir * (k * s), -dir).unwrap();
            let exact = shading::lambert::eval(&q);
            ((auto::gauss5(&q) - exact).abs() / exact, (auto::gauss4(&q) - exact).abs() / exact)
        };
        for k in [0.25, 0.35, 0.5, 0.7, 1.0] {
            let (g5, g4) = err(k);
            eprintln!("code {code} k {k}: gauss5 {g5:.2e} gauss4 {g4:.2e}");
            if k >= 0.5 { assert!(g5 < 0.35 * g4, "code {code} k {k}: gauss5 {g5:.2e} against gauss4 {g4:.2e}"); }
        }
        let (a, b) = (err(0.35).0, err(0.7).0);
        eprintln!("code {code}: gain {:.1}", a / b);
        assert!(a / b > 25.0, "code {code}: doubling the distance gains only {:.1}×", a / b);
    }
}

fn office() -> Scene {
    Scene::load(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("public/scenes/office.json")).unwrap()
}

#[test]
fn auto_stays_within_its_budget_on_the_work_surfaces() {
    let s = office();
    let lums: Vec<(&Luminaire, f64)> = s.luminaires.iter().map(|l| (&l.luminaire, l.dimming)).collect();
    let mut worst = 0.0f64;
    let mut stats = auto::Stats::default();
    for i in 0..6 {
        for j in 0..4 {
            for (z, n) in [(0.0, DVec3::Z), (0.75, DVec3::Z), (2.8, DVec3::NEG_Z)] {
                let p = DVec3::new(0.5 + i as f64, 0.5 + j as f64, z);
                let r: f64 = lums.iter().map(|(l, d)| d * shading::illuminance(Method::Reference, l, p, n)).sum();
                let (e, st) = auto::illuminance_scene_tol(&lums, p, n, auto::TOLERANCE);
                assert!(e.is_finite() && e >= 0.0);
                stats.point += st.point;
                stats.gauss4 += st.gauss4;
                stats.near += st.near;
                if z < 1.0 {
                    // the floor and the desk height: the tolerance's 1 % (with the near-field tier's
                    // own error as a margin)
                    worst = worst.max((e - r).abs() / r);
                } else if r > 1.0 {
                    // the ceiling just above suspended luminaires: no tier need be within 1 % there,
                    // (auto takes the most accurate where none is, as the model measured it over its
                    // directions — at one point the other near-field tier may be the closer), so auto
                    // must be within the work surfaces' bound or within 2 % of the near-field tiers'
                    // own errors (at (2.5, 1.5, 2.8), 10 cm above a 1.2 m luminaire: one level +12.4 %,
                    // two +14.6 %, auto +14.5 %)
                    let near: f64 = lums.iter().map(|(l, d)| d * shading::illuminance(Method::CubatureAdaptive { levels: auto::NEAR_LEVELS }, l, p, n)).sum();
                    let near2: f64 = lums.iter().map(|(l, d)| d * shading::illuminance(Method::CubatureAdaptive { levels: auto::NEAR2_LEVELS }, l, p, n)).sum();
                    eprintln!("ceiling {p}: auto {:.4}, near-field tiers {:.4} / {:.4} (relative errors)", (e - r) / r, (near - r) / r, (near2 - r) / r);
                    let tiers_err = (near - r).abs().max((near2 - r).abs());
                    assert!((e - r).abs() <= (tiers_err + 0.02 * r).max(0.015 * r), "ceiling {p}: {e} vs near-field tiers {near} / {near2} (reference {r})");
                }
            }
        }
    }
    eprintln!("worst relative error on the work surfaces {worst:.4}; tiers {stats:?}");
    assert!(worst < 0.015, "worst {worst}");
    assert!(stats.point > 0 && stats.gauss4 > 0 && stats.near > 0, "{stats:?}");
}

#[test]
fn a_looser_tolerance_never_refines_more() {
    let s = office();
    let lums: Vec<(&Luminaire, f64)> = s.luminaires.iter().map(|l| (&l.luminaire, l.dimming)).collect();
    for i in 0..12 {
        let p = DVec3::new(0.25 + 0.5 * i as f64, 0.3 + 0.3 * i as f64, 0.0);
        let mut prev: Option<auto::Stats> = None;
        for tol in [0.003, 0.01, 0.03, 0.1, 0.3] {
            let (_, st) = auto::illuminance_scene_tol(&lums, p, DVec3::Z, tol);
            if let Some(pr) = prev {
                assert!(st.point >= pr.point && st.near <= pr.near, "{p} tol {tol}: {st:?} after {pr:?}");
            }
            prev = Some(st);
        }
    }
}

/// Poses around the office's two luminaires: points at 0.3 to 8 diameters from the centroid in
/// every direction, normals in every direction (a deterministic xorshift sequence).
fn poses(lum: &Luminaire, count: usize, mut f: impl FnMut(DVec3, DVec3)) {
    let mut rnd = xorshift(0x9e3779b97f4a7c15);
    let s = lum.diameter();
    for _ in 0..count {
        let mut unit = || loop {
            let v = DVec3::new(2.0 * rnd() - 1.0, 2.0 * rnd() - 1.0, 2.0 * rnd() - 1.0);
            if v.length() > 0.1 && v.length() < 1.0 {
                break v.normalize();
            }
        };
        let (d, n) = (unit(), unit());
        let k = 0.3 * (8.0f64 / 0.3).powf(rnd());
        f(lum.centroid() + d * (k * s), n);
    }
}

#[test]
fn the_bound_holds_everywhere() {
    // B = dimming·I_max·min(1, h/d)/d² (auto::bound) must never be below the true illuminance: it
    // decides culling and the skipped unlit luminaires. Random poses, the tight cases included
    // (polygons partly behind the tangent plane, points just off the light plane).
    let s = office();
    let (mut zero, mut finite) = (0, 0);
    for l in [&s.luminaires[0].luminaire, &s.luminaires[2].luminaire] {
        poses(l, 600, |p, n| {
            let b = auto::bound(l, 0.7, p, n);
            let r = 0.7 * shading::illuminance(Method::Reference, l, p, n);
            assert!(r <= b * (1.0 + 1e-3) + 1e-12, "{p} {n}: reference {r} above the bound {b}");
            if b == 0.0 {
                zero += 1;
            } else if b.is_finite() {
                finite += 1;
            }
        });
    }
    eprintln!("bound: {zero} poses bounded by 0, {finite} finite");
    assert!(zero > 50 && finite > 300, "{zero} zero, {finite} finite bounds: the poses miss the cases");
}

#[test]
fn the_clipped_point_stays_within_its_allowance() {
    // A luminaire whose centre is behind p's horizon while part of its polygon is in front: where
    // auto::tier_unlit picks the clipped point for an allowance, its error against `reference` must be
    // within that allowance. Allowances of 1 to 30 % of the bound, at poses of the office luminaires
    // whose centre lies just behind the tangent plane (the centre's elevation above it 0 to −30 % of
    // the diameter over the distance).
    let s = office();
    let (mut chosen, mut near, mut worst) = (0, 0, 0.0f64);
    for l in [&s.luminaires[0].luminaire, &s.luminaires[2].luminaire] {
        let c = l.centroid();
        let sz = l.diameter();
        poses(l, 400, |p, any| {
            if (p - c).dot(l.nadir) < 0.05 * sz {
                return; // keep to the lit side, off the light plane
            }
            let to_c = (c - p).normalize();
            let perp = to_c.cross(any);
            if !(perp.length() > 1e-3) {
                return;
            }
            let behind = -0.3 * sz / (p - c).length() * any.x.abs();
            let n = (to_c * behind + perp.normalize() * (1.0 - behind * behind).sqrt()).normalize();
            let Some(q) = Query::new(l, p, n) else { return };
            if q.clipped.len() < 3 {
                return;
            }
            let b = auto::bound(l, 1.0, p, n);
            if !b.is_finite() {
                return; // closer than the circumradius: no allowance relative to the bound
            }
            let r = shading::illuminance(Method::Reference, l, p, n);
            let e = auto::clipped_point(&q);
            assert!(e.is_finite() && e >= 0.0);
            for frac in [0.01, 0.03, 0.1, 0.3] {
                match auto::tier_unlit(l, 1.0, p, n, frac * b) {
                    auto::Tier::Clipped => {
                        chosen += 1;
                        worst = worst.max((e - r).abs() / (frac * b));
                        assert!((e - r).abs() <= frac * b, "{p} {n}: clipped {e} vs reference {r}, allowance {}", frac * b);
                    }
                    auto::Tier::Near => near += 1,
                    t => panic!("{p} {n}: {t:?} for an unlit centre whose bound {b} exceeds the allowance"),
                }
            }
        });
    }
    eprintln!("clipped point chosen {chosen} times (near field {near}); worst error / allowance {worst:.3}");
    assert!(chosen > 200 && near > 20, "chosen {chosen}, near {near}: the poses miss the cases");
}

#[test]
fn no_allowance_no_clipped_point() {
    // A pixel lit only by luminaires whose centres are behind its horizon has E = 0 in the pre-pass,
    // so the allowance is 0: none of them may take the clipped point (whose error is a fraction of
    // its bound), and auto must equal its near-field tier there. Desk-side poses of the office's
    // round luminaire far enough for the point's 1 % model.
    let s = office();
    let l = &s.luminaires[2].luminaire;
    let c = l.centroid();
    let mut checked = 0;
    for k in [5.0, 8.0, 12.0] {
        for az in [0.0f64, 1.0, 2.0] {
            let d = DVec3::new(az.cos(), az.sin(), -1.0).normalize();
            let p = c + d * (k * l.diameter());
            // the centre just behind the horizon
            let to_c = (c - p).normalize();
            let perp = to_c.cross(DVec3::Z).normalize();
            let n = (to_c * -0.02 + perp * (1.0f64 - 0.0004).sqrt()).normalize();
            let Some(q) = Query::new(l, p, n) else { continue };
            if q.clipped.len() < 3 {
                continue;
            }
            assert_ne!(auto::tier_unlit(l, 1.0, p, n, 0.0), auto::Tier::Clipped, "{p} {n}");
            let (e, st) = auto::illuminance_scene_tol(&[(l, 1.0)], p, n, auto::TOLERANCE);
            assert_eq!(st.clipped, 0, "{p} {n}: {st:?}");
            let near = shading::illuminance(Method::CubatureAdaptive { levels: auto::NEAR_LEVELS }, l, p, n);
            assert_eq!(e, near, "{p} {n}");
            checked += 1;
        }
    }
    assert!(checked >= 6, "only {checked} poses");
}

#[test]
fn where_no_tier_is_within_the_tolerance_auto_takes_the_most_accurate() {
    // tight_focused.ies (a narrow beam) one to three sizes away: no tier is within 1 % (gauss5, the
    // best, 1.17 %), and the cubature's vertex and foot nodes err far more than the Gauss rules across
    // the beam's edge. The
    // single-luminaire `auto` (allowed 1 %) must come close to the best tier's error, not take the
    // one-level near tier as if it were exact (what the model of distance thresholds did).
    let ph = Arc::new(polylight::photometry::Photometry::load(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/tight_focused.ies")).unwrap());
    let l = Luminaire::new(ph, DVec3::new(0.0, 0.0, 3.0), DVec3::NEG_Z, DVec3::X, None, 16).unwrap();
    let (s, c) = (l.diameter(), l.centroid());
    let mut se = [0.0f64; 6]; // auto, point, gauss4, one level, two levels, gauss5
    let mut n = 0;
    for k in [1.5f64, 2.2, 3.0] {
        for el in [55.0f64, 70.0, 85.0] {
            for phi in [0.0f64, 30.0, 60.0, 90.0] {
                let (sa, ca) = el.to_radians().sin_cos();
                let (sp, cp) = phi.to_radians().sin_cos();
                let d = (l.c0 * cp + l.c90 * sp) * ca + l.nadir * sa;
                let (p, nn) = (c + d * (k * s), -d);
                let r = shading::illuminance(Method::Reference, &l, p, nn);
                if !(r > 0.0) {
                    continue;
                }
                let q = Query::new(&l, p, nn).unwrap();
                let v = [
                    shading::illuminance(Method::Auto { tol_permille: 10 }, &l, p, nn),
                    shading::point::eval(&q),
                    auto::gauss4(&q),
                    shading::illuminance(Method::CubatureAdaptive { levels: 1 }, &l, p, nn),
                    shading::illuminance(Method::CubatureAdaptive { levels: 2 }, &l, p, nn),
                    auto::gauss5(&q),
                ];
                for (e, x) in se.iter_mut().zip(v) {
                    *e += ((x - r) / r).powi(2);
                }
                n += 1;
            }
        }
    }
    let rms = se.map(|e| (e / n as f64).sqrt());
    eprintln!("RMS relative error over {n} points: auto {:.4}, point {:.4}, gauss4 {:.4}, one level {:.4}, two levels {:.4}, gauss5 {:.4}", rms[0], rms[1], rms[2], rms[3], rms[4], rms[5]);
    let best = rms[1..].iter().copied().fold(f64::INFINITY, f64::min);
    assert!(n >= 30, "{n} points");
    assert!(best > 0.01, "a tier is within 1 % here ({best}): the case tests nothing");
    assert!(rms[0] <= 1.25 * best, "auto {} against the best tier's {best}", rms[0]);
    assert!(rms[0] <= 0.6 * rms[3], "auto {} not well below the one-level tier's {}", rms[0], rms[3]);
}
