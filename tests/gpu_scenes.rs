//! GPU tests on whole scenes: a Lambertian panel against the closed form, an adversarial scene
//! (no NaN/Inf/negative anywhere), 64+ luminaires, real files, the office's `render --raw` against
//! the CPU at the pixels' world points, and the golden image.
mod gpu_common;
use glam::DVec3;
use gpu_common::*;
use polylight::gpu::{DisplayParams, View, colormap};
use polylight::photometry::Photometry;
use polylight::scene::Scene;
use polylight::shading::{self, Method};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Form factor from a differential area facing +z at the origin to the rectangle [x1,x2]×[y1,y2]
/// in the parallel plane at height h (the corner formula, odd in x and y, superposed):
/// f(X, Y) = 1/(2π)·[X/√(1+X²)·atan(Y/√(1+X²)) + Y/√(1+Y²)·atan(X/√(1+Y²))], X = x/h, Y = y/h
/// (Howell, "A catalog of radiation heat transfer configuration factors", B-3).
fn form_factor(x1: f64, x2: f64, y1: f64, y2: f64, h: f64) -> f64 {
    let f = |x: f64, y: f64| {
        let (a, b) = (x / h, y / h);
        let (sa, sb) = ((1.0 + a * a).sqrt(), (1.0 + b * b).sqrt());
        (a / sa * (b / sa).atan() + b / sb * (a / sb).atan()) / (2.0 * std::f64::consts::PI)
    };
    f(x2, y2) - f(x1, y2) - f(x2, y1) + f(x1, y1)
}

#[test]
fn lambertian_panel_floor_matches_closed_form() {
    // A 1.2 m × 0.6 m Lambertian panel (I = I0 cos γ, L = I0/A) 2.5 m above the floor.
    let (i0, lx, ly) = (2000.0, 1.2, 0.6);
    let ph = Arc::new(Photometry::lambertian(i0, lx, ly));
    let s = scene(
        r#"{"room":{"size":[5,4,3]},"luminaires":[{"photometry":"p","position":[2.5,2,2.5]}],
            "camera":{"position":[2.5,2,2.9],"target":[2.5,2.001,0],"up":[0,1,0],"fov_y_deg":100}}"#,
        &[("p", ph)],
    );
    let mut r = renderer();
    r.resize(60, 48).unwrap();
    r.set_scene(&s).unwrap();
    let (gp, gn) = pollster::block_on(r.read_gbuffer_after(&mut |r| r.accumulate(1))).unwrap();
    let l = i0 / (lx * ly);
    let mut report = Vec::new();
    for m in [Method::Lambert, Method::Reference, Method::Cubature] {
        r.set_method(m);
        r.accumulate(2).unwrap();
        let e = pollster::block_on(r.read_illuminance()).unwrap();
        let (mut worst, mut n) = (0.0f64, 0);
        for i in 0..e.len() {
            if gp[i][3] < 0.0 || gp[i][2].abs() > 1e-4 || gn[i][2] < 0.99 {
                continue; // floor pixels only
            }
            let p = d3(gp[i]);
            let exact = l * std::f64::consts::PI * form_factor(2.5 - lx / 2.0 - p.x, 2.5 + lx / 2.0 - p.x, 2.0 - ly / 2.0 - p.y, 2.0 + ly / 2.0 - p.y, 2.5);
            worst = worst.max((e[i] as f64 - exact).abs() / exact);
            n += 1;
        }
        report.push(format!("{}: worst {worst:.2e} over {n} floor pixels", m.name()));
        assert!(n > 800, "{n}");
        // lambert and reference are exact for a Lambertian emitter; the cubature is an
        // approximation, exact in the far field (here within 5 %; its error is the method's, not the GPU's).
        let tol = if m == Method::Cubature { 5e-2 } else { 5e-3 };
        assert!(worst < tol, "{}", report.join("\n"));
    }
    eprintln!("Lambertian panel vs closed form:\n{}", report.join("\n"));
}

