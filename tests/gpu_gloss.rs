//! Issue 7, GPU: `cubature+ltc` in the renderer against the CPU (`shading::luminance`) per pixel, at
//! the G-buffer's world points with the eye at the camera and each pixel's triangle material: the
//! shaded luminance ρE/π + L_spec agrees within 1 % wherever it is at least 1e-3 of the image's
//! largest; the specular part alone within 1 % of the total there. Prints the worst.
mod gpu_common;
use gpu_common::*;
use polylight::scene::Scene;
use polylight::shading::{self, Method};
use std::sync::Arc;

fn glossy_scene() -> Scene {
    glossy_scene_with("")
}

/// The glossy room, with `extra` luminaires (JSON objects, each followed by a comma) before its two.
fn glossy_scene_with(extra: &str) -> Scene {
    let a = Arc::new(asymmetric(900.0, 0.6, 0.3));
    let b = Arc::new(lambertian(400.0, 0.3, 0.3));
    scene(
        r#"{"room":{"size":[4,3,2.8], "materials": {"floor": {"roughness": 0.25, "specular": 0.04}, "walls": {"roughness": 0.6, "specular": 0.02}}},
            "boxes":[{"min":[1.6,1.0,0],"max":[2.6,1.8,0.75],"reflectance":0.4, "roughness": 0.15, "specular": 0.05}],
            "luminaires":[EXTRA
              {"photometry":"a","position":[2,1.5,2.6],"nadir":[0,0,-1],"c0":[1,0,0]},
              {"photometry":"b","position":[0.8,2.2,2.2],"nadir":[0.3,-0.2,-1],"c0":[0,1,0],"dimming":0.7}],
            "camera":{"position":[3.7,0.3,1.9],"target":[1.5,2.0,0.6],"fov_y_deg":75},
            "method":"cubature+ltc"}"#
            .replace("EXTRA", extra)
            .as_str(),
        &[("a", a), ("b", b)],
    )
}

