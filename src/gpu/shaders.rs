//! WGSL module composition: every illuminance pipeline is `types.wgsl` + `common.wgsl` + a method prelude (a
//! `const` selecting a variant) + the method's file + `illum_main.wgsl`, by string concatenation, so
//! native (naga → SPIR-V) and the browser (WebGPU) compile the very same text.
use crate::shading::Method;

pub const TYPES: &str = include_str!("../../shaders/types.wgsl");
pub const COMMON_ONLY: &str = include_str!("../../shaders/common.wgsl");
pub const AXIS_SEARCH: &str = include_str!("../../shaders/axis_search.wgsl");
pub const AXIS_SEARCH_UNROLLED: &str = include_str!("../../shaders/axis_search_unrolled.wgsl");

/// The luminaire records a uniform array can hold (common.wgsl's `lums`): 64 records of 896 bytes,
/// 57 344 bytes, within WebGPU's default uniform binding size of 65 536. Scenes with more use the
/// storage kind ([`Kind::lums_uniform`]).
pub const LUMS_UNIFORM_CAP: usize = 64;

/// The two choices every illuminance module is composed with (the renderer keeps a pipeline of each
/// kind it met, `Renderer::pipeline_key`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Kind {
    /// Some profile of the scene has an axis that is not equidistant (`AXES_SEARCHED`; false compiles
    /// the search out of the lookup, common.wgsl's axis_bracket says why).
    pub searched: bool,
    /// The luminaire records are read from the uniform array at binding 12 (at most
    /// [`LUMS_UNIFORM_CAP`] luminaires), else from the storage array at binding 1 (common.wgsl says
    /// why).
    pub lums_uniform: bool,
}

impl Kind {
    /// Every kind, for validation in tests.
    pub const ALL: [Kind; 4] = [
        Kind { searched: true, lums_uniform: true },
        Kind { searched: false, lums_uniform: true },
        Kind { searched: true, lums_uniform: false },
        Kind { searched: false, lums_uniform: false },
    ];
}

/// common.wgsl with the luminaire records' declaration and the profile axes' search: the loop, or for
/// the reference pipelines the unrolled one (axis_search_unrolled.wgsl says why).
fn common(unrolled: bool, kind: Kind) -> String {
    let lums = if kind.lums_uniform {
        format!(
            "@group(0) @binding(1) var<storage, read> lums_count_src: array<Lum>;\n@group(0) @binding(12) var<uniform> lums: array<Lum, {LUMS_UNIFORM_CAP}>;\nfn lums_len() -> u32 {{\n    return min(arrayLength(&lums_count_src), {LUMS_UNIFORM_CAP}u);\n}}"
        )
    } else {
        "@group(0) @binding(1) var<storage, read> lums: array<Lum>;\nfn lums_len() -> u32 {\n    return arrayLength(&lums);\n}".to_string()
    };
    format!("const AXES_SEARCHED: bool = {};\n{COMMON_ONLY}\n{lums}\n{}", kind.searched, if unrolled { AXIS_SEARCH_UNROLLED } else { AXIS_SEARCH })
}
pub const ILLUM_MAIN: &str = include_str!("../../shaders/illum_main.wgsl");
pub const GBUFFER: &str = include_str!("../../shaders/gbuffer.wgsl");
pub const DISPLAY: &str = include_str!("../../shaders/display.wgsl");
pub const POINT: &str = include_str!("../../shaders/point.wgsl");
pub const STRUCTURED: &str = include_str!("../../shaders/structured.wgsl");
pub const MRP: &str = include_str!("../../shaders/mrp.wgsl");
pub const CLOSEST: &str = include_str!("../../shaders/closest.wgsl");
pub const CUBATURE: &str = include_str!("../../shaders/cubature.wgsl");
pub const LAMBERT: &str = include_str!("../../shaders/lambert.wgsl");
pub const MC: &str = include_str!("../../shaders/mc.wgsl");
pub const REFERENCE: &str = include_str!("../../shaders/reference.wgsl");
/// LTC maths (issue 7), self-contained; the composer declares `ltc_table` first.
pub const LTC: &str = include_str!("../../shaders/ltc.wgsl");
/// `cubature+ltc` (issue 7): after COMMON, a `ltc_table` binding and LTC.
pub const CUBATURE_LTC: &str = include_str!("../../shaders/cubature_ltc.wgsl");
pub const CUBATURE_ADAPTIVE: &str = include_str!("../../shaders/cubature_adaptive.wgsl");
pub const AUTO: &str = include_str!("../../shaders/auto.wgsl");
/// `auto+ltc`'s specular pass (issues 6 and 7), after the cubature+ltc composition and auto's maths.
pub const AUTO_LTC: &str = include_str!("../../shaders/auto_ltc.wgsl");
/// The luminance view's luminaires (luminaire_luminance.wgsl), after the common part.
pub const LUMINAIRE_LUMINANCE: &str = include_str!("../../shaders/luminaire_luminance.wgsl");
/// The primary ray of a pixel (gbuffer, display, luminaire luminance).
pub const CAMERA_RAY: &str = include_str!("../../shaders/camera_ray.wgsl");
/// A ray against a luminaire's polygon (display, luminaire luminance), after a `lums` declaration.
pub const LUMINAIRE_HIT: &str = include_str!("../../shaders/luminaire_hit.wgsl");


