//! `auto+ltc`'s specular tiers in the glossy office (public/scenes/office_glossy.json) as the camera sees
//! it: the share of glossy luminaire-pixels by tier (`shading::auto_ltc::luminance_scene`), and
//! against `cubature+ltc` over the frame the NRMSE of the specular term and of the luminance.
//! cargo run --release --example auto_ltc [W H [TOL%]]
use glam::DVec3;
use polylight::gpu::{Renderer, native};
use polylight::scene::Scene;
use polylight::shading::ltc::LtcTable;
use polylight::shading::{self, Method, auto_ltc, cubature_ltc};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let (w, h) = if a.len() >= 3 { (a[1].parse().unwrap(), a[2].parse().unwrap()) } else { (128u32, 72u32) };
    let tol: f64 = a.get(3).map(|t| t.parse::<f64>().unwrap() * 1e-2).unwrap_or(0.01);
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let sc = Scene::load(&root.join(std::env::var("SCENE").unwrap_or("public/scenes/office_glossy.json".into()))).unwrap();
    let (device, queue, _) = native::headless_device().unwrap();
    let mut r = Renderer::new(device, queue, wgpu::TextureFormat::Rgba8Unorm);
    r.resize(w, h).unwrap();
    r.set_scene(&sc).unwrap();
    r.set_method(Method::Point);
    r.accumulate(1).unwrap();
    let (gp, gn) = pollster::block_on(r.read_gbuffer()).unwrap();
    let mats = sc.triangle_materials();
    let eye = sc.camera.position;
    let table = LtcTable::builtin();
    let lums: Vec<_> = sc.luminaires.iter().map(|l| (&l.luminaire, l.dimming)).collect();
    let (mut pts, mut full) = (0usize, 0usize);
    let (mut se, mut sr, mut le, mut lr) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let t0 = std::time::Instant::now();
    for i in 0..gp.len() {
        if gp[i][3] < 0.0 {
            continue;
        }
        let m = mats[gn[i][3] as usize];
        let p = DVec3::new(gp[i][0] as f64, gp[i][1] as f64, gp[i][2] as f64);
        let n = DVec3::new(gn[i][0] as f64, gn[i][1] as f64, gn[i][2] as f64);
        let (l, st) = auto_ltc::luminance_scene(&lums, p, n, eye, &m, table, tol);
        pts += st.point;
        full += st.full;
        // cubature+ltc: its E and its specular term per luminaire
        let (mut lc, mut sc_) = (0.0, 0.0);
        for (lu, dim) in &lums {
            if let Some(q) = shading::Query::new(lu, p, n) {
                let s = if m.specular > 0.0 && (eye - p).dot(q.n) > 0.0 { cubature_ltc::specular(&q, eye - p, &m, table, cubature_ltc::DEFAULT) } else { 0.0 };
                sc_ += dim * s;
                lc += dim * shading::luminance(Method::CubatureLtc, lu, p, n, eye, &m);
            }
        }
        se += (st.specular - sc_).powi(2);
        sr += sc_ * sc_;
        le += (l - lc).powi(2);
        lr += lc * lc;
    }
    let all = (pts + full).max(1) as f64;
    println!("{w}x{h}, tol {tol}: glossy luminaire-pixels by the point {:.1} %, full {:.1} % ({pts} / {full}; {:.1} s)", 100.0 * pts as f64 / all, 100.0 * full as f64 / all, t0.elapsed().as_secs_f64());
    println!("against cubature+ltc over the frame: specular NRMSE {:.4}, luminance NRMSE {:.4}", (se / sr.max(1e-300)).sqrt(), (le / lr.max(1e-300)).sqrt());
}
