//! The RIB requests for the primitives Salt dices into meshes
//! ([`crate::scene::tessellate`]): `Basis`, `Patch "bicubic"`,
//! `PatchMesh`, `NuPatch` (`TrimCurve` is ignored with a warning),
//! `SubdivisionMesh` (Catmull-Clark), `Points` and `Curves`. Counts are
//! checked against their arrays before anything is built, and the diced
//! size of one primitive is bounded.

use super::reader::Reader;
use super::syntax::{points, Arg};
use super::Geometry;
use crate::linalg;
use crate::scene::tessellate::{self, Basis, Diced, MeshAxis, NurbsAxis};
use salt_compiler::diag::Code;
use salt_compiler::diag::Span;
use salt_compiler::ParamValue;

use tessellate::MAX_VERTICES as MAX_DICED_VERTICES;

/// The numbers of an argument (a number or an array of them).
fn numbers_of(a: Option<&Arg>) -> Option<Vec<f64>> {
    match a? {
        Arg::Num(n, _) => Some(vec![*n]),
        Arg::Array(v, _) => v
            .iter()
            .map(|x| match x {
                Arg::Num(n, _) => Some(*n),
                _ => None,
            })
            .collect(),
        Arg::Str(..) => None,
    }
}

fn string_of(a: Option<&Arg>) -> Option<String> {
    match a? {
        Arg::Str(s, _) => Some(s.clone()),
        _ => None,
    }
}

/// A float parameter's values.
fn floats(params: &[(String, ParamValue)], name: &str) -> Option<Vec<f64>> {
    params.iter().find_map(|(k, v)| match (k == name, v) {
        (true, ParamValue::Float(f)) => Some(vec![*f]),
        (true, ParamValue::Array(a)) => Some(a.clone()),
        _ => None,
    })
}

/// "st" as pairs.
fn st_pairs(params: &[(String, ParamValue)]) -> Option<Vec<[f64; 2]>> {
    floats(params, "st").map(|a| a.chunks_exact(2).map(|c| [c[0], c[1]]).collect())
}

