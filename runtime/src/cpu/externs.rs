//! The Rust functions compiled kernels call: the elementary functions
//! (the very `f32` methods the interpreter calls, so results are the
//! interpreter's bit for bit), noise textures, image files and the
//! deadline. Each is `extern "C"` and never panics: a panic cannot
//! unwind through generated code.

use super::Env;
use salt_compiler::ir::MathFn;

macro_rules! unary {
    ($($name:ident => $f:ident),* $(,)?) => {
        $(extern "C" fn $name(x: f32) -> f32 {
            x.$f()
        })*
    };
}

unary!(
    salt_cpu_sin => sin,
    salt_cpu_cos => cos,
    salt_cpu_tan => tan,
    salt_cpu_asin => asin,
    salt_cpu_acos => acos,
    salt_cpu_atan => atan,
    salt_cpu_exp => exp,
    salt_cpu_ln => ln,
);

extern "C" fn salt_cpu_atan2(y: f32, x: f32) -> f32 {
    y.atan2(x)
}

extern "C" fn salt_cpu_pow(x: f32, e: f32) -> f32 {
    x.powf(e)
}

/// A math function that compiles to a call of a Rust function: its
/// symbol, and the function, which the code calls and which
/// [`MathExtern::eval`] calls at compile time.
#[derive(Clone, Copy)]
pub(super) struct MathExtern {
    pub name: &'static str,
    function: MathFunction,
}

#[derive(Clone, Copy)]
enum MathFunction {
    Unary(extern "C" fn(f32) -> f32),
    Binary(extern "C" fn(f32, f32) -> f32),
}

impl MathExtern {
    pub fn address(&self) -> *const u8 {
        match self.function {
            MathFunction::Unary(f) => f as *const u8,
            MathFunction::Binary(f) => f as *const u8,
        }
    }

    pub fn arity(&self) -> usize {
        match self.function {
            MathFunction::Unary(_) => 1,
            MathFunction::Binary(_) => 2,
        }
    }

    /// The function of `args` (`None`: not [`MathExtern::arity`] of them).
    pub fn eval(&self, args: &[f32]) -> Option<f32> {
        match (self.function, args) {
            (MathFunction::Unary(f), [x]) => Some(f(*x)),
            (MathFunction::Binary(f), [x, y]) => Some(f(*x, *y)),
            (MathFunction::Unary(_) | MathFunction::Binary(_), _) => None,
        }
    }
}

/// The Rust function behind math function `f` (`None`: `f` is a
/// Cranelift instruction or built of them).
pub(super) fn math_extern(f: MathFn) -> Option<MathExtern> {
    use MathFn::*;
    let unary = |name, f| MathExtern {
        name,
        function: MathFunction::Unary(f),
    };
    let binary = |name, f| MathExtern {
        name,
        function: MathFunction::Binary(f),
    };
    Some(match f {
        Sin => unary("salt_cpu_sin", salt_cpu_sin),
        Cos => unary("salt_cpu_cos", salt_cpu_cos),
        Tan => unary("salt_cpu_tan", salt_cpu_tan),
        Asin => unary("salt_cpu_asin", salt_cpu_asin),
        Acos => unary("salt_cpu_acos", salt_cpu_acos),
        Atan => unary("salt_cpu_atan", salt_cpu_atan),
        Exp => unary("salt_cpu_exp", salt_cpu_exp),
        Log => unary("salt_cpu_ln", salt_cpu_ln),
        Atan2 => binary("salt_cpu_atan2", salt_cpu_atan2),
        Pow => binary("salt_cpu_pow", salt_cpu_pow),
        Sqrt | Abs | Floor | Ceil | Trunc | Min | Max | Dot | Cross | Length | Fma => return None,
    })
}

/// `NoiseTexel`: texel (x, y) of noise texture `tex`, wrapped, into
/// `out[0..3]`.
///
/// # Safety
/// `env` is the run's [`Env`] and `out` points at 3 writable floats.
pub(super) unsafe extern "C" fn salt_cpu_noise_texel(
    env: *const Env,
    tex: u32,
    x: i32,
    y: i32,
    out: *mut f32,
) {
    let env = unsafe { &*env };
    let t = env.noise_textures[tex as usize].texel(x as i64, y as i64);
    for (c, v) in t.iter().enumerate() {
        unsafe { *out.add(c) = *v as f32 };
    }
}

