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

/// Runs WGSL `src` (entry point `main`, workgroups of 64) once over `items` invocations: `inputs` bound
/// as read-only storage buffers at bindings 0, 1, …, and an output storage buffer of `out_bytes`
/// bytes at the next binding, whose contents it returns. For the tests of single WGSL functions
/// (tests/gpu_ltc.rs, tests/gpu_sane.rs).
pub fn run_compute(device: &wgpu::Device, queue: &wgpu::Queue, label: &str, src: &str, inputs: &[&[u8]], out_bytes: u64, items: u32) -> Vec<u8> {
    use wgpu::util::DeviceExt;
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor { label: Some(label), source: wgpu::ShaderSource::Wgsl(src.into()) });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(label),
        layout: None,
        module: &module,
        entry_point: Some("main"),
        compilation_options: Default::default(),
        cache: None,
    });
    let bufs: Vec<wgpu::Buffer> = inputs
        .iter()
        .map(|b| device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: Some(label), contents: b, usage: wgpu::BufferUsages::STORAGE }))
        .collect();
    let out = device.create_buffer(&wgpu::BufferDescriptor { label: Some(label), size: out_bytes, usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC, mapped_at_creation: false });
    let read = device.create_buffer(&wgpu::BufferDescriptor { label: Some(label), size: out_bytes, usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST, mapped_at_creation: false });
    let entries: Vec<wgpu::BindGroupEntry> = bufs
        .iter()
        .chain(std::iter::once(&out))
        .enumerate()
        .map(|(i, b)| wgpu::BindGroupEntry { binding: i as u32, resource: b.as_entire_binding() })
        .collect();
    let bg = device.create_bind_group(&wgpu::BindGroupDescriptor { label: Some(label), layout: &pipeline.get_bind_group_layout(0), entries: &entries });
    let mut enc = device.create_command_encoder(&Default::default());
    {
        let mut pass = enc.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bg, &[]);
        pass.dispatch_workgroups(items.div_ceil(64), 1, 1);
    }
    enc.copy_buffer_to_buffer(&out, 0, &read, 0, out_bytes);
    queue.submit([enc.finish()]);
    read.slice(..).map_async(wgpu::MapMode::Read, |r| r.expect("map"));
    device.poll(wgpu::PollType::wait_indefinitely()).expect("poll");
    let data = read.slice(..).get_mapped_range().expect("mapped").to_vec();
    read.unmap();
    data
}
