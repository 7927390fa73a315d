//! What the charts of `salt bench` and `salt stability` share: the font.
//! plotters draws text with a TrueType font registered at run time:
//! `SALT_FONT`, else DejaVu Sans where Debian puts it
//! (`fonts-dejavu-core`, which `.ci/run` installs).

use plotters::style::FontStyle;

fn font() -> Option<&'static [u8]> {
    let candidates = [
        std::env::var("SALT_FONT").unwrap_or_default(),
        "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf".into(),
        "/usr/share/fonts/dejavu/DejaVuSans.ttf".into(),
    ];
    let bytes = candidates
        .iter()
        .filter(|p| !p.is_empty())
        .find_map(|p| std::fs::read(p).ok())?;
    Some(Box::leak(bytes.into_boxed_slice()))
}

/// Registers the font as "sans-serif" once, or says why it cannot.
pub fn ensure_font() -> Result<(), String> {
    static OK: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let ok = *OK.get_or_init(|| match font() {
        Some(f) => plotters::style::register_font("sans-serif", FontStyle::Normal, f).is_ok(),
        None => false,
    });
    if ok {
        Ok(())
    } else {
        Err("no TrueType font for the chart (install fonts-dejavu-core or set SALT_FONT)".into())
    }
}
