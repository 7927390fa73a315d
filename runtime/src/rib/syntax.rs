//! RIB syntax: the token stream as requests with positional arguments,
//! and the arguments' shapes (counts of numbers, handles, strings,
//! parameter lists with their declared types).

use super::lexer::Token;
use super::reader::Reader;
use crate::linalg::{self, Mat};
use logos::Logos;
use salt_compiler::diag::Code;
use salt_compiler::diag::{FileId, Span};
use salt_compiler::ParamValue;

/// One RIB argument.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Arg {
    Num(f64, Span),
    Str(String, Span),
    Array(Vec<Arg>, Span),
}

impl Arg {
    pub(super) fn span(&self) -> Span {
        match self {
            Arg::Num(_, s) | Arg::Str(_, s) | Arg::Array(_, s) => *s,
        }
    }
    pub(super) fn kind(&self) -> &'static str {
        match self {
            Arg::Num(..) => "a number",
            Arg::Str(..) => "a string",
            Arg::Array(..) => "an array",
        }
    }
}

impl Reader<'_> {
    /// The requests of `text` (file `file`), with their arguments.
    pub(super) fn requests(&mut self, file: FileId, text: &str) -> Vec<(String, Span, Vec<Arg>)> {
        let span_of = |r: std::ops::Range<usize>| Span::new(file, r.start, r.end);
        let mut out: Vec<(String, Span, Vec<Arg>)> = Vec::new();
        let lex = Token::lexer(text).spanned();
        let mut array: Option<(Vec<Arg>, usize)> = None;
        for (tok, range) in lex {
            let span = span_of(range.clone());
            let arg = match tok {
                Ok(Token::Name(n)) => {
                    if let Some((_, start)) = array.take() {
                        let s = span_of(start..start + 1);
                        self.error(
                            Code::RibSyntax,
                            s,
                            "this array is not closed before the next request",
                        )
                        .set_label("opened here");
                    }
                    out.push((n, span, Vec::new()));
                    continue;
                }
                Ok(Token::Number(v)) => Arg::Num(v, span),
                Ok(Token::Str(s)) => Arg::Str(s, span),
                Ok(Token::UnterminatedStr) => {
                    self.error(Code::RibSyntax, span, "unterminated string")
                        .set_label("no closing quote");
                    continue;
                }
                Ok(Token::Open) => {
                    if array.is_some() {
                        self.error(Code::RibSyntax, span, "RIB arrays do not nest");
                        continue;
                    }
                    array = Some((Vec::new(), range.start));
                    continue;
                }
                Ok(Token::Close) => match array.take() {
                    Some((items, start)) => Arg::Array(items, span_of(start..range.end)),
                    None => {
                        self.error(Code::RibSyntax, span, "`]` without `[`");
                        continue;
                    }
                },
                Err(()) => {
                    self.error(
                        Code::RibSyntax,
                        span,
                        format!("unexpected `{}` in RIB", &text[range]),
                    )
                    .set_label("not a number, string, bracket or request name");
                    continue;
                }
            };
            match (&mut array, out.last_mut()) {
                (Some((items, _)), _) if !matches!(arg, Arg::Array(..)) => items.push(arg),
                (_, Some(req)) => req.2.push(arg),
                (_, None) => {
                    self.error(Code::RibSyntax, arg.span(), "a value before any request");
                }
            }
        }
        if let Some((_, start)) = array {
            let s = span_of(start..start + 1);
            self.error(Code::RibSyntax, s, "the file ends inside this array")
                .set_label("opened here");
        }
        out
    }

    /// `n` numbers, inline or as one array.
    pub(super) fn numbers(
        &mut self,
        name: &str,
        span: Span,
        args: &[Arg],
        n: usize,
    ) -> Option<Vec<f64>> {
        let flat: Vec<&Arg> = match args {
            [Arg::Array(v, _)] => v.iter().collect(),
            _ => args.iter().collect(),
        };
        let nums: Option<Vec<f64>> = flat
            .iter()
            .map(|a| match a {
                Arg::Num(v, _) => Some(*v),
                _ => None,
            })
            .collect();
        match nums {
            Some(v) if v.len() == n => Some(v),
            _ => {
                let got = args.iter().map(Arg::kind).collect::<Vec<_>>().join(", ");
                self.error(
                    Code::RibSyntax,
                    span,
                    format!("`{name}` takes {n} number{}", if n == 1 { "" } else { "s" }),
                )
                .set_label(if got.is_empty() {
                    "no arguments".to_string()
                } else {
                    format!("got {got}")
                });
                None
            }
        }
    }

    /// An object or light handle: a number or a string.
    pub(super) fn handle(&mut self, name: &str, span: Span, arg: Option<&Arg>) -> Option<String> {
        match arg {
            Some(Arg::Num(v, _)) => Some(v.to_string()),
            Some(Arg::Str(s, _)) => Some(s.clone()),
            _ => {
                self.error(
                    Code::RibSyntax,
                    span,
                    format!("`{name}` needs a handle (a number or a string)"),
                );
                None
            }
        }
    }

    /// The leading string argument (a shader or file name).
    pub(super) fn string(&mut self, name: &str, span: Span, args: &[Arg]) -> Option<String> {
        match args.first() {
            Some(Arg::Str(s, _)) => Some(s.clone()),
            Some(Arg::Array(v, _)) if matches!(v.first(), Some(Arg::Str(..))) => match &v[0] {
                Arg::Str(s, _) => Some(s.clone()),
                _ => None,
            },
            other => {
                let sp = other.map_or(span, Arg::span);
                self.error(
                    Code::RibSyntax,
                    sp,
                    format!("`{name}` needs a name (a string) first"),
                );
                None
            }
        }
    }

    /// A parameter list: "type name" / "name" then a value or array.
    pub(super) fn params(&mut self, args: &[Arg]) -> Vec<(String, ParamValue)> {
        let mut out = Vec::new();
        let mut i = 0;
        while i < args.len() {
            let Arg::Str(key, kspan) = &args[i] else {
                self.error(
                    Code::RibSyntax,
                    args[i].span(),
                    format!(
                        "expected a parameter name (a string), found {}",
                        args[i].kind()
                    ),
                );
                i += 1;
                continue;
            };
            let Some(value) = args.get(i + 1) else {
                self.error(
                    Code::RibSyntax,
                    *kspan,
                    format!("parameter \"{key}\" has no value"),
                );
                break;
            };
            let words: Vec<&str> = key.split_whitespace().collect();
            let (ty, pname) = match words.as_slice() {
                [.., ty, name] if is_type(ty) => (Some(ty.to_string()), name.to_string()),
                [name] => (None, name.to_string()),
                _ => (None, key.clone()),
            };
            let ty = ty
                .or_else(|| self.declared.get(&pname).cloned())
                .or_else(|| standard_type(&pname).map(str::to_string));
            if let Some(v) = self.value(&pname, ty.as_deref(), value) {
                out.push((pname, v));
            }
            i += 2;
        }
        out
    }

    pub(super) fn value(&mut self, name: &str, ty: Option<&str>, v: &Arg) -> Option<ParamValue> {
        let items: Vec<&Arg> = match v {
            Arg::Array(items, _) => items.iter().collect(),
            other => vec![other],
        };
        let strings: Vec<&str> = items
            .iter()
            .filter_map(|a| match a {
                Arg::Str(s, _) => Some(s.as_str()),
                _ => None,
            })
            .collect();
        let nums: Vec<f64> = items
            .iter()
            .filter_map(|a| match a {
                Arg::Num(x, _) => Some(*x),
                _ => None,
            })
            .collect();
        let base = ty.map(|t| t.split('[').next().unwrap_or(t).trim().to_string());
        let want_string = base.as_deref() == Some("string");
        if want_string || (base.is_none() && !strings.is_empty()) {
            if strings.len() != items.len() || strings.is_empty() {
                self.error(
                    Code::RibSyntax,
                    v.span(),
                    format!("parameter \"{name}\" is a string, not {}", v.kind()),
                );
                return None;
            }
            return Some(ParamValue::Str(strings[0].to_string()));
        }
        if nums.len() != items.len() || nums.is_empty() {
            let what = base.as_deref().unwrap_or("number");
            self.error(
                Code::RibSyntax,
                v.span(),
                format!("parameter \"{name}\" is a {what}, not a string"),
            )
            .set_label("wrong type");
            return None;
        }
        let width = match base.as_deref() {
            Some("color" | "point" | "vector" | "normal") => 3,
            Some("matrix") => 16,
            _ => 1,
        };
        Some(match (width, nums.len()) {
            (1, 1) => ParamValue::Float(nums[0]),
            (3, 3) => ParamValue::Triple([nums[0], nums[1], nums[2]]),
            (16, 16) => ParamValue::Matrix(std::array::from_fn(|i| nums[i])),
            _ => ParamValue::Array(nums),
        })
    }
}

