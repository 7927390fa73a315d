//! A folder of shaders as a RenderMan user brings one (`tests/library`,
//! some failing on purpose): `salt check` over it and its summary, the
//! three message formats against each other, `salt info --json` against
//! each shader's declared parameters, the gallery page in Chromium, and
//! progress bars on a terminal only.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

use super::salt;

const LIBRARY: [&str; 3] = ["check", "tests/library", "-I"];

fn check_library(extra: &[&str]) -> (i32, String) {
    let mut args: Vec<&str> = LIBRARY.to_vec();
    args.push("tests/library/include");
    args.extend(extra);
    let (code, _, err) = salt(&args);
    (code, err)
}

#[test]
fn a_folder_is_checked_with_a_summary() {
    let (code, err) = check_library(&[]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("checked 17 file(s): 14 passed, 3 failed"),
        "{err}"
    );
    // The most frequent code first, with its count and first place.
    let summary = &err[err
        .find("most frequent diagnostics:")
        .expect("codes listed")..];
    let rows: Vec<&str> = summary
        .lines()
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .collect();
    assert!(
        rows[0].starts_with("  N001 unknown-name: 2 (first: tests/library/broken/typo.sl:5:15:"),
        "{rows:?}"
    );
    for code in ["S001 syntax: 1", "T002 no-matching-form: 1"] {
        assert!(rows.iter().any(|r| r.contains(code)), "{code} in {rows:?}");
    }
    assert!(err.contains("slowest:\n  tests/library/"), "{err}");
    assert!(err.ends_with("error: 3 of 17 file(s) failed\n"), "{err}");
    // The header is checked as a header: no "no shader" error for it.
    assert!(!err.contains("stripes.h"), "{err}");
    // One thread or four: the same report, in the same order.
    let (_, one) = check_library(&["--jobs", "1"]);
    let (_, four) = check_library(&["-j", "4"]);
    let without_times = |s: &str| s[..s.find("slowest:").unwrap()].to_string();
    assert_eq!(without_times(&one), without_times(&four));
    assert_eq!(without_times(&one), without_times(&err));
    // A folder with nothing to check, and a path that is not there.
    let (code, _, err) = salt(&["check", "docs/gallery"]);
    assert_eq!(code, 1);
    assert!(err.starts_with("error: no shaders (.sl)"), "{err}");
    let (code, _, err) = salt(&["check", "tests/library/lights", "no/such/folder"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("error: cannot read `no/such/folder`: no such file or folder"),
        "{err}"
    );
    assert!(
        err.contains("checked 3 file(s): 2 passed, 1 failed"),
        "{err}"
    );
}

/// The place, code, severity and message of each diagnostic in the
/// human form (`error[N001]: message` then `┌─ file:line:col`).
fn human_diagnostics(text: &str) -> Vec<(String, String, String, String)> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    for (i, l) in lines.iter().enumerate() {
        let Some((head, message)) = l.split_once("]: ") else {
            continue;
        };
        let Some((severity, code)) = head.split_once('[') else {
            continue;
        };
        let place = lines[i + 1]
            .trim_start()
            .trim_start_matches("┌─ ")
            .to_string();
        out.push((place, code.into(), severity.into(), message.into()));
    }
    out
}

