//! The `polylight bench` runner (issue 6): every case × luminaire × method, the rows, the charts and
//! the Markdown report. CPU cases use one thread; GPU cases the headless device (lavapipe without a
//! GPU). See docs/benchmarks.md for what each case and field means.
use super::charts;
use super::glossy;
use super::sets::{self, Errors};
use super::sweeps;
use crate::gpu::Renderer;
use crate::luminaire::Luminaire;
use crate::photometry::Photometry;
use crate::scene::Scene;
use crate::shading::{self, Method, auto};
use glam::DVec3;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

pub struct Options {
    pub quick: bool,
    pub out: PathBuf,
    /// Also write docs/benchmarks.md (the full run into the default folder does).
    pub write_docs: bool,
    /// The command line, for the report.
    pub command: String,
    /// GPU frame sizes (default 1280×720 and 1920×1080; `--quick` 64×36).
    pub sizes: Option<Vec<(u32, u32)>>,
    /// Timed GPU frames per method and size (default: 10 with timestamps, 30 without).
    pub frames: Option<u32>,
    /// Only these photometric files (names as in tests/data or ../shared/photometry); None: all
    /// (`--quick`: [`QUICK_FILES`]).
    pub luminaires: Option<Vec<String>>,
    /// Pixels per illuminance submission (`--band-pixels`; default [`crate::gpu::BAND_PIXELS`]):
    /// to measure on a GPU what the band's submissions cost (src/gpu/mod.rs, the bands of rows).
    pub band_pixels: Option<u32>,
}

/// One result row; the first 13 fields are the issue's, the rest extra.
#[derive(Serialize, Clone, Debug)]
pub struct Row {
    pub method: String,
    pub luminaire: String,
    pub case: String,
    pub width: u32,
    pub height: u32,
    pub ms: f64,
    pub timer: String,
    pub evals_per_s: f64,
    pub nrmse: f64,
    pub max_rel: f64,
    pub adapter: String,
    pub date: String,
    pub commit: String,
    pub mean_rel: f64,
    pub device: String,
    /// Work-plane rows: |Eavg − Eavg_ref| / Eavg_ref; 0 elsewhere.
    pub eavg_rel: f64,
    /// Points (CPU cases) or sampled pixels (GPU cases) the errors are over.
    pub points: usize,
    /// GPU rows: the median submit-to-done wall time of the same frames as `ms` (with `timer` =
    /// timestamp, including the timestamps' readback) — a check on the timestamps, which one adapter
    /// was seen to misread (docs/benchmarks.md, "Timestamps against wall time"); CPU rows: `ms`.
    pub wall_ms: f64,
}

pub const CSV_FIELDS: [&str; 18] = [
    "method", "luminaire", "case", "width", "height", "ms", "timer", "evals_per_s", "nrmse", "max_rel", "adapter", "date", "commit", "mean_rel", "device",
    "eavg_rel", "points", "wall_ms",
];

fn csv_escape(s: &str) -> String {
    if s.contains(',') || s.contains('"') || s.contains('\n') { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_string() }
}

pub fn to_csv(rows: &[Row]) -> String {
    let mut out = CSV_FIELDS.join(",") + "\n";
    for r in rows {
        let f = [
            csv_escape(&r.method),
            csv_escape(&r.luminaire),
            csv_escape(&r.case),
            r.width.to_string(),
            r.height.to_string(),
            format!("{}", r.ms),
            r.timer.clone(),
            format!("{}", r.evals_per_s),
            format!("{}", r.nrmse),
            format!("{}", r.max_rel),
            csv_escape(&r.adapter),
            r.date.clone(),
            r.commit.clone(),
            format!("{}", r.mean_rel),
            r.device.clone(),
            format!("{}", r.eavg_rel),
            r.points.to_string(),
            format!("{}", r.wall_ms),
        ];
        out += &f.join(",");
        out += "\n";
    }
    out
}

/// UTC date and time now, ISO 8601 (civil-from-days, H. Hinnant's algorithm).
pub fn utc_now() -> String {
    let secs = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs() as i64).unwrap_or(0);
    let (days, rem) = (secs.div_euclid(86400), secs.rem_euclid(86400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36524 - doe / 146_096) / 365;
    let y = yoe + era * 400;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = if m <= 2 { y + 1 } else { y };
    format!("{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z", rem / 3600, rem % 3600 / 60, rem % 60)
}

/// The commit of the checkout at `root` (`+dirty` with uncommitted changes to tracked files); in a copy
/// without git (the device machine's working tree, scripts/device-bench.sh) the one the environment's
/// `POLYLIGHT_COMMIT` names, which that script sets from the commit the binary was built from.
fn git_commit(root: &Path) -> String {
    let run = |args: &[&str]| std::process::Command::new("git").args(args).current_dir(root).output().ok().filter(|o| o.status.success()).map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    match run(&["rev-parse", "--short=12", "HEAD"]) {
        Some(h) => {
            let dirty = run(&["status", "--porcelain", "--untracked-files=no"]).is_some_and(|s| !s.is_empty());
            if dirty { format!("{h}+dirty") } else { h }
        }
        None => std::env::var("POLYLIGHT_COMMIT").ok().filter(|c| !c.trim().is_empty()).map(|c| c.trim().to_string()).unwrap_or_else(|| "unknown".into()),
    }
}

/// The methods of the bench: every method of [`Method::all`], `cubature-adaptive:0` and `:1`, and
/// `auto:10` and `auto:50` (budgets of 10 % and the largest, 50 %: the issue-6 goal compares `auto`
/// with cubature's error, which is far above the default 1 %).
pub fn bench_methods() -> Vec<Method> {
    let mut v = Method::all();
    v.push(Method::CubatureAdaptive { levels: 0 });
    v.push(Method::CubatureAdaptive { levels: 1 });
    v.push(Method::Auto { tol_permille: 100 });
    v.push(Method::Auto { tol_permille: crate::shading::auto::MAX_PERMILLE });
    v
}

/// `auto` at the bench's tolerances (the rows of its tables and of the issue-6 goal).
const AUTO_ROWS: [&str; 3] = ["auto", "auto:10", "auto:50"];

/// The repository root: the current folder when it holds tests/data or public/scenes, else the
/// crate's folder at build time.
pub fn repo_root() -> PathBuf {
    let cwd = std::env::current_dir().unwrap_or_default();
    if cwd.join("public/scenes").is_dir() || cwd.join("tests/data").is_dir() { cwd } else { PathBuf::from(env!("CARGO_MANIFEST_DIR")) }
}

/// The luminaires of `--quick`.
pub const QUICK_FILES: [&str; 3] = ["eulumdat-luminance_sample_01.ldt", "defined.ies", "tight_focused.ies"];

struct Ctx {
    adapter: String,
    date: String,
    commit: String,
    rows: Vec<Row>,
    notes: Vec<String>,
    /// The near-field glossy errors by roughness and view, per luminaire ([`glossy::breakdown`]).
    glossy_nf: Vec<(String, Vec<glossy::Split>)>,
    /// The glossy rooms' reference and twin checks.
    glossy_gpu: Vec<GlossyCheck>,
    /// `auto`'s tiers view of `office-24` (`--quick`: `office`) at the first size, per tolerance:
    /// (method label, RGBA8, the mean luminaires per surface pixel by (Gauss rules, near field,
    /// clipped point)); the room and the size.
    tiers: Vec<(String, Vec<u8>, [f64; 3])>,
    tiers_room: String,
    tiers_lums: usize,
    tiers_size: (u32, u32),
}

/// What the glossy rooms' report states about the GPU `specular-reference` it compares against.
struct GlossyCheck {
    room: String,
    /// Frames accumulated and the estimated MC noise of their mean (half against half).
    frames: u32,
    noise: Errors,
    /// At `sampled` pixels: the GPU `specular-reference` against the CPU one (`cpu_strata`² samples
    /// per set), and the GPU `cubature+ltc` against its CPU twin.
    ref_vs_cpu: Errors,
    ltc_vs_cpu: Errors,
    /// The specular term alone over the frame: `cubature+ltc`'s against the reference's, and the
    /// reference's noise estimate.
    spec_err: Errors,
    spec_noise: Errors,
    /// Each of [`GLOSSY_GPU_METHODS`] on the GPU at the sampled pixels against the CPU reference.
    vs_cpu: Vec<Errors>,
    sampled: usize,
    cpu_strata: usize,
}

impl Ctx {
    #[allow(clippy::too_many_arguments)]
    fn row(&mut self, m: &Method, lum: &str, case: &str, wh: (u32, u32), ms: f64, timer: &str, eps: f64, e: Errors, device: &str, eavg_rel: f64) {
        let adapter = if device == "cpu" { "cpu".to_string() } else { self.adapter.clone() };
        self.rows.push(Row {
            method: m.label(),
            luminaire: lum.to_string(),
            case: case.to_string(),
            width: wh.0,
            height: wh.1,
            ms,
            timer: timer.to_string(),
            evals_per_s: eps,
            nrmse: e.nrmse,
            max_rel: e.max_rel,
            adapter,
            date: self.date.clone(),
            commit: self.commit.clone(),
            mean_rel: e.mean_rel,
            device: device.to_string(),
            eavg_rel,
            points: e.lit,
            wall_ms: ms,
        });
    }

    /// A GPU row: [`Ctx::row`] with its wall time (ms) beside the timer's.
    #[allow(clippy::too_many_arguments)]
    fn gpu_row(&mut self, m: &Method, room: &str, wh: (u32, u32), t: Timing, timer: &str, eps: f64, e: Errors) {
        self.row(m, room, room, wh, t.ms, timer, eps, e, "gpu", 0.0);
        if let Some(r) = self.rows.last_mut() {
            r.wall_ms = t.wall_ms;
        }
    }
}

/// Evaluates `m` at every point (sum over the luminaires with their dimming), timing it: repeated
/// until ≥ `min_s` seconds; returns (values, seconds per pass).
fn timed_eval(m: Method, lums: &[(&Luminaire, f64)], pts: &[(DVec3, DVec3)], min_s: f64) -> (Vec<f64>, f64) {
    if let Method::Auto { .. } = m {
        // its per-luminaire error model is measured once, on first use: not part of the throughput
        for (l, _) in lums {
            auto::model(l);
        }
    }
    let t0 = Instant::now();
    let mut reps = 0u32;
    loop {
        let v: Vec<f64> = pts
            .iter()
            .map(|(p, n)| {
                if let Method::Auto { tol_permille } = m {
                    auto::illuminance_scene_tol(lums, *p, *n, tol_permille as f64 * 1e-3).0
                } else {
                    lums.iter().map(|(l, d)| d * shading::illuminance(m, l, *p, *n)).sum()
                }
            })
            .collect();
        reps += 1;
        let t = t0.elapsed().as_secs_f64();
        if t >= min_s || reps >= 1000 {
            return (v, t / reps as f64);
        }
    }
}

