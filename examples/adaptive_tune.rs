//! Variant study for `cubature-adaptive` (issue 6, item 4): per variant the mean near-field NRMSE
//! over the luminaires relative to `cubature`'s (as the bench's table: mean of NRMSEs / mean of
//! cubature's), the median per-luminaire CPU time relative to `cubature`'s (timed interleaved in this
//! process, min over rounds, each pass including the query set-up as the bench's does), the mean
//! profile lookups per evaluation, and the worst work-plane Eavg error.
//! The near-field set and the work-plane grid are the bench's (100 points, seed 0x6e65_6172; 9 × 9).
//! References are cached in /tmp/adaptive_tune_refs.txt.
//! cargo run --release --example adaptive_tune [filter]
use glam::DVec3;
use polylight::bench::{run, sets};
use polylight::luminaire::Luminaire;
use polylight::shading::{self, COS_OUT_MIN, Method, Query, cubature, cubature_adaptive, geometry};
use std::time::Instant;

#[derive(Clone, Copy, Debug)]
enum W {
    /// mean of L
    Mean,
    /// Σ I / (A Σ c)
    CosOut,
    /// Σ L k / Σ k
    CosIn,
}

#[derive(Clone, Copy, Debug)]
enum Split {
    None,
    /// Greedy bisection of the longest angular edge of the triangle with the largest indicator,
    /// while it exceeds tol·E₀ and at most `budget` extra lookups (absolute + per fan triangle).
    Bisect { contrast: f64, tol: f64, span: f64, budget_abs: u32, budget_per: f64, share: bool },
    /// Greedy split in four of the triangle with the largest indicator.
    Quad { contrast: f64, tol: f64, span: f64, budget_abs: u32, budget_per: f64 },
}

#[derive(Clone, Copy)]
struct Node {
    x: DVec3,
    u: DVec3,
    l: f64,
    c: f64,
    k: f64,
}

struct Tri {
    v: [usize; 3],
    est: f64,
    ind: f64,
}

struct Ev<'a> {
    q: &'a Query<'a>,
    a_inv: f64,
    nodes: Vec<Node>,
    lookups: u32,
    w: W,
}

impl Ev<'_> {
    fn node(&mut self, x: DVec3) -> usize {
        let v = x - self.q.p;
        let r = v.length();
        let n = if r > 0.0 {
            let d = v / r;
            self.lookups += 1;
            let i = self.q.lum.intensity_towards(-d);
            let c = d.dot(self.q.lum.nadir).abs().max(COS_OUT_MIN);
            Node { x, u: d, l: i * self.a_inv / c, c, k: self.q.n.dot(d).max(0.0) }
        } else {
            Node { x, u: DVec3::ZERO, l: 0.0, c: 0.0, k: 0.0 }
        };
        self.nodes.push(n);
        self.nodes.len() - 1
    }
    fn lbar(&self, v: [usize; 3]) -> f64 {
        let n = [self.nodes[v[0]], self.nodes[v[1]], self.nodes[v[2]]];
        match self.w {
            W::Mean => (n[0].l + n[1].l + n[2].l) / 3.0,
            W::CosOut => {
                let s = n[0].c + n[1].c + n[2].c;
                if s > 0.0 { (n[0].l * n[0].c + n[1].l * n[1].c + n[2].l * n[2].c) / s } else { 0.0 }
            }
            W::CosIn => {
                let s = n[0].k + n[1].k + n[2].k;
                if s > 0.0 { (n[0].l * n[0].k + n[1].l * n[1].k + n[2].l * n[2].k) / s } else { (n[0].l + n[1].l + n[2].l) / 3.0 }
            }
        }
    }
    fn psa(&self, v: [usize; 3]) -> f64 {
        let x = [self.nodes[v[0]].x - self.q.p, self.nodes[v[1]].x - self.q.p, self.nodes[v[2]].x - self.q.p];
        geometry::projected_solid_angle(&x, self.q.n)
    }
    fn tri(&self, v: [usize; 3], contrast: f64, span: f64) -> Tri {
        let p = self.psa(v);
        let lb = self.lbar(v);
        let est = lb * p;
        let n = [self.nodes[v[0]], self.nodes[v[1]], self.nodes[v[2]]];
        let lmax = n[0].l.max(n[1].l).max(n[2].l);
        let lmin = n[0].l.min(n[1].l).min(n[2].l);
        let mut ind = if lmax - lmin > contrast * lmax { (lmax - lmin) * p } else { 0.0 };
        if span > 0.0 {
            let ch = (n[0].u - n[1].u).length().max((n[1].u - n[2].u).length()).max((n[2].u - n[0].u).length());
            if ch > span {
                ind = ind.max(est);
            }
        }
        Tri { v, est, ind }
    }
    fn mid(&self, a: usize, b: usize) -> DVec3 {
        let (xa, xb) = (self.nodes[a].x, self.nodes[b].x);
        let (ra, rb) = ((xa - self.q.p).length(), (xb - self.q.p).length());
        let s = ra + rb;
        let t = if s > 0.0 { ra / s } else { 0.5 };
        xa + (xb - xa) * t
    }
}

