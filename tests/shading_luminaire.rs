//! Luminaire: the frame of docs/conventions.md, the polygon from the luminous area, and one clear
//! error naming the field for every kind of bad input.
mod common;
use common::*;
use glam::DVec3;
use polylight::luminaire::Luminaire;
use polylight::photometry::{OpeningShape, Photometry};
use std::f64::consts::PI;
use std::sync::Arc;

fn lam() -> Arc<Photometry> {
    Arc::new(Photometry::lambertian(1000.0, 0.6, 0.3))
}

fn err(r: Result<Luminaire, String>) -> String {
    r.err().expect("expected an error")
}

#[test]
fn frame_and_default_polygon() {
    let l = Luminaire::new(lam(), DVec3::new(1.0, 2.0, 3.0), DVec3::new(0.0, 0.0, -2.0), DVec3::new(1.0, 0.0, 0.5), None, 16).unwrap();
    assert!((l.nadir - DVec3::NEG_Z).length() < 1e-15);
    assert!((l.c0 - DVec3::X).length() < 1e-15, "c0 orthogonalised: {}", l.c0);
    assert!((l.c90 - DVec3::Y).length() < 1e-15, "c90 = c0 × nadir = +Y: {}", l.c90);
    assert_eq!(l.to_local(DVec3::new(0.0, 0.0, 1.0)), DVec3::Z);
    assert_eq!(l.to_local(DVec3::new(0.0, 1.0, 0.0)), DVec3::Y);
    // rectangle: 0.6 m along c0, 0.3 m along c90, winding counter-clockwise around +nadir
    assert_eq!(l.polygon.len(), 4);
    assert!((l.area_m2 - 0.18).abs() < 1e-15);
    let xs: Vec<f64> = l.polygon.iter().map(|p| (p.x - 1.0).abs()).collect();
    let ys: Vec<f64> = l.polygon.iter().map(|p| (p.y - 2.0).abs()).collect();
    assert!(xs.iter().all(|x| (x - 0.3).abs() < 1e-15) && ys.iter().all(|y| (y - 0.15).abs() < 1e-15));
    let nn = polylight::shading::geometry::newell_normal(&l.polygon);
    assert!(nn.dot(l.nadir) > 0.0, "winding: Newell normal along +nadir");
    // intensity towards the nadir and the horizontal
    assert!((l.intensity_towards(DVec3::NEG_Z) - 1000.0).abs() < 1e-9);
    assert!(l.intensity_towards(DVec3::X) < 1e-9);
    assert_eq!(l.intensity_towards(DVec3::Z), 0.0);
    assert!(l.warnings.is_empty());
}

#[test]
fn c_sense_follows_conventions() {
    // A file brighter at C90 than at C0: the light must go towards c0 × nadir.
    let ph = Arc::new(grid(|c, g| if g <= 90.0 { 100.0 + 900.0 * (c.to_radians().sin()).max(0.0) } else { 0.0 }, 15.0, 5.0, 0.2, 0.2));
    let l = Luminaire::new(ph, DVec3::ZERO, DVec3::NEG_Z, DVec3::X, None, 16).unwrap();
    let c90 = DVec3::new(0.0, 1.0, -1.0).normalize();
    let c270 = DVec3::new(0.0, -1.0, -1.0).normalize();
    assert!(l.intensity_towards(c90) > 900.0 && l.intensity_towards(c270) < 101.0);
}