fn reference(lums: &[(&Luminaire, f64)], pts: &[(DVec3, DVec3)]) -> Vec<f64> {
    pts.iter().map(|(p, n)| lums.iter().map(|(l, d)| d * shading::illuminance(Method::Reference, l, *p, *n)).sum()).collect()
}

/// Rounds of [`cpu_case`]'s timing.
const CPU_ROUNDS: usize = 5;

/// A CPU case over point sets: one row per method. With `min_s` > 0 the methods are timed in
/// [`CPU_ROUNDS`] interleaved rounds of ≥ `min_s`/rounds each, and a method's time per pass is that
/// of its fastest round: load from elsewhere on a shared machine only ever slows a round, and in
/// rounds it falls on every method alike (timed one after the other, it falls on whichever method
/// runs then). `reference` is timed by one pass, the one that gives the errors' reference values.
fn cpu_case(cx: &mut Ctx, methods: &[Method], name: &str, case: &str, lums: &[(&Luminaire, f64)], pts: &[(DVec3, DVec3)], min_s: f64) -> Vec<(Method, Vec<f64>)> {
    // `reference` is timed by this pass, the one whose values the errors are against
    let t0 = Instant::now();
    let refs = reference(lums, pts);
    let t_ref = t0.elapsed().as_secs_f64();
    let rounds = if min_s > 0.0 { CPU_ROUNDS } else { 1 };
    let mut timed: Vec<(Vec<f64>, f64)> = Vec::new();
    for round in 0..rounds {
        for (i, m) in methods.iter().enumerate() {
            if *m == Method::Reference {
                if round == 0 {
                    timed.push((refs.clone(), t_ref));
                }
                continue;
            }
            let (v, t) = timed_eval(*m, lums, pts, min_s / rounds as f64);
            if round == 0 {
                timed.push((v, t));
            } else {
                timed[i].1 = timed[i].1.min(t);
            }
        }
    }
    let mut out = Vec::new();
    for (m, (v, t)) in methods.iter().zip(timed) {
        let bad = v.iter().filter(|x| !(x.is_finite() && **x >= 0.0)).count();
        if bad > 0 {
            cx.notes.push(format!("{case} {name}: {} gave {bad} non-finite or negative values", m.label()));
        }
        let e = sets::errors(&v, &refs);
        let evals = (pts.len() * lums.len()) as f64;
        cx.row(m, name, case, (pts.len() as u32, 1), t * 1e3, "wall", evals / t.max(1e-12), e, "cpu", 0.0);
        out.push((*m, v));
    }
    out.push((Method::Reference, refs));
    out
}

/// The work-plane grid: the luminaire 2 m above a 0.8 m work plane (at z = 2.8 m), n × n points over
/// the 4 m × 4 m square under it, normals up.
pub fn work_plane(lum_ph: &Arc<Photometry>, n: usize) -> (Luminaire, Vec<(DVec3, DVec3)>) {
    let lum = Luminaire::new(lum_ph.clone(), DVec3::new(0.0, 0.0, 2.8), DVec3::NEG_Z, DVec3::X, None, 16).expect("file's own opening");
    let mut pts = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let (x, y) = (-2.0 + 4.0 * (i as f64 + 0.5) / n as f64, -2.0 + 4.0 * (j as f64 + 0.5) / n as f64);
            pts.push((DVec3::new(x, y, 0.8), DVec3::Z));
        }
    }
    (lum, pts)
}

/// The 24-luminaire office: office.json with its luminaires replaced by a 6 × 4 grid of its two
/// photometries, alternating, centred in the room at 1 m pitch or closer where that keeps every
/// luminous polygon 5 cm inside the walls (in the 6 × 4 m office: 0.94 m along x, for the 1.2 m
/// luminaires; before, at 1 m, four of them reached 10 cm into the end walls).
pub fn office24(base: &Scene) -> Scene {
    let mut s = base.clone();
    let phs: Vec<_> = {
        let mut v: Vec<crate::scene::SceneLuminaire> = Vec::new();
        for l in &base.luminaires {
            if !v.iter().any(|x| Arc::ptr_eq(&x.luminaire.photometry, &l.luminaire.photometry)) {
                v.push(l.clone());
            }
        }
        v
    };
    // the polygons' half extents along x and y in this pose, and the pitch that keeps them inside
    let mut half = (0.0f64, 0.0f64);
    for src in &phs {
        let l = Luminaire::new(src.luminaire.photometry.clone(), DVec3::ZERO, DVec3::NEG_Z, DVec3::X, None, 16).expect("office luminaire");
        for v in &l.polygon {
            half = (half.0.max(v.x.abs()), half.1.max(v.y.abs()));
        }
    }
    let size = base.room.size;
    let pitch = |extent: f64, half: f64, n: f64| (1.0f64).min((extent - 2.0 * (half + 0.05)) / (n - 1.0)).max(0.0);
    let (px, py) = (pitch(size.x, half.0, 6.0), pitch(size.y, half.1, 4.0));
    let mut lums = Vec::new();
    for i in 0..6 {
        for j in 0..4 {
            let src = &phs[(i + j) % phs.len()];
            let (x, y) = (0.5 * size.x + (i as f64 - 2.5) * px, 0.5 * size.y + (j as f64 - 1.5) * py);
            let pos = DVec3::new(x, y, base.luminaires[0].luminaire.position.z);
            let l = Luminaire::new(src.luminaire.photometry.clone(), pos, DVec3::NEG_Z, DVec3::X, None, 16).expect("office luminaire");
            lums.push(crate::scene::SceneLuminaire { photometry_path: src.photometry_path.clone(), polygon_given: None, dimming: 1.0, luminaire: l });
        }
    }
    s.luminaires = lums;
    s
}

struct GpuRoom {
    name: String,
    scene: Scene,
}

type Timer = crate::gpu::PassTimestamps;

/// The time of a frame's illuminance passes by the bench's timer (`ms`) and submit-to-done wall
/// time around the same frame (`wall_ms`; = `ms` when the timer is the wall clock).
#[derive(Debug, Clone, Copy)]
struct Timing {
    ms: f64,
    wall_ms: f64,
}

/// Accumulates one more frame of the current method and times it: the illuminance pass's
/// timestamps when `qs` is given, else submit-to-done wall time; the wall time either way.
fn timed_frame(r: &mut Renderer, qs: Option<&Timer>) -> Result<Timing, String> {
    let t0 = Instant::now();
    r.accumulate(1)?;
    let dev = r.device().clone();
    if let Some(q) = qs {
        let passes = r.timed_passes();
        let ms = q.read_ms(&dev, r.queue(), passes)?.ok_or_else(|| format!("bench: the timestamp queries of {passes} illuminance passes gave no reading"))?;
        Ok(Timing { ms, wall_ms: t0.elapsed().as_secs_f64() * 1e3 })
    } else {
        dev.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| format!("poll: {e}"))?;
        let ms = t0.elapsed().as_secs_f64() * 1e3;
        Ok(Timing { ms, wall_ms: ms })
    }
}

/// The medians of the timer's and the wall clock's readings of `v`, each on its own.
fn median_timing(v: &[Timing]) -> Timing {
    Timing { ms: median(v.iter().map(|t| t.ms).collect()), wall_ms: median(v.iter().map(|t| t.wall_ms).collect()) }
}

/// Times the illuminance pass of `m`: `frames` frames after `warm` warm-up frames, each recomputed
/// from scratch; timestamp queries when the device has them, else submit-to-done wall time. Returns
/// (median ms, timer name).
fn gpu_time(r: &mut Renderer, m: Method, qs: Option<&Timer>, warm: u32, frames: u32) -> Result<(Timing, &'static str), String> {
    Ok((gpu_times(r, &[m], qs, warm, frames)?[0], timer_name(qs)))
}

fn timer_name(qs: Option<&Timer>) -> &'static str {
    if qs.is_some() { "timestamp" } else { "wall" }
}

/// Times the illuminance passes of `methods` in `frames` interleaved rounds — each round, per method,
/// `warm` frames and then the timed one, each recomputed from scratch; a method's time is the median
/// of its rounds (ms). Interleaved, load from elsewhere on a shared machine (a software adapter runs on
/// its CPUs) falls on every method alike: timed one after the other, the office-24 ratio `auto:50` /
/// `point` read 1.47 and 2.00 in two benches of the same code, `point`'s own time 81 and 43 ms. The
/// warm frames before each timed one keep what a renderer showing one method has: its caches warm
/// (timed right after another method's frame, `auto` read 5.2× `point` instead of 3.1–3.8×).
fn gpu_times(r: &mut Renderer, methods: &[Method], qs: Option<&Timer>, warm: u32, frames: u32) -> Result<Vec<Timing>, String> {
    let mut times = vec![Vec::new(); methods.len()];
    for _ in 0..frames.max(1) {
        for (i, m) in methods.iter().enumerate() {
            r.set_method(*m);
            for _ in 0..warm {
                r.reset();
                timed_frame(r, qs)?;
            }
            r.reset();
            times[i].push(timed_frame(r, qs)?);
        }
    }
    Ok(times.iter().map(|t| median_timing(t)).collect())
}