fn eval(q: &Query, w: W, split: Split) -> (f64, u32) {
    if q.clipped.is_empty() {
        return (0.0, 0);
    }
    let mut ev = Ev { q, a_inv: 1.0 / q.lum.area_m2, nodes: Vec::with_capacity(32), lookups: 0, w };
    let iq = ev.node(q.q);
    let first = ev.nodes.len();
    for x in &q.clipped {
        ev.node(*x);
    }
    let m = q.clipped.len();
    let (contrast, span) = match split {
        Split::None => (1.0, 0.0),
        Split::Bisect { contrast, span, .. } | Split::Quad { contrast, span, .. } => (contrast, span),
    };
    let mut tris: Vec<Tri> = Vec::with_capacity(32);
    for t in geometry::fan(q.q, &q.clipped, q.lum.nadir) {
        // indices of the fan's corners
        let i1 = (0..m).find(|&i| q.clipped[i] == t[1]).unwrap() + first;
        let i2 = (0..m).find(|&i| q.clipped[i] == t[2]).unwrap() + first;
        tris.push(ev.tri([iq, i1, i2], contrast, span));
    }
    let e0: f64 = tris.iter().map(|t| t.est).sum();
    match split {
        Split::None => {}
        Split::Bisect { tol, budget_abs, budget_per, share, .. } => {
            let budget = budget_abs + (budget_per * tris.len() as f64).ceil() as u32;
            let lim = ev.lookups + budget;
            let abs_tol = tol * e0;
            let mut cache: Vec<(usize, usize, usize)> = Vec::new();
            while ev.lookups < lim {
                let (bi, bt) = tris.iter().enumerate().fold((0, -1.0), |acc, (i, t)| if t.ind > acc.1 { (i, t.ind) } else { acc });
                if !(bt > abs_tol) {
                    break;
                }
                let v = tris[bi].v;
                let u = [ev.nodes[v[0]].u, ev.nodes[v[1]].u, ev.nodes[v[2]].u];
                let ch = [(u[0] - u[1]).length(), (u[1] - u[2]).length(), (u[2] - u[0]).length()];
                let k = if ch[0] >= ch[1] && ch[0] >= ch[2] { 0 } else if ch[1] >= ch[2] { 1 } else { 2 };
                let (a, b, c) = (v[k], v[(k + 1) % 3], v[(k + 2) % 3]);
                let mi = match cache.iter().find(|e| (e.0 == a && e.1 == b) || (e.0 == b && e.1 == a)) {
                    Some(e) => e.2,
                    None => {
                        let x = ev.mid(a, b);
                        let mi = ev.node(x);
                        if share {
                            cache.push((a, b, mi));
                        }
                        mi
                    }
                };
                tris[bi] = ev.tri([a, mi, c], contrast, span);
                let t2 = ev.tri([mi, b, c], contrast, span);
                tris.push(t2);
            }
        }
        Split::Quad { tol, budget_abs, budget_per, .. } => {
            let budget = budget_abs + (budget_per * tris.len() as f64).ceil() as u32;
            let lim = ev.lookups + budget;
            let abs_tol = tol * e0;
            let mut cache: Vec<(usize, usize, usize)> = Vec::new();
            while ev.lookups < lim {
                let (bi, bt) = tris.iter().enumerate().fold((0, -1.0), |acc, (i, t)| if t.ind > acc.1 { (i, t.ind) } else { acc });
                if !(bt > abs_tol) {
                    break;
                }
                let v = tris[bi].v;
                let mut mids = [0usize; 3];
                for k in 0..3 {
                    let (a, b) = (v[k], v[(k + 1) % 3]);
                    mids[k] = match cache.iter().find(|e| (e.0 == a && e.1 == b) || (e.0 == b && e.1 == a)) {
                        Some(e) => e.2,
                        None => {
                            let x = ev.mid(a, b);
                            let mi = ev.node(x);
                            cache.push((a, b, mi));
                            mi
                        }
                    };
                }
                let [m01, m12, m20] = mids;
                tris[bi] = ev.tri([v[0], m01, m20], contrast, span);
                for t in [[m01, v[1], m12], [m20, m12, v[2]], [m01, m12, m20]] {
                    let t = ev.tri(t, contrast, span);
                    tris.push(t);
                }
            }
        }
    }
    (tris.iter().map(|t| t.est).sum(), ev.lookups)
}

type F = Box<dyn Fn(&Query) -> (f64, u32)>;

fn variants() -> Vec<(String, F)> {
    let mut v: Vec<(String, F)> = Vec::new();
    v.push(("cubature".into(), Box::new(|q| (cubature::eval(q, cubature::Weighting::Eq10), 0))));
    for l in [0, 1, 2, 3, 4] {
        v.push((format!("lib:{l}"), Box::new(move |q| cubature_adaptive::eval_with(q, l))));
        for md in [cubature_adaptive::Model::Luminance, cubature_adaptive::Model::Linear, cubature_adaptive::Model::LinearExact] {
            let floors: Vec<f64> = std::env::var("FLOORS").ok().map(|f| f.split(',').map(|x| x.parse().unwrap()).collect()).unwrap_or(vec![cubature_adaptive::LINEAR_MIN_COS]);
            for fl in floors {
                v.push((format!("{md:?}:{l} f{fl}"), Box::new(move |q| cubature_adaptive::eval_model(q, l, cubature_adaptive::SPLIT_CONTRAST, cubature_adaptive::SPLIT_REL_TOL, cubature_adaptive::SPLIT_SPAN, md, fl))));
            }
        }
    }
    for w in [W::Mean, W::CosOut, W::CosIn] {
        v.push((format!("x0 {w:?}"), Box::new(move |q| eval(q, w, Split::None))));
    }
    for (bp, tol, sp) in [(1.0, 0.03, 0.35), (2.0, 0.03, 0.35), (3.0, 0.01, 0.35), (1.0, 0.01, 0.35), (2.0, 0.01, 0.0)] {
        let s = Split::Bisect { contrast: 0.3, tol, span: sp, budget_abs: 0, budget_per: bp, share: true };
        v.push((format!("bis b{bp} t{tol} s{sp}"), Box::new(move |q| eval(q, W::CosOut, s))));
    }
    for (bp, tol, sp) in [(3.0, 0.03, 0.35), (6.0, 0.03, 0.35)] {
        let s = Split::Quad { contrast: 0.3, tol, span: sp, budget_abs: 0, budget_per: bp };
        v.push((format!("quad b{bp} t{tol} s{sp}"), Box::new(move |q| eval(q, W::CosOut, s))));
    }
    let grid: Vec<(f64, f64, f64, f64, f64)> = match std::env::var("GRID") {
        Ok(g) => g.split(';').map(|t| { let x: Vec<f64> = t.split(',').map(|y| y.parse().unwrap()).collect(); (x[0], x[1], x[2], x[3], x[4]) }).collect(),
        Err(_) => vec![(1.0, 0.03, 0.35, 0.3, 0.0)],
    };
    for (bp, tol, sp, con, ba) in grid {
        let f = Fp { contrast: con, tol, span: sp, budget_abs: ba as u32, budget_per: bp, edge: 1, share: true };
        v.push((format!("fast b{bp}+{ba} t{tol} s{sp} c{con}"), Box::new(move |q| fast(q, &f))));
    }
    for (bp, mode) in [(0.0, 1u8), (0.0, 0), (1.0, 1), (1.0, 0), (2.0, 0)] {
        let f = Fp { contrast: 0.3, tol: 0.03, span: 0.35, budget_abs: 0, budget_per: bp, edge: 1, share: true };
        v.push((format!("blend b{bp} m{mode}"), Box::new(move |q| fastb(q, &f, mode))));
    }
    for bp in [0.0, 0.5, 0.75, 1.0, 2.0] {
        let f = Fp { contrast: 0.3, tol: 0.03, span: 0.35, budget_abs: 0, budget_per: bp, edge: 1, share: true };
        v.push((format!("blendc b{bp}"), Box::new(move |q| fastc(q, &f))));
    }
    v
}