#[test]
fn circles_points_and_explicit_polygons() {
    let c = Arc::new(circular(Photometry::lambertian(1.0, 0.5, 0.5)));
    for n in [3, 8, 16, 64] {
        let l = Luminaire::new(c.clone(), DVec3::ZERO, DVec3::NEG_Z, DVec3::X, None, n).unwrap();
        assert_eq!(l.polygon.len(), n);
        assert!((l.area_m2 - PI * 0.0625).abs() < 1e-12, "{n}-gon area {}", l.area_m2);
    }
    assert_eq!(Luminaire::new(c.clone(), DVec3::ZERO, DVec3::NEG_Z, DVec3::X, None, 0).unwrap().polygon.len(), 16);
    // ellipse: equal area π/4·l·w
    let mut e = Photometry::lambertian(1.0, 0.8, 0.2);
    e.opening.shape = OpeningShape::Ellipse;
    let l = Luminaire::new(Arc::new(e), DVec3::ZERO, DVec3::NEG_Z, DVec3::X, None, 16).unwrap();
    assert!((l.area_m2 - PI / 4.0 * 0.16).abs() < 1e-12);
    // point: a 1 cm square with a warning
    let mut p = Photometry::lambertian(1.0, 0.0, 0.0);
    p.opening.shape = OpeningShape::Point;
    let l = Luminaire::new(Arc::new(p), DVec3::ZERO, DVec3::NEG_Z, DVec3::X, None, 16).unwrap();
    assert!((l.area_m2 - 1e-4).abs() < 1e-15 && l.warnings.len() == 1, "{:?}", l.warnings);
    // a line (an IES rectangle of zero width): a strip of its length, 1 cm wide, along C0
    let line = Photometry::lambertian(1.0, 1.2, 0.0);
    assert_eq!(line.opening.shape, OpeningShape::Rectangle);
    let l = Luminaire::new(Arc::new(line), DVec3::ZERO, DVec3::NEG_Z, DVec3::Y, None, 16).unwrap();
    assert!((l.area_m2 - 0.012).abs() < 1e-12, "{}", l.area_m2);
    let ext = |d: DVec3| l.polygon.iter().map(|p| p.dot(d)).fold(f64::MIN, f64::max) * 2.0;
    assert!((ext(DVec3::Y) - 1.2).abs() < 1e-12 && (ext(DVec3::X) - 0.01).abs() < 1e-12, "{:?}", l.polygon);
    assert!(l.warnings.iter().any(|w| w.contains("strip")), "{:?}", l.warnings);
    // explicit polygon, clockwise seen from the nadir side: accepted and re-wound
    let tri = vec![DVec3::new(0.0, 0.0, 3.0), DVec3::new(0.0, 1.0, 3.0), DVec3::new(1.0, 0.0, 3.0)];
    let l = Luminaire::new(lam(), DVec3::new(0.3, 0.3, 3.0), DVec3::NEG_Z, DVec3::X, Some(tri), 16).unwrap();
    assert!((l.area_m2 - 0.5).abs() < 1e-15);
    assert!(polylight::shading::geometry::newell_normal(&l.polygon).dot(l.nadir) > 0.0);
}

#[test]
fn bad_input_names_the_field() {
    let o = DVec3::ZERO;
    let z = DVec3::NEG_Z;
    let x = DVec3::X;
    let cases: Vec<(Result<Luminaire, String>, &str)> = vec![
        (Luminaire::new(lam(), DVec3::new(f64::NAN, 0.0, 0.0), z, x, None, 16), "luminaire.position"),
        (Luminaire::new(lam(), o, DVec3::ZERO, x, None, 16), "luminaire.nadir is [0,0,0]"),
        (Luminaire::new(lam(), o, DVec3::new(0.0, f64::INFINITY, 0.0), x, None, 16), "luminaire.nadir"),
        (Luminaire::new(lam(), o, z, DVec3::ZERO, None, 16), "luminaire.c0 is [0,0,0]"),
        (Luminaire::new(lam(), o, z, DVec3::new(0.0, 0.0, 5.0), None, 16), "parallel"),
        (Luminaire::new(lam(), o, z, x, None, 2), "ngon"),
        (Luminaire::new(lam(), o, z, x, Some(vec![o, DVec3::X]), 16), "at least 3"),
        (Luminaire::new(lam(), o, z, x, Some(vec![o, DVec3::X, DVec3::new(2.0, 0.0, 0.0)]), 16), "zero area"),
        (Luminaire::new(lam(), o, z, x, Some(vec![o, DVec3::X, DVec3::new(0.0, 1.0, 0.5)]), 16), "luminaire.polygon[2]"),
        (
            Luminaire::new(lam(), o, z, x, Some(vec![o, DVec3::new(1.0, 0.0, 0.0), DVec3::new(0.2, 0.2, 0.0), DVec3::new(0.0, 1.0, 0.0)]), 16),
            "not convex",
        ),
        (
            // a self-intersecting "bow tie"
            Luminaire::new(lam(), o, z, x, Some(vec![o, DVec3::new(1.0, 1.0, 0.0), DVec3::new(1.0, 0.0, 0.0), DVec3::new(0.0, 1.0, 0.0)]), 16),
            "luminaire.polygon",
        ),
        (Luminaire::new(lam(), o, z, x, Some(vec![o, o, DVec3::X, DVec3::Y]), 16), "repeats"),
        (Luminaire::new(lam(), o, z, x, Some(vec![o, DVec3::new(f64::NAN, 0.0, 0.0), DVec3::Y]), 16), "luminaire.polygon[1]"),
        // a pose too far out to keep its polygon's digits, a polygon too small to be one
        (Luminaire::new(lam(), DVec3::new(1e300, 0.0, 0.0), z, x, None, 16), "luminaire.position is [1e300,0,0] (farther than"),
        (Luminaire::new(lam(), o, z, x, Some(vec![DVec3::new(-1e200, 0.0, 0.0), DVec3::new(1e200, 0.0, 0.0), DVec3::new(0.0, 1e200, 0.0)]), 16), "luminaire.polygon[0]"),
        (Luminaire::new(lam(), o, z, x, Some(vec![o, DVec3::new(1e-200, 0.0, 0.0), DVec3::new(0.0, 1e-200, 0.0)]), 16), "1e-200 m across"),
    ];
    for (i, (r, want)) in cases.into_iter().enumerate() {
        let e = err(r);
        assert!(e.contains(want), "case {i}: '{e}' should name '{want}'");
    }
    // a pentagram (all turns one way, total turn 4π)
    let star: Vec<DVec3> = (0..5).map(|k| {
        let a = (k * 2) as f64 * std::f64::consts::TAU / 5.0;
        DVec3::new(a.cos(), a.sin(), 0.0)
    }).collect();
    let e = err(Luminaire::new(lam(), o, z, x, Some(star), 16));
    assert!(e.contains("luminaire.polygon"), "{e}");
}

