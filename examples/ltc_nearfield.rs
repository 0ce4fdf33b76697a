//! The specular term of `cubature+ltc` on the bench's near-field glossy set (src/bench/glossy.rs):
//! variants of the luminance (and Fresnel) estimate against `specular-reference`.
//!
//! cargo run --release --example ltc_nearfield [STRATA (default 64)] [FILTER (substring of the file names)]
//!
//! The set is the bench's: per luminaire of tests/data (+ ../shared/photometry when present) posed by
//! `sets::posed`, `sets::near_field_set(lum, 12, 0x676c_6f73)`, `glossy::items(.., quick = false)`
//! (views mirror / 30° / 70° / 88° × roughness 0.1 / 0.3 / 0.6, F₀ 0.04, albedo 0.5). The reference is
//! `specular_reference::specular` with STRATA² samples per MC set; its noise is estimated from a second
//! run at STRATA/2 (σ(STRATA) ≈ |ref(STRATA) − ref(STRATA/2)| / √5, as the two are independent and the
//! half-strata one has twice the standard deviation). Errors per luminaire and subset are
//! `sets::errors` (NRMSE; mean rel over the lit items); the tables give their mean over luminaires, as
//! the bench does. VERBOSE=1 prints the items where variant 0 is off by more than 3×; BEST=k (default
//! 1, the library's DEFAULT) picks the variant of the luminance table. A synthetic Lambertian 0.6 m
//! panel is added as the first luminaire (its L̄ is exact: its errors are the LTC's own).
use glam::DVec3;
use polylight::bench::{glossy, sets};
use polylight::luminaire::Luminaire;
use polylight::photometry::Photometry;
use polylight::shading::cubature_ltc::{self, Variant};
use polylight::shading::ggx::{self, Material};
use polylight::shading::ltc::{self, LtcTable};
use polylight::shading::{COS_OUT_MIN, Query, cubature, cubature_adaptive, geometry, reference, specular_reference};
use std::f64::consts::PI;
use std::sync::Arc;

/// L(x) = I(−d)/(A·|cos θ_out|) of the polygon point x seen from p, and |cos θ_out|.
fn lum_at(q: &Query, x: DVec3) -> (f64, f64, f64) {
    let d = x - q.p;
    let r = d.length();
    if !(r > 0.0) {
        return (0.0, 0.0, 0.0);
    }
    let d = d / r;
    let i = q.lum.intensity_towards(-d);
    let c = d.dot(q.lum.nadir).abs().max(COS_OUT_MIN);
    (i / (q.lum.area_m2 * c), i, c)
}

fn subdivide(t: [DVec3; 3], levels: u32, out: &mut Vec<[DVec3; 3]>) {
    if levels == 0 {
        out.push(t);
        return;
    }
    let m01 = (t[0] + t[1]) * 0.5;
    let m12 = (t[1] + t[2]) * 0.5;
    let m20 = (t[2] + t[0]) * 0.5;
    for s in [[t[0], m01, m20], [m01, t[1], m12], [m20, m12, t[2]], [m01, m12, m20]] {
        subdivide(s, levels - 1, out);
    }
}

#[derive(Clone, Copy, PartialEq)]
enum TriLum {
    /// Eq. 10's corner mean Σ Lᵢ/3
    Eq10,
    /// Σ Iᵢ / (A Σ cᵢ) (dot-out / adaptive)
    DotOut,
}