#[allow(clippy::too_many_arguments)]
fn gpu_cases(cx: &mut Ctx, methods: &[Method], rooms: &[GpuRoom], glossy_rooms: &[GpuRoom], sizes: &[(u32, u32)], quick: bool, frames_opt: Option<u32>, band_pixels: Option<u32>, log: &mut dyn FnMut(&str)) -> Result<(), String> {
    let (device, queue, desc, granted) = crate::gpu::native::headless_device_with(wgpu::Features::TIMESTAMP_QUERY)?;
    cx.adapter = desc.clone();
    log(&format!("adapter: {desc}"));
    let has_ts = granted.contains(wgpu::Features::TIMESTAMP_QUERY);
    let qs = has_ts.then(|| Timer::new(&device));
    let mut r = Renderer::new(device, queue, wgpu::TextureFormat::Rgba8Unorm);
    if let Some(n) = band_pixels {
        r.set_band_pixels(n);
        log(&format!("illuminance in bands of about {n} pixels"));
    }
    if let Some(q) = &qs {
        r.set_pass_timer(Some(q.set.clone()));
    }
    for room in rooms {
        r.set_scene(&room.scene)?;
        let lums: Vec<(&Luminaire, f64)> = room.scene.luminaires.iter().map(|l| (&l.luminaire, l.dimming)).collect();
        // Accuracy: at sampled pixels of the first size, GPU values against the CPU reference at the
        // pixels' world points.
        let (w0, h0) = sizes[0];
        let (gp, gn) = point_gbuffer(&mut r, &room.scene, (w0, h0))?;
        let (sx, sy) = if quick { (16, 9) } else { (48, 27) };
        let mut idx = Vec::new();
        for j in 0..sy {
            for i in 0..sx {
                let (x, y) = ((i * w0 as usize + w0 as usize / 2) / sx, (j * h0 as usize + h0 as usize / 2) / sy);
                let k = y * w0 as usize + x;
                if gp[k][3] >= 0.0 {
                    idx.push(k);
                }
            }
        }
        let pts: Vec<(DVec3, DVec3)> = idx.iter().map(|&k| (d3(gp[k]), d3(gn[k]))).collect();
        let t0 = Instant::now();
        let refs = reference(&lums, &pts);
        log(&format!("{}: CPU reference at {} pixels in {:.1} s", room.name, pts.len(), t0.elapsed().as_secs_f64()));
        let mut acc: Vec<(Errors, f64)> = Vec::new();
        for m in methods {
            r.set_method(*m);
            r.reset();
            r.accumulate(1)?;
            let e = pollster::block_on(r.read_illuminance())?;
            let v: Vec<f64> = idx.iter().map(|&k| e[k] as f64).collect();
            let (_, t) = timed_eval(*m, &lums, &pts, if quick { 0.0 } else { 0.05 });
            acc.push((sets::errors(&v, &refs), (pts.len() * lums.len()) as f64 / t.max(1e-12)));
        }
        for (si, &(w, h)) in sizes.iter().enumerate() {
            // the many-luminaire room at the first size only (it is the auto-vs-point comparison)
            if room.name != "office" && si > 0 {
                continue;
            }
            r.resize(w, h)?;
            r.set_scene(&room.scene)?;
            // every method but the GPU reference in interleaved rounds; the reference (one converged
            // estimate per frame, ~100× cubature's cost) at the first size only, on one frame
            let heavy = |m: &Method| matches!(m, Method::Reference);
            let light: Vec<Method> = methods.iter().copied().filter(|m| !heavy(m)).collect();
            let frames = if quick { 1 } else { frames_opt.unwrap_or(if has_ts { 10 } else { 30 }) };
            let mut light_ms = gpu_times(&mut r, &light, qs.as_ref(), 1, frames)?.into_iter();
            for (mi, m) in methods.iter().enumerate() {
                let t = if heavy(m) {
                    if si > 0 || room.name != "office" {
                        continue;
                    }
                    gpu_time(&mut r, *m, qs.as_ref(), 0, 1)?.0
                } else {
                    light_ms.next().ok_or("bench: a method without a time")?
                };
                let timer = timer_name(qs.as_ref());
                log(&format!("{} {w}x{h} {:20} {:9.2} ms ({timer}; wall {:.2} ms)", room.name, m.label(), t.ms, t.wall_ms));
                let (e, eps) = acc[mi];
                cx.gpu_row(m, &room.name, (w, h), t, timer, eps, e);
            }
        }
    }
    gpu_glossy(cx, &mut r, qs.as_ref(), glossy_rooms, sizes, quick, frames_opt, log)?;
    auto_tiers_images(cx, &mut r, rooms, sizes[0])
}

/// The G-buffer (world position and normal per pixel) of `scene` at `(w, h)`, drawn by one `point`
/// frame: the pixels whose world points the accuracy rows and the tiers images evaluate.
fn point_gbuffer(r: &mut Renderer, scene: &Scene, (w, h): (u32, u32)) -> Result<(Vec<[f32; 4]>, Vec<[f32; 4]>), String> {
    r.resize(w, h)?;
    r.set_scene(scene)?;
    r.set_method(Method::Point);
    r.reset();
    r.accumulate(1)?;
    pollster::block_on(r.read_gbuffer())
}

/// Where `auto` spends its time: its tiers view (`View::Tiers`) of office-24 (`--quick`: the office,
/// its only room) at the first size, per `auto` tolerance of the bench, into `cx.tiers`. After every
/// timing: on lavapipe (Mesa 22.3.6) an offscreen draw (`draw_to_rgba8`) made the timestamp readings
/// of later one- and three-pass frames read near zero (`point` 0.07 ms instead of 15 ms in
/// office-glossy at 512×288; `auto+ltc`'s many passes unaffected), measured with this block before
/// the glossy rooms.
fn auto_tiers_images(cx: &mut Ctx, r: &mut Renderer, rooms: &[GpuRoom], (w0, h0): (u32, u32)) -> Result<(), String> {
    let Some(room) = rooms.iter().find(|r| r.name == "office-24").or(rooms.first()) else { return Ok(()) };
    let (gp, _) = point_gbuffer(r, &room.scene, (w0, h0))?;
    for m in bench_methods().iter().filter(|m| matches!(m, Method::Auto { .. })) {
        r.set_method(*m);
        r.reset();
        r.accumulate(1)?;
        let t = pollster::block_on(r.read_auto_tiers())?;
        let surf: Vec<&[u32; 3]> = t.iter().zip(&gp).filter(|(_, g)| g[3] >= 0.0).map(|(t, _)| t).collect();
        let n = surf.len().max(1) as f64;
        let mean = |k: usize| surf.iter().map(|t| t[k] as f64).sum::<f64>() / n;
        let p = crate::gpu::DisplayParams { view: crate::gpu::View::Tiers, exposure: room.scene.exposure as f32, lux_scale: 1.0, diff_scale: 0.1, diff_floor_lux: 1.0, log_decades: 0.0, contours: false };
        let img = pollster::block_on(r.draw_to_rgba8(&p))?;
        cx.tiers.push((m.label(), img, [mean(0), mean(1), mean(2)]));
    }
    cx.tiers_size = (w0, h0);
    cx.tiers_room = room.name.clone();
    cx.tiers_lums = room.scene.luminaires.len();
    Ok(())
}

/// Per pixel luminance towards the camera (cd/m²) of the renderer's current accumulation: ρE/π with
/// ρ = the G-buffer's reflectance, plus the specular accumulator (0 for the diffuse methods); 0 where
/// no surface is seen.
fn frame_luminance(r: &Renderer, gp: &[[f32; 4]]) -> Result<Vec<f64>, String> {
    let e = pollster::block_on(r.read_illuminance())?;
    let s = pollster::block_on(r.read_specular())?;
    Ok(gp.iter().zip(e.iter().zip(&s)).map(|(g, (e, s))| if g[3] >= 0.0 { g[3] as f64 * *e as f64 / std::f64::consts::PI + *s as f64 } else { 0.0 }).collect())
}

/// The methods of the glossy rooms: `point` (the time base), `cubature` (diffuse only, for contrast),
/// `cubature+ltc` and `auto+ltc`; `specular-reference` is what they are measured against.
pub const GLOSSY_GPU_METHODS: [Method; 4] = [Method::Point, Method::Cubature, Method::CubatureLtc, Method::AutoLtc { tol_permille: crate::shading::auto::DEFAULT_PERMILLE }];

