//! The polar intensity diagram (C0–C180 and C90–C270), drawn with tiny-skia.
//!
//! Layout as in manufacturers' data sheets: the nadir (γ = 0°) points down, the C0 half-plane is drawn to
//! the right and C180 to the left (C90 right, C270 left for the second curve); rings are intensity in cd,
//! spokes every 30° of γ.
use crate::photometry::Photometry;
use crate::raster::font::{draw_text, text_height, text_width};
use std::path::Path;
use tiny_skia::{Color, Paint, PathBuilder, Pixmap, Stroke, Transform};

/// A "nice" ring spacing (1, 2 or 5 × 10ⁿ) giving about four rings up to `max`.
pub fn nice_step(max: f64) -> f64 {
    if !(max > 0.0) {
        return 1.0;
    }
    let raw = max / 4.0;
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    let k = if m <= 1.5 { 1.0 } else if m <= 3.5 { 2.0 } else if m <= 7.5 { 5.0 } else { 10.0 };
    k * p
}

/// A ring's intensity k·step as its label: thousands as K from 10 000 on, below 1 cd with the
/// decimals the step has (k·step in floating point would print 0.6000000000000001).
fn fmt_cd(v: f64, step: f64) -> String {
    if v >= 10000.0 && (v / 1000.0).fract() == 0.0 {
        format!("{}K", v / 1000.0)
    } else if step >= 1.0 {
        format!("{v:.0}")
    } else {
        let decimals = (-step.log10().floor()).clamp(0.0, 12.0) as usize;
        format!("{v:.decimals$}")
    }
}

/// The scale's labels in an s × s image, each (text, x, y of its top-left corner): the units in the
/// top right corner, the rings' intensities just inside the rings beside the upward spoke (inside,
/// so the outermost one stays clear of the 180° label above the circle), and the angles of the
/// spokes outside the circle. (The legend, two lines in the top left corner, is drawn beside them.)
fn labels(s: f32, cx: f32, cy: f32, radius: f32, scale: u32, step: f64, rings: i32) -> Vec<(String, f32, f32)> {
    let mut out = Vec::new();
    let lh = line_height(scale);
    for (i, unit) in ["CD", "GAMMA DEG"].into_iter().enumerate() {
        out.push((unit.to_string(), s - text_width(unit, scale) as f32 - 8.0, corner_line_y(i, scale)));
    }
    // every ring, or every second or third where they lie closer than a line (the outermost always)
    let stride = ((lh / (radius / rings as f32)).ceil() as i32).max(1);
    for k in (1..=rings).filter(|k| (rings - k) % stride == 0) {
        let r = radius * k as f32 / rings as f32;
        out.push((fmt_cd(step * k as f64, step), cx + 4.0 + 2.0 * scale as f32, cy - r + 2.0 * scale as f32));
    }
    for (deg, text) in [(0.0f32, "0"), (30.0, "30"), (60.0, "60"), (90.0, "90"), (120.0, "120"), (150.0, "150"), (180.0, "180")] {
        for side in [-1.0f32, 1.0] {
            if side < 0.0 && (deg == 0.0 || deg == 180.0) {
                continue;
            }
            let a = deg.to_radians();
            let lx = cx + side * (radius + 12.0 * scale as f32) * a.sin();
            let ly = cy + (radius + 10.0 * scale as f32) * a.cos();
            let w = text_width(text, scale) as f32;
            out.push((text.to_string(), lx - w / 2.0, ly - text_height(scale) as f32 / 2.0));
        }
    }
    out
}

/// Height of a line of text with its spacing, pixels.
fn line_height(scale: u32) -> f32 {
    text_height(scale) as f32 + 4.0
}

/// Top of line i of the text in a corner (the legend's, the units').
fn corner_line_y(i: usize, scale: u32) -> f32 {
    6.0 + i as f32 * line_height(scale)
}

/// The circle's centre and radius in an s × s image whose text is drawn at `scale`: the labels
/// around it take room in pixels of text, whatever the image's size.
fn layout(s: f32, scale: u32) -> (f32, f32, f32) {
    let sc = scale as f32;
    (s * 0.5, s * 0.5 + 8.0 * sc, s * 0.42 - 20.0 * sc)
}

