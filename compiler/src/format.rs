//! RSL's `printf`/`format` conversions: one implementation for the
//! compile-time `format()` of constants and the interpreter's `printf`.
//!
//! `%%` is a percent sign; otherwise `%`, optional flags, width and
//! precision (`-`, digits, `.`), then a conversion letter. A string
//! argument prints as itself whatever the letter; a number or a triple
//! prints each component (separated by spaces), with the precision when
//! one is given (`%.3f`), truncated to an integer for `%d` and `%i`.
//! Missing arguments print nothing; an unknown letter prints as written.

/// One argument: a string, or a value's components (1 for a float, 3 for
/// a triple, 16 for a matrix).
pub enum Arg<'a> {
    Str(&'a str),
    Num(&'a [f64]),
}

/// `fmt` with its conversions replaced by `args` in order.
pub fn format(fmt: &str, args: &[Arg]) -> String {
    let mut out = String::new();
    let mut next = args.iter();
    let mut chars = fmt.chars().peekable();
    while let Some(c) = chars.next() {
        if c != '%' {
            out.push(c);
            continue;
        }
        let mut spec = String::new();
        while let Some(&d) = chars.peek() {
            if d.is_ascii_digit() || d == '.' || d == '-' {
                spec.push(d);
                chars.next();
            } else {
                break;
            }
        }
        let precision: Option<usize> = spec.split_once('.').and_then(|(_, p)| p.parse().ok());
        let Some(conv) = chars.next() else {
            out.push('%');
            out.push_str(&spec);
            break;
        };
        if conv == '%' {
            out.push('%');
            continue;
        }
        if !"fgedispcvnm".contains(conv) {
            out.push('%');
            out.push_str(&spec);
            out.push(conv);
            continue;
        }
        match next.next() {
            Some(Arg::Str(s)) => out.push_str(s),
            Some(Arg::Num(v)) => {
                let parts: Vec<String> = v
                    .iter()
                    .map(|x| match (conv, precision) {
                        ('d' | 'i', _) => format!("{}", x.trunc()),
                        (_, Some(p)) => format!("{x:.p$}"),
                        (_, None) => format!("{x}"),
                    })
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
    }
}
