//! The `polylight` command line: one file per subcommand. `src/bin/polylight.rs` only dispatches.
pub mod fit_ltc;
pub mod info;
pub mod polar;
pub mod shade;
#[cfg(not(target_arch = "wasm32"))]
pub mod render;
pub mod grid;
#[cfg(not(target_arch = "wasm32"))]
pub mod plan;
#[cfg(not(target_arch = "wasm32"))]
pub mod bench;

/// Writes `text` to stdout and flushes it. A closed pipe (`polylight info F | head -c 10`) or a full
/// disk is not a panic (Rust's `println!` panics on them): false, with the reason on stderr
/// (none for a closed pipe, whose reader has gone on purpose).
pub fn print_out(text: &str) -> bool {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        Ok(()) => true,
        Err(e) => {
            if e.kind() != std::io::ErrorKind::BrokenPipe {
                eprintln!("polylight: writing to stdout: {e}");
            }
            false
        }
    }
}

/// The scene's [`crate::scene::Scene::placement_warnings`] on stderr, one `warning: …` line each (the
/// scene still renders: light is direct and unoccluded, docs/conventions.md).
pub fn print_placement_warnings(scene: &crate::scene::Scene) {
    for (_, w) in scene.placement_warnings() {
        eprintln!("warning: {w}");
    }
}