/// Draws the diagram into a new `size`×`size` pixmap.
pub fn draw(p: &Photometry, size: u32) -> Option<Pixmap> {
    let size = size.max(160);
    let mut pm = Pixmap::new(size, size)?;
    pm.fill(Color::WHITE);
    let s = size as f32;
    let scale = (size / 320).max(1);
    let (cx, cy, radius) = layout(s, scale);
    // the largest value drawn in either plane pair sets the scale
    let mut imax = 0.0f64;
    for g in 0..=1800 {
        let gamma = g as f64 * 0.1;
        for c in [0.0, 90.0, 180.0, 270.0] {
            imax = imax.max(p.intensity(c, gamma));
        }
    }
    let step = nice_step(imax);
    let rings = ((imax / step).ceil() as i32).max(1);
    let rmax = step * rings as f64;
    let grey = Color::from_rgba8(190, 190, 190, 255);
    let dark = Color::from_rgba8(60, 60, 60, 255);
    let mut paint = Paint::default();
    paint.anti_alias = true;
    let thin = Stroke { width: 1.0, ..Stroke::default() };
    // rings
    paint.set_color(grey);
    for k in 1..=rings {
        let r = radius * k as f32 / rings as f32;
        if let Some(path) = PathBuilder::from_circle(cx, cy, r) {
            pm.stroke_path(&path, &paint, &thin, Transform::identity(), None);
        }
    }
    // spokes every 30° of γ, both sides; γ measured from straight down
    for k in 0..12 {
        let a = (k as f32 * 30.0).to_radians();
        let mut pb = PathBuilder::new();
        pb.move_to(cx, cy);
        pb.line_to(cx + radius * a.sin(), cy + radius * a.cos());
        if let Some(path) = pb.finish() {
            pm.stroke_path(&path, &paint, &thin, Transform::identity(), None);
        }
    }
    // the two curves: right half = C_a, left half = C_(a+180)
    let curves = [(0.0, Color::from_rgba8(200, 30, 30, 255), "C0-C180"), (90.0, Color::from_rgba8(30, 70, 200, 255), "C90-C270")];
    let thick = Stroke { width: 2.0 * scale as f32, ..Stroke::default() };
    for (ca, color, _) in curves {
        let mut pb = PathBuilder::new();
        let mut first = true;
        for k in -1800..=1800 {
            let t = k as f64 * 0.1; // signed γ: >0 right (C_a), <0 left (C_a+180)
            let v = if t >= 0.0 { p.intensity(ca, t) } else { p.intensity(ca + 180.0, -t) };
            let r = (v / rmax) as f32 * radius;
            let a = (t as f32).to_radians();
            let (x, y) = (cx + r * a.sin(), cy + r * a.cos());
            if first {
                pb.move_to(x, y);
                first = false;
            } else {
                pb.line_to(x, y);
            }
        }
        paint.set_color(color);
        if let Some(path) = pb.finish() {
            pm.stroke_path(&path, &paint, &thick, Transform::identity(), None);
        }
    }
    // the labels over the curves, each on a white box (a ring label may lie on a curve)
    let mut white = Paint::default();
    white.set_color(Color::WHITE);
    for (text, x, y) in labels(s, cx, cy, radius, scale, step, rings) {
        let pad = scale as f32;
        if let Some(r) = tiny_skia::Rect::from_xywh(x - pad, y - pad, text_width(&text, scale) as f32 + 2.0 * pad, text_height(scale) as f32 + 2.0 * pad) {
            pm.fill_rect(r, &white, Transform::identity(), None);
        }
        draw_text(&mut pm, &text, x, y, scale, dark);
    }
    // legend
    for (i, (_, color, name)) in curves.into_iter().enumerate() {
        draw_text(&mut pm, name, 8.0, corner_line_y(i, scale), scale, color);
    }
    Some(pm)
}

/// Writes the diagram as a PNG of `size`×`size` pixels.
pub fn write_png(p: &Photometry, out: &Path, size: u32) -> Result<(), String> {
    let pm = draw(p, size).ok_or("cannot allocate the image")?;
    pm.save_png(out).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    /// No two labels of the scale overlap, and each lies inside the image, for every ring count the
    /// nice steps give and the sizes the CLI draws.
    #[test]
    fn labels_do_not_overlap() {
        for size in [160u32, 320, 480, 640, 1000] {
            let s = size as f32;
            let scale = (size / 320).max(1);
            for imax in [0.7, 1.0, 9.0, 37.0, 1000.0, 1499.0, 7700.0, 77707.5, 123456.0] {
                let step = nice_step(imax);
                let rings = ((imax / step).ceil() as i32).max(1);
                let (cx, cy, radius) = layout(s, scale);
                let mut ls = labels(s, cx, cy, radius, scale, step, rings);
                ls.push(("C0-C180".into(), 8.0, corner_line_y(0, scale)));
                ls.push(("C90-C270".into(), 8.0, corner_line_y(1, scale)));
                let h = text_height(scale) as f32;
                let rect = |(t, x, y): &(String, f32, f32)| (*x, *y, x + text_width(t, scale) as f32, y + h);
                for (i, a) in ls.iter().enumerate() {
                    let ra = rect(a);
                    assert!(ra.0 >= 0.0 && ra.1 >= 0.0 && ra.2 <= s && ra.3 <= s, "{size}px: label {} outside the image", a.0);
                    for b in &ls[i + 1..] {
                        let rb = rect(b);
                        let overlap = ra.0 < rb.2 && rb.0 < ra.2 && ra.1 < rb.3 && rb.1 < ra.3;
                        assert!(!overlap, "{size}px, max {imax} cd: labels {} and {} overlap", a.0, b.0);
                    }
                }
            }
        }
    }
    #[test]
    fn nice_steps() {
        assert_eq!(nice_step(1000.0), 200.0);
        assert_eq!(nice_step(37.0), 10.0);
        assert_eq!(nice_step(8000.0), 2000.0);
    }
    #[test]
    fn ring_labels() {
        assert_eq!(fmt_cd(3.0 * 0.2, 0.2), "0.6");
        assert_eq!(fmt_cd(3.0 * 0.05, 0.05), "0.15");
        assert_eq!(fmt_cd(400.0, 100.0), "400");
        assert_eq!(fmt_cd(80000.0, 20000.0), "80K");
    }
}
