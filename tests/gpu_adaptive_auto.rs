//! The WGSL twins of `cubature-adaptive` and `auto` (issue 6) against their CPU specification per
//! pixel, as tests/gpu_methods.rs does for the paper's methods, in a scene where they do their work:
//! a luminaire 4 cm above a desk (near field: the subdivision splits) and a row of luminaires far
//! and near (auto picks all three methods and culls). A pixel whose value depends on a discrete
//! choice (a triangle split or a method switch) can flip between f32 and f64 exactly at the
//! threshold; such flips change E by at most the tolerance the choice keeps, so they are counted
//! and bounded apart: ≤ 0.5 % of the pixels and ≤ 3 % each; all others within 0.5 %.
mod gpu_common;
use gpu_common::*;
use polylight::scene::Scene;
use polylight::shading::{self, Method, auto};
use std::sync::Arc;

const TOL: f64 = 5e-3;

fn near_scene() -> Scene {
    near_scene_with(6, false)
}

/// The near scene with `far` luminaires in the far row (listed before the two near ones when
/// `far_first`).
fn near_scene_with(far: usize, far_first: bool) -> Scene {
    let a = Arc::new(asymmetric(900.0, 0.6, 0.3));
    let b = Arc::new(lambertian(400.0, 0.3, 0.3));
    let mut lums = Vec::new();
    // one just above the desk, one on the ceiling, and a row far down the room (culled or point)
    lums.push(r#"{"photometry":"a","position":[2.1,1.4,0.79],"nadir":[0,0,-1],"c0":[1,0,0]}"#.to_string());
    lums.push(r#"{"photometry":"b","position":[1.0,2.2,2.7],"nadir":[0,0,-1],"c0":[0,1,0],"dimming":0.7}"#.to_string());
    for i in 0..far {
        lums.push(format!(r#"{{"photometry":"b","position":[{},{},2.7],"nadir":[0,0,-1],"c0":[1,0,0],"dimming":0.01}}"#, 8.0 + 3.0 * (i % 7) as f64, 0.5 + 0.3 * (i / 7) as f64));
    }
    if far_first {
        lums.rotate_left(2);
    }
    scene(
        &format!(
            r#"{{"room":{{"size":[30,3,2.8]}},
            "boxes":[{{"min":[1.6,1.0,0],"max":[2.6,1.8,0.75],"reflectance":0.4}}],
            "luminaires":[{}],
            "camera":{{"position":[3.4,0.4,1.6],"target":[2.0,1.4,0.75],"fov_y_deg":70}},
            "method":"auto"}}"#,
            lums.join(",")
        ),
        &[("a", a), ("b", b)],
    )
}

fn check(m: Method, cpu: &dyn Fn(&Scene, glam::DVec3, glam::DVec3) -> f64) -> (f64, usize, usize, f64) {
    check_in(&near_scene(), None, m, cpu)
}

/// A renderer that has drawn one 96 × 72 frame of `m` in scene `s` (in bands of `band` pixels when given).
fn gpu_rendered(s: &Scene, band: Option<u32>, m: Method) -> polylight::gpu::Renderer {
    let mut r = renderer();
    if let Some(b) = band {
        r.set_band_pixels(b);
    }
    r.resize(96, 72).unwrap();
    r.set_scene(s).unwrap();
    r.set_method(m);
    r.accumulate(1).unwrap();
    r
}

/// One 96 × 72 frame of `m` in scene `s` (in bands of `band` pixels when given): its illuminance and
/// its G-buffer (world points, normals).
fn gpu_frame(s: &Scene, band: Option<u32>, m: Method) -> (Vec<f32>, Vec<[f32; 4]>, Vec<[f32; 4]>) {
    let r = gpu_rendered(s, band, m);
    let e = pollster::block_on(r.read_illuminance()).unwrap();
    let (gp, gn) = pollster::block_on(r.read_gbuffer()).unwrap();
    (e, gp, gn)
}

/// [`check`] in scene `s`, in bands of `band` pixels when given.
fn check_in(s: &Scene, band: Option<u32>, m: Method, cpu: &dyn Fn(&Scene, glam::DVec3, glam::DVec3) -> f64) -> (f64, usize, usize, f64) {
    let (e, gp, gn) = gpu_frame(s, band, m);
    let cpu_e: Vec<f64> = (0..e.len()).map(|i| if gp[i][3] < 0.0 { 0.0 } else { cpu(s, d3(gp[i]), d3(gn[i])) }).collect();
    let emax = cpu_e.iter().copied().fold(0.0, f64::max);
    assert!(emax > 0.0);
    let (mut n, mut flips, mut worst, mut worst_ok) = (0, 0, 0.0f64, 0.0f64);
    for i in 0..e.len() {
        assert!(e[i].is_finite() && e[i] >= 0.0, "{}: pixel {i} is {}", m.label(), e[i]);
        if cpu_e[i] < 1e-3 * emax {
            continue;
        }
        n += 1;
        let rel = (e[i] as f64 - cpu_e[i]).abs() / cpu_e[i];
        worst = worst.max(rel);
        if rel > TOL {
            flips += 1;
        } else {
            worst_ok = worst_ok.max(rel);
        }
    }
    eprintln!("{:20} {n} pixels, {flips} over {TOL} (worst {worst:.2e}), others worst {worst_ok:.2e}, max E {emax:.0} lx", m.label());
    (worst, n, flips, emax)
}

#[test]
fn cubature_adaptive_matches_cpu_in_the_near_field() {
    for levels in [1, 2] {
        let m = Method::CubatureAdaptive { levels };
        let cpu = move |s: &Scene, p, n| s.luminaires.iter().map(|l| l.dimming * shading::illuminance(m, &l.luminaire, p, n)).sum();
        let (worst, n, flips, _) = check(m, &cpu);
        assert!(n > 2000, "only {n} pixels");
        assert!(flips * 200 <= n && worst <= 0.03, "{}: {flips} of {n} pixels over {TOL}, worst {worst}", m.label());
    }
    // the near-field luminaire does split here: two levels differ from one on the CPU
    let s = near_scene();
    let l = &s.luminaires[0].luminaire;
    let p = glam::DVec3::new(2.1, 1.4, 0.75);
    let e1 = shading::illuminance(Method::CubatureAdaptive { levels: 1 }, l, p, glam::DVec3::Z);
    let e2 = shading::illuminance(Method::CubatureAdaptive { levels: 2 }, l, p, glam::DVec3::Z);
    let e0 = shading::illuminance(Method::CubatureAdaptive { levels: 0 }, l, p, glam::DVec3::Z);
    assert!(e0 != e1 && e1 != e2, "no subdivision happened: {e0} {e1} {e2}");
}

#[test]
fn auto_matches_cpu_and_culls() {
    let cpu = |s: &Scene, p, n| {
        let lums: Vec<(&polylight::luminaire::Luminaire, f64)> = s.luminaires.iter().map(|l| (&l.luminaire, l.dimming)).collect();
        auto::illuminance_scene(&lums, p, n).0
    };
    let (worst, n, flips, _) = check(Method::parse("auto").unwrap(), &cpu);
    assert!(n > 2000, "only {n} pixels");
    assert!(flips * 200 <= n && worst <= 0.03, "auto: {flips} of {n} pixels over {TOL}, worst {worst}");
    // the near-field and the point method are both chosen in this scene, and far luminaires are culled at the desk
    let s = near_scene();
    let lums: Vec<(&polylight::luminaire::Luminaire, f64)> = s.luminaires.iter().map(|l| (&l.luminaire, l.dimming)).collect();
    let desk = glam::DVec3::new(2.1, 1.4, 0.75);
    let (e, used) = auto::illuminance_scene(&lums, desk, glam::DVec3::Z);
    assert!(used < lums.len(), "nothing culled at the desk ({used} of {})", lums.len());
    // culling and the budget together stay within the tolerance of the near-field tier everywhere
    // (4 cm under a luminaire — closer than the model's grid, so two levels — that tier itself is the
    // accuracy limit)
    let full: f64 = lums.iter().map(|(l, d)| d * shading::illuminance(Method::CubatureAdaptive { levels: auto::NEAR2_LEVELS }, l, desk, glam::DVec3::Z)).sum();
    assert!((full - e).abs() <= auto::TOLERANCE * full, "auto {e} vs cubature-adaptive {full}");
    let mut chosen = std::collections::HashSet::new();
    for x in [2.1, 3.0, 5.0, 9.0, 20.0, 29.0] {
        for (l, _) in &lums {
            chosen.insert(auto::choose(l, glam::DVec3::new(x, 1.4, 0.75)).name());
        }
    }
    assert!(chosen.contains("point") && chosen.contains("gauss4") && chosen.iter().any(|c| c.starts_with("cubature-adaptive")), "auto chose only {chosen:?}");
    // the measured model: a looser τ never takes a dearer tier; on the nadir side every bin ends
    // with the point at 30 %
    for (l, _) in &lums {
        let m = auto::model(l);
        for side in 0..2 {
            for bin in 0..3 {
                for cell in 0..auto::CELLS {
                    let codes: Vec<u32> = (0..4).map(|t| m.get(side, bin, t, cell).code()).collect();
                    assert!(codes.windows(2).all(|w| w[1] <= w[0]), "side {side} bin {bin} cell {cell}: {codes:?}");
                }
                if side == 0 {
                    assert_eq!(m.get(side, bin, 3, auto::CELLS - 1), auto::Tier::Point, "bin {bin}");
                }
            }
        }
    }
}

/// The GPU runs `auto` in passes per band of rows and group of ≤ 32 luminaires (shaders/auto.wgsl):
/// with 41 luminaires (two groups, the budget over all of them; the near ones in the second) in bands of 16 rows, and at a looser
/// tolerance (`auto:10`), it still matches the CPU's scene budget.
#[test]
fn auto_in_luminaire_groups_and_bands_matches_cpu() {
    // the desk and ceiling luminaires last: in the second group
    let s = near_scene_with(39, true);
    assert_eq!(s.luminaires.len(), 41);
    for name in ["auto", "auto:10"] {
        let m = Method::parse(name).unwrap();
        let Method::Auto { tol_permille } = m else { panic!("{name}") };
        let cpu = move |s: &Scene, p, n| {
            let lums: Vec<_> = s.luminaires.iter().map(|l| (&l.luminaire, l.dimming)).collect();
            auto::illuminance_scene_tol(&lums, p, n, tol_permille as f64 * 1e-3).0
        };
        let (worst, n, flips, _) = check_in(&s, Some(96 * 16), m, &cpu);
        assert!(n > 2000, "only {n} pixels");
        assert!(flips * 200 <= n && worst <= 0.03, "{name}: {flips} of {n} pixels over {TOL}, worst {worst}");
    }
}

/// The standard office (public/scenes/office.json) with its luminaires replaced by copies of its
/// luminaire `src`, pointing down, at `positions`.
fn office_with(src: usize, positions: impl Iterator<Item = glam::DVec3>) -> Scene {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut s = Scene::load(&root.join("public/scenes/office.json")).unwrap();
    let t = s.luminaires[src].clone();
    s.luminaires = positions
        .map(|pos| {
            let l = polylight::luminaire::Luminaire::new(t.luminaire.photometry.clone(), pos, glam::DVec3::NEG_Z, glam::DVec3::X, None, 16).unwrap();
            polylight::scene::SceneLuminaire { luminaire: l, ..t.clone() }
        })
        .collect();
    s
}

/// The standard office with 12 of its 1.2 m rectangular luminaires in a 3 × 4 grid: the desk and
/// its sides see luminaires whose centre is behind their plane, so `auto` uses its
/// clipped-point tier there (counted on the CPU at the pixels), and the GPU's clipped-point pass
/// matches the CPU. (The bench's `office-24` before its grid kept the luminaires inside the room had
/// four 1.2 m ones 10 cm through the end walls, where `cubature-adaptive`'s twins differed by a few %
/// at some wall pixels in the light plane; this grid keeps clear of the walls.)
#[test]
fn auto_clipped_point_matches_cpu_at_the_desk() {
    let mut s = office_with(0, (0..12).map(|i| glam::DVec3::new(1.0 + 2.0 * (i % 3) as f64, 0.5 + (i / 3) as f64, 2.7)));
    assert_eq!(s.luminaires[0].luminaire.polygon.len(), 4);
    // looking at the desk's front (y = 1.4, the luminaires of the row y = 1.5 just behind its plane)
    // and its side x = 3.8
    s.camera.position = glam::DVec3::new(5.6, 0.2, 1.3);
    s.camera.target = glam::DVec3::new(3.0, 1.6, 0.4);
    let lums: Vec<_> = s.luminaires.iter().map(|l| (&l.luminaire, l.dimming)).collect();
    for name in ["auto", "auto:10"] {
        let m = Method::parse(name).unwrap();
        let Method::Auto { tol_permille } = m else { panic!("{name}") };
        let tol = tol_permille as f64 * 1e-3;
        let (e, gp, gn) = gpu_frame(&s, None, m);
        // the pixels whose CPU budget uses the clipped point, and the GPU's value there
        let (mut n, mut worst, mut used) = (0, 0.0f64, 0);
        for i in 0..e.len() {
            assert!(e[i].is_finite() && e[i] >= 0.0, "{name}: pixel {i} is {}", e[i]);
            if gp[i][3] < 0.0 {
                continue;
            }
            let (cpu, st) = auto::illuminance_scene_tol(&lums, d3(gp[i]), d3(gn[i]), tol);
            if st.clipped == 0 || !(cpu > 0.0) {
                continue;
            }
            n += 1;
            used += st.clipped;
            worst = worst.max((e[i] as f64 - cpu).abs() / cpu);
        }
        eprintln!("{name}: clipped point at {n} pixels ({used} luminaire-pixels), GPU against CPU worst {worst:.2e}");
        assert!(n > 30, "{name}: the clipped point was used at only {n} pixels");
        assert!(worst <= TOL, "{name}: GPU against CPU at the clipped-point pixels: worst {worst}");
    }
}

/// The office's round luminaires are 16-gons: 16 fan triangles, 32 extra lookups at two levels — more
/// triangles than the GPU's list holds (cubature_adaptive::MAX_ACTIVE); a 32-gon has more fan
/// triangles than it holds. The twins still make the same triangles (step 3 of
/// src/shading/cubature_adaptive.rs), on the ceiling 10 cm above them too. (Before the bounded list
/// the GPU stopped at 24 triangles: 405 of 6912 pixels of the 24-luminaire office differed by more
/// than 0.5 %, up to 7.7 %.)
#[test]
fn cubature_adaptive_matches_cpu_for_round_luminaires() {
    let mut s = office_with(2, (0..6).map(|i| glam::DVec3::new(0.8 + 0.9 * i as f64, 1.0 + 0.4 * (i % 3) as f64, 2.7)));
    let round = s.luminaires[0].clone();
    assert_eq!(round.luminaire.polygon.len(), 16);
    // and a Lambertian 32-gon: more fan triangles than the candidate list holds
    let poly: Vec<glam::DVec3> = (0..32)
        .map(|i| {
            let a = -(i as f64) / 32.0 * std::f64::consts::TAU;
            glam::DVec3::new(3.2 + 0.35 * a.cos(), 3.0 + 0.35 * a.sin(), 2.7)
        })
        .collect();
    let l32 = polylight::luminaire::Luminaire::new(Arc::new(lambertian(800.0, 0.7, 0.7)), glam::DVec3::new(3.2, 3.0, 2.7), glam::DVec3::NEG_Z, glam::DVec3::X, Some(poly), 16).unwrap();
    assert_eq!(l32.polygon.len(), 32);
    s.luminaires.push(polylight::scene::SceneLuminaire { luminaire: l32, ..round.clone() });
    // looking up at the ceiling above the luminaires and down the room
    s.camera.position = glam::DVec3::new(5.5, 3.6, 1.2);
    s.camera.target = glam::DVec3::new(2.5, 1.4, 2.6);
    for levels in [1, 2] {
        let m = Method::CubatureAdaptive { levels };
        let cpu = move |s: &Scene, p, n| s.luminaires.iter().map(|l| l.dimming * shading::illuminance(m, &l.luminaire, p, n)).sum();
        let (worst, n, flips, _) = check_in(&s, None, m, &cpu);
        assert!(n > 5000, "only {n} pixels");
        assert!(flips * 200 <= n && worst <= 0.03, "{}: {flips} of {n} pixels over {TOL}, worst {worst}", m.label());
    }
}

/// The bench's 24-luminaire office (`bench::run::office24`, the room `auto`'s time goal is measured
/// in): GPU = CPU for `cubature-adaptive` and `auto` at every pixel. (Before the bounded triangle list
/// and the grid inside the walls: 405 of 6912 pixels over 0.5 %, up to 7.7 %.)
#[test]
fn office24_gpu_matches_cpu() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let s = polylight::bench::run::office24(&Scene::load(&root.join("public/scenes/office.json")).unwrap());
    assert_eq!(s.luminaires.len(), 24);
    let size = s.room.size;
    for l in &s.luminaires {
        assert!(l.luminaire.polygon.iter().all(|v| v.x > 0.0 && v.y > 0.0 && v.x < size.x && v.y < size.y), "a luminaire reaches through a wall");
    }
    let m = Method::CubatureAdaptive { levels: 1 };
    let cpu = move |s: &Scene, p, n| s.luminaires.iter().map(|l| l.dimming * shading::illuminance(m, &l.luminaire, p, n)).sum();
    let (worst, n, flips, _) = check_in(&s, None, m, &cpu);
    assert!(n > 5000 && flips * 200 <= n && worst <= 0.03, "cubature-adaptive:1: {flips} of {n} pixels over {TOL}, worst {worst}");
    let cpu = |s: &Scene, p, n| {
        let lums: Vec<_> = s.luminaires.iter().map(|l| (&l.luminaire, l.dimming)).collect();
        auto::illuminance_scene(&lums, p, n).0
    };
    let (worst, n, flips, _) = check_in(&s, None, Method::parse("auto").unwrap(), &cpu);
    assert!(n > 5000 && flips * 200 <= n && worst <= 0.03, "auto: {flips} of {n} pixels over {TOL}, worst {worst}");
}

/// gauss5 (shading::auto::gauss5_rule) has four rules: the 3 × 3, 3 × 2 and 3 × 1 Gauss–Legendre
/// products for rectangles of aspect ≥ 0.4, ≥ 0.125 and below, and Stroud's seven-node disc rule
/// for any other polygon. One luminaire of each, 1.4 m above the floor (k ≈ 1, where the model
/// takes gauss5 over the near field): the GPU's rule matches the CPU's at the pixels where the CPU's
/// budget uses it, in each luminaire's part of the floor.
#[test]
fn auto_gauss5_rules_match_cpu() {
    let sq = Arc::new(asymmetric(900.0, 1.0, 1.0));
    let mid = Arc::new(asymmetric(900.0, 1.0, 0.3));
    let lin = Arc::new(asymmetric(900.0, 1.2, 0.1));
    let hex: Vec<String> = (0..6)
        .map(|i| {
            let a = i as f64 * std::f64::consts::FRAC_PI_3;
            format!("[{:.6},{:.6},1.4]", 10.5 + 0.5 * a.cos(), 1.5 - 0.5 * a.sin())
        })
        .collect();
    let s = scene(
        &format!(
            r#"{{"room":{{"size":[12,3,2.8]}},
            "luminaires":[
              {{"photometry":"sq","position":[1.5,1.5,1.4]}},
              {{"photometry":"mid","position":[4.5,1.5,1.4]}},
              {{"photometry":"lin","position":[7.5,1.5,1.4]}},
              {{"photometry":"sq","position":[10.5,1.5,1.4],"polygon":[{}]}}],
            "camera":{{"position":[6,1.5,2.7],"target":[6,1.5,0],"up":[0,1,0],"fov_y_deg":110}},
            "method":"auto"}}"#,
            hex.join(",")
        ),
        &[("sq", sq), ("mid", mid), ("lin", lin)],
    );
    let codes: Vec<u32> = s.luminaires.iter().map(|l| auto::gauss5_rule(&l.luminaire).2).collect();
    assert_eq!(codes, [3, 2, 1, 0]);
    let lums: Vec<_> = s.luminaires.iter().map(|l| (&l.luminaire, l.dimming)).collect();
    let (e, gp, gn) = gpu_frame(&s, None, Method::parse("auto").unwrap());
    let (mut used, mut worst, mut over) = ([0usize; 4], 0.0f64, 0usize);
    for i in 0..e.len() {
        assert!(e[i].is_finite() && e[i] >= 0.0, "pixel {i} is {}", e[i]);
        if gp[i][3] < 0.0 {
            continue;
        }
        let p = d3(gp[i]);
        let (cpu, st) = auto::illuminance_scene_tol(&lums, p, d3(gn[i]), auto::TOLERANCE);
        if st.gauss5 == 0 || !(cpu > 0.0) {
            continue;
        }
        used[((p.x / 3.0).floor() as usize).min(3)] += 1;
        let rel = (e[i] as f64 - cpu).abs() / cpu;
        worst = worst.max(rel);
        if rel > 2e-4 {
            over += 1;
        }
    }
    let n: usize = used.iter().sum();
    eprintln!("gauss5 at {used:?} pixels under the four luminaires; GPU against CPU worst {worst:.2e}, {over} over 2e-4");
    assert!(used.iter().all(|&n| n > 20), "gauss5 used at only {used:?} pixels");
    // A smooth rule: f32 against f64 only, 2e-5 (a node 2 % off the disc rule's circle: 1.9e-3). A
    // pixel where another luminaire's tier flips at a cell's edge (f32 k against f64) differs by that
    // tier change, within the tolerance; such pixels are few.
    assert!(over * 100 <= n && worst <= TOL, "GPU against CPU where gauss5 is used: {over} of {n} pixels over 2e-4, worst {worst}");
}

