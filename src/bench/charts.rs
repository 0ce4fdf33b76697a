//! The bench's charts (tiny-skia PNG, labels with [`crate::raster::font::draw_text`]):
//! (a) error against time, log axes, one point per luminaire and case, the Pareto front marked;
//! (b) difference images of each method against the reference; (c) the stability sweeps with the
//! regions where a method fails shaded.
use super::sweeps::Curve;
use crate::raster::font::{draw_text, text_height, text_width};
use crate::raster::polyline;
use tiny_skia::{Color, Paint, PathBuilder, Pixmap, Rect, Stroke, Transform};

/// A distinct colour per method index.
pub fn method_colour(i: usize) -> Color {
    const P: [(u8, u8, u8); 16] = [
        (31, 119, 180),
        (255, 127, 14),
        (44, 160, 44),
        (214, 39, 40),
        (148, 103, 189),
        (140, 86, 75),
        (227, 119, 194),
        (127, 127, 127),
        (188, 189, 34),
        (23, 190, 207),
        (0, 0, 0),
        (255, 0, 160),
        (0, 90, 50),
        (120, 120, 255),
        (170, 110, 0),
        (0, 160, 120),
    ];
    let (r, g, b) = P[i % P.len()];
    Color::from_rgba8(r, g, b, 255)
}

fn paint(c: Color) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color(c);
    p.anti_alias = true;
    p
}

fn rect(pm: &mut Pixmap, x: f32, y: f32, w: f32, h: f32, c: Color) {
    if let Some(r) = Rect::from_xywh(x, y, w.max(0.5), h.max(0.5)) {
        pm.fill_rect(r, &paint(c), Transform::identity(), None);
    }
}

fn dot(pm: &mut Pixmap, x: f32, y: f32, r: f32, c: Color) {
    if let Some(path) = PathBuilder::from_circle(x, y, r) {
        pm.fill_path(&path, &paint(c), tiny_skia::FillRule::Winding, Transform::identity(), None);
    }
}

const DARK: Color = Color::BLACK;
fn grid_colour() -> Color {
    Color::from_rgba8(225, 225, 225, 255)
}

/// A plot frame with log or linear axes mapping data to pixels.
struct Frame {
    x0: f32,
    y0: f32,
    w: f32,
    h: f32,
    xr: (f64, f64),
    yr: (f64, f64),
    xlog: bool,
    ylog: bool,
}

impl Frame {
    fn tx(&self, v: f64) -> f32 {
        let (a, b) = self.xr;
        let t = if self.xlog { (v.max(1e-300).log10() - a.log10()) / (b.log10() - a.log10()) } else { (v - a) / (b - a) };
        self.x0 + (t.clamp(-0.02, 1.02) as f32) * self.w
    }
    fn ty(&self, v: f64) -> f32 {
        let (a, b) = self.yr;
        let t = if self.ylog { (v.max(1e-300).log10() - a.log10()) / (b.log10() - a.log10()) } else { (v - a) / (b - a) };
        self.y0 + self.h - (t.clamp(-0.02, 1.02) as f32) * self.h
    }
    fn axes(&self, pm: &mut Pixmap, xlabel: &str, ylabel: &str) {
        let s = 1;
        rect(pm, self.x0, self.y0, self.w, self.h, Color::WHITE);
        let ticks = |r: (f64, f64), log: bool| -> Vec<f64> {
            if log {
                let (a, b) = (r.0.log10().floor() as i32, r.1.log10().ceil() as i32);
                (a..=b).map(|e| 10f64.powi(e)).filter(|v| *v >= r.0 * 0.999 && *v <= r.1 * 1.001).collect()
            } else {
                let step = crate::gpu::colormap::nice_ceil((r.1 - r.0) / 6.0);
                let mut v = Vec::new();
                let mut x = (r.0 / step).ceil() * step;
                while x <= r.1 + 1e-9 {
                    v.push(x);
                    x += step;
                }
                v
            }
        };
        for t in ticks(self.xr, self.xlog) {
            let x = self.tx(t);
            polyline(pm, &[(x, self.y0), (x, self.y0 + self.h)], grid_colour(), 1.0);
            let l = fmt_tick(t);
            draw_text(pm, &l, x - text_width(&l, s) as f32 / 2.0, self.y0 + self.h + 4.0, s, DARK);
        }
        for t in ticks(self.yr, self.ylog) {
            let y = self.ty(t);
            polyline(pm, &[(self.x0, y), (self.x0 + self.w, y)], grid_colour(), 1.0);
            let l = fmt_tick(t);
            draw_text(pm, &l, self.x0 - text_width(&l, s) as f32 - 4.0, y - text_height(s) as f32 / 2.0, s, DARK);
        }
        polyline(pm, &[(self.x0, self.y0), (self.x0, self.y0 + self.h), (self.x0 + self.w, self.y0 + self.h)], DARK, 1.0);
        draw_text(pm, xlabel, self.x0 + self.w / 2.0 - text_width(xlabel, s) as f32 / 2.0, self.y0 + self.h + 16.0, s, DARK);
        draw_text(pm, ylabel, self.x0, self.y0 - text_height(s) as f32 - 4.0, s, DARK);
    }
}