/// Σ_T L̄_T·F_T·∫_T D dω × norm over the fan of the clipped polygon around `centre` (subdivided `sub`
/// times), in the view frame (t1, t2, n): the shared sum of [`fan_ltc`] and [`rp_fan`].
#[allow(clippy::too_many_arguments)]
fn fan_sum(q: &Query, centre: DVec3, minv: &glam::DMat3, norm: f64, (t1, t2): (DVec3, DVec3), vn: DVec3, mat: &Material, sub: u32, tl: TriLum, fres_per_tri: bool, f_rp: f64) -> f64 {
    let loc = |x: DVec3| {
        let d = x - q.p;
        DVec3::new(d.dot(t1), d.dot(t2), d.dot(q.n))
    };
    let mut tris = Vec::new();
    for t in geometry::fan(centre, &q.clipped, q.lum.nadir) {
        subdivide(t, sub, &mut tris);
    }
    let mut s = 0.0;
    for t in &tris {
        let ff = ltc::integrate_polygon(minv, &[loc(t[0]), loc(t[1]), loc(t[2])]);
        if !(ff > 0.0) {
            continue;
        }
        let c = [lum_at(q, t[0]), lum_at(q, t[1]), lum_at(q, t[2])];
        let l = match tl {
            TriLum::Eq10 => (c[0].0 + c[1].0 + c[2].0) / 3.0,
            TriLum::DotOut => {
                let cs = c[0].2 + c[1].2 + c[2].2;
                if cs > 0.0 { (c[0].1 + c[1].1 + c[2].1) / (q.lum.area_m2 * cs) } else { 0.0 }
            }
        };
        let f = if fres_per_tri {
            let w = ((t[0] + t[1] + t[2]) / 3.0 - q.p).normalize_or_zero();
            ggx::fresnel_schlick(mat.specular, vn.dot((vn + w).normalize_or_zero()).max(0.0))
        } else {
            f_rp
        };
        s += l * ff * f;
    }
    s * norm
}

/// Σ_T L̄_T · ∫_T D dω over the fan triangles (subdivided `sub` times), × norm × F; `fres_per_tri`:
/// Fresnel at the half vector of each triangle's centroid direction, else at the representative point.
fn fan_ltc(q: &Query, v: DVec3, mat: &Material, table: &LtcTable, sub: u32, tl: TriLum, fres_per_tri: bool) -> f64 {
    let Some((cos_v, t1, t2, _)) = cubature_ltc::setup(q, v) else { return 0.0 };
    let cell = table.lookup(cos_v, mat.roughness);
    let minv = cell.minv_mat();
    let vn = v.normalize();
    let f_rp = match cubature_ltc::representative(q, t1, t2, &cell) {
        Some((w, _)) => ggx::fresnel_schlick(mat.specular, vn.dot((vn + w).normalize_or_zero()).max(0.0)),
        None => mat.specular,
    };
    fan_sum(q, q.q, &minv, cell.norm, (t1, t2), vn, mat, sub, tl, fres_per_tri, f_rp)
}

/// The luminance in the mirror direction of v (when it meets the clipped polygon), else `fallback`.
fn mirror_lum(q: &Query, v: DVec3, fallback: f64) -> f64 {
    let vn = v.normalize();
    let r = q.n * (2.0 * q.n.dot(vn)) - vn;
    let lum = q.lum;
    let den = r.dot(lum.nadir);
    let t = if den != 0.0 { (lum.position - q.p).dot(lum.nadir) / den } else { -1.0 };
    if t > 0.0 && t.is_finite() {
        let x = q.p + r * t;
        if geometry::closest_point_convex(&q.clipped, lum.nadir, x).1 == geometry::Contact::Inside {
            return lum_at(q, x).0;
        }
    }
    fallback
}


/// The representative point x_rp of `cubature_ltc::representative` as a world point on the polygon.
fn rp_point(q: &Query, w: DVec3) -> Option<DVec3> {
    let lum = q.lum;
    let den = w.dot(lum.nadir);
    let t = if den != 0.0 { (lum.position - q.p).dot(lum.nadir) / den } else { -1.0 };
    if t > 0.0 && t.is_finite() { Some(q.p + w * t) } else { None }
}

/// Σ_T L̄_T·F_T·∫_T D over the fan around x_rp (subdivided `sub` times): L̄_T the corner mean
/// (Eq. 10) or ΣI/(AΣc); F_T at the triangle's centroid direction (`fres_per_tri`) or at x_rp.
fn rp_fan(q: &Query, v: DVec3, mat: &Material, table: &LtcTable, sub: u32, tl: TriLum, fres_per_tri: bool) -> f64 {
    let Some((cos_v, t1, t2, _)) = cubature_ltc::setup(q, v) else { return 0.0 };
    let cell = table.lookup(cos_v, mat.roughness);
    let minv = cell.minv_mat();
    let vn = v.normalize();
    let Some((w, _)) = cubature_ltc::representative(q, t1, t2, &cell) else { return 0.0 };
    let f_rp = ggx::fresnel_schlick(mat.specular, vn.dot((vn + w).normalize_or_zero()).max(0.0));
    let Some(xr) = rp_point(q, w) else { return 0.0 };
    fan_sum(q, xr, &minv, cell.norm, (t1, t2), vn, mat, sub, tl, fres_per_tri, f_rp)
}

