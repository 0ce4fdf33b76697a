//! `polylight bench --quick` (issue 6, item 6): it runs, and its outputs are complete and finite —
//! every method × case row with the fields, the CSV with the same rows, the charts and the
//! report, the glossy rows of issue 7 (item 7) among them. Never speed (that is the bench's job, not
//! a test's).
use std::path::PathBuf;

const FIELDS: [&str; 13] = ["method", "luminaire", "case", "width", "height", "ms", "timer", "evals_per_s", "nrmse", "max_rel", "adapter", "date", "commit"];

#[test]
fn quick_bench_outputs_are_complete_and_finite() {
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bench_quick");
    let _ = std::fs::remove_dir_all(&out);
    let st = std::process::Command::new(env!("CARGO_BIN_EXE_polylight"))
        .args(["bench", "--quick", "--out"])
        .arg(&out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run polylight bench");
    let err = String::from_utf8_lossy(&st.stderr);
    assert!(st.status.success(), "bench failed:\n{err}");
    assert!(!err.contains("GPU cases skipped"), "the GPU cases did not run:\n{err}");
    let rows: Vec<serde_json::Value> = serde_json::from_slice(&std::fs::read(out.join("results.json")).unwrap()).unwrap();
    let methods: Vec<String> = polylight::bench::run::bench_methods().iter().map(|m| m.label()).collect();
    let cases = ["near-field", "light-plane", "work-plane", "office"];
    for case in cases {
        for m in &methods {
            assert!(rows.iter().any(|r| r["case"] == *case && r["method"] == *m.as_str()), "no row for {m} in {case}");
        }
    }
    for r in &rows {
        for f in FIELDS {
            assert!(r.get(f).is_some(), "row without {f}: {r}");
        }
        for f in ["width", "height", "ms", "evals_per_s", "nrmse", "max_rel", "mean_rel"] {
            let v = r[f].as_f64().unwrap_or(f64::NAN);
            assert!(v.is_finite() && v >= 0.0, "{f} = {} in {r}", r[f]);
        }
        assert!(r["ms"].as_f64().unwrap() > 0.0 && r["evals_per_s"].as_f64().unwrap() > 0.0, "{r}");
        let timer = r["timer"].as_str().unwrap();
        assert!(timer == "timestamp" || timer == "wall", "{r}");
        // the wall time of the same frames: the GPU's passes lie within it (a check of the timestamps'
        // period), and it is the time itself where the wall clock is the timer
        let wall = r["wall_ms"].as_f64().unwrap_or(f64::NAN);
        assert!(wall.is_finite() && wall > 0.0, "wall_ms = {} in {r}", r["wall_ms"]);
        if timer == "wall" {
            assert_eq!(wall, r["ms"].as_f64().unwrap(), "{r}");
        } else {
            assert!(wall >= 0.9 * r["ms"].as_f64().unwrap(), "the timestamps read more than the wall time: {r}");
        }
        for f in ["adapter", "date", "commit", "luminaire"] {
            assert!(!r[f].as_str().unwrap_or("").is_empty(), "{f} empty in {r}");
        }
    }
    // the glossy cases (issue 7, item 7): every quick luminaire in the near-field glossy and specular
    // cases, the glossy room on the GPU with point as the time base
    let lums: Vec<String> = rows.iter().filter(|r| r["case"] == "near-field").map(|r| r["luminaire"].as_str().unwrap().to_string()).collect::<std::collections::BTreeSet<_>>().into_iter().collect();
    assert_eq!(lums.len(), 3, "{lums:?}");
    let find = |case: &str, m: &str, lum: Option<&str>| rows.iter().find(|r| r["case"] == case && r["method"] == m && lum.is_none_or(|l| r["luminaire"] == l)).cloned();
    for l in &lums {
        for (case, m) in [
            ("near-field-glossy", "cubature+ltc"),
            ("near-field-glossy", "auto+ltc"),
            ("near-field-glossy", "cubature"),
            ("near-field-glossy", "cubature-adaptive"),
            ("near-field-glossy", "specular-reference"),
            ("near-field-specular", "cubature+ltc"),
            ("near-field-specular", "auto+ltc"),
            ("near-field-specular", "specular-reference"),
        ] {
            let r = find(case, m, Some(l)).unwrap_or_else(|| panic!("no {m} row in {case} for {l}"));
            assert_eq!(r["device"], "cpu", "{r}");
            assert!(r["points"].as_u64().unwrap() > 0, "no lit points: {r}");
        }
        // the specular term makes the luminance closer to the reference than the diffuse ρE/π alone
        let (a, b) = (find("near-field-glossy", "cubature+ltc", Some(l)).unwrap(), find("near-field-glossy", "cubature", Some(l)).unwrap());
        assert!(a["nrmse"].as_f64().unwrap() < b["nrmse"].as_f64().unwrap(), "cubature+ltc not better than diffuse-only cubature:\n{a}\n{b}");
    }
    for m in ["point", "cubature", "cubature+ltc", "auto+ltc", "specular-reference"] {
        let r = find("office-glossy", m, None).unwrap_or_else(|| panic!("no {m} row in office-glossy"));
        assert_eq!(r["device"], "gpu", "{r}");
        assert!(r["points"].as_u64().unwrap() > 0, "no lit pixels: {r}");
    }
    // reference against itself is exact on the CPU cases
    for r in rows.iter().filter(|r| (r["method"] == "reference" || r["method"] == "specular-reference") && r["device"] == "cpu") {
        assert_eq!(r["nrmse"].as_f64().unwrap(), 0.0, "{r}");
    }
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(&header[..13], &FIELDS[..]);
    assert_eq!(lines.count(), rows.len());
    for png in ["error_vs_time_cpu.png", "error_vs_time_gpu.png", "difference_near_field.png", "sweep_distance.png", "sweep_angle.png", "error_vs_time_glossy_cpu.png", "error_vs_time_glossy_gpu.png", "auto_tiers.png"] {
        let b = std::fs::read(out.join(png)).unwrap_or_default();
        assert!(b.len() > 1000 && b.starts_with(b"\x89PNG"), "{png} missing or empty");
    }
    assert_eq!(header.last(), Some(&"wall_ms"));
    let md = std::fs::read_to_string(out.join("benchmarks.md")).unwrap();
    assert!(md.contains("Timestamps against wall time: over the "), "report without the timestamp check");
    assert!(md.contains("polylight bench --quick") && md.contains("llvmpipe") || md.contains("GPU adapter: **"), "report without provenance");
    assert!(md.contains("Time ratio `cubature+ltc` / `point`") && md.contains("× in office-glossy at 64×36 (× cubature: "), "report without the glossy time ratio");
    assert!(md.contains("`auto+ltc` (") && md.contains("× in office-glossy at 64×36 (× cubature+ltc: "), "report without auto+ltc's time ratio");
    // where auto spends its time: its tiers (--quick: in the office), a row per auto tolerance, the Gauss rules in use
    assert!(md.contains("## Where `auto` spends its time: its tiers in office (64×36)") && md.contains("![auto's tiers](./auto_tiers.png)"), "report without auto's tiers");
    let tiers = md.split("## Where `auto` spends its time").nth(1).unwrap_or("");
    let gauss: f64 = tiers.lines().find(|l| l.starts_with("| `auto` | ")).and_then(|l| l.split('|').nth(2)).and_then(|v| v.trim().parse().ok()).expect("no auto row in the tiers table");
    assert!(gauss > 0.5, "auto takes Gauss rules for {gauss} luminaires per pixel in the office");
    let sw: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("sweeps.json")).unwrap()).unwrap();
    for c in sw["distance"].as_array().unwrap().iter().chain(sw["angle"].as_array().unwrap()) {
        assert!(c["rel"].as_array().unwrap().iter().all(|v| v.as_f64().is_some_and(|x| x.is_finite())), "{c}");
    }
}

/// A bad `--band-pixels` (and any bad argument) is one error line and exit status 2, before anything runs.
#[test]
fn bench_refuses_a_bad_band_size() {
    for bad in [&["--band-pixels", "10"][..], &["--band-pixels", "many"], &["--band-pixels"]] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_polylight")).arg("bench").args(bad).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("--band-pixels needs a whole number 64 to 67108864"), "{bad:?}: {err}");
    }
}