fn fmt_tick(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 1e4 || v.abs() < 1e-2 {
        format!("1E{}", v.log10().round() as i32)
    } else if v.fract() == 0.0 {
        format!("{v:.0}")
    } else {
        format!("{v}")
    }
}

fn range(vals: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let v: Vec<f64> = vals.filter(|x| x.is_finite() && (!log || *x > 0.0)).collect();
    if v.is_empty() {
        return if log { (1e-3, 1.0) } else { (0.0, 1.0) };
    }
    let (lo, hi) = (v.iter().copied().fold(f64::INFINITY, f64::min), v.iter().copied().fold(0.0f64, f64::max));
    if log {
        let lo = 10f64.powf(lo.log10().floor());
        let hi = 10f64.powf(hi.log10().ceil());
        (lo, if hi > lo { hi } else { lo * 10.0 })
    } else {
        (lo.min(0.0), if hi > lo { hi } else { lo + 1.0 })
    }
}

/// Chart (a): error (y) against time (x), log axes; `pts` = (method index, x, y); the Pareto front
/// (no other point both faster and more accurate) drawn as a staircase and its points ringed.
pub fn error_vs_time(title: &str, xlabel: &str, ylabel: &str, methods: &[String], pts: &[(usize, f64, f64)]) -> Option<Pixmap> {
    let (w, h) = (900u32, 620u32);
    let mut pm = Pixmap::new(w, h)?;
    pm.fill(Color::from_rgba8(250, 250, 250, 255));
    let ok: Vec<(usize, f64, f64)> = pts.iter().copied().filter(|p| p.1 > 0.0 && p.1.is_finite() && p.2.is_finite()).map(|(m, x, y)| (m, x, y.max(1e-6))).collect();
    let f = Frame { x0: 80.0, y0: 40.0, w: 600.0, h: 520.0, xr: range(ok.iter().map(|p| p.1), true), yr: range(ok.iter().map(|p| p.2), true), xlog: true, ylog: true };
    draw_text(&mut pm, title, 80.0, 10.0, 2, DARK);
    f.axes(&mut pm, xlabel, ylabel);
    for &(m, x, y) in &ok {
        dot(&mut pm, f.tx(x), f.ty(y), 3.0, method_colour(m));
    }
    // Pareto front: sorted by time, keep the points that improve the best error so far
    let mut sorted = ok.clone();
    sorted.sort_by(|a, b| a.1.partial_cmp(&b.1).unwrap().then(a.2.partial_cmp(&b.2).unwrap()));
    let mut front: Vec<(f64, f64)> = Vec::new();
    for p in &sorted {
        if front.last().is_none_or(|l| p.2 < l.1) {
            front.push((p.1, p.2));
        }
    }
    let mut stair = Vec::new();
    for (i, p) in front.iter().enumerate() {
        if i > 0 {
            stair.push((f.tx(p.0), f.ty(front[i - 1].1)));
        }
        stair.push((f.tx(p.0), f.ty(p.1)));
    }
    polyline(&mut pm, &stair, DARK, 1.5);
    for p in &front {
        if let Some(path) = PathBuilder::from_circle(f.tx(p.0), f.ty(p.1), 6.0) {
            pm.stroke_path(&path, &paint(DARK), &Stroke { width: 1.2, ..Default::default() }, Transform::identity(), None);
        }
    }
    // legend
    let mut y = 50.0;
    for (i, m) in methods.iter().enumerate() {
        dot(&mut pm, 700.0, y + 3.0, 4.0, method_colour(i));
        draw_text(&mut pm, m, 710.0, y, 1, DARK);
        y += 14.0;
    }
    polyline(&mut pm, &[(694.0, y + 4.0), (706.0, y + 4.0)], DARK, 1.5);
    draw_text(&mut pm, "PARETO FRONT", 710.0, y, 1, DARK);
    Some(pm)
}

