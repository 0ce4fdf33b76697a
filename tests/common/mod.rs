//! Helpers shared by the shading tests: synthetic luminaires and the list of real files.
#![allow(dead_code)]
use glam::DVec3;
use polylight::luminaire::Luminaire;
use polylight::photometry::{OpeningShape, Photometry};
use std::path::PathBuf;
use std::sync::Arc;

/// A Lambertian luminaire I = i0·cos γ (downward only), l × w m, at `pos`, nadir −Z, c0 +X.
pub fn lambert_lum(i0: f64, l: f64, w: f64, pos: DVec3) -> Luminaire {
    Luminaire::new(Arc::new(Photometry::lambertian(i0, l, w)), pos, DVec3::NEG_Z, DVec3::X, None, 16).unwrap()
}

/// A photometry from a rotationally symmetric profile I(γ) sampled every `step` degrees over [0, 180].
pub fn profile(f: impl Fn(f64) -> f64, step: f64, l: f64, w: f64) -> Photometry {
    let n = (180.0 / step).round() as usize;
    let g: Vec<f64> = (0..=n).map(|k| k as f64 * step).collect();
    let cd = g.iter().map(|&x| f(x).max(0.0)).collect();
    Photometry::from_grid(vec![0.0], g, cd, l, w).unwrap()
}

/// A photometry from I(C, γ) on a C step of `cstep` and a γ step of `gstep` degrees.
pub fn grid(f: impl Fn(f64, f64) -> f64, cstep: f64, gstep: f64, l: f64, w: f64) -> Photometry {
    let nc = (360.0 / cstep).round() as usize;
    let ng = (180.0 / gstep).round() as usize;
    let c: Vec<f64> = (0..nc).map(|k| k as f64 * cstep).collect();
    let g: Vec<f64> = (0..=ng).map(|k| k as f64 * gstep).collect();
    let mut cd = Vec::new();
    for &ci in &c {
        for &gi in &g {
            cd.push(f(ci, gi).max(0.0));
        }
    }
    Photometry::from_grid(c, g, cd, l, w).unwrap()
}

pub fn circular(mut p: Photometry) -> Photometry {
    p.opening.shape = OpeningShape::Circle;
    p.opening.width_m = p.opening.length_m;
    p
}

/// Synthetic photometries with the shapes real files have: (name, photometry).
pub fn synthetic() -> Vec<(String, Photometry)> {
    let cosd = |g: f64| g.to_radians().cos();
    vec![
        ("lambert".into(), Photometry::lambertian(1000.0, 0.6, 0.6)),
        ("lambert-two-sided".into(), profile(|g| 800.0 * cosd(g).abs(), 1.0, 1.2, 0.2)),
        ("spot-cos50".into(), circular(profile(|g| 5000.0 * cosd(g).max(0.0).powi(50), 0.5, 0.1, 0.1))),
        ("uplight-wide".into(), profile(|g| 300.0 + 200.0 * cosd(g), 5.0, 0.3, 0.3)),
        ("batwing".into(), grid(|c, g| {
            let s = g.to_radians().sin();
            if g <= 90.0 { 500.0 * (0.3 + s * s * (1.0 + 0.5 * c.to_radians().cos())) * cosd(g).max(0.0).sqrt() } else { 0.0 }
        }, 15.0, 5.0, 1.2, 0.3)),
        ("cutoff-step".into(), profile(|g| if g < 30.0 { 2000.0 } else { 0.0 }, 2.5, 0.2, 0.05)),
    ]
}

/// Every real photometric file: tests/data and ../shared/photometry (when present; a note otherwise).
pub fn real_files() -> Vec<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    for dir in [root.join("tests/data"), root.join("../shared/photometry")] {
        match std::fs::read_dir(&dir) {
            Ok(rd) => {
                let mut v: Vec<PathBuf> = rd
                    .filter_map(|e| e.ok().map(|e| e.path()))
                    .filter(|p| {
                        let e = p.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
                        e == "ldt" || e == "ies"
                    })
                    .collect();
                v.sort();
                out.extend(v);
            }
            Err(_) => eprintln!("NOTE: {} is absent; its files are not tested", dir.display()),
        }
    }
    out
}

pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// A deterministic pseudo-random sequence in [0, 1) (xorshift64, Marsaglia 2003) from `seed` (≠ 0).
pub fn xorshift(seed: u64) -> impl FnMut() -> f64 {
    let mut x = seed;
    move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// SplitMix64 (Steele, Lea, Flood 2014): a small, fast, deterministic generator for the mutation
/// tests (tests/fuzz_*.rs).
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in 0..n (0 for n = 0).
    pub fn below(&mut self, n: usize) -> usize {
        if n == 0 { 0 } else { (self.next() % n as u64) as usize }
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}
