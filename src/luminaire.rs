//! Luminaire: photometry + pose + the emitting polygon in world space (issue 3).
//!
//! The frame is fixed in docs/conventions.md ("The luminaire frame"): local x = C0 (`c0`, orthogonalised
//! against the nadir), local y = C90 = `c0 × nadir`, local z = −nadir. The luminous polygon lies in the plane
//! through `position` perpendicular to `nadir` and emits into both half-spaces with the file's I(ω).
//!
//! Radiance model (Luksch, Prost, Wimmer 2020): every point of the polygon sends the file's far-field
//! intensity alike, so the radiance leaving the polygon towards direction ω is
//! L(ω) = I(ω) / (A·|cos θ_out|), θ_out the angle between ω and the polygon normal (the nadir axis).

use crate::photometry::{OpeningShape, Photometry};
use glam::DVec3;
use std::sync::Arc;

/// Side of the stand-in square for a luminaire whose file gives a point (zero-size) luminous area, metres.
pub const POINT_SQUARE_M: f64 = 0.01;

/// A posed luminaire with its luminous polygon.
#[derive(Debug, Clone)]
pub struct Luminaire {
    pub photometry: Arc<Photometry>,
    /// Luminous (photometric) centre, world, metres.
    pub position: DVec3,
    /// Unit vector, the direction γ = 0.
    pub nadir: DVec3,
    /// Unit vector, the C0 direction, orthogonalised against the nadir.
    pub c0: DVec3,
    /// Unit vector `c0 × nadir` (C90; docs/conventions.md).
    pub c90: DVec3,
    /// World-space convex planar polygon in the plane through `position` ⟂ `nadir`.
    ///
    /// Winding: counter-clockwise seen from the nadir side (looking from `position + t·nadir`, t > 0,
    /// back at the luminaire), i.e. the Newell normal Σ vᵢ × vᵢ₊₁ points along `+nadir`. For a downward
    /// luminaire (nadir −Z) that is clockwise seen from above. Explicit polygons given in the other
    /// winding are reversed to this one.
    pub polygon: Vec<DVec3>,
    /// Area of `polygon`, m² (> 0).
    pub area_m2: f64,
    /// Odd but usable things found while building (e.g. a point luminous area replaced by a square).
    pub warnings: Vec<String>,
    /// The photometry's largest intensity towards the lower / upper hemisphere
    /// ([`Photometry::max_cd_down_up`], taken once here: `auto`'s bound reads it per pixel), as the
    /// file gives it (without `tilt_factor`).
    pub max_cd_down_up: (f64, f64),
    /// Largest distance between two vertices of `polygon`, metres ([`Luminaire::diameter`], taken once
    /// here: every shading query's light-plane guard reads it).
    pub diameter_m: f64,
    /// The factor on every intensity of the file for this pose: an IES `TILT=INCLUDE` file's lamp-tilt
    /// factor at the angle between `nadir` and straight down ([`crate::photometry::TiltTable::factor`];
    /// docs/conventions.md "Lamp tilt"), 1 for every other file. [`Luminaire::intensity_towards`] applies it,
    /// so every CPU method sees it; the GPU applies it with the dimming (src/gpu/mod.rs).
    pub tilt_factor: f64,
    /// `auto`'s error model, kept after first use ([`crate::shading::auto::model`]).
    pub auto_model: std::sync::OnceLock<crate::shading::auto::Model>,
    /// `auto`'s Gauss-rule nodes in this pose, kept after first use ([`crate::shading::auto::rules`]).
    pub auto_rules: std::sync::OnceLock<crate::shading::auto::Rules>,
}

/// Largest world coordinate (m) of a luminaire's position and polygon: a pose farther from the origin
/// keeps too few digits for its polygon (f64 here, f32 on the GPU) — 1000 km is any room's site.
pub const MAX_COORD_M: f64 = 1e6;
/// Smallest extent (m) of an explicit polygon: below it the polygon is a point to every method
/// (use the file's point opening, a [`POINT_SQUARE_M`] square, instead).
pub const MIN_POLYGON_M: f64 = 1e-6;

/// Whether an extent of the luminous area (metres) is one a polygon can have: finite, ≥ [`MIN_POLYGON_M`].
fn usable_extent(e: f64) -> bool {
    e >= MIN_POLYGON_M && e.is_finite()
}

