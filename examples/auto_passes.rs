//! GPU time of each illuminance pass of `auto` (and the other methods given) in the 24-luminaire
//! office, by timestamp queries: the median over ROUNDS frames of each pass (classify, indirect
//! sizes, Gauss rules, clipped point, near field) — where `auto`'s time goes on this adapter.
//! cargo run --release --example auto_passes [W H ROUNDS]  (METHODS=point,auto,auto:50 by default;
//! POLYLIGHT_ROOT the repository when run from elsewhere: scripts/device-bench.sh passes)
use polylight::bench::run::office24;
use polylight::gpu::{PassTimestamps, Renderer, native};
use polylight::scene::Scene;
use polylight::shading::Method;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let (w, h, rounds) = if a.len() >= 4 { (a[1].parse().unwrap(), a[2].parse().unwrap(), a[3].parse().unwrap()) } else { (256u32, 144u32, 7usize) };
    // (POLYLIGHT_ROOT: the repository when the binary runs elsewhere than it was built, scripts/device-bench.sh)
    let root = std::path::PathBuf::from(std::env::var("POLYLIGHT_ROOT").unwrap_or_else(|_| env!("CARGO_MANIFEST_DIR").into()));
    let base = Scene::load(&root.join("public/scenes/office.json")).unwrap();
    let sc = office24(&base);
    let (device, queue, desc, granted) = native::headless_device_with(wgpu::Features::TIMESTAMP_QUERY).unwrap();
    assert!(granted.contains(wgpu::Features::TIMESTAMP_QUERY), "this adapter has no timestamp queries");
    println!("adapter {desc}, {w}x{h}, {} luminaires", sc.luminaires.len());
    let ts = PassTimestamps::new(&device);
    let mut r = Renderer::new(device.clone(), queue.clone(), wgpu::TextureFormat::Rgba8Unorm);
    r.resize(w, h).unwrap();
    r.set_scene(&sc).unwrap();
    r.set_pass_timer(Some(ts.set.clone()));
    let methods: Vec<Method> = std::env::var("METHODS").unwrap_or("point,auto,auto:50".into()).split(',').map(|m| Method::parse(m).unwrap()).collect();
    let mut times: Vec<Vec<Vec<f64>>> = vec![Vec::new(); methods.len()];
    for _ in 0..rounds {
        for (i, m) in methods.iter().enumerate() {
            r.set_method(*m);
            for _ in 0..2 {
                r.reset();
                r.accumulate(1).unwrap();
                let n = r.timed_passes();
                ts.submit_readback(&device, &queue, n);
                ts.read.slice(..).map_async(wgpu::MapMode::Read, |_| {});
                device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
                let per: Vec<f64> = {
                    let data = ts.read.slice(..).get_mapped_range().unwrap();
                    let v: &[u64] = bytemuck::cast_slice(&data[..]);
                    v[..2 * n as usize].chunks_exact(2).map(|p| (p[1] - p[0]) as f64 * queue.get_timestamp_period() as f64 * 1e-6).collect()
                };
                ts.read.unmap();
                times[i].push(per);
            }
        }
    }
    for (i, m) in methods.iter().enumerate() {
        let np = times[i][0].len();
        let med = |k: usize| {
            let mut v: Vec<f64> = times[i].iter().skip(1).step_by(2).map(|t| t[k]).collect();
            v.sort_by(|a, b| a.partial_cmp(b).unwrap());
            v[v.len() / 2]
        };
        let mut tot: Vec<f64> = times[i].iter().skip(1).step_by(2).map(|t| t.iter().sum()).collect();
        tot.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let parts: Vec<String> = (0..np).map(|k| format!("{:.2}", med(k))).collect();
        println!("{:12} total {:7.2} ms  passes [{}]", m.label(), tot[tot.len() / 2], parts.join(", "));
    }
}
