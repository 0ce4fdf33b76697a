//! IES LM-63 reader: hand-made files checked value by value, real files checked for flux, bad input
//! checked for one clear error naming line, token and field.
use polylight::photometry::{ies, Format, OpeningShape, Photometry, Symmetry};
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name)
}

fn load(name: &str) -> Photometry {
    let b = std::fs::read(data(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    ies::parse(&b).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn parse_str(s: &str) -> Result<Photometry, String> {
    ies::parse(s.as_bytes()).map_err(|e| e.to_string())
}

/// The value the generator (tests/data/gen_synthetic_ies.py) wrote for plane H, vertical angle V.
fn f(h: f64, v: f64) -> f64 {
    1000.0 + 10.0 * h + v
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// Checks I(C, V) == f(stored(C), V) for every C in `cs` and every stored V.
fn check_grid(p: &Photometry, cs: &[f64], vert: &[f64], stored: impl Fn(f64) -> f64, scale: f64) {
    for &c in cs {
        for &v in vert {
            let want = scale * f(stored(c), v);
            let got = p.intensity(c, v);
            assert!(close(got, want), "I({c}, {v}) = {got}, expected {want}");
        }
    }
}

#[test]
fn single_plane_is_rotational() {
    let p = load("synthetic_h0.ies");
    assert_eq!(p.format, Format::Ies);
    assert_eq!(p.version, "IESNA:LM-63-2002");
    assert_eq!(p.symmetry, Symmetry::Rotational);
    assert_eq!((p.file_c_planes, p.file_gamma_angles), (1, 5));
    assert_eq!(p.c_angles, vec![0.0]);
    let cs: Vec<f64> = (0..36).map(|i| i as f64 * 10.0).collect();
    check_grid(&p, &cs, &[0.0, 45.0, 90.0, 135.0, 180.0], |_| 0.0, 1.0);
    // between stored γ: linear
    assert!(close(p.intensity(77.0, 22.5), 0.5 * (f(0.0, 0.0) + f(0.0, 45.0))));
    assert_eq!(p.manufacturer, "polylight tests");
    assert_eq!(p.luminaire, "synthetic grid");
}

#[test]
fn quadrant_set_0_90() {
    let p = load("synthetic_h0_90.ies");
    assert_eq!(p.symmetry, Symmetry::Quadrant);
    assert_eq!((p.file_c_planes, p.file_gamma_angles), (4, 4));
    let want: Vec<f64> = (0..12).map(|i| i as f64 * 30.0).collect();
    assert_eq!(p.c_angles, want);
    let fold = |c: f64| {
        let c = c.rem_euclid(360.0);
        let c = if c > 180.0 { 360.0 - c } else { c };
        if c > 90.0 { 180.0 - c } else { c }
    };
    check_grid(&p, &want, &[0.0, 30.0, 60.0, 90.0], fold, 1.0);
    // mirrored explicitly: C120 = C60, C210 = C30, C330 = C30
    assert!(close(p.intensity(120.0, 30.0), f(60.0, 30.0)));
    assert!(close(p.intensity(210.0, 60.0), f(30.0, 60.0)));
    assert!(close(p.intensity(330.0, 0.0), f(30.0, 0.0)));
    // above the stored γ range: 0
    assert_eq!(p.intensity(0.0, 120.0), 0.0);
}

#[test]
fn bilateral_set_0_180() {
    let p = load("synthetic_h0_180.ies");
    assert_eq!(p.symmetry, Symmetry::C0C180);
    let want: Vec<f64> = (0..8).map(|i| i as f64 * 45.0).collect();
    assert_eq!(p.c_angles, want);
    check_grid(&p, &want, &[0.0, 30.0, 60.0, 90.0], |c| if c > 180.0 { 360.0 - c } else { c }, 1.0);
    assert!(close(p.intensity(270.0, 60.0), f(90.0, 60.0)));
    assert!(close(p.intensity(315.0, 30.0), f(45.0, 30.0)));
}

#[test]
fn bilateral_set_90_270() {
    let p = load("synthetic_h90_270.ies");
    assert_eq!(p.symmetry, Symmetry::C90C270);
    let want: Vec<f64> = (0..8).map(|i| i as f64 * 45.0).collect();
    assert_eq!(p.c_angles, want);
    // mirror about the 90–270 plane: C ↦ 180 − C
    let stored = |c: f64| {
        if c < 90.0 {
            180.0 - c
        } else if c > 270.0 {
            540.0 - c
        } else {
            c
        }
    };
    check_grid(&p, &want, &[0.0, 30.0, 60.0, 90.0], stored, 1.0);
    assert!(close(p.intensity(0.0, 30.0), f(180.0, 30.0)));
    assert!(close(p.intensity(45.0, 60.0), f(135.0, 60.0)));
    assert!(close(p.intensity(315.0, 90.0), f(225.0, 90.0)));
}

#[test]
fn full_set_with_360_drops_the_duplicate() {
    let p = load("synthetic_h0_360.ies");
    assert_eq!(p.symmetry, Symmetry::None);
    assert_eq!(p.file_c_planes, 5);
    assert_eq!(p.c_angles, vec![0.0, 90.0, 180.0, 270.0]);
    let v = [0.0, 30.0, 60.0, 90.0, 120.0, 150.0, 180.0];
    check_grid(&p, &[0.0, 90.0, 180.0, 270.0], &v, |c| c, 1.0);
    // between 270 and 360 the model interpolates towards the 0° plane
    assert!(close(p.intensity(315.0, 30.0), 0.5 * (f(270.0, 30.0) + f(0.0, 30.0))));
    // the synthetic table's planes disagree at γ = 0 and 180 (one direction each): one warning each
    // (docs/conventions.md, "The C/γ system"), and nothing else
    assert_eq!(p.warnings.len(), 2, "{:?}", p.warnings);
    assert!(p.warnings[0].starts_with("the C planes give 1000 to 3700 cd at γ = 0° (one direction, the nadir): the axis takes C0's 1000 cd"), "{}", p.warnings[0]);
    assert!(p.warnings[1].contains("at γ = 180° (one direction, the zenith)"), "{}", p.warnings[1]);
    // a real file's planes agree there: no such warning
    assert!(!load("ASA_15M_R2.ies").warnings.iter().any(|w| w.contains("one direction")));
}

#[test]
fn set_of_0_and_360_only_is_one_plane() {
    // ies_light_2.ies (RadeonProRender SDK, Apache-2.0): 181 vertical angles, horizontal angles 0 and 360.
    let p = load("ies_light_2.ies");
    assert_eq!(p.symmetry, Symmetry::None);
    assert_eq!((p.file_c_planes, p.file_gamma_angles), (2, 181));
    assert_eq!(p.c_angles, vec![0.0]);
    assert!(p.absolute);
    for c in [0.0, 90.0, 181.0, 359.0] {
        assert_eq!(p.intensity(c, 30.0), p.intensity(0.0, 30.0));
    }
}

#[test]
fn full_set_without_360() {
    let p = load("synthetic_h0_270.ies");
    assert_eq!(p.symmetry, Symmetry::None);
    assert_eq!(p.c_angles, vec![0.0, 90.0, 180.0, 270.0]);
    check_grid(&p, &[0.0, 90.0, 180.0, 270.0], &[0.0, 30.0, 60.0, 90.0], |c| c, 1.0);
    assert!(close(p.intensity(315.0, 60.0), 0.5 * (f(270.0, 60.0) + f(0.0, 60.0))));
}

#[test]
fn irregular_partial_set_wraps_around_the_gap() {
    let p = load("synthetic_irregular.ies");
    assert_eq!(p.symmetry, Symmetry::None);
    assert_eq!(p.c_angles, vec![0.0, 20.0, 45.0]);
    let v = [90.0, 120.0, 180.0];
    check_grid(&p, &[0.0, 20.0, 45.0], &v, |c| c, 1.0);
    // gap 45 → 360: linear between the 45° plane and the 0° plane
    let t = (200.0 - 45.0) / (360.0 - 45.0);
    assert!(close(p.intensity(200.0, 120.0), f(45.0, 120.0) + (f(0.0, 120.0) - f(45.0, 120.0)) * t));
    // uplight only: nothing below the horizontal
    assert_eq!(p.intensity(10.0, 45.0), 0.0);
    assert!(p.warnings.iter().any(|w| w.contains("no standard LM-63 set")), "{:?}", p.warnings);
}

#[test]
fn lm63_1986_file() {
    let p = load("synthetic_1986.ies");
    assert_eq!(p.version, "LM-63-1986");
    let labels: Vec<&str> = p.metadata.iter().filter(|(k, _)| k == "LABEL").map(|(_, v)| v.as_str()).collect();
    assert_eq!(labels, vec!["ACME LIGHTING  BY: HAND/1986", "DOWNLIGHT 100W", "-"]);
    // candela multiplier 2 and ballast-lamp photometric factor 0.5 (1986/1991) both applied
    assert_eq!(p.symmetry, Symmetry::Quadrant);
    check_grid(&p, &[0.0, 90.0], &[0.0, 30.0, 60.0, 90.0], |c| c, 2.0 * 0.5);
    assert_eq!(p.lamp_flux_lm, Some(50000.0));
    assert_eq!(p.stated_flux_lm, Some(25000.0));
}

#[test]
fn lm63_1991_applies_ballast_lamp_factor_1995_does_not() {
    let p = load("synthetic_1991.ies");
    assert_eq!(p.version, "IESNA91");
    assert!(close(p.intensity(0.0, 30.0), 0.5 * f(0.0, 30.0)));
    assert_eq!(p.manufacturer, "ACME");
    let p = load("synthetic_1995_future_use.ies");
    assert!(close(p.intensity(0.0, 30.0), f(0.0, 30.0)));
    assert!(p.warnings.iter().any(|w| w.contains("future-use")), "{:?}", p.warnings);
}

#[test]
fn lm63_2019_file_generation_type_is_not_a_multiplier() {
    let p = load("synthetic_2019.ies");
    assert_eq!(p.version, "IES:LM-63-2019");
    // ballast factor 0.9 applied; third value 1.10100 (file-generation type) not applied
    check_grid(&p, &[0.0, 90.0], &[0.0, 30.0, 60.0, 90.0], |c| c, 0.9);
    assert!(p.metadata.contains(&("FILE_GENERATION_TYPE".to_string(), "1.101".to_string())), "{:?}", p.metadata);
    assert_eq!(p.manufacturer, "ACME 2019 second line");
    assert_eq!(p.luminaire, "L2019");
    assert!(p.metadata.contains(&("LUMCAT".to_string(), "CAT-19".to_string())));
    assert_eq!(p.lamps[0].kind, "LED");
    assert!((p.stated_flux_lm.unwrap() - 45000.0).abs() < 1e-9);
}

#[test]
fn tilt_include_is_stored_and_reported() {
    let p = load("synthetic_tilt_include.ies");
    let md = |k: &str| p.metadata.iter().find(|(a, _)| a == k).map(|(_, v)| v.clone());
    assert_eq!(md("TILT").as_deref(), Some("INCLUDE"));
    assert_eq!(md("TILT_GEOMETRY").as_deref(), Some("1"));
    assert_eq!(md("TILT_ANGLES").as_deref(), Some("0 15 30 45 60 75 90"));
    assert_eq!(md("TILT_FACTORS").as_deref(), Some("1 0.95 0.94 0.9 0.88 0.87 0.94"));
    assert!(p.warnings.iter().any(|w| w.contains("TILT=INCLUDE: lamp-tilt factors for 0–90°") && w.contains("1 at 0°")), "{:?}", p.warnings);
    let t = p.tilt.as_ref().expect("the tilt table");
    assert_eq!((t.geometry, t.angles_deg.len(), t.factors.len()), (1, 7, 7));
    // linear between the angles, the end factors beyond them
    for (deg, f) in [(0.0, 1.0), (15.0, 0.95), (7.5, 0.975), (40.0, 0.94 + (0.90 - 0.94) * 10.0 / 15.0), (90.0, 0.94), (120.0, 0.94), (-5.0, 1.0)] {
        assert!((t.factor(deg) - f).abs() < 1e-12, "factor({deg}) = {} (expected {f})", t.factor(deg));
    }
    assert_eq!(t.factor(f64::NAN), 1.0);
    // the candela values are the file's, untilted: the table does not touch them
    check_grid(&p, &[0.0, 90.0], &[0.0, 30.0, 60.0, 90.0], |c| c, 1.0);
    // TILT=NONE files and every LDT file have no table
    assert!(load("ASA_15M_R2.ies").tilt.is_none());
}

#[test]
fn tilt_file_is_a_warning() {
    let p = load("synthetic_tilt_file.ies");
    assert!(p.warnings.iter().any(|w| w.contains("TILT=lamp_tilt.tlt") && w.contains("untilted")), "{:?}", p.warnings);
    check_grid(&p, &[0.0, 123.0], &[0.0, 30.0, 60.0, 90.0], |_| 0.0, 1.0);
}

#[test]
fn numbers_split_across_lines_commas_tabs_crlf() {
    let p = load("synthetic_split_tokens.ies");
    assert_eq!(p.symmetry, Symmetry::Quadrant);
    assert_eq!(p.gamma_angles, vec![0.0, 30.0, 60.0, 90.0]);
    check_grid(&p, &[0.0, 90.0, 180.0, 270.0], &[0.0, 30.0, 60.0, 90.0], |c| if c == 180.0 { 0.0 } else if c == 270.0 { 90.0 } else { c }, 1.0);
    assert!((p.opening.width_m - 0.5).abs() < 1e-12 && (p.opening.length_m - 0.25).abs() < 1e-12);
}

#[test]
fn feet_and_metres() {
    let ft = load("synthetic_feet.ies");
    let m = load("synthetic_metres.ies");
    assert_eq!(m.opening.shape, OpeningShape::Box);
    assert_eq!((m.opening.width_m, m.opening.length_m, m.opening.height_m), (2.0, 4.0, 1.0));
    assert!((ft.opening.width_m - 2.0 * 0.3048).abs() < 1e-12);
    assert!((ft.opening.length_m - 4.0 * 0.3048).abs() < 1e-12);
    assert!((ft.opening.height_m - 0.3048).abs() < 1e-12);
    // length lies along C0–C180 (docs/conventions.md)
    assert!((m.opening.extent_c0_m() - 4.0).abs() < 1e-12 && (m.opening.extent_c90_m() - 2.0).abs() < 1e-12);
}

#[test]
fn absolute_photometry() {
    let p = load("synthetic_absolute.ies");
    assert!(p.absolute);
    assert_eq!(p.lamp_flux_lm, None);
    assert_eq!(p.stated_flux_lm, None);
    check_grid(&p, &[0.0, 90.0], &[0.0, 30.0, 60.0, 90.0], |c| c, 1.0);
}

#[test]
fn type_b_is_resampled_to_type_c() {
    let p = load("synthetic_type_b.ies");
    p.validate().unwrap();
    assert_eq!((p.file_c_planes, p.file_gamma_angles), (19, 19));
    assert!(p.warnings.iter().any(|w| w.contains("type B")), "{:?}", p.warnings);
    // the generator wrote I(d) = 500 + 300 d_x + 100 d_y over the lower hemisphere
    let mut worst = 0.0f64;
    for ci in 0..36 {
        let c = ci as f64 * 10.0;
        for gi in 0..=17 {
            let g = gi as f64 * 5.0;
            let d = polylight::photometry::cgamma_to_direction(c, g);
            let want = 500.0 + 300.0 * d.x + 100.0 * d.y;
            let got = p.intensity(c, g);
            worst = worst.max((got - want).abs() / want);
        }
    }
    assert!(worst < 0.01, "worst relative error {worst}");
    // nothing above the horizontal (the type B table covers V −90..90)
    assert!(p.intensity(0.0, 120.0) == 0.0 && p.intensity(200.0, 170.0) == 0.0);
}

#[test]
fn type_a_and_b_tables_short_of_the_standard_ranges_say_what_reads_dark() {
    // the standard ranges (V −90…90, H −90…90 or 0…90 laterally symmetric): no coverage warning
    for name in ["synthetic_type_b.ies", "synthetic_type_a.ies"] {
        let p = load(name);
        assert!(!p.warnings.iter().any(|w| w.contains("do not span")), "{name}: {:?}", p.warnings);
    }
    // type B with vertical angles 0…90 and horizontal 0…90 (laterally symmetric): V < 0 is dark, said once
    let b = "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 3 2 2 2 0.2 0.2 0\n1 1 100\n0 45 90\n0 90\n100 100 100\n100 100 100\n";
    let p = parse_str(b).unwrap();
    let v: Vec<_> = p.warnings.iter().filter(|w| w.contains("do not span")).collect();
    assert_eq!(v.len(), 1, "{:?}", p.warnings);
    assert!(v[0].contains("type B vertical angles 0–90°") && v[0].contains("dark"), "{}", v[0]);
    // V < 0 is the C180 side of nadir (docs/conventions.md, type B's V turns nadir towards C0)
    assert!(p.intensity(0.0, 30.0) > 99.0 && p.intensity(180.0, 30.0) == 0.0, "{} {}", p.intensity(0.0, 30.0), p.intensity(180.0, 30.0));
    // type A whose horizontal angles stop at 45°: the horizontal range is named
    let a = "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 3 2 3 2 0.2 0.2 0\n1 1 100\n-90 0 90\n-45 45\n100 100 100\n100 100 100\n";
    let p = parse_str(a).unwrap();
    assert!(p.warnings.iter().any(|w| w.contains("type A horizontal angles -45–45° do not span −90…90°")), "{:?}", p.warnings);
}

#[test]
fn type_a_is_resampled_to_type_c() {
    let p = load("synthetic_type_a.ies");
    p.validate().unwrap();
    assert_eq!((p.file_c_planes, p.file_gamma_angles), (19, 19));
    assert!(p.warnings.iter().any(|w| w.contains("type A")), "{:?}", p.warnings);
    // the generator wrote I(d) = 500 + 300 d_x + 100 d_y over the half-space d_x ≥ 0 (H −90..90)
    let mut worst = 0.0f64;
    for ci in (-8..=8).map(|k| k as f64 * 10.0) {
        for gi in 0..=36 {
            let (c, g) = ((ci + 360.0) % 360.0, gi as f64 * 5.0);
            let d = polylight::photometry::cgamma_to_direction(c, g);
            let want = 500.0 + 300.0 * d.x + 100.0 * d.y;
            worst = worst.max((p.intensity(c, g) - want).abs() / want);
        }
    }
    assert!(worst < 0.01, "worst relative error {worst}");
    // LM-63-02 §3: photometric zero (H 0, V −90) is the nadir, the photometric horizontal (H 0, V 0) is
    // C0, horizontal angles run clockwise (the file's H = 90 row, 400 cd at V 0, is C270), and nothing lies behind the H range.
    let nadir = 500.0;
    assert!((p.intensity(0.0, 0.0) - nadir).abs() < 1e-6, "{}", p.intensity(0.0, 0.0));
    assert!((p.intensity(0.0, 90.0) - 800.0).abs() < 1e-6, "{}", p.intensity(0.0, 90.0));
    assert!((p.intensity(270.0, 90.0) - 400.0).abs() < 1e-6 && (p.intensity(90.0, 90.0) - 600.0).abs() < 1e-6);
    assert!(p.intensity(180.0, 90.0) == 0.0 && p.intensity(150.0, 60.0) == 0.0 && p.intensity(200.0, 120.0) == 0.0);
}

#[test]
fn type_a_from_zero_is_laterally_symmetric_and_matches_its_type_c_twin() {
    // One table, read as type C (C = −H, γ = V + 90) and as type A over H 0..90, V −90..90
    // (laterally symmetric): the same intensities wherever both are defined, and the same flux.
    let v_a = [-90.0, -60.0, -30.0, 0.0, 30.0, 60.0, 90.0];
    let h = [0.0, 45.0, 90.0];
    let cd = |hi: usize, vi: usize| 100.0 + 40.0 * vi as f64 + 15.0 * hi as f64 * (vi as f64 - 3.0).abs();
    let table = |hs: &[f64], vs: &[f64], ptype: u8| {
        let mut s = format!("IESNA:LM-63-2002\n[MANUFAC] twin\nTILT=NONE\n1 1000 1 {} {} {ptype} 2 0 0 0\n1 1 10\n", vs.len(), hs.len());
        s += &vs.iter().map(|v| v.to_string()).collect::<Vec<_>>().join(" ");
        s += "\n";
        s += &hs.iter().map(|v| v.to_string()).collect::<Vec<_>>().join(" ");
        s += "\n";
        for hi in 0..hs.len() {
            s += &(0..vs.len()).map(|vi| cd(hi, vi).to_string()).collect::<Vec<_>>().join(" ");
            s += "\n";
        }
        s
    };
    let a = polylight::photometry::Photometry::parse(table(&h, &v_a, 3).as_bytes()).unwrap();
    // type C twin: C = 0, 45, 90 ↔ H = 0, −45, −90 (quadrant symmetric, as H 0..90 is laterally)
    let g_c: Vec<f64> = v_a.iter().map(|v| v + 90.0).collect();
    let c = polylight::photometry::Photometry::parse(table(&h, &g_c, 1).as_bytes()).unwrap();
    for (cc, g) in [(0.0, 30.0), (45.0, 90.0), (315.0, 120.0), (80.0, 150.0), (280.0, 60.0), (10.0, 5.0)] {
        let (ia, ic) = (a.intensity(cc, g), c.intensity(cc, g));
        assert!((ia - ic).abs() <= 0.02 * ic, "C {cc} γ {g}: type A {ia}, type C {ic}");
    }
    // the type C twin has light all round (quadrant symmetry); type A H 0..90 only in front of C90–C270
    assert!(a.intensity(180.0, 90.0) == 0.0 && c.intensity(180.0, 90.0) > 0.0);
    assert!((a.intensity(30.0, 80.0) - a.intensity(330.0, 80.0)).abs() < 1e-9, "lateral symmetry");
}

/// A small LM-63-2002 file with the given width/length/height (metres) and optional version line.
fn with_dims(version: &str, w: f64, l: f64, h: f64) -> String {
    format!("{version}\n[MANUFAC] x\nTILT=NONE\n1 1000 1 2 1 1 2 {w} {l} {h}\n1 1 10\n0 90\n0\n100 50\n")
}

#[test]
fn opening_shapes_lm63_2019_table() {
    use OpeningShape::*;
    let cases: &[(f64, f64, f64, OpeningShape, [f64; 3])] = &[
        (0.0, 0.0, 0.0, Point, [0.0, 0.0, 0.0]),
        (0.3, 0.6, 0.0, Rectangle, [0.3, 0.6, 0.0]),
        (0.3, 0.6, 0.1, Box, [0.3, 0.6, 0.1]),
        (-0.2, -0.2, 0.0, Circle, [0.2, 0.2, 0.0]),
        (-0.2, -0.4, 0.0, Ellipse, [0.2, 0.4, 0.0]),
        (-0.2, -0.2, 0.3, VerticalCylinder, [0.2, 0.2, 0.3]),
        (-0.2, -0.4, 0.3, VerticalEllipticalCylinder, [0.2, 0.4, 0.3]),
        (-0.2, -0.2, -0.2, Sphere, [0.2, 0.2, 0.2]),
        (-0.2, -0.3, -0.4, Ellipsoid, [0.2, 0.3, 0.4]),
        (-0.1, 1.2, -0.1, HorizontalCylinderAlongLength, [0.1, 1.2, 0.1]),
        (-0.1, 1.2, -0.2, HorizontalEllipticalCylinderAlongLength, [0.1, 1.2, 0.2]),
        (1.2, -0.1, -0.1, HorizontalCylinderAlongWidth, [1.2, 0.1, 0.1]),
        (1.2, -0.1, -0.2, HorizontalEllipticalCylinderAlongWidth, [1.2, 0.1, 0.2]),
        (-0.2, 0.0, -0.2, VerticalCircle, [0.2, 0.0, 0.2]),
        (-0.2, 0.0, -0.3, VerticalEllipse, [0.2, 0.0, 0.3]),
        // pre-2002 circle "−d 0 0", accepted in 2002 files too
        (-0.15, 0.0, 0.0, Circle, [0.15, 0.15, 0.0]),
    ];
    for &(w, l, h, shape, [ew, el, eh]) in cases {
        for version in ["IESNA:LM-63-2002", "IES:LM-63-2019"] {
            let p = parse_str(&with_dims(version, w, l, h)).unwrap();
            let o = &p.opening;
            assert_eq!(o.shape, shape, "{version} {w} {l} {h}");
            assert!((o.width_m - ew).abs() < 1e-12 && (o.length_m - el).abs() < 1e-12 && (o.height_m - eh).abs() < 1e-12,
                "{version} {w} {l} {h}: {o:?}");
        }
    }
}

#[test]
fn opening_shapes_lm63_1995_table() {
    use OpeningShape::*;
    let cases: &[(f64, f64, f64, OpeningShape, [f64; 3])] = &[
        (-0.1, 0.0, 0.0, Circle, [0.1, 0.1, 0.0]),
        (-0.1, 0.0, -0.1, Sphere, [0.1, 0.1, 0.1]),
        (-0.1, 0.0, 0.05, VerticalCylinder, [0.1, 0.1, 0.05]),
        (0.0, 1.0, -0.1, HorizontalCylinderAlongLength, [0.1, 1.0, 0.1]),
        (1.0, 0.0, -0.1, HorizontalCylinderAlongWidth, [1.0, 0.1, 0.1]),
        (-0.2, 0.4, 0.0, Ellipse, [0.2, 0.4, 0.0]),
        (-0.2, 0.4, 0.1, VerticalEllipticalCylinder, [0.2, 0.4, 0.1]),
        (0.2, -0.4, -0.1, Ellipsoid, [0.2, 0.4, 0.1]),
    ];
    for &(w, l, h, shape, [ew, el, eh]) in cases {
        let p = parse_str(&with_dims("IESNA:LM-63-1995", w, l, h)).unwrap();
        let o = &p.opening;
        assert_eq!(o.shape, shape, "{w} {l} {h}");
        assert!((o.width_m - ew).abs() < 1e-12 && (o.length_m - el).abs() < 1e-12 && (o.height_m - eh).abs() < 1e-12, "{w} {l} {h}: {o:?}");
    }
    // a combination no table has: read as rectangle/box with a warning
    let p = parse_str(&with_dims("IESNA:LM-63-2002", -0.2, 0.4, 0.0)).unwrap();
    assert_eq!(p.opening.shape, OpeningShape::Rectangle);
    assert!(p.warnings.iter().any(|w| w.contains("sign combination")), "{:?}", p.warnings);
}

const GOOD: &str = "IESNA:LM-63-2002\n[MANUFAC] x\nTILT=NONE\n1 1000 1 3 2 1 2 0 0 0\n1 1 10\n0 45 90\n0 180\n100 80 0\n100 70 0\n";

#[test]
fn good_template_parses() {
    let p = parse_str(GOOD).unwrap();
    assert_eq!(p.symmetry, Symmetry::C0C180);
    assert!(p.warnings.is_empty(), "{:?}", p.warnings);
    // with a UTF-8 BOM, and as ISO-8859-1 with a byte that is not UTF-8
    let mut b = b"\xef\xbb\xbf".to_vec();
    b.extend_from_slice(GOOD.as_bytes());
    assert_eq!(ies::parse(&b).unwrap().version, "IESNA:LM-63-2002");
    let latin = GOOD.replace("[MANUFAC] x", "[MANUFAC] Iluminac\u{e3}o").replace('\u{e3}', "\u{1}");
    let mut b = latin.into_bytes();
    let i = b.iter().position(|&c| c == 1).unwrap();
    b[i] = 0xe3; // 'ã' in ISO-8859-1
    assert_eq!(ies::parse(&b).unwrap().manufacturer, "Iluminac\u{e3}o");
}

/// Replaces the `n`-th (1-based) token after the TILT line of GOOD.
fn replace_token(n: usize, with: &str) -> String {
    let (head, nums) = GOOD.split_at(GOOD.find("TILT=NONE\n").unwrap() + 10);
    let mut k = 0;
    let lines: Vec<String> = nums
        .lines()
        .map(|l| {
            l.split(' ')
                .map(|t| {
                    k += 1;
                    if k == n { with.to_string() } else { t.to_string() }
                })
                .collect::<Vec<_>>()
                .join(" ")
        })
        .collect();
    format!("{head}{}\n", lines.join("\n"))
}

fn expect_err(s: &str, parts: &[&str]) {
    let e = parse_str(s).err().unwrap_or_else(|| panic!("no error for:\n{s}"));
    for p in parts {
        assert!(e.contains(p), "error '{e}' lacks '{p}'");
    }
}

#[test]
fn errors_name_line_token_and_field() {
    // nV = 0.5: line 4, token 4
    expect_err(&replace_token(4, "0.5"), &["line 4, token 4: number of vertical angles is 0.5, expected a positive integer"]);
    expect_err(&replace_token(4, "abc"), &["line 4, token 4", "number of vertical angles is 'abc', expected a number"]);
    expect_err(&replace_token(4, "1e9"), &["line 4, token 4", "number of vertical angles", "at most 1801"]);
    expect_err(&replace_token(5, "100000"), &["line 4, token 5", "number of horizontal angles", "at most 3601"]);
    expect_err(&replace_token(5, "-1"), &["line 4, token 5", "number of horizontal angles is -1"]);
    expect_err(&replace_token(1, "-3.5"), &["line 4, token 1", "number of lamps is -3.5"]);
    expect_err(&replace_token(6, "7"), &["line 4, token 6", "photometric type is 7"]);
    expect_err(&replace_token(7, "3"), &["line 4, token 7", "units type is 3"]);
    expect_err(&replace_token(3, "NaN"), &["line 4, token 3", "candela multiplier is NaN", "not a finite number"]);
    expect_err(&replace_token(8, "inf"), &["line 4, token 8", "luminous opening width"]);
    // negative factors would make every intensity negative; absurd opening sizes (> 1 km)
    expect_err(&replace_token(3, "-2"), &["line 4, token 3", "candela multiplier is -2, expected ≥ 0"]);
    expect_err(&replace_token(11, "-1"), &["line 5, token 11", "ballast factor is -1, expected ≥ 0"]);
    expect_err(&replace_token(8, "1e300"), &["line 4, token 8", "luminous opening width is 1e300", "at most"]);
    expect_err(&replace_token(10, "-2000"), &["line 4, token 10", "luminous opening height is -2000"]);
    assert!(parse_str(&replace_token(9, "999")).is_ok(), "999 m is still a size");
    // angles: not ascending, out of range
    expect_err(&replace_token(16, "30"), &["line 6, token 16", "vertical angle 3 is 30", "not greater than the previous angle 45"]);
    expect_err(&replace_token(16, "200"), &["line 6, token 16", "vertical angle 3 is 200", "0 to 180"]);
    expect_err(&replace_token(18, "400"), &["line 7, token 18", "horizontal angle 2 is 400"]);
    expect_err(&replace_token(18, "0"), &["line 7, token 18", "horizontal angle 2 is 0", "not greater"]);
    // candela values
    expect_err(&replace_token(20, "x1"), &["line 8, token 20", "candela value at horizontal angle 0, vertical angle 45 is 'x1'"]);
    expect_err(&replace_token(24, "nan"), &["line 9, token 24", "candela value at horizontal angle 180, vertical angle 90", "not a finite number"]);
    expect_err(&replace_token(3, "1e300").replace("\n100 80 0", "\n1e300 80 0"), &["line 8, token 19", "not a finite number"]);
    expect_err(&GOOD.replace("\n100 80 0", "\n1e300 80 0"), &["line 8, token 19", "candela value at horizontal angle 0, vertical angle 0", "not a plausible intensity"]);
}

#[test]
fn ascending_error_message() {
    let e = parse_str(&replace_token(16, "30")).unwrap_err();
    assert_eq!(e, "line 6, token 16: vertical angle 3 is 30, not greater than the previous angle 45 (angles must ascend)");
}

#[test]
fn truncation_and_structure_errors() {
    // truncated inside the candela table
    let cut = &GOOD[..GOOD.len() - 6];
    expect_err(cut, &["line 9, token 23", "the file ends before candela value at horizontal angle 180, vertical angle 45"]);
    // truncated in line 10
    let cut = &GOOD[..GOOD.find("1 1000 1 3").unwrap() + 8];
    expect_err(cut, &["line 4, token 4", "ends before number of vertical angles"]);
    // a file that stops at the TILT line: the error names the TILT line
    expect_err("IESNA:LM-63-2002\n[MANUFAC] x\nTILT=NONE\n", &["line 3, token 1", "ends before number of lamps"]);
    // ends with a newline after the last complete line: names that line, not the empty one after it
    expect_err(&GOOD.replace("100 70 0\n", ""), &["line 8, token 22", "ends before candela value at horizontal angle 180, vertical angle 0"]);
    // no TILT line
    expect_err(&GOOD.replace("TILT=NONE\n", ""), &["no TILT= line"]);
    expect_err("", &["empty"]);
    expect_err("\n\n  \n", &["empty"]);
    // TILT=INCLUDE with a bad geometry / count
    expect_err(&GOOD.replace("TILT=NONE\n", "TILT=INCLUDE\n4\n1\n0\n1\n"), &["line 4, token 1", "lamp-to-luminaire geometry"]);
    expect_err(&GOOD.replace("TILT=NONE\n", "TILT=INCLUDE\n1\n99999999\n"), &["line 5, token 2", "tilt angle/factor pairs", "at most"]);
    // a factor beyond MAX_TILT_FACTOR (it is applied to a tilted luminaire's intensities)
    expect_err(&GOOD.replace("TILT=NONE\n", "TILT=INCLUDE\n1\n2\n0 90\n1 5e300\n"), &["line 7, token 6", "tilt multiplying factor 2", "expected 0 to 1000"]);
    // factors written as percentages load, applied as written, with a warning that says so
    let p = parse_str(&GOOD.replace("TILT=NONE\n", "TILT=INCLUDE\n1\n2\n0 90\n100 95\n")).unwrap();
    assert!(p.warnings.iter().any(|w| w.contains("factors reach 100") && w.contains("percentages")), "{:?}", p.warnings);
    assert_eq!(p.tilt.unwrap().factor(45.0), 97.5);
}

#[test]
fn odd_but_usable_values_warn() {
    // negative candela
    let p = parse_str(&GOOD.replace("100 70 0", "100 -7 0")).unwrap();
    assert!(p.warnings.iter().any(|w| w.contains("negative")), "{:?}", p.warnings);
    assert_eq!(p.intensity(180.0, 45.0), 0.0);
    // multiplier 0: its own warning, not a second one for the dark table
    let p = parse_str(&replace_token(3, "0")).unwrap();
    assert!(p.warnings.iter().any(|w| w.contains("multiplier is 0")), "{:?}", p.warnings);
    assert!(!p.warnings.iter().any(|w| w.contains("emits no light")), "{:?}", p.warnings);
    assert_eq!(p.max_cd(), 0.0);
    // a table of zeros (and negatives, read as 0): loads, says the luminaire emits no light
    let p = parse_str(&GOOD.replace("100 80 0\n100 70 0", "0 -3 0\n0 0 0")).unwrap();
    assert_eq!(p.max_cd(), 0.0);
    assert!(p.warnings.iter().any(|w| w.contains("emits no light")), "{:?}", p.warnings);
    assert!(!parse_str(GOOD).unwrap().warnings.iter().any(|w| w.contains("emits no light")));
    // one vertical angle: a single direction per plane
    let p = parse_str("IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 1 1 1 2 0.5 0.5 0\n1 1 10\n0\n0\n100\n").unwrap();
    assert!(p.warnings.iter().any(|w| w.contains("one gamma angle (0°)")), "{:?}", p.warnings);
    assert!(!parse_str(GOOD).unwrap().warnings.iter().any(|w| w.contains("one gamma angle")));
    // flux above the lamp flux by more than 5 %
    let p = parse_str(&replace_token(2, "10")).unwrap();
    assert!(p.warnings.iter().any(|w| w.contains("exceeds the lamp flux")), "{:?}", p.warnings);
    // a DOS end-of-file mark is no value
    let p = parse_str(&format!("{GOOD}\u{1a}")).unwrap();
    assert!(p.warnings.is_empty(), "{:?}", p.warnings);
    // extra values after the table
    let p = parse_str(&format!("{GOOD}1 2 3\n")).unwrap();
    assert!(p.warnings.iter().any(|w| w.contains("3 values after the candela table")), "{:?}", p.warnings);
}

/// Every real IES file: the copied MIT/Apache ones in tests/data and all of ../shared/photometry.
fn real_files() -> (Vec<PathBuf>, bool) {
    let mut v: Vec<PathBuf> = Vec::new();
    let mut add = |dir: &Path| {
        if let Ok(rd) = std::fs::read_dir(dir) {
            for e in rd.flatten() {
                let p = e.path();
                let name = p.file_name().unwrap().to_string_lossy().to_string();
                if p.extension().is_some_and(|x| x.eq_ignore_ascii_case("ies")) && !name.starts_with("synthetic_") {
                    v.push(p);
                }
            }
        }
    };
    add(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data"));
    let shared = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/photometry");
    let have_shared = shared.is_dir();
    if have_shared {
        add(&shared);
    } else {
        eprintln!("NOTE: {} is absent: only the IES files copied into tests/data were checked", shared.display());
    }
    v.sort();
    (v, have_shared)
}

/// Files whose header contradicts their own table (checked against other evidence, not skipped).
/// `Testlamp_Isym2_symmetryOverC0C180axis.ies` (luxpy, converted from the LDT of the same name): it
/// says 1 lamp × 102.52 lm, but its LDT twin states one set of 60 lamps with 6151 lm in all, and
/// 102.52 = 6151 / 60: the converter divided by the lamp count and then wrote 1 lamp. Its table
/// integrates to the LDT's 6151 lm (LOR 100 %), which is what this test checks for it.
fn known_inconsistent(name: &str) -> Option<f64> {
    (name == "Testlamp_Isym2_symmetryOverC0C180axis.ies").then_some(60.0 * 102.52)
}

#[test]
fn real_files_parse_and_their_flux_agrees() {
    let (files, _) = real_files();
    assert!(files.len() >= 12, "expected the real IES files, found {}", files.len());
    println!("{:<80} {:>10} {:>10} {:>10} {:>7}", "file", "flux_lm", "stated_lm", "lamp_lm", "ratio");
    for path in &files {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let bytes = std::fs::read(path).unwrap();
        let p = ies::parse(&bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
        p.validate().unwrap();
        let same = Photometry::parse(&bytes).unwrap();
        assert_eq!(same, p, "{name}: Photometry::parse detects the IES format");
        let f = p.flux_lm();
        assert!(f > 0.0 && f.is_finite(), "{name}: flux {f}");
        let ratio = p.stated_flux_lm.map(|s| f / s);
        println!(
            "{:<80} {:>10.1} {:>10} {:>10} {:>7}",
            name,
            f,
            p.stated_flux_lm.map(|v| format!("{v:.1}")).unwrap_or("-".into()),
            p.lamp_flux_lm.map(|v| format!("{v:.1}")).unwrap_or("-".into()),
            ratio.map(|r| format!("{r:.4}")).unwrap_or("-".into())
        );
        if let Some(twin) = known_inconsistent(&name) {
            assert!((f / twin - 1.0).abs() < 0.03, "{name}: {f} vs {twin}");
            assert!(p.warnings.iter().any(|w| w.contains("exceeds the lamp flux")), "{name}: {:?}", p.warnings);
            continue;
        }
        if p.absolute {
            assert_eq!((p.lamp_flux_lm, p.stated_flux_lm), (None, None), "{name}");
        } else {
            let lamp = p.lamp_flux_lm.unwrap();
            let stated = p.stated_flux_lm.unwrap();
            assert!(f <= 1.03 * lamp, "{name}: integrated {f} lm > lamp flux {lamp} lm");
            assert!(f <= 1.03 * stated, "{name}: integrated {f} lm > stated {stated} lm");
        }
        for (c, g) in [(0.0, 0.0), (45.0, 30.0), (90.0, 60.0), (200.0, 89.0), (300.0, 120.0)] {
            let i = p.intensity(c, g);
            assert!(i.is_finite() && i >= 0.0, "{name}: I({c},{g}) = {i}");
        }
    }
}

#[test]
fn absolute_real_files_match_their_stated_flux_elsewhere() {
    // The BEGA test lamp's LDT twin states 321 lm (absolute); the IES [LAMP] line says "321 lm,9 W";
    // OVNI's [LUMINAIRE] says 5300LM. Both IES files are absolute photometry.
    let shared = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/photometry");
    if !shared.is_dir() {
        eprintln!("NOTE: {} is absent: absolute-flux cross-check not run", shared.display());
        return;
    }
    for (name, lm) in [("Testlamp_Isym1_007cfb11e343e2f42e3b476be4ab684e.ies", 321.0), ("Indoor_60W_120G_5300LM_5000K_OVNI.ies", 5300.0)] {
        let p = ies::parse(&std::fs::read(shared.join(name)).unwrap()).unwrap();
        assert!(p.absolute, "{name}");
        assert!((p.flux_lm() / lm - 1.0).abs() < 0.03, "{name}: {} vs {lm}", p.flux_lm());
    }
}

#[test]
fn maxwell_cie_and_iesna_exports() {
    let shared = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/photometry");
    if !shared.is_dir() {
        eprintln!("NOTE: {} is absent: MAXWELL pair not checked", shared.display());
        return;
    }
    let stem = "S01.01.02.354_MAXWELL-8-T4_LUXEON_5050_Square_with_glass-MEASURED";
    let a = ies::parse(&std::fs::read(shared.join(format!("{stem}_IESNA.ies"))).unwrap()).unwrap();
    let b = ies::parse(&std::fs::read(shared.join(format!("{stem}_CIE.IES"))).unwrap()).unwrap();
    // Same grid, same header, same flux.
    assert_eq!((a.c_angles.clone(), a.gamma_angles.clone()), (b.c_angles.clone(), b.gamma_angles.clone()));
    assert_eq!((a.symmetry, a.opening.clone(), a.stated_flux_lm), (b.symmetry, b.opening.clone(), b.stated_flux_lm));
    assert!((a.flux_lm() / b.flux_lm() - 1.0).abs() < 1e-3, "{} vs {}", a.flux_lm(), b.flux_lm());
    // The two files' tables are the same measurement with the horizontal angles relabelled by 90°:
    // the CIE export's plane H + 90 is the IESNA export's plane H (both files say IESNA:LM-63-1995 and
    // have identical headers, so no reader can tell them apart). Checked node by node:
    let mut worst = 0.0f64;
    for &c in &a.c_angles {
        for &g in &a.gamma_angles {
            worst = worst.max((a.intensity(c, g) - b.intensity(c + 90.0, g)).abs());
        }
    }
    assert!(worst < 1e-9, "max difference {worst} cd");
    // and they are *not* identical without the relabelling
    let plain = a.candela.iter().zip(&b.candela).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    assert!(plain > 1.0, "{plain}");
}
