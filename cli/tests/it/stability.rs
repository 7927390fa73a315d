//! The stability studies' headline numbers (`salt_cli::stability`),
//! each bounded by the measurement and the theory, so a regression fails.

use salt_cli::stability as st;
use salt_tests::gpu;

/// Both backends on the magnitude sweep: the same breakdown points, and
/// every special input (NaN, infinities, -0, integers and their f32
/// neighbours, 1e30) gives the same result. (This found a real
/// difference: float-to-int conversion saturated at 2^31 - 1 in the
/// interpreter and at 2^31 - 128 on naga's GPU code; both now use the
/// latter, `ir::float_to_int`.)
#[test]
fn the_studies_agree_on_both_backends() {
    let Some(g) = gpu() else { return };
    let rows = st::magnitude(&["perlin02", "value"], 1000, Some(g));
    for m in ["perlin02", "value"] {
        for t in [1e-3, 1e-1] {
            assert_eq!(
                st::breakdown(&rows, m, "interp", false, t),
                st::breakdown(&rows, m, "gpu", false, t),
                "{m} at {t}"
            );
        }
    }
    // The GPU's texture unit (lavapipe filters exactly) gives the
    // interpreter's figures.
    let tex = st::texture_rate(2000, Some(g));
    for (cpu, gpu) in [("exact", "gpu-exact"), ("filtered", "gpu-filtered")] {
        for t in [1, 4, 16] {
            let at = |m: &str| {
                tex.iter()
                    .find(|r| r.mode == m && r.texels == t)
                    .unwrap()
                    .rms
            };
            assert!(
                (at(cpu) - at(gpu)).abs() <= 1e-3 * at(cpu),
                "{gpu} {t}: {} vs {}",
                at(gpu),
                at(cpu)
            );
        }
    }
    let special = st::special_inputs(Some(g));
    assert_eq!(special.len(), 7 * st::SPECIAL_INPUTS.len());
    for r in &special {
        let gv = r.gpu.expect("GPU ran");
        assert!(
            st::agree(r.interp, gv),
            "{} at {}: interp {} gpu {gv}",
            r.method,
            r.input,
            r.interp
        );
    }
    // NaN propagates through every gradient and value method.
    for r in special
        .iter()
        .filter(|r| r.input == "NaN" && r.method != "cell")
    {
        assert!(r.interp.is_nan(), "{}: {}", r.method, r.interp);
    }
}

/// Hash periods: the lattice repeats after exactly 256 (Perlin's
/// permutation), 61 (`x^2 mod 61`) and 289 cells; PCG shows none.
#[test]
fn hash_periods_are_exact() {
    for axis in 0..3 {
        assert_eq!(st::measured_period("perlin02", axis, 300), Some(256));
        assert_eq!(st::measured_period("olano", axis, 300), Some(61));
        assert_eq!(
            st::measured_period("perlin02:hash=mod289", axis, 300),
            Some(289)
        );
        assert_eq!(st::measured_period("perlin02:hash=pcg", axis, 300), None);
    }
}

/// `x^2 mod 61` takes 31 values and maps x and -x alike: 1D gradient
/// noise on it is odd (correlation -1); Perlin's permutation is not.
#[test]
fn mod61_mirror_symmetry_shows() {
    assert_eq!(st::mod61_range(), 31);
    let olano = st::mirror_correlation("olano", 5000);
    let perlin = st::mirror_correlation("perlin02", 5000);
    assert!(olano < -0.999, "{olano}");
    assert!(perlin.abs() < 0.3, "{perlin}");
}

