//! Shared geometry of the shading methods: polygon area/normal, Sutherland–Hodgman horizon clip,
//! closest point of a convex polygon, fan triangulation, Van Oosterom–Strackee solid angle, and the
//! solid-angle samplers (Arvo 1995 spherical triangles, Ureña et al. 2013 spherical rectangles).
//! All in f64; the WGSL twins port these line by line.

use glam::DVec3;
use std::f64::consts::PI;

/// Newell's normal Σ vᵢ × vᵢ₊₁ of a planar polygon: its direction is the polygon's normal by the
/// right-hand rule and its length twice the area (Newell's method; e.g. Sutherland, Sproull, Schumacker
/// 1974). Exact for planar polygons of any winding.
pub fn newell_normal(poly: &[DVec3]) -> DVec3 {
    let n = poly.len();
    let mut s = DVec3::ZERO;
    if n < 3 {
        return s;
    }
    // Relative to the first vertex: the same sum, better conditioned far from the origin.
    let o = poly[0];
    for i in 1..n - 1 {
        s += (poly[i] - o).cross(poly[i + 1] - o);
    }
    s
}

/// Area-weighted centroid of a planar polygon (fan from vertex 0; mean of the vertices if degenerate).
pub fn polygon_centroid(poly: &[DVec3]) -> DVec3 {
    let n = poly.len();
    if n == 0 {
        return DVec3::ZERO;
    }
    let mean = poly.iter().copied().sum::<DVec3>() / n as f64;
    if n < 3 {
        return mean;
    }
    let nn = newell_normal(poly);
    let len = nn.length();
    if !(len > 0.0) {
        return mean;
    }
    let axis = nn / len;
    let o = poly[0];
    let (mut c, mut w) = (DVec3::ZERO, 0.0);
    for i in 1..n - 1 {
        let a = 0.5 * (poly[i] - o).cross(poly[i + 1] - o).dot(axis);
        c += (o + poly[i] + poly[i + 1]) / 3.0 * a;
        w += a;
    }
    if w > 0.0 { c / w } else { mean }
}

/// Sutherland–Hodgman clip (Sutherland & Hodgman 1974) of a convex polygon against the half-space
/// n·(x − p) ≥ 0 (the part of the luminaire above the shading point's tangent plane: cos θ_in ≥ 0).
/// The winding is kept. Returns an empty list when fewer than 3 distinct vertices remain.
pub fn clip_halfspace(poly: &[DVec3], p: DVec3, n: DVec3) -> Vec<DVec3> {
    let m = poly.len();
    let mut out: Vec<DVec3> = Vec::with_capacity(m + 2);
    if m < 3 {
        return out;
    }
    let d: Vec<f64> = poly.iter().map(|v| n.dot(*v - p)).collect();
    for i in 0..m {
        let j = (i + 1) % m;
        let (a, b) = (poly[i], poly[j]);
        let (da, db) = (d[i], d[j]);
        if da >= 0.0 {
            out.push(a);
        }
        if (da > 0.0 && db < 0.0) || (da < 0.0 && db > 0.0) {
            let t = da / (da - db);
            out.push(a + (b - a) * t);
        }
    }
    dedup_ring(out, poly)
}

/// Removes consecutive (and wrap-around) near-duplicate vertices; empty if fewer than 3 remain.
fn dedup_ring(v: Vec<DVec3>, reference: &[DVec3]) -> Vec<DVec3> {
    let scale = reference.iter().map(|p| (*p - reference[0]).length()).fold(0.0, f64::max);
    let tol = 1e-12 * scale;
    let mut out: Vec<DVec3> = Vec::with_capacity(v.len());
    for p in v {
        if out.last().is_none_or(|l: &DVec3| (*l - p).length() > tol) {
            out.push(p);
        }
    }
    while out.len() > 1 && (out[0] - *out.last().unwrap()).length() <= tol {
        out.pop();
    }
    if out.len() < 3 {
        out.clear();
    }
    out
}

/// Where the clamped point lies: inside the polygon, on an edge, or at a vertex (the paper's three
/// cases of the fan: n, n − 1 or n − 2 triangles).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Contact {
    Inside,
    Edge(usize),
    Vertex(usize),
}