/// The glossy rooms (issue 7, item 7). Accuracy at the first size: per pixel luminance towards the
/// camera (`frame_luminance`) of each method against `specular-reference` accumulated on the GPU —
/// frames in doublings (2, 4, 8, … ≤ 1024; `--quick`: 2) while the next doubling fits a 60 s budget
/// for the frames after the first (the first also computes E, which the later ones keep), its MC
/// noise (the specular term's: E is the first frame's in every frame) estimated from the mean of the
/// first half against the second (their difference has twice the variance of a half, four times that
/// of the whole mean: noise = |first − second|/2). Its
/// row's `nrmse`/`mean_rel`/`max_rel` are that noise estimate and its `ms` the median of its frames.
/// At sampled pixels the GPU reference and `cubature+ltc` are also checked against their CPU twins
/// (notes in the report), and the CPU twins give `evals_per_s`. Speed: each method's pass timed as
/// [`gpu_time`] at every size (the 24-luminaire room at the first size only).
#[allow(clippy::too_many_arguments)]
fn gpu_glossy(cx: &mut Ctx, r: &mut Renderer, qs: Option<&Timer>, rooms: &[GpuRoom], sizes: &[(u32, u32)], quick: bool, frames_opt: Option<u32>, log: &mut dyn FnMut(&str)) -> Result<(), String> {
    let timer = timer_name(qs);
    for room in rooms {
        let (w0, h0) = sizes[0];
        let (gp, gn) = point_gbuffer(r, &room.scene, (w0, h0))?;
        let mut lum_of = Vec::new();
        for m in GLOSSY_GPU_METHODS {
            r.set_method(m);
            r.reset();
            r.accumulate(1)?;
            lum_of.push(frame_luminance(r, &gp)?);
        }
        // the GPU reference, in doublings
        let t0 = Instant::now();
        let (budget_s, max_frames) = if quick { (0.0, 2u32) } else { (60.0, 1024) };
        r.set_method(Method::SpecularReference);
        r.reset();
        let mut ref_ms = vec![timed_frame(r, qs)?];
        let mut first = frame_luminance(r, &gp)?;
        let mut first_spec = pollster::block_on(r.read_specular())?;
        let mut k = 1u32;
        let t_first = t0.elapsed().as_secs_f64();
        let all = loop {
            let tb = Instant::now();
            for _ in 0..k {
                ref_ms.push(timed_frame(r, qs)?);
            }
            let all = frame_luminance(r, &gp)?;
            let all_spec = pollster::block_on(r.read_specular())?;
            let batch_s = tb.elapsed().as_secs_f64();
            k *= 2;
            // the next doubling costs about twice this one (the frames after the first add only the
            // specular samples, specular_reference.wgsl); the budget is for those frames
            if 2 * k > max_frames || t0.elapsed().as_secs_f64() - t_first + 2.0 * batch_s > budget_s {
                break (all, all_spec);
            }
            first = all;
            first_spec = all_spec;
        };
        let (all, all_spec) = all;
        // second half = 2·all − first, so the noise estimate of the mean, (first − second)/2, is first − all
        let noise = sets::errors(&first, &all);
        log(&format!("{}: GPU specular-reference {k} frames in {:.1} s, noise NRMSE {:.4}", room.name, t0.elapsed().as_secs_f64(), noise.nrmse));
        let errs: Vec<Errors> = lum_of.iter().map(|v| sets::errors(v, &all)).collect();
        // the specular term alone: cubature+ltc's against the reference's
        r.set_method(Method::CubatureLtc);
        r.reset();
        r.accumulate(1)?;
        let f64s = |v: Vec<f32>| v.into_iter().map(|x| x as f64).collect::<Vec<f64>>();
        let ltc_spec = f64s(pollster::block_on(r.read_specular())?);
        let all_spec = f64s(all_spec);
        let spec_err = sets::errors(&ltc_spec, &all_spec);
        let spec_noise = sets::errors(&f64s(first_spec), &all_spec);

        // sampled pixels: CPU throughput and the CPU twins
        let mats = room.scene.triangle_materials();
        let eye = room.scene.camera.position;
        // (the CPU reference costs ~ pixels × luminaires: a coarser grid for many luminaires)
        let (sx, sy) = if quick { (8, 5) } else if room.scene.luminaires.len() > 8 { (12, 7) } else { (24, 14) };
        let mut idx = Vec::new();
        for j in 0..sy {
            for i in 0..sx {
                let (x, y) = ((i * w0 as usize + w0 as usize / 2) / sx, (j * h0 as usize + h0 as usize / 2) / sy);
                let k = y * w0 as usize + x;
                if gp[k][3] >= 0.0 {
                    idx.push(k);
                }
            }
        }
        let pts: Vec<(DVec3, DVec3, crate::shading::ggx::Material)> = idx
            .iter()
            .map(|&k| {
                let ti = gn[k][3].max(0.0) as usize;
                let mut m = mats.get(ti).copied().unwrap_or_default();
                m.albedo = gp[k][3] as f64;
                (d3(gp[k]), d3(gn[k]), m)
            })
            .collect();
        let lums: Vec<(&Luminaire, f64)> = room.scene.luminaires.iter().map(|l| (&l.luminaire, l.dimming)).collect();
        let evals = (pts.len() * lums.len()) as f64;
        let mut eps = Vec::new();
        let mut cpu_ltc = Vec::new();
        let _ = crate::shading::ltc::LtcTable::builtin(); // loaded once, before the timing
        for m in GLOSSY_GPU_METHODS {
            let t1 = Instant::now();
            let mut reps = 0;
            let v = loop {
                let v: Vec<f64> = pts.iter().map(|(p, n, mat)| lums.iter().map(|(l, d)| d * shading::luminance(m, l, *p, *n, eye, mat)).sum()).collect();
                reps += 1;
                if quick || t1.elapsed().as_secs_f64() >= 0.05 {
                    break v;
                }
            };
            eps.push(evals * reps as f64 / t1.elapsed().as_secs_f64().max(1e-12));
            if m == Method::CubatureLtc {
                cpu_ltc = v;
            }
        }
        let strata = if quick { 8 } else { shading::specular_reference::STRATA };
        let t1 = Instant::now();
        let cpu_ref: Vec<f64> = pts.iter().map(|(p, n, mat)| lums.iter().map(|(l, d)| d * glossy::reference_luminance(l, *p, *n, eye, mat, strata).0).sum()).collect();
        let ref_eps = evals / t1.elapsed().as_secs_f64().max(1e-12);
        let pick = |v: &[f64]| idx.iter().map(|&k| v[k]).collect::<Vec<f64>>();
        let ltc_i = GLOSSY_GPU_METHODS.iter().position(|m| *m == Method::CubatureLtc).unwrap();
        let check = GlossyCheck {
            room: room.name.clone(),
            frames: k,
            noise,
            ref_vs_cpu: sets::errors(&pick(&all), &cpu_ref),
            ltc_vs_cpu: sets::errors(&pick(&lum_of[ltc_i]), &cpu_ltc),
            spec_err,
            spec_noise,
            vs_cpu: lum_of.iter().map(|v| sets::errors(&pick(v), &cpu_ref)).collect(),
            sampled: pts.len(),
            cpu_strata: strata,
        };
        log(&format!(
            "{}: at {} pixels GPU/CPU specular-reference NRMSE {:.4}, cubature+ltc {:.4} ({:.1} s)",
            room.name,
            check.sampled,
            check.ref_vs_cpu.nrmse,
            check.ltc_vs_cpu.nrmse,
            t1.elapsed().as_secs_f64()
        ));
        if check.ref_vs_cpu.nrmse > 0.1 {
            cx.notes.push(format!(
                "{}: the GPU specular-reference disagrees with the CPU one at {} sampled pixels by NRMSE {:.3} (> 0.1; its own noise estimate: {:.3}): the errors against it are not trustworthy; see the columns against the CPU reference",
                room.name, check.sampled, check.ref_vs_cpu.nrmse, check.noise.nrmse
            ));
        }
        cx.glossy_gpu.push(check);

        for (si, &(w, h)) in sizes.iter().enumerate() {
            if room.name != "office-glossy" && si > 0 {
                continue;
            }
            r.resize(w, h)?;
            r.set_scene(&room.scene)?;
            let frames = if quick { 1 } else { frames_opt.unwrap_or(if qs.is_some() { 10 } else { 30 }) };
            let all_ms = gpu_times(r, &GLOSSY_GPU_METHODS, qs, 1, frames)?;
            for (mi, m) in GLOSSY_GPU_METHODS.iter().enumerate() {
                let (t, timer) = (all_ms[mi], timer_name(qs));
                log(&format!("{} {w}x{h} {:20} {:9.2} ms ({timer}; wall {:.2} ms)", room.name, m.label(), t.ms, t.wall_ms));
                cx.gpu_row(m, &room.name, (w, h), t, timer, eps[mi], errs[mi]);
            }
            if si == 0 {
                let t = median_timing(&ref_ms);
                log(&format!("{} {w}x{h} {:20} {:9.2} ms ({timer}, median of {} frames; wall {:.2} ms)", room.name, "specular-reference", t.ms, ref_ms.len(), t.wall_ms));
                cx.gpu_row(&Method::SpecularReference, &room.name, (w, h), t, timer, ref_eps, noise);
            }
        }
    }
    Ok(())
}

/// Near-field points of the glossy set per luminaire (`--quick`, full).
pub const GLOSSY_POINTS: (usize, usize) = (4, 12);

/// The CPU glossy cases of one luminaire ([`glossy`]): rows `near-field-glossy` (`cubature+ltc`,
/// `cubature` and `cubature-adaptive` ρE/π, `specular-reference`) and `near-field-specular` (the specular term alone:
/// `cubature+ltc`, `specular-reference`). The reference: `specular_reference::STRATA`² samples per
/// MC set (`--quick`: 16², not converged, a completeness check only).
fn near_field_glossy(cx: &mut Ctx, name: &str, lum: &Luminaire, quick: bool, min_s: f64) {
    let n = if quick { GLOSSY_POINTS.0 } else { GLOSSY_POINTS.1 };
    let pts = sets::near_field_set(lum, n, 0x676c_6f73);
    let items = glossy::items(lum, &pts, quick);
    let _ = crate::shading::ltc::LtcTable::builtin(); // loaded once, before the timing
    let strata = if quick { 16 } else { shading::specular_reference::STRATA };
    let o = glossy::evaluate(lum, &items, strata, min_s);
    let ni = items.len();
    let bad = [&o.ltc_total, &o.ltc_spec, &o.alt_total, &o.alt_spec, &o.cub_total, &o.ada_total, &o.ref_total].iter().map(|v| v.iter().filter(|x| !(x.is_finite() && **x >= 0.0)).count()).sum::<usize>();
    if bad > 0 {
        cx.notes.push(format!("near-field-glossy {name}: {bad} non-finite or negative luminances"));
    }
    let eps = |t: f64| ni as f64 / t.max(1e-12);
    let wh = (ni as u32, 1);
    let c = "near-field-glossy";
    cx.row(&Method::CubatureLtc, name, c, wh, o.t_ltc * 1e3, "wall", eps(o.t_ltc), sets::errors(&o.ltc_total, &o.ref_total), "cpu", 0.0);
    let alt = Method::AutoLtc { tol_permille: shading::auto::DEFAULT_PERMILLE };
    cx.row(&alt, name, c, wh, o.t_alt * 1e3, "wall", eps(o.t_alt), sets::errors(&o.alt_total, &o.ref_total), "cpu", 0.0);
    cx.row(&Method::Cubature, name, c, wh, o.t_cub * 1e3, "wall", eps(o.t_cub), sets::errors(&o.cub_total, &o.ref_total), "cpu", 0.0);
    let ada = Method::CubatureAdaptive { levels: shading::cubature_adaptive::DEFAULT_LEVELS };
    cx.row(&ada, name, c, wh, o.t_ada * 1e3, "wall", eps(o.t_ada), sets::errors(&o.ada_total, &o.ref_total), "cpu", 0.0);
    cx.row(&Method::SpecularReference, name, c, wh, o.t_ref * 1e3, "wall", eps(o.t_ref), sets::errors(&o.ref_total, &o.ref_total), "cpu", 0.0);
    let c = "near-field-specular";
    cx.row(&Method::CubatureLtc, name, c, wh, o.t_ltc_spec * 1e3, "wall", eps(o.t_ltc_spec), sets::errors(&o.ltc_spec, &o.ref_spec), "cpu", 0.0);
    cx.row(&alt, name, c, wh, o.t_alt_spec * 1e3, "wall", eps(o.t_alt_spec), sets::errors(&o.alt_spec, &o.ref_spec), "cpu", 0.0);
    cx.row(&Method::SpecularReference, name, c, wh, o.t_ref * 1e3, "wall", eps(o.t_ref), sets::errors(&o.ref_spec, &o.ref_spec), "cpu", 0.0);
    cx.glossy_nf.push((name.to_string(), glossy::breakdown(&items, &o)));
}

fn d3(p: [f32; 4]) -> DVec3 {
    DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)
}