/// The method's WGSL file name and source (same name as its CPU file in `src/shading/`), and the
/// variant constant the file reads (cubature: 0 = eq. 9, 1 = eq. 10, 2 = dot-out; cubature-adaptive
/// reads its number of subdivision levels from the frame uniform instead, [`method_word`]).
pub fn method_source(m: Method) -> Option<(&'static str, &'static str, u32)> {
    Some(match m {
        Method::Point => ("point.wgsl", POINT, 0),
        Method::Structured => ("structured.wgsl", STRUCTURED, 0),
        Method::Mrp => ("mrp.wgsl", MRP, 0),
        Method::Closest => ("closest.wgsl", CLOSEST, 0),
        Method::CubatureEq9 => ("cubature.wgsl", CUBATURE, 0),
        Method::Cubature => ("cubature.wgsl", CUBATURE, 1),
        Method::CubatureDotout => ("cubature.wgsl", CUBATURE, 2),
        Method::Lambert => ("lambert.wgsl", LAMBERT, 0),
        Method::Mc { .. } => ("mc.wgsl", MC, 0),
        Method::Reference => ("reference.wgsl", REFERENCE, 0),
        // Glossy (issue 7): their own pipelines (compose_gloss, compose_spec_reference), not illum_main.
        Method::CubatureLtc | Method::SpecularReference | Method::AutoLtc { .. } => return None,
        Method::CubatureAdaptive { .. } => ("cubature_adaptive.wgsl", CUBATURE_ADAPTIVE, 0),
        Method::Auto { .. } => ("auto.wgsl", AUTO, 1),
    })
}

/// The method whose pipeline serves `m`: the parameters that the frame uniform carries (`Frame.method`,
/// types.wgsl, [`method_word`]; mc's samples in `Frame.params`) set to their defaults, so that every
/// `cubature-adaptive:N`, every `auto:T`, every `auto+ltc:T` and every `mc:N` shares one pipeline
/// (on lavapipe each of the first three takes 13–17 s to compile cold; examples/pipeline_compiles.rs).
pub fn pipeline_method(m: Method) -> Method {
    match m {
        Method::CubatureAdaptive { .. } => Method::CubatureAdaptive { levels: crate::shading::cubature_adaptive::DEFAULT_LEVELS },
        Method::Auto { .. } => Method::Auto { tol_permille: crate::shading::auto::DEFAULT_PERMILLE },
        Method::AutoLtc { .. } => Method::AutoLtc { tol_permille: crate::shading::auto::DEFAULT_PERMILLE },
        Method::Mc { .. } => Method::Mc { samples: crate::shading::MC_DEFAULT_SAMPLES },
        m => m,
    }
}

/// `Frame.method` (types.wgsl) for method `m`: x = cubature-adaptive's levels, y = the bits of the
/// f32 tolerance of `auto` / `auto+ltc` (T/100), 0 where the method has none.
pub fn method_word(m: Method) -> [u32; 4] {
    match m {
        Method::CubatureAdaptive { levels } => [levels, 0, 0, 0],
        Method::Auto { tol_permille } | Method::AutoLtc { tol_permille } => [0, (tol_permille as f32 * 1e-3).to_bits(), 0, 0],
        _ => [0; 4],
    }
}