/// Whether the file's luminous area is an area: not a point, both extents usable. Otherwise
/// [`Luminaire::new`] gives the luminaire a stand-in polygon (a square for a point, a strip for a line).
pub fn opening_has_area(o: &crate::photometry::LuminousOpening) -> bool {
    o.shape != OpeningShape::Point && usable_extent(o.extent_c0_m()) && usable_extent(o.extent_c90_m())
}

fn fmt_v(v: DVec3) -> String {
    format!("[{},{},{}]", fmt_num(v.x), fmt_num(v.y), fmt_num(v.z))
}

/// A number as an error message shows it: plain, or in e-notation when very large or small (1e308
/// rather than its 309 digits).
pub fn fmt_num(x: f64) -> String {
    if x != 0.0 && (x.abs() >= 1e7 || x.abs() < 1e-4) { format!("{x:e}") } else { format!("{x}") }
}

fn check_vec(name: &str, v: DVec3) -> Result<(), String> {
    if !v.is_finite() {
        return Err(format!("{name} is {} (not finite)", fmt_v(v)));
    }
    Ok(())
}

/// A finite point within [`MAX_COORD_M`] of the origin.
fn check_point(name: &str, v: DVec3) -> Result<(), String> {
    check_vec(name, v)?;
    if v.abs().max_element() > MAX_COORD_M {
        return Err(format!("{name} is {} (farther than {MAX_COORD_M:e} m from the origin)", fmt_v(v)));
    }
    Ok(())
}

