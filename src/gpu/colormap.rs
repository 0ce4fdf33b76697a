//! The colour maps of the display pass (shaders/display.wgsl), on the CPU for the scale bars.

/// Stops of the illuminance false colour, display (sRGB-encoded) values.
pub const STOPS: [[f32; 3]; 7] = [
    [0.0, 0.0, 0.3],
    [0.0, 0.2, 1.0],
    [0.0, 0.8, 1.0],
    [0.0, 0.85, 0.2],
    [1.0, 0.9, 0.0],
    [1.0, 0.1, 0.0],
    [1.0, 1.0, 1.0],
];

/// False colour of t ∈ [0, 1] (clamped), as `falsecolour` in display.wgsl.
pub fn falsecolour(t: f32) -> [f32; 3] {
    let t = t.clamp(0.0, 1.0) * 6.0;
    let i = (t.floor() as usize).min(5);
    let f = t - i as f32;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    [a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f]
}

/// The logarithmic false-colour scale of a view whose linear scale tops at `linear_top` (lux in the
/// illuminance view, cd/m² in the luminance view): (top, decades), running from top/10^decades to top.
/// - illuminance: the linear top over 3 decades (1 to 1000 lx for a 1000 lx scale): a room's
///   surfaces span two to three, and the spill light beyond the beam shows;
/// - luminance: 1000 × the linear top (the surfaces' luminance) over 5 decades, from a hundredth
///   of the surfaces' top to a thousand times it — the room's surfaces and the luminaires seen in
///   it (10³–10⁵ cd/m²) on one picture, what a luminance camera's logarithmic false colour shows.
pub fn log_scale(luminance: bool, linear_top: f32) -> (f32, f32) {
    if luminance { (linear_top * 1000.0, 5.0) } else { (linear_top, 3.0) }
}

/// Position of a value v on a false-colour scale with top `top`, as `scale_position` in
/// display.wgsl: v / top (linear, `decades` ≤ 0), or 1 + log₁₀(v / top) / decades (logarithmic:
/// 0 at top / 10^decades, 1 at top; v ≤ 0 at 0). Not clamped; [`falsecolour`] clamps.
pub fn scale_position(v: f32, top: f32, decades: f32) -> f32 {
    let top = top.max(1e-30);
    if decades > 0.0 {
        if !(v > 0.0) {
            return 0.0;
        }
        return 1.0 + (v / top).log2() * std::f32::consts::LOG10_2 / decades;
    }
    v / top
}

/// The band below the logarithmic scale's bottom ([`contour_level`]).
pub const LEVEL_BELOW: i32 = -1_000_000;

/// The contour band of v on a scale with top `top` over `decades` (0: linear), as `contour_level`
/// in display.wgsl: linear, tenths of the top (⌊10·v/top⌋, 10 from the top on); logarithmic, the
/// 1–2–5 steps (3k, 3k + 1, 3k + 2 for v in [1, 2), [2, 5), [5, 10) × 10^k), the top's band above
/// the top and [`LEVEL_BELOW`] below the bottom, top/10^decades. Contour lines are drawn where the
/// band changes between neighbouring pixels ([`on_contour`]), so the lines mark the values
/// 100, 200, … lx of a 1000 lx scale, or 1, 2, 5, 10, 20, … on a logarithmic one.
pub fn contour_level(v: f32, top: f32, decades: f32) -> i32 {
    let top = top.max(1e-30);
    if decades > 0.0 {
        let bottom = top * (-decades * std::f32::consts::LOG2_10).exp2();
        if !(v >= bottom) {
            return LEVEL_BELOW;
        }
        let l = v.min(top).log2() * std::f32::consts::LOG10_2;
        let k = l.floor();
        let f = l - k;
        return k as i32 * 3 + if f >= 0.69897 { 2 } else if f >= 0.30103 { 1 } else { 0 };
    }
    (10.0 * (v.max(0.0) / top).min(1.0)).floor() as i32
}

/// Whether pixel (x, y) of a w × h picture lies on a contour line (display.wgsl's `on_contour`):
/// its band ([`contour_level`]) differs from that of its right or lower neighbour where that one is
/// a surface (`surface`). `values` and `surface` are row-major, w × h.
#[allow(clippy::too_many_arguments)]
pub fn on_contour(values: &[f32], surface: &[bool], w: usize, h: usize, x: usize, y: usize, top: f32, decades: f32) -> bool {
    let i = y * w + x;
    let lv = contour_level(values[i], top, decades);
    (x + 1 < w && surface[i + 1] && contour_level(values[i + 1], top, decades) != lv) || (y + 1 < h && surface[i + w] && contour_level(values[i + w], top, decades) != lv)
}