/// mean(L·F) over k² fixed cosine-distributed directions of the LTC space mapped by M that meet the
/// clipped polygon, × norm × ∫_P D; no hit: L·F at x_rp.
fn lobe_samples(q: &Query, v: DVec3, mat: &Material, table: &LtcTable, k: usize) -> f64 {
    let pts: Vec<[f64; 2]> = (0..k * k).map(|c| [((c / k) as f64 + 0.5) / k as f64, ((c % k) as f64 + 0.5) / k as f64]).collect();
    lobe_points(q, v, mat, table, &pts, true)
}

/// n points of a Fibonacci spiral on the cosine disk: u0 = (i + ½)/n, φ = i·golden angle.
fn spiral(n: usize) -> Vec<[f64; 2]> {
    let g = 0.5 * (3.0 - 5f64.sqrt());
    (0..n).map(|i| [(i as f64 + 0.5) / n as f64, (i as f64 * g).fract()]).collect()
}

fn lobe_points(q: &Query, v: DVec3, mat: &Material, table: &LtcTable, pts: &[[f64; 2]], f_per_sample: bool) -> f64 {
    let Some((cos_v, t1, t2, local)) = cubature_ltc::setup(q, v) else { return 0.0 };
    let cell = table.lookup(cos_v, mat.roughness);
    let minv = cell.minv_mat();
    let ff = ltc::integrate_polygon(&minv, &local);
    if !(ff > 0.0) {
        return 0.0;
    }
    let m = minv.inverse();
    let vn = v.normalize();
    let fres = |w: DVec3| ggx::fresnel_schlick(mat.specular, vn.dot((vn + w).normalize_or_zero()).max(0.0));
    let (mut s, mut n) = (0.0, 0);
    let f_rp = match cubature_ltc::representative(q, t1, t2, &cell) {
        Some((w, _)) => fres(w),
        None => mat.specular,
    };
    for u in pts {
        {
            let (u0, u1) = (u[0], u[1]);
            let r = u0.sqrt();
            let ph = 2.0 * PI * u1;
            let wo = DVec3::new(r * ph.cos(), r * ph.sin(), (1.0 - u0).max(0.0).sqrt());
            let wl = m * wo;
            let w = (t1 * wl.x + t2 * wl.y + q.n * wl.z).normalize_or_zero();
            if !(w.dot(q.n) > 0.0) {
                continue;
            }
            let Some(x) = rp_point(q, w) else { continue };
            if geometry::closest_point_convex(&q.clipped, q.lum.nadir, x).1 != geometry::Contact::Inside {
                continue;
            }
            s += lum_at(q, x).0 * if f_per_sample { fres(w) } else { f_rp };
            n += 1;
        }
    }
    let lf = if n > 0 {
        s / n as f64
    } else {
        match cubature_ltc::representative(q, t1, t2, &cell) {
            Some((w, _)) => rp_point(q, w).map(|x| lum_at(q, x).0).unwrap_or(0.0) * fres(w),
            None => 0.0,
        }
    };
    lf * cell.norm * ff
}