impl Luminaire {
    /// Builds a luminaire.
    ///
    /// `polygon`: `None` = from the file's luminous area: a rectangle (also a box or a horizontal
    /// cylinder, whose horizontal face is a rectangle) becomes a quad with extents
    /// `opening.extent_c0_m()` along c0 and `extent_c90_m()` along c90; a circle, ellipse, vertical
    /// cylinder, sphere or ellipsoid becomes a regular `ngon`-gon (0 = the default 16) inscribed in the
    /// scaled ellipse so that its area equals the ellipse's π/4·l·w; a point (both extents below
    /// [`MIN_POLYGON_M`]) becomes a square of side [`POINT_SQUARE_M`], a line (one extent below it) a
    /// strip of its length and that width, each with a warning. A luminous height (box, cylinder, sphere) is not
    /// modelled — the luminaire is its horizontal face — and says so in a warning.
    /// `Some(vertices)` = an explicit convex planar polygon in world space; every vertex must lie in the
    /// plane through `position` perpendicular to `nadir` within 1e-6 m + 1e-6 × the polygon's size
    /// (vertices within it are projected onto the plane exactly); either winding is accepted.
    ///
    /// Errors name the field: non-finite numbers, zero vectors, nadir ∥ c0, fewer than 3 vertices,
    /// zero area, non-planar, non-convex or self-intersecting polygons, `ngon` of 1 or 2.
    pub fn new(
        photometry: Arc<Photometry>,
        position: DVec3,
        nadir: DVec3,
        c0: DVec3,
        polygon: Option<Vec<DVec3>>,
        ngon: usize,
    ) -> Result<Luminaire, String> {
        check_point("luminaire.position", position)?;
        check_vec("luminaire.nadir", nadir)?;
        check_vec("luminaire.c0", c0)?;
        let Some(nadir_u) = crate::shading::geometry::unit_direction(nadir) else {
            return Err(format!("luminaire.nadir is {} (zero vector)", fmt_v(nadir)));
        };
        let Some(c0u) = crate::shading::geometry::unit_direction(c0) else {
            return Err(format!("luminaire.c0 is {} (zero vector)", fmt_v(c0)));
        };
        let nadir = nadir_u;
        let c0o = c0u - nadir * c0u.dot(nadir);
        if c0o.length() < 1e-6 {
            return Err(format!(
                "luminaire.c0 {} is parallel to luminaire.nadir {}",
                fmt_v(c0),
                fmt_v(nadir)
            ));
        }
        let c0 = c0o.normalize();
        let c90 = c0.cross(nadir).normalize();
        let mut warnings = Vec::new();

        let poly: Vec<DVec3> = match polygon {
            None => {
                let n = match ngon {
                    0 => 16,
                    1 | 2 => return Err(format!("luminaire ngon is {ngon}; a polygon needs at least 3 vertices")),
                    n => n,
                };
                let o = &photometry.opening;
                let (ex, ey) = (o.extent_c0_m(), o.extent_c90_m());
                let local: Vec<(f64, f64)> = if o.shape == OpeningShape::Point || !(usable_extent(ex) || usable_extent(ey)) {
                    warnings.push(format!(
                        "the luminous area is a point ({} m x {} m); using a {} m square",
                        ex, ey, POINT_SQUARE_M
                    ));
                    let h = POINT_SQUARE_M / 2.0;
                    vec![(-h, -h), (h, -h), (h, h), (-h, h)]
                } else if !opening_has_area(o) {
                    // a line (an IES rectangle of zero width, a vertical circle seen from its nadir):
                    // a strip of its length, POINT_SQUARE_M wide, so the near field keeps its extent
                    let (a, b) = if usable_extent(ex) { (ex / 2.0, POINT_SQUARE_M / 2.0) } else { (POINT_SQUARE_M / 2.0, ey / 2.0) };
                    warnings.push(format!(
                        "the luminous area has no width ({} m x {} m); using a {} m x {} m strip",
                        ex, ey, 2.0 * a, 2.0 * b
                    ));
                    vec![(-a, -b), (a, -b), (a, b), (-a, b)]
                } else {
                    match o.shape {
                        OpeningShape::Circle
                        | OpeningShape::Ellipse
                        | OpeningShape::VerticalCylinder
                        | OpeningShape::VerticalEllipticalCylinder
                        | OpeningShape::Sphere
                        | OpeningShape::Ellipsoid => {
                            // Regular n-gon inscribed in the ellipse with semi-axes (s·a, s·b): its
                            // area is n/2·sin(2π/n)·s²·a·b; equal to π·a·b for s² = 2π/(n·sin(2π/n)).
                            let (a, b) = (ex / 2.0, ey / 2.0);
                            let tau = std::f64::consts::TAU;
                            let s = (tau / (n as f64 * (tau / n as f64).sin())).sqrt();
                            (0..n)
                                .map(|k| {
                                    let t = tau * k as f64 / n as f64;
                                    (s * a * t.cos(), s * b * t.sin())
                                })
                                .collect()
                        }
                        _ => {
                            let (a, b) = (ex / 2.0, ey / 2.0);
                            vec![(-a, -b), (a, -b), (a, b), (-a, b)]
                        }
                    }
                };
                if o.height_m > 0.0 && o.shape != OpeningShape::Point {
                    warnings.push(format!(
                        "the luminous area ({}) has a luminous height of {} m; only its face perpendicular to the nadir is modelled",
                        o.shape.as_str(),
                        (o.height_m * 1e6).round() / 1e6 // to the µm: a file's mm times 0.001 prints 0.12374880000000002
                    ));
                }
                // The local list runs counter-clockwise in (x = c0, y = c90), i.e. around +z = −nadir;
                // reverse it for the documented winding (around +nadir).
                local.iter().rev().map(|&(x, y)| position + c0 * x + c90 * y).collect()
            }
            Some(v) => {
                if v.len() < 3 {
                    return Err(format!("luminaire.polygon has {} vertices; at least 3 are needed", v.len()));
                }
                for (i, p) in v.iter().enumerate() {
                    check_point(&format!("luminaire.polygon[{i}]"), *p)?;
                }
                // (the largest coordinate difference: a length would underflow for a tiny polygon)
                let across = v.iter().map(|p| (*p - v[0]).abs().max_element()).fold(0.0, f64::max);
                if across < MIN_POLYGON_M {
                    return Err(format!("luminaire.polygon is {across:e} m across; at least {MIN_POLYGON_M:e} m is needed (a point source: leave the polygon out)"));
                }
                let size = v.iter().map(|p| (*p - v[0]).length()).fold(0.0, f64::max);
                let tol = 1e-6 + 1e-6 * size;
                let mut out = Vec::with_capacity(v.len());
                for (i, p) in v.iter().enumerate() {
                    let d = (*p - position).dot(nadir);
                    if d.abs() > tol {
                        return Err(format!(
                            "luminaire.polygon[{i}] {} is {d:.3e} m off the plane through luminaire.position perpendicular to luminaire.nadir",
                            fmt_v(*p)
                        ));
                    }
                    out.push(*p - nadir * d);
                }
                out
            }
        };

        // Duplicate consecutive vertices, area, winding, convexity (all turns one way, total turn 2π).
        let n = poly.len();
        let size = poly.iter().map(|p| (*p - poly[0]).length()).fold(0.0, f64::max);
        for i in 0..n {
            if (poly[(i + 1) % n] - poly[i]).length() <= 1e-12 * size.max(1e-300) {
                return Err(format!("luminaire.polygon[{}] repeats the vertex before it", (i + 1) % n));
            }
        }
        let newell = crate::shading::geometry::newell_normal(&poly);
        let area = 0.5 * newell.dot(nadir).abs();
        if !(area > 1e-12 * size * size) || !(area > 0.0) {
            return Err("luminaire.polygon has zero area".into());
        }
        let mut poly = poly;
        if newell.dot(nadir) < 0.0 {
            poly.reverse();
        }
        let mut turn = 0.0;
        for i in 0..n {
            let a = poly[i];
            let b = poly[(i + 1) % n];
            let c = poly[(i + 2) % n];
            let e1 = b - a;
            let e2 = c - b;
            let cr = e1.cross(e2).dot(nadir);
            if cr < -1e-9 * e1.length() * e2.length() {
                return Err(format!("luminaire.polygon is not convex (it turns the other way at vertex {})", (i + 1) % n));
            }
            turn += cr.atan2(e1.dot(e2));
        }
        if (turn - std::f64::consts::TAU).abs() > 1e-6 {
            return Err(format!(
                "luminaire.polygon is not a simple convex polygon (its edges turn {:.1} degrees in all)",
                turn.to_degrees()
            ));
        }
        let max_cd_down_up = photometry.max_cd_down_up();
        let diameter_m = polygon_diameter(&poly);
        // the lamp tilt: the angle between the nadir and straight down (−Z, docs/conventions.md)
        let tilt_deg = (-nadir.z).clamp(-1.0, 1.0).acos().to_degrees();
        let tilt_factor = photometry.tilt.as_ref().map_or(1.0, |t| t.factor(tilt_deg));
        if photometry.tilt.is_some() && tilt_factor != 1.0 {
            warnings.push(format!(
                "TILT=INCLUDE: tilted {}° from straight down, every intensity × {} (the file's lamp-tilt factor)",
                fmt_num((tilt_deg * 100.0).round() / 100.0),
                fmt_num((tilt_factor * 1e4).round() / 1e4)
            ));
        }
        Ok(Luminaire { photometry, position, nadir, c0, c90, polygon: poly, area_m2: area, warnings, max_cd_down_up, diameter_m, tilt_factor, auto_model: Default::default(), auto_rules: Default::default() })
    }

