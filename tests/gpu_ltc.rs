//! Issue 7, GPU: the WGSL LTC twin (shaders/ltc.wgsl) against the CPU (src/shading/ltc.rs) on the
//! headless adapter (lavapipe in CI), and naga validation of the composed `cubature+ltc` module.
use glam::DVec3;
use polylight::gpu::{native, shaders};
use polylight::shading::ggx;
use polylight::shading::ltc::{self, LtcTable};
mod gpu_common;
use gpu_common::run_compute;

fn validate(name: &str, src: &str) {
    let module = naga::front::wgsl::parse_str(src).unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(src)));
    naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::all())
        .validate(&module)
        .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(src)));
}

#[test]
fn cubature_ltc_wgsl_validates() {
    for kind in shaders::Kind::ALL {
        validate("cubature_ltc.wgsl", &shaders::compose_gloss(kind));
    }
}

const QUERY_VEC4: usize = 6; // (cos_v, roughness, n, 0), 5 vertices

/// The GPU's lookup (norm, fresnel) and LTC polygon integral (ltc.wgsl's stream: ltc_transform, ltc_clip_edge, ltc_integral) equal the CPU's (f32 vs f64) to 0.5 %
/// (or 2e-5 absolute) over views from normal to grazing, roughness 0 to 1 and polygons that cross the
/// LTC horizon.
#[test]
fn ltc_integral_matches_cpu() {
    let (device, queue, desc) = native::headless_device().expect("a GPU adapter (Mesa lavapipe: apt-get install mesa-vulkan-drivers)");
    eprintln!("adapter: {desc}");
    let table = LtcTable::builtin();
    // Queries: a pentagon-ish polygon above the point, moved around the hemisphere.
    let mut q: Vec<(f64, f64, Vec<DVec3>)> = Vec::new();
    for &cos_v in &[1.0, 0.9, 0.6, 0.3, 0.1, 0.02] {
        for &r in &[0.0, 0.05, 0.2, 0.45, 0.7, 1.0] {
            for &(cx, cy, h) in &[(0.0, 0.0, 1.0), (1.5, 0.3, 1.0), (-2.0, 0.5, 0.6), (0.7, -0.2, 0.05), (4.0, 0.0, 0.3)] {
                let poly: Vec<DVec3> = (0..5)
                    .map(|k| {
                        let a = k as f64 * std::f64::consts::TAU / 5.0;
                        DVec3::new(cx + 0.4 * a.cos(), cy + 0.3 * a.sin(), h)
                    })
                    .collect();
                q.push((cos_v, r, poly));
            }
        }
    }
    let mut words: Vec<f32> = Vec::new();
    for (cv, r, poly) in &q {
        words.extend_from_slice(&[*cv as f32, *r as f32, poly.len() as f32, 0.0]);
        for v in poly {
            words.extend_from_slice(&[v.x as f32, v.y as f32, v.z as f32, 0.0]);
        }
    }
    let src = format!(
        "{}\n@group(0) @binding(0) var<storage, read> ltc_table: array<vec4f>;\n\
         @group(0) @binding(1) var<storage, read> queries: array<vec4f>;\n\
         @group(0) @binding(2) var<storage, read_write> results: array<vec4f>;\n{}\n\
         @compute @workgroup_size(64) fn main(@builtin(global_invocation_id) gid: vec3u) {{\n\
           let i = gid.x; if (i >= arrayLength(&results)) {{ return; }}\n\
           let h = queries[i * {QUERY_VEC4}u];\n\
           let n = u32(h.z);\n\
           let c = ltc_lookup(h.x, h.y);\n\
           var acc = ltc_sum_new();\n\
           if (n >= 3u) {{\n\
             let v0 = ltc_transform(c.minv, queries[i * {QUERY_VEC4}u + 1u].xyz);\n\
             var a = v0;\n\
             for (var k = 0u; k < n; k = k + 1u) {{\n\
               var b = v0;\n\
               if (k + 1u < n) {{ b = ltc_transform(c.minv, queries[i * {QUERY_VEC4}u + 2u + k].xyz); }}\n\
               ltc_clip_edge(&acc, a, b);\n\
               a = b;\n\
             }}\n\
           }}\n\
           results[i] = vec4f(ltc_integral(acc), c.norm, c.fresnel, 0.0);\n\
         }}",
        shaders::TYPES, // (types.wgsl precedes ltc.wgsl in every composition: `sane`)
        shaders::LTC
    );
    validate("ltc.wgsl (test)", &src);
    let out = run_compute(&device, &queue, "ltc test", &src, &[bytemuck::cast_slice(&table.gpu_words()), bytemuck::cast_slice(&words)], (q.len() * 16) as u64, q.len() as u32);
    let out: Vec<f32> = bytemuck::cast_slice(&out).to_vec();
    let mut worst: f64 = 0.0;
    for (k, (cv, r, poly)) in q.iter().enumerate() {
        let c = table.lookup(*cv, *r);
        let cpu = ltc::integrate_polygon(&c.minv_mat(), poly);
        let g = &out[4 * k..4 * k + 4];
        for (name, gv, cv_) in [("integral", g[0] as f64, cpu), ("norm", g[1] as f64, c.norm), ("fresnel", g[2] as f64, c.fresnel)] {
            assert!(gv.is_finite() && gv >= 0.0, "query {k} {name}: {gv}");
            let d = (gv - cv_).abs();
            if cv_ > 1e-3 {
                worst = worst.max(d / cv_);
            }
            assert!(d <= 5e-3 * cv_ + 2e-5, "query {k} (cos {cv}, r {r}) {name}: GPU {gv} CPU {cv_}");
        }
    }
    eprintln!("LTC WGSL vs CPU: {} queries, worst relative difference {worst:.2e}", q.len());
    let _ = ggx::ALPHA_MIN;
}