#[test]
fn cubature_ltc_matches_cpu_per_pixel() {
    // a third luminaire 20 cm over the glossy desk (near field: there the lobe samples meet the polygon)
    let s = glossy_scene_with(r#"{"photometry":"a","position":[2.1,1.4,0.95],"nadir":[0,0,-1],"c0":[1,0,0],"dimming":0.3},"#);
    let mut r = renderer();
    r.resize(80, 60).unwrap();
    r.set_scene(&s).unwrap();
    r.set_method(Method::CubatureLtc);
    r.accumulate(1).unwrap();
    let e = pollster::block_on(r.read_illuminance()).unwrap();
    let sp = pollster::block_on(r.read_specular()).unwrap();
    let (gp, gn) = pollster::block_on(r.read_gbuffer()).unwrap();
    let mats = s.triangle_materials();
    let eye = s.camera.position;
    let mut gpu_l = vec![0.0f64; e.len()];
    let mut cpu_l = vec![0.0f64; e.len()];
    let mut cpu_s = vec![0.0f64; e.len()];
    for i in 0..e.len() {
        assert!(e[i].is_finite() && e[i] >= 0.0 && sp[i].is_finite() && sp[i] >= 0.0, "pixel {i}: E {} spec {}", e[i], sp[i]);
        if gp[i][3] < 0.0 {
            continue;
        }
        let m = mats[gn[i][3] as usize];
        let (p, n) = (d3(gp[i]), d3(gn[i]));
        let mut l = 0.0;
        for lu in &s.luminaires {
            l += lu.dimming * shading::luminance(Method::CubatureLtc, &lu.luminaire, p, n, eye, &m);
        }
        // the diffuse part: cubature+ltc's E (cubature-adaptive's)
        let ed: f64 = s.luminaires.iter().map(|lu| lu.dimming * shading::illuminance(Method::CubatureLtc, &lu.luminaire, p, n)).sum();
        cpu_l[i] = l;
        cpu_s[i] = l - m.albedo * ed / std::f64::consts::PI;
        gpu_l[i] = gp[i][3] as f64 * e[i] as f64 / std::f64::consts::PI + sp[i] as f64;
    }
    let lmax = cpu_l.iter().copied().fold(0.0, f64::max);
    let smax = cpu_s.iter().copied().fold(0.0, f64::max);
    assert!(lmax > 0.0 && smax > 0.05 * lmax, "no highlight: max L {lmax}, max specular {smax}");
    let (mut worst, mut worst_s, mut n) = (0.0f64, 0.0f64, 0);
    // pixels whose specular term comes from the lobe samples / from the fallback (cubature_ltc)
    let (mut sampled, mut fallback) = (0, 0);
    for i in 0..e.len() {
        if cpu_l[i] < 1e-3 * lmax {
            continue;
        }
        let m = mats[gn[i][3] as usize];
        if m.specular > 0.0 {
            let (p, nn) = (d3(gp[i]), d3(gn[i]));
            let hits: u32 = s.luminaires.iter().filter_map(|lu| shading::Query::new(&lu.luminaire, p, nn)).map(|q| shading::cubature_ltc::lobe_hits(&q, eye - p, &m, shading::ltc::LtcTable::builtin())).sum();
            if hits > 0 { sampled += 1 } else { fallback += 1 }
        }
        n += 1;
        worst = worst.max((gpu_l[i] - cpu_l[i]).abs() / cpu_l[i]);
        worst_s = worst_s.max((sp[i] as f64 - cpu_s[i]).abs() / cpu_l[i]);
    }
    eprintln!("cubature+ltc GPU vs CPU: {n} pixels ({sampled} with lobe samples, {fallback} glossy ones without), worst relative error of L {worst:.2e}, of the specular part {worst_s:.2e} (max L {lmax:.2} cd/m², max specular {smax:.2})");
    assert!(n > 1000, "only {n} pixels");
    assert!(sampled > 50 && fallback > 50, "both paths of the specular term must be covered: {sampled} sampled, {fallback} fallback");
    assert!(worst < 1e-2 && worst_s < 1e-2, "worst {worst} / {worst_s}");
}

/// The adversarial scene of tests/gpu_scenes.rs with every surface glossy (roughness 0 to 1, F₀ up to 1):
/// cameras in a light plane, grazing along a wall, inside a box — no NaN, Inf or negative E or
/// specular pixel, and the shaded view is drawn.
#[test]
fn adversarial_glossy_scene_has_no_nan() {
    use glam::DVec3;
    use polylight::gpu::{DisplayParams, View};
    let a = Arc::new(asymmetric(900.0, 0.6, 0.3));
    let b = Arc::new(polylight::photometry::Photometry::lambertian(500.0, 0.4, 0.4));
    let s = scene(
        r#"{"room":{"size":[4,3,2.5], "materials": {"floor": {"roughness": 0.0, "specular": 1.0}, "walls": {"roughness": 1.0, "specular": 0.5}, "ceiling": {"roughness": 0.01, "specular": 0.04}}},
            "boxes":[{"min":[1.0,1.0,0],"max":[2.0,2.0,1.0], "roughness": 0.001, "specular": 0.9},{"min":[3.0,0.0,0.0],"max":[4.0,0.5,0.5], "roughness": 0.5, "specular": 0.04}],
            "luminaires":[
              {"photometry":"a","position":[0.0,1.5,1.8],"nadir":[1,0,0],"c0":[0,0,1]},
              {"photometry":"a","position":[1.5,1.5,0.5]},
              {"photometry":"b","position":[2.0,1.5,1.5],"nadir":[0,0,-1]},
              {"photometry":"b","position":[3.9,2.9,2.49],"nadir":[-1,-1,-1],"c0":[1,-1,0]},
              {"photometry":"a","position":[2.0,2.8,2.5]},
              {"photometry":"b","position":[3.5,0.25,0.5],"nadir":[0,0,1],"c0":[1,0,0]}],
            "camera":{"position":[0.01,0.01,1.5],"target":[4,0.02,1.5],"fov_y_deg":120}}"#,
        &[("a", a), ("b", b)],
    );
    let mut r = renderer();
    let cams = vec![
        s.camera,
        polylight::scene::Camera { position: DVec3::new(0.3, 2.9, 1.5), target: DVec3::new(3.9, 2.999, 1.5), up: DVec3::Z, fov_y_deg: 90.0 },
        polylight::scene::Camera { position: DVec3::new(1.5, 1.5, 0.9), target: DVec3::new(1.5, 1.5, 0.0), up: DVec3::Y, fov_y_deg: 150.0 },
    ];
    r.resize(40, 30).unwrap();
    r.set_scene(&s).unwrap();
    r.set_method(Method::CubatureLtc);
    let mut lit = 0;
    for cam in cams {
        r.set_camera(cam);
        r.accumulate(1).unwrap();
        let e = pollster::block_on(r.read_illuminance()).unwrap();
        let sp = pollster::block_on(r.read_specular()).unwrap();
        for i in 0..e.len() {
            assert!(e[i].is_finite() && e[i] >= 0.0 && sp[i].is_finite() && sp[i] >= 0.0, "camera {:?}: pixel {i}: E {} spec {}", cam.position, e[i], sp[i]);
        }
        lit += sp.iter().filter(|v| **v > 0.0).count();
        let px = pollster::block_on(r.draw_to_rgba8(&DisplayParams { view: View::Shaded, exposure: 0.02, lux_scale: 500.0, diff_scale: 0.1, diff_floor_lux: 1.0, log_decades: 0.0, contours: false })).unwrap();
        assert_eq!(px.len(), 40 * 30 * 4);
    }
    assert!(lit > 0, "no specular pixel at all");
}