fn write_png(pm: Option<tiny_skia::Pixmap>, path: &Path) -> Result<(), String> {
    let pm = pm.ok_or_else(|| format!("{}: could not draw", path.display()))?;
    pm.save_png(path).map_err(|e| format!("{}: {e}", path.display()))
}

/// Runs the bench; returns the rows.
pub fn run(o: &Options, log: &mut dyn FnMut(&str)) -> Result<Vec<Row>, String> {
    let t_start = Instant::now();
    let root = repo_root();
    std::fs::create_dir_all(&o.out).map_err(|e| format!("{}: {e}", o.out.display()))?;
    let mut cx = Ctx { adapter: "none".into(), date: utc_now(), commit: git_commit(&root), rows: Vec::new(), notes: Vec::new(), glossy_nf: Vec::new(), glossy_gpu: Vec::new(), tiers: Vec::new(), tiers_room: String::new(), tiers_lums: 0, tiers_size: (0, 0) };
    let methods = bench_methods();
    let (mut phs, notes) = sets::load_photometries(&root);
    for n in notes {
        log(&format!("note: {n}"));
        cx.notes.push(n);
    }
    if let Some(names) = &o.luminaires {
        for n in names {
            if !phs.iter().any(|(p, _)| p.eq_ignore_ascii_case(n)) {
                return Err(format!("--luminaires: '{n}' is not a loaded photometric file of tests/data or ../shared/photometry"));
            }
        }
        phs.retain(|(p, _)| names.iter().any(|n| n.eq_ignore_ascii_case(p)));
    } else if o.quick {
        phs.retain(|(n, _)| QUICK_FILES.contains(&n.as_str()));
    }
    if phs.is_empty() {
        return Err("no photometric files found in tests/data".into());
    }
    log(&format!("{} luminaires, {} methods", phs.len(), methods.len()));
    let (n_near, grid_n, min_s) = if o.quick { (8, 4, 0.0) } else { (100, 9, 0.02) };

    // CPU cases per luminaire
    let mut hardest: (f64, String) = (-1.0, String::new());
    for (name, ph) in &phs {
        let lum = sets::posed(ph);
        let l1 = [(&lum, 1.0)];
        let near = sets::near_field_set(&lum, n_near, 0x6e65_6172);
        let t0 = Instant::now();
        cpu_case(&mut cx, &methods, name, "near-field", &l1, &near, min_s);
        let nf = cx.rows.iter().rev().find(|r| r.case == "near-field" && r.method == "cubature").map(|r| r.nrmse).unwrap_or(0.0);
        near_field_glossy(&mut cx, name, &lum, o.quick, min_s);
        if nf > hardest.0 {
            hardest = (nf, name.clone());
        }
        let lp: Vec<(DVec3, DVec3)> = sets::light_plane_set(&lum).into_iter().enumerate().filter(|(i, _)| !o.quick || i % 4 == 0).map(|(_, p)| p).collect();
        cpu_case(&mut cx, &methods, name, "light-plane", &l1, &lp, 0.0);
        let (wl, wp) = work_plane(ph, grid_n);
        let out = cpu_case(&mut cx, &methods, name, "work-plane", &[(&wl, 1.0)], &wp, 0.0);
        let refs = &out.last().unwrap().1;
        let ravg = refs.iter().sum::<f64>() / refs.len() as f64;
        let nrow = cx.rows.len();
        for (k, (_, v)) in out[..out.len() - 1].iter().enumerate() {
            let avg = v.iter().sum::<f64>() / v.len() as f64;
            cx.rows[nrow - methods.len() + k].eavg_rel = if ravg > 0.0 { (avg - ravg).abs() / ravg } else { 0.0 };
        }
        log(&format!("{name}: CPU cases in {:.1} s (cubature near-field NRMSE {nf:.3})", t0.elapsed().as_secs_f64()));
    }

    // GPU cases
    let office_path = root.join("public/scenes/office.json");
    let mut rooms = Vec::new();
    match Scene::load(&office_path) {
        Ok(s) => {
            rooms.push(GpuRoom { name: "office".into(), scene: s.clone() });
            rooms.push(GpuRoom { name: "office-24".into(), scene: office24(&s) });
        }
        Err(e) => cx.notes.push(format!("standard room not loaded: {e}")),
    }
    let mut glossy_rooms = Vec::new();
    match Scene::load(&root.join("public/scenes/office_glossy.json")) {
        Ok(s) => {
            glossy_rooms.push(GpuRoom { name: "office-glossy".into(), scene: s.clone() });
            if !o.quick {
                glossy_rooms.push(GpuRoom { name: "office-glossy-24".into(), scene: office24(&s) });
            }
        }
        Err(e) => cx.notes.push(format!("glossy room not loaded: {e}")),
    }
    let sizes: Vec<(u32, u32)> = o.sizes.clone().unwrap_or_else(|| if o.quick { vec![(64, 36)] } else { vec![(1280, 720), (1920, 1080)] });
    if o.quick {
        rooms.truncate(1);
    }
    let gpu_methods: Vec<Method> = methods.iter().copied().filter(|m| crate::gpu::shaders::method_source(*m).is_some()).collect();
    let t_gpu = Instant::now();
    if let Err(e) = gpu_cases(&mut cx, &gpu_methods, &rooms, &glossy_rooms, &sizes, o.quick, o.frames, o.band_pixels, log) {
        log(&format!("GPU cases skipped: {e}"));
        cx.notes.push(format!("GPU cases skipped: {e}"));
    }

    log(&format!("GPU cases in {:.1} s", t_gpu.elapsed().as_secs_f64()));
    for n in implausible_timestamps(&cx.rows) {
        log(&n);
        cx.notes.push(n);
    }

    // Stability sweeps
    let t_sw = Instant::now();
    let sweep_lums = sweeps::sweep_luminaires(&phs, if o.quick { 2 } else { 7 });
    let sweep_methods: Vec<Method> = methods.iter().copied().filter(|m| *m != Method::Reference).collect();
    let (nd, na) = if o.quick { (7, 5) } else { (41, 19) };
    let (mut dist, mut ang) = (Vec::new(), Vec::new());
    for (n, l) in &sweep_lums {
        let (d, a) = sweeps::sweep(n, l, &sweep_methods, nd, na);
        dist.extend(d);
        ang.extend(a);
    }
    let th1 = sweeps::thresholds(&dist, 0.01);
    let th10 = sweeps::thresholds(&dist, 0.1);
    let labels: Vec<String> = sweep_methods.iter().map(|m| m.label()).collect();
    write_png(charts::sweep_panels("STABILITY: REL. ERROR VS DISTANCE / SIZE", "DISTANCE / SIZE", true, &labels, &dist), &o.out.join("sweep_distance.png"))?;
    write_png(charts::sweep_panels("STABILITY: REL. ERROR VS ANGLE TO THE LIGHT PLANE (DISTANCE = SIZE)", "ANGLE (DEG)", false, &labels, &ang), &o.out.join("sweep_angle.png"))?;
    let sweep_json = serde_json::json!({
        "distance": dist.iter().map(|c| serde_json::json!({"method": c.method, "luminaire": c.luminaire, "x": c.x, "rel": c.rel.iter().map(|r| if r.is_finite() { *r } else { 1e300 }).collect::<Vec<_>>(), "clamped": c.clamped})).collect::<Vec<_>>(),
        "angle": ang.iter().map(|c| serde_json::json!({"method": c.method, "luminaire": c.luminaire, "x": c.x, "rel": c.rel.iter().map(|r| if r.is_finite() { *r } else { 1e300 }).collect::<Vec<_>>(), "clamped": c.clamped})).collect::<Vec<_>>(),
        "thresholds_1pct": th1.iter().map(|(m, k)| serde_json::json!({"method": m, "k": if k.is_finite() { serde_json::json!(k) } else { serde_json::json!(null) }})).collect::<Vec<_>>(),
    });
    std::fs::write(o.out.join("sweeps.json"), serde_json::to_string_pretty(&sweep_json).unwrap()).map_err(|e| e.to_string())?;

    log(&format!("sweeps in {:.1} s", t_sw.elapsed().as_secs_f64()));

    // Chart (b): difference images for the hardest near-field case
    let gw = if o.quick { 8 } else { 40 };
    let (hname, hph) = phs.iter().find(|(n, _)| *n == hardest.1).cloned().unwrap_or_else(|| phs[0].clone());
    let hl = sets::posed(&hph);
    let d = hl.diameter();
    let hgt = 0.05;
    let mut grid = Vec::new();
    for j in 0..gw {
        for i in 0..gw {
            let (u, v) = (-0.75 * d + 1.5 * d * (i as f64 + 0.5) / gw as f64, 0.75 * d - 1.5 * d * (j as f64 + 0.5) / gw as f64);
            grid.push((hl.centroid() + hl.c0 * u + hl.c90 * v + hl.nadir * hgt, -hl.nadir));
        }
    }
    let grefs = reference(&[(&hl, 1.0)], &grid);
    let mut tiles = Vec::new();
    for m in sweep_methods.iter() {
        let v: Vec<f64> = grid.iter().map(|(p, n)| shading::illuminance(*m, &hl, *p, *n)).collect();
        let e = sets::errors(&v, &grefs);
        let rel: Vec<f64> = v.iter().zip(&grefs).map(|(a, b)| if *b > 0.0 { (a - b) / b } else { 0.0 }).collect();
        tiles.push((format!("{} NRMSE {:.1}%", m.label(), 100.0 * e.nrmse), rel));
    }
    write_png(
        charts::difference_tiles(&format!("NEAR FIELD: {hname}, PLANE {:.0} CM BELOW, {:.2} M SQUARE; (E-EREF)/EREF", hgt * 100.0, 1.5 * d), gw, gw, &tiles, 0.5),
        &o.out.join("difference_near_field.png"),
    )?;

    // auto's tiers in office-24, side by side
    if !cx.tiers.is_empty() {
        let labels: Vec<String> = cx.tiers.iter().map(|(l, _, m)| format!("{l}\nGAUSS RULES {:.2}\nNEAR FIELD {:.3}\nCLIPPED POINT {:.3}", m[0], m[1], m[2])).collect();
        let imgs: Vec<&[u8]> = cx.tiers.iter().map(|(_, i, _)| i.as_slice()).collect();
        let title = format!("TIERS OF AUTO, {}: GREEN GAUSS RULES, RED NEAR FIELD, BLUE CLIPPED POINT (LUMINAIRES PER PIXEL)", cx.tiers_room.to_uppercase());
        write_png(charts::image_strip(&title, cx.tiers_size, &imgs, &labels), &o.out.join("auto_tiers.png"))?;
    }

    // Chart (a): error against time
    let labels_all: Vec<String> = methods.iter().map(|m| m.label()).collect();
    let mi = |r: &Row| labels_all.iter().position(|l| *l == r.method).unwrap_or(0);
    let cpu_pts: Vec<(usize, f64, f64)> = cx.rows.iter().filter(|r| r.device == "cpu" && r.method != "reference" && !is_glossy_case(&r.case)).map(|r| (mi(r), 1e6 / r.evals_per_s, r.nrmse)).collect();
    write_png(charts::error_vs_time("ERROR VS TIME, CPU (NEAR-FIELD, LIGHT-PLANE, WORK-PLANE)", "MICROSECONDS PER EVALUATION (ONE LUMINAIRE, ONE POINT)", "NRMSE", &labels_all, &cpu_pts), &o.out.join("error_vs_time_cpu.png"))?;
    // the first size: the one every room and method was timed at
    let big = sizes.first().copied().unwrap_or((0, 0));
    let gpu_pts: Vec<(usize, f64, f64)> = cx.rows.iter().filter(|r| r.device == "gpu" && r.method != "reference" && !is_glossy_case(&r.case) && (r.width, r.height) == big).map(|r| (mi(r), r.ms, r.nrmse)).collect();
    let room_names: Vec<String> = rooms.iter().map(|r| r.name.to_uppercase()).collect();
    write_png(charts::error_vs_time(&format!("ERROR VS TIME, GPU {}X{} ({})", big.0, big.1, room_names.join(", ")), "MS PER FRAME (ILLUMINANCE PASS)", "NRMSE", &labels_all, &gpu_pts), &o.out.join("error_vs_time_gpu.png"))?;
    // Glossy charts: luminance errors against specular-reference
    let gl_cpu: Vec<(usize, f64, f64)> = cx
        .rows
        .iter()
        .filter(|r| r.device == "cpu" && r.method != "specular-reference" && r.case == "near-field-glossy")
        .map(|r| (if r.method == "cubature+ltc" { 0 } else if r.method == "cubature" { 1 } else if r.method == "auto+ltc" { 3 } else { 2 }, 1e6 / r.evals_per_s, r.nrmse))
        .collect();
    let gl_cpu_labels: Vec<String> = ["cubature+ltc", "cubature (rhoE/pi)", "cubature-adaptive (rhoE/pi)", "auto+ltc"].iter().map(|s| s.to_string()).collect();
    write_png(
        charts::error_vs_time("GLOSSY LUMINANCE, CPU, NEAR-FIELD-GLOSSY", "MICROSECONDS PER LUMINANCE EVALUATION (ONE LUMINAIRE)", "NRMSE VS SPECULAR-REFERENCE", &gl_cpu_labels, &gl_cpu),
        &o.out.join("error_vs_time_glossy_cpu.png"),
    )?;
    let gl_labels: Vec<String> = GLOSSY_GPU_METHODS.iter().map(|m| m.label()).collect();
    let gl_gpu: Vec<(usize, f64, f64)> = cx
        .rows
        .iter()
        .filter(|r| r.device == "gpu" && is_glossy_case(&r.case) && (r.width, r.height) == big)
        .filter_map(|r| gl_labels.iter().position(|l| *l == r.method).map(|i| (i, r.ms, r.nrmse)))
        .collect();
    let gl_names: Vec<String> = glossy_rooms.iter().map(|r| r.name.to_uppercase()).collect();
    write_png(
        charts::error_vs_time(&format!("GLOSSY LUMINANCE, GPU {}X{} ({})", big.0, big.1, gl_names.join(", ")), "MS PER FRAME (SHADING PASS)", "NRMSE VS SPECULAR-REFERENCE", &gl_labels, &gl_gpu),
        &o.out.join("error_vs_time_glossy_gpu.png"),
    )?;

    // Results
    std::fs::write(o.out.join("results.json"), serde_json::to_string_pretty(&cx.rows).unwrap()).map_err(|e| e.to_string())?;
    std::fs::write(o.out.join("results.csv"), to_csv(&cx.rows)).map_err(|e| e.to_string())?;
    let md = report(o, &cx, &th1, &th10, &hname, t_start.elapsed().as_secs_f64());
    std::fs::write(o.out.join("benchmarks.md"), &md).map_err(|e| e.to_string())?;
    if o.write_docs {
        let rel = o.out.strip_prefix(&root).unwrap_or(&o.out);
        let md_docs = md.replace("](./", &format!("](../{}/", rel.display()));
        std::fs::write(root.join("docs/benchmarks.md"), md_docs).map_err(|e| e.to_string())?;
    }
    log(&format!("bench done in {:.1} s: {} rows in {}", t_start.elapsed().as_secs_f64(), cx.rows.len(), o.out.display()));
    Ok(cx.rows)
}