#[test]
fn directions_of_any_scale_are_directions() {
    // a nadir or normal of tiny (or huge) length is still a direction: its length would underflow
    let p = DVec3::new(0.1, 0.05, -1.0);
    let a = Luminaire::new(lam(), DVec3::ZERO, DVec3::NEG_Z, DVec3::X, None, 16).unwrap();
    let b = Luminaire::new(lam(), DVec3::ZERO, DVec3::new(0.0, 0.0, -1e-300), DVec3::new(1e300, 0.0, 0.0), None, 16).unwrap();
    assert_eq!(a.nadir, b.nadir);
    assert_eq!(a.c0, b.c0);
    use polylight::shading::{self, Method};
    for m in [Method::Cubature, Method::Reference, Method::Auto { tol_permille: 10 }] {
        let e = shading::illuminance(m, &a, p, DVec3::Z);
        assert!(e > 0.0);
        assert_eq!(shading::illuminance(m, &a, p, DVec3::new(0.0, 0.0, 1e-300)), e, "{}", m.label());
        assert_eq!(shading::illuminance(m, &a, p, DVec3::new(0.0, 0.0, 1e300)), e, "{}", m.label());
    }
}

/// docs/conventions.md "Aiming": the two angles and the pose they make, both ways.
#[test]
fn aimed_pose_and_its_inverse() {
    use polylight::luminaire::{aim_of, aimed_pose};
    let near = |a: DVec3, b: DVec3| (a - b).length() < 1e-12;
    // untilted: rotateLuminaire's pose for a downward luminaire
    let (n, c0) = aimed_pose(90.0, 0.0).unwrap();
    assert!(near(n, DVec3::NEG_Z) && near(c0, DVec3::Y), "{n} {c0}");
    // tilted 30° towards C0 = +X: the nadir leans to +X, C90 stays +Y
    let (n, c0) = aimed_pose(0.0, 30.0).unwrap();
    let (s, c) = (30f64.to_radians().sin(), 30f64.to_radians().cos());
    assert!(near(n, DVec3::new(s, 0.0, -c)) && near(c0, DVec3::new(c, 0.0, s)), "{n} {c0}");
    let l = Luminaire::new(lam(), DVec3::new(1.0, 2.0, 2.5), n, c0, None, 16).unwrap();
    assert!((l.c90 - DVec3::Y).length() < 1e-12, "C90 is the tilt axis: {}", l.c90);
    // the intensity of γ = 0 now leaves along the tilted nadir, γ = 90° at C0 points up-and-along
    assert!(near(l.to_local(n), DVec3::NEG_Z));
    // no −0 components (JSON would carry them): rotation 180 pointing down is exactly [0, 0, −1]
    let (n, c0) = aimed_pose(180.0, 0.0).unwrap();
    assert!(n.to_array().iter().chain(c0.to_array().iter()).all(|v| !(*v == 0.0 && v.is_sign_negative())), "{n:?} {c0:?}");
    // straight up and aimed horizontally
    let (n, c0) = aimed_pose(180.0, 180.0).unwrap();
    assert!(near(n, DVec3::Z) && near(c0, DVec3::X), "{n} {c0}");
    let (n, _) = aimed_pose(-90.0, 90.0).unwrap();
    assert!(near(n, DVec3::NEG_Y), "{n}");
    // the inverse over a grid of angles, each pose unit and orthogonal
    for r in (-175..=180).step_by(25) {
        for t in (-175..=180).step_by(25) {
            let (r, t) = (r as f64, t as f64);
            let (n, c0) = aimed_pose(r, t).unwrap();
            assert!((n.length() - 1.0).abs() < 1e-12 && (c0.length() - 1.0).abs() < 1e-12 && n.dot(c0).abs() < 1e-12);
            assert!(c0.cross(n).z.abs() < 1e-12, "C90 horizontal");
            let (r2, t2) = aim_of(n * 3.0, c0 * 0.5);
            // at t = 0 and 180 the pose fixes r; elsewhere too (C90 = Z × h gives h for any t)
            assert!((r2 - r).abs() < 1e-9 && (t2 - t).abs() < 1e-9, "({r}, {t}) → ({r2}, {t2})");
        }
    }
    // a rolled pose (C90 not horizontal) answers its nearest aim; C90 vertical: the nadir's azimuth, 90°
    let (r, t) = aim_of(DVec3::new(0.0, 0.0, -1.0), DVec3::new(1.0, 1.0, 0.0));
    assert!((r - 45.0).abs() < 1e-9 && t.abs() < 1e-9, "({r}, {t})");
    let (r, t) = aim_of(DVec3::NEG_Y, DVec3::Z);
    assert!((r + 90.0).abs() < 1e-9 && (t - 90.0).abs() < 1e-9, "({r}, {t})");
    let (r, t) = aim_of(DVec3::new(1.0, 0.0, -1.0), DVec3::new(0.3, 1.0, 0.3));
    assert!(r.is_finite() && t.is_finite() && (t - 45.0).abs() < 20.0, "({r}, {t})");
    // bad angles: one error naming the angle
    assert!(aimed_pose(f64::NAN, 0.0).unwrap_err().starts_with("rotation NaN"));
    assert!(aimed_pose(0.0, f64::INFINITY).unwrap_err().starts_with("tilt inf"));
}