#[test]
fn one_pipeline_serves_every_level_count_and_tolerance() {
    // cubature-adaptive:N and auto:T share their family's pipeline and take N and T from the frame
    // uniform (shaders::pipeline_method, method_word): switching between them in one renderer must give
    // each value's own frame, bit for bit the one a fresh renderer gives, and values that differ.
    let s = near_scene();
    let frame = |r: &mut polylight::gpu::Renderer, m: &str| {
        r.set_method(Method::parse(m).unwrap());
        r.accumulate(1).unwrap();
        pollster::block_on(r.read_illuminance()).unwrap()
    };
    for family in [["cubature-adaptive:0", "cubature-adaptive", "cubature-adaptive:1"], ["auto:50", "auto", "auto:10"]] {
        let mut shared = renderer();
        shared.resize(96, 72).unwrap();
        shared.set_scene(&s).unwrap();
        let switched: Vec<Vec<f32>> = family.iter().map(|m| frame(&mut shared, m)).collect();
        for (m, e) in family.iter().zip(&switched) {
            let (fresh, _, _) = gpu_frame(&s, None, Method::parse(m).unwrap());
            assert!(fresh == *e, "{m}: after the family's other values it differs from a fresh renderer's frame");
        }
        assert!(switched[0] != switched[1] && switched[1] != switched[2], "{family:?}: the values gave the same frame");
    }
}