/// Colour of a signed relative difference s ∈ [−1, 1] (clamped): black at 0, red > 0, blue < 0.
pub fn difference(s: f32) -> [f32; 3] {
    let s = s.clamp(-1.0, 1.0);
    if s >= 0.0 { [s, 0.25 * s, 0.0] } else { [0.0, 0.35 * -s, -s] }
}

/// A "nice" upper bound for a scale: 1, 2 or 5 × 10^k, at least `v`.
pub fn nice_ceil(v: f64) -> f64 {
    if !(v > 0.0) || !v.is_finite() {
        return 1.0;
    }
    let k = v.log10().floor();
    let base = 10f64.powf(k);
    for m in [1.0, 2.0, 5.0, 10.0] {
        if m * base >= v * (1.0 - 1e-12) {
            return m * base;
        }
    }
    10.0 * base
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The linear scale is v / top; the logarithmic one puts each decade at 1/decades of the bar,
    /// the bottom decade at 0 and the top at 1, and 0, negative or NaN values at 0.
    #[test]
    fn scale_positions() {
        assert_eq!(scale_position(250.0, 1000.0, 0.0), 0.25);
        assert_eq!(scale_position(0.0, 1000.0, 0.0), 0.0);
        for (v, t) in [(1.0f32, 0.0f32), (10.0, 1.0 / 3.0), (100.0, 2.0 / 3.0), (1000.0, 1.0), (1e4, 4.0 / 3.0)] {
            assert!((scale_position(v, 1000.0, 3.0) - t).abs() < 1e-6, "{v}: {}", scale_position(v, 1000.0, 3.0));
        }
        for v in [0.0f32, -5.0, f32::NAN] {
            assert_eq!(scale_position(v, 1000.0, 3.0), 0.0, "{v}");
        }
        // below the bottom: below 0, drawn in the bottom colour (falsecolour clamps)
        assert!(scale_position(0.1, 1000.0, 3.0) < 0.0);
        assert_eq!(falsecolour(scale_position(0.1, 1000.0, 3.0)), STOPS[0]);
        // the views' log scales: lux keeps its top over 3 decades; cd/m² goes 1000 × above over 5
        assert_eq!(log_scale(false, 500.0), (500.0, 3.0));
        assert_eq!(log_scale(true, 200.0), (200_000.0, 5.0));
    }

    /// Contour bands: tenths of a linear scale; the 1–2–5 steps of a logarithmic one, one band
    /// below its bottom and none above its top.
    #[test]
    fn contour_levels() {
        assert_eq!([0.0f32, 99.0, 100.5, 950.0, 1000.0, 5000.0].map(|v| contour_level(v, 1000.0, 0.0)), [0, 0, 1, 9, 10, 10]);
        assert_eq!(contour_level(-3.0, 1000.0, 0.0), 0);
        let lv = [1.5f32, 2.5, 6.0, 15.0, 30.0, 70.0, 150.0].map(|v| contour_level(v, 1000.0, 3.0));
        assert_eq!(lv, [0, 1, 2, 3, 4, 5, 6]);
        assert_eq!(contour_level(0.5, 1000.0, 3.0), LEVEL_BELOW);
        assert_eq!(contour_level(0.0, 1000.0, 3.0), LEVEL_BELOW);
        assert_eq!(contour_level(f32::NAN, 1000.0, 3.0), LEVEL_BELOW);
        assert_eq!(contour_level(5e4, 1000.0, 3.0), contour_level(1000.0, 1000.0, 3.0));
        // a ramp 0 … 1000 over 101 pixels crosses 100, 200, …, 900 and reaches 1000: ten lines
        let v: Vec<f32> = (0..101).map(|i| 10.0 * i as f32).collect();
        let surf = vec![true; 101];
        let lines = (0..101).filter(|&x| on_contour(&v, &surf, 101, 1, x, 0, 1000.0, 0.0)).count();
        assert_eq!(lines, 10);
        // a neighbour that is no surface draws no line
        let surf2: Vec<bool> = (0..101).map(|x| x != 10).collect();
        assert!(on_contour(&v, &surf, 101, 1, 9, 0, 1000.0, 0.0) && !on_contour(&v, &surf2, 101, 1, 9, 0, 1000.0, 0.0));
    }
}
