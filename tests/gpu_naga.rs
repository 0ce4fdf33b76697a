//! Every WGSL module, as composed for its pipeline (src/gpu/shaders.rs), parses and validates with
//! naga for the WebGPU target: the WGSL front end, then the validator with WebGPU's capabilities
//! (no native-only features) — what a browser's WGSL compiler accepts.
use polylight::gpu::shaders;
use polylight::shading::Method;

#[test]
fn every_composed_module_parses_and_validates() {
    let modules = shaders::all_modules();
    // gbuffer + display + one per method (all 10 methods have a twin), each compute pipeline in
    // its four kinds (with and without the axis search, luminaires in a uniform or a storage array:
    // shaders::Kind)
    assert_eq!(modules.len(), 2 + shaders::Kind::ALL.len() * (Method::all().len() + 4) /* cubature+ltc, specular-reference (issue 7), auto+ltc, the luminance view's luminaires */, "{:?}", modules.iter().map(|m| &m.0).collect::<Vec<_>>());
    for (name, src) in &modules {
        let module = naga::front::wgsl::parse_str(src).unwrap_or_else(|e| panic!("{name}: parse error:\n{}", e.emit_to_string(src)));
        // WebGPU: no optional capabilities beyond the core set.
        let caps = naga::valid::Capabilities::empty();
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), caps)
            .validate(&module)
            .unwrap_or_else(|e| panic!("{name}: validation error:\n{}", e.emit_to_string(src)));
        let entries: Vec<&str> = module.entry_points.iter().map(|e| e.name.as_str()).collect();
        assert!(!entries.is_empty(), "{name}: no entry point");
    }
}

#[test]
fn every_wgsl_file_is_used_by_a_composition() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let all: String = shaders::all_modules().into_iter().map(|m| m.1).collect();
    for f in std::fs::read_dir(&dir).unwrap() {
        let p = f.unwrap().path();
        if p.extension().is_some_and(|e| e == "wgsl") {
            let text = std::fs::read_to_string(&p).unwrap();
            assert!(all.contains(text.trim()), "{} is not part of any composed module", p.display());
        }
    }
}
