//! The built-in function registry: one line per signature.
//!
//! A signature is `RET(ARGS)` in one letter per type: `f` float, `p` point,
//! `v` vector, `n` normal, `c` color, `m` matrix, `s` string, `x` void;
//! `T` is float or any triple, the same `T` throughout one call (bound by
//! the first argument); `G` likewise for point/vector/normal. Functions
//! with optional or type-chosen arguments (`noise`, `texture`, `printf`,
//! `spline`, ...) are [`Op::Special`] and check their own arguments.

use super::types::SlTy;
use crate::diag::Span;
use crate::ir::{BinaryOp, Builder, Expr, Expression, Handle, MathFn};

/// A built-in written with the IR library: the argument values in, the
/// result out (the row's signature has checked and converted them).
pub type LibFn = fn(&mut Builder, &[Handle<Expression>], Span) -> Handle<Expression>;

#[derive(Clone, Copy, Debug)]
pub enum Op {
    /// A primitive every backend provides.
    Math(MathFn),
    /// A library function ([`crate::ir::library`]) or a short expansion.
    Lib(LibFn),
    Faceforward,
    Refract,
    Comp(u8),
    SetComp(u8),
    CompIndex,
    SetCompIndex,
    Area,
    Du,
    Dv,
    Deriv,
    CalculateNormal,
    FilterStep,
    Ptlined,
    /// `depth(P)`: camera z scaled by the scene's clipping planes.
    Depth,
    /// Functions that check their own arguments.
    Special(Special),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArrayOp {
    Push,
    Pop,
    Resize,
    Reserve,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Untraced {
    Bake,
    Bake3d,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Special {
    Noise(crate::ir::NoiseKind),
    Random,
    Transform,
    VTransform,
    NTransform,
    CTransform,
    Spline,
    Texture,
    Environment,
    Shadow,
    /// `transmission(Psrc, Pdst, ...)`, a ray cast.
    Transmission,
    /// `occlusion(P, N, samples, ...)`, rays cast over the hemisphere.
    Occlusion,
    /// `indirectdiffuse(P, N, samples, ...)`, rays that shade what they
    /// hit, over the hemisphere.
    IndirectDiffuse,
    Trace,
    /// Light transport Salt does not compute yet: the arguments are
    /// lowered, the call warns once and gives 0, so the rest of the
    /// shader runs.
    Untraced(Untraced),
    /// The condition of a `gather` statement.
    Gather,
    /// `arraylength` of an array.
    ArrayLength,
    /// `push pop resize reserve` on a resizable array variable.
    Array(ArrayOp),
    Bump,
    TextureInfo,
    Concat,
    Printf,
    Format,
    Match,
    /// `surface() displacement() lightsource() atmosphere() attribute()
    /// option() incident() opposite() rendererinfo()`.
    Message,
    Ambient,
    Fresnel,
}

use MathFn as M;
use Op::*;

/// (name, signature, operation). Order matters among signatures of equal
/// conversion cost: the first wins.
pub const BUILTINS: &[(&str, &str, Op)] = &[
    ("sin", "T(T)", Math(M::Sin)),
    ("cos", "T(T)", Math(M::Cos)),
    ("tan", "T(T)", Math(M::Tan)),
    ("asin", "T(T)", Math(M::Asin)),
    ("acos", "T(T)", Math(M::Acos)),
    ("atan", "T(T)", Math(M::Atan)),
    ("atan", "f(f,f)", Math(M::Atan2)),
    ("pow", "T(T,T)", Lib(|b, a, s| b.pow(a[0], a[1], s))),
    ("pow", "T(T,f)", Lib(|b, a, s| b.pow(a[0], a[1], s))),
    ("exp", "T(T)", Math(M::Exp)),
    ("log", "T(T)", Math(M::Log)),
    ("log", "f(f,f)", Lib(|b, a, s| b.log_base(a[0], a[1], s))),
    ("sqrt", "T(T)", Math(M::Sqrt)),
    ("inversesqrt", "T(T)", Lib(|b, a, s| b.inversesqrt(a[0], s))),
    ("abs", "T(T)", Math(M::Abs)),
    ("sign", "T(T)", Lib(|b, a, s| b.sign(a[0], s))),
    ("floor", "T(T)", Math(M::Floor)),
    ("ceil", "T(T)", Math(M::Ceil)),
    ("round", "T(T)", Lib(|b, a, s| b.round(a[0], s))),
    (
        "mod",
        "T(T,T)",
        Lib(|b, a, s| b.binary(BinaryOp::Mod, a[0], a[1], s)),
    ),
    (
        "mod",
        "T(T,f)",
        Lib(|b, a, s| b.binary(BinaryOp::Mod, a[0], a[1], s)),
    ),
    // RISpec's min and max take two or more values.
    ("min", "T(T,T...)", Math(M::Min)),
    ("max", "T(T,T...)", Math(M::Max)),
    (
        "clamp",
        "T(T,T,T)",
        Lib(|b, a, s| b.clamp(a[0], a[1], a[2], s)),
    ),
    ("mix", "T(T,T,f)", Lib(|b, a, s| b.mix(a[0], a[1], a[2], s))),
    ("mix", "T(T,T,T)", Lib(|b, a, s| b.mix(a[0], a[1], a[2], s))),
    ("step", "T(T,T)", Lib(|b, a, s| b.step(a[0], a[1], s))),
    (
        "smoothstep",
        "T(T,T,T)",
        Lib(|b, a, s| b.smoothstep(a[0], a[1], a[2], s)),
    ),
    ("filterstep", "f(f,f)", FilterStep),
    ("filterstep", "f(f,f,f)", FilterStep),
    (
        "radians",
        "T(T)",
        Lib(|b, a, s| scale(b, a[0], PI / 180.0, s)),
    ),
    (
        "degrees",
        "T(T)",
        Lib(|b, a, s| scale(b, a[0], 180.0 / PI, s)),
    ),
    ("length", "f(G)", Math(M::Length)),
    ("distance", "f(p,p)", Lib(distance)),
    ("normalize", "G(G)", Lib(|b, a, s| b.normalize(a[0], s))),
    ("faceforward", "G(G,v)", Faceforward),
    ("faceforward", "G(G,v,v)", Faceforward),
    ("reflect", "v(v,v)", Lib(reflect)),
    ("refract", "v(v,v,f)", Refract),
    ("ptlined", "f(p,p,p)", Ptlined),
    ("depth", "f(p)", Depth),
    ("xcomp", "f(3)", Comp(0)),
    ("ycomp", "f(3)", Comp(1)),
    ("zcomp", "f(3)", Comp(2)),
    ("setxcomp", "x(3,f)", SetComp(0)),
    ("setycomp", "x(3,f)", SetComp(1)),
    ("setzcomp", "x(3,f)", SetComp(2)),
    ("comp", "f(3,f)", CompIndex),
    ("comp", "f(m,f,f)", CompIndex),
    ("setcomp", "x(3,f,f)", SetCompIndex),
    ("setcomp", "x(m,f,f,f)", SetCompIndex),
    ("luminance", "f(c)", Lib(luminance)),
    ("determinant", "f(m)", Lib(|b, a, s| b.determinant(a[0], s))),
    ("area", "f(p)", Area),
    ("Du", "T(T)", Du),
    ("Dv", "T(T)", Dv),
    ("Deriv", "T(T,f)", Deriv),
    ("calculatenormal", "n(p)", CalculateNormal),
    (
        "noise",
        "*",
        Special(Special::Noise(crate::ir::NoiseKind::Noise)),
    ),
    (
        "snoise",
        "*",
        Special(Special::Noise(crate::ir::NoiseKind::Snoise)),
    ),
    (
        "pnoise",
        "*",
        Special(Special::Noise(crate::ir::NoiseKind::Pnoise)),
    ),
    (
        "cellnoise",
        "*",
        Special(Special::Noise(crate::ir::NoiseKind::Cell)),
    ),
    ("random", "*", Special(Special::Random)),
    ("transform", "*", Special(Special::Transform)),
    ("vtransform", "*", Special(Special::VTransform)),
    ("ntransform", "*", Special(Special::NTransform)),
    ("ctransform", "*", Special(Special::CTransform)),
    ("spline", "*", Special(Special::Spline)),
    ("texture", "*", Special(Special::Texture)),
    ("environment", "*", Special(Special::Environment)),
    ("shadow", "*", Special(Special::Shadow)),
    ("trace", "*", Special(Special::Trace)),
    ("occlusion", "*", Special(Special::Occlusion)),
    ("transmission", "*", Special(Special::Transmission)),
    ("indirectdiffuse", "*", Special(Special::IndirectDiffuse)),
    ("bake", "*", Special(Special::Untraced(Untraced::Bake))),
    ("bake3d", "*", Special(Special::Untraced(Untraced::Bake3d))),
    // The bounces `trace` took to the point; the other rays Salt shades
    // come from the camera.
    ("raylevel", "f()", Lib(ray_level)),
    ("isshadowray", "f()", Lib(camera_ray)),
    ("isindirectray", "f()", Lib(camera_ray)),
    ("isphotonray", "f()", Lib(camera_ray)),
    ("gather", "*", Special(Special::Gather)),
    ("arraylength", "*", Special(Special::ArrayLength)),
    ("push", "*", Special(Special::Array(ArrayOp::Push))),
    ("pop", "*", Special(Special::Array(ArrayOp::Pop))),
    ("resize", "*", Special(Special::Array(ArrayOp::Resize))),
    ("reserve", "*", Special(Special::Array(ArrayOp::Reserve))),
    ("bump", "*", Special(Special::Bump)),
    ("textureinfo", "*", Special(Special::TextureInfo)),
    ("concat", "*", Special(Special::Concat)),
    ("printf", "*", Special(Special::Printf)),
    ("format", "*", Special(Special::Format)),
    ("match", "*", Special(Special::Match)),
    ("surface", "*", Special(Special::Message)),
    ("displacement", "*", Special(Special::Message)),
    ("lightsource", "*", Special(Special::Message)),
    ("atmosphere", "*", Special(Special::Message)),
    ("attribute", "*", Special(Special::Message)),
    ("option", "*", Special(Special::Message)),
    ("incident", "*", Special(Special::Message)),
    ("opposite", "*", Special(Special::Message)),
    ("rendererinfo", "*", Special(Special::Message)),
    ("ambient", "c()", Special(Special::Ambient)),
    ("fresnel", "*", Special(Special::Fresnel)),
];

use std::f64::consts::PI;

fn scale(b: &mut Builder, x: Handle<Expression>, k: f64, s: Span) -> Handle<Expression> {
    let k = b.float(k, s);
    b.binary(BinaryOp::Mul, x, k, s)
}

fn distance(b: &mut Builder, a: &[Handle<Expression>], s: Span) -> Handle<Expression> {
    let d = b.binary(BinaryOp::Sub, a[0], a[1], s);
    b.math(MathFn::Length, &[d], s)
}

/// `I - 2 (I.N) N`.
fn reflect(b: &mut Builder, a: &[Handle<Expression>], s: Span) -> Handle<Expression> {
    b.reflect(a[0], a[1], s)
}

/// Rec. 601 weights.
fn luminance(b: &mut Builder, a: &[Handle<Expression>], s: Span) -> Handle<Expression> {
    let w: Vec<_> = [0.299, 0.587, 0.114]
        .iter()
        .map(|x| b.float(*x, s))
        .collect();
    let w = b.push(Expr::Compose(w), s);
    b.math(MathFn::Dot, &[w, a[0]], s)
}

/// A parsed signature parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum P {
    Fixed(SlTy),
    /// `T`: float or triple, bound once per call.
    Generic,
    /// `G`: point, vector or normal, bound once per call.
    Geometric,
    /// `3`: any triple, not bound.
    AnyTriple,
    /// `*`: anything (array-taking functions).
    Any,
}

pub fn letter(c: char) -> P {
    match c {
        'f' => P::Fixed(SlTy::FLOAT),
        'p' => P::Fixed(SlTy::POINT),
        'v' => P::Fixed(SlTy::VECTOR),
        'n' => P::Fixed(SlTy::NORMAL),
        'c' => P::Fixed(SlTy::COLOR),
        'm' => P::Fixed(SlTy::MATRIX),
        's' => P::Fixed(SlTy::STRING),
        'x' => P::Fixed(SlTy::VOID),
        'T' => P::Generic,
        'G' => P::Geometric,
        '3' => P::AnyTriple,
        _ => P::Any,
    }
}

/// `raylevel()`: the input the runtime binds to the depth of the ray
/// being shaded (`ir::rays::RAY_LEVEL`).
fn ray_level(b: &mut Builder, _: &[Handle<Expression>], span: Span) -> Handle<Expression> {
    let i = b.input(
        crate::ir::InputKind::Param(crate::ir::rays::RAY_LEVEL.into()),
        crate::ir::Ty::Float,
    );
    b.push(Expr::Input(i), span)
}

/// What the other ray queries (`isshadowray`, `isindirectray`, ...)
/// answer: 0, for every ray Salt shades comes from the camera or a
/// `trace`.
fn camera_ray(b: &mut Builder, _: &[Handle<Expression>], span: Span) -> Handle<Expression> {
    b.push(Expr::Float(0.0), span)
}

/// Splits `"T(T,f)"` into the return and parameter letters. A signature
/// whose last parameter ends in `...` (`"T(T,T...)"`) repeats it: see
/// [`is_variadic`].
pub fn parse_sig(sig: &str) -> Option<(P, Vec<P>)> {
    let (ret, rest) = sig.split_once('(')?;
    let args = rest.trim_end_matches(')');
    let params = if args.is_empty() {
        Vec::new()
    } else {
        args.split(',')
            .filter_map(|a| a.chars().next())
            .map(letter)
            .collect()
    };
    Some((letter(ret.chars().next()?), params))
}

/// Whether the last parameter of signature `sig` may repeat.
pub fn is_variadic(sig: &str) -> bool {
    sig.ends_with("...)")
}

/// Every built-in name (for "did you mean" notes and shadowing checks).
pub fn is_builtin(name: &str) -> bool {
    BUILTINS.iter().any(|(n, _, _)| *n == name) || name == "PI"
}

/// Whether a type may bind a generic letter.
pub fn binds(p: P, t: SlTy) -> bool {
    match p {
        P::Generic => t.array.is_none() && (t.is_float() || t.is_triple()),
        P::Geometric => t.is_geometric(),
        _ => false,
    }
}

/// (name, usage where the signature is `*`, one-line description) for
/// every name in [`BUILTINS`] (a test checks both ways), shown by the
/// language server's hover and completion.
const BUILTIN_DOCS: &[(&str, &str, &str)] = &[
    ("sin", "", "Sine of an angle in radians."),
    ("cos", "", "Cosine of an angle in radians."),
    ("tan", "", "Tangent of an angle in radians."),
    ("asin", "", "Arc sine, in radians in [-PI/2, PI/2]."),
    ("acos", "", "Arc cosine, in radians in [0, PI]."),
    ("atan", "", "Arc tangent of y, or of y/x in the quadrant of (x, y)."),
    ("pow", "", "x raised to the power y."),
    ("exp", "", "e raised to the power x."),
    ("log", "", "Natural logarithm, or the logarithm in a given base."),
    ("sqrt", "", "Square root."),
    ("inversesqrt", "", "1 / sqrt(x)."),
    ("abs", "", "Absolute value, per component."),
    ("sign", "", "-1, 0 or 1 by the sign of x."),
    ("floor", "", "Largest integer not above x."),
    ("ceil", "", "Smallest integer not below x."),
    ("round", "", "Nearest integer, halves away from zero."),
    ("mod", "", "a modulo b, with the sign of b (RSL's mod, not C's fmod)."),
    ("min", "", "The smallest of its arguments (two or more), per component."),
    ("max", "", "The largest of its arguments (two or more), per component."),
    ("clamp", "", "x limited to [lo, hi]."),
    ("mix", "", "Linear blend: a*(1-t) + b*t."),
    ("step", "", "0 where x < edge, else 1."),
    ("smoothstep", "", "Hermite ramp from 0 at lo to 1 at hi."),
    ("filterstep", "", "step() antialiased over the filter width of x."),
    ("radians", "", "Degrees to radians."),
    ("degrees", "", "Radians to degrees."),
    ("length", "", "Euclidean length of a point, vector or normal."),
    ("distance", "", "Distance between two points."),
    ("normalize", "", "The vector scaled to unit length."),
    ("faceforward", "", "N flipped to face against I (against Nref when given)."),
    ("reflect", "", "I reflected about the unit normal N."),
    ("refract", "", "I refracted through N with relative index eta; 0 on total internal reflection."),
    ("ptlined", "", "Distance from point Q to the segment P0-P1."),
    ("depth", "", "Camera-space depth of a point."),
    ("xcomp", "", "The x (first) component of a triple."),
    ("ycomp", "", "The y (second) component of a triple."),
    ("zcomp", "", "The z (third) component of a triple."),
    ("setxcomp", "", "Sets the x component of a triple variable."),
    ("setycomp", "", "Sets the y component of a triple variable."),
    ("setzcomp", "", "Sets the z component of a triple variable."),
    ("comp", "", "Component i of a triple, or element (row, column) of a matrix."),
    ("setcomp", "", "Sets component i of a triple, or element (row, column) of a matrix."),
    ("luminance", "", "Luminance of a color (Rec. 709 weights)."),
    ("determinant", "", "Determinant of a matrix."),
    ("area", "", "Area of the micropolygon at P: length(Du(P)*du ^ Dv(P)*dv)."),
    ("Du", "", "Derivative with respect to u."),
    ("Dv", "", "Derivative with respect to v."),
    ("Deriv", "", "Derivative of num with respect to den."),
    ("calculatenormal", "", "The geometric normal of a displaced P."),
    ("noise", "T noise([\"method\",] float|point [, float t])", "Noise in [0, 1]; the optional first string picks the method (perlin02, olano, value, ...)."),
    ("snoise", "T snoise([\"method\",] float|point [, float t])", "Signed noise in [-1, 1]."),
    ("pnoise", "T pnoise([\"method\",] p, period)", "Periodic noise in [0, 1] with the given period."),
    ("cellnoise", "T cellnoise(float|point [, float t])", "A value in [0, 1) constant on each integer cell."),
    ("random", "T random()", "A uniform random value in [0, 1), different per point and call."),
    ("transform", "point transform([\"from\",] \"to\", point P) / transform(matrix, P)", "Transforms a point between coordinate systems."),
    ("vtransform", "vector vtransform([\"from\",] \"to\", vector V)", "Transforms a vector between coordinate systems."),
    ("ntransform", "normal ntransform([\"from\",] \"to\", normal N)", "Transforms a normal between coordinate systems."),
    ("ctransform", "color ctransform([\"from\",] \"to\", color C)", "Converts a color between color spaces (rgb, hsv, hsl, xyz, ...)."),
    ("spline", "T spline([\"basis\",] float t, T v0, T v1, ... | T v[])", "Spline through the values (catmull-rom by default)."),
    ("texture", "T texture(\"file\"[channel] [, s, t] [, \"param\", value ...])", "Filtered texture lookup; a missing file warns and reads 0."),
    ("environment", "T environment(\"file\"[channel], vector R [, ...])", "Environment map lookup in direction R."),
    ("shadow", "float shadow(\"file\"[channel], point P [, ...])", "The fraction of P in shadow, by a ray cast toward the light of the enclosing illuminate/solar (\"bias\", \"samples\" and \"blur\" for soft shadows; shadow maps are not read)."),
    ("transmission", "color transmission(point Psrc, point Pdst [, ...])", "The light that gets from Pdst to Psrc through the scene's objects (1 - their Opacity per object hit; \"samples\", \"samplecone\", \"bias\")."),
    ("trace", "color trace(point P, vector R)", "Color seen along a ray (the scene's environment)."),
    ("occlusion", "float occlusion(point P, normal N, float samples [, ...])", "The fraction of the hemisphere about N that the scene hides from P (cosine-weighted rays; \"maxdist\", \"bias\")."),
    ("indirectdiffuse", "color indirectdiffuse(point P, normal N, float samples [, ...])", "The mean colour the scene's surfaces send to P over the hemisphere about N (cosine-weighted rays that shade what they hit, in RIB renders)."),
    ("bake", "float bake(\"file\", float s, float t, value)", "Writes a value to a 2D bake file (not written yet: warns, 0)."),
    ("bake3d", "float bake3d(\"file\", \"channels\", point P, normal N, ...)", "Writes values to a point cloud (not written yet: warns, 0)."),
    ("raylevel", "", "How many bounces the ray being shaded has taken: 0 for a camera ray, 1 for what a camera-ray point's trace() hits, ..."),
    ("isshadowray", "", "1 where a shadow ray is being shaded: 0, a camera ray."),
    ("isindirectray", "", "1 where an indirect-diffuse ray is being shaded: 0, a camera ray."),
    ("isphotonray", "", "1 where a photon is being shaded: 0, a camera ray."),
    ("gather", "gather(\"category\", P, dir, angle, samples, ...) stmt [else stmt]", "Loops over rays sampled in a cone."),
    ("arraylength", "float arraylength(array)", "Number of elements of an array."),
    ("push", "push(array, value)", "Appends to a resizable array."),
    ("pop", "T pop(array)", "Removes and returns the last element of a resizable array."),
    ("resize", "resize(array, float n)", "Sets the length of a resizable array."),
    ("reserve", "reserve(array, float n)", "Reserves room in a resizable array."),
    ("bump", "point bump(float amp, normal N, dP/ds, dP/dt)", "Classic bump: P moved along N by amp."),
    ("textureinfo", "float textureinfo(\"file\", \"name\", output value)", "Facts about a texture file (resolution, type, ...); 1 if known."),
    ("concat", "string concat(string, ...)", "The strings joined."),
    ("printf", "printf(\"format\", ...)", "Prints to stderr (interpreter and debugger only)."),
    ("format", "string format(\"format\", ...)", "printf into a string."),
    ("match", "float match(\"pattern\", \"subject\")", "1 where the regular expression matches the subject."),
    ("surface", "float surface(\"name\", output value)", "Reads an output or parameter of the surface shader."),
    ("displacement", "float displacement(\"name\", output value)", "Reads an output or parameter of the displacement shader."),
    ("lightsource", "float lightsource(\"name\", output value)", "Inside illuminance: reads the current light's output."),
    ("atmosphere", "float atmosphere(\"name\", output value)", "Reads an output or parameter of the atmosphere shader."),
    ("attribute", "float attribute(\"name\", output value)", "Reads a scene attribute (identifier:name, ...)."),
    ("option", "float option(\"name\", output value)", "Reads a scene option (Format, ...)."),
    ("incident", "float incident(\"name\", output value)", "Reads a value of the incident volume shader."),
    ("opposite", "float opposite(\"name\", output value)", "Reads a value of the opposite volume shader."),
    ("rendererinfo", "float rendererinfo(\"name\", output value)", "Reads a fact about the renderer (renderer, version, ...)."),
    ("ambient", "", "Sum of the ambient lights."),
    ("fresnel", "fresnel(I, N, eta, output Kr, output Kt [, output R, output T])", "Fresnel reflection and transmission coefficients."),
];

/// What the language server shows for a built-in: its signatures in RSL
/// notation and a one-line description.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BuiltinDoc {
    pub name: &'static str,
    pub signatures: Vec<String>,
    pub description: &'static str,
}

/// The documentation of the built-in `name` (`None` for other names).
pub fn builtin_doc(name: &str) -> Option<BuiltinDoc> {
    let (name, usage, description) = BUILTIN_DOCS.iter().find(|(n, _, _)| *n == name)?;
    let signatures = if usage.is_empty() {
        BUILTINS
            .iter()
            .filter(|(n, _, _)| n == name)
            .map(|(_, sig, _)| render_sig(name, sig))
            .collect()
    } else {
        vec![usage.to_string()]
    };
    Some(BuiltinDoc {
        name,
        signatures,
        description,
    })
}

/// Every built-in name, once each, in registry order.
pub fn builtin_names() -> impl Iterator<Item = &'static str> {
    BUILTIN_DOCS.iter().map(|(n, _, _)| *n)
}

