//! `polylight fit-ltc [--out public/ltc/ggx.bin] [--size 64] [--samples 32]`: fits the GGX LTC table
//! with our own code (`shading::ltc`, the procedure of Heitz et al. 2016 §4) and writes the table file
//! (format in `shading::ltc`). Deterministic: the same arguments give the same bytes.
use crate::shading::ltc;
use std::time::Instant;

pub fn run(args: &[String]) -> u8 {
    let mut out = "public/ltc/ggx.bin".to_string();
    let mut size = 64usize;
    let mut samples = ltc::FIT_SAMPLES;
    let mut i = 0;
    while i < args.len() {
        let a = args[i].as_str();
        let val = |i: usize| args.get(i + 1).cloned().ok_or_else(|| format!("{a}: missing value"));
        let r: Result<(), String> = match a {
            "-h" | "--help" => {
                crate::cli::print_out(&format!("usage: polylight fit-ltc [--out public/ltc/ggx.bin] [--size 64] [--samples {}]\n", ltc::FIT_SAMPLES));
                return 0;
            }
            "--out" => val(i).map(|v| out = v),
            "--size" => val(i).and_then(|v| match v.parse::<usize>() {
                Ok(n) if (2..=1024).contains(&n) => {
                    size = n;
                    Ok(())
                }
                _ => Err(format!("--size: expected a whole number 2 to 1024, got '{v}'")),
            }),
            "--samples" => val(i).and_then(|v| match v.parse::<usize>() {
                Ok(n) if (2..=1024).contains(&n) => {
                    samples = n;
                    Ok(())
                }
                _ => Err(format!("--samples: expected a whole number 2 to 1024, got '{v}'")),
            }),
            other => Err(format!("unexpected argument '{other}'")),
        };
        if let Err(e) = r {
            eprintln!("polylight fit-ltc: {e}");
            return 2;
        }
        i += 2;
    }
    let t0 = Instant::now();
    let table = ltc::fit_table(size, samples, |done, total| {
        eprint!("\rfit-ltc: row {done}/{total} ({:.1} s)", t0.elapsed().as_secs_f64());
    });
    eprintln!();
    let bytes = table.to_bytes();
    if let Some(dir) = std::path::Path::new(&out).parent() {
        if !dir.as_os_str().is_empty() {
            let _ = std::fs::create_dir_all(dir);
        }
    }
    if let Err(e) = std::fs::write(&out, &bytes) {
        eprintln!("polylight fit-ltc: writing {out}: {e}");
        return 1;
    }
    let errs: Vec<f64> = table.cells.iter().map(|c| c.err_l1).collect();
    let max = errs.iter().cloned().fold(0.0, f64::max);
    let mean = errs.iter().sum::<f64>() / errs.len() as f64;
    let (mut wi, mut wj) = (0, 0);
    for j in 0..table.n_rough {
        for i in 0..table.n_theta {
            if table.cell(i, j).err_l1 == max {
                (wi, wj) = (i, j);
            }
        }
    }
    eprintln!(
        "fit-ltc: {size}x{size} cells, {samples}^2 samples per set, {:.1} s; L1 fit error mean {mean:.4}, max {max:.4} (theta column {wi}, roughness row {wj}); wrote {out} ({} bytes)",
        t0.elapsed().as_secs_f64(),
        bytes.len()
    );
    0
}
