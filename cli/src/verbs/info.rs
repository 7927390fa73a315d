//! `salt info`: what a shader is (type, name, parameters with their
//! storage, folded defaults, array lengths and `output` flags, the globals
//! it reads and writes, its noise and textures, its kernel's size), as
//! PRMan's `sloinfo` and OSL's `oslinfo` print it; `--json` for tools.

use crate::args::SourceArgs;
use crate::common::{compile, options, print_stdout};
use salt_runtime::info::ShaderInfo;
use std::path::Path;

pub(crate) fn run(file: &Path, json: bool, src: &SourceArgs) -> Result<(), String> {
    let c = compile(file, &options(src, &[])?)?;
    let shader = c
        .shader
        .as_ref()
        .expect("a compilation without errors has its shader");
    let info = ShaderInfo::of(shader);
    let text = if json {
        format!("{}\n", info.to_json())
    } else {
        info.to_text()
    };
    print_stdout(&text)
}
