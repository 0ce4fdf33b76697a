// G-buffer pass: a primary ray per pixel centre from the look-at pinhole (src/scene.rs, Camera::ray)
// against the scene's triangles (a box room is 12; furniture 12 per box), closest hit by the
// Möller–Trumbore test (Möller & Trumbore 1997, "Fast, minimum storage ray-triangle intersection").
// Writes the world point and the normal of the visible side of the surface (facing the camera).

struct Tri {
    v0: vec4f, // w = reflectance
    v1: vec4f,
    v2: vec4f,
    n: vec4f,
};

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var<storage, read> tris: array<Tri>;
@group(0) @binding(2) var<storage, read_write> gbuf_pos: array<vec4f>;
@group(0) @binding(3) var<storage, read_write> gbuf_nrm: array<vec4f>;

@compute @workgroup_size(8, 8)
fn gbuffer_main(@builtin(global_invocation_id) gid: vec3u) {
    let w = frame.size.x;
    let h = frame.size.y;
    if (gid.x >= w || gid.y >= h) {
        return;
    }
    let idx = gid.y * w + gid.x;
    let o = frame.cam_pos.xyz;
    let d = camera_ray(gid.x, gid.y);
    var best = 3.0e38;
    var hit = -1;
    // (bounded by the buffer, not frame.params.x alone: common.wgsl, lum_count)
    let ntri = min(frame.params.x, arrayLength(&tris));
    for (var i = 0u; i < ntri; i = i + 1u) {
        let t = tris[i];
        let e1 = t.v1.xyz - t.v0.xyz;
        let e2 = t.v2.xyz - t.v0.xyz;
        let pv = cross(d, e2);
        let det = dot(e1, pv);
        if (abs(det) < 1e-12) {
            continue;
        }
        let inv = 1.0 / det;
        let tv = o - t.v0.xyz;
        let u = dot(tv, pv) * inv;
        // a small tolerance closes the cracks along shared edges
        if (u < -1e-5 || u > 1.0 + 1e-5) {
            continue;
        }
        let q = cross(tv, e1);
        let v = dot(d, q) * inv;
        if (v < -1e-5 || u + v > 1.0 + 1e-5) {
            continue;
        }
        let tt = dot(e2, q) * inv;
        if (tt > 1e-6 && tt < best) {
            best = tt;
            hit = i32(i);
        }
    }
    if (hit < 0) {
        gbuf_pos[idx] = vec4f(0.0, 0.0, 0.0, -1.0);
        gbuf_nrm[idx] = vec4f(0.0, 0.0, 1.0, 0.0);
        return;
    }
    let t = tris[u32(hit)];
    var n = t.n.xyz;
    if (dot(n, d) > 0.0) {
        n = -n;
    }
    gbuf_pos[idx] = vec4f(o + d * best, t.v0.w);
    gbuf_nrm[idx] = vec4f(n, f32(u32(hit))); // w: the triangle's index (materials, cubature_ltc.wgsl)
}
