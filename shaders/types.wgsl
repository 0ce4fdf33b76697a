// Types shared by every pipeline (prepended to each composed module, src/gpu/shaders.rs): the
// per-frame uniform and the luminaire record, laid out as FrameU and LumU in src/gpu/mod.rs.

const PI: f32 = 3.14159265358979;
const MAX_VERTS: u32 = 32u;
const MAX_CLIP: u32 = 33u;

// shading::sanitize's test, which every method's value passes before it is summed: x is a number in
// (0, 3e38), neither NaN, nor ±Inf, nor ≤ 0. Tested on the bits (positive floats order as their bit
// patterns; 0x7f61b1e6 is 3e38), because WGSL lets an implementation assume that no NaN or Inf is
// present (https://www.w3.org/TR/WGSL/#floating-point-evaluation): a compiler that does may fold or
// invert a float comparison with a NaN (`!(x > 0)` into `x <= 0`), never an integer one. The same
// answer as `x > 0.0 && x < 3.0e38` for every x under IEEE rules.
fn sane(x: f32) -> bool {
    return bitcast<u32>(x) - 1u < 0x7f61b1e5u;
}

struct Frame {
    cam_pos: vec4f,   // xyz; w = tan(fov_y/2)·aspect
    cam_right: vec4f, // w = tan(fov_y/2)
    cam_up: vec4f,
    cam_fwd: vec4f,
    size: vec4u,      // width, height, luminaire count, frame index (accumulated frames before this one)
    params: vec4u,    // triangle count, MC samples per pixel per frame, seed, first row of this dispatch
    lrange: vec4u,    // the luminaires [x, y) this dispatch sums (the reference pipelines go one at a time)
    method: vec4u,    // the method's parameters that one pipeline serves for all values of: x = cubature-adaptive's
                      // levels (`cubature-adaptive:N`), y = the bits of auto's tolerance (f32; `auto:T`, `auto+ltc:T`)
};

struct Lum {
    pos: vec4f,    // photometric centre; w = dimming
    nadir: vec4f,  // unit nadir; w = area of the polygon, m²
    c0: vec4f,     // unit C0 (orthogonal to nadir); w = largest intensity towards γ ≤ 90° (cd)
    c90: vec4f,    // unit C90 = c0 × nadir; w = largest intensity towards γ ≥ 90° (cd)
    grid: vec4f,   // profile layer: c_start, c_step, g_start, g_step (degrees; step 0: not equidistant)
    info: vec4u,   // layer, nc (C planes), ng (γ samples), polygon vertex count
    extra: vec4f,  // x: last γ (degrees), y: max intensity (cd), z: polygon diameter (m), w: 1 if a rectangle
    centroid: vec4f, // area centroid of the polygon; w = light-plane guard ε (shading::plane_eps)
    gauss_u: vec4f,  // auto's gauss4 node offsets α e₁, β e₂ (shading::auto::gauss_axes); gauss_u.w = circumradius (auto_bound)
    gauss_v: vec4f,
    g5_u: vec4f,     // auto's gauss5 axes (shading::auto::gauss5_rule); g5_u.w = its code
    g5_v: vec4f,
    auto_t: array<vec4u, 12>, // auto's model (shading::auto::Model): word ((side·3 + bin)·4 + τ)·2 + h, τ = 1, 3, 10, 30 %, holds 3-bit tier codes of distance cells 10h … 10h + 9
    verts: array<vec4f, 32>, // world polygon, convex, planar
};