/// Closest point of a convex planar polygon (winding counter-clockwise around `axis`) to a point `x`
/// of its plane: `x` itself when inside, else the closest point of the nearest edge.
pub fn closest_point_convex(poly: &[DVec3], axis: DVec3, x: DVec3) -> (DVec3, Contact) {
    let m = poly.len();
    let mut inside = true;
    for i in 0..m {
        let a = poly[i];
        let b = poly[(i + 1) % m];
        if (b - a).cross(x - a).dot(axis) < 0.0 {
            inside = false;
            break;
        }
    }
    if inside {
        return (x, Contact::Inside);
    }
    let mut best = (f64::INFINITY, poly[0], Contact::Vertex(0));
    for i in 0..m {
        let a = poly[i];
        let b = poly[(i + 1) % m];
        let e = b - a;
        let ee = e.length_squared();
        let t = if ee > 0.0 { ((x - a).dot(e) / ee).clamp(0.0, 1.0) } else { 0.0 };
        let c = a + e * t;
        let d = (x - c).length_squared();
        if d < best.0 {
            let contact = if t <= 0.0 {
                Contact::Vertex(i)
            } else if t >= 1.0 {
                Contact::Vertex((i + 1) % m)
            } else {
                Contact::Edge(i)
            };
            best = (d, c, contact);
        }
    }
    (best.1, best.2)
}

/// Fan triangulation of a convex polygon around a point `q` of it (inside, on an edge or at a vertex):
/// triangles (q, vᵢ, vᵢ₊₁), leaving out the degenerate ones that contain q on their edge (so n, n − 1 or
/// n − 2 triangles; Luksch et al. 2020).
pub fn fan(q: DVec3, poly: &[DVec3], axis: DVec3) -> Vec<[DVec3; 3]> {
    let m = poly.len();
    let scale = poly.iter().map(|p| (*p - poly[0]).length()).fold(0.0, f64::max);
    let tol = 1e-12 * scale * scale;
    let mut out = Vec::with_capacity(m);
    for i in 0..m {
        let a = poly[i];
        let b = poly[(i + 1) % m];
        let area2 = (a - q).cross(b - q).dot(axis);
        if area2 > tol {
            out.push([q, a, b]);
        }
    }
    out
}

/// Solid angle of the planar triangle (a, b, c) seen from the origin (vectors from the shading point,
/// any length), Van Oosterom & Strackee 1983:
/// tan(Ω/2) = |â·(b̂ × ĉ)| / (1 + â·b̂ + b̂·ĉ + ĉ·â) with unit vectors; atan2 keeps Ω > π right.
pub fn solid_angle(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let (la, lb, lc) = (a.length(), b.length(), c.length());
    if !(la > 0.0 && lb > 0.0 && lc > 0.0) {
        return 0.0;
    }
    let (a, b, c) = (a / la, b / lb, c / lc);
    let num = a.dot(b.cross(c)).abs();
    let den = 1.0 + a.dot(b) + b.dot(c) + c.dot(a);
    let o = 2.0 * num.atan2(den);
    if o.is_finite() { o.max(0.0) } else { 0.0 }
}

/// Projected solid angle ∫ max(0, n·ω) dω of a planar polygon (vectors `v` from the shading point to
/// its vertices, in order) that lies wholly above the tangent plane n·ω ≥ 0 — clip it first with
/// [`clip_halfspace`]. Lambert's edge sum (Lambert 1760; e.g. Arvo 1995 "Applications of irradiance
/// tensors", Baum et al. 1989): P = ½ |Σᵢ Θᵢ · n·Γᵢ|, Θᵢ = ∠(vᵢ, vᵢ₊₁), Γᵢ = vᵢ × vᵢ₊₁ / |vᵢ × vᵢ₊₁|.
/// With cos θ_in ≥ 0 over the whole polygon the sum has one sign, whatever the winding.
pub fn projected_solid_angle(v: &[DVec3], n: DVec3) -> f64 {
    let m = v.len();
    if m < 3 {
        return 0.0;
    }
    let mut s = 0.0;
    for i in 0..m {
        let a = v[i];
        let b = v[(i + 1) % m];
        let c = a.cross(b);
        let cl = c.length();
        let (la, lb) = (a.length(), b.length());
        if !(cl > 0.0 && la > 0.0 && lb > 0.0) {
            continue;
        }
        s += angle_between(a / la, b / lb) * n.dot(c / cl);
    }
    let p = 0.5 * s.abs();
    if p.is_finite() { p } else { 0.0 }
}