/// Signed relative difference → colour (blue below, red above the reference, white equal), full
/// colour at ±`scale`.
fn diff_colour(d: f64, scale: f64) -> Color {
    if !d.is_finite() {
        return Color::from_rgba8(255, 0, 255, 255);
    }
    let [r, g, b] = crate::gpu::colormap::difference((d / scale).clamp(-1.0, 1.0) as f32);
    Color::from_rgba8((r * 255.0) as u8, (g * 255.0) as u8, (b * 255.0) as u8, 255)
}

/// Chart (b): one tile per method of the signed relative difference (E − E_ref)/E_ref on a grid of
/// `gw` × `gh` points (row-major, top row first), colour scale ±`scale`; labels with NRMSE.
pub fn difference_tiles(title: &str, gw: usize, gh: usize, tiles: &[(String, Vec<f64>)], scale: f64) -> Option<Pixmap> {
    let px = (240 / gw.max(1)).max(1);
    let (tw, th) = ((gw * px) as u32, (gh * px) as u32);
    let cols = 4usize;
    let rows = tiles.len().div_ceil(cols);
    let (w, h) = (cols as u32 * (tw + 20) + 20, rows as u32 * (th + 34) + 80);
    let mut pm = Pixmap::new(w, h)?;
    pm.fill(Color::from_rgba8(250, 250, 250, 255));
    draw_text(&mut pm, title, 20.0, 10.0, 1, DARK);
    for (k, (label, d)) in tiles.iter().enumerate() {
        let (cx, cy) = ((k % cols) as u32 * (tw + 20) + 20, (k / cols) as u32 * (th + 34) + 44);
        draw_text(&mut pm, label, cx as f32, cy as f32 - 12.0, 1, DARK);
        for j in 0..gh {
            for i in 0..gw {
                let v = d.get(j * gw + i).copied().unwrap_or(f64::NAN);
                rect(&mut pm, (cx as usize + i * px) as f32, (cy as usize + j * px) as f32, px as f32, px as f32, diff_colour(v, scale));
            }
        }
    }
    // scale bar
    let (bx, by) = (20.0, h as f32 - 24.0);
    for i in 0..200 {
        let s = (i as f64 / 199.0) * 2.0 - 1.0;
        rect(&mut pm, bx + i as f32, by, 1.0, 10.0, diff_colour(s * scale, scale));
    }
    let l = format!("-{:.0}%", scale * 100.0);
    draw_text(&mut pm, &l, bx, by - 10.0, 1, DARK);
    draw_text(&mut pm, "0", bx + 98.0, by - 10.0, 1, DARK);
    let l = format!("+{:.0}%", scale * 100.0);
    draw_text(&mut pm, &l, bx + 190.0, by - 10.0, 1, DARK);
    draw_text(&mut pm, "(E - EREF)/EREF; MAGENTA: NOT FINITE", bx + 220.0, by, 1, DARK);
    Some(pm)
}

/// Rendered frames (RGBA8 of `size` each) side by side under a title, each under its label (lines
/// split at '\n'); a column is as wide as its frame or its longest label line.
pub fn image_strip(title: &str, size: (u32, u32), imgs: &[&[u8]], labels: &[String]) -> Option<Pixmap> {
    let (iw, ih) = size;
    let lines: Vec<Vec<String>> = (0..imgs.len()).map(|k| labels.get(k).map(|l| l.to_uppercase().split('\n').map(str::to_string).collect()).unwrap_or_default()).collect();
    let nl = lines.iter().map(|l| l.len()).max().unwrap_or(0) as u32;
    let lh = text_height(1) + 4;
    let cols: Vec<u32> = lines.iter().map(|l| l.iter().map(|t| text_width(t, 1)).max().unwrap_or(0).max(iw)).collect();
    let top = 30 + nl * lh;
    let w = (cols.iter().map(|c| c + 20).sum::<u32>() + 20).max(text_width(title, 1) + 40);
    let h = top + ih + 20;
    let mut pm = Pixmap::new(w, h)?;
    pm.fill(Color::from_rgba8(250, 250, 250, 255));
    draw_text(&mut pm, title, 20.0, 10.0, 1, DARK);
    let mut x0 = 20u32;
    for (k, img) in imgs.iter().enumerate() {
        for (j, t) in lines[k].iter().enumerate() {
            draw_text(&mut pm, t, x0 as f32, (28 + j as u32 * lh) as f32, 1, DARK);
        }
        let data = pm.data_mut();
        for y in 0..ih {
            for x in 0..iw {
                let s = ((y * iw + x) * 4) as usize;
                let d = (((y + top) * w + x0 + x) * 4) as usize;
                if let (Some(src), true) = (img.get(s..s + 4), d + 4 <= data.len()) {
                    data[d..d + 3].copy_from_slice(&src[..3]);
                    data[d + 3] = 255;
                }
            }
        }
        x0 += cols[k] + 20;
    }
    Some(pm)
}

