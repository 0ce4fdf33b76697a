//! `polylight bench` (issue 6): the test sets and metrics ([`sets`]), the stability sweeps
//! ([`sweeps`]), the charts ([`charts`]) and the runner ([`run`], native only: it needs the GPU).
pub mod sets;
pub mod sweeps;
pub mod charts;
#[cfg(not(target_arch = "wasm32"))]
pub mod glossy;
#[cfg(not(target_arch = "wasm32"))]
pub mod run;