/// Angle between two unit vectors, accurate also for small and near-π angles (the half-chord form).
pub fn angle_between(a: DVec3, b: DVec3) -> f64 {
    if a.dot(b) < 0.0 {
        PI - 2.0 * ((a + b).length() / 2.0).clamp(-1.0, 1.0).asin()
    } else {
        2.0 * ((b - a).length() / 2.0).clamp(-1.0, 1.0).asin()
    }
}

/// A direction scaled so that its largest component is ±1 (its length then neither under- nor
/// overflows); `None` for the zero (or a non-finite) vector. Nadirs, C0 directions and normals of any
/// length are read through it.
pub fn unit_direction(v: DVec3) -> Option<DVec3> {
    let m = v.abs().max_element();
    if !(m > 0.0) || !m.is_finite() {
        return None;
    }
    Some((v / m).normalize())
}

/// Whether the polygon is a rectangle (four vertices, v1 − v0 ⟂ v3 − v0 and v2 − v1 = v3 − v0, to 1e-9
/// relative).
pub fn is_rectangle(v: &[DVec3]) -> bool {
    if v.len() != 4 {
        return false;
    }
    let (ex, ey) = (v[1] - v[0], v[3] - v[0]);
    ex.dot(ey).abs() <= 1e-9 * ex.length() * ey.length() && ((v[2] - v[1]) - ey).length() <= 1e-9 * ey.length()
}

fn normalize_or(v: DVec3, fallback: DVec3) -> DVec3 {
    let l = v.length();
    if l > 0.0 && l.is_finite() { v / l } else { fallback }
}

/// Uniform sample of the spherical triangle with unit vertices (a, b, c) for u ∈ [0,1)², Arvo 1995
/// ("Stratified sampling of spherical triangles", SIGGRAPH 95, Fig. 2): choose the sub-triangle area
/// Â = u₀·Ω, find the vertex Ĉ on arc AC that cuts it off, then a point on arc BĈ by u₁ in cos.
/// Returns the unit direction and the triangle's solid angle Ω (pdf 1/Ω); None when Ω is not positive.
pub fn sample_spherical_triangle(a: DVec3, b: DVec3, c: DVec3, u: [f64; 2]) -> Option<(DVec3, f64)> {
    // Interior angles from the normals of the great circles through the edges.
    let n_ab = a.cross(b);
    let n_bc = b.cross(c);
    let n_ca = c.cross(a);
    if n_ab.length_squared() == 0.0 || n_bc.length_squared() == 0.0 || n_ca.length_squared() == 0.0 {
        return None;
    }
    let (n_ab, n_bc, n_ca) = (n_ab.normalize(), n_bc.normalize(), n_ca.normalize());
    let alpha = angle_between(n_ab, -n_ca);
    let beta = angle_between(n_bc, -n_ab);
    let gamma = angle_between(n_ca, -n_bc);
    let area = alpha + beta + gamma - PI;
    if !(area > 0.0) || !area.is_finite() {
        return None;
    }
    // Â and the point Ĉ on arc AC (Arvo's closed form).
    let a_hat = u[0] * area;
    let (s, t) = (a_hat - alpha).sin_cos();
    let cos_alpha = alpha.cos();
    let sin_alpha = alpha.sin();
    let cos_c = a.dot(b);
    let uu = t - cos_alpha;
    let vv = s + sin_alpha * cos_c;
    let den = (vv * s + uu * t) * sin_alpha;
    let q = if den != 0.0 { (((vv * t - uu * s) * cos_alpha - vv) / den).clamp(-1.0, 1.0) } else { 1.0 };
    let c_perp = normalize_or(c - a * c.dot(a), c);
    let c_hat = a * q + c_perp * (1.0 - q * q).max(0.0).sqrt();
    // Point on arc B–Ĉ, uniform in the sub-triangle's area: z = 1 − u₁(1 − Ĉ·B).
    let z = 1.0 - u[1] * (1.0 - c_hat.dot(b));
    let z = z.clamp(-1.0, 1.0);
    let ch_perp = normalize_or(c_hat - b * c_hat.dot(b), c_hat);
    let dir = b * z + ch_perp * (1.0 - z * z).max(0.0).sqrt();
    let dir = normalize_or(dir, (a + b + c).normalize_or_zero());
    if !dir.is_finite() {
        return None;
    }
    Some((dir, area))
}

