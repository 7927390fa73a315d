//! `--noise auto`: choosing, per noise call, how a noise function is
//! evaluated, from measured speed and error (`salt bench` tables).
//!
//! A noise *function* is its gradient, fade and hash: they decide the look,
//! and changing them changes the picture, not the accuracy. Its
//! *evaluation* (ALU, factored texture read exactly, or filtered by the
//! texture unit, at some texels per lattice unit) is what `auto` chooses:
//! the fastest measured evaluation whose max error against the function's
//! exact f64 value is within the tolerance, for the call's dimension.
//!
//! - `auto` is `olano:eval=auto` (Olano's noise is the one with texture
//!   evaluations); `METHOD:eval=auto` chooses among METHOD's evaluations.
//! - `METHOD:texels=auto` keeps METHOD's evaluation and picks the fewest
//!   texels per lattice unit that meet the tolerance.
//!
//! The default table ([`DEFAULT_TABLE`], `auto_table.csv`) is `salt bench
//! --write-table` output from the machine named in its rows; a user's own
//! `bench.csv` can replace it (`--noise-table`).

use super::spec::Spec;

/// `salt bench --write-table` output committed with the compiler.
pub const DEFAULT_TABLE: &str = include_str!("auto_table.csv");

/// What a request may vary.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scope {
    /// Any evaluation (and texture density) of the function.
    Evaluation,
    /// Only the texture density of the given evaluation.
    Texels,
}

/// Splits an `auto` request into the base method text and its scope, or
/// `None` for an ordinary method.
pub fn request(text: &str) -> Option<(String, Scope)> {
    let t = text.trim();
    if t == "auto" {
        return Some(("olano".into(), Scope::Evaluation));
    }
    for (key, scope) in [
        ("eval=auto", Scope::Evaluation),
        ("texels=auto", Scope::Texels),
    ] {
        if t.contains(key) {
            let base = t
                .replace(&format!(",{key}"), "")
                .replace(&format!("{key},"), "")
                .replace(key, "");
            let base = base.trim_end_matches(':').to_string();
            return Some((base, scope));
        }
    }
    None
}

/// One measured method at one dimension.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    /// The method as `salt bench` names it (parseable by [`Spec::parse`]).
    pub method: String,
    pub spec: Spec,
    pub dim: usize,
    /// Backend the speed was measured on (`gpu` preferred, else `interp`).
    pub backend: String,
    pub ns: f64,
    pub max_error: f64,
    pub rms_error: f64,
}

/// Parses a bench table (CSV with a header naming at least `method`,
/// `dim`, `backend`, `median_ns`, `max_error`; other columns are ignored).
/// Per method and dimension the `gpu` row is kept over the `interp` row;
/// rows of other backends and peers are skipped.
pub fn parse_table(text: &str) -> Result<Vec<Measured>, String> {
    let mut lines = text
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'));
    let header: Vec<&str> = lines
        .next()
        .ok_or("the noise table is empty")?
        .split(',')
        .map(str::trim)
        .collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| format!("the noise table has no `{name}` column"))
    };
    let (cm, cd, cb, cn, ce) = (
        col("method")?,
        col("dim")?,
        col("backend")?,
        col("median_ns")?,
        col("max_error")?,
    );
    let cr = col("rms_error").ok();
    let mut out: Vec<Measured> = Vec::new();
    for (i, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let get = |c: usize| cells.get(c).copied().unwrap_or("");
        let backend = get(cb);
        if backend != "gpu" && backend != "interp" {
            continue;
        }
        let Ok(spec) = Spec::parse(get(cm)) else {
            continue; // a peer library or a method this build does not know
        };
        let num = |c: usize| -> Result<f64, String> {
            get(c)
                .parse()
                .map_err(|_| format!("noise table row {}: `{}` is not a number", i + 2, get(c)))
        };
        let m = Measured {
            method: get(cm).to_string(),
            spec,
            dim: num(cd)? as usize,
            backend: backend.to_string(),
            ns: num(cn)?,
            max_error: num(ce)?,
            rms_error: cr.map(num).transpose()?.unwrap_or(f64::NAN),
        };
        match out.iter_mut().find(|o| o.spec == m.spec && o.dim == m.dim) {
            Some(o) if o.backend == "interp" && m.backend == "gpu" => *o = m,
            Some(_) => {}
            None => out.push(m),
        }
    }
    if out.is_empty() {
        return Err("the noise table has no gpu or interp rows".into());
    }
    Ok(out)
}

