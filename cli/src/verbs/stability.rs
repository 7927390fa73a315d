//! `salt stability`: where each noise method breaks down.

use crate::report::{self, say};
use salt_runtime::gpu::Gpu;
use std::path::Path;

/// The methods of the spectrum and statistics study.
const SPECTRUM_METHODS: &[&str] = &["value", "value-cubic", "perlin85", "perlin02", "olano"];

/// The methods of the magnitude study.
const MAGNITUDE_METHODS: &[&str] = &[
    "perlin02",
    "perlin85",
    "value",
    "olano",
    "perlin02:hash=mod289",
    "perlin02:hash=pcg",
];

pub(crate) fn run(out: &Path, quick: bool) -> Result<(), String> {
    use salt_cli::stability as st;
    std::fs::create_dir_all(out)
        .map_err(|e| format!("error: cannot create `{}`: {e}", out.display()))?;
    // Nine tables, then the bump images.
    let bar = report::progress(10, "stability", "results");
    let write = |name: &str, text: String| {
        let p = out.join(name);
        bar.inc(1);
        std::fs::write(&p, text).map_err(|e| format!("error: cannot write `{}`: {e}", p.display()))
    };
    let gpu = Gpu::new()
        .map_err(|e| {
            say!(
                "note: {}; interpreter only",
                e.to_string().lines().next().unwrap_or("")
            )
        })
        .ok();
    let n = if quick { 2_000 } else { 20_000 };
    let mag = st::magnitude(MAGNITUDE_METHODS, n, gpu.as_ref());
    let mut csv = String::from("method,backend,magnitude,mitigated,rms_error,max_error\n");
    for r in &mag {
        csv.push_str(&format!(
            "{},{},{:e},{},{:e},{:e}\n",
            r.method, r.backend, r.magnitude, r.mitigated, r.rms, r.max
        ));
    }
    write("magnitude.csv", csv)?;
    say!("magnitude where the f32 RMS error first exceeds 1e-3 / 1e-1 (plain; reduced by the period):");
    let show = |m: Option<f64>| m.map_or("> 1e8".to_string(), |v| format!("{v:.0e}"));
    for m in MAGNITUDE_METHODS {
        let has_period = mag.iter().any(|r| r.method == *m && r.mitigated);
        let b = |mit, t| {
            if mit && !has_period {
                "n/a (no period)".to_string()
            } else {
                show(st::breakdown(&mag, m, "interp", mit, t))
            }
        };
        say!(
            "  {m:<22} {} / {};  {} / {}",
            b(false, 1e-3),
            b(false, 1e-1),
            b(true, 1e-3),
            b(true, 1e-1)
        );
    }
    let tex = st::texture_rate(if quick { 5_000 } else { 50_000 }, gpu.as_ref());
    let mut csv = String::from("texels,mode,rms_error,max_error\n");
    for r in &tex {
        csv.push_str(&format!(
            "{},{},{:e},{:e}\n",
            r.texels, r.mode, r.rms, r.max
        ));
    }
    write("texture_rate.csv", csv)?;
    let lines = if quick { 20 } else { 200 };
    let mut csv = String::from("method,fade,max_second_derivative_jump\n");
    for (m, fade) in [("perlin85", "cubic"), ("perlin02", "quintic")] {
        let j = st::second_derivative_jump(m, lines);
        say!("second-derivative jump across cell faces, {m} ({fade} fade): {j:.3e}");
        csv.push_str(&format!("{m},{fade},{j:e}\n"));
    }
    write("smoothness.csv", csv)?;
    let mut csv = String::from("method,hash,period_x,period_y,period_z\n");
    let mut periods = Vec::new();
    for (m, hash) in [
        ("perlin02", "perm256"),
        ("olano", "mod61"),
        ("perlin02:hash=mod289", "mod289"),
        ("perlin02:hash=pcg", "pcg"),
    ] {
        let measured = [0, 1, 2].map(|axis| st::measured_period(m, axis, st::PERIOD_SEARCH));
        let p: Vec<String> = measured
            .iter()
            .map(|p| p.map_or("none".into(), |p| p.to_string()))
            .collect();
        periods.push((
            format!("{m} ({hash})").replace("perlin02:hash=", "perlin02 "),
            measured,
        ));
        say!(
            "period along x, y, z of {m} ({hash}): {} (none: not up to 300)",
            p.join(", ")
        );
        csv.push_str(&format!("{},{hash},{}\n", m.replace(',', ";"), p.join(",")));
    }
    write("periods.csv", csv)?;
    let mut csv = String::from("method,hash,corr_1d_noise_x_noise_minus_x\n");
    let mut mirror = Vec::new();
    for (m, hash) in [
        ("perlin02", "perm256"),
        ("olano", "mod61"),
        ("perlin02:hash=mod61", "mod61"),
        ("perlin02:hash=pcg", "pcg"),
    ] {
        let c = st::mirror_correlation(m, n);
        mirror.push((
            format!("{m} ({hash})").replace("perlin02:hash=", "perlin02 "),
            c,
        ));
        say!("corr(noise(x), noise(-x)) in 1D of {m} ({hash}): {c:+.3}");
        csv.push_str(&format!("{},{hash},{c}\n", m.replace(',', ";")));
    }
    say!(
        "x^2 mod 61 takes {} distinct values on 0..61",
        st::mod61_range()
    );
    write("mirror.csv", csv)?;
    let mut spectra = Vec::new();
    let mut csv = String::from("method,dim,frequency,power\n");
    let mut summary = String::from(
        "method,dim,power_below_0.25,power_above_1,anisotropy_axes_over_diagonals,mean,variance,min,max\n",
    );
    let mut hist = String::from("method,dim,bin_low,count\n");
    let mut histograms = Vec::new();
    for m in SPECTRUM_METHODS {
        for dim in 1..=4 {
            let stats = st::statistics(m, dim, n);
            for (b, c) in stats.histogram.iter().enumerate() {
                hist.push_str(&format!("{m},{dim},{:.1},{c}\n", -1.2 + 0.1 * b as f64));
            }
            histograms.push((m.to_string(), dim, stats.histogram.clone()));
            // Spectra of 2D slices exist from 2D noise up.
            let (low, high, aniso) = if dim >= 2 {
                let power = st::power_spectrum(m, dim);
                let radial = st::radial(&power);
                for (f, p) in &radial {
                    csv.push_str(&format!("{m},{dim},{f},{p:e}\n"));
                }
                if dim == 3 {
                    spectra.push((m.to_string(), radial));
                }
                (
                    st::power_below(&power, 0.25),
                    1.0 - st::power_below(&power, 1.0),
                    st::anisotropy(&power),
                )
            } else {
                (f64::NAN, f64::NAN, f64::NAN)
            };
            if dim == 3 {
                say!(
                    "{m:<12} 3D: power below 0.25 cycles/unit {low:.3}, above 1 {high:.4}; anisotropy {aniso:.3}; mean {:+.4} variance {:.4} range [{:.3}, {:.3}]",
                    stats.mean, stats.variance, stats.min, stats.max
                );
            }
            summary.push_str(&format!(
                "{m},{dim},{low},{high},{aniso},{},{},{},{}\n",
                stats.mean, stats.variance, stats.min, stats.max
            ));
        }
    }
    write("spectrum.csv", csv)?;
    write("spectrum_summary.csv", summary)?;
    write("histogram.csv", hist)?;
    let special = st::special_inputs(gpu.as_ref());
    let mut csv = String::from("method,input,interp,gpu,agree\n");
    let mut disagree = 0;
    for r in &special {
        let ok = r.gpu.is_none_or(|g| st::agree(r.interp, g));
        disagree += usize::from(!ok);
        csv.push_str(&format!(
            "{},{},{},{},{}\n",
            r.method,
            r.input,
            r.interp,
            r.gpu.map_or("-".into(), |g| g.to_string()),
            ok
        ));
    }
    write("special_inputs.csv", csv)?;
    say!(
        "special inputs: {} results, {disagree} where the backends disagree{}",
        special.len(),
        if gpu.is_none() { " (no GPU)" } else { "" }
    );
    let size = if quick { 128 } else { 384 };
    for m in ["perlin85", "perlin02"] {
        st::bump_image(m, size)?
            .save_png(&out.join(format!("bump_{m}.png")))
            .map_err(|e| format!("error: {e}"))?;
    }
    bar.inc(1);
    match st::chart::magnitude(out, &mag, MAGNITUDE_METHODS)
        .and_then(|_| st::chart::texture_rate(out, &tex))
        .and_then(|_| st::chart::spectrum(out, &spectra))
        .and_then(|_| st::chart::periods(out, &periods, &mirror))
        .and_then(|_| st::chart::histogram(out, &histograms))
    {
        Ok(()) => say!(
            "wrote the studies' CSVs, charts and bump images under {}",
            out.display()
        ),
        Err(e) => say!(
            "wrote the studies' CSVs and bump images under {}; no charts: {e}",
            out.display()
        ),
    }
    Ok(())
}
