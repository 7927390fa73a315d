//! RSL's `printf`/`format` conversions: one implementation for the
//! compile-time `format()` of constants and the interpreter's `printf`.
//!
//! `%%` is a percent sign; otherwise `%`, optional flags, width and
//! precision (`-`, digits, `.`), then a conversion letter. A string
//! argument prints as itself whatever the letter; a number or a triple
//! prints each component (separated by spaces), with the precision when
//! one is given (`%.3f`), truncated to an integer for `%d` and `%i`, each
//! padded to the width (on the left, or on the right after `-`). Missing
//! arguments print nothing; an unknown letter prints as written.
//!
//! Widths and precisions above [`MAX_FIELD`] are refused by [`check`]
//! (the compiler's diagnostic at the call) and clamped by [`format`], so
//! no format string can make one conversion print more than that many
//! characters a component.

/// The largest width or precision a conversion may ask for: far past
/// the 17 significant digits an `f64` holds, and small enough that no
/// format string makes a large string.
pub const MAX_FIELD: usize = 100;

/// One argument: a string, or a value's components (1 for a float, 3 for
/// a triple, 16 for a matrix).
pub enum Arg<'a> {
    Str(&'a str),
    Num(&'a [f64]),
}

/// One `%` conversion's flags, as written: `-`, the width and the
/// precision (`None` when absent or too long to be a number).
struct Spec {
    text: String,
    left: bool,
    width: Option<usize>,
    precision: Option<usize>,
    /// A width or precision written but beyond `usize` (always past
    /// [`MAX_FIELD`]).
    overflow: bool,
}

impl Spec {
    fn read(chars: &mut std::iter::Peekable<std::str::Chars>) -> Spec {
        let mut text = String::new();
        while let Some(&d) = chars.peek() {
            if d.is_ascii_digit() || d == '.' || d == '-' {
                text.push(d);
                chars.next();
            } else {
                break;
            }
        }
        let left = text.starts_with('-');
        let digits = text.trim_start_matches('-');
        let (w, p) = match digits.split_once('.') {
            Some((w, p)) => (w, Some(p)),
            None => (digits, None),
        };
        let mut overflow = false;
        let mut number = |s: &str| -> Option<usize> {
            if s.is_empty() || !s.bytes().all(|b| b.is_ascii_digit()) {
                return None;
            }
            let n = s.parse().ok();
            overflow |= n.is_none();
            n
        };
        let width = number(w);
        let precision = match p {
            // `%.f` is precision 0, as in C.
            Some("") => Some(0),
            Some(p) => number(p),
            None => None,
        };
        Spec {
            text,
            left,
            width,
            precision,
            overflow,
        }
    }

    /// Why this conversion cannot be printed as written, if it cannot.
    fn problem(&self, conv: char) -> Option<String> {
        let too_large = |n: Option<usize>| self.overflow || n.is_some_and(|n| n > MAX_FIELD);
        if too_large(self.width) || too_large(self.precision) {
            Some(format!(
                "`%{}{conv}` asks for more than {MAX_FIELD} characters (the widest width and precision Salt prints)",
                self.text
            ))
        } else {
            None
        }
    }
}

/// The first conversion of `fmt` that [`format`] would have to clamp,
/// as a message for a diagnostic at the call.
pub fn check(fmt: &str) -> Result<(), String> {
    let mut chars = fmt.chars().peekable();
    while let Some(c) = chars.next() {
        if c != '%' {
            continue;
        }
        let spec = Spec::read(&mut chars);
        match chars.next() {
            Some(conv) if "fgedispcvnm".contains(conv) => {
                if let Some(p) = spec.problem(conv) {
                    return Err(p);
                }
            }
            Some(_) => {}
            None => break,
        }
    }
    Ok(())
}

/// `fmt` with its conversions replaced by `args` in order (widths and
/// precisions clamped to [`MAX_FIELD`]).
pub fn format(fmt: &str, args: &[Arg]) -> String {
    let mut out = String::new();
    let mut next = args.iter();
    let mut chars = fmt.chars().peekable();
    while let Some(c) = chars.next() {
        if c != '%' {
            out.push(c);
            continue;
        }
        let spec = Spec::read(&mut chars);
        let Some(conv) = chars.next() else {
            out.push('%');
            out.push_str(&spec.text);
            break;
        };
        if conv == '%' {
            out.push('%');
            continue;
        }
        if !"fgedispcvnm".contains(conv) {
            out.push('%');
            out.push_str(&spec.text);
            out.push(conv);
            continue;
        }
        let width = spec.width.unwrap_or(0).min(MAX_FIELD);
        let precision = spec.precision.map(|p| p.min(MAX_FIELD));
        let pad = |s: String| {
            if spec.left {
                format!("{s:<width$}")
            } else {
                format!("{s:>width$}")
            }
        };
        match next.next() {
            Some(Arg::Str(s)) => out.push_str(&pad(s.to_string())),
            Some(Arg::Num(v)) => {
                let parts: Vec<String> = v
                    .iter()
                    .map(|x| match (conv, precision) {
                        ('d' | 'i', _) => format!("{}", x.trunc()),
                        (_, Some(p)) => format!("{x:.p$}"),
                        (_, None) => format!("{x}"),
                    })
                    .map(pad)
                    .collect();
                out.push_str(&parts.join(" "));
            }
            None => {}
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversions() {
        let p = [1.0, 0.5, -2.25];
        let s = [0.123456];
        assert_eq!(
            format(
                "P = %p, s = %.3f, %s%%, %d",
                &[Arg::Num(&p), Arg::Num(&s), Arg::Str("ok"), Arg::Num(&[7.9])]
            ),
            "P = 1 0.5 -2.25, s = 0.123, ok%, 7"
        );
        assert_eq!(format("%q %", &[]), "%q %");
        assert_eq!(format("%f and %f", &[Arg::Num(&[1.0])]), "1 and ");
        let args = [Arg::Num(&[2.25]), Arg::Num(&[3.0]), Arg::Num(&[2.5])];
        assert_eq!(format("[%5.1f|%-4d|%.f]", &args), "[  2.2|3   |2]");
    }

    #[test]
    fn fields_are_checked_at_the_limit_and_clamped_past_it() {
        let at = format!("%.{MAX_FIELD}f");
        assert_eq!(check(&at), Ok(()));
        assert_eq!(format(&at, &[Arg::Num(&[1.0])]).len(), MAX_FIELD + 2);
        for past in [
            format!("%.{}f", MAX_FIELD + 1),
            format!("%{}f", MAX_FIELD + 1),
            "%.2147483647f".to_string(),
            "%.65536f".to_string(),
            "%.99999999999999999999999f".to_string(),
        ] {
            let e = check(&past).unwrap_err();
            assert!(e.contains(&past), "{e}");
            assert!(e.contains("more than 100 characters"), "{e}");
            // Clamped, not a panic.
            assert!(format(&past, &[Arg::Num(&[1.5])]).len() <= MAX_FIELD + 2);
        }
        assert_eq!(check("%%.999999f %q"), Ok(()));
    }
}
