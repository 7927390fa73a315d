//! Well-formed random programs for the fuzzer: shaders built from RSL's
//! grammar rather than edited from a corpus, so they reach what mutation
//! rarely does. Each is reproducible from its seed.
//!
//! A program declares parameters and locals of every type (arrays at the
//! size limits too), calls every built-in of the registry with literal or
//! variable arguments shaped after its documented signature, and mixes in
//! what the limits bound: format strings with extreme widths and
//! precisions, operator chains and parentheses near the nesting limit,
//! loops that would unroll past the optimizer's bounds, resizable arrays
//! pushed past their capacity, extreme numbers, unknown spaces and names.
//! Most programs are well-typed; some are not, by design, and must be
//! diagnosed, never crash.

use salt_compiler::lower::{builtin_doc, builtin_names};

/// SplitMix64: a tiny deterministic generator (every case is its seed).
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }

    fn pick<'a>(&mut self, items: &[&'a str]) -> &'a str {
        items[self.below(items.len())]
    }

    fn chance(&mut self, one_in: usize) -> bool {
        self.below(one_in) == 0
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Ty {
    Float,
    Color,
    Point,
    Vector,
    Normal,
    Matrix,
    Str,
}

const TYPES: [Ty; 7] = [
    Ty::Float,
    Ty::Color,
    Ty::Point,
    Ty::Vector,
    Ty::Normal,
    Ty::Matrix,
    Ty::Str,
];

impl Ty {
    fn word(self) -> &'static str {
        match self {
            Ty::Float => "float",
            Ty::Color => "color",
            Ty::Point => "point",
            Ty::Vector => "vector",
            Ty::Normal => "normal",
            Ty::Matrix => "matrix",
            Ty::Str => "string",
        }
    }

    fn triple(self) -> bool {
        matches!(self, Ty::Color | Ty::Point | Ty::Vector | Ty::Normal)
    }

    /// The type a signature's word names (`T` and unknown words: any).
    fn of_word(word: &str, rng: &mut Rng) -> Ty {
        match word.trim_start_matches("output ") {
            "float" | "f" => Ty::Float,
            "color" => Ty::Color,
            "point" | "p" | "P" => Ty::Point,
            "vector" | "V" | "R" | "dir" | "I" => Ty::Vector,
            "normal" | "N" => Ty::Normal,
            "matrix" => Ty::Matrix,
            "string" => Ty::Str,
            "triple" => Ty::Color,
            w if w.starts_with('"') => Ty::Str,
            _ => TYPES[rng.below(TYPES.len() - 1)],
        }
    }
}

/// Ordinary numbers.
const NUMBERS: &[&str] = &[
    "0", "1", "2", "0.5", "-1", "3.25", "0.001", "16", "0.1", "-0.75",
];

/// Extreme numbers (hostile programs).
const EXTREMES: &[&str] = &[
    "-0",
    "1e39",
    "-1e39",
    "1e-45",
    "3.4e38",
    "1e12",
    "16385",
    "65536",
    "2147483648",
    "4294967296",
    "1e300",
];

/// Coordinate systems Salt knows.
const SPACES: &[&str] = &[
    "current", "world", "object", "shader", "camera", "screen", "raster", "NDC",
];

/// Names of no coordinate or colour system (hostile programs).
const UNKNOWN_SPACES: &[&str] = &["eye", "nope", "xyY", ""];

/// Colour spaces Salt knows.
const COLOR_SPACES: &[&str] = &["rgb", "hsv", "hsl"];

/// Strings a shader passes around: method names, files, options.
const STRINGS: &[&str] = &[
    "perlin02",
    "olano",
    "value",
    "auto",
    "olano-texture:texels=3",
    "perlin85:hash=pcg",
    "gradient=corner,fade=quintic,hash=mod289",
    "nope",
    "",
    "map.tx",
    "/etc/passwd",
    "../../x.png",
    "raytrace",
    "Format",
    "user:x",
    "resolution",
    "b-spline",
    "catmull-rom",
    "linear",
    "bezier",
    "constant",
];