/// f32 breakdown: perlin02's RMS error passes 1e-3 beyond |p| = 1e4 (an
/// f32 ulp there is ~1e-3); reducing coordinates by the period in f64
/// first moves it at least 100x further (here: beyond the sweep's 1e8).
#[test]
fn magnitude_breakdown_and_its_mitigation() {
    let rows = st::magnitude(&["perlin02", "olano"], 2000, None);
    for m in ["perlin02", "olano"] {
        let plain =
            st::breakdown(&rows, m, "interp", false, 1e-3).expect("f32 breaks down in the sweep");
        assert!(plain > 1e4 && plain < 1e6, "{m}: {plain}");
        match st::breakdown(&rows, m, "interp", true, 1e-3) {
            None => {}
            Some(mit) => assert!(mit >= 100.0 * plain, "{m}: {mit} vs {plain}"),
        }
        // Small coordinates are accurate to f32 rounding.
        let first = rows.iter().find(|r| r.method == m && !r.mitigated).unwrap();
        assert!(first.rms < 1e-6, "{m}: {}", first.rms);
    }
}

/// The cubic fade's second derivative jumps across cell faces (6 - 12t
/// goes from -6 to 6, times the gradient terms); the quintic's does not.
#[test]
fn cubic_fade_has_second_derivative_jumps_quintic_does_not() {
    let cubic = st::second_derivative_jump("perlin85", 20);
    let quintic = st::second_derivative_jump("perlin02", 20);
    assert!(cubic > 1.0, "{cubic}");
    assert!(quintic < 1e-6, "{quintic}");
}

/// Texture density: the factored texture's error falls as texels per
/// unit grow (bilinear interpolation: about 1/t^2 at high density), and
/// 8-bit filter weights change it by under 0.5%: the sampling error, not
/// the weights' precision, dominates at every density up to 16.
#[test]
fn texture_error_falls_with_density() {
    let rows = st::texture_rate(3000, None);
    for mode in ["exact", "filtered", "filtered-8bit"] {
        let v: Vec<(u32, f64)> = rows
            .iter()
            .filter(|r| r.mode == mode)
            .map(|r| (r.texels, r.rms))
            .collect();
        assert!(v.windows(2).all(|w| w[1].1 < w[0].1), "{mode}: {v:?}");
        let (t8, t16) = (
            v.iter().find(|x| x.0 == 8).unwrap().1,
            v.iter().find(|x| x.0 == 16).unwrap().1,
        );
        assert!(t8 / t16 > 2.5, "{mode}: 8 -> 16 texels only {t8} -> {t16}");
    }
    let at = |mode: &str, t| {
        rows.iter()
            .find(|r| r.mode == mode && r.texels == t)
            .unwrap()
            .rms
    };
    for t in [1, 4, 16] {
        let (q, f) = (at("filtered-8bit", t), at("filtered", t));
        assert!((q - f).abs() < 5e-3 * f, "{t} texels: {q} vs {f}");
    }
}

/// Spectrum and statistics: value noise keeps about twice the
/// low-frequency power of gradient noise (37% vs 19% below 0.25 cycles
/// per unit here); Perlin's edge gradients are isotropic (0.99) while
/// Olano's corner gradients favour the axes (1.14); gradient noise has
/// mean 0.
#[test]
fn spectra_and_statistics() {
    let p = |m: &str| st::power_spectrum(m, 3);
    let (value, perlin, olano) = (p("value"), p("perlin02"), p("olano"));
    let low = |s: &[f64]| st::power_below(s, 0.25);
    assert!(
        low(&value) > 1.5 * low(&perlin),
        "{} vs {}",
        low(&value),
        low(&perlin)
    );
    let (ap, ao) = (st::anisotropy(&perlin), st::anisotropy(&olano));
    assert!((0.9..1.1).contains(&ap), "perlin02 anisotropy {ap}");
    assert!(ao > ap + 0.05, "olano {ao} vs perlin02 {ap}");
    // Band-limited: little power above 1 cycle per unit.
    assert!(1.0 - st::power_below(&perlin, 1.0) < 0.1);
    for m in ["perlin02", "olano", "perlin85"] {
        let s = st::statistics(m, 3, 20_000);
        assert!(s.mean.abs() < 0.01, "{m}: mean {}", s.mean);
        assert!(
            s.min >= -1.05 && s.max <= 1.05,
            "{m}: [{}, {}]",
            s.min,
            s.max
        );
        assert_eq!(s.histogram.iter().sum::<usize>(), 20_000);
    }
}
