//! `polylight shade`: JSON lines in, one JSON line out per query, in order; bad lines answered with
//! {"error": …} naming the field, and the next line still answered.
use serde_json::Value;
use std::io::Write;
use std::process::{Command, Stdio};
use std::sync::Arc;

fn shade(input: &str) -> (Vec<Value>, i32) {
    let (lines, _, code) = shade_bytes(input.as_bytes());
    (lines, code)
}

fn data(name: &str) -> String {
    format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn bad_lines_get_an_error_naming_the_field_and_the_next_line_is_answered() {
    let f = data("bollard.ies");
    let input = [
        "not json".to_string(),
        "".to_string(),
        r#"{"luminaire": {"position": [0,0,3]}, "point": [0,0,0], "normal": [0,0,1]}"#.to_string(),
        format!(r#"{{"photometry": "{f}", "luminaire": {{"position": [0,0]}}, "point": [0,0,0], "normal": [0,0,1]}}"#),
        format!(r#"{{"photometry": "{f}", "luminaire": {{"position": [0,0,3]}}, "point": [0,0,0], "normal": [0,0,0]}}"#),
        format!(r#"{{"photometry": "{f}", "luminaire": {{"position": [0,0,3]}}, "point": [0,0,"x"], "normal": [0,0,1]}}"#),
        format!(r#"{{"photometry": "{f}", "luminaire": {{"position": [0,0,3]}}, "point": [0,0,0], "normal": [0,0,1], "methods": ["bogus"]}}"#),
        r#"{"photometry": "/nonexistent/x.ldt", "luminaire": {"position": [0,0,3]}, "point": [0,0,0], "normal": [0,0,1]}"#.to_string(),
    ]
    .join("\n");
    let (out, code) = shade(&input);
    assert_eq!(code, 0);
    let want = ["line 1", "photometry", "luminaire.position", "normal", "point", "methods[0]", "x.ldt"];
    assert_eq!(out.len(), want.len(), "{out:?}");
    for (o, w) in out.iter().zip(want) {
        let e = o["error"].as_str().unwrap_or_else(|| panic!("expected an error: {o}"));
        assert!(e.contains(w), "'{e}' should name '{w}'");
    }
    assert!(out[2]["error"].as_str().unwrap().starts_with("line 4:"), "{}", out[2]);
}

#[test]
fn answers_every_method_in_order_and_matches_the_library() {
    use glam::DVec3;
    use polylight::luminaire::Luminaire;
    use polylight::photometry::Photometry;
    use polylight::shading::{self, Method};
    let f = data("eulumdat-luminance_sample_01.ldt");
    let g = data("bollard.ies");
    let lines = [
        format!(r#"{{"photometry": "{f}", "luminaire": {{"position": [1,2,3]}}, "point": [1.2,2.1,0.5], "normal": [0,0,1]}}"#),
        format!(r#"{{"photometry": "{f}", "luminaire": {{"position": [1,2,3], "nadir": [0,0,-1], "c0": [0,1,0], "polygon": [[0.8,1.8,3],[1.2,1.8,3],[1.2,2.2,3],[0.8,2.2,3]]}}, "point": [1.5,2,2.9], "normal": [-1,0,0.2], "methods": ["cubature", "mc:64", "reference"]}}"#),
        "garbage {".to_string(),
        format!(r#"{{"photometry": "{g}", "luminaire": {{"position": [0,0,1]}}, "point": [0.3,0,1], "normal": [-1,0,0], "methods": ["all"]}}"#),
        format!(r#"{{"photometry": "{f}", "luminaire": {{"position": [0,0,3], "nadir": [0,0,0]}}, "point": [0,0,0], "normal": [0,0,1]}}"#),
        format!(r#"{{"photometry": "{f}", "luminaire": {{"position": [0,0,3], "polygon": [[0,0,3],[1,0,3],[2,0,3]]}}, "point": [0,0,0], "normal": [0,0,1]}}"#),
    ];
    let (out, code) = shade(&lines.join("\n"));
    assert_eq!(code, 0);
    assert_eq!(out.len(), 6, "{out:?}");
    // line 1: every method (issue 3's 10, then issue 6's cubature-adaptive and auto), keyed by name
    let o = out[0]["illuminance_lx"].as_object().unwrap_or_else(|| panic!("{}", out[0]));
    let keys: Vec<&str> = o.keys().map(|k| k.as_str()).collect();
    let want: Vec<String> = Method::all().iter().map(|m| m.name()).collect();
    assert_eq!(keys.len(), Method::all().len());
    for k in ["point", "structured", "mrp", "closest", "cubature-eq9", "cubature", "cubature-dotout", "mc", "reference", "lambert"] {
        assert!(keys.contains(&k), "{k} missing in {keys:?}");
    }
    for w in &want {
        assert!(keys.contains(&w.as_str()), "{w} missing in {keys:?}");
    }
    let ph = Arc::new(Photometry::load(std::path::Path::new(&f)).unwrap());
    let lum = Luminaire::new(ph.clone(), DVec3::new(1.0, 2.0, 3.0), DVec3::NEG_Z, DVec3::X, None, 16).unwrap();
    for m in Method::all() {
        let e = shading::illuminance(m, &lum, DVec3::new(1.2, 2.1, 0.5), DVec3::Z);
        let got = o[&m.name()].as_f64().unwrap();
        assert!((got - e).abs() <= 1e-12 * e.abs().max(1e-300), "{}: {got} vs {e}", m.name());
        assert!(e > 0.0);
    }
    // line 2: the asked methods only, "mc:64" stays "mc:64"
    let o2 = out[1]["illuminance_lx"].as_object().unwrap_or_else(|| panic!("{}", out[1]));
    assert_eq!(o2.keys().cloned().collect::<std::collections::BTreeSet<_>>(), ["cubature", "mc:64", "reference"].iter().map(|s| s.to_string()).collect());
    let poly = vec![DVec3::new(0.8, 1.8, 3.0), DVec3::new(1.2, 1.8, 3.0), DVec3::new(1.2, 2.2, 3.0), DVec3::new(0.8, 2.2, 3.0)];
    let lum2 = Luminaire::new(ph, DVec3::new(1.0, 2.0, 3.0), DVec3::NEG_Z, DVec3::Y, Some(poly), 16).unwrap();
    let r = shading::illuminance(Method::Reference, &lum2, DVec3::new(1.5, 2.0, 2.9), DVec3::new(-1.0, 0.0, 0.2));
    assert!((o2["reference"].as_f64().unwrap() - r).abs() <= 1e-12 * r);
    let m64 = shading::illuminance(Method::Mc { samples: 64 }, &lum2, DVec3::new(1.5, 2.0, 2.9), DVec3::new(-1.0, 0.0, 0.2));
    assert_eq!(o2["mc:64"].as_f64().unwrap(), m64);
    // line 3: error; line 4 (another file, cached separately) still answered
    assert!(out[2]["error"].as_str().unwrap().starts_with("line 3:"));
    assert_eq!(out[3]["illuminance_lx"].as_object().unwrap().len(), Method::all().len());
    assert!(out[4]["error"].as_str().unwrap().contains("luminaire.nadir"), "{}", out[4]);
    assert!(out[5]["error"].as_str().unwrap().contains("luminaire.polygon"), "{}", out[5]);
}

#[test]
fn a_query_without_luminaire_or_position_puts_the_luminaire_at_the_origin() {
    let f = data("bollard.ies");
    let lines = [
        format!(r#"{{"photometry": "{f}", "point": [0.3,0.1,-1], "normal": [0,0,1], "methods": ["cubature", "reference"]}}"#),
        format!(r#"{{"photometry": "{f}", "luminaire": {{"nadir": [0,0,-1]}}, "point": [0.3,0.1,-1], "normal": [0,0,1], "methods": ["cubature", "reference"]}}"#),
        format!(r#"{{"photometry": "{f}", "luminaire": {{"position": [0,0,0]}}, "point": [0.3,0.1,-1], "normal": [0,0,1], "methods": ["cubature", "reference"]}}"#),
        format!(r#"{{"photometry": "{f}", "luminaire": [0,0,0], "point": [0.3,0.1,-1], "normal": [0,0,1]}}"#),
    ];
    let (out, code) = shade(&lines.join("\n"));
    assert_eq!(code, 0);
    assert_eq!(out.len(), 4, "{out:?}");
    let want = &out[2]["illuminance_lx"];
    assert!(want["reference"].as_f64().unwrap() > 0.0, "{}", out[2]);
    assert_eq!(&out[0]["illuminance_lx"], want, "{}", out[0]);
    assert_eq!(&out[1]["illuminance_lx"], want, "{}", out[1]);
    assert!(out[3]["error"].as_str().unwrap().contains("luminaire: expected an object"), "{}", out[3]);
}

/// `shade` on raw bytes (a line that is not UTF-8 cannot be a `&str`).
fn shade_bytes(input: &[u8]) -> (Vec<Value>, String, i32) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_polylight"))
        .arg("shade")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run polylight");
    child.stdin.take().unwrap().write_all(input).unwrap();
    let out = child.wait_with_output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    let lines = text.lines().map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("not JSON: {l}: {e}"))).collect();
    (lines, String::from_utf8_lossy(&out.stderr).into_owned(), out.status.code().unwrap_or(-1))
}

#[test]
fn a_line_that_is_not_utf8_is_that_lines_error_and_the_stream_goes_on() {
    let q = format!(r#"{{"photometry": "{}", "point": [0,0,-1], "normal": [0,0,1], "methods": ["point"]}}"#, data("pear.ies"));
    let mut input = q.as_bytes().to_vec();
    input.extend_from_slice(b"\n{\"photometry\": \"x\xff.ies\"}\n");
    input.extend_from_slice(q.as_bytes());
    input.extend_from_slice(b"\r\n");
    let (lines, stderr, code) = shade_bytes(&input);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(lines.len(), 3, "{lines:?}");
    assert!(lines[1]["error"].as_str().unwrap().starts_with("line 2: not UTF-8"), "{lines:?}");
    assert_eq!(lines[0], lines[2], "a CRLF line reads as its LF twin");
    assert!(lines[2]["illuminance_lx"]["point"].as_f64().unwrap() > 0.0);
}

#[test]
fn unknown_fields_are_errors_dimming_scales_and_warnings_are_answered() {
    let f = data("pear.ies");
    let q = |lum: &str, extra: &str| format!(r#"{{"photometry": "{f}", "luminaire": {lum}, "point": [0,0,-1], "normal": [0,0,1], "methods": ["point", "cubature"]{extra}}}"#);
    let input = [
        q(r#"{"position": [0,0,0]}"#, ""),
        q(r#"{"position": [0,0,0], "dimming": 0.25}"#, ""),
        q(r#"{"position": [0,0,0], "dimming": -1}"#, ""),
        q(r#"{"position": [0,0,0], "positon": [0,0,1]}"#, ""),
        q(r#"{"position": [0,0,0]}"#, r#", "nromal": [0,0,1]"#),
        q(r#"{"position": [0,0,0]}"#, r#", "_comment": "annotations pass""#),
        format!(r#"{{"photometry": "{}", "point": [0,0,-1], "normal": [0,0,1], "methods": ["point"]}}"#, data("defined.ies")),
    ]
    .join("\n");
    let (a, code) = shade(&input);
    assert_eq!(code, 0);
    let e = |i: usize, m: &str| a[i]["illuminance_lx"][m].as_f64().unwrap();
    for m in ["point", "cubature"] {
        assert!((e(1, m) - 0.25 * e(0, m)).abs() <= 1e-12 * e(0, m), "{a:?}");
        assert_eq!(e(5, m), e(0, m));
    }
    assert!(a[2]["error"].as_str().unwrap().contains("luminaire.dimming"), "{a:?}");
    assert!(a[3]["error"].as_str().unwrap().contains("luminaire.positon: unknown field"), "{a:?}");
    assert!(a[4]["error"].as_str().unwrap().contains("nromal: unknown field"), "{a:?}");
    assert!(a[0].get("warnings").is_none(), "{a:?}");
    // defined.ies states a point-sized opening: a small square, with a warning (issue 3, item 1)
    let w = a[6]["warnings"].as_array().unwrap_or_else(|| panic!("{a:?}"));
    assert!(w.iter().any(|x| x.as_str().unwrap().contains("square")), "{w:?}");
}

#[test]
fn an_eye_behind_the_surface_sees_no_luminance() {
    let f = data("pear.ies");
    let q = |eye: &str| format!(r#"{{"photometry": "{f}", "luminaire": {{"position": [0,0,3]}}, "point": [0.5,0.2,0], "normal": [0,0,1], "methods": ["point", "cubature"], "eye": {eye}, "material": {{"albedo": 0.5, "roughness": 0.3, "specular": 0.04}}}}"#);
    let (a, _) = shade(&[q("[2,2,1]"), q("[2,2,0]"), q("[2,2,-1]")].join("\n"));
    let l = |i: usize| a[i]["luminance_cd_m2"].as_object().unwrap_or_else(|| panic!("{a:?}")).clone();
    assert!(l(0).values().all(|v| v.as_f64().unwrap() > 0.0), "{a:?}");
    for i in [1, 2] {
        assert_eq!(l(i).len(), l(0).len());
        assert!(l(i).values().all(|v| v.as_f64().unwrap() == 0.0), "eye in or behind the tangent plane: {a:?}");
        assert!(a[i]["illuminance_lx"]["point"].as_f64().unwrap() > 0.0, "the illuminance does not depend on the eye");
    }
}

/// `"aim"` on a query's luminaire answers as the nadir and c0 it stands for; with nadir it is an error.
#[test]
fn aim_is_the_pose_it_stands_for() {
    let f = data("ASA_15M_R2.ies");
    let (n, c0) = polylight::luminaire::aimed_pose(-30.0, 40.0).unwrap();
    let input = [
        format!(r#"{{"photometry": "{f}", "luminaire": {{"position": [0,0,3], "aim": [-30, 40]}}, "point": [1,0.5,0], "normal": [0,0,1], "methods": ["cubature", "reference"]}}"#),
        format!(r#"{{"photometry": "{f}", "luminaire": {{"position": [0,0,3], "nadir": [{},{},{}], "c0": [{},{},{}]}}, "point": [1,0.5,0], "normal": [0,0,1], "methods": ["cubature", "reference"]}}"#, n.x, n.y, n.z, c0.x, c0.y, c0.z),
        format!(r#"{{"photometry": "{f}", "luminaire": {{"position": [0,0,3]}}, "point": [1,0.5,0], "normal": [0,0,1], "methods": ["cubature"]}}"#),
        format!(r#"{{"photometry": "{f}", "luminaire": {{"position": [0,0,3], "aim": [0, 10], "c0": [0,1,0]}}, "point": [1,0.5,0], "normal": [0,0,1]}}"#),
    ]
    .join("\n");
    let (out, code) = shade(&input);
    assert_eq!(code, 0);
    assert_eq!(out.len(), 4, "{out:?}");
    assert_eq!(out[0]["illuminance_lx"], out[1]["illuminance_lx"]);
    assert_ne!(out[0]["illuminance_lx"]["cubature"], out[2]["illuminance_lx"]["cubature"], "the aim changed nothing");
    let e = out[3]["error"].as_str().unwrap_or_default();
    assert!(e.contains("luminaire.aim: give either aim or nadir and c0, not both (c0 is given too)"), "{e}");
}
