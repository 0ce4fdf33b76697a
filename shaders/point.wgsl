// `point` (twin of src/shading/point.rs): the whole luminaire as a point light at its luminous
// centre, E = I(ω)·cos θ_in / d² (inverse-square and cosine law). It needs only the guarded point
// (no horizon-clipped polygon), so it makes no full query: the baseline costs one lookup.
fn method_illuminance(li: u32, p: vec3f, n: vec3f, rng: ptr<function, u32>) -> f32 {
    let nl = length(n);
    if (!(nl > 0.0)) {
        return 0.0;
    }
    let nu = n / nl;
    let g = guard_point(li, p, nu);
    return point_light_at(li, g.xyz, nu, lums[li].pos.xyz, 1.0);
}
