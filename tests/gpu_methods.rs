//! Every method's WGSL twin against its CPU specification, per pixel, at the pixel's world point
//! (read back from the G-buffer): |E_gpu − E_cpu| / E_cpu ≤ 0.5 % wherever E_cpu is at least 1e-3 of
//! the image's largest E (below that the relative error is f32 noise on ~0 lx). Prints the worst.
mod gpu_common;
use gpu_common::*;
use polylight::gpu::Renderer;
use polylight::scene::Scene;
use polylight::shading::{self, Method};
use std::sync::Arc;

const TOL: f64 = 5e-3;

/// Two luminaires of different profile and orientation (one tilted), a box, camera seeing floor,
/// walls, ceiling and the box.
fn test_scene() -> Scene {
    let a = Arc::new(asymmetric(900.0, 0.6, 0.3));
    let b = Arc::new(lambertian(400.0, 0.3, 0.3));
    scene(
        r#"{"room":{"size":[4,3,2.8]},
            "boxes":[{"min":[1.6,1.0,0],"max":[2.6,1.8,0.75],"reflectance":0.4}],
            "luminaires":[
              {"photometry":"a","position":[2,1.5,2.6],"nadir":[0,0,-1],"c0":[1,0,0]},
              {"photometry":"b","position":[0.8,2.2,2.2],"nadir":[0.3,-0.2,-1],"c0":[0,1,0],"dimming":0.7}],
            "camera":{"position":[3.7,0.3,1.9],"target":[1.5,2.0,0.6],"fov_y_deg":75},
            "method":"cubature"}"#,
        &[("a", a), ("b", b)],
    )
}

/// (worst relative error, pixels compared) of `m` on the GPU against the CPU at the G-buffer points.
pub fn compare(r: &mut Renderer, s: &Scene, m: Method, frames: u32, cpu: &dyn Fn(&Scene, glam::DVec3, glam::DVec3) -> f64) -> (f64, usize, f64, usize) {
    r.set_method(m);
    r.accumulate(frames).unwrap();
    let e = pollster::block_on(r.read_illuminance()).unwrap();
    let (gp, gn) = pollster::block_on(r.read_gbuffer()).unwrap();
    let cpu_e: Vec<f64> = (0..e.len()).map(|i| if gp[i][3] < 0.0 { 0.0 } else { cpu(s, d3(gp[i]), d3(gn[i])) }).collect();
    let emax = cpu_e.iter().copied().fold(0.0, f64::max);
    assert!(emax > 0.0, "{}: the scene is dark", m.name());
    let mut worst = 0.0f64;
    let mut n = 0;
    let mut over = Vec::new();
    for i in 0..e.len() {
        assert!(e[i].is_finite() && e[i] >= 0.0, "{}: pixel {i} is {}", m.name(), e[i]);
        if cpu_e[i] < 1e-3 * emax {
            continue;
        }
        let rel = (e[i] as f64 - cpu_e[i]).abs() / cpu_e[i];
        if rel > worst {
            worst = rel;
        }
        if rel > TOL {
            over.push((i, rel, e[i], cpu_e[i], gp[i], gn[i]));
        }
        n += 1;
    }
    if !over.is_empty() {
        over.sort_by(|a, b| b.1.partial_cmp(&a.1).unwrap());
        eprintln!("{}: {} pixels over {TOL}; worst (pixel, rel, gpu, cpu, point, normal): {:?}", m.label(), over.len(), &over[..over.len().min(3)]);
    }
    (worst, n, emax, over.len())
}

fn cpu_sum(m: Method) -> impl Fn(&Scene, glam::DVec3, glam::DVec3) -> f64 {
    move |s: &Scene, p, n| cpu_illuminance(s, m, p, n)
}

#[test]
fn deterministic_methods_match_cpu_per_pixel() {
    let s = test_scene();
    let mut r = renderer();
    r.resize(96, 72).unwrap();
    r.set_scene(&s).unwrap();
    let mut report = Vec::new();
    let mut failed = Vec::new();
    for m in [Method::Point, Method::Structured, Method::Mrp, Method::Closest, Method::CubatureEq9, Method::Cubature, Method::CubatureDotout, Method::Lambert, Method::CubatureAdaptive { levels: 1 }, Method::CubatureAdaptive { levels: 2 }] {
        let (worst, n, emax, _) = compare(&mut r, &s, m, 1, &cpu_sum(m));
        report.push(format!("{:20} worst {:.2e} over {n} pixels (max E {emax:.1} lx)", m.label(), worst));
        assert!(n > 1000, "{}: only {n} pixels compared", m.name());
        if worst > TOL {
            failed.push(m.name());
        }
    }
    eprintln!("GPU vs CPU, 96x72:\n{}", report.join("\n"));
    assert!(failed.is_empty(), "methods over {TOL}: {failed:?}\n{}", report.join("\n"));
}

