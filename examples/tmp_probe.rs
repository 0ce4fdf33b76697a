use glam::DVec3;
use polylight::bench::run;
use polylight::photometry::Photometry;
use std::sync::Arc;
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let ph = Arc::new(Photometry::load(std::path::Path::new(&a[1])).unwrap());
    let (lum, _) = run::work_plane(&ph, 9);
    let p = DVec3::new(a[2].parse().unwrap(), a[3].parse().unwrap(), 0.8);
    for k in 0..=40 {
        let x = DVec3::new(-0.5 + k as f64 / 40.0, 0.0, 2.8);
        let d = (p - x).normalize();
        let i = lum.intensity_towards(d);
        let (c, g) = polylight::photometry::direction_to_cgamma(lum.to_local(d));
        println!("x {:5.3} C {:6.1} g {:5.1} I {:8.2}", x.x, c, g, i);
    }
}