/// Aimed luminaires (docs/conventions.md, "Aiming"): one 8 cm above the desk at its lowest corner,
/// tilted 35°, the ceiling one turned into a wall washer (tilted 70° towards the wall y = 3), a far one
/// tilted 50°: light planes that are neither horizontal nor axis-aligned, for `auto`'s bound, its
/// elevation bins and its Gauss nodes, and for the cubatures' fans. The desk luminaire's synthetic file
/// gives a different intensity per C plane at γ = 0; before C was fixed at 0 within 10⁻⁵ rad of the
/// axis (photometry::POLE_AXIS_RAD) the corner at the foot point, whose direction lies on the axis up
/// to rounding, took a random plane, and GPU and CPU (and the CPU against itself 1 µm away) differed by
/// up to 65 % at the desk: the jitter check below.
#[test]
fn methods_match_cpu_for_aimed_luminaires() {
    let a = Arc::new(asymmetric(900.0, 0.6, 0.3));
    // as `asymmetric`, but one value at γ = 0 (as every real file): its C variation grows with sin γ
    let c = Arc::new(photometry((0..24).map(|i| i as f64 * 15.0).collect(), (0..=36).map(|j| j as f64 * 5.0).collect(), 0.6, 0.3, |c, g| {
        let gr = g.to_radians();
        900.0 * (gr.cos().max(0.0).powf(1.5) * (1.0 + 0.6 * c.to_radians().cos() * gr.sin()) + 0.15 * (-gr.cos()).max(0.0)) + 5.0 * gr.sin()
    }));
    let b = Arc::new(lambertian(400.0, 0.3, 0.3));
    let lum = |ph: &str, pos: [f64; 3], rot: f64, tilt: f64, dim: f64| {
        let (n, c0) = polylight::luminaire::aimed_pose(rot, tilt).unwrap();
        format!(r#"{{"photometry":"{ph}","position":[{},{},{}],"nadir":[{},{},{}],"c0":[{},{},{}],"dimming":{dim}}}"#, pos[0], pos[1], pos[2], n.x, n.y, n.z, c0.x, c0.y, c0.z)
    };
    let lums = [
        lum("a", [2.1, 1.4, 1.0], 20.0, 35.0, 1.0),
        lum("b", [1.0, 2.2, 2.6], 90.0, 70.0, 0.7),
        lum("b", [8.0, 0.8, 2.6], 180.0, 50.0, 0.05),
    ];
    let aimed = |a: &Arc<polylight::photometry::Photometry>| {
        scene(
            &format!(
                r#"{{"room":{{"size":[30,3,2.8]}},
                "boxes":[{{"min":[1.6,1.0,0],"max":[2.6,1.8,0.75],"reflectance":0.4}}],
                "luminaires":[{}],
                "camera":{{"position":[3.4,0.4,1.6],"target":[1.6,1.8,1.2],"fov_y_deg":80}},
                "method":"auto"}}"#,
                lums.join(",")
            ),
            &[("a", a.clone()), ("b", b.clone())],
        )
    };
    let per_lum = |m: Method| move |s: &Scene, p, n| -> f64 { s.luminaires.iter().map(|l| l.dimming * shading::illuminance(m, &l.luminaire, p, n)).sum() };
    let auto_cpu = |s: &Scene, p, n| {
        let lums: Vec<(&polylight::luminaire::Luminaire, f64)> = s.luminaires.iter().map(|l| (&l.luminaire, l.dimming)).collect();
        auto::illuminance_scene(&lums, p, n).0
    };
    type Cpu = Box<dyn Fn(&Scene, glam::DVec3, glam::DVec3) -> f64>;
    let ms = [Method::Cubature, Method::CubatureDotout, Method::CubatureAdaptive { levels: 1 }, Method::CubatureAdaptive { levels: 2 }];
    let mut checks: Vec<(Method, Cpu)> = ms.iter().map(|&m| (m, Box::new(per_lum(m)) as Cpu)).collect();
    checks.push((Method::parse("auto").unwrap(), Box::new(auto_cpu)));
    // every method with the pole-continuous file; the paper's cubature also with the synthetic file
    // that is not (the adaptive methods split where the luminance jumps, and at a jump as wide as
    // that file's 0.4–1.6 × I₀ around the axis, f32 and f64 split differently)
    for (s, methods) in [(aimed(&c), &checks[..]), (aimed(&a), &checks[..2])] {
        for (m, cpu) in methods {
            let (worst, n, flips, _) = check_in(&s, None, *m, cpu.as_ref());
            assert!(n > 2000, "{}: only {n} pixels", m.label());
            // one level: where two fan triangles' split indicators nearly tie (this pose has such
            // regions) f32 and f64 split different ones: the GPU 2786.8 lx, the CPU 2901.1 at a desk
            // pixel, `reference` 2646.3 — both within the one level's own error there
            let (share, most) = if *m == (Method::CubatureAdaptive { levels: 1 }) { (100, 0.05) } else { (200, 0.03) };
            assert!(flips * share <= n && worst <= most, "{}: {flips} of {n} pixels over {TOL}, worst {worst}", m.label());
        }
    }
    // A wall point 1.4·10⁻⁵ m (5·10⁻⁶ of its distance) off the desk luminaire's light plane: the dot-out
    // family's Lambert edge sum of a polygon seen edge-on is O(h) from O(1) terms, which f32 lost (1.9
    // lx against the CPU's 0.42 before cubature_adaptive::EDGE_CANCEL); pixel (48, 43) of this frame.
    let s = aimed(&c);
    let (p, n) = (glam::DVec3::new(0.14004111, 3.0000002, 0.09354615), -glam::DVec3::Y);
    let l = &s.luminaires[0].luminaire;
    assert!((p - l.position).dot(l.nadir).abs() < 1e-5 * (p - l.position).length());
    let mut one = aimed(&c);
    one.luminaires.truncate(1);
    for m in [Method::CubatureDotout, Method::CubatureAdaptive { levels: 2 }] {
        let (e, gp, gn) = gpu_frame(&one, None, m);
        let i = (0..e.len()).min_by(|&i, &j| (d3(gp[i]) - p).length().total_cmp(&(d3(gp[j]) - p).length())).unwrap();
        assert!((d3(gp[i]) - p).length() < 1e-5 && (d3(gn[i]) - n).length() < 1e-6, "pixel {i}: {:?}", gp[i]);
        let cpu = shading::illuminance(m, l, d3(gp[i]), d3(gn[i]));
        eprintln!("{} on the light plane: GPU {} lx, CPU {cpu:.4} lx", m.label(), e[i]);
        assert!((e[i] as f64 - cpu).abs() <= 0.01 * cpu, "{} on the light plane: GPU {} lx, CPU {cpu} lx", m.label(), e[i]);
    }
    // the CPU against itself 1 µm away, at desk points under the tilted luminaire's low end (the
    // synthetic file: before the pole fix these jumped by tens of per cent)
    let s = aimed(&a);
    let l = &s.luminaires[0].luminaire;
    for (x, y) in [(1.943, 1.342), (1.97, 1.376), (2.049, 1.478), (1.968, 1.228)] {
        let p = glam::DVec3::new(x, y, 0.75);
        let e0 = shading::illuminance(Method::Cubature, l, p, glam::DVec3::Z);
        for d in [1e-6, -1e-6, 1e-5] {
            let e1 = shading::illuminance(Method::Cubature, l, p + glam::DVec3::new(d, 0.5 * d, 0.0), glam::DVec3::Z);
            assert!((e1 - e0).abs() <= 1e-3 * e0, "cubature at {p} {e0} lx, {d} m away {e1} lx");
        }
    }
}