/// `specular-reference` (issue 7), progressive: after the cubature+ltc composition and reference.wgsl.
pub const SPECULAR_REFERENCE: &str = include_str!("../../shaders/specular_reference.wgsl");

/// The bindings of the `cubature+ltc` pipeline beyond common.wgsl's 0–6 (src/gpu/mod.rs builds the
/// matching layout).
pub const GLOSS_BINDINGS: &str = "struct GlossTri { v0: vec4f, v1: vec4f, v2: vec4f, n: vec4f };
@group(0) @binding(7) var<storage, read> ltc_table: array<vec4f>;
@group(0) @binding(8) var<storage, read> gloss_tris: array<GlossTri>;
@group(0) @binding(9) var<storage, read_write> spec_accum: array<f32>;
// (roughness, F₀) of the pixel's triangle, its index in the G-buffer normal's w; matte when none.
fn gloss_material(tri_w: f32) -> vec2f {
    let ti = u32(max(tri_w, 0.0));
    if (ti < arrayLength(&gloss_tris)) {
        return vec2f(gloss_tris[ti].v1.w, gloss_tris[ti].v2.w);
    }
    return vec2f(1.0, 0.0);
}
";

/// The composed WGSL of the `cubature+ltc` pipeline (entry point `gloss_main`): its E is
/// cubature-adaptive's (`cubature_ltc::Diffuse::Adaptive`), whose file comes in with
/// `method_illuminance` renamed `adaptive_illuminance` and its level count fixed at the default.
pub fn compose_gloss(kind: Kind) -> String {
    let adaptive = CUBATURE_ADAPTIVE.replace("fn method_illuminance(", "fn adaptive_illuminance(");
    format!(
        "{TYPES}\n{}\n{GLOSS_BINDINGS}\nfn ca_levels() -> u32 {{\n    return {}u;\n}}\n{adaptive}\n{LTC}\n{CUBATURE_LTC}\n{}",
        common(false, kind),
        crate::shading::cubature_adaptive::DEFAULT_LEVELS,
        "// cubature_ltc_spec's lazy E: cubature-adaptive's of the query\nfn ltc_lazy_e(li: u32, qy: Query) -> f32 {\n    return ca_query_illuminance(li, qy);\n}\n"
    )
}

/// The composed WGSL of `auto+ltc`'s specular passes (entry points `auto_ltc_classify`,
/// `auto_ltc_full`, and auto.wgsl's `auto_dispatch_args`; bindings 0–8 as `auto`'s, then spec_accum 9, ltc_table 10,
/// gloss_tris 11): `auto`'s composition (the tolerance in the frame uniform, so one pipeline serves every
/// `auto+ltc:T`), the glossy bindings moved, ltc.wgsl and cubature_ltc.wgsl, then auto_ltc.wgsl (which
/// gives cubature_ltc_spec its lazy E, auto's). Its E comes from `auto`'s own pipelines ([`compose`]).
pub fn compose_auto_ltc(kind: Kind) -> String {
    let bindings = GLOSS_BINDINGS
        .replace("@group(0) @binding(7) var<storage, read> ltc_table", "@group(0) @binding(10) var<storage, read> ltc_table")
        .replace("@group(0) @binding(8) var<storage, read> gloss_tris", "@group(0) @binding(11) var<storage, read> gloss_tris");
    format!("{TYPES}\n{}\n{bindings}\n{}\n{LTC}\n{CUBATURE_LTC}\n{AUTO}\n{AUTO_LTC}", common(false, kind), auto_tiers())
}

/// The two methods auto.wgsl dispatches to, before it: point.wgsl and cubature_adaptive.wgsl with
/// their `method_illuminance` renamed `point_illuminance` / `adaptive_illuminance`, cubature-adaptive's
/// levels read from auto.wgsl's `auto_levels`.
fn auto_tiers() -> String {
    let ren = |src: &str, to: &str| src.replace("fn method_illuminance(", &format!("fn {to}("));
    format!("{}\nfn ca_levels() -> u32 {{\n    return auto_levels;\n}}\n{}", ren(POINT, "point_illuminance"), ren(CUBATURE_ADAPTIVE, "adaptive_illuminance"))
}

