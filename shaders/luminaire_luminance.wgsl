// The luminance view's luminaires (src/gpu/shaders.rs composes types.wgsl, common.wgsl,
// camera_ray.wgsl, luminaire_hit.wgsl and this file; the CPU twin is Luminaire::ray_hit and
// Luminaire::luminance_towards in src/luminaire.rs): per pixel,
// the luminance (cd/m²) that the luminous polygon seen first along the primary ray, in front of the
// visible surface, sends towards the camera — the model's radiance L(ω) = I(ω)/(A·|cos θ_out|)
// (docs/conventions.md, "The luminous polygon's luminance"), × the dimming and the lamp-tilt factor
// (pos.w) — or −1 where no luminaire is seen. A downlight seen beyond its cut-off is dark (L = 0),
// which is what a glare check looks for.

@group(0) @binding(9) var<storage, read_write> lum_seen: array<f32>;

@compute @workgroup_size(8, 8)
fn lum_seen_main(@builtin(global_invocation_id) gid: vec3u) {
    let w = frame.size.x;
    let h = frame.size.y;
    if (gid.x >= w || gid.y >= h) {
        return;
    }
    let idx = gid.y * w + gid.x;
    let o = frame.cam_pos.xyz;
    let d = camera_ray(gid.x, gid.y);
    // the visible surface's distance (a polygon flush with it counts, as display.wgsl draws it)
    let gp = gbuf_pos[idx];
    var t_best = 3.0e38;
    if (gp.w >= 0.0) {
        t_best = surface_reach(length(gp.xyz - o));
    }
    var l = -1.0;
    let n = lum_count();
    for (var li = 0u; li < n; li = li + 1u) {
        let t = luminaire_hit(li, o, d);
        if (!(t > 0.0) || t > t_best) {
            continue;
        }
        t_best = t;
        // towards the eye: ω = −d; |cos θ_out| = |ω·nadir|, floored as Luminaire::luminance_towards
        let area = lums[li].nadir.w;
        let v = lums[li].pos.w * intensity_towards(li, -d) / (max(area, 1e-30) * max(abs(dot(d, lums[li].nadir.xyz)), 1e-6));
        l = select(0.0, v, sane(v) && area > 0.0);
    }
    lum_seen[idx] = l;
}