/// A spherical rectangle for Ureña, Fajardo, King 2013 ("An area-preserving parametrization for
/// spherical rectangles", EGSR 2013): the rectangle s0 + [0,1]·ex + [0,1]·ey (ex ⟂ ey) seen from o.
pub struct SphericalRect {
    o: DVec3,
    x: DVec3,
    y: DVec3,
    z: DVec3,
    z0: f64,
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    b0: f64,
    b1: f64,
    k: f64,
    /// Solid angle of the rectangle seen from o, sr.
    pub solid_angle: f64,
}

impl SphericalRect {
    /// Set-up of Ureña et al. 2013: the local frame at the rectangle, the four edge-plane
    /// normals nᵢ, interior angles gᵢ = acos(−nᵢ·nᵢ₊₁), and S = Σ gᵢ − 2π. None when degenerate.
    pub fn new(o: DVec3, s0: DVec3, ex: DVec3, ey: DVec3) -> Option<SphericalRect> {
        let (exl, eyl) = (ex.length(), ey.length());
        if !(exl > 0.0 && eyl > 0.0) {
            return None;
        }
        let x = ex / exl;
        let y = ey / eyl;
        let mut z = x.cross(y);
        let d = s0 - o;
        let mut z0 = d.dot(z);
        if z0 > 0.0 {
            z = -z;
            z0 = -z0;
        }
        if !(z0 < 0.0) {
            return None;
        }
        let x0 = d.dot(x);
        let y0 = d.dot(y);
        let x1 = x0 + exl;
        let y1 = y0 + eyl;
        let n0 = DVec3::new(0.0, z0, -y0).normalize();
        let n1 = DVec3::new(-z0, 0.0, x1).normalize();
        let n2 = DVec3::new(0.0, -z0, y1).normalize();
        let n3 = DVec3::new(z0, 0.0, -x0).normalize();
        let g0 = (-n0.dot(n1)).clamp(-1.0, 1.0).acos();
        let g1 = (-n1.dot(n2)).clamp(-1.0, 1.0).acos();
        let g2 = (-n2.dot(n3)).clamp(-1.0, 1.0).acos();
        let g3 = (-n3.dot(n0)).clamp(-1.0, 1.0).acos();
        let k = 2.0 * PI - g2 - g3;
        let s = g0 + g1 - k;
        if !(s > 0.0) || !s.is_finite() {
            return None;
        }
        Some(SphericalRect { o, x, y, z, z0, x0, x1, y0, y1, b0: n0.z, b1: n2.z, k, solid_angle: s })
    }