#[test]
fn json_and_short_forms_say_what_the_human_form_says() {
    let (_, human) = check_library(&[]);
    let (code, json) = check_library(&["--message-format", "json"]);
    assert_eq!(code, 1);
    let objects: Vec<Value> = json
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect();
    let diagnostics: Vec<&Value> = objects
        .iter()
        .filter(|o| o["type"] == "diagnostic")
        .collect();
    let from_json: Vec<(String, String, String, String)> = diagnostics
        .iter()
        .map(|d| {
            let start = &d["range"]["start"];
            (
                format!(
                    "{}:{}:{}",
                    d["file"].as_str().unwrap(),
                    start["line"],
                    start["column"]
                ),
                d["code"].as_str().unwrap().to_string(),
                d["severity"].as_str().unwrap().to_string(),
                d["message"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    let from_human = human_diagnostics(&human);
    assert_eq!(from_json, from_human);
    assert_eq!(from_json.len(), 5);
    // Each object is complete: its name, labels (the primary first),
    // help and its human form.
    let typo = diagnostics[0];
    assert_eq!(typo["name"], "unknown-name");
    assert_eq!(typo["labels"][0]["primary"], true);
    assert_eq!(typo["labels"][0]["message"], "not declared");
    assert_eq!(typo["help"][0], "did you mean `Kd`?");
    assert!(typo["rendered"]
        .as_str()
        .unwrap()
        .starts_with("error[N001]: unknown identifier `Kdd`"));
    assert_eq!(typo["range"]["end"]["column"], 18);
    // Prose and the summary are objects too, never bare lines.
    let summary = objects.iter().find(|o| o["type"] == "summary").unwrap();
    assert_eq!(
        (summary["files"].as_u64(), summary["failed"].as_u64()),
        (Some(17), Some(3))
    );
    assert_eq!(summary["codes"][0]["code"], "N001");
    assert_eq!(summary["codes"][0]["count"], 2);
    assert!(objects
        .iter()
        .any(|o| o["type"] == "message" && o["message"] == "3 of 17 file(s) failed"));

    // Short: `file:line:col: severity: message [CODE]`, one per diagnostic.
    let (_, short) = check_library(&["--message-format", "short"]);
    let classic: Vec<(String, String, String, String)> = short
        .lines()
        .filter_map(|l| {
            let (place_severity, rest) = l.rsplit_once(" [")?;
            let code = rest.strip_suffix(']')?;
            let mut parts = place_severity.splitn(5, ':');
            let (file, line, col) = (parts.next()?, parts.next()?, parts.next()?);
            line.parse::<u32>().ok()?;
            col.parse::<u32>().ok()?;
            let severity = parts.next()?.trim();
            let message = parts.next()?.trim_start();
            Some((
                format!("{file}:{line}:{col}"),
                code.into(),
                severity.into(),
                message.into(),
            ))
        })
        .collect();
    assert_eq!(classic, from_human);
}

#[test]
fn columns_count_utf8_bytes_and_utf16_units() {
    let dir = super::scratch("json");
    let file = dir.join("accents.sl");
    // "é" is 2 bytes and 1 UTF-16 unit; "𝔸" 4 bytes and 2 units.
    std::fs::write(
        &file,
        "surface s() {\n    string a = \"é𝔸\"; Ci = nope;\n}\n",
    )
    .unwrap();
    let (code, _, err) = salt(&["check", file.to_str().unwrap(), "--message-format", "json"]);
    assert_eq!(code, 1);
    let d: Value = serde_json::from_str(err.lines().next().unwrap()).unwrap();
    assert_eq!(d["message"], "unknown identifier `nope`");
    let start = &d["range"]["start"];
    let before = "    string a = \"é𝔸\"; Ci = ";
    assert_eq!(start["column"], before.len() + 1);
    assert_eq!(start["column_utf16"], before.encode_utf16().count() + 1);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A shader file that is not UTF-8 (Latin-1 bytes in a comment, as the
/// classic collections have) is read as Latin-1 with one warning.
#[test]
fn a_latin1_file_is_read_with_a_warning() {
    let dir = super::scratch("latin1");
    let file = dir.join("old.sl");
    std::fs::write(&file, b"/* (c) caf\xe9 \xa9 */\nsurface s() { Ci = 1; }\n").unwrap();
    let (code, _, err) = salt(&["check", file.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let warnings: Vec<&str> = err.lines().filter(|l| l.starts_with("warning")).collect();
    assert_eq!(
        warnings,
        [format!(
            "warning: `{}` is not UTF-8 (line 1, column 11); it is read as Latin-1",
            file.display()
        )]
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Every shader of the gallery (`examples/`), the standard shaders and
/// the library: `salt info --json` lists the parameters the source
/// declares, in order, with their types, storage and output flags.
#[test]
fn info_lists_each_declared_parameter() {
    let mut files = Vec::new();
    for dir in [
        "examples",
        "stdlib/shaders",
        "tests/library/surfaces",
        "tests/library/lights",
    ] {
        for e in std::fs::read_dir(root().join(dir)).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "sl") {
                files.push(p);
            }
        }
    }
    files.sort();
    assert!(files.len() > 25, "{files:?}");
    for f in &files {
        let name = f.display().to_string();
        let (code, out, err) = salt(&["info", "--json", &name, "-I", "tests/library/include"]);
        assert_eq!(code, 0, "{name}: {err}");
        let info: Value = serde_json::from_str(&out).unwrap();
        let c = salt_compiler::compile_source(
            &name,
            &std::fs::read_to_string(f).unwrap(),
            &salt_compiler::CompileOptions {
                include_dirs: vec![root().join("tests/library/include")],
                ..Default::default()
            },
        );
        let program = c.ast.unwrap();
        let shader = program
            .items
            .iter()
            .find_map(|i| match i {
                salt_compiler::ast::Item::Shader(s) => Some(s),
                salt_compiler::ast::Item::Function(_) => None,
            })
            .unwrap();
        assert_eq!(info["name"], shader.name.name.as_str(), "{name}");
        assert_eq!(info["type"], shader.kind.name(), "{name}");
        let params = info["parameters"].as_array().unwrap();
        assert_eq!(params.len(), shader.params.len(), "{name}");
        for (p, declared) in params.iter().zip(&shader.params) {
            assert_eq!(p["name"], declared.name.name.as_str(), "{name}");
            assert_eq!(p["type"], declared.ty.name(), "{name}");
            assert_eq!(p["output"], declared.output, "{name}");
            let varying = declared.detail == Some(salt_compiler::ast::Detail::Varying);
            assert_eq!(
                p["storage"],
                if varying { "varying" } else { "uniform" },
                "{name}"
            );
            assert_eq!(p["array"].is_null(), declared.array.is_none(), "{name}");
        }
    }
    // The folded values, the globals and the noise of one shader.
    let (_, out, _) = salt(&[
        "info",
        "--json",
        "tests/library/surfaces/banded.sl",
        "-I",
        "tests/library/include",
    ]);
    let info: Value = serde_json::from_str(&out).unwrap();
    let p = &info["parameters"];
    assert_eq!(p[0]["default"], 0.9);
    assert_eq!(p[1]["storage"], "varying");
    assert_eq!(p[3]["output"], true);
    assert_eq!(info["reads"], serde_json::json!(["I", "N", "Os", "P", "t"]));
    assert_eq!(info["writes"], serde_json::json!(["Ci", "Oi"]));
    assert_eq!(info["noise"][0]["kind"], "snoise");
    assert_eq!(info["noise"][0]["dim"], 3);
    assert_eq!(info["kernel"]["level"], 2);
    let (_, out, _) = salt(&["info", "tests/library/surfaces/wave_marble.sl"]);
    assert!(out.contains("    uniform float octaves[3]\n"), "{out}");
    assert!(out.starts_with("surface \"wave_marble\"\n"), "{out}");
}

#[test]
fn the_gallery_page_shows_every_shader_offline() {
    let dir = std::env::temp_dir().join(format!("salt-gallery-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (code, _, err) = salt(&[
        "gallery",
        "tests/library",
        "-I",
        "tests/library/include",
        "-o",
        dir.to_str().unwrap(),
        "--size",
        "32x32",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("(14 shaders, 3 failed)"), "{err}");
    let page = std::fs::read_to_string(dir.join("index.html")).unwrap();
    assert!(
        !page.contains("http://") && !page.contains("https://"),
        "the page links out"
    );
    if !super::playground::available() {
        return;
    }
    let out = Command::new("node")
        .arg(super::playground::browser_dir().join("gallery.mjs"))
        .arg(dir.join("index.html"))
        .output()
        .expect("node runs");
    let run: Value = serde_json::from_str(
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .last()
            .unwrap_or(""),
    )
    .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stderr)));
    assert!(run.get("error").is_none(), "{}", run["error"]);
    assert!(run.get("pageErrors").is_none(), "{}", run["pageErrors"]);
    assert_eq!(
        run["requests"],
        serde_json::json!([]),
        "the page loads nothing"
    );
    let cards = run["cards"].as_array().unwrap();
    assert_eq!(cards.len(), 14);
    for c in cards {
        if c["failed"] == true {
            assert!(
                c["error"]
                    .as_str()
                    .unwrap()
                    .contains("tests/library/broken/"),
                "{c}"
            );
            assert_eq!(c["width"], 0, "{c}");
        } else {
            assert_eq!(c["width"], 32, "{c}: its thumbnail loads");
            assert!(c["error"].is_null(), "{c}");
        }
    }
    let typo = cards.iter().find(|c| c["name"] == "typo").unwrap();
    assert!(typo["error"]
        .as_str()
        .unwrap()
        .contains("unknown identifier `Kdd`"));
    let types: Vec<&str> = cards.iter().filter_map(|c| c["type"].as_str()).collect();
    for t in ["surface", "light", "displacement", "volume", "imager"] {
        assert!(types.contains(&t), "{t} in {types:?}");
    }
    // The filter matches names, types and parameters (knotted_oak has a
    // `light` colour).
    assert_eq!(
        run["filtered"],
        serde_json::json!(["flicker", "knotted_oak", "uberish"])
    );
    let failed_first: Vec<bool> = run["failedFirst"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_bool().unwrap())
        .collect();
    let failed = failed_first.iter().filter(|f| **f).count();
    assert_eq!(failed, 3);
    assert!(
        failed_first[..failed].iter().all(|f| *f),
        "{failed_first:?}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `script` gives `salt` a pseudo-terminal for stderr: the bar is drawn
/// there, and not when stderr is a file, with `--quiet` or in JSON.
#[test]
fn progress_bars_are_drawn_on_a_terminal_only() {
    let has_script = Command::new("script").arg("--version").output().is_ok();
    if !has_script {
        assert!(
            std::env::var_os("SALT_REQUIRE_CLIENTS").is_none(),
            "SALT_REQUIRE_CLIENTS is set but `script` (util-linux) is missing"
        );
        eprintln!("skipped: needs script");
        return;
    }
    let dir = super::scratch("progress");
    let out = dir.join("out.png");
    let render = |extra: &str| {
        format!(
            "{} render examples/marble.sl --backend interp --size 64x64 -o {} {extra}",
            env!("CARGO_BIN_EXE_salt"),
            out.display()
        )
    };
    let on_terminal = |command: &str| {
        let o = Command::new("script")
            .args(["-qec", command, "/dev/null"])
            .current_dir(root())
            .env("XDG_RUNTIME_DIR", "/tmp")
            .output()
            .expect("script runs");
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let drawn = on_terminal(&render(""));
    assert!(drawn.contains("rendering ["), "{drawn:?}");
    assert!(drawn.contains("samples"), "{drawn:?}");
    assert!(!on_terminal(&render("--quiet")).contains("rendering ["));
    assert!(!on_terminal(&render("--message-format json")).contains("rendering ["));
    let to_file = on_terminal(&format!("{} 2>{}", render(""), dir.join("log").display()));
    assert!(!to_file.contains("rendering ["), "{to_file:?}");
    let log = std::fs::read_to_string(dir.join("log")).unwrap();
    assert!(log.starts_with("wrote "), "{log:?}");
    // A folder check draws its own.
    let checked = on_terminal(&format!(
        "{} check tests/library -I tests/library/include",
        env!("CARGO_BIN_EXE_salt")
    ));
    assert!(checked.contains("checking ["), "{checked:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A volume shader written for a shallower scene is opaque everywhere on
/// the preview at its default density: the preview says so and names the
/// parameter to lower; at a lower density the pattern shows and nothing
/// is said.
#[test]
fn an_opaque_volume_preview_says_what_to_change() {
    let dir = super::scratch("flat-volume");
    let shader = dir.join("thick.sl");
    std::fs::write(
        &shader,
        "volume thick(float smokedensity = 80) {
    float tau = smokedensity * length(I) * (1 + 0.5 * snoise(P));
    float o = 1 - exp(-tau);
    Ci = mix(Ci, color 0.5, o);
    Oi = mix(Oi, color 1, o);
}
",
    )
    .unwrap();
    let out = dir.join("thick.png");
    let render = |extra: &[&str]| {
        let mut args = vec![
            "render",
            shader.to_str().unwrap(),
            "--size",
            "24x24",
            "-o",
            out.to_str().unwrap(),
        ];
        args.extend(extra);
        let (code, _, err) = salt(&args);
        assert_eq!(code, 0, "{err}");
        err
    };
    let err = render(&[]);
    assert!(
        err.contains("note: the picture is one flat colour:")
            && err.contains("a smaller `smokedensity` shows it (e.g. --param smokedensity=1)"),
        "{err}"
    );
    let err = render(&["--param", "smokedensity=0.05"]);
    assert!(!err.contains("flat colour"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
