//! Strings built as a shader runs (`format`, or `concat` of strings
//! chosen at run time: the IR's `Expr::Format`). A built string is
//! interned: a string the kernel holds ([`Kernel::strings`]) gets its
//! index there, so that `concat(a, b) == "ab"` compares ids; any other
//! gets an id past the kernel's table, the same one for the same text.
//! One [`RunStrings`] serves one machine (the interpreter's, with its
//! helper functions') or one native run; ids never outlive it (strings
//! are not outputs).
//!
//! Bounded, as every run is: a built string keeps its first
//! [`MAX_STRING_BYTES`] bytes, and a run builds at most
//! [`MAX_BUILT_STRINGS`] distinct strings (past that it fails at the
//! call), so a loop that grows a string cannot take unbounded memory.

use salt_compiler::format::Arg;
use std::sync::Mutex;

/// The most distinct strings one run builds.
pub const MAX_BUILT_STRINGS: usize = 1024;
/// The longest string a run builds, in bytes (longer ones are cut at a
/// character boundary).
pub const MAX_STRING_BYTES: usize = 4096;

/// The strings of a run: the kernel's, then those built so far.
#[derive(Debug, Default)]
pub struct RunStrings {
    kernel: Vec<String>,
    built: Mutex<Vec<String>>,
}

impl RunStrings {
    /// A run of a kernel whose strings are `kernel`.
    pub fn new(kernel: &[String]) -> RunStrings {
        RunStrings {
            kernel: kernel.to_vec(),
            built: Mutex::new(Vec::new()),
        }
    }

    /// The text of string `id` ("" for an id that names none: a string
    /// parameter's fresh id for a value the kernel does not hold).
    pub fn text(&self, id: usize) -> String {
        match self.kernel.get(id) {
            Some(s) => s.clone(),
            None => self
                .built
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .get(id - self.kernel.len())
                .cloned()
                .unwrap_or_default(),
        }
    }

    /// `format` with `args` (string arguments as ids, resolved here),
    /// interned; `None` once the run has built [`MAX_BUILT_STRINGS`].
    pub fn build(&self, format: &str, args: &[Result<usize, Vec<f64>>]) -> Option<u32> {
        let mut s = self.format(format, args);
        if s.len() > MAX_STRING_BYTES {
            let mut end = MAX_STRING_BYTES;
            while !s.is_char_boundary(end) {
                end -= 1;
            }
            s.truncate(end);
        }
        self.intern(s)
    }

    /// The text of `format` with `args` (what `printf` prints).
    pub fn format(&self, format: &str, args: &[Result<usize, Vec<f64>>]) -> String {
        let texts: Vec<Result<String, &Vec<f64>>> = args
            .iter()
            .map(|a| match a {
                Ok(id) => Ok(self.text(*id)),
                Err(v) => Err(v),
            })
            .collect();
        let args: Vec<Arg> = texts
            .iter()
            .map(|a| match a {
                Ok(s) => Arg::Str(s),
                Err(v) => Arg::Num(v),
            })
            .collect();
        salt_compiler::format::format(format, &args)
    }

    fn intern(&self, s: String) -> Option<u32> {
        if let Some(i) = self.kernel.iter().position(|k| *k == s) {
            return Some(i as u32);
        }
        let mut built = self.built.lock().unwrap_or_else(|e| e.into_inner());
        let at = match built.iter().position(|b| *b == s) {
            Some(i) => i,
            None if built.len() >= MAX_BUILT_STRINGS => return None,
            None => {
                built.push(s);
                built.len() - 1
            }
        };
        Some((self.kernel.len() + at) as u32)
    }
}

/// The error of a run past [`MAX_BUILT_STRINGS`], at the call.
pub fn too_many(span: salt_compiler::diag::Span) -> super::RunError {
    super::RunError::Failed {
        span,
        message: format!(
            "the shader built more than {MAX_BUILT_STRINGS} different strings as it ran (`format`/`concat` in a loop?)"
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kernel(strings: &[&str]) -> Vec<String> {
        strings.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn built_strings_are_interned_with_the_kernels() {
        let run = RunStrings::new(&kernel(&["a", "b", "ab"]));
        // "a" + "b" is the kernel's "ab"; "x3" is new, the same id twice.
        assert_eq!(run.build("%s%s", &[Ok(0), Ok(1)]), Some(2));
        let x = run.build("x%d", &[Err(vec![3.0])]);
        assert_eq!(x, Some(3));
        assert_eq!(run.text(3), "x3");
        assert_eq!(run.build("x3", &[]), x);
        assert_eq!(run.text(99), "", "an id of no string");
    }

    #[test]
    fn runs_are_bounded() {
        let run = RunStrings::new(&kernel(&[]));
        for i in 0..MAX_BUILT_STRINGS {
            assert!(run.build("%d", &[Err(vec![i as f64])]).is_some());
        }
        assert_eq!(run.build("one more", &[]), None);
        assert_eq!(run.build("7", &[]), Some(7), "one built before");
        // At the byte limit a string is kept whole; one past it, cut.
        let run = RunStrings::new(&kernel(&[]));
        let at = "x".repeat(MAX_STRING_BYTES);
        let id = run.build(&at, &[]).unwrap();
        assert_eq!(run.text(id as usize), at);
        let id = run.build(&format!("{at}y"), &[]).unwrap();
        assert_eq!(run.text(id as usize), at, "one byte past: cut to the limit");
        let id = run.build(&"é".repeat(MAX_STRING_BYTES), &[]).unwrap();
        let text = run.text(id as usize);
        assert_eq!(text.len(), MAX_STRING_BYTES, "cut at a character boundary");
    }
}