/// A format string: ordinary and extreme conversions.
fn format_string(rng: &mut Rng) -> String {
    let mut s = String::new();
    for _ in 0..1 + rng.below(3) {
        s.push_str(rng.pick(&["x=", "", " ", "%%", "\\n", "v "]));
        let width = match rng.below(6) {
            0 => String::new(),
            1 => format!("{}", rng.below(12)),
            2 => "100".into(),
            3 => "101".into(),
            4 => "2147483647".into(),
            _ => "-8".into(),
        };
        let precision = match rng.below(7) {
            0 | 1 => String::new(),
            2 => format!(".{}", rng.below(8)),
            3 => ".100".into(),
            4 => ".65536".into(),
            5 => ".2147483647".into(),
            _ => ".".into(),
        };
        let conv = rng.pick(&[
            "f", "g", "e", "d", "i", "s", "p", "c", "v", "n", "m", "q", "",
        ]);
        s.push_str(&format!("%{width}{precision}{conv}"));
    }
    s
}

/// One program's generator: its variables in scope, by type.
struct Gen<'r> {
    rng: &'r mut Rng,
    /// Any construct, ill-typed calls and values at the limits included;
    /// otherwise well-typed programs (that must compile and run alike on
    /// every backend).
    hostile: bool,
    /// Constructs at a limit still to place (a few per hostile program).
    hazards: usize,
    vars: Vec<(String, Ty)>,
    next_name: usize,
    /// Loops open around the code being generated.
    loop_depth: usize,
    /// Statements still to generate (bounds the program's size).
    budget: usize,
    /// Generating a function's body (where globals need `extern`).
    in_function: bool,
    /// The shader type being generated.
    kind: &'static str,
}

