//! Repro (found by the bench's glossy rooms, issue 7 item 7) of what was a lavapipe artefact: the GPU
//! `reference` was not additive over luminaires. Cause: gallivm (llvmpipe) caps every loop at 65535
//! iterations per shader invocation; the 4 × 4 Gauss loops and the axis search, summed over panels,
//! triangles and luminaires, passed it, and later luminaires read 0. Fixed by unrolling those loops
//! — now: the renderer dispatches the reference one luminaire at a time (src/gpu/mod.rs) and its
//! axis search is unrolled (shaders/axis_search_unrolled.wgsl); this prints GPU/CPU ≈ 1 for every list.
//! Env: FRAMES=N, EACH=1 (each luminaire alone), LISTS="4,5;0,1,2", BAND=pixels per dispatch.
//! Before the fix: In the 24-luminaire office (`bench::run::office24` of office_glossy.json, 32×18
//! pixels, one frame) luminaires 4 and 5 each match the CPU reference alone, but together the sum at
//! a pixel misses most of the second one, and the result depends on their order.
//! `cargo run --release --example gpu_reference_order` prints, per luminaire list, the GPU and CPU sums
//! over every 7th pixel and the worst pixel (lavapipe 22.3.6: [4,5] px 0 GPU 2.83, CPU 12.03;
//! [5,4] GPU 10.53; [5] 8.91; [4] 2.83). With `DIM0=1` the first luminaire of each pair is dimmed to 0
//! (computed, not counted): [4(dim 0),5] px 0 GPU 0.00, CPU 8.91 — computing luminaire 4 first wipes
//! luminaire 5's contribution there, so per-invocation state leaks between luminaires (or the driver
//! miscompiles the loop); the CPU `cubature+ltc` twin agrees with the GPU to 2e-5 in the same room.
use polylight::gpu::native::headless_renderer;
use polylight::scene::Scene;
use polylight::shading::{self, Method};

fn main() {
    let base = Scene::load(std::path::Path::new("public/scenes/office_glossy.json")).expect("office_glossy.json");
    let all = polylight::bench::run::office24(&base).luminaires;
    let (mut r, adapter) = headless_renderer().expect("a GPU adapter");
    println!("{adapter}");
    let lists: Vec<Vec<usize>> = if let Ok(l) = std::env::var("LISTS") { l.split(';').map(|x| x.split(',').map(|v| v.parse().unwrap()).collect()).collect() } else if std::env::var("EACH").is_ok() { (0..24).map(|i| vec![i]).collect() } else { vec![vec![4usize], vec![5], vec![4, 5], vec![5, 4], vec![0, 5], (0..24).collect()] };
    for list in lists {
        let mut scene = base.clone();
        scene.luminaires = list.iter().map(|&i| all[i].clone()).collect();
        if std::env::var("DIM0").is_ok() && scene.luminaires.len() == 2 {
            scene.luminaires[0].dimming = 0.0;
        }
        r.resize(32, 18).unwrap();
        if let Ok(b) = std::env::var("BAND") { r.set_band_pixels(b.parse().unwrap()); }
        r.set_scene(&scene).unwrap();
        r.set_method(Method::Reference);
        r.reset();
        r.accumulate(std::env::var("FRAMES").ok().and_then(|f| f.parse().ok()).unwrap_or(1)).unwrap();
        let e = pollster::block_on(r.read_illuminance()).unwrap();
        let (gp, gn) = pollster::block_on(r.read_gbuffer()).unwrap();
        let (mut sg, mut sc, mut worst) = (0.0, 0.0, (0.0, 0usize, 0.0f32, 0.0));
        for k in (0..e.len()).step_by(7) {
            if gp[k][3] < 0.0 {
                continue;
            }
            let p = glam::DVec3::new(gp[k][0] as f64, gp[k][1] as f64, gp[k][2] as f64);
            let n = glam::DVec3::new(gn[k][0] as f64, gn[k][1] as f64, gn[k][2] as f64);
            let cpu: f64 = scene.luminaires.iter().map(|l| l.dimming * shading::illuminance(Method::Reference, &l.luminaire, p, n)).sum();
            sg += e[k] as f64;
            sc += cpu;
            let rel = (e[k] as f64 - cpu).abs() / cpu.max(1e-9);
            if rel > worst.0 {
                worst = (rel, k, e[k], cpu);
            }
        }
        println!("{list:?}: GPU/CPU sum {:.4}; px 0 GPU {:.2} CPU {:.2}; worst px {} rel {:.3} (GPU {:.2}, CPU {:.2})", sg / sc, e[0], 0.0f64.max(
            { let p = glam::DVec3::new(gp[0][0] as f64, gp[0][1] as f64, gp[0][2] as f64); let n = glam::DVec3::new(gn[0][0] as f64, gn[0][1] as f64, gn[0][2] as f64); scene.luminaires.iter().map(|l| l.dimming * shading::illuminance(Method::Reference, &l.luminaire, p, n)).sum::<f64>() }),
            worst.1, worst.0, worst.2, worst.3);
    }
}