/// `T(T,f)` for `pow` as `T pow(T, float)`.
fn render_sig(name: &str, sig: &str) -> String {
    let word = |c: char| match c {
        'f' => "float",
        'p' => "point",
        'v' => "vector",
        'n' => "normal",
        'c' => "color",
        'm' => "matrix",
        's' => "string",
        'x' => "void",
        '3' => "triple",
        'T' => "T",
        'G' => "G",
        _ => "?",
    };
    let mut chars = sig.chars();
    let ret = chars.next().map(word).unwrap_or("?");
    let args: Vec<&str> = sig
        .get(2..sig.len().saturating_sub(1))
        .unwrap_or("")
        .split(',')
        .filter(|a| !a.is_empty())
        .filter_map(|a| a.chars().next())
        .map(word)
        .collect();
    let mut s = format!("{ret} {name}({})", args.join(", "));
    if sig.contains('T') {
        s.push_str("  (T: float or any triple)");
    } else if sig.contains('G') {
        s.push_str("  (G: point, vector or normal)");
    }
    s
}

#[cfg(test)]
mod doc_tests {
    use super::*;

    #[test]
    fn every_builtin_has_exactly_one_doc_and_every_doc_a_builtin() {
        for (name, _, _) in BUILTINS {
            let docs = BUILTIN_DOCS.iter().filter(|(n, _, _)| n == name).count();
            assert_eq!(docs, 1, "{name} has {docs} doc entries");
        }
        for (name, usage, _) in BUILTIN_DOCS {
            let rows: Vec<_> = BUILTINS.iter().filter(|(n, _, _)| n == name).collect();
            assert!(!rows.is_empty(), "doc for unknown built-in {name}");
            let starred = rows.iter().any(|(_, sig, _)| *sig == "*");
            assert_eq!(
                starred,
                !usage.is_empty(),
                "{name}: usage text iff `*` signature"
            );
        }
    }

    #[test]
    fn signatures_render_in_rsl_words() {
        let pow = builtin_doc("pow").unwrap();
        assert_eq!(
            pow.signatures,
            [
                "T pow(T, T)  (T: float or any triple)",
                "T pow(T, float)  (T: float or any triple)"
            ]
        );
        assert_eq!(
            builtin_doc("distance").unwrap().signatures,
            ["float distance(point, point)"]
        );
        assert_eq!(
            builtin_doc("ambient").unwrap().signatures,
            ["color ambient()"]
        );
        assert!(builtin_doc("noise").unwrap().signatures[0].contains("\"method\""));
        assert!(builtin_doc("nosuch").is_none());
    }
}