/// A point-valued parameter as points.
pub(super) fn points(params: &[(String, ParamValue)], name: &str) -> Option<Vec<[f64; 3]>> {
    params.iter().find_map(|(k, v)| {
        if k != name {
            return None;
        }
        match v {
            ParamValue::Array(a) if a.len() % 3 == 0 => {
                Some(a.chunks(3).map(|c| [c[0], c[1], c[2]]).collect())
            }
            ParamValue::Triple(t) => Some(vec![*t]),
            _ => None,
        }
    })
}

pub(super) fn is_type(w: &str) -> bool {
    let base = w.split('[').next().unwrap_or(w);
    matches!(
        base,
        "float"
            | "integer"
            | "int"
            | "color"
            | "point"
            | "vector"
            | "normal"
            | "matrix"
            | "string"
            | "hpoint"
    )
}

/// RIB's standard declarations of common parameter names.
pub(super) fn standard_type(name: &str) -> Option<&'static str> {
    Some(match name {
        "P" | "from" | "to" | "Pz" => "point",
        "Pw" => "hpoint",
        "width" | "constantwidth" => "float",
        "N" => "normal",
        "Cs" | "Os" | "lightcolor" | "specularcolor" | "color" | "background" => "color",
        "st" | "s" | "t" | "Ka" | "Kd" | "Ks" | "roughness" | "intensity" | "fov" | "coneangle"
        | "conedeltaangle" | "beamdistribution" | "mindistance" | "maxdistance" | "Km" => "float",
        "texturename" | "shadowname" | "mapname" | "shader" | "texture" | "archive" => "string",
        _ => return None,
    })
}

/// Rotation by `deg` degrees about `axis` (RenderMan's row-vector matrix).
pub fn rotate(deg: f64, axis: [f64; 3]) -> Mat {
    let len = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    if len == 0.0 {
        return linalg::IDENTITY;
    }
    let [x, y, z] = axis.map(|a| a / len);
    let (s, c) = deg.to_radians().sin_cos();
    let t = 1.0 - c;
    // The column-vector rotation matrix, transposed for row vectors.
    let r = [
        [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
        [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
        [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
    ];
    let mut m = linalg::IDENTITY;
    for i in 0..3 {
        for j in 0..3 {
            m[4 * i + j] = r[j][i];
        }
    }
    m
}
