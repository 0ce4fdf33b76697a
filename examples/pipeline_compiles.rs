//! Wall time of three first frames (reset before each) of each method at 32×18 in the glossy office
//! (for the progressive ones then of three more, not reset), and of four display draws: on lavapipe run it with MESA_SHADER_CACHE_DISABLE=true, where a method whose later
//! frames cost as much as its first compiles its shader again at every dispatch (shaders/common.wgsl,
//! lum_count, says when lavapipe does that).
//! MESA_SHADER_CACHE_DISABLE=true cargo run --release --example pipeline_compiles [METHOD,METHOD…]
use polylight::gpu::{DisplayParams, Renderer, View, native};
use polylight::scene::Scene;
use polylight::shading::Method;
use std::time::Instant;

fn main() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let sc = Scene::load(&root.join("public/scenes/office_glossy.json")).unwrap();
    let (device, queue, desc) = native::headless_device().unwrap();
    println!("adapter {desc}");
    let mut r = Renderer::new(device, queue, wgpu::TextureFormat::Rgba8Unorm);
    r.resize(32, 18).unwrap();
    r.set_scene(&sc).unwrap();
    let list = std::env::args().nth(1).unwrap_or_else(|| {
        let mut all: Vec<String> = Method::all().iter().map(|m| m.label()).collect();
        all.extend(["cubature-adaptive:1", "auto:10", "cubature+ltc", "auto+ltc", "specular-reference"].map(String::from));
        all.join(",")
    });
    for name in list.split(',') {
        let m = Method::parse(name).unwrap();
        r.set_method(m);
        let mut ts = Vec::new();
        for _ in 0..3 {
            r.reset();
            let t0 = Instant::now();
            r.accumulate(1).unwrap();
            r.device().poll(wgpu::PollType::wait_indefinitely()).unwrap();
            ts.push(format!("{:9.1}", t0.elapsed().as_secs_f64() * 1e3));
        }
        // a progressive method's next frames (not reset): specular-reference's later frames differ
        if matches!(m, Method::Mc { .. } | Method::Reference | Method::SpecularReference) {
            ts.push("| then".into());
            for _ in 0..3 {
                let t0 = Instant::now();
                r.accumulate(1).unwrap();
                r.device().poll(wgpu::PollType::wait_indefinitely()).unwrap();
                ts.push(format!("{:9.1}", t0.elapsed().as_secs_f64() * 1e3));
            }
        }
        println!("{:20} frames {} ms", m.label(), ts.join(" "));
    }
    for view in [View::Shaded, View::Shaded, View::Illuminance, View::Illuminance] {
        let p = DisplayParams { view, exposure: 1.0, lux_scale: 500.0, diff_scale: 0.1, diff_floor_lux: 1.0, log_decades: 0.0, contours: false };
        let t0 = Instant::now();
        pollster::block_on(r.draw_to_rgba8(&p)).unwrap();
        println!("draw {view:?} {:9.1} ms", t0.elapsed().as_secs_f64() * 1e3);
    }
}