/// Camera in a light plane, a luminaire touching a wall, one inside a box, one in a corner tilted,
/// grazing views along walls: every method, every pixel finite and ≥ 0; the display too.
#[test]
fn adversarial_scene_has_no_nan_inf_or_negative() {
    let a = Arc::new(asymmetric(900.0, 0.6, 0.3));
    let b = Arc::new(Photometry::lambertian(500.0, 0.4, 0.4));
    let s = scene(
        r#"{"room":{"size":[4,3,2.5]},
            "boxes":[{"min":[1.0,1.0,0],"max":[2.0,2.0,1.0]},{"min":[3.0,0.0,0.0],"max":[4.0,0.5,0.5]}],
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
    // Camera exactly in the light plane of luminaire 2 (z = 1.5), looking along the wall y = 0.
    let mut cams = vec![s.camera];
    cams.push(polylight::scene::Camera { position: DVec3::new(0.3, 2.9, 1.5), target: DVec3::new(3.9, 2.999, 1.5), up: DVec3::Z, fov_y_deg: 90.0 });
    cams.push(polylight::scene::Camera { position: DVec3::new(1.5, 1.5, 0.9), target: DVec3::new(1.5, 1.5, 0.0), up: DVec3::Y, fov_y_deg: 150.0 }); // inside the box
    let (w, h) = (40usize, 30usize);
    r.resize(w as u32, h as u32).unwrap();
    r.set_scene(&s).unwrap();
    let mut checked = 0;
    for cam in cams {
        r.set_camera(cam);
        for m in Method::all() {
            let t0 = std::time::Instant::now();
            r.set_method(m);
            r.accumulate(if m == Method::Reference { 1 } else { 2 }).unwrap();
            let e = pollster::block_on(r.read_illuminance()).unwrap();
            eprintln!("{} {:?}", m.name(), t0.elapsed());
            for (i, v) in e.iter().enumerate() {
                assert!(v.is_finite() && *v >= 0.0, "{} camera {:?}: pixel {i} = {v}", m.name(), cam.position);
            }
            assert!(e.iter().any(|v| *v > 0.0), "{}: all dark", m.name());
            for view in [View::Shaded, View::Illuminance, View::Luminance] {
                let px = pollster::block_on(r.draw_to_rgba8(&DisplayParams { view, exposure: 0.02, lux_scale: 500.0, diff_scale: 0.1, diff_floor_lux: 1.0, log_decades: 0.0, contours: false })).unwrap();
                assert_eq!(px.len(), w * h * 4);
            }
            checked += e.len();
        }
    }
    assert_eq!(checked, 3 * Method::all().len() * w * h);
}

#[test]
fn eighty_luminaires_sum_like_the_cpu() {
    let ph = Arc::new(asymmetric(300.0, 0.3, 0.3));
    let mut lums = Vec::new();
    for i in 0..10 {
        for j in 0..8 {
            lums.push(format!(r#"{{"photometry":"a","position":[{},{},2.7],"c0":[1,{},0]}}"#, 0.3 + 0.6 * i as f64, 0.25 + 0.5 * j as f64, 0.1 * j as f64));
        }
    }
    let json = format!(r#"{{"room":{{"size":[6,4,2.8]}},"luminaires":[{}],"camera":{{"position":[0.2,0.2,1.6],"target":[4,3,0.5]}}}}"#, lums.join(","));
    let s = scene(&json, &[("a", ph)]);
    assert_eq!(s.luminaires.len(), 80);
    let mut r = renderer();
    r.resize(40, 30).unwrap();
    r.set_scene(&s).unwrap();
    r.set_method(Method::Cubature);
    r.accumulate(1).unwrap();
    let e = pollster::block_on(r.read_illuminance()).unwrap();
    let (gp, gn) = pollster::block_on(r.read_gbuffer()).unwrap();
    let mut worst = 0.0f64;
    for i in (0..e.len()).step_by(7) {
        let c: f64 = s.luminaires.iter().map(|l| shading::illuminance(Method::Cubature, &l.luminaire, d3(gp[i]), d3(gn[i]))).sum();
        if c > 1.0 {
            worst = worst.max((e[i] as f64 - c).abs() / c);
        }
    }
    eprintln!("80 luminaires, cubature: worst {worst:.2e}");
    assert!(worst < 5e-3, "{worst}");
}

/// The luminaire records are read from a uniform array up to shaders::LUMS_UNIFORM_CAP luminaires
/// and from the storage array beyond (shaders::Kind). 64 luminaires (uniform kind) against the CPU,
/// then the same 64 and a 65th dimmed to 0 (storage kind): the same values bit for bit, for
/// `point`, `cubature` and `auto` (whose third luminaire group then holds the dimmed one alone).
#[test]
fn uniform_and_storage_luminaire_records_agree() {
    let ph = Arc::new(asymmetric(300.0, 0.3, 0.3));
    let mut lums = Vec::new();
    for i in 0..13 {
        for j in 0..5 {
            let dim = if lums.len() == 64 { 0.0 } else { 1.0 };
            lums.push(format!(r#"{{"photometry":"a","position":[{},{},2.7],"c0":[1,{},0],"dimming":{dim}}}"#, 0.25 + 0.45 * i as f64, 0.4 + 0.8 * j as f64, 0.1 * j as f64));
        }
    }
    let json = format!(r#"{{"room":{{"size":[6,4,2.8]}},"luminaires":[{}],"camera":{{"position":[0.2,0.2,1.6],"target":[4,3,0.5]}}}}"#, lums.join(","));
    let s65 = scene(&json, &[("a", ph)]);
    assert_eq!(s65.luminaires.len(), polylight::gpu::shaders::LUMS_UNIFORM_CAP + 1);
    let mut s64 = s65.clone();
    s64.luminaires.truncate(polylight::gpu::shaders::LUMS_UNIFORM_CAP);
    let mut r = renderer();
    r.resize(32, 24).unwrap();
    let methods = [Method::Point, Method::Cubature, Method::parse("auto").unwrap()];
    let mut uniform_kind = Vec::new();
    for (step, s) in [&s64, &s65].into_iter().enumerate() {
        r.set_scene(s).unwrap();
        let (gp, gn) = pollster::block_on(r.read_gbuffer_after(&mut |r| r.accumulate(1))).unwrap();
        for (k, m) in methods.into_iter().enumerate() {
            r.set_method(m);
            r.accumulate(1).unwrap();
            let e = pollster::block_on(r.read_illuminance()).unwrap();
            assert!(e.iter().all(|v| v.is_finite() && *v >= 0.0), "{}", m.label());
            if step == 0 {
                let (mut worst, mut n) = (0.0f64, 0);
                for i in (0..e.len()).step_by(5) {
                    if gp[i][3] < 0.0 {
                        continue;
                    }
                    let c = cpu_illuminance(s, m, d3(gp[i]), d3(gn[i]));
                    if c > 1.0 {
                        worst = worst.max((e[i] as f64 - c).abs() / c);
                        n += 1;
                    }
                }
                eprintln!("64 luminaires, {}: worst {worst:.2e} over {n} pixels", m.label());
                assert!(n > 50, "{}: {n} lit pixels", m.label());
                assert!(worst < 5e-3, "{}: worst {worst}", m.label());
                uniform_kind.push(e);
            } else {
                assert_eq!(e, uniform_kind[k], "{}: the storage kind gives other values than the uniform kind", m.label());
            }
        }
    }
}

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data")
}

/// Every real file in tests/data (and ../shared/photometry when present) as a luminaire in the
/// room: `point` and `cubature` per pixel against the CPU (exercises the profile textures of real
/// grids: equidistant, mixed steps, rotational, all symmetries).
#[test]
fn real_files_match_cpu() {
    let mut files: Vec<PathBuf> = std::fs::read_dir(data_dir()).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|e| e == "ldt" || e == "ies")).collect();
    let shared = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/photometry");
    if shared.is_dir() {
        for e in std::fs::read_dir(&shared).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("ldt") || e.eq_ignore_ascii_case("ies")) {
                files.push(p);
            }
        }
    } else {
        eprintln!("note: {} is absent; only tests/data files are rendered", shared.display());
    }
    files.sort();
    let mut r = renderer();
    r.resize(32, 24).unwrap();
    let mut tested = 0;
    let mut worst_all: f64 = 0.0;
    for f in &files {
        let Ok(ph) = Photometry::load(f) else { continue };
        let ph = Arc::new(ph);
        let s = scene(
            r#"{"room":{"size":[4,3,3]},"luminaires":[{"photometry":"p","position":[2,1.5,2.2],"c0":[1,0.3,0]}],
                "camera":{"position":[0.2,0.2,1.2],"target":[3,2.5,1.5],"fov_y_deg":100}}"#,
            &[("p", ph)],
        );
        r.set_scene(&s).unwrap();
        let (gp, gn) = pollster::block_on(r.read_gbuffer_after(&mut |r| r.accumulate(1))).unwrap();
        for m in [Method::Point, Method::Cubature] {
            r.set_method(m);
            r.accumulate(1).unwrap();
            let e = pollster::block_on(r.read_illuminance()).unwrap();
            let cpu: Vec<f64> = (0..e.len()).map(|i| if gp[i][3] < 0.0 { 0.0 } else { shading::illuminance(m, &s.luminaires[0].luminaire, d3(gp[i]), d3(gn[i])) }).collect();
            let emax = cpu.iter().copied().fold(0.0, f64::max);
            let mut worst = 0.0f64;
            for i in 0..e.len() {
                assert!(e[i].is_finite() && e[i] >= 0.0);
                if cpu[i] > 1e-3 * emax {
                    worst = worst.max((e[i] as f64 - cpu[i]).abs() / cpu[i]);
                }
            }
            assert!(worst < 5e-3, "{}: {} worst {worst}", f.display(), m.name());
            worst_all = worst_all.max(worst);
        }
        tested += 1;
    }
    eprintln!("{tested} real files, point + cubature: worst {worst_all:.2e}");
    assert!(tested >= 10, "only {tested} files loaded");
}

fn office_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("public/scenes/office.json")
}