/// The glossy section of the report (issue 7, item 7).
fn glossy_report(cx: &Ctx) -> String {
    let rows = &cx.rows;
    let mut s = String::new();
    s += "## Glossy surfaces: `cubature+ltc` against `specular-reference` (issue 7)\n\n";
    let rooms: Vec<String> = {
        let mut v: Vec<String> = rows.iter().filter(|r| r.case.starts_with("office-glossy")).map(|r| r.case.clone()).collect();
        v.dedup();
        v
    };
    if rooms.is_empty() {
        s += "No glossy GPU rows (see the notes).\n\n";
    } else {
        s += "GPU time per frame of the shading pass and the error of the luminance towards the camera over the lit pixels against the GPU `specular-reference` (same adapter, same frames); the last two columns: the same GPU values at the sampled pixels against the CPU `specular-reference` there:\n\n| room | size | method | ms | × point | NRMSE | mean rel | max rel | NRMSE vs CPU ref | max rel vs CPU ref |\n|---|---|---|---|---|---|---|---|---|---|\n";
        let mut ratios = Vec::new();
        let mut auto_ratios = Vec::new();
        for room in &rooms {
            let mut sizes: Vec<(u32, u32)> = rows.iter().filter(|r| r.case == *room).map(|r| (r.width, r.height)).collect();
            sizes.dedup();
            for (w, h) in sizes {
                let f = |m: &str| rows.iter().find(|r| r.case == *room && r.method == m && r.width == w && r.height == h);
                let Some(p) = f("point") else { continue };
                for m in ["point", "cubature", "cubature+ltc", "auto+ltc", "specular-reference"] {
                    if let Some(r) = f(m) {
                        let note = if m == "specular-reference" { " (its noise)" } else { "" };
                        let chk = cx.glossy_gpu.iter().find(|c| c.room == *room);
                        let vc = chk.and_then(|c| if m == "specular-reference" { Some(c.ref_vs_cpu) } else { GLOSSY_GPU_METHODS.iter().position(|x| x.label() == m).and_then(|i| c.vs_cpu.get(i).copied()) });
                        let (a, b) = vc.map(|e| (format!("{:.4}", e.nrmse), format!("{:.3}", e.max_rel))).unwrap_or(("–".into(), "–".into()));
                        s += &format!("| {room} | {w}×{h} | `{m}` | {:.2} | {:.2} | {:.4}{note} | {:.4} | {:.3} | {a} | {b} |\n", r.ms, r.ms / p.ms, r.nrmse, r.mean_rel, r.max_rel);
                    }
                }
                if let Some(c) = f("cubature+ltc") {
                    let vs_cub = f("cubature").map(|q| format!(" (× cubature: {:.2})", c.ms / q.ms)).unwrap_or_default();
                    ratios.push(format!("{:.2}× in {room} at {w}×{h}{vs_cub}", c.ms / p.ms));
                }
                if let Some(a) = f("auto+ltc") {
                    let vs_ltc = f("cubature+ltc").map(|q| format!(" (× cubature+ltc: {:.2})", a.ms / q.ms)).unwrap_or_default();
                    auto_ratios.push(format!("{:.2}× in {room} at {w}×{h}{vs_ltc}", a.ms / p.ms));
                }
            }
        }
        let worst = |m: &str| {
            rows.iter()
                .filter(|r| r.case.starts_with("office-glossy") && r.method == m)
                .filter_map(|c| rows.iter().find(|p| p.case == c.case && p.method == "point" && (p.width, p.height) == (c.width, c.height)).map(|p| c.ms / p.ms))
                .fold(0.0, f64::max)
        };
        let verdict = |w: f64| if w <= 6.0 { "within the goal everywhere" } else { "**over the goal** where above 6×" };
        s += &format!(
            "\nTime ratio `cubature+ltc` / `point` on {} (goal ≤ 6× on the same adapter): {} — {}.\n",
            cx.adapter,
            ratios.join(", "),
            verdict(worst("cubature+ltc"))
        );
        if !auto_ratios.is_empty() {
            s += &format!(
                "\n`auto+ltc` (`auto`'s level of detail for the specular term as well; src/shading/auto_ltc.rs) / `point`: {} — {}.\n",
                auto_ratios.join(", "),
                verdict(worst("auto+ltc"))
            );
        }
        s += "\n";
        for c in &cx.glossy_gpu {
            s += &format!(
                "- {}: GPU `specular-reference` over {} frames, estimated noise NRMSE {:.4} (mean rel {:.4}; half against half). The specular term alone over the frame: `cubature+ltc` NRMSE {:.4}, mean rel {:.4}, max rel {:.3} over {} lit pixels (the reference's noise there: NRMSE {:.4}). At {} sampled pixels, GPU against CPU (`specular-reference` with {}² samples per set): `specular-reference` NRMSE {:.4}, `cubature+ltc` NRMSE {:.2e}.\n",
                c.room, c.frames, c.noise.nrmse, c.noise.mean_rel, c.spec_err.nrmse, c.spec_err.mean_rel, c.spec_err.max_rel, c.spec_err.lit, c.spec_noise.nrmse, c.sampled, c.cpu_strata, c.ref_vs_cpu.nrmse, c.ltc_vs_cpu.nrmse
            );
        }
        s += "\n";
    }
    let get = |m: &str, case: &str| -> Vec<&Row> { rows.iter().filter(|r| r.method == m && r.case == case).collect() };
    if !get("cubature+ltc", "near-field-glossy").is_empty() {
        s += "Near-field glossy set (CPU), mean over luminaires:\n\n| case | method | NRMSE | mean rel | max rel | evals/s (median) |\n|---|---|---|---|---|---|\n";
        for (case, m, what) in [
            ("near-field-glossy", "cubature+ltc", ""),
            ("near-field-glossy", "auto+ltc", ""),
            ("near-field-glossy", "cubature", " (ρE/π, no specular)"),
            ("near-field-glossy", "cubature-adaptive", " (ρE/π, no specular: `cubature+ltc`'s diffuse term)"),
            ("near-field-glossy", "specular-reference", ""),
            ("near-field-specular", "cubature+ltc", " (specular term)"),
            ("near-field-specular", "auto+ltc", " (specular term)"),
            ("near-field-specular", "specular-reference", " (specular term)"),
        ] {
            let v = get(m, case);
            s += &format!(
                "| {case} | `{m}`{what} | {:.4} | {:.4} | {:.3} | {:.3e} |\n",
                mean(v.iter().map(|r| r.nrmse)),
                mean(v.iter().map(|r| r.mean_rel)),
                mean(v.iter().map(|r| r.max_rel)),
                median(v.iter().map(|r| r.evals_per_s).collect())
            );
        }
        s += "\nBy roughness and view (NRMSE, mean over luminaires; the errors over each subset's own lit points):\n\n| roughness | view | `cubature+ltc` specular term | `cubature+ltc` L | `cubature` ρE/π |\n|---|---|---|---|---|\n";
        for ri in 0..glossy::ROUGHNESS.len() {
            for vi in 0..glossy::VIEW_NAMES.len() {
                let sel: Vec<&glossy::Split> = cx.glossy_nf.iter().flat_map(|(_, b)| b.iter()).filter(|b| b.0 == ri && b.1 == vi).collect();
                if sel.is_empty() {
                    continue;
                }
                s += &format!(
                    "| {} | {} | {:.4} | {:.4} | {:.4} |\n",
                    glossy::ROUGHNESS[ri],
                    glossy::VIEW_NAMES[vi],
                    mean(sel.iter().map(|b| b.2.nrmse)),
                    mean(sel.iter().map(|b| b.3.nrmse)),
                    mean(sel.iter().map(|b| b.4.nrmse))
                );
            }
        }
        s += "\n";
    }
    s += "![glossy CPU](./error_vs_time_glossy_cpu.png)\n\n![glossy GPU](./error_vs_time_glossy_gpu.png)\n\n";
    s
}

