// The luminance view's luminaires (src/gpu/mod.rs composes types.wgsl, common.wgsl and this file;
// the CPU twin is Luminaire::ray_hit and Luminaire::luminance_towards in src/luminaire.rs): per pixel,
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
    // the primary ray through the pixel's centre (gbuffer.wgsl, Camera::ray)
    let sx = (2.0 * (f32(gid.x) + 0.5) / f32(w) - 1.0) * frame.cam_pos.w;
    let sy = (1.0 - 2.0 * (f32(gid.y) + 0.5) / f32(h)) * frame.cam_right.w;
    let o = frame.cam_pos.xyz;
    let d = normalize(frame.cam_fwd.xyz + frame.cam_right.xyz * sx + frame.cam_up.xyz * sy);
    // the visible surface's distance (a polygon flush with it counts, as display.wgsl draws it)
    let gp = gbuf_pos[idx];
    var t_best = 3.0e38;
    if (gp.w >= 0.0) {
        t_best = length(gp.xyz - o) * (1.0 + 1e-5) + 1e-5;
    }
    var l = -1.0;
    let n = lum_count();
    for (var li = 0u; li < n; li = li + 1u) {
        let nadir = lums[li].nadir.xyz;
        let den = dot(d, nadir);
        if (abs(den) < 1e-8) {
            continue;
        }
        let t = dot(lums[li].pos.xyz - o, nadir) / den;
        if (!(t > 0.0) || t > t_best) {
            continue;
        }
        let p = o + d * t;
        let m = lums[li].info.w;
        var inside = true;
        for (var i = 0u; i < m; i = i + 1u) {
            let a = lums[li].verts[i].xyz;
            let b = lums[li].verts[select(i + 1u, 0u, i + 1u == m)].xyz;
            if (dot(cross(b - a, p - a), nadir) < 0.0) {
                inside = false;
                break;
            }
        }
        if (!inside) {
            continue;
        }
        t_best = t;
        // towards the eye: ω = −d; |cos θ_out| = |ω·nadir|, floored as Luminaire::luminance_towards
        let area = lums[li].nadir.w;
        let v = lums[li].pos.w * intensity_towards(li, -d) / (max(area, 1e-30) * max(abs(den), 1e-6));
        l = select(0.0, v, sane(v) && area > 0.0);
    }
    lum_seen[idx] = l;
}
