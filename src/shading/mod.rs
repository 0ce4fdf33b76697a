//! Shading methods: one file per method; the CPU implementation is the specification (issue 3) that
//! the WGSL twins are tested against.
//!
//! # Model (Luksch, Prost, Wimmer 2020; docs/conventions.md "The luminaire frame")
//! A point x of the luminaire's polygon (area A, normal ±nadir) sends towards the shading point p the
//! direction ω = (p − x)/|p − x| with the radiance L(ω) = I(ω) / (A·|cos θ_out|), two-sided, where I is the
//! file's intensity ([`Luminaire::intensity_towards`]) and θ_out the angle between ω and the nadir axis.
//! The irradiance on a surface at p with unit normal n is then, in solid-angle and in area form
//! (dω = |cos θ_out| dA / r²),
//!
//! E(p, n) = ∫_Ω L(ω) cos θ_in dω = (1/A) ∫_A I(ω_x) cos θ_in / r² dA,   cos θ_in = max(0, n·(x − p)/r).
//!
//! The area form has no singularity on the light plane (r > 0 there), so E is continuous across the plane
//! outside the polygon; `reference` integrates it, every other method approximates it.
//!
//! # The light-plane guard (ε)
//! Every method evaluates at a point p' that is p moved along the nadir so that its distance from the
//! light plane is at least ε = max(1e-6 × polygon diameter, 1e-9 m) (0.6 µm for a 0.6 m panel): a point
//! off the plane by less than ε keeps its side and is moved out to ε; a point exactly on the plane goes to
//! the side its normal faces the plane from (n·nadir < 0 → the nadir side; n·nadir > 0 → the other side;
//! an in-plane normal → the nadir side). Off the polygon E is continuous across the plane, so the move
//! changes E by a relative O(ε/distance) (≤ 1e-6 at ε/d = 1e-6); on the polygon it selects the one-sided
//! limit from the lit side. One case has no finite limit in this model: on the polygon, for a file with
//! light at γ = 90° and a normal with a component in the light plane, E grows like ln(D/h) as h → 0 (the
//! radiance I/(A·|cos θ_out|) diverges at grazing), so there E is its value at h = ε; `reference`
//! integrates that value, the corner rules cannot follow the logarithm.
//!
//! With |h| ≥ ε every polygon point is seen with |cos θ_out| = |h|/r ≥ ε/r > 0, which bounds
//! the 1/|cos θ_out| of the luminance L = I/(A·|cos θ_out|) by r/ε; [`COS_OUT_MIN`] = 1e-12 is only a last
//! safety net (it acts only beyond 10⁶ luminaire diameters, where the solid angle is ~0 anyway). A larger
//! floor would be wrong: far away in the light plane of a file with I(90°) > 0 the true |cos θ_out| is
//! ~ε/r, and clamping it up would cut the luminance, and E, by the same factor.

pub mod auto;
pub mod auto_ltc;
pub mod closest;
pub mod ggx;
pub mod ltc;
pub mod cubature;
pub mod cubature_ltc;
pub mod cubature_adaptive;
pub mod geometry;
pub mod lambert;
pub mod mc;
pub mod mrp;
pub mod point;
pub mod reference;
pub mod specular_reference;
pub mod structured;

use crate::luminaire::Luminaire;
use glam::DVec3;

/// Lower bound of |cos θ_out| in the luminance L = I/(A·|cos θ_out|) of the cubatures (module comment).
pub const COS_OUT_MIN: f64 = 1e-12;
/// ε relative to the polygon's diameter (see the module comment).
pub const PLANE_EPS_REL: f64 = 1e-6;
/// Smallest ε, metres.
pub const PLANE_EPS_MIN_M: f64 = 1e-9;

/// The shading methods the paper compares, plus the reference and Lambert's closed form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    Point,
    Structured,
    Mrp,
    Closest,
    CubatureEq9,
    Cubature,
    CubatureDotout,
    Mc { samples: u32 },
    Reference,
    Lambert,
    /// Glossy: the luminance by LTC × the luminance sampled in the lobe (issue 7, [`cubature_ltc`]);
    /// its illuminance (the diffuse term) is that of `cubature-adaptive`.
    CubatureLtc,
    /// Glossy: the converged luminance with the full GGX BRDF ([`specular_reference`]); its
    /// illuminance is that of `reference`.
    SpecularReference,
    /// Exact projected solid angle per fan triangle, refined by greedy bisection where the luminance
    /// varies, with `levels` extra profile lookups per fan triangle (issue 6, [`cubature_adaptive`]).
    CubatureAdaptive { levels: u32 },
    /// Per luminaire and point the cheapest method within the tolerance, `tol_permille` ‰ of the
    /// pixel's illuminance (issue 6, [`auto`]; `auto` = 1 %, `auto:T` = T %).
    Auto { tol_permille: u32 },
    /// Glossy: `auto`'s illuminance and, per luminaire, the specular term of `cubature+ltc` or, where
    /// it holds, of a point light through the LTC (issues 6 and 7, [`auto_ltc`]; `auto+ltc:T` = T %).
    AutoLtc { tol_permille: u32 },
}

