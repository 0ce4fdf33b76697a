//! Wall time per illuminance frame of a few methods in the 24-luminaire office, interleaved (so
//! that the machine's load hits them alike), and the NRMSE of each against `cubature-adaptive:2`
//! (a cheap stand-in for the reference). cargo run --release --example auto_speed [W H ROUNDS]
use polylight::bench::run::office24;
use polylight::gpu::{Renderer, native};
use polylight::scene::Scene;
use polylight::shading::Method;
use std::time::Instant;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let (w, h, rounds) = if a.len() >= 4 { (a[1].parse().unwrap(), a[2].parse().unwrap(), a[3].parse().unwrap()) } else { (256u32, 144u32, 5usize) };
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let base = Scene::load(&root.join("public/scenes/office.json")).unwrap();
    let sc = office24(&base);
    let (device, queue, desc) = native::headless_device().unwrap();
    println!("adapter {desc}, {w}x{h}, {} luminaires", sc.luminaires.len());
    let mut r = Renderer::new(device, queue, wgpu::TextureFormat::Rgba8Unorm);
    r.resize(w, h).unwrap();
    r.set_scene(&sc).unwrap();
    let mut methods = vec![Method::Point, Method::parse("auto").unwrap(), Method::Cubature, Method::CubatureAdaptive { levels: 1 }];
    if let Ok(extra) = std::env::var("METHODS") {
        methods = extra.split(',').map(|m| Method::parse(m).unwrap()).collect();
    }
    let mut truth = None;
    r.set_method(Method::CubatureAdaptive { levels: 2 });
    r.accumulate(1).unwrap();
    truth.replace(pollster::block_on(r.read_illuminance()).unwrap());
    let truth = truth.unwrap();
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
            if round == rounds {
                let e = pollster::block_on(r.read_illuminance()).unwrap();
                let (mut se, mut sr) = (0.0, 0.0);
                for (x, t) in e.iter().zip(&truth) {
                    se += ((x - t) as f64).powi(2);
                    sr += (*t as f64).powi(2);
                }
                times[i].sort_by(|a, b| a.partial_cmp(b).unwrap());
                println!("{:20} median {:8.1} ms  nrmse vs adaptive:2 {:.4}", m.label(), times[i][times[i].len() / 2], (se / sr).sqrt());
            }
        }
    }
}