/// The tiers view (`View::Tiers`, `Renderer::read_auto_tiers`): per pixel, how many luminaires each
/// of `auto`'s tiers took on the GPU is what the CPU's `auto::Stats` counts at the pixel's world point
/// (Gauss rules = gauss4 + gauss5, near field, clipped point) — in the 24-luminaire office at `auto`
/// and `auto:50`, and in the near scene in two luminaire groups and bands; a pixel may differ where a
/// tier decision ties in f32 (≤ 1 % of the pixels). Another method leaves the counts at zero, and the
/// view draws them (green where a Gauss rule was taken, grey where all were point lights).
#[test]
fn tiers_view_counts_match_cpu() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let office = polylight::bench::run::office24(&Scene::load(&root.join("public/scenes/office.json")).unwrap());
    let near = near_scene_with(39, true);
    for (s, name, band) in [(&office, "auto", None), (&office, "auto:50", None), (&near, "auto:10", Some(96 * 16))] {
        let m = Method::parse(name).unwrap();
        let tol = m.auto_tolerance().unwrap();
        let mut r = gpu_rendered(s, band, m);
        let tiers = pollster::block_on(r.read_auto_tiers()).unwrap();
        let (gp, gn) = pollster::block_on(r.read_gbuffer()).unwrap();
        let lums: Vec<_> = s.luminaires.iter().map(|l| (&l.luminaire, l.dimming)).collect();
        let (mut n, mut differ, mut gpu_sum, mut cpu_sum) = (0usize, 0usize, [0u64; 3], [0u64; 3]);
        for i in 0..tiers.len() {
            if gp[i][3] < 0.0 {
                assert_eq!(tiers[i], [0, 0, 0], "{name}: a pixel without a surface has tiers");
                continue;
            }
            n += 1;
            let (_, st) = auto::illuminance_scene_tol(&lums, d3(gp[i]), d3(gn[i]), tol);
            let cpu = [(st.gauss4 + st.gauss5) as u32, st.near as u32, st.clipped as u32];
            if cpu != tiers[i] {
                differ += 1;
            }
            for k in 0..3 {
                gpu_sum[k] += tiers[i][k] as u64;
                cpu_sum[k] += cpu[k] as u64;
            }
        }
        eprintln!("{name}: {n} pixels, tiers (Gauss, near, clipped) GPU {gpu_sum:?} CPU {cpu_sum:?}, {differ} pixels differ");
        assert!(n > 3000, "{name}: only {n} pixels");
        assert!(differ * 100 <= n, "{name}: the tiers differ at {differ} of {n} pixels");
        assert!(gpu_sum[0] + gpu_sum[1] + gpu_sum[2] > 0, "{name}: auto refined nothing: the test shows nothing");
        for k in 0..3 {
            assert!(gpu_sum[k].abs_diff(cpu_sum[k]) * 100 <= cpu_sum[k].max(1) * 2 + 100, "{name}: tier {k}: GPU {} vs CPU {}", gpu_sum[k], cpu_sum[k]);
        }
        // the view: a Gauss-rule pixel is green-dominated, a point-only one grey
        let img = pollster::block_on(r.draw_to_rgba8(&polylight::gpu::DisplayParams { view: polylight::gpu::View::Tiers, exposure: s.exposure as f32, lux_scale: 1.0, diff_scale: 0.1, diff_floor_lux: 1.0, log_decades: 0.0, contours: false })).unwrap();
        let px = |i: usize| [img[4 * i], img[4 * i + 1], img[4 * i + 2]];
        if let Some(i) = (0..tiers.len()).find(|&i| gp[i][3] >= 0.0 && tiers[i][0] >= 2 && tiers[i][1] == 0 && tiers[i][2] == 0) {
            let [r_, g, b] = px(i);
            assert!(g > r_ + 60 && g > b + 60, "{name}: pixel {i} with tiers {:?} drawn {:?}", tiers[i], px(i));
        }
        if let Some(i) = (0..tiers.len()).find(|&i| gp[i][3] >= 0.0 && tiers[i] == [0, 0, 0]) {
            let [r_, g, b] = px(i);
            assert!(r_ == g && g == b, "{name}: point-only pixel {i} drawn {:?}", px(i));
        }
        // another method: no tiers
        r.set_method(Method::Cubature);
        r.accumulate(1).unwrap();
        assert!(pollster::block_on(r.read_auto_tiers()).unwrap().iter().all(|t| *t == [0, 0, 0]), "{name}: tiers left after cubature");
    }
}