    /// A world direction in the luminaire frame: x = c0, y = c90, z = −nadir (docs/conventions.md).
    pub fn to_local(&self, world_dir: DVec3) -> DVec3 {
        DVec3::new(world_dir.dot(self.c0), world_dir.dot(self.c90), -world_dir.dot(self.nadir))
    }

    /// Intensity (cd) the file gives towards `world_dir`, the direction leaving the luminaire, in this
    /// pose (× `tilt_factor`).
    pub fn intensity_towards(&self, world_dir: DVec3) -> f64 {
        self.tilt_factor * self.photometry.intensity_local(self.to_local(world_dir))
    }

    /// Where the ray o + t·d (d a unit direction) meets the luminous polygon: its smallest t > 0, or
    /// None — parallel to the light plane (|d·nadir| < 1e-8), behind the origin, or outside the
    /// polygon (convex and planar; a point on an edge is inside). The luminance view's test
    /// (shaders/luminaire_luminance.wgsl, display.wgsl's marker) is the same, in f32.
    pub fn ray_hit(&self, o: DVec3, d: DVec3) -> Option<f64> {
        let den = d.dot(self.nadir);
        if !(den.abs() >= 1e-8) {
            return None;
        }
        let t = (self.position - o).dot(self.nadir) / den;
        if !(t > 0.0 && t.is_finite()) {
            return None;
        }
        let p = o + d * t;
        let n = self.polygon.len();
        let inside = (0..n).all(|i| {
            let (a, b) = (self.polygon[i], self.polygon[(i + 1) % n]);
            (b - a).cross(p - a).dot(self.nadir) >= 0.0
        });
        inside.then_some(t)
    }