impl Gen<'_> {
    fn name(&mut self, prefix: &str) -> String {
        self.next_name += 1;
        format!("{prefix}{}", self.next_name)
    }

    /// Whether to place a construct at a limit here.
    fn hazard(&mut self, one_in: usize) -> bool {
        if self.hostile && self.hazards > 0 && self.rng.chance(one_in) {
            self.hazards -= 1;
            return true;
        }
        false
    }

    fn number(&mut self) -> String {
        if self.hazard(6) {
            return self.rng.pick(EXTREMES).to_string();
        }
        self.rng.pick(NUMBERS).to_string()
    }

    fn space(&mut self) -> &'static str {
        if self.hazard(6) {
            return self.rng.pick(UNKNOWN_SPACES);
        }
        self.rng.pick(SPACES)
    }

    fn var(&mut self, ty: Ty) -> Option<String> {
        let of: Vec<&String> = self
            .vars
            .iter()
            .filter(|(_, t)| *t == ty)
            .map(|(n, _)| n)
            .collect();
        (!of.is_empty()).then(|| of[self.rng.below(of.len())].clone())
    }

    fn literal(&mut self, ty: Ty) -> String {
        match ty {
            Ty::Float => self.number(),
            Ty::Str => match self.rng.below(4) {
                0 => format!("\"{}\"", self.format_string()),
                1 => format!("\"{}\"", self.space()),
                _ => format!("\"{}\"", self.rng.pick(STRINGS)),
            },
            Ty::Matrix => match self.rng.below(3) {
                0 => format!("matrix {}", self.number()),
                1 => format!("matrix \"{}\" 1", self.space()),
                _ => {
                    let v: Vec<String> = (0..16).map(|_| self.number()).collect();
                    format!("matrix ({})", v.join(", "))
                }
            },
            t => {
                let (a, b, c) = (self.number(), self.number(), self.number());
                let space = if t == Ty::Color {
                    if self.hazard(4) {
                        self.rng.pick(UNKNOWN_SPACES)
                    } else {
                        self.rng.pick(COLOR_SPACES)
                    }
                } else {
                    self.space()
                };
                match self.rng.below(3) {
                    0 => format!("{} {a}", t.word()),
                    1 => format!("{} \"{space}\" ({a}, {b}, {c})", t.word()),
                    _ => format!("{}({a}, {b}, {c})", t.word()),
                }
            }
        }
    }

    /// A format string: ordinary conversions, extreme ones in hostile
    /// programs.
    fn format_string(&mut self) -> String {
        if self.hazard(2) {
            return format_string(self.rng);
        }
        let conv = self
            .rng
            .pick(&["%f", "%.3f", "%g", "%d", "%s", "%p", "%5.2f", "%-4d", "%%"]);
        format!("v {conv}\\n")
    }

    /// An expression of type `ty` (about), at most `depth` deep.
    fn expr(&mut self, ty: Ty, depth: usize) -> String {
        if depth == 0 || self.rng.chance(4) {
            if let Some(v) = self.var(ty).filter(|_| self.rng.chance(2)) {
                return v;
            }
            let global = !self.in_function && self.kind == "surface" || self.hostile;
            return match (ty, self.rng.below(6)) {
                (Ty::Float, 0) if global => self.rng.pick(&["s", "t", "u", "v", "du"]).into(),
                (Ty::Point, 0) if global => "P".into(),
                (Ty::Normal, 0) if global => self.rng.pick(&["N", "Ng"]).into(),
                (Ty::Vector, 0) if global => self.rng.pick(&["I", "dPdu", "dPdv"]).into(),
                (Ty::Color, 0) if global => self.rng.pick(&["Cs", "Os"]).into(),
                _ => self.literal(ty),
            };
        }
        let d = depth - 1;
        match self.rng.below(12) {
            0 | 1 => self.call(Some(ty), d),
            2 if self.hostile || ty == Ty::Float || ty.triple() => {
                let op = self.rng.pick(&["+", "-", "*", "/"]);
                format!("({} {op} {})", self.expr(ty, d), self.expr(ty, d))
            }
            2 if ty == Ty::Matrix => format!("({} * {})", self.expr(ty, d), self.expr(ty, d)),
            3 if ty == Ty::Float => {
                let op = self.rng.pick(&[".", "*", "+"]);
                let t = if op == "." { Ty::Vector } else { Ty::Float };
                format!("({} {op} {})", self.expr(t, d), self.expr(t, d))
            }
            4 if self.hostile || ty != Ty::Str => format!(
                "({} ? {} : {})",
                self.condition(d),
                self.expr(ty, d),
                self.expr(ty, d)
            ),
            5 if self.hostile || ty == Ty::Float || ty.triple() => format!("-{}", self.expr(ty, d)),
            6 if ty.triple() => format!("{} {}", ty.word(), self.expr(Ty::Float, d)),
            7 if self.hazard(3) => self.chain(ty),
            8 if ty == Ty::Float => {
                let v = self.expr(Ty::Point, d);
                format!(
                    "{}({v})",
                    self.rng.pick(&["xcomp", "ycomp", "zcomp", "length"])
                )
            }
            9 => {
                // Parentheses, near the nesting limit in hostile programs.
                let n = if self.hazard(3) {
                    *[200usize, 250, 256, 257]
                        .get(self.rng.below(4))
                        .unwrap_or(&3)
                } else {
                    1 + self.rng.below(3)
                };
                format!("{}{}{}", "(".repeat(n), self.expr(ty, 0), ")".repeat(n))
            }
            _ => self.expr(ty, d),
        }
    }

    /// A chain of one operator, at lengths around the old nesting limit
    /// and far past it.
    fn chain(&mut self, ty: Ty) -> String {
        let terms = *[255usize, 256, 257, 2000]
            .get(self.rng.below(4))
            .unwrap_or(&2);
        let op = self.rng.pick(&[" + ", " - ", " * ", " / "]);
        let term = self.expr(ty, 0);
        vec![term; terms].join(op)
    }

    fn condition(&mut self, depth: usize) -> String {
        match self.rng.below(4) {
            0 => format!(
                "{} {} {}",
                self.expr(Ty::Float, depth),
                self.rng.pick(&["<", ">", "<=", ">=", "==", "!="]),
                self.expr(Ty::Float, depth)
            ),
            1 => format!(
                "({}) {} ({})",
                self.condition(depth.saturating_sub(1)),
                self.rng.pick(&["&&", "||"]),
                self.condition(depth.saturating_sub(1))
            ),
            2 => format!("!({})", self.condition(depth.saturating_sub(1))),
            _ => self.expr(Ty::Float, depth),
        }
    }

    /// A call of a built-in from the registry, with arguments shaped after
    /// its documented signature (`want`: the type it should have). In a
    /// well-typed program only built-ins whose signatures are exact (one
    /// type per argument, no options) are called, where their result has
    /// the type wanted, `T` and `G` read as float and point.
    fn call(&mut self, want: Option<Ty>, depth: usize) -> String {
        let names: Vec<&str> = builtin_names().collect();
        let mut sigs: Vec<(String, String)> = Vec::new();
        for name in &names {
            for sig in builtin_doc(name).map(|d| d.signatures).unwrap_or_default() {
                sigs.push((name.to_string(), sig));
            }
        }
        if !self.hostile {
            sigs.retain(|(name, sig)| exact(name, sig, want));
        }
        if sigs.is_empty() {
            return self.literal(want.unwrap_or(Ty::Float));
        }
        let (name, sig) = sigs[self.rng.below(sigs.len())].clone();
        // `RET name(ARGS)`, perhaps followed by a note in parentheses.
        let inside = sig
            .split_once('(')
            .map(|(_, rest)| {
                if self.hostile {
                    rest.rsplit_once(')').map_or(rest, |(a, _)| a)
                } else {
                    rest.split_once(')').map_or(rest, |(a, _)| a)
                }
            })
            .unwrap_or("");
        let mut args = Vec::new();
        for part in split_top(inside) {
            let part = part.trim();
            let optional = part.starts_with('[');
            if optional && self.rng.chance(2) {
                continue;
            }
            let word = part
                .trim_matches(|c| c == '[' || c == ']' || c == ' ')
                .split(['|', ' '])
                .find(|w| !w.is_empty())
                .unwrap_or("");
            if word == "..." {
                for _ in 0..self.rng.below(4) {
                    let t = TYPES[self.rng.below(TYPES.len())];
                    args.push(self.expr(t, depth));
                }
                continue;
            }
            let t = match word {
                "T" if !self.hostile => Ty::Float,
                "G" if !self.hostile => Ty::Point,
                w => Ty::of_word(w, self.rng),
            };
            let format = t == Ty::Str && (name.contains("format") || name == "printf");
            args.push(if format && args.is_empty() {
                format!("\"{}\"", self.format_string())
            } else {
                self.expr(t, depth)
            });
        }
        // Now and then one argument too many or too few.
        if self.hazard(6) {
            match self.rng.below(2) {
                0 => {
                    args.pop();
                }
                _ => args.push(self.literal(Ty::Float)),
            }
        }
        let call = format!("{name}({})", args.join(", "));
        match want {
            Some(t) if t.triple() && self.hostile && self.rng.chance(2) => {
                format!("{} {call}", t.word())
            }
            _ => call,
        }
    }

    fn statement(&mut self, out: &mut String, indent: usize) {
        if self.budget == 0 {
            return;
        }
        self.budget -= 1;
        let pad = "    ".repeat(indent);
        let ty = TYPES[self.rng.below(TYPES.len())];
        match self.rng.below(14) {
            0..=2 => {
                let name = self.name("v");
                let init = self.expr(ty, 3);
                out.push_str(&format!("{pad}{} {name} = {init};\n", ty.word()));
                self.vars.push((name, ty));
            }
            3 | 4 => {
                // Strings are compile-time values: a well-typed program
                // assigns one only where it is declared.
                let writable = |v: &String| !v.starts_with('p') && ty != Ty::Str;
                if let Some(v) = self.var(ty).filter(|v| self.hostile || writable(v)) {
                    let op = self.rng.pick(&["=", "+=", "-=", "*=", "/="]);
                    let value = self.expr(ty, 3);
                    out.push_str(&format!("{pad}{v} {op} {value};\n"));
                } else {
                    let value = self.expr(Ty::Color, 3);
                    out.push_str(&format!("{pad}acc += {value};\n"));
                }
            }
            5 => {
                out.push_str(&format!("{pad}if ({}) {{\n", self.condition(2)));
                self.block(out, indent + 1, 3);
                if self.rng.chance(2) {
                    out.push_str(&format!("{pad}}} else {{\n"));
                    self.block(out, indent + 1, 2);
                }
                out.push_str(&format!("{pad}}}\n"));
            }
            6 if self.loop_depth < if self.hostile { 8 } else { 2 } => {
                // Constant trip counts around the unrolling bounds, nested.
                let i = self.name("i");
                let n = if self.hazard(2) {
                    self.rng.pick(&["15", "16", "17", "100", "100000"])
                } else {
                    self.rng.pick(&["0", "1", "3", "4"])
                };
                out.push_str(&format!("{pad}float {i};\n"));
                out.push_str(&format!("{pad}for ({i} = 0; {i} < {n}; {i} += 1) {{\n"));
                self.loop_depth += 1;
                self.block(out, indent + 1, 3);
                if self.rng.chance(4) {
                    out.push_str(&format!("{pad}    if ({}) break;\n", self.condition(1)));
                }
                self.loop_depth -= 1;
                out.push_str(&format!("{pad}}}\n"));
            }
            7 if self.loop_depth < if self.hostile { 8 } else { 2 } => {
                let cond = self.condition(1);
                out.push_str(&format!("{pad}while ({cond}) {{\n"));
                self.loop_depth += 1;
                self.block(out, indent + 1, 2);
                out.push_str(&format!("{pad}    break;\n"));
                self.loop_depth -= 1;
                out.push_str(&format!("{pad}}}\n"));
            }
            8 => {
                let f = self.format_string();
                let args: Vec<String> = (0..self.rng.below(4))
                    .map(|_| {
                        let t = TYPES[self.rng.below(TYPES.len())];
                        self.expr(t, 1)
                    })
                    .collect();
                let mut all = vec![format!("\"{f}\"")];
                all.extend(args);
                out.push_str(&format!("{pad}printf({});\n", all.join(", ")));
            }
            9 => {
                // Arrays at and past the size limits.
                let name = self.name("a");
                let n = if self.hazard(2) {
                    self.rng.pick(&["65536", "65537", "0", "-1", "2.5"])
                } else {
                    self.rng.pick(&["1", "3", "16"])
                };
                let t = TYPES[self.rng.below(5)];
                out.push_str(&format!("{pad}{} {name}[{n}];\n", t.word()));
                let index = if self.hostile {
                    self.expr(Ty::Float, 1)
                } else {
                    "0".to_string()
                };
                let value = self.expr(t, 1);
                out.push_str(&format!("{pad}{name}[{index}] = {value};\n"));
                out.push_str(&format!("{pad}acc += color {name}[0];\n"));
            }
            10 => {
                // A resizable array pushed to, past its capacity at times.
                let name = self.name("r");
                let i = self.name("i");
                let n = if self.hazard(2) {
                    self.rng.pick(&["256", "257", "100000"])
                } else {
                    "10"
                };
                out.push_str(&format!("{pad}float {name}[];\n{pad}float {i};\n"));
                out.push_str(&format!(
                    "{pad}for ({i} = 0; {i} < {n}; {i} += 1) push({name}, {i});\n"
                ));
                out.push_str(&format!("{pad}acc += arraylength({name}) * 0.001;\n"));
            }
            11 if self.hostile || self.kind == "surface" && !self.in_function => {
                out.push_str(&format!("{pad}illuminance (P, N, PI / 2) {{\n"));
                out.push_str(&format!(
                    "{pad}    acc += Cl * max(0, normalize(L) . normalize(N));\n"
                ));
                self.block(out, indent + 1, 1);
                out.push_str(&format!("{pad}}}\n"));
            }
            _ => {
                let call = self.call(None, 2);
                out.push_str(&format!("{pad}{call};\n"));
            }
        }
    }

    fn block(&mut self, out: &mut String, indent: usize, most: usize) {
        let scope = self.vars.len();
        for _ in 0..1 + self.rng.below(most) {
            self.statement(out, indent);
        }
        self.vars.truncate(scope);
    }
}