/// Default number of samples of `mc`.
pub const MC_DEFAULT_SAMPLES: u32 = 8;
/// Largest number of samples `mc:N` accepts.
pub const MC_MAX_SAMPLES: u32 = 1 << 20;

impl Method {
    /// Parses a method name: "point", "structured", "mrp", "closest", "cubature-eq9", "cubature",
    /// "cubature-dotout", "mc" (8 samples), "mc:N" (N in 1..=2²⁰), "reference", "lambert".
    pub fn parse(name: &str) -> Result<Method, String> {
        Ok(match name {
            "point" => Method::Point,
            "structured" => Method::Structured,
            "mrp" => Method::Mrp,
            "closest" => Method::Closest,
            "cubature-eq9" => Method::CubatureEq9,
            "cubature" => Method::Cubature,
            "cubature-dotout" => Method::CubatureDotout,
            "mc" => Method::Mc { samples: MC_DEFAULT_SAMPLES },
            "reference" => Method::Reference,
            "lambert" => Method::Lambert,
            "cubature+ltc" => Method::CubatureLtc,
            "specular-reference" => Method::SpecularReference,
            "cubature-adaptive" => Method::CubatureAdaptive { levels: cubature_adaptive::DEFAULT_LEVELS },
            "auto" => Method::Auto { tol_permille: auto::DEFAULT_PERMILLE },
            "auto+ltc" => Method::AutoLtc { tol_permille: auto::DEFAULT_PERMILLE },
            other => {
                for (prefix, glossy) in [("auto:", false), ("auto+ltc:", true)] {
                    if let Some(t) = other.strip_prefix(prefix) {
                        let pct: f64 = t.parse().map_err(|_| format!("method '{other}': the tolerance '{t}' is not a number (percent)"))?;
                        let pm = (pct * 10.0).round();
                        if !(pm >= 1.0 && pm <= auto::MAX_PERMILLE as f64) {
                            return Err(format!("method '{other}': the tolerance must be 0.1 to {} (percent)", auto::MAX_PERMILLE / 10));
                        }
                        let tol_permille = pm as u32;
                        return Ok(if glossy { Method::AutoLtc { tol_permille } } else { Method::Auto { tol_permille } });
                    }
                }
                if let Some(n) = other.strip_prefix("cubature-adaptive:") {
                    // (digits past u32's range are a count out of range, not "not a whole number")
                    let l: u64 = n.parse().map_err(|_| format!("method '{other}': the level count '{n}' is not a whole number"))?;
                    if l > cubature_adaptive::MAX_LEVELS as u64 {
                        return Err(format!("method '{other}': the level count must be 0 to {}", cubature_adaptive::MAX_LEVELS));
                    }
                    Method::CubatureAdaptive { levels: l as u32 }
                } else if let Some(n) = other.strip_prefix("mc:") {
                    let s: u64 = n.parse().map_err(|_| format!("method '{other}': the sample count '{n}' is not a whole number"))?;
                    if s == 0 || s > MC_MAX_SAMPLES as u64 {
                        return Err(format!("method '{other}': the sample count must be 1 to {MC_MAX_SAMPLES}"));
                    }
                    Method::Mc { samples: s as u32 }
                } else {
                    return Err(format!(
                        "unknown method '{other}' (known: point, structured, mrp, closest, cubature-eq9, cubature, cubature-dotout, mc, mc:N, reference, lambert, cubature-adaptive, cubature-adaptive:N, auto, auto:T, cubature+ltc, auto+ltc, auto+ltc:T, specular-reference)"
                    ));
                }
            }
        })
    }

    /// The method's name as a JSON key: "mc" for every sample count (see [`Method::label`]).
    pub fn name(&self) -> String {
        match self {
            Method::Point => "point",
            Method::Structured => "structured",
            Method::Mrp => "mrp",
            Method::Closest => "closest",
            Method::CubatureEq9 => "cubature-eq9",
            Method::Cubature => "cubature",
            Method::CubatureDotout => "cubature-dotout",
            Method::Mc { .. } => "mc",
            Method::Reference => "reference",
            Method::Lambert => "lambert",
            Method::CubatureLtc => "cubature+ltc",
            Method::SpecularReference => "specular-reference",
            Method::CubatureAdaptive { .. } => "cubature-adaptive",
            Method::Auto { .. } => "auto",
            Method::AutoLtc { .. } => "auto+ltc",
        }
        .to_string()
    }

