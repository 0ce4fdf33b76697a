//! Which tiers `auto` picks per room surface in the 24-luminaire office, per tolerance, and over the
//! pixels of the bench's view of it (256 × 144, the GPU's G-buffer).
//! cargo run --release --example auto_tiers
use glam::DVec3;
use polylight::bench::run::office24;
use polylight::luminaire::Luminaire;
use polylight::scene::Scene;
use polylight::shading::auto;

fn main() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let base = Scene::load(&root.join("public/scenes/office.json")).unwrap();
    let sc = office24(&base);
    let lums: Vec<(&Luminaire, f64)> = sc.luminaires.iter().map(|l| (&l.luminaire, l.dimming)).collect();
    for l in &base.luminaires {
        let (d, u) = l.luminaire.photometry.max_cd_down_up();
        println!("{}: down {:.1}% max down {d:.0} up {u:.0} cd, size {:.2} m", l.photometry_path, 100.0 * l.luminaire.photometry.downward_fraction(), l.luminaire.diameter());
    }
    let sz = sc.room.size;
    let n = 12;
    let surfaces: Vec<(&str, Box<dyn Fn(f64, f64) -> (DVec3, DVec3)>)> = vec![
        ("floor", Box::new(move |u, v| (DVec3::new(u * sz.x, v * sz.y, 0.0), DVec3::Z))),
        ("ceiling", Box::new(move |u, v| (DVec3::new(u * sz.x, v * sz.y, sz.z), DVec3::NEG_Z))),
        ("wall", Box::new(move |u, v| (DVec3::new(0.0, u * sz.y, v * sz.z), DVec3::X))),
    ];
    for tol in [0.01, 0.03, 0.1, 0.3, 1.0] {
        for (name, f) in &surfaces {
            let mut st = auto::Stats::default();
            for i in 0..n {
                for j in 0..n {
                    let (p, nn) = f((i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64);
                    let (_, s) = auto::illuminance_scene_tol(&lums, p, nn, tol);
                    st.used += s.used;
                    st.point += s.point;
                    st.gauss4 += s.gauss4;
                    st.gauss5 += s.gauss5;
                    st.near += s.near;
                    st.near2 += s.near2;
                    st.clipped += s.clipped;
                }
            }
            let px = (n * n) as f64;
            println!("tol {tol} {name:8}: per pixel used {:.1} point {:.1} gauss4 {:.2} gauss5 {:.2} near {:.2} (two levels {:.2}) clipped {:.2}", st.used as f64 / px, st.point as f64 / px, st.gauss4 as f64 / px, st.gauss5 as f64 / px, st.near as f64 / px, st.near2 as f64 / px, st.clipped as f64 / px);
        }
    }
    let (device, queue, _) = polylight::gpu::native::headless_device().unwrap();
    let mut r = polylight::gpu::Renderer::new(device, queue, wgpu::TextureFormat::Rgba8Unorm);
    r.resize(256, 144).unwrap();
    r.set_scene(&sc).unwrap();
    r.set_method(polylight::shading::Method::Point);
    r.accumulate(1).unwrap();
    let (pos, nrm) = pollster::block_on(r.read_gbuffer()).unwrap();
    for tol in [0.01, 0.03, 0.1, 0.3, 0.5] {
        let (mut st, mut px) = (auto::Stats::default(), 0usize);
        for (p, n) in pos.iter().zip(&nrm) {
            if p[3] < 0.0 {
                continue;
            }
            let (_, s) = auto::illuminance_scene_tol(&lums, DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64), DVec3::new(n[0] as f64, n[1] as f64, n[2] as f64), tol);
            px += 1;
            st.used += s.used;
            st.point += s.point;
            st.gauss4 += s.gauss4;
            st.gauss5 += s.gauss5;
            st.near += s.near;
            st.near2 += s.near2;
            st.clipped += s.clipped;
        }
        let f = px as f64;
        println!("tol {tol} view ({px} px): per pixel used {:.2} point {:.2} gauss4 {:.2} gauss5 {:.2} near {:.3} (two levels {:.3}) clipped {:.3}", st.used as f64 / f, st.point as f64 / f, st.gauss4 as f64 / f, st.gauss5 as f64 / f, st.near as f64 / f, st.near2 as f64 / f, st.clipped as f64 / f);
    }
}