/// Whether signature `sig` of built-in `name` is exact (each argument one
/// type, no options, strings, outputs or arrays) with a result of type
/// `want` (`T`, `G` and `3` read as float, point and color).
fn exact(name: &str, sig: &str, want: Option<Ty>) -> bool {
    let head = sig.split(')').next().unwrap_or("");
    let plain = !head.contains(['[', '|', '"', '.', '/'])
        && !head.contains("output")
        && !head.contains("array")
        && !head.contains("string")
        && !head.contains("matrix")
        && !head.contains('?')
        && head.contains('(');
    // Derivatives of constants and message passing need context.
    let contextual = matches!(
        name,
        "Du" | "Dv"
            | "Deriv"
            | "area"
            | "calculatenormal"
            | "filterwidth"
            | "filterstep"
            | "random"
            | "bump"
            | "ambient"
            | "diffuse"
            | "specular"
            | "phong"
            | "specularbrdf"
            | "fresnel"
            | "ptlined"
            | "setxcomp"
            | "setycomp"
            | "setzcomp"
            | "comp"
            | "setcomp"
            | "faceforward"
    );
    let ret = sig.split_whitespace().next().unwrap_or("");
    let returns = match want {
        None => true,
        Some(Ty::Float) => matches!(ret, "float" | "T"),
        Some(Ty::Point) => matches!(ret, "point" | "G"),
        Some(Ty::Color) => matches!(ret, "color" | "triple"),
        Some(t) => ret == t.word(),
    };
    plain && !contextual && returns
}