/// `polylight render --method cubature+ltc` runs headless on the glossy office and writes the PNG.
#[test]
fn render_cli_cubature_ltc() {
    let scene = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("public/scenes/office_glossy.json");
    let out = std::env::temp_dir().join(format!("polylight-gloss-{}.png", std::process::id()));
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_polylight"))
        .args(["render", scene.to_str().unwrap(), "--method", "cubature+ltc", "--width", "48", "--height", "32", "--out", out.to_str().unwrap()])
        .env("XDG_RUNTIME_DIR", std::env::var("XDG_RUNTIME_DIR").unwrap_or_else(|_| "/tmp/xdg".into()))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::fs::metadata(&out).unwrap().len() > 100);
    let _ = std::fs::remove_file(&out);
}

/// The progressive GPU `specular-reference` converges to the CPU's: after 32 frames the specular
/// luminance summed over the pixels where it is ≥ 1 % of the image's largest agrees within 5 %, and the
/// RMS relative difference per pixel there is below 15 % (MC noise of 128 + 128 samples per luminaire).
#[test]
fn specular_reference_converges_to_cpu() {
    use polylight::shading::{Query, specular_reference};
    let s = glossy_scene();
    let mut r = renderer();
    r.resize(32, 24).unwrap();
    r.set_scene(&s).unwrap();
    r.set_method(Method::SpecularReference);
    r.accumulate(32).unwrap();
    let sp = pollster::block_on(r.read_specular()).unwrap();
    let (gp, gn) = pollster::block_on(r.read_gbuffer()).unwrap();
    let mats = s.triangle_materials();
    let eye = s.camera.position;
    let mut cpu = vec![0.0f64; sp.len()];
    for i in 0..sp.len() {
        assert!(sp[i].is_finite() && sp[i] >= 0.0);
        if gp[i][3] < 0.0 {
            continue;
        }
        let m = mats[gn[i][3] as usize];
        let (p, n) = (d3(gp[i]), d3(gn[i]));
        for lu in &s.luminaires {
            if let Some(q) = Query::new(&lu.luminaire, p, n) {
                cpu[i] += lu.dimming * specular_reference::specular(&q, eye - p, &m, 32);
            }
        }
    }
    let smax = cpu.iter().copied().fold(0.0, f64::max);
    assert!(smax > 0.0);
    let (mut sg, mut sc, mut se, mut n) = (0.0, 0.0, 0.0, 0);
    for i in 0..sp.len() {
        if cpu[i] < 0.01 * smax {
            continue;
        }
        sg += sp[i] as f64;
        sc += cpu[i];
        se += ((sp[i] as f64 - cpu[i]) / cpu[i]).powi(2);
        n += 1;
    }
    let rms = (se / n as f64).sqrt();
    eprintln!("specular-reference GPU (32 frames) vs CPU: {n} pixels, sum ratio {:.4}, RMS relative {rms:.3}", sg / sc);
    assert!(n > 20 && (sg / sc - 1.0).abs() < 0.05 && rms < 0.15, "n {n} ratio {} rms {rms}", sg / sc);
}