    /// Like [`Method::name`] but "mc:N" / "cubature-adaptive:N" when the count is not the default; `parse(label())` round-trips.
    pub fn label(&self) -> String {
        match self {
            Method::Mc { samples } if *samples != MC_DEFAULT_SAMPLES => format!("mc:{samples}"),
            Method::CubatureAdaptive { levels } if *levels != cubature_adaptive::DEFAULT_LEVELS => format!("cubature-adaptive:{levels}"),
            Method::Auto { tol_permille } if *tol_permille != auto::DEFAULT_PERMILLE => format!("auto:{}", *tol_permille as f64 / 10.0),
            Method::AutoLtc { tol_permille } if *tol_permille != auto::DEFAULT_PERMILLE => format!("auto+ltc:{}", *tol_permille as f64 / 10.0),
            m => m.name(),
        }
    }

    /// Whether the method models a glossy surface (its luminance has a specular term).
    pub fn is_specular(&self) -> bool {
        matches!(self, Method::CubatureLtc | Method::SpecularReference | Method::AutoLtc { .. })
    }

    /// The tolerance of `auto` and `auto+ltc` (relative), None for the others.
    pub fn auto_tolerance(&self) -> Option<f64> {
        match self {
            Method::Auto { tol_permille } | Method::AutoLtc { tol_permille } => Some(*tol_permille as f64 * 1e-3),
            _ => None,
        }
    }

    /// The glossy methods of issue 7, answered in `luminance_cd_m2` whenever an eye is given.
    pub fn specular_methods() -> Vec<Method> {
        vec![Method::CubatureLtc, Method::SpecularReference]
    }

    /// The 10 methods in the order of issue 3, then `cubature-adaptive` and `auto` (issue 6; the glossy ones of issue 7 are not in it; the JSON
    /// object of `"all"` gains their keys, the others are unchanged).
    pub fn all() -> Vec<Method> {
        vec![
            Method::Point,
            Method::Structured,
            Method::Mrp,
            Method::Closest,
            Method::CubatureEq9,
            Method::Cubature,
            Method::CubatureDotout,
            Method::Mc { samples: MC_DEFAULT_SAMPLES },
            Method::Reference,
            Method::Lambert,
            Method::CubatureAdaptive { levels: cubature_adaptive::DEFAULT_LEVELS },
            Method::Auto { tol_permille: auto::DEFAULT_PERMILLE },
        ]
    }
}

/// One shading query, prepared once for all methods: the guarded point, the normal, and the
/// horizon-clipped polygon with the clamped closest point of the light plane.
pub struct Query<'a> {
    pub lum: &'a Luminaire,
    /// The shading point after the light-plane guard (module comment).
    pub p: DVec3,
    /// Unit surface normal.
    pub n: DVec3,
    /// Signed distance of `p` from the light plane along the nadir (|h| ≥ ε; > 0 on the nadir side).
    pub h: f64,
    /// The guard distance ε used, metres.
    pub eps: f64,
    /// The polygon clipped to n·(x − p) ≥ 0 (empty when nothing is above the horizon); winding as
    /// [`Luminaire::polygon`] (counter-clockwise around +nadir).
    pub clipped: Vec<DVec3>,
    /// Foot of p on the light plane.
    pub foot: DVec3,
    /// The foot clamped into `clipped` (its closest point), when `clipped` is not empty.
    pub q: DVec3,
    pub contact: geometry::Contact,
}

/// ε for a luminaire (module comment).
pub fn plane_eps(lum: &Luminaire) -> f64 {
    (PLANE_EPS_REL * lum.diameter()).max(PLANE_EPS_MIN_M)
}

/// The guarded point (module comment): p moved along the nadir so that |h| ≥ ε. Returns (p', h').
pub fn guard_point(lum: &Luminaire, point: DVec3, normal: DVec3) -> (DVec3, f64) {
    let eps = plane_eps(lum);
    let h = (point - lum.position).dot(lum.nadir);
    if h.abs() >= eps {
        return (point, h);
    }
    let side = if h > 0.0 {
        1.0
    } else if h < 0.0 {
        -1.0
    } else if normal.dot(lum.nadir) > 0.0 {
        -1.0
    } else {
        1.0
    };
    let h2 = side * eps;
    (point + lum.nadir * (h2 - h), h2)
}

