//! The Python package (`python/`): its pytest suite, run with the
//! interpreter `SALT_PYTHON` names (a virtual environment where the
//! package is installed with `maturin develop`, beside numpy, pytest and
//! dask; `.ci/run` makes it), against this build's `salt`. Without
//! `SALT_PYTHON` the suite is skipped, unless `SALT_REQUIRE_CLIENTS` is
//! set (CI), where that is a failure.

use std::process::Command;

#[test]
fn the_python_package_passes_its_tests() {
    let Some(python) = std::env::var_os("SALT_PYTHON") else {
        assert!(
            std::env::var_os("SALT_REQUIRE_CLIENTS").is_none(),
            "SALT_REQUIRE_CLIENTS is set but SALT_PYTHON is not (see .ci/run: a venv with `maturin develop -m python/Cargo.toml`)"
        );
        return;
    };
    let out = Command::new(&python)
        .args([
            "-m",
            "pytest",
            "-q",
            "-p",
            "no:cacheprovider",
            "python/tests",
        ])
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .env("SALT_BIN", env!("CARGO_BIN_EXE_salt"))
        .env("XDG_RUNTIME_DIR", "/tmp")
        .output()
        .expect("the Python interpreter runs");
    let text = String::from_utf8_lossy(&out.stdout);
    println!("{text}{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "pytest failed:\n{text}");
    assert!(text.contains(" passed"), "{text}");
}