/// The composed WGSL of the progressive `specular-reference` pipeline (entry point `spec_ref_main`):
/// reference.wgsl gives its E; it uses ltc.wgsl's helpers, not cubature_ltc.wgsl.
pub fn compose_spec_reference(kind: Kind) -> String {
    format!("{TYPES}\n{}\nconst METHOD_VARIANT: u32 = 0u;\n{REFERENCE}\n{GLOSS_BINDINGS}\n{LTC}\n{SPECULAR_REFERENCE}", common(true, kind))
}

/// Whether the method's estimate is random and accumulates over frames.
pub fn is_progressive(m: Method) -> bool {
    matches!(m, Method::Mc { .. } | Method::Reference | Method::SpecularReference)
}

/// The composed WGSL of the method's illuminance pipeline (entry point `illum_main`) of the given
/// kind.
pub fn compose(m: Method, kind: Kind) -> Result<String, String> {
    let m = pipeline_method(m);
    let (_, src, variant) = method_source(m).ok_or_else(|| format!("method '{}' has no WGSL twin yet", m.name()))?;
    if let Method::Auto { .. } = m {
        // auto.wgsl dispatches to two methods (and its own Gauss rules): [`auto_tiers`]. Its own entry
        // points (auto_classify, auto_dispatch_args, auto_gauss, auto_clipped, auto_near), no illum_main.
        return Ok(format!("{TYPES}\n{}\nconst METHOD_VARIANT: u32 = {variant}u;\n{}\n{src}\n", common(false, kind), auto_tiers()));
    }
    // cubature-adaptive's levels from the frame uniform: one pipeline for every `cubature-adaptive:N`
    let levels = if matches!(m, Method::CubatureAdaptive { .. }) { "fn ca_levels() -> u32 {\n    return frame.method.x;\n}\n" } else { "" };
    Ok(format!("{TYPES}\n{}\nconst METHOD_VARIANT: u32 = {variant}u;\n{levels}{src}\n{ILLUM_MAIN}", common(m == Method::Reference, kind)))
}

/// The composed G-buffer module (entry point `gbuffer_main`).
pub fn gbuffer() -> String {
    format!("{TYPES}\n{GBUFFER}\n{CAMERA_RAY}")
}

/// The composed module of the luminance view's luminaires (entry point `lum_seen_main`; bindings 0–6
/// and 12 as every illuminance pipeline's, the output at 9).
pub fn luminaire_luminance(kind: Kind) -> String {
    format!("{TYPES}\n{}\n{CAMERA_RAY}\n{LUMINAIRE_HIT}\n{LUMINAIRE_LUMINANCE}", common(false, kind))
}

/// The composed display module (entry points `vs_main`, `fs_main`).
pub fn display() -> String {
    format!("{TYPES}\n{DISPLAY}\n{CAMERA_RAY}\n{LUMINAIRE_HIT}")
}

/// Every composed module: (name, WGSL), for validation in tests; the illuminance pipelines in every
/// [`Kind`].
pub fn all_modules() -> Vec<(String, String)> {
    let mut v = vec![("gbuffer.wgsl".to_string(), gbuffer()), ("display.wgsl".to_string(), display())];
    for kind in Kind::ALL {
        let tag = format!("{}{}", if kind.searched { "" } else { ", equidistant axes" }, if kind.lums_uniform { "" } else { ", luminaires in storage" });
        v.push((format!("cubature+ltc (cubature_ltc.wgsl{tag})"), compose_gloss(kind)));
        v.push((format!("specular-reference (specular_reference.wgsl{tag})"), compose_spec_reference(kind)));
        v.push((format!("auto+ltc (auto_ltc.wgsl{tag})"), compose_auto_ltc(kind)));
        v.push((format!("luminaire luminance (luminaire_luminance.wgsl{tag})"), luminaire_luminance(kind)));
        for m in Method::all() {
            if let Ok(s) = compose(m, kind) {
                v.push((format!("{} ({}{tag})", m.name(), method_source(m).map(|x| x.0).unwrap_or("")), s));
            }
        }
    }
    v
}
