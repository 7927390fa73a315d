//! `salt playground` in a real browser: Debian's Chromium driven by
//! playwright-core (`playground/tests/browser/playground.mjs`), once
//! without WebGPU (the server's PNG draws) and once with SwiftShader's
//! WebGPU adapter (Salt's WGSL runs in the page). Each types an error,
//! sees the diagnostic at its line and column, fixes it, and reads back
//! the canvas, which must match `salt render` of the same shader within
//! 2/255. Skipped without chromium, node or playwright-core unless
//! SALT_REQUIRE_CLIENTS is set (CI sets it and installs them).

use serde_json::Value;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

const SHADER: &str = "surface\ntest(float Kd = 0.8; float freq = 4)\n{\n    normal Nf = faceforward(normalize(N), I);\n    float n = noise(P * freq);\n    Ci = Cs * Kd * n * diffuse(Nf);\n}\n";

pub(super) fn browser_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../playground/tests/browser")
}

/// Whether the browser test can run here; panics where it must.
pub(super) fn available() -> bool {
    let chromium =
        Path::new(&std::env::var("CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".into()))
            .exists();
    let node = Command::new("node").arg("--version").output().is_ok();
    let playwright = browser_dir().join("node_modules/playwright-core").exists();
    if chromium && node && playwright {
        return true;
    }
    assert!(
        std::env::var_os("SALT_REQUIRE_CLIENTS").is_none(),
        "SALT_REQUIRE_CLIENTS is set but chromium ({chromium}), node ({node}) or playwright-core \
         ({playwright}; `npm install` in playground/tests/browser) is missing"
    );
    eprintln!("skipped: needs chromium, node and playwright-core");
    false
}

struct Server(Child, String);

impl Server {
    fn start() -> Server {
        let mut child = Command::new(env!("CARGO_BIN_EXE_salt"))
            .args(["playground", "--port", "0"])
            .stdout(Stdio::piped())
            .spawn()
            .expect("salt playground starts");
        let mut line = String::new();
        BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut line)
            .unwrap();
        let url = line
            .trim()
            .strip_prefix("salt playground: ")
            .unwrap_or_else(|| panic!("unexpected first line {line:?}"))
            .to_string();
        assert!(url.starts_with("http://127.0.0.1:"), "{url}");
        Server(child, url)
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn reference(dir: &Path) -> image::RgbaImage {
    let shader = dir.join("test.sl");
    let out = dir.join("reference.png");
    let status = Command::new(env!("CARGO_BIN_EXE_salt"))
        .arg("render")
        .arg(&shader)
        .args(["--size", "128x128", "--backend", "interp", "-o"])
        .arg(&out)
        .env("XDG_RUNTIME_DIR", "/tmp")
        .status()
        .unwrap();
    assert!(status.success());
    image::open(&out).unwrap().to_rgba8()
}

fn drive(server: &Server, shader: &Path, webgpu: bool) -> Value {
    let mut cmd = Command::new("node");
    cmd.arg(browser_dir().join("playground.mjs"))
        .arg(&server.1)
        .arg(shader);
    if webgpu {
        cmd.arg("--webgpu");
    }
    let out = cmd.output().expect("node runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_str(stdout.lines().last().unwrap_or("")).unwrap()
}

fn check(run: &Value, reference: &image::RgbaImage) {
    assert!(run.get("error").is_none(), "{}", run["error"]);
    assert!(run.get("pageErrors").is_none(), "{}", run["pageErrors"]);
    let d = &run["diagnostics"][0];
    assert!(
        d["message"]
            .as_str()
            .unwrap()
            .contains("unknown identifier `nosuch`"),
        "{d}"
    );
    assert_eq!(d["line"], run["errorLine"], "{d}");
    assert_eq!(d["col"], run["errorCol"], "{d}");
    assert!(run["diagnosticText"]
        .as_str()
        .unwrap()
        .starts_with(&format!("{}:{}: error", run["errorLine"], run["errorCol"])));
    // The editor highlights with the compiler's words (`/api/language`).
    let styled = |style: &str, word: &str| {
        run["highlighted"][style]
            .as_array()
            .is_some_and(|v| v.iter().any(|w| w == word))
    };
    for (style, word) in [
        ("keyword", "surface"),
        ("type", "normal"),
        ("type", "float"),
        ("builtin", "faceforward"),
        ("builtin", "noise"),
        ("builtin", "diffuse"),
        ("atom", "Cs"),
    ] {
        assert!(
            styled(style, word),
            "{word} is not a {style}: {}",
            run["highlighted"]
        );
    }
    let pic = &run["picture"];
    assert_eq!(
        (pic["width"].as_u64(), pic["height"].as_u64()),
        (Some(128), Some(128))
    );
    let rgba: Vec<u8> = pic["rgba"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap() as u8)
        .collect();
    let mut worst = (0, 0, [0; 4], [0; 4]);
    let mut lit = 0;
    for (i, px) in reference.pixels().enumerate() {
        let got: [u8; 4] = rgba[4 * i..4 * i + 4].try_into().unwrap();
        let d = (0..4)
            .map(|c| (got[c] as i32 - px.0[c] as i32).abs())
            .max()
            .unwrap();
        if d > worst.0 {
            worst = (d, i, got, px.0);
        }
        lit += (px.0[0] > 0) as usize;
    }
    assert!(lit > 4000, "the sphere is lit ({lit} pixels)");
    let (d, i, got, want) = worst;
    eprintln!(
        "{}: largest difference from salt render {d}/255",
        run["path"]
    );
    assert!(
        d <= 2,
        "canvas differs from salt render by {d}/255 at ({}, {}): {got:?} against {want:?}",
        i % 128,
        i / 128
    );
    assert!(
        run["trace"]["events"].as_u64().unwrap() > 0,
        "{}",
        run["trace"]
    );
    assert!(
        run["trace"]["highlighted"].as_u64().unwrap() > 0,
        "{}",
        run["trace"]
    );
    // The middle of the canvas (the click lands on a pixel edge).
    for c in run["trace"]["pixel"].as_array().unwrap() {
        assert!((63..=64).contains(&c.as_u64().unwrap()), "{}", run["trace"]);
    }
}

#[test]
fn the_page_draws_what_salt_render_draws_on_both_paths() {
    if !available() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("salt-playground-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let shader = dir.join("test.sl");
    std::fs::write(&shader, SHADER).unwrap();
    let reference = reference(&dir);
    let server = Server::start();

    let png = drive(&server, &shader, false);
    check(&png, &reference);
    let path = png["path"].as_str().unwrap();
    assert!(path.starts_with("server interpreter (PNG)"), "{path}");
    eprintln!("without WebGPU: {path}");

    let gpu = drive(&server, &shader, true);
    check(&gpu, &reference);
    let path = gpu["path"].as_str().unwrap();
    eprintln!("with WebGPU: {path}");
    assert_eq!(path, "WebGPU in the page");
    std::fs::remove_dir_all(&dir).unwrap();
}