/// What `auto` chose and why (for `salt compile --explain-noise`).
#[derive(Clone, Debug, PartialEq)]
pub struct Choice {
    pub spec: Spec,
    pub method: String,
    pub reason: String,
}

/// Chooses the evaluation of `base`'s function for `dim`.
pub fn choose(
    base: &Spec,
    dim: usize,
    tolerance: f64,
    scope: Scope,
    table: &[Measured],
) -> Result<Choice, String> {
    let same_function =
        |s: &Spec| s.gradient == base.gradient && s.fade == base.fade && s.hash == base.hash;
    let candidates: Vec<&Measured> = table
        .iter()
        .filter(|m| m.dim == dim && same_function(&m.spec))
        .filter(|m| scope == Scope::Evaluation || m.spec.eval == base.eval)
        .collect();
    if candidates.is_empty() {
        return Err(format!(
            "the noise table has no measurement of {} in {dim}D",
            base.ident()
        ));
    }
    let meets: Vec<&&Measured> = candidates
        .iter()
        .filter(|m| m.max_error <= tolerance)
        .collect();
    let pick = |m: &Measured, why: String| Choice {
        spec: m.spec,
        method: m.method.clone(),
        reason: why,
    };
    if meets.is_empty() {
        let best = candidates
            .iter()
            .min_by(|a, b| a.max_error.total_cmp(&b.max_error))
            .expect("non-empty");
        return Ok(pick(
            best,
            format!(
                "no measured evaluation meets {tolerance:e} in {dim}D; the most accurate, {} (max error {:.2e}), is used",
                best.method, best.max_error
            ),
        ));
    }
    let best = match scope {
        Scope::Evaluation => meets
            .iter()
            .min_by(|a, b| a.ns.total_cmp(&b.ns))
            .expect("non-empty"),
        Scope::Texels => meets
            .iter()
            .min_by_key(|m| m.spec.texels)
            .expect("non-empty"),
    };
    let why = match scope {
        Scope::Evaluation => format!(
            "fastest of {} measured evaluations within {tolerance:e} in {dim}D: {:.2} ns/eval ({}), max error {:.2e}",
            meets.len(),
            best.ns,
            best.backend,
            best.max_error
        ),
        Scope::Texels => format!(
            "fewest texels per unit within {tolerance:e} in {dim}D: {} (max error {:.2e})",
            best.spec.texels, best.max_error
        ),
    };
    Ok(pick(best, why))
}

#[cfg(test)]
mod tests {
    use super::*;

    const TABLE: &str = "method,dim,backend,median_ns,max_error,rms_error
olano,3,gpu,10,1e-6,1e-7
olano:eval=texture;texels=2,3,gpu,4,0.02,0.005
olano:eval=texture;texels=8,3,gpu,5,0.002,0.0004
olano:eval=texture;texels=8,3,interp,50,0.002,0.0004
perlin02,3,gpu,6,1e-6,1e-7
noise-crate:perlin,3,native,30,not comparable,not comparable
";

    #[test]
    fn chooses_the_fastest_within_tolerance_and_explains() {
        let t = parse_table(TABLE).unwrap();
        assert_eq!(t.len(), 4, "gpu rows win over interp, peers are skipped");
        let base = Spec::preset("olano").unwrap();
        let c = |tol| choose(&base, 3, tol, Scope::Evaluation, &t).unwrap();
        assert_eq!(c(0.1).method, "olano:eval=texture;texels=2");
        assert_eq!(c(0.005).method, "olano:eval=texture;texels=8");
        assert_eq!(c(1e-4).method, "olano");
        assert!(c(1e-9).reason.contains("no measured evaluation meets"));
        let tex = Spec::parse("olano-texture").unwrap();
        let d = choose(&tex, 3, 0.01, Scope::Texels, &t).unwrap();
        assert_eq!(d.spec.texels, 8);
        assert!(choose(&base, 2, 0.1, Scope::Evaluation, &t).is_err());
    }

    #[test]
    fn requests_name_their_scope() {
        assert_eq!(request("auto"), Some(("olano".into(), Scope::Evaluation)));
        assert_eq!(
            request("olano:eval=auto"),
            Some(("olano".into(), Scope::Evaluation))
        );
        assert_eq!(
            request("olano-texture:texels=auto"),
            Some(("olano-texture".into(), Scope::Texels))
        );
        assert_eq!(request("perlin02"), None);
    }

    #[test]
    fn the_default_table_parses_and_covers_olano() {
        let t = parse_table(DEFAULT_TABLE).unwrap();
        for dim in 1..=4 {
            assert!(t.iter().any(|m| m.dim == dim && m.method == "olano"));
        }
    }
}