/// Chart (c): one panel per method, relative error (log) against the abscissa (log distance / size,
/// or linear angle), one curve per luminaire; shaded: where any luminaire's error exceeds 10 % (red)
/// and where a method returned 0 under a lit reference (clamped: grey).
pub fn sweep_panels(title: &str, xlabel: &str, xlog: bool, methods: &[String], curves: &[Curve]) -> Option<Pixmap> {
    let cols = 4usize;
    let rows = methods.len().div_ceil(cols);
    let (pw, ph) = (260.0f32, 170.0f32);
    let (w, h) = ((cols as f32 * (pw + 70.0) + 30.0) as u32, (rows as f32 * (ph + 60.0) + 70.0) as u32);
    let mut pm = Pixmap::new(w, h)?;
    pm.fill(Color::from_rgba8(250, 250, 250, 255));
    draw_text(&mut pm, title, 20.0, 10.0, 2, DARK);
    let mut lums: Vec<String> = Vec::new();
    for c in curves {
        if !lums.contains(&c.luminaire) {
            lums.push(c.luminaire.clone());
        }
    }
    for (k, m) in methods.iter().enumerate() {
        let (x0, y0) = (70.0 + (k % cols) as f32 * (pw + 70.0), 50.0 + (k / cols) as f32 * (ph + 60.0));
        let cs: Vec<&Curve> = curves.iter().filter(|c| &c.method == m).collect();
        let Some(c0) = cs.first() else { continue };
        let xr = (c0.x[0].max(if xlog { 1e-300 } else { f64::MIN }), *c0.x.last().unwrap());
        let f = Frame { x0, y0, w: pw, h: ph, xr, yr: (1e-5, 10.0), xlog, ylog: true };
        f.axes(&mut pm, xlabel, &format!("{m}: REL. ERROR"));
        // shading per abscissa interval
        for i in 0..c0.x.len() {
            let bad = cs.iter().any(|c| !(c.rel[i] <= 0.1));
            let cl = cs.iter().any(|c| c.clamped[i]);
            if bad || cl {
                let xa = if i == 0 { c0.x[0] } else if xlog { (c0.x[i - 1] * c0.x[i]).sqrt() } else { 0.5 * (c0.x[i - 1] + c0.x[i]) };
                let xb = if i + 1 == c0.x.len() { c0.x[i] } else if xlog { (c0.x[i] * c0.x[i + 1]).sqrt() } else { 0.5 * (c0.x[i] + c0.x[i + 1]) };
                let col = if cl { Color::from_rgba8(150, 150, 150, 110) } else { Color::from_rgba8(255, 80, 80, 60) };
                rect(&mut pm, f.tx(xa), y0, f.tx(xb) - f.tx(xa), ph, col);
            }
        }
        polyline(&mut pm, &[(x0, f.ty(0.1)), (x0 + pw, f.ty(0.1))], Color::from_rgba8(200, 0, 0, 255), 1.0);
        polyline(&mut pm, &[(x0, f.ty(0.01)), (x0 + pw, f.ty(0.01))], Color::from_rgba8(0, 140, 0, 255), 1.0);
        for c in &cs {
            let li = lums.iter().position(|l| *l == c.luminaire).unwrap_or(0);
            let pts: Vec<(f32, f32)> = c.x.iter().zip(&c.rel).map(|(x, r)| (f.tx(*x), f.ty(if r.is_finite() { r.max(1e-5) } else { 10.0 }))).collect();
            polyline(&mut pm, &pts, method_colour(li), 1.2);
        }
    }
    // legend of luminaires
    let mut x = 20.0;
    let y = h as f32 - 16.0;
    for (i, l) in lums.iter().enumerate() {
        polyline(&mut pm, &[(x, y + 3.0), (x + 12.0, y + 3.0)], method_colour(i), 2.0);
        draw_text(&mut pm, l, x + 16.0, y, 1, DARK);
        x += 24.0 + text_width(l, 1) as f32;
    }
    draw_text(&mut pm, "RED: ERROR > 10%   GREY: 0 WHERE THE REFERENCE IS LIT (CLAMPED)   LINES: 10% AND 1%", 20.0, y - 16.0, 1, DARK);
    Some(pm)
}