/// IES TILT=INCLUDE (docs/conventions.md "Lamp tilt"): a luminaire tilted by t from straight down has
/// every intensity × the file's factor at t, so every method's illuminance is that factor times the
/// same luminaire's from the file with TILT=NONE; untilted (factor 1 at 0°) nothing changes.
#[test]
fn tilt_include_scales_every_method_by_the_factor_at_the_pose_tilt() {
    use polylight::shading::{self, Method};
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let text = std::fs::read_to_string(dir.join("synthetic_tilt_include.ies")).unwrap();
    let block = "TILT=INCLUDE\n1\n7\n0 15 30 45\n60 75 90\n1.0 .95 .94 .90 .88 .87 .94\n";
    assert!(text.contains(block), "the test file's tilt block changed");
    let tilted = Arc::new(Photometry::parse(text.as_bytes()).unwrap());
    let none = Arc::new(Photometry::parse(text.replace(block, "TILT=NONE\n").as_bytes()).unwrap());
    assert!(none.tilt.is_none() && tilted.tilt.is_some());
    let pos = DVec3::new(1.0, 2.0, 2.5);
    // (tilt from straight down in degrees, expected factor): the table, between its angles, past its end
    for (t, f) in [(0.0, 1.0), (30.0, 0.94), (40.0, 0.94 + (0.90 - 0.94) * 10.0 / 15.0), (90.0, 0.94), (150.0, 0.94)] {
        let (nadir, c0) = polylight::luminaire::aimed_pose(0.0, t).unwrap();
        let a = Luminaire::new(tilted.clone(), pos, nadir, c0, None, 16).unwrap();
        let b = Luminaire::new(none.clone(), pos, nadir, c0, None, 16).unwrap();
        assert!((a.tilt_factor - f).abs() < 1e-9, "tilt {t}°: factor {} (expected {f})", a.tilt_factor);
        assert_eq!(b.tilt_factor, 1.0);
        assert_eq!(a.warnings.iter().any(|w| w.starts_with("TILT=INCLUDE: tilted")), f != 1.0, "{:?}", a.warnings);
        let d = -nadir;
        assert!((a.intensity_towards(-d) - f * b.intensity_towards(-d)).abs() <= 1e-12 * b.intensity_towards(-d).abs().max(1.0));
        // points in front of the tilted luminaire, their normals facing it, near and far
        let pts = [(pos + nadir * 0.3 + c0 * 0.1, d), (pos + nadir * 2.0 - c0 * 0.7, (d + DVec3::Z * 0.3).normalize()), (pos + nadir * 0.02, d)];
        for (p, n) in pts {
            let ea = shading::illuminance_many(&Method::all(), &a, p, n);
            let eb = shading::illuminance_many(&Method::all(), &b, p, n);
            for ((m, x), y) in Method::all().iter().zip(&ea).zip(&eb) {
                assert!(*y > 0.0, "{}: no light at {p} (tilt {t}°)", m.name());
                assert!((x - f * y).abs() <= 1e-9 * y, "{} at tilt {t}°: {x} vs {f} × {y}", m.name());
            }
            // auto over a scene of both: the tilted luminaire's share × f, the budget alike
            let (sa, _) = shading::auto::illuminance_scene(&[(&a, 0.5)], p, n);
            let (sb, _) = shading::auto::illuminance_scene(&[(&b, 0.5 * f)], p, n);
            assert!((sa - sb).abs() <= 1e-9 * sb, "auto scene: {sa} vs {sb}");
            let (ba, bb) = (shading::auto::bound(&a, 1.0, p, n), shading::auto::bound(&b, 1.0, p, n));
            assert!(if bb.is_finite() { (ba - f * bb).abs() <= 1e-9 * bb } else { ba == bb }, "bound {ba} vs {f} × {bb}");
        }
    }
}