/// `polylight render office.json --raw` against the CPU at the pixels' world points (found by the
/// CPU's own ray cast, Scene::intersect): the Done-when check of issue 4. Pixels whose 3×3
/// neighbourhood hits more than one triangle are left out (f32 and f64 rays may hit different
/// triangles there).
#[test]
fn office_render_cli_raw_matches_cpu() {
    let dir = std::env::temp_dir().join(format!("polylight-gpu-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (png, pfm) = (dir.join("office.png"), dir.join("office.pfm"));
    let (w, h) = (64u32, 48u32);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_polylight"))
        .args(["render", office_path().to_str().unwrap(), "--method", "cubature", "--width", &w.to_string(), "--height", &h.to_string(), "--out", png.to_str().unwrap(), "--raw", pfm.to_str().unwrap()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "render failed: {stderr}");
    assert!(stderr.contains("adapter:"), "adapter not printed: {stderr}");
    let bytes = std::fs::read(&pfm).unwrap();
    assert!(bytes.starts_with(format!("Pf\n{w} {h}\n-1.0\n").as_bytes()));
    let (pw, ph, e) = polylight::cli::render::read_pfm(&bytes).unwrap();
    assert_eq!((pw, ph), (w, h));
    let img = tiny_skia::Pixmap::load_png(&png).unwrap();
    assert_eq!((img.width(), img.height()), (w, h));
    let s = Scene::load(&office_path()).unwrap();
    let hits: Vec<Option<(f64, DVec3, DVec3, f64, usize)>> = (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).map(|(x, y)| s.intersect(s.camera.position, s.camera.ray(x as f64, y as f64, w, h))).collect();
    let (mut worst, mut n) = (0.0f64, 0);
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            let i = (y * w + x) as usize;
            let Some(hit) = hits[i] else { continue };
            let same = (-1i32..=1).all(|dy| (-1i32..=1).all(|dx| hits[((y as i32 + dy) as u32 * w + (x as i32 + dx) as u32) as usize].is_some_and(|o| o.4 == hit.4)));
            if !same {
                continue;
            }
            let c: f64 = s.luminaires.iter().map(|l| l.dimming * shading::illuminance(Method::Cubature, &l.luminaire, hit.1, hit.2)).sum();
            if c > 1.0 {
                worst = worst.max((e[i] as f64 - c).abs() / c);
                n += 1;
            }
        }
    }
    eprintln!("office --raw vs CPU at CPU-ray-cast points: worst {worst:.2e} over {n} pixels");
    assert!(n > 1500, "{n}");
    assert!(worst < 5e-3, "{worst}");
    std::fs::remove_dir_all(&dir).ok();
}

/// The golden image: the office, cubature, shaded, 160×120, against tests/golden/office_cubature.png.
/// Tolerance: mean |Δ| ≤ 0.5/255 per channel and ≤ 0.1 % of the pixels with any |Δ| > 4/255 (the
/// GPU's f32 rounding and a different driver move a few edge pixels; a wrong light moves thousands).
/// And the illuminance against tests/golden/office_cubature.pfm, per pixel, relative.
/// Set POLYLIGHT_BLESS=1 to rewrite the golden files.
#[test]
fn office_golden_image() {
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/office_cubature.png");
    let s = Scene::load(&office_path()).unwrap();
    let mut r = renderer();
    let (w, h) = (160u32, 120u32);
    r.resize(w, h).unwrap();
    r.set_scene(&s).unwrap();
    r.set_method(Method::Cubature);
    r.accumulate(1).unwrap();
    let px = pollster::block_on(r.draw_to_rgba8(&DisplayParams { view: View::Shaded, exposure: s.exposure as f32, lux_scale: 1.0, diff_scale: 0.1, diff_floor_lux: 1.0, log_decades: 0.0, contours: false })).unwrap();
    let img = tiny_skia::Pixmap::from_vec(px, tiny_skia::IntSize::from_wh(w, h).unwrap()).unwrap();
    let e = pollster::block_on(r.read_illuminance()).unwrap();
    let golden_pfm = golden.with_extension("pfm");
    if std::env::var("POLYLIGHT_BLESS").is_ok() {
        std::fs::create_dir_all(golden.parent().unwrap()).unwrap();
        img.save_png(&golden).unwrap();
        polylight::cli::render::write_pfm(&golden_pfm, w, h, &e).unwrap();
        eprintln!("wrote {} and {}", golden.display(), golden_pfm.display());
    }
    // The illuminance itself, per pixel, relative: mean ≤ 1e-4 and ≤ 0.1 % of the lit pixels over 1e-3.
    let (gw, gh, ge) = polylight::cli::render::read_pfm(&std::fs::read(&golden_pfm).unwrap()).unwrap();
    assert_eq!((gw, gh), (w, h));
    let lit: Vec<(f32, f32)> = e.iter().zip(&ge).filter(|(_, g)| **g > 1.0).map(|(a, b)| (*a, *b)).collect();
    assert!(lit.len() as u32 > w * h * 9 / 10, "{} lit pixels", lit.len());
    let rel: Vec<f64> = lit.iter().map(|(a, b)| ((a - b) / b).abs() as f64).collect();
    let mean_rel = rel.iter().sum::<f64>() / rel.len() as f64;
    let over = rel.iter().filter(|r| **r > 1e-3).count();
    eprintln!("golden office illuminance: mean relative error {mean_rel:.2e}, {over} of {} pixels over 1e-3", rel.len());
    assert!(mean_rel <= 1e-4 && over as f64 <= 1e-3 * rel.len() as f64, "mean {mean_rel}, {over} over");
    assert!(e.iter().zip(&ge).all(|(a, b)| (*b <= 1.0) || a.is_finite()));
    let g = tiny_skia::Pixmap::load_png(&golden).unwrap_or_else(|e| panic!("{}: {e} (bless with POLYLIGHT_BLESS=1)", golden.display()));
    assert_eq!((g.width(), g.height()), (w, h));
    let (a, b) = (img.data(), g.data());
    let mut sum = 0u64;
    let mut bad = 0;
    for (pa, pb) in a.chunks_exact(4).zip(b.chunks_exact(4)) {
        let d = (0..3).map(|k| (pa[k] as i32 - pb[k] as i32).unsigned_abs()).max().unwrap();
        sum += (0..3).map(|k| (pa[k] as i32 - pb[k] as i32).unsigned_abs() as u64).sum::<u64>();
        if d > 4 {
            bad += 1;
        }
    }
    let mean = sum as f64 / (3 * w * h) as f64;
    eprintln!("golden office: mean |delta| {mean:.4}/255, {bad} pixels over 4/255");
    assert!(mean <= 0.5, "mean {mean}");
    assert!(bad as f64 <= 1e-3 * (w * h) as f64, "{bad} pixels over 4/255");
    // and the picture is lit: bright somewhere, and the desk top (lit from 1.95 m) brighter than the
    // floor by the far wall
    assert!(img.pixels().iter().map(|p| p.red() as i32).max().unwrap() > 150);
    let (gp, _) = pollster::block_on(r.read_gbuffer()).unwrap();
    let mean_where = |f: &dyn Fn([f32; 4]) -> bool| {
        let v: Vec<f32> = (0..e.len()).filter(|&i| gp[i][3] >= 0.0 && f(gp[i])).map(|i| e[i]).collect();
        assert!(!v.is_empty());
        v.iter().sum::<f32>() / v.len() as f32
    };
    let desk = mean_where(&|p| (p[2] - 0.75).abs() < 1e-3 && p[0] > 2.2 && p[0] < 3.8 && p[1] > 1.4 && p[1] < 2.2);
    let far_floor = mean_where(&|p| p[2].abs() < 1e-3 && p[0] < 1.0);
    eprintln!("desk top {desk:.0} lx, floor by the far wall {far_floor:.0} lx");
    assert!(desk > 1.5 * far_floor, "desk {desk} vs floor {far_floor}");
}

/// The image dispatched in bands of 8 rows equals the image dispatched at once.
#[test]
fn banded_dispatch_equals_single_dispatch() {
    let s = Scene::load(&office_path()).unwrap();
    let mut r = renderer();
    r.resize(48, 40).unwrap();
    r.set_scene(&s).unwrap();
    r.set_method(Method::Cubature);
    r.accumulate(1).unwrap();
    let whole = pollster::block_on(r.read_illuminance()).unwrap();
    r.set_band_pixels(1);
    r.reset();
    r.accumulate(1).unwrap();
    let banded = pollster::block_on(r.read_illuminance()).unwrap();
    assert!(whole.iter().any(|v| *v > 0.0));
    assert_eq!(whole, banded);
}

/// The single-pixel read-out (hover lux in the web app) equals the full read-back.
#[test]
fn read_pixel_equals_full_readback() {
    let s = Scene::load(&office_path()).unwrap();
    let mut r = renderer();
    r.resize(40, 30).unwrap();
    r.set_scene(&s).unwrap();
    r.accumulate(1).unwrap();
    r.accumulate_reference(1).unwrap();
    let e = pollster::block_on(r.read_illuminance()).unwrap();
    let er = pollster::block_on(r.read_reference()).unwrap();
    let (gp, _) = pollster::block_on(r.read_gbuffer()).unwrap();
    for (x, y) in [(0, 0), (20, 15), (39, 29), (7, 22)] {
        let i = (y * 40 + x) as usize;
        let (a, b, p) = pollster::block_on(r.read_pixel(x, y)).unwrap();
        assert_eq!(a, e[i]);
        assert_eq!(b, Some(er[i]));
        assert_eq!(p, Some([gp[i][0], gp[i][1], gp[i][2]]));
    }
    assert!(pollster::block_on(r.read_pixel(40, 0)).is_err());
}

/// The display pass gives the same picture on the canvas formats a browser offers (rgba8unorm,
/// bgra8unorm) and on an sRGB format (the hardware encodes; within 1/255 of the shader's encoding).
#[test]
fn display_formats_agree() {
    let s = Scene::load(&office_path()).unwrap();
    let mut images = Vec::new();
    for fmt in [wgpu::TextureFormat::Rgba8Unorm, wgpu::TextureFormat::Bgra8Unorm, wgpu::TextureFormat::Rgba8UnormSrgb] {
        let (d, q, _) = polylight::gpu::native::headless_device().expect("a GPU adapter");
        let mut r = polylight::gpu::Renderer::new(d, q, fmt);
        r.resize(32, 24).unwrap();
        r.set_scene(&s).unwrap();
        r.accumulate(1).unwrap();
        let mut per_view = Vec::new();
        for view in [View::Shaded, View::Illuminance, View::Luminance] {
            per_view.push(pollster::block_on(r.draw_to_rgba8(&DisplayParams { view, exposure: s.exposure as f32, lux_scale: 1000.0, diff_scale: 0.1, diff_floor_lux: 1.0, log_decades: 0.0, contours: false })).unwrap());
        }
        images.push(per_view);
    }
    for v in 0..3 {
        assert_eq!(images[0][v], images[1][v], "bgra8unorm differs from rgba8unorm");
        let worst = images[0][v].iter().zip(&images[2][v]).map(|(a, b)| (*a as i32 - *b as i32).abs()).max().unwrap();
        assert!(worst <= 1, "srgb target differs by {worst}/255");
        assert!(images[0][v].chunks_exact(4).any(|p| p[0] > 100 || p[1] > 100 || p[2] > 100));
    }
}

/// The renderer keeps two kinds of pipeline (shaders::compose's `searched`): with the axis search,
/// where some profile of the scene has an axis that is not equidistant, and without it. A scene of
/// an equidistant and an irregular profile, then the equidistant one alone, then both again: each
/// per pixel against the CPU, and the last exactly the first (the kinds switch both ways).
#[test]
fn equidistant_and_searched_pipelines_switch() {
    let eq = Arc::new(Photometry::load(&data_dir().join("eulumdat-luminance_sample_01.ldt")).unwrap());
    let irr = Arc::new(Photometry::load(&data_dir().join("synthetic_irregular.ies")).unwrap());
    let both = scene(
        r#"{"room":{"size":[4,3,3]},"luminaires":[{"photometry":"eq","position":[1.2,1.5,2.4]},{"photometry":"irr","position":[2.8,1.5,2.4],"c0":[1,0.3,0]}],
            "camera":{"position":[0.2,0.2,1.2],"target":[3,2.5,1.0],"fov_y_deg":100}}"#,
        &[("eq", eq.clone()), ("irr", irr)],
    );
    let mut one = both.clone();
    one.luminaires.truncate(1);
    let mut r = renderer();
    r.resize(32, 24).unwrap();
    let mut first: Vec<Vec<f32>> = Vec::new();
    for (step, s) in [&both, &one, &both].into_iter().enumerate() {
        r.set_scene(s).unwrap();
        let (gp, gn) = pollster::block_on(r.read_gbuffer_after(&mut |r| r.accumulate(1))).unwrap();
        for (k, m) in [Method::Cubature, Method::parse("auto").unwrap()].into_iter().enumerate() {
            r.set_method(m);
            r.accumulate(1).unwrap();
            let e = pollster::block_on(r.read_illuminance()).unwrap();
            let cpu: Vec<f64> = (0..e.len()).map(|i| if gp[i][3] < 0.0 { 0.0 } else { cpu_illuminance(s, m, d3(gp[i]), d3(gn[i])) }).collect();
            let emax = cpu.iter().copied().fold(0.0, f64::max);
            let (mut worst, mut n) = (0.0f64, 0);
            for i in 0..e.len() {
                assert!(e[i].is_finite() && e[i] >= 0.0);
                if cpu[i] > 1e-3 * emax {
                    worst = worst.max((e[i] as f64 - cpu[i]).abs() / cpu[i]);
                    n += 1;
                }
            }
            eprintln!("step {step} {}: worst {worst:.2e} over {n} pixels", m.label());
            assert!(n > 200, "step {step} {}: {n} lit pixels", m.label());
            assert!(worst < 5e-3, "step {step} {}: worst {worst}", m.label());
            match step {
                0 => first.push(e),
                2 => assert_eq!(e, first[k], "{}: the scene of both profiles again gives other values", m.label()),
                _ => {}
            }
        }
    }
}