impl Reader<'_> {
    /// A count argument: a whole number from `min` to 10^6.
    fn count(
        &mut self,
        name: &str,
        span: Span,
        what: &str,
        a: Option<&Arg>,
        min: usize,
    ) -> Option<usize> {
        match numbers_of(a).as_deref() {
            Some([n]) if n.fract() == 0.0 && *n >= min as f64 && *n <= 1e6 => Some(*n as usize),
            _ => {
                self.error(
                    Code::RibPrimitive,
                    a.map_or(span, Arg::span),
                    format!("`{name}`: {what} must be a whole number from {min} to 10^6"),
                );
                None
            }
        }
    }

    fn add_diced(&mut self, name: &str, d: Diced, span: Span) {
        if d.p.len() > MAX_DICED_VERTICES {
            self.error(
                Code::RibLimit,
                span,
                format!(
                    "`{name}` dices into {} vertices, more than {MAX_DICED_VERTICES}",
                    d.p.len()
                ),
            );
            return;
        }
        if d.faces.is_empty() {
            return;
        }
        self.add_geometry(
            Geometry::Mesh {
                faces: d.faces,
                p: d.p,
                n: Some(d.n),
                st: Some(d.st),
                colors: (d.cs.is_some() || d.os.is_some())
                    .then_some(super::VertexColors { cs: d.cs, os: d.os }),
                uv: (!d.uv.is_empty()).then_some(d.uv),
            },
            span,
        );
    }

    /// `TextureCoordinates` applied to a diced patch's default s, t.
    fn map_default_st(&self, d: &mut Diced) {
        let tc = self.attrs.texture_coordinates;
        if tc != super::DEFAULT_TEXTURE_COORDINATES {
            for st in &mut d.st {
                *st = super::map_texture_coordinates(&tc, st[0], st[1]).0;
            }
        }
    }

    /// The eye (the camera's origin) in the current object space.
    fn eye(&self) -> [f64; 3] {
        let inv = linalg::inverse(&self.ctm);
        [inv[12], inv[13], inv[14]]
    }

    /// `Basis ubasis ustep vbasis vstep`: a name (its step is RISpec's
    /// unless given) or 16 numbers.
    pub(super) fn basis(&mut self, name: &str, span: Span, args: &[Arg]) {
        let mut bases = Vec::new();
        let mut i = 0;
        while bases.len() < 2 {
            let b = match args.get(i) {
                Some(Arg::Str(s, sp)) => match Basis::named(s) {
                    Some(b) => b,
                    None => {
                        self.error(Code::RibPrimitive, *sp, format!("unknown basis \"{s}\""))
                            .add_note("help: RIB's bases are \"bezier\", \"b-spline\", \"catmull-rom\", \"hermite\" and \"power\", or 16 numbers");
                        return;
                    }
                },
                Some(a @ Arg::Array(..)) => match numbers_of(Some(a)) {
                    Some(m) if m.len() == 16 => Basis {
                        m: std::array::from_fn(|k| m[k]),
                        step: 1,
                    },
                    _ => {
                        self.error(
                            Code::RibPrimitive,
                            a.span(),
                            "a basis matrix has 16 numbers",
                        );
                        return;
                    }
                },
                _ => {
                    self.error(
                        Code::RibPrimitive,
                        span,
                        format!("`{name}` takes a u basis and step, then a v basis and step"),
                    );
                    return;
                }
            };
            i += 1;
            let step = match args.get(i) {
                Some(Arg::Num(n, _)) if n.fract() == 0.0 && (1.0..=4.0).contains(n) => {
                    i += 1;
                    *n as usize
                }
                Some(Arg::Num(_, sp)) => {
                    self.error(Code::RibPrimitive, *sp, "a basis step is 1, 2, 3 or 4");
                    return;
                }
                _ => b.step,
            };
            bases.push(Basis { step, ..b });
        }
        self.attrs.basis = [bases[0], bases[1]];
    }

    /// `Patch "bicubic"` and `PatchMesh type nu uwrap nv vwrap`.
    pub(super) fn patch_mesh(&mut self, name: &str, span: Span, args: &[Arg]) {
        let Some(kind) = string_of(args.first()) else {
            self.error(
                Code::RibPrimitive,
                span,
                format!("`{name}` needs \"bilinear\" or \"bicubic\" first"),
            );
            return;
        };
        let cubic = match kind.as_str() {
            "bicubic" => true,
            "bilinear" => false,
            other => {
                self.error(
                    Code::RibPrimitive,
                    args[0].span(),
                    format!("`{name}`: unknown patch type \"{other}\""),
                );
                return;
            }
        };
        let (nu, uwrap, nv, vwrap, rest) = if name == "Patch" {
            let n = if cubic { 4 } else { 2 };
            (n, false, n, false, args.get(1..).unwrap_or(&[]))
        } else {
            let wrap = |a: Option<&Arg>, this: &mut Self| match string_of(a).as_deref() {
                Some("periodic") => Some(true),
                Some("nonperiodic") => Some(false),
                _ => {
                    this.error(
                        Code::RibPrimitive,
                        a.map_or(span, Arg::span),
                        format!("`{name}`: a wrap mode is \"periodic\" or \"nonperiodic\""),
                    );
                    None
                }
            };
            let (Some(nu), Some(uwrap), Some(nv), Some(vwrap)) = (
                self.count(name, span, "nu", args.get(1), 2),
                wrap(args.get(2), self),
                self.count(name, span, "nv", args.get(3), 2),
                wrap(args.get(4), self),
            ) else {
                return;
            };
            (nu, uwrap, nv, vwrap, args.get(5..).unwrap_or(&[]))
        };
        let params = self.params(rest);
        let Some(p) = points(&params, "P") else {
            self.error(Code::RibPrimitive, span, format!("`{name}` needs \"P\""));
            return;
        };
        if p.len() != nu * nv {
            self.error(
                Code::RibPrimitive,
                span,
                format!(
                    "`{name}`: {nu} x {nv} control points need {} in \"P\", not {}",
                    nu * nv,
                    p.len()
                ),
            );
            return;
        }
        let [ub, vb] = self.attrs.basis;
        let axis = |count, basis: Basis, periodic| MeshAxis {
            count,
            basis: cubic.then_some(basis),
            periodic,
        };
        let (u, v) = (axis(nu, ub, uwrap), axis(nv, vb, vwrap));
        let triples = |name: &str| {
            floats(&params, name).map(|a| {
                a.chunks_exact(3)
                    .map(|c| [c[0], c[1], c[2]])
                    .collect::<Vec<_>>()
            })
        };
        let (st, cs, os) = (st_pairs(&params), triples("Cs"), triples("Os"));
        let varying = tessellate::Varying {
            st: st.as_deref(),
            cs: cs.as_deref(),
            os: os.as_deref(),
        };
        match tessellate::patch_mesh(&p, u, v, &varying) {
            Some(mut d) => {
                if varying.st.is_none() {
                    self.map_default_st(&mut d);
                }
                self.add_diced(name, d, span)
            }
            None => {
                self.error(Code::RibPrimitive,
                    span,
                    format!("`{name}`: {nu} x {nv} control points do not make whole patches with steps {} and {}", ub.step, vb.step),
                );
            }
        }
    }

    /// `NuPatch nu uorder uknot umin umax nv vorder vknot vmin vmax`.
    pub(super) fn nu_patch(&mut self, name: &str, span: Span, args: &[Arg]) {
        let axis = |at: usize, this: &mut Self| -> Option<NurbsAxis> {
            let count = this.count(name, span, "the control point count", args.get(at), 2)?;
            let order = this.count(name, span, "the order", args.get(at + 1), 2)?;
            let (Some(knots), Some(min), Some(max)) = (
                numbers_of(args.get(at + 2)),
                numbers_of(args.get(at + 3)),
                numbers_of(args.get(at + 4)),
            ) else {
                this.error(Code::RibPrimitive, span, format!("`{name}` takes, per direction, a count, an order, knots, and the parameter range"));
                return None;
            };
            let a = NurbsAxis {
                count,
                order,
                knots,
                min: min[0],
                max: max[0],
            };
            if let Err(e) = a.check() {
                this.error(
                    Code::RibPrimitive,
                    args.get(at + 2).map_or(span, Arg::span),
                    format!("`{name}`: {e}"),
                );
                return None;
            }
            Some(a)
        };
        let (Some(u), Some(v)) = (axis(0, self), axis(5, self)) else {
            return;
        };
        let params = self.params(args.get(10..).unwrap_or(&[]));
        let pw: Option<Vec<[f64; 4]>> = match (floats(&params, "Pw"), points(&params, "P")) {
            (Some(pw), _) if pw.len() % 4 == 0 => {
                Some(pw.chunks(4).map(|c| [c[0], c[1], c[2], c[3]]).collect())
            }
            (_, Some(p)) => Some(p.iter().map(|q| [q[0], q[1], q[2], 1.0]).collect()),
            _ => None,
        };
        let Some(pw) = pw else {
            self.error(
                Code::RibPrimitive,
                span,
                format!("`{name}` needs \"P\" or \"Pw\""),
            );
            return;
        };
        if pw.len() != u.count * v.count {
            self.error(
                Code::RibPrimitive,
                span,
                format!(
                    "`{name}`: {} x {} control points are needed, {} given",
                    u.count,
                    v.count,
                    pw.len()
                ),
            );
            return;
        }
        let mut d = tessellate::nurbs(&pw, &u, &v);
        self.map_default_st(&mut d);
        self.add_diced(name, d, span);
    }

    /// `SubdivisionMesh "catmull-clark" nverts verts tags nargs intargs
    /// floatargs ...`: the tag `interpolateboundary` is honoured, others
    /// are ignored with a warning.
    pub(super) fn subdivision_mesh(&mut self, name: &str, span: Span, args: &[Arg]) {
        let scheme = string_of(args.first());
        if scheme.as_deref() != Some("catmull-clark") {
            self.error(
                Code::RibPrimitive,
                args.first().map_or(span, Arg::span),
                format!("`{name}`: Salt subdivides \"catmull-clark\" meshes"),
            );
            return;
        }
        let (Some(nverts), Some(verts)) = (numbers_of(args.get(1)), numbers_of(args.get(2))) else {
            self.error(
                Code::RibPrimitive,
                span,
                format!("`{name}` needs the vertex counts and the vertex indices"),
            );
            return;
        };
        let mut at = 3;
        let mut interpolate = false;
        if let Some(Arg::Array(tags, _)) = args.get(3) {
            for t in tags {
                match t {
                    Arg::Str(t, _) if t == "interpolateboundary" => interpolate = true,
                    Arg::Str(t, _) => self.ignore(&format!("SubdivisionMesh tag \"{t}\""), span),
                    Arg::Num(..) | Arg::Array(..) => {}
                }
            }
            at = 7;
        }
        let params = self.params(args.get(at..).unwrap_or(&[]));
        let Some(p) = points(&params, "P") else {
            self.error(Code::RibPrimitive, span, format!("`{name}` needs \"P\""));
            return;
        };
        let whole = |v: &[f64]| v.iter().all(|x| *x >= 0.0 && x.fract() == 0.0 && *x <= 1e9);
        let total: f64 = nverts.iter().sum();
        if !whole(&nverts) || nverts.iter().any(|n| *n < 3.0) || total != verts.len() as f64 {
            self.error(
                Code::RibPrimitive,
                span,
                format!(
                    "`{name}`: the vertex counts (3 or more each) must add up to the {} indices",
                    verts.len()
                ),
            );
            return;
        }
        if !whole(&verts) || verts.iter().any(|v| *v as usize >= p.len()) {
            self.error(
                Code::RibPrimitive,
                span,
                format!(
                    "`{name}`: a vertex index is not one of \"P\"'s {} points",
                    p.len()
                ),
            );
            return;
        }
        let mut faces = Vec::new();
        let mut k = 0;
        for n in &nverts {
            let n = *n as usize;
            faces.push(
                verts[k..k + n]
                    .iter()
                    .map(|v| *v as usize)
                    .collect::<Vec<_>>(),
            );
            k += n;
        }
        // Levels of subdivision: 3, fewer when the mesh is large (each
        // level makes 4 quads of one).
        let quads: usize = faces.iter().map(Vec::len).sum();
        let levels = (1..=3)
            .rev()
            .find(|l| quads << (2 * (l - 1)) <= MAX_DICED_VERTICES / 2)
            .unwrap_or(1);
        let d = tessellate::catmull_clark(&faces, &p, levels, interpolate);
        self.add_diced(name, d, span);
    }

    /// `Points "P" [...] ("width" [...] | "constantwidth" w)`.
    pub(super) fn points_request(&mut self, name: &str, span: Span, args: &[Arg]) {
        let params = self.params(args);
        let Some(p) = points(&params, "P") else {
            self.error(Code::RibPrimitive, span, format!("`{name}` needs \"P\""));
            return;
        };
        let widths = floats(&params, "width")
            .filter(|w| w.len() == p.len())
            .or_else(|| floats(&params, "constantwidth").map(|w| vec![w[0]]))
            .unwrap_or_else(|| vec![1.0]);
        if p.len() * 8 > MAX_DICED_VERTICES {
            self.error(
                Code::RibLimit,
                span,
                format!(
                    "`{name}`: {} points are more than {}",
                    p.len(),
                    MAX_DICED_VERTICES / 8
                ),
            );
            return;
        }
        let eye = self.eye();
        self.add_diced(name, tessellate::points(&p, &widths, eye), span);
    }

    /// `Curves type nvertices wrap "P" [...] ...`: ribbons facing the
    /// camera; "width" values are averaged per curve.
    pub(super) fn curves_request(&mut self, name: &str, span: Span, args: &[Arg]) {
        let cubic = match string_of(args.first()).as_deref() {
            Some("cubic") => Some(self.attrs.basis[1]),
            Some("linear") => None,
            _ => {
                self.error(
                    Code::RibPrimitive,
                    args.first().map_or(span, Arg::span),
                    format!("`{name}` needs \"linear\" or \"cubic\" first"),
                );
                return;
            }
        };
        let Some(counts) = numbers_of(args.get(1)) else {
            self.error(
                Code::RibPrimitive,
                span,
                format!("`{name}` needs the vertex count of each curve"),
            );
            return;
        };
        let periodic = match string_of(args.get(2)).as_deref() {
            Some("periodic") => true,
            Some("nonperiodic") => false,
            _ => {
                self.error(
                    Code::RibPrimitive,
                    args.get(2).map_or(span, Arg::span),
                    format!("`{name}`: a wrap mode is \"periodic\" or \"nonperiodic\""),
                );
                return;
            }
        };
        let params = self.params(args.get(3..).unwrap_or(&[]));
        let Some(p) = points(&params, "P") else {
            self.error(Code::RibPrimitive, span, format!("`{name}` needs \"P\""));
            return;
        };
        let whole = counts
            .iter()
            .all(|x| *x >= 2.0 && x.fract() == 0.0 && *x <= 1e9);
        if !whole || counts.iter().sum::<f64>() != p.len() as f64 {
            self.error(
                Code::RibPrimitive,
                span,
                format!(
                    "`{name}`: the vertex counts (2 or more each) must add up to \"P\"'s {} points",
                    p.len()
                ),
            );
            return;
        }
        let counts: Vec<usize> = counts.iter().map(|c| *c as usize).collect();
        if p.len() * 16 > MAX_DICED_VERTICES {
            self.error(
                Code::RibLimit,
                span,
                format!(
                    "`{name}`: {} control points are more than {}",
                    p.len(),
                    MAX_DICED_VERTICES / 16
                ),
            );
            return;
        }
        let widths: Vec<f64> = match (floats(&params, "width"), floats(&params, "constantwidth")) {
            (Some(w), _) if !w.is_empty() => {
                let mean = w.iter().sum::<f64>() / w.len() as f64;
                vec![mean; counts.len()]
            }
            (_, Some(w)) => vec![w[0]; counts.len()],
            _ => vec![1.0; counts.len()],
        };
        let eye = self.eye();
        let d = tessellate::curves(&p, &counts, cubic, periodic, &widths, eye);
        self.add_diced(name, d, span);
    }
}