/// The luminous polygon's luminance L(ω) = I(ω)/(A·|cos θ_out|) (docs/conventions.md): a Lambertian
/// emitter I = I0·cos γ is equally bright from every direction it lights, I0/A; a downlight is dark
/// beyond its cut-off and above its plane; edge-on, on the polygon and with a zero-area polygon the
/// value stays finite and non-negative. `ray_hit` finds the polygon along a ray, or nothing beside it.
#[test]
fn luminance_towards_the_eye_and_the_ray_hit() {
    let pos = DVec3::new(1.0, 2.0, 2.5);
    let lum = lambert_lum(1000.0, 0.6, 0.3, pos);
    let want = 1000.0 / (0.6 * 0.3);
    let x = pos + DVec3::new(0.1, -0.05, 0.0);
    for (k, eye) in [DVec3::new(1.0, 2.0, 0.0), DVec3::new(3.0, 0.5, 1.2), DVec3::new(-4.0, 2.0, 2.4), DVec3::new(1.2, 2.1, 2.49)].into_iter().enumerate() {
        let l = lum.luminance_towards(x, eye);
        assert!((l - want).abs() <= 2e-3 * want, "eye {k}: {l} against I0/A = {want}");
    }
    // above the plane (γ > 90°: I = 0) and edge-on (in the plane)
    assert_eq!(lum.luminance_towards(x, DVec3::new(1.0, 2.0, 3.0)), 0.0);
    let edge = lum.luminance_towards(x, DVec3::new(5.0, 2.0, 2.5));
    assert!(edge.is_finite() && edge >= 0.0, "{edge}");
    assert_eq!(lum.luminance_towards(x, x), 0.0);
    // a 60° cut-off: lit at 40°, dark at 70°
    let cut = Luminaire::new(Arc::new(profile(|g| if g < 60.0 { 800.0 } else { 0.0 }, 1.0, 0.4, 0.4)), pos, DVec3::NEG_Z, DVec3::X, None, 16).unwrap();
    let at = |deg: f64| pos + DVec3::new(deg.to_radians().sin(), 0.0, -deg.to_radians().cos()) * 3.0;
    assert!((cut.luminance_towards(pos, at(40.0)) - 800.0 / (0.16 * 40f64.to_radians().cos())).abs() < 1.0);
    assert_eq!(cut.luminance_towards(pos, at(70.0)), 0.0);
    // the ray: through the polygon from below, beside it, parallel to it, away from it
    let eye = DVec3::new(1.0, 2.0, 0.5);
    let t = lum.ray_hit(eye, (x - eye).normalize()).expect("the ray meets the polygon");
    assert!((t - (x - eye).length()).abs() < 1e-9, "{t}");
    assert_eq!(lum.ray_hit(eye, (pos + DVec3::new(0.5, 0.0, 0.0) - eye).normalize()), None);
    assert_eq!(lum.ray_hit(DVec3::new(0.0, 2.0, 2.5), DVec3::X), None);
    assert_eq!(lum.ray_hit(eye, DVec3::NEG_Z), None);
}