    /// The direction (unit, from o) of the uniform sample for u ∈ [0,1)² (Ureña et al. 2013, the sampling algorithm).
    pub fn sample(&self, u: [f64; 2]) -> DVec3 {
        let au = u[0] * self.solid_angle + self.k;
        let (sau, cau) = au.sin_cos();
        let fu = (cau * self.b0 - self.b1) / sau;
        let mut cu = (1.0 / (fu * fu + self.b0 * self.b0).sqrt()).copysign(fu);
        cu = cu.clamp(-1.0, 1.0);
        let mut xu = -(cu * self.z0) / (1.0 - cu * cu).max(1e-300).sqrt();
        if !xu.is_finite() {
            xu = if cu > 0.0 { self.x1 } else { self.x0 };
        }
        xu = xu.clamp(self.x0, self.x1);
        let d = (xu * xu + self.z0 * self.z0).sqrt();
        let h0 = self.y0 / (d * d + self.y0 * self.y0).sqrt();
        let h1 = self.y1 / (d * d + self.y1 * self.y1).sqrt();
        let hv = h0 + u[1] * (h1 - h0);
        let hv2 = hv * hv;
        let yv = if hv2 < 1.0 - 1e-12 { (hv * d) / (1.0 - hv2).sqrt() } else { self.y1 };
        let yv = yv.clamp(self.y0, self.y1);
        let pt = self.o + self.x * xu + self.y * yv + self.z * self.z0;
        (pt - self.o).normalize()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solid_angle_of_octant() {
        let o = solid_angle(DVec3::X, DVec3::Y, DVec3::Z);
        assert!((o - PI / 2.0).abs() < 1e-14);
    }

    #[test]
    fn clip_keeps_front_part() {
        let sq = vec![
            DVec3::new(-1.0, -1.0, 0.0),
            DVec3::new(1.0, -1.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(-1.0, 1.0, 0.0),
        ];
        let c = clip_halfspace(&sq, DVec3::ZERO, DVec3::X);
        let a = newell_normal(&c).z * 0.5;
        assert!((a - 2.0).abs() < 1e-12, "{a}");
        assert!(clip_halfspace(&sq, DVec3::new(2.0, 0.0, 0.0), DVec3::X).is_empty());
        let (q, k) = closest_point_convex(&sq, DVec3::Z, DVec3::new(3.0, 0.5, 0.0));
        assert_eq!(k, Contact::Edge(1));
        assert!((q - DVec3::new(1.0, 0.5, 0.0)).length() < 1e-15);
        let (_, k) = closest_point_convex(&sq, DVec3::Z, DVec3::new(3.0, 3.0, 0.0));
        assert_eq!(k, Contact::Vertex(2));
        assert_eq!(fan(DVec3::new(1.0, 1.0, 0.0), &sq, DVec3::Z).len(), 2);
        assert_eq!(fan(DVec3::new(1.0, 0.0, 0.0), &sq, DVec3::Z).len(), 3);
        assert_eq!(fan(DVec3::ZERO, &sq, DVec3::Z).len(), 4);
    }

    #[test]
    fn samplers_stay_inside_and_match_solid_angle() {
        let o = DVec3::new(0.3, -0.2, -1.0);
        let (a, b, c) = (DVec3::new(-1.0, -1.0, 0.0), DVec3::new(1.0, -1.0, 0.0), DVec3::new(1.0, 1.0, 0.0));
        let om = solid_angle(a - o, b - o, c - o);
        let mut n = 0;
        for i in 0..50 {
            for j in 0..50 {
                let u = [(i as f64 + 0.5) / 50.0, (j as f64 + 0.5) / 50.0];
                let (d, area) =
                    sample_spherical_triangle((a - o).normalize(), (b - o).normalize(), (c - o).normalize(), u).unwrap();
                assert!((area - om).abs() < 1e-12);
                // ray hits z = 0 inside the triangle (x ≥ y, x ≤ 1, y ≥ −1)
                let t = -o.z / d.z;
                let h = o + d * t;
                assert!(h.x <= 1.0 + 1e-9 && h.y >= -1.0 - 1e-9 && h.x >= h.y - 1e-9, "{h}");
                n += 1;
            }
        }
        assert_eq!(n, 2500);
        let r = SphericalRect::new(o, a, b - a, DVec3::new(0.0, 2.0, 0.0)).unwrap();
        let om4 = om + solid_angle(a - o, c - o, DVec3::new(-1.0, 1.0, 0.0) - o);
        assert!((r.solid_angle - om4).abs() < 1e-12, "{} {}", r.solid_angle, om4);
        for i in 0..20 {
            for j in 0..20 {
                let d = r.sample([(i as f64 + 0.5) / 20.0, (j as f64 + 0.5) / 20.0]);
                let h = o + d * (-o.z / d.z);
                assert!(h.x.abs() <= 1.0 + 1e-9 && h.y.abs() <= 1.0 + 1e-9, "{h}");
            }
        }
    }
}
