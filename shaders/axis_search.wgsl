// The bracket (lo, hi), hi = lo + 1, of xc on axis row `row` of n nodes (axis_bracket in common.wgsl):
// binary search. Composed after common.wgsl into every illuminance pipeline except `reference`'s
// (src/gpu/shaders.rs), which takes axis_search_unrolled.wgsl.
fn axis_search(row: i32, n: u32, xc: f32) -> vec2u {
    var lo = 0u;
    var hi = n - 1u;
    while (hi - lo > 1u) {
        let mid = (lo + hi) / 2u;
        if (textureLoad(profile_axes, vec2i(i32(mid), row), 0).x <= xc) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return vec2u(lo, hi);
}