struct Data {
    name: String,
    lum: Luminaire,
    near: Vec<(DVec3, DVec3)>,
    nref: Vec<f64>,
    wl: Luminaire,
    wp: Vec<(DVec3, DVec3)>,
    wref: Vec<f64>,
    /// the bench's light-plane set (LP=1 only) and its references
    lp: Vec<(DVec3, DVec3)>,
    lpref: Vec<f64>,
}

fn load() -> Vec<Data> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let (phs, notes) = sets::load_photometries(root);
    for n in notes {
        eprintln!("note: {n}");
    }
    let cache_path = "/tmp/adaptive_tune_refs.txt";
    let cached: std::collections::HashMap<String, (Vec<f64>, Vec<f64>)> = std::fs::read_to_string(cache_path)
        .ok()
        .map(|s| {
            s.lines()
                .filter_map(|l| {
                    let mut it = l.split('\t');
                    let name = it.next()?.to_string();
                    let a: Vec<f64> = it.next()?.split(' ').filter_map(|x| x.parse().ok()).collect();
                    let b: Vec<f64> = it.next()?.split(' ').filter_map(|x| x.parse().ok()).collect();
                    Some((name, (a, b)))
                })
                .collect()
        })
        .unwrap_or_default();
    let mut out = Vec::new();
    let mut lines = String::new();
    for (name, ph) in &phs {
        let lum = sets::posed(ph);
        let near = sets::near_field_set(&lum, 100, 0x6e65_6172);
        let (wl, wp) = run::work_plane(ph, 9);
        let (nref, wref) = match cached.get(name) {
            Some((a, b)) if a.len() == near.len() && b.len() == wp.len() => (a.clone(), b.clone()),
            _ => {
                eprintln!("reference {name}");
                (
                    near.iter().map(|(p, n)| shading::illuminance(Method::Reference, &lum, *p, *n)).collect(),
                    wp.iter().map(|(p, n)| shading::illuminance(Method::Reference, &wl, *p, *n)).collect(),
                )
            }
        };
        let j = |v: &[f64]| v.iter().map(|x| format!("{x:e}")).collect::<Vec<_>>().join(" ");
        lines += &format!("{name}\t{}\t{}\n", j(&nref), j(&wref));
        let lp = if std::env::var("LP").is_ok() { sets::light_plane_set(&lum) } else { Vec::new() };
        let lpref = lp.iter().map(|(p, n)| shading::illuminance(Method::Reference, &lum, *p, *n)).collect();
        out.push(Data { name: name.clone(), lum, near, nref, wl, wp, wref, lp, lpref });
    }
    let _ = std::fs::write(cache_path, lines);
    out
}

fn pass(f: &F, lum: &Luminaire, pts: &[(DVec3, DVec3)]) -> (Vec<f64>, u64) {
    let mut look = 0u64;
    let v = pts
        .iter()
        .map(|(p, n)| match Query::new(lum, *p, *n) {
            Some(q) => {
                let (e, l) = f(&q);
                look += l as u64;
                shading::sanitize(e)
            }
            None => 0.0,
        })
        .collect();
    (v, look)
}

