//! The pass timer (`gpu::PassTimestamps`, `Renderer::set_pass_timer`): every illuminance pass of a
//! frame writes its own start and end, and the frame's GPU time is their sum — the shading work, not
//! the gaps between the submissions of its bands. What `polylight bench` and the page's stats line
//! report as `timestamp`.
use polylight::gpu::{PASS_TIMER_PAIRS, PassTimestamps, Renderer, native};
use polylight::scene::Scene;
use polylight::shading::Method;
use std::path::Path;
use std::time::Instant;

fn timed_renderer() -> (Renderer, PassTimestamps) {
    let (device, queue, desc, granted) = native::headless_device_with(wgpu::Features::TIMESTAMP_QUERY).expect("a GPU adapter (Mesa lavapipe)");
    eprintln!("adapter: {desc}");
    assert!(granted.contains(wgpu::Features::TIMESTAMP_QUERY), "{desc} offers no timestamp queries: the pass timer cannot be tested here");
    let ts = PassTimestamps::new(&device);
    let mut r = Renderer::new(device, queue, wgpu::TextureFormat::Rgba8Unorm);
    r.set_pass_timer(Some(ts.set.clone()));
    (r, ts)
}

/// One frame of `m` from scratch: (passes timed, their summed GPU time in ms, submit-to-done wall ms).
fn timed_frame(r: &mut Renderer, ts: &PassTimestamps, m: Method) -> (u32, Option<f64>, f64) {
    r.set_method(m);
    r.reset();
    let t0 = Instant::now();
    r.accumulate(1).unwrap();
    r.device().poll(wgpu::PollType::wait_indefinitely()).unwrap();
    let wall = t0.elapsed().as_secs_f64() * 1e3;
    let passes = r.timed_passes();
    (passes, ts.read_ms(r.device(), r.queue(), passes).unwrap(), wall)
}

fn office() -> Scene {
    Scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("public/scenes/office.json")).unwrap()
}

#[test]
fn every_illuminance_pass_is_timed_and_the_sum_is_within_the_frame() {
    let (mut r, ts) = timed_renderer();
    let s = office();
    let (w, h) = (64, 48);
    r.resize(w, h).unwrap();
    r.set_scene(&s).unwrap();
    r.set_band_pixels(w * 8); // bands of 8 rows: 6 bands, one submission each
    let bands = h / 8;
    let n = s.luminaires.len() as u32;
    // point: one pass a band; auto: classify, indirect sizes, Gauss rules, clipped point, near field a
    // band (one group of ≤ 32 luminaires); reference: one pass a band and luminaire
    for (m, want) in [(Method::Point, bands), (Method::Auto { tol_permille: 10 }, 5 * bands), (Method::Reference, n * bands)] {
        let (passes, ms, wall) = timed_frame(&mut r, &ts, m);
        eprintln!("{}: {passes} passes, {ms:?} ms GPU, {wall:.2} ms wall", m.name());
        assert_eq!(passes, want, "{}", m.name());
        let ms = ms.unwrap_or_else(|| panic!("{}: no reading", m.name()));
        assert!(ms.is_finite() && ms > 0.0, "{}: {ms} ms", m.name());
        // the passes ran within the frame's submit-to-done wall time
        assert!(ms <= wall + 0.5, "{}: {ms} ms of passes in a frame of {wall} ms", m.name());
        // the count stays the last accumulate's when the timer is taken away after it (src/web.rs)
        r.set_pass_timer(None);
        assert_eq!(r.timed_passes(), want);
        r.set_pass_timer(Some(ts.set.clone()));
    }
    // a deterministic method already computed computes (and times) nothing
    timed_frame(&mut r, &ts, Method::Point);
    r.accumulate(1).unwrap();
    assert_eq!(r.timed_passes(), 0);
    assert_eq!(ts.read_ms(r.device(), r.queue(), 0).unwrap(), None);
    assert_eq!(ts.mapped_ms(r.queue(), 0), None);
    // without a pass timer nothing is timed
    r.set_pass_timer(None);
    r.reset();
    r.accumulate(1).unwrap();
    assert_eq!(r.timed_passes(), 0);
}

#[test]
fn passes_past_the_last_pair_share_it() {
    let (mut r, ts) = timed_renderer();
    let s = office();
    // auto in bands of 8 rows of 8 pixels: 5 passes a band, more bands than the timer has pairs
    let bands = PASS_TIMER_PAIRS / 5 + 2;
    r.resize(8, 8 * bands).unwrap();
    r.set_scene(&s).unwrap();
    r.set_band_pixels(64);
    let (passes, ms, wall) = timed_frame(&mut r, &ts, Method::Auto { tol_permille: 10 });
    eprintln!("{passes} passes, {ms:?} ms GPU, {wall:.2} ms wall");
    assert_eq!(passes, 5 * bands);
    assert!(passes > PASS_TIMER_PAIRS);
    let ms = ms.expect("a reading");
    assert!(ms.is_finite() && ms > 0.0 && ms <= wall + 0.5, "{ms} ms of passes in a frame of {wall} ms");
}