/// The glossy cases (luminance against `specular-reference`, not illuminance against `reference`).
pub fn is_glossy_case(case: &str) -> bool {
    case.starts_with("near-field-glossy") || case == "near-field-specular" || case.starts_with("office-glossy")
}

fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let v: Vec<f64> = v.collect();
    if v.is_empty() { f64::NAN } else { v.iter().sum::<f64>() / v.len() as f64 }
}

/// A timestamp reading this far under the frame's wall time, on a frame of at least
/// [`SUSPECT_WALL_MS`], is suspect: after a warm-up frame, submission, readback and the wait cost
/// well under a millisecond on the adapters measured, so the GPU's work should fill most of such a
/// frame. On lavapipe an earlier offscreen draw once made `point` read 0.07 ms of timestamps on
/// frames of 15 ms (`auto_tiers_images`). The other cause seen: CPU-side work inside the frame, as a
/// cold first frame has (`--quick` when it timed without a warm-up frame: `point` 0.32 ms on a
/// frame of 7.9 ms; it now warms up as the full bench does);
/// so the bench flags such rows rather than replacing their time.
pub const SUSPECT_RATIO: f64 = 0.05;
pub const SUSPECT_WALL_MS: f64 = 5.0;

/// The GPU rows timed by timestamps whose `ms` is under [`SUSPECT_RATIO`] of their `wall_ms`
/// (≥ [`SUSPECT_WALL_MS`]): one note each, for the report and the log.
pub fn implausible_timestamps(rows: &[Row]) -> Vec<String> {
    rows.iter()
        .filter(|r| r.device == "gpu" && r.timer == "timestamp" && r.wall_ms >= SUSPECT_WALL_MS && !(r.ms >= SUSPECT_RATIO * r.wall_ms))
        .map(|r| {
            format!(
                "{} {}×{} {}: the timestamps read {:.3} ms against {:.2} ms of wall time for the same frames (< {} of it): either they are misread on this adapter or the frames did work outside the GPU; compare `wall_ms`",
                r.case, r.width, r.height, r.method, r.ms, r.wall_ms, SUSPECT_RATIO
            )
        })
        .collect()
}

/// The report's line on the timestamps against the wall clock: over the GPU rows timed by
/// timestamps, the median and range of ms / wall_ms. None without such rows.
fn timestamp_summary(rows: &[Row]) -> Option<String> {
    let mut q: Vec<f64> = rows.iter().filter(|r| r.device == "gpu" && r.timer == "timestamp" && r.wall_ms > 0.0).map(|r| r.ms / r.wall_ms).collect();
    if q.is_empty() {
        return None;
    }
    q.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    let flagged = implausible_timestamps(rows).len();
    Some(format!(
        "Timestamps against wall time: over the {} GPU rows timed by timestamps, `ms` / `wall_ms` is {:.2} in the median ({:.2} to {:.2}); {} read under {} of a wall time of ≥ {} ms{}.\n\n",
        q.len(),
        q[q.len() / 2],
        q[0],
        q[q.len() - 1],
        if flagged == 0 { "none".to_string() } else { flagged.to_string() },
        SUSPECT_RATIO,
        SUSPECT_WALL_MS,
        if flagged == 0 { "" } else { " (see the notes: check those rows' `ms` against their `wall_ms`)" }
    ))
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    v[v.len() / 2]
}

