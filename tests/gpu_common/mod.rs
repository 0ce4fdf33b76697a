//! Shared by the GPU tests: synthetic photometry, small scenes, the headless renderer.
#![allow(dead_code)]
use glam::DVec3;
use polylight::gpu::{Renderer, native};
use polylight::photometry::*;
use polylight::scene::Scene;
use std::sync::Arc;

/// A photometry from a function I(C, γ) on the given grid (candela).
pub fn photometry(cs: Vec<f64>, gs: Vec<f64>, len_m: f64, wid_m: f64, f: impl Fn(f64, f64) -> f64) -> Photometry {
    let mut candela = Vec::new();
    for &c in &cs {
        for &g in &gs {
            candela.push(f(c, g));
        }
    }
    let mut p = Photometry::from_grid(cs, gs, candela, len_m, wid_m).expect("a valid synthetic grid");
    p.manufacturer = "test".into();
    p
}

/// A Lambertian emitter I(γ) = I0·cos γ (downward only), 1° steps.
pub fn lambertian(i0: f64, len_m: f64, wid_m: f64) -> Photometry {
    photometry(vec![0.0], (0..=180).map(|g| g as f64).collect(), len_m, wid_m, move |_, g| (i0 * g.to_radians().cos()).max(0.0))
}

/// An asymmetric profile over the whole sphere (24 C planes, 5° γ steps), emitting up and down.
pub fn asymmetric(i0: f64, len_m: f64, wid_m: f64) -> Photometry {
    photometry((0..24).map(|i| i as f64 * 15.0).collect(), (0..=36).map(|j| j as f64 * 5.0).collect(), len_m, wid_m, move |c, g| {
        let gr = g.to_radians();
        let down = gr.cos().max(0.0).powf(1.5) * (1.0 + 0.6 * c.to_radians().cos());
        let up = 0.15 * (-gr.cos()).max(0.0);
        i0 * (down + up) + 5.0 * gr.sin()
    })
}

/// Builds a scene from JSON where `photometry` names map to the given synthetic photometries.
pub fn scene(json: &str, named: &[(&str, Arc<Photometry>)]) -> Scene {
    let v: serde_json::Value = serde_json::from_str(json).expect("test scene JSON");
    Scene::from_value(&v, &mut |p: &str| named.iter().find(|(n, _)| *n == p).map(|(_, a)| a.clone()).ok_or_else(|| format!("no photometry {p}"))).expect("test scene")
}

/// The headless renderer; panics (the test fails) when no adapter exists.
pub fn renderer() -> Renderer {
    let (r, desc) = native::headless_renderer().expect("a GPU adapter (Mesa lavapipe: apt-get install mesa-vulkan-drivers)");
    eprintln!("adapter: {desc}");
    r
}

pub fn d3(p: [f32; 4]) -> DVec3 {
    DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)
}

/// The CPU's E at (p, n) from every luminaire of the scene by method `m` (dimming included), as the
/// GPU sums it: `auto` over the whole scene (its budget is the pixel's), every other method per
/// luminaire.
pub fn cpu_illuminance(s: &Scene, m: polylight::shading::Method, p: DVec3, n: DVec3) -> f64 {
    use polylight::shading::{self, Method};
    if let Method::Auto { tol_permille } = m {
        let lums: Vec<_> = s.luminaires.iter().map(|l| (&l.luminaire, l.dimming)).collect();
        return shading::auto::illuminance_scene_tol(&lums, p, n, tol_permille as f64 * 1e-3).0;
    }
    s.luminaires.iter().map(|l| l.dimming * shading::illuminance(m, &l.luminaire, p, n)).sum()
}