type Spec = Box<dyn Fn(&Query, DVec3, &Material, &LtcTable) -> f64>;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let strata: usize = args.first().and_then(|s| s.parse().ok()).unwrap_or(64);
    let filter = args.get(1).cloned().unwrap_or_default();
    let verbose = std::env::var("VERBOSE").is_ok();
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let (mut phs, notes) = sets::load_photometries(&root);
    for n in notes {
        eprintln!("note: {n}");
    }
    if !root.join("../shared/photometry").is_dir() {
        eprintln!("note: ../shared/photometry not found: tests/data only");
    }
    phs.insert(0, ("lambertian-panel-0.6m".into(), Arc::new(Photometry::lambertian(1000.0, 0.6, 0.6))));
    if !filter.is_empty() {
        let fs: Vec<&str> = filter.split(',').collect();
        phs.retain(|(n, _)| fs.iter().any(|f| n.contains(f)));
    }
    let table = LtcTable::builtin();
    let old = |fr: bool, lr: bool| Variant { fresnel_at_rp: fr, luminance_at_rp: lr, lobe_samples: false, lobe_blend: false, diffuse: cubature_ltc::Diffuse::Cubature };
    let variants: Vec<(&str, Spec)> = vec![
        ("MEAN_LUMINANCE (L̄ cubature, F at rp; the old default)", Box::new(move |q, v, m, t| cubature_ltc::specular(q, v, m, t, old(true, false)))),
        ("DEFAULT (lobe-sampled L·F, 3², the library's)", Box::new(move |q, v, m, t| cubature_ltc::specular(q, v, m, t, cubature_ltc::DEFAULT))),
        ("DEFAULT with the cubature's L̄ (Diffuse::Cubature)", Box::new(move |q, v, m, t| cubature_ltc::specular(q, v, m, t, Variant { diffuse: cubature_ltc::Diffuse::Cubature, ..cubature_ltc::DEFAULT }))),
        ("lobe 3², fallback L̄", Box::new(move |q, v, m, t| cubature_ltc::specular(q, v, m, t, Variant { luminance_at_rp: false, lobe_blend: false, ..cubature_ltc::DEFAULT }))),
        ("lobe 3², fallback L(rp)", Box::new(move |q, v, m, t| cubature_ltc::specular(q, v, m, t, Variant { luminance_at_rp: true, lobe_blend: false, ..cubature_ltc::DEFAULT }))),
        ("split-sum Fresnel", Box::new(move |q, v, m, t| cubature_ltc::specular(q, v, m, t, old(false, false)))),
        ("L at rp", Box::new(move |q, v, m, t| cubature_ltc::specular(q, v, m, t, old(true, true)))),
        ("L in mirror dir", Box::new(move |q, v, m, t| {
            let (lbar, _) = cubature_ltc::mean_luminance(q);
            let l = mirror_lum(q, v, lbar);
            cubature_ltc::specular_with(q, v, m, t, l, old(true, false))
        })),
        ("Σ_T L̄_T·LTC(T), Eq10 L̄_T", Box::new(|q, v, m, t| fan_ltc(q, v, m, t, 0, TriLum::Eq10, false))),
        ("Σ_T L̄_T·LTC(T), ΣI/AΣc", Box::new(|q, v, m, t| fan_ltc(q, v, m, t, 0, TriLum::DotOut, false))),
        ("Σ_T, 1 subdiv, ΣI/AΣc", Box::new(|q, v, m, t| fan_ltc(q, v, m, t, 1, TriLum::DotOut, false))),
        ("Σ_T, 4 subdiv (limit)", Box::new(|q, v, m, t| fan_ltc(q, v, m, t, 4, TriLum::DotOut, false))),
        ("Σ_T, 4 subdiv, F per T", Box::new(|q, v, m, t| fan_ltc(q, v, m, t, 4, TriLum::DotOut, true))),
        ("rp fan, Eq10", Box::new(|q, v, m, t| rp_fan(q, v, m, t, 0, TriLum::Eq10, false))),
        ("rp fan, Eq10, F per T", Box::new(|q, v, m, t| rp_fan(q, v, m, t, 0, TriLum::Eq10, true))),
        ("rp fan, ΣI/AΣc, F per T", Box::new(|q, v, m, t| rp_fan(q, v, m, t, 0, TriLum::DotOut, true))),
        ("rp fan 1 subdiv, Eq10, F per T", Box::new(|q, v, m, t| rp_fan(q, v, m, t, 1, TriLum::Eq10, true))),
        ("lobe samples 2²", Box::new(|q, v, m, t| lobe_samples(q, v, m, t, 2))),
        ("lobe samples 3²", Box::new(|q, v, m, t| lobe_samples(q, v, m, t, 3))),
        ("lobe samples 4²", Box::new(|q, v, m, t| lobe_samples(q, v, m, t, 4))),
        ("lobe samples 8²", Box::new(|q, v, m, t| lobe_samples(q, v, m, t, 8))),
        ("lobe spiral 4", Box::new(|q, v, m, t| lobe_points(q, v, m, t, &spiral(4), true))),
        ("lobe spiral 5", Box::new(|q, v, m, t| lobe_points(q, v, m, t, &spiral(5), true))),
        ("lobe spiral 6", Box::new(|q, v, m, t| lobe_points(q, v, m, t, &spiral(6), true))),
        ("lobe spiral 8", Box::new(|q, v, m, t| lobe_points(q, v, m, t, &spiral(8), true))),
        ("lobe spiral 8, F at rp", Box::new(|q, v, m, t| lobe_points(q, v, m, t, &spiral(8), false))),
        ("lobe 3², rings staggered", Box::new(|q, v, m, t| {
            let pts: Vec<[f64; 2]> = (0..9).map(|c| [((c / 3) as f64 + 0.5) / 3.0, (((c % 3) as f64 + 0.5 + (c / 3) as f64 / 3.0) / 3.0).fract()]).collect();
            lobe_points(q, v, m, t, &pts, true)
        })),
        ("lobe spiral 12", Box::new(|q, v, m, t| lobe_points(q, v, m, t, &spiral(12), true))),
    ];
    let nv = variants.len();
    // per luminaire: items, reference spec, half-strata reference, variants' spec, E ref, E cub, E adaptive
    let nr = glossy::ROUGHNESS.len();
    let nw = glossy::VIEW_NAMES.len();
    // errs[variant][(r, v) or overall] = Vec over luminaires of (nrmse, mean_rel)
    let mut spec_errs: Vec<Vec<Vec<(f64, f64)>>> = vec![vec![Vec::new(); nr * nw + 1]; nv];
    let tot_names = [
        "`cubature` ρE/π (diffuse only)",
        "`cubature-adaptive` ρE/π (diffuse only)",
        "`cubature` ρE/π + variant 0 (the old `cubature+ltc`)",
        "`cubature` ρE/π + variant 2",
        "`cubature-adaptive` ρE/π + variant BEST",
        "`cubature_ltc::luminance` (`cubature+ltc` now)",
    ];
    let mut tot_errs: Vec<Vec<Vec<(f64, f64)>>> = vec![vec![Vec::new(); nr * nw + 1]; tot_names.len()];
    let mut noise: Vec<f64> = Vec::new();
    let best = std::env::var("BEST").ok().and_then(|s| s.parse::<usize>().ok()).unwrap_or(1);
    let t0 = std::time::Instant::now();
    for (name, ph) in &phs {
        let lum: Luminaire = sets::posed(ph);
        let pts = sets::near_field_set(&lum, 12, 0x676c_6f73);
        let items = glossy::items(&lum, &pts, false);
        let mut rs = Vec::new();
        let mut rh = Vec::new();
        let mut vs: Vec<Vec<f64>> = vec![Vec::new(); nv];
        let mut tots: Vec<Vec<f64>> = vec![Vec::new(); tot_names.len()];
        let mut rt = Vec::new();
        for it in &items {
            let mat = it.material();
            let Some(q) = Query::new(&lum, it.p, it.n) else {
                rs.push(0.0);
                rh.push(0.0);
                for v in vs.iter_mut() {
                    v.push(0.0);
                }
                for v in tots.iter_mut() {
                    v.push(0.0);
                }
                rt.push(0.0);
                continue;
            };
            let v = it.eye - it.p;
            let sr = specular_reference::specular(&q, v, &mat, strata);
            rs.push(sr);
            rh.push(specular_reference::specular(&q, v, &mat, strata / 2));
            let mut s_all = Vec::new();
            for (k, (_, f)) in variants.iter().enumerate() {
                let s = f(&q, v, &mat, table);
                vs[k].push(s);
                s_all.push(s);
            }
            let e_ref = reference::eval(&q);
            let e_cub = cubature::eval(&q, cubature::Weighting::Eq10);
            let e_ad = cubature_adaptive::eval(&q, cubature_adaptive::DEFAULT_LEVELS);
            let rho = mat.albedo;
            rt.push(rho * e_ref / PI + sr);
            let t = [rho * e_cub / PI, rho * e_ad / PI, rho * e_cub / PI + s_all[0], rho * e_cub / PI + s_all[2], rho * e_ad / PI + s_all[best], cubature_ltc::luminance(&q, v, &mat, table)];
            for (k, x) in t.iter().enumerate() {
                tots[k].push(*x);
            }
            if verbose && sr > 0.0 && (s_all[0] - sr).abs() > 3.0 * sr && rt.last().unwrap() * 0.02 < (s_all[0] - sr).abs() {
                let (lbar, _) = cubature_ltc::mean_luminance(&q);
                println!(
                    "  {name} r {} view {}: ref {sr:.4e} default {:.4e} best {:.4e} lbar {lbar:.3e} |p-c| {:.3} n·nadir {:.2} clipped {}",
                    glossy::ROUGHNESS[it.rough],
                    glossy::VIEW_NAMES[it.view],
                    s_all[0],
                    s_all[best],
                    sets::closest_on_polygon(&lum, it.p).1,
                    it.n.dot(lum.nadir),
                    q.clipped.len()
                );
            }
        }
        noise.push(sets::errors(&rh, &rs).nrmse / 5f64.sqrt());
        let sel = |r: Option<usize>, w: Option<usize>| -> Vec<usize> { (0..items.len()).filter(|&k| r.is_none_or(|r| items[k].rough == r) && w.is_none_or(|w| items[k].view == w)).collect() };
        let pick = |v: &[f64], idx: &[usize]| idx.iter().map(|&k| v[k]).collect::<Vec<f64>>();
        let mut groups: Vec<Vec<usize>> = Vec::new();
        for r in 0..nr {
            for w in 0..nw {
                groups.push(sel(Some(r), Some(w)));
            }
        }
        groups.push(sel(None, None));
        for (g, idx) in groups.iter().enumerate() {
            let r = pick(&rs, idx);
            if r.iter().all(|x| *x <= 0.0) {
                continue;
            }
            for k in 0..nv {
                let e = sets::errors(&pick(&vs[k], idx), &r);
                spec_errs[k][g].push((e.nrmse, e.mean_rel));
            }
            let r = pick(&rt, idx);
            for k in 0..tot_names.len() {
                let e = sets::errors(&pick(&tots[k], idx), &r);
                tot_errs[k][g].push((e.nrmse, e.mean_rel));
            }
        }
        eprintln!(
            "{name}: {} items, spec NRMSE variant 0 {:.3} BEST {:.3}, ref noise {:.4} ({:.0} s)",
            items.len(),
            spec_errs[0][nr * nw].last().map(|x| x.0).unwrap_or(0.0),
            spec_errs[best][nr * nw].last().map(|x| x.0).unwrap_or(0.0),
            noise.last().unwrap(),
            t0.elapsed().as_secs_f64()
        );
    }
    let mean = |v: &[(f64, f64)]| -> (f64, f64) {
        let n = v.len().max(1) as f64;
        (v.iter().map(|x| x.0).sum::<f64>() / n, v.iter().map(|x| x.1).sum::<f64>() / n)
    };
    println!("{} luminaires, reference {strata}² samples per set, estimated reference noise NRMSE (mean over luminaires) {:.4}, max {:.4}", phs.len(), noise.iter().sum::<f64>() / noise.len().max(1) as f64, noise.iter().cloned().fold(0.0, f64::max));
    println!("\nSpecular term alone, overall (mean over luminaires of NRMSE / mean rel):\n");
    println!("| variant | NRMSE | mean rel |\n|---|---|---|");
    for (k, (n, _)) in variants.iter().enumerate() {
        let (a, b) = mean(&spec_errs[k][nr * nw]);
        println!("| {k}: {n} | {a:.4} | {b:.4} |");
    }
    println!("\nSpecular term NRMSE by roughness × view:\n");
    let mut hdr = "| variant |".to_string();
    let mut sep = "|---|".to_string();
    for r in 0..nr {
        for w in 0..nw {
            hdr += &format!(" {} {} |", glossy::ROUGHNESS[r], glossy::VIEW_NAMES[w]);
            sep += "---|";
        }
    }
    println!("{hdr}\n{sep}");
    for (k, _) in variants.iter().enumerate() {
        let mut row = format!("| {k} |");
        for g in 0..nr * nw {
            row += &format!(" {:.3} |", mean(&spec_errs[k][g]).0);
        }
        println!("{row}");
    }
    println!("\nLuminance (albedo 0.5 + specular) against ρE_ref/π + specular-reference, best = variant {best}:\n");
    println!("| estimate | NRMSE | mean rel |\n|---|---|---|");
    for (k, n) in tot_names.iter().enumerate() {
        let (a, b) = mean(&tot_errs[k][nr * nw]);
        println!("| {n} | {a:.4} | {b:.4} |");
    }
    println!("\nLuminance NRMSE by roughness × view:\n");
    println!("{hdr}\n{sep}");
    for (k, n) in tot_names.iter().enumerate() {
        let mut row = format!("| {n} |");
        for g in 0..nr * nw {
            row += &format!(" {:.3} |", mean(&tot_errs[k][g]).0);
        }
        println!("{row}");
    }
}
