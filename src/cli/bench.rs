//! `polylight bench [--quick] [--out DIR]` (issue 6): speed against accuracy of every method — the
//! standard room on the GPU, the near-field, light-plane and work-plane sets on the CPU, the
//! stability sweeps — as `results.json`, `results.csv`, charts and `benchmarks.md` in DIR (default
//! `bench/results/`). The full run into the default folder also writes `docs/benchmarks.md`.
//! `--quick`: three luminaires, 64×36 frames, few points (CI: checks completeness, not speed).
//! `--sizes WxH,…` and `--frames N` override the GPU frame sizes and the timed frames (a software
//! adapter such as lavapipe cannot run the heavy methods at 1920×1080 in reasonable time).
//! `--luminaires a.ldt,b.ies` keeps only those files (names as in tests/data or ../shared/photometry)
//! for the per-luminaire cases and the sweeps (the rooms always use their own files).
//! `--band-pixels N` dispatches the GPU frames in bands of about N pixels, one submission each
//! (default 65 536): on a GPU, `--band-pixels 4194304` against the default shows what the bands'
//! submissions cost. Like `--luminaires`, it leaves docs/benchmarks.md alone.
use crate::bench::run::{Options, run as run_bench};
use std::path::PathBuf;

const USAGE: &str = "usage: polylight bench [--quick] [--out DIR] [--sizes WxH,WxH...] [--frames N] [--luminaires FILE,FILE...] [--band-pixels N]";
pub const DEFAULT_OUT: &str = "bench/results";

pub fn run(args: &[String]) -> u8 {
    let mut quick = false;
    let mut out: Option<PathBuf> = None;
    let mut sizes: Option<Vec<(u32, u32)>> = None;
    let mut frames: Option<u32> = None;
    let mut luminaires: Option<Vec<String>> = None;
    let mut band_pixels: Option<u32> = None;
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--quick" => quick = true,
            "--out" => {
                let Some(v) = args.get(i + 1) else {
                    eprintln!("polylight bench: --out needs a folder\n{USAGE}");
                    return 2;
                };
                out = Some(PathBuf::from(v));
                i += 1;
            }
            "--sizes" => {
                let parsed: Option<Vec<(u32, u32)>> = args.get(i + 1).map(|v| {
                    v.split(',')
                        .filter_map(|wh| {
                            let (w, h) = wh.split_once(['x', 'X'])?;
                            Some((w.trim().parse().ok()?, h.trim().parse().ok()?))
                        })
                        .filter(|(w, h): &(u32, u32)| *w > 0 && *h > 0 && *w <= 8192 && *h <= 8192)
                        .collect()
                });
                match parsed {
                    Some(v) if !v.is_empty() && v.len() == args[i + 1].split(',').count() => sizes = Some(v),
                    _ => {
                        eprintln!("polylight bench: --sizes needs WxH[,WxH...] (1 to 8192 each)\n{USAGE}");
                        return 2;
                    }
                }
                i += 1;
            }
            "--frames" => {
                match args.get(i + 1).and_then(|v| v.parse::<u32>().ok()).filter(|n| (1..=1000).contains(n)) {
                    Some(n) => frames = Some(n),
                    None => {
                        eprintln!("polylight bench: --frames needs a whole number 1 to 1000\n{USAGE}");
                        return 2;
                    }
                }
                i += 1;
            }
            "--luminaires" => {
                let v: Vec<String> = args.get(i + 1).map(|v| v.split(',').map(|s| s.trim().to_string()).collect()).unwrap_or_default();
                if v.is_empty() || v.iter().any(|s| s.is_empty()) {
                    eprintln!("polylight bench: --luminaires needs FILE[,FILE...]\n{USAGE}");
                    return 2;
                }
                luminaires = Some(v);
                i += 1;
            }
            "--band-pixels" => {
                match args.get(i + 1).and_then(|v| v.parse::<u32>().ok()).filter(|n| (64..=1 << 26).contains(n)) {
                    Some(n) => band_pixels = Some(n),
                    None => {
                        eprintln!("polylight bench: --band-pixels needs a whole number 64 to 67108864\n{USAGE}");
                        return 2;
                    }
                }
                i += 1;
            }
            "-h" | "--help" => {
                crate::cli::print_out(&format!("{USAGE}\n"));
                return 0;
            }
            other => {
                eprintln!("polylight bench: unknown argument '{other}'\n{USAGE}");
                return 2;
            }
        }
        i += 1;
    }
    let write_docs = !quick && out.is_none() && luminaires.is_none() && band_pixels.is_none();
    let root = crate::bench::run::repo_root();
    let out = out.unwrap_or_else(|| root.join(DEFAULT_OUT));
    let command = std::iter::once("polylight bench".to_string()).chain(args.iter().cloned()).collect::<Vec<_>>().join(" ");
    let o = Options { quick, out, write_docs, command, sizes, frames, luminaires, band_pixels };
    match run_bench(&o, &mut |s: &str| eprintln!("{s}")) {
        Ok(rows) => {
            crate::cli::print_out(&format!("{} rows written to {}\n", rows.len(), o.out.display()));
            0
        }
        Err(e) => {
            eprintln!("polylight bench: {e}");
            1
        }
    }
}
