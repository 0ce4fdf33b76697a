//! `cubature-adaptive` against `cubature` in the standard room (public/scenes/office.json) on the CPU:
//! NRMSE against `reference` over a grid on the floor, the four walls and the ceiling (sum over the
//! room's luminaires), and the same for the 24-luminaire office of the bench.
//! cargo run --release --example adaptive_office
use glam::DVec3;
use polylight::bench::run;
use polylight::scene::Scene;
use polylight::shading::{self, Method};

fn main() {
    let root = run::repo_root();
    let base = Scene::load(&root.join("public/scenes/office.json")).expect("office.json");
    for (name, s) in [("office", base.clone()), ("office-24", run::office24(&base))] {
        let sz = s.room.size;
        let mut pts = Vec::new();
        let k = 12;
        for i in 0..k {
            for j in 0..k {
                let (u, v) = ((i as f64 + 0.5) / k as f64, (j as f64 + 0.5) / k as f64);
                pts.push((DVec3::new(u * sz.x, v * sz.y, 0.0), DVec3::Z));
                pts.push((DVec3::new(u * sz.x, v * sz.y, 0.8), DVec3::Z));
                pts.push((DVec3::new(u * sz.x, v * sz.y, sz.z), DVec3::NEG_Z));
                pts.push((DVec3::new(0.0, u * sz.y, v * sz.z), DVec3::X));
                pts.push((DVec3::new(sz.x, u * sz.y, v * sz.z), DVec3::NEG_X));
                pts.push((DVec3::new(u * sz.x, 0.0, v * sz.z), DVec3::Y));
                pts.push((DVec3::new(u * sz.x, sz.y, v * sz.z), DVec3::NEG_Y));
            }
        }
        let eval = |m: Method| -> Vec<f64> { pts.iter().map(|(p, n)| s.luminaires.iter().map(|l| l.dimming * shading::illuminance(m, &l.luminaire, *p, *n)).sum()).collect() };
        let r = eval(Method::Reference);
        let nr = |v: &[f64]| polylight::bench::sets::errors(v, &r);
        for m in [Method::Cubature, Method::CubatureAdaptive { levels: 0 }, Method::CubatureAdaptive { levels: 1 }, Method::CubatureAdaptive { levels: 2 }] {
            let e = nr(&eval(m));
            println!("{name:10} {:22} NRMSE {:.4} max rel {:.4} ({} points)", m.label(), e.nrmse, e.max_rel, pts.len());
        }
    }
}