/// A scene of more luminaires than the device's storage binding holds is one error from
/// `set_luminaires` / `set_scene`, and the renderer keeps what it had (a device whose storage
/// bindings hold 1 MiB here, about a thousand records; WebGPU's default 128 MiB holds about 150 000).
#[test]
fn more_luminaires_than_the_device_holds_is_one_error() {
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
    let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions::default()))
        .expect("a GPU adapter (Mesa lavapipe: apt-get install mesa-vulkan-drivers)");
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("small storage"),
        required_limits: wgpu::Limits { max_storage_buffer_binding_size: 1 << 20, ..wgpu::Limits::default().using_resolution(adapter.limits()) },
        ..Default::default()
    }))
    .expect("a device with 1 MiB storage bindings");
    let mut r = polylight::gpu::Renderer::new(device, queue, wgpu::TextureFormat::Rgba8Unorm);
    r.resize(16, 12).unwrap();
    let ph = Arc::new(asymmetric(300.0, 0.3, 0.3));
    let two = scene(
        r#"{"room":{"size":[6,4,2.8]},"luminaires":[{"photometry":"a","position":[2,2,2.7]},{"photometry":"a","position":[4,2,2.7]}],"camera":{"position":[0.2,0.2,1.6],"target":[4,3,0.5]}}"#,
        &[("a", ph.clone())],
    );
    r.set_scene(&two).unwrap();
    r.set_method(Method::Point);
    r.accumulate(1).unwrap();
    let before = pollster::block_on(r.read_illuminance()).unwrap();
    assert!(before.iter().any(|e| *e > 0.0));
    // 5000 copies in a wider room: refused, naming the count and the device's limit
    let lums: Vec<String> = (0..5000).map(|k| format!(r#"{{"photometry":"a","position":[{},{},2.7]}}"#, 0.5 + (k % 100) as f64 * 0.1, 0.5 + (k / 100) as f64 * 0.05)).collect();
    let many = scene(&format!(r#"{{"room":{{"size":[12,4,2.8]}},"luminaires":[{}],"camera":{{"position":[0.2,0.2,1.6],"target":[4,3,0.5]}}}}"#, lums.join(",")), &[("a", ph)]);
    let e = r.set_scene(&many).unwrap_err();
    assert!(e.starts_with("5000 luminaires; this device holds at most "), "{e}");
    // nothing changed: the same two luminaires in the same room give the same picture
    r.accumulate(1).unwrap();
    assert_eq!(pollster::block_on(r.read_illuminance()).unwrap(), before);
}

/// IES TILT=INCLUDE on the GPU: a luminaire aimed 40° from straight down has its intensities × the
/// file's lamp-tilt factor there (Luminaire::tilt_factor, applied with the dimming on the GPU), per
/// pixel as the CPU computes it, and the factor times the same luminaire of the file with TILT=NONE.
#[test]
fn tilt_include_factor_on_the_gpu() {
    let text = std::fs::read_to_string(data_dir().join("synthetic_tilt_include.ies")).unwrap();
    let block = "TILT=INCLUDE\n1\n7\n0 15 30 45\n60 75 90\n1.0 .95 .94 .90 .88 .87 .94\n";
    assert!(text.contains(block), "the test file's tilt block changed");
    let tilted = Arc::new(Photometry::parse(text.as_bytes()).unwrap());
    let none = Arc::new(Photometry::parse(text.replace(block, "TILT=NONE\n").as_bytes()).unwrap());
    let json = r#"{"room":{"size":[4,3,3]},"luminaires":[{"photometry":"p","position":[2,1.5,2.2],"aim":[20,40],"dimming":0.8}],
                   "camera":{"position":[0.2,0.2,1.2],"target":[3,2.5,1.0],"fov_y_deg":100}}"#;
    let sa = scene(json, &[("p", tilted)]);
    let sb = scene(json, &[("p", none)]);
    let f = sa.luminaires[0].luminaire.tilt_factor;
    assert!((f - (0.94 + (0.90 - 0.94) * 10.0 / 15.0)).abs() < 1e-9, "factor {f}");
    let mut r = renderer();
    r.resize(32, 24).unwrap();
    for m in [Method::Point, Method::Cubature, Method::parse("auto").unwrap()] {
        // (set_scene takes the scene's method: the method after it)
        r.set_scene(&sb).unwrap();
        r.set_method(m);
        r.accumulate(1).unwrap();
        let eb = pollster::block_on(r.read_illuminance()).unwrap();
        r.set_scene(&sa).unwrap();
        r.set_method(m);
        let (gp, gn) = pollster::block_on(r.read_gbuffer_after(&mut |r| r.accumulate(1))).unwrap();
        let ea = pollster::block_on(r.read_illuminance()).unwrap();
        let emax = eb.iter().copied().fold(0.0f32, f32::max) as f64;
        let (mut worst_cpu, mut worst_ratio, mut lit) = (0.0f64, 0.0f64, 0);
        for i in 0..ea.len() {
            assert!(ea[i].is_finite() && ea[i] >= 0.0);
            if (eb[i] as f64) < 1e-3 * emax || gp[i][3] < 0.0 {
                continue;
            }
            lit += 1;
            worst_ratio = worst_ratio.max((ea[i] as f64 / (f * eb[i] as f64) - 1.0).abs());
            let c = cpu_illuminance(&sa, m, d3(gp[i]), d3(gn[i]));
            worst_cpu = worst_cpu.max((ea[i] as f64 - c).abs() / c);
        }
        eprintln!("{}: {lit} lit pixels, GPU / (f × TILT=NONE) worst {worst_ratio:.1e}, against the CPU worst {worst_cpu:.1e}", m.name());
        assert!(lit > 100, "{lit}");
        assert!(worst_ratio < 1e-5, "{}: {worst_ratio}", m.name());
        assert!(worst_cpu < 5e-3, "{}: {worst_cpu}", m.name());
    }
}


/// The luminance view: per pixel the false colour (src/gpu/colormap.rs, the display shader's twin) of
/// L = ρE/π + the specular term over the scale, in cd/m² — the glossy office with `cubature+ltc`, so
/// that both terms count; and for a diffuse method the specular term is 0.
#[test]
fn luminance_view_is_the_false_colour_of_the_surface_luminance() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("public/scenes/office_glossy.json");
    let s = Scene::load(&path).unwrap();
    let mut r = renderer();
    r.resize(40, 30).unwrap();
    r.set_scene(&s).unwrap();
    for m in [Method::CubatureLtc, Method::Cubature] {
        r.set_method(m);
        r.reset();
        let (gp, _) = pollster::block_on(r.read_gbuffer_after(&mut |r| r.accumulate(1))).unwrap();
        let e = pollster::block_on(r.read_illuminance()).unwrap();
        let spec = pollster::block_on(r.read_specular()).unwrap();
        if m == Method::Cubature {
            assert!(spec.iter().all(|v| *v == 0.0), "a diffuse method has no specular term");
        } else {
            assert!(spec.iter().any(|v| *v > 0.0), "cubature+ltc shows the luminaires' reflections");
        }
        let scale = 50.0f32;
        let px = pollster::block_on(r.draw_to_rgba8(&DisplayParams { view: View::Luminance, exposure: 1.0, lux_scale: scale, diff_scale: 0.1, diff_floor_lux: 1.0, log_decades: 0.0, contours: false })).unwrap();
        // (where a luminaire is seen, its own luminance: the next test)
        let seen = pollster::block_on(r.read_luminaire_luminance()).unwrap();
        let (mut worst, mut n) = (0i32, 0);
        for i in 0..e.len() {
            if gp[i][3] < 0.0 || seen[i] >= 0.0 {
                continue;
            }
            let l = gp[i][3] * e[i].max(0.0) / std::f32::consts::PI + spec[i].max(0.0);
            let c = polylight::gpu::colormap::falsecolour(l / scale);
            for k in 0..3 {
                worst = worst.max((px[4 * i + k] as i32 - (c[k] * 255.0).round() as i32).abs());
            }
            n += 1;
        }
        eprintln!("{}: luminance view over {n} pixels, worst channel difference {worst}/255", m.name());
        assert!(n > 500 && worst <= 2, "{}: {worst}", m.name());
        // the logarithmic scale (colormap::log_scale: 5 decades up to 1000 × the linear top): the
        // colour of 1 + log10(L/top)/5, and it spreads the surfaces over more colours than linear 0 … top·1000
        let (top, dec) = colormap::log_scale(true, scale);
        assert_eq!((top, dec), (50_000.0, 5.0));
        let px_log = pollster::block_on(r.draw_to_rgba8(&DisplayParams { view: View::Luminance, exposure: 1.0, lux_scale: top, diff_scale: 0.1, diff_floor_lux: 1.0, log_decades: dec, contours: false })).unwrap();
        let (mut worst_log, mut below, mut colours) = (0i32, 0, std::collections::BTreeSet::new());
        for i in 0..e.len() {
            if gp[i][3] < 0.0 || seen[i] >= 0.0 {
                continue;
            }
            let l = gp[i][3] * e[i].max(0.0) / std::f32::consts::PI + spec[i].max(0.0);
            let t = colormap::scale_position(l, top, dec);
            below += usize::from(t <= 0.0);
            let c = colormap::falsecolour(t);
            for k in 0..3 {
                worst_log = worst_log.max((px_log[4 * i + k] as i32 - (c[k] * 255.0).round() as i32).abs());
            }
            colours.insert([px_log[4 * i], px_log[4 * i + 1], px_log[4 * i + 2]]);
        }
        eprintln!("{}: log luminance view: worst channel difference {worst_log}/255, {} colours, {below} pixels at or below its bottom", m.name(), colours.len());
        assert!(worst_log <= 2, "{}: {worst_log}", m.name());
        assert!(colours.len() > 50 && below * 10 < n, "{}: {} colours, {below} of {n} below the scale", m.name(), colours.len());
        // the one-pixel read (the page's hover read-out, App.pixelInfo) says the same numbers
        let (mut read, mut glossy) = (0, 0);
        for i in (0..e.len()).step_by(37) {
            let (x, y) = ((i % 40) as u32, (i / 40) as u32);
            let p = pollster::block_on(r.read_pixel_detached(x, y).unwrap().finish_pixel()).unwrap();
            assert_eq!(p.point, gp[i], "pixel ({x}, {y})");
            assert_eq!((p.lux, p.specular_cd_m2), (e[i], spec[i]), "pixel ({x}, {y})");
            if gp[i][3] < 0.0 {
                continue;
            }
            let l = gp[i][3] * e[i].max(0.0) / std::f32::consts::PI + spec[i].max(0.0);
            assert!((p.luminance_cd_m2() - l).abs() <= 1e-6 * l.max(1.0), "pixel ({x}, {y}): {} against {l}", p.luminance_cd_m2());
            read += 1;
            glossy += usize::from(spec[i] > 0.0);
        }
        assert!(read > 15 && (m == Method::Cubature || glossy > 0), "{}: {read} pixels read, {glossy} with a reflection", m.name());
    }
}

/// The luminance view draws each luminaire seen in front of the surface in the false colour of its
/// own luminance towards the camera, L = dimming · I(ω)/(A·|cos θ_out|) (docs/conventions.md, "The
/// luminous polygon's luminance"): per pixel, the GPU's value (shaders/luminaire_luminance.wgsl)
/// against the CPU's ray (`Camera::ray`, `Luminaire::ray_hit`, `Luminaire::luminance_towards`), and
/// the colour drawn. A downlight with a 60° cut-off seen from 80° is dark; a pendant's back shows its
/// upward light.
#[test]
fn luminance_view_shows_each_luminaires_own_luminance() {
    let cut = Arc::new(photometry(vec![0.0], (0..=180).map(|g| g as f64).collect(), 0.6, 0.6, |_, g| {
        if g <= 50.0 { 1000.0 } else if g >= 60.0 { 0.0 } else { 1000.0 * (60.0 - g) / 10.0 }
    }));
    let up = Arc::new(asymmetric(400.0, 0.5, 0.3));
    let json = r#"{"room":{"size":[6,4,2.8]},"luminaires":[
        {"photometry":"cut","position":[3,2,2.798]},
        {"photometry":"up","position":[1.5,2,2.2],"dimming":0.7}],
        "camera":{"position":[3,0.3,1.0],"target":[3,2,2.8]}}"#;
    let mut s = scene(json, &[("cut", cut), ("up", up)]);
    let mut r = renderer();
    let (w, h) = (160u32, 120u32);
    r.resize(w, h).unwrap();
    r.set_scene(&s).unwrap();
    r.set_method(Method::Cubature);
    let scale = 5000.0f32;
    let mut seen_lit = 0;
    let mut seen_dark = 0;
    for (k, eye) in [DVec3::new(3.0, 0.3, 1.0), DVec3::new(0.2, 2.0, 2.35)].into_iter().enumerate() {
        s.camera.position = eye;
        s.camera.target = DVec3::new(3.0, 2.0, 2.8);
        r.set_camera(s.camera);
        r.accumulate(1).unwrap();
        let img = pollster::block_on(r.draw_to_rgba8(&DisplayParams { view: View::Luminance, exposure: 1.0, lux_scale: scale, diff_scale: 0.1, diff_floor_lux: 1.0, log_decades: 0.0, contours: false })).unwrap();
        // and on the logarithmic scale, 5 decades up to 10⁶ cd/m²: the lit luminaire within it
        let img_log = pollster::block_on(r.draw_to_rgba8(&DisplayParams { view: View::Luminance, exposure: 1.0, lux_scale: 1e6, diff_scale: 0.1, diff_floor_lux: 1.0, log_decades: 5.0, contours: false })).unwrap();
        let ls = pollster::block_on(r.read_luminaire_luminance()).unwrap();
        let (gp, _) = pollster::block_on(r.read_gbuffer()).unwrap();
        let (mut both, mut mismatch, mut worst, mut worst_colour) = (0, 0, 0.0f64, 0i32);
        for y in 0..h {
            for x in 0..w {
                let i = (y * w + x) as usize;
                let d = s.camera.ray(x as f64, y as f64, w, h);
                let t_surf = if gp[i][3] >= 0.0 { (d3(gp[i]) - eye).length() * (1.0 + 1e-5) + 1e-5 } else { f64::INFINITY };
                let mut cpu: Option<f64> = None;
                let mut t_best = t_surf;
                for l in &s.luminaires {
                    if let Some(t) = l.luminaire.ray_hit(eye, d) {
                        if t <= t_best {
                            t_best = t;
                            cpu = Some(l.dimming * l.luminaire.luminance_towards(eye + d * t, eye));
                        }
                    }
                }
                let gpu = (ls[i] >= 0.0).then_some(ls[i] as f64);
                match (cpu, gpu) {
                    (Some(c), Some(g)) => {
                        both += 1;
                        worst = worst.max((g - c).abs() / c.max(1.0));
                        if c > 100.0 {
                            seen_lit += 1;
                        } else if c == 0.0 {
                            seen_dark += 1;
                        }
                        let want = polylight::gpu::colormap::falsecolour(g as f32 / scale);
                        let want_log = colormap::falsecolour(colormap::scale_position(g as f32, 1e6, 5.0));
                        for ch in 0..3 {
                            worst_colour = worst_colour.max((img[4 * i + ch] as i32 - (want[ch] * 255.0).round() as i32).abs());
                            worst_colour = worst_colour.max((img_log[4 * i + ch] as i32 - (want_log[ch] * 255.0).round() as i32).abs());
                        }
                    }
                    (None, None) => {}
                    _ => mismatch += 1, // a pixel whose ray grazes a polygon's edge, in f32 against f64
                }
            }
        }
        eprintln!("camera {k}: {both} luminaire pixels, {mismatch} at edges that f32 and f64 decide apart; luminance worst relative difference {worst:.1e}, colour worst {worst_colour}/255");
        assert!(both >= 20, "camera {k}: {both} luminaire pixels");
        assert!(mismatch * 10 <= both, "camera {k}: {mismatch} mismatched pixels of {both}");
        assert!(worst < 2e-3 && worst_colour <= 2, "camera {k}: {worst} {worst_colour}");
    }
    assert!(seen_lit > 0 && seen_dark > 0, "lit {seen_lit}, dark {seen_dark}: the cut-off is seen from both sides of it");
}