/// Splits `s` at its top-level commas (not inside brackets or parens).
fn split_top(s: &str) -> Vec<String> {
    let mut parts = Vec::new();
    let mut depth = 0i32;
    let mut cur = String::new();
    for c in s.chars() {
        match c {
            '(' | '[' => depth += 1,
            ')' | ']' => depth -= 1,
            ',' if depth <= 0 => {
                parts.push(std::mem::take(&mut cur));
                continue;
            }
            _ => {}
        }
        cur.push(c);
    }
    if !cur.trim().is_empty() {
        parts.push(cur);
    }
    parts
}

/// A generated program.
pub struct Program {
    pub source: String,
    /// Whether it may be ill-formed by design (otherwise it must compile).
    pub hostile: bool,
}

/// The program of `seed`.
pub fn program(seed: u64) -> Program {
    let mut rng = Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ 0xa11ce);
    let kind = match rng.below(12) {
        0 => "light",
        1 => "displacement",
        2 => "volume",
        3 => "imager",
        _ => "surface",
    };
    // Two in five programs are hostile, with a few constructs at limits.
    let hostile = rng.below(5) < 2;
    let mut g = Gen {
        rng: &mut rng,
        hostile,
        hazards: 3,
        vars: Vec::new(),
        next_name: 0,
        loop_depth: 0,
        budget: 24,
        in_function: false,
        kind,
    };
    let mut out = String::new();
    // A function or two, called from the shader.
    let mut funcs = Vec::new();
    for _ in 0..g.rng.below(3) {
        let name = g.name("fn");
        // A string returned from a function is not known where it is used.
        let ty = TYPES[g.rng.below(TYPES.len() - usize::from(!hostile))];
        let pty = TYPES[g.rng.below(5)];
        g.vars.push(("x".into(), pty));
        g.in_function = true;
        let body = g.expr(ty, 3);
        g.in_function = false;
        g.vars.clear();
        out.push_str(&format!(
            "{} {name}({} x) {{\n    return {body};\n}}\n",
            ty.word(),
            pty.word()
        ));
        funcs.push((name, ty, pty));
    }
    let mut params = Vec::new();
    for _ in 0..g.rng.below(5) {
        let name = g.name("p");
        let ty = TYPES[g.rng.below(TYPES.len())];
        let value = g.literal(ty);
        let output = if g.rng.chance(5) { "output " } else { "" };
        params.push(format!("{output}{} {name} = {value}", ty.word()));
        g.vars.push((name, ty));
    }
    out.push_str(&format!("{kind} gen{seed}({})\n{{\n", params.join("; ")));
    for (name, ty, pty) in &funcs {
        let arg = g.expr(*pty, 2);
        let v = g.name("r");
        out.push_str(&format!("    {} {v} = {name}({arg});\n", ty.word()));
        g.vars.push((v, *ty));
    }
    // Statements add to `acc`, which ends in the shader type's output.
    out.push_str("    color acc = 0;\n");
    g.vars.push(("acc".into(), Ty::Color));
    let n = 2 + g.rng.below(8);
    for _ in 0..n {
        g.statement(&mut out, 1);
    }
    let c = g.expr(Ty::Color, 2);
    out.push_str(&format!("    acc += {c};\n"));
    out.push_str(match kind {
        "surface" => "    Ci = acc;\n    Oi = Os;\n",
        "light" => "    illuminate (P) { Cl = acc; }\n",
        "displacement" => {
            "    P += 0.01 * comp(acc, 0) * normalize(N);\n    N = calculatenormal(P);\n"
        }
        "volume" => "    Ci = mix(Ci, acc, 0.5);\n",
        _ => "    Ci += acc;\n",
    });
    out.push_str("}\n");
    Program {
        source: out,
        hostile,
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn programs_are_reproducible_and_varied() {
        assert_eq!(super::program(7).source, super::program(7).source);
        assert_ne!(super::program(7).source, super::program(8).source);
        let calls: std::collections::HashSet<String> = (0..200)
            .flat_map(|s| {
                let p = super::program(s).source;
                salt_compiler::lower::builtin_names()
                    .filter(|n| p.contains(&format!("{n}(")))
                    .map(str::to_string)
                    .collect::<Vec<_>>()
            })
            .collect();
        let all = salt_compiler::lower::builtin_names().count();
        assert!(
            calls.len() * 10 >= all * 9,
            "{} of {all} built-ins called",
            calls.len()
        );
    }
}