fn main() {
    let filter = std::env::args().nth(1).unwrap_or_default();
    let rounds: usize = std::env::var("ROUNDS").ok().and_then(|s| s.parse().ok()).unwrap_or(5);
    let verbose = std::env::var("VERBOSE").is_ok();
    let data = load();
    if let Ok(name) = std::env::var("MCCHECK") {
        for d in data.iter().filter(|d| d.name.contains(&name)) {
            let r: f64 = d.wref.iter().sum();
            let mc: f64 = d.wp.iter().map(|(p, n)| shading::illuminance(Method::Mc { samples: 1 << 18 }, &d.wl, *p, *n)).sum();
            let ad: f64 = d.wp.iter().map(|(p, n)| Query::new(&d.wl, *p, *n).map_or(0.0, |q| cubature_adaptive::eval(&q, 12))).sum();
            let pt: f64 = d.wp.iter().map(|(p, n)| shading::illuminance(Method::Point, &d.wl, *p, *n)).sum();
            println!("{}: polygon {:?} area {:.4}; sum E ref {r:.4} mc {mc:.4} ({:+.3}%) adaptive:12 {ad:.4} ({:+.3}%) point {pt:.4} ({:+.3}%)", d.name, d.lum.polygon.len(), d.lum.area_m2, 100.0 * (mc / r - 1.0), 100.0 * (ad / r - 1.0), 100.0 * (pt / r - 1.0));
        }
        return;
    }
    if std::env::var("PROFILE").is_ok() {
        for d in data.iter().step_by(7) {
            print!("{:40.40} ", d.name);
            profile_costs(&d.lum, &d.near);
        }
        return;
    }
    let vs: Vec<(String, F)> = variants().into_iter().enumerate().filter(|(i, (n, _))| *i == 0 || n.contains(&filter)).map(|(_, v)| v).collect();
    let nv = vs.len();
    // per variant: per luminaire nrmse, time, lookups, eavg error
    let mut nr = vec![vec![0.0; data.len()]; nv];
    let mut tm = vec![vec![f64::INFINITY; data.len()]; nv];
    let mut lk = vec![0.0; nv];
    let mut wmax = vec![(0.0f64, String::new()); nv];
    let mut wmiss = vec![0usize; nv];
    let mut lpn = vec![0.0; nv];
    for (li, d) in data.iter().enumerate() {
        for (vi, (_, f)) in vs.iter().enumerate() {
            let (v, l) = pass(f, &d.lum, &d.near);
            nr[vi][li] = sets::errors(&v, &d.nref).nrmse;
            if !d.lp.is_empty() {
                let (v, _) = pass(f, &d.lum, &d.lp);
                lpn[vi] += sets::errors(&v, &d.lpref).nrmse / data.len() as f64;
            }
            lk[vi] += l as f64 / d.near.len() as f64 / data.len() as f64;
            let (w, _) = pass(f, &d.wl, &d.wp);
            let (a, r) = (w.iter().sum::<f64>(), d.wref.iter().sum::<f64>());
            let e = if r > 0.0 { (a - r).abs() / r } else { 0.0 };
            if e > 0.01 {
                wmiss[vi] += 1;
                if verbose { eprintln!("Eavg miss {} {}: {:.2}%", vs[vi].0, d.name, 100.0 * e); }
            }
            if e > wmax[vi].0 {
                wmax[vi] = (e, d.name.clone());
            }
        }
        for _ in 0..rounds {
            for (vi, (_, f)) in vs.iter().enumerate() {
                let t0 = Instant::now();
                let mut reps = 0;
                while t0.elapsed().as_secs_f64() < 2e-3 {
                    std::hint::black_box(pass(f, &d.lum, &d.near));
                    reps += 1;
                }
                tm[vi][li] = tm[vi][li].min(t0.elapsed().as_secs_f64() / reps as f64);
            }
        }
    }
    if verbose {
        print!("{:48}", "luminaire");
        for (n, _) in &vs {
            print!(" {:>10.10}", n);
        }
        println!();
        for (li, d) in data.iter().enumerate() {
            print!("{:48.48}", d.name);
            for vi in 0..nv {
                print!(" {:10.4}", nr[vi][li]);
            }
            println!();
        }
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let median = |mut v: Vec<f64>| {
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        v[v.len() / 2]
    };
    println!("{:32} {:>9} {:>9} {:>9} {:>9} {:>8} {:>6} {:>10}  worst Eavg", "variant", "NRMSE×", "medNR×", "time×", "lookups", "meanNR", "miss", "lightplane");
    for vi in 0..nv {
        let ratio = mean(&nr[vi]) / mean(&nr[0]);
        let med = median((0..data.len()).filter(|&l| nr[0][l] > 0.0).map(|l| nr[vi][l] / nr[0][l]).collect());
        let t = median((0..data.len()).map(|l| tm[vi][l] / tm[0][l]).collect());
        println!(
            "{:32} {:9.3} {:9.3} {:9.2} {:9.1} {:8.4} {:6} {:10.4}  {:.2}% {}",
            vs[vi].0,
            ratio,
            med,
            t,
            lk[vi],
            mean(&nr[vi]),
            wmiss[vi],
            lpn[vi],
            100.0 * wmax[vi].0,
            wmax[vi].1
        );
    }
}

/// Unit costs (ns): query set-up, one profile lookup, one projected solid angle of a triangle, one solid angle.
pub fn profile_costs(lum: &Luminaire, pts: &[(DVec3, DVec3)]) {
    let reps = 200;
    let t0 = Instant::now();
    let mut s = 0.0;
    for _ in 0..reps {
        for (p, n) in pts {
            if let Some(q) = Query::new(lum, *p, *n) {
                s += q.q.x;
            }
        }
    }
    let tq = t0.elapsed().as_secs_f64() / (reps * pts.len()) as f64 * 1e9;
    let qs: Vec<Query> = pts.iter().filter_map(|(p, n)| Query::new(lum, *p, *n)).filter(|q| !q.clipped.is_empty()).collect();
    let t0 = Instant::now();
    for _ in 0..reps {
        for q in &qs {
            s += q.lum.intensity_towards((q.p - q.clipped[0]).normalize());
        }
    }
    let tl = t0.elapsed().as_secs_f64() / (reps * qs.len()) as f64 * 1e9;
    let t0 = Instant::now();
    for _ in 0..reps {
        for q in &qs {
            let v = [q.q - q.p, q.clipped[0] - q.p, q.clipped[1] - q.p];
            s += geometry::projected_solid_angle(&v, q.n);
        }
    }
    let tp = t0.elapsed().as_secs_f64() / (reps * qs.len()) as f64 * 1e9;
    let t0 = Instant::now();
    for _ in 0..reps {
        for q in &qs {
            s += geometry::solid_angle(q.q - q.p, q.clipped[0] - q.p, q.clipped[1] - q.p);
        }
    }
    let ts = t0.elapsed().as_secs_f64() / (reps * qs.len()) as f64 * 1e9;
    let t0 = Instant::now();
    for _ in 0..reps {
        for q in &qs {
            s += cubature::eval(q, cubature::Weighting::Eq10);
        }
    }
    let tc = t0.elapsed().as_secs_f64() / (reps * qs.len()) as f64 * 1e9;
    println!("ns: query {tq:.0}, lookup {tl:.0}, psa {tp:.0}, solid angle {ts:.0}, cubature w/o query {tc:.0} ({})", s > 0.0);
}

#[derive(Clone, Copy, Debug)]
pub struct Fp {
    pub contrast: f64,
    pub tol: f64,
    /// angle (rad) above which a triangle that matters is split whatever its corners say
    pub span: f64,
    pub budget_abs: u32,
    pub budget_per: f64,
    /// 0: longest edge; 1: edge with the largest luminance difference × angle
    pub edge: u8,
    /// share midpoint lookups between triangles
    pub share: bool,
}

#[derive(Clone, Copy, Default)]
struct FT {
    u: [DVec3; 3],
    l: [f64; 3],
    c: [f64; 3],
    t: [f64; 3],
    th: [f64; 3],
    est: f64,
    ind: f64,
}

#[inline]
fn edge_term(a: DVec3, b: DVec3, n: DVec3) -> (f64, f64) {
    let cr = a.cross(b);
    let s = cr.length();
    let th = s.atan2(a.dot(b));
    if s > 0.0 { (th * n.dot(cr) / s, th) } else { (0.0, th) }
}

#[inline]
fn ft_finish(t: &mut FT, p: &Fp, first: bool) {
    let pp = 0.5 * (t.t[0] + t.t[1] + t.t[2]).abs();
    let cs = t.c[0] + t.c[1] + t.c[2];
    let lb = if cs > 0.0 { (t.l[0] * t.c[0] + t.l[1] * t.c[1] + t.l[2] * t.c[2]) / cs } else { 0.0 };
    t.est = lb * pp;
    let lmax = t.l[0].max(t.l[1]).max(t.l[2]);
    let lmin = t.l[0].min(t.l[1]).min(t.l[2]);
    let sp = lmax - lmin;
    t.ind = if sp > p.contrast * lmax { sp * pp } else { 0.0 };
    let _ = first;
    if p.span > 0.0 && t.th[0].max(t.th[1]).max(t.th[2]) > p.span {
        t.ind = t.ind.max(t.est);
    }
}

pub fn fast(q: &Query, p: &Fp) -> (f64, u32) {
    let m = q.clipped.len();
    if m == 0 {
        return (0.0, 0);
    }
    let lum = q.lum;
    let a_inv = 1.0 / lum.area_m2;
    let n = q.n;
    let lookups = std::cell::Cell::new(0u32);
    let look = |u: DVec3| -> (f64, f64) {
        lookups.set(lookups.get() + 1);
        let i = lum.intensity_towards(-u);
        let c = u.dot(lum.nadir).abs().max(COS_OUT_MIN);
        (i * a_inv / c, c)
    };
    let dir = |x: DVec3| -> DVec3 { (x - q.p).normalize_or_zero() };
    let uq = dir(q.q);
    let (lq, cq) = if uq == DVec3::ZERO { (0.0, 0.0) } else { look(uq) };
    const NV: usize = 40;
    let mut uv = [DVec3::ZERO; NV];
    let mut lv = [(0.0, 0.0); NV];
    let mut rad = [(0.0, 0.0); NV];
    let mm = m.min(NV);
    for i in 0..mm {
        uv[i] = dir(q.clipped[i]);
        lv[i] = if q.clipped[i] == q.q { (lq, cq) } else { look(uv[i]) };
        rad[i] = edge_term(uq, uv[i], n);
    }
    let scale = q.clipped.iter().map(|x| (*x - q.clipped[0]).length()).fold(0.0, f64::max);
    let tol = 1e-12 * scale * scale;
    const NT: usize = 96;
    let mut tris: Vec<FT> = Vec::with_capacity(NT);
    let mut nt = 0;
    let mut e0 = 0.0;
    for i in 0..mm {
        let j = if i + 1 == mm { 0 } else { i + 1 };
        let (a, b) = (q.clipped[i], q.clipped[j]);
        if !((a - q.q).cross(b - q.q).dot(lum.nadir) > tol) {
            continue;
        }
        let (bt, bth) = edge_term(uv[i], uv[j], n);
        let mut t = FT {
            u: [uq, uv[i], uv[j]],
            l: [lq, lv[i].0, lv[j].0],
            c: [cq, lv[i].1, lv[j].1],
            t: [rad[i].0, bt, -rad[j].0],
            th: [rad[i].1, bth, rad[j].1],
            est: 0.0,
            ind: 0.0,
        };
        ft_finish(&mut t, p, true);
        e0 += t.est;
        tris.push(t);
        nt += 1;
    }
    let budget = p.budget_abs + (p.budget_per * nt as f64).ceil() as u32;
    let lim = lookups.get() + budget;
    let abs_tol = p.tol * e0;
    let mut cache = [(DVec3::ZERO, 0.0, 0.0); 16];
    let mut nc = 0;
    while lookups.get() < lim && nt < NT {
        let mut bi = 0;
        let mut bv = -1.0;
        for (i, t) in tris[..nt].iter().enumerate() {
            if t.ind > bv {
                bv = t.ind;
                bi = i;
            }
        }
        if !(bv > abs_tol) {
            break;
        }
        let t = tris[bi];
        let k = if p.edge == 0 {
            if t.th[0] >= t.th[1] && t.th[0] >= t.th[2] { 0 } else if t.th[1] >= t.th[2] { 1 } else { 2 }
        } else {
            let w = |k: usize| (t.l[k] - t.l[(k + 1) % 3]).abs() * t.th[k];
            if w(0) >= w(1) && w(0) >= w(2) { 0 } else if w(1) >= w(2) { 1 } else { 2 }
        };
        let (ka, kb, kc) = (k, (k + 1) % 3, (k + 2) % 3);
        let um = (t.u[ka] + t.u[kb]).normalize_or_zero();
        let mut found = None;
        if p.share {
            for e in &cache[..nc] {
                if e.0 == um {
                    found = Some((e.1, e.2));
                    break;
                }
            }
        }
        let (lm, cm) = match found {
            Some(v) => v,
            None => {
                let v = look(um);
                if p.share && nc < cache.len() {
                    cache[nc] = (um, v.0, v.1);
                    nc += 1;
                }
                v
            }
        };
        let (tmc, thmc) = edge_term(um, t.u[kc], n);
        let half = 0.5 * t.t[ka];
        let hth = 0.5 * t.th[ka];
        // (a, m, c): edges a→m, m→c, c→a
        let mut c1 = FT {
            u: [t.u[ka], um, t.u[kc]],
            l: [t.l[ka], lm, t.l[kc]],
            c: [t.c[ka], cm, t.c[kc]],
            t: [half, tmc, t.t[kc]],
            th: [hth, thmc, t.th[kc]],
            est: 0.0,
            ind: 0.0,
        };
        // (m, b, c): edges m→b, b→c, c→m
        let mut c2 = FT {
            u: [um, t.u[kb], t.u[kc]],
            l: [lm, t.l[kb], t.l[kc]],
            c: [cm, t.c[kb], t.c[kc]],
            t: [half, t.t[kb], -tmc],
            th: [hth, t.th[kb], thmc],
            est: 0.0,
            ind: 0.0,
        };
        ft_finish(&mut c1, p, false);
        ft_finish(&mut c2, p, false);
        tris[bi] = c1;
        tris.push(c2);
        nt += 1;
    }
    (tris[..nt].iter().map(|t| t.est).sum(), lookups.get())
}

#[derive(Clone, Copy, Default)]
struct BT {
    u: [DVec3; 3],
    x: [DVec3; 3],
    r: [f64; 3],
    l: [f64; 3],
    c: [f64; 3],
    t: [f64; 3],
    th: [f64; 3],
    g: [f64; 3],
    om: f64,
    est: f64,
    ind: f64,
}

/// −(n·ν_out)·∫_e dl/r for the edge a→b of a triangle wound counter-clockwise around `axis`.
#[inline]
fn log_term(a: DVec3, b: DVec3, ra: f64, rb: f64, n: DVec3, axis: DVec3) -> f64 {
    let e = b - a;
    let l = e.length();
    if !(l > 0.0) {
        return 0.0;
    }
    let nu = e.cross(axis) / l;
    let s = ra + rb;
    let den = ((s - l) * (s + l)).max(0.0);
    let lg = if den > 0.0 { ((s + l) * (s + l) / den).ln() } else { 0.0 };
    -n.dot(nu) * lg
}

fn bt_finish(t: &mut BT, p: &Fp, s0: f64, mode: u8) {
    let pp = 0.5 * (t.t[0] + t.t[1] + t.t[2]).abs();
    let g = (s0 * t.om + t.g[0] + t.g[1] + t.g[2]).max(0.0);
    let cs = t.c[0] + t.c[1] + t.c[2];
    let ii = [t.l[0] * t.c[0], t.l[1] * t.c[1], t.l[2] * t.c[2]];
    let isum = ii[0] + ii[1] + ii[2];
    let ea = if cs > 0.0 { pp * isum / cs } else { 0.0 };
    let eb = g * isum / 3.0;
    let lmax = t.l[0].max(t.l[1]).max(t.l[2]);
    let lmin = t.l[0].min(t.l[1]).min(t.l[2]);
    let imax = ii[0].max(ii[1]).max(ii[2]);
    let imin = ii[0].min(ii[1]).min(ii[2]);
    let sa = if lmax > 0.0 { (lmax - lmin) / lmax } else { 0.0 };
    let sb = if imax > 0.0 { (imax - imin) / imax } else { 0.0 };
    let lam = if sa + sb > 0.0 { sb / (sa + sb) } else { 1.0 };
    t.est = match mode {
        1 => eb,
        _ => lam * ea + (1.0 - lam) * eb,
    };
    let spread = lmax - lmin;
    t.ind = if spread > p.contrast * lmax { spread * pp } else { 0.0 };
    if p.span > 0.0 && t.th[0].max(t.th[1]).max(t.th[2]) > p.span {
        t.ind = t.ind.max(t.est);
    }
}

pub fn fastb(q: &Query, p: &Fp, mode: u8) -> (f64, u32) {
    let m = q.clipped.len();
    if m == 0 {
        return (0.0, 0);
    }
    let lum = q.lum;
    let a_inv = 1.0 / lum.area_m2;
    let n = q.n;
    let axis = lum.nadir;
    let s0 = -q.h.signum() * n.dot(axis);
    let mut lookups = 0u32;
    let look = |u: DVec3, lk: &mut u32| -> (f64, f64) {
        *lk += 1;
        let i = lum.intensity_towards(-u);
        let c = u.dot(lum.nadir).abs().max(COS_OUT_MIN);
        (i * a_inv / c, c)
    };
    let rq = (q.q - q.p).length();
    let uq = (q.q - q.p) / rq;
    let (lq, cq) = look(uq, &mut lookups);
    let mut nodes = Vec::with_capacity(m);
    for x in &q.clipped {
        let r = (*x - q.p).length();
        let u = (*x - q.p) / r;
        let lc = if *x == q.q { (lq, cq) } else { look(u, &mut lookups) };
        nodes.push((u, lc, edge_term(uq, u, n), r, log_term(q.q, *x, rq, r, n, axis)));
    }
    let scale = q.clipped.iter().map(|x| (*x - q.clipped[0]).length()).fold(0.0, f64::max);
    let tol = 1e-12 * scale * scale;
    let mut tris: Vec<BT> = Vec::with_capacity(64);
    let mut e0 = 0.0;
    for i in 0..m {
        let j = if i + 1 == m { 0 } else { i + 1 };
        if !((q.clipped[i] - q.q).cross(q.clipped[j] - q.q).dot(axis) > 1e-12 * scale * scale) {
            continue;
        }
        let _ = tol;
        let (a, b) = (&nodes[i], &nodes[j]);
        let (bt, bth) = edge_term(a.0, b.0, n);
        let mut t = BT {
            u: [uq, a.0, b.0],
            x: [q.q, q.clipped[i], q.clipped[j]],
            r: [rq, a.3, b.3],
            l: [lq, a.1.0, b.1.0],
            c: [cq, a.1.1, b.1.1],
            t: [a.2.0, bt, -b.2.0],
            th: [a.2.1, bth, b.2.1],
            g: [a.4, log_term(q.clipped[i], q.clipped[j], a.3, b.3, n, axis), -b.4],
            om: geometry::solid_angle(q.q - q.p, q.clipped[i] - q.p, q.clipped[j] - q.p),
            est: 0.0,
            ind: 0.0,
        };
        bt_finish(&mut t, p, s0, mode);
        e0 += t.est;
        tris.push(t);
    }
    let budget = p.budget_abs + (p.budget_per * tris.len() as f64).ceil() as u32;
    let lim = lookups + budget;
    let abs_tol = p.tol * e0;
    let mut cache: Vec<(DVec3, f64, f64)> = Vec::new();
    while lookups < lim && tris.len() < 64 {
        let (mut bi, mut bv) = (0, -1.0);
        for (i, t) in tris.iter().enumerate() {
            if t.ind > bv {
                bv = t.ind;
                bi = i;
            }
        }
        if !(bv > abs_tol) {
            break;
        }
        let t = tris[bi];
        let w = |k: usize| (t.l[k] - t.l[(k + 1) % 3]).abs() * t.th[k];
        let k = if w(0) >= w(1) && w(0) >= w(2) { 0 } else if w(1) >= w(2) { 1 } else { 2 };
        let (ka, kb, kc) = (k, (k + 1) % 3, (k + 2) % 3);
        let um = (t.u[ka] + t.u[kb]).normalize();
        let tt = t.r[ka] / (t.r[ka] + t.r[kb]);
        let xm = t.x[ka] + (t.x[kb] - t.x[ka]) * tt;
        let rm = (xm - q.p).length();
        let (lm, cm) = match cache.iter().find(|e| e.0 == um) {
            Some(e) => (e.1, e.2),
            None => {
                let v = look(um, &mut lookups);
                cache.push((um, v.0, v.1));
                v
            }
        };
        let (tmc, thmc) = edge_term(um, t.u[kc], n);
        let gmc = log_term(xm, t.x[kc], rm, t.r[kc], n, axis);
        let gam = log_term(t.x[ka], xm, t.r[ka], rm, n, axis);
        let gmb = log_term(xm, t.x[kb], rm, t.r[kb], n, axis);
        let om1 = geometry::solid_angle(t.x[ka] - q.p, xm - q.p, t.x[kc] - q.p);
        let (half, hth) = (0.5 * t.t[ka], 0.5 * t.th[ka]);
        let mut c1 = BT { u: [t.u[ka], um, t.u[kc]], x: [t.x[ka], xm, t.x[kc]], r: [t.r[ka], rm, t.r[kc]], l: [t.l[ka], lm, t.l[kc]], c: [t.c[ka], cm, t.c[kc]], t: [half, tmc, t.t[kc]], th: [hth, thmc, t.th[kc]], g: [gam, gmc, t.g[kc]], om: om1, est: 0.0, ind: 0.0 };
        let mut c2 = BT { u: [um, t.u[kb], t.u[kc]], x: [xm, t.x[kb], t.x[kc]], r: [rm, t.r[kb], t.r[kc]], l: [lm, t.l[kb], t.l[kc]], c: [cm, t.c[kb], t.c[kc]], t: [half, t.t[kb], -tmc], th: [hth, t.th[kb], thmc], g: [gmb, t.g[kb], -gmc], om: (t.om - om1).max(0.0), est: 0.0, ind: 0.0 };
        bt_finish(&mut c1, p, s0, mode);
        bt_finish(&mut c2, p, s0, mode);
        tris[bi] = c1;
        tris.push(c2);
    }
    (tris.iter().map(|t| t.est).sum(), lookups)
}

#[derive(Clone, Copy, Default)]
struct CT {
    u: [DVec3; 3],
    l: [f64; 3],
    c: [f64; 3],
    t: [f64; 3],
    th: [f64; 3],
    g: [f64; 3],
    om: f64,
    est: f64,
    ind: f64,
}

#[inline]
fn ct_finish(t: &mut CT, p: &Fp, s0: f64) {
    let pp = 0.5 * (t.t[0] + t.t[1] + t.t[2]).abs();
    let g = (s0 * t.om + t.g[0] + t.g[1] + t.g[2]).max(0.0);
    let cs = t.c[0] + t.c[1] + t.c[2];
    let ii = [t.l[0] * t.c[0], t.l[1] * t.c[1], t.l[2] * t.c[2]];
    let isum = ii[0] + ii[1] + ii[2];
    let ea = if cs > 0.0 { pp * isum / cs } else { 0.0 };
    let eb = g * isum / 3.0;
    let lmax = t.l[0].max(t.l[1]).max(t.l[2]);
    let lmin = t.l[0].min(t.l[1]).min(t.l[2]);
    let imax = ii[0].max(ii[1]).max(ii[2]);
    let imin = ii[0].min(ii[1]).min(ii[2]);
    let sa = if lmax > 0.0 { (lmax - lmin) / lmax } else { 0.0 };
    let sb = if imax > 0.0 { (imax - imin) / imax } else { 0.0 };
    let lam = if sa + sb > 0.0 { sb / (sa + sb) } else { 1.0 };
    t.est = lam * ea + (1.0 - lam) * eb;
    let spread = lmax - lmin;
    t.ind = if spread > p.contrast * lmax { spread * pp } else { 0.0 };
    if p.span > 0.0 && t.th[0].max(t.th[1]).max(t.th[2]) > p.span {
        t.ind = t.ind.max(t.est);
    }
}

/// ∫ dl/r over the segment between the plane points seen along unit ua, ub at distances ra, rb from p,
/// times −n·ν_out (ν_out = (xb − xa) × axis / ℓ).
#[inline]
fn log_u(ua: DVec3, ub: DVec3, ra: f64, rb: f64, n: DVec3, axis: DVec3) -> f64 {
    let e = ub * rb - ua * ra;
    let l = e.length();
    if !(l > 0.0) {
        return 0.0;
    }
    let s = ra + rb;
    let den = (s - l) * (s + l);
    if !(den > 0.0) {
        return 0.0;
    }
    -n.dot(e.cross(axis)) / l * ((s + l) * (s + l) / den).ln()
}

pub fn fastc(q: &Query, p: &Fp) -> (f64, u32) {
    let m = q.clipped.len();
    if m == 0 {
        return (0.0, 0);
    }
    let lum = q.lum;
    let a_inv = 1.0 / lum.area_m2;
    let n = q.n;
    let axis = lum.nadir;
    let ah = q.h.abs();
    let s0 = -q.h.signum() * n.dot(axis);
    let mut lookups = 0u32;
    let look = |u: DVec3, lk: &mut u32| -> (f64, f64) {
        *lk += 1;
        let i = lum.intensity_towards(-u);
        let c = u.dot(lum.nadir).abs().max(COS_OUT_MIN);
        (i * a_inv / c, c)
    };
    let uq = (q.q - q.p).normalize();
    let (lq, cq) = look(uq, &mut lookups);
    let mut nodes = [(DVec3::ZERO, (0.0, 0.0), (0.0, 0.0), 0.0); 40];
    let mm = m.min(40);
    for i in 0..mm {
        let x = q.clipped[i];
        let u = (x - q.p).normalize();
        let lc = if x == q.q { (lq, cq) } else { look(u, &mut lookups) };
        nodes[i] = (u, lc, edge_term(uq, u, n), log_u(uq, u, ah / cq, ah / lc.1, n, axis));
    }
    let scale = q.clipped.iter().map(|x| (*x - q.clipped[0]).length()).fold(0.0, f64::max);
    let tol = 1e-12 * scale * scale;
    let mut tris: Vec<CT> = Vec::with_capacity(64);
    let mut e0 = 0.0;
    for i in 0..mm {
        let j = if i + 1 == mm { 0 } else { i + 1 };
        if !((q.clipped[i] - q.q).cross(q.clipped[j] - q.q).dot(axis) > tol) {
            continue;
        }
        let (a, b) = (&nodes[i], &nodes[j]);
        let (bt, bth) = edge_term(a.0, b.0, n);
        let mut t = CT {
            u: [uq, a.0, b.0],
            l: [lq, a.1.0, b.1.0],
            c: [cq, a.1.1, b.1.1],
            t: [a.2.0, bt, -b.2.0],
            th: [a.2.1, bth, b.2.1],
            g: [a.3, log_u(a.0, b.0, ah / a.1.1, ah / b.1.1, n, axis), -b.3],
            om: geometry::solid_angle(uq, a.0, b.0),
            est: 0.0,
            ind: 0.0,
        };
        ct_finish(&mut t, p, s0);
        e0 += t.est;
        tris.push(t);
    }
    let budget = p.budget_abs + (p.budget_per * tris.len() as f64).ceil() as u32;
    let lim = lookups + budget;
    let abs_tol = p.tol * e0;
    let mut cache = [(DVec3::ZERO, 0.0, 0.0); 16];
    let mut nc = 0;
    while lookups < lim && tris.len() < 64 {
        let (mut bi, mut bv) = (0, -1.0);
        for (i, t) in tris.iter().enumerate() {
            if t.ind > bv {
                bv = t.ind;
                bi = i;
            }
        }
        if !(bv > abs_tol) {
            break;
        }
        let t = tris[bi];
        let w = |k: usize| (t.l[k] - t.l[(k + 1) % 3]).abs() * t.th[k];
        let k = if w(0) >= w(1) && w(0) >= w(2) { 0 } else if w(1) >= w(2) { 1 } else { 2 };
        let (ka, kb, kc) = (k, (k + 1) % 3, (k + 2) % 3);
        let um = (t.u[ka] + t.u[kb]).normalize();
        let (lm, cm) = match cache[..nc].iter().find(|e| e.0 == um) {
            Some(e) => (e.1, e.2),
            None => {
                let v = look(um, &mut lookups);
                if nc < 16 {
                    cache[nc] = (um, v.0, v.1);
                    nc += 1;
                }
                v
            }
        };
        let (tmc, thmc) = edge_term(um, t.u[kc], n);
        let (ra, rm, rc) = (ah / t.c[ka], ah / cm, ah / t.c[kc]);
        let gmc = log_u(um, t.u[kc], rm, rc, n, axis);
        let gam = log_u(t.u[ka], um, ra, rm, n, axis);
        let om1 = geometry::solid_angle(t.u[ka], um, t.u[kc]);
        let (half, hth) = (0.5 * t.t[ka], 0.5 * t.th[ka]);
        let mut c1 = CT { u: [t.u[ka], um, t.u[kc]], l: [t.l[ka], lm, t.l[kc]], c: [t.c[ka], cm, t.c[kc]], t: [half, tmc, t.t[kc]], th: [hth, thmc, t.th[kc]], g: [gam, gmc, t.g[kc]], om: om1, est: 0.0, ind: 0.0 };
        let mut c2 = CT { u: [um, t.u[kb], t.u[kc]], l: [lm, t.l[kb], t.l[kc]], c: [cm, t.c[kb], t.c[kc]], t: [half, t.t[kb], -tmc], th: [hth, t.th[kb], thmc], g: [t.g[ka] - gam, t.g[kb], -gmc], om: (t.om - om1).max(0.0), est: 0.0, ind: 0.0 };
        ct_finish(&mut c1, p, s0);
        ct_finish(&mut c2, p, s0);
        tris[bi] = c1;
        tris.push(c2);
    }
    (tris.iter().map(|t| t.est).sum(), lookups)
}
