// axis_search (axis_search.wgsl) for `reference` and `specular-reference`: 13 halvings (⌈log₂ 8192⌉,
// every axis the renderer accepts), unrolled. lavapipe (gallivm) caps loops at 65535 iterations per
// shader invocation; the search loop, run ~10⁵ times per pixel by the reference's quadrature, passed
// it in a 24-luminaire room and later luminaires read 0 (examples/gpu_reference_order.rs). Unrolled
// only here: the straight-line search costs the other pipelines compile time (SwiftShader in the
// browser) for nothing.
fn axis_step(b: vec2u, row: i32, xc: f32) -> vec2u {
    let mid = (b.x + b.y) / 2u;
    let go = b.y - b.x > 1u;
    let up = textureLoad(profile_axes, vec2i(i32(mid), row), 0).x <= xc;
    return vec2u(select(b.x, mid, go && up), select(b.y, mid, go && !up));
}

fn axis_search(row: i32, n: u32, xc: f32) -> vec2u {
    var b = vec2u(0u, n - 1u);
    b = axis_step(b, row, xc);
    b = axis_step(b, row, xc);
    b = axis_step(b, row, xc);
    b = axis_step(b, row, xc);
    b = axis_step(b, row, xc);
    b = axis_step(b, row, xc);
    b = axis_step(b, row, xc);
    b = axis_step(b, row, xc);
    b = axis_step(b, row, xc);
    b = axis_step(b, row, xc);
    b = axis_step(b, row, xc);
    b = axis_step(b, row, xc);
    b = axis_step(b, row, xc);
    return b;
}