impl<'a> Query<'a> {
    /// None when the point or normal is not finite or the normal is zero (such queries read as 0 lx).
    pub fn new(lum: &'a Luminaire, point: DVec3, normal: DVec3) -> Option<Query<'a>> {
        if !point.is_finite() || !normal.is_finite() {
            return None;
        }
        let n = geometry::unit_direction(normal)?;
        let (p, h) = guard_point(lum, point, n);
        let clipped = geometry::clip_halfspace(&lum.polygon, p, n);
        let foot = p - lum.nadir * h;
        let (q, contact) = if clipped.is_empty() {
            (foot, geometry::Contact::Inside)
        } else {
            geometry::closest_point_convex(&clipped, lum.nadir, foot)
        };
        Some(Query { lum, p, n, h, eps: plane_eps(lum), clipped, foot, q, contact })
    }

    /// Illuminance (lx) of a point light at `x` on the polygon with intensity `scale`·I(ω):
    /// scale·I(ω)·max(0, n·(x − p))/r / r², ω = (p − x)/r.
    pub fn point_light(&self, x: DVec3, scale: f64) -> f64 {
        point_light_at(self.lum, self.p, self.n, x, scale)
    }
}

/// [`Query::point_light`] for a guarded point p and unit normal n without a full query (no horizon
/// clipping; `auto`'s one-lookup pre-pass): scale·I(ω)·max(0, n·(x − p))/r / r², ω = (p − x)/r.
pub fn point_light_at(lum: &Luminaire, p: DVec3, n: DVec3, x: DVec3, scale: f64) -> f64 {
    let v = x - p;
    let r2 = v.length_squared();
    if !(r2 > 0.0) {
        return 0.0;
    }
    let r = r2.sqrt();
    let cos_in = n.dot(v) / r;
    if cos_in <= 0.0 {
        return 0.0;
    }
    scale * lum.intensity_towards(-v / r) * cos_in / r2
}

/// A value that is finite and ≥ 0 (NaN, ±Inf and negatives read as 0); the last line of every method.
pub fn sanitize(e: f64) -> f64 {
    if e.is_finite() && e > 0.0 { e } else { 0.0 }
}

/// Illuminance in lux at `point` on a surface with unit `normal` (both world space) by `method`.
/// Never NaN, Inf or negative: a non-finite point or normal, or a zero normal, gives 0.
pub fn illuminance(method: Method, lum: &Luminaire, point: DVec3, normal: DVec3) -> f64 {
    let Some(q) = Query::new(lum, point, normal) else {
        return 0.0;
    };
    sanitize(eval(method, &q))
}

/// Every method of `methods` for one point (the query prepared once).
pub fn illuminance_many(methods: &[Method], lum: &Luminaire, point: DVec3, normal: DVec3) -> Vec<f64> {
    match Query::new(lum, point, normal) {
        None => vec![0.0; methods.len()],
        Some(q) => methods.iter().map(|m| sanitize(eval(*m, &q))).collect(),
    }
}

fn eval(method: Method, q: &Query) -> f64 {
    match method {
        Method::Point => point::eval(q),
        Method::Structured => structured::eval(q),
        Method::Mrp => mrp::eval(q),
        Method::Closest => closest::eval(q),
        Method::CubatureEq9 => cubature::eval(q, cubature::Weighting::Eq9),
        Method::Cubature => cubature::eval(q, cubature::Weighting::Eq10),
        Method::CubatureDotout => cubature::eval(q, cubature::Weighting::DotOut),
        Method::Mc { samples } => mc::eval(q, samples),
        Method::Reference => reference::eval(q),
        Method::Lambert => lambert::eval(q),
        Method::CubatureLtc => cubature_ltc::mean_luminance(q).1,
        Method::SpecularReference => reference::eval(q),
        Method::CubatureAdaptive { levels } => cubature_adaptive::eval(q, levels),
        Method::Auto { tol_permille } | Method::AutoLtc { tol_permille } => auto::eval_tol(q, tol_permille as f64 * 1e-3),
    }
}

/// Luminance (cd/m²) that the point sends towards `eye` (world) for a surface of `material`:
/// ρE/π for the diffuse methods; ρE/π + the GGX specular term for `cubature+ltc` (LTC table
/// [`ltc::LtcTable::builtin`]) and `specular-reference`; 0 for an eye behind the surface (the surface is
/// opaque and one-sided). Never NaN, Inf or negative.
pub fn luminance(method: Method, lum: &Luminaire, point: DVec3, normal: DVec3, eye: DVec3, material: &ggx::Material) -> f64 {
    luminance_many(&[method], lum, point, normal, eye, material)[0]
}

/// [`luminance`] for several methods (the query prepared once).
pub fn luminance_many(methods: &[Method], lum: &Luminaire, point: DVec3, normal: DVec3, eye: DVec3, material: &ggx::Material) -> Vec<f64> {
    let Some(q) = Query::new(lum, point, normal) else {
        return vec![0.0; methods.len()];
    };
    let v = eye - point;
    // An eye behind the surface (v·n ≤ 0) sees its other side: this one sends it nothing.
    if !(v.dot(q.n) > 0.0) {
        return vec![0.0; methods.len()];
    }
    let rho = if material.albedo.is_finite() { material.albedo.clamp(0.0, 1.0) } else { 0.0 };
    methods
        .iter()
        .map(|m| {
            sanitize(match m {
                Method::CubatureLtc => {
                    let (lbar, e) = cubature_ltc::mean_luminance(&q);
                    rho * sanitize(e) / std::f64::consts::PI
                        + cubature_ltc::specular_with(&q, v, material, ltc::LtcTable::builtin(), lbar, cubature_ltc::DEFAULT)
                }
                Method::AutoLtc { tol_permille } => auto_ltc::luminance_scene(&[(lum, 1.0)], point, normal, eye, material, ltc::LtcTable::builtin(), *tol_permille as f64 * 1e-3).0,
                Method::SpecularReference => {
                    rho * sanitize(reference::eval(&q)) / std::f64::consts::PI
                        + specular_reference::specular(&q, v, material, specular_reference::STRATA)
                }
                other => rho * sanitize(eval(*other, &q)) / std::f64::consts::PI,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_names_round_trip() {
        for m in Method::all() {
            assert_eq!(Method::parse(&m.name()).unwrap(), m);
            assert_eq!(Method::parse(&m.label()).unwrap(), m);
        }
        assert_eq!(Method::parse("mc:64").unwrap(), Method::Mc { samples: 64 });
        assert_eq!(Method::Mc { samples: 64 }.label(), "mc:64");
        assert_eq!(Method::Mc { samples: 64 }.name(), "mc");
        assert!(Method::parse("mc:0").is_err());
        assert!(Method::parse("mc:x").is_err());
        assert!(Method::parse("mc:99999999999").unwrap_err().contains("must be 1 to"));
        assert!(Method::parse("cubature-adaptive:99999999999").unwrap_err().contains("must be 0 to"));
        assert!(!Method::parse("bogus").unwrap_err().contains("all"), "render and grid take no \"all\"");
        assert!(Method::parse("bogus").unwrap_err().contains("bogus"));
        assert_eq!(Method::all().len(), 12);
        assert_eq!(Method::parse("cubature-adaptive").unwrap(), Method::CubatureAdaptive { levels: 2 });
        assert_eq!(Method::parse("cubature-adaptive:1").unwrap().label(), "cubature-adaptive:1");
        assert_eq!(Method::parse("cubature-adaptive:2").unwrap().name(), "cubature-adaptive");
        assert!(Method::parse("cubature-adaptive:9").is_err());
        // auto:T, T in percent (0.1 to 50)
        assert_eq!(Method::parse("auto").unwrap(), Method::Auto { tol_permille: 10 });
        assert_eq!(Method::parse("auto:1").unwrap().label(), "auto");
        assert_eq!(Method::parse("auto:10").unwrap(), Method::Auto { tol_permille: 100 });
        assert_eq!(Method::parse("auto:0.5").unwrap().label(), "auto:0.5");
        assert_eq!(Method::parse("auto:10").unwrap().name(), "auto");
        for bad in ["auto:0", "auto:51", "auto:x", "auto:-1", "auto:NaN", "auto:"] {
            assert!(Method::parse(bad).unwrap_err().contains("tolerance"), "{bad}");
        }
        for m in Method::specular_methods() {
            assert_eq!(Method::parse(&m.name()).unwrap(), m);
            assert!(m.is_specular() && !Method::all().contains(&m));
        }
        assert_eq!(Method::parse("auto+ltc").unwrap(), Method::AutoLtc { tol_permille: 10 });
        assert_eq!(Method::parse("auto+ltc:5").unwrap().label(), "auto+ltc:5");
        assert_eq!(Method::parse("auto+ltc:1").unwrap().label(), "auto+ltc");
        assert!(Method::parse("auto+ltc").unwrap().is_specular());
        assert!(Method::parse("auto+ltc:0").unwrap_err().contains("tolerance"));
    }
}
