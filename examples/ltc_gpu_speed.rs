//! Wall time per frame of `point`, `cubature`, `cubature+ltc`, `cubature-adaptive:1`, `auto` and `auto+ltc` in the glossy office
//! (public/scenes/office_glossy.json), interleaved so that the machine's load hits them alike.
//! cargo run --release --example ltc_gpu_speed [W H ROUNDS]; with OFFICE24=1 the same room with 24
//! luminaires (the bench's `office-glossy-24`).
use polylight::gpu::{Renderer, native};
use polylight::scene::Scene;
use polylight::shading::Method;
use std::time::Instant;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let (w, h, rounds) = if a.len() >= 4 { (a[1].parse().unwrap(), a[2].parse().unwrap(), a[3].parse().unwrap()) } else { (256u32, 144u32, 5usize) };
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut sc = Scene::load(&root.join("public/scenes/office_glossy.json")).unwrap();
    if std::env::var("OFFICE24").is_ok_and(|v| v == "1") {
        sc = polylight::bench::run::office24(&sc);
    }
    let (device, queue, desc) = native::headless_device().unwrap();
    println!("adapter {desc}, {w}x{h}, {} luminaires", sc.luminaires.len());
    let mut r = Renderer::new(device, queue, wgpu::TextureFormat::Rgba8Unorm);
    r.resize(w, h).unwrap();
    r.set_scene(&sc).unwrap();
    // METHODS=a,b,… instead (the first is the ratios' base, the second the "× cubature" column's)
    let methods: Vec<Method> = match std::env::var("METHODS") {
        Ok(l) => l.split(',').map(|m| Method::parse(m).unwrap()).collect(),
        Err(_) => vec![Method::Point, Method::Cubature, Method::CubatureLtc, Method::CubatureAdaptive { levels: 1 }, Method::Auto { tol_permille: 10 }, Method::AutoLtc { tol_permille: 10 }],
    };
    let mut times = vec![Vec::new(); methods.len()];
    for round in 0..rounds + 1 {
        for (i, m) in methods.iter().enumerate() {
            r.set_method(*m);
            r.reset();
            let t0 = Instant::now();
            r.accumulate(1).unwrap();
            r.device().poll(wgpu::PollType::wait_indefinitely()).unwrap();
            if round > 0 {
                times[i].push(t0.elapsed().as_secs_f64() * 1e3);
            }
        }
    }
    let med = |v: &mut Vec<f64>| {
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        v[v.len() / 2]
    };
    let meds: Vec<f64> = times.iter_mut().map(med).collect();
    for (i, m) in methods.iter().enumerate() {
        println!("{:14} median {:8.1} ms  × point {:6.2}  × cubature {:5.2}", m.label(), meds[i], meds[i] / meds[0], meds[i] / meds[1]);
    }
}