/// `mc`: the GPU draws the CPU's random stream (SplitMix64 from the bits of p and n, salt = frame),
/// so frame 0 is the CPU's `mc` estimate and F frames are the mean of F CPU estimates with salts 0..F.
#[test]
fn mc_matches_cpu_per_pixel() {
    let s = test_scene();
    let mut r = renderer();
    r.resize(96, 72).unwrap();
    r.set_scene(&s).unwrap();
    let mut report = Vec::new();
    for (samples, frames) in [(8u32, 1u32), (4, 3)] {
        let m = Method::Mc { samples };
        let cpu = move |s: &Scene, p: glam::DVec3, n: glam::DVec3| -> f64 {
            s.luminaires
                .iter()
                .map(|l| {
                    let Some(q) = shading::Query::new(&l.luminaire, p, n) else { return 0.0 };
                    let mean: f64 = (0..frames).map(|f| shading::sanitize(shading::mc::eval_seeded(&q, samples, shading::mc::seed_for(q.p, q.n, f as u64)))).sum::<f64>() / frames as f64;
                    l.dimming * mean
                })
                .sum()
        };
        r.reset();
        let (worst, n, emax, over) = compare(&mut r, &s, m, frames, &cpu);
        report.push(format!("mc:{samples} x {frames} frames worst {worst:.2e} over {n} pixels (max E {emax:.1} lx), {over} pixels over {TOL}"));
        assert!(n > 1000);
        assert!(worst <= TOL, "{}", report.join("\n"));
    }
    eprintln!("{}", report.join("\n"));
}

/// `reference`: the GPU's shifted composite Gauss rule, averaged over frames, against the CPU's
/// adaptive Gauss–Kronrod (1e-4), at every 4th pixel.
#[test]
fn reference_matches_cpu() {
    let s = test_scene();
    let mut r = renderer();
    r.resize(64, 48).unwrap();
    r.set_scene(&s).unwrap();
    r.set_method(Method::Reference);
    r.accumulate(4).unwrap();
    let e = pollster::block_on(r.read_illuminance()).unwrap();
    let (gp, gn) = pollster::block_on(r.read_gbuffer()).unwrap();
    let cpu = cpu_sum(Method::Reference);
    let idx: Vec<usize> = (0..e.len()).step_by(4).filter(|&i| gp[i][3] >= 0.0).collect();
    let cpu_e: Vec<f64> = idx.iter().map(|&i| cpu(&s, d3(gp[i]), d3(gn[i]))).collect();
    let emax = cpu_e.iter().copied().fold(0.0, f64::max);
    let (mut worst, mut n, mut sq, mut sref) = (0.0f64, 0, 0.0, 0.0);
    for (k, &i) in idx.iter().enumerate() {
        assert!(e[i].is_finite() && e[i] >= 0.0);
        if cpu_e[k] < 1e-3 * emax {
            continue;
        }
        let d = e[i] as f64 - cpu_e[k];
        worst = worst.max(d.abs() / cpu_e[k]);
        sq += d * d;
        sref += cpu_e[k] * cpu_e[k];
        n += 1;
    }
    let nrmse = (sq / sref).sqrt();
    eprintln!("reference x 4 frames: worst {worst:.2e}, NRMSE {nrmse:.2e} over {n} pixels (max E {emax:.1} lx)");
    assert!(n > 400);
    assert!(worst <= TOL, "worst {worst}");
}

/// `reference` with narrow beams seen from close by (the case the CPU's 20° seeding is for): the
/// real narrow-beam files of tests/data 0.6 m from a wall and the floor, every 3rd pixel.
#[test]
fn reference_narrow_beams_match_cpu() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let mut r = renderer();
    r.resize(28, 21).unwrap();
    let mut report = Vec::new();
    for f in ["tight_focused.ies", "cylinder_narrow.ies", "eulumdat-luminance_sample_03.ldt", "parallel_beam.ies"] {
        let ph = Arc::new(polylight::photometry::Photometry::load(&dir.join(f)).unwrap());
        let s = scene(
            r#"{"room":{"size":[3,3,2.5]},"luminaires":[
                  {"photometry":"p","position":[1.5,1.5,0.6]},
                  {"photometry":"p","position":[0.6,1.5,1.2],"nadir":[-1,0,0.2],"c0":[0,1,0]}],
                "camera":{"position":[2.9,1.5,1.6],"target":[0.5,1.5,0.3],"fov_y_deg":90}}"#,
            &[("p", ph)],
        );
        r.set_scene(&s).unwrap();
        r.set_method(Method::Reference);
        r.accumulate(4).unwrap();
        let e = pollster::block_on(r.read_illuminance()).unwrap();
        let (gp, gn) = pollster::block_on(r.read_gbuffer()).unwrap();
        let cpu = cpu_sum(Method::Reference);
        let idx: Vec<usize> = (0..e.len()).step_by(3).filter(|&i| gp[i][3] >= 0.0).collect();
        let ce: Vec<f64> = idx.iter().map(|&i| cpu(&s, d3(gp[i]), d3(gn[i]))).collect();
        let emax = ce.iter().copied().fold(0.0, f64::max);
        let mut worst = 0.0f64;
        for (k, &i) in idx.iter().enumerate() {
            if ce[k] > 1e-3 * emax {
                worst = worst.max((e[i] as f64 - ce[k]).abs() / ce[k]);
            }
        }
        report.push(format!("{f}: worst {worst:.2e} (max E {emax:.0} lx){}", if worst > TOL { " FAIL" } else { "" }));
    }
    eprintln!("reference, narrow beams near field, 4 frames:\n{}", report.join("\n"));
    assert!(!report.iter().any(|l| l.contains("FAIL")));
}