/// Contour lines (`DisplayParams::contours`): the illuminance view of the office drawn at a quarter
/// of its false colour exactly where the CPU twin (`colormap::on_contour` over the read-back
/// illuminance) puts a band change — tenths of the linear scale, the 1–2–5 steps of the logarithmic
/// one —, the false colour elsewhere; without contours no pixel is darkened.
#[test]
fn contour_lines_where_the_cpu_twin_puts_them() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("public/scenes/office.json");
    let s = Scene::load(&path).unwrap();
    let mut r = renderer();
    let (w, h) = (96usize, 72usize);
    r.resize(w as u32, h as u32).unwrap();
    r.set_scene(&s).unwrap();
    r.set_method(Method::Cubature);
    let (gp, _) = pollster::block_on(r.read_gbuffer_after(&mut |r| r.accumulate(1))).unwrap();
    let e = pollster::block_on(r.read_illuminance()).unwrap();
    let surface: Vec<bool> = gp.iter().map(|p| p[3] >= 0.0).collect();
    for (top, decades) in [(500.0f32, 0.0f32), (1000.0, 3.0)] {
        let draw = |contours: bool| {
            pollster::block_on(r.draw_to_rgba8(&DisplayParams { view: View::Illuminance, exposure: 1.0, lux_scale: top, diff_scale: 0.1, diff_floor_lux: 1.0, log_decades: decades, contours })).unwrap()
        };
        let (plain, lined) = (draw(false), draw(true));
        let (mut lines, mut mismatched, mut worst, mut n) = (0, 0, 0i32, 0);
        for y in 0..h {
            for x in 0..w {
                let i = y * w + x;
                if !surface[i] {
                    continue;
                }
                n += 1;
                let c = colormap::falsecolour(colormap::scale_position(e[i], top, decades));
                let on = colormap::on_contour(&e, &surface, w, h, x, y, top, decades);
                lines += usize::from(on);
                let want = |k: usize, f: f32| ((c[k] * f) * 255.0).round() as i32;
                let diff = |img: &[u8], f: f32| (0..3).map(|k| (img[4 * i + k] as i32 - want(k, f)).abs()).max().unwrap_or(0);
                worst = worst.max(diff(&plain, 1.0));
                let d = diff(&lined, if on { 0.25 } else { 1.0 });
                // (a value on a band's edge may fall either side in the GPU's f32 and the CPU's)
                if d > 2 {
                    mismatched += 1;
                }
            }
        }
        eprintln!("scale {top} lx over {decades} decades: {lines} contour pixels of {n}, {mismatched} where the GPU decides otherwise; without contours worst {worst}/255");
        assert!(worst <= 2, "{worst}");
        assert!(lines > w && lines * 2 < n, "{lines} contour pixels of {n}");
        assert!(mismatched * 100 <= lines, "{mismatched} of {lines}");
    }
}