/// `auto+ltc` on the GPU against its CPU twin (shading::auto_ltc::luminance_scene) per pixel: its E is
/// `auto`'s (the same passes, identical), its specular term within 0.1 % of the pixel's luminance but for
/// ≤ 1 % of the pixels (measured: none; worst 2.2e-4) (a luminaire's tier may flip between f32 and f64 at a budget's edge), and both
/// tiers are used.
#[test]
fn auto_ltc_matches_cpu_per_pixel() {
    let s = glossy_scene_with(r#"{"photometry":"a","position":[2.1,1.4,0.95],"nadir":[0,0,-1],"c0":[1,0,0],"dimming":0.3},"#);
    let mut r = renderer();
    r.resize(80, 60).unwrap();
    r.set_scene(&s).unwrap();
    r.set_method(Method::Auto { tol_permille: 10 });
    r.accumulate(1).unwrap();
    let e_auto = pollster::block_on(r.read_illuminance()).unwrap();
    r.set_method(Method::AutoLtc { tol_permille: 10 });
    r.accumulate(1).unwrap();
    let e = pollster::block_on(r.read_illuminance()).unwrap();
    let sp = pollster::block_on(r.read_specular()).unwrap();
    let (gp, gn) = pollster::block_on(r.read_gbuffer()).unwrap();
    assert_eq!(e, e_auto, "auto+ltc's E is auto's");
    let mats = s.triangle_materials();
    let eye = s.camera.position;
    let lums: Vec<_> = s.luminaires.iter().map(|l| (&l.luminaire, l.dimming)).collect();
    let (mut n, mut off, mut pts, mut full, mut glossy) = (0, 0, 0, 0, 0);
    let mut worst: f64 = 0.0;
    for i in 0..e.len() {
        assert!(sp[i].is_finite() && sp[i] >= 0.0, "pixel {i}: spec {}", sp[i]);
        if gp[i][3] < 0.0 {
            continue;
        }
        let m = mats[gn[i][3] as usize];
        let (p, nn) = (d3(gp[i]), d3(gn[i]));
        let (l, st) = shading::auto_ltc::luminance_scene(&lums, p, nn, eye, &m, shading::ltc::LtcTable::builtin(), 0.01);
        if !(l > 0.0) {
            continue;
        }
        n += 1;
        pts += st.point;
        full += st.full;
        if st.specular > 0.01 * l {
            glossy += 1;
        }
        let d = (sp[i] as f64 - st.specular).abs() / l;
        worst = worst.max(d);
        if d > 1e-3 {
            off += 1;
        }
    }
    eprintln!("auto+ltc GPU vs CPU: {n} pixels ({glossy} with a specular share > 1 %), {off} off by > 0.1 % of L, worst {worst:.2e}; CPU tiers {pts} point, {full} full");
    assert!(n > 1000 && glossy > 300, "{n} pixels, {glossy} glossy");
    assert!(pts > 500 && full > 500, "both tiers: {pts} point, {full} full");
    assert!(off * 100 <= n && worst < 0.05, "{off} of {n} pixels off by > 0.1 %, worst {worst}");
}

/// The GPU `specular-reference`'s E is the reference's first frame, kept over later frames (they add
/// only the specular samples; specular_reference.wgsl): after 1 and after 6 frames it is the GPU
/// `reference`'s one-frame E at every pixel, to f32 rounding of the running sum.
#[test]
fn specular_reference_keeps_its_first_frame_e() {
    let s = glossy_scene();
    let mut r = renderer();
    r.resize(24, 18).unwrap();
    r.set_scene(&s).unwrap();
    r.set_method(Method::Reference);
    r.accumulate(1).unwrap();
    let e_ref = pollster::block_on(r.read_illuminance()).unwrap();
    r.set_method(Method::SpecularReference);
    r.reset();
    r.accumulate(1).unwrap();
    let e1 = pollster::block_on(r.read_illuminance()).unwrap();
    let s1 = pollster::block_on(r.read_specular()).unwrap();
    r.accumulate(5).unwrap();
    let e6 = pollster::block_on(r.read_illuminance()).unwrap();
    let s6 = pollster::block_on(r.read_specular()).unwrap();
    let emax = e_ref.iter().copied().fold(0.0f32, f32::max);
    assert!(emax > 0.0);
    let (mut worst1, mut worst6, mut moved) = (0.0f32, 0.0f32, 0);
    for i in 0..e_ref.len() {
        assert!(e6[i].is_finite() && e6[i] >= 0.0 && s6[i].is_finite() && s6[i] >= 0.0);
        worst1 = worst1.max((e1[i] - e_ref[i]).abs() / emax);
        worst6 = worst6.max((e6[i] - e_ref[i]).abs() / emax);
        if s6[i] != s1[i] {
            moved += 1;
        }
    }
    eprintln!("specular-reference E against reference's first frame: worst {worst1:.2e} after 1 frame, {worst6:.2e} after 6 (of the image's largest); specular changed at {moved} pixels");
    assert!(worst1 < 1e-6 && worst6 < 1e-5, "worst {worst1} {worst6}");
    // the specular term still accumulates new samples
    assert!(moved > 20, "{moved}");
}