/// `NoiseSample`: the bilinear filter of noise texture `tex` at (x, y)
/// texels, as the interpreter filters, into `out[0..3]`.
///
/// # Safety
/// As [`salt_cpu_noise_texel`].
pub(super) unsafe extern "C" fn salt_cpu_noise_sample(
    env: *const Env,
    tex: u32,
    x: f32,
    y: f32,
    out: *mut f32,
) {
    let env = unsafe { &*env };
    let t = &env.noise_textures[tex as usize];
    let units = t.texels as f64;
    let v = t.sample(x as f64 / units, y as f64 / units, env.quantize);
    for (c, v) in v.iter().enumerate() {
        unsafe { *out.add(c) = *v as f32 };
    }
}

/// `ImageSize`: the width (`axis` 0) or height of image `slot`, at least 1.
///
/// # Safety
/// `env` is the run's [`Env`].
pub(super) unsafe extern "C" fn salt_cpu_image_size(env: *const Env, slot: u32, axis: u32) -> i32 {
    let env = unsafe { &*env };
    let (w, h) = env.images[slot as usize].size();
    (if axis == 0 { w } else { h }).max(1) as i32
}

/// `ImageTexel`: `channels` channels from `channel` of texel (x, y) of
/// image `slot`, into `out`.
///
/// # Safety
/// `env` is the run's [`Env`]; `out` points at `channels` floats.
pub(super) unsafe extern "C" fn salt_cpu_image_texel(
    env: *const Env,
    slot: u32,
    channels: u32,
    channel: i32,
    x: i32,
    y: i32,
    out: *mut f32,
) {
    let env = unsafe { &*env };
    let texel = env.images[slot as usize].texel(x, y);
    let first = channel.max(0);
    for c in 0..channels as i32 {
        let i = (first + c).min(3) as usize;
        unsafe { *out.add(c as usize) = texel[i] as f32 };
    }
}

/// The id of the string `format` call `slot` builds from the argument
/// words at `values` ([`super::codegen::FormatCall`]); past the run's
/// limit, 0, with the overflow noted for the run to report.
///
/// # Safety
/// `env` is the run's [`Env`]; `values` points at the call's words.
pub(super) unsafe extern "C" fn salt_cpu_format(
    env: *const Env,
    slot: u32,
    values: *const u32,
) -> i32 {
    let env = unsafe { &*env };
    let call = &env.formats[slot as usize];
    let mut at = 0usize;
    let mut word = || {
        let w = unsafe { *values.add(at) };
        at += 1;
        w
    };
    let args: Vec<Result<usize, Vec<f64>>> = call
        .args
        .iter()
        .map(|a| match a {
            None => Ok(word() as i32 as usize),
            Some(0) => Err(vec![f64::from(word() as i32)]),
            Some(n) => Err((0..*n).map(|_| f64::from(f32::from_bits(word()))).collect()),
        })
        .collect();
    match env.strings.build(&call.format, &args) {
        Some(id) => id as i32,
        None => {
            let _ = env.strings_overflow.compare_exchange(
                0,
                slot + 1,
                std::sync::atomic::Ordering::Relaxed,
                std::sync::atomic::Ordering::Relaxed,
            );
            0
        }
    }
}

/// 1 once the run's deadline has passed, else 0.
///
/// # Safety
/// `env` is the run's [`Env`].
pub(super) unsafe extern "C" fn salt_cpu_past_deadline(env: *const Env) -> u32 {
    let env = unsafe { &*env };
    u32::from(env.deadline.is_some_and(|d| std::time::Instant::now() > d))
}

/// The runtime functions by symbol (math functions are listed by
/// [`math_extern`]).
pub(super) fn runtime_symbols() -> [(&'static str, *const u8); 6] {
    [
        ("salt_cpu_format", salt_cpu_format as *const u8),
        ("salt_cpu_noise_texel", salt_cpu_noise_texel as *const u8),
        ("salt_cpu_noise_sample", salt_cpu_noise_sample as *const u8),
        ("salt_cpu_image_size", salt_cpu_image_size as *const u8),
        ("salt_cpu_image_texel", salt_cpu_image_texel as *const u8),
        (
            "salt_cpu_past_deadline",
            salt_cpu_past_deadline as *const u8,
        ),
    ]
}
