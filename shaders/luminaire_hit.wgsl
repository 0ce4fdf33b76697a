// Where the ray o + t·d meets luminaire li's luminous polygon (convex, planar; a point on an edge is
// inside): its t > 0, or −1 (parallel to the light plane, behind the origin, outside the polygon).
// The CPU twin is Luminaire::ray_hit (src/luminaire.rs). The composition declares `lums`.
fn luminaire_hit(li: u32, o: vec3f, d: vec3f) -> f32 {
    let nadir = lums[li].nadir.xyz;
    let den = dot(d, nadir);
    if (abs(den) < 1e-8) {
        return -1.0;
    }
    let t = dot(lums[li].pos.xyz - o, nadir) / den;
    if (!(t > 0.0)) {
        return -1.0;
    }
    let p = o + d * t;
    let m = lums[li].info.w;
    for (var i = 0u; i < m; i = i + 1u) {
        let a = lums[li].verts[i].xyz;
        let b = lums[li].verts[select(i + 1u, 0u, i + 1u == m)].xyz;
        if (dot(cross(b - a, p - a), nadir) < 0.0) {
            return -1.0;
        }
    }
    return t;
}

// How far along a primary ray a luminaire still counts as in front of the visible surface at distance
// t_surface: a polygon flush with the surface (a recessed luminaire in its ceiling) is seen. The
// page's hover (src/web.rs, App.pixelInfo) decides alike.
fn surface_reach(t_surface: f32) -> f32 {
    return t_surface * (1.0 + 1e-5) + 1e-5;
}