    /// The luminance (cd/m², × `tilt_factor`, not the dimming) that the luminous polygon sends from
    /// its point x towards `eye`: the model's radiance L(ω) = I(ω)/(A·|cos θ_out|), ω the unit
    /// direction from x to the eye, θ_out its angle to the nadir (docs/conventions.md, "The luminous
    /// polygon's luminance"); |cos θ_out| floored at 1e-6, so a polygon seen edge-on stays finite.
    /// 0 for a zero-area polygon or the eye at x; never NaN, Inf or negative.
    pub fn luminance_towards(&self, x: DVec3, eye: DVec3) -> f64 {
        let w = eye - x;
        let r = w.length();
        if !(r > 0.0 && r.is_finite() && self.area_m2 > 0.0) {
            return 0.0;
        }
        let w = w / r;
        let cos_out = w.dot(self.nadir).abs().max(1e-6);
        crate::shading::sanitize(self.intensity_towards(w) / (self.area_m2 * cos_out))
    }

    /// Area-weighted centroid of the polygon.
    pub fn centroid(&self) -> DVec3 {
        crate::shading::geometry::polygon_centroid(&self.polygon)
    }

    /// Largest distance between two vertices of the polygon (its diameter), metres.
    pub fn diameter(&self) -> f64 {
        self.diameter_m
    }
}

/// Largest distance between two vertices.
fn polygon_diameter(poly: &[DVec3]) -> f64 {
    let mut d: f64 = 0.0;
    for (i, a) in poly.iter().enumerate() {
        for b in &poly[i + 1..] {
            d = d.max((*a - *b).length());
        }
    }
    d
}

/// The pose of an aimed luminaire (docs/conventions.md, "Aiming"): `rotation_deg` turns C0 about the
/// vertical from +X, counter-clockwise seen from above; `tilt_deg` then turns the nadir from straight
/// down towards C0 about the C90 axis, which stays horizontal. With h = (cos r, sin r, 0):
///
///     nadir = sin t · h − cos t · Z,   c0 = cos t · h + sin t · Z,   c90 = c0 × nadir = Z × h.
///
/// Returns (nadir, c0), both unit and orthogonal; an error names the angle that is not finite.
pub fn aimed_pose(rotation_deg: f64, tilt_deg: f64) -> Result<(DVec3, DVec3), String> {
    if !rotation_deg.is_finite() {
        return Err(format!("rotation {rotation_deg}° is not a finite number"));
    }
    if !tilt_deg.is_finite() {
        return Err(format!("tilt {tilt_deg}° is not a finite number"));
    }
    let (sr, cr) = rotation_deg.to_radians().sin_cos();
    let (st, ct) = tilt_deg.to_radians().sin_cos();
    let h = DVec3::new(cr, sr, 0.0);
    // (+ 0: no −0 components, which a scene file would show as "-0.0")
    Ok((h * st - DVec3::Z * ct + DVec3::ZERO, h * ct + DVec3::Z * st + DVec3::ZERO))
}

/// The inverse of [`aimed_pose`]: (rotation, tilt) in degrees, rotation in (−180, 180], tilt in
/// (−180, 180]. A pose [`aimed_pose`] cannot make (C90 not horizontal: rolled about the beam, which
/// only a scene file can give) answers the aim of its nearest such pose: the rotation of its C90 axis
/// laid horizontal, the tilt of its nadir in the vertical plane across that axis; where C90 is
/// vertical, the nadir's own azimuth and a tilt of 90°. `nadir` and `c0` need not be unit.
pub fn aim_of(nadir: DVec3, c0: DVec3) -> (f64, f64) {
    let n = nadir.normalize_or(DVec3::NEG_Z);
    let c0o = c0 - n * c0.dot(n);
    let y = c0o.cross(n);
    let yh = DVec3::new(y.x, y.y, 0.0);
    let h = if yh.length() > 1e-9 * y.length().max(f64::MIN_POSITIVE) {
        // C90 = Z × h, so h = C90 × Z
        yh.cross(DVec3::Z).normalize()
    } else {
        DVec3::new(n.x, n.y, 0.0).normalize_or(DVec3::X)
    };
    let r = h.y.atan2(h.x).to_degrees();
    let t = n.dot(h).atan2(-n.z).to_degrees();
    // −180 → 180, so that both ranges are half-open the same way
    let wrap = |a: f64| if a <= -180.0 { a + 360.0 } else { a };
    (wrap(r), wrap(t))
}
