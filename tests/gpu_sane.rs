//! `sane` (shaders/types.wgsl), the test every method's value passes before the GPU sums it, on the
//! headless adapter: the same answer as `x > 0 && x < 3e38` under IEEE rules (shading::sanitize) for
//! NaNs, infinities, both zeros, subnormals, the bounds and a sweep over all bit patterns.
mod gpu_common;
use gpu_common::run_compute;
use polylight::gpu::{native, shaders};

fn ieee(x: f32) -> bool {
    x > 0.0 && x < 3.0e38
}

#[test]
fn sane_is_the_ieee_test_on_every_kind_of_value() {
    let (device, queue, desc) = native::headless_device().expect("a GPU adapter (Mesa lavapipe: apt-get install mesa-vulkan-drivers)");
    eprintln!("adapter: {desc}");
    let b3 = 3.0e38f32.to_bits();
    let mut bits: Vec<u32> = vec![
        0, 0x8000_0000, 1, 0x8000_0001, 0x007f_ffff, 0x0080_0000, 1.0f32.to_bits(), (-1.0f32).to_bits(),
        b3 - 1, b3, b3 + 1, f32::MAX.to_bits(), f32::INFINITY.to_bits(), f32::NEG_INFINITY.to_bits(),
        f32::NAN.to_bits(), 0x7f80_0001, 0x7fff_ffff, 0xffc0_0000, 0xffff_ffff, 1e-30f32.to_bits(),
    ];
    // every 65 537th bit pattern (all exponents, both signs)
    bits.extend((0..65_536u64).map(|k| (k * 65_537 % (1 << 32)) as u32));
    let src = format!(
        "{}\n@group(0) @binding(0) var<storage, read> xs: array<u32>;\n\
         @group(0) @binding(1) var<storage, read_write> out: array<u32>;\n\
         @compute @workgroup_size(64) fn main(@builtin(global_invocation_id) gid: vec3u) {{\n\
           let i = gid.x; if (i >= arrayLength(&out)) {{ return; }}\n\
           out[i] = select(0u, 1u, sane(bitcast<f32>(xs[i])));\n\
         }}",
        shaders::TYPES
    );
    let out = run_compute(&device, &queue, "sane test", &src, &[bytemuck::cast_slice(&bits)], (bits.len() * 4) as u64, bits.len() as u32);
    let out: &[u32] = bytemuck::cast_slice(&out);
    let mut kept = 0;
    for (b, o) in bits.iter().zip(out) {
        let want = ieee(f32::from_bits(*b));
        assert_eq!(*o == 1, want, "sane({:e} = {b:#010x}) is {}, IEEE says {want}", f32::from_bits(*b), *o == 1);
        kept += want as usize;
    }
    eprintln!("{} values, {kept} sane", bits.len());
    assert!(kept > 10_000 && kept < bits.len() - 10_000);
}