fn report(o: &Options, cx: &Ctx, th1: &[(String, f64)], th10: &[(String, f64)], hardest: &str, secs: f64) -> String {
    let rows = &cx.rows;
    let get = |m: &str, case: &str| -> Vec<&Row> { rows.iter().filter(|r| r.method == m && r.case == case).collect() };
    let mut s = String::new();
    s += "# Benchmarks\n\n";
    s += &format!("Generated by `{}` on {} (commit `{}`), in {:.0} s. GPU adapter: **{}**. CPU rows: one thread of this machine.\n\n", o.command, cx.date, cx.commit, secs, cx.adapter);
    s += "Everything below — numbers, tables and charts — is written by `polylight bench` itself (src/bench/); do not edit by hand.\n\n";
    s += "## Cases and fields\n\n";
    s += "- `near-field`: per luminaire, points 2 cm to 1.5 m from the luminous polygon, normals within 20° of facing it (src/bench/sets.rs).\n";
    s += "- `light-plane`: per luminaire, points on the light plane, 1e-7 m, 1e-5 m and 1 mm off it on both sides, with normals facing it, in it (the horizon) and 1° past it.\n";
    s += "- `work-plane`: per luminaire, 2 m above a 4 m × 4 m work plane; `eavg_rel` = |Eavg − Eavg_ref| / Eavg_ref.\n";
    s += "- GPU sizes, frames: as the command says (defaults 1280×720 and 1920×1080, 10 timed frames with timestamps, 30 without; `office-24` at the first size only; the GPU `reference` (one frame) in `office` at the first size only).\n";
    s += "- `office`: the standard room `public/scenes/office.json` on the GPU; `office-24`: the same room with 24 luminaires (6 × 4 grid). Accuracy at sampled pixels against the CPU `reference` at the pixels' world points; `ms` = GPU time of the illuminance pass per frame (`timer`: `timestamp` = timestamp queries, the sum over the frame's illuminance passes of each one's start to end — not the gaps between the submissions of its bands —, median of the timed frames; `wall` = median submit-to-done wall time over 30 frames after warm-up; the methods of a room and size interleaved in rounds — per round and method one warm-up frame, then the timed one — so that load from elsewhere on the machine falls on all alike).\n";
    s += "- CPU rows (`device` = cpu): `width` × `height` = the number of points evaluated, `ms` = wall time of one pass over them (`near-field`: the methods timed in 5 interleaved rounds, each method's fastest round), `timer` = wall, `evals_per_s` = luminaire-point evaluations per second; `points` (every row) = the lit points or sampled pixels (E_ref > 1 % of the case's largest) that the errors are over; `wall_ms` = on GPU rows the median submit-to-done wall time of the same frames (with timestamps: their readback included), a check on the timestamps (below, before the notes), on CPU rows `ms`.\n";
    s += "- `near-field-glossy` (issue 7): per luminaire, near-field points seen by an eye — the mirror view of the direction to the polygon's closest point, and 30°, 70°, 88° from the normal on its side — on glossy materials (perceptual roughness 0.1, 0.3, 0.6; F₀ 0.04; albedo 0.5); the luminance towards the eye (cd/m²) of `cubature+ltc` and the diffuse-only ρE/π of `cubature` and `cubature-adaptive` against `specular-reference` converged on the CPU (src/bench/glossy.rs). `near-field-specular`: the specular term alone (albedo 0). `evals_per_s` = luminance evaluations per second.\n";
    s += "- `office-glossy`: `public/scenes/office_glossy.json` on the GPU (`office-glossy-24`: the same room with 24 luminaires, first size only): per pixel luminance towards the camera of `point`, `cubature` (ρE/π) and `cubature+ltc` against `specular-reference` accumulated on the GPU (its E from its first frame, the specular term over all of them); the `specular-reference` row's errors are its own estimated MC noise and its `ms` the median of its frames, nearly all of them after the first (which also computes E).\n";
    s += "- `nrmse` = √(Σ(E − E_ref)²/Σ E_ref²); `mean_rel`, `max_rel` over the lit points (E_ref > 1 % of the case's largest); the glossy cases the same with luminance for E.\n\n";

    s += "## cubature-adaptive against cubature (near-field set)\n\n";
    let ratio_stats = |m: &str, base: &str, case: &str| -> (f64, f64, f64, f64) {
        let a = get(m, case);
        let b = get(base, case);
        let mut rs = Vec::new();
        let mut ts = Vec::new();
        for r in &a {
            if let Some(q) = b.iter().find(|x| x.luminaire == r.luminaire) {
                if q.nrmse > 0.0 {
                    rs.push(r.nrmse / q.nrmse);
                }
                ts.push(q.evals_per_s / r.evals_per_s);
            }
        }
        let ma = mean(a.iter().map(|r| r.nrmse));
        let mb = mean(b.iter().map(|r| r.nrmse));
        let worst = rs.iter().copied().fold(0.0, f64::max);
        (ma / mb, median(rs), median(ts), worst)
    };
    s += "| method | mean NRMSE / cubature's | median per-luminaire NRMSE ratio | worst per-luminaire ratio | CPU time / cubature's (median) |\n|---|---|---|---|---|\n";
    for m in ["cubature-adaptive:0", "cubature-adaptive:1", "cubature-adaptive", "cubature-dotout"].into_iter().chain(AUTO_ROWS).chain(["point"]) {
        if get(m, "near-field").is_empty() {
            continue;
        }
        let (a, b, t, w) = ratio_stats(m, "cubature", "near-field");
        s += &format!("| `{m}` | {a:.3} | {b:.3} | {w:.3} | {t:.2} |\n");
    }
    // the goals of issue 6, item 4 (near-field set): half of cubature's NRMSE at ≤ 1.5× its time, a quarter at ≤ 3×
    {
        let mut parts = Vec::new();
        for (m, frac, tmax) in [("cubature-adaptive:1", 0.5, 1.5), ("cubature-adaptive", 0.25, 3.0)] {
            if !get(m, "near-field").is_empty() {
                let (a, _, t, _) = ratio_stats(m, "cubature", "near-field");
                let met = a <= frac && t <= tmax;
                parts.push(format!("`{m}` {a:.3}× the NRMSE at {t:.2}× the time (goal ≤ {frac}× at ≤ {tmax}×) — {}", if met { "met" } else { "**not met**" }));
            }
        }
        if !parts.is_empty() {
            s += &format!("\nGoals of issue 6, item 4 (near-field set, CPU): {}.\n", parts.join("; "));
        }
    }
    s += "\nGPU time per frame against `cubature` (same adapter):\n\n| room | size | method | ms | × cubature | × point | NRMSE | cubature's NRMSE |\n|---|---|---|---|---|---|---|---|\n";
    for room in ["office", "office-24"] {
        let sizes: Vec<(u32, u32)> = {
            let mut v: Vec<(u32, u32)> = rows.iter().filter(|r| r.case == room).map(|r| (r.width, r.height)).collect();
            v.dedup();
            v
        };
        for (w, h) in sizes {
            let f = |m: &str| rows.iter().find(|r| r.case == room && r.method == m && r.width == w && r.height == h);
            let (Some(c), Some(p)) = (f("cubature"), f("point")) else { continue };
            for m in ["point", "cubature", "cubature-adaptive:1", "cubature-adaptive"].into_iter().chain(AUTO_ROWS) {
                if let Some(r) = f(m) {
                    s += &format!("| {room} | {w}×{h} | `{m}` | {:.2} | {:.2} | {:.2} | {:.4} | {:.4} |\n", r.ms, r.ms / c.ms, r.ms / p.ms, r.nrmse, c.nrmse);
                }
            }
        }
    }
    // the goal of issue 6, item 3: auto at ≤ 1.5× point's time with cubature's error, office-24
    {
        let f = |m: &str| rows.iter().find(|r| r.case == "office-24" && r.method == m);
        if let (Some(p), Some(c)) = (f("point"), f("cubature")) {
            s += &format!("\nGoal of issue 6 (`auto` at ≤ 1.5× the time of `point` with cubature's error, office-24 at {}×{}): ", p.width, p.height);
            let parts: Vec<String> = AUTO_ROWS
                .iter()
                .filter_map(|m| f(m))
                .map(|a| {
                    let met = a.ms <= 1.5 * p.ms && a.nrmse <= c.nrmse;
                    format!("`{}` {:.2}× point, NRMSE {:.4} against cubature's {:.4} — {}", a.method, a.ms / p.ms, a.nrmse, c.nrmse, if met { "met" } else { "**not met**" })
                })
                .collect();
            s += &parts.join("; ");
            s += ".\n";
        }
    }
    s += "\n## Work-plane average illuminance (|Eavg − Eavg_ref| / Eavg_ref)\n\n| luminaire | point | cubature | cubature-adaptive:1 | cubature-adaptive | auto |\n|---|---|---|---|---|---|\n";
    let mut worst_ca: f64 = 0.0;
    for r in get("cubature", "work-plane") {
        let f = |m: &str| rows.iter().find(|x| x.case == "work-plane" && x.method == m && x.luminaire == r.luminaire).map(|x| x.eavg_rel).unwrap_or(f64::NAN);
        worst_ca = worst_ca.max(f("cubature-adaptive"));
        s += &format!("| {} | {:.2}% | {:.2}% | {:.2}% | {:.2}% | {:.2}% |\n", r.luminaire, 100.0 * f("point"), 100.0 * f("cubature"), 100.0 * f("cubature-adaptive:1"), 100.0 * f("cubature-adaptive"), 100.0 * f("auto"));
    }
    s += &format!("\nWorst `cubature-adaptive` work-plane Eavg error: {:.2} %.\n\n", 100.0 * worst_ca);
    s += "## Mean over luminaires, per case\n\n| method | near-field NRMSE | near-field max rel | light-plane NRMSE | work-plane NRMSE | CPU evals/s (near-field, median) |\n|---|---|---|---|---|---|\n";
    for m in bench_methods() {
        let l = m.label();
        s += &format!(
            "| `{l}` | {:.4} | {:.3} | {:.4} | {:.4} | {:.3e} |\n",
            mean(get(&l, "near-field").iter().map(|r| r.nrmse)),
            mean(get(&l, "near-field").iter().map(|r| r.max_rel)),
            mean(get(&l, "light-plane").iter().map(|r| r.nrmse)),
            mean(get(&l, "work-plane").iter().map(|r| r.nrmse)),
            median(get(&l, "near-field").iter().map(|r| r.evals_per_s).collect())
        );
    }
    s += &glossy_report(cx);
    s += "\n## Stability sweeps and the thresholds of `auto`\n\n";
    s += "Distance from which each method stays within 1 % (10 %) of `reference` for every sweep luminaire (× the luminaire's size; ∞: never within 0.01–100):\n\n| method | 1 % | 10 % |\n|---|---|---|\n";
    for ((m, k1), (_, k10)) in th1.iter().zip(th10) {
        let f = |k: &f64| if k.is_finite() { format!("{k:.2}") } else { "∞".into() };
        s += &format!("| `{m}` | {} | {} |\n", f(k1), f(k10));
    }
    s += "\nThe thresholds differ by luminaire far more than by method (a spot's beam edge needs ≥ 30 × its size for 1 %), so `auto` measures its own per luminaire (src/shading/auto.rs: the error against `reference` of `point`, the four-node `gauss4` rule, the degree-5 `gauss5` rule and `cubature-adaptive` with one and two levels at 17 distances, per side of the light plane and elevation bin; per distance cell and level of 1, 3, 10 and 30 % the cheapest within it, else the most accurate) rather than using one global k, and spends that error per pixel by each luminaire's share of the point-light pre-pass (a per-pixel RMS budget of 1 %).\n\n";
    s += "![distance sweep](./sweep_distance.png)\n\n![angle sweep](./sweep_angle.png)\n\n";
    s += "## Error against time\n\n![CPU](./error_vs_time_cpu.png)\n\n![GPU](./error_vs_time_gpu.png)\n\n";
    s += &format!("## Difference images, hardest near-field case ({hardest})\n\n![difference](./difference_near_field.png)\n\n");
    if !cx.tiers.is_empty() {
        s += &format!("## Where `auto` spends its time: its tiers in {} ({}×{})\n\n", cx.tiers_room, cx.tiers_size.0, cx.tiers_size.1);
        s += "The tiers view (`polylight render --method auto --view tiers`, the page's *tiers*): per pixel, over a dim picture, green for the luminaires a Gauss rule (gauss4, gauss5) took, red for the near field (cubature-adaptive), blue for the clipped point, each full at four luminaires; grey where every luminaire was a point light or culled.\n\n![auto's tiers](./auto_tiers.png)\n\n| method | Gauss rules | near field | clipped point |\n|---|---|---|---|\n";
        for (l, _, m) in &cx.tiers {
            s += &format!("| `{l}` | {:.3} | {:.3} | {:.3} |\n", m[0], m[1], m[2]);
        }
        s += &format!("\n(luminaires per surface pixel, of {})\n\n", cx.tiers_lums);
    }
    if let Some(t) = timestamp_summary(&cx.rows) {
        s += &t;
    }
    if !cx.notes.is_empty() {
        s += "## Notes\n\n";
        for n in &cx.notes {
            s += &format!("- {n}\n");
        }
    }
    s += "\nRaw rows: `results.json`, `results.csv`; sweeps: `sweeps.json`.\n";
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gpu_row(ms: f64, wall_ms: f64, timer: &str) -> Row {
        Row {
            method: "point".into(),
            luminaire: "office".into(),
            case: "office".into(),
            width: 256,
            height: 144,
            ms,
            timer: timer.into(),
            evals_per_s: 1.0,
            nrmse: 0.0,
            max_rel: 0.0,
            adapter: "a".into(),
            date: "d".into(),
            commit: "c".into(),
            mean_rel: 0.0,
            device: "gpu".into(),
            eavg_rel: 0.0,
            points: 1,
            wall_ms,
        }
    }

    /// The lavapipe misreading (0.07 ms of timestamps on a 15 ms frame) is flagged; a fast GPU's
    /// small pass on a short frame, a plausible ratio, the wall timer and CPU rows are not.
    #[test]
    fn misread_timestamps_are_flagged() {
        let mut cpu = gpu_row(0.01, 10.0, "wall");
        cpu.device = "cpu".into();
        let rows = vec![gpu_row(0.07, 15.0, "timestamp"), gpu_row(0.05, 0.6, "timestamp"), gpu_row(12.0, 15.0, "timestamp"), gpu_row(0.07, 15.0, "wall"), cpu, gpu_row(f64::NAN, 8.0, "timestamp")];
        let notes = implausible_timestamps(&rows);
        assert_eq!(notes.len(), 2, "{notes:?}");
        assert!(notes[0].starts_with("office 256×144 point: the timestamps read 0.070 ms against 15.00 ms"), "{}", notes[0]);
        let s = timestamp_summary(&rows).unwrap();
        assert!(s.contains("over the 4 GPU rows timed by timestamps") && s.contains("; 2 read under 0.05"), "{s}");
        assert!(timestamp_summary(&rows[3..5]).is_none());
        assert!(timestamp_summary(&rows[1..3]).unwrap().contains("none read under"));
    }
}
